# Body 2 is a point mass on its own hinge axis (r2 = 0, no inertia), and body
# 1's hinge sits on the same axis: rotating the two hinges against each other
# moves nothing with inertia.  The mass matrix is singular; check names body 2.
chain:
  bodies:
    - {mass: 1, inertia: [1, 1, 1], r2: [-1, 0, 0]}
    - {mass: 2}
run: {t_end: 1}
