/* yamltree.c: the case as a YAML tree: loaded with caps, edited by --set
 * overrides, searched by dotted path.
 *
 * Loading (bd_case_load), building the spec from a loaded document
 * (casebuild.c) and finding a node by dotted path (bd_case_find) are
 * separate so that command-line overrides (`--set a.b[2].c=value`,
 * bd_load_set) edit the document between the first two: the value is parsed
 * as a tiny YAML document and its nodes are grafted into the case's tree,
 * which is then validated as usual.  Grafted nodes carry no useful libyaml
 * mark; a table (struct graft) maps their node ids to the override that made
 * them, and the messages (casemsg.c) name that override instead of LINE:COL.
 * Nothing here knows the schema, except that run.t_end and run.hold replace
 * each other. */
#include "caseio.h"

#include <errno.h>
#include <limits.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* The node at a dotted path ("base.rotation.omega", "chain.bodies[2].mass",
 * "initial.q[0]") of a loaded case document, or NULL.  The first of
 * duplicate keys wins (the reader rejects duplicates anyway). */
yaml_node_t *bd_case_find(yaml_document_t *doc, const char *dotted) {
  yaml_node_t *n = yaml_document_get_root_node(doc);
  const char *p = dotted;
  if (!p || !*p) return n;
  while (n && *p) {
    if (*p == '[') {
      char *end;
      if (p[1] < '0' || p[1] > '9') return NULL;
      unsigned long i = strtoul(p + 1, &end, 10);
      if (*end != ']' || !is_seq(n) || i >= seqlen(n)) return NULL;
      n = yaml_document_get_node(doc, n->data.sequence.items.start[i]);
      p = end + 1;
    } else {
      size_t k = strcspn(p, ".[");
      if (k == 0 || !is_map(n)) return NULL;
      yaml_node_t *hit = NULL;
      for (yaml_node_pair_t *pr = n->data.mapping.pairs.start; pr < n->data.mapping.pairs.top && !hit;
           pr++)
        if (key_is(yaml_document_get_node(doc, pr->key), p, k))
          hit = yaml_document_get_node(doc, pr->value);
      n = hit;
      p += k;
    }
    if (*p == '.') {
      p++;
      if (!*p || *p == '.' || *p == '[') return NULL;
    } else if (*p && *p != '[') {
      return NULL;
    }
  }
  return n;
}

/* ------------------------------------------------------------ loading --- */
/* The document is built from libyaml's event stream (not yaml_parser_load) so
 * that hostile input costs little and the tree is plain:
 *  - at most BD_CASE_MAXBYTES bytes, BD_CASE_MAXDEPTH levels of nesting,
 *    BD_CASE_MAXNODES nodes and BD_CASE_MAXTEXT bytes of scalar text (aliases
 *    expanded: one large anchored scalar aliased many times), enforced while
 *    parsing (libyaml's own scanner is
 *    quadratic in the nesting depth, so the depth cap keeps rejection fast);
 *  - no tags: `!!str 1.0e-12` is refused, as a quoted '1.0e-12' is;
 *  - an alias is expanded into a copy of its anchor's node, so an override
 *    changes exactly its own path and the case as run carries no alias. */

/* What went wrong while loading: a libyaml error (parser holds it) or ours. */
typedef struct lderr {
  int parser;        /* 1: see the parser's error fields */
  yaml_mark_t mark;
  char msg[256];
} lderr;

typedef struct ldframe {
  int id;            /* the open sequence or mapping */
  int key;           /* mapping: the key waiting for its value (0: none) */
  int lastkey;       /* mapping: the key of the value last attached */
  size_t items;      /* sequence: items so far */
  char *anchor;      /* its anchor, registered when it is complete (no self-reference) */
} ldframe;

typedef struct ldanchor {
  char *name;
  int id;
} ldanchor;

typedef struct loader {
  yaml_document_t *doc;
  ldframe stack[BD_CASE_MAXDEPTH + 1];
  int depth;
  ldanchor *anc;
  int nanc, capanc;
  size_t text;       /* bytes of scalar text so far, aliases expanded */
  lderr *e;
} loader;

static int ld_nodes(const loader *l) { return (int)(l->doc->nodes.top - l->doc->nodes.start); }

