/* The CVODE driver (docs/theory.md, "Deployment" and "Integration"): the
 * order-n routine is the right-hand side; link extrusion and retraction are
 * root-finding events on d(t), each followed by a rebuild of the solver for
 * the new state size (SUNDIALS 6 cannot resize); the prescribed motion's
 * corners (rate-law ends, table knots, spin-up ends) are stop times followed
 * by a re-init.  CVODE runs in one-step mode: after every internal step the
 * run observes the state (maxima over every step, refined between steps by the
 * interpolant), output rows are interpolated at their exact times, and the
 * work done on the beam and the energy dissipated are integrated with the
 * state as two extra components (energy balance; CVODE has no quadratures,
 * and these have no error control of their own: they follow the state's steps). */
#include "sim.h"
#include "vtk.h"

/* Why a step or an observation failed at t: the controller's reason, or what
 * (a singular mass matrix) the caller names. */
static void fail_at(sim *s, bd_run_result *res, double t, const char *what) {
  if (s->ctlfail && s->ctlfail_t == t) snprintf(res->reason, sizeof res->reason, "t = %.9g s: %.900s", t, s->ctlerr);
  else if (s->ctlfail)
    snprintf(res->reason, sizeof res->reason, "t = %.9g s: the controller fails just ahead, at t = %.9g s: %.850s", t,
             s->ctlfail_t, s->ctlerr);
  else snprintf(res->reason, sizeof res->reason, "t = %.9g s: %s", t, what);
}

/* The loop's own state: where it is, the motion's corners ahead, the rows
 * and checkpoints due. */
typedef struct runloop {
  double t, tend, t0, dt, wall0;
  double *bp;            /* the corners of the prescribed motion (bd_motion_breakpoints) */
  int nbp, ibp;
  long kout, steps_since_row;
  double tout_next, last_prog, t_ckpt, wall_ckpt;
} runloop;

static void result_init(bd_run_result *res, const bd_run_opts *o) {
  memset(res, 0, sizeof *res);
  res->max_root_stress = NAN;
  res->jacobi_drift = NAN;
  res->energy_drift = NAN;
  res->max_remap_pos = res->max_remap_vel = NAN;
  res->min_length = res->max_length = NAN;
  for (int i = 0; i < BD_MAXREF; i++) res->ref_value[i] = res->ref_t[i] = NAN;
  res->method_dense = o->method_dense;
  res->method_modal = o->method_modal;
}

/* Every buffer of the run, sized from the model (freed by run_free), and the
 * schedules of the snapshots and frames.  0, or -1 with the reason. */
