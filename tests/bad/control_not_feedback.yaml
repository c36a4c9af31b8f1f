name: x
beam: {model: planar, segment_length: 5, rho: 0.3644, EI: 0}
base: {rotation: {type: constant, omega: [0, 0, 0.0174533]}}
deployment: {law: eq21, start_length: 150, final_length: 5, v_max: 0.1, t_max: 750}
control:
  deployment: {type: rate, target_length: 50, length_gain: 0.01, rate_gain: 0.05, rate_limit: 0.1}
