# Static tip-load check through `boomdyn run`: a planar cantilever of 5 links
# of 1 m (EI = 250 N m^2, rho = 0.7 kg/m), no base motion, a small transverse
# load P = 0.003 N on the tip (tip deflection ~1e-5 of the length), hinge
# damping 100 N m s/rad (near-critical for the first mode), run until at rest.  The final deflections at the
# particles (probes at 0, 1, 2, 3, 4 m from the tip) must match the
# Bernoulli-Euler cantilever y(x) = P x^2 (3l - x) / (6 EI), x from the root,
# to 1e-6 relative (tests/regress/static_tipload.sh): the stiffness of
# docs/theory.md 2 (k1 = EI/L, root k2 = 6nEI/((3n-1)L)) makes the match exact.
name: static_tipload
beam:
  model: planar
  mass_model: lumped      # the paper's model (Eq. 1); the default is distributed
  root_segment: paper     # OA massless, root spring Eq. 2d; the default is smooth (docs/theory.md 5.4)
  links: 5
  segment_length: 1.0
  rho: 0.7
  EI: 250
  damping: 100.0
  tip:
    force: [0, 0.003, 0]
run:
  t_end: 60
  output_interval: 1.0
  rtol: 1.0e-12
  atol: 1.0e-16
  probes: [0, 1, 2, 3, 4]
