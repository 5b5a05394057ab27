/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Private helpers shared by libfrond's modules; not installed. */
#ifndef FROND_INTERNAL_H
#define FROND_INTERNAL_H

#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <limits.h>
#include <stdarg.h>

#include "frond/core.h"

#if defined(__GNUC__)
#define FROND_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define FROND_PRINTF(a, b)
#endif

/* Hot loops (kernel blocks, distance tiles) are compiled for several
 * instruction sets and the best one is picked when the library loads (GCC's
 * function multi-versioning via ifunc), so one binary uses AVX2 or AVX-512
 * where the processor has them and still runs on any x86-64. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && \
    !defined(FROND_NO_CLONES)
#define FROND_VECTOR_CLONES \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define FROND_VECTOR_CLONES
#endif

/* Record code and a formatted message in err (NULL-safe); returns code so
 * that callers can write `return frond__fail(err, FROND_ERR_INVALID, ...)`. */
frond_status frond__fail(frond_error *err, frond_status code, const char *fmt, ...)
    FROND_PRINTF(3, 4);
frond_status frond__vfail(frond_error *err, frond_status code, const char *fmt, va_list ap);

/* Prefix err's message with "prefix: " (keeps the code). */
void frond__error_prefix(frond_error *err, const char *prefix);

/* Checked allocation helpers: NULL on overflow or failure. */
void *frond__malloc_array(frond_index count, size_t size);
void *frond__calloc_array(frond_index count, size_t size);

/* The bounding box of n >= 1 sites: box = {xmin, xmax, ymin, ymax}. */
void frond__bbox(frond_index n, const double *xy, double box[4]);

/* The closest pair of distinct sites (*first < *second, their distance in
 * *distance when not NULL) among those nearer to each other than rel times
 * the sites' extent (the larger side of their bounding box): 1 when there is
 * one, 0 when not, FROND_ERR_NOMEM.  Coincident sites are not reported. */
int frond__find_near_sites(frond_index n, const double *xy, double rel, frond_index *first,
                           frond_index *second, double *distance);

/* The k-th smallest of a[0..n-1] (0-based; a is reordered), and the median
 * (a reordered; NaN when n = 0).  No NaN in a. */
double frond__nth(double *a, frond_index n, frond_index k);
double frond__median(double *a, frond_index n);

/* Strict parsing for the string layers: the whole text is one finite
 * number (an integer within +-1e9 for frond__parse_int); 0 otherwise. */
int frond__parse_double(const char *s, double *v);
int frond__parse_int(const char *s, int *v);

/* 1 when v fits in a LAPACK int. */
static inline int frond__fits_int(frond_index v) { return v >= 0 && v <= INT_MAX; }

/* The more severe of two statuses: any error beats any warning beats OK. */
static inline frond_status frond__worse(frond_status a, frond_status b)
{
  if (a < 0) return a;
  if (b < 0) return b;
  return a > b ? a : b;
}

/* strerror_r's text for errno value e in buf (size bytes): thread-safe,
 * unlike strerror.  FROND__STRERROR(e) gives it a buffer that lives to the
 * end of the enclosing block. */
const char *frond__strerror(int e, char *buf, size_t size);
#define FROND__ERRNO_TEXT 128
#define FROND__STRERROR(e) frond__strerror((e), (char[FROND__ERRNO_TEXT]){0}, FROND__ERRNO_TEXT)

#endif
