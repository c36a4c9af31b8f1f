/* Case files: the bad fixtures in tests/bad/ give status 2 with
 * "FILE:LINE:COL: KEY: ..." (LINE:COL hard-coded from the fixtures), the
 * shipped cases parse to the right values, and `$BD_BIN check` exits 2 / 0.
 * Run from the repository root (make unit). */
#include "caseio_util.h"


/* ------------------------------------------------------ bad fixtures --- */

typedef struct {
  const char *file; /* tests/bad/<file> */
  const char *where; /* "LINE:COL" or NULL (no mark: missing file) */
  const char *key;   /* dotted key, or NULL (top-level / YAML errors) */
  const char *msg;   /* a fragment of the message */
} bad_case;

static const bad_case bad[] = {
    {"missing_key.yaml", "3:3", "beam.rho", "missing required key"},
    {"wrong_type.yaml", "3:13", "chain.bodies[0].mass", "expected a number >= 0, got 'heavy'"},
    {"negative_length.yaml", "3:19", "beam.segment_length", "expected a number > 0, got '-1.0'"},
    {"unknown_key.yaml", "5:7", "chain.bodies[1].foo", "unknown key 'foo' (expected one of: mass,"},
    {"duplicate_key.yaml", "5:7", "chain.bodies[0].mass", "duplicate key 'mass'"},
    {"malformed.yaml", "5:8", NULL, "malformed YAML: did not find expected ',' or ']'"},
    {"empty.yaml", "1:1", NULL, "expected a YAML mapping at top level"},
    {"empty_doc.yaml", "1:1", NULL, "expected a YAML mapping at top level"},
    {"wrong_length.yaml", "4:11", "chain.bodies[0].r2", "expected a list of 3 numbers, got a list of 2"},
    {"non_orthogonal.yaml", "5:11", "chain.bodies[0].C0", "expected a rotation matrix"},
    {"both_ei_e.yaml", "6:3", "beam.E", "not both"},
    {"does_not_exist.yaml", NULL, NULL, "cannot open: No such file or directory"},
    {"scalar_for_list.yaml", "4:10", "gravity", "expected a list of 3 numbers, got '9.81'"},
    {"zero_axis.yaml", "4:13", "chain.bodies[0].axis", "expected a nonzero direction vector"},
    {"rot_type_mismatch.yaml", "9:5", "base.rotation.omega",
     "key 'base.rotation.omega' does not apply to type spinup"},
    {"initial_count.yaml", "8:6", "initial.q", "expected a list of 6 numbers"},
    {"chain_and_beam.yaml", "4:1", "beam", "exactly one of 'chain' or 'beam'"},
    {"neither.yaml", "1:1", "chain", "missing required key"},
    {"anchor_too_far.yaml", "8:8", "base.anchor.d", "<= beam.segment_length (= 1), got '1.5'"},
    {"links_not_integer.yaml", "2:10", "beam.links", "expected an integer"},
    {"solid_with_wall.yaml", "9:5", "beam.section.wall", "does not apply to shape solid"},
    {"wall_too_thick.yaml", "9:11", "beam.section.wall", "<= diameter/2"},
    {"missing_section.yaml", "2:3", "beam.section", "missing required key (required with 'E')"},
    {"shear_no_area.yaml", "7:5", "beam.shear.area", "missing required key"},
    {"not_psd.yaml", "4:16", "chain.bodies[0].inertia", "positive semidefinite"},
    {"times_not_increasing.yaml", "7:20", "base.rotation.times[2]", "strictly increasing"},
    {"top_level_list.yaml", "1:1", NULL, "expected a YAML mapping at top level, got a list"},
    {"two_documents.yaml", "5:1", NULL, "expected a single YAML document"},
    {"quoted_number.yaml", "3:13", "chain.bodies[0].mass", "got a quoted string '1.0'"},
    {"axis_and_axes.yaml", "5:7", "chain.bodies[0].axes", "either 'axis' or 'axes'"},
    {"peraxis_length.yaml", "5:18", "chain.bodies[0].stiffness", "a list of 2 (one per axis)"},
    {"bad_enum.yaml", "2:10", "beam.model", "expected planar or spatial, got 'curved'"},
    {"spinup_missing.yaml", "6:5", "base.rotation.omega1", "missing required key"},
    /* deployment */
    {"deploy_final_below_start.yaml", "8:17", "deployment.final_length",
     "expected a number > start_length (= 50) for mode extrude, got '20'"},
    {"deploy_final_above_start.yaml", "8:17", "deployment.final_length",
     "expected a number < start_length (= 100) for mode retract, got '150'"},
    {"deploy_start_short.yaml", "8:17", "deployment.start_length",
     "expected a number >= beam.segment_length (= 5: at least one link out), got '3'"},
    {"deploy_table_not_monotone.yaml", "10:19", "deployment.times[2]",
     "expected a time > 100 (strictly increasing), got '50'"},
    {"deploy_speeds_count.yaml", "11:11", "deployment.speeds",
     "expected a list of 3 numbers >= 0 (one per time), got a list of 2 items"},
    {"deploy_negative_speed.yaml", "11:15", "deployment.speeds[1]", "expected a number >= 0, got '-0.2'"},
    {"deploy_unknown_law.yaml", "6:8", "deployment.law",
     "expected eq20, eq21, constant, table, feedback or profile, got 'eq22'"},
    {"deploy_vmax_missing.yaml", "6:3", "deployment.v_max", "missing required key (required with law eq20)"},
    {"deploy_speed_eq20.yaml", "11:3", "deployment.speed",
     "key 'deployment.speed' does not apply to law eq20"},
    {"deploy_mode_missing.yaml", "6:3", "deployment.mode",
     "missing required key (required with law constant)"},
    {"deploy_clock_zero.yaml", "11:22", "deployment.clock_zero_length",
     "expected a number from 0 to start_length (= 5) for mode extrude, got '10'"},
    {"deploy_profile_rate_sign.yaml", "9:20", "deployment.rates[2]",
     "expected a number <= 0 (a retraction: lengths[2] = 20 < lengths[0] = 50), got '0.5'"},
    {"deploy_profile_not_monotone.yaml", "8:17", "deployment.lengths[1]",
     "expected a number from 20 to 50 (the lengths move monotonically from lengths[0] = 50 to lengths[2] = 20), "
     "got '55'"},
    {"deploy_profile_mode.yaml", "7:3", "deployment.mode",
     "key 'deployment.mode' does not apply to law profile (the mode, start and final length follow from lengths)"},
    {"deploy_profile_overshoot.yaml", "9:20", "deployment.rates[2]",
     "expected rates and accels that keep the interpolated length monotone: between times[1] = 10 s and "
     "times[2] = 20 s it moves back 0.0253 m (at t = 12.03125 s), got '-9'"},
    {"deploy_profile_accels_count.yaml", "10:11", "deployment.accels",
     "expected a list of 3 numbers (one per time), got a list of 2 items"},
    {"deploy_chain.yaml", "4:1", "deployment", "deployment needs a beam"},
    {"deploy_with_links.yaml", "2:3", "beam.links",
     "key 'beam.links' does not apply with a deployment (n follows from deployment.start_length)"},
    {"deploy_anchor_d.yaml", "6:34", "base.anchor.d",
     "key 'base.anchor.d' does not apply with a deployment"},
    /* run */
    {"run_hold_no_deploy.yaml", "8:3", "run.hold",
     "key 'run.hold' does not apply to a case without a deployment"},
    {"run_hold_and_t_end.yaml", "13:3", "run.hold", "expected either 't_end' or 'hold', not both"},
    {"run_max_steps_fraction.yaml", "4:14", "run.max_steps", "expected an integer from 1 to 2000000000, got '1000.5'"},
    {"reference_both_at.yaml", "4:38", "reference[0].at_time", "expected exactly one of 'at_length' (m) and 'at_time' (s)"},
    {"reference_no_value.yaml", "4:5", "reference[0].value", "expected a 'value' in each reference"},
    {"run_unknown_solver.yaml", "4:11", "run.solver",
     "expected auto, bdf-dense, bdf-gmres, bdf-pgmres, bdf2-pgmres, adams or esdirk3-pgmres, got 'bdf-klu'"},
    {"run_too_many_probes.yaml", "4:11", "run.probes",
     "expected a list of at most 16 numbers >= 0 (m from the tip), got a list of 17 items"},
    {"run_probe_beyond_tip.yaml", "4:21", "run.probes[2]",
     "expected a number from 0 to 150 (the longest the beam gets), got '155'"},
    /* hostile input (the loader's caps, docs/case-format.md Limits): tags, aliases, nesting, ranges */
    {"tagged_number.yaml", "3:13", "chain.bodies[0].mass", "expected a value without a YAML tag, got tag '!!str'"},
    {"deep_nesting.yaml", "2:73", NULL, "nested too deeply (more than 64 levels"},
    {"alias_undefined.yaml", "6:6", NULL, "alias '*s' names no complete anchor before it"},
    {"alias_self.yaml", "5:7", NULL, "alias '*b' names no complete anchor before it"},
    {"alias_bomb.yaml", "6:36", NULL, "too large (more than 100000 YAML nodes with aliases expanded)"},
    {"range_rho.yaml", "4:8", "beam.rho", "expected a number from 1e-09 to 100000 kg/m, got '1e-300'"},
    {"range_E.yaml", "5:6", "beam.E", "expected a number from 1 to 1e+13 Pa, got '1e308'"},
    {"range_wall_subnormal.yaml", "6:48", "beam.section.wall", "got '1e-320' (beyond the range of a double)"},
    {"range_tolerances.yaml", "4:23", "run.rtol", "expected a number from 1e-15 to 0.01, got '1e308'"},
    {"number_underflow.yaml", "3:22", "chain.bodies[0].r2[0]", "got '-1e-400' (beyond the range of a double)"},
    /* control (docs/theory.md 12) */
    {"control_not_feedback.yaml", "6:15", "control.deployment", "expected deployment.law feedback with it"},
    {"feedback_no_law.yaml", "4:19", "deployment.law", "law feedback needs its l'' law"},
    {"control_plugin_and_thruster.yaml", "7:3", "control.plugin", "expected either 'plugin'"},
    {"feedback_no_t_end.yaml", "1:1", "run.t_end", "a feedback deployment has no end of its own"},
    {"control_target_outside.yaml", "6:43", "control.deployment.target_length",
     "expected a number from deployment.min_length (= 5) to deployment.max_length (= 160), got '170'"},
    {"control_plugin_symbol.yaml", "6:32", "control.plugin.symbol", "expected a C identifier"},
};
#define NBAD ((int)(sizeof bad / sizeof bad[0]))

