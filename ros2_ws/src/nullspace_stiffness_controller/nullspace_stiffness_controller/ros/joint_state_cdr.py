"""sensor_msgs/JointState as serialized CDR bytes: a pre-serialized command and a cheap reader.

The 1 kHz path (issue 12; measured by scripts/bench_io_floor.py) converts no Python message: rclpy's publish of a JointState
converts every field (names included) to C on every call, and a take builds a Python message
with a Header, a Time and a list of names. Here instead:

- :class:`JointStateWriter`: the command serialized ONCE (names fixed), then per cycle only the
  stamp (sec int32, nanosec uint32) and the position / velocity float64 arrays (rad, rad/s) are
  patched into the bytes, which ``Publisher.publish`` sends as they are (publish_raw).
- :func:`read_joint_state`: parses the bytes of a raw take (stamp, names, positions) with
  ``struct``; positions are a float64 view of the bytes; velocity and effort are not read.

CDR (XCDR1, little endian): a 4-byte encapsulation header, then every primitive aligned to its
size, counted from the end of the header; strings are uint32 length (with the NUL) + bytes;
sequences are uint32 count + elements. Padding bytes are undefined (not compared). Both sides
verify themselves against rclpy's own serialization when built (:meth:`JointStateWriter.build`
returns None, and :func:`read_joint_state` None, when the layout is not the one expected: the
caller then uses ordinary messages). No rclpy at import of the parsing helpers.
"""
from __future__ import annotations

import struct
import sys

import numpy as np

_LE_CDR = (b"\x00\x01", b"\x00\x03")    # CDR_LE, PL_CDR_LE encapsulation identifiers
_U32 = struct.Struct("<I")
_STAMP = struct.Struct("<iI")
_ORIGIN = 4                             # alignment is counted from the end of the header
_LAST = None                            # names_cache key of (prefix bytes, its end, names)


def _align(offset: int, size: int) -> int:
    rel = offset - _ORIGIN
    return offset + (-rel) % size


def read_joint_state(raw: bytes, names_cache: dict | None = None):
    """(sec, nanosec, names, positions) of a serialized JointState, or None if not parseable.

    ``names``: a list of str, the SAME list object for the same names when ``names_cache`` (a
    dict owned by the caller) is given, so consumers may cache per names object; ``positions``:
    a read-only float64 array view of ``raw`` [rad]. With ``names_cache``, a message whose bytes
    from the stamp to the position count equal the previous one's (same frame_id and names: a
    1 kHz stream) skips the names: one slice comparison instead of parsing them."""
    try:
        if raw[:2] not in _LE_CDR or sys.byteorder != "little":
            return None
        sec, nanosec = _STAMP.unpack_from(raw, 4)
        last = names_cache.get(_LAST) if names_cache is not None else None
        if last is not None and raw[12:last[1]] == last[0]:
            o = last[1]
            (npos,) = _U32.unpack_from(raw, o)
            o += 4
            if npos:
                o = _align(o, 8)
            if o + 8 * npos > len(raw):
                return None
            return sec, nanosec, last[2], np.frombuffer(raw, dtype="<f8", count=npos, offset=o)
        o = 12
        (length,) = _U32.unpack_from(raw, o)        # header.frame_id
        o = _align(o + 4 + length, 4)
        (count,) = _U32.unpack_from(raw, o)
        o += 4
        keys = []
        for _ in range(count):
            o = _align(o, 4)
            (length,) = _U32.unpack_from(raw, o)
            keys.append(raw[o + 4:o + 3 + length])   # without the NUL
            o += 4 + length
        o = _align(o, 4)
        names_end = o
        (npos,) = _U32.unpack_from(raw, o)
        o += 4
        if npos:
            o = _align(o, 8)
        if o + 8 * npos > len(raw):
            return None
        positions = np.frombuffer(raw, dtype="<f8", count=npos, offset=o)
    except (struct.error, ValueError):
        return None
    key = tuple(keys)
    if names_cache is None:
        names = [k.decode() for k in key]
    else:
        names = names_cache.get(key)
        if names is None:
            if len(names_cache) > 16:
                names_cache.clear()
            names = names_cache[key] = [k.decode() for k in key]
        names_cache[_LAST] = (bytes(raw[12:names_end]), names_end, names)
    return sec, nanosec, names, positions


