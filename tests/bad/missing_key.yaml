# beam.rho is required
beam:
  links: 3
  segment_length: 1.0
  EI: 10
