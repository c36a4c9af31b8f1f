/* caseio.h: what the files of the case reader share (internal to the library).
 *
 * The reader turns a case file, with its --set overrides, into a bd_spec;
 * every bad input gives one line
 *
 *     FILE:LINE:COL: KEY: expected WHAT[, got 'VALUE']
 *     FILE: --set KEY=VALUE: KEY: expected WHAT[, got 'VALUE']
 *
 * (casemsg.c).  Every symbol of the library starts with bd_: the functions
 * the reader's files share do too. */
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

/* ---------------------------------------------------------- the tree --- */
/* yamltree.c */

/* Load a case (the file at path, or buf: its text, named path in messages)
 * and apply the overrides; 0, or 2 with err set.  On success the caller owns
 * *doc (yaml_document_delete) and gr->first (free). */
int bd_load_set(const char *path, const char *buf, size_t len, const char *const *sets, int nsets,
                yaml_document_t *doc, graft *gr, char *err, size_t errlen);

/* ---------------------------------------------------------- the spec --- */
/* the builder (caseio.c) */

/* bd_case_from_doc with the graft table of the overrides applied to doc (gr
 * NULL: none), so that messages name them. */
int bd_case_from_doc_set(yaml_document_t *doc, const char *path, const graft *gr, bd_spec *s, char *err,
                         size_t errlen);

#endif
