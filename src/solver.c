/* One interface over CVODE and ARKStep for the run (sim.h): the callbacks,
 * the solver's build for the current chain, its restart at a corner of the
 * prescribed motion, dense output, statistics, and the work and dissipation
 * integrals carried as extra components (docs/theory.md 7, 8.4). */
#include "sim.h"

/* The full instant at t for state y: with control (control.c) l'' of the law
 * and the tip thrust.  udot (may be NULL): the order-n accelerations there.
 * 0; -1 a pivot not positive; -2 the controller failed (s->ctlerr). */
int bd_sim_instant(sim *s, double t, const double *y, int side, bd_instant *in, double *udot,
                       bd_control_out *co) {
  if (s->m->nbase) { /* a free base: its accelerations from the state (docs/theory.md 13) */
    bd_instant_at_side(s->m, t, s->n, side, in);
    bd_freebase_instant(s->m, y + xb_off(s), in);
    if (s->m->controlled) { /* a controller commands B's loads (docs/theory.md 13.10) */
      bd_control_out tmp;
      int rc = bd_control_free_accel(s->m, s->ctl, s->ws, in, y, y + s->N, y + xb_off(s), udot, NULL,
                                     co ? co : &tmp, s->ctlerr, sizeof s->ctlerr);
      if (rc == -2 && !s->ctlfail) { s->ctlfail = 1; s->ctlfail_t = t; }
      return rc;
    }
    if (co) { memset(co, 0, sizeof *co); co->ldd = in->ddd; }
    return bd_freebase_accel(s->m, s->ws, in, y, y + s->N, y + xb_off(s), udot ? udot : s->fbu, NULL, NULL) ? -1 : 0;
  }
  if (!s->m->controlled) {
    bd_instant_at_side(s->m, t, s->n, side, in);
    if (co) { memset(co, 0, sizeof *co); co->ldd = in->ddd; }
    return udot && bd_ordern_accel(s->m, s->ws, in, y, y + s->N, NULL, udot) ? -1 : 0;
  }
  bd_control_out tmp;
  int rc = bd_control_instant(s->m, s->ctl, s->ws, t, s->n, side, y, y + s->N, xlen(s, y), in, udot,
                              co ? co : &tmp, s->ctlerr, sizeof s->ctlerr);
  if (rc == -2 && !s->ctlfail) { s->ctlfail = 1; s->ctlfail_t = t; }
  return rc;
}

/* The instant at t for state y and the root wrench of its final pass in
 * s->ws, without the accelerations: with control the law's (bd_control_wrench),
 * with a free base its pass and B's solve (the wrench of the whole motion),
 * else one pass.  0; -1; -2 as bd_sim_instant. */
int bd_sim_loads_instant(sim *s, double t, const double *y, int side, bd_instant *in, bd_control_out *co) {
  if (s->m->nbase) return bd_sim_instant(s, t, y, side, in, s->tmp, co);
  if (!s->m->controlled) {
    bd_instant_at_side(s->m, t, s->n, side, in);
    if (co) { memset(co, 0, sizeof *co); co->ldd = in->ddd; }
    return bd_ordern_accel(s->m, s->ws, in, y, y + s->N, NULL, NULL) ? -1 : 0;
  }
  bd_control_out tmp;
  int rc = bd_control_wrench(s->m, s->ctl, s->ws, t, s->n, side, y, y + s->N, xlen(s, y), in, co ? co : &tmp,
                             s->ctlerr, sizeof s->ctlerr);
  if (rc == -2 && !s->ctlfail) { s->ctlfail = 1; s->ctlfail_t = t; }
  return rc;
}

