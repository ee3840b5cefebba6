# Paper model 0 (Fig. 6), VB-VFE-ANCF: free fall of a very flexible beam under gravity.
# Pivoted at the origin, released horizontal at rest.  The paper uses the dimensional equations
# of motion for model 0 and does not state alpha for it: alpha is 0 here (the boundary stays at
# mid-length).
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
  formulation: vb-vfe
  elements: [20, 20]
  initial_length_a: 0.6
  alpha: 0.0                  # not given in the paper
  axial: mean-length
  dimensionless: false
  integrator: rk4
  dt: 1.0e-5
output:
  rate: 1000
