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
#ifndef FROND_CT_H
#define FROND_CT_H

#include "core.h"
#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One macro-element: the triangle (counter-clockwise) and its 19 ordinates. */
typedef struct frond_ct_element {
  double p[6];  /* x0 y0 x1 y1 x2 y2 */
  double b[19]; /* Bezier ordinates, layout private to lib/ct */
} frond_ct_element;

/* Build the element of triangle p from vertex values f[3], vertex gradients
 * g[6] (gx0 gy0 gx1 gy1 gx2 gy2) and, for the edge opposite vertex k (from
 * vertex k+1 to vertex k+2), mid[2k], mid[2k+1]: the gradient at that edge's
 * midpoint, whose component along the edge's normal is used.  mid NULL gives
 * the reduced element.  FROND_ERR_INVALID for a degenerate triangle. */
frond_status frond_ct_element_setup(frond_ct_element *e, const double p[6], const double f[3],
                                    const double g[6], const double mid[6]);

/* Value, gradient (may be NULL) and second derivatives hess = (fxx, fxy, fyy)
 * (may be NULL; piecewise: those of the micro-triangle holding the point) at
 * (x, y), which should lie in the triangle (outside, the nearest
 * micro-triangle's cubic is extended). */
void frond_ct_element_eval(const frond_ct_element *e, double x, double y, double *val,
                           double grad[2], double hess[3]);

/* ---- a surface over a whole mesh -------------------------------------------- */

typedef struct frond_ct frond_ct;

/* The CT surface over mesh m (which must outlive it) from vertex values f[n],
 * vertex gradients grad[2n] and edge-midpoint gradients mid[6 * ntri] laid
 * out per triangle as for frond_ct_element_setup (NULL: the reduced element).
 * For a C1 surface the caller gives each interior edge one midpoint gradient,
 * the same from both of its triangles. */
frond_status frond_ct_create(frond_ct **out, const frond_mesh *m, const double *f,
                             const double *grad, const double *mid, frond_error *err);
void frond_ct_destroy(frond_ct **ct);

/* Evaluate at nq points q (interleaved), located with L (a locator of the
 * same mesh).  val[i] (and grad[2i], grad[2i+1] when grad is not NULL) are
 * NaN outside the triangulation; tri (may be NULL) receives the containing
 * triangle or -1.  Thread-safe. */
frond_status frond_ct_eval(const frond_ct *ct, const frond_locator *L, frond_index nq,
                           const double *q, double *val, double *grad, frond_index *tri);

/* The element of triangle t (for tests and custom evaluation). */
const frond_ct_element *frond_ct_element_of(const frond_ct *ct, frond_index t);

#ifdef __cplusplus
}
#endif
#endif
