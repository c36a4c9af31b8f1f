# a control law on a tree of booms (not supported)
beams:
  - {name: a, segment_length: 1, rho: 0.1, EI: 0, links: 2}
control: {thruster: {kp: 1, kd: 1}}
run: {t_end: 1}
