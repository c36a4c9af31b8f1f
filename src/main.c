/* boomdyn command line (docs/user-guide.md, Commands).  Exit status: 0 success, 1 a run
 * that failed, 2 bad input, 128 + signal a run stopped by SIGINT, SIGTERM or
 * SIGHUP (its files written up to then, summary.json "exit": "interrupted"). */
#include <ctype.h>
#include <limits.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "boomdyn.h"
#include "output.h"

static void usage(FILE *f) {
  fprintf(f,
          "usage: boomdyn run CASE.yaml [-o DIR] [--method ordern|dense|modal] [--quiet] [--force] [--allow-plugin]\n"
          "                   [--set KEY=VALUE ...]\n"
          "       boomdyn continue DIR [--t-end T] [--set KEY=VALUE ...]\n"
          "       boomdyn check CASE.yaml [--t T] [--set KEY=VALUE ...]\n"
          "       boomdyn plot DIR [options of scripts/plot.sh]\n"
          "       boomdyn converge CASE.yaml [--levels K] [--at length=X|time=X ...] [-o DIR] [-j JOBS]\n"
          "                   [--set KEY=VALUE ...]\n"
          "       boomdyn sweep CASE.yaml KEY=V1,V2,...|K1,K2=A1:B1,... [...] [--set KEY=VALUE] [-o OUT] [-j JOBS]\n"
          "                   [--slurm] [--plot-quantity Q[,Q2]]\n"
          "       boomdyn accel CASE.yaml [--t T] [--method ordern|dense] [--set KEY=VALUE ...] < STATE\n"
          "       boomdyn modes CASE.yaml [--t T] [--method ordern|dense|modal] [--count K] [--set KEY=VALUE ...]\n"
          "       boomdyn help [COMMAND]\n"
          "       boomdyn --version\n"
          "STATE: 2N numbers q_1..q_N u_1..u_N (tip first); accel prints u'_1..u'_N.\n"
    "With base.dynamics: free, STATE may add the base's state (6 planar, 13 spatial); then a_O, alpha_B follow.\n"
          "modes: natural frequencies in Hz, lowest first, about q = u = 0 at T, base motion frozen.\n"
          "Exit: 0 done, 1 a run or computation failed, 2 bad input or usage; boomdyn help COMMAND for more.\n");
}

