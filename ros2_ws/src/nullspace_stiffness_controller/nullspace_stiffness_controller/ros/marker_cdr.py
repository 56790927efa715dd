"""visualization_msgs/MarkerArray of a marker scene as serialized CDR bytes (no message built).

``stiffness_markers`` carries ~12 markers with ~300 outline points at 10 Hz. Building the
Marker / Point messages in Python and rclpy's conversion of them to C cost ~1.1 ms per publish
(as much as the scene's maths), i.e. ~1-3 % of a core (issue 12). :func:`encode_markers` writes
the same message directly: the fields ``stiffness_markers.to_marker`` sets (header, ns, id,
type, action ADD, pose, scale, color, lifetime, frame_locked false, points, text), every other
field at its default (empty strings and sequences). The outline points are one float64 block
(geometry_msgs/Point is three float64: the (k, 3) array's bytes as they are).

CDR (XCDR1, little endian): the 4-byte encapsulation header 00 01 00 00, then each primitive
aligned to its size counted from the end of that header; a string is uint32 length (with the
NUL) + bytes + NUL; a sequence is uint32 count + elements; bool one byte. The node checks the
bytes against rclpy's deserialization of the same scene when it starts
(``StiffnessMarkers``); if they differ it publishes ordinary messages. Units as the messages'
(m, s, quaternion, RGBA in [0, 1]).
"""
from __future__ import annotations

import struct

import numpy as np

_ORIGIN = 4
_U32 = struct.Struct("<I")
_I32 = struct.Struct("<i")
_STAMP = struct.Struct("<iI")
_POSE_SCALE = struct.Struct("<10d")
_COLOR = struct.Struct("<4f")
_ZERO_STAMP = _STAMP.pack(0, 0)


class _Encoder:
    def __init__(self):
        self.buf = bytearray(b"\x00\x01\x00\x00")

    def align(self, size: int) -> None:
        pad = (-(len(self.buf) - _ORIGIN)) % size
        if pad:
            self.buf += b"\x00" * pad

    def u32(self, value: int) -> None:
        self.align(4)
        self.buf += _U32.pack(value)

    def string(self, data: bytes) -> None:
        self.u32(len(data) + 1)
        self.buf += data
        self.buf += b"\x00"

    def header(self, stamp: bytes, frame: bytes) -> None:
        self.align(4)
        self.buf += stamp
        self.string(frame)


def encode_markers(items, kinds: dict, frame_id: str, sec: int, nanosec: int,
                   lifetime: float) -> bytes:
    """The MarkerArray of scene ``items`` (marker_scene.SceneItem), stamped (sec, nanosec),
    in ``frame_id``, each living ``lifetime`` s; ``kinds`` maps an item kind to Marker.type."""
    enc = _Encoder()
    stamp = _STAMP.pack(sec, nanosec)
    frame = frame_id.encode()
    life_sec = int(lifetime)
    life = _STAMP.pack(life_sec, int(round((lifetime - life_sec) * 1e9)))
    enc.u32(len(items))
    for item in items:
        enc.header(stamp, frame)
        enc.string(item.ns.encode())
        enc.align(4)
        enc.buf += _I32.pack(int(item.id))
        enc.buf += _I32.pack(kinds[item.kind])
        enc.buf += _I32.pack(0)                        # action ADD
        enc.align(8)
        p, o, s = item.position, item.orientation, item.scale
        enc.buf += _POSE_SCALE.pack(float(p[0]), float(p[1]), float(p[2]), float(o[0]),
                                    float(o[1]), float(o[2]), float(o[3]), float(s[0]),
                                    float(s[1]), float(s[2]))
        c = item.color
        enc.buf += _COLOR.pack(float(c[0]), float(c[1]), float(c[2]), float(c[3]))
        enc.buf += life
        enc.buf += b"\x00"                             # frame_locked
        if item.points is not None and len(item.points):
            pts = np.ascontiguousarray(item.points, dtype="<f8")
            enc.u32(pts.shape[0])
            enc.align(8)
            enc.buf += pts.tobytes()
        else:
            enc.u32(0)
        enc.u32(0)                                     # colors
        enc.string(b"")                                # texture_resource
        enc.header(_ZERO_STAMP, b"")                   # texture: header, format, data
        enc.string(b"")
        enc.u32(0)
        enc.u32(0)                                     # uv_coordinates
        enc.string(item.text.encode())
        enc.string(b"")                                # mesh_resource
        enc.string(b"")                                # mesh_file: filename, data
        enc.u32(0)
        enc.buf += b"\x00"                             # mesh_use_embedded_materials
    return bytes(enc.buf)
