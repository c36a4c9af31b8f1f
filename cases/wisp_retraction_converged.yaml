# converge: --at length=133
# WISP antenna retraction (Banerjee 1991, Fig. 6; the case of wisp_retraction.yaml)
# at a discretization and solver whose tip deflection at 133 m is within 0.5%
# of the converged value, in about 1.5 s here (docs/performance.md, "Where a
# run spends its time").
# How that was established (docs/validation.md, Convergence), with the paper's
# lumped mass model:
#   - the tip deflection y at 133 m (exact instant, bench_solvers) with Adams
#     at rtol = atol = 1e-8 against L: 25.153 m (L = 5), 25.624 (2.5), 25.684
#     (1.25), 25.618 (0.625), not monotone below 1.25 m: the converged value
#     is taken as 25.618 m, +-0.066 m (the last difference, 0.26%);
#   - L = 2.5 m already carries under 0.5% discretization error here; Adams
#     at rtol = atol = 1e-5 gives 25.623 m (1e-4: 25.621, 1e-6: 25.624, so the
#     solver error is 0.01%); BDF capped at order 2 damps this run's joint
#     modes visibly (25.40 m at 1e-5, 24.60 at 1e-4), so it is not used here.
#     The whole run reads 25.625 m (0.03%), 217,118 steps.
# What it is accurate for: the tip deflection (the read-off; the largest,
# 26.278 m at t = 212 s, is within 3e-5 of Adams at 1e-10).  Not the energies
# nor the maxima the last links' whipping sets at the end of the retraction
# (root moment and stress, axial force and base force near t = 779 s, base
# moment at 727 s): summary.json warns that the energy balance is off by 1.3%
# of the energy scale, and no tolerance settles those maxima (largest root
# moment 1998 N m here; Adams at 1e-6 ... 1e-10: 1589, 1246, 1795, 1468,
# 1448 N m, at t = 745 to 776 s).
# Not ESDIRK3(2) (esdirk3-pgmres), although it takes 7x fewer steps to the same
# read-off (rtol 5e-4: 25.611 m, 31,480 steps): it dissipates the last 5 m
# link's whipping at the end of the retraction, where its energy balance ends
# 66% off; Adams keeps the whole run within 1.3%.
# The regression tier (tests/regress/converged_cases.sh) checks the 0.5%.
name: wisp_retraction_converged
beam:
  model: planar
  mass_model: lumped      # the paper's model (Eq. 1); the default is distributed
  root_segment: paper     # OA massless, root spring Eq. 2d; the default is smooth (docs/theory.md 5.4)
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
  solver: adams
  rtol: 1.0e-5
  atol: 1.0e-5
  probes: [50]
