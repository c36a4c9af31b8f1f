/* Several booms on one base (docs/theory.md 13.9): each boom's articulated
 * inertia and bias (13.3 steps 1-3, its own frame) rotated into B by C_k and
 * shifted from O_k to O, summed with B's own, B's acceleration solved, each
 * boom's outward pass run from it.  A prescribed B gives every boom its
 * motion and they are independent.  O(sum N_k), no allocation. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "boomdyn.h"
#include "freebase.h"
#include "linalg.h"

int bd_tree_nbase(const bd_tree *T) { return T->free ? (T->planar ? 6 : 13) : 0; }

int bd_tree_check(const bd_tree *T, char *err, size_t errlen) {
  if (T->K < 1 || T->K > BD_TREE_MAX) {
    snprintf(err, errlen, "tree: %d booms, expected 1..%d", T->K, BD_TREE_MAX);
    return -1;
  }
  double stowed = 0;
  for (int k = 0; k < T->K; k++) {
    const bd_model *m = T->boom[k];
    const double *C = T->C[k];
    if (m && m->dpj && m->smooth) stowed += m->rho * (fmax(m->dep.start_length, m->dep.final_length) - m->dep.start_length);
    double CC[9], dev = 0;
    if (!m || !m->dpj) { snprintf(err, errlen, "tree: boom %d is not a beam", k + 1); return -1; }
    for (int i = 0; i < 3; i++) /* C^T C */
      for (int j = 0; j < 3; j++) CC[3 * i + j] = C[i] * C[j] + C[3 + i] * C[3 + j] + C[6 + i] * C[6 + j];
    for (int i = 0; i < 9; i++) dev = fmax(dev, fabs(CC[i] - (i % 4 == 0)));
    double det = C[0] * (C[4] * C[8] - C[5] * C[7]) - C[1] * (C[3] * C[8] - C[5] * C[6]) +
                 C[2] * (C[3] * C[7] - C[4] * C[6]);
    if (!(dev < 1e-12) || !(det > 0)) { snprintf(err, errlen, "tree: boom %d's frame is not a rotation", k + 1); return -1; }
    if (m->gravity_on || m->controlled) {
      snprintf(err, errlen, "tree: boom %d has gravity or a control law (not on a tree yet)", k + 1);
      return -1;
    }
    if (T->planar) {
      if (m->kind != BD_BEAM_PLANAR || C[2] != 0 || C[5] != 0 || C[6] != 0 || C[7] != 0 || T->o[k][2] != 0) {
        snprintf(err, errlen, "tree: boom %d is not in B's plane", k + 1);
        return -1;
      }
    }
    if (T->free && !m->force_general) { /* the base's solve reads Z_k, f_k, 1/m_kk, the rotations, root_P */
      snprintf(err, errlen, "tree: boom %d needs the general passes (force_general) on a free base: the planar "
               "and body-axis passes keep records of their own", k + 1);
      return -1;
    }
  }
  if (T->free) { /* B: the material it gives, and a symmetric positive definite inertia */
    const double *I = T->inertia;
    double d2 = I[0] * I[4] - I[1] * I[3];
    double d3 = I[0] * (I[4] * I[8] - I[5] * I[7]) - I[1] * (I[3] * I[8] - I[5] * I[6]) + I[2] * (I[3] * I[7] - I[4] * I[6]);
    if (!(T->mass - stowed > 0)) {
      snprintf(err, errlen, "tree: B's mass must exceed the material its booms extrude (%g kg)", stowed);
      return -1;
    }
    if (!(I[0] > 0 && d2 > 0 && d3 > 0) || I[1] != I[3] || I[2] != I[6] || I[5] != I[7]) {
      snprintf(err, errlen, "tree: B's inertia is not symmetric positive definite");
      return -1;
    }
  }
  return 0;
}

bd_tree_work *bd_tree_work_alloc(const bd_tree *T) {
  bd_tree_work *W = calloc(1, sizeof *W);
  if (!W) return NULL;
  for (int k = 0; k < T->K; k++)
    if (!(W->ws[k] = bd_work_alloc(T->boom[k]->nmax))) { bd_tree_work_free(W); return NULL; }
  return W;
}

void bd_tree_work_free(bd_tree_work *W) {
  if (!W) return;
  for (int k = 0; k < BD_TREE_MAX; k++) bd_work_free(W->ws[k]);
  free(W);
}

