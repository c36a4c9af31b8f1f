beam:
  links: 3
  segment_length: 1
  rho: 0.1
  E: 2.0e11
  section:
    shape: solid
    diameter: 0.01
    wall: 0.001