static int run_alloc(sim *s, bd_run_result *res) {
  const bd_model *m = s->m;
  const bd_run_opts *o = s->o;
  const int nmax = m->nmax;
  char err[1024] = "";
  if (SUNContext_Create(NULL, &s->ctx)) {
    s->ctx = NULL;
    snprintf(res->reason, sizeof res->reason, "cannot create a SUNDIALS context");
    return -1;
  }
  size_t n2 = 2 * (size_t)nmax, nyx = n2 + NX_MAX; /* the solver's layout at its longest */
  /* only what this run uses (docs/performance.md, Large chains): the
   * preconditioner's factors and diagonals with a preconditioned solver,
   * the remap where a link can go in */
  const bd_solver_kind sk = m->run.solver;
  const int pre = !o->method_modal && (sk == BD_SOLVER_BDF_PGMRES || sk == BD_SOLVER_BDF2_PGMRES ||
                                       sk == BD_SOLVER_ESDIRK3_PGMRES);
  const int remap = m->dpj && (m->dep.retract || m->feedback);
  int loads = 0; /* body loads: the right-hand side's work rate needs their points' kinematics */
  for (int k = 0; k < 3 * m->nmax; k++) loads |= m->force[k] != 0 || m->torque[k] != 0;
  s->ws = bd_work_alloc_for(m, nmax, 0);
  s->wp = pre ? bd_work_alloc_for(m, nmax, 1) : NULL;
  s->ob = bd_observer_alloc(nmax);
  s->rm = remap ? bd_remap_alloc(m) : NULL;
  s->dw = o->method_dense ? bd_dense_alloc(nmax) : NULL;
  s->y = calloc(nyx, sizeof(double));
  s->ynew = calloc(nyx, sizeof(double));
  s->arm = pre ? calloc((size_t)nmax, sizeof(double)) : NULL;
  s->tmp = calloc((size_t)nmax, sizeof(double));
  s->tmp2 = pre ? calloc((size_t)nmax, sizeof(double)) : NULL;
  s->fbu = m->nbase ? calloc((size_t)nmax, sizeof(double)) : NULL;
  s->fbwork = m->nbase ? calloc(18 * (size_t)nmax, sizeof(double)) : NULL;
  s->yworst = calloc(n2, sizeof(double));
  /* the right-hand side's kinematics scratch, apart from the observer's (a
   * refinement calls the right-hand side inside an observation); without
   * body loads it holds only what bd_observer_bind finds */
  s->obr = bd_observer_alloc(loads ? nmax : 0);
  if (s->ob) bd_observer_bind(s->ob, m);
  if (s->obr) bd_observer_bind(s->obr, m);
  int ring_ok = 1;
  for (int i = 0; i < 3; i++) {
    s->ry[i] = calloc(nyx, sizeof(double));
    s->ryd[i] = calloc(nyx, sizeof(double));
    ring_ok &= s->ry[i] && s->ryd[i];
  }
  s->lf.y = calloc(n2, sizeof(double));
  s->lf.cs = calloc(n2, sizeof(double));
  ring_ok &= s->lf.y && s->lf.cs;
  /* the snapshots and ParaView frames are on the whole run's grid (from the
   * first segment's start, for a continued run: those up to t_run are on disk) */
  const double t_first = o->prior ? o->prior->t_begin : m->t_run;
  s->nsnap = m->run.snapshots; /* run.snapshots: at both ends and evenly between */
  s->tsnap0 = t_first;
  s->dtsnap = s->nsnap > 1 ? (m->t_end - t_first) / (s->nsnap - 1) : 2 * (m->t_end - t_first);
  s->worst_moment = -1;
  s->worst_q = m->dpj && !(m->EI > 0) ? PK_AXIAL : PK_MOMENT; /* a tether does not bend */
  for (int i = 0; i < PK_COUNT; i++) s->pk[i].best = -1;
  if (o->prior) bd_sim_continue_from(s, o->prior, res);
  s->dtvtk = bd_vtk_period(m, t_first); /* ParaView frames (vtk.c) */
  s->tvtk = t_first;
  if (o->prior) { /* the first of each after t_run */
    while (s->isnap < s->nsnap && s->tsnap0 + s->isnap * s->dtsnap <= m->t_run + 1e-9 * s->dtsnap) s->isnap++;
    if (s->dtvtk > 0) {
      while (t_first + s->kvtk * s->dtvtk <= m->t_run + 1e-9 * s->dtvtk) s->kvtk++;
      s->tvtk = t_first + s->kvtk * s->dtvtk;
    }
  }
  if (!s->ws || (pre && (!s->wp || !s->arm || !s->tmp2)) || !s->ob || (remap && !s->rm) ||
      (o->method_dense && !s->dw) || !s->y || !s->ynew || !s->tmp || (m->nbase && (!s->fbu || !s->fbwork)) ||
      !s->yworst || !s->obr || !ring_ok) {
    snprintf(res->reason, sizeof res->reason, "out of memory");
    return -1;
  }
  if (o->method_modal && !(s->modal = bd_modal_alloc(m, err, sizeof err))) { /* --method modal */
    snprintf(res->reason, sizeof res->reason, "%s", err);
    return -1;
  }
  if (o->method_modal && m->nbase) {
    snprintf(res->reason, sizeof res->reason, "--method modal: the modal model has no free base; use --method ordern");
    return -1;
  }
  if (o->method_modal && m->controlled) {
    snprintf(res->reason, sizeof res->reason, "--method modal: the modal model takes no control (control, "
             "deployment.law feedback); use --method ordern");
    return -1;
  }
  return 0;
}

