/* The case reader's --set overrides, the case as run (round trips, write
 * errors), hostile documents (aliases, nesting, numbers, limits) and the
 * binary's exit statuses.  Run from the repository root (make unit). */
#include "caseio_util.h"
#define NSETS(a) ((int)(sizeof(a) / sizeof((a)[0])))

static void read_set_ok(const char *path, const char *const *sets, int nsets, bd_spec *s) {
  char err[ERRLEN] = "";
  int rc = bd_case_read_set(path, sets, nsets, s, err, sizeof err);
  ck_assert_msg(rc == 0, "%s with %d overrides: status %d: %s", path, nsets, rc, err);
}

START_TEST(test_set_number) {
  static const char *const sets[] = {"beam.segment_length=2", "beam.links=7", "beam.EI=1e-9"};
  bd_spec s, s0;
  read_ok("cases/beam_static.yaml", &s0);
  read_set_ok("cases/beam_static.yaml", sets, NSETS(sets), &s);
  ck_close(s.beam.L, 2.0);
  ck_assert_int_eq(s.beam.links, 7);
  ck_close(s.beam.EI, 1e-9);
  ck_close(s.beam.rho, s0.beam.rho); /* the rest as in the file */
  ck_assert_str_eq(s.name, s0.name);
  ck_close(s.run.t_end, 10.0); /* the file's run section stays */
  bd_spec_free(&s);
  /* the last of two overrides of a key wins; none: the same as bd_case_read */
  static const char *const twice[] = {"beam.links=7", "beam.links=9"};
  read_set_ok("cases/beam_static.yaml", twice, 2, &s);
  ck_assert_int_eq(s.beam.links, 9);
  bd_spec_free(&s);
  read_set_ok("cases/beam_static.yaml", NULL, 0, &s);
  ck_assert_int_eq(s.beam.links, s0.beam.links);
  ck_close(s.beam.L, s0.beam.L);
  bd_spec_free(&s);
  bd_spec_free(&s0);
}
END_TEST

START_TEST(test_set_add_key) {
  /* wisp_extrusion has a run section without a solver */
  static const char *const sets[] = {"run.solver=adams", "run.max_step=0.5", "deployment.v_max=0.3"};
  bd_spec s;
  read_set_ok("cases/wisp_extrusion.yaml", sets, NSETS(sets), &s);
  ck_assert_int_eq(s.run.solver, BD_SOLVER_ADAMS);
  ck_close(s.run.max_step, 0.5);
  ck_close(s.deploy.v_max, 0.3);
  ck_close(s.run.hold, 50.0); /* the file's run keys stay */
  ck_close(s.run.rtol, 1e-9);
  ck_assert_int_eq(s.run.nprobe, 1);
  bd_spec_free(&s);
}
END_TEST

START_TEST(test_set_add_section) {
  /* beam_static has neither run nor base: both made, with base.rotation in between */
  static const char *const sets[] = {"run.t_end=100", "base.rotation.type=constant",
                                     "base.rotation.omega=[0, 0, 0.5]", "run.solver=bdf-pgmres",
                                     "base.anchor.direction=[0,1,0]"};
  bd_spec s;
  read_set_ok("cases/beam_static.yaml", sets, NSETS(sets), &s);
  ck_close(s.run.t_end, 100.0);
  ck_assert_int_eq(s.run.solver, BD_SOLVER_BDF_PGMRES);
  ck_assert_int_eq(s.rot.kind, BD_ROT_CONSTANT);
  ck_close(s.rot.omega[0], 0.0);
  ck_close(s.rot.omega[2], 0.5);
  ck_close(s.anchor_dir[0], 0.0);
  ck_close(s.anchor_dir[1], 1.0);
  ck_assert_int_eq(s.beam.links, 5);
  bd_spec_free(&s);
  /* a whole mapping as the value */
  static const char *const sec[] = {"beam.section={shape: solid, diameter: 0.05}",
                                    "beam.tip={mass: 2, inertia: 0.25}"};
  read_set_ok("cases/wisp_extrusion.yaml", sec, NSETS(sec), &s);
  ck_assert_int_eq(s.beam.section, BD_SECTION_SOLID);
  ck_close(s.beam.diameter, 0.05);
  ck_close(s.beam.wall, 0.0);
  ck_close(s.beam.tip_mass, 2.0);
  ck_close(s.beam.tip_inertia[1], 0.25);
  bd_spec_free(&s);
}
END_TEST

START_TEST(test_set_list_value) {
  static const char *const spin[] = {"base.rotation.omega=[0,0,0.5]", "initial.q=[0.2]"};
  static const char *const probes[] = {"run.probes=[10, 20, 0]", "gravity=[0, -1, 0]"};
  bd_spec s;
  read_set_ok("cases/pendulum_spin.yaml", spin, NSETS(spin), &s);
  ck_close(s.rot.omega[2], 0.5);
  ck_assert_int_eq(s.nq0, 1);
  ck_close(s.q0[0], 0.2);
  bd_spec_free(&s);
  read_set_ok("cases/wisp_extrusion.yaml", probes, NSETS(probes), &s);
  ck_assert_int_eq(s.run.nprobe, 3);
  ck_close(s.run.probe[0], 10.0);
  ck_close(s.run.probe[1], 20.0);
  ck_close(s.gravity[1], -1.0);
  bd_spec_free(&s);
}
END_TEST

