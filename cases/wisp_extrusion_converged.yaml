# converge: --at length=130.5
# WISP antenna extrusion (Banerjee 1991, Fig. 5; the case of wisp_extrusion.yaml)
# at a discretization and solver whose tip deflection at 130.5 m is within
# 0.5% of the converged value, in about 0.7 s here.  How that was established (README,
# Convergence; issue 9), all with the paper's lumped mass model:
#   - the tip deflection y at 130.5 m (read at the exact instant, bench_solvers)
#     with Adams at rtol = atol = 1e-8 against L: -15.513 m (L = 5), -16.057
#     (2.5), -16.355 (1.25), -16.344 (0.625; ESDIRK3(2) at 1e-4: -16.342), not
#     monotone below 1.25 m: the converged value is taken as -16.344 m,
#     +-0.011 m (the last difference, 0.07%);
#   - L = 1.25 m links carry 0.1% discretization error; the joint modes of
#     1.25 m links (up to about 280 rad/s) are stepped over by ARKStep's
#     L-stable ESDIRK3(2) with the order-n preconditioner (esdirk3-pgmres),
#     which at rtol = atol = 1e-3 gives -16.301 m in the whole run (0.27% from
#     -16.344) in 5,988 steps and 1.25 s (0.72 s since the per-step work was
#     cut), where BDF capped at order 2 needed 37,491 steps and 2.3 s for
#     -16.277 m (0.41%) and Adams about 54 s.
# ESDIRK damps the joint modes it steps over: summary.json warns that the
# energy balance is off by 1.5% of the energy scale.  That energy is in the
# unresolved joint modes; the tip deflection is what this case is accurate for.
# The regression tier (tests/regress/converged_cases.sh) checks the 0.5%.
name: wisp_extrusion_converged
beam:
  model: planar
  mass_model: lumped      # the paper's model (Eq. 1); the default is distributed
  root_segment: paper     # OA massless, root spring Eq. 2d; the default is smooth (docs/theory.md 5.4)
  segment_length: 1.25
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
  output_interval: 0.1
  vtk_interval: 5             # ParaView frames: every 0.1 s would be 8000 files
  solver: esdirk3-pgmres
  rtol: 1.0e-3
  atol: 1.0e-3
  probes: [50]
