/* libFuzzer harness for the override parser (`make fuzz`): the input is a
 * list of --set KEY=VALUE overrides, one per line (at most 16), applied to one
 * of two small cases held here (the first byte picks it).  Every list must be
 * accepted or refused with a one-line message naming the file. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "boomdyn.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* A chain, or a beam of at most 2000 links (10^6 are legal but slow to build). */
static int small(const bd_spec *s) {
  if (s->kind == BD_CHAIN) return 1;
  double l = s->deploy.law != BD_DEPLOY_NONE ? (s->deploy.start_length > s->deploy.final_length
                                                    ? s->deploy.start_length : s->deploy.final_length)
                                             : 0;
  return s->beam.links <= 2000 && l / s->beam.L <= 2000;
}

static const char beam_case[] =
    "name: fuzz_beam\n"
    "beam:\n"
    "  links: 4\n"
    "  segment_length: 1.0\n"
    "  rho: 0.1\n"
    "  EI: 10\n"
    "  tip: {mass: 0.5}\n"
    "base:\n"
    "  rotation: {type: constant, omega: [0, 0, 0.1]}\n"
    "run: {t_end: 1, output_interval: 0.5, probes: [1.5]}\n"
    "initial:\n"
    "  q: &q [0.1, 0, 0, 0]\n"
    "  u: *q\n";

static const char chain_case[] =
    "chain:\n"
    "  bodies:\n"
    "    - {mass: 1, inertia: [0.1, 0.1, 0.1], r2: [-1, 0, 0], axes: [[0, 0, 1], [0, 1, 0]]}\n"
    "    - {mass: 2, inertia: [[1, 0, 0], [0, 1, 0], [0, 0, 1]], r1: [1, 0, 0], stiffness: 3}\n"
    "run: {t_end: 1}\n";

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size == 0 || size > 8192) return 0;
  const char *base = (data[0] & 1) ? chain_case : beam_case;
  char *text = malloc(size);
  if (!text) return 0;
  memcpy(text, data + 1, size - 1);
  text[size - 1] = 0;
  const char *sets[16];
  int n = 0;
  for (char *p = text; n < 16;) {
    sets[n++] = p;
    char *nl = strchr(p, '\n');
    if (!nl) break;
    *nl = 0;
    p = nl + 1;
  }
  bd_spec s;
  char err[1024];
  int rc = bd_case_read_buffer("fuzz.yaml", base, strlen(base), sets, n, &s, err, sizeof err);
  if (rc != 0 && rc != 2) abort();
  if (rc == 2 && (strncmp(err, "fuzz.yaml", 9) || strchr(err, '\n'))) abort();
  if (rc == 0 && small(&s)) {
    bd_model *m = bd_model_compile(&s, err, sizeof err);
    if (m) {
      if (m->nmax <= 4000) bd_model_validate(m, err, sizeof err, NULL);
      bd_model_free(m);
    }
  }
  bd_spec_free(&s);
  free(text);
  return 0;
}