START_TEST(test_set_list_item) {
  static const char *const sets[] = {"chain.bodies[2].mass=5", "initial.q[3]=0.5",
                                     "chain.bodies[1].stiffness[1]=4", "chain.bodies[0].r1[2]=-0.1",
                                     "chain.bodies[1].C0[0][1]=-0.8", "chain.bodies[0].rest=0.01"};
  bd_spec s;
  read_set_ok("cases/chain_random.yaml", sets, NSETS(sets), &s);
  ck_close(s.body[2].mass, 5.0);
  ck_close(s.body[1].mass, 1.3);
  ck_close(s.q0[3], 0.5);
  ck_close(s.q0[2], 0.3);
  ck_close(s.body[1].stiffness[0], 5.0);
  ck_close(s.body[1].stiffness[1], 4.0);
  ck_close(s.body[0].r1[2], -0.1);
  ck_close(s.body[1].C0[1], -0.8);
  ck_close(s.body[0].rest[0], 0.01);
  bd_spec_free(&s);
  static const char *const probe[] = {"run.probes[0]=25"};
  read_set_ok("cases/wisp_extrusion.yaml", probe, 1, &s);
  ck_assert_int_eq(s.run.nprobe, 1);
  ck_close(s.run.probe[0], 25.0);
  bd_spec_free(&s);
}
END_TEST

START_TEST(test_set_empty_file) {
  /* an empty file: the overrides give the whole case */
  static const char *const sets[] = {"beam.links=3", "beam.segment_length=2", "beam.rho=1",
                                     "beam.EI=10", "run.t_end=5"};
  char path[512];
  bd_spec s;
  write_case("empty.yaml", "", path, sizeof path);
  read_set_ok(path, sets, NSETS(sets), &s);
  ck_assert_str_eq(s.name, "empty");
  ck_assert_int_eq(s.kind, BD_BEAM_PLANAR);
  ck_assert_int_eq(s.beam.links, 3);
  ck_close(s.beam.L, 2.0);
  ck_close(s.run.t_end, 5.0);
  bd_spec_free(&s);
}
END_TEST

