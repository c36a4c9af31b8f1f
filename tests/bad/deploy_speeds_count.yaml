beam:
  segment_length: 5
  rho: 0.3644
  EI: 1000
deployment:
  law: table
  mode: retract
  start_length: 50
  final_length: 5
  times: [0, 100, 200]
  speeds: [0, 0.2]
