/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Dense Cholesky A = L L^T (LAPACK dpotrf, lower triangle): half the work
 * of LU for the symmetric positive definite systems of positive definite
 * kernels (Gaussian, IMQ, Wendland).  Reads only the lower triangle. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "dense.h"

typedef struct chol_state {
  int n;
  double *l; /* n x n; the lower triangle holds L */
  double rcond;
} chol_state;

static void chol_destroy(void *state)
{
  chol_state *s = state;
  if (!s) return;
  free(s->l);
  free(s);
}

static frond_status chol_analyze(void **state, const frond_matrix *A,
                                 const frond_solver_options *opts, frond_error *err)
{
  (void)opts;
  int n;
  frond_status st = frond__dense_order(A, "cholesky", &n, err);
  if (st < 0) return st;
  chol_state *s = calloc(1, sizeof *s);
  if (!s) return frond__fail(err, FROND_ERR_NOMEM, "cholesky: out of memory");
  s->n = n;
  *state = s;
  return FROND_OK;
}

static frond_status chol_numeric(void *state, const frond_matrix *A, frond_error *err)
{
  chol_state *s = state;
  int n = s->n, info = 0;
  frond_status st = frond__dense_values(A, "cholesky", &n, &s->l, NULL, err);
  if (st < 0) return st;
  int *iwork = frond__malloc_array(n, sizeof *iwork);
  double *work = frond__malloc_array(3 * (frond_index)n, sizeof *work);
  if (!iwork || !work) {
    st = frond__fail(err, FROND_ERR_NOMEM, "cholesky: cannot allocate workspace for n = %d", n);
    goto done;
  }
  /* The 1-norm of the symmetric matrix from the triangle dpotrf reads, before it is overwritten. */
  double anorm = dlansy_("1", "L", &n, s->l, &n, work, 1, 1);
  dpotrf_("L", &n, s->l, &n, &info, 1);
  if (info < 0) {
    st = frond__fail(err, FROND_ERR_LAPACK, "cholesky: dpotrf: argument %d is invalid", -info);
    goto done;
  }
  if (info > 0) {
    st = frond__fail(err, FROND_ERR_NOT_POSDEF, "cholesky: not positive definite: leading minor %d",
                     info);
    goto done;
  }
  dpocon_("L", &n, s->l, &n, &anorm, &s->rcond, work, iwork, &info, 1);
  if (info < 0)
    st = frond__fail(err, FROND_ERR_LAPACK, "cholesky: dpocon: argument %d is invalid", -info);
done:
  free(work);
  free(iwork);
  return st;
}

static frond_status chol_solve(void *state, frond_index nrhs, double *B, frond_index ldb,
                               frond_error *err)
{
  chol_state *s = state;
  int nr, lb, info = 0;
  frond_status st = frond__dense_rhs(s->n, nrhs, B, ldb, "cholesky", &nr, &lb, err);
  if (st < 0 || nr == 0) return st;
  dpotrs_("L", &s->n, &nr, s->l, &s->n, B, &lb, &info, 1);
  if (info != 0)
    return frond__fail(err, FROND_ERR_LAPACK, "cholesky: dpotrs: argument %d is invalid", -info);
  return FROND_OK;
}

/* A^-1 = L^-T L^-1, so (A^-1)_ii is the squared norm of column i of L^-1.
 * dtrtri alone (n^3/3 flops) therefore suffices; dpotri would add dlauum's
 * n^3/3 to form the whole inverse, only to read its diagonal. */
static frond_status chol_inverse_diag(void *state, double *d, frond_error *err)
{
  chol_state *s = state;
  int n = s->n, info = 0;
  frond_index nn = n;
  double *li = frond__malloc_array(nn * nn, sizeof *li);
  if (!li)
    return frond__fail(err, FROND_ERR_NOMEM, "cholesky: cannot allocate the inverse for n = %d",
                       n);
  memcpy(li, s->l, (size_t)(nn * nn) * sizeof *li);
  dtrtri_("L", "N", &n, li, &n, &info, 1, 1);
  frond_status st = FROND_OK;
  if (info < 0) {
    st = frond__fail(err, FROND_ERR_LAPACK, "cholesky: dtrtri: argument %d is invalid", -info);
  } else if (info > 0) {
    st = frond__fail(err, FROND_ERR_NOT_POSDEF, "cholesky: not positive definite: L(%d,%d) = 0",
                     info, info);
  } else {
    for (frond_index i = 0; i < nn; i++) {
      const double *col = li + i * nn;
      double sum = 0;
      for (frond_index k = i; k < nn; k++) sum += col[k] * col[k];
      d[i] = sum;
    }
  }
  free(li);
  return st;
}

static void chol_info(const void *state, frond_factor_info *info)
{
  const chol_state *s = state;
  double n = s->n;
  info->rank = s->n;
  info->rcond = s->rcond;
  info->nnz_factor = (frond_index)s->n * (s->n + 1) / 2;
  info->flops = n * n * n / 3.0;
  snprintf(info->method, sizeof info->method, "LAPACK dpotrf");
}

static const frond_solver chol_solver = {
  .name = "cholesky",
  .description = "dense Cholesky (LAPACK dpotrf), SPD systems",
  .flags = FROND_SOLVER_DENSE | FROND_SOLVER_NEEDS_SYMMETRIC | FROND_SOLVER_NEEDS_SPD |
           FROND_SOLVER_TAKES_BUFFER,
  .analyze = chol_analyze,
  .numeric = chol_numeric,
  .solve = chol_solve,
  .inverse_diag = chol_inverse_diag,
  .info = chol_info,
  .destroy = chol_destroy,
};

const frond_solver *const frond_solver_cholesky = &chol_solver;
