# an anchor used inside its own definition
chain:
  bodies: &b
    - {mass: 1, r2: [-1, 0, 0]}
    - *b
