beam:
  links: 4
  segment_length: 1
  rho: 1e-300
  EI: 10
run: {t_end: 1}
