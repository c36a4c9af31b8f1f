/* The free-floating base (base.dynamics: free; docs/theory.md 13).
 *
 * B is a rigid body; the beam's order-n passes run at zero base acceleration
 * (the chain's root wrench is then affine in B's acceleration), the root body
 * is articulated once more through the root hinge (Eqs. 12a-b, 14a-b at
 * k = N, the hinge's inboard body being B), the result is moved from A to O
 * and the segment OA (rho d, the smooth root) and B itself are added: that
 * 6x6 (planar: 3x3) system gives (a_O, alpha_B), and the outward pass carries
 * it through the chain.  O(N), no allocation.  A tree of chains on B adds
 * each chain's articulated inertia and bias at O before the solve. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "boomdyn.h"
#include "freebase.h"
#include "linalg.h"

static int is_planar(const bd_model *m) { return m->nbase == 6; }

/* in-plane rows of the 6-vectors (a_1, a_2, a_3, alpha_1, alpha_2, alpha_3), and all six */
const int BD_FB_PLANE[3] = {0, 1, 5};
const int BD_FB_ALL[6] = {0, 1, 2, 3, 4, 5};

void bd_freebase_initial(const bd_model *m, double *xb) {
  const bd_base_free_spec *f = &m->fb;
  if (f->nstate == m->nbase) { /* base.initial.state: a restart's, exactly */
    memcpy(xb, f->state, (size_t)m->nbase * sizeof(double));
    return;
  }
  if (is_planar(m)) {
    xb[0] = 0.0;
    xb[1] = f->r0[0];
    xb[2] = f->r0[1];
    xb[3] = f->omega0[2];
    xb[4] = f->v0[0];
    xb[5] = f->v0[1];
    return;
  }
  xb[0] = 1.0;
  xb[1] = xb[2] = xb[3] = 0.0;
  for (int i = 0; i < 3; i++) {
    xb[4 + i] = f->r0[i];
    xb[7 + i] = f->omega0[i];
    xb[10 + i] = f->v0[i];
  }
}

/* R(e) of the normalized quaternion e (scalar first): B's rotation from C_NB0 */
static void quat_matrix(const double *e4, double *R) {
  double n = sqrt(e4[0] * e4[0] + e4[1] * e4[1] + e4[2] * e4[2] + e4[3] * e4[3]);
  double a = e4[0] / n, b = e4[1] / n, c = e4[2] / n, d = e4[3] / n;
  R[0] = 1 - 2 * (c * c + d * d); R[1] = 2 * (b * c - a * d);     R[2] = 2 * (b * d + a * c);
  R[3] = 2 * (b * c + a * d);     R[4] = 1 - 2 * (b * b + d * d); R[5] = 2 * (c * d - a * b);
  R[6] = 2 * (b * d - a * c);     R[7] = 2 * (c * d + a * b);     R[8] = 1 - 2 * (b * b + c * c);
}

void bd_fb_attitude(int planar, const double *C_NB0, const double *xb, double C_NB[9]) {
  double R[9];
  if (planar) { /* planar: in B's basis at the start (docs/theory.md 13.3) */
    static const double b3[3] = {0, 0, 1};
    m3_rot(C_NB, b3, xb[0]);
    return;
  }
  quat_matrix(xb, R);
  m3_mul(C_NB, C_NB0, R);
}

void bd_freebase_attitude(const bd_model *m, const double *xb, double C_NB[9]) {
  bd_fb_attitude(is_planar(m), m->C_NB0, xb, C_NB);
}

void bd_fb_velocity(int planar, const double *xb, double w[3], double vO[3]) {
  if (planar) {
    v3_set(w, 0, 0, xb[3]);
    v3_set(vO, xb[4], xb[5], 0);
  } else {
    v3_copy(w, xb + 7);
    v3_copy(vO, xb + 10);
  }
}

void bd_fb_quat_unit(double *e) {
  double n = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2] + e[3] * e[3]);
  for (int i = 0; i < 4; i++) e[i] /= n;
}

