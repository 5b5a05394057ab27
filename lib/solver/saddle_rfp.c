/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The null-space Cholesky of a saddle matrix given by rows, in half the
 * memory of the dense path (saddle.h).
 *
 * The dense path holds M (N^2 doubles) and transforms it in place.  Here
 * the rows are generated once, in blocks: each block adds its part of
 * W = K V (V the explicit Householder vectors of P's QR, computed first
 * from the m constraint rows, which are P^T), and its entries of K's
 * trailing block K(m:n, m:n) go straight into the upper triangle of S in
 * LAPACK's rectangular full packed storage (k(k+1)/2 doubles, k = n - m).
 * Since Q^T K Q = K - V Z^T - Z V^T elementwise, S is then corrected by
 * two rank-m updates (dsfrk) and factored by dpftrf, which runs at
 * dpotrf's rate (both are blocked over BLAS 3).  The m rows M'(0:m, 0:n)
 * that the solves need are kept apart. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "dense.h"
#include "saddle.h"

/* S is the upper triangle of an order-k matrix in RFP storage with TRANSR
 * = 'N': the last k - k/2 columns stand whole in an array of leading
 * dimension k (odd k) or k + 1 (even), and the leading k/2 x k/2 triangle
 * is stored transposed below them. */

/* Rows per block of the pass: W's product and the scatter into S work on
 * a block while it is in cache. */
enum { BLOCK_ROWS = 64, CHUNK_ROWS = 8 };

/* Rows r0 .. r0 + nr - 1 into B (leading dimension ld), shared among
 * threads in chunks (the row generator may be called concurrently). */
static frond_status generate(const frond_matrix *A, frond_index r0, frond_index nr, double *B,
                             frond_index ld, frond_error *err)
{
  frond_status st = FROND_OK;
  frond_error first;
  frond_error_clear(&first);
#pragma omp parallel for schedule(static) if (nr * A->n > 65536)
  for (frond_index q = 0; q < nr; q += CHUNK_ROWS) {
    frond_error e;
    frond_index c = nr - q < CHUNK_ROWS ? nr - q : CHUNK_ROWS;
    frond_status s1 = frond__rows_block(A, r0 + q, c, B + q, ld, "ldlt", &e);
    if (s1 < 0) {
#pragma omp critical(frond_ldlt_rows)
      if (st >= 0) {
        st = s1;
        first = e;
      }
    }
  }
  if (st < 0 && err) *err = first;
  return st;
}

/* The first non-finite entry of a generated block (nr rows from r0, width
 * N, leading dimension ld) as the error. */
static frond_status nonfinite_entry(const double *B, frond_index nr, frond_index N,
                                    frond_index ld, frond_index r0, frond_error *err)
{
  for (frond_index j = 0; j < N; j++)
    for (frond_index q = 0; q < nr; q++)
      if (!isfinite(B[q + j * ld]))
        return frond__fail(err, FROND_ERR_INVALID,
                           "ldlt: matrix entry A(%lld,%lld) = %g is not finite",
                           (long long)(r0 + q) + 1, (long long)j + 1, B[q + j * ld]);
  return FROND_OK;
}

/* One generated block of rows r0 .. r0 + nr - 1, column by column (in
 * parallel, each column of the block contiguous): its magnitudes into the
 * column sums colsum (A's 1-norm is their largest, A being symmetric), and
 * its entries (i, j) with m <= i <= j < n, times sign, into S's upper
 * triangle (RFP, order k = n - m).  0 when an entry is not finite. */
