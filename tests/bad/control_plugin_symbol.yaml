name: x
beam: {model: planar, segment_length: 5, rho: 0.3644, EI: 0}
base: {rotation: {type: constant, omega: [0, 0, 0.0174533]}}
deployment: {law: feedback, start_length: 150}
control:
  plugin: {path: x.so, symbol: 2f}
run: {t_end: 100}
