/* The units of every result (docs/user-guide.md, Outputs): DIR/units.csv, one row per
 * column of history.csv, events.csv, shapes.csv and frequencies.csv and per
 * value of summary.json, as `file,column,unit` (SI; "1" for a ratio or a
 * count, "" for text).  A sidecar rather than a units row, so that every CSV
 * stays one header and numbers.  The same lists write the files' header
 * lines (bd_output_header), so a column cannot be without its unit. */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "boomdyn.h"
#include "output.h"

typedef struct unit_row { const char *col, *unit; } unit_row;

static const unit_row hist_head[] = {
    {"t", "s"}, {"length", "m"}, {"n", "1"}, {"d", "m"}, {"tip_x", "m"}, {"tip_y", "m"}, {"tip_z", "m"},
};
static const unit_row hist_body[] = {
    {"kinetic", "J"},        {"spring", "J"},       {"gravity", "J"},      {"total_energy", "J"},
    {"jacobi", "J"},         {"root_moment", "N m"}, {"root_stress", "Pa"}, {"axial_force", "N"},
    {"base_fx", "N"},        {"base_fy", "N"},      {"base_fz", "N"},      {"base_mx", "N m"},
    {"base_my", "N m"},      {"base_mz", "N m"},    {"tip_deflection", "m"}, {"work_in", "J"},
    {"dissipated", "J"},     {"energy_jumps", "J"}, {"energy_residual", "J"},
};
static const unit_row hist_beam[] = {{"length_rate", "m/s"}, {"length_accel", "m/s^2"}};
static const unit_row hist_ctl[] = {
    {"thrust_x", "N"}, {"thrust_y", "N"}, {"thrust_z", "N"}, {"thrust", "N"}, {"impulse", "N s"},
};
static const unit_row hist_fb_planar[] = { /* a free base (docs/theory.md 13.5) */
    {"base_angle", "rad"}, {"base_rate", "rad/s"}, {"spin_rpm", "rpm"}, {"base_x", "m"}, {"base_y", "m"},
    {"com_x", "m"}, {"com_y", "m"}, {"momentum_x", "N s"}, {"momentum_y", "N s"}, {"angmom_z", "N m s"},
    {"base_energy", "J"},
};
static const unit_row hist_fb_spatial[] = {
    {"base_q0", "1"}, {"base_q1", "1"}, {"base_q2", "1"}, {"base_q3", "1"}, {"base_wx", "rad/s"},
    {"base_wy", "rad/s"}, {"base_wz", "rad/s"}, {"spin_rpm", "rpm"}, {"nutation", "rad"}, {"base_x", "m"},
    {"base_y", "m"}, {"base_z", "m"}, {"com_x", "m"}, {"com_y", "m"}, {"com_z", "m"}, {"momentum_x", "N s"},
    {"momentum_y", "N s"}, {"momentum_z", "N s"}, {"angmom_x", "N m s"}, {"angmom_y", "N m s"},
    {"angmom_z", "N m s"}, {"base_energy", "J"},
};
static const unit_row hist_fb_ctl[] = { /* a controller on a free base (docs/theory.md 13.10) */
    {"cmd_torque_x", "N m"}, {"cmd_torque_y", "N m"}, {"cmd_torque_z", "N m"}, {"cmd_force_x", "N"},
    {"cmd_force_y", "N"}, {"cmd_force_z", "N"}, {"base_work", "J"},
};
static const unit_row events[] = {
    {"t", "s"}, {"kind", ""}, {"n_before", "1"}, {"n_after", "1"}, {"length", "m"},
    {"remap_residual_pos", "m"}, {"remap_residual_vel", "m/s"}, {"energy_jump", "J"},
};
static const unit_row shapes[] = {
    {"t", "s"}, {"kind", ""}, {"k", "1"}, {"s", "m"}, {"x", "m"}, {"y", "m"}, {"z", "m"},
    {"moment", "N m"}, {"moment_inplane", "N m"}, {"moment_outofplane", "N m"},
};
static const unit_row freq_head[] = {{"t", "s"}, {"length", "m"}, {"n", "1"}, {"spin_hz", "Hz"}, {"base_hz", "Hz"}};
static const unit_row summary[] = {
    {"t_start", "s"}, {"t_end", "s"}, {"t_reached", "s"}, {"segments", "1"}, {"n_final", "1"},
    {"length_final", "m"}, {"wall_time_s", "s"}, {"solver_stats", "1"}, {"events", "1"},
    {"max_tip_deflection.value", "m"}, {"max_tip_deflection.t", "s"}, {"max_tip_deflection.length", "m"},
    {"max_root_moment.value", "N m"}, {"max_root_moment.t", "s"},
    {"max_root_stress.value", "Pa"}, {"max_root_stress.t", "s"},
    {"max_axial_force.value", "N"}, {"max_axial_force.t", "s"},
    {"max_base_force.value", "N"}, {"max_base_force.t", "s"},
    {"max_base_moment.value", "N m"}, {"max_base_moment.t", "s"},
    {"deployment.t_start", "s"}, {"deployment.start_rate", "m/s"}, {"deployment.t_stop", "s"},
    {"deployment.end_length", "m"}, {"deployment.stop_rate", "m/s"}, {"deployment.final_length", "m"},
    {"energy_initial", "J"}, {"energy_final", "J"}, {"work_in", "J"}, {"dissipated", "J"},
    {"energy_jumps", "J"}, {"energy_balance_rel", "1"}, {"energy_drift_rel", "1"}, {"jacobi_drift_rel", "1"},
    {"max_remap_residual_pos", "m"}, {"max_remap_residual_vel", "m/s"},
    {"control.max_length_accel.value", "m/s^2"}, {"control.max_length_accel.t", "s"},
    {"control.max_thrust.value", "N"}, {"control.max_thrust.t", "s"}, {"control.impulse", "N s"},
    {"control.min_length", "m"}, {"control.max_length", "m"}, {"control.target_length", "m"},
    {"references.at_length", "m"}, {"references.at_time", "s"},
    {"references.value", "m (N m for root_moment)"}, {"references.computed", "m (N m for root_moment)"},
    {"references.t", "s"},
    {"references.rel_diff", "1"}, {"references.band", "1"},
};
static const unit_row summary_fb[] = {
    {"free_base.spin_rpm_initial", "rpm"}, {"free_base.spin_rpm_final", "rpm"}, {"free_base.angle_final", "rad"},
    {"free_base.angmom_initial", "N m s"}, {"free_base.angmom_drift_rel", "1"},
    {"free_base.momentum_initial", "N s"}, {"free_base.momentum_drift_rel", "1"},
    {"free_base.event_max_dv", "m/s"}, {"free_base.event_max_dw", "rad/s"},
    {"free_base.stop_dv", "m/s"}, {"free_base.stop_dw", "rad/s"},
};

