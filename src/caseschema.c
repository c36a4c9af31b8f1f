/* caseschema.c: what a case file may say (docs/case-format.md): one table
 * of keys per mapping, and the walker that holds a mapping to its table.
 *
 * An entry names a key, its handler (the value's type: bd_h_num, bd_h_vec3,
 * ... of casevalue.c, or a section's own of casebuild.c / casedeploy.c),
 * where the value goes (the offset into the struct the table describes), the
 * sign rule and range of a number, and in which variants of the mapping the
 * key applies or is required.  Adding a key: one entry here, a default in
 * bd_spec_init() or the parent handler, and a row in docs/case-format.md; a
 * key whose value is a plain number, integer, vector, direction, rotation,
 * inertia or a name from a list needs no new code.
 *
 * Table order is reading order: a handler may use the keys before it (the
 * comments at the entries say which).  The walker that applies a table is
 * at the end. */
#include "caseio.h"

#include <stdio.h>
#include <string.h>

/* ----------------------------------------------- names that are values --- */

const char *const bd_mode_names[2] = {"extrude", "retract"};
static const char *const shape_names[] = {"tube", "solid"};
static const char *const rot_names[RT_COUNT] = {"none", "constant", "spinup", "eq26", "table"};
static const char *const trans_names[] = {"none", "sine"};
static const char *const law_names[DL_COUNT] = {"eq20", "eq21", "constant", "table", "feedback", "profile"};
static const char *const ctl_names[] = {"rate", "tension"};
static const char *const run_vnames[] = {"a chain", "a case without a deployment", "a deployment"};
static const char *const mass_model_names[] = {"lumped", "distributed"};
static const char *const root_segment_names[] = {"smooth", "paper"};

/* Names that stand for a spec enum: the list and its meaning side by side. */
static const char *const model_names[] = {"planar", "spatial"};
static int h_model(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  int k;
  UNUSED(b), UNUSED(f);
  if (bd_get_enum(c, v, p, model_names, NF(model_names), &k)) return 2;
  c->s->kind = k == 0 ? BD_BEAM_PLANAR : BD_BEAM_SPATIAL;
  return 0;
}

static const char *const solver_names[] = {"auto",        "bdf-dense", "bdf-gmres",     "bdf-pgmres",
                                           "bdf2-pgmres", "adams",     "esdirk3-pgmres"};
static const bd_solver_kind solver_kinds[] = {BD_SOLVER_AUTO,        BD_SOLVER_BDF_DENSE, BD_SOLVER_BDF_GMRES,
                                              BD_SOLVER_BDF_PGMRES,  BD_SOLVER_BDF2_PGMRES, BD_SOLVER_ADAMS,
                                              BD_SOLVER_ESDIRK3_PGMRES};
static int h_solver(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  int k;
  UNUSED(f);
  if (bd_get_enum(c, v, p, solver_names, NF(solver_names), &k)) return 2;
  ((bd_run_spec *)b)->solver = solver_kinds[k];
  return 0;
}

static const char *const ref_names[] = {"tip_y", "tip_z", "tip_deflection", "root_moment"};
static int h_ref_quantity(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  int k;
  if (bd_get_enum(c, v, p, ref_names, NF(ref_names), &k)) return 2;
  *(bd_ref_quantity *)AT(b, f) = (bd_ref_quantity)k;
  return 0;
}

/* ------------------------------------------------------------ the tables --- */
/* An entry's key, handler and member: */
#define BODY(k, h, m) .key = (k), .fn = (h), .off = offsetof(bd_body_spec, m)
#define REF(k, h, m) .key = (k), .fn = (h), .off = offsetof(bd_reference, m)
#define BEAM(k, h, m) .key = (k), .fn = (h), .off = offsetof(bd_beam_spec, m)
#define ROT(k, h, m) .key = (k), .fn = (h), .off = offsetof(bd_rot_spec, m)
#define TRANS(k, h, m) .key = (k), .fn = (h), .off = offsetof(bd_trans_spec, m)
#define SPEC(k, h, m) .key = (k), .fn = (h), .off = offsetof(bd_spec, m)
#define DEPLOY(k, h, m) .key = (k), .fn = (h), .off = offsetof(bd_deploy_spec, m)
#define RUN(k, h, m) .key = (k), .fn = (h), .off = offsetof(bd_run_spec, m)
#define CTL(k, h, m) .key = (k), .fn = (h), .off = offsetof(bd_control_spec, m)

