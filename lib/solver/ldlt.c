/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Dense symmetric-indefinite LDL^T (LAPACK dsytrf: Bunch-Kaufman pivoting
 * with 1x1 and 2x2 blocks) for the saddle-point systems of conditionally
 * positive definite kernels with polynomials (MQ, TPS, PHS): half the flops
 * of LU, and factored in the caller's buffer when given one.  It reads the
 * upper triangle.
 *
 * When the matrix says it is such a saddle system with a definite kernel
 * block on the polynomials' null space (frond_matrix.nconstraint and
 * definite_sign, which the RBF fit sets), it factors by a null-space
 * Cholesky instead (saddle.h): OpenBLAS's dsytrf ran at 0.82 of dgetrf's
 * time at n = 4000 on the development machine, dpotrf at 0.52, so that only
 * the Cholesky gives the symmetric factorization its flop advantage.  When
 * rounding leaves the projected block indefinite (tiny c), the same frame
 * is factored by dsytrf.
 *
 * Given the matrix by rows (FROND_MATRIX_ROWS, as the RBF fit does), the
 * null-space Cholesky never holds the whole matrix: the projected block
 * goes into rectangular full packed storage as the rows are generated
 * (saddle_rfp.c), about half the memory of lu, which needs all N^2
 * entries.  Other matrices given by rows are generated whole. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "dense.h"
#include "saddle.h"

typedef struct ldlt_state {
  int n;
  double *a;  /* n x n: D and the multipliers of U from dsytrf */
  int *ipiv;  /* n: the interchanges and block structure */
  double rcond;
  int two_by_two; /* 2x2 pivot blocks used */
  int framed;     /* 1: a holds the null-space frame M' (sd), factored by
                     Cholesky (sd.chol) or dsytrf */
  frond__saddle sd;
} ldlt_state;

static void ldlt_destroy(void *state)
{
  ldlt_state *s = state;
  if (!s) return;
  free(s->a);
  free(s->ipiv);
  frond__saddle_free(&s->sd);
  free(s);
}

static frond_status ldlt_analyze(void **state, const frond_matrix *A,
                                 const frond_solver_options *opts, frond_error *err)
{
  (void)opts;
  int n;
  frond_status st = frond__dense_order(A, "ldlt", &n, err);
  if (st < 0) return st;
  ldlt_state *s = calloc(1, sizeof *s);
  if (s) s->ipiv = frond__malloc_array(n, sizeof *s->ipiv);
  if (!s || !s->ipiv) {
    ldlt_destroy(s);
    return frond__fail(err, FROND_ERR_NOMEM, "ldlt: cannot allocate pivots for n = %d", n);
  }
  s->n = n;
  *state = s;
  return FROND_OK;
}

static frond_status ldlt_solve(void *state, frond_index nrhs, double *B, frond_index ldb,
                               frond_error *err);

/* The condition estimate's solves (the matrix is symmetric). */
static frond_status rcond_solve(void *ctx, double *x, int transpose, frond_error *err)
{
  (void)transpose;
  ldlt_state *s = ctx;
  return ldlt_solve(s, 1, x, s->n, err);
}

/* A marked definite saddle matrix (the null-space Cholesky applies). */
static int definite_saddle(const frond_matrix *A, int n)
{
  return A->definite_sign != 0 && A->nconstraint >= 0 && A->nconstraint <= n / 2;
}

