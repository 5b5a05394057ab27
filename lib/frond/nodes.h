/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Domains and node sets for PDEs on scattered nodes (strong-form collocation, RBF-FD).
 *
 * A frond_domain is a closed region of the plane: a square, a disk or a simple polygon.
 * frond_nodes_generate fills it with a quasi-uniform node set: boundary nodes at spacing about
 * h along the boundary, then interior nodes by an advancing front in the style of Slak and
 * Kosec ("On generation of node distributions for meshless PDE discretizations", SIAM J. Sci.
 * Comput. 41(5), 2019): every node in turn, in the order they were made, proposes candidates
 * on a circle of radius h about itself, and a candidate is kept when it lies in the domain and
 * no node is nearer than h; then sweeps of relaxation push the interior nodes apart towards a
 * hexagonal pattern, which fills the holes the front leaves, and a polish repairs the worst
 * spots left (the mesh ratio falls from about 1.05 to 0.79-0.81).  Work and memory are O(N).  Generation runs in a frame scaled by a
 * power of two, so that a domain scaled by any factor (1e-100, 1e50) and shifted gives the same
 * pattern, scaled and shifted, to rounding. */
/**
 * @file frond/nodes.h
 * @brief Domains (square, disk, simple polygon) and quasi-uniform node sets
 *        in them, for PDEs on scattered nodes.
 *
 * A #frond_domain is a closed region of the plane.  frond_nodes_generate()
 * fills it with boundary nodes at spacing about h along the boundary, then
 * interior nodes by an advancing front in the style of Slak and Kosec ("On
 * generation of node distributions for meshless PDE discretizations", SIAM
 * J. Sci. Comput. 41(5), 2019), then sweeps of relaxation that push the
 * interior nodes apart towards a hexagonal pattern, then a polish of the
 * worst spots (the mesh ratio falls from about 1.05 to 0.79-0.81).  Work
 * and memory are O(N).  Generation runs
 * in a frame scaled by a power of two, so that a domain scaled by any factor
 * (1e-100, 1e50) and shifted gives the same pattern, scaled and shifted, to
 * rounding.  Domains are immutable once made and may be shared between
 * threads.
 */
#ifndef FROND_NODES_H
#define FROND_NODES_H

#include <stdint.h>

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief An opaque closed region of the plane, freed with frond_domain_destroy(). */
typedef struct frond_domain frond_domain;

/**
 * @brief The square [x0, x0 + side] x [y0, y0 + side].
 *
 * The far sides lie at x0 + side and y0 + side as rounded once.
 *
 * @param out receives the domain (NULL after a failure)
 * @param x0 the lower-left corner's x
 * @param y0 the lower-left corner's y
 * @param side the side, > 0
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID (@p out NULL, a non-finite number,
 *         side <= 0, coordinates beyond 1e300 in magnitude, a side so small
 *         beside the corner that x0 + side rounds to x0); #FROND_ERR_NOMEM
 */
frond_status frond_domain_square(frond_domain **out, double x0, double y0, double side,
                                 frond_error *err);

/**
 * @brief The closed disk of a centre and radius.
 * @param out receives the domain (NULL after a failure)
 * @param cx the centre's x
 * @param cy the centre's y
 * @param radius the radius, > 0
 * @param err receives the message on failure (may be NULL)
 * @return as frond_domain_square() (the disk must lie within 1e300 in
 *         magnitude)
 */
frond_status frond_domain_disk(frond_domain **out, double cx, double cy, double radius,
                               frond_error *err);

/**
 * @brief A simple polygon.
 *
 * Either orientation; not closed by repeating the first vertex.  The
 * simplicity check sorts the vertices (for repeats), then sweeps the edges'
 * bounding boxes in x and tests the pairs whose boxes overlap with exact
 * orientation predicates: O(nv log nv) for outlines (O(nv^2) at worst, for
 * polygons of many long edges side by side).
 *
 * @param out receives the domain (NULL after a failure)
 * @param nv the number of vertices, at least 3
 * @param xy 2nv coordinates, interleaved (copied)
 * @param err receives the message on failure, naming the vertices or edges
 *        (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID for fewer than 3 vertices ("polygon
 *         needs at least 3 vertices, got 2"), a non-finite coordinate or one
 *         beyond 1e300 ("polygon vertex 4: ..."), two consecutive vertices
 *         that coincide ("polygon has a zero-length edge: consecutive
 *         vertices 2 and 3 coincide"), zero area ("polygon has zero area: its
 *         3 vertices are collinear"), a vertex repeated later on ("polygon is
 *         not simple: vertices 2 and 5 coincide at (1, 1)"), edges that
 *         cross, touch or overlap other than at their shared vertex (a
 *         bowtie, a vertex on another edge, a spike folding back: "polygon is
 *         not simple: edges 0 (vertices 0-1) and 2 (vertices 2-3)
 *         cross|touch|overlap"); #FROND_ERR_NOMEM
 */
