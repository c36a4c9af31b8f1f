/* Small 3-vector and 3x3 helpers (row-major), static inline, no state. */
#ifndef BD_LINALG_H
#define BD_LINALG_H
#include <math.h>

static inline void v3_set(double *a, double x, double y, double z) { a[0] = x; a[1] = y; a[2] = z; }
static inline void v3_copy(double *a, const double *b) { a[0] = b[0]; a[1] = b[1]; a[2] = b[2]; }
static inline double v3_dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline double v3_norm(const double *a) { return sqrt(v3_dot(a, a)); }
/* c = a x b (c may not alias a or b) */
static inline void v3_cross(double *c, const double *a, const double *b) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}
/* c += a x b */
static inline void v3_addcross(double *c, const double *a, const double *b) {
  c[0] += a[1] * b[2] - a[2] * b[1];
  c[1] += a[2] * b[0] - a[0] * b[2];
  c[2] += a[0] * b[1] - a[1] * b[0];
}
/* c -= a x b */
static inline void v3_subcross(double *c, const double *a, const double *b) {
  c[0] -= a[1] * b[2] - a[2] * b[1];
  c[1] -= a[2] * b[0] - a[0] * b[2];
  c[2] -= a[0] * b[1] - a[1] * b[0];
}
/* y = A x */
static inline void m3_mulv(double *y, const double *A, const double *x) {
  y[0] = A[0] * x[0] + A[1] * x[1] + A[2] * x[2];
  y[1] = A[3] * x[0] + A[4] * x[1] + A[5] * x[2];
  y[2] = A[6] * x[0] + A[7] * x[1] + A[8] * x[2];
}
/* y = A^T x */
static inline void m3_tmulv(double *y, const double *A, const double *x) {
  y[0] = A[0] * x[0] + A[3] * x[1] + A[6] * x[2];
  y[1] = A[1] * x[0] + A[4] * x[1] + A[7] * x[2];
  y[2] = A[2] * x[0] + A[5] * x[1] + A[8] * x[2];
}
/* C = A B */
static inline void m3_mul(double *C, const double *A, const double *B) {
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 3; c++)
      C[3 * r + c] = A[3 * r] * B[c] + A[3 * r + 1] * B[3 + c] + A[3 * r + 2] * B[6 + c];
}
static inline void m3_identity(double *A) {
  for (int i = 0; i < 9; i++) A[i] = (i % 4 == 0) ? 1.0 : 0.0;
}
/* Right-handed rotation about unit axis a by the angle of cosine c, sine s (Rodrigues). */
static inline void m3_rot_cs(double *R, const double *a, double c, double s) {
  double v = 1.0 - c;
  double x = a[0], y = a[1], z = a[2];
  R[0] = c + x * x * v;     R[1] = x * y * v - z * s; R[2] = x * z * v + y * s;
  R[3] = y * x * v + z * s; R[4] = c + y * y * v;     R[5] = y * z * v - x * s;
  R[6] = z * x * v - y * s; R[7] = z * y * v + x * s; R[8] = c + z * z * v;
}
/* Right-handed rotation by angle q about unit axis a. */
static inline void m3_rot(double *R, const double *a, double q) { m3_rot_cs(R, a, cos(q), sin(q)); }
#endif
