/* A small program against the installed library (make install; then
 *   cc embed.c $(pkg-config --cflags --libs boomdyn) -o embed):
 * a planar beam of 10 links on a spinning base, bent; the order-n
 * accelerations against the dense formulation at that state, then a 20 s run
 * whose energy balance (work of the spin against the energy) must hold. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <boomdyn.h>

int main(void) {
  enum { N = 10 };
  bd_spec s;
  bd_spec_init(&s);
  s.kind = BD_BEAM_PLANAR;
  s.beam.links = N;
  s.beam.L = 0.5;
  s.beam.rho = 0.7;
  s.beam.EI = 250;
  s.rot.kind = BD_ROT_CONSTANT;
  s.rot.omega[2] = 0.5;
  s.nq0 = N;
  s.q0 = malloc(N * sizeof(double));
  for (int k = 0; k < N; k++) s.q0[k] = 0.02 * (k % 3 - 1);
  s.run.t_end = 20;
  s.run.rtol = 1e-10;
  s.run.atol = 1e-12;
  char err[512];
  bd_model *m = bd_model_compile(&s, err, sizeof err);
  bd_spec_free(&s);
  if (!m) { fprintf(stderr, "embed: %s\n", err); return 2; }
  /* one right-hand side two ways */
  double q[N], u[N], a1[N], a2[N], e = 0, sc = 0;
  for (int k = 0; k < N; k++) { q[k] = 0.1 * sin(k + 1.0); u[k] = 0.2 * cos(k + 1.0); }
  bd_instant in;
  bd_instant_fixed(m, 3.0, &in);
  bd_work *ws = bd_work_alloc(N);
  bd_dense *dw = bd_dense_alloc(N);
  if (!ws || !dw || bd_ordern_accel(m, ws, &in, q, u, NULL, a1) || bd_dense_accel(m, dw, &in, q, u, a2)) return 1;
  for (int k = 0; k < N; k++) { e = fmax(e, fabs(a1[k] - a2[k])); sc = fmax(sc, fabs(a2[k])); }
  bd_work_free(ws);
  bd_dense_free(dw);
  /* a run, no files */
  bd_run_opts o;
  memset(&o, 0, sizeof o);
  bd_run_result r;
  int rc = bd_run(m, &o, &r);
  printf("boomdyn %s: order-n vs dense %.2e relative; run %s, %ld steps, work of the spin %.6g J, energy balance "
         "%.2e\n", BD_VERSION, e / sc, r.reason, r.st.steps, r.work_in, r.energy_balance);
  bd_model_free(m);
  return rc || e > 1e-10 * sc || !(r.energy_balance <= 1e-6);
}
