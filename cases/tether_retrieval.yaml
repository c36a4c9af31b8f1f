# Tether retrieval: Banerjee (1991), "Numerical Simulation", Fig. 7.
# The WISP retraction case (150 m in links of L = 5 m, rho = 0.3644 kg/m, base
# spinning at 1 deg/s about b3) with zero bending stiffness (a tether: every
# hinge spring is zero) and half the retraction rate (Eq. 21 with
# v_max = 0.13333 m/s, t_max = 750 s).  The paper shows the deflection of
# nodes 1 (the tip) and 11 (50 m from the tip): the tether "flies off" before
# 15 m are retrieved.  Here that ends the run: a link would have to stretch
# for the remap of Eq. (22) to match, and boomdyn stops with exit status 1,
# keeping the history up to that instant.
name: tether_retrieval
beam:
  model: planar
  mass_model: lumped      # the paper's model (Eq. 1); the default is distributed
  root_segment: paper     # OA massless, root spring Eq. 2d; the default is smooth (docs/theory.md 5.4)
  segment_length: 5.0
  rho: 0.3644
  EI: 0
base:
  rotation:
    type: constant
    omega: [0, 0, 0.0174533]       # 1 deg/s
deployment:
  law: eq21
  mode: retract
  start_length: 150.0
  final_length: 5.0
  v_max: 0.13333
  t_max: 750.0
run:
  hold: 0
  output_interval: 1.0
  rtol: 1.0e-8
  atol: 1.0e-9
  probes: [50]