static frond_status ldlt_numeric(void *state, const frond_matrix *A, frond_error *err)
{
  ldlt_state *s = state;
  int n = s->n, info = 0, lwork = -1, try_chol = 1;
  double anorm = 0;
  frond_status st;
  s->framed = 0;
  s->two_by_two = 0;
  if (A->format == FROND_MATRIX_ROWS && definite_saddle(A, n)) {
    /* half the memory: the rows go straight into a packed Cholesky */
    free(s->a);
    s->a = NULL;
    st = frond__saddle_factor_rows(&s->sd, A, (int)A->nconstraint, A->definite_sign, &anorm,
                                   err);
    if (st < 0) return st;
    s->framed = 1;
    if (s->sd.chol) return frond__rcond_estimate(n, anorm, rcond_solve, s, &s->rcond, err);
    try_chol = 0; /* indefinite: Bunch-Kaufman on the whole matrix, in the frame */
  }
  st = frond__dense_values(A, "ldlt", &n, &s->a, NULL, err);
  if (st < 0) return st;
  double *work = frond__malloc_array(2 * (frond_index)n, sizeof *work);
  int *iwork = frond__malloc_array(n, sizeof *iwork);
  if (!work || !iwork) {
    st = frond__fail(err, FROND_ERR_NOMEM, "ldlt: cannot allocate workspace for n = %d", n);
    goto done;
  }
  /* the condition estimate needs the norm of the original matrix: take it
   * before the factorization overwrites it */
  anorm = dlansy_("1", "U", &n, s->a, &n, work, 1, 1);
  if (definite_saddle(A, n)) {
    st = frond__saddle_factor(&s->sd, n, (int)A->nconstraint, A->definite_sign, s->a, try_chol,
                              err);
    if (st < 0) goto done;
    s->framed = 1;
    if (s->sd.chol) {
      st = frond__rcond_estimate(n, anorm, rcond_solve, s, &s->rcond, err);
      goto done;
    }
  } else {
    frond__saddle_free(&s->sd);
  }
  double q = 0;
  dsytrf_("U", &n, s->a, &n, s->ipiv, &q, &lwork, &info, 1);
  lwork = info == 0 && q >= 1 && q < (double)INT_MAX ? (int)q : n;
  free(work);
  work = frond__malloc_array(lwork > 2 * n ? lwork : 2 * n, sizeof *work); /* dsycon: 2n */
  if (!work) {
    st = frond__fail(err, FROND_ERR_NOMEM, "ldlt: cannot allocate workspace for n = %d", n);
    goto done;
  }
  dsytrf_("U", &n, s->a, &n, s->ipiv, work, &lwork, &info, 1);
  if (info < 0) {
    st = frond__fail(err, FROND_ERR_LAPACK, "ldlt: dsytrf: argument %d is invalid", -info);
    goto done;
  }
  if (info > 0) {
    st = frond__fail(err, FROND_ERR_SINGULAR, "ldlt: matrix is singular: D(%d,%d) = 0", info,
                     info);
    goto done;
  }
  for (int i = 0; i < n; i++) s->two_by_two += s->ipiv[i] < 0;
  s->two_by_two /= 2;
  if (s->framed) { /* the frame's norm is not the matrix's: estimate through the solves */
    st = frond__rcond_estimate(n, anorm, rcond_solve, s, &s->rcond, err);
    goto done;
  }
  dsycon_("U", &n, s->a, &n, s->ipiv, &anorm, &s->rcond, work, iwork, &info, 1);
  if (info < 0)
    st = frond__fail(err, FROND_ERR_LAPACK, "ldlt: dsycon: argument %d is invalid", -info);
done:
  free(work);
  free(iwork);
  return st;
}

static frond_status ldlt_solve(void *state, frond_index nrhs, double *B, frond_index ldb,
                               frond_error *err)
{
  ldlt_state *s = state;
  int nr, lb, info = 0;
  frond_status st = frond__dense_rhs(s->n, nrhs, B, ldb, "ldlt", &nr, &lb, err);
  if (st < 0 || nr == 0) return st;
  if (s->framed && (st = frond__saddle_to_frame(&s->sd, nr, B, lb, 0, err)) < 0) return st;
  if (s->framed && s->sd.chol) {
    st = frond__saddle_solve_chol(&s->sd, nr, B, lb, err);
  } else {
    dsytrs_("U", &s->n, &nr, s->a, &s->n, s->ipiv, B, &lb, &info, 1);
    if (info != 0)
      return frond__fail(err, FROND_ERR_LAPACK, "ldlt: dsytrs: argument %d is invalid", -info);
  }
  if (st >= 0 && s->framed) st = frond__saddle_to_frame(&s->sd, nr, B, lb, 1, err);
  return st;
}

