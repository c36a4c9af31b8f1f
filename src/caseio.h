/* caseio.h: what the files of the case reader share (internal to the library).
 *
 * The reader turns a case file, with its --set overrides, into a bd_spec
 * (docs/case-format.md); every bad input gives one line
 *
 *     FILE:LINE:COL: KEY: expected WHAT[, got 'VALUE']
 *     FILE: --set KEY=VALUE: KEY: expected WHAT[, got 'VALUE']
 *
 * One concern a file, the lower ones knowing nothing of the higher:
 *
 *   number.c      the number rule, bd_parse_number (public)
 *   casemsg.c     the messages, and where a node came from (file or --set)
 *   yamltree.c    the YAML tree: the loader and its caps, the overrides
 *                 grafted into it, bd_case_find
 *   casevalue.c   typed values from nodes, and the handlers of plain keys
 *   caseschema.c  every mapping's table of keys, and the walker that holds a
 *                 mapping to its table
 *   casebuild.c   the spec from the tree: the sections' handlers and the
 *                 checks across keys, bd_case_read*
 *   casedeploy.c  the same for deployment and control
 *   casewrite.c   the case as run (bd_case_write_set), bd_case_locate
 *
 * The tables name their handlers, so caseschema.c points up at the builders'
 * functions; the builders call the walker with the tables.  Every symbol of
 * the library starts with bd_: the functions and tables the files share do
 * too.  No state outside the call: everything goes through cx. */
#ifndef BD_CASEIO_H
#define BD_CASEIO_H
#include <stddef.h>
#include <string.h>
#include <yaml.h>

#include "boomdyn.h"

/* Candidates for boomdyn.h (with `struct yaml_document_s;` forward-declared). */
int bd_case_load(const char *path, yaml_document_t *doc, char *err, size_t errlen);
int bd_case_from_doc(yaml_document_t *doc, const char *path, bd_spec *s, char *err,
                     size_t errlen);
yaml_node_t *bd_case_find(yaml_document_t *doc, const char *dotted);

#define PATHMAX 256          /* a dotted key path */
#define MAXF 24              /* keys in one mapping table */
#define MAXLINKS 1000000     /* beam.links upper bound (also the longest deployment, in links) */
#define MAXSTEPS 2000000000L /* run.max_steps upper bound (fits a 32-bit long) */
#define SETSHOW 160          /* characters of an override shown in a message */

/* ------------------------------------------------------------ context --- */

/* Command-line overrides applied to a document: the nodes that sets[k] added
 * have ids first[k] .. first[k + 1] - 1 (first[nsets]: one past the last
 * grafted node); every node below first[0] came from the file. */
typedef struct graft {
  const char *const *sets;
  int nsets;
  int *first; /* [nsets + 1] */
} graft;

typedef struct cx {
  const char *file;
  yaml_document_t *doc;
  bd_spec *s;
  char *err;
  size_t errlen;
  int has_deploy; /* the case has a top-level `deployment` (set before the values are read) */
  const graft *gr; /* NULL: no overrides */
  const char *base; /* where initial.state_file is found (NULL: beside file) */
  struct seen *boom; /* non-NULL: bd_h_beam reads a boom of beams: and leaves its keys here (casebeams.c) */
} cx;

#if defined(__GNUC__)
#define PRINTF_LIKE(f, a) __attribute__((format(printf, f, a)))
#else
#define PRINTF_LIKE(f, a)
#endif

/* ------------------------------------------------------- node helpers --- */

