beam:
  links: 3
  segment_length: 5.0
  rho: 0.3644
  EI: 1.0e4
  E: 1.96491e10
  section: {shape: tube, diameter: 0.0635, wall: 0.00254}