static int absorb_block(const double *B, frond_index nr, frond_index ld, frond_index r0,
                        frond_index N, int n, int m, int sign, double *colsum, double *S)
{
  const int k = n - m, n1 = k / 2, n2 = k - n1, even = k % 2 == 0;
  const frond_index lds = even ? k + 1 : k, lo = r0 > m ? r0 : m;
  int bad = 0;
#pragma omp parallel for schedule(static) reduction(| : bad) if (nr * N > 65536)
  for (frond_index j = 0; j < N; j++) {
    const double *col = B + j * ld;
    double acc = 0;
    for (frond_index q = 0; q < nr; q++) acc += fabs(col[q]);
    colsum[j] += acc;
    if (!isfinite(acc)) bad = 1;
    if (j < lo || j >= n) continue;
    const frond_index hi = j < r0 + nr - 1 ? j : r0 + nr - 1, t = j - m;
    if (t >= n1) { /* a whole column of the array: entry (s, t) at s + (t - n1) lds */
      double *dst = S + (t - n1) * lds;
      for (frond_index i = lo; i <= hi; i++) dst[i - m] = sign * col[i - r0];
    } else { /* the transposed triangle: (s, t) at (n2 + even + t) + s lds */
      double *dst = S + (n2 + even + t);
      for (frond_index i = lo; i <= hi; i++) dst[(i - m) * lds] = sign * col[i - r0];
    }
  }
  return !bad;
}

/* S <- S - sign (V Z^T + Z V^T) over S's rows and columns, V and Z k x m
 * at leading dimension ld, as two symmetric rank-m updates:
 * v z^T + z v^T = ((v + z)(v + z)^T - (v - z)(v - z)^T) / 2, with each
 * column pair scaled to equal norms first (a v, z / a), so that neither
 * square swamps the difference. */
static frond_status correct_s(double *S, int k, int m, int sign, const double *V, const double *Z,
                              int ld, frond_error *err)
{
  if (k == 0 || m == 0) return FROND_OK;
  double *Pp = frond__malloc_array((frond_index)k * m, sizeof *Pp);
  double *Pm = frond__malloc_array((frond_index)k * m, sizeof *Pm);
  if (!Pp || !Pm) {
    free(Pp), free(Pm);
    return frond__fail(err, FROND_ERR_NOMEM, "ldlt: out of memory for the null-space frame");
  }
  for (int j = 0; j < m; j++) {
    const double *v = V + (size_t)j * ld, *z = Z + (size_t)j * ld;
    double nv = 0, nz = 0;
    for (int i = 0; i < k; i++) nv = fmax(nv, fabs(v[i])), nz = fmax(nz, fabs(z[i]));
    double a = nv > 0 && nz > 0 ? sqrt(nz / nv) : 1.0;
    for (int i = 0; i < k; i++) {
      double av = a * v[i], zb = z[i] / a;
      Pp[i + (size_t)j * k] = av + zb;
      Pm[i + (size_t)j * k] = av - zb;
    }
  }
  const double minus_half = -0.5 * sign, plus_half = 0.5 * sign, one = 1;
  dsfrk_("N", "U", "N", &k, &m, &minus_half, Pp, &k, &one, S, 1, 1, 1);
  dsfrk_("N", "U", "N", &k, &m, &plus_half, Pm, &k, &one, S, 1, 1, 1);
  free(Pp), free(Pm);
  return FROND_OK;
}

