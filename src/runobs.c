/* The run's observer (sim.h): the instant the dynamics sees at a state, the
 * loads at every step end, the maxima over every step (refined between step
 * ends by the interpolant), the conserved spans and energy balance, the
 * case's references, and the run's result (docs/theory.md 8). */
#include "sim.h"


/* modal hook: the modal model's observation at t, the same sides */
int bd_sim_modal_observe(const sim *s, double t, const double *y, bd_obs *ob) {
  bd_modal_instant mi;
  bd_modal_instant_at(s->m, t, t >= s->tseg_end ? -1 : +1, &mi);
  int rc = bd_modal_observe(s->modal, &mi, y, ob);
  ob->length_rate = mi.ld;
  ob->length_accel = mi.ldd;
  return rc;
}

/* the loads at a step end: one order-n pass, with control the law's final
 * pass (the tension law's two, combined: control.c), with a free base its
 * pass and B's solve (the root wrench of the whole motion), or the modal
 * model (the modal hook); without the work rate (the maxima need none);
 * tip 0: nor the tip (NaN) */
static int observe_loads(sim *s, double t, const double *y, int tip, bd_obs *ob) {
  if (s->modal) return bd_sim_modal_observe(s, t, y, ob);
  bd_instant in;
  bd_control_out co;
  if (bd_sim_loads_instant(s, t, y, side_at(s, t), &in, &co)) return -1;
  (tip ? bd_observe_loads_of : bd_observe_root_loads_of)(s->m, s->ws->root_force, s->ws->root_moment, s->ws->cs,
                                                          s->ob, &in, y, ob);
  if (s->m->controlled) {
    memcpy(ob->thrust, co.thrust, sizeof ob->thrust);
    ob->thrust_norm = v3_norm(co.thrust);
  }
  return 0;
}

static double quantity(const bd_obs *ob, int i) {
  switch (i) {
  case PK_TIP: return ob->tip_deflection;
  case PK_MOMENT: return ob->root_moment_bending;
  case PK_AXIAL: return fabs(ob->axial_force);
  case PK_BFORCE: return sqrt(ob->base_force[0] * ob->base_force[0] + ob->base_force[1] * ob->base_force[1] +
                              ob->base_force[2] * ob->base_force[2]);
  case PK_THRUST: return ob->thrust_norm;
  case PK_LDD: return fabs(ob->length_accel);
  default: return sqrt(ob->base_moment[0] * ob->base_moment[0] + ob->base_moment[1] * ob->base_moment[1] +
                       ob->base_moment[2] * ob->base_moment[2]);
  }
}

/* a candidate maximum of quantity i at t (length len), from state y (n links) */
static void peak_offer(sim *s, int i, double f, double t, double len, const double *y) {
  peak *p = &s->pk[i];
  if (!(f > p->best)) return;
  p->best = f;
  p->t_best = t;
  p->len_best = len;
  if (i == s->worst_q && s->m->dpj && !s->modal) { /* modal hook: no chain shape */
    s->worst_moment = f;
    s->tworst = t;
    s->nworst = s->n;
    memcpy(s->yworst, y, 2 * (size_t)s->N * sizeof(double));
    if (s->m->feedback) { const double *x = xlen(s, y); s->lworst[0] = x[0]; s->lworst[1] = x[1]; }
  }
}

/* one row of a conserved span: x while ok, of energy scale sc; a row where
 * the quantity is not conserved closes the span */
static void span_row(span *sp, int ok, double x, double sc) {
  if (!ok) { sp->open = 0; return; }
  if (!sp->open) { sp->open = 1; sp->x0 = x; sp->dev = 0; sp->scale = 0; }
  sp->dev = fmax(sp->dev, fabs(x - sp->x0));
  sp->scale = fmax(sp->scale, sc);
  double d = sp->scale > 0 ? sp->dev / sp->scale : 0;
  if (!(d <= sp->drift)) sp->drift = d;
}

/* The energy balance and the conserved-quantity drifts at one observation
 * (ob->work_in etc. already filled). */
void bd_sim_invariants(sim *s, bd_obs *ob) {
  ob->energy_residual = ob->total - s->E0 - ob->work_in + ob->dissipated - ob->energy_jumps;
  double sc = fmax(fmax(fabs(ob->total), fabs(ob->work_in)), fabs(ob->dissipated));
  if (sc > s->bal_scale) s->bal_scale = sc;
  if (fabs(ob->energy_residual) > s->bal_max) s->bal_max = fabs(ob->energy_residual);
  /* energy: conserved while B is inertial, the length fixed, nothing applied */
  double esc = fmax(fabs(ob->total), ob->kinetic + fabs(ob->spring) + fabs(ob->gravity));
  span_row(&s->espan, ob->energy_ok, ob->total, esc);
  /* Jacobi integral: conserved while B spins steadily, the length fixed, nothing applied */
  span_row(&s->jspan, ob->jacobi_ok && ob->conservative, ob->jacobi,
           fmax(fabs(ob->jacobi), esc + fabs(ob->total - ob->jacobi)));
}