/* boomdyn help COMMAND, boomdyn COMMAND --help: every option of a command. */
typedef struct help_entry { const char *cmd, *text; } help_entry;
static const help_entry helps[] = {
    {"run",
     "usage: boomdyn run CASE.yaml [-o DIR] [--method ordern|dense|modal] [--quiet] [--force] [--allow-plugin]\n"
     "                   [--set KEY=VALUE ...]\n"
     "Simulate the case from its start to its end time and write the results into DIR.\n"
     "  -o DIR             the output folder (default out/NAME, NAME the case's name); one run at a time\n"
     "                     holds it (DIR/.boomdyn.lock), and the files of an earlier run are removed\n"
     "  --method ordern    the O(N) recursion (default); dense: the reference formulation (slow);\n"
     "                     modal: the time-varying modal model of Ref. 10 (planar beams)\n"
     "  --quiet            no status line and no closing summary line; errors and warnings still\n"
     "  --set KEY=VALUE    override a key of the case (validated like the file), e.g.\n"
     "                     --set beam.segment_length=2.5 --set run.solver=adams; repeatable\n"
     "  --force            use DIR even if it is not a boomdyn run folder (no DIR/.boomdyn) and\n"
     "                     holds files named like the results: they are replaced or removed\n"
     "  --allow-plugin     allow the case's control.plugin to be loaded: a plugin is native code\n"
     "                     that runs with your rights (also: BOOMDYN_ALLOW_PLUGIN=1); without it a\n"
     "                     case that names one is refused, exit 2\n"
     "Writes history.csv, events.csv, summary.json, shapes.csv, beam.pvd + vtk/, restart.yaml,\n"
     "case.yaml (and frequencies.csv with run.frequencies). Continue a run in place with\n"
     "  boomdyn continue DIR [--t-end T]   (or into a new folder: boomdyn run DIR/restart.yaml -o DIR2)\n"
     "A case with beams: (several booms on one base) writes history.csv, events.csv, summary.json,\n"
     "beam.pvd + vtk/ and case.yaml (no restart.yaml: it is not continued); --set beams.NAME.KEY=V\n"
     "reaches one boom.\n"
     "Exit: 0 completed, 1 failed (solver, remap, a write), 2 bad input or a held folder,\n"
     "128 + signal when interrupted (SIGINT, SIGTERM, SIGHUP, SIGUSR1, SIGUSR2, SIGXCPU, SIGALRM).\n"},
    {"check",
     "usage: boomdyn check CASE.yaml [--t T] [--set KEY=VALUE ...]\n"
     "Validate the case and print the compiled model: kind, links, L, EI, k1, k2 and the root spring,\n"
     "the deployment timing, the end time, the solver, and a table of the bodies; for a case with\n"
     "beams:, each boom's exit, direction, links, length and deployment, and the base.\n"
     "  --t T              the chain the run has at time T (links out, d, d', d''); default: the run's\n"
     "                     start (run.t_start of a restart); a feedback deployment: its start only\n"
     "  --set KEY=VALUE    override a key of the case; repeatable\n"
     "  --allow-plugin     load the case's control.plugin to see that it loads (without it, check\n"
     "                     only names the library: a plugin is native code)\n"
     "Exit: 0 valid, 2 bad input (file:line:col: key: expected ..., got ...).\n"},
    {"accel",
     "usage: boomdyn accel CASE.yaml [--t T] [--method ordern|dense] [--set KEY=VALUE ...] < STATE\n"
     "Read STATE, 2N numbers q_1..q_N u_1..u_N (tip first), and print the N accelerations\n"
     "u'_1..u'_N, one per line (%.17g), for the chain the case has at T.  With base.dynamics: free\n"
     "the base is at its initial state, or STATE adds its state (6 numbers planar, 13 spatial:\n"
     "docs/case-format.md) and a_O, alpha_B (B basis) follow u'.  A case with beams: (several booms):\n"
     "every boom's q, u in turn, then optionally the base's state; every boom's u', then a_O, alpha_B.\n"
     "  --t T              the instant (default: the run's start; a feedback deployment: its start only)\n"
     "  --method ordern    the O(N) recursion (default); dense: the reference formulation\n"
     "  --set KEY=VALUE    override a key of the case; repeatable\n"
     "  --allow-plugin     allow the case's control.plugin (native code) to be loaded\n"
     "Exit: 0, 1 a singular mass matrix or a non-finite result, 2 bad input.\n"},
    {"modes",
     "usage: boomdyn modes CASE.yaml [--t T] [--method ordern|dense|modal] [--count K] [--set KEY=VALUE ...]\n"
     "Print the natural frequencies in Hz, lowest first, one per line, of small motions about the\n"
     "undeformed configuration at T with the base motion frozen there (its angular velocity held).\n"
     "  --t T              the instant (default: the run's start); a deploying beam keeps the chain it has\n"
     "                     at T (a feedback deployment: its start only)\n"
     "  --method M         ordern (default), dense, or modal (the modal model of Ref. 10)\n"
     "  --count K          at most K frequencies\n"
     "  --set KEY=VALUE    override a key of the case; repeatable\n"
     "  --allow-plugin     allow the case's control.plugin (native code) to be loaded\n"
     "Exit: 0, 1 the eigenvalue computation failed, 2 bad input.\n"},
    {"continue",
     "usage: boomdyn continue DIR [--t-end T] [--set KEY=VALUE ...] [--quiet] [--allow-plugin]\n"
     "Go on with the run in DIR from its restart.yaml (the last row of a finished or interrupted\n"
     "run, or the last checkpoint of a killed one) to T, in place: the rows and events are appended\n"
     "to DIR's files (those after the restart instant, of a killed run, are dropped), the maxima,\n"
     "the energy balance and the counts in summary.json cover the whole run, and DIR/segments.csv\n"
     "records each segment: its span, how it ended, when and from which restart it was continued.\n"
     "  --t-end T          the new end time, s (default: the restart.yaml's, e.g. after a kill)\n"
     "  --set KEY=VALUE    override a key of the restart case (a tolerance, the solver); repeatable\n"
     "  --quiet, --allow-plugin   as for run\n"
     "Exit: as for run; 2 also when DIR holds no run to continue.\n"},
    {"plot", NULL},     /* scripts/plot.sh --help */
    {"converge", NULL}, /* scripts/converge --help */
    {"sweep", NULL},    /* scripts/sweep --help */
    {"help",
     "usage: boomdyn help [COMMAND]\n"
     "The options of COMMAND (run, check, accel, modes, plot, converge, sweep), or the list of commands.\n"
     "Also: boomdyn COMMAND --help, boomdyn --version.\n"
     "Exit: 0, 2 an unknown command.\n"},
};

