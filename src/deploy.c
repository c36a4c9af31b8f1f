/* Prescribed deployment (docs/theory.md 5, paper Eqs. 20-21): the deployed length
 * l(t) = n L + d in closed form, the links out at any instant under the event
 * convention, and the instants where the prescribed motion is not smooth. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "boomdyn.h"

/* ---- the rate law: speed v(t) >= 0 and its integral F(t) from t = 0 ------ */

static void table_eval(const bd_deploy_spec *d, double t, double *v, double *vd, double *F) {
  /* |l'| piecewise-linear in t, clamped (constant) before the first and after
   * the last sample; F integrates it exactly from t = 0. */
  const double *T = d->tab_t, *V = d->tab_v;
  int n = d->ntab;
  double acc = 0, tp = 0, vp;
  /* speed at time 0 */
  if (0 <= T[0]) vp = V[0];
  else {
    int s = 0;
    while (s < n - 1 && T[s + 1] <= 0) s++;
    vp = s == n - 1 ? V[n - 1] : V[s] + (V[s + 1] - V[s]) * (0 - T[s]) / (T[s + 1] - T[s]);
  }
  double vt = V[0], vdt = 0;
  if (t < T[0]) { vt = V[0]; vdt = 0; } /* at a knot: the right-hand slope */
  else if (t >= T[n - 1]) { vt = V[n - 1]; vdt = 0; }
  else {
    int lo = 0, hi = n - 1;
    while (hi - lo > 1) { int mid = (lo + hi) / 2; if (t >= T[mid]) lo = mid; else hi = mid; }
    vdt = (V[lo + 1] - V[lo]) / (T[lo + 1] - T[lo]);
    vt = V[lo] + vdt * (t - T[lo]);
  }
  if (v) *v = vt;
  if (vd) *vd = vdt;
  if (!F) return;
  /* trapezoids of the piecewise-linear speed between 0 and t (t >= 0 here) */
  for (int i = 0; i <= n; i++) {
    double tk = i < n ? T[i] : t, vk;
    if (tk <= tp) continue;
    if (tk >= t) { tk = t; vk = vt; } else vk = V[i];
    acc += 0.5 * (vp + vk) * (tk - tp);
    tp = tk;
    vp = vk;
    if (tk >= t) break;
  }
  if (tp < t) acc += vp * (t - tp);
  *F = acc;
}

static void law_eval(const bd_deploy_spec *d, double t, double *v, double *vd, double *F) {
  double T = d->t_max, vm = d->v_max, vv = 0, dv = 0, FF = 0;
  switch (d->law) {
  case BD_DEPLOY_NONE: case BD_DEPLOY_FEEDBACK: break; /* feedback: no law of time */
  case BD_DEPLOY_EQ20: /* Eq. (20): v = vmax [1 - (t/T)^3], the motion ends at T */
    if (t <= T) {
      double x = t / T;
      vv = vm * (1 - x * x * x);
      dv = -3 * vm * x * x / T;
      FF = vm * (t - t * x * x * x / 4);
    } else {
      FF = vm * 0.75 * T;
    }
    break;
  case BD_DEPLOY_EQ21: /* Eq. (21): v = vmax [1 - ((T - t)/T)^3], then vmax */
    if (t <= T) {
      double y = (T - t) / T;
      vv = vm * (1 - y * y * y);
      dv = 3 * vm * y * y / T;
      FF = vm * (t - (T - (T - t) * y * y * y) / 4);
    } else {
      vv = vm;
      FF = vm * (0.75 * T + (t - T));
    }
    break;
  case BD_DEPLOY_CONSTANT:
    vv = d->speed;
    FF = d->speed * t;
    break;
  case BD_DEPLOY_TABLE:
    table_eval(d, t, &vv, &dv, &FF);
    break;
  }
  if (v) *v = vv;
  if (vd) *vd = dv;
  if (F) *F = FF;
}

static double law_F(const bd_deploy_spec *d, double t) {
  double F;
  law_eval(d, t, NULL, NULL, &F);
  return F;
}

/* Does the law keep moving forever (its speed never settles at zero)? */
static int law_unbounded(const bd_deploy_spec *d) {
  switch (d->law) {
  case BD_DEPLOY_EQ21: case BD_DEPLOY_CONSTANT: return 1;
  case BD_DEPLOY_TABLE: return d->tab_v[d->ntab - 1] > 0;
  default: return 0;
  }
}

