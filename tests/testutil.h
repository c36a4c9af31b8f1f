/* Shared helpers for the Check unit tests: deterministic RNG and small
 * random geometry.  static inline only. */
#ifndef BD_TESTUTIL_H
#define BD_TESTUTIL_H
#include <math.h>
#include <stdint.h>

typedef struct { uint64_t s; } tu_rng;
static inline double tu_uniform(tu_rng *r) { /* [0,1) */
  r->s = r->s * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(r->s >> 11) * (1.0 / 9007199254740992.0);
}
static inline double tu_range(tu_rng *r, double a, double b) { return a + (b - a) * tu_uniform(r); }
static inline void tu_unit(tu_rng *r, double v[3]) {
  double n;
  do {
    for (int i = 0; i < 3; i++) v[i] = tu_range(r, -1, 1);
    n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  } while (n < 0.1 || n > 1);
  for (int i = 0; i < 3; i++) v[i] /= n;
}
/* Relative difference max|a-b| / max|b| (absolute when b is all zero). */
static inline double tu_maxrel(const double *a, const double *b, int n) {
  double d = 0, s = 0;
  for (int i = 0; i < n; i++) {
    if (fabs(a[i] - b[i]) > d) d = fabs(a[i] - b[i]);
    if (fabs(b[i]) > s) s = fabs(b[i]);
  }
  return s > 0 ? d / s : d;
}
#endif
