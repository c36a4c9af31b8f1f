/* The state of one run (internal to bd_run and its parts; docs/development.md,
 * the run's files): the compiled model, the solver, the chain, the
 * observation, the energy bookkeeping and the outputs' progress.  One sim per
 * bd_run call, on its stack: no state outlives a run or is shared by two.
 *
 *   integrate.c  bd_run: set-up, the loop (advance to the next step end, event
 *                or output; handle it; observe; write), the end
 *   solver.c     the full instant of a state (the dynamics' input), and one
 *                interface over CVODE and ARKStep: the callbacks (the
 *                order-n right-hand side, the root functions, the
 *                preconditioner, the error weights), build, restart, dense
 *                output, statistics, the work integrals
 *   events.c     the link events: extrusion (and the born joint), retraction
 *                with the remap
 *   runobs.c     the observer: the loads, the maxima
 *                over every step (the ring of step ends, Brent refinement),
 *                the conserved spans, the references, the run's result
 *   runwrite.c   the writer: output rows, checkpoints, progress
 * Calls go one way: integrate -> events, runwrite -> runobs -> solver. */
#ifndef BD_SIM_H
#define BD_SIM_H
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <arkode/arkode_arkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "boomdyn.h"
#include "linalg.h"
#include "nvfast.h"
#include "output.h"

/* quantities whose maximum is tracked over every step */
enum { PK_TIP, PK_MOMENT, PK_AXIAL, PK_BFORCE, PK_BMOMENT, PK_THRUST, PK_LDD, PK_COUNT };

/* The solver's vector: q, u (N each), W_in and D since the build, then with
 * control the thrust's impulse since the build, then for a
 * feedback deployment l and l', then a free base's state (m->nbase,
 * bd_freebase_initial).  NX_MAX: the most components after q, u. */
#define NX_MAX 18
#define X_IMP 2 /* offsets after 2N */
#define X_LEN 3
#define X_BW 3 /* a controlled free base's work of B's loads (no feedback deployment there) */

#define BD_NEV 128 /* evaluations kept for the refinements of one step end */

typedef struct peak {
  double best, t_best, len_best;
  double f[3];             /* the samples of the last three step ends (ring order) */
} peak;

/* A stretch of rows over which a quantity is conserved: its first value, the
 * largest deviation from it and the energy scale so far; drift NaN until a
 * span has been seen. */
typedef struct span {
  int open;
  double x0, dev, scale, drift;
} span;

