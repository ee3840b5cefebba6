#!/usr/bin/env bash
# Set up everything needed (venv, package, ROS 2 wheels) and run the tests.
# Usage: scripts/test.sh [pytest arguments...]   e.g. scripts/test.sh -q test/test_io.py
# Exits with pytest's exit code.
set -euo pipefail

# shellcheck source=scripts/setup_env.sh
. "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/setup_env.sh"

# Two processes, a test file each at a time (its module fixtures built once), on the
# machine's two cores; a node test takes a ROS domain of its own among all processes
# (test/ros_client.py).  -n 0 (given after these) runs it in one.  Plain pytest, as
# colcon test runs it, stays one process and needs no pytest-xdist.
exec "$VENV_PYTHON" -m pytest -n 2 --dist loadfile "$@"
