# a boom whose deployment starts after the run's start (hold it with a profile instead)
beams:
  - name: a
    segment_length: 1
    rho: 0.1
    EI: 0
    deployment: {law: profile, times: [0, 10], lengths: [2, 4], rates: [0, 0]}
  - name: b
    direction: [-1, 0, 0]
    segment_length: 1
    rho: 0.1
    EI: 0
    deployment: {law: profile, times: [20, 30], lengths: [2, 4], rates: [0, 0]}