/* Bad overrides: status 2, "FILE: --set SET: KEY: MSG" (KEY NULL: no key part). */
typedef struct {
  const char *file;
  const char *sets[3]; /* the last one given is the bad one */
  const char *key, *msg;
} bad_set;
static const bad_set bad_sets[] = {
    /* values, validated as in the file */
    {"cases/beam_static.yaml", {"beam.segment_length=-1"}, "beam.segment_length",
     "expected a number > 0, got '-1'"},
    {"cases/beam_static.yaml", {"beam.links=2.5"}, "beam.links", "expected an integer from 1 to 1000000, got '2.5'"},
    {"cases/beam_static.yaml", {"beam.links='5'"}, "beam.links", "got a quoted string '5'"},
    {"cases/beam_static.yaml", {"beam.links="}, "beam.links", "expected an integer from 1 to 1000000, got ''"},
    {"cases/beam_static.yaml", {"run.solver=bdf-klu"}, "run.solver",
     "expected auto, bdf-dense, bdf-gmres, bdf-pgmres, bdf2-pgmres, adams or esdirk3-pgmres, got 'bdf-klu'"},
    {"cases/chain_random.yaml", {"chain.bodies[0].mass=heavy"}, "chain.bodies[0].mass",
     "expected a number >= 0, got 'heavy'"},
    {"cases/chain_random.yaml", {"initial.q=[1, 2]"}, "initial.q",
     "expected a list of 4 numbers (one per hinge DOF), got a list of 2 items"},
    {"cases/pendulum_spin.yaml", {"base.rotation.omega=[0, 0]"}, "base.rotation.omega",
     "expected a list of 3 numbers, got a list of 2 items"},
    {"cases/chain_random.yaml", {"chain.bodies[0].axis=[0, 0, 0]"}, "chain.bodies[0].axis",
     "expected a nonzero direction vector"},
    {"cases/wisp_extrusion.yaml", {"run.probes[0]=155"}, "run.probes[0]",
     "expected a number from 0 to 150 (the longest the beam gets), got '155'"},
    {"cases/beam_static.yaml", {"base.anchor.d=1.5"}, "base.anchor.d",
     "expected a number <= beam.segment_length (= 1), got '1.5'"},
    {"cases/wisp_extrusion.yaml", {"deployment.final_length=3"}, "deployment.final_length",
     "expected a number > start_length (= 5) for mode extrude, got '3'"},
    {"cases/beam_static.yaml", {"beam.links=7", "beam.rho=-1"}, "beam.rho", "expected a number > 0, got '-1'"},
    /* keys: unknown, not applicable, conflicting, missing in a mapping the override made */
    {"cases/beam_static.yaml", {"beam.foo=1"}, "beam.foo", "unknown key 'foo' (expected one of: model, links,"},
    {"cases/beam_static.yaml", {"run.t_end=5", "run.tend=5"}, "run.tend", "unknown key 'tend'"},
    {"cases/beam_static.yaml", {"run.hold=5"}, "run.hold",
     "key 'run.hold' does not apply to a case without a deployment"},
    {"cases/pendulum_spin.yaml", {"base.rotation.omega1=1"}, "base.rotation.omega1",
     "key 'base.rotation.omega1' does not apply to type constant"},
    {"cases/wisp_extrusion.yaml", {"beam.links=5"}, "beam.links",
     "key 'beam.links' does not apply with a deployment"},
    {"cases/chain_random.yaml", {"beam.links=5"}, "beam", "expected exactly one of 'chain' or 'beam', got both"},
    {"cases/beam_static.yaml", {"base.translation.type=sine"}, "base.translation.direction",
     "missing required key (required with type sine)"},
    {"cases/beam_static.yaml", {"beam=1"}, "beam", "expected a mapping, got '1'"},
    /* malformed overrides */
    {"cases/beam_static.yaml", {"beam.links"}, NULL, "expected KEY=VALUE"},
    {"cases/beam_static.yaml", {"beam.links=7", "=5"}, NULL, "empty key"},
    {"cases/beam_static.yaml", {"beam..links=1"}, "beam..links", "malformed key"},
    {"cases/beam_static.yaml", {"beam.links.=1"}, "beam.links.", "malformed key"},
    {"cases/beam_static.yaml", {"[0]=1"}, "[0]", "malformed key"},
    {"cases/chain_random.yaml", {"chain.bodies[x].mass=1"}, "chain.bodies[x].mass", "malformed key"},
    {"cases/chain_random.yaml", {"chain.bodies[1]mass=1"}, "chain.bodies[1]mass", "malformed key"},
    {"cases/beam_static.yaml", {"beam.rho.x=1"}, "beam.rho.x", "expected beam.rho to be a mapping, got '0.1'"},
    {"cases/beam_static.yaml", {"beam.rho[0]=1"}, "beam.rho[0]", "expected beam.rho to be a list, got '0.1'"},
    {"cases/beam_static.yaml", {"beam[0]=1"}, "beam[0]", "expected beam to be a list, got a mapping"},
    {"cases/chain_random.yaml", {"chain.bodies.mass=1"}, "chain.bodies.mass",
     "expected chain.bodies to be a mapping, got a list of 3 items"},
    {"cases/chain_random.yaml", {"chain.bodies[3].mass=1"}, "chain.bodies[3].mass",
     "index 3 out of range (chain.bodies has 3 items)"},
    {"cases/chain_random.yaml", {"initial.q[99999999999999999999999]=1"}, "initial.q[99999999999999999999999]",
     "index 99999999999999999999999 out of range (initial.q has 4 items)"},
    {"cases/beam_static.yaml", {"run.probes[0]=1"}, "run.probes[0]", "run.probes does not exist"},
    {"cases/beam_static.yaml", {"run.probes=[1, 2"}, "run.probes", "malformed YAML value"},
    {"cases/beam_static.yaml", {"beam.links=1\n---\n2"}, "beam.links", "expected a single YAML value"},
    {"cases/beam_static.yaml", {"beam.links=[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[["
                                "]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]"},
     "beam.links", "value nested too deeply"},
    {"tests/bad/top_level_list.yaml", {"beam.links=5"}, "beam.links", "expected a YAML mapping at top level"},
};

/* sets[] of a bad_set: how many, and the message's view of the last one. */
static int bad_set_n(const bad_set *b) {
  int n = 0;
  while (n < 3 && b->sets[n]) n++;
  return n;
}

START_TEST(test_set_bad) {
  const bad_set *b = &bad_sets[_i];
  char err[ERRLEN] = "", want[ERRLEN], shown[ERRLEN];
  bd_spec s;
  int n = bad_set_n(b);
  int rc = bd_case_read_set(b->file, b->sets, n, &s, err, sizeof err);
  ck_assert_msg(rc == 2, "case %d: status %d (err '%s')", _i, rc, err);
  /* the override as shown: control characters as '?', long ones cut */
  size_t j = 0;
  for (const char *q = b->sets[n - 1]; *q && j + 1 < sizeof shown; q++)
    shown[j++] = (unsigned char)*q < 0x20 ? '?' : *q;
  shown[j] = 0;
  if (strlen(shown) > 160) strcpy(shown + 160, "...");
  snprintf(want, sizeof want, "%s: --set %s: %s%s", b->file, shown, b->key ? b->key : "", b->key ? ": " : "");
  ck_assert_msg(strncmp(err, want, strlen(want)) == 0, "case %d: got '%s', want prefix '%s'", _i, err, want);
  ck_assert_msg(strstr(err, b->msg) != NULL, "case %d: got '%s', want '%s' in it", _i, err, b->msg);
  ck_assert_msg(strchr(err, '\n') == NULL, "case %d: message is not one line", _i);
  ck_assert_ptr_null(s.body);
  ck_assert_ptr_null(s.q0);
  ck_assert_ptr_null(s.rot.tab_t);
  bd_spec_free(&s);
  /* writing the case as run fails the same way, and writes nothing */
  char out[512], err2[ERRLEN] = "";
  snprintf(out, sizeof out, "%s/asrun.yaml", tmpdir);
  unlink(out);
  ck_assert_int_eq(bd_case_write_set(b->file, b->sets, n, out, err2, sizeof err2), 2);
  ck_assert_str_eq(err2, err);
  ck_assert_int_ne(access(out, F_OK), 0);
}
END_TEST

