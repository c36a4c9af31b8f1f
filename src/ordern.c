/* The order-n right-hand side: Rosenthal's recursion as corrected in the paper
 * ("Order-n Algorithm") and in docs/theory.md 3 (corrections: 3.6).  Three passes over the
 * chain, O(N), no allocation: kinematics root -> tip, articulated inertia and
 * bias tip -> root, accelerations root -> tip.  Everything in body bases. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "boomdyn.h"
#include "hinge.h"
#include "linalg.h"
#include "ordern_axis.h"
#include "ordern_planar.h"

_Static_assert(BD_PL <= BD_REC, "one record array serves both fast paths");

/* the arrays of the general passes (g), of the planar ones' 3-D kinematics
 * (k3), the root's acceleration (a) and the fast passes' record of rec doubles */
static bd_work *work_alloc(int nmax, int g, int k3, int a, int rec) {
  bd_work *w = calloc(1, sizeof *w);
  if (!w) return NULL;
  size_t n = (size_t)(nmax > 0 ? nmax : 1);
  w->nmax = nmax;
  int bad = !(w->cs = malloc(2 * n * sizeof(double))) || !(w->rec = malloc((size_t)rec * n * sizeof(double)));
  if (g || k3)
    bad |= !(w->w = malloc(3 * n * sizeof(double))) || !(w->at = malloc(3 * n * sizeof(double))) ||
           !(w->alt = malloc(3 * n * sizeof(double))) || !(w->g = malloc(3 * n * sizeof(double)));
  if (g || a) bad |= !(w->A = malloc(6 * n * sizeof(double)));
  if (g)
    bad |= !(w->C = malloc(9 * n * sizeof(double))) || !(w->rik = malloc(3 * n * sizeof(double))) ||
           !(w->Y = malloc(6 * n * sizeof(double))) || !(w->Z = malloc(6 * n * sizeof(double))) ||
           !(w->dinv = malloc(n * sizeof(double))) || !(w->f = malloc(n * sizeof(double)));
  if (bad) {
    bd_work_free(w);
    return NULL;
  }
  return w;
}

bd_work *bd_work_alloc(int nmax) { return work_alloc(nmax, 1, 1, 1, BD_REC); }

bd_work *bd_work_alloc_for(const bd_model *m, int nmax, int factors) {
  if (m->force_general) return bd_work_alloc(nmax);
  if (m->planar) return work_alloc(nmax, 0, !factors, 1, BD_PL); /* the solve's outward pass keeps the root's A */
  if (m->axes && !factors) return work_alloc(nmax, 0, 0, 0, BD_REC);
  return bd_work_alloc(nmax); /* the factors of a body-axis chain are the general passes' */
}

void bd_work_free(bd_work *w) {
  if (!w) return;
  free(w->C); free(w->w); free(w->at); free(w->alt); free(w->g); free(w->rik);
  free(w->Y); free(w->Z); free(w->dinv); free(w->f); free(w->A); free(w->cs); free(w->rec);
  free(w);
}

/* Rotations about a body axis b_a (C0 = I): C mixes the plane (i, j) =
 * (a+1, a+2) mod 3 with C[i][i] = C[j][j] = c, C[i][j] = -s, C[j][i] = s. */
