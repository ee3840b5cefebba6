"""Model samples -> the ROS 2 messages of the tether and winch topics (CDR bytes), shared by
the headless runner and the live node so that both publish and record the same contents."""
from .embedding import tangent_quaternions, to_world
from .io import cdr
from .model import Samples

FRAME_ID = "world"
#: the top end as the model applies it (the runner's trajectory, the node's filtered drone
#: pose); /drone/pose is the node's input, the pose as received
TOP_POSE = "/tether/top_pose"
#: the drum: one joint "winch" whose position is the length out (m), velocity the payout
#: speed (m/s, + pays out) and effort the line's tension at the drum (N)
WINCH_STATE = "/winch/state"
WINCH_JOINT = "winch"
#: the drive's clamps (max_speed, max_acceleration, min_length, max_length), one message each
WINCH_EVENTS = "/winch/events"
EVENT_TYPE = "std_msgs/msg/String"

#: topic -> ROS 2 type, in the order they are written for one sample
TOPICS = {
    "/tether/nodes": "geometry_msgs/msg/PoseArray",
    "/tether/tension": "std_msgs/msg/Float64MultiArray",
    "/tether/top_force": "geometry_msgs/msg/WrenchStamped",
    "/tether/boundary": "std_msgs/msg/Float64MultiArray",
    "/tether/bodies": "std_msgs/msg/Float64MultiArray",
    TOP_POSE: "geometry_msgs/msg/PoseStamped",
    WINCH_STATE: "sensor_msgs/msg/JointState",
}

#: the columns of Samples.boundary that say where the drum is
_LENGTH_OUT = Samples.BOUNDARY_LABELS.index("length_out")
_PAYOUT_SPEED = Samples.BOUNDARY_LABELS.index("payout_speed")


def sample_messages(samples: Samples, i: int, top_position, frame_id=FRAME_ID):
    """[(topic, type, cdr bytes)] of sample i, in world coordinates (embedding.to_world) from
    the model's, planar (x, z) or spatial (x, y, z) as the samples' last axis says: positions
    and gradients (samples, nodes, d), top_force (samples, d); top_position (the model's d
    entries, as from top_motion) is the top as applied.  A winch changes the node count
    during a run and the samples of one call are padded to the largest: sample i's own
    nodes and elements (Samples.n_nodes_of) are what go out."""
    stamp = int(round(samples.t[i] * 1e9))
    n = samples.n_nodes_of(i)
    tension = samples.tension[i, :n - 1]
    boundary = samples.boundary[i]
    # the drum holds the top element's pull; a line never pushes on it
    at_drum = max(float(tension[0]), 0.0) if len(tension) else 0.0
    return [
        ("/tether/nodes", TOPICS["/tether/nodes"],
         cdr.pose_array(stamp, frame_id, to_world(samples.positions[i, :n]),
                        tangent_quaternions(samples.gradients[i, :n]))),
        ("/tether/tension", TOPICS["/tether/tension"],
         cdr.float64_multiarray(tension, label="tension")),
        ("/tether/top_force", TOPICS["/tether/top_force"],
         cdr.wrench_stamped(stamp, frame_id, to_world(samples.top_force[i]))),
        ("/tether/boundary", TOPICS["/tether/boundary"],
         cdr.float64_multiarray(boundary, label=list(Samples.BOUNDARY_LABELS))),
        ("/tether/bodies", TOPICS["/tether/bodies"],
         cdr.float64_multiarray(samples.bodies[i], label=["N_A", "N_B"])),
        (TOP_POSE, TOPICS[TOP_POSE],
         cdr.pose_stamped(stamp, frame_id, to_world(top_position))),
        (WINCH_STATE, TOPICS[WINCH_STATE],
         cdr.joint_state(stamp, frame_id, [WINCH_JOINT], [boundary[_LENGTH_OUT]],
                         [boundary[_PAYOUT_SPEED]], [at_drum])),
    ]


def event_text(t, kind, text):
    """The data of a /winch/events message: "t kind text" (t in s, to the microsecond)."""
    return f"{float(t):.6f} {kind} {text}"


class WinchEvents:
    """The drive's clamp events (t, kind, text) as /winch/events messages, each once and in
    time order, when the run has reached its time.  A new command plans the drum afresh:
    the clamps the old plan had ahead will not happen, and are dropped (replan)."""

    def __init__(self, events=()):
        self._pending = sorted((float(t), str(kind), str(text)) for t, kind, text in events)

    def replan(self, events, now):
        """The events of a plan that begins at `now` (s) replace those of the old plan after
        now (the ones at or before now have gone out already, at their sample)."""
        self._pending = sorted([e for e in self._pending if e[0] <= now]
                               + [(float(t), str(kind), str(text)) for t, kind, text in events])

    def due(self, t):
        """[(t_event, kind, (topic, type, cdr bytes))] of the events at or before t (s), in
        time order; they are not given again."""
        k = 0
        while k < len(self._pending) and self._pending[k][0] <= t + 1e-9:
            k += 1
        out, self._pending = self._pending[:k], self._pending[k:]
        return [(te, kind, (WINCH_EVENTS, EVENT_TYPE, cdr.string(event_text(te, kind, text))))
                for te, kind, text in out]
