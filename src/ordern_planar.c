/* The order-n passes coded explicitly for planar chains: every hinge about
 * b3 with C0 = I, every r1, r2 in the b1-b2 plane, inertias with no products
 * involving b3 (all planar beams).  Then the articulated inertia never couples
 * the in-plane motion (a_1, a_2, alpha_3) with the out-of-plane one, and the
 * 6x6 recursion of docs/theory.md 3 reduces to 3x3 (the paper's closing remark:
 * "explicit coding ... no multiplications by known zeros").
 *
 * Two kinematics: when the instant is in plane (w_B, alpha_B along b3, a_A
 * and g in the b1-b2 plane, no out-of-plane loads: bd_planar_inplane) every
 * body's w and alpha_t are along b3 and its a_t - g in the plane, so Eqs. 4,
 * 7c, 8c become 2-D scalars (alpha_t^k = alpha_B: w^k x u_k b3 = 0) and the
 * out-of-plane wrench vanishes.  Otherwise the kinematics and the bias forces
 * stay three-dimensional, so an out-of-plane base motion is still exact; the
 * out-of-plane wrench at the root is a plain sum.
 *
 * Both keep one record of BD_PL doubles per body (ws->rec): r^{i*k*}, the
 * in-plane a_t - g of the kinematics (then f_k), V_k = W_k^T Z_k and 1/m_kk.
 * With V the articulation is P <- W^T P W - V V^T / m_kk (Eqs. 12a, 14a in
 * one: W^T P W does not wait for the pivot), and the outward pass needs
 * Z_k . W_k A_i = V_k . A_i (Eq. 16b).  Same equations and corrections as
 * ordern.c, same results to round-off. */
#include <math.h>
#include <string.h>

#include "boomdyn.h"
#include "hinge.h"
#include "linalg.h"
#include "ordern_planar.h"

enum { RX, RY, H0, H1, V0, V1, V2, DINV }; /* ws->rec record; H0 holds f_k / m_kk, V0-2 V / m_kk after the backward pass */
#define FK H0

/* P = [[a, b, c], [b, d, e], [c, e, f]] in (a_1, a_2, alpha_3): P <- W^T P W,
 * the shift by r (in plane) then the rotation to the inboard basis (Eq. 14a). */
static inline void shift_rotate(double *P, double rx, double ry, double c, double s) {
  double a = P[0], b = P[1], cc = P[2], d = P[3], e = P[4], f = P[5];
  double c1 = -ry * a + rx * b + cc, e1 = -ry * b + rx * d + e;
  double f1 = -ry * c1 + rx * e1 + (-ry * cc + rx * e + f);
  /* rotate: [a b; b d] -> R [a b; b d] R^T, (c, e) -> R (c, e) */
  double ca = c * a - s * b, cb = c * b - s * d, sa = s * a + c * b, sb = s * b + c * d;
  P[0] = ca * c - cb * s;
  P[1] = ca * s + cb * c;
  P[3] = sa * s + sb * c;
  P[2] = c * c1 - s * e1;
  P[4] = s * c1 + c * e1;
  P[5] = f1;
}

/* One body of the backward pass after its own inertia and bias are in P, X
 * (X = (F_1, F_2, T_3), in plane): Eqs. 10c, 11a-c (correction d), 12a-b,
 * 14a-b.  Y = (r2 x b3 ; b3); Z = P Y, m_kk = Y^T P Y (+ armature, summed
 * directly: it heads the chain of dependent operations from body to body),
 * f_k = Y^T X - tau.  Then, unless k is the root, P <- W^T P W - V V^T / m_kk
 * and X <- W^T X - V f_k / m_kk into the inboard body's basis.  The record
 * keeps V / m_kk and f_k / m_kk for the outward pass.  0, or -1 on a pivot
 * not positive. */
