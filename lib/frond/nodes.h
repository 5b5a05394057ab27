/* Domains and node sets for PDEs on scattered nodes (strong-form collocation, RBF-FD).
 *
 * A frond_domain is a closed region of the plane: a square, a disk or a simple polygon.
 * frond_nodes_generate fills it with a quasi-uniform node set: boundary nodes at spacing about
 * h along the boundary, then interior nodes by an advancing front in the style of Slak and
 * Kosec ("On generation of node distributions for meshless PDE discretizations", SIAM J. Sci.
 * Comput. 41(5), 2019): every node in turn, in the order they were made, proposes candidates
 * on a circle of radius h about itself, and a candidate is kept when it lies in the domain and
 * no node is nearer than h.  Work and memory are O(N).  Generation runs in a frame scaled by a
 * power of two, so that a domain scaled by any factor (1e-100, 1e50) and shifted gives the same
 * pattern, scaled and shifted, to rounding. */
#ifndef FROND_NODES_H
#define FROND_NODES_H

#include <stdint.h>

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct frond_domain frond_domain;

/* The square [x0, x0 + side] x [y0, y0 + side].  Errors: FROND_ERR_INVALID (out NULL, a
 * non-finite number, side <= 0, coordinates beyond 1e300 in magnitude), FROND_ERR_NOMEM. */
frond_status frond_domain_square(frond_domain **out, double x0, double y0, double side,
                                 frond_error *err);

/* The closed disk of centre (cx, cy) and radius > 0.  Errors as frond_domain_square. */
frond_status frond_domain_disk(frond_domain **out, double cx, double cy, double radius,
                               frond_error *err);

/* The simple polygon of nv >= 3 vertices (xy interleaved, copied), in either orientation, not
 * closed by repeating the first vertex.  Refused with FROND_ERR_INVALID and a message naming
 * the vertices or edges: fewer than 3 vertices, a non-finite coordinate or one beyond 1e300,
 * two consecutive vertices that coincide, edges that cross, touch or overlap other than at
 * their shared vertex (a bowtie, a vertex repeated later on, a spike folding back), zero
 * area.  FROND_ERR_NOMEM.  The check is a sweep over edge bounding boxes with exact
 * orientation predicates: O(nv log nv) for outlines. */
frond_status frond_domain_polygon(frond_domain **out, frond_index nv, const double *xy,
                                  frond_error *err);

/* The polygon whose vertices are the rows "x y" of a text file, read by frond_points_read in
 * FROND_READ_XY mode (spaces, tabs or commas, '#' comments, blank lines; as frond leaf
 * --boundary FILE).  A last row equal to the first (a closed outline) is dropped.  Every
 * message starts with the file's name: the reader's "poly.txt:7: not a number: 'abc'", or the
 * polygon's "poly.txt: polygon is not simple: ..." (vertices numbered from 0 in data-row
 * order).  Errors: those of frond_points_read and frond_domain_polygon. */
frond_status frond_domain_read_polygon(frond_domain **out, const char *path, frond_error *err);

/* Free a domain and set *d to NULL.  NULL-safe. */
void frond_domain_destroy(frond_domain **d);

/* The area (exact for the square, pi r^2 for the disk, the shoelace sum for a polygon) and the
 * length of the boundary.  NaN for a NULL domain. */
double frond_domain_area(const frond_domain *d);
double frond_domain_perimeter(const frond_domain *d);

/* 1 when (x, y) lies in the closed domain (inside or on the boundary), 0 outside or for
 * non-finite x or y.  Exact for squares and polygons (comparisons and the exact orientation
 * predicate: a point on an edge is inside); for the disk it is (x-cx)^2 + (y-cy)^2 <= r^2 in
 * floating point, exact to a few ulps of r^2.  A polygon's query costs O(1) expected for
 * outline-like polygons (edges bucketed in horizontal strips).  Thread-safe. */
int frond_domain_contains(const frond_domain *d, double x, double y);

/* A node set: n nodes, the first nb of them on the boundary.
 *   xy      2n coordinates, interleaved
 *   normal  2nb outward unit normals of the boundary nodes; at a square's corner or a polygon's
 *           corner vertex the normalized bisector of the two edges' normals
 *   part    nb labels: the square's side (0 bottom, 1 right, 2 top, 3 left; the corners belong
 *           to the bottom and top sides), 0 on the disk, the polygon's edge index (edge i runs
 *           from vertex i to vertex i+1; a vertex belongs to the edge it starts)
 *   h       the spacing used
 * Filled by frond_nodes_generate*, freed by frond_nodes_free. */
