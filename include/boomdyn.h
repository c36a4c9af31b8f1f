/* boomdyn: order-n dynamics of a beam extruded from / retracted into a base in
 * prescribed motion (A. K. Banerjee, JGCD 1991).  Public API.
 *
 * Conventions (docs/theory.md 1):
 *   bodies k = 1 (tip) ... N (root), stored at index k-1; body N is hinged to the
 *   base B at the anchor A.  State y = [q_1..q_N, u_1..u_N].  All vectors of a body
 *   are in its own basis; matrices are row-major 3x3 (C[3*r + c]).
 *   C_ik = C0_k * R(lambda_k, q_k) maps k-components to i-components (Eq. 3).
 *   SI units throughout.
 *
 * Layout follows MuJoCo's split: an immutable compiled model (bd_model) built
 * once from a case specification (bd_spec), plain functions over it, and a
 * workspace (bd_work, bd_dense) preallocated for the largest chain the run can
 * reach.  No global mutable state.
 */
#ifndef BOOMDYN_H
#define BOOMDYN_H

#include <signal.h>
#include <stddef.h>
#include <stdio.h>

#define BD_VERSION "0.1.0"
#define BD_MAXHINGE 3 /* DOF of one multi-DOF hinge in a general chain */

/* ------------------------------------------------------------------ spec --- */
/* What a case file says, before compilation.  The case reader fills it
 * (bd_case_read, src/casebuild.c); tests and programs may fill it directly.
 * bd_spec_init() sets every default. */

typedef enum { BD_CHAIN = 0, BD_BEAM_PLANAR = 1, BD_BEAM_SPATIAL = 2 } bd_kind;

typedef struct bd_body_spec {
  double mass;           /* kg, >= 0 */
  double inertia[9];     /* central inertia, body basis, kg m^2 */
  double r1[3];          /* inboard mass centre i* -> hinge, inboard basis (root: A -> hinge, B basis) */
  double r2[3];          /* own mass centre k* -> hinge, own basis */
  double C0[9];          /* constant part of C_ik (applied at the inboard-most hinge) */
  int ndof;              /* 1..BD_MAXHINGE one-DOF hinges in series, inboard first */
  double axis[BD_MAXHINGE][3];      /* unit axes, body basis at zero angles */
  double stiffness[BD_MAXHINGE];    /* N m/rad */
  double damping[BD_MAXHINGE];      /* N m s/rad */
  double rest[BD_MAXHINGE];         /* spring rest angle, rad */
  double force[3], torque[3];       /* constant, body-fixed, at k*, body basis */
} bd_body_spec;

typedef enum { BD_SECTION_NONE = 0, BD_SECTION_TUBE, BD_SECTION_SOLID } bd_section_kind;

typedef struct bd_beam_spec {
  int links;             /* n, links out (fixed-length runs; deployment start) */
  double L;              /* segment length, m */
  double rho;            /* mass per length, kg/m */
  double EI;             /* flexural rigidity, N m^2 (0 = tether); < 0: from E and section */
  double E;              /* Young's modulus, Pa (used when EI < 0) */
  bd_section_kind section;
  double diameter, wall; /* section: outer diameter, wall thickness (tube), m */
  double kappa, G, area; /* shear (Eq. 18): shape factor, shear modulus, area (0: from section) */
  double damping;        /* hinge damping per DOF, N m s/rad */
  double beta;           /* stiffness-proportional damping, s: c_j += beta k_j (Rayleigh) */
  double tip_mass;       /* extra mass at particle 1, kg */
  double tip_inertia[3]; /* its central principal inertia (b1, b2, b3 of link 1), kg m^2 */
  double tip_force[3];   /* constant force on the tip, link 1's basis (a follower load), N */
  int mass_distributed;  /* beam.mass_model: 0 lumped (the paper's particle at each link's
                          * outer end), 1 distributed (mass centre at mid-link, rho L^3/12; the default) */
  int root_paper;        /* beam.root_segment: 0 smooth (the default: OA carries rho d, the exiting
                          * link's compliance grows from zero, loads at the exit O; docs/theory.md 5.4),
                          * 1 paper (OA massless, the root spring of Eq. 2d, loads at the root hinge) */
  int modes;             /* --method modal: shape functions per field (Eq. 17), 1..BD_MAXMODES, 0: 3 */
} bd_beam_spec;

#define BD_MAXMODES 8    /* monomials [x/L]^i beyond this make the modal mass matrix singular in double */

typedef enum {
  BD_ROT_NONE = 0, BD_ROT_CONSTANT, BD_ROT_SPINUP, BD_ROT_EQ26, BD_ROT_TABLE
} bd_rot_kind;

typedef struct bd_rot_spec {
  bd_rot_kind kind;
  double omega[3];       /* constant: w_B; spinup/eq26: unit axis (b3 default) */
  double omega0, omega1; /* spinup: start and final rate, rad/s; eq26: omega1 final */
  double t0, t1;         /* spinup: ramp start and end; eq26: t1 = duration (600 s) */
  double bias[3];        /* eq26: constant part (0.001 b1 in the paper) */
  int ntab;              /* table: samples */
  double *tab_t;         /* ntab times, strictly increasing */
  double *tab_w;         /* 3*ntab angular velocities, B basis */
} bd_rot_spec;

typedef enum { BD_TRANS_NONE = 0, BD_TRANS_SINE } bd_trans_kind;

typedef struct bd_trans_spec {
  bd_trans_kind kind;
  double direction[3];   /* unit, B basis */
  double amplitude;      /* m: displacement A sin(2 pi f t + phase) */
  double frequency;      /* Hz */
  double phase;          /* rad */
} bd_trans_spec;

typedef enum {
  BD_DEPLOY_NONE = 0, BD_DEPLOY_EQ20, BD_DEPLOY_EQ21, BD_DEPLOY_CONSTANT, BD_DEPLOY_TABLE,
  BD_DEPLOY_FEEDBACK, /* l, l' integrated with the state, l'' from a control law (docs/theory.md 12.1) */
  BD_DEPLOY_PROFILE
} bd_deploy_law;

/* Prescribed deployment (docs/theory.md 5): the deployed length l(t) = n L + d moves
 * monotonically from start_length toward final_length, then holds.  Speeds are
 * magnitudes; `retract` gives the sense. */
typedef struct bd_deploy_spec {
  bd_deploy_law law;
  int retract;           /* 0: extrusion (l grows), 1: retraction */
  double start_length;   /* l at the start of the run, m (>= L) */
  double final_length;   /* l where the motion stops and holds, m (>= L) */
  double v_max, t_max;   /* eq20 / eq21 (paper's Eqs. 20, 21), m/s and s */
  int has_clock_zero;    /* eq20/21: the law's clock t = 0 is when l was ... */
  double clock_zero_length; /* ... this length (the run starts later, when l = start) */
  double speed;          /* constant: |l'|, m/s */
  int ntab;              /* table: |l'| piecewise-linear in t; profile: samples */
  double *tab_t, *tab_v; /* times (strictly increasing, s) and speeds (>= 0, m/s) */
  /* feedback: l(t_run) = start_length, l'(t_run) = start_rate; the run fails
   * when l leaves [min_length, max_length] (the mechanism's stroke) */
  double start_rate;     /* m/s, signed */
  double min_length, max_length; /* m */
  /* profile: l(t) the Hermite interpolant of (l, l', l'') at the times tab_t
   * (quintic; cubic in (l, l') when tab_ldd is NULL).  start_length must be
   * tab_l[0], final_length tab_l[ntab - 1], retract = final < start (the
   * case reader sets them so); the motion runs from tab_t[0] to tab_t[ntab - 1]. */
  double *tab_l, *tab_ld, *tab_ldd; /* m, m/s, m/s^2 (signed) */
} bd_deploy_spec;

/* Control (docs/theory.md 12): the l'' law of a feedback deployment,
 * a tip thruster, or a user controller loaded from a shared library. */
typedef enum { BD_CTL_NONE = 0, BD_CTL_RATE, BD_CTL_TENSION } bd_ctl_law;

#define BD_MAXPARAM 16
#define BD_PLUGIN_PATHMAX 1024

typedef struct bd_control_spec {
  bd_ctl_law law;        /* control.deployment.type (needs deployment.law feedback) */
  double target_length;  /* m */
  double length_gain;    /* rate: 1/s (v_cmd = -k_l (l - target)); tension: N/m */
  double rate_gain;      /* rate: 1/s (l'' = k_v (v_cmd - l')); tension: N s/m */
  double rate_limit;     /* |l'| limit, m/s (0: none) */
  double accel_limit;    /* |l''| limit, m/s^2 (0: none) */
  double limit_gain;     /* tension: 1/s, how hard l'' pulls l' back inside rate_limit */
  int thruster;          /* control.thruster: PD law on the tip's transverse motion */
  double kp, kd;         /* N/m, N s/m */
  double max_force;      /* N, the thrust's magnitude limit (0: none) */
  int plugin;            /* control.plugin: l'' and the tip force from a user function */
  char plugin_path[BD_PLUGIN_PATHMAX];
  char plugin_symbol[128];
  int nparam;
  double param[BD_MAXPARAM]; /* control.plugin.params, passed to the function */
} bd_control_spec;

/* What a user controller sees (read-only) and returns (docs/theory.md 12.4).
 * Called at every right-hand-side evaluation, so it must be a pure function
 * of the view: no state of its own between calls. */
