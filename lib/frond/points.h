/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond point sets: n sites in the plane with zero or more value columns.
 *
 * Sites are stored interleaved (x0 y0 x1 y1 ...).  Values are stored column
 * by column: value set s of site i is values[s * n + i], so that several
 * right-hand sides can be fitted with one factorization. */
/**
 * @file frond/points.h
 * @brief Point sets: n sites in the plane with zero or more value columns,
 *        built in memory or read from text files.
 *
 * Sites are stored interleaved (x0 y0 x1 y1 ...).  Values are stored column
 * by column: value set s of site i is `values[s * n + i]`, so that several
 * right-hand sides can be fitted with one factorization.  A point set is
 * immutable once made; it may be read from several threads at once.
 */
#ifndef FROND_POINTS_H
#define FROND_POINTS_H

#include <stdio.h>

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * @brief An opaque point set (sites and value columns), owned by the caller
 *        and freed with frond_points_destroy().
 */
typedef struct frond_points frond_points;

/** @brief What each row of a text file must hold (frond_points_read()). */
typedef enum frond_read_mode {
  FROND_READ_XY = 0,    /**< exactly 2 columns: x y (query files) */
  FROND_READ_XYF = 1,   /**< exactly 3 columns: x y f */
  FROND_READ_XYF_ANY = 2 /**< x y f1 [f2 ...]: 3 or more columns, the same on every row */
} frond_read_mode;

/** @brief Flags of frond_points_read() and frond_points_read_stream(). */
enum {
  FROND_READ_MERGE_DUPLICATES = 1u << 0 /**< average the values of coincident sites
                                             instead of failing */
};

/** @brief Longest line the point reader accepts, in bytes, the line ending excluded. */
#define FROND_READ_LINE_MAX 4096

/**
 * @brief Create a point set by copying sites and values.
 *
 * @param out receives the new point set (NULL after a failure)
 * @param n number of sites, at least 1
 * @param nvalues number of value columns, 0 or more
 * @param xy 2n coordinates, interleaved; all finite
 * @param values n * nvalues values, column-major (`values[s * n + i]`); all
 *        finite; NULL when @p nvalues is 0
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID (NULL @p out or @p xy, negative
 *         counts, NULL @p values with @p nvalues > 0, a non-finite number),
 *         #FROND_ERR_TOO_FEW (n = 0), #FROND_ERR_RANGE (the sizes overflow
 *         #frond_index), #FROND_ERR_NOMEM
 */
frond_status frond_points_create(frond_points **out, frond_index n, int nvalues,
                                 const double *xy, const double *values, frond_error *err);

/**
 * @brief Free a point set and set `*p` to NULL.
 * @param p the point set's handle; NULL or a NULL handle does nothing
 */
void frond_points_destroy(frond_points **p);

/**
 * @brief The number of sites.
 * @param p the point set (NULL gives 0)
 * @return n
 */
frond_index frond_points_count(const frond_points *p);
/**
 * @brief The number of value columns.
 * @param p the point set (NULL gives 0)
 * @return nvalues, 0 for a query set
 */
int frond_points_nvalues(const frond_points *p);
/**
 * @brief The sites.
 * @param p the point set (NULL gives NULL)
 * @return 2n coordinates, interleaved, owned by @p p
 */
const double *frond_points_xy(const frond_points *p);
/**
 * @brief The values.
 * @param p the point set (NULL gives NULL)
 * @return n * nvalues numbers, column-major, owned by @p p; NULL when there
 *         are no value columns
 */
const double *frond_points_values(const frond_points *p);

/**
 * @brief Read a point set from a text file of rows "x y [f ...]".
 *
 * Fields are separated by spaces, tabs or commas; '#' starts a comment;
 * blank lines are skipped.  Every error names the file and line: an
 * unreadable file, binary data, a line longer than #FROND_READ_LINE_MAX, a
 * non-numeric token, NaN or Inf, a wrong or ragged column count, no data,
 * duplicate sites in the value modes (unless #FROND_READ_MERGE_DUPLICATES,
 * which averages their values and keeps the first occurrence's place).  The
 * #FROND_READ_XY mode is for query files: it never checks for duplicates,
 * and repeated points are kept in order.
 *
 * @param out receives the point set (NULL after a failure)
 * @param path the file's name
 * @param mode the columns each row must hold
 * @param flags 0 or #FROND_READ_MERGE_DUPLICATES
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_IO, #FROND_ERR_PARSE, #FROND_ERR_DUPLICATE,
 *         #FROND_ERR_INVALID (NULL arguments, a bad mode or flags),
 *         #FROND_ERR_NOMEM
 */
frond_status frond_points_read(frond_points **out, const char *path, frond_read_mode mode,
                               unsigned flags, frond_error *err);

/**
 * @brief frond_points_read() from an open stream.
 *
 * The stream is read ahead in blocks, to its end, and not closed.
 *
 * @param out receives the point set (NULL after a failure)
 * @param f the stream
 * @param name the stream's name in messages (NULL: "(stream)")
 * @param mode the columns each row must hold
 * @param flags 0 or #FROND_READ_MERGE_DUPLICATES
 * @param err receives the message on failure (may be NULL)
 * @return as frond_points_read()
 */
frond_status frond_points_read_stream(frond_points **out, FILE *f, const char *name,
                                      frond_read_mode mode, unsigned flags, frond_error *err);

/**
 * @brief Find coincident sites (exact equality; -0 equals 0).
 *
 * Linear time for typical data, O(n log n) at worst.
 *
 * @param p the point set
 * @param first receives the index of the earlier site of the first repeat
 *        in input order, or -1 (may be NULL)
 * @param second receives the index of the later site, > @p first, or -1
 *        (may be NULL)
 * @param err receives the message naming both sites on #FROND_ERR_DUPLICATE
 *        (may be NULL)
 * @return #FROND_OK when all sites differ; #FROND_ERR_DUPLICATE;
 *         #FROND_ERR_INVALID (@p p NULL); #FROND_ERR_NOMEM
 */
frond_status frond_points_find_duplicate(const frond_points *p, frond_index *first,
                                         frond_index *second, frond_error *err);

#ifdef __cplusplus
}
#endif
#endif
