/* Deployment (docs/theory.md 5-7): event times against closed forms of the rate
 * laws, an undeformed beam under pure deployment, conservation at fixed n, the
 * links-out bookkeeping and the law profile (the remap, the solvers and the
 * armature solve: test_remap.c). */
#include "deploy_util.h"

/* ------------------------------------------- closed-form deployed length --- */
/* Written independently of src/deploy.c from the paper's rate laws. */

typedef enum { REF_EQ20_FROM_ZERO, REF_EQ21_FROM_START, REF_CONSTANT } ref_kind;
typedef struct {
  ref_kind kind;
  double l0;     /* eq21 / constant: length at t = 0 */
  double sigma;  /* constant: +1 extrusion, -1 retraction */
  double v;      /* constant: speed */
  double target; /* bisection: l(t) - target */
} ref_law;

static double ref_length(const ref_law *r, double t) {
  const double T = TMAX, T3 = T * T * T;
  switch (r->kind) {
  case REF_EQ20_FROM_ZERO: /* l' = vmax [1 - (t/T)^3], l(0) = 0 */
    if (t > T) t = T;
    return VMAX * (t - t * t * t * t / (4 * T3));
  case REF_EQ21_FROM_START: { /* l' = -vmax [1 - ((T - t)/T)^3] */
    double s = T - t;
    return r->l0 - VMAX * (t - (T * T * T * T - s * s * s * s) / (4 * T3));
  }
  case REF_CONSTANT: return r->l0 + r->sigma * r->v * t;
  }
  return NAN;
}

/* Root of l(t) = target in [a, b] (l monotone there) by bisection to 1e-13 s
 * (or to the last bit of t). */
static double ref_time(ref_law *r, double target, double a, double b) {
  r->target = target;
  double fa = ref_length(r, a) - target, fb = ref_length(r, b) - target;
  ck_assert_msg((fa <= 0 && fb >= 0) || (fa >= 0 && fb <= 0), "bisection: no sign change for l = %g", target);
  for (int it = 0; it < 500 && b - a > 1e-13; it++) {
    double mid = 0.5 * (a + b);
    if (mid <= a || mid >= b) break;
    double fm = ref_length(r, mid) - target;
    if ((fm <= 0) == (fa <= 0)) { a = mid; fa = fm; } else b = mid;
  }
  return 0.5 * (a + b);
}

/* ----------------------------------------------- 1. event times ----------- */

/* Run m and compare its events with the reference boundary crossings
 * l(t) = k L for every k L strictly between the start and the final length
 * the law reaches (l_reach); [ta, tb] brackets every crossing. */
static void check_events(bd_model *m, ref_law *ref, int retract, double l_start, double l_reach, double ta,
                         double tb, double t_start_ref, double t_stop_ref, const char *what) {
  const double L = m->L;
  double tb_ref[256];
  int kb[256], nb = 0;
  for (int k = 1; k * L < 1000; k++) {
    double lk = k * L;
    /* an extrusion that stops on a boundary ends with that link out (docs/theory.md 5.3):
     * its event fires at the stop; a retraction stops before its event */
    int inside = retract ? (lk < l_start && lk > l_reach) : (lk > l_start && lk < l_reach + 1e-9 * L);
    if (!inside) continue;
    ck_assert_int_lt(nb, 256);
    kb[nb] = k;
    tb_ref[nb++] = ref_time(ref, lk, ta, tb);
  }
  if (retract) /* crossings in time order: decreasing k */
    for (int i = 0; i < nb / 2; i++) {
      double t = tb_ref[i]; tb_ref[i] = tb_ref[nb - 1 - i]; tb_ref[nb - 1 - i] = t;
      int k = kb[i]; kb[i] = kb[nb - 1 - i]; kb[nb - 1 - i] = k;
    }
  rec r = {0};
  bd_run_result res;
  double wall = run_model(m, &r, &res);
  printf("%s: t_start %.12f s (ref %.12f, diff %.2e), t_stop %.12f s (ref %.12f, diff %.2e)\n", what, m->t_start,
         t_start_ref, m->t_start - t_start_ref, m->t_stop, t_stop_ref, m->t_stop - t_stop_ref);
  ck_assert_msg(fabs(m->t_start - t_start_ref) <= TOL_EVENT, "%s: t_start %.15g vs %.15g", what, m->t_start,
                t_start_ref);
  ck_assert_msg(fabs(m->t_stop - t_stop_ref) <= TOL_EVENT, "%s: t_stop %.15g vs %.15g", what, m->t_stop, t_stop_ref);
  double worst = 0;
  int wi = -1;
  for (int i = 0; i < r.nev && i < nb; i++) {
    double e = fabs(r.ev[i].t - tb_ref[i]);
    if (e > worst) { worst = e; wi = i; }
  }
  printf("%s: %d events (expected %d), max |t_event - t_ref| = %.3e s, wall %.2f s\n", what, r.nev, nb, worst,
         wall);
  if (wi >= 0) printf("   worst at boundary l = %g m: t_event %.13f, t_ref %.13f\n", kb[wi] * L, r.ev[wi].t, tb_ref[wi]);
  int last_at_stop = !retract && nb > 0 && fabs(kb[nb - 1] * L - l_reach) <= 1e-9 * L;
  ck_assert_int_eq(m->end_event, last_at_stop);
  for (int i = 0; i < r.nev; i++) { /* no event at the start or the final length (but the end rule's) */
    if (last_at_stop && i == nb - 1) {
      ck_assert_msg(r.ev[i].t == m->t_stop, "%s: the last link comes out at %.17g, not at the stop %.17g", what,
                    r.ev[i].t, m->t_stop);
      continue;
    }
    ck_assert_msg(fabs(r.ev[i].t - m->t_start) > 1e-6 && fabs(r.ev[i].t - m->t_stop) > 1e-6,
                  "%s: event %d at t = %.12g at the start (%.12g) or the stop (%.12g)", what, i, r.ev[i].t,
                  m->t_start, m->t_stop);
  }
  ck_assert_msg(r.nev == nb, "%s: %d events, expected %d", what, r.nev, nb);
  for (int i = 0; i < nb; i++) {
    const ev_rec *e = &r.ev[i];
    int k = kb[i];
    ck_assert_msg(fabs(e->t - tb_ref[i]) <= TOL_EVENT, "%s: event at l = %g: t %.13f vs ref %.13f (diff %.3g)",
                  what, k * L, e->t, tb_ref[i], e->t - tb_ref[i]);
    ck_assert_int_eq(e->kind, retract ? -1 : +1);
    /* extrusion through l = kL: k-1 -> k links; retraction: k -> k-1 */
    ck_assert_int_eq(e->nb, retract ? k : k - 1);
    ck_assert_int_eq(e->na, retract ? k - 1 : k);
  }
  ck_assert_int_eq(res.st.extrusions + res.st.retractions, nb);
  rec_free(&r);
  bd_model_free(m);
}