static void run_free(sim *s, runloop *lp) {
  bd_sim_solver_free(s);
  if (s->ctx) SUNContext_Free(&s->ctx);
  bd_work_free(s->ws);
  bd_work_free(s->wp);
  bd_observer_free(s->ob);
  bd_modal_free(s->modal);
  bd_control_free(s->ctl);
  bd_remap_free(s->rm);
  bd_dense_free(s->dw);
  free(s->y); free(s->ynew); free(s->arm); free(s->tmp); free(s->tmp2); free(s->fbu); free(s->fbwork); free(s->yworst);
  bd_observer_free(s->obr);
  for (int i = 0; i < 3; i++) { free(s->ry[i]); free(s->ryd[i]); }
  free(s->lf.y); free(s->lf.cs);
  free(lp->bp);
}

/* The files, the motion's corners, the initial chain and state, the
 * controller, the solver and the first row.  0; 2 the run could not start
 * (the reason set, nothing written); 1 it failed at its start (reason set). */
static int run_start(sim *s, runloop *lp, bd_output *out, bd_run_result *res) {
  const bd_model *m = s->m;
  const bd_run_opts *o = s->o;
  char err[1024] = "";
  int orc;
  if (o->outdir && bd_output_open(out, m, o->outdir, o->claim ? o->claim->dfd : -1, o->prior ? m->t_run : NAN, err,
                                  sizeof err)) {
    snprintf(res->reason, sizeof res->reason, "%s", err);
    bd_output_abort(out);
    return 2;
  }
  /* every corner of the prescribed motion: rate-law ends, table and profile knots, spin-up ends */
  const int dep_knots = m->deploying && (m->dep.law == BD_DEPLOY_TABLE || m->dep.law == BD_DEPLOY_PROFILE);
  int capbp = 8 + (m->rot.kind == BD_ROT_TABLE ? m->rot.ntab : 0) + (dep_knots ? m->dep.ntab : 0);
  lp->bp = malloc((size_t)capbp * sizeof *lp->bp);
  if (!lp->bp) {
    snprintf(res->reason, sizeof res->reason, "out of memory");
    bd_output_abort(out);
    return 2;
  }
  /* initial state */
  double t = lp->t = m->t_run;
  lp->tend = m->t_end;
  lp->nbp = bd_motion_breakpoints(m, t, lp->tend, lp->bp, capbp);
  lp->ibp = 0;
  /* a restart starts with the chain the run has at t_run (the event convention) */
  s->n = m->dpj ? bd_deploy_links_at(m, m->t_run) : 0;
  s->nfinal = m->dpj ? bd_deploy_final_links(m) : 0;
  s->N = m->dpj ? s->n * m->dpj : m->nmax;
  for (int k = 0; k < s->N; k++) { s->y[k] = m->q0[k]; s->y[s->N + k] = m->u0[k]; }
  s->lx[0] = m->dep.start_length; /* a feedback deployment: the state's l, l' */
  s->lx[1] = m->dep.start_rate;
  if (m->nbase) bd_freebase_initial(m, s->xb);
  put_lx(s);
  if (s->modal) { /* the modal model: undeformed, at rest */
    s->N = bd_modal_nz(s->modal);
    memset(s->y, 0, 2 * (size_t)s->N * sizeof(double));
  }
  s->tseg_end = lp->nbp > 0 && lp->bp[0] < lp->tend ? lp->bp[0] : lp->tend;
  if (m->controlled && !(s->ctl = bd_control_alloc(m, err, sizeof err))) { /* a plugin that does not load */
    snprintf(res->reason, sizeof res->reason, "t = %.9g s: %s", t, err);
    return 1;
  }
  if (m->feedback && !s->modal && s->n > 1 && fabs(s->lx[0] - s->n * m->L) <= 1e-12 * m->L) {
    /* on a link boundary (d = 0) with the law moving inward: the retraction
     * convention's chain (n - 1 links, d = L) from the start, so that the
     * root function sees d fall from L (it cannot see a zero at the start) */
    bd_instant i0;
    bd_control_out c0;
    if (bd_sim_instant(s, t, s->y, +1, &i0, NULL, &c0)) { fail_at(s, res, t, "singular mass matrix at the initial state"); return 1; }
    if (s->lx[1] < 0 || (s->lx[1] == 0 && c0.ldd < 0)) {
      if (bd_sim_retract(s, out, res, t)) return 1;
      /* the balance counts from the first row, which follows this (events.csv keeps its jump) */
      s->J = o->prior ? o->prior->energy_jumps : 0;
    }
  }
  s->wscale = s->modal ? 0.0 : bd_sim_energy_scale(m);
  if (bd_sim_solver_build(s, t)) {
    snprintf(res->reason, sizeof res->reason, "t = %.9g s: cannot set up CVODE: %.250s", t, s->cverr);
    return 1;
  }
  if ((orc = bd_sim_output_row(s, out, res, t, s->y))) { /* the first row: E0 */
    if (orc == -1) fail_at(s, res, t, "singular mass matrix at the initial state");
    else bd_sim_row_failed(s, res, t, orc);
    return 1;
  }
  if (bd_sim_sample(s, t, s->y, 1)) {
    fail_at(s, res, t, "singular mass matrix at the initial state");
    return 1;
  }
  lp->dt = m->run.output_interval;
  lp->t0 = t;
  lp->kout = 1;
  lp->steps_since_row = 0;
  lp->tout_next = fmin(lp->t0 + lp->dt, lp->tend);
  lp->last_prog = lp->wall_ckpt = now();
  lp->t_ckpt = NAN;
  return 0;
}

