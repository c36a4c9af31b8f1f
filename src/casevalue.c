/* casevalue.c: the values of a case, read from nodes: numbers (number.c's
 * rule, then the key's sign rule and range), integers, vectors, directions,
 * rotation matrices, inertia, names from a list, increasing times; and the
 * handlers of the keys that are nothing but such a value (bd_h_num, ...),
 * which the tables of caseschema.c name.
 *
 * Each getter reports at the node it reads, with its dotted path; it writes
 * its result only when the value is good. */
#include "caseio.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define ROT_TOL 1e-9     /* C0 / attitude: orthonormality and det */
#define INERTIA_TOL 1e-9 /* relative: symmetry and PSD of an inertia matrix */
#define PI 3.14159265358979323846

/* CN_ANY, CN_NONNEG, CN_POS as written after "expected a number" */
const char *const bd_cons_text[] = {"", " >= 0", " > 0"};

/* A plain (untagged, unquoted) scalar that follows the number rule (number.c). */
int bd_node_number(const yaml_node_t *n, double *x) {
  if (!is_scalar(n) || n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE) return -1;
  return bd_parse_number(sval(n), n->data.scalar.length, x);
}

/* x against its key's range r (NULL: none); cons: may it be 0, may it be negative. */
int bd_range_check(cx *c, const yaml_node_t *n, const char *path, int cons, const range *r, double x) {
  char g[96], u[24] = "";
  if (!r || r->hi == 0 || x == 0 || (fabs(x) >= r->lo && fabs(x) <= r->hi)) return 0;
  if (r->unit && *r->unit) snprintf(u, sizeof u, " %s", r->unit);
  if (cons == CN_ANY && r->lo == 0)
    return fail(c, n, path, "expected a number from %g to %g%s, got %s", -r->hi, r->hi, u,
                bd_got(n, g, sizeof g));
  if (cons == CN_ANY)
    return fail(c, n, path, "expected 0 or a number with %g <= |x| <= %g%s, got %s", r->lo, r->hi, u,
                bd_got(n, g, sizeof g));
  if (cons == CN_NONNEG && r->lo > 0)
    return fail(c, n, path, "expected 0 or a number from %g to %g%s, got %s", r->lo, r->hi, u,
                bd_got(n, g, sizeof g));
  return fail(c, n, path, "expected a number from %g to %g%s, got %s", r->lo, r->hi, u,
              bd_got(n, g, sizeof g));
}

int bd_get_number(cx *c, const yaml_node_t *n, const char *path, int cons, const range *r, double *x) {
  double d;
  char g[96];
  int pr = bd_node_number(n, &d);
  if (pr || !cons_ok(d, cons))
    return fail(c, n, path, "expected a number%s, got %s%s", bd_cons_text[cons], bd_got(n, g, sizeof g),
                pr == -2 ? " (beyond the range of a double)" : "");
  if (bd_range_check(c, n, path, cons, r, d)) return 2;
  *x = d;
  return 0;
}

static int get_int(cx *c, const yaml_node_t *n, const char *path, int lo, int hi, int *x) {
  double d;
  char g[96];
  if (bd_node_number(n, &d) || d != floor(d) || d < lo || d > hi)
    return fail(c, n, path, "expected an integer from %d to %d, got %s", lo, hi, bd_got(n, g, sizeof g));
  *x = (int)d;
  return 0;
}

int bd_get_vecn(cx *c, const yaml_node_t *n, const char *path, size_t k, int cons, const range *r,
                double *out) {
  char g[96], p[PATHMAX];
  if (!is_seq(n) || seqlen(n) != k)
    return fail(c, n, path, "expected a list of %zu numbers%s, got %s", k, bd_cons_text[cons],
                bd_got(n, g, sizeof g));
  for (size_t i = 0; i < k; i++) {
    bd_path_idx(p, path, i);
    if (bd_get_number(c, seqitem(c, n, i), p, cons, r, &out[i])) return 2;
  }
  return 0;
}

/* A nonzero vector, normalised. */
int bd_get_dir3(cx *c, const yaml_node_t *n, const char *path, double out[3]) {
  double v[3], m = 0, r = 0;
  if (bd_get_vecn(c, n, path, 3, CN_ANY, NULL, v)) return 2;
  for (int i = 0; i < 3; i++) m = fmax(m, fabs(v[i]));
  if (m == 0) return fail(c, n, path, "expected a nonzero direction vector, got [0, 0, 0]");
  for (int i = 0; i < 3; i++) r += (v[i] / m) * (v[i] / m);
  r = sqrt(r);
  for (int i = 0; i < 3; i++) out[i] = v[i] / m / r;
  return 0;
}