START_TEST(test_bad_fixture) {
  const bad_case *b = &bad[_i];
  char path[256], want[512], err[ERRLEN];
  bd_spec s;
  snprintf(path, sizeof path, "tests/bad/%s", b->file);
  memset(err, 0, sizeof err);
  int rc = bd_case_read(path, &s, err, sizeof err);
  ck_assert_msg(rc == 2, "%s: status %d (err '%s')", path, rc, err);
  /* the prefix FILE[:LINE:COL]: [KEY: ] */
  snprintf(want, sizeof want, "%s%s%s: %s%s", path, b->where ? ":" : "", b->where ? b->where : "",
           b->key ? b->key : "", b->key ? ": " : "");
  ck_assert_msg(strncmp(err, want, strlen(want)) == 0, "%s: got '%s', want prefix '%s'", path, err, want);
  ck_assert_msg(strstr(err, b->msg) != NULL, "%s: got '%s', want '%s' in it", path, err, b->msg);
  ck_assert_msg(strchr(err, '\n') == NULL, "%s: message is not one line", path);
  /* a failed read leaves the spec initialised, nothing allocated */
  ck_assert_ptr_null(s.body);
  ck_assert_ptr_null(s.q0);
  ck_assert_ptr_null(s.rot.tab_t);
  ck_assert_ptr_null(s.deploy.tab_t);
  ck_assert_ptr_null(s.deploy.tab_v);
  bd_spec_free(&s);
}
END_TEST

START_TEST(test_small_err_buffer) {
  bd_spec s;
  char err[12];
  ck_assert_int_eq(bd_case_read("tests/bad/unknown_key.yaml", &s, err, sizeof err), 2);
  ck_assert_uint_eq(strlen(err), sizeof err - 1);
  ck_assert_int_eq(bd_case_read("tests/bad/unknown_key.yaml", &s, NULL, 0), 2);
  bd_spec_free(&s);
}
END_TEST

/* ----------------------------------------------------- shipped cases --- */


/* bd_spec_init's run defaults: a case without a `run` section. */
static void check_run_defaults(const bd_run_spec *r) {
  ck_assert_msg(r->t_end == -1.0, "t_end = %g", r->t_end);
  ck_assert_msg(r->hold == 0.0, "hold = %g", r->hold);
  ck_assert_msg(r->output_interval == 1.0, "output_interval = %g", r->output_interval);
  ck_assert_int_eq(r->solver, BD_SOLVER_AUTO);
  ck_assert_msg(r->rtol == 1e-8 && r->atol == 1e-10, "rtol %g atol %g", r->rtol, r->atol);
  ck_assert_msg(r->max_step == 0.0, "max_step = %g", r->max_step);
  ck_assert_int_eq(r->max_steps, 100000);
  ck_assert_int_eq(r->nprobe, 0);
}


