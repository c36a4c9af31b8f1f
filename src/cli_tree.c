/* boomdyn check and run on a case of several booms on one base (`beams:`,
 * docs/user-guide.md "Several booms"): the tree's reader (casebeams.c), what
 * it compiled, and the run: the folder claimed as `boomdyn run` claims it,
 * case.yaml, bd_tree_run, how it ended; accel, the tree's accelerations at a
 * state (order-n or dense).  A tree's run writes no restart.yaml and no
 * checkpoints; modes, continue and run --method dense or modal are refused
 * with why. */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "boomdyn.h"
#include "cli.h"

static const char *const law_names[] = {"fixed length", "eq20", "eq21", "constant", "table", "feedback", "profile"};

static int nonzero3(const double *v) { return v[0] != 0 || v[1] != 0 || v[2] != 0; }

/* What the reader compiled, at the instant t. */
static void print_tree(const bd_case_tree *ct, const char *file, double t) {
  const bd_tree *T = &ct->tree;
  const bd_model *m0 = ct->model[0];
  int ndof = bd_tree_nbase(T);
  printf("%s: ok\n", file);
  printf("model: %s\ntree: %d booms, %s, base %s\n", ct->name, T->K, T->planar ? "planar" : "spatial",
         T->free ? "free" : "prescribed");
  if (T->free) {
    const double *I = T->inertia, *w = m0->fb.omega0;
    printf("base: mass %.9g kg (with the stowed booms), com [%.9g, %.9g, %.9g] m, inertia diagonal [%.9g, %.9g, %.9g] "
           "kg m^2, initial omega [%.9g, %.9g, %.9g] rad/s\n", T->mass, T->com[0], T->com[1], T->com[2], I[0], I[4],
           I[8], w[0], w[1], w[2]);
    if (nonzero3(T->force) || nonzero3(T->torque))
      printf("base loads: force [%.9g, %.9g, %.9g] N, torque [%.9g, %.9g, %.9g] N m\n", T->force[0], T->force[1],
             T->force[2], T->torque[0], T->torque[1], T->torque[2]);
  }
  printf("at t = %.9g s:\n", t);
  for (int k = 0; k < T->K; k++) {
    const bd_model *m = ct->model[k];
    const double *C = T->C[k], *o = T->o[k];
    bd_instant in;
    bd_instant_fixed(m, t, &in);
    ndof += in.N;
    printf("boom %s: exit [%.9g, %.9g, %.9g] m, direction [%.9g, %.9g, %.9g]", ct->boom_name[k], o[0], o[1], o[2],
           C[0], C[3], C[6]);
    if (!T->planar) printf(", b3 [%.9g, %.9g, %.9g]", C[2], C[5], C[8]); /* from normal */
    printf("\n  L %.9g m, rho %.9g kg/m, EI %.9g N m^2, tip mass %.9g kg; links n %d, d %.9g m, bodies N %d, "
           "length %.9g m\n", m->L, m->rho, m->EI, m->tip_mass, in.n, in.d, in.N, in.n * m->L + in.d);
    if (m->deploying)
      printf("  deployment: %s, %s %.9g -> %.9g m, from t = %.9g s to %.9g s, links %d -> %d\n",
             law_names[m->dep.law], m->dep.retract ? "retract" : "extrude", m->dep.start_length, m->dep.final_length,
             m->t_start, m->t_stop, bd_deploy_initial_links(m), bd_deploy_final_links(m));
    else
      printf("  deployment: none (fixed length)\n");
  }
  printf("state: %d numbers (q, u of every boom%s)\n", 2 * (ndof - bd_tree_nbase(T)) + bd_tree_nbase(T),
         T->free ? ", then the base's" : "");
  printf("tolerances: rtol %.9g atol %.9g\n", m0->run.rtol, m0->run.atol);
  if (m0->t_end >= 0)
    printf("run: %.9g s to %.9g s, a row every %.9g s; run.solver: %s (summary.json: how the tree's run takes it)\n",
           m0->t_run, m0->t_end, m0->run.output_interval, bd_solver_name(m0->run.solver));
  else
    printf("run: from %.9g s, ends: (run.t_end not given); run.solver: %s\n", m0->t_run, bd_solver_name(m0->run.solver));
}

static double since(const struct timespec *t0) {
  struct timespec t1;
  clock_gettime(CLOCK_MONOTONIC, &t1);
  return (double)(t1.tv_sec - t0->tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0->tv_nsec);
}

/* What a boom's compiled model warns of (its deployment's end, a forced solver), on stderr. */
static void boom_warnings(const bd_case_tree *ct, const char *file) {
  for (int k = 0; k < ct->K; k++) {
    const bd_model *m = ct->model[k];
    if (m->warning[0]) fprintf(stderr, "boomdyn: %s: warning: %s: %s\n", file, ct->boom_name[k], m->warning);
    if (m->dep_warning[0]) fprintf(stderr, "boomdyn: %s: warning: %s: %s\n", file, ct->boom_name[k], m->dep_warning);
  }
}