typedef struct bd_control_view {
  double t;              /* s */
  double l, ld;          /* deployed length and its rate, m, m/s */
  int n, N;              /* links out; bodies = the length of q and u */
  const double *q, *u;   /* joint angles (rad) and rates (rad/s), tip first */
  double L;              /* segment length, m */
  double tip[3];         /* the tip (link 1's outer end) from O, B basis, m */
  double tip_vel[3];     /* its velocity relative to B, B basis, m/s */
  double w[3];           /* w_B, B basis, rad/s */
  /* the axial force the mechanism applies at A along e (N; < 0: tension) is
   * affine in l'': axial = axial0 + axial_per_ldd l'' (without thrust) */
  double axial0, axial_per_ldd;
  double root_moment[3]; /* moment B applies at the root hinge, B basis, N m (l'' = 0, no thrust) */
  int nparam;
  const double *param;   /* control.plugin.params */
  /* A free base (base.dynamics: free, docs/theory.md 13.10); all zero on a
   * prescribed one.  axial0 and root_moment are then those of B's motion
   * with base.torque and base.force alone (no command), axial_per_ldd 0. */
  int free_base;         /* 1 planar, 2 spatial, 0 prescribed base */
  double base_att[4];    /* planar: (angle about b3 from the start, 0, 0, 0), rad; spatial: the unit
                          * quaternion (scalar first) of B's rotation from base.attitude (history's columns) */
  double base_C[9];      /* C_NB (maps B to N components), row-major */
  double base_pos[3];    /* O from N's origin, N basis, m */
  double base_vel[3];    /* O's velocity, N basis, m/s (w above is w_B, B basis) */
} bd_control_view;

typedef struct bd_control_cmd {
  double ldd;            /* l'', m/s^2 (used with deployment.law feedback) */
  double tip_force[3];   /* thrust at the tip, B basis, N (0 on a free base: not supported there yet) */
  char message[128];     /* why, when the function returns nonzero */
  /* A free base: loads on B added to base.torque and base.force (B basis;
   * the force acts at B's mass centre base.com, as base.force) */
  double base_torque[3]; /* N m */
  double base_force[3];  /* N */
} bd_control_cmd;

/* The function a plugin exports (control.plugin.symbol): 0, or nonzero with
 * cmd->message set to end the run (exit 1).  The view's arrays are copies
 * made for this call: what a controller writes there reaches nothing. */
typedef int (*bd_controller_fn)(const bd_control_view *v, bd_control_cmd *cmd);

/* The plugin ABI: a plugin states the version of this interface it was built
 * against by putting BD_PLUGIN_ABI_EXPORT; in one of its files (it defines
 * the symbol boomdyn_plugin_abi).  A library without it, or of another
 * version, is refused at load (the run ends with exit 1 and the reason). */
#define BD_PLUGIN_ABI 2 /* 2: the free base's state in the view, its loads in the command */
#define BD_PLUGIN_ABI_EXPORT const int boomdyn_plugin_abi = BD_PLUGIN_ABI

typedef enum {
  BD_SOLVER_BDF_DENSE = 0, BD_SOLVER_BDF_GMRES, BD_SOLVER_BDF_PGMRES, BD_SOLVER_ADAMS,
  BD_SOLVER_AUTO, /* resolved at compile: bdf-pgmres when every hinge mode is damped >= 0.62,
                   * else adams at rtol <= 1e-5, bdf2-pgmres above (docs/user-guide.md, Solvers) */
  BD_SOLVER_BDF2_PGMRES, /* bdf-pgmres with the order capped at 2: A-stable (docs/user-guide.md, Solvers) */
  BD_SOLVER_ESDIRK3_PGMRES /* ARKStep ESDIRK3(2) (ESDIRK324L2SA, L-stable), GMRES + the order-n preconditioner */
} bd_solver_kind;

/* The case-file name of a solver ("bdf-dense", ..., "auto"). */
const char *bd_solver_name(bd_solver_kind k);

#define BD_MAXPROBE 16
#define BD_MAXREF 8

/* A value the case is compared with (a paper's figure): `reference:` in the
 * case file; summary.json reports the run's value there and the difference. */
typedef enum { BD_REF_TIP_Y = 0, BD_REF_TIP_Z, BD_REF_TIP_DEFLECTION, BD_REF_ROOT_MOMENT } bd_ref_quantity;
typedef struct bd_reference {
  bd_ref_quantity quantity;
  int at_length;         /* 1: where the deployed length first crosses `at`; 0: at the time `at` */
  double at, value;      /* m or s; the reference value (SI) */
  double band;           /* relative band the run should fall in (0: none given) */
  char source[64];       /* where the value comes from */
} bd_reference;

/* How to run: solver, tolerances, outputs. */
typedef struct bd_run_spec {
  double t_end;          /* end time, s; < 0: the end of deployment + hold */
  double hold;           /* s held at the final length when t_end < 0 */
  double output_interval;/* s between history rows (exact sample times) */
  bd_solver_kind solver;
  double rtol, atol;     /* CVODE tolerances */
  double max_step;       /* s, 0: no limit */
  long max_steps;        /* per output interval, CVodeSetMaxNumSteps */
  int nprobe;
  double probe[BD_MAXPROBE]; /* material points, m from the tip (p50_y for 50 m) */
  double vtk_interval;   /* s between ParaView frames (beams); < 0: the output interval, 0: none */
  int frequencies;       /* beams: K > 0 writes frequencies.csv, the K lowest natural frequencies at each row */
  double t_start;        /* s; >= 0: start the run here (a restart), the state given for this instant;
                            < 0: at the start of the deployment, or 0 */
  int snapshots;         /* beams: evenly spaced snapshots of the shape in shapes.csv over the run (0: none) */
  double checkpoint_interval; /* wall-clock s between checkpoints of boomdyn run (the files so far under
                            their final names, summary.json "running", restart.yaml); 0: none */
} bd_run_spec;

/* A free-floating base (base.dynamics: free; docs/theory.md 13): B is a rigid
 * body whose motion the beam answers.  mass, inertia (about com) and com (from
 * O, B basis) are B's with the material stowed in it when the deployed length
 * is deploy.start_length; that material sits at the exit O, so B's first
 * moment and inertia about O stay what they are as it leaves (or comes back).
 * force (at com) and torque are applied on B, B basis: constant, or tables
 * (ntab samples, piecewise linear in t, held outside). */
typedef struct bd_base_free_spec {
  int on;                /* base.dynamics: 0 prescribed (the default), 1 free */
  double mass;           /* kg */
  double inertia[9];     /* central, B basis, kg m^2 */
  double com[3];         /* m, from O, B basis */
  double force[3], torque[3];        /* N, N m, B basis */
  int nforce, ntorque;               /* table samples (0: the constants) */
  double *force_t, *force_v;         /* nforce times, 3 nforce values */
  double *torque_t, *torque_v;
  double omega0[3];      /* initial w_B, B basis, rad/s (the attitude: C_NB0) */
  double v0[3];          /* initial velocity of O in N, B basis, m/s */
  double r0[3];          /* initial position of O in N, N basis, m */
  int nstate;            /* base.initial.state given (a restart's): 6 planar, 13 spatial; else 0 */
  double state[13];      /* B's state xb as the solver holds it (docs/theory.md 13.5), in place of omega0, v0, r0 */
} bd_base_free_spec;

typedef struct bd_spec {
  char name[128];
  bd_kind kind;
  int nbody;             /* chain: number of body specs */
  bd_body_spec *body;    /* chain: tip first (body 1 .. N) */
  bd_beam_spec beam;
  bd_rot_spec rot;
  bd_trans_spec trans;
  bd_base_free_spec free_base; /* base.dynamics: free (free_base.on) */
  double anchor_dir[3];  /* e, unit, B basis (default b1) */
  double anchor_d;       /* d = |OA| for fixed-length runs (beam: 0 <= d <= L) */
  double gravity[3];     /* uniform field, N basis, m/s^2 */
  double C_NB0[9];       /* attitude of B in N at t = 0 (maps B to N components) */
  int nq0, nu0;          /* initial state given (0 = zero) */
  double *q0, *u0;       /* N values each when given */
  char state_file[256];  /* initial.state_file when the state came from one, else "" */
  bd_deploy_spec deploy; /* beams only */
  bd_control_spec control; /* beams only */
  bd_run_spec run;
  int nref;
  bd_reference ref[BD_MAXREF];
} bd_spec;

void bd_spec_init(bd_spec *s);
void bd_spec_free(bd_spec *s);

/* ----------------------------------------------------------------- model --- */
/* The compiled chain: every one-DOF hinge is a body (massless intermediates for
 * multi-DOF hinges), arrays of length nmax, index k-1 for body k. */

