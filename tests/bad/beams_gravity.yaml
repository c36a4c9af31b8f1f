# gravity on a tree of booms (not supported)
gravity: [0, -9.81, 0]
beams:
  - {name: a, segment_length: 1, rho: 0.1, EI: 0, links: 2}
run: {t_end: 1}
