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
/**
 * @file frond/rbf.h
 * @brief The global RBF interpolant
 *        s(x) = sum_j a_j phi(|x - x_j|; c) + sum_k b_k p_k(x).
 *
 * The p_k are the monomials of total degree <= degree, with the side
 * conditions sum_j a_j p_k(x_j) = 0.  The fit works in coordinates centred
 * on the sites and scaled to unit half-extent, and in values scaled to unit
 * magnitude, so that it gives the same interpolant in any units (from 1e-150
 * to 1e50).  Several value sets share one factorization.  The system is
 * dense for kernels without compact support; for the Wendland kernels on a
 * sparse solver (cholmod, umfpack) it is assembled as compressed columns
 * from a radius search, and a distributed solver (petsc) generates its own
 * rows on each MPI rank.
 *
 * Lifecycle: frond_rbf_create(), setters (each invalidates a previous fit),
 * frond_rbf_fit(), any number of frond_rbf_eval() calls, frond_rbf_destroy().
 * A fitted interpolant may be evaluated from several threads at once;
 * setters, fits and frond_rbf_loo_errors() need the object to themselves.
 * Calls that fail leave their message in frond_rbf_last_message().
 *
 * Output layout of the evaluations, for m points and nvalues value sets:
 * value set s at point i is `val[s*m + i]`, its gradient
 * `grad[2*(s*m + i) + d]` (d = 0 for df/dx, 1 for df/dy), its Laplacian
 * `lap[s*m + i]`.
 */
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

/** @brief An opaque global RBF interpolant, created by frond_rbf_create(). */
typedef struct frond_rbf frond_rbf;

/**
 * @brief Create an interpolant with the default settings
 *        (frond_rbf_settings_default()) and a kernel.
 * @param out receives the interpolant (NULL after a failure)
 * @param k the kernel (NULL: mq)
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID (@p out NULL); #FROND_ERR_NOMEM
 */
frond_status frond_rbf_create(frond_rbf **out, const frond_kernel *k, frond_error *err);
/**
 * @brief Free an interpolant (collective for a distributed fit) and set
 *        `*r` to NULL.
 * @param r the interpolant's handle; NULL or a NULL handle does nothing
 */
void frond_rbf_destroy(frond_rbf **r);

/**
 * @brief Replace all of the settings (copied; checked at fit time by
 *        frond_rbf_settings_check()).
 * @param r the interpolant
 * @param s the settings
 * @return #FROND_OK; #FROND_ERR_INVALID (a NULL argument)
 */
frond_status frond_rbf_set_settings(frond_rbf *r, const frond_rbf_settings *s);
/**
 * @brief Set the kernel.
 * @param r the interpolant
 * @param k the kernel
 * @return #FROND_OK; #FROND_ERR_INVALID (a NULL argument)
 */
frond_status frond_rbf_set_kernel(frond_rbf *r, const frond_kernel *k);
/**
 * @brief Fix c (the shape strategy becomes "fixed").
 * @param r the interpolant
 * @param c the length scale: a positive normal, finite double
 * @return #FROND_OK; #FROND_ERR_INVALID (@p r NULL or a bad c)
 */
frond_status frond_rbf_set_c(frond_rbf *r, double c);
/**
 * @brief Set the shape strategy that chooses c at fit time.
 * @param r the interpolant
 * @param s the strategy; #frond_shape_fixed keeps the c given before with
 *        frond_rbf_set_c()
 * @return #FROND_OK; #FROND_ERR_INVALID (a NULL argument, or fixed without
 *         a c)
 */
frond_status frond_rbf_set_shape(frond_rbf *r, const frond_shape *s);
/**
 * @brief Set the polynomial degree.
 * @param r the interpolant
 * @param degree -1..#FROND_DEGREE_MAX, or #FROND_DEGREE_DEFAULT (the
 *        kernel's minimum)
 * @return #FROND_OK; #FROND_ERR_INVALID (@p r NULL or a bad degree)
 */
frond_status frond_rbf_set_degree(frond_rbf *r, int degree);
/**
 * @brief Set the linear solver.
 * @param r the interpolant
 * @param s the solver
 * @return #FROND_OK; #FROND_ERR_INVALID (a NULL argument)
 */
frond_status frond_rbf_set_solver(frond_rbf *r, const frond_solver *s);
/**
 * @brief Set the solver's options (copied).
 * @param r the interpolant
 * @param o the options
 * @return #FROND_OK; #FROND_ERR_INVALID (a NULL argument)
 */
frond_status frond_rbf_set_solver_options(frond_rbf *r, const frond_solver_options *o);
/**
 * @brief The settings in use.
 * @param r the interpolant
 * @return the settings, owned by @p r (never NULL for a valid @p r; NULL
 *         for NULL)
 */
const frond_rbf_settings *frond_rbf_settings_of(const frond_rbf *r);

