/* The independent "conventional" O(N^3) reference formulation (docs/theory.md 4).
 *
 * Kane's equations written directly in the base basis B with explicit partial
 * velocities: no articulated inertias, shift matrices or remainder recursions.
 *   M_jl  = sum_k m_k v_kj . v_kl + w_kj . J_k w_kl
 *   rhs_j = sum_k v_kj . (F_k - m_k a_t,k) + w_kj . (T_k - J_k alpha_t,k
 *           - omega_k x J_k omega_k) + tau_j
 * with v_kj = h_j x (p_k - H_j), w_kj = h_j for j >= k (else 0), the remainder
 * accelerations (u' = 0) from the transport theorem in B, and M solved by a
 * dense Cholesky factorisation.  Body k is stored at index k-1 (tip first);
 * "j >= k" (j inboard of or equal to k) is index j >= index k. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "boomdyn.h"

/* The judge computes in extended precision by default: forming M in double
 * limits its own accuracy to ~eps cond(M) (3e8 for a 100-link planar beam), so
 * the reference must carry more digits than the code it judges.  dense64.c
 * builds the same source in double as the benchmark's conventional baseline. */
#ifndef DREAL
#define DREAL long double
#define DNAME(x) bd_dense_##x
#define DTYPE bd_dense
#define DSQRT sqrtl
#define DSIN sinl
#define DCOS cosl
#endif
typedef DREAL dreal;
void DNAME(free)(DTYPE *d);

struct DTYPE {
  int nmax;
  dreal *CB;   /* [9] C_Bk: k components -> B components */
  dreal *h;    /* [3] hinge axis, B basis */
  dreal *H;    /* [3] hinge point from O, B basis */
  dreal *p;    /* [3] mass centre from O */
  dreal *S;    /* [3] sum_{j>=k} u_j h_j: angular velocity of k relative to B */
  dreal *vH;   /* [3] velocity of hinge point relative to B */
  dreal *vp;   /* [3] velocity of mass centre relative to B */
  dreal *J;    /* [9] central inertia, B basis */
  dreal *Fp;   /* [3] F_k - m_k a_t,k */
  dreal *Gp;   /* [3] T_k - J_k alpha_t,k - omega_k x J_k omega_k */
  dreal *vl;   /* [3] scratch: v_kl for one l */
  dreal *Jh;   /* [3] scratch: J_k h_l for one l */
  dreal *M;    /* [nmax^2] mass matrix, then its Cholesky factor */
  dreal *rhs;  /* [nmax] */
  dreal *Mf;   /* [(nmax + 6)^2] with a free base's coordinates */
  dreal *rf;   /* [nmax + 6] */
};

