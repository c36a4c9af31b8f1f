/* caseio.c: YAML case files -> bd_spec (the schema: docs/case-format.md).
 *
 * The file is loaded with libyaml into a yaml_document_t and the node tree is
 * walked with small per-mapping tables (struct fld): each table lists the keys
 * a mapping allows, the handler that parses each value and where it goes in
 * the spec.  Everything is validated; a bad value gives one line
 *
 *     FILE:LINE:COL: KEY: expected WHAT[, got 'VALUE']
 *
 * with KEY the full dotted path (beam.segment_length, chain.bodies[3].axis)
 * and LINE:COL (1-based) the mark of the offending node: the value for a bad
 * value, the key for an unknown or duplicate key, the enclosing mapping for a
 * missing key.
 *
 * Loading (bd_case_load), building the spec from a loaded document
 * (bd_case_from_doc) and finding a node by dotted path (bd_case_find) are
 * separate so that command-line overrides (`--set a.b[2].c=value`,
 * bd_case_read_set) edit the document between the first two: the value is
 * parsed as a tiny YAML document and its nodes are grafted into the case's
 * tree, which is then validated as usual.  Grafted nodes carry no useful
 * libyaml mark; a table (struct graft) maps their node ids to the override
 * that made them, and the error printer names that override instead of
 * LINE:COL:
 *
 *     FILE: --set KEY=VALUE: KEY: expected WHAT[, got 'VALUE']
 *
 * bd_case_write_set emits the edited document (the case as run) as YAML.
 * bd_case_load, bd_case_from_doc and bd_case_find are not in boomdyn.h;
 * their prototypes are in caseio.h.
 *
 * Adding a key: one line in the mapping's table (a plain number, vector,
 * direction or rotation matrix needs no new code), plus a default in
 * bd_spec_init() or the parent handler, plus a row in docs/case-format.md.
 */
#include "caseio.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <yaml.h>

#define SNAP_TOL 1e-9    /* relative: a deployment length this close to a multiple of L is one */
#define ROT_TOL 1e-9     /* C0 / attitude: orthonormality and det */
#define INERTIA_TOL 1e-9 /* relative: symmetry and PSD of an inertia matrix */
#define PI 3.14159265358979323846

/* ---------------------------------------------------- value helpers --- */

enum { CN_ANY = 0, CN_NONNEG, CN_POS };
static const char *const cons_text[] = {"", " >= 0", " > 0"};
static int cons_ok(double x, int cons) {
  return cons == CN_ANY || (cons == CN_NONNEG ? x >= 0 : x > 0);
}

/* A plain (untagged, unquoted) scalar that follows the number rule (number.c). */
static int parse_number(const yaml_node_t *n, double *x) {
  if (!is_scalar(n) || n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE) return -1;
  return bd_parse_number(sval(n), n->data.scalar.length, x);
}

/* Physically meaningful ranges (docs/case-format.md, Limits), one per
 * number key, in its table entry: a nonzero value must have lo <= |x| <= hi
 * (the sign and whether 0 is allowed are the key's own rule, cons), every
 * number of a list alike.  They exclude values no real boom, tether or base
 * has and that make the run meaningless (rho = 1e-300, rtol = 1e308), not
 * merely unusual ones.  hi == 0: no range. */
typedef struct range {
  double lo, hi;
  const char *unit;
} range;

/* x against its key's range r (NULL: none); cons: may it be 0, may it be negative. */
static int range_check(cx *c, const yaml_node_t *n, const char *path, int cons, const range *r, double x) {
  char g[96], u[24] = "";
  if (!r || r->hi == 0 || x == 0 || (fabs(x) >= r->lo && fabs(x) <= r->hi)) return 0;
  if (r->unit && *r->unit) snprintf(u, sizeof u, " %s", r->unit);
  if (cons == CN_ANY && r->lo == 0)
    return fail(c, n, path, "expected a number from %g to %g%s, got %s", -r->hi, r->hi, u, bd_got(n, g, sizeof g));
  if (cons == CN_ANY)
    return fail(c, n, path, "expected 0 or a number with %g <= |x| <= %g%s, got %s", r->lo, r->hi, u,
                bd_got(n, g, sizeof g));
  if (cons == CN_NONNEG && r->lo > 0)
    return fail(c, n, path, "expected 0 or a number from %g to %g%s, got %s", r->lo, r->hi, u,
                bd_got(n, g, sizeof g));
  return fail(c, n, path, "expected a number from %g to %g%s, got %s", r->lo, r->hi, u, bd_got(n, g, sizeof g));
}

static int get_number(cx *c, const yaml_node_t *n, const char *path, int cons, const range *r, double *x) {
  double d;
  char g[96];
  int pr = parse_number(n, &d);
  if (pr || !cons_ok(d, cons))
    return fail(c, n, path, "expected a number%s, got %s%s", cons_text[cons], bd_got(n, g, sizeof g),
                pr == -2 ? " (beyond the range of a double)" : "");
  if (range_check(c, n, path, cons, r, d)) return 2;
  *x = d;
  return 0;
}

static int get_int(cx *c, const yaml_node_t *n, const char *path, int lo, int hi, int *x) {
  double d;
  char g[96];
  if (parse_number(n, &d) || d != floor(d) || d < lo || d > hi)
    return fail(c, n, path, "expected an integer from %d to %d, got %s", lo, hi, bd_got(n, g, sizeof g));
  *x = (int)d;
  return 0;
}

static int get_vecn(cx *c, const yaml_node_t *n, const char *path, size_t k, int cons, const range *r,
                    double *out) {
  char g[96], p[PATHMAX];
  if (!is_seq(n) || seqlen(n) != k)
    return fail(c, n, path, "expected a list of %zu numbers%s, got %s", k, cons_text[cons],
                bd_got(n, g, sizeof g));
  for (size_t i = 0; i < k; i++) {
    bd_path_idx(p, path, i);
    if (get_number(c, seqitem(c, n, i), p, cons, r, &out[i])) return 2;
  }
  return 0;
}