START_TEST(test_set_exact_message) {
  static const char *const sets[] = {"beam.segment_length=-1"};
  char err[ERRLEN];
  bd_spec s;
  ck_assert_int_eq(bd_case_read_set("cases/beam_static.yaml", sets, 1, &s, err, sizeof err), 2);
  ck_assert_str_eq(err, "cases/beam_static.yaml: --set beam.segment_length=-1: beam.segment_length: "
                        "expected a number > 0, got '-1'");
  /* an error in the file itself still gives its line and column */
  static const char *const ok[] = {"beam.links=3"};
  ck_assert_int_eq(bd_case_read_set("tests/bad/negative_length.yaml", ok, 1, &s, err, sizeof err), 2);
  ck_assert_msg(strncmp(err, "tests/bad/negative_length.yaml:3:19: beam.segment_length: ", 58) == 0, "got '%s'",
                err);
  /* and a file error comes first when both are bad (the document is built after the edits) */
  static const char *const bad1[] = {"beam.links=3", "nope=1"};
  ck_assert_int_eq(bd_case_read_set("tests/bad/malformed.yaml", bad1, 2, &s, err, sizeof err), 2);
  ck_assert_ptr_nonnull(strstr(err, "malformed YAML"));
  bd_spec_free(&s);
}
END_TEST

/* ---------------------------------------- the case as run, read back --- */

#define SAMEN(a, b, n) ck_assert_msg(memcmp((a), (b), (size_t)(n) * sizeof *(a)) == 0, "%s differs", #a)
#define SAME(f) SAMEN(&a->f, &b->f, 1)

/* Every field of two specs, bit for bit (arrays through their pointers). */
static void spec_same(const bd_spec *a, const bd_spec *b) {
  ck_assert_str_eq(a->name, b->name);
  SAME(kind), SAME(nbody);
  for (int i = 0; i < a->nbody; i++) {
    const bd_body_spec *p = &a->body[i], *q = &b->body[i];
    SAMEN(&p->mass, &q->mass, 1), SAMEN(p->inertia, q->inertia, 9), SAMEN(p->r1, q->r1, 3);
    SAMEN(p->r2, q->r2, 3), SAMEN(p->C0, q->C0, 9), SAMEN(&p->ndof, &q->ndof, 1);
    SAMEN(&p->axis[0][0], &q->axis[0][0], 3 * BD_MAXHINGE);
    SAMEN(p->stiffness, q->stiffness, BD_MAXHINGE), SAMEN(p->damping, q->damping, BD_MAXHINGE);
    SAMEN(p->rest, q->rest, BD_MAXHINGE), SAMEN(p->force, q->force, 3), SAMEN(p->torque, q->torque, 3);
  }
  SAME(beam.links), SAME(beam.L), SAME(beam.rho), SAME(beam.EI), SAME(beam.E), SAME(beam.section);
  SAME(beam.diameter), SAME(beam.wall), SAME(beam.kappa), SAME(beam.G), SAME(beam.area);
  SAME(beam.damping), SAME(beam.tip_mass), SAMEN(a->beam.tip_inertia, b->beam.tip_inertia, 3);
  SAMEN(a->beam.tip_force, b->beam.tip_force, 3);
  SAME(rot.kind), SAMEN(a->rot.omega, b->rot.omega, 3), SAME(rot.omega0), SAME(rot.omega1);
  SAME(rot.t0), SAME(rot.t1), SAMEN(a->rot.bias, b->rot.bias, 3), SAME(rot.ntab);
  if (a->rot.ntab) SAMEN(a->rot.tab_t, b->rot.tab_t, a->rot.ntab), SAMEN(a->rot.tab_w, b->rot.tab_w, 3 * a->rot.ntab);
  SAME(trans.kind), SAMEN(a->trans.direction, b->trans.direction, 3), SAME(trans.amplitude);
  SAME(trans.frequency), SAME(trans.phase);
  SAMEN(a->anchor_dir, b->anchor_dir, 3), SAME(anchor_d), SAMEN(a->gravity, b->gravity, 3);
  SAMEN(a->C_NB0, b->C_NB0, 9), SAME(nq0), SAME(nu0);
  if (a->nq0) SAMEN(a->q0, b->q0, a->nq0);
  if (a->nu0) SAMEN(a->u0, b->u0, a->nu0);
  SAME(deploy.law), SAME(deploy.retract), SAME(deploy.start_length), SAME(deploy.final_length);
  SAME(deploy.v_max), SAME(deploy.t_max), SAME(deploy.has_clock_zero), SAME(deploy.clock_zero_length);
  SAME(deploy.speed), SAME(deploy.ntab);
  if (a->deploy.law == BD_DEPLOY_TABLE) SAMEN(a->deploy.tab_t, b->deploy.tab_t, a->deploy.ntab), SAMEN(a->deploy.tab_v, b->deploy.tab_v, a->deploy.ntab);
  if (a->deploy.law == BD_DEPLOY_PROFILE) {
    SAMEN(a->deploy.tab_t, b->deploy.tab_t, a->deploy.ntab), SAMEN(a->deploy.tab_l, b->deploy.tab_l, a->deploy.ntab);
    SAMEN(a->deploy.tab_ld, b->deploy.tab_ld, a->deploy.ntab);
    ck_assert(!a->deploy.tab_ldd == !b->deploy.tab_ldd);
    if (a->deploy.tab_ldd) SAMEN(a->deploy.tab_ldd, b->deploy.tab_ldd, a->deploy.ntab);
  }
  SAME(run.t_end), SAME(run.hold), SAME(run.output_interval), SAME(run.solver), SAME(run.rtol);
  SAME(run.atol), SAME(run.max_step), SAME(run.max_steps), SAME(run.nprobe);
  SAMEN(a->run.probe, b->run.probe, a->run.nprobe);
}

