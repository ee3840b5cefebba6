"""Fast encoders for the ROS 2 CDR wire format of the messages vbvfe_ros records.

The bytes produced are what ``rclpy.serialization.serialize_message`` (Fast
CDR, XCDR1 little-endian) produces for the same message, except that padding
bytes are always zero (Fast CDR leaves them uninitialised):

* a 4-byte encapsulation header ``00 01 00 00`` (CDR, little endian);
* every primitive aligned to its own size, counted from the first byte after
  the encapsulation header;
* ``string``: ``uint32`` length including the terminating NUL, the UTF-8
  bytes, then NUL;
* unbounded sequences: ``uint32`` element count, then the elements;
* ``builtin_interfaces/Time``: ``int32 sec`` and ``uint32 nanosec``;
* no padding after the last field; a sequence of primitives that ends the
  message is aligned even when empty (Float64MultiArray: the length Fast CDR
  reports), a sequence of structs only if it has an element; an empty
  sequence followed by more fields is not aligned (JointState), which is
  where Fast CDR, rosbags and mcap_ros2 read the next field.

Each encoder returns ``bytes`` that can be written to an MCAP channel with
message encoding ``cdr`` or published as a serialized message.  Arrays go
through numpy views of one zero-filled buffer, so the cost does not grow with
per-field Python work (a 41-pose PoseArray takes a few microseconds).
"""

from __future__ import annotations

import struct
from collections.abc import Sequence
from functools import lru_cache

import numpy as np

__all__ = [
    "ENCAPSULATION_HEADER",
    "float64",
    "float64_multiarray",
    "joint_state",
    "pose_array",
    "pose_stamped",
    "split_stamp",
    "string",
    "wrench_stamped",
]

#: CDR little endian, options 0.
ENCAPSULATION_HEADER = b"\x00\x01\x00\x00"
_NS_PER_S = 1_000_000_000
_F8 = np.dtype("<f8")
_IDENTITY_XYZW = np.array([0.0, 0.0, 0.0, 1.0])

_pack_stamp = struct.Struct("<iI").pack_into
_pack_u32 = struct.Struct("<I").pack_into
_pack_f64 = struct.Struct("<4sd").pack


def _align(offset: int, size: int) -> int:
    return (offset + size - 1) & ~(size - 1)


def split_stamp(stamp_ns: int) -> tuple[int, int]:
    """``(sec, nanosec)`` of a ``builtin_interfaces/Time`` for integer nanoseconds.

    Negative times follow the ROS convention: -1.7 s is ``(-2, 300000000)``.
    """
    sec, nanosec = divmod(int(stamp_ns), _NS_PER_S)
    if not -(2**31) <= sec < 2**31:
        raise OverflowError(f"stamp {stamp_ns} ns does not fit builtin_interfaces/Time")
    return sec, nanosec


@lru_cache(maxsize=64)
def _header_layout(frame_id: str) -> tuple[bytes, int]:
    """Encapsulation + std_msgs/Header with a zero stamp, and its CDR end offset.

    Returns the bytes (stamp at buffer offsets 4..11, to be filled in) and
    the CDR offset (relative to the byte after the encapsulation header) just
    past the frame_id string.
    """
    raw = frame_id.encode("utf-8")
    if b"\x00" in raw:
        raise ValueError("frame_id must not contain NUL characters")
    # stamp: 8 bytes at CDR offset 0; frame_id length at 8, text at 12
    end = 12 + len(raw) + 1
    prefix = ENCAPSULATION_HEADER + bytes(8) + struct.pack("<I", len(raw) + 1) + raw + b"\x00"
    return prefix, end


def _as_rows(values, width: int, name: str) -> np.ndarray:
    arr = np.asarray(values, dtype=_F8)
    if arr.ndim == 1 and arr.size == width:
        arr = arr.reshape(1, width)
    if arr.ndim != 2 or arr.shape[1] != width:
        raise ValueError(f"{name} must have shape (n, {width}), got {np.shape(values)}")
    return arr