START_TEST(events_eq20_extrusion) {
  bd_spec s;
  wisp_spec(&s, BD_BEAM_PLANAR);
  set_eq20_extrusion(&s, 5.0, 150.0);
  s.run.hold = 5;
  bd_model *m = compile(&s);
  ref_law ref = {REF_EQ20_FROM_ZERO, 0, 0, 0, 0};
  double l_reach = ref_length(&ref, TMAX); /* 0.75 vmax tmax = 149.996 < 150: the law stops short */
  double t0 = ref_time(&ref, 5.0, 0, TMAX);
  double t1 = l_reach < 150.0 ? TMAX : ref_time(&ref, 150.0, 0, TMAX);
  printf("eq20 extrusion: the law reaches %.9f m at t_max; model l_stop %.9f m\n", l_reach, m->l_stop);
  ck_assert_double_eq_tol(m->l_stop, l_reach, 1e-9);
  check_events(m, &ref, 0, 5.0, fmin(l_reach, 150.0), 0, TMAX, t0, t1, "eq20 extrusion 5 -> 150 m");
}
END_TEST

START_TEST(events_eq21_retraction) {
  bd_spec s;
  wisp_spec(&s, BD_BEAM_PLANAR);
  set_eq21_retraction(&s, 150.0, 5.0);
  s.run.hold = 5;
  bd_model *m = compile(&s);
  ref_law ref = {REF_EQ21_FROM_START, 150.0, 0, 0, 0};
  double t1 = ref_time(&ref, 5.0, 0, TMAX);
  check_events(m, &ref, 1, 150.0, 5.0, 0, TMAX, 0.0, t1, "eq21 retraction 150 -> 5 m");
}
END_TEST

/* Constant rate, both senses; the final length sits on a link boundary, where
 * no event may fire (the run holds there). */
START_TEST(events_constant_rate) {
  bd_spec s;
  wisp_spec(&s, BD_BEAM_PLANAR);
  set_constant(&s, 0, 5.0, 40.0, 0.25);
  s.run.hold = 5;
  bd_model *m = compile(&s);
  ref_law ref = {REF_CONSTANT, 5.0, +1, 0.25, 0};
  check_events(m, &ref, 0, 5.0, 40.0, 0, 200, 0.0, ref_time(&ref, 40.0, 0, 200), "constant extrusion 5 -> 40 m");

  wisp_spec(&s, BD_BEAM_PLANAR);
  set_constant(&s, 1, 40.0, 5.0, 0.3);
  s.run.hold = 5;
  m = compile(&s);
  ref_law ref2 = {REF_CONSTANT, 40.0, -1, 0.3, 0};
  check_events(m, &ref2, 1, 40.0, 5.0, 0, 200, 0.0, ref_time(&ref2, 5.0, 0, 200), "constant retraction 40 -> 5 m");
}
END_TEST

/* ------------------------------------- 2. pure deployment: no deformation --- */