/* The compiled models' arrays and numbers, bit for bit. */
static void model_same(const bd_spec *sa, const bd_spec *sb) {
  char e1[ERRLEN], e2[ERRLEN];
  bd_model *a = bd_model_compile(sa, e1, sizeof e1), *b = bd_model_compile(sb, e2, sizeof e2);
  ck_assert_msg(a && b, "compile: %s / %s", a ? "" : e1, b ? "" : e2);
  SAME(kind), SAME(nmax), SAME(nlinks), SAME(dpj);
  int n = a->nmax;
  SAMEN(a->mass, b->mass, n), SAMEN(a->inertia, b->inertia, 9 * n), SAMEN(a->r1, b->r1, 3 * n);
  SAMEN(a->r2, b->r2, 3 * n), SAMEN(a->axis, b->axis, 3 * n), SAMEN(a->C0, b->C0, 9 * n);
  SAMEN(a->stiff, b->stiff, n), SAMEN(a->damp, b->damp, n), SAMEN(a->rest, b->rest, n);
  SAMEN(a->force, b->force, 3 * n), SAMEN(a->torque, b->torque, 3 * n), SAMEN(a->joint, b->joint, n);
  SAMEN(a->q0, b->q0, n), SAMEN(a->u0, b->u0, n);
  SAME(L), SAME(rho), SAME(EI), SAME(k1), SAME(shear_flex), SAME(t_start), SAME(t_stop), SAME(l_stop);
  SAME(t_end), SAME(I_section), SAME(c_section);
  ck_assert_str_eq(a->name, b->name);
  bd_model_free(a);
  bd_model_free(b);
}

/* A whole file as a string (malloc), or NULL. */
static char *slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 4096, n = 0, r;
  char *b = malloc(cap);
  while (b && (r = fread(b + n, 1, cap - n - 1, f)) > 0) {
    n += r;
    if (cap - n - 1 == 0) {
      char *nb = realloc(b, cap *= 2);
      if (!nb) free(b);
      b = nb;
    }
  }
  fclose(f);
  if (b) b[n] = 0;
  return b;
}

typedef struct {
  const char *file; /* NULL: the generated case without a name */
  const char *sets[5];
} trip;
static const trip trips[] = {
    {"cases/chain_random.yaml",
     {"chain.bodies[2].mass=5", "initial.q[3]=0.5", "run.t_end=3", "chain.bodies[1].stiffness=[1, 2]"}},
    {"cases/wisp_extrusion.yaml",
     {"beam.section={shape: solid, diameter: 0.05}", "run.solver=adams", "run.probes=[10, 20]"}},
    {"cases/pendulum_spin.yaml", {"base.rotation.omega=[0,0,0.5]", "run.t_end=100", "name=pend 2"}},
    {"cases/oscillating_base.yaml", {"base.translation.amplitude=0.002", "beam.tip.inertia=0.25"}},
    {"cases/spinup_spatial.yaml", {"base.rotation.bias=[0.002, 0, 0]", "run.probes[0]=25", "run.rtol=1e-9"}},
    {"cases/tether_retrieval.yaml", {"deployment.v_max=0.2", "beam.EI=1.5"}},
    {"cases/beam_static.yaml", {"base.rotation={type: table, times: [0, 1], omegas: [[0, 0, 0], [0, 0, 1]]}",
                                "base.anchor.d=0.5", "beam.shear={kappa: 0.5, G: 1e9, area: 1e-4}"}},
    {"cases/chain20_release.yaml", {NULL}},
    {"cases/static_tipload.yaml", {"beam.tip.force[1]=0.006"}},
    {"cases/wisp_retraction.yaml", {"deployment={law: constant, mode: retract, speed: 0.1, start_length: 100,"
                                    " final_length: 10}"}},
    {"cases/wisp_retraction.yaml", {"deployment={law: profile, times: [0, 0.1, 10], lengths: [150, 149.99, 140.5],"
                                    " rates: [-0.1, -0.1, -1], accels: [0, 0, -0.125]}", "run.hold=1"}},
    {NULL, {"base.anchor.d=1", "beam.tip={mass: 2}"}},
};