static inline void crot(double *v, int a, double c, double s) { /* v <- C v */
  int i = (a + 1) % 3, j = (a + 2) % 3;
  double vi = v[i], vj = v[j];
  v[i] = c * vi - s * vj;
  v[j] = s * vi + c * vj;
}
static inline void crot_t(double *v, int a, double c, double s) { /* v <- C^T v */
  crot(v, a, c, -s);
}
static inline void csim(double *X, int a, double c, double s) { /* X <- C X C^T */
  int i = (a + 1) % 3, j = (a + 2) % 3;
  for (int k = 0; k < 3; k++) { /* rows */
    double xi = X[3 * i + k], xj = X[3 * j + k];
    X[3 * i + k] = c * xi - s * xj;
    X[3 * j + k] = s * xi + c * xj;
  }
  for (int k = 0; k < 3; k++) { /* columns */
    double xi = X[3 * k + i], xj = X[3 * k + j];
    X[3 * k + i] = c * xi - s * xj;
    X[3 * k + j] = s * xi + c * xj;
  }
}
/* y = C^T x, through the Givens form when the hinge is about a body axis */
static inline void rot_t(double *y, const double *C, int ax, double c, double s, const double *x) {
  if (ax >= 0) { v3_copy(y, x); crot_t(y, ax, c, s); }
  else m3_tmulv(y, C, x);
}
/* X <- C X C^T for a symmetric X (the A and D blocks): 6 distinct entries */
static inline void csim_sym(double *X, int a, double c, double s) {
  int i = (a + 1) % 3, j = (a + 2) % 3;
  double xai = X[3 * a + i], xaj = X[3 * a + j], xii = X[4 * i], xjj = X[4 * j], xij = X[3 * i + j];
  double cc = c * c, ss = s * s, cs = c * s;
  X[3 * a + i] = X[3 * i + a] = c * xai - s * xaj;
  X[3 * a + j] = X[3 * j + a] = s * xai + c * xaj;
  X[4 * i] = cc * xii - 2 * cs * xij + ss * xjj;
  X[4 * j] = ss * xii + 2 * cs * xij + cc * xjj;
  X[3 * i + j] = X[3 * j + i] = cs * (xii - xjj) + (cc - ss) * xij;
}
static inline void gsim(double *X, const double *C) { /* X <- C X C^T, general */
  double T[9], Ct[9] = {C[0], C[3], C[6], C[1], C[4], C[7], C[2], C[5], C[8]};
  m3_mul(T, C, X);
  m3_mul(X, T, Ct);
}

/* P <- W^T P W for the 6x6 symmetric articulated inertia P = [[A, B], [B^T, D]]
 * (Eq. 14a), W of Eq. (13): shift from k* to i* by r = r^{i*k*} in the k basis,
 * then rotate to the i basis with C = C_ik.  Blocks are 3x3 row-major. */
static void shift_inertia(double *A, double *B, double *D, const double *r, int noshift) {
  if (noshift) return;
  /* T^T P T with T = [[E, -r~], [0, E]]:
   *   A' = A,  B' = B - A r~,  D' = D + r~ B - B^T r~ - r~ A r~
   * using row_i(A r~) = row_i(A) x r and col_j(r~ X) = r x col_j(X). */
  double Ar[9], rB[9], rAr[9];
  for (int i = 0; i < 3; i++) v3_cross(&Ar[3 * i], &A[3 * i], r);
  for (int j = 0; j < 3; j++) {
    double cb[3] = {B[j], B[3 + j], B[6 + j]}, ca[3] = {Ar[j], Ar[3 + j], Ar[6 + j]}, t[3], u[3];
    v3_cross(t, r, cb);
    v3_cross(u, r, ca);
    rB[j] = t[0]; rB[3 + j] = t[1]; rB[6 + j] = t[2];
    rAr[j] = u[0]; rAr[3 + j] = u[1]; rAr[6 + j] = u[2];
  }
  for (int i = 0; i < 3; i++)
    for (int j = i; j < 3; j++) {
      double v = D[3 * i + j] + rB[3 * i + j] + rB[3 * j + i] - rAr[3 * i + j];
      D[3 * i + j] = D[3 * j + i] = v;
    }
  for (int i = 0; i < 9; i++) B[i] -= Ar[i];
}

/* Eq. (11a-b): Z = M Y and m_kk = Y^T Z (no armature); Y = [v ; b_ax] for a
 * hinge about a body axis, so only a column of PB and PD and the v terms. */
static double project_z(const bd_model *m, int k, const double *PA, const double *PB, const double *PD,
                        const double *Y, double *Z) {
  const int ax = m->axcode[k];
  double mkk = 0;
  if (ax >= 0) {
    for (int i = 0; i < 3; i++) {
      Z[i] = PB[3 * i + ax];
      Z[3 + i] = PD[3 * i + ax];
    }
    if (!m->noshift[k]) {
      for (int i = 0; i < 3; i++) {
        Z[i] += PA[3 * i] * Y[0] + PA[3 * i + 1] * Y[1] + PA[3 * i + 2] * Y[2];
        Z[3 + i] += PB[i] * Y[0] + PB[3 + i] * Y[1] + PB[6 + i] * Y[2];
      }
      mkk = Y[0] * Z[0] + Y[1] * Z[1] + Y[2] * Z[2];
    }
    return mkk + Z[3 + ax];
  }
  for (int i = 0; i < 3; i++) {
    Z[i] = PA[3 * i] * Y[0] + PA[3 * i + 1] * Y[1] + PA[3 * i + 2] * Y[2] +
           PB[3 * i] * Y[3] + PB[3 * i + 1] * Y[4] + PB[3 * i + 2] * Y[5];
    Z[3 + i] = PB[i] * Y[0] + PB[3 + i] * Y[1] + PB[6 + i] * Y[2] +
               PD[3 * i] * Y[3] + PD[3 * i + 1] * Y[4] + PD[3 * i + 2] * Y[5];
  }
  for (int j = 0; j < 6; j++) mkk += Y[j] * Z[j];
  return mkk;
}

