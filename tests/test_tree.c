/* Several booms on one base (docs/theory.md 13.9): the tree's order-n
 * accelerations against its dense formulation, one boom against the
 * single-beam free base, and integrated torque-free trees: the system's
 * momenta and the symmetries of a symmetric pair. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "boomdyn.h"
#include "freebase_util.h"
#include "testutil.h"

static bd_model *compile(const bd_spec *s) {
  char err[256];
  bd_model *m = bd_model_compile(s, err, sizeof err);
  ck_assert_msg(m != NULL, "compile: %s", err);
  m->force_general = 1; /* a free B takes the general passes (tree.c); judge_case tries the others */
  return m;
}

/* R = rotation by angle q about the unit axis a (Rodrigues) */
static void rot(double *R, const double *a, double q) {
  double c = cos(q), s = sin(q), v = 1 - c;
  R[0] = c + a[0] * a[0] * v;        R[1] = a[0] * a[1] * v - a[2] * s; R[2] = a[0] * a[2] * v + a[1] * s;
  R[3] = a[1] * a[0] * v + a[2] * s; R[4] = c + a[1] * a[1] * v;        R[5] = a[1] * a[2] * v - a[0] * s;
  R[6] = a[2] * a[0] * v - a[1] * s; R[7] = a[2] * a[1] * v + a[0] * s; R[8] = c + a[2] * a[2] * v;
}

static const double B3[3] = {0, 0, 1};

static void identity(double *C) {
  memset(C, 0, 9 * sizeof(double));
  C[0] = C[4] = C[8] = 1;
}

/* B: a mass well above the booms' extruded material, an inertia with a product, a com off O */
static void rand_base(tu_rng *r, bd_tree *T, double booms_mass) {
  const double M = tu_range(r, 1, 50) * (booms_mass + 1);
  double a = tu_range(r, 0.1, 1), b = tu_range(r, 0.1, 1), c = tu_range(r, 0.1, 1);
  T->mass = M;
  memset(T->inertia, 0, sizeof T->inertia);
  T->inertia[0] = M * (b + c);
  T->inertia[4] = M * (a + c);
  T->inertia[8] = M * (a + b);
  T->inertia[1] = T->inertia[3] = tu_range(r, -0.1, 0.1) * M;
  for (int i = 0; i < 3; i++) {
    T->com[i] = tu_range(r, -1, 1);
    T->force[i] = tu_range(r, -5, 5);
    T->torque[i] = tu_range(r, -5, 5);
  }
  identity(T->C_NB0);
}

/* boom k's frame and exit: planar a turn about b3 and an exit in the plane */
static void rand_frame(tu_rng *r, bd_tree *T, int k) {
  double ax[3];
  if (T->planar) rot(T->C[k], B3, tu_range(r, -M_PI, M_PI));
  else {
    tu_unit(r, ax);
    rot(T->C[k], ax, tu_range(r, -M_PI, M_PI));
  }
  for (int i = 0; i < 3; i++) T->o[k][i] = T->planar && i == 2 ? 0 : tu_range(r, -1.5, 1.5);
}

static void rand_xb(tu_rng *r, const bd_tree *T, double *xb) {
  const int nb = bd_tree_nbase(T);
  for (int i = 0; i < nb; i++) xb[i] = tu_range(r, -1, 1);
  if (nb == 13) {
    double n = sqrt(xb[0] * xb[0] + xb[1] * xb[1] + xb[2] * xb[2] + xb[3] * xb[3]);
    for (int i = 0; i < 4; i++) xb[i] /= n;
  }
}

static double max_rel(const double *a, const double *b, int n, const double *a6, const double *b6) {
  double sc = 0, d = 0;
  for (int i = 0; i < n; i++) { sc = fmax(sc, fabs(b[i])); d = fmax(d, fabs(a[i] - b[i])); }
  if (a6)
    for (int i = 0; i < 6; i++) { sc = fmax(sc, fabs(b6[i])); d = fmax(d, fabs(a6[i] - b6[i])); }
  return d / sc;
}