typedef struct bd_model {
  bd_kind kind;
  int nmax;              /* bodies in the largest chain */
  int nlinks;            /* beams: links in that chain; chain: 0 */
  int dpj;               /* DOF per beam joint: 1 planar, 2 spatial; chain: 0 */
  double *mass;          /* [nmax] */
  double *inertia;       /* [9 nmax] */
  double *r1, *r2;       /* [3 nmax] */
  double *axis;          /* [3 nmax] */
  double *C0;            /* [9 nmax] */
  unsigned char *c0_identity; /* [nmax] C0 == I */
  signed char *axcode;   /* [nmax] c when C0 == I and axis == +b_c (c = 0, 1, 2), else -1 */
  unsigned char *inert;  /* [nmax] body has no mass, inertia, force or torque */
  unsigned char *noshift;/* [nmax] r1 = r2 = 0: mass centres coincide, W is a pure rotation */
  int planar;            /* every hinge about b3, everything in the b1-b2 plane: 3x3 passes */
  int planar_loads;      /* planar, and no body force along b3 or torque in the plane (at compile) */
  int axes;              /* every hinge about a body axis (axcode >= 0): ordern_axis.c */
  int planar_kin;        /* planar, every axis (0, 0, 1) and C0 I to the bit (no -0): the kinematics'
                          * in-plane rotations (kinematics.c) */
  int force_general;     /* use the general 6x6 passes even when planar or axes (tests, benchmarks) */
  double *stiff, *damp, *rest; /* [nmax] */
  double *force, *torque;      /* [3 nmax] */
  int *joint;            /* [nmax] beam joint (link) number of each body, 1-based; chain: hinge group */
  /* beam */
  double L, rho, EI, k1, shear_flex; /* shear_flex = 1/(kappa A G), 0 without shear */
  double beta;           /* stiffness-proportional hinge damping (s): c = damp + beta k */
  int distributed;       /* beam.mass_model distributed: link mass centres at mid-link */
  int smooth;            /* beam.root_segment smooth on a deploying beam (docs/theory.md 5.4) */
  int retract_law;       /* smooth root on a prescribed retraction: the law of joints that die
                          * (docs/theory.md 5.4) and the remap that keeps the particles' velocities */
  double tip_mass, tip_inertia[3]; /* the beam's tip body (beam.tip), as given */
  double r1_root[3];     /* beams: r1 of the root body (k = N - 1), always 0: the root
                          * hinge is at A whichever body is the root (bd_r1) */
  /* base */
  bd_rot_spec rot;       /* copy; table arrays owned by the model */
  bd_trans_spec trans;
  double anchor_dir[3], anchor_d;
  double gravity[3], C_NB0[9];
  int gravity_on;
  bd_base_free_spec fb;  /* copy; tables owned by the model */
  int nbase;             /* base state components after q, u: 0 prescribed, 6 planar free, 13 spatial free */
  int rot_fixed_axis;    /* w_B keeps one direction in B: attitude in closed form */
  double rot_axis[3];
  /* deployment and run (copies; tables owned by the model) */
  bd_deploy_spec dep;
  int deploying;         /* beam with a deployment law */
  double sigma;          /* +1 extrusion, -1 retraction */
  double t_start, t_stop;/* the deployment's start (its law's reference); instant the motion ends */
  double t_run;          /* the run's start: t_start, or run.t_start of a restart (>= t_start) */
  double l_stop;         /* length held after t_stop */
  double ld_start, ld_stop; /* l' just after t_start and just before t_stop (nonzero: a jump in rate) */
  char dep_warning[512]; /* "" or how the prescribed deployment really ends: short of final_length, or
                            stopping with a jump in rate (check, run, summary.json warnings) */
  int feedback;          /* deployment.law feedback: l, l' are state (t_stop = l_stop = NAN) */
  bd_control_spec ctl;   /* copy */
  int controlled;        /* a control law acts (feedback deployment, thruster or plugin) */
  int end_event;         /* extrusion stopping on a link boundary: the last link comes out at t_stop */
  bd_run_spec run;
  double t_end;          /* resolved end time */
  double *q0, *u0;       /* [nmax] initial state (zeros unless given) */
  int nq0, nu0;          /* how many the case gave (0: none) */
  char state_file[256];  /* the spec's initial.state_file ("" : none) */
  int nref;
  bd_reference ref[BD_MAXREF]; /* the case's reference values (copies) */
  double I_section, c_section; /* second moment of area, outer fibre distance (0: none) */
  double A_section;      /* section area (0: no section); the modal model's rotary inertia rho I/A */
  int modes;             /* beam.modes (modal model), resolved: 1..BD_MAXMODES */
  char name[128];
  char warning[512];     /* "" or why the forced solver may give a wrong answer */
  double omega_max;      /* estimated fastest joint mode, rad/s (the `auto` choice; 0: none) */
} bd_model;

/* r1 of body k in a chain of N bodies (DESIGN.md 1): the model's, except a
 * beam's root hinge, which sits at A (r1 = 0) whichever body is the root. */
static inline const double *bd_r1(const bd_model *m, int k, int N) {
  return (m->dpj && k == N - 1) ? m->r1_root : &m->r1[3 * k];
}

/* Compile a spec; returns NULL with a message in err on failure. */
bd_model *bd_model_compile(const bd_spec *s, char *err, size_t errlen);
void bd_model_free(bd_model *m);

/* Limits that need the compiled model (validate.c): at most BD_MAXROWS
 * history rows, and a mass matrix at the initial state that the order-n
 * passes can factor with finite accelerations.  0, or -1 with err starting
 * with the key path it concerns ("run.output_interval: ...",
 * "chain.bodies[2]: ..."); *body (may be NULL): the chain body index at
 * fault, or -1.  `boomdyn check` and `run` refuse such a case (exit 2),
 * placed in the file by bd_case_locate. */
#define BD_MAXROWS 1000000
int bd_model_validate(const bd_model *m, char *err, size_t errlen, int *body);

/* Beam stiffness (docs/theory.md 2, Eqs. 2 and 18 with the derived k2). */
double bd_beam_k2(const bd_model *m, int n);
/* Stiffness of the root joint n (which = 0) and of joint n - 1 (which = 1) at
 * anchor distance d, and its derivative in d (kd, may be NULL).  Paper: Eq. 2d
 * and k1.  Smooth root: the C1 compliance law of docs/theory.md 5.4. */
double bd_beam_root_stiffness(const bd_model *m, int n, double d);
double bd_beam_joint_stiffness_d(const bd_model *m, int n, double d, int which, double *kd);
#define BD_BIRTH_EPS 1e-3 /* smooth root: the compliance a joint is born with at the exit, eps L/EI */
#define BD_DEATH_EPS 1e-2 /* smooth root on a retraction: the compliance a joint dies with at the exit, eps L/EI */

/* ------------------------------------------------------------- the instant --- */
/* Everything the right-hand side needs about time t besides the state. */

typedef struct bd_instant {
  double t;
  int n;                 /* beam links out (chain: 0) */
  int N;                 /* bodies in the chain now */
  double d, dd, ddd;     /* anchor distance OA and its rates */
  double w[3], alpha[3]; /* w_B, alpha_B, B basis */
  double aA[3];          /* acceleration of A in N, B basis (docs/theory.md 1.1) */
  double aO[3], vO[3];   /* acceleration, velocity of O, B basis */
  double g[3];           /* gravity, B basis */
  double kroot;          /* stiffness of the root joint's hinges (beams) */
  double knext;          /* stiffness of joint n - 1's hinges (beams; k1 but with the smooth root) */
  double kroot_dot, knext_dot; /* their rates, d/dt through d' (the energy balance) */
  int thrust;            /* tip_force/tip_torque act (a thruster or plugin, docs/theory.md 12.3-12.4) */
  double tip_force[3], tip_torque[3]; /* on body 1 at its mass centre, body-1 basis */
  double fb_torque[3], fb_force[3];   /* a free B's commanded loads (control plugin), B basis, added to
                                       * base.torque, base.force (the force at base.com) */
} bd_instant;

/* Base motion at t (Eq. 19 generalised). */
void bd_base_motion(const bd_model *m, double t, double w[3], double alpha[3]);
/* Attitude of B in N at t (C_NB maps B to N components); 0 on success, -1 if
 * w_B does not keep a fixed direction (no closed form). */
int bd_base_attitude(const bd_model *m, double t, double C_NB[9]);
/* Deployed length l(t) and its first two derivatives (exact, closed form),
 * right-hand limits at t (bd_deploy_state with side = +1). */
void bd_deploy_length(const bd_model *m, double t, double *l, double *ld, double *ldd);
/* The same with the side of a jump: side > 0 right-hand, side < 0 left-hand
 * limits (they differ at t_start and, for a law that stops moving, at t_stop). */
void bd_deploy_state(const bd_model *m, double t, int side, double *l, double *ld, double *ldd);
/* Links out at the start of the run (docs/theory.md 5.3: extrusion from l = kL starts
 * with k links and d = 0, retraction with k - 1 links and d = L). */
int bd_deploy_initial_links(const bd_model *m);
/* Instant at time t with n links out (d from l(t)); fixed models ignore n.
 * Right-hand limits of the deployment rates (bd_instant_at_side: either side). */
void bd_instant_at(const bd_model *m, double t, int n, bd_instant *in);
void bd_instant_at_side(const bd_model *m, double t, int n, int side, bd_instant *in);
/* The same for a run's state: with deployment.law feedback d, d' from
 * lx = (l, l') and d'' = ldd, otherwise the prescribed law's (lx, ldd unused). */
void bd_instant_of_state(const bd_model *m, double t, int n, int side, const double *lx, double ldd,
                         bd_instant *in);
/* Links out at time t as the run's events give them (for accel/check --t). */
int bd_deploy_links_at(const bd_model *m, double t);
/* Links in the phase that contains the final length (no event fires in it). */
int bd_deploy_final_links(const bd_model *m);
/* Resolve the deployment timing of a compiled model (t_start, t_stop, l_stop). */
int bd_deploy_setup(bd_model *m, char *err, size_t errlen);
/* Law profile: l, l', l'' of the interpolant at t (the knot values outside
 * [tab_t[0], tab_t[ntab - 1]]; at a knot, the interval that starts there). */
void bd_deploy_profile_eval(const bd_deploy_spec *d, double t, double *l, double *ld, double *ldd);
/* Law profile: the first sample i >= 1 such that the interpolant moves against
 * the deployment's sense by more than tol (m) between tab_t[i - 1] and
 * tab_t[i] (checked at 64 points per interval), with the instant *t_at and
 * the distance *back it has moved back there; 0 when it is monotone. */
int bd_deploy_profile_backtrack(const bd_deploy_spec *d, double tol, double *t_at, double *back);
/* Times in (t0, t1] where the prescribed motion is not smooth (rate-law ends,
 * table knots, spin-up ends, Eq. 26 end); sorted, at most cap, returns count. */