static const help_entry *help_of(const char *cmd) {
  for (size_t i = 0; i < sizeof helps / sizeof helps[0]; i++)
    if (!strcmp(helps[i].cmd, cmd)) return &helps[i];
  return NULL;
}

static int parse_time(const char *s, double *t) { return bd_parse_number(s, strlen(s), t) ? 1 : 0; }

/* Text for a message: control characters as '?', at most 40 characters. */
static void shown(const char *s, size_t len, char *buf, size_t cap) {
  size_t j = 0;
  for (size_t i = 0; i < len && j + 4 < cap; i++) {
    if (i == 40) { memcpy(buf + j, "...", 3); j += 3; break; }
    buf[j++] = (unsigned char)s[i] < 0x20 || s[i] == 0x7f ? '?' : s[i];
  }
  buf[j] = 0;
}

#include "cli.h"


static int parse_cli(int argc, char **argv, cli *c) {
  memset(c, 0, sizeof *c);
  c->method = "ordern";
  const char *ap = getenv("BOOMDYN_ALLOW_PLUGIN");
  c->allow_plugin = ap && !strcmp(ap, "1");
  if (argc < 3) { usage(stderr); return 2; }
  c->cmd = argv[1];
  c->file = NULL; /* the one argument that is not an option, before or after them */
  for (int i = 2; i < argc; i++) {
    if (argv[i][0] != '-' || !argv[i][1]) {
      if (c->file) {
        fprintf(stderr, "boomdyn: %s: expected one case file, got '%s' and '%s'\n", c->cmd, c->file, argv[i]);
        return 2;
      }
      c->file = argv[i];
    } else if (!strcmp(argv[i], "--t") && i + 1 < argc) {
      if (parse_time(argv[++i], &c->t)) {
        fprintf(stderr, "boomdyn: --t: expected a finite number, got '%s'\n", argv[i]);
        return 2;
      }
      c->t_given = 1;
    } else if (!strcmp(argv[i], "-o") && i + 1 < argc && !strcmp(c->cmd, "run")) {
      c->outdir = argv[++i];
      if (!*c->outdir || strlen(c->outdir) > BD_OUTDIR_MAX) {
        fprintf(stderr, "boomdyn: -o: expected a folder path of 1 to %d characters, got %zu\n", BD_OUTDIR_MAX,
                strlen(c->outdir));
        return 2;
      }
    } else if (!strcmp(argv[i], "--set") && i + 1 < argc) {
      if (c->nset == MAXSET) { fprintf(stderr, "boomdyn: more than %d --set options\n", MAXSET); return 2; }
      c->set[c->nset++] = argv[++i];
    } else if (!strncmp(argv[i], "--set=", 6)) {
      if (c->nset == MAXSET) { fprintf(stderr, "boomdyn: more than %d --set options\n", MAXSET); return 2; }
      c->set[c->nset++] = argv[i] + 6;
    } else if (!strcmp(argv[i], "--t-end") && i + 1 < argc && !strcmp(c->cmd, "continue")) {
      double te;
      if (parse_time(argv[++i], &te) || !(te > 0)) {
        fprintf(stderr, "boomdyn: --t-end: expected an end time > 0 in s, got '%s'\n", argv[i]);
        return 2;
      }
      snprintf(c->tset, sizeof c->tset, "run.t_end=%.17g", te);
    } else if (!strcmp(argv[i], "--force") && !strcmp(c->cmd, "run")) {
      c->force = 1;
    } else if (!strcmp(argv[i], "--allow-plugin")) {
      c->allow_plugin = 1;
    } else if (!strcmp(argv[i], "--quiet") && (!strcmp(c->cmd, "run") || !strcmp(c->cmd, "continue"))) {
      c->quiet = 1;
    } else if (!strcmp(argv[i], "--method") && i + 1 < argc &&
               (!strcmp(c->cmd, "accel") || !strcmp(c->cmd, "run") || !strcmp(c->cmd, "modes"))) {
      c->method = argv[++i];
      int modal_ok = strcmp(c->cmd, "accel") != 0;
      if (strcmp(c->method, "ordern") && strcmp(c->method, "dense") && (!modal_ok || strcmp(c->method, "modal"))) {
        fprintf(stderr, "boomdyn: --method: expected ordern%s, got '%s'\n", modal_ok ? ", dense or modal" : " or dense",
                c->method);
        return 2;
      }
    } else if (!strcmp(argv[i], "--count") && i + 1 < argc && !strcmp(c->cmd, "modes")) {
      char *end;
      errno = 0;
      long k = strtol(argv[++i], &end, 10);
      if (end == argv[i] || *end || errno || k < 1 || k > 1000000) {
        fprintf(stderr, "boomdyn: --count: expected an integer from 1 to 1000000, got '%s'\n", argv[i]);
        return 2;
      }
      c->count = (int)k;
    } else {
      fprintf(stderr, "boomdyn: %s: unknown or incomplete option '%s' (boomdyn help %s lists the options)\n",
              c->cmd, argv[i], help_of(c->cmd) ? c->cmd : "");
      return 2;
    }
  }
  if (!c->file) {
    fprintf(stderr, "boomdyn: %s: expected a %s\n", c->cmd, strcmp(c->cmd, "continue") ? "case file" : "run folder");
    return 2;
  }
  if (!strcmp(c->cmd, "continue")) { /* the case is the folder's restart.yaml, its end time --t-end's */
    c->dir = c->file;
    if (strlen(c->dir) > BD_OUTDIR_MAX) {
      fprintf(stderr, "boomdyn: continue: expected a folder path of at most %d characters\n", BD_OUTDIR_MAX);
      return 2;
    }
    snprintf(c->rfile, sizeof c->rfile, "%s/restart.yaml", c->dir);
    c->file = c->rfile;
    if (c->tset[0]) {
      if (c->nset == MAXSET) { fprintf(stderr, "boomdyn: more than %d --set options\n", MAXSET); return 2; }
      c->set[c->nset++] = c->tset;
    }
  }
  return 0;
}

