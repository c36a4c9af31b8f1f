chain:
  bodies:
    - mass: 1
      axis: [0, 0, 0]
