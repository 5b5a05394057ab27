/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Dense assembly of the augmented RBF system [A P; P^T 0]. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "basis.h"
#include "frond/rbf.h"

/* Column j of the kernel block: squared distances into r2, kernel values into
 * out (which may be r2).  0 when a value is not finite (an overflowing c),
 * checked while the column is in cache. */
static int assemble_column(const frond_kernel *k, double c, frond_index n, const double *xy,
                           frond_index j, double *r2, double *out)
{
  double xj = xy[2 * j], yj = xy[2 * j + 1];
  for (frond_index i = 0; i < n; i++) {
    double dx = xy[2 * i] - xj, dy = xy[2 * i + 1] - yj;
    r2[i] = dx * dx + dy * dy;
  }
  k->phi_block(n, r2, c, out);
  double acc = 0;
  for (frond_index i = 0; i < n; i++) acc += out[i] * 0.0; /* NaN or Inf make acc NaN */
  return acc == 0;
}

static frond_status nonfinite(const frond_kernel *k, double c, frond_error *err)
{
  return k->uses_c ? frond__fail(err, FROND_ERR_INVALID,
                                 "kernel %s gives a non-finite matrix entry at c = %g", k->name, c)
                   : frond__fail(err, FROND_ERR_INVALID,
                                 "kernel %s gives a non-finite matrix entry", k->name);
}

frond_status frond__assemble(const frond_kernel *k, double c, frond_index n, const double *xy,
                             int degree, const frond__frame *f, double *M, frond_index ld,
                             frond_error *err)
{
  int np = frond_poly_count(degree);
  int nomem = 0, bad = 0;
  /* Column by column: squared distances, then one vectorisable kernel call,
   * then the polynomial rows of that column, so that each column is
   * touched once while it is in cache.  Small systems (the local patches,
   * thousands of them) stay out of OpenMP altogether: even a region with a
   * false if() costs futex calls. */
  if (n < 256) {
    for (frond_index j = 0; j < n; j++)
      bad |= !assemble_column(k, c, n, xy, j, M + j * ld, M + j * ld);
  } else {
#pragma omp parallel reduction(| : nomem, bad)
    {
      double *col = frond__malloc_array(n, sizeof(double));
      if (!col) nomem = 1;
#pragma omp for schedule(static)
      for (frond_index j = 0; j < n; j++)
        if (col) bad |= !assemble_column(k, c, n, xy, j, col, M + j * ld);
      free(col);
    }
  }
  if (nomem)
    return frond__fail(err, FROND_ERR_NOMEM, "out of memory assembling %lld sites",
                       (long long)n);
  if (np > 0) {
    double p[FROND__POLY_MAX];
    for (frond_index i = 0; i < n; i++) {
      frond__poly_eval(degree, (xy[2 * i] - f->cx) / f->scale,
                       (xy[2 * i + 1] - f->cy) / f->scale, p, NULL, NULL, NULL);
      for (int a = 0; a < np; a++) {
        M[i + (n + a) * ld] = p[a];
        M[(n + a) + i * ld] = p[a];
      }
    }
    for (int a = 0; a < np; a++)
      for (int b = 0; b < np; b++) M[(n + a) + (n + b) * ld] = 0.0;
  }
  return bad ? nonfinite(k, c, err) : FROND_OK;
}

frond_status frond__kernel_range_check(const frond_kernel *k, double c, frond_index n,
                                       const double *xy, frond_error *err)
{
  double b[4];
  frond__bbox(n, xy, b);
  double dx = b[1] - b[0], dy = b[3] - b[2], r2[2] = {0, dx * dx + dy * dy}, phi[2];
  k->phi_block(2, r2, c, phi);
  return isfinite(phi[0]) && isfinite(phi[1]) ? FROND_OK : nonfinite(k, c, err);
}

void frond__rhs(frond_index n, int npoly, int nvalues, const double *values, double *B)
{
  frond_index N = n + npoly;
  for (int s = 0; s < nvalues; s++) {
    memcpy(B + s * N, values + s * n, sizeof(double) * (size_t)n);
    for (int a = 0; a < npoly; a++) B[s * N + n + a] = 0.0;
  }
}