/* worst relative difference over [planar fast, planar general, spatial] x [prescribed, free] */
static double worst[3][2];

static void judge_case(tu_rng *r, int K, int path, int isfree) {
  const int planar = path < 2;
  bd_tree T;
  memset(&T, 0, sizeof T);
  T.K = K;
  T.free = isfree;
  T.planar = planar;
  bd_spec s[BD_TREE_MAX];
  bd_model *m[BD_TREE_MAX];
  bd_instant in[BD_TREE_MAX];
  static const int ns[] = {1, 2, 3, 5, 8, 13, 20};
  double bm = 0, t = tu_range(r, 0, 1);
  int Nt = 0;
  int pick[7] = {0, 1, 2, 3, 4, 5, 6};
  for (int k = 0; k < K; k++) { /* every boom at a different n: drawn without replacement */
    int j = k + (int)(tu_uniform(r) * (7 - k)), tmp = pick[k];
    pick[k] = pick[j];
    pick[j] = tmp;
    int n = ns[pick[k]], moving = tu_uniform(r) < 0.5;
    fb_beam_spec(r, &s[k], planar ? BD_BEAM_PLANAR : BD_BEAM_SPATIAL, n, moving);
    m[k] = compile(&s[k]);
    m[k]->force_general = path != 0 || isfree; /* a free B takes the general passes (tree.c) */
    T.boom[k] = m[k];
    rand_frame(r, &T, k);
    /* every boom at its own n and d */
    if (moving) bd_instant_fill(m[k], t, n, tu_range(r, 0, m[k]->L), tu_range(r, 0, 0.5), tu_range(r, -0.2, 0.2), &in[k]);
    else bd_instant_fixed(m[k], t, &in[k]);
    bm += m[k]->rho * (n + 4) * m[k]->L + m[k]->tip_mass;
    Nt += in[k].N;
  }
  rand_base(r, &T, bm);
  char err[256];
  ck_assert_msg(bd_tree_check(&T, err, sizeof err) == 0, "%s", err);
  double *y = malloc((2 * Nt + 13) * sizeof(double)), *a1 = malloc(Nt * sizeof(double)),
         *a2 = malloc(Nt * sizeof(double));
  for (int i = 0; i < 2 * Nt; i++) y[i] = tu_range(r, -0.5, 0.5);
  rand_xb(r, &T, y + 2 * Nt);
  bd_instant i1[BD_TREE_MAX], i2[BD_TREE_MAX];
  if (!isfree) { /* B's motion given, as random */
    double w[3], v[3], al[3], a[3];
    for (int c = 0; c < 3; c++) {
      w[c] = planar && c < 2 ? 0 : tu_range(r, -1, 1);
      al[c] = planar && c < 2 ? 0 : tu_range(r, -1, 1);
      v[c] = planar && c == 2 ? 0 : tu_range(r, -1, 1);
      a[c] = planar && c == 2 ? 0 : tu_range(r, -1, 1);
    }
    for (int k = 0; k < K; k++) bd_tree_boom_instant(&T, k, w, v, al, a, &in[k]);
  }
  memcpy(i1, in, sizeof in);
  memcpy(i2, in, sizeof in);
  bd_tree_work *W = bd_tree_work_alloc(&T);
  bd_dense *dw[BD_TREE_MAX];
  for (int k = 0; k < K; k++) dw[k] = bd_dense_alloc(m[k]->nmax);
  double acc1[6] = {0}, acc2[6] = {0};
  ck_assert_int_eq(bd_tree_accel(&T, W, i1, y, a1, acc1), 0);
  ck_assert_int_eq(bd_dense_tree_accel(&T, dw, i2, y, a2, acc2), 0);
  double e = max_rel(a1, a2, Nt, isfree ? acc1 : NULL, acc2);
  worst[path][isfree] = fmax(worst[path][isfree], e);
  ck_assert_msg(e < 1e-10, "K = %d path %d free %d: order-n vs dense %.3g", K, path, isfree, e);
  free(y); free(a1); free(a2);
  bd_tree_work_free(W);
  for (int k = 0; k < K; k++) {
    bd_dense_free(dw[k]);
    bd_model_free(m[k]);
    bd_spec_free(&s[k]);
  }
}

