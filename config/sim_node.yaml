# sim_node parameters (ros2 run vbvfe_ros sim_node --ros-args --params-file config/sim_node.yaml).
# Scene keys mirror the scenario file's keys (docs/scenario.md). Defaults: the drone_lowering
# scene (fluorocarbon line 10 m, payload 0.5 kg, drone 12 m above still water at z = 0).
/**:
  ros__parameters:
    gravity: 9.81    # gravitational acceleration along -z (m/s^2)
    tether.length: 10.0    # unstretched tether length L (m)
    tether.diameter: 0.001    # tether diameter D (m)
    tether.density: 1780.0    # tether material density (kg/m^3)
    tether.youngs_modulus: 1300000000.0    # Young's modulus E (Pa)
    tether.compression: false    # false: a line (no axial force when shorter than its rest length, it never pushes); true: the paper's elastic beam
    tether.damping_ratio: 0.02    # material damping: the damping ratio of the line's first axial mode (the payload bouncing on it)
    tether.bending: "linear"    # linear (in r'') | curvature (the material curvature, for large strain and curvature)
    top.fixed: [0.0, 0.0, 12.0]    # top end (the attachment point) [x, y, z] in frame_id (m), held until /drone/pose arrives; y != 0 starts the spatial model (method.dimension auto or 3; 2 refuses it)
    bottom.type: "payload"    # bottom end: free | payload
    bottom.mass: 0.5    # payload mass (kg)
    bottom.volume: 0.0002    # payload displaced volume (m^3)
    bottom.drag_area: 0.005    # payload frontal area for drag (m^2)
    bottom.drag_coefficient: 1.0    # payload drag coefficient
    water.level: 0.0    # initial z of the still water surface (m); /water_level moves it
    water.density: 1025.0    # water density (kg/m^3)
    water.drag_normal: 1.2    # Morison normal drag coefficient of the line
    water.drag_tangential: 0.008    # tangential drag coefficient of the line
    water.added_mass: 1.0    # added-mass coefficient of the line in water
    air.density: 0.0    # air density for air drag (kg/m^3); 0: no air drag
    air.drag_normal: 1.2    # normal drag coefficient of the line in air
    method.formulation: "vb-vfe"    # vb-vfe | ancf
    method.elements: [20, 20]    # [N_A, N_B] for vb-vfe, [N] for ancf
    method.initial_length_a: 0.0    # initial length of body A (m); 0: where the initial shape crosses the water
    method.alpha: "track"    # boundary speed (m/s), or 'track' to follow the water line
    method.alpha_max: 8.0    # largest |alpha| of the tracker (m/s)
    method.alpha_slew: 50.0    # largest |d alpha/dt| of the tracker (m/s^2)
    method.track_time: 0.3    # time constant of the tracker (s)
    method.vfe: "ale"    # ale | paper
    method.axial: "mean-length"    # mean-length | paper
    method.integrator: "rk4"    # rk4 | verlet | generalized-alpha
    method.dt: "auto"    # initial step (s), or 'auto' (explicit: 0.8 x the stability limit; generalized-alpha: one step a sample, at most 0.01 s)
    method.rho_inf: 0.8    # generalized-alpha: spectral radius at infinite frequency (0: the most numerical damping, 1: none)
    method.newton_tol: 1.0e-10   # generalized-alpha: Newton's tolerance x L on the positions (smaller: less drift over many small steps)
    method.dimensionless: true    # integrate the dimensionless equations
    method.dimension: "auto"    # the model: auto (planar while every input stays in the x-z plane, spatial from the first one that leaves it) | 2 (planar: a y is dropped and counted) | 3 (spatial from the start)
    winch.max_speed: 2.0    # largest payout speed of the drum, either way (m/s)
    winch.max_acceleration: 1.0    # largest change of the payout speed (m/s^2): a step of the command is followed at this rate
    winch.min_length: "auto"    # shortest line out (m, at most tether.length): the drum brakes to stop there; auto: 0.5 m, or tether.length if shorter
    winch.max_length: "auto"    # longest line out (m, at least tether.length): the drum brakes to stop there; auto: 3 x tether.length
    real_time_factor: 1.0    # simulated seconds per wall second; 0: as fast as possible
    publish_rate: 100.0    # output samples per simulated second (Hz)
    markers_rate: 10.0    # /tether/markers per simulated second (Hz); 0: none
    diagnostics_rate: 2.0    # /diagnostics per wall second (Hz)
    record: ""    # rosbag2 directory to record every stream into (must not exist); empty: no recording
    frame_id: "world"    # frame of every output and of the inputs
    sigma_warn: 0.38    # sigma* above which /diagnostics warns
    attach_offset: [0.0, 0.0, 0.0]    # where the tether is attached in the drone's body frame [x, y, z] (m): rotated by the pose's orientation and added to its position, it gives the top end
    lockstep: false    # advance only as /drone/pose arrives, to its stamp (deterministic replay)
    input.max_speed: 20.0    # a drone pose implying a faster jump than this is rejected (m/s)
    input.timeout: 1.0    # no pose for this long (simulated s): hold the last one and warn
    input.max_future: 0.5    # a pose stamped later than now + this is rejected (s)
    input.smoothing_time: 0.1    # time constant of the filter that turns poses into a smooth top motion (s)
    winch.command_timeout: 0.5    # no winch/speed_cmd for this long (simulated s): the command is set to 0 (the drum stops within its limits) and a warning logged
    water.max_rate: 2.0    # a water level that jumps faster than this is moved there at this rate (m/s)
