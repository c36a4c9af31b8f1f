/* casedeploy.c: the deployment and control sections of the spec.
 *
 * deployment: the law (docs/theory.md 5.1) and its keys, the lengths it
 * moves between (at least one link out, at most MAXLINKS), and the chain at
 * the start (n links out and the exit distance d, 5.3).  control (docs/
 * theory.md 12): the l'' law of a feedback deployment (12.2), the tip
 * thruster (12.3), or a plugin (12.4). */
#include "caseio.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SNAP_TOL 1e-9 /* relative: a deployment length this close to a multiple of L is one */

/* ----------------------------------------------------------- deployment --- */

/* deployment.law's names (caseschema.c) as the spec's laws */
static const bd_deploy_law law_kinds[DL_COUNT] = {
    [DL_EQ20] = BD_DEPLOY_EQ20,   [DL_EQ21] = BD_DEPLOY_EQ21,         [DL_CONSTANT] = BD_DEPLOY_CONSTANT,
    [DL_TABLE] = BD_DEPLOY_TABLE, [DL_FEEDBACK] = BD_DEPLOY_FEEDBACK, [DL_PROFILE] = BD_DEPLOY_PROFILE};

int bd_h_clock_zero(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_deploy_spec *d = b;
  if (bd_get_number(c, v, p, f->cons, &f->lim, &d->clock_zero_length)) return 2;
  d->has_clock_zero = 1;
  return 0;
}

int bd_h_dtimes(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_deploy_spec *d = b;
  return bd_get_times(c, v, p, 1, &f->lim, &d->tab_t, &d->ntab);
}

/* A list of numbers, one per time (after times), into a new array *x. */
static int get_per_time(cx *c, yaml_node_t *v, const char *p, const bd_deploy_spec *d, const fld *f,
                        double **x) {
  const int cons = f->cons;
  char g[96];
  if (!is_seq(v) || seqlen(v) != (size_t)d->ntab)
    return fail(c, v, p, "expected a list of %d numbers%s (one per time), got %s", d->ntab, bd_cons_text[cons],
                bd_got(v, g, sizeof g));
  *x = malloc((size_t)d->ntab * sizeof **x);
  if (!*x) return bd_fail_mark(c, NULL, NULL, "out of memory");
  return bd_get_vecn(c, v, p, seqlen(v), cons, &f->lim, *x);
}

