"""Model samples -> the ROS 2 messages of the tether topics (CDR bytes), shared by the headless
runner and the live node so that both publish and record the same contents."""
import numpy as np

from .io import cdr
from .model import Samples

FRAME_ID = "world"
#: the top end as the model applies it (the runner's trajectory, the node's filtered drone
#: pose); /drone/pose is the node's input, the pose as received
TOP_POSE = "/tether/top_pose"

#: topic -> ROS 2 type, in the order they are written for one sample
TOPICS = {
    "/tether/nodes": "geometry_msgs/msg/PoseArray",
    "/tether/tension": "std_msgs/msg/Float64MultiArray",
    "/tether/top_force": "geometry_msgs/msg/WrenchStamped",
    "/tether/boundary": "std_msgs/msg/Float64MultiArray",
    "/tether/bodies": "std_msgs/msg/Float64MultiArray",
    TOP_POSE: "geometry_msgs/msg/PoseStamped",
}


def to_3d(xz):
    """Planar (…, 2) arrays in the x–z plane -> (…, 3) with y = 0."""
    xz = np.asarray(xz, dtype=float)
    out = np.zeros(xz.shape[:-1] + (3,))
    out[..., 0] = xz[..., 0]
    out[..., 2] = xz[..., 1]
    return out


def tangent_quaternions(gradients):
    """Quaternions (x, y, z, w) turning the x axis onto each planar tangent (a rotation about
    y by φ takes x̂ to (cos φ, 0, −sin φ))."""
    g = np.asarray(gradients, dtype=float)
    phi = np.arctan2(-g[..., 1], g[..., 0])
    quat = np.zeros(g.shape[:-1] + (4,))
    quat[..., 1] = np.sin(phi / 2)
    quat[..., 3] = np.cos(phi / 2)
    return quat


def sample_messages(samples: Samples, i: int, top_position, frame_id=FRAME_ID):
    """[(topic, type, cdr bytes)] of sample i; top_position (x, z) is the top as applied."""
    stamp = int(round(samples.t[i] * 1e9))
    return [
        ("/tether/nodes", TOPICS["/tether/nodes"],
         cdr.pose_array(stamp, frame_id, to_3d(samples.positions[i]),
                        tangent_quaternions(samples.gradients[i]))),
        ("/tether/tension", TOPICS["/tether/tension"],
         cdr.float64_multiarray(samples.tension[i], label="tension")),
        ("/tether/top_force", TOPICS["/tether/top_force"],
         cdr.wrench_stamped(stamp, frame_id, to_3d(samples.top_force[i]))),
        ("/tether/boundary", TOPICS["/tether/boundary"],
         cdr.float64_multiarray(samples.boundary[i], label=list(Samples.BOUNDARY_LABELS))),
        ("/tether/bodies", TOPICS["/tether/bodies"],
         cdr.float64_multiarray(samples.bodies[i], label=["N_A", "N_B"])),
        (TOP_POSE, TOPICS[TOP_POSE],
         cdr.pose_stamped(stamp, frame_id, to_3d(top_position))),
    ]