/* The run into its folder: claimed, case.yaml first, bd_tree_run, the closing line. */
static int run_tree(const bd_case_tree *ct, const cli *c) {
  char dir[BD_OUTDIR_MAX + 8], cpath[BD_OUTDIR_MAX + 32], err[1024];
  const bd_model *m0 = ct->model[0];
  if (bd_cli_run_dir(c, ct->name, dir, sizeof dir)) return 2;
  if (m0->t_end < 0) {
    fprintf(stderr, "boomdyn: %s: run.t_end: expected an end time in s (required when no boom deploys)\n", c->file);
    return 2;
  }
  bd_outdir od;
  if (bd_outdir_claim(dir, c->file, c->force, &od, err, sizeof err)) {
    fprintf(stderr, "boomdyn: %s\n", err);
    return 2;
  }
  snprintf(cpath, sizeof cpath, "%s/case.yaml", dir);
  if (bd_cli_write_case(od.dfd, "case.yaml", c->file, c->set, c->nset, cpath, NULL, err, sizeof err)) {
    fprintf(stderr, "boomdyn: run failed: %s\n", err);
    bd_outdir_release(&od);
    return 1;
  }
  bd_tree_run_opts o;
  memset(&o, 0, sizeof o);
  o.outdir = dir;
  o.claim = &od;
  for (int k = 0; k < ct->K; k++) o.name[k] = ct->boom_name[k];
  o.progress = !c->quiet && isatty(fileno(stderr));
  o.stop = bd_cli_stop();
  bd_tree_run_result *r = calloc(1, sizeof *r);
  if (!r) {
    fprintf(stderr, "boomdyn: out of memory\n");
    bd_outdir_release(&od);
    return 1;
  }
  boom_warnings(ct, c->file);
  struct timespec t0;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  int rc = bd_tree_run(&ct->tree, &o, r);
  double wall = since(&t0);
  if (rc == 2) { /* it could not start: a key's message ("run.solver: ...") at the key */
    const char *colon = strstr(r->reason, ": ");
    if (colon && !memchr(r->reason, ' ', (size_t)(colon - r->reason)) &&
        (!strncmp(r->reason, "run.", 4) || !strncmp(r->reason, "base.", 5) || !strncmp(r->reason, "beams", 5))) {
      bd_case_locate(c->file, c->set, c->nset, r->reason, err, sizeof err);
      fprintf(stderr, "boomdyn: %s\n", err);
    } else {
      fprintf(stderr, "boomdyn: %s: %s\n", c->file, r->reason);
    }
    unlinkat(od.dfd, "case.yaml", 0); /* nothing ran */
  } else if (r->status == BD_RUN_INTERRUPTED) {
    int sig = *o.stop ? *o.stop : SIGINT;
    fprintf(stderr, "boomdyn: %s: interrupted by %s at t = %.9g s; results up to then in %s/\n", c->file,
            bd_cli_signal_name(sig), r->t_reached, dir);
    rc = 128 + sig;
  } else {
    if (rc == 1) fprintf(stderr, "boomdyn: run failed: %s\n", r->reason);
    for (int i = 0; i < r->nwarn && i < 8; i++) fprintf(stderr, "boomdyn: %s: warning: %s\n", c->file, r->warn[i]);
    if (!c->quiet || rc) {
      char booms[BD_TREE_MAX * 96] = "", drift[96] = "", spin[64] = "";
      size_t j = 0;
      for (int k = 0; k < ct->K; k++)
        j += (size_t)snprintf(booms + j, sizeof booms - j, "%s%s %.4g m (%d out, %d in)", k ? ", " : "",
                              ct->boom_name[k], r->length_final[k], r->extrusions[k], r->retractions[k]);
      if (!isnan(r->H_drift)) snprintf(drift, sizeof drift, ", H drift %.1e, p drift %.1e", r->H_drift, r->p_drift);
      if (isfinite(r->spin_rpm[0]) && isfinite(r->spin_rpm[1]))
        snprintf(spin, sizeof spin, "; spin %.6g -> %.6g rpm", r->spin_rpm[0], r->spin_rpm[1]);
      fprintf(stderr,
              "boomdyn: %s: %s at t = %.9g s in %.2f s wall, %ld steps; %s%s%s, energy balance %.1e; results in "
              "%s/\n",
              c->file, rc ? "failed" : "completed", r->t_reached, wall, r->steps, booms, spin, drift,
              r->energy_balance, dir);
    }
  }
  free(r);
  bd_outdir_release(&od);
  return rc;
}

/* boomdyn accel on a tree: STATE y = [q_1, u_1, ..., q_K, u_K] (each boom's
 * chain at t), then optionally a free B's state; prints every boom's u'
 * (boom after boom), then a_O, alpha_B when B's state was given (the order-n
 * passes of tree.c, or with --method dense its dense judge). */
