/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond shape-parameter strategies: how the kernel length scale c is chosen.
 *
 *   auto     rippa where the RBF system is dense; for a compactly supported
 *            kernel on a solver that takes no dense matrix (cholmod,
 *            umfpack), whose systems are too large for Rippa's dense trials,
 *            density
 *   rippa    c minimising the leave-one-out cost ||E(c)||, E_k = a_k / (A^-1)_kk
 *            (Rippa 1999), L1 by default, over log c: a coarse scan brackets
 *            the global minimum, Brent's method refines it
 *   franke   c = 1.25 D / sqrt(n), D the diameter of the minimal enclosing circle
 *   hardy    c = 0.815 d, d the mean nearest-neighbour distance
 *   density  the median distance from a site to its k-th nearest neighbour
 *            (k = density.sites, default 100): a support of radius c holds
 *            about k sites, the usual set-up of compactly supported kernels
 *   fixed    the value given in the settings' c */
/**
 * @file frond/shape.h
 * @brief Shape-parameter strategies: how the kernel length scale c is
 *        chosen.
 *
 * | name    | c |
 * |---------|---|
 * | auto    | rippa where the RBF system is dense; density for a compactly supported kernel on a solver that takes no dense matrix (cholmod, umfpack), whose systems are too large for Rippa's dense trials |
 * | rippa   | c minimising the leave-one-out cost ‖E(c)‖, E_k = a_k / (A^-1)_kk (Rippa 1999), L1 by default, over log c: a coarse scan brackets the global minimum, Brent's method refines it |
 * | franke  | c = 1.25 D / sqrt(n), D the diameter of the minimal enclosing circle |
 * | hardy   | c = 0.815 d, d the mean nearest-neighbour distance |
 * | density | the median distance from a site to its k-th nearest neighbour (k = density.sites, default 100): a support of radius c holds about k sites |
 * | fixed   | the value given in the settings' c |
 *
 * Strategies are constant descriptor tables; frond_shape_choose() is
 * reentrant (each call keeps its own workspace).
 */
#ifndef FROND_SHAPE_H
#define FROND_SHAPE_H

#include "core.h"
#include "kernel.h"
#include "settings.h"
#include "solver.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * @brief The input of a strategy: sites, values, the RBF settings, and room
 *        for the sampled cost curve.
 *
 * Initialise with frond_shape_problem_init(), then set the fields.  Nothing
 * is copied or kept after the call.
 */
typedef struct frond_shape_problem {
  frond_index n;             /**< the number of sites, at least 2 */
  const double *xy;          /**< 2n coordinates, interleaved, finite */
  int nvalues;               /**< value sets (rippa sums their costs) */
  const double *values;      /**< n * nvalues values, column-major; rippa (and auto) only */
  /** Kernel, degree, solver and their options, c for fixed, the
   *  strategies' options; NULL: the defaults.  Rippa runs its trials with a
   *  dense solver: the settings' one when it is dense and gives diag(A^-1),
   *  else lu; a trial that fails or is ill-conditioned is redone with the
   *  dense rank-revealing solver (tsvd). */
  const frond_rbf_settings *rbf;
  int curve_capacity;        /**< optional: room in #curve_c and #curve_cost */
  double *curve_c;           /**< optional: receives the c of every cost evaluation, in
                                  order of c (rippa), or NULL */
  double *curve_cost;        /**< optional: receives the cost at each #curve_c, or NULL */
} frond_shape_problem;

/** @brief What a strategy chose, and how. */
typedef struct frond_shape_result {
  double c;          /**< the chosen length scale */
  double cost;       /**< rippa: the leave-one-out cost at c (NaN for the others) */
  int evaluations;   /**< rippa: cost evaluations made */
  int tsvd_trials;   /**< rippa: trials that went through the rank-revealing solver */
  int curve_len;     /**< entries written to the curve arrays */
  int at_bound;      /**< rippa: 1 when the minimum lies at an end of the interval */
  const struct frond_shape *used; /**< the strategy that chose c (auto names its pick) */
} frond_shape_result;

/** @brief A strategy's descriptor table. */
typedef struct frond_shape {
  const char *name;        /**< registry name: "rippa", "franke", ... */
  const char *description; /**< one line, for --help */
  int needs_values;        /**< 1 when the strategy reads values and kernel */
  /** The strategy itself; call it through frond_shape_choose(), which
   *  checks the problem first. */
  frond_status (*choose)(const frond_shape_problem *p, frond_shape_result *res, frond_error *err);
} frond_shape;

/** @brief auto: rippa, or density for a compactly supported kernel on a
 *         solver that takes no dense matrix (see frond_shape_resolve()). */
extern const frond_shape *const frond_shape_auto;
/** @brief franke: c = 1.25 D / sqrt(n), D the diameter of the minimal
 *         enclosing circle. */
