beam:
  links: 4
  segment_length: 1
  rho: 0.3
  E: 2e10
  section: {shape: tube, diameter: 0.06, wall: 1e-320}
run: {t_end: 1}
