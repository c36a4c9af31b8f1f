/* The dense reference formulation against the order-n code (random general
 * chains, planar and spatial beams) and against hand-derived closed forms. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "boomdyn.h"
#include "testutil.h"
#include "judge_quad.h"

#define TWO_PI 6.283185307179586476925286766559
#define TOL_ORDERN 1e-10
#define TOL_CLOSED 1e-12

/* ---------------------------------------------------------------- helpers --- */

/* Random rotation matrix (Rodrigues about a random axis, random angle). */
static void rand_rotation(tu_rng *r, double R[9]) {
  double a[3], q = tu_range(r, -3.14159, 3.14159);
  tu_unit(r, a);
  double c = cos(q), s = sin(q), v = 1.0 - c;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) R[3 * i + j] = v * a[i] * a[j] + (i == j ? c : 0.0);
  R[1] -= s * a[2]; R[2] += s * a[1];
  R[3] += s * a[2]; R[5] -= s * a[0];
  R[6] -= s * a[1]; R[7] += s * a[0];
}

/* Physical central inertia of mass m: R diag(s2+s3, s1+s3, s1+s2) R^T. */
static void rand_inertia(tu_rng *r, double m, double I[9]) {
  double s[3], R[9], P[3];
  for (int i = 0; i < 3; i++) s[i] = m * tu_range(r, 0.02, 0.5);
  P[0] = s[1] + s[2]; P[1] = s[0] + s[2]; P[2] = s[0] + s[1];
  rand_rotation(r, R);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double t = 0;
      for (int c = 0; c < 3; c++) t += R[3 * i + c] * P[c] * R[3 * j + c];
      I[3 * i + j] = t;
    }
}

/* Hinge axes: one random unit axis; a multi-DOF hinge gets a skewed gimbal
 * (the columns of a random rotation, each tilted by at most ~0.17 rad), so that
 * gimbal lock (near a middle angle of pi/2) stays outside |q| <= 1: random
 * independent axes put it anywhere and make the chain singular. */
static void rand_hinge_axes(tu_rng *r, int ndof, double ax[][3]) {
  if (ndof == 1) { tu_unit(r, ax[0]); return; }
  double G[9];
  rand_rotation(r, G);
  for (int h = 0; h < ndof; h++) {
    double n = 0;
    for (int c = 0; c < 3; c++) {
      ax[h][c] = G[3 * c + h] + tu_range(r, -0.1, 0.1);
      n += ax[h][c] * ax[h][c];
    }
    for (int c = 0; c < 3; c++) ax[h][c] /= sqrt(n);
  }
}

static void rand_vec(tu_rng *r, double v[3], double a) {
  for (int i = 0; i < 3; i++) v[i] = tu_range(r, -a, a);
}

/* 1-norm condition number of the SPD matrix M (N x N): ||M||_1 ||M^-1||_1,
 * the inverse from a Cholesky factorisation.  O(N^3), test use only. */
static double cond1(const double *M, int N) {
  size_t nn = (size_t)N * N;
  double *L = malloc(nn * sizeof(double)), *x = malloc((size_t)N * sizeof(double));
  ck_assert_ptr_nonnull(L);
  ck_assert_ptr_nonnull(x);
  memcpy(L, M, nn * sizeof(double));
  double nM = 0, nI = 0;
  for (int j = 0; j < N; j++) {
    double cs = 0;
    for (int i = 0; i < N; i++) cs += fabs(M[(size_t)i * N + j]);
    if (cs > nM) nM = cs;
  }
  for (int j = 0; j < N; j++) {
    double sj = L[(size_t)j * N + j];
    for (int c = 0; c < j; c++) sj -= L[(size_t)j * N + c] * L[(size_t)j * N + c];
    ck_assert(sj > 0);
    sj = sqrt(sj);
    L[(size_t)j * N + j] = sj;
    for (int i = j + 1; i < N; i++) {
      double t = L[(size_t)i * N + j];
      for (int c = 0; c < j; c++) t -= L[(size_t)i * N + c] * L[(size_t)j * N + c];
      L[(size_t)i * N + j] = t / sj;
    }
  }
  for (int col = 0; col < N; col++) {
    for (int i = 0; i < N; i++) {
      double t = (i == col);
      for (int c = 0; c < i; c++) t -= L[(size_t)i * N + c] * x[c];
      x[i] = t / L[(size_t)i * N + i];
    }
    for (int i = N - 1; i >= 0; i--) {
      double t = x[i];
      for (int r = i + 1; r < N; r++) t -= L[(size_t)r * N + i] * x[r];
      x[i] = t / L[(size_t)i * N + i];
    }
    double cs = 0;
    for (int i = 0; i < N; i++) cs += fabs(x[i]);
    if (cs > nI) nI = cs;
  }
  free(L);
  free(x);
  return nM * nI;
}

