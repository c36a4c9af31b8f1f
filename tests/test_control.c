/* Control (docs/theory.md 12): the rate law and its events against the closed form,
 * the tension law's algebraic loop solved exactly, the tip thrust in the
 * order-n passes against the dense formulation, its work in the energy
 * balance, and plugin loading errors. */
#include <check.h>
#include <libgen.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "boomdyn.h"
#include "testutil.h"

static bd_model *model_of(const char *yaml) {
  bd_spec s;
  char err[1024];
  int rc = bd_case_read_buffer("control.yaml", yaml, strlen(yaml), NULL, 0, &s, err, sizeof err);
  ck_assert_msg(rc == 0, "%s", err);
  bd_model *m = bd_model_compile(&s, err, sizeof err);
  ck_assert_msg(m != NULL, "%s", err);
  bd_spec_free(&s);
  return m;
}

/* ---- the rate law: with no limit active it is linear in x = l - target,
 * x'' + k_v x' + k_v k_l x = 0, independent of the beam ----------------- */

static const char *rate_case =
    "beam: {model: planar, segment_length: 2.5, rho: 0.3644, EI: 4447}\n"
    "base: {rotation: {type: constant, omega: [0, 0, 0.0174533]}}\n"
    "deployment: {law: feedback, start_length: 20, start_rate: 0.05, min_length: 2.5, max_length: 30}\n"
    "control:\n"
    "  deployment: {type: rate, target_length: 11.3, length_gain: 0.02, rate_gain: 0.1, rate_limit: 1000}\n"
    "run: {t_end: 300, output_interval: 1, rtol: 1e-11, atol: 1e-12}\n";

static const double KL = 0.02, KV = 0.1, TGT = 11.3, X0 = 20 - 11.3, V0 = 0.05;

static double x_exact(double t) { /* overdamped: k_v^2 > 4 k_v k_l */
  double disc = sqrt(KV * KV - 4 * KV * KL), r1 = 0.5 * (-KV + disc), r2 = 0.5 * (-KV - disc);
  double A = (V0 - r2 * X0) / (r1 - r2), B = X0 - A;
  return A * exp(r1 * t) + B * exp(r2 * t);
}

typedef struct rec {
  double worst_l;
  int nev;
  double tev[16];
  int kind[16];
} rec;

static void on_row(void *ctx, const bd_obs *ob, const double *y) {
  (void)y;
  rec *r = ctx;
  double e = fabs(ob->length - (TGT + x_exact(ob->t)));
  if (e > r->worst_l) r->worst_l = e;
}
static void on_event(void *ctx, double t, int kind, int nb, int na, double rp, double rv) {
  (void)nb, (void)na, (void)rp, (void)rv;
  rec *r = ctx;
  if (r->nev < 16) { r->tev[r->nev] = t; r->kind[r->nev] = kind; }
  r->nev++;
}

START_TEST(rate_law_and_its_events_against_the_closed_form) {
  bd_model *m = model_of(rate_case);
  ck_assert_int_eq(m->feedback, 1);
  rec r;
  memset(&r, 0, sizeof r);
  bd_run_opts o;
  memset(&o, 0, sizeof o);
  o.on_row = on_row;
  o.on_event = on_event;
  o.ctx = &r;
  bd_run_result res;
  ck_assert_int_eq(bd_run(m, &o, &res), 0);
  /* l starts at 20 = 8 L moving out (l' = 0.05, n = 8, d = 0), rises to
   * 20.06 m and comes back: retractions at l = 20, 17.5, 15, 12.5 (the
   * target 11.3 m lies between 12.5 and 10) */
  double worst_t = 0;
  for (int i = 0; i < r.nev && i < 16; i++) {
    /* the closed-form time at which l crosses the boundary of this event */
    double lb = 2.5 * floor((TGT + x_exact(r.tev[i])) / 2.5 + 0.5); /* the boundary crossed */
    double a = r.tev[i] - 5, b = r.tev[i] + 5;
    /* bisection on x(t) + TGT - lb around the event (monotone there) */
    double fa = TGT + x_exact(a) - lb;
    for (int it = 0; it < 200; it++) {
      double c = 0.5 * (a + b), fc = TGT + x_exact(c) - lb;
      if ((fc > 0) == (fa > 0)) { a = c; fa = fc; } else b = c;
    }
    worst_t = fmax(worst_t, fabs(0.5 * (a + b) - r.tev[i]));
  }
  printf("rate law: %d events (%d extrusions, %d retractions); l against the closed form %.2e m, event times %.2e s\n",
         r.nev, res.st.extrusions, res.st.retractions, r.worst_l, worst_t);
  ck_assert_int_eq(res.st.retractions, 4);
  ck_assert_int_eq(res.st.extrusions, 0);
  ck_assert_int_eq(res.n_final, 4);
  ck_assert_msg(r.worst_l <= 1e-7, "l off the closed form by %.3g m", r.worst_l);
  ck_assert_msg(worst_t <= 1e-6, "event times off the closed form by %.3g s", worst_t);
  ck_assert_msg(res.energy_balance <= 1e-8, "energy balance %.3g", res.energy_balance);
  bd_model_free(m);
}
END_TEST

