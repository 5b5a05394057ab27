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
#ifndef FROND_SHAPE_H
#define FROND_SHAPE_H

#include "core.h"
#include "kernel.h"
#include "settings.h"
#include "solver.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct frond_shape_problem {
  frond_index n;
  const double *xy;          /* 2n, interleaved */
  int nvalues;               /* value sets (rippa sums their costs) */
  const double *values;      /* n * nvalues, column-major; rippa only */
  const frond_rbf_settings *rbf; /* kernel, degree, solver and their options, c for fixed,
                                    the strategies' options; NULL: the defaults.  Rippa
                                    runs its trials with a dense solver: the settings'
                                    one when it is dense and gives diag(A^-1), else lu;
                                    a trial that fails or is ill-conditioned is redone
                                    with the dense rank-revealing solver (tsvd) */
  /* Optional: the sampled cost curve (every evaluation, in order of c). */
  int curve_capacity;        /* room in curve_c / curve_cost */
  double *curve_c;
  double *curve_cost;
} frond_shape_problem;

typedef struct frond_shape_result {
  double c;          /* the chosen length scale */
  double cost;       /* rippa: the LOO cost at c (NaN for others) */
  int evaluations;   /* rippa: cost evaluations made */
  int tsvd_trials;   /* rippa: trials that went through the rank-revealing solver */
  int curve_len;     /* entries written to the curve arrays */
  int at_bound;      /* rippa: 1 when the minimum lies at an end of the interval */
  const struct frond_shape *used; /* the strategy that chose c (auto names its pick) */
} frond_shape_result;

typedef struct frond_shape {
  const char *name;
  const char *description;
  int needs_values; /* 1 when the strategy reads values and kernel */
  frond_status (*choose)(const frond_shape_problem *p, frond_shape_result *res, frond_error *err);
} frond_shape;

extern const frond_shape *const frond_shape_auto;
extern const frond_shape *const frond_shape_franke;
extern const frond_shape *const frond_shape_hardy;
extern const frond_shape *const frond_shape_rippa;
extern const frond_shape *const frond_shape_density;
extern const frond_shape *const frond_shape_fixed;

const frond_shape *frond_shape_by_name(const char *name);
const frond_shape *frond_shape_at(int i);

/* Set every field of p to its default (no sites, rbf NULL, no curve). */
void frond_shape_problem_init(frond_shape_problem *p);

/* Run strategy s on p.  Errors: FROND_ERR_INVALID, FROND_ERR_TOO_FEW (fewer
 * than 2 sites), FROND_ERR_DUPLICATE (hardy: a zero distance), solver errors. */
frond_status frond_shape_choose(const frond_shape *s, const frond_shape_problem *p,
                                frond_shape_result *res, frond_error *err);

/* The strategy auto resolves to for these settings (s itself otherwise). */
const frond_shape *frond_shape_resolve(const frond_shape *s, const frond_rbf_settings *rbf);

/* The minimal enclosing circle of n >= 1 sites, exactly (Welzl's algorithm
 * with a deterministic shuffle), expected O(n). */
frond_status frond_min_enclosing_circle(frond_index n, const double *xy, double *cx, double *cy,
                                        double *radius, frond_error *err);

/* The mean over sites of the distance to the nearest other site, O(n) expected
 * with a bucket grid.  FROND_ERR_TOO_FEW for n < 2. */
frond_status frond_mean_nearest_distance(frond_index n, const double *xy, double *mean,
                                         frond_error *err);

/* The leave-one-out cost at one c: ||E||_norm summed over value sets
 * (norm 2: the root of the sum of squares).  Writes E (n * nvalues) when not
 * NULL; *used_tsvd tells whether the trial went through the rank-revealing
 * solver. */
frond_status frond_rippa_cost(const frond_shape_problem *p, double c, double *cost, double *E,
                              int *used_tsvd, frond_error *err);

#ifdef __cplusplus
}
#endif
#endif
