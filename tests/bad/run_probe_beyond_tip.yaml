beam: {segment_length: 5, rho: 0.3644, EI: 1000}
deployment: {law: eq21, start_length: 150, final_length: 5, v_max: 0.26666, t_max: 750}
run:
  probes: [50, 150, 155]
