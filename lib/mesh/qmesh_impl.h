/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The library's side of the Gmsh helper (lib/mesh/qmesh_spawn.c). */
#ifndef FROND_QMESH_IMPL_H
#define FROND_QMESH_IMPL_H

#include "frond/core.h"

/* A mesh as the helper sent it: unit-frame nodes, the node of each input
 * vertex (-1: lost), triangles in Gmsh's orientation; all checked to index
 * existing nodes. */
typedef struct frond__qmesh_raw {
  frond_index n, ntri;
  double *xy;
  unsigned char *on_boundary;
  frond_index *vertex_node; /* nb + ng */
  frond_index *tri;         /* 3 ntri */
} frond__qmesh_raw;

/* The helper's path: $FROND_QMESH when set, else the installed helper, else
 * the one in the build tree; NULL (and why in buf) when none is executable. */
const char *frond__qmesh_helper(char *buf, size_t size);

/* Mesh the unit-frame polygon (nb vertices) and guide (ng) at edge length h
 * in a child process running the helper.  On success the caller frees raw's
 * arrays with frond__qmesh_raw_free. */
frond_status frond__qmesh_spawn(frond_index nb, frond_index ng, double h, const double *unit,
                                frond__qmesh_raw *raw, frond_error *err);

void frond__qmesh_raw_free(frond__qmesh_raw *raw);

#endif