/* dsytri2 on a copy (it writes the inverse's upper triangle in place). */
static frond_status ldlt_inverse_diag(void *state, double *d, frond_error *err)
{
  ldlt_state *s = state;
  if (s->framed && s->sd.chol) return frond__saddle_inverse_diag_chol(&s->sd, d, err);
  int n = s->n, lwork = -1, info = 0;
  frond_index nn = n;
  double q = 0;
  double *inv = frond__malloc_array(nn * nn, sizeof *inv);
  if (!inv) return frond__fail(err, FROND_ERR_NOMEM, "ldlt: cannot allocate the inverse");
  memcpy(inv, s->a, sizeof(double) * (size_t)(nn * nn));
  dsytri2_("U", &n, inv, &n, s->ipiv, &q, &lwork, &info, 1);
  lwork = info == 0 && q >= 1 && q < (double)INT_MAX ? (int)q : 3 * n + 64 * 67;
  double *work = frond__malloc_array(lwork, sizeof *work);
  if (!work) {
    free(inv);
    return frond__fail(err, FROND_ERR_NOMEM, "ldlt: cannot allocate workspace");
  }
  dsytri2_("U", &n, inv, &n, s->ipiv, work, &lwork, &info, 1);
  frond_status st = FROND_OK;
  if (info < 0) st = frond__fail(err, FROND_ERR_LAPACK, "ldlt: dsytri2: argument %d is invalid", -info);
  else if (info > 0)
    st = frond__fail(err, FROND_ERR_SINGULAR, "ldlt: matrix is singular: D(%d,%d) = 0", info,
                     info);
  else if (s->framed) {
    for (frond_index j = 0; j < nn; j++) /* the lower triangle too */
      for (frond_index i = j + 1; i < nn; i++) inv[i + j * nn] = inv[j + i * nn];
    st = frond__saddle_inverse_diag_of(&s->sd, inv, d, err);
  } else
    for (frond_index i = 0; i < nn; i++) d[i] = inv[i + i * nn];
  free(work);
  free(inv);
  return st;
}

static void ldlt_info(const void *state, frond_factor_info *info)
{
  const ldlt_state *s = state;
  double n = s->n;
  info->rank = s->n;
  info->rcond = s->rcond;
  info->nnz_factor = (frond_index)s->n * (s->n + 1) / 2;
  if (s->framed && s->sd.chol) {
    double k = s->sd.n - s->sd.m;
    info->flops = k * k * k / 3.0;
    info->nnz_factor = (frond_index)(k * (k + 1) / 2) + (frond_index)s->sd.m * s->sd.n;
    snprintf(info->method, sizeof info->method,
             "null-space Cholesky (LAPACK dgeqrf of %d constraints, %s of order %d)", s->sd.m,
             s->sd.rfp ? "dpftrf in packed storage" : "dpotrf", s->sd.n - s->sd.m);
  } else {
    info->flops = n * n * n / 3.0;
    snprintf(info->method, sizeof info->method, "LAPACK dsytrf%s, %d 2x2 pivots",
             s->framed ? " (null-space frame: projected block indefinite)" : "",
             s->two_by_two);
  }
}

static const frond_solver ldlt_solver = {
  .name = "ldlt",
  .description = "dense symmetric-indefinite LDL^T (LAPACK dsytrf), half lu's work",
  .flags = FROND_SOLVER_DENSE | FROND_SOLVER_ROWS | FROND_SOLVER_NEEDS_SYMMETRIC |
           FROND_SOLVER_TAKES_BUFFER,
  .analyze = ldlt_analyze,
  .numeric = ldlt_numeric,
  .solve = ldlt_solve,
  .inverse_diag = ldlt_inverse_diag,
  .info = ldlt_info,
  .destroy = ldlt_destroy,
};

const frond_solver *const frond_solver_ldlt = &ldlt_solver;
