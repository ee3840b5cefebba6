"""Model samples -> the ROS 2 messages of the tether topics (CDR bytes), shared by the headless
runner and the live node so that both publish and record the same contents."""
from .embedding import tangent_quaternions, to_world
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


def sample_messages(samples: Samples, i: int, top_position, frame_id=FRAME_ID):
    """[(topic, type, cdr bytes)] of sample i, in world coordinates (embedding.to_world) from
    the model's, planar (x, z) or spatial (x, y, z) as the samples' last axis says: positions
    and gradients (samples, nodes, d), top_force (samples, d); top_position (the model's d
    entries, as from top_motion) is the top as applied."""
    stamp = int(round(samples.t[i] * 1e9))
    return [
        ("/tether/nodes", TOPICS["/tether/nodes"],
         cdr.pose_array(stamp, frame_id, to_world(samples.positions[i]),
                        tangent_quaternions(samples.gradients[i]))),
        ("/tether/tension", TOPICS["/tether/tension"],
         cdr.float64_multiarray(samples.tension[i], label="tension")),
        ("/tether/top_force", TOPICS["/tether/top_force"],
         cdr.wrench_stamped(stamp, frame_id, to_world(samples.top_force[i]))),
        ("/tether/boundary", TOPICS["/tether/boundary"],
         cdr.float64_multiarray(samples.boundary[i], label=list(Samples.BOUNDARY_LABELS))),
        ("/tether/bodies", TOPICS["/tether/bodies"],
         cdr.float64_multiarray(samples.bodies[i], label=["N_A", "N_B"])),
        (TOP_POSE, TOPICS[TOP_POSE],
         cdr.pose_stamped(stamp, frame_id, to_world(top_position))),
    ]
