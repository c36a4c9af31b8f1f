/* Prescribed deployment (docs/theory.md 5, paper Eqs. 20-21): the deployed length
 * l(t) = n L + d in closed form (law profile: the Hermite interpolant of
 * samples), the links out at any instant under the event convention, and the
 * instants where the prescribed motion is not smooth. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "boomdyn.h"

/* ---- the rate law: speed v(t) >= 0 and its integral F(t) from t = 0 ------ */

static void table_eval(const bd_deploy_spec *d, double t, int side, double *v, double *vd, double *F) {
  /* |l'| piecewise-linear in t, clamped (constant) before the first and after
   * the last sample; F integrates it exactly from t = 0.  At a knot the slope
   * of the side asked for (side < 0: the interval that ends there). */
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
  const int lft = side < 0;
  if (lft ? t <= T[0] : t < T[0]) { vt = V[0]; vdt = 0; }
  else if (lft ? t > T[n - 1] : t >= T[n - 1]) { vt = V[n - 1]; vdt = 0; }
  else {
    int lo = 0, hi = n - 1;
    while (hi - lo > 1) { int mid = (lo + hi) / 2; if (lft ? t > T[mid] : t >= T[mid]) lo = mid; else hi = mid; }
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

/* Law profile on its interval i (tab_t[i] <= t <= tab_t[i + 1]): the
 * increment l(t) - tab_l[i] and l', l''.  The Hermite interpolant in
 * s = (t - t_i)/h as a polynomial, from D = l_{i+1} - l_i, V = h l', A = h^2 l''
 * at both ends: quintic (l, l', l'' match at both ends, C2) or, without
 * accelerations, cubic (l, l' match, C1). */
static void profile_piece(const bd_deploy_spec *d, int i, double t, double *dl, double *ld, double *ldd) {
  const double t0 = d->tab_t[i], h = d->tab_t[i + 1] - t0, s = (t - t0) / h;
  const double D = d->tab_l[i + 1] - d->tab_l[i], V0 = h * d->tab_ld[i], V1 = h * d->tab_ld[i + 1];
  double c1 = V0, c2, c3, c4 = 0, c5 = 0;
  if (d->tab_ldd) {
    const double A0 = h * h * d->tab_ldd[i], A1 = h * h * d->tab_ldd[i + 1];
    c2 = 0.5 * A0;
    c3 = 10 * D - 6 * V0 - 4 * V1 - 1.5 * A0 + 0.5 * A1;
    c4 = -15 * D + 8 * V0 + 7 * V1 + 1.5 * A0 - A1;
    c5 = 6 * D - 3 * V0 - 3 * V1 - 0.5 * A0 + 0.5 * A1;
  } else {
    c2 = 3 * D - 2 * V0 - V1;
    c3 = -2 * D + V0 + V1;
  }
  if (dl) *dl = s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))));
  if (ld) *ld = (c1 + s * (2 * c2 + s * (3 * c3 + s * (4 * c4 + s * 5 * c5)))) / h;
  if (ldd) *ldd = (2 * c2 + s * (6 * c3 + s * (12 * c4 + s * 20 * c5))) / (h * h);
}

/* The interval of t (binary search; a knot starts its interval, or with
 * side < 0 ends it: the left-hand limits there), or -1 before the first
 * sample, ntab - 1 after the last one. */
static int profile_interval(const bd_deploy_spec *d, double t, int side) {
  const double *T = d->tab_t;
  const int n = d->ntab, lft = side < 0;
  if (lft ? t <= T[0] : t < T[0]) return -1;
  if (lft ? t > T[n - 1] : t >= T[n - 1]) return n - 1;
  int lo = 0, hi = n - 1;
  while (hi - lo > 1) { int mid = (lo + hi) / 2; if (lft ? t > T[mid] : t >= T[mid]) lo = mid; else hi = mid; }
  return lo;
}

/* Law profile: the increment l(t) - tab_l[0] and l', l'' (the knot values
 * outside the samples). */
static void profile_eval(const bd_deploy_spec *d, double t, int side, double *dl0, double *ld, double *ldd) {
  int i = profile_interval(d, t, side), n = d->ntab;
  if (i < 0 || i == n - 1) {
    int k = i < 0 ? 0 : n - 1;
    if (dl0) *dl0 = d->tab_l[k] - d->tab_l[0];
    if (ld) *ld = d->tab_ld[k];
    if (ldd) *ldd = d->tab_ldd ? d->tab_ldd[k] : 0;
    return;
  }
  double dl;
  profile_piece(d, i, t, &dl, ld, ldd);
  if (dl0) *dl0 = (d->tab_l[i] - d->tab_l[0]) + dl;
}

