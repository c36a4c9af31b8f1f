# more links in all the booms than a tree takes (100000)
beams:
  - {name: a, segment_length: 0.001, rho: 0.1, EI: 0, links: 60000}
  - {name: b, direction: [-1, 0, 0], segment_length: 0.001, rho: 0.1, EI: 0, links: 60000}
run: {t_end: 1}
