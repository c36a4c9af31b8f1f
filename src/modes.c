/* Natural frequencies of small motions about the undeformed configuration
 * q = u = 0 at an instant t, the base motion frozen there (docs/theory.md 11,
 * "boomdyn modes"): the first-order system y' = f(y), y = [q, u], is linearized
 * by central differences of the accelerations the method computes (order-n,
 * dense or modal), J = [[0, I], [du'/dq, du'/du]], and its eigenvalues come
 * from LAPACK (dgeev).  Nothing is formed by hand: centrifugal stiffening, the
 * spring stiffness and gyroscopic coupling are whatever the accelerations say. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "boomdyn.h"
#include "linalg.h"

typedef struct {
  const bd_model *m;
  int method;
  bd_instant in;
  bd_work *ws;
  bd_dense *dw;
  bd_modal *md;
  bd_modal_instant mi;
} lin;

static int accel(lin *L, int N, const double *q, const double *u, double *a) {
  if (L->md) return bd_modal_accel(L->md, &L->mi, q, u, a);
  if (L->dw) return bd_dense_accel(L->m, L->dw, &L->in, q, u, a);
  (void)N;
  return bd_ordern_accel(L->m, L->ws, &L->in, q, u, NULL, a);
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

int bd_modes(const bd_model *m, double t, int method, int count, double *hz, int *nreal, double *maxreal,
             char *err, size_t errlen) {
  lin L;
  memset(&L, 0, sizeof L);
  L.m = m;
  L.method = method;
  int N;
  if (method == BD_METHOD_MODAL) {
    if (!(L.md = bd_modal_alloc(m, err, errlen))) return -1;
    N = bd_modal_nz(L.md);
    bd_modal_instant_at(m, t, +1, &L.mi);
    /* frozen: the length held, alpha_B = 0, O at rest (w_B and gravity kept) */
    L.mi.ld = L.mi.ldd = L.mi.alpha = 0;
    L.mi.vO[0] = L.mi.vO[1] = L.mi.aO[0] = L.mi.aO[1] = 0;
  } else {
    bd_instant in0;
    bd_instant_fixed(m, t, &in0); /* n(t), d(t) as the run's events give them */
    bd_instant_fill(m, t, in0.n, in0.d, 0.0, 0.0, &L.in); /* d' = d'' = 0 */
    bd_instant *in = &L.in;
    double r[3], wr[3];
    v3_set(in->alpha, 0, 0, 0);
    v3_set(in->aO, 0, 0, 0);
    v3_set(in->vO, 0, 0, 0);
    for (int i = 0; i < 3; i++) r[i] = in->d * m->anchor_dir[i];
    v3_cross(wr, in->w, r);
    v3_cross(in->aA, in->w, wr); /* a_A = w x (w x d e) */
    N = in->N;
    if (method == BD_METHOD_DENSE) L.dw = bd_dense_alloc(N);
    else L.ws = bd_work_alloc(N);
    if (!L.dw && !L.ws) { snprintf(err, errlen, "out of memory"); return -1; }
  }
  const int n2 = 2 * N;
  double *J = calloc((size_t)n2 * n2 + 2 * (size_t)n2 + 4 * (size_t)N, sizeof(double));
  int rc = -1;
  if (!J) { snprintf(err, errlen, "out of memory"); goto done; }
  double *wr = J + (size_t)n2 * n2, *wi = wr + n2, *q = wi + n2, *u = q + N, *ap = u + N, *am = ap + N;
  /* J row-major: rows 0..N-1 are q' = u; rows N..2N-1 the accelerations */
  for (int k = 0; k < N; k++) J[(size_t)k * n2 + N + k] = 1.0;
  const double h = 1e-6; /* rad (order-n), m or rad (modal): the accelerations are smooth */
  for (int c = 0; c < n2; c++) {
    double *x = c < N ? &q[c] : &u[c - N];
    *x = h;
    if (accel(&L, N, q, u, ap)) goto singular;
    *x = -h;
    if (accel(&L, N, q, u, am)) goto singular;
    *x = 0;
    for (int k = 0; k < N; k++) J[(size_t)(N + k) * n2 + c] = (ap[k] - am[k]) / (2 * h);
  }
  if (LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', n2, J, n2, wr, wi, NULL, 1, NULL, 1) != 0) {
    snprintf(err, errlen, "t = %g s: LAPACK dgeev did not converge", t);
    goto done;
  }
  /* each complex pair once (Im > 0); every two real eigenvalues one 0 Hz entry */
  int nf = 0, nr = 0;
  double mr = -INFINITY;
  for (int k = 0; k < n2; k++) {
    if (wr[k] > mr) mr = wr[k];
    if (wi[k] > 0) wr[nf++] = wi[k] / (2 * M_PI); /* nf <= k: in place */
    else if (wi[k] == 0) nr++;
  }
  for (int k = 0; k < nr / 2 + nr % 2; k++) wr[nf++] = 0.0;
  qsort(wr, (size_t)nf, sizeof(double), cmp_double);
  for (int k = 0; k < nf && k < count; k++) hz[k] = wr[k];
  if (nreal) *nreal = nr;
  if (maxreal) *maxreal = mr;
  rc = nf;
  goto done;
singular:
  snprintf(err, errlen, "t = %g s: singular mass matrix at q = 0", t);
done:
  free(J);
  bd_work_free(L.ws);
  bd_dense_free(L.dw);
  bd_modal_free(L.md);
  return rc;
}
