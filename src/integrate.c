/* The CVODE driver (DESIGN.md 3-4): the order-n routine is the right-hand
 * side; link extrusion and retraction are root-finding events on d(t), each
 * followed by a rebuild of the solver for the new state size (SUNDIALS 6
 * cannot resize); the prescribed motion's corners (rate-law ends, table knots,
 * spin-up ends) are stop times followed by a re-init; outputs are sampled at
 * exact times by CVode's interpolation (CV_NORMAL to each output time). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "boomdyn.h"
#include "output.h"


typedef struct sim {
  const bd_model *m;
  const bd_run_opts *o;
  bd_work *ws, *wp;      /* right-hand side; preconditioner factors */
  bd_dense *dw;
  bd_remap *rm;
  bd_observer *ob;
  bd_modal *modal;       /* modal (issue 10): --method modal, its own rhs and rows; NULL otherwise */
  int n, N, nfinal;      /* links out, bodies, links of the final phase */
  double *y, *ynew, *arm, *tmp, *tmp2; /* [2 nmax] and [nmax] scratch */
  double gamma;
  SUNContext ctx;
  void *cv;
  N_Vector yv;
  SUNMatrix A;
  SUNLinearSolver LS;
  SUNNonlinearSolver NLS;
  char cverr[300];
  bd_run_stats st;
  /* shapes: evenly spaced snapshots, and the state at the largest root moment */
  int nsnap, isnap;
  double tsnap0, dtsnap;
  double *yworst, tworst, worst_moment;
  int nworst;
} sim;

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* ---- CVODE callbacks ------------------------------------------------------ */

static int rhs(double t, N_Vector yv, N_Vector ydot, void *ud) {
  sim *s = ud;
  const double *y = N_VGetArrayPointer(yv);
  double *yd = N_VGetArrayPointer(ydot);
  if (s->modal) { /* modal (issue 10): z' and z'' of the modal model */
    bd_modal_instant mi;
    bd_modal_instant_at(s->m, t, &mi);
    memcpy(yd, y + s->N, (size_t)s->N * sizeof(double));
    return bd_modal_accel(s->modal, &mi, y, y + s->N, yd + s->N) ? 1 : 0;
  }
  bd_instant in;
  bd_instant_at(s->m, t, s->n, &in);
  const int N = s->N;
  memcpy(yd, y + N, (size_t)N * sizeof(double)); /* q' = u */
  int rc = s->dw ? bd_dense_accel(s->m, s->dw, &in, y, y + N, yd + N)
                 : bd_ordern_accel(s->m, s->ws, &in, y, y + N, NULL, yd + N);
  return rc ? 1 : 0; /* recoverable: CVODE retries with a smaller step */
}

/* d(t) - L (extrusion: a link comes out) or d(t) (retraction: one goes in) */
static int roots(double t, N_Vector yv, double *g, void *ud) {
  (void)yv;
  sim *s = ud;
  double l;
  bd_deploy_length(s->m, t, &l, NULL, NULL);
  double d = l - s->n * s->m->L;
  g[0] = s->m->dep.retract ? d : d - s->m->L;
  return 0;
}

/* Preconditioner (DESIGN.md 4): J ~ [[0, I], [-M^-1 K, -M^-1 C]];
 * (I - gamma J)^-1 by one articulated-body factorization with armature
 * D = gamma C + gamma^2 K, O(N). */
static int psetup(double t, N_Vector yv, N_Vector fy, int jok, int *jcur, double gamma, void *ud) {
  (void)fy; (void)jok;
  sim *s = ud;
  const double *y = N_VGetArrayPointer(yv);
  bd_instant in;
  bd_instant_at(s->m, t, s->n, &in);
  for (int k = 0; k < s->N; k++) {
    double kk = (s->m->dpj && s->m->joint[k] == in.n) ? in.kroot : s->m->stiff[k];
    s->tmp2[k] = kk;
    s->arm[k] = gamma * (s->m->damp[k] + s->m->beta * kk) + gamma * gamma * kk;
  }
  s->gamma = gamma;
  *jcur = 1;
  return bd_ordern_factor(s->m, s->wp, &in, y, s->arm) ? 1 : 0;
}

