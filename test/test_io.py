"""Tests of the ROS-free MCAP I/O layer (vbvfe_ros.io)."""

from __future__ import annotations

import io
import os
import signal
import subprocess
import sys
import textwrap
import timeit
import warnings
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

from vbvfe_ros.io import (
    McapRecorder,
    TruncatedRecordingWarning,
    cdr,
    read_channels,
    read_messages,
    read_metadata,
    schema_text,
    supported_types,
    tether_arrays,
    winch_track,
)
from vbvfe_ros.io.msgdefs import MSG_TEXTS, SEPARATOR, dependencies

REPO_ROOT = Path(__file__).resolve().parents[1]

T0 = 1_700_000_000_123_456_789  # an epoch time in ns, with a nanosecond part
BOUNDARY_LABELS = ["L_A", "L_B", "alpha", "sigma_star", "dt"]


# ---------------------------------------------------------------------------
# helpers


def _sample_messages():
    """(topic, type, bytes, log_time, expected-values) for every encoder."""
    rng = np.random.default_rng(7)
    positions = rng.normal(size=(41, 3))
    quats = rng.normal(size=(41, 4))
    quats /= np.linalg.norm(quats, axis=1, keepdims=True)
    tension = rng.uniform(10.0, 20.0, size=40)
    return {
        "positions": positions,
        "quats": quats,
        "tension": tension,
        "messages": [
            ("/tether/nodes", "geometry_msgs/msg/PoseArray",
             cdr.pose_array(T0, "world", positions, quats), T0),
            ("/drone/pose", "geometry_msgs/msg/PoseStamped",
             cdr.pose_stamped(T0 + 1, "map", [1.0, -2.0, 3.5], [0.0, 0.0, 0.6, 0.8]), T0 + 1),
            ("/tether/top_force", "geometry_msgs/msg/WrenchStamped",
             cdr.wrench_stamped(T0 + 2, "drone", [0.5, -1.5, 42.0], [1e-3, 2e-3, -3e-3]), T0 + 2),
            ("/tether/tension", "std_msgs/msg/Float64MultiArray",
             cdr.float64_multiarray(tension, "tension"), T0 + 3),
            ("/tether/boundary", "std_msgs/msg/Float64MultiArray",
             cdr.float64_multiarray([30.0, 5.0, 0.1, 1.5e6, 1e-4], BOUNDARY_LABELS), T0 + 4),
            ("/tether/energy", "std_msgs/msg/Float64", cdr.float64(-12.25), T0 + 5),
            ("/winch/state", "sensor_msgs/msg/JointState",
             cdr.joint_state(T0 + 6, "world", ["winch"], [4.25], [-0.5], [5.125]), T0 + 6),
            ("/winch/events", "std_msgs/msg/String",
             cdr.string("12.500000 max_length stops at 20 m"), T0 + 7),
        ],
    }


def _write_samples(target):
    sample = _sample_messages()
    with McapRecorder(target) as rec:
        rec.add_metadata("scenario", {"name": "unit", "alpha": 0.1, "n_el": 40})
        for topic, type_name, data, log_time in sample["messages"]:
            rec.write(topic, type_name, data, log_time)
    return sample


def _check_decoded(get, sample):
    """Check decoded messages; ``get(topic)`` returns the one message object."""
    pa = get("/tether/nodes")
    assert pa.header.frame_id == "world"
    assert (pa.header.stamp.sec, pa.header.stamp.nanosec) == (1_700_000_000, 123_456_789)
    assert len(pa.poses) == 41
    got = np.array([[p.position.x, p.position.y, p.position.z] for p in pa.poses])
    np.testing.assert_array_equal(got, sample["positions"])
    got_q = np.array(
        [[p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w] for p in pa.poses]
    )
    np.testing.assert_array_equal(got_q, sample["quats"])

    ps = get("/drone/pose")
    assert ps.header.frame_id == "map"
    assert (ps.header.stamp.sec, ps.header.stamp.nanosec) == (1_700_000_000, 123_456_790)
    assert (ps.pose.position.x, ps.pose.position.y, ps.pose.position.z) == (1.0, -2.0, 3.5)
    assert (ps.pose.orientation.z, ps.pose.orientation.w) == (0.6, 0.8)

    ws = get("/tether/top_force")
    assert ws.header.frame_id == "drone"
    assert ws.header.stamp.nanosec == 123_456_791
    assert (ws.wrench.force.x, ws.wrench.force.y, ws.wrench.force.z) == (0.5, -1.5, 42.0)
    assert (ws.wrench.torque.x, ws.wrench.torque.y, ws.wrench.torque.z) == (1e-3, 2e-3, -3e-3)

    fa = get("/tether/tension")
    np.testing.assert_array_equal(np.asarray(fa.data), sample["tension"])
    assert len(fa.layout.dim) == 1
    dim = fa.layout.dim[0]
    assert (dim.label, dim.size, dim.stride, fa.layout.data_offset) == ("tension", 40, 40, 0)

    fb = get("/tether/boundary")
    assert fb.layout.dim[0].label == "L_A,L_B,alpha,sigma_star,dt"
    assert list(fb.data) == [30.0, 5.0, 0.1, 1.5e6, 1e-4]

    assert get("/tether/energy").data == -12.25

    js = get("/winch/state")
    assert js.header.frame_id == "world" and js.header.stamp.nanosec == 123_456_795
    assert list(js.name) == ["winch"]
    assert (list(js.position), list(js.velocity), list(js.effort)) == ([4.25], [-0.5], [5.125])

    assert get("/winch/events").data == "12.500000 max_length stops at 20 m"