START_TEST(test_set_round_trip) {
  const trip *t = &trips[_i];
  char path[512], out[512], err[ERRLEN] = "", line[4096];
  bd_spec s1, s2;
  int n = 0;
  while (n < 5 && t->sets[n]) n++;
  if (t->file) {
    snprintf(path, sizeof path, "%s", t->file);
  } else {
    write_case("noname.yaml", "beam: {links: 2, segment_length: 5, rho: 1, EI: 1}\n", path, sizeof path);
  }
  snprintf(out, sizeof out, "%s/asrun.yaml", tmpdir);
  read_set_ok(path, t->sets, n, &s1);
  ck_assert_msg(bd_case_write_set(path, t->sets, n, out, err, sizeof err) == 0, "%s: %s", path, err);
  read_ok(out, &s2);
  spec_same(&s1, &s2);
  model_same(&s1, &s2);
  if (!t->file) ck_assert_str_eq(s2.name, "noname"); /* the written file keeps the name */
  /* the header comment names the file and the overrides */
  FILE *f = fopen(out, "r");
  ck_assert_ptr_nonnull(f);
  ck_assert_ptr_nonnull(fgets(line, sizeof line, f));
  fclose(f);
  ck_assert_msg(strncmp(line, "# case as run by boomdyn: ", 26) == 0, "header '%s'", line);
  ck_assert_ptr_nonnull(strstr(line, path));
  for (int k = 0; k < n; k++) {
    char want[600];
    snprintf(want, sizeof want, "--set %s", t->sets[k]);
    ck_assert_msg(strstr(line, want) != NULL, "header '%s' without '%s'", line, want);
  }
  /* writing what was written again gives the same YAML (after the header) */
  char out2[512];
  snprintf(out2, sizeof out2, "%s/asrun2.yaml", tmpdir);
  ck_assert_msg(bd_case_write_set(out, NULL, 0, out2, err, sizeof err) == 0, "%s: %s", out, err);
  char *y1 = slurp(out), *y2 = slurp(out2);
  ck_assert_ptr_nonnull(y1);
  ck_assert_ptr_nonnull(y2);
  ck_assert_ptr_nonnull(strchr(y1, '\n'));
  ck_assert_ptr_nonnull(strchr(y2, '\n'));
  ck_assert_str_eq(strchr(y1, '\n'), strchr(y2, '\n'));
  free(y1);
  free(y2);
  bd_spec_free(&s1);
  bd_spec_free(&s2);
}
END_TEST

START_TEST(test_write_errors) {
  char err[ERRLEN];
  static const char *const sets[] = {"beam.links=3"};
  ck_assert_int_eq(bd_case_write_set("cases/beam_static.yaml", sets, 1, "/nonexistent/dir/asrun.yaml", err,
                                     sizeof err), 2);
  ck_assert_msg(strstr(err, "/nonexistent/dir/asrun.yaml: cannot write: ") == err, "got '%s'", err);
  ck_assert_int_eq(bd_case_write_set("tests/bad/does_not_exist.yaml", NULL, 0, "/dev/null", err, sizeof err), 2);
  ck_assert_ptr_nonnull(strstr(err, "cannot open"));
}
END_TEST

/* ------------------------------------------------- hostile input --- */

/* An alias is a copy: an override of the anchor's path leaves the alias's
 * path as it was, and the case as run has neither anchor nor alias. */
START_TEST(test_alias_is_a_copy) {
  static const char text[] =
      "chain:\n"
      "  bodies:\n"
      "    - &b {mass: 1, inertia: [1, 1, 1], r2: [-1, 0, 0]}\n"
      "    - *b\n"
      "initial:\n"
      "  q: &s [0.1, 0.2]\n"
      "  u: *s\n"
      "run: {t_end: 1}\n";
  const char *sets[] = {"initial.q[0]=0.5", "chain.bodies[0].mass=3"};
  char path[512], out[512], err[ERRLEN], line[512];
  bd_spec s;
  write_case("alias.yaml", text, path, sizeof path);
  ck_assert_msg(bd_case_read_set(path, sets, 2, &s, err, sizeof err) == 0, "%s", err);
  ck_close(s.q0[0], 0.5);
  ck_close(s.q0[1], 0.2);
  ck_close(s.u0[0], 0.1); /* not 0.5: u was a copy of q */
  ck_close(s.u0[1], 0.2);
  ck_close(s.body[0].mass, 3.0);
  ck_close(s.body[1].mass, 1.0);
  ck_close(s.body[1].inertia[8], 1.0);
  bd_spec_free(&s);
  snprintf(out, sizeof out, "%s/alias_run.yaml", tmpdir);
  ck_assert_msg(bd_case_write_set(path, sets, 2, out, err, sizeof err) == 0, "%s", err);
  FILE *f = fopen(out, "r");
  ck_assert_ptr_nonnull(f);
  int lines = 0;
  while (fgets(line, sizeof line, f)) {
    if (line[0] == '#') continue;
    lines++;
    ck_assert_msg(!strchr(line, '&') && !strchr(line, '*'), "case as run has an anchor or alias: %s", line);
  }
  fclose(f);
  ck_assert_int_gt(lines, 4);
  /* and it reads back to the overridden values */
  ck_assert_msg(bd_case_read(out, &s, err, sizeof err) == 0, "%s", err);
  ck_close(s.q0[0], 0.5);
  ck_close(s.u0[0], 0.1);
  bd_spec_free(&s);
}
END_TEST

