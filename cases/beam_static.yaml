# A short planar beam at rest: 5 links of 1 m, rho = 0.1 kg/m, EI = 100 N m^2,
# no base motion, no gravity.  Starting straight it stays straight.
name: beam_static
beam:
  model: planar
  mass_model: lumped      # the paper's model (Eq. 1); the default is distributed
  root_segment: paper     # OA massless, root spring Eq. 2d; the default is smooth (docs/theory.md 5.4)
  links: 5
  segment_length: 1.0
  rho: 0.1
  EI: 100
run:
  t_end: 10
  output_interval: 0.5
