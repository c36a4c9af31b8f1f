/* Positions and orientations of the chain in the base frame B (outputs,
 * remap, tests).  O(N), no allocation. */
#include "boomdyn.h"
#include "linalg.h"

void bd_chain_positions(const bd_model *m, const bd_instant *in, const double *q, double *pos,
                        double *hinge, double *C_Bk) {
  double Ci[9], Ck[9], R[9], Cik[9], pi[3], h[3], t[3];
  m3_identity(Ci); /* C_B,i for the root's inboard body, B itself */
  for (int j = 0; j < 3; j++) pi[j] = in->d * m->anchor_dir[j]; /* A */
  for (int k = in->N - 1; k >= 0; k--) {
    /* hinge k = i* + C_Bi r1 (root: A + r1, r1 in B) */
    m3_mulv(t, Ci, bd_r1(m, k, in->N));
    for (int j = 0; j < 3; j++) h[j] = pi[j] + t[j];
    m3_rot(R, &m->axis[3 * k], q[k]);
    m3_mul(Cik, &m->C0[9 * k], R);
    m3_mul(Ck, Ci, Cik);
    /* k* = hinge k - C_Bk r2 */
    m3_mulv(t, Ck, &m->r2[3 * k]);
    for (int j = 0; j < 3; j++) pi[j] = h[j] - t[j];
    if (hinge) v3_copy(&hinge[3 * k], h);
    if (pos) v3_copy(&pos[3 * k], pi);
    if (C_Bk) for (int j = 0; j < 9; j++) C_Bk[9 * k + j] = Ck[j];
    for (int j = 0; j < 9; j++) Ci[j] = Ck[j];
  }
}

/* Body k of a root -> tip pass, from its orientation Ck, hinge point h and
 * velocity vh and angular velocity wi: its mass centre pi, vi (k* = hinge -
 * C_Bk r2, v(k*) = v(hinge) + w x (k* - hinge)), the outer end of a link
 * body (L along its b1) and the outputs asked for. */
static inline void body_out(const bd_model *m, int k, int tip, const double *Ck, const double *h,
                            const double *vh, const double *wi, double *pi, double *vi, double *pos, double *vel,
                            double *omega, double *C_Bk, double *ends, double *vends, double *C_tip) {
  double t[3];
  if (ends && (!tip || k == 0) && (m->dpj == 1 || k % 2 == 0)) {
    double e[3] = {m->L * Ck[0], m->L * Ck[3], m->L * Ck[6]};
    for (int j = 0; j < 3; j++) ends[3 * k + j] = h[j] + e[j];
    if (vends) {
      double ve[3];
      v3_copy(ve, vh);
      v3_addcross(ve, wi, e);
      v3_copy(&vends[3 * k], ve);
    }
  }
  m3_mulv(t, Ck, &m->r2[3 * k]);
  for (int j = 0; j < 3; j++) { pi[j] = h[j] - t[j]; vi[j] = vh[j]; }
  v3_subcross(vi, wi, t);
  if (pos) v3_copy(&pos[3 * k], pi);
  if (vel) v3_copy(&vel[3 * k], vi);
  if (omega) v3_copy(&omega[3 * k], wi);
  if (C_Bk) for (int j = 0; j < 9; j++) C_Bk[9 * k + j] = Ck[j];
  if (C_tip && k == 0) for (int j = 0; j < 9; j++) C_tip[j] = Ck[j];
}

/* chain_pass for m->planar_kin: every C_ik a rotation about b3 with C0 = I
 * exactly, so every C_Bk is [[a, b, 0], [c, d, 0], [0, 0, e]] and C_Bk
 * lambda_k = (0, 0, e).  The same operations as the general pass on the
 * entries that are not zero, so the same bits (+0 and the "+ 0.0" below are
 * the general products' zero terms; e is the product of the c + (1 - c) of
 * Rodrigues' formula, not 1), in a quarter of the multiplications.  tip: the
 * ends of link 1 alone. */
