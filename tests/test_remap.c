/* The retraction remap (docs/theory.md 6: continuity in runs, the planar
 * closed form, the new root pointing outward, spatial, the smooth root's
 * directions kept, refusal), the solver choices on a deploying beam, and the
 * armature solve of the preconditioner. */
#include "deploy_util.h"

/* ------------------------------------------------- 4. retraction remap ----- */

static void check_remap_run(bd_model *m, int nexp, const char *what) {
  rec r = {0};
  bd_run_result res;
  double wall = run_model(m, &r, &res);
  double rp = 0, rv = 0;
  for (int i = 0; i < r.nev; i++) {
    ck_assert_int_eq(r.ev[i].kind, -1);
    ck_assert_msg(isfinite(r.ev[i].rp) && isfinite(r.ev[i].rv), "%s: event %d residuals not finite", what, i);
    rp = fmax(rp, r.ev[i].rp);
    rv = fmax(rv, r.ev[i].rv);
  }
  printf("%s: %d retractions, max remap residual %.3e m, %.3e m/s (run summary %.3e, %.3e), max tip deflection "
         "%.3f m, wall %.2f s\n",
         what, r.nev, rp, rv, res.max_remap_pos, res.max_remap_vel, res.max_tip_defl, wall);
  ck_assert_int_eq(r.nev, nexp);
  ck_assert_msg(rp <= TOL_REMAP_RUN && rv <= TOL_REMAP_RUN, "%s: residuals %.3g m, %.3g m/s", what, rp, rv);
  ck_assert(res.max_tip_defl > 0.1); /* the beam is bent when its links go in */
  rec_free(&r);
  bd_model_free(m);
}

START_TEST(remap_continuity_in_runs) {
  bd_spec s;
  wisp_spec(&s, BD_BEAM_PLANAR);
  set_eq21_retraction(&s, 150.0, 5.0);
  s.run.hold = 5;
  check_remap_run(compile(&s), 28, "planar WISP retraction 150 -> 5 m (eq21)");

  wisp_spec(&s, BD_BEAM_SPATIAL);
  s.rot.omega[0] = 0.002;
  s.rot.omega[1] = 0.001;
  s.rot.omega[2] = WISP_SPIN;
  set_constant(&s, 1, 60.0, 20.0, 0.25);
  s.run.hold = 5;
  check_remap_run(compile(&s), 7, "spatial retraction 60 -> 20 m at 0.25 m/s, w_B = [0.002, 0.001, 0.0174533]");

  /* the default model (distributed mass, smooth root): a link goes in nearly
   * straight, and the remap still matches (docs/theory.md 5.4) */
  wisp_spec(&s, BD_BEAM_PLANAR);
  s.beam.mass_distributed = 1;
  s.beam.root_paper = 0;
  set_eq21_retraction(&s, 150.0, 5.0);
  s.run.hold = 5;
  check_remap_run(compile(&s), 28, "planar WISP retraction 150 -> 5 m (eq21), smooth root, distributed mass");
  wisp_spec(&s, BD_BEAM_SPATIAL);
  s.beam.mass_distributed = 1;
  s.beam.root_paper = 0;
  s.rot.omega[0] = 0.002;
  s.rot.omega[1] = 0.001;
  s.rot.omega[2] = WISP_SPIN;
  set_constant(&s, 1, 60.0, 20.0, 0.25);
  s.run.hold = 5;
  check_remap_run(compile(&s), 7, "spatial retraction 60 -> 20 m at 0.25 m/s, smooth root, distributed mass");
}
END_TEST

/* Transverse (b2, b3) position and velocity of particle j (1-based) */
static const double *particle(const bd_model *m, const double *a, int j) { return &a[3 * (j - 1) * m->dpj]; }

