chain:
  bodies:
    - mass: 1
deployment:
  law: constant
  mode: extrude
  start_length: 5
  final_length: 50
  speed: 0.1
