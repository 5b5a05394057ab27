/* Dense LU with partial pivoting (LAPACK dgetrf), the general-purpose back
 * end: any nonsingular matrix, symmetric or not. */
#include <stdlib.h>
#include <string.h>

#include "core/internal.h"
#include "solver/lapack.h"

typedef struct lu_state {
  int n;
  double *lu;  /* n x n, L and U from dgetrf */
  int *ipiv;   /* n */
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

static frond_status lu_factor(void **state, const frond_matrix *A, const frond_solver_options *opts,
                              frond_error *err)
{
  (void)opts; /* lu has no tunables; the warning threshold is applied by frond_factor_create */
  if (!state) return frond__fail(err, FROND_ERR_INVALID, "lu: state is NULL");
  *state = NULL;

  int n, info = 0;
  double *a = NULL;
  frond_status st = frond__dense_copy(A, "lu", &a, &n, err);
  if (st < 0) return st;

  lu_state *s = calloc(1, sizeof *s);
  int *iwork = frond__malloc_array(n, sizeof *iwork);
  double *work = frond__malloc_array(4 * (frond_index)n, sizeof *work);
  if (s) s->ipiv = frond__malloc_array(n, sizeof *s->ipiv);
  if (!s || !s->ipiv || !iwork || !work) {
    st = frond__fail(err, FROND_ERR_NOMEM, "lu: cannot allocate workspace for n = %d", n);
    goto fail;
  }
  s->n = n;
  s->lu = a;
  a = NULL;

  /* dgecon needs the norm of the original matrix, so take it before dgetrf overwrites it. */
  double anorm = dlange_("1", &n, &n, s->lu, &n, work, 1);
  dgetrf_(&n, &n, s->lu, &n, s->ipiv, &info);
  if (info < 0) {
    st = frond__fail(err, FROND_ERR_LAPACK, "lu: dgetrf: argument %d is invalid", -info);
    goto fail;
  }
  if (info > 0) {
    st = frond__fail(err, FROND_ERR_SINGULAR, "lu: matrix is singular: U(%d,%d) = 0", info, info);
    goto fail;
  }
  dgecon_("1", &n, s->lu, &n, &anorm, &s->rcond, work, iwork, &info, 1);
  if (info < 0) {
    st = frond__fail(err, FROND_ERR_LAPACK, "lu: dgecon: argument %d is invalid", -info);
    goto fail;
  }
  free(work);
  free(iwork);
  *state = s;
  return FROND_OK;

fail:
  free(a);
  free(work);
  free(iwork);
  lu_destroy(s);
  return st;
}

static frond_status lu_solve(void *state, frond_index nrhs, double *B, frond_index ldb,
                             frond_error *err)
{
  lu_state *s = state;
  int nr, lb, info = 0;
  if (!s) return frond__fail(err, FROND_ERR_INVALID, "lu: state is NULL");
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
  if (!s || !d) return frond__fail(err, FROND_ERR_INVALID, "lu: state or d is NULL");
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

static frond_index lu_rank(const void *state)
{
  const lu_state *s = state;
  return s ? s->n : 0;
}

static double lu_rcond(const void *state)
{
  const lu_state *s = state;
  return s ? s->rcond : 0.0;
}

static const frond_solver lu_solver = {
  .name = "lu",
  .description = "dense LU with partial pivoting (LAPACK dgetrf); any nonsingular matrix",
  .flags = FROND_SOLVER_DENSE,
  .factor = lu_factor,
  .solve = lu_solve,
  .inverse_diag = lu_inverse_diag,
  .rank = lu_rank,
  .rcond = lu_rcond,
  .destroy = lu_destroy,
};

const frond_solver *const frond_solver_lu = &lu_solver;
