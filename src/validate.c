/* Limits that need the compiled model, checked before a run starts (and by
 * `boomdyn check`): the number of history rows the run would write, and the
 * mass matrix at the initial state (a test factorization and acceleration,
 * the same order-n passes the run uses; a hinge with nothing outboard that
 * has inertia about its axis gives a zero pivot m_kk, Eq. 11b). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "boomdyn.h"

int bd_model_validate(const bd_model *m, char *err, size_t errlen, int *body) {
  if (body) *body = -1;
  /* history rows: one at the start, one per output interval, one at the end */
  if (m->t_end > m->t_run) {
    double dt = m->run.output_interval, span = m->t_end - m->t_run;
    double rows = floor(span / dt) + 2;
    if (rows > BD_MAXROWS) {
      snprintf(err, errlen,
               "run.output_interval: expected at most %d history rows, got %.15g rows (%.9g s from %.9g s to "
               "%.9g s every %g s): give a larger output_interval",
               BD_MAXROWS, rows, span, m->t_run, m->t_end, dt);
      return -1;
    }
    if (dt < 1e-12 * fmax(fabs(m->t_run), fabs(m->t_end))) {
      snprintf(err, errlen,
               "run.output_interval: expected at least %g s (1e-12 of the end time, %.9g s), got %g s",
               1e-12 * fmax(fabs(m->t_run), fabs(m->t_end)), m->t_end, dt);
      return -1;
    }
  }
  /* a solver that cannot handle the problem is refused, not run: ESDIRK3(2)
   * on the undamped joint modes of a beam that does not deploy fails its error
   * test (the spin-up cantilever, 80 links: at rtol 1e-3 and 1e-6) */
  if (m->run.solver == BD_SOLVER_ESDIRK3_PGMRES && m->dpj && !m->deploying && !(m->beta > 0)) {
    int damped = 0;
    for (int k = 0; k < m->nmax; k++) damped |= m->damp[k] > 0;
    if (!damped) {
      snprintf(err, errlen,
               "run.solver: esdirk3-pgmres fails its error test on the undamped joint modes of a beam that does not "
               "deploy (measured: cases/spinup_cantilever.yaml at 80 links, rtol 1e-3 and 1e-6): use bdf2-pgmres, "
               "or auto");
      return -1;
    }
  }
  /* GMRES without a preconditioner cannot solve the Newton systems once the
   * step is long against the fastest joint mode (the spin-up cantilever, 80
   * links, omega_max 4.8e4 rad/s: 60 s and 7% off at rtol 1e-3, a failure at
   * 1e-6): refused on a beam whose fastest mode is above auto's 1000 rad/s */
  if (m->run.solver == BD_SOLVER_BDF_GMRES && m->dpj && m->omega_max > 1000.0) {
    snprintf(err, errlen,
             "run.solver: bdf-gmres (no preconditioner) cannot solve the Newton systems of this stiff beam (fastest "
             "joint mode %.3g rad/s, over 1000; measured: cases/spinup_cantilever.yaml at 80 links fails at rtol "
             "1e-6): use bdf-pgmres or bdf2-pgmres, or auto", m->omega_max);
    return -1;
  }
  /* Adams, and BDF at orders up to 5 at a tight tolerance, step at the
   * period of the fastest joint mode of an undamped beam that does not deploy
   * (BDF 3-5 are unstable on such modes: its error test keeps the steps
   * short): the spin-up cantilever, 80 links (4.8e4 rad/s), in 27-77 s with
   * Adams at rtol 1e-3 .. 1e-10 and 40-111 s with bdf-pgmres/bdf-dense at
   * 1e-8 .. 1e-10 (0.18 s at 1e-7), against 0.2-0.4 s with bdf2-pgmres; at 30
   * links (6.7e3 rad/s), 5 s against 0.3 s.  Refused above auto's 1000 rad/s. */
  if (m->dpj && !m->deploying && m->omega_max > 1000.0 && !(m->beta > 0)) {
    int damped = 0;
    for (int k = 0; k < m->nmax; k++) damped |= m->damp[k] > 0;
    int bdf5 = m->run.solver == BD_SOLVER_BDF_DENSE || m->run.solver == BD_SOLVER_BDF_PGMRES;
    /* and BDF 3-5 with the dense Newton solver at a loose tolerance grows the
     * modes it steps over: 0.73011 m for 0.57379 m at rtol 1e-3 (27% off) */
    if (!damped && m->run.solver == BD_SOLVER_BDF_DENSE && m->run.rtol > 1e-5) {
      snprintf(err, errlen,
               "run.solver: bdf-dense at rtol above 1e-5 grows the undamped joint modes of this beam (%.3g rad/s) "
               "and completes with a wrong answer (measured: cases/spinup_cantilever.yaml at 80 links, rtol 1e-3: "
               "27%% off): use bdf2-pgmres, or auto", m->omega_max);
      return -1;
    }
    if (!damped && (m->run.solver == BD_SOLVER_ADAMS || (bdf5 && m->run.rtol < 1e-7))) {
      snprintf(err, errlen,
               "run.solver: %s %s the fastest joint mode of this undamped beam (%.3g rad/s, over 1000) and takes "
               "10-300 times as long as bdf2-pgmres (measured: cases/spinup_cantilever.yaml at 80 links, %s): use "
               "bdf2-pgmres, or auto%s", bd_solver_name(m->run.solver),
               bdf5 ? "at rtol below 1e-7 steps at the period of" : "steps at the period of", m->omega_max,
               bdf5 ? "40-111 s at rtol 1e-8 .. 1e-10 against 0.3 s" : "27-77 s at rtol 1e-3 .. 1e-10 against 0.3 s",
               bdf5 ? " (or rtol >= 1e-7)" : "");
      return -1;
    }
  }
  /* the mass matrix at the initial state */
  bd_instant in;
  bd_instant_fixed(m, m->t_run, &in);
  const int N = in.N;
  /* a deploying beam's initial state: one number per hinge DOF of the chain
   * out at the run's start (run.t_start of a restart, else the law's start) */
  for (int w = 0; w < 2 && m->deploying; w++) {
    int given = w ? m->nu0 : m->nq0;
    if (given && given != N) {
      snprintf(err, errlen,
               "initial.%c: expected a list of %d numbers (the hinge DOF of the %d links out at the run's start, "
               "t = %.9g s), got %d",
               w ? 'u' : 'q', N, in.n, m->t_run, given);
      return -1;
    }
  }
  bd_work *ws = bd_work_alloc(N);
  double *ud = malloc((size_t)(N > 0 ? N : 1) * sizeof *ud);
  int rc = 0;
  if (!ws || !ud) {
    snprintf(err, errlen, "out of memory");
    rc = -1;
  } else if (bd_ordern_factor(m, ws, &in, m->q0, NULL)) {
    int k = ws->pivot_fail;
    const double *a = &m->axis[3 * k];
    if (body) *body = m->joint[k] - 1;
    if (m->kind == BD_CHAIN)
      snprintf(err, errlen,
               "chain.bodies[%d]: singular mass matrix at the initial state: nothing outboard of its hinge "
               "about [%.3g, %.3g, %.3g] has inertia about that axis (a point mass on the hinge axis?): give "
               "inertia about the axis or move the mass off it (r2)",
               m->joint[k] - 1, a[0], a[1], a[2]);
    else
      snprintf(err, errlen, "beam: singular mass matrix at the initial state at joint %d", m->joint[k]);
    rc = -1;
  } else if (bd_ordern_accel(m, ws, &in, m->q0, m->u0, NULL, ud)) {
    snprintf(err, errlen, "singular mass matrix at the initial state");
    rc = -1;
  } else {
    for (int k = 0; k < N && !rc; k++)
      if (!isfinite(ud[k])) {
        if (body) *body = m->kind == BD_CHAIN ? m->joint[k] - 1 : -1;
        snprintf(err, errlen, "initial: the initial state gives a non-finite acceleration of hinge %d", k + 1);
        rc = -1;
      }
  }
  bd_work_free(ws);
  free(ud);
  return rc;
}
