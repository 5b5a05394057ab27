/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* NumPy's .npy format for 2-D float64 arrays: point files, query batches
 * and result files.  Private to libfrond and the frond command.
 *
 * Read: versions 1.0, 2.0 and 3.0; dtype '<f8' only (float64,
 * little-endian); 2-D shapes only; C order, or Fortran order (columns one
 * after another), which is read column by column (a stream of batches in
 * Fortran order needs a seekable file).  Every value must be finite, as in
 * text files.  Rows in messages are numbered from 0, as numpy's indices.
 * Write: version 1.0, '<f8', C order, a header of FROND__NPY_HEADER_BYTES
 * whose row count can be rewritten in place once it is known. */
#ifndef FROND_NPY_H
#define FROND_NPY_H

#include <stdio.h>

#include "frond/points.h"

/* Bytes of the header frond writes (magic, version, length, dictionary):
 * numpy's 64-byte alignment, room for any row count. */
#define FROND__NPY_HEADER_BYTES 128

/* The longest header read (numpy writes under 200 bytes for these arrays). */
#define FROND__NPY_HEADER_MAX (1 << 20)

/* A mode for readers that choose by the column count, as the first row of
 * a text file chooses for sites without values: 2 columns are
 * FROND_READ_XY, 3 or more FROND_READ_XYF_ANY. */
#define FROND__NPY_SITES ((frond_read_mode)100)

typedef struct frond__npy_in frond__npy_in;

/* Read and check the header of the .npy stream f (name for messages; NULL:
 * "(stream)"), positioned at its start.  mode says what the columns are:
 * FROND_READ_XY 2 (x y), FROND_READ_XYF 3 (x y f), FROND_READ_XYF_ANY 3 or
 * more, FROND__NPY_SITES 2 or more.  When f is a regular file its size is checked against the shape
 * now.  Errors (FROND_ERR_PARSE unless said): "file too short for a .npy
 * header", "not a .npy file (bad magic)", "unsupported .npy version 4.0"
 * (FROND_ERR_UNSUPPORTED), "truncated header", "header length N is more
 * than ...", "malformed header: ...", "dtype '<f4' is not ... '<f8'"
 * (FROND_ERR_UNSUPPORTED), "1-D array, shape (5,): expected 2-D (rows,
 * columns)", "shape (9, 4): expected 3 columns (x y f)", "truncated data",
 * "N bytes after the data", FROND_ERR_IO, FROND_ERR_NOMEM, FROND_ERR_INVALID. */
frond_status frond__npy_open(frond__npy_in **out, FILE *f, const char *name, frond_read_mode mode,
                             frond_error *err);

frond_index frond__npy_rows(const frond__npy_in *r);
int frond__npy_columns(const frond__npy_in *r);
int frond__npy_fortran(const frond__npy_in *r);

/* The next rows, at most max, into rows (columns numbers each, row by row):
 * *got of them, fewer than max only at the end, 0 after it.  Errors:
 * "row R, column C (numbered from 0): non-finite value nan", "truncated
 * data: R of N rows", "bytes after the data" (checked at the end of a
 * stream that is not a regular file), FROND_ERR_IO; after one, every call
 * fails. */
frond_status frond__npy_next(frond__npy_in *r, frond_index max, double *rows, frond_index *got,
                             frond_error *err);

/* Free the reader and set *r to NULL; NULL-safe.  Does not close the stream. */
void frond__npy_close(frond__npy_in **r);

/* A whole .npy point file, as frond_points_read (mode, flags, "no data
 * points", coincident sites at "rows 3 and 7 (numbered from 0)"). */
frond_status frond__npy_read_points(frond_points **out, FILE *f, const char *name,
                                    frond_read_mode mode, unsigned flags, frond_error *err);

/* The FROND__NPY_HEADER_BYTES header of a rows x cols '<f8' C-order array
 * into buf (that many bytes, no terminator).  0, or -1 for rows < 0 or cols
 * outside 1..1000000. */
int frond__npy_header(char *buf, frond_index rows, int cols);

/* Write that header to f (at its start; name for messages); FROND_ERR_IO. */
frond_status frond__npy_write_header(FILE *f, const char *name, frond_index rows, int cols,
                                     frond_error *err);

/* Append rows x cols numbers, row by row, little-endian; FROND_ERR_IO. */
frond_status frond__npy_write_rows(FILE *f, const char *name, frond_index rows, int cols,
                                   const double *v, frond_error *err);

/* Rewrite the header of the seekable f with the final row count, and leave
 * f at its end; FROND_ERR_IO. */
frond_status frond__npy_set_rows(FILE *f, const char *name, frond_index rows, int cols,
                                 frond_error *err);

#endif
