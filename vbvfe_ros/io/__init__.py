"""MCAP input/output for vbvfe_ros, usable without a ROS 2 installation.

* :mod:`~vbvfe_ros.io.msgdefs`: embedded ``ros2msg`` schema texts;
* :mod:`~vbvfe_ros.io.cdr`: fast CDR encoders for the recorded message types;
* :mod:`~vbvfe_ros.io.recorder`: :class:`McapRecorder` (ROS 2 profile MCAP writer);
* :mod:`~vbvfe_ros.io.reader`: decoding readers tolerant of truncated files.

Nothing here imports rclpy.
"""

from . import cdr
from .msgdefs import schema_text, supported_types
from .reader import (
    TETHER_TOPICS,
    ChannelInfo,
    TruncatedRecordingWarning,
    pose_track,
    read_channels,
    read_messages,
    read_metadata,
    tether_arrays,
    winch_track,
)
from .recorder import DEFAULT_CHUNK_SIZE, McapRecorder, default_compression

__all__ = [
    "DEFAULT_CHUNK_SIZE",
    "TETHER_TOPICS",
    "ChannelInfo",
    "McapRecorder",
    "TruncatedRecordingWarning",
    "cdr",
    "default_compression",
    "read_channels",
    "read_messages",
    "read_metadata",
    "schema_text",
    "supported_types",
    "pose_track",
    "tether_arrays",
    "winch_track",
]