static bd_model *load(const cli *c, char *err, size_t errlen) {
  const char *file = c->file;
  bd_spec s;
  if (bd_case_read_set(file, c->set, c->nset, &s, err, errlen)) { bd_spec_free(&s); return NULL; }
  char cerr[512];
  bd_model *m = bd_model_compile(&s, cerr, sizeof cerr);
  bd_spec_free(&s);
  if (!m) { /* "base.KEY: ..." of a free base (freebase.c): at its key in the file */
    const char *colon = strstr(cerr, ": ");
    if ((!strncmp(cerr, "base.", 5) || !strncmp(cerr, "beam.", 5)) && colon && !memchr(cerr, ' ', (size_t)(colon - cerr)))
      bd_case_locate(file, c->set, c->nset, cerr, err, errlen);
    else
      snprintf(err, errlen, "%s: %s", file, cerr);
    return NULL;
  }
  /* limits that need the model: history rows, a singular initial state (for
   * check and run; accel evaluates the state it is given, whatever the run's) */
  if (strcmp(c->cmd, "accel") && bd_model_validate(m, cerr, sizeof cerr, NULL)) {
    bd_case_locate(file, c->set, c->nset, cerr, err, errlen);
    bd_model_free(m);
    return NULL;
  }
  return m;
}

/* STATE on stdin: whitespace-separated numbers under the case reader's
 * number rule, read byte by byte (no token is cut or split, a NUL byte is an
 * error): the first cap into y, *cnt how many (at most cap + 1: one more
 * says "too many").  0, or 2 with the message on stderr. */
