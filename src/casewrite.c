/* casewrite.c: the case as run, and messages about a case that reads.
 *
 * bd_case_write_set writes the document with the overrides applied (after
 * validating it: what is written reads back to the same spec) as YAML, so a
 * run folder's case.yaml and restart.yaml reproduce the run.
 * bd_case_locate places a message of the compiled model ("KEY: MSG", from
 * bd_model_validate or a plugin) at the node of KEY, as the reader's own
 * messages are. */
#include "caseio.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* "FILE:LINE:COL: KEY: MSG" (or "FILE: --set K=V: KEY: MSG") for a message
 * "KEY: MSG" about a case that reads (bd_model_validate's, after compile);
 * a key the file does not give is placed at its section, else at the top. */
int bd_case_locate(const char *path, const char *const *sets, int nsets, const char *msg, char *err,
                   size_t errlen) {
  yaml_document_t doc;
  graft gr;
  char e2[8];
  const char *colon = strstr(msg, ": ");
  size_t kl = colon ? (size_t)(colon - msg) : 0;
  if (!colon || kl >= PATHMAX || bd_load_set(path, NULL, 0, sets, nsets, &doc, &gr, e2, sizeof e2)) {
    snprintf(err, errlen, "%s: %s", path, msg);
    return 2;
  }
  cx c = {path, &doc, NULL, err, errlen, 0, &gr, NULL, NULL};
  bd_locate(&c, msg);
  yaml_document_delete(&doc);
  free(gr.first);
  return 2;
}

int bd_locate(cx *c, const char *msg) {
  char key[PATHMAX], sec[PATHMAX];
  const char *colon = strstr(msg, ": ");
  size_t kl = colon ? (size_t)(colon - msg) : 0;
  if (!colon || kl >= sizeof key) return bd_fail_mark(c, NULL, NULL, "%s", msg);
  memcpy(key, msg, kl);
  key[kl] = 0;
  yaml_node_t *n = bd_case_find(c->doc, key);
  if (!n) {
    snprintf(sec, sizeof sec, "%.*s", (int)strcspn(key, ".["), key);
    n = bd_case_find(c->doc, sec);
    if (!n) n = yaml_document_get_root_node(c->doc);
  }
  return fail(c, n, key, "%s", colon + 2);
}

/* Give the document a top-level `name` (first) if it has none, so that the
 * written file keeps the name the original's file name gave it. */
static int add_name(yaml_document_t *doc, const char *name) {
  yaml_node_t *root = yaml_document_get_root_node(doc);
  cx c = {"", doc, NULL, NULL, 0, 0, NULL, NULL, NULL};
  if (!is_map(root) || map_lookup(&c, root, "name")) return 0;
  int k = yaml_document_add_scalar(doc, NULL, (const yaml_char_t *)"name", 4, YAML_PLAIN_SCALAR_STYLE);
  int v = k ? yaml_document_add_scalar(doc, NULL, (const yaml_char_t *)name, -1, YAML_ANY_SCALAR_STYLE) : 0;
  if (!v || !yaml_document_append_mapping_pair(doc, 1, k, v)) return -1;
  root = yaml_document_get_root_node(doc);
  yaml_node_pair_t *p = root->data.mapping.pairs.start, last = root->data.mapping.pairs.top[-1];
  memmove(p + 1, p, (size_t)(root->data.mapping.pairs.top - 1 - p) * sizeof *p);
  *p = last;
  return 0;
}

/* s with control characters as '?' (for a comment line). */
static void put_clean(FILE *f, const char *s) {
  for (; *s; s++) fputc((unsigned char)*s < 0x20 || *s == 0x7f ? '?' : *s, f);
}

int bd_case_write_set(const char *path, const char *const *sets, int nsets, const char *out_path,
                      char *err, size_t errlen) {
  FILE *f = out_path ? fopen(out_path, "w") : stdout;
  if (!f) {
    snprintf(err, errlen, "%s: cannot write: %s", out_path, strerror(errno));
    return 2;
  }
  int rc = bd_case_write_stream(path, sets, nsets, f, out_path ? out_path : "(stdout)", NULL, err, errlen);
  if (out_path) {
    if (fclose(f) && !rc) {
      snprintf(err, errlen, "%s: cannot write: %s", out_path, strerror(errno));
      rc = 2;
    }
    if (rc) remove(out_path); /* no partial case as run */
  }
  return rc;
}

int bd_case_write_stream(const char *path, const char *const *sets, int nsets, FILE *f, const char *out,
                         const char *base, char *err, size_t errlen) {
  yaml_document_t doc;
  graft gr;
  bd_spec s;
  cx c = {out, &doc, NULL, err, errlen, 0, NULL, NULL, NULL};
  if (err && errlen) err[0] = 0;
  if (bd_load_set(path, NULL, 0, sets, nsets, &doc, &gr, err, errlen)) return 2;
  /* validate: the file written is a case that reads back to the same spec
   * (or the same tree of booms) */
  yaml_node_t *root = yaml_document_get_root_node(&doc);
  int rc;
  if (is_map(root) && map_lookup(&c, root, "beams")) {
    bd_case_tree *ct = malloc(sizeof *ct);
    rc = ct ? bd_case_tree_from_doc(&doc, path, base, &gr, ct, err, errlen) : bd_fail_mark(&c, NULL, NULL, "out of memory");
    if (!rc) {
      if (add_name(&doc, ct->name)) rc = bd_fail_mark(&c, NULL, NULL, "out of memory");
      bd_case_tree_free(ct);
    }
    free(ct);
    bd_spec_init(&s);
  } else {
    rc = bd_case_from_doc_at(&doc, path, base, &gr, &s, err, errlen);
    if (!rc && add_name(&doc, s.name)) rc = bd_fail_mark(&c, NULL, NULL, "out of memory");
  }
  free(gr.first);
  bd_spec_free(&s);
  if (rc) {
    yaml_document_delete(&doc);
    return rc;
  }
  /* the header comment: where it came from, on one line */
  fputs("# case as run by boomdyn: ", f);
  put_clean(f, path);
  for (int k = 0; k < nsets; k++) {
    fputs(k ? " --set " : " with --set ", f);
    put_clean(f, sets[k]);
  }
  fputc('\n', f);
  yaml_emitter_t em;
  if (!yaml_emitter_initialize(&em)) {
    yaml_document_delete(&doc);
    rc = bd_fail_mark(&c, NULL, NULL, "out of memory");
  } else {
    yaml_emitter_set_output_file(&em, f);
    yaml_emitter_set_unicode(&em, 1);
    yaml_emitter_set_width(&em, -1); /* no folding */
    /* yaml_emitter_dump deletes the document, also when it fails */
    if (!yaml_emitter_open(&em)) {
      yaml_document_delete(&doc);
      rc = 1;
    } else if (!yaml_emitter_dump(&em, &doc) || !yaml_emitter_close(&em) || !yaml_emitter_flush(&em)) {
      rc = 1;
    }
    if (rc) rc = bd_fail_mark(&c, NULL, NULL, "cannot write: %s", em.problem ? em.problem : "emitter error");
    yaml_emitter_delete(&em);
  }
  if (fflush(f) || ferror(f)) {
    if (!rc) rc = bd_fail_mark(&c, NULL, NULL, "cannot write: %s", strerror(errno));
  }
  return rc;
}