/* What a group of comparisons found. */
typedef struct {
  int cases;
  double rel, eta, kappa; /* worst order-n rel error, backward error, kappa */
  double reld;       /* worst rel diff of the long-double dense code */
} cmp_stats;

/* Both formulations at (in, q, u), judged in quadruple precision.
 * Forward: rel = max|ordern - judge| / max|judge| <= TOL_ORDERN (1e-10), and
 *   the library's long-double dense code (`--method dense`) likewise.  kappa =
 *   cond_1(M) is reported: it reaches 1e8..1e12 for 100-link beams, which is
 *   why a double (or even long double) dense code cannot be the judge.
 * Backward (conditioning-free): the order-n u' satisfies the dense system,
 *   eta = |M u' - rhs|_inf / (|M|_inf |u'|_inf + |rhs|_inf) <= TOL_BACKWARD. */
#define TOL_BACKWARD 1e-13
static void compare(const bd_model *m, const bd_instant *in, const double *q, const double *u,
                    cmp_stats *st, const char *what, double tol) {
  int N = in->N;
  size_t nn = (size_t)N * N;
  bd_work *ws = bd_work_alloc(m->nmax);
  bd_dense *dw = bd_dense_alloc(m->nmax);
  ck_assert_ptr_nonnull(ws);
  ck_assert_ptr_nonnull(dw);
  double *a = calloc((size_t)N, sizeof(double)), *b = calloc((size_t)N, sizeof(double));
  double *M = malloc(nn * sizeof(double)), *rhs = malloc((size_t)N * sizeof(double));
  double *c = calloc((size_t)N, sizeof(double));
  bd_denseq *jq = bd_denseq_alloc(m->nmax);
  ck_assert_ptr_nonnull(jq);
  ck_assert_int_eq(bd_ordern_accel(m, ws, in, q, u, NULL, a), 0);
  ck_assert_int_eq(bd_denseq_accel(m, jq, in, q, u, b), 0);
  ck_assert_int_eq(bd_dense_accel(m, dw, in, q, u, c), 0);
  ck_assert_int_eq(bd_dense_system(m, dw, in, q, u, M, rhs), 0);
  for (int i = 0; i < N; i++) {
    ck_assert(isfinite(a[i]));
    ck_assert(isfinite(b[i]));
  }
  double rel = tu_maxrel(a, b, N), kappa = cond1(M, N);
  double rn = 0, Mn = 0, an = 0, bn = 0;
  for (int i = 0; i < N; i++) {
    double t = -rhs[i], rs = 0;
    for (int j = 0; j < N; j++) {
      t += M[(size_t)i * N + j] * a[j];
      rs += fabs(M[(size_t)i * N + j]);
    }
    if (fabs(t) > rn) rn = fabs(t);
    if (rs > Mn) Mn = rs;
    if (fabs(a[i]) > an) an = fabs(a[i]);
    if (fabs(rhs[i]) > bn) bn = fabs(rhs[i]);
  }
  double eta = rn / (Mn * an + bn > 0 ? Mn * an + bn : 1);
  double reld = tu_maxrel(c, b, N);
  ck_assert_msg(rel <= tol, "%s (N = %d): order-n rel diff %.3g > tol %.3g (kappa %.3g)", what, N, rel,
                tol, kappa);
  ck_assert_msg(reld <= tol, "%s (N = %d): long-double dense rel diff %.3g > tol %.3g (kappa %.3g)",
                what, N, reld, tol, kappa);
  if (reld > st->reld) st->reld = reld;
  ck_assert_msg(eta <= TOL_BACKWARD, "%s (N = %d): backward error %.3g of order-n in dense system",
                what, N, eta);
  st->cases++;
  if (rel > st->rel) st->rel = rel;
  if (eta > st->eta) st->eta = eta;
  if (kappa > st->kappa) st->kappa = kappa;
  free(a); free(b); free(c); free(M); free(rhs);
  bd_denseq_free(jq);
  bd_dense_free(dw);
  bd_work_free(ws);
}

static void report(const char *label, const cmp_stats *st) {
  printf("%-28s %4d cases: order-n max rel err %.2e, dense(long double) %.2e, "
         "backward err %.2e, max kappa %.2e\n",
         label, st->cases, st->rel, st->reld, st->eta, st->kappa);
}