static void check_undeformed(bd_kind kind, int retract, double l0, double l1, const char *what) {
  bd_spec s;
  wisp_spec(&s, kind);
  s.rot.kind = BD_ROT_NONE;
  if (retract) set_eq21_retraction(&s, l0, l1);
  else set_eq20_extrusion(&s, l0, l1);
  s.run.hold = 5;
  bd_model *m = compile(&s);
  rec r = {0};
  bd_run_result res;
  run_model(m, &r, &res);
  int bad = 0, first_bad = -1;
  double ymax = 0, tipmax = 0;
  for (int i = 0; i < r.nrow; i++) {
    const row_rec *w = &r.row[i];
    ymax = fmax(ymax, w->ymax);
    tipmax = fmax(tipmax, fmax(fabs(w->tip[1]), fabs(w->tip[2])));
    if (w->ymax != 0.0 || w->tip[1] != 0.0 || w->tip[2] != 0.0) {
      if (first_bad < 0) first_bad = i;
      bad++;
    }
  }
  printf("%s: %d rows, %d events, n %d -> %d, max |y| = %.3g, max |tip transverse| = %.3g, rows not exact: %d\n",
         what, r.nrow, r.nev, r.row[0].n, r.row[r.nrow - 1].n, ymax, tipmax, bad);
  ck_assert_msg(bad == 0, "%s: %d rows deformed, first at t = %.9g (max |y| %.3g, tip y %.3g)", what, bad,
                r.row[first_bad].t, r.row[first_bad].ymax, r.row[first_bad].tip[1]);
  ck_assert_int_ge(r.nev, 8);
  ck_assert(r.nrow > 100);
  rec_free(&r);
  bd_model_free(m);
}

START_TEST(undeformed_without_base_motion) {
  check_undeformed(BD_BEAM_PLANAR, 0, 5.0, 150.0, "planar extrusion 5 -> 150 m, base at rest");
  check_undeformed(BD_BEAM_PLANAR, 1, 150.0, 5.0, "planar retraction 150 -> 5 m, base at rest");
  check_undeformed(BD_BEAM_SPATIAL, 0, 5.0, 50.0, "spatial extrusion 5 -> 50 m, base at rest");
  check_undeformed(BD_BEAM_SPATIAL, 1, 50.0, 5.0, "spatial retraction 50 -> 5 m, base at rest");
}
END_TEST

/* ----------------------------------------- 3. conservation at fixed n ----- */

/* Fixed-length WISP beam, initially bent (q = qk, u = uk on every hinge). */
static bd_model *fixed_beam(bd_kind kind, int links, int spin, double damping, double qk, double uk,
                            double t_end, bd_solver_kind solver, double rtol) {
  bd_spec s;
  wisp_spec(&s, kind);
  if (!spin) s.rot.kind = BD_ROT_NONE;
  s.beam.links = links;
  s.beam.damping = damping;
  int N = links * (kind == BD_BEAM_SPATIAL ? 2 : 1);
  s.nq0 = s.nu0 = N;
  s.q0 = malloc((size_t)N * sizeof(double));
  s.u0 = malloc((size_t)N * sizeof(double));
  ck_assert_ptr_nonnull(s.q0);
  ck_assert_ptr_nonnull(s.u0);
  for (int k = 0; k < N; k++) { s.q0[k] = qk; s.u0[k] = uk * (k % 2 ? -1 : 1); }
  s.run.t_end = t_end;
  s.run.rtol = rtol;
  s.run.atol = 1e-2 * rtol;
  s.run.solver = solver;
  return compile(&s);
}

/* max |X - X0| / |X0| over the rows: X the Jacobi integral or the total energy */
static double drift(const rec *r, int jacobi) {
  double x0 = jacobi ? r->row[0].jacobi : r->row[0].total, e = 0;
  for (int i = 0; i < r->nrow; i++) {
    double x = jacobi ? r->row[i].jacobi : r->row[i].total;
    e = fmax(e, fabs(x - x0) / fabs(x0));
  }
  return e;
}

/* The run's own measure (summary.json): the largest deviation over the span
 * divided by the span's energy scale, max(|h|, |E|, T + |V_s| + |V_g|, + |w.H|). */
static double drift_scaled(const rec *r, int jacobi) {
  double x0 = jacobi ? r->row[0].jacobi : r->row[0].total, dev = 0, sc = 0;
  for (int i = 0; i < r->nrow; i++) {
    const row_rec *o = &r->row[i];
    double x = jacobi ? o->jacobi : o->total;
    double esc = fmax(fabs(o->total), o->kinetic + fabs(o->spring) + fabs(o->gravity));
    if (jacobi) esc = fmax(fabs(o->jacobi), esc + fabs(o->total - o->jacobi));
    dev = fmax(dev, fabs(x - x0));
    sc = fmax(sc, esc);
  }
  return dev / sc;
}

/* The conservation runs use Adams: BDF damps oscillations numerically, and
 * at rtol 1e-10 its drift over 1000 s (2e-6 for the Jacobi integral) exceeds
 * the bound.  That this drift is the integrator's, not the model's, is shown
 * by its falling with the tolerance (about 8x per decade). */