/* 100000 nested lists in a file and in an override are refused at the 65th
 * level, at its position. */
START_TEST(test_deep_nesting) {
  const size_t depth = 100000;
  char *t = malloc(2 * depth + 16), err[ERRLEN], want[ERRLEN];
  bd_spec s;
  ck_assert_ptr_nonnull(t);
  memcpy(t, "beam: ", 6);
  memset(t + 6, '[', depth);
  memset(t + 6 + depth, ']', depth);
  t[6 + 2 * depth] = 0;
  ck_assert_int_eq(bd_case_read_buffer("deep.yaml", t, strlen(t), NULL, 0, &s, err, sizeof err), 2);
  /* the top mapping is level 1: bracket 64 (column 70) is level 65 */
  snprintf(want, sizeof want, "deep.yaml:1:%d: nested too deeply", 6 + BD_CASE_MAXDEPTH);
  ck_assert_msg(!strncmp(err, want, strlen(want)), "got '%s', want '%s'", err, want);
  const char *sets[1];
  char *set = malloc(2 * depth + 32);
  ck_assert_ptr_nonnull(set);
  /* an override's value is at most 65536 characters: 30000 levels fit */
  const size_t sd = 30000;
  memcpy(set, "beam.links=", 11);
  memset(set + 11, '[', sd);
  memset(set + 11 + sd, ']', sd);
  set[11 + 2 * sd] = 0;
  sets[0] = set;
  ck_assert_int_eq(bd_case_read_set("cases/beam_static.yaml", sets, 1, &s, err, sizeof err), 2);
  ck_assert_msg(strstr(err, ": beam.links: value nested too deeply"), "got '%s'", err);
  free(set);
  free(t);
  bd_spec_free(&s);
}
END_TEST

/* The number rule shared by the reader, --t and accel's stdin. */
START_TEST(test_parse_number) {
  double x = 0;
  static const char *const ok[] = {"1", "-2.5", ".5", "1e308", "2.2250738585072014e-308", "+0", "-0.0"};
  static const char *const no[] = {"", "0x10", "inf", "nan", "1e", "1.0f", " 1", "1 ", "1,5", "--1"};
  static const char *const range[] = {"1e-400", "5e-324", "1e-310", "1e309", "-1e400"};
  for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++) {
    ck_assert_msg(bd_parse_number(ok[i], strlen(ok[i]), &x) == 0, "%s refused", ok[i]);
    ck_assert(x == strtod(ok[i], NULL));
  }
  for (size_t i = 0; i < sizeof no / sizeof no[0]; i++)
    ck_assert_msg(bd_parse_number(no[i], strlen(no[i]), &x) == -1, "%s accepted", no[i]);
  for (size_t i = 0; i < sizeof range / sizeof range[0]; i++)
    ck_assert_msg(bd_parse_number(range[i], strlen(range[i]), &x) == -2, "%s not out of range", range[i]);
  char l[BD_NUMBER_MAXLEN + 2];
  memset(l, '1', sizeof l);
  ck_assert_int_eq(bd_parse_number(l, BD_NUMBER_MAXLEN, &x), 0);
  ck_assert_int_eq(bd_parse_number(l, BD_NUMBER_MAXLEN + 1, &x), -1);
  ck_assert_int_eq(bd_parse_number("1\0002", 3, &x), -1); /* embedded NUL */
}
END_TEST

/* Limits that need the model: the singular chain names its body, the row
 * cap names the count, and both are placed in the file. */