/* y' at ring entry i from the right-hand side, once */
static void ring_yd(sim *s, int i) {
  if (s->rydok[i]) return;
  const int n2 = ny_of(s);
  memcpy(N_VGetArrayPointer(s->vtmp2), s->ry[i], (size_t)n2 * sizeof(double));
  if (bd_sim_rhs(s->rt[i], s->vtmp2, s->vtmp, s) == 0)
    memcpy(s->ryd[i], N_VGetArrayPointer(s->vtmp), (size_t)n2 * sizeof(double));
  else
    memset(s->ryd[i], 0, (size_t)n2 * sizeof(double));
  s->rydok[i] = 1;
}

/* State at tau in [t_a, t_c] of the last two steps: the solver's interpolant
 * in the current step [t_b, t_c], cubic Hermite in the previous one. */
static void state_at(sim *s, double tau, double *y) {
  int a = (s->iring + 1) % 3, b = (s->iring + 2) % 3; /* oldest, middle (iring: newest) */
  const int n2 = ny_of(s); /* with l, l' of a feedback deployment */
  if (tau >= s->rt[b]) {
    if (bd_sim_ode_dky(s, tau, 0, s->vtmp) == CV_SUCCESS) {
      memcpy(y, N_VGetArrayPointer(s->vtmp), (size_t)n2 * sizeof(double));
      return;
    }
    tau = s->rt[b];
  }
  ring_yd(s, a);
  ring_yd(s, b);
  double h = s->rt[b] - s->rt[a], x = h > 0 ? (tau - s->rt[a]) / h : 0, x2 = x * x, x3 = x2 * x;
  double h00 = 2 * x3 - 3 * x2 + 1, h10 = x3 - 2 * x2 + x, h01 = -2 * x3 + 3 * x2, h11 = x3 - x2;
  for (int i = 0; i < n2; i++)
    y[i] = h00 * s->ry[a][i] + h10 * h * s->ryd[a][i] + h01 * s->ry[b][i] + h11 * h * s->ryd[b][i];
}

/* Quantity i at tau in [t_a, t_c], offered as a maximum; into *g as -f.
 * Every quantity is kept for the other refinements of this step end, which
 * search the same interpolant (their first points coincide, and a smooth
 * root's bending moment is the base moment: the same search).  The tip only
 * for its own search, the first of a step end's (PK_TIP is 0): the others
 * need the pass's loads alone (an entry without it, NaN, is not reused for
 * the tip). */
static int refine_eval(sim *s, int i, double tau, double *y, double *g) {
  int k = 0;
  while (k < s->nev && (s->ev[k].t != tau || isnan(s->ev[k].f[i]))) k++;
  double f, len;
  if (k < s->nev) { /* evaluated already: y only if the shape kept is this state's */
    f = s->ev[k].f[i];
    len = s->ev[k].len;
    if (f > s->pk[i].best && i == s->worst_q) state_at(s, tau, y);
  } else {
    bd_obs ob;
    state_at(s, tau, y);
    if (observe_loads(s, tau, y, i == PK_TIP, &ob)) return -1;
    f = quantity(&ob, i);
    len = ob.length;
    if (k < BD_NEV) {
      s->ev[k].t = tau;
      s->ev[k].len = len;
      for (int j = 0; j < PK_COUNT; j++) s->ev[k].f[j] = quantity(&ob, j);
      s->nev++;
    }
  }
  peak_offer(s, i, f, tau, len, y);
  *g = -f;
  return 0;
}

/* The maximum of quantity i on [t_a, t_c] by Brent's search (golden section
 * with parabolic steps) on the interpolated state (the sampled peak is at
 * t_b): its time to 1e-7 of the two steps, so the value to far below the
 * solver's error, in about a third of the evaluations golden section alone
 * took (24 iterations). */
