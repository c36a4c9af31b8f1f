chain:
  bodies:
    - mass: 1
      axes: [[0, 0, 1], [0, 1, 0]]
      stiffness: [1, 2, 3]
