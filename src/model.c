/* The compiled model: spec defaults, compilation of a general chain or a
 * discretized beam into one-DOF bodies, beam stiffness (docs/theory.md 2, Eqs. 2, 18). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "boomdyn.h"
#include "hinge.h"
#include "linalg.h"

void bd_spec_init(bd_spec *s) {
  memset(s, 0, sizeof *s);
  s->kind = BD_CHAIN;
  s->beam.EI = -1.0; /* not given */
  s->beam.mass_distributed = 1; /* the defaults: the second-order model (docs/theory.md 5.4) */
  s->rot.omega[2] = 1.0;
  s->anchor_dir[0] = 1.0;
  m3_identity(s->C_NB0);
  s->run.t_end = -1.0; /* required without deployment */
  s->run.output_interval = 1.0;
  s->run.checkpoint_interval = 60.0;
  s->run.snapshots = 9;
  s->run.solver = BD_SOLVER_AUTO;
  s->run.rtol = 1e-8;
  s->run.atol = 1e-10;
  s->run.max_steps = 100000;
  s->run.vtk_interval = -1.0; /* at the output interval */
  s->run.t_start = -1.0;      /* at the deployment's start, or 0 */
}

void bd_spec_free(bd_spec *s) {
  free(s->body);
  free(s->q0);
  free(s->u0);
  free(s->rot.tab_t);
  free(s->rot.tab_w);
  free(s->deploy.tab_t);
  free(s->deploy.tab_v);
  free(s->deploy.tab_l);
  free(s->deploy.tab_ld);
  free(s->deploy.tab_ldd);
  s->deploy.tab_t = s->deploy.tab_v = NULL;
  s->deploy.tab_l = s->deploy.tab_ld = s->deploy.tab_ldd = NULL;
  s->body = NULL;
  s->q0 = s->u0 = NULL;
  s->rot.tab_t = s->rot.tab_w = NULL;
  free(s->free_base.force_t); free(s->free_base.force_v); free(s->free_base.torque_t); free(s->free_base.torque_v);
  s->free_base.force_t = s->free_base.force_v = s->free_base.torque_t = s->free_base.torque_v = NULL;
}

static void *xcalloc(size_t n, size_t sz) { return calloc(n ? n : 1, sz); }

static int model_alloc(bd_model *m, int nmax) {
  m->nmax = nmax;
  m->mass = xcalloc((size_t)nmax, sizeof(double));
  m->inertia = xcalloc(9 * (size_t)nmax, sizeof(double));
  m->r1 = xcalloc(3 * (size_t)nmax, sizeof(double));
  m->r2 = xcalloc(3 * (size_t)nmax, sizeof(double));
  m->axis = xcalloc(3 * (size_t)nmax, sizeof(double));
  m->C0 = xcalloc(9 * (size_t)nmax, sizeof(double));
  m->c0_identity = xcalloc((size_t)nmax, 1);
  m->axcode = xcalloc((size_t)nmax, 1);
  m->inert = xcalloc((size_t)nmax, 1);
  m->noshift = xcalloc((size_t)nmax, 1);
  m->stiff = xcalloc((size_t)nmax, sizeof(double));
  m->damp = xcalloc((size_t)nmax, sizeof(double));
  m->rest = xcalloc((size_t)nmax, sizeof(double));
  m->force = xcalloc(3 * (size_t)nmax, sizeof(double));
  m->torque = xcalloc(3 * (size_t)nmax, sizeof(double));
  m->joint = xcalloc((size_t)nmax, sizeof(int));
  return m->mass && m->inertia && m->r1 && m->r2 && m->axis && m->C0 && m->c0_identity &&
         m->axcode && m->inert && m->noshift &&
         m->stiff && m->damp && m->rest && m->force && m->torque && m->joint;
}

void bd_model_free(bd_model *m) {
  if (!m) return;
  free(m->mass); free(m->inertia); free(m->r1); free(m->r2); free(m->axis);
  free(m->C0); free(m->c0_identity); free(m->axcode); free(m->inert); free(m->noshift); free(m->stiff); free(m->damp); free(m->rest);
  free(m->force); free(m->torque); free(m->joint);
  free(m->rot.tab_t); free(m->rot.tab_w);
  free(m->dep.tab_t); free(m->dep.tab_v); free(m->dep.tab_l); free(m->dep.tab_ld); free(m->dep.tab_ldd);
  free(m->q0); free(m->u0);
  free(m->fb.force_t); free(m->fb.force_v); free(m->fb.torque_t); free(m->fb.torque_v);
  free(m);
}

static int is_identity(const double *C) {
  for (int i = 0; i < 9; i++)
    if (C[i] != ((i % 4 == 0) ? 1.0 : 0.0)) return 0;
  return 1;
}

/* Section properties: I = pi/64 (D^4 - (D-2t)^4), A = pi/4 (D^2 - (D-2t)^2). */
static void section_props(const bd_beam_spec *b, double *I, double *A) {
  double D = b->diameter, Di = b->section == BD_SECTION_TUBE ? D - 2 * b->wall : 0.0;
  *I = M_PI / 64.0 * (D * D * D * D - Di * Di * Di * Di);
  *A = M_PI / 4.0 * (D * D - Di * Di);
}

