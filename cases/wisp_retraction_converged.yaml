# converge: --at length=133
# WISP antenna retraction (Banerjee 1991, Fig. 6; the case of wisp_retraction.yaml)
# at a discretization and solver whose tip deflection at 133 m is within 0.5%
# of the converged value, in about 2 s here.  How that was established (README,
# Convergence; issue 9), with the paper's lumped mass model:
#   - the tip deflection y at 133 m (exact instant, bench_solvers) with Adams
#     at rtol = atol = 1e-8 against L: 25.153 m (L = 5), 25.624 (2.5), 25.684
#     (1.25), 25.618 (0.625), not monotone below 1.25 m: the converged value
#     is taken as 25.618 m, +-0.066 m (the last difference, 0.26%);
#   - L = 2.5 m already carries under 0.5% discretization error here; ARKStep's
#     ESDIRK3(2) with the order-n preconditioner (esdirk3-pgmres) at
#     rtol = atol = 5e-4 reads 25.611 m in the whole run (0.03%) in 31,480
#     steps and 2.0 s (at 1e-3: 25.513 m, 0.41%; at 2e-4: 25.608 m); Adams at
#     1e-5 reads 25.625 m in 214,346 steps and 4.3 s; BDF capped at order 2
#     damps this run's joint modes visibly (25.40 m at 1e-5, 24.60 at 1e-4).
# ESDIRK dissipates the energy of the joint modes it steps over, most of all in
# the last 5 m link's whipping at the end: summary.json warns that the energy
# balance is off (by 66% of the energy scale by the end, 1.4% at the read-off);
# the tip deflection at 133 m is what this case is accurate for.
# (ESDIRK is not robust with 0.625 m links: the retraction then fails with an
# error-test failure right after its first remap, exit 1.)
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
  solver: esdirk3-pgmres
  rtol: 5.0e-4
  atol: 5.0e-4
  probes: [50]
