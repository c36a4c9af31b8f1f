chain:
  bodies:
    - mass: 1
      axis: [0, 0, 1]
      axes: [[0, 0, 1], [0, 1, 0]]