/* ---- small private vector helpers (kept local: the judge stands alone) --- */
static dreal dot3(const dreal *a, const dreal *b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static void cross3(dreal *c, const dreal *a, const dreal *b) {
  dreal x = a[1] * b[2] - a[2] * b[1];
  dreal y = a[2] * b[0] - a[0] * b[2];
  dreal z = a[0] * b[1] - a[1] * b[0];
  c[0] = x; c[1] = y; c[2] = z;
}
static void sub3(dreal *c, const dreal *a, const dreal *b) {
  c[0] = a[0] - b[0]; c[1] = a[1] - b[1]; c[2] = a[2] - b[2];
}
/* y = A x */
static void mulv(dreal *y, const dreal *A, const dreal *x) {
  dreal r[3];
  for (int i = 0; i < 3; i++) r[i] = A[3 * i] * x[0] + A[3 * i + 1] * x[1] + A[3 * i + 2] * x[2];
  memcpy(y, r, sizeof r);
}
/* C = A B */
static void mul33(dreal *C, const dreal *A, const dreal *B) {
  dreal r[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      r[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
  memcpy(C, r, sizeof r);
}
/* Right-handed rotation by q about unit a (Rodrigues):
 * R = cos q I + sin q [a]x + (1 - cos q) a a^T. */
static void rodrigues(dreal *R, const dreal *a, dreal q) {
  dreal c = DCOS(q), s = DSIN(q), v = 1.0 - c;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) R[3 * i + j] = v * a[i] * a[j] + (i == j ? c : 0.0);
  R[1] -= s * a[2]; R[2] += s * a[1];
  R[3] += s * a[2]; R[5] -= s * a[0];
  R[6] -= s * a[1]; R[7] += s * a[0];
}

DTYPE *DNAME(alloc)(int nmax) {
  if (nmax < 1) return NULL;
  DTYPE *d = calloc(1, sizeof *d);
  if (!d) return NULL;
  size_t n = (size_t)nmax;
  d->nmax = nmax;
  d->CB = malloc(9 * n * sizeof(dreal));
  d->h = malloc(3 * n * sizeof(dreal));
  d->H = malloc(3 * n * sizeof(dreal));
  d->p = malloc(3 * n * sizeof(dreal));
  d->S = malloc(3 * n * sizeof(dreal));
  d->vH = malloc(3 * n * sizeof(dreal));
  d->vp = malloc(3 * n * sizeof(dreal));
  d->J = malloc(9 * n * sizeof(dreal));
  d->Fp = malloc(3 * n * sizeof(dreal));
  d->Gp = malloc(3 * n * sizeof(dreal));
  d->vl = malloc(3 * n * sizeof(dreal));
  d->Jh = malloc(3 * n * sizeof(dreal));
  d->M = malloc(n * n * sizeof(dreal));
  d->rhs = malloc(n * sizeof(dreal));
  d->Mf = malloc((n + 6) * (n + 6) * sizeof(dreal));
  d->rf = malloc((n + 6) * sizeof(dreal));
  if (!d->Mf || !d->rf || !d->CB || !d->h || !d->H || !d->p || !d->S || !d->vH || !d->vp || !d->J ||
      !d->Fp || !d->Gp || !d->vl || !d->Jh || !d->M || !d->rhs) {
    DNAME(free)(d);
    return NULL;
  }
  return d;
}

void DNAME(free)(DTYPE *d) {
  if (!d) return;
  free(d->CB); free(d->h); free(d->H); free(d->p); free(d->S);
  free(d->vH); free(d->vp); free(d->J); free(d->Fp); free(d->Gp);
  free(d->vl); free(d->Jh); free(d->M); free(d->rhs); free(d->Mf); free(d->rf);
  free(d);
}

/* widen model data (double) to the working precision */
static void ld(dreal *d, const double *s, int n) {
  for (int i = 0; i < n; i++) d[i] = s[i];
}

static int system_r(const bd_model *m, DTYPE *dw, const bd_instant *in, const double *q,
                    const double *u, dreal *M, dreal *rhs) {
  if (!m || !dw || !in || !q || !u || !M || !rhs) return -1;
  const int N = in->N;
  if (N < 1 || N > dw->nmax || N > m->nmax) return -1;
  dreal e[3], w[3], al[3], ax[3], C0[9], r1[3], r2[3], Ib[9], fb[3], tb[3];
  ld(e, m->anchor_dir, 3);
  ld(w, in->w, 3);
  ld(al, in->alpha, 3);

  /* Orientation, axes, hinge points and mass centres, root (N-1) to tip (0). */
  for (int k = N - 1; k >= 0; k--) {
    dreal Cik[9], R[9], x[3];
    dreal *CB = dw->CB + 9 * k, *Hk = dw->H + 3 * k, *pk = dw->p + 3 * k;
    ld(ax, m->axis + 3 * k, 3);
    ld(C0, m->C0 + 9 * k, 9);
    ld(r1, bd_r1(m, k, N), 3);
    ld(r2, m->r2 + 3 * k, 3);
    rodrigues(R, ax, q[k]);
    mul33(Cik, C0, R);
    if (k == N - 1) {           /* inboard body is B: C_BB = I, hinge at A + r1 */
      memcpy(CB, Cik, sizeof Cik);
      for (int c = 0; c < 3; c++) Hk[c] = in->d * e[c] + r1[c];
    } else {                    /* inboard body i = index k+1 */
      const dreal *CBi = dw->CB + 9 * (k + 1);
      mul33(CB, CBi, Cik);
      mulv(x, CBi, r1);
      for (int c = 0; c < 3; c++) Hk[c] = dw->p[3 * (k + 1) + c] + x[c];
    }
    mulv(dw->h + 3 * k, CB, ax);
    mulv(x, CB, r2);
    sub3(pk, Hk, x);
    for (int c = 0; c < 3; c++)
      dw->S[3 * k + c] = u[k] * dw->h[3 * k + c] + (k == N - 1 ? 0.0 : dw->S[3 * (k + 1) + c]);
  }

  /* Velocities relative to B: d' e plus the hinge rotations inboard of the point. */
  for (int k = 0; k < N; k++) {
    dreal *vH = dw->vH + 3 * k, *vp = dw->vp + 3 * k, r[3], x[3];
    for (int c = 0; c < 3; c++) vH[c] = vp[c] = in->dd * e[c];
    for (int j = k; j < N; j++) {
      const dreal *hj = dw->h + 3 * j, *Hj = dw->H + 3 * j;
      if (j > k) {              /* hinge k is fixed in body k+1 */
        sub3(r, dw->H + 3 * k, Hj);
        cross3(x, hj, r);
        for (int c = 0; c < 3; c++) vH[c] += u[j] * x[c];
      }
      sub3(r, dw->p + 3 * k, Hj);
      cross3(x, hj, r);
      for (int c = 0; c < 3; c++) vp[c] += u[j] * x[c];
    }
  }

  /* Remainder accelerations (u' = 0) and the net applied-minus-inertia forces. */
  for (int k = 0; k < N; k++) {
    const dreal *pk = dw->p + 3 * k, *vp = dw->vp + 3 * k, *CB = dw->CB + 9 * k;
    dreal rel[3], at[3], alt[3], om[3], r[3], x[3], y[3], Om[3], Omj[3];
    /* rho_rel'' = d'' e + sum_j u_j [(Om_j x h_j) x (p_k - H_j) + h_j x (vp_k - vH_j)] */
    for (int c = 0; c < 3; c++) { rel[c] = in->ddd * e[c]; alt[c] = al[c]; }
    for (int j = k; j < N; j++) {
      const dreal *hj = dw->h + 3 * j, *Hj = dw->H + 3 * j;
      for (int c = 0; c < 3; c++) Omj[c] = (j == N - 1) ? 0.0 : dw->S[3 * (j + 1) + c];
      cross3(y, Omj, hj);
      sub3(r, pk, Hj);
      cross3(x, y, r);
      for (int c = 0; c < 3; c++) rel[c] += u[j] * x[c];
      sub3(r, vp, dw->vH + 3 * j);
      cross3(x, hj, r);
      for (int c = 0; c < 3; c++) rel[c] += u[j] * x[c];
      /* alpha_t += u_j omega_{j+1} x h_j, omega_{j+1} = w + Om_j */
      for (int c = 0; c < 3; c++) Om[c] = w[c] + Omj[c];
      cross3(x, Om, hj);
      for (int c = 0; c < 3; c++) alt[c] += u[j] * x[c];
    }
    /* a_t = a_O + alpha x rho + w x (w x rho) + 2 w x rho_rel' + rho_rel'' */
    cross3(x, al, pk);
    cross3(y, w, pk);
    cross3(y, w, y);
    cross3(r, w, vp);
    for (int c = 0; c < 3; c++) at[c] = in->aO[c] + x[c] + y[c] + 2.0 * r[c] + rel[c];

    /* J_k = C_Bk I_k C_Bk^T */
    dreal *J = dw->J + 9 * k, T[9];
    const dreal *I = Ib;
    ld(Ib, m->inertia + 9 * k, 9);
    ld(fb, m->force + 3 * k, 3);
    ld(tb, m->torque + 3 * k, 3);
    if (k == 0 && in->thrust) /* the tip thrust of a controller (docs/theory.md 12.3) */
      for (int c = 0; c < 3; c++) { fb[c] += (dreal)in->tip_force[c]; tb[c] += (dreal)in->tip_torque[c]; }
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) {
        dreal s = 0;
        for (int c = 0; c < 3; c++) s += I[3 * a + c] * CB[3 * b + c];
        T[3 * a + b] = s;       /* I C^T */
      }
    mul33(J, CB, T);

    const dreal mk = m->mass[k];
    dreal *Fp = dw->Fp + 3 * k, *Gp = dw->Gp + 3 * k;
    mulv(x, CB, fb);
    for (int c = 0; c < 3; c++) Fp[c] = mk * in->g[c] + x[c] - mk * at[c];
    for (int c = 0; c < 3; c++) om[c] = w[c] + dw->S[3 * k + c];
    mulv(Gp, CB, tb);
    mulv(x, J, alt);
    mulv(y, J, om);
    cross3(r, om, y);
    for (int c = 0; c < 3; c++) Gp[c] -= x[c] + r[c];
  }

  /* Mass matrix: column l, rows j >= l, bodies k <= l (outboard of both). */
  for (int l = 0; l < N; l++) {
    const dreal *hl = dw->h + 3 * l, *Hl = dw->H + 3 * l;
    dreal r[3];
    for (int k = 0; k <= l; k++) {
      sub3(r, dw->p + 3 * k, Hl);
      cross3(dw->vl + 3 * k, hl, r);
      mulv(dw->Jh + 3 * k, dw->J + 9 * k, hl);
    }
    for (int j = l; j < N; j++) {
      const dreal *hj = dw->h + 3 * j, *Hj = dw->H + 3 * j;
      dreal s = 0, v[3];
      for (int k = 0; k <= l; k++) {
        sub3(r, dw->p + 3 * k, Hj);
        cross3(v, hj, r);
        s += m->mass[k] * dot3(v, dw->vl + 3 * k) + dot3(hj, dw->Jh + 3 * k);
      }
      M[(size_t)j * N + l] = M[(size_t)l * N + j] = s;
    }
  }

  /* Generalised forces. */
  for (int j = 0; j < N; j++) {
    const dreal *hj = dw->h + 3 * j, *Hj = dw->H + 3 * j;
    dreal s = bd_hinge_torque(m, in, j, q[j], u[j]), r[3], v[3];
    for (int k = 0; k <= j; k++) {
      sub3(r, dw->p + 3 * k, Hj);
      cross3(v, hj, r);
      s += dot3(v, dw->Fp + 3 * k) + dot3(hj, dw->Gp + 3 * k);
    }
    rhs[j] = s;
  }
  return 0;
}

int DNAME(system)(const bd_model *m, DTYPE *dw, const bd_instant *in, const double *q,
                  const double *u, double *M, double *rhs) {
  if (!M || !rhs || !dw) return -1;
  if (system_r(m, dw, in, q, u, dw->M, dw->rhs) != 0) return -1;
  const int N = in->N;
  for (size_t i = 0; i < (size_t)N * N; i++) M[i] = (double)dw->M[i];
  for (int i = 0; i < N; i++) rhs[i] = (double)dw->rhs[i];
  return 0;
}

/* In-place Cholesky of the n x n A (lower triangle, A = L L^T), then
 * L y = b, L^T x = y: b becomes x.  0, or -1 if A is not positive definite. */
static int chol_solve(dreal *A, dreal *b, int N) {
  for (int j = 0; j < N; j++) {
    dreal *Aj = A + (size_t)j * N;
    dreal s = Aj[j];
    for (int c = 0; c < j; c++) s -= Aj[c] * Aj[c];
    if (!(s > 0.0)) return -1;
    dreal ljj = DSQRT(s);
    Aj[j] = ljj;
    for (int i = j + 1; i < N; i++) {
      dreal *Ai = A + (size_t)i * N;
      dreal t = Ai[j];
      for (int c = 0; c < j; c++) t -= Ai[c] * Aj[c];
      Ai[j] = t / ljj;
    }
  }
  for (int i = 0; i < N; i++) {
    const dreal *Ai = A + (size_t)i * N;
    dreal t = b[i];
    for (int c = 0; c < i; c++) t -= Ai[c] * b[c];
    b[i] = t / Ai[i];
  }
  for (int i = N - 1; i >= 0; i--) {
    dreal t = b[i];
    for (int r = i + 1; r < N; r++) t -= A[(size_t)r * N + i] * b[r];
    b[i] = t / A[(size_t)i * N + i];
  }
  return 0;
}

int DNAME(accel)(const bd_model *m, DTYPE *dw, const bd_instant *in, const double *q,
                 const double *u, double *udot) {
  if (!udot || !dw) return -1;
  if (system_r(m, dw, in, q, u, dw->M, dw->rhs) != 0) return -1;
  const int N = in->N;
  if (chol_solve(dw->M, dw->rhs, N)) return -1;
  for (int i = 0; i < N; i++) udot[i] = (double)dw->rhs[i];
  return 0;
}

/* ---- the free base (docs/theory.md 13.4): Kane's equations with the base's
 * quasi-velocities v_O and w_B (B basis) beside the hinge speeds.  The partial
 * velocity of a point r (from O) for base coordinate b = (a; c) is
 * a + c x r, its partial angular velocity c.  Every mass contributes
 * partial . (force - m a_t): the chain's bodies (Fp, Gp of system_r, at zero
 * base acceleration), the segment OA (rho dx at x e, a_t = 2 d' w x e
 * + d'' e + x w x (w x e)), the recoil rho d'^2 e on B at O, and B itself
 * (M_R, s = M c, J_O; a_t = w x (w x r)) with its applied force at c and
 * torque. */
static void base_partial(int b, dreal *a, dreal *c) {
  for (int i = 0; i < 3; i++) { a[i] = (b == i) ? 1 : 0; c[i] = (b == 3 + i) ? 1 : 0; }
}

/* The rows of the base coordinates (A is n x n, rows Nt..Nt+nb-1) that one
 * chain adds: its coupling with its hinges (columns off..off+N-1), its
 * bodies' and OA's base-base terms, and their generalised forces with the
 * recoil.  pa, pc: each base coordinate's partial velocity at the chain's
 * exit and partial angular velocity, in the chain's basis (free_accel: the
 * unit ones).  in: the chain's instant at zero B acceleration (aO its exit's
 * acceleration then). */
static void chain_base_rows(const bd_model *m, const DTYPE *d, const bd_instant *in, dreal (*pa)[3],
                            dreal (*pc)[3], int nb, int off, int Nt, int n, dreal *A, dreal *r) {
  const int N = in->N;
  dreal e[3], w[3], we[3], A0[3], A1[3], x[3], y[3];
  ld(e, m->anchor_dir, 3);
  ld(w, in->w, 3);
  /* OA: A0 + x A1 */
  const dreal dd = in->d, rho = m->smooth ? m->rho : 0.0, i0 = rho * dd, i1 = i0 * dd / 2, i2 = i0 * dd * dd / 3;
  cross3(we, w, e);
  cross3(A1, w, we);
  for (int c = 0; c < 3; c++) A0[c] = (dreal)in->aO[c] + 2 * (dreal)in->dd * we[c] + (dreal)in->ddd * e[c];
  for (int bi = 0; bi < nb; bi++) {
    const int row = Nt + bi;
    const dreal *a = pa[bi], *c = pc[bi];
    dreal ce[3];
    cross3(ce, c, e);
    /* coupling with the hinges: sum over bodies k <= j */
    for (int j = 0; j < N; j++) {
      const dreal *hj = d->h + 3 * j, *Hj = d->H + 3 * j;
      dreal v = 0;
      for (int k = 0; k <= j; k++) {
        const dreal *pk = d->p + 3 * k;
        dreal rr[3], vkj[3], Jh[3];
        sub3(rr, pk, Hj);
        cross3(vkj, hj, rr);
        cross3(x, c, pk);
        for (int t = 0; t < 3; t++) x[t] += a[t];
        mulv(Jh, d->J + 9 * k, hj);
        v += m->mass[k] * dot3(x, vkj) + dot3(c, Jh);
      }
      A[(size_t)row * n + off + j] = A[(size_t)(off + j) * n + row] = v;
    }
    /* base-base */
    for (int bj = 0; bj < nb; bj++) {
      const dreal *a2 = pa[bj], *c2 = pc[bj];
      dreal c2e[3], Jc[3], v = 0;
      for (int k = 0; k < N; k++) {
        const dreal *pk = d->p + 3 * k;
        cross3(x, c, pk);
        cross3(y, c2, pk);
        for (int t = 0; t < 3; t++) { x[t] += a[t]; y[t] += a2[t]; }
        mulv(Jc, d->J + 9 * k, c2);
        v += m->mass[k] * dot3(x, y) + dot3(c, Jc);
      }
      cross3(c2e, c2, e);
      v += i0 * dot3(a, a2) + i1 * (dot3(a, c2e) + dot3(a2, ce)) + i2 * dot3(ce, c2e);
      A[(size_t)row * n + Nt + bj] += v;
    }
    /* generalised force */
    dreal g = 0;
    for (int k = 0; k < N; k++) {
      const dreal *pk = d->p + 3 * k;
      cross3(x, c, pk);
      for (int t = 0; t < 3; t++) x[t] += a[t];
      g += dot3(x, d->Fp + 3 * k) + dot3(c, d->Gp + 3 * k);
    }
    g -= i0 * dot3(a, A0) + i1 * (dot3(a, A1) + dot3(ce, A0)) + i2 * dot3(ce, A1);
    g -= rho * (dreal)in->dd * (dreal)in->dd * dot3(a, e);
    r[row] += g;
  }
}

/* B's own rows: mass MR, first moment s and inertia JO about O, rate w, its
 * applied force Fx at com and torque Tx (B basis). */
static void base_body_rows(dreal MR, const dreal *s, const dreal *JO, const dreal *w, const dreal *com,
                           const dreal *Fx, const dreal *Tx, int nb, int Nt, int n, dreal *A, dreal *r) {
  static const int PL[3] = {0, 1, 5};
  for (int bi = 0; bi < nb; bi++) {
    const int row = Nt + bi;
    dreal a[3], c[3], cs[3], y[3], g = 0, t1[3], t2[3];
    base_partial(nb == 3 ? PL[bi] : bi, a, c);
    cross3(cs, c, s);
    for (int bj = 0; bj < nb; bj++) {
      dreal a2[3], c2[3], Jc[3];
      base_partial(nb == 3 ? PL[bj] : bj, a2, c2);
      cross3(y, c2, s);
      mulv(Jc, JO, c2);
      A[(size_t)row * n + Nt + bj] += MR * dot3(a, a2) + dot3(a, y) + dot3(a2, cs) + dot3(c, Jc);
    }
    cross3(t1, w, s);
    cross3(t2, w, t1);
    g -= dot3(a, t2);
    mulv(t1, JO, w);
    cross3(t2, w, t1);
    g -= dot3(c, t2);
    cross3(t1, c, com);
    g += dot3(a, Fx) + dot3(t1, Fx) + dot3(c, Tx);
    r[row] += g;
  }
}

/* B's mass, first moment and inertia about O (base mass M, central inertia I, com) */
static void base_moments(dreal M, const double *I, const dreal *com, dreal *s, dreal *JO) {
  dreal cc = dot3(com, com);
  for (int i = 0; i < 3; i++) {
    s[i] = M * com[i];
    for (int j = 0; j < 3; j++) JO[3 * i + j] = (dreal)I[3 * i + j] + M * ((i == j ? cc : 0) - com[i] * com[j]);
  }
}

static void solution(const dreal *r, int Nt, int nb, double *udot, double *acc) {
  static const int PL[3] = {0, 1, 5};
  for (int i = 0; i < Nt; i++) udot[i] = (double)r[i];
  if (!acc) return;
  for (int i = 0; i < 6; i++) acc[i] = 0;
  for (int bi = 0; bi < nb; bi++) acc[nb == 3 ? PL[bi] : bi] = (double)r[Nt + bi];
}

int DNAME(free_accel)(const bd_model *m, DTYPE *dw, const bd_instant *in, const double *q,
                      const double *u, double *udot, double *acc) {
  if (!udot || !acc || !dw || m->nbase == 0) return -1;
  if (system_r(m, dw, in, q, u, dw->M, dw->rhs) != 0) return -1;
  const int N = in->N, nb = m->nbase == 6 ? 3 : 6, n = N + nb;
  dreal *A = dw->Mf, *r = dw->rf;
  memset(A, 0, (size_t)n * n * sizeof(dreal));
  memset(r, 0, (size_t)n * sizeof(dreal));
  for (int j = 0; j < N; j++) {
    for (int l = 0; l < N; l++) A[(size_t)j * n + l] = dw->M[(size_t)j * N + l];
    r[j] = dw->rhs[j];
  }
  static const int PL[3] = {0, 1, 5};
  dreal pa[6][3], pc[6][3], w[3], com[3], s[3], JO[9], Fx[3], Tx[3];
  for (int bi = 0; bi < nb; bi++) base_partial(nb == 3 ? PL[bi] : bi, pa[bi], pc[bi]);
  chain_base_rows(m, dw, in, pa, pc, nb, 0, N, n, A, r);
  ld(w, in->w, 3);
  ld(com, m->fb.com, 3);
  {
    double F[3], T[3];
    bd_freebase_load(m, in->t, F, T);
    for (int c = 0; c < 3; c++) { F[c] += in->fb_force[c]; T[c] += in->fb_torque[c]; } /* a controller's (13.10) */
    ld(Fx, F, 3);
    ld(Tx, T, 3);
  }
  base_moments(m->fb.mass, m->fb.inertia, com, s, JO);
  base_body_rows(bd_freebase_mass(m, in), s, JO, w, com, Fx, Tx, nb, N, n, A, r);
  if (chol_solve(A, r, n)) return -1;
  solution(r, N, nb, udot, acc);
  return 0;
}

/* ---- a tree of booms on B (docs/theory.md 13.9): the unknowns are B's
 * coordinates and every boom's hinge speeds.  Boom k's bodies sit at
 * o_k + C_k r (r from O_k in its frame), so base coordinate (a; c) (B basis)
 * has the partial velocity a' + c' x r in boom k's frame, with
 * a' = C_k^T (a + c x o_k), c' = C_k^T c.  Each boom's Fp, Gp are those of
 * system_r at the boom's kinematics for zero B acceleration (O_k then
 * accelerates at w x (w x o_k)); its hinge block is its own dense M; booms do
 * not couple but through B.  OA, the recoil and B itself as in free_accel;
 * B's stowed material leaves at each O_k. */
int DNAME(tree_accel)(const bd_tree *T, DTYPE *const *dw, bd_instant *in, const double *y, double *udot,
                      double *acc) {
  const int K = T->K;
  int Nt = 0;
  for (int k = 0; k < K; k++) Nt += in[k].N;
  if (!T->free) { /* B's motion given: each boom's own dense system */
    for (int k = 0, off = 0; k < K; off += in[k].N, k++)
      if (DNAME(accel)(T->boom[k], dw[k], &in[k], y + 2 * off, y + 2 * off + in[k].N, udot + off)) return -1;
    return 0;
  }
  static const int PL[3] = {0, 1, 5};
  const int nb = T->planar ? 3 : 6, n = Nt + nb;
  const double *xb = y + 2 * Nt;
  double wB[3], vB[3];
  if (T->planar) { wB[0] = wB[1] = 0; wB[2] = xb[3]; vB[0] = xb[4]; vB[1] = xb[5]; vB[2] = 0; }
  else for (int c = 0; c < 3; c++) { wB[c] = xb[7 + c]; vB[c] = xb[10 + c]; }
  dreal *A = calloc((size_t)n * n, sizeof(dreal)), *r = calloc((size_t)n, sizeof(dreal));
  if (!A || !r) { free(A); free(r); return -1; }
  int rc = -1;
  dreal w[3], com[3], s[3], JO[9], Fx[3], Tx[3], MR = T->mass;
  ld(w, wB, 3);
  ld(com, T->com, 3);
  ld(Fx, T->force, 3);
  ld(Tx, T->torque, 3);
  base_moments(T->mass, T->inertia, com, s, JO);
  for (int k = 0, off = 0; k < K; off += in[k].N, k++) {
    const bd_model *m = T->boom[k];
    const int N = in[k].N;
    { /* the boom's base at zero B acceleration, its basis: w, v_Ok = v_O + w x o, a_Ok = w x (w x o) */
      const double *C = T->C[k], *oo = T->o[k];
      double wo[3] = {wB[1] * oo[2] - wB[2] * oo[1], wB[2] * oo[0] - wB[0] * oo[2], wB[0] * oo[1] - wB[1] * oo[0]};
      double v[3] = {vB[0] + wo[0], vB[1] + wo[1], vB[2] + wo[2]};
      double a[3] = {wB[1] * wo[2] - wB[2] * wo[1], wB[2] * wo[0] - wB[0] * wo[2], wB[0] * wo[1] - wB[1] * wo[0]};
      for (int i = 0; i < 3; i++) {
        in[k].w[i] = C[i] * wB[0] + C[3 + i] * wB[1] + C[6 + i] * wB[2];
        in[k].vO[i] = C[i] * v[0] + C[3 + i] * v[1] + C[6 + i] * v[2];
        in[k].aO[i] = C[i] * a[0] + C[3 + i] * a[1] + C[6 + i] * a[2];
        in[k].alpha[i] = 0;
      }
    }
    if (system_r(m, dw[k], &in[k], y + 2 * off, y + 2 * off + N, dw[k]->M, dw[k]->rhs) != 0) goto out;
    for (int j = 0; j < N; j++) {
      for (int l = 0; l < N; l++) A[(size_t)(off + j) * n + off + l] = dw[k]->M[(size_t)j * N + l];
      r[off + j] = dw[k]->rhs[j];
    }
    dreal pa[6][3], pc[6][3], o[3], C[9], dm = 0;
    ld(o, T->o[k], 3);
    ld(C, T->C[k], 9);
    for (int bi = 0; bi < nb; bi++) {
      dreal a[3], c[3], co[3];
      base_partial(nb == 3 ? PL[bi] : bi, a, c);
      cross3(co, c, o);
      for (int i = 0; i < 3; i++) a[i] += co[i];
      for (int i = 0; i < 3; i++) {
        pa[bi][i] = C[i] * a[0] + C[3 + i] * a[1] + C[6 + i] * a[2];
        pc[bi][i] = C[i] * c[0] + C[3 + i] * c[1] + C[6 + i] * c[2];
      }
    }
    chain_base_rows(m, dw[k], &in[k], pa, pc, nb, off, Nt, n, A, r);
    /* the material this boom took out of B, from O_k */
    if (m->smooth) dm = (dreal)m->rho * ((dreal)in[k].n * m->L + in[k].d - m->dep.start_length);
    dreal oo = dot3(o, o);
    MR -= dm;
    for (int i = 0; i < 3; i++) {
      s[i] -= dm * o[i];
      for (int j = 0; j < 3; j++) JO[3 * i + j] -= dm * ((i == j ? oo : 0) - o[i] * o[j]);
    }
  }
  base_body_rows(MR, s, JO, w, com, Fx, Tx, nb, Nt, n, A, r);
  if (chol_solve(A, r, n)) goto out;
  solution(r, Nt, nb, udot, acc);
  rc = 0;
out:
  free(A);
  free(r);
  return rc;
}
