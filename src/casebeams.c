/* casebeams.c: a case of several booms on one base B (`beams:`,
 * docs/case-format.md "Several booms"; docs/theory.md 13.9).
 *
 * Each item of beams: is one boom: the keys of beam: (caseschema.c's beam
 * table, its variant "a boom of beams:"), its name, exit O_k, direction and
 * normal (its frame in B), and its own deployment:.  It is read exactly as
 * the single beam is, into a spec of its own that the case's base: and run:
 * complete: the top-level table applied with beam: and deployment: taken
 * from the boom, so every message names beams[k].KEY.  Then what a tree does
 * not take (each refused with why), the checks across booms (unique names,
 * one model, planar booms in B's plane), the K compiled models with one start
 * and one end time, and the bd_tree over them (bd_tree_check). */
#include "caseio.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PLANE_TOL 1e-12  /* a planar boom's direction: its b3 component (normalised) */
#define NORMAL_TOL 1e-6  /* normal's part across direction (normalised) */
#define PI 3.14159265358979323846
#define TREE_MAXLINKS 100000 /* links of all the booms together, at their longest */

/* What a tree does not take: the key (top level, or in run: or base:) and why. */
static const struct {
  const char *key, *why;
} not_on_tree[] = {
    {"chain", "the booms of a tree are beams, each an item of beams:"},
    {"beam", "a single beam, or beams: (give its keys in one item of beams:), not both"},
    {"deployment", "each boom has its own deployment: in its item of beams:"},
    {"gravity", "no gravity on a tree of booms"},
    {"control", "no control law on a tree of booms"},
    {"initial", "the booms start straight and at rest (no initial state on a tree)"},
    {"reference", "references name the single beam's quantities"},
    {"run.t_start", "a tree's run is not restarted: it starts with its deployments"},
    {"run.probes", "a tree's run writes history.csv, events.csv and summary.json"},
    {"run.frequencies", "a tree's run writes history.csv, events.csv and summary.json"},
    {"run.snapshots", "a tree's run writes history.csv, events.csv and summary.json"},
    {"run.checkpoint_interval", "a tree's run writes no checkpoints"},
    {"base.anchor", "each boom's exit and direction place it"},
};

/* The key node of a dotted path (the parent's pair), or NULL. */
static yaml_node_t *key_node(cx *c, const char *dotted) {
  char parent[PATHMAX];
  const char *dot = strrchr(dotted, '.'), *name = dot ? dot + 1 : dotted;
  snprintf(parent, sizeof parent, "%.*s", dot ? (int)(dot - dotted) : 0, dotted);
  yaml_node_t *m = bd_case_find(c->doc, parent);
  if (!is_map(m)) return NULL;
  for (yaml_node_pair_t *p = m->data.mapping.pairs.start; p < m->data.mapping.pairs.top; p++)
    if (key_is(nodeid(c, p->key), name, strlen(name))) return nodeid(c, p->key);
  return NULL;
}

static int refuse_unsupported(cx *c) {
  for (size_t i = 0; i < sizeof not_on_tree / sizeof not_on_tree[0]; i++) {
    yaml_node_t *k = key_node(c, not_on_tree[i].key);
    if (k)
      return fail(c, k, not_on_tree[i].key, "key '%s' does not apply to a case with beams: (%s)", not_on_tree[i].key,
                  not_on_tree[i].why);
  }
  static const char *const loads[] = {"base.force", "base.torque"};
  for (int i = 0; i < 2; i++) {
    yaml_node_t *v = bd_case_find(c->doc, loads[i]);
    if (is_map(v))
      return fail(c, v, loads[i], "expected a vector (a tree's base takes constant loads), got a table");
  }
  return 0;
}

