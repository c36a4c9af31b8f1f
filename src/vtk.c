/* ParaView output of a beam run (internal to the library, output.c owns the
 * files): DIR/vtk/beam_NNNNN.vtp, one VTK XML PolyData file per frame, and
 * DIR/beam.pvd, the collection that gives each frame its time.
 *
 * A frame is the beam in the base frame B as one polyline: O, the anchor A,
 * then the outer end of every link from the root link to the tip (n + 2
 * points; for both mass models the link ends, not the mass centres).  Point
 * data: `moment`, the bending moment at the joint there (N m; signed for a
 * planar beam as in shapes.csv, the magnitude of the two hinge moments for a
 * spatial one; 0 at O and at the tip), and `velocity`, the point's velocity
 * relative to B (m/s, B components; d' e at A). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "boomdyn.h"
#include "output.h"

/* the link ends and their velocities relative to B, [3 (n + 2)] each */
static void link_ends(const bd_model *m, const bd_instant *in, const double *y, bd_output *o, double *P, double *V,
                      double *M) {
  const int n = in->n, dpj = m->dpj;
  bd_beam_ends(m, in, y, y + in->N, o->pos, o->vel);
  for (int c = 0; c < 3; c++) {
    P[c] = 0;
    V[c] = 0;
    P[3 + c] = in->d * m->anchor_dir[c];
    V[3 + c] = in->dd * m->anchor_dir[c];
  }
  M[0] = 0;
  for (int j = n; j >= 1; j--) { /* link j: body (j - 1) dpj, its outer end at point pt */
    int k = (j - 1) * dpj, pt = 2 + (n - j);
    memcpy(&P[3 * pt], &o->pos[3 * k], 3 * sizeof(double));
    memcpy(&V[3 * pt], &o->vel[3 * k], 3 * sizeof(double));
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

int bd_vtk_frame(bd_output *o, const bd_model *m, const bd_instant *in, const double *y, char *err, size_t errlen) {
  const int np = in->n + 2;
  double *P = o->vtkbuf, *V = P + 3 * (size_t)np, *M = V + 3 * (size_t)np;
  link_ends(m, in, y, o, P, V, M);
  char name[64], path[1200], tmp[1200];
  snprintf(name, sizeof name, "vtk/beam_%05d.vtp", o->nvtk);
  snprintf(path, sizeof path, "%s/%s", o->dir, name);
  snprintf(tmp, sizeof tmp, "%s/vtk/.beam_%05d.vtp.tmp", o->dir, o->nvtk);
  FILE *f = fopen(tmp, "w");
  if (!f) { snprintf(err, errlen, "%s: cannot write: %s", tmp, strerror(errno)); return -1; }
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
  if (fclose(f) || bad || rename(tmp, path)) {
    snprintf(err, errlen, "%s: cannot write: %s", path, strerror(errno ? errno : EIO));
    remove(tmp);
    return -1;
  }
  fprintf(o->pvd, "    <DataSet timestep=\"%.12g\" group=\"\" part=\"0\" file=\"%s\"/>\n", in->t, name);
  o->nvtk++;
  return 0;
}
