/* The free base's pieces shared by freebase.c (one chain) and tree.c (a tree
 * of chains on B): docs/theory.md 13.3 steps 1-3 and 5.  Internal. */
#ifndef BD_FREEBASE_H
#define BD_FREEBASE_H

#include "boomdyn.h"

/* rows of the 6-vectors (a_1, a_2, a_3, alpha_1, alpha_2, alpha_3) a planar
 * free base solves, and all six */
extern const int BD_FB_PLANE[3];
extern const int BD_FB_ALL[6];

/* S = v~ (S x = v x x) */
void bd_fb_skew(double *S, const double *v);
/* P <- T^T P T, X <- T^T X (Eqs. 13, 14): the wrench at a point moved to a point r before it */
void bd_fb_shift6(double *P, double *X, const double *r);
/* P <- R P R^T, X <- R X with R = diag(C, C) */
void bd_fb_rotate6(double *P, double *X, const double *C);
/* Cholesky solve of P a = b on the rows idx (n of them), the other entries of a zero.  0, or -1. */
int bd_fb_spd_solve(const double *P, const double *b, const int *idx, int n, double *a);
/* Steps 1-3: the chain's passes at zero base acceleration (udot gets their
 * u'), the root hinge articulated, moved to O with OA and the recoil added:
 * the wrench O applies on the beam outside it is P (a_O, alpha_B) + X, B basis. */
int bd_fb_chain_articulate(const bd_model *m, bd_work *ws, const bd_instant *in, const double *q, const double *u,
                           double *udot, double *P, double *X);
/* Step 5: the outward pass of the base acceleration a = (a_O, alpha_B) (O, B
 * basis) added to udot, the root wrench completed, in's a_O, alpha_B, a_A set. */
void bd_fb_chain_outward(const bd_model *m, bd_work *ws, bd_instant *in, const double *a, double *udot);

/* w_B and v_O (B basis) of the base state xb (docs/theory.md 13.5) */
void bd_fb_velocity(int planar, const double *xb, double w[3], double vO[3]);
/* e <- e / |e| (a quaternion, 4 numbers) */
void bd_fb_quat_unit(double *e);
/* B's attitude as the outputs give it (planar: the angle in att[0], the rest 0;
 * spatial: the unit quaternion, scalar first) and O's position (N basis) of xb */
void bd_fb_pose(int planar, const double *xb, double att[4], double pos[3]);
/* C_NB of the base state xb (planar: about b3 from the start; spatial: C_NB0 R(e)) */
void bd_fb_attitude(int planar, const double *C_NB0, const double *xb, double C_NB[9]);
/* xbdot from the base's accelerations acc = (a_O, alpha_B) (docs/theory.md 13.5) */
void bd_fb_rates(int planar, const double *C_NB0, const double *xb, const double *acc, double *xbdot);

/* Step 4's system: adds B's M_B (mass MR, first moment s, inertia J about O)
 * to P and sets b = (F, T + com x F) - X - (w x (w x s), w x J w); T is changed. */
void bd_fb_base_system(double *P, const double *X, double MR, const double *s, const double *J, const double *w,
                       const double *com, const double *F, double *T, double *b);
/* A body's share of the momenta about O: mass mk, central inertia I (its
 * basis, C to B's), mass centre r, velocity v, angular velocity wa: adds
 * mk v to p, mk r to S, r x mk v + C I C^T wa to HO. */
void bd_fb_body_momentum(double mk, const double *I, const double *C, const double *r, const double *v,
                         const double *wa, double *p, double *S, double *HO);
/* From B's basis and O to N: p = C pB, H about the mass centre S / MT from
 * HO, rG from N's origin (planar: the plane's rows). */
void bd_fb_momenta_in_N(int planar, const double *C_NB0, const double *xb, const double *S, double MT,
                        const double *pB, const double *HO, double p[3], double H[3], double rG[3]);

/* A momentum's rows the base's velocities can set: planar (p1, p2, H3), spatial (p, H). */
void bd_fb_momentum_rows(int planar, const double p[3], const double H[3], double *f);
/* After an event (docs/theory.md 13.6): change B's velocities in xb so that
 * the rows of the system's momenta, rows(ctx, xb, f) (affine in them), are
 * those of p0, H0 again.  dv, dw (may be NULL): the size of the change of
 * v_O and w_B.  0, or -1 (a singular system). */
int bd_fb_conserve(int planar, void (*rows)(void *ctx, const double *xb, double *f), void *ctx, double *xb,
                   const double p0[3], const double H0[3], double *dv, double *dw);

#endif