extern const frond_shape *const frond_shape_franke;
/** @brief hardy: c = 0.815 d, d the mean nearest-neighbour distance. */
extern const frond_shape *const frond_shape_hardy;
/** @brief rippa: c minimising the leave-one-out cost (Rippa 1999). */
extern const frond_shape *const frond_shape_rippa;
/** @brief density: the median distance to the k-th nearest site,
 *         k = density.sites (default 100). */
extern const frond_shape *const frond_shape_density;
/** @brief fixed: the settings' c. */
extern const frond_shape *const frond_shape_fixed;

/**
 * @brief The strategy registered under a name.
 * @param name a strategy's name (NULL gives NULL)
 * @return the strategy, or NULL
 */
const frond_shape *frond_shape_by_name(const char *name);
/**
 * @brief The registered strategies, one by one.
 * @param i a 0-based index
 * @return the i-th strategy, or NULL for i < 0 or past the end
 */
const frond_shape *frond_shape_at(int i);

/**
 * @brief Set every field of a problem to its default (no sites, rbf NULL,
 *        no curve).
 * @param p the problem; NULL does nothing
 */
void frond_shape_problem_init(frond_shape_problem *p);

/**
 * @brief Run a strategy on a problem.
 *
 * @param s the strategy
 * @param p the problem
 * @param res receives the result (c NaN after a failure)
 * @param err receives the message on failure or warning (may be NULL)
 * @return #FROND_OK; #FROND_WARN_NOT_CONVERGED (rippa: the cost is smallest
 *         at an end of the search interval; c is that end, and
 *         frond_shape_result::at_bound is 1); #FROND_ERR_INVALID (NULL
 *         arguments, non-finite sites, no values for a strategy that needs
 *         them, a kernel without c for rippa, a bad norm or interval, no
 *         positive c for fixed); #FROND_ERR_TOO_FEW (fewer than 2 sites);
 *         #FROND_ERR_DUPLICATE (hardy, density: a zero distance; franke:
 *         all sites coincide); #FROND_ERR_SINGULAR (rippa: no finite cost
 *         anywhere); #FROND_ERR_RANGE (rippa: too many sites for a dense
 *         system); #FROND_ERR_NOMEM; solver errors
 */
frond_status frond_shape_choose(const frond_shape *s, const frond_shape_problem *p,
                                frond_shape_result *res, frond_error *err);

/**
 * @brief The strategy auto resolves to for some settings.
 * @param s a strategy
 * @param rbf the settings (NULL: the defaults)
 * @return density when @p s is auto and the settings pair a compactly
 *         supported kernel with a solver that takes no dense matrix; rippa
 *         when @p s is auto otherwise; @p s itself for any other strategy
 */
const frond_shape *frond_shape_resolve(const frond_shape *s, const frond_rbf_settings *rbf);

/**
 * @brief The minimal enclosing circle of a set of sites, exactly.
 *
 * Welzl's algorithm with a deterministic shuffle, expected O(n), computed
 * in the sites' unit box so that any scale works.
 *
 * @param n the number of sites, at least 1
 * @param xy 2n coordinates, interleaved
 * @param cx receives the centre's x
 * @param cy receives the centre's y
 * @param radius receives the radius
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID (n < 1 or a NULL argument);
 *         #FROND_ERR_NOMEM
 */
frond_status frond_min_enclosing_circle(frond_index n, const double *xy, double *cx, double *cy,
                                        double *radius, frond_error *err);

/**
 * @brief The mean over sites of the distance to the nearest other site.
 *
 * O(n) expected with a bucket grid.
 *
 * @param n the number of sites
 * @param xy 2n coordinates, interleaved
 * @param mean receives the mean distance
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_TOO_FEW (n < 2); #FROND_ERR_DUPLICATE (two
 *         sites coincide); #FROND_ERR_INVALID (NULL arguments);
 *         #FROND_ERR_NOMEM
 */
frond_status frond_mean_nearest_distance(frond_index n, const double *xy, double *mean,
                                         frond_error *err);

/**
 * @brief Rippa's leave-one-out cost at one c.
 *
 * ‖E‖ in the settings' norm (norm 2: the root of the sum of squares),
 * summed over the value sets, with the trial solver chosen as for rippa
 * (frond_shape_problem::rbf).
 *
 * @param p the problem (sites, values, settings)
 * @param c the length scale, positive and finite
 * @param cost receives the cost
 * @param E receives the n * nvalues leave-one-out errors when not NULL
 * @param used_tsvd receives 1 when the trial went through the
 *        rank-revealing solver, else 0 (may be NULL)
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID (an incomplete problem: no sites or
 *         values, n < 2; a bad c); #FROND_ERR_RANGE; #FROND_ERR_NOMEM;
 *         solver errors
 */
frond_status frond_rippa_cost(const frond_shape_problem *p, double c, double *cost, double *E,
                              int *used_tsvd, frond_error *err);

#ifdef __cplusplus
}
#endif
#endif