def _stamped_fixed(stamp_ns: int, frame_id: str, n_doubles: int) -> tuple[bytearray, np.ndarray]:
    """Buffer for Header followed by ``n_doubles`` contiguous float64 values."""
    prefix, end = _header_layout(frame_id)
    data_at = _align(end, 8)
    buf = bytearray(4 + data_at + 8 * n_doubles)
    buf[: len(prefix)] = prefix
    sec, nanosec = split_stamp(stamp_ns)
    _pack_stamp(buf, 4, sec, nanosec)
    view = np.frombuffer(buf, dtype=_F8, count=n_doubles, offset=4 + data_at)
    return buf, view


def pose_array(stamp_ns: int, frame_id: str, positions, orientations=None) -> bytes:
    """CDR bytes of a ``geometry_msgs/msg/PoseArray``.

    :param stamp_ns: header stamp as integer nanoseconds.
    :param frame_id: header frame id.
    :param positions: array-like of shape ``(n, 3)``: x, y, z of each pose.
    :param orientations: array-like of shape ``(n, 4)`` as quaternions
        ``x, y, z, w``, or ``(4,)`` for one orientation shared by all poses,
        or ``None`` for the identity.
    """
    pos = _as_rows(positions, 3, "positions")
    n = pos.shape[0]
    prefix, end = _header_layout(frame_id)
    count_at = _align(end, 4)
    # Fast CDR aligns a sequence of structs only when it serializes the first
    # element (an empty float64[] is still aligned, see float64_multiarray).
    data_at = _align(count_at + 4, 8) if n else count_at + 4
    buf = bytearray(4 + data_at + 56 * n)
    buf[: len(prefix)] = prefix
    sec, nanosec = split_stamp(stamp_ns)
    _pack_stamp(buf, 4, sec, nanosec)
    _pack_u32(buf, 4 + count_at, n)
    if n:
        poses = np.frombuffer(buf, dtype=_F8, count=7 * n, offset=4 + data_at).reshape(n, 7)
        poses[:, :3] = pos
        if orientations is None:
            poses[:, 3:] = _IDENTITY_XYZW
        else:
            quat = np.asarray(orientations, dtype=_F8)
            if quat.shape not in ((n, 4), (4,)):
                raise ValueError(
                    f"orientations must have shape ({n}, 4) or (4,), got {quat.shape}"
                )
            poses[:, 3:] = quat
    return bytes(buf)


def pose_stamped(stamp_ns: int, frame_id: str, position, orientation=None) -> bytes:
    """CDR bytes of a ``geometry_msgs/msg/PoseStamped``.

    ``position`` is ``(3,)``; ``orientation`` is ``(4,)`` as ``x, y, z, w``
    (``None``: identity).
    """
    buf, view = _stamped_fixed(stamp_ns, frame_id, 7)
    view[:3] = _vector(position, 3, "position")
    view[3:] = _IDENTITY_XYZW if orientation is None else _vector(orientation, 4, "orientation")
    return bytes(buf)


def wrench_stamped(stamp_ns: int, frame_id: str, force, torque=None) -> bytes:
    """CDR bytes of a ``geometry_msgs/msg/WrenchStamped``.

    ``force`` and ``torque`` are ``(3,)`` (``torque=None``: zero).
    """
    buf, view = _stamped_fixed(stamp_ns, frame_id, 6)
    view[:3] = _vector(force, 3, "force")
    if torque is not None:
        view[3:] = _vector(torque, 3, "torque")
    return bytes(buf)


def _vector(values, size: int, name: str) -> np.ndarray:
    arr = np.asarray(values, dtype=_F8).reshape(-1)
    if arr.size != size:
        raise ValueError(f"{name} must have {size} elements, got {np.shape(values)}")
    return arr


def _label_text(label) -> str:
    if isinstance(label, str):
        return label
    return ",".join(str(item) for item in label)


@lru_cache(maxsize=64)
def _layout_bytes(dims: tuple[tuple[str, int, int], ...], data_offset: int) -> bytes:
    """CDR of a std_msgs/MultiArrayLayout starting at CDR offset 0."""
    out = bytearray(struct.pack("<I", len(dims)))
    for label, size, stride in dims:
        raw = label.encode("utf-8")
        if b"\x00" in raw:
            raise ValueError("labels must not contain NUL characters")
        out += struct.pack("<I", len(raw) + 1) + raw + b"\x00"
        out += bytes(_align(len(out), 4) - len(out))
        out += struct.pack("<II", size, stride)
    out += struct.pack("<I", data_offset)
    return bytes(out)


