/* The free base (docs/theory.md 13): the order-n accelerations against the
 * dense formulation with the base's coordinates, and through whole runs the
 * conservation of the system's momenta and the closed-form limits. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "boomdyn.h"
#include "freebase_util.h"
#include "testutil.h"

/* A beam on a free base at a random state and base state; moving: an
 * extrusion (the smooth root, d' and d'' nonzero). */
static void fb_spec(tu_rng *r, bd_spec *s, bd_kind kind, int n, int moving) {
  fb_beam_spec(r, s, kind, n, moving);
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

static double worst_planar, worst_spatial;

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
  /* a free base takes the general passes (basebody.c): the planar and
   * body-axis ones keep records of their own, not the Z_k, f_k it reads */
  ck_assert_int_eq(m->force_general, 1);
  for (int pass = 0; pass < 1; pass++) {
    in1 = in;
    ck_assert_int_eq(bd_freebase_accel(m, ws, &in1, q, u, xb, a1, xd, acc1), 0);
    double sc = 0, d = 0;
    for (int k = 0; k < N; k++) { sc = fmax(sc, fabs(a2[k])); d = fmax(d, fabs(a1[k] - a2[k])); }
    for (int i = 0; i < 6; i++) { sc = fmax(sc, fabs(acc2[i])); d = fmax(d, fabs(acc1[i] - acc2[i])); }
    double e = d / sc;
    if (kind == BD_BEAM_PLANAR) worst_planar = fmax(worst_planar, e);
    else worst_spatial = fmax(worst_spatial, e);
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
  worst_planar = worst_spatial = 0;
  for (int kind = 0; kind < 2; kind++)
    for (size_t i = 0; i < sizeof ns / sizeof ns[0]; i++)
      for (int moving = 0; moving < 2; moving++)
        for (int rep = 0; rep < 4; rep++) one_case(&r, kind ? BD_BEAM_SPATIAL : BD_BEAM_PLANAR, ns[i], moving);
  printf("free base, order-n vs dense (long double), 80 random beams and base states: planar %.2e, "
         "spatial %.2e\n", worst_planar, worst_spatial);
}
END_TEST

/* p and H_O are the gradients of the kinetic energy in v_O and w_B (they are
 * linear in the absolute velocities): the chain's kinetic energy from
 * bd_observe (its own kinematics), B's and OA's from bd_freebase_observe. */
static double kinetic(const bd_model *m, bd_work *ws, bd_observer *o, double *work, const bd_instant *in0,
                      const double *y, const double *xb) {
  bd_instant in = *in0;
  bd_obs ob;
  bd_freebase_instant(m, xb, &in);
  ck_assert_int_eq(bd_observe(m, ws, o, &in, y, &ob), 0);
  bd_freebase_observe(m, &in, y, xb, work, &ob);
  return ob.kinetic + ob.base_energy;
}

START_TEST(test_momentum_is_energy_gradient) {
  tu_rng r = {.s = 7};
  double worst = 0;
  for (int c = 0; c < 8; c++) {
    bd_kind kind = c % 2 ? BD_BEAM_SPATIAL : BD_BEAM_PLANAR;
    bd_spec s;
    fb_spec(&r, &s, kind, 3 + c, c >= 4);
    char err[256];
    bd_model *m = bd_model_compile(&s, err, sizeof err);
    ck_assert_msg(m != NULL, "compile: %s", err);
    double xb[13];
    rand_base(&r, m, xb);
    if (kind == BD_BEAM_SPATIAL) { /* a unit quaternion: B's basis is N's rotated */
      double n = sqrt(xb[0] * xb[0] + xb[1] * xb[1] + xb[2] * xb[2] + xb[3] * xb[3]);
      for (int i = 0; i < 4; i++) xb[i] /= n;
    }
    bd_instant in;
    if (c >= 4) bd_instant_fill(m, 0.3, 3 + c, 0.4 * m->L, 0.3, 0.1, &in);
    else bd_instant_fixed(m, 0.3, &in);
    const int N = in.N;
    double *y = malloc(2 * N * sizeof(double)), *work = malloc(18 * N * sizeof(double));
    for (int k = 0; k < 2 * N; k++) y[k] = tu_range(&r, -0.5, 0.5);
    bd_work *ws = bd_work_alloc(m->nmax);
    bd_observer *o = bd_observer_alloc(m->nmax);
    bd_instant i1 = in;
    bd_freebase_instant(m, xb, &i1);
    double p[3], H[3], rG[3], C[9];
    bd_freebase_momentum(m, &i1, y, y + N, xb, work, p, H, rG, NULL);
    bd_freebase_attitude(m, xb, C);
    /* back to B components, and H about O: H_O = H_G + r_OG x p */
    double pB[3], HG[3], HO[3], rOG[3], rO[3] = {0, 0, 0}, d[3];
    if (kind == BD_BEAM_PLANAR) { rO[0] = xb[1]; rO[1] = xb[2]; }
    else for (int i = 0; i < 3; i++) rO[i] = xb[4 + i];
    for (int i = 0; i < 3; i++) d[i] = rG[i] - rO[i];
    for (int i = 0; i < 3; i++) {
      pB[i] = C[i] * p[0] + C[3 + i] * p[1] + C[6 + i] * p[2];
      HG[i] = C[i] * H[0] + C[3 + i] * H[1] + C[6 + i] * H[2];
      rOG[i] = C[i] * d[0] + C[3 + i] * d[1] + C[6 + i] * d[2];
    }
    if (kind == BD_BEAM_PLANAR) { /* the plane's rows: p_1, p_2, H_3 (B's basis is N's turned about n3) */
      pB[2] = 0;
    }
    HO[0] = HG[0] + rOG[1] * pB[2] - rOG[2] * pB[1];
    HO[1] = HG[1] + rOG[2] * pB[0] - rOG[0] * pB[2];
    HO[2] = HG[2] + rOG[0] * pB[1] - rOG[1] * pB[0];
    /* central differences of T in the base's velocities */
    const int pl = kind == BD_BEAM_PLANAR;
    const int idx[6] = {pl ? 4 : 10, pl ? 5 : 11, pl ? -1 : 12, pl ? -1 : 7, pl ? -1 : 8, pl ? 3 : 9};
    double want[6] = {pB[0], pB[1], pB[2], HO[0], HO[1], HO[2]}, sc = 0, e = 0;
    for (int j = 0; j < 6; j++) {
      if (idx[j] < 0) continue;
      double h = 1e-4, xp[13], xm[13];
      memcpy(xp, xb, sizeof xp);
      memcpy(xm, xb, sizeof xm);
      xp[idx[j]] += h;
      xm[idx[j]] -= h;
      double g = (kinetic(m, ws, o, work, &in, y, xp) - kinetic(m, ws, o, work, &in, y, xm)) / (2 * h);
      sc = fmax(sc, fabs(want[j]));
      e = fmax(e, fabs(g - want[j]));
    }
    worst = fmax(worst, e / sc);
    ck_assert_msg(e / sc < 1e-8, "case %d: momentum vs dT/dv %.3g", c, e / sc);
    free(y); free(work);
    bd_work_free(ws);
    bd_observer_free(o);
    bd_model_free(m);
    bd_spec_free(&s);
  }
  printf("free base: p and H_O against central differences of the kinetic energy, 8 beams: %.2e\n", worst);
}
END_TEST

/* the largest drift of the system's H and p over the rows, relative to
 * max(|H0|, |H of B alone|) (p alike) */
typedef struct drift { int n; double H0[3], p0[3], hs, ps, dh, dp; } drift;
static void on_row(void *ctx, const bd_obs *ob, const double *y) {
  drift *d = ctx;
  (void)y;
  if (d->n++ == 0) {
    memcpy(d->H0, ob->angmom, sizeof d->H0);
    memcpy(d->p0, ob->momentum, sizeof d->p0);
    d->hs = sqrt(ob->angmom[0] * ob->angmom[0] + ob->angmom[1] * ob->angmom[1] + ob->angmom[2] * ob->angmom[2]);
    d->ps = sqrt(ob->momentum[0] * ob->momentum[0] + ob->momentum[1] * ob->momentum[1] + ob->momentum[2] * ob->momentum[2]);
  }
  d->hs = fmax(d->hs, ob->h_scale);
  d->ps = fmax(d->ps, ob->p_scale);
  for (int c = 0; c < 3; c++) {
    d->dh = fmax(d->dh, fabs(ob->angmom[c] - d->H0[c]));
    d->dp = fmax(d->dp, fabs(ob->momentum[c] - d->p0[c]));
  }
}

/* A torque-free run: kind, fixed (0) or extruding (1) or retracting (2) */
static void conserve(bd_kind kind, int mode, double *hrel, double *prel, int *events, double *dv, double *dw,
                     double *sv, double *sw) {
  bd_spec s;
  bd_spec_init(&s);
  s.kind = kind;
  s.beam.L = 1;
  s.beam.rho = 0.5;
  s.beam.EI = 300;
  s.beam.links = 6;
  s.anchor_d = mode ? 0 : 0.5;
  if (mode) {
    s.deploy.law = BD_DEPLOY_CONSTANT;
    s.deploy.speed = 0.25;
    s.deploy.retract = mode == 2;
    s.deploy.start_length = mode == 2 ? 6 : 2;
    s.deploy.final_length = mode == 2 ? 2 : 6;
    s.run.hold = 2;
  } else {
    s.run.t_end = 15;
  }
  bd_base_free_spec *f = &s.free_base;
  f->on = 1;
  f->mass = 40;
  double I[9] = {4, 0.3, 0, 0.3, 5, 0.1, 0, 0.1, 7};
  memcpy(f->inertia, I, sizeof I);
  {
    double c[3] = {-0.3, 0.2, kind == BD_BEAM_SPATIAL ? 0.1 : 0}, w[3] = {0.04, -0.02, 0.5}, v[3] = {0.1, -0.2, 0.05};
    for (int i = 0; i < 3; i++) {
      f->com[i] = c[i];
      f->omega0[i] = kind == BD_BEAM_SPATIAL ? w[i] : (i == 2 ? w[2] : 0);
      f->v0[i] = kind == BD_BEAM_SPATIAL ? v[i] : (i < 2 ? v[i] : 0);
    }
  }
  s.run.rtol = 1e-10;
  s.run.atol = 1e-12;
  s.run.output_interval = 0.25;
  s.run.solver = BD_SOLVER_ADAMS;
  if (!mode) { /* a bent start */
    int N = 6 * (kind == BD_BEAM_SPATIAL ? 2 : 1);
    s.nq0 = N;
    s.q0 = calloc(N, sizeof(double));
    for (int k = 0; k < N; k++) s.q0[k] = 0.02 * (k % 3) - 0.01;
  }
  char err[256];
  bd_model *m = bd_model_compile(&s, err, sizeof err);
  ck_assert_msg(m != NULL, "compile: %s", err);
  drift d = {0};
  bd_run_opts o = {0};
  o.on_row = on_row;
  o.ctx = &d;
  bd_run_result res;
  ck_assert_int_eq(bd_run(m, &o, &res), 0);
  ck_assert_msg(res.status == 0, "run: %s", res.reason);
  *hrel = d.dh / d.hs;
  *prel = d.dp / d.ps;
  *events = res.st.extrusions + res.st.retractions;
  *dv = res.fb_event_dv;
  *dw = res.fb_event_dw;
  *sv = res.fb_stop_dv;
  *sw = res.fb_stop_dw;
  bd_model_free(m);
  bd_spec_free(&s);
}

START_TEST(test_conservation) {
  static const char *modes[] = {"fixed length", "extrusion", "retraction"};
  for (int kind = 0; kind < 2; kind++)
    for (int mode = 0; mode < 3; mode++) {
      double h, p, dv, dw, sv, sw;
      int ev;
      conserve(kind ? BD_BEAM_SPATIAL : BD_BEAM_PLANAR, mode, &h, &p, &ev, &dv, &dw, &sv, &sw);
      printf("free base, torque-free, rtol 1e-10: %s %s (%d events): H about the mass centre %.2e, p %.2e "
             "(B's velocity change at a link event |dv| <= %.2e m/s, |dw| <= %.2e rad/s; at the stop %.2e, %.2e)\n",
             kind ? "spatial" : "planar", modes[mode], ev, h, p, dv, dw, sv, sw);
      ck_assert_msg(h <= 1e-9 && p <= 1e-9, "%s %s: H drift %.3g, p drift %.3g", kind ? "spatial" : "planar",
                    modes[mode], h, p);
      if (mode) ck_assert_int_ge(ev, 3);
    }
}
END_TEST

static Suite *fb_suite(void) {
  Suite *s = suite_create("freebase");
  TCase *tc = tcase_create("accelerations");
  tcase_set_timeout(tc, 120);
  tcase_add_test(tc, test_ordern_vs_dense);
  tcase_add_test(tc, test_momentum_is_energy_gradient);
  suite_add_tcase(s, tc);
  TCase *tr = tcase_create("conservation");
  tcase_set_timeout(tr, 300);
  tcase_add_test(tr, test_conservation);
  suite_add_tcase(s, tr);
  return s;
}

int main(void) {
  SRunner *sr = srunner_create(fb_suite());
  srunner_run_all(sr, CK_NORMAL);
  int failures = srunner_ntests_failed(sr);
  srunner_free(sr);
  return failures != 0;
}
