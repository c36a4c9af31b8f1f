/* casemsg.c: the case reader's messages, and where a node came from.
 *
 *     FILE:LINE:COL: KEY: expected WHAT[, got 'VALUE']
 *
 * with KEY the full dotted path (beam.segment_length, chain.bodies[3].axis)
 * and LINE:COL (1-based) the mark of the offending node: the value for a bad
 * value, the key for an unknown or duplicate key, the enclosing mapping for a
 * missing key.  Nodes grafted by a --set override carry no useful mark; the
 * graft table (cx.gr, made by yamltree.c) names the override instead:
 *
 *     FILE: --set KEY=VALUE: KEY: expected WHAT[, got 'VALUE']
 *
 * Everything here only formats; it reads the tree, never changes it. */
#include "caseio.h"

#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

/* An override as shown in messages and comments: control characters as '?',
 * at most max characters (then "..."; max == 0: all). */
static void set_text(const char *set, size_t max, char *buf, size_t len) {
  size_t j = 0;
  if (len == 0) return;
  for (size_t i = 0; set[i] && j + 4 < len; i++) {
    if (max && i == max) {
      memcpy(buf + j, "...", 3);
      j += 3;
      break;
    }
    unsigned char ch = (unsigned char)set[i];
    buf[j++] = (ch < 0x20 || ch == 0x7f) ? '?' : (char)ch;
  }
  buf[j] = 0;
}

/* The override that made node n, or -1 (a node of the file, or no node). */
static int node_set(const cx *c, const yaml_node_t *n) {
  if (!c->gr || !n || !c->doc || n < c->doc->nodes.start || n >= c->doc->nodes.top) return -1;
  ptrdiff_t id = n - c->doc->nodes.start + 1;
  if (id < c->gr->first[0]) return -1;
  for (int k = 0; k < c->gr->nsets; k++)
    if (id < c->gr->first[k + 1]) return k;
  return -1;
}

/* Document order: grafted nodes come after the whole file, in override order. */
static size_t node_pos(const cx *c, const yaml_node_t *n) {
  if (node_set(c, n) >= 0) return SIZE_MAX / 2 + (size_t)(n - c->doc->nodes.start);
  return n->start_mark.index;
}
/* The one of two nodes given later (for "not both" messages). */
yaml_node_t *bd_later_of(const cx *c, yaml_node_t *a, yaml_node_t *b) {
  return node_pos(c, b) > node_pos(c, a) ? b : a;
}
/* Where node n was given: "line L" or "--set KEY=VALUE". */
const char *bd_node_where(const cx *c, const yaml_node_t *n, char *buf, size_t len) {
  int k = node_set(c, n);
  if (k >= 0) {
    char t[SETSHOW + 8];
    set_text(c->gr->sets[k], SETSHOW, t, sizeof t);
    snprintf(buf, len, "--set %s", t);
  } else {
    snprintf(buf, len, "line %zu", n->start_mark.line + 1);
  }
  return buf;
}

/* FILE[:LINE:COL | : --set KEY=VALUE]: [PATH: ]MSG.  set >= 0: override set. */
static int vfail(cx *c, const yaml_mark_t *m, int set, const char *path, const char *fmt, va_list ap) {
  char msg[512], where[SETSHOW + 16] = "";
  if (!c->err || c->errlen == 0) return 2;
  vsnprintf(msg, sizeof msg, fmt, ap);
  if (set >= 0 && c->gr) {
    char t[SETSHOW + 8];
    set_text(c->gr->sets[set] ? c->gr->sets[set] : "(null)", SETSHOW, t, sizeof t);
    snprintf(where, sizeof where, ": --set %s", t);
  } else if (m) {
    snprintf(where, sizeof where, ":%zu:%zu", m->line + 1, m->column + 1);
  }
  if (path && *path)
    snprintf(c->err, c->errlen, "%s%s: %s: %s", c->file, where, path, msg);
  else
    snprintf(c->err, c->errlen, "%s%s: %s", c->file, where, msg);
  return 2;
}

int bd_fail_mark(cx *c, const yaml_mark_t *m, const char *path, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vfail(c, m, -1, path, fmt, ap);
  va_end(ap);
  return 2;
}

/* At node n (NULL: no position): its mark, or the override that made it. */
int bd_fail_node(cx *c, const yaml_node_t *n, const char *path, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vfail(c, n ? &n->start_mark : NULL, node_set(c, n), path, fmt, ap);
  va_end(ap);
  return 2;
}

/* In override set (before its nodes exist). */
int bd_fail_set(cx *c, int set, const char *path, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vfail(c, NULL, set, path, fmt, ap);
  va_end(ap);
  return 2;
}

/* Dotted paths: parent.key and parent[i] (silently cut at PATHMAX - 1). */
static void path_cat(char *out, size_t *j, const char *t) {
  while (*t && *j + 1 < PATHMAX) out[(*j)++] = *t++;
  out[*j] = 0;
}
void bd_path_key(char *out, const char *parent, const char *key) {
  size_t j = 0;
  out[0] = 0;
  if (parent && *parent) {
    path_cat(out, &j, parent);
    path_cat(out, &j, ".");
  }
  path_cat(out, &j, key);
}
void bd_path_idx(char *out, const char *parent, size_t i) {
  char t[32];
  size_t j = 0;
  out[0] = 0;
  snprintf(t, sizeof t, "[%zu]", i);
  path_cat(out, &j, parent);
  path_cat(out, &j, t);
}

/* A scalar's text, printable, one line, at most 40 characters shown. */
void bd_scalar_text(const yaml_node_t *n, char *buf, size_t len) {
  size_t j = 0, L = n->data.scalar.length;
  const unsigned char *v = n->data.scalar.value;
  for (size_t i = 0; i < L && j + 4 < len; i++) {
    if (i == 40) {
      memcpy(buf + j, "...", 3);
      j += 3;
      break;
    }
    buf[j++] = (v[i] < 0x20 || v[i] == 0x7f) ? '?' : (char)v[i];
  }
  buf[j] = 0;
}

/* "what we got", for the end of a message. */
const char *bd_got(const yaml_node_t *n, char *buf, size_t len) {
  char t[64];
  if (!n) {
    snprintf(buf, len, "nothing");
  } else if (n->type == YAML_SCALAR_NODE) {
    bd_scalar_text(n, t, sizeof t);
    if (n->data.scalar.style == YAML_PLAIN_SCALAR_STYLE)
      snprintf(buf, len, "'%s'", t);
    else
      snprintf(buf, len, "a quoted string '%s'", t);
  } else if (n->type == YAML_SEQUENCE_NODE) {
    size_t k = seqlen(n);
    snprintf(buf, len, "a list of %zu item%s", k, k == 1 ? "" : "s");
  } else if (n->type == YAML_MAPPING_NODE) {
    snprintf(buf, len, "a mapping");
  } else {
    snprintf(buf, len, "nothing");
  }
  return buf;
}