/* beams[k].name: [A-Za-z0-9_], it prefixes the boom's columns */
static int boom_name(cx *c, yaml_node_t *v, const char *p, char *out, size_t cap) {
  char g[96];
  size_t n = is_scalar(v) ? v->data.scalar.length : 0;
  int ok = n >= 1 && n < cap && strlen(sval(v)) == n && v->data.scalar.style == YAML_PLAIN_SCALAR_STYLE;
  for (size_t i = 0; ok && i < n; i++) {
    char ch = sval(v)[i];
    ok = (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_';
  }
  if (!ok)
    return fail(c, v, p, "expected a name of 1 to %zu characters A-Z, a-z, 0-9 or _ (it prefixes the boom's "
                "columns), got %s", cap - 1, bd_got(v, g, sizeof g));
  memcpy(out, sval(v), n + 1);
  return 0;
}

/* Boom k's exit o (B basis) and frame C (C_B,k: its columns the boom's b1,
 * b2, b3 in B): b1 = direction; planar, b3 = B's b3 (a turn about it);
 * spatial, b3 = normal's part across b1 (default B's b3), b2 = b3 x b1. */
static int boom_frame(cx *c, const seen *sn, const char *pb, int planar, double C[9], double o[3]) {
  static const range xr = {0, 1e4, "m"};
  double e1[3] = {1, 0, 0}, nv[3] = {0, 0, 1}, e2[3], e3[3];
  char pk[PATHMAX];
  yaml_node_t *v = bd_seen_val(sn, &bd_beam_tab, "exit"), *kn = bd_seen_key(sn, &bd_beam_tab, "normal");
  memset(o, 0, 3 * sizeof *o);
  bd_path_key(pk, pb, "exit");
  if (v && bd_get_vecn(c, v, pk, 3, CN_ANY, &xr, o)) return 2;
  if (v && planar && o[2] != 0)
    return fail(c, v, pk, "expected an exit in B's b1-b2 plane (z = 0: a planar boom), got z = %g m", o[2]);
  v = bd_seen_val(sn, &bd_beam_tab, "direction");
  bd_path_key(pk, pb, "direction");
  if (v && bd_get_dir3(c, v, pk, e1)) return 2;
  if (planar && fabs(e1[2]) > PLANE_TOL)
    return fail(c, v, pk, "expected a direction in B's b1-b2 plane (a planar boom), got one %.6g deg out of it",
                asin(e1[2]) * 180 / PI);
  bd_path_key(pk, pb, "normal");
  if (kn && planar) return fail(c, kn, pk, "key '%s' does not apply to a planar boom (its b3 is B's b3)", pk);
  if (kn && bd_get_dir3(c, bd_seen_val(sn, &bd_beam_tab, "normal"), pk, nv)) return 2;
  if (planar) {
    double r = hypot(e1[0], e1[1]);
    e1[0] /= r, e1[1] /= r, e1[2] = 0;
    e2[0] = -e1[1], e2[1] = e1[0], e2[2] = 0;
    e3[0] = e3[1] = 0, e3[2] = 1;
  } else {
    double d = nv[0] * e1[0] + nv[1] * e1[1] + nv[2] * e1[2], r = 0;
    for (int i = 0; i < 3; i++) e3[i] = nv[i] - d * e1[i], r += e3[i] * e3[i];
    r = sqrt(r);
    if (!(r > NORMAL_TOL))
      return fail(c, kn ? bd_seen_val(sn, &bd_beam_tab, "normal") : bd_seen_val(sn, &bd_beam_tab, "direction"),
                  pk, "expected a normal not along direction (it fixes the boom's roll: its b3)%s",
                  kn ? "" : "; the default normal is B's b3: give one");
    for (int i = 0; i < 3; i++) e3[i] /= r;
    e2[0] = e3[1] * e1[2] - e3[2] * e1[1];
    e2[1] = e3[2] * e1[0] - e3[0] * e1[2];
    e2[2] = e3[0] * e1[1] - e3[1] * e1[0];
  }
  for (int i = 0; i < 3; i++) C[3 * i] = e1[i], C[3 * i + 1] = e2[i], C[3 * i + 2] = e3[i];
  return 0;
}

/* Boom k (item of beams:) into s: the top-level table with beam: and
 * deployment: the boom's; its own keys (name, exit, ...) left in bsn. */
static int read_boom(cx *c, const seen *top, yaml_node_t *item, size_t k, int any_deploy, bd_spec *s, seen *bsn) {
  char pb[PATHMAX], p[PATHMAX], g[96];
  bd_path_idx(pb, "beams", k);
  if (!is_map(item))
    return fail(c, item, pb, "expected a mapping (one boom: its name, beam keys and deployment), got %s",
                bd_got(item, g, sizeof g));
  yaml_node_t *dep = map_lookup(c, item, "deployment");
  c->s = s;
  c->has_deploy = dep != NULL;
  c->boom = bsn;
  for (int i = 0; i < bd_top_tab.n; i++) {
    const fld *f = &bd_top_tab.f[i];
    yaml_node_t *v = top->val[i];
    if (!strcmp(f->key, "beam")) {
      v = item;
      snprintf(p, sizeof p, "%s", pb);
    } else if (!strcmp(f->key, "deployment")) {
      v = dep;
      bd_path_key(p, pb, "deployment");
    } else {
      bd_path_key(p, "", f->key);
    }
    c->has_deploy = !strcmp(f->key, "run") ? any_deploy : dep != NULL; /* run: is the whole tree's */
    if (v && f->fn && f->fn(c, v, p, s, f)) return 2;
  }
  c->boom = NULL;
  if (s->deploy.law == BD_DEPLOY_FEEDBACK) {
    bd_path_key(p, pb, "deployment.law");
    return fail(c, map_lookup(c, dep, "law"), p, "expected a prescribed law (law feedback needs control, which a "
                "tree of booms has not)");
  }
  return 0;
}

/* A compiled model's message "KEY: MSG" about boom k, at its key. */
static int boom_fail(cx *c, int k, const char *msg) {
  char m[1400], pb[PATHMAX];
  const char *colon = strstr(msg, ": ");
  int keyed = colon && !memchr(msg, ' ', (size_t)(colon - msg));
  bd_path_idx(pb, "beams", (size_t)k);
  if (keyed && !strncmp(msg, "beam.", 5))
    snprintf(m, sizeof m, "%s.%s", pb, msg + 5);
  else if (keyed && !strncmp(msg, "deployment", 10))
    snprintf(m, sizeof m, "%s.%s", pb, msg);
  else if (keyed && (!strncmp(msg, "base.", 5) || !strncmp(msg, "run.", 4)))
    snprintf(m, sizeof m, "%s", msg);
  else
    snprintf(m, sizeof m, "%s: %s", pb, msg);
  return bd_locate(c, m);
}

/* The K models: one start (every deployment starts with the run) and one
 * end (the latest boom's, when run.t_end is not given). */
static int compile_booms(cx *c, bd_case_tree *ct) {
  char e[1024];
  for (int k = 0; k < ct->K; k++)
    if (!(ct->model[k] = bd_model_compile(&ct->spec[k], e, sizeof e))) return boom_fail(c, k, e);
  double t_end = -1;
  for (int k = 0; k < ct->K; k++) {
    const bd_model *m = ct->model[k], *m0 = ct->model[0];
    if (m->t_run != m0->t_run) {
      char pb[PATHMAX], pd[PATHMAX];
      bd_path_idx(pb, "beams", (size_t)k);
      bd_path_key(pd, pb, "deployment");
      return fail(c, bd_case_find(c->doc, pd), pd,
                  "expected a deployment that starts with the run (at t = %.9g s, as beams[0]'s), got one that "
                  "starts at t = %.9g s (hold a boom at first with a table whose speeds start at 0, or a profile "
                  "whose first samples hold)", m0->t_run, m->t_run);
    }
    t_end = fmax(t_end, m->t_end);
  }
  for (int k = 0; k < ct->K; k++)
    if (ct->model[k]->t_end != t_end) { /* it ends sooner: it runs on at its final length */
      bd_model_free(ct->model[k]);
      ct->spec[k].run.t_end = t_end;
      if (!(ct->model[k] = bd_model_compile(&ct->spec[k], e, sizeof e))) return boom_fail(c, k, e);
    }
  for (int k = 0; k < ct->K; k++)
    if (bd_model_validate(ct->model[k], e, sizeof e, NULL)) return boom_fail(c, k, e);
  return 0;
}

/* The tree over the models: B's body from base: (as basebody.c reads it for
 * one boom), each boom's frame and exit. */
static int build_tree(cx *c, bd_case_tree *ct, const double C[][9], const double o[][3]) {
  bd_tree *T = &ct->tree;
  const bd_spec *s = &ct->spec[0];
  const bd_base_free_spec *fb = &s->free_base;
  char e[400], m[500];
  memset(T, 0, sizeof *T);
  T->K = ct->K;
  T->free = fb->on;
  T->planar = s->kind == BD_BEAM_PLANAR;
  for (int k = 0; k < ct->K; k++) {
    T->boom[k] = ct->model[k];
    memcpy(T->C[k], C[k], sizeof T->C[k]);
    memcpy(T->o[k], o[k], sizeof T->o[k]);
  }
  if (T->free) {
    T->mass = fb->mass;
    memcpy(T->com, fb->com, sizeof T->com);
    memcpy(T->inertia, fb->inertia, sizeof T->inertia);
    memcpy(T->force, fb->force, sizeof T->force);
    memcpy(T->torque, fb->torque, sizeof T->torque);
  }
  memcpy(T->C_NB0, ct->model[0]->C_NB0, sizeof T->C_NB0);
  if (bd_tree_check(T, e, sizeof e)) {
    const char *w = !strncmp(e, "tree: ", 6) ? e + 6 : e;
    snprintf(m, sizeof m, "%s: %s", strstr(w, "B's mass") ? "base.mass" : "beams", w);
    return bd_locate(c, m);
  }
  return 0;
}

static int tree_build(cx *c, bd_case_tree *ct) {
  seen top, bsn;
  char g[96], pk[PATHMAX];
  double C[BD_TREE_MAX][9], o[BD_TREE_MAX][3];
  if (bd_case_top(c, ct->name, sizeof ct->name, &top)) return 2;
  yaml_node_t *kb = bd_seen_key(&top, &bd_top_tab, "beams"), *v = bd_seen_val(&top, &bd_top_tab, "beams");
  if (!kb) return fail(c, yaml_document_get_root_node(c->doc), "beams", "missing required key (a case of several booms)");
  if (refuse_unsupported(c)) return 2;
  if (!is_seq(v) || seqlen(v) < 1 || seqlen(v) > BD_TREE_MAX)
    return fail(c, v, "beams", "expected a list of 1 to %d booms (mappings), got %s", BD_TREE_MAX,
                bd_got(v, g, sizeof g));
  const int K = (int)seqlen(v);
  int any_deploy = 0;
  double links = 0;
  for (int k = 0; k < K; k++) {
    yaml_node_t *it = seqitem(c, v, (size_t)k);
    any_deploy |= is_map(it) && map_lookup(c, it, "deployment");
  }
  for (int k = 0; k < K; k++) {
    char pb[PATHMAX];
    bd_path_idx(pb, "beams", (size_t)k);
    bd_spec_init(&ct->spec[k]);
    ct->K = k + 1;
    if (read_boom(c, &top, seqitem(c, v, (size_t)k), (size_t)k, any_deploy, &ct->spec[k], &bsn)) return 2;
    bd_path_key(pk, pb, "name");
    yaml_node_t *nv = bd_seen_val(&bsn, &bd_beam_tab, "name");
    if (boom_name(c, nv, pk, ct->boom_name[k], sizeof ct->boom_name[k])) return 2;
    for (int j = 0; j < k; j++)
      if (!strcmp(ct->boom_name[j], ct->boom_name[k]))
        return fail(c, nv, pk, "expected a name no other boom has (beams[%d] is '%s' too)", j, ct->boom_name[j]);
    if (ct->spec[k].kind != ct->spec[0].kind) {
      yaml_node_t *km = bd_seen_val(&bsn, &bd_beam_tab, "model");
      bd_path_key(pk, pb, "model");
      return fail(c, km ? km : seqitem(c, v, (size_t)k), pk, "expected model %s, as beams[0]'s (every boom of a tree "
                  "has one model), got %s", ct->spec[0].kind == BD_BEAM_PLANAR ? "planar" : "spatial",
                  km ? bd_got(km, g, sizeof g) : "planar (the default)");
    }
    if (boom_frame(c, &bsn, pb, ct->spec[k].kind == BD_BEAM_PLANAR, C[k], o[k])) return 2;
    links += bd_beam_lmax(&ct->spec[k]) / ct->spec[k].beam.L;
    if (links > TREE_MAXLINKS)
      return fail(c, seqitem(c, v, (size_t)k), pb, "expected at most %d links in all the booms at their longest, "
                  "got %.0f with this boom", TREE_MAXLINKS, ceil(links));
  }
  snprintf(ct->name, sizeof ct->name, "%s", ct->spec[0].name);
  if (compile_booms(c, ct)) return 2;
  return build_tree(c, ct, (const double(*)[9])C, (const double(*)[3])o);
}

int bd_case_tree_from_doc(yaml_document_t *doc, const char *path, const char *base, const graft *gr,
                          bd_case_tree *ct, char *err, size_t errlen) {
  cx c = {path, doc, NULL, err, errlen, 0, gr, base, NULL};
  memset(ct, 0, sizeof *ct);
  if (tree_build(&c, ct)) {
    bd_case_tree_free(ct);
    return 2;
  }
  return 0;
}

void bd_case_tree_free(bd_case_tree *ct) {
  for (int k = 0; k < ct->K && k < BD_TREE_MAX; k++) {
    bd_model_free(ct->model[k]);
    bd_spec_free(&ct->spec[k]);
  }
  memset(ct, 0, sizeof *ct);
}

static int read_tree(const char *path, const char *buf, size_t len, const char *const *sets, int nsets,
                     bd_case_tree *ct, char *err, size_t errlen) {
  yaml_document_t doc;
  graft gr;
  if (err && errlen) err[0] = 0;
  memset(ct, 0, sizeof *ct);
  if (bd_load_set(path, buf, len, sets, nsets, &doc, &gr, err, errlen)) return 2;
  int rc = bd_case_tree_from_doc(&doc, path, NULL, &gr, ct, err, errlen);
  yaml_document_delete(&doc);
  free(gr.first);
  return rc;
}

int bd_case_tree_read_set(const char *path, const char *const *sets, int nsets, bd_case_tree *ct, char *err,
                          size_t errlen) {
  return read_tree(path, NULL, 0, sets, nsets, ct, err, errlen);
}

int bd_case_tree_read_buffer(const char *name, const char *buf, size_t len, const char *const *sets, int nsets,
                             bd_case_tree *ct, char *err, size_t errlen) {
  return read_tree(name, buf ? buf : "", buf ? len : 0, sets, nsets, ct, err, errlen);
}

int bd_case_is_tree(const char *path, const char *const *sets, int nsets) {
  yaml_document_t doc;
  graft gr;
  char e[8];
  if (bd_load_set(path, NULL, 0, sets, nsets, &doc, &gr, e, sizeof e)) return 0;
  cx c = {path, &doc, NULL, e, sizeof e, 0, &gr, NULL, NULL};
  yaml_node_t *root = yaml_document_get_root_node(&doc);
  int yes = is_map(root) && map_lookup(&c, root, "beams") != NULL;
  yaml_document_delete(&doc);
  free(gr.first);
  return yes;
}