/* ---- the tension law: the axial force at A is the commanded tension ---- */

static const char *tension_case =
    "beam: {model: planar, segment_length: 5, rho: 0.3644, EI: 0, tip: {mass: 3}}\n"
    "base: {rotation: {type: constant, omega: [0, 0, 0.05]}}\n"
    "deployment: {law: feedback, start_length: 62, start_rate: -0.03, max_length: 80}\n"
    "control:\n"
    "  deployment: {type: tension, target_length: 40, length_gain: 0.02, rate_gain: 3}\n"
    "  thruster: {kp: 0.1, kd: 0.5, max_force: 0.2}\n"
    "run: {t_end: 10}\n";

START_TEST(tension_law_solves_its_loop_exactly) {
  bd_model *m = model_of(tension_case);
  char err[512];
  bd_control *c = bd_control_alloc(m, err, sizeof err);
  ck_assert_msg(c != NULL, "%s", err);
  bd_work *ws = bd_work_alloc(m->nmax), *w2 = bd_work_alloc(m->nmax);
  int n = 12, N = n;
  double *y = calloc(2 * (size_t)N, sizeof *y), *ud = calloc((size_t)N, sizeof *ud), *ud2 = calloc((size_t)N, sizeof *ud2);
  tu_rng rng = {7};
  for (int k = 0; k < N; k++) { y[k] = tu_range(&rng, -0.3, 0.3); y[N + k] = tu_range(&rng, -0.05, 0.05); }
  double lx[2] = {62, -0.03};
  bd_instant in;
  bd_control_out co;
  ck_assert_int_eq(bd_control_instant(m, c, ws, 3.0, n, +1, y, y + N, lx, &in, ud, &co, err, sizeof err), 0);
  ck_assert_msg(in.thrust && fabs(co.thrust[1]) > 0, "no thrust");
  /* an independent pass at the instant the law returned */
  ck_assert_int_eq(bd_ordern_accel(m, w2, &in, y, y + N, NULL, ud2), 0);
  double T = -(w2->root_force[0] * m->anchor_dir[0] + w2->root_force[1] * m->anchor_dir[1] +
               w2->root_force[2] * m->anchor_dir[2]);
  double w2n = 0.05 * 0.05, Tnom = (0.5 * 0.3644 * 62 * 62 + 3 * 62) * w2n;
  double Tcmd = Tnom + 0.02 * (62 - 40) + 3 * (-0.03);
  double eT = fabs(T - Tcmd) / Tcmd, eU = tu_maxrel(ud, ud2, N), eW = fabs(co.tension_cmd - Tcmd) / Tcmd;
  printf("tension law: T %.12g N commanded %.12g N (rel %.1e); l'' %.6g m/s^2; combined accelerations vs a pass "
         "%.1e\n", T, Tcmd, eT, co.ldd, eU);
  ck_assert_msg(eT <= 1e-12 && eW <= 1e-15, "tension %.17g, commanded %.17g", T, Tcmd);
  /* what the step-end observation takes from this call (bd_control_last):
   * the state, and the final root wrench, whose tension is the commanded one */
  const bd_control_pass *p = bd_control_last(c);
  ck_assert(p->ok && p->t == 3.0 && p->n == n && p->N == N && p->in.ddd == in.ddd);
  ck_assert(memcmp(p->y, y, 2 * (size_t)N * sizeof *y) == 0 && p->y[2 * N] == lx[0] && p->y[2 * N + 1] == lx[1]);
  double Tp = -(p->F[0] * m->anchor_dir[0] + p->F[1] * m->anchor_dir[1] + p->F[2] * m->anchor_dir[2]);
  ck_assert_msg(fabs(Tp - Tcmd) <= 1e-12 * Tcmd, "kept pass: tension %.17g, commanded %.17g", Tp, Tcmd);
  /* a call without udot is not a right-hand side: the record stays */
  bd_control_out co2;
  ck_assert_int_eq(bd_control_instant(m, c, ws, 4.0, n, +1, y, y + N, lx, &in, NULL, &co2, err, sizeof err), 0);
  ck_assert(p->ok && p->t == 3.0);
  ck_assert_msg(eU <= 1e-12, "accelerations from the affine combination differ by %.3g", eU);
  /* the observation's call (no accelerations): the same instant, output and
   * final wrench to the bit, and the record stays */
  bd_instant in3;
  bd_control_out co3;
  ck_assert_int_eq(bd_control_wrench(m, c, w2, 3.0, n, +1, y, y + N, lx, &in3, &co3, err, sizeof err), 0);
  ck_assert(in3.ddd == p->in.ddd && in3.thrust == p->in.thrust && memcmp(&co3, &p->out, sizeof co3) == 0);
  ck_assert(memcmp(in3.tip_force, p->in.tip_force, sizeof in3.tip_force) == 0 &&
            memcmp(in3.tip_torque, p->in.tip_torque, sizeof in3.tip_torque) == 0);
  ck_assert(memcmp(w2->root_force, p->F, sizeof p->F) == 0 && memcmp(w2->root_moment, p->M, sizeof p->M) == 0);
  ck_assert(p->ok && p->t == 3.0);
  free(y); free(ud); free(ud2);
  bd_work_free(ws);
  bd_work_free(w2);
  bd_control_free(c);
  bd_model_free(m);
}
END_TEST