static int tree_accel(const bd_case_tree *ct, const cli *c, double t) {
  const bd_tree *T = &ct->tree;
  const int nb = bd_tree_nbase(T);
  bd_instant in[BD_TREE_MAX], b;
  int Nt = 0, rc = 1;
  for (int k = 0; k < T->K; k++) {
    bd_instant_fixed(ct->model[k], t, &in[k]);
    Nt += in[k].N;
  }
  if (!T->free) { /* B's motion: boom 1's at O, into each boom's frame (13.9a) */
    bd_instant_fixed(ct->model[0], t, &b);
    for (int k = 0; k < T->K; k++) bd_tree_boom_instant(T, k, b.w, b.vO, b.alpha, b.aO, &in[k]);
  }
  double *y = malloc((2 * (size_t)Nt + 13) * sizeof(double)), *ud = malloc(((size_t)Nt + 1) * sizeof(double)),
         acc[6] = {0};
  bd_tree_work *W = NULL;
  bd_dense *dw[BD_TREE_MAX] = {NULL};
  long cnt;
  if (!y || !ud) { fprintf(stderr, "boomdyn: out of memory\n"); goto done; }
  if (bd_cli_read_state(y, 2L * Nt + nb, &cnt)) { rc = 2; goto done; }
  if (cnt != 2L * Nt && !(nb && cnt == 2L * Nt + nb)) {
    fprintf(stderr, "boomdyn: stdin: expected %d numbers (q, u of every boom at t = %.9g s: %d bodies)%s, got %s%ld\n",
            2 * Nt, t, Nt, nb ? ", or with the base's state after them" : "", cnt > 2L * Nt + nb ? "more than " : "",
            cnt > 2L * Nt + nb ? 2L * Nt + nb : cnt);
    rc = 2;
    goto done;
  }
  if (nb && cnt == 2L * Nt) bd_freebase_initial(ct->model[0], y + 2 * Nt); /* B at its initial state */
  int bad;
  if (!strcmp(c->method, "dense")) {
    for (int k = 0; k < T->K; k++)
      if (!(dw[k] = bd_dense_alloc(ct->model[k]->nmax))) { fprintf(stderr, "boomdyn: out of memory\n"); goto done; }
    bad = bd_dense_tree_accel(T, dw, in, y, ud, acc);
  } else {
    if (!(W = bd_tree_work_alloc(T))) { fprintf(stderr, "boomdyn: out of memory\n"); goto done; }
    bad = bd_tree_accel(T, W, in, y, ud, acc);
  }
  for (int k = 0; !bad && k < Nt; k++) bad = !isfinite(ud[k]);
  if (bad) {
    fprintf(stderr, "boomdyn: t = %.9g: singular mass matrix or a non-finite acceleration at this state\n", t);
    goto done;
  }
  for (int k = 0; k < Nt; k++) printf("%.17g\n", ud[k]);
  for (int k = 0; nb && cnt > 2L * Nt && k < 6; k++) printf("%.17g\n", acc[k]); /* a_O, alpha_B (B basis) */
  rc = fflush(stdout) || ferror(stdout) ? 1 : 0;
done:
  for (int k = 0; k < BD_TREE_MAX; k++) bd_dense_free(dw[k]);
  bd_tree_work_free(W);
  free(y);
  free(ud);
  return rc;
}

int cmd_tree(const cli *c) {
  if (strcmp(c->cmd, "check") && strcmp(c->cmd, "run") && strcmp(c->cmd, "accel")) {
    fprintf(stderr, "boomdyn: %s: %s: a case with beams: (several booms) takes check, run and accel only%s\n", c->cmd,
            c->file, !strcmp(c->cmd, "continue") ? " (a tree's run is not continued)" : "");
    return 2;
  }
  if (!strcmp(c->cmd, "run") && strcmp(c->method, "ordern")) {
    fprintf(stderr, "boomdyn: run: %s: --method %s: a tree of booms runs the order-n method only\n", c->file,
            c->method);
    return 2;
  }
  bd_case_tree *ct = malloc(sizeof *ct);
  char err[1024];
  if (!ct) { fprintf(stderr, "boomdyn: out of memory\n"); return 1; }
  if (bd_case_tree_read_set(c->file, c->set, c->nset, ct, err, sizeof err)) {
    fprintf(stderr, "boomdyn: %s\n", err);
    free(ct);
    return 2;
  }
  int rc = 0;
  if (!strcmp(c->cmd, "check")) {
    print_tree(ct, c->file, c->t_given ? c->t : ct->model[0]->t_run);
    boom_warnings(ct, c->file);
  } else if (!strcmp(c->cmd, "accel")) {
    rc = tree_accel(ct, c, c->t_given ? c->t : ct->model[0]->t_run);
  } else {
    bd_cli_catch_signals();
    rc = run_tree(ct, c);
  }
  bd_case_tree_free(ct);
  free(ct);
  return rc;
}
