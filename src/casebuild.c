/* casebuild.c: the spec (bd_spec) from the case's YAML tree.
 *
 * The top-level mapping is walked with its table (caseschema.c); each
 * section's handler walks its own mapping the same way, in two phases: the
 * keys (bd_map_collect: unknown, duplicate, not applicable, missing), then
 * the checks that involve more than one key (either 'EI' or 'E', at_length or
 * at_time, ...), then the values (bd_map_apply), each by its key's handler.
 * The deployment and control sections are casedeploy.c's.
 *
 * bd_case_read, bd_case_read_set and bd_case_read_buffer load the tree
 * (yamltree.c, the overrides applied) and build the spec from it. */
#include "caseio.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ----------------------------------------------------------- top level --- */

int bd_h_name(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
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

int bd_h_axis(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_body_spec *B = b;
  UNUSED(f);
  if (bd_get_dir3(c, v, p, B->axis[0])) return 2;
  B->ndof = 1;
  return 0;
}

int bd_h_axes(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_body_spec *B = b;
  char g[96], pi[PATHMAX];
  UNUSED(f);
  if (!is_seq(v) || seqlen(v) < 1 || seqlen(v) > BD_MAXHINGE)
    return fail(c, v, p, "expected a list of 1 to %d axis vectors, got %s", BD_MAXHINGE,
                bd_got(v, g, sizeof g));
  for (size_t i = 0; i < seqlen(v); i++) {
    bd_path_idx(pi, p, i);
    if (bd_get_dir3(c, seqitem(c, v, i), pi, B->axis[i])) return 2;
  }
  B->ndof = (int)seqlen(v);
  return 0;
}

/* stiffness, damping, rest: a scalar for every axis, or one per axis. */
int bd_h_peraxis(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_body_spec *B = b;
  double *d = AT(b, f), x;
  char g[96];
  if (is_seq(v) && seqlen(v) == (size_t)B->ndof) return bd_get_vecn(c, v, p, seqlen(v), f->cons, &f->lim, d);
  if (is_scalar(v) && !bd_node_number(v, &x) && cons_ok(x, f->cons)) {
    if (bd_range_check(c, v, p, f->cons, &f->lim, x)) return 2;
    for (int i = 0; i < B->ndof; i++) d[i] = x;
    return 0;
  }
  return fail(c, v, p, "expected a number%s or a list of %d (one per axis), got %s",
              bd_cons_text[f->cons], B->ndof, bd_got(v, g, sizeof g));
}

static void body_defaults(bd_body_spec *B) {
  memset(B, 0, sizeof *B);
  B->C0[0] = B->C0[4] = B->C0[8] = 1;
  B->ndof = 1;
  B->axis[0][2] = 1;
}

int bd_h_bodies(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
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
    if (bd_map_collect(c, bn, pi, &bd_body_tab, 1u, NULL, &sn)) return 2;
    if (bd_seen_val(&sn, &bd_body_tab, "axis") && bd_seen_val(&sn, &bd_body_tab, "axes")) {
      char pk[PATHMAX];
      bd_path_key(pk, pi, "axes");
      return fail(c, bd_seen_key(&sn, &bd_body_tab, "axes"), pk,
                  "expected either 'axis' or 'axes', not both");
    }
    if (bd_map_apply(c, pi, &bd_body_tab, B, &sn)) return 2;
  }
  return 0;
}

/* ------------------------------------------------------------ reference --- */

int bd_h_ref_source(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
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

/* reference: a list of at most BD_MAXREF values the run is compared with */
int bd_h_reference(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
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
    if (bd_map_collect(c, rn, pi, &bd_ref_tab, 1u, NULL, &sn)) return 2;
    yaml_node_t *kl = bd_seen_key(&sn, &bd_ref_tab, "at_length"), *kt = bd_seen_key(&sn, &bd_ref_tab, "at_time");
    if ((kl != NULL) == (kt != NULL)) {
      bd_path_key(pk, pi, kl ? "at_time" : "at_length");
      return fail(c, kl && kt ? kt : rn, pk, "expected exactly one of 'at_length' (m) and 'at_time' (s)");
    }
    const char *need[] = {"quantity", "value"};
    for (int k = 0; k < 2; k++)
      if (!bd_seen_key(&sn, &bd_ref_tab, need[k])) {
        bd_path_key(pk, pi, need[k]);
        return fail(c, rn, pk, "expected a '%s' in each reference", need[k]);
      }
    if (bd_map_apply(c, pi, &bd_ref_tab, R, &sn)) return 2;
    R->at_length = kl != NULL;
  }
  return 0;
}

