# Air–water scene, winch sampling: a drone flies out at 8 m above still water with a 0.5 kg
# water sampler on 4 m of fluorocarbon line, hovers, and its winch lowers the sampler through
# the surface, holds it about 2 m under water, and reels it back in before the drone flies on;
# a light wind (2 m/s along x, 1 m/s across) blows all the while.  The drone's course and the
# wind both leave the x–z plane: the scene is spatial.
# - top: at rest at (0, 0, 8) until 1 s, out to (10, 2) m by 9 s (a minimum-jerk move, at
#   most 2.4 m/s, drifting 1 m sideways (y) for every 5 m out), hovering until 49 s, on to
#   (20, 4) m by 57 s, at rest to the end (rows every 0.5 s: the model runs a clamped cubic
#   spline through them);
# - winch: 0.5 m/s from 13 to 24 s (1 s ramps from 12 s and to 25 s) pays out 6 m, 4 m to
#   10 m out; held 10 s; reeled in the same way from 35 to 48 s, back to 4 m.  The sampler
#   goes in at about t = 20 s (with 8 m out) and comes out at about t = 40 s.
# method.initial_length_a is not used: the line starts in air, as one body of N_A + N_B = 20
# elements of 0.2 m; the drum adds and removes elements as it pays out and reels in (50 at
# 10 m), and the step follows the shortest element (the winch's step rule).
duration: 60.0
gravity: 9.81
tether:                       # fluorocarbon line (paper model I), 4 m out at t = 0
  length: 4.0
  diameter: 0.001
  density: 1780.0
  youngs_modulus: 1.3e9