EXPECTED_SCHEMAS = {
    "/tether/nodes": "geometry_msgs/msg/PoseArray",
    "/drone/pose": "geometry_msgs/msg/PoseStamped",
    "/tether/top_force": "geometry_msgs/msg/WrenchStamped",
    "/tether/tension": "std_msgs/msg/Float64MultiArray",
    "/tether/boundary": "std_msgs/msg/Float64MultiArray",
    "/tether/energy": "std_msgs/msg/Float64",
    "/winch/state": "sensor_msgs/msg/JointState",
    "/winch/events": "std_msgs/msg/String",
}


# ---------------------------------------------------------------------------
# message definitions


def _installed_share_dirs():
    """share/ directories that may hold ROS 2 interface files."""
    dirs = []
    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
        if prefix:
            dirs.append(Path(prefix) / "share")
    # ROS 2 wheels installed with pip put their share/ under the environment prefix
    dirs.append(Path(sys.prefix) / "share")
    return dirs


def _find_installed_msg(type_name):
    pkg, _, name = type_name.split("/")
    try:
        from ament_index_python.packages import get_package_share_directory

        candidate = Path(get_package_share_directory(pkg)) / "msg" / f"{name}.msg"
        if candidate.is_file():
            return candidate
    except Exception:  # noqa: BLE001 - no ament index: fall back to the prefixes
        pass
    for share in _installed_share_dirs():
        candidate = share / pkg / "msg" / f"{name}.msg"
        if candidate.is_file():
            return candidate
    return None


def test_embedded_msg_texts_equal_installed_files():
    found = {t: _find_installed_msg(t) for t in MSG_TEXTS}
    found = {t: p for t, p in found.items() if p is not None}
    if not found:
        pytest.skip("no ROS 2 interface packages installed")
    for type_name, path in found.items():
        assert MSG_TEXTS[type_name] == path.read_text(encoding="utf-8"), type_name
    missing = set(MSG_TEXTS) - set(found)
    if missing:
        pytest.skip(f"checked {len(found)} types; not installed: {sorted(missing)}")


def test_schema_text_layout_matches_rosbag2():
    text = schema_text("geometry_msgs/msg/PoseArray")
    parts = text.split("\n" + SEPARATOR + "\n")
    assert parts[0] == MSG_TEXTS["geometry_msgs/msg/PoseArray"]
    headers = [p.split("\n", 1)[0] for p in parts[1:]]
    # depth-first, dependencies of each message in sorted order, each once
    assert headers == [
        "MSG: geometry_msgs/Pose",
        "MSG: geometry_msgs/Point",
        "MSG: geometry_msgs/Quaternion",
        "MSG: std_msgs/Header",
        "MSG: builtin_interfaces/Time",
    ]
    assert parts[1] == "MSG: geometry_msgs/Pose\n" + MSG_TEXTS["geometry_msgs/msg/Pose"]
    assert parts[-1] == "MSG: builtin_interfaces/Time\n" + MSG_TEXTS["builtin_interfaces/msg/Time"]
    assert len(SEPARATOR) == 80 and set(SEPARATOR) == {"="}

    assert schema_text("std_msgs/msg/Float64") == MSG_TEXTS["std_msgs/msg/Float64"]
    assert schema_text("std_msgs/Float64") == MSG_TEXTS["std_msgs/msg/Float64"]
    fma = schema_text("std_msgs/msg/Float64MultiArray")
    assert fma.count("MSG: ") == 2
    assert fma.index("MSG: std_msgs/MultiArrayLayout") < fma.index("MSG: std_msgs/MultiArrayDimension")
    ws = schema_text("geometry_msgs/msg/WrenchStamped")
    # Vector3 is used twice by Wrench but appears once
    assert ws.count("MSG: geometry_msgs/Vector3\n") == 1
    assert dependencies("geometry_msgs/msg/Wrench") == ["geometry_msgs/Vector3"]
    assert {"geometry_msgs/msg/PoseArray", "std_msgs/msg/Float64"} <= set(supported_types())
    with pytest.raises(KeyError):
        schema_text("nosuch_msgs/msg/Nothing")      # neither embedded nor installed