/* chain.bodies[i] */
static const fld body_keys[] = {
    {BODY("mass", bd_h_num, mass), .cons = CN_NONNEG, RANGE(1e-9, 1e9, "kg")},
    {BODY("inertia", bd_h_inertia, inertia), RANGE(0, 1e12, "kg m^2")},
    {BODY("r1", bd_h_vec3, r1), RANGE(0, 1e4, "m")},
    {BODY("r2", bd_h_vec3, r2), RANGE(0, 1e4, "m")},
    {BODY("C0", bd_h_rot3, C0)},
    {BODY("axis", bd_h_axis, axis)},
    {BODY("axes", bd_h_axes, axis)},
    {BODY("stiffness", bd_h_peraxis, stiffness), .cons = CN_NONNEG, RANGE(0, 1e12, "N m/rad")},
    {BODY("damping", bd_h_peraxis, damping), .cons = CN_NONNEG, RANGE(0, 1e12, "N m s/rad")},
    {BODY("rest", bd_h_peraxis, rest), RANGE(0, 1e3, "rad")},
    {BODY("force", bd_h_vec3, force), RANGE(0, 1e9, "N")},
    {BODY("torque", bd_h_vec3, torque), RANGE(0, 1e9, "N m")},
};
const keytab bd_body_tab = {KEYS(body_keys)};

static const fld chain_keys[] = {
    {.key = "bodies", .fn = bd_h_bodies, .req = ALWAYS},
};
static const keytab chain_tab = {KEYS(chain_keys)};

/* reference[i] */
static const fld ref_keys[] = {
    {REF("quantity", h_ref_quantity, quantity)},
    {REF("at_length", bd_h_num, at), .cons = CN_POS},
    {REF("at_time", bd_h_num, at), .cons = CN_NONNEG},
    {REF("value", bd_h_num, value)},
    {REF("band", bd_h_num, band), .cons = CN_POS},
    {REF("source", bd_h_ref_source, source)},
};
const keytab bd_ref_tab = {KEYS(ref_keys)};

/* beam */
static const fld section_keys[] = {
    {.key = "shape", .req = ALWAYS},
    {BEAM("diameter", bd_h_num, diameter), .cons = CN_POS, .req = ALWAYS, RANGE(1e-6, 10, "m")},
    {BEAM("wall", bd_h_num, wall), .cons = CN_POS, .applies = V(SH_TUBE), .req = V(SH_TUBE),
     RANGE(1e-7, 5, "m")},
};
const keytab bd_section_tab = {KEYS(section_keys), VARIANTS("shape", shape_names), .required = 1};

static const fld shear_keys[] = {
    {BEAM("kappa", bd_h_num, kappa), .cons = CN_POS, .req = ALWAYS, RANGE(1e-3, 2, "")},
    {BEAM("G", bd_h_num, G), .cons = CN_POS, .req = ALWAYS, RANGE(1, 1e13, "Pa")},
    {BEAM("area", bd_h_num, area), .cons = CN_POS, RANGE(1e-12, 100, "m^2")},
};
const keytab bd_shear_tab = {KEYS(shear_keys)};

static const fld tip_keys[] = {
    {BEAM("mass", bd_h_num, tip_mass), .cons = CN_NONNEG, RANGE(1e-9, 1e9, "kg")},
    {BEAM("inertia", bd_h_diag3, tip_inertia), .cons = CN_NONNEG, RANGE(0, 1e12, "kg m^2")},
    {BEAM("force", bd_h_vec3, tip_force), RANGE(0, 1e9, "N")},
};
static const keytab tip_tab = {KEYS(tip_keys)};