typedef struct sim {
  const bd_model *m;
  const bd_run_opts *o;
  bd_work *ws, *wp;      /* right-hand side; preconditioner factors */
  bd_dense *dw;
  bd_remap *rm;          /* a beam that can retract (deployment.mode retract, law feedback), else NULL */
  bd_observer *ob;
  bd_modal *modal;       /* modal hook: --method modal, its own rhs and observations; NULL otherwise */
  bd_control *ctl;       /* control (docs/theory.md 12): NULL when the model has none */
  double lx[2];          /* feedback: l, l' at the last step end (or event) */
  double xb[13];         /* free base: its state at the last step end (or event), carried through events */
  double *fbu;           /* free base: [nmax] accelerations scratch */
  double *fbwork;        /* free base: [18 nmax] the momenta's kinematics scratch */
  double fbp[3], fbH[3];  /* free base: the system's momenta before an event */
  double fb_dh, fb_dpm;   /* free base: the largest deviation of H and p from the first row */
  double fb_dv[2], fb_dw[2]; /* free base: the largest change of B's velocities at a link event [0], at the stop [1] */
  int ctlfail;           /* the controller failed (at ctlfail_t): ctlerr says why */
  double ctlfail_t;
  char ctlerr[600];
  int n, N, nfinal;      /* links out, bodies, links of the final phase */
  double *y, *ynew, *arm, *tmp, *tmp2; /* [2 nmax] and [nmax] scratch (arm, tmp2, wp: preconditioned solvers only) */
  double gamma;
  double tseg_end;       /* the stop time ahead: the motion's left-hand limits there */
  SUNContext ctx;
  void *cv;              /* the integrator: CVODE's memory, or ARKStep's when ark */
  int ark;               /* run.solver esdirk3-pgmres: ARKStep ESDIRK3(2) */
  N_Vector yv, vtmp, vtmp2;   /* [2N + 2]: q, u, then W_in, D since the build */
  bd_observer *obr;      /* kinematics scratch of the right-hand side (applied loads) */
  SUNMatrix A;
  SUNLinearSolver LS;
  SUNNonlinearSolver NLS;
  char cverr[300];
  bd_run_stats st;
  /* the solver's last right-hand side: its time, chain, instant and state, and
   * what a step-end observation takes from its order-n pass (step_end_loads) */
  struct { double t, F[3], M[3], *y, *cs; int N, ok; bd_instant in; } lf;
  /* the last three step ends of this segment: t, y, y' (ring) */
  double rt[3], *ry[3], *ryd[3];
  int rydok[3];
  int nring, iring;
  peak pk[PK_COUNT];
  /* the refinements' evaluations at this step end (peak_refine): the time,
   * the length and every quantity there */
  struct { double t, len, f[PK_COUNT]; } ev[BD_NEV];
  int nev;
  /* energy bookkeeping: work and dissipation before this solver build,
   * event jumps so far, the balance and the drift spans */
  double W0, D0, I0, J, E0, bal_max, bal_scale;
  double BW0;            /* a controlled free base's work of B's loads before this build (X_BW) */
  double wscale;         /* the energy scale of the work integrals' error test (J) */
  int qvalid;            /* the solver's quadrature counts from W0, D0 (0 once folded) */
  span espan, jspan;     /* the energy's and the Jacobi integral's conserved spans */
  /* shapes: evenly spaced snapshots, and the state at the largest root moment */
  int nsnap, isnap;
  double tsnap0, dtsnap;
  double *yworst, tworst, worst_moment, lworst[2];
  int nworst, worst_q;   /* the shape kept: at the largest root moment, or tension for a tether */
  /* ParaView frames: the next frame's time, the interval (0: every row) */
  double tvtk, dtvtk;
  long kvtk;
  char ferr[512];        /* an output file that could not be written */
  double t_row;          /* time of the last history row written */
  long nrows;            /* output rows so far */
  int skip_row;          /* a continued run: its first row is the earlier run's last, already written */
  /* the case's reference values: the previous row, to interpolate between rows */
  int have_prev;
  double prev_t, prev_len, prev_q[BD_MAXREF];
} sim;

static inline double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* components after q, u in the solver's vector: the integrals outside the
 * error test (W_in, D, the impulse; a controlled free base's work of B's
 * loads), then l, l'; and the vector's length */
static inline int nquad_of(const sim *s) { return 2 + (s->m->controlled ? 1 + (s->m->nbase ? 1 : 0) : 0); }
static inline int nx_of(const sim *s) { return nquad_of(s) + (s->m->feedback ? 2 : 0) + s->m->nbase; }
/* where a free base's state starts in the solver's vector */
static inline int xb_off(const sim *s) { return 2 * s->N + nquad_of(s) + (s->m->feedback ? 2 : 0); }
static inline int ny_of(const sim *s) { return 2 * s->N + nx_of(s); }
/* l, l' in a state of the solver's layout (feedback), else NULL */
static inline const double *xlen(const sim *s, const double *y) { return s->m->feedback ? y + 2 * s->N + X_LEN : NULL; }
/* s->y's l, l' from s->lx (after an event changed N, or at a start) */
static inline void put_lx(sim *s) {
  if (s->m->feedback) { s->y[2 * s->N + X_LEN] = s->lx[0]; s->y[2 * s->N + X_LEN + 1] = s->lx[1]; }
  if (s->m->nbase) memcpy(s->y + xb_off(s), s->xb, (size_t)s->m->nbase * sizeof(double)); /* and a free base's */
}
/* s->xb from s->y (after a step) */
static inline void get_xb(sim *s) {
  if (s->m->nbase) memcpy(s->xb, s->y + xb_off(s), (size_t)s->m->nbase * sizeof(double));
}
/* The solver's vector from s->y and s->lx, the integrals from zero (a build
 * or re-init: they count from W0, D0, I0) */
