beam:
  links: 3
  segment_length: -1.0
  rho: 0.1
  EI: 10
