/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The null-space frame of a dense symmetric saddle matrix M = [K P; P^T 0]
 * (K n x n, P n x m, M of order N = n + m): with P = Q [R; 0] (Householder
 * QR) and T = diag(Q, I_m), M' = T^T M T has the blocks
 *
 *        [ K11 K12 R ]     K11 m x m, K22 (n - m) x (n - m),
 *   M' = [ K21 K22 0 ]     R m x m upper triangular,
 *        [ R^T  0  0 ]
 *
 * and when sign * K is positive definite on the null space of P^T (a
 * conditionally positive definite kernel with a unisolvent polynomial
 * block), S = sign * K22 = U^T U is SPD: M x = f is solved by one Cholesky
 * of order n - m and triangular solves with R (Beatson, Light and Billings
 * 2000, among others).  That is half the flops of Bunch-Kaufman's LDL^T,
 * and LAPACK's dpotrf runs at a higher rate than dsytrf.  Private to ldlt
 * and tsvd (which truncates K22's spectrum in the same frame).
 * Not installed. */
#ifndef FROND_SOLVER_SADDLE_H
#define FROND_SOLVER_SADDLE_H

#include "frond/solver.h"

typedef struct frond__saddle {
  int N, n, m;  /* orders: M, K, the constraints */
  int sign;     /* sign * K22 is SPD when chol is 1 */
  int chol;     /* 1: S = sign * K22 = U^T U factored */
  double *v;    /* n x m: dgeqrf's reflectors below the diagonal, R on and above */
  double *tau;  /* m */
  /* With chol = 1, where the factored frame is: M'(0:m, 0:n) (K11's upper
   * triangle, K12) at top with leading dimension ldtop, and U either as
   * the upper triangle at S (leading dimension lds) or, with rfp = 1, in
   * rectangular full packed storage (LAPACK's TRANSR = 'N', UPLO = 'U').
   * The dense path points them into the caller's matrix; the rows path
   * owns them (own_top, S). */
  const double *top;
  int ldtop;
  double *S;
  int lds, rfp;
  double *own_top;
} frond__saddle;

void frond__saddle_free(frond__saddle *s);

/* Transform a (N x N, leading dimension N, both triangles) to M' in place,
 * then (when try_chol) the Cholesky of sign * K22; only upper triangles
 * are read and written.  On success s->chol = 1; when the block is
 * numerically indefinite (or try_chol is 0), a's upper triangle holds M'
 * and s->chol = 0, for a Bunch-Kaufman factorization in that frame.
 * Errors: FROND_ERR_NOMEM, FROND_ERR_LAPACK, FROND_ERR_INVALID (m out of
 * range). */
frond_status frond__saddle_factor(frond__saddle *s, int N, int m, int sign, double *a,
                                  int try_chol, frond_error *err);

/* The same factorization from a matrix given by rows (FROND_MATRIX_ROWS,
 * order N), holding only the upper triangle of S in RFP storage: about
 * N^2/2 doubles where the dense path needs N^2.  One pass generates every
 * row once.  anorm gets A's 1-norm.  When S is numerically indefinite,
 * s->chol = 0 and nothing is kept: the caller factors the full matrix.
 * Errors as above, and FROND_ERR_INVALID for a non-finite entry. */
frond_status frond__saddle_factor_rows(frond__saddle *s, const frond_matrix *A, int m, int sign,
                                       double *anorm, frond_error *err);

/* The dense path's pieces, shared with the rows path: the QR of P (n x m
 * at p, leading dimension ldp) into s->v, s->tau; and, with V the
 * explicit unit lower trapezoidal reflectors (n x m, from
 * frond__saddle_reflectors) and W = K V, W <- Z such that
 * Q^T K Q = K - V Z^T - Z V^T. */
frond_status frond__saddle_qr(frond__saddle *s, const double *p, int ldp, frond_error *err);
void frond__saddle_reflectors(const frond__saddle *s, double *V);
frond_status frond__saddle_z(const frond__saddle *s, const double *V, double *W,
                             frond_error *err);

/* Map right-hand sides (first n rows of each of nrhs columns) into the
 * frame (Q^T) or back (Q). */
frond_status frond__saddle_to_frame(const frond__saddle *s, int nrhs, double *B, int ldb,
                                    int back, frond_error *err);

/* Solve M' y = g in the frame (right-hand sides mapped by
 * frond__saddle_to_frame), given a solve with K22 of order k = n - m that
 * overwrites f2 (k x nrhs, leading dimension ldb) with K22^-1 f2 (or a
 * pseudo-inverse's product): the constraints and R's triangular solves
 * are exact, so polynomial data gives its polynomial whatever K22's
 * solve does.  s->top must hold M'(0:m, 0:n). */
typedef frond_status (*frond__saddle_solve22_fn)(const void *ctx, int k, int nrhs, double *f2,
                                                 int ldb, frond_error *err);
frond_status frond__saddle_solve(const frond__saddle *s, int nrhs, double *B, int ldb,
                                 frond__saddle_solve22_fn solve22, const void *ctx,
                                 frond_error *err);

/* Solve M' y = g in the frame with the Cholesky factor (s->chol = 1). */
frond_status frond__saddle_solve_chol(const frond__saddle *s, int nrhs, double *B, int ldb,
                                      frond_error *err);

/* diag(M^-1) (N entries) from the Cholesky factor (s->chol = 1). */
frond_status frond__saddle_inverse_diag_chol(const frond__saddle *s, double *d, frond_error *err);

/* diag(M^-1) from the full symmetric inverse of M' (inv, N x N, both
 * triangles; overwritten). */
frond_status frond__saddle_inverse_diag_of(const frond__saddle *s, double *inv, double *d,
                                           frond_error *err);

#endif
