/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Private layout of frond_points and helpers shared by points.c and reader.c; not installed. */
#ifndef FROND_POINTS_IMPL_H
#define FROND_POINTS_IMPL_H

#include <stddef.h>

#include "frond/points.h"
#include "internal.h"

struct frond_points {
  frond_index n;  /* number of sites, >= 1 */
  int nvalues;    /* value columns, >= 0 */
  double *xy;     /* 2n numbers, interleaved x0 y0 x1 y1 ... */
  double *values; /* n * nvalues numbers, column-major; NULL when nvalues == 0 */
};

/* Wrap arrays the caller has already validated, taking ownership of them: on
 * failure (FROND_ERR_NOMEM) they are freed too, so the caller never has to
 * decide who cleans up.  Lets the reader avoid a second copy of large files. */
frond_status frond__points_adopt(frond_points **out, frond_index n, int nvalues, double *xy,
                                 double *values, frond_error *err);

/* Group coincident sites (exact equality of both coordinates, so -0.0 and
 * 0.0 coincide): rep[i] is the smallest index j with xy[j] == xy[i], so
 * rep[i] == i for the first occurrence of every site.  Linear time for
 * ordinary data, O(n log n) at worst.  Returns the number of distinct sites,
 * or -1 when scratch memory cannot be allocated. */
frond_index frond__points_coincident(const double *xy, frond_index n, frond_index *rep);

/* 0 when no two of the n sites coincide, 1 when some may (then
 * frond__points_coincident decides), -1 when scratch memory cannot be
 * allocated.  A third of frond__points_coincident's memory, and no random
 * access: the readers ask this first. */
int frond__points_any_coincident(const double *xy, frond_index n);

/* Rows a reader has collected, to become a point set. */
typedef struct frond__rows_built {
  frond_index n;
  int nvalues;
  double *xy;            /* 2n numbers, malloc'ed */
  double *vals;          /* n * nvalues numbers, row-major, malloc'ed (or NULL) */
  frond_read_mode mode;  /* value modes check for coincident sites */
  unsigned flags;        /* FROND_READ_MERGE_DUPLICATES */
  const char *name;      /* the file, for messages */
  const char *unit;      /* "lines" or "rows": where(ctx, i) numbers point i in those */
  const char *unit_note; /* after the numbers, e.g. " (numbered from 0)" */
  long long (*where)(const void *ctx, frond_index i);
  const void *ctx;
} frond__rows_built;

/* The point set of b's rows, taking xy and vals (freed on failure): "no
 * data points" for none; in the value modes coincident sites are an error
 * ("duplicate sites at lines 3 and 7: (x, y)") or, with
 * FROND_READ_MERGE_DUPLICATES, merged (values averaged into the first). */
frond_status frond__points_from_rows(frond_points **out, const frond__rows_built *b,
                                     frond_error *err);

/* Format v with the fewest significant digits (15..17) that read back exactly,
 * so messages show 0.1 rather than 0.10000000000000001. */
void frond__format_double(char *buf, size_t size, double v);

#endif
