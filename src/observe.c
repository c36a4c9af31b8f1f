/* What a run reports at an instant: deployed length, tip and probe positions
 * in B, energies and the Jacobi integral, root loads (bending moment, stress,
 * the axial force the deployment mechanism applies at A). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "boomdyn.h"
#include "linalg.h"

struct bd_observer {
  int nmax;
  double *pos, *vel, *om, *C;
  double *ends;          /* beams: link outer ends (bd_beam_ends) */
  const bd_model *bound; /* bd_observer_bind: the model observed, and whether */
  int plain;             /* it is undamped and without body loads */
};

bd_observer *bd_observer_alloc(int nmax) {
  bd_observer *o = calloc(1, sizeof *o);
  if (!o) return NULL;
  size_t n = (size_t)(nmax > 0 ? nmax : 1);
  o->nmax = nmax;
  o->pos = malloc(3 * n * sizeof(double));
  o->vel = malloc(3 * n * sizeof(double));
  o->om = malloc(3 * n * sizeof(double));
  o->C = malloc(9 * n * sizeof(double));
  o->ends = malloc(3 * n * sizeof(double));
  if (!o->pos || !o->vel || !o->om || !o->C || !o->ends) { bd_observer_free(o); return NULL; }
  return o;
}

static int all_zero(const double *a, int n);

void bd_observer_bind(bd_observer *o, const bd_model *m) {
  o->bound = m;
  o->plain = m->beta == 0 && all_zero(m->damp, m->nmax) && all_zero(m->force, 3 * m->nmax) &&
             all_zero(m->torque, 3 * m->nmax);
}

void bd_observer_free(bd_observer *o) {
  if (!o) return;
  free(o->pos); free(o->vel); free(o->om); free(o->C); free(o->ends);
  free(o);
}

/* Position in B of the material point s from the tip (beams): on link k
 * between particle k and the link's inner end, on the rigid segment OA, or
 * inside the base (returns 0). */
static int probe_position(const bd_model *m, const bd_instant *in, const double *pos, double s, double *p) {
  int n = in->n, dpj = m->dpj;
  double L = m->L;
  if (s > n * L + in->d + 1e-12 * L) return 0;
  double A[3];
  for (int c = 0; c < 3; c++) A[c] = in->d * m->anchor_dir[c];
  if (s > n * L) { /* on OA, rigid in B */
    for (int c = 0; c < 3; c++) p[c] = A[c] - (s - n * L) * m->anchor_dir[c];
    return 1;
  }
  int j = (int)floor(s / L); /* link j+1 */
  if (j >= n) j = n - 1;
  double f = (s - j * L) / L;
  const double *a = &pos[3 * j * dpj];
  const double *b = j + 1 < n ? &pos[3 * (j + 1) * dpj] : A;
  for (int c = 0; c < 3; c++) p[c] = a[c] + f * (b[c] - a[c]);
  return 1;
}

/* every a[0..n-1] is +0 or -0 (bits but the sign's all zero; vectorizes) */
static int all_zero(const double *a, int n) {
  uint64_t acc = 0;
  for (int i = 0; i < n; i++) {
    uint64_t b;
    memcpy(&b, &a[i], sizeof b);
    acc |= b;
  }
  return (acc << 1) == 0;
}

/* Work rate of the prescribed motion and the applied loads on the beam, and
 * the dissipation rate (docs/theory.md, Energy):
 *   dE/dt = F.v_H + M.w_B + 1/2 sum_k k_k' (q - rest)^2 + P_applied + m g.v_O - sum c u^2
 * (k_k' nonzero at the joints whose springs depend on d: the root, and joint
 * n - 1 with the smooth root)
 * F, M: the wrench B applies on the root body at its hinge H (B basis);
 * o->pos, vel, om, C must hold the chain's kinematics when loads are applied. */