void bd_fb_pose(int planar, const double *xb, double att[4], double pos[3]) {
  if (planar) {
    att[0] = xb[0];
    att[1] = att[2] = att[3] = 0.0;
    v3_set(pos, xb[1], xb[2], 0);
  } else {
    for (int i = 0; i < 4; i++) att[i] = xb[i];
    bd_fb_quat_unit(att);
    v3_copy(pos, xb + 4);
  }
}

void bd_freebase_instant(const bd_model *m, const double *xb, bd_instant *in) {
  bd_fb_velocity(is_planar(m), xb, in->w, in->vO);
  v3_set(in->alpha, 0, 0, 0);
  v3_set(in->aO, 0, 0, 0);
  v3_set(in->g, 0, 0, 0);
  bd_instant_anchor(m, in);
}

void bd_fb_skew(double *S, const double *v) {
  S[0] = 0;     S[1] = -v[2]; S[2] = v[1];
  S[3] = v[2];  S[4] = 0;     S[5] = -v[0];
  S[6] = -v[1]; S[7] = v[0];  S[8] = 0;
}

/* P <- T^T P T, X <- T^T X with T = [[E, -r~], [0, E]]: the force and moment
 * at the outboard point moved to a point r before it (Eqs. 13, 14) */
void bd_fb_shift6(double *P, double *X, const double *r) {
  double T[36] = {0}, R[9], Q[36];
  bd_fb_skew(R, r);
  for (int i = 0; i < 6; i++) T[7 * i] = 1.0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) T[6 * i + 3 + j] = -R[3 * i + j];
  for (int i = 0; i < 6; i++) /* Q = P T */
    for (int j = 0; j < 6; j++) {
      double a = 0;
      for (int k = 0; k < 6; k++) a += P[6 * i + k] * T[6 * k + j];
      Q[6 * i + j] = a;
    }
  for (int i = 0; i < 6; i++) /* P = T^T Q */
    for (int j = 0; j < 6; j++) {
      double a = 0;
      for (int k = 0; k < 6; k++) a += T[6 * k + i] * Q[6 * k + j];
      P[6 * i + j] = a;
    }
  v3_addcross(X + 3, r, X);
}

/* P <- R P R^T, X <- R X with R = diag(C, C) */
void bd_fb_rotate6(double *P, double *X, const double *C) {
  double Q[36];
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) {
      int bi = i / 3 * 3, ii = i % 3;
      double v = 0;
      for (int k = 0; k < 3; k++) v += C[3 * ii + k] * P[6 * (bi + k) + j];
      Q[6 * i + j] = v;
    }
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) {
      int bj = j / 3 * 3, jj = j % 3;
      double v = 0;
      for (int k = 0; k < 3; k++) v += Q[6 * i + bj + k] * C[3 * jj + k];
      P[6 * i + j] = v;
    }
  double t[3];
  v3_copy(t, X); m3_mulv(X, C, t);
  v3_copy(t, X + 3); m3_mulv(X + 3, C, t);
}

/* C_ik of the root body (maps its basis to B's): the general passes' (a free
 * base and a tree on a free B take them: basebody.c, bd_tree_check) */
static void root_rotation(const bd_work *ws, int k, double *C) { memcpy(C, &ws->C[9 * k], 9 * sizeof(double)); }

/* Solve the symmetric positive definite system P a = b on the rows idx
 * (n of them) by Cholesky; the other entries of a are zero.  0, or -1. */
int bd_fb_spd_solve(const double *P, const double *b, const int *idx, int n, double *a) {
  double L[36], y[6];
  for (int i = 0; i < n; i++)
    for (int j = 0; j <= i; j++) {
      double s = P[6 * idx[i] + idx[j]];
      for (int k = 0; k < j; k++) s -= L[6 * i + k] * L[6 * j + k];
      if (i == j) {
        if (!(s > 0)) return -1;
        L[6 * i + i] = sqrt(s);
      } else {
        L[6 * i + j] = s / L[6 * j + j];
      }
    }
  for (int i = 0; i < n; i++) {
    double s = b[idx[i]];
    for (int k = 0; k < i; k++) s -= L[6 * i + k] * y[k];
    y[i] = s / L[6 * i + i];
  }
  for (int i = n - 1; i >= 0; i--) {
    double s = y[i];
    for (int k = i + 1; k < n; k++) s -= L[6 * k + i] * y[k];
    y[i] = s / L[6 * i + i];
  }
  memset(a, 0, 6 * sizeof(double));
  for (int i = 0; i < n; i++) a[idx[i]] = y[i];
  return 0;
}

