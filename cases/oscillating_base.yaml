# Extrusion from a transversely oscillating base: the setting of Banerjee
# (1991), Fig. 3 (after Creamer, AIAA Dynamics Specialist Conf., 1990): a
# Timoshenko beam (stiffness of Eq. 18) with a tip mass of large rotary
# inertia, extruded at 3 in/s (0.0762 m/s) from a base that oscillates
# transversely with amplitude 0.05 in (0.00127 m) at 1 Hz.  The paper gives
# only those figures; everything below is ASSUMED, chosen so that the first
# natural frequency falls toward 1 Hz as the beam grows and reaches it when
# the extrusion stops, as the paper's "eventual resonance at 1 Hz" requires:
#   - a shear-flexible deployable boom (a lattice mast, not a solid tube):
#     EI = 295 N m^2 and kappa A G = 1418 N given directly (shear adds
#     about 10% to the tip deflection under a tip load at 2.5 m);
#     rho = 0.2 kg/m; its rotary inertia rho I/A from a thin tube of the
#     mast's diameter, 0.1 m (used by --method modal only: the order-n chain
#     of particles has none);
#   - tip body 1 kg with rotary inertia 0.5 kg m^2 about b3 (large: a radius
#     of gyration of 0.7 m);
#   - extruded from 1.0 m to 2.5 m (19.7 s) in links of 0.1 m, then held 10 s;
#   - stiffness-proportional damping beta = 1e-4 s (a damping ratio beta w/2)
#     for the chain's joint modes that every extrusion event excites (up to
#     2.4 kHz: ratio 0.77) and that would otherwise bound the solver's step;
#     3.1e-4 at 1 Hz.  The modal model gets the same ratios (Kelvin-Voigt,
#     eta = beta EI).
# `boomdyn modes` along the run (order-n, 0.1 m links; modal, 3 modes):
#   t = 0 s (1.0 m)      2.62 Hz | 2.89 Hz
#   t = 10 s (1.76 m)    1.66 Hz | 1.58 Hz
#   t >= 19.7 s (2.5 m)  0.9996 Hz | 1.011 Hz
# so both meet the 1 Hz base at the end of the extrusion (25 links, d = 0)
# and resonate in the hold (docs/validation.md, "Fig. 3"; scripts/fig3.sh).
name: oscillating_base
beam:
  model: planar
  mass_model: lumped      # the paper's model (Eq. 1); the default is distributed
  root_segment: paper     # OA massless, root spring Eq. 2d; the default is smooth (docs/theory.md 5.4)
  segment_length: 0.1
  rho: 0.2
  EI: 295
  section:              # rotary inertia of the section (modal model only)
    shape: tube
    diameter: 0.1
    wall: 0.001
  shear:
    kappa: 1.0
    G: 1418             # with area 1: kappa A G = 1418 N (an effective value)
    area: 1.0
  rayleigh_beta: 1.0e-4
  modes: 3              # --method modal: three modes as in Fig. 3
  tip:
    mass: 1.0
    inertia: [0.5, 0.5, 0.5]
base:
  translation:
    type: sine
    direction: [0, 1, 0]
    amplitude: 0.00127
    frequency: 1.0
deployment:
  law: constant
  mode: extrude
  speed: 0.0762
  start_length: 1.0
  final_length: 2.5
run:
  hold: 10
  output_interval: 0.02
  rtol: 1.0e-8              # energy balance 2.6e-5 at 1e-6
  atol: 1.0e-10
