"""Packaging for vbvfe_ros (ament_python; also installable with plain pip)."""

from glob import glob

from setuptools import find_packages, setup

package_name = "vbvfe_ros"

setup(
    name=package_name,
    version="0.1.0",
    description=(
        "Simulation of a tethered-drone tether as an ANCF beam model, "
        "with a ROS 2 node and headless MCAP recording."
    ),
    license="Apache-2.0",
    maintainer="vbvfe_ros developers",
    maintainer_email="vbvfe-ros@example.com",
    packages=find_packages(exclude=["test", "test.*"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/config", sorted(glob("config/*.yaml"))),
        ("share/" + package_name + "/config/scenarios", sorted(glob("config/scenarios/*.yaml"))),
        # ros2 launch vbvfe_ros sim.launch.yaml (or sim.launch.py)
        ("share/" + package_name + "/launch", sorted(glob("launch/*.launch.*"))),
    ],
    python_requires=">=3.10",
    install_requires=[
        "numpy",
        "numba",
        "scipy",
        "mcap",
        "mcap-ros2-support",
        "pyyaml",
        "matplotlib",
    ],
    extras_require={
        # ROS 2 Jazzy Python wheels, for the live node without a system ROS install
        "ros": [
            "ros-jazzy-rclpy",
            "ros-jazzy-rmw-fastrtps-cpp",
            "ros-jazzy-std-msgs",
            "ros-jazzy-geometry-msgs",
            "ros-jazzy-sensor-msgs",        # /winch/state (JointState)
            "ros-jazzy-rosgraph-msgs",
            "ros-jazzy-diagnostic-msgs",
            "ros-jazzy-visualization-msgs",
            "ros-jazzy-builtin-interfaces",
            "ros-jazzy-rcl-interfaces",
            "ros-jazzy-std-srvs",           # ~/reset and ~/pause of sim_node
            "ros-jazzy-ament-index-python",
        ],
        "test": [
            "pytest",
            "pytest-xdist",                 # the suite in two processes (scripts/test.sh)
            "rosbags",
            # `colcon build` of this package, as on a ROS 2 install (the test of `ros2 run`)
            "colcon-core",
            "colcon-bash",
            "colcon-ros",
            "colcon-python-setup-py",
            "colcon-library-path",
            "colcon-package-information",
            "ros-jazzy-ament-package",
            "distributed",
        ],
        # sweeps on a Dask cluster (vbvfe-analyze sweep --scheduler ADDRESS)
        "dask": [
            "distributed",
        ],
    },
    zip_safe=True,
    entry_points={
        "console_scripts": [
            "vbvfe-sim = vbvfe_ros.runner:main",
            "vbvfe-analyze = vbvfe_ros.analysis.cli:main",
            "sim_node = vbvfe_ros.node.sim_node:main",
            "mission_node = vbvfe_ros.node.mission_node:main",
            "vbvfe-fly = vbvfe_ros.node.fly:main",
            "vbvfe-replay = vbvfe_ros.node.replay:main",
        ],
    },
)
