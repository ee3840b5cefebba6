# Paper model I (Figs. 7 and 8), conventional ANCF: flexible pendulum under gravity.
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
  formulation: ancf
  elements: [40]
  axial: mean-length
  dimensionless: true
  time_map: reanchored
  integrator: rk4
  dt: 1.0e-5
output:
  rate: 1000