/* The dotted path of the value the next node would be (for messages). */
static void ld_path(const loader *l, char *out, size_t len) {
  size_t j = 0;
  out[0] = 0;
  for (int i = 0; i < l->depth && j + 1 < len; i++) {
    const ldframe *f = &l->stack[i];
    const int top = i == l->depth - 1; /* where the next node goes; below: the open child */
    yaml_node_t *n = yaml_document_get_node(l->doc, f->id);
    if (n && n->type == YAML_SEQUENCE_NODE) {
      j += (size_t)snprintf(out + j, len - j, "[%zu]", top ? f->items : f->items - 1);
    } else {
      yaml_node_t *k = yaml_document_get_node(l->doc, top ? f->key : f->lastkey);
      if (!k || k->type != YAML_SCALAR_NODE) break;
      j += (size_t)snprintf(out + j, len - j, "%s%.*s", j ? "." : "",
                            (int)(k->data.scalar.length > 64 ? 64 : k->data.scalar.length),
                            (const char *)k->data.scalar.value);
    }
    if (j >= len) j = len - 1;
  }
  for (char *p = out; *p; p++)
    if ((unsigned char)*p < 0x20 || *p == 0x7f) *p = '?';
}

static int ld_fail(loader *l, const yaml_mark_t *m, const char *fmt, ...) PRINTF_LIKE(3, 4);
static int ld_fail(loader *l, const yaml_mark_t *m, const char *fmt, ...) {
  va_list ap;
  l->e->parser = 0;
  l->e->mark = *m;
  va_start(ap, fmt);
  vsnprintf(l->e->msg, sizeof l->e->msg, fmt, ap);
  va_end(ap);
  return -1;
}

/* Hang node id under the open collection (or make it the root). */
static int ld_attach(loader *l, int id) {
  if (l->depth == 0) return 0; /* the first node added is the root (id 1) */
  ldframe *f = &l->stack[l->depth - 1];
  yaml_node_t *n = yaml_document_get_node(l->doc, f->id);
  if (n->type == YAML_SEQUENCE_NODE) {
    f->items++;
    return yaml_document_append_sequence_item(l->doc, f->id, id) ? 0 : -1;
  }
  if (!f->key) {
    f->key = id;
    return 0;
  }
  int k = f->key;
  f->key = 0;
  f->lastkey = k;
  return yaml_document_append_mapping_pair(l->doc, f->id, k, id) ? 0 : -1;
}

static int ld_anchor(loader *l, const yaml_char_t *name, int id) {
  if (!name) return 0;
  if (l->nanc == l->capanc) {
    int cap = l->capanc ? 2 * l->capanc : 16;
    ldanchor *a = realloc(l->anc, (size_t)cap * sizeof *a);
    if (!a) return -1;
    l->anc = a, l->capanc = cap;
  }
  size_t n = strlen((const char *)name);
  char *s = malloc(n + 1);
  if (!s) return -1;
  memcpy(s, name, n + 1);
  l->anc[l->nanc].name = s;
  l->anc[l->nanc++].id = id;
  return 0;
}

/* A copy of node id (and everything under it) under depth open collections;
 * the new id, 0 out of memory, -1 too deep, -2 too many nodes. */
static int ld_copy(loader *l, int id, int depth) {
  yaml_node_t *n = yaml_document_get_node(l->doc, id);
  /* depth: collections open above it; a collection here is one more level */
  if (n->type != YAML_SCALAR_NODE && depth >= BD_CASE_MAXDEPTH) return -1;
  if (ld_nodes(l) >= BD_CASE_MAXNODES) return -2;
  yaml_mark_t sm = n->start_mark, em = n->end_mark;
  int out = 0;
  if (n->type == YAML_SCALAR_NODE) {
    if ((l->text += n->data.scalar.length) > BD_CASE_MAXTEXT) return -3;
    out = yaml_document_add_scalar(l->doc, NULL, n->data.scalar.value, (int)n->data.scalar.length,
                                   n->data.scalar.style);
  } else if (n->type == YAML_SEQUENCE_NODE) {
    out = yaml_document_add_sequence(l->doc, NULL, n->data.sequence.style);
    /* the node array may move as nodes are added: index, never hold pointers */
    for (size_t i = 0; out > 0; i++) {
      n = yaml_document_get_node(l->doc, id);
      if (i >= (size_t)(n->data.sequence.items.top - n->data.sequence.items.start)) break;
      int v = ld_copy(l, n->data.sequence.items.start[i], depth + 1);
      if (v <= 0) return v;
      if (!yaml_document_append_sequence_item(l->doc, out, v)) return 0;
    }
  } else if (n->type == YAML_MAPPING_NODE) {
    out = yaml_document_add_mapping(l->doc, NULL, n->data.mapping.style);
    for (size_t i = 0; out > 0; i++) {
      n = yaml_document_get_node(l->doc, id);
      if (i >= (size_t)(n->data.mapping.pairs.top - n->data.mapping.pairs.start)) break;
      int kid = n->data.mapping.pairs.start[i].key, vid = n->data.mapping.pairs.start[i].value;
      int k = ld_copy(l, kid, depth + 1);
      if (k <= 0) return k;
      int v = ld_copy(l, vid, depth + 1);
      if (v <= 0) return v;
      if (!yaml_document_append_mapping_pair(l->doc, out, k, v)) return 0;
    }
  }
  if (out > 0) {
    yaml_node_t *c = yaml_document_get_node(l->doc, out);
    c->start_mark = sm, c->end_mark = em;
  }
  return out;
}

