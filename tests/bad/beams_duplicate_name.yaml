# two booms with one name (names prefix the columns)
beams:
  - {name: a, segment_length: 1, rho: 0.1, EI: 0, links: 2}
  - {name: a, segment_length: 1, rho: 0.1, EI: 0, links: 2, direction: [-1, 0, 0]}
run: {t_end: 1}