void bd_deploy_profile_eval(const bd_deploy_spec *d, double t, double *l, double *ld, double *ldd) {
  double dl0;
  profile_eval(d, t, +1, &dl0, ld, ldd);
  if (l) *l = d->tab_l[0] + dl0;
}

int bd_deploy_profile_backtrack(const bd_deploy_spec *d, double tol, double *t_at, double *back) {
  const double sg = d->tab_l[d->ntab - 1] < d->tab_l[0] ? -1.0 : 1.0;
  double best = 0; /* the farthest the motion has got, sg (l - l_0) */
  enum { K = 64 };
  for (int i = 0; i + 1 < d->ntab; i++) {
    const double base = sg * (d->tab_l[i] - d->tab_l[0]), h = d->tab_t[i + 1] - d->tab_t[i];
    if (base > best) best = base;
    for (int k = 1; k <= K; k++) {
      double t = k == K ? d->tab_t[i + 1] : d->tab_t[i] + h * k / K, dl;
      profile_piece(d, i, t, &dl, NULL, NULL);
      double x = base + sg * dl;
      if (best - x > tol) {
        if (t_at) *t_at = t;
        if (back) *back = best - x;
        return i + 1;
      }
      if (x > best) best = x;
    }
  }
  return 0;
}

/* v, v', F at t; at a knot of a table or profile the side's limits (side < 0:
 * the left-hand ones, the motion up to a stop time). */
static void law_eval(const bd_deploy_spec *d, double t, int side, double *v, double *vd, double *F) {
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
    table_eval(d, t, side, &vv, &dv, &FF);
    break;
  case BD_DEPLOY_PROFILE: { /* signed samples: v = sigma l', F = sigma (l - l(t_0)) */
    double sg = d->retract ? -1.0 : 1.0, dl0, ld, ldd;
    profile_eval(d, t, side, &dl0, &ld, &ldd);
    vv = sg * ld;
    dv = sg * ldd;
    FF = sg * dl0;
    break;
  }
  }
  if (v) *v = vv;
  if (vd) *vd = dv;
  if (F) *F = FF;
}