START_TEST(test_tree_ordern_vs_dense) {
  tu_rng r = {.s = 2022};
  memset(worst, 0, sizeof worst);
  int cases = 0;
  for (int K = 1; K <= 4; K++)
    for (int path = 0; path < 3; path++)
      for (int isfree = 0; isfree < 2; isfree++)
        for (int rep = 0; rep < 5; rep++, cases++) judge_case(&r, K, path, isfree);
  printf("tree, order-n vs dense (long double), %d random trees (K = 1..4, every boom a different n, its own d and frame): "
         "prescribed B: planar 3x3 %.2e, planar general %.2e, spatial %.2e; free B (general passes): %.2e, %.2e, %.2e\n",
         cases, worst[0][0], worst[1][0], worst[2][0], worst[0][1], worst[1][1], worst[2][1]);
}
END_TEST

/* One boom at O along b1 is the single-beam free base (freebase.c): the same
 * accelerations and momenta at random states, fixed and extruding. */
START_TEST(test_tree_one_boom_is_free_base) {
  tu_rng r = {.s = 13};
  double worst_a = 0, worst_p = 0;
  for (int c = 0; c < 16; c++) {
    const int spatial = c % 2, moving = (c / 2) % 2, n = 1 + c;
    bd_spec s;
    fb_beam_spec(&r, &s, spatial ? BD_BEAM_SPATIAL : BD_BEAM_PLANAR, n, moving);
    bd_tree T;
    memset(&T, 0, sizeof T);
    rand_base(&r, &T, s.beam.rho * (n + 4) * s.beam.L + 1);
    bd_base_free_spec *f = &s.free_base;
    f->on = 1;
    f->mass = T.mass;
    memcpy(f->inertia, T.inertia, sizeof T.inertia);
    memcpy(f->com, T.com, sizeof T.com);
    memcpy(f->force, T.force, sizeof T.force);
    memcpy(f->torque, T.torque, sizeof T.torque);
    bd_model *m = compile(&s);
    T.K = 1;
    T.free = 1;
    T.planar = !spatial;
    T.boom[0] = m;
    identity(T.C[0]);
    memcpy(T.C_NB0, m->C_NB0, sizeof T.C_NB0);
    bd_instant in;
    if (moving) bd_instant_fill(m, 0.4, n, tu_range(&r, 0, m->L), tu_range(&r, 0, 0.5), tu_range(&r, -0.2, 0.2), &in);
    else bd_instant_fixed(m, 0.4, &in);
    const int N = in.N;
    double *y = malloc((2 * N + 13) * sizeof(double)), *a1 = malloc(N * sizeof(double)),
           *a2 = malloc(N * sizeof(double)), *work = malloc(18 * N * sizeof(double));
    for (int i = 0; i < 2 * N; i++) y[i] = tu_range(&r, -0.5, 0.5);
    rand_xb(&r, &T, y + 2 * N);
    const double *xb = y + 2 * N;
    bd_work *ws = bd_work_alloc(m->nmax);
    bd_tree_work *W = bd_tree_work_alloc(&T);
    bd_instant i1 = in, i2 = in;
    double acc1[6], acc2[6], xd1[13], xd2[13];
    bd_freebase_instant(m, xb, &i1);
    ck_assert_int_eq(bd_freebase_accel(m, ws, &i1, y, y + N, xb, a1, xd1, acc1), 0);
    ck_assert_int_eq(bd_tree_accel(&T, W, &i2, y, a2, acc2), 0);
    bd_tree_rates(&T, xb, acc2, xd2);
    double e = fmax(max_rel(a2, a1, N, acc2, acc1), tu_maxrel(xd2, xd1, m->nbase));
    worst_a = fmax(worst_a, e);
    ck_assert_msg(e < 1e-12, "case %d: tree of one vs free base %.3g", c, e);
    double p1[3], H1[3], g1[3], M1, p2[3], H2[3], g2[3], M2;
    bd_freebase_momentum(m, &i1, y, y + N, xb, work, p1, H1, g1, &M1);
    bd_tree_momentum(&T, &i2, y, work, p2, H2, g2, &M2);
    double v1[10] = {p1[0], p1[1], p1[2], H1[0], H1[1], H1[2], g1[0], g1[1], g1[2], M1};
    double v2[10] = {p2[0], p2[1], p2[2], H2[0], H2[1], H2[2], g2[0], g2[1], g2[2], M2};
    e = tu_maxrel(v2, v1, 10);
    worst_p = fmax(worst_p, e);
    ck_assert_msg(e < 1e-12, "case %d: tree momentum vs free base %.3g", c, e);
    free(y); free(a1); free(a2); free(work);
    bd_work_free(ws);
    bd_tree_work_free(W);
    bd_model_free(m);
    bd_spec_free(&s);
  }
  printf("tree of one boom vs the single-beam free base, 16 random states: accelerations %.2e, momenta %.2e\n",
         worst_a, worst_p);
}
END_TEST