START_TEST(test_model_limits) {
  static const struct {
    const char *file, *where, *key, *msg;
    int body;
  } lim[] = {
      {"tests/bad/singular_point_mass.yaml", "7:7", "chain.bodies[1]", "singular mass matrix at the initial state", 1},
      {"tests/bad/output_rows.yaml", "5:36", "run.output_interval",
       "expected at most 1000000 history rows, got 100000002 rows", -1},
  };
  for (size_t i = 0; i < sizeof lim / sizeof lim[0]; i++) {
    char err[ERRLEN], msg[ERRLEN], want[ERRLEN];
    bd_spec s;
    int body = -7;
    ck_assert_msg(bd_case_read(lim[i].file, &s, err, sizeof err) == 0, "%s", err);
    bd_model *m = bd_model_compile(&s, err, sizeof err);
    bd_spec_free(&s);
    ck_assert_msg(m != NULL, "%s", err);
    ck_assert_int_eq(bd_model_validate(m, msg, sizeof msg, &body), -1);
    bd_model_free(m);
    ck_assert_int_eq(body, lim[i].body);
    ck_assert_int_eq(bd_case_locate(lim[i].file, NULL, 0, msg, err, sizeof err), 2);
    snprintf(want, sizeof want, "%s:%s: %s: ", lim[i].file, lim[i].where, lim[i].key);
    ck_assert_msg(!strncmp(err, want, strlen(want)), "got '%s', want prefix '%s'", err, want);
    ck_assert_msg(strstr(err, lim[i].msg), "got '%s', want '%s'", err, lim[i].msg);
  }
  /* every shipped case passes */
  static const char *const cases[] = {"cases/chain20_release.yaml", "cases/pendulum_spin.yaml",
                                      "cases/wisp_extrusion.yaml", "cases/chain_random.yaml"};
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char err[ERRLEN];
    bd_spec s;
    ck_assert_msg(bd_case_read(cases[i], &s, err, sizeof err) == 0, "%s", err);
    bd_model *m = bd_model_compile(&s, err, sizeof err);
    bd_spec_free(&s);
    ck_assert_msg(m != NULL, "%s", err);
    ck_assert_msg(bd_model_validate(m, err, sizeof err, NULL) == 0, "%s: %s", cases[i], err);
    bd_model_free(m);
  }
}
END_TEST

/* A case read from memory is the case read from its file. */
START_TEST(test_read_buffer) {
  char err[ERRLEN];
  static char buf[1 << 16];
  FILE *f = fopen("cases/wisp_extrusion.yaml", "rb");
  ck_assert_ptr_nonnull(f);
  size_t n = fread(buf, 1, sizeof buf, f);
  fclose(f);
  bd_spec a, b;
  ck_assert_msg(bd_case_read("cases/wisp_extrusion.yaml", &a, err, sizeof err) == 0, "%s", err);
  ck_assert_msg(bd_case_read_buffer("cases/wisp_extrusion.yaml", buf, n, NULL, 0, &b, err, sizeof err) == 0, "%s",
                err);
  ck_assert_str_eq(a.name, b.name);
  ck_assert(a.beam.L == b.beam.L && a.beam.rho == b.beam.rho && a.deploy.v_max == b.deploy.v_max);
  ck_assert(a.run.nprobe == b.run.nprobe && a.run.rtol == b.run.rtol);
  bd_spec_free(&a);
  bd_spec_free(&b);
}
END_TEST

/* --------------------------------------------------- the program --- */

static int run_check(const char *bin, const char *file) {
  char cmd[1024];
  snprintf(cmd, sizeof cmd, "'%s' check '%s' >/dev/null 2>&1", bin, file);
  int st = system(cmd);
  return (st != -1 && WIFEXITED(st)) ? WEXITSTATUS(st) : -1;
}

START_TEST(test_exit_codes) {
  const char *bin = getenv("BD_BIN");
  if (!bin || !*bin || access(bin, X_OK) != 0) {
    fprintf(stderr, "test_caseio: BD_BIN not set or not executable: exit codes not tested\n");
    return;
  }
  ck_assert_int_eq(run_check(bin, "tests/bad/missing_key.yaml"), 2);
  ck_assert_int_eq(run_check(bin, "tests/bad/malformed.yaml"), 2);
  ck_assert_int_eq(run_check(bin, "tests/bad/does_not_exist.yaml"), 2);
  ck_assert_int_eq(run_check(bin, "cases/beam_static.yaml"), 0);
  ck_assert_int_eq(run_check(bin, "cases/pendulum_spin.yaml"), 0);
}
END_TEST

static Suite *caseset_suite(void) {
  Suite *su = suite_create("caseset");
  TCase *tc = tcase_create("set");
  tcase_add_test(tc, test_set_number);
  tcase_add_test(tc, test_set_add_key);
  tcase_add_test(tc, test_set_add_section);
  tcase_add_test(tc, test_set_list_value);
  tcase_add_test(tc, test_set_list_item);
  tcase_add_test(tc, test_set_empty_file);
  tcase_add_loop_test(tc, test_set_bad, 0, (int)(sizeof bad_sets / sizeof bad_sets[0]));
  tcase_add_test(tc, test_set_exact_message);
  tcase_add_loop_test(tc, test_set_round_trip, 0, (int)(sizeof trips / sizeof trips[0]));
  tcase_add_test(tc, test_write_errors);
  suite_add_tcase(su, tc);
  tc = tcase_create("hostile");
  tcase_add_test(tc, test_alias_is_a_copy);
  tcase_add_test(tc, test_deep_nesting);
  tcase_add_test(tc, test_parse_number);
  tcase_add_test(tc, test_model_limits);
  tcase_add_test(tc, test_read_buffer);
  suite_add_tcase(su, tc);
  tc = tcase_create("program");
  tcase_add_test(tc, test_exit_codes);
  tcase_set_timeout(tc, 60);
  suite_add_tcase(su, tc);
  return su;
}

int main(void) {
  scratch_open("caseset");
  SRunner *sr = srunner_create(caseset_suite());
  srunner_run_all(sr, CK_NORMAL);
  int nf = srunner_ntests_failed(sr);
  srunner_free(sr);
  scratch_close();
  return nf == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