/* Y^T X of Eq. (11c), with the same sparsity as project_z */
static double y_dot(const bd_model *m, int k, const double *Y, const double *X) {
  const int ax = m->axcode[k];
  if (ax >= 0) return (m->noshift[k] ? 0.0 : Y[0] * X[0] + Y[1] * X[1] + Y[2] * X[2]) + X[3 + ax];
  double yx = 0;
  for (int j = 0; j < 6; j++) yx += Y[j] * X[j];
  return yx;
}

/* Eqs. (12a), (14a): P -= Z Z^T / m_kk, then P <- W^T P W into the inboard basis */
static void articulate(const bd_model *m, bd_work *ws, int k, double *PA, double *PB, double *PD,
                       const double *Z) {
  double s = ws->dinv[k], zs[6];
  for (int j = 0; j < 6; j++) zs[j] = Z[j] * s;
  for (int i = 0; i < 3; i++) {
    for (int j = i; j < 3; j++) {
      PA[3 * i + j] -= zs[i] * Z[j];
      PA[3 * j + i] = PA[3 * i + j];
      PD[3 * i + j] -= zs[3 + i] * Z[3 + j];
      PD[3 * j + i] = PD[3 * i + j];
    }
    for (int j = 0; j < 3; j++) PB[3 * i + j] -= zs[i] * Z[3 + j];
  }
  shift_inertia(PA, PB, PD, &ws->rik[3 * k], m->noshift[k]);
  if (m->axcode[k] >= 0) {
    int a = m->axcode[k];
    double c = ws->cs[2 * k], sn = ws->cs[2 * k + 1];
    csim_sym(PA, a, c, sn); csim(PB, a, c, sn); csim_sym(PD, a, c, sn);
  } else {
    const double *C = &ws->C[9 * k];
    gsim(PA, C); gsim(PB, C); gsim(PD, C);
  }
}

/* Eq. (14b) with correction (f): W^T X, the force F at k* moved to i*
 * (F, T + r x F) and rotated to the inboard basis */
static void shift_bias(const bd_model *m, const bd_work *ws, int k, double *X) {
  if (!m->noshift[k]) v3_addcross(X + 3, &ws->rik[3 * k], X);
  if (m->axcode[k] >= 0) {
    int a = m->axcode[k];
    double c = ws->cs[2 * k], sn = ws->cs[2 * k + 1];
    crot(X, a, c, sn); crot(X + 3, a, c, sn);
  } else {
    const double *C = &ws->C[9 * k];
    double t[3];
    v3_copy(t, X); m3_mulv(X, C, t);
    v3_copy(t, X + 3); m3_mulv(X + 3, C, t);
  }
}

/* Eqs. (15), (16) with correction (e): the outward pass from the stored Z_k,
 * f_k, 1/m_kk and W; u'_N = -f_N / m_NN, then each body in turn, passing
 * W (a_0^i, alpha_0^i) + Y_k u'_k outward (kept in ws->A); root_only: the
 * root's alone, for its wrench. */