static void peak_refine(sim *s, int i) {
  int a = (s->iring + 1) % 3, c = s->iring;
  const double cg = 0.5 * (3.0 - sqrt(5.0)); /* 1 - golden ratio */
  double lo = s->rt[a], hi = s->rt[c];
  const double tol = 1e-7 * (hi - lo) + 1e-15 * fabs(hi);
  double *y = s->ynew; /* scratch of 2 nmax, free between events */
  /* minimize g = -f: x the best point, w the second best, v the previous w */
  double x = lo + cg * (hi - lo), w = x, v = x, gx, gw, gv, d = 0, e = 0;
#define EVAL(t, g)                                                         \
  do {                                                                     \
    if (refine_eval(s, i, (t), y, &(g))) return;                           \
  } while (0)
  EVAL(x, gx);
  gw = gv = gx;
  for (int it = 0; it < 40; it++) {
    double xm = 0.5 * (lo + hi), t2 = 2 * tol;
    if (fabs(x - xm) <= t2 - 0.5 * (hi - lo)) break;
    int golden = 1;
    if (fabs(e) > tol) { /* a parabola through x, w, v */
      double r = (x - w) * (gx - gv), q = (x - v) * (gx - gw), p = (x - v) * q - (x - w) * r;
      q = 2 * (q - r);
      if (q > 0) p = -p;
      else q = -q;
      if (fabs(p) < fabs(0.5 * q * e) && p > q * (lo - x) && p < q * (hi - x)) {
        e = d;
        d = p / q;
        double u = x + d;
        if (u - lo < t2 || hi - u < t2) d = xm >= x ? tol : -tol;
        golden = 0;
      }
    }
    if (golden) {
      e = x >= xm ? lo - x : hi - x;
      d = cg * e;
    }
    double u = fabs(d) >= tol ? x + d : x + (d > 0 ? tol : -tol), gu;
    EVAL(u, gu);
    if (gu <= gx) {
      if (u >= x) lo = x; else hi = x;
      v = w; gv = gw;
      w = x; gw = gx;
      x = u; gx = gu;
    } else {
      if (u < x) lo = u; else hi = u;
      if (gu <= gw || w == x) { v = w; gv = gw; w = u; gw = gu; }
      else if (gu <= gv || v == x || v == w) { v = u; gv = gu; }
    }
  }
#undef EVAL
}

/* Is a within the solver's tolerance of b, in its error norm (WRMS <= 1)?
 * q, u; and for a feedback deployment l, l' (ax, bx). */
static int within_tolerance(const sim *s, const double *a, const double *b, const double *ax, const double *bx) {
  const double rt = s->m->run.rtol, at = s->m->run.atol;
  double sum = 0;
  for (int i = 0; i < 2 * s->N; i++) {
    double r = (a[i] - b[i]) / (rt * fabs(b[i]) + at);
    sum += r * r;
  }
  if (!bx) return sum <= 2 * s->N;
  for (int i = 0; i < 2; i++) {
    double r = (ax[i] - bx[i]) / (rt * fabs(bx[i]) + at);
    sum += r * r;
  }
  return sum <= 2 * s->N + 2;
}

/* The loads at a step end (t, y).  The solver's last right-hand side of the
 * step was at the same t and usually at a state within its tolerance of y
 * (the fixed-point or Newton iterate before the accepted one; the last stage
 * of an ESDIRK step): then the observation is that evaluated state's, from
 * its order-n pass (with control, the final pass of the law, control.c), and
 * costs no pass of its own.  Otherwise (a root or stop time inside the step,
 * a rebuild, a difference-quotient call last) the passes at y. */
static int step_end_loads(sim *s, double t, const double *y, bd_obs *ob) {
  if (s->modal) return observe_loads(s, t, y, 1, ob);
  if (!s->m->controlled) {
    if (s->lf.ok && s->lf.t == t && s->lf.N == s->N && within_tolerance(s, s->lf.y, y, NULL, NULL))
      return bd_observe_loads_of(s->m, s->lf.F, s->lf.M, s->lf.cs, s->ob, &s->lf.in, s->lf.y, ob);
    return observe_loads(s, t, y, 1, ob);
  }
  const bd_control_pass *p = bd_control_last(s->ctl);
  const double *x = xlen(s, y);
  if (p->ok && p->t == t && p->N == s->N && within_tolerance(s, p->y, y, x ? p->y + 2 * p->N : NULL, x)) {
    bd_observe_loads_of(s->m, p->F, p->M, p->cs, s->ob, &p->in, p->y, ob);
    memcpy(ob->thrust, p->out.thrust, sizeof ob->thrust);
    ob->thrust_norm = v3_norm(p->out.thrust);
    return 0;
  }
  return observe_loads(s, t, y, 1, ob);
}

/* One observation of the solution at a step end or a segment start: maxima
 * (refined when the last three step ends bracket a peak), invariants. */
