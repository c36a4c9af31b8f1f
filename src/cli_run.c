/* The run commands of the command line (README, Commands): boomdyn run and
 * boomdyn continue.  A run claims its folder, writes case.yaml, runs
 * (bd_run) with checkpoints, writes restart.yaml and says how it ended; the
 * stop signals and the crash salvage of a controller plugin live here, the
 * only global state of the binary (a signal handler's). */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "boomdyn.h"
#include "cli.h"
#include "output.h"

/* The signal that asked the run to stop (0: none) and when it came; set by
 * on_signal only. */
static volatile sig_atomic_t stop_signal = 0;
static struct timespec stop_when;

/* The first stop signal asks the run to stop at its next step.  Another one
 * within STOP_SAME_S of it is the same request delivered twice: timeout(1)
 * signals the process and then its process group, and a batch system may do
 * the same, so taking that second copy as "end now" would kill the run
 * before it wrote anything.  One that comes later ends the process at once
 * (the default action).  clock_gettime, signal and raise are
 * async-signal-safe (POSIX.1-2008). */
#define STOP_SAME_S 0.5
static void on_signal(int sig) {
  int saved = errno;
  struct timespec now;
  clock_gettime(CLOCK_MONOTONIC, &now);
  if (!stop_signal) {
    stop_when = now;
    stop_signal = sig;
  } else if ((double)(now.tv_sec - stop_when.tv_sec) + 1e-9 * (double)(now.tv_nsec - stop_when.tv_nsec) >= STOP_SAME_S) {
    signal(sig, SIG_DFL);
    raise(sig);
  }
  errno = saved;
}

/* The signals that stop a run at its next step (on_signal): the terminal's
 * and the batch systems' (Slurm's --signal, e.g. SIGUSR1 or SIGUSR2; ulimit -t
 * sends SIGXCPU; an alarm SIGALRM).  A closed stdout (| head) is not one:
 * SIGPIPE is ignored, and a write that fails does not end the run. */
static const int stop_signals[] = {SIGINT, SIGTERM, SIGHUP, SIGUSR1, SIGUSR2, SIGXCPU, SIGALRM};
#define NSTOP ((int)(sizeof stop_signals / sizeof stop_signals[0]))
void bd_cli_catch_signals(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  for (int i = 0; i < NSTOP; i++) sigaddset(&sa.sa_mask, stop_signals[i]); /* one handler at a time */
  for (int i = 0; i < NSTOP; i++) sigaction(stop_signals[i], &sa, NULL);
  signal(SIGPIPE, SIG_IGN);
}

volatile sig_atomic_t *bd_cli_stop(void) { return &stop_signal; }

const char *bd_cli_signal_name(int sig) {
  switch (sig) {
  case SIGINT: return "SIGINT";
  case SIGTERM: return "SIGTERM";
  case SIGHUP: return "SIGHUP";
  case SIGUSR1: return "SIGUSR1";
  case SIGUSR2: return "SIGUSR2";
  case SIGXCPU: return "SIGXCPU";
  case SIGALRM: return "SIGALRM";
  default: return "a signal";
  }
}

/* The case reader's number rule (bd_parse_number). */
static int write_restart(const bd_model *m, const cli *c, const char *dir, int dfd, const bd_run_result *r,
                         const double *y, char *err, size_t errlen);

/* A run that the process leaves without returning: a controller plugin that
 * calls exit() (its status would be the run's), or a crash (SIGSEGV,
 * SIGABRT, SIGBUS, SIGFPE, SIGILL).  What the run has on disk is kept:
 * history.csv, events.csv, shapes.csv and frequencies.csv up to their last
 * complete row under their final names, and a summary.json that says how
 * the run ended; the exit status is then 1 (exit) or 128 + the signal.  The
 * paths are made before the run, and the crash path uses only
 * async-signal-safe calls (open, pread, ftruncate, rename, write, close). */
#define NSALV 4
static struct {
  volatile sig_atomic_t active;
  int dfd;               /* the run folder */
  char head[512];
  size_t headlen;
} salv;
static const char *const salv_tmp[NSALV] = {".history.csv.tmp", ".events.csv.tmp", ".shapes.csv.tmp",
                                            ".frequencies.csv.tmp"};
static const char *const salv_fin[NSALV] = {"history.csv", "events.csv", "shapes.csv", "frequencies.csv"};