int bd_cli_read_state(double *y, long cap, long *cnt) {
  char tok[BD_NUMBER_MAXLEN + 1], sh[64];
  size_t len = 0;
  long byte = 0;
  *cnt = 0;
  for (int ch = 0; ch != EOF; byte++) {
    ch = getchar();
    if (ch == 0) {
      fprintf(stderr, "boomdyn: stdin: byte %ld: expected numbers separated by white space, got a NUL byte\n",
              byte + 1);
      return 2;
    }
    if (ch != EOF && !isspace(ch)) {
      if (len == BD_NUMBER_MAXLEN) {
        tok[len] = 0;
        shown(tok, len, sh, sizeof sh);
        fprintf(stderr, "boomdyn: stdin: value %ld: expected a number of at most %d characters, got '%s'\n",
                *cnt + 1, BD_NUMBER_MAXLEN, sh);
        return 2;
      }
      tok[len++] = (char)ch;
      continue;
    }
    if (!len) continue;
    double v;
    int pr = bd_parse_number(tok, len, &v);
    if (pr) {
      shown(tok, len, sh, sizeof sh);
      fprintf(stderr, "boomdyn: stdin: value %ld: expected a finite number in decimal notation%s, got '%s'\n",
              *cnt + 1, pr == -2 ? " within the range of a double" : "", sh);
      return 2;
    }
    if (*cnt < cap) y[*cnt] = v;
    ++*cnt;
    len = 0;
    if (*cnt > cap) break;
  }
  if (ferror(stdin)) {
    fprintf(stderr, "boomdyn: stdin: cannot read: %s\n", strerror(errno));
    return 2;
  }
  return 0;
}

static int cmd_accel(const bd_model *m, const cli *c) {
  bd_instant in;
  bd_instant_fixed(m, c->t, &in);
  int N = in.N, rc = 0, nb = m->nbase; /* a free base: its state may follow q, u */
  double *y = malloc((2 * (size_t)N + 13) * sizeof(double)), *ud = malloc((size_t)N * sizeof(double)), acc[6] = {0};
  if (!y || !ud) { fprintf(stderr, "boomdyn: out of memory\n"); free(y); free(ud); return 1; }
  long cnt;
  if (bd_cli_read_state(y, 2L * N + nb, &cnt)) {
    rc = 2;
    goto done;
  }
  if (nb && cnt == 2 * N + nb) {
    nb = -nb; /* the base state given: its accelerations printed too */
  } else if (cnt != 2 * N) {
    if (nb)
      fprintf(stderr, "boomdyn: stdin: expected 2N = %d numbers (q_1..q_N u_1..u_N) for N = %d, or 2N + %d with "
                      "the free base's state, got %s%ld\n", 2 * N, N, nb, cnt > 2 * N + nb ? "more than " : "",
              cnt > 2 * N + nb ? 2L * N + nb : cnt);
    else
      fprintf(stderr, "boomdyn: stdin: expected 2N = %d numbers (q_1..q_N u_1..u_N) for N = %d, got %s%ld\n",
              2 * N, N, cnt > 2 * N ? "more than " : "", cnt > 2 * N ? 2L * N : cnt);
    rc = 2;
    goto done;
  }
  if (m->nbase) { /* a free base (docs/theory.md 13): the given state, or the case's initial one */
    if (nb >= 0) bd_freebase_initial(m, y + 2 * N);
    bd_freebase_instant(m, y + 2 * N, &in);
  }
  int bad;
  if (m->controlled) { /* l'' and the tip thrust of the control at this state (docs/theory.md 12) */
    char cerr[1024];
    bd_control *ctl = bd_control_alloc(m, cerr, sizeof cerr);
    bd_work *cw = bd_work_alloc(m->nmax);
    bd_control_out co;
    double lx[2] = {m->dep.start_length, m->dep.start_rate};
    if (ctl && !cw) snprintf(cerr, sizeof cerr, "out of memory");
    int crc = !ctl || !cw ? -2
              : m->nbase ? bd_control_free_accel(m, ctl, cw, &in, y, y + N, y + 2 * N, NULL, NULL, &co, cerr,
                                                 sizeof cerr) /* B's loads into in */
                         : bd_control_instant(m, ctl, cw, c->t, in.n, +1, y, y + N, lx, &in, NULL, &co, cerr,
                                              sizeof cerr);
    bd_control_free(ctl);
    bd_work_free(cw);
    if (crc == -2) {
      fprintf(stderr, "boomdyn: %s: t = %.9g s: %s\n", c->file, c->t, cerr);
      rc = 1;
      goto done;
    }
  }
  if (!strcmp(c->method, "dense")) {
    bd_dense *dw = bd_dense_alloc(N);
    bad = !dw || (m->nbase ? bd_dense_free_accel(m, dw, &in, y, y + N, ud, acc) : bd_dense_accel(m, dw, &in, y, y + N, ud));
    bd_dense_free(dw);
  } else {
    bd_work *ws = bd_work_alloc(N);
    bad = !ws || (m->nbase ? bd_freebase_accel(m, ws, &in, y, y + N, y + 2 * N, ud, NULL, acc)
                           : bd_ordern_accel(m, ws, &in, y, y + N, NULL, ud));
    bd_work_free(ws);
  }
  if (bad) {
    fprintf(stderr, "boomdyn: t = %.9g: singular mass matrix (a hinge axis passes through all outboard mass)\n", c->t);
    rc = 1;
    goto done;
  }
  for (int k = 0; k < N; k++)
    if (!isfinite(ud[k])) {
      fprintf(stderr, "boomdyn: t = %.9g: the acceleration of hinge %d is not finite (%g): the state is beyond "
                      "what double precision can evaluate\n", c->t, k + 1, ud[k]);
      rc = 1;
      goto done;
    }
  for (int k = 0; k < N; k++) printf("%.17g\n", ud[k]);
  for (int k = 0; nb < 0 && k < 6; k++) printf("%.17g\n", acc[k]); /* a_O, alpha_B (B basis) */
  if (fflush(stdout) || ferror(stdout)) {
    fprintf(stderr, "boomdyn: stdout: cannot write: %s\n", strerror(errno));
    rc = 1;
  }
done:
  free(y);
  free(ud);
  return rc;
}