static void outward_pass(const bd_model *m, bd_work *ws, int N, double *udot, int root_only) {
  const double *Ai = NULL;
  for (int k = N - 1; k >= 0; k--) {
    double *Ak = &ws->A[6 * k];
    const double *Z = &ws->Z[6 * k], *Y = &ws->Y[6 * k];
    if (Ai) {
      /* Eq. (16a): (a, alpha)^ = W (a_0^i, alpha_0^i): a = C^T a_i + (C^T alpha_i) x r */
      const double *C = &ws->C[9 * k], *r = &ws->rik[3 * k];
      if (m->axcode[k] >= 0) {
        int a = m->axcode[k];
        double c = ws->cs[2 * k], sn = ws->cs[2 * k + 1];
        memcpy(Ak, Ai, 6 * sizeof(double));
        crot_t(Ak, a, c, sn);
        crot_t(Ak + 3, a, c, sn);
      } else {
        m3_tmulv(Ak + 3, C, Ai + 3);
        m3_tmulv(Ak, C, Ai);
      }
      if (!m->noshift[k]) v3_addcross(Ak, Ak + 3, r);
    } else {
      memset(Ak, 0, 6 * sizeof(double));
    }
    /* Eq. (16b) */
    double za = 0;
    for (int j = 0; j < 6; j++) za += Z[j] * Ak[j];
    double ud = -(za + ws->f[k]) * ws->dinv[k];
    for (int j = 0; j < 6; j++) Ak[j] += Y[j] * ud;
    if (root_only) return;
    udot[k] = ud;
    Ai = Ak;
  }
}

/* The root body's P and X before its articulation, for the free base (bd_work.root_P) */
static void keep_root(bd_work *ws, const double *PA, const double *PB, const double *PD, const double *X) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      ws->root_P[6 * i + j] = PA[3 * i + j];
      ws->root_P[6 * i + 3 + j] = PB[3 * i + j];
      ws->root_P[6 * (3 + i) + j] = PB[3 * j + i];
      ws->root_P[6 * (3 + i) + 3 + j] = PD[3 * i + j];
    }
  memcpy(ws->root_X, X, 6 * sizeof(double));
}

/* Eq. (3): C_ik = C0 R(lambda, q), with (cos q, sin q) kept for the Givens forms */
static void hinge_rotation(const bd_model *m, bd_work *ws, int k, double q) {
  double *C = &ws->C[9 * k], cq = cos(q), sq = sin(q);
  ws->cs[2 * k] = cq;
  ws->cs[2 * k + 1] = sq;
  if (m->axcode[k] >= 0) {
    int a = m->axcode[k], i = (a + 1) % 3, j = (a + 2) % 3;
    m3_identity(C);
    C[4 * i] = C[4 * j] = cq;
    C[3 * i + j] = -sq;
    C[3 * j + i] = sq;
  } else if (m->c0_identity[k]) {
    m3_rot(C, &m->axis[3 * k], q);
  } else {
    double R[9];
    m3_rot(R, &m->axis[3 * k], q);
    m3_mul(C, &m->C0[9 * k], R);
  }
}

