/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The leaf pipeline's private state and the steps' internal interfaces. */
#ifndef FROND_LEAF_IMPL_H
#define FROND_LEAF_IMPL_H

/* The largest neighbourhood of the smoothing and noise-floor fits: local
 * quadratics need no more, and their stack scratch is sized by it. */
#define LEAF_KNN_MAX 64

#include "../core/internal.h"
#include "frond/leaf.h"
#include "../neighbor/grid.h"
#include "../neighbor/kdtree.h"

enum { LEAF_BOUNDARY_CONCAVE, LEAF_BOUNDARY_CONVEX, LEAF_BOUNDARY_GIVEN };
enum { LEAF_NODES_AUTO, LEAF_NODES_GMSH, LEAF_NODES_GREEDY };
enum { LEAF_GUIDE_NONE, LEAF_GUIDE_U, LEAF_GUIDE_V };
enum { LEAF_SURFACE_AUTO, LEAF_SURFACE_HEIGHT, LEAF_SURFACE_PARAMETRIC };

typedef struct leaf_fit_option {
  char *key, *value;
} leaf_fit_option;

struct frond_leaf {
  /* options */
  double outlier_sigmas; /* <= 0: off */
  int petiole;
  int boundary;
  double alpha;
  int nodes;
  double edge, node_fraction, max_fraction, tolerance;
  int guide;
  int raw_values;
  int smooth_k, noise_k, stencil_k;
  const frond_scheme *scheme;
  double fold_max, steep_max;
  int surface; /* LEAF_SURFACE_*: the fit's kind */
  double outliers_max, petiole_max; /* caps on the shares removed */
  int threads; /* OpenMP threads of a run; 0: the caller's */
  leaf_fit_option *fit_opts;
  int nfit_opts;
  double *given;            /* given boundary points */
  frond_index ngiven;
  int given_dim;
  double *guide_uv;
  frond_index nguide;
  frond_leaf_progress_fn progress;
  void *progress_ctx;
  frond_error err;

  /* results of the last run */
  int have_result;
  frond_leaf_report report;
  frond_index n;            /* kept points */
  frond_index *source;      /* n: index in the scan given to run */
  double *uvw;              /* 3n */
  double *fit;              /* n */
  double *param;            /* 2n: each point's parameters (s, t); (u, v) for a height field */
  double *nearest;          /* 3n: each point's nearest surface point (NaN outside) */
  double *dist;             /* n: signed distance to the surface along its normal */
  double *error;            /* n: signed error, surface minus point (along the normal for
                               a parametric fit, in w for a height field; NaN outside) */
  unsigned char *role;      /* n */
  frond_index nremoved;
  double *removed_xyz;      /* 3 nremoved */
  frond_mesh *mesh;         /* nodes = mesh vertices */
  frond_index *node_point;  /* the kept point each node sits on */
  double *node_values;
  double *outline;          /* 2 noutline */
  frond_index noutline;
  double *node_uvw;         /* 3 nodes: the node values of every coordinate */
  frond_interp *interp;     /* w(s, t) */
  frond_interp *part[2];    /* u(s, t), v(s, t) of a parametric fit; NULL for a height field */
  frond_index tails_dropped;
};

/* ---- frame.c --------------------------------------------------------------- */

/* The least-squares plane of the points with keep[i] != 0 (keep NULL: all):
 * origin their centroid, rotation rows the principal axes (largest spread
 * first, normal last), each axis signed by the point cloud's own third
 * moment along it so that the frame moves with the scan.  Row-major 3x3. */
frond_status frond__leaf_plane(frond_index n, const double *xyz, const unsigned char *keep,
                               double origin[3], double rotation[9], frond_error *err);

/* The principal axes of the m points xyz[3 idx[j]]: rows of axes, the
 * largest spread first, the least (the normal) last.  0, or -1 when the
 * points span no plane. */
int frond__leaf_local_axes(int m, const frond_index *idx, const double *xyz, double axes[9]);