static void salvage_prepare(int dfd, const char *name) {
  salv.dfd = dfd;
  size_t j = (size_t)snprintf(salv.head, sizeof salv.head, "{\n  \"case\": \"");
  for (const char *p = name; *p && j + 8 < sizeof salv.head; p++) { /* a name has no control characters */
    if (*p == '"' || *p == '\\') salv.head[j++] = '\\';
    salv.head[j++] = *p;
  }
  j += (size_t)snprintf(salv.head + j, sizeof salv.head - j, "\",\n  \"exit\": \"failed\",\n  \"reason\": \"");
  salv.headlen = j < sizeof salv.head ? j : sizeof salv.head - 1;
}

static void salvage(const char *why) {
  for (int i = 0; i < NSALV; i++) {
    bd_keep_complete_rows(salv.dfd, salv_tmp[i]); /* complete rows only (a missing file: nothing) */
    renameat(salv.dfd, salv_tmp[i], salv.dfd, salv_fin[i]);
  }
  int fd = bd_create_at(salv.dfd, ".summary.json.tmp"); /* then renamed: never a truncated summary */
  if (fd < 0) return;
  size_t wl = strlen(why);
  ssize_t w = write(fd, salv.head, salv.headlen);
  w = write(fd, why, wl);
  w = write(fd, "\"\n}\n", 4);
  (void)w;
  close(fd);
  renameat(salv.dfd, ".summary.json.tmp", salv.dfd, "summary.json");
}

static void on_exit_during_run(void) {
  if (!salv.active) return;
  salv.active = 0;
  fflush(NULL); /* the rows in the output buffers are complete: exit() came from inside a step */
  salvage("the process was ended by a call to exit() during the run (a controller plugin?); the rows are those "
          "written up to then");
  _exit(1);
}

static void on_crash(int sig) {
  if (salv.active) {
    salv.active = 0;
    salvage(sig == SIGSEGV ? "the process crashed (SIGSEGV) during the run (a controller plugin?); the rows are "
                             "those on disk then"
            : sig == SIGABRT ? "the process aborted (SIGABRT) during the run (a controller plugin?); the rows are "
                               "those on disk then"
                             : "the process crashed during the run (a controller plugin?); the rows are those on "
                               "disk then");
  }
  signal(sig, SIG_DFL);
  raise(sig);
}

static void catch_crashes(void) {
  static const int crash[] = {SIGSEGV, SIGABRT, SIGBUS, SIGFPE, SIGILL};
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_crash;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND | SA_NODEFER;
  for (size_t i = 0; i < sizeof crash / sizeof crash[0]; i++) sigaction(crash[i], &sa, NULL);
  atexit(on_exit_during_run);
}

/* A checkpoint's restart.yaml (bd_run_opts.on_checkpoint): the run can go on
 * from the last checkpoint whatever ends the process. */
typedef struct ckpt_ctx {
  const bd_model *m;
  const cli *c;
  const char *dir;
  int dfd;
} ckpt_ctx;

static int on_checkpoint(void *ctx, const bd_run_result *r, const double *y_last, int final, char *err,
                         size_t errlen) {
  ckpt_ctx *k = ctx;
  /* at a checkpoint, a row a restart cannot start from (a feedback
   * deployment on a link boundary) keeps the previous restart.yaml: boomdyn
   * continue drops the rows after it; at the end, a failure is the run's
   * warning (summary.json) */
  if (!y_last || r->N_last_row <= 0) return 0;
  int rc = write_restart(k->m, k->c, k->dir, k->dfd, r, y_last, err, errlen);
  return final ? rc : 0;
}

/* The run itself, into the claimed folder od (dir): a new run (prior NULL;
 * cpath its case.yaml, removed if the run cannot start) or a continued one;
 * restart.yaml, the closing messages, the exit status. */