/* Independent residuals: the remaining particles 1..n-1, old chain vs new. */
static void own_residuals(const bd_model *m, const bd_instant *io, const bd_instant *inw, const double *yo,
                          const double *yn, double *ep, double *ev) {
  int No = io->N, Nn = inw->N;
  double *po = malloc(3 * (size_t)No * sizeof(double)), *vo = malloc(3 * (size_t)No * sizeof(double));
  double *pn = malloc(3 * (size_t)Nn * sizeof(double)), *vn = malloc(3 * (size_t)Nn * sizeof(double));
  ck_assert(po && vo && pn && vn);
  bd_chain_velocities(m, io, yo, yo + No, po, vo, NULL, NULL);
  bd_chain_velocities(m, inw, yn, yn + Nn, pn, vn, NULL, NULL);
  *ep = *ev = 0;
  for (int j = 1; j <= inw->n; j++)
    for (int c = 1; c < 3; c++) {
      *ep = fmax(*ep, fabs(particle(m, pn, j)[c] - particle(m, po, j)[c]));
      *ev = fmax(*ev, fabs(particle(m, vn, j)[c] - particle(m, vo, j)[c]));
    }
  free(po); free(vo); free(pn); free(vn);
}

/* The planar closed form: sin theta_i^+ = (y_i - y_{i+1}) / L with y_n = 0
 * (the new root link spans from A, on the axis, to particle n-1), and its
 * time derivative cos theta_i^+ theta_i^+' = (v_i - v_{i+1}) / L. */
static double planar_closed_form(const bd_model *m, const bd_instant *io, const double *yo, const double *yn,
                                 double *es, double *ec) {
  int n = io->n;
  double *p = malloc(3 * (size_t)n * sizeof(double)), *v = malloc(3 * (size_t)n * sizeof(double));
  ck_assert(p && v);
  bd_chain_velocities(m, io, yo, yo + n, p, v, NULL, NULL);
  const double L = m->L, *qn = yn, *un = yn + (n - 1);
  double cmin = 1;
  *es = *ec = 0;
  for (int i = 1; i <= n - 1; i++) {
    double th = 0, thd = 0;
    for (int j = i; j <= n - 1; j++) { th += qn[j - 1]; thd += un[j - 1]; }
    double yi = p[3 * (i - 1) + 1], yi1 = i + 1 <= n - 1 ? p[3 * i + 1] : 0.0;
    double vi = v[3 * (i - 1) + 1], vi1 = i + 1 <= n - 1 ? v[3 * i + 1] : 0.0;
    *es = fmax(*es, fabs(sin(th) - (yi - yi1) / L));
    *ec = fmax(*ec, fabs(cos(th) * thd - (vi - vi1) / L));
    cmin = fmin(cmin, cos(th));
  }
  free(p); free(v);
  return cmin; /* smallest cos theta+: a link pointing back toward the base has cos < 0 */
}

