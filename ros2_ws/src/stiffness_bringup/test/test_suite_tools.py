"""The suite's own tools (no ROS): the file order of conftest.py and scripts/bench_suite.py."""
from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[4]   # the checkout


def _load(path: Path, name: str):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class _Item:
    def __init__(self, nodeid: str, marks=()):
        self.nodeid, self._marks = nodeid, set(marks)

    def get_closest_marker(self, name):
        return name if name in self._marks else None


def test_files_are_ordered_slow_then_ros_then_pure_keeping_their_tests_in_order():
    order = _load(ROOT / "conftest.py", "suite_order")
    items = [_Item("a/test_pure.py::t1"), _Item("a/test_graph.py::t1", ["ros"]),
             _Item("a/test_pure.py::t2"), _Item("b/test_run.py::t1", ["ros"]),
             _Item("b/test_run.py::t2", ["ros", "slow"]), _Item("a/test_graph.py::t2", ["ros"]),
             _Item("c/test_other.py::t1")]
    order.pytest_collection_modifyitems(None, None, items)
    assert [i.nodeid for i in items] == [
        "b/test_run.py::t1", "b/test_run.py::t2",            # a slow test makes its file slow
        "a/test_graph.py::t1", "a/test_graph.py::t2",
        "a/test_pure.py::t1", "a/test_pure.py::t2", "c/test_other.py::t1"]


def test_bench_suite_roles_and_cpu_of_a_child(tmp_path):
    bench = _load(ROOT / "scripts" / "bench_suite.py", "bench_suite")
    venv = "/w/.venv/bin/python "
    assert bench.role(venv + "/w/ros2_ws/install/robot_sim_bridge/lib/robot_sim_bridge/sim_bridge "
                      "--ros-args -r __node:=sim_bridge") == "sim_bridge"
    assert bench.role(venv + "/w/scripts/run_experiment.py --out /tmp/pytest-of-x/runs0") == \
        "run_experiment.py"
    assert bench.role(venv + "-u -c import sys;exec(eval(sys.stdin.readline()))") == \
        "pytest worker (test process)"
    assert bench.role(venv + "-m stiffness_bringup.testing.link_observer --name a") == \
        "stiffness_bringup.testing.link_observer"
    # a child of a role of its own (the other worker's processes are counted too) that burns
    # 0.6 s of CPU (process time: load does not change the amount)
    child = tmp_path / "scripts" / "burn_cpu_of_test_suite_tools.py"
    child.parent.mkdir()
    child.write_text("import time\nwhile time.process_time() < 0.6:\n    pass\n")
    sampler = bench.Sampler()
    sampler.start()
    subprocess.run([sys.executable, str(child)], check=True, timeout=120)
    sampler.stop()
    got = sampler.cpu[child.name] / bench.TICK
    # at most one sample interval of it is lost at its exit
    assert 0.6 - bench.SAMPLE_S - 0.05 <= got <= 0.75, (got, dict(sampler.cpu))
    assert sampler.starts[child.name] == 1
