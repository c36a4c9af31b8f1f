# converge: --at length=133
# WISP antenna retraction (Banerjee 1991, Fig. 6; the case of wisp_retraction.yaml)
# with the default model (distributed mass, smooth root: docs/theory.md 5.4) at
# a discretization whose tip deflection at 133 m is within 0.5% of the
# converged value, at the default solver and tolerances (auto: Adams at rtol
# 1e-8, atol 1e-10), in about 2 s on this machine (537,484 steps; the last
# 5 m link's whipping in the hold takes most of them).
# How that was established (docs/validation.md, Convergence), the default model
# (a prescribed retraction: the retraction law of docs/theory.md 5.4):
#   - the tip deflection y at 133 m against L: 25.4212 m (L = 5), 25.5913
#     (2.5), 25.6333 (1.25), 25.6424 (0.625); this case reads 25.5913 m, 0.2%
#     below the finest level (and 0.1% below the paper model's converged
#     25.618 m that tests/regress/converged_cases.sh checks against);
#   - energy balance 3.8e-7: no warning but the one on Eq. 21's stop at speed.
# While the beam is 50 m or longer its loads are converged too: the largest
# base force is 1.36864 N here against 1.36888 and 1.36937 N at L = 1.25 and
# 0.625 m (0.05%), the largest root moment 42.14 N m against 42.19 and
# 42.24 N m (0.2%).  (Under the birth law, before, 1.853 N and 46.32 N m
# here, 28% and 8% above L = 0.625 m's.)  The maxima of the whole run are
# set at the end, by the last links' whip and the stop at full speed
# (t = 731.3 s, 5 m out): a root moment of 2.5 kN m; they do not converge
# with L.
# Not bdf2-pgmres: the whipping stub takes it 5.1 million steps at rtol 1e-7.
# The paper's model at rtol = atol = 1e-5 (this case before 2026-12-18) read
# 25.625 m in 1.5 s, but with the energy balance off by 1.3% and the root
# moments flagged as not accurate.
# The regression tier (tests/regress/converged_cases.sh) checks the 0.5%.
name: wisp_retraction_converged
beam:
  model: planar
  segment_length: 2.5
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
  output_interval: 0.1
  vtk_interval: 5             # ParaView frames: every 0.1 s would be 8000 files
  probes: [50]