/* Random base motion; returns a time t inside the interesting range. */
static double rand_base(tu_rng *r, bd_spec *s, int *gravity_ok) {
  int kind = (int)(tu_uniform(r) * 4); /* none, constant, spinup, eq26 */
  double t = tu_range(r, 0, 10);
  *gravity_ok = 1;
  switch (kind) {
  case 0: s->rot.kind = BD_ROT_NONE; break;
  case 1:
    s->rot.kind = BD_ROT_CONSTANT;
    rand_vec(r, s->rot.omega, 1.5);
    break;
  case 2:
    s->rot.kind = BD_ROT_SPINUP;
    tu_unit(r, s->rot.omega);
    s->rot.omega0 = tu_range(r, -1, 1);
    s->rot.omega1 = tu_range(r, -2, 2);
    s->rot.t0 = tu_range(r, 0, 2);
    s->rot.t1 = s->rot.t0 + tu_range(r, 0.5, 5);
    t = tu_range(r, s->rot.t0, s->rot.t1); /* inside the ramp: alpha_B != 0 */
    break;
  default:
    s->rot.kind = BD_ROT_EQ26;
    tu_unit(r, s->rot.omega);
    rand_vec(r, s->rot.bias, 0.5);
    s->rot.omega1 = tu_range(r, -2, 2);
    s->rot.t1 = tu_range(r, 1, 20);
    t = tu_range(r, 0, s->rot.t1);
    *gravity_ok = 0; /* w_B changes direction: no closed-form attitude */
    break;
  }
  if (tu_uniform(r) < 0.6) {
    s->trans.kind = BD_TRANS_SINE;
    tu_unit(r, s->trans.direction);
    s->trans.amplitude = tu_range(r, 0.01, 0.5);
    s->trans.frequency = tu_range(r, 0.1, 2);
    s->trans.phase = tu_range(r, -3, 3);
  }
  return t;
}

/* ------------------------------------------------------- 1. general chains --- */

static void random_chain_case(tu_rng *r, int c, cmp_stats *st) {
  bd_spec s;
  bd_spec_init(&s);
  s.kind = BD_CHAIN;
  s.nbody = 1 + (int)(tu_uniform(r) * 50);
  s.body = calloc((size_t)s.nbody, sizeof *s.body);
  ck_assert_ptr_nonnull(s.body);
  int prev_massless = 0;
  for (int b = 0; b < s.nbody; b++) {
    bd_body_spec *B = &s.body[b];
    /* Massless only with a massive outboard neighbour (the tip is massive), and
     * with at most 5 hinge DOF between the two: two ball joints around a massless
     * body let it spin about the line through them, a singular mass matrix. */
    int massless = b > 0 && !prev_massless && s.body[b - 1].ndof < 3 && tu_uniform(r) < 0.25;
    prev_massless = massless;
    if (!massless) {
      B->mass = tu_range(r, 0.2, 3);
      rand_inertia(r, B->mass, B->inertia);
    }
    rand_vec(r, B->r1, 1);
    rand_vec(r, B->r2, 1);
    rand_rotation(r, B->C0);
    B->ndof = 1 + (int)(tu_uniform(r) * 3);
    if (massless && B->ndof + s.body[b - 1].ndof > 5) B->ndof = 5 - s.body[b - 1].ndof;
    rand_hinge_axes(r, B->ndof, B->axis);
    for (int h = 0; h < B->ndof; h++) {
      B->stiffness[h] = tu_uniform(r) < 0.3 ? 0.0 : tu_range(r, 0, 20);
      B->damping[h] = tu_range(r, 0, 2);
      B->rest[h] = tu_range(r, -0.5, 0.5);
    }
    rand_vec(r, B->force, 2);
    rand_vec(r, B->torque, 2);
  }
  int gravity_ok;
  double t = rand_base(r, &s, &gravity_ok);
  if (gravity_ok && tu_uniform(r) < 0.7) rand_vec(r, s.gravity, 10);
  rand_rotation(r, s.C_NB0);
  tu_unit(r, s.anchor_dir);
  s.anchor_d = tu_range(r, 0.1, 2);

  char err[256];
  bd_model *m = bd_model_compile(&s, err, sizeof err);
  ck_assert_msg(m != NULL, "compile: %s", err);
  bd_instant in;
  bd_instant_fixed(m, t, &in);
  int N = in.N;
  double *q = malloc((size_t)N * sizeof(double)), *u = malloc((size_t)N * sizeof(double));
  for (int k = 0; k < N; k++) {
    q[k] = tu_range(r, -1, 1);
    u[k] = tu_range(r, -1, 1);
  }
  char what[64];
  snprintf(what, sizeof what, "chain case %d", c);
  compare(m, &in, q, u, st, what, TOL_ORDERN);
  free(q);
  free(u);
  bd_model_free(m);
  bd_spec_free(&s);
}