START_TEST(test_pendulum_spin) {
  bd_spec s;
  read_ok("cases/pendulum_spin.yaml", &s);
  ck_assert_str_eq(s.name, "pendulum_spin");
  ck_assert_int_eq(s.kind, BD_CHAIN);
  ck_assert_int_eq(s.nbody, 1);
  const bd_body_spec *b = &s.body[0];
  ck_close(b->mass, 1.0);
  for (int i = 0; i < 9; i++) ck_close(b->inertia[i], 0.0);
  ck_close(b->r2[0], -1.0);
  ck_close(b->r2[1], 0.0);
  ck_close(b->r1[0], 0.0);
  ck_assert_int_eq(b->ndof, 1);
  ck_close(b->axis[0][2], 1.0);
  ck_close(b->C0[0], 1.0);
  ck_close(b->C0[4], 1.0);
  ck_close(b->C0[1], 0.0);
  ck_assert_int_eq(s.rot.kind, BD_ROT_CONSTANT);
  ck_close(s.rot.omega[0], 0.0);
  ck_close(s.rot.omega[2], 1.0);
  ck_close(s.anchor_d, 1.0);
  ck_close(s.anchor_dir[0], 1.0);
  ck_assert_int_eq(s.trans.kind, BD_TRANS_NONE);
  ck_assert_int_eq(s.nq0, 1);
  ck_assert_int_eq(s.nu0, 1);
  ck_close(s.q0[0], 0.1);
  ck_close(s.u0[0], 0.0);
  ck_close(s.gravity[2], 0.0);
  ck_close(s.C_NB0[8], 1.0);
  ck_close(s.run.t_end, 31.4159265358979); /* five periods */
  ck_close(s.run.output_interval, 0.05);
  ck_close(s.run.rtol, 1e-10);
  ck_assert_int_eq(s.deploy.law, BD_DEPLOY_NONE);
  bd_spec_free(&s);
}
END_TEST

START_TEST(test_chain_random) {
  bd_spec s;
  read_ok("cases/chain_random.yaml", &s);
  ck_assert_str_eq(s.name, "chain_random");
  ck_assert_int_eq(s.kind, BD_CHAIN);
  ck_assert_int_eq(s.nbody, 3);
  /* body 1: scalar stiffness, normalised axis */
  const bd_body_spec *b = &s.body[0];
  ck_close(b->mass, 0.7);
  ck_close(b->inertia[0], 0.02);
  ck_close(b->inertia[4], 0.03);
  ck_close(b->inertia[8], 0.04);
  ck_close(b->inertia[1], 0.0);
  ck_assert_int_eq(b->ndof, 1);
  ck_close(b->axis[0][0], 0.0);
  ck_close(b->axis[0][1], sqrt(0.5));
  ck_close(b->axis[0][2], sqrt(0.5));
  ck_close(b->stiffness[0], 2.0);
  ck_close(b->damping[0], 0.05);
  ck_close(b->force[1], 0.1);
  ck_close(b->r1[1], 0.1);
  ck_close(b->r2[2], 0.02);
  /* body 2: the two-DOF hinge */
  b = &s.body[1];
  ck_assert_int_eq(b->ndof, 2);
  ck_close(b->axis[0][2], 1.0);
  ck_close(b->axis[1][1], 1.0);
  ck_close(b->axis[1][2], 0.0);
  ck_close(b->stiffness[0], 5.0);
  ck_close(b->stiffness[1], 3.0);
  ck_close(b->damping[0], 0.1);
  ck_close(b->damping[1], 0.1);
  ck_close(b->rest[0], 0.05);
  ck_close(b->rest[1], -0.02);
  ck_close(b->inertia[1], 0.001);
  ck_close(b->inertia[3], 0.001);
  ck_close(b->inertia[5], 0.002);
  ck_close(b->inertia[8], 0.07);
  ck_close(b->C0[0], 0.6);
  ck_close(b->C0[1], -0.8);
  ck_close(b->C0[3], 0.8);
  ck_close(b->C0[8], 1.0);
  /* body 3, the root */
  b = &s.body[2];
  double n = sqrt(1.01);
  ck_close(b->axis[0][0], 0.1 / n);
  ck_close(b->axis[0][2], 1.0 / n);
  ck_close(b->torque[2], 0.01);
  ck_close(b->r1[0], 0.2);
  ck_close(s.gravity[2], -9.81);
  ck_assert_int_eq(s.rot.kind, BD_ROT_SPINUP);
  ck_close(s.rot.omega[2], 1.0);
  ck_close(s.rot.omega0, 0.0);
  ck_close(s.rot.omega1, 0.5);
  ck_close(s.rot.t0, 0.0);
  ck_close(s.rot.t1, 10.0);
  ck_close(s.anchor_d, 0.3);
  ck_close(s.anchor_dir[0], 1.0);
  ck_assert_int_eq(s.nq0, 4);
  ck_assert_int_eq(s.nu0, 4);
  ck_close(s.q0[1], -0.2);
  ck_close(s.q0[3], 0.05);
  ck_close(s.u0[3], -0.1);
  ck_close(s.run.t_end, 20.0);
  ck_close(s.run.rtol, 1e-10);
  bd_spec_free(&s);
}
END_TEST

START_TEST(test_beam_static) {
  bd_spec s;
  read_ok("cases/beam_static.yaml", &s);
  ck_assert_str_eq(s.name, "beam_static");
  ck_assert_int_eq(s.kind, BD_BEAM_PLANAR);
  ck_assert_int_eq(s.beam.links, 5);
  ck_close(s.beam.L, 1.0);
  ck_close(s.beam.rho, 0.1);
  ck_close(s.beam.EI, 100.0);
  ck_assert_int_eq(s.beam.section, BD_SECTION_NONE);
  ck_close(s.beam.kappa, 0.0);
  ck_close(s.beam.tip_mass, 0.0);
  ck_assert_int_eq(s.rot.kind, BD_ROT_NONE);
  ck_assert_int_eq(s.trans.kind, BD_TRANS_NONE);
  ck_close(s.anchor_d, 0.0);
  ck_assert_int_eq(s.nq0, 0);
  ck_assert_ptr_null(s.q0);
  ck_assert_int_eq(s.nbody, 0);
  ck_close(s.run.t_end, 10.0);
  ck_close(s.run.output_interval, 0.5);
  ck_assert_int_eq(s.run.solver, BD_SOLVER_AUTO);
  ck_assert_int_eq(s.deploy.law, BD_DEPLOY_NONE);
  bd_spec_free(&s);
}
END_TEST

