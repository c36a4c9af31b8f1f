/* The state of one run of a tree (internal to bd_tree_run; docs/theory.md
 * 13.9, docs/development.md):
 *   treerun.c  set-up, the solver (CVODE: Adams or BDF with a dense or GMRES
 *              linear solver), the right-hand side and root functions, the
 *              loop, the link events of each boom and a free B's momenta
 *   treeout.c  the observation of every boom, history.csv, events.csv,
 *              summary.json, beam.pvd (temporaries renamed when complete)
 *   treevtk.c  the ParaView frames vtk/beam_NNNNN.vtp
 * One trun per bd_tree_run call, on its stack. */
#ifndef BD_TREERUN_H
#define BD_TREERUN_H
#include <stdio.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nonlinearsolver.h>

#include "boomdyn.h"

typedef struct trun {
  const bd_tree *T;
  const bd_tree_run_opts *o;
  const bd_model *m0;        /* boom 1: the run's settings, a prescribed B's motion */
  int K, nb;                 /* booms; B's state components (0 prescribed) */
  int n[BD_TREE_MAX], N[BD_TREE_MAX], nfinal[BD_TREE_MAX], Nt;
  int ext[BD_TREE_MAX], ret[BD_TREE_MAX];
  const char *name[BD_TREE_MAX];
  char defname[BD_TREE_MAX][16];
  bd_tree_work *W;
  bd_remap *rm[BD_TREE_MAX];             /* booms that retract */
  bd_observer *ob[BD_TREE_MAX], *obr[BD_TREE_MAX]; /* observations; the right-hand side's power */
  double *y, *ynew, *ud, *work;          /* [ycap] states, [sum nmax] u', [18 max nmax] kinematics */
  double t0, t1, tseg_end, t_ev;   /* the run's span; the corner ahead; an event's instant */
  double *bp;                            /* the motion's corners, every boom's */
  int nbp, ibp;
  /* the solver */
  SUNContext ctx;
  void *cv;
  N_Vector yv, vtmp;
  SUNMatrix A;
  SUNLinearSolver LS;
  SUNNonlinearSolver NLS;
  int lmm, linsol, maxord;               /* CV_ADAMS or CV_BDF; 0 fixed point, 1 dense, 2 GMRES, 3 GMRES with
                                          * each boom's order-n preconditioner; order cap or 0 */
  bd_work *wp[BD_TREE_MAX];              /* the preconditioner's factors, per boom (linsol 3) */
  double *arm, *kd, *ptmp, gamma;        /* [sum nmax] armature and stiffness, [max nmax] scratch; its gamma */
  char solver[96];
  int nroot, rootk[BD_TREE_MAX];
  double rtol, atol, wscale;
  long steps, rhs_evals, since_row;
  char cverr[300];
  /* the energy balance: work and dissipation folded at each build, events' jumps */
  double W0, D0, J, E0, bal_max, bal_scale;
  /* a free B: momenta before an event, at the first row, the drifts' scales */
  double pev[3], Hev[3], p0[3], H0[3], hscale, pscale, dh, dpm, nut_max, rpm0, rpm1;
  double dv_max[2], dw_max[2];           /* the largest change of B's v_O, w_B at a link event [0], at a stop [1] */
  double max_moment[BD_TREE_MAX], max_axial[BD_TREE_MAX], remap_pos[BD_TREE_MAX];
  /* files */
  int dfd, own_dfd, werr;
  FILE *hist, *ev, *pvd;
  int used[4];                           /* history, events, summary, beam.pvd */
  char dir[BD_OUTDIR_MAX + 1];
  /* ParaView frames (treevtk.c): DIR/vtk, frames written, the next one's time */
  int vfd, nvtk;
  long kvtk;
  double tvtk, dtvtk, box[24], *vtkbuf; /* B's box's corners in B; scratch (the points from vtkbuf + vtkoff) */
  size_t vtkoff;
  char vdir[BD_OUTDIR_MAX + 8], vtkerr[BD_OUTDIR_MAX + 100];
  long rows;
  double t_row;
} trun;

static inline int trun_side(const trun *R, double t) { return t >= R->tseg_end ? -1 : +1; }
static inline int trun_ny(const trun *R) { return 2 * R->Nt + R->nb + 2; } /* q, u, xb, W_in, D */

/* treerun.c: every boom's instant at t (a prescribed B's motion put in; a free B's by bd_tree_accel) */
void bd_trun_instants(const trun *R, double t, int side, bd_instant *in);
/* treeout.c */
int bd_trun_observe(trun *R, double t, const double *y, int side, bd_instant *in, bd_obs *ob);
int bd_trun_energy(trun *R, double t, const double *y, int side, double *E);
void bd_trun_momenta(trun *R, double t, const double *y, int side, double p[3], double H[3], double rG[3]);
int bd_trun_row(trun *R, double t, const double *y, double W, double D);
void bd_trun_sample(trun *R, const bd_obs *ob);
int bd_trun_files_open(trun *R, char *err, size_t errlen);
void bd_trun_event_row(trun *R, double t, int k, const char *kind, int nb, int na, double dv, double dw,
                       double jump);
void bd_trun_files_abort(trun *R); /* a run that could not start: no files left */
int bd_trun_files_close(trun *R, bd_tree_run_result *res, char *err, size_t errlen);
void bd_trun_warn(bd_tree_run_result *res, const char *fmt, double a, double b);
/* treevtk.c: DIR/vtk and B's box (0, or -1 with err); the frame of a row, when due (a failure in R->werr,
 * R->vtkerr); the folder closed and the scratch freed */
int bd_trun_vtk_open(trun *R, char *err, size_t errlen);
void bd_trun_vtk_row(trun *R, double t, const double *y, const bd_instant *in);
void bd_trun_vtk_free(trun *R);
#endif