/* k2 from the tip-load criterion (docs/theory.md 2.2): Eq. (18b); without shear it is
 * 6 n EI / ((3n - 1) L), not the printed Eq. (2b). */
double bd_beam_k2(const bd_model *m, int n) {
  if (m->EI <= 0.0) return 0.0;
  double L = m->L;
  return n * L / (L * L * (3.0 * n - 1.0) / (6.0 * m->EI) + m->shear_flex);
}

/* Stiffness of the root joint (which = 0) or of joint n - 1 (which = 1) at
 * anchor distance d, and its derivative in d.
 * Paper (Eq. 2d): k_n = k2 + (k1 - k2) d / L, joint n - 1 keeps k1.
 * Smooth root (docs/theory.md 5.4), compliances c = 1/k in units L/EI, x = d/L:
 *   c_n     = eps + 3.5 x^2 - 2 x^3                        (n >= 2)
 *   c_{n-1} = 1.5 + x - 3.5 x^2 + 2 x^3
 *   c_1     = 1/3 + 4x/3 - x^2/6 + eps (3x^2 - 2x^3)      (n = 1)
 * The joint born at the exit starts stiff (c = eps) with zero rate, c_n and
 * c_{n-1} join each other and k1 with their slopes at d = 0 and d = L (no
 * corner in the compliance across a link event), and c_n + c_{n-1} =
 * x + 1.5 + eps: the compliance of the material from O to the middle of
 * link n - 1, and the born joint's eps.  Joint n reaches d = L at 1.5 + eps
 * and goes on as joint n - 1 at 1.5: it hands the born joint its eps, with
 * the angle birth() takes from it, so the total compliance and every spring
 * moment are continuous across an extrusion, and (run backwards, with the
 * remap that keeps the links' directions) across a retraction.
 * A prescribed retraction (m->retract_law; eps = BD_DEATH_EPS) uses instead
 *   c_n = eps + x + x^2/2,   c_{n-1} = 1.5 - x^2/2,
 *   c_1 = 1/3 + (7/3 + 2 eps) x - (7/6 + eps) x^2                (n = 1)
 * with the same total and the same values at the events: under a uniform
 * moment its links lie where the continuum's slope puts them, at every d, so
 * the cycle forces no mode (docs/theory.md 5.4, "The retraction law"); its
 * joint dies with the rate the exit gives the material, matched by the remap
 * that keeps the particles' velocities. */
double bd_beam_joint_stiffness_d(const bd_model *m, int n, double d, int which, double *kd) {
  if (kd) *kd = 0.0;
  if (!m->smooth) {
    if (which) return m->k1;
    double k2 = bd_beam_k2(m, n);
    if (kd) *kd = (m->k1 - k2) / m->L;
    return k2 + (m->k1 - k2) * d / m->L;
  }
  if (m->EI <= 0.0) return 0.0; /* a tether: no springs */
  const double L = m->L, x = d / L, e = m->retract_law ? BD_DEATH_EPS : BD_BIRTH_EPS;
  double c, cx; /* compliance in L/EI and its x-derivative */
  if (which && n <= 1) return m->k1;
  if (m->retract_law && n <= 1) {
    c = 1.0 / 3.0 + (7.0 / 3.0 + 2.0 * e) * x - (7.0 / 6.0 + e) * x * x;
    cx = 7.0 / 3.0 + 2.0 * e - (7.0 / 3.0 + 2.0 * e) * x;
  } else if (m->retract_law) {
    if (which) c = 1.5 - 0.5 * x * x, cx = -x;
    else c = e + x + 0.5 * x * x, cx = 1.0 + x;
  } else if (n <= 1) {
    c = 1.0 / 3.0 + 4.0 / 3.0 * x - x * x / 6.0 + e * (3.0 * x * x - 2.0 * x * x * x);
    cx = 4.0 / 3.0 - x / 3.0 + 6.0 * e * (x - x * x);
  } else if (which) {
    c = 1.5 + x - 3.5 * x * x + 2.0 * x * x * x, cx = 1.0 - 7.0 * x + 6.0 * x * x;
  } else {
    c = e + 3.5 * x * x - 2.0 * x * x * x, cx = 7.0 * x - 6.0 * x * x;
  }
  double k = m->EI / (L * c);
  if (kd) *kd = -k * cx / (c * L); /* dk/dd = -(EI/L) c_x / (L c^2) */
  return k;
}

double bd_beam_root_stiffness(const bd_model *m, int n, double d) {
  return bd_beam_joint_stiffness_d(m, n, d, 0, NULL);
}

