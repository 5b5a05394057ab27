/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond triangulations and point location.
 *
 * A frond_mesh holds n sites (copied), triangles as vertex triples in
 * counter-clockwise order, and for each triangle the neighbour across each
 * edge: neighbors[3*t + k] is the triangle across the edge opposite vertex k
 * (from vertex k+1 to vertex k+2, indices mod 3), or -1 on the hull.
 *
 * Delaunay triangulations come from frond's own incremental algorithm
 * (default: Hilbert-curve insertion order, walking point location, adaptive
 * exact orientation and in-circle predicates after Shewchuk 1997) or from
 * Qhull's reentrant library when it was found at configure time; a caller
 * may also hand over a triangulation of its own. */
/**
 * @file frond/mesh.h
 * @brief Triangulations (Delaunay, or the caller's), exact geometric
 *        predicates, and point location.
 *
 * A #frond_mesh holds n sites (copied), triangles as vertex triples in
 * counter-clockwise order, and for each triangle the neighbour across each
 * edge: `neighbors[3*t + k]` is the triangle across the edge opposite vertex
 * k (from vertex k+1 to vertex k+2, indices mod 3), or -1 on the hull.
 *
 * Delaunay triangulations come from frond's own incremental algorithm (the
 * default: Hilbert-curve insertion order, walking point location, adaptive
 * exact orientation and in-circle predicates after Shewchuk 1997) or from
 * Qhull's reentrant library when it was found at configure time.  Meshes
 * and locators are immutable once made: any number of threads may read
 * them at once.
 */
#ifndef FROND_MESH_H
#define FROND_MESH_H

#include <stdio.h>

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief An opaque triangulation, freed with frond_mesh_destroy(). */
typedef struct frond_mesh frond_mesh;

/** @brief Which Delaunay triangulation code frond_mesh_delaunay() runs. */
typedef enum frond_delaunay_method {
  FROND_DELAUNAY_INCREMENTAL = 0, /**< frond's own, the fast default */
  FROND_DELAUNAY_QHULL = 1        /**< Qhull (qhull_r), the reference, when built in */
} frond_delaunay_method;

/**
 * @brief The Delaunay triangulation of a set of sites.
 *
 * Cocircular sites (lattices) give one valid Delaunay triangulation;
 * collinear sites on the hull stay hull vertices (no zero-area triangles).
 * Triangles come numbered in a spatially coherent order.
 *
 * @param out receives the mesh (NULL after a failure)
 * @param n the number of sites, at least 3
 * @param xy 2n coordinates, interleaved (copied)
 * @param method #FROND_DELAUNAY_INCREMENTAL or #FROND_DELAUNAY_QHULL
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_TOO_FEW (n < 3); #FROND_ERR_DUPLICATE
 *         (coincident sites, with their indices); #FROND_ERR_INVALID
 *         (NULL arguments, non-finite coordinates or beyond 1e300 in
 *         magnitude, all sites collinear: "sites are collinear", an unknown
 *         method); #FROND_ERR_UNSUPPORTED (Qhull not built in);
 *         #FROND_ERR_RANGE (more than about 1.3e8 sites for the incremental
 *         method); #FROND_ERR_NOMEM
 */
frond_status frond_mesh_delaunay(frond_mesh **out, frond_index n, const double *xy,
                                 frond_delaunay_method method, frond_error *err);

/**
 * @brief A mesh from a caller's triangulation.
 *
 * Orientation is fixed to counter-clockwise and neighbours are found.
 *
 * @param out receives the mesh (NULL after a failure)
 * @param n the number of sites, at least 3
 * @param xy 2n coordinates, interleaved (copied)
 * @param ntri the number of triangles, at least 1
 * @param tri 3 * ntri 0-based vertex indices (copied)
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID (n < 3, ntri < 1, NULL arrays, a
 *         non-finite coordinate, an index out of range, a degenerate
 *         triangle, an edge shared by more than two triangles or by two on
 *         the same side of it); #FROND_ERR_RANGE; #FROND_ERR_NOMEM
 */