int bd_sim_rhs(double t, N_Vector yv, N_Vector ydot, void *ud) {
  sim *s = ud;
  const double *y = N_VGetArrayPointer(yv);
  double *yd = N_VGetArrayPointer(ydot);
  const int N = s->N;
  if (s->modal) { /* modal hook: z', z''; no work/dissipation quadrature */
    bd_modal_instant mi;
    bd_modal_instant_at(s->m, t, t >= s->tseg_end ? -1 : +1, &mi);
    memcpy(yd, y + N, (size_t)N * sizeof(double));
    yd[2 * N] = yd[2 * N + 1] = 0.0;
    return bd_modal_accel(s->modal, &mi, y, y + N, yd + N) ? 1 : 0;
  }
  bd_instant in;
  if (s->m->controlled && !s->m->nbase) { /* control: l'' and the thrust from the state (docs/theory.md 12) */
    bd_control_out co;
    int rc = bd_sim_instant(s, t, y, side_at(s, t), &in, s->dw ? s->tmp : yd + N, &co);
    /* a controller that fails (rc -2) at a trial point: recoverable, CVODE
     * tries a shorter step; the run loop ends the run when it fails at a step
     * end, or keeps failing just ahead of one */
    if (rc || (s->dw && bd_dense_accel(s->m, s->dw, &in, y, y + N, yd + N))) return 1;
    memcpy(yd, y + N, (size_t)N * sizeof(double));
    bd_power(s->m, s->ws, s->obr, &in, y, &yd[2 * N], &yd[2 * N + 1]);
    yd[2 * N] += co.power;
    yd[2 * N + X_IMP] = v3_norm(co.thrust);
    if (s->m->feedback) { yd[2 * N + X_LEN] = y[2 * N + X_LEN + 1]; yd[2 * N + X_LEN + 1] = co.ldd; }
    return 0;
  }
  int rc;
  memcpy(yd, y + N, (size_t)N * sizeof(double)); /* q' = u */
  if (s->m->nbase) { /* a free base (docs/theory.md 13): u' and the base's rates */
    const int ob = xb_off(s);
    bd_instant_at_side(s->m, t, s->n, side_at(s, t), &in);
    bd_freebase_instant(s->m, y + ob, &in);
    if (s->m->controlled) { /* a controller's loads on B (docs/theory.md 13.10); no thrust: no impulse */
      bd_control_out co;
      rc = bd_control_free_accel(s->m, s->ctl, s->ws, &in, y, y + N, y + ob, s->dw ? s->tmp : yd + N,
                                 s->dw ? NULL : yd + ob, &co, s->ctlerr, sizeof s->ctlerr);
      if (rc == -2 && !s->ctlfail) { s->ctlfail = 1; s->ctlfail_t = t; }
      yd[2 * N + X_IMP] = 0.0;
      yd[2 * N + X_BW] = co.base_power;
      if (rc) return 1; /* recoverable at a trial point, as above */
    }
    if (s->dw) {
      double acc[6];
      bd_instant id = in; /* the controller's loads on B with it */
      rc = bd_dense_free_accel(s->m, s->dw, &id, y, y + N, yd + N, acc) ||
           (!s->m->controlled && bd_freebase_accel(s->m, s->ws, &in, y, y + N, y + ob, s->tmp, NULL, NULL)); /* root wrench */
      if (!rc) bd_freebase_rates(s->m, y + ob, acc, yd + ob);
    } else if (!s->m->controlled) {
      rc = bd_freebase_accel(s->m, s->ws, &in, y, y + N, y + ob, yd + N, yd + ob, NULL);
    }
  } else {
    instant(s, t, &in);
    rc = s->dw ? bd_dense_accel(s->m, s->dw, &in, y, y + N, yd + N) ||
                     bd_ordern_accel(s->m, s->ws, &in, y, y + N, NULL, NULL) /* root wrench */
               : bd_ordern_accel(s->m, s->ws, &in, y, y + N, NULL, yd + N);
  }
  if (rc) { s->lf.ok = 0; return 1; } /* recoverable: CVODE retries with a smaller step */
  /* W_in' and D' (docs/theory.md, Energy) from the root wrench of this pass */
  bd_power(s->m, s->ws, s->obr, &in, y, &yd[2 * N], &yd[2 * N + 1]);
  /* kept for the observation at the step end (step_end_loads) */
  s->lf.t = t;
  s->lf.N = N;
  s->lf.in = in;
  memcpy(s->lf.y, y, 2 * (size_t)N * sizeof(double));
  memcpy(s->lf.cs, s->ws->cs, 2 * (size_t)N * sizeof(double));
  v3_copy(s->lf.F, s->ws->root_force);
  v3_copy(s->lf.M, s->ws->root_moment);
  s->lf.ok = 1;
  return 0;
}