START_TEST(remap_direct_planar) {
  bd_spec s;
  wisp_spec(&s, BD_BEAM_PLANAR);
  s.beam.links = 40;
  bd_model *m = compile(&s);
  bd_remap *rm = bd_remap_alloc(m);
  ck_assert_ptr_nonnull(rm);
  tu_rng rng = {20240917};
  const double L = m->L, t = 3.7;
  double yo[80], yn[80], wsin = 0, wcos = 0, wp = 0, wv = 0, wrp = 0, wrv = 0;
  char msg[256];
  int cases = 0;
  for (int n = 2; n <= 40; n++)
    for (int rep = 0; rep < 3; rep++) {
      double dd = -tu_range(&rng, 0.05, 0.5);
      bd_instant io, inw;
      bd_instant_fill(m, t, n, 0.0, dd, 0, &io);
      bd_instant_fill(m, t, n - 1, L, dd, 0, &inw);
      for (int k = 0; k < n; k++) { yo[k] = tu_range(&rng, -0.2, 0.2); yo[n + k] = tu_range(&rng, -0.3, 0.3); }
      double rp, rv, es, ec, ep, ev;
      int rc = bd_remap_retract(m, rm, &io, &inw, yo, yn, &rp, &rv, msg, sizeof msg);
      ck_assert_msg(rc == 0, "n = %d: remap refused: %s", n, msg);
      double cmin = planar_closed_form(m, &io, yo, yn, &es, &ec);
      ck_assert_msg(cmin > 0, "n = %d: a new link points back (cos theta %.3g)", n, cmin);
      own_residuals(m, &io, &inw, yo, yn, &ep, &ev);
      wsin = fmax(wsin, es); wcos = fmax(wcos, ec);
      wp = fmax(wp, ep); wv = fmax(wv, ev);
      wrp = fmax(wrp, rp); wrv = fmax(wrv, rv);
      ck_assert_msg(es <= TOL_CLOSED, "n = %d: |sin theta+ - (y_i - y_i+1)/L| = %.3g", n, es);
      ck_assert_msg(ec <= TOL_CLOSED, "n = %d: velocity closed form off by %.3g 1/s", n, ec);
      ck_assert_msg(ep <= TOL_CLOSED && ev <= TOL_CLOSED, "n = %d: own residuals %.3g m, %.3g m/s", n, ep, ev);
      ck_assert_msg(rp <= TOL_CLOSED && rv <= TOL_CLOSED, "n = %d: reported residuals %.3g m, %.3g m/s", n, rp, rv);
      cases++;
    }
  printf("remap planar, %d random states n = 2..40: closed form sin %.3e, d/dt %.3e 1/s; own residuals %.3e m, "
         "%.3e m/s; reported %.3e m, %.3e m/s\n",
         cases, wsin, wcos, wp, wv, wrp, wrv);

  /* A state the n-1 links cannot match: the old root link and the next both
   * at 80 deg (absolute), so the new root link would span 2 L sin 80 > L. */
  {
    const int n = 5;
    bd_instant io, inw;
    bd_instant_fill(m, t, n, 0.0, -0.2, 0, &io);
    bd_instant_fill(m, t, n - 1, L, -0.2, 0, &inw);
    memset(yo, 0, sizeof yo);
    yo[n - 1] = 80 * DEG; /* q_n: root link absolute 80 deg; q_{n-1} = 0: link n-1 also at 80 deg */
    double rp, rv;
    msg[0] = 0;
    int rc = bd_remap_retract(m, rm, &io, &inw, yo, yn, &rp, &rv, msg, sizeof msg);
    printf("remap of an unmatchable state (links n, n-1 at 80, 80 deg): rc %d, \"%s\"\n", rc, msg);
    ck_assert_int_eq(rc, -1);
    ck_assert_msg(strstr(msg, "stretch") || strstr(msg, "cannot match"), "message: %s", msg);
  }
  bd_remap_free(rm);
  bd_model_free(m);
}
END_TEST

/* Smallest b1 component of a link's direction in the chain of instant in
 * (cos theta for a planar link): negative for a link pointing back toward
 * the base. */
static double min_outward(const bd_model *m, const bd_instant *in, const double *q) {
  double *C = malloc(9 * (size_t)in->N * sizeof(double)), c = 1;
  ck_assert_ptr_nonnull(C);
  bd_chain_positions(m, in, q, NULL, NULL, C);
  for (int j = 1; j <= in->n; j++) c = fmin(c, C[9 * (j - 1) * m->dpj + 0]);
  free(C);
  return c;
}

/* Links n and n-1 at 80 and -80 deg (absolute) put particle n-1 on the axis,
 * 2 L cos 80 from A_old, inside the new anchor A_new = L b1.  The transverse
 * match has two roots for the new root link: along +b1 (out of the base) and
 * along -b1 (back into the base); only the first is a beam.  The outer links
 * keep their directions (b1 component cos 80). */
