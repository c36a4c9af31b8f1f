beam:
  links: 3
  segment_length: 1
  rho: 0.1
  EI: 10
  shear:
    kappa: 0.5
    G: 7.6e9
