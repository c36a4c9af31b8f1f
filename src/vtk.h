/* ParaView frames (vtk.c), a format the writer (output.c) calls. */
#ifndef BD_VTK_H
#define BD_VTK_H
#include <stddef.h>

#include "boomdyn.h"

/* doubles of scratch bd_vtk_write needs for a model of nmax bodies */
size_t bd_vtk_scratch(int nmax);
/* Frame index as beam_NNNNN.vtp in the folder vfd (vdir: its path, for
 * messages), written under a temporary name made with O_EXCL | O_NOFOLLOW
 * and renamed into place.  0, or -1 with err set. */
int bd_vtk_write(int vfd, const char *vdir, int index, const bd_model *m, const bd_instant *in, const double *y,
                 double *scratch, char *err, size_t errlen);
#endif