int bd_motion_breakpoints(const bd_model *m, double t0, double t1, double *bp, int cap);

/* a_A of the instant from its a_O, alpha_B, w_B, d, d', d'' (docs/theory.md 1.1). */
void bd_instant_anchor(const bd_model *m, bd_instant *in);
/* Fill an instant for time t with n links out, d and its rates given. */
void bd_instant_fill(const bd_model *m, double t, int n, double d, double dd,
                     double ddd, bd_instant *in);
/* The configuration the case gives at time t: the fixed chain, or for a
 * deploying beam the links out at t (bd_deploy_links_at) and d from l(t). */
void bd_instant_fixed(const bd_model *m, double t, bd_instant *in);

/* ------------------------------------------------------------- control --- */
/* The control of a run (control.c, docs/theory.md 12): workspace and, with
 * control.plugin, the loaded library (dlopen at alloc, dlclose at free). */
typedef struct bd_control bd_control;
/* NULL with a reason in err ("control.plugin.path: cannot load ...") */
bd_control *bd_control_alloc(const bd_model *m, char *err, size_t errlen);
void bd_control_free(bd_control *c);

typedef struct bd_control_out {
  double ldd;            /* l'' of the instant, m/s^2 */
  double thrust[3];      /* the tip thrust, B basis, N */
  double power;          /* its power on the beam, W */
  double tension_cmd;    /* the tension law's commanded tension, N (0 otherwise) */
  double base_torque[3], base_force[3]; /* a free base: the command's loads on B, B basis */
  double base_power;     /* the power on B of all its applied loads (the command's, base.torque's and
                          * base.force's), W: T . w_B + F . v of base.com */
} bd_control_out;

struct bd_work;
/* The instant of a controlled model at t for state q, u with n links (side as
 * bd_instant_at_side): the deployment from lx = (l, l') for deployment.law
 * feedback with l'' from the law, the prescribed one otherwise; the tip
 * thrust.  udot (may be NULL): the order-n accelerations there, ws then holds
 * their root wrench.  O(N), allocates nothing.  0; -1 a pivot not positive
 * (recoverable); -2 the controller failed (err says why: the run ends). */
int bd_control_instant(const bd_model *m, bd_control *c, struct bd_work *ws, double t, int n, int side,
                       const double *q, const double *u, const double lx[2], bd_instant *in, double *udot,
                       bd_control_out *out, char *err, size_t errlen);
/* The same without udot but with the root wrench of its final pass in ws (the
 * same bits as with udot; not kept as the last pass): what an observation of
 * the loads needs. */
int bd_control_wrench(const bd_model *m, bd_control *c, struct bd_work *ws, double t, int n, int side,
                      const double *q, const double *u, const double lx[2], bd_instant *in, bd_control_out *out,
                      char *err, size_t errlen);
/* A free base (docs/theory.md 13.10): in filled for the state (the
 * deployment, then bd_freebase_instant of xb); the plugin's command of B's
 * loads into in (fb_torque, fb_force), then bd_freebase_accel with them
 * (udot, xbdot may be NULL: ws still holds the root wrench of the whole
 * motion).  A call with udot is kept as the last pass.  0; -1; -2 as
 * bd_control_instant. */
int bd_control_free_accel(const bd_model *m, bd_control *c, struct bd_work *ws, bd_instant *in, const double *q,
                          const double *u, const double *xb, double *udot, double *xbdot, bd_control_out *out,
                          char *err, size_t errlen);
/* The last bd_control_instant call that gave udot (a right-hand side): its
 * time, chain, state (q, u, then l, l' of a feedback deployment), instant and
 * output, and its final pass's root wrench and hinge cosines and sines (what
 * bd_observe_loads_of takes).  ok is 0 before any, and after such a call that
 * failed. */
typedef struct bd_control_pass {
  int ok, n, N;
  double t;
  const double *y, *cs;  /* [2N + 2], [2N] */
  double F[3], M[3];
  bd_instant in;
  bd_control_out out;
} bd_control_pass;
const bd_control_pass *bd_control_last(const bd_control *c);

/* ------------------------------------------------------------- order-n ----- */

typedef struct bd_work {
  int nmax;
  double *C;       /* [9] C_ik of each body */
  double *w;       /* [3] angular velocity, own basis */
  double *at;      /* [3] remainder acceleration of k* (Eq. 8) */
  double *alt;     /* [3] remainder angular acceleration (Eq. 7) */
  double *g;       /* [3] gravity, own basis */
  double *rik;     /* [3] r^{i*k*}, own basis (Eq. 13) */
  double *Y;       /* [6] partial velocities (Eq. 10c) */
  double *Z;       /* [6] Eq. 11a */
  double *dinv;    /* [1] 1 / m_kk (Eq. 11b) */
  double *f;       /* [1] Eq. 11c */
  double *A;       /* [6] joint-acceleration part of (a, alpha), Eq. 16a */
  double *cs;      /* [2] cos q, sin q */
  double *rec;     /* [12] the fast passes' record of each body (ordern_planar.c, ordern_axis.c) */
  double root_force[3], root_moment[3]; /* wrench B applies on body N at hinge N, B basis */
  /* the root body's articulated inertia and bias before its own articulation
   * (Eqs. 10-11 at k = N): 6x6 [[A, B], [B^T, D]] row-major and (F, T), at N*,
   * N basis; a planar pass fills the in-plane rows and columns (0, 1, 5) only.
   * The free base (freebase.c) articulates once more through the root hinge. */
  double root_P[36], root_X[6];
  int pivot_fail;  /* index k of the body whose pivot m_kk was not positive (after a -1) */
} bd_work;

bd_work *bd_work_alloc(int nmax);
/* A bd_work with only the arrays m's passes use (m->force_general and the
 * fast paths as they are now): bd_ordern_accel's, or with factors
 * bd_ordern_factor's and bd_ordern_solve's.  The others are NULL.  A planar
 * chain's takes 16 doubles per body (28 with its 3-D kinematics), a
 * body-axis chain's 14, where bd_work_alloc's take 58. */
bd_work *bd_work_alloc_for(const bd_model *m, int nmax, int factors);
void bd_work_free(bd_work *w);

/* Order-n accelerations udot[0..N-1] for state q, u (length N) at instant in,
 * and their root wrench (ws->root_force, root_moment) and hinge cosines and
 * sines (ws->cs).  udot NULL: the root wrench and ws->cs alone (the outward
 * pass stops at the root; the same bits).
 * armature: NULL, or [N] extra diagonal joint inertia (preconditioner, docs/theory.md 7.3).
 * Allocates nothing; O(N).  Returns 0, or -1 if a pivot m_kk is not positive. */
int bd_ordern_accel(const bd_model *m, bd_work *ws, const bd_instant *in,
                    const double *q, const double *u, const double *armature,
                    double *udot);

/* (M + D)^-1 by the articulated-body passes (docs/theory.md 7.3): factor at q with
 * diagonal joint armature D (may be NULL), then solve x = (M + D)^-1 tau in
 * O(N) for any tau.  The factors live in ws until the next factor/accel call. */
int bd_ordern_factor(const bd_model *m, bd_work *ws, const bd_instant *in, const double *q,
                     const double *armature);
void bd_ordern_solve(const bd_model *m, bd_work *ws, int N, const double *tau, double *x);

/* Stiffness of body k's hinge at the instant: a beam's root joint n and
 * joint n - 1 depend on d (bd_beam_joint_stiffness_d), the others are fixed. */
static inline double bd_joint_stiffness(const bd_model *m, const bd_instant *in, int k) {
  if (!m->dpj) return m->stiff[k];
  int j = m->joint[k];
  return j == in->n ? in->kroot : j == in->n - 1 ? in->knext : m->stiff[k];
}
/* its rate d/dt (through d') */
static inline double bd_joint_stiffness_rate(const bd_model *m, const bd_instant *in, int k) {
  if (!m->dpj) return 0.0;
  int j = m->joint[k];
  return j == in->n ? in->kroot_dot : j == in->n - 1 ? in->knext_dot : 0.0;
}

/* Hinge torque applied by i on k (docs/theory.md 1.2): -k (q - rest) - c u. */
double bd_hinge_torque(const bd_model *m, const bd_instant *in, int k,
                       double q, double u);

/* -------------------------------------------------------------- dense ------ */
/* Independent conventional formulation: mass matrix and remainder, dense
 * Cholesky, in long double.  Used by tests and `--method dense`. */

typedef struct bd_dense bd_dense;
bd_dense *bd_dense_alloc(int nmax);
void bd_dense_free(bd_dense *d);
/* M (N x N, row-major) and generalised force rhs so that M udot = rhs. */
int bd_dense_system(const bd_model *m, bd_dense *dw, const bd_instant *in,
                    const double *q, const double *u, double *M, double *rhs);
int bd_dense_accel(const bd_model *m, bd_dense *dw, const bd_instant *in,
                   const double *q, const double *u, double *udot);
/* The same formulation in double precision (the benchmark's conventional
 * baseline); bd_dense_* work in long double, as a judge must carry more digits
 * than the code it judges (cond(M) reaches 1e8..1e12 for long chains). */
typedef struct bd_dense64 bd_dense64;
bd_dense64 *bd_dense64_alloc(int nmax);
void bd_dense64_free(bd_dense64 *d);
int bd_dense64_system(const bd_model *m, bd_dense64 *dw, const bd_instant *in,
                      const double *q, const double *u, double *M, double *rhs);
int bd_dense64_accel(const bd_model *m, bd_dense64 *dw, const bd_instant *in,
                     const double *q, const double *u, double *udot);

