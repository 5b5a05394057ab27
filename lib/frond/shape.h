/* frond shape-parameter strategies: how the kernel length scale c is chosen.
 *
 *   franke  c = 1.25 D / sqrt(n), D the diameter of the minimal enclosing circle
 *   hardy   c = 0.815 d, d the mean nearest-neighbour distance
 *   rippa   c minimising the leave-one-out cost ||E(c)||, E_k = a_k / (A^-1)_kk
 *           (Rippa 1999), L1 by default, over log c: a coarse scan brackets
 *           the global minimum, Brent's method refines it
 *   fixed   the value given in problem->fixed_c */
#ifndef FROND_SHAPE_H
#define FROND_SHAPE_H

#include "core.h"
#include "kernel.h"
#include "solver.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FROND_SHAPE_DEGREE_DEFAULT (-2)

typedef struct frond_shape_problem {
  frond_index n;
  const double *xy;          /* 2n, interleaved */
  int nvalues;               /* value sets (rippa sums their costs) */
  const double *values;      /* n * nvalues, column-major; rippa only */
  const frond_kernel *kernel; /* rippa only */
  int degree;                /* polynomial degree for rippa; FROND_SHAPE_DEGREE_DEFAULT
                                (-2) means the kernel's minimum */
  const frond_solver *solver; /* rippa: solver per trial c; NULL means tsvd.  A trial
                                 that the solver finds singular or ill-conditioned
                                 is redone with tsvd */
  const frond_solver_options *solver_opts; /* may be NULL */
  double fixed_c;            /* fixed only */
  int norm;                  /* rippa: 1 (default when 0) or 2 */
  double c_min, c_max;       /* rippa search interval; <= 0: automatic, a span of
                                10^-2..10^2 around Franke's c */
  int scan_points;           /* rippa coarse scan size; <= 0: 48 */
  double rel_tol;            /* rippa: Brent's relative tolerance in c; <= 0: 1e-4 */
  /* Optional: the sampled cost curve (every evaluation, in order of c). */
  int curve_capacity;        /* room in curve_c / curve_cost */
  double *curve_c;
  double *curve_cost;
} frond_shape_problem;

typedef struct frond_shape_result {
  double c;          /* the chosen length scale */
  double cost;       /* rippa: the LOO cost at c (NaN for others) */
  int evaluations;   /* rippa: cost evaluations made */
  int tsvd_trials;   /* rippa: trials that went through tsvd */
  int curve_len;     /* entries written to the curve arrays */
  int at_bound;      /* rippa: 1 when the minimum lies at an end of the interval */
} frond_shape_result;

typedef struct frond_shape {
  const char *name;
  const char *description;
  int needs_values; /* 1 when the strategy reads values and kernel */
  frond_status (*choose)(const frond_shape_problem *p, frond_shape_result *res, frond_error *err);
} frond_shape;

extern const frond_shape *const frond_shape_franke;
extern const frond_shape *const frond_shape_hardy;
extern const frond_shape *const frond_shape_rippa;
extern const frond_shape *const frond_shape_fixed;

const frond_shape *frond_shape_by_name(const char *name);
const frond_shape *frond_shape_at(int i);

/* Set every field of p to its default (norm 1, automatic interval...). */
void frond_shape_problem_init(frond_shape_problem *p);

/* Run strategy s on p.  Errors: FROND_ERR_INVALID, FROND_ERR_TOO_FEW (fewer
 * than 2 sites), FROND_ERR_DUPLICATE (hardy: a zero distance), solver errors. */
frond_status frond_shape_choose(const frond_shape *s, const frond_shape_problem *p,
                                frond_shape_result *res, frond_error *err);

/* The minimal enclosing circle of n >= 1 sites, exactly (Welzl's algorithm
 * with a deterministic shuffle), expected O(n). */
frond_status frond_min_enclosing_circle(frond_index n, const double *xy, double *cx, double *cy,
                                        double *radius, frond_error *err);

/* The mean over sites of the distance to the nearest other site, O(n) expected
 * with a bucket grid.  FROND_ERR_TOO_FEW for n < 2. */
frond_status frond_mean_nearest_distance(frond_index n, const double *xy, double *mean,
                                         frond_error *err);

/* The leave-one-out cost at one c: ||E||_norm summed over value sets
 * (norm 2: the root of the sum of squares).  Writes E (n * nvalues) when not NULL. */
frond_status frond_rippa_cost(const frond_shape_problem *p, double c, double *cost, double *E,
                              int *used_tsvd, frond_error *err);

#ifdef __cplusplus
}
#endif
#endif