static int psolve(double t, N_Vector yv, N_Vector fy, N_Vector rv, N_Vector zv, double gamma, double delta,
                  int lr, void *ud) {
  (void)t; (void)yv; (void)fy; (void)delta; (void)lr;
  sim *s = ud;
  const int N = s->N;
  const double *b = N_VGetArrayPointer(rv);
  double *z = N_VGetArrayPointer(zv);
  double g = s->gamma;
  (void)gamma; /* the factors were built for s->gamma */
  /* x_u = b_u - (M + D)^-1 (D b_u + gamma K b_q),  x_q = b_q + gamma x_u */
  for (int k = 0; k < N; k++) s->tmp[k] = s->arm[k] * b[N + k] + g * s->tmp2[k] * b[k];
  bd_ordern_solve(s->m, s->wp, N, s->tmp, z + N);
  for (int k = 0; k < N; k++) {
    z[N + k] = b[N + k] - z[N + k];
    z[k] = b[k] + g * z[N + k];
  }
  return 0;
}

static void errh(int code, const char *module, const char *function, char *msg, void *ud) {
  sim *s = ud;
  if (code < 0) snprintf(s->cverr, sizeof s->cverr, "%s: %s: %s", module, function, msg);
}

/* ---- solver lifetime ------------------------------------------------------ */

static void collect_stats(sim *s) {
  if (!s->cv) return;
  long v = 0;
  if (CVodeGetNumSteps(s->cv, &v) == CV_SUCCESS) s->st.steps += v;
  if (CVodeGetNumRhsEvals(s->cv, &v) == CV_SUCCESS) s->st.rhs_evals += v;
  if (CVodeGetNumNonlinSolvIters(s->cv, &v) == CV_SUCCESS) s->st.nonlin_iters += v;
  if (CVodeGetNumNonlinSolvConvFails(s->cv, &v) == CV_SUCCESS) s->st.nonlin_fails += v;
  if (CVodeGetNumErrTestFails(s->cv, &v) == CV_SUCCESS) s->st.err_fails += v;
  if (s->LS) {
    if (CVodeGetNumLinIters(s->cv, &v) == CV_SUCCESS) s->st.lin_iters += v;
    if (CVodeGetNumJacEvals(s->cv, &v) == CV_SUCCESS) s->st.jac_evals += v;
    if (CVodeGetNumPrecEvals(s->cv, &v) == CV_SUCCESS) s->st.prec_setups += v;
    if (CVodeGetNumPrecSolves(s->cv, &v) == CV_SUCCESS) s->st.prec_solves += v;
    if (CVodeGetNumLinRhsEvals(s->cv, &v) == CV_SUCCESS) s->st.rhs_evals += v;
  }
}

static void solver_free(sim *s) {
  collect_stats(s);
  if (s->cv) CVodeFree(&s->cv);
  if (s->LS) SUNLinSolFree(s->LS);
  if (s->A) SUNMatDestroy(s->A);
  if (s->NLS) SUNNonlinSolFree(s->NLS);
  if (s->yv) N_VDestroy(s->yv);
  s->cv = NULL;
  s->LS = NULL;
  s->A = NULL;
  s->NLS = NULL;
  s->yv = NULL;
}