def test_schema_of_an_installed_type_that_is_not_embedded_parses():
    """MarkerArray (the node's markers) comes from the installed interface files."""
    from mcap_ros2._dynamic import generate_dynamic
    from vbvfe_ros.io.msgdefs import installed_interface_file, type_hash
    if installed_interface_file("visualization_msgs/msg/MarkerArray", ".msg") is None:
        pytest.skip("visualization_msgs is not installed")
    text = schema_text("visualization_msgs/msg/MarkerArray")
    assert "MSG: visualization_msgs/Marker\n" in text
    assert "visualization_msgs/msg/MarkerArray" in generate_dynamic(
        "visualization_msgs/msg/MarkerArray", text)
    assert type_hash("visualization_msgs/msg/MarkerArray").startswith("RIHS01_")


def test_schema_texts_parse_with_mcap_ros2():
    from mcap_ros2._dynamic import generate_dynamic

    for name in ["geometry_msgs/msg/PoseArray", "geometry_msgs/msg/WrenchStamped",
                 "std_msgs/msg/Float64MultiArray", "geometry_msgs/msg/PoseStamped",
                 "sensor_msgs/msg/JointState", "std_msgs/msg/String"]:
        assert name in generate_dynamic(name, schema_text(name))


# ---------------------------------------------------------------------------
# CDR encoders


def test_cdr_golden_bytes():
    assert cdr.float64(1.5) == bytes.fromhex("00010000" "000000000000f83f")
    # Header: sec 3, nanosec 7, frame "w" (len 2 incl. NUL) -> offset 14, pad to 16
    expected_pose = (
        bytes.fromhex("00010000" "03000000" "07000000" "02000000" "7700" "0000")
        + np.array([1, 2, 3, 0, 0, 0, 1], "<f8").tobytes()
    )
    assert cdr.pose_stamped(3_000_000_007, "w", [1, 2, 3]) == expected_pose
    # PoseArray: frame "ab" -> string ends at 15, count at 16, poses at 24
    expected_array = (
        bytes.fromhex("00010000" "00000000" "00000000" "03000000" "616200" "00"
                      "01000000" "00000000")
        + np.array([4, 5, 6, 0.1, 0.2, 0.3, 0.4], "<f8").tobytes()
    )
    assert cdr.pose_array(0, "ab", [[4, 5, 6]], [[0.1, 0.2, 0.3, 0.4]]) == expected_array
    # Float64MultiArray, label "x": dim count, label, pad, size, stride,
    # data_offset, data count (ends at 28), pad to 32, data
    expected_fma = (
        bytes.fromhex("00010000" "01000000" "02000000" "7800" "0000" "01000000" "01000000"
                      "00000000" "01000000" "00000000")
        + np.array([2.0], "<f8").tobytes()
    )
    assert cdr.float64_multiarray([2.0], "x") == expected_fma
    # empty PoseArray: count 0 and nothing after it (no alignment for the poses)
    assert cdr.pose_array(0, "", np.zeros((0, 3))) == bytes.fromhex(
        "00010000" "00000000" "00000000" "01000000" "00" "000000" "00000000"
    )
    # empty float64[]: still aligned to 8 after the count, like Fast CDR
    assert cdr.float64_multiarray([]) == bytes.fromhex(
        "00010000" "01000000" "01000000" "00" "000000" "00000000" "00000000"
        "00000000" "00000000" "00000000"
    )


def test_cdr_stamp_split():
    assert cdr.split_stamp(1_700_000_000) == (1, 700_000_000)
    assert cdr.split_stamp(-1_700_000_000) == (-2, 300_000_000)
    assert cdr.split_stamp(np.int64(5)) == (0, 5)
    with pytest.raises(OverflowError):
        cdr.split_stamp(2**31 * 1_000_000_000)


def test_cdr_rejects_bad_shapes():
    with pytest.raises(ValueError):
        cdr.pose_array(0, "w", np.zeros((4, 2)))
    with pytest.raises(ValueError):
        cdr.pose_array(0, "w", np.zeros((4, 3)), np.zeros((3, 4)))
    with pytest.raises(ValueError):
        cdr.wrench_stamped(0, "w", [1, 2])


def _same_except_padding(ours: bytes, theirs: bytes) -> bool:
    """Equal, except where Fast CDR left padding uninitialised (ours is 0 there)."""
    if len(ours) != len(theirs):
        return False
    diff = [i for i, (a, b) in enumerate(zip(ours, theirs)) if a != b]
    return all(ours[i] == 0 for i in diff) and len(diff) <= 7 * 4