static double power_terms(const bd_model *m, const bd_instant *in, const double *q, const double *u,
                          const double *F, const double *M, const bd_observer *o, int plain, double *dis,
                          int *applied) {
  const int N = in->N;
  double rOH[3], vH[3];
  for (int c = 0; c < 3; c++) {
    rOH[c] = in->d * m->anchor_dir[c] + bd_r1(m, N - 1, N)[c];
    vH[c] = in->vO[c] + in->dd * m->anchor_dir[c];
  }
  v3_addcross(vH, in->w, rOH);
  double P = v3_dot(F, vH) + v3_dot(M, in->w), Dis = 0, mtot = 0;
  *applied = 0;
  if (plain || (m->beta == 0 && all_zero(m->damp, N) && all_zero(m->force, 3 * N) && all_zero(m->torque, 3 * N))) {
    /* undamped, no body loads: the same sums without their zero terms.  Only
     * a beam's joints n and n - 1 have springs that change with d: its last
     * 2 dpj bodies (body k is joint k/dpj + 1, model.c) */
    for (int k = !m->dpj ? N : N > 2 * m->dpj ? N - 2 * m->dpj : 0; k < N; k++) {
      double kdot = bd_joint_stiffness_rate(m, in, k), dq = q[k] - m->rest[k];
      if (kdot != 0.0) P += 0.5 * kdot * dq * dq;
    }
    const double gv = v3_dot(in->g, in->vO);
    if (gv != 0) for (int k = 0; k < N; k++) mtot += m->mass[k];
    *dis = 0;
    return P + mtot * gv;
  }
  for (int k = 0; k < N; k++) {
    double kk = bd_joint_stiffness(m, in, k), kdot = bd_joint_stiffness_rate(m, in, k);
    double c = m->damp[k] + m->beta * kk, dq = q[k] - m->rest[k];
    Dis += c * u[k] * u[k];
    if (kdot != 0.0) P += 0.5 * kdot * dq * dq;
    mtot += m->mass[k];
    if (c != 0) *applied |= 1;
    const double *fk = &m->force[3 * k], *tk = &m->torque[3 * k];
    if (fk[0] == 0 && fk[1] == 0 && fk[2] == 0 && tk[0] == 0 && tk[1] == 0 && tk[2] == 0) continue;
    *applied |= 1;
    if (!o) { *applied |= 2; continue; } /* kinematics needed */
    const double *C = &o->C[9 * k], *p = &o->pos[3 * k];
    double fB[3], tB[3], v[3], w[3];
    m3_mulv(fB, C, fk);
    m3_mulv(tB, C, tk);
    for (int i = 0; i < 3; i++) { v[i] = in->vO[i] + o->vel[3 * k + i]; w[i] = in->w[i] + o->om[3 * k + i]; }
    v3_addcross(v, in->w, p);
    P += v3_dot(fB, v) + v3_dot(tB, w);
  }
  *dis = Dis;
  return P + mtot * v3_dot(in->g, in->vO);
}

int bd_power(const bd_model *m, const bd_work *ws, bd_observer *o, const bd_instant *in, const double *y,
             double *power, double *dissipation) {
  const double *q = y, *u = y + in->N;
  int applied;
  const int plain = o && o->bound == m && o->plain;
  double P = power_terms(m, in, q, u, ws->root_force, ws->root_moment, NULL, plain, dissipation, &applied);
  if (applied & 2) { /* body loads: their points' velocities */
    bd_chain_velocities(m, in, q, u, o->pos, o->vel, o->om, o->C);
    P = power_terms(m, in, q, u, ws->root_force, ws->root_moment, o, 0, dissipation, &applied);
  }
  *power = P;
  return 0;
}

/* the tip's distance from the axis through O along e, one definition for
 * beams and chains (docs/theory.md, Outputs) */
static void tip_deflection(const bd_model *m, bd_obs *ob) {
  const double *e = m->anchor_dir;
  double te = v3_dot(ob->tip, e), perp[3];
  for (int c = 0; c < 3; c++) perp[c] = ob->tip[c] - te * e[c];
  ob->tip_deflection = v3_norm(perp);
}

/* The wrench the base applies at the exit O on the beam outside it (the
 * chain and the segment OA), from the wrench F, M it applies on the chain at
 * the root hinge A (docs/theory.md 5.4): OA's material, rho per length, moves
 * rigidly with B and outward at d' along e, with acceleration
 *   a(x) = a_O + alpha x (x e) + w x (w x (x e)) + 2 w x (d' e) + d'' e,
 * so  F_O = F + int_0^d rho (a - g) dx,
 *     M_O = M + d e x F + int_0^d x e x rho (a - g) dx   (about O, B basis). */
