# 20 rigid bodies with two-DOF hinges released from an arbitrary configuration:
# the constant-n check of Banerjee (1991), "Numerical Simulation" (there against
# the multibody code DYNACON; here the order-n and the dense formulations must
# give the same motion: `boomdyn run --method ordern|dense`, compared to 1e-8).
# Each body is a uniform rod 1 m long, 1 kg, hinged to the previous one at its
# end by a two-DOF hinge (b3, then b2) with springs of 5 N m/rad; the base
# spins at 0.1 rad/s about b3.  The paper does not give its chain's data;
# these are assumed.  Released from rest at angles 0.3 sin(k) and 0.2 cos(k).
name: chain20_release
chain:
  bodies:
    - mass: 1.0                         # body 1: the tip
      inertia: [0.001, 0.0833333, 0.0833333]
      r1: [0.5, 0, 0]
      r2: [-0.5, 0, 0]
      axes: [[0, 0, 1], [0, 1, 0]]
      stiffness: 5.0
    - mass: 1.0
      inertia: [0.001, 0.0833333, 0.0833333]
      r1: [0.5, 0, 0]
      r2: [-0.5, 0, 0]
      axes: [[0, 0, 1], [0, 1, 0]]
      stiffness: 5.0
    - mass: 1.0
      inertia: [0.001, 0.0833333, 0.0833333]
      r1: [0.5, 0, 0]
      r2: [-0.5, 0, 0]
      axes: [[0, 0, 1], [0, 1, 0]]
      stiffness: 5.0
    - mass: 1.0
      inertia: [0.001, 0.0833333, 0.0833333]
      r1: [0.5, 0, 0]
      r2: [-0.5, 0, 0]
      axes: [[0, 0, 1], [0, 1, 0]]
      stiffness: 5.0
    - mass: 1.0
      inertia: [0.001, 0.0833333, 0.0833333]
      r1: [0.5, 0, 0]
      r2: [-0.5, 0, 0]
      axes: [[0, 0, 1], [0, 1, 0]]
      stiffness: 5.0
    - mass: 1.0
      inertia: [0.001, 0.0833333, 0.0833333]
      r1: [0.5, 0, 0]
      r2: [-0.5, 0, 0]
      axes: [[0, 0, 1], [0, 1, 0]]
      stiffness: 5.0
    - mass: 1.0
      inertia: [0.001, 0.0833333, 0.0833333]
      r1: [0.5, 0, 0]
      r2: [-0.5, 0, 0]
      axes: [[0, 0, 1], [0, 1, 0]]
      stiffness: 5.0
    - mass: 1.0
      inertia: [0.001, 0.0833333, 0.0833333]
      r1: [0.5, 0, 0]
      r2: [-0.5, 0, 0]
      axes: [[0, 0, 1], [0, 1, 0]]
      stiffness: 5.0
    - mass: 1.0
      inertia: [0.001, 0.0833333, 0.0833333]
      r1: [0.5, 0, 0]
      r2: [-0.5, 0, 0]
      axes: [[0, 0, 1], [0, 1, 0]]
      stiffness: 5.0
    - mass: 1.0
      inertia: [0.001, 0.0833333, 0.0833333]
      r1: [0.5, 0, 0]
      r2: [-0.5, 0, 0]
      axes: [[0, 0, 1], [0, 1, 0]]
      stiffness: 5.0
    - mass: 1.0
      inertia: [0.001, 0.0833333, 0.0833333]
      r1: [0.5, 0, 0]
      r2: [-0.5, 0, 0]
      axes: [[0, 0, 1], [0, 1, 0]]
      stiffness: 5.0
    - mass: 1.0
      inertia: [0.001, 0.0833333, 0.0833333]
      r1: [0.5, 0, 0]
      r2: [-0.5, 0, 0]
      axes: [[0, 0, 1], [0, 1, 0]]
      stiffness: 5.0
    - mass: 1.0
      inertia: [0.001, 0.0833333, 0.0833333]
      r1: [0.5, 0, 0]
      r2: [-0.5, 0, 0]
      axes: [[0, 0, 1], [0, 1, 0]]
      stiffness: 5.0
    - mass: 1.0
      inertia: [0.001, 0.0833333, 0.0833333]
      r1: [0.5, 0, 0]
      r2: [-0.5, 0, 0]
      axes: [[0, 0, 1], [0, 1, 0]]
      stiffness: 5.0
    - mass: 1.0
      inertia: [0.001, 0.0833333, 0.0833333]
      r1: [0.5, 0, 0]
      r2: [-0.5, 0, 0]
      axes: [[0, 0, 1], [0, 1, 0]]
      stiffness: 5.0
    - mass: 1.0
      inertia: [0.001, 0.0833333, 0.0833333]
      r1: [0.5, 0, 0]
      r2: [-0.5, 0, 0]
      axes: [[0, 0, 1], [0, 1, 0]]
      stiffness: 5.0
    - mass: 1.0
      inertia: [0.001, 0.0833333, 0.0833333]
      r1: [0.5, 0, 0]
      r2: [-0.5, 0, 0]
      axes: [[0, 0, 1], [0, 1, 0]]
      stiffness: 5.0
    - mass: 1.0
      inertia: [0.001, 0.0833333, 0.0833333]
      r1: [0.5, 0, 0]
      r2: [-0.5, 0, 0]
      axes: [[0, 0, 1], [0, 1, 0]]
      stiffness: 5.0
    - mass: 1.0
      inertia: [0.001, 0.0833333, 0.0833333]
      r1: [0.5, 0, 0]
      r2: [-0.5, 0, 0]
      axes: [[0, 0, 1], [0, 1, 0]]
      stiffness: 5.0
    - mass: 1.0
      inertia: [0.001, 0.0833333, 0.0833333]
      r1: [0, 0, 0]                    # the root hinge sits at A
      r2: [-0.5, 0, 0]
      axes: [[0, 0, 1], [0, 1, 0]]
      stiffness: 5.0
base:
  rotation:
    type: constant
    omega: [0, 0, 0.1]
initial:
  q: [0.10806, 0.252441, -0.083229, 0.272789, -0.197998, 0.042336, -0.130729, -0.227041, 0.056732, -0.287677, 0.192034, -0.083825, 0.15078, 0.197096, -0.0291, 0.296807, -0.182226, 0.123636, -0.167814, -0.163206, 0.000885, -0.299997, 0.168771, -0.160972, 0.181489, 0.12605, 0.027347, 0.297182, -0.151938, 0.195086, -0.191532, -0.086371, -0.055033, -0.288419, 0.132063, -0.225296, 0.197741, 0.044963, 0.081616, 0.273884]
run:
  t_end: 10
  output_interval: 0.1
  rtol: 1.0e-11
  atol: 1.0e-13