def test_cdr_matches_rclpy_serialization():
    serialization = pytest.importorskip("rclpy.serialization")
    geometry = pytest.importorskip("geometry_msgs.msg")
    std = pytest.importorskip("std_msgs.msg")
    sensor = pytest.importorskip("sensor_msgs.msg")
    rng = np.random.default_rng(3)
    for frame_id in ["", "w", "wo", "wor", "worl", "world", "tether_base_link"]:
        positions = rng.normal(size=(41, 3))
        quats = rng.normal(size=(41, 4))
        cases = [
            (cdr.pose_array(T0, frame_id, positions, quats), geometry.PoseArray),
            (cdr.pose_stamped(-T0, frame_id, positions[0], quats[0]), geometry.PoseStamped),
            (cdr.wrench_stamped(T0, frame_id, positions[1], positions[2]), geometry.WrenchStamped),
            (cdr.float64_multiarray(positions[:, 0], frame_id), std.Float64MultiArray),
            (cdr.float64_multiarray(positions[:, 0], BOUNDARY_LABELS), std.Float64MultiArray),
            (cdr.float64_multiarray([], frame_id), std.Float64MultiArray),
            (cdr.pose_array(T0, frame_id, np.zeros((0, 3))), geometry.PoseArray),
            (cdr.pose_array(T0, frame_id, positions[:1]), geometry.PoseArray),
            (cdr.float64(positions[0, 0]), std.Float64),
            (cdr.string(frame_id + " text"), std.String),
            (cdr.string(""), std.String),
            (cdr.joint_state(T0, frame_id, ["winch"], positions[0, :1], positions[0, 1:2],
                             positions[0, 2:]), sensor.JointState),
            # names of every length mod 4
            (cdr.joint_state(T0, frame_id, ["a", "bc", "def", "ghij"], positions[:4, 0],
                             positions[:4, 1], positions[:4, 2]), sensor.JointState),
        ]
        for ours, msg_type in cases:
            msg = serialization.deserialize_message(ours, msg_type)
            theirs = serialization.serialize_message(msg)
            assert _same_except_padding(ours, theirs), (msg_type, frame_id)
        msg = serialization.deserialize_message(cases[0][0], geometry.PoseArray)
        assert msg.header.frame_id == frame_id
        assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (1_700_000_000, 123_456_789)
        got = np.array([[p.position.x, p.position.y, p.position.z] for p in msg.poses])
        np.testing.assert_array_equal(got, positions)
        wrench = serialization.deserialize_message(cases[2][0], geometry.WrenchStamped)
        assert wrench.wrench.torque.z == positions[2, 2]
        joints = serialization.deserialize_message(cases[-1][0], sensor.JointState)
        assert list(joints.name) == ["a", "bc", "def", "ghij"]
        assert joints.header.frame_id == frame_id
        for field, k in (("position", 0), ("velocity", 1), ("effort", 2)):
            np.testing.assert_array_equal(getattr(joints, field), positions[:4, k])
        assert serialization.deserialize_message(cases[9][0], std.String).data == \
            frame_id + " text"


def test_a_joint_state_with_empty_fields_reads_alike_in_rclpy_rosbags_and_mcap_ros2():
    """An empty float64[] between two others (JointState's convention for what a joint does
    not report): every decoder finds the next field where the encoder put it.  (Fast CDR's
    own serializer reports a padded size here, so its bytes are no reference.)"""
    serialization = pytest.importorskip("rclpy.serialization")
    sensor = pytest.importorskip("sensor_msgs.msg")
    from mcap_ros2._dynamic import generate_dynamic
    from rosbags.typesys import Stores, get_typestore
    name = "sensor_msgs/msg/JointState"
    decode = generate_dynamic(name, schema_text(name))[name]
    store = get_typestore(Stores.ROS2_JAZZY)
    cases = [(["winch"], [4.0], [], [5.5]),
             (["a", "bc", "def"], [1.0, 2.0, 3.0], [4.0, 5.0, 6.0], []),
             (["a"], [], [], [2.0]), ([], [], [], [])]
    for names, position, velocity, effort in cases:
        data = cdr.joint_state(T0, "world", names, position, velocity, effort)
        for msg in (serialization.deserialize_message(data, sensor.JointState), decode(data),
                    store.deserialize_cdr(data, name)):
            assert list(msg.name) == names
            assert msg.header.stamp.nanosec == 123_456_789
            assert [list(msg.position), list(msg.velocity), list(msg.effort)] == \
                [position, velocity, effort]
    with pytest.raises(ValueError, match="effort"):
        cdr.joint_state(0, "world", ["a", "b"], [1.0, 2.0], [], [3.0])


def test_pose_array_encoder_is_fast():
    positions = np.random.default_rng(0).normal(size=(41, 3))
    quats = np.tile([0.0, 0.0, 0.0, 1.0], (41, 1))
    cdr.pose_array(T0, "world", positions, quats)
    n = 2000
    best = min(timeit.repeat(lambda: cdr.pose_array(T0, "world", positions, quats),
                             number=n, repeat=5)) / n
    assert best < 50e-6, f"pose_array(41) took {best * 1e6:.1f} us"


# ---------------------------------------------------------------------------
# recorder + readers


