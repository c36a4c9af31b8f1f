beam:
  links: 2.5
  segment_length: 1
  rho: 0.1
  EI: 10
