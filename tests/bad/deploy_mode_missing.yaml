beam:
  segment_length: 5
  rho: 0.3644
  EI: 1000
deployment:
  law: constant
  start_length: 5
  final_length: 50
  speed: 0.1
