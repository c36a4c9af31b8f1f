/* Static equilibrium of a compiled chain for the Check tests (include after
 * check.h and boomdyn.h). */
#ifndef BD_STATICS_H
#define BD_STATICS_H
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Static equilibrium through the order-n engine: Newton on u'(q, u = 0) = 0,
 * Jacobian by central differences of the engine itself. */
static void tu_equilibrium(const bd_model *m, const bd_instant *in, double *q) {
  int N = in->N;
  bd_work *ws = bd_work_alloc(N);
  double *u = calloc((size_t)N, sizeof *u), *r = calloc((size_t)N, sizeof *r);
  double *J = calloc((size_t)N * N, sizeof *J), *rp = calloc((size_t)N, sizeof *rp),
         *rm = calloc((size_t)N, sizeof *rm);
  memset(q, 0, (size_t)N * sizeof *q);
  for (int it = 0; it < 20; it++) {
    ck_assert_int_eq(bd_ordern_accel(m, ws, in, q, u, NULL, r), 0);
    for (int j = 0; j < N; j++) {
      double h = 1e-6, q0 = q[j];
      q[j] = q0 + h; bd_ordern_accel(m, ws, in, q, u, NULL, rp);
      q[j] = q0 - h; bd_ordern_accel(m, ws, in, q, u, NULL, rm);
      q[j] = q0;
      for (int i = 0; i < N; i++) J[i * N + j] = (rp[i] - rm[i]) / (2 * h);
    }
    /* Gaussian elimination with partial pivoting: J dq = -r */
    for (int i = 0; i < N; i++) r[i] = -r[i];
    for (int c = 0; c < N; c++) {
      int p = c;
      for (int i = c + 1; i < N; i++) if (fabs(J[i * N + c]) > fabs(J[p * N + c])) p = i;
      for (int j = 0; j < N; j++) { double t = J[c * N + j]; J[c * N + j] = J[p * N + j]; J[p * N + j] = t; }
      double t = r[c]; r[c] = r[p]; r[p] = t;
      for (int i = c + 1; i < N; i++) {
        double f = J[i * N + c] / J[c * N + c];
        for (int j = c; j < N; j++) J[i * N + j] -= f * J[c * N + j];
        r[i] -= f * r[c];
      }
    }
    double dmax = 0, qmax = 0;
    for (int i = N - 1; i >= 0; i--) {
      double s = r[i];
      for (int j = i + 1; j < N; j++) s -= J[i * N + j] * r[j];
      r[i] = s / J[i * N + i];
      q[i] += r[i];
      if (fabs(r[i]) > dmax) dmax = fabs(r[i]);
      if (fabs(q[i]) > qmax) qmax = fabs(q[i]);
    }
    if (dmax <= 1e-15 * qmax) break;
  }
  free(u); free(r); free(J); free(rp); free(rm);
  bd_work_free(ws);
}

#endif
