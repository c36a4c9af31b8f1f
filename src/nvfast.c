/* The serial N_Vector operations CVODE and ARKStep spend their time in,
 * compiled with the project's flags.  Debian's SUNDIALS 6.4.1 ships its
 * serial vector unoptimized (every loop variable through the stack): on the
 * WISP retraction with Adams its operations were a third of the run, the
 * WRMS norm alone 15%.  Each operation here does the same floating-point
 * operations in the same order as nvector_serial.c of that release, special
 * cases included, so the results are bit for bit those of the library (the
 * runs' outputs do not change); only the loop overhead goes.  Operations not
 * listed keep the library's. */
#include <math.h>

#include <nvector/nvector_serial.h>

#include "nvfast.h"

#define LEN(v) NV_LENGTH_S(v)
#define DAT(v) NV_DATA_S(v)

static void axpy(double a, N_Vector x, N_Vector y) { /* y <- a x + y */
  const sunindextype n = LEN(x);
  const double *xd = DAT(x);
  double *yd = DAT(y);
  if (a == 1.0) { for (sunindextype i = 0; i < n; i++) yd[i] += xd[i]; return; }
  if (a == -1.0) { for (sunindextype i = 0; i < n; i++) yd[i] -= xd[i]; return; }
  for (sunindextype i = 0; i < n; i++) yd[i] += a * xd[i];
}

static void linear_sum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
  if (b == 1.0 && z == y) { axpy(a, x, y); return; }
  if (a == 1.0 && z == x) { axpy(b, y, x); return; }
  const sunindextype n = LEN(x);
  const double *xd = DAT(x), *yd = DAT(y);
  double *zd = DAT(z);
  if (a == 1.0 && b == 1.0) { for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] + yd[i]; return; }
  if (a == 1.0 && b == -1.0) { for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] - yd[i]; return; }
  if (a == -1.0 && b == 1.0) { for (sunindextype i = 0; i < n; i++) zd[i] = yd[i] - xd[i]; return; }
  if (a == 1.0) { for (sunindextype i = 0; i < n; i++) zd[i] = b * yd[i] + xd[i]; return; }
  if (b == 1.0) { for (sunindextype i = 0; i < n; i++) zd[i] = a * xd[i] + yd[i]; return; }
  if (a == -1.0) { for (sunindextype i = 0; i < n; i++) zd[i] = b * yd[i] - xd[i]; return; }
  if (b == -1.0) { for (sunindextype i = 0; i < n; i++) zd[i] = a * xd[i] - yd[i]; return; }
  if (a == b) { for (sunindextype i = 0; i < n; i++) zd[i] = a * (xd[i] + yd[i]); return; }
  if (a == -b) { for (sunindextype i = 0; i < n; i++) zd[i] = a * (xd[i] - yd[i]); return; }
  for (sunindextype i = 0; i < n; i++) zd[i] = a * xd[i] + b * yd[i];
}