def test_roundtrip_with_mcap_ros2(tmp_path):
    path = tmp_path / "all.mcap"
    sample = _write_samples(path)

    # our reader (mcap_ros2 decoder, streaming)
    msgs = read_messages(path)
    assert set(msgs) == set(EXPECTED_SCHEMAS)
    for topic, _, _, log_time in sample["messages"]:
        assert [t for t, _ in msgs[topic]] == [log_time]
    _check_decoded(lambda topic: msgs[topic][0][1], sample)

    channels = read_channels(path)
    assert {t: c.schema_name for t, c in channels.items()} == EXPECTED_SCHEMAS
    assert {c.schema_encoding for c in channels.values()} == {"ros2msg"}
    assert {c.message_encoding for c in channels.values()} == {"cdr"}
    assert all(c.message_count == 1 for c in channels.values())

    # mcap's own seeking reader: summary, profile, schema text
    with open(path, "rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        assert reader.get_header().profile == "ros2"
        summary = reader.get_summary()
        assert summary.statistics.message_count == len(sample["messages"])
        assert summary.statistics.chunk_count >= 1
        by_topic = {}
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            assert schema.encoding == "ros2msg"
            assert schema.name == EXPECTED_SCHEMAS[channel.topic]
            assert schema.data.decode() == schema_text(schema.name)
            by_topic[channel.topic] = (message.log_time, message.publish_time, decoded)
        assert {t: v[0] for t, v in by_topic.items()} == {
            topic: lt for topic, _, _, lt in sample["messages"]
        }
        assert all(v[0] == v[1] for v in by_topic.values())
        _check_decoded(lambda topic: by_topic[topic][2], sample)
        metadata = {m.name: m.metadata for m in reader.iter_metadata()}
    assert metadata == {"scenario": {"name": "unit", "alpha": "0.1", "n_el": "40"}}
    assert read_metadata(path) == metadata


def test_roundtrip_with_rosbags(tmp_path):
    highlevel = pytest.importorskip("rosbags.highlevel")
    typesys = pytest.importorskip("rosbags.typesys")
    path = tmp_path / "all.mcap"
    sample = _write_samples(path)

    typestore = typesys.get_typestore(typesys.Stores.ROS2_JAZZY)
    by_topic = {}
    with highlevel.AnyReader([path], default_typestore=typestore) as reader:
        assert {c.topic: c.msgtype for c in reader.connections} == EXPECTED_SCHEMAS
        for connection, timestamp, rawdata in reader.messages():
            by_topic[connection.topic] = (timestamp, reader.deserialize(rawdata, connection.msgtype))
    assert {t: v[0] for t, v in by_topic.items()} == {
        topic: lt for topic, _, _, lt in sample["messages"]
    }
    _check_decoded(lambda topic: by_topic[topic][1], sample)


def test_bytesio_recording():
    buf = io.BytesIO()
    sample = _write_samples(buf)
    assert not buf.closed  # a stream given by the caller stays open
    data = buf.getvalue()
    assert data[:8] == b"\x89MCAP0\r\n" and data[-8:] == b"\x89MCAP0\r\n"
    reader = make_reader(io.BytesIO(data), decoder_factories=[DecoderFactory()])
    by_topic = {c.topic: d for _, c, _, d in reader.iter_decoded_messages()}
    assert set(by_topic) == set(EXPECTED_SCHEMAS)
    _check_decoded(lambda topic: by_topic[topic], sample)


def test_recorder_behaviour(tmp_path):
    path = tmp_path / "r.mcap"
    rec = McapRecorder(str(path), compression="none")
    assert rec.compression == "none"
    rec.write("/x", "std_msgs/Float64", cdr.float64(1.0), 10)
    rec.write("/x", "std_msgs/msg/Float64", cdr.float64(2.0), 20, publish_time_ns=15)
    with pytest.raises(ValueError):
        rec.write("/x", "geometry_msgs/msg/PoseStamped", cdr.pose_stamped(0, "", [0, 0, 0]), 30)
    with pytest.raises(KeyError):
        rec.write("/y", "nosuch_msgs/msg/Nothing", b"\x00\x01\x00\x00", 30)
    with pytest.raises(ValueError):
        rec.write("/x", "std_msgs/msg/Float64", cdr.float64(3.0), -1)
    rec.flush()
    rec.flush(finalize_chunk=True)
    rec.write("/x", "std_msgs/msg/Float64", cdr.float64(3.0), 30)
    assert rec.message_count == 3
    assert rec.topics == {"/x": "std_msgs/msg/Float64"}
    rec.close()
    rec.close()  # idempotent
    assert rec.closed
    with pytest.raises(ValueError):
        rec.write("/x", "std_msgs/msg/Float64", cdr.float64(4.0), 40)
    with open(path, "rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        got = [(m.log_time, m.publish_time, m.sequence, d.data)
               for _, _, m, d in reader.iter_decoded_messages()]
        assert reader.get_summary().statistics.chunk_count == 2  # flush closed a chunk
    assert got == [(10, 10, 0, 1.0), (20, 15, 1, 2.0), (30, 30, 2, 3.0)]
    with pytest.raises(ValueError):
        McapRecorder(tmp_path / "bad.mcap", compression="bzip2")


def test_recorder_default_compression_is_zstd(tmp_path):
    from mcap.stream_reader import StreamReader
    from mcap.records import Chunk

    path = tmp_path / "z.mcap"
    with McapRecorder(path) as rec:
        assert rec.compression == "zstd"
        rec.write("/x", "std_msgs/msg/Float64", cdr.float64(1.0), 1)
    chunks = [r for r in StreamReader(str(path), emit_chunks=True).records if isinstance(r, Chunk)]
    assert [c.compression for c in chunks] == ["zstd"]


def _write_many(path, n, compression, chunk_size=4096):
    positions = np.linspace(0.0, 1.0, 41 * 3).reshape(41, 3)
    with McapRecorder(path, chunk_size=chunk_size, compression=compression) as rec:
        rec.add_metadata("run", {"n": n})
        for k in range(n):
            t = 1_000_000 * (k + 1)
            rec.write("/tether/nodes", "geometry_msgs/msg/PoseArray",
                      cdr.pose_array(t, "world", positions + k), t)
            rec.write("/tether/tension", "std_msgs/msg/Float64MultiArray",
                      cdr.float64_multiarray(np.full(40, float(k)), "tension"), t)
    return positions


@pytest.mark.parametrize("compression", ["zstd", "none"])
def test_truncated_file_reads_complete_chunks(tmp_path, compression):
    full = tmp_path / "full.mcap"
    n = 200
    positions = _write_many(full, n, compression)
    data = full.read_bytes()
    assert len(read_messages(full)["/tether/nodes"]) == n

    for fraction in (0.3, 0.5, 0.77):
        cut = tmp_path / f"cut{fraction}.mcap"
        cut.write_bytes(data[: int(len(data) * fraction)])
        with pytest.warns(TruncatedRecordingWarning):
            msgs = read_messages(cut)
        nodes = msgs["/tether/nodes"]
        tension = msgs["/tether/tension"]
        # something from the first chunks, not everything, and only whole samples of
        # whole chunks: a prefix of what was written, values intact
        assert 0 < len(nodes) < n
        assert len(tension) in (len(nodes), len(nodes) - 1)
        for k, (t, msg) in enumerate(nodes):
            assert t == 1_000_000 * (k + 1)
            assert msg.header.stamp.nanosec == 1_000_000 * (k + 1)
            got = np.array([[p.position.x, p.position.y, p.position.z] for p in msg.poses])
            np.testing.assert_array_equal(got, positions + k)
        for k, (t, msg) in enumerate(tension):
            assert list(msg.data) == [float(k)] * 40
        with pytest.warns(TruncatedRecordingWarning):
            assert read_metadata(cut) == {"run": {"n": str(n)}}

    # cut inside the header: nothing, but no exception either
    tiny = tmp_path / "tiny.mcap"
    tiny.write_bytes(data[:12])
    with pytest.warns(TruncatedRecordingWarning):
        assert read_messages(tiny) == {}


def test_killed_process_leaves_readable_file(tmp_path):
    path = tmp_path / "killed.mcap"
    script = textwrap.dedent(
        f"""
        import os, signal, sys
        import numpy as np
        sys.path.insert(0, {str(REPO_ROOT)!r})
        from vbvfe_ros.io import McapRecorder, cdr
        rec = McapRecorder({str(path)!r}, chunk_size=8192)
        rec.add_metadata("run", {{"state": "running"}})
        xyz = np.zeros((41, 3))
        for k in range(300):
            t = 1000 * (k + 1)
            rec.write("/tether/nodes", "geometry_msgs/msg/PoseArray",
                      cdr.pose_array(t, "world", xyz + k), t)
        print(rec.message_count, rec.durable_message_count, flush=True)
        os.kill(os.getpid(), signal.SIGKILL)
        """
    )
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, timeout=120)
    assert proc.returncode == -signal.SIGKILL, proc.stderr.decode()
    written, durable = map(int, proc.stdout.split())
    assert written == 300
    # 300 PoseArrays of ~1 kB in 8 kB chunks: all but the open chunk survive
    assert 280 <= durable < 300
    with pytest.warns(TruncatedRecordingWarning):
        nodes = read_messages(path)["/tether/nodes"]
    assert len(nodes) == durable
    assert [t for t, _ in nodes] == [1000 * (k + 1) for k in range(len(nodes))]
    assert nodes[-1][1].poses[40].position.z == len(nodes) - 1
    with pytest.warns(TruncatedRecordingWarning):
        assert read_metadata(path) == {"run": {"state": "running"}}