void bd_exit_wrench(const bd_model *m, const bd_instant *in, const double F[3], const double M[3], double FO[3],
                    double MO[3]) {
  const double *e = m->anchor_dir, d = in->d, rho = m->rho;
  double a0[3], a1[3], ww[3], t[3];
  /* a(x) = a0 + x a1 - g */
  v3_cross(t, in->w, e);
  v3_cross(ww, in->w, t);
  v3_cross(a1, in->alpha, e);
  for (int c = 0; c < 3; c++) {
    a1[c] += ww[c];
    a0[c] = in->aO[c] + in->ddd * e[c] - in->g[c] + 2.0 * in->dd * t[c];
  }
  double i0 = rho * d, i1 = rho * d * d / 2.0, i2 = rho * d * d * d / 3.0, s[3], r[3];
  for (int c = 0; c < 3; c++) {
    FO[c] = F[c] + i0 * a0[c] + i1 * a1[c];
    s[c] = i1 * a0[c] + i2 * a1[c];
    r[c] = d * e[c];
  }
  v3_cross(MO, r, F);
  v3_addcross(MO, e, s);
  for (int c = 0; c < 3; c++) MO[c] += M[c];
}

/* Root loads, base reaction and (pw) the work rate from an order-n pass made
 * at (in, q, u): its root wrench F, M and its hinge cosines and sines cs. */
static void loads_of(const bd_model *m, const double *F, const double *M, const double *cs, bd_observer *o, int kin,
                     int pw, const bd_instant *in, const double *q, const double *u, bd_obs *ob) {
  const int N = in->N;
  double e[3];
  /* the loads reported: the root wrench at the hinge H, or with the smooth
   * root the wrench at the exit O, where the deployer holds the beam */
  double Fr[3], Mr[3], rOH[3];
  if (m->smooth) {
    bd_exit_wrench(m, in, F, M, Fr, Mr);
    v3_set(rOH, 0, 0, 0);
  } else {
    v3_copy(Fr, F);
    v3_copy(Mr, M);
    for (int c = 0; c < 3; c++) rOH[c] = in->d * m->anchor_dir[c] + bd_r1(m, N - 1, N)[c];
  }
  v3_copy(ob->root_force, Fr);
  v3_copy(ob->root_moment, Mr);
  ob->axial_force = v3_dot(Fr, m->anchor_dir);

  /* base reaction: the beam applies -F at that point and -M about it;
   * about O: -(M + r_OH x F), r_OH = d e + r1 of the root (B basis; 0 at O) */
  v3_cross(ob->base_moment, rOH, Fr);
  for (int c = 0; c < 3; c++) {
    ob->base_moment[c] = -(ob->base_moment[c] + Mr[c]);
    ob->base_force[c] = -Fr[c];
  }

  if (pw) { /* the power of the wrench on the chain, at its hinge */
    int applied = 0;
    double P = power_terms(m, in, q, u, F, M, kin ? o : NULL, o && o->bound == m && o->plain, &ob->dissipation,
                           &applied);
    ob->power_in = (applied & 2) ? NAN : P; /* body loads need the kinematics */
    applied &= 1;
    ob->conservative = !applied && !in->thrust; /* a thruster does work */
    ob->energy_ok = ob->conservative && v3_norm(in->w) == 0 && v3_norm(in->alpha) == 0 && v3_norm(in->aO) == 0 &&
                    v3_norm(in->vO) == 0 && in->dd == 0 && in->ddd == 0;
  }
  if (m->dpj) { /* bending: the moment normal to the beam's axis there */
    if (m->smooth) {
      v3_copy(e, m->anchor_dir); /* at the exit, the axis is e */
    } else { /* at the root hinge, the root link's axis */
      int b = (in->n - 1) * m->dpj; /* the root link (after the spatial intermediate) */
      double C[9], R[9], T[9];
      m3_identity(C);
      if (m->planar_kin && !m->force_general && b == N - 1) { /* I C0 R is R to the bit (planar_kin) */
        m3_rot_cs(C, &m->axis[3 * b], cs[2 * b], cs[2 * b + 1]);
      } else {
        for (int k = N - 1; k >= b; k--) { /* the pass's rotations: no trigonometry */
          m3_rot_cs(R, &m->axis[3 * k], cs[2 * k], cs[2 * k + 1]);
          m3_mul(T, C, &m->C0[9 * k]);
          m3_mul(C, T, R);
        }
      }
      m3_mulv(e, C, &m->r2[3 * b]); /* the link's mass centre to its inner hinge */
      for (int c = 0; c < 3; c++) e[c] = -e[c];
      double en = v3_norm(e);
      for (int c = 0; c < 3; c++) e[c] /= en;
    }
    double Mt = v3_dot(Mr, e), Mb[3];
    for (int c = 0; c < 3; c++) Mb[c] = Mr[c] - Mt * e[c];
    ob->root_moment_bending = v3_norm(Mb);
    ob->root_stress = m->I_section > 0 ? ob->root_moment_bending * m->c_section / m->I_section : NAN;
  } else {
    ob->root_moment_bending = v3_norm(M);
    ob->root_stress = NAN;
  }
}