START_TEST(remap_new_root_points_outward) {
  const int n = 5;
  for (int kind = 0; kind < 3; kind++) { /* spatial bent about b3, spatial about b2, planar */
    bd_spec s;
    wisp_spec(&s, kind < 2 ? BD_BEAM_SPATIAL : BD_BEAM_PLANAR);
    s.beam.links = 8;
    bd_model *m = compile(&s);
    bd_remap *rm = bd_remap_alloc(m);
    ck_assert_ptr_nonnull(rm);
    const int dpj = m->dpj;
    /* joint j's in-plane hinge (about b3) is body index j dpj - 1, the
     * out-of-plane one (spatial, about b2) index 2j - 2 */
    int off = kind == 1 ? 0 : dpj - 1;
    double yo[40] = {0}, yn[40], rp, rv;
    yo[(n - 1) * dpj + off] = 80 * DEG;   /* root link n at 80 deg */
    yo[(n - 2) * dpj + off] = -160 * DEG; /* link n-1 at -80 deg */
    bd_instant io, inw;
    bd_instant_fill(m, 0.0, n, 0.0, -0.2, 0, &io);
    bd_instant_fill(m, 0.0, n - 1, m->L, -0.2, 0, &inw);
    char msg[256] = "";
    int rc = bd_remap_retract(m, rm, &io, &inw, yo, yn, &rp, &rv, msg, sizeof msg);
    ck_assert_msg(rc == 0, "80/-80 deg: %s", msg);
    double ep, ev, cmin = min_outward(m, &inw, yn);
    own_residuals(m, &io, &inw, yo, yn, &ep, &ev);
    const char *what = kind == 0 ? "spatial, bent about b3" : kind == 1 ? "spatial, bent about b2" : "planar";
    double C[9 * 40];
    bd_chain_positions(m, &inw, yn, NULL, NULL, C);
    double root = C[9 * (n - 2) * dpj]; /* b1 component of the new root link's direction */
    printf("remap of links n, n-1 at 80, -80 deg (%s): rc %d, residuals %.3e m %.3e m/s, new root link b1 = %.6f, "
           "smallest b1 of a new link %.6f (cos 80 = %.6f)\n",
           what, rc, ep, ev, root, cmin, cos(80 * DEG));
    ck_assert_msg(root > 0.999, "%s: the new root link points back into the base (b1 component %.6f)", what, root);
    ck_assert(ep <= TOL_CLOSED && ev <= TOL_CLOSED);
    ck_assert_msg(fabs(cmin - cos(80 * DEG)) < 1e-9, "%s: smallest b1 %.9f", what, cmin);
    bd_remap_free(rm);
    bd_model_free(m);
  }
}
END_TEST

START_TEST(remap_direct_spatial) {
  bd_spec s;
  wisp_spec(&s, BD_BEAM_SPATIAL);
  s.beam.links = 20;
  bd_model *m = compile(&s);
  bd_remap *rm = bd_remap_alloc(m);
  ck_assert_ptr_nonnull(rm);
  tu_rng rng = {777};
  double yo[80], yn[80], wp = 0, wv = 0, wrp = 0, wrv = 0;
  char msg[256];
  int cases = 0;
  for (int n = 2; n <= 20; n++)
    for (int rep = 0; rep < 3; rep++) {
      double dd = -tu_range(&rng, 0.05, 0.5);
      bd_instant io, inw;
      bd_instant_fill(m, 1.0, n, 0.0, dd, 0, &io);
      bd_instant_fill(m, 1.0, n - 1, m->L, dd, 0, &inw);
      for (int k = 0; k < io.N; k++) { yo[k] = tu_range(&rng, -0.2, 0.2); yo[io.N + k] = tu_range(&rng, -0.3, 0.3); }
      double rp, rv, ep, ev;
      int rc = bd_remap_retract(m, rm, &io, &inw, yo, yn, &rp, &rv, msg, sizeof msg);
      ck_assert_msg(rc == 0, "n = %d: remap refused: %s", n, msg);
      own_residuals(m, &io, &inw, yo, yn, &ep, &ev);
      wp = fmax(wp, ep); wv = fmax(wv, ev);
      wrp = fmax(wrp, rp); wrv = fmax(wrv, rv);
      ck_assert_msg(ep <= TOL_CLOSED && ev <= TOL_CLOSED, "n = %d: own residuals %.3g m, %.3g m/s", n, ep, ev);
      ck_assert_msg(rp <= TOL_CLOSED && rv <= TOL_CLOSED, "n = %d: reported residuals %.3g m, %.3g m/s", n, rp, rv);
      cases++;
    }
  printf("remap spatial, %d random states n = 2..20: own residuals %.3e m, %.3e m/s; reported %.3e m, %.3e m/s\n",
         cases, wp, wv, wrp, wrv);
  bd_remap_free(rm);
  bd_model_free(m);
}
END_TEST