static int run_in(const bd_model *m, const cli *c, const char *dir, bd_outdir *od, const bd_run_result *prior,
                  const char *cpath) {
  char err[1024];
  bd_run_opts o;
  memset(&o, 0, sizeof o);
  o.prior = prior;
  o.outdir = dir;
  o.method_dense = !strcmp(c->method, "dense");
  o.method_modal = !strcmp(c->method, "modal");
  o.progress = !c->quiet && isatty(fileno(stderr));
  o.stop = &stop_signal;
  o.claim = od;
  o.checkpoint_interval = m->run.checkpoint_interval;
  ckpt_ctx ck = {m, c, dir, od->dfd};
  o.on_checkpoint = on_checkpoint;
  o.ctx = &ck;
  double *ylast = o.method_modal ? NULL : calloc(2 * (size_t)m->nmax, sizeof(double));
  o.y_last = ylast; /* for restart.yaml (a modal run's coordinates are not a case's state) */
  bd_run_result r;
  if (m->warning[0]) fprintf(stderr, "boomdyn: %s: warning: %s\n", c->file, m->warning);
  if (m->dep_warning[0]) fprintf(stderr, "boomdyn: %s: warning: %s\n", c->file, m->dep_warning);
  if (m->ctl.plugin) { /* a plugin's code runs inside the steps: keep what is on disk if it ends the process */
    salvage_prepare(od->dfd, m->name);
    catch_crashes();
    salv.active = 1;
  }
  int rc = bd_run(m, &o, &r);
  salv.active = 0;
  if (rc == 2) {
    fprintf(stderr, "boomdyn: %s: %s\n", c->file, r.reason);
    if (cpath) unlinkat(od->dfd, "case.yaml", 0); /* nothing ran */
    bd_outdir_release(od);
    free(ylast);
    return 2;
  }
  free(ylast); /* restart.yaml: written by the run's last on_checkpoint */
  if (prior) { /* the segment's record (a continued run) */
    char from[128];
    snprintf(from, sizeof from, "restart.yaml at t = %.9g s", prior->t_reached);
    if (bd_segments_record(od->dfd, dir, prior, &r, from, err, sizeof err))
      fprintf(stderr, "boomdyn: %s: warning: %s\n", c->file, err);
  }
  if (rc == BD_RUN_INTERRUPTED) {
    int sig = stop_signal ? stop_signal : SIGINT;
    fprintf(stderr, "boomdyn: %s: interrupted by %s at t = %.9g s; results up to then in %s/\n", c->file,
            bd_cli_signal_name(sig), r.t_reached, dir);
    bd_outdir_release(od);
    return 128 + sig;
  }
  if (rc == 1) fprintf(stderr, "boomdyn: run failed: %s\n", r.reason);
  for (int i = 0; i < r.nwarn; i++) fprintf(stderr, "boomdyn: %s: warning: %s\n", c->file, r.warn[i]);
  char bal[64] = "no energy balance (the modal model has none)";
  if (!isnan(r.energy_balance)) snprintf(bal, sizeof bal, "energy balance %.1e", r.energy_balance);
  if (!c->quiet || rc)
    fprintf(stderr,
            "boomdyn: %s: %s in %.2f s wall, %ld steps, %d extrusions, %d retractions, max tip deflection "
            "%.4g m at t = %.6g s, %s; results in %s/\n",
            c->file, rc ? "failed" : "completed", r.wall, r.st.steps, r.st.extrusions, r.st.retractions,
            r.max_tip_defl, r.t_max_tip_defl, bal, dir);
  bd_outdir_release(od);
  return rc;
}

/* boomdyn continue DIR: the run in DIR goes on from its restart.yaml, in place. */
int cmd_continue(const bd_model *m, const cli *c) {
  char err[1024];
  if (!(m->t_end > m->t_run)) {
    fprintf(stderr, "boomdyn: continue: %s starts at t = %.9g s and ends at t = %.9g s: give --t-end T beyond it\n",
            c->file, m->t_run, m->t_end);
    return 2;
  }
  bd_outdir od;
  if (bd_outdir_claim_existing(c->dir, c->file, &od, err, sizeof err)) {
    fprintf(stderr, "boomdyn: %s\n", err);
    return 2;
  }
  bd_run_result prior;
  int rc = bd_run_prior_read(od.dfd, c->dir, m, &prior, err, sizeof err);
  if (rc) {
    fprintf(stderr, "boomdyn: continue: %s\n", err);
    bd_outdir_release(&od);
    return rc;
  }
  return run_in(m, c, c->dir, &od, &prior, NULL);
}

int bd_cli_run_dir(const cli *c, const char *name, char *dir, size_t cap) {
  if (c->outdir) {
    snprintf(dir, cap, "%s", c->outdir);
    return 0;
  }
  /* out/NAME: the name must be one plain folder name */
  if (!strcmp(name, ".") || !strcmp(name, "..") || strchr(name, '/') || strlen(name) + 4 > BD_OUTDIR_MAX) {
    fprintf(stderr, "boomdyn: %s: name: '%s' cannot name the output folder out/NAME: give -o DIR\n", c->file, name);
    return 2;
  }
  snprintf(dir, cap, "out/%s", name);
  return 0;
}