/* ------------------------------------------------------------ free base ---- */
/* base.dynamics: free (freebase.c, docs/theory.md 13).  The base state xb
 * (m->nbase components, after q, u): planar [theta, x, y, w3, v1, v2], theta
 * B's rotation about n3 from C_NB0, (x, y) O in N, w3 = w_B . b3, (v1, v2)
 * O's velocity in N, B basis; spatial [e0, e1, e2, e3, x, y, z, w1, w2, w3,
 * v1, v2, v3], e the quaternion of B in N (scalar first, used normalized,
 * relative to C_NB0), then O in N, w_B and O's velocity, B basis. */
/* The free base of a model being compiled (model.c): copies, checks what a
 * free base cannot have yet.  0, or -1 with err "base.KEY: ...". */
int bd_freebase_compile(bd_model *m, const bd_spec *s, char *err, size_t errlen);
/* xb at the start of the run from the spec's initial values. */
void bd_freebase_initial(const bd_model *m, double *xb);
/* C_NB (maps B to N components) of the state xb. */
void bd_freebase_attitude(const bd_model *m, const double *xb, double C_NB[9]);
/* Put the base's w_B and v_O of xb into an instant (deployment already
 * filled), alpha_B = a_O = 0, and a_A the rest of Eq. 19c. */
void bd_freebase_instant(const bd_model *m, const double *xb, bd_instant *in);
/* B's mass at the instant: base.mass less the material extruded since
 * deploy.start_length (the smooth root; it was stowed at O). */
double bd_freebase_mass(const bd_model *m, const bd_instant *in);
/* B's first moment s = M c and inertia J about O (constant: its stowed material sits at O). */
void bd_freebase_moments(const bd_model *m, double s[3], double J[9]);
/* The applied force (at com) and torque on B at t, B basis. */
void bd_freebase_load(const bd_model *m, double t, double F[3], double T[3]);
/* Order-n accelerations with a free base: udot [N] and xbdot [nbase] for q, u,
 * xb at in (from bd_freebase_instant; on return it holds the solved alpha_B,
 * a_O and a_A, and ws the root wrench of the whole motion).  acc: NULL or
 * [6] (a_O, alpha_B), B basis.  O(N), allocates nothing.  0, or -1 (a pivot). */
int bd_freebase_accel(const bd_model *m, bd_work *ws, bd_instant *in, const double *q, const double *u,
                      const double *xb, double *udot, double *xbdot, double *acc);
/* xbdot from the accelerations acc = (a_O, alpha_B) (the dense method). */
void bd_freebase_rates(const bd_model *m, const double *xb, const double *acc, double *xbdot);
/* The system's momenta (B, its stowed material, OA, the chain), N basis
 * (planar: B's basis at the start): linear p, angular H about the system's
 * mass centre, the mass centre rG from N's origin, and the total mass
 * (may be NULL); at the kinematic instant in (bd_freebase_instant).
 * work: [18 N] scratch. */
void bd_freebase_momentum(const bd_model *m, const bd_instant *in, const double *q, const double *u,
                          const double *xb, double *work, double p[3], double H[3], double rG[3],
                          double *mass);
/* The free base's columns of an observation at (in, y): attitude, rates,
 * position, spin, nutation, the system's momenta and mass centre, B's energy.
 * xb the base state, work [18 N] scratch. */
/* At a link event or the stop of the deployment (docs/theory.md 13.6): the
 * deployer's impulse on the beam reacts on B; change B's velocities in xb
 * so that the system's p and H (N basis, bd_freebase_momentum) are p0, H0
 * again at (in, q, u).  dv, dw (may be NULL): the size of the change of
 * v_O and w_B.  0, or -1 (a singular system). */
int bd_freebase_conserve(const bd_model *m, const bd_instant *in, const double *q, const double *u, double *xb,
                         double *work, const double p0[3], const double H0[3], double *dv, double *dw);
struct bd_obs;
void bd_freebase_observe(const bd_model *m, const bd_instant *in, const double *y, const double *xb, double *work,
                         struct bd_obs *ob);
/* Dense reference with the base's coordinates (dense.c): the (N + 6) system
 * in (u', a_O, alpha_B) (planar: the 3 in-plane base rows), in (as from
 * bd_freebase_instant) with alpha_B = a_O = 0.  udot [N], acc [6]. */
int bd_dense_free_accel(const bd_model *m, bd_dense *dw, const bd_instant *in, const double *q,
                        const double *u, double *udot, double *acc);
int bd_dense64_free_accel(const bd_model *m, struct bd_dense64 *dw, const bd_instant *in, const double *q,
                          const double *u, double *udot, double *acc);

/* ------------------------------------------------------------------ tree --- */
/* Several booms on one base B (tree.c, docs/theory.md 13.9).  Boom k is a
 * compiled beam (its own n, d, law, properties; its own base motion and free
 * base ignored) in its own frame: C[k] maps its frame's components to B's,
 * o[k] is its exit O_k from O (B basis).  The tree's state is
 * y = [q_1, u_1, ..., q_K, u_K, xb] (boom k's N_k bodies each), xb the base
 * state of a free B as in the free base above (nbase 6 planar, 13 spatial),
 * none for a prescribed B.  The booms are not owned. */
#define BD_TREE_MAX 8
typedef struct bd_tree {
  int K;                            /* booms, 1..BD_TREE_MAX */
  int free;                         /* 1: B a free rigid body; 0: B's motion given */
  int planar;                       /* B moves in its b1-b2 plane (3 DOF), every boom in it */
  const bd_model *boom[BD_TREE_MAX];
  double C[BD_TREE_MAX][9];         /* C_B,k */
  double o[BD_TREE_MAX][3];         /* O_k from O, B basis */
  double mass, com[3], inertia[9];  /* free B with every boom's stowed material: mass, mass centre from O, central inertia */
  double force[3], torque[3];       /* applied on free B: force at com, torque; B basis */
  double C_NB0[9];                  /* B's attitude at xb's zero (spatial) */
} bd_tree;
typedef struct bd_tree_work {
  bd_work *ws[BD_TREE_MAX];         /* one per boom */
} bd_tree_work;
/* 0, or -1 with err: what the tree cannot be (K, frames, a boom unfit for B's plane or space). */
int bd_tree_check(const bd_tree *T, char *err, size_t errlen);
bd_tree_work *bd_tree_work_alloc(const bd_tree *T);
void bd_tree_work_free(bd_tree_work *W);
/* base state components: 0 prescribed, 6 planar free, 13 spatial free */
int bd_tree_nbase(const bd_tree *T);
/* Boom k's base kinematics in its own frame (w, v, alpha, a of O_k) from B's
 * (w_B, v_O, alpha_B, a_O, B basis), then a_A; in's deployment part kept. */
void bd_tree_boom_instant(const bd_tree *T, int k, const double w[3], const double vO[3], const double alpha[3],
                          const double aO[3], bd_instant *in);
/* Free B's mass, first moment and inertia about O at the instants in[K]: base
 * mass less each boom's extruded material, which was stowed at O_k. */
void bd_tree_base_mass(const bd_tree *T, const bd_instant *in, double *MR, double s[3], double J[9]);
/* Order-n accelerations of the tree at y: udot [sum N_k] (boom after boom).
 * in[K]: each boom's instant (deployment filled); a free B's kinematics are
 * put in from xb and acc [6] receives (a_O, alpha_B) (may be NULL); with a
 * prescribed B the caller has filled in[k] with bd_tree_boom_instant and the
 * booms are independent.  On return in[k] holds each boom's full base
 * acceleration.  O(sum N_k), allocates nothing.  0, or -1 (a pivot). */
int bd_tree_accel(const bd_tree *T, bd_tree_work *W, bd_instant *in, const double *y, double *udot, double *acc);
/* xbdot of a free B from acc (as bd_freebase_rates). */
void bd_tree_rates(const bd_tree *T, const double *xb, const double *acc, double *xbdot);
/* The system's linear momentum p, angular momentum H about its mass centre
 * and the mass centre rG (N basis; planar: B's basis at the start), total
 * mass (may be NULL), for a free B at y; in[K] as bd_tree_accel puts them
 * (its base kinematics are set here).  work [18 max N_k]. */
void bd_tree_momentum(const bd_tree *T, bd_instant *in, const double *y, double *work, double p[3], double H[3],
                      double rG[3], double *mass);
/* The dense judge of the tree (dense.c): B's coordinates and every boom's
 * hinge speeds in one mass matrix by partial velocities, long double; dw one
 * bd_dense per boom.  Same arguments as bd_tree_accel.  0, or -1. */
int bd_dense_tree_accel(const bd_tree *T, bd_dense *const *dw, bd_instant *in, const double *y, double *udot,
                        double *acc);
int bd_dense64_tree_accel(const bd_tree *T, struct bd_dense64 *const *dw, bd_instant *in, const double *y,
                          double *udot, double *acc);

/* A run of a tree (treerun.c, docs/theory.md 13.9): B and its K booms from
 * t0 to t1 under CVODE, each boom's link events a root function on its own d
 * (extrusion; retraction with its own Eqs. 22-25 remap through KLU), a free
 * B's momenta given back after every event.  Every boom's compiled model
 * carries the case's run: settings (t0, t1, tolerances, solver,
 * output_interval, max_step) and, for a prescribed B, the case's base:
 * motion, identical in each; B's prescribed motion is boom 1's at O.
 * Files in o->outdir (NULL: none), each written under a temporary name and
 * renamed when complete: history.csv (B's columns, then each boom's with
 * the prefix "<name>_"), events.csv (with the boom's name), summary.json,
 * and at run.vtk_interval (boom 1's) ParaView frames, beam.pvd and
 * vtk/beam_NNNNN.vtp: every boom and B's box, in N for a free B, in B for
 * a prescribed one. */
