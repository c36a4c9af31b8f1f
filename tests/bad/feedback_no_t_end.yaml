name: x
beam: {model: planar, segment_length: 5, rho: 0.3644, EI: 0}
base: {rotation: {type: constant, omega: [0, 0, 0.0174533]}}
deployment: {law: feedback, start_length: 150}
control:
  deployment: {type: rate, target_length: 50, length_gain: 0.01, rate_gain: 0.05, rate_limit: 0.1}