static void vconst(double c, N_Vector z) {
  const sunindextype n = LEN(z);
  double *zd = DAT(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = c;
}

static void prod(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = LEN(x);
  const double *xd = DAT(x), *yd = DAT(y);
  double *zd = DAT(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] * yd[i];
}

static void vdiv(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = LEN(x);
  const double *xd = DAT(x), *yd = DAT(y);
  double *zd = DAT(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] / yd[i];
}

static void scale(double c, N_Vector x, N_Vector z) {
  const sunindextype n = LEN(x);
  const double *xd = DAT(x);
  double *zd = DAT(z);
  if (z == x) { for (sunindextype i = 0; i < n; i++) zd[i] *= c; return; }
  if (c == 1.0) { for (sunindextype i = 0; i < n; i++) zd[i] = xd[i]; return; }
  if (c == -1.0) { for (sunindextype i = 0; i < n; i++) zd[i] = -xd[i]; return; }
  for (sunindextype i = 0; i < n; i++) zd[i] = c * xd[i];
}

static void vabs(N_Vector x, N_Vector z) {
  const sunindextype n = LEN(x);
  const double *xd = DAT(x);
  double *zd = DAT(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = fabs(xd[i]);
}

static void inv(N_Vector x, N_Vector z) {
  const sunindextype n = LEN(x);
  const double *xd = DAT(x);
  double *zd = DAT(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = 1.0 / xd[i];
}

static void add_const(N_Vector x, double b, N_Vector z) {
  const sunindextype n = LEN(x);
  const double *xd = DAT(x);
  double *zd = DAT(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] + b;
}

/* reductions: one accumulator, in index order (the library's rounding) */
static double dot(N_Vector x, N_Vector y) {
  const sunindextype n = LEN(x);
  const double *xd = DAT(x), *yd = DAT(y);
  double s = 0.0;
  for (sunindextype i = 0; i < n; i++) s += xd[i] * yd[i];
  return s;
}

static double max_norm(N_Vector x) {
  const sunindextype n = LEN(x);
  const double *xd = DAT(x);
  double m = 0.0;
  for (sunindextype i = 0; i < n; i++) if (fabs(xd[i]) > m) m = fabs(xd[i]);
  return m;
}

static double wsqrsum(N_Vector x, N_Vector w) {
  const sunindextype n = LEN(x);
  const double *xd = DAT(x), *wd = DAT(w);
  double s = 0.0;
  for (sunindextype i = 0; i < n; i++) {
    double p = xd[i] * wd[i];
    s += p * p;
  }
  return s;
}

static double wrms_norm(N_Vector x, N_Vector w) { return sqrt(wsqrsum(x, w) / (double)LEN(x)); }

static double vmin(N_Vector x) {
  const sunindextype n = LEN(x);
  const double *xd = DAT(x);
  double m = xd[0];
  for (sunindextype i = 1; i < n; i++) if (xd[i] < m) m = xd[i];
  return m;
}

/* fused operations (enabled by N_VEnableFusedOps_Serial) */
static int linear_combination(int nvec, double *c, N_Vector *X, N_Vector z) {
  if (nvec < 1) return -1;
  if (nvec == 1) { scale(c[0], X[0], z); return 0; }
  if (nvec == 2) { linear_sum(c[0], X[0], c[1], X[1], z); return 0; }
  const sunindextype n = LEN(z);
  double *zd = DAT(z);
  int i0 = 1;
  if (X[0] == z) {
    if (c[0] != 1.0) for (sunindextype j = 0; j < n; j++) zd[j] *= c[0];
  } else {
    const double *xd = DAT(X[0]);
    for (sunindextype j = 0; j < n; j++) zd[j] = c[0] * xd[j];
  }
  for (int i = i0; i < nvec; i++) {
    const double *xd = DAT(X[i]);
    const double ci = c[i];
    for (sunindextype j = 0; j < n; j++) zd[j] += ci * xd[j];
  }
  return 0;
}

static int scale_add_multi(int nvec, double *a, N_Vector x, N_Vector *Y, N_Vector *Z) {
  if (nvec < 1) return -1;
  if (nvec == 1) { linear_sum(a[0], x, 1.0, Y[0], Z[0]); return 0; }
  const sunindextype n = LEN(x);
  const double *xd = DAT(x);
  for (int i = 0; i < nvec; i++) {
    const double ai = a[i], *yd = DAT(Y[i]);
    double *zd = DAT(Z[i]);
    if (Y == Z) for (sunindextype j = 0; j < n; j++) zd[j] += ai * xd[j];
    else for (sunindextype j = 0; j < n; j++) zd[j] = ai * xd[j] + yd[j];
  }
  return 0;
}

static int scale_vector_array(int nvec, double *c, N_Vector *X, N_Vector *Z) {
  if (nvec < 1) return -1;
  if (nvec == 1) { scale(c[0], X[0], Z[0]); return 0; }
  const sunindextype n = LEN(Z[0]);
  for (int i = 0; i < nvec; i++) {
    const double ci = c[i], *xd = DAT(X[i]);
    double *zd = DAT(Z[i]);
    if (X == Z) for (sunindextype j = 0; j < n; j++) zd[j] *= ci;
    else for (sunindextype j = 0; j < n; j++) zd[j] = ci * xd[j];
  }
  return 0;
}

int bd_nvector_fast_ops(N_Vector v) {
  if (!v || N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL) return -1;
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = linear_sum;
  o->nvconst = vconst;
  o->nvprod = prod;
  o->nvdiv = vdiv;
  o->nvscale = scale;
  o->nvabs = vabs;
  o->nvinv = inv;
  o->nvaddconst = add_const;
  o->nvdotprod = dot;
  o->nvmaxnorm = max_norm;
  o->nvwrmsnorm = wrms_norm;
  o->nvwsqrsumlocal = wsqrsum;
  o->nvmin = vmin;
  o->nvdotprodlocal = dot;
  o->nvmaxnormlocal = max_norm;
  o->nvminlocal = vmin;
  if (o->nvlinearcombination) o->nvlinearcombination = linear_combination;
  if (o->nvscaleaddmulti) o->nvscaleaddmulti = scale_add_multi;
  if (o->nvscalevectorarray) o->nvscalevectorarray = scale_vector_array;
  return 0;
}