/* The outward pass (Eqs. 15-16, correction e) of the base's acceleration
 * alone: A = (a_A, alpha_B) at A, B basis, through the stored Z_k, 1/m_kk,
 * rotations and shifts; adds each u'_k it gives to udot.  dA: the root body's
 * part of its acceleration, [6] at N*, N basis (for the root wrench). */
static void outward_base(const bd_work *ws, int N, const double *A0, double *udot, double *dA) {
  double A[6];
  memcpy(A, A0, sizeof A);
  for (int k = N - 1; k >= 0; k--) {
    const double *r = &ws->rik[3 * k], *Z = &ws->Z[6 * k], *C = &ws->C[9 * k], *Y = &ws->Y[6 * k];
    double Ah[6];
    m3_tmulv(Ah + 3, C, A + 3);
    m3_tmulv(Ah, C, A);
    v3_addcross(Ah, Ah + 3, r);
    double za = 0;
    for (int j = 0; j < 6; j++) za += Z[j] * Ah[j];
    const double ud = -za * ws->dinv[k];
    for (int j = 0; j < 6; j++) Ah[j] += Y[j] * ud;
    udot[k] += ud;
    memcpy(A, Ah, sizeof A);
    if (k == N - 1) memcpy(dA, Ah, sizeof Ah);
  }
}

void bd_fb_rates(int planar, const double *C_NB0, const double *xb, const double *acc, double *xbdot) {
  double C[9];
  bd_fb_attitude(planar, C_NB0, xb, C);
  if (planar) {
    double w = xb[3], v1 = xb[4], v2 = xb[5];
    xbdot[0] = w;
    xbdot[1] = C[0] * v1 + C[1] * v2;
    xbdot[2] = C[3] * v1 + C[4] * v2;
    xbdot[3] = acc[5];
    xbdot[4] = acc[0] + w * v2; /* dv/dt in B: a_O - w x v */
    xbdot[5] = acc[1] - w * v1;
    return;
  }
  const double *e = xb, *w = xb + 7, *v = xb + 10;
  /* e' = e (x) (0, w) / 2: the quaternion of a body-basis rate */
  xbdot[0] = -0.5 * (e[1] * w[0] + e[2] * w[1] + e[3] * w[2]);
  xbdot[1] = 0.5 * (e[0] * w[0] + e[2] * w[2] - e[3] * w[1]);
  xbdot[2] = 0.5 * (e[0] * w[1] + e[3] * w[0] - e[1] * w[2]);
  xbdot[3] = 0.5 * (e[0] * w[2] + e[1] * w[1] - e[2] * w[0]);
  m3_mulv(xbdot + 4, C, v);
  v3_copy(xbdot + 7, acc + 3);
  double wv[3];
  v3_cross(wv, w, v);
  for (int i = 0; i < 3; i++) xbdot[10 + i] = acc[i] - wv[i];
}

void bd_freebase_rates(const bd_model *m, const double *xb, const double *acc, double *xbdot) {
  bd_fb_rates(is_planar(m), m->C_NB0, xb, acc, xbdot);
}

