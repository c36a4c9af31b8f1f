beam:
  model: spatial
  links: 3
  segment_length: 1
  rho: 0.1
  EI: 10
initial:
  q: [0, 0, 0]
