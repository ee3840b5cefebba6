"""Read MCAP recordings back, tolerating files cut short by a crash.

Messages are decoded with ``mcap_ros2``'s decoder from the schemas stored in
the file, so no ROS 2 installation is needed.  The file is read sequentially
(like ``mcap``'s streaming reader), which works whether or not it has a
summary section: if it ends early (process killed, disk full) or a record is
damaged, a :class:`TruncatedRecordingWarning` is issued and everything up to
the last complete record (for chunked files: the last complete chunk) is
returned.  Every reader takes an ``.mcap`` file or a rosbag2 directory (its
``.mcap``, :func:`mcap_file`).
"""

from __future__ import annotations

import os
import warnings
from collections import defaultdict
from dataclasses import dataclass
from typing import IO, Any, Iterator

import numpy as np
from mcap.exceptions import EndOfFile
from mcap.records import Channel, Message, Metadata, Schema
from mcap.stream_reader import StreamReader
from mcap_ros2.decoder import DecoderFactory

__all__ = [
    "ChannelInfo",
    "TETHER_TOPICS",
    "TruncatedRecordingWarning",
    "read_channels",
    "read_messages",
    "read_metadata",
    "tether_arrays",
    "winch_track",
]

#: Topics :func:`tether_arrays` reads, by the key of the array they fill.
TETHER_TOPICS = {
    "nodes": "/tether/nodes",
    "tension": "/tether/tension",
    "top_force": "/tether/top_force",
    "boundary": "/tether/boundary",
    "bodies": "/tether/bodies",
}

#: the winch's state (sensor_msgs/JointState of the joint "winch": length out, payout speed,
#: the line's tension at the drum) and its clamp events (std_msgs/String "t kind text")
WINCH_STATE = "/winch/state"
WINCH_EVENTS = "/winch/events"

_BOUNDARY_WIDTH = 8
#: the topics whose message length follows the element count, which a winch changes during a
#: run: their rows are padded with NaN to the longest (the other topics keep one length)
_VARIABLE = ("nodes", "tension")


class TruncatedRecordingWarning(RuntimeWarning):
    """The recording ended early or is damaged; only its first part was read."""


@dataclass(frozen=True)
class ChannelInfo:
    topic: str
    schema_name: str
    schema_encoding: str
    message_encoding: str
    message_count: int


class _ExactReads:
    """File wrapper whose short reads raise EndOfFile.

    mcap's stream reader accepts short reads inside a record, which would
    turn a chunk cut in the middle into garbage; this makes it stop instead.
    """

    def __init__(self, stream: IO[bytes]) -> None:
        self._stream = stream

    def read(self, size: int = -1) -> bytes:
        data = self._stream.read(size)
        if size is not None and size > 0 and len(data) != size:
            raise EndOfFile()
        return data


def _iter_records(path: str | os.PathLike) -> Iterator[Any]:
    """Records of the file (an .mcap, or a rosbag2 directory's: mcap_file) in order; warns
    and stops at a truncation."""
    path = mcap_file(path)
    with open(path, "rb") as fh:
        reader = StreamReader(_ExactReads(fh), validate_crcs=True)
        count = 0
        try:
            # StreamReader stops after the Footer record (and end magic)
            for record in reader.records:
                count += 1
                yield record
        except Exception as exc:  # noqa: BLE001 - any damage ends the readable part
            detail = f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
            warnings.warn(
                f"{path}: recording is truncated or damaged after {count} records "
                f"({detail}); returning what was read",
                TruncatedRecordingWarning,
                stacklevel=3,
            )
            return


def _iter_raw(
    path: str | os.PathLike, topics: set[str] | None
) -> Iterator[tuple[Channel, Schema | None, Message]]:
    """``(channel, schema, message)`` for each message record, in file order."""
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    for record in _iter_records(path):
        if isinstance(record, Message):
            channel = channels.get(record.channel_id)
            if channel is None:
                raise ValueError(f"{os.fspath(path)}: message on unknown channel {record.channel_id}")
            if topics is None or channel.topic in topics:
                yield channel, schemas.get(channel.schema_id), record
        elif isinstance(record, Channel):
            channels[record.id] = record
        elif isinstance(record, Schema):
            schemas[record.id] = record


