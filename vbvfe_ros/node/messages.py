"""The node's own messages (markers, diagnostics, clock) as rclpy objects or CDR bytes."""
import importlib
import struct

import numpy as np

from ..embedding import height
from ..io import cdr


def clock_cdr(t):
    """CDR bytes of a rosgraph_msgs/msg/Clock at t (s)."""
    sec, nsec = cdr.split_stamp(int(round(t * 1e9)))
    return cdr.ENCAPSULATION_HEADER + struct.pack("<iI", sec, nsec)


#: rosidl basic types: struct format (little endian), size
_BASIC = {"boolean": "?", "octet": "B", "char": "B", "uint8": "B", "int8": "b", "uint16": "H",
          "int16": "h", "uint32": "I", "int32": "i", "uint64": "Q", "int64": "q", "float": "f",
          "double": "d"}


def serialize(msg):
    """CDR bytes (XCDR1, little endian) of an rclpy message, what serialize_message gives but
    with every padding byte zero: Fast CDR leaves them uninitialised, so the same message would
    record as different bytes from run to run.  For the node's markers and diagnostics (a
    few a second): pure Python over the message's rosidl types."""
    from rosidl_parser import definition as d
    out = bytearray(cdr.ENCAPSULATION_HEADER)

    def pad(size):
        out.extend(bytes(-(len(out) - 4) % size))

    def basic(kind, value):
        fmt = _BASIC[kind]
        if isinstance(value, (bytes, bytearray)):
            value = value[0]
        pad(struct.calcsize(fmt))
        out.extend(struct.pack("<" + fmt, value))

    def string(value):
        data = value.encode("utf-8") + b"\0"
        pad(4)
        out.extend(struct.pack("<I", len(data)))
        out.extend(data)

    def write(kind, value):
        if isinstance(kind, d.BasicType):
            basic(kind.typename, value)
        elif isinstance(kind, d.AbstractString):
            string(value)
        elif isinstance(kind, d.NamespacedType):
            struct_(value)
        elif isinstance(kind, d.AbstractNestedType):
            items = list(value)
            if isinstance(kind, d.AbstractSequence):
                pad(4)
                out.extend(struct.pack("<I", len(items)))
                if isinstance(kind.value_type, d.BasicType):   # aligned even when empty
                    pad(struct.calcsize(_BASIC[kind.value_type.typename]))
            for item in items:
                write(kind.value_type, item)
        else:
            raise TypeError(f"cannot serialize a field of type {kind!r}")

    def struct_(m):
        for name, kind in zip(m.get_fields_and_field_types(), m.SLOT_TYPES):
            write(kind, getattr(m, name))

    struct_(msg)
    return bytes(out)


def message_class(type_name):
    """The rclpy message class of "pkg/msg/Type"."""
    pkg, _, name = type_name.split("/")
    return getattr(__import__(f"{pkg}.msg", fromlist=[name]), name)


def _stamp(msg_time_cls, t):
    sec, nsec = cdr.split_stamp(int(round(t * 1e9)))
    return msg_time_cls(sec=sec, nanosec=nsec)


def split_by_level(points, level):
    """(air points, water points) of a polyline (n, 3), cut where it crosses z = level."""
    z = height(points) - level
    air, water = [], []
    for k in range(len(points)):
        (air if z[k] >= 0.0 else water).append(points[k])
        if k + 1 < len(points) and (z[k] >= 0.0) != (z[k + 1] >= 0.0):
            f = z[k] / (z[k] - z[k + 1])
            cut = points[k] + f * (points[k + 1] - points[k])
            air.append(cut)
            water.append(cut)
    return np.array(air).reshape(-1, 3), np.array(water).reshape(-1, 3)


def marker_array(t, frame_id, points, level, junction, payload, width):
    """visualization_msgs/MarkerArray: the line in air (orange) and in water (blue), the
    junction of bodies A and B (green, if there is one) and the payload (grey, if any)."""
    from builtin_interfaces.msg import Time
    from geometry_msgs.msg import Point
    from std_msgs.msg import ColorRGBA
    from visualization_msgs.msg import Marker, MarkerArray

    stamp = _stamp(Time, t)
    out = MarkerArray()

    def marker(mid, kind, color, scale):
        m = Marker()
        m.header.stamp = stamp
        m.header.frame_id = frame_id
        m.ns = "tether"
        m.id = mid
        m.type = kind
        m.action = Marker.ADD
        m.pose.orientation.w = 1.0
        m.scale.x = m.scale.y = m.scale.z = float(scale)
        m.color = ColorRGBA(r=color[0], g=color[1], b=color[2], a=1.0)
        return m

    air, water = split_by_level(points, level)
    for mid, part, color in ((0, air, (1.0, 0.55, 0.1)), (1, water, (0.1, 0.45, 1.0))):
        m = marker(mid, Marker.LINE_STRIP, color, width)
        if len(part) < 2:
            m.action = Marker.DELETE
        m.points = [Point(x=float(p[0]), y=float(p[1]), z=float(p[2])) for p in part]
        out.markers.append(m)
    for mid, where, color, size in ((2, junction, (0.1, 0.8, 0.2), 4 * width),
                                    (3, payload, (0.6, 0.6, 0.6), 10 * width)):
        m = marker(mid, Marker.SPHERE, color, size)
        if where is None:
            m.action = Marker.DELETE
        else:
            m.pose.position = Point(x=float(where[0]), y=float(where[1]), z=float(where[2]))
        out.markers.append(m)
    return out


def diagnostic_array(t, name, level, message, values):
    """diagnostic_msgs/DiagnosticArray with one status; level 0 OK, 1 WARN, 2 ERROR."""
    from builtin_interfaces.msg import Time
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

    status = DiagnosticStatus(level=bytes([level]), name=name, message=message,
                              hardware_id="vbvfe_ros")
    status.values = [KeyValue(key=str(k), value=str(v)) for k, v in values.items()]
    out = DiagnosticArray()
    out.header.stamp = _stamp(Time, t)
    out.status = [status]
    return out
