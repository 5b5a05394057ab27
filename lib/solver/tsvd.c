/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Truncated spectral solve: the rank-revealing back end that never fails on
 * a singular matrix, for the badly conditioned systems of flat RBF kernels.
 *
 * Symmetric matrices: A = V diag(lam) V^T by dsyevd (divide and conquer;
 * measured at n = 2000 with OpenBLAS 0.3.21 it is about 1.8x faster than
 * dsyevr's MRRR and 2.4x faster than dgesdd), keeping |lam| >= tol * max|lam|, then
 * x = V_k diag(1/lam_k) V_k^T b.  Other matrices: A = U diag(s) V^T by
 * dgesdd and x = V_k diag(1/s_k) U_k^T b.  Either way x is the least-norm
 * least-squares solution of the truncated system.
 *
 * A symmetric saddle matrix [K P; P^T 0] (frond_matrix.nconstraint, set by
 * the RBF fits) with P of full rank is truncated in the polynomials' null
 * space instead (saddle.h): only the spectrum of K22 = Z^T K Z is cut, and
 * the constraints and the polynomial part are solved exactly.  Truncating
 * the whole matrix mixes the polynomial block into the dropped directions,
 * so that a truncated fit to a plane no longer returns the plane (an RBF
 * with a linear polynomial missed one by 0.9 on 27 collinear sites and one
 * beside them); in the frame, data from the polynomial space has g2 = 0 and
 * is reproduced to rounding at any truncation. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "dense.h"
#include "saddle.h"

/* Right-hand sides are solved in blocks of this many columns so that the
 * scratch of a solve stays k x TSVD_BLOCK however many columns come in. */
#define TSVD_BLOCK 128

typedef struct tsvd_state {
  int n;
  int order;      /* of the decomposed matrix: n, or K22's n - 2m when framed */
  int k;          /* kept eigen/singular pairs of it */
  int symmetric;  /* 1: u holds eigenvectors and vt is NULL */
  double *u;      /* n x n; the first k columns are the kept V (or U) */
  double *vt;     /* n x n, V^T from dgesdd: the first k rows are kept; NULL if symmetric */
  double *inv;    /* k reciprocals 1/lam_j or 1/s_j */
  double rcond;   /* min|lam| / max|lam| over all of them, before truncation (framed:
                   * K22's, with max|lam| at least ||K||, or P's if that is less) */
  double tol;     /* the relative truncation threshold */
  int framed;     /* 1: u, inv decompose K22 in the frame sd */
  double scale;   /* framed: ||K||_2 (estimate), the scale of the truncation */
  frond__saddle sd;
} tsvd_state;

static void tsvd_destroy(void *state)
{
  tsvd_state *s = state;
  if (!s) return;
  free(s->u);
  free(s->vt);
  free(s->inv);
  frond__saddle_free(&s->sd);
  free(s);
}

/* A workspace size from a LAPACK query, or -1 when it does not fit an int. */
static int query_size(double q, frond_index floor_size)
{
  double need = q > (double)floor_size ? q : (double)floor_size;
  if (!(need <= (double)INT_MAX)) return -1;
  return (int)ceil(need);
}

/* The truncated eigendecomposition of the symmetric matrix of order
 * s->order at a (both triangles; overwritten by the eigenvectors). */
static frond_status factor_symmetric(tsvd_state *s, double *a, double tol, frond_error *err)
{
  int n = s->order, info = 0, lwork = -1, liwork = -1, iq = 0;
  frond_index nn = n;
  double q = 0;
  if (n == 0) { /* a frame with nothing beside the constraints */
    s->k = 0;
    s->rcond = 1;
    s->u = a;
    s->inv = frond__malloc_array(1, sizeof *s->inv);
    return s->inv ? FROND_OK : frond__fail(err, FROND_ERR_NOMEM, "tsvd: out of memory");
  }

  /* dsyevd computes its minimum lwork 1 + 6n + 2n^2 in int; past INT_MAX it would overflow
   * inside LAPACK, so refuse before asking. */
  if (1 + 6 * nn + 2 * nn * nn > INT_MAX)
    return frond__fail(err, FROND_ERR_RANGE, "tsvd: n = %d too large for dsyevd's int workspace",
                       n);
  double *w = frond__malloc_array(n, sizeof *w);
  if (!w) return frond__fail(err, FROND_ERR_NOMEM, "tsvd: cannot allocate %d eigenvalues", n);
  dsyevd_("V", "L", &n, a, &n, w, &q, &lwork, &iq, &liwork, &info, 1, 1);
  if (info != 0) {
    free(w);
    return frond__fail(err, FROND_ERR_LAPACK, "tsvd: dsyevd workspace query failed (info %d)",
                       info);
  }
  lwork = query_size(q, 1 + 6 * nn + 2 * nn * nn);
  liwork = iq > 3 + 5 * n ? iq : 3 + 5 * n;
  if (lwork < 0) {
    free(w);
    return frond__fail(err, FROND_ERR_RANGE, "tsvd: n = %d too large for dsyevd's int workspace",
                       n);
  }
  double *work = frond__malloc_array(lwork, sizeof *work);
  int *iwork = frond__malloc_array(liwork, sizeof *iwork);
  if (!work || !iwork) {
    free(w);
    free(work);
    free(iwork);
    return frond__fail(err, FROND_ERR_NOMEM, "tsvd: cannot allocate dsyevd workspace for n = %d",
                       n);
  }
  dsyevd_("V", "L", &n, a, &n, w, work, &lwork, iwork, &liwork, &info, 1, 1);
  free(work);
  free(iwork);
  if (info != 0) {
    free(w);
    if (info < 0)
      return frond__fail(err, FROND_ERR_LAPACK, "tsvd: dsyevd: argument %d is invalid", -info);
    return frond__fail(err, FROND_ERR_LAPACK,
                       "tsvd: dsyevd failed to converge (info %d) for n = %d", info, n);
  }

  double amax = 0, amin = INFINITY;
  for (int j = 0; j < n; j++) {
    double v = fabs(w[j]);
    if (v > amax) amax = v;
    if (v < amin) amin = v;
  }
  if (s->framed && s->scale > amax) amax = s->scale;
  s->rcond = amax > 0 ? amin / amax : 0.0;

  /* Eigenvalues come in ascending order, so the dropped ones (near zero) sit in
   * the middle; pack the kept columns to the front so that V_k is one n x k block
   * for dgemm.  amax > 0 also guards the all-zero matrix against 1/0. */
  double cut = tol * amax;
  int k = 0;
  for (int j = 0; j < n; j++) {
    double v = fabs(w[j]);
    if (!(v > 0 && v >= cut)) continue;
    if (k != j) memcpy(a + (frond_index)k * nn, a + (frond_index)j * nn, (size_t)n * sizeof *a);
    w[k++] = 1.0 / w[j];
  }
  s->k = k;
  s->u = a;
  s->inv = w;
  return FROND_OK;
}

/* The arrays of a previous factorization, before a new one. */
static void tsvd_clear(tsvd_state *s)
{
  free(s->u);
  free(s->vt);
  free(s->inv);
  s->u = s->vt = s->inv = NULL;
  s->k = 0;
  s->framed = 0;
  frond__saddle_free(&s->sd);
}

static frond_status factor_general(tsvd_state *s, double *a, double tol, frond_error *err)
{
  int n = s->order, info = 0, lwork = -1;
  frond_index nn = n;
  double q = 0;

  /* dgesdd's minimum lwork for jobz = 'S' is 4n^2 + 7n (LAPACK 3.x), computed in int. */
  if (4 * nn * nn + 7 * nn > INT_MAX)
    return frond__fail(err, FROND_ERR_RANGE, "tsvd: n = %d too large for dgesdd's int workspace",
                       n);
  double *sv = frond__malloc_array(n, sizeof *sv);
  double *u = frond__malloc_array(nn * nn, sizeof *u);
  double *vt = frond__malloc_array(nn * nn, sizeof *vt);
  int *iwork = frond__malloc_array(8 * nn, sizeof *iwork);
  double *work = NULL;
  frond_status st = FROND_OK;
  if (!sv || !u || !vt || !iwork) {
    st = frond__fail(err, FROND_ERR_NOMEM, "tsvd: cannot allocate the SVD of n = %d", n);
    goto done;
  }
  dgesdd_("S", &n, &n, a, &n, sv, u, &n, vt, &n, &q, &lwork, iwork, &info, 1);
  if (info != 0) {
    st = frond__fail(err, FROND_ERR_LAPACK, "tsvd: dgesdd workspace query failed (info %d)", info);
    goto done;
  }
  lwork = query_size(q, 4 * nn * nn + 7 * nn);
  if (lwork < 0) {
    st = frond__fail(err, FROND_ERR_RANGE, "tsvd: n = %d too large for dgesdd's int workspace", n);
    goto done;
  }
  work = frond__malloc_array(lwork, sizeof *work);
  if (!work) {
    st = frond__fail(err, FROND_ERR_NOMEM, "tsvd: cannot allocate dgesdd workspace for n = %d", n);
    goto done;
  }
  dgesdd_("S", &n, &n, a, &n, sv, u, &n, vt, &n, work, &lwork, iwork, &info, 1);
  if (info < 0) {
    st = frond__fail(err, FROND_ERR_LAPACK, "tsvd: dgesdd: argument %d is invalid", -info);
    goto done;
  }
  if (info > 0) {
    st = frond__fail(err, FROND_ERR_LAPACK, "tsvd: dgesdd failed to converge (info %d) for n = %d",
                     info, n);
    goto done;
  }

  /* Singular values come in descending order: the kept ones are a prefix. */
  s->rcond = sv[0] > 0 ? sv[n - 1] / sv[0] : 0.0;
  double cut = tol * sv[0];
  int k = 0;
  while (k < n && sv[k] > 0 && sv[k] >= cut) {
    sv[k] = 1.0 / sv[k];
    k++;
  }
  s->k = k;
  s->u = u;
  s->vt = vt;
  s->inv = sv;
  u = vt = sv = NULL;

done:
  free(sv);
  free(u);
  free(vt);
  free(iwork);
  free(work);
  return st;
}

/* min |R_jj| / max |R_jj| of P's QR: a cheap estimate of P's reciprocal
 * condition.  P is of full column rank when it keeps clear of rounding. */
static double rcond_r(const frond__saddle *sd)
{
  double rmax = 0, rmin = INFINITY;
  for (int j = 0; j < sd->m; j++) {
    double r = fabs(sd->v[j + (size_t)j * sd->n]);
    if (r > rmax) rmax = r;
    if (r < rmin) rmin = r;
  }
  return rmax > 0 ? rmin / rmax : 0.0;
}

/* P's reciprocal condition in the 1-norm, LAPACK's estimate from R (the
 * diagonal ratio when its workspace cannot be had, which only bounds it
 * from above).  The polynomial part is solved through R: where K22 is
 * empty or well conditioned (three sites a hair off a line, degree 1),
 * this is what limits the framed solution's accuracy. */
static double rcond_p(const frond__saddle *sd)
{
  int m = sd->m, lda = sd->n, info = 0;
  double rc = 0, *work = frond__malloc_array(3 * (frond_index)m, sizeof *work);
  int *iwork = frond__malloc_array(m, sizeof *iwork);
  if (work && iwork) dtrcon_("1", "U", "N", &m, sd->v, &lda, &rc, work, iwork, &info, 1, 1, 1);
  const int ok = work && iwork && info == 0;
  free(work);
  free(iwork);
  return ok ? rc : rcond_r(sd);
}

/* The saddle matrix (order N = n + m at a) in the null-space frame, K22
 * truncated.  The truncation is relative to ||K||, not to K22's largest
 * eigenvalue: K22 = Z^T K Z is formed from K, so its rounding is eps ||K||,
 * which for a flat kernel (K nearly c 1 1^T, which the frame removes)
 * lies far above eps ||K22||; cutting at tol ||K|| drops that noise as the
 * whole-matrix truncation does.  Returns 0 (with nothing kept) when P is rank-deficient: the
 * caller then decomposes the whole matrix, whose least-norm solution is
 * the best one can do when the sites do not determine the polynomials. */
static frond_status factor_framed(tsvd_state *s, double *a, int m, int *done, frond_error *err)
{
  const int N = s->n, n = N - m, k = n - m;
  *done = 0;
  /* P's rank first, from a QR that leaves a as it is */
  s->sd.n = n, s->sd.m = m;
  frond_status st = frond__saddle_qr(&s->sd, a + (size_t)n * N, N, err);
  const double rr = st >= 0 ? rcond_r(&s->sd) : 0.0;
  const int full = rr > 1e-10;
  const double rp = full ? rcond_p(&s->sd) : 0.0;
  frond__saddle_free(&s->sd);
  if (!full) return st;
  const double knorm = frond__norm2_sym(n, a, N);
  if ((st = frond__saddle_factor(&s->sd, N, m, 1, a, 0, err)) < 0) return st;
  /* M'(0:m, 0:n), K11's upper triangle and K12, before K22 moves over it */
  double *top = frond__malloc_array((frond_index)m * n, sizeof *top);
  if (!top) return frond__fail(err, FROND_ERR_NOMEM, "tsvd: out of memory for the frame");
  for (int j = 0; j < n; j++)
    memcpy(top + (size_t)j * m, a + (size_t)j * N, sizeof(double) * (size_t)m);
  s->sd.own_top = top;
  s->sd.top = top;
  s->sd.ldtop = m;
  /* K22 (upper triangle at a + m + m N, leading dimension N) to the front
   * with leading dimension k; each column lands below where it was read */
  for (int j = 0; j < k; j++)
    memmove(a + (size_t)j * k, a + m + (size_t)(m + j) * N, sizeof(double) * (size_t)(j + 1));
  for (int j = 0; j < k; j++)
    for (int i = j + 1; i < k; i++) a[i + (size_t)j * k] = a[j + (size_t)i * k];
  s->order = k;
  s->framed = 1;
  s->scale = knorm;
  st = factor_symmetric(s, a, s->tol, err);
  if (st < 0) {
    s->framed = 0;
    frond__saddle_free(&s->sd);
    return st;
  }
  if (rp < s->rcond) s->rcond = rp;
  *done = 1;
  return FROND_OK;
}

static frond_status tsvd_analyze(void **state, const frond_matrix *A,
                                 const frond_solver_options *opts, frond_error *err)
{
  int n;
  frond_status st = frond__dense_order(A, "tsvd", &n, err);
  if (st < 0) return st;
  tsvd_state *s = calloc(1, sizeof *s);
  if (!s) return frond__fail(err, FROND_ERR_NOMEM, "tsvd: cannot allocate state");
  s->n = n;
  s->order = n;
  s->symmetric = A->symmetric != 0;
  s->tol = opts && opts->tsvd_tol > 0 ? opts->tsvd_tol : 1e-14;
  *state = s;
  return FROND_OK;
}

static frond_status tsvd_numeric(void *state, const frond_matrix *A, frond_error *err)
{
  tsvd_state *s = state;
  int n = s->n;
  double *a = NULL;
  tsvd_clear(s);
  /* the matrix is overwritten: the owned buffer, or a fresh copy */
  frond_status st = frond__dense_values(A, "tsvd", &n, &a, NULL, err);
  if (st < 0) return st;
  s->order = n;
  int m = (int)A->nconstraint;
  if (s->symmetric && m > 0 && m <= n / 2) {
    int done = 0;
    st = factor_framed(s, a, m, &done, err); /* on success a becomes s->u */
    if (st < 0 || done) {
      if (st < 0) free(a);
      return st;
    }
    s->order = n; /* P rank-deficient, a untouched: the whole matrix */
  }
  if (s->symmetric) {
    st = factor_symmetric(s, a, s->tol, err); /* on success a becomes s->u */
    if (st < 0) free(a);
  } else {
    st = factor_general(s, a, s->tol, err);
    free(a);
  }
  return st;
}

/* B <- pinv(A_k) B for the decomposed matrix (order s->order), in blocks.
 * The state is read-only here, so concurrent solves on one factor are safe;
 * that is why the k x block scratch is allocated per call rather than kept in
 * the state.  It is one allocation per call, next to O(n k nrhs) flops. */
static frond_status pinv_apply(const void *state, int n, int nr, double *B, int lb,
                               frond_error *err)
{
  const tsvd_state *s = state;
  int k = s->k, one = 1;
  if (k == 0) {
    for (int j = 0; j < nr; j++) memset(B + (frond_index)j * lb, 0, (size_t)n * sizeof *B);
    return FROND_OK;
  }
  int nb = nr < TSVD_BLOCK ? nr : TSVD_BLOCK;
  double *t = frond__malloc_array((frond_index)k * nb, sizeof *t);
  if (!t) return frond__fail(err, FROND_ERR_NOMEM, "tsvd: cannot allocate solve scratch");

  const double d1 = 1.0, d0 = 0.0;
  /* The second factor: V_k itself (symmetric) or V_k = (V^T)_k^T. */
  const double *right = s->symmetric ? s->u : s->vt;
  const char *rtrans = s->symmetric ? "N" : "T";
  for (int j0 = 0; j0 < nr; j0 += nb) {
    int cols = nr - j0 < nb ? nr - j0 : nb;
    double *b = B + (frond_index)j0 * lb;
    if (cols == 1) {
      dgemv_("T", &n, &k, &d1, s->u, &n, b, &one, &d0, t, &one, 1);
      for (int i = 0; i < k; i++) t[i] *= s->inv[i];
      if (s->symmetric) dgemv_("N", &n, &k, &d1, right, &n, t, &one, &d0, b, &one, 1);
      else dgemv_("T", &k, &n, &d1, right, &n, t, &one, &d0, b, &one, 1);
      continue;
    }
    dgemm_("T", "N", &k, &cols, &n, &d1, s->u, &n, b, &lb, &d0, t, &k, 1, 1);
    for (int c = 0; c < cols; c++) {
      double *tc = t + (frond_index)c * k;
      for (int i = 0; i < k; i++) tc[i] *= s->inv[i];
    }
    dgemm_(rtrans, "N", &n, &cols, &k, &d1, right, &n, t, &k, &d0, b, &lb, 1, 1);
  }
  free(t);
  return FROND_OK;
}

static frond_status tsvd_solve(void *state, frond_index nrhs, double *B, frond_index ldb,
                               frond_error *err)
{
  const tsvd_state *s = state;
  int nr, lb;
  if (!s) return frond__fail(err, FROND_ERR_INVALID, "tsvd: state is NULL");
  frond_status st = frond__dense_rhs(s->n, nrhs, B, ldb, "tsvd", &nr, &lb, err);
  if (st < 0 || nr == 0) return st;
  if (!s->framed) return pinv_apply(s, s->n, nr, B, lb, err);
  if ((st = frond__saddle_to_frame(&s->sd, nr, B, lb, 0, err)) < 0) return st;
  if ((st = frond__saddle_solve(&s->sd, nr, B, lb, pinv_apply, s, err)) < 0) return st;
  return frond__saddle_to_frame(&s->sd, nr, B, lb, 1, err);
}

/* The diagonal in the frame: the K block of the inverse is Q [0 0; 0
 * K22+] Q^T with K22+ = V_k diag(inv) V_k^T, so d_i (i < n) sums inv_j X_ij^2
 * over X = Q [0; V_k]; the constraint block is R^-1 (K12 K22+ K21 - K11)
 * R^-T. */
static frond_status framed_inverse_diag(const tsvd_state *s, double *d, frond_error *err)
{
  const frond__saddle *sd = &s->sd;
  const int n = sd->n, m = sd->m, k = s->order, kept = s->k, lt = sd->ldtop;
  const int kk = kept > 0 ? kept : 1;
  double *X = frond__calloc_array((frond_index)n * kk, sizeof *X);
  double *Y = frond__malloc_array((frond_index)(k > 0 ? k : 1) * m, sizeof *Y);
  double *W = frond__malloc_array((frond_index)kk * m, sizeof *W);
  double *G = frond__malloc_array((frond_index)m * m, sizeof *G);
  frond_status st = FROND_OK;
  if (!X || !Y || !W || !G) {
    st = frond__fail(err, FROND_ERR_NOMEM, "tsvd: cannot allocate the inverse's diagonal");
    goto done;
  }
  for (int j = 0; j < kept; j++)
    memcpy(X + m + (size_t)j * n, s->u + (size_t)j * k, sizeof(double) * (size_t)k);
  if (kept > 0 && (st = frond__saddle_to_frame(sd, kept, X, n, 1, err)) < 0) goto done;
  for (int i = 0; i < n; i++) d[i] = 0;
  for (int j = 0; j < kept; j++)
    for (int i = 0; i < n; i++) d[i] += X[i + (size_t)j * n] * X[i + (size_t)j * n] * s->inv[j];
  for (int j = 0; j < m; j++) {
    for (int i = 0; i < k; i++) Y[i + (size_t)j * k] = sd->top[j + (size_t)(m + i) * lt];
    for (int i = 0; i < m; i++) G[i + (size_t)j * m] = -sd->top[i < j ? i + j * lt : j + i * lt];
  }
  const double one = 1, zero = 0;
  if (kept > 0 && k > 0) {
    dgemm_("T", "N", &kept, &m, &k, &one, s->u, &k, Y, &k, &zero, W, &kept, 1, 1);
    for (int b = 0; b < m; b++)
      for (int a = 0; a < m; a++) {
        double acc = 0;
        for (int j = 0; j < kept; j++)
          acc += W[j + (size_t)a * kept] * W[j + (size_t)b * kept] * s->inv[j];
        G[a + (size_t)b * m] += acc;
      }
  }
  dtrsm_("L", "U", "N", "N", &m, &m, &one, sd->v, &n, G, &m, 1, 1, 1, 1);
  dtrsm_("R", "U", "T", "N", &m, &m, &one, sd->v, &n, G, &m, 1, 1, 1, 1);
  for (int i = 0; i < m; i++) d[n + i] = G[i + (size_t)i * m];
done:
  free(X), free(Y), free(W), free(G);
  return st;
}

/* Diagonal of the pseudo-inverse: sum_j V_ij^2 / lam_j (symmetric) or
 * sum_j V_ij U_ij / s_j, over the kept pairs only. */
static frond_status tsvd_inverse_diag(void *state, double *d, frond_error *err)
{
  const tsvd_state *s = state;
  if (!s || !d) return frond__fail(err, FROND_ERR_INVALID, "tsvd: state or d is NULL");
  if (s->framed) return framed_inverse_diag(s, d, err);
  frond_index n = s->n;
  for (frond_index i = 0; i < n; i++) d[i] = 0;
  for (frond_index j = 0; j < s->k; j++) {
    const double *uj = s->u + j * n;
    double inv = s->inv[j];
    if (s->symmetric) {
      for (frond_index i = 0; i < n; i++) d[i] += uj[i] * uj[i] * inv;
    } else {
      const double *vtj = s->vt + j; /* row j of V^T, stride n */
      for (frond_index i = 0; i < n; i++) d[i] += uj[i] * vtj[i * n] * inv;
    }
  }
  return FROND_OK;
}

static void tsvd_info(const void *state, frond_factor_info *info)
{
  const tsvd_state *s = state;
  if (s->framed) { /* the constraints and the polynomial part are never cut */
    const int m = s->sd.m;
    info->rank = s->k + 2 * m;
    info->rcond = s->rcond;
    info->nnz_factor = (frond_index)s->order * s->order + (frond_index)m * s->sd.n;
    snprintf(info->method, sizeof info->method,
             "LAPACK dsyevd of the null-space block (dgeqrf of %d constraints), rank %d of %d, "
             "tol %.3g",
             m, s->k + 2 * m, s->n, s->tol);
    return;
  }
  info->rank = s->k;
  info->rcond = s->rcond;
  info->nnz_factor = (frond_index)s->n * s->n * (s->symmetric ? 1 : 2);
  snprintf(info->method, sizeof info->method, "LAPACK %s, rank %d of %d, tol %.3g",
           s->symmetric ? "dsyevd" : "dgesdd", s->k, s->n, s->tol);
}

static const frond_solver tsvd_solver = {
  .name = "tsvd",
  .description = "truncated eigen/singular value decomposition, rank-revealing",
  .flags = FROND_SOLVER_DENSE | FROND_SOLVER_RANK_REVEALING | FROND_SOLVER_TAKES_BUFFER,
  .analyze = tsvd_analyze,
  .numeric = tsvd_numeric,
  .solve = tsvd_solve,
  .inverse_diag = tsvd_inverse_diag,
  .info = tsvd_info,
  .destroy = tsvd_destroy,
};

const frond_solver *const frond_solver_tsvd = &tsvd_solver;
