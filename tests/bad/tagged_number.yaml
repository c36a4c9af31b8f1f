chain:
  bodies:
    - mass: !!str 1.0e-12
      r2: [-1, 0, 0]
run: {t_end: 1}
