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
/**
 * @file frond/gradient.h
 * @brief Gradient estimators: the pluggable axis of the Clough-Tocher
 *        schemes.
 *
 * An estimator takes a triangulation with values at its vertices and gives
 * a gradient at every vertex and, when it can (frond_gradient_estimator::
 * gives_midpoints), the gradient at every edge midpoint: then the full CT
 * element is used, otherwise the reduced one.
 *
 * | name       | gradients |
 * |------------|-----------|
 * | rbf-global | one RBF over all nodes; vertex and midpoint gradients from grad S |
 * | rbf-local  | small RBFs on nearest-node stencils (the seed's local variant), midpoints too |
 * | nielson    | the global minimum-norm network (Nielson 1983), as scipy's CloughTocher2DInterpolator estimates its gradients |
 * | lsq        | local weighted quadratic least squares (Renka / Akima style) |
 * | user       | given by the caller |
 *
 * The frond_interp schemes ct-rbf-global, ct-rbf-local, ct-nielson, ct-lsq
 * and ct-user use them; call an estimator directly to build a #frond_ct
 * by hand.  Estimators are reentrant.
 */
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

/**
 * @brief The input of an estimator.
 *
 * Initialise with frond_gradient_problem_init(), then set the mesh, the
 * values and the fields of the estimator used.
 */
typedef struct frond_gradient_problem {
  const frond_mesh *mesh; /**< the triangulation */
  const double *f;        /**< one finite value per mesh vertex */
  /** RBF estimators: kernel, how c is chosen, degree, solver (NULL: the
   *  defaults).  rbf-local solves its small patch systems with the
   *  settings' solver when it is dense and serial, else with the dense
   *  rank-revealing one. */
  const frond_rbf_settings *rbf;
  int neighbors;   /**< local estimators: stencil size per point; 0: the default
                        (rbf-local: 5 per vertex and centroid, as the seed; lsq: 12,
                        and at least 5 when given) */
  int per_patch_c; /**< rbf-local: 1 to run the shape strategy on every patch; 0
                        (default): one global run, as the seed */
  frond_index global_c_max; /**< rbf-local: the largest node count for that one global run
                                 (default 1000); beyond it, the median over 64 patches
                                 spread over the sites' box */
  double tol;     /**< nielson: relative change that ends the iteration; <= 0: 1e-6 */
  int max_iter;   /**< nielson: iteration limit; <= 0: 400 */
  const double *user_grad; /**< user: 2 gradient components per vertex */
  const double *user_mid;  /**< user: 6 midpoint gradient components per triangle, or NULL */
  double *c_used; /**< output, when not NULL: the c the RBF estimators used (NaN
                       elsewhere) */
  /** Output, rbf-global: when not NULL, receives the fitted global RBF (the
   *  caller destroys it with frond_rbf_destroy()), so that a caller who
   *  needs it again (extrapolation) does not fit it twice. */
  struct frond_rbf **keep_rbf;
} frond_gradient_problem;

/**
 * @brief Fill every field of a problem with its default (NULL pointers,
 *        zero counts, global_c_max 1000).
 * @param p the problem; NULL does nothing
 */
void frond_gradient_problem_init(frond_gradient_problem *p);

/** @brief An estimator's descriptor table. */
typedef struct frond_gradient_estimator {
  const char *name;        /**< registry name: "rbf-local", "nielson", ... */
  const char *description; /**< one line, for --help */
  int gives_midpoints;     /**< 1 when estimate() fills mid */
  /** The estimator: grad receives 2 numbers per vertex; mid, 6 per triangle
   *  (the gradient at the midpoint of the edge opposite vertex k of
   *  triangle t at `mid[6t + 2k]`), is written only when gives_midpoints
   *  (user: when user_mid is given), and then the same for both triangles of
   *  an edge.  Returns #FROND_OK, a warning (#FROND_WARN_NOT_CONVERGED from
   *  nielson at its limit, the RBF fits' warnings) or an error
   *  (#FROND_ERR_INVALID for an incomplete problem or non-finite values,
   *  the RBF fits' errors, #FROND_ERR_NOMEM). */
  frond_status (*estimate)(const frond_gradient_problem *p, double *grad, double *mid,
                           frond_error *err);
} frond_gradient_estimator;

/** @brief rbf-global: one RBF over all nodes; gradients and midpoints from its gradient. */
extern const frond_gradient_estimator *const frond_gradient_rbf_global;
/** @brief rbf-local: small RBFs on nearest-node stencils (the seed's local variant). */
extern const frond_gradient_estimator *const frond_gradient_rbf_local;
/** @brief nielson: Nielson's global minimum-norm network. */
extern const frond_gradient_estimator *const frond_gradient_nielson;
/** @brief lsq: local weighted quadratic least squares. */
extern const frond_gradient_estimator *const frond_gradient_lsq;
/** @brief user: the caller's gradients (frond_gradient_problem::user_grad). */
extern const frond_gradient_estimator *const frond_gradient_user;

/**
 * @brief The estimator registered under a name.
 * @param name an estimator's name (NULL gives NULL)
 * @return the estimator, or NULL
 */
const frond_gradient_estimator *frond_gradient_by_name(const char *name);
/**
 * @brief The registered estimators, one by one.
 * @param i a 0-based index
 * @return the i-th estimator, or NULL for i < 0 or past the end
 */
const frond_gradient_estimator *frond_gradient_at(int i);

#ifdef __cplusplus
}
#endif
#endif