/* A nonzero vector, normalised. */
static int get_dir3(cx *c, const yaml_node_t *n, const char *path, double out[3]) {
  double v[3], m = 0, r = 0;
  if (get_vecn(c, n, path, 3, CN_ANY, NULL, v)) return 2;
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
    if (get_vecn(c, row, p, 3, CN_ANY, lim, m + 3 * r)) return 2;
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
    if (get_vecn(c, n, path, 3, CN_NONNEG, r, d)) return 2;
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
static int get_enum(cx *c, const yaml_node_t *n, const char *path, const char *const *names, int nn,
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

/* ------------------------------------------------------ the walker --- */
/* A mapping is described by a table of keys.  `applies` and `req` are bit
 * masks of "variants" (the value of a `type` / `shape` key, bit 1u << index;
 * mappings without variants use variant 1): a key outside `applies` is an
 * error ("does not apply to type X"), a key in `req` must be present.  The
 * handler gets the value node, its path and the base pointer of the struct
 * the table's offsets refer to; fn == NULL: the parent handles that key.
 * Entries are written with designated initializers: a field left out is 0
 * (cons CN_ANY, applies to every variant, not required). */

typedef struct fld fld;
typedef struct keytab keytab;
typedef int (*fld_fn)(cx *c, yaml_node_t *v, const char *path, void *base, const fld *f);
struct fld {
  const char *key;
  fld_fn fn;
  size_t off;               /* into the base struct */
  int cons;                 /* CN_* for numbers */
  unsigned applies;         /* 0: every variant */
  unsigned req;             /* variants where required */
  const keytab *sub;        /* h_map: the nested table */
  const char *const *names; /* h_enum: the values allowed, the index stored as an int */
  int nnames;
  int lo, hi;               /* h_int: the integers allowed */
  range lim;                /* numbers: the range (hi == 0: none) */
};

/* A mapping's keys; with variants, their names (bit 1u << index) and the key
 * that picks one (selector; NULL: the parent handler picks it). */
struct keytab {
  const fld *f;
  int n;
  const char *selector;
  const char *const *variants;
  int nvariants;
  int required; /* the selector must be given (else absent means variants[0]) */
};
#define ALWAYS (~0u)
#define V(k) (1u << (k))
#define NF(tab) ((int)(sizeof(tab) / sizeof((tab)[0])))
#define AT(base, f) ((void *)((char *)(base) + (f)->off))
#define KEYS(list) .f = (list), .n = NF(list)
#define ENUM(list) .names = (list), .nnames = NF(list)
#define RANGE(lo, hi, unit) .lim = {(lo), (hi), (unit)}
#define VARIANTS(key, list) .selector = (key), .variants = (list), .nvariants = NF(list)

typedef struct seen {
  yaml_node_t *key[MAXF], *val[MAXF];
} seen;

static int applies(const fld *f, unsigned variant) { return f->applies == 0 || (f->applies & variant); }

/* Phase 1: the keys (unknown, duplicate, not applicable, missing). */
static int map_collect(cx *c, yaml_node_t *map, const char *path, const keytab *t, unsigned variant,
                       const char *vname, seen *sn) {
  char g[96], p[PATHMAX], kt[64];
  const fld *tab = t->f;
  const int nf = t->n;
  memset(sn, 0, sizeof *sn);
  if (!is_map(map)) return fail(c, map, path, "expected a mapping, got %s", bd_got(map, g, sizeof g));
  for (yaml_node_pair_t *pr = map->data.mapping.pairs.start; pr < map->data.mapping.pairs.top; pr++) {
    yaml_node_t *k = nodeid(c, pr->key), *v = nodeid(c, pr->value);
    if (!is_scalar(k)) return fail(c, k, path, "expected a string key, got %s", bd_got(k, g, sizeof g));
    int i;
    for (i = 0; i < nf; i++)
      if (key_is(k, tab[i].key, strlen(tab[i].key))) break;
    bd_scalar_text(k, kt, sizeof kt);
    bd_path_key(p, path, kt);
    if (i == nf) {
      char list[512] = "";
      for (int j = 0; j < nf; j++)
        if (applies(&tab[j], variant)) {
          size_t l = strlen(list);
          snprintf(list + l, sizeof list - l, "%s%s", l ? ", " : "", tab[j].key);
        }
      return fail(c, k, p, "unknown key '%s' (expected one of: %s)", kt, list);
    }
    if (sn->key[i]) {
      char w[SETSHOW + 16];
      return fail(c, k, p, "duplicate key '%s' (first given at %s)", kt,
                  bd_node_where(c, sn->key[i], w, sizeof w));
    }
    if (!applies(&tab[i], variant))
      return fail(c, k, p, "key '%s' does not apply to %s", p, vname ? vname : "this case");
    sn->key[i] = k;
    sn->val[i] = v;
  }
  for (int i = 0; i < nf; i++)
    if ((tab[i].req & variant) && !sn->val[i]) {
      bd_path_key(p, path, tab[i].key);
      if (vname && tab[i].req != ALWAYS)
        return fail(c, map, p, "missing required key (required with %s)", vname);
      return fail(c, map, p, "missing required key");
    }
  return 0;
}

/* Phase 2: the values, in table order (so a handler may use earlier keys). */
static int map_apply(cx *c, const char *path, const keytab *t, void *base, const seen *sn) {
  char p[PATHMAX];
  for (int i = 0; i < t->n; i++)
    if (sn->val[i] && t->f[i].fn) {
      bd_path_key(p, path, t->f[i].key);
      if (t->f[i].fn(c, sn->val[i], p, base, &t->f[i])) return 2;
    }
  return 0;
}

static int walk_map(cx *c, yaml_node_t *map, const char *path, const keytab *t, unsigned variant,
                    const char *vname, void *base, seen *sn) {
  if (map_collect(c, map, path, t, variant, vname, sn)) return 2;
  return map_apply(c, path, t, base, sn);
}

static yaml_node_t *seen_val(const seen *sn, const keytab *t, const char *key) {
  for (int i = 0; i < t->n; i++)
    if (!strcmp(t->f[i].key, key)) return sn->val[i];
  return NULL;
}
static yaml_node_t *seen_key(const seen *sn, const keytab *t, const char *key) {
  for (int i = 0; i < t->n; i++)
    if (!strcmp(t->f[i].key, key)) return sn->key[i];
  return NULL;
}

/* The variant of a mapping from its selector key (type, shape, law) into
 * *idx, and its name for messages ("type constant") into vname. */
static int pick_variant(cx *c, yaml_node_t *map, const char *path, const keytab *t, int *idx, char *vname,
                        size_t vlen) {
  char g[96], p[PATHMAX];
  if (!is_map(map)) return fail(c, map, path, "expected a mapping, got %s", bd_got(map, g, sizeof g));
  bd_path_key(p, path, t->selector);
  yaml_node_t *v = map_lookup(c, map, t->selector);
  if (!v && t->required) return fail(c, map, p, "missing required key");
  *idx = 0;
  if (v && get_enum(c, v, p, t->variants, t->nvariants, idx)) return 2;
  snprintf(vname, vlen, "%s %s", t->selector, t->variants[*idx]);
  return 0;
}

/* ----------------------------------------------------- plain handlers --- */

#define UNUSED(x) (void)(x)

static int h_num(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  return get_number(c, v, p, f->cons, &f->lim, (double *)AT(b, f));
}
static int h_vec3(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  return get_vecn(c, v, p, 3, f->cons, &f->lim, (double *)AT(b, f));
}
static int h_dir3(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  return get_dir3(c, v, p, (double *)AT(b, f));
}
static int h_rot3(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  return get_rot3(c, v, p, (double *)AT(b, f));
}
static int h_inertia(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  return get_inertia(c, v, p, &f->lim, (double *)AT(b, f));
}
/* A scalar for all three, or a list of 3 (f->cons applies to each). */
static int h_diag3(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  double *d = AT(b, f);
  if (is_scalar(v)) {
    double x;
    char g[96];
    if (parse_number(v, &x) || !cons_ok(x, f->cons))
      return fail(c, v, p, "expected a number%s or a list of 3, got %s", cons_text[f->cons],
                  bd_got(v, g, sizeof g));
    if (range_check(c, v, p, f->cons, &f->lim, x)) return 2;
    d[0] = d[1] = d[2] = x;
    return 0;
  }
  return get_vecn(c, v, p, 3, f->cons, &f->lim, d);
}
/* A nested mapping described entirely by f->sub (same base pointer). */
static int h_map(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  seen sn;
  return walk_map(c, v, p, f->sub, 1u, NULL, AT(b, f), &sn);
}

/* One of f->names; its index into an int. */
static int h_enum(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  return get_enum(c, v, p, f->names, f->nnames, (int *)AT(b, f));
}
/* An integer from f->lo to f->hi into an int. */
static int h_int(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  return get_int(c, v, p, f->lo, f->hi, (int *)AT(b, f));
}

/* ---------------------------------------------------------- top level --- */

static int h_name(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  char *name = AT(b, f), g[96];
  size_t cap = sizeof c->s->name - 1;
  if (!is_scalar(v) || v->data.scalar.length == 0 || v->data.scalar.length > cap ||
      strlen(sval(v)) != v->data.scalar.length)
    return fail(c, v, p, "expected a string of 1 to %zu characters, got %s", cap, bd_got(v, g, sizeof g));
  for (const char *q = sval(v); *q; q++)
    if ((unsigned char)*q < 0x20 || *q == 0x7f || *q == '/')
      return fail(c, v, p, "expected a name without '/' or control characters, got %s",
                  bd_got(v, g, sizeof g));
  memcpy(name, sval(v), v->data.scalar.length + 1);
  return 0;
}

/* ---------------------------------------------------------------- chain --- */

static int h_axis(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_body_spec *B = b;
  UNUSED(f);
  if (get_dir3(c, v, p, B->axis[0])) return 2;
  B->ndof = 1;
  return 0;
}

static int h_axes(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_body_spec *B = b;
  char g[96], pi[PATHMAX];
  UNUSED(f);
  if (!is_seq(v) || seqlen(v) < 1 || seqlen(v) > BD_MAXHINGE)
    return fail(c, v, p, "expected a list of 1 to %d axis vectors, got %s", BD_MAXHINGE,
                bd_got(v, g, sizeof g));
  for (size_t i = 0; i < seqlen(v); i++) {
    bd_path_idx(pi, p, i);
    if (get_dir3(c, seqitem(c, v, i), pi, B->axis[i])) return 2;
  }
  B->ndof = (int)seqlen(v);
  return 0;
}

/* stiffness, damping, rest: a scalar for every axis, or one per axis. */
static int h_peraxis(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_body_spec *B = b;
  double *d = AT(b, f), x;
  char g[96];
  if (is_seq(v) && seqlen(v) == (size_t)B->ndof) return get_vecn(c, v, p, seqlen(v), f->cons, &f->lim, d);
  if (is_scalar(v) && !parse_number(v, &x) && cons_ok(x, f->cons)) {
    if (range_check(c, v, p, f->cons, &f->lim, x)) return 2;
    for (int i = 0; i < B->ndof; i++) d[i] = x;
    return 0;
  }
  return fail(c, v, p, "expected a number%s or a list of %d (one per axis), got %s",
              cons_text[f->cons], B->ndof, bd_got(v, g, sizeof g));
}

#define BODY(k, h, m) .key = (k), .fn = (h), .off = offsetof(bd_body_spec, m)
static const fld body_keys[] = {
    {BODY("mass", h_num, mass), .cons = CN_NONNEG, RANGE(1e-9, 1e9, "kg")},
    {BODY("inertia", h_inertia, inertia), RANGE(0, 1e12, "kg m^2")},
    {BODY("r1", h_vec3, r1), RANGE(0, 1e4, "m")},
    {BODY("r2", h_vec3, r2), RANGE(0, 1e4, "m")},
    {BODY("C0", h_rot3, C0)},
    {BODY("axis", h_axis, axis)},
    {BODY("axes", h_axes, axis)},
    {BODY("stiffness", h_peraxis, stiffness), .cons = CN_NONNEG, RANGE(0, 1e12, "N m/rad")},
    {BODY("damping", h_peraxis, damping), .cons = CN_NONNEG, RANGE(0, 1e12, "N m s/rad")},
    {BODY("rest", h_peraxis, rest), RANGE(0, 1e3, "rad")},
    {BODY("force", h_vec3, force), RANGE(0, 1e9, "N")},
    {BODY("torque", h_vec3, torque), RANGE(0, 1e9, "N m")},
};
static const keytab body_tab = {KEYS(body_keys)};

static void body_defaults(bd_body_spec *B) {
  memset(B, 0, sizeof *B);
  B->C0[0] = B->C0[4] = B->C0[8] = 1;
  B->ndof = 1;
  B->axis[0][2] = 1;
}

static int h_bodies(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_spec *s = c->s;
  char g[96], pi[PATHMAX];
  UNUSED(b), UNUSED(f);
  if (!is_seq(v) || seqlen(v) < 1)
    return fail(c, v, p, "expected a non-empty list of bodies, got %s", bd_got(v, g, sizeof g));
  size_t n = seqlen(v);
  s->body = calloc(n, sizeof *s->body);
  if (!s->body) return bd_fail_mark(c, NULL, NULL, "out of memory");
  s->nbody = (int)n;
  s->kind = BD_CHAIN;
  for (size_t i = 0; i < n; i++) {
    bd_body_spec *B = &s->body[i];
    yaml_node_t *bn = seqitem(c, v, i);
    seen sn;
    body_defaults(B);
    bd_path_idx(pi, p, i);
    if (map_collect(c, bn, pi, &body_tab, 1u, NULL, &sn)) return 2;
    if (seen_val(&sn, &body_tab, "axis") && seen_val(&sn, &body_tab, "axes")) {
      char pk[PATHMAX];
      bd_path_key(pk, pi, "axes");
      return fail(c, seen_key(&sn, &body_tab, "axes"), pk,
                  "expected either 'axis' or 'axes', not both");
    }
    if (map_apply(c, pi, &body_tab, B, &sn)) return 2;
  }
  return 0;
}

/* ------------------------------------------------------------ reference --- */

static const char *const ref_names[] = {"tip_y", "tip_z", "tip_deflection", "root_moment"};
static int h_ref_quantity(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  int k;
  if (get_enum(c, v, p, ref_names, NF(ref_names), &k)) return 2;
  *(bd_ref_quantity *)AT(b, f) = (bd_ref_quantity)k;
  return 0;
}
static int h_ref_source(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  char *dst = AT(b, f), g[96];
  size_t cap = sizeof ((bd_reference *)0)->source - 1;
  if (!is_scalar(v) || v->data.scalar.length > cap || strlen(sval(v)) != v->data.scalar.length)
    return fail(c, v, p, "expected a string of at most %zu characters, got %s", cap, bd_got(v, g, sizeof g));
  for (const char *q = sval(v); *q; q++)
    if ((unsigned char)*q < 0x20 || *q == 0x7f || *q == '"' || *q == '\\')
      return fail(c, v, p, "expected text without quotes, backslashes or control characters, got %s",
                  bd_got(v, g, sizeof g));
  memcpy(dst, sval(v), v->data.scalar.length + 1);
  return 0;
}
#define REF(k, h, m) .key = (k), .fn = (h), .off = offsetof(bd_reference, m)
static const fld ref_keys[] = {
    {REF("quantity", h_ref_quantity, quantity)},
    {REF("at_length", h_num, at), .cons = CN_POS},
    {REF("at_time", h_num, at), .cons = CN_NONNEG},
    {REF("value", h_num, value)},
    {REF("band", h_num, band), .cons = CN_POS},
    {REF("source", h_ref_source, source)},
};
static const keytab ref_tab = {KEYS(ref_keys)};

/* reference: a list of at most BD_MAXREF values the run is compared with */
static int h_reference(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_spec *s = c->s;
  char g[96], pi[PATHMAX], pk[PATHMAX];
  UNUSED(b), UNUSED(f);
  if (!is_seq(v) || seqlen(v) < 1 || seqlen(v) > BD_MAXREF)
    return fail(c, v, p, "expected a list of 1 to %d references ({quantity, at_length or at_time, value}), got %s",
                BD_MAXREF, bd_got(v, g, sizeof g));
  s->nref = (int)seqlen(v);
  for (int i = 0; i < s->nref; i++) {
    bd_reference *R = &s->ref[i];
    yaml_node_t *rn = seqitem(c, v, (size_t)i);
    seen sn;
    memset(R, 0, sizeof *R);
    bd_path_idx(pi, p, (size_t)i);
    if (map_collect(c, rn, pi, &ref_tab, 1u, NULL, &sn)) return 2;
    yaml_node_t *kl = seen_key(&sn, &ref_tab, "at_length"), *kt = seen_key(&sn, &ref_tab, "at_time");
    if ((kl != NULL) == (kt != NULL)) {
      bd_path_key(pk, pi, kl ? "at_time" : "at_length");
      return fail(c, kl && kt ? kt : rn, pk, "expected exactly one of 'at_length' (m) and 'at_time' (s)");
    }
    const char *need[] = {"quantity", "value"};
    for (int k = 0; k < 2; k++)
      if (!seen_key(&sn, &ref_tab, need[k])) {
        bd_path_key(pk, pi, need[k]);
        return fail(c, rn, pk, "expected a '%s' in each reference", need[k]);
      }
    if (map_apply(c, pi, &ref_tab, R, &sn)) return 2;
    R->at_length = kl != NULL;
  }
  return 0;
}

static const fld chain_keys[] = {
    {.key = "bodies", .fn = h_bodies, .req = ALWAYS},
};
static const keytab chain_tab = {KEYS(chain_keys)};

/* ----------------------------------------------------------------- beam --- */

static const char *const model_names[] = {"planar", "spatial"};
static const char *const shape_names[] = {"tube", "solid"};

static int h_model(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  int k;
  UNUSED(b), UNUSED(f);
  if (get_enum(c, v, p, model_names, 2, &k)) return 2;
  c->s->kind = k == 0 ? BD_BEAM_PLANAR : BD_BEAM_SPATIAL;
  return 0;
}

enum { SH_TUBE = 0, SH_SOLID = 1 };
#define BEAM(k, h, m) .key = (k), .fn = (h), .off = offsetof(bd_beam_spec, m)
static const fld section_keys[] = {
    {.key = "shape", .req = ALWAYS},
    {BEAM("diameter", h_num, diameter), .cons = CN_POS, .req = ALWAYS, RANGE(1e-6, 10, "m")},
    {BEAM("wall", h_num, wall), .cons = CN_POS, .applies = V(SH_TUBE), .req = V(SH_TUBE),
     RANGE(1e-7, 5, "m")},
};
static const keytab section_tab = {KEYS(section_keys), VARIANTS("shape", shape_names), .required = 1};

static int h_section(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_beam_spec *bm = b;
  char vname[32], pw[PATHMAX], g[96];
  int k;
  seen sn;
  UNUSED(f);
  if (pick_variant(c, v, p, &section_tab, &k, vname, sizeof vname)) return 2;
  bm->section = k == SH_TUBE ? BD_SECTION_TUBE : BD_SECTION_SOLID;
  if (walk_map(c, v, p, &section_tab, V(k), vname, bm, &sn)) return 2;
  if (k == SH_TUBE && bm->wall > bm->diameter / 2) {
    yaml_node_t *w = seen_val(&sn, &section_tab, "wall");
    bd_path_key(pw, p, "wall");
    return fail(c, w, pw, "expected a number > 0 and <= diameter/2 (= %g), got %s", bm->diameter / 2,
                bd_got(w, g, sizeof g));
  }
  return 0;
}

static const fld shear_keys[] = {
    {BEAM("kappa", h_num, kappa), .cons = CN_POS, .req = ALWAYS, RANGE(1e-3, 2, "")},
    {BEAM("G", h_num, G), .cons = CN_POS, .req = ALWAYS, RANGE(1, 1e13, "Pa")},
    {BEAM("area", h_num, area), .cons = CN_POS, RANGE(1e-12, 100, "m^2")},
};
static const keytab shear_tab = {KEYS(shear_keys)};

static int h_shear(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_beam_spec *bm = b;
  seen sn;
  UNUSED(f);
  if (map_collect(c, v, p, &shear_tab, 1u, NULL, &sn)) return 2;
  if (!seen_val(&sn, &shear_tab, "area") && bm->section == BD_SECTION_NONE) {
    char pa[PATHMAX];
    bd_path_key(pa, p, "area");
    return fail(c, v, pa, "missing required key (required without beam.section)");
  }
  return map_apply(c, p, &shear_tab, bm, &sn);
}

static const fld tip_keys[] = {
    {BEAM("mass", h_num, tip_mass), .cons = CN_NONNEG, RANGE(1e-9, 1e9, "kg")},
    {BEAM("inertia", h_diag3, tip_inertia), .cons = CN_NONNEG, RANGE(0, 1e12, "kg m^2")},
    {BEAM("force", h_vec3, tip_force), RANGE(0, 1e9, "N")},
};
static const keytab tip_tab = {KEYS(tip_keys)};

static const char *const mass_model_names[] = {"lumped", "distributed"};
static const char *const root_segment_names[] = {"smooth", "paper"};

static const fld beam_keys[] = {
    {.key = "model", .fn = h_model},
    {BEAM("links", h_int, links), .lo = 1, .hi = MAXLINKS}, /* required without a deployment: h_beam */
    {BEAM("segment_length", h_num, L), .cons = CN_POS, .req = ALWAYS, RANGE(1e-4, 1e3, "m")},
    {BEAM("rho", h_num, rho), .cons = CN_POS, .req = ALWAYS, RANGE(1e-9, 1e5, "kg/m")},
    {BEAM("EI", h_num, EI), .cons = CN_NONNEG, RANGE(1e-12, 1e14, "N m^2")},
    {BEAM("E", h_num, E), .cons = CN_POS, RANGE(1, 1e13, "Pa")},
    {.key = "section", .fn = h_section}, /* before shear: it needs to know */
    {.key = "shear", .fn = h_shear},
    {BEAM("damping", h_num, damping), .cons = CN_NONNEG, RANGE(0, 1e12, "N m s/rad")},
    {BEAM("rayleigh_beta", h_num, beta), .cons = CN_NONNEG, RANGE(0, 1e3, "s")},
    {BEAM("modes", h_int, modes), .lo = 1, .hi = BD_MAXMODES},
    {.key = "tip", .fn = h_map, .sub = &tip_tab},
    {BEAM("mass_model", h_enum, mass_distributed), ENUM(mass_model_names)},
    {BEAM("root_segment", h_enum, root_paper), ENUM(root_segment_names)},
};
static const keytab beam_tab = {KEYS(beam_keys)};

static int h_beam(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_beam_spec *bm = AT(b, f);
  char pk[PATHMAX];
  seen sn;
  c->s->kind = BD_BEAM_PLANAR;
  if (map_collect(c, v, p, &beam_tab, 1u, NULL, &sn)) return 2;
  yaml_node_t *kl = seen_key(&sn, &beam_tab, "links");
  bd_path_key(pk, p, "links");
  if (kl && c->has_deploy)
    return fail(c, kl, pk,
                "key '%s' does not apply with a deployment (n follows from deployment.start_length)",
                pk);
  if (!kl && !c->has_deploy)
    return fail(c, v, pk, "missing required key (required without a deployment)");
  yaml_node_t *kei = seen_key(&sn, &beam_tab, "EI"), *ke = seen_key(&sn, &beam_tab, "E");
  if (kei && ke) {
    yaml_node_t *later = bd_later_of(c, kei, ke);
    bd_path_key(pk, p, later == ke ? "E" : "EI");
    return fail(c, later, pk, "expected either 'EI' or 'E' (with 'section'), not both");
  }
  if (!kei && !ke) {
    bd_path_key(pk, p, "EI");
    return fail(c, v, pk, "missing required key (give 'EI', or 'E' with 'section')");
  }
  if (ke && !seen_val(&sn, &beam_tab, "section")) {
    bd_path_key(pk, p, "section");
    return fail(c, v, pk, "missing required key (required with 'E')");
  }
  if (map_apply(c, p, &beam_tab, bm, &sn)) return 2;
  if (!kei) bm->EI = -1;
  return 0;
}

/* ----------------------------------------------------------------- base --- */

static const char *const rot_names[] = {"none", "constant", "spinup", "eq26", "table"};
static const bd_rot_kind rot_kinds[] = {BD_ROT_NONE, BD_ROT_CONSTANT, BD_ROT_SPINUP, BD_ROT_EQ26,
                                        BD_ROT_TABLE};
enum { RT_NONE = 0, RT_CONSTANT, RT_SPINUP, RT_EQ26, RT_TABLE };

/* A list of at least 2 strictly increasing times into a new array *t (*n of
 * them); nonneg_first: the first must be >= 0.  The error names the first
 * element out of order. */
static int get_times(cx *c, yaml_node_t *v, const char *p, int nonneg_first, const range *r, double **t, int *n) {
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
    if (get_number(c, it, pi, i == 0 && nonneg_first ? CN_NONNEG : CN_ANY, r, &(*t)[i])) return 2;
    if (i > 0 && !((*t)[i] > (*t)[i - 1]))
      return fail(c, it, pi, "expected a time > %g (strictly increasing), got %s", (*t)[i - 1],
                  bd_got(it, g, sizeof g));
  }
  return 0;
}

static int h_times(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_rot_spec *r = b;
  return get_times(c, v, p, 0, &f->lim, &r->tab_t, &r->ntab);
}

static int h_omegas(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_rot_spec *r = b;
  char g[96], pi[PATHMAX];
  if (!is_seq(v) || seqlen(v) != (size_t)r->ntab)
    return fail(c, v, p, "expected a list of %d vectors (one per time), got %s", r->ntab,
                bd_got(v, g, sizeof g));
  r->tab_w = calloc(3 * (size_t)r->ntab, sizeof *r->tab_w);
  if (!r->tab_w) return bd_fail_mark(c, NULL, NULL, "out of memory");
  for (size_t i = 0; i < seqlen(v); i++) {
    bd_path_idx(pi, p, i);
    if (get_vecn(c, seqitem(c, v, i), pi, 3, CN_ANY, &f->lim, r->tab_w + 3 * i)) return 2;
  }
  return 0;
}

#define ROT(k, h, m) .key = (k), .fn = (h), .off = offsetof(bd_rot_spec, m)
static const fld rot_keys[] = {
    {.key = "type"},
    {ROT("omega", h_vec3, omega), .applies = V(RT_CONSTANT), .req = V(RT_CONSTANT), RANGE(0, 1e3, "rad/s")},
    {ROT("axis", h_dir3, omega), .applies = V(RT_SPINUP) | V(RT_EQ26)},
    {ROT("omega0", h_num, omega0), .applies = V(RT_SPINUP), RANGE(0, 1e3, "rad/s")},
    {ROT("omega1", h_num, omega1), .applies = V(RT_SPINUP) | V(RT_EQ26), .req = V(RT_SPINUP),
     RANGE(0, 1e3, "rad/s")},
    {ROT("t0", h_num, t0), .applies = V(RT_SPINUP), RANGE(0, 1e9, "s")},
    {ROT("t1", h_num, t1), .applies = V(RT_SPINUP) | V(RT_EQ26), .req = V(RT_SPINUP), RANGE(0, 1e9, "s")},
    {ROT("bias", h_vec3, bias), .applies = V(RT_EQ26), RANGE(0, 1e3, "rad/s")},
    {ROT("times", h_times, tab_t), .applies = V(RT_TABLE), .req = V(RT_TABLE), RANGE(0, 1e9, "s")},
    {ROT("omegas", h_omegas, tab_w), .applies = V(RT_TABLE), .req = V(RT_TABLE),
     RANGE(0, 1e3, "rad/s")}, /* after times */
};
static const keytab rot_tab = {KEYS(rot_keys), VARIANTS("type", rot_names)};

static int h_rotation(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_rot_spec *r = &c->s->rot;
  char vname[32], pk[PATHMAX], g[96];
  int k;
  seen sn;
  UNUSED(b), UNUSED(f);
  if (pick_variant(c, v, p, &rot_tab, &k, vname, sizeof vname)) return 2;
  r->kind = rot_kinds[k];
  if (k == RT_SPINUP || k == RT_EQ26) {
    r->omega[0] = r->omega[1] = 0, r->omega[2] = 1; /* axis b3 */
  }
  if (k == RT_EQ26) {
    r->omega1 = 0.0174533;
    r->t1 = 600;
    r->bias[0] = 0.001, r->bias[1] = r->bias[2] = 0;
  }
  if (walk_map(c, v, p, &rot_tab, V(k), vname, r, &sn)) return 2;
  yaml_node_t *t1 = seen_val(&sn, &rot_tab, "t1");
  bd_path_key(pk, p, "t1");
  if (k == RT_SPINUP && !(r->t1 > r->t0))
    return fail(c, t1, pk, "expected a number > t0 (= %g), got %s", r->t0, bd_got(t1, g, sizeof g));
  if (k == RT_EQ26 && !(r->t1 > 0))
    return fail(c, t1, pk, "expected a number > 0, got %s", bd_got(t1, g, sizeof g));
  return 0;
}

static const char *const trans_names[] = {"none", "sine"};
enum { TT_NONE = 0, TT_SINE };
#define TRANS(k, h, m) .key = (k), .fn = (h), .off = offsetof(bd_trans_spec, m)
static const fld trans_keys[] = {
    {.key = "type"},
    {TRANS("direction", h_dir3, direction), .applies = V(TT_SINE), .req = V(TT_SINE)},
    {TRANS("amplitude", h_num, amplitude), .cons = CN_NONNEG, .applies = V(TT_SINE), .req = V(TT_SINE),
     RANGE(0, 1e3, "m")},
    {TRANS("frequency", h_num, frequency), .cons = CN_POS, .applies = V(TT_SINE), .req = V(TT_SINE),
     RANGE(1e-9, 1e4, "Hz")},
    {TRANS("phase", h_num, phase), .applies = V(TT_SINE), RANGE(0, 1e3, "rad")},
};
static const keytab trans_tab = {KEYS(trans_keys), VARIANTS("type", trans_names)};

static int h_translation(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_trans_spec *t = &c->s->trans;
  char vname[32];
  int k;
  seen sn;
  UNUSED(b), UNUSED(f);
  if (pick_variant(c, v, p, &trans_tab, &k, vname, sizeof vname)) return 2;
  t->kind = k == TT_SINE ? BD_TRANS_SINE : BD_TRANS_NONE;
  return walk_map(c, v, p, &trans_tab, V(k), vname, t, &sn);
}

#define SPEC(k, h, m) .key = (k), .fn = (h), .off = offsetof(bd_spec, m)
static const fld anchor_keys[] = {
    {SPEC("direction", h_dir3, anchor_dir)},
    {SPEC("d", h_num, anchor_d), .cons = CN_NONNEG, RANGE(0, 1e3, "m")},
};
static const keytab anchor_tab = {KEYS(anchor_keys)};

/* base.anchor: d does not apply with a deployment (it follows from start_length). */
static int h_anchor(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  seen sn;
  UNUSED(f);
  if (map_collect(c, v, p, &anchor_tab, 1u, NULL, &sn)) return 2;
  yaml_node_t *kd = seen_key(&sn, &anchor_tab, "d");
  if (kd && c->has_deploy) {
    char pk[PATHMAX];
    bd_path_key(pk, p, "d");
    return fail(c, kd, pk,
                "key '%s' does not apply with a deployment (d follows from deployment.start_length)",
                pk);
  }
  return map_apply(c, p, &anchor_tab, b, &sn);
}

static const fld base_keys[] = {
    {.key = "rotation", .fn = h_rotation},
    {.key = "translation", .fn = h_translation},
    {.key = "anchor", .fn = h_anchor},
    {SPEC("attitude", h_rot3, C_NB0)},
};
static const keytab base_tab = {KEYS(base_keys)};

/* ----------------------------------------------------------- deployment --- */

static const char *const law_names[] = {"eq20", "eq21", "constant", "table", "feedback", "profile"};
static const bd_deploy_law law_kinds[] = {BD_DEPLOY_EQ20, BD_DEPLOY_EQ21, BD_DEPLOY_CONSTANT,
                                          BD_DEPLOY_TABLE, BD_DEPLOY_FEEDBACK, BD_DEPLOY_PROFILE};
enum { DL_EQ20 = 0, DL_EQ21, DL_CONSTANT, DL_TABLE, DL_FEEDBACK, DL_PROFILE };
static const char *const mode_names[] = {"extrude", "retract"};

static int h_clock_zero(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_deploy_spec *d = b;
  if (get_number(c, v, p, f->cons, &f->lim, &d->clock_zero_length)) return 2;
  d->has_clock_zero = 1;
  return 0;
}

static int h_dtimes(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_deploy_spec *d = b;
  return get_times(c, v, p, 1, &f->lim, &d->tab_t, &d->ntab);
}

/* A list of numbers, one per time (after times), into a new array *x. */
static int get_per_time(cx *c, yaml_node_t *v, const char *p, const bd_deploy_spec *d, const fld *f, double **x) {
  const int cons = f->cons;
  char g[96];
  if (!is_seq(v) || seqlen(v) != (size_t)d->ntab)
    return fail(c, v, p, "expected a list of %d numbers%s (one per time), got %s", d->ntab, cons_text[cons],
                bd_got(v, g, sizeof g));
  *x = malloc((size_t)d->ntab * sizeof **x);
  if (!*x) return bd_fail_mark(c, NULL, NULL, "out of memory");
  return get_vecn(c, v, p, seqlen(v), cons, &f->lim, *x);
}

/* Law table: one speed >= 0 per time (after times), not all zero. */
static int h_speeds(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_deploy_spec *d = b;
  if (get_per_time(c, v, p, d, f, &d->tab_v)) return 2;
  double vmax = 0;
  for (int i = 0; i < d->ntab; i++) vmax = fmax(vmax, d->tab_v[i]);
  if (!(vmax > 0)) return fail(c, v, p, "expected at least one speed > 0, got all zero");
  return 0;
}

/* The limits of every deployed length: at least one link out, at most
 * MAXLINKS links (the messages; the checks stay with their keys). */
static int fail_short(cx *c, const yaml_node_t *n, const char *path, double L) {
  char g[96];
  return fail(c, n, path, "expected a number >= beam.segment_length (= %g: at least one link out), got %s", L,
              bd_got(n, g, sizeof g));
}
static int fail_long(cx *c, const yaml_node_t *n, const char *path, double lmax) {
  char g[96];
  return fail(c, n, path, "expected a number <= %g (%d links of beam.segment_length), got %s", lmax, MAXLINKS,
              bd_got(n, g, sizeof g));
}

/* Law profile: l at each time.  They give the mode (retract: the last below
 * the first), start_length and final_length, and move monotonically from the
 * first to the last, each one at least one link out. */
static int h_lengths(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_deploy_spec *d = b;
  char g[96], pi[PATHMAX];
  const double L = c->s->beam.L, lmax = (double)MAXLINKS * L;
  if (get_per_time(c, v, p, d, f, &d->tab_l)) return 2;
  const int n = d->ntab;
  const double l0 = d->tab_l[0], l1 = d->tab_l[n - 1];
  for (int i = 0; i < n; i++) {
    yaml_node_t *it = seqitem(c, v, (size_t)i);
    bd_path_idx(pi, p, (size_t)i);
    if (!(d->tab_l[i] >= L)) return fail_short(c, it, pi, L);
    if (d->tab_l[i] > lmax) return fail_long(c, it, pi, lmax);
  }
  if (l1 == l0) {
    yaml_node_t *it = seqitem(c, v, (size_t)(n - 1));
    bd_path_idx(pi, p, (size_t)(n - 1));
    return fail(c, it, pi, "expected a length other than lengths[0] (= %g: the motion must end elsewhere), got %s",
                l0, bd_got(it, g, sizeof g));
  }
  const double sg = l1 < l0 ? -1.0 : 1.0;
  for (int i = 1; i < n - 1; i++) {
    const double prev = d->tab_l[i - 1], x = d->tab_l[i];
    if (!(sg * (x - prev) >= 0 && sg * (l1 - x) >= 0)) {
      yaml_node_t *it = seqitem(c, v, (size_t)i);
      bd_path_idx(pi, p, (size_t)i);
      return fail(c, it, pi,
                  "expected a number from %g to %g (the lengths move monotonically from lengths[0] = %g to "
                  "lengths[%d] = %g), got %s",
                  fmin(prev, l1), fmax(prev, l1), l0, n - 1, l1, bd_got(it, g, sizeof g));
    }
  }
  d->retract = l1 < l0;
  d->start_length = l0;
  d->final_length = l1;
  return 0;
}

/* Law profile: l' at each time (after lengths), with the mode's sign or 0. */
static int h_rates(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_deploy_spec *d = b;
  char g[96], pi[PATHMAX];
  if (get_per_time(c, v, p, d, f, &d->tab_ld)) return 2;
  for (int i = 0; i < d->ntab; i++)
    if (d->retract ? d->tab_ld[i] > 0 : d->tab_ld[i] < 0) {
      yaml_node_t *it = seqitem(c, v, (size_t)i);
      bd_path_idx(pi, p, (size_t)i);
      return fail(c, it, pi, "expected a number %s 0 (%s: lengths[%d] = %g %s lengths[0] = %g), got %s",
                  d->retract ? "<=" : ">=", d->retract ? "a retraction" : "an extrusion", d->ntab - 1, d->final_length,
                  d->retract ? "<" : ">", d->start_length, bd_got(it, g, sizeof g));
    }
  return 0;
}

/* Law profile: l'' at each time (optional: without it the interpolant is cubic). */
static int h_accels(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  return get_per_time(c, v, p, b, f, &((bd_deploy_spec *)b)->tab_ldd);
}

#define DEPLOY(k, h, m) .key = (k), .fn = (h), .off = offsetof(bd_deploy_spec, m)
#define DL_EQ (V(DL_EQ20) | V(DL_EQ21))
#define DL_GIVEN (DL_EQ | V(DL_CONSTANT) | V(DL_TABLE)) /* start, final and mode given, not from samples */
static const fld deploy_keys[] = {
    {.key = "law"}, /* required: pick_variant */
    {DEPLOY("mode", h_enum, retract), ENUM(mode_names), .applies = DL_GIVEN,
     .req = V(DL_CONSTANT) | V(DL_TABLE)},
    {DEPLOY("start_length", h_num, start_length), .cons = CN_POS, .applies = DL_GIVEN | V(DL_FEEDBACK),
     .req = DL_GIVEN | V(DL_FEEDBACK), RANGE(1e-4, 1e6, "m")},
    {DEPLOY("final_length", h_num, final_length), .cons = CN_POS, .applies = DL_GIVEN, .req = DL_GIVEN,
     RANGE(1e-4, 1e6, "m")},
    {DEPLOY("v_max", h_num, v_max), .cons = CN_POS, .applies = DL_EQ, .req = DL_EQ, RANGE(1e-9, 1e3, "m/s")},
    {DEPLOY("t_max", h_num, t_max), .cons = CN_POS, .applies = DL_EQ, .req = DL_EQ, RANGE(1e-6, 1e9, "s")},
    {DEPLOY("clock_zero_length", h_clock_zero, clock_zero_length), .cons = CN_NONNEG, .applies = DL_EQ,
     RANGE(0, 1e6, "m")},
    {DEPLOY("speed", h_num, speed), .cons = CN_POS, .applies = V(DL_CONSTANT), .req = V(DL_CONSTANT),
     RANGE(1e-9, 1e3, "m/s")},
    {DEPLOY("times", h_dtimes, tab_t), .applies = V(DL_TABLE) | V(DL_PROFILE),
     .req = V(DL_TABLE) | V(DL_PROFILE), RANGE(0, 1e9, "s")},
    {DEPLOY("speeds", h_speeds, tab_v), .cons = CN_NONNEG, .applies = V(DL_TABLE),
     .req = V(DL_TABLE), RANGE(0, 1e3, "m/s")}, /* after times */
    {DEPLOY("start_rate", h_num, start_rate), .applies = V(DL_FEEDBACK), RANGE(0, 1e3, "m/s")},
    {DEPLOY("min_length", h_num, min_length), .cons = CN_POS, .applies = V(DL_FEEDBACK),
     RANGE(1e-4, 1e6, "m")},
    {DEPLOY("max_length", h_num, max_length), .cons = CN_POS, .applies = V(DL_FEEDBACK),
     RANGE(1e-4, 1e6, "m")},
    {DEPLOY("lengths", h_lengths, tab_l), .cons = CN_POS, .applies = V(DL_PROFILE),
     .req = V(DL_PROFILE), RANGE(1e-4, 1e6, "m")}, /* after times */
    {DEPLOY("rates", h_rates, tab_ld), .applies = V(DL_PROFILE), .req = V(DL_PROFILE),
     RANGE(0, 1e3, "m/s")}, /* after lengths */
    {DEPLOY("accels", h_accels, tab_ldd), .applies = V(DL_PROFILE), RANGE(0, 1e4, "m/s^2")},
};
static const keytab deploy_tab = {KEYS(deploy_keys), VARIANTS("law", law_names), .required = 1};

/* Law profile: the interpolant between the samples moves monotonically too
 * (to 1e-9 L, the events' tolerance); the error marks the larger rate of the
 * interval where it first moves back. */
static int profile_monotone(cx *c, const char *p, const bd_deploy_spec *d, const seen *sn) {
  double t_at, back;
  int i = bd_deploy_profile_backtrack(d, 1e-9 * c->s->beam.L, &t_at, &back);
  if (!i) return 0;
  char g[96], pr[PATHMAX], pi[PATHMAX];
  int k = fabs(d->tab_ld[i]) >= fabs(d->tab_ld[i - 1]) ? i : i - 1;
  yaml_node_t *nr = seen_val(sn, &deploy_tab, "rates"), *it = seqitem(c, nr, (size_t)k);
  bd_path_key(pr, p, "rates");
  bd_path_idx(pi, pr, (size_t)k);
  return fail(c, it, pi,
              "expected rates%s that keep the interpolated length monotone: between times[%d] = %g s and "
              "times[%d] = %g s it moves back %.3g m (at t = %.9g s), got %s",
              d->tab_ldd ? " and accels" : "", i - 1, d->tab_t[i - 1], i, d->tab_t[i], back, t_at,
              bd_got(it, g, sizeof g));
}

/* The chain at the start: l = n L + d with d in [0, L) for an extrusion (a new
 * link enters when d reaches L) and d in (0, L] for a retraction (a link goes
 * in when d reaches 0).  A length within SNAP_TOL of a multiple of L is one. */
static void deploy_start(bd_spec *s) {
  const bd_deploy_spec *d = &s->deploy;
  double L = s->beam.L, l = d->start_length, r = l / L, k = nearbyint(r), dd;
  int n;
  if (fabs(r - k) <= SNAP_TOL * r) {
    n = d->retract ? (int)k - 1 : (int)k;
    dd = d->retract ? L : 0;
  } else {
    n = (int)floor(r);
    dd = fmin(fmax(l - n * L, 0), L);
  }
  if (n < 1) n = 1, dd = fmin(fmax(l - L, 0), L); /* a retraction from just above L */
  s->beam.links = n;
  s->anchor_d = dd;
}

/* law feedback: the stroke [min_length, max_length] (defaults: one link,
 * start_length) holds start_length; the chain at the start follows the
 * extrusion convention (d in [0, L)); the run turns it round when the law
 * first moves inward from d = 0 (integrate.c). */
static int feedback_range(cx *c, const char *p, const seen *sn, bd_spec *s) {
  bd_deploy_spec *d = &s->deploy;
  const double L = s->beam.L, lmax = (double)MAXLINKS * L;
  char pk[PATHMAX], g[96];
  yaml_node_t *nmin = seen_val(sn, &deploy_tab, "min_length"), *nmax = seen_val(sn, &deploy_tab, "max_length");
  if (!nmin) d->min_length = L;
  if (!nmax) d->max_length = d->start_length;
  bd_path_key(pk, p, "min_length");
  if (nmin && !(d->min_length >= L)) return fail_short(c, nmin, pk, L);
  if (nmin && !(d->min_length <= d->start_length))
    return fail(c, nmin, pk, "expected a number <= start_length (= %g), got %s", d->start_length,
                bd_got(nmin, g, sizeof g));
  bd_path_key(pk, p, "max_length");
  if (nmax && !(d->max_length >= d->start_length))
    return fail(c, nmax, pk, "expected a number >= start_length (= %g), got %s", d->start_length,
                bd_got(nmax, g, sizeof g));
  if (nmax && d->max_length > lmax) return fail_long(c, nmax, pk, lmax);
  d->retract = 0;
  d->final_length = d->start_length;
  deploy_start(s);
  return 0;
}

static int h_deployment(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_spec *s = c->s;
  bd_deploy_spec *d = &s->deploy;
  char vname[32], pk[PATHMAX], g[96];
  int k;
  seen sn;
  UNUSED(b), UNUSED(f);
  if (s->kind == BD_CHAIN) /* case_build catches this first */
    return fail(c, v, p, "key 'deployment' does not apply to a chain (deployment needs a beam)");
  if (pick_variant(c, v, p, &deploy_tab, &k, vname, sizeof vname)) return 2;
  d->law = law_kinds[k];
  d->retract = k == DL_EQ21; /* eq20: extrude, eq21: retract unless `mode` says otherwise */
  if (k == DL_PROFILE) /* say why these do not apply */
    for (yaml_node_pair_t *pr = v->data.mapping.pairs.start; pr < v->data.mapping.pairs.top; pr++) {
      yaml_node_t *kn = nodeid(c, pr->key);
      static const char *const given[] = {"mode", "start_length", "final_length"};
      for (int i = 0; i < 3; i++)
        if (key_is(kn, given[i], strlen(given[i]))) {
          bd_path_key(pk, p, given[i]);
          return fail(c, kn, pk,
                      "key '%s' does not apply to law profile (the mode, start and final length follow from lengths)",
                      pk);
        }
    }
  if (walk_map(c, v, p, &deploy_tab, V(k), vname, d, &sn)) return 2;
  if (k == DL_PROFILE) { /* the samples' own checks: h_lengths, h_rates */
    if (profile_monotone(c, p, d, &sn)) return 2;
    deploy_start(s);
    return 0;
  }
  const double L = s->beam.L, lmax = (double)MAXLINKS * L;
  const char *mode = mode_names[d->retract];
  yaml_node_t *ns = seen_val(&sn, &deploy_tab, "start_length");
  yaml_node_t *nl = seen_val(&sn, &deploy_tab, "final_length");
  bd_path_key(pk, p, "start_length");
  if (!(d->start_length >= L)) return fail_short(c, ns, pk, L);
  if (d->start_length > lmax) return fail_long(c, ns, pk, lmax);
  if (k == DL_FEEDBACK) return feedback_range(c, p, &sn, s);
  bd_path_key(pk, p, "final_length");
  if (!d->retract && !(d->final_length > d->start_length))
    return fail(c, nl, pk, "expected a number > start_length (= %g) for mode %s, got %s",
                d->start_length, mode, bd_got(nl, g, sizeof g));
  if (d->retract && !(d->final_length >= L)) return fail_short(c, nl, pk, L);
  if (d->retract && !(d->final_length < d->start_length))
    return fail(c, nl, pk, "expected a number < start_length (= %g) for mode %s, got %s",
                d->start_length, mode, bd_got(nl, g, sizeof g));
  if (d->final_length > lmax) return fail_long(c, nl, pk, lmax);
  if (d->has_clock_zero) {
    yaml_node_t *nz = seen_val(&sn, &deploy_tab, "clock_zero_length");
    bd_path_key(pk, p, "clock_zero_length");
    if (!d->retract && d->clock_zero_length > d->start_length)
      return fail(c, nz, pk, "expected a number from 0 to start_length (= %g) for mode %s, got %s",
                  d->start_length, mode, bd_got(nz, g, sizeof g));
    if (d->retract && d->clock_zero_length < d->start_length)
      return fail(c, nz, pk, "expected a number >= start_length (= %g) for mode %s, got %s",
                  d->start_length, mode, bd_got(nz, g, sizeof g));
    /* Eq. (20)'s rate falls to 0 at t_max, after it has moved 3/4 v_max t_max:
     * a clock zero farther than that from start_length never reaches it. */
    double reach = 0.75 * d->v_max * d->t_max;
    if (k == DL_EQ20 && !(fabs(d->start_length - d->clock_zero_length) < reach))
      return fail(c, nz, pk,
                  "expected a number less than 0.75 v_max t_max (= %g, the farthest law eq20 "
                  "moves) from start_length (= %g), got %s",
                  reach, d->start_length, bd_got(nz, g, sizeof g));
  }
  deploy_start(s);
  return 0;
}

/* ------------------------------------------------------------------ run --- */

static const char *const solver_names[] = {"auto",        "bdf-dense", "bdf-gmres",     "bdf-pgmres",
                                           "bdf2-pgmres", "adams",     "esdirk3-pgmres"};
static const bd_solver_kind solver_kinds[] = {BD_SOLVER_AUTO,        BD_SOLVER_BDF_DENSE, BD_SOLVER_BDF_GMRES,
                                              BD_SOLVER_BDF_PGMRES,  BD_SOLVER_BDF2_PGMRES, BD_SOLVER_ADAMS,
                                              BD_SOLVER_ESDIRK3_PGMRES};
/* Variants of `run`: what the case is. */
enum { RV_CHAIN = 0, RV_BEAM, RV_DEPLOY };
static const char *const run_vnames[] = {"a chain", "a case without a deployment", "a deployment"};

static int h_solver(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  int k;
  UNUSED(f);
  if (get_enum(c, v, p, solver_names, NF(solver_names), &k)) return 2;
  ((bd_run_spec *)b)->solver = solver_kinds[k];
  return 0;
}

static int h_max_steps(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  double x;
  char g[96];
  UNUSED(f);
  if (parse_number(v, &x) || x != floor(x) || x < 1 || x > (double)MAXSTEPS)
    return fail(c, v, p, "expected an integer from 1 to %ld, got %s", MAXSTEPS, bd_got(v, g, sizeof g));
  ((bd_run_spec *)b)->max_steps = (long)x;
  return 0;
}

/* The longest the beam gets, l = n L + d (after `deployment`). */
static double beam_lmax(const bd_spec *s) {
  if (s->deploy.law == BD_DEPLOY_FEEDBACK) return s->deploy.max_length;
  if (s->deploy.law != BD_DEPLOY_NONE) return fmax(s->deploy.start_length, s->deploy.final_length);
  return s->beam.links * s->beam.L + s->anchor_d;
}

static int h_probes(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_run_spec *r = b;
  char g[96], pi[PATHMAX];
  double lmax = beam_lmax(c->s);
  if (!is_seq(v) || seqlen(v) > BD_MAXPROBE)
    return fail(c, v, p, "expected a list of at most %d numbers >= 0 (m from the tip), got %s",
                BD_MAXPROBE, bd_got(v, g, sizeof g));
  for (size_t i = 0; i < seqlen(v); i++) {
    yaml_node_t *it = seqitem(c, v, i);
    bd_path_idx(pi, p, i);
    if (get_number(c, it, pi, CN_NONNEG, &f->lim, &r->probe[i])) return 2;
    if (r->probe[i] > lmax)
      return fail(c, it, pi, "expected a number from 0 to %g (the longest the beam gets), got %s",
                  lmax, bd_got(it, g, sizeof g));
  }
  r->nprobe = (int)seqlen(v);
  return 0;
}

#define RUN(k, h, m) .key = (k), .fn = (h), .off = offsetof(bd_run_spec, m)
static const fld run_keys[] = {
    {RUN("t_end", h_num, t_end), .cons = CN_POS, RANGE(1e-9, 1e9, "s")},
    {RUN("hold", h_num, hold), .cons = CN_NONNEG, .applies = V(RV_DEPLOY), RANGE(0, 1e9, "s")},
    {RUN("output_interval", h_num, output_interval), .cons = CN_POS, RANGE(1e-9, 1e9, "s")},
    {RUN("solver", h_solver, solver)},
    {RUN("rtol", h_num, rtol), .cons = CN_POS, RANGE(1e-15, 1e-2, "")},
    {RUN("atol", h_num, atol), .cons = CN_POS, RANGE(1e-20, 1e-2, "")},
    {RUN("max_step", h_num, max_step), .cons = CN_NONNEG, RANGE(1e-12, 1e9, "s")},
    {RUN("max_steps", h_max_steps, max_steps)},
    {RUN("probes", h_probes, probe), .applies = V(RV_BEAM) | V(RV_DEPLOY), RANGE(0, 1e6, "m")},
    {RUN("vtk_interval", h_num, vtk_interval), .cons = CN_NONNEG, .applies = V(RV_BEAM) | V(RV_DEPLOY),
     RANGE(1e-6, 1e9, "s")},
    /* how many natural frequencies per row of frequencies.csv */
    {RUN("frequencies", h_int, frequencies), .lo = 1, .hi = 64, .applies = V(RV_BEAM) | V(RV_DEPLOY)},
    {RUN("t_start", h_num, t_start), .cons = CN_NONNEG, RANGE(0, 1e9, "s")},
};
/* its variants are what the case is (h_run picks one) */
static const keytab run_tab = {KEYS(run_keys), VARIANTS(NULL, run_vnames)};

/* run: everything optional; t_end stays -1 when absent (the `run` command
 * checks that a case without a deployment has one). */
static int h_run(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_run_spec *r = AT(b, f);
  int k = c->s->kind == BD_CHAIN ? RV_CHAIN : c->has_deploy ? RV_DEPLOY : RV_BEAM;
  seen sn;
  if (map_collect(c, v, p, &run_tab, V(k), run_tab.variants[k], &sn)) return 2;
  yaml_node_t *kt = seen_key(&sn, &run_tab, "t_end"), *kh = seen_key(&sn, &run_tab, "hold");
  if (kt && kh) {
    char pk[PATHMAX];
    yaml_node_t *later = bd_later_of(c, kt, kh);
    bd_path_key(pk, p, later == kh ? "hold" : "t_end");
    return fail(c, later, pk, "expected either 't_end' or 'hold', not both");
  }
  return map_apply(c, p, &run_tab, r, &sn);
}

/* -------------------------------------------------------------- control --- */
/* control (docs/theory.md 12): deployment (the l'' law of deployment.law
 * feedback, 12.2), thruster (a PD law on the tip, 12.3), or plugin (a user
 * function returning both, 12.4). */

static const char *const ctl_names[] = {"rate", "tension"};
enum { CT_RATE = 0, CT_TENSION };
#define CTL(k, h, m) .key = (k), .fn = (h), .off = offsetof(bd_control_spec, m)
static const fld ctl_dep_keys[] = {
    {.key = "type"}, /* required: pick_variant */
    {CTL("target_length", h_num, target_length), .cons = CN_POS, .req = ALWAYS, RANGE(1e-4, 1e6, "m")},
    {CTL("length_gain", h_num, length_gain), .cons = CN_NONNEG, .req = ALWAYS, RANGE(0, 1e9, "")},
    {CTL("rate_gain", h_num, rate_gain), .cons = CN_NONNEG, .req = ALWAYS, RANGE(0, 1e9, "")},
    {CTL("rate_limit", h_num, rate_limit), .cons = CN_POS, .req = V(CT_RATE), RANGE(1e-9, 1e3, "m/s")},
    {CTL("accel_limit", h_num, accel_limit), .cons = CN_POS, RANGE(1e-9, 1e4, "m/s^2")},
    {CTL("limit_gain", h_num, limit_gain), .cons = CN_POS, .applies = V(CT_TENSION), RANGE(1e-6, 1e6, "1/s")},
};
static const keytab ctl_dep_tab = {KEYS(ctl_dep_keys), VARIANTS("type", ctl_names), .required = 1};

static int h_ctl_deployment(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_control_spec *k = b;
  bd_deploy_spec *d = &c->s->deploy;
  char vname[32], pk[PATHMAX], g[96];
  int t;
  seen sn;
  UNUSED(f);
  if (pick_variant(c, v, p, &ctl_dep_tab, &t, vname, sizeof vname)) return 2;
  k->law = t == CT_RATE ? BD_CTL_RATE : BD_CTL_TENSION;
  k->limit_gain = 1.0;
  if (walk_map(c, v, p, &ctl_dep_tab, V(t), vname, k, &sn)) return 2;
  if (d->law != BD_DEPLOY_FEEDBACK)
    return fail(c, v, p, "expected deployment.law feedback with it (otherwise the length is prescribed)");
  yaml_node_t *nt = seen_val(&sn, &ctl_dep_tab, "target_length");
  bd_path_key(pk, p, "target_length");
  if (k->target_length < d->min_length || k->target_length > d->max_length)
    return fail(c, nt, pk, "expected a number from deployment.min_length (= %g) to deployment.max_length (= %g), got %s",
                d->min_length, d->max_length, bd_got(nt, g, sizeof g));
  if (t == CT_TENSION && c->s->kind == BD_BEAM_SPATIAL)
    return fail(c, v, p, "type tension is for planar beams (beam.model planar)");
  return 0;
}

static const fld ctl_thr_keys[] = {
    {CTL("kp", h_num, kp), .cons = CN_NONNEG, .req = ALWAYS, RANGE(0, 1e9, "N/m")},
    {CTL("kd", h_num, kd), .cons = CN_NONNEG, .req = ALWAYS, RANGE(0, 1e9, "N s/m")},
    {CTL("max_force", h_num, max_force), .cons = CN_POS, RANGE(1e-9, 1e9, "N")},
};
static const keytab ctl_thr_tab = {KEYS(ctl_thr_keys)};
static int h_ctl_thruster(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  seen sn;
  UNUSED(f);
  ((bd_control_spec *)b)->thruster = 1;
  return walk_map(c, v, p, &ctl_thr_tab, 1u, NULL, b, &sn);
}

/* a string of printable characters, at most cap - 1 of them */
static int get_text(cx *c, yaml_node_t *v, const char *p, char *dst, size_t cap, const char *what) {
  char g[96];
  if (!is_scalar(v) || v->data.scalar.length == 0 || v->data.scalar.length > cap - 1 ||
      strlen(sval(v)) != v->data.scalar.length)
    return fail(c, v, p, "expected %s of 1 to %zu characters, got %s", what, cap - 1, bd_got(v, g, sizeof g));
  for (const char *q = sval(v); *q; q++)
    if ((unsigned char)*q < 0x20 || *q == 0x7f)
      return fail(c, v, p, "expected %s without control characters, got %s", what, bd_got(v, g, sizeof g));
  memcpy(dst, sval(v), v->data.scalar.length + 1);
  return 0;
}
static int h_plugin_path(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  UNUSED(f);
  return get_text(c, v, p, ((bd_control_spec *)b)->plugin_path, BD_PLUGIN_PATHMAX,
                  "a path to a shared library (relative: to the working directory)");
}
static int h_plugin_symbol(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_control_spec *k = b;
  char g[96];
  UNUSED(f);
  if (get_text(c, v, p, k->plugin_symbol, sizeof k->plugin_symbol, "a C function name")) return 2;
  for (const char *q = k->plugin_symbol; *q; q++)
    if (!(*q == '_' || (*q >= 'a' && *q <= 'z') || (*q >= 'A' && *q <= 'Z') || (q > k->plugin_symbol && *q >= '0' && *q <= '9')))
      return fail(c, v, p, "expected a C identifier (letters, digits, '_'), got %s", bd_got(v, g, sizeof g));
  return 0;
}
static int h_plugin_params(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_control_spec *k = b;
  char g[96];
  if (!is_seq(v) || seqlen(v) > BD_MAXPARAM)
    return fail(c, v, p, "expected a list of at most %d numbers, got %s", BD_MAXPARAM, bd_got(v, g, sizeof g));
  k->nparam = (int)seqlen(v);
  return get_vecn(c, v, p, seqlen(v), CN_ANY, &f->lim, k->param);
}
static const fld ctl_plugin_keys[] = {
    {.key = "path", .fn = h_plugin_path, .req = ALWAYS},
    {.key = "symbol", .fn = h_plugin_symbol, .req = ALWAYS},
    {.key = "params", .fn = h_plugin_params, RANGE(0, 1e12, "")},
};
static const keytab ctl_plugin_tab = {KEYS(ctl_plugin_keys)};
static int h_ctl_plugin(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  seen sn;
  UNUSED(f);
  ((bd_control_spec *)b)->plugin = 1;
  return walk_map(c, v, p, &ctl_plugin_tab, 1u, NULL, b, &sn);
}

static const fld control_keys[] = {
    {.key = "deployment", .fn = h_ctl_deployment},
    {.key = "thruster", .fn = h_ctl_thruster},
    {.key = "plugin", .fn = h_ctl_plugin},
};
static const keytab control_tab = {KEYS(control_keys)};

static int h_control(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_spec *s = c->s;
  bd_control_spec *k = &s->control;
  seen sn;
  UNUSED(b), UNUSED(f);
  if (s->kind == BD_CHAIN) return fail(c, v, p, "key 'control' does not apply to a chain (control needs a beam)");
  if (map_collect(c, v, p, &control_tab, 1u, NULL, &sn)) return 2;
  yaml_node_t *kp = seen_key(&sn, &control_tab, "plugin");
  yaml_node_t *kdp = seen_key(&sn, &control_tab, "deployment");
  yaml_node_t *kt = seen_key(&sn, &control_tab, "thruster");
  if (kp && (kdp || kt)) {
    yaml_node_t *other = kdp ? kdp : kt, *later = bd_later_of(c, kp, other);
    char pk[PATHMAX];
    bd_path_key(pk, p, later == kp ? "plugin" : kdp ? "deployment" : "thruster");
    return fail(c, later, pk, "expected either 'plugin' (it returns l'' and the tip force) or 'deployment'/'thruster', "
                "not both");
  }
  if (!kp && !kdp && !kt) return fail(c, v, p, "expected at least one of 'deployment', 'thruster', 'plugin'");
  return map_apply(c, p, &control_tab, k, &sn);
}

/* -------------------------------------------------------------- initial --- */

/* Total hinge DOF of the spec (the length of q). */
static int spec_ndof(const bd_spec *s) {
  int n = 0;
  if (s->kind == BD_CHAIN)
    for (int i = 0; i < s->nbody; i++) n += s->body[i].ndof;
  else
    n = s->beam.links * (s->kind == BD_BEAM_SPATIAL ? 2 : 1);
  return n;
}

static int get_state(cx *c, yaml_node_t *v, const char *p, const range *r, double **x, int *nx) {
  int n = spec_ndof(c->s);
  char g[96];
  /* a deploying beam: the chain at the run's start follows from the law (and
   * run.t_start of a restart), so the count is checked after compilation */
  if (c->has_deploy && c->s->kind != BD_CHAIN && is_seq(v) && seqlen(v) >= 1 && seqlen(v) <= 2 * MAXLINKS)
    n = (int)seqlen(v);
  if (!is_seq(v) || seqlen(v) != (size_t)n)
    return fail(c, v, p, "expected a list of %d numbers (one per hinge DOF), got %s", n,
                bd_got(v, g, sizeof g));
  *x = calloc((size_t)n, sizeof **x);
  if (!*x) return bd_fail_mark(c, NULL, NULL, "out of memory");
  *nx = n;
  return get_vecn(c, v, p, (size_t)n, CN_ANY, r, *x);
}
static int h_q(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  UNUSED(b);
  return get_state(c, v, p, &f->lim, &c->s->q0, &c->s->nq0);
}
static int h_u(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  UNUSED(b);
  return get_state(c, v, p, &f->lim, &c->s->u0, &c->s->nu0);
}
static const fld initial_keys[] = {
    {.key = "q", .fn = h_q, RANGE(0, 1e3, "rad")},
    {.key = "u", .fn = h_u, RANGE(0, 1e4, "rad/s")},
};
static const keytab initial_tab = {KEYS(initial_keys)};

/* ------------------------------------------------------------ the case --- */

static const fld top_keys[] = {
    {SPEC("name", h_name, name)},
    {.key = "chain", .fn = h_map, .sub = &chain_tab},
    {SPEC("beam", h_beam, beam)},
    {.key = "base", .fn = h_map, .sub = &base_tab},
    {SPEC("gravity", h_vec3, gravity), RANGE(0, 1e4, "m/s^2")},
    {SPEC("deployment", h_deployment, deploy)}, /* after beam: needs L */
    {SPEC("control", h_control, control)},      /* after deployment: its law */
    {SPEC("run", h_run, run)},                  /* after deployment: probes need the length */
    {.key = "initial", .fn = h_map, .sub = &initial_tab}, /* last: needs the DOF */
    {.key = "reference", .fn = h_reference},
};
static const keytab top_tab = {KEYS(top_keys)};

/* Default name: the file's basename without .yaml / .yml. */
static void default_name(const char *path, char *name, size_t cap) {
  const char *b = strrchr(path, '/');
  b = b ? b + 1 : path;
  size_t n = strlen(b);
  if (n > 5 && !strcmp(b + n - 5, ".yaml"))
    n -= 5;
  else if (n > 4 && !strcmp(b + n - 4, ".yml"))
    n -= 4;
  if (n == 0) b = "case", n = 4;
  if (n > cap - 1) n = cap - 1;
  memcpy(name, b, n);
  name[n] = 0;
}

static int case_build(cx *c) {
  bd_spec *s = c->s;
  yaml_node_t *root = yaml_document_get_root_node(c->doc);
  char g[96];
  seen sn;
  if (!root || (is_scalar(root) && root->data.scalar.length == 0)) {
    yaml_mark_t m = {0, 0, 0};
    return bd_fail_mark(c, &m, NULL, "expected a YAML mapping at top level");
  }
  if (!is_map(root))
    return fail(c, root, NULL, "expected a YAML mapping at top level, got %s", bd_got(root, g, sizeof g));
  default_name(c->file, s->name, sizeof s->name);
  if (map_collect(c, root, "", &top_tab, 1u, NULL, &sn)) return 2;
  yaml_node_t *kc = seen_key(&sn, &top_tab, "chain"), *kb = seen_key(&sn, &top_tab, "beam");
  if (kc && kb) {
    yaml_node_t *later = bd_later_of(c, kc, kb);
    return fail(c, later, later == kb ? "beam" : "chain",
                "expected exactly one of 'chain' or 'beam', got both");
  }
  if (!kc && !kb)
    return fail(c, root, "chain", "missing required key (give exactly one of 'chain' or 'beam')");
  yaml_node_t *kd = seen_key(&sn, &top_tab, "deployment");
  if (kd && kc)
    return fail(c, kd, "deployment",
                "key 'deployment' does not apply to a chain (deployment needs a beam)");
  c->has_deploy = kd != NULL;
  if (map_apply(c, "", &top_tab, s, &sn)) return 2;
  /* cross-section checks */
  if (s->deploy.law == BD_DEPLOY_FEEDBACK && s->control.law == BD_CTL_NONE && !s->control.plugin)
    return fail(c, bd_case_find(c->doc, "deployment.law"), "deployment.law",
                "law feedback needs its l'' law: control.deployment (rate or tension) or control.plugin");
  if (s->deploy.law == BD_DEPLOY_FEEDBACK && s->run.t_end < 0)
    return fail(c, root, "run.t_end", "missing required key (a feedback deployment has no end of its own)");
  if (s->kind != BD_CHAIN && !c->has_deploy && s->anchor_d > s->beam.L) {
    yaml_node_t *d = bd_case_find(c->doc, "base.anchor.d");
    return fail(c, d, "base.anchor.d", "expected a number <= beam.segment_length (= %g), got %s",
                s->beam.L, bd_got(d, g, sizeof g));
  }
  return 0;
}

int bd_case_from_doc_set(yaml_document_t *doc, const char *path, const graft *gr, bd_spec *s, char *err,
                         size_t errlen) {
  cx c = {path, doc, s, err, errlen, 0, gr};
  bd_spec_init(s);
  if (case_build(&c)) {
    bd_spec_free(s);
    bd_spec_init(s);
    return 2;
  }
  return 0;
}

/* Build a spec from a loaded document (path: for messages and the default
 * name).  Calls bd_spec_init(s); on failure s is freed and re-initialised. */
int bd_case_from_doc(yaml_document_t *doc, const char *path, bd_spec *s, char *err, size_t errlen) {
  return bd_case_from_doc_set(doc, path, NULL, s, err, errlen);
}

/* A case (the file path, or buf: its text, named path in messages) with the
 * overrides applied, into s. */
static int read_case(const char *path, const char *buf, size_t len, const char *const *sets, int nsets,
                     bd_spec *s, char *err, size_t errlen) {
  yaml_document_t doc;
  graft gr;
  if (err && errlen) err[0] = 0;
  bd_spec_init(s);
  if (bd_load_set(path, buf, len, sets, nsets, &doc, &gr, err, errlen)) return 2;
  int rc = bd_case_from_doc_set(&doc, path, &gr, s, err, errlen);
  yaml_document_delete(&doc);
  free(gr.first);
  return rc;
}

int bd_case_read_buffer(const char *name, const char *buf, size_t len, const char *const *sets, int nsets,
                        bd_spec *s, char *err, size_t errlen) {
  return read_case(name, buf ? buf : "", buf ? len : 0, sets, nsets, s, err, errlen);
}

int bd_case_read_set(const char *path, const char *const *sets, int nsets, bd_spec *s, char *err,
                     size_t errlen) {
  return read_case(path, NULL, 0, sets, nsets, s, err, errlen);
}

int bd_case_read(const char *path, bd_spec *s, char *err, size_t errlen) {
  return bd_case_read_set(path, NULL, 0, s, err, errlen);
}
