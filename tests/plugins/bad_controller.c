/* Controllers that fail (tests/regress/control.sh): the run must end with
 * exit status 1 and the reason, and keep its complete rows. */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "boomdyn.h"

BD_PLUGIN_ABI_EXPORT;

/* writes through the view (casting its const away): q, u and the parameters
 * get garbage, then it commands nothing; a run under it must be the run
 * under `quiet` */
int scribble(const bd_control_view *v, bd_control_cmd *cmd) {
  double *q = (double *)v->q, *u = (double *)v->u, *p = (double *)v->param;
  for (int k = 0; k < v->N; k++) { q[k] += 0.3; u[k] -= 7.0; }
  for (int i = 0; i < v->nparam; i++) p[i] = 1e6;
  cmd->ldd = 0.0;
  return 0;
}

/* commands nothing */
int quiet(const bd_control_view *v, bd_control_cmd *cmd) {
  (void)v;
  cmd->ldd = 0.0;
  return 0;
}

/* l'' = NaN once t passes params[0] */
int nan_after(const bd_control_view *v, bd_control_cmd *cmd) {
  cmd->ldd = v->t > v->param[0] ? NAN : 0.0;
  return 0;
}

/* refuses once t passes params[0] */
int refuse_after(const bd_control_view *v, bd_control_cmd *cmd) {
  if (v->t > v->param[0]) {
    snprintf(cmd->message, sizeof cmd->message, "sensor lost at t = %g s", v->t);
    return 7;
  }
  cmd->ldd = 0.0;
  return 0;
}

/* hangs once t passes params[0]: each call then sleeps params[1] s, whatever
 * signals come (a run stuck in a step, for the second-signal test); on the
 * first such call it creates the file $BD_STALL_MARK, if set */
int stall_after(const bd_control_view *v, bd_control_cmd *cmd) {
  if (v->t > v->param[0]) {
    const char *mark = getenv("BD_STALL_MARK");
    FILE *f = mark ? fopen(mark, "w") : NULL;
    if (f) fclose(f);
    struct timespec left = {(time_t)v->param[1], 0};
    while (nanosleep(&left, &left) != 0) continue;
  }
  cmd->ldd = 0.0;
  return 0;
}

/* Code that runs when the library is loaded, before any symbol is looked up
 * (an ELF constructor): it creates the file $BD_LOAD_MARK, if set, so that a
 * test sees whether boomdyn loaded the library at all. */
static void on_load(void) __attribute__((constructor));
static void on_load(void) {
  const char *p = getenv("BD_LOAD_MARK");
  if (p && *p) {
    FILE *f = fopen(p, "w");
    if (f) fclose(f);
  }
}

/* End the process once t passes params[0]: exit(0) (a status that would say
 * "success"), abort(), or a segmentation fault (raised, not provoked: the
 * same signal, deterministic).  The run must keep its rows and say so. */
int exit_after(const bd_control_view *v, bd_control_cmd *cmd) {
  if (v->t > v->param[0]) exit(0);
  cmd->ldd = 0.0;
  return 0;
}
int abort_after(const bd_control_view *v, bd_control_cmd *cmd) {
  if (v->t > v->param[0]) abort();
  cmd->ldd = 0.0;
  return 0;
}
int segv_after(const bd_control_view *v, bd_control_cmd *cmd) {
  if (v->t > v->param[0]) raise(SIGSEGV);
  cmd->ldd = 0.0;
  return 0;
}
