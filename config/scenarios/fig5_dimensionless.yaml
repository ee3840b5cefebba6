# Paper Fig. 5, dimensionless case: model I material (fluorocarbon pendulum), L = 1 m, the
# boundary moving up towards the pivot at alpha = -0.02 m/s, so body A shrinks from 0.5 m to
# 0.06 m in 22 s.  Dimensionless equations: the step shrinks with the short body and the run
# stays accurate.
# Ogawara, Kaczmarczyk, Terumichi, Sci. Rep. (2023). CC BY 4.0.
duration: 22.0
gravity: 9.81
tether:
  length: 1.0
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
  angle_deg: 30.0
method:
  formulation: vb-vfe
  elements: [10, 10]
  initial_length_a: 0.5       # L_A0 = L_B0 = 0.5 m
  alpha: -0.02                # m/s
  axial: mean-length
  dimensionless: true
  time_map: reanchored
  integrator: rk4
  dt: 1.0e-5
output:
  rate: 100
