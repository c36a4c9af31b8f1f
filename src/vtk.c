/* ParaView frames of a beam run (a format, internal to the library): one VTK
 * XML PolyData file per frame, DIR/vtk/beam_NNNNN.vtp.  The writer (output.c)
 * calls it and lists each frame with its time in DIR/beam.pvd; it calls
 * nothing above the model and the observation.
 *
 * A frame is the beam in the base frame B as one polyline: O, the anchor A,
 * then the outer end of every link from the root link to the tip (n + 2
 * points; for both mass models the link ends, not the mass centres).  Point
 * data: `moment`, the bending moment at the joint there (N m; signed for a
 * planar beam as in shapes.csv, the magnitude of the two hinge moments for a
 * spatial one; 0 at O and at the tip), and `velocity`, the point's velocity
 * relative to B (m/s, B components; d' e at A). */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "boomdyn.h"
#include "vtk.h"

/* the link ends and their velocities relative to B, [3 (n + 2)] each */
static void link_ends(const bd_model *m, const bd_instant *in, const double *y, double *pos, double *vel, double *P,
                      double *V, double *M) {
  const int n = in->n, dpj = m->dpj;
  bd_beam_ends(m, in, y, y + in->N, pos, vel);
  for (int c = 0; c < 3; c++) {
    P[c] = 0;
    V[c] = 0;
    P[3 + c] = in->d * m->anchor_dir[c];
    V[3 + c] = in->dd * m->anchor_dir[c];
  }
  M[0] = 0;
  for (int j = n; j >= 1; j--) { /* link j: body (j - 1) dpj, its outer end at point pt */
    int k = (j - 1) * dpj, pt = 2 + (n - j);
    memcpy(&P[3 * pt], &pos[3 * k], 3 * sizeof(double));
    memcpy(&V[3 * pt], &vel[3 * k], 3 * sizeof(double));
    M[pt - 1] = bd_joint_moment(m, in, y, j, NULL); /* joint j, the inner end of link j */
  }
  M[n + 1] = 0; /* the tip */
}

static void darray(FILE *f, const char *name, int ncomp, const double *v, int count) {
  fprintf(f, "        <DataArray type=\"Float64\"%s%s%s NumberOfComponents=\"%d\" format=\"ascii\">\n         ",
          name ? " Name=\"" : "", name ? name : "", name ? "\"" : "", ncomp);
  for (int i = 0; i < count * ncomp; i++) fprintf(f, " %.12g", v[i]);
  fprintf(f, "\n        </DataArray>\n");
}

size_t bd_vtk_scratch(int nmax) { return 6 * (size_t)nmax + 7 * ((size_t)nmax + 2); }

int bd_vtk_write(int vfd, const char *vdir, int index, const bd_model *m, const bd_instant *in, const double *y,
                 double *scratch, char *err, size_t errlen) {
  const int np = in->n + 2;
  double *pos = scratch, *vel = pos + 3 * (size_t)m->nmax, *P = vel + 3 * (size_t)m->nmax;
  double *V = P + 3 * (size_t)np, *M = V + 3 * (size_t)np;
  link_ends(m, in, y, pos, vel, P, V, M);
  char name[64], tmp[64];
  snprintf(name, sizeof name, "beam_%05d.vtp", index);
  snprintf(tmp, sizeof tmp, ".beam_%05d.vtp.tmp", index);
  /* a fresh file, never through a link or into another's file (O_EXCL) */
  if (unlinkat(vfd, tmp, 0) && errno != ENOENT) {
    snprintf(err, errlen, "%s/%s: cannot write: %s", vdir, tmp, strerror(errno));
    return -1;
  }
  int fd = openat(vfd, tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  FILE *f = fd < 0 ? NULL : fdopen(fd, "w");
  if (!f) {
    snprintf(err, errlen, "%s/%s: cannot write: %s", vdir, tmp, strerror(errno));
    if (fd >= 0) close(fd);
    return -1;
  }
  fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
             "  <PolyData>\n    <Piece NumberOfPoints=\"%d\" NumberOfVerts=\"0\" NumberOfLines=\"1\" "
             "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n      <PointData Scalars=\"moment\" Vectors=\"velocity\">\n",
          np);
  darray(f, "moment", 1, M, np);
  darray(f, "velocity", 3, V, np);
  fprintf(f, "      </PointData>\n      <Points>\n");
  darray(f, NULL, 3, P, np);
  fprintf(f, "      </Points>\n      <Lines>\n        <DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n         ");
  for (int i = 0; i < np; i++) fprintf(f, " %d", i);
  fprintf(f, "\n        </DataArray>\n        <DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n"
             "          %d\n        </DataArray>\n      </Lines>\n    </Piece>\n  </PolyData>\n</VTKFile>\n",
          np);
  int bad = ferror(f);
  if (fclose(f) || bad || renameat(vfd, tmp, vfd, name)) {
    snprintf(err, errlen, "%s/%s: cannot write: %s", vdir, name, strerror(errno ? errno : EIO));
    unlinkat(vfd, tmp, 0);
    return -1;
  }
  return 0;
}