static int compile_chain(const bd_spec *s, bd_model *m, char *err, size_t errlen) {
  int N = 0;
  for (int b = 0; b < s->nbody; b++) {
    if (s->body[b].ndof < 1 || s->body[b].ndof > BD_MAXHINGE) {
      snprintf(err, errlen, "body %d: hinge DOF %d outside 1..%d", b + 1, s->body[b].ndof, BD_MAXHINGE);
      return -1;
    }
    N += s->body[b].ndof;
  }
  if (N < 1) { snprintf(err, errlen, "chain has no bodies"); return -1; }
  if (!model_alloc(m, N)) { snprintf(err, errlen, "out of memory"); return -1; }
  /* Body specs are tip first; within a spec the hinges are inboard first, so the
   * spec's last hinge carries the body and gets the lowest index. */
  int k = 0;
  for (int b = 0; b < s->nbody; b++) {
    const bd_body_spec *bs = &s->body[b];
    for (int h = bs->ndof - 1; h >= 0; h--, k++) {
      double *ax = &m->axis[3 * k];
      v3_copy(ax, bs->axis[h]);
      double nrm = v3_norm(ax);
      if (!(nrm > 0)) { snprintf(err, errlen, "body %d: zero hinge axis", b + 1); return -1; }
      for (int i = 0; i < 3; i++) ax[i] /= nrm;
      m->stiff[k] = bs->stiffness[h];
      m->damp[k] = bs->damping[h];
      m->rest[k] = bs->rest[h];
      m->joint[k] = b + 1;
      if (h == bs->ndof - 1) { /* the body itself */
        m->mass[k] = bs->mass;
        memcpy(&m->inertia[9 * k], bs->inertia, sizeof bs->inertia);
        v3_copy(&m->r2[3 * k], bs->r2);
        v3_copy(&m->force[3 * k], bs->force);
        v3_copy(&m->torque[3 * k], bs->torque);
      }
      if (h == 0) { /* inboard-most hinge: offset and constant orientation */
        v3_copy(&m->r1[3 * k], bs->r1);
        memcpy(&m->C0[9 * k], bs->C0, sizeof bs->C0);
      } else {
        m3_identity(&m->C0[9 * k]);
      }
    }
  }
  return 0;
}

static int compile_beam(const bd_spec *s, bd_model *m, char *err, size_t errlen) {
  const bd_beam_spec *b = &s->beam;
  int n = b->links;
  if (s->deploy.law != BD_DEPLOY_NONE) {
    /* room for the longest chain the deployment reaches, plus the link that
     * a boundary crossing at the final instant could add */
    double lmax = s->deploy.law == BD_DEPLOY_FEEDBACK ? s->deploy.max_length
                                                      : fmax(s->deploy.start_length, s->deploy.final_length);
    n = (int)ceil(lmax / b->L - 1e-9) + 1;
  }
  if (n < 1 || !(b->L > 0) || !(b->rho > 0)) {
    snprintf(err, errlen, "beam needs links >= 1, segment_length > 0, rho > 0");
    return -1;
  }
  double I = 0, A = 0;
  if (b->section != BD_SECTION_NONE) {
    section_props(b, &I, &A);
    m->I_section = I;
    m->A_section = A;
    m->c_section = 0.5 * b->diameter;
  }
  m->L = b->L;
  m->rho = b->rho;
  m->EI = b->EI >= 0 ? b->EI : b->E * I;
  m->k1 = m->EI / b->L; /* Eq. (2a) */
  if (b->kappa > 0 && b->G > 0) {
    double area = b->area > 0 ? b->area : A;
    if (!(area > 0)) { snprintf(err, errlen, "beam shear needs an area or a section"); return -1; }
    m->shear_flex = 1.0 / (b->kappa * area * b->G);
  }
  m->dpj = s->kind == BD_BEAM_SPATIAL ? 2 : 1;
  m->beta = b->beta;
  m->modes = b->modes > 0 ? b->modes : 3;
  if (m->modes > BD_MAXMODES) { snprintf(err, errlen, "beam.modes %d above %d", m->modes, BD_MAXMODES); return -1; }
  m->nlinks = n;
  int N = n * m->dpj;
  if (!model_alloc(m, N)) { snprintf(err, errlen, "out of memory"); return -1; }
  for (int k = 0; k < N; k++) {
    int j = k / m->dpj + 1;                 /* joint / link number */
    int link = (m->dpj == 1) || (k % 2 == 0); /* spatial: body 2j-1 (index 2j-2) is link j */
    m->joint[k] = j;
    m3_identity(&m->C0[9 * k]);
    m->stiff[k] = m->k1; /* Eq. (2c); the root joint takes bd_instant.kroot */
    m->damp[k] = b->damping;
    /* the body whose hinge is the joint's first (inboard) one; its r1 goes
     * from the inboard link's mass centre to the joint (bd_r1: 0 at the root) */
    int first = (m->dpj == 1) || (k % 2 == 1);
    if (link) {
      m->mass[k] = b->rho * b->L; /* Eq. (1): particle at the outer end */
      if (m->dpj == 1) v3_set(&m->axis[3 * k], 0, 0, 1);
      else v3_set(&m->axis[3 * k], 0, 1, 0); /* out-of-plane: +q turns b1 toward -b3 */
      if (b->mass_distributed) { /* mass centre at mid-link, a slender rod's inertia */
        double J = b->rho * b->L * b->L * b->L / 12.0;
        v3_set(&m->r2[3 * k], -0.5 * b->L, 0, 0);
        m->inertia[9 * k + 4] = m->inertia[9 * k + 8] = J;
      } else {
        v3_set(&m->r2[3 * k], -b->L, 0, 0);
      }
    } else {
      v3_set(&m->axis[3 * k], 0, 0, 1); /* massless intermediate, in-plane hinge */
    }
    if (first && b->mass_distributed) v3_set(&m->r1[3 * k], 0.5 * b->L, 0, 0);
  }
  m->distributed = b->mass_distributed;
  m->tip_mass = b->tip_mass;
  for (int i = 0; i < 3; i++) m->tip_inertia[i] = b->tip_inertia[i];
  /* the smooth root concerns the exit: a beam that deploys (a fixed-length
   * beam keeps the tip-load-exact k2 of Eq. 18b at its root) */
  m->smooth = !b->root_paper && s->deploy.law != BD_DEPLOY_NONE;
  /* a prescribed retraction has no births: its joints follow the law whose
   * chain lies where the continuum's does under a uniform moment (a tether
   * has no springs, and keeps the shift remap) */
  m->retract_law = m->smooth && m->EI > 0 && s->deploy.retract && s->deploy.law != BD_DEPLOY_FEEDBACK;
  if (m->smooth && m->shear_flex > 0) {
    snprintf(err, errlen, "beam.shear needs beam.root_segment: paper (the smooth root has no shear law yet)");
    return -1;
  }
  if (b->mass_distributed) {
    /* link 1 with a tip mass at its outer end: one body, the common mass
     * centre c from hinge 1, the parallel-axis inertia; the tip force acts
     * at the outer end, L - c outboard of that centre (a constant torque in
     * link 1's basis, where the force is given) */
    double mr = b->rho * b->L, mt = b->tip_mass, L = b->L;
    double c = (mr * 0.5 * L + mt * L) / (mr + mt);
    double J = mr * L * L / 12.0 + mr * (c - 0.5 * L) * (c - 0.5 * L) + mt * (L - c) * (L - c);
    m->mass[0] = mr + mt;
    v3_set(&m->r2[0], -c, 0, 0);
    m->inertia[0] = b->tip_inertia[0];
    m->inertia[4] = J + b->tip_inertia[1];
    m->inertia[8] = J + b->tip_inertia[2];
    for (int i = 0; i < 3; i++) m->force[i] = b->tip_force[i];
    double off[3] = {L - c, 0, 0};
    v3_cross(&m->torque[0], off, b->tip_force);
    return 0;
  }
  m->mass[0] += b->tip_mass;
  for (int i = 0; i < 3; i++) m->force[i] = b->tip_force[i];
  for (int i = 0; i < 3; i++) m->inertia[4 * i] = b->tip_inertia[i];
  return 0;
}