/* The columns of one file (BD_OUT_HIST, _EV, _SHP, _FRQ) of a model's run,
 * in order: as its header line (units 0), or as its rows of units.csv. */
typedef struct out_cols { FILE *f; const char *file; int units, k; } out_cols;

static void col(out_cols *c, const char *name, const char *unit) {
  if (c->units) fprintf(c->f, "%s,%s,%s\n", c->file, name, unit);
  else fprintf(c->f, "%s%s", c->k++ ? "," : "", name);
}
static void cols(out_cols *c, const unit_row *r, size_t n) {
  for (size_t i = 0; i < n; i++) col(c, r[i].col, r[i].unit);
}
#define COLS(c, tab) cols(c, tab, sizeof tab / sizeof tab[0])

static void file_columns(FILE *f, const bd_model *m, int which, int units) {
  static const char *const names[BD_NOUT] = {[BD_OUT_HIST] = "history.csv", [BD_OUT_EV] = "events.csv",
                                             [BD_OUT_SHP] = "shapes.csv", [BD_OUT_FRQ] = "frequencies.csv"};
  out_cols c = {f, names[which], units, 0};
  char nm[48];
  switch (which) {
  case BD_OUT_HIST:
    COLS(&c, hist_head);
    for (int i = 0; i < m->run.nprobe; i++)
      for (int k = 0; k < 3; k++) {
        snprintf(nm, sizeof nm, "p%g_%c", m->run.probe[i], "xyz"[k]);
        col(&c, nm, "m");
      }
    COLS(&c, hist_body);
    if (m->dpj) COLS(&c, hist_beam);
    if (m->ctl.thruster || m->ctl.plugin) COLS(&c, hist_ctl);
    if (m->nbase == 6) COLS(&c, hist_fb_planar);
    else if (m->nbase) COLS(&c, hist_fb_spatial);
    if (m->nbase && m->controlled) COLS(&c, hist_fb_ctl);
    break;
  case BD_OUT_EV: COLS(&c, events); break;
  case BD_OUT_SHP: COLS(&c, shapes); break;
  case BD_OUT_FRQ:
    COLS(&c, freq_head);
    for (int i = 1; i <= m->run.frequencies; i++) {
      snprintf(nm, sizeof nm, "f%d", i);
      col(&c, nm, "Hz");
    }
    break;
  default: break;
  }
  if (!units) fputc('\n', f);
}

void bd_output_header(FILE *f, const bd_model *m, int which) { file_columns(f, m, which, 0); }

int bd_write_units(int dfd, const char *dir, const bd_model *m, char *err, size_t errlen) {
  int fd = bd_create_at(dfd, ".units.csv.tmp");
  FILE *f = fd < 0 ? NULL : fdopen(fd, "w");
  if (!f) {
    if (fd >= 0) close(fd);
    snprintf(err, errlen, "%s/.units.csv.tmp: cannot write: %s", dir, strerror(errno));
    return -1;
  }
  fprintf(f, "file,column,unit\n");
  file_columns(f, m, BD_OUT_HIST, 1);
  file_columns(f, m, BD_OUT_EV, 1);
  if (m->dpj) file_columns(f, m, BD_OUT_SHP, 1);
  if (m->dpj && m->run.frequencies > 0) file_columns(f, m, BD_OUT_FRQ, 1);
  out_cols c = {f, "summary.json", 1, 0};
  COLS(&c, summary);
  if (m->nbase) COLS(&c, summary_fb);
  int bad = fflush(f) || ferror(f);
  if (fclose(f) || bad || renameat(dfd, ".units.csv.tmp", dfd, "units.csv")) {
    snprintf(err, errlen, "%s/units.csv: cannot write: %s", dir, strerror(errno ? errno : EIO));
    unlinkat(dfd, ".units.csv.tmp", 0);
    return -1;
  }
  return 0;
}