def _sorted_by_time(out: dict[str, list[tuple[int, Any]]]) -> dict[str, list[tuple[int, Any]]]:
    for items in out.values():
        items.sort(key=lambda item: item[0])  # stable: equal times keep file order
    return dict(out)


def read_messages(
    path: str | os.PathLike,
    topics: list[str] | tuple[str, ...] | set[str] | None = None,
) -> dict[str, list[tuple[int, Any]]]:
    """Decode all messages of a recording.

    :param path: the ``.mcap`` file (or a rosbag2 directory).
    :param topics: only these topics (default: all).
    :returns: ``{topic: [(log_time_ns, message), ...]}`` sorted by log time
        (stable, so messages with equal times keep file order).  Messages
        are ``mcap_ros2`` dynamic objects with attribute access
        (``msg.header.stamp.sec``, ``msg.poses[0].position.x``).  A message
        with no ROS 2 schema is returned as its raw bytes.
    """
    factory = DecoderFactory()
    decoders: dict[int, Any] = {}
    out: dict[str, list[tuple[int, Any]]] = defaultdict(list)
    for channel, schema, message in _iter_raw(path, None if topics is None else set(topics)):
        decoder = decoders.get(channel.id)
        if decoder is None:
            decoder = factory.decoder_for(channel.message_encoding, schema) or bytes
            decoders[channel.id] = decoder
        out[channel.topic].append((message.log_time, decoder(message.data)))
    return _sorted_by_time(out)


def read_metadata(path: str | os.PathLike) -> dict[str, dict[str, str]]:
    """All Metadata records as ``{name: {key: value}}`` (a later record of
    the same name replaces an earlier one)."""
    out: dict[str, dict[str, str]] = {}
    for record in _iter_records(path):
        if isinstance(record, Metadata):
            out[record.name] = dict(record.metadata)
    return out


def read_channels(path: str | os.PathLike) -> dict[str, ChannelInfo]:
    """Topic, schema and encodings of every channel, with message counts."""
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    counts: dict[int, int] = defaultdict(int)
    for record in _iter_records(path):
        if isinstance(record, Message):
            counts[record.channel_id] += 1
        elif isinstance(record, Channel):
            channels[record.id] = record
        elif isinstance(record, Schema):
            schemas[record.id] = record
    out = {}
    for cid, ch in channels.items():
        schema = schemas.get(ch.schema_id)
        out[ch.topic] = ChannelInfo(
            topic=ch.topic,
            schema_name=schema.name if schema else "",
            schema_encoding=schema.encoding if schema else "",
            message_encoding=ch.message_encoding,
            message_count=counts.get(cid, 0),
        )
    return out


# -- fast numpy views of the CDR of the tether topics -------------------------
# Used by tether_arrays; each returns None when the bytes are not little-endian
# plain CDR, in which case the mcap_ros2 decoder is used instead.

_U32 = np.dtype("<u4")
_F8 = np.dtype("<f8")


def _align(offset: int, size: int) -> int:
    return (offset + size - 1) & ~(size - 1)


def _is_cdr_le(data: bytes) -> bool:
    return data[:2] == b"\x00\x01"


def _after_header(data: bytes) -> int:
    """CDR offset just past a leading std_msgs/Header."""
    (n_chars,) = np.frombuffer(data, _U32, 1, 4 + 8)
    return 12 + int(n_chars)


def _fast_pose_array(data: bytes):
    if not _is_cdr_le(data):
        return None
    count_at = _align(_after_header(data), 4)
    (n,) = np.frombuffer(data, _U32, 1, 4 + count_at)
    if n == 0:
        return np.zeros(0)
    poses = np.frombuffer(data, _F8, 7 * int(n), 4 + _align(count_at + 4, 8)).reshape(-1, 7)
    return poses[:, :3].reshape(-1)