/* The 3x3 planar passes apply (ordern_planar.c): every hinge about b3 with
 * C0 = I, r1, r2 in the b1-b2 plane, no inertia products with b3. */
static int planar_eligible(const bd_model *m) {
  for (int k = 0; k < m->nmax; k++) {
    const double *I = &m->inertia[9 * k];
    if (m->axcode[k] != 2 || m->r1[3 * k + 2] != 0 || m->r2[3 * k + 2] != 0) return 0;
    if (I[2] != 0 || I[5] != 0 || I[6] != 0 || I[7] != 0) return 0;
  }
  return 1;
}

/* Does w_B keep one direction in B?  Then the attitude has a closed form. */
static int rotation_axis(const bd_rot_spec *r, double ax[3]) {
  v3_set(ax, 0, 0, 1);
  switch (r->kind) {
  case BD_ROT_NONE: return 1;
  case BD_ROT_CONSTANT: {
    double n = v3_norm(r->omega);
    if (n > 0) for (int i = 0; i < 3; i++) ax[i] = r->omega[i] / n;
    return 1;
  }
  case BD_ROT_SPINUP: v3_copy(ax, r->omega); return 1;
  case BD_ROT_EQ26: {
    double c[3];
    v3_cross(c, r->bias, r->omega);
    v3_copy(ax, r->omega);
    return v3_norm(c) == 0.0;
  }
  case BD_ROT_TABLE: {
    int found = 0;
    for (int i = 0; i < r->ntab; i++) {
      const double *w = &r->tab_w[3 * i];
      double n = v3_norm(w);
      if (n == 0) continue;
      if (!found) { for (int j = 0; j < 3; j++) ax[j] = w[j] / n; found = 1; continue; }
      double c[3];
      v3_cross(c, ax, w);
      if (v3_norm(c) > 1e-12 * n) return 0;
    }
    return 1;
  }
  }
  return 0;
}