typedef struct bd_tree_run_opts {
  const char *outdir;                  /* NULL: no files */
  const struct bd_outdir *claim;       /* outdir as claimed (bd_outdir_claim), or NULL */
  const char *name[BD_TREE_MAX];       /* each boom's name: [A-Za-z0-9_], unique */
  int progress;                        /* a live status line on stderr */
  volatile sig_atomic_t *stop;         /* a stop request (NULL: none), as bd_run_opts.stop */
  const double *xb0;                   /* free B: its state at t0 ([nbase], the layout of bd_freebase_initial);
                                          NULL: boom 1's base.free initial values when it has them, else at
                                          rest at N's origin in the attitude C_NB0 */
  /* optional in-process observer (tests, embedding programs): at every
   * history row, each boom's observation ob[K] (bd_observe's, at the boom's
   * full base motion, in its frame) and a free B's state xb (NULL prescribed) */
  void (*on_row)(void *ctx, double t, const struct bd_obs *ob, const double *xb);
  /* and at every link event: boom k, kind +1 extrusion, -1 retraction, its n before and after */
  void (*on_event)(void *ctx, double t, int k, int kind, int n_before, int n_after);
  void *ctx;
} bd_tree_run_opts;
typedef struct bd_tree_run_result {
  int status;                          /* 0 completed, 1 failed, BD_RUN_INTERRUPTED */
  double t_reached;                    /* the last instant integrated to */
  char reason[400];                    /* why it failed ("" when it did not) */
  long steps, rhs_evals, rows;
  int extrusions[BD_TREE_MAX], retractions[BD_TREE_MAX], n_final[BD_TREE_MAX];
  double length_final[BD_TREE_MAX];
  double H_drift, p_drift;             /* free B: largest relative deviation of the system's H about its
                                          mass centre and of p from the first row (conserved when
                                          torque-free); NaN with a prescribed B */
  double energy_balance;               /* relative, as bd_run_result.energy_balance */
  double spin_rpm[2];                  /* B's spin at the first and last rows, rpm: w_B along the system's H
                                          (a free spatial B), else w_B . b3 */
  int nwarn;
  char warn[8][300];                   /* what the run says on stderr and in summary.json */
} bd_tree_run_result;
/* Returns 0 when completed, 1 when the run failed (files still complete up
 * to that instant), 2 when it could not start. */
int bd_tree_run(const bd_tree *T, const bd_tree_run_opts *o, bd_tree_run_result *res);

/* ---------------------------------------------------------- kinematics ----- */
/* Positions in B (from O) of every body's mass centre and of every hinge:
 * pos[3N] mass centres, hinge[3N] hinge points, C_Bk[9N] orientations (each
 * may be NULL).  O(N), allocates nothing. */
void bd_chain_positions(const bd_model *m, const bd_instant *in, const double *q,
                        double *pos, double *hinge, double *C_Bk);
/* Positions, velocities relative to B (including d' e) of every mass centre,
 * angular velocities relative to B and orientations, all in the B basis. */
void bd_chain_velocities(const bd_model *m, const bd_instant *in, const double *q, const double *u,
                         double *pos, double *vel, double *omega, double *C_Bk);

/* Beams: the outer end of each link j+1 (the particle of the lumped model; the
 * tip is link 1's) and its velocity relative to B, B basis, at the link body's
 * index k = j dpj: ends[3k], vends[3k] (other entries untouched; u and vends
 * may be NULL).  What the outputs and the remap call the beam's points. */
void bd_beam_ends(const bd_model *m, const bd_instant *in, const double *q, const double *u, double *ends,
                  double *vends);
/* The same for link 1 alone (the tip and its velocity) with link 1's
 * orientation C_B1 (maps link-1 to B components): what a tip controller
 * needs. */
void bd_beam_tip(const bd_model *m, const bd_instant *in, const double *q, const double *u, double tip[3],
                 double vtip[3], double C_B1[9]);
/* bd_chain_velocities and, for beams, bd_beam_ends (ends only; may be NULL)
 * in one pass: the same numbers. */
void bd_chain_velocities_ends(const bd_model *m, const bd_instant *in, const double *q, const double *u,
                              double *pos, double *vel, double *omega, double *C_Bk, double *ends);

/* ------------------------------------------------------------ deployment --- */
/* The retraction remap (Eqs. 22-25) through KLU; workspace for the largest chain. */
typedef struct bd_remap bd_remap;
bd_remap *bd_remap_alloc(const bd_model *m);
void bd_remap_free(bd_remap *r);
/* y_old (2N at old_in, n links, d = 0) -> y_new (2N' at new_in, n-1 links,
 * d = L).  res_pos, res_vel: the largest change of a remaining particle's
 * transverse position (m) and velocity (m/s), from the model's kinematics
 * (with the smooth root, from the old ones moved by the old root link's
 * transverse offset and velocity: the links keep their directions; with the
 * retraction law, by the offset only).
 * Returns 0, or -1 with the reason in msg (the link would have to stretch,
 * Newton did not converge, a singular system). */
int bd_remap_retract(const bd_model *m, bd_remap *r, const bd_instant *old_in, const bd_instant *new_in,
                     const double *y_old, double *y_new, double *res_pos, double *res_vel, char *msg,
                     size_t msglen);
/* Extrusion: the new root link enters at q = u = 0 (no remap needed). */
void bd_extrude_state(int N_old, const double *y_old, int N_new, double *y_new);

/* --------------------------------------------------------------- outputs --- */
/* What a run reports at one instant (positions in B, m; energies in N, J). */
typedef struct bd_obs {
  double t, length, d;
  int n, N;
  double tip[3];                     /* particle 1 */
  double probe[BD_MAXPROBE][3];      /* run.probe[i] m from the tip */
  int probe_out[BD_MAXPROBE];        /* 0: still inside the base */
  double kinetic, spring, gravity, total;
  double jacobi;                     /* T - w_B . H_O + V */
  int jacobi_ok;                     /* the integral applies at this instant */
  double root_force[3], root_moment[3]; /* applied by B at hinge N, B basis */
  double root_moment_bending;        /* |moment normal to the root link|, N m */
  double root_stress;                /* M c / I, Pa (NaN without a section) */
  double axial_force;                /* along e: what the mechanism applies at A, N */
  double tip_deflection;             /* distance of the tip from the axis (O, e), m */
  double base_force[3], base_moment[3]; /* what the beam applies to B: N, and N m about O, B basis */
  double power_in;                   /* dW_in/dt: work rate of the prescribed motion and applied loads, W */
  double dissipation;                /* sum c u^2 over the hinges, W */
  double length_rate, length_accel;  /* l', l'' (beams), m/s, m/s^2 */
  double thrust[3], thrust_norm;     /* the tip thrust (control), B basis, N; filled by the run driver */
  double impulse;                    /* its total impulse so far, N s; filled by the run driver */
  int energy_ok;                     /* total energy is conserved at this instant */
  int conservative;                  /* no damping and no applied loads (model) */
  /* filled by the run driver (integrate.c), J: */
  double work_in;                    /* integral of power_in from the start */
  double dissipated;                 /* integral of dissipation from the start */
  double energy_jumps;               /* sum of the energy jumps at events so far */
  double energy_residual;            /* E - E(t0) - work_in + dissipated - energy_jumps */
  /* a free base (bd_freebase_observe; filled by the run driver): */
  double base_att[4];                /* planar: [theta] (rad); spatial: B's quaternion in N (normalized) */
  double base_w[3], base_pos[3];     /* w_B (B basis, rad/s), O in N (m) */
  double spin_rpm;                   /* w_B . b3 in rpm */
  double nutation;                   /* angle between b3 and the angular momentum H, rad (0 when H = 0) */
  double momentum[3], angmom[3];     /* the system's p (N s) and H about its mass centre (N m s), N basis */
  double com[3];                     /* the system's mass centre in N, m */
  double base_energy;                /* kinetic energy of B (with its stowed material) and OA, J */
  double p_scale, h_scale;           /* |p| and |H| of B alone (the conservation tests' scale) */
  /* a controller on a free base (docs/theory.md 13.10) */
  double cmd_torque[3], cmd_force[3]; /* its loads on B, B basis, N m, N */
  double base_work;                  /* the work of B's applied loads (base.torque, base.force and the command), J */
} bd_obs;

/* The wrench the base applies at the exit O on the beam outside it, from the
 * wrench F, M (at the root hinge A, B basis) on the chain: adds the inertia and
 * weight of the segment OA, rho d (docs/theory.md 5.4).  B basis, about O. */
void bd_exit_wrench(const bd_model *m, const bd_instant *in, const double F[3], const double M[3], double FO[3],
                    double MO[3]);
/* The bending moment at beam joint j (the inner end of link j), N m: signed
 * for a planar beam, the magnitude for a spatial one, whose in-plane (about
 * b3) and out-of-plane (about b2) parts go to comp[0], comp[1] (may be NULL). */
double bd_joint_moment(const bd_model *m, const bd_instant *in, const double *y, int j, double comp[2]);
typedef struct bd_observer bd_observer;
bd_observer *bd_observer_alloc(int nmax);
void bd_observer_free(bd_observer *o);
/* o observes m, which does not change while it does (a run): bd_power and the
 * observations then know once whether m is undamped and without body loads,
 * and skip those zero terms without looking (the same sums). */
void bd_observer_bind(bd_observer *o, const bd_model *m);
int bd_observe(const bd_model *m, bd_work *ws, bd_observer *o, const bd_instant *in, const double *y,
               bd_obs *ob);
