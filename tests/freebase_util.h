/* A random beam for the free-base and tree tests (test_freebase.c,
 * test_tree.c); moving: an extrusion (the smooth root, d' and d'' nonzero).
 * Its base is left prescribed and motionless.  static only. */
#ifndef BD_FREEBASE_UTIL_H
#define BD_FREEBASE_UTIL_H
#include "boomdyn.h"
#include "testutil.h"

static void fb_beam_spec(tu_rng *r, bd_spec *s, bd_kind kind, int n, int moving) {
  bd_spec_init(s);
  s->kind = kind;
  s->beam.links = n;
  s->beam.L = tu_range(r, 0.5, 3);
  s->beam.rho = tu_range(r, 0.1, 2);
  s->beam.EI = tu_range(r, 0, 1e4);
  s->beam.damping = tu_range(r, 0, 2);
  if (tu_uniform(r) < 0.5) {
    s->beam.tip_mass = tu_range(r, 0, 3);
    for (int i = 0; i < 3; i++) s->beam.tip_inertia[i] = tu_range(r, 0, 1);
  }
  s->anchor_d = moving ? 0 : tu_range(r, 0, s->beam.L);
  if (moving) {
    s->deploy.law = BD_DEPLOY_CONSTANT;
    s->deploy.speed = 0.3;
    s->deploy.start_length = n * s->beam.L;
    s->deploy.final_length = (n + 3) * s->beam.L;
    s->run.t_end = 1;
  }
}
#endif