int cmd_run(const bd_model *m, const cli *c) {
  char dir[BD_OUTDIR_MAX + 8], err[1024];
  if (bd_cli_run_dir(c, m->name, dir, sizeof dir)) return 2;
  if (m->t_end < 0) {
    fprintf(stderr, "boomdyn: %s: run.t_end: expected an end time in s (required without a deployment)\n", c->file);
    return 2;
  }
  /* a restart.yaml run into its own folder would delete the results it
   * continues (the claim removes them): refused */
  {
    char cdir[PATH_MAX], odir[PATH_MAX], cf[BD_OUTDIR_MAX + 8];
    snprintf(cf, sizeof cf, "%s", c->file);
    char *slash = strrchr(cf, '/');
    const char *base = slash ? slash + 1 : cf;
    if (slash) *slash = 0;
    if (!strcmp(base, "restart.yaml") && realpath(slash ? (cf[0] ? cf : "/") : ".", cdir) &&
        realpath(dir, odir) && !strcmp(cdir, odir)) {
      fprintf(stderr, "boomdyn: %s: continuing a run into its own folder %s would delete the results it continues: "
              "continue it in place with `boomdyn continue %s`, or give another -o\n", c->file, dir, dir);
      return 2;
    }
  }
  /* one folder, one run: the lock, then nothing of an earlier run is left */
  bd_outdir od;
  if (bd_outdir_claim(dir, c->file, c->force, &od, err, sizeof err)) {
    fprintf(stderr, "boomdyn: %s\n", err);
    return 2;
  }
  /* the exact case as run, overrides applied: rerunning it reproduces the
   * results (written first: it is there however the run ends) */
  char cpath[BD_OUTDIR_MAX + 32];
  snprintf(cpath, sizeof cpath, "%s/case.yaml", dir);
  /* a case whose state is in a file beside it: that state as
   * case_state.csv beside the run's case.yaml (which names it), so that
   * rerunning case.yaml reproduces the run; restart_state.csv is the end's */
  const char *csets[MAXSET + 1];
  int ncs = c->nset;
  for (int i = 0; i < ncs; i++) csets[i] = c->set[i];
  if (m->state_file[0] && m->nq0 == m->nu0 && m->nq0 > 0) {
    csets[ncs++] = "initial={state_file: case_state.csv}";
    double *y0 = malloc(2 * (size_t)m->nq0 * sizeof(double));
    int bad = !y0;
    if (y0) {
      memcpy(y0, m->q0, (size_t)m->nq0 * sizeof(double));
      memcpy(y0 + m->nq0, m->u0, (size_t)m->nq0 * sizeof(double));
      bad = bd_state_write(od.dfd, dir, "case_state.csv", m->t_run, m->nq0, y0, err, sizeof err);
    }
    free(y0);
    if (bad) {
      if (!y0) snprintf(err, sizeof err, "out of memory");
      fprintf(stderr, "boomdyn: run failed: %s\n", err);
      bd_outdir_release(&od);
      return 1;
    }
  }
  if (bd_cli_write_case(od.dfd, "case.yaml", c->file, csets, ncs, cpath, ncs > c->nset ? cpath : NULL, err,
                    sizeof err)) {
    fprintf(stderr, "boomdyn: run failed: %s\n", err);
    bd_outdir_release(&od);
    return 1;
  }
  return run_in(m, c, dir, &od, NULL, cpath);
}

/* DIR/restart.yaml: the case as run with the state at the last
 * output row, as overrides of the file: run.t_start, initial.q, initial.u.
 * The chain and d at that instant follow from the deployment law (the event
 * convention), so `boomdyn run DIR/restart.yaml` continues the run.  0, or -1
 * with err (the state does not fit an override, the chain does not match). */