/* A 3x3 nested list, row-major into m[9]. */
static int get_mat3(cx *c, const yaml_node_t *n, const char *path, const range *lim, double m[9]) {
  char g[96], p[PATHMAX];
  if (!is_seq(n) || seqlen(n) != 3)
    return fail(c, n, path, "expected a 3x3 matrix (a list of 3 rows of 3 numbers), got %s",
                bd_got(n, g, sizeof g));
  for (size_t r = 0; r < 3; r++) {
    bd_path_idx(p, path, r);
    yaml_node_t *row = seqitem(c, n, r);
    if (!is_seq(row) || seqlen(row) != 3)
      return fail(c, row, p, "expected a matrix row of 3 numbers, got %s", bd_got(row, g, sizeof g));
    if (bd_get_vecn(c, row, p, 3, CN_ANY, lim, m + 3 * r)) return 2;
  }
  return 0;
}

static double det3(const double a[9]) {
  return a[0] * (a[4] * a[8] - a[5] * a[7]) - a[1] * (a[3] * a[8] - a[5] * a[6]) +
         a[2] * (a[3] * a[7] - a[4] * a[6]);
}

/* A proper rotation matrix: C C^T = I and det C = +1 within ROT_TOL. */
static int get_rot3(cx *c, const yaml_node_t *n, const char *path, double out[9]) {
  double m[9], e = 0;
  if (get_mat3(c, n, path, NULL, m)) return 2;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double d = (i == j) ? -1.0 : 0.0;
      for (int k = 0; k < 3; k++) d += m[3 * i + k] * m[3 * j + k];
      e = fmax(e, fabs(d));
    }
  double det = det3(m);
  if (e > ROT_TOL || fabs(det - 1) > ROT_TOL)
    return fail(c, n, path,
                "expected a rotation matrix (orthonormal, det +1, within %g), "
                "got max|C C^T - I| = %.3g, det = %.9g",
                ROT_TOL, e, det);
  memcpy(out, m, sizeof m);
  return 0;
}

/* Smallest eigenvalue of a symmetric 3x3 matrix (closed form). */
static double eig_min_sym3(const double a[9]) {
  double p1 = a[1] * a[1] + a[2] * a[2] + a[5] * a[5];
  if (p1 == 0) return fmin(a[0], fmin(a[4], a[8]));
  double q = (a[0] + a[4] + a[8]) / 3;
  double p2 = (a[0] - q) * (a[0] - q) + (a[4] - q) * (a[4] - q) + (a[8] - q) * (a[8] - q) + 2 * p1;
  double p = sqrt(p2 / 6), b[9];
  for (int i = 0; i < 9; i++) b[i] = (a[i] - (i % 4 == 0 ? q : 0)) / p;
  double r = det3(b) / 2;
  double phi = r <= -1 ? PI / 3 : r >= 1 ? 0 : acos(r) / 3;
  return q + 2 * p * cos(phi + 2 * PI / 3);
}

/* Central inertia: principal [I1, I2, I3] (each >= 0) or a symmetric positive
 * semidefinite 3x3 nested list. */
static int get_inertia(cx *c, const yaml_node_t *n, const char *path, const range *r, double I[9]) {
  char g[96];
  if (is_seq(n) && seqlen(n) == 3 && !is_seq(seqitem(c, n, 0))) {
    double d[3];
    if (bd_get_vecn(c, n, path, 3, CN_NONNEG, r, d)) return 2;
    memset(I, 0, 9 * sizeof *I);
    I[0] = d[0], I[4] = d[1], I[8] = d[2];
    return 0;
  }
  if (!is_seq(n) || seqlen(n) != 3)
    return fail(c, n, path, "expected principal moments [I1, I2, I3] or a 3x3 matrix, got %s",
                bd_got(n, g, sizeof g));
  double m[9], s = 0;
  if (get_mat3(c, n, path, r, m)) return 2;
  for (int i = 0; i < 9; i++) s = fmax(s, fabs(m[i]));
  for (int i = 0; i < 3; i++)
    for (int j = i + 1; j < 3; j++)
      if (fabs(m[3 * i + j] - m[3 * j + i]) > INERTIA_TOL * s)
        return fail(c, n, path, "expected a symmetric matrix, got [%d][%d] = %g but [%d][%d] = %g",
                    i, j, m[3 * i + j], j, i, m[3 * j + i]);
  for (int i = 0; i < 3; i++)
    for (int j = i + 1; j < 3; j++) m[3 * i + j] = m[3 * j + i] = 0.5 * (m[3 * i + j] + m[3 * j + i]);
  double lmin = eig_min_sym3(m);
  if (lmin < -INERTIA_TOL * s)
    return fail(c, n, path, "expected a positive semidefinite matrix, got smallest eigenvalue %g", lmin);
  memcpy(I, m, sizeof m);
  return 0;
}