static inline void load_solver_vector(sim *s) {
  double *yv = N_VGetArrayPointer(s->yv);
  put_lx(s);
  memcpy(yv, s->y, (size_t)ny_of(s) * sizeof(double));
  for (int i = 2 * s->N; i < 2 * s->N + nquad_of(s); i++) yv[i] = 0.0;
}
static inline int side_at(const sim *s, double t) { return t >= s->tseg_end ? -1 : +1; }

/* The instant the dynamics sees at t: at the stop time ahead the left-hand
 * limits of the prescribed motion (the interval being integrated ends there). */
static inline void instant(const sim *s, double t, bd_instant *in) {
  bd_instant_at_side(s->m, t, s->n, side_at(s, t), in);
}

/* The configuration at t of a chain of n links without the control's l''
 * and thrust: d, d' from x = (l, l') of a feedback deployment, else from the
 * prescribed law (x unused).  Positions, velocities, energies, the remap. */
static inline void kin_instant(const sim *s, double t, int n, const double *x, int side, bd_instant *in) {
  bd_instant_of_state(s->m, t, n, side, x, 0.0, in);
  if (s->m->nbase) bd_freebase_instant(s->m, s->xb, in); /* a free base: w_B, v_O of s->y */
}

/* The deployed length at t: the state's (feedback), else the law's. */
static inline double cur_length(const sim *s, double t) {
  double l = s->lx[0];
  if (!s->m->feedback) bd_deploy_length(s->m, t, &l, NULL, NULL);
  return l;
}

/* solver.c */
int bd_sim_instant(sim *s, double t, const double *y, int side, bd_instant *in, double *udot,
                       bd_control_out *co);
int bd_sim_loads_instant(sim *s, double t, const double *y, int side, bd_instant *in, bd_control_out *co);
int bd_sim_rhs(double t, N_Vector yv, N_Vector ydot, void *ud);
int bd_sim_ode_dky(const sim *s, double t, int k, N_Vector v);
long bd_sim_ode_nsteps(const sim *s);
int bd_sim_ode_step(sim *s, double tstop, double *tret);
int bd_sim_ode_rootinfo(const sim *s, int *found);
void bd_sim_collect_stats(sim *s);
void bd_sim_solver_free(sim *s);
double bd_sim_energy_scale(const bd_model *m);
int bd_sim_solver_build(sim *s, double t);
int bd_sim_solver_restart(sim *s, double t);
void bd_sim_quad_at(sim *s, double t, int interp, double *W, double *D, double *I);
/* a controlled free base's work of B's loads at t (X_BW), as bd_sim_quad_at */
double bd_sim_base_work_at(sim *s, double t, int interp);
void bd_sim_quad_fold(sim *s, double t);

/* runobs.c */
int bd_sim_modal_observe(const sim *s, double t, const double *y, bd_obs *ob);
void bd_sim_invariants(sim *s, bd_obs *ob);
int bd_sim_sample(sim *s, double t, const double *y, int segment_start);
void bd_sim_references(sim *s, bd_run_result *r, const bd_obs *ob);
void bd_sim_result_maxima(const sim *s, bd_run_result *res);
void bd_sim_whole_run(const sim *s, bd_run_result *res);
void bd_sim_continue_from(sim *s, const bd_run_result *p, bd_run_result *res);
int bd_sim_energy(sim *s, double t, int side, double *E);
void bd_sim_warn(bd_run_result *r, const char *fmt, double a, double b);

/* runwrite.c */
int bd_sim_output_row(sim *s, bd_output *out, bd_run_result *r, double t, const double *y_or_null);
int bd_sim_checkpoint(sim *s, bd_output *out, bd_run_result *res, double wall0);
void bd_sim_row_failed(sim *s, bd_run_result *r, double t, int orc);
void bd_sim_progress(const sim *s, double t, double t0, double t1, double wall0, int force);

/* events.c */
void bd_birth_angles(const bd_model *m, const bd_instant *in, const double F[3], const double M[3], int Nb, int Nn,
                     double *ynew);
void bd_sim_momentum_keep(sim *s, double t, int side);
void bd_sim_momentum_restore(sim *s, double t, int side, int stop);
void bd_sim_extrude(sim *s, bd_output *out, double t);
int bd_sim_retract(sim *s, bd_output *out, bd_run_result *res, double t);

#endif
