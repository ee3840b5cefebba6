"""MCAP recording of CDR-encoded ROS 2 messages, without needing ROS 2.

Files written by :class:`McapRecorder` follow the MCAP ``ros2`` profile the
way rosbag2's MCAP storage plugin writes them: schema encoding ``ros2msg``
with schema name ``pkg/msg/Type``, message encoding ``cdr``.  They open in
``ros2 bag info/play``, Foxglove, ``rosbags`` and ``mcap_ros2``.

Crash tolerance: messages are grouped in chunks; every time a chunk is
complete it is written *and* flushed to the operating system, so if the
process is killed, the file is readable (with :func:`vbvfe_ros.io.reader.read_messages`
or any streaming MCAP reader) up to the last complete chunk.  Only the
messages of the chunk in progress are lost; call ``flush(finalize_chunk=True)``
to close the chunk in progress at a point that must survive a crash.
"""

from __future__ import annotations

import os
from typing import IO, Mapping

from mcap.well_known import MessageEncoding, Profile, SchemaEncoding
from mcap.writer import CompressionType, Writer

from .. import __version__
from .msgdefs import normalize_type_name, schema_text

try:  # zstandard is a hard dependency of the mcap package, lz4 too
    import zstandard as _zstandard  # noqa: F401

    _HAVE_ZSTD = True
except ImportError:  # pragma: no cover - only without mcap's dependencies
    _HAVE_ZSTD = False

try:
    import lz4.frame as _lz4  # noqa: F401

    _HAVE_LZ4 = True
except ImportError:  # pragma: no cover
    _HAVE_LZ4 = False

__all__ = ["DEFAULT_CHUNK_SIZE", "McapRecorder", "default_compression"]

#: Uncompressed bytes per chunk: about a second of a 41-node tether at 100 Hz.
#: Smaller chunks lose less on a crash; larger ones compress slightly better.
DEFAULT_CHUNK_SIZE = 256 * 1024

_COMPRESSION = {
    "zstd": CompressionType.ZSTD,
    "lz4": CompressionType.LZ4,
    "none": CompressionType.NONE,
}


def default_compression() -> str:
    """``"zstd"`` when the zstandard module is importable, else ``"none"``."""
    return "zstd" if _HAVE_ZSTD else "none"


