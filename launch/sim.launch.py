"""sim_node with its parameter file, and mission_node if asked, in a namespace.

    ros2 launch vbvfe_ros sim.launch.py
    ros2 launch vbvfe_ros sim.launch.py namespace:=uav1 mission:=true

The same as sim.launch.yaml beside this file.  The topics are relative (namespace uav1:
/uav1/tether/top_force, /uav1/drone/pose, ...); /clock and /diagnostics stay absolute.
"""
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration, PathJoinSubstitution
from launch_ros.actions import Node
from launch_ros.substitutions import FindPackageShare

PACKAGE = "vbvfe_ros"


def generate_launch_description():
    share = FindPackageShare(PACKAGE)
    namespace = LaunchConfiguration("namespace")
    use_sim_time = LaunchConfiguration("use_sim_time")
    return LaunchDescription([
        DeclareLaunchArgument(
            "namespace", default_value="",
            description="namespace of the nodes and of their topics; empty: the root"),
        DeclareLaunchArgument(
            "use_sim_time", default_value="true",
            description="the nodes' clock is the simulated time sim_node publishes on /clock"),
        DeclareLaunchArgument(
            "params_file", default_value=PathJoinSubstitution([share, "config", "sim_node.yaml"]),
            description="sim_node's parameter file"),
        DeclareLaunchArgument(
            "mission", default_value="false",
            description="also start mission_node, which flies the scenario's top.trajectory"),
        DeclareLaunchArgument(
            "scenario",
            default_value=PathJoinSubstitution([share, "config", "scenarios",
                                                "drone_lowering.yaml"]),
            description="mission_node's scenario file (with mission:=true)"),
        Node(
            package=PACKAGE, executable="sim_node", name="sim_node", namespace=namespace,
            output="screen",
            parameters=[LaunchConfiguration("params_file"), {"use_sim_time": use_sim_time}]),
        Node(
            package=PACKAGE, executable="mission_node", name="mission_node",
            namespace=namespace, output="screen",
            parameters=[{"scenario": LaunchConfiguration("scenario"),
                         "use_sim_time": use_sim_time}],
            condition=IfCondition(LaunchConfiguration("mission"))),
    ])
