# a feedback deployment on a tree (it needs control, which a tree has not)
beams:
  - {name: a, segment_length: 1, rho: 0.1, EI: 0, deployment: {law: feedback, start_length: 2}}
run: {t_end: 1}
