# a spatial boom whose normal lies along its direction (no roll fixed)
beams:
  - {name: a, model: spatial, segment_length: 1, rho: 0.1, EI: 0, links: 2, direction: [0, 0, 1]}
run: {t_end: 1}