static double jacobi_run(bd_solver_kind solver, double rtol, const char *what) {
  bd_model *m = fixed_beam(BD_BEAM_PLANAR, 10, 1, 0.0, 0.02, 0.0, 1000, solver, rtol);
  rec r = {0};
  bd_run_result res;
  double wall = run_model(m, &r, &res);
  int notok = 0;
  for (int i = 0; i < r.nrow; i++) notok += r.row[i].jacobi_ok != 1;
  double e = drift(&r, 1), eE = drift(&r, 0);
  printf("Jacobi integral, planar 10 links spinning 1 deg/s, 1000 s, %s rtol %g: h0 = %.12g J, max rel drift %.3e "
         "(run's own %.3e); energy (not conserved) varies by %.3e; %d rows, %ld steps, wall %.2f s\n",
         what, rtol, r.row[0].jacobi, e, res.jacobi_drift, eE, r.nrow, res.st.steps, wall);
  ck_assert_int_eq(notok, 0);
  ck_assert_int_eq(r.nrow, 1001);
  double es = drift_scaled(&r, 1);
  ck_assert_msg(fabs(es - res.jacobi_drift) <= 1e-3 * es + 1e-15, "run's jacobi_drift %.3g vs %.3g", res.jacobi_drift,
                es);
  /* with a constant spin about a fixed O, W_in = w.(H - H0), so the energy
   * balance's residual is the Jacobi integral's drift (docs/theory.md, Energy) */
  printf("  energy balance %.3e, Jacobi drift (run's measure) %.3e\n", res.energy_balance, es);
  ck_assert_msg(res.energy_balance <= 10 * es + 1e-12, "energy balance %.3g vs Jacobi drift %.3g", res.energy_balance,
                es);
  /* the measure is not trivially small: the energy alone is not conserved */
  ck_assert_msg(eE > 1e-2, "energy variation %.3g: the spin does not act?", eE);
  rec_free(&r);
  bd_model_free(m);
  return e;
}

START_TEST(jacobi_integral_spinning) {
  double e = jacobi_run(BD_SOLVER_ADAMS, 1e-10, "adams");
  ck_assert_msg(e < 1e-6, "Jacobi drift %.3g", e);
  double b9 = jacobi_run(BD_SOLVER_BDF_DENSE, 1e-9, "bdf");
  double b10 = jacobi_run(BD_SOLVER_BDF_DENSE, 1e-10, "bdf");
  printf("BDF Jacobi drift falls by %.2fx from rtol 1e-9 to 1e-10\n", b9 / b10);
  ck_assert_msg(b10 < 0.25 * b9, "BDF drift does not converge: %.3g at 1e-9, %.3g at 1e-10", b9, b10);
}
END_TEST

START_TEST(energy_no_base_motion) {
  static const struct { bd_kind kind; int links; const char *what; } cs[] = {
      {BD_BEAM_PLANAR, 10, "planar 10 links"}, {BD_BEAM_SPATIAL, 5, "spatial 5 links"}};
  for (int c = 0; c < 2; c++) {
    bd_model *m = fixed_beam(cs[c].kind, cs[c].links, 0, 0.0, 0.02, 0.01, 1000, BD_SOLVER_ADAMS, 1e-10);
    rec r = {0};
    bd_run_result res;
    double wall = run_model(m, &r, &res);
    double e = drift(&r, 0);
    printf("energy, %s, base at rest, 1000 s, adams rtol 1e-10: E0 = %.12g J, max rel drift %.3e; %d rows, %ld steps, wall %.2f s\n",
           cs[c].what, r.row[0].total, e, r.nrow, res.st.steps, wall);
    ck_assert_int_eq(r.nrow, 1001);
    ck_assert_msg(e < 1e-6, "%s: energy drift %.3g", cs[c].what, e);
    rec_free(&r);
    bd_model_free(m);
  }
}
END_TEST

/* With hinge damping the same measure must see the loss: E decreases at every
 * row (dE/dt = -c sum u^2) and by far more than the conservation tolerance. */
START_TEST(energy_decreases_with_damping) {
  bd_model *m = fixed_beam(BD_BEAM_PLANAR, 10, 0, 2.0, 0.02, 0.01, 300, BD_SOLVER_BDF_DENSE, 1e-10);
  rec r = {0};
  bd_run_result res;
  run_model(m, &r, &res);
  int rises = 0;
  double worst_rise = 0, min_drop = INFINITY;
  for (int i = 1; i < r.nrow; i++) {
    double dE = r.row[i].total - r.row[i - 1].total;
    if (dE >= 0) { rises++; worst_rise = fmax(worst_rise, dE); }
    else min_drop = fmin(min_drop, -dE);
  }
  double e = drift(&r, 0);
  printf("energy, planar 10 links, damping 2 N m s/rad, 300 s: E0 = %.6g J, E_end = %.6g J, rel drift %.3e, "
         "rows where E did not fall: %d (worst rise %.3g J), smallest drop per row %.3g J\n",
         r.row[0].total, r.row[r.nrow - 1].total, e, rises, worst_rise, min_drop);
  ck_assert_int_eq(rises, 0);
  ck_assert_msg(e > 1e-2, "damped energy drift %.3g: the measure does not see the loss", e);
  rec_free(&r);
  bd_model_free(m);
}
END_TEST

/* ----------------------------------------- 7. links out between events ----- */

