# a free base lighter than the cable its booms extrude together
base: {dynamics: free, mass: 1.5, inertia: [1, 1, 1]}
beams:
  - {name: a, segment_length: 1, rho: 1, EI: 0, deployment: {law: constant, mode: extrude, speed: 0.1, start_length: 1, final_length: 2}}
  - {name: b, direction: [-1, 0, 0], segment_length: 1, rho: 1, EI: 0, deployment: {law: constant, mode: extrude, speed: 0.1, start_length: 1, final_length: 2}}