frond_status frond_mesh_from_triangles(frond_mesh **out, frond_index n, const double *xy,
                                       frond_index ntri, const frond_index *tri,
                                       frond_error *err);

/**
 * @brief Free a mesh and set `*m` to NULL.
 * @param m the mesh's handle; NULL or a NULL handle does nothing
 */
void frond_mesh_destroy(frond_mesh **m);

/**
 * @brief Read a triangle list for frond_mesh_from_triangles(): text rows
 *        "i j k" of 0-based vertex indices (frond leaf's triangles.txt).
 *
 * Fields are separated by spaces, tabs or commas; '#' starts a comment;
 * blank lines are skipped.  An index must be a whole number (3 or 3.0, not
 * 3.5) below @p nvertices.  Every error is one line naming the file and
 * line: binary data, a line longer than #FROND_READ_LINE_MAX, a row without
 * exactly 3 numbers, an index that names no vertex ("triangle 7: vertex '12'
 * is not a node index (0 to 9)"), no triangles.  Orientation and degeneracy
 * are frond_mesh_from_triangles()'s to check.
 *
 * @param path the file's name
 * @param nvertices the number of vertices the indices refer to, at least 1
 * @param ntri receives the number of triangles (0 after a failure)
 * @param tri receives a new array of 3 * *ntri indices, the caller's to
 *        free with frond_free() (NULL after a failure)
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_IO; #FROND_ERR_PARSE; #FROND_ERR_INVALID
 *         (NULL arguments, nvertices < 1); #FROND_ERR_NOMEM
 */
frond_status frond_mesh_read_triangles(const char *path, frond_index nvertices, frond_index *ntri,
                                       frond_index **tri, frond_error *err);
/**
 * @brief frond_mesh_read_triangles() from an open stream, read to its end
 *        and not closed.
 * @param f the stream
 * @param name the stream's name in messages (NULL: "(stream)")
 * @param nvertices the number of vertices the indices refer to, at least 1
 * @param ntri receives the number of triangles
 * @param tri receives a new array of 3 * *ntri indices (free with
 *        frond_free())
 * @param err receives the message on failure (may be NULL)
 * @return as frond_mesh_read_triangles()
 */
frond_status frond_mesh_read_triangles_stream(FILE *f, const char *name, frond_index nvertices,
                                              frond_index *ntri, frond_index **tri,
                                              frond_error *err);


/**
 * @brief The number of sites (vertices).
 * @param m the mesh (NULL gives 0)
 * @return n
 */
frond_index frond_mesh_npoints(const frond_mesh *m);
/**
 * @brief The number of triangles.
 * @param m the mesh (NULL gives 0)
 * @return ntri
 */
frond_index frond_mesh_ntriangles(const frond_mesh *m);
/**
 * @brief The sites.
 * @param m the mesh (NULL gives NULL)
 * @return 2 * npoints coordinates, interleaved, owned by @p m
 */
const double *frond_mesh_xy(const frond_mesh *m);
/**
 * @brief The triangles.
 * @param m the mesh (NULL gives NULL)
 * @return 3 * ntriangles vertex indices, counter-clockwise, owned by @p m
 */
const frond_index *frond_mesh_triangles(const frond_mesh *m);
/**
 * @brief The neighbours across the edges.
 * @param m the mesh (NULL gives NULL)
 * @return 3 * ntriangles triangle indices (entry 3t + k: across the edge
 *         opposite vertex k of triangle t), -1 on the hull; owned by @p m
 */
const frond_index *frond_mesh_neighbors(const frond_mesh *m);

