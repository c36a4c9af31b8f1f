/* The run of a tree (docs/theory.md 13.9): B and its K booms under CVODE.
 * The right-hand side is bd_tree_accel (q' = u, and a free B's rates), with
 * the work the booms' exits do on them and the dissipation as two more
 * components (the energy balance, 8.4).  Each boom's link events are root
 * functions on its own d (5.2): an extrusion enters the new link with the
 * smooth root's birth angles (5.4), a retraction remaps that boom alone
 * (Eqs. 22-25, KLU); the other booms' parts of the state are kept.  After an
 * event a free B's velocities give the system's momenta back (13.6), and the
 * solver is rebuilt for the new length (SUNDIALS 6 cannot resize).  The
 * corners of every boom's motion are stop times with a re-init. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "freebase.h"
#include "linalg.h"
#include "sim.h"
#include "treerun.h"

void bd_trun_instants(const trun *R, double t, int side, bd_instant *in) {
  for (int k = 0; k < R->K; k++) bd_instant_at_side(R->T->boom[k], t, R->n[k], side, &in[k]);
  if (R->T->free) return;
  /* B's prescribed motion: boom 1's at O (every boom carries the case's base:), then each exit's (13.9a) */
  bd_instant b;
  bd_instant_at_side(R->m0, t, R->n[0], side, &b);
  for (int k = 0; k < R->K; k++) bd_tree_boom_instant(R->T, k, b.w, b.vO, b.alpha, b.aO, &in[k]);
}

/* ydot = [q_k' = u_k, u_k' boom after boom, xb', W_in', D'] */
static int rhs(double t, N_Vector yv, N_Vector ydv, void *ud) {
  trun *R = ud;
  const double *y = N_VGetArrayPointer(yv);
  double *yd = N_VGetArrayPointer(ydv), acc[6], P = 0, D = 0;
  bd_instant in[BD_TREE_MAX];
  bd_trun_instants(R, t, trun_side(R, t), in);
  if (bd_tree_accel(R->T, R->W, in, y, R->ud, acc)) return 1; /* recoverable: a shorter step */
  for (int k = 0, off = 0, uo = 0; k < R->K; off += 2 * R->N[k], uo += R->N[k], k++) {
    const int N = R->N[k];
    double pk, dk;
    memcpy(yd + off, y + off + N, (size_t)N * sizeof(double));
    memcpy(yd + off + N, R->ud + uo, (size_t)N * sizeof(double));
    /* the work of boom k's exit on it: in[k] holds its full base motion, ws[k] the pass's root wrench */
    bd_power(R->T->boom[k], R->W->ws[k], R->obr[k], &in[k], y + off, &pk, &dk);
    P += pk;
    D += dk;
  }
  if (R->nb) bd_tree_rates(R->T, y + 2 * R->Nt, acc, yd + 2 * R->Nt);
  yd[2 * R->Nt + R->nb] = P;
  yd[2 * R->Nt + R->nb + 1] = D;
  return 0;
}

/* boom k's phase ends in an event its root function finds (solver.c's phase_has_root) */
static int has_root(const trun *R, int k) {
  const bd_model *m = R->T->boom[k];
  if (!m->deploying) return 0;
  if (m->dep.retract) return R->n[k] > R->nfinal[k];
  return R->n[k] < R->nfinal[k] - (m->end_event ? 1 : 0);
}

/* d_k - L (a link comes out) or d_k (one goes in), each boom on its own d */
static int roots(double t, N_Vector yv, double *g, void *ud) {
  (void)yv;
  const trun *R = ud;
  for (int i = 0; i < R->nroot; i++) {
    const int k = R->rootk[i];
    const bd_model *m = R->T->boom[k];
    double l;
    bd_deploy_length(m, t, &l, NULL, NULL);
    double d = l - R->n[k] * m->L;
    g[i] = m->dep.retract ? d : d - m->L;
  }
  return 0;
}

/* The error weights: q, u, xb by rtol |y| + atol; W_in and D on the energy
 * scale (rtol times it), as the single beam's (solver.c), or outside the
 * test when nothing gives a scale. */
static int ewt(N_Vector yv, N_Vector wv, void *ud) {
  const trun *R = ud;
  const double *y = N_VGetArrayPointer(yv);
  double *w = N_VGetArrayPointer(wv);
  const int nx = 2 * R->Nt + R->nb, ny = trun_ny(R);
  for (int i = 0; i < nx; i++) w[i] = 1.0 / (R->rtol * fabs(y[i]) + R->atol);
  for (int i = nx; i < ny; i++) w[i] = R->wscale > 0 ? 1.0 / (R->rtol * R->wscale) : 1.0 / (R->rtol * fabs(y[i]) + 1e300);
  /* each boom's smooth-root joints n and n - 1 (compliance eps L/EI .. 1.5 L/EI): their angles' atol scaled by
   * c = k1 / k, so that every spring's moment is tested alike (solver.c, root_weights) */
  double t;
  if (!R->cv || CVodeGetCurrentTime(R->cv, &t) != CV_SUCCESS) return 0;
  for (int k = 0, off = 0; k < R->K; off += 2 * R->N[k], k++) {
    const bd_model *m = R->T->boom[k];
    if (!m->smooth || !(m->EI > 0) || R->n[k] < 1) continue;
    bd_instant in;
    bd_instant_at_side(m, t, R->n[k], trun_side(R, t), &in);
    const double kk[2] = {in.kroot, in.knext};
    for (int j = 0; j < 2 && R->n[k] - j >= 1; j++) {
      double c = fmin(1.0, m->k1 / kk[j]);
      if (!(c < 1.0)) continue;
      for (int i = (R->n[k] - 1 - j) * m->dpj; i < (R->n[k] - j) * m->dpj; i++)
        w[off + i] = 1.0 / (R->rtol * fabs(y[off + i]) + R->atol * c);
    }
  }
  return 0;
}