/* `auto` and the forced-solver warning (docs/user-guide.md, Solvers).  BDF at orders 3-5
 * is not A-stable: on lightly damped oscillatory joint modes with h w in its
 * unstable lobes it grows them and still reports success (measured:
 * bdf-pgmres on the undamped L = 1.25 m WISP extrusion at rtol 1e-3 gives
 * -41.9 m for -16.34 m).  Capped at order 2 it is A-stable.  Adams is no
 * safer at loose tolerances: there it gives -16.355 m at rtol = atol = 1e-5,
 * -16.90 at 1e-4 and +54.4 at 1e-3, all "successful".  So `auto` picks
 *   - bdf-pgmres when every oscillatory hinge's own mode is damped at 0.62 of
 *     critical or more (cos 51.8 deg: inside the BDF5 stability wedge;
 *     static_tipload: 75x faster than order 2 at its rtol 1e-12);
 *   - otherwise (undamped or lightly damped) bdf2-pgmres at rtol > 1e-5 or
 *     atol > 1e-9 (below), and
 *     at tighter tolerances by the stiffness: Adams' step is bounded by the
 *     fastest joint mode, 2.8 steps per radian of omega_max (the spin-up
 *     cantilever, 80 links: 2.65 million steps in 20 s, omega_max 4.8e4
 *     rad/s), BDF2's is not.  A beam that does not deploy and whose fastest
 *     joint mode is above 1000 rad/s gets bdf2-pgmres (the cantilever:
 *     0.76 s against 51 s at 80 links, omega_max 4.8e4 rad/s; 0.33 s against
 *     1.4 s at 20 links, 2.1e3 rad/s; at 10 links, 748 rad/s, Adams 0.34 s
 *     and BDF2 0.25 s).  The rule does not depend on the run's span, so a
 *     restart (run.t_start) or a longer t_end keeps the solver.  A
 *     deployment keeps Adams: its link events restart the solver every L/v,
 *     its response keeps Adams' steps near their accuracy limit, and BDF2 at
 *     the case's tight tolerance takes many more (WISP extrusion at rtol
 *     1e-9: Adams 0.5 s and 6.6 s at L = 5 and 2.5 m, BDF2 4.6 s and 47 s);
 *     so does a slow fixed beam (the 150 m spin-up, 17.5 rad/s: BDF2 at
 *     rtol 1e-8 is 2.5e-3 m off at 417 s where Adams is 5e-6 m off).
 * omega_max: a beam's zig-zag mode, sqrt(48 k1 / (rho L^3)) with rod links,
 * sqrt(16 k1 / (rho L^3)) with particles (boomdyn modes: 7617 Hz and
 * 4399 Hz for the cantilever at 80 links, the formula 7620 and 4401 Hz); a
 * chain's fastest hinge, sqrt(k / I).
 * Adams also needs atol <= 1e-9: an undamped joint mode it does not resolve
 * grows until its local error reaches the tolerance, and its error estimate
 * is smaller than the mode by (h w)^(q+1), so the mode settles far above atol
 * (measured on the WISP retraction, default model, l >= 50 m, against
 * rtol 1e-11: at rtol = atol = 1e-6 and L = 2.5 m the rates carry a zig-zag
 * of up to 6e-3 rad/s (5e-5 physical) before the first event, the first event's
 * energy jump is +0.25 J for -0.003 J, the tip at 133 m 26.75 m for 25.56
 * and the largest base force 31.4 N for 1.85, with the energy balance at
 * 2e-5, under its warning; at rtol 1e-5 the largest base force is 1.2% off
 * with atol 1e-8 at L = 2.5 m but 49% off at L = 1.25 m, 0.6% off with
 * atol 1e-9, and 1.2% off at L = 0.625 m; docs/user-guide.md).  The error BDF2 makes at a loose
 * tolerance follows the tolerance instead (0.05% in that tip at
 * rtol = atol = 1e-6).
 * A forced BDF of order up to 5 where some hinge's mode is damped below 0.62,
 * or a forced Adams at rtol > 1e-5 or atol > 1e-9 there, gets a warning. */
