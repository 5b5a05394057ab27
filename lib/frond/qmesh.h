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
/**
 * @file frond/qmesh.h
 * @brief Quality meshing of a polygon with Gmsh (the seed's EasyMesh step),
 *        run in a helper process.
 *
 * Gmsh's C API is process-global and changes its process's environment,
 * locale, stack limit and OpenMP thread count, so it never runs in the
 * caller's process: each call starts frond's helper program frond-qmesh
 * (installed in $(libexecdir)/frond; the environment variable FROND_QMESH
 * names another) and exchanges the polygon and the mesh with it over a
 * socket pair.  Calls are reentrant and run in parallel from many threads;
 * each costs a process start and Gmsh's loading (about 0.2 s).  Built only
 * when Gmsh was found at configure time.
 */
#ifndef FROND_QMESH_H
#define FROND_QMESH_H

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * @brief Whether the Gmsh helper is there to run.
 * @return 1 when a helper is found (FROND_QMESH, the installed one, or the
 *         build tree's), else 0
 */
int frond_qmesh_available(void);

/**
 * @brief Mesh a simple polygon with triangles of a target edge length,
 *        keeping the polygon's vertices as nodes.
 *
 * @param nb the number of polygon vertices, at least 3 (either
 *        orientation, not closed by repeating the first vertex)
 * @param boundary 2nb coordinates, interleaved
 * @param h the target edge length, > 0
 * @param nguide the number of vertices of an optional guide polyline,
 *        >= 2, strictly inside the polygon, which mesh edges follow (as the
 *        seed's vertical line does); 0 for none
 * @param guide 2 * nguide coordinates, or NULL when nguide is 0
 * @param n receives the number of nodes
 * @param xy receives 2 * *n node coordinates, the caller's to frond_free()
 * @param on_boundary receives *n flags (1: the node lies on the polygon),
 *        the caller's to frond_free()
 * @param ntri receives the number of triangles (may be NULL with @p tri)
 * @param tri receives 3 * *ntri 0-based vertex indices of Gmsh's triangles,
 *        the caller's to frond_free(); may be NULL to skip
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID (fewer than 3 vertices, non-finite
 *         numbers, h <= 0, a self-intersecting polygon, a guide outside the
 *         polygon, NULL outputs; also a Gmsh failure, with Gmsh's own
 *         message, and a helper that dies or answers nonsense, with how it
 *         ended); #FROND_ERR_RANGE (h so small that more than 10^7 nodes
 *         would be made); #FROND_ERR_UNSUPPORTED (no Gmsh, or no helper to
 *         run); #FROND_ERR_NOMEM
 */
frond_status frond_qmesh_polygon(frond_index nb, const double *boundary, double h,
                                 frond_index nguide, const double *guide, frond_index *n,
                                 double **xy, unsigned char **on_boundary, frond_index *ntri,
                                 frond_index **tri, frond_error *err);

#ifdef __cplusplus
}
#endif
#endif