/* With the smooth root (docs/theory.md 5.4, 6.1) the remap is the time
 * reverse of a birth: the remaining links keep their directions and their
 * rotation rates relative to B, the whole chain moving by the old root link's
 * transverse offset and velocity.  Planar: the new root joint takes
 * q_{n-1} + q_n (and the rates add), the others keep theirs; spatial: every
 * remaining link's direction b1 and the transverse velocity of its outer end
 * relative to its inner end are the old ones. */
/* kind: planar, spatial; keep: 0 the shift rule of a retraction that may also
 * extrude (law feedback: directions and rotation rates kept), 1 the prescribed
 * retraction's (docs/theory.md 5.4, 6.1: directions and the particles'
 * transverse velocities kept). */
START_TEST(remap_smooth_keeps_directions) {
  for (int kk = 0; kk < 4; kk++) {
    const int kind = kk & 1, keep = kk >> 1;
    bd_spec s;
    wisp_spec(&s, kind ? BD_BEAM_SPATIAL : BD_BEAM_PLANAR);
    s.beam.mass_distributed = 1;
    s.beam.root_paper = 0;
    s.deploy.law = BD_DEPLOY_CONSTANT;
    s.deploy.retract = 1;
    s.deploy.speed = 0.2;
    s.deploy.start_length = 20 * WISP_L;
    s.deploy.final_length = 2 * WISP_L;
    s.run.t_end = 1.0;
    bd_model *m = compile(&s);
    ck_assert(m->smooth && m->retract_law);
    m->retract_law = keep; /* keep = 0: the rule a feedback law's retraction uses */
    bd_remap *rm = bd_remap_alloc(m);
    ck_assert_ptr_nonnull(rm);
    tu_rng rng = {4242 + kind};
    double yo[80], yn[80], wq = 0, wd = 0, wv = 0, wrp = 0, wrv = 0;
    double *Co = malloc(9 * 40 * sizeof(double)), *Cn = malloc(9 * 40 * sizeof(double));
    double *po = malloc(3 * 40 * sizeof(double)), *vo = malloc(3 * 40 * sizeof(double));
    double *pn = malloc(3 * 40 * sizeof(double)), *vn = malloc(3 * 40 * sizeof(double));
    ck_assert(Co && Cn && po && vo && pn && vn);
    char msg[256];
    for (int n = 2; n <= 20; n++)
      for (int rep = 0; rep < 3; rep++) {
        double dd = -tu_range(&rng, 0.05, 0.5);
        bd_instant io, inw;
        bd_instant_fill(m, 2.0, n, 0.0, dd, 0, &io);
        bd_instant_fill(m, 2.0, n - 1, m->L, dd, 0, &inw);
        for (int k = 0; k < io.N; k++) { yo[k] = tu_range(&rng, -0.2, 0.2); yo[io.N + k] = tu_range(&rng, -0.3, 0.3); }
        double rp, rv;
        int rc = bd_remap_retract(m, rm, &io, &inw, yo, yn, &rp, &rv, msg, sizeof msg);
        ck_assert_msg(rc == 0, "n = %d: remap refused: %s", n, msg);
        wrp = fmax(wrp, rp); wrv = fmax(wrv, rv);
        ck_assert_msg(rp <= TOL_CLOSED && rv <= TOL_CLOSED, "n = %d: reported residuals %.3g m, %.3g m/s", n, rp, rv);
        if (!kind) { /* planar: the closed form */
          for (int k = 0; k < n - 1; k++) {
            double q = yo[k] + (k == n - 2 ? yo[n - 1] : 0), u = yo[n + k] + (k == n - 2 ? yo[2 * n - 1] : 0);
            wq = fmax(wq, fabs(remainder(yn[k] - q, 2 * M_PI)));
            if (!keep) wq = fmax(wq, fabs(yn[n - 1 + k] - u));
          }
        }
        /* directions and relative transverse velocities of every remaining link */
        bd_chain_positions(m, &io, yo, NULL, NULL, Co);
        bd_chain_positions(m, &inw, yn, NULL, NULL, Cn);
        bd_beam_ends(m, &io, yo, yo + io.N, po, vo);
        bd_beam_ends(m, &inw, yn, yn + inw.N, pn, vn);
        for (int j = 0; j < n - 1; j++) {
          int k = j * m->dpj;
          for (int c = 0; c < 3; c++) wd = fmax(wd, fabs(Co[9 * k + 3 * c] - Cn[9 * k + 3 * c])); /* b1 in B */
          for (int c = 1; c < 3; c++) {
            double dvo = vo[3 * k + c] - (j + 1 < n - 1 ? vo[3 * (k + m->dpj) + c] : vo[3 * (n - 1) * m->dpj + c]);
            double dvn = vn[3 * k + c] - (j + 1 < n - 1 ? vn[3 * (k + m->dpj) + c] : 0.0);
            wv = fmax(wv, keep ? fabs(vo[3 * k + c] - vn[3 * k + c]) : fabs(dvo - dvn));
          }
        }
      }
    printf("remap %s, smooth root, %s, 57 random states n = 2..20: closed form %.3e, link directions %.3e, "
           "%s transverse velocities %.3e m/s; reported residuals %.3e m, %.3e m/s\n",
           kind ? "spatial" : "planar", keep ? "prescribed retraction" : "feedback law", wq, wd,
           keep ? "particles'" : "links' relative", wv, wrp, wrv);
    ck_assert_msg(wq <= TOL_CLOSED, "planar closed form off by %.3g", wq);
    ck_assert_msg(wd <= 1e-12 && wv <= 1e-12, "directions %.3g, velocities %.3g", wd, wv);
    free(Co); free(Cn); free(po); free(vo); free(pn); free(vn);
    bd_remap_free(rm);
    bd_model_free(m);
  }
}
END_TEST