top:
  trajectory:                 # [t, x, y, z]
    - [0, 0, 0.0, 8]
    - [0.5, 0, 0.0, 8]
    - [1, 0, 0.0, 8]
    - [1.5, 0.02218, 0.00444, 8]
    - [2, 0.16052, 0.0321, 8]
    - [2.5, 0.48769, 0.09754, 8]
    - [3, 1.03516, 0.20703, 8]
    - [3.5, 1.80006, 0.36001, 8]
    - [4, 2.75208, 0.55042, 8]
    - [4.5, 3.84027, 0.76805, 8]
    - [5, 5, 1, 8]
    - [5.5, 6.15973, 1.23195, 8]
    - [6, 7.24792, 1.44958, 8]
    - [6.5, 8.19994, 1.63999, 8]
    - [7, 8.96484, 1.79297, 8]
    - [7.5, 9.51231, 1.90246, 8]
    - [8, 9.83948, 1.9679, 8]
    - [8.5, 9.97782, 1.99556, 8]
    - [9, 10, 2, 8]
    - [9.5, 10, 2, 8]
    - [10, 10, 2, 8]
    - [10.5, 10, 2, 8]
    - [11, 10, 2, 8]
    - [11.5, 10, 2, 8]
    - [12, 10, 2, 8]
    - [12.5, 10, 2, 8]
    - [13, 10, 2, 8]
    - [13.5, 10, 2, 8]
    - [14, 10, 2, 8]
    - [14.5, 10, 2, 8]
    - [15, 10, 2, 8]
    - [15.5, 10, 2, 8]
    - [16, 10, 2, 8]
    - [16.5, 10, 2, 8]
    - [17, 10, 2, 8]
    - [17.5, 10, 2, 8]
    - [18, 10, 2, 8]
    - [18.5, 10, 2, 8]
    - [19, 10, 2, 8]
    - [19.5, 10, 2, 8]
    - [20, 10, 2, 8]
    - [20.5, 10, 2, 8]
    - [21, 10, 2, 8]
    - [21.5, 10, 2, 8]
    - [22, 10, 2, 8]
    - [22.5, 10, 2, 8]
    - [23, 10, 2, 8]
    - [23.5, 10, 2, 8]
    - [24, 10, 2, 8]
    - [24.5, 10, 2, 8]
    - [25, 10, 2, 8]
    - [25.5, 10, 2, 8]
    - [26, 10, 2, 8]
    - [26.5, 10, 2, 8]
    - [27, 10, 2, 8]
    - [27.5, 10, 2, 8]
    - [28, 10, 2, 8]
    - [28.5, 10, 2, 8]
    - [29, 10, 2, 8]
    - [29.5, 10, 2, 8]
    - [30, 10, 2, 8]
    - [30.5, 10, 2, 8]
    - [31, 10, 2, 8]
    - [31.5, 10, 2, 8]
    - [32, 10, 2, 8]
    - [32.5, 10, 2, 8]
    - [33, 10, 2, 8]
    - [33.5, 10, 2, 8]
    - [34, 10, 2, 8]
    - [34.5, 10, 2, 8]
    - [35, 10, 2, 8]
    - [35.5, 10, 2, 8]
    - [36, 10, 2, 8]
    - [36.5, 10, 2, 8]
    - [37, 10, 2, 8]
    - [37.5, 10, 2, 8]
    - [38, 10, 2, 8]
    - [38.5, 10, 2, 8]
    - [39, 10, 2, 8]
    - [39.5, 10, 2, 8]
    - [40, 10, 2, 8]
    - [40.5, 10, 2, 8]
    - [41, 10, 2, 8]
    - [41.5, 10, 2, 8]
    - [42, 10, 2, 8]
    - [42.5, 10, 2, 8]
    - [43, 10, 2, 8]
    - [43.5, 10, 2, 8]
    - [44, 10, 2, 8]
    - [44.5, 10, 2, 8]
    - [45, 10, 2, 8]
    - [45.5, 10, 2, 8]
    - [46, 10, 2, 8]
    - [46.5, 10, 2, 8]
    - [47, 10, 2, 8]
    - [47.5, 10, 2, 8]
    - [48, 10, 2, 8]
    - [48.5, 10, 2, 8]
    - [49, 10, 2, 8]
    - [49.5, 10.0222, 2.00444, 8]
    - [50, 10.1605, 2.0321, 8]
    - [50.5, 10.4877, 2.09754, 8]
    - [51, 11.0352, 2.20704, 8]
    - [51.5, 11.8001, 2.36002, 8]
    - [52, 12.7521, 2.55042, 8]
    - [52.5, 13.8403, 2.76806, 8]
    - [53, 15, 3, 8]
    - [53.5, 16.1597, 3.23194, 8]
    - [54, 17.2479, 3.44958, 8]
    - [54.5, 18.1999, 3.63998, 8]
    - [55, 18.9648, 3.79296, 8]
    - [55.5, 19.5123, 3.90246, 8]
    - [56, 19.8395, 3.9679, 8]
    - [56.5, 19.9778, 3.99556, 8]
    - [57, 20, 4, 8]
    - [57.5, 20, 4, 8]
    - [58, 20, 4, 8]
    - [58.5, 20, 4, 8]
    - [59, 20, 4, 8]
    - [59.5, 20, 4, 8]
    - [60, 20, 4, 8]
bottom:                       # the sampler: 0.5 kg, 0.3 L, about 9 cm across
  type: payload
  mass: 0.5
  volume: 3.0e-4
  drag_area: 0.0064
  drag_coefficient: 1.0
initial:
  shape: equilibrium          # hanging at rest under the drone (in the wind)
water:
  level: 0.0
  density: 1025.0
air:
  density: 1.225
  wind: [2.0, 1.0, 0.0]
winch:
  speed:                      # [t, v], m/s, > 0 pays out
    - [0, 0.0]
    - [12, 0.0]
    - [13, 0.5]
    - [24, 0.5]
    - [25, 0.0]
    - [35, 0.0]
    - [36, -0.5]
    - [47, -0.5]
    - [48, 0.0]
  min_length: 1.0
  max_length: 12.0            # what the drum holds
  max_speed: 1.0
  max_acceleration: 1.0
method:
  formulation: vb-vfe
  elements: [16, 4]
  alpha: track
  alpha_max: 1.0              # m/s: the crossing runs along the line at the drum's 0.5 m/s
  track_time: 0.3
  dimensionless: true
  integrator: rk4
  dt: auto                    # 0.8 x the RK4 stability limit at the start, then the same
                              # Courant number on the shortest element
output:
  rate: 100