int bd_sim_sample(sim *s, double t, const double *y, int segment_start) {
  bd_obs obl, *ob = &obl;
  if (step_end_loads(s, t, y, ob)) return -1;
  /* ring of (t, y, y') */
  const int n2 = ny_of(s);
  s->iring = (s->iring + 1) % 3;
  s->nring = segment_start ? 1 : s->nring + 1;
  s->rt[s->iring] = t;
  memcpy(s->ry[s->iring], y, (size_t)n2 * sizeof(double));
  s->rydok[s->iring] = 0; /* y' only when a refinement needs it */
  int a = (s->iring + 1) % 3, b = (s->iring + 2) % 3, c = s->iring;
  s->nev = 0; /* a new interpolant */
  for (int i = 0; i < PK_COUNT; i++) {
    peak *p = &s->pk[i];
    double f = quantity(ob, i);
    p->f[c] = f;
    peak_offer(s, i, f, ob->t, ob->length, y);
    if (s->nring >= 3 && p->f[b] >= p->f[a] && p->f[b] > f && p->f[b] > p->best * (1 - 1e-3)) peak_refine(s, i);
  }
  return 0;
}

/* The run's value at each reference of the case (reference: in the file):
 * linear between the two rows around the instant (the first crossing of the
 * length, or the time). */
static double ref_quantity(const bd_obs *ob, bd_ref_quantity q) {
  switch (q) {
  case BD_REF_TIP_Y: return ob->tip[1];
  case BD_REF_TIP_Z: return ob->tip[2];
  case BD_REF_TIP_DEFLECTION: return ob->tip_deflection;
  default: return ob->root_moment_bending;
  }
}

void bd_sim_references(sim *s, bd_run_result *r, const bd_obs *ob) {
  const bd_model *m = s->m;
  for (int i = 0; i < m->nref; i++) {
    const bd_reference *R = &m->ref[i];
    double q = ref_quantity(ob, R->quantity), x0 = R->at_length ? s->prev_len : s->prev_t;
    double x1 = R->at_length ? ob->length : ob->t;
    if (s->have_prev && !isfinite(r->ref_value[i]) && (x0 - R->at) * (x1 - R->at) <= 0 && x1 != x0) {
      double f = (R->at - x0) / (x1 - x0);
      r->ref_value[i] = s->prev_q[i] + f * (q - s->prev_q[i]);
      r->ref_t[i] = s->prev_t + f * (ob->t - s->prev_t);
    }
    s->prev_q[i] = q;
  }
  s->prev_t = ob->t;
  s->prev_len = ob->length;
  s->have_prev = 1;
}

/* The run's maxima (over every step) and energy invariants so far, into res. */
void bd_sim_result_maxima(const sim *s, bd_run_result *res) {
  const bd_model *m = s->m;
  res->max_tip_defl = fmax(s->pk[PK_TIP].best, 0);
  res->t_max_tip_defl = s->pk[PK_TIP].t_best;
  res->len_max_tip_defl = s->pk[PK_TIP].len_best;
  res->max_root_moment = fmax(s->pk[PK_MOMENT].best, 0);
  res->t_max_root_moment = s->pk[PK_MOMENT].t_best;
  if (m->dpj && m->I_section > 0) {
    res->max_root_stress = res->max_root_moment * m->c_section / m->I_section;
    res->t_max_root_stress = res->t_max_root_moment;
  }
  res->max_axial = fmax(s->pk[PK_AXIAL].best, 0);
  res->t_max_axial = s->pk[PK_AXIAL].t_best;
  res->max_base_force = fmax(s->pk[PK_BFORCE].best, 0);
  res->t_max_base_force = s->pk[PK_BFORCE].t_best;
  res->max_base_moment = fmax(s->pk[PK_BMOMENT].best, 0);
  res->t_max_base_moment = s->pk[PK_BMOMENT].t_best;
  res->max_thrust = fmax(s->pk[PK_THRUST].best, 0);
  res->t_max_thrust = s->pk[PK_THRUST].t_best;
  res->max_ldd = fmax(s->pk[PK_LDD].best, 0);
  res->t_max_ldd = s->pk[PK_LDD].t_best;
  res->energy_balance = s->bal_scale > 0 ? s->bal_max / s->bal_scale : 0.0;
  if (s->modal) res->energy_balance = res->work_in = res->dissipated = res->energy_jumps = NAN; /* modal hook */
  res->energy_drift = s->espan.drift;
  res->jacobi_drift = s->jspan.drift;
  const bd_run_result *p = s->o->prior; /* a continued run: over the whole run */
  if (p) {
    if (!(res->energy_balance >= p->energy_balance)) res->energy_balance = p->energy_balance;
    if (!(res->energy_drift >= p->energy_drift)) res->energy_drift = p->energy_drift;
    if (!(res->jacobi_drift >= p->jacobi_drift)) res->jacobi_drift = p->jacobi_drift;
  }
}