/**
 * @brief Check a mesh's structure and, optionally, that it is Delaunay.
 *
 * The structure: orientation and neighbour symmetry.  With @p delaunay 1
 * also the empty-circumcircle property of every interior edge with the
 * exact in-circle predicate, every site a vertex, and one convex boundary
 * loop.
 *
 * @param m the mesh
 * @param delaunay 1 to check the Delaunay property too, 0 not
 * @param err receives the first offending triangle, edge or site (may be
 *        NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID; #FROND_ERR_NOMEM
 */
frond_status frond_mesh_validate(const frond_mesh *m, int delaunay, frond_error *err);

/* ---- exact geometric predicates ----------------------------------------- */

/**
 * @brief The exact orientation of three points.
 *
 * The sign is exact (adaptive precision) at any scale, from subnormal
 * coordinates to about 1e300.  Thread-safe.
 *
 * @param a a point (x, y)
 * @param b a point (x, y)
 * @param c a point (x, y)
 * @return positive when a, b, c turn counter-clockwise, negative when
 *         clockwise, zero when collinear.  The magnitude is twice the
 *         triangle's signed area, times a power of four when the points'
 *         differences lie outside 2^-400..2^500 (the predicate then works on
 *         the points scaled by a power of two).
 */
double frond_orient2d(const double *a, const double *b, const double *c);
/**
 * @brief The exact in-circle test.
 *
 * Exact sign at any scale, as frond_orient2d() (the points are scaled when
 * their differences lie outside 2^-180..2^250).  Thread-safe.
 *
 * @param a a point of the circle
 * @param b a point of the circle
 * @param c a point of the circle (a, b, c counter-clockwise)
 * @param d the point tested
 * @return positive when d lies inside the circle through a, b, c, negative
 *         outside, zero on it
 */
double frond_incircle(const double *a, const double *b, const double *c, const double *d);

/* ---- point location ------------------------------------------------------- */

/** @brief An opaque point locator over a mesh, freed with frond_locator_destroy(). */
typedef struct frond_locator frond_locator;

/**
 * @brief A locator over a mesh.
 *
 * A bucket grid of start triangles seeding a walk, so that a query costs
 * O(1) expected for well-spread sites, whatever the query order.  Keeps its
 * own copy of the triangles (64 bytes each) for locality.  Meshes with holes
 * or concavities work too (a slower fallback decides where a walk leaves
 * the mesh).  Thread-safe once built.
 *
 * @param out receives the locator (NULL after a failure)
 * @param m the mesh, which must outlive the locator
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID (no mesh or no area);
 *         #FROND_ERR_RANGE (2^30 triangles or more); #FROND_ERR_NOMEM
 */
frond_status frond_locator_create(frond_locator **out, const frond_mesh *m, frond_error *err);
/**
 * @brief Free a locator and set `*L` to NULL.
 * @param L the locator's handle; NULL or a NULL handle does nothing
 */
void frond_locator_destroy(frond_locator **L);

/**
 * @brief The triangle containing a point.
 *
 * Points on an edge or vertex are inside, by the exact orientation
 * predicate.  Thread-safe.
 *
 * @param L the locator
 * @param x the point's x
 * @param y the point's y
 * @param bary receives the barycentric coordinates with respect to the
 *        triangle's vertices in order (nonnegative, summing to 1; NaN
 *        outside); may be NULL
 * @return the triangle's index, or -1 outside the triangulation (and for
 *         non-finite x or y, or a NULL locator)
 */
frond_index frond_locate(const frond_locator *L, double x, double y, double bary[3]);

/**
 * @brief Locate many points; runs on OpenMP threads for large m.
 * @param L the locator
 * @param m the number of points
 * @param q 2m coordinates, interleaved
 * @param tri receives m triangle indices (-1 outside)
 * @param bary receives 3m barycentric coordinates (NaN outside), or NULL
 * @return #FROND_OK; #FROND_ERR_INVALID (NULL arguments, m < 0)
 */
frond_status frond_locate_many(const frond_locator *L, frond_index m, const double *q,
                               frond_index *tri, double *bary);

#ifdef __cplusplus
}
#endif
#endif
