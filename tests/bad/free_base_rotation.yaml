# a free base has no prescribed rotation
beam: {model: planar, links: 3, segment_length: 1, rho: 1, EI: 10}
base:
  dynamics: free
  mass: 10
  inertia: [1, 1, 1]
  rotation: {type: constant, omega: [0, 0, 1]}
run: {t_end: 1}
