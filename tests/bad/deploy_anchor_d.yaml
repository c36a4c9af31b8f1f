beam:
  segment_length: 5
  rho: 0.3644
  EI: 1000
base:
  anchor: {direction: [1, 0, 0], d: 2}
deployment:
  law: eq21
  start_length: 150
  final_length: 5
  v_max: 0.26666
  t_max: 750
