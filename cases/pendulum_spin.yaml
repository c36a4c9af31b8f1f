# One-link pendulum on a spinning base: a point mass 1 m out from a hinge about
# b3, the hinge 1 m from the spin axis (anchor d = 1 along b1).  In the rotating
# frame the small oscillations about q = 0 have angular frequency
# Omega * sqrt(d / l) = 1 rad/s.
name: pendulum_spin
chain:
  bodies:
    - mass: 1.0
      inertia: [0, 0, 0]        # point mass
      r1: [0, 0, 0]             # the hinge sits at the anchor A
      r2: [-1, 0, 0]            # mass centre -> hinge: the mass is 1 m out along b1
      axis: [0, 0, 1]
base:
  rotation:
    type: constant
    omega: [0, 0, 1.0]          # rad/s about b3
  anchor:
    direction: [1, 0, 0]
    d: 1.0
initial:
  q: [0.1]
  u: [0]
run:
  t_end: 31.4159265358979     # five periods of the 1 rad/s oscillation
  output_interval: 0.05
  rtol: 1.0e-10
  atol: 1.0e-12
