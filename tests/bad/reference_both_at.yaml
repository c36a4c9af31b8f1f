beam: {links: 3, segment_length: 5, rho: 0.3644, EI: 1000}
run: {t_end: 10}
reference:
  - {quantity: tip_y, at_length: 10, at_time: 5, value: 1}