frond_status frond_domain_polygon(frond_domain **out, frond_index nv, const double *xy,
                                  frond_error *err);

/**
 * @brief The polygon whose vertices are the rows "x y" of a text file.
 *
 * Read by frond_points_read() in #FROND_READ_XY mode (spaces, tabs or
 * commas, '#' comments, blank lines; as frond leaf --boundary FILE and frond
 * leaf's outline.txt).  A last row equal to the first (a closed outline) is
 * dropped.  Every message starts with the file's name: the reader's
 * "poly.txt:7: not a number: 'abc'", or the polygon's "poly.txt: polygon is
 * not simple: ..." (vertices numbered from 0 in data-row order).
 *
 * @param out receives the domain (NULL after a failure)
 * @param path the file's name
 * @param err receives the message on failure (may be NULL)
 * @return the errors of frond_points_read() and frond_domain_polygon()
 */
frond_status frond_domain_read_polygon(frond_domain **out, const char *path, frond_error *err);

/**
 * @brief Free a domain and set `*d` to NULL.
 * @param d the domain's handle; NULL or a NULL handle does nothing
 */
void frond_domain_destroy(frond_domain **d);

/**
 * @brief A domain's area: exact for the square, pi r^2 for the disk, the
 *        shoelace sum for a polygon.
 * @param d the domain
 * @return the area; NaN for NULL
 */
double frond_domain_area(const frond_domain *d);
/**
 * @brief The length of a domain's boundary.
 * @param d the domain
 * @return the perimeter; NaN for NULL
 */
double frond_domain_perimeter(const frond_domain *d);

/**
 * @brief Whether a point lies in the closed domain (inside or on the
 *        boundary).
 *
 * Exact for squares and polygons (comparisons and the exact orientation
 * predicate: a point on an edge is inside); for the disk it is
 * (x-cx)^2 + (y-cy)^2 <= r^2 in floating point, exact to a few ulps of
 * r^2.  A polygon's query costs O(1) expected for outline-like polygons
 * (edges bucketed in horizontal strips).  Thread-safe.
 *
 * @param d the domain
 * @param x the point's x
 * @param y the point's y
 * @return 1 inside or on the boundary; 0 outside, for non-finite x or y, or
 *         for NULL
 */
int frond_domain_contains(const frond_domain *d, double x, double y);

/**
 * @brief A node set: n nodes, the first nb of them on the boundary (in
 *        order along it).
 *
 * Filled by frond_nodes_generate() and its variants, freed by
 * frond_nodes_free().
 */
typedef struct frond_nodes {
  frond_index n;  /**< the number of nodes, boundary included */
  frond_index nb; /**< the number of boundary nodes, which come first */
  double *xy;     /**< 2n coordinates, interleaved */
  double *normal; /**< 2nb outward unit normals of the boundary nodes; at a square's
                       corner or at a node on a polygon's vertex (every corner is one)
                       the normalized bisector of the two edges' normals */
  int *part;      /**< nb labels: the square's side (0 bottom, 1 right, 2 top, 3 left; the
                       corners belong to the bottom and top sides), 0 on the disk, the
                       polygon's edge index (edge i runs from vertex i to vertex i+1; a
                       vertex belongs to the edge it starts) */
  double h;       /**< the spacing used */
} frond_nodes;

/**
 * @brief Free a node set's arrays and zero it.
 * @param nodes the node set; NULL, a zeroed or a freed set does nothing
 */
void frond_nodes_free(frond_nodes *nodes);

