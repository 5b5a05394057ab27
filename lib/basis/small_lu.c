/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* LU with partial pivoting for the small dense systems that many OpenMP
 * threads solve at once (pu-rbf's patches, up to a few hundred unknowns).
 * Written here rather than called from LAPACK: Debian's default OpenBLAS
 * is built with pthreads, and dgetrf/dgetrs called from several OpenMP
 * threads at once contend for its thread pool (the RBF-FD stencils ran
 * 8x slower that way); at these sizes a plain loop is as fast as a
 * single-threaded dgetrf.  Row-major, in place. */
#include <math.h>

#include "basis.h"

int frond__small_lu(int n, double *A, int *piv)
{
  for (int k = 0; k < n; k++) {
    int p = k;
    double best = fabs(A[k * n + k]);
    for (int i = k + 1; i < n; i++)
      if (fabs(A[i * n + k]) > best) best = fabs(A[i * n + k]), p = i;
    piv[k] = p;
    if (!(best > 0)) return -1;
    if (p != k)
      for (int j = 0; j < n; j++) {
        double t = A[k * n + j];
        A[k * n + j] = A[p * n + j];
        A[p * n + j] = t;
      }
    const double inv = 1.0 / A[k * n + k];
    for (int i = k + 1; i < n; i++) {
      double l = A[i * n + k] *= inv;
      if (l == 0) continue;
      double *ri = A + i * n, *rk = A + k * n;
      for (int j = k + 1; j < n; j++) ri[j] -= l * rk[j];
    }
  }
  return 0;
}

void frond__small_lu_solve(int n, const double *LU, const int *piv, double *b)
{
  /* the interchanges first: the factor swapped whole rows, multipliers too */
  for (int k = 0; k < n; k++)
    if (piv[k] != k) {
      double t = b[k];
      b[k] = b[piv[k]];
      b[piv[k]] = t;
    }
  for (int i = 1; i < n; i++) {
    double s = b[i];
    for (int j = 0; j < i; j++) s -= LU[i * n + j] * b[j];
    b[i] = s;
  }
  for (int k = n - 1; k >= 0; k--) {
    double s = b[k];
    for (int j = k + 1; j < n; j++) s -= LU[k * n + j] * b[j];
    b[k] = s / LU[k * n + k];
  }
}
