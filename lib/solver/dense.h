/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Private to the dense back ends (lu, ldlt, cholesky, tsvd): taking a dense
 * matrix's values and checking right-hand sides.  Not installed. */
#ifndef FROND_SOLVER_DENSE_H
#define FROND_SOLVER_DENSE_H

#include "../core/blas.h"
#include "solver_impl.h"

/* Check that A is a usable dense matrix of order n for back end `who` (its
 * order as a LAPACK int in *n on the first call: *n = 0 in, the order out).
 * Then its values as a packed n x n column-major array in *buf: the owned
 * buffer itself when A gives one (a previous *buf is freed), else a copy into
 * *buf (allocated when NULL); a rows matrix is generated into *buf.  The
 * 1-norm of all n x n entries into *norm1 when not NULL (the pass that
 * checks them gives it).  Non-finite entries are rejected, because
 * LAPACK's eigen/SVD drivers may loop or return garbage on them; A's owned
 * buffer is then freed.  Errors: FROND_ERR_INVALID, FROND_ERR_UNSUPPORTED
 * (not dense), FROND_ERR_RANGE (n too large for int), FROND_ERR_NOMEM. */
frond_status frond__dense_values(const frond_matrix *A, const char *who, int *n, double **buf,
                                 double *norm1, frond_error *err);

/* Rows r0 .. r0 + nr - 1 of a FROND_MATRIX_ROWS matrix (dense or sparse
 * callbacks), every column: entry (r0 + k, j) at out[k + j*ld]. */
frond_status frond__rows_block(const frond_matrix *A, frond_index r0, frond_index nr, double *out,
                               frond_index ld, const char *who, frond_error *err);

/* The order check of analyze(): A dense (or given by rows, for the back
 * ends that take them) and n within LAPACK's int. */
frond_status frond__dense_order(const frond_matrix *A, const char *who, int *n, frond_error *err);

/* Check the right-hand-side block of a dense solve and narrow nrhs and ldb
 * to int.  nrhs = 0 is valid (nothing to do); B may then be NULL. */
frond_status frond__dense_rhs(int n, frond_index nrhs, const double *B, frond_index ldb,
                              const char *who, int *nrhs_out, int *ldb_out, frond_error *err);

/* ||A||_2 of the symmetric n x n matrix at a (leading dimension lda; the
 * lower triangle is read), by power iteration: an estimate from below,
 * within 0.1% once converged (at most 30 products).  0 when out of memory. */
double frond__norm2_sym(int n, const double *a, int lda);

#endif