/* the next output row's time, after one at lp->kout */
static void row_done(runloop *lp) {
  lp->kout++;
  lp->steps_since_row = 0;
  lp->tout_next = fmin(lp->t0 + lp->kout * lp->dt, lp->tend);
}

/* Advance one solver step towards the next corner; the rows inside the step
 * from its interpolant.  The solver's flag (CV_ROOT_RETURN: a link event at
 * the step's end), or -1: the run failed (reason set). */
static int advance(sim *s, runloop *lp, bd_output *out, bd_run_result *res, double *tprev) {
  while (lp->ibp < lp->nbp && lp->bp[lp->ibp] <= lp->t) lp->ibp++;
  double tstop = lp->ibp < lp->nbp && lp->bp[lp->ibp] < lp->tend ? lp->bp[lp->ibp] : lp->tend, tret = lp->t;
  s->tseg_end = tstop;
  *tprev = lp->t;
  int flag = bd_sim_ode_step(s, tstop, &tret), orc;
  if (flag < 0) {
    if (s->ctlfail) fail_at(s, res, lp->t, "");
    else
      snprintf(res->reason, sizeof res->reason, "t = %.9g s, n = %d: solver failure (%d): %.250s", lp->t, s->n, flag,
               s->cverr);
    s->ctlfail = 0; /* the last row may still be observed */
    bd_sim_output_row(s, out, res, lp->t, s->y);
    return -1;
  }
  /* rows strictly before tret, from the interpolant of this step */
  while (lp->tout_next < tret * (1 - 1e-15) - 1e-300) {
    if ((orc = bd_sim_output_row(s, out, res, lp->tout_next, NULL))) {
      bd_sim_row_failed(s, res, lp->tout_next, orc);
      return -1;
    }
    row_done(lp);
  }
  memcpy(s->y, N_VGetArrayPointer(s->yv), (size_t)ny_of(s) * sizeof(double));
  get_xb(s);
  lp->t = tret;
  return flag;
}

/* The step end: a feedback deployment's length within its stroke, the step
 * budget, the maxima and invariants, a controller that failed ahead.  0, or
 * -1: the run failed (reason set, its last row written). */