int bd_fb_chain_articulate(const bd_model *m, bd_work *ws, const bd_instant *in, const double *q, const double *u,
                           double *udot, double *P, double *X) {
  const int N = in->N, k = N - 1;
  /* the chain at zero base acceleration: P_N, X_N, and every Z_k, f_k, 1/m_kk */
  if (bd_ordern_accel(m, ws, in, q, u, NULL, udot)) return -1;
  double Cr[9];
  const double *Zr = &ws->Z[6 * k];
  /* Eqs. 12a-b at k = N: the root hinge articulated */
  const double di = ws->dinv[k], fk = ws->f[k];
  for (int i = 0; i < 6; i++) {
    for (int j = 0; j < 6; j++) P[6 * i + j] = ws->root_P[6 * i + j] - Zr[i] * Zr[j] * di;
    X[i] = ws->root_X[i] - Zr[i] * fk * di;
  }
  /* Eq. 14 through W_N: to A (the root hinge's inboard point), B basis */
  bd_fb_shift6(P, X, &ws->rik[3 * k]);
  root_rotation(ws, k, Cr);
  bd_fb_rotate6(P, X, Cr);
  /* from A to O, r = d e */
  const double *e = m->anchor_dir;
  double rOA[3] = {in->d * e[0], in->d * e[1], in->d * e[2]};
  bd_fb_shift6(P, X, rOA);
  /* the segment OA: rho d rigid in B, moving out at d' (docs/theory.md 5.4), and
   * the recoil rho d'^2 e of the material it takes from B at O */
  const double *w = in->w;
  if (m->smooth) {
    double d = in->d, i0 = m->rho * d, i1 = i0 * d / 2.0, i2 = i0 * d * d / 3.0, E[9], EE[9];
    double we[3], a0[3], a1[3], sm[3];
    bd_fb_skew(E, e);
    m3_mul(EE, E, E);
    v3_cross(we, w, e);
    v3_cross(a1, w, we);
    for (int c = 0; c < 3; c++) a0[c] = 2.0 * in->dd * we[c] + in->ddd * e[c];
    for (int i = 0; i < 3; i++) {
      P[7 * i] += i0;
      for (int j = 0; j < 3; j++) {
        P[6 * i + 3 + j] -= i1 * E[3 * i + j];
        P[6 * (3 + i) + j] += i1 * E[3 * i + j];
        P[6 * (3 + i) + 3 + j] -= i2 * EE[3 * i + j];
      }
      X[i] += i0 * a0[i] + i1 * a1[i] + m->rho * in->dd * in->dd * e[i];
      sm[i] = i1 * a0[i] + i2 * a1[i];
    }
    v3_addcross(X + 3, e, sm);
  }
  return 0;
}

void bd_fb_chain_outward(const bd_model *m, bd_work *ws, bd_instant *in, const double *a, double *udot) {
  const int N = in->N, k = N - 1;
  const double *e = m->anchor_dir;
  double rOA[3] = {in->d * e[0], in->d * e[1], in->d * e[2]}, Cr[9];
  root_rotation(ws, k, Cr);
  /* the outward pass from (a_A, alpha_B) */
  double A0[6], dA[6];
  memcpy(A0, a, sizeof A0);
  v3_addcross(A0, a + 3, rOA);
  outward_base(ws, N, A0, udot, dA);
  /* the root wrench of the whole motion: P_N dA added, moved to the hinge, in B */
  {
    double Fd[3], Td[3], t2[3];
    for (int i = 0; i < 3; i++) {
      Fd[i] = Td[i] = 0;
      for (int j = 0; j < 6; j++) {
        Fd[i] += ws->root_P[6 * i + j] * dA[j];
        Td[i] += ws->root_P[6 * (3 + i) + j] * dA[j];
      }
    }
    v3_subcross(Td, &m->r2[3 * k], Fd);
    m3_mulv(t2, Cr, Fd);
    for (int i = 0; i < 3; i++) ws->root_force[i] += t2[i];
    m3_mulv(t2, Cr, Td);
    for (int i = 0; i < 3; i++) ws->root_moment[i] += t2[i];
  }
  v3_copy(in->aO, a);
  v3_copy(in->alpha, a + 3);
  bd_instant_anchor(m, in);
}

void bd_fb_base_system(double *P, const double *X, double MR, const double *s, const double *J, const double *w,
                       const double *com, const double *F, double *T, double *b) {
  double S[9], t1[3];
  bd_fb_skew(S, s);
  for (int i = 0; i < 3; i++) {
    P[7 * i] += MR;
    for (int j = 0; j < 3; j++) {
      P[6 * i + 3 + j] -= S[3 * i + j];
      P[6 * (3 + i) + j] += S[3 * i + j];
      P[6 * (3 + i) + 3 + j] += J[3 * i + j];
    }
  }
  v3_addcross(T, com, F);
  v3_cross(t1, w, s);
  for (int i = 0; i < 3; i++) b[i] = F[i] - X[i];
  v3_subcross(b, w, t1);
  m3_mulv(t1, J, w);
  for (int i = 0; i < 3; i++) b[3 + i] = T[i] - X[3 + i];
  v3_subcross(b + 3, w, t1);
}

