beam: {links: 30, segment_length: 5, rho: 0.3644, EI: 1000}
run:
  t_end: 10
  probes: [0, 5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 55, 60, 65, 70, 75, 80]