START_TEST(test_random_chains) {
  tu_rng r = {12345};
  cmp_stats st = {0};
  for (int c = 0; c < 200; c++) random_chain_case(&r, c, &st);
  report("random chains", &st);
}
END_TEST

/* Also the anchor's own motion d(t): bd_instant_fill with d', d'' nonzero. */
START_TEST(test_random_chains_moving_anchor) {
  tu_rng r = {777};
  cmp_stats st = {0};
  for (int c = 0; c < 50; c++) {
    bd_spec s;
    bd_spec_init(&s);
    s.nbody = 1 + (int)(tu_uniform(&r) * 20);
    s.body = calloc((size_t)s.nbody, sizeof *s.body);
    for (int b = 0; b < s.nbody; b++) {
      bd_body_spec *B = &s.body[b];
      B->mass = tu_range(&r, 0.2, 3);
      rand_inertia(&r, B->mass, B->inertia);
      rand_vec(&r, B->r1, 1);
      rand_vec(&r, B->r2, 1);
      rand_rotation(&r, B->C0);
      B->ndof = 1 + (int)(tu_uniform(&r) * 3);
      rand_hinge_axes(&r, B->ndof, B->axis);
      for (int h = 0; h < B->ndof; h++) {
        B->stiffness[h] = tu_range(&r, 0, 20);
        B->damping[h] = tu_range(&r, 0, 2);
      }
    }
    int gravity_ok;
    double t = rand_base(&r, &s, &gravity_ok);
    if (gravity_ok) rand_vec(&r, s.gravity, 10);
    tu_unit(&r, s.anchor_dir);
    char err[256];
    bd_model *m = bd_model_compile(&s, err, sizeof err);
    ck_assert_msg(m != NULL, "compile: %s", err);
    bd_instant in;
    bd_instant_fill(m, t, 0, tu_range(&r, 0, 2), tu_range(&r, -1, 1), tu_range(&r, -1, 1), &in);
    double *q = malloc((size_t)in.N * sizeof(double)), *u = malloc((size_t)in.N * sizeof(double));
    for (int k = 0; k < in.N; k++) { q[k] = tu_range(&r, -1, 1); u[k] = tu_range(&r, -1, 1); }
    char what[64];
    snprintf(what, sizeof what, "moving-anchor case %d", c);
    compare(m, &in, q, u, &st, what, TOL_ORDERN);
    free(q); free(u);
    bd_model_free(m);
    bd_spec_free(&s);
  }
  report("random chains, moving anchor", &st);
}
END_TEST

/* ------------------------------------------------------------------ 2. beams --- */

static const int beam_n[] = {1, 2, 5, 20, 50, 100};

