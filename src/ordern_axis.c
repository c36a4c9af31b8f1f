/* The order-n accelerations coded explicitly for chains whose every hinge
 * turns about one of its body's axes (C0 = I, lambda = b_a: m->axcode >= 0;
 * the spatial beams, whose two-DOF joints are a massless intermediate body
 * about b3 and the link about b2, and most chains).  The same three passes as
 * ordern.c (docs/theory.md 3 with the corrections of 3.6), with no
 * multiplications by known zeros:
 *   - C_ik is a Givens rotation in the plane (i, j) = (a+1, a+2) mod 3, and
 *     each pass is compiled once per axis a (a constant in body_*), so every
 *     index is known and the matrices live in registers;
 *   - the symmetric 6x6 articulated inertia is kept as 21 numbers (A and D
 *     packed symmetric, B full), and Y = (r2 x b_a ; b_a) is a permutation;
 *   - a body with r2 = 0 (the massless intermediate of a two-DOF hinge) has
 *     Y = (0 ; b_a): Z is a column of P and m_kk one entry; a body with
 *     r1 = r2 = 0 has W a pure rotation; a massless one adds nothing.
 * One record of BD_REC doubles per body (ws->rec): r^{i*k*}, then w, alpha_t
 * and h = a_t - g from the kinematics (gravity enters as an acceleration of
 * B), replaced in the backward pass by Z / m_kk and f_k / m_kk for the
 * outward one.  Same results as ordern.c to round-off. */
#include <math.h>

#include "boomdyn.h"
#include "hinge.h"
#include "linalg.h"
#include "ordern_axis.h"

#if defined(__GNUC__)
#define BD_FORCE_INLINE static inline __attribute__((always_inline))
#else
#define BD_FORCE_INLINE static inline
#endif

enum { R_RIK = 0, R_W = 3, R_ALT = 6, R_H = 9, R_Z = 3, R_FD = 9 }; /* ws->rec; R_Z, R_FD replace R_W.. */

