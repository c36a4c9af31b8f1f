chain:
  bodies:
    - {mass: 1, r2: [-1e-400, 0, 0]}
run: {t_end: 1}
