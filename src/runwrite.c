/* The run's writer (sim.h): one output row at its exact time (history.csv,
 * the snapshots, the frequencies and ParaView frames through output.c), a
 * checkpoint, the progress line. */
#include "sim.h"

/* A free base's columns of the row (docs/theory.md 13.5) and the run's
 * momentum drifts: from the first row, relative to max(|H0|, |H of B|). */
static void free_base_row(sim *s, bd_run_result *r, const bd_instant *in, const double *y, bd_obs *ob) {
  bd_freebase_observe(s->m, in, y, y + xb_off(s), s->fbwork, ob);
  if (s->nrows == 0 && !s->o->prior) {
    memcpy(r->fb_H0, ob->angmom, sizeof r->fb_H0);
    memcpy(r->fb_p0, ob->momentum, sizeof r->fb_p0);
    r->fb_rpm0 = ob->spin_rpm;
    r->fb_hscale = v3_norm(ob->angmom);
    r->fb_pscale = v3_norm(ob->momentum);
    r->fb_hdrift = r->fb_pdrift = 0;
    s->fb_dh = s->fb_dpm = 0;
  }
  r->fb_hscale = fmax(r->fb_hscale, ob->h_scale);
  r->fb_pscale = fmax(r->fb_pscale, ob->p_scale);
  for (int c = 0; c < 3; c++) { /* the largest deviations so far, then over the scales so far */
    s->fb_dh = fmax(s->fb_dh, fabs(ob->angmom[c] - r->fb_H0[c]));
    s->fb_dpm = fmax(s->fb_dpm, fabs(ob->momentum[c] - r->fb_p0[c]));
  }
  r->fb_dh = s->fb_dh;
  r->fb_dpm = s->fb_dpm;
  r->fb_hdrift = r->fb_hscale > 0 ? s->fb_dh / r->fb_hscale : s->fb_dh;
  r->fb_pdrift = r->fb_pscale > 0 ? s->fb_dpm / r->fb_pscale : s->fb_dpm;
  r->fb_rpm1 = ob->spin_rpm;
  r->fb_event_dv = s->fb_dv[0];
  r->fb_event_dw = s->fb_dw[0];
  r->fb_stop_dv = s->fb_dv[1];
  r->fb_stop_dw = s->fb_dw[1];
  r->fb_angle1 = s->m->nbase == 6 ? ob->base_att[0] : 2.0 * acos(fmin(1.0, fabs(ob->base_att[0])));
}

