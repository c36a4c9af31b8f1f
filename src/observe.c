/* What a run reports at an instant: deployed length, tip and probe positions
 * in B, energies and the Jacobi integral, root loads (bending moment, stress,
 * the axial force the deployment mechanism applies at A). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "boomdyn.h"
#include "linalg.h"

struct bd_observer {
  int nmax;
  double *pos, *vel, *om, *C, *ud;
  double *ends;          /* beams: link outer ends (bd_beam_ends) */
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
  o->ud = malloc(n * sizeof(double));
  o->ends = malloc(3 * n * sizeof(double));
  if (!o->pos || !o->vel || !o->om || !o->C || !o->ud || !o->ends) { bd_observer_free(o); return NULL; }
  return o;
}

void bd_observer_free(bd_observer *o) {
  if (!o) return;
  free(o->pos); free(o->vel); free(o->om); free(o->C); free(o->ud); free(o->ends);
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

int bd_observe(const bd_model *m, bd_work *ws, bd_observer *o, const bd_instant *in, const double *y,
               bd_obs *ob) {
  const int N = in->N;
  const double *q = y, *u = y + N;
  memset(ob, 0, sizeof *ob);
  ob->t = in->t;
  ob->n = in->n;
  ob->N = N;
  ob->d = in->d;
  ob->length = m->dpj ? in->n * m->L + in->d : 0;
  bd_chain_velocities(m, in, q, u, o->pos, o->vel, o->om, o->C);
  /* beams: tip and probes on the link ends (the particles of the lumped
   * model; the mass centres are mid-link with beam.mass_model distributed) */
  if (m->dpj) bd_beam_ends(m, in, q, NULL, o->ends, NULL);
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
    double dq = q[k] - m->rest[k], kk = (m->dpj && m->joint[k] == in->n) ? in->kroot : m->stiff[k];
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

  /* root loads from the order-n pass */
  if (bd_ordern_accel(m, ws, in, q, u, NULL, o->ud)) return -1;
  double e[3];
  v3_copy(ob->root_force, ws->root_force);
  v3_copy(ob->root_moment, ws->root_moment);
  ob->axial_force = v3_dot(ws->root_force, m->anchor_dir);
  if (m->dpj) { /* bending: the moment normal to the root link's axis */
    int b = (in->n - 1) * m->dpj;
    const double *p = &o->pos[3 * b];
    double A[3];
    for (int c = 0; c < 3; c++) A[c] = in->d * m->anchor_dir[c];
    for (int c = 0; c < 3; c++) e[c] = p[c] - A[c];
    double en = v3_norm(e);
    for (int c = 0; c < 3; c++) e[c] /= en;
    double Mt = v3_dot(ws->root_moment, e), Mb[3];
    for (int c = 0; c < 3; c++) Mb[c] = ws->root_moment[c] - Mt * e[c];
    ob->root_moment_bending = v3_norm(Mb);
    ob->root_stress = m->I_section > 0 ? ob->root_moment_bending * m->c_section / m->I_section : NAN;
  } else {
    ob->root_moment_bending = v3_norm(ws->root_moment);
    ob->root_stress = NAN;
  }
  return 0;
}