static inline int backward_body(bd_work *ws, int k, int last, const double *r2, double arm, double tau, double *P,
                                double *X) {
  double *p = &ws->rec[BD_PL * k];
  const double y0 = r2[1], y1 = -r2[0];
  double mkk = ((P[0] * (y0 * y0) + P[3] * (y1 * y1)) + (P[1] * (2 * y0 * y1) + P[2] * (2 * y0))) +
               (P[4] * (2 * y1) + (P[5] + arm));
  if (!(mkk > 0)) return ws->pivot_fail = k, -1;
  double fk = X[0] * y0 + X[1] * y1 + X[2] - tau;
  double dinv = 1.0 / mkk;
  p[DINV] = dinv;
  p[FK] = fk * dinv;
  if (last) return 0;
  double Z0 = P[0] * y0 + P[1] * y1 + P[2];
  double Z1 = P[1] * y0 + P[3] * y1 + P[4];
  double Z2 = P[2] * y0 + P[4] * y1 + P[5];
  const double c = ws->cs[2 * k], s = ws->cs[2 * k + 1], rx = p[RX], ry = p[RY];
  /* V = W^T Z: shift the moment, rotate; V V^T before the pivot is known */
  double v0 = c * Z0 - s * Z1, v1 = s * Z0 + c * Z1, v2 = Z2 + rx * Z1 - ry * Z0;
  double q00 = v0 * v0, q01 = v0 * v1, q02 = v0 * v2, q11 = v1 * v1, q12 = v1 * v2, q22 = v2 * v2;
  shift_rotate(P, rx, ry, c, s);
  P[0] -= q00 * dinv; P[1] -= q01 * dinv; P[2] -= q02 * dinv;
  P[3] -= q11 * dinv; P[4] -= q12 * dinv; P[5] -= q22 * dinv;
  double w0 = v0 * dinv, w1 = v1 * dinv, w2 = v2 * dinv;
  p[V0] = w0; p[V1] = w1; p[V2] = w2;
  double x2 = X[2] + rx * X[1] - ry * X[0];
  double x0 = c * X[0] - s * X[1], x1 = s * X[0] + c * X[1];
  X[0] = x0 - w0 * fk; X[1] = x1 - w1 * fk; X[2] = x2 - w2 * fk;
  return 0;
}

/* the outward pass root -> tip (Eqs. 15-16, correction e) from the records:
 * u'_k = -(V_k . A_i + f_k) / m_kk, A_k = W_k A_i + Y_k u'_k; the root's
 * (a_1, a_2, alpha_3) is kept in ws->A for the wrench.  udot NULL: the root's
 * alone (the wrench needs no other body's) */
static void outward(const bd_model *m, bd_work *ws, int N, double *udot) {
  const double *p = &ws->rec[BD_PL * (N - 1)], *r2 = &m->r2[3 * (N - 1)];
  double ud = -p[FK];
  double A0 = r2[1] * ud, A1 = -r2[0] * ud, A2 = ud;
  ws->A[6 * (N - 1)] = A0; ws->A[6 * (N - 1) + 1] = A1; ws->A[6 * (N - 1) + 2] = A2;
  if (!udot) return;
  udot[N - 1] = ud;
  for (int k = N - 2; k >= 0; k--) {
    p = &ws->rec[BD_PL * k];
    r2 = &m->r2[3 * k];
    const double c = ws->cs[2 * k], s = ws->cs[2 * k + 1];
    ud = -((p[V0] * A0 + p[V1] * A1 + p[V2] * A2) + p[FK]);
    udot[k] = ud;
    double a0 = c * A0 + s * A1 - A2 * p[RY], a1 = -s * A0 + c * A1 + A2 * p[RX];
    A0 = a0 + r2[1] * ud;
    A1 = a1 - r2[0] * ud;
    A2 += ud;
  }
}

int bd_planar_inplane(const bd_model *m, const bd_instant *in) {
  if (!m->planar_loads) return 0;
  if (in->w[0] != 0 || in->w[1] != 0 || in->alpha[0] != 0 || in->alpha[1] != 0) return 0;
  if (in->aA[2] != 0 || in->g[2] != 0) return 0;
  return !in->thrust || (in->tip_force[2] == 0 && in->tip_torque[0] == 0 && in->tip_torque[1] == 0);
}

