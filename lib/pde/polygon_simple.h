/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The simplicity check of a polygon's outline (polygon_simple.c).  Not installed. */
#ifndef FROND_PDE_POLYGON_SIMPLE_H
#define FROND_PDE_POLYGON_SIMPLE_H

#include "frond/core.h"

/* FROND_OK when the nv >= 3 finite vertices xy (not closed by repetition) bound a simple
 * polygon of positive area; else FROND_ERR_INVALID with a message naming the vertices or
 * edges ("polygon is not simple: edges 0 (vertices 0-1) and 2 (vertices 2-3) cross"), or
 * FROND_ERR_NOMEM.  Exact: orientation predicates and comparisons only. */
frond_status frond__polygon_check_simple(frond_index nv, const double *xy, frond_error *err);

#endif
