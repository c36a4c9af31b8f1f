chain:
  bodies:
    - mass: 1
base:
  rotation:
    type: spinup
    t1: 10
