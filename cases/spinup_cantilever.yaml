# The spin-up cantilever: a classic benchmark of flexible beams in large
# overall motion (the hub-beam problem of Kane, Ryan and Banerjee, 1987): a
# uniform cantilever, 10 m long, EI = 14000 N m^2, rho = 1.2 kg/m, clamped on
# the axis of a hub that is spun up about b3 from rest to 6 rad/s in 15 s by
# the profile of Eq. (26),
#   w = (6/15) [t - (15/(2 pi)) sin(2 pi t/15)],  t <= 15 s,  then 6 rad/s.
# In-plane, undamped, at fixed length (no deployment).  The tip lags the spin
# (tip_y < 0) during the spin-up: the converged largest tip deflection is
# 0.57375 m (tip_y = -0.57375 m at t = 6.76 s; docs/validation.md,
# Convergence).  At t = 15 s, the spin-up over, the beam is nearly straight
# (tip_y = 1.28 mm, bench/timeacc.sh).  With the default distributed mass the
# tip error falls as 1/n^2 (tests/regress/spinup_cantilever.sh).
# converge: --at time=15
name: spinup_cantilever
beam:
  model: planar
  links: 30
  segment_length: 0.333333333333333333
  rho: 1.2
  EI: 14000
base:
  rotation:
    type: eq26
    axis: [0, 0, 1]
    omega1: 6
    t1: 15
    bias: [0, 0, 0]
run:
  t_end: 20
  output_interval: 0.01
  rtol: 1.0e-8
  atol: 1.0e-10