static int step_end(sim *s, runloop *lp, bd_output *out, bd_run_result *res, int flag, double tprev) {
  const bd_model *m = s->m;
  const double t = lp->t;
  if (m->feedback) { /* l, l' of the step; the stroke; no missed boundary */
    const double *x = xlen(s, s->y), tol = 1e-9 * m->L;
    s->lx[0] = x[0];
    s->lx[1] = x[1];
    double d = x[0] - s->n * m->L;
    const char *why = NULL;
    if (x[0] < m->dep.min_length - tol) why = "below deployment.min_length";
    else if (x[0] > m->dep.max_length + tol) why = "above deployment.max_length";
    else if (flag != CV_ROOT_RETURN && (d < -1e-6 * m->L || d > (1 + 1e-6) * m->L)) why = "off its link (a boundary crossing was missed)";
    if (why) {
      snprintf(res->reason, sizeof res->reason, "t = %.9g s: the deployed length %.9g m is %s (stroke [%g, %g] m)", t,
               x[0], why, m->dep.min_length, m->dep.max_length);
      bd_sim_output_row(s, out, res, t, s->y);
      return -1;
    }
  }
  if (++lp->steps_since_row > m->run.max_steps) {
    snprintf(res->reason, sizeof res->reason,
             "t = %.9g s, n = %d: more than run.max_steps = %ld solver steps in one output interval", t, s->n,
             m->run.max_steps);
    bd_sim_output_row(s, out, res, t, s->y);
    return -1;
  }
  /* the step end: maxima, invariants */
  if (bd_sim_sample(s, t, s->y, 0)) { /* a controller failing at the step end fails here (fail_at says so) */
    fail_at(s, res, t, "singular mass matrix");
    return -1;
  }
  if (s->ctlfail) { /* it failed only at trial points ahead: fatal when the steps stall there */
    if (t - tprev <= 1e-9 * fmax(1.0, fabs(t))) {
      fail_at(s, res, t, "");
      bd_sim_output_row(s, out, res, t, s->y);
      return -1;
    }
    s->ctlfail = 0;
  }
  return 0;
}

/* A link event at the step's end, or a corner of the prescribed motion: the
 * chain changes (extrusion, retraction; the stop's energy jump) and the
 * solver is rebuilt or restarted there.  0, or -1: the run failed. */
static int event(sim *s, runloop *lp, bd_output *out, bd_run_result *res, int flag) {
  const bd_model *m = s->m;
  const double t = lp->t;
  int rebuild = 0, restart = 0;
  if (flag == CV_ROOT_RETURN) { /* a link comes out or goes in at t */
    int found[2] = {0, 0}, out_ev = !m->dep.retract;
    if (m->feedback) { /* which boundary: d = L rising, or d = 0 falling */
      if (bd_sim_ode_rootinfo(s, found)) found[0] = found[1] = 0;
      out_ev = found[0] != 0;
      if (out_ev && s->n >= m->nlinks) {
        snprintf(res->reason, sizeof res->reason, "t = %.9g s: a link would come out beyond the %d the model holds "
                 "(deployment.max_length %g m)", t, m->nlinks, m->dep.max_length);
        bd_sim_output_row(s, out, res, t, s->y);
        return -1;
      }
    }
    bd_sim_quad_fold(s, t);
    if (out_ev) {
      bd_sim_extrude(s, out, t);
    } else if (bd_sim_retract(s, out, res, t)) {
      bd_sim_output_row(s, out, res, t, s->y);
      return -1;
    }
    rebuild = 1;
  } else if (t >= s->tseg_end) { /* a corner of the prescribed motion */
    bd_sim_quad_fold(s, t);
    if (m->deploying && !m->feedback && t == m->t_stop && !s->modal) { /* the modal model: no chain, no jumps */
      /* the deployment speed may jump to zero here: an impulsive change of
       * the particles' absolute velocities, an energy jump of its own */
      double ldl, ldr, El, Er;
      bd_deploy_state(m, t, -1, NULL, &ldl, NULL);
      bd_deploy_state(m, t, +1, NULL, &ldr, NULL);
      int eok = ldl != ldr && !bd_sim_energy(s, t, -1, &El);
      if (ldl != ldr) { /* a free base takes the stop's impulse (docs/theory.md 13.6) */
        bd_sim_momentum_keep(s, t, -1);
        bd_sim_momentum_restore(s, t, +1, 1);
      }
      if (eok && !bd_sim_energy(s, t, +1, &Er)) {
        double l;
        bd_deploy_length(m, t, &l, NULL, NULL);
        s->J += Er - El;
        bd_output_event(out, t, "stop", s->n, s->n, l, NAN, NAN, Er - El);
      }
      /* an extrusion that stops on a link boundary: the last link comes out now */
      if (m->end_event && s->n == s->nfinal - 1) {
        bd_sim_extrude(s, out, t);
        rebuild = 1;
      }
    }
    restart = !rebuild;
  }
  if (!rebuild && !restart) return 0;
  while (lp->ibp < lp->nbp && lp->bp[lp->ibp] <= t) lp->ibp++;
  s->tseg_end = lp->ibp < lp->nbp && lp->bp[lp->ibp] < lp->tend ? lp->bp[lp->ibp] : lp->tend;
  if (t < lp->tend && (rebuild ? bd_sim_solver_build(s, t) : bd_sim_solver_restart(s, t))) {
    snprintf(res->reason, sizeof res->reason, "t = %.9g s: cannot %s CVODE for n = %d: %.250s", t,
             rebuild ? "rebuild" : "restart", s->n, s->cverr);
    return -1;
  }
  if (t < lp->tend && bd_sim_sample(s, t, s->y, 1)) {
    fail_at(s, res, t, "singular mass matrix");
    return -1;
  }
  return 0;
}