/**
 * @brief Fill a domain with about n_target nodes in total, boundary nodes
 *        included.
 *
 * **Count.** The spacing h is chosen from the domain's area A and perimeter
 * P by a count model fitted once to the fill (1.146 h^2 of area per interior
 * node, less a layer of 0.63 nodes per length h along the boundary, and
 * about one boundary node per length h: n = A / (1.146 h^2) + 0.37 P / h)
 * and corrected once if the count misses by more than 2%: from the measured
 * interior density and boundary count, or, for a domain that is mostly
 * boundary layer (a thin strip, a comb), by scaling the measured boundary
 * count as 1 / h and the interior's as 1 / h^2.  So the count comes within
 * about 1% of n_target for n_target >= 100 on squares, disks, L-shapes,
 * leaf outlines and thin strips (small targets may miss more: 10 on the
 * unit square gives 13).
 *
 * **Boundary.** Every polygon (and square) corner is a node, a corner being
 * a vertex where the boundary turns by more than 20 degrees; between
 * corners (and round a disk, or round a polygon with no corner, such as a
 * finely sampled outline) nodes are spaced evenly in arc length at the
 * spacing nearest h that fits, m = round(L / h) pieces over a stretch of
 * length L (at least 1; at least 3 round a closed stretch, which starts at
 * vertex 0, or at angle 0 on a disk).  Boundary nodes lie in the closed
 * domain: exactly on it at polygon vertices and on the square's sides,
 * within a few ulps inside it elsewhere (moved inwards along the normal
 * until frond_domain_contains() holds).
 *
 * **Interior.** The advancing front: candidates at 12 evenly spaced angles
 * with a random rotation per node (splitmix64 from @p seed), seeded from the
 * boundary nodes; then #FROND_NODES_RELAX_SWEEPS sweeps of relaxation: every
 * interior node moves by 0.07 a times the sum of repulsive forces
 * (r/a) ((a/r)^4 - (a/rc)^4) from the nodes within rc = 1.4 a, where a is
 * the spacing of a hexagonal pattern of the interior's density (about
 * 1.15 h), plus 0.9 times its previous move (momentum; none in the last
 * fifth of the sweeps), and by at most 0.3 a per sweep; boundary nodes stay
 * fixed; all moves of a sweep are computed from the old positions, so that
 * neither node order nor thread count changes the result.  A move that
 * would leave the domain is refused, and a move is shortened so that the
 * node stays at least 0.8 h from every boundary node.  Then the polish: up
 * to 8 passes over the Delaunay triangulation, each moving every interior
 * node of a hole larger than 0.772 h (a circumcentre in the domain) or of
 * an edge shorter than 0.98 h, in index order, by 0.01, 0.03 or 0.08 h in
 * one of 16 directions when that lowers the larger of its hole over
 * 0.772 h and 0.98 h over its nearest spacing.  Both keep the count.
 *
 * **Distances, guaranteed.** Interior nodes lie in the domain and at least
 * 0.8 h from every boundary node (to 1e-12 relative), so that (with
 * boundary spacing s <= 1.5 h) they keep at least h sqrt(0.64 - (s/2h)^2)
 * from straight stretches of the boundary, about 0.62 h where s is near h.
 * Measured, not guaranteed (bench/bench_nodes: squares, disks, L-shapes,
 * leaf outlines of 500..3e5 nodes, seeds 1 and 2): interior nodes at least
 * 0.98 h apart, at least 0.98 h from boundary nodes, the fill distance
 * 0.77..0.80 h, and the mesh ratio 0.77..0.80 on the square, the disk and
 * the L-shape, 0.79..0.90 on the serrated leaf outline (0.90 at 500 nodes,
 * whose outline's teeth bring boundary nodes closer than h; the front
 * alone: 1.02..1.09).  A hole still above 0.776 h after the polish (one
 * beside the boundary, on some seeds at 10^5 nodes and more) is repaired:
 * the nodes within 6 h of it relax again with their surroundings fixed,
 * and the polish runs again (seeds 1 to 12 at 10^5 and 2 x 10^5 nodes:
 * 0.787..0.788 on the square and the disk, where 9 of the 48 sets were
 * over 0.8 without it, up to 0.824).  With relax_sweeps =
 * 0 (frond_nodes_generate_opts()) the front's own guarantees hold instead:
 * interior nodes at least h apart and at least h from every boundary node
 * (to 1e-12 relative), hence at least h sqrt(1 - (s/2h)^2) >= 0.66 h, and
 * for stretches longer than a few h about 0.86 h, from the boundary.  Either
 * way the boundary nodes are the same, and they are at least 0.75 h apart
 * along stretches longer than h (features smaller than h, such as a notch
 * narrower than h, bring corners closer).
 *
 * **Determinism.** The same domain, target and seed give the same nodes,
 * bit for bit, from the same build, whatever the number of threads; the
 * front and the relaxation use only IEEE arithmetic (no libm but sqrt), so
 * other machines agree too unless their libm's cos, sin, atan2 or hypot
 * (disk boundary, corner test, edge lengths) differ in the last bit or the
 * compiler contracts multiply-adds, either of which can flip a near tie and
 * change the pattern.
 *
 * **Cost** (bench/bench_nodes, one thread, a shared machine): about 8 to 12
 * microseconds per node at 1e4..1e6 nodes, nearly all of it the relaxation
 * (the front alone: 0.5 to 0.6); sweeps of 4096 interior nodes or more run
 * in parallel under OpenMP.
 *
 * @param d the domain
 * @param n_target the number of nodes wanted, 10..1e8
 * @param seed the random seed
 * @param nodes receives the node set, which owns its arrays (free them with
 *        frond_nodes_free()); zeroed on failure
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID (NULL arguments); #FROND_ERR_RANGE
 *         (n_target outside 10..1e8); #FROND_ERR_NOMEM
 */
