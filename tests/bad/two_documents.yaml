chain:
  bodies:
    - mass: 1
---
gravity: [0, 0, 0]