/* A run whose retraction cannot be remapped stops cleanly (status 1, the reason). */
START_TEST(remap_failure_stops_run) {
  bd_spec s;
  wisp_spec(&s, BD_BEAM_PLANAR);
  s.rot.kind = BD_ROT_NONE;
  set_constant(&s, 1, 10.0001, 5.0, 1.0); /* 2 links, d = 1e-4 m: the event at t = 1e-4 s */
  s.run.hold = 1;
  s.nq0 = 2;
  s.q0 = calloc(2, sizeof(double));
  ck_assert_ptr_nonnull(s.q0);
  s.q0[1] = 80 * DEG; /* root link at 80 deg, tip link straight on it */
  bd_model *m = compile(&s);
  rec r = {0};
  bd_run_opts o;
  memset(&o, 0, sizeof o);
  o.on_row = on_row;
  o.on_event = on_event;
  o.ctx = &r;
  bd_run_result res;
  int rc = bd_run(m, &o, &res);
  printf("unmatchable retraction in a run: rc %d, status %d, t_reached %.9g s, events %d: %s\n", rc, res.status,
         res.t_reached, r.nev, res.reason);
  ck_assert_int_eq(rc, 1);
  ck_assert_int_eq(res.status, 1);
  ck_assert_int_eq(r.nev, 0);
  ck_assert(strstr(res.reason, "stretch") || strstr(res.reason, "cannot match"));
  ck_assert_double_eq_tol(res.t_reached, 1e-4, 1e-9);
  rec_free(&r);
  bd_model_free(m);
}
END_TEST