/* Median distance from each point to its nearest neighbour in 3-D (found
 * among its nearest neighbours in uv, which is exact for a height field and
 * close for the rest): the scan's spacing, the unit of every threshold. */
double frond__leaf_spacing(const frond__grid *g, frond_index n, const double *uvw);

/* The share of points with a uv-neighbour on another part of the leaf: a
 * height difference over 8 times (uv distance + spacing). */
double frond__leaf_fold_fraction(const frond__grid *g, frond_index n, const double *uvw,
                                 double spacing);

/* The share of the points with keep[i] (keep NULL: all; tree t over xyz)
 * whose local normal (of their 12 nearest neighbours) lies more than 60
 * degrees from normal: where a height field over the plane is steep. */
double frond__leaf_steep_fraction(const frond__kdtree *t, frond_index n, const double *xyz,
                                  const unsigned char *keep, const double normal[3]);

/* ---- clean.c --------------------------------------------------------------- */

/* Flag isolated points (keep[i] = 0): the mean 3-D distance to their 8
 * nearest neighbours (tree t over the n points xyz) beyond the median + 3
 * sigmas robust sigmas.  sigmas <= 0: off. */
frond_status frond__leaf_isolated(const frond__kdtree *t, frond_index n, const double *xyz,
                                  double sigmas, unsigned char *keep, frond_index *removed,
                                  frond_error *err);

/* Flag spikes among the points with keep[i] (keep[i] = 0): the leave-one-
 * out residual along the local normal beyond sigmas robust sigmas of all
 * of them (frond__leaf_normal_residuals, 30 neighbours).  sigmas <= 0: off. */
frond_status frond__leaf_spikes(frond_index n, const double *xyz, double sigmas,
                                unsigned char *keep, frond_index *removed, frond_error *err);

/* Leave-one-out residuals across the surface: for each point, the k
 * nearest other points in 3-D (tree t over xyz), their principal plane, the
 * quadratic height over it fitted to them, and the fit's height at the
 * point minus the point's (NaN where the neighbours span no plane). */
frond_status frond__leaf_normal_residuals(const frond__kdtree *t, frond_index n, const double *xyz,
                                          int k, double *res, frond_error *err);

/* Flag the petiole (keep[i] = 0): the part of the projected outline that
 * a morphological opening cuts off, that reaches farthest from the blade
 * (beyond 3.5 opening radii) and that keeps its width along its length. */
frond_status frond__leaf_petiole(frond_index n, const double *uvw, double spacing,
                                 unsigned char *keep, frond_index *removed, frond_error *err);

/* ---- geodesic.c, flatten.c --------------------------------------------------- */

/* A first flattening of n points on a surface in space (tree t over xyz):
 * shortest paths in the graph of each point's 10 nearest neighbours, and
 * classical scaling of the distances to 48 landmarks (landmark Isomap),
 * into uv (2n).  *reached: the points linked to the first landmark (all n
 * for a scan in one piece; uv is not set otherwise). */
frond_status frond__leaf_geodesic_embedding(const frond__kdtree *t, frond_index n,
                                            const double *xyz, double *uv,
                                            frond_index *reached, frond_error *err);

/* As-rigid-as-possible parameterisation of the triangles tri (nt, indices
 * of the nv points xyz, counter-clockwise in uv), from the least-squares
 * conformal map of the start uv (2 nv, updated; points in no triangle keep
 * theirs); *iterations: the local/global rounds made. */
frond_status frond__leaf_arap(frond_index nv, const double *xyz, frond_index nt,
                              const frond_index *tri, double *uv, int *iterations,
                              frond_error *err);

/* How far a flattening is from an isometry, over its triangles (weights:
 * their areas in space); s1 >= s2 are the singular values of a triangle's
 * map from space to the parameters. */
