# Spatial deployment (beyond the paper, which shows the spatial case only at
# fixed length): the WISP antenna (tube 0.0635 m x 0.00254 m, rho = 0.3644 kg/m,
# E = 1.96491e10 N/m^2, links of 5 m, two-DOF hinges) extruded from 5 m to
# 100 m at a constant 0.25 m/s from a base in nonplanar rotation:
# 1 deg/s about b3 (normal to the boom) with 0.002 rad/s about b1 (along it)
# and 0.001 rad/s about b2, then held at 100 m for 60 s.  The out-of-plane
# components of w_B drive the z deflection that a planar model cannot have.
name: spatial_deployment
beam:
  model: spatial
  mass_model: lumped      # the paper's model (Eq. 1); the default is distributed
  root_segment: paper     # OA massless, root spring Eq. 2d; the default is smooth (docs/theory.md 5.4)
  segment_length: 5.0
  rho: 0.3644
  E: 1.96491e10
  section:
    shape: tube
    diameter: 0.0635
    wall: 0.00254
base:
  rotation:
    type: constant
    omega: [0.002, 0.001, 0.0174533]
deployment:
  law: constant
  mode: extrude
  speed: 0.25
  start_length: 5.0
  final_length: 100.0
run:
  hold: 60
  output_interval: 1.0
  rtol: 1.0e-8
  atol: 1.0e-9
  probes: [50]