def test_tether_arrays(tmp_path, monkeypatch):
    path = tmp_path / "tether.mcap"
    n_nodes, n_el, n = 41, 40, 6
    base = np.stack([np.zeros(n_nodes), np.zeros(n_nodes), np.linspace(0, 30, n_nodes)], axis=1)
    with McapRecorder(path) as rec:
        for k in range(n):
            t = T0 + k * 10_000_000
            rec.write("/tether/nodes", "geometry_msgs/msg/PoseArray",
                      cdr.pose_array(t, "world", base + [k, 0, 0]), t)
            rec.write("/tether/tension", "std_msgs/msg/Float64MultiArray",
                      cdr.float64_multiarray(np.arange(n_el) + k), t)
            if k != 2:  # one sample without a top force
                rec.write("/tether/top_force", "geometry_msgs/msg/WrenchStamped",
                          cdr.wrench_stamped(t, "drone", [0, 0, 10 + k]), t)
            rec.write("/tether/boundary", "std_msgs/msg/Float64MultiArray",
                      cdr.float64_multiarray([30, 0, 0.1, 1e6, 1e-3 * k], BOUNDARY_LABELS), t)
            rec.write("/unrelated", "std_msgs/msg/Float64", cdr.float64(k), t + 1)
    arrays = tether_arrays(path)
    assert arrays["nodes"].shape == (n, n_nodes, 3)
    assert arrays["tension"].shape == (n, n_el)
    assert arrays["top_force"].shape == (n, 3)
    assert arrays["boundary"].shape == (n, 5)
    np.testing.assert_allclose(arrays["t"], T0 * 1e-9 + 0.01 * np.arange(n), rtol=0, atol=1e-6)
    np.testing.assert_array_equal(arrays["log_time_ns"], T0 + 10_000_000 * np.arange(n))
    np.testing.assert_array_equal(arrays["nodes"][3], base + [3, 0, 0])
    np.testing.assert_array_equal(arrays["tension"][:, 0], np.arange(n))
    np.testing.assert_array_equal(arrays["top_force"][[0, 1, 3, 4, 5], 2], [10, 11, 13, 14, 15])
    assert np.isnan(arrays["top_force"][2]).all()
    np.testing.assert_array_equal(arrays["boundary"][:, 4], 1e-3 * np.arange(n))
    assert arrays["boundary_labels"] == BOUNDARY_LABELS
    assert arrays["tension_labels"] == []

    # the numpy fast path gives the same as decoding with mcap_ros2
    from vbvfe_ros.io import reader as reader_mod

    slow = {key: (name, lambda data: None, decode) for key, (name, _, decode) in reader_mod._FAST.items()}
    monkeypatch.setattr(reader_mod, "_FAST", slow)
    decoded = tether_arrays(path)
    assert decoded.keys() == arrays.keys()
    for key, value in arrays.items():
        if isinstance(value, np.ndarray):
            np.testing.assert_array_equal(decoded[key], value, err_msg=key)
        else:
            assert decoded[key] == value, key