/* Law table: one speed >= 0 per time (after times), not all zero. */
int bd_h_speeds(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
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
int bd_h_lengths(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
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
int bd_h_rates(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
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
int bd_h_accels(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  return get_per_time(c, v, p, b, f, &((bd_deploy_spec *)b)->tab_ldd);
}

/* Law profile: the interpolant between the samples moves monotonically too
 * (to 1e-9 L, the events' tolerance); the error marks the larger rate of the
    * interval where it first moves back. */
static int profile_monotone(cx *c, const char *p, const bd_deploy_spec *d, const seen *sn) {
  double t_at, back;
  int i = bd_deploy_profile_backtrack(d, 1e-9 * c->s->beam.L, &t_at, &back);
  if (!i) return 0;
  char g[96], pr[PATHMAX], pi[PATHMAX];
  int k = fabs(d->tab_ld[i]) >= fabs(d->tab_ld[i - 1]) ? i : i - 1;
  yaml_node_t *nr = bd_seen_val(sn, &bd_deploy_tab, "rates"), *it = seqitem(c, nr, (size_t)k);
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
  yaml_node_t *nmin = bd_seen_val(sn, &bd_deploy_tab, "min_length");
  yaml_node_t *nmax = bd_seen_val(sn, &bd_deploy_tab, "max_length");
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

int bd_h_deployment(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_spec *s = c->s;
  bd_deploy_spec *d = &s->deploy;
  char vname[32], pk[PATHMAX], g[96];
  int k;
  seen sn;
  UNUSED(b), UNUSED(f);
  if (s->kind == BD_CHAIN) /* case_build catches this first */
    return fail(c, v, p, "key 'deployment' does not apply to a chain (deployment needs a beam)");
  if (bd_pick_variant(c, v, p, &bd_deploy_tab, &k, vname, sizeof vname)) return 2;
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
  if (bd_walk_map(c, v, p, &bd_deploy_tab, V(k), vname, d, &sn)) return 2;
  if (k == DL_PROFILE) { /* the samples' own checks: bd_h_lengths, bd_h_rates */
    if (profile_monotone(c, p, d, &sn)) return 2;
    deploy_start(s);
    return 0;
  }
  const double L = s->beam.L, lmax = (double)MAXLINKS * L;
  const char *mode = bd_mode_names[d->retract];
  yaml_node_t *ns = bd_seen_val(&sn, &bd_deploy_tab, "start_length");
  yaml_node_t *nl = bd_seen_val(&sn, &bd_deploy_tab, "final_length");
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
    yaml_node_t *nz = bd_seen_val(&sn, &bd_deploy_tab, "clock_zero_length");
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

/* -------------------------------------------------------------- control --- */

int bd_h_ctl_deployment(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_control_spec *k = b;
  bd_deploy_spec *d = &c->s->deploy;
  char pk[PATHMAX], g[96];
  int t;
  seen sn;
  UNUSED(f);
  k->limit_gain = 1.0; /* the default of every type; tension may give its own */
  if (bd_walk_variant(c, v, p, &bd_ctl_dep_tab, k, &sn, &t)) return 2;
  k->law = t == CT_RATE ? BD_CTL_RATE : BD_CTL_TENSION;
  if (d->law != BD_DEPLOY_FEEDBACK)
    return fail(c, v, p, "expected deployment.law feedback with it (otherwise the length is prescribed)");
  yaml_node_t *nt = bd_seen_val(&sn, &bd_ctl_dep_tab, "target_length");
  bd_path_key(pk, p, "target_length");
  if (k->target_length < d->min_length || k->target_length > d->max_length)
    return fail(c, nt, pk, "expected a number from deployment.min_length (= %g) to deployment.max_length (= %g), got %s",
                d->min_length, d->max_length, bd_got(nt, g, sizeof g));
  if (t == CT_TENSION && c->s->kind == BD_BEAM_SPATIAL)
    return fail(c, v, p, "type tension is for planar beams (beam.model planar)");
  return 0;
}

int bd_h_ctl_thruster(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  seen sn;
  UNUSED(f);
  ((bd_control_spec *)b)->thruster = 1;
  return bd_walk_map(c, v, p, &bd_ctl_thr_tab, 1u, NULL, b, &sn);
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

int bd_h_plugin_path(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  UNUSED(f);
  return get_text(c, v, p, ((bd_control_spec *)b)->plugin_path, BD_PLUGIN_PATHMAX,
                  "a path to a shared library (relative: to the working directory)");
}

int bd_h_plugin_symbol(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_control_spec *k = b;
  char g[96];
  UNUSED(f);
  if (get_text(c, v, p, k->plugin_symbol, sizeof k->plugin_symbol, "a C function name")) return 2;
  for (const char *q = k->plugin_symbol; *q; q++)
    if (!(*q == '_' || (*q >= 'a' && *q <= 'z') || (*q >= 'A' && *q <= 'Z') || (q > k->plugin_symbol && *q >= '0' && *q <= '9')))
      return fail(c, v, p, "expected a C identifier (letters, digits, '_'), got %s", bd_got(v, g, sizeof g));
  return 0;
}

int bd_h_plugin_params(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_control_spec *k = b;
  char g[96];
  if (!is_seq(v) || seqlen(v) > BD_MAXPARAM)
    return fail(c, v, p, "expected a list of at most %d numbers, got %s", BD_MAXPARAM, bd_got(v, g, sizeof g));
  k->nparam = (int)seqlen(v);
  return bd_get_vecn(c, v, p, seqlen(v), CN_ANY, &f->lim, k->param);
}

int bd_h_ctl_plugin(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  seen sn;
  UNUSED(f);
  ((bd_control_spec *)b)->plugin = 1;
  return bd_walk_map(c, v, p, &bd_ctl_plugin_tab, 1u, NULL, b, &sn);
}

int bd_h_control(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  bd_spec *s = c->s;
  bd_control_spec *k = &s->control;
  seen sn;
  UNUSED(b), UNUSED(f);
  if (s->kind == BD_CHAIN) return fail(c, v, p, "key 'control' does not apply to a chain (control needs a beam)");
  if (bd_map_collect(c, v, p, &bd_control_tab, 1u, NULL, &sn)) return 2;
  yaml_node_t *kp = bd_seen_key(&sn, &bd_control_tab, "plugin");
  yaml_node_t *kdp = bd_seen_key(&sn, &bd_control_tab, "deployment");
  yaml_node_t *kt = bd_seen_key(&sn, &bd_control_tab, "thruster");
  if (kp && (kdp || kt)) {
    yaml_node_t *other = kdp ? kdp : kt, *later = bd_later_of(c, kp, other);
    char pk[PATHMAX];
    bd_path_key(pk, p, later == kp ? "plugin" : kdp ? "deployment" : "thruster");
    return fail(c, later, pk, "expected either 'plugin' (it returns l'' and the tip force) or 'deployment'/'thruster', "
                "not both");
  }
  if (!kp && !kdp && !kt) return fail(c, v, p, "expected at least one of 'deployment', 'thruster', 'plugin'");
  return bd_map_apply(c, p, &bd_control_tab, k, &sn);
}
