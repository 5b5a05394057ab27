/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* A condition estimate for any back end that can solve: Hager's method as
 * refined by Higham (LAPACK dlacn2), which estimates ||A^-1||_1 from a few
 * solves with A and A^T.  The sparse back ends use it because their own
 * figures are cruder: CHOLMOD's rcond is the ratio of the extreme diagonal
 * entries of L, UMFPACK's that of U. */
#include <math.h>
#include <stdlib.h>

#include "../core/blas.h"
#include "../core/internal.h"
#include "solver_impl.h"

frond_status frond__rcond_estimate(frond_index n, double anorm, frond__solve_fn solve, void *ctx,
                                   double *rcond, frond_error *err)
{
  *rcond = NAN;
  if (!frond__fits_int(n))
    return frond__fail(err, FROND_ERR_RANGE, "rcond: n = %lld exceeds LAPACK's int range",
                       (long long)n);
  if (!(anorm > 0)) {
    *rcond = 0;
    return FROND_OK;
  }
  int nn = (int)n, kase = 0, isave[3] = {0, 0, 0};
  double est = 0;
  double *v = frond__malloc_array(n, sizeof(double)), *x = frond__malloc_array(n, sizeof(double));
  int *isgn = frond__malloc_array(n, sizeof(int));
  frond_status st = FROND_OK;
  if (!v || !x || !isgn) st = frond__fail(err, FROND_ERR_NOMEM, "rcond: out of memory");
  /* dlacn2 asks for at most five products; the bound guards a broken solve */
  for (int round = 0; st >= 0 && round < 12; round++) {
    dlacn2_(&nn, v, x, isgn, &est, &kase, isave);
    if (kase == 0) break;
    st = solve(ctx, x, kase == 2, err);
    for (frond_index i = 0; st >= 0 && i < n; i++)
      if (!isfinite(x[i])) {
        est = INFINITY;
        kase = 0;
        break;
      }
    if (kase == 0) break;
  }
  free(v);
  free(x);
  free(isgn);
  if (st < 0) return st;
  *rcond = isfinite(est) && est > 0 ? 1.0 / (anorm * est) : 0.0;
  return FROND_OK;
}