/* ----------------------------------------------------------------- beam --- */

int bd_h_section(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_beam_spec *bm = b;
  char pw[PATHMAX], g[96];
  int k;
  seen sn;
  UNUSED(f);
  if (bd_walk_variant(c, v, p, &bd_section_tab, bm, &sn, &k)) return 2;
  bm->section = k == SH_TUBE ? BD_SECTION_TUBE : BD_SECTION_SOLID;
  if (k == SH_TUBE && bm->wall > bm->diameter / 2) {
    yaml_node_t *w = bd_seen_val(&sn, &bd_section_tab, "wall");
    bd_path_key(pw, p, "wall");
    return fail(c, w, pw, "expected a number > 0 and <= diameter/2 (= %g), got %s", bm->diameter / 2,
                bd_got(w, g, sizeof g));
  }
  return 0;
}

int bd_h_shear(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_beam_spec *bm = b;
  seen sn;
  UNUSED(f);
  if (bd_map_collect(c, v, p, &bd_shear_tab, 1u, NULL, &sn)) return 2;
  if (!bd_seen_val(&sn, &bd_shear_tab, "area") && bm->section == BD_SECTION_NONE) {
    char pa[PATHMAX];
    bd_path_key(pa, p, "area");
    return fail(c, v, pa, "missing required key (required without beam.section)");
  }
  return bd_map_apply(c, p, &bd_shear_tab, bm, &sn);
}

int bd_h_beam(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_beam_spec *bm = AT(b, f);
  char pk[PATHMAX];
  seen sn;
  const int vb = c->boom ? BV_BOOM : BV_BEAM; /* a boom of beams: (casebeams.c) takes its keys too */
  c->s->kind = BD_BEAM_PLANAR;
  if (bd_map_collect(c, v, p, &bd_beam_tab, V(vb), bd_beam_tab.variants[vb], &sn)) return 2;
  if (c->boom) *c->boom = sn;
  yaml_node_t *kl = bd_seen_key(&sn, &bd_beam_tab, "links");
  bd_path_key(pk, p, "links");
  if (kl && c->has_deploy)
    return fail(c, kl, pk,
                "key '%s' does not apply with a deployment (n follows from deployment.start_length)",
                pk);
  if (!kl && !c->has_deploy)
    return fail(c, v, pk, "missing required key (required without a deployment)");
  yaml_node_t *kei = bd_seen_key(&sn, &bd_beam_tab, "EI"), *ke = bd_seen_key(&sn, &bd_beam_tab, "E");
  if (kei && ke) {
    yaml_node_t *later = bd_later_of(c, kei, ke);
    bd_path_key(pk, p, later == ke ? "E" : "EI");
    return fail(c, later, pk, "expected either 'EI' or 'E' (with 'section'), not both");
  }
  if (!kei && !ke) {
    bd_path_key(pk, p, "EI");
    return fail(c, v, pk, "missing required key (give 'EI', or 'E' with 'section')");
  }
  if (ke && !bd_seen_val(&sn, &bd_beam_tab, "section")) {
    bd_path_key(pk, p, "section");
    return fail(c, v, pk, "missing required key (required with 'E')");
  }
  if (bd_map_apply(c, p, &bd_beam_tab, bm, &sn)) return 2;
  if (!kei) bm->EI = -1;
  return 0;
}

/* ----------------------------------------------------------------- base --- */

/* base.rotation.type's names (caseschema.c) as the spec's kinds */
static const bd_rot_kind rot_kinds[RT_COUNT] = {
    [RT_NONE] = BD_ROT_NONE, [RT_CONSTANT] = BD_ROT_CONSTANT, [RT_SPINUP] = BD_ROT_SPINUP,
    [RT_EQ26] = BD_ROT_EQ26, [RT_TABLE] = BD_ROT_TABLE};

