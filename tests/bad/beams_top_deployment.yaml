# a top-level deployment: with beams: (each boom has its own)
beams:
  - {name: a, segment_length: 1, rho: 0.1, EI: 0}
deployment: {law: constant, mode: extrude, speed: 0.1, start_length: 2, final_length: 4}
