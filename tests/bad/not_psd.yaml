chain:
  bodies:
    - mass: 1
      inertia: [[1, 0, 0], [0, 1, 2], [0, 2, 1]]
