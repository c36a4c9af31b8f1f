/* One folder, one run (README, "Faults").  A run claims its output folder
 * with an exclusive flock on DIR/.boomdyn.lock, which holds the claimant's
 * pid and case; a second run into the folder refuses and names the holder.
 * The kernel drops the lock when its process ends, however it ends, so a
 * crashed run leaves no stale lock (only the file, which the next run reuses).
 * Having claimed the folder, the run removes the files an earlier run left
 * there (results, ParaView frames, temporaries, the plots of scripts/plot.sh) so that nothing
 * of it survives beside the new files; files boomdyn does not write (a
 * sweep's run.log, the user's own) are left alone. */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "boomdyn.h"

#define LOCKNAME ".boomdyn.lock"
#define MARKNAME ".boomdyn" /* a run folder's mark: boomdyn cleans only such a folder */

/* What a run (boomdyn run, scripts/plot.sh) writes into its folder; not
 * case.yaml, which the run rewrites next (and may be reading: a rerun of
 * DIR/case.yaml into DIR). */
static const char *const results[] = {
    "history.csv", "events.csv", "summary.json", "shapes.csv", "beam.pvd", "frequencies.csv", "restart.yaml",
    ".history.csv.tmp", ".events.csv.tmp", ".summary.json.tmp", ".shapes.csv.tmp", ".beam.pvd.tmp",
    ".frequencies.csv.tmp", ".restart.yaml.tmp", ".case.yaml.tmp",
};
static const char *const plots[] = {"deflection", "tip_xyz", "tip_path3d", "shapes", "energy", "moment", "campbell"};

static int mkdirs(const char *dir) {
  char buf[BD_OUTDIR_MAX + 1];
  size_t n = strlen(dir);
  if (n > BD_OUTDIR_MAX) return errno = ENAMETOOLONG, -1;
  memcpy(buf, dir, n + 1);
  for (char *p = buf + 1; *p; p++) {
    if (*p != '/') continue;
    *p = 0;
    if (mkdir(buf, 0777) && errno != EEXIST) return -1;
    *p = '/';
  }
  if (mkdir(buf, 0777) && errno != EEXIST) return -1;
  struct stat st;
  if (stat(buf, &st)) return -1;
  if (!S_ISDIR(st.st_mode)) return errno = ENOTDIR, -1;
  return 0;
}

/* The holder's line from the lock file, printable, or "unknown". */
static void holder(int fd, char *buf, size_t len) {
  ssize_t n = pread(fd, buf, len - 1, 0);
  if (n <= 0) {
    snprintf(buf, len, "a run that has not yet said which");
    return;
  }
  buf[n] = 0;
  buf[strcspn(buf, "\n")] = 0;
  for (char *p = buf; *p; p++)
    if ((unsigned char)*p < 0x20 || *p == 0x7f) *p = '?';
}

/* 1 when DIR/name is a symbolic link (the run never follows one in its folder) */
static int is_link(const char *dir, const char *name) {
  char p[BD_OUTDIR_MAX + 64];
  struct stat st;
  snprintf(p, sizeof p, "%s/%s", dir, name);
  return lstat(p, &st) == 0 && S_ISLNK(st.st_mode);
}

/* The folder's state: 1 marked (DIR/.boomdyn), 0 unmarked but holding no
 * file the run would replace or remove (new, empty, or only others' files,
 * such as a log the shell opened there), -1 unmarked and holding such a file
 * (the user's own history.csv, plots/energy.png, vtk/beam_00001.vtp, ...). */
