beam:
  segment_length: 5
  rho: 0.3644
  EI: 1000
deployment:
  law: eq20
  start_length: 50
  final_length: 20
  v_max: 0.26666
  t_max: 750