int bd_ordern_accel(const bd_model *m, bd_work *ws, const bd_instant *in, const double *q,
                    const double *u, const double *armature, double *udot) {
  if (m->planar && !m->force_general) return bd_planar_accel(m, ws, in, q, u, armature, udot);
  if (m->axes && !m->force_general) return bd_axis_accel(m, ws, in, q, u, armature, udot);
  const int N = in->N;

  /* ---- Forward pass (kinematics), root N -> tip 1 -------------------------- */
  /* Inboard quantities of the root are those of B at A: w_B, alpha_B, a_A. */
  const double *wi = in->w, *alti = in->alpha, *ati = in->aA, *gi = in->g;
  for (int k = N - 1; k >= 0; k--) {
    double *C = &ws->C[9 * k], *wk = &ws->w[3 * k], *at = &ws->at[3 * k];
    double *alt = &ws->alt[3 * k], *g = &ws->g[3 * k], *Y = &ws->Y[6 * k];
    const double *lam = &m->axis[3 * k], *r1 = bd_r1(m, k, N), *r2 = &m->r2[3 * k];
    hinge_rotation(m, ws, k, q[k]); /* Eq. (3) */
    const double cq = ws->cs[2 * k], sq = ws->cs[2 * k + 1];
    double ul[3] = {u[k] * lam[0], u[k] * lam[1], u[k] * lam[2]};
    const int ax = m->axcode[k];
    /* Eq. (4): w^k = C_ik^T w^i + u_k lambda_k */
    rot_t(wk, C, ax, cq, sq, wi);
    for (int j = 0; j < 3; j++) wk[j] += ul[j];
    /* Eq. (7c), root included (correction a): alpha_t^k = C^T alpha_t^i + w^k x u_k lambda_k */
    rot_t(alt, C, ax, cq, sq, alti);
    v3_addcross(alt, wk, ul);
    /* Eq. (8c), root included (corrections b, c): a_t^{k*} = C^T [a_t^{i*} + alpha_t^i x r1
     *   + w^i x (w^i x r1)] - alpha_t^k x r2 - w^k x (w^k x r2) */
    double *rik = &ws->rik[3 * k];
    if (m->noshift[k]) { /* hinge at both mass centres: a rotation only */
      rot_t(at, C, ax, cq, sq, ati);
      rik[0] = rik[1] = rik[2] = 0;
      Y[0] = Y[1] = Y[2] = 0;
    } else {
      double p[3], t1[3];
      v3_copy(p, ati);
      v3_addcross(p, alti, r1);
      v3_cross(t1, wi, r1);
      v3_addcross(p, wi, t1);
      rot_t(at, C, ax, cq, sq, p);
      v3_subcross(at, alt, r2);
      v3_cross(t1, wk, r2);
      v3_subcross(at, wk, t1);
      /* Eq. (13): r^{i*k*} = C_ik^T r1 - r2 (k basis) */
      rot_t(rik, C, ax, cq, sq, r1);
      for (int j = 0; j < 3; j++) rik[j] -= r2[j];
      /* Eqs. (5), (6), (10c): Y_k = [-lambda x r2 ; lambda] */
      v3_cross(Y, r2, lam);
    }
    v3_copy(Y + 3, lam);
    /* gravity in the k basis: g^k = C_ik^T g^i */
    rot_t(g, C, ax, cq, sq, gi);
    wi = wk; alti = alt; ati = at; gi = g;
  }

  /* ---- Backward pass (articulated inertia and bias), tip 1 -> root N ------- */
  double PA[9] = {0}, PB[9] = {0}, PD[9] = {0}, X[6] = {0}; /* shifted from outboard */
  for (int k = 0; k < N; k++) {
    if (!m->inert[k]) { /* massless intermediate bodies add nothing */
      const double mk = m->mass[k], *Ik = &m->inertia[9 * k], *wk = &ws->w[3 * k];
      /* Eq. (10a): M = M_k + (shifted outboard, Eq. 14a) */
      PA[0] += mk; PA[4] += mk; PA[8] += mk;
      for (int j = 0; j < 9; j++) PD[j] += Ik[j];
      /* Eq. (9): F_t* = m a_t - F, T_t* = I alpha_t + w x I w - T; Eq. (14b) adds them */
      double Iw[3], Ia[3];
      m3_mulv(Iw, Ik, wk);
      m3_mulv(Ia, Ik, &ws->alt[3 * k]);
      const double *at = &ws->at[3 * k], *g = &ws->g[3 * k], *F = &m->force[3 * k], *T = &m->torque[3 * k];
      for (int j = 0; j < 3; j++) {
        X[j] += mk * (at[j] - g[j]) - F[j];
        X[3 + j] += Ia[j] - T[j];
      }
      v3_addcross(X + 3, wk, Iw);
    }
    if (k == 0 && in->thrust) /* the tip thrust of a controller (docs/theory.md 12.3), body 1 */
      for (int j = 0; j < 3; j++) { X[j] -= in->tip_force[j]; X[3 + j] -= in->tip_torque[j]; }
    /* Eq. (11a-b), plus joint armature if asked (preconditioner, docs/theory.md 7.3) */
    const double *Y = &ws->Y[6 * k];
    double *Z = &ws->Z[6 * k];
    double mkk = project_z(m, k, PA, PB, PD, Y, Z) + (armature ? armature[k] : 0.0);
    if (!(mkk > 0)) return ws->pivot_fail = k, -1;
    /* Eq. (11c) with correction (d): f_k = Y^T X - tau_k, tau_k applied by i on k */
    double fk = y_dot(m, k, Y, X) - hinge_torque(m, in, k, q[k], u[k]);
    ws->dinv[k] = 1.0 / mkk;
    ws->f[k] = fk;
    if (k == N - 1) { keep_root(ws, PA, PB, PD, X); break; }
    /* Eq. (12b): X -= Z f_k / m_kk; Eqs. (12a), (14): the inertia to the inboard body */
    double s = ws->dinv[k];
    for (int j = 0; j < 6; j++) X[j] -= Z[j] * fk * s;
    articulate(m, ws, k, PA, PB, PD, Z);
    shift_bias(m, ws, k, X);
  }

  /* ---- Forward pass (accelerations), root N -> tip 1 ----------------------- */
  outward_pass(m, ws, N, udot, !udot); /* udot NULL: the root's A, for the wrench */

  /* Wrench B applies on the root body at hinge N (outputs: axial force at A,
   * root bending moment): (F, T) at N* = P_N A_N + X_N, moved to the hinge
   * (T_h = T - r2 x F) and expressed in B. */
  {
    const int k = N - 1;
    const double *An = &ws->A[6 * k], *r2 = &m->r2[3 * k], *C = &ws->C[9 * k];
    double F[3], T[3];
    for (int i = 0; i < 3; i++) {
      F[i] = X[i] + PA[3 * i] * An[0] + PA[3 * i + 1] * An[1] + PA[3 * i + 2] * An[2] +
             PB[3 * i] * An[3] + PB[3 * i + 1] * An[4] + PB[3 * i + 2] * An[5];
      T[i] = X[3 + i] + PB[i] * An[0] + PB[3 + i] * An[1] + PB[6 + i] * An[2] +
             PD[3 * i] * An[3] + PD[3 * i + 1] * An[4] + PD[3 * i + 2] * An[5];
    }
    v3_subcross(T, r2, F);
    m3_mulv(ws->root_force, C, F);
    m3_mulv(ws->root_moment, C, T);
  }
  return 0;
}