static int ld_tag(loader *l, const yaml_event_t *ev, const yaml_char_t *tag) {
  char p[PATHMAX], t[48];
  if (!tag) return 0;
  ld_path(l, p, sizeof p);
  snprintf(t, sizeof t, "%.40s", (const char *)tag);
  for (char *q = t; *q; q++)
    if ((unsigned char)*q < 0x20 || *q == 0x7f) *q = '?';
  if (!strncmp(t, "tag:yaml.org,2002:", 18)) { /* show !!str as written */
    memmove(t + 2, t + 18, strlen(t + 18) + 1);
    t[0] = t[1] = '!';
  }
  return ld_fail(l, &ev->start_mark, "%s%sexpected a value without a YAML tag, got tag '%s'", p,
                 *p ? ": " : "", t);
}

/* A second document: reported at its first node, as a reader would see it. */
static int ld_second_doc(yaml_parser_t *ps, loader *l, const yaml_event_t *ev) {
  yaml_event_t nx;
  yaml_mark_t m = ev->start_mark;
  if (yaml_parser_parse(ps, &nx)) {
    if (nx.type != YAML_DOCUMENT_END_EVENT) m = nx.start_mark;
    yaml_event_delete(&nx);
  }
  return ld_fail(l, &m, "expected a single YAML document, got a second one");
}

/* An alias: a copy of its anchor's node into *id, within the caps. */
static int ld_alias(loader *l, const yaml_event_t *ev, int *id) {
  int k = l->nanc - 1;
  while (k >= 0 && strcmp(l->anc[k].name, (const char *)ev->data.alias.anchor)) k--;
  if (k < 0)
    return ld_fail(l, &ev->start_mark, "alias '*%.40s' names no complete anchor before it",
                   (const char *)ev->data.alias.anchor);
  *id = ld_copy(l, l->anc[k].id, l->depth);
  if (*id == -1)
    return ld_fail(l, &ev->start_mark, "nested too deeply (more than %d levels of lists and mappings)",
                   BD_CASE_MAXDEPTH);
  if (*id == -2)
    return ld_fail(l, &ev->start_mark, "too large (more than %d YAML nodes with aliases expanded)",
                   BD_CASE_MAXNODES);
  if (*id == -3)
    return ld_fail(l, &ev->start_mark, "too large (more than %d bytes of text with aliases expanded)",
                   BD_CASE_MAXTEXT);
  if (*id == 0) return ld_fail(l, &ev->start_mark, "out of memory reading YAML");
  yaml_document_get_node(l->doc, *id)->start_mark = ev->start_mark;
  return 0;
}

/* A scalar: a new node *id, within the caps. */
static int ld_scalar(loader *l, const yaml_event_t *ev, int *id) {
  if (ld_tag(l, ev, ev->data.scalar.tag)) return -1;
  if (ld_nodes(l) >= BD_CASE_MAXNODES)
    return ld_fail(l, &ev->start_mark, "too large (more than %d YAML nodes)", BD_CASE_MAXNODES);
  if ((l->text += ev->data.scalar.length) > BD_CASE_MAXTEXT)
    return ld_fail(l, &ev->start_mark, "too large (more than %d bytes of text with aliases expanded)",
                   BD_CASE_MAXTEXT);
  if (ev->data.scalar.length > INT_MAX ||
      !(*id = yaml_document_add_scalar(l->doc, NULL, ev->data.scalar.value, (int)ev->data.scalar.length,
                                       ev->data.scalar.style)))
    return ld_fail(l, &ev->start_mark, "out of memory reading YAML");
  return 0;
}

/* The start of a sequence or mapping: a new node, attached now and opened on
 * the stack; its anchor is registered when it is complete (ld_close). */