void bd_fb_body_momentum(double mk, const double *I, const double *C, const double *r, const double *v,
                         const double *wa, double *p, double *S, double *HO) {
  double IC[9], Jk[9], t[3], t2[3];
  for (int c = 0; c < 3; c++) {
    p[c] += mk * v[c];
    S[c] += mk * r[c];
  }
  for (int i = 0; i < 3; i++) /* J_k = C I C^T */
    for (int j = 0; j < 3; j++) IC[3 * i + j] = I[3 * i] * C[3 * j] + I[3 * i + 1] * C[3 * j + 1] + I[3 * i + 2] * C[3 * j + 2];
  m3_mul(Jk, C, IC);
  v3_cross(t, r, v);
  m3_mulv(t2, Jk, wa);
  for (int c = 0; c < 3; c++) HO[c] += mk * t[c] + t2[c];
}

int bd_freebase_accel(const bd_model *m, bd_work *ws, bd_instant *in, const double *q, const double *u,
                      const double *xb, double *udot, double *xbdot, double *acc) {
  const int pl = is_planar(m);
  double P[36], X[6];
  if (bd_fb_chain_articulate(m, ws, in, q, u, udot, P, X)) return -1;
  const double *w = in->w;
  /* B with its stowed material: mass M_R, first moment s and inertia J about O */
  double s[3], J[9], F[3], T[3], b[6], a[6];
  bd_freebase_moments(m, s, J);
  bd_freebase_load(m, in->t, F, T);
  for (int c = 0; c < 3; c++) { F[c] += in->fb_force[c]; T[c] += in->fb_torque[c]; } /* a controller's (13.10) */
  bd_fb_base_system(P, X, bd_freebase_mass(m, in), s, J, w, m->fb.com, F, T, b);
  if (bd_fb_spd_solve(P, b, pl ? BD_FB_PLANE : BD_FB_ALL, pl ? 3 : 6, a)) return ws->pivot_fail = in->N - 1, -1;
  bd_fb_chain_outward(m, ws, in, a, udot);
  if (acc) memcpy(acc, a, sizeof a);
  if (xbdot) bd_freebase_rates(m, xb, a, xbdot);
  return 0;
}

void bd_fb_momenta_in_N(int planar, const double *C_NB0, const double *xb, const double *S, double MT,
                        const double *pB, const double *HO, double p[3], double H[3], double rG[3]) {
  double g[3], HG[3], C[9];
  for (int c = 0; c < 3; c++) g[c] = S[c] / MT;
  v3_copy(HG, HO);
  v3_subcross(HG, g, pB); /* H_G = H_O - r_OG x p */
  bd_fb_attitude(planar, C_NB0, xb, C);
  m3_mulv(p, C, pB);
  m3_mulv(H, C, HG);
  m3_mulv(rG, C, g);
  if (planar) { /* the plane's rows only: the others take B's constraint to the plane */
    H[0] = H[1] = 0;
    p[2] = 0;
    rG[0] += xb[1];
    rG[1] += xb[2];
  } else {
    for (int c = 0; c < 3; c++) rG[c] += xb[4 + c];
  }
}