int bd_h_times(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_rot_spec *r = b;
  return bd_get_times(c, v, p, 0, &f->lim, &r->tab_t, &r->ntab);
}

int bd_h_omegas(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_rot_spec *r = b;
  char g[96], pi[PATHMAX];
  if (!is_seq(v) || seqlen(v) != (size_t)r->ntab)
    return fail(c, v, p, "expected a list of %d vectors (one per time), got %s", r->ntab,
                bd_got(v, g, sizeof g));
  r->tab_w = calloc(3 * (size_t)r->ntab, sizeof *r->tab_w);
  if (!r->tab_w) return bd_fail_mark(c, NULL, NULL, "out of memory");
  for (size_t i = 0; i < seqlen(v); i++) {
    bd_path_idx(pi, p, i);
    if (bd_get_vecn(c, seqitem(c, v, i), pi, 3, CN_ANY, &f->lim, r->tab_w + 3 * i)) return 2;
  }
  return 0;
}

int bd_h_rotation(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_rot_spec *r = &c->s->rot;
  char vname[32], pk[PATHMAX], g[96];
  int k;
  seen sn;
  UNUSED(b), UNUSED(f);
  if (bd_pick_variant(c, v, p, &bd_rot_tab, &k, vname, sizeof vname)) return 2;
  r->kind = rot_kinds[k];
  if (k == RT_SPINUP || k == RT_EQ26) {
    r->omega[0] = r->omega[1] = 0, r->omega[2] = 1; /* axis b3 */
  }
  if (k == RT_EQ26) {
    r->omega1 = 0.0174533;
    r->t1 = 600;
    r->bias[0] = 0.001, r->bias[1] = r->bias[2] = 0;
  }
  if (bd_walk_map(c, v, p, &bd_rot_tab, V(k), vname, r, &sn)) return 2;
  yaml_node_t *t1 = bd_seen_val(&sn, &bd_rot_tab, "t1");
  bd_path_key(pk, p, "t1");
  if (k == RT_SPINUP && !(r->t1 > r->t0))
    return fail(c, t1, pk, "expected a number > t0 (= %g), got %s", r->t0, bd_got(t1, g, sizeof g));
  if (k == RT_EQ26 && !(r->t1 > 0))
    return fail(c, t1, pk, "expected a number > 0, got %s", bd_got(t1, g, sizeof g));
  return 0;
}

int bd_h_translation(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_trans_spec *t = &c->s->trans;
  int k;
  seen sn;
  UNUSED(b), UNUSED(f);
  if (bd_walk_variant(c, v, p, &bd_trans_tab, t, &sn, &k)) return 2;
  t->kind = k == TT_SINE ? BD_TRANS_SINE : BD_TRANS_NONE;
  return 0;
}

/* base.anchor: d does not apply with a deployment (it follows from start_length). */
/* base: the keys of a free base only with base.dynamics: free, mass and
 * inertia required there, no prescribed motion with it (docs/case-format.md) */
int bd_h_base(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  static const char *const fbkeys[] = {"mass", "inertia", "com", "force", "torque", "initial"};
  seen sn;
  char pk[PATHMAX];
  UNUSED(f);
  if (bd_map_collect(c, v, p, &bd_base_tab, 1u, NULL, &sn) || bd_map_apply(c, p, &bd_base_tab, b, &sn)) return 2;
  const int fr = c->s->free_base.on;
  for (size_t i = 0; i < sizeof fbkeys / sizeof fbkeys[0]; i++) {
    yaml_node_t *k = bd_seen_key(&sn, &bd_base_tab, fbkeys[i]);
    bd_path_key(pk, p, fbkeys[i]);
    if (k && !fr) return fail(c, k, pk, "key '%s' applies with base.dynamics: free", pk);
    if (fr && i < 2 && !k) return fail(c, v, pk, "missing required key (required with dynamics: free)");
  }
  static const char *const motion[] = {"rotation", "translation"};
  for (int i = 0; fr && i < 2; i++) {
    yaml_node_t *k = bd_seen_key(&sn, &bd_base_tab, motion[i]);
    bd_path_key(pk, p, motion[i]);
    if (k) return fail(c, k, pk, "key '%s' does not apply with dynamics: free (B moves as the loads on it make it; "
                                 "give base.initial.omega)", pk);
  }
  return 0;
}

