# Spatial retraction (beyond the paper, which shows the spatial case only at
# fixed length): the WISP antenna (tube 0.0635 m x 0.00254 m, rho = 0.3644 kg/m,
# E = 1.96491e10 N/m^2, links of 5 m, two-DOF hinges), 100 m out, retracted to
# 20 m with the paper's Eq. (21) law (v_max = 0.26666 m/s, t_max = 750 s) into a
# base in nonplanar rotation: 1 deg/s about b3 with 0.002 rad/s about b1 and
# 0.001 rad/s about b2.  Each retraction remaps both transverse components
# (y, z) of every remaining particle's position and velocity.
name: spatial_retraction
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
  law: eq21
  mode: retract
  start_length: 100.0
  final_length: 20.0
  v_max: 0.26666
  t_max: 750.0
run:
  hold: 30
  output_interval: 1.0
  rtol: 3.0e-10             # energy balance 4.1e-7 (at 1e-9: 1.1e-6)
  atol: 3.0e-11
  probes: [50]