/* A string from a closed set; *idx its index. */
int bd_get_enum(cx *c, const yaml_node_t *n, const char *path, const char *const *names, int nn,
                int *idx) {
  char g[96], list[256] = "";
  if (is_scalar(n))
    for (int i = 0; i < nn; i++)
      if (key_is(n, names[i], strlen(names[i]))) {
        *idx = i;
        return 0;
      }
  for (int i = 0; i < nn; i++) {
    size_t l = strlen(list);
    snprintf(list + l, sizeof list - l, "%s%s", i == 0 ? "" : i == nn - 1 ? " or " : ", ", names[i]);
  }
  return fail(c, n, path, "expected %s, got %s", list, bd_got(n, g, sizeof g));
}

/* A list of at least 2 strictly increasing times into a new array *t (*n of
 * them); nonneg_first: the first must be >= 0.  The error names the first
 * element out of order. */
int bd_get_times(cx *c, yaml_node_t *v, const char *p, int nonneg_first, const range *r, double **t, int *n) {
  char g[96], pi[PATHMAX];
  if (!is_seq(v) || seqlen(v) < 2)
    return fail(c, v, p, "expected a list of at least 2 times, got %s", bd_got(v, g, sizeof g));
  size_t k = seqlen(v);
  *t = malloc(k * sizeof **t);
  if (!*t) return bd_fail_mark(c, NULL, NULL, "out of memory");
  *n = (int)k;
  for (size_t i = 0; i < k; i++) {
    yaml_node_t *it = seqitem(c, v, i);
    bd_path_idx(pi, p, i);
    if (bd_get_number(c, it, pi, i == 0 && nonneg_first ? CN_NONNEG : CN_ANY, r, &(*t)[i])) return 2;
    if (i > 0 && !((*t)[i] > (*t)[i - 1]))
      return fail(c, it, pi, "expected a time > %g (strictly increasing), got %s", (*t)[i - 1],
                  bd_got(it, g, sizeof g));
  }
  return 0;
}

/* ------------------------------------------------- plain handlers --- */
/* The handlers of keys whose value goes straight into the struct at f->off. */

int bd_h_num(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  return bd_get_number(c, v, p, f->cons, &f->lim, (double *)AT(b, f));
}

int bd_h_vec3(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  return bd_get_vecn(c, v, p, 3, f->cons, &f->lim, (double *)AT(b, f));
}

int bd_h_dir3(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  return bd_get_dir3(c, v, p, (double *)AT(b, f));
}

int bd_h_rot3(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  return get_rot3(c, v, p, (double *)AT(b, f));
}

int bd_h_inertia(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  return get_inertia(c, v, p, &f->lim, (double *)AT(b, f));
}

/* A scalar for all three, or a list of 3 (f->cons applies to each). */
int bd_h_diag3(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  double *d = AT(b, f);
  if (is_scalar(v)) {
    double x;
    char g[96];
    if (bd_node_number(v, &x) || !cons_ok(x, f->cons))
      return fail(c, v, p, "expected a number%s or a list of 3, got %s", bd_cons_text[f->cons],
                  bd_got(v, g, sizeof g));
    if (bd_range_check(c, v, p, f->cons, &f->lim, x)) return 2;
    d[0] = d[1] = d[2] = x;
    return 0;
  }
  return bd_get_vecn(c, v, p, 3, f->cons, &f->lim, d);
}

/* One of f->names; its index into an int. */
int bd_h_enum(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  return bd_get_enum(c, v, p, f->names, f->nnames, (int *)AT(b, f));
}

/* An integer from f->lo to f->hi into an int. */
int bd_h_int(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  return get_int(c, v, p, f->lo, f->hi, (int *)AT(b, f));
}