def test_tether_arrays_edge_cases(tmp_path):
    empty = tmp_path / "empty.mcap"
    with McapRecorder(empty):
        pass
    arrays = tether_arrays(empty)
    assert arrays["nodes"].shape == (0, 0, 3)
    assert arrays["boundary"].shape == (0, 8)         # with the winch's two columns
    assert arrays["t"].shape == (0,)

    only_nodes = tmp_path / "nodes.mcap"
    with McapRecorder(only_nodes) as rec:
        rec.write("/tether/nodes", "geometry_msgs/msg/PoseArray",
                  cdr.pose_array(5, "world", np.zeros((0, 3))), 5)
        rec.write("/tether/nodes", "geometry_msgs/msg/PoseArray",
                  cdr.pose_array(6, "world", np.zeros((0, 3))), 6)
    arrays = tether_arrays(only_nodes)
    assert arrays["nodes"].shape == (2, 0, 3)
    assert np.isnan(arrays["top_force"]).all() and arrays["top_force"].shape == (2, 3)

    wrong = tmp_path / "wrong.mcap"
    with McapRecorder(wrong) as rec:
        rec.write("/tether/tension", "std_msgs/msg/Float64", cdr.float64(1.0), 1)
    with pytest.raises(ValueError, match="Float64MultiArray"):
        tether_arrays(wrong)

    # a winch adds and removes elements: the rows of nodes and tension hold each sample's own
    # first, NaN after them; a boundary (a fixed set of labels) must not change its length
    changing = tmp_path / "changing.mcap"
    with McapRecorder(changing) as rec:
        for t, n_el in ((1, 2), (2, 4), (3, 3)):
            xyz = np.column_stack([np.zeros(n_el + 1), np.zeros(n_el + 1), -np.arange(n_el + 1.0)])
            rec.write("/tether/nodes", "geometry_msgs/msg/PoseArray",
                      cdr.pose_array(t, "world", xyz), t)
            rec.write("/tether/tension", "std_msgs/msg/Float64MultiArray",
                      cdr.float64_multiarray(np.arange(n_el) + 10.0 * t), t)
            rec.write("/tether/bodies", "std_msgs/msg/Float64MultiArray",
                      cdr.float64_multiarray([n_el, 0]), t)
    arrays = tether_arrays(changing)
    assert arrays["nodes"].shape == (3, 5, 3) and arrays["tension"].shape == (3, 4)
    np.testing.assert_array_equal(arrays["tension"][0], [10.0, 11.0, np.nan, np.nan])
    np.testing.assert_array_equal(arrays["tension"][2], [30.0, 31.0, 32.0, np.nan])
    np.testing.assert_array_equal(arrays["nodes"][2, :4, 2], -np.arange(4.0))
    assert np.isnan(arrays["nodes"][2, 4]).all() and np.isnan(arrays["nodes"][0, 3:]).all()
    n_nodes = arrays["bodies"].sum(axis=1).astype(int) + 1
    assert [np.isfinite(arrays["nodes"][k, :, 2]).sum() for k in range(3)] == list(n_nodes)
    wider = tmp_path / "wider.mcap"
    with McapRecorder(wider) as rec:
        for t, row in ((1, [1.0]), (2, [1.0, 2.0])):
            rec.write("/tether/boundary", "std_msgs/msg/Float64MultiArray",
                      cdr.float64_multiarray(row), t)
    with pytest.raises(ValueError, match="length changed"):
        tether_arrays(wider)