/* base.force, base.torque: a vector (constant), or {times, values} (one
 * vector per time, piecewise linear, held outside) */
static int fb_load(cx *c, yaml_node_t *v, const char *p, const fld *f, double *vec, int *n, double **tt, double **vv) {
  char g[96], pk[PATHMAX], pi[PATHMAX];
  if (!is_map(v)) return bd_get_vecn(c, v, p, 3, CN_ANY, &f->lim, vec);
  seen sn;
  if (bd_map_collect(c, v, p, &bd_fbtable_tab, 1u, NULL, &sn)) return 2;
  static const range tlim = {0, 1e9, "s"};
  bd_path_key(pk, p, "times");
  if (bd_get_times(c, bd_seen_val(&sn, &bd_fbtable_tab, "times"), pk, 0, &tlim, tt, n)) return 2;
  yaml_node_t *vs = bd_seen_val(&sn, &bd_fbtable_tab, "values");
  bd_path_key(pk, p, "values");
  if (!is_seq(vs) || seqlen(vs) != (size_t)*n)
    return fail(c, vs, pk, "expected a list of %d vectors (one per time), got %s", *n, bd_got(vs, g, sizeof g));
  *vv = calloc(3 * (size_t)*n, sizeof **vv);
  if (!*vv) return bd_fail_mark(c, NULL, NULL, "out of memory");
  for (size_t i = 0; i < seqlen(vs); i++) {
    bd_path_idx(pi, pk, i);
    if (bd_get_vecn(c, seqitem(c, vs, i), pi, 3, CN_ANY, &f->lim, *vv + 3 * i)) return 2;
  }
  return 0;
}

int bd_h_fb_force(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_base_free_spec *fb = AT(b, f);
  return fb_load(c, v, p, f, fb->force, &fb->nforce, &fb->force_t, &fb->force_v);
}

int bd_h_fb_torque(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_base_free_spec *fb = AT(b, f);
  return fb_load(c, v, p, f, fb->torque, &fb->ntorque, &fb->torque_t, &fb->torque_v);
}

/* base.initial: omega, velocity, position, or state (B's whole state, as a
 * restart.yaml gives it), not both */
int bd_h_fb_initial(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  static const char *const parts[] = {"omega", "velocity", "position"};
  seen sn;
  char pk[PATHMAX];
  UNUSED(f);
  if (bd_map_collect(c, v, p, &bd_fbinit_tab, 1u, NULL, &sn)) return 2;
  yaml_node_t *st = bd_seen_key(&sn, &bd_fbinit_tab, "state");
  for (int i = 0; st && i < 3; i++)
    if (bd_seen_key(&sn, &bd_fbinit_tab, parts[i])) {
      bd_path_key(pk, p, "state");
      return fail(c, st, pk, "expected either %s.state or %s.omega, velocity, position, not both", p, p);
    }
  return bd_map_apply(c, p, &bd_fbinit_tab, b, &sn);
}

/* base.initial.state: xb as the solver holds it (docs/theory.md 13.5):
 * planar [angle, x, y, w, v1, v2], spatial [e0..e3, r (N), w (B), v (B)],
 * the quaternion of unit length to round-off */
int bd_h_fb_state(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_base_free_spec *fb = AT(b, f);
  const int n = c->s->kind == BD_BEAM_PLANAR ? 6 : 13;
  if (c->boom)
    return fail(c, v, p, "applies to a single beam (beam:), not to a tree of booms (beams:), which writes no "
                         "restart.yaml");
  if (bd_get_vecn(c, v, p, (size_t)n, CN_ANY, &f->lim, fb->state)) return 2;
  if (n == 13) {
    const double *e = fb->state, e2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2] + e[3] * e[3];
    if (!(fabs(e2 - 1.0) <= 1e-9))
      return fail(c, v, p, "expected the quaternion (the first 4 numbers) of unit length, got |e|^2 = %.17g", e2);
  }
  fb->nstate = n;
  return 0;
}