def float64_multiarray(
    data,
    label: str | Sequence[str] = "",
    dims: Sequence[tuple[str, int, int]] | None = None,
    data_offset: int = 0,
) -> bytes:
    """CDR bytes of a ``std_msgs/msg/Float64MultiArray``.

    :param data: 1-D array-like of the values.
    :param label: label of the single layout dimension (size ``n``, stride
        ``n``).  A sequence of strings is joined with commas, which is the
        convention for naming each entry, e.g. ``"L_A,L_B,alpha,sigma_star,dt"``.
    :param dims: explicit layout dimensions as ``(label, size, stride)``
        tuples, outermost first; overrides ``label``.
    :param data_offset: ``layout.data_offset``.
    """
    values = np.asarray(data, dtype=_F8).reshape(-1)
    n = values.size
    if dims is None:
        dims_key: tuple[tuple[str, int, int], ...] = ((_label_text(label), n, n),)
    else:
        dims_key = tuple((_label_text(lbl), int(size), int(stride)) for lbl, size, stride in dims)
    layout = _layout_bytes(dims_key, int(data_offset))
    # layout ends 4-aligned (it ends with uint32 data_offset).  The float64
    # data is aligned to 8 even when empty, as Fast CDR does.
    count_at = len(layout)
    data_at = _align(count_at + 4, 8)
    buf = bytearray(4 + data_at + 8 * n)
    buf[:4] = ENCAPSULATION_HEADER
    buf[4 : 4 + count_at] = layout
    _pack_u32(buf, 4 + count_at, n)
    if n:
        np.frombuffer(buf, dtype=_F8, count=n, offset=4 + data_at)[:] = values
    return bytes(buf)


def float64(value: float) -> bytes:
    """CDR bytes of a ``std_msgs/msg/Float64``."""
    return _pack_f64(ENCAPSULATION_HEADER, float(value))


def string(text: str) -> bytes:
    """CDR bytes of a ``std_msgs/msg/String``."""
    raw = str(text).encode("utf-8")
    if b"\x00" in raw:
        raise ValueError("a std_msgs/String must not contain NUL characters")
    return ENCAPSULATION_HEADER + struct.pack("<I", len(raw) + 1) + raw + b"\x00"


def _float64_sequence(buf: bytearray, values: np.ndarray) -> None:
    """Append a ``float64[]`` at the end of ``buf``: the count aligned to 4, the data to 8.
    An empty sequence is not aligned: Fast CDR reads the next field right after its count
    (its serializer pads there, but it reports the padded size, not what it wrote)."""
    buf += bytes(_align(len(buf) - 4, 4) - (len(buf) - 4))
    buf += struct.pack("<I", values.size)
    if values.size:
        buf += bytes(_align(len(buf) - 4, 8) - (len(buf) - 4))
        buf += values.astype(_F8, copy=False).tobytes()


def joint_state(stamp_ns: int, frame_id: str, names: Sequence[str], position=(),
                velocity=(), effort=()) -> bytes:
    """CDR bytes of a ``sensor_msgs/msg/JointState``.

    :param names: the joints' names (``string[] name``).
    :param position, velocity, effort: 1-D array-likes, each as long as ``names`` or empty
        (the message's convention for a field a joint does not report).
    """
    prefix, _ = _header_layout(frame_id)
    buf = bytearray(prefix)
    sec, nanosec = split_stamp(stamp_ns)
    _pack_stamp(buf, 4, sec, nanosec)
    names = [str(n) for n in names]
    buf += bytes(_align(len(buf) - 4, 4) - (len(buf) - 4))
    buf += struct.pack("<I", len(names))
    for name in names:
        raw = name.encode("utf-8")
        if b"\x00" in raw:
            raise ValueError("joint names must not contain NUL characters")
        buf += bytes(_align(len(buf) - 4, 4) - (len(buf) - 4))
        buf += struct.pack("<I", len(raw) + 1) + raw + b"\x00"
    for field, values in (("position", position), ("velocity", velocity), ("effort", effort)):
        arr = np.asarray(values, dtype=_F8).reshape(-1)
        if arr.size not in (0, len(names)):
            raise ValueError(f"{field} must have {len(names)} entries (one a joint) or none, "
                             f"got {arr.size}")
        _float64_sequence(buf, arr)
    return bytes(buf)
