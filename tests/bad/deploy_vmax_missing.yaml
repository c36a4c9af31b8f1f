beam:
  segment_length: 5
  rho: 0.3644
  EI: 1000
deployment:
  law: eq20
  start_length: 5
  final_length: 150
  t_max: 750
