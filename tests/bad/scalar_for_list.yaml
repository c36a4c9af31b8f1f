chain:
  bodies:
    - mass: 1
gravity: 9.81
