# 10^8 history rows (5.7 GB of output in the run that found it): refused at check
chain:
  bodies:
    - {mass: 1, r2: [-1, 0, 0]}
run: {t_end: 100, output_interval: 1e-6}
