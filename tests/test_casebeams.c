/* The reader of a case with several booms (beams:, src/casebeams.c): the
 * booms' frames are proper rotations whose b1 is the given direction, the
 * exits, names and the tree's base as given, one start and one end time for
 * every boom, --set by index and by name, the case as run reads back to the
 * same tree, and every refusal at its key.  Run from the repository root
 * (make unit). */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "boomdyn.h"

#define ERRLEN 1024

static bd_case_tree *read_buf(const char *text, const char *const *sets, int nsets) {
  static bd_case_tree ct;
  char err[ERRLEN] = "";
  int rc = bd_case_tree_read_buffer("t.yaml", text, strlen(text), sets, nsets, &ct, err, sizeof err);
  ck_assert_msg(rc == 0, "status %d: %s", rc, err);
  return &ct;
}

/* C^T C = I and det C = +1 to round-off */
static void ck_rotation(const double *C) {
  double dev = 0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double s = 0;
      for (int k = 0; k < 3; k++) s += C[3 * k + i] * C[3 * k + j];
      dev = fmax(dev, fabs(s - (i == j)));
    }
  double det = C[0] * (C[4] * C[8] - C[5] * C[7]) - C[1] * (C[3] * C[8] - C[5] * C[6]) +
               C[2] * (C[3] * C[7] - C[4] * C[6]);
  ck_assert_msg(dev < 1e-14 && fabs(det - 1) < 1e-14, "not a rotation: |C^T C - I| %.3g, det %.17g", dev, det);
}