typedef struct frond__flattening {
  double area_distortion;      /* median |log(s1 s2)| */
  double area_distortion_p95;  /* its 95th percentile */
  double angle_distortion;     /* median s1 / s2 - 1 */
  double angle_distortion_p95; /* its 95th percentile */
  double area_ratio;           /* parameter area over area in space */
  frond_index triangles;       /* triangles of the flattened mesh */
  int iterations;              /* ARAP rounds */
} frond__flattening;

/* Flatten n scan points (uvw: the plane frame) to parameters uv (2n): the
 * geodesic embedding of every point; a coarse mesh (points 2.5 spacings
 * apart, moved onto their neighbours' local quadratic, their Delaunay
 * triangles in the embedding with no edge over 3 median edges in space,
 * the largest edge-connected piece) flattened by ARAP from its conformal
 * map; every point mapped through it (piecewise linear in the embedding);
 * then mirrored, rotated and shifted to match the points' (u, v).  stats
 * are the coarse mesh's.  Invariant to motion, scale and point order (up
 * to rounding). */
frond_status frond__leaf_flatten(frond_index n, const double *uvw, double *uv,
                                 frond__flattening *stats, frond_error *err);

/* ---- outline.c ------------------------------------------------------------- */

/* The outline of n points in uv as a counter-clockwise loop of point
 * indices (*loop, malloc'ed): the convex hull (alpha <= 0) or the concave
 * outline that removes boundary triangles with an edge over alpha * the
 * median spacing while the boundary stays a simple polygon.  inside[i] is 1
 * for the points inside or on it. */
frond_status frond__leaf_outline(frond_index n, const double *uvw, double alpha,
                                 frond_index *nloop, frond_index **loop, unsigned char *inside,
                                 frond_error *err);

/* Pick loop vertices about h apart along the loop (at least 3): the mesh
 * boundary, still made of scan points. */
frond_index frond__leaf_resample_loop(const double *uvw, frond_index nloop, frond_index *loop,
                                      double h);

/* How far the blade's edge lies beyond the outline (the counter-clockwise
 * loop of nloop points, g their uv grid): half the spacing of the rows of
 * points inward from it, its mean along the outline. */
double frond__leaf_margin_gap(const frond__grid *g, const double *uvw, frond_index nloop,
                              const frond_index *loop);

/* 1 when (x, y) is inside the polygon (even-odd rule). */
int frond__point_in_polygon(frond_index n, const double *poly, double x, double y);

/* ---- nodes.c --------------------------------------------------------------- */

/* Choose nodes (indices of points, *nodes malloc'ed) and a triangulation
 * (*tri, 3 per triangle, indices into nodes) inside the outline (the loop of
 * noutline points), the boundary nodes starting from the resampled loop
 * (nb points about h apart), at most cap nodes; target: the heights greedy
 * insertion aims at. */
frond_status frond__leaf_nodes(frond_leaf *L, const double *uvw, const unsigned char *inside,
                               const frond_index *outline, frond_index noutline,
                               frond_index nb, const frond_index *boundary, double h,
                               frond_index cap, const double *target, frond_index *nnodes,
                               frond_index **nodes, frond_index *ntri, frond_index **tri);

/* The tail problem: drop boundary nodes until every triangle's local
 * stencil spans a well-conditioned quadratic.  Returns how many went. */
frond_status frond__leaf_fix_tails(const double *uvw, const double *poly, frond_index npoly,
                                   int stencil_k, frond_index *nnodes, frond_index *nodes,
                                   frond_index *ntri, frond_index **tri, frond_index *dropped,
                                   frond_error *err);

/* Delaunay triangulation of the nodes' uv restricted to the polygon (triangles
 * whose centroid lies outside are dropped, then nodes in no triangle). */
frond_status frond__leaf_triangulate(const double *uvw, const double *poly, frond_index npoly,
                                     frond_index *nnodes, frond_index *nodes, frond_index *ntri,
                                     frond_index **tri, frond_error *err);

