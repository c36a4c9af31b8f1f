# A small satellite, free and not spinning, extrudes one stiff boom; its
# attitude reacts (docs/theory.md 13, docs/user-guide.md, A free base).
# The numbers are this case's own assumptions, in the class of the
# magnetometer booms of 12U CubeSats (none is taken from a mission):
#  - the satellite: a 12U CubeSat of 20 kg (the 12U form is about
#    0.226 x 0.226 x 0.366 m, the long side along b3); a uniform box of that
#    size and mass has central inertias m (b^2 + c^2)/12 = 0.308, 0.308 and
#    0.170 kg m^2 about b1, b2, b3 (b1 and b2 are the short sides);
#  - the boom leaves the +b1 face at O; the satellite's mass centre is half
#    the short side behind it (0.113 m) and 0.03 m off the boom's line along
#    b2 and 0.02 m along b3, so the boom's mass flow passes beside the
#    system's mass centre and turns the satellite;
#  - the boom: a carbon-fibre tube, 20 mm outer diameter, 0.5 mm wall,
#    E = 100 GPa (EI = 146 N m^2), 1600 kg/m^3 (0.049 kg/m), a 0.1 kg
#    magnetometer at its tip, extruded from 0.2 m to 2 m in 60 s along a
#    quintic profile (at rest at both ends: no stop impulse), then held;
#  - spatial, undamped, torque-free: the system's angular momentum about its
#    mass centre stays zero, the satellite turns by the angle the boom's mass
#    flow asks for (summary.json free_base, history.csv base_q0..q3).
name: smallsat_boom
beam:
  model: spatial
  segment_length: 0.2
  section:
    shape: tube
    diameter: 0.02
    wall: 0.0005
  E: 1.0e11
  rho: 0.049
  tip:
    mass: 0.1
base:
  dynamics: free
  mass: 20
  inertia: [0.308, 0.308, 0.170]
  com: [-0.113, 0.03, 0.02]
deployment:
  law: profile
  times:   [0, 60]
  lengths: [0.2, 2.0]
  rates:   [0, 0]
  accels:  [0, 0]
run:
  hold: 20
  output_interval: 0.5
  rtol: 1.0e-10
  atol: 1.0e-12
  solver: esdirk3-pgmres