/* (Re)build CVODE for the current size at time t from s->y. */
static int solver_build(sim *s, double t) {
  const bd_model *m = s->m;
  const bd_run_spec *r = &m->run;
  solver_free(s);
  int n2 = 2 * s->N;
  s->yv = N_VNew_Serial(n2, s->ctx);
  if (!s->yv) return -1;
  memcpy(N_VGetArrayPointer(s->yv), s->y, (size_t)n2 * sizeof(double));
  s->cv = CVodeCreate(r->solver == BD_SOLVER_ADAMS ? CV_ADAMS : CV_BDF, s->ctx);
  if (!s->cv) return -1;
  CVodeSetErrHandlerFn(s->cv, errh, s);
  if (CVodeInit(s->cv, rhs, t, s->yv) != CV_SUCCESS) return -1;
  CVodeSetUserData(s->cv, s);
  CVodeSStolerances(s->cv, r->rtol, r->atol);
  CVodeSetMaxNumSteps(s->cv, r->max_steps);
  if (r->max_step > 0) CVodeSetMaxStep(s->cv, r->max_step);
  bd_solver_kind sk = r->solver;
  if (s->modal && sk == BD_SOLVER_BDF_PGMRES) sk = BD_SOLVER_BDF_DENSE; /* modal (issue 10): no order-n preconditioner */
  switch (sk) {
  case BD_SOLVER_BDF_DENSE:
    s->A = SUNDenseMatrix(n2, n2, s->ctx);
    s->LS = SUNLinSol_Dense(s->yv, s->A, s->ctx);
    if (!s->A || !s->LS || CVodeSetLinearSolver(s->cv, s->LS, s->A) != CV_SUCCESS) return -1;
    break;
  case BD_SOLVER_BDF_GMRES:
  case BD_SOLVER_BDF_PGMRES: {
    int pre = sk == BD_SOLVER_BDF_PGMRES;
    s->LS = SUNLinSol_SPGMR(s->yv, pre ? SUN_PREC_LEFT : SUN_PREC_NONE, 30, s->ctx);
    if (!s->LS || CVodeSetLinearSolver(s->cv, s->LS, NULL) != CV_SUCCESS) return -1;
    if (pre && CVodeSetPreconditioner(s->cv, psetup, psolve) != CV_SUCCESS) return -1;
    break;
  }
  case BD_SOLVER_AUTO: /* resolved by bd_model_compile */
  case BD_SOLVER_ADAMS:
    s->NLS = SUNNonlinSol_FixedPoint(s->yv, 0, s->ctx);
    if (!s->NLS || CVodeSetNonlinearSolver(s->cv, s->NLS) != CV_SUCCESS) return -1;
    break;
  }
  if (m->deploying && s->n != s->nfinal && !s->modal) { /* modal (issue 10): l(t) is continuous, no events */
    int dir = m->dep.retract ? -1 : 1;
    if (CVodeRootInit(s->cv, 1, roots) != CV_SUCCESS) return -1;
    CVodeSetRootDirection(s->cv, &dir);
    CVodeSetNoInactiveRootWarn(s->cv);
  }
  s->st.reinits++;
  return 0;
}

/* ---- the run ---------------------------------------------------------------- */

static void track(bd_run_result *r, const bd_model *m, const bd_obs *ob, double *J0, int *first) {
  double defl = m->dpj == 2 ? hypot(ob->tip[1], ob->tip[2]) : fabs(ob->tip[1]);
  if (defl > r->max_tip_defl) { r->max_tip_defl = defl; r->t_max_tip_defl = ob->t; r->len_max_tip_defl = ob->length; }
  if (ob->root_moment_bending > r->max_root_moment) { r->max_root_moment = ob->root_moment_bending; r->t_max_root_moment = ob->t; }
  if (isfinite(ob->root_stress) && !(ob->root_stress <= r->max_root_stress)) { r->max_root_stress = ob->root_stress; r->t_max_root_stress = ob->t; }
  if (fabs(ob->axial_force) > r->max_axial) { r->max_axial = fabs(ob->axial_force); r->t_max_axial = ob->t; }
  if (*first) {
    r->E0 = ob->total;
    *J0 = ob->jacobi;
    r->jacobi_drift = ob->jacobi_ok ? 0 : NAN;
    *first = 0;
  }
  r->E1 = ob->total;
  r->energy_drift = (r->E1 - r->E0) / (fabs(r->E0) > 0 ? fabs(r->E0) : 1.0);
  if (!ob->jacobi_ok) r->jacobi_drift = NAN;
  else if (isfinite(r->jacobi_drift)) {
    double dj = fabs(ob->jacobi - *J0) / (fabs(*J0) > 0 ? fabs(*J0) : 1.0);
    if (dj > r->jacobi_drift) r->jacobi_drift = dj;
  }
}

