chain:
  bodies:
    - mass: 1
base:
  rotation:
    type: spinup
    omega1: 0.1
    t1: 10
    omega: [0, 0, 1]
