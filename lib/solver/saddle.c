/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The null-space Cholesky of a symmetric saddle matrix (see saddle.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/blas.h"
#include "../core/internal.h"
#include "saddle.h"

void frond__saddle_free(frond__saddle *s)
{
  if (!s) return;
  free(s->v);
  free(s->tau);
  free(s->own_top);
  if (s->rfp) free(s->S);
  s->v = s->tau = s->own_top = s->S = NULL;
  s->top = NULL;
  s->rfp = s->chol = 0;
}

/* C <- Q C (back) or Q^T C, Q the n x n product of the m reflectors, applied
 * from the left (side 'L', C n x cols) or from the right (side 'R', C rows x n). */
static frond_status apply_q(const frond__saddle *s, char side, int back, int rows, int cols,
                            double *C, int ldc, frond_error *err)
{
  if (s->m == 0 || rows == 0 || cols == 0) return FROND_OK;
  int lwork = -1, info = 0;
  double q = 0;
  const char trans = back ? 'N' : 'T';
  dormqr_(&side, &trans, &rows, &cols, &s->m, s->v, &s->n, s->tau, C, &ldc, &q, &lwork, &info,
          1, 1);
  lwork = info == 0 && q >= 1 && q < (double)INT_MAX ? (int)q : (side == 'L' ? cols : rows) * 64;
  double *work = frond__malloc_array(lwork, sizeof *work);
  if (!work) return frond__fail(err, FROND_ERR_NOMEM, "ldlt: out of memory for dormqr");
  dormqr_(&side, &trans, &rows, &cols, &s->m, s->v, &s->n, s->tau, C, &ldc, work, &lwork, &info,
          1, 1);
  free(work);
  if (info != 0)
    return frond__fail(err, FROND_ERR_LAPACK, "ldlt: dormqr: argument %d is invalid", -info);
  return FROND_OK;
}

void frond__saddle_reflectors(const frond__saddle *s, double *V)
{
  const int n = s->n, m = s->m;
  for (int j = 0; j < m; j++)
    for (int i = 0; i < n; i++)
      V[i + (size_t)j * n] = i < j ? 0.0 : i == j ? 1.0 : s->v[i + (size_t)j * n];
}

/* With Q = I - V T V^T (the compact WY form of the m reflectors) and W =
 * K V: Q^T K Q = K - V Z^T - Z V^T, with Y = W T, C = T^T V^T Y
 * (symmetric) and Z = Y - V C / 2. */
frond_status frond__saddle_z(const frond__saddle *s, const double *V, double *W,
                             frond_error *err)
{
  const int n = s->n, m = s->m;
  double *T = frond__malloc_array((frond_index)m * m, sizeof *T);
  double *C = frond__malloc_array((frond_index)m * m, sizeof *C);
  if (!T || !C) {
    free(T), free(C);
    return frond__fail(err, FROND_ERR_NOMEM, "ldlt: out of memory for the null-space frame");
  }
  dlarft_("F", "C", &n, &m, V, &n, s->tau, T, &m, 1, 1);
  const double one = 1, zero = 0, half = -0.5;
  dtrmm_("R", "U", "N", "N", &n, &m, &one, T, &m, W, &n, 1, 1, 1, 1); /* Y = K V T */
  dgemm_("T", "N", &m, &m, &n, &one, V, &n, W, &n, &zero, C, &m, 1, 1); /* V^T Y */
  dtrmm_("L", "U", "T", "N", &m, &m, &one, T, &m, C, &m, 1, 1, 1, 1);  /* T^T V^T Y */
  dgemm_("N", "N", &n, &m, &m, &half, V, &n, C, &m, &one, W, &n, 1, 1); /* Z = Y - V C/2 */
  free(T), free(C);
  return FROND_OK;
}

/* K's upper triangle (n x n at a, leading dimension lda) <- that of
 * Q^T K Q, reading K's upper triangle only: one symmetric product and one
 * rank-2m update, a pass over the triangle each. */
static frond_status rotate_upper(const frond__saddle *s, double *a, int lda, frond_error *err)
{
  const int n = s->n, m = s->m;
  double *V = frond__malloc_array((frond_index)n * m, sizeof *V);
  double *Z = frond__malloc_array((frond_index)n * m, sizeof *Z);
  if (!V || !Z) {
    free(V), free(Z);
    return frond__fail(err, FROND_ERR_NOMEM, "ldlt: out of memory for the null-space frame");
  }
  frond__saddle_reflectors(s, V);
  const double one = 1, zero = 0, minus = -1;
  dsymm_("L", "U", &n, &m, &one, a, &lda, V, &n, &zero, Z, &n, 1, 1); /* K V */
  frond_status st = frond__saddle_z(s, V, Z, err);
  if (st >= 0) dsyr2k_("U", "N", &n, &m, &minus, V, &n, Z, &n, &one, a, &lda, 1, 1);
  free(V), free(Z);
  return st;
}

frond_status frond__saddle_qr(frond__saddle *s, const double *p, int ldp, frond_error *err)
{
  const int n = s->n, m = s->m;
  free(s->v), free(s->tau);
  s->v = frond__malloc_array((frond_index)n * (m > 0 ? m : 1), sizeof *s->v);
  s->tau = frond__malloc_array(m > 0 ? m : 1, sizeof *s->tau);
  if (!s->v || !s->tau)
    return frond__fail(err, FROND_ERR_NOMEM, "ldlt: out of memory for the null-space frame");
  if (m == 0) return FROND_OK;
  for (int j = 0; j < m; j++)
    memcpy(s->v + (size_t)j * n, p + (size_t)j * ldp, sizeof(double) * n);
  int lwork = -1, info = 0;
  double q = 0;
  dgeqrf_(&n, &m, s->v, &n, s->tau, &q, &lwork, &info);
  lwork = info == 0 && q >= 1 && q < (double)INT_MAX ? (int)q : m * 64;
  double *work = frond__malloc_array(lwork, sizeof *work);
  if (!work) return frond__fail(err, FROND_ERR_NOMEM, "ldlt: out of memory for dgeqrf");
  dgeqrf_(&n, &m, s->v, &n, s->tau, work, &lwork, &info);
  free(work);
  if (info != 0)
    return frond__fail(err, FROND_ERR_LAPACK, "ldlt: dgeqrf: argument %d is invalid", -info);
  return FROND_OK;
}

frond_status frond__saddle_factor(frond__saddle *s, int N, int m, int sign, double *a,
                                  int try_chol, frond_error *err)
{
  if (m < 0 || m > N / 2 || (sign != 1 && sign != -1))
    return frond__fail(err, FROND_ERR_INVALID, "ldlt: %d constraints (sign %d) in order %d", m,
                       sign, N);
  const int n = N - m, k = n - m;
  const size_t ld = (size_t)N;
  frond__saddle_free(s);
  s->N = N, s->n = n, s->m = m, s->sign = sign;
  double *diag = frond__malloc_array(n, sizeof *diag);
  frond_status st = FROND_OK;
  if (!diag) {
    st = frond__fail(err, FROND_ERR_NOMEM, "ldlt: out of memory for the null-space frame");
    goto done;
  }
  /* Only upper triangles are written from here on: K's strict lower
   * triangle keeps the original K, from which (and its diagonal, saved
   * here) a failed Cholesky rebuilds the frame for Bunch-Kaufman. */
  for (int j = 0; j < n; j++) diag[j] = a[j + j * ld];
  if ((st = frond__saddle_qr(s, a + n * ld, N, err)) < 0) goto done;
  if (m > 0) {
    /* the constraint columns become [R; 0] */
    for (int j = 0; j < m; j++) {
      double *col = a + (n + j) * ld;
      for (int i = 0; i < n; i++) col[i] = i <= j ? s->v[i + (size_t)j * n] : 0.0;
    }
    if ((st = rotate_upper(s, a, N, err)) < 0) goto done;
  }
  if (!try_chol) goto done;
  double *S = a + m + m * ld; /* S = sign * K22, upper triangle */
  if (sign < 0)
    for (int j = 0; j < k; j++)
      for (int i = 0; i <= j; i++) S[i + j * ld] = -S[i + j * ld];
  int info = 0;
  if (k > 0) dpotrf_("U", &k, S, &N, &info, 1);
  if (info < 0) {
    st = frond__fail(err, FROND_ERR_LAPACK, "ldlt: dpotrf: argument %d is invalid", -info);
  } else if (info == 0) {
    s->chol = 1;
    s->top = a;
    s->ldtop = N;
    s->S = S;
    s->lds = N;
  } else { /* indefinite in rounding: the frame again, for Bunch-Kaufman */
    for (int j = 0; j < n; j++) {
      a[j + j * ld] = diag[j];
      for (int i = 0; i < j; i++) a[i + j * ld] = a[j + i * ld];
    }
    if (m > 0) st = rotate_upper(s, a, N, err);
  }
done:
  free(diag);
  return st;
}

frond_status frond__saddle_to_frame(const frond__saddle *s, int nrhs, double *B, int ldb,
                                    int back, frond_error *err)
{
  return apply_q(s, 'L', back, s->n, nrhs, B, ldb, err);
}

frond_status frond__saddle_solve(const frond__saddle *s, int nrhs, double *B, int ldb,
                                 frond__saddle_solve22_fn solve22, const void *ctx,
                                 frond_error *err)
{
  const int n = s->n, m = s->m, k = n - m, lt = s->ldtop;
  const double *top = s->top;
  const double one = 1, minus = -1;
  if (nrhs == 0) return FROND_OK;
  double *f1 = B, *f2 = B + m, *g = B + n;
  if (m > 0) {
    /* y1 = R^-T g (in g's rows); f2 -= K21 y1; f1 -= K11 y1 */
    dtrsm_("L", "U", "T", "N", &m, &nrhs, &one, s->v, &n, g, &ldb, 1, 1, 1, 1);
    if (k > 0)
      dgemm_("T", "N", &k, &nrhs, &m, &minus, top + (size_t)m * lt, &lt, g, &ldb, &one, f2, &ldb,
             1, 1);
    dsymm_("L", "U", &m, &nrhs, &minus, top, &lt, g, &ldb, &one, f1, &ldb, 1, 1);
  }
  if (k > 0) {
    frond_status st = solve22(ctx, k, nrhs, f2, ldb, err); /* y2 = K22^-1 f2 */
    if (st < 0) return st;
  }
  if (m > 0) {
    /* b = R^-1 (f1 - K12 y2); then (y1, y2, b) in the frame's order */
    if (k > 0)
      dgemm_("N", "N", &m, &nrhs, &k, &minus, top + (size_t)m * lt, &lt, f2, &ldb, &one, f1,
             &ldb, 1, 1);
    dtrsm_("L", "U", "N", "N", &m, &nrhs, &one, s->v, &n, f1, &ldb, 1, 1, 1, 1);
    for (int c = 0; c < nrhs; c++)
      for (int i = 0; i < m; i++) {
        double t = f1[i + (size_t)c * ldb];
        f1[i + (size_t)c * ldb] = g[i + (size_t)c * ldb];
        g[i + (size_t)c * ldb] = t;
      }
  }
  return FROND_OK;
}

/* K22^-1 = sign * S^-1 from the Cholesky factor of S. */
static frond_status chol_solve22(const void *ctx, int k, int nrhs, double *f2, int ldb,
                                 frond_error *err)
{
  const frond__saddle *s = ctx;
  int info = 0;
  if (s->rfp)
    dpftrs_("N", "U", &k, &nrhs, s->S, f2, &ldb, &info, 1, 1);
  else
    dpotrs_("U", &k, &nrhs, s->S, &s->lds, f2, &ldb, &info, 1);
  if (info != 0)
    return frond__fail(err, FROND_ERR_LAPACK, "ldlt: %s: argument %d is invalid",
                       s->rfp ? "dpftrs" : "dpotrs", -info);
  if (s->sign < 0)
    for (int c = 0; c < nrhs; c++)
      for (int i = 0; i < k; i++) f2[i + (size_t)c * ldb] = -f2[i + (size_t)c * ldb];
  return FROND_OK;
}

frond_status frond__saddle_solve_chol(const frond__saddle *s, int nrhs, double *B, int ldb,
                                      frond_error *err)
{
  return frond__saddle_solve(s, nrhs, B, ldb, chol_solve22, s, err);
}

frond_status frond__saddle_inverse_diag_chol(const frond__saddle *s, double *d, frond_error *err)
{
  const int n = s->n, m = s->m, k = n - m, lt = s->ldtop;
  const double *top = s->top;
  const double one = 1, sg = s->sign;
  /* The K block of M^-1 is Q [0 0; 0 K22^-1] Q^T = sign (Q X)(Q X)^T with
   * X = [0; U^-1] (n x k): its diagonal is sign times the row sums of
   * squares of Q X.  The constraint block is R^-1 (sign Y^T Y - K11) R^-T
   * with Y = U^-T K21 (k x m), solved while X holds U itself. */
  double *X = frond__malloc_array((frond_index)n * (k > 0 ? k : 1), sizeof *X);
  double *Y = frond__malloc_array((frond_index)(k > 0 ? k : 1) * (m > 0 ? m : 1), sizeof *Y);
  double *G = frond__malloc_array((frond_index)(m > 0 ? m * m : 1), sizeof *G);
  frond_status st = FROND_OK;
  int info = 0;
  if (!X || !Y || !G) {
    st = frond__fail(err, FROND_ERR_NOMEM, "ldlt: cannot allocate the inverse");
    goto done;
  }
  memset(X, 0, sizeof(double) * (size_t)n * (k > 0 ? k : 1));
  if (k > 0 && s->rfp)
    dtfttr_("N", "U", &k, s->S, X + m, &n, &info, 1, 1);
  else
    for (int j = 0; j < k; j++)
      memcpy(X + m + (size_t)j * n, s->S + (size_t)j * s->lds, sizeof(double) * (j + 1));
  if (info != 0) {
    st = frond__fail(err, FROND_ERR_LAPACK, "ldlt: dtfttr: argument %d is invalid", -info);
    goto done;
  }
  for (int j = 0; j < m; j++) {
    for (int i = 0; i < k; i++) Y[i + (size_t)j * k] = top[j + (size_t)(m + i) * lt]; /* K12^T */
    for (int i = 0; i < m; i++) G[i + (size_t)j * m] = -top[i < j ? i + j * lt : j + i * lt];
  }
  if (m > 0 && k > 0) {
    dtrsm_("L", "U", "T", "N", &k, &m, &one, X + m, &n, Y, &k, 1, 1, 1, 1);
    dgemm_("T", "N", &m, &m, &k, &sg, Y, &k, Y, &k, &one, G, &m, 1, 1);
  }
  if (k > 0) dtrtri_("U", "N", &k, X + m, &n, &info, 1, 1);
  if (info != 0) {
    st = frond__fail(err, info < 0 ? FROND_ERR_LAPACK : FROND_ERR_SINGULAR,
                     "ldlt: dtrtri: info %d", info);
    goto done;
  }
  if ((st = apply_q(s, 'L', 1, n, k, X, n, err)) < 0) goto done;
  for (int i = 0; i < n; i++) d[i] = 0;
  for (int j = 0; j < k; j++)
    for (int i = 0; i < n; i++) d[i] += X[i + (size_t)j * n] * X[i + (size_t)j * n];
  for (int i = 0; i < n; i++) d[i] *= s->sign;
  if (m > 0) {
    dtrsm_("L", "U", "N", "N", &m, &m, &one, s->v, &n, G, &m, 1, 1, 1, 1);
    dtrsm_("R", "U", "T", "N", &m, &m, &one, s->v, &n, G, &m, 1, 1, 1, 1);
    for (int i = 0; i < m; i++) d[n + i] = G[i + (size_t)i * m];
  }
done:
  free(X), free(Y), free(G);
  return st;
}

frond_status frond__saddle_inverse_diag_of(const frond__saddle *s, double *inv, double *d,
                                           frond_error *err)
{
  const int N = s->N, n = s->n;
  frond_status st = apply_q(s, 'L', 1, n, n, inv, N, err);
  if (st >= 0) st = apply_q(s, 'R', 0, n, n, inv, N, err);
  if (st < 0) return st;
  for (int i = 0; i < N; i++) d[i] = inv[i + (size_t)i * N];
  return FROND_OK;
}
