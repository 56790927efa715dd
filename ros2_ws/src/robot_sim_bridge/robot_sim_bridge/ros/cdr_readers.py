"""sensor_msgs/JointState read from its serialized CDR bytes (a raw take; no rclpy, no message).

A take that builds a Python JointState costs ~14 us (Header, Time, a list of names, three
array.array), a raw take of the bytes ~2 us (scripts/bench_bridge.py, issue 12). The bridge takes
joint_commands raw and reads them here:

    read_joint_state(raw, cache) -> JointStateView(stamp_ns, names, position, velocity) | None

- stamp_ns = sec * 1e9 + nanosec [ns] (sec int32, nanosec uint32);
- names: a tuple of str, decoded once per distinct (frame_id, names) bytes: the bytes from the
  end of the stamp to the position count are compared with the previous message's (one slice
  comparison), so a stream of commands with the same names parses only stamp and arrays;
- position [rad] / velocity [rad/s]: tuples of float (effort is not read).

CDR (XCDR1, little endian): 4-byte encapsulation header (00 01 = CDR_LE), then each primitive
aligned to its size counted from the end of that header; a string is uint32 length (with the
NUL) + bytes; a sequence is uint32 count + elements. Returns None for anything else (big endian,
truncated, inconsistent lengths): the caller then deserializes it with rclpy.
"""
from __future__ import annotations

import struct
import sys
from typing import NamedTuple

_LE_CDR = (b"\x00\x01", b"\x00\x03")    # CDR_LE, PL_CDR_LE encapsulation identifiers
_U32 = struct.Struct("<I")
_STAMP = struct.Struct("<iI")
_ORIGIN = 4                             # alignment is counted from the end of the header
_NAMES_AT = 12                          # after the encapsulation header and the stamp
_NS = 1_000_000_000


class JointStateView(NamedTuple):
    stamp_ns: int
    names: tuple
    position: tuple
    velocity: tuple


def _align(offset: int, size: int) -> int:
    return offset + (-(offset - _ORIGIN)) % size


def _names(raw: bytes) -> tuple[tuple, int] | None:
    """(names, offset of the position count) parsed from the frame_id and the names."""
    (length,) = _U32.unpack_from(raw, _NAMES_AT)              # header.frame_id
    o = _align(_NAMES_AT + 4 + length, 4)
    (count,) = _U32.unpack_from(raw, o)
    o += 4
    names = []
    for _ in range(count):
        o = _align(o, 4)
        (length,) = _U32.unpack_from(raw, o)
        if length < 1 or o + 4 + length > len(raw):
            return None
        names.append(raw[o + 4:o + 3 + length].decode())
        o += 4 + length
    return tuple(names), _align(o, 4)


def _doubles(raw: bytes, o: int) -> tuple[tuple, int] | None:
    """(values, offset after them) of a float64 sequence whose count is at ``o``."""
    (count,) = _U32.unpack_from(raw, o)
    o += 4
    if count:
        o = _align(o, 8)
    end = o + 8 * count
    if end > len(raw):
        return None
    return struct.unpack_from(f"<{count}d", raw, o), end


class NamesCache:
    """The names of the previous message and where they end (one per reader)."""

    __slots__ = ("prefix", "names", "end")

    def __init__(self):
        self.prefix = b""
        self.names: tuple = ()
        self.end = 0


def read_joint_state(raw: bytes, cache: NamesCache | None = None) -> JointStateView | None:
    """The stamp, names, positions and velocities of a serialized JointState, or None."""
    try:
        if raw[:2] not in _LE_CDR or sys.byteorder != "little":
            return None
        sec, nanosec = _STAMP.unpack_from(raw, 4)
        if cache is not None and cache.end and raw[_NAMES_AT:cache.end] == cache.prefix:
            names, o = cache.names, cache.end
        else:
            parsed = _names(raw)
            if parsed is None:
                return None
            names, o = parsed
            if cache is not None:
                cache.prefix, cache.names, cache.end = raw[_NAMES_AT:o], names, o
        got = _doubles(raw, o)
        if got is None:
            return None
        position, o = got
        got = _doubles(raw, _align(o, 4))
        if got is None:
            return None
        velocity, _ = got
    except (struct.error, UnicodeDecodeError, ValueError):
        return None
    return JointStateView(sec * _NS + nanosec, names, position, velocity)