/* The preconditioner (docs/theory.md 7.3, solver.c's) boom by boom: J ~
 * [[0, I], [-M^-1 K, -M^-1 C]] with each boom's M at its base held (its
 * coupling through a free B left to GMRES), (I - gamma J)^-1 by one
 * articulated-body factorization per boom with armature D = gamma C +
 * gamma^2 K; B's state and the integrals: identity. */
static int psetup(double t, N_Vector yv, N_Vector fy, int jok, int *jcur, double gamma, void *ud) {
  (void)fy; (void)jok;
  trun *R = ud;
  const double *y = N_VGetArrayPointer(yv);
  for (int k = 0, off = 0, uo = 0; k < R->K; off += 2 * R->N[k], uo += R->N[k], k++) {
    const bd_model *m = R->T->boom[k];
    bd_instant in;
    bd_instant_at_side(m, t, R->n[k], trun_side(R, t), &in); /* the mass matrix: q and the chain alone */
    for (int i = 0; i < R->N[k]; i++) {
      double kk = bd_joint_stiffness(m, &in, i);
      R->kd[uo + i] = kk;
      R->arm[uo + i] = gamma * (m->damp[i] + m->beta * kk) + gamma * gamma * kk;
    }
    if (bd_ordern_factor(m, R->wp[k], &in, y + off, R->arm + uo)) return 1;
  }
  R->gamma = gamma;
  *jcur = 1;
  return 0;
}

static int psolve(double t, N_Vector yv, N_Vector fy, N_Vector rv, N_Vector zv, double gamma, double delta, int lr,
                  void *ud) {
  (void)t; (void)yv; (void)fy; (void)gamma; (void)delta; (void)lr; /* the factors are for R->gamma */
  trun *R = ud;
  const double *b = N_VGetArrayPointer(rv), g = R->gamma;
  double *z = N_VGetArrayPointer(zv);
  for (int k = 0, off = 0, uo = 0; k < R->K; off += 2 * R->N[k], uo += R->N[k], k++) {
    const int N = R->N[k];
    const double *bk = b + off;
    double *zk = z + off;
    /* x_u = b_u - (M + D)^-1 (D b_u + gamma K b_q),  x_q = b_q + gamma x_u */
    for (int i = 0; i < N; i++) R->ptmp[i] = R->arm[uo + i] * bk[N + i] + g * R->kd[uo + i] * bk[i];
    bd_ordern_solve(R->T->boom[k], R->wp[k], N, R->ptmp, zk + N);
    for (int i = 0; i < N; i++) {
      zk[N + i] = bk[N + i] - zk[N + i];
      zk[i] = bk[i] + g * zk[N + i];
    }
  }
  for (int i = 2 * R->Nt; i < trun_ny(R); i++) z[i] = b[i];
  return 0;
}

static void errh(int code, const char *module, const char *function, char *msg, void *ud) {
  trun *R = ud;
  if (code < 0) snprintf(R->cverr, sizeof R->cverr, "%s: %s: %s", module, function, msg);
}

static void collect_stats(trun *R) {
  long v = 0;
  if (!R->cv) return;
  if (CVodeGetNumSteps(R->cv, &v) == CV_SUCCESS) R->steps += v;
  if (CVodeGetNumRhsEvals(R->cv, &v) == CV_SUCCESS) R->rhs_evals += v;
  if (R->LS && CVodeGetNumLinRhsEvals(R->cv, &v) == CV_SUCCESS) R->rhs_evals += v;
}

static void solver_free(trun *R) {
  collect_stats(R);
  if (R->cv) CVodeFree(&R->cv);
  if (R->LS) SUNLinSolFree(R->LS);
  if (R->A) SUNMatDestroy(R->A);
  if (R->NLS) SUNNonlinSolFree(R->NLS);
  if (R->yv) N_VDestroy(R->yv);
  if (R->vtmp) N_VDestroy(R->vtmp);
  R->cv = NULL;
  R->LS = NULL;
  R->A = NULL;
  R->NLS = NULL;
  R->yv = R->vtmp = NULL;
}

/* W_in and D at t: folded ones plus the solver's since its build (interp: at t by its interpolant) */
static void quad_at(const trun *R, const double *y, double *W, double *D) {
  *W = R->W0 + (y ? y[2 * R->Nt + R->nb] : 0.0);
  *D = R->D0 + (y ? y[2 * R->Nt + R->nb + 1] : 0.0);
}

/* before a build or re-init: the integrals so far into W0, D0, and R->y's zeroed */
static void quad_fold(trun *R) {
  double W, D;
  quad_at(R, R->y, &W, &D);
  R->W0 = W;
  R->D0 = D;
  R->y[2 * R->Nt + R->nb] = R->y[2 * R->Nt + R->nb + 1] = 0.0;
}

