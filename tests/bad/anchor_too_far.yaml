beam:
  links: 3
  segment_length: 1
  rho: 0.1
  EI: 10
base:
  anchor:
    d: 1.5