/* ------------------------------------------------- generated cases --- */

START_TEST(test_wisp_like) {
  static const char text[] =
      "beam:\n"
      "  model: spatial\n"
      "  links: 30\n"
      "  segment_length: 5\n"
      "  rho: 0.3644\n"
      "  E: 1.96491e10\n"
      "  section: {shape: tube, diameter: 0.0635, wall: 0.00254}\n"
      "  shear: {kappa: 0.5, G: 7.6e9}\n"
      "  damping: .5\n"
      "  tip: {mass: 2, inertia: 0.25}\n"
      "base:\n"
      "  rotation: {type: eq26}\n"
      "  translation:\n"
      "    type: sine\n"
      "    direction: [0, 2, 0]\n"
      "    amplitude: 0.00127\n"
      "    frequency: 1.0\n"
      "  anchor: {direction: [0, 0, -3], d: 2.5E0}\n"
      "  attitude: [[0, -1, 0], [1, 0, 0], [0, 0, 1]]\n"
      "gravity: [+1, -2.5, 1e3]\n";
  char path[512];
  bd_spec s;
  write_case("wisp_case.yaml", text, path, sizeof path);
  read_ok(path, &s);
  ck_assert_str_eq(s.name, "wisp_case"); /* basename without .yaml */
  ck_assert_int_eq(s.kind, BD_BEAM_SPATIAL);
  ck_assert_int_eq(s.beam.links, 30);
  ck_close(s.beam.L, 5.0);
  ck_close(s.beam.EI, -1.0);
  ck_close(s.beam.E, 1.96491e10);
  ck_assert_int_eq(s.beam.section, BD_SECTION_TUBE);
  ck_close(s.beam.diameter, 0.0635);
  ck_close(s.beam.wall, 0.00254);
  ck_close(s.beam.kappa, 0.5);
  ck_close(s.beam.G, 7.6e9);
  ck_close(s.beam.area, 0.0); /* from the section */
  ck_close(s.beam.damping, 0.5);
  ck_close(s.beam.tip_mass, 2.0);
  for (int i = 0; i < 3; i++) ck_close(s.beam.tip_inertia[i], 0.25);
  ck_assert_int_eq(s.rot.kind, BD_ROT_EQ26);
  ck_close(s.rot.omega[2], 1.0);
  ck_close(s.rot.omega1, 0.0174533);
  ck_close(s.rot.t1, 600.0);
  ck_close(s.rot.bias[0], 0.001);
  ck_close(s.rot.bias[1], 0.0);
  ck_assert_int_eq(s.trans.kind, BD_TRANS_SINE);
  ck_close(s.trans.direction[1], 1.0);
  ck_close(s.trans.amplitude, 0.00127);
  ck_close(s.trans.frequency, 1.0);
  ck_close(s.trans.phase, 0.0);
  ck_close(s.anchor_dir[2], -1.0);
  ck_close(s.anchor_d, 2.5);
  ck_close(s.C_NB0[1], -1.0);
  ck_close(s.C_NB0[3], 1.0);
  ck_close(s.gravity[0], 1.0);
  ck_close(s.gravity[1], -2.5);
  ck_close(s.gravity[2], 1e3);
  bd_spec_free(&s);
}
END_TEST

START_TEST(test_table_and_spinup_defaults) {
  static const char table[] =
      "name: tab\n"
      "chain: {bodies: [{mass: 1, inertia: [1, 2, 3]}, {axes: [[1, 0, 0]], stiffness: [4]}]}\n"
      "base:\n"
      "  rotation:\n"
      "    type: table\n"
      "    times: [0, 10, 20]\n"
      "    omegas: [[0, 0, 0], [0, 0, 0.01], [0.5, 0, 0.01]]\n"
      "initial: {u: [1, 2]}\n";
  static const char spin[] =
      "beam: {links: 4, segment_length: 2, rho: 1, EI: 0}\n"
      "base: {rotation: {type: spinup, omega1: 0.2, t1: 5}, anchor: {d: 2}}\n";
  char path[512];
  bd_spec s;
  write_case("table.yaml", table, path, sizeof path);
  read_ok(path, &s);
  ck_assert_str_eq(s.name, "tab");
  ck_assert_int_eq(s.nbody, 2);
  ck_close(s.body[0].inertia[4], 2.0);
  ck_close(s.body[1].mass, 0.0);
  ck_assert_int_eq(s.body[1].ndof, 1);
  ck_close(s.body[1].axis[0][0], 1.0);
  ck_close(s.body[1].stiffness[0], 4.0);
  ck_assert_int_eq(s.rot.kind, BD_ROT_TABLE);
  ck_assert_int_eq(s.rot.ntab, 3);
  ck_close(s.rot.tab_t[2], 20.0);
  ck_close(s.rot.tab_w[5], 0.01);
  ck_close(s.rot.tab_w[6], 0.5);
  ck_assert_int_eq(s.nq0, 0);
  ck_assert_int_eq(s.nu0, 2);
  ck_close(s.u0[1], 2.0);
  bd_spec_free(&s);

  write_case("spin.yml", spin, path, sizeof path);
  read_ok(path, &s);
  ck_assert_str_eq(s.name, "spin");
  ck_assert_int_eq(s.kind, BD_BEAM_PLANAR);
  ck_close(s.beam.EI, 0.0); /* a tether */
  ck_assert_int_eq(s.rot.kind, BD_ROT_SPINUP);
  ck_close(s.rot.omega[2], 1.0);
  ck_close(s.rot.omega0, 0.0);
  ck_close(s.rot.t0, 0.0);
  ck_close(s.rot.omega1, 0.2);
  ck_close(s.rot.t1, 5.0);
  ck_close(s.anchor_d, 2.0); /* d = L is allowed */
  bd_spec_free(&s);
}
END_TEST

/* ------------------------------------------------ deployment and run --- */

#define BEAM5 "beam: {segment_length: 5, rho: 0.3644, EI: 1000}\n"

static void read_text(const char *text, bd_spec *s) {
  char path[512];
  write_case("dep.yaml", text, path, sizeof path);
  read_ok(path, s);
}