def test_winch_track_reads_the_drum_and_its_events_back(tmp_path, monkeypatch):
    """/winch/state (JointState of the joint "winch") and /winch/events ("t kind text") as
    arrays in log-time order, the same through the numpy fast path and mcap_ros2's decoder;
    another joint beside it is skipped, a field a joint does not report is NaN, and a
    recording without a winch gives empty arrays."""
    path = tmp_path / "winch.mcap"
    rows = [(k * 10_000_000, 4.0 + 0.005 * k, 0.5, 3.0 + 0.01 * k) for k in range(5)]
    with McapRecorder(path) as rec:
        for t, length, speed, tension in reversed(rows):      # written out of time order
            rec.write("/winch/state", "sensor_msgs/msg/JointState",
                      cdr.joint_state(t, "world", ["gimbal", "winch"], [0.1, length],
                                      [0.0, speed], []), t)
        rec.write("/winch/events", "std_msgs/msg/String",
                  cdr.string("0.025000 max_speed the command 3 m/s is held to 1 m/s"), 25_000_000)
        rec.write("/winch/events", "std_msgs/msg/String",
                  cdr.string("0.015000 max_acceleration ramps at 0.5 m/s^2"), 15_000_000)
    track = winch_track(path)
    np.testing.assert_array_equal(track["log_time_ns"], [r[0] for r in rows])
    np.testing.assert_array_equal(track["length_out"], [r[1] for r in rows])
    np.testing.assert_array_equal(track["payout_speed"], [r[2] for r in rows])
    assert np.isnan(track["tension"]).all()                 # effort not given: NaN
    assert track["events"] == [(0.015, "max_acceleration", "ramps at 0.5 m/s^2"),
                               (0.025, "max_speed", "the command 3 m/s is held to 1 m/s")]
    from vbvfe_ros.io import reader as reader_mod
    monkeypatch.setattr(reader_mod, "_fast_joint_state", lambda data: None)
    slow = winch_track(path)
    for key in ("log_time_ns", "length_out", "payout_speed", "tension"):
        np.testing.assert_array_equal(slow[key], track[key], err_msg=key)
    assert slow["events"] == track["events"]
    with pytest.raises(ValueError, match="no joint 'drum'"):
        winch_track(path, joint="drum")
    bag = tmp_path / "bag"                       # a rosbag2 directory reads as its .mcap
    bag.mkdir()
    (bag / "bag_0.mcap").write_bytes(path.read_bytes())
    assert winch_track(bag)["events"] == track["events"]
    assert [t for t, _ in read_messages(bag)["/winch/state"]] == [r[0] for r in rows]
    one = tmp_path / "one.mcap"
    _write_samples(one)
    track = winch_track(one)
    assert (list(track["length_out"]), list(track["payout_speed"]), list(track["tension"])) \
        == ([4.25], [-0.5], [5.125])
    assert track["events"] == [(12.5, "max_length", "stops at 20 m")]
    bare = tmp_path / "bare.mcap"
    with McapRecorder(bare):
        pass
    assert winch_track(bare)["length_out"].shape == (0,) and winch_track(bare)["events"] == []


def test_tether_arrays_of_truncated_file(tmp_path):
    full = tmp_path / "full.mcap"
    positions = _write_many(full, 100, "zstd")
    cut = tmp_path / "cut.mcap"
    data = full.read_bytes()
    cut.write_bytes(data[: len(data) // 2])
    with pytest.warns(TruncatedRecordingWarning):
        arrays = tether_arrays(cut)
    n = arrays["nodes"].shape[0]
    assert 0 < n < 100
    np.testing.assert_array_equal(arrays["nodes"][n - 1], positions + (n - 1))
    np.testing.assert_array_equal(arrays["log_time_ns"], 1_000_000 * (np.arange(n) + 1))


def test_io_does_not_import_rclpy():
    code = (
        "import sys; import vbvfe_ros.io, vbvfe_ros.io.reader, vbvfe_ros.io.recorder; "
        "sys.exit(1 if 'rclpy' in sys.modules else 0)"
    )
    env = dict(os.environ, PYTHONPATH=str(REPO_ROOT))
    proc = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, timeout=120)
    assert proc.returncode == 0, proc.stderr.decode()


def test_no_warning_on_complete_file(tmp_path):
    path = tmp_path / "ok.mcap"
    _write_samples(path)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert len(read_messages(path)) == len(EXPECTED_SCHEMAS)
