# beam: and beams: together: a case is one beam or several booms
beam: {segment_length: 1, rho: 0.1, EI: 0, links: 2}
beams:
  - {name: a, segment_length: 1, rho: 0.1, EI: 0, links: 2}
run: {t_end: 1}