START_TEST(test_deploy_eq20_wisp) {
  static const char text[] =
      "beam:\n"
      "  model: spatial\n"
      "  segment_length: 5\n"
      "  rho: 0.3644\n"
      "  E: 1.96491e10\n"
      "  section: {shape: tube, diameter: 0.0635, wall: 0.00254}\n"
      "base:\n"
      "  rotation: {type: constant, omega: [0, 0, 0.0174533]}\n"
      "  anchor: {direction: [1, 0, 0]}\n"
      "deployment:\n"
      "  law: eq20\n"
      "  start_length: 5.0\n"
      "  final_length: 150.0\n"
      "  v_max: 0.26666\n"
      "  t_max: 750\n"
      "  clock_zero_length: 0\n"
      "run:\n"
      "  hold: 20\n"
      "  output_interval: 0.5\n"
      "  solver: bdf-pgmres\n"
      "  rtol: 1.0e-6\n"
      "  atol: 1e-9\n"
      "  max_step: 2\n"
      "  max_steps: 5000\n"
      "  probes: [50, 0]\n";
  bd_spec s;
  read_text(text, &s);
  ck_assert_int_eq(s.kind, BD_BEAM_SPATIAL);
  ck_assert_int_eq(s.deploy.law, BD_DEPLOY_EQ20);
  ck_assert_int_eq(s.deploy.retract, 0); /* eq20 default: extrude */
  ck_close(s.deploy.start_length, 5.0);
  ck_close(s.deploy.final_length, 150.0);
  ck_close(s.deploy.v_max, 0.26666);
  ck_close(s.deploy.t_max, 750.0);
  ck_assert_int_eq(s.deploy.has_clock_zero, 1);
  ck_close(s.deploy.clock_zero_length, 0.0);
  ck_assert_int_eq(s.deploy.ntab, 0);
  ck_assert_ptr_null(s.deploy.tab_t);
  /* the chain at the start: one link out, d = 0 */
  ck_assert_int_eq(s.beam.links, 1);
  ck_close(s.anchor_d, 0.0);
  ck_close(s.run.t_end, -1.0);
  ck_close(s.run.hold, 20.0);
  ck_close(s.run.output_interval, 0.5);
  ck_assert_int_eq(s.run.solver, BD_SOLVER_BDF_PGMRES);
  ck_close(s.run.rtol, 1e-6);
  ck_close(s.run.atol, 1e-9);
  ck_close(s.run.max_step, 2.0);
  ck_assert_int_eq(s.run.max_steps, 5000);
  ck_assert_int_eq(s.run.nprobe, 2);
  ck_close(s.run.probe[0], 50.0);
  ck_close(s.run.probe[1], 0.0);
  bd_spec_free(&s);
}
END_TEST

START_TEST(test_deploy_eq21_defaults) {
  /* eq21 retracts by default; no run section: every run default */
  static const char text[] = BEAM5
      "deployment: {law: eq21, start_length: 150, final_length: 5, v_max: 0.26666, t_max: 750}\n";
  bd_spec s;
  read_text(text, &s);
  ck_assert_int_eq(s.deploy.law, BD_DEPLOY_EQ21);
  ck_assert_int_eq(s.deploy.retract, 1);
  ck_assert_int_eq(s.deploy.has_clock_zero, 0);
  /* 150 = 29 L + L: retraction keeps d in (0, L] */
  ck_assert_int_eq(s.beam.links, 29);
  ck_close(s.anchor_d, 5.0);
  check_run_defaults(&s.run);
  bd_spec_free(&s);
}
END_TEST

START_TEST(test_deploy_mode_override) {
  static const char eq20r[] = BEAM5
      "deployment: {law: eq20, mode: retract, start_length: 100, final_length: 10, v_max: 0.2,\n"
      "             t_max: 600, clock_zero_length: 120}\n"
      "run: {t_end: 800}\n";
  static const char eq21e[] = BEAM5
      "deployment: {law: eq21, mode: extrude, start_length: 12, final_length: 60, v_max: 0.1,\n"
      "             t_max: 100}\n";
  bd_spec s;
  read_text(eq20r, &s);
  ck_assert_int_eq(s.deploy.law, BD_DEPLOY_EQ20);
  ck_assert_int_eq(s.deploy.retract, 1);
  ck_assert_int_eq(s.deploy.has_clock_zero, 1);
  ck_close(s.deploy.clock_zero_length, 120.0);
  ck_assert_int_eq(s.beam.links, 19); /* 100 = 19 L + L */
  ck_close(s.anchor_d, 5.0);
  ck_close(s.run.t_end, 800.0);
  ck_close(s.run.hold, 0.0);
  bd_spec_free(&s);
  read_text(eq21e, &s);
  ck_assert_int_eq(s.deploy.law, BD_DEPLOY_EQ21);
  ck_assert_int_eq(s.deploy.retract, 0);
  ck_assert_int_eq(s.beam.links, 2); /* 12 = 2 L + 2 */
  ck_close(s.anchor_d, 2.0);
  bd_spec_free(&s);
}
END_TEST

START_TEST(test_deploy_constant) {
  static const char text[] =
      "beam: {segment_length: 5, rho: 0.3644, EI: 1000}\n"
      "deployment:\n"
      "  law: constant\n"
      "  mode: retract\n"
      "  start_length: 12.5\n"
      "  final_length: 5\n"
      "  speed: 0.1\n"
      "initial: {q: [0.01, 0.02]}\n"; /* n = 2 at the start */
  bd_spec s;
  read_text(text, &s);
  ck_assert_int_eq(s.deploy.law, BD_DEPLOY_CONSTANT);
  ck_assert_int_eq(s.deploy.retract, 1);
  ck_close(s.deploy.speed, 0.1);
  ck_close(s.deploy.v_max, 0.0);
  ck_assert_int_eq(s.beam.links, 2);
  ck_close(s.anchor_d, 2.5);
  ck_assert_int_eq(s.nq0, 2);
  ck_close(s.q0[1], 0.02);
  bd_spec_free(&s);
}
END_TEST

