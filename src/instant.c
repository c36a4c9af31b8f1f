/* The instant: everything the dynamics needs about time t besides the state
 * (docs/theory.md, "The model").  The prescribed motion has one home here,
 * below the dynamics: base motion (motion.c) and deployment (deploy.c) are
 * independent of each other and of this file; this file combines them into
 * d, d', d'', w_B, alpha_B, the motion of O, a_A (Eq. 19c generalised),
 * gravity in B and the root stiffness (Eq. 2d). */
#include <math.h>
#include <string.h>

#include "boomdyn.h"
#include "linalg.h"

void bd_instant_anchor(const bd_model *m, bd_instant *in) {
  /* a_A = a_O + alpha x r + w x (w x r) + 2 w x (d' e) + d'' e, r = d e (docs/theory.md 1.1) */
  const double *e = m->anchor_dir;
  double r[3], wr[3], v[3];
  for (int i = 0; i < 3; i++) { r[i] = in->d * e[i]; v[i] = in->dd * e[i]; }
  v3_cross(wr, in->w, r);
  for (int i = 0; i < 3; i++) in->aA[i] = in->aO[i] + in->ddd * e[i];
  v3_addcross(in->aA, in->alpha, r);
  v3_addcross(in->aA, in->w, wr);
  for (int i = 0; i < 3; i++) v[i] *= 2.0;
  v3_addcross(in->aA, in->w, v);
}

void bd_instant_fill(const bd_model *m, double t, int n, double d, double dd, double ddd,
                     bd_instant *in) {
  memset(in, 0, sizeof *in);
  in->t = t;
  in->n = m->dpj ? n : 0;
  in->N = m->dpj ? n * m->dpj : m->nmax;
  in->d = d;
  in->dd = dd;
  in->ddd = ddd;
  bd_base_motion(m, t, in->w, in->alpha);
  if (m->trans.kind == BD_TRANS_SINE) { /* x = A sin(2 pi f t + phase) along the direction */
    /* v_O = x' dir in B; its derivative in N: a_O = x'' dir + w_B x v_O */
    double om = 2.0 * M_PI * m->trans.frequency, ph = om * t + m->trans.phase;
    for (int i = 0; i < 3; i++) {
      in->vO[i] = m->trans.amplitude * om * cos(ph) * m->trans.direction[i];
      in->aO[i] = -m->trans.amplitude * om * om * sin(ph) * m->trans.direction[i];
    }
    v3_addcross(in->aO, in->w, in->vO);
  }
  bd_instant_anchor(m, in);
  if (m->gravity_on) {
    double C[9];
    if (bd_base_attitude(m, t, C) == 0) m3_tmulv(in->g, C, m->gravity);
  }
  if (m->dpj) { /* the springs that depend on d (Eq. 2d, or the smooth root) */
    double kd;
    in->kroot = bd_beam_joint_stiffness_d(m, n, d, 0, &kd);
    in->kroot_dot = kd * dd;
    in->knext = bd_beam_joint_stiffness_d(m, n, d, 1, &kd);
    in->knext_dot = kd * dd;
  }
}

void bd_instant_fixed(const bd_model *m, double t, bd_instant *in) {
  if (m->deploying) bd_instant_at(m, t, bd_deploy_links_at(m, t), in);
  else bd_instant_fill(m, t, m->dpj ? m->nlinks : 0, m->anchor_d, 0.0, 0.0, in);
}

void bd_instant_at_side(const bd_model *m, double t, int n, int side, bd_instant *in) {
  if (!m->deploying) { bd_instant_fill(m, t, m->nlinks, m->anchor_d, 0, 0, in); return; }
  double l, ld, ldd;
  bd_deploy_state(m, t, side, &l, &ld, &ldd);
  bd_instant_fill(m, t, n, l - n * m->L, ld, ldd, in);
}

void bd_instant_of_state(const bd_model *m, double t, int n, int side, const double *lx, double ldd,
                         bd_instant *in) {
  if (m->feedback) bd_instant_fill(m, t, n, lx[0] - n * m->L, lx[1], ldd, in);
  else bd_instant_at_side(m, t, n, side, in);
}

void bd_instant_at(const bd_model *m, double t, int n, bd_instant *in) {
  bd_instant_at_side(m, t, n, +1, in);
}
