/* The order-n passes coded explicitly for planar chains: every hinge about
 * b3 with C0 = I, every r1, r2 in the b1-b2 plane, inertias with no products
 * involving b3 (all planar beams).  Then the articulated inertia never couples
 * the in-plane motion (a_1, a_2, alpha_3) with the out-of-plane one, and the
 * 6x6 recursion of docs/theory.md 3 reduces to 3x3 (the paper's closing remark:
 * "explicit coding ... no multiplications by known zeros").  The kinematics
 * and the bias forces stay three-dimensional, so an out-of-plane base motion
 * is still exact; the out-of-plane wrench at the root is a plain sum.
 * Same equations and corrections as ordern.c, same results to round-off. */
#include <math.h>
#include <string.h>

#include "boomdyn.h"
#include "hinge.h"
#include "linalg.h"
#include "ordern_planar.h"

/* v <- C^T v and v <- C v for C = rotation about b3 by (c, s) */
static inline void rz_t(double *v, double c, double s) { double x = v[0], y = v[1]; v[0] = c * x + s * y; v[1] = -s * x + c * y; }
static inline void rz(double *v, double c, double s) { double x = v[0], y = v[1]; v[0] = c * x - s * y; v[1] = s * x + c * y; }

/* P = [[a, b, c], [b, d, e], [c, e, f]] in (a_1, a_2, alpha_3): P <- W^T P W,
 * the shift by r (in plane) then the rotation to the inboard basis. */
static inline void shift_rotate(double *P, const double *r, double c, double s) {
  double a = P[0], b = P[1], cc = P[2], d = P[3], e = P[4], f = P[5];
  double c1 = -r[1] * a + r[0] * b + cc, e1 = -r[1] * b + r[0] * d + e;
  double f1 = -r[1] * c1 + r[0] * e1 + (-r[1] * cc + r[0] * e + f);
  /* rotate: [a b; b d] -> R [a b; b d] R^T, (c, e) -> R (c, e) */
  double ca = c * a - s * b, cb = c * b - s * d, sa = s * a + c * b, sb = s * b + c * d;
  P[0] = ca * c - cb * s;
  P[1] = ca * s + cb * c;
  P[3] = sa * s + sb * c;
  P[2] = c * c1 - s * e1;
  P[4] = s * c1 + c * e1;
  P[5] = f1;
}

/* Eqs. 10c, 11a-b: Y = (r2 x b3 ; b3), Z = P Y; returns m_kk = Y^T Z (no armature) */
static inline double planar_z(const double *P, const double *r2, double *Z) {
  const double y0 = r2[1], y1 = -r2[0];
  Z[0] = P[0] * y0 + P[1] * y1 + P[2];
  Z[1] = P[1] * y0 + P[3] * y1 + P[4];
  Z[2] = P[2] * y0 + P[4] * y1 + P[5];
  return Z[0] * y0 + Z[1] * y1 + Z[2];
}

/* Eqs. 12a, 14a: P -= Z Z^T / m_kk, then shift and rotate to the inboard body */
static inline void planar_articulate(bd_work *ws, int k, double *P, const double *Z) {
  double sm = ws->dinv[k], z0 = Z[0] * sm, z1 = Z[1] * sm, z2 = Z[2] * sm;
  P[0] -= z0 * Z[0]; P[1] -= z0 * Z[1]; P[2] -= z0 * Z[2];
  P[3] -= z1 * Z[1]; P[4] -= z1 * Z[2]; P[5] -= z2 * Z[2];
  shift_rotate(P, &ws->rik[3 * k], ws->cs[2 * k], ws->cs[2 * k + 1]);
}

/* the outward pass root -> tip (Eqs. 15-16, correction e) from the stored
 * Z_k, f_k, 1/m_kk; the root's (a_1, a_2, alpha_3) is kept for the wrench */
static void outward(const bd_model *m, bd_work *ws, int N, double *udot) {
  double A[3] = {0, 0, 0};
  for (int k = N - 1; k >= 0; k--) {
    const double *Z = &ws->Z[6 * k], *r2 = &m->r2[3 * k];
    if (k < N - 1) {
      const double *r = &ws->rik[3 * k];
      rz_t(A, ws->cs[2 * k], ws->cs[2 * k + 1]);
      A[0] -= A[2] * r[1];
      A[1] += A[2] * r[0];
    }
    double ud = -(Z[0] * A[0] + Z[1] * A[1] + Z[2] * A[2] + ws->f[k]) * ws->dinv[k];
    udot[k] = ud;
    A[0] += r2[1] * ud;
    A[1] -= r2[0] * ud;
    A[2] += ud;
    if (k == N - 1) memcpy(&ws->A[6 * k], A, 3 * sizeof(double));
  }
}