void bd_tree_boom_instant(const bd_tree *T, int k, const double w[3], const double vO[3], const double alpha[3],
                          const double aO[3], bd_instant *in) {
  const double *C = T->C[k], *o = T->o[k];
  double v[3], a[3], wo[3];
  /* v_Ok = v_O + w x o,  a_Ok = a_O + alpha x o + w x (w x o), then to boom k's basis */
  v3_cross(wo, w, o);
  for (int c = 0; c < 3; c++) { v[c] = vO[c] + wo[c]; a[c] = aO[c]; }
  v3_addcross(a, alpha, o);
  v3_addcross(a, w, wo);
  m3_tmulv(in->w, C, w);
  m3_tmulv(in->alpha, C, alpha);
  m3_tmulv(in->vO, C, v);
  m3_tmulv(in->aO, C, a);
  bd_instant_anchor(T->boom[k], in);
}

/* boom k's extruded material since its start length (smooth root: it was stowed at O_k) */
static double extruded(const bd_model *m, const bd_instant *in) {
  return m->smooth ? m->rho * (in->n * m->L + in->d - m->dep.start_length) : 0.0;
}

void bd_tree_base_mass(const bd_tree *T, const bd_instant *in, double *MR, double s[3], double J[9]) {
  const double M = T->mass, *c = T->com;
  double cc = v3_dot(c, c);
  *MR = M;
  for (int i = 0; i < 3; i++) {
    s[i] = M * c[i];
    for (int j = 0; j < 3; j++) J[3 * i + j] = T->inertia[3 * i + j] + M * ((i == j ? cc : 0.0) - c[i] * c[j]);
  }
  for (int k = 0; k < T->K; k++) {
    const double dm = extruded(T->boom[k], &in[k]), *o = T->o[k], oo = v3_dot(o, o);
    *MR -= dm;
    for (int i = 0; i < 3; i++) {
      s[i] -= dm * o[i];
      for (int j = 0; j < 3; j++) J[3 * i + j] -= dm * ((i == j ? oo : 0.0) - o[i] * o[j]);
    }
  }
}

static int total_bodies(const bd_tree *T, const bd_instant *in) {
  int n = 0;
  for (int k = 0; k < T->K; k++) n += in[k].N;
  return n;
}

int bd_tree_accel(const bd_tree *T, bd_tree_work *W, bd_instant *in, const double *y, double *udot, double *acc) {
  const int K = T->K;
  if (!T->free) { /* B's motion given: each boom alone */
    for (int k = 0, off = 0; k < K; off += 2 * in[k].N, k++)
      if (bd_ordern_accel(T->boom[k], W->ws[k], &in[k], y + off, y + off + in[k].N, NULL, udot + off / 2)) return -1;
    return 0;
  }
  const double *xb = y + 2 * total_bodies(T, in);
  double w[3], vO[3], Pt[36] = {0}, Xt[6] = {0};
  bd_fb_velocity(T->planar, xb, w, vO);
  for (int k = 0, off = 0; k < K; off += 2 * in[k].N, k++) {
    const bd_model *m = T->boom[k];
    const double *o = T->o[k];
    double P[36], X[6], wk[3], vk[3], wo[3], cw[3];
    /* the boom at zero acceleration of O_k: its frame's w and v_Ok, a_Ok = alpha = 0 */
    m3_tmulv(wk, T->C[k], w);
    v3_cross(wo, w, o);
    for (int c = 0; c < 3; c++) vk[c] = vO[c] + wo[c];
    m3_tmulv(in[k].vO, T->C[k], vk);
    v3_copy(in[k].w, wk);
    v3_set(in[k].alpha, 0, 0, 0);
    v3_set(in[k].aO, 0, 0, 0);
    bd_instant_anchor(m, &in[k]);
    if (bd_fb_chain_articulate(m, W->ws[k], &in[k], y + off, y + off + in[k].N, udot + off / 2, P, X)) return -1;
    /* into B's basis; O_k's acceleration at zero B acceleration, w x (w x o), into the bias;
     * then from O_k to O (Eq. 14 with r = o) */
    bd_fb_rotate6(P, X, T->C[k]);
    v3_cross(cw, w, wo);
    for (int i = 0; i < 6; i++) X[i] += P[6 * i] * cw[0] + P[6 * i + 1] * cw[1] + P[6 * i + 2] * cw[2];
    bd_fb_shift6(P, X, o);
    for (int i = 0; i < 36; i++) Pt[i] += P[i];
    for (int i = 0; i < 6; i++) Xt[i] += X[i];
  }
  /* B: (M_B + sum P) a = (F, T + c x F) - sum X - b_B (docs/theory.md 13.3 step 4) */
  double MR, s[3], J[9], F[3], Tq[3], b[6], a[6];
  bd_tree_base_mass(T, in, &MR, s, J);
  v3_copy(F, T->force);
  v3_copy(Tq, T->torque);
  bd_fb_base_system(Pt, Xt, MR, s, J, w, T->com, F, Tq, b);
  if (bd_fb_spd_solve(Pt, b, T->planar ? BD_FB_PLANE : BD_FB_ALL, T->planar ? 3 : 6, a)) return -1;
  /* each boom's outward pass from O_k's acceleration a_O + alpha x o + w x (w x o), its frame */
  for (int k = 0, off = 0; k < K; off += 2 * in[k].N, k++) {
    const double *o = T->o[k];
    double aB[3], ak[6], wo[3];
    v3_copy(aB, a);
    v3_addcross(aB, a + 3, o);
    v3_cross(wo, w, o);
    v3_addcross(aB, w, wo);
    m3_tmulv(ak, T->C[k], aB);
    m3_tmulv(ak + 3, T->C[k], a + 3);
    bd_fb_chain_outward(T->boom[k], W->ws[k], &in[k], ak, udot + off / 2);
  }
  if (acc) memcpy(acc, a, sizeof a);
  return 0;
}