static void solver_choice(bd_model *m, int is_auto) {
  int damped = m->beta > 0, oscill = 0;
  double zeta_min = INFINITY, wmax = 0;
  for (int k = 0; k < m->nmax; k++) {
    damped |= m->damp[k] > 0;
    double kk = m->stiff[k];
    if (!(kk > 0)) continue;
    /* the hinge's own mode: inertia of the link outboard of it about the hinge */
    double I = 0;
    if (m->dpj) I = m->rho * m->L * m->L * m->L;
    else {
      const double *r = &m->r2[3 * k];
      I = m->mass[k] * (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]) + m->inertia[9 * k] + m->inertia[9 * k + 4] +
          m->inertia[9 * k + 8];
    }
    if (!(I > 0)) continue;
    oscill = 1;
    double w = m->dpj ? 2 * sqrt(kk / I) : sqrt(kk / I);
    double zeta = (m->damp[k] + m->beta * kk) * w / (2 * kk);
    if (zeta < zeta_min) zeta_min = zeta;
    double wz = m->dpj ? sqrt((m->distributed ? 48.0 : 16.0) * kk / I) : w;
    if (wz > wmax) wmax = wz;
  }
  const double adams_rtol_max = 1e-5, adams_atol_max = 1e-9, stiff_wmax = 1000.0;
  const int loose = m->run.rtol > adams_rtol_max || m->run.atol > adams_atol_max;
  m->omega_max = wmax;
  if (is_auto) {
    if (damped && !(oscill && zeta_min < 0.62)) m->run.solver = BD_SOLVER_BDF_PGMRES;
    else if (oscill && loose) m->run.solver = BD_SOLVER_BDF2_PGMRES;
    else if (oscill && !m->deploying && wmax > stiff_wmax) m->run.solver = BD_SOLVER_BDF2_PGMRES;
    else m->run.solver = BD_SOLVER_ADAMS;
  }
  int high_order_bdf = m->run.solver == BD_SOLVER_BDF_DENSE || m->run.solver == BD_SOLVER_BDF_GMRES ||
                       m->run.solver == BD_SOLVER_BDF_PGMRES;
  if (high_order_bdf && oscill && zeta_min < 0.62)
    snprintf(m->warning, sizeof m->warning,
             "solver %s: BDF orders 3-5 are unstable on oscillatory joint modes damped below 0.62 of critical "
             "(here %.2g): the result may be wrong without a solver failure; use bdf2-pgmres or adams",
             bd_solver_name(m->run.solver), zeta_min);
  if (m->run.solver == BD_SOLVER_ADAMS && oscill && zeta_min < 0.62 && loose)
    snprintf(m->warning, sizeof m->warning,
             "solver adams at rtol %g, atol %g (above %g or %g): Adams is unstable on lightly damped oscillatory "
             "joint modes at loose tolerances (measured: +54 m for -16.3 m at rtol 1e-3; a 31.4 N base force for "
             "1.85 N at rtol = atol = 1e-6): the result may be wrong without a solver failure; use bdf2-pgmres or "
             "rtol <= %g and atol <= %g", m->run.rtol, m->run.atol, adams_rtol_max, adams_atol_max, adams_rtol_max,
             adams_atol_max);
}

