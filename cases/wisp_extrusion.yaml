# converge: --at length=130.5
# WISP antenna extrusion: Banerjee (1991), "Numerical Simulation", Fig. 5.
# A tube 0.0635 m in diameter with a 0.00254 m wall, rho = 0.3644 kg/m,
# E = 1.96491e10 N/m^2 (I = pi/64 (D^4 - (D - 2t)^4)), in links of L = 5 m, is
# extruded from 5 m to 150 m with the rate law of Eq. (20), v_max = 0.26666 m/s,
# t_max = 750 s, from a base spinning at 1 deg/s about b3 (normal to the
# extrusion direction b1).  The paper reports a tip deflection of 16.1 m when
# the beam is about 130.5 m long, lagging the spin.
# Assumption (the paper does not say where the Eq. 20 clock starts): the law's
# clock starts at zero length, so that it deploys 0.75 v_max t_max = 150 m over
# t_max; the run starts when 5 m are out (t = 18.75 s) and ends 50 s after the
# law stops at t_max (149.996 m out).
name: wisp_extrusion
beam:
  model: planar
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
    omega: [0, 0, 0.0174533]       # 1 deg/s
deployment:
  law: eq20
  mode: extrude
  start_length: 5.0
  final_length: 150.0
  v_max: 0.26666
  t_max: 750.0
  clock_zero_length: 0.0
run:
  hold: 50
  output_interval: 1.0
  rtol: 1.0e-9              # energy balance 2.6e-7 (at 1e-8: 2.1e-6)
  atol: 1.0e-10
  probes: [50]
# The paper's figure, read off its plot: summary.json reports the run's value there
# and whether it is within the band (deflection.png marks it).
reference:
  - {quantity: tip_y, at_length: 130.5, value: -16.1, band: 0.15, source: "Banerjee 1991, Fig. 5 (read off the plot)"}