static int ld_open(loader *l, const yaml_event_t *ev) {
  int seq = ev->type == YAML_SEQUENCE_START_EVENT;
  if (ld_tag(l, ev, seq ? ev->data.sequence_start.tag : ev->data.mapping_start.tag)) return -1;
  if (l->depth >= BD_CASE_MAXDEPTH)
    return ld_fail(l, &ev->start_mark, "nested too deeply (more than %d levels of lists and mappings)",
                   BD_CASE_MAXDEPTH);
  if (ld_nodes(l) >= BD_CASE_MAXNODES)
    return ld_fail(l, &ev->start_mark, "too large (more than %d YAML nodes)", BD_CASE_MAXNODES);
  int id = seq ? yaml_document_add_sequence(l->doc, NULL, ev->data.sequence_start.style)
               : yaml_document_add_mapping(l->doc, NULL, ev->data.mapping_start.style);
  if (!id) return ld_fail(l, &ev->start_mark, "out of memory reading YAML");
  yaml_document_get_node(l->doc, id)->start_mark = ev->start_mark;
  if (ld_attach(l, id)) return ld_fail(l, &ev->start_mark, "out of memory reading YAML");
  ldframe *f = &l->stack[l->depth++];
  f->id = id, f->key = f->lastkey = 0, f->items = 0, f->anchor = NULL;
  const yaml_char_t *anchor = seq ? ev->data.sequence_start.anchor : ev->data.mapping_start.anchor;
  if (anchor) {
    size_t n = strlen((const char *)anchor);
    if (!(f->anchor = malloc(n + 1))) return ld_fail(l, &ev->start_mark, "out of memory reading YAML");
    memcpy(f->anchor, anchor, n + 1);
  }
  return 0;
}

/* The end of the open sequence or mapping: its end mark, and its anchor. */
static int ld_close(loader *l, const yaml_event_t *ev) {
  ldframe *f = &l->stack[--l->depth];
  int rc = 0;
  yaml_document_get_node(l->doc, f->id)->end_mark = ev->end_mark;
  if (f->anchor) {
    if (ld_anchor(l, (const yaml_char_t *)f->anchor, f->id))
      rc = ld_fail(l, &ev->start_mark, "out of memory reading YAML");
    free(f->anchor);
    f->anchor = NULL;
  }
  return rc;
}

/* One document from the parser's events into *doc (initialised here). */
static int ld_run(yaml_parser_t *ps, yaml_document_t *doc, lderr *e) {
  loader L, *l = &L;
  yaml_event_t ev;
  int rc = 0, ndoc = 0, done = 0;
  memset(l, 0, sizeof L);
  memset(e, 0, sizeof *e);
  l->doc = doc, l->e = e;
  if (!yaml_document_initialize(doc, NULL, NULL, NULL, 1, 1)) {
    e->parser = 0;
    snprintf(e->msg, sizeof e->msg, "out of memory reading YAML");
    return -1;
  }
  while (!done && !rc) {
    if (!yaml_parser_parse(ps, &ev)) {
      e->parser = 1;
      rc = -1;
      break;
    }
    int id = 0; /* a complete node to attach: a scalar or an alias's copy */
    const yaml_char_t *anchor = NULL;
    switch (ev.type) {
    case YAML_STREAM_END_EVENT:
      done = 1;
      break;
    case YAML_DOCUMENT_START_EVENT:
      if (ndoc++) rc = ld_second_doc(ps, l, &ev);
      break;
    case YAML_ALIAS_EVENT:
      rc = ld_alias(l, &ev, &id);
      break;
    case YAML_SCALAR_EVENT:
      rc = ld_scalar(l, &ev, &id);
      anchor = ev.data.scalar.anchor;
      break;
    case YAML_SEQUENCE_START_EVENT:
    case YAML_MAPPING_START_EVENT:
      rc = ld_open(l, &ev);
      break;
    case YAML_SEQUENCE_END_EVENT:
    case YAML_MAPPING_END_EVENT:
      rc = ld_close(l, &ev);
      break;
    default:
      break;
    }
    if (!rc && id > 0) {
      yaml_node_t *n = yaml_document_get_node(doc, id);
      if (ev.type == YAML_SCALAR_EVENT) n->start_mark = ev.start_mark, n->end_mark = ev.end_mark;
      if (ld_attach(l, id) || ld_anchor(l, anchor, id)) rc = ld_fail(l, &ev.start_mark, "out of memory reading YAML");
    }
    yaml_event_delete(&ev);
  }
  for (int k = 0; k < l->nanc; k++) free(l->anc[k].name);
  free(l->anc);
  for (int i = 0; i < l->depth; i++) free(l->stack[i].anchor);
  if (rc) yaml_document_delete(doc);
  return rc;
}

/* Line and column (0-based) of a byte offset in the text, for reader errors. */
static void offset_mark(const char *buf, size_t len, size_t off, yaml_mark_t *m) {
  m->index = off, m->line = 0, m->column = 0;
  for (size_t i = 0; i < off && i < len; i++) {
    if (buf[i] == '\n')
      m->line++, m->column = 0;
    else
      m->column++;
  }
}