/* boomdyn modes: frequencies in Hz, one per line, lowest first (bd_modes) */
static int cmd_modes(const bd_model *m, const cli *c) {
  int method = !strcmp(c->method, "modal") ? BD_METHOD_MODAL : !strcmp(c->method, "dense") ? BD_METHOD_DENSE
                                                                                              : BD_METHOD_ORDERN;
  int cap = (m->nmax > 2 * BD_MAXMODES ? m->nmax : 2 * BD_MAXMODES);
  double *hz = malloc((size_t)cap * sizeof(double));
  if (!hz) { fprintf(stderr, "boomdyn: out of memory\n"); return 1; }
  char err[512];
  int nreal = 0;
  double maxre = 0;
  int nf = bd_modes(m, c->t, method, cap, hz, &nreal, &maxre, err, sizeof err);
  if (nf < 0) {
    fprintf(stderr, "boomdyn: %s: %s\n", c->file, err);
    free(hz);
    return strstr(err, "--method modal") ? 2 : 1;
  }
  if (nreal)
    fprintf(stderr, "boomdyn: modes: %d real eigenvalues, listed as %d modes at 0 Hz (largest real part %.3g 1/s%s)\n",
            nreal, nreal / 2 + nreal % 2, maxre, maxre > 1e-6 ? ": divergent" : "");
  int k = c->count > 0 && c->count < nf ? c->count : nf;
  for (int i = 0; i < k; i++) printf("%.9g\n", hz[i]);
  free(hz);
  return 0;
}

/* boomdyn plot DIR, boomdyn converge CASE: the scripts are found in
 * BOOMDYN_SCRIPTS, else beside the binary: ../scripts (the source tree's
 * build/) or ../share/boomdyn/scripts (make install).  They get the binary's
 * own path in BOOMDYN_BIN. */
