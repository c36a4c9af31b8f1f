beam:
  links: 3
  segment_length: 1
  rho: 0.1
  E: 2.0e11