/* A parser error (e->parser) or one of ours, as "FILE:LINE:COL: ..." */
static int load_fail(cx *c, const yaml_parser_t *ps, const lderr *e, const char *buf, size_t len) {
  if (!e->parser) return bd_fail_mark(c, &e->mark, NULL, "%s", e->msg);
  switch (ps->error) {
  case YAML_MEMORY_ERROR:
    return bd_fail_mark(c, NULL, NULL, "out of memory reading YAML");
  case YAML_READER_ERROR: {
    yaml_mark_t m;
    offset_mark(buf, len, ps->problem_offset, &m);
    return bd_fail_mark(c, &m, NULL, "malformed YAML: %s", ps->problem ? ps->problem : "read error");
  }
  default:
    if (ps->context)
      return bd_fail_mark(c, &ps->problem_mark, NULL, "malformed YAML: %s (%s at line %zu, column %zu)",
                       ps->problem ? ps->problem : "error", ps->context, ps->context_mark.line + 1,
                       ps->context_mark.column + 1);
    return bd_fail_mark(c, &ps->problem_mark, NULL, "malformed YAML: %s",
                     ps->problem ? ps->problem : "error");
  }
}

/* Load the (single) YAML document of a case held in memory. */
static int load_buffer(cx *c, const char *buf, size_t len, yaml_document_t *doc) {
  yaml_parser_t ps;
  lderr e;
  if (len > BD_CASE_MAXBYTES)
    return bd_fail_mark(c, NULL, NULL, "expected a case file of at most %d bytes, got %zu", BD_CASE_MAXBYTES, len);
  if (!yaml_parser_initialize(&ps)) return bd_fail_mark(c, NULL, NULL, "out of memory reading YAML");
  yaml_parser_set_input_string(&ps, (const unsigned char *)buf, len);
  int rc = ld_run(&ps, doc, &e) ? load_fail(c, &ps, &e, buf, len) : 0;
  yaml_parser_delete(&ps);
  return rc;
}

/* The whole file, at most BD_CASE_MAXBYTES bytes, into *buf (malloc'd). */
static int read_file(cx *c, const char *path, char **buf, size_t *len) {
  struct stat st;
  *buf = NULL, *len = 0;
  FILE *f = fopen(path, "rb");
  if (!f) return bd_fail_mark(c, NULL, NULL, "cannot open: %s", strerror(errno));
  if (fstat(fileno(f), &st) == 0 && S_ISDIR(st.st_mode)) {
    fclose(f);
    return bd_fail_mark(c, NULL, NULL, "cannot open: %s", strerror(EISDIR));
  }
  char *b = malloc((size_t)BD_CASE_MAXBYTES + 1);
  if (!b) {
    fclose(f);
    return bd_fail_mark(c, NULL, NULL, "out of memory");
  }
  size_t n = fread(b, 1, (size_t)BD_CASE_MAXBYTES + 1, f);
  int bad = ferror(f);
  fclose(f);
  if (bad) {
    free(b);
    return bd_fail_mark(c, NULL, NULL, "cannot read: %s", strerror(errno ? errno : EIO));
  }
  if (n > BD_CASE_MAXBYTES) {
    free(b);
    return bd_fail_mark(c, NULL, NULL, "expected a case file of at most %d bytes, got more", BD_CASE_MAXBYTES);
  }
  *buf = b, *len = n;
  return 0;
}

/* Load the (single) YAML document of a case file.  0, or 2 with err set;
 * on success the caller owns *doc (yaml_document_delete). */
int bd_case_load(const char *path, yaml_document_t *doc, char *err, size_t errlen) {
  cx c = {path, doc, NULL, err, errlen, 0, NULL, NULL, NULL};
  char *buf;
  size_t len;
  if (read_file(&c, path, &buf, &len)) return 2;
  int rc = load_buffer(&c, buf, len, doc);
  free(buf);
  return rc;
}

/* ------------------------------------------------------- overrides --- */

#define MAXSEG 64          /* components of an override's key */
#define GRAFT_DEPTH BD_CASE_MAXDEPTH /* nesting of an override's value */
#define GRAFT_NODES 100000 /* nodes in one override's value */
#define GRAFT_BYTES 65536  /* characters of an override's value */

/* One component of a dotted key: a mapping key (name, len) or a list index. */
typedef struct kseg {
  const char *name;
  size_t len;
  int is_idx;
  size_t idx; /* SIZE_MAX: too large; name, len: its digits */
  size_t end; /* offset in the key just after this component */
} kseg;

/* name(.name | [digits])*, names without '.', '[', ']'.  0, or -1: malformed,
 * -2: too many components. */