START_TEST(test_deploy_table) {
  static const char text[] =
      "beam: {segment_length: 0.1, rho: 1, EI: 1}\n"
      "deployment:\n"
      "  law: table\n"
      "  mode: extrude\n"
      "  start_length: 0.3\n" /* 0.3 / 0.1 is not exactly 3 in binary: snapped */
      "  final_length: 2\n"
      "  times: [0, 100, 200]\n"
      "  speeds: [0, 0.2, 0.2]\n"
      "run: {t_end: 300, probes: [1.5]}\n";
  bd_spec s;
  read_text(text, &s);
  ck_assert_int_eq(s.deploy.law, BD_DEPLOY_TABLE);
  ck_assert_int_eq(s.deploy.retract, 0);
  ck_assert_int_eq(s.deploy.ntab, 3);
  ck_assert_ptr_nonnull(s.deploy.tab_t);
  ck_assert_ptr_nonnull(s.deploy.tab_v);
  ck_close(s.deploy.tab_t[0], 0.0);
  ck_close(s.deploy.tab_t[1], 100.0);
  ck_close(s.deploy.tab_t[2], 200.0);
  ck_close(s.deploy.tab_v[0], 0.0);
  ck_close(s.deploy.tab_v[1], 0.2);
  ck_close(s.deploy.tab_v[2], 0.2);
  ck_assert_int_eq(s.beam.links, 3);
  ck_close(s.anchor_d, 0.0);
  ck_close(s.run.t_end, 300.0);
  ck_assert_int_eq(s.run.nprobe, 1);
  ck_close(s.run.probe[0], 1.5);
  bd_spec_free(&s);
}
END_TEST

START_TEST(test_deploy_profile) {
  static const char text[] = BEAM5
      "deployment:\n"
      "  law: profile\n"
      "  times: [2, 10, 20, 30]\n"
      "  lengths: [40, 38, 30, 25]\n" /* a retraction: the last below the first */
      "  rates: [0, -0.4, -0.6, 0]\n"
      "  accels: [-0.05, 0, 0, 0.1]\n"
      "run: {probes: [40]}\n";
  static const char cubic[] = BEAM5
      "deployment: {law: profile, times: [0, 1], lengths: [12, 13.5], rates: [1.5, 1.5]}\n";
  bd_spec s;
  read_text(text, &s);
  ck_assert_int_eq(s.deploy.law, BD_DEPLOY_PROFILE);
  ck_assert_int_eq(s.deploy.retract, 1);
  ck_close(s.deploy.start_length, 40.0);
  ck_close(s.deploy.final_length, 25.0);
  ck_assert_int_eq(s.deploy.ntab, 4);
  ck_assert_ptr_nonnull(s.deploy.tab_ldd);
  ck_close(s.deploy.tab_t[0], 2.0);
  ck_close(s.deploy.tab_l[2], 30.0);
  ck_close(s.deploy.tab_ld[2], -0.6);
  ck_close(s.deploy.tab_ldd[3], 0.1);
  ck_assert_ptr_null(s.deploy.tab_v);
  ck_assert_int_eq(s.beam.links, 7); /* 40 = 8 L, retraction: 7 links and d = L */
  ck_close(s.anchor_d, 5.0);
  char err[ERRLEN];
  bd_model *m = bd_model_compile(&s, err, sizeof err);
  ck_assert_msg(m != NULL, "compile: %s", err);
  ck_assert(m->t_start == 2 && m->t_stop == 30 && m->l_stop == 25 && m->t_end == 30);
  bd_model_free(m);
  bd_spec_free(&s);
  read_text(cubic, &s);
  ck_assert_int_eq(s.deploy.retract, 0);
  ck_assert_ptr_null(s.deploy.tab_ldd);
  ck_assert_int_eq(s.beam.links, 2);
  ck_close(s.anchor_d, 2.0);
  bd_spec_free(&s);
}
END_TEST

START_TEST(test_run_without_deployment) {
  static const char chain[] =
      "chain: {bodies: [{mass: 1, r2: [-1, 0, 0]}]}\n"
      "run: {t_end: 10, solver: adams, max_steps: 1e3, output_interval: 0.01}\n";
  static const char beam[] =
      "beam: {links: 4, segment_length: 5, rho: 0.3644, EI: 1000}\n"
      "base: {anchor: {d: 1}}\n"
      "run: {solver: bdf-gmres, probes: [0, 10, 21]}\n"; /* no t_end: the reader allows it */
  bd_spec s;
  read_text(chain, &s);
  ck_assert_int_eq(s.kind, BD_CHAIN);
  ck_close(s.run.t_end, 10.0);
  ck_assert_int_eq(s.run.solver, BD_SOLVER_ADAMS);
  ck_assert_int_eq(s.run.max_steps, 1000);
  ck_close(s.run.output_interval, 0.01);
  ck_close(s.run.rtol, 1e-8);
  ck_assert_int_eq(s.deploy.law, BD_DEPLOY_NONE);
  bd_spec_free(&s);
  read_text(beam, &s);
  ck_assert_int_eq(s.beam.links, 4);
  ck_close(s.anchor_d, 1.0);
  ck_close(s.run.t_end, -1.0);
  ck_assert_int_eq(s.run.solver, BD_SOLVER_BDF_GMRES);
  ck_assert_int_eq(s.run.nprobe, 3);
  ck_close(s.run.probe[2], 21.0); /* l = 4 L + d */
  bd_spec_free(&s);
}
END_TEST