/* in-plane kinematics, root -> tip (Eqs. 3, 4, 7c, 8c, 13 with corrections
 * a-c, f): w^k = w^i + u_k, alpha_t^k = alpha_B, and with rho = C^T r1,
 * r^{i*k*} = rho - r2, h = a_t - g (gravity enters as an acceleration of B):
 * h^k = C^T h^i + alpha_B b3 x r^{i*k*} - |w^i|^2 rho + |w^k|^2 r2 */
static void kinematics_2d(const bd_model *m, bd_work *ws, const bd_instant *in, const double *q, const double *u) {
  const int N = in->N;
  const double al = in->alpha[2];
  double w = in->w[2], h0 = in->aA[0] - in->g[0], h1 = in->aA[1] - in->g[1];
  for (int k = N - 1; k >= 0; k--) {
    const double c = cos(q[k]), s = sin(q[k]);
    const double *r1 = bd_r1(m, k, N), *r2 = &m->r2[3 * k];
    double *p = &ws->rec[BD_PL * k];
    ws->cs[2 * k] = c;
    ws->cs[2 * k + 1] = s;
    const double px = c * r1[0] + s * r1[1], py = -s * r1[0] + c * r1[1];
    const double rx = px - r2[0], ry = py - r2[1];
    const double wk = w + u[k], wi2 = w * w, wk2 = wk * wk;
    const double t0 = c * h0 + s * h1, t1 = -s * h0 + c * h1;
    h0 = t0 - al * ry - wi2 * px + wk2 * r2[0];
    h1 = t1 + al * rx - wi2 * py + wk2 * r2[1];
    p[RX] = rx; p[RY] = ry; p[H0] = h0; p[H1] = h1;
    w = wk;
  }
}

/* in-plane backward pass, tip -> root: Eq. 9 is F* = m h - F, T*_3 = I_33 alpha_B - T_3 */
static int backward_2d(const bd_model *m, bd_work *ws, const bd_instant *in, const double *q, const double *u,
                       const double *armature, double *Pout, double *Xout) {
  const int N = in->N;
  const double al = in->alpha[2];
  double P[6] = {0}, X[3] = {0}; /* locals: registers, not reloaded after every store to ws */
  for (int k = 0; k < N; k++) {
    const double *p = &ws->rec[BD_PL * k];
    if (!m->inert[k]) {
      const double mk = m->mass[k], Izz = m->inertia[9 * k + 8], *F = &m->force[3 * k];
      P[0] += mk; P[3] += mk; P[5] += Izz;
      X[0] += mk * p[H0] - F[0];
      X[1] += mk * p[H1] - F[1];
      X[2] += Izz * al - m->torque[3 * k + 2];
    }
    if (k == 0 && in->thrust) { /* the tip thrust of a controller (docs/theory.md 12.3), body 1 */
      X[0] -= in->tip_force[0]; X[1] -= in->tip_force[1]; X[2] -= in->tip_torque[2];
    }
    if (backward_body(ws, k, k == N - 1, &m->r2[3 * k], armature ? armature[k] : 0.0,
                      hinge_torque(m, in, k, q[k], u[k]), P, X))
      return -1;
  }
  memcpy(Pout, P, sizeof P);
  memcpy(Xout, X, sizeof X);
  return 0;
}