/* An output row at t: the state given, or interpolated in the current step. */
int bd_sim_output_row(sim *s, bd_output *out, bd_run_result *r, double t, const double *y_or_null) {
  const double *y = y_or_null;
  if (!y) {
    if (bd_sim_ode_dky(s, t, 0, s->vtmp) != CV_SUCCESS) return -1;
    y = N_VGetArrayPointer(s->vtmp);
  }
  bd_instant in;
  bd_obs ob;
  bd_control_out co;
  if (!s->modal && bd_sim_instant(s, t, y, +1, &in, NULL, &co)) return -1;
  if (s->modal ? bd_sim_modal_observe(s, t, y, &ob) : bd_observe(s->m, s->ws, s->ob, &in, y, &ob)) return -1;
  double W, D, I;
  bd_sim_quad_at(s, t, !y_or_null, &W, &D, &I);
  ob.work_in = W;
  ob.dissipated = D;
  ob.energy_jumps = s->J;
  if (!s->modal) {
    memcpy(ob.thrust, co.thrust, sizeof ob.thrust);
    ob.thrust_norm = v3_norm(co.thrust);
  }
  ob.impulse = I;
  if (s->m->dpj && !s->modal) {
    if (!(ob.length >= r->min_length)) r->min_length = ob.length;
    if (!(ob.length <= r->max_length)) r->max_length = ob.length;
  }
  if (s->modal) ob.work_in = ob.dissipated = ob.energy_jumps = NAN; /* the modal model: no energy balance */
  if (s->m->nbase) free_base_row(s, r, &in, y, &ob);
  if (s->m->nbase && s->m->controlled) { /* the controller's loads on B and their work (docs/theory.md 13.10) */
    memcpy(ob.cmd_torque, co.base_torque, sizeof ob.cmd_torque);
    memcpy(ob.cmd_force, co.base_force, sizeof ob.cmd_force);
    ob.base_work = bd_sim_base_work_at(s, t, !y_or_null);
  }
  if (!s->nrows++ && !s->o->prior) s->E0 = r->E0 = ob.total; /* the balance counts from the first row */
  bd_sim_invariants(s, &ob);
  int skip = s->skip_row; /* a continued run's first row: the earlier run's last, on disk */
  s->skip_row = 0;
  if (!skip) bd_output_row(out, s->m, &ob);
  if (s->m->dpj && !s->modal && s->isnap < s->nsnap && t >= s->tsnap0 + s->isnap * s->dtsnap - 1e-9 * s->dtsnap) {
    if (!skip) bd_output_shape(out, s->m, &in, y, "snapshot");
    s->isnap++;
  }
  if (out->frq && !s->modal && !skip && bd_output_frequencies(out, s->m, &in, s->ferr, sizeof s->ferr)) return -2;
  if (out->pvd && !s->modal && !skip && t >= s->tvtk - 1e-9 * fmax(s->dtvtk, s->m->run.output_interval)) { /* modal: no chain */
    if (bd_output_vtk(out, s->m, &in, y, s->ferr, sizeof s->ferr)) return -2;
    s->kvtk++;
    s->tvtk = s->dtvtk > 0 ? s->tsnap0 + s->kvtk * s->dtvtk : t;
  }
  r->E1 = ob.total;
  r->work_in = W;
  r->dissipated = D;
  r->energy_jumps = s->J;
  r->length_final = ob.length;
  bd_sim_references(s, r, &ob);
  r->t_last_row = t;
  r->n_last_row = s->n;
  r->N_last_row = s->N;
  r->l_last_row = ob.length;
  r->ld_last_row = ob.length_rate;
  r->impulse = I;
  if (s->o->y_last) memcpy(s->o->y_last, y, 2 * (size_t)s->N * sizeof(double));
  if (s->m->nbase) memcpy(r->xb_last_row, y + xb_off(s), (size_t)s->m->nbase * sizeof(double));
  if (s->o->on_row) s->o->on_row(s->o->ctx, &ob, y);
  s->t_row = t;
  return 0;
}

/* A checkpoint after the row at s->t_row (bd_run_opts.checkpoint_interval):
 * the files so far under their final names, summary.json "running", then the
 * caller's restart file.  0, or -1 (a failed write, in out's werr). */
int bd_sim_checkpoint(sim *s, bd_output *out, bd_run_result *res, double wall0) {
  bd_run_stats keep = s->st;
  bd_sim_collect_stats(s); /* the counts so far (collect_stats adds the current solver's) */
  res->st = s->st;
  s->st = keep;
  bd_sim_whole_run(s, res);
  res->status = 0;
  res->t_reached = res->t_last_row;
  res->n_final = res->n_last_row;
  res->wall = now() - wall0;
  bd_sim_result_maxima(s, res);
  char err[1200];
  if (bd_output_checkpoint(out, s->m, res, err, sizeof err)) return -1;
  if (s->o->on_checkpoint) (void)s->o->on_checkpoint(s->o->ctx, res, s->o->y_last, 0, err, sizeof err);
  return 0;
}

/* why an output row failed: -1 a singular mass matrix, -2 a file not written */
void bd_sim_row_failed(sim *s, bd_run_result *r, double t, int orc) {
  if (orc == -2) snprintf(r->reason, sizeof r->reason, "t = %.9g s: %.900s", t, s->ferr);
  else snprintf(r->reason, sizeof r->reason, "t = %.9g s: singular mass matrix", t);
}

void bd_sim_progress(const sim *s, double t, double t0, double t1, double wall0, int force) {
  if (!s->o->progress) return;
  double l = cur_length(s, t);
  long cur = bd_sim_ode_nsteps(s); /* steps of the solver since its last rebuild */
  double el = now() - wall0, frac = (t - t0) / (t1 - t0 > 0 ? t1 - t0 : 1);
  double left = frac > 0 ? el * (1 - frac) / frac : 0;
  fprintf(stderr, "\r  t %9.2f / %.2f s  length %8.3f m  n %4d  events %4d  steps %8ld  left %6.1f s%s",
          t, t1, s->m->dpj ? l : 0.0, s->n, s->st.extrusions + s->st.retractions, s->st.steps + cur, left,
          force ? "\n" : "");
  fflush(stderr);
}
