# Tether retrieval under feedback (the problem of the paper's
# Ref. 18, Banerjee and Kane 1984): the tether of tether_retrieval.yaml (the
# paper's Fig. 7: 150 m, L = 5 m, rho = 0.3644 kg/m, EI = 0, base spinning at
# 1 deg/s) brought in from 150 m to 47.5 m (102.5 m retrieved) by
#  - a rate law: l'' = k_v (v_cmd - l'), v_cmd = -k_l (l - 47.5 m) within
#    +-0.08 m/s, |l''| <= 0.002 m/s^2 (deployment.law feedback: l and l' are
#    integrated with the beam's state, the links go in at the events on d);
#  - a tip thruster: F = -kp y - kd y' on the tip's motion transverse to the
#    axis, |F| <= 0.5 N.
# Why a thruster: reeling in at l' < 0, the Coriolis force 2 rho w |l'| per
# metre pushes the tether forward; with its root on the spin axis nothing
# but a force at the tip can take out the angular momentum it must lose,
# d/dt (rho w l^3 / 3) = rho w l^2 l' (0.07 N at the tip at 150 m and
# 0.08 m/s).  Without the thruster, the same rate law flies off at 135 m
# (t = 212 s, the tip 68 m off the axis), as the paper's open-loop run does
# at 0.13333 m/s; with it the tip stays within 2.1% of the length.  At the
# paper's 0.13333 m/s the tether bows forward between tip and root (the
# thrust acts at the tip, the Coriolis load along the length) until the
# remap fails at 90 m: 0.08 m/s is the rate that works here (docs/user-guide.md, Closed-loop deployment).
# The target is off a link boundary (47.5 = 9.5 L): a length that settles
# onto a boundary keeps a retraction event grazing.  The run ends at 1800 s,
# 300 s after the length settles: a tether at rest in spin is lightly damped
# (by the thruster alone) and its tip's motion is sensitive to the solver's
# tolerance (rtol 1e-10 against 1e-12: 1e-5 m at 1200 s, 1e-2 m by 2000 s).
# tests/regress/control.sh checks the retrieval, the plugin and the
# prescribed replay of this run.
name: tether_retrieval_controlled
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
  law: feedback
  start_length: 150.0
  min_length: 5.0
control:
  deployment:
    type: rate
    target_length: 47.5            # m
    length_gain: 0.01              # 1/s
    rate_gain: 0.05                # 1/s
    rate_limit: 0.08               # m/s
    accel_limit: 0.002             # m/s^2
  thruster:
    kp: 0.05                       # N/m
    kd: 2.0                        # N s/m
    max_force: 0.5                 # N
run:
  t_end: 1800
  output_interval: 1.0
  rtol: 1.0e-10
  atol: 1.0e-11
  probes: [50]