static const fld beam_keys[] = {
    {.key = "model", .fn = h_model},
    {BEAM("links", bd_h_int, links), .lo = 1, .hi = MAXLINKS}, /* required without a deployment: bd_h_beam */
    {BEAM("segment_length", bd_h_num, L), .cons = CN_POS, .req = ALWAYS, RANGE(1e-4, 1e3, "m")},
    {BEAM("rho", bd_h_num, rho), .cons = CN_POS, .req = ALWAYS, RANGE(1e-9, 1e5, "kg/m")},
    {BEAM("EI", bd_h_num, EI), .cons = CN_NONNEG, RANGE(1e-12, 1e14, "N m^2")},
    {BEAM("E", bd_h_num, E), .cons = CN_POS, RANGE(1, 1e13, "Pa")},
    {.key = "section", .fn = bd_h_section}, /* before shear: it needs to know */
    {.key = "shear", .fn = bd_h_shear},
    {BEAM("damping", bd_h_num, damping), .cons = CN_NONNEG, RANGE(0, 1e12, "N m s/rad")},
    {BEAM("rayleigh_beta", bd_h_num, beta), .cons = CN_NONNEG, RANGE(0, 1e3, "s")},
    {BEAM("modes", bd_h_int, modes), .lo = 1, .hi = BD_MAXMODES},
    {.key = "tip", .fn = bd_h_map, .sub = &tip_tab},
    {BEAM("mass_model", bd_h_enum, mass_distributed), ENUM(mass_model_names)},
    {BEAM("root_segment", bd_h_enum, root_paper), ENUM(root_segment_names)},
    /* a boom of beams: (casebeams.c reads these; its deployment: mapping too) */
    {.key = "name", .applies = V(BV_BOOM), .req = V(BV_BOOM)},
    {.key = "exit", .applies = V(BV_BOOM)},
    {.key = "direction", .applies = V(BV_BOOM)},
    {.key = "normal", .applies = V(BV_BOOM)},
    {.key = "deployment", .applies = V(BV_BOOM)},
};
/* its variants: the single beam, or a boom of beams: (bd_h_beam picks one) */
static const char *const beam_vnames[] = {"a single beam (it is a key of a boom of beams:)", "a boom of beams:"};
const keytab bd_beam_tab = {KEYS(beam_keys), VARIANTS(NULL, beam_vnames)};

/* base */
static const fld rot_keys[] = {
    {.key = "type"},
    {ROT("omega", bd_h_vec3, omega), .applies = V(RT_CONSTANT), .req = V(RT_CONSTANT), RANGE(0, 1e3, "rad/s")},
    {ROT("axis", bd_h_dir3, omega), .applies = V(RT_SPINUP) | V(RT_EQ26)},
    {ROT("omega0", bd_h_num, omega0), .applies = V(RT_SPINUP), RANGE(0, 1e3, "rad/s")},
    {ROT("omega1", bd_h_num, omega1), .applies = V(RT_SPINUP) | V(RT_EQ26), .req = V(RT_SPINUP),
     RANGE(0, 1e3, "rad/s")},
    {ROT("t0", bd_h_num, t0), .applies = V(RT_SPINUP), RANGE(0, 1e9, "s")},
    {ROT("t1", bd_h_num, t1), .applies = V(RT_SPINUP) | V(RT_EQ26), .req = V(RT_SPINUP), RANGE(0, 1e9, "s")},
    {ROT("bias", bd_h_vec3, bias), .applies = V(RT_EQ26), RANGE(0, 1e3, "rad/s")},
    {ROT("times", bd_h_times, tab_t), .applies = V(RT_TABLE), .req = V(RT_TABLE), RANGE(0, 1e9, "s")},
    {ROT("omegas", bd_h_omegas, tab_w), .applies = V(RT_TABLE), .req = V(RT_TABLE),
     RANGE(0, 1e3, "rad/s")}, /* after times */
};
const keytab bd_rot_tab = {KEYS(rot_keys), VARIANTS("type", rot_names)};

static const fld trans_keys[] = {
    {.key = "type"},
    {TRANS("direction", bd_h_dir3, direction), .applies = V(TT_SINE), .req = V(TT_SINE)},
    {TRANS("amplitude", bd_h_num, amplitude), .cons = CN_NONNEG, .applies = V(TT_SINE), .req = V(TT_SINE),
     RANGE(0, 1e3, "m")},
    {TRANS("frequency", bd_h_num, frequency), .cons = CN_POS, .applies = V(TT_SINE), .req = V(TT_SINE),
     RANGE(1e-9, 1e4, "Hz")},
    {TRANS("phase", bd_h_num, phase), .applies = V(TT_SINE), RANGE(0, 1e3, "rad")},
};
const keytab bd_trans_tab = {KEYS(trans_keys), VARIANTS("type", trans_names)};

