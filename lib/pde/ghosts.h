/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* RBF-FD's ghost nodes at Neumann nodes (ghosts.c).  Private. */
#ifndef FROND_PDE_GHOSTS_H
#define FROND_PDE_GHOSTS_H

#include "pde_impl.h"

/* The rows of the Neumann nodes that have a ghost: each on the node's k - 1 nearest nodes,
 * columns ascending. */
typedef struct frond__ghost_rows {
  frond_index count; /* the Neumann nodes with a ghost */
  frond_index width; /* entries per row: k - 1 */
  frond_index *slot; /* nb: node i's row is cols/vals + slot[i] * width; -1 for none */
  frond_index *cols;
  double *vals;
} frond__ghost_rows;

/* The ghosted rows of every Neumann node with room for a ghost, on p->grid's k nearest
 * nodes, and their right-hand sides written into rhs.  neumann_src holds f * scale^2 at the
 * Neumann nodes, rhs their g * scale.  Nodes without a ghost keep their rhs and get slot -1. */
frond_status frond__pde_ghost_rows(const frond_pde *p, const double *normal,
                                   const unsigned char *neumann, frond_index k,
                                   const double *neumann_src, double *rhs,
                                   frond__ghost_rows *out, frond_error *err);
void frond__pde_ghost_rows_free(frond__ghost_rows *g);

#endif