/* Instant after which the law no longer moves (bounded laws only). */
static double law_end(const bd_deploy_spec *d) {
  if (d->law == BD_DEPLOY_EQ20) return d->t_max;
  if (d->law == BD_DEPLOY_TABLE) {
    int i = d->ntab - 1;
    while (i > 0 && d->tab_v[i - 1] == 0) i--;
    return d->tab_t[i];
  }
  return 0;
}

/* Smallest t in [a, b] with F(t) >= target (F nondecreasing), to the last bit. */
static double solve_F(const bd_deploy_spec *d, double a, double b, double target) {
  for (int it = 0; it < 200 && b - a > 0; it++) {
    double mid = 0.5 * (a + b);
    if (mid <= a || mid >= b) break;
    if (law_F(d, mid) >= target) b = mid; else a = mid;
  }
  return b;
}

int bd_deploy_setup(bd_model *m, char *err, size_t errlen) {
  const bd_deploy_spec *d = &m->dep;
  if (d->law == BD_DEPLOY_FEEDBACK) { /* no prescribed motion: l, l' are state (control.c) */
    m->sigma = 1.0;
    m->t_start = 0;
    m->t_stop = m->l_stop = NAN;
    m->end_event = 0;
    return 0;
  }
  m->sigma = d->retract ? -1.0 : 1.0;
  double dist = fabs(d->final_length - d->start_length);
  m->t_start = 0;
  if ((d->law == BD_DEPLOY_EQ20 || d->law == BD_DEPLOY_EQ21) && d->has_clock_zero) {
    /* the law's clock started when l was clock_zero_length: start when it reaches start_length */
    double need = fabs(d->start_length - d->clock_zero_length);
    double hi = d->t_max;
    if (d->law == BD_DEPLOY_EQ20 && need > law_F(d, hi)) {
      snprintf(err, errlen, "deployment: from clock_zero_length the law never reaches start_length");
      return -1;
    }
    while (law_F(d, hi) < need) hi *= 2;
    m->t_start = need > 0 ? solve_F(d, 0, hi, need) : 0;
  }
  double F0 = law_F(d, m->t_start), target = F0 + dist;
  double hi = m->t_start + 1.0;
  if (!law_unbounded(d) && law_F(d, fmax(law_end(d), hi)) < target) {
    m->t_stop = fmax(law_end(d), m->t_start); /* the law stops short of final_length */
  } else {
    while (law_F(d, hi) < target) hi = m->t_start + 2 * (hi - m->t_start);
    m->t_stop = solve_F(d, m->t_start, hi, target);
  }
  double l_at_stop = d->start_length + m->sigma * (law_F(d, m->t_stop) - F0);
  /* clamp the last-bit overshoot onto final_length */
  if (m->sigma * (l_at_stop - d->final_length) > 0) l_at_stop = d->final_length;
  m->l_stop = l_at_stop;
  /* an extrusion that stops on a link boundary: the last link comes out at t_stop */
  double x = m->l_stop / m->L;
  m->end_event = !d->retract && fabs(x - floor(x + 0.5)) <= 1e-9 && floor(x + 0.5) > bd_deploy_initial_links(m);
  return 0;
}

/* l(t), l'(t), l''(t).  side > 0: right-hand limits (the values an interval
 * starting at t sees), side < 0: left-hand limits.  They differ only where the
 * law jumps: at t_start (before it nothing moves; at it the law's rates, so a
 * law that moves at once has l' != 0 there, issue 8.6) and at t_stop (a law
 * stopped with a nonzero speed). */