int bd_ordern_factor(const bd_model *m, bd_work *ws, const bd_instant *in, const double *q,
                     const double *armature) {
  if (m->planar && !m->force_general) return bd_planar_factor(m, ws, in, q, armature);
  /* Kinematic part of the forward pass and the articulated inertias (Eqs. 3,
   * 10c, 11a-b, 12a, 13, 14a), keeping Z_k, m_kk, C_ik, r^{i*k*} for solves. */
  const int N = in->N;
  for (int k = N - 1; k >= 0; k--) {
    double *C = &ws->C[9 * k], *Y = &ws->Y[6 * k], *rik = &ws->rik[3 * k];
    const double *lam = &m->axis[3 * k], *r1 = bd_r1(m, k, N), *r2 = &m->r2[3 * k];
    hinge_rotation(m, ws, k, q[k]); /* Eq. (3) */
    m3_tmulv(rik, C, r1);
    for (int j = 0; j < 3; j++) rik[j] -= r2[j];
    v3_cross(Y, r2, lam);
    v3_copy(Y + 3, lam);
  }
  double PA[9] = {0}, PB[9] = {0}, PD[9] = {0};
  for (int k = 0; k < N; k++) {
    if (!m->inert[k]) {
      const double mk = m->mass[k], *Ik = &m->inertia[9 * k];
      PA[0] += mk; PA[4] += mk; PA[8] += mk;
      for (int j = 0; j < 9; j++) PD[j] += Ik[j];
    }
    double *Z = &ws->Z[6 * k];
    double mkk = project_z(m, k, PA, PB, PD, &ws->Y[6 * k], Z) + (armature ? armature[k] : 0.0);
    if (!(mkk > 0)) return ws->pivot_fail = k, -1;
    ws->dinv[k] = 1.0 / mkk;
    if (k == N - 1) break;
    articulate(m, ws, k, PA, PB, PD, Z);
  }
  return 0;
}

void bd_ordern_solve(const bd_model *m, bd_work *ws, int N, const double *tau, double *x) {
  if (m->planar && !m->force_general) { bd_planar_solve(m, ws, N, tau, x); return; }
  /* x = (M + D)^-1 tau with the factors of bd_ordern_factor: the bias passes
   * of Eqs. (11c), (12b), (14b), (15), (16) with no velocity or base terms. */
  double X[6] = {0};
  for (int k = 0; k < N; k++) {
    const double *Y = &ws->Y[6 * k], *Z = &ws->Z[6 * k];
    double fk = y_dot(m, k, Y, X) - tau[k];
    ws->f[k] = fk;
    if (k == N - 1) break;
    double s = fk * ws->dinv[k];
    for (int j = 0; j < 6; j++) X[j] -= Z[j] * s;
    shift_bias(m, ws, k, X);
  }
  outward_pass(m, ws, N, x, 0);
}
