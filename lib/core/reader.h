/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The text reader in batches, for inputs too large to hold: rows of a fixed
 * column count by the point reader's rules and messages.  Private to
 * libfrond and the frond command. */
#ifndef FROND_READER_H
#define FROND_READER_H

#include <stdio.h>

#include "frond/points.h"

typedef struct frond__text_rows frond__text_rows;

/* Read f (not closed; name for messages, NULL: "(stream)") in batches of
 * FROND_READ_XY (2 columns) or FROND_READ_XYF (3) rows.  Errors:
 * FROND_ERR_INVALID (NULL arguments, FROND_READ_XYF_ANY), FROND_ERR_NOMEM. */
frond_status frond__text_rows_open(frond__text_rows **out, FILE *f, const char *name,
                                   frond_read_mode mode, frond_error *err);

/* The next rows, at most max, into rows (columns numbers each, row by row):
 * *got of them, fewer than max only at the end of the input, 0 after it.
 * The errors of frond_points_read, with file and line ("no data points"
 * when the input held none); after one, every call fails. */
frond_status frond__text_rows_next(frond__text_rows *t, frond_index max, double *rows,
                                   frond_index *got, frond_error *err);

int frond__text_rows_columns(const frond__text_rows *t);

/* Bytes of the input consumed so far: progress against a file's size. */
long long frond__text_rows_offset(const frond__text_rows *t);

/* Free the reader and set *t to NULL; NULL-safe.  Does not close the stream. */
void frond__text_rows_close(frond__text_rows **t);

#endif
