chain:
  bodies:
    - mass: heavy
      r2: [-1, 0, 0]
