# A small general chain: three bodies (tip first), the middle one on a
# two-DOF hinge, skewed axes, a non-identity C0, a full inertia matrix,
# springs, dampers, gravity and a spin-up of the base.  4 hinge DOF.
name: chain_random
chain:
  bodies:
    - mass: 0.7                         # body 1, the tip
      inertia: [0.02, 0.03, 0.04]
      r1: [0.4, 0.1, 0.0]
      r2: [-0.3, 0.05, 0.02]
      axis: [0, 1, 1]                   # normalised on reading
      stiffness: 2.0
      damping: 0.05
      force: [0, 0.1, 0]
    - mass: 1.3                         # body 2: two-DOF hinge (b3 then b2)
      inertia: [[0.05, 0.001, 0], [0.001, 0.06, 0.002], [0, 0.002, 0.07]]
      r1: [0.8, 0, 0.1]
      r2: [-0.45, 0, -0.05]
      C0: [[0.6, -0.8, 0], [0.8, 0.6, 0], [0, 0, 1]]
      axes: [[0, 0, 1], [0, 1, 0]]
      stiffness: [5.0, 3.0]
      damping: 0.1
      rest: [0.05, -0.02]
    - mass: 2.0                         # body 3, the root
      inertia: [0.1, 0.2, 0.25]
      r1: [0.2, 0, 0]                   # from A to hinge 3, B basis
      r2: [-0.5, 0, 0]
      axis: [0.1, 0, 1]
      stiffness: 10.0
      torque: [0, 0, 0.01]
gravity: [0, 0, -9.81]
base:
  rotation:
    type: spinup
    axis: [0, 0, 1]
    omega0: 0
    omega1: 0.5
    t0: 0
    t1: 10
  anchor:
    d: 0.3
initial:
  q: [0.1, -0.2, 0.3, 0.05]
  u: [0, 0.1, 0, -0.1]
run:
  t_end: 20                   # the 10 s spin-up and 10 s at the final rate
  output_interval: 0.05
  rtol: 1.0e-10
  atol: 1.0e-12