/* packed symmetric 3x3: (0,0) (0,1) (0,2) (1,1) (1,2) (2,2) */
static const int SYM[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
/* P = [[A, B], [B^T, D]]: A at 0 (packed), B at 6 (row-major), D at 15 (packed) */
#define PA(i, j) P[SYM[i][j]]
#define PB(i, j) P[6 + 3 * (i) + (j)]
#define PD(i, j) P[15 + SYM[i][j]]

/* v <- C^T v and v <- C v, C the rotation about b_a by (c, s) */
BD_FORCE_INLINE void gt(double *v, const int a, double c, double s) {
  const int i = (a + 1) % 3, j = (a + 2) % 3;
  double vi = v[i], vj = v[j];
  v[i] = c * vi + s * vj;
  v[j] = -s * vi + c * vj;
}
BD_FORCE_INLINE void gn(double *v, const int a, double c, double s) {
  const int i = (a + 1) % 3, j = (a + 2) % 3;
  double vi = v[i], vj = v[j];
  v[i] = c * vi - s * vj;
  v[j] = s * vi + c * vj;
}

/* v = r2 x b_a (the translational part of Y, Eqs. 5, 6, 10c) */
BD_FORCE_INLINE void y_top(double *v, const int a, const double *r2) {
  const int i = (a + 1) % 3, j = (a + 2) % 3;
  v[a] = 0;
  v[i] = r2[j];
  v[j] = -r2[i];
}

/* kinematics of body k, root -> tip (Eqs. 3, 4, 7c, 8c, 13 with corrections
 * a-c, f), from the inboard body's w, alpha_t, h */
BD_FORCE_INLINE void body_kin(double *rec, const int a, double c, double s, double u, int noshift, const double *r1,
                              const double *r2, const double *wi, const double *alti, const double *hi) {
  double *rik = rec + R_RIK, *wk = rec + R_W, *alt = rec + R_ALT, *h = rec + R_H;
  v3_copy(wk, wi); gt(wk, a, c, s); wk[a] += u;                       /* Eq. 4 */
  v3_copy(alt, alti); gt(alt, a, c, s);                               /* Eq. 7c: + w^k x u b_a */
  { const int i = (a + 1) % 3, j = (a + 2) % 3; alt[i] += u * wk[j]; alt[j] -= u * wk[i]; }
  if (noshift) {
    v3_copy(h, hi); gt(h, a, c, s);
    rik[0] = rik[1] = rik[2] = 0;
    return;
  }
  double p[3], t[3];                                                  /* Eq. 8c */
  v3_copy(p, hi);
  v3_addcross(p, alti, r1);
  v3_cross(t, wi, r1);
  v3_addcross(p, wi, t);
  v3_copy(h, p); gt(h, a, c, s);
  v3_subcross(h, alt, r2);
  v3_cross(t, wk, r2);
  v3_subcross(h, wk, t);
  v3_copy(rik, r1); gt(rik, a, c, s);                                 /* Eq. 13 */
  for (int j = 0; j < 3; j++) rik[j] -= r2[j];
}

/* Eq. 14a: P <- T^T P T, T = [[E, -r~], [0, E]] (the shift from k* to i*):
 * A' = A, B' = B - A r~, D' = D + r~ B - B^T r~ - r~ A r~ */
BD_FORCE_INLINE void shift(double *P, const double *r) {
  double Ar[3][3], rB[3][3], rAr[3][3];
  for (int i = 0; i < 3; i++) { /* row_i(A r~) = row_i(A) x r */
    Ar[i][0] = PA(i, 1) * r[2] - PA(i, 2) * r[1];
    Ar[i][1] = PA(i, 2) * r[0] - PA(i, 0) * r[2];
    Ar[i][2] = PA(i, 0) * r[1] - PA(i, 1) * r[0];
  }
  for (int j = 0; j < 3; j++) { /* col_j(r~ X) = r x col_j(X) */
    rB[0][j] = r[1] * PB(2, j) - r[2] * PB(1, j);
    rB[1][j] = r[2] * PB(0, j) - r[0] * PB(2, j);
    rB[2][j] = r[0] * PB(1, j) - r[1] * PB(0, j);
    rAr[0][j] = r[1] * Ar[2][j] - r[2] * Ar[1][j];
    rAr[1][j] = r[2] * Ar[0][j] - r[0] * Ar[2][j];
    rAr[2][j] = r[0] * Ar[1][j] - r[1] * Ar[0][j];
  }
  for (int i = 0; i < 3; i++)
    for (int j = i; j < 3; j++) PD(i, j) += rB[i][j] + rB[j][i] - rAr[i][j];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) PB(i, j) -= Ar[i][j];
}

/* the same for r = (x, 0, 0), a link along b1 from a hinge at the inboard
 * mass centre (every beam link, r1 = 0): only the entries r~ does not zero */
BD_FORCE_INLINE void shift_b1(double *P, double x) {
  const double xA11 = x * PA(1, 1), xA12 = x * PA(1, 2), xA22 = x * PA(2, 2);
  const double b10 = PB(1, 0), b11 = PB(1, 1), b12 = PB(1, 2), b20 = PB(2, 0), b21 = PB(2, 1), b22 = PB(2, 2);
  PD(0, 1) += -(x * b20);
  PD(0, 2) += x * b10;
  PD(1, 1) += -(x * b21) - (x * b21) + x * xA22;
  PD(1, 2) += x * b11 - x * b22 - x * xA12;
  PD(2, 2) += x * b12 + x * b12 + x * xA11;
  for (int i = 0; i < 3; i++) { /* B -= A r~: columns 1 and 2 */
    PB(i, 1) -= x * PA(i, 2);
    PB(i, 2) += x * PA(i, 1);
  }
}