/* the root body's P (in-plane rows and columns 0, 1, 5 of the 6x6) and X
 * before its articulation, for the free base (bd_work.root_P) */
static void keep_root(bd_work *ws, const double *P, const double *X) {
  static const int ix[3] = {0, 1, 5}, pk[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
  memset(ws->root_P, 0, sizeof ws->root_P);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) ws->root_P[6 * ix[i] + ix[j]] = P[pk[i][j]];
  memcpy(ws->root_X, X, 6 * sizeof(double));
}

/* forward kinematics, root -> tip (Eqs. 3-8 with corrections a-c, f) */
static void kinematics(const bd_model *m, bd_work *ws, const bd_instant *in, const double *q, const double *u) {
  const double *wi = in->w, *alti = in->alpha, *ati = in->aA, *gi = in->g;
  for (int k = in->N - 1; k >= 0; k--) {
    double c = cos(q[k]), s = sin(q[k]);
    double *wk = &ws->w[3 * k], *alt = &ws->alt[3 * k], *at = &ws->at[3 * k], *g = &ws->g[3 * k];
    const double *r1 = bd_r1(m, k, in->N), *r2 = &m->r2[3 * k];
    ws->cs[2 * k] = c;
    ws->cs[2 * k + 1] = s;
    v3_copy(wk, wi); rz_t(wk, c, s); wk[2] += u[k];                   /* Eq. 4 */
    v3_copy(alt, alti); rz_t(alt, c, s);                              /* Eq. 7c */
    alt[0] += u[k] * wk[1];
    alt[1] -= u[k] * wk[0];
    double p[3], t[3];                                                /* Eq. 8c */
    v3_copy(p, ati);
    v3_addcross(p, alti, r1);
    v3_cross(t, wi, r1);
    v3_addcross(p, wi, t);
    rz_t(p, c, s);
    v3_copy(at, p);
    v3_subcross(at, alt, r2);
    v3_cross(t, wk, r2);
    v3_subcross(at, wk, t);
    v3_copy(g, gi); rz_t(g, c, s);
    double *rik = &ws->rik[3 * k];                                    /* Eq. 13 */
    rik[0] = r1[0]; rik[1] = r1[1]; rik[2] = 0;
    rz_t(rik, c, s);
    rik[0] -= r2[0];
    rik[1] -= r2[1];
    wi = wk; alti = alt; ati = at; gi = g;
  }
}