static int key_parse(const char *key, kseg *sg, int *ns) {
  size_t p = 0;
  int n = 0;
  for (;;) {
    if (n == MAXSEG) return -2;
    kseg *g = &sg[n];
    memset(g, 0, sizeof *g);
    if (n > 0 && key[p] == '[') {
      size_t q = ++p, v = 0;
      while (key[p] >= '0' && key[p] <= '9') {
        size_t d = (size_t)(key[p] - '0');
        v = v > (SIZE_MAX - d) / 10 ? SIZE_MAX : v * 10 + d;
        p++;
      }
      if (p == q || key[p] != ']') return -1;
      g->is_idx = 1, g->idx = v, g->name = key + q, g->len = p - q; /* name: the digits */
      p++;
    } else {
      if (n > 0) {
        if (key[p] != '.') return -1;
        p++;
      }
      size_t k = strcspn(key + p, ".[]");
      if (k == 0) return -1;
      g->name = key + p, g->len = k;
      p += k;
    }
    g->end = p;
    n++;
    if (!key[p]) break;
  }
  *ns = n;
  return 0;
}

/* Copy node id of src (and everything under it) into dst; the new id, or 0
 * with *why: 1 out of memory / invalid text, 2 nested too deeply, 3 too large. */
static int graft_copy(yaml_document_t *dst, yaml_document_t *src, int id, int depth, long *budget,
                      int *why) {
  yaml_node_t *n = yaml_document_get_node(src, id);
  int out = 0;
  *why = 1;
  if (!n) return 0;
  if (depth > GRAFT_DEPTH) return *why = 2, 0;
  if (--*budget < 0) return *why = 3, 0;
  switch (n->type) {
  case YAML_SCALAR_NODE:
    if (n->data.scalar.length > INT_MAX) return 0;
    return yaml_document_add_scalar(dst, n->tag, n->data.scalar.value, (int)n->data.scalar.length,
                                    n->data.scalar.style);
  case YAML_SEQUENCE_NODE:
    out = yaml_document_add_sequence(dst, n->tag, n->data.sequence.style);
    for (yaml_node_item_t *it = n->data.sequence.items.start; out && it < n->data.sequence.items.top;
         it++) {
      int v = graft_copy(dst, src, *it, depth + 1, budget, why);
      if (!v || !yaml_document_append_sequence_item(dst, out, v)) return 0;
    }
    return out;
  case YAML_MAPPING_NODE:
    out = yaml_document_add_mapping(dst, n->tag, n->data.mapping.style);
    for (yaml_node_pair_t *pr = n->data.mapping.pairs.start; out && pr < n->data.mapping.pairs.top;
         pr++) {
      int k = graft_copy(dst, src, pr->key, depth + 1, budget, why);
      int v = k ? graft_copy(dst, src, pr->value, depth + 1, budget, why) : 0;
      if (!v || !yaml_document_append_mapping_pair(dst, out, k, v)) return 0;
    }
    return out;
  default:
    return 0;
  }
}

/* Parse the value text of override k as one YAML document and graft it into
 * c->doc; *id the new node (an empty text gives an empty plain scalar, as
 * `key:` does in a file). */
static int graft_value(cx *c, int k, const char *key, const char *text, int *id) {
  yaml_parser_t ps;
  yaml_document_t vd;
  lderr e;
  int rc = 0, why = 1;
  long budget = GRAFT_NODES;
  size_t len = strlen(text);
  if (len > GRAFT_BYTES) return bd_fail_set(c, k, key, "value longer than %d characters", GRAFT_BYTES);
  if (!yaml_parser_initialize(&ps)) return bd_fail_set(c, k, key, "out of memory");
  yaml_parser_set_input_string(&ps, (const unsigned char *)text, len);
  if (ld_run(&ps, &vd, &e)) {
    if (e.parser)
      rc = bd_fail_set(c, k, key, "malformed YAML value: %s", ps.problem ? ps.problem : "error");
    else if (!strncmp(e.msg, "expected a single", 17))
      rc = bd_fail_set(c, k, key, "expected a single YAML value, got more than one document");
    else if (!strncmp(e.msg, "nested", 6) || !strncmp(e.msg, "too large", 9) || !strncmp(e.msg, "alias", 5))
      rc = bd_fail_set(c, k, key, "value %s", e.msg);
    else
      rc = bd_fail_set(c, k, key, "%s", e.msg);
    yaml_parser_delete(&ps);
    return rc;
  }
  if (yaml_document_get_root_node(&vd))
    *id = graft_copy(c->doc, &vd, 1, 0, &budget, &why);
  else
    *id = yaml_document_add_scalar(c->doc, NULL, (const yaml_char_t *)"", 0, YAML_PLAIN_SCALAR_STYLE);
  if (!*id)
    rc = bd_fail_set(c, k, key, "%s",
                  why == 2   ? "value nested too deeply"
                  : why == 3 ? "value too large"
                             : "out of memory");
  yaml_document_delete(&vd);
  yaml_parser_delete(&ps);
  return rc;
}