/* X <- C X C^T: symmetric packed (at off) and full (B) */
BD_FORCE_INLINE void rot_sym(double *P, int off, const int a, double c, double s) {
  const int i = (a + 1) % 3, j = (a + 2) % 3;
  double *X = P + off;
  double xai = X[SYM[a][i]], xaj = X[SYM[a][j]], xii = X[SYM[i][i]], xjj = X[SYM[j][j]], xij = X[SYM[i][j]];
  double cc = c * c, ss = s * s, cs = c * s;
  X[SYM[a][i]] = c * xai - s * xaj;
  X[SYM[a][j]] = s * xai + c * xaj;
  X[SYM[i][i]] = cc * xii - 2 * cs * xij + ss * xjj;
  X[SYM[j][j]] = ss * xii + 2 * cs * xij + cc * xjj;
  X[SYM[i][j]] = cs * (xii - xjj) + (cc - ss) * xij;
}
BD_FORCE_INLINE void rot_full(double *P, const int a, double c, double s) {
  const int i = (a + 1) % 3, j = (a + 2) % 3;
  for (int k = 0; k < 3; k++) { /* rows */
    double xi = PB(i, k), xj = PB(j, k);
    PB(i, k) = c * xi - s * xj;
    PB(j, k) = s * xi + c * xj;
  }
  for (int k = 0; k < 3; k++) { /* columns */
    double xi = PB(k, i), xj = PB(k, j);
    PB(k, i) = c * xi - s * xj;
    PB(k, j) = s * xi + c * xj;
  }
}

/* One body of the backward pass, tip -> root, after its own inertia and bias
 * are in P, X: Eqs. 10c, 11a-c (correction d), 12a-b, 14a-b (correction f).
 * 0, or -1 on a pivot not positive. */
BD_FORCE_INLINE int body_back(bd_work *ws, int k, int last, const int a, int r2zero, int noshift, const double *r2,
                              double arm, double tau, double *P, double *X) {
  double *rec = &ws->rec[BD_REC * k];
  double Z[6], v[3], mkk, fk;
  if (r2zero) { /* Y = (0 ; b_a) */
    for (int i = 0; i < 3; i++) { Z[i] = PB(i, a); Z[3 + i] = PD(i, a); }
    mkk = Z[3 + a] + arm;
    fk = X[3 + a] - tau;
  } else {
    y_top(v, a, r2);
    const int i = (a + 1) % 3, j = (a + 2) % 3; /* v[a] = 0 */
    for (int r = 0; r < 3; r++) {
      Z[r] = PA(r, i) * v[i] + PA(r, j) * v[j] + PB(r, a);
      Z[3 + r] = PB(i, r) * v[i] + PB(j, r) * v[j] + PD(r, a);
    }
    mkk = (Z[i] * v[i] + Z[j] * v[j]) + Z[3 + a] + arm;
    fk = (X[i] * v[i] + X[j] * v[j]) + X[3 + a] - tau;
  }
  if (!(mkk > 0)) return ws->pivot_fail = k, -1;
  const double dinv = 1.0 / mkk, fd = fk * dinv;
  double *W = rec + R_Z;
  for (int r = 0; r < 6; r++) W[r] = Z[r] * dinv;
  rec[R_FD] = fd;
  if (last) return 0;
  /* Eqs. 12a-b: P -= Z Z^T / m_kk, X -= Z f_k / m_kk */
  for (int r = 0; r < 3; r++) {
    for (int c = r; c < 3; c++) {
      PA(r, c) -= Z[r] * W[c];
      PD(r, c) -= Z[3 + r] * W[3 + c];
    }
    for (int c = 0; c < 3; c++) PB(r, c) -= Z[r] * W[3 + c];
  }
  for (int r = 0; r < 6; r++) X[r] -= Z[r] * fd;
  /* Eq. 14: to i*, then to the inboard basis */
  const double c = ws->cs[2 * k], s = ws->cs[2 * k + 1];
  if (!noshift) {
    const double *rik = rec + R_RIK;
    if (rik[1] == 0 && rik[2] == 0) shift_b1(P, rik[0]);
    else shift(P, rik);
    v3_addcross(X + 3, rik, X);
  }
  rot_sym(P, 0, a, c, s);
  rot_full(P, a, c, s);
  rot_sym(P, 15, a, c, s);
  gn(X, a, c, s);
  gn(X + 3, a, c, s);
  return 0;
}

