/* frond global RBF interpolant
 *
 *   s(x) = sum_j a_j phi(|x - x_j|; c) + sum_k b_k p_k(x)
 *
 * with p_k the monomials of total degree <= degree (in coordinates centred
 * on the sites and scaled to unit half-extent, for conditioning) and the side
 * conditions sum_j a_j p_k(x_j) = 0.  Several value sets share one
 * factorization.  Evaluation is blocked so that BLAS does the heavy work. */
#ifndef FROND_RBF_H
#define FROND_RBF_H

#include "core.h"
#include "kernel.h"
#include "points.h"
#include "shape.h"
#include "solver.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct frond_rbf frond_rbf;

#define FROND_DEGREE_DEFAULT (-2) /* the kernel's minimum degree */

/* Create an interpolant with kernel k (NULL: mq).  Defaults: shape rippa
 * (when the kernel uses c), the kernel's minimum degree, solver tsvd. */
frond_status frond_rbf_create(frond_rbf **out, const frond_kernel *k, frond_error *err);
void frond_rbf_destroy(frond_rbf **r);

/* Setters; each invalidates a previous fit.  FROND_ERR_INVALID on bad values. */
frond_status frond_rbf_set_kernel(frond_rbf *r, const frond_kernel *k);
frond_status frond_rbf_set_c(frond_rbf *r, double c); /* fixes c > 0 (shape "fixed") */
frond_status frond_rbf_set_shape(frond_rbf *r, const frond_shape *s);
frond_status frond_rbf_set_degree(frond_rbf *r, int degree); /* -1..3 or FROND_DEGREE_DEFAULT */
frond_status frond_rbf_set_solver(frond_rbf *r, const frond_solver *s);
frond_status frond_rbf_set_solver_options(frond_rbf *r, const frond_solver_options *o);

/* The string layer shared with the CLI.  Keys: kernel, shape (a strategy
 * name or a number), c, degree, solver, tsvd.tol, rippa.norm (1|2|l1|l2),
 * rippa.cmin, rippa.cmax, rippa.scan.  FROND_ERR_UNKNOWN_NAME for an unknown
 * key or name, FROND_ERR_INVALID for a bad value. */
frond_status frond_rbf_set_option(frond_rbf *r, const char *key, const char *value);

/* Fit n sites (xy interleaved) and nvalues value sets (column-major,
 * values[s*n + i]).  Chooses c by the shape strategy, assembles and factors
 * the system, solves for every value set.  Errors: FROND_ERR_TOO_FEW,
 * FROND_ERR_DUPLICATE, FROND_ERR_NOT_UNISOLVENT, solver errors; warnings
 * from the solver are passed on (the fit is usable). */
frond_status frond_rbf_fit(frond_rbf *r, frond_index n, const double *xy, int nvalues,
                           const double *values);
frond_status frond_rbf_fit_points(frond_rbf *r, const frond_points *p);

/* Evaluate at m points q (interleaved).  Any of val (m*nvalues), grad
 * (2*m*nvalues, (df/dx, df/dy) per point: grad[2*(s*m+i)+d]) and lap
 * (m*nvalues) may be NULL.  Thread-safe on a fitted interpolant. */
frond_status frond_rbf_eval(const frond_rbf *r, frond_index m, const double *q, double *val,
                            double *grad, double *lap);

/* Leave-one-out errors E_k = f_k - s^{(k)}(x_k) = a_k / (M^-1)_kk, n*nvalues,
 * where M is the full (augmented) system matrix.  Computed on first call. */
frond_status frond_rbf_loo_errors(frond_rbf *r, double *E);

double frond_rbf_c(const frond_rbf *r);          /* c used by the fit */
int frond_rbf_degree(const frond_rbf *r);        /* degree used by the fit */
frond_index frond_rbf_count(const frond_rbf *r); /* sites fitted */
int frond_rbf_nvalues(const frond_rbf *r);
frond_index frond_rbf_rank(const frond_rbf *r);  /* numerical rank of the system */
double frond_rbf_rcond(const frond_rbf *r);      /* reciprocal condition estimate */
const frond_kernel *frond_rbf_kernel(const frond_rbf *r);
/* The result of the shape strategy of the last fit (NULL before a fit). */
const frond_shape_result *frond_rbf_shape_result(const frond_rbf *r);
/* RBF coefficients a (n per value set) then polynomial ones b (per set). */
const double *frond_rbf_coefficients(const frond_rbf *r, frond_index *ncoef);
const char *frond_rbf_last_message(const frond_rbf *r);

/* Number of monomials of total degree <= degree in 2-D (0 for degree -1). */
int frond_poly_count(int degree);

#ifdef __cplusplus
}
#endif
#endif
