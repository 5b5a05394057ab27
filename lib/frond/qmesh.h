/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Quality meshing of a polygon with Gmsh (the seed's EasyMesh step).
 *
 * Gmsh's C API is process-global and changes its process's environment,
 * locale, stack limit and OpenMP thread count, so it never runs in the
 * caller's process: each call starts frond's helper program frond-qmesh
 * (installed in $(libexecdir)/frond; the environment variable FROND_QMESH
 * names another) and exchanges the polygon and the mesh with it over a
 * socket pair.  Calls are reentrant and run in parallel from many threads;
 * each costs a process start and Gmsh's loading (about 0.2 s).  Built only
 * when Gmsh was found at configure time. */
#ifndef FROND_QMESH_H
#define FROND_QMESH_H

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* 1 when the Gmsh helper is there to run (FROND_QMESH, the installed one,
 * or the build tree's). */
int frond_qmesh_available(void);

/* Mesh the simple polygon boundary (nb >= 3 vertices, xy interleaved, either
 * orientation, not closed by repeating the first vertex) with triangles of
 * target edge length h > 0, keeping the polygon's vertices as nodes.  An
 * optional guide polyline (nguide >= 2 vertices, strictly inside the polygon,
 * or nguide = 0 and guide NULL) is embedded so that mesh edges follow it, as
 * the seed's vertical line does.  On success *xy is an array of
 * 2 * *n node coordinates and *on_boundary an array of *n flags (1:
 * the node lies on the polygon), both the caller's to frond_free; *tri (may be NULL
 * to skip) receives 3 * *ntri 0-based vertex indices of Gmsh's triangles.
 * Errors: FROND_ERR_INVALID (fewer than 3 vertices, non-finite numbers,
 * h <= 0, a self-intersecting polygon, a guide outside the polygon),
 * FROND_ERR_RANGE (h so small that more than 10^7 nodes would be made),
 * FROND_ERR_UNSUPPORTED (no Gmsh, or no helper to run), FROND_ERR_NOMEM; a
 * Gmsh failure is FROND_ERR_INVALID with Gmsh's own message, and so is a
 * helper that dies or answers nonsense (with how it ended). */
frond_status frond_qmesh_polygon(frond_index nb, const double *boundary, double h,
                                 frond_index nguide, const double *guide, frond_index *n,
                                 double **xy, unsigned char **on_boundary, frond_index *ntri,
                                 frond_index **tri, frond_error *err);

#ifdef __cplusplus
}
#endif
#endif
