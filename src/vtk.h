/* ParaView frames (vtk.c), a format the writers (output.c: a beam;
 * treevtk.c: a tree) call. */
#ifndef BD_VTK_H
#define BD_VTK_H
#include <stddef.h>
#include <stdio.h>

#include "boomdyn.h"

/* doubles of scratch bd_vtk_write needs for a model of nmax bodies */
size_t bd_vtk_scratch(int nmax);
/* s between frames for a run from t_first: run.vtk_interval, or by default
 * every k-th output row (at most about 200 frames); 0: at every row */
double bd_vtk_period(const bd_model *m, double t_first);
/* DIR/vtk (made if need be) opened relative to dfd, never through a link;
 * vdir gets its path.  The descriptor, or -1 with err. */
int bd_vtk_dir(int dfd, const char *dir, char *vdir, size_t vlen, char *err, size_t errlen);
/* remove the frames beam_NNNNN.vtp with NNNNN >= keep and every temporary */
void bd_vtk_clear(int vfd, int keep);
/* beam.pvd: its head, one frame's entry, its end */
void bd_vtk_pvd_head(FILE *f);
void bd_vtk_pvd_entry(FILE *f, double t, int index);
extern const char bd_vtk_pvd_end[];
/* Frame index as beam_NNNNN.vtp in the folder vfd (vdir: its path, for
 * messages), written under a temporary name made with O_EXCL | O_NOFOLLOW
 * and renamed into place.  0, or -1 with err set. */
int bd_vtk_write(int vfd, const char *vdir, int index, const bd_model *m, const bd_instant *in, const double *y,
                 double *scratch, char *err, size_t errlen);
/* The pieces of bd_vtk_write.  A beam's points O, A, the link ends (n + 2 of
 * P, V, M) in its base frame; scratch: [6 nmax]. */
void bd_vtk_link_ends(const bd_model *m, const bd_instant *in, const double *y, double *scratch, double *P, double *V,
                      double *M);
/* the frame's temporary opened and its head written: the stream, or NULL with err */
FILE *bd_vtk_open(int vfd, const char *vdir, int index, char *err, size_t errlen);
/* one piece: np points P with point data moment M, velocity V (and boom, an
 * index, when >= 0); one polyline through them, or nquad quadrilaterals
 * (quad: 4 point indices each) */
void bd_vtk_piece(FILE *f, int np, const double *P, const double *V, const double *M, int boom, int nquad,
                  const int *quad);
/* the frame's end written, closed, renamed into place: 0, or -1 with err */
int bd_vtk_close(FILE *f, int vfd, const char *vdir, int index, char *err, size_t errlen);
#endif