/* After the step: a failed write ends the run (its complete rows kept), a
 * checkpoint falls due, a stop request ends it with a row at the time
 * reached (BD_RUN_INTERRUPTED), the progress line.  0 go on, 1 failed,
 * BD_RUN_INTERRUPTED. */
static int after_step(sim *s, runloop *lp, bd_output *out, bd_run_result *res) {
  const bd_run_opts *o = s->o;
  const double t = lp->t;
  char err[900];
  if (bd_output_failed(out, err, sizeof err)) {
    snprintf(res->reason, sizeof res->reason, "t = %.9g s: %s", t, err);
    return 1;
  }
  if (o->outdir && o->checkpoint_interval > 0 && s->nrows > 0 && s->t_row != lp->t_ckpt &&
      (isnan(lp->t_ckpt) || now() - lp->wall_ckpt >= o->checkpoint_interval)) {
    if (bd_sim_checkpoint(s, out, res, lp->wall0) && bd_output_failed(out, err, sizeof err)) {
      snprintf(res->reason, sizeof res->reason, "t = %.9g s: %s", t, err);
      return 1;
    }
    lp->t_ckpt = s->t_row;
    lp->wall_ckpt = now();
  }
  if (o->stop && *o->stop) {
    snprintf(res->reason, sizeof res->reason, "interrupted at t = %.9g s (a stop request, e.g. a signal)", t);
    if (s->t_row != t) bd_sim_output_row(s, out, res, t, s->y);
    return BD_RUN_INTERRUPTED;
  }
  if (o->progress && now() - lp->last_prog > 0.2) {
    bd_sim_progress(s, t, lp->t0, lp->tend, lp->wall0, 0);
    lp->last_prog = now();
  }
  return 0;
}

/* The loop: advance to the next step end, event or output; handle the
 * event; observe; write; until the end time.  0 completed, 1 failed,
 * BD_RUN_INTERRUPTED. */
static int run_loop(sim *s, runloop *lp, bd_output *out, bd_run_result *res) {
  for (;;) {
    double tprev;
    int flag = advance(s, lp, out, res, &tprev), orc, rc;
    if (flag < 0 || step_end(s, lp, out, res, flag, tprev) || event(s, lp, out, res, flag)) return 1;
    /* a row at the step's end itself (after any event there: the new chain is reported) */
    if (lp->tout_next <= lp->t * (1 + 1e-15) + 1e-300) {
      if ((orc = bd_sim_output_row(s, out, res, lp->t, s->y))) {
        bd_sim_row_failed(s, res, lp->t, orc);
        return 1;
      }
      row_done(lp);
    }
    if (lp->t >= lp->tend) break;
    if ((rc = after_step(s, lp, out, res))) return rc;
  }
  snprintf(res->reason, sizeof res->reason, "completed at t = %.9g s", lp->t);
  return 0;
}

/* The run's result and last files: the counts and maxima over every step,
 * the invariants that broke, the worst and failure shapes, the caller's
 * restart file, summary.json and the files into place.  The exit status. */