static const fld anchor_keys[] = {
    {SPEC("direction", bd_h_dir3, anchor_dir)},
    {SPEC("d", bd_h_num, anchor_d), .cons = CN_NONNEG, RANGE(0, 1e3, "m")},
};
const keytab bd_anchor_tab = {KEYS(anchor_keys)};

/* a free base (base.dynamics: free): its loads are a vector or a table */
static const fld fbtable_keys[] = {
    {.key = "times", .req = ALWAYS},
    {.key = "values", .req = ALWAYS},
};
const keytab bd_fbtable_tab = {KEYS(fbtable_keys)};

static const fld fbinit_keys[] = {
    {SPEC("omega", bd_h_vec3, free_base.omega0), RANGE(0, 1e3, "rad/s")},
    {SPEC("velocity", bd_h_vec3, free_base.v0), RANGE(0, 1e4, "m/s")},
    {SPEC("position", bd_h_vec3, free_base.r0), RANGE(0, 1e7, "m")},
    {SPEC("state", bd_h_fb_state, free_base), RANGE(0, 1e7, "")},
};
const keytab bd_fbinit_tab = {KEYS(fbinit_keys)};

static const char *const dynamics_names[] = {"prescribed", "free"};
static const fld base_keys[] = {
    {SPEC("dynamics", bd_h_enum, free_base.on), ENUM(dynamics_names)}, /* first: bd_h_base checks the others by it */
    {.key = "rotation", .fn = bd_h_rotation},
    {.key = "translation", .fn = bd_h_translation},
    {.key = "anchor", .fn = bd_h_anchor},
    {SPEC("attitude", bd_h_rot3, C_NB0)},
    {SPEC("mass", bd_h_num, free_base.mass), .cons = CN_POS, RANGE(1e-9, 1e12, "kg")},
    {SPEC("inertia", bd_h_inertia, free_base.inertia), RANGE(0, 1e15, "kg m^2")},
    {SPEC("com", bd_h_vec3, free_base.com), RANGE(0, 1e4, "m")},
    {SPEC("force", bd_h_fb_force, free_base), RANGE(0, 1e9, "N")},
    {SPEC("torque", bd_h_fb_torque, free_base), RANGE(0, 1e9, "N m")},
    {.key = "initial", .fn = bd_h_fb_initial},
};
const keytab bd_base_tab = {KEYS(base_keys)};

/* deployment */
#define DL_EQ (V(DL_EQ20) | V(DL_EQ21))
#define DL_GIVEN (DL_EQ | V(DL_CONSTANT) | V(DL_TABLE)) /* start, final and mode given, not from samples */
static const fld deploy_keys[] = {
    {.key = "law"}, /* required: bd_pick_variant */
    {DEPLOY("mode", bd_h_enum, retract), ENUM(bd_mode_names), .applies = DL_GIVEN,
     .req = V(DL_CONSTANT) | V(DL_TABLE)},
    {DEPLOY("start_length", bd_h_num, start_length), .cons = CN_POS, .applies = DL_GIVEN | V(DL_FEEDBACK),
     .req = DL_GIVEN | V(DL_FEEDBACK), RANGE(1e-4, 1e6, "m")},
    {DEPLOY("final_length", bd_h_num, final_length), .cons = CN_POS, .applies = DL_GIVEN, .req = DL_GIVEN,
     RANGE(1e-4, 1e6, "m")},
    {DEPLOY("v_max", bd_h_num, v_max), .cons = CN_POS, .applies = DL_EQ, .req = DL_EQ, RANGE(1e-9, 1e3, "m/s")},
    {DEPLOY("t_max", bd_h_num, t_max), .cons = CN_POS, .applies = DL_EQ, .req = DL_EQ, RANGE(1e-6, 1e9, "s")},
    {DEPLOY("clock_zero_length", bd_h_clock_zero, clock_zero_length), .cons = CN_NONNEG, .applies = DL_EQ,
     RANGE(0, 1e6, "m")},
    {DEPLOY("speed", bd_h_num, speed), .cons = CN_POS, .applies = V(DL_CONSTANT), .req = V(DL_CONSTANT),
     RANGE(1e-9, 1e3, "m/s")},
    {DEPLOY("times", bd_h_dtimes, tab_t), .applies = V(DL_TABLE) | V(DL_PROFILE),
     .req = V(DL_TABLE) | V(DL_PROFILE), RANGE(0, 1e9, "s")},
    {DEPLOY("speeds", bd_h_speeds, tab_v), .cons = CN_NONNEG, .applies = V(DL_TABLE),
     .req = V(DL_TABLE), RANGE(0, 1e3, "m/s")}, /* after times */
    {DEPLOY("start_rate", bd_h_num, start_rate), .applies = V(DL_FEEDBACK), RANGE(0, 1e3, "m/s")},
    {DEPLOY("min_length", bd_h_num, min_length), .cons = CN_POS, .applies = V(DL_FEEDBACK),
     RANGE(1e-4, 1e6, "m")},
    {DEPLOY("max_length", bd_h_num, max_length), .cons = CN_POS, .applies = V(DL_FEEDBACK),
     RANGE(1e-4, 1e6, "m")},
    {DEPLOY("lengths", bd_h_lengths, tab_l), .cons = CN_POS, .applies = V(DL_PROFILE),
     .req = V(DL_PROFILE), RANGE(1e-4, 1e6, "m")}, /* after times */
    {DEPLOY("rates", bd_h_rates, tab_ld), .applies = V(DL_PROFILE), .req = V(DL_PROFILE),
     RANGE(0, 1e3, "m/s")}, /* after lengths */
    {DEPLOY("accels", bd_h_accels, tab_ldd), .applies = V(DL_PROFILE), RANGE(0, 1e4, "m/s^2")},
};
const keytab bd_deploy_tab = {KEYS(deploy_keys), VARIANTS("law", law_names), .required = 1};