/* Root loads, base reaction and the work rate, from one order-n pass. */
static int loads(const bd_model *m, bd_work *ws, bd_observer *o, int kin, const bd_instant *in, const double *q,
                 const double *u, bd_obs *ob) {
  if (bd_ordern_accel(m, ws, in, q, u, NULL, NULL)) return -1; /* its root wrench */
  loads_of(m, ws->root_force, ws->root_moment, ws->cs, o, kin, 1, in, q, u, ob);
  return 0;
}

/* what every observation starts with: the instant's time, chain and length */
static void obs_head(const bd_model *m, const bd_instant *in, bd_obs *ob) {
  memset(ob, 0, sizeof *ob);
  ob->t = in->t;
  ob->n = in->n;
  ob->N = in->N;
  ob->d = in->d;
  ob->length = m->dpj ? in->n * m->L + in->d : 0;
  ob->length_rate = m->dpj ? in->dd : 0;
  ob->length_accel = m->dpj ? in->ddd : 0;
}

static void observe_loads_of(const bd_model *m, const double *F, const double *M, const double *cs, bd_observer *o,
                             int pw, int tip, const bd_instant *in, const double *y, bd_obs *ob) {
  const int N = in->N;
  const double *q = y, *u = y + N;
  obs_head(m, in, ob);
  ob->jacobi = ob->total = ob->kinetic = ob->spring = ob->gravity = NAN;
  if (!pw) ob->power_in = ob->dissipation = NAN;
  loads_of(m, F, M, cs, o, 0, pw, in, q, u, ob);
  if (!tip) { /* the loads alone */
    v3_set(ob->tip, NAN, NAN, NAN);
    ob->tip_deflection = NAN;
    return;
  }
  if (m->planar && !m->force_general) { /* tip from the pass's cos q, sin q: no trigonometry */
    double c = 1, sn = 0, p[3] = {in->d * m->anchor_dir[0], in->d * m->anchor_dir[1], in->d * m->anchor_dir[2]};
    for (int k = N - 1; k >= 0; k--) {
      const double *r1 = bd_r1(m, k, N), *r2 = &m->r2[3 * k];
      p[0] += c * r1[0] - sn * r1[1];
      p[1] += sn * r1[0] + c * r1[1];
      double ck = cs[2 * k], sk = cs[2 * k + 1], c2 = c * ck - sn * sk;
      sn = sn * ck + c * sk;
      c = c2;
      p[0] -= c * r2[0] - sn * r2[1];
      p[1] -= sn * r2[0] + c * r2[1];
      p[2] -= r2[2];
    }
    if (m->dpj) { /* the tip is link 1's outer end: its mass centre + C (L b1 + r2) */
      const double *r2 = &m->r2[0];
      p[0] += c * (m->L + r2[0]) - sn * r2[1];
      p[1] += sn * (m->L + r2[0]) + c * r2[1];
    }
    v3_copy(ob->tip, p);
  } else if (m->dpj) {
    bd_beam_ends(m, in, q, NULL, o->ends, NULL);
    v3_copy(ob->tip, &o->ends[0]);
  } else {
    bd_chain_positions(m, in, q, o->pos, NULL, NULL);
    v3_copy(ob->tip, &o->pos[0]);
  }
  tip_deflection(m, ob);
}

int bd_observe_loads_of(const bd_model *m, const double *F, const double *M, const double *cs, bd_observer *o,
                        const bd_instant *in, const double *y, bd_obs *ob) {
  observe_loads_of(m, F, M, cs, o, 0, 1, in, y, ob);
  return 0;
}

int bd_observe_root_loads_of(const bd_model *m, const double *F, const double *M, const double *cs, bd_observer *o,
                             const bd_instant *in, const double *y, bd_obs *ob) {
  observe_loads_of(m, F, M, cs, o, 0, 0, in, y, ob);
  return 0;
}

