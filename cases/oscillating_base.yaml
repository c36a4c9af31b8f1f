# Extrusion from a transversely oscillating base: the setting of Banerjee
# (1991), Fig. 3 (after Creamer, AIAA Dynamics Specialist Conf., 1990): a
# Timoshenko beam (stiffness of Eq. 18) with a tip mass of large rotary
# inertia, extruded at 3 in/s (0.0762 m/s) from a base that oscillates
# transversely with amplitude 0.05 in (0.00127 m) at 1 Hz.  The paper gives
# only those figures; the beam data here are ASSUMED:
#   - aluminium tube, diameter 10 mm, wall 1 mm: E = 70 GPa, G = 26 GPa,
#     kappa = 0.5 (thin-walled tube), rho = 2700 kg/m^3 * A = 0.0763 kg/m;
#   - tip body 1 kg with rotary inertia 0.5 kg m^2 about b3 (large: the tip
#     hardly rotates, so the beam bends like a guided cantilever);
#   - extruded from 0.5 m to 2.5 m in links of 0.1 m, then held 10 s;
#   - hinge damping 0.005 N m s/rad: about 2% of critical for the highest
#     joint mode (~3000 rad/s), which every extrusion event excites, and
#     a damping ratio below 1e-4 at 1 Hz.
# With these data the guided-cantilever frequency sqrt(12 EI / (l^3 m_tip))
# passes 1 Hz near l = 1.8 m, so the run shows the approach to resonance.
name: oscillating_base
beam:
  model: planar
  segment_length: 0.1
  rho: 0.0763
  E: 7.0e10
  section:
    shape: tube
    diameter: 0.010
    wall: 0.001
  shear:
    kappa: 0.5
    G: 2.6e10
  damping: 0.005            # assumed: 2% of critical for the highest joint mode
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
  start_length: 0.5
  final_length: 2.5
run:
  hold: 10
  output_interval: 0.02
  rtol: 1.0e-8              # energy balance 2.6e-5 at 1e-6
  atol: 1.0e-10