/* run */
static const fld run_keys[] = {
    {RUN("t_end", bd_h_num, t_end), .cons = CN_POS, RANGE(1e-9, 1e9, "s")},
    {RUN("hold", bd_h_num, hold), .cons = CN_NONNEG, .applies = V(RV_DEPLOY), RANGE(0, 1e9, "s")},
    {RUN("output_interval", bd_h_num, output_interval), .cons = CN_POS, RANGE(1e-9, 1e9, "s")},
    {RUN("solver", h_solver, solver)},
    {RUN("rtol", bd_h_num, rtol), .cons = CN_POS, RANGE(1e-15, 1e-2, "")},
    {RUN("atol", bd_h_num, atol), .cons = CN_POS, RANGE(1e-20, 1e-2, "")},
    {RUN("max_step", bd_h_num, max_step), .cons = CN_NONNEG, RANGE(1e-12, 1e9, "s")},
    {RUN("max_steps", bd_h_max_steps, max_steps)},
    {RUN("probes", bd_h_probes, probe), .applies = V(RV_BEAM) | V(RV_DEPLOY), RANGE(0, 1e6, "m")},
    {RUN("vtk_interval", bd_h_num, vtk_interval), .cons = CN_NONNEG, .applies = V(RV_BEAM) | V(RV_DEPLOY),
     RANGE(1e-6, 1e9, "s")},
    /* how many natural frequencies per row of frequencies.csv */
    {RUN("frequencies", bd_h_int, frequencies), .lo = 1, .hi = 64, .applies = V(RV_BEAM) | V(RV_DEPLOY)},
    {RUN("t_start", bd_h_num, t_start), .cons = CN_NONNEG, RANGE(0, 1e9, "s")},
    {RUN("checkpoint_interval", bd_h_num, checkpoint_interval), .cons = CN_NONNEG, RANGE(0, 1e7, "s")},
    /* how many evenly spaced snapshots of the beam go to shapes.csv */
    {RUN("snapshots", bd_h_int, snapshots), .lo = 0, .hi = 10000, .applies = V(RV_BEAM) | V(RV_DEPLOY)},
};
/* its variants are what the case is (bd_h_run picks one) */
const keytab bd_run_tab = {KEYS(run_keys), VARIANTS(NULL, run_vnames)};

/* control (docs/theory.md 12): deployment (the l'' law of deployment.law
 * feedback, 12.2), thruster (a PD law on the tip, 12.3), or plugin (a user
 * function returning both, 12.4). */
