/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond core: index type, status codes, error records.
 *
 * Every fallible call returns a frond_status: 0 is success, negative values
 * are errors, positive values are warnings (the result is usable but the
 * caller should know, e.g. the system was ill-conditioned).  Calls that have
 * no object to carry a message take a frond_error * (may be NULL); objects
 * keep their own last message, read with *_last_message().  The library never
 * prints, aborts or exits, and keeps no global mutable state. */
#ifndef FROND_CORE_H
#define FROND_CORE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* One index type for every count and offset, so that 10^7-point problems
 * work.  Dense LAPACK calls narrow to int where LAPACK requires it and
 * check that the narrowing is exact. */
typedef int64_t frond_index;

typedef enum frond_status {
  FROND_OK = 0,

  FROND_ERR_NOMEM = -1,           /* allocation failed */
  FROND_ERR_INVALID = -2,         /* an argument is out of range or NULL */
  FROND_ERR_IO = -3,              /* a file cannot be opened or read */
  FROND_ERR_PARSE = -4,           /* malformed input text (message has file:line) */
  FROND_ERR_DUPLICATE = -5,       /* two sites coincide */
  FROND_ERR_SINGULAR = -6,        /* a linear system is singular */
  FROND_ERR_NOT_UNISOLVENT = -7,  /* sites do not determine the polynomial part */
  FROND_ERR_NOT_POSDEF = -8,      /* Cholesky met a non-positive pivot */
  FROND_ERR_UNKNOWN_NAME = -9,    /* no kernel/solver/strategy/option of that name */
  FROND_ERR_LAPACK = -10,         /* LAPACK reported an internal failure */
  FROND_ERR_STATE = -11,          /* call out of order (e.g. eval before fit) */
  FROND_ERR_TOO_FEW = -12,        /* too few points for the request */
  FROND_ERR_UNSUPPORTED = -13,    /* feature not built in or not applicable */
  FROND_ERR_RANGE = -14,          /* a problem too large for the back end */

  FROND_WARN_ILL_CONDITIONED = 1, /* solved, but the condition estimate is poor */
  FROND_WARN_RANK_DEFICIENT = 2,  /* solved in the least-squares sense after truncation */
  FROND_WARN_NOT_CONVERGED = 3,   /* an iteration stopped at its limit */
  FROND_WARN_FAR_FIELD = 4        /* queries so far from the sites that rounding swamps the
                                     value: given as NaN */
} frond_status;

/* A static English description of a status code; never NULL. */
const char *frond_strerror(frond_status code);

/* The last error of a free function: the code and a message with context
 * ("data.txt:12: not a number: 'abc'"). */
#define FROND_MESSAGE_MAX 512
typedef struct frond_error {
  frond_status code;
  char message[FROND_MESSAGE_MAX];
} frond_error;

/* Reset an error record to FROND_OK with an empty message.  NULL-safe. */
void frond_error_clear(frond_error *err);

/* Free an array that a frond function allocated for the caller (the scan
 * readers' points, synth-leaf's scan and truth, the display and droplet
 * arrays, the Gmsh mesh's arrays, triangle lists read from files).  A
 * caller whose allocator may not be the library's (another C runtime, a
 * language binding) must free them here rather than with its own free().
 * NULL-safe. */
void frond_free(void *p);

/* The library's version, "MAJOR.MINOR.PATCH". */
const char *frond_version(void);

/* v in decimal with the fewest significant digits that read back as the
 * same double (17 at most), "nan", "inf" or "-inf", whatever the locale;
 * buf needs FROND_DOUBLE_CHARS bytes.  Returns the length. */
#define FROND_DOUBLE_CHARS 32
size_t frond_format_double(char *buf, double v);

#ifdef __cplusplus
}
#endif
#endif
