/* Controllers that fail (tests/regress/control.sh): the run must end with
 * exit status 1 and the reason, and keep its complete rows. */
#include <math.h>
#include <stdio.h>

#include "boomdyn.h"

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