/* (Re)build CVODE for the current chains at t from R->y (its integrals folded). */
static int solver_build(trun *R, double t) {
  solver_free(R);
  const int ny = trun_ny(R);
  R->yv = N_VNew_Serial(ny, R->ctx);
  R->vtmp = N_VNew_Serial(ny, R->ctx);
  if (!R->yv || !R->vtmp) return -1;
  memcpy(N_VGetArrayPointer(R->yv), R->y, (size_t)ny * sizeof(double));
  if (!(R->cv = CVodeCreate(R->lmm, R->ctx))) return -1;
  CVodeSetErrHandlerFn(R->cv, errh, R);
  if (R->maxord && CVodeSetMaxOrd(R->cv, R->maxord) != CV_SUCCESS) return -1;
  if (CVodeInit(R->cv, rhs, t, R->yv) != CV_SUCCESS) return -1;
  CVodeSetUserData(R->cv, R);
  if (CVodeWFtolerances(R->cv, ewt) != CV_SUCCESS) return -1;
  CVodeSetMaxNumSteps(R->cv, R->m0->run.max_steps);
  if (R->m0->run.max_step > 0) CVodeSetMaxStep(R->cv, R->m0->run.max_step);
  if (R->linsol == 0) {
    R->NLS = SUNNonlinSol_FixedPoint(R->yv, 0, R->ctx);
    if (!R->NLS || CVodeSetNonlinearSolver(R->cv, R->NLS) != CV_SUCCESS) return -1;
  } else if (R->linsol == 1) { /* dense direct, difference-quotient Jacobian */
    R->A = SUNDenseMatrix(ny, ny, R->ctx);
    R->LS = R->A ? SUNLinSol_Dense(R->yv, R->A, R->ctx) : NULL;
    if (!R->LS || CVodeSetLinearSolver(R->cv, R->LS, R->A) != CV_SUCCESS) return -1;
  } else if (R->linsol == 2) {
    R->LS = SUNLinSol_SPGMR(R->yv, SUN_PREC_NONE, 30, R->ctx);
    if (!R->LS || CVodeSetLinearSolver(R->cv, R->LS, NULL) != CV_SUCCESS) return -1;
  } else { /* preconditioned: a basis of 15, restarted once (solver.c's gmres) */
    R->LS = SUNLinSol_SPGMR(R->yv, SUN_PREC_LEFT, 15, R->ctx);
    if (!R->LS || SUNLinSol_SPGMRSetMaxRestarts(R->LS, 1) != SUNLS_SUCCESS ||
        CVodeSetLinearSolver(R->cv, R->LS, NULL) != CV_SUCCESS || CVodeSetPreconditioner(R->cv, psetup, psolve) != CV_SUCCESS)
      return -1;
  }
  int dir[BD_TREE_MAX];
  R->nroot = 0;
  for (int k = 0; k < R->K; k++)
    if (has_root(R, k)) {
      dir[R->nroot] = R->T->boom[k]->dep.retract ? -1 : 1;
      R->rootk[R->nroot++] = k;
    }
  if (R->nroot) {
    if (CVodeRootInit(R->cv, R->nroot, roots) != CV_SUCCESS) return -1;
    CVodeSetRootDirection(R->cv, dir);
    CVodeSetNoInactiveRootWarn(R->cv);
  }
  return 0;
}

static int solver_restart(trun *R, double t) {
  memcpy(N_VGetArrayPointer(R->yv), R->y, (size_t)trun_ny(R) * sizeof(double));
  collect_stats(R); /* a re-init zeroes the counters */
  return CVodeReInit(R->cv, t, R->yv) == CV_SUCCESS ? 0 : -1;
}

/* run.solver as a tree takes it: Adams (fixed point); BDF with a dense
 * direct solver, unpreconditioned GMRES, or GMRES with each boom's order-n
 * preconditioner (bdf-pgmres; bdf2-pgmres, what `auto` gives at loose
 * tolerances, with the order capped at 2).  ARKStep's esdirk3 is refused
 * (docs/theory.md 13.9).  0, or -1 with err. */
static int pick_solver(trun *R, char *err, size_t errlen) {
  const bd_solver_kind k = R->m0->run.solver;
  R->maxord = 0;
  switch (k) {
  case BD_SOLVER_ADAMS: R->lmm = CV_ADAMS; R->linsol = 0; break;
  case BD_SOLVER_BDF_DENSE: R->lmm = CV_BDF; R->linsol = 1; break;
  case BD_SOLVER_BDF_GMRES: R->lmm = CV_BDF; R->linsol = 2; break;
  case BD_SOLVER_BDF_PGMRES: R->lmm = CV_BDF; R->linsol = 3; break;
  case BD_SOLVER_BDF2_PGMRES: R->lmm = CV_BDF; R->linsol = 3; R->maxord = 2; break;
  default:
    snprintf(err, errlen, "run.solver: %s cannot run a tree (adams, bdf-dense, bdf-gmres, bdf-pgmres or "
             "bdf2-pgmres)", bd_solver_name(k));
    return -1;
  }
  snprintf(R->solver, sizeof R->solver, "%s", bd_solver_name(k));
  return 0;
}