frond_status frond_nodes_generate(const frond_domain *d, frond_index n_target, uint64_t seed,
                                  frond_nodes *nodes, frond_error *err);

/** @brief The default number of relaxation sweeps of frond_nodes_generate(). */
#define FROND_NODES_RELAX_SWEEPS 100
/** @brief Options of frond_nodes_generate_opts(). */
typedef struct frond_nodes_options {
  int relax_sweeps; /**< sweeps of relaxation after the front, 0..10000
                         (#FROND_NODES_RELAX_SWEEPS by default), then the polish; 0 gives
                         the front alone (no polish either), with its guarantee that
                         interior nodes are at least h apart and at least h from every
                         boundary node */
} frond_nodes_options;

/**
 * @brief frond_nodes_generate() with options.
 * @param d the domain
 * @param n_target the number of nodes wanted, 10..1e8
 * @param seed the random seed
 * @param opts the options (NULL: the defaults)
 * @param nodes receives the node set (free with frond_nodes_free()); zeroed
 *        on failure
 * @param err receives the message on failure (may be NULL)
 * @return the errors of frond_nodes_generate(), and #FROND_ERR_INVALID for
 *         relax_sweeps out of range
 */
frond_status frond_nodes_generate_opts(const frond_domain *d, frond_index n_target,
                                       uint64_t seed, const frond_nodes_options *opts,
                                       frond_nodes *nodes, frond_error *err);

/**
 * @brief Fill a domain at a given spacing, relaxed by the default sweeps.
 * @param d the domain
 * @param h the spacing, finite and > 0 (nodes->h is h exactly)
 * @param seed the random seed
 * @param nodes receives the node set (free with frond_nodes_free()); zeroed
 *        on failure
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID (NULL arguments, a bad h);
 *         #FROND_ERR_RANGE (h so small that more than about 1e8 nodes would
 *         be made, by the count model, before anything is made);
 *         #FROND_ERR_NOMEM
 */
frond_status frond_nodes_generate_h(const frond_domain *d, double h, uint64_t seed,
                                    frond_nodes *nodes, frond_error *err);

/**
 * @brief The mesh ratio of a node set in a domain: the fill distance over
 *        the smallest distance between two nodes.
 *
 * The fill distance is the radius of the largest empty circle centred in
 * the domain (the largest distance from a point of the domain to its
 * nearest node).  A square grid gives 0.707, a hexagonal one 0.577; sets
 * from frond_nodes_generate() give 0.8 to 0.95, and 1.0 to 1.2 for the front
 * alone (relax_sweeps = 0: the front leaves holes up to about 1.08 h;
 * corners bring boundary nodes closer than h).
 *
 * The fill distance is the maximum over the candidates where it can be
 * attained: the circumcentres of the nodes' Delaunay triangles that lie in
 * the domain, with their circumradii; and on the boundary, samples spaced
 * h/8 along every edge (the disk's circle), at most about 64 n + 4096 of
 * them in all, each with its nearest node, and between two consecutive
 * samples with different nearest nodes i and j the boundary point
 * equidistant from i and j, found by bisection to 1e-12 of the spacing
 * (searched again, to depth 64, when a third node is nearer there).  On
 * straight edges (squares, polygons) this is exact up to rounding and the
 * bisection's tolerance; on the disk's circle the ratio is a lower bound,
 * sharp in practice.  The smallest distance is exact (the shortest Delaunay
 * edge).  Everything runs in the domain's unit frame, so that any scale
 * works.  Costs one Delaunay triangulation: about 1 microsecond per node.
 *
 * @param nodes the node set: only n and xy are read, and h when it is
 *        finite and > 0 (else the smallest spacing stands for it); the
 *        nodes need not lie in @p d
 * @param d the domain
 * @param ratio receives the ratio (NaN on failure)
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID (NULL arguments, fewer than 3
 *         nodes, nodes all collinear); #FROND_ERR_DUPLICATE (two nodes
 *         coincide); #FROND_ERR_NOMEM
 */
frond_status frond_nodes_mesh_ratio(const frond_nodes *nodes, const frond_domain *d,
                                    double *ratio, frond_error *err);

#ifdef __cplusplus
}
#endif
#endif
