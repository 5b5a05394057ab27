/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The leaf pipeline: from a raw scan to a measured C1 leaf surface.
 *
 * The seed's Steps 1-5 plus what a plant-phenotyping user needs around them:
 *   1. clean       the fold test on the whole scan first; gross outliers out
 *                  by local tests in space (isolated pieces, points off their
 *                  neighbours' surface); optionally the petiole trimmed (a
 *                  stalk found by a morphological opening of the outline);
 *                  each removal capped
 *   2. frame       the least-squares plane (SVD) and the rigid rotation that
 *                  makes it the uv-plane; a leaf that folds over it or turns
 *                  steep is flattened (as-rigid-as-possible) to parameters
 *                  (s, t) and fitted as a parametric surface, u, v and w each
 *                  a function of (s, t); else (s, t) = (u, v)
 *   3. outline     given boundary points, the convex hull or a concave outline
 *                  (alpha-shape style), snapped to scan points
 *   4. nodes       a Gmsh quality mesh of the outline at a target edge length
 *                  with the interior nodes snapped to scan points (the seed's
 *                  EasyMesh route), or greedy error-driven insertion; then
 *                  the tail problem removed: no triangle whose stencil lacks data
 *   5. values      raw (the nearest scan point's height, the seed) or smooth
 *                  (a local weighted quadratic fit of neighbouring points)
 *   6. fit         any triangulated frond_interp scheme (default ct-rbf-local)
 *   7. score       the seed's Table 1 figures on the scan points not used as
 *                  nodes inside the mesh; surface and projected area; the
 *                  scan's noise floor (leave-one-out local quadratic, k = 30)
 *
 * Everything but the frame is computed in the plane frame (u, v, w), the
 * outline and mesh over (s, t); results do not depend on the scanner's
 * position, orientation or units (lengths scale, scaled errors do not
 * change). */
/**
 * @file frond/leaf.h
 * @brief The leaf pipeline: from a raw scan to a measured C1 leaf surface
 *        (what `frond leaf` runs).
 *
 * The seed's Steps 1-5 plus what a plant-phenotyping user needs around them:
 * 1. clean: the fold test on the whole scan first; gross outliers out by
 *    local tests in space (isolated pieces, points off their neighbours'
 *    surface); optionally the petiole trimmed (a stalk found by a
 *    morphological opening of the outline); each removal capped;
 * 2. frame: the least-squares plane (SVD) and the rigid rotation that makes
 *    it the uv-plane; a leaf that folds over it or turns steep (option
 *    surface auto) is flattened by an as-rigid-as-possible map to parameters
 *    (s, t) and fitted as a parametric surface, u, v and w each a C1
 *    function of (s, t) on one mesh; else (s, t) = (u, v) and w(u, v) is a
 *    height field;
 * 3. outline: given boundary points, the convex hull or a concave outline
 *    (alpha-shape style), snapped to scan points;
 * 4. nodes: a Gmsh quality mesh of the outline at a target edge length with
 *    the interior nodes snapped to scan points (the seed's EasyMesh route),
 *    or greedy error-driven insertion; then the tail problem removed: no
 *    triangle whose stencil lacks data;
 * 5. values: raw (the nearest scan point's height, the seed) or smooth (a
 *    local weighted quadratic fit of neighbouring points);
 * 6. fit: any triangulated frond_interp scheme that makes its own gradients
 *    (default ct-rbf-local);
 * 7. score: the seed's Table 1 figures on the scan points not used as nodes
 *    inside the mesh; surface and projected area; the scan's noise floor
 *    (leave-one-out local quadratic, k = 30).
 *
 * Everything but the frame is computed in the plane frame (u, v, w), the
 * outline and mesh over (s, t); results do not depend on the scanner's position, orientation or units
 * (lengths scale, scaled errors do not change).  A #frond_leaf is used by
 * one thread at a time; its result arrays stay valid until the next run or
 * frond_leaf_destroy().
 */
#ifndef FROND_LEAF_H
#define FROND_LEAF_H

#include "core.h"
#include "interp.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief An opaque leaf pipeline with its options and its last result. */
typedef struct frond_leaf frond_leaf;

/**
 * @brief A progress report of frond_leaf_run(), called from the thread that
 *        runs the pipeline.
 * @param ctx the pointer given to frond_leaf_set_progress()
 * @param step a pipeline step's name ("clean", "frame", ...)
 * @param done 0 when the step starts, 1 when it ends
 * @param seconds the time the step took so far
 */
typedef void (*frond_leaf_progress_fn)(void *ctx, const char *step, int done, double seconds);

/**
 * @brief Create a pipeline with the default options.
 * @param out receives the pipeline
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID (@p out NULL); #FROND_ERR_NOMEM
 */
frond_status frond_leaf_create(frond_leaf **out, frond_error *err);
/**
 * @brief Free a pipeline and its result and set `*L` to NULL.
 * @param L the pipeline's handle; NULL or a NULL handle does nothing
 */
void frond_leaf_destroy(frond_leaf **L);

/**
 * @brief Set one option from strings (the layer shared with the CLI).
 *
 * Keys, with their defaults in brackets:
 * - `outliers`: gross-outlier threshold in robust sigmas (> 0), or "off"
 *   [8]: a point goes when it is that far off the surface its 30 nearest
 *   neighbours in space describe (the leave-one-out quadratic over their
 *   principal plane, in robust sigmas of all such residuals), or when it
 *   belongs to a piece of fewer than min(50, 1% of the points) points
 *   that no point links to the rest within that many median spacings;
 * - `outliers.max`: largest share of the scan the outlier test may remove,
 *   in [0, 1] [0.02]: past it the run stops with the share;
 * - `petiole`: trim the petiole, 0|1 [1]: a part of the outline that an
 *   opening cuts off, that reaches far from the blade and that keeps its
 *   width along its length (a tapering tip is no petiole), the farthest
 *   reaching of such parts;
 * - `petiole.max`: largest share of the scan the trim may cut, in [0, 1]
 *   [0.15]: past it the run stops with the share (the sugar beets' long
 *   petioles hold up to a tenth of their scans' points);
 * - `boundary`: concave | convex | given [concave];
 * - `alpha`: the concave outline's longest kept edge, in median spacings,
 *   >= 1 [4];
 * - `nodes`: gmsh | greedy | auto (gmsh when its helper is there) [auto];
 * - `edge`: target edge length in plane units, >= 0; 0: from node_fraction
 *   [0];
 * - `node_fraction`: share of the scan's points that become nodes, in
 *   (0, 1] [0.09], unless max_fraction says otherwise;
 * - `max_fraction`: hard cap on the share of points used as nodes, in
 *   (0, 1] [0.10];
 * - `tolerance`: greedy: stop when every error is below this, plane units
 *   [0];
 * - `guide`: none | u | v: the seed's guide line through the centroid
 *   [none];
 * - `values`: smooth | raw [smooth];
 * - `smooth.k`: neighbours of a smoothed node value, an integer from 6 [60];
 * - `scheme`: a triangulated scheme that makes its own gradients
 *   (ct-rbf-local, ct-rbf-global, ct-nielson, ct-lsq, linear)
 *   [ct-rbf-local];
 * - `surface`: auto | height | parametric [auto]: a height field w(u, v),
 *   or a parametric surface over the flattened leaf; auto takes the
 *   parametric one when more than fold.max of the points fold or more than
 *   steep.max lie steeper than 60 degrees over the plane, unless (not
 *   folding) its flattening changes areas by over 8% (median);
 * - `fold.max`: largest share of folded points a height field takes, in
 *   [0, 1] [0.05]: past it auto fits a parametric surface and height
 *   refuses the scan;
 * - `steep.max`: largest share of points steeper than 60 degrees that auto
 *   leaves to a height field, in [0, 1] [0.05];
 * - `noise.k`: neighbours of the noise-floor fit, an integer from 6 [30];
 * - `threads`: OpenMP threads of a run, set on the calling thread for its
 *   duration, 0..1024; 0: the caller's setting [0];
 * - `fit.KEY`: passed to frond_interp_set_option() for the fit (e.g.
 *   fit.local.neighbors), checked now against the scheme.
 *
 * @param L the pipeline
 * @param key the option's name
 * @param value its value
 * @return #FROND_OK; #FROND_ERR_UNKNOWN_NAME (an unknown key or scheme);
 *         #FROND_ERR_INVALID (a bad value, a scheme the pipeline cannot
 *         use, a fit option the scheme refuses); #FROND_ERR_UNSUPPORTED
 *         (nodes gmsh without Gmsh or its helper); #FROND_ERR_NOMEM; the
 *         message is in frond_leaf_last_message()
 */
frond_status frond_leaf_set_option(frond_leaf *L, const char *key, const char *value);

/**
 * @brief Given boundary points; sets the option boundary to given.
 * @param L the pipeline
 * @param n the number of points, at least 3, in order along the margin
 * @param dim 3 (x y z in scanner coordinates) or 2 (u v in the plane frame)
 * @param pts n * dim finite numbers (copied)
 * @return #FROND_OK; #FROND_ERR_INVALID; #FROND_ERR_NOMEM
 */
frond_status frond_leaf_set_boundary(frond_leaf *L, frond_index n, int dim, const double *pts);
/**
 * @brief The guide line as a polyline in the plane frame (overrides the
 *        guide option).
 * @param L the pipeline
 * @param n the number of vertices, at least 2
 * @param uv 2n coordinates (copied)
 * @return #FROND_OK; #FROND_ERR_INVALID; #FROND_ERR_NOMEM
 */
frond_status frond_leaf_set_guide(frond_leaf *L, frond_index n, const double *uv);
/**
 * @brief Report the steps of each run.
 * @param L the pipeline
 * @param fn the callback; NULL stops the reports
 * @param ctx passed to @p fn
 * @return #FROND_OK; #FROND_ERR_INVALID (@p L NULL)
 */
frond_status frond_leaf_set_progress(frond_leaf *L, frond_leaf_progress_fn fn, void *ctx);

/**
 * @brief Run the pipeline on a scan.
 *
 * Exact repeats of a scan point are dropped first (counted in
 * frond_leaf_report::duplicates_removed).  A failed run leaves no result.
 *
 * @param L the pipeline
 * @param n the number of scan points
 * @param xyz 3n numbers, scanner coordinates (copied)
 * @return #FROND_OK or the fit's warning (the result is usable);
 *         #FROND_ERR_TOO_FEW (no points, under 50 points after cleaning,
 *         too few inside the outline for a mesh); #FROND_ERR_INVALID
 *         (non-finite points, all points coinciding, a curled scan under
 *         option surface height: "the leaf folds over its least-squares
 *         plane: 21.5% of its points lie over or under another part of it
 *         ...", a flattening that fails, an outlier test or petiole
 *         trim past its cap: "the outlier test would remove 5.0% of the
 *         scan's points (200 of 4000), more than the 2% allowed (option
 *         outliers.max ...)", a given boundary that snaps to fewer than 3
 *         points or was not set); #FROND_ERR_RANGE (a mean
 *         spacing outside 1e-160..1e152); #FROND_ERR_NOMEM; any error of the
 *         meshing and of the fit.  The message is in
 *         frond_leaf_last_message().
 */
frond_status frond_leaf_run(frond_leaf *L, frond_index n, const double *xyz);

/**
 * @brief The message of the last failed call, or of the last run's warning.
 * @param L the pipeline
 * @return a string owned by @p L, "" if none (and for NULL)
 */
const char *frond_leaf_last_message(const frond_leaf *L);

/**
 * @brief The seed's Table 1 figures and the leaf's measurements.
 *
 * The tested points are the kept scan points inside the mesh that are not
 * nodes; the errors are fitted minus scanned heights at them (for a
 * parametric fit, the surface minus the point along the normal at its
 * nearest surface point).
 */
typedef struct frond_leaf_report {
  double scaled_rms;             /**< RMS error over the tested points / height_range */
  double scaled_max;             /**< largest absolute error over them / height_range */
  double rms;                    /**< RMS error, plane units */
  double max_error;              /**< largest absolute error, plane units */
  double height_range;           /**< max - min of the tested points' heights w */
  frond_index boundary_points;   /**< nodes on the mesh's boundary */
  frond_index points_tested;     /**< tested points */
  frond_index triangulation_points; /**< nodes of the mesh (boundary ones included) */
  frond_index outside_points;    /**< kept points outside the mesh (not tested) */
  frond_index triangles;         /**< triangles of the mesh */
  frond_index points;            /**< scan points given to frond_leaf_run() */
  frond_index outliers_removed;  /**< gross outliers removed (isolated_removed included) */
  frond_index petiole_removed;   /**< points removed with the petiole */
  frond_index duplicates_removed; /**< exact repeats of a scan point, dropped before cleaning */
  double surface_area;           /**< area of the fitted surface over the outline (the mesh
                                      of the nodes' own places), plane units squared: short of
                                      the blade's, see surface_area_margin */
  double projected_area;         /**< area of that mesh in the plane, in (s, t) for a
                                      parametric fit (the domain's), plane units squared */
  double noise_floor;            /**< noise_rms / height_range: the scaled RMS a fit that
                                      follows the surface but not the noise would reach */
  double noise_rms;              /**< RMS over the tested points of the leave-one-out
                                      residuals of local quadratics (noise.k neighbours),
                                      plane units */
  double fold_fraction;          /**< share of points over or under another part of the leaf */
  double edge;                   /**< the target edge length used, plane units */
  double c;                      /**< the fit's shape parameter (frond_interp_c(); NaN if none) */
  double origin[3];              /**< the plane frame's origin, scanner coordinates */
  double rotation[9];            /**< uvw = rotation (xyz - origin), row-major */
  const char *scheme;            /**< the fit's scheme name (static) */
  int raw_values;                /**< 1: raw node heights, 0: smoothed */
  double truth_rms;              /**< frond_leaf_truth_rms()'s RMS, else NaN */
  double truth_sigma;            /**< the sigma given to frond_leaf_truth_rms(), else NaN */
  frond_index isolated_removed;  /**< outliers with no close neighbours in space */
  double margin_gap;             /**< how far the blade's edge lies beyond the outline, which
                                      runs through the outermost points: half the spacing of
                                      the rows of points inward from it, plane units */
  double surface_area_margin;    /**< surface_area with the band between the outline and
                                      the edge: the area over the mesh whose boundary moved
                                      out by margin_gap (smooth values), or the band's area
                                      (outline area + perimeter x gap + pi gap^2, less the
                                      mesh's) at the mean slope added (raw values): the
                                      unbiased area, plane units squared */
  double projected_area_margin;  /**< projected_area with that band */
  double distance_rms;           /**< RMS over the tested points of their distance to the
                                      surface (along its normal at their nearest surface
                                      point), plane units */
  double distance_robust;        /**< 1.4826 x the median of those distances' magnitudes:
                                      their RMS for normal noise, unmoved by stray points */
  double noise_normal;           /**< the same robust figure of the leave-one-out residuals of
                                      local quadratics in space (noise.k neighbours, along
                                      their own normal) at the tested points: the noise floor
                                      of the distances */
  double far_share;              /**< share of the tested points farther than 5 noise_normal
                                      from the surface */
  int parametric;                /**< 1: a parametric fit, u, v and w each a function of the
                                      flattened parameters (s, t); 0: a height field w(u, v),
                                      where (s, t) = (u, v) */
  double area_distortion;        /**< parametric: the flattening's median |log(area in (s, t)
                                      / area in space)| over its triangles (0: area kept);
                                      0 for a height field's (s, t) = (u, v), but for one
                                      whose flattening was refused (flattening_refused) */
  double area_distortion_p95;    /**< its 95th percentile */
  double angle_distortion;       /**< parametric: the flattening's median ratio of singular
                                      values less 1 (0: angles kept); 0 for a height field */
  double angle_distortion_p95;   /**< its 95th percentile */
  double steep_fraction;         /**< share of the points (outliers aside) whose local normal
                                      lies over 60 degrees from the plane's: where a height
                                      field would be steep */
  double truth_distance;         /**< frond_leaf_truth_rms(): the RMS distance of the true
                                      points to the surface (both kinds of fit), else NaN */
  int flattening_refused;        /**< 1: surface auto found the leaf steep (steep_fraction over
                                      option steep.max) but its flattening distorted areas
                                      by more than 0.08 (median), and fitted a height field */
} frond_leaf_report;

/**
 * @brief The report of the last successful run.
 * @param L the pipeline
 * @return the report, owned by @p L; NULL before a successful run
 */
const frond_leaf_report *frond_leaf_report_of(const frond_leaf *L);

/** @brief The role of a kept scan point (frond_leaf_points_role()). */
enum {
  FROND_LEAF_TESTED = 0, /**< inside the mesh and not a node: scored */
  FROND_LEAF_NODE = 1,   /**< a triangulation node */
  FROND_LEAF_OUTSIDE = 2 /**< outside the mesh: fitted height NaN */
};
/**
 * @brief The number of points kept after cleaning: the length of the point
 *        arrays below.
 * @param L the pipeline
 * @return the count; 0 before a successful run
 */
frond_index frond_leaf_npoints(const frond_leaf *L);
/**
 * @brief The kept points in the plane frame.
 * @param L the pipeline
 * @return 3 * frond_leaf_npoints() numbers (u v w), owned by @p L; NULL
 *         before a run
 */
const double *frond_leaf_points_uvw(const frond_leaf *L);
/**
 * @brief The fitted height at each kept point's (u, v); for a parametric
 *        fit, the w of its nearest surface point.
 * @param L the pipeline
 * @return frond_leaf_npoints() numbers, NaN outside the mesh, owned by
 *         @p L; NULL before a run
 */
const double *frond_leaf_points_fit(const frond_leaf *L);
/**
 * @brief Each kept point's parameters (s, t): where it lies on the
 *        flattened leaf for a parametric fit, its (u, v) for a height
 *        field.
 * @param L the pipeline
 * @return 2 * frond_leaf_npoints() numbers, owned by @p L; NULL before a
 *         run
 */
const double *frond_leaf_points_param(const frond_leaf *L);
/**
 * @brief Each kept point's nearest point on the fitted surface (plane
 *        frame), found by Gauss-Newton from the point's parameters.
 * @param L the pipeline
 * @return 3 * frond_leaf_npoints() numbers, NaN where none was found on the
 *         surface, owned by @p L; NULL before a run
 */
const double *frond_leaf_points_nearest(const frond_leaf *L);
/**
 * @brief Each kept point's signed distance to the fitted surface along the
 *        normal at its nearest surface point (+ on the side the normal
 *        points to: +w for a height field).
 * @param L the pipeline
 * @return frond_leaf_npoints() numbers, NaN where the nearest point was not
 *         found, owned by @p L; NULL before a run
 */
const double *frond_leaf_points_distance(const frond_leaf *L);
/**
 * @brief The role of each kept point.
 * @param L the pipeline
 * @return frond_leaf_npoints() roles (#FROND_LEAF_TESTED, #FROND_LEAF_NODE,
 *         #FROND_LEAF_OUTSIDE), owned by @p L; NULL before a run
 */
const unsigned char *frond_leaf_points_role(const frond_leaf *L);
/**
 * @brief For each kept point, its index in the scan given to
 *        frond_leaf_run().
 * @param L the pipeline
 * @return frond_leaf_npoints() indices, owned by @p L; NULL before a run
 */
const frond_index *frond_leaf_points_source(const frond_leaf *L);

/**
 * @brief Score the last run against a known true surface (synthetic scans).
 *
 * The RMS over the tested points of the fitted height minus the true height
 * at the true point's plane position; for a parametric fit, of the true
 * points' distances to the surface (to their nearest surface points,
 * searched from their scan points' parameters).  Both it and @p sigma go
 * into the report and report.json.
 *
 * @param L the pipeline, after a successful run
 * @param n the number of scan points given to frond_leaf_run()
 * @param truth for each of those points (same order), the noiseless point
 *        it measures in scanner coordinates, NaN for points with none (the
 *        outliers)
 * @param sigma the scan's noise level (NaN if unknown)
 * @param rms receives the RMS, plane units
 * @param count receives the number of points used (may be NULL)
 * @return #FROND_OK; #FROND_ERR_STATE (no result); #FROND_ERR_INVALID (NULL
 *         arguments, n differs from the run's, a truth that is not this
 *         scan's: no finite point, or points a median of more than 5% of
 *         the scan's extent from their scan points); #FROND_ERR_NOMEM
 */
frond_status frond_leaf_truth_rms(frond_leaf *L, frond_index n, const double *truth, double sigma,
                                  double *rms, frond_index *count);

/**
 * @brief The number of removed points (repeats, outliers, petiole).
 * @param L the pipeline
 * @return the count; 0 before a run
 */
frond_index frond_leaf_nremoved(const frond_leaf *L);
/**
 * @brief The removed points.
 * @param L the pipeline
 * @return 3 * frond_leaf_nremoved() numbers, scanner coordinates, owned by
 *         @p L; NULL before a run
 */
const double *frond_leaf_removed_xyz(const frond_leaf *L);

/**
 * @brief The triangulation: its vertices are the nodes' parameters (s, t),
 *        their (u, v) for a height field.
 * @param L the pipeline
 * @return the mesh, owned by @p L; NULL before a run
 */
const frond_mesh *frond_leaf_mesh(const frond_leaf *L);
/**
 * @brief For each mesh vertex, the kept point its node was chosen at
 *        (an index into the point arrays): the vertex is that point's
 *        (s, t), but for boundary vertices of a run with smooth values,
 *        which lie up to frond_leaf_report::margin_gap beyond it, out at
 *        the blade's edge.
 * @param L the pipeline
 * @return frond_mesh_npoints(frond_leaf_mesh()) indices, owned by @p L;
 *         NULL before a run
 */
const frond_index *frond_leaf_node_sources(const frond_leaf *L);
/**
 * @brief The node values of w, one per mesh vertex.
 * @param L the pipeline
 * @return the values, owned by @p L; NULL before a run
 */
const double *frond_leaf_node_values(const frond_leaf *L);
/**
 * @brief The outline polygon in the parameters (s, t) (the plane frame's
 *        (u, v) for a height field; counter-clockwise, not closed).
 * @param L the pipeline
 * @param uv receives 2 * (the count) coordinates, owned by @p L, NULL before
 *        a run (may be NULL)
 * @return the number of vertices; 0 before a run
 */
frond_index frond_leaf_outline(const frond_leaf *L, const double **uv);
/**
 * @brief The fitted w(s, t) (a triangulated frond_interp over the mesh), for
 *        evaluation; a height field's whole surface.
 * @param L the pipeline
 * @return the interpolator, owned by @p L; NULL before a run
 */
const frond_interp *frond_leaf_surface(const frond_leaf *L);

/**
 * @brief One coordinate of the fitted surface as a function of the
 *        parameters (s, t).
 * @param L the pipeline
 * @param k 0, 1, 2: u(s, t), v(s, t), w(s, t)
 * @return the interpolator over the mesh, owned by @p L; for a height field
 *         NULL for k = 0 and 1 (u = s, v = t) and frond_leaf_surface() for
 *         k = 2; NULL before a run or for another k
 */
const frond_interp *frond_leaf_surface_part(const frond_leaf *L, int k);
/**
 * @brief Evaluate the fitted surface at parameters (s, t).
 * @param L the pipeline, after a successful run
 * @param m the number of parameter pairs
 * @param st 2m numbers
 * @param uvw receives 3m numbers, the surface points in the plane frame,
 *        NaN outside the mesh
 * @param normal receives 3m numbers, unit normals (S_s x S_t normalised;
 *        +w for a height field), NaN outside (may be NULL)
 * @return #FROND_OK; #FROND_ERR_STATE (no result); #FROND_ERR_INVALID
 *         (NULL arguments); #FROND_ERR_NOMEM
 */
frond_status frond_leaf_evaluate(const frond_leaf *L, frond_index m, const double *st, double *uvw,
                                 double *normal);
/**
 * @brief The node values of every coordinate: the surface's points at the
 *        mesh vertices.
 * @param L the pipeline
 * @return 3 * frond_mesh_npoints(frond_leaf_mesh()) numbers (u v w, plane
 *         frame), owned by @p L; NULL before a run
 */
const double *frond_leaf_node_points(const frond_leaf *L);

/**
 * @brief Scanner to plane coordinates: uvw = rotation (xyz - origin).
 * @param r a run's report (its frame)
 * @param n the number of points
 * @param xyz 3n numbers
 * @param uvw receives 3n numbers (may equal @p xyz)
 */
void frond_leaf_to_plane(const frond_leaf_report *r, frond_index n, const double *xyz, double *uvw);
/**
 * @brief Plane to scanner coordinates, the inverse of frond_leaf_to_plane().
 * @param r a run's report (its frame)
 * @param n the number of points
 * @param uvw 3n numbers
 * @param xyz receives 3n numbers (may equal @p uvw)
 */
void frond_leaf_to_scanner(const frond_leaf_report *r, frond_index n, const double *uvw, double *xyz);

/**
 * @brief The fitted surface refined for display.
 *
 * Every triangle split into refine^2, vertices shared along edges, with
 * heights and unit normals.
 *
 * @param L the pipeline
 * @param refine 1..64
 * @param nv receives the number of vertices
 * @param uvw receives 3 * *nv numbers (plane frame), the caller's to
 *        frond_free()
 * @param normals receives 3 * *nv unit normals, the caller's to
 *        frond_free() (may be NULL: not computed)
 * @param nt receives the number of triangles
 * @param tri receives 3 * *nt vertex indices, the caller's to frond_free()
 * @return #FROND_OK; #FROND_ERR_STATE (no result); #FROND_ERR_INVALID (NULL
 *         arguments, refine out of range); #FROND_ERR_NOMEM
 */
frond_status frond_leaf_display(const frond_leaf *L, int refine, frond_index *nv, double **uvw,
                                double **normals, frond_index *nt, frond_index **tri);

/**
 * @brief frond_leaf_display() for any fitted triangulated frond_interp
 *        (frond_interp_mesh() not NULL): what the droplet tool uses.
 * @param it the fitted interpolator
 * @param refine 1..64
 * @param nv receives the number of vertices (must not be NULL)
 * @param uvw receives 3 * *nv numbers, the caller's to frond_free() (must
 *        not be NULL)
 * @param normals receives 3 * *nv unit normals, the caller's to
 *        frond_free() (may be NULL: not computed)
 * @param nt receives the number of triangles (must not be NULL)
 * @param tri receives 3 * *nt vertex indices, the caller's to frond_free()
 *        (must not be NULL)
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_STATE (no fitted triangulated surface);
 *         #FROND_ERR_INVALID (refine out of range); #FROND_ERR_NOMEM
 */
frond_status frond_surface_display(const frond_interp *it, int refine, frond_index *nv,
                                   double **uvw, double **normals, frond_index *nt,
                                   frond_index **tri, frond_error *err);

/**
 * @brief frond_surface_display() for a parametric surface: three fitted
 *        coordinate interpolators on one mesh over (s, t)
 *        (frond_leaf_surface_part()).
 * @param part x(s, t), y(s, t), z(s, t); part[0] and part[1] NULL for a
 *        height field (x = s, y = t)
 * @param refine 1..64
 * @param nv receives the number of vertices (must not be NULL)
 * @param uvw receives 3 * *nv numbers, the caller's to frond_free()
 * @param normals receives 3 * *nv unit normals (X_s x X_t normalised), the
 *        caller's to frond_free() (may be NULL: not computed)
 * @param st receives 2 * *nv numbers, each vertex's (s, t), the caller's to
 *        frond_free() (may be NULL: not kept)
 * @param nt receives the number of triangles (must not be NULL)
 * @param tri receives 3 * *nt vertex indices, the caller's to frond_free()
 * @param err receives the message on failure (may be NULL)
 * @return as frond_surface_display()
 */
frond_status frond_surface_display_parts(const frond_interp *const part[3], int refine,
                                         frond_index *nv, double **uvw, double **normals,
                                         double **st, frond_index *nt, frond_index **tri,
                                         frond_error *err);

/**
 * @brief Write the last run's files into a directory.
 *
 * report.json, points.txt, nodes.txt, triangles.txt, outline.txt,
 * surface.ply, surface.vtu and (when pictures are built in) leaf.png
 * (frond_leaf_output_files()).  The files appear together or not at all:
 * they are written into a staging directory inside @p dir and renamed into
 * place, under an exclusive lock on dir/.frond-leaf.lock; a run that finds
 * the lock held fails rather than wait.  An earlier run's droplets.txt
 * (from its surface) is removed.  outline.txt is always in the plane frame
 * (in (s, t), the flattened leaf, for a parametric fit).
 *
 * @param L the pipeline, after a successful run
 * @param dir an existing directory
 * @param scanner 1: coordinates in the scanner frame; 0: the plane frame
 * @return #FROND_OK; #FROND_ERR_STATE (no result); #FROND_ERR_IO (the
 *         message names the file, or the lock held); #FROND_ERR_INVALID
 *         (NULL arguments); #FROND_ERR_NOMEM
 */
frond_status frond_leaf_write(frond_leaf *L, const char *dir, int scanner);

/**
 * @brief The names frond_leaf_write() writes, so that a caller can check
 *        that none of them is one of its inputs.
 * @return a static NULL-terminated array of file names
 */
const char *const *frond_leaf_output_files(void);

#ifdef __cplusplus
}
#endif
#endif
