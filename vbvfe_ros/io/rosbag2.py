"""A rosbag2 directory: ``metadata.yaml`` (version 9) beside one MCAP file, the layout that
``ros2 bag info/play`` and rosbags open.

The MCAP file is written by :class:`McapRecorder` (chunked, each complete chunk flushed), so a
killed process leaves it readable up to its last complete chunk.  ``metadata.yaml`` is written
when the bag opens and rewritten (atomically) by :meth:`Rosbag2Recorder.refresh` and on close,
so after a crash it describes the bag as of its last refresh; ``ros2 bag reindex`` rebuilds it
exactly.
"""
from __future__ import annotations

import os
from typing import Mapping

import yaml

from .msgdefs import normalize_type_name, type_hash
from .recorder import McapRecorder

__all__ = ["Rosbag2Recorder", "DEFAULT_QOS"]

_INFINITE = {"sec": 2147483647, "nsec": 4294967295}

#: The QoS every topic of the node is offered with (reliable, volatile, keep last 10).
DEFAULT_QOS = {
    "history": "keep_last", "depth": 10, "reliability": "reliable", "durability": "volatile",
    "deadline": dict(_INFINITE), "lifespan": dict(_INFINITE), "liveliness": "automatic",
    "liveliness_lease_duration": dict(_INFINITE), "avoid_ros_namespace_conventions": False,
}


class Rosbag2Recorder:
    """Record CDR messages into a new rosbag2 directory ``path`` (it must not exist)."""

    def __init__(self, path: str | os.PathLike, *, ros_distro: str = "jazzy",
                 chunk_size: int | None = None) -> None:
        self.path = os.fspath(path)
        if os.path.exists(self.path):
            raise FileExistsError(f"{self.path} exists already; a bag needs a new directory")
        os.makedirs(self.path)
        name = os.path.basename(os.path.normpath(self.path)) or "bag"
        self.file_name = f"{name}_0.mcap"
        qos_text = yaml.safe_dump([DEFAULT_QOS], default_flow_style=False, sort_keys=False)
        kwargs = {} if chunk_size is None else {"chunk_size": chunk_size}
        self._mcap = McapRecorder(os.path.join(self.path, self.file_name),
                                  channel_metadata={"offered_qos_profiles": qos_text}, **kwargs)
        self.ros_distro = ros_distro
        self._topics: dict[str, str] = {}
        self._counts: dict[str, int] = {}
        self._t0: int | None = None
        self._t1: int | None = None
        self.refresh()

    def __enter__(self) -> "Rosbag2Recorder":
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        self.close()

    @property
    def mcap_path(self) -> str:
        return os.path.join(self.path, self.file_name)

    @property
    def closed(self) -> bool:
        return self._mcap.closed

    @property
    def message_count(self) -> int:
        return self._mcap.message_count

    def write(self, topic: str, type_name: str, data: bytes, log_time_ns: int) -> None:
        self._mcap.write(topic, type_name, data, log_time_ns)
        if topic not in self._topics:
            self._topics[topic] = normalize_type_name(type_name)
            self._counts[topic] = 0
        self._counts[topic] += 1
        self._t0 = log_time_ns if self._t0 is None else min(self._t0, log_time_ns)
        self._t1 = log_time_ns if self._t1 is None else max(self._t1, log_time_ns)

    def add_metadata(self, name: str, data: Mapping[str, object]) -> None:
        self._mcap.add_metadata(name, data)

    def flush(self, finalize_chunk: bool = False) -> None:
        self._mcap.flush(finalize_chunk=finalize_chunk)

    def metadata(self) -> dict:
        """The content of metadata.yaml as of now."""
        t0 = self._t0 or 0
        duration = 0 if self._t1 is None else self._t1 - t0
        count = sum(self._counts.values())
        return {"rosbag2_bagfile_information": {
            "version": 9,
            "storage_identifier": "mcap",
            "duration": {"nanoseconds": duration},
            "starting_time": {"nanoseconds_since_epoch": t0},
            "message_count": count,
            "topics_with_message_count": [
                {"topic_metadata": {"name": topic, "type": type_name,
                                    "serialization_format": "cdr",
                                    "offered_qos_profiles": [dict(DEFAULT_QOS)],
                                    "type_description_hash": type_hash(type_name)},
                 "message_count": self._counts[topic]}
                for topic, type_name in self._topics.items()],
            "compression_format": "",
            "compression_mode": "",
            "relative_file_paths": [self.file_name],
            "files": [{"path": self.file_name,
                       "starting_time": {"nanoseconds_since_epoch": t0},
                       "duration": {"nanoseconds": duration},
                       "message_count": count}],
            "custom_data": {},
            "ros_distro": self.ros_distro,
        }}

    def refresh(self) -> None:
        """Rewrite metadata.yaml (write a temporary file, then rename it over the old one)."""
        final = os.path.join(self.path, "metadata.yaml")
        tmp = final + ".tmp"
        with open(tmp, "w", encoding="utf-8") as f:
            yaml.safe_dump(self.metadata(), f, default_flow_style=False, sort_keys=False)
        os.replace(tmp, final)

    def close(self) -> None:
        if self._mcap.closed:
            return
        self._mcap.close()
        self.refresh()
