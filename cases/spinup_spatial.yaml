# Spatial spin-up: Banerjee (1991), "Numerical Simulation", Eq. (26), Fig. 8.
# The 150 m WISP antenna (tube 0.0635 m x 0.00254 m, rho = 0.3644 kg/m,
# E = 1.96491e10 N/m^2, 30 links of 5 m) at fixed length, two-DOF hinges at the
# joints, attached to a base whose angular velocity is Eq. (26):
#   w_B = 0.001 b1 + (0.0174533/600) [t - (300/pi) sin(pi t/300)] b3, t <= 600 s,
#   w_B = 0.001 b1 + 0.0174533 b3 afterwards
# (a yaw spin-up of the Shuttle to 1 deg/s in 600 s while it pitches around the
# orbit).  The paper plots the tip's x (axial foreshortening), y and z.
name: spinup_spatial
beam:
  model: spatial
  mass_model: lumped      # the paper's model (Eq. 1); the default is distributed
  root_segment: paper     # OA massless, root spring Eq. 2d; the default is smooth (docs/theory.md 5.4)
  links: 30
  segment_length: 5.0
  rho: 0.3644
  E: 1.96491e10
  section:
    shape: tube
    diameter: 0.0635
    wall: 0.00254
base:
  rotation:
    type: eq26
    axis: [0, 0, 1]
    omega1: 0.0174533
    t1: 600
    bias: [0.001, 0, 0]
run:
  t_end: 1000
  output_interval: 1.0
  rtol: 1.0e-8
  atol: 1.0e-9
  probes: [50]