/* d(t) - L (extrusion: a link comes out) or d(t) (retraction: one goes in) */
static int roots(double t, N_Vector yv, double *g, void *ud) {
  sim *s = ud;
  double l;
  if (s->m->feedback) { /* both ways: d - L rising (a link comes out), d falling (one goes in) */
    double d = N_VGetArrayPointer(yv)[2 * s->N + X_LEN] - s->n * s->m->L;
    g[0] = d - s->m->L;
    g[1] = d;
    return 0;
  }
  bd_deploy_length(s->m, t, &l, NULL, NULL);
  double d = l - s->n * s->m->L;
  g[0] = s->m->dep.retract ? d : d - s->m->L;
  return 0;
}

/* Preconditioner (docs/theory.md, Integration): J ~ [[0, I], [-M^-1 K, -M^-1 C]];
 * (I - gamma J)^-1 by one articulated-body factorization with armature
 * D = gamma C + gamma^2 K, O(N). */
static int psetup(double t, N_Vector yv, N_Vector fy, int jok, int *jcur, double gamma, void *ud) {
  (void)fy; (void)jok;
  sim *s = ud;
  const double *y = N_VGetArrayPointer(yv);
  bd_instant in;
  kin_instant(s, t, s->n, xlen(s, y), side_at(s, t), &in); /* the mass matrix: no l'', no thrust */
  for (int k = 0; k < s->N; k++) {
    double kk = bd_joint_stiffness(s->m, &in, k);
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
  for (int i = 2 * N; i < 2 * N + nx_of(s); i++) z[i] = b[i]; /* W_in, D, impulse, l, l': identity */
  return 0;
}

static void errh(int code, const char *module, const char *function, char *msg, void *ud) {
  sim *s = ud;
  if (code < 0) snprintf(s->cverr, sizeof s->cverr, "%s: %s: %s", module, function, msg);
}

int bd_sim_ode_dky(const sim *s, double t, int k, N_Vector v) {
  return s->ark ? ARKStepGetDky(s->cv, t, k, v) : CVodeGetDky(s->cv, t, k, v);
}

long bd_sim_ode_nsteps(const sim *s) {
  long v = 0;
  if (s->cv && (s->ark ? ARKStepGetNumSteps(s->cv, &v) : CVodeGetNumSteps(s->cv, &v))) v = 0;
  return v;
}

int bd_sim_ode_step(sim *s, double tstop, double *tret) {
  if (s->ark) {
    ARKStepSetStopTime(s->cv, tstop);
    return ARKStepEvolve(s->cv, tstop, s->yv, tret, ARK_ONE_STEP);
  }
  CVodeSetStopTime(s->cv, tstop);
  return CVode(s->cv, tstop, s->yv, tret, CV_ONE_STEP);
}

int bd_sim_ode_rootinfo(const sim *s, int *found) {
  return s->ark ? ARKStepGetRootInfo(s->cv, found) : CVodeGetRootInfo(s->cv, found);
}

static int ode_reinit(sim *s, double t) {
  return s->ark ? ARKStepReInit(s->cv, NULL, bd_sim_rhs, t, s->yv) : CVodeReInit(s->cv, t, s->yv);
}

static void collect_stats_ark(sim *s) {
  long v = 0, w = 0;
  if (ARKStepGetNumSteps(s->cv, &v) == ARK_SUCCESS) s->st.steps += v;
  if (ARKStepGetNumRhsEvals(s->cv, &w, &v) == ARK_SUCCESS) s->st.rhs_evals += v + w;
  if (ARKStepGetNumNonlinSolvIters(s->cv, &v) == ARK_SUCCESS) s->st.nonlin_iters += v;
  if (ARKStepGetNumNonlinSolvConvFails(s->cv, &v) == ARK_SUCCESS) s->st.nonlin_fails += v;
  if (ARKStepGetNumErrTestFails(s->cv, &v) == ARK_SUCCESS) s->st.err_fails += v;
  if (ARKStepGetNumLinIters(s->cv, &v) == ARK_SUCCESS) s->st.lin_iters += v;
  if (ARKStepGetNumJacEvals(s->cv, &v) == ARK_SUCCESS) s->st.jac_evals += v;
  if (ARKStepGetNumPrecEvals(s->cv, &v) == ARK_SUCCESS) s->st.prec_setups += v;
  if (ARKStepGetNumPrecSolves(s->cv, &v) == ARK_SUCCESS) s->st.prec_solves += v;
  if (ARKStepGetNumLinRhsEvals(s->cv, &v) == ARK_SUCCESS) s->st.rhs_evals += v;
}

void bd_sim_collect_stats(sim *s) {
  if (!s->cv) return;
  if (s->ark) { collect_stats_ark(s); return; }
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

void bd_sim_solver_free(sim *s) {
  bd_sim_collect_stats(s);
  if (s->cv) { if (s->ark) ARKStepFree(&s->cv); else CVodeFree(&s->cv); }
  if (s->LS) SUNLinSolFree(s->LS);
  if (s->A) SUNMatDestroy(s->A);
  if (s->NLS) SUNNonlinSolFree(s->NLS);
  if (s->yv) N_VDestroy(s->yv);
  if (s->vtmp) N_VDestroy(s->vtmp);
  if (s->vtmp2) N_VDestroy(s->vtmp2);
  s->cv = NULL;
  s->LS = NULL;
  s->A = NULL;
  s->NLS = NULL;
  s->yv = s->vtmp = s->vtmp2 = NULL;
}

/* Does the current phase end in an event the root function finds?  Not in
 * the final phase, nor before an extrusion's last link, which comes out at
 * t_stop (the root function only touches zero there). */
static int phase_has_root(const sim *s) {
  const bd_model *m = s->m;
  if (!m->deploying || s->modal) return 0; /* modal hook: l(t) is continuous, no events */
  if (m->feedback) return 2; /* both ways, as the law moves l */
  if (m->dep.retract) return s->n > s->nfinal;
  return s->n < s->nfinal - (m->end_event ? 1 : 0);
}

/* The energy scale of the work integrals' error test, from the model alone
 * (so a restart, or a plugin that is the built-in law, steps the same): what
 * the prescribed motion can give the beam, 1/2 m V^2 + m |g| l, V the largest
 * |w_B| l + |l'| + |v_O| at 64 instants from the deployment's start to the
 * end (a feedback deployment: at its longest length).  0 where nothing moves
 * the beam (a free release): the integrals then stay outside the error test. */
double bd_sim_energy_scale(const bd_model *m) {
  double mt = 0, ext = 0, V = 0, g = v3_norm(m->gravity);
  for (int k = 0; k < m->nmax; k++) {
    mt += m->mass[k];
    if (!m->dpj) ext += v3_norm(&m->r1[3 * k]) + v3_norm(&m->r2[3 * k]);
  }
  if (m->dpj) ext = m->feedback ? m->dep.max_length : m->nlinks * m->L;
  double t0 = m->t_start, t1 = m->t_end >= t0 ? m->t_end : t0;
  for (int i = 0; i <= 64; i++) {
    double t = t0 + (t1 - t0) * i / 64.0, l = ext, ld = 0;
    bd_instant in;
    if (m->feedback) {
      bd_instant_fill(m, t, m->nlinks, 0.0, 0.0, 0.0, &in);
    } else {
      bd_instant_at(m, t, m->deploying ? bd_deploy_links_at(m, t) : m->nlinks, &in);
      if (m->dpj) l = in.n * m->L + in.d;
      ld = fabs(in.dd);
    }
    double v = v3_norm(in.w) * l + ld + v3_norm(in.vO);
    if (v > V) V = v;
  }
  return 0.5 * mt * V * V + mt * g * ext;
}

/* The smooth root's two joints (docs/theory.md 5.4) have compliances from
 * eps L/EI to 1.5 L/EI: the joint born or dying at the exit carries the
 * exit's moment M at the angle M c (2e-5 rad on the WISP boom), below any
 * angle tolerance a user would give, and an error dq there is an error k dq
 * in the root moment and the base force.  Their angles' absolute tolerances
 * are scaled by c / (L/EI) (at most 1), so that every spring's moment is
 * tested alike, to atol EI/L; the rates, and the interior joints, keep
 * run.atol.  Measured on the WISP retraction, L = 2.5 m, bdf2-pgmres at
 * rtol = atol = 1e-6, t <= 200 s: the largest base force 2.67 N before (at
 * t = 70.60 s, as the first dying joint stiffens) and 1.3715 N after, for
 * 1.3685 N at rtol 1e-11; the converged extrusion case takes 4% more steps.
 * (Scaling the rates too costs that case 4x the steps; scaling by sqrt(c)
 * leaves 2.18 N.) */
static void root_weights(const sim *s, const double *yy, double *ww) {
  const bd_model *m = s->m;
  if (!m->smooth || !m->dpj || !(m->EI > 0) || s->n < 1) return;
  double t;
  if ((s->ark ? ARKStepGetCurrentTime(s->cv, &t) : CVodeGetCurrentTime(s->cv, &t)) != 0) return;
  bd_instant in;
  kin_instant(s, t, s->n, xlen(s, yy), side_at(s, t), &in);
  const double k[2] = {in.kroot, in.knext}, rt = m->run.rtol, at = m->run.atol;
  for (int j = 0; j < 2 && s->n - j >= 1; j++) { /* joint n - j: link n - j's hinges */
    double c = fmin(1.0, m->k1 / k[j]);
    if (!(c < 1.0)) continue;
    for (int i = (s->n - 1 - j) * m->dpj; i < (s->n - j) * m->dpj; i++) ww[i] = 1.0 / (rt * fabs(yy[i]) + at * c);
  }
}

/* The solver's error weights: the state's 1/(rtol |y| + atol); W_in and D
 * with the absolute part rtol times the energy scale alone, so their test
 * does not depend on what they have summed since the solver was built; the
 * thrust's impulse (and W_in, D where no energy scale) a vanishing weight. */
static int ewt_fn(N_Vector y, N_Vector w, void *ud) {
  const sim *s = ud;
  const double *yy = N_VGetArrayPointer(y), rt = s->m->run.rtol, at = s->m->run.atol;
  double *ww = N_VGetArrayPointer(w);
  const int n2 = 2 * s->N, nq = nquad_of(s), ny = ny_of(s);
  for (int i = 0; i < ny; i++) {
    if (i >= n2 && i < n2 + nq) /* outside the test: a vanishing weight (GMRES scales by the weights: not 0) */
      ww[i] = (i < n2 + 2 && s->wscale > 0) ? 1.0 / (rt * s->wscale) : 1.0 / (rt * fabs(yy[i]) + 1e300);
    else ww[i] = 1.0 / (rt * fabs(yy[i]) + at); /* q, u; l, l' of a feedback deployment */
  }
  root_weights(s, yy, ww);
  return 0;
}

/* GMRES for the current build: preconditioned (the order-n preconditioner)
 * or not.  Its Krylov basis (maxl + 1 vectors of 2N + 2) was the largest
 * per-link buffer of a run (docs/performance.md, Large chains).  With the
 * preconditioner, the exact (I - gamma J)^-1 of the stiffness and damping
 * part of J, GMRES takes about one iteration per Newton iteration (1.0 to
 * 1.6 on the shipped cases, at most 5 in any solve there), but a 1e5-link
 * boom needs more in some solves (bench_large: planar, a basis of 5 took
 * 309 steps where 30 took 237; spatial, 10 took 254 where 30 and 15 took
 * 262, the same tip): a basis of 15, restarted once, keeps the budget of 30
 * iterations a solve had.  Without it, a basis of 30. */
static SUNLinearSolver gmres(sim *s, int preconditioned) {
  SUNLinearSolver LS = SUNLinSol_SPGMR(s->yv, preconditioned ? SUN_PREC_LEFT : SUN_PREC_NONE,
                                       preconditioned ? 15 : 30, s->ctx);
  if (LS && preconditioned && SUNLinSol_SPGMRSetMaxRestarts(LS, 1) != SUNLS_SUCCESS) {
    SUNLinSolFree(LS);
    return NULL;
  }
  return LS;
}

/* (Re)build CVODE for the current size at time t from s->y. */
int bd_sim_solver_build(sim *s, double t) {
  const bd_model *m = s->m;
  const bd_run_spec *r = &m->run;
  bd_sim_solver_free(s);
  int ny = ny_of(s);
  s->yv = N_VNew_Serial(ny, s->ctx);
  s->vtmp = N_VNew_Serial(ny, s->ctx);
  s->vtmp2 = N_VNew_Serial(ny, s->ctx);
  if (!s->yv || !s->vtmp || !s->vtmp2) return -1;
  load_solver_vector(s);
  /* the error weights (ewt_fn): the state's absolute tolerance run.atol; W_in
   * and D are error-tested on the energy scale (docs/theory.md 8.4), so their
   * error follows the tolerance, not the step count */
  /* fused vector operations: CVODE's linear combinations in one pass (its
   * work vectors are cloned from yv) */
  if (N_VEnableFusedOps_Serial(s->yv, SUNTRUE)) return -1;
  /* and the library's hot vector operations compiled optimized (nvfast.c) */
  if (bd_nvector_fast_ops(s->yv) || bd_nvector_fast_ops(s->vtmp) || bd_nvector_fast_ops(s->vtmp2)) return -1;
  s->ark = r->solver == BD_SOLVER_ESDIRK3_PGMRES;
  if (s->ark) { /* ARKStep, the whole right-hand side implicit */
    s->cv = ARKStepCreate(NULL, bd_sim_rhs, t, s->yv, s->ctx);
    if (!s->cv) return -1;
    ARKStepSetErrHandlerFn(s->cv, errh, s);
    ARKStepSetUserData(s->cv, s);
    if (ARKStepSetTableNum(s->cv, ARKODE_ESDIRK324L2SA_4_2_3, ARKODE_ERK_NONE) != ARK_SUCCESS) return -1;
    if (ARKStepWFtolerances(s->cv, ewt_fn) != ARK_SUCCESS) return -1;
    ARKStepSetMaxNumSteps(s->cv, r->max_steps);
    if (r->max_step > 0) ARKStepSetMaxStep(s->cv, r->max_step);
    /* modal hook: no order-n preconditioner for the modal coordinates */
    s->LS = gmres(s, !s->modal);
    if (!s->LS || ARKStepSetLinearSolver(s->cv, s->LS, NULL) != ARK_SUCCESS) return -1;
    if (!s->modal && ARKStepSetPreconditioner(s->cv, psetup, psolve) != ARK_SUCCESS) return -1;
    if (phase_has_root(s)) {
      int nr = phase_has_root(s), dir[2] = {m->dep.retract ? -1 : 1, -1};
      if (ARKStepRootInit(s->cv, nr, roots) != ARK_SUCCESS) return -1;
      ARKStepSetRootDirection(s->cv, dir);
      ARKStepSetNoInactiveRootWarn(s->cv);
    }
    s->qvalid = 1;
    s->st.reinits++;
    return 0;
  }
  s->cv = CVodeCreate(r->solver == BD_SOLVER_ADAMS ? CV_ADAMS : CV_BDF, s->ctx);
  if (!s->cv) return -1;
  CVodeSetErrHandlerFn(s->cv, errh, s);
  bd_solver_kind sk = r->solver;
  if (s->modal && sk == BD_SOLVER_BDF_PGMRES) sk = BD_SOLVER_BDF_DENSE; /* modal hook: no order-n preconditioner */
  /* order <= 2: A-stable on the undamped joint modes (docs/user-guide.md,
   * Solvers); set before CVodeInit, which allocates the history for the
   * largest order: 3 Nordsieck vectors instead of 6 */
  if (sk == BD_SOLVER_BDF2_PGMRES && CVodeSetMaxOrd(s->cv, 2) != CV_SUCCESS) return -1;
  if (CVodeInit(s->cv, bd_sim_rhs, t, s->yv) != CV_SUCCESS) return -1;
  CVodeSetUserData(s->cv, s);
  if (CVodeWFtolerances(s->cv, ewt_fn) != CV_SUCCESS) return -1;
  CVodeSetMaxNumSteps(s->cv, r->max_steps);
  if (r->max_step > 0) CVodeSetMaxStep(s->cv, r->max_step);
  switch (sk) {
  case BD_SOLVER_BDF_DENSE:
    s->A = SUNDenseMatrix(ny, ny, s->ctx);
    s->LS = SUNLinSol_Dense(s->yv, s->A, s->ctx);
    if (!s->A || !s->LS || CVodeSetLinearSolver(s->cv, s->LS, s->A) != CV_SUCCESS) return -1;
    break;
  case BD_SOLVER_BDF_GMRES:
  case BD_SOLVER_BDF2_PGMRES:
  case BD_SOLVER_BDF_PGMRES: {
    /* modal hook: no order-n preconditioner for the modal coordinates */
    int pre = sk != BD_SOLVER_BDF_GMRES && !s->modal;
    s->LS = gmres(s, pre);
    if (!s->LS || CVodeSetLinearSolver(s->cv, s->LS, NULL) != CV_SUCCESS) return -1;
    if (pre && CVodeSetPreconditioner(s->cv, psetup, psolve) != CV_SUCCESS) return -1;
    break;
  }
  case BD_SOLVER_AUTO: /* resolved by bd_model_compile */
  case BD_SOLVER_ESDIRK3_PGMRES: /* ARKStep, above */
  case BD_SOLVER_ADAMS:
    s->NLS = SUNNonlinSol_FixedPoint(s->yv, 0, s->ctx);
    if (!s->NLS || CVodeSetNonlinearSolver(s->cv, s->NLS) != CV_SUCCESS) return -1;
    break;
  }
  if (phase_has_root(s)) {
    int nr = phase_has_root(s), dir[2] = {m->dep.retract ? -1 : 1, -1};
    if (CVodeRootInit(s->cv, nr, roots) != CV_SUCCESS) return -1;
    CVodeSetRootDirection(s->cv, dir);
    CVodeSetNoInactiveRootWarn(s->cv);
  }
  s->qvalid = 1;
  s->st.reinits++;
  return 0;
}

/* A corner of the prescribed motion with the same chain: restart CVODE's
 * history there (state and work carried over). */
int bd_sim_solver_restart(sim *s, double t) {
  load_solver_vector(s);
  bd_sim_collect_stats(s); /* a re-init zeroes the solver's counters */
  if (ode_reinit(s, t) != CV_SUCCESS) return -1;
  s->qvalid = 1;
  s->st.reinits++;
  return 0;
}

/* Work and dissipation at t: from the solver's last step end (interp = 0) or
 * its interpolant at t (interp = 1). */
void bd_sim_quad_at(sim *s, double t, int interp, double *W, double *D, double *I) {
  *W = s->W0;
  *D = s->D0;
  *I = s->I0;
  if (!s->qvalid || !s->cv) return;
  const double *v;
  if (interp) {
    if (bd_sim_ode_dky(s, t, 0, s->vtmp) != CV_SUCCESS) return;
    v = N_VGetArrayPointer(s->vtmp);
  } else {
    v = N_VGetArrayPointer(s->yv);
  }
  *W += v[2 * s->N];
  *D += v[2 * s->N + 1];
  if (s->m->controlled) *I += v[2 * s->N + X_IMP];
}

double bd_sim_base_work_at(sim *s, double t, int interp) {
  if (!s->m->controlled || !s->m->nbase || !s->qvalid || !s->cv) return s->BW0;
  if (!interp) return s->BW0 + N_VGetArrayPointer(s->yv)[2 * s->N + X_BW];
  if (bd_sim_ode_dky(s, t, 0, s->vtmp) != CV_SUCCESS) return s->BW0;
  return s->BW0 + N_VGetArrayPointer(s->vtmp)[2 * s->N + X_BW];
}

/* Before a rebuild or re-init at t: fold the quadrature into W0, D0. */
void bd_sim_quad_fold(sim *s, double t) {
  double W, D, I;
  s->BW0 = bd_sim_base_work_at(s, t, 0);
  bd_sim_quad_at(s, t, 0, &W, &D, &I);
  s->W0 = W;
  s->D0 = D;
  s->I0 = I;
  s->qvalid = 0;
}