static int folder_state(const char *dir) {
  char p[BD_OUTDIR_MAX + 300];
  struct stat st;
  snprintf(p, sizeof p, "%s/%s", dir, MARKNAME);
  if (lstat(p, &st) == 0 && S_ISREG(st.st_mode)) return 1;
  for (size_t i = 0; i < sizeof results / sizeof results[0]; i++) {
    snprintf(p, sizeof p, "%s/%s", dir, results[i]);
    if (lstat(p, &st) == 0) return -1;
  }
  snprintf(p, sizeof p, "%s/case.yaml", dir);
  if (lstat(p, &st) == 0) return -1;
  for (size_t i = 0; i < sizeof plots / sizeof plots[0]; i++)
    for (int gp = 0; gp < 2; gp++) {
      snprintf(p, sizeof p, "%s/plots/%s.png%s", dir, plots[i], gp ? ".gp" : "");
      if (lstat(p, &st) == 0) return -1;
    }
  snprintf(p, sizeof p, "%s/vtk", dir);
  DIR *dd = opendir(p);
  if (dd) {
    struct dirent *de;
    int hit = 0;
    while (!hit && (de = readdir(dd))) hit = !strncmp(de->d_name, "beam_", 5) || !strncmp(de->d_name, ".beam_", 6);
    closedir(dd);
    if (hit) return -1;
  }
  return 0;
}

static int remove_earlier(const char *dir, char *err, size_t errlen) {
  char p[BD_OUTDIR_MAX + 64];
  static const char *const nolinks[] = {"vtk", "plots"};
  for (int i = 0; i < 2; i++) /* never clean through a link into another folder */
    if (is_link(dir, nolinks[i])) {
      snprintf(err, errlen, "%s/%s is a symbolic link: boomdyn does not follow links in its run folder (remove it)",
               dir, nolinks[i]);
      return -1;
    }
  for (size_t i = 0; i < sizeof results / sizeof results[0]; i++) {
    snprintf(p, sizeof p, "%s/%s", dir, results[i]);
    if (unlink(p) && errno != ENOENT) {
      snprintf(err, errlen, "%s: cannot remove the earlier run's file: %s", p, strerror(errno));
      return -1;
    }
  }
  for (size_t i = 0; i < sizeof plots / sizeof plots[0]; i++)
    for (int gp = 0; gp < 2; gp++) {
      snprintf(p, sizeof p, "%s/plots/%s.png%s", dir, plots[i], gp ? ".gp" : "");
      if (unlink(p) && errno != ENOENT) {
        snprintf(err, errlen, "%s: cannot remove the earlier run's file: %s", p, strerror(errno));
        return -1;
      }
    }
  snprintf(p, sizeof p, "%s/plots", dir);
  if (rmdir(p) && errno != ENOENT && errno != ENOTEMPTY && errno != EEXIST) {
    snprintf(err, errlen, "%s: cannot remove the earlier run's folder: %s", p, strerror(errno));
    return -1;
  }
  /* ParaView frames: vtk/beam_NNNNN.vtp and their temporaries */
  char v[BD_OUTDIR_MAX + 8], f[BD_OUTDIR_MAX + 8 + 256];
  snprintf(v, sizeof v, "%s/vtk", dir);
  DIR *dd = opendir(v);
  if (dd) {
    struct dirent *de;
    while ((de = readdir(dd)))
      if (!strncmp(de->d_name, "beam_", 5) || !strncmp(de->d_name, ".beam_", 6)) {
        snprintf(f, sizeof f, "%s/%s", v, de->d_name);
        if (unlink(f) && errno != ENOENT) {
          snprintf(err, errlen, "%s: cannot remove the earlier run's file: %s", f, strerror(errno));
          closedir(dd);
          return -1;
        }
      }
    closedir(dd);
    rmdir(v); /* if empty */
  }
  return 0;
}

