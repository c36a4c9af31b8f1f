/* The order-n right-hand side allocates nothing: malloc, calloc and realloc are
 * wrapped at link time (-Wl,--wrap) and counted while it runs. */
#include <check.h>
#include <stdlib.h>

#include "boomdyn.h"

void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t s);
void *__real_realloc(void *p, size_t n);
static int counting, count;
void *__wrap_malloc(size_t n) { count += counting; return __real_malloc(n); }
void *__wrap_calloc(size_t n, size_t s) { count += counting; return __real_calloc(n, s); }
void *__wrap_realloc(void *p, size_t n) { count += counting; return __real_realloc(p, n); }

static bd_model *spatial_beam(void) {
  bd_spec s;
  bd_spec_init(&s);
  s.kind = BD_BEAM_SPATIAL;
  s.beam.links = 30;
  s.beam.L = 1;
  s.beam.rho = 1;
  s.beam.EI = 10;
  s.beam.damping = 0.1;
  s.rot.kind = BD_ROT_EQ26;
  s.rot.omega1 = 0.0174533;
  s.rot.t1 = 600;
  s.rot.bias[0] = 0.001;
  char err[128];
  bd_model *m = bd_model_compile(&s, err, sizeof err);
  bd_spec_free(&s);
  return m;
}

START_TEST(ordern_allocates_nothing) {
  bd_model *m = spatial_beam();
  ck_assert_ptr_nonnull(m);
  bd_instant in;
  bd_instant_fixed(m, 100.0, &in);
  int N = in.N;
  bd_work *ws = bd_work_alloc(N);
  double *q = calloc((size_t)N, sizeof *q), *u = calloc((size_t)N, sizeof *u), *ud = calloc((size_t)N, sizeof *ud);
  double *arm = calloc((size_t)N, sizeof *arm);
  for (int k = 0; k < N; k++) { q[k] = 0.01 * k; u[k] = -0.02 * k; arm[k] = 0.5; }
  counting = 1;
  count = 0;
  for (int r = 0; r < 100; r++) {
    bd_ordern_accel(m, ws, &in, q, u, NULL, ud);
    bd_ordern_accel(m, ws, &in, q, u, arm, ud);
  }
  counting = 0;
  ck_assert_int_eq(count, 0);
  /* the counter works: the dense workspace allocation is seen */
  counting = 1;
  bd_dense *dw = bd_dense_alloc(N);
  counting = 0;
  ck_assert_int_gt(count, 0);
  bd_dense_free(dw);
  free(q); free(u); free(ud); free(arm);
  bd_work_free(ws);
  bd_model_free(m);
}
END_TEST

/* the tree of booms on a free base (tree.c): two booms of that beam */
START_TEST(tree_allocates_nothing) {
  bd_model *m = spatial_beam();
  ck_assert_ptr_nonnull(m);
  m->force_general = 1; /* a free B takes the general passes (tree.c) */
  bd_tree T = {.K = 2, .free = 1, .planar = 0, .mass = 500, .inertia = {100, 0, 0, 0, 120, 0, 0, 0, 140}};
  bd_instant in[2];
  int Nt = 0;
  for (int k = 0; k < 2; k++) {
    T.boom[k] = m;
    T.C[k][0] = T.C[k][4] = k ? -1 : 1; /* the second along -b1 (a half turn about b3) */
    T.C[k][8] = 1;
    T.o[k][0] = k ? -0.5 : 0.5;
    bd_instant_fixed(m, 100.0, &in[k]);
    Nt += in[k].N;
  }
  T.C_NB0[0] = T.C_NB0[4] = T.C_NB0[8] = 1;
  char err[128];
  ck_assert_int_eq(bd_tree_check(&T, err, sizeof err), 0);
  bd_tree_work *W = bd_tree_work_alloc(&T);
  ck_assert_ptr_nonnull(W);
  double *y = calloc((size_t)(2 * Nt + 13), sizeof *y), *ud = calloc((size_t)Nt, sizeof *ud), acc[6], xd[13];
  for (int k = 0; k < 2 * Nt; k++) y[k] = 0.01 * (k % 17) - 0.05;
  y[2 * Nt] = 1;
  y[2 * Nt + 9] = 0.3;
  int rc = 0;
  counting = 1;
  count = 0;
  for (int r = 0; r < 100; r++) {
    rc |= bd_tree_accel(&T, W, in, y, ud, acc);
    bd_tree_rates(&T, y + 2 * Nt, acc, xd);
  }
  counting = 0;
  ck_assert_int_eq(rc, 0);
  ck_assert_int_eq(count, 0);
  free(y); free(ud);
  bd_tree_work_free(W);
  bd_model_free(m);
}
END_TEST

/* a tree's run allocates at its start and at its solver builds, never per
 * step: two runs of the free tree above, one 4 times as long (no events),
 * make the same number of allocations (Adams, and BDF2 with GMRES and the
 * preconditioner) */
START_TEST(tree_run_allocates_per_run) {
  bd_model *m = spatial_beam();
  ck_assert_ptr_nonnull(m);
  m->force_general = 1;
  m->run.solver = BD_SOLVER_ADAMS;
  m->run.rtol = 1e-8;
  m->run.atol = 1e-10;
  m->run.output_interval = 0.05;
  m->t_run = 0;
  bd_tree T = {.K = 2, .free = 1, .planar = 0, .mass = 500, .inertia = {100, 0, 0, 0, 120, 0, 0, 0, 140}};
  for (int k = 0; k < 2; k++) {
    T.boom[k] = m;
    T.C[k][0] = T.C[k][4] = k ? -1 : 1;
    T.C[k][8] = 1;
    T.o[k][0] = k ? -0.5 : 0.5;
  }
  T.C_NB0[0] = T.C_NB0[4] = T.C_NB0[8] = 1;
  double xb0[13] = {1, 0, 0, 0, 0, 0, 0, 0.02, 0, 0.3, 0, 0, 0};
  bd_tree_run_opts o = {0};
  o.xb0 = xb0;
  bd_tree_run_result r;
  const bd_solver_kind sk[2] = {BD_SOLVER_ADAMS, BD_SOLVER_BDF2_PGMRES}; /* and the boom-by-boom preconditioner */
  for (int i = 0; i < 2; i++) {
    int n[2];
    long steps[2];
    m->run.solver = sk[i];
    for (int j = 0; j < 2; j++) {
      m->t_end = j ? 2.0 : 0.5;
      counting = 1;
      count = 0;
      int rc = bd_tree_run(&T, &o, &r);
      counting = 0;
      ck_assert_msg(rc == 0, "%s", r.reason);
      n[j] = count;
      steps[j] = r.steps;
    }
    ck_assert_int_gt(steps[1], 2 * steps[0]);
    ck_assert_int_gt(n[0], 0); /* the counter sees the run's own */
    ck_assert_int_eq(n[0], n[1]);
  }
  bd_model_free(m);
}
END_TEST

int main(void) {
  Suite *s = suite_create("alloc");
  TCase *tc = tcase_create("rhs");
  tcase_add_test(tc, ordern_allocates_nothing);
  tcase_add_test(tc, tree_allocates_nothing);
  tcase_add_test(tc, tree_run_allocates_per_run);
  suite_add_tcase(s, tc);
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  int nf = srunner_ntests_failed(sr);
  srunner_free(sr);
  return nf != 0;
}
