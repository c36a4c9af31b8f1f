chain:
  bodies:
    - mass: 1
    - mass: 2
      foo: 3