/* ---- integrated, torque-free: classical RK4 at a fixed small step ---- */

typedef struct {
  bd_tree T;
  bd_tree_work *W;
  bd_instant in0[BD_TREE_MAX];
  int Nt, ny;
} tree_run;

/* ydot = [q', u' boom after boom, xb'] at time t (the booms' instants from their laws) */
static void tree_rhs(tree_run *R, double t, const double *y, double *yd) {
  bd_instant in[BD_TREE_MAX];
  double acc[6], *ud = yd + 2 * R->Nt; /* u' into scratch past the end, then placed */
  for (int k = 0; k < R->T.K; k++) {
    const bd_model *m = R->T.boom[k];
    if (m->deploying) bd_instant_at(m, t, R->in0[k].n, &in[k]);
    else in[k] = R->in0[k];
  }
  ck_assert_int_eq(bd_tree_accel(&R->T, R->W, in, y, ud + 13, acc), 0);
  for (int k = 0, off = 0; k < R->T.K; off += in[k].N, k++) {
    const int N = in[k].N;
    memcpy(yd + 2 * off, y + 2 * off + N, N * sizeof(double));
    memcpy(yd + 2 * off + N, ud + 13 + off, N * sizeof(double));
  }
  bd_tree_rates(&R->T, y + 2 * R->Nt, acc, yd + 2 * R->Nt);
}