static const fld ctl_dep_keys[] = {
    {.key = "type"}, /* required: bd_pick_variant */
    {CTL("target_length", bd_h_num, target_length), .cons = CN_POS, .req = ALWAYS, RANGE(1e-4, 1e6, "m")},
    {CTL("length_gain", bd_h_num, length_gain), .cons = CN_NONNEG, .req = ALWAYS, RANGE(0, 1e9, "")},
    {CTL("rate_gain", bd_h_num, rate_gain), .cons = CN_NONNEG, .req = ALWAYS, RANGE(0, 1e9, "")},
    {CTL("rate_limit", bd_h_num, rate_limit), .cons = CN_POS, .req = V(CT_RATE), RANGE(1e-9, 1e3, "m/s")},
    {CTL("accel_limit", bd_h_num, accel_limit), .cons = CN_POS, RANGE(1e-9, 1e4, "m/s^2")},
    {CTL("limit_gain", bd_h_num, limit_gain), .cons = CN_POS, .applies = V(CT_TENSION), RANGE(1e-6, 1e6, "1/s")},
};
const keytab bd_ctl_dep_tab = {KEYS(ctl_dep_keys), VARIANTS("type", ctl_names), .required = 1};

static const fld ctl_thr_keys[] = {
    {CTL("kp", bd_h_num, kp), .cons = CN_NONNEG, .req = ALWAYS, RANGE(0, 1e9, "N/m")},
    {CTL("kd", bd_h_num, kd), .cons = CN_NONNEG, .req = ALWAYS, RANGE(0, 1e9, "N s/m")},
    {CTL("max_force", bd_h_num, max_force), .cons = CN_POS, RANGE(1e-9, 1e9, "N")},
};
const keytab bd_ctl_thr_tab = {KEYS(ctl_thr_keys)};

static const fld ctl_plugin_keys[] = {
    {.key = "path", .fn = bd_h_plugin_path, .req = ALWAYS},
    {.key = "symbol", .fn = bd_h_plugin_symbol, .req = ALWAYS},
    {.key = "params", .fn = bd_h_plugin_params, RANGE(0, 1e12, "")},
};
const keytab bd_ctl_plugin_tab = {KEYS(ctl_plugin_keys)};

static const fld control_keys[] = {
    {.key = "deployment", .fn = bd_h_ctl_deployment},
    {.key = "thruster", .fn = bd_h_ctl_thruster},
    {.key = "plugin", .fn = bd_h_ctl_plugin},
};
const keytab bd_control_tab = {KEYS(control_keys)};

/* initial */
static const fld initial_keys[] = {
    {.key = "q", .fn = bd_h_q, RANGE(0, 1e3, "rad")},
    {.key = "u", .fn = bd_h_u, RANGE(0, 1e4, "rad/s")},
    {.key = "state_file", .fn = bd_h_state_file}, /* after q, u: either they or it */
};
static const keytab initial_tab = {KEYS(initial_keys)};

/* the case */
static const fld top_keys[] = {
    {SPEC("name", bd_h_name, name)},
    {.key = "chain", .fn = bd_h_map, .sub = &chain_tab},
    {SPEC("beam", bd_h_beam, beam)},
    {.key = "beams"}, /* several booms on one base: casebeams.c reads the case */
    {.key = "base", .fn = bd_h_base},
    {SPEC("gravity", bd_h_vec3, gravity), RANGE(0, 1e4, "m/s^2")},
    {SPEC("deployment", bd_h_deployment, deploy)}, /* after beam: needs L */
    {SPEC("control", bd_h_control, control)},      /* after deployment: its law */
    {SPEC("run", bd_h_run, run)},                  /* after deployment: probes need the length */
    {.key = "initial", .fn = bd_h_map, .sub = &initial_tab}, /* last: needs the DOF */
    {.key = "reference", .fn = bd_h_reference},
};
const keytab bd_top_tab = {KEYS(top_keys)};

/* ------------------------------------------------------------ the walker --- */
/* A mapping against its table, in two phases (caseio.h): bd_map_collect the
 * keys, bd_map_apply the values; between them a section's handler checks what
 * involves more than one key. */

static int applies(const fld *f, unsigned variant) { return f->applies == 0 || (f->applies & variant); }