bd_model *bd_model_compile(const bd_spec *s, char *err, size_t errlen) {
  bd_model *m = calloc(1, sizeof *m);
  if (!m) { snprintf(err, errlen, "out of memory"); return NULL; }
  m->kind = s->kind;
  snprintf(m->name, sizeof m->name, "%s", s->name);
  int rc = s->kind == BD_CHAIN ? compile_chain(s, m, err, errlen) : compile_beam(s, m, err, errlen);
  if (rc) { bd_model_free(m); return NULL; }
  for (int k = 0; k < m->nmax; k++) {
    const double *a = &m->axis[3 * k];
    m->c0_identity[k] = (unsigned char)is_identity(&m->C0[9 * k]);
    m->axcode[k] = -1;
    for (int c = 0; c < 3 && m->c0_identity[k]; c++)
      if (a[c] == 1.0 && a[(c + 1) % 3] == 0.0 && a[(c + 2) % 3] == 0.0) m->axcode[k] = (signed char)c;
    int inert = m->mass[k] == 0.0;
    for (int i = 0; i < 9; i++) inert &= m->inertia[9 * k + i] == 0.0;
    for (int i = 0; i < 3; i++) inert &= m->force[3 * k + i] == 0.0 && m->torque[3 * k + i] == 0.0;
    m->inert[k] = (unsigned char)inert;
    int ns = 1;
    for (int i = 0; i < 3; i++) ns &= m->r1[3 * k + i] == 0.0 && m->r2[3 * k + i] == 0.0;
    m->noshift[k] = (unsigned char)ns;
  }
  m->planar = planar_eligible(m);
  m->planar_loads = m->planar;
  m->planar_kin = m->planar;
  for (int k = 0; k < m->nmax && m->planar_kin; k++) {
    static const double b3[3] = {0.0, 0.0, 1.0}, I[9] = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
    m->planar_kin = !memcmp(&m->axis[3 * k], b3, sizeof b3) && !memcmp(&m->C0[9 * k], I, sizeof I);
  }
  m->axes = 1;
  for (int k = 0; k < m->nmax; k++) m->axes &= m->axcode[k] >= 0;
  for (int k = 0; k < m->nmax; k++)
    if (m->force[3 * k + 2] != 0 || m->torque[3 * k] != 0 || m->torque[3 * k + 1] != 0) m->planar_loads = 0;
  m->rot = s->rot;
  m->rot.tab_t = m->rot.tab_w = NULL;
  if (s->rot.kind == BD_ROT_TABLE) {
    if (s->rot.ntab < 2) { snprintf(err, errlen, "rotation table needs >= 2 samples"); bd_model_free(m); return NULL; }
    m->rot.tab_t = malloc((size_t)s->rot.ntab * sizeof(double));
    m->rot.tab_w = malloc(3 * (size_t)s->rot.ntab * sizeof(double));
    if (!m->rot.tab_t || !m->rot.tab_w) { snprintf(err, errlen, "out of memory"); bd_model_free(m); return NULL; }
    memcpy(m->rot.tab_t, s->rot.tab_t, (size_t)s->rot.ntab * sizeof(double));
    memcpy(m->rot.tab_w, s->rot.tab_w, 3 * (size_t)s->rot.ntab * sizeof(double));
  }
  m->trans = s->trans;
  v3_copy(m->anchor_dir, s->anchor_dir);
  double en = v3_norm(m->anchor_dir);
  if (!(en > 0)) { snprintf(err, errlen, "anchor direction is zero"); bd_model_free(m); return NULL; }
  for (int i = 0; i < 3; i++) m->anchor_dir[i] /= en;
  m->anchor_d = s->anchor_d;
  v3_copy(m->gravity, s->gravity);
  memcpy(m->C_NB0, s->C_NB0, sizeof m->C_NB0);
  m->gravity_on = v3_norm(s->gravity) > 0;
  m->rot_fixed_axis = rotation_axis(&s->rot, m->rot_axis);
  if (m->dpj && (m->anchor_dir[0] != 1.0 || m->anchor_dir[1] != 0.0 || m->anchor_dir[2] != 0.0)) {
    snprintf(err, errlen, "a beam is extruded along b1: base.anchor.direction must be [1, 0, 0]");
    bd_model_free(m);
    return NULL;
  }
  /* deployment and run */
  m->run = s->run;
  m->dep = s->deploy;
  m->dep.tab_t = m->dep.tab_v = NULL;
  m->dep.tab_l = m->dep.tab_ld = m->dep.tab_ldd = NULL;
  if (s->deploy.law != BD_DEPLOY_NONE) {
    if (!m->dpj) { snprintf(err, errlen, "deployment needs a beam"); bd_model_free(m); return NULL; }
    if (s->deploy.law == BD_DEPLOY_TABLE) {
      size_t nt = (size_t)s->deploy.ntab;
      m->dep.tab_t = malloc(nt * sizeof(double));
      m->dep.tab_v = malloc(nt * sizeof(double));
      if (!m->dep.tab_t || !m->dep.tab_v) { snprintf(err, errlen, "out of memory"); bd_model_free(m); return NULL; }
      memcpy(m->dep.tab_t, s->deploy.tab_t, nt * sizeof(double));
      memcpy(m->dep.tab_v, s->deploy.tab_v, nt * sizeof(double));
    }
    if (s->deploy.law == BD_DEPLOY_PROFILE && s->deploy.ntab > 0) { /* bd_deploy_setup checks the samples */
      const bd_deploy_spec *d = &s->deploy;
      const double *src[4] = {d->tab_t, d->tab_l, d->tab_ld, d->tab_ldd};
      double **dst[4] = {&m->dep.tab_t, &m->dep.tab_l, &m->dep.tab_ld, &m->dep.tab_ldd};
      size_t nb = (size_t)d->ntab * sizeof(double);
      for (int k = 0; k < 4; k++) {
        if (!src[k]) continue;
        if (!(*dst[k] = malloc(nb))) { snprintf(err, errlen, "out of memory"); bd_model_free(m); return NULL; }
        memcpy(*dst[k], src[k], nb);
      }
    }
    m->deploying = 1;
    m->feedback = s->deploy.law == BD_DEPLOY_FEEDBACK;
    if (bd_deploy_setup(m, err, errlen)) { bd_model_free(m); return NULL; }
  }
  m->ctl = s->control;
  m->controlled = m->dpj && (m->feedback || s->control.thruster || s->control.plugin);
  if (!m->dpj && (s->control.thruster || s->control.plugin || s->control.law)) {
    snprintf(err, errlen, "control needs a beam");
    bd_model_free(m);
    return NULL;
  }
  m->t_end = s->run.t_end;
  if (m->t_end < 0 && m->deploying && !m->feedback) m->t_end = m->t_stop + s->run.hold;
  m->t_run = s->run.t_start >= 0 ? fmax(s->run.t_start, m->t_start) : m->t_start;
  solver_choice(m, s->run.solver == BD_SOLVER_AUTO);
  /* initial state, zero-padded to the largest chain */
  m->q0 = calloc((size_t)m->nmax, sizeof(double));
  m->u0 = calloc((size_t)m->nmax, sizeof(double));
  if (!m->q0 || !m->u0) { snprintf(err, errlen, "out of memory"); bd_model_free(m); return NULL; }
  m->nref = s->nref;
  memcpy(m->ref, s->ref, sizeof m->ref);
  m->nq0 = s->nq0;
  m->nu0 = s->nu0;
  memcpy(m->state_file, s->state_file, sizeof m->state_file);
  for (int k = 0; k < s->nq0 && k < m->nmax; k++) m->q0[k] = s->q0[k];
  for (int k = 0; k < s->nu0 && k < m->nmax; k++) m->u0[k] = s->u0[k];
  if (m->gravity_on && !m->rot_fixed_axis && !s->free_base.on) {
    snprintf(err, errlen, "gravity needs a base rotation about a fixed axis (the attitude of B is then in closed form)");
    bd_model_free(m);
    return NULL;
  }
  if (s->free_base.on && bd_freebase_compile(m, s, err, errlen)) { bd_model_free(m); return NULL; }
  return m;
}