static void check_links_at(bd_model *m, const char *what) {
  rec r = {0};
  bd_run_result res;
  run_model(m, &r, &res);
  int checked = 0, skipped = 0, mid = 0;
  for (int i = 0; i < r.nrow; i++) {
    const row_rec *w = &r.row[i];
    int near = 0;
    for (int e = 0; e < r.nev; e++) near |= fabs(r.ev[e].t - w->t) < 1e-6;
    if (near) { skipped++; continue; }
    int n = bd_deploy_links_at(m, w->t);
    bd_instant in;
    bd_instant_fixed(m, w->t, &in);
    ck_assert_msg(n == w->n, "%s: t = %.9g: bd_deploy_links_at %d, run had %d", what, w->t, n, w->n);
    ck_assert_msg(in.n == w->n && in.N == w->N, "%s: t = %.9g: bd_instant_fixed n %d N %d, run had %d %d", what,
                  w->t, in.n, in.N, w->n, w->N);
    ck_assert_msg(fabs(in.d - w->d) <= 1e-9, "%s: t = %.9g: d %.12g vs %.12g", what, w->t, in.d, w->d);
    checked++;
  }
  /* midpoints between consecutive events (and before the first, after the last) */
  for (int e = 0; e <= r.nev; e++) {
    double ta = e == 0 ? m->t_start : r.ev[e - 1].t, tb = e == r.nev ? m->t_end : r.ev[e].t;
    int nexp = e == 0 ? r.row[0].n : r.ev[e - 1].na;
    double tm = 0.5 * (ta + tb);
    bd_instant in;
    bd_instant_fixed(m, tm, &in);
    ck_assert_msg(bd_deploy_links_at(m, tm) == nexp && in.n == nexp, "%s: t = %.9g (between events): %d / %d, run %d",
                  what, tm, bd_deploy_links_at(m, tm), in.n, nexp);
    mid++;
  }
  ck_assert_int_eq(bd_deploy_initial_links(m), r.row[0].n);
  ck_assert_int_eq(bd_deploy_final_links(m), r.row[r.nrow - 1].n);
  ck_assert_int_eq(res.n_final, r.row[r.nrow - 1].n);
  printf("%s: links out agree at %d rows (%d rows at events skipped) and %d midpoints; n %d -> %d over %d events\n",
         what, checked, skipped, mid, r.row[0].n, r.row[r.nrow - 1].n, r.nev);
  ck_assert(checked > 100 && r.nev >= 6);
  rec_free(&r);
  bd_model_free(m);
}

START_TEST(links_at_matches_run) {
  bd_spec s;
  wisp_spec(&s, BD_BEAM_PLANAR);
  set_eq20_extrusion(&s, 5.0, 150.0);
  s.run.hold = 20;
  s.run.rtol = 1e-6;
  s.run.atol = 1e-8;
  check_links_at(compile(&s), "eq20 extrusion 5 -> 150 m");

  wisp_spec(&s, BD_BEAM_PLANAR);
  set_eq21_retraction(&s, 150.0, 5.0);
  s.run.hold = 20;
  s.run.rtol = 1e-6;
  s.run.atol = 1e-8;
  check_links_at(compile(&s), "eq21 retraction 150 -> 5 m");

  wisp_spec(&s, BD_BEAM_PLANAR);
  set_constant(&s, 0, 5.0, 40.0, 0.25);
  s.run.hold = 20;
  s.run.output_interval = 0.25; /* rows exactly on the events (every 20 s) */
  check_links_at(compile(&s), "constant extrusion 5 -> 40 m, rows on the events");
}
END_TEST

/* ------------------------------------------------ 8. law profile ---------- */

/* A law profile from samples (copied; the spec owns them), start, final and
 * mode from the lengths as the case reader sets them. */
static void set_profile(bd_spec *s, int n, const double *t, const double *l, const double *ld, const double *ldd) {
  bd_deploy_spec *d = &s->deploy;
  const double *src[4] = {t, l, ld, ldd};
  double **dst[4] = {&d->tab_t, &d->tab_l, &d->tab_ld, &d->tab_ldd};
  d->law = BD_DEPLOY_PROFILE;
  d->ntab = n;
  for (int k = 0; k < 4; k++) {
    *dst[k] = NULL;
    if (!src[k]) continue;
    *dst[k] = malloc((size_t)n * sizeof(double));
    ck_assert_ptr_nonnull(*dst[k]);
    memcpy(*dst[k], src[k], (size_t)n * sizeof(double));
  }
  d->start_length = l[0];
  d->final_length = l[n - 1];
  d->retract = l[n - 1] < l[0];
}

/* l(t) = 150 - 100 (1 - cos(pi t / T))/2, T = 1000 s: a smooth retraction from
 * 150 m to 50 m at rest at both ends; its derivatives k = 0..6 at t. */
#define COS_T 1000.0
static double cos_law(int k, double t) {
  const double w = 3.14159265358979323846 / COS_T;
  if (k == 0) return 100 + 50 * cos(w * t);
  double p = 50 * pow(w, k);
  switch (k % 4) {
  case 1: return -p * sin(w * t);
  case 2: return -p * cos(w * t);
  case 3: return p * sin(w * t);
  default: return p * cos(w * t);
  }
}

