chain:
  bodies:
    - mass: 1
gravity: [0, 0, -9.81
initial:
  q: [0]
