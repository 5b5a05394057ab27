/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* An output directory written as a whole: the files go into a fresh staging directory inside
 * it and are renamed into place only when every one is complete, under an exclusive lock on
 * DIR/.frond-TOOL.lock that a second run does not wait for: it refuses.  So a failed run
 * leaves the directory as it was, and two runs never mix their files.  The leaf pipeline and
 * the PDE solver write their results this way.  Private. */
#ifndef FROND_CORE_OUTDIR_H
#define FROND_CORE_OUTDIR_H

#include <stdio.h>

#include "frond/core.h"

/* A directory name may take FROND__DIR_MAX bytes; paths inside it get FROND__PATH_ROOM. */
enum { FROND__DIR_MAX = 4000, FROND__PATH_ROOM = 4200 };

typedef struct frond__outdir {
  const char *dir;
  const char *const *names; /* the files a run writes, NULL-terminated */
  char stage[FROND__PATH_ROOM];
  int lock_fd;
} frond__outdir;

/* Lock dir (which must exist) and make the staging directory.  tool names the lock
 * ("leaf": DIR/.frond-leaf.lock) and the stage (DIR/.frond-leaf.XXXXXX).  FROND_ERR_IO when
 * dir is in use or cannot be written, FROND_ERR_INVALID for a name too long. */
frond_status frond__outdir_begin(frond__outdir *o, const char *dir, const char *tool,
                                 const char *const *names, frond_error *err);

/* The path of file name in the staging directory (buf of FROND__PATH_ROOM * 2 bytes). */
void frond__outdir_path(const frond__outdir *o, const char *name, char *buf, size_t size);

/* Open a staged file for writing with a large buffer; NULL with err set. */
FILE *frond__outdir_open(const frond__outdir *o, const char *name, char *path, size_t size,
                         frond_error *err);
/* Close f, reporting a write error on path. */
frond_status frond__outdir_close(FILE *f, const char *path, frond_error *err);

/* Finish: when st is FROND_OK, remove the stale files (NULL-terminated names that an earlier
 * run's results made and this run's do not replace, or NULL), then rename every staged file
 * into dir; a name that was not staged (an optional file) is removed from dir, so that an old
 * one does not mislead.  Always removes the staging directory and releases the lock.
 * Returns st, or the first error of the renames. */
frond_status frond__outdir_end(frond__outdir *o, frond_status st, const char *const *stale,
                               frond_error *err);

#endif
