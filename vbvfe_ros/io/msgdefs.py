"""ROS 2 ``ros2msg`` schema texts for the message types vbvfe_ros records.

The ``.msg`` files below are verbatim copies of the ROS 2 Jazzy interface
definitions (``share/<pkg>/msg/<Type>.msg`` of the installed packages), so
that recordings can be written without a ROS 2 installation.  A test checks
them against the installed files whenever those are present.

:func:`schema_text` concatenates a type's definition with all of its nested
definitions exactly the way rosbag2 does when it writes an MCAP file (see
``LocalMessageDefinitionSource::get_full_text`` in rosbag2_cpp):

* the top-level ``.msg`` text comes first, without a delimiter;
* each dependency follows depth-first, each type only once, dependencies of a
  message visited in sorted order of their names as written in the ``.msg``;
* every dependency is preceded by ``"\\n"``, a line of 80 ``=`` and a line
  ``MSG: pkg/Type`` (the name as it is spelt in the referring field).

Types that are not embedded are read from an installed ROS 2 package
(``share/<pkg>/msg/<Type>.msg`` under ``AMENT_PREFIX_PATH`` or this
interpreter's prefix): the live node always runs where they are installed.
"""

from __future__ import annotations

import json
import os
import re
import sys
from functools import lru_cache

__all__ = [
    "MSG_TEXTS",
    "SEPARATOR",
    "dependencies",
    "normalize_type_name",
    "schema_text",
    "supported_types",
    "type_hash",
]

#: The delimiter line that precedes each nested definition.
SEPARATOR = "=" * 80

# Same expression rosbag2 uses to find field types in a .msg text
# ("foo_msgs/Bar" in "foo_msgs/Bar[] bar"): the first token of a line.
_MSG_FIELD_TYPE_RE = re.compile(r"(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+")

_PRIMITIVE_TYPES = frozenset(
    {
        "bool", "byte", "char", "float32", "float64", "int8", "uint8",
        "int16", "uint16", "int32", "uint32", "int64", "uint64", "string",
    }
)

