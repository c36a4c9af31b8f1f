chain:
  bodies:
    - {mass: 1, r2: [-1, 0, 0]}
initial:
  q: [0.1]
  u: *s
