chain:
  bodies:
    - mass: 1
      r2: [1, 0]
