/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond core: index type, status codes, error records.
 *
 * Every fallible call returns a frond_status: 0 is success, negative values
 * are errors, positive values are warnings (the result is usable but the
 * caller should know, e.g. the system was ill-conditioned).  Calls that have
 * no object to carry a message take a frond_error * (may be NULL); objects
 * keep their own last message, read with *_last_message().  The library never
 * prints, aborts or exits, and keeps no global mutable state. */
/**
 * @file frond/core.h
 * @brief The index type, status codes, error records, frond_free() and the
 *        version.
 *
 * Every fallible call returns a #frond_status: #FROND_OK (0) on success,
 * a negative `FROND_ERR_*` code on failure, a positive `FROND_WARN_*` code
 * when the result is usable but the caller should know (an ill-conditioned
 * system, say).  Calls that have no object to carry a message take a
 * #frond_error pointer, which may be NULL; objects keep their own last
 * message, read with their `*_last_message()` function.  The library never
 * prints, aborts or exits, and keeps no global mutable state.
 */
#ifndef FROND_CORE_H
#define FROND_CORE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/**
 * @brief One index type for every count and offset, so that 10^7-point
 *        problems work.
 *
 * Dense LAPACK calls narrow to `int` where LAPACK requires it and check that
 * the narrowing is exact (#FROND_ERR_RANGE otherwise).
 */
typedef int64_t frond_index;

/**
 * @brief The result of every fallible call: 0 success, negative an error,
 *        positive a warning.
 *
 * frond_strerror() gives a static description of each code; the message of
 * the call (in a #frond_error or the object's last message) gives the
 * context.
 */
typedef enum frond_status {
  FROND_OK = 0, /**< success */

  FROND_ERR_NOMEM = -1,           /**< allocation failed */
  FROND_ERR_INVALID = -2,         /**< an argument is out of range or NULL */
  FROND_ERR_IO = -3,              /**< a file cannot be opened, read or written */
  FROND_ERR_PARSE = -4,           /**< malformed input text (the message has file:line) */
  FROND_ERR_DUPLICATE = -5,       /**< two sites coincide */
  FROND_ERR_SINGULAR = -6,        /**< a linear system is singular */
  FROND_ERR_NOT_UNISOLVENT = -7,  /**< the sites do not determine the polynomial part */
  FROND_ERR_NOT_POSDEF = -8,      /**< Cholesky met a non-positive pivot, or an SPD-only
                                       solver was given a system that is not SPD */
  FROND_ERR_UNKNOWN_NAME = -9,    /**< no kernel, solver, strategy or option of that name */
  FROND_ERR_LAPACK = -10,         /**< LAPACK reported an internal failure */
  FROND_ERR_STATE = -11,          /**< a call out of order (e.g.\ evaluation before a fit) */
  FROND_ERR_TOO_FEW = -12,        /**< too few points for the request */
  FROND_ERR_UNSUPPORTED = -13,    /**< a feature not built in or not applicable */
  FROND_ERR_RANGE = -14,          /**< a problem too large for the back end or the index type */

  FROND_WARN_ILL_CONDITIONED = 1, /**< solved, but the condition estimate is poor */
  FROND_WARN_RANK_DEFICIENT = 2,  /**< solved in the least-squares sense after truncation */
  FROND_WARN_NOT_CONVERGED = 3,   /**< an iteration stopped at its limit */
  FROND_WARN_FAR_FIELD = 4        /**< queries so far from the sites that rounding swamps
                                       the value: those values are NaN */
} frond_status;

/**
 * @brief A static English description of a status code.
 * @param code any value; codes frond does not define give
 *        "unknown status code"
 * @return a string that is never NULL and must not be freed
 */
const char *frond_strerror(frond_status code);

/** @brief Size in bytes of frond_error::message, the terminating NUL included. */
#define FROND_MESSAGE_MAX 512

/**
 * @brief The last error of a free function: its code and a message with
 *        context ("data.txt:12: not a number: 'abc'").
 *
 * Functions that take a `frond_error *err` fill it when they fail (most
 * also clear it on entry); a NULL `err` is allowed everywhere and loses only
 * the message.
 */
typedef struct frond_error {
  frond_status code;                /**< the status of the failed call, #FROND_OK if none */
  char message[FROND_MESSAGE_MAX];  /**< NUL-terminated message, "" if none; long
                                         messages are truncated */
} frond_error;

/**
 * @brief Reset an error record to #FROND_OK with an empty message.
 * @param err the record; NULL does nothing
 */
void frond_error_clear(frond_error *err);

/**
 * @brief Free an array that a frond function allocated for the caller.
 *
 * The scan readers' points (frond_scan_read()), synth-leaf's scan and truth
 * (frond_synth_leaf()), the display and droplet arrays
 * (frond_leaf_display(), frond_surface_display(), frond_droplet_path()), the
 * Gmsh mesh's arrays (frond_qmesh_polygon()) and triangle lists read from
 * files (frond_mesh_read_triangles()).  A caller whose allocator may not be
 * the library's (another C runtime, a language binding) must free them here
 * rather than with its own `free()`.
 *
 * @param p the array; NULL does nothing
 */
void frond_free(void *p);

/**
 * @brief The library's version.
 * @return a static string "MAJOR.MINOR.PATCH"
 */
const char *frond_version(void);

/** @brief Bytes a buffer of frond_format_double() needs, the NUL included. */
#define FROND_DOUBLE_CHARS 32

/**
 * @brief Format a double in the shortest decimal that reads back as the
 *        same double.
 *
 * The fewest significant digits (17 at most) that `strtod` turns back into
 * exactly @p v; "nan", "inf" or "-inf" otherwise; the same whatever the
 * locale.
 *
 * @param buf receives the NUL-terminated text; at least #FROND_DOUBLE_CHARS
 *        bytes
 * @param v the value
 * @return the length of the text, the NUL excluded
 */
size_t frond_format_double(char *buf, double v);

#ifdef __cplusplus
}
#endif
#endif