static void chain_pass_planar(const bd_model *m, const bd_instant *in, const double *q, const double *u,
                              double *pos, double *vel, double *omega, double *C_Bk, double *ends, double *vends,
                              double *C_tip, int tip) {
  double Ci[9], Ck[9], pi[3], vi[3], wi[3] = {0, 0, 0}, t[3], h[3], vh[3];
  m3_identity(Ci);
  m3_identity(Ck); /* its zeros stay */
  for (int j = 0; j < 3; j++) {
    pi[j] = in->d * m->anchor_dir[j];
    vi[j] = in->dd * m->anchor_dir[j];
  }
  int root = 1;
  for (int k = in->N - 1; k >= 0; k--) {
    m3_mulv(t, Ci, bd_r1(m, k, in->N));
    for (int j = 0; j < 3; j++) h[j] = pi[j] + t[j];
    v3_copy(vh, vi);
    if (!root) v3_addcross(vh, wi, t);
    root = 0;
    /* m3_rot_cs about (0, 0, 1): R = [[c, -s, 0], [s, c, 0], [0, 0, c + (1 - c)]] */
    const double c = cos(q[k]), s = sin(q[k]);
    const double R0 = c + 0.0, R1 = 0.0 - s, R3 = 0.0 + s, R8 = c + (1.0 - c);
    Ck[0] = (Ci[0] * R0 + Ci[1] * R3) + 0.0; /* C_Bk = C_Bi R */
    Ck[1] = (Ci[0] * R1 + Ci[1] * R0) + 0.0;
    Ck[3] = (Ci[3] * R0 + Ci[4] * R3) + 0.0;
    Ck[4] = (Ci[3] * R1 + Ci[4] * R0) + 0.0;
    Ck[8] = Ci[8] * R8;
    if (u) wi[2] += u[k] * Ck[8]; /* wi[0], wi[1] stay +0 */
    body_out(m, k, tip, Ck, h, vh, wi, pi, vi, pos, vel, omega, C_Bk, ends, vends, C_tip);
    Ci[0] = Ck[0]; Ci[1] = Ck[1]; Ci[3] = Ck[3]; Ci[4] = Ck[4]; Ci[8] = Ck[8];
  }
}

/* One root -> tip pass: mass centres (pos, vel, omega, C_Bk) and, for beams,
 * the outer end of each link (ends, vends at the link bodies' indices; tip:
 * link 1's alone, at ends[0], vends[0]). u may be NULL when no velocity is
 * asked for. */
static void chain_pass(const bd_model *m, const bd_instant *in, const double *q, const double *u,
                       double *pos, double *vel, double *omega, double *C_Bk, double *ends, double *vends,
                       double *C_tip, int tip) {
  if (m->planar_kin && !m->force_general) {
    chain_pass_planar(m, in, q, u, pos, vel, omega, C_Bk, ends, vends, C_tip, tip);
    return;
  }
  double Ci[9], Ck[9], R[9], Cik[9], pi[3], vi[3], wi[3] = {0, 0, 0}, t[3], h[3], vh[3];
  m3_identity(Ci);
  for (int j = 0; j < 3; j++) {
    pi[j] = in->d * m->anchor_dir[j]; /* A, moving along e at d' */
    vi[j] = in->dd * m->anchor_dir[j];
  }
  int root = 1;
  for (int k = in->N - 1; k >= 0; k--) {
    /* hinge point k, fixed in the inboard body (root: fixed in B, offset from A) */
    m3_mulv(t, Ci, bd_r1(m, k, in->N));
    for (int j = 0; j < 3; j++) h[j] = pi[j] + t[j];
    v3_copy(vh, vi);
    if (!root) v3_addcross(vh, wi, t);
    root = 0;
    m3_rot(R, &m->axis[3 * k], q[k]);
    m3_mul(Cik, &m->C0[9 * k], R);
    m3_mul(Ck, Ci, Cik);
    double ax[3];
    m3_mulv(ax, Ck, &m->axis[3 * k]);
    if (u) for (int j = 0; j < 3; j++) wi[j] += u[k] * ax[j]; /* angular velocity of k relative to B */
    body_out(m, k, tip, Ck, h, vh, wi, pi, vi, pos, vel, omega, C_Bk, ends, vends, C_tip);
    for (int j = 0; j < 9; j++) Ci[j] = Ck[j];
  }
}

void bd_chain_velocities(const bd_model *m, const bd_instant *in, const double *q, const double *u,
                         double *pos, double *vel, double *omega, double *C_Bk) {
  chain_pass(m, in, q, u, pos, vel, omega, C_Bk, NULL, NULL, NULL, 0);
}

void bd_chain_velocities_ends(const bd_model *m, const bd_instant *in, const double *q, const double *u,
                              double *pos, double *vel, double *omega, double *C_Bk, double *ends) {
  chain_pass(m, in, q, u, pos, vel, omega, C_Bk, ends, NULL, NULL, 0);
}

void bd_beam_ends(const bd_model *m, const bd_instant *in, const double *q, const double *u, double *ends,
                  double *vends) {
  chain_pass(m, in, q, u, NULL, NULL, NULL, NULL, ends, u ? vends : NULL, NULL, 0);
}

void bd_beam_tip(const bd_model *m, const bd_instant *in, const double *q, const double *u, double tip[3],
                 double vtip[3], double C_B1[9]) {
  chain_pass(m, in, q, u, NULL, NULL, NULL, NULL, tip, vtip, C_B1, 1);
}