/**
 * @brief Set one setting from strings, the layer shared with the CLI.
 *
 * The keys of frond_rbf_settings_set(), and `threads` (0..1024, as
 * frond_rbf_set_threads()).  A failed call changes nothing; a successful
 * one invalidates a previous fit (but for `threads`).
 *
 * @param r the interpolant
 * @param key the option's name
 * @param value its value
 * @return as frond_rbf_settings_set(); the message is in
 *         frond_rbf_last_message()
 */
frond_status frond_rbf_set_option(frond_rbf *r, const char *key, const char *value);
/**
 * @brief The OpenMP threads of this object's fits and evaluations.
 *
 * The count is set for each call's duration on the calling thread only, so
 * that a caller running its own threads can keep frond to one.  The BLAS
 * library's threads are its own process-wide setting (for OpenBLAS,
 * OPENBLAS_NUM_THREADS).  Also the option "threads".
 *
 * @param r the interpolant
 * @param threads 0 (default: leave the calling thread's setting) to 1024
 * @return #FROND_OK; #FROND_ERR_INVALID
 */
frond_status frond_rbf_set_threads(frond_rbf *r, int threads);

/**
 * @brief Fit sites and value sets.
 *
 * Chooses c by the shape strategy, assembles and factors the system, solves
 * for every value set.  With a distributed solver the fit is collective:
 * every rank passes the same sites and values.  A failed fit leaves the
 * object unfitted.
 *
 * @param r the interpolant
 * @param n the number of sites, at least 1 (and enough for the degree)
 * @param xy 2n coordinates, interleaved (copied)
 * @param nvalues the number of value sets, at least 1
 * @param values n * nvalues values, column-major (`values[s*n + i]`),
 *        finite
 * @return #FROND_OK, or a warning with a usable fit:
 *         #FROND_WARN_ILL_CONDITIONED, #FROND_WARN_RANK_DEFICIENT (the
 *         solver's verdict), #FROND_WARN_NOT_CONVERGED (rippa's minimum at
 *         the end of its interval, or an iterative solver at its limit);
 *         errors #FROND_ERR_INVALID (NULL or non-finite input),
 *         #FROND_ERR_TOO_FEW, #FROND_ERR_DUPLICATE,
 *         #FROND_ERR_NOT_UNISOLVENT, the errors of
 *         frond_rbf_settings_check(), the shape strategy's and the solver's
 *         errors, #FROND_ERR_RANGE (c not representable in the sites'
 *         frame), #FROND_ERR_NOMEM.  The message (frond_rbf_last_message())
 *         names c, rcond and rank for a warning.
 */
frond_status frond_rbf_fit(frond_rbf *r, frond_index n, const double *xy, int nvalues,
                           const double *values);
/**
 * @brief frond_rbf_fit() on a point set's sites and every value column.
 * @param r the interpolant
 * @param p the point set, with at least one value column
 * @return as frond_rbf_fit(); #FROND_ERR_INVALID for a NULL @p p or one
 *         without values
 */
frond_status frond_rbf_fit_points(frond_rbf *r, const frond_points *p);
/**
 * @brief Fit new values at the sites of the last fit with the same c,
 *        reusing its factorization (several value sets, smoothing refits):
 *        no new analysis or factorization.
 * @param r the fitted interpolant
 * @param nvalues the number of value sets, at least 1 (may differ from the
 *        fit's)
 * @param values n * nvalues values, column-major, finite
 * @return #FROND_OK or the solve's warning; #FROND_ERR_STATE before a fit;
 *         #FROND_ERR_INVALID; #FROND_ERR_NOMEM; solver errors
 */
frond_status frond_rbf_refit_values(frond_rbf *r, int nvalues, const double *values);

/**
 * @brief Evaluate at m points, every value set.
 *
 * Thread-safe on a fitted interpolant; every rank of a distributed fit
 * evaluates all m points itself.  Far from the sites, where rounding in the
 * kernel sum passes a thousandth of the values' magnitude, the results are
 * NaN and the call warns.  Layout of the outputs: see the file's
 * description.
 *
 * @param r the fitted interpolant
 * @param m the number of points (0 does nothing)
 * @param q 2m coordinates, interleaved
 * @param val receives m * nvalues values, or NULL
 * @param grad receives 2 * m * nvalues gradient components, or NULL
 * @param lap receives m * nvalues Laplacians, or NULL
 * @return #FROND_OK; #FROND_WARN_FAR_FIELD (some results NaN);
 *         #FROND_ERR_STATE before a fit; #FROND_ERR_INVALID (NULL @p r, @p q
 *         NULL with m > 0, m < 0); #FROND_ERR_NOMEM.  No message is kept
 *         (the object is const).
 */
frond_status frond_rbf_eval(const frond_rbf *r, frond_index m, const double *q, double *val,
                            double *grad, double *lap);
/**
 * @brief frond_rbf_eval() with the m points shared out between the MPI
 *        ranks of a distributed fit and the results gathered on every rank.
 *
 * Collective: every rank passes the same q.  Equal to frond_rbf_eval() when
 * serial.
 *
 * @param r the fitted interpolant
 * @param m the number of points
 * @param q 2m coordinates, interleaved
 * @param val receives m * nvalues values, or NULL
 * @param grad receives 2 * m * nvalues gradient components, or NULL
 * @param lap receives m * nvalues Laplacians, or NULL
 * @return as frond_rbf_eval(), on every rank (a failure on one rank fails
 *         all)
 */
