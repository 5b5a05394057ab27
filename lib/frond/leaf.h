/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The leaf pipeline: from a raw scan to a measured C1 leaf surface.
 *
 * The seed's Steps 1-5 plus what a plant-phenotyping user needs around them:
 *   1. clean       gross outliers out by a statistical test on the distance
 *                  to the k nearest neighbours; optionally the petiole trimmed
 *                  (a morphological opening of the projected outline)
 *   2. frame       the least-squares plane (SVD) and the rigid rotation that
 *                  makes it the uv-plane; the leaf must be single-valued over
 *                  it (a fold test refuses curled scans and says how much folds)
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
 * Everything but the frame is computed in the plane frame (u, v, w); results
 * do not depend on the scanner's position, orientation or units (lengths
 * scale, scaled errors do not change). */
#ifndef FROND_LEAF_H
#define FROND_LEAF_H

#include "core.h"
#include "interp.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct frond_leaf frond_leaf;

/* A progress report: step names a pipeline step ("clean", "frame", ...),
 * done is 0 when it starts and 1 when it ends, seconds the time it took so
 * far.  Called from the thread that runs the pipeline. */
typedef void (*frond_leaf_progress_fn)(void *ctx, const char *step, int done, double seconds);

frond_status frond_leaf_create(frond_leaf **out, frond_error *err);
void frond_leaf_destroy(frond_leaf **L);

/* Options (string layer shared with the CLI; defaults in brackets):
 *   outliers        gross-outlier threshold in robust sigmas, or "off" [8]: a point goes
 *                   when its height is that far off the leave-one-out local quadratic
 *                   of its 30 neighbours, or its mean distance to its 8 nearest
 *                   neighbours 3 times that far beyond their median
 *   petiole         trim the petiole: 0|1 [1]
 *   boundary        concave | convex | given [concave]
 *   alpha           concave outline: longest kept edge, in median spacings [4]
 *   nodes           gmsh | greedy | auto (gmsh when built in) [auto]
 *   edge            target edge length in plane units, 0: from node_fraction [0]
 *   node_fraction   share of the scan's points that become nodes [0.09]
 *                   unless max_fraction says otherwise
 *   max_fraction    hard cap on the share of points used as nodes [0.10]
 *   tolerance       greedy: stop when every error is below this, plane units [0]
 *   guide           none | u | v: the seed's guide line through the centroid [none]
 *   values          smooth | raw [smooth]
 *   smooth.k        neighbours of a smoothed node value [60]
 *   scheme          any triangulated scheme name [ct-rbf-local]
 *   fold.max        largest share of folded points accepted [0.05]
 *   noise.k         neighbours of the noise-floor fit [30]
 *   threads         OpenMP threads of a run, set on the calling thread for
 *                   its duration; 0: the caller's setting [0]
 *   fit.KEY         passed to frond_interp_set_option (e.g. fit.local.neighbors) */
frond_status frond_leaf_set_option(frond_leaf *L, const char *key, const char *value);

/* Given boundary points (boundary = given): n points, 3 numbers each in
 * scanner coordinates (dim 3) or 2 in the plane frame (dim 2).  Copied. */
frond_status frond_leaf_set_boundary(frond_leaf *L, frond_index n, int dim, const double *pts);
/* The guide line as a polyline in the plane frame (overrides the guide option). */
frond_status frond_leaf_set_guide(frond_leaf *L, frond_index n, const double *uv);
frond_status frond_leaf_set_progress(frond_leaf *L, frond_leaf_progress_fn fn, void *ctx);

/* Run the pipeline on n scan points (3n numbers, scanner coordinates;
 * copied).  Errors: FROND_ERR_TOO_FEW (under 50 points after cleaning),
 * FROND_ERR_INVALID (non-finite points, a curled scan: "the leaf folds over
 * its plane: 14% of its points lie over another part of it"), and any
 * error of the fit.  Warnings pass through from the fit. */
frond_status frond_leaf_run(frond_leaf *L, frond_index n, const double *xyz);

const char *frond_leaf_last_message(const frond_leaf *L);

/* The seed's Table 1 figures and the leaf's measurements. */
typedef struct frond_leaf_report {
  double scaled_rms, scaled_max; /* over the tested points, / range of their heights */
  double rms, max_error;         /* the same in plane units */
  double height_range;           /* max - min of the tested heights */
  frond_index boundary_points, points_tested, triangulation_points, outside_points, triangles;
  frond_index points, outliers_removed, petiole_removed; /* input, removed */
  frond_index duplicates_removed; /* exact repeats of a scan point, dropped before cleaning */
  double surface_area, projected_area;     /* plane units squared */
  double noise_floor, noise_rms;           /* scaled and in plane units */
  double fold_fraction;                    /* share of points over another part */
  double edge;                             /* the target edge length used */
  double c;                                /* the fit's shape parameter (NaN if none) */
  double origin[3], rotation[9];           /* uvw = rotation (xyz - origin), row-major */
  const char *scheme;                      /* the fit's scheme name */
  int raw_values;                          /* 1: raw node heights, 0: smoothed */
  double truth_rms, truth_sigma;           /* frond_leaf_truth_rms's figures, else NaN */
} frond_leaf_report;