START_TEST(test_shipped_case) {
  static bd_case_tree ct;
  char err[ERRLEN];
  ck_assert_msg(bd_case_is_tree("cases/spinning_wire_booms.yaml", NULL, 0), "the shipped case has beams:");
  ck_assert_msg(!bd_case_is_tree("cases/smallsat_boom.yaml", NULL, 0), "a single beam is not a tree");
  ck_assert_msg(bd_case_tree_read_set("cases/spinning_wire_booms.yaml", NULL, 0, &ct, err, sizeof err) == 0, "%s", err);
  const bd_tree *T = &ct.tree;
  static const char *const names[] = {"x_plus", "x_minus", "y_plus", "y_minus"};
  static const double dir[4][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  ck_assert_int_eq(ct.K, 4);
  ck_assert_int_eq(T->K, 4);
  ck_assert_str_eq(ct.name, "spinning_wire_booms");
  ck_assert(T->free && T->planar);
  ck_assert_double_eq(T->mass, 300);
  ck_assert_double_eq(T->inertia[8], 250);
  ck_assert_msg(bd_tree_check(T, err, sizeof err) == 0, "%s", err);
  for (int k = 0; k < 4; k++) {
    ck_assert_str_eq(ct.boom_name[k], names[k]);
    ck_assert_ptr_eq(T->boom[k], ct.model[k]);
    ck_rotation(T->C[k]);
    for (int i = 0; i < 3; i++) {
      ck_assert_double_eq(T->C[k][3 * i], dir[k][i]); /* b1 along the direction */
      ck_assert_double_eq(T->o[k][i], dir[k][i]);     /* exits on the 1 m deck */
    }
    ck_assert_double_eq(T->C[k][8], 1); /* planar: b3 is B's */
    ck_assert(ct.model[k]->force_general);
    ck_assert_double_eq(ct.model[k]->t_run, 0);
    ck_assert_double_eq(ct.model[k]->t_end, 600);
    ck_assert_double_eq(ct.model[k]->fb.omega0[2], 0.5235988);
  }
  ck_assert_double_eq(ct.model[2]->t_stop, 450);
  bd_case_tree_free(&ct);
}
END_TEST

/* spatial booms: b1 the direction, b3 the normal's part across it */
START_TEST(test_spatial_frames) {
  const char *text = "beams:\n"
                     "  - {name: a, model: spatial, segment_length: 1, rho: 0.1, EI: 1, links: 2,\n"
                     "     exit: [0, 0.5, 0.2], direction: [0, 1, 1], normal: [1, 0, 0.3]}\n"
                     "  - {name: b, model: spatial, segment_length: 1, rho: 0.1, EI: 1, links: 3,\n"
                     "     direction: [0.3, -0.2, -0.9]}\n"
                     "run: {t_end: 1}\n";
  bd_case_tree *ct = read_buf(text, NULL, 0);
  const bd_tree *T = &ct->tree;
  ck_assert(!T->planar && !T->free);
  const double d0[3] = {0, 1 / sqrt(2), 1 / sqrt(2)}, n0[3] = {1, 0, 0.3};
  double d1[3] = {0.3, -0.2, -0.9}, r = sqrt(0.09 + 0.04 + 0.81);
  for (int i = 0; i < 3; i++) d1[i] /= r;
  for (int k = 0; k < 2; k++) ck_rotation(T->C[k]);
  for (int i = 0; i < 3; i++) {
    ck_assert_msg(fabs(T->C[0][3 * i] - d0[i]) < 1e-15, "boom a's b1");
    ck_assert_msg(fabs(T->C[1][3 * i] - d1[i]) < 1e-15, "boom b's b1");
  }
  /* b3 of a in the plane of direction and normal, on normal's side: b3 . n > 0, b2 . n = 0 */
  double b2n = 0, b3n = 0;
  for (int i = 0; i < 3; i++) b2n += T->C[0][3 * i + 1] * n0[i], b3n += T->C[0][3 * i + 2] * n0[i];
  ck_assert_msg(fabs(b2n) < 1e-15 && b3n > 0, "b2 . normal %.3g, b3 . normal %.3g", b2n, b3n);
  /* b's default normal is B's b3 */
  ck_assert(T->C[1][8] > 0 && fabs(T->C[1][7]) < 1e-15);
  ck_assert_double_eq(T->o[0][1], 0.5);
  ck_assert_int_eq(ct->model[1]->nmax, 6);
  bd_case_tree_free(ct);
}
END_TEST

/* one end: the latest boom's end of deployment plus hold; every boom runs to it */
START_TEST(test_one_end_time) {
  const char *text = "beams:\n"
                     "  - {name: a, segment_length: 1, rho: 0.1, EI: 1,\n"
                     "     deployment: {law: constant, mode: extrude, speed: 0.5, start_length: 1, final_length: 3}}\n"
                     "  - {name: b, direction: [-1, 0, 0], segment_length: 1, rho: 0.1, EI: 1,\n"
                     "     deployment: {law: constant, mode: extrude, speed: 0.5, start_length: 1, final_length: 6}}\n"
                     "  - {name: c, direction: [0, 1, 0], segment_length: 1, rho: 0.1, EI: 1, links: 2}\n"
                     "run: {hold: 2}\n";
  bd_case_tree *ct = read_buf(text, NULL, 0);
  ck_assert_double_eq(ct->model[0]->t_stop, 4);
  ck_assert_double_eq(ct->model[1]->t_stop, 10);
  for (int k = 0; k < 3; k++) ck_assert_double_eq(ct->model[k]->t_end, 12);
  bd_case_tree_free(ct);
}
END_TEST

/* --set: by index and by the boom's name, the same */
START_TEST(test_set_by_name) {
  static const char *const by_idx[] = {"beams[2].tip.mass=0.5", "beams[1].deployment.lengths=[2, 30]"};
  static const char *const by_name[] = {"beams.y_plus.tip.mass=0.5", "beams.x_minus.deployment.lengths=[2, 30]"};
  static bd_case_tree a, b;
  char err[ERRLEN];
  ck_assert_msg(bd_case_tree_read_set("cases/spinning_wire_booms.yaml", by_idx, 2, &a, err, sizeof err) == 0, "%s", err);
  ck_assert_msg(bd_case_tree_read_set("cases/spinning_wire_booms.yaml", by_name, 2, &b, err, sizeof err) == 0, "%s", err);
  ck_assert_double_eq(a.model[2]->tip_mass, 0.5);
  ck_assert_double_eq(b.model[2]->tip_mass, 0.5);
  ck_assert_double_eq(a.model[1]->dep.final_length, 30);
  ck_assert_double_eq(b.model[1]->dep.final_length, 30);
  ck_assert_double_eq(b.model[0]->dep.final_length, 20);
  for (int k = 0; k < 4; k++) ck_assert_int_eq(a.model[k]->nlinks, b.model[k]->nlinks);
  bd_case_tree_free(&a);
  bd_case_tree_free(&b);
  static const char *const none[] = {"beams.z.rho=1"};
  int rc = bd_case_tree_read_set("cases/spinning_wire_booms.yaml", none, 1, &a, err, sizeof err);
  ck_assert_int_eq(rc, 2);
  ck_assert_msg(strstr(err, "beams has no item named 'z'"), "%s", err);
}
END_TEST

/* the case as run (bd_case_write_set) reads back to the same tree */
START_TEST(test_round_trip) {
  static const char *const sets[] = {"beams.y_minus.exit=[0, -1.25, 0]", "run.rtol=1e-10"};
  char path[] = "/tmp/bd_casebeamsXXXXXX", err[ERRLEN];
  int fd = mkstemp(path);
  ck_assert(fd >= 0);
  close(fd);
  ck_assert_msg(bd_case_write_set("cases/spinning_wire_booms.yaml", sets, 2, path, err, sizeof err) == 0, "%s", err);
  static bd_case_tree a, b;
  ck_assert(bd_case_tree_read_set("cases/spinning_wire_booms.yaml", sets, 2, &a, err, sizeof err) == 0);
  ck_assert_msg(bd_case_tree_read_set(path, NULL, 0, &b, err, sizeof err) == 0, "%s", err);
  unlink(path);
  ck_assert_int_eq(a.K, b.K);
  ck_assert_str_eq(a.name, b.name);
  ck_assert_double_eq(b.tree.o[3][1], -1.25);
  ck_assert_double_eq(b.model[0]->run.rtol, 1e-10);
  for (int k = 0; k < a.K; k++) {
    ck_assert_str_eq(a.boom_name[k], b.boom_name[k]);
    ck_assert(!memcmp(a.tree.C[k], b.tree.C[k], sizeof a.tree.C[k]) && !memcmp(a.tree.o[k], b.tree.o[k], sizeof a.tree.o[k]));
    ck_assert_double_eq(a.model[k]->t_end, b.model[k]->t_end);
  }
  bd_case_tree_free(&a);
  bd_case_tree_free(&b);
}
END_TEST

/* refusals: the message names the key at its line and column */
static const struct {
  const char *text, *where, *says;
} bad[] = {
    {"beams:\n  - {name: a, segment_length: 1, rho: 0.1, EI: 0, links: 2}\n  - {name: a, segment_length: 1, rho: 0.1, "
     "EI: 0, links: 2}\n", "t.yaml:3:12: beams[1].name", "no other boom"},
    {"beams: {a: 1}\n", "t.yaml:1:8: beams", "expected a list of 1 to 8 booms"},
    {"beams:\n  - {name: a, segment_length: 1, rho: 0.1, EI: 0, links: 2, normal: [0, 1, 0]}\n",
     "t.yaml:2:61: beams[0].normal", "does not apply to a planar boom"},
    {"beams:\n  - {name: a, segment_length: 1, rho: 0.1, EI: 0, links: 2, exit: [0, 0, 1]}\n",
     "t.yaml:2:67: beams[0].exit", "in B's b1-b2 plane"},
    {"beams:\n  - {name: a, segment_length: 1, rho: 0.1, links: 2}\n", "t.yaml:2:5: beams[0].EI", "missing required key"},
    {"beams:\n  - {name: a, segment_length: 1, rho: 0.1, EI: 0}\n", "t.yaml:2:5: beams[0].links",
     "required without a deployment"},
    {"beams:\n  - {name: a, segment_length: 1, rho: 0.1, EI: 0, deployment: {law: eq20, start_length: 1, final_length: 3, "
     "v_max: 0.1}}\n", "beams[0].deployment.t_max", "missing required key"},
    {"beams:\n  - {name: a, segment_length: 1, rho: 0.1, EI: 0, links: 2}\nrun: {t_start: 1}\n", "t.yaml:3:7: run.t_start",
     "not restarted"},
    {"beams:\n  - {name: a, segment_length: 1, rho: 0.1, EI: 0, links: 2}\nbase: {dynamics: free, mass: 2, inertia: [1, 1, 1], "
     "torque: {times: [0, 1], values: [[0, 0, 0], [0, 0, 1]]}}\n", "base.torque", "constant loads"},
    {"beams:\n  - {name: a, segment_length: 1, rho: 0.1, EI: 0, links: 2}\ninitial: {q: [0, 0]}\n", "t.yaml:3:1: initial",
     "does not apply to a case with beams:"},
    {"beams:\n  - {name: a, segment_length: 1, rho: 0.1, EI: 0, mass_model: lumped, deployment: {law: constant, mode: "
     "extrude, speed: 0.1, start_length: 1, final_length: 2}}\nbase: {dynamics: free, mass: 2, inertia: [1, 1, 1]}\n",
     "t.yaml:2:63: beams[0].mass_model", "a free base needs distributed mass"},
    {"beam: {segment_length: 1, rho: 0.1, EI: 0, links: 2, name: a}\n", "t.yaml:1:54: beam.name", "does not apply to a single beam"},
};

START_TEST(test_refusals) {
  static bd_case_tree ct;
  char err[ERRLEN] = "";
  const char *text = bad[_i].text;
  int rc = strncmp(text, "beam:", 5) ? bd_case_tree_read_buffer("t.yaml", text, strlen(text), NULL, 0, &ct, err, sizeof err)
                                     : 0;
  if (!strncmp(text, "beam:", 5)) { /* a single beam takes none of a boom's keys */
    bd_spec s;
    rc = bd_case_read_buffer("t.yaml", text, strlen(text), NULL, 0, &s, err, sizeof err);
    bd_spec_free(&s);
  }
  ck_assert_msg(rc == 2, "case %d: status %d", _i, rc);
  ck_assert_msg(strstr(err, bad[_i].where) && strstr(err, bad[_i].says), "case %d: %s", _i, err);
  ck_assert_msg(!strchr(err, '\n'), "one line: %s", err);
}
END_TEST

/* the single-beam reader refuses beams: at its key */
START_TEST(test_single_reader_refuses) {
  bd_spec s;
  char err[ERRLEN];
  ck_assert_int_eq(bd_case_read("cases/spinning_wire_booms.yaml", &s, err, sizeof err), 2);
  ck_assert_msg(strstr(err, "cases/spinning_wire_booms.yaml:") && strstr(err, ": beams: a case of several booms"), "%s",
                err);
  bd_spec_free(&s);
}
END_TEST

int main(void) {
  Suite *su = suite_create("casebeams");
  TCase *tc = tcase_create("reader");
  tcase_add_test(tc, test_shipped_case);
  tcase_add_test(tc, test_spatial_frames);
  tcase_add_test(tc, test_one_end_time);
  tcase_add_test(tc, test_set_by_name);
  tcase_add_test(tc, test_round_trip);
  tcase_add_loop_test(tc, test_refusals, 0, (int)(sizeof bad / sizeof bad[0]));
  tcase_add_test(tc, test_single_reader_refuses);
  suite_add_tcase(su, tc);
  SRunner *sr = srunner_create(su);
  srunner_run_all(sr, CK_NORMAL);
  int nf = srunner_ntests_failed(sr);
  srunner_free(sr);
  return nf == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
