chain:
  bodies:
    - mass: 1
      r2: [-1, 0, 0]
      mass: 2