int bd_outdir_claim(const char *dir, const char *who, int force, bd_outdir *od, char *err, size_t errlen) {
  od->fd = -1;
  od->lock[0] = 0;
  if (strlen(dir) > BD_OUTDIR_MAX) {
    snprintf(err, errlen, "-o: expected a folder path of at most %d characters, got %zu", BD_OUTDIR_MAX,
             strlen(dir));
    return 2;
  }
  if (mkdirs(dir)) {
    snprintf(err, errlen, "%s: cannot create the output folder: %s", dir, strerror(errno));
    return 2;
  }
  /* a folder that holds files and no mark may be the user's own: a run would
   * replace and remove files named like its results there */
  if (folder_state(dir) == -1 && !force) {
    snprintf(err, errlen, "%s is not a boomdyn run folder (no %s/%s) and holds files named like a run's results, "
             "which a run would replace or remove: give a new or empty folder, or --force", dir, dir, MARKNAME);
    return 2;
  }
  snprintf(od->lock, sizeof od->lock, "%s/%s", dir, LOCKNAME);
  for (int tries = 0;; tries++) {
    int fd = open(od->lock, O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0) {
      if (errno == ELOOP) snprintf(err, errlen, "%s is a symbolic link: boomdyn does not follow links in its run "
                                   "folder (remove it)", od->lock);
      else snprintf(err, errlen, "%s: cannot create the lock file: %s", od->lock, strerror(errno));
      return 2;
    }
    if (flock(fd, LOCK_EX | LOCK_NB)) {
      int e = errno;
      char h[256];
      if (e == EWOULDBLOCK) {
        holder(fd, h, sizeof h);
        snprintf(err, errlen, "%s is in use by another run (%s): wait for it to end, or give another -o", dir, h);
      } else {
        snprintf(err, errlen, "%s: cannot lock: %s", od->lock, strerror(e));
      }
      close(fd);
      return 2;
    }
    /* the holder before us may have removed the file after we opened it:
     * then we locked a file nobody else will look at; take the new one */
    struct stat a, b;
    if (fstat(fd, &a) == 0 && stat(od->lock, &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino) {
      od->fd = fd;
      break;
    }
    close(fd);
    if (tries == 20) {
      snprintf(err, errlen, "%s: cannot lock: the lock file keeps changing", od->lock);
      return 2;
    }
  }
  char line[600], when[32] = "";
  time_t now = time(NULL);
  struct tm tmv;
  if (gmtime_r(&now, &tmv)) strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &tmv);
  int n = snprintf(line, sizeof line, "pid %ld, case %s, since %s\n", (long)getpid(), who ? who : "?", when);
  if (n > (int)sizeof line - 1) n = (int)sizeof line - 1;
  if (ftruncate(od->fd, 0) || pwrite(od->fd, line, (size_t)n, 0) != n) {
    snprintf(err, errlen, "%s: cannot write: %s", od->lock, strerror(errno));
    bd_outdir_release(od);
    return 2;
  }
  /* the mark: this folder is a run's (written under the lock, not through a link) */
  char mark[BD_OUTDIR_MAX + 32];
  snprintf(mark, sizeof mark, "%s/%s", dir, MARKNAME);
  int mfd = open(mark, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (mfd < 0) {
    if (errno == ELOOP) snprintf(err, errlen, "%s is a symbolic link: boomdyn does not follow links in its run "
                                 "folder (remove it)", mark);
    else snprintf(err, errlen, "%s: cannot write: %s", mark, strerror(errno));
    bd_outdir_release(od);
    return 2;
  }
  n = snprintf(line, sizeof line, "boomdyn %s run folder; last run: case %s, since %s\n", BD_VERSION, who ? who : "?",
               when);
  if (n > (int)sizeof line - 1) n = (int)sizeof line - 1;
  int wok = write(mfd, line, (size_t)n) == n;
  if (close(mfd) || !wok) {
    snprintf(err, errlen, "%s: cannot write: %s", mark, strerror(errno));
    bd_outdir_release(od);
    return 2;
  }
  if (remove_earlier(dir, err, errlen)) {
    bd_outdir_release(od);
    return 2;
  }
  return 0;
}

void bd_outdir_release(bd_outdir *od) {
  if (od->fd < 0) return;
  unlink(od->lock); /* while still holding it (see the claim's check) */
  close(od->fd);
  od->fd = -1;
}