/* One beam at a random state; moving: the anchor runs (d', d'' != 0, extrusion). */
static void beam_case(tu_rng *r, bd_kind kind, int n, int base, double qamp, int moving,
                      cmp_stats *st) {
  bd_spec s;
  bd_spec_init(&s);
  s.kind = kind;
  s.beam.links = n;
  s.beam.L = tu_range(r, 0.5, 5);
  s.beam.rho = tu_range(r, 0.1, 2);
  s.beam.EI = tu_range(r, 0, 1e4);
  s.beam.damping = tu_range(r, 0, 5);
  if (tu_uniform(r) < 0.5) {
    s.beam.tip_mass = tu_range(r, 0, 5);
    for (int i = 0; i < 3; i++) s.beam.tip_inertia[i] = tu_range(r, 0, 2);
  }
  s.anchor_d = tu_range(r, 0, s.beam.L);
  /* either mass model; a moving anchor is a deployment, with either root
   * segment (the smooth root's springs at joints n and n - 1 depend on d) */
  s.beam.mass_distributed = tu_uniform(r) < 0.7;
  if (moving) {
    s.beam.root_paper = tu_uniform(r) < 0.3;
    s.deploy.law = BD_DEPLOY_CONSTANT;
    s.deploy.speed = 0.3;
    s.deploy.start_length = n * s.beam.L;
    s.deploy.final_length = (n + 3) * s.beam.L;
    s.run.t_end = 1;
  }
  double t = tu_range(r, 0, 10);
  switch (base) {
  case 0: /* spinning, gravity */
    s.rot.kind = BD_ROT_CONSTANT;
    rand_vec(r, s.rot.omega, 0.5);
    s.rot.omega[2] = tu_range(r, -2, 2);
    rand_vec(r, s.gravity, 10);
    break;
  case 1: /* spin-up, inside the ramp */
    s.rot.kind = BD_ROT_SPINUP;
    tu_unit(r, s.rot.omega);
    s.rot.omega0 = 0;
    s.rot.omega1 = tu_range(r, -1, 1);
    s.rot.t0 = 0;
    s.rot.t1 = tu_range(r, 1, 20);
    t = tu_range(r, 0, s.rot.t1);
    break;
  case 2: /* translating, non-rotating, gravity */
    s.trans.kind = BD_TRANS_SINE;
    tu_unit(r, s.trans.direction);
    s.trans.amplitude = tu_range(r, 0.01, 0.2);
    s.trans.frequency = tu_range(r, 0.5, 2);
    s.trans.phase = tu_range(r, -3, 3);
    rand_vec(r, s.gravity, 10);
    break;
  default: /* Eq. 26 spin-up with bias, translating */
    s.rot.kind = BD_ROT_EQ26;
    s.rot.bias[0] = 0.001;
    s.rot.omega1 = tu_range(r, -1, 1);
    s.rot.t1 = 600;
    t = tu_range(r, 0, 600);
    s.trans.kind = BD_TRANS_SINE;
    s.trans.direction[1] = 1;
    s.trans.amplitude = 0.05;
    s.trans.frequency = 1;
    break;
  }
  char err[256];
  bd_model *m = bd_model_compile(&s, err, sizeof err);
  ck_assert_msg(m != NULL, "compile: %s", err);
  bd_instant in;
  if (moving)
    bd_instant_fill(m, t, n, s.anchor_d, tu_range(r, -0.5, 0.5), tu_range(r, -0.2, 0.2), &in);
  else
    bd_instant_fixed(m, t, &in);
  ck_assert_int_eq(in.N, n * (kind == BD_BEAM_SPATIAL ? 2 : 1));
  double *q = malloc((size_t)in.N * sizeof(double)), *u = malloc((size_t)in.N * sizeof(double));
  for (int k = 0; k < in.N; k++) {
    q[k] = tu_range(r, -qamp, qamp);
    u[k] = tu_range(r, -1, 1);
  }
  char what[128];
  snprintf(what, sizeof what, "%s beam n = %d base %d qamp %g moving %d (%s mass, %s root)",
           kind == BD_BEAM_SPATIAL ? "spatial" : "planar", n, base, qamp, moving,
           s.beam.mass_distributed ? "distributed" : "lumped", m->smooth ? "smooth" : "paper");
  /* Joint angles up to 1 rad on a 100-link spatial beam make a crumpled coil
   * with cond(M) ~ 1e12: the strictest case, still held to TOL_ORDERN. */
  compare(m, &in, q, u, st, what, TOL_ORDERN);
  free(q);
  free(u);
  bd_model_free(m);
  bd_spec_free(&s);
}

static void beams(bd_kind kind, const char *label, unsigned seed) {
  tu_rng r = {seed};
  for (size_t i = 0; i < sizeof beam_n / sizeof beam_n[0]; i++) {
    cmp_stats st = {0};
    char what[64];
    for (int base = 0; base < 4; base++)
      for (int rep = 0; rep < 3; rep++)
        beam_case(&r, kind, beam_n[i], base, rep == 0 ? 0.1 : rep == 1 ? 0.5 : 1.0, rep == 2, &st);
    snprintf(what, sizeof what, "%s beam n = %d", label, beam_n[i]);
    report(what, &st);
  }
}

START_TEST(test_planar_beams) { beams(BD_BEAM_PLANAR, "planar", 2024); }
END_TEST

START_TEST(test_spatial_beams) { beams(BD_BEAM_SPATIAL, "spatial", 4048); }
END_TEST

/* ------------------------------------------------------ 3. closed forms --- */

