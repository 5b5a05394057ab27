/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The PLY reader behind frond_scan_read.  Private to libfrond. */
#ifndef FROND_PLY_H
#define FROND_PLY_H

#include <stdio.h>

#include "frond/core.h"

/* Read the vertices' x y z from a PLY stream positioned just after its "ply"
 * line (which counts as header line 1); name is used in messages.  On
 * failure nothing is left allocated and *n, *xyz are untouched. */
frond_status frond__ply_read(FILE *f, const char *name, frond_index *n, double **xyz,
                             frond_error *err);

#endif