# Verbatim .msg files of ROS 2 Jazzy (builtin_interfaces 2.0.x,
# std_msgs / geometry_msgs / sensor_msgs 5.3.x).  A trailing blank of the original
# is written as \x20 so that editors do not strip it.
MSG_TEXTS: dict[str, str] = {
    "builtin_interfaces/msg/Time": """\
# This message communicates ROS Time defined here:
# https://design.ros2.org/articles/clock_and_time.html

# The seconds component, valid over all int32 values.
int32 sec

# The nanoseconds component, valid in the range [0, 1e9), to be added to the seconds component.\x20
# e.g.
# The time -1.7 seconds is represented as {sec: -2, nanosec: 3e8}
# The time 1.7 seconds is represented as {sec: 1, nanosec: 7e8}
uint32 nanosec
""",
    "std_msgs/msg/Header": """\
# Standard metadata for higher-level stamped data types.
# This is generally used to communicate timestamped data
# in a particular coordinate frame.

# Two-integer timestamp that is expressed as seconds and nanoseconds.
builtin_interfaces/Time stamp

# Transform frame with which this data is associated.
string frame_id
""",
    "std_msgs/msg/Float64": """\
# This was originally provided as an example message.
# It is deprecated as of Foxy
# It is recommended to create your own semantically meaningful message.
# However if you would like to continue using this please use the equivalent in example_msgs.

float64 data
""",
    "std_msgs/msg/String": """\
# This was originally provided as an example message.
# It is deprecated as of Foxy
# It is recommended to create your own semantically meaningful message.
# However if you would like to continue using this please use the equivalent in example_msgs.

string data
""",
    "std_msgs/msg/MultiArrayDimension": """\
# This was originally provided as an example message.
# It is deprecated as of Foxy
# It is recommended to create your own semantically meaningful message.
# However if you would like to continue using this please use the equivalent in example_msgs.

string label   # label of given dimension
uint32 size    # size of given dimension (in type units)
uint32 stride  # stride of given dimension
""",
    "std_msgs/msg/MultiArrayLayout": """\
# This was originally provided as an example message.
# It is deprecated as of Foxy
# It is recommended to create your own semantically meaningful message.
# However if you would like to continue using this please use the equivalent in example_msgs.

# The multiarray declares a generic multi-dimensional array of a
# particular data type.  Dimensions are ordered from outer most
# to inner most.
#
# Accessors should ALWAYS be written in terms of dimension stride
# and specified outer-most dimension first.
#
# multiarray(i,j,k) = data[data_offset + dim_stride[1]*i + dim_stride[2]*j + k]
#
# A standard, 3-channel 640x480 image with interleaved color channels
# would be specified as:
#
# dim[0].label  = "height"
# dim[0].size   = 480
# dim[0].stride = 3*640*480 = 921600  (note dim[0] stride is just size of image)
# dim[1].label  = "width"
# dim[1].size   = 640
# dim[1].stride = 3*640 = 1920
# dim[2].label  = "channel"
# dim[2].size   = 3
# dim[2].stride = 3
#
# multiarray(i,j,k) refers to the ith row, jth column, and kth channel.

MultiArrayDimension[] dim # Array of dimension properties
uint32 data_offset        # padding bytes at front of data
""",
    "std_msgs/msg/Float64MultiArray": """\
# This was originally provided as an example message.
# It is deprecated as of Foxy
# It is recommended to create your own semantically meaningful message.
# However if you would like to continue using this please use the equivalent in example_msgs.

# Please look at the MultiArrayLayout message definition for
# documentation on all multiarrays.

MultiArrayLayout  layout        # specification of data layout
float64[]         data          # array of data
""",
    "geometry_msgs/msg/Point": """\
# This contains the position of a point in free space
float64 x
float64 y
float64 z
""",
    "geometry_msgs/msg/Quaternion": """\
# This represents an orientation in free space in quaternion form.

float64 x 0
float64 y 0
float64 z 0
float64 w 1
""",
    "geometry_msgs/msg/Pose": """\
# A representation of pose in free space, composed of position and orientation.

Point position
Quaternion orientation
""",
    "geometry_msgs/msg/PoseArray": """\
# An array of poses with a header for global reference.

std_msgs/Header header

Pose[] poses
""",
    "geometry_msgs/msg/PoseStamped": """\
# A Pose with reference coordinate frame and timestamp

std_msgs/Header header
Pose pose
""",
    "geometry_msgs/msg/Vector3": """\
# This represents a vector in free space.

# This is semantically different than a point.
# A vector is always anchored at the origin.
# When a transform is applied to a vector, only the rotational component is applied.

float64 x
float64 y
float64 z
""",
    "geometry_msgs/msg/Vector3Stamped": """\
# This represents a Vector3 with reference coordinate frame and timestamp

# Note that this follows vector semantics with it always anchored at the origin,
# so the rotational elements of a transform are the only parts applied when transforming.

std_msgs/Header header
Vector3 vector
""",
    "geometry_msgs/msg/Wrench": """\
# This represents force in free space, separated into its linear and angular parts.

Vector3  force
Vector3  torque
""",
    "geometry_msgs/msg/WrenchStamped": """\
# A wrench with reference coordinate frame and timestamp

std_msgs/Header header
Wrench wrench
""",
    "sensor_msgs/msg/JointState": """\
# This is a message that holds data to describe the state of a set of torque controlled joints.
#
# The state of each joint (revolute or prismatic) is defined by:
#  * the position of the joint (rad or m),
#  * the velocity of the joint (rad/s or m/s) and
#  * the effort that is applied in the joint (Nm or N).
#
# Each joint is uniquely identified by its name
# The header specifies the time at which the joint states were recorded. All the joint states
# in one message have to be recorded at the same time.
#
# This message consists of a multiple arrays, one for each part of the joint state.
# The goal is to make each of the fields optional. When e.g. your joints have no
# effort associated with them, you can leave the effort array empty.
#
# All arrays in this message should have the same size, or be empty.
# This is the only way to uniquely associate the joint name with the correct
# states.

std_msgs/Header header

string[] name
float64[] position
float64[] velocity
float64[] effort
""",
}