static int find_script(const char *cmd, const char *name, char *script, size_t len) {
  const char *dir = getenv("BOOMDYN_SCRIPTS");
  char exe[1024];
  ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n < 0) { fprintf(stderr, "boomdyn: %s: cannot locate the boomdyn binary\n", cmd); return 2; }
  exe[n] = 0;
  setenv("BOOMDYN_BIN", exe, 1);
  if (dir) {
    snprintf(script, len, "%s/%s", dir, name);
  } else {
    char *slash = strrchr(exe, '/');
    if (slash) *slash = 0;
    snprintf(script, len, "%s/../scripts/%s", exe, name);
    if (access(script, X_OK)) snprintf(script, len, "%s/../share/boomdyn/scripts/%s", exe, name);
  }
  if (access(script, X_OK)) {
    fprintf(stderr, "boomdyn: %s: %s not found (set BOOMDYN_SCRIPTS to the scripts/ folder)\n", cmd, script);
    return 2;
  }
  return 0;
}

static int cmd_script(const char *cmd, const char *name, int argc, char **argv) {
  char script[1200];
  if (find_script(cmd, name, script, sizeof script)) return 2;
  char *args[64];
  int k = 0;
  args[k++] = script;
  for (int i = 2; i < argc && k < 63; i++) args[k++] = argv[i];
  args[k] = NULL;
  execv(script, args);
  fprintf(stderr, "boomdyn: %s: cannot run %s\n", cmd, script);
  return 2;
}

static int cmd_script(const char *cmd, const char *name, int argc, char **argv);

/* boomdyn help [COMMAND] */
static int cmd_help(const char *cmd, FILE *f) {
  if (!cmd) { usage(f); fprintf(f, "boomdyn help COMMAND: the options of one command.\n"); return 0; }
  const help_entry *h = help_of(cmd);
  if (!h) {
    fprintf(stderr, "boomdyn: help: unknown command '%s' (commands: run, check, accel, modes, plot, converge, sweep)\n", cmd);
    return 2;
  }
  if (!h->text) { /* the script's own usage */
    char *args[] = {(char *)"boomdyn", (char *)cmd, (char *)"--help", NULL};
    return cmd_script(cmd, !strcmp(cmd, "plot") ? "plot.sh" : cmd, 3, args);
  }
  fputs(h->text, f);
  return 0;
}