void bd_tree_rates(const bd_tree *T, const double *xb, const double *acc, double *xbdot) {
  bd_fb_rates(T->planar, T->C_NB0, xb, acc, xbdot);
}

void bd_tree_momentum(const bd_tree *T, bd_instant *in, const double *y, double *work, double p[3], double H[3],
                      double rG[3], double *mass) {
  const double *xb = y + 2 * total_bodies(T, in);
  double w[3], vO[3], zero[3] = {0, 0, 0}, MR, s[3], J[9], t[3], t2[3];
  bd_fb_velocity(T->planar, xb, w, vO);
  bd_tree_base_mass(T, in, &MR, s, J);
  /* B: p = M_R v_O + w x s, H_O = s x v_O + J w, first moment S about O, mass MT */
  double pB[3], HO[3], S[3], MT = MR;
  v3_cross(pB, w, s);
  v3_cross(HO, s, vO);
  m3_mulv(t, J, w);
  for (int c = 0; c < 3; c++) { pB[c] += MR * vO[c]; HO[c] += t[c]; S[c] = s[c]; }
  /* a point mass dm at r (from O) with velocity v and a body's J omega add
   * dm v, dm r, r x dm v + J omega */
  for (int k = 0, off = 0; k < T->K; off += 2 * in[k].N, k++) {
    const bd_model *m = T->boom[k];
    const int N = in[k].N;
    const double *C = T->C[k], *o = T->o[k];
    double *pos = work, *vel = work + 3 * N, *om = work + 6 * N, *CB = work + 9 * N;
    bd_tree_boom_instant(T, k, w, vO, zero, zero, &in[k]);
    bd_chain_velocities(m, &in[k], y + off, y + off + N, pos, vel, om, CB);
    if (m->smooth) { /* OA: rho dx at o + x e_B, velocity v_O + w x r + d' e_B */
      double e[3], d = in[k].d, i0 = m->rho * d, i1 = i0 * d / 2.0, i2 = i0 * d * d / 3.0, we[3], vo[3];
      m3_mulv(e, C, m->anchor_dir);
      v3_cross(we, w, e);
      v3_cross(vo, w, o);
      for (int c = 0; c < 3; c++) vo[c] += vO[c] + in[k].dd * e[c]; /* velocity at x = 0 */
      /* integral over x in [0, d] of (o + x e) x (vo + x we) rho dx */
      for (int c = 0; c < 3; c++) { pB[c] += i0 * vo[c] + i1 * we[c]; S[c] += i0 * o[c] + i1 * e[c]; }
      MT += i0;
      v3_cross(t, o, vo);
      for (int c = 0; c < 3; c++) HO[c] += i0 * t[c];
      v3_cross(t, o, we);
      v3_cross(t2, e, vo);
      for (int c = 0; c < 3; c++) HO[c] += i1 * (t[c] + t2[c]);
      v3_cross(t, e, we);
      for (int c = 0; c < 3; c++) HO[c] += i2 * t[c];
    }
    for (int j = 0; j < N; j++) {
      double r[3], v[3], wa[3], Cj[9], x[3];
      m3_mulv(x, C, &pos[3 * j]);
      for (int c = 0; c < 3; c++) r[c] = o[c] + x[c];
      m3_mulv(x, C, &vel[3 * j]);
      v3_cross(v, w, r);
      for (int c = 0; c < 3; c++) v[c] += vO[c] + x[c];
      m3_mulv(x, C, &om[3 * j]);
      for (int c = 0; c < 3; c++) wa[c] = w[c] + x[c];
      m3_mul(Cj, C, &CB[9 * j]);
      MT += m->mass[j];
      bd_fb_body_momentum(m->mass[j], &m->inertia[9 * j], Cj, r, v, wa, pB, S, HO);
    }
  }
  bd_fb_momenta_in_N(T->planar, T->C_NB0, xb, S, MT, pB, HO, p, H, rG);
  if (mass) *mass = MT;
}