/* ---- the tip thrust in the order-n passes against the dense formulation ---- */

START_TEST(thrust_ordern_matches_dense) {
  static const char *cases[] = {
      "beam: {model: planar, links: 9, segment_length: 2, rho: 0.5, EI: 300, mass_model: distributed, tip: {mass: 2}}\n"
      "base: {rotation: {type: constant, omega: [0, 0, 0.3]}}\nrun: {t_end: 1}\n",
      "beam: {model: spatial, links: 7, segment_length: 2, rho: 0.5, EI: 300, tip: {mass: 1}}\n"
      "base: {rotation: {type: constant, omega: [0.1, 0.2, 0.3]}}\nrun: {t_end: 1}\n"};
  for (int ci = 0; ci < 2; ci++) {
    bd_model *m = model_of(cases[ci]);
    bd_instant in;
    bd_instant_fixed(m, 0.5, &in);
    int N = in.N;
    tu_rng rng = {11 + ci};
    double *y = calloc(2 * (size_t)N, sizeof *y), *a = calloc((size_t)N, sizeof *a), *b = calloc((size_t)N, sizeof *b);
    for (int k = 0; k < N; k++) { y[k] = tu_range(&rng, -0.6, 0.6); y[N + k] = tu_range(&rng, -0.4, 0.4); }
    in.thrust = 1;
    for (int i = 0; i < 3; i++) { in.tip_force[i] = tu_range(&rng, -3, 3); in.tip_torque[i] = tu_range(&rng, -2, 2); }
    bd_work *ws = bd_work_alloc(N);
    bd_dense *dw = bd_dense_alloc(N);
    ck_assert_int_eq(bd_ordern_accel(m, ws, &in, y, y + N, NULL, a), 0);
    ck_assert_int_eq(bd_dense_accel(m, dw, &in, y, y + N, b), 0);
    double e = tu_maxrel(a, b, N);
    /* and the thrust changes the answer (the test can fail) */
    in.thrust = 0;
    ck_assert_int_eq(bd_ordern_accel(m, ws, &in, y, y + N, NULL, a), 0);
    double d = tu_maxrel(a, b, N);
    printf("tip thrust, %s beam: order-n vs dense %.1e (without the thrust %.1e)\n", ci ? "spatial" : "planar", e, d);
    ck_assert_msg(e <= 1e-11, "order-n and dense differ by %.3g with a tip thrust", e);
    ck_assert_msg(d >= 1e-6, "the thrust made no difference (%.3g)", d);
    free(y); free(a); free(b);
    bd_work_free(ws);
    bd_dense_free(dw);
    bd_model_free(m);
  }
}
END_TEST

/* ---- the thruster's work in the energy balance; its impulse ---- */

typedef struct imp { double t0, f0, sum, last; int n; } imp;
static void on_row_imp(void *ctx, const bd_obs *ob, const double *y) {
  (void)y;
  imp *p = ctx;
  if (p->n++) p->sum += 0.5 * (p->f0 + ob->thrust_norm) * (ob->t - p->t0);
  p->t0 = ob->t;
  p->f0 = ob->thrust_norm;
  p->last = ob->impulse;
}