/* The part of bd_observe the run needs at every solver step: the tip, the root
 * loads, the base reaction and the work rate (no energies, probes or velocities). */
int bd_observe_loads(const bd_model *m, bd_work *ws, bd_observer *o, const bd_instant *in, const double *y,
                     bd_obs *ob);
/* The same from an order-n pass already made at (in, y) (bd_ordern_accel):
 * its root wrench F, M (ws->root_force, root_moment) and its hinge cosines and
 * sines cs ([2N], ws->cs); no pass of its own.  The work and dissipation
 * rates are left NaN. */
int bd_observe_loads_of(const bd_model *m, const double *F, const double *M, const double *cs, bd_observer *o,
                        const bd_instant *in, const double *y, bd_obs *ob);
/* The same without the tip (tip and tip_deflection NaN): the loads alone. */
int bd_observe_root_loads_of(const bd_model *m, const double *F, const double *M, const double *cs, bd_observer *o,
                             const bd_instant *in, const double *y, bd_obs *ob);
/* The work rate of the prescribed motion and the applied loads on the beam, and
 * the dissipation rate, at state y; ws must hold the root wrench of a
 * bd_ordern_accel call at this (in, y).  O(N), allocates nothing. */
int bd_power(const bd_model *m, const bd_work *ws, bd_observer *o, const bd_instant *in, const double *y,
             double *power, double *dissipation);

/* --------------------------------------------------------------- modal --- */
/* The time-varying modal model of the paper's Ref. 10 (Creamer 1990) for a
 * planar beam (docs/theory.md 11): v(x,t), and with shear the section
 * rotation alpha(x,t), in monomials [x/l(t)]^i (Eqs. 17a, 17b), linear in the
 * deformation ("premature linearization": no geometric stiffening).  State
 * y = [z_1..z_nz, z'_1..z'_nz]: Timoshenko z = [q_1..q_n, s_1..s_n] (nz = 2n);
 * without shear Euler-Bernoulli, v = sum [x/l]^(i+1) q_i (nz = n). */
typedef enum { BD_METHOD_ORDERN = 0, BD_METHOD_DENSE = 1, BD_METHOD_MODAL = 2 } bd_method;

typedef struct bd_modal bd_modal;
/* Workspace and shape-function data for the model's beam; NULL with a reason
 * in err when the case is outside the modal model (chains, spatial beams,
 * base rotation not about b3, a given initial state). */
bd_modal *bd_modal_alloc(const bd_model *m, char *err, size_t errlen);
void bd_modal_free(bd_modal *md);
int bd_modal_nz(const bd_modal *md);
/* What the modal right-hand side needs about time t (planar, B basis). */
typedef struct bd_modal_instant {
  double t, l, ld, ldd;  /* deployed length and its rates */
  double w, alpha;       /* b3 components of w_B, alpha_B */
  double vO[2], aO[2], g[2];
} bd_modal_instant;
/* side: +1 right-hand, -1 left-hand limits of the deployment rates (as
 * bd_instant_at_side; the same at every instant where the motion is smooth). */
void bd_modal_instant_at(const bd_model *m, double t, int side, bd_modal_instant *mi);
/* z'' for state z, z' (nz each).  Allocates nothing.  0, or -1 if the mass
 * matrix is not positive definite. */
int bd_modal_accel(bd_modal *md, const bd_modal_instant *mi, const double *z, const double *zd, double *zdd);
/* The history.csv quantities of the modal model (n and d: not defined, -1/NaN;
 * no work rate: power_in, dissipation NaN).  Computes z'' for the base
 * reaction; returns -1 if the mass matrix is not positive definite. */
int bd_modal_observe(bd_modal *md, const bd_modal_instant *mi, const double *y, bd_obs *ob);

/* --------------------------------------------------------------- modes --- */
/* Natural frequencies (Hz, lowest first) of small motions about q = u = 0 at
 * instant t with the base motion frozen there (docs/theory.md 11.2):
 * w_B held, alpha_B = 0, O at rest, a deploying beam held at its length l(t)
 * (n(t) links out, d(t), d' = d'' = 0).  The first-order system y' = f(y) is
 * linearized by central differences of the method's accelerations and its
 * eigenvalues found by LAPACK dgeev; each complex pair gives |Im|/(2 pi) once,
 * each two real eigenvalues one 0 Hz entry (a static or divergent mode).
 * Writes min(count, available) values to hz; returns the number available,
 * or -1 with err set.  nreal, maxreal (may be NULL): real eigenvalues found
 * and the largest real part of any eigenvalue (> 0: divergent). */
int bd_modes(const bd_model *m, double t, int method, int count, double *hz, int *nreal, double *maxreal,
             char *err, size_t errlen);

/* ------------------------------------------------------------------- run --- */
typedef struct bd_run_stats {
  long steps, rhs_evals, lin_iters, jac_evals, prec_setups, prec_solves;
  long nonlin_iters, nonlin_fails, err_fails;
  int reinits, extrusions, retractions;
} bd_run_stats;

typedef struct bd_run_result {
  int status;            /* 0 completed, 1 failed (reason says why, at what time) */
  char reason[1024];
  int method_dense, method_modal;
  double t_reached, length_final;
  int n_final;
  bd_run_stats st;
  double wall;           /* s */
  double max_tip_defl, t_max_tip_defl, len_max_tip_defl; /* transverse |tip| in B, m */
  double max_root_moment, t_max_root_moment;
  double max_root_stress, t_max_root_stress;
  double max_axial, t_max_axial;                 /* largest |axial force| */
  double max_base_force, t_max_base_force;       /* largest |base reaction force|, N */
  double max_base_moment, t_max_base_moment;     /* largest |base reaction moment about O|, N m */
  /* Maxima are over every internal solver step, refined between steps by the
   * solver's interpolant (independent of the output interval). */
  double E0, E1;                                 /* total energy at the start and the end */
  double work_in, dissipated, energy_jumps;      /* at the end (bd_obs) */
  double energy_balance;  /* max |E - E0 - W_in + D - J| / max(|E|, |W_in|, |D|) over the run */
  double energy_drift;    /* max relative drift of E over spans where it is conserved (NaN: none) */
  double jacobi_drift;    /* the same for the Jacobi integral (NaN: no such span) */
  double max_remap_pos, max_remap_vel;
  int nwarn;
  char warn[4][512];      /* invariants that broke (also printed on stderr) */
  double ref_value[BD_MAXREF], ref_t[BD_MAXREF]; /* the run's value at each reference, and when (NaN: not reached) */
  double t_last_row;      /* the last output row: its time, links out and bodies (y_last) */
  int n_last_row, N_last_row;
  double l_last_row, ld_last_row; /* its l, l' (a feedback deployment's restart state) */
  /* control (docs/theory.md 12): the largest thrust and |l''| (over every step, refined),
   * the thrust's total impulse, the shortest and longest length at the rows */
  double max_thrust, t_max_thrust, max_ldd, t_max_ldd, impulse, min_length, max_length;
  /* a free base: spin at the first and last rows (rpm), the attitude at the last (planar: rad;
   * spatial: the rotation angle from C_NB0), the largest drift of the system's H and p from
   * their first rows over the run, relative to max(|H0|, the largest |H| of B alone) (p alike) */
  double fb_rpm0, fb_rpm1, fb_angle1, fb_hdrift, fb_pdrift;
  double fb_H0[3], fb_p0[3], fb_hscale, fb_pscale;
  double fb_event_dv, fb_event_dw; /* the largest change of v_O (m/s) and w_B (rad/s) a link event's impulse made */
  double fb_stop_dv, fb_stop_dw;   /* the same at the deployment's stop (a rate law that stops at speed) */
  double fb_dh, fb_dpm;            /* the largest |H - H0|, |p - p0| component so far (N m s, N s) */
  double xb_last_row[13];          /* a free base: B's state xb at the last output row (restart.yaml) */
  double t_begin;         /* the whole run's start: m->t_run, or the first segment's (a continued run) */
  int segments;           /* 1, or the segments of a continued run (boomdyn continue) */
} bd_run_result;

typedef struct bd_run_opts {
  const char *outdir;    /* NULL: no files */
  int method_dense;      /* right-hand side from the dense formulation */
  int method_modal;      /* the modal model of Ref. 10 (bd_modal), planar beams */
  int progress;          /* a live status line on stderr */
  /* optional in-process observers (tests, embedding programs) */
  void (*on_row)(void *ctx, const bd_obs *ob, const double *y);
  void (*on_event)(void *ctx, double t, int kind, int n_before, int n_after, double res_pos,
                   double res_vel);  /* kind: +1 extrusion, -1 retraction */
  void *ctx;
  /* optional: [2 nmax] filled with the state at the last output row (restart files) */
  double *y_last;
  /* a stop request (NULL: none): when *stop is nonzero the run stops after
   * the current solver step, writes its files and returns BD_RUN_INTERRUPTED
   * (the CLI's signal handlers set it; the library keeps no global state) */
  volatile sig_atomic_t *stop;
  /* the folder outdir as claimed (bd_outdir_claim: every file is made
   * relative to its descriptor); NULL: outdir is created and opened here */
  const struct bd_outdir *claim;
  /* Checkpoints (docs/user-guide.md, Faults and limits): every checkpoint_interval wall seconds
   * (<= 0: none), after an output row, the files so far go under their final
   * names with a summary.json that says "running" (bd_output_checkpoint);
   * then on_checkpoint (may be NULL) gets the run so far (r->t_reached: the
   * row's time) and the state at that row (y_last), for a restart file.  The
   * first checkpoint is at the first row.  It is called once more at the end
   * (final = 1, before summary.json is written; not after a failed write),
   * where a nonzero return with err set becomes a warning of the run. */
  double checkpoint_interval;
  int (*on_checkpoint)(void *ctx, const bd_run_result *r, const double *y_last, int final, char *err,
                       size_t errlen);
  /* Continue an earlier run in the same folder (boomdyn continue; NULL: a
   * new run).  prior holds what the earlier segments reached: E0, the
   * integrals work_in, dissipated, energy_jumps and impulse at the restart
   * instant m->t_run, the maxima with their times, the references, the
   * lengths, the counts, energy_balance and the drifts, t_begin and
   * segments.  The run starts from them, writes no row at t_run (the
   * earlier run's last row), and appends to the folder's files their rows
   * up to t_run (bd_output_open). */
  const bd_run_result *prior;
} bd_run_opts;