int bd_observe_loads(const bd_model *m, bd_work *ws, bd_observer *o, const bd_instant *in, const double *y,
                     bd_obs *ob) {
  if (bd_ordern_accel(m, ws, in, y, y + in->N, NULL, NULL)) return -1; /* its root wrench */
  observe_loads_of(m, ws->root_force, ws->root_moment, ws->cs, o, 1, 1, in, y, ob);
  return 0;
}

int bd_observe(const bd_model *m, bd_work *ws, bd_observer *o, const bd_instant *in, const double *y,
               bd_obs *ob) {
  const int N = in->N;
  const double *q = y, *u = y + N;
  obs_head(m, in, ob);
  /* beams: tip and probes on the link ends (the particles of the lumped
   * model; the mass centres are mid-link with beam.mass_model distributed) */
  bd_chain_velocities_ends(m, in, q, u, o->pos, o->vel, o->om, o->C, m->dpj ? o->ends : NULL);
  v3_copy(ob->tip, m->dpj ? &o->ends[0] : &o->pos[0]);
  for (int i = 0; i < m->run.nprobe && i < BD_MAXPROBE; i++)
    ob->probe_out[i] = m->dpj ? probe_position(m, in, o->ends, m->run.probe[i], ob->probe[i]) : 0;

  /* energies in N: v = v_O + w_B x p + v_rel, omega = w_B + omega_rel (B basis) */
  double T = 0, Vs = 0, Vg = 0, H[3] = {0, 0, 0};
  for (int k = 0; k < N; k++) {
    const double *p = &o->pos[3 * k], *C = &o->C[9 * k], *I = &m->inertia[9 * k];
    double v[3], w[3], J[9], Jw[3], tmp[9];
    for (int c = 0; c < 3; c++) { v[c] = in->vO[c] + o->vel[3 * k + c]; w[c] = in->w[c] + o->om[3 * k + c]; }
    v3_addcross(v, in->w, p);
    double Ct[9] = {C[0], C[3], C[6], C[1], C[4], C[7], C[2], C[5], C[8]};
    m3_mul(tmp, C, I);
    m3_mul(J, tmp, Ct);
    m3_mulv(Jw, J, w);
    const double mk = m->mass[k];
    T += 0.5 * mk * v3_dot(v, v) + 0.5 * v3_dot(w, Jw);
    Vg -= mk * v3_dot(in->g, p);
    double pv[3];
    v3_cross(pv, p, v);
    for (int c = 0; c < 3; c++) H[c] += mk * pv[c] + Jw[c];
    double dq = q[k] - m->rest[k], kk = bd_joint_stiffness(m, in, k);
    Vs += 0.5 * kk * dq * dq;
  }
  ob->kinetic = T;
  ob->spring = Vs;
  ob->gravity = Vg;
  ob->total = T + Vs + Vg;
  /* Jacobi integral h = T - w_B . H_O + V: conserved while B spins steadily
   * about a fixed O, the chain has fixed length, and gravity is steady in B */
  double wn = v3_norm(in->w), gn = v3_norm(in->g), wg[3];
  v3_cross(wg, in->w, in->g);
  ob->jacobi_ok = v3_norm(in->alpha) == 0 && v3_norm(in->aO) == 0 && v3_norm(in->vO) == 0 &&
                  in->dd == 0 && in->ddd == 0 && (gn == 0 || wn == 0 || v3_norm(wg) <= 1e-12 * wn * gn);
  ob->jacobi = ob->total - v3_dot(in->w, H);

  tip_deflection(m, ob);
  return loads(m, ws, o, 1, in, q, u, ob);
}

double bd_joint_moment(const bd_model *m, const bd_instant *in, const double *y, int j, double comp[2]) {
  const int dpj = m->dpj, k = (j - 1) * dpj;
  double mo = 0, ma[2] = {0, 0}; /* by hinge: [0] about b2 (out of plane), [1] about b3 (in plane) */
  for (int a = 0; a < dpj; a++) {
    double t = bd_hinge_torque(m, in, k + a, y[k + a], y[in->N + k + a]);
    mo = dpj == 1 ? -t : mo + t * t;
    ma[a] = -t;
  }
  if (comp) { comp[0] = ma[1]; comp[1] = ma[0]; }
  return dpj == 1 ? mo : sqrt(mo);
}
