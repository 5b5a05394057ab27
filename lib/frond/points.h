/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond point sets: n sites in the plane with zero or more value columns.
 *
 * Sites are stored interleaved (x0 y0 x1 y1 ...).  Values are stored column
 * by column: value set s of site i is values[s * n + i], so that several
 * right-hand sides can be fitted with one factorization. */
#ifndef FROND_POINTS_H
#define FROND_POINTS_H

#include <stdio.h>

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct frond_points frond_points;

/* What a text file must hold per row. */
typedef enum frond_read_mode {
  FROND_READ_XY = 0,    /* exactly 2 columns: x y (query files) */
  FROND_READ_XYF = 1,   /* exactly 3 columns: x y f */
  FROND_READ_XYF_ANY = 2 /* x y f1 [f2 ...]: 3 or more columns, the same on every row */
} frond_read_mode;

/* Reader flags. */
enum {
  FROND_READ_MERGE_DUPLICATES = 1u << 0 /* average the values of coincident sites
                                           instead of failing */
};

/* Longest line the reader accepts, in bytes. */
#define FROND_READ_LINE_MAX 4096

/* Create a point set by copying n >= 1 sites (xy, 2n numbers) and nvalues
 * value columns (values, n * nvalues numbers, column-major; NULL when nvalues
 * is 0).  Rejects non-finite numbers.  Errors: FROND_ERR_INVALID,
 * FROND_ERR_TOO_FEW (n = 0), FROND_ERR_RANGE (sizes overflow), FROND_ERR_NOMEM. */
frond_status frond_points_create(frond_points **out, frond_index n, int nvalues,
                                 const double *xy, const double *values, frond_error *err);

/* Free a point set and set *p to NULL.  NULL-safe. */
void frond_points_destroy(frond_points **p);

frond_index frond_points_count(const frond_points *p);
int frond_points_nvalues(const frond_points *p);
const double *frond_points_xy(const frond_points *p);     /* 2n numbers */
const double *frond_points_values(const frond_points *p); /* n*nvalues numbers, or NULL */

/* Read a text file of rows "x y [f ...]": fields separated by spaces, tabs or
 * commas; '#' starts a comment; blank lines are skipped.  Every error names
 * the file and line: unreadable file, binary data, a line longer than
 * FROND_READ_LINE_MAX, non-numeric tokens, NaN or Inf, a wrong or ragged
 * column count, no data, duplicate sites in the value modes (unless
 * FROND_READ_MERGE_DUPLICATES, which averages their values and keeps the
 * first occurrence's place).  XY mode is for query files: it never checks for
 * duplicates, and repeated points are kept in order.  The line limit excludes
 * the line ending.  Errors: FROND_ERR_IO, FROND_ERR_PARSE, FROND_ERR_DUPLICATE,
 * FROND_ERR_INVALID (bad mode or flags), FROND_ERR_NOMEM; *out is NULL then. */
frond_status frond_points_read(frond_points **out, const char *path, frond_read_mode mode,
                               unsigned flags, frond_error *err);

/* The same from an open stream, which is read ahead in blocks and not closed;
 * name is used in messages (NULL: "(stream)"). */
frond_status frond_points_read_stream(frond_points **out, FILE *f, const char *name,
                                      frond_read_mode mode, unsigned flags, frond_error *err);

/* Find coincident sites (exact equality; -0 equals 0).  On FROND_ERR_DUPLICATE,
 * *first < *second (either may be NULL) are the earliest repeated pair; on
 * FROND_OK both are -1.  Linear for typical data, O(n log n) at worst. */
frond_status frond_points_find_duplicate(const frond_points *p, frond_index *first,
                                         frond_index *second, frond_error *err);

#ifdef __cplusplus
}
#endif
#endif
