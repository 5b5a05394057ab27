/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Domains and node sets for PDEs on scattered nodes (strong-form collocation, RBF-FD).
 *
 * A frond_domain is a closed region of the plane: a square, a disk or a simple polygon.
 * frond_nodes_generate fills it with a quasi-uniform node set: boundary nodes at spacing about
 * h along the boundary, then interior nodes by an advancing front in the style of Slak and
 * Kosec ("On generation of node distributions for meshless PDE discretizations", SIAM J. Sci.
 * Comput. 41(5), 2019): every node in turn, in the order they were made, proposes candidates
 * on a circle of radius h about itself, and a candidate is kept when it lies in the domain and
 * no node is nearer than h; then a few sweeps of relaxation push the interior nodes apart
 * towards a hexagonal pattern, which fills the holes the front leaves (its mesh ratio falls from
 * about 1.05 to about 0.9).  Work and memory are O(N).  Generation runs in a frame scaled by a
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

/* The square [x0, x0 + side] x [y0, y0 + side], the far sides at x0 + side and y0 + side as
 * rounded once.  Errors: FROND_ERR_INVALID (out NULL, a non-finite number, side <= 0,
 * coordinates beyond 1e300 in magnitude, a side so small beside the corner that x0 + side
 * rounds to x0), FROND_ERR_NOMEM. */
frond_status frond_domain_square(frond_domain **out, double x0, double y0, double side,
                                 frond_error *err);

/* The closed disk of centre (cx, cy) and radius > 0.  Errors as frond_domain_square (the disk
 * must lie within 1e300 in magnitude). */
frond_status frond_domain_disk(frond_domain **out, double cx, double cy, double radius,
                               frond_error *err);

/* The simple polygon of nv >= 3 vertices (xy interleaved, copied), in either orientation, not
 * closed by repeating the first vertex.  Refused with FROND_ERR_INVALID and a message naming
 * the vertices or edges: fewer than 3 vertices ("polygon needs at least 3 vertices, got 2"),
 * a non-finite coordinate or one beyond 1e300 ("polygon vertex 4: ..."), two consecutive
 * vertices that coincide ("polygon has a zero-length edge: consecutive vertices 2 and 3
 * coincide"), zero area ("polygon has zero area: its 3 vertices are collinear"), a vertex
 * repeated later on ("polygon is not simple: vertices 2 and 5 coincide at (1, 1)"), edges
 * that cross, touch or overlap other than at their shared vertex (a bowtie, a vertex on
 * another edge, a spike folding back: "polygon is not simple: edges 0 (vertices 0-1) and 2
 * (vertices 2-3) cross|touch|overlap").  FROND_ERR_NOMEM.  The check sorts the vertices (for
 * repeats), then sweeps the edges' bounding boxes in x and tests the pairs whose boxes
 * overlap with exact orientation predicates: O(nv log nv) for outlines (O(nv^2) at worst, for
 * polygons of many long edges side by side). */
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

/* A node set: n nodes, the first nb of them on the boundary (in order along it).
 *   xy      2n coordinates, interleaved
 *   normal  2nb outward unit normals of the boundary nodes; at a square's corner or at a node
 *           on a polygon's vertex (every corner is one) the normalized bisector of the two
 *           edges' normals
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
 * included.  The spacing h is chosen from the domain's area A and perimeter P by a count
 * model fitted once to the fill (1.146 h^2 of area per interior node, less a layer of 0.63
 * nodes per length h along the boundary, and about one boundary node per length h:
 * n = A / (1.146 h^2) + 0.37 P / h) and corrected once if the count misses by more than 2%:
 * from the measured interior density and boundary count, or, for a domain that is mostly
 * boundary layer (a thin strip, a comb), by scaling the measured boundary count as 1 / h and
 * the interior's as 1 / h^2.  So the count comes within about 1% of n_target for n_target >=
 * 100 on squares, disks, L-shapes, leaf outlines and thin strips (small targets may miss
 * more: 10 on the unit square gives 13).
 *
 * Boundary: every polygon (and square) corner is a node, a corner being a vertex where the
 * boundary turns by more than 20 degrees; between corners (and round a disk, or round a polygon
 * with no corner, such as a finely sampled outline) nodes are spaced evenly in arc length at
 * the spacing nearest h that fits, m = round(L / h) pieces over a stretch of length L (at
 * least 1; at least 3 round a closed stretch, which starts at vertex 0, or at angle 0 on a
 * disk).  Boundary nodes lie in the closed domain: exactly on it at polygon vertices and on
 * the square's sides, within a few ulps inside it elsewhere (moved inwards along the normal
 * until frond_domain_contains holds).
 * Interior: the advancing front above, candidates at 12 evenly spaced angles with a random
 * rotation per node (splitmix64 from seed), seeded from the boundary nodes; then
 * FROND_NODES_RELAX_SWEEPS sweeps of relaxation (lib/pde/relax.c): every interior node moves by
 * 0.07 a times the sum of repulsive forces (r/a) ((a/r)^4 - (a/rc)^4) from the nodes within
 * rc = 1.4 a, where a is the spacing of a hexagonal pattern of the interior's density (about
 * 1.15 h), and by at most 0.3 a per sweep; boundary nodes stay fixed; all moves of a sweep are
 * computed from the old positions, so that neither node order nor thread count changes the
 * result.  A move that would leave the domain is refused, and a move is shortened so that the
 * node stays at least 0.8 h from every boundary node.  The relaxation keeps the count: the
 * count model and its correction above are those of the front.
 * Distances, guaranteed: interior nodes lie in the domain and at least 0.8 h from every
 * boundary node (to 1e-12 relative), so that (with boundary spacing s <= 1.5 h) they keep at
 * least h sqrt(0.64 - (s/2h)^2) from straight stretches of the boundary, about 0.62 h where s is
 * near h.  Measured, not guaranteed (squares, disks, L-shapes, leaf outlines of 500..3e5
 * nodes, two seeds): interior nodes at least 0.93 h apart, at least 0.94 h from boundary nodes,
 * the fill distance 0.79..0.90 h and the mesh ratio 0.80..0.96 (the front alone: 1.02..1.09).
 * With relax_sweeps = 0 (frond_nodes_generate_opts) the front's own guarantees hold instead:
 * interior nodes at least h apart and at least h from every boundary node (to 1e-12 relative),
 * hence at least h sqrt(1 - (s/2h)^2) >= 0.66 h, and for stretches longer than a few h about
 * 0.86 h, from the boundary.  Either way the boundary nodes are the same, and they are at least
 * 0.75 h apart along stretches longer than h (features smaller than h, such as a notch
 * narrower than h, bring corners closer).  Deterministic: the same domain, target and seed give
 * the same nodes, bit for bit, from the same build, whatever the number of threads; the front
 * and the relaxation use only IEEE arithmetic (no libm but sqrt), so other machines agree too
 * unless their libm's cos, sin, atan2 or hypot (disk boundary, corner test, edge lengths) differ
 * in the last bit or the compiler contracts multiply-adds, either of which can flip a near tie
 * and change the pattern.  Measured (bench/bench_nodes, one thread, a shared machine): about 8
 * to 12 microseconds per node at 1e4..1e6 nodes, nearly all of it the relaxation (the front
 * alone: 0.5 to 0.6); sweeps of 4096 interior nodes or more run in parallel under OpenMP.  On
 * success *nodes owns its arrays (free them with frond_nodes_free); on failure *nodes is zeroed.
 * Errors: FROND_ERR_INVALID (NULL arguments), FROND_ERR_RANGE (n_target outside 10..1e8),
 * FROND_ERR_NOMEM. */
