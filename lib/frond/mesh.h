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
#ifndef FROND_MESH_H
#define FROND_MESH_H

#include <stdio.h>

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct frond_mesh frond_mesh;

typedef enum frond_delaunay_method {
  FROND_DELAUNAY_INCREMENTAL = 0, /* frond's own, the fast default */
  FROND_DELAUNAY_QHULL = 1        /* Qhull (qhull_r), the reference */
} frond_delaunay_method;

/* The Delaunay triangulation of n sites (xy interleaved).  Cocircular sites
 * (lattices) give one valid Delaunay triangulation; collinear sites on the
 * hull stay hull vertices (no zero-area triangles).  Triangles come numbered
 * in a spatially coherent order.  Errors: FROND_ERR_TOO_FEW (n < 3),
 * FROND_ERR_DUPLICATE (coincident sites, with their indices),
 * FROND_ERR_INVALID (non-finite coordinates or beyond 1e300 in magnitude, or
 * all sites collinear: "sites are collinear"), FROND_ERR_UNSUPPORTED (Qhull
 * not built in), FROND_ERR_RANGE (more than about 1.3e8 sites for the
 * incremental method), FROND_ERR_NOMEM. */
frond_status frond_mesh_delaunay(frond_mesh **out, frond_index n, const double *xy,
                                 frond_delaunay_method method, frond_error *err);

/* A mesh from a caller's triangulation: ntri triples of 0-based vertex
 * indices.  Orientation is fixed to counter-clockwise; neighbours are found.
 * Errors: FROND_ERR_INVALID (n < 3, ntri < 1, a non-finite coordinate, index
 * out of range, degenerate triangle, an edge shared by more than two
 * triangles or by two on the same side of it), FROND_ERR_NOMEM. */
frond_status frond_mesh_from_triangles(frond_mesh **out, frond_index n, const double *xy,
                                       frond_index ntri, const frond_index *tri,
                                       frond_error *err);

void frond_mesh_destroy(frond_mesh **m);

/* Read a triangle list for frond_mesh_from_triangles: text rows "i j k" of
 * 0-based vertex indices below nvertices (frond leaf's triangles.txt).
 * Fields are separated by spaces, tabs or commas; '#' starts a comment;
 * blank lines are skipped.  An index must be a whole number (3 or 3.0, not
 * 3.5).  On success *tri is a malloc'ed array of 3 * *ntri indices the
 * caller frees.  Every error is one line naming the file and line: binary
 * data, a line longer than FROND_READ_LINE_MAX, a row without exactly 3
 * numbers, an index that names no vertex ("triangle 7: vertex '12' is not a
 * node index (0 to 9)"), no triangles.  Orientation and degeneracy are
 * frond_mesh_from_triangles's to check.  Errors: FROND_ERR_IO,
 * FROND_ERR_PARSE, FROND_ERR_INVALID (NULL arguments, nvertices < 1),
 * FROND_ERR_NOMEM; *tri is NULL and *ntri 0 then. */
frond_status frond_mesh_read_triangles(const char *path, frond_index nvertices, frond_index *ntri,
                                       frond_index **tri, frond_error *err);
/* The same from an open stream, read to its end and not closed; name is used
 * in messages (NULL: "(stream)"). */
frond_status frond_mesh_read_triangles_stream(FILE *f, const char *name, frond_index nvertices,
                                              frond_index *ntri, frond_index **tri,
                                              frond_error *err);


frond_index frond_mesh_npoints(const frond_mesh *m);
frond_index frond_mesh_ntriangles(const frond_mesh *m);
const double *frond_mesh_xy(const frond_mesh *m);             /* 2 * npoints */
const frond_index *frond_mesh_triangles(const frond_mesh *m); /* 3 * ntriangles */
const frond_index *frond_mesh_neighbors(const frond_mesh *m); /* 3 * ntriangles */

/* Check the structure (orientation, neighbour symmetry) and, when delaunay is
 * 1, that it is the Delaunay triangulation of its sites: the empty-circumcircle
 * property of every interior edge with the exact in-circle predicate, every
 * site a vertex, and one convex boundary loop.  FROND_ERR_INVALID with the
 * first offending triangle, edge or site. */
frond_status frond_mesh_validate(const frond_mesh *m, int delaunay, frond_error *err);

/* ---- exact geometric predicates ----------------------------------------- */

/* Positive when a, b, c turn counter-clockwise, negative when clockwise, zero
 * when collinear; the sign is exact (adaptive precision) at any scale, from
 * subnormal coordinates to about 1e300.  The magnitude is twice the
 * triangle's signed area, times a power of four when the points' differences
 * lie outside 2^-400..2^500 (the predicate then works on the points scaled by
 * a power of two). */
double frond_orient2d(const double *a, const double *b, const double *c);
/* Positive when d lies inside the circle through a, b, c (counter-clockwise),
 * negative outside, zero on it; exact sign at any scale, as orient2d (the
 * points are scaled when their differences lie outside 2^-180..2^250). */
double frond_incircle(const double *a, const double *b, const double *c, const double *d);

/* ---- point location ------------------------------------------------------- */

typedef struct frond_locator frond_locator;

/* A locator over mesh m (which must outlive it): a bucket grid of start
 * triangles seeding a walk, so that a query costs O(1) expected for
 * well-spread sites, whatever the query order.  Keeps its own copy of the
 * triangles (64 bytes each) for locality.  Meshes with holes or concavities
 * work too (a slower fallback decides where a walk leaves the mesh).
 * Thread-safe once built.  FROND_ERR_INVALID (no mesh or no area),
 * FROND_ERR_RANGE (2^30 triangles or more), FROND_ERR_NOMEM. */
frond_status frond_locator_create(frond_locator **out, const frond_mesh *m, frond_error *err);
void frond_locator_destroy(frond_locator **L);

/* The triangle containing (x, y), or -1 outside the triangulation (and for
 * non-finite x or y).  bary (may be NULL) receives the barycentric
 * coordinates with respect to the triangle's vertices in order (nonnegative,
 * summing to 1; NaN outside).  Points on an edge or vertex are inside, by
 * the exact orientation predicate. */
frond_index frond_locate(const frond_locator *L, double x, double y, double bary[3]);

/* Locate m points q (interleaved): tri[i] (-1 outside), bary[3*i..] (may be
 * NULL; NaN outside).  Runs on OpenMP threads for large m.  FROND_ERR_INVALID
 * for NULL arguments. */
frond_status frond_locate_many(const frond_locator *L, frond_index m, const double *q,
                               frond_index *tri, double *bary);

#ifdef __cplusplus
}
#endif
#endif