static double law_F(const bd_deploy_spec *d, double t) {
  double F;
  law_eval(d, t, +1, NULL, NULL, &F);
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

/* Law profile: the motion is the samples' own, from the first time to the
 * last, ending exactly at the last length (no bisection: the interpolant of
 * monotone samples may wiggle by round-off where the rate is zero). */
static int profile_setup(bd_model *m, char *err, size_t errlen) {
  const bd_deploy_spec *d = &m->dep;
  const int n = d->ntab;
  if (n < 2 || !d->tab_t || !d->tab_l || !d->tab_ld) {
    snprintf(err, errlen, "deployment: law profile needs at least 2 samples of times, lengths and rates");
    return -1;
  }
  for (int i = 1; i < n; i++)
    if (!(d->tab_t[i] > d->tab_t[i - 1])) {
      snprintf(err, errlen, "deployment: profile times must increase strictly (times[%d])", i);
      return -1;
    }
  if (d->start_length != d->tab_l[0] || d->final_length != d->tab_l[n - 1] ||
      d->retract != (d->tab_l[n - 1] < d->tab_l[0]) || d->tab_l[n - 1] == d->tab_l[0]) {
    snprintf(err, errlen, "deployment: law profile needs start_length = lengths[0], final_length = lengths[last] "
             "(different) and the mode they give");
    return -1;
  }
  m->t_start = d->tab_t[0];
  m->t_stop = d->tab_t[n - 1];
  m->l_stop = d->tab_l[n - 1];
  return 0;
}

/* The other laws: t_start from the clock, t_stop by bisection on F. */
static int law_setup(bd_model *m, char *err, size_t errlen) {
  const bd_deploy_spec *d = &m->dep;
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
  return 0;
}

/* How the prescribed deployment really ends (check, run and summary.json say
 * so): the length and rate at the stop, and a warning when the law stops
 * short of final_length by more than 0.1% of the distance (an eq20 or eq21 whose t_max ends its
 * motion first), or stops with a jump in rate (an impulsive load: the beam
 * is stopped at once from l'), more than 0.1% of the law's mean rate. */
static void end_report(bd_model *m) {
  const bd_deploy_spec *d = &m->dep;
  bd_deploy_state(m, m->t_start, +1, NULL, &m->ld_start, NULL);
  bd_deploy_state(m, m->t_stop, -1, NULL, &m->ld_stop, NULL);
  double span = m->t_stop - m->t_start, mean = span > 0 ? fabs(m->l_stop - d->start_length) / span : 0;
  /* short: by more than 0.1% of the distance (not the rounding of a v_max) */
  int short_ = m->sigma * (d->final_length - m->l_stop) > 1e-3 * fabs(d->final_length - d->start_length);
  int jump = fabs(m->ld_stop) > 1e-3 * mean;
  size_t k = 0;
  m->dep_warning[0] = 0;
  if (short_)
    k += (size_t)snprintf(m->dep_warning, sizeof m->dep_warning,
                          "deployment: the law stops short of final_length %.6g m: its motion ends at t = %.6g s with "
                          "l = %.6g m%s", d->final_length, m->t_stop, m->l_stop,
                          d->law == BD_DEPLOY_EQ20 || d->law == BD_DEPLOY_EQ21 ? " (t_max ends the law)" : "");
  if (jump && k < sizeof m->dep_warning) {
    char hint[160] = "";
    if (d->law == BD_DEPLOY_EQ20)
      snprintf(hint, sizeof hint, "; Eq. 20 stops smoothly when 0.75 v_max t_max = final_length - clock_zero_length "
               "(here %.6g m for %.6g m)", 0.75 * d->v_max * d->t_max,
               fabs(d->final_length - (d->has_clock_zero ? d->clock_zero_length : d->start_length)));
    else if (d->law == BD_DEPLOY_EQ21)
      snprintf(hint, sizeof hint, "; Eq. 21's rate grows towards v_max, so it always stops at speed (law profile "
               "can end at rest)");
    else if (d->law == BD_DEPLOY_CONSTANT)
      snprintf(hint, sizeof hint, "; a constant rate starts and stops at speed");
    snprintf(m->dep_warning + k, sizeof m->dep_warning - k,
             "%sdeployment: the motion stops with a jump in rate, from %.4g m/s to 0 at t = %.6g s (l = %.6g m): "
             "an impulsive load on the beam%s", k ? "; " : "", fabs(m->ld_stop), m->t_stop, m->l_stop, hint);
  }
}

int bd_deploy_setup(bd_model *m, char *err, size_t errlen) {
  if (m->dep.law == BD_DEPLOY_FEEDBACK) { /* no prescribed motion: l, l' are state (control.c) */
    m->sigma = 1.0;
    m->t_start = 0;
    m->t_stop = m->l_stop = NAN;
    m->end_event = 0;
    return 0;
  }
  m->sigma = m->dep.retract ? -1.0 : 1.0;
  if ((m->dep.law == BD_DEPLOY_PROFILE ? profile_setup : law_setup)(m, err, errlen)) return -1;
  end_report(m);
  /* an extrusion that stops on a link boundary: the last link comes out at t_stop */
  double x = m->l_stop / m->L;
  m->end_event = !m->dep.retract && fabs(x - floor(x + 0.5)) <= 1e-9 && floor(x + 0.5) > bd_deploy_initial_links(m);
  return 0;
}

/* l(t), l'(t), l''(t).  side > 0: right-hand limits (the values an interval
 * starting at t sees), side < 0: left-hand limits.  They differ only where the
 * law jumps: at t_start (before it nothing moves; at it the law's rates, so a
 * law that moves at once has l' != 0 there), at t_stop (a law stopped with a
 * nonzero speed or acceleration) and at a table's or profile's knots (l'' of
 * the interval that ends there, or starts there). */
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
  law_eval(d, t, side, &v, &vd, &F);
  law_eval(d, m->t_start, +1, NULL, NULL, &F0);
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
 * and d = 0 (docs/theory.md 5.3).  An extrusion gets there by an event fired when the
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
  /* a cubic profile's knots (l'' jumps there: corners like a table's), last:
   * a caller's short list loses only these.  A quintic profile is C2 at its
   * knots (only l''' jumps), smooth enough for the error control: restarting
   * CVODE at every knot cost accuracy and time (the replay of
   * tests/regress/control.sh) */
  if (m->deploying && m->dep.law == BD_DEPLOY_PROFILE) {
    ADD(m->dep.tab_t[0]); /* the start: held before it */
    if (!m->dep.tab_ldd)
      for (int i = 1; i < m->dep.ntab; i++) if (m->dep.tab_t[i] < m->t_stop) ADD(m->dep.tab_t[i]);
  }
#undef ADD
  qsort(bp, (size_t)n, sizeof *bp, cmp_double);
  int u = 0;
  for (int i = 0; i < n; i++) if (u == 0 || bp[i] > bp[u - 1]) bp[u++] = bp[i];
  return u;
}
