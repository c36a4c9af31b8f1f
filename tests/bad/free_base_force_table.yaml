# a load table needs one vector per time
beam: {model: planar, links: 3, segment_length: 1, rho: 1, EI: 10}
base:
  dynamics: free
  mass: 10
  inertia: [1, 1, 1]
  force: {times: [0, 1, 2], values: [[0, 0, 0], [1, 0, 0]]}
run: {t_end: 1}