def _fast_wrench_force(data: bytes):
    if not _is_cdr_le(data):
        return None
    return np.frombuffer(data, _F8, 3, 4 + _align(_after_header(data), 8))


def _fast_f64_multiarray(data: bytes):
    if not _is_cdr_le(data):
        return None
    (n_dims,) = np.frombuffer(data, _U32, 1, 4)
    offset = 4
    for _ in range(int(n_dims)):
        (n_chars,) = np.frombuffer(data, _U32, 1, 4 + offset)
        offset = _align(offset + 4 + int(n_chars), 4) + 8  # label, size, stride
    offset += 4  # data_offset
    (n,) = np.frombuffer(data, _U32, 1, 4 + offset)
    if n == 0:
        return np.zeros(0)
    return np.frombuffer(data, _F8, int(n), 4 + _align(offset + 4, 8))


def _label_list(data: bytes) -> list[str]:
    """Labels of the first layout dimension of a Float64MultiArray, split at commas."""
    (n_dims,) = np.frombuffer(data, _U32, 1, 4)
    if n_dims == 0:
        return []
    (n_chars,) = np.frombuffer(data, _U32, 1, 8)
    label = bytes(data[12 : 12 + int(n_chars) - 1]).decode("utf-8")
    return label.split(",") if label else []


_FAST = {
    "nodes": ("geometry_msgs/msg/PoseArray", _fast_pose_array,
              lambda m: [c for p in m.poses for c in (p.position.x, p.position.y, p.position.z)]),
    "tension": ("std_msgs/msg/Float64MultiArray", _fast_f64_multiarray, lambda m: m.data),
    "top_force": ("geometry_msgs/msg/WrenchStamped", _fast_wrench_force,
                  lambda m: (m.wrench.force.x, m.wrench.force.y, m.wrench.force.z)),
    "boundary": ("std_msgs/msg/Float64MultiArray", _fast_f64_multiarray, lambda m: m.data),
    "bodies": ("std_msgs/msg/Float64MultiArray", _fast_f64_multiarray, lambda m: m.data),
}