/* ---------------------------------------------------------- 5. solvers ---- */

START_TEST(solvers_agree) {
  static const struct { bd_solver_kind k; const char *name; } sv[] = {
      {BD_SOLVER_BDF_DENSE, "bdf dense"},
      {BD_SOLVER_BDF_GMRES, "bdf gmres"},
      {BD_SOLVER_BDF_PGMRES, "bdf pgmres"},
      {BD_SOLVER_ADAMS, "adams"}};
  enum { NS = 4 };
  double tipy[NS], evt[NS][16];
  int nev[NS];
  for (int i = 0; i < NS; i++) {
    bd_spec s;
    wisp_spec(&s, BD_BEAM_PLANAR);
    set_eq20_extrusion(&s, 5.0, 40.0);
    s.run.hold = 10;
    s.run.rtol = 1e-9;
    s.run.atol = 1e-10;
    s.run.solver = sv[i].k;
    bd_model *m = compile(&s);
    rec r = {0};
    bd_run_result res;
    double wall = run_model(m, &r, &res);
    tipy[i] = r.row[r.nrow - 1].tip[1];
    nev[i] = r.nev;
    ck_assert_int_le(r.nev, 16);
    for (int e = 0; e < r.nev; e++) evt[i][e] = r.ev[e].t;
    printf("solver %-10s: t_end %.6f s, n %d, tip_y %.12f m, %d events, %ld steps, %ld rhs, %ld lin iters, "
           "wall %.2f s\n",
           sv[i].name, r.row[r.nrow - 1].t, r.row[r.nrow - 1].n, tipy[i], r.nev, res.st.steps, res.st.rhs_evals,
           res.st.lin_iters, wall);
    rec_free(&r);
    bd_model_free(m);
  }
  double dtip = 0, dev = 0;
  for (int i = 0; i < NS; i++)
    for (int j = 0; j < NS; j++) {
      dtip = fmax(dtip, fabs(tipy[i] - tipy[j]));
      ck_assert_int_eq(nev[i], nev[j]);
      for (int e = 0; e < nev[i]; e++) dev = fmax(dev, fabs(evt[i][e] - evt[j][e]));
    }
  printf("solvers: max tip_y spread %.3e m, max event-time spread %.3e s\n", dtip, dev);
  ck_assert_int_eq(nev[0], 7); /* 10 .. 35 m, and 40 m at the stop (docs/theory.md 5.3) */
  ck_assert_msg(dtip <= 1e-5, "tip_y spread %.3g m", dtip);
  ck_assert_msg(dev <= TOL_EVENT, "event-time spread %.3g s", dev);
}
END_TEST

/* ------------------------------------------------ 6. armature solve ------- */