int main(int argc, char **argv) {
  if (argc >= 2 && !strcmp(argv[1], "help")) return cmd_help(argc >= 3 ? argv[2] : NULL, stdout);
  /* COMMAND --help (or -h) anywhere among its arguments */
  if (argc >= 3 && help_of(argv[1]) && help_of(argv[1])->text)
    for (int i = 2; i < argc; i++)
      if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) return cmd_help(argv[1], stdout);
  if (argc == 2 && help_of(argv[1]) && help_of(argv[1])->text) { /* a command without its case */
    fprintf(stderr, "boomdyn: %s: expected a case file\n", argv[1]);
    fputs(help_of(argv[1])->text, stderr);
    return 2;
  }
  if (argc >= 2 && !strcmp(argv[1], "plot")) {
    if (argc < 3) { usage(stderr); return 2; }
    return cmd_script("plot", "plot.sh", argc, argv);
  }
  if (argc >= 2 && !strcmp(argv[1], "converge")) {
    if (argc < 3) { usage(stderr); return 2; }
    return cmd_script("converge", "converge", argc, argv);
  }
  if (argc >= 2 && !strcmp(argv[1], "sweep")) {
    if (argc < 3) { usage(stderr); return 2; }
    return cmd_script("sweep", "sweep", argc, argv);
  }
  if (argc == 2 && (!strcmp(argv[1], "--version") || !strcmp(argv[1], "version"))) {
    printf("boomdyn %s\n", BD_VERSION);
    return 0;
  }
  if (argc == 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) { usage(stdout); return 0; }
  if (argc >= 2 && !(help_of(argv[1]) && help_of(argv[1])->text)) {
    fprintf(stderr, "boomdyn: unknown command '%s' (expected run, check, plot, converge, sweep, accel, modes, help or "
            "--version)\n", argv[1]);
    usage(stderr);
    return 2;
  }
  cli c;
  int rc = parse_cli(argc, argv, &c);
  if (rc) return rc;
  if (strcmp(c.cmd, "check") && strcmp(c.cmd, "accel") && strcmp(c.cmd, "run") && strcmp(c.cmd, "modes") &&
      strcmp(c.cmd, "continue")) {
    fprintf(stderr, "boomdyn: unknown command '%s'\n", c.cmd);
    usage(stderr);
    return 2;
  }
  if (bd_case_is_tree(c.file, c.set, c.nset)) return cmd_tree(&c); /* several booms (cli_tree.c) */
  if (c.dir && access(c.file, F_OK)) { /* continue: a tree's folder has no restart.yaml */
    char cy[BD_OUTDIR_MAX + 32];
    snprintf(cy, sizeof cy, "%s/case.yaml", c.dir);
    if (bd_case_is_tree(cy, NULL, 0)) {
      fprintf(stderr, "boomdyn: continue: %s holds the run of a case with beams: (several booms), which is not "
              "continued: run its case.yaml again with a later run.t_end\n", c.dir);
      return 2;
    }
  }
  char err[1024];
  bd_model *m = load(&c, err, sizeof err);
  if (!m) { fprintf(stderr, "boomdyn: %s\n", err); return 2; }
  if (m->ctl.plugin) { /* a plugin is native code: loaded only when the user says so */
    char pe[BD_PLUGIN_PATHMAX + 256], le[2 * BD_PLUGIN_PATHMAX + 512];
    if (!c.allow_plugin && strcmp(c.cmd, "check")) {
      snprintf(pe, sizeof pe, "control.plugin.path: loading '%s' would run its code: give --allow-plugin (or set "
               "BOOMDYN_ALLOW_PLUGIN=1) to allow it; nothing was loaded", m->ctl.plugin_path);
      bd_case_locate(c.file, c.set, c.nset, pe, le, sizeof le);
      fprintf(stderr, "boomdyn: %s\n", le);
      bd_model_free(m);
      return 2;
    }
    if (c.allow_plugin && !strcmp(c.cmd, "check")) { /* check with the opt-in: does it load? */
      char cerr[1024];
      bd_control *ctl = bd_control_alloc(m, cerr, sizeof cerr);
      if (!ctl) {
        snprintf(pe, sizeof pe, "%.1000s", cerr);
        bd_case_locate(c.file, c.set, c.nset, pe, le, sizeof le);
        fprintf(stderr, "boomdyn: %s\n", le);
        bd_model_free(m);
        return 2;
      }
      bd_control_free(ctl);
    }
  }
  if (!c.t_given) c.t = m->t_run; /* the instant the run starts from */
  if (m->feedback && strcmp(c.cmd, "run") && c.t != m->t_run) { /* l is state: known at the start only */
    fprintf(stderr, "boomdyn: %s: --t: a feedback deployment's length is known at its start (t = %g s) only; "
            "later it is the run's state\n", c.file, m->t_run);
    bd_model_free(m);
    return 2;
  }
  if (!strcmp(c.cmd, "check")) {
    bd_instant in;
    bd_instant_fixed(m, c.t, &in);
    printf("%s: ok\n", c.file);
    bd_model_print(m, &in, stdout);
    if (m->warning[0]) fprintf(stderr, "boomdyn: %s: warning: %s\n", c.file, m->warning);
    if (m->dep_warning[0]) fprintf(stderr, "boomdyn: %s: warning: %s\n", c.file, m->dep_warning);
    if (m->ctl.plugin)
      printf("plugin: %s, symbol %s: %s\n", m->ctl.plugin_path, m->ctl.plugin_symbol,
             c.allow_plugin ? "loads (--allow-plugin)"
                            : "native code, not loaded: run, accel and modes need --allow-plugin (or "
                              "BOOMDYN_ALLOW_PLUGIN=1)");
    rc = 0;
  } else if (!strcmp(c.cmd, "run")) {
    bd_cli_catch_signals();
    rc = cmd_run(m, &c);
  } else if (!strcmp(c.cmd, "continue")) {
    bd_cli_catch_signals();
    rc = cmd_continue(m, &c);
  } else if (!strcmp(c.cmd, "modes")) {
    rc = cmd_modes(m, &c);
  } else {
    rc = cmd_accel(m, &c);
  }
  bd_model_free(m);
  return rc;
}