/* three-dimensional kinematics, root -> tip (Eqs. 3-8 with corrections a-c, f) */
static void kinematics_3d(const bd_model *m, bd_work *ws, const bd_instant *in, const double *q, const double *u) {
  const double *wi = in->w, *alti = in->alpha, *ati = in->aA, *gi = in->g;
  for (int k = in->N - 1; k >= 0; k--) {
    double c = cos(q[k]), s = sin(q[k]);
    double *wk = &ws->w[3 * k], *alt = &ws->alt[3 * k], *at = &ws->at[3 * k], *g = &ws->g[3 * k];
    const double *r1 = bd_r1(m, k, in->N), *r2 = &m->r2[3 * k];
    double *p = &ws->rec[BD_PL * k];
    ws->cs[2 * k] = c;
    ws->cs[2 * k + 1] = s;
    wk[0] = c * wi[0] + s * wi[1]; wk[1] = -s * wi[0] + c * wi[1]; wk[2] = wi[2] + u[k]; /* Eq. 4 */
    alt[0] = c * alti[0] + s * alti[1] + u[k] * wk[1];                /* Eq. 7c */
    alt[1] = -s * alti[0] + c * alti[1] - u[k] * wk[0];
    alt[2] = alti[2];
    double pp[3], t[3];                                               /* Eq. 8c */
    v3_copy(pp, ati);
    v3_addcross(pp, alti, r1);
    v3_cross(t, wi, r1);
    v3_addcross(pp, wi, t);
    at[0] = c * pp[0] + s * pp[1]; at[1] = -s * pp[0] + c * pp[1]; at[2] = pp[2];
    v3_subcross(at, alt, r2);
    v3_cross(t, wk, r2);
    v3_subcross(at, wk, t);
    g[0] = c * gi[0] + s * gi[1]; g[1] = -s * gi[0] + c * gi[1]; g[2] = gi[2];
    p[RX] = c * r1[0] + s * r1[1] - r2[0];                            /* Eq. 13 */
    p[RY] = -s * r1[0] + c * r1[1] - r2[1];
    wi = wk; alti = alt; ati = at; gi = g;
  }
}

/* three-dimensional backward pass: the in-plane part through backward_body,
 * the out-of-plane wrench (F_3, T_1, T_2), which no hinge takes, summed and
 * moved along in Xo */
static int backward_3d(const bd_model *m, bd_work *ws, const bd_instant *in, const double *q, const double *u,
                       const double *armature, double *Pout, double *Xout, double *Xo) {
  const int N = in->N;
  double P[6] = {0}, X[3] = {0};
  for (int k = 0; k < N; k++) {
    if (!m->inert[k]) {
      const double mk = m->mass[k], *I = &m->inertia[9 * k], *wk = &ws->w[3 * k], *al = &ws->alt[3 * k];
      const double *at = &ws->at[3 * k], *g = &ws->g[3 * k], *F = &m->force[3 * k], *T = &m->torque[3 * k];
      P[0] += mk; P[3] += mk; P[5] += I[8];
      double Iw[3], Ia[3], Tq[3];
      m3_mulv(Iw, I, wk);
      m3_mulv(Ia, I, al);
      v3_cross(Tq, wk, Iw);
      X[0] += mk * (at[0] - g[0]) - F[0];
      X[1] += mk * (at[1] - g[1]) - F[1];
      X[2] += Ia[2] - T[2] + Tq[2];
      Xo[0] += mk * (at[2] - g[2]) - F[2];
      Xo[1] += Ia[0] - T[0] + Tq[0];
      Xo[2] += Ia[1] - T[1] + Tq[1];
    }
    if (k == 0 && in->thrust) { /* the tip thrust of a controller (docs/theory.md 12.3), body 1 */
      X[0] -= in->tip_force[0]; X[1] -= in->tip_force[1]; X[2] -= in->tip_torque[2];
      Xo[0] -= in->tip_force[2]; Xo[1] -= in->tip_torque[0]; Xo[2] -= in->tip_torque[1];
    }
    if (backward_body(ws, k, k == N - 1, &m->r2[3 * k], armature ? armature[k] : 0.0,
                      hinge_torque(m, in, k, q[k], u[k]), P, X))
      return -1;
    if (k == N - 1) break;
    /* Eq. 14b out of plane: T_{1,2} += (r x F_3 b3)_{1,2}, then rotate */
    const double *p = &ws->rec[BD_PL * k], c = ws->cs[2 * k], s = ws->cs[2 * k + 1];
    double t0 = Xo[1] + p[RY] * Xo[0], t1 = Xo[2] - p[RX] * Xo[0];
    Xo[1] = c * t0 - s * t1;
    Xo[2] = s * t0 + c * t1;
  }
  memcpy(Pout, P, sizeof P);
  memcpy(Xout, X, sizeof X);
  return 0;
}

