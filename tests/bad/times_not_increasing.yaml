chain:
  bodies:
    - mass: 1
base:
  rotation:
    type: table
    times: [0, 10, 10]
    omegas: [[0, 0, 0], [0, 0, 1], [0, 0, 1]]