typedef struct frond_nodes {
  frond_index n, nb;
  double *xy;
  double *normal;
  int *part;
  double h;
} frond_nodes;

/* Free a node set's arrays and zero it.  NULL-safe; safe on a zeroed or freed set. */
void frond_nodes_free(frond_nodes *nodes);

/* Fill domain d with about n_target nodes (10 <= n_target <= 1e8) in total, boundary nodes
 * included.  The spacing h is chosen from the domain's area and perimeter (the packing
 * density of the fill was measured once: about 1.15 h^2 of area per interior node) and
 * corrected once if the count misses by more than 5%, so that the count comes within a few
 * per cent of n_target for n_target >= 100 (small targets on thin domains may miss more).
 *
 * Boundary: every polygon (and square) corner is a node, a corner being a vertex where the
 * boundary turns by more than 20 degrees; between corners (and round a disk, or round a polygon
 * with no corner, such as a finely sampled outline) nodes are spaced evenly in arc length at
 * the spacing nearest h that fits, m = round(L / h) pieces over a stretch of length L.
 * Interior: the advancing front above, candidates at 12 evenly spaced angles with a random
 * rotation per node, seeded from the boundary nodes.  Distances: interior nodes are at least h
 * apart and at least h from every boundary node (to 1e-12 relative), so that (with boundary
 * spacing s <= 1.5 h) they keep at least h sqrt(1 - (s/2h)^2) >= 0.66 h, and for stretches
 * longer than a few h about 0.86 h, from the boundary: no separate boundary-distance test is
 * needed and boundary and interior nodes do not crowd.  Boundary nodes are at least 0.75 h
 * apart along stretches longer than h (features smaller than h, such as a notch narrower than
 * h, bring corners closer).  Deterministic: the same domain, target and seed give the same
 * nodes, on any machine with IEEE doubles.  On success *nodes owns its arrays (free them with
 * frond_nodes_free); on failure *nodes is zeroed.  Errors: FROND_ERR_INVALID (NULL
 * arguments), FROND_ERR_RANGE (n_target outside 10..1e8), FROND_ERR_NOMEM. */
frond_status frond_nodes_generate(const frond_domain *d, frond_index n_target, uint64_t seed,
                                  frond_nodes *nodes, frond_error *err);

/* The same at a given spacing h (finite, > 0).  FROND_ERR_INVALID for a bad h, FROND_ERR_RANGE
 * when h is so small that more than about 1e8 nodes would be made. */
frond_status frond_nodes_generate_h(const frond_domain *d, double h, uint64_t seed,
                                    frond_nodes *nodes, frond_error *err);

/* The mesh ratio of a node set in domain d: the radius of the largest empty circle centred in
 * the domain (the fill distance: the largest distance from a point of the domain to its nearest
 * node) divided by the smallest distance between two nodes.  A square grid gives 0.707, a
 * hexagonal one 0.577.  The fill distance is the maximum over the candidates where it can be
 * attained: the circumcentres of the nodes' Delaunay triangles that lie in the domain (their
 * circumradii are exact up to rounding) and, on the boundary, the points equidistant from the
 * two nearest nodes (found by bisection between boundary samples spaced h/8, with the nearest
 * node of each sample from a neighbour grid, and refined recursively when a third node is
 * nearer), plus the boundary's vertices.  This is exact up to rounding and the bisection's
 * tolerance (1e-12 of the spacing) except when a node's nearest-node region meets the boundary
 * only between two samples and not at a sample or a refined point, which the recursion
 * catches for straight edges and circles; so the ratio is a lower bound, sharp in practice.
 * The smallest distance is exact (a neighbour grid).  Costs one Delaunay triangulation, about
 * 1 microsecond per node.  Errors: FROND_ERR_INVALID (NULL arguments, fewer than 3 nodes,
 * nodes all collinear), FROND_ERR_DUPLICATE (two nodes coincide), FROND_ERR_NOMEM. */
frond_status frond_nodes_mesh_ratio(const frond_nodes *nodes, const frond_domain *d,
                                    double *ratio, frond_error *err);

#ifdef __cplusplus
}
#endif
#endif