/* The report of the last successful run (NULL before one). */
const frond_leaf_report *frond_leaf_report_of(const frond_leaf *L);

/* Point arrays of the last run, over the points kept after cleaning
 * (frond_leaf_npoints of them): uvw in the plane frame (3 each), the fitted
 * height (NaN outside the mesh), and a role: FROND_LEAF_TESTED,
 * FROND_LEAF_NODE or FROND_LEAF_OUTSIDE. */
enum { FROND_LEAF_TESTED = 0, FROND_LEAF_NODE = 1, FROND_LEAF_OUTSIDE = 2 };
frond_index frond_leaf_npoints(const frond_leaf *L);
const double *frond_leaf_points_uvw(const frond_leaf *L);
const double *frond_leaf_points_fit(const frond_leaf *L);
const unsigned char *frond_leaf_points_role(const frond_leaf *L);
/* For each kept point, its index in the scan given to frond_leaf_run. */
const frond_index *frond_leaf_points_source(const frond_leaf *L);

/* Against a known true surface (synthetic scans): truth holds, for each of
 * the n scan points given to frond_leaf_run (same order), the noiseless
 * point it measures in scanner coordinates, NaN for points with none (the
 * outliers).  *rms gets the RMS over the tested points of the fitted height
 * minus the true height at the true point's plane position; *count the
 * points used.  Both, and sigma (the scan's noise level, NaN if unknown),
 * go into the report and report.json.  Errors: FROND_ERR_STATE (no result),
 * FROND_ERR_INVALID (n differs from the run's). */
frond_status frond_leaf_truth_rms(frond_leaf *L, frond_index n, const double *truth, double sigma,
                                  double *rms, frond_index *count);

/* The removed points (outliers, petiole), scanner coordinates, 3 each. */
frond_index frond_leaf_nremoved(const frond_leaf *L);
const double *frond_leaf_removed_xyz(const frond_leaf *L);

/* Nodes (uv and the node values), the triangulation, the outline polygon. */
const frond_mesh *frond_leaf_mesh(const frond_leaf *L);
const double *frond_leaf_node_values(const frond_leaf *L);
frond_index frond_leaf_outline(const frond_leaf *L, const double **uv);
/* The fitted surface (a triangulated frond_interp), for evaluation. */
const frond_interp *frond_leaf_surface(const frond_leaf *L);

/* Frame changes, n points of 3 numbers (in may equal out). */
void frond_leaf_to_plane(const frond_leaf_report *r, frond_index n, const double *xyz, double *uvw);
void frond_leaf_to_scanner(const frond_leaf_report *r, frond_index n, const double *uvw, double *xyz);

/* The surface refined for display: every triangle split into refine^2
 * (1..64), vertices shared along edges, with heights and unit normals.
 * Arrays for the caller to frond_free.  Errors: FROND_ERR_STATE, FROND_ERR_INVALID,
 * FROND_ERR_NOMEM. */
frond_status frond_leaf_display(const frond_leaf *L, int refine, frond_index *nv, double **uvw,
                                double **normals, frond_index *nt, frond_index **tri);

/* The same for any fitted triangulated frond_interp (frond_interp_mesh not
 * NULL): what frond_leaf_display and the droplet tool use. */
frond_status frond_surface_display(const frond_interp *it, int refine, frond_index *nv,
                                   double **uvw, double **normals, frond_index *nt,
                                   frond_index **tri, frond_error *err);

/* Write report.json, points.txt, nodes.txt, triangles.txt, surface.ply,
 * surface.vtu and (when pictures are built in) leaf.png into the existing
 * directory dir.  scanner != 0 writes coordinates in the scanner frame.
 * The files appear together or not at all: they are written into a staging
 * directory inside dir and renamed into place, under an exclusive lock on
 * dir/.frond-leaf.lock; a run that finds the lock held fails with
 * FROND_ERR_IO rather than wait.  An earlier run's droplets.txt (from its
 * surface) is removed. */
frond_status frond_leaf_write(frond_leaf *L, const char *dir, int scanner);

/* The names frond_leaf_write writes, NULL-terminated (so that a caller can
 * check that none of them is one of its inputs). */
const char *const *frond_leaf_output_files(void);

#ifdef __cplusplus
}
#endif
#endif