/* run.t_end and run.hold say the same thing two ways: an override of one
 * (its key sg[0..ns)) replaces the other (a finished run extended with --set
 * run.t_end=T, a case given a hold instead of its end time). */
static void end_replaces_end(yaml_document_t *doc, const kseg *sg, int ns) {
  if (ns == 2 && !sg[0].is_idx && !sg[1].is_idx && sg[0].len == 3 && !strncmp(sg[0].name, "run", 3)) {
    const char *other = sg[1].len == 5 && !strncmp(sg[1].name, "t_end", 5) ? "hold"
                        : sg[1].len == 4 && !strncmp(sg[1].name, "hold", 4) ? "t_end"
                                                                              : NULL;
    yaml_node_t *root = yaml_document_get_node(doc, 1), *run = NULL;
    for (yaml_node_pair_t *p = root->data.mapping.pairs.start; other && p < root->data.mapping.pairs.top; p++)
      if (key_is(yaml_document_get_node(doc, p->key), "run", 3)) run = yaml_document_get_node(doc, p->value);
    if (other && run && is_map(run))
      for (yaml_node_pair_t *p = run->data.mapping.pairs.start; p < run->data.mapping.pairs.top; p++)
        if (key_is(yaml_document_get_node(doc, p->key), other, strlen(other))) {
          memmove(p, p + 1, (size_t)(run->data.mapping.pairs.top - p - 1) * sizeof *p);
          run->data.mapping.pairs.top--;
          break;
        }
  }
}

/* The item of list n that is a mapping with `name: NAME` (len bytes); -1:
 * none, -2: no item has a name. */
static long named_item(yaml_document_t *doc, const yaml_node_t *n, const char *name, size_t len) {
  long found = -2;
  for (size_t i = 0; i < seqlen(n); i++) {
    yaml_node_t *it = yaml_document_get_node(doc, n->data.sequence.items.start[i]);
    if (!is_map(it)) continue;
    for (yaml_node_pair_t *p = it->data.mapping.pairs.start; p < it->data.mapping.pairs.top; p++)
      if (key_is(yaml_document_get_node(doc, p->key), "name", 4)) {
        if (key_is(yaml_document_get_node(doc, p->value), name, len)) return (long)i;
        found = -1;
      }
  }
  return found;
}