/* One-link pendulum: point mass m at the outer end of a massless link of
 * length L, hinged about b3 at A = d b1 (r1 = 0, r2 = -L b1), spring k and
 * damper c.  Mass centre in B: p = d b1 + L (cos q, sin q, 0); tangent
 * t = (-sin q, cos q, 0), partial velocity L t.
 *
 * (a) B spins at W(t) about b3, O fixed, no gravity.  With w = W b3:
 *     p_rel'' . t = L q'',  (2 w x p_rel') . t = 0 (radial),
 *     (w x (w x p)) . t = -W^2 p . t = W^2 d sin q,
 *     (W' b3 x p) . t = W' (L + d cos q), so Kane's equation
 *     m L (L q'' + W^2 d sin q + W' (L + d cos q)) = -k q - c q'.
 * With the anchor moving too, d(t) along b1, p_rel' = d' b1 + L q' t adds
 *     (d'' b1) . t = -d'' sin q and (2 W b3 x d' b1) . t = 2 W d' cos q
 *     (2 W b3 x L q' t is radial: Coriolis needs the moving anchor to show).
 * (b) B does not rotate, O accelerates at a_O, gravity g:
 *     m L (L q'' + a_O . t) = m L g . t - k q - c q'. */
static void pendulum_spec(bd_spec *s, double mass, double L, double d, double k, double c) {
  bd_spec_init(s);
  s->kind = BD_CHAIN;
  s->nbody = 1;
  s->body = calloc(1, sizeof *s->body);
  ck_assert_ptr_nonnull(s->body);
  bd_body_spec *B = &s->body[0];
  B->mass = mass;
  B->r2[0] = -L;
  B->C0[0] = B->C0[4] = B->C0[8] = 1;
  B->ndof = 1;
  B->axis[0][2] = 1;
  B->stiffness[0] = k;
  B->damping[0] = c;
  s->anchor_dir[0] = 1;
  s->anchor_d = d;
}

static bd_model *compile_free(bd_spec *s) {
  char err[256];
  bd_model *m = bd_model_compile(s, err, sizeof err);
  ck_assert_msg(m != NULL, "compile: %s", err);
  bd_spec_free(s);
  return m;
}

static void check_both(const bd_model *m, const bd_instant *in, double q, double u,
                       double expect) {
  bd_work *ws = bd_work_alloc(m->nmax);
  bd_dense *dw = bd_dense_alloc(m->nmax);
  double a = NAN, b = NAN;
  ck_assert_int_eq(bd_ordern_accel(m, ws, in, &q, &u, NULL, &a), 0);
  ck_assert_int_eq(bd_dense_accel(m, dw, in, &q, &u, &b), 0);
  double sc = fabs(expect) > 1 ? fabs(expect) : 1;
  ck_assert_msg(fabs(b - expect) <= TOL_CLOSED * sc, "dense %.17g, closed form %.17g (q %g u %g)", b,
                expect, q, u);
  ck_assert_msg(fabs(a - expect) <= TOL_CLOSED * sc, "order-n %.17g, closed form %.17g (q %g u %g)",
                a, expect, q, u);
  bd_dense_free(dw);
  bd_work_free(ws);
}

static const double pend_q[] = {0.0, 0.3, -1.2, 2.5, 3.0, -2.9};
static const double pend_u[] = {0.0, -0.7, 1.5, 0.2, -2.0, 0.9};

START_TEST(test_pendulum_spinning) {
  const double mass = 2.5, L = 1.3, d = 0.7, k = 4.0, c = 0.3, W = 1.7;
  bd_spec s;
  pendulum_spec(&s, mass, L, d, k, c);
  s.rot.kind = BD_ROT_CONSTANT;
  s.rot.omega[0] = s.rot.omega[1] = 0;
  s.rot.omega[2] = W;
  bd_model *m = compile_free(&s);
  bd_instant in;
  bd_instant_fixed(m, 0.4, &in);
  ck_assert_int_eq(in.N, 1);
  for (size_t i = 0; i < sizeof pend_q / sizeof pend_q[0]; i++) {
    double q = pend_q[i], u = pend_u[i];
    double expect = (-k * q - c * u - mass * W * W * d * L * sin(q)) / (mass * L * L);
    check_both(m, &in, q, u, expect);
  }
  bd_model_free(m);
}
END_TEST