static int observe_row(sim *s, bd_output *out, bd_run_result *r, double t, const double *y, double *J0, int *first) {
  bd_instant in;
  bd_obs ob;
  if (s->modal) { /* modal (issue 10): the same history columns, no shapes */
    bd_modal_instant mi;
    bd_modal_instant_at(s->m, t, &mi);
    if (bd_modal_observe(s->modal, &mi, y, &ob)) return -1;
    bd_output_row(out, s->m, &ob);
    track(r, s->m, &ob, J0, first);
    r->length_final = ob.length;
    if (s->o->on_row) s->o->on_row(s->o->ctx, &ob, y);
    return 0;
  }
  bd_instant_at(s->m, t, s->n, &in);
  if (bd_observe(s->m, s->ws, s->ob, &in, y, &ob)) return -1;
  bd_output_row(out, s->m, &ob);
  if (s->m->dpj && s->isnap < s->nsnap && t >= s->tsnap0 + s->isnap * s->dtsnap - 1e-9 * s->dtsnap) {
    bd_output_shape(out, s->m, &in, y, "snapshot");
    s->isnap++;
  }
  if (s->m->dpj && ob.root_moment_bending > s->worst_moment) {
    s->worst_moment = ob.root_moment_bending;
    s->tworst = t;
    s->nworst = s->n;
    memcpy(s->yworst, y, 2 * (size_t)s->N * sizeof(double));
  }
  track(r, s->m, &ob, J0, first);
  r->length_final = ob.length;
  if (s->o->on_row) s->o->on_row(s->o->ctx, &ob, y);
  return 0;
}

static void progress(const sim *s, double t, double t0, double t1, double wall0, int force) {
  if (!s->o->progress) return;
  double l;
  bd_deploy_length(s->m, t, &l, NULL, NULL);
  long cur = 0;
  if (s->cv) CVodeGetNumSteps(s->cv, &cur); /* steps of the solver since its last rebuild */
  double el = now() - wall0, frac = (t - t0) / (t1 - t0 > 0 ? t1 - t0 : 1);
  double left = frac > 0 ? el * (1 - frac) / frac : 0;
  fprintf(stderr, "\r  t %9.2f / %.2f s  length %8.3f m  n %4d  events %4d  steps %8ld  left %6.1f s%s",
          t, t1, s->m->dpj ? l : 0.0, s->n, s->st.extrusions + s->st.retractions, s->st.steps + cur, left,
          force ? "\n" : "");
  fflush(stderr);
}

