/* One folder, one run (docs/user-guide.md, "Faults and limits").  A run claims its output folder
 * with an exclusive flock on DIR/.boomdyn.lock, which holds the claimant's
 * pid and case; a second run into the folder refuses and names the holder.
 * The kernel drops the lock when its process ends, however it ends, so a
 * crashed run leaves no stale lock (only the file, which the next run reuses).
 * Having claimed the folder, the run removes the files an earlier run left
 * there (results, ParaView frames, temporaries, the plots of scripts/plot.sh) so that nothing
 * of it survives beside the new files; files boomdyn does not write (a
 * sweep's run.log, the user's own) are left alone.  Everything inside the
 * folder is done relative to its descriptor (openat, unlinkat, fstatat) and
 * never through a symbolic link. */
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
#include "output.h"

#define LOCKNAME ".boomdyn.lock"
#define MARKNAME ".boomdyn" /* a run folder's mark: boomdyn cleans only such a folder */

/* What a run (boomdyn run, scripts/plot.sh) writes into its folder; not
 * case.yaml, which the run rewrites next (and may be reading: a rerun of
 * DIR/case.yaml into DIR). */
static const char *const results[] = {
    "history.csv", "events.csv", "summary.json", "shapes.csv", "beam.pvd", "frequencies.csv", "restart.yaml",
    ".history.csv.tmp", ".events.csv.tmp", ".summary.json.tmp", ".shapes.csv.tmp", ".beam.pvd.tmp",
    ".frequencies.csv.tmp", ".restart.yaml.tmp", ".case.yaml.tmp",
    ".history.csv.ckpt", ".events.csv.ckpt", ".shapes.csv.ckpt", ".beam.pvd.ckpt", ".frequencies.csv.ckpt",
    "segments.csv", ".segments.csv.tmp", "units.csv", ".units.csv.tmp", "restart_state.csv",
    ".restart_state.csv.tmp", "case_state.csv", ".case_state.csv.tmp",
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

static int exists_at(int dfd, const char *name) {
  struct stat st;
  return fstatat(dfd, name, &st, AT_SYMLINK_NOFOLLOW) == 0;
}

static int is_link_at(int dfd, const char *name) {
  struct stat st;
  return fstatat(dfd, name, &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISLNK(st.st_mode);
}

/* DIR/sub as a folder descriptor, never through a link: -1 (errno ENOENT:
 * none; ELOOP or ENOTDIR: a link or a file there) */
static int subdir(int dfd, const char *sub) {
  return openat(dfd, sub, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
}

/* 1 when the folder sub of dfd holds a ParaView frame or its temporary */
static int has_frames(int dfd, const char *sub) {
  int vfd = subdir(dfd, sub);
  DIR *dd = vfd < 0 ? NULL : fdopendir(vfd);
  if (!dd) {
    if (vfd >= 0) close(vfd);
    return 0;
  }
  struct dirent *de;
  int hit = 0;
  while (!hit && (de = readdir(dd))) hit = !strncmp(de->d_name, "beam_", 5) || !strncmp(de->d_name, ".beam_", 6);
  closedir(dd);
  return hit;
}

/* The folder's state: 1 marked (DIR/.boomdyn), 0 unmarked but holding no
 * file the run would replace or remove (new, empty, or only others' files,
 * such as a log the shell opened there), -1 unmarked and holding such a file
 * (the user's own history.csv, plots/energy.png, vtk/beam_00001.vtp, ...). */
static int folder_state(int dfd) {
  struct stat st;
  if (fstatat(dfd, MARKNAME, &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISREG(st.st_mode)) return 1;
  for (size_t i = 0; i < sizeof results / sizeof results[0]; i++)
    if (exists_at(dfd, results[i])) return -1;
  if (exists_at(dfd, "case.yaml")) return -1;
  int pfd = subdir(dfd, "plots");
  if (pfd >= 0) {
    char p[64];
    int hit = 0;
    for (size_t i = 0; i < sizeof plots / sizeof plots[0] && !hit; i++)
      for (int gp = 0; gp < 2 && !hit; gp++) {
        snprintf(p, sizeof p, "%s.png%s", plots[i], gp ? ".gp" : "");
        hit = exists_at(pfd, p);
      }
    close(pfd);
    if (hit) return -1;
  }
  return has_frames(dfd, "vtk") ? -1 : 0;
}

/* 1 when DIR/summary.json says an earlier run is still "running": that run
 * ended without finishing (killed), and what it left (its last checkpoint) is
 * there to continue from; t gets the checkpoint's time text. */
static int unfinished(int dfd, char *t, size_t tlen) {
  int fd = openat(dfd, "summary.json", O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return 0;
  char buf[8192];
  ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
  close(fd);
  if (n <= 0) return 0;
  buf[n] = 0;
  if (!strstr(buf, "\"exit\": \"running\"")) return 0;
  const char *r = strstr(buf, "\"t_reached\": ");
  size_t k = 0;
  if (r)
    for (r += 13; k + 1 < tlen && ((*r >= '0' && *r <= '9') || *r == '.' || *r == 'e' || *r == '-' || *r == '+'); r++)
      t[k++] = *r;
  t[k] = 0;
  if (!k) snprintf(t, tlen, "?");
  return 1;
}

static int unlink_result(int dfd, const char *dir, const char *sub, const char *name, char *err, size_t errlen) {
  if (unlinkat(dfd, name, 0) && errno != ENOENT) {
    snprintf(err, errlen, "%s/%s%s%s: cannot remove the earlier run's file: %s", dir, sub, sub[0] ? "/" : "", name,
             strerror(errno));
    return -1;
  }
  return 0;
}

static int remove_earlier(int dfd, const char *dir, char *err, size_t errlen) {
  static const char *const nolinks[] = {"vtk", "plots"};
  for (int i = 0; i < 2; i++) /* never clean through a link into another folder */
    if (is_link_at(dfd, nolinks[i])) {
      snprintf(err, errlen, "%s/%s is a symbolic link: boomdyn does not follow links in its run folder (remove it)",
               dir, nolinks[i]);
      return -1;
    }
  for (size_t i = 0; i < sizeof results / sizeof results[0]; i++)
    if (unlink_result(dfd, dir, "", results[i], err, errlen)) return -1;
  int pfd = subdir(dfd, "plots");
  if (pfd >= 0) {
    char p[64];
    int bad = 0;
    for (size_t i = 0; i < sizeof plots / sizeof plots[0] && !bad; i++)
      for (int gp = 0; gp < 2 && !bad; gp++) {
        snprintf(p, sizeof p, "%s.png%s", plots[i], gp ? ".gp" : "");
        bad = unlink_result(pfd, dir, "plots", p, err, errlen);
      }
    close(pfd);
    if (bad) return -1;
    if (unlinkat(dfd, "plots", AT_REMOVEDIR) && errno != ENOENT && errno != ENOTEMPTY && errno != EEXIST) {
      snprintf(err, errlen, "%s/plots: cannot remove the earlier run's folder: %s", dir, strerror(errno));
      return -1;
    }
  }
  /* ParaView frames: vtk/beam_NNNNN.vtp and their temporaries */
  int vfd = subdir(dfd, "vtk");
  if (vfd >= 0) {
    int cfd = dup(vfd), bad = 0;
    DIR *dd = cfd < 0 ? NULL : fdopendir(cfd);
    if (dd) {
      struct dirent *de;
      while (!bad && (de = readdir(dd)))
        if (!strncmp(de->d_name, "beam_", 5) || !strncmp(de->d_name, ".beam_", 6))
          bad = unlink_result(vfd, dir, "vtk", de->d_name, err, errlen);
      closedir(dd);
    } else if (cfd >= 0) {
      close(cfd);
    }
    close(vfd);
    if (bad) return -1;
    unlinkat(dfd, "vtk", AT_REMOVEDIR); /* if empty */
  }
  return 0;
}

static int write_line(int dfd, const char *name, const char *line, size_t n) {
  int fd = bd_create_at(dfd, name);
  if (fd < 0) return -1;
  int wok = write(fd, line, n) == (ssize_t)n;
  if (close(fd) || !wok) return -1;
  return 0;
}

static void link_msg(char *err, size_t errlen, const char *dir, const char *name, const char *what) {
  if (errno == ELOOP)
    snprintf(err, errlen, "%s/%s is a symbolic link: boomdyn does not follow links in its run folder (remove it)",
             dir, name);
  else
    snprintf(err, errlen, "%s/%s: %s: %s", dir, name, what, strerror(errno));
}

static int lock_folder(const char *dir, bd_outdir *od, char *err, size_t errlen);

/* The exclusive lock on DIR/.boomdyn.lock (od->fd), with the holder's line
 * written into it.  0, or 2 with err and od released. */
static int take_lock(const char *dir, bd_outdir *od, const char *line, char *err, size_t errlen) {
  snprintf(od->lock, sizeof od->lock, "%s/%s", dir, LOCKNAME);
  size_t n = strlen(line);
  if (lock_folder(dir, od, err, errlen)) {
    bd_outdir_release(od);
    return 2;
  }
  if (ftruncate(od->fd, 0) || pwrite(od->fd, line, n, 0) != (ssize_t)n) {
    snprintf(err, errlen, "%s: cannot write: %s", od->lock, strerror(errno));
    bd_outdir_release(od);
    return 2;
  }
  return 0;
}

/* The exclusive lock on DIR/.boomdyn.lock (od->fd).  0, or 2 with err. */
static int lock_folder(const char *dir, bd_outdir *od, char *err, size_t errlen) {
  for (int tries = 0;; tries++) {
    int fd = openat(od->dfd, LOCKNAME, O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0) {
      link_msg(err, errlen, dir, LOCKNAME, "cannot create the lock file");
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
    if (fstat(fd, &a) == 0 && (!S_ISREG(a.st_mode) || a.st_nlink != 1)) { /* another's file linked in */
      snprintf(err, errlen, "%s is not a plain file of its own (a hard link?): remove it", od->lock);
      close(fd);
      return 2;
    }
    if (fstat(fd, &a) == 0 && fstatat(od->dfd, LOCKNAME, &b, AT_SYMLINK_NOFOLLOW) == 0 && a.st_dev == b.st_dev &&
        a.st_ino == b.st_ino) {
      od->fd = fd;
      return 0;
    }
    close(fd);
    if (tries == 20) {
      snprintf(err, errlen, "%s: cannot lock: the lock file keeps changing", od->lock);
      return 2;
    }
  }
}

int bd_outdir_claim(const char *dir, const char *who, int force, bd_outdir *od, char *err, size_t errlen) {
  od->fd = od->dfd = -1;
  od->lock[0] = 0;
  if (strlen(dir) > BD_OUTDIR_MAX) {
    snprintf(err, errlen, "-o: expected a folder path of at most %d characters, got %zu", BD_OUTDIR_MAX,
             strlen(dir));
    return 2;
  }
  if (mkdirs(dir) || (od->dfd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC)) < 0) {
    snprintf(err, errlen, "%s: cannot create the output folder: %s", dir, strerror(errno));
    return 2;
  }
  /* a folder that holds files and no mark may be the user's own: a run would
   * replace and remove files named like its results there */
  if (folder_state(od->dfd) == -1 && !force) {
    snprintf(err, errlen, "%s is not a boomdyn run folder (no %s/%s) and holds files named like a run's results, "
             "which a run would replace or remove: give a new or empty folder, or --force", dir, dir, MARKNAME);
    bd_outdir_release(od);
    return 2;
  }
  char line[600], when[32] = "";
  time_t now = time(NULL);
  struct tm tmv;
  if (gmtime_r(&now, &tmv)) strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &tmv);
  snprintf(line, sizeof line, "pid %ld, case %s, since %s\n", (long)getpid(), who ? who : "?", when);
  if (take_lock(dir, od, line, err, errlen)) return 2;
  /* a run that was killed left its last checkpoint: not deleted unasked */
  char tck[64];
  if (!force && unfinished(od->dfd, tck, sizeof tck)) {
    snprintf(err, errlen, "%s holds a run that did not finish (summary.json says \"running\"; its last checkpoint "
             "is at t = %s s): continue it with `boomdyn continue %s`, or give --force to replace it", dir, tck, dir);
    bd_outdir_release(od);
    return 2;
  }
  /* the mark: this folder is a run's (written under the lock, not through a link) */
  int n = snprintf(line, sizeof line, "boomdyn %s run folder; last run: case %s, since %s\n", BD_VERSION, who ? who : "?",
               when);
  if (n > (int)sizeof line - 1) n = (int)sizeof line - 1;
  if (write_line(od->dfd, MARKNAME, line, (size_t)n)) {
    link_msg(err, errlen, dir, MARKNAME, "cannot write");
    bd_outdir_release(od);
    return 2;
  }
  if (remove_earlier(od->dfd, dir, err, errlen)) {
    bd_outdir_release(od);
    return 2;
  }
  return 0;
}

int bd_outdir_claim_existing(const char *dir, const char *who, bd_outdir *od, char *err, size_t errlen) {
  od->fd = od->dfd = -1;
  od->lock[0] = 0;
  if (strlen(dir) > BD_OUTDIR_MAX || (od->dfd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC)) < 0) {
    snprintf(err, errlen, "%s: cannot open the run folder: %s", dir, strlen(dir) > BD_OUTDIR_MAX ? "path too long"
             : strerror(errno));
    return 2;
  }
  if (folder_state(od->dfd) != 1) {
    snprintf(err, errlen, "%s is not a boomdyn run folder (no %s/%s): nothing to continue", dir, dir, MARKNAME);
    bd_outdir_release(od);
    return 2;
  }
  char line[600];
  snprintf(line, sizeof line, "pid %ld, continuing with %s\n", (long)getpid(), who ? who : "?");
  return take_lock(dir, od, line, err, errlen);
}

void bd_outdir_release(bd_outdir *od) {
  if (od->fd >= 0) {
    unlinkat(od->dfd, LOCKNAME, 0); /* while still holding it (see the claim's check) */
    close(od->fd);
    od->fd = -1;
  }
  if (od->dfd >= 0) close(od->dfd);
  od->dfd = -1;
}