START_TEST(thruster_work_and_impulse) {
  /* a stiff spinning beam started bent: the PD thruster brakes it */
  static const char *c =
      "beam: {model: planar, links: 6, segment_length: 2, rho: 0.5, EI: 200}\n"
      "base: {rotation: {type: constant, omega: [0, 0, 0.2]}}\n"
      "control:\n  thruster: {kp: 0.5, kd: 0.8, max_force: 0.3}\n"
      "initial: {q: [0.02, 0.03, 0.01, -0.02, 0.05, 0.04]}\n"
      "run: {t_end: 20, output_interval: 0.001, rtol: 1e-11, atol: 1e-12}\n";
  bd_model *m = model_of(c);
  imp p;
  memset(&p, 0, sizeof p);
  bd_run_opts o;
  memset(&o, 0, sizeof o);
  o.on_row = on_row_imp;
  o.ctx = &p;
  bd_run_result r;
  ck_assert_int_eq(bd_run(m, &o, &r), 0);
  double eI = fabs(p.sum - p.last) / p.last;
  printf("thruster: energy balance %.1e (work %.4g J), impulse %.6g N s against the rows' trapezoid %.6g (rel %.1e)\n",
         r.energy_balance, r.work_in, p.last, p.sum, eI);
  ck_assert_msg(r.energy_balance <= 1e-8, "energy balance %.3g with a thruster", r.energy_balance);
  ck_assert_msg(fabs(r.work_in) > 1e-6, "the thruster did no work (%.3g J)", r.work_in);
  ck_assert_msg(eI <= 1e-5, "impulse %.9g against the trapezoid %.9g", p.last, p.sum);
  bd_model_free(m);
}
END_TEST

/* ---- plugins that cannot load ---- */

START_TEST(plugin_load_errors) {
  const char *bin = getenv("BD_BIN");
  char dir[1024], lib[1200], yaml[2048], err[1024];
  snprintf(dir, sizeof dir, "%s", bin ? bin : "build/boomdyn");
  snprintf(lib, sizeof lib, "%s/examples/libretrieval.so", dirname(dir));
  const char *tmpl = "beam: {model: planar, segment_length: 5, rho: 0.3644, EI: 0}\n"
                     "deployment: {law: feedback, start_length: 50}\n"
                     "control: {plugin: {path: '%s', symbol: %s}}\nrun: {t_end: 1}\n";
  struct { const char *path, *sym, *want; } cases[] = {
      {"no/such/lib.so", "f", "control.plugin.path: cannot load 'no/such/lib.so'"},
      {lib, "no_such_function", "control.plugin.symbol: 'no_such_function' not found"},
      {lib, "retrieval_control", NULL},
  };
  for (int i = 0; i < 3; i++) {
    snprintf(yaml, sizeof yaml, tmpl, cases[i].path, cases[i].sym);
    bd_model *m = model_of(yaml);
    bd_control *c = bd_control_alloc(m, err, sizeof err);
    if (cases[i].want) {
      ck_assert_ptr_null(c);
      ck_assert_msg(strstr(err, cases[i].want) != NULL, "got '%s', want '%s'", err, cases[i].want);
    } else {
      ck_assert_msg(c != NULL, "%s", err);
      /* the sample refuses too few params: a clean failure with its message */
      bd_work *ws = bd_work_alloc(m->nmax);
      int N = 10;
      double *y = calloc(2 * (size_t)N, sizeof *y), lx[2] = {50, 0};
      bd_instant in;
      bd_control_out co;
      ck_assert_int_eq(bd_control_instant(m, c, ws, 0, 10, +1, y, y + N, lx, &in, NULL, &co, err, sizeof err), -2);
      ck_assert_msg(strstr(err, "expected 8 or 9 params, got 0") != NULL, "got '%s'", err);
      free(y);
      bd_work_free(ws);
    }
    bd_control_free(c);
    bd_model_free(m);
  }
}
END_TEST

int main(void) {
  Suite *s = suite_create("control");
  TCase *tc = tcase_create("issue13");
  tcase_set_timeout(tc, 120);
  tcase_add_test(tc, rate_law_and_its_events_against_the_closed_form);
  tcase_add_test(tc, tension_law_solves_its_loop_exactly);
  tcase_add_test(tc, thrust_ordern_matches_dense);
  tcase_add_test(tc, thruster_work_and_impulse);
  tcase_add_test(tc, plugin_load_errors);
  suite_add_tcase(s, tc);
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  int nf = srunner_ntests_failed(sr);
  srunner_free(sr);
  return nf ? 1 : 0;
}