def normalize_type_name(type_name: str) -> str:
    """Return ``pkg/msg/Type`` for ``pkg/msg/Type`` or ``pkg/Type``."""
    parts = type_name.strip().split("/")
    if len(parts) == 2:
        return f"{parts[0]}/msg/{parts[1]}"
    if len(parts) == 3 and parts[1] == "msg":
        return type_name.strip()
    raise ValueError(f"not a ROS 2 message type name: {type_name!r}")


def supported_types() -> list[str]:
    """All message types (``pkg/msg/Type``) with an embedded definition."""
    return sorted(MSG_TEXTS)


def _prefixes() -> list[str]:
    """Install prefixes that may hold ``share/<pkg>/msg``: the ament prefixes, then this
    interpreter's own prefix (ROS 2 wheels install the interface files there)."""
    out = [p for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    return out + [sys.prefix]


def installed_interface_file(type_name: str, suffix: str) -> str | None:
    """Path of ``share/<pkg>/msg/<Type><suffix>`` of an installed ROS 2 package, or None."""
    pkg, _, name = normalize_type_name(type_name).split("/")
    for prefix in _prefixes():
        path = os.path.join(prefix, "share", pkg, "msg", name + suffix)
        if os.path.isfile(path):
            return path
    return None


@lru_cache(maxsize=None)
def type_hash(type_name: str) -> str:
    """The ``RIHS01_…`` type description hash of an installed type ('' if not installed)."""
    path = installed_interface_file(type_name, ".json")
    if path is None:
        return ""
    with open(path, encoding="utf-8") as f:
        hashes = json.load(f).get("type_hashes", [])
    for entry in hashes:
        if entry.get("type_name") == normalize_type_name(type_name):
            return entry.get("hash_string", "")
    return ""


@lru_cache(maxsize=None)
def _msg_text(type_name: str) -> str:
    """The embedded .msg text, else the installed one (``share/<pkg>/msg/<Type>.msg``)."""
    key = normalize_type_name(type_name)
    if key in MSG_TEXTS:
        return MSG_TEXTS[key]
    path = installed_interface_file(key, ".msg")
    if path is None:
        raise KeyError(
            f"no .msg definition for {type_name!r}: not embedded "
            f"({', '.join(supported_types())}) and not installed"
        )
    with open(path, encoding="utf-8") as f:
        return f.read()


def dependencies(type_name: str) -> list[str]:
    """Direct non-primitive field types of ``type_name``, as rosbag2 orders them.

    Names are returned as spelt in the ``.msg`` (``std_msgs/Header``), with
    same-package references qualified by the package (``Pose`` in a
    geometry_msgs message becomes ``geometry_msgs/Pose``), sorted like a
    ``std::set<std::string>``.
    """
    package = normalize_type_name(type_name).split("/")[0]
    deps = set()
    for match in _MSG_FIELD_TYPE_RE.finditer(_msg_text(type_name)):
        field_type = match.group(1)
        if field_type in _PRIMITIVE_TYPES:
            continue
        deps.add(field_type if "/" in field_type else f"{package}/{field_type}")
    return sorted(deps)


@lru_cache(maxsize=None)
def schema_text(type_name: str) -> str:
    """The complete ``ros2msg`` schema of ``type_name`` (``pkg/msg/Type``).

    This is the text to store in an MCAP Schema record with encoding
    ``ros2msg`` and name ``pkg/msg/Type``.
    """
    seen: set[str] = set()

    def append_recursive(name: str, depth: int) -> str:
        if depth <= 0:
            raise RecursionError(f"message definition of {type_name} nests too deeply")
        result = _msg_text(name)
        for dep in dependencies(name):
            if dep not in seen:
                seen.add(dep)
                result += f"\n{SEPARATOR}\nMSG: {dep}\n"
                result += append_recursive(dep, depth - 1)
        return result

    return append_recursive(normalize_type_name(type_name), 50)