START_TEST(test_pendulum_spinup) {
  const double mass = 0.8, L = 2.1, d = 1.1, k = 1.5, c = 0.2;
  bd_spec s;
  pendulum_spec(&s, mass, L, d, k, c);
  s.rot.kind = BD_ROT_SPINUP;
  s.rot.omega[0] = s.rot.omega[1] = 0;
  s.rot.omega[2] = 1;
  s.rot.omega0 = 0.2;
  s.rot.omega1 = 1.4;
  s.rot.t0 = 1;
  s.rot.t1 = 3;
  bd_model *m = compile_free(&s);
  const double W = 0.2 + 0.6 * 1.2, Wd = 0.6;
  for (int it = 0; it < 3; it++) {
    /* it = 0: anchor fixed at d; then moving out / in and accelerating */
    const double dv = it == 0 ? d : 0.3 + 0.4 * it, dd = it == 0 ? 0 : 0.8 - 1.1 * it,
                 ddd = it == 0 ? 0 : 0.5 * it - 1.3;
    bd_instant in;
    bd_instant_fill(m, 2.2, 0, dv, dd, ddd, &in); /* inside the ramp */
    ck_assert(fabs(in.w[2] - W) < 1e-14 && in.w[0] == 0 && in.w[1] == 0);
    ck_assert(fabs(in.alpha[2] - Wd) < 1e-14 && in.alpha[0] == 0 && in.alpha[1] == 0);
    for (size_t i = 0; i < sizeof pend_q / sizeof pend_q[0]; i++) {
      double q = pend_q[i], u = pend_u[i], sq = sin(q), cq = cos(q);
      double at = -ddd * sq + 2 * W * dd * cq + Wd * (L + dv * cq) + W * W * dv * sq;
      double expect = (-k * q - c * u - mass * L * at) / (mass * L * L);
      check_both(m, &in, q, u, expect);
    }
  }
  bd_model_free(m);
}
END_TEST

START_TEST(test_pendulum_translating) {
  const double mass = 1.7, L = 0.9, d = 0.4, k = 3.0, c = 0.5;
  const double Amp = 0.12, f = 1.3, ph = 0.4, dir[3] = {0.6, 0.8, 0.0};
  const double g[3] = {0.5, -9.81, 2.0}; /* the b3 part only loads the hinge */
  bd_spec s;
  pendulum_spec(&s, mass, L, d, k, c);
  s.trans.kind = BD_TRANS_SINE;
  memcpy(s.trans.direction, dir, sizeof dir);
  s.trans.amplitude = Amp;
  s.trans.frequency = f;
  s.trans.phase = ph;
  memcpy(s.gravity, g, sizeof g);
  bd_model *m = compile_free(&s);
  for (int it = 0; it < 3; it++) {
    double t = 0.37 + 0.41 * it, om = TWO_PI * f;
    double aO[3];
    for (int i = 0; i < 3; i++) aO[i] = -Amp * om * om * sin(om * t + ph) * dir[i];
    bd_instant in;
    bd_instant_fixed(m, t, &in);
    for (size_t i = 0; i < sizeof pend_q / sizeof pend_q[0]; i++) {
      double q = pend_q[i], u = pend_u[i];
      double tx = -sin(q), ty = cos(q);
      double gt = (g[0] - aO[0]) * tx + (g[1] - aO[1]) * ty;
      double expect = (-k * q - c * u + mass * L * gt) / (mass * L * L);
      check_both(m, &in, q, u, expect);
    }
  }
  bd_model_free(m);
}
END_TEST

/* --------------------------------------------------- dense self-checks --- */

/* Without base motion, gravity and applied loads, Kane's rhs must equal the
 * Lagrangian one: rhs_j = tau_j - sum_l (dM_jl/dt) u_l + 1/2 u^T dM/dq_j u,
 * with dM/dq from central differences of the dense mass matrix itself. */