void bd_freebase_momentum(const bd_model *m, const bd_instant *in, const double *q, const double *u,
                          const double *xb, double *work, double p[3], double H[3], double rG[3],
                          double *mass) {
  const int N = in->N;
  double *pos = work, *vel = work + 3 * N, *om = work + 6 * N, *CB = work + 9 * N;
  bd_chain_velocities(m, in, q, u, pos, vel, om, CB);
  const double *w = in->w, *vO = in->vO, *e = m->anchor_dir;
  double s[3], J[9], pB[3], S[3], HO[3], t[3], t2[3];
  bd_freebase_moments(m, s, J);
  double MT = bd_freebase_mass(m, in);
  /* B: p = M_R v_O + w x s, H_O = s x v_O + J w */
  v3_cross(pB, w, s);
  for (int c = 0; c < 3; c++) { pB[c] += MT * vO[c]; S[c] = s[c]; }
  v3_cross(HO, s, vO);
  m3_mulv(t, J, w);
  for (int c = 0; c < 3; c++) HO[c] += t[c];
  if (m->smooth) { /* OA: rho d from O along e, moving out at d' */
    double d = in->d, i0 = m->rho * d, i1 = i0 * d / 2.0, i2 = i0 * d * d / 3.0, we[3];
    v3_cross(we, w, e);
    for (int c = 0; c < 3; c++) {
      pB[c] += i0 * (vO[c] + in->dd * e[c]) + i1 * we[c];
      S[c] += i1 * e[c];
    }
    MT += i0;
    v3_cross(t, e, vO);
    v3_cross(t2, e, we);
    for (int c = 0; c < 3; c++) HO[c] += i1 * t[c] + i2 * t2[c];
  }
  for (int k = 0; k < N; k++) { /* the chain's bodies */
    const double mk = m->mass[k], *pk = &pos[3 * k];
    double v[3], wa[3];
    v3_cross(v, w, pk);
    for (int c = 0; c < 3; c++) {
      v[c] += vO[c] + vel[3 * k + c];
      wa[c] = w[c] + om[3 * k + c];
    }
    MT += mk;
    bd_fb_body_momentum(mk, &m->inertia[9 * k], &CB[9 * k], pk, v, wa, pB, S, HO);
  }
  bd_fb_momenta_in_N(is_planar(m), m->C_NB0, xb, S, MT, pB, HO, p, H, rG);
  if (mass) *mass = MT;
}

void bd_freebase_observe(const bd_model *m, const bd_instant *in, const double *y, const double *xb, double *work,
                         struct bd_obs *ob) {
  const int N = in->N;
  double mass, C[9], s[3], J[9], t[3], b3[3];
  bd_freebase_momentum(m, in, y, y + N, xb, work, ob->momentum, ob->angmom, ob->com, &mass);
  bd_freebase_attitude(m, xb, C);
  v3_copy(ob->base_w, in->w);
  bd_fb_pose(is_planar(m), xb, ob->base_att, ob->base_pos);
  ob->spin_rpm = in->w[2] * 60.0 / (2.0 * M_PI);
  b3[0] = C[2]; b3[1] = C[5]; b3[2] = C[8];
  double hn = v3_norm(ob->angmom);
  ob->nutation = hn > 0 ? acos(fmax(-1.0, fmin(1.0, v3_dot(b3, ob->angmom) / hn))) : 0.0;
  /* B alone: p = M_R v_O + w x s, H_O = s x v_O + J w, T = (M_R v_O^2 + 2 v_O . (w x s) + w . J w) / 2 */
  bd_freebase_moments(m, s, J);
  const double *w = in->w, *vO = in->vO, MR = bd_freebase_mass(m, in);
  double pb[3], Jw[3], hb[3];
  v3_cross(pb, w, s);
  for (int c = 0; c < 3; c++) pb[c] += MR * vO[c];
  m3_mulv(Jw, J, w);
  v3_cross(hb, s, vO);
  for (int c = 0; c < 3; c++) hb[c] += Jw[c];
  v3_cross(t, w, s);
  double T = 0.5 * (MR * v3_dot(vO, vO) + 2.0 * v3_dot(vO, t) + v3_dot(w, Jw));
  if (m->smooth) { /* OA: (rho/2) int_0^d |v_O + d' e + x w x e|^2 dx */
    const double *e = m->anchor_dir;
    double d = in->d, v0[3], we[3];
    v3_cross(we, w, e);
    for (int c = 0; c < 3; c++) v0[c] = vO[c] + in->dd * e[c];
    T += 0.5 * m->rho * (d * v3_dot(v0, v0) + d * d * v3_dot(v0, we) + d * d * d / 3.0 * v3_dot(we, we));
  }
  ob->base_energy = T;
  ob->p_scale = v3_norm(pb);
  ob->h_scale = v3_norm(hb);
}