/* Generated bad cases: message fragments (the fixtures in tests/bad/ check the marks). */
typedef struct {
  const char *text, *prefix, *msg;
} bad_text;
static const bad_text bad_gen[] = {
    {BEAM5 "deployment: {law: eq21, start_length: 150, final_length: 5, v_max: 0.26666, t_max: 750,\n"
           "             clock_zero_length: 100}\n",
     ":3:33: deployment.clock_zero_length: ", "expected a number >= start_length (= 150) for mode retract, got '100'"},
    {BEAM5 "deployment: {law: eq20, mode: retract, start_length: 160, final_length: 5, v_max: 0.2,\n"
           "             t_max: 100, clock_zero_length: 180}\n",
     ":3:45: deployment.clock_zero_length: ", "less than 0.75 v_max t_max (= 15"},
    {BEAM5 "deployment: {law: eq21, start_length: 150, final_length: 3, v_max: 1, t_max: 1}\n",
     ":2:58: deployment.final_length: ", "expected a number >= beam.segment_length (= 5"},
    {BEAM5 "deployment: {law: eq21, mode: sideways, start_length: 150, final_length: 5, v_max: 1, t_max: 1}\n",
     ":2:31: deployment.mode: ", "expected extrude or retract, got 'sideways'"},
    {BEAM5 "deployment: {law: constant, mode: extrude, start_length: 5, final_length: 50, speed: 0}\n",
     ":2:86: deployment.speed: ", "expected a number > 0, got '0'"},
    {BEAM5 "deployment: {law: eq20, start_length: 5, final_length: 150, t_max: 750, v_max: -1}\n",
     ":2:80: deployment.v_max: ", "expected a number > 0, got '-1'"},
    {BEAM5 "deployment: {law: table, mode: extrude, start_length: 5, final_length: 50,\n"
           "             times: [-1, 10], speeds: [1, 1]}\n",
     ":3:22: deployment.times[0]: ", "expected a number >= 0, got '-1'"},
    {BEAM5 "deployment: {law: table, mode: extrude, start_length: 5, final_length: 50,\n"
           "             times: [0], speeds: [1]}\n",
     ":3:21: deployment.times: ", "expected a list of at least 2 times, got a list of 1 item"},
    {BEAM5 "deployment: {law: table, mode: extrude, start_length: 5, final_length: 50,\n"
           "             times: [0, 1], speeds: [0, 0]}\n",
     ":3:37: deployment.speeds: ", "expected at least one speed > 0, got all zero"},
    {BEAM5 "deployment: {law: table, mode: extrude, start_length: 5, final_length: 50, speed: 1,\n"
           "             times: [0, 1], speeds: [1, 1]}\n",
     ":2:76: deployment.speed: ", "does not apply to law table"},
    {BEAM5 "deployment: {law: profile, times: [0, 1], lengths: [10, 20], rates: [0, 1], final_length: 20}\n",
     ":2:77: deployment.final_length: ",
     "key 'deployment.final_length' does not apply to law profile (the mode, start and final length follow"},
    {BEAM5 "deployment: {law: profile, times: [0, 1], lengths: [10, 20], rates: [0, 1], mode: extrude}\n",
     ":2:77: deployment.mode: ", "does not apply to law profile"},
    {BEAM5 "deployment: {law: profile, times: [0, 1, 2], lengths: [10, 20, 10], rates: [0, 1, 0]}\n",
     ":2:64: deployment.lengths[2]: ", "expected a length other than lengths[0] (= 10"},
    {BEAM5 "deployment: {law: profile, times: [0, 1, 2], lengths: [10, 21, 20], rates: [0, 1, 0]}\n",
     ":2:60: deployment.lengths[1]: ",
     "expected a number from 10 to 20 (the lengths move monotonically from lengths[0] = 10 to lengths[2] = 20), "
     "got '21'"},
    {BEAM5 "deployment: {law: profile, times: [0, 1, 2], lengths: [10, 7, 4], rates: [0, -1, 0]}\n",
     ":2:63: deployment.lengths[2]: ", "expected a number >= beam.segment_length (= 5: at least one link out)"},
    {BEAM5 "deployment: {law: profile, times: [0, 1, 2], lengths: [10, 12, 14], rates: [0, 2, 2],\n"
           "             accels: [0, 0]}\n",
     ":3:22: deployment.accels: ", "expected a list of 3 numbers (one per time), got a list of 2 items"},
    {BEAM5 "deployment: {law: profile, times: [0, 1, 2], lengths: [10, 12, 14], rates: [0, 2, 2000]}\n",
     ":2:83: deployment.rates[2]: ", "expected a number from -1000 to 1000 m/s, got '2000'"},
    {BEAM5 "deployment: {law: profile, times: [0, 1, 2], lengths: [10, 12, 14], rates: [0, 2, 2],\n"
           "             accels: [0, 40, 0]}\n",
     ":2:80: deployment.rates[1]: ",
     "expected rates and accels that keep the interpolated length monotone: between times[0] = 0 s and "
     "times[1] = 1 s it moves back 0.000711 m (at t = 0.8125 s), got '2'"},
    {BEAM5 "deployment: {law: profile, times: [0, 1, 2], lengths: [10, 12, 14], rates: [0, 12, 2]}\n",
     ":2:80: deployment.rates[1]: ", "expected rates that keep the interpolated length monotone: between times[0]"},
    {BEAM5 "deployment: {law: profile, times: [0, 1], lengths: [10, 12]}\n", ":2:13: deployment.rates: ",
     "missing required key (required with law profile)"},
    {BEAM5 "deployment: {law: profile, times: [0, 1], lengths: [10, 12], rates: [1, 1], speeds: [1, 1]}\n",
     ":2:77: deployment.speeds: ", "key 'deployment.speeds' does not apply to law profile"},
    {BEAM5 "deployment: {start_length: 5, final_length: 50}\n", ":2:13: deployment.law: ",
     "missing required key"},
    {BEAM5 "deployment: {law: eq20, start_length: 5, v_max: 1, t_max: 1}\n", ":2:13: deployment.final_length: ",
     "missing required key"},
    {BEAM5 "deployment: {law: eq20, start_length: 5, final_length: 9, v_max: 1, t_max: 1, foo: 1}\n",
     ":2:79: deployment.foo: ",
     "unknown key 'foo' (expected one of: law, mode, start_length, final_length, v_max, t_max, "
     "clock_zero_length)"},
    {"beam: {segment_length: 5, rho: 1, EI: 1}\n", ":1:7: beam.links: ",
     "missing required key (required without a deployment)"},
    {"beam: {links: 2, segment_length: 5, rho: 1, EI: 1}\nrun: {t_end: 0}\n", ":2:14: run.t_end: ",
     "expected a number > 0, got '0'"},
    {"beam: {links: 2, segment_length: 5, rho: 1, EI: 1}\nrun: {rtol: 0}\n", ":2:13: run.rtol: ",
     "expected a number > 0"},
    {"beam: {links: 2, segment_length: 5, rho: 1, EI: 1}\nrun: {max_steps: 0}\n", ":2:18: run.max_steps: ",
     "expected an integer from 1 to"},
    {"beam: {links: 2, segment_length: 5, rho: 1, EI: 1}\nrun: {probes: [-1]}\n", ":2:16: run.probes[0]: ",
     "expected a number >= 0, got '-1'"},
    {"chain: {bodies: [{mass: 1}]}\nrun: {probes: [1]}\n", ":2:7: run.probes: ",
     "key 'run.probes' does not apply to a chain"},
    {"chain: {bodies: [{mass: 1}]}\nrun: {t_end: 5, hold: 1}\n", ":2:17: run.hold: ",
     "does not apply to a chain"},
    {"beam: {links: 2, segment_length: 5, rho: 1, EI: 1}\nrun: {max_step: -1}\n", ":2:17: run.max_step: ",
     "expected a number >= 0"},
    {"beam: {links: 2, segment_length: 5, rho: 1, EI: 1}\nrun: [1]\n", ":2:6: run: ",
     "expected a mapping, got a list of 1 item"},
    {BEAM5 "deployment: 1\n", ":2:13: deployment: ",
     "expected a mapping, got '1'"},
};

