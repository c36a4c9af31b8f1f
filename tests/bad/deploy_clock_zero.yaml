beam:
  segment_length: 5
  rho: 0.3644
  EI: 1000
deployment:
  law: eq20
  start_length: 5
  final_length: 150
  v_max: 0.26666
  t_max: 750
  clock_zero_length: 10
