/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond gradient estimators: the pluggable axis of the Clough-Tocher schemes.
 *
 * An estimator takes a triangulation with values at its vertices and gives
 * a gradient at every vertex and, when it can, the gradient at every edge
 * midpoint (then the full CT element is used; otherwise the reduced one).
 *   rbf-global  one RBF over all nodes; gradients and midpoints from grad S
 *   rbf-local   small RBFs on nearest-node stencils (the seed's local variant)
 *   nielson     the global minimum-norm network (Nielson 1983), as scipy's
 *               CloughTocher2DInterpolator estimates its gradients
 *   lsq         local weighted quadratic least squares (Renka / Akima style)
 *   user        gradients given by the caller */
#ifndef FROND_GRADIENT_H
#define FROND_GRADIENT_H

#include "core.h"
#include "kernel.h"
#include "mesh.h"
#include "settings.h"
#include "shape.h"
#include "solver.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct frond_gradient_problem {
  const frond_mesh *mesh;
  const double *f; /* one value per mesh vertex */
  /* RBF estimators: kernel, how c is chosen, degree, solver (NULL: the
   * defaults).  rbf-local solves its small patch systems with the
   * settings' solver when it is dense and serial, else with the dense
   * rank-revealing one. */
  const frond_rbf_settings *rbf;
  /* local estimators */
  int neighbors;   /* stencil size per point (rbf-local: 5 per vertex/centroid, as the
                      seed; lsq: 0 means 12) */
  int per_patch_c; /* rbf-local: 1 to run the shape strategy on every patch; 0 (default):
                      one global run, as the seed */
  frond_index global_c_max; /* rbf-local: the largest node count for that one global run
                               (default 1000); beyond it, the median over 64 patches */
  /* nielson */
  double tol;     /* relative change that ends the iteration; <= 0: 1e-6 */
  int max_iter;   /* <= 0: 400 */
  /* user */
  const double *user_grad; /* 2 per vertex */
  const double *user_mid;  /* 6 per triangle, or NULL */
  /* output: when not NULL, the c the RBF estimators used (NaN elsewhere) */
  double *c_used;
  /* output, rbf-global: when not NULL, receives the fitted global RBF (the
   * caller destroys it), so that a caller who needs it again (extrapolation)
   * does not fit it twice */
  struct frond_rbf **keep_rbf;
} frond_gradient_problem;

/* Fill every field with its default (rbf NULL, neighbors 0, per_patch_c 0...). */
void frond_gradient_problem_init(frond_gradient_problem *p);

typedef struct frond_gradient_estimator {
  const char *name;
  const char *description;
  int gives_midpoints; /* 1 when estimate() fills mid */
  /* grad: 2 * npoints; mid: 6 * ntriangles (gradient at the midpoint of the
   * edge opposite vertex k of triangle t at mid[6t + 2k]), written only when
   * gives_midpoints, and then the same for both triangles of an edge. */
  frond_status (*estimate)(const frond_gradient_problem *p, double *grad, double *mid,
                           frond_error *err);
} frond_gradient_estimator;

extern const frond_gradient_estimator *const frond_gradient_rbf_global;
extern const frond_gradient_estimator *const frond_gradient_rbf_local;
extern const frond_gradient_estimator *const frond_gradient_nielson;
extern const frond_gradient_estimator *const frond_gradient_lsq;
extern const frond_gradient_estimator *const frond_gradient_user;

const frond_gradient_estimator *frond_gradient_by_name(const char *name);
const frond_gradient_estimator *frond_gradient_at(int i);

#ifdef __cplusplus
}
#endif
#endif