/* One body of the outward pass, root -> tip (Eqs. 15, 16 with correction e):
 * A <- W A (rotate, then a += alpha x r), u'_k = -(Z . A + f_k) / m_kk,
 * A += Y u'_k */
BD_FORCE_INLINE double body_out(const double *rec, const int a, double c, double s, int noshift, int first,
                                const double *r2, double *A) {
  if (!first) {
    gt(A, a, c, s);
    gt(A + 3, a, c, s);
    if (!noshift) v3_addcross(A, A + 3, rec + R_RIK);
  }
  const double *W = rec + R_Z;
  double ud = -(((W[0] * A[0] + W[1] * A[1]) + (W[2] * A[2] + W[3] * A[3])) + (W[4] * A[4] + W[5] * A[5]) +
                rec[R_FD]);
  double v[3];
  y_top(v, a, r2);
  const int i = (a + 1) % 3, j = (a + 2) % 3;
  A[i] += v[i] * ud;
  A[j] += v[j] * ud;
  A[3 + a] += ud;
  return ud;
}

#define AXIS_SWITCH(ax, call) \
  switch (ax) {               \
  case 0: call(0); break;     \
  case 1: call(1); break;     \
  default: call(2); break;    \
  }

/* kinematics, root N -> tip 1 (the root's inboard body is B at A) */
static void kinematics(const bd_model *m, bd_work *ws, const bd_instant *in, const double *q, const double *u) {
  const int N = in->N;
  double h0[3];
  for (int j = 0; j < 3; j++) h0[j] = in->aA[j] - in->g[j];
  const double *wi = in->w, *alti = in->alpha, *hi = h0;
  for (int k = N - 1; k >= 0; k--) {
    const double c = cos(q[k]), s = sin(q[k]);
    double *rec = &ws->rec[BD_REC * k];
    const double *r1 = bd_r1(m, k, N), *r2 = &m->r2[3 * k];
    const int ns = m->noshift[k];
    ws->cs[2 * k] = c;
    ws->cs[2 * k + 1] = s;
#define KIN(a) body_kin(rec, a, c, s, u[k], ns, r1, r2, wi, alti, hi)
    AXIS_SWITCH(m->axcode[k], KIN)
#undef KIN
    wi = rec + R_W; alti = rec + R_ALT; hi = rec + R_H;
  }
}