def tether_arrays(path: str | os.PathLike) -> dict[str, Any]:
    """The tether state of a recording as numpy arrays, one row per sample.

    Samples are the distinct log times found on any of :data:`TETHER_TOPICS`;
    a topic without a message at a sample's log time gets NaN there.  The
    file may be truncated (see :func:`read_messages`).

    :returns: dict with

        * ``t`` (n,) seconds (log time / 1e9), ``log_time_ns`` (n,) int64;
        * ``nodes`` (n, n_nodes, 3) from ``/tether/nodes`` (PoseArray positions);
        * ``tension`` (n, n_el) from ``/tether/tension`` (Float64MultiArray);
          with a winch the node and element counts change during a run: each row holds its
          sample's nodes (elements) first, padded with NaN to the largest count (``bodies``
          says how many: N_A + N_B elements, one node more);
        * ``top_force`` (n, 3) from ``/tether/top_force`` (WrenchStamped force);
        * ``boundary`` (n, 8) from ``/tether/boundary`` (Float64MultiArray): L_A, L_B,
          alpha, sigma_star, dt, junction_offset, length_out, payout_speed (6 columns in
          recordings made before the winch);
        * ``bodies`` (n, 2) from ``/tether/bodies``: element counts (N_A, N_B), which change
          when a body vanishes, returns or takes elements (NaN where not recorded);
        * ``boundary_labels`` / ``tension_labels``: the first layout
          dimension's label split at commas (empty list if none).
    """
    key_of = {topic: key for key, topic in TETHER_TOPICS.items()}
    raw: dict[str, list[tuple[int, Any]]] = defaultdict(list)
    factory = DecoderFactory()
    labels = {"tension": [], "boundary": []}
    for channel, schema, message in _iter_raw(path, set(key_of)):
        key = key_of[channel.topic]
        expected_type, fast, slow = _FAST[key]
        if schema is None or schema.name != expected_type:
            raise ValueError(
                f"{channel.topic}: expected {expected_type}, found {schema.name if schema else 'no schema'}"
            )
        data = message.data
        row = fast(data) if channel.message_encoding == "cdr" else None
        if row is None:
            decoder = factory.decoder_for(channel.message_encoding, schema)
            if decoder is None:
                raise ValueError(f"{channel.topic}: cannot decode {channel.message_encoding!r} messages")
            msg = decoder(data)
            row = slow(msg)
            if key in labels and not raw[key]:
                dims = msg.layout.dim
                labels[key] = dims[0].label.split(",") if dims and dims[0].label else []
        elif key in labels and not raw[key]:
            labels[key] = _label_list(data)
        raw[key].append((message.log_time, np.asarray(row, dtype=float)))
    raw = _sorted_by_time(raw)

    times = sorted({t for items in raw.values() for t, _ in items})
    index = {t: i for i, t in enumerate(times)}
    n = len(times)

    def fill(key: str, default_width: int) -> np.ndarray:
        items = raw.get(key, [])
        widths = {row.shape[0] for _, row in items}
        width = (max(widths) if key in _VARIABLE else items[0][1].shape[0]) if items \
            else default_width
        out = np.full((n, width), np.nan)
        for t, row in items:
            if row.shape[0] != width and key not in _VARIABLE:
                raise ValueError(
                    f"{TETHER_TOPICS[key]}: message length changed from {width} to {row.shape[0]}"
                )
            out[index[t], :row.shape[0]] = row
        return out

    nodes = fill("nodes", 0)
    log_time_ns = np.asarray(times, dtype=np.int64)
    return {
        "t": log_time_ns.astype(float) * 1e-9,
        "log_time_ns": log_time_ns,
        "nodes": nodes.reshape(n, nodes.shape[1] // 3, 3),
        "tension": fill("tension", 0),
        "top_force": fill("top_force", 3),
        "boundary": fill("boundary", _BOUNDARY_WIDTH),
        "bodies": fill("bodies", 2),               # (N_A, N_B); NaN in older recordings
        "boundary_labels": labels["boundary"],
        "tension_labels": labels["tension"],
    }


def pose_track(path: str | os.PathLike, topic: str = "/drone/pose"):
    """(log_time_ns (n,), positions (n, 3)) of the geometry_msgs/msg/PoseStamped messages on
    `topic`, sorted by log time; empty arrays if there are none."""
    factory = DecoderFactory()
    rows = []
    for channel, schema, message in _iter_raw(path, {topic}):
        data = message.data
        if channel.message_encoding == "cdr" and _is_cdr_le(data):
            xyz = np.frombuffer(data, _F8, 3, 4 + _align(_after_header(data), 8))
        else:
            msg = factory.decoder_for(channel.message_encoding, schema)(data)
            xyz = (msg.pose.position.x, msg.pose.position.y, msg.pose.position.z)
        rows.append((message.log_time, np.asarray(xyz, dtype=float)))
    rows.sort(key=lambda r: r[0])
    if not rows:
        return np.zeros(0, dtype=np.int64), np.zeros((0, 3))
    return (np.array([r[0] for r in rows], dtype=np.int64), np.array([r[1] for r in rows]))



def _fast_joint_state(data: bytes):
    """(names, position, velocity, effort) of the CDR of a sensor_msgs/msg/JointState, or
    None when the bytes are not little-endian plain CDR."""
    if not _is_cdr_le(data):
        return None
    offset = _align(_after_header(data), 4)
    (n_names,) = np.frombuffer(data, _U32, 1, 4 + offset)
    offset += 4
    names = []
    for _ in range(int(n_names)):
        offset = _align(offset, 4)
        (n_chars,) = np.frombuffer(data, _U32, 1, 4 + offset)
        names.append(bytes(data[4 + offset + 4: 4 + offset + 3 + int(n_chars)]).decode("utf-8"))
        offset += 4 + int(n_chars)
    arrays = []
    for _ in range(3):
        offset = _align(offset, 4)
        (n,) = np.frombuffer(data, _U32, 1, 4 + offset)
        offset += 4
        if n == 0:                      # an empty sequence is not aligned (cdr.joint_state)
            arrays.append(np.zeros(0))
            continue
        offset = _align(offset, 8)
        arrays.append(np.frombuffer(data, _F8, int(n), 4 + offset))
        offset += 8 * int(n)
    return (names, *arrays)


def parse_event(text: str) -> tuple[float, str, str]:
    """(t, kind, text) of a /winch/events message's data "t kind text"."""
    t, kind, words = (text.split(" ", 2) + ["", ""])[:3]
    return float(t), kind, words


def winch_track(path: str | os.PathLike, joint: str = "winch") -> dict[str, Any]:
    """The drum of a recording: ``/winch/state`` as arrays, one row per message sorted by log
    time, and the clamp events of ``/winch/events``.

    :returns: dict with ``t`` (n,) s and ``log_time_ns`` (n,), ``length_out`` (m),
        ``payout_speed`` (m/s, + pays out) and ``tension`` (N, the line's at the drum: the
        effort) of joint `joint`; ``events``: [(t, kind, text)] in log-time order.  Empty
        arrays and no events for a recording without them.
    """
    factory = DecoderFactory()
    rows, events = [], []
    for channel, schema, message in _iter_raw(path, {WINCH_STATE, WINCH_EVENTS}):
        data = message.data
        if channel.topic == WINCH_EVENTS:
            if channel.message_encoding == "cdr" and _is_cdr_le(data):
                (n_chars,) = np.frombuffer(data, _U32, 1, 4)
                text = bytes(data[8: 7 + int(n_chars)]).decode("utf-8")
            else:
                text = factory.decoder_for(channel.message_encoding, schema)(data).data
            events.append((message.log_time, parse_event(text)))
            continue
        fields = _fast_joint_state(data) if channel.message_encoding == "cdr" else None
        if fields is None:
            msg = factory.decoder_for(channel.message_encoding, schema)(data)
            fields = (list(msg.name), msg.position, msg.velocity, msg.effort)
        names, position, velocity, effort = fields
        if joint not in names:
            raise ValueError(f"{WINCH_STATE}: no joint {joint!r} (names {names})")
        k = names.index(joint)
        rows.append((message.log_time, [np.asarray(a, dtype=float)[k] if len(a) else np.nan
                                        for a in (position, velocity, effort)]))
    rows.sort(key=lambda r: r[0])
    events.sort(key=lambda e: e[0])
    log_time_ns = np.array([r[0] for r in rows], dtype=np.int64)
    values = np.array([r[1] for r in rows], dtype=float).reshape(-1, 3)
    return {"t": log_time_ns.astype(float) * 1e-9, "log_time_ns": log_time_ns,
            "length_out": values[:, 0], "payout_speed": values[:, 1], "tension": values[:, 2],
            "events": [e for _, e in events]}


def mcap_file(path: str | os.PathLike) -> str:
    """The MCAP file of a recording: the path itself, or the (first) .mcap of a rosbag2
    directory."""
    path = os.fspath(path)
    if os.path.isdir(path):
        files = sorted(f for f in os.listdir(path) if f.endswith(".mcap"))
        if not files:
            raise FileNotFoundError(f"{path}: a directory without an .mcap file")
        return os.path.join(path, files[0])
    return path


def raw_messages(
    path: str | os.PathLike, topics: list[str] | tuple[str, ...] | set[str] | None = None
) -> list[tuple[int, str, bytes]]:
    """``[(log_time_ns, topic, cdr_bytes), ...]`` in file order (the order they were written,
    for a node's inputs the order they were received) from a ``.mcap`` or a rosbag2 directory."""
    wanted = None if topics is None else set(topics)
    return [(m.log_time, c.topic, bytes(m.data)) for c, _, m in _iter_raw(path, wanted)]
