# converge: --at length=130.5
# WISP antenna extrusion (Banerjee 1991, Fig. 5; the case of wisp_extrusion.yaml)
# with the default model (distributed mass, smooth root segment) at a
# discretization and solver whose tip deflection at 130.5 m and largest loads
# are near their converged values, in about 0.3 s here.  How that was
# established (docs/validation.md, Convergence), the undamped extrusion with Adams at
# rtol 1e-9, rows every 0.1 s, against L = 5, 2.5, 1.25, 0.625 m:
#   - tip y at 130.5 m: -16.207, -16.336, -16.339, -16.356 m (the paper's
#     model converges to -16.344 +- 0.011 m: the two agree);
#   - largest root moment at the exit: 19.717, 19.695, 19.262, 19.069 N m;
#     axial force 1.4485, 1.4544, 1.4574, 1.4575 N; base force 1.4499,
#     1.4569, 1.4585, 1.4585 N.
# Here: L = 2.5 m and bdf2-pgmres (A-stable; order 2) at rtol = atol = 1e-7:
# -16.337 m at 130.5 m, root moment 19.66 N m (3.1% above the L = 0.625 m
# value), axial and base force within 0.2%, energy balance 7e-7 (no
# warning), in about 0.6 s.  At rtol 1e-6 (0.3 s) the stiff born joint's
# mode, stepped over, put a spike into the loads at one birth (axial force
# 1.85 N at 604.1 s): the tolerance is the loads', not the tip's.
# The regression tier (tests/regress/converged_cases.sh) checks the tip to 0.5%.
name: wisp_extrusion_converged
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
  solver: bdf2-pgmres
  rtol: 1.0e-7
  atol: 1.0e-7
  probes: [50]