int bd_map_collect(cx *c, yaml_node_t *map, const char *path, const keytab *t, unsigned variant,
                   const char *vname, seen *sn) {
  char g[96], p[PATHMAX], kt[64];
  const fld *tab = t->f;
  const int nf = t->n;
  memset(sn, 0, sizeof *sn);
  if (!is_map(map)) return fail(c, map, path, "expected a mapping, got %s", bd_got(map, g, sizeof g));
  for (yaml_node_pair_t *pr = map->data.mapping.pairs.start; pr < map->data.mapping.pairs.top; pr++) {
    yaml_node_t *k = nodeid(c, pr->key), *v = nodeid(c, pr->value);
    if (!is_scalar(k)) return fail(c, k, path, "expected a string key, got %s", bd_got(k, g, sizeof g));
    int i;
    for (i = 0; i < nf; i++)
      if (key_is(k, tab[i].key, strlen(tab[i].key))) break;
    bd_scalar_text(k, kt, sizeof kt);
    bd_path_key(p, path, kt);
    if (i == nf) {
      char list[512] = "";
      for (int j = 0; j < nf; j++)
        if (applies(&tab[j], variant)) {
          size_t l = strlen(list);
          snprintf(list + l, sizeof list - l, "%s%s", l ? ", " : "", tab[j].key);
        }
      return fail(c, k, p, "unknown key '%s' (expected one of: %s)", kt, list);
    }
    if (sn->key[i]) {
      char w[SETSHOW + 16];
      return fail(c, k, p, "duplicate key '%s' (first given at %s)", kt,
                  bd_node_where(c, sn->key[i], w, sizeof w));
    }
    if (!applies(&tab[i], variant))
      return fail(c, k, p, "key '%s' does not apply to %s", p, vname ? vname : "this case");
    sn->key[i] = k;
    sn->val[i] = v;
  }
  for (int i = 0; i < nf; i++)
    if ((tab[i].req & variant) && !sn->val[i]) {
      bd_path_key(p, path, tab[i].key);
      if (vname && tab[i].req != ALWAYS)
        return fail(c, map, p, "missing required key (required with %s)", vname);
      return fail(c, map, p, "missing required key");
    }
  return 0;
}

int bd_map_apply(cx *c, const char *path, const keytab *t, void *base, const seen *sn) {
  char p[PATHMAX];
  for (int i = 0; i < t->n; i++)
    if (sn->val[i] && t->f[i].fn) {
      bd_path_key(p, path, t->f[i].key);
      if (t->f[i].fn(c, sn->val[i], p, base, &t->f[i])) return 2;
    }
  return 0;
}

int bd_walk_map(cx *c, yaml_node_t *map, const char *path, const keytab *t, unsigned variant,
                const char *vname, void *base, seen *sn) {
  if (bd_map_collect(c, map, path, t, variant, vname, sn)) return 2;
  return bd_map_apply(c, path, t, base, sn);
}

yaml_node_t *bd_seen_val(const seen *sn, const keytab *t, const char *key) {
  for (int i = 0; i < t->n; i++)
    if (!strcmp(t->f[i].key, key)) return sn->val[i];
  return NULL;
}

yaml_node_t *bd_seen_key(const seen *sn, const keytab *t, const char *key) {
  for (int i = 0; i < t->n; i++)
    if (!strcmp(t->f[i].key, key)) return sn->key[i];
  return NULL;
}

int bd_pick_variant(cx *c, yaml_node_t *map, const char *path, const keytab *t, int *idx, char *vname,
                    size_t vlen) {
  char g[96], p[PATHMAX];
  if (!is_map(map)) return fail(c, map, path, "expected a mapping, got %s", bd_got(map, g, sizeof g));
  bd_path_key(p, path, t->selector);
  yaml_node_t *v = map_lookup(c, map, t->selector);
  if (!v && t->required) return fail(c, map, p, "missing required key");
  *idx = 0;
  if (v && bd_get_enum(c, v, p, t->variants, t->nvariants, idx)) return 2;
  snprintf(vname, vlen, "%s %s", t->selector, t->variants[*idx]);
  return 0;
}

int bd_walk_variant(cx *c, yaml_node_t *map, const char *path, const keytab *t, void *base, seen *sn, int *idx) {
  char vname[32];
  if (bd_pick_variant(c, map, path, t, idx, vname, sizeof vname)) return 2;
  return bd_walk_map(c, map, path, t, V(*idx), vname, base, sn);
}

int bd_h_map(cx *c, yaml_node_t *v, const char *p, void *b, const fld *f) {
  seen sn;
  return bd_walk_map(c, v, p, f->sub, 1u, NULL, AT(b, f), &sn);
}
