# Paper model II (Figs. 9 and 10), conventional ANCF: flexible beam pinned at both ends, zero
# gravity, released at rest from a sine deflection.
# Ogawara, Kaczmarczyk, Terumichi, Sci. Rep. (2023). CC BY 4.0.
duration: 1.0
gravity: 0.0                  # model II is weightless
tether:
  length: 1.0
  diameter: 0.001
  density: 5540.0
  youngs_modulus: 0.7e6
  compression: true          # the paper's elastic beam pushes when compressed
  bending: linear            # the paper's bending, ½ EI ∫ |r''|² dx (curvature: the material curvature)
top:
  fixed: [0.0, 0.0, 0.0]      # pin at the origin
bottom:
  type: pinned
  point: [1.0, 0.0, 0.0]      # pin at (L, 0)
initial:
  shape: sine
  amplitude: 0.1              # m, along z, at rest
method:
  formulation: ancf
  elements: [40]
  axial: mean-length
  dimensionless: true
  time_map: reanchored
  integrator: rk4
  dt: 1.0e-6
output:
  rate: 1000
