# A short planar beam at rest: 5 links of 1 m, rho = 0.1 kg/m, EI = 100 N m^2,
# no base motion, no gravity.  Starting straight it stays straight.
name: beam_static
beam:
  model: planar
  links: 5
  segment_length: 1.0
  rho: 0.1
  EI: 100
run:
  t_end: 10
  output_interval: 0.5