int bd_run(const bd_model *m, const bd_run_opts *o, bd_run_result *res) {
  memset(res, 0, sizeof *res);
  res->max_root_stress = NAN;
  res->jacobi_drift = NAN;
  res->max_remap_pos = res->max_remap_vel = NAN;
  res->method_dense = o->method_dense;
  res->method_modal = o->method_modal;
  double wall0 = now(), *bp = NULL;
  sim S, *s = &S;
  memset(s, 0, sizeof S);
  s->m = m;
  s->o = o;
  int nmax = m->nmax, rc = 2;
  bd_output out;
  memset(&out, 0, sizeof out);
  char err[1024] = "";
  if (!(m->t_end > m->t_start)) {
    snprintf(res->reason, sizeof res->reason, "run.t_end (%g s) must be after the start (%g s)", m->t_end, m->t_start);
    return 2;
  }
  if (SUNContext_Create(NULL, &s->ctx)) { snprintf(res->reason, sizeof res->reason, "cannot create a SUNDIALS context"); return 2; }
  s->ws = bd_work_alloc(nmax);
  s->wp = bd_work_alloc(nmax);
  s->ob = bd_observer_alloc(nmax);
  s->rm = m->dpj ? bd_remap_alloc(m) : NULL;
  s->dw = o->method_dense ? bd_dense_alloc(nmax) : NULL;
  s->y = calloc(2 * (size_t)nmax, sizeof(double));
  s->ynew = calloc(2 * (size_t)nmax, sizeof(double));
  s->arm = calloc((size_t)nmax, sizeof(double));
  s->tmp = calloc((size_t)nmax, sizeof(double));
  s->tmp2 = calloc((size_t)nmax, sizeof(double));
  s->yworst = calloc(2 * (size_t)nmax, sizeof(double));
  s->nsnap = 9;
  s->tsnap0 = m->t_start;
  s->dtsnap = (m->t_end - m->t_start) / (s->nsnap - 1);
  s->worst_moment = -1;
  if (!s->ws || !s->wp || !s->ob || (m->dpj && !s->rm) || (o->method_dense && !s->dw) || !s->y || !s->ynew ||
      !s->arm || !s->tmp || !s->tmp2 || !s->yworst) {
    snprintf(res->reason, sizeof res->reason, "out of memory");
    goto cleanup;
  }
  if (o->method_modal && !(s->modal = bd_modal_alloc(m, err, sizeof err))) { /* modal (issue 10) */
    snprintf(res->reason, sizeof res->reason, "%s", err);
    goto cleanup;
  }
  if (o->outdir && bd_output_open(&out, m, o->outdir, err, sizeof err)) {
    snprintf(res->reason, sizeof res->reason, "%s", err);
    bd_output_abort(&out);
    goto cleanup;
  }

  /* initial state */
  double t = m->t_start;
  s->n = m->dpj ? bd_deploy_initial_links(m) : 0;
  s->nfinal = m->dpj ? bd_deploy_final_links(m) : 0;
  s->N = m->dpj ? s->n * m->dpj : nmax;
  for (int k = 0; k < s->N; k++) { s->y[k] = m->q0[k]; s->y[s->N + k] = m->u0[k]; }
  if (s->modal) { /* modal (issue 10): undeformed, at rest */
    s->N = bd_modal_nz(s->modal);
    memset(s->y, 0, 2 * (size_t)s->N * sizeof(double));
  }
  double J0 = 0;
  int first = 1;
  rc = 1;
  if (solver_build(s, t)) { snprintf(res->reason, sizeof res->reason, "t = %.9g s: cannot set up CVODE: %s", t, s->cverr); goto finish; }
  if (observe_row(s, &out, res, t, s->y, &J0, &first)) {
    snprintf(res->reason, sizeof res->reason, "t = %.9g s: singular mass matrix at the initial state", t);
    goto finish;
  }

  /* every corner of the prescribed motion: rate-law ends, table knots, spin-up ends */
  int capbp = 8 + (m->rot.kind == BD_ROT_TABLE ? m->rot.ntab : 0) + (m->deploying && m->dep.law == BD_DEPLOY_TABLE ? m->dep.ntab : 0);
  bp = malloc((size_t)capbp * sizeof *bp);
  if (!bp) { snprintf(res->reason, sizeof res->reason, "out of memory"); goto finish; }
  int nbp = bd_motion_breakpoints(m, t, m->t_end, bp, capbp), ibp = 0;
  const double dt = m->run.output_interval, t0 = t, tend = m->t_end;
  long kout = 1;
  double tout_next = fmin(t0 + dt, tend), last_prog = now();
  for (;;) {
    while (ibp < nbp && bp[ibp] <= t) ibp++;
    double tstop = ibp < nbp && bp[ibp] < tend ? bp[ibp] : tend;
    CVodeSetStopTime(s->cv, tstop);
    double tout = fmin(tout_next, tstop), tret = t;
    int flag = CVode(s->cv, tout, s->yv, &tret, CV_NORMAL);
    memcpy(s->y, N_VGetArrayPointer(s->yv), 2 * (size_t)s->N * sizeof(double));
    t = tret;
    if (flag < 0) {
      snprintf(res->reason, sizeof res->reason, "t = %.9g s, n = %d: solver failure (%d): %s", t, s->n, flag,
               s->cverr);
      observe_row(s, &out, res, t, s->y, &J0, &first);
      goto finish;
    }
    if (flag == CV_ROOT_RETURN) { /* a link comes out or goes in at t */
      int nb = s->n, Nb = s->N;
      double l;
      bd_deploy_length(m, t, &l, NULL, NULL);
      if (!m->dep.retract) {
        s->n++;
        s->N = s->n * m->dpj;
        bd_extrude_state(Nb, s->y, s->N, s->ynew);
        memcpy(s->y, s->ynew, 2 * (size_t)s->N * sizeof(double));
        s->st.extrusions++;
        bd_output_event(&out, t, "extrusion", nb, s->n, l, NAN, NAN);
        if (o->on_event) o->on_event(o->ctx, t, +1, nb, s->n, NAN, NAN);
      } else {
        bd_instant in_old, in_new;
        bd_instant_at(m, t, nb, &in_old);
        bd_instant_at(m, t, nb - 1, &in_new);
        double rp, rv;
        char msg[256];
        if (bd_remap_retract(m, s->rm, &in_old, &in_new, s->y, s->ynew, &rp, &rv, msg, sizeof msg)) {
          snprintf(res->reason, sizeof res->reason, "t = %.9g s, length %.6g m, retraction n = %d -> %d: %s", t, l, nb,
                   nb - 1, msg);
          bd_output_event(&out, t, "retraction_failed", nb, nb, l, NAN, NAN);
          observe_row(s, &out, res, t, s->y, &J0, &first);
          goto finish;
        }
        s->n--;
        s->N = s->n * m->dpj;
        memcpy(s->y, s->ynew, 2 * (size_t)s->N * sizeof(double));
        s->st.retractions++;
        if (!(rp <= res->max_remap_pos)) res->max_remap_pos = rp;
        if (!(rv <= res->max_remap_vel)) res->max_remap_vel = rv;
        bd_output_event(&out, t, "retraction", nb, s->n, l, rp, rv);
        if (o->on_event) o->on_event(o->ctx, t, -1, nb, s->n, rp, rv);
      }
      if (solver_build(s, t)) {
        snprintf(res->reason, sizeof res->reason, "t = %.9g s: cannot rebuild CVODE for n = %d: %s", t, s->n, s->cverr);
        goto finish;
      }
      if (t < tout_next * (1 - 1e-15) - 1e-300) continue;
      /* the event fell on an output time (to round-off): report the new chain there */
    }
    /* CVode stopped at tout (an output time, a corner of the motion, or both) */
    if (t >= tout_next * (1 - 1e-15)) {
      if (observe_row(s, &out, res, t, s->y, &J0, &first)) {
        snprintf(res->reason, sizeof res->reason, "t = %.9g s: singular mass matrix", t);
        goto finish;
      }
      kout++;
      tout_next = fmin(t0 + kout * dt, tend);
    }
    if (t >= tend) break;
    if (t >= tstop) { /* a corner of the prescribed motion: restart there */
      CVodeReInit(s->cv, t, s->yv);
      s->st.reinits++;
    }
    if (o->progress && now() - last_prog > 0.2) { progress(s, t, t0, tend, wall0, 0); last_prog = now(); }
  }
  rc = 0;
  snprintf(res->reason, sizeof res->reason, "completed at t = %.9g s", t);
finish:
  collect_stats(s);
  if (s->cv) { CVodeFree(&s->cv); s->cv = NULL; }
  res->st = s->st;
  res->status = rc;
  res->t_reached = t;
  res->n_final = s->n;
  res->wall = now() - wall0;
  if (o->progress) progress(s, t, m->t_start, m->t_end, wall0, 1);
  if (m->dpj && s->worst_moment >= 0) {
    bd_instant iw;
    bd_instant_at(m, s->tworst, s->nworst, &iw);
    bd_output_shape(&out, m, &iw, s->yworst, "worst");
  }
  if (o->outdir && bd_output_close(&out, m, res, err, sizeof err)) {
    snprintf(res->reason, sizeof res->reason, "%s", err);
    rc = 2;
  }
cleanup:
  solver_free(s);
  if (s->ctx) SUNContext_Free(&s->ctx);
  bd_work_free(s->ws);
  bd_work_free(s->wp);
  bd_observer_free(s->ob);
  bd_modal_free(s->modal);
  bd_remap_free(s->rm);
  bd_dense_free(s->dw);
  free(s->y); free(s->ynew); free(s->arm); free(s->tmp); free(s->tmp2); free(s->yworst);
  free(bp);
  res->status = rc;
  return rc;
}
