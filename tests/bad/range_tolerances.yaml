chain:
  bodies:
    - {mass: 1, r2: [-1, 0, 0]}
run: {t_end: 1, rtol: 1e308, atol: 1e308}