frond_status frond_rbf_eval_distributed(frond_rbf *r, frond_index m, const double *q,
                                        double *val, double *grad, double *lap);

/**
 * @brief Leave-one-out errors E_k = f_k - s^{(k)}(x_k) = a_k / (M^-1)_kk.
 *
 * M is the full (augmented) system matrix.  Computed on the first call and
 * kept.  A fit that TSVD truncated no longer interpolates, and the formula
 * then gives no refit's error: its E_k come from n refits without site k at
 * the same c, degree and solver, up to 300 sites.
 *
 * @param r the fitted interpolant
 * @param E receives n * nvalues errors, column-major
 * @return #FROND_OK; #FROND_ERR_STATE before a fit; #FROND_ERR_UNSUPPORTED
 *         for a solver that cannot give diag(M^-1), or a truncated fit of
 *         more than 300 sites; #FROND_ERR_INVALID; #FROND_ERR_NOMEM; the
 *         refits' errors
 */
frond_status frond_rbf_loo_errors(frond_rbf *r, double *E);

/**
 * @brief The c used by the fit.
 * @param r the interpolant
 * @return c; 0 for a kernel without a length scale; NaN before a fit
 */
double frond_rbf_c(const frond_rbf *r);
/**
 * @brief The polynomial degree used by the fit.
 * @param r the interpolant
 * @return -1..6; #FROND_DEGREE_DEFAULT before a fit
 */
int frond_rbf_degree(const frond_rbf *r);
/**
 * @brief The number of sites fitted.
 * @param r the interpolant
 * @return n; 0 before a fit
 */
frond_index frond_rbf_count(const frond_rbf *r);
/**
 * @brief The number of value sets fitted.
 * @param r the interpolant
 * @return nvalues; 0 before a fit
 */
int frond_rbf_nvalues(const frond_rbf *r);
/**
 * @brief The numerical rank of the system.
 * @param r the interpolant
 * @return the rank (n plus the polynomial count unless truncated); 0 before
 *         a fit
 */
frond_index frond_rbf_rank(const frond_rbf *r);
/**
 * @brief The solver's reciprocal condition estimate of the system.
 * @param r the interpolant
 * @return the estimate; NaN before a fit or when the solver gives none
 */
double frond_rbf_rcond(const frond_rbf *r);
/**
 * @brief The kernel in effect.
 * @param r the interpolant
 * @return the kernel (mq by default); NULL for NULL
 */
const frond_kernel *frond_rbf_kernel(const frond_rbf *r);
/**
 * @brief The factorization's report (nonzeros, fill, iterations, times...).
 * @param r the interpolant
 * @param info receives the report; zeros (and NaN doubles) before a fit
 */
void frond_rbf_factor_info(const frond_rbf *r, frond_factor_info *info);
/**
 * @brief MPI rank and rank count of the fit.
 * @param r the interpolant
 * @param rank receives the rank, 0 when serial or before a fit (may be NULL)
 * @param size receives the rank count, 1 when serial or before a fit (may
 *        be NULL)
 */
void frond_rbf_comm(const frond_rbf *r, int *rank, int *size);
/**
 * @brief The result of the shape strategy of the last fit.
 * @param r the interpolant
 * @return the result, owned by @p r; NULL before a fit, when c was fixed,
 *         and for a kernel without a length scale
 */
const frond_shape_result *frond_rbf_shape_result(const frond_rbf *r);
/**
 * @brief The coefficients of the normalized frame the fit works in.
 *
 * Per value set, a (n numbers) then b (the polynomial part), so that
 * s(x) = fscale * (sum_j a_j phi(|u - u_j|; c / scale) + sum_k b_k p_k(u))
 * with u = (x - centre) / scale (see frond_rbf_frame()).
 *
 * @param r the fitted interpolant
 * @param ncoef receives the count, (n + polynomials) * nvalues; 0 before a
 *        fit (may be NULL)
 * @return the coefficients, owned by @p r; NULL before a fit
 */
const double *frond_rbf_coefficients(const frond_rbf *r, frond_index *ncoef);
/**
 * @brief The frame of frond_rbf_coefficients().
 * @param r the interpolant
 * @param cx receives the sites' bounding-box centre, x (NaN before a fit;
 *        may be NULL)
 * @param cy receives the centre's y (may be NULL)
 * @param scale receives the box's larger half extent (may be NULL)
 * @param fscale receives the values' largest magnitude, 1 when all are 0 (may
 *        be NULL)
 */
void frond_rbf_frame(const frond_rbf *r, double *cx, double *cy, double *scale, double *fscale);
/**
 * @brief The message of the last failed call, or of the last fit's warning.
 * @param r the interpolant
 * @return a string owned by @p r, "" if none (and for NULL)
 */
const char *frond_rbf_last_message(const frond_rbf *r);

#ifdef __cplusplus
}
#endif
#endif
