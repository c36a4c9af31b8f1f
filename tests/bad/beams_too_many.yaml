# more booms than a tree holds (8)
beams:
  - {name: b1, segment_length: 1, rho: 0.1, EI: 0, links: 2}
  - {name: b2, segment_length: 1, rho: 0.1, EI: 0, links: 2}
  - {name: b3, segment_length: 1, rho: 0.1, EI: 0, links: 2}
  - {name: b4, segment_length: 1, rho: 0.1, EI: 0, links: 2}
  - {name: b5, segment_length: 1, rho: 0.1, EI: 0, links: 2}
  - {name: b6, segment_length: 1, rho: 0.1, EI: 0, links: 2}
  - {name: b7, segment_length: 1, rho: 0.1, EI: 0, links: 2}
  - {name: b8, segment_length: 1, rho: 0.1, EI: 0, links: 2}
  - {name: b9, segment_length: 1, rho: 0.1, EI: 0, links: 2}
run: {t_end: 1}
