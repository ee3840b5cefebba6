#!/usr/bin/env bash
# Set up everything needed and run the main job: sim_node and mission_node fly the default
# scene (config/scenarios/drone_lowering.yaml) through the ROS 2 topics, recorded to a
# rosbag2 directory under runs/; prints where it is and a one-line summary.  The drone also
# drifts 1 m sideways (y) over the mission, so the run goes on in the spatial model from the
# first pose off the x-z plane (method.dimension: auto); --drift-y 0 flies the scene as written.
# Usage: scripts/run.sh [vbvfe-fly options]   e.g. scripts/run.sh --out runs/my-flight
#        (vbvfe-fly --help lists them; the headless runner is .venv/bin/vbvfe-sim)
set -euo pipefail

# shellcheck source=scripts/setup_env.sh
. "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/setup_env.sh"

mkdir -p runs
exec "$(dirname "$VENV_PYTHON")/vbvfe-fly" --drift-y 1.0 "$@"