/* The profile of cos_law sampled every h s (accels: with l''). */
static void set_profile_cos(bd_spec *s, double h, int accels) {
  int n = (int)(COS_T / h + 0.5) + 1;
  double *t = malloc(4 * (size_t)n * sizeof(double));
  ck_assert_ptr_nonnull(t);
  double *l = t + n, *ld = l + n, *ldd = ld + n;
  for (int i = 0; i < n; i++) {
    t[i] = i * h;
    l[i] = cos_law(0, t[i]);
    ld[i] = cos_law(1, t[i]);
    ldd[i] = cos_law(2, t[i]);
  }
  ld[0] = ld[n - 1] = 0; /* sin(pi) is not 0 in doubles; the law is at rest there */
  set_profile(s, n, t, l, ld, accels ? ldd : NULL);
  free(t);
}

/* Largest errors of l, l', l'' at the mid-samples, and the largest ratio of
 * the l error to the interpolation error's leading term there (quintic:
 * |l^(6)| h^6 / (2^6 6!), cubic: |l^(4)| h^4 / (2^4 4!); l^(k) at the midpoint). */
static void profile_mid_errors(const bd_spec *s, const bd_model *m, double h, int quintic, double e[3],
                               double *ratio) {
  const bd_deploy_spec *d = m ? &m->dep : &s->deploy;
  e[0] = e[1] = e[2] = 0;
  double emax = 0, lead = 0;
  for (int i = 0; i + 1 < d->ntab; i++) {
    double t = 0.5 * (d->tab_t[i] + d->tab_t[i + 1]), x[3];
    if (m) bd_deploy_length(m, t, &x[0], &x[1], &x[2]);
    else bd_deploy_profile_eval(d, t, &x[0], &x[1], &x[2]);
    for (int k = 0; k < 3; k++) e[k] = fmax(e[k], fabs(x[k] - cos_law(k, t)));
    double el = fabs(x[0] - cos_law(0, t)), c = quintic ? fabs(cos_law(6, t)) * pow(h, 6) / (64 * 720.0)
                                                         : fabs(cos_law(4, t)) * pow(h, 4) / (16 * 24.0);
    if (el > emax) emax = el, lead = c;
  }
  *ratio = lead > 0 ? emax / lead : 0;
}

/* The interpolant against a smooth law sampled exactly.  Every 1 s the
 * quintic's error (|l^(6)| h^6/46080 ~ 1e-21 m) is far below the round-off of
 * the samples (150 m to the last bit, 1.4e-14 m; differenced twice for l''),
 * the cubic's (|l^(4)| h^4/384 = 1.3e-12 m; l'' h^2 |l^(4)|/24 = 2e-11 m/s^2)
 * just above it.  At h = 50 and 100 s the l error is the leading term of the
 * Hermite remainder, which checks the order and the coefficients. */
START_TEST(profile_interpolant) {
  /* measured: quintic 2.8e-14 m, 6.2e-14 m/s, 6.2e-16 m/s^2; cubic 1.27e-11 m, 5.3e-14 m/s, 2.03e-10 m/s^2 */
  static const double bound5[3] = {1e-13, 2e-13, 1e-14}, bound3[3] = {1.5e-11, 2e-13, 2.5e-10};
  for (int quintic = 1; quintic >= 0; quintic--) {
    bd_spec s;
    double e[3], r;
    wisp_spec(&s, BD_BEAM_PLANAR);
    set_profile_cos(&s, 1.0, quintic);
    bd_model *m = compile(&s);
    profile_mid_errors(NULL, m, 1.0, quintic, e, &r);
    const double *b = quintic ? bound5 : bound3;
    printf("profile %s, h = 1 s: mid-sample errors l %.3g m, l' %.3g m/s, l'' %.3g m/s^2\n",
           quintic ? "quintic" : "cubic", e[0], e[1], e[2]);
    for (int k = 0; k < 3; k++)
      ck_assert_msg(e[k] <= b[k], "%s h = 1: error of l^(%d) %.3g > %.3g", quintic ? "quintic" : "cubic", k, e[k],
                    b[k]);
    bd_model_free(m);
    for (double h = 50; h <= 100; h += 50) {
      wisp_spec(&s, BD_BEAM_PLANAR);
      set_profile_cos(&s, h, quintic);
      profile_mid_errors(&s, NULL, h, quintic, e, &r);
      printf("profile %s, h = %g s: mid-sample errors l %.3g m, l' %.3g m/s, l'' %.3g m/s^2; "
             "l error / leading remainder term %.4f\n", quintic ? "quintic" : "cubic", h, e[0], e[1], e[2], r);
      ck_assert_msg(fabs(r - 1) < 0.02, "%s h = %g: l error %.3g is %.4f of the Hermite remainder",
                    quintic ? "quintic" : "cubic", h, e[0], r);
      bd_spec_free(&s);
    }
  }
}
END_TEST

/* Law table (|l'| piecewise linear: l piecewise quadratic) and the cubic
 * profile of its l, l' at the knots are the same motion: the cubic Hermite
 * reproduces a quadratic exactly.  Same l, l', l'', links out, start and
 * stop, for an extrusion ending on a link boundary (the end event) and a
 * retraction whose speed falls to 0 at its end (where the table's bisection
 * stops up to 1e-6 s early and the profile stops at its last time). */
