/* Result files of a run (internal to the library). */
#ifndef BD_OUTPUT_H
#define BD_OUTPUT_H
#include <stdio.h>

#include "boomdyn.h"

typedef struct bd_output {
  char dir[1024];
  char tmp[6][1100], final[6][1100]; /* history, events, summary, shapes, beam.pvd, frequencies */
  FILE *hist, *ev, *shp, *pvd, *frq;
  double *hz;            /* [frequencies] */
  double *pos;           /* [3 nmax] scratch for shapes */
  double *vel, *vtkbuf;  /* ParaView frames (vtk.c) */
  int nvtk;              /* frames written */
  int werr, wfile;       /* the first failed write: its errno and file (index above), werr 0: none */
} bd_output;

int bd_output_open(bd_output *o, const bd_model *m, const char *dir, char *err, size_t errlen);
void bd_output_row(bd_output *o, const bd_model *m, const bd_obs *ob);
void bd_output_event(bd_output *o, double t, const char *kind, int nb, int na, double length, double rp,
                     double rv, double energy_jump);
/* beam shape in B at one instant: every particle, the anchor A and O, with
 * the bending moment at each joint (kind: "snapshot" or "worst") */
void bd_output_shape(bd_output *o, const bd_model *m, const bd_instant *in, const double *y, const char *kind);
/* The first write that failed (a full disk, a file size limit), as
 * "DIR/history.csv: cannot write: No space left on device" in err; 0 if none. */
int bd_output_failed(const bd_output *o, char *err, size_t errlen);
/* Cut the file at path after its last newline: only complete rows remain.
 * Async-signal-safe (open, lseek, pread, ftruncate, close): the crash path
 * of boomdyn run uses it too. */
void bd_keep_complete_rows(const char *path);
/* one ParaView frame (DIR/vtk/beam_NNNNN.vtp, listed in DIR/beam.pvd); 0 or -1 with err */
int bd_output_vtk(bd_output *o, const bd_model *m, const bd_instant *in, const double *y, char *err, size_t errlen);
/* the bending moment at beam joint j (the inner end of link j), N m: signed
 * for a planar beam, the magnitude for a spatial one, whose in-plane (about
 * b3) and out-of-plane (about b2) parts go to comp[0], comp[1] (may be NULL) */
double bd_joint_moment(const bd_model *m, const bd_instant *in, const double *y, int j, double comp[2]);
int bd_vtk_frame(bd_output *o, const bd_model *m, const bd_instant *in, const double *y, char *err, size_t errlen);
/* one row of frequencies.csv (run.frequencies): the natural frequencies of the
 * chain at t with the base motion frozen (bd_modes); 0 or -1 with err */
int bd_output_frequencies(bd_output *o, const bd_model *m, const bd_instant *in, char *err, size_t errlen);
/* write summary.json and move all files into place; a file a write failed in
 * keeps its complete rows (cut after its last newline), no temporary file is
 * left; -1 with err set when any write, close or rename failed */
int bd_output_close(bd_output *o, const bd_model *m, const bd_run_result *r, char *err, size_t errlen);
/* remove the temporary files (a run that could not start) */
void bd_output_abort(bd_output *o);
#endif