/* Apply override k ("dotted.key=value") to c->doc. */
static int apply_set(cx *c, int k) {
  const char *set = c->gr->sets[k];
  const char *eq = set ? strchr(set, '=') : NULL;
  char key[PATHMAX], pre[PATHMAX], g[96];
  kseg sg[MAXSEG];
  int ns = 0, vid = 0;
  yaml_document_t *doc = c->doc;
  if (!eq)
    return bd_fail_set(c, k, NULL, "expected KEY=VALUE, KEY a dotted path such as beam.links or "
                                "chain.bodies[2].mass");
  size_t klen = (size_t)(eq - set);
  if (klen == 0) return bd_fail_set(c, k, NULL, "empty key (expected KEY=VALUE)");
  if (klen >= PATHMAX) return bd_fail_set(c, k, NULL, "key longer than %d characters", PATHMAX - 1);
  memcpy(key, set, klen);
  key[klen] = 0;
  int pr = key_parse(key, sg, &ns);
  if (pr == -2) return bd_fail_set(c, k, key, "key of more than %d components", MAXSEG);
  if (pr)
    return bd_fail_set(c, k, key, "malformed key (expected names separated by '.', and [i] for list "
                               "items, e.g. chain.bodies[2].mass)");
  if (graft_value(c, k, key, eq + 1, &vid)) return 2;
  int cur = 1; /* the root (load_set gives an empty file one) */
  for (int i = 0; i < ns; i++) {
    const int last = i == ns - 1;
    yaml_node_t *n = yaml_document_get_node(doc, cur);
    memcpy(pre, key, i ? sg[i - 1].end : 0);
    pre[i ? sg[i - 1].end : 0] = 0;
    long j = !sg[i].is_idx && i > 0 && is_seq(n) ? named_item(doc, n, sg[i].name, sg[i].len) : -2;
    if (j != -2) { /* a list of named mappings (beams:): an item by its name */
      if (j < 0)
        return bd_fail_set(c, k, key, "%s has no item named '%.*s' (an item is %s[i] or %s.NAME, NAME its name)", pre,
                           (int)sg[i].len, sg[i].name, pre, pre);
      if (last)
        n->data.sequence.items.start[j] = vid;
      else
        cur = n->data.sequence.items.start[j];
    } else if (!sg[i].is_idx) {
      if (!is_map(n)) {
        if (i == 0)
          return bd_fail_set(c, k, key, "expected a YAML mapping at top level, got %s",
                          bd_got(n, g, sizeof g));
        return bd_fail_set(c, k, key, "expected %s to be a mapping, got %s%s%s%s", pre, bd_got(n, g, sizeof g),
                        is_seq(n) ? " (an item is " : "", is_seq(n) ? pre : "", is_seq(n) ? "[i])" : "");
      }
      yaml_node_pair_t *hit = NULL;
      for (yaml_node_pair_t *p = n->data.mapping.pairs.start; p < n->data.mapping.pairs.top && !hit; p++)
        if (key_is(yaml_document_get_node(doc, p->key), sg[i].name, sg[i].len)) hit = p;
      if (hit) {
        if (last)
          hit->value = vid;
        else
          cur = hit->value;
        continue;
      }
      if (!last && sg[i + 1].is_idx) {
        memcpy(pre, key, sg[i].end);
        pre[sg[i].end] = 0;
        return bd_fail_set(c, k, key, "%s does not exist, so it has no items to set (give the whole "
                                   "list: --set %s=[...])",
                        pre, pre);
      }
      /* a new key (and a new mapping for the rest of the path) */
      int kid = yaml_document_add_scalar(doc, NULL, (const yaml_char_t *)sg[i].name, (int)sg[i].len,
                                         YAML_PLAIN_SCALAR_STYLE);
      int nid = !kid ? 0 : last ? vid : yaml_document_add_mapping(doc, NULL, YAML_BLOCK_MAPPING_STYLE);
      if (!kid || !nid || !yaml_document_append_mapping_pair(doc, cur, kid, nid))
        return bd_fail_set(c, k, key, "cannot add key '%.*s' (not valid UTF-8, or out of memory)",
                        (int)sg[i].len, sg[i].name);
      cur = nid;
    } else {
      if (!is_seq(n))
        return bd_fail_set(c, k, key, "expected %s to be a list, got %s", pre, bd_got(n, g, sizeof g));
      size_t len = seqlen(n);
      if (sg[i].idx >= len)
        return bd_fail_set(c, k, key, "index %.*s out of range (%s has %zu item%s)", (int)sg[i].len,
                        sg[i].name, pre, len, len == 1 ? "" : "s");
      if (last)
        n->data.sequence.items.start[sg[i].idx] = vid;
      else
        cur = n->data.sequence.items.start[sg[i].idx];
    }
  }
  end_replaces_end(doc, sg, ns);
  return 0;
}

/* Load a case and apply the overrides; on success the caller owns *doc and
 * gr->first (free). */
int bd_load_set(const char *path, const char *buf, size_t len, const char *const *sets, int nsets,
                yaml_document_t *doc, graft *gr, char *err, size_t errlen) {
  cx c = {path, doc, NULL, err, errlen, 0, gr, NULL, NULL};
  gr->sets = sets, gr->nsets = nsets, gr->first = NULL;
  if (nsets < 0 || (nsets > 0 && !sets)) return bd_fail_mark(&c, NULL, NULL, "bad override list");
  if (buf ? load_buffer(&c, buf, len, doc) : bd_case_load(path, doc, err, errlen)) return 2;
  gr->first = malloc(((size_t)nsets + 1) * sizeof *gr->first);
  if (!gr->first) {
    yaml_document_delete(doc);
    return bd_fail_mark(&c, NULL, NULL, "out of memory");
  }
  if (nsets > 0 && !yaml_document_get_root_node(doc)) {
    /* an empty file: the overrides give the whole case */
    if (!yaml_document_add_mapping(doc, NULL, YAML_BLOCK_MAPPING_STYLE)) {
      free(gr->first);
      yaml_document_delete(doc);
      return bd_fail_mark(&c, NULL, NULL, "out of memory");
    }
  }
  for (int k = 0; k < nsets; k++) {
    gr->first[k] = (int)(doc->nodes.top - doc->nodes.start) + 1;
    if (apply_set(&c, k)) {
      free(gr->first);
      gr->first = NULL;
      yaml_document_delete(doc);
      return 2;
    }
  }
  gr->first[nsets] = (int)(doc->nodes.top - doc->nodes.start) + 1;
  return 0;
}
