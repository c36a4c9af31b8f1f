# A spinning spacecraft deploys four wire booms in its spin plane, in pairs.
#
# In the class of spin-stabilised science spacecraft that carry electric-field
# probes on long wire booms in the spin plane: a body of a few hundred kg
# spinning at a few rpm reels out four thin cables (no bending stiffness,
# EI = 0: tethers, as in cases/tether_retrieval.yaml), each with a small probe
# at its end, from stowed to tens of metres; centrifugal tension keeps them
# out.  One opposite pair goes out first, then the other, so that the mass
# centre stays at the spin axis.  No mission's numbers are used: these are
# round values of that class, chosen here.
#
#   base B: 300 kg (with the stowed cable), central inertia [180, 180, 250]
#     kg m^2 (spin about b3, the major axis), spinning at 5 rpm
#     (0.5235988 rad/s), free and torque-free (base.dynamics: free, planar:
#     the spin plane is B's b1-b2 plane);
#   booms x_plus, x_minus, y_plus, y_minus: exits on a 1 m radius deck at
#     +-b1, +-b2, each extruded radially; cable 0.004 kg/m, a 0.2 kg probe at
#     each end (beam.tip.mass); a damping of 2 N m s/rad at every joint
#     (beam.damping: the cable's and its deployer's), which damps the
#     probes' pendulum swing about the exits (about 0.3 of critical at 20 m):
#     they swing by about 3 deg at the end; without it the Coriolis force of
#     the deployment sets them swinging by +-40 deg for the rest of the run;
#   deployment: from one segment out (2 m, the shortest a boom can be: the
#     "stowed" state) to 20 m, along a smooth profile (law profile, zero rate
#     at both ends): x_plus, x_minus from t = 0 to 200 s, then y_plus, y_minus
#     from 250 s to 450 s (held at 2 m until 250 s); the run holds to 600 s.
#
# What is scaled so that the run takes seconds: the cable is 10 rigid links of
# 2 m (a real cable is continuous; the coarse chain keeps its pendulum and
# lag motion, not its short-wave strings), and the deployment takes minutes
# where real ones take hours to days with the spin kept up by thrusters.
# Closed form to compare with (tests/regress/wire_booms.sh): H is conserved,
# and with the cables (nearly) straight and radial the spin is H / I, I = B's inertia
# about b3 less the stowed cable that left the exits (radius 1 m) plus each
# cable rho ((1 + l)^3 - 1)/3 and probe m (1 + l)^2: 5 rpm at the start,
# about 2 rpm at 20 m.
name: spinning_wire_booms
base:
  dynamics: free
  mass: 300
  inertia: [180, 180, 250]
  initial: {omega: [0, 0, 0.5235988]}
beams:
  - name: x_plus
    exit: [1, 0, 0]
    direction: [1, 0, 0]
    segment_length: 2
    rho: 0.004
    EI: 0
    damping: 2
    tip: {mass: 0.2}
    deployment: {law: profile, times: [0, 200], lengths: [2, 20], rates: [0, 0]}
  - name: x_minus
    exit: [-1, 0, 0]
    direction: [-1, 0, 0]
    segment_length: 2
    rho: 0.004
    EI: 0
    damping: 2
    tip: {mass: 0.2}
    deployment: {law: profile, times: [0, 200], lengths: [2, 20], rates: [0, 0]}
  - name: y_plus
    exit: [0, 1, 0]
    direction: [0, 1, 0]
    segment_length: 2
    rho: 0.004
    EI: 0
    damping: 2
    tip: {mass: 0.2}
    deployment: {law: profile, times: [0, 250, 450], lengths: [2, 2, 20], rates: [0, 0, 0]}
  - name: y_minus
    exit: [0, -1, 0]
    direction: [0, -1, 0]
    segment_length: 2
    rho: 0.004
    EI: 0
    damping: 2
    tip: {mass: 0.2}
    deployment: {law: profile, times: [0, 250, 450], lengths: [2, 2, 20], rates: [0, 0, 0]}
run:
  t_end: 600
  output_interval: 1
  rtol: 1.0e-9
  atol: 1.0e-11