START_TEST(test_dense_lagrange) {
  tu_rng r = {99};
  for (int c = 0; c < 10; c++) {
    bd_spec s;
    bd_spec_init(&s);
    s.nbody = 1 + (int)(tu_uniform(&r) * 6);
    s.body = calloc((size_t)s.nbody, sizeof *s.body);
    for (int b = 0; b < s.nbody; b++) {
      bd_body_spec *B = &s.body[b];
      B->mass = (b > 0 && tu_uniform(&r) < 0.2) ? 0.0 : tu_range(&r, 0.2, 3);
      if (B->mass > 0) rand_inertia(&r, B->mass, B->inertia);
      rand_vec(&r, B->r1, 1);
      rand_vec(&r, B->r2, 1);
      rand_rotation(&r, B->C0);
      B->ndof = 1 + (int)(tu_uniform(&r) * 2);
      rand_hinge_axes(&r, B->ndof, B->axis);
    }
    tu_unit(&r, s.anchor_dir);
    s.anchor_d = 0.5;
    char err[256];
    bd_model *m = bd_model_compile(&s, err, sizeof err);
    ck_assert_msg(m != NULL, "compile: %s", err);
    bd_instant in;
    bd_instant_fixed(m, 0, &in);
    int N = in.N;
    size_t nn = (size_t)N * N;
    double *q = malloc(N * sizeof(double)), *u = malloc(N * sizeof(double));
    double *M = malloc(nn * sizeof(double)), *rhs = malloc(N * sizeof(double));
    double *Mp = malloc(nn * sizeof(double)), *Mm = malloc(nn * sizeof(double));
    double *dM = calloc((size_t)N * nn, sizeof(double)), *scr = malloc(N * sizeof(double));
    for (int k = 0; k < N; k++) { q[k] = tu_range(&r, -1, 1); u[k] = tu_range(&r, -1, 1); }
    bd_dense *dw = bd_dense_alloc(m->nmax);
    ck_assert_int_eq(bd_dense_system(m, dw, &in, q, u, M, rhs), 0);
    const double h = 1e-5;
    for (int i = 0; i < N; i++) {
      double q0 = q[i];
      q[i] = q0 + h;
      bd_dense_system(m, dw, &in, q, u, Mp, scr);
      q[i] = q0 - h;
      bd_dense_system(m, dw, &in, q, u, Mm, scr);
      q[i] = q0;
      for (size_t e = 0; e < nn; e++) dM[i * nn + e] = (Mp[e] - Mm[e]) / (2 * h);
    }
    double err_max = 0, scale = 0;
    for (int j = 0; j < N; j++) {
      double L = bd_hinge_torque(m, &in, j, q[j], u[j]);
      for (int l = 0; l < N; l++)
        for (int i = 0; i < N; i++) {
          L -= dM[i * nn + (size_t)j * N + l] * u[i] * u[l];
          L += 0.5 * u[i] * dM[(size_t)j * nn + (size_t)i * N + l] * u[l];
        }
      if (fabs(L - rhs[j]) > err_max) err_max = fabs(L - rhs[j]);
      if (fabs(rhs[j]) > scale) scale = fabs(rhs[j]);
    }
    for (size_t e = 0; e < nn; e++) ck_assert(fabs(M[e] - M[(e % N) * N + e / N]) == 0.0);
    ck_assert_msg(err_max <= 1e-7 * (scale > 1 ? scale : 1), "case %d: Lagrange mismatch %.3g", c,
                  err_max);
    bd_dense_free(dw);
    free(q); free(u); free(M); free(rhs); free(Mp); free(Mm); free(dM); free(scr);
    bd_model_free(m);
    bd_spec_free(&s);
  }
}
END_TEST

/* A chain with no mass at all is singular: the Cholesky reports it. */
START_TEST(test_dense_singular) {
  bd_spec s;
  pendulum_spec(&s, 0.0, 1.0, 0.0, 0.0, 0.0); /* massless */
  bd_model *m = compile_free(&s);
  bd_instant in;
  bd_instant_fixed(m, 0, &in);
  bd_dense *dw = bd_dense_alloc(m->nmax);
  double q = 0.1, u = 0.2, a;
  ck_assert_int_eq(bd_dense_accel(m, dw, &in, &q, &u, &a), -1);
  in.N = m->nmax + 1; /* larger than the workspace */
  ck_assert_int_eq(bd_dense_accel(m, dw, &in, &q, &u, &a), -1);
  bd_dense_free(dw);
  bd_model_free(m);
}
END_TEST

static Suite *dense_suite(void) {
  Suite *s = suite_create("dense");
  TCase *tc = tcase_create("ordern_vs_dense");
  tcase_set_timeout(tc, 120);
  tcase_add_test(tc, test_random_chains);
  tcase_add_test(tc, test_random_chains_moving_anchor);
  tcase_add_test(tc, test_planar_beams);
  tcase_add_test(tc, test_spatial_beams);
  suite_add_tcase(s, tc);
  TCase *cf = tcase_create("closed_form");
  tcase_add_test(cf, test_pendulum_spinning);
  tcase_add_test(cf, test_pendulum_spinup);
  tcase_add_test(cf, test_pendulum_translating);
  tcase_add_test(cf, test_dense_lagrange);
  tcase_add_test(cf, test_dense_singular);
  suite_add_tcase(s, cf);
  return s;
}

int main(void) {
  SRunner *sr = srunner_create(dense_suite());
  srunner_run_all(sr, CK_NORMAL);
  int failures = srunner_ntests_failed(sr);
  srunner_free(sr);
  return failures != 0;
}