frond_status frond_nodes_generate(const frond_domain *d, frond_index n_target, uint64_t seed,
                                  frond_nodes *nodes, frond_error *err);

/* frond_nodes_generate with options; opts NULL means the defaults.
 *   relax_sweeps  sweeps of relaxation after the front, 0..10000 (FROND_NODES_RELAX_SWEEPS by
 *                 default); 0 gives the front alone, with its guarantee that interior nodes
 *                 are at least h apart and at least h from every boundary node
 * Errors: those of frond_nodes_generate, and FROND_ERR_INVALID for relax_sweeps out of range. */
#define FROND_NODES_RELAX_SWEEPS 60
typedef struct frond_nodes_options {
  int relax_sweeps;
} frond_nodes_options;

frond_status frond_nodes_generate_opts(const frond_domain *d, frond_index n_target,
                                       uint64_t seed, const frond_nodes_options *opts,
                                       frond_nodes *nodes, frond_error *err);

/* The same at a given spacing h (finite, > 0; nodes->h is h exactly), relaxed by the default
 * sweeps.  FROND_ERR_INVALID for a
 * bad h, FROND_ERR_RANGE when h is so small that more than about 1e8 nodes would be made (by
 * the count model, before anything is made). */
frond_status frond_nodes_generate_h(const frond_domain *d, double h, uint64_t seed,
                                    frond_nodes *nodes, frond_error *err);

/* The mesh ratio of a node set in domain d: the radius of the largest empty circle centred in
 * the domain (the fill distance: the largest distance from a point of the domain to its nearest
 * node) divided by the smallest distance between two nodes.  A square grid gives 0.707, a
 * hexagonal one 0.577; sets from frond_nodes_generate give 0.8 to 0.95, and 1.0 to 1.2 for the
 * front alone (relax_sweeps = 0: the front leaves holes up to about 1.08 h; corners bring
 * boundary nodes closer than h).  Only nodes->n and
 * nodes->xy are read, and nodes->h when it is finite and > 0 (else the smallest spacing stands
 * for it); the nodes need not lie in d.  The fill distance is the maximum over the candidates
 * where it can be attained: the circumcentres of the nodes' Delaunay triangles (lib/mesh's
 * exact triangulation) that lie in the domain, with their circumradii; and on the boundary,
 * samples spaced h/8 along every edge (the disk's circle), at most about 64 n + 4096 of them in
 * all (sparser when the domain is large beside the nodes), each with its nearest node from a
 * neighbour grid, and between two consecutive samples with different nearest nodes i and j the
 * boundary point equidistant from i and j, found by bisection to 1e-12 of the spacing; when a
 * third node is nearer there, both halves are searched again with it (to depth 64).  The
 * samples (the vertices among them) count too.  On straight edges (squares, polygons) this is
 * exact up to rounding and the bisection's tolerance: nearest-node regions are convex, so two
 * samples with the same nearest node have it all along the segment between them.  On the
 * disk's circle a region can meet the circle only between two samples of another node and be
 * missed; so the ratio is a lower bound there, sharp in practice.  The smallest distance is
 * exact (the shortest Delaunay edge).  Everything runs in the domain's unit frame, so that any
 * scale works.  Costs one Delaunay triangulation: about 1 microsecond per node.  Errors:
 * FROND_ERR_INVALID (NULL arguments, fewer than 3 nodes, nodes all collinear),
 * FROND_ERR_DUPLICATE (two nodes coincide), FROND_ERR_NOMEM; *ratio is NaN on failure. */
frond_status frond_nodes_mesh_ratio(const frond_nodes *nodes, const frond_domain *d,
                                    double *ratio, frond_error *err);

#ifdef __cplusplus
}
#endif
#endif