void bd_deploy_state(const bd_model *m, double t, int side, double *l, double *ld, double *ldd) {
  if (!m->deploying) {
    if (l) *l = m->nlinks * m->L + m->anchor_d;
    if (ld) *ld = 0;
    if (ldd) *ldd = 0;
    return;
  }
  const bd_deploy_spec *d = &m->dep;
  if (m->feedback) { /* the state at the run's start: later, only the run knows l */
    (void)t, (void)side;
    if (l) *l = d->start_length;
    if (ld) *ld = d->start_rate;
    if (ldd) *ldd = 0;
    return;
  }
  int before = side > 0 ? t < m->t_start : t <= m->t_start;
  int after = side > 0 ? t >= m->t_stop : t > m->t_stop;
  if (before || after) {
    if (l) *l = before ? d->start_length : m->l_stop;
    if (ld) *ld = 0;
    if (ldd) *ldd = 0;
    return;
  }
  double v, vd, F, F0;
  law_eval(d, t, &v, &vd, &F);
  law_eval(d, m->t_start, NULL, NULL, &F0);
  if (l) *l = t >= m->t_stop ? m->l_stop : d->start_length + m->sigma * (F - F0);
  if (ld) *ld = m->sigma * v;
  if (ldd) *ldd = m->sigma * vd;
}

void bd_deploy_length(const bd_model *m, double t, double *l, double *ld, double *ldd) {
  bd_deploy_state(m, t, +1, l, ld, ldd);
}

/* Links out for a length l under the convention of docs/theory.md 5.3 (retraction
 * keeps d in (0, L], extrusion in [0, L)); exact multiples within 1e-9 L. */
static int links_for(const bd_model *m, double l, int retract) {
  double x = l / m->L;
  int n = retract ? (int)ceil(x - 1e-9) - 1 : (int)floor(x + 1e-9);
  return n < 1 ? 1 : n;
}

int bd_deploy_initial_links(const bd_model *m) {
  if (!m->deploying) return m->nlinks;
  return links_for(m, m->dep.start_length, m->dep.retract);
}

/* The phase the run ends in.  A deployment that ends on a link boundary
 * (final length kL within 1e-9 L) ends with every link out flexible: k links
 * and d = 0 (issue 8.2).  An extrusion gets there by an event fired when the
 * motion stops (m->end_event: the root function d - L only touches zero
 * there); a retraction simply stops before the event at d = 0 would fire. */
int bd_deploy_final_links(const bd_model *m) {
  if (!m->deploying) return m->nlinks;
  if (m->feedback) return bd_deploy_initial_links(m); /* not known before the run */
  int n = links_for(m, m->l_stop, 0);
  int n0 = bd_deploy_initial_links(m);
  return m->dep.retract ? (n > n0 ? n0 : n) : (n < n0 ? n0 : n);
}

int bd_deploy_links_at(const bd_model *m, double t) {
  if (!m->deploying) return m->nlinks;
  if (m->feedback) return bd_deploy_initial_links(m); /* at the start; later only the run knows */
  double l;
  bd_deploy_length(m, t, &l, NULL, NULL);
  int n = links_for(m, l, m->dep.retract), n0 = bd_deploy_initial_links(m), nf = bd_deploy_final_links(m);
  if (m->end_event && t < m->t_stop && n >= nf) n = nf - 1; /* the last link comes out at t_stop */
  int lo = n0 < nf ? n0 : nf, hi = n0 < nf ? nf : n0;
  return n < lo ? lo : n > hi ? hi : n;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int bd_motion_breakpoints(const bd_model *m, double t0, double t1, double *bp, int cap) {
  int n = 0;
#define ADD(x) do { double x_ = (x); if (x_ > t0 && x_ <= t1 && n < cap) bp[n++] = x_; } while (0)
  if (m->deploying) {
    const bd_deploy_spec *d = &m->dep;
    ADD(m->t_stop);
    if (d->law == BD_DEPLOY_EQ20 || d->law == BD_DEPLOY_EQ21) {
      if (d->t_max < m->t_stop) ADD(d->t_max);
    }
    if (d->law == BD_DEPLOY_TABLE)
      for (int i = 0; i < d->ntab; i++) if (d->tab_t[i] < m->t_stop) ADD(d->tab_t[i]);
  }
  const bd_rot_spec *r = &m->rot;
  if (r->kind == BD_ROT_SPINUP) { ADD(r->t0); ADD(r->t1); }
  if (r->kind == BD_ROT_EQ26) ADD(r->t1);
  if (r->kind == BD_ROT_TABLE) for (int i = 0; i < r->ntab; i++) ADD(r->tab_t[i]);
#undef ADD
  qsort(bp, (size_t)n, sizeof *bp, cmp_double);
  int u = 0;
  for (int i = 0; i < n; i++) if (u == 0 || bp[i] > bp[u - 1]) bp[u++] = bp[i];
  return u;
}
