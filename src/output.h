/* Result files of a run (internal to the library; output.c). */
#ifndef BD_OUTPUT_H
#define BD_OUTPUT_H
#include <stdio.h>

#include "boomdyn.h"

enum { BD_OUT_HIST, BD_OUT_EV, BD_OUT_SUM, BD_OUT_SHP, BD_OUT_PVD, BD_OUT_FRQ, BD_NOUT };

typedef struct bd_output {
  int dfd, vfd;          /* the run folder and DIR/vtk: every file is made relative to them */
  int own_dfd;           /* dfd was opened here (no claimed folder given) */
  char dir[1024], vdir[1100]; /* their paths, for messages */
  int used[BD_NOUT];     /* the file's temporary .NAME.tmp exists (history ... frequencies) */
  FILE *hist, *ev, *shp, *pvd, *frq;
  double *hz;            /* [frequencies] */
  double *pos;           /* [3 nmax] scratch for shapes */
  double *vtkbuf;        /* ParaView frames (vtk.c) */
  int nvtk;              /* frames written (a continued run: with the earlier run's) */
  char *oldworst;        /* a continued run: the earlier run's worst-shape rows of shapes.csv */
  int wrote_worst;       /* this run wrote a worst (or tension) shape */
  int werr, wfile;       /* the first failed write: its errno and file (BD_OUT_*), werr 0: none */
  int data_closed, data_rc; /* bd_output_close_data done, and how */
  char data_err[1200];
} bd_output;

/* Open the files in dir: dfd its descriptor (a claimed folder, bd_outdir), or
 * -1 to create dir and open it here.  cont_t: NaN for a new run; for a run
 * that continues the one in dir from cont_t (boomdyn continue), each file
 * starts with that run's rows up to cont_t (the header must be the same),
 * its ParaView frames up to cont_t are kept and numbered on, and its worst
 * shape is kept unless this run finds a worse one.  0, or -1 with err set. */
int bd_output_open(bd_output *o, const bd_model *m, const char *dir, int dfd, double cont_t, char *err,
                   size_t errlen);
void bd_output_row(bd_output *o, const bd_model *m, const bd_obs *ob);
void bd_output_event(bd_output *o, double t, const char *kind, int nb, int na, double length, double rp,
                     double rv, double energy_jump);
/* beam shape in B at one instant: every particle, the anchor A and O, with
 * the bending moment at each joint (kind: "snapshot" or "worst") */
void bd_output_shape(bd_output *o, const bd_model *m, const bd_instant *in, const double *y, const char *kind);
/* The first write that failed (a full disk, a file size limit), as
 * "DIR/history.csv: cannot write: No space left on device" in err; 0 if none. */
int bd_output_failed(const bd_output *o, char *err, size_t errlen);
/* A new file name in the folder dfd, for writing: what had the name is
 * removed, then it is made with O_CREAT | O_EXCL | O_NOFOLLOW (never a link
 * followed, never another's file written).  A descriptor, or -1 (errno). */
int bd_create_at(int dfd, const char *name);
/* Cut the file dfd/name after its last newline: only complete rows remain.
 * Async-signal-safe (openat, lseek, pread, ftruncate, close): the crash path
 * of boomdyn run uses it too. */
void bd_keep_complete_rows(int dfd, const char *name);
/* one ParaView frame (DIR/vtk/beam_NNNNN.vtp, listed in DIR/beam.pvd); 0 or -1 with err */
int bd_output_vtk(bd_output *o, const bd_model *m, const bd_instant *in, const double *y, char *err, size_t errlen);
/* one row of frequencies.csv (run.frequencies): the natural frequencies of the
 * chain at t with the base motion frozen (bd_modes); 0 or -1 with err */
int bd_output_frequencies(bd_output *o, const bd_model *m, const bd_instant *in, char *err, size_t errlen);
/* A checkpoint: every data file's complete rows so far under its final name
 * (beam.pvd closed), and summary.json saying "running" with r (the maxima and
 * the instant so far, r->t_reached the last row's time), each written whole
 * and renamed into place, and synced.  0, or -1 with err (a failed write,
 * kept as the run's first failure). */
int bd_output_checkpoint(bd_output *o, const bd_model *m, const bd_run_result *r, char *err, size_t errlen);
/* The data files closed and renamed into place (complete rows, even after a
 * failed write), before summary.json: the run's restart file goes between
 * them, so that whatever ends the process the rows and the restart agree.
 * 0, or -1 (the reason kept for bd_output_close).  Once only. */
int bd_output_close_data(bd_output *o);
/* write summary.json and move all files into place; a file a write failed in
 * keeps its complete rows (cut after its last newline), no temporary file is
 * left; -1 with err set when any write, close or rename failed */
int bd_output_close(bd_output *o, const bd_model *m, const bd_run_result *r, char *err, size_t errlen);
/* The header line of file which (BD_OUT_HIST, _EV, _SHP, _FRQ) for model m,
 * from the same column lists as units.csv (units.c). */
void bd_output_header(FILE *f, const bd_model *m, int which);
/* DIR/units.csv: the unit of every column and summary value (units.c); 0, or -1 with err */
int bd_write_units(int dfd, const char *dir, const bd_model *m, char *err, size_t errlen);
/* s as a JSON string, quoted and escaped (summary.json) */
void bd_out_jstr(FILE *f, const char *s);
/* remove the temporary files (a run that could not start) */
void bd_output_abort(bd_output *o);
#endif
