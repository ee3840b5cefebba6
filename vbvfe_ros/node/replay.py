"""vbvfe-replay: republish a recording's inputs (/drone/pose, /water_level, /water/current,
/wind, /winch/speed_cmd) to a live sim_node.

The bytes go out exactly as they were received, in the order they were received.  Without
--lockstep they are paced by their log times (simulated time) at --rate × wall time.  With
--lockstep (for a node started with `lockstep: true`) each pose is followed by a wait for the
node to have handled it (its /clock at the pose's stamp, or its /diagnostics counting the
pose), and each water level, current, wind or winch command by a short pause, so the node sees
the same inputs in the same order at the same simulated times: its outputs repeat the recorded
ones bit for bit.

The inputs go out on drone/pose, water_level, water/current, wind and winch/speed_cmd,
relative names like the node's: ROS arguments after the others (`vbvfe-replay BAG --lockstep
--ros-args -r __ns:=/uav1`) send them to the node of a namespace.
"""
import argparse
import os
import sys
import time

from ..io.reader import raw_messages
from .inputs import POSE_REASONS
from .messages import message_class

INPUTS = {"/drone/pose": "geometry_msgs/msg/PoseStamped", "/water_level": "std_msgs/msg/Float64",
          "/water/current": "geometry_msgs/msg/Vector3Stamped",
          "/wind": "geometry_msgs/msg/Vector3Stamped",
          "/winch/speed_cmd": "std_msgs/msg/Float64"}


def split_ros_args(argv):
    """(this program's arguments, the ROS arguments): everything from --ros-args on is rclpy's."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if "--ros-args" in argv:
        i = argv.index("--ros-args")
        return argv[:i], argv[i:]
    return argv, []


def main(argv=None):
    parser = argparse.ArgumentParser(prog="vbvfe-replay", description=__doc__)
    parser.add_argument("recording", help="a rosbag2 directory or .mcap written by sim_node")
    parser.add_argument("--rate", type=float, default=1.0,
                        help="simulated seconds of the recording per wall second (0: no pacing)")
    parser.add_argument("--lockstep", action="store_true",
                        help="the node runs in lockstep: wait for it after every pose")
    parser.add_argument("--timeout", type=float, default=60.0,
                        help="give up when no node shows up for this long (s)")
    parser.add_argument("--pose-wait", type=float, default=30.0,
                        help="--lockstep: go on when a pose has neither moved the node's clock "
                             "nor been counted in its /diagnostics after this long (s): it was "
                             "lost")
    argv, ros_args = split_ros_args(argv)
    args = parser.parse_args(argv)
    try:
        inputs = raw_messages(args.recording, set(INPUTS))
    except (OSError, ValueError) as exc:
        print(f"vbvfe-replay: {args.recording}: {exc}", file=sys.stderr)
        return 2
    if not inputs:
        print(f"vbvfe-replay: {args.recording}: no input ({', '.join(INPUTS)})",
              file=sys.stderr)
        return 2

    import rclpy
    from rclpy.serialization import deserialize_message
    from diagnostic_msgs.msg import DiagnosticArray
    from rosgraph_msgs.msg import Clock

    rclpy.init(args=["vbvfe-replay", *ros_args])
    node = rclpy.create_node("vbvfe_replay")
    # recorded by their root names; sent in the namespace this process runs in
    pubs = {t: node.create_publisher(message_class(mt), t.lstrip("/"), 50)
            for t, mt in INPUTS.items()}
    pose_cls = message_class(INPUTS["/drone/pose"])
    clock = {"t": None, "handled": None, "rejected": 0}

    def on_clock(msg):
        clock["t"] = msg.clock.sec + 1e-9 * msg.clock.nanosec

    def on_diagnostics(msg):
        # the poses the node has handled so far, and refused: those do not move its clock
        for status in msg.status:
            counts = {kv.key: kv.value for kv in status.values}
            if "input.pose.accepted" in counts:
                rejected = sum(int(counts.get(f"input.pose.{r}", 0)) for r in POSE_REASONS)
                handled = rejected + int(counts["input.pose.accepted"])
                if clock["handled"] is None or handled >= clock["handled"]:
                    clock["handled"], clock["rejected"] = handled, rejected

    node.create_subscription(Clock, "/clock", on_clock, 50)
    node.create_subscription(DiagnosticArray, "/diagnostics", on_diagnostics, 50)

    def spin_until(pred, timeout):
        end = time.monotonic() + timeout
        while not pred():
            if time.monotonic() > end:
                return False
            rclpy.spin_once(node, timeout_sec=0.005)
        return True

    code = 0
    try:
        used = {t for _, t, _ in inputs}
        if not spin_until(lambda: clock["t"] is not None and all(
                pubs[t].get_subscription_count() > 0 for t in used), args.timeout):
            print("vbvfe-replay: no sim_node answers (/clock and the input topics)",
                  file=sys.stderr)
            return 3
        spin_until(lambda: False, 0.5)        # both ends of each topic have matched by now
        if args.lockstep and not spin_until(lambda: clock["handled"] is not None, args.timeout):
            print("vbvfe-replay: no /diagnostics from the node", file=sys.stderr)
            return 3
        handled = clock["handled"]            # the poses it has had: +1 with every pose sent
        t0, wall0 = inputs[0][0], time.monotonic()
        unanswered = lost = refused = 0
        for log_ns, topic, data in inputs:
            if args.rate > 0 and not args.lockstep:
                wait = wall0 + (log_ns - t0) * 1e-9 / args.rate - time.monotonic()
                if wait > 0:
                    spin_until(lambda: False, wait)
            pubs[topic].publish(data)
            if not args.lockstep:
                continue
            if topic != "/drone/pose":
                # a head start for the level (current, wind, winch command): the node takes
                # one and a pose that wait together in that order (its subscription order),
                # this keeps them apart
                spin_until(lambda: False, 0.02)
                continue
            st = deserialize_message(data, pose_cls).header.stamp
            stamp = st.sec + 1e-9 * st.nanosec
            before = clock["t"]
            handled += 1
            # a pose accepted and run to its stamp moves the clock at once; one refused, or
            # stamped short of the next sample, shows in the next /diagnostics
            moved = (lambda: clock["t"] > before and (stamp == 0 or clock["t"] >= stamp - 1e-9))
            if not spin_until(lambda: moved() or clock["handled"] >= handled, args.pose_wait):
                lost += 1
                handled -= 1
            elif not moved():
                unanswered += 1
        if args.lockstep:
            spin_until(lambda: clock["handled"] >= handled, args.pose_wait)
            refused = clock["rejected"]
        print(f"vbvfe-replay: {len(inputs)} inputs sent from {os.fspath(args.recording)}"
              + (f"; {unanswered} poses did not move the node's clock ({refused} rejected)"
                 if unanswered else "")
              + (f"; {lost} poses got no answer in {args.pose_wait:g} s (lost?)" if lost else ""))
    except KeyboardInterrupt:
        code = 130
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return code


if __name__ == "__main__":
    sys.exit(main())
