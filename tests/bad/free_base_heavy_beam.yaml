# base.mass must exceed the mass of the beam it extrudes
beam: {model: planar, segment_length: 1, rho: 1, EI: 10}
base:
  dynamics: free
  mass: 2
  inertia: [1, 1, 1]
deployment: {law: constant, mode: extrude, speed: 0.1, start_length: 1, final_length: 5}