START_TEST(profile_matches_table) {
  static const double Tx[3] = {0, 20, 80}, Vx[3] = {0, 0.5, 0.5}, Tr[3] = {0, 60, 80}, Vr[3] = {0.5, 0.5, 0};
  static const double Lx[3] = {5, 10, 40}, Rx[3] = {0, 0.5, 0.5}, Lr[3] = {40, 10, 5}, Rr[3] = {-0.5, -0.5, 0};
  for (int retract = 0; retract <= 1; retract++) {
    bd_spec a, b;
    wisp_spec(&a, BD_BEAM_PLANAR);
    a.deploy.law = BD_DEPLOY_TABLE;
    a.deploy.retract = retract;
    a.deploy.start_length = retract ? 40 : 5;
    a.deploy.final_length = retract ? 5 : 40;
    a.deploy.ntab = 3;
    a.deploy.tab_t = malloc(sizeof Tx);
    a.deploy.tab_v = malloc(sizeof Tx);
    ck_assert(a.deploy.tab_t && a.deploy.tab_v);
    memcpy(a.deploy.tab_t, retract ? Tr : Tx, sizeof Tx);
    memcpy(a.deploy.tab_v, retract ? Vr : Vx, sizeof Tx);
    wisp_spec(&b, BD_BEAM_PLANAR);
    set_profile(&b, 3, retract ? Tr : Tx, retract ? Lr : Lx, retract ? Rr : Rx, NULL);
    bd_model *ma = compile(&a), *mb = compile(&b);
    const char *what = retract ? "retraction 40 -> 5 m" : "extrusion 5 -> 40 m";
    double e[3] = {0};
    int nl = 0;
    for (double t = -5; t <= 100; t += 0.0625) { /* knots, boundaries (l = kL at t = 30, 40, ...) on the grid */
      double x[3], y[3];
      bd_deploy_length(ma, t, &x[0], &x[1], &x[2]);
      bd_deploy_length(mb, t, &y[0], &y[1], &y[2]);
      for (int k = 0; k < 3; k++) e[k] = fmax(e[k], fabs(x[k] - y[k]));
      if (fabs(t - ma->t_stop) > 1e-3) {
        ck_assert_msg(bd_deploy_links_at(ma, t) == bd_deploy_links_at(mb, t), "%s: t = %g: links %d (table) %d (profile)",
                      what, t, bd_deploy_links_at(ma, t), bd_deploy_links_at(mb, t));
        nl++;
      }
    }
    printf("profile = table, %s: |dl| %.3g m, |dl'| %.3g m/s, |dl''| %.3g m/s^2 at 1681 instants, links out agree "
           "at %d; t_stop %.17g s (table) %.17g s (profile)\n", what, e[0], e[1], e[2], nl, ma->t_stop, mb->t_stop);
    for (int k = 0; k < 3; k++) ck_assert_msg(e[k] <= 1e-12, "%s: l^(%d) differs by %.3g", what, k, e[k]);
    ck_assert_int_eq(bd_deploy_initial_links(ma), bd_deploy_initial_links(mb));
    ck_assert_int_eq(bd_deploy_final_links(ma), bd_deploy_final_links(mb));
    ck_assert_int_eq(ma->end_event, mb->end_event);
    ck_assert_int_eq(mb->end_event, !retract);
    ck_assert(mb->t_start == 0 && mb->t_stop == 80 && mb->l_stop == (retract ? 5 : 40));
    ck_assert_double_eq_tol(ma->t_stop, 80, 1e-6);
    ck_assert(ma->l_stop == mb->l_stop && ma->sigma == mb->sigma);
    bd_model_free(ma);
    bd_model_free(mb);
  }
  /* the run's links out (events) and bd_deploy_links_at agree */
  static const double T2[4] = {0, 20, 110, 130}, L2[4] = {5, 10, 55, 60}, R2[4] = {0, 0.5, 0.5, 0};
  static const double A2[4] = {0.025, 0, 0, -0.025}, L3[4] = {60, 55, 10, 5}, R3[4] = {0, -0.5, -0.5, 0};
  static const double A3[4] = {-0.025, 0, 0, 0.025};
  for (int retract = 0; retract <= 1; retract++) {
    bd_spec s;
    wisp_spec(&s, BD_BEAM_PLANAR);
    set_profile(&s, 4, T2, retract ? L3 : L2, retract ? R3 : R2, retract ? A3 : A2);
    s.run.hold = 20;
    s.run.output_interval = 0.5;
    s.run.rtol = 1e-6;
    s.run.atol = 1e-8;
    check_links_at(compile(&s), retract ? "profile retraction 60 -> 5 m" : "profile extrusion 5 -> 60 m");
  }
}
END_TEST

/* The motion's start, stop and sides exactly as the samples give them, the
 * knots as breakpoints, and the monotonicity check of the interpolant. */