static int write_restart(const bd_model *m, const cli *c, const char *dir, int dfd, const bd_run_result *r,
                         const double *y, char *err, size_t errlen) {
  const int N = r->N_last_row;
  if (N <= 0) { snprintf(err, errlen, "no output row to restart from"); return -1; }
  /* a feedback deployment: its l, l' at the row, and the stroke as run */
  int fb = m->feedback, nfb = (int)floor(r->l_last_row / m->L + 1e-9);
  if (fb && (nfb < 1 ? 1 : nfb) != r->n_last_row) {
    snprintf(err, errlen, "restart.yaml: the run had %d links out at t = %.17g s, on a link boundary (l = %.17g m) "
             "that a restart would start with %d", r->n_last_row, r->t_last_row, r->l_last_row, nfb < 1 ? 1 : nfb);
    return -1;
  }
  if (m->dpj && !fb && bd_deploy_links_at(m, r->t_last_row) != r->n_last_row) {
    snprintf(err, errlen, "restart.yaml: the run had %d links out at t = %.17g s where the deployment law gives %d",
             r->n_last_row, r->t_last_row, bd_deploy_links_at(m, r->t_last_row));
    return -1;
  }
  int rc = -1, ns = c->nset;
  const char **sets = malloc((size_t)(ns + 7) * sizeof *sets);
  char *ts = malloc(64), *qs = malloc((size_t)N * 52 + 64);
  char fbs[4][80], xbs[13 * 26 + 40];
  if (!sets || !ts || !qs) { snprintf(err, errlen, "out of memory"); goto done; }
  for (int i = 0; i < ns; i++) sets[i] = c->set[i];
  snprintf(ts, 64, "run.t_start=%.17g", r->t_last_row);
  /* the state replaces the case's whole initial section: in restart.yaml
   * itself up to BD_RESTART_INLINE DOF, else in restart_state.csv beside it */
  if (N <= BD_RESTART_INLINE) {
    size_t k = (size_t)sprintf(qs, "initial={q: [");
    for (int w = 0; w < 2; w++) {
      if (w) k += (size_t)sprintf(qs + k, "], u: [");
      for (int i = 0; i < N; i++) k += (size_t)sprintf(qs + k, "%s%.17g", i ? ", " : "", y[w * N + i]);
    }
    sprintf(qs + k, "]}");
    unlinkat(dfd, "restart_state.csv", 0); /* an earlier, larger state's */
  } else {
    if (bd_state_write(dfd, dir, "restart_state.csv", r->t_last_row, N, y, err, errlen)) goto done;
    sprintf(qs, "initial={state_file: restart_state.csv}");
  }
  sets[ns] = ts;
  sets[ns + 1] = qs;
  int nsets = ns + 2;
  if (fb) {
    snprintf(fbs[0], sizeof fbs[0], "deployment.start_length=%.17g", r->l_last_row);
    snprintf(fbs[1], sizeof fbs[1], "deployment.start_rate=%.17g", r->ld_last_row);
    snprintf(fbs[2], sizeof fbs[2], "deployment.min_length=%.17g", m->dep.min_length);
    snprintf(fbs[3], sizeof fbs[3], "deployment.max_length=%.17g", m->dep.max_length);
    for (int i = 0; i < 4; i++) sets[nsets++] = fbs[i];
  }
  if (m->nbase) { /* a free base: B's state as the solver holds it, in place of base.initial */
    size_t k = (size_t)sprintf(xbs, "base.initial={state: [");
    for (int i = 0; i < m->nbase; i++) k += (size_t)sprintf(xbs + k, "%s%.17g", i ? ", " : "", r->xb_last_row[i]);
    sprintf(xbs + k, "]}");
    sets[nsets++] = xbs;
  }
  char shown[BD_OUTDIR_MAX + 32];
  snprintf(shown, sizeof shown, "%s/restart.yaml", dir);
  rc = bd_cli_write_case(dfd, "restart.yaml", c->file, sets, nsets, shown, shown, err, errlen);
done:
  free(sets); free(ts); free(qs);
  return rc;
}

/* The case (path with sets) as DIR/name, written through the folder's
 * descriptor: a fresh temporary (never a link followed), then renamed.  0,
 * or -1 with err. */
int bd_cli_write_case(int dfd, const char *name, const char *path, const char *const *sets, int nsets,
                      const char *shown, const char *base, char *err, size_t errlen) {
  char tmp[300];
  snprintf(tmp, sizeof tmp, ".%s.tmp", name);
  int fd = bd_create_at(dfd, tmp);
  FILE *f = fd < 0 ? NULL : fdopen(fd, "w");
  if (!f) {
    snprintf(err, errlen, "%.900s: cannot write: %s", shown, strerror(errno));
    if (fd >= 0) close(fd);
    return -1;
  }
  err[0] = 0;
  int rc = bd_case_write_stream(path, sets, nsets, f, shown, base, err, errlen);
  if (fclose(f) && !rc) {
    snprintf(err, errlen, "%.900s: cannot write: %s", shown, strerror(errno));
    rc = -1;
  }
  if (!rc && renameat(dfd, tmp, dfd, name)) {
    snprintf(err, errlen, "%.900s: cannot rename: %s", shown, strerror(errno));
    rc = -1;
  }
  if (rc) unlinkat(dfd, tmp, 0);
  return rc ? -1 : 0;
}

