/* The link events of a deploying beam (sim.h; docs/theory.md 5, 6): a link
 * comes out (extrusion; the smooth root's born joint) or goes in
 * (retraction, with the Eqs. 22-25 remap through KLU). */
#include "freebase.h"
#include "sim.h"

/* The smooth root (docs/theory.md 5.4): the joint born at the exit takes the
 * moment the exit held the beam with, at its (stiff) birth stiffness: its
 * angle q = -M_O . lambda / k, and joint n's angle gives it back, so every
 * link but the new one keeps its direction (the old links move by L q, at
 * most eps L^2 |M_O| / EI: the born compliance is eps L / EI).  in, F, M:
 * the instant and the root wrench of a pass before the event (Nb bodies);
 * ynew the state after it (Nn bodies, bd_extrude_state's). */
void bd_birth_angles(const bd_model *m, const bd_instant *in, const double F[3], const double M[3], int Nb, int Nn,
                     double *ynew) {
  double k = bd_beam_joint_stiffness_d(m, Nn / m->dpj, 0.0, 0, NULL);
  if (!(k > 0)) return; /* a tether: the paper's q = 0 */
  double FO[3], MO[3];
  bd_exit_wrench(m, in, F, M, FO, MO);
  for (int a = 0; a < m->dpj; a++) { /* the new root hinges, axes in B at zero angles */
    int kn = Nn - 1 - a, ko = Nb - 1 - a;
    double qb = -v3_dot(MO, &m->axis[3 * kn]) / k;
    ynew[kn] = qb;
    ynew[ko] -= qb;
  }
}

/* s->y holds the state before the event (nb links, Nb bodies), s->ynew the state after it. */
static void birth(sim *s, double t, int nb, int Nb) {
  bd_instant in;
  s->n = nb; /* the instant and pass of the chain before the event */
  s->N = Nb;
  int rc = bd_sim_instant(s, t, s->y, +1, &in, s->tmp, NULL);
  s->n = nb + 1;
  s->N = s->n * s->m->dpj;
  if (!rc) bd_birth_angles(s->m, &in, s->ws->root_force, s->ws->root_moment, Nb, s->N, s->ynew); /* no pass: q = 0 */
}

/* A free base (docs/theory.md 13.6): the system's momenta before an event
 * (the state s->y, s->xb on the given side of t), and after it B's
 * velocities that give them back: the deployer's impulse reacts on B. */
void bd_sim_momentum_keep(sim *s, double t, int side) {
  if (!s->m->nbase) return;
  bd_instant in;
  double rG[3];
  kin_instant(s, t, s->n, s->lx, side, &in);
  bd_freebase_momentum(s->m, &in, s->y, s->y + s->N, s->xb, s->fbwork, s->fbp, s->fbH, rG, NULL);
}

void bd_sim_momentum_restore(sim *s, double t, int side, int stop) {
  if (!s->m->nbase) return;
  bd_instant in;
  double dv = 0, dw = 0;
  kin_instant(s, t, s->n, s->lx, side, &in);
  if (s->m->nbase == 13) bd_fb_quat_unit(s->xb); /* renormalized where the solver restarts anyway */
  if (bd_freebase_conserve(s->m, &in, s->y, s->y + s->N, s->xb, s->fbwork, s->fbp, s->fbH, &dv, &dw) == 0) {
    s->fb_dv[stop] = fmax(s->fb_dv[stop], dv);
    s->fb_dw[stop] = fmax(s->fb_dw[stop], dw);
  }
  put_lx(s);
}

/* Extrusion at t: a link comes out (n -> n + 1, new root link at q = u = 0). */
void bd_sim_extrude(sim *s, bd_output *out, double t) {
  int nb = s->n, Nb = s->N;
  double l = cur_length(s, t), E0 = 0, E1 = 0;
  int ok = !bd_sim_energy(s, t, +1, &E0);
  bd_sim_momentum_keep(s, t, +1);
  s->n++;
  s->N = s->n * s->m->dpj;
  bd_extrude_state(Nb, s->y, s->N, s->ynew);
  if (s->m->smooth) birth(s, t, nb, Nb);
  memcpy(s->y, s->ynew, 2 * (size_t)s->N * sizeof(double));
  put_lx(s);
  bd_sim_momentum_restore(s, t, +1, 0);
  ok = ok && !bd_sim_energy(s, t, +1, &E1);
  s->J += ok ? E1 - E0 : 0.0;
  s->st.extrusions++;
  bd_output_event(out, t, "extrusion", nb, s->n, l, NAN, NAN, ok ? E1 - E0 : NAN);
  if (s->o->on_event) s->o->on_event(s->o->ctx, t, +1, nb, s->n, NAN, NAN);
}

/* Retraction at t: a link goes in (n -> n - 1, the remap of Eqs. 22-25).
 * 0, or -1 with the reason in res (the remap cannot match). */
int bd_sim_retract(sim *s, bd_output *out, bd_run_result *res, double t) {
  const bd_model *m = s->m;
  const bd_run_opts *o = s->o;
  int nb = s->n;
  double l = cur_length(s, t), E0 = 0, E1 = 0;
  if (nb <= 1) { /* feedback: a law that pulls the last link in */
    snprintf(res->reason, sizeof res->reason, "t = %.9g s, length %.6g m: the last link would go in (the law "
             "retracts below one link; deployment.min_length is %.6g m)", t, l, m->dep.min_length);
    return -1;
  }
  bd_instant in_old, in_new;
  kin_instant(s, t, nb, s->lx, +1, &in_old);
  kin_instant(s, t, nb - 1, s->lx, +1, &in_new); /* the chain after: d = l - (n - 1) L = L */
  double rp, rv;
  char msg[256];
  int eok = !bd_sim_energy(s, t, +1, &E0);
  bd_sim_momentum_keep(s, t, +1);
  if (bd_remap_retract(m, s->rm, &in_old, &in_new, s->y, s->ynew, &rp, &rv, msg, sizeof msg)) {
    snprintf(res->reason, sizeof res->reason, "t = %.9g s, length %.6g m, retraction n = %d -> %d: %s", t, l, nb,
             nb - 1, msg);
    bd_output_event(out, t, "retraction_failed", nb, nb, l, NAN, NAN, NAN);
    return -1;
  }
  s->n--;
  s->N = s->n * m->dpj;
  memcpy(s->y, s->ynew, 2 * (size_t)s->N * sizeof(double));
  put_lx(s);
  bd_sim_momentum_restore(s, t, +1, 0);
  eok = eok && !bd_sim_energy(s, t, +1, &E1);
  s->J += eok ? E1 - E0 : 0.0;
  s->st.retractions++;
  if (!(rp <= res->max_remap_pos)) res->max_remap_pos = rp;
  if (!(rv <= res->max_remap_vel)) res->max_remap_vel = rv;
  bd_output_event(out, t, "retraction", nb, s->n, l, rp, rv, eok ? E1 - E0 : NAN);
  if (o->on_event) o->on_event(o->ctx, t, -1, nb, s->n, rp, rv);
  return 0;
}
