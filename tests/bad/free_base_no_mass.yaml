# base.dynamics: free needs base.mass and base.inertia
beam: {model: planar, links: 3, segment_length: 1, rho: 1, EI: 10}
base:
  dynamics: free
  inertia: [1, 1, 1]
run: {t_end: 1}