static inline yaml_node_t *nodeid(const cx *c, int id) { return yaml_document_get_node(c->doc, id); }
static inline const char *sval(const yaml_node_t *n) { return (const char *)n->data.scalar.value; }
static inline int is_scalar(const yaml_node_t *n) { return n && n->type == YAML_SCALAR_NODE; }
static inline int is_seq(const yaml_node_t *n) { return n && n->type == YAML_SEQUENCE_NODE; }
static inline int is_map(const yaml_node_t *n) { return n && n->type == YAML_MAPPING_NODE; }
static inline size_t seqlen(const yaml_node_t *n) {
  return (size_t)(n->data.sequence.items.top - n->data.sequence.items.start);
}
static inline yaml_node_t *seqitem(const cx *c, const yaml_node_t *n, size_t i) {
  return nodeid(c, n->data.sequence.items.start[i]);
}
static inline int key_is(const yaml_node_t *k, const char *name, size_t len) {
  return is_scalar(k) && k->data.scalar.length == len && memcmp(k->data.scalar.value, name, len) == 0;
}
/* First value of key `name` in mapping n (NULL: absent). */
static inline yaml_node_t *map_lookup(const cx *c, const yaml_node_t *n, const char *name) {
  for (yaml_node_pair_t *p = n->data.mapping.pairs.start; p < n->data.mapping.pairs.top; p++)
    if (key_is(nodeid(c, p->key), name, strlen(name))) return nodeid(c, p->value);
  return NULL;
}

/* ----------------------------------------------------------- messages --- */
/* casemsg.c.  Each returns 2 (bad input) with c->err set. */

/* FILE[:LINE:COL]: [PATH: ]MSG at mark m (NULL: no position). */
int bd_fail_mark(cx *c, const yaml_mark_t *m, const char *path, const char *fmt, ...) PRINTF_LIKE(4, 5);
/* At node n (NULL: no position): its mark, or the override that made it. */
int bd_fail_node(cx *c, const yaml_node_t *n, const char *path, const char *fmt, ...) PRINTF_LIKE(4, 5);
/* In override set (before its nodes exist). */
int bd_fail_set(cx *c, int set, const char *path, const char *fmt, ...) PRINTF_LIKE(4, 5);
#define fail(c, n, path, ...) bd_fail_node((c), (n), (path), __VA_ARGS__)

/* The one of two nodes given later (for "not both" messages). */
yaml_node_t *bd_later_of(const cx *c, yaml_node_t *a, yaml_node_t *b);
/* Where node n was given: "line L" or "--set KEY=VALUE". */
const char *bd_node_where(const cx *c, const yaml_node_t *n, char *buf, size_t len);
/* A scalar's text, printable, one line, at most 40 characters shown. */
void bd_scalar_text(const yaml_node_t *n, char *buf, size_t len);
/* "what we got", for the end of a message: 'x', a quoted string 'x', a list of
 * k items, a mapping, nothing. */
const char *bd_got(const yaml_node_t *n, char *buf, size_t len);
/* Dotted paths: parent.key and parent[i] into out[PATHMAX] (silently cut). */
void bd_path_key(char *out, const char *parent, const char *key);
void bd_path_idx(char *out, const char *parent, size_t i);

/* ------------------------------------------------------------- values --- */
/* casevalue.c.  Each getter fails at the node it reads, with its path, and
 * writes its result only when the value is good. */