START_TEST(ordern_armature_solve) {
  tu_rng rng = {4242};
  double worst = 0, worst_bw = 0;
  int cases = 0, worstN = 0;
  for (int trial = 0; trial < 60; trial++) {
    bd_kind kind = trial % 2 ? BD_BEAM_SPATIAL : BD_BEAM_PLANAR;
    int n = 1 + (int)(tu_uniform(&rng) * 30);
    bd_spec s;
    bd_spec_init(&s);
    s.kind = kind;
    s.beam.links = n;
    s.beam.L = tu_range(&rng, 0.5, 5);
    s.beam.rho = tu_range(&rng, 0.1, 2);
    s.beam.EI = tu_range(&rng, 10, 5000);
    s.beam.tip_mass = trial % 3 == 0 ? tu_range(&rng, 0, 5) : 0;
    s.rot.kind = BD_ROT_CONSTANT;
    for (int c = 0; c < 3; c++) s.rot.omega[c] = tu_range(&rng, -0.1, 0.1);
    bd_model *m = compile(&s);
    bd_instant in;
    bd_instant_fill(m, tu_range(&rng, 0, 100), n, tu_range(&rng, 0, m->L), tu_range(&rng, -0.5, 0.5),
                    tu_range(&rng, -0.1, 0.1), &in);
    const int N = in.N;
    double *q = malloc((size_t)N * sizeof(double)), *u = calloc((size_t)N, sizeof(double));
    double *D = malloc((size_t)N * sizeof(double)), *tau = malloc((size_t)N * sizeof(double));
    double *x = malloc((size_t)N * sizeof(double)), *rhs = malloc((size_t)N * sizeof(double));
    double *M = malloc((size_t)N * N * sizeof(double));
    ck_assert(q && u && D && tau && x && rhs && M);
    double qamp = trial % 4 == 3 ? 1.0 : 0.3;
    for (int k = 0; k < N; k++) {
      q[k] = tu_range(&rng, -qamp, qamp);
      /* armature over many decades, some zero (massless intermediates keep a zero one) */
      D[k] = tu_uniform(&rng) < 0.2 ? 0.0 : pow(10.0, tu_range(&rng, -3, 4));
      tau[k] = tu_range(&rng, -1, 1);
    }
    int useD = trial % 5 != 4; /* some trials with D = NULL */
    bd_work *ws = bd_work_alloc(m->nmax);
    bd_dense *dw = bd_dense_alloc(m->nmax);
    ck_assert(ws && dw);
    ck_assert_int_eq(bd_ordern_factor(m, ws, &in, q, useD ? D : NULL), 0);
    bd_ordern_solve(m, ws, N, tau, x);
    ck_assert_int_eq(bd_dense_system(m, dw, &in, q, u, M, rhs), 0);
    double rmax = 0, tmax = 0, Mn = 0, xmax = 0;
    for (int i = 0; i < N; i++) {
      double ri = -tau[i], rown = 0;
      for (int j = 0; j < N; j++) {
        double a = M[(size_t)i * N + j] + (useD && i == j ? D[i] : 0.0);
        ri += a * x[j];
        rown += fabs(a);
      }
      rmax = fmax(rmax, fabs(ri));
      tmax = fmax(tmax, fabs(tau[i]));
      xmax = fmax(xmax, fabs(x[i]));
      Mn = fmax(Mn, rown);
    }
    double rel = rmax / tmax, bw = rmax / (Mn * xmax + tmax);
    if (rel > worst) { worst = rel; worstN = N; }
    worst_bw = fmax(worst_bw, bw);
    ck_assert_msg(rel < 1e-10, "trial %d (%s n = %d, D %s): relative residual %.3g (backward error %.3g)", trial,
                  kind == BD_BEAM_SPATIAL ? "spatial" : "planar", n, useD ? "random" : "NULL", rel, bw);
    cases++;
    free(q); free(u); free(D); free(tau); free(x); free(rhs); free(M);
    bd_work_free(ws);
    bd_dense_free(dw);
    bd_model_free(m);
  }
  printf("(M + D)^-1 by the order-n passes, %d random beams: max |(M+D)x - tau| / |tau| = %.3e (N = %d), "
         "max backward error %.3e\n",
         cases, worst, worstN, worst_bw);
}
END_TEST

int main(void) {
  setvbuf(stdout, NULL, _IOLBF, 0);
  Suite *s = suite_create("remap");
  TCase *tc;
  tc = tcase_create("remap");
  tcase_set_timeout(tc, 300);
  tcase_add_test(tc, remap_continuity_in_runs);
  tcase_add_test(tc, remap_direct_planar);
  tcase_add_test(tc, remap_new_root_points_outward);
  tcase_add_test(tc, remap_direct_spatial);
  tcase_add_test(tc, remap_smooth_keeps_directions);
  tcase_add_test(tc, remap_failure_stops_run);
  suite_add_tcase(s, tc);
  tc = tcase_create("solvers");
  tcase_set_timeout(tc, 300);
  tcase_add_test(tc, solvers_agree);
  tcase_add_test(tc, ordern_armature_solve);
  suite_add_tcase(s, tc);
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  int nf = srunner_ntests_failed(sr);
  srunner_free(sr);
  return nf != 0;
}
