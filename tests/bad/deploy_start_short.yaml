beam:
  segment_length: 5
  rho: 0.3644
  EI: 1000
deployment:
  law: constant
  mode: extrude
  start_length: 3
  final_length: 20
  speed: 0.1