int bd_h_anchor(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  seen sn;
  UNUSED(f);
  if (bd_map_collect(c, v, p, &bd_anchor_tab, 1u, NULL, &sn)) return 2;
  yaml_node_t *kd = bd_seen_key(&sn, &bd_anchor_tab, "d");
  if (kd && c->has_deploy) {
    char pk[PATHMAX];
    bd_path_key(pk, p, "d");
    return fail(c, kd, pk,
                "key '%s' does not apply with a deployment (d follows from deployment.start_length)",
                pk);
  }
  return bd_map_apply(c, p, &bd_anchor_tab, b, &sn);
}

/* ------------------------------------------------------------------ run --- */

int bd_h_max_steps(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  double x;
  char g[96];
  UNUSED(f);
  if (bd_node_number(v, &x) || x != floor(x) || x < 1 || x > (double)MAXSTEPS)
    return fail(c, v, p, "expected an integer from 1 to %ld, got %s", MAXSTEPS, bd_got(v, g, sizeof g));
  ((bd_run_spec *)b)->max_steps = (long)x;
  return 0;
}

/* The longest the beam gets, l = n L + d (after `deployment`). */
double bd_beam_lmax(const bd_spec *s) {
  if (s->deploy.law == BD_DEPLOY_FEEDBACK) return s->deploy.max_length;
  if (s->deploy.law != BD_DEPLOY_NONE) return fmax(s->deploy.start_length, s->deploy.final_length);
  return s->beam.links * s->beam.L + s->anchor_d;
}

int bd_h_probes(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_run_spec *r = b;
  char g[96], pi[PATHMAX];
  double lmax = bd_beam_lmax(c->s);
  if (!is_seq(v) || seqlen(v) > BD_MAXPROBE)
    return fail(c, v, p, "expected a list of at most %d numbers >= 0 (m from the tip), got %s",
                BD_MAXPROBE, bd_got(v, g, sizeof g));
  for (size_t i = 0; i < seqlen(v); i++) {
    yaml_node_t *it = seqitem(c, v, i);
    bd_path_idx(pi, p, i);
    if (bd_get_number(c, it, pi, CN_NONNEG, &f->lim, &r->probe[i])) return 2;
    if (r->probe[i] > lmax)
      return fail(c, it, pi, "expected a number from 0 to %g (the longest the beam gets), got %s",
                  lmax, bd_got(it, g, sizeof g));
  }
  r->nprobe = (int)seqlen(v);
  return 0;
}

/* run: everything optional; t_end stays -1 when absent (the `run` command
 * checks that a case without a deployment has one). */
int bd_h_run(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_run_spec *r = AT(b, f);
  int k = c->s->kind == BD_CHAIN ? RV_CHAIN : c->has_deploy ? RV_DEPLOY : RV_BEAM;
  seen sn;
  if (bd_map_collect(c, v, p, &bd_run_tab, V(k), bd_run_tab.variants[k], &sn)) return 2;
  yaml_node_t *kt = bd_seen_key(&sn, &bd_run_tab, "t_end"), *kh = bd_seen_key(&sn, &bd_run_tab, "hold");
  if (kt && kh) {
    char pk[PATHMAX];
    yaml_node_t *later = bd_later_of(c, kt, kh);
    bd_path_key(pk, p, later == kh ? "hold" : "t_end");
    return fail(c, later, pk, "expected either 't_end' or 'hold', not both");
  }
  return bd_map_apply(c, p, &bd_run_tab, r, &sn);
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
  return bd_get_vecn(c, v, p, (size_t)n, CN_ANY, r, *x);
}

int bd_h_q(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  UNUSED(b);
  return get_state(c, v, p, &f->lim, &c->s->q0, &c->s->nq0);
}

int bd_h_u(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  UNUSED(b);
  return get_state(c, v, p, &f->lim, &c->s->u0, &c->s->nu0);
}

/* initial.state_file: the state in a file beside the case (restart.c), as a
 * restart.yaml of a chain too large for initial.q/u names it */
