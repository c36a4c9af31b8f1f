/* ParaView frames (a format, internal to the library): one VTK XML PolyData
 * file per frame, DIR/vtk/beam_NNNNN.vtp, listed with its time in DIR/beam.pvd.
 * The single beam's writer (output.c) and a tree's (treevtk.c) call it; it
 * calls nothing above the model and the observation.
 *
 * A beam's frame is the beam in the base frame B as one polyline: O, the
 * anchor A, then the outer end of every link from the root link to the tip
 * (n + 2 points; for both mass models the link ends, not the mass centres).
 * Point data: `moment`, the bending moment at the joint there (N m; signed
 * for a planar beam as in shapes.csv, the magnitude of the two hinge moments
 * for a spatial one; 0 at O and at the tip), and `velocity`, the point's
 * velocity relative to B (m/s, B components; d' e at A).  A tree's frame has
 * one such piece per boom and one for B (treevtk.c). */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "boomdyn.h"
#include "vtk.h"

void bd_vtk_link_ends(const bd_model *m, const bd_instant *in, const double *y, double *scratch, double *P, double *V,
                      double *M) {
  const int n = in->n, dpj = m->dpj;
  double *pos = scratch, *vel = pos + 3 * (size_t)m->nmax;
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

double bd_vtk_period(const bd_model *m, double t_first) {
  /* every vtk_interval s, or by default at every k-th output row so that a
   * run writes at most about 200 frames */
  if (m->run.vtk_interval >= 0 || !(m->t_end > t_first)) return m->run.vtk_interval > 0 ? m->run.vtk_interval : 0;
  return m->run.output_interval * ceil((m->t_end - t_first) / (200 * m->run.output_interval) - 1e-9);
}

int bd_vtk_dir(int dfd, const char *dir, char *vdir, size_t vlen, char *err, size_t errlen) {
  snprintf(vdir, vlen, "%s/vtk", dir);
  if (mkdirat(dfd, "vtk", 0777) && errno != EEXIST) {
    snprintf(err, errlen, "%s: cannot create directory: %s", vdir, strerror(errno));
    return -1;
  }
  int vfd = openat(dfd, "vtk", O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (vfd < 0)
    snprintf(err, errlen, "%s: %s", vdir,
             errno == ELOOP || errno == ENOTDIR ? "not a folder (a symbolic link?): boomdyn does not follow links "
                                                  "in its run folder (remove it)" : strerror(errno));
  return vfd;
}

void bd_vtk_clear(int vfd, int keep) {
  int cfd = dup(vfd);
  DIR *dd = cfd < 0 ? NULL : fdopendir(cfd);
  if (!dd) {
    if (cfd >= 0) close(cfd);
    return;
  }
  struct dirent *de;
  while ((de = readdir(dd))) {
    int tmpf = !strncmp(de->d_name, ".beam_", 6);
    if (!tmpf && strncmp(de->d_name, "beam_", 5)) continue;
    if (tmpf || atoi(de->d_name + 5) >= keep) unlinkat(vfd, de->d_name, 0);
  }
  closedir(dd);
}

const char bd_vtk_pvd_end[] = "  </Collection>\n</VTKFile>\n";

void bd_vtk_pvd_head(FILE *f) {
  fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n");
}

void bd_vtk_pvd_entry(FILE *f, double t, int index) {
  fprintf(f, "    <DataSet timestep=\"%.12g\" group=\"\" part=\"0\" file=\"vtk/beam_%05d.vtp\"/>\n", t, index);
}

FILE *bd_vtk_open(int vfd, const char *vdir, int index, char *err, size_t errlen) {
  char tmp[64];
  snprintf(tmp, sizeof tmp, ".beam_%05d.vtp.tmp", index);
  /* a fresh file, never through a link or into another's file (O_EXCL) */
  if (unlinkat(vfd, tmp, 0) && errno != ENOENT) {
    snprintf(err, errlen, "%s/%s: cannot write: %s", vdir, tmp, strerror(errno));
    return NULL;
  }
  int fd = openat(vfd, tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  FILE *f = fd < 0 ? NULL : fdopen(fd, "w");
  if (!f) {
    snprintf(err, errlen, "%s/%s: cannot write: %s", vdir, tmp, strerror(errno));
    if (fd >= 0) close(fd);
    return NULL;
  }
  fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
             "  <PolyData>\n");
  return f;
}

void bd_vtk_piece(FILE *f, int np, const double *P, const double *V, const double *M, int boom, int nquad,
                  const int *quad) {
  fprintf(f, "    <Piece NumberOfPoints=\"%d\" NumberOfVerts=\"0\" NumberOfLines=\"%d\" NumberOfStrips=\"0\" "
             "NumberOfPolys=\"%d\">\n      <PointData Scalars=\"moment\" Vectors=\"velocity\">\n",
          np, nquad ? 0 : 1, nquad);
  darray(f, "moment", 1, M, np);
  darray(f, "velocity", 3, V, np);
  if (boom >= 0) {
    fprintf(f, "        <DataArray type=\"Int32\" Name=\"boom\" NumberOfComponents=\"1\" format=\"ascii\">\n         ");
    for (int i = 0; i < np; i++) fprintf(f, " %d", boom);
    fprintf(f, "\n        </DataArray>\n");
  }
  fprintf(f, "      </PointData>\n      <Points>\n");
  darray(f, NULL, 3, P, np);
  /* one polyline through every point, or nquad quadrilaterals */
  const int nc = nquad ? 4 * nquad : np;
  fprintf(f, "      </Points>\n      <%s>\n        <DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n"
             "         ", nquad ? "Polys" : "Lines");
  for (int i = 0; i < nc; i++) fprintf(f, " %d", nquad ? quad[i] : i);
  fprintf(f, "\n        </DataArray>\n        <DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n"
             "         ");
  for (int i = 0; i < (nquad ? nquad : 1); i++) fprintf(f, " %d", nquad ? 4 * (i + 1) : np);
  fprintf(f, "\n        </DataArray>\n      </%s>\n    </Piece>\n", nquad ? "Polys" : "Lines");
}

int bd_vtk_close(FILE *f, int vfd, const char *vdir, int index, char *err, size_t errlen) {
  char name[64], tmp[64];
  snprintf(name, sizeof name, "beam_%05d.vtp", index);
  snprintf(tmp, sizeof tmp, ".beam_%05d.vtp.tmp", index);
  fprintf(f, "  </PolyData>\n</VTKFile>\n");
  int bad = ferror(f);
  if (fclose(f) || bad || renameat(vfd, tmp, vfd, name)) {
    snprintf(err, errlen, "%s/%s: cannot write: %s", vdir, name, strerror(errno ? errno : EIO));
    unlinkat(vfd, tmp, 0);
    return -1;
  }
  return 0;
}

int bd_vtk_write(int vfd, const char *vdir, int index, const bd_model *m, const bd_instant *in, const double *y,
                 double *scratch, char *err, size_t errlen) {
  const int np = in->n + 2;
  double *P = scratch + 6 * (size_t)m->nmax, *V = P + 3 * (size_t)np, *M = V + 3 * (size_t)np;
  bd_vtk_link_ends(m, in, y, scratch, P, V, M);
  FILE *f = bd_vtk_open(vfd, vdir, index, err, errlen);
  if (!f) return -1;
  bd_vtk_piece(f, np, P, V, M, -1, 0, NULL);
  return bd_vtk_close(f, vfd, vdir, index, err, errlen);
}
