"""identifier_params: defaults are valid, bad values are refused with a reason."""
from stiffness_identification.identifier_params import SPECS, validate


def defaults():
    return {s.name: s.default for s in SPECS}


def test_defaults_are_valid_and_documented():
    assert validate(defaults()) is None
    assert all(s.description for s in SPECS)


def test_bad_values_are_refused_with_a_reason():
    cases = {
        "task_axes": (["x", "x"], "distinct"),
        "joint_stiffness": ([1.0, -2.0, 3.0], "positive"),
        "default_forces": ([74.0, 0.0, 1.0], "multiple of 2"),
        "column_force": ([0.0, 0.0], "not all zero"),
        "sensor_range": (0.0, "outside"),
        "wavelet": ("db99x", "unknown wavelet"),
        "wavelet_mode": ("mirror", "wavelet_mode"),
        "online_excitation": ("spiral", "online_excitation"),
        "model_configuration": ("guessed", "measured or commanded"),
    }
    for name, (value, words) in cases.items():
        values = defaults()
        values[name] = value
        reason = validate(values)
        assert reason is not None and words in reason, (name, reason)
    values = defaults()
    values["task_axes"] = ["x", "y", "z"]
    values["column_force"] = [74.0, 0.0, 0.0]
    values["default_forces"] = [74.0, 0.0, 0.0]
    assert "2 task axes" in validate(values)          # the rotating excitation is planar
