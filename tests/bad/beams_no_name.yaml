# a boom without its name
beams:
  - {segment_length: 1, rho: 0.1, EI: 0, links: 2}
run: {t_end: 1}