/* ---- smooth.c -------------------------------------------------------------- */

/* The value at (x0, y0) of a polynomial of degree <= 2 fitted by weighted
 * least squares to m points (idx into uvw; wt NULL for equal weights),
 * dropping to degree 1 and 0 when the points do not determine a quadratic.
 * Returns the degree used. */
int frond__local_poly(const double *uvw, const frond_index *idx, int m, const double *wt,
                      double x0, double y0, double *value);

/* Smoothed heights at the query points q (indices of points): a robust
 * (Tukey biweight) tricube-weighted local quadratic of the k nearest
 * points. */
frond_status frond__leaf_smooth(const frond__grid *g, const double *uvw, int k, frond_index m,
                                const frond_index *q, double *value, frond_error *err);

/* Leave-one-out residuals of the unweighted local quadratic on the k
 * nearest other points, at every point: the scan's noise. */
frond_status frond__leaf_loo_residuals(const frond__grid *g, frond_index n, const double *uvw,
                                       int k, double *res, frond_error *err);

/* ---- distance.c ------------------------------------------------------------- */

/* The run's surface S at m parameter pairs st: points p (3m, plane frame,
 * NaN outside the mesh) and, when not NULL, the partials ds = S_s and
 * dt = S_t (3m each).  A height field is S = (s, t, w(s, t)).  Status of
 * the evaluations (FROND_ERR_NOMEM too); sets no message. */
frond_status frond__leaf_surface_eval(const frond_leaf *L, frond_index m, const double *st,
                                      double *p, double *ds, double *dt);

/* The same for the surface of three coordinate interpolators on one mesh
 * (part[0], part[1] NULL: s and t themselves). */
frond_status frond__surface_parts_eval(const frond_interp *const part[3], frond_index m,
                                       const double *st, double *p, double *ds, double *dt);

/* |S_s x S_t| from the partials, and the unit normal (may be NULL). */
double frond__leaf_area_element(const double *ds, const double *dt, double *normal);

/* Each of n points' (uvw, plane frame) signed distance to the run's
 * surface along the normal S_s x S_t at its nearest surface point (NaN
 * where none is found on the surface), searched from the parameters start
 * (2n); nearest (3n, may be NULL) receives those surface points. */
frond_status frond__leaf_nearest(const frond_leaf *L, frond_index n, const double *uvw,
                                 const double *start, double *dist, double *nearest,
                                 frond_error *err);

/* ---- margin.c --------------------------------------------------------------- */

/* The vertices of mesh m (counter-clockwise triangles) into xy (2 nn), the
 * boundary ones moved out by gap along the outline's outward normal (less
 * where a triangle would lose over 70% of its area); the number moved, -1
 * out of memory (xy then unset). */
frond_index frond__leaf_extend_margin(const frond_mesh *m, double gap, double *xy);

/* ---- display.c -------------------------------------------------------------- */

/* The run's surface refined for display (frond_leaf_display()), with each
 * vertex's parameters (st_out, 2 nv, may be NULL). */
frond_status frond__leaf_surface_display(const frond_leaf *L, int refine, frond_index *nv_out,
                                         double **uvw_out, double **normals_out, double **st_out,
                                         frond_index *nt_out, frond_index **tri_out,
                                         frond_error *err);

/* ---- score.c --------------------------------------------------------------- */

/* Evaluate the fit at every point, set roles, errors, nearest points and
 * the report's error figures, areas and noise floors: loo_residuals give
 * noise_rms, normal_residuals (frond__leaf_normal_residuals) noise_normal. */
frond_status frond__leaf_score(frond_leaf *L, const double *loo_residuals,
                               const double *normal_residuals);

/* The run's surface area over mesh m (its triangles in (s, t), within the
 * fitted mesh) and m's own area in (s, t). */
frond_status frond__leaf_area(const frond_leaf *L, const frond_mesh *m, double *area,
                              double *domain_area, frond_error *err);

#endif