START_TEST(test_deploy_run_bad) {
  const bad_text *b = &bad_gen[_i];
  char path[512], err[ERRLEN], want[600];
  bd_spec s;
  write_case("bad.yaml", b->text, path, sizeof path);
  ck_assert_msg(bd_case_read(path, &s, err, sizeof err) == 2, "case %d accepted", _i);
  snprintf(want, sizeof want, "%s%s", path, b->prefix);
  ck_assert_msg(strncmp(err, want, strlen(want)) == 0, "case %d: got '%s', want prefix '%s'", _i, err, want);
  ck_assert_msg(strstr(err, b->msg) != NULL, "case %d: got '%s', want '%s' in it", _i, err, b->msg);
  ck_assert_ptr_null(s.deploy.tab_t);
  ck_assert_ptr_null(s.deploy.tab_v);
  ck_assert_ptr_null(s.deploy.tab_l);
  ck_assert_ptr_null(s.deploy.tab_ld);
  ck_assert_ptr_null(s.deploy.tab_ldd);
  bd_spec_free(&s);
}
END_TEST

/* Number syntax: accepted forms parse like strtod, the rest give an error
 * at the value (line 3, column 13 of the template). */
static const char *const num_ok[] = {"1", "-0", "0.0", "1e5", "1.96491e5", "2.5E-3", ".5", "+3", "7.",
                                     "0.0000000000000000000000000000000000000000000000000000001e52"};
static const char *const num_bad[] = {".inf", "inf", "nan", "0x10", "1_000", "1.0abc", "1e", "--1",
                                      "1:30", "~", "null", "'1'", "\"2\"", "[1]", "{a: 1}", "1e999",
                                      "1e-400", "0x1p3",
                                      /* 65 characters: longer than any number needs */
                                      "10000000000000000000000000000000000000000000000000000000000000000"};

START_TEST(test_number_ok) {
  char text[256], path[512], err[ERRLEN];
  bd_spec s;
  snprintf(text, sizeof text, "chain:\n  bodies:\n    - mass: %s\n", num_ok[_i]);
  write_case("num.yaml", text, path, sizeof path);
  ck_assert_msg(bd_case_read(path, &s, err, sizeof err) == 0, "%s: %s", num_ok[_i], err);
  ck_close(s.body[0].mass, strtod(num_ok[_i], NULL));
  bd_spec_free(&s);
}
END_TEST

START_TEST(test_number_bad) {
  char text[256], path[512], err[ERRLEN], want[600];
  bd_spec s;
  snprintf(text, sizeof text, "chain:\n  bodies:\n    - mass: %s\n", num_bad[_i]);
  write_case("num.yaml", text, path, sizeof path);
  ck_assert_msg(bd_case_read(path, &s, err, sizeof err) == 2, "%s accepted", num_bad[_i]);
  snprintf(want, sizeof want, "%s:3:13: chain.bodies[0].mass: expected a number >= 0, got ", path);
  ck_assert_msg(strncmp(err, want, strlen(want)) == 0, "%s: got '%s'", num_bad[_i], err);
  bd_spec_free(&s);
}
END_TEST

START_TEST(test_find) {
  yaml_document_t doc;
  char err[ERRLEN];
  ck_assert_int_eq(bd_case_load("cases/chain_random.yaml", &doc, err, sizeof err), 0);
  yaml_node_t *n = bd_case_find(&doc, "chain.bodies[1].mass");
  ck_assert_ptr_nonnull(n);
  ck_assert_int_eq(n->type, YAML_SCALAR_NODE);
  ck_assert_str_eq((const char *)n->data.scalar.value, "1.3");
  n = bd_case_find(&doc, "base.rotation.type");
  ck_assert_ptr_nonnull(n);
  ck_assert_str_eq((const char *)n->data.scalar.value, "spinup");
  n = bd_case_find(&doc, "initial.q[3]");
  ck_assert_ptr_nonnull(n);
  ck_assert_str_eq((const char *)n->data.scalar.value, "0.05");
  n = bd_case_find(&doc, "chain.bodies[1].axes[1][1]");
  ck_assert_ptr_nonnull(n);
  ck_assert_str_eq((const char *)n->data.scalar.value, "1");
  ck_assert_ptr_nonnull(bd_case_find(&doc, "chain.bodies"));
  ck_assert_ptr_null(bd_case_find(&doc, "chain.bodies[3]"));
  ck_assert_ptr_null(bd_case_find(&doc, "chain.bodies[x]"));
  ck_assert_ptr_null(bd_case_find(&doc, "chain..bodies"));
  ck_assert_ptr_null(bd_case_find(&doc, "chain.bodies."));
  ck_assert_ptr_null(bd_case_find(&doc, "chain.bodies[0]mass"));
  ck_assert_ptr_null(bd_case_find(&doc, "nope"));
  ck_assert_ptr_null(bd_case_find(&doc, "gravity.x"));
  yaml_document_delete(&doc);
}
END_TEST

/* ------------------------------------------------ --set overrides --- */

static Suite *caseio_suite(void) {
  Suite *su = suite_create("caseio");
  TCase *tc = tcase_create("bad");
  tcase_add_loop_test(tc, test_bad_fixture, 0, NBAD);
  tcase_add_test(tc, test_small_err_buffer);
  tcase_add_loop_test(tc, test_number_bad, 0, (int)(sizeof num_bad / sizeof num_bad[0]));
  tcase_add_loop_test(tc, test_deploy_run_bad, 0, (int)(sizeof bad_gen / sizeof bad_gen[0]));
  suite_add_tcase(su, tc);
  tc = tcase_create("good");
  tcase_add_test(tc, test_pendulum_spin);
  tcase_add_test(tc, test_chain_random);
  tcase_add_test(tc, test_beam_static);
  tcase_add_test(tc, test_wisp_like);
  tcase_add_test(tc, test_table_and_spinup_defaults);
  tcase_add_loop_test(tc, test_number_ok, 0, (int)(sizeof num_ok / sizeof num_ok[0]));
  tcase_add_test(tc, test_find);
  tcase_add_test(tc, test_deploy_eq20_wisp);
  tcase_add_test(tc, test_deploy_eq21_defaults);
  tcase_add_test(tc, test_deploy_mode_override);
  tcase_add_test(tc, test_deploy_constant);
  tcase_add_test(tc, test_deploy_table);
  tcase_add_test(tc, test_deploy_profile);
  tcase_add_test(tc, test_run_without_deployment);
  suite_add_tcase(su, tc);
  return su;
}

int main(void) {
  scratch_open("caseio");
  SRunner *sr = srunner_create(caseio_suite());
  srunner_run_all(sr, CK_NORMAL);
  int nf = srunner_ntests_failed(sr);
  srunner_free(sr);
  scratch_close();
  return nf == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
