#!/usr/bin/env bash
# Set up everything needed and run the main job: sim_node and mission_node fly the default
# mission, winch sampling (config/scenarios/winch_sampling.yaml): the drone flies out over
# still water in a light wind and hovers 8 m up while its winch lowers a water sampler from
# 4 m to 10 m of line out, through the surface, holds it there and reels it back in; then the
# drone flies on.  Everything goes through the ROS 2 topics (the drum's commands on
# /winch/speed_cmd) and is recorded to a rosbag2 directory under runs/; it prints where that
# is, a one-line summary of the flight, and one of the line: the peak tension at the drum,
# the length out, and when the sampler was wet.  The wind blows across the x-z plane, so the
# node goes on in the spatial model from the start (method.dimension: auto).
# Usage: scripts/run.sh [vbvfe-fly options]   e.g. scripts/run.sh --out runs/my-flight
#        scripts/run.sh --mission drone_lowering --drift-y 1.0   (the mission before: the
#        drone lowers a fixed line into the water, drifting 1 m sideways)
#        (vbvfe-fly --help lists them; the headless runner is .venv/bin/vbvfe-sim)
set -euo pipefail

# shellcheck source=scripts/setup_env.sh
. "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/setup_env.sh"

mkdir -p runs
exec "$(dirname "$VENV_PYTHON")/vbvfe-fly" "$@"
