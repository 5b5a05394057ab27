/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Checks and norms of compressed-sparse-column matrices, shared by the
 * sparse back ends. */
#include <math.h>
#include <stdlib.h>

#include "../core/internal.h"
#include "solver_impl.h"

frond_status frond__check_csc(const frond_matrix *A, const char *who, frond_error *err)
{
  if (!A->colptr || !A->rowind || (!A->values && A->colptr[A->n] > 0))
    return frond__fail(err, FROND_ERR_INVALID, "%s: CSC arrays colptr/rowind/values are NULL",
                       who);
  if (A->colptr[0] != 0)
    return frond__fail(err, FROND_ERR_INVALID, "%s: CSC colptr[0] = %lld, must be 0", who,
                       (long long)A->colptr[0]);
  for (frond_index j = 0; j < A->n; j++) {
    if (A->colptr[j + 1] < A->colptr[j])
      return frond__fail(err, FROND_ERR_INVALID, "%s: CSC colptr decreases at column %lld", who,
                         (long long)j);
    frond_index prev = -1;
    for (frond_index p = A->colptr[j]; p < A->colptr[j + 1]; p++) {
      frond_index i = A->rowind[p];
      if (i < 0 || i >= A->n)
        return frond__fail(err, FROND_ERR_INVALID,
                           "%s: CSC row index %lld out of range in column %lld", who,
                           (long long)i, (long long)j);
      if (i <= prev)
        return frond__fail(err, FROND_ERR_INVALID,
                           "%s: CSC rows not ascending (or repeated) in column %lld", who,
                           (long long)j);
      if ((A->triangle == FROND_TRIANGLE_LOWER && i < j) ||
          (A->triangle == FROND_TRIANGLE_UPPER && i > j))
        return frond__fail(err, FROND_ERR_INVALID,
                           "%s: entry (%lld, %lld) lies outside the stored triangle", who,
                           (long long)i, (long long)j);
      if (!isfinite(A->values[p]))
        return frond__fail(err, FROND_ERR_INVALID, "%s: entry (%lld, %lld) = %g is not finite",
                           who, (long long)i, (long long)j, A->values[p]);
      prev = i;
    }
  }
  return FROND_OK;
}

double frond__csc_norm1(const frond_matrix *A, double *work)
{
  /* column sums of |a|; for one stored triangle each off-diagonal entry
   * also counts in the mirrored column (its row) */
  for (frond_index j = 0; j < A->n; j++) work[j] = 0;
  for (frond_index j = 0; j < A->n; j++)
    for (frond_index p = A->colptr[j]; p < A->colptr[j + 1]; p++) {
      double v = fabs(A->values[p]);
      work[j] += v;
      if (A->triangle != FROND_TRIANGLE_BOTH && A->rowind[p] != j) work[A->rowind[p]] += v;
    }
  double m = 0;
  for (frond_index j = 0; j < A->n; j++) m = fmax(m, work[j]);
  return m;
}