/* backward pass, tip 1 -> root N; P, X of the root body out */
static int backward(const bd_model *m, bd_work *ws, const bd_instant *in, const double *q, const double *u,
                    const double *armature, double *Pout, double *Xout) {
  const int N = in->N;
  double P[21] = {0}, X[6] = {0};
  for (int k = 0; k < N; k++) {
    double *rec = &ws->rec[BD_REC * k];
    const double *r2 = &m->r2[3 * k];
    if (!m->inert[k]) { /* Eq. 10a; Eq. 9: F* = m h - F, T* = I alpha_t + w x I w - T */
      const double mk = m->mass[k], *I = &m->inertia[9 * k], *wk = rec + R_W, *h = rec + R_H;
      const double *F = &m->force[3 * k], *T = &m->torque[3 * k];
      PA(0, 0) += mk; PA(1, 1) += mk; PA(2, 2) += mk;
      for (int i = 0; i < 3; i++)
        for (int j = i; j < 3; j++) PD(i, j) += I[3 * i + j];
      double Iw[3], Ia[3];
      m3_mulv(Iw, I, wk);
      m3_mulv(Ia, I, rec + R_ALT);
      for (int j = 0; j < 3; j++) {
        X[j] += mk * h[j] - F[j];
        X[3 + j] += Ia[j] - T[j];
      }
      v3_addcross(X + 3, wk, Iw);
    }
    if (k == 0 && in->thrust) /* the tip thrust of a controller (docs/theory.md 12.3), body 1 */
      for (int j = 0; j < 3; j++) { X[j] -= in->tip_force[j]; X[3 + j] -= in->tip_torque[j]; }
    const int r2zero = r2[0] == 0 && r2[1] == 0 && r2[2] == 0, ns = m->noshift[k], last = k == N - 1;
    const double arm = armature ? armature[k] : 0.0, tau = hinge_torque(m, in, k, q[k], u[k]);
    int rc;
#define BACK(a) rc = body_back(ws, k, last, a, r2zero, ns, r2, arm, tau, P, X)
    AXIS_SWITCH(m->axcode[k], BACK)
#undef BACK
    if (rc) return -1;
  }
  for (int j = 0; j < 21; j++) Pout[j] = P[j];
  for (int j = 0; j < 6; j++) Xout[j] = X[j];
  return 0;
}

/* outward pass, root N -> tip 1; the root's A out (udot NULL: the root's alone) */
static void outward(const bd_model *m, bd_work *ws, int N, double *udot, double *An) {
  double A[6] = {0};
  for (int k = N - 1; k >= 0; k--) {
    const double *rec = &ws->rec[BD_REC * k], c = ws->cs[2 * k], s = ws->cs[2 * k + 1];
    const int ns = m->noshift[k], first = k == N - 1;
    const double *r2 = &m->r2[3 * k];
    double ud = 0;
#define OUT(a) ud = body_out(rec, a, c, s, ns, first, r2, A)
    AXIS_SWITCH(m->axcode[k], OUT)
#undef OUT
    if (first)
      for (int j = 0; j < 6; j++) An[j] = A[j];
    if (!udot) return; /* the root wrench alone */
    udot[k] = ud;
  }
}

int bd_axis_accel(const bd_model *m, bd_work *ws, const bd_instant *in, const double *q, const double *u,
                  const double *armature, double *udot) {
  const int N = in->N;
  double P[21], X[6], An[6] = {0};
  kinematics(m, ws, in, q, u);
  if (backward(m, ws, in, q, u, armature, P, X)) return -1;
  outward(m, ws, N, udot, An);
  /* Wrench B applies on the root body at hinge N: (F, T) at N* = P_N A_N + X_N,
   * moved to the hinge (T_h = T - r2 x F) and expressed in B */
  {
    const int k = N - 1, a = m->axcode[k];
    const double *r2 = &m->r2[3 * k], c = ws->cs[2 * k], s = ws->cs[2 * k + 1];
    double F[3], T[3];
    for (int i = 0; i < 3; i++) {
      F[i] = X[i] + PA(i, 0) * An[0] + PA(i, 1) * An[1] + PA(i, 2) * An[2] + PB(i, 0) * An[3] + PB(i, 1) * An[4] +
             PB(i, 2) * An[5];
      T[i] = X[3 + i] + PB(0, i) * An[0] + PB(1, i) * An[1] + PB(2, i) * An[2] + PD(i, 0) * An[3] +
             PD(i, 1) * An[4] + PD(i, 2) * An[5];
    }
    v3_subcross(T, r2, F);
    const int i = (a + 1) % 3, j = (a + 2) % 3;
    ws->root_force[a] = F[a];
    ws->root_force[i] = c * F[i] - s * F[j];
    ws->root_force[j] = s * F[i] + c * F[j];
    ws->root_moment[a] = T[a];
    ws->root_moment[i] = c * T[i] - s * T[j];
    ws->root_moment[j] = s * T[i] + c * T[j];
  }
  return 0;
}