enum { CN_ANY = 0, CN_NONNEG, CN_POS }; /* a number's sign rule */
extern const char *const bd_cons_text[]; /* "", " >= 0", " > 0" */
static inline int cons_ok(double x, int cons) {
  return cons == CN_ANY || (cons == CN_NONNEG ? x >= 0 : x > 0);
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

/* A plain (untagged, unquoted) scalar that follows the number rule: 0, or
 * bd_parse_number's -1 / -2 (-1 also: not a plain scalar). */
int bd_node_number(const yaml_node_t *n, double *x);
/* x against its key's range r (NULL: none); cons: may it be 0, may it be negative. */
int bd_range_check(cx *c, const yaml_node_t *n, const char *path, int cons, const range *r, double x);
int bd_get_number(cx *c, const yaml_node_t *n, const char *path, int cons, const range *r, double *x);
/* A list of k numbers. */
int bd_get_vecn(cx *c, const yaml_node_t *n, const char *path, size_t k, int cons, const range *r,
                double *out);
/* A nonzero vector, normalised. */
int bd_get_dir3(cx *c, const yaml_node_t *n, const char *path, double out[3]);
/* A string from a closed set; *idx its index. */
int bd_get_enum(cx *c, const yaml_node_t *n, const char *path, const char *const *names, int nn,
                int *idx);
/* A list of at least 2 strictly increasing times into a new array *t (*n of
 * them); nonneg_first: the first must be >= 0. */
int bd_get_times(cx *c, yaml_node_t *v, const char *p, int nonneg_first, const range *r, double **t, int *n);

/* ------------------------------------------------------------- schema --- */
/* caseschema.c.  A mapping is described by a table of keys.  `applies` and
 * `req` are bit masks of "variants" (the value of a `type` / `shape` key, bit
 * 1u << index; mappings without variants use variant 1): a key outside
 * `applies` is an error ("does not apply to type X"), a key in `req` must be
 * present.  The handler gets the value node, its path and the base pointer
 * of the struct the table's offsets refer to; fn == NULL: the parent handles
 * that key.  Entries are written with designated initializers: a field left
 * out is 0 (cons CN_ANY, applies to every variant, not required, no range). */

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
  const keytab *sub;        /* bd_h_map: the nested table */
  const char *const *names; /* bd_h_enum: the values allowed, the index stored as an int */
  int nnames;
  int lo, hi;               /* bd_h_int: the integers allowed */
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
#define UNUSED(x) (void)(x)

/* The keys of one mapping as given: key[i], val[i] for table entry i. */
typedef struct seen {
  yaml_node_t *key[MAXF], *val[MAXF];
} seen;

/* Phase 1: the keys (unknown, duplicate, not applicable, missing). */
int bd_map_collect(cx *c, yaml_node_t *map, const char *path, const keytab *t, unsigned variant,
                   const char *vname, seen *sn);
/* Phase 2: the values, in table order (so a handler may use earlier keys). */
int bd_map_apply(cx *c, const char *path, const keytab *t, void *base, const seen *sn);
/* Both, for a mapping with no checks across its keys. */
int bd_walk_map(cx *c, yaml_node_t *map, const char *path, const keytab *t, unsigned variant,
                const char *vname, void *base, seen *sn);
/* The value or the key node given for `key` (NULL: not given). */
yaml_node_t *bd_seen_val(const seen *sn, const keytab *t, const char *key);
yaml_node_t *bd_seen_key(const seen *sn, const keytab *t, const char *key);
/* The variant of a mapping from its selector key (type, shape, law) into
 * *idx, and its name for messages ("type constant") into vname. */
int bd_pick_variant(cx *c, yaml_node_t *map, const char *path, const keytab *t, int *idx, char *vname,
                    size_t vlen);
/* Both: the variant *idx, then its keys and values (a mapping whose handler
 * needs nothing set between them). */
int bd_walk_variant(cx *c, yaml_node_t *map, const char *path, const keytab *t, void *base, seen *sn, int *idx);

/* The variants (their index: bit V(index) of `applies` and `req`). */
enum { SH_TUBE = 0, SH_SOLID };                                            /* beam.section.shape */
enum { RT_NONE = 0, RT_CONSTANT, RT_SPINUP, RT_EQ26, RT_TABLE, RT_COUNT }; /* base.rotation.type */
enum { TT_NONE = 0, TT_SINE };                                             /* base.translation.type */
enum { DL_EQ20 = 0, DL_EQ21, DL_CONSTANT, DL_TABLE, DL_FEEDBACK, DL_PROFILE, DL_COUNT }; /* deployment.law */
enum { RV_CHAIN = 0, RV_BEAM, RV_DEPLOY };   /* run: what the case is (no key: bd_h_run picks it) */
enum { BV_BEAM = 0, BV_BOOM };               /* beam: the single beam, or a boom of beams: (bd_h_beam) */
enum { CT_RATE = 0, CT_TENSION };            /* control.deployment.type */
extern const char *const bd_mode_names[2];   /* deployment.mode: extrude, retract */

/* The tables the builders walk themselves (the others only through bd_h_map). */
extern const keytab bd_top_tab, bd_body_tab, bd_ref_tab, bd_beam_tab, bd_section_tab, bd_shear_tab,
    bd_rot_tab, bd_trans_tab, bd_anchor_tab, bd_deploy_tab, bd_run_tab, bd_ctl_dep_tab, bd_ctl_thr_tab,
    bd_ctl_plugin_tab, bd_control_tab, bd_base_tab, bd_fbtable_tab, bd_fbinit_tab;

/* ----------------------------------------------------------- handlers --- */
/* What the tables name: one per key that has a reader of its own. */
#define HANDLER(name) int name(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f)
/* casevalue.c: the value into the struct at f->off */
HANDLER(bd_h_num);     /* a number (f->cons, f->lim) */
HANDLER(bd_h_vec3);    /* 3 numbers */
HANDLER(bd_h_dir3);    /* a direction, normalised */
HANDLER(bd_h_rot3);    /* a rotation matrix */
HANDLER(bd_h_inertia); /* principal moments or a 3x3 matrix */
HANDLER(bd_h_diag3);   /* a number for all three, or 3 */
HANDLER(bd_h_enum);    /* one of f->names, its index as an int */
HANDLER(bd_h_int);     /* an integer from f->lo to f->hi into an int */
/* caseschema.c */
HANDLER(bd_h_map); /* a nested mapping described by f->sub, same base pointer */
/* casebuild.c: the sections, by their keys */
HANDLER(bd_h_name);
HANDLER(bd_h_bodies); HANDLER(bd_h_axis); HANDLER(bd_h_axes); HANDLER(bd_h_peraxis);
HANDLER(bd_h_reference); HANDLER(bd_h_ref_source);
HANDLER(bd_h_beam); HANDLER(bd_h_section); HANDLER(bd_h_shear);
HANDLER(bd_h_base); HANDLER(bd_h_fb_force); HANDLER(bd_h_fb_torque); HANDLER(bd_h_fb_initial);
HANDLER(bd_h_fb_state);
HANDLER(bd_h_rotation); HANDLER(bd_h_times); HANDLER(bd_h_omegas); HANDLER(bd_h_translation); HANDLER(bd_h_anchor);
HANDLER(bd_h_run); HANDLER(bd_h_max_steps); HANDLER(bd_h_probes);
HANDLER(bd_h_q); HANDLER(bd_h_u); HANDLER(bd_h_state_file);
/* casedeploy.c */
HANDLER(bd_h_deployment); HANDLER(bd_h_clock_zero); HANDLER(bd_h_dtimes); HANDLER(bd_h_speeds);
HANDLER(bd_h_lengths); HANDLER(bd_h_rates); HANDLER(bd_h_accels);
HANDLER(bd_h_control); HANDLER(bd_h_ctl_deployment); HANDLER(bd_h_ctl_thruster); HANDLER(bd_h_ctl_plugin);
HANDLER(bd_h_plugin_path); HANDLER(bd_h_plugin_symbol); HANDLER(bd_h_plugin_params);

/* ---------------------------------------------------------- the tree --- */
/* yamltree.c */

/* Load a case (the file at path, or buf: its text, named path in messages)
 * and apply the overrides; 0, or 2 with err set.  On success the caller owns
 * *doc (yaml_document_delete) and gr->first (free). */
int bd_load_set(const char *path, const char *buf, size_t len, const char *const *sets, int nsets,
                yaml_document_t *doc, graft *gr, char *err, size_t errlen);

/* ---------------------------------------------------------- the spec --- */
/* casebuild.c */

/* bd_case_from_doc with the graft table of the overrides applied to doc (gr
 * NULL: none), so that messages name them. */
int bd_case_from_doc_at(yaml_document_t *doc, const char *path, const char *base, const graft *gr, bd_spec *s,
                        char *err, size_t errlen);
int bd_case_from_doc_set(yaml_document_t *doc, const char *path, const graft *gr, bd_spec *s, char *err,
                         size_t errlen);
/* The longest the beam of s gets, l = n L + d (after its deployment is read). */
double bd_beam_lmax(const bd_spec *s);
/* The top-level mapping's keys into sn, the default case name into name. 0, or 2. */
int bd_case_top(cx *c, char *name, size_t cap, seen *sn);

/* casebeams.c: a case of several booms (beams:) from a loaded document, with
 * the graft table of its overrides (gr NULL: none).  0, or 2 with err set and
 * ct freed. */
int bd_case_tree_from_doc(yaml_document_t *doc, const char *path, const char *base, const graft *gr,
                          bd_case_tree *ct, char *err, size_t errlen);

/* casewrite.c: c->err = "FILE:LINE:COL: KEY: MSG" for msg = "KEY: MSG" at the
 * node of KEY in c->doc (its section when not given, else the top).  2. */
int bd_locate(cx *c, const char *msg);

#endif