class JointStateWriter:
    """A JointState of fixed ``names`` and n positions / velocities, serialized once and patched.

    :meth:`fill` writes the stamp and the arrays and returns the bytes to publish."""

    def __init__(self, template: bytes, n: int, pos_offset: int, vel_offset: int):
        self._buf = bytearray(template)
        self._view = memoryview(self._buf)
        self.n = n
        self._pos = slice(pos_offset, pos_offset + 8 * n)
        self._vel = slice(vel_offset, vel_offset + 8 * n)

    @classmethod
    def build(cls, names) -> "JointStateWriter | None":
        """The writer of a JointState with ``names``, or None if rclpy's serialization is not
        the little-endian CDR layout expected (checked against serialize_message)."""
        from rclpy.serialization import serialize_message
        from sensor_msgs.msg import JointState

        n = len(names)
        msg = JointState()
        msg.name = list(names)
        msg.position = [0.0] * n
        msg.velocity = [0.0] * n
        template = serialize_message(msg)
        parsed = read_joint_state(template)
        if n == 0 or parsed is None or parsed[2] != list(names):
            return None
        pos = parsed[3]
        pos_offset = int(pos.__array_interface__["data"][0] -
                         np.frombuffer(template, dtype=np.uint8).__array_interface__["data"][0])
        vel_offset = _align(_align(pos_offset + 8 * n, 4) + 4, 8)
        # the message ends with effort's uint32 count (0): serialize_message may append padding
        # after it, which strict CDR readers (rosbags) refuse as a size mismatch; send exactly
        # the message's bytes
        end = _align(vel_offset + 8 * n, 4) + 4
        if len(template) < end:
            return None
        template = template[:end]
        writer = cls(template, n, pos_offset, vel_offset)
        # self-check: patched bytes deserialize to what rclpy makes of the same message
        from rclpy.serialization import deserialize_message
        q = np.arange(1.0, n + 1.0) * 0.125
        v = -np.arange(1.0, n + 1.0) * 0.5
        got = deserialize_message(writer.fill(123, 456789, q, v), JointState)
        if (got.header.stamp.sec != 123 or got.header.stamp.nanosec != 456789 or
                list(got.name) != list(names) or list(got.position) != q.tolist() or
                list(got.velocity) != v.tolist() or len(got.effort) != 0):
            return None
        return writer

    def fill(self, sec: int, nanosec: int, position: np.ndarray, velocity: np.ndarray) -> bytes:
        """The serialized command: stamp (s, ns) and position [rad] / velocity [rad/s] (n,)."""
        _STAMP.pack_into(self._buf, 4, sec, nanosec)
        view = self._view
        view[self._pos] = memoryview(np.ascontiguousarray(position, dtype="<f8")).cast("B")
        view[self._vel] = memoryview(np.ascontiguousarray(velocity, dtype="<f8")).cast("B")
        return bytes(self._buf)


class EffortWriter:
    """A JointState of fixed ``names`` carrying only ``effort`` (n float64; position and
    velocity empty), serialized once: :meth:`fill` patches the stamp and the efforts (e.g. the
    VSA stiffness commands, N m/rad) and returns the bytes to publish. Layout after the names:
    position count 0, velocity count 0 (uint32 each), effort count n, then n float64
    (8-aligned), the end of the message."""

    def __init__(self, template: bytes, n: int, offset: int):
        self._buf = bytearray(template)
        self._view = memoryview(self._buf)
        self._eff = slice(offset, offset + 8 * n)

    @classmethod
    def build(cls, names) -> "EffortWriter | None":
        """The writer for ``names``, or None if rclpy's serialization is not the layout
        expected (checked against serialize_message / deserialize_message)."""
        from rclpy.serialization import deserialize_message, serialize_message
        from sensor_msgs.msg import JointState

        n = len(names)
        msg = JointState()
        msg.name = list(names)
        msg.effort = [0.0] * n
        template = serialize_message(msg)
        if n == 0 or read_joint_state(template) is None:
            return None
        cache: dict = {}
        read_joint_state(template, cache)               # its names end: cache[_LAST][1]
        names_end = cache[_LAST][1]
        offset = _align(names_end + 12, 8)
        end = offset + 8 * n
        if len(template) < end or _U32.unpack_from(template, names_end + 8)[0] != n:
            return None
        writer = cls(template[:end], n, offset)
        e = np.arange(1.0, n + 1.0) * 0.375
        got = deserialize_message(writer.fill(123, 456789, e), JointState)
        if (got.header.stamp.sec != 123 or got.header.stamp.nanosec != 456789 or
                list(got.name) != list(names) or list(got.effort) != e.tolist() or
                len(got.position) != 0 or len(got.velocity) != 0):
            return None
        return writer

    def fill(self, sec: int, nanosec: int, effort: np.ndarray) -> bytes:
        """The serialized message: stamp (s, ns) and the efforts (n,)."""
        _STAMP.pack_into(self._buf, 4, sec, nanosec)
        self._view[self._eff] = memoryview(np.ascontiguousarray(effort, dtype="<f8")).cast("B")
        return bytes(self._buf)