const char *bd_solver_name(bd_solver_kind k) {
  static const char *names[] = {"bdf-dense", "bdf-gmres", "bdf-pgmres", "adams", "auto", "bdf2-pgmres",
                                "esdirk3-pgmres"};
  return (unsigned)k < sizeof names / sizeof names[0] ? names[k] : "?";
}

double bd_hinge_torque(const bd_model *m, const bd_instant *in, int k, double q, double u) {
  return hinge_torque(m, in, k, q, u);
}

void bd_model_print(const bd_model *m, const bd_instant *in, FILE *out) {
  static const char *kinds[] = {"chain", "planar beam", "spatial beam"};
  double mt = 0;
  for (int k = 0; k < in->N; k++) mt += m->mass[k];
  fprintf(out, "model: %s\nkind: %s\n", m->name, kinds[m->kind]);
  if (m->dpj) {
    fprintf(out, "links n: %d\nsegment length L: %.9g m\nmass per length: %.9g kg/m\nEI: %.9g N m^2\n",
            in->n, m->L, m->rho, m->EI);
    fprintf(out, "k1 = EI/L: %.9g N m/rad\nk2 (derived, Eq. 18b): %.9g N m/rad\n", m->k1, bd_beam_k2(m, in->n));
    if (m->shear_flex > 0) fprintf(out, "shear flexibility 1/(kappa A G): %.9g 1/N\n", m->shear_flex);
    fprintf(out, "mass model: %s; root segment: %s\n", m->distributed ? "distributed" : "lumped",
            !m->deploying ? "fixed length (the root spring k2 of Eq. 18b)"
            : m->smooth   ? "smooth (OA carries rho d; the exiting joint grows compliant; loads at O)"
                          : "paper (OA massless; Eq. 2d; loads at the root hinge)");
    fprintf(out, "d: %.9g m  d': %.9g m/s  d'': %.9g m/s^2\nroot stiffness k_n (%s): %.9g N m/rad\n",
            in->d, in->dd, in->ddd, m->smooth ? "smooth root" : "Eq. 2d", in->kroot);
    if (m->smooth && in->n > 1) fprintf(out, "joint n-1 stiffness: %.9g N m/rad\n", in->knext);
    fprintf(out, "length: %.9g m\n", in->n * m->L + in->d);
  }
  if (m->deploying) {
    static const char *laws[] = {"none", "eq20", "eq21", "constant", "table", "feedback", "profile"};
    if (m->feedback) {
      static const char *ctl[] = {"plugin", "rate", "tension"};
      fprintf(out, "deployment: feedback (%s law), from %.9g m at %.9g m/s, within [%.9g, %.9g] m\n",
              ctl[m->ctl.law], m->dep.start_length, m->dep.start_rate, m->dep.min_length, m->dep.max_length);
    } else {
      fprintf(out, "deployment: %s, %s from %.9g m to %.9g m\n", laws[m->dep.law], m->dep.retract ? "retract" : "extrude",
              m->dep.start_length, m->dep.final_length);
      fprintf(out, "deployment starts: %.9g s at %.6g m/s; motion stops: %.9g s at %.9g m, from %.6g m/s; links %d -> %d\n",
              m->t_start, fabs(m->ld_start), m->t_stop, m->l_stop, fabs(m->ld_stop), bd_deploy_initial_links(m),
              bd_deploy_final_links(m));
    }
  }
  if (m->ctl.thruster)
    fprintf(out, "tip thruster: PD kp %.9g N/m, kd %.9g N s/m, |F| <= %.9g N\n", m->ctl.kp, m->ctl.kd,
            m->ctl.max_force > 0 ? m->ctl.max_force : INFINITY);
  if (m->ctl.plugin) {
    fprintf(out, "controller: %s from %s (%d parameters)\n", m->ctl.plugin_symbol, m->ctl.plugin_path, m->ctl.nparam);
  }
  if (m->omega_max > 0)
    fprintf(out, "fastest joint mode (estimate): %.6g rad/s\n", m->omega_max);
  fprintf(out, "tolerances: rtol %.9g atol %.9g\n", m->run.rtol, m->run.atol);
  if (m->t_end >= 0) fprintf(out, "run ends: %.9g s; solver: %s\n", m->t_end, bd_solver_name(m->run.solver));
  else fprintf(out, "run ends: (run.t_end not given); solver: %s\n", bd_solver_name(m->run.solver));
  fprintf(out, "bodies N (DOF): %d\ntotal mass: %.9g kg\n", in->N, mt);
  fprintf(out, "%5s %5s %12s %24s %14s %12s\n", "body", "joint", "mass", "axis", "stiffness", "damping");
  for (int k = 0; k < in->N; k++) {
    const double *a = &m->axis[3 * k];
    double kk = bd_joint_stiffness(m, in, k);
    fprintf(out, "%5d %5d %12.6g  [%6.3f %6.3f %6.3f] %14.6g %12.6g\n", k + 1, m->joint[k], m->mass[k],
            a[0], a[1], a[2], kk, m->damp[k]);
  }
}