/* The counts of a continued run are the whole run's. */
void bd_sim_whole_run(const sim *s, bd_run_result *res) {
  const bd_run_result *p = s->o->prior;
  res->t_begin = p ? p->t_begin : s->m->t_run;
  res->segments = p ? p->segments + 1 : 1;
  if (!p) return;
  bd_run_stats *a = &res->st;
  const bd_run_stats *b = &p->st;
  a->steps += b->steps, a->rhs_evals += b->rhs_evals, a->lin_iters += b->lin_iters, a->jac_evals += b->jac_evals;
  a->prec_setups += b->prec_setups, a->prec_solves += b->prec_solves, a->nonlin_iters += b->nonlin_iters;
  a->nonlin_fails += b->nonlin_fails, a->err_fails += b->err_fails, a->reinits += b->reinits;
  a->extrusions += b->extrusions, a->retractions += b->retractions;
}

/* A continued run (bd_run_opts.prior) starts from what the earlier segments
 * reached: the integrals at t_run, the energy reference, the maxima, the
 * references already read off, the lengths. */
void bd_sim_continue_from(sim *s, const bd_run_result *p, bd_run_result *res) {
  s->W0 = p->work_in;
  s->D0 = p->dissipated;
  s->I0 = p->impulse;
  s->J = p->energy_jumps;
  s->E0 = res->E0 = p->E0;
  s->skip_row = 1;
  const double best[PK_COUNT][3] = {
      [PK_TIP] = {p->max_tip_defl, p->t_max_tip_defl, p->len_max_tip_defl},
      [PK_MOMENT] = {p->max_root_moment, p->t_max_root_moment, NAN},
      [PK_AXIAL] = {p->max_axial, p->t_max_axial, NAN},
      [PK_BFORCE] = {p->max_base_force, p->t_max_base_force, NAN},
      [PK_BMOMENT] = {p->max_base_moment, p->t_max_base_moment, NAN},
      [PK_THRUST] = {p->max_thrust, p->t_max_thrust, NAN},
      [PK_LDD] = {p->max_ldd, p->t_max_ldd, NAN},
  };
  for (int i = 0; i < PK_COUNT; i++)
    if (isfinite(best[i][0]) && best[i][0] > 0) {
      s->pk[i].best = best[i][0];
      s->pk[i].t_best = best[i][1];
      s->pk[i].len_best = best[i][2];
    }
  memcpy(res->ref_value, p->ref_value, sizeof res->ref_value);
  memcpy(res->ref_t, p->ref_t, sizeof res->ref_t);
  res->min_length = p->min_length;
  res->max_length = p->max_length;
  res->max_remap_pos = p->max_remap_pos;
  res->max_remap_vel = p->max_remap_vel;
  if (s->m->nbase) { /* a free base: the drifts from the first segment's first row, the event maxima so far */
    memcpy(res->fb_H0, p->fb_H0, sizeof res->fb_H0);
    memcpy(res->fb_p0, p->fb_p0, sizeof res->fb_p0);
    res->fb_rpm0 = p->fb_rpm0;
    res->fb_hscale = p->fb_hscale;
    res->fb_pscale = p->fb_pscale;
    s->fb_dh = p->fb_dh;
    s->fb_dpm = p->fb_dpm;
    s->fb_dv[0] = p->fb_event_dv;
    s->fb_dw[0] = p->fb_event_dw;
    s->fb_dv[1] = p->fb_stop_dv;
    s->fb_dw[1] = p->fb_stop_dw;
  }
}

/* Energy of the state s->y with n links at t, on one side of a jump. */
int bd_sim_energy(sim *s, double t, int side, double *E) {
  bd_instant in;
  bd_obs ob;
  kin_instant(s, t, s->n, s->lx, side, &in); /* the energy needs no l'' nor thrust */
  if (bd_observe(s->m, s->ws, s->ob, &in, s->y, &ob)) return -1;
  *E = ob.total;
  return 0;
}

void bd_sim_warn(bd_run_result *r, const char *fmt, double a, double b) {
  if (r->nwarn >= (int)(sizeof r->warn / sizeof r->warn[0])) return;
  snprintf(r->warn[r->nwarn++], sizeof r->warn[0], fmt, a, b);
}