static int run_finish(sim *s, runloop *lp, bd_output *out, bd_run_result *res, int rc) {
  const bd_model *m = s->m;
  const bd_run_opts *o = s->o;
  const double t = lp->t;
  char err[1024] = "";
  bd_sim_collect_stats(s);
  if (s->cv) { if (s->ark) ARKStepFree(&s->cv); else CVodeFree(&s->cv); s->cv = NULL; }
  res->st = s->st;
  bd_sim_whole_run(s, res);
  res->status = rc;
  res->t_reached = t;
  res->n_final = s->n;
  res->wall = now() - lp->wall0;
  bd_sim_result_maxima(s, res);
  /* invariants that broke say so (summary.json and stderr) */
  if (rc == 0 && !s->modal && !(res->energy_balance <= 1e-4))
    bd_sim_warn(res, "energy balance off: |E - E0 - W_in + D - J| reaches %.3g of the energy scale (over %.0e), the "
              "solver's error in the energy: what depends on the fast joint modes (energies, root moments) is not "
              "accurate (a stiff solver at a loose tolerance damps the modes it steps over); tighten run.rtol/atol "
              "for those", res->energy_balance, 1e-4);
  /* the modal model of Ref. 10 is linear in the deflection: far outside its
   * range it still runs, and its answer is not the beam's */
  if (s->modal && res->max_tip_defl > 0.2 * res->len_max_tip_defl)
    bd_sim_warn(res, "--method modal: the tip deflects by %.3g of the length (over 0.2): the modal model's small-"
              "deflection assumption does not hold here and its answer is not the beam's; use --method ordern",
         res->max_tip_defl / res->len_max_tip_defl, 0);
  if (isfinite(res->max_remap_pos) && res->max_remap_pos > 1e-3 * m->L)
    bd_sim_warn(res, "retraction remap moved a particle by %.3g m (over %.3g m)", res->max_remap_pos, 1e-3 * m->L);
  if (o->progress) bd_sim_progress(s, t, m->t_run, m->t_end, lp->wall0, 1);
  if (m->dpj && s->worst_moment >= 0) {
    bd_instant iw;
    kin_instant(s, s->tworst, s->nworst, s->lworst, +1, &iw);
    bd_output_shape(out, m, &iw, s->yworst, s->worst_q == PK_AXIAL ? "tension" : "worst");
  }
  if (m->dpj && rc == 1) { /* the shape where the run failed */
    bd_instant ifl;
    kin_instant(s, t, s->n, s->lx, +1, &ifl);
    bd_output_shape(out, m, &ifl, s->y, "failure");
  }
  /* the rows into place, then the caller's restart file at the last row,
   * then the summary that reports its failure (not after a failed write:
   * that disk would fail it) */
  if (o->outdir) bd_output_close_data(out);
  if (o->on_checkpoint && res->N_last_row > 0 && !bd_output_failed(out, err, sizeof err) &&
      !(rc == 1 && strstr(res->reason, "cannot write"))) {
    if (o->on_checkpoint(o->ctx, res, o->y_last, 1, err, sizeof err) &&
        res->nwarn < (int)(sizeof res->warn / sizeof res->warn[0]))
      snprintf(res->warn[res->nwarn++], sizeof res->warn[0], "no restart file: %.480s", err);
  }
  if (o->outdir && bd_output_close(out, m, res, err, sizeof err)) {
    /* a write, close or rename that failed: a failed run (exit 1) that says why */
    if (rc != 1) snprintf(res->reason, sizeof res->reason, "t = %.9g s: %s", t, err);
    else if (!strstr(res->reason, err)) {
      size_t l = strlen(res->reason);
      snprintf(res->reason + l, sizeof res->reason - l, "; %s", err);
    }
    rc = 1;
  }
  return rc;
}

int bd_run(const bd_model *m, const bd_run_opts *o, bd_run_result *res) {
  result_init(res, o);
  sim S, *s = &S;
  memset(s, 0, sizeof S);
  s->m = m;
  s->o = o;
  s->espan.drift = s->jspan.drift = NAN;
  runloop lp;
  memset(&lp, 0, sizeof lp);
  lp.wall0 = now();
  lp.t = m->t_run;
  bd_output out;
  memset(&out, 0, sizeof out);
  if (!(m->t_end > m->t_run)) {
    snprintf(res->reason, sizeof res->reason, "run.t_end (%g s) must be after the start (%g s)", m->t_end, m->t_run);
    return res->status = 2;
  }
  int rc = run_alloc(s, res) ? 2 : run_start(s, &lp, &out, res);
  if (rc == 0) rc = run_loop(s, &lp, &out, res);
  if (rc != 2) rc = run_finish(s, &lp, &out, res, rc);
  run_free(s, &lp);
  res->status = rc;
  return rc;
}