class McapRecorder:
    """Write CDR messages to an MCAP file with the ROS 2 profile.

    :param output: a path, or a binary stream with ``write`` and ``tell``
        (e.g. an open file or ``io.BytesIO``).  A stream is flushed but not
        closed by :meth:`close`.
    :param chunk_size: uncompressed chunk size in bytes.
    :param compression: ``"zstd"``, ``"lz4"``, ``"none"``, or ``None`` for
        :func:`default_compression`.

    Usage::

        with McapRecorder("run.mcap") as rec:
            rec.add_metadata("scenario", {"name": "model1"})
            rec.write("/tether/nodes", "geometry_msgs/msg/PoseArray",
                      cdr.pose_array(t_ns, "world", xyz), t_ns)
    """

    def __init__(
        self,
        output: str | os.PathLike | IO[bytes],
        *,
        chunk_size: int = DEFAULT_CHUNK_SIZE,
        compression: str | None = None,
        channel_metadata: Mapping[str, str] | None = None,
    ) -> None:
        compression = default_compression() if compression is None else compression.lower()
        if compression not in _COMPRESSION:
            raise ValueError(f"compression must be one of {sorted(_COMPRESSION)}, got {compression!r}")
        if compression == "zstd" and not _HAVE_ZSTD:
            raise ValueError("zstd compression needs the 'zstandard' package")
        if compression == "lz4" and not _HAVE_LZ4:
            raise ValueError("lz4 compression needs the 'lz4' package")
        if chunk_size <= 0:
            raise ValueError("chunk_size must be positive")

        if isinstance(output, (str, os.PathLike)):
            self.path: str | None = os.fspath(output)
            self._stream: IO[bytes] = open(self.path, "wb")  # noqa: SIM115 - closed in close()
            self._owns_stream = True
        else:
            name = getattr(output, "name", None)
            self.path = name if isinstance(name, str) else None
            self._stream = output
            self._owns_stream = False

        self.compression = compression
        #: user data of every channel (the ros2 profile's offered_qos_profiles, say)
        self.channel_metadata = dict(channel_metadata or {})
        self.chunk_size = int(chunk_size)
        self._writer = Writer(
            self._stream,
            chunk_size=self.chunk_size,
            compression=_COMPRESSION[compression],
        )
        self._writer.start(profile=Profile.ROS2, library=f"vbvfe_ros/{__version__}")
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, tuple[int, str]] = {}
        self._sequence: dict[int, int] = {}
        self._message_count = 0
        self._durable_count = 0
        self._closed = False
        self._last_pos = self._stream.tell()
        self._stream.flush()

    # -- context manager -------------------------------------------------
    def __enter__(self) -> "McapRecorder":
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        self.close()

    # -- properties --------------------------------------------------------
    @property
    def closed(self) -> bool:
        return self._closed

    @property
    def message_count(self) -> int:
        """Messages written so far."""
        return self._message_count

    @property
    def durable_message_count(self) -> int:
        """Messages in chunks already handed to the operating system.

        These survive the process being killed; the others are in the chunk
        in progress (see :meth:`flush`).
        """
        return self._durable_count

    @property
    def topics(self) -> dict[str, str]:
        """Registered topics and their message types."""
        return {topic: type_name for topic, (_, type_name) in self._channels.items()}

    # -- writing -------------------------------------------------------------
    def _check_open(self) -> None:
        if self._closed:
            raise ValueError("McapRecorder is closed")

    def _channel_id(self, topic: str, type_name: str) -> int:
        entry = self._channels.get(topic)
        if entry is not None:
            channel_id, registered = entry
            if registered != type_name and normalize_type_name(type_name) != registered:
                raise ValueError(
                    f"topic {topic!r} is recorded as {registered}, cannot write {type_name}"
                )
            return channel_id
        full_name = normalize_type_name(type_name)
        schema_id = self._schemas.get(full_name)
        if schema_id is None:
            schema_id = self._writer.register_schema(
                name=full_name,
                encoding=SchemaEncoding.ROS2,
                data=schema_text(full_name).encode("utf-8"),
            )
            self._schemas[full_name] = schema_id
        channel_id = self._writer.register_channel(
            topic=topic,
            message_encoding=MessageEncoding.CDR,
            schema_id=schema_id,
            metadata=self.channel_metadata,
        )
        self._channels[topic] = (channel_id, full_name)
        self._sequence[channel_id] = 0
        self._sync_completed_chunks()  # registering may have completed a chunk
        return channel_id

    def _sync_completed_chunks(self) -> None:
        # The writer puts data on the stream only when a chunk is complete (or
        # for metadata): hand it to the OS right away so that it survives the
        # process being killed.
        pos = self._stream.tell()
        if pos != self._last_pos:
            self._last_pos = pos
            self._stream.flush()
            self._durable_count = self._message_count

    def write(
        self,
        topic: str,
        type_name: str,
        data: bytes,
        log_time_ns: int,
        publish_time_ns: int | None = None,
    ) -> None:
        """Record one CDR-encoded message.

        The topic's channel (and the type's schema) is registered on first use.

        :param topic: e.g. ``"/tether/nodes"``.
        :param type_name: ``pkg/msg/Type`` (or ``pkg/Type``) with an embedded
            definition in :mod:`vbvfe_ros.io.msgdefs`.
        :param data: CDR bytes including the encapsulation header
            (see :mod:`vbvfe_ros.io.cdr`).
        :param log_time_ns: receive/record time, integer nanoseconds >= 0.
        :param publish_time_ns: defaults to ``log_time_ns``.
        """
        self._check_open()
        channel_id = self._channel_id(topic, type_name)
        log_time = int(log_time_ns)
        publish_time = log_time if publish_time_ns is None else int(publish_time_ns)
        if log_time < 0 or publish_time < 0:
            raise ValueError("MCAP times are unsigned nanoseconds; got a negative time")
        sequence = self._sequence[channel_id]
        self._sequence[channel_id] = sequence + 1
        self._writer.add_message(
            channel_id=channel_id,
            log_time=log_time,
            data=data,
            publish_time=publish_time,
            sequence=sequence & 0xFFFFFFFF,
        )
        self._message_count += 1
        self._sync_completed_chunks()

    def add_metadata(self, name: str, data: Mapping[str, object]) -> None:
        """Add a Metadata record ``name`` with string keys and values.

        Values that are not strings are converted with ``str()``.  The record
        is written (and flushed) immediately, between chunks.
        """
        self._check_open()
        self._writer.add_metadata(name, {str(k): str(v) for k, v in data.items()})
        self._last_pos = self._stream.tell()
        self._stream.flush()

    def flush(self, finalize_chunk: bool = False) -> None:
        """Push completed chunks to the operating system (cheap).

        With ``finalize_chunk=True`` the chunk in progress is closed and
        written too, so that every message written so far survives a crash;
        doing that often lowers compression efficiency.
        """
        self._check_open()
        if finalize_chunk:
            writer_flush = getattr(self._writer, "flush", None)
            if writer_flush is not None:
                writer_flush()
            else:  # pragma: no cover - mcap < 1.3 has no public flush
                self._writer._Writer__finalize_chunk()  # type: ignore[attr-defined]
            self._last_pos = self._stream.tell()
            self._durable_count = self._message_count
        self._stream.flush()

    def close(self) -> None:
        """Write the summary section and footer; close the file if we opened it.

        Safe to call more than once.
        """
        if self._closed:
            return
        self._closed = True
        try:
            self._writer.finish()
            self._stream.flush()
        finally:
            if self._owns_stream:
                self._stream.close()
