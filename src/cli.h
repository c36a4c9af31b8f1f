/* The command line's shared parts (internal to the boomdyn binary): the
 * parsed command line, and the run commands (cli_run.c) main.c dispatches. */
#ifndef BD_CLI_H
#define BD_CLI_H
#include "boomdyn.h"

#define MAXSET 256
typedef struct {
  const char *cmd, *file, *method, *outdir;
  double t;
  int t_given;           /* --t was given; else t is the run's start (run.t_start of a restart) */
  int quiet, count;
  int allow_plugin;      /* --allow-plugin, or BOOMDYN_ALLOW_PLUGIN=1: a case's control.plugin may be loaded */
  int force;             /* run --force: an unmarked, non-empty output folder may be used */
  const char *dir;       /* continue: the run folder (file is then DIR/restart.yaml) */
  char tset[64];         /* continue --t-end T, as the override run.t_end=T */
  char rfile[BD_OUTDIR_MAX + 32];
  int nset;
  const char *set[MAXSET];
} cli;

/* The stop signals (SIGINT, SIGTERM, SIGHUP, SIGUSR1, SIGUSR2, SIGXCPU,
 * SIGALRM) end a run after its current step; SIGPIPE is ignored. */
void bd_cli_catch_signals(void);
/* boomdyn run CASE: the run into its folder, restart.yaml, the messages; the exit status */
int cmd_run(const bd_model *m, const cli *c);
/* boomdyn continue DIR: the run in DIR goes on from its restart.yaml, in place */
int cmd_continue(const bd_model *m, const cli *c);
/* The stop request the signals set (cli_run.c), and a signal's name. */
volatile sig_atomic_t *bd_cli_stop(void);
const char *bd_cli_signal_name(int sig);
/* The case (path with sets) as DIR/name through the folder's descriptor dfd:
 * a fresh temporary, then renamed.  0, or -1 with err. */
int bd_cli_write_case(int dfd, const char *name, const char *path, const char *const *sets, int nsets,
                      const char *shown, const char *base, char *err, size_t errlen);
/* accel's STATE from stdin (main.c): at most cap numbers into y, *cnt read
 * (cap + 1: more than cap).  0, or 2 with the message on stderr. */
int bd_cli_read_state(double *y, long cap, long *cnt);
/* The run's folder: -o DIR, else out/NAME (name: the case's).  0, or 2 with the message on stderr. */
int bd_cli_run_dir(const cli *c, const char *name, char *dir, size_t cap);
/* boomdyn check or run on a case of several booms (beams:; cli_tree.c); the exit status */
int cmd_tree(const cli *c);
#endif
