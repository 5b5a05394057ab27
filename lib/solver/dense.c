/* Helpers of the dense back ends: taking a matrix's values, checking
 * right-hand sides. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "dense.h"

frond_status frond__dense_order(const frond_matrix *A, const char *who, int *n, frond_error *err)
{
  *n = 0;
  if (!A) return frond__fail(err, FROND_ERR_INVALID, "%s: matrix is NULL", who);
  if (A->format != FROND_MATRIX_DENSE)
    return frond__fail(err, FROND_ERR_UNSUPPORTED, "%s: takes a dense matrix only", who);
  if (A->n < 1)
    return frond__fail(err, FROND_ERR_INVALID, "%s: matrix order n = %lld, must be at least 1",
                       who, (long long)A->n);
  if (!frond__fits_int(A->n))
    return frond__fail(err, FROND_ERR_RANGE, "%s: n = %lld exceeds LAPACK's int range", who,
                       (long long)A->n);
  *n = (int)A->n;
  return FROND_OK;
}

/* The first non-finite entry of the n x n block at a (leading dimension
 * lda), as a message; 0 when there is none. */
static int find_nonfinite(const double *a, frond_index n, frond_index lda, frond_index *ri,
                          frond_index *rj, double *v)
{
  for (frond_index j = 0; j < n; j++) {
    const double *col = a + j * lda;
    double acc = 0;
    for (frond_index i = 0; i < n; i++) acc += col[i] * 0.0; /* NaN or Inf make acc NaN */
    if (acc == 0) continue;
    for (frond_index i = 0; i < n; i++)
      if (!isfinite(col[i])) {
        *ri = i;
        *rj = j;
        *v = col[i];
        return 1;
      }
  }
  return 0;
}

frond_status frond__dense_values(const frond_matrix *A, const char *who, int *n, double **buf,
                                 frond_error *err)
{
  double *owned = A ? A->owned : NULL;
  frond_status st = FROND_OK;
  int order = 0;
  if ((st = frond__dense_order(A, who, &order, err)) < 0) goto fail;
  if (*n != 0 && *n != order) {
    st = frond__fail(err, FROND_ERR_INVALID, "%s: matrix order %d differs from the analysed %d",
                     who, order, *n);
    goto fail;
  }
  if (owned && (owned != A->a || A->lda != A->n)) {
    st = frond__fail(err, FROND_ERR_INVALID,
                     "%s: an owned buffer must be the matrix itself with lda = n", who);
    goto fail;
  }
  if (!owned && !A->a) {
    st = frond__fail(err, FROND_ERR_INVALID, "%s: matrix entries are NULL", who);
    goto fail;
  }
  if (A->lda < A->n) {
    st = frond__fail(err, FROND_ERR_INVALID, "%s: lda = %lld is less than n = %lld", who,
                     (long long)A->lda, (long long)A->n);
    goto fail;
  }
  frond_index ri, rj;
  double v;
  if (find_nonfinite(A->a, A->n, A->lda, &ri, &rj, &v)) {
    st = frond__fail(err, FROND_ERR_INVALID, "%s: matrix entry A(%lld,%lld) = %g is not finite",
                     who, (long long)ri + 1, (long long)rj + 1, v);
    goto fail;
  }
  *n = order;
  frond_index nn = order;
  if (owned) {
    if (*buf != owned) free(*buf);
    *buf = owned;
    return FROND_OK;
  }
  if (!*buf) *buf = frond__malloc_array(nn * nn, sizeof(double));
  if (!*buf)
    return frond__fail(err, FROND_ERR_NOMEM, "%s: cannot allocate a %lld x %lld copy", who,
                       (long long)nn, (long long)nn);
  for (frond_index j = 0; j < nn; j++)
    memcpy(*buf + j * nn, A->a + j * A->lda, sizeof(double) * (size_t)nn);
  return FROND_OK;

fail:
  free(owned);
  return st;
}

frond_status frond__dense_rhs(int n, frond_index nrhs, const double *B, frond_index ldb,
                              const char *who, int *nrhs_out, int *ldb_out, frond_error *err)
{
  *nrhs_out = 0;
  *ldb_out = 1;
  if (nrhs < 0)
    return frond__fail(err, FROND_ERR_INVALID, "%s: nrhs = %lld is negative", who,
                       (long long)nrhs);
  if (nrhs == 0) return FROND_OK;
  if (!B) return frond__fail(err, FROND_ERR_INVALID, "%s: right-hand sides are NULL", who);
  if (ldb < n)
    return frond__fail(err, FROND_ERR_INVALID, "%s: ldb = %lld is less than n = %d", who,
                       (long long)ldb, n);
  if (!frond__fits_int(nrhs) || !frond__fits_int(ldb))
    return frond__fail(err, FROND_ERR_RANGE, "%s: nrhs = %lld or ldb = %lld exceeds LAPACK's int",
                       who, (long long)nrhs, (long long)ldb);
  *nrhs_out = (int)nrhs;
  *ldb_out = (int)ldb;
  return FROND_OK;
}
