beam:
  segment_length: 5
  rho: 0.3644
  EI: 1000
deployment:
  law: profile
  times: [0, 10, 20]
  lengths: [50, 40, 20]
  rates: [0, -1.5, 0]
  accels: [0, 0]
