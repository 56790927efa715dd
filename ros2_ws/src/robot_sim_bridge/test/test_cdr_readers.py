"""cdr_readers: a raw joint_commands take read without rclpy = rclpy's own deserialization."""
import math

from hypothesis import given, settings, strategies as st
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import JointState

from robot_sim_bridge.ros.cdr_readers import NamesCache, read_joint_state

CACHE = NamesCache()          # shared across examples: the names shortcut must never be wrong

text = st.text(alphabet=st.characters(min_codepoint=32, max_codepoint=0x2FF), max_size=12)
floats = st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=8)


def _same(a, b) -> bool:
    return len(a) == len(b) and all(x == y or (math.isnan(x) and math.isnan(y))
                                    for x, y in zip(a, b))


@settings(max_examples=800, deadline=None)
@given(names=st.lists(st.sampled_from(["joint_s", "joint_u", "joint_b", "j", ""]) | text,
                      max_size=7),
       frame=st.sampled_from(["", "base_link"]) | text, pos=floats, vel=floats, eff=floats,
       sec=st.integers(-2**31, 2**31 - 1), nanosec=st.integers(0, 999_999_999))
def test_reader_agrees_with_rclpy(names, frame, pos, vel, eff, sec, nanosec):
    msg = JointState(name=names, position=pos, velocity=vel, effort=eff)
    msg.header.frame_id = frame
    msg.header.stamp.sec, msg.header.stamp.nanosec = sec, nanosec
    raw = serialize_message(msg)
    ref = deserialize_message(raw, JointState)
    for cache in (None, CACHE, CACHE):
        view = read_joint_state(raw, cache)
        assert view is not None
        assert view.stamp_ns == sec * 1_000_000_000 + nanosec
        assert list(view.names) == list(ref.name)
        assert _same(view.position, list(ref.position)) and _same(view.velocity, list(ref.velocity))


def test_not_cdr_le_or_truncated_is_none():
    raw = serialize_message(JointState(name=["joint_s"], position=[0.5]))
    assert read_joint_state(b"\x00\x00" + raw[2:]) is None          # big endian CDR
    assert read_joint_state(raw[:20]) is None
    assert read_joint_state(raw[:-20], NamesCache()) is None         # into the positions
