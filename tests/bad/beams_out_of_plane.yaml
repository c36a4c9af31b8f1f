# a planar boom whose direction leaves B's plane
beams:
  - {name: a, segment_length: 1, rho: 0.1, EI: 0, links: 2}
  - {name: b, segment_length: 1, rho: 0.1, EI: 0, links: 2, direction: [-1, 0, 0.5]}
run: {t_end: 1}
