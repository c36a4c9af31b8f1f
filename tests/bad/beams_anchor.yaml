# base.anchor with beams: (each boom's exit and direction place it)
base: {anchor: {direction: [1, 0, 0]}}
beams:
  - {name: a, segment_length: 1, rho: 0.1, EI: 0, links: 2}
run: {t_end: 1}
