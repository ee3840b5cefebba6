# sim_node with its parameter file, and mission_node if asked, in a namespace.
#   ros2 launch vbvfe_ros sim.launch.yaml
#   ros2 launch vbvfe_ros sim.launch.yaml namespace:=uav1 mission:=true
# The topics are relative (namespace uav1: /uav1/tether/top_force, /uav1/drone/pose, ...);
# /clock and /diagnostics stay absolute. sim.launch.py beside this file does the same.
# While it runs: ros2 param set /sim_node real_time_factor 2.0 (docs/node.md, live parameters).
launch:
  - let:
      name: share
      value: "$(find-pkg-share vbvfe_ros)"
  - arg:
      name: namespace
      default: ""
      description: "namespace of the nodes and of their topics; empty: the root"
  - arg:
      name: use_sim_time
      default: "true"
      description: "the nodes' clock is the simulated time sim_node publishes on /clock"
  - arg:
      name: params_file
      default: "$(var share)/config/sim_node.yaml"
      description: "sim_node's parameter file"
  - arg:
      name: mission
      default: "false"
      description: "also start mission_node, which flies the scenario's top.trajectory"
  - arg:
      name: scenario
      default: "$(var share)/config/scenarios/drone_lowering.yaml"
      description: "mission_node's scenario file (with mission:=true)"
  - node:
      pkg: vbvfe_ros
      exec: sim_node
      name: sim_node
      namespace: "$(var namespace)"
      output: screen
      param:
        - from: "$(var params_file)"
        - name: use_sim_time
          value: "$(var use_sim_time)"
  - node:
      if: "$(var mission)"
      pkg: vbvfe_ros
      exec: mission_node
      name: mission_node
      namespace: "$(var namespace)"
      output: screen
      param:
        - name: scenario
          value: "$(var scenario)"
        - name: use_sim_time
          value: "$(var use_sim_time)"