int bd_h_state_file(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  UNUSED(b);
  UNUSED(f);
  char g[96], e[700];
  if (!is_scalar(v) || v->data.scalar.length == 0 || v->data.scalar.length > 255 ||
      strlen(sval(v)) != v->data.scalar.length)
    return fail(c, v, p, "expected the name of a file beside the case file, got %s", bd_got(v, g, sizeof g));
  if (c->s->nq0 || c->s->nu0)
    return fail(c, v, p, "expected either initial.q and initial.u or initial.state_file, not both");
  if (!(c->s->run.t_start >= 0))
    return fail(c, v, p, "needs run.t_start, the instant of the state (a restart.yaml gives both)");
  double *q, *u;
  int n;
  if (bd_state_read(c->base ? c->base : c->file, sval(v), c->s->run.t_start, &q, &u, &n, e, sizeof e))
    return fail(c, v, p, "%s", e);
  int want = spec_ndof(c->s);
  if (!(c->has_deploy && c->s->kind != BD_CHAIN) && n != want) { /* a deploying beam's count: after compilation */
    free(q);
    free(u);
    return fail(c, v, p, "the state file holds %d hinge DOF, the case has %d", n, want);
  }
  c->s->q0 = q;
  c->s->u0 = u;
  c->s->nq0 = c->s->nu0 = n;
  snprintf(c->s->state_file, sizeof c->s->state_file, "%s", sval(v));
  return 0;
}

/* ------------------------------------------------------------ the case --- */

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

/* The top-level mapping: a mapping, its keys collected into sn; name the
 * default case name (cap bytes).  0, or 2. */
int bd_case_top(cx *c, char *name, size_t cap, seen *sn) {
  yaml_node_t *root = yaml_document_get_root_node(c->doc);
  char g[96];
  if (!root || (is_scalar(root) && root->data.scalar.length == 0)) {
    yaml_mark_t m = {0, 0, 0};
    return bd_fail_mark(c, &m, NULL, "expected a YAML mapping at top level");
  }
  if (!is_map(root))
    return fail(c, root, NULL, "expected a YAML mapping at top level, got %s", bd_got(root, g, sizeof g));
  default_name(c->file, name, cap);
  return bd_map_collect(c, root, "", &bd_top_tab, 1u, NULL, sn);
}

static int case_build(cx *c) {
  bd_spec *s = c->s;
  yaml_node_t *root = yaml_document_get_root_node(c->doc);
  char g[96];
  seen sn;
  if (bd_case_top(c, s->name, sizeof s->name, &sn)) return 2;
  yaml_node_t *kbs = bd_seen_key(&sn, &bd_top_tab, "beams");
  if (kbs)
    return fail(c, kbs, "beams", "a case of several booms: read by bd_case_tree_read_set (boomdyn check, run and "
                "accel take it), not as a single beam");
  yaml_node_t *kc = bd_seen_key(&sn, &bd_top_tab, "chain"), *kb = bd_seen_key(&sn, &bd_top_tab, "beam");
  if (kc && kb) {
    yaml_node_t *later = bd_later_of(c, kc, kb);
    return fail(c, later, later == kb ? "beam" : "chain",
                "expected exactly one of 'chain' or 'beam', got both");
  }
  if (!kc && !kb)
    return fail(c, root, "chain", "missing required key (give exactly one of 'chain' or 'beam')");
  yaml_node_t *kd = bd_seen_key(&sn, &bd_top_tab, "deployment");
  if (kd && kc)
    return fail(c, kd, "deployment",
                "key 'deployment' does not apply to a chain (deployment needs a beam)");
  c->has_deploy = kd != NULL;
  if (bd_map_apply(c, "", &bd_top_tab, s, &sn)) return 2;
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
  return bd_case_from_doc_at(doc, path, NULL, gr, s, err, errlen);
}

/* The same with the state file of initial.state_file found beside base (the
 * file a restart.yaml is written as), not beside path. */
int bd_case_from_doc_at(yaml_document_t *doc, const char *path, const char *base, const graft *gr, bd_spec *s,
                        char *err, size_t errlen) {
  cx c = {path, doc, s, err, errlen, 0, gr, base, NULL};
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