int bd_planar_accel(const bd_model *m, bd_work *ws, const bd_instant *in, const double *q, const double *u,
                    const double *armature, double *udot) {
  const int N = in->N;
  double P[6] = {0}, X[3] = {0}, Xo[3] = {0}; /* P planar 3x3; X in plane, Xo = (F_3, T_1, T_2) */
  if (bd_planar_inplane(m, in)) {
    kinematics_2d(m, ws, in, q, u);
    if (backward_2d(m, ws, in, q, u, armature, P, X)) return -1;
  } else {
    kinematics_3d(m, ws, in, q, u);
    if (backward_3d(m, ws, in, q, u, armature, P, X, Xo)) return -1;
  }
  outward(m, ws, N, udot); /* Eqs. 15-16, correction e */
  /* root wrench: in plane P A + X, out of plane Xo alone (decoupled, A = 0 there) */
  const int k = N - 1;
  const double *An = &ws->A[6 * k], *r2 = &m->r2[3 * k];
  double F[3], T[3];
  F[0] = X[0] + P[0] * An[0] + P[1] * An[1] + P[2] * An[2];
  F[1] = X[1] + P[1] * An[0] + P[3] * An[1] + P[4] * An[2];
  F[2] = Xo[0];
  T[0] = Xo[1];
  T[1] = Xo[2];
  T[2] = X[2] + P[2] * An[0] + P[4] * An[1] + P[5] * An[2];
  v3_subcross(T, r2, F);
  double c = ws->cs[2 * k], s = ws->cs[2 * k + 1];
  ws->root_force[0] = c * F[0] - s * F[1];
  ws->root_force[1] = s * F[0] + c * F[1];
  ws->root_force[2] = F[2];
  ws->root_moment[0] = c * T[0] - s * T[1];
  ws->root_moment[1] = s * T[0] + c * T[1];
  ws->root_moment[2] = T[2];
  return 0;
}

int bd_planar_factor(const bd_model *m, bd_work *ws, const bd_instant *in, const double *q, const double *armature) {
  const int N = in->N;
  for (int k = N - 1; k >= 0; k--) {
    double c = cos(q[k]), s = sin(q[k]), *p = &ws->rec[BD_PL * k];
    const double *r1 = bd_r1(m, k, N), *r2 = &m->r2[3 * k];
    ws->cs[2 * k] = c;
    ws->cs[2 * k + 1] = s;
    p[RX] = c * r1[0] + s * r1[1] - r2[0];
    p[RY] = -s * r1[0] + c * r1[1] - r2[1];
  }
  double P[6] = {0}, X[3] = {0};
  for (int k = 0; k < N; k++) {
    if (!m->inert[k]) { P[0] += m->mass[k]; P[3] += m->mass[k]; P[5] += m->inertia[9 * k + 8]; }
    if (backward_body(ws, k, k == N - 1, &m->r2[3 * k], armature ? armature[k] : 0.0, 0.0, P, X)) return -1;
  }
  return 0;
}

void bd_planar_solve(const bd_model *m, bd_work *ws, int N, const double *tau, double *x) {
  double X[3] = {0, 0, 0};
  for (int k = 0; k < N; k++) {
    const double *r2 = &m->r2[3 * k];
    double *p = &ws->rec[BD_PL * k];
    double fk = X[0] * r2[1] - X[1] * r2[0] + X[2] - tau[k];
    p[FK] = fk * p[DINV];
    if (k == N - 1) break;
    const double c = ws->cs[2 * k], s = ws->cs[2 * k + 1], rx = p[RX], ry = p[RY];
    double x2 = X[2] + rx * X[1] - ry * X[0];
    double x0 = c * X[0] - s * X[1], x1 = s * X[0] + c * X[1];
    X[0] = x0 - p[V0] * fk; X[1] = x1 - p[V1] * fk; X[2] = x2 - p[V2] * fk;
  }
  outward(m, ws, N, x);
}
