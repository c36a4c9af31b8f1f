/* Prescribed base motion: angular velocity and acceleration of B (constant,
 * spin-up ramp, Eq. 26, piecewise-linear table), translation of O, the anchor
 * attitude of B (docs/theory.md 1.1, Eq. 26: 9). */
#include <math.h>
#include <string.h>

#include "boomdyn.h"
#include "linalg.h"

/* Piecewise-linear table lookup: segment index s with t in [t_s, t_{s+1}),
 * clamped; returns -1 before the first sample, ntab-1 after the last. */
static int table_segment(const bd_rot_spec *r, double t) {
  if (t < r->tab_t[0]) return -1;
  if (t >= r->tab_t[r->ntab - 1]) return r->ntab - 1;
  int lo = 0, hi = r->ntab - 1; /* t_lo <= t < t_hi */
  while (hi - lo > 1) {
    int mid = (lo + hi) / 2;
    if (t >= r->tab_t[mid]) lo = mid; else hi = mid;
  }
  return lo;
}

void bd_base_motion(const bd_model *m, double t, double w[3], double alpha[3]) {
  const bd_rot_spec *r = &m->rot;
  v3_set(w, 0, 0, 0);
  v3_set(alpha, 0, 0, 0);
  switch (r->kind) {
  case BD_ROT_NONE: break;
  case BD_ROT_CONSTANT: v3_copy(w, r->omega); break;
  case BD_ROT_SPINUP: {
    double s = r->omega0, sd = 0;
    if (t >= r->t1) s = r->omega1;
    else if (t > r->t0) { sd = (r->omega1 - r->omega0) / (r->t1 - r->t0); s = r->omega0 + sd * (t - r->t0); }
    for (int i = 0; i < 3; i++) { w[i] = s * r->omega[i]; alpha[i] = sd * r->omega[i]; }
    break;
  }
  case BD_ROT_EQ26: { /* Eq. (26): w3 = (w1/T) [t - (T/2pi) sin(2 pi t/T)], T = 600 s in the paper */
    double T = r->t1, s, sd, om = 2.0 * M_PI / T;
    if (t <= T) {
      s = r->omega1 / T * (t - sin(om * t) / om);
      sd = r->omega1 / T * (1.0 - cos(om * t)); /* smooth: 0 at t = 0 and t = T */
    } else {
      s = r->omega1;
      sd = 0;
    }
    for (int i = 0; i < 3; i++) { w[i] = r->bias[i] + s * r->omega[i]; alpha[i] = sd * r->omega[i]; }
    break;
  }
  case BD_ROT_TABLE: {
    int sgi = table_segment(r, t);
    if (sgi < 0) { v3_copy(w, &r->tab_w[0]); break; }
    if (sgi >= r->ntab - 1) { v3_copy(w, &r->tab_w[3 * (r->ntab - 1)]); break; }
    double h = r->tab_t[sgi + 1] - r->tab_t[sgi], f = (t - r->tab_t[sgi]) / h;
    const double *w0 = &r->tab_w[3 * sgi], *w1 = &r->tab_w[3 * sgi + 3];
    for (int i = 0; i < 3; i++) { w[i] = w0[i] + f * (w1[i] - w0[i]); alpha[i] = (w1[i] - w0[i]) / h; }
    break;
  }
  }
}

/* Integral of the scalar rate along the fixed axis from 0 to t. */
static double rotation_angle(const bd_model *m, double t) {
  const bd_rot_spec *r = &m->rot;
  switch (r->kind) {
  case BD_ROT_NONE: return 0;
  case BD_ROT_CONSTANT: return v3_norm(r->omega) * t;
  case BD_ROT_SPINUP: {
    /* piecewise-linear rate: integrate segment by segment (also for t < 0) */
    double a = 0, t0 = r->t0, t1 = r->t1, sd = (r->omega1 - r->omega0) / (t1 - t0);
    if (t <= t0) return r->omega0 * t;
    a = r->omega0 * t0;
    double te = t < t1 ? t : t1;
    a += r->omega0 * (te - t0) + 0.5 * sd * (te - t0) * (te - t0);
    if (t > t1) a += r->omega1 * (t - t1);
    return a;
  }
  case BD_ROT_EQ26: { /* bias parallel to the axis (checked at compile); integral of Eq. (26) */
    double T = r->t1, b = v3_dot(r->bias, r->omega), om = 2.0 * M_PI / T, a;
    if (t <= T) a = r->omega1 / T * (0.5 * t * t + (cos(om * t) - 1.0) / (om * om));
    else a = r->omega1 * (0.5 * T + (t - T));
    return a + b * t;
  }
  case BD_ROT_TABLE: {
    const double *ax = m->rot_axis;
    double a = 0, tp = 0, sp;
    double w[3], al[3];
    /* exact trapezoids of the piecewise-linear component along ax, from 0 to t */
    double t_lo = t < 0 ? t : 0, t_hi = t < 0 ? 0 : t, sign = t < 0 ? -1 : 1;
    bd_base_motion(m, t_lo, w, al);
    tp = t_lo;
    sp = v3_dot(w, ax);
    for (int i = 0; i <= r->ntab; i++) {
      double tk = i < r->ntab ? r->tab_t[i] : t_hi;
      if (tk <= tp) continue;
      if (tk > t_hi) tk = t_hi;
      bd_base_motion(m, tk, w, al);
      double sk = v3_dot(w, ax);
      a += 0.5 * (sp + sk) * (tk - tp);
      tp = tk;
      sp = sk;
      if (tk >= t_hi) break;
    }
    if (tp < t_hi) a += sp * (t_hi - tp);
    return sign * a;
  }
  }
  return 0;
}

int bd_base_attitude(const bd_model *m, double t, double C_NB[9]) {
  if (!m->rot_fixed_axis) return -1;
  double R[9];
  m3_rot(R, m->rot_axis, rotation_angle(m, t));
  m3_mul(C_NB, m->C_NB0, R);
  return 0;
}