/* What a tree run refuses: booms whose run: settings differ, a feedback
 * deployment, restarts.  0, or -1 with err. */
static int run_check(trun *R, char *err, size_t errlen) {
  const bd_tree *T = R->T;
  if (bd_tree_check(T, err, errlen)) return -1;
  const bd_run_spec *r0 = &R->m0->run;
  for (int k = 0; k < T->K; k++) {
    const bd_model *m = T->boom[k];
    const bd_run_spec *r = &m->run;
    const char *nm = R->name[k];
    if (r->rtol != r0->rtol || r->atol != r0->atol || r->solver != r0->solver ||
        r->output_interval != r0->output_interval || r->max_step != r0->max_step || m->t_run != R->m0->t_run) {
      snprintf(err, errlen, "tree: boom %s's run: settings differ from boom %s's (one run, one set)", nm, R->name[0]);
      return -1;
    }
    if (m->feedback) { snprintf(err, errlen, "tree: boom %s: a feedback deployment is not on a tree yet", nm); return -1; }
    if (m->state_file[0] || (m->run.t_start >= 0 && m->t_run > m->t_start)) {
      snprintf(err, errlen, "tree: boom %s: no restart of a tree yet (run.t_start, initial.state_file)", nm);
      return -1;
    }
    if (T->free && m->deploying && !(m->smooth && m->distributed)) {
      snprintf(err, errlen, "tree: boom %s: a deploying boom on a free B needs the smooth root and distributed mass "
               "(docs/theory.md 13.8)", nm);
      return -1;
    }
    for (int j = 0; j < k; j++)
      if (!strcmp(R->name[j], nm)) { snprintf(err, errlen, "tree: two booms named %s", nm); return -1; }
    for (const char *c = nm; *c; c++)
      if (!((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') || *c == '_')) {
        snprintf(err, errlen, "tree: boom name \"%s\": letters, digits and _ only", nm);
        return -1;
      }
  }
  if (!(R->t1 > R->t0)) {
    snprintf(err, errlen, "run.t_end (%g s) must be after the start (%g s)", R->t1, R->t0);
    return -1;
  }
  return pick_solver(R, err, errlen);
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* Buffers, the corners of every boom's motion, the initial chains and state. 0, or -1 (reason). */
static int run_alloc(trun *R, bd_tree_run_result *res) {
  const bd_tree *T = R->T;
  size_t ycap = 2, nmx = 1, usum = 1;
  int cap = 0;
  for (int k = 0; k < R->K; k++) {
    const bd_model *m = T->boom[k];
    ycap += 2 * (size_t)m->nmax;
    usum += (size_t)m->nmax;
    if (m->nmax > (int)nmx) nmx = (size_t)m->nmax;
    cap += 8 + (m->rot.kind == BD_ROT_TABLE ? m->rot.ntab : 0) + (m->deploying && m->dep.law == BD_DEPLOY_TABLE ? m->dep.ntab : 0);
  }
  ycap += 13;
  if (SUNContext_Create(NULL, &R->ctx)) { R->ctx = NULL; snprintf(res->reason, sizeof res->reason, "cannot create a SUNDIALS context"); return -1; }
  R->W = bd_tree_work_alloc(T);
  R->y = calloc(ycap, sizeof(double));
  R->ynew = calloc(ycap, sizeof(double));
  R->ud = calloc(usum, sizeof(double));
  R->work = calloc(18 * nmx, sizeof(double));
  R->bp = malloc((size_t)cap * sizeof(double));
  int ok = R->W && R->y && R->ynew && R->ud && R->work && R->bp;
  for (int k = 0; k < R->K && ok; k++) {
    const bd_model *m = T->boom[k];
    R->ob[k] = bd_observer_alloc(m->nmax);
    R->obr[k] = bd_observer_alloc(m->nmax);
    ok = R->ob[k] && R->obr[k];
    if (ok) { bd_observer_bind(R->ob[k], m); bd_observer_bind(R->obr[k], m); }
    if (ok && m->deploying && m->dep.retract) ok = (R->rm[k] = bd_remap_alloc(m)) != NULL;
    if (ok && R->linsol == 3) ok = (R->wp[k] = bd_work_alloc(m->nmax)) != NULL;
  }
  if (ok && R->linsol == 3) {
    R->arm = calloc(usum, sizeof(double));
    R->kd = calloc(usum, sizeof(double));
    R->ptmp = calloc(nmx, sizeof(double));
    ok = R->arm && R->kd && R->ptmp;
  }
  if (!ok) { snprintf(res->reason, sizeof res->reason, "out of memory"); return -1; }
  /* the corners: every boom's (a prescribed B's motion is in each), sorted */
  R->nbp = 0;
  for (int k = 0; k < R->K; k++)
    R->nbp += bd_motion_breakpoints(T->boom[k], R->t0, R->t1, R->bp + R->nbp, cap - R->nbp);
  qsort(R->bp, (size_t)R->nbp, sizeof(double), cmp_double);
  /* the chains at t0 (the event convention at a boundary), each boom's initial state */
  R->Nt = 0;
  for (int k = 0, off = 0; k < R->K; k++) {
    const bd_model *m = T->boom[k];
    R->n[k] = bd_deploy_links_at(m, R->t0);
    R->nfinal[k] = m->deploying ? bd_deploy_final_links(m) : R->n[k];
    R->N[k] = R->n[k] * m->dpj;
    for (int i = 0; i < R->N[k]; i++) { R->y[off + i] = m->q0[i]; R->y[off + R->N[k] + i] = m->u0[i]; }
    off += 2 * R->N[k];
    R->Nt += R->N[k];
  }
  double *xb = R->y + 2 * R->Nt;
  if (R->nb && R->o->xb0) memcpy(xb, R->o->xb0, (size_t)R->nb * sizeof(double));
  else if (R->nb && R->m0->nbase == R->nb) bd_freebase_initial(R->m0, xb);
  else if (R->nb == 13) xb[0] = 1.0;
  xb[R->nb] = xb[R->nb + 1] = 0.0;
  return 0;
}

static void run_free(trun *R) {
  solver_free(R);
  if (R->ctx) SUNContext_Free(&R->ctx);
  bd_tree_work_free(R->W);
  for (int k = 0; k < R->K; k++) {
    bd_observer_free(R->ob[k]);
    bd_observer_free(R->obr[k]);
    bd_remap_free(R->rm[k]);
    bd_work_free(R->wp[k]);
  }
  free(R->arm); free(R->kd); free(R->ptmp);
  free(R->y); free(R->ynew); free(R->ud); free(R->work); free(R->bp);
}

/* ---- events ---- */

/* offset of boom k's q in a state of the current chains */
static int boom_off(const trun *R, int k) {
  int off = 0;
  for (int j = 0; j < k; j++) off += 2 * R->N[j];
  return off;
}

/* R->ynew (boom k's part already there, Nn bodies) completed with the other
 * booms' parts and xb from R->y, then made the state */
static void splice(trun *R, int k, int Nn) {
  const int ob = boom_off(R, k), Nb = R->N[k], tail = 2 * R->Nt - ob - 2 * Nb + R->nb + 2;
  double *yn = R->ynew;
  memmove(yn + ob, yn, 2 * (size_t)Nn * sizeof(double));
  memcpy(yn, R->y, (size_t)ob * sizeof(double));
  memcpy(yn + ob + 2 * Nn, R->y + ob + 2 * Nb, (size_t)tail * sizeof(double));
  R->N[k] = Nn;
  R->Nt += Nn - Nb;
  memcpy(R->y, yn, (size_t)trun_ny(R) * sizeof(double));
}

/* a free B's momentum rows at xb (the tree's state R->y otherwise) */
static void tree_rows(void *ctx, const double *xb, double *f) {
  trun *R = ctx;
  double *x = R->y + 2 * R->Nt, keep[13], p[3], H[3], rG[3];
  bd_instant in[BD_TREE_MAX];
  memcpy(keep, x, (size_t)R->nb * sizeof(double));
  memcpy(x, xb, (size_t)R->nb * sizeof(double));
  bd_trun_instants(R, R->t_ev, +1, in);
  bd_tree_momentum(R->T, in, R->y, R->work, p, H, rG, NULL);
  memcpy(x, keep, (size_t)R->nb * sizeof(double));
  bd_fb_momentum_rows(R->T->planar, p, H, f);
}

/* A free B after an event at t (docs/theory.md 13.6): B's velocities that give
 * the momenta before it (R->pev, Hev) back; the quaternion renormalized. */
static void momenta_restore(trun *R, double t, int stop, double *dv, double *dw) {
  *dv = *dw = 0;
  if (!R->nb) return;
  double *xb = R->y + 2 * R->Nt;
  if (R->nb == 13) bd_fb_quat_unit(xb);
  R->t_ev = t; /* tree_rows' instants: t, after the event */
  if (bd_fb_conserve(R->T->planar, tree_rows, R, xb, R->pev, R->Hev, dv, dw) == 0) {
    R->dv_max[stop] = fmax(R->dv_max[stop], *dv);
    R->dw_max[stop] = fmax(R->dw_max[stop], *dw);
  }
}

/* Boom k's link event at t: +1 a link comes out, -1 one goes in.  0, or -1
 * with the reason (the remap cannot match). */
static int link_event(trun *R, bd_tree_run_result *res, double t, int k, int kind) {
  const bd_model *m = R->T->boom[k];
  const int nb = R->n[k], Nb = R->N[k], off = boom_off(R, k);
  double E0 = 0, E1 = 0, l, dv = 0, dw = 0, rp = NAN, rv = NAN;
  bd_deploy_length(m, t, &l, NULL, NULL);
  int eok = !bd_trun_energy(R, t, R->y, +1, &E0);
  if (R->nb) bd_trun_momenta(R, t, R->y, +1, R->pev, R->Hev, NULL);
  if (kind > 0) {
    const int Nn = (nb + 1) * m->dpj;
    bd_extrude_state(Nb, R->y + off, Nn, R->ynew);
    if (m->smooth) { /* the born joint from the pass before the event (5.4) */
      bd_instant in[BD_TREE_MAX];
      double acc[6];
      bd_trun_instants(R, t, +1, in);
      if (!bd_tree_accel(R->T, R->W, in, R->y, R->ud, acc))
        bd_birth_angles(m, &in[k], R->W->ws[k]->root_force, R->W->ws[k]->root_moment, Nb, Nn, R->ynew);
    }
    R->n[k]++;
    splice(R, k, Nn);
    R->ext[k]++;
  } else {
    bd_instant in[BD_TREE_MAX], in_new;
    char msg[256];
    if (nb <= 1) {
      snprintf(res->reason, sizeof res->reason, "t = %.9g s: boom %s: its last link would go in", t, R->name[k]);
      return -1;
    }
    bd_trun_instants(R, t, +1, in);
    if (R->nb) { /* B's velocities into the instants (the remap's kinematics) */
      double zero[3] = {0, 0, 0}, w[3], vO[3];
      const double *xb = R->y + 2 * R->Nt;
      bd_fb_velocity(R->T->planar, xb, w, vO);
      bd_tree_boom_instant(R->T, k, w, vO, zero, zero, &in[k]);
    }
    bd_instant_at_side(m, t, nb - 1, +1, &in_new); /* the chain after: d = L, B's motion as before */
    memcpy(in_new.w, in[k].w, sizeof in_new.w);
    memcpy(in_new.vO, in[k].vO, sizeof in_new.vO);
    memcpy(in_new.alpha, in[k].alpha, sizeof in_new.alpha);
    memcpy(in_new.aO, in[k].aO, sizeof in_new.aO);
    bd_instant_anchor(m, &in_new);
    if (bd_remap_retract(m, R->rm[k], &in[k], &in_new, R->y + off, R->ynew, &rp, &rv, msg, sizeof msg)) {
      snprintf(res->reason, sizeof res->reason, "t = %.9g s, boom %s, length %.6g m, retraction n = %d -> %d: %s", t,
               R->name[k], l, nb, nb - 1, msg);
      bd_trun_event_row(R, t, k, "retraction_failed", nb, nb, NAN, NAN, NAN);
      return -1;
    }
    R->n[k]--;
    splice(R, k, (nb - 1) * m->dpj);
    R->ret[k]++;
  }
  momenta_restore(R, t, 0, &dv, &dw);
  eok = eok && !bd_trun_energy(R, t, R->y, +1, &E1);
  R->J += eok ? E1 - E0 : 0.0;
  bd_trun_event_row(R, t, k, kind > 0 ? "extrusion" : "retraction", nb, R->n[k], dv, dw, eok ? E1 - E0 : NAN);
  if (R->o->on_event) R->o->on_event(R->o->ctx, t, k, kind, nb, R->n[k]);
  if (rp > R->remap_pos[k]) R->remap_pos[k] = rp; /* the remap's largest move of a particle (NaN: none) */
  (void)rv;
  return 0;
}

/* A corner at t: the booms whose deployment stops here with a jump of the
 * rate (5.1) give B their impulse together (13.6: the momenta of the left-
 * hand limits, every boom's, given back at the right-hand ones) and the
 * energy jump (on the first one's row); an extrusion that stops on a link
 * boundary puts its last link out.  *rebuild set when a chain changed.  0, or -1. */
static int corner(trun *R, bd_tree_run_result *res, double t, int *rebuild) {
  int stops[BD_TREE_MAX], ns = 0;
  for (int k = 0; k < R->K; k++) {
    const bd_model *m = R->T->boom[k];
    double ldl, ldr;
    if (!m->deploying || t != m->t_stop) continue;
    bd_deploy_state(m, t, -1, NULL, &ldl, NULL);
    bd_deploy_state(m, t, +1, NULL, &ldr, NULL);
    if (ldl != ldr) stops[ns++] = k;
  }
  if (ns) {
    double El, Er, dv, dw;
    int eok = !bd_trun_energy(R, t, R->y, -1, &El);
    if (R->nb) bd_trun_momenta(R, t, R->y, -1, R->pev, R->Hev, NULL);
    momenta_restore(R, t, 1, &dv, &dw);
    eok = eok && !bd_trun_energy(R, t, R->y, +1, &Er);
    R->J += eok ? Er - El : 0.0;
    for (int i = 0; i < ns; i++)
      bd_trun_event_row(R, t, stops[i], "stop", R->n[stops[i]], R->n[stops[i]], i ? NAN : dv, i ? NAN : dw,
                        i || !eok ? NAN : Er - El);
  }
  for (int k = 0; k < R->K; k++) {
    const bd_model *m = R->T->boom[k];
    if (m->deploying && t == m->t_stop && m->end_event && R->n[k] == R->nfinal[k] - 1) {
      if (link_event(R, res, t, k, +1)) return -1;
      *rebuild = 1;
    }
  }
  return 0;
}

/* At a corner the solver stopped at: a boom on its link boundary there (the
 * stop time and the root may come out in either order, and a root function
 * cannot see a zero at the start of the next build) has its event now. */
static int boundary_events(trun *R, bd_tree_run_result *res, double t, int *rebuild) {
  for (int k = 0; k < R->K; k++) {
    if (!has_root(R, k)) continue;
    const bd_model *m = R->T->boom[k];
    double l;
    bd_deploy_length(m, t, &l, NULL, NULL);
    const double d = l - R->n[k] * m->L, tol = 1e-12 * m->L;
    if (m->dep.retract ? d <= tol : d >= m->L - tol) {
      if (link_event(R, res, t, k, m->dep.retract ? -1 : +1)) return -1;
      *rebuild = 1;
    }
  }
  return 0;
}

/* ---- the loop ---- */

static void next_corner(trun *R, double t) {
  while (R->ibp < R->nbp && R->bp[R->ibp] <= t) R->ibp++;
  R->tseg_end = R->ibp < R->nbp && R->bp[R->ibp] < R->t1 ? R->bp[R->ibp] : R->t1;
}

static int output_row(trun *R, bd_tree_run_result *res, double t, const double *y) {
  double W, D;
  quad_at(R, y, &W, &D);
  if (bd_trun_row(R, t, y, W, D)) {
    snprintf(res->reason, sizeof res->reason, "t = %.9g s: singular mass matrix", t);
    return -1;
  }
  res->rows = R->rows;
  R->since_row = 0;
  return 0;
}

static int run_loop(trun *R, bd_tree_run_result *res, double *t_out) {
  const double dt = R->m0->run.output_interval;
  double t = R->t0;
  long kout = 1;
  double tnext = fmin(R->t0 + dt, R->t1), prog = now();
  next_corner(R, t);
  if (solver_build(R, t)) {
    snprintf(res->reason, sizeof res->reason, "t = %.9g s: cannot set up CVODE: %.250s", t, R->cverr);
    return 1;
  }
  if (output_row(R, res, t, R->y)) return 1;
  for (;;) {
    double tret = t;
    CVodeSetStopTime(R->cv, R->tseg_end);
    int flag = CVode(R->cv, R->tseg_end, R->yv, &tret, CV_ONE_STEP);
    if (flag < 0) {
      char why[sizeof res->reason];
      snprintf(why, sizeof why, "t = %.9g s: solver failure (%d): %.250s", t, flag, R->cverr);
      if (R->t_row != t || !R->rows) output_row(R, res, t, R->y); /* the last step end reached */
      snprintf(res->reason, sizeof res->reason, "%s", why);
      *t_out = t;
      return 1;
    }
    while (tnext < tret * (1 - 1e-15) - 1e-300) { /* rows inside the step, from its interpolant */
      if (CVodeGetDky(R->cv, tnext, 0, R->vtmp) != CV_SUCCESS || output_row(R, res, tnext, N_VGetArrayPointer(R->vtmp))) {
        *t_out = t;
        return 1;
      }
      tnext = fmin(R->t0 + ++kout * dt, R->t1);
    }
    memcpy(R->y, N_VGetArrayPointer(R->yv), (size_t)trun_ny(R) * sizeof(double));
    t = *t_out = tret;
    if (++R->since_row > R->m0->run.max_steps) {
      snprintf(res->reason, sizeof res->reason, "t = %.9g s: more than run.max_steps = %ld solver steps in one output "
               "interval", t, R->m0->run.max_steps);
      output_row(R, res, t, R->y);
      return 1;
    }
    { /* the step end: the booms' loads for their maxima */
      bd_instant in[BD_TREE_MAX];
      bd_obs ob[BD_TREE_MAX];
      if (bd_trun_observe(R, t, R->y, trun_side(R, t), in, ob) == 0) bd_trun_sample(R, ob);
    }
    int rebuild = 0, restart = 0;
    if (flag == CV_ROOT_RETURN) {
      int found[BD_TREE_MAX] = {0}, nr = R->nroot, rk[BD_TREE_MAX];
      memcpy(rk, R->rootk, sizeof rk);
      if (CVodeGetRootInfo(R->cv, found)) nr = 0;
      quad_fold(R);
      for (int i = 0; i < nr; i++) {
        if (!found[i]) continue;
        const int k = rk[i];
        if (link_event(R, res, t, k, R->T->boom[k]->dep.retract ? -1 : +1)) {
          output_row(R, res, t, R->y);
          return 1;
        }
      }
      rebuild = 1;
    }
    if (t >= R->tseg_end && t < R->t1) { /* a corner (also where a link event fell on it) */
      if (!rebuild) quad_fold(R);
      if (corner(R, res, t, &rebuild) || boundary_events(R, res, t, &rebuild)) {
        output_row(R, res, t, R->y);
        return 1;
      }
      restart = !rebuild;
    }
    if (rebuild || restart) {
      next_corner(R, t);
      if (t < R->t1 && (rebuild ? solver_build(R, t) : solver_restart(R, t))) {
        snprintf(res->reason, sizeof res->reason, "t = %.9g s: cannot %s CVODE: %.250s", t,
                 rebuild ? "rebuild" : "restart", R->cverr);
        return 1;
      }
    }
    if (tnext <= t * (1 + 1e-15) + 1e-300) { /* a row at the step's end (after its events) */
      if (output_row(R, res, t, R->y)) return 1;
      tnext = fmin(R->t0 + ++kout * dt, R->t1);
    }
    if (t >= R->t1) break;
    if (R->werr) {
      snprintf(res->reason, sizeof res->reason, "t = %.9g s: %.300s: cannot write", t, R->dir);
      return 1;
    }
    if (R->o->stop && *R->o->stop) {
      snprintf(res->reason, sizeof res->reason, "interrupted at t = %.9g s (a stop request, e.g. a signal)", t);
      if (R->t_row != t) output_row(R, res, t, R->y);
      return BD_RUN_INTERRUPTED;
    }
    if (R->o->progress && now() - prog > 0.2) { /* the live status line, at most 5 a second */
      fprintf(stderr, "\rt = %.6g s of %.6g s (%.0f%%)", t, R->t1, 100.0 * (t - R->t0) / (R->t1 - R->t0));
      prog = now();
    }
  }
  snprintf(res->reason, sizeof res->reason, "completed at t = %.9g s", t);
  return 0;
}

int bd_tree_run(const bd_tree *T, const bd_tree_run_opts *o, bd_tree_run_result *res) {
  memset(res, 0, sizeof *res);
  res->H_drift = res->p_drift = res->energy_balance = NAN;
  res->spin_rpm[0] = res->spin_rpm[1] = NAN;
  trun S, *R = &S;
  memset(R, 0, sizeof S);
  R->T = T;
  R->o = o;
  R->K = T->K;
  R->dfd = R->vfd = -1;
  R->nb = bd_tree_nbase(T);
  if (T->K < 1 || T->K > BD_TREE_MAX || !T->boom[0]) {
    snprintf(res->reason, sizeof res->reason, "tree: %d booms, expected 1..%d", T->K, BD_TREE_MAX);
    return res->status = 2;
  }
  R->m0 = T->boom[0];
  for (int k = 0; k < T->K; k++) {
    snprintf(R->defname[k], sizeof R->defname[k], "boom%d", k + 1);
    R->name[k] = o->name[k] ? o->name[k] : R->defname[k];
  }
  R->t0 = R->m0->t_run;
  R->t1 = R->m0->t_end;
  for (int k = 1; k < T->K; k++) R->t1 = fmax(R->t1, T->boom[k]->t_end);
  R->rtol = R->m0->run.rtol;
  R->atol = R->m0->run.atol;
  char err[600];
  if (run_check(R, err, sizeof err)) {
    snprintf(res->reason, sizeof res->reason, "%.399s", err);
    return res->status = 2;
  }
  if (run_alloc(R, res)) { run_free(R); return res->status = 2; }
  if (o->outdir && bd_trun_files_open(R, err, sizeof err)) {
    snprintf(res->reason, sizeof res->reason, "%.399s", err);
    bd_trun_files_abort(R);
    run_free(R);
    return res->status = 2;
  }
  /* the work integrals' error test on the booms' energy scale (solver.c), at least the initial energy */
  for (int k = 0; k < T->K; k++) R->wscale = fmax(R->wscale, bd_sim_energy_scale(T->boom[k]));
  double E;
  if (!bd_trun_energy(R, R->t0, R->y, +1, &E)) R->wscale = fmax(R->wscale, fabs(E));
  double t = R->t0;
  int rc = run_loop(R, res, &t);
  if (o->progress) fprintf(stderr, "\n");
  collect_stats(R);
  if (R->cv) CVodeFree(&R->cv);
  res->status = rc;
  res->t_reached = t;
  res->steps = R->steps;
  res->rhs_evals = R->rhs_evals;
  for (int k = 0; k < T->K; k++) {
    const bd_model *m = T->boom[k];
    res->extrusions[k] = R->ext[k];
    res->retractions[k] = R->ret[k];
    res->n_final[k] = R->n[k];
    double l = m->nlinks * m->L + m->anchor_d;
    if (m->deploying) bd_deploy_length(m, t, &l, NULL, NULL);
    res->length_final[k] = l;
  }
  res->energy_balance = R->bal_scale > 0 ? R->bal_max / R->bal_scale : 0.0;
  if (R->rows) {
    res->spin_rpm[0] = R->rpm0;
    res->spin_rpm[1] = R->rpm1;
  }
  if (R->nb) {
    res->H_drift = R->hscale > 0 ? R->dh / R->hscale : R->dh;
    res->p_drift = R->pscale > 0 ? R->dpm / R->pscale : R->dpm;
    const int torque_free = v3_norm(T->force) == 0 && v3_norm(T->torque) == 0;
    if (torque_free && rc == 0 && (res->H_drift > 1e-6 || res->p_drift > 1e-6))
      bd_trun_warn(res, "torque-free momenta drift: H by %.3g, p by %.3g of their scales (over 1e-6): tighten "
                   "run.rtol/atol", res->H_drift, res->p_drift);
  }
  for (int k = 0; k < T->K; k++)
    if (R->remap_pos[k] > 1e-3 * T->boom[k]->L)
      bd_trun_warn(res, "retraction remap moved a particle by %.3g m (over %.3g m)", R->remap_pos[k],
                   1e-3 * T->boom[k]->L);
  if (rc == 0 && !(res->energy_balance <= 1e-4))
    bd_trun_warn(res, "energy balance off: |E - E0 - W_in + D - J| reaches %.3g of the energy scale (over %.0e): "
                 "tighten run.rtol/atol", res->energy_balance, 1e-4);
  if (o->outdir && bd_trun_files_close(R, res, err, sizeof err)) {
    if (rc != 1) snprintf(res->reason, sizeof res->reason, "t = %.9g s: %.370s", t, err);
    rc = res->status = 1;
  }
  run_free(R);
  return rc;
}
