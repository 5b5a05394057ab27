/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond Clough-Tocher surfaces: C1 piecewise cubics on a triangulation.
 *
 * Each macro-triangle is split at its centroid into three micro-triangles,
 * with one cubic in Bezier form on each; the 19 Bezier ordinates are fixed by
 * the vertex values and gradients and, on each edge, the normal derivative at
 * the edge midpoint, and the surface is C1 across every edge (inner and
 * outer).  In the reduced variant (Lancaster's, as in the seed paper) the
 * midpoint normal derivative is the mean of the normal components of the two
 * vertex gradients, i.e. the normal derivative varies linearly along the
 * edge; it reproduces quadratics, the full element reproduces cubics. */
/**
 * @file frond/ct.h
 * @brief Clough-Tocher surfaces: C1 piecewise cubics on a triangulation,
 *        one macro-element at a time or over a whole mesh.
 *
 * Each macro-triangle is split at its centroid into three micro-triangles,
 * with one cubic in Bezier form on each; the 19 Bezier ordinates are fixed
 * by the vertex values and gradients and, on each edge, the normal
 * derivative at the edge midpoint, and the surface is C1 across every edge.
 * In the reduced variant (Lancaster's, as in the seed paper) the midpoint
 * normal derivative is the mean of the normal components of the two vertex
 * gradients; it reproduces quadratics, the full element cubics.
 */
#ifndef FROND_CT_H
#define FROND_CT_H

#include "core.h"
#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief One macro-element: its triangle and its 19 Bezier ordinates. */
typedef struct frond_ct_element {
  double p[6];  /**< the vertices x0 y0 x1 y1 x2 y2, counter-clockwise */
  double b[19]; /**< the Bezier ordinates, in a layout private to lib/ct */
} frond_ct_element;

/**
 * @brief Build the element of one triangle.
 *
 * @param e receives the element
 * @param p the triangle x0 y0 x1 y1 x2 y2 (counter-clockwise)
 * @param f the vertex values
 * @param g the vertex gradients gx0 gy0 gx1 gy1 gx2 gy2
 * @param mid for the edge opposite vertex k (from vertex k+1 to vertex k+2),
 *        `mid[2k]`, `mid[2k+1]`: the gradient at that edge's midpoint,
 *        whose component along the edge's normal is used; NULL gives the
 *        reduced element
 * @return #FROND_OK; #FROND_ERR_INVALID for NULL or non-finite input or a
 *         triangle degenerate to working precision
 */
frond_status frond_ct_element_setup(frond_ct_element *e, const double p[6], const double f[3],
                                    const double g[6], const double mid[6]);

/**
 * @brief Evaluate an element.
 *
 * The point should lie in the triangle; outside, the nearest
 * micro-triangle's cubic is extended.  Thread-safe.
 *
 * @param e the element
 * @param x the point's x
 * @param y the point's y
 * @param val receives the value
 * @param grad receives the gradient (may be NULL)
 * @param hess receives the second derivatives fxx, fxy, fyy of the
 *        micro-triangle holding the point (may be NULL)
 */
void frond_ct_element_eval(const frond_ct_element *e, double x, double y, double *val,
                           double grad[2], double hess[3]);

/* ---- a surface over a whole mesh -------------------------------------------- */

/** @brief An opaque Clough-Tocher surface over a mesh, freed with frond_ct_destroy(). */
typedef struct frond_ct frond_ct;

/**
 * @brief The CT surface over a mesh.
 *
 * For a C1 surface the caller gives each interior edge one midpoint
 * gradient, the same from both of its triangles.  A triangle flat to
 * working precision (a sliver) gets no element: a point in it takes the
 * edge cubic of the nearest of its short edges (which its neighbours share)
 * with a normal derivative interpolated between the ends.
 *
 * @param out receives the surface (NULL after a failure)
 * @param m the mesh, which must outlive the surface
 * @param f one value per vertex
 * @param grad two gradient components per vertex
 * @param mid six numbers per triangle, laid out as for
 *        frond_ct_element_setup(), or NULL for the reduced element
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID (NULL arguments, non-finite
 *         numbers, every triangle flat); #FROND_ERR_NOMEM
 */
frond_status frond_ct_create(frond_ct **out, const frond_mesh *m, const double *f,
                             const double *grad, const double *mid, frond_error *err);
/**
 * @brief Free a surface and set `*ct` to NULL.
 * @param ct the surface's handle; NULL or a NULL handle does nothing
 */
void frond_ct_destroy(frond_ct **ct);

/**
 * @brief Evaluate a surface at many points.
 *
 * Thread-safe; runs on OpenMP threads for many points.
 *
 * @param ct the surface
 * @param L a locator of the same mesh
 * @param nq the number of points
 * @param q 2nq coordinates, interleaved
 * @param val receives nq values, NaN outside the triangulation
 * @param grad receives 2nq gradient components, NaN outside (may be NULL)
 * @param tri receives nq containing triangles, -1 outside (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID (NULL arguments, nq < 0)
 */
frond_status frond_ct_eval(const frond_ct *ct, const frond_locator *L, frond_index nq,
                           const double *q, double *val, double *grad, frond_index *tri);

/**
 * @brief The element of a triangle (for tests and custom evaluation).
 * @param ct the surface
 * @param t a triangle index
 * @return the element, owned by @p ct; NULL for an index out of range or a
 *         flat triangle
 */
const frond_ct_element *frond_ct_element_of(const frond_ct *ct, frond_index t);

#ifdef __cplusplus
}
#endif
#endif