frond_status frond__saddle_factor_rows(frond__saddle *s, const frond_matrix *A, int m, int sign,
                                       double *anorm, frond_error *err)
{
  const int N = (int)A->n;
  if (m < 0 || m > N / 2 || (sign != 1 && sign != -1))
    return frond__fail(err, FROND_ERR_INVALID, "ldlt: %d constraints (sign %d) in order %d", m,
                       sign, N);
  const int n = N - m, k = n - m;
  const int mm = m > 0 ? m : 1;
  frond__saddle_free(s);
  s->N = N, s->n = n, s->m = m, s->sign = sign;
  const frond_index b = n < BLOCK_ROWS ? (n > 0 ? n : 1) : BLOCK_ROWS;
  double *P = frond__malloc_array((frond_index)n * mm, sizeof *P);
  double *V = frond__malloc_array((frond_index)n * mm, sizeof *V);
  double *W = frond__malloc_array((frond_index)n * mm, sizeof *W);
  double *B = frond__malloc_array((b > m ? b : m) * N, sizeof *B);
  double *colsum = frond__calloc_array(N, sizeof *colsum);
  s->own_top = frond__malloc_array((frond_index)mm * n, sizeof *s->own_top);
  s->S = k > 0 ? frond__malloc_array((frond_index)k * (k + 1) / 2, sizeof *s->S) : NULL;
  s->rfp = 1; /* S is owned from here on */
  frond_status st = FROND_OK;
  if (!P || !V || !W || !B || !colsum || !s->own_top || (k > 0 && !s->S)) {
    st = frond__fail(err, FROND_ERR_NOMEM,
                     "ldlt: out of memory for a packed null-space Cholesky of order %d", k);
    goto done;
  }
  *anorm = 0;
  /* the constraint rows [P^T 0] give P and their column sums */
  if (m > 0) {
    if ((st = generate(A, n, m, B, m, err)) < 0) goto done;
    if (!absorb_block(B, m, m, n, N, n, m, sign, colsum, s->S)) {
      st = nonfinite_entry(B, m, N, m, n, err);
      goto done;
    }
    for (int a = 0; a < m; a++)
      for (int i = 0; i < n; i++) P[i + (size_t)a * n] = B[a + (size_t)i * m];
  }
  if ((st = frond__saddle_qr(s, P, n, err)) < 0) goto done;
  frond__saddle_reflectors(s, V);
  /* one pass over K's rows */
  const double one = 1, zero = 0, minus = -1;
  for (frond_index r0 = 0; r0 < n; r0 += b) {
    const frond_index nr = n - r0 < b ? n - r0 : b;
    const int inr = (int)nr, ib = (int)b;
    if ((st = generate(A, r0, nr, B, b, err)) < 0) goto done;
    if (!absorb_block(B, nr, b, r0, N, n, m, sign, colsum, s->S)) {
      st = nonfinite_entry(B, nr, N, b, r0, err);
      goto done;
    }
    if (m > 0) dgemm_("N", "N", &inr, &m, &n, &one, B, &ib, V, &n, &zero, W + r0, &n, 1, 1);
    for (frond_index i = r0; i < r0 + nr && i < m; i++)
      for (int j = 0; j < n; j++) s->own_top[i + (size_t)j * m] = B[(i - r0) + (size_t)j * b];
  }
  for (frond_index j = 0; j < N; j++) *anorm = fmax(*anorm, colsum[j]);
  if (m > 0) {
    if ((st = frond__saddle_z(s, V, W, err)) < 0) goto done; /* W is Z now */
    /* M'(0:m, 0:n) = K(0:m, :) - V(0:m, :) Z^T - Z(0:m, :) V^T */
    dgemm_("N", "T", &m, &n, &m, &minus, V, &n, W, &n, &one, s->own_top, &m, 1, 1);
    dgemm_("N", "T", &m, &n, &m, &minus, W, &n, V, &n, &one, s->own_top, &m, 1, 1);
    if ((st = correct_s(s->S, k, m, sign, V + m, W + m, n, err)) < 0) goto done;
  }
  int info = 0;
  if (k > 0) dpftrf_("N", "U", &k, s->S, &info, 1, 1);
  if (info < 0) {
    st = frond__fail(err, FROND_ERR_LAPACK, "ldlt: dpftrf: argument %d is invalid", -info);
  } else if (info > 0) { /* indefinite in rounding: the caller factors the whole matrix */
    frond__saddle_free(s);
    s->N = N, s->n = n, s->m = m, s->sign = sign;
  } else {
    s->chol = 1;
    s->top = s->own_top;
    s->ldtop = mm;
    s->lds = 0;
  }
done:
  free(P), free(V), free(W), free(B), free(colsum);
  return st;
}
