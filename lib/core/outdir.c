/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Output directories written whole, under a lock, through a staging directory (see
 * outdir.h). */
#include "outdir.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <unistd.h>

#include "internal.h"

frond_status frond__outdir_begin(frond__outdir *o, const char *dir, const char *tool,
                                 const char *const *names, frond_error *err)
{
  memset(o, 0, sizeof *o);
  o->lock_fd = -1;
  if (!dir || strlen(dir) > FROND__DIR_MAX)
    return frond__fail(err, FROND_ERR_INVALID, "output directory name missing or too long");
  char lock[FROND__PATH_ROOM];
  snprintf(lock, sizeof lock, "%s/.frond-%s.lock", dir, tool);
  snprintf(o->stage, sizeof o->stage, "%s/.frond-%s.XXXXXX", dir, tool);
  int fd = open(lock, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return frond__fail(err, FROND_ERR_IO, "%s: %s", lock, FROND__STRERROR(errno));
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    int e = errno;
    if (e == EWOULDBLOCK) {
      close(fd);
      return frond__fail(err, FROND_ERR_IO, "%s: in use by another frond %s run (its lock %s is held)",
                         dir, tool, lock);
    }
    /* a file system without locks (ENOLCK, EOPNOTSUPP): the staging still keeps every file
     * whole */
    if (e != ENOLCK && e != EOPNOTSUPP) {
      close(fd);
      return frond__fail(err, FROND_ERR_IO, "%s: cannot lock: %s", lock, FROND__STRERROR(e));
    }
  }
  if (!mkdtemp(o->stage)) {
    frond_status st = frond__fail(err, FROND_ERR_IO, "%s: cannot create a staging directory: %s",
                                  dir, FROND__STRERROR(errno));
    close(fd);
    return st;
  }
  o->dir = dir;
  o->names = names;
  o->lock_fd = fd;
  return FROND_OK;
}

void frond__outdir_path(const frond__outdir *o, const char *name, char *buf, size_t size)
{
  snprintf(buf, size, "%s/%s", o->stage, name);
}

FILE *frond__outdir_open(const frond__outdir *o, const char *name, char *path, size_t size,
                         frond_error *err)
{
  frond__outdir_path(o, name, path, size);
  FILE *f = fopen(path, "w");
  if (!f) {
    frond__fail(err, FROND_ERR_IO, "%s: %s", path, FROND__STRERROR(errno));
    return NULL;
  }
  static const size_t buffer = 1 << 16;
  setvbuf(f, NULL, _IOFBF, buffer);
  return f;
}

frond_status frond__outdir_close(FILE *f, const char *path, frond_error *err)
{
  int bad = ferror(f);
  if (fclose(f) != 0 || bad)
    return frond__fail(err, FROND_ERR_IO, "%s: write error", path);
  return FROND_OK;
}

frond_status frond__outdir_end(frond__outdir *o, frond_status st, const char *const *stale,
                               frond_error *err)
{
  char from[2 * FROND__PATH_ROOM], to[2 * FROND__PATH_ROOM];
  for (int i = 0; st == FROND_OK && stale && stale[i]; i++) {
    snprintf(to, sizeof to, "%s/%s", o->dir, stale[i]);
    if (remove(to) != 0 && errno != ENOENT)
      st = frond__fail(err, FROND_ERR_IO, "%s: %s", to, FROND__STRERROR(errno));
  }
  for (int i = 0; st == FROND_OK && o->names[i]; i++) {
    snprintf(from, sizeof from, "%s/%s", o->stage, o->names[i]);
    snprintf(to, sizeof to, "%s/%s", o->dir, o->names[i]);
    if (access(from, F_OK) != 0) {
      if (remove(to) != 0 && errno != ENOENT)
        st = frond__fail(err, FROND_ERR_IO, "%s: %s", to, FROND__STRERROR(errno));
      continue;
    }
    if (rename(from, to) != 0) st = frond__fail(err, FROND_ERR_IO, "%s: %s", to, FROND__STRERROR(errno));
  }
  for (int i = 0; o->names[i]; i++) {
    snprintf(from, sizeof from, "%s/%s", o->stage, o->names[i]);
    remove(from);
  }
  rmdir(o->stage);
  if (o->lock_fd >= 0) close(o->lock_fd); /* releases the lock */
  o->lock_fd = -1;
  return st;
}
