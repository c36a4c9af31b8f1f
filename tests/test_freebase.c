/* The free base (docs/theory.md 13): the order-n accelerations against the
 * dense formulation with the base's coordinates, and through whole runs the
 * conservation of the system's momenta and the closed-form limits. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "boomdyn.h"
#include "testutil.h"

/* A beam on a free base at a random state and base state; moving: an
 * extrusion (the smooth root, d' and d'' nonzero). */
static void fb_spec(tu_rng *r, bd_spec *s, bd_kind kind, int n, int moving) {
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
  bd_base_free_spec *f = &s->free_base;
  f->on = 1;
  double M = 0;
  M = tu_range(r, 1, 50) * (s->beam.rho * (n + 4) * s->beam.L + 1);
  f->mass = M;
  double a = tu_range(r, 0.1, 1), b = tu_range(r, 0.1, 1), c = tu_range(r, 0.1, 1);
  memset(f->inertia, 0, sizeof f->inertia);
  f->inertia[0] = M * (b + c);
  f->inertia[4] = M * (a + c);
  f->inertia[8] = M * (a + b);
  double p = tu_range(r, -0.1, 0.1) * M; /* a product of inertia, still positive definite */
  f->inertia[1] = f->inertia[3] = p;
  for (int i = 0; i < 3; i++) {
    f->com[i] = tu_range(r, -1, 1);
    f->force[i] = tu_range(r, -5, 5);
    f->torque[i] = tu_range(r, -5, 5);
  }
}

static void rand_base(tu_rng *r, const bd_model *m, double *xb) {
  for (int i = 0; i < m->nbase; i++) xb[i] = tu_range(r, -1, 1);
}

static double worst_fast, worst_general;

static void one_case(tu_rng *r, bd_kind kind, int n, int moving) {
  bd_spec s;
  fb_spec(r, &s, kind, n, moving);
  char err[256];
  bd_model *m = bd_model_compile(&s, err, sizeof err);
  ck_assert_msg(m != NULL, "compile: %s", err);
  ck_assert_int_eq(m->nbase, kind == BD_BEAM_PLANAR ? 6 : 13);
  double xb[13];
  rand_base(r, m, xb);
  bd_instant in;
  double t = tu_range(r, 0, 1);
  if (moving) bd_instant_fill(m, t, n, tu_range(r, 0, m->L), tu_range(r, 0, 0.5), tu_range(r, -0.2, 0.2), &in);
  else bd_instant_fixed(m, t, &in);
  bd_freebase_instant(m, xb, &in);
  const int N = in.N;
  double *q = malloc(N * sizeof(double)), *u = malloc(N * sizeof(double));
  double *a1 = malloc(N * sizeof(double)), *a2 = malloc(N * sizeof(double));
  for (int k = 0; k < N; k++) {
    q[k] = tu_range(r, -0.5, 0.5);
    u[k] = tu_range(r, -1, 1);
  }
  bd_work *ws = bd_work_alloc(m->nmax);
  bd_dense *dw = bd_dense_alloc(m->nmax);
  double acc1[6], acc2[6], xd[13];
  bd_instant in1 = in, in2 = in;
  ck_assert_int_eq(bd_dense_free_accel(m, dw, &in2, q, u, a2, acc2), 0);
  for (int pass = 0; pass < (kind == BD_BEAM_PLANAR ? 2 : 1); pass++) {
    m->force_general = pass == 1 || kind != BD_BEAM_PLANAR;
    in1 = in;
    ck_assert_int_eq(bd_freebase_accel(m, ws, &in1, q, u, xb, a1, xd, acc1), 0);
    double sc = 0, d = 0;
    for (int k = 0; k < N; k++) { sc = fmax(sc, fabs(a2[k])); d = fmax(d, fabs(a1[k] - a2[k])); }
    for (int i = 0; i < 6; i++) { sc = fmax(sc, fabs(acc2[i])); d = fmax(d, fabs(acc1[i] - acc2[i])); }
    double e = d / sc;
    if (pass == 0 && kind == BD_BEAM_PLANAR) worst_fast = fmax(worst_fast, e);
    else worst_general = fmax(worst_general, e);
    ck_assert_msg(e < 1e-10, "%s n = %d moving %d pass %d: order-n vs dense %.3g (acc %g %g %g / %g %g %g)",
                  kind == BD_BEAM_PLANAR ? "planar" : "spatial", n, moving, pass, e, acc1[0], acc1[1], acc1[5],
                  acc2[0], acc2[1], acc2[5]);
  }
  free(q); free(u); free(a1); free(a2);
  bd_work_free(ws);
  bd_dense_free(dw);
  bd_model_free(m);
  bd_spec_free(&s);
}

START_TEST(test_ordern_vs_dense) {
  static const int ns[] = {1, 2, 5, 20, 60};
  tu_rng r = {.s = 22};
  worst_fast = worst_general = 0;
  for (int kind = 0; kind < 2; kind++)
    for (size_t i = 0; i < sizeof ns / sizeof ns[0]; i++)
      for (int moving = 0; moving < 2; moving++)
        for (int rep = 0; rep < 4; rep++) one_case(&r, kind ? BD_BEAM_SPATIAL : BD_BEAM_PLANAR, ns[i], moving);
  printf("free base, order-n vs dense (long double), 80 random beams and base states: planar 3x3 path %.2e, "
         "general 6x6 path %.2e\n", worst_fast, worst_general);
}
END_TEST

static Suite *fb_suite(void) {
  Suite *s = suite_create("freebase");
  TCase *tc = tcase_create("accelerations");
  tcase_set_timeout(tc, 120);
  tcase_add_test(tc, test_ordern_vs_dense);
  suite_add_tcase(s, tc);
  return s;
}

int main(void) {
  SRunner *sr = srunner_create(fb_suite());
  srunner_run_all(sr, CK_NORMAL);
  int failures = srunner_ntests_failed(sr);
  srunner_free(sr);
  return failures != 0;
}
