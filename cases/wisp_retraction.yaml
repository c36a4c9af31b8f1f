# converge: --at length=133
# WISP antenna retraction: Banerjee (1991), "Numerical Simulation", Fig. 6.
# The beam of wisp_extrusion.yaml (tube 0.0635 m x 0.00254 m, rho = 0.3644 kg/m,
# E = 1.96491e10 N/m^2, L = 5 m), initially straight and 150 m long, is
# retracted to 5 m with the rate law of Eq. (21), v_max = 0.26666 m/s,
# t_max = 750 s, into a base spinning at 1 deg/s about b3.  The paper reports a
# tip deflection of about 23.0 m when the beam is 133 m long, leading the spin.
# The Eq. (21) clock starts with the run at 150 m; the motion stops when 5 m
# remain (t = 731.3 s) and the stub is followed for 50 s more.
name: wisp_retraction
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
  law: eq21
  mode: retract
  start_length: 150.0
  final_length: 5.0
  v_max: 0.26666
  t_max: 750.0
run:
  hold: 50
  output_interval: 1.0
  rtol: 1.0e-11              # energy balance 1.9e-7 (at 1e-10: 1.4e-6; the 5 m link whipping in the hold)
  atol: 1.0e-12
  probes: [50]
# The paper's figure, read off its plot: summary.json reports the run's value there
# and whether it is within the band (deflection.png marks it).
reference:
  - {quantity: tip_y, at_length: 133, value: 23.0, band: 0.15, source: "Banerjee 1991, Fig. 6 (read off the plot)"}
