# base.mass applies with base.dynamics: free only
beam: {model: planar, links: 3, segment_length: 1, rho: 1, EI: 10}
base:
  mass: 10
run: {t_end: 1}
