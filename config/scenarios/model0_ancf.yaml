# Paper model 0 (Fig. 6), conventional ANCF: free fall of a very flexible beam under gravity.
# Pivoted at the origin, released horizontal at rest.  The paper uses the dimensional equations
# of motion for model 0.
# Ogawara, Kaczmarczyk, Terumichi, Sci. Rep. (2023). CC BY 4.0.
duration: 1.0
gravity: 9.81
tether:
  length: 1.2
  diameter: 0.05
  density: 5540.0
  youngs_modulus: 0.7e6
  compression: true          # the paper's elastic beam pushes when compressed
  bending: linear            # the paper's bending, ½ EI ∫ |r''|² dx (curvature: the material curvature)
top:
  fixed: [0.0, 0.0, 0.0]      # pivot at the origin
bottom:
  type: free
initial:
  shape: straight
  angle_deg: 90.0             # horizontal along +x, at rest
method:
  formulation: ancf
  elements: [40]
  axial: mean-length
  dimensionless: false
  integrator: rk4
  dt: 1.0e-5                  # axial wave sqrt(E/rho) = 11.2 m/s over 0.03 m: far below the limit
output:
  rate: 1000