/* the base's velocity components in xb: planar (v1, v2, w3), spatial (v, w) */
static int vel_index(int planar, int j) {
  static const int pl[3] = {4, 5, 3}, sp[6] = {10, 11, 12, 7, 8, 9};
  return planar ? pl[j] : sp[j];
}

int bd_fb_conserve(int planar, void (*rows)(void *ctx, const double *xb, double *f), void *ctx, double *xb,
                   const double p0[3], const double H0[3], double *dv, double *dw) {
  const int n = planar ? 3 : 6, nb = planar ? 6 : 13;
  double f0[6], A[36], b[6], x[6], y[13], fj[6];
  rows(ctx, xb, f0);
  for (int j = 0; j < n; j++) { /* the rows are affine in the base's velocities: their columns exactly */
    memcpy(y, xb, (size_t)nb * sizeof(double));
    y[vel_index(planar, j)] += 1.0;
    rows(ctx, y, fj);
    for (int i = 0; i < n; i++) A[n * i + j] = fj[i] - f0[i];
  }
  if (n == 3) { b[0] = p0[0] - f0[0]; b[1] = p0[1] - f0[1]; b[2] = H0[2] - f0[2]; }
  else for (int c = 0; c < 3; c++) { b[c] = p0[c] - f0[c]; b[3 + c] = H0[c] - f0[3 + c]; }
  /* Gaussian elimination with partial pivoting */
  for (int k = 0; k < n; k++) {
    int piv = k;
    for (int i = k + 1; i < n; i++) if (fabs(A[n * i + k]) > fabs(A[n * piv + k])) piv = i;
    if (!(fabs(A[n * piv + k]) > 0)) return -1;
    if (piv != k) {
      for (int j = 0; j < n; j++) { double t = A[n * k + j]; A[n * k + j] = A[n * piv + j]; A[n * piv + j] = t; }
      double t = b[k]; b[k] = b[piv]; b[piv] = t;
    }
    for (int i = k + 1; i < n; i++) {
      double l = A[n * i + k] / A[n * k + k];
      for (int j = k; j < n; j++) A[n * i + j] -= l * A[n * k + j];
      b[i] -= l * b[k];
    }
  }
  for (int i = n - 1; i >= 0; i--) {
    double t = b[i];
    for (int j = i + 1; j < n; j++) t -= A[n * i + j] * x[j];
    x[i] = t / A[n * i + i];
  }
  double sv = 0, sw = 0;
  for (int j = 0; j < n; j++) {
    xb[vel_index(planar, j)] += x[j];
    if (n == 3 ? j < 2 : j < 3) sv += x[j] * x[j];
    else sw += x[j] * x[j];
  }
  if (dv) *dv = sqrt(sv);
  if (dw) *dw = sqrt(sw);
  return 0;
}

/* the momenta of one beam on a free base as rows (planar: p1, p2, H3) */
typedef struct rows_ctx {
  const bd_model *m;
  const bd_instant *in;
  const double *q, *u;
  double *work;
} rows_ctx;

static void momentum_rows(void *ctx, const double *xb, double *f) {
  const rows_ctx *c = ctx;
  bd_instant in = *c->in;
  double p[3], H[3], rG[3];
  bd_freebase_instant(c->m, xb, &in);
  bd_freebase_momentum(c->m, &in, c->q, c->u, xb, c->work, p, H, rG, NULL);
  bd_fb_momentum_rows(is_planar(c->m), p, H, f);
}

void bd_fb_momentum_rows(int planar, const double p[3], const double H[3], double *f) {
  if (planar) { f[0] = p[0]; f[1] = p[1]; f[2] = H[2]; return; }
  for (int c = 0; c < 3; c++) { f[c] = p[c]; f[3 + c] = H[c]; }
}

int bd_freebase_conserve(const bd_model *m, const bd_instant *in, const double *q, const double *u, double *xb,
                         double *work, const double p0[3], const double H0[3], double *dv, double *dw) {
  rows_ctx c = {m, in, q, u, work};
  return bd_fb_conserve(is_planar(m), momentum_rows, &c, xb, p0, H0, dv, dw);
}
