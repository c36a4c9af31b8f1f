beam:
  links: 4
  segment_length: 1
  rho: 0.3
  E: 1e308
  section: {shape: tube, diameter: 0.06, wall: 0.002}
run: {t_end: 1}