static void rk4(tree_run *R, double *y, double t0, double t1, int steps) {
  const int n = R->ny, sz = n + 13 + R->Nt;
  double *k1 = malloc(sz * sizeof(double)), *k2 = malloc(sz * sizeof(double)), *k3 = malloc(sz * sizeof(double)),
         *k4 = malloc(sz * sizeof(double)), *yt = malloc(n * sizeof(double));
  const double h = (t1 - t0) / steps;
  for (int s = 0; s < steps; s++) {
    double t = t0 + s * h;
    tree_rhs(R, t, y, k1);
    for (int i = 0; i < n; i++) yt[i] = y[i] + 0.5 * h * k1[i];
    tree_rhs(R, t + 0.5 * h, yt, k2);
    for (int i = 0; i < n; i++) yt[i] = y[i] + 0.5 * h * k2[i];
    tree_rhs(R, t + 0.5 * h, yt, k3);
    for (int i = 0; i < n; i++) yt[i] = y[i] + h * k3[i];
    tree_rhs(R, t + h, yt, k4);
    for (int i = 0; i < n; i++) y[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  free(k1); free(k2); free(k3); free(k4); free(yt);
}

static void momenta(tree_run *R, double t, const double *y, double *p, double *H, double *rG) {
  bd_instant in[BD_TREE_MAX];
  double *work = malloc(18 * (R->Nt + 1) * sizeof(double));
  for (int k = 0; k < R->T.K; k++) {
    const bd_model *m = R->T.boom[k];
    if (m->deploying) bd_instant_at(m, t, R->in0[k].n, &in[k]);
    else in[k] = R->in0[k];
  }
  bd_tree_momentum(&R->T, in, y, work, p, H, rG, NULL);
  free(work);
}

/* K booms of one beam spec, turned about b3 (planar) or about random axes
 * (spatial), on a spinning B; fixed length (moving 0) or extruding within one link */
static void conserve_case(int K, int planar, int moving, int steps, double *dH, double *dp) {
  tu_rng r = {.s = 100 + K + 10 * planar + 100 * moving};
  bd_spec s;
  tree_run R;
  memset(&R, 0, sizeof R);
  fb_beam_spec(&r, &s, planar ? BD_BEAM_PLANAR : BD_BEAM_SPATIAL, 4, moving);
  s.beam.EI = 200;
  s.beam.damping = 0.1;
  s.beam.L = 1;
  s.beam.rho = 0.5;
  s.beam.tip_mass = 0.2;
  bd_model *m = compile(&s);
  m->force_general = 1; /* a free B takes the general passes (tree.c) */
  R.T.K = K;
  R.T.free = 1;
  R.T.planar = planar;
  double bm = 0;
  for (int k = 0; k < K; k++) {
    R.T.boom[k] = m;
    rand_frame(&r, &R.T, k);
    if (moving) bd_instant_at(m, 0.0, 4, &R.in0[k]);
    else bd_instant_fixed(m, 0.0, &R.in0[k]);
    R.Nt += R.in0[k].N;
    bm += m->rho * 8 + m->tip_mass;
  }
  rand_base(&r, &R.T, bm);
  for (int i = 0; i < 3; i++) R.T.force[i] = R.T.torque[i] = 0;
  char err[256];
  ck_assert_msg(bd_tree_check(&R.T, err, sizeof err) == 0, "%s", err);
  R.W = bd_tree_work_alloc(&R.T);
  R.ny = 2 * R.Nt + bd_tree_nbase(&R.T);
  double *y = malloc(R.ny * sizeof(double));
  for (int i = 0; i < 2 * R.Nt; i++) y[i] = tu_range(&r, -0.3, 0.3);
  rand_xb(&r, &R.T, y + 2 * R.Nt);
  if (planar) y[2 * R.Nt + 3] = 2.0; /* spinning */
  else y[2 * R.Nt + 9] = 2.0;
  double p0[3], H0[3], g0[3], p1[3], H1[3], g1[3];
  const double t1 = moving ? 2.0 : 3.0; /* the extrusion: d from 0 to 0.6 L, no link event */
  momenta(&R, 0, y, p0, H0, g0);
  rk4(&R, y, 0, t1, steps);
  momenta(&R, t1, y, p1, H1, g1);
  *dH = tu_maxrel(H1, H0, 3);
  *dp = tu_maxrel(p1, p0, 3);
  free(y);
  bd_tree_work_free(R.W);
  bd_model_free(m);
  bd_spec_free(&s);
}

/* The drift is the integrator's: it falls as h^4 (x16 a halving) to round-off. */
START_TEST(test_tree_conserves_momenta) {
  static const struct { int K, planar, moving; } c[] = {{2, 1, 0}, {4, 1, 0}, {2, 0, 0}, {4, 0, 0}, {2, 1, 1}, {4, 0, 1}};
  for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
    double dH[2], dp[2];
    const int steps = c[i].moving && !c[i].planar ? 24000 : 12000;
    for (int j = 0; j < 2; j++) conserve_case(c[i].K, c[i].planar, c[i].moving, steps << j, &dH[j], &dp[j]);
    const double T1 = c[i].moving ? 2.0 : 3.0;
    printf("tree, torque-free, %.0f s, RK4 h = %.2e / %.2e s: K = %d %s %s: H about the mass centre %.2e / %.2e, "
           "p %.2e / %.2e (relative drift)\n", T1, T1 / steps, T1 / (2 * steps), c[i].K,
           c[i].planar ? "planar" : "spatial", c[i].moving ? "extruding" : "fixed length", dH[0], dH[1], dp[0], dp[1]);
    ck_assert_msg(dH[1] < 1e-9 && dp[1] < 1e-9, "K = %d planar %d moving %d: drift H %.3g p %.3g", c[i].K,
                  c[i].planar, c[i].moving, dH[1], dp[1]);
    ck_assert_msg((dH[0] > 8 * dH[1] || dH[1] < 1e-13) && (dp[0] > 8 * dp[1] || dp[1] < 1e-13),
                  "K = %d planar %d moving %d: the drift does not fall as h^4 (H %.3g -> %.3g, p %.3g -> %.3g)",
                  c[i].K, c[i].planar, c[i].moving, dH[0], dH[1], dp[0], dp[1]);
  }
}
END_TEST

/* A symmetric pair of identical booms on a symmetric B (com at O, no
 * product of inertia).  Mirror: booms along +-b2 at +-o b2, states mirrored
 * about b1 (q, u -> -q, -u), B not spinning, moving along b1: B's y, angle
 * and the system's mass centre's y stay 0.  Point: booms along +-b1 at
 * +-o b1 with equal states, B spinning: the pair is symmetric under the half
 * turn about O, so O stays at the mass centre, which stays put. */
static void symmetric_case(int mirror, double *dev, double *scale) {
  tu_rng r = {.s = 77 + mirror};
  bd_spec s;
  tree_run R;
  memset(&R, 0, sizeof R);
  fb_beam_spec(&r, &s, BD_BEAM_PLANAR, 5, 0);
  s.beam.EI = 100;
  s.beam.damping = 0.05;
  s.beam.L = 1;
  s.beam.rho = 0.5;
  s.beam.tip_mass = 0.3;
  s.anchor_d = 0.3;
  bd_model *m = compile(&s);
  R.T.K = 2;
  R.T.free = 1;
  R.T.planar = 1;
  R.T.mass = 40;
  R.T.inertia[0] = 20;
  R.T.inertia[4] = 30;
  R.T.inertia[8] = 40;
  identity(R.T.C_NB0);
  for (int k = 0; k < 2; k++) {
    const double sg = k ? -1 : 1;
    R.T.boom[k] = m;
    rot(R.T.C[k], B3, mirror ? sg * M_PI / 2 : (k ? M_PI : 0));
    R.T.o[k][mirror ? 1 : 0] = sg * 0.8;
    bd_instant_fixed(m, 0.0, &R.in0[k]);
    R.Nt += R.in0[k].N;
  }
  R.W = bd_tree_work_alloc(&R.T);
  R.ny = 2 * R.Nt + 6;
  const int N = R.in0[0].N;
  double *y = calloc(R.ny, sizeof(double)), *xb = y + 2 * R.Nt;
  for (int i = 0; i < 2 * N; i++) {
    y[i] = tu_range(&r, -0.4, 0.4);
    y[2 * N + i] = mirror ? -y[i] : y[i];
  }
  if (mirror) xb[4] = 0.3; /* moving along b1 */
  else xb[3] = 1.5;        /* spinning */
  double p[3], H[3], g0[3], g1[3];
  momenta(&R, 0, y, p, H, g0);
  if (!mirror) { /* a point-symmetric pair has no momentum: the mass centre stays put */
    ck_assert(fabs(p[0]) < 1e-13 && fabs(p[1]) < 1e-13);
  }
  rk4(&R, y, 0, 4.0, 4000);
  momenta(&R, 4.0, y, p, H, g1);
  if (mirror) *dev = fmax(fmax(fabs(xb[2]), fabs(g1[1])), fabs(xb[0])); /* y of O and of G, B's angle */
  else *dev = fmax(fmax(fabs(xb[1] - g1[0]), fabs(xb[2] - g1[1])), fmax(fabs(g1[0] - g0[0]), fabs(g1[1] - g0[1])));
  *scale = mirror ? fabs(xb[1]) : 1.5 * 4.0;
  free(y);
  bd_tree_work_free(R.W);
  bd_model_free(m);
  bd_spec_free(&s);
}

START_TEST(test_tree_symmetric_pair) {
  double dev, sc;
  symmetric_case(1, &dev, &sc);
  printf("tree, mirror-symmetric pair, 4 s: B's y, angle and the mass centre's y %.2e (B moved %.2f m along b1)\n", dev, sc);
  ck_assert_msg(dev < 1e-12, "mirror pair off the axis by %.3g", dev);
  symmetric_case(0, &dev, &sc);
  printf("tree, point-symmetric spinning pair, 4 s: O off the mass centre, the mass centre moved %.2e m\n", dev);
  ck_assert_msg(dev < 1e-12, "point pair: O off the mass centre by %.3g", dev);
}
END_TEST

/* what a tree cannot be is refused, each for its reason */
START_TEST(test_tree_check_refuses) {
  tu_rng r = {.s = 5};
  bd_spec sp, ss;
  fb_beam_spec(&r, &sp, BD_BEAM_PLANAR, 3, 1);
  fb_beam_spec(&r, &ss, BD_BEAM_SPATIAL, 3, 0);
  bd_model *mp = compile(&sp), *ms = compile(&ss);
  bd_tree T;
  memset(&T, 0, sizeof T);
  T.K = 1;
  T.free = 1;
  T.planar = 1;
  T.boom[0] = mp;
  identity(T.C[0]);
  rand_base(&r, &T, 10);
  char err[256];
  ck_assert_int_eq(bd_tree_check(&T, err, sizeof err), 0);
  static const char *want[] = {"booms", "not a rotation", "not in B's plane", "not in B's plane", "general passes",
                               "exceed the material", "positive definite"};
  for (int c = 0; c < 7; c++) {
    bd_tree U = T;
    switch (c) {
    case 0: U.K = 0; break;
    case 1: U.C[0][0] = 2; break;
    case 2: U.o[0][2] = 0.1; break;
    case 3: rot(U.C[0], (double[3]){1, 0, 0}, 0.2); break;
    case 4: U.planar = 0; mp->force_general = 0; break; /* the planar passes on a free B */
    case 5: U.mass = 0.5 * mp->rho * 3 * mp->L; break; /* it extrudes 3 links */
    case 6: U.inertia[1] = 0; break;
    }
    err[0] = 0;
    ck_assert_int_eq(bd_tree_check(&U, err, sizeof err), -1);
    ck_assert_msg(strstr(err, want[c]) != NULL, "case %d: %s", c, err);
    mp->force_general = 1;
  }
  T.planar = 0; /* a spatial beam on a spatial B is fine, a planar one with the general passes too */
  T.boom[0] = ms;
  ck_assert_int_eq(bd_tree_check(&T, err, sizeof err), 0);
  T.boom[0] = mp;
  ck_assert_int_eq(bd_tree_check(&T, err, sizeof err), 0);
  mp->force_general = 0; /* the planar passes on a free B: refused */
  ck_assert_int_eq(bd_tree_check(&T, err, sizeof err), -1);
  ck_assert_msg(strstr(err, "general passes") != NULL, "%s", err);
  T.free = 0; /* on a prescribed B they are fine */
  ck_assert_int_eq(bd_tree_check(&T, err, sizeof err), 0);
  bd_model_free(mp);
  bd_model_free(ms);
  bd_spec_free(&sp);
  bd_spec_free(&ss);
}
END_TEST

int main(void) {
  Suite *s = suite_create("tree");
  TCase *tc = tcase_create("core");
  tcase_set_timeout(tc, 300);
  tcase_add_test(tc, test_tree_ordern_vs_dense);
  tcase_add_test(tc, test_tree_one_boom_is_free_base);
  tcase_add_test(tc, test_tree_conserves_momenta);
  tcase_add_test(tc, test_tree_symmetric_pair);
  tcase_add_test(tc, test_tree_check_refuses);
  suite_add_tcase(s, tc);
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  int nf = srunner_ntests_failed(sr);
  srunner_free(sr);
  return nf ? 1 : 0;
}