START_TEST(profile_start_stop) {
  static const double T[3] = {3.25, 4.5, 10.125}, L[3] = {12.5, 12.75, 23.3}, R[3] = {0, 0.4, 1.1};
  static const double A[3] = {0.1, 0, -0.2};
  bd_spec s;
  wisp_spec(&s, BD_BEAM_PLANAR);
  set_profile(&s, 3, T, L, R, A);
  ck_assert_int_eq(bd_deploy_profile_backtrack(&s.deploy, 0, NULL, NULL), 0);
  bd_model *m = compile(&s);
  ck_assert(m->t_start == 3.25 && m->t_stop == 10.125 && m->l_stop == 23.3);
  double l, ld, ldd;
  bd_deploy_state(m, 1.0, +1, &l, &ld, &ldd); /* before the start: held */
  ck_assert(l == 12.5 && ld == 0 && ldd == 0);
  bd_deploy_state(m, 3.25, -1, &l, &ld, &ldd);
  ck_assert(l == 12.5 && ld == 0 && ldd == 0);
  bd_deploy_state(m, 3.25, +1, &l, &ld, &ldd); /* the samples' rates from the start on */
  ck_assert(l == 12.5 && ld == 0 && ldd == 0.1);
  bd_deploy_state(m, 4.5, +1, &l, &ld, &ldd);
  ck_assert_double_eq_tol(l, 12.75, 4e-15);
  ck_assert_double_eq_tol(ld, 0.4, 1e-15);
  ck_assert_double_eq_tol(ldd, 0, 1e-15);
  bd_deploy_state(m, 4.5, -1, &l, &ld, &ldd); /* C2 at a knot */
  ck_assert_double_eq_tol(l, 12.75, 4e-15);
  ck_assert_double_eq_tol(ld, 0.4, 1e-15);
  ck_assert_double_eq_tol(ldd, 0, 1e-15);
  double x[3];
  bd_deploy_state(m, 4.5 - 1e-9, -1, &x[0], &x[1], &x[2]);
  ck_assert_double_eq_tol(x[0], 12.75, 1e-9);
  ck_assert_double_eq_tol(x[1], 0.4, 1e-8);
  ck_assert_double_eq_tol(x[2], 0, 1e-7);
  bd_deploy_state(m, 10.125, -1, &l, &ld, &ldd); /* the last rate: a speed jump at the stop */
  ck_assert(l == 23.3 && ld == 1.1 && ldd == -0.2);
  bd_deploy_state(m, 10.125, +1, &l, &ld, &ldd);
  ck_assert(l == 23.3 && ld == 0 && ldd == 0);
  bd_deploy_state(m, 50, +1, &l, &ld, &ldd);
  ck_assert(l == 23.3 && ld == 0 && ldd == 0);
  ck_assert_int_eq(bd_deploy_initial_links(m), 2);
  ck_assert_int_eq(bd_deploy_final_links(m), 4);
  bd_deploy_length(m, 9, &l, NULL, NULL);
  ck_assert_int_eq(bd_deploy_links_at(m, 9), (int)floor(l / 5));
  double bp[16];
  int nbp = bd_motion_breakpoints(m, 0, 100, bp, 16);
  ck_assert_int_eq(nbp, 2); /* the start and the stop: the quintic is C2 at its knot 4.5 s */
  ck_assert(bp[0] == 3.25 && bp[1] == 10.125);
  ck_assert_int_eq(bd_motion_breakpoints(m, 3.25, 100, bp, 16), 1); /* a restart at t_start */
  bd_model_free(m);

  /* monotone samples whose interpolant is not: a rate far above the secant */
  static const double R2[3] = {0, 2.5, 1.1};
  wisp_spec(&s, BD_BEAM_PLANAR);
  set_profile(&s, 3, T, L, R2, NULL);
  double t_at, back;
  ck_assert_int_eq(bd_deploy_profile_backtrack(&s.deploy, 1e-9, &t_at, &back), 1);
  printf("profile: rates [0, 2.5, 1.1] move l back %.3g m at t = %.6g s\n", back, t_at);
  ck_assert(back > 1e-4 && t_at > 3.25 && t_at < 4.5);
  bd_spec_free(&s);
}
END_TEST

int main(void) {
  setvbuf(stdout, NULL, _IOLBF, 0);
  Suite *s = suite_create("deploy");
  TCase *tc = tcase_create("events");
  tcase_set_timeout(tc, 300);
  tcase_add_test(tc, events_eq20_extrusion);
  tcase_add_test(tc, events_eq21_retraction);
  tcase_add_test(tc, events_constant_rate);
  tcase_add_test(tc, links_at_matches_run);
  suite_add_tcase(s, tc);
  tc = tcase_create("profile");
  tcase_set_timeout(tc, 300);
  tcase_add_test(tc, profile_interpolant);
  tcase_add_test(tc, profile_matches_table);
  tcase_add_test(tc, profile_start_stop);
  suite_add_tcase(s, tc);
  tc = tcase_create("undeformed");
  tcase_set_timeout(tc, 300);
  tcase_add_test(tc, undeformed_without_base_motion);
  suite_add_tcase(s, tc);
  tc = tcase_create("conservation");
  tcase_set_timeout(tc, 300);
  tcase_add_test(tc, jacobi_integral_spinning);
  tcase_add_test(tc, energy_no_base_motion);
  tcase_add_test(tc, energy_decreases_with_damping);
  suite_add_tcase(s, tc);
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  int nf = srunner_ntests_failed(sr);
  srunner_free(sr);
  return nf != 0;
}