#define BD_RUN_INTERRUPTED 3 /* bd_run's status after a stop request */

/* Simulate the case from its start to its end time (CVODE, events, remaps).
 * Returns 0 when completed, 1 when the run failed (files are still written
 * complete up to that instant), 2 when it could not start (outputs). */
int bd_run(const bd_model *m, const bd_run_opts *o, bd_run_result *res);

/* ------------------------------------------------------- output folder --- */
/* One folder, one run (outdir.c): claim DIR (created if missing) with an
 * exclusive lock on DIR/.boomdyn.lock holding "pid P, case WHO, since T",
 * mark it a run folder (DIR/.boomdyn), then remove what an earlier run left
 * there (history.csv, events.csv, summary.json, shapes.csv, beam.pvd and
 * vtk/beam_*, their temporaries, plot.sh's plots; case.yaml is the caller's
 * to rewrite).  An unmarked folder that holds a file the run would replace
 * or remove is refused unless force; so is a symbolic link where the run
 * would write or remove (the lock, the mark, vtk/, plots/).
 * 0, or 2 with err set: the path too long, the folder not writable, held by
 * another run (err names it), unmarked, or a link.  Release removes the lock. */
#define BD_OUTDIR_MAX 1000 /* characters in an output folder path */
typedef struct bd_outdir {
  int fd;                /* the lock file */
  int dfd;               /* the folder (O_DIRECTORY): the run's files are made relative to it */
  char lock[BD_OUTDIR_MAX + 32];
} bd_outdir;
int bd_outdir_claim(const char *dir, const char *who, int force, bd_outdir *od, char *err, size_t errlen);
/* Claim the run folder DIR to continue the run in it (boomdyn continue): the
 * same lock, but DIR must exist and be marked, and nothing is removed.  0, or
 * 2 with err set. */
int bd_outdir_claim_existing(const char *dir, const char *who, bd_outdir *od, char *err, size_t errlen);

/* ------------------------------------------------------- restart state --- */
/* A restart's state beside its restart.yaml, for a chain too large for the
 * case file's initial.q/u (restart.c): written as dfd/name (a temporary,
 * synced, renamed), read back as the case's initial.state_file (a plain
 * name beside case_path, not a link, at most BD_STATE_MAXBYTES, its instant
 * equal to t_start).  The state y is [q_1..q_N, u_1..u_N]; read gives two
 * malloc'd arrays of n numbers.  0, or -1 with err. */
#define BD_STATE_MAXBYTES (256L << 20)
#define BD_RESTART_INLINE 1000 /* DOF up to which restart.yaml holds the state itself (an override's 65536 characters) */
int bd_state_write(int dfd, const char *dir, const char *name, double t, int N, const double *y, char *err,
                   size_t errlen);
int bd_state_read(const char *case_path, const char *name, double t_start, double **q, double **u, int *n,
                  char *err, size_t errlen);

/* ------------------------------------------------------ continuing a run --- */
/* What the run in the folder dfd (path dir, for messages) reached by the
 * instant m->t_run its restart.yaml starts from, for bd_run_opts.prior
 * (continue.c): the maxima, energies, counts and references of its
 * summary.json, and work_in, dissipated, energy_jumps and impulse of its
 * history.csv row at m->t_run.  0, or 2 with err (a file missing or not
 * boomdyn's), 1 out of memory. */
int bd_run_prior_read(int dfd, const char *dir, const bd_model *m, bd_run_result *p, char *err, size_t errlen);
/* Add the segment r (which continued prior from prior->t_reached, started
 * from `from`) to dir/segments.csv, written whole and renamed; the first
 * continuation also records the first segment.  0, or -1 with err. */
int bd_segments_record(int dfd, const char *dir, const bd_run_result *prior, const bd_run_result *r,
                       const char *from, char *err, size_t errlen);
void bd_outdir_release(bd_outdir *od);

/* ------------------------------------------------------------- case io ----- */
/* Read a YAML case.  Returns 0, or 2 with a message "file:line:col: key: ..."
 * in err (bad input: exit status 2). */
int bd_case_read(const char *path, bd_spec *s, char *err, size_t errlen);
/* The same with command-line overrides sets[0..nsets-1], each "dotted.key=value"
 * (beam.segment_length=1, chain.bodies[2].mass=3, base.rotation.omega=[0,0,0.5]),
 * applied in order to the file's YAML tree before it is validated; a missing
 * key (and missing mappings on its path) is added.  Errors at an override say
 * "file: --set KEY=VALUE: key: ..." instead of "file:line:col: key: ...".
 * bd_case_read(p, s, e, n) == bd_case_read_set(p, NULL, 0, s, e, n). */
int bd_case_read_set(const char *path, const char *const *sets, int nsets, bd_spec *s, char *err,
                     size_t errlen);
/* The same for a case held in memory (buf, len bytes); name stands for the
 * file in messages and gives the default case name. */
int bd_case_read_buffer(const char *name, const char *buf, size_t len, const char *const *sets, int nsets,
                        bd_spec *s, char *err, size_t errlen);
/* A case of several booms on one base (`beams:`, docs/case-format.md):
 * boom k's spec (the case's base: and run: with its own beam keys and
 * deployment), its compiled model and name, and the tree over them
 * (tree.boom[k] = model[k], tree.C[k] and tree.o[k] its frame and exit).
 * Every model has the same t_run and t_end (a boom whose deployment ends
 * sooner runs on at its final length).  The reader owns everything:
 * bd_case_tree_free. */
typedef struct bd_case_tree {
  int K;
  char name[128];                  /* the case's name */
  char boom_name[BD_TREE_MAX][64]; /* [A-Za-z0-9_], unique */
  bd_spec spec[BD_TREE_MAX];
  bd_model *model[BD_TREE_MAX];
  bd_tree tree;
} bd_case_tree;
/* 1 when the case (path with sets) has a top-level `beams:` (read it with
 * bd_case_tree_read_set), else 0 (also when it does not load: bd_case_read
 * says why). */
int bd_case_is_tree(const char *path, const char *const *sets, int nsets);
/* Read, compile and check a `beams:` case: 0, or 2 with err (FILE:LINE:COL:
 * KEY: ...) and ct left empty.  buf non-NULL: the case's text (len bytes),
 * path naming it in messages. */
int bd_case_tree_read_set(const char *path, const char *const *sets, int nsets, bd_case_tree *ct, char *err,
                          size_t errlen);
int bd_case_tree_read_buffer(const char *name, const char *buf, size_t len, const char *const *sets, int nsets,
                             bd_case_tree *ct, char *err, size_t errlen);
void bd_case_tree_free(bd_case_tree *ct);
/* err = "FILE:LINE:COL: KEY: MSG" for msg = "KEY: MSG" (bd_model_validate's)
 * about the case read from path with sets: the position of KEY in the file
 * (or the override that gave it; its section when it is a default).  2. */
int bd_case_locate(const char *path, const char *const *sets, int nsets, const char *msg, char *err,
                   size_t errlen);
/* Limits of the case reader, enforced while parsing (docs/user-guide.md, Faults and limits). */
#define BD_CASE_MAXBYTES (1 << 20) /* bytes in a case file */
#define BD_CASE_MAXDEPTH 64        /* levels of nested lists and mappings */
#define BD_CASE_MAXNODES 100000    /* YAML nodes, aliases expanded */
#define BD_CASE_MAXTEXT (4 << 20)  /* bytes of scalar text, aliases expanded */
#define BD_NUMBER_MAXLEN 64        /* characters in one number */
/* The case reader's number rule: decimal notation only (digits, sign, '.',
 * exponent: 1, -2.5, 1e10, .5; no hex, inf, nan), at most BD_NUMBER_MAXLEN
 * characters, the whole text, finite and not out of double's range (1e-400
 * and 1e400 are refused, not rounded to 0 or inf).  0 and *x, or -1 (not
 * a number), -2 (beyond the range of a double). */
int bd_parse_number(const char *text, size_t len, double *x);
/* Write the case as run (the file with the overrides applied, validated) as
 * YAML to out_path (NULL: stdout), headed by a comment naming the file and the
 * overrides; reading it back gives the same spec.  0, or 2 with err set. */
int bd_case_write_set(const char *path, const char *const *sets, int nsets, const char *out_path,
                      char *err, size_t errlen);
/* The same into the open stream f (out: its name, for messages), which is
 * flushed, not closed: a run writes its case.yaml and restart.yaml through
 * its folder's descriptor this way.  base: where an initial.state_file is
 * found when the case is checked (the restart.yaml being written), NULL:
 * beside path.  0, or 2 with err set. */
int bd_case_write_stream(const char *path, const char *const *sets, int nsets, FILE *f, const char *out,
                         const char *base, char *err, size_t errlen);
/* Print the compiled model (bodies, DOF, stiffness) for `boomdyn check`. */
void bd_model_print(const bd_model *m, const bd_instant *in, FILE *out);

#endif
