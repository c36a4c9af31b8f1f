chain:
  bodies:
    - mass: "1.0"
