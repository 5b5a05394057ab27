/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond global RBF interpolant
 *
 *   s(x) = sum_j a_j phi(|x - x_j|; c) + sum_k b_k p_k(x)
 *
 * with p_k the monomials of total degree <= degree and the side conditions
 * sum_j a_j p_k(x_j) = 0.  The fit works in coordinates centred on the
 * sites and scaled to unit half-extent, and in values scaled to unit
 * magnitude, so that it gives the same interpolant in any units (from
 * 1e-150 to 1e50).  Several value sets share one
 * factorization.  The system is dense for kernels without compact support;
 * for the compactly supported Wendland kernels on a sparse solver (cholmod,
 * umfpack) it is assembled as compressed columns from a radius search, and
 * a distributed solver (petsc) generates its own rows on each MPI rank.
 * Evaluation is blocked so that BLAS does the heavy work (dense), or sums
 * over each query's support (compact kernels). */
#ifndef FROND_RBF_H
#define FROND_RBF_H

#include "core.h"
#include "kernel.h"
#include "points.h"
#include "settings.h"
#include "shape.h"
#include "solver.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct frond_rbf frond_rbf;

/* Create an interpolant with kernel k (NULL: mq) and otherwise the default
 * settings (frond_rbf_settings_default). */
frond_status frond_rbf_create(frond_rbf **out, const frond_kernel *k, frond_error *err);
void frond_rbf_destroy(frond_rbf **r);

/* Setters; each invalidates a previous fit.  FROND_ERR_INVALID on bad values. */
frond_status frond_rbf_set_settings(frond_rbf *r, const frond_rbf_settings *s);
frond_status frond_rbf_set_kernel(frond_rbf *r, const frond_kernel *k);
frond_status frond_rbf_set_c(frond_rbf *r, double c); /* fixes c > 0 (shape "fixed") */
frond_status frond_rbf_set_shape(frond_rbf *r, const frond_shape *s);
frond_status frond_rbf_set_degree(frond_rbf *r, int degree); /* -1..6 or FROND_DEGREE_DEFAULT */
frond_status frond_rbf_set_solver(frond_rbf *r, const frond_solver *s);
frond_status frond_rbf_set_solver_options(frond_rbf *r, const frond_solver_options *o);
/* The settings in use (never NULL for a valid r). */
const frond_rbf_settings *frond_rbf_settings_of(const frond_rbf *r);

/* The string layer shared with the CLI: the keys of frond_rbf_settings_set. */
frond_status frond_rbf_set_option(frond_rbf *r, const char *key, const char *value);
/* The OpenMP threads this object's fits and evaluations use (also the
 * option "threads"): 0 (default) leaves the calling thread's setting; the
 * count is set for the call's duration on the calling thread only, so that
 * a caller running its own threads can keep frond to one.  The BLAS
 * library's threads are its own process-wide setting (for OpenBLAS,
 * OPENBLAS_NUM_THREADS). */
frond_status frond_rbf_set_threads(frond_rbf *r, int threads);

/* Fit n sites (xy interleaved) and nvalues value sets (column-major,
 * values[s*n + i]).  Chooses c by the shape strategy, assembles and factors
 * the system, solves for every value set.  Errors: FROND_ERR_TOO_FEW,
 * FROND_ERR_DUPLICATE, FROND_ERR_NOT_UNISOLVENT, the settings' check
 * (frond_rbf_settings_check), solver errors; warnings from the solver are
 * passed on (the fit is usable).  With a distributed solver the fit is
 * collective: every rank passes the same sites and values. */
frond_status frond_rbf_fit(frond_rbf *r, frond_index n, const double *xy, int nvalues,
                           const double *values);
frond_status frond_rbf_fit_points(frond_rbf *r, const frond_points *p);
/* Fit new values at the sites of the last fit with the same c, reusing its
 * factorization (several value sets, smoothing refits): no new analysis or
 * factorization.  FROND_ERR_STATE before a fit. */
frond_status frond_rbf_refit_values(frond_rbf *r, int nvalues, const double *values);

/* Evaluate at m points q (interleaved).  Any of val (m*nvalues), grad
 * (2*m*nvalues, (df/dx, df/dy) per point: grad[2*(s*m+i)+d]) and lap
 * (m*nvalues) may be NULL.  Thread-safe on a fitted interpolant; every rank
 * of a distributed fit evaluates all m points itself. */
frond_status frond_rbf_eval(const frond_rbf *r, frond_index m, const double *q, double *val,
                            double *grad, double *lap);
/* The same, with the m points shared out between the MPI ranks of a
 * distributed fit and the results gathered on every rank (collective:
 * every rank passes the same q).  Equal to frond_rbf_eval when serial. */
frond_status frond_rbf_eval_distributed(frond_rbf *r, frond_index m, const double *q,
                                        double *val, double *grad, double *lap);

/* Leave-one-out errors E_k = f_k - s^{(k)}(x_k) = a_k / (M^-1)_kk, n*nvalues,
 * where M is the full (augmented) system matrix.  Computed on first call;
 * FROND_ERR_UNSUPPORTED for a solver that cannot give diag(M^-1).  A fit
 * that TSVD truncated no longer interpolates, and the formula then gives
 * no refit's error: its E_k come from n refits without site k at the same
 * c, degree and solver, up to 300 sites (FROND_ERR_UNSUPPORTED beyond). */
frond_status frond_rbf_loo_errors(frond_rbf *r, double *E);

double frond_rbf_c(const frond_rbf *r);          /* c used by the fit */
int frond_rbf_degree(const frond_rbf *r);        /* degree used by the fit */
frond_index frond_rbf_count(const frond_rbf *r); /* sites fitted */
int frond_rbf_nvalues(const frond_rbf *r);
frond_index frond_rbf_rank(const frond_rbf *r);  /* numerical rank of the system */
double frond_rbf_rcond(const frond_rbf *r);      /* reciprocal condition estimate */
const frond_kernel *frond_rbf_kernel(const frond_rbf *r);
/* The factorization's report (nonzeros, fill, iterations, times...); zeros
 * before a fit. */
void frond_rbf_factor_info(const frond_rbf *r, frond_factor_info *info);
/* MPI rank and rank count of the fit (0 and 1 when serial). */
void frond_rbf_comm(const frond_rbf *r, int *rank, int *size);
/* The result of the shape strategy of the last fit (NULL before a fit). */
const frond_shape_result *frond_rbf_shape_result(const frond_rbf *r);
/* The coefficients of the normalized frame the fit works in (see
 * frond_rbf_frame): per value set, a (n) then b (the polynomial part), so
 * that s(x) = fscale * (sum_j a_j phi(|u - u_j|; c / scale) + sum_k b_k p_k(u))
 * with u = (x - centre) / scale. */
const double *frond_rbf_coefficients(const frond_rbf *r, frond_index *ncoef);
/* That frame: the sites' bounding-box centre (cx, cy), half extent scale,
 * and the values' largest magnitude fscale (NaN before a fit; any output
 * may be NULL). */
void frond_rbf_frame(const frond_rbf *r, double *cx, double *cy, double *scale, double *fscale);
const char *frond_rbf_last_message(const frond_rbf *r);

#ifdef __cplusplus
}
#endif
#endif