int bd_planar_accel(const bd_model *m, bd_work *ws, const bd_instant *in, const double *q, const double *u,
                    const double *armature, double *udot) {
  const int N = in->N;
  kinematics(m, ws, in, q, u);
  /* backward pass, tip -> root (Eqs. 9-14): P planar 3x3, X full 6 */
  double P[6] = {0}, X[6] = {0};
  for (int k = 0; k < N; k++) {
    const double *r2 = &m->r2[3 * k];
    if (!m->inert[k]) {
      const double mk = m->mass[k], *I = &m->inertia[9 * k], *wk = &ws->w[3 * k], *al = &ws->alt[3 * k];
      const double *at = &ws->at[3 * k], *g = &ws->g[3 * k], *F = &m->force[3 * k], *T = &m->torque[3 * k];
      P[0] += mk; P[3] += mk; P[5] += I[8];
      double Iw[3], Ia[3];
      m3_mulv(Iw, I, wk);
      m3_mulv(Ia, I, al);
      for (int j = 0; j < 3; j++) {
        X[j] += mk * (at[j] - g[j]) - F[j];
        X[3 + j] += Ia[j] - T[j];
      }
      v3_addcross(X + 3, wk, Iw);
    }
    if (k == 0 && in->thrust) /* the tip thrust of a controller (docs/theory.md 12.3), body 1 */
      for (int j = 0; j < 3; j++) { X[j] -= in->tip_force[j]; X[3 + j] -= in->tip_torque[j]; }
    double *Z = &ws->Z[6 * k];
    double mkk = planar_z(P, r2, Z) + (armature ? armature[k] : 0.0); /* Eqs. 11a-b */
    if (!(mkk > 0)) return ws->pivot_fail = k, -1;
    double fk = X[0] * r2[1] - X[1] * r2[0] + X[5] - hinge_torque(m, in, k, q[k], u[k]); /* Eq. 11c (d) */
    ws->dinv[k] = 1.0 / mkk;
    ws->f[k] = fk;
    if (k == N - 1) { keep_root(ws, P, X); break; }
    double sm = ws->dinv[k]; /* Eq. 12b */
    X[0] -= Z[0] * sm * fk; X[1] -= Z[1] * sm * fk; X[5] -= Z[2] * sm * fk;
    planar_articulate(ws, k, P, Z);                                   /* Eqs. 12a, 14a */
    const double *r = &ws->rik[3 * k], c = ws->cs[2 * k], s = ws->cs[2 * k + 1];
    v3_addcross(X + 3, r, X);                                         /* Eq. 14b */
    rz(X, c, s);
    rz(X + 3, c, s);
  }
  outward(m, ws, N, udot); /* Eqs. 15-16, correction e */
  /* root wrench: in plane P A + X, out of plane X alone (decoupled, A = 0 there) */
  {
    const int k = N - 1;
    const double *An = &ws->A[6 * k], *r2 = &m->r2[3 * k];
    double F[3], T[3];
    F[0] = X[0] + P[0] * An[0] + P[1] * An[1] + P[2] * An[2];
    F[1] = X[1] + P[1] * An[0] + P[3] * An[1] + P[4] * An[2];
    F[2] = X[2];
    T[0] = X[3];
    T[1] = X[4];
    T[2] = X[5] + P[2] * An[0] + P[4] * An[1] + P[5] * An[2];
    v3_subcross(T, r2, F);
    double c = ws->cs[2 * k], s = ws->cs[2 * k + 1];
    rz(F, c, s);
    rz(T, c, s);
    v3_copy(ws->root_force, F);
    v3_copy(ws->root_moment, T);
  }
  return 0;
}

int bd_planar_factor(const bd_model *m, bd_work *ws, const bd_instant *in, const double *q, const double *armature) {
  const int N = in->N;
  for (int k = N - 1; k >= 0; k--) {
    double c = cos(q[k]), s = sin(q[k]), *rik = &ws->rik[3 * k];
    const double *r1 = bd_r1(m, k, N), *r2 = &m->r2[3 * k];
    ws->cs[2 * k] = c;
    ws->cs[2 * k + 1] = s;
    rik[0] = c * r1[0] + s * r1[1] - r2[0];
    rik[1] = -s * r1[0] + c * r1[1] - r2[1];
    rik[2] = 0;
  }
  double P[6] = {0};
  for (int k = 0; k < N; k++) {
    const double *r2 = &m->r2[3 * k];
    if (!m->inert[k]) { P[0] += m->mass[k]; P[3] += m->mass[k]; P[5] += m->inertia[9 * k + 8]; }
    double *Z = &ws->Z[6 * k];
    double mkk = planar_z(P, r2, Z) + (armature ? armature[k] : 0.0);
    if (!(mkk > 0)) return ws->pivot_fail = k, -1;
    ws->dinv[k] = 1.0 / mkk;
    if (k == N - 1) break;
    planar_articulate(ws, k, P, Z);
  }
  return 0;
}

void bd_planar_solve(const bd_model *m, bd_work *ws, int N, const double *tau, double *x) {
  double X[3] = {0, 0, 0};
  for (int k = 0; k < N; k++) {
    const double *r2 = &m->r2[3 * k], *Z = &ws->Z[6 * k];
    double fk = X[0] * r2[1] - X[1] * r2[0] + X[2] - tau[k];
    ws->f[k] = fk;
    if (k == N - 1) break;
    double sm = fk * ws->dinv[k];
    X[0] -= Z[0] * sm; X[1] -= Z[1] * sm; X[2] -= Z[2] * sm;
    const double *r = &ws->rik[3 * k];
    X[2] += r[0] * X[1] - r[1] * X[0];
    rz(X, ws->cs[2 * k], ws->cs[2 * k + 1]);
  }
  outward(m, ws, N, x);
}
