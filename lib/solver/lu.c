/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Dense LU with partial pivoting (LAPACK dgetrf), the general-purpose back
 * end: any nonsingular matrix, symmetric or not.  It factors in the caller's
 * buffer when given one, so that a fit's peak is one n x n array. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "dense.h"

typedef struct lu_state {
  int n;
  double *lu; /* n x n, L and U from dgetrf */
  int *ipiv;  /* n */
  double rcond;
} lu_state;

static void lu_destroy(void *state)
{
  lu_state *s = state;
  if (!s) return;
  free(s->lu);
  free(s->ipiv);
  free(s);
}

static frond_status lu_analyze(void **state, const frond_matrix *A,
                               const frond_solver_options *opts, frond_error *err)
{
  (void)opts; /* lu has no tunables; the warning threshold is applied by frond_factor_numeric */
  int n;
  frond_status st = frond__dense_order(A, "lu", &n, err);
  if (st < 0) return st;
  lu_state *s = calloc(1, sizeof *s);
  if (s) s->ipiv = frond__malloc_array(n, sizeof *s->ipiv);
  if (!s || !s->ipiv) {
    lu_destroy(s);
    return frond__fail(err, FROND_ERR_NOMEM, "lu: cannot allocate pivots for n = %d", n);
  }
  s->n = n;
  *state = s;
  return FROND_OK;
}

static frond_status lu_numeric(void *state, const frond_matrix *A, frond_error *err)
{
  lu_state *s = state;
  int n = s->n, info = 0;
  double anorm = 0;
  frond_status st = frond__dense_values(A, "lu", &n, &s->lu, &anorm, err);
  if (st < 0) return st;
  int *iwork = frond__malloc_array(n, sizeof *iwork);
  double *work = frond__malloc_array(4 * (frond_index)n, sizeof *work);
  if (!iwork || !work) {
    st = frond__fail(err, FROND_ERR_NOMEM, "lu: cannot allocate workspace for n = %d", n);
    goto done;
  }
  /* dgecon needs the norm of the original matrix: frond__dense_values took
   * it before dgetrf overwrites the matrix */
  dgetrf_(&n, &n, s->lu, &n, s->ipiv, &info);
  if (info < 0) {
    st = frond__fail(err, FROND_ERR_LAPACK, "lu: dgetrf: argument %d is invalid", -info);
    goto done;
  }
  if (info > 0) {
    st = frond__fail(err, FROND_ERR_SINGULAR, "lu: matrix is singular: U(%d,%d) = 0", info, info);
    goto done;
  }
  dgecon_("1", &n, s->lu, &n, &anorm, &s->rcond, work, iwork, &info, 1);
  if (info < 0)
    st = frond__fail(err, FROND_ERR_LAPACK, "lu: dgecon: argument %d is invalid", -info);
done:
  free(work);
  free(iwork);
  return st;
}

static frond_status lu_solve(void *state, frond_index nrhs, double *B, frond_index ldb,
                             frond_error *err)
{
  lu_state *s = state;
  int nr, lb, info = 0;
  frond_status st = frond__dense_rhs(s->n, nrhs, B, ldb, "lu", &nr, &lb, err);
  if (st < 0 || nr == 0) return st;
  dgetrs_("N", &s->n, &nr, s->lu, &s->n, s->ipiv, B, &lb, &info, 1);
  if (info != 0)
    return frond__fail(err, FROND_ERR_LAPACK, "lu: dgetrs: argument %d is invalid", -info);
  return FROND_OK;
}

/* dgetri on a copy: the factor stays usable for solves, and the n^2 copy
 * lives only for this call, which is rare (leave-one-out) next to solves. */
static frond_status lu_inverse_diag(void *state, double *d, frond_error *err)
{
  lu_state *s = state;
  int n = s->n, lwork = -1, info = 0;
  double query = 0;
  dgetri_(&n, s->lu, &n, s->ipiv, &query, &lwork, &info);
  if (info != 0 || !(query >= 1) || query > (double)INT_MAX) lwork = n;
  else lwork = (int)query;
  if (lwork < n) lwork = n;

  frond_index nn = n;
  double *inv = frond__malloc_array(nn * nn, sizeof *inv);
  double *work = frond__malloc_array(lwork, sizeof *work);
  if (!inv || !work) {
    free(inv);
    free(work);
    return frond__fail(err, FROND_ERR_NOMEM, "lu: cannot allocate the inverse for n = %d", n);
  }
  memcpy(inv, s->lu, (size_t)(nn * nn) * sizeof *inv);
  dgetri_(&n, inv, &n, s->ipiv, work, &lwork, &info);
  frond_status st = FROND_OK;
  if (info < 0) {
    st = frond__fail(err, FROND_ERR_LAPACK, "lu: dgetri: argument %d is invalid", -info);
  } else if (info > 0) {
    st = frond__fail(err, FROND_ERR_SINGULAR, "lu: matrix is singular: U(%d,%d) = 0", info, info);
  } else {
    for (frond_index i = 0; i < nn; i++) d[i] = inv[i + i * nn];
  }
  free(inv);
  free(work);
  return st;
}

static void lu_info(const void *state, frond_factor_info *info)
{
  const lu_state *s = state;
  double n = s->n;
  info->rank = s->n;
  info->rcond = s->rcond;
  info->nnz_factor = (frond_index)s->n * s->n;
  info->flops = 2.0 / 3.0 * n * n * n;
  snprintf(info->method, sizeof info->method, "LAPACK dgetrf");
}

static const frond_solver lu_solver = {
  .name = "lu",
  .description = "dense LU with partial pivoting (LAPACK dgetrf), nonsingular systems",
  .flags = FROND_SOLVER_DENSE | FROND_SOLVER_TAKES_BUFFER,
  .analyze = lu_analyze,
  .numeric = lu_numeric,
  .solve = lu_solve,
  .inverse_diag = lu_inverse_diag,
  .info = lu_info,
  .destroy = lu_destroy,
};

const frond_solver *const frond_solver_lu = &lu_solver;
