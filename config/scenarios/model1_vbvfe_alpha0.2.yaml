# Paper model I (Figs. 7 and 8), VB-VFE-ANCF with alpha = 0.2 m/s: flexible pendulum under
# gravity, L_A0 = L_B0 = 5 m.
# Ogawara, Kaczmarczyk, Terumichi, Sci. Rep. (2023). CC BY 4.0.
duration: 5.0
gravity: 9.81
tether:                       # fluorocarbon line
  length: 10.0
  diameter: 0.001
  density: 1780.0
  youngs_modulus: 1.3e9
  compression: true          # the paper's elastic beam pushes when compressed
  bending: linear            # the paper's bending, ½ EI ∫ |r''|² dx (curvature: the material curvature)
top:
  fixed: [0.0, 0.0, 0.0]      # pivot at the origin
bottom:
  type: free
initial:
  shape: straight
  angle_deg: 30.0             # from the downward vertical, towards +x, at rest
method:
  formulation: vb-vfe
  elements: [20, 20]
  initial_length_a: 5.0
  alpha: 0.2                  # m/s, the boundary moves down the tether
  axial: mean-length
  dimensionless: true
  time_map: reanchored
  integrator: rk4
  dt: 1.0e-5                  # initial step; the dimensionless step then follows the short body
output:
  rate: 1000
