/* A controller that reports what it sees (tests/regress/free_base_control.sh):
 * each call appends the view's time and B's state to the file named by
 * BOOMDYN_PROBE (a test's side effect, not a pure controller's), and it
 * commands the constant torque param[0] about b3 on a free base. */
#include <stdio.h>
#include <stdlib.h>

#include "boomdyn.h"

BD_PLUGIN_ABI_EXPORT;

int base_probe(const bd_control_view *v, bd_control_cmd *cmd) {
  const char *path = getenv("BOOMDYN_PROBE");
  if (path) {
    FILE *f = fopen(path, "a");
    if (!f) { snprintf(cmd->message, sizeof cmd->message, "cannot open BOOMDYN_PROBE"); return 1; }
    fprintf(f, "%.17g,%d", v->t, v->free_base);
    for (int i = 0; i < 4; i++) fprintf(f, ",%.17g", v->base_att[i]);
    for (int i = 0; i < 3; i++) fprintf(f, ",%.17g", v->w[i]);
    for (int i = 0; i < 3; i++) fprintf(f, ",%.17g", v->base_pos[i]);
    for (int i = 0; i < 3; i++) fprintf(f, ",%.17g", v->base_vel[i]);
    fputc('\n', f);
    fclose(f);
  }
  cmd->base_torque[2] = v->nparam > 0 ? v->param[0] : 0.0;
  return 0;
}
