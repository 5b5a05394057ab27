/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Check suite for the dense linear solvers (lu, cholesky, tsvd), the factor
 * interface and the solver registry.  Reference answers come from closed
 * forms or from an independent Gauss-Jordan inverse written here, never from
 * the code under test. */
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#define ALL_DENSE 5
static const frond_solver *dense_solver(int i)
{
  const frond_solver *s[ALL_DENSE] = {frond_solver_lu, frond_solver_cholesky, frond_solver_tsvd,
                                      frond_solver_ldlt, frond_solver_auto};
  return s[i];
}

/* ---- helpers --------------------------------------------------------------------------------- */

static frond_matrix dense(frond_index n, const double *a, frond_index lda, int symmetric)
{
  frond_matrix m;
  memset(&m, 0, sizeof m);
  m.format = FROND_MATRIX_DENSE;
  m.n = n;
  m.symmetric = symmetric;
  m.a = a;
  m.lda = lda;
  return m;
}

static double *alloc_d(frond_index count)
{
  double *p = calloc((size_t)count, sizeof *p);
  ck_assert_ptr_nonnull(p);
  return p;
}

/* Random nonsymmetric matrix with a dominant diagonal: well conditioned. */
static double *random_general(int n, unsigned long long seed)
{
  double *a = alloc_d((frond_index)n * n);
  unsigned long long s = seed;
  for (int i = 0; i < n * n; i++) a[i] = 2 * test_uniform(&s) - 1;
  for (int i = 0; i < n; i++) a[i + i * n] += n;
  return a;
}

/* Random SPD matrix G G^T + n I. */
static double *random_spd(int n, unsigned long long seed)
{
  double *g = alloc_d((frond_index)n * n), *a = alloc_d((frond_index)n * n);
  unsigned long long s = seed;
  for (int i = 0; i < n * n; i++) g[i] = 2 * test_uniform(&s) - 1;
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) {
      double sum = i == j ? n : 0;
      for (int k = 0; k < n; k++) sum += g[i + k * n] * g[j + k * n];
      a[i + j * n] = sum;
    }
  free(g);
  return a;
}

static double *random_vector(int n, unsigned long long seed)
{
  double *b = alloc_d(n);
  unsigned long long s = seed;
  for (int i = 0; i < n; i++) b[i] = 2 * test_uniform(&s) - 1;
  return b;
}

/* ||A x - b||_inf / (||A||_inf ||x||_inf + ||b||_inf): O(eps) for a backward-stable solve. */
static double rel_residual(int n, const double *a, int lda, const double *x, const double *b)
{
  double rmax = 0, anorm = 0, xmax = 0, bmax = 0;
  for (int i = 0; i < n; i++) {
    double r = -b[i], row = 0;
    for (int j = 0; j < n; j++) {
      r += a[i + j * lda] * x[j];
      row += fabs(a[i + j * lda]);
    }
    if (fabs(r) > rmax) rmax = fabs(r);
    if (row > anorm) anorm = row;
    if (fabs(x[i]) > xmax) xmax = fabs(x[i]);
    if (fabs(b[i]) > bmax) bmax = fabs(b[i]);
  }
  return rmax / (anorm * xmax + bmax);
}

static double rel_diff(int n, const double *x, const double *y)
{
  double dmax = 0, ymax = 0;
  for (int i = 0; i < n; i++) {
    if (fabs(x[i] - y[i]) > dmax) dmax = fabs(x[i] - y[i]);
    if (fabs(y[i]) > ymax) ymax = fabs(y[i]);
  }
  return dmax / (ymax > 0 ? ymax : 1);
}

static int all_finite(int n, const double *x)
{
  for (int i = 0; i < n; i++)
    if (!isfinite(x[i])) return 0;
  return 1;
}

/* Gauss-Jordan with partial pivoting: an inverse independent of LAPACK. */
static double *gj_inverse(int n, const double *a, int lda)
{
  double *w = alloc_d((frond_index)n * 2 * n);
  for (int i = 0; i < n; i++) {
    for (int j = 0; j < n; j++) w[i * 2 * n + j] = a[i + j * lda];
    w[i * 2 * n + n + i] = 1;
  }
  for (int c = 0; c < n; c++) {
    int p = c;
    for (int r = c + 1; r < n; r++)
      if (fabs(w[r * 2 * n + c]) > fabs(w[p * 2 * n + c])) p = r;
    ck_assert(w[p * 2 * n + c] != 0);
    for (int j = 0; j < 2 * n; j++) {
      double t = w[c * 2 * n + j];
      w[c * 2 * n + j] = w[p * 2 * n + j];
      w[p * 2 * n + j] = t;
    }
    double piv = w[c * 2 * n + c];
    for (int j = 0; j < 2 * n; j++) w[c * 2 * n + j] /= piv;
    for (int r = 0; r < n; r++) {
      if (r == c) continue;
      double f = w[r * 2 * n + c];
      if (f == 0) continue;
      for (int j = 0; j < 2 * n; j++) w[r * 2 * n + j] -= f * w[c * 2 * n + j];
    }
  }
  double *inv = alloc_d((frond_index)n * n);
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) inv[i + j * n] = w[i * 2 * n + n + j];
  free(w);
  return inv;
}

/* Factor and solve one right-hand side; returns the factor status and
 * leaves the solution in x (a copy of b on entry). */
static frond_status factor_solve(const frond_solver *s, const frond_matrix *A,
                                 const frond_solver_options *o, const double *b, double *x,
                                 frond_factor **keep)
{
  frond_factor *f = NULL;
  frond_error err;
  frond_status st = frond_factor_create(&f, s, A, o, &err);
  if (st < 0) {
    ck_assert_ptr_null(f);
    ck_assert_int_eq(err.code, st);
    ck_assert(strlen(err.message) > 0);
    if (keep) *keep = NULL;
    return st;
  }
  ck_assert_ptr_nonnull(f);
  ck_assert_int_eq(err.code, st);
  memcpy(x, b, (size_t)A->n * sizeof *x);
  ck_assert_int_eq(frond_factor_solve(f, 1, x, A->n, &err), FROND_OK);
  if (keep) *keep = f;
  else frond_factor_destroy(&f);
  return st;
}

/* Householder reflector I - 2 v v^T / v^T v from a random v: an exact-enough orthogonal matrix. */
static double *reflector(int n, unsigned long long seed)
{
  double *v = random_vector(n, seed), vv = 0;
  for (int i = 0; i < n; i++) vv += v[i] * v[i];
  double *q = alloc_d((frond_index)n * n);
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) q[i + j * n] = (i == j) - 2 * v[i] * v[j] / vv;
  free(v);
  return q;
}

/* a = P diag(d) Q^T for orthogonal P, Q (n x n). */
static double *with_spectrum(int n, const double *d, const double *p, const double *q)
{
  double *a = alloc_d((frond_index)n * n);
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) {
      double sum = 0;
      for (int k = 0; k < n; k++) sum += p[i + k * n] * d[k] * q[j + k * n];
      a[i + j * n] = sum;
    }
  return a;
}

/* The 3x3 block M = L D L^T with dyadic L and D, so that elimination on
 * [[M, M], [M, M]] is exact in binary floating point: the rank-3 6x6 test
 * matrix then has an exactly zero pivot, not a rounded 1e-16. */
static void rank3_block(double m[9])
{
  const double l[9] = {1, 0.5, -0.25, 0, 1, 0.5, 0, 0, 1}; /* column-major, unit lower */
  const double d[3] = {4, 2, 1};
  for (int j = 0; j < 3; j++)
    for (int i = 0; i < 3; i++) {
      double sum = 0;
      for (int k = 0; k < 3; k++) sum += l[i + k * 3] * d[k] * l[j + k * 3];
      m[i + j * 3] = sum;
    }
}

static double *rank3_matrix(double m[9])
{
  rank3_block(m);
  double *a = alloc_d(36);
  for (int j = 0; j < 6; j++)
    for (int i = 0; i < 6; i++) a[i + j * 6] = m[i % 3 + (j % 3) * 3];
  return a;
}

/* ---- solves ---------------------------------------------------------------------------------- */

START_TEST(test_options_default)
{
  frond_solver_options o;
  memset(&o, 0xff, sizeof o);
  frond_solver_options_default(&o);
  ck_assert_str_eq(o.ordering, "");
  ck_assert_int_eq(o.set_mask, 0);
  ck_assert_double_eq(o.tsvd_tol, 1e-14);
  ck_assert_double_eq(o.warn_rcond, 1e-13);
  frond_solver_options_default(NULL); /* must not crash */
}
END_TEST

START_TEST(test_spd_all_solvers_agree)
{
  const int n = 40;
  double *a = random_spd(n, 7), *b = random_vector(n, 8);
  double *x[ALL_DENSE];
  frond_matrix A = dense(n, a, n, 1);
  for (int s = 0; s < ALL_DENSE; s++) {
    x[s] = alloc_d(n);
    ck_assert_int_eq(factor_solve(dense_solver(s), &A, NULL, b, x[s], NULL), FROND_OK);
    ck_assert_double_lt(rel_residual(n, a, n, x[s], b), 1e-14);
  }
  ck_assert_double_lt(rel_diff(n, x[1], x[0]), 1e-10);
  ck_assert_double_lt(rel_diff(n, x[2], x[0]), 1e-10);
  for (int s = 0; s < ALL_DENSE; s++) free(x[s]);
  free(a);
  free(b);
}
END_TEST

START_TEST(test_nonsymmetric_lu_tsvd_agree)
{
  const int n = 50;
  double *a = random_general(n, 11), *b = random_vector(n, 12);
  double *xl = alloc_d(n), *xt = alloc_d(n);
  frond_matrix A = dense(n, a, n, 0);
  ck_assert_int_eq(factor_solve(frond_solver_lu, &A, NULL, b, xl, NULL), FROND_OK);
  ck_assert_int_eq(factor_solve(frond_solver_tsvd, &A, NULL, b, xt, NULL), FROND_OK);
  ck_assert_double_lt(rel_residual(n, a, n, xl, b), 1e-14);
  ck_assert_double_lt(rel_residual(n, a, n, xt, b), 1e-13);
  ck_assert_double_lt(rel_diff(n, xt, xl), 1e-10);
  free(a);
  free(b);
  free(xl);
  free(xt);
}
END_TEST

/* The systems tsvd exists for: a kernel matrix; with small c it is well
 * conditioned, and then truncation must not change the answer. */
START_TEST(test_tsvd_equals_lu_gaussian_rbf)
{
  const int n = 30;
  const double c = 0.05;
  double *xy = test_random_sites(n, 3), *a = alloc_d(n * n), *b = alloc_d(n);
  for (int j = 0; j < n; j++) {
    for (int i = 0; i < n; i++) {
      double dx = xy[2 * i] - xy[2 * j], dy = xy[2 * i + 1] - xy[2 * j + 1];
      a[i + j * n] = exp(-(dx * dx + dy * dy) / (c * c));
    }
    b[j] = test_function(1, xy[2 * j], xy[2 * j + 1]);
  }
  frond_matrix A = dense(n, a, n, 1);
  double *xl = alloc_d(n), *xt = alloc_d(n), *xc = alloc_d(n);
  frond_factor *f = NULL;
  ck_assert_int_eq(factor_solve(frond_solver_lu, &A, NULL, b, xl, &f), FROND_OK);
  ck_assert_double_gt(frond_factor_rcond(f), 1e-6); /* the premise: well conditioned */
  frond_factor_destroy(&f);
  ck_assert_int_eq(factor_solve(frond_solver_tsvd, &A, NULL, b, xt, &f), FROND_OK);
  ck_assert_int_eq(frond_factor_rank(f), n);
  frond_factor_destroy(&f);
  ck_assert_int_eq(factor_solve(frond_solver_cholesky, &A, NULL, b, xc, NULL), FROND_OK);
  ck_assert_double_lt(rel_diff(n, xt, xl), 1e-10);
  ck_assert_double_lt(rel_diff(n, xc, xl), 1e-10);
  ck_assert_double_lt(rel_residual(n, a, n, xt, b), 1e-13);
  free(xy);
  free(a);
  free(b);
  free(xl);
  free(xt);
  free(xc);
}
END_TEST

/* Several right-hand sides in a block with ldb > n: every column solved,
 * the padding rows untouched; also past tsvd's internal block of columns. */
START_TEST(test_many_rhs_ldb)
{
  const int n = 20, ldb = 25;
  const int counts[2] = {7, 300};
  double *spd = random_spd(n, 21), *gen = random_general(n, 22);
  for (int ci = 0; ci < 2; ci++) {
    int nrhs = counts[ci];
    double *b = alloc_d(ldb * nrhs), *x = alloc_d(ldb * nrhs);
    unsigned long long seed = 23;
    for (int i = 0; i < ldb * nrhs; i++) b[i] = 2 * test_uniform(&seed) - 1;
    for (int s = 0; s < ALL_DENSE + 1; s++) {
      /* the fourth pass: tsvd on the nonsymmetric matrix (the dgesdd path) */
      const frond_solver *sol = s < ALL_DENSE ? dense_solver(s) : frond_solver_tsvd;
      const double *a = s < ALL_DENSE ? spd : gen;
      frond_matrix A = dense(n, a, n, s < ALL_DENSE);
      frond_factor *f = NULL;
      ck_assert_int_eq(frond_factor_create(&f, sol, &A, NULL, NULL), FROND_OK);
      memcpy(x, b, sizeof *x * (size_t)(ldb * nrhs));
      for (int j = 0; j < nrhs; j++)
        for (int i = n; i < ldb; i++) x[i + j * ldb] = 12345.0 + j;
      ck_assert_int_eq(frond_factor_solve(f, nrhs, x, ldb, NULL), FROND_OK);
      for (int j = 0; j < nrhs; j++) {
        ck_assert_double_lt(rel_residual(n, a, n, x + j * ldb, b + j * ldb), 1e-13);
        for (int i = n; i < ldb; i++) ck_assert_double_eq(x[i + j * ldb], 12345.0 + j);
      }
      frond_factor_destroy(&f);
    }
    free(b);
    free(x);
  }
  free(spd);
  free(gen);
}
END_TEST

START_TEST(test_inverse_diag)
{
  const int n = 25;
  double *spd = random_spd(n, 31), *gen = random_general(n, 32), *d = alloc_d(n);
  double *ispd = gj_inverse(n, spd, n), *igen = gj_inverse(n, gen, n);
  for (int s = 0; s < ALL_DENSE + 2; s++) {
    /* lu, cholesky, tsvd on the SPD matrix; then lu and tsvd on the general one */
    const frond_solver *sol = s < ALL_DENSE    ? dense_solver(s)
                              : s == ALL_DENSE ? frond_solver_lu
                                               : frond_solver_tsvd;
    int sym = s < ALL_DENSE;
    frond_matrix A = dense(n, sym ? spd : gen, n, sym);
    const double *inv = sym ? ispd : igen;
    frond_factor *f = NULL;
    ck_assert_int_eq(frond_factor_create(&f, sol, &A, NULL, NULL), FROND_OK);
    for (int i = 0; i < n; i++) d[i] = NAN;
    ck_assert_int_eq(frond_factor_inverse_diag(f, d, NULL), FROND_OK);
    for (int i = 0; i < n; i++)
      ck_assert_double_eq_tol(d[i], inv[i + i * n], 1e-10 * fabs(inv[i + i * n]));
    /* the factor must still solve correctly after inverse_diag */
    double *b = random_vector(n, 33 + s), *x = alloc_d(n);
    memcpy(x, b, sizeof *x * n);
    ck_assert_int_eq(frond_factor_solve(f, 1, x, n, NULL), FROND_OK);
    ck_assert_double_lt(rel_residual(n, A.a, n, x, b), 1e-13);
    free(b);
    free(x);
    frond_factor_destroy(&f);
  }
  free(spd);
  free(gen);
  free(ispd);
  free(igen);
  free(d);
}
END_TEST

/* ---- singular and ill-conditioned systems ---------------------------------------------------- */

/* A = J (x) M with J the 2x2 all-ones: rank 3, pinv(A) = J/4 (x) M^-1, so the
 * least-norm solution is x_top = x_bottom = M^-1 (b_top + b_bottom) / 4. */
START_TEST(test_rank3_symmetric)
{
  double m[9];
  double *a = rank3_matrix(m), *minv = gj_inverse(3, m, 3);
  double b[6] = {1, -2, 0.5, 3, 0.25, -1}, x[6], d[6];
  frond_matrix A = dense(6, a, 6, 1);
  frond_factor *f = NULL;
  frond_error err;

  ck_assert_int_eq(frond_factor_create(&f, frond_solver_tsvd, &A, NULL, &err),
                   FROND_WARN_RANK_DEFICIENT);
  ck_assert_ptr_nonnull(f);
  ck_assert_int_eq(err.code, FROND_WARN_RANK_DEFICIENT);
  ck_assert_ptr_nonnull(strstr(err.message, "kept 3 of 6"));
  ck_assert_int_eq(frond_factor_rank(f), 3);
  ck_assert_int_eq(frond_factor_n(f), 6);
  ck_assert_double_lt(frond_factor_rcond(f), 1e-14);
  memcpy(x, b, sizeof x);
  ck_assert_int_eq(frond_factor_solve(f, 1, x, 6, NULL), FROND_OK);
  for (int i = 0; i < 3; i++) {
    double want = 0;
    for (int k = 0; k < 3; k++) want += minv[i + k * 3] * (b[k] + b[k + 3]) / 4;
    ck_assert_double_eq_tol(x[i], want, 1e-12);
    ck_assert_double_eq_tol(x[i + 3], want, 1e-12);
  }
  ck_assert_int_eq(frond_factor_inverse_diag(f, d, NULL), FROND_OK);
  for (int i = 0; i < 6; i++) ck_assert_double_eq_tol(d[i], minv[i % 3 + (i % 3) * 3] / 4, 1e-12);
  frond_factor_destroy(&f);

  ck_assert_int_eq(frond_factor_create(&f, frond_solver_lu, &A, NULL, &err), FROND_ERR_SINGULAR);
  ck_assert_ptr_null(f);
  ck_assert_int_eq(err.code, FROND_ERR_SINGULAR);
  ck_assert_str_eq(err.message, "lu: matrix is singular: U(4,4) = 0");

  ck_assert_int_eq(frond_factor_create(&f, frond_solver_cholesky, &A, NULL, &err),
                   FROND_ERR_NOT_POSDEF);
  ck_assert_ptr_null(f);
  ck_assert_str_eq(err.message, "cholesky: not positive definite: leading minor 4");
  free(a);
  free(minv);
}
END_TEST

/* A nonsymmetric matrix with an exactly zero column j: its null space is e_j,
 * so the least-norm solution has x_j = 0 and satisfies the normal equations. */
START_TEST(test_exactly_singular)
{
  const int n = 8, zc = 4;
  double *a = random_general(n, 41), *b = random_vector(n, 42), *x = alloc_d(n);
  for (int i = 0; i < n; i++) a[i + zc * n] = 0;
  frond_matrix A = dense(n, a, n, 0);
  frond_factor *f = NULL;
  frond_error err;
  ck_assert_int_eq(frond_factor_create(&f, frond_solver_lu, &A, NULL, &err), FROND_ERR_SINGULAR);
  ck_assert_ptr_null(f);
  ck_assert_ptr_nonnull(strstr(err.message, "U(5,5) = 0"));

  ck_assert_int_eq(factor_solve(frond_solver_tsvd, &A, NULL, b, x, &f), FROND_WARN_RANK_DEFICIENT);
  ck_assert_int_eq(frond_factor_rank(f), n - 1);
  ck_assert(all_finite(n, x));
  ck_assert_double_eq_tol(x[zc], 0, 1e-13);
  for (int j = 0; j < n; j++) { /* A^T (A x - b) = 0 */
    double g = 0;
    for (int i = 0; i < n; i++) {
      double r = -b[i];
      for (int k = 0; k < n; k++) r += a[i + k * n] * x[k];
      g += a[i + j * n] * r;
    }
    ck_assert_double_eq_tol(g, 0, 1e-12);
  }
  frond_factor_destroy(&f);
  free(a);
  free(b);
  free(x);
}
END_TEST

START_TEST(test_zero_matrix_tsvd)
{
  const int n = 5;
  double a[25] = {0}, b[5] = {1, 2, 3, 4, 5}, x[5], d[5];
  for (int sym = 0; sym <= 1; sym++) {
    frond_matrix A = dense(n, a, n, sym);
    frond_factor *f = NULL;
    ck_assert_int_eq(factor_solve(frond_solver_tsvd, &A, NULL, b, x, &f),
                     FROND_WARN_RANK_DEFICIENT);
    ck_assert_int_eq(frond_factor_rank(f), 0);
    ck_assert_double_eq(frond_factor_rcond(f), 0);
    for (int i = 0; i < n; i++) ck_assert_double_eq(x[i], 0);
    ck_assert_int_eq(frond_factor_inverse_diag(f, d, NULL), FROND_OK);
    for (int i = 0; i < n; i++) ck_assert_double_eq(d[i], 0);
    frond_factor_destroy(&f);
  }
}
END_TEST

START_TEST(test_cholesky_indefinite)
{
  double a2[4] = {1, 2, 2, 1}; /* eigenvalues 3 and -1 */
  frond_matrix A = dense(2, a2, 2, 1);
  frond_factor *f = NULL;
  frond_error err;
  ck_assert_int_eq(frond_factor_create(&f, frond_solver_cholesky, &A, NULL, &err),
                   FROND_ERR_NOT_POSDEF);
  ck_assert_ptr_null(f);
  ck_assert_int_eq(err.code, FROND_ERR_NOT_POSDEF);
  ck_assert_str_eq(err.message, "cholesky: not positive definite: leading minor 2");

  /* an SPD matrix with one entry made negative on the diagonal fails at that minor */
  const int n = 12;
  double *a = random_spd(n, 51);
  a[7 + 7 * n] = -1;
  A = dense(n, a, n, 1);
  ck_assert_int_eq(frond_factor_create(&f, frond_solver_cholesky, &A, NULL, &err),
                   FROND_ERR_NOT_POSDEF);
  ck_assert_ptr_nonnull(strstr(err.message, "leading minor 8"));
  /* lu and tsvd handle the same indefinite matrix */
  ck_assert_int_eq(frond_factor_create(&f, frond_solver_lu, &A, NULL, NULL), FROND_OK);
  frond_factor_destroy(&f);
  ck_assert_int_eq(frond_factor_create(&f, frond_solver_tsvd, &A, NULL, NULL), FROND_OK);
  frond_factor_destroy(&f);
  free(a);
}
END_TEST

static void hilbert(int n, double *a, double *b)
{
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) a[i + j * n] = 1.0 / (i + j + 1);
  for (int i = 0; i < n; i++) {
    b[i] = 0;
    for (int j = 0; j < n; j++) b[i] += a[i + j * n];
  }
}

/* H10 (rcond ~ 1e-14): lu solves it and warns. */
START_TEST(test_hilbert10_warns)
{
  const int n = 10;
  double a[10 * 10], b[10];
  hilbert(n, a, b);
  frond_matrix A = dense(n, a, n, 1);
  frond_factor *f = NULL;
  frond_error err;
  ck_assert_int_eq(frond_factor_create(&f, frond_solver_lu, &A, NULL, &err),
                   FROND_WARN_ILL_CONDITIONED);
  ck_assert_ptr_nonnull(f);
  ck_assert_int_eq(err.code, FROND_WARN_ILL_CONDITIONED);
  ck_assert_ptr_nonnull(strstr(err.message, "lu: ill-conditioned, rcond = "));
  ck_assert_double_lt(frond_factor_rcond(f), 1e-13);
  ck_assert_double_gt(frond_factor_rcond(f), 0);
  ck_assert_int_eq(frond_factor_rank(f), n);
  frond_factor_destroy(&f);
}
END_TEST

/* H14 (rcond ~ 1e-19, below eps): singular to working precision for lu and
 * cholesky; tsvd truncates and stays finite. */
START_TEST(test_hilbert14)
{
  const int n = 14;
  double a[14 * 14], b[14], x[14];
  hilbert(n, a, b);
  frond_matrix A = dense(n, a, n, 1);
  frond_factor *f = NULL;
  frond_error err;
  ck_assert_int_eq(frond_factor_create(&f, frond_solver_lu, &A, NULL, &err), FROND_ERR_SINGULAR);
  ck_assert_ptr_null(f);
  ck_assert_ptr_nonnull(strstr(err.message, "singular to working precision"));
  ck_assert_int_eq(frond_factor_create(&f, frond_solver_cholesky, &A, NULL, &err) < 0, 1);
  ck_assert_ptr_null(f);

  frond_status st = factor_solve(frond_solver_tsvd, &A, NULL, b, x, &f);
  ck_assert_int_eq(st, FROND_WARN_RANK_DEFICIENT); /* H14 has eigenvalues below 1e-14 max */
  ck_assert_int_lt(frond_factor_rank(f), n);
  ck_assert_int_gt(frond_factor_rank(f), n / 2);
  ck_assert_double_lt(frond_factor_rcond(f), 1e-13);
  ck_assert(all_finite(n, x));
  /* b = H 1 lies almost in the kept subspace, so the truncated solve still fits it */
  ck_assert_double_lt(rel_residual(n, a, n, x, b), 1e-12);
  frond_factor_destroy(&f);
}
END_TEST

/* Spectrum 1, 1e-2, ..., 1e-10 behind random reflectors: the rank follows tsvd_tol. */
START_TEST(test_tsvd_tol_changes_rank)
{
  const int n = 6;
  const double spec[6] = {1, 1e-2, 1e-4, 1e-6, 1e-8, 1e-10};
  double *p = reflector(n, 61), *q = reflector(n, 62);
  double *asym = with_spectrum(n, spec, p, p), *agen = with_spectrum(n, spec, p, q);
  const double tols[4] = {0, 1e-9, 1e-5, 1e-3};
  const int ranks[4] = {6, 5, 3, 2};
  for (int sym = 0; sym <= 1; sym++) {
    frond_matrix A = dense(n, sym ? asym : agen, n, sym);
    for (int t = 0; t < 4; t++) {
      frond_solver_options o;
      frond_solver_options_default(&o);
      o.tsvd_tol = tols[t]; /* 0: the default, 1e-14 */
      frond_factor *f = NULL;
      frond_status st = frond_factor_create(&f, frond_solver_tsvd, &A, &o, NULL);
      ck_assert_int_eq(st, ranks[t] == n ? FROND_OK : FROND_WARN_RANK_DEFICIENT);
      ck_assert_int_eq(frond_factor_rank(f), ranks[t]);
      /* rcond covers all values, truncated or not */
      ck_assert_double_eq_tol(frond_factor_rcond(f), 1e-10, 1e-15);
      frond_factor_destroy(&f);
    }
  }
  free(p);
  free(q);
  free(asym);
  free(agen);
}
END_TEST

START_TEST(test_rcond_well_conditioned)
{
  const int n = 6;
  double a[36] = {0};
  for (int i = 0; i < n; i++) a[i + i * n] = ldexp(1.0, -i); /* 1, 1/2, ..., 1/32 */
  frond_matrix A = dense(n, a, n, 1);
  for (int s = 0; s < ALL_DENSE; s++) {
    frond_factor *f = NULL;
    ck_assert_int_eq(frond_factor_create(&f, dense_solver(s), &A, NULL, NULL), FROND_OK);
    double r = frond_factor_rcond(f);
    ck_assert_double_gt(r, 0);
    ck_assert_double_le(r, 1);
    /* a diagonal matrix has rcond 1/32 in the 1-norm and the 2-norm alike */
    ck_assert_double_eq_tol(r, 1.0 / 32, 1e-14);
    ck_assert_int_eq(frond_factor_rank(f), n);
    frond_factor_destroy(&f);
  }
  double *spd = random_spd(30, 71);
  A = dense(30, spd, 30, 1);
  for (int s = 0; s < ALL_DENSE; s++) {
    frond_factor *f = NULL;
    ck_assert_int_eq(frond_factor_create(&f, dense_solver(s), &A, NULL, NULL), FROND_OK);
    ck_assert_double_gt(frond_factor_rcond(f), 1e-3);
    ck_assert_double_le(frond_factor_rcond(f), 1);
    frond_factor_destroy(&f);
  }
  free(spd);
}
END_TEST

/* warn_rcond is honoured: the same matrix warns under a stricter threshold. */
START_TEST(test_warn_rcond_option)
{
  double a[9] = {1, 0, 0, 0, 0.25, 0, 0, 0, 0.125};
  frond_matrix A = dense(3, a, 3, 1);
  frond_solver_options o;
  frond_solver_options_default(&o);
  o.warn_rcond = 0.5;
  for (int s = 0; s < ALL_DENSE; s++) {
    frond_factor *f = NULL;
    frond_error err;
    ck_assert_int_eq(frond_factor_create(&f, dense_solver(s), &A, NULL, &err), FROND_OK);
    ck_assert_int_eq(err.code, FROND_OK);
    frond_factor_destroy(&f);
    ck_assert_int_eq(frond_factor_create(&f, dense_solver(s), &A, &o, &err),
                     FROND_WARN_ILL_CONDITIONED);
    ck_assert_ptr_nonnull(f);
    ck_assert_ptr_nonnull(strstr(err.message, "rcond = 0.125"));
    frond_factor_destroy(&f);
  }
}
END_TEST

/* ---- registry -------------------------------------------------------------------------------- */

START_TEST(test_registry)
{
  ck_assert_ptr_eq(frond_solver_by_name("lu"), frond_solver_lu);
  ck_assert_ptr_eq(frond_solver_by_name("cholesky"), frond_solver_cholesky);
  ck_assert_ptr_eq(frond_solver_by_name("tsvd"), frond_solver_tsvd);
  ck_assert_str_eq(frond_solver_lu->name, "lu");
  ck_assert_str_eq(frond_solver_cholesky->name, "cholesky");
  ck_assert_str_eq(frond_solver_tsvd->name, "tsvd");
  ck_assert_ptr_null(frond_solver_by_name(NULL));
  ck_assert_ptr_null(frond_solver_by_name("nope"));
  ck_assert_ptr_null(frond_solver_by_name("LU"));
  ck_assert_ptr_null(frond_solver_by_name(""));

  int count = 0;
  for (const frond_solver *s; (s = frond_solver_at(count)) != NULL; count++) {
    ck_assert_ptr_eq(frond_solver_by_name(s->name), s);
    ck_assert_ptr_nonnull(s->description);
    ck_assert(s->analyze != NULL);
    ck_assert(s->numeric != NULL);
    ck_assert(s->solve != NULL);
    ck_assert(s->info != NULL);
    ck_assert_ptr_null(frond_solver_unavailable(s->name)); /* built: nothing missing */
    /* a build lists only what it has: a distributed back end is the only one
     * that may run across ranks, a sparse one takes CSC */
    if (s->flags & FROND_SOLVER_NEEDS_SPD) ck_assert(s->flags & FROND_SOLVER_NEEDS_SYMMETRIC);
  }
  ck_assert_int_ge(count, 4);
  ck_assert_ptr_null(frond_solver_at(-1));
  ck_assert_ptr_null(frond_solver_at(count));

  /* the optional ones: either registered or said to be missing, never both */
  const char *optional[] = {"cholmod", "umfpack", "petsc"};
  for (int i = 0; i < 3; i++)
    ck_assert_int_eq(frond_solver_by_name(optional[i]) != NULL,
                     frond_solver_unavailable(optional[i]) == NULL);
  ck_assert_ptr_null(frond_solver_unavailable("nope"));
  ck_assert_ptr_null(frond_solver_unavailable(NULL));

  ck_assert(frond_solver_has(frond_solver_tsvd, FROND_SOLVER_DENSE | FROND_SOLVER_RANK_REVEALING));
  ck_assert(frond_solver_has(frond_solver_cholesky, FROND_SOLVER_DENSE | FROND_SOLVER_NEEDS_SPD));
  ck_assert(frond_solver_has(frond_solver_ldlt, FROND_SOLVER_DENSE | FROND_SOLVER_NEEDS_SYMMETRIC));
  ck_assert(!frond_solver_has(frond_solver_ldlt, FROND_SOLVER_NEEDS_SPD));
  ck_assert(frond_solver_has(frond_solver_lu, FROND_SOLVER_DENSE));
  ck_assert(!frond_solver_has(frond_solver_lu, FROND_SOLVER_NEEDS_SYMMETRIC));
  ck_assert(!frond_solver_has(NULL, 0));
  /* lookups by capability */
  ck_assert_ptr_eq(frond_solver_find(FROND_SOLVER_DENSE | FROND_SOLVER_RANK_REVEALING, 0),
                   frond_solver_tsvd);
  ck_assert_ptr_eq(frond_solver_find(FROND_SOLVER_DENSE, FROND_SOLVER_RANK_REVEALING),
                   frond_solver_lu);
  ck_assert_ptr_null(frond_solver_find(FROND_SOLVER_DENSE, FROND_SOLVER_DENSE));
}
END_TEST

/* ---- argument errors and lifecycle ---------------------------------------------------------- */

START_TEST(test_invalid_create)
{
  double a[4] = {2, 0, 0, 2};
  frond_matrix A = dense(2, a, 2, 1);
  frond_factor *f = (frond_factor *)&A; /* poison: create must reset it to NULL */
  frond_error err;

  ck_assert_int_eq(frond_factor_create(NULL, frond_solver_lu, &A, NULL, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_factor_create(&f, NULL, &A, NULL, &err), FROND_ERR_INVALID);
  ck_assert_ptr_null(f);
  ck_assert_int_eq(err.code, FROND_ERR_INVALID);
  for (int s = 0; s < ALL_DENSE; s++) {
    const frond_solver *sol = dense_solver(s);
    ck_assert_int_eq(frond_factor_create(&f, sol, NULL, NULL, &err), FROND_ERR_INVALID);

    frond_matrix B = A;
    B.n = 0;
    ck_assert_int_eq(frond_factor_create(&f, sol, &B, NULL, &err), FROND_ERR_INVALID);
    ck_assert_ptr_nonnull(strstr(err.message, sol->name));
    B = A;
    B.lda = 1;
    ck_assert_int_eq(frond_factor_create(&f, sol, &B, NULL, &err), FROND_ERR_INVALID);
    ck_assert_ptr_nonnull(strstr(err.message, "lda"));
    B = A;
    B.a = NULL;
    ck_assert_int_eq(frond_factor_create(&f, sol, &B, NULL, &err), FROND_ERR_INVALID);
    B = A;
    B.format = (frond_matrix_format)7;
    ck_assert_int_eq(frond_factor_create(&f, sol, &B, NULL, &err), FROND_ERR_INVALID);

    /* a well-formed CSC identity is still the wrong format for a dense solver */
    frond_index colptr[3] = {0, 1, 2}, rowind[2] = {0, 1};
    double values[2] = {1, 1};
    frond_matrix C;
    memset(&C, 0, sizeof C);
    C.format = FROND_MATRIX_CSC;
    C.n = 2;
    C.symmetric = 1;
    C.colptr = colptr;
    C.rowind = rowind;
    C.values = values;
    ck_assert_int_eq(frond_factor_create(&f, sol, &C, NULL, &err), FROND_ERR_UNSUPPORTED);
    ck_assert_int_eq(err.code, FROND_ERR_UNSUPPORTED);

    /* too large for LAPACK's int: refused before any entry is read */
    B = A;
    B.n = (frond_index)INT_MAX + 1;
    B.lda = B.n;
    ck_assert_int_eq(frond_factor_create(&f, sol, &B, NULL, &err), FROND_ERR_RANGE);

    /* a non-finite entry */
    double bad[4] = {1, 0, 0, NAN};
    B = dense(2, bad, 2, 1);
    ck_assert_int_eq(frond_factor_create(&f, sol, &B, NULL, &err), FROND_ERR_INVALID);
    ck_assert_ptr_nonnull(strstr(err.message, "A(2,2)"));
    ck_assert_ptr_null(f);
  }
  /* cholesky needs a matrix flagged symmetric */
  frond_matrix N = dense(2, a, 2, 0);
  ck_assert_int_eq(frond_factor_create(&f, frond_solver_cholesky, &N, NULL, &err),
                   FROND_ERR_UNSUPPORTED);
  ck_assert_ptr_null(f);
  /* a NULL error record is allowed */
  ck_assert_int_eq(frond_factor_create(&f, frond_solver_lu, NULL, NULL, NULL), FROND_ERR_INVALID);
}
END_TEST

START_TEST(test_invalid_solve_and_accessors)
{
  double a[4] = {2, 1, 1, 3}, b[4] = {1, 2, 3, 4}, d[2];
  frond_matrix A = dense(2, a, 2, 1);
  frond_factor *f = NULL;
  frond_error err;
  ck_assert_int_eq(frond_factor_create(&f, frond_solver_lu, &A, NULL, &err), FROND_OK);
  ck_assert_int_eq(err.code, FROND_OK);

  ck_assert_int_eq(frond_factor_solve(NULL, 1, b, 2, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_factor_solve(f, 1, NULL, 2, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_factor_solve(f, -1, b, 2, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_factor_solve(f, 1, b, 1, &err), FROND_ERR_INVALID);
  ck_assert_ptr_nonnull(strstr(err.message, "ldb"));
  ck_assert_int_eq(frond_factor_solve(f, (frond_index)INT_MAX + 1, b, 2, &err), FROND_ERR_RANGE);
  ck_assert_int_eq(frond_factor_solve(f, 0, NULL, 2, &err), FROND_OK); /* nothing to do */
  ck_assert_double_eq(b[0], 1); /* untouched by the failed calls */
  ck_assert_double_eq(b[1], 2);
  ck_assert_int_eq(frond_factor_inverse_diag(NULL, d, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_factor_inverse_diag(f, NULL, &err), FROND_ERR_INVALID);

  /* two right-hand sides with ldb = 2 after the failures: the factor still works */
  ck_assert_int_eq(frond_factor_solve(f, 2, b, 2, &err), FROND_OK);
  ck_assert_double_eq_tol(b[0], 0.2, 1e-15); /* [2 1; 1 3] x = [1; 2] */
  ck_assert_double_eq_tol(b[1], 0.6, 1e-15);
  ck_assert_double_eq_tol(b[2], 1.0, 1e-15); /* [2 1; 1 3] x = [3; 4] */
  ck_assert_double_eq_tol(b[3], 1.0, 1e-15);

  ck_assert_ptr_eq(frond_factor_solver(f), frond_solver_lu);
  ck_assert_int_eq(frond_factor_n(f), 2);
  ck_assert_int_eq(frond_factor_n(NULL), 0);
  ck_assert_int_eq(frond_factor_rank(NULL), 0);
  ck_assert(isnan(frond_factor_rcond(NULL)));
  ck_assert_ptr_null(frond_factor_solver(NULL));
  frond_factor_destroy(&f);
}
END_TEST

/* A back end without inverse_diag reports UNSUPPORTED through the factor face. */
static frond_solver no_diag_solver; /* test-program state, filled in the test */

START_TEST(test_inverse_diag_unsupported)
{
  no_diag_solver = *frond_solver_lu;
  no_diag_solver.name = "lu-nodiag";
  no_diag_solver.inverse_diag = NULL;
  double a[4] = {2, 0, 0, 2}, d[2];
  frond_matrix A = dense(2, a, 2, 1);
  frond_factor *f = NULL;
  frond_error err;
  ck_assert_int_eq(frond_factor_create(&f, &no_diag_solver, &A, NULL, &err), FROND_OK);
  ck_assert_int_eq(frond_factor_inverse_diag(f, d, &err), FROND_ERR_UNSUPPORTED);
  ck_assert_ptr_nonnull(strstr(err.message, "lu-nodiag"));
  frond_factor_destroy(&f);
}
END_TEST

START_TEST(test_destroy_null_safe)
{
  frond_factor_destroy(NULL);
  frond_factor *f = NULL;
  frond_factor_destroy(&f);
  ck_assert_ptr_null(f);
  double a[1] = {4};
  frond_matrix A = dense(1, a, 1, 1);
  for (int s = 0; s < ALL_DENSE; s++) {
    ck_assert_int_eq(frond_factor_create(&f, dense_solver(s), &A, NULL, NULL), FROND_OK);
    ck_assert_ptr_nonnull(f);
    double x = 2;
    ck_assert_int_eq(frond_factor_solve(f, 1, &x, 1, NULL), FROND_OK);
    ck_assert_double_eq_tol(x, 0.5, 1e-15);
    frond_factor_destroy(&f);
    ck_assert_ptr_null(f);
    frond_factor_destroy(&f); /* twice: still fine */
  }
}
END_TEST

/* The descriptor entry points used directly, as other modules may. */
START_TEST(test_backend_direct)
{
  const int n = 10;
  double *a = random_spd(n, 81), *b = random_vector(n, 82), *x = alloc_d(n);
  frond_matrix A = dense(n, a, n, 1);
  frond_solver_options o;
  frond_solver_options_default(&o); /* back ends receive resolved options */
  for (int s = 0; s < ALL_DENSE; s++) {
    const frond_solver *sol = dense_solver(s);
    void *state = NULL;
    ck_assert_int_eq(sol->analyze(&state, &A, &o, NULL), FROND_OK);
    ck_assert_ptr_nonnull(state);
    ck_assert_int_eq(sol->numeric(state, &A, NULL), FROND_OK);
    memcpy(x, b, sizeof *x * n);
    ck_assert_int_eq(sol->solve(state, 1, x, n, NULL), FROND_OK);
    ck_assert_double_lt(rel_residual(n, a, n, x, b), 1e-14);
    frond_factor_info info;
    memset(&info, 0, sizeof info);
    sol->info(state, &info);
    ck_assert_int_eq(info.rank, n);
    ck_assert_double_gt(info.rcond, 0);
    ck_assert_int_eq(sol->solve(state, 1, x, n - 1, NULL), FROND_ERR_INVALID);
    /* a second numeric factorization of other values, same order */
    frond_matrix B = A;
    B.lda = 0;
    ck_assert_int_eq(sol->numeric(state, &B, NULL), FROND_ERR_INVALID);
    sol->destroy(state);
  }
  free(a);
  free(b);
  free(x);
}
END_TEST

/* ---- LDL^T, owned buffers, refactorization, options ----------------------------------------- */

/* A symmetric indefinite saddle-point matrix [A P; P^T 0] of MQ
 * sqrt(c2 + r^2) on the n sites xy with linear polynomials, order n + 3. */
static double *saddle_at(int n, const double *xy, double c2)
{
  int N = n + 3;
  double *a = alloc_d((frond_index)N * N);
  for (int j = 0; j < n; j++) {
    for (int i = 0; i < n; i++) {
      double dx = xy[2 * i] - xy[2 * j], dy = xy[2 * i + 1] - xy[2 * j + 1];
      a[i + j * N] = sqrt(c2 + dx * dx + dy * dy);
    }
    double p[3] = {1, xy[2 * j], xy[2 * j + 1]};
    for (int k = 0; k < 3; k++) a[j + (n + k) * N] = a[(n + k) + j * N] = p[k];
  }
  return a;
}

/* saddle_at on n random sites. */
static double *saddle_c(int n, unsigned long long seed, double c2, int *order)
{
  double *xy = random_vector(2 * n, seed), *a = saddle_at(n, xy, c2);
  free(xy);
  *order = n + 3;
  return a;
}

static double *saddle(int n, unsigned long long seed, int *order)
{
  return saddle_c(n, seed, 0.25, order);
}

/* The right-hand side of the plane 0.3 - 1.1 x + 0.7 y at the sites of
 * saddle_c(n, seed, ...), with zero constraints. */
static double *plane_rhs(int n, unsigned long long seed)
{
  double *xy = random_vector(2 * n, seed), *b = alloc_d(n + 3);
  for (int i = 0; i < n; i++) b[i] = 0.3 - 1.1 * xy[2 * i] + 0.7 * xy[2 * i + 1];
  b[n] = b[n + 1] = b[n + 2] = 0;
  free(xy);
  return b;
}

/* How far the MQ interpolant with coefficients x (of saddle_c(n, seed,
 * c2)) is from plane_rhs's plane, at 50 random points. */
static double plane_miss(int n, unsigned long long seed, double c2, const double *x)
{
  double *xy = random_vector(2 * n, seed), *z = random_vector(100, seed + 1), worst = 0;
  for (int q = 0; q < 50; q++) {
    double zx = z[2 * q], zy = z[2 * q + 1], s = x[n] + x[n + 1] * zx + x[n + 2] * zy;
    for (int j = 0; j < n; j++) {
      double dx = zx - xy[2 * j], dy = zy - xy[2 * j + 1];
      s += x[j] * sqrt(c2 + dx * dx + dy * dy);
    }
    worst = fmax(worst, fabs(s - (0.3 - 1.1 * zx + 0.7 * zy)));
  }
  free(xy), free(z);
  return worst;
}

/* tsvd truncates a marked saddle matrix in the polynomials' null space: a
 * flat MQ (rank far below the order) still gives a plane its plane, which
 * the whole-matrix truncation keeps only by luck (test_linear_precision's
 * truncated row); and the frame's inverse diagonal is lu's where nothing
 * is truncated. */
START_TEST(test_tsvd_saddle_frame)
{
  const int n = 60;
  int N;
  double *a = saddle_c(n, 91, 1e6, &N), *b = plane_rhs(n, 91), *x = alloc_d(N);
  frond_matrix A = dense(N, a, N, 1);
  A.nconstraint = 3;
  A.definite_sign = -1;
  frond_factor *f = NULL;
  ck_assert_int_ge(factor_solve(frond_solver_tsvd, &A, NULL, b, x, &f), 0);
  ck_assert_int_lt(frond_factor_rank(f), N - 10);
  ck_assert_msg(plane_miss(n, 91, 1e6, x) < 1e-10, "missed by %g", plane_miss(n, 91, 1e6, x));
  frond_factor_info info;
  frond_factor_get_info(f, &info);
  ck_assert_ptr_nonnull(strstr(info.method, "null-space"));
  frond_factor_destroy(&f);
  free(a);
  /* well conditioned: the same diagonal of the inverse as lu */
  a = saddle(n, 93, &N);
  A = dense(N, a, N, 1);
  A.nconstraint = 3;
  A.definite_sign = -1;
  frond_factor *fu = NULL;
  double *dt = alloc_d(N), *du = alloc_d(N), *y = alloc_d(N);
  ck_assert_int_ge(factor_solve(frond_solver_tsvd, &A, NULL, b, x, &f), 0);
  ck_assert_int_ge(factor_solve(frond_solver_lu, &A, NULL, b, y, &fu), 0);
  ck_assert_int_eq(frond_factor_rank(f), N);
  ck_assert_int_eq(frond_factor_inverse_diag(f, dt, NULL), FROND_OK);
  ck_assert_int_eq(frond_factor_inverse_diag(fu, du, NULL), FROND_OK);
  double tol = 100 * 2.2e-16 / frond_factor_rcond(fu), dmax = 0, ymax = 0;
  for (int i = 0; i < N; i++) dmax = fmax(dmax, fabs(du[i])), ymax = fmax(ymax, fabs(y[i]));
  for (int i = 0; i < N; i++) {
    REQUIRE(fabs(dt[i] - du[i]) <= tol * dmax);
    REQUIRE(fabs(x[i] - y[i]) <= tol * ymax);
  }
  frond_factor_destroy(&f);
  frond_factor_destroy(&fu);
  free(a), free(b), free(x), free(y), free(dt), free(du);
}
END_TEST

/* Three sites a hair (2^-12) off a line and the polynomials of degree 1:
 * the frame's K22 is empty, and the plane's coefficients are as ill
 * conditioned as P.  tsvd's rcond says so (it said 1), and the values at
 * the sites are good to eps over it. */
START_TEST(test_tsvd_frame_rcond_of_p)
{
  const int n = 3, N = 6;
  const double xy[6] = {0, 0, 1, 0, 0.5, 0x1p-12}, f[3] = {0.25, -0.5, 0.75};
  double *a = saddle_at(n, xy, 1), b[6] = {f[0], f[1], f[2], 0, 0, 0}, x[6];
  frond_matrix A = dense(N, a, N, 1);
  A.nconstraint = 3;
  A.definite_sign = -1;
  frond_factor *f_t = NULL;
  ck_assert_int_ge(factor_solve(frond_solver_tsvd, &A, NULL, b, x, &f_t), 0);
  const double rc = frond_factor_rcond(f_t);
  ck_assert_msg(rc < 1e-3, "rcond %g for P of condition about 2^12", rc);
  ck_assert_msg(rc > 1e-7, "rcond %g", rc);
  for (int i = 0; i < n; i++) {
    double v = 0;
    for (int j = 0; j < N; j++) v += a[i + j * N] * x[j];
    ck_assert_msg(fabs(v - f[i]) <= 64 * 2.2e-16 / rc, "site %d: %g", i, v - f[i]);
  }
  frond_factor_destroy(&f_t);
  free(a);
}
END_TEST

/* auto: ldlt's null-space Cholesky on a well-conditioned marked saddle
 * matrix (tsvd's answer to rounding), tsvd itself on a flat one (its
 * answer exactly), and tsvd on an unmarked matrix. */
START_TEST(test_auto_chooses)
{
  const int n = 60;
  int N;
  const double c2[2] = {0.25, 1e6};
  for (int k = 0; k < 2; k++) {
    double *a = saddle_c(n, 91, c2[k], &N), *b = plane_rhs(n, 91), *x = alloc_d(N),
           *y = alloc_d(N);
    b[3] += 1; /* not a plane, so that the kernel part counts */
    frond_matrix A = dense(N, a, N, 1);
    A.nconstraint = 3;
    A.definite_sign = -1;
    frond_factor *fa = NULL, *ft = NULL;
    ck_assert_int_ge(factor_solve(frond_solver_auto, &A, NULL, b, x, &fa), 0);
    ck_assert_int_ge(factor_solve(frond_solver_tsvd, &A, NULL, b, y, &ft), 0);
    frond_factor_info info;
    frond_factor_get_info(fa, &info);
    if (k == 0) {
      ck_assert_msg(strstr(info.method, "Cholesky") != NULL, "method %s", info.method);
      ck_assert_int_eq(frond_factor_rank(ft), N);
      double tol = 100 * 2.2e-16 / frond_factor_rcond(fa), ymax = 0;
      for (int i = 0; i < N; i++) ymax = fmax(ymax, fabs(y[i]));
      for (int i = 0; i < N; i++) REQUIRE(fabs(x[i] - y[i]) <= tol * ymax);
    } else {
      ck_assert_msg(strstr(info.method, "dsyevd") != NULL, "method %s", info.method);
      ck_assert_int_eq(frond_factor_rank(fa), frond_factor_rank(ft));
      ck_assert_int_lt(frond_factor_rank(fa), N);
      for (int i = 0; i < N; i++) REQUIRE(x[i] == y[i]);
    }
    frond_factor_destroy(&fa);
    frond_factor_destroy(&ft);
    free(a), free(b), free(x), free(y);
  }
  /* unmarked: tsvd */
  double *p = random_spd(30, 5);
  frond_matrix P = dense(30, p, 30, 1);
  frond_factor *f = NULL;
  ck_assert_int_eq(frond_factor_create(&f, frond_solver_auto, &P, NULL, NULL), FROND_OK);
  frond_factor_info info;
  frond_factor_get_info(f, &info);
  ck_assert_msg(strstr(info.method, "auto: LAPACK dsyevd") != NULL, "method %s", info.method);
  frond_factor_destroy(&f);
  free(p);
}
END_TEST

START_TEST(test_ldlt_matches_lu_on_saddle)
{
  int N;
  double *a = saddle(60, 91, &N), *b = random_vector(N, 92), *x = alloc_d(N), *y = alloc_d(N);
  frond_matrix A = dense(N, a, N, 1);
  frond_factor *fl = NULL, *fu = NULL;
  ck_assert_int_ge(factor_solve(frond_solver_ldlt, &A, NULL, b, x, &fl), 0);
  ck_assert_int_ge(factor_solve(frond_solver_lu, &A, NULL, b, y, &fu), 0);
  ck_assert_double_lt(rel_residual(N, a, N, x, b), 1e-14);
  /* both backward stable: the solutions agree to what the conditioning allows */
  double ymax = 0, tol = 100 * 2.2e-16 / frond_factor_rcond(fu);
  for (int i = 0; i < N; i++) ymax = fmax(ymax, fabs(y[i]));
  for (int i = 0; i < N; i++) REQUIRE(fabs(x[i] - y[i]) <= tol * ymax);
  /* the same condition estimate to a factor of ten; the same inverse diagonal */
  double rl = frond_factor_rcond(fl), ru = frond_factor_rcond(fu);
  ck_assert_msg(rl > 0.1 * ru && rl < 10 * ru, "ldlt %g lu %g", rl, ru);
  double *dl = alloc_d(N), *du = alloc_d(N);
  ck_assert_int_eq(frond_factor_inverse_diag(fl, dl, NULL), FROND_OK);
  ck_assert_int_eq(frond_factor_inverse_diag(fu, du, NULL), FROND_OK);
  double dmax = 0;
  for (int i = 0; i < N; i++) dmax = fmax(dmax, fabs(du[i]));
  for (int i = 0; i < N; i++) REQUIRE(fabs(dl[i] - du[i]) <= tol * dmax);
  frond_factor_info info;
  frond_factor_get_info(fl, &info);
  ck_assert_ptr_nonnull(strstr(info.method, "dsytrf"));
  ck_assert_double_eq_tol(info.flops, (double)N * N * N / 3, 1);
  /* a saddle point has 2x2 pivots or negative ones: not SPD, Cholesky refuses */
  frond_factor *fc = NULL;
  ck_assert_int_eq(frond_factor_create(&fc, frond_solver_cholesky, &A, NULL, NULL),
                   FROND_ERR_NOT_POSDEF);
  /* ldlt needs the symmetric flag */
  frond_matrix U = dense(N, a, N, 0);
  ck_assert_int_eq(frond_factor_create(&fc, frond_solver_ldlt, &U, NULL, NULL),
                   FROND_ERR_UNSUPPORTED);
  /* exactly singular: two equal rows and columns */
  double z[16] = {1, 2, 1, 3, 2, 5, 2, 1, 1, 2, 1, 3, 3, 1, 3, 4};
  frond_matrix Z = dense(4, z, 4, 1);
  ck_assert_int_eq(frond_factor_create(&fc, frond_solver_ldlt, &Z, NULL, NULL), FROND_ERR_SINGULAR);
  frond_factor_destroy(&fl);
  frond_factor_destroy(&fu);
  free(a);
  free(b);
  free(x);
  free(y);
  free(dl);
  free(du);
}
END_TEST

/* A dense test matrix handed out by rows (FROND_MATRIX_ROWS), through the
 * dense callback or the sparse pair (its nonzero entries). */
typedef struct rows_of {
  const double *a;
  frond_index n;
} rows_of;

static frond_status rows_of_dense(void *ctx, frond_index nrows, const frond_index *rows,
                                  double *out, frond_index ld)
{
  const rows_of *r = ctx;
  for (frond_index k = 0; k < nrows; k++)
    for (frond_index j = 0; j < r->n; j++) out[k + j * ld] = r->a[rows[k] + j * r->n];
  return FROND_OK;
}

static frond_status rows_of_count(void *ctx, frond_index nrows, const frond_index *rows,
                                  frond_index *count)
{
  const rows_of *r = ctx;
  for (frond_index k = 0; k < nrows; k++) {
    count[k] = 0;
    for (frond_index j = 0; j < r->n; j++) count[k] += r->a[rows[k] + j * r->n] != 0;
  }
  return FROND_OK;
}

static frond_status rows_of_fill(void *ctx, frond_index nrows, const frond_index *rows,
                                 const frond_index *ptr, frond_index *cols, double *vals)
{
  const rows_of *r = ctx;
  for (frond_index k = 0; k < nrows; k++) {
    frond_index p = ptr[k];
    for (frond_index j = 0; j < r->n; j++)
      if (r->a[rows[k] + j * r->n] != 0) {
        cols[p] = j;
        vals[p++] = r->a[rows[k] + j * r->n];
      }
  }
  return FROND_OK;
}

/* A by rows: sparse callbacks when sparse is 1. */
static frond_matrix by_rows(frond_matrix_rows *R, rows_of *ctx, const double *a, int N,
                            int sparse)
{
  ctx->a = a;
  ctx->n = N;
  memset(R, 0, sizeof *R);
  R->ctx = ctx;
  if (sparse) {
    R->sparse_count = rows_of_count;
    R->sparse_fill = rows_of_fill;
  } else {
    R->dense = rows_of_dense;
  }
  frond_matrix A;
  memset(&A, 0, sizeof A);
  A.format = FROND_MATRIX_ROWS;
  A.n = N;
  A.symmetric = 1;
  A.rows = R;
  return A;
}

/* ldlt on a matrix marked as a definite saddle (nconstraint, definite_sign)
 * against LU on the same matrix: solutions of three right-hand sides at a
 * leading dimension past N, the condition estimate and diag(A^-1), after a
 * refactorization of the same factor.  Expects the method to contain what. */
static void ldlt_marked_matches_lu(double *a, int N, int m, int sign, const char *what)
{
  frond_matrix A = dense(N, a, N, 1);
  A.nconstraint = m;
  A.definite_sign = sign;
  const int nr = 3, ldb = N + 2;
  double *b = random_vector(ldb * nr, 93), *x = alloc_d(ldb * nr), *y = alloc_d(ldb * nr);
  frond_factor *fl = NULL, *fu = NULL;
  ck_assert_int_ge(frond_factor_create(&fl, frond_solver_ldlt, &A, NULL, NULL), 0);
  ck_assert_int_ge(frond_factor_numeric(fl, &A, NULL), 0); /* refactor the same values */
  ck_assert_int_ge(frond_factor_create(&fu, frond_solver_lu, &A, NULL, NULL), 0);
  memcpy(x, b, sizeof(double) * ldb * nr);
  memcpy(y, b, sizeof(double) * ldb * nr);
  ck_assert_int_eq(frond_factor_solve(fl, nr, x, ldb, NULL), FROND_OK);
  ck_assert_int_eq(frond_factor_solve(fu, nr, y, ldb, NULL), FROND_OK);
  double tol = 100 * 2.2e-16 / frond_factor_rcond(fu);
  for (int c = 0; c < nr; c++) {
    ck_assert_double_lt(rel_residual(N, a, N, x + c * ldb, b + c * ldb), 1e-13);
    double ymax = 0;
    for (int i = 0; i < N; i++) ymax = fmax(ymax, fabs(y[i + c * ldb]));
    for (int i = 0; i < N; i++) REQUIRE(fabs(x[i + c * ldb] - y[i + c * ldb]) <= tol * ymax);
    for (int i = N; i < ldb; i++) ck_assert_double_eq(x[i + c * ldb], b[i + c * ldb]);
  }
  double rl = frond_factor_rcond(fl), ru = frond_factor_rcond(fu);
  ck_assert_msg(rl > 0.1 * ru && rl < 10 * ru, "ldlt %g lu %g", rl, ru);
  double *dl = alloc_d(N), *du = alloc_d(N), dmax = 0;
  ck_assert_int_eq(frond_factor_inverse_diag(fl, dl, NULL), FROND_OK);
  ck_assert_int_eq(frond_factor_inverse_diag(fu, du, NULL), FROND_OK);
  for (int i = 0; i < N; i++) dmax = fmax(dmax, fabs(du[i]));
  for (int i = 0; i < N; i++) REQUIRE(fabs(dl[i] - du[i]) <= tol * dmax);
  frond_factor_info info;
  frond_factor_get_info(fl, &info);
  ck_assert_msg(strstr(info.method, what), "method '%s', expected '%s'", info.method, what);
  /* The same matrix by rows (dense and sparse callbacks): the same
   * solutions, estimate and diagonal; a Cholesky there is held packed
   * (S's triangle and m rows of the frame, under half of N^2). */
  for (int sparse = 0; sparse <= 1; sparse++) {
    frond_matrix_rows R;
    rows_of ctx;
    frond_matrix Ar = by_rows(&R, &ctx, a, N, sparse);
    Ar.nconstraint = m;
    Ar.definite_sign = sign;
    frond_factor *fr = NULL;
    double *z = alloc_d(ldb * nr), *dr = alloc_d(N);
    ck_assert_int_ge(frond_factor_create(&fr, frond_solver_ldlt, &Ar, NULL, NULL), 0);
    ck_assert_int_ge(frond_factor_numeric(fr, &Ar, NULL), 0);
    memcpy(z, b, sizeof(double) * ldb * nr);
    ck_assert_int_eq(frond_factor_solve(fr, nr, z, ldb, NULL), FROND_OK);
    for (int c = 0; c < nr; c++) {
      ck_assert_double_lt(rel_residual(N, a, N, z + c * ldb, b + c * ldb), 1e-13);
      double ymax = 0;
      for (int i = 0; i < N; i++) ymax = fmax(ymax, fabs(y[i + c * ldb]));
      for (int i = 0; i < N; i++) REQUIRE(fabs(z[i + c * ldb] - y[i + c * ldb]) <= tol * ymax);
      for (int i = N; i < ldb; i++) ck_assert_double_eq(z[i + c * ldb], b[i + c * ldb]);
    }
    double rr = frond_factor_rcond(fr);
    ck_assert_msg(rr > 0.1 * ru && rr < 10 * ru, "ldlt by rows %g lu %g", rr, ru);
    ck_assert_int_eq(frond_factor_inverse_diag(fr, dr, NULL), FROND_OK);
    for (int i = 0; i < N; i++) REQUIRE(fabs(dr[i] - du[i]) <= tol * dmax);
    frond_factor_info ir;
    frond_factor_get_info(fr, &ir);
    ck_assert_msg(strstr(ir.method, what), "method '%s', expected '%s'", ir.method, what);
    if (strstr(what, "Cholesky")) {
      frond_index k = N - 2 * m;
      ck_assert_ptr_nonnull(strstr(ir.method, "packed"));
      ck_assert_int_eq(ir.nnz_factor, k * (k + 1) / 2 + (frond_index)m * (N - m));
      ck_assert_int_lt(ir.nnz_factor, (frond_index)N * N / 2 + N);
    }
    frond_factor_destroy(&fr);
    free(z), free(dr);
  }
  frond_factor_destroy(&fl);
  frond_factor_destroy(&fu);
  free(b), free(x), free(y), free(dl), free(du);
}

/* The null-space Cholesky: MQ with linear polynomials (-K definite on the
 * null space of P^T), a wrong sign (the projected block is indefinite:
 * Bunch-Kaufman in the same frame), an SPD matrix without constraints,
 * and one constraint.  A sign on a matrix that is no saddle is refused. */
START_TEST(test_ldlt_null_space)
{
  int N;
  double *a = saddle(60, 91, &N);
  ldlt_marked_matches_lu(a, N, 3, -1, "null-space Cholesky");
  ldlt_marked_matches_lu(a, N, 3, 1, "null-space frame");
  free(a);
  double *p = random_spd(40, 5);
  ldlt_marked_matches_lu(p, 40, 0, 1, "null-space Cholesky");
  free(p);
  /* one constraint: MQ with a constant */
  int n = 50, M = n + 1;
  double *xy = random_vector(2 * n, 17), *q = alloc_d(M * M);
  for (int j = 0; j < n; j++) {
    for (int i = 0; i < n; i++) {
      double dx = xy[2 * i] - xy[2 * j], dy = xy[2 * i + 1] - xy[2 * j + 1];
      q[i + j * M] = sqrt(0.09 + dx * dx + dy * dy);
    }
    q[j + n * M] = q[n + j * M] = 1;
  }
  q[n + n * M] = 0;
  ldlt_marked_matches_lu(q, M, 1, -1, "null-space Cholesky");
  /* several blocks of generated rows, the last one partial; odd and even
   * packed orders */
  for (int big = 150; big <= 151; big++) {
    double *g = saddle(big, 97 + big, &N);
    ldlt_marked_matches_lu(g, N, 3, -1, "null-space Cholesky");
    free(g);
  }
  /* a non-finite generated entry is refused, naming it */
  {
    double *g = saddle(70, 31, &N);
    g[40 + 65 * N] = g[65 + 40 * N] = INFINITY;
    frond_matrix_rows R;
    rows_of ctx;
    frond_matrix Ar = by_rows(&R, &ctx, g, N, 0);
    Ar.nconstraint = 3;
    Ar.definite_sign = -1;
    frond_factor *f = NULL;
    frond_error err;
    ck_assert_int_eq(frond_factor_create(&f, frond_solver_ldlt, &Ar, NULL, &err),
                     FROND_ERR_INVALID);
    ck_assert_ptr_null(f);
    ck_assert_msg(strstr(err.message, "not finite") && strstr(err.message, "A("),
                  "message: %s", err.message);
    Ar.definite_sign = 0; /* the whole-matrix path checks too */
    ck_assert_int_eq(frond_factor_create(&f, frond_solver_ldlt, &Ar, NULL, &err),
                     FROND_ERR_INVALID);
    free(g);
  }
  frond_matrix A = dense(M, q, M, 1);
  A.nconstraint = M; /* more constraints than half the order: no saddle */
  A.definite_sign = -1;
  frond_factor *f = NULL;
  frond_error err;
  ck_assert_int_ge(frond_factor_create(&f, frond_solver_ldlt, &A, NULL, &err), 0);
  frond_factor_info info;
  frond_factor_get_info(f, &info);
  ck_assert_ptr_null(strstr(info.method, "null-space"));
  frond_factor_destroy(&f);
  free(xy), free(q);
}
END_TEST

/* A buffer given away (owned) gives the same factorization as a copy, for
 * every dense solver; the buffer is the back end's afterwards (ASan checks
 * that it is freed exactly once). */
START_TEST(test_owned_buffer)
{
  const int n = 40;
  double *a = random_spd(n, 93), *b = random_vector(n, 94), *x = alloc_d(n), *y = alloc_d(n);
  frond_matrix A = dense(n, a, n, 1);
  for (int s = 0; s < ALL_DENSE; s++) {
    const frond_solver *sol = dense_solver(s);
    ck_assert_int_eq(factor_solve(sol, &A, NULL, b, x, NULL), FROND_OK);
    double *own = malloc(sizeof(double) * (size_t)(n * n));
    memcpy(own, a, sizeof(double) * (size_t)(n * n));
    frond_matrix O = dense(n, own, n, 1);
    O.owned = own;
    frond_factor *f = NULL;
    ck_assert_int_eq(frond_factor_create(&f, sol, &O, NULL, NULL), FROND_OK);
    memcpy(y, b, sizeof(double) * (size_t)n);
    ck_assert_int_eq(frond_factor_solve(f, 1, y, n, NULL), FROND_OK);
    for (int i = 0; i < n; i++) REQUIRE(x[i] == y[i]);
    frond_factor_destroy(&f);
    /* given away to a failing call: freed all the same */
    double *bad = malloc(sizeof(double) * (size_t)(n * n));
    memcpy(bad, a, sizeof(double) * (size_t)(n * n));
    bad[5] = NAN;
    frond_matrix B = dense(n, bad, n, 1);
    B.owned = bad;
    ck_assert_int_eq(frond_factor_create(&f, sol, &B, NULL, NULL), FROND_ERR_INVALID);
    ck_assert_ptr_null(f);
  }
  free(a);
  free(b);
  free(x);
  free(y);
}
END_TEST

/* Analyse once, factor new values of the same order again. */
START_TEST(test_dense_refactor)
{
  const int n = 30;
  double *a = random_spd(n, 95), *b = random_vector(n, 96), *x = alloc_d(n);
  frond_matrix A = dense(n, a, n, 1);
  for (int s = 0; s < ALL_DENSE; s++) {
    frond_factor *f = NULL;
    ck_assert_int_eq(frond_factor_analyze(&f, dense_solver(s), &A, NULL, NULL), FROND_OK);
    ck_assert_int_eq(frond_factor_solve(f, 1, x, n, NULL), FROND_ERR_STATE);
    ck_assert_int_eq(frond_factor_rank(f), 0);
    for (int round = 1; round <= 3; round++) {
      for (int i = 0; i < n * n; i++) a[i] *= 2; /* A -> 2A: x halves */
      ck_assert_int_eq(frond_factor_numeric(f, &A, NULL), FROND_OK);
      memcpy(x, b, sizeof(double) * (size_t)n);
      ck_assert_int_eq(frond_factor_solve(f, 1, x, n, NULL), FROND_OK);
      ck_assert_double_lt(rel_residual(n, a, n, x, b), 1e-14);
    }
    frond_factor_info info;
    frond_factor_get_info(f, &info);
    ck_assert_int_eq(info.refactorizations, 2);
    ck_assert_int_eq(info.rank, n);
    /* another order is refused */
    frond_matrix B = dense(n - 1, a, n, 1);
    ck_assert_int_eq(frond_factor_numeric(f, &B, NULL), FROND_ERR_INVALID);
    for (int i = 0; i < n * n; i++) a[i] /= 8;
    frond_factor_destroy(&f);
  }
  free(a);
  free(b);
  free(x);
}
END_TEST

START_TEST(test_options_layer)
{
  frond_solver_options o;
  frond_solver_options_default(&o);
  frond_error err;
  ck_assert_int_eq(frond_solver_options_set(&o, "tsvd.tol", "1e-10", &err), FROND_OK);
  ck_assert_double_eq(o.tsvd_tol, 1e-10);
  ck_assert_int_eq(frond_solver_options_set(&o, "tsvd.tol", "0", &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_solver_options_set(&o, "rcond.warn", "1e-8", &err), FROND_OK);
  ck_assert_int_eq(frond_solver_options_set(&o, "nope", "1", &err), FROND_ERR_UNKNOWN_NAME);
  ck_assert_ptr_nonnull(strstr(err.message, "nope"));
  /* general options leave no owner: any solver accepts them */
  ck_assert_int_eq(frond_solver_options_check(&o, frond_solver_lu, &err), FROND_OK);
  ck_assert_int_eq(frond_solver_options_set(&o, "petsc.ksp_type", "cg", &err), FROND_OK);
  ck_assert_str_eq(o.ksp_type, "cg");
  ck_assert_int_eq(frond_solver_options_set(&o, "petsc.ksp_type", "c g", &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_solver_options_check(&o, frond_solver_lu, &err), FROND_ERR_INVALID);
  ck_assert_ptr_nonnull(strstr(err.message, "petsc.ksp_type"));
  ck_assert_int_eq(frond_solver_options_set(&o, "petsc.max_it", "0", &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_solver_options_set(&o, "petsc.overlap", "0", &err), FROND_OK);
  ck_assert_int_eq(o.overlap, -1); /* 0 asked: none */
  ck_assert_int_eq(frond_solver_options_set(&o, "petsc.prefix", "my_", &err), FROND_OK);
  ck_assert_int_eq(frond_solver_options_set(&o, "petsc.prefix", "my", &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_solver_options_set(&o, "petsc.options", "-frond_ksp_monitor", &err),
                   FROND_OK);
  ck_assert_int_eq(frond_solver_options_set(&o, "petsc.options", "-frond_pc_type jacobi", &err),
                   FROND_OK);
  ck_assert_str_eq(o.petsc_args, "-frond_ksp_monitor -frond_pc_type jacobi");
  ck_assert_int_eq(frond_solver_options_has_key("ordering"), 1);
  ck_assert_int_eq(frond_solver_options_has_key("kernel"), 0);
  frond_solver_options p;
  frond_solver_options_default(&p);
  ck_assert_int_eq(frond_solver_options_set(&p, "ordering", "amd", &err), FROND_OK);
  const frond_solver *cm = frond_solver_by_name("cholmod"), *um = frond_solver_by_name("umfpack");
  if (cm) ck_assert_int_eq(frond_solver_options_check(&p, cm, &err), FROND_OK);
  if (um) ck_assert_int_eq(frond_solver_options_check(&p, um, &err), FROND_OK);
  ck_assert_int_eq(frond_solver_options_check(&p, frond_solver_tsvd, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_solver_options_set(&p, "ordering", "best", &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_solver_options_set(NULL, "ordering", "amd", &err), FROND_ERR_INVALID);
}
END_TEST

/* The Hager-Higham estimate through the generic estimator equals LAPACK's
 * dense estimates closely (the back end's own rcond, dgecon: same method). */
START_TEST(test_sparse_rcond_estimate)
{
  const frond_solver *um = frond_solver_by_name("umfpack");
  if (!um) return;
  /* a dense, unsymmetric, moderately ill-conditioned matrix as CSC */
  const int n = 25;
  double *a = random_general(n, 97);
  for (int i = 0; i < n; i++) a[i + i * n] -= n - 0.5; /* weaker diagonal */
  frond_index *cp = malloc(sizeof(frond_index) * (n + 1)), *ri = malloc(sizeof(frond_index) * n * n);
  double *v = alloc_d((frond_index)n * n);
  for (int j = 0, p = 0; j <= n; j++) {
    cp[j] = p;
    if (j == n) break;
    for (int i = 0; i < n; i++) ri[p] = i, v[p++] = a[i + j * n];
  }
  frond_matrix S;
  memset(&S, 0, sizeof S);
  S.format = FROND_MATRIX_CSC;
  S.n = n;
  S.colptr = cp;
  S.rowind = ri;
  S.values = v;
  frond_matrix D = dense(n, a, n, 0);
  frond_factor *fs = NULL, *fd = NULL;
  ck_assert_int_ge(frond_factor_create(&fs, um, &S, NULL, NULL), 0);
  ck_assert_int_ge(frond_factor_create(&fd, frond_solver_lu, &D, NULL, NULL), 0);
  double rs = frond_factor_rcond(fs), rd = frond_factor_rcond(fd);
  ck_assert_msg(rs > 0.3 * rd && rs < 3 * rd, "umfpack %g, lu %g", rs, rd);
  frond_factor_destroy(&fs);
  frond_factor_destroy(&fd);
  free(cp);
  free(ri);
  free(v);
  free(a);
}
END_TEST

static Suite *solver_suite(void)
{
  Suite *s = suite_create("solver");
  TCase *tc = tcase_create("dense");
  tcase_set_timeout(tc, 60);
  tcase_add_test(tc, test_options_default);
  tcase_add_test(tc, test_spd_all_solvers_agree);
  tcase_add_test(tc, test_nonsymmetric_lu_tsvd_agree);
  tcase_add_test(tc, test_tsvd_equals_lu_gaussian_rbf);
  tcase_add_test(tc, test_many_rhs_ldb);
  tcase_add_test(tc, test_inverse_diag);
  tcase_add_test(tc, test_tsvd_saddle_frame);
  tcase_add_test(tc, test_tsvd_frame_rcond_of_p);
  tcase_add_test(tc, test_auto_chooses);
  tcase_add_test(tc, test_rank3_symmetric);
  tcase_add_test(tc, test_exactly_singular);
  tcase_add_test(tc, test_zero_matrix_tsvd);
  tcase_add_test(tc, test_cholesky_indefinite);
  tcase_add_test(tc, test_hilbert10_warns);
  tcase_add_test(tc, test_hilbert14);
  tcase_add_test(tc, test_tsvd_tol_changes_rank);
  tcase_add_test(tc, test_rcond_well_conditioned);
  tcase_add_test(tc, test_warn_rcond_option);
  tcase_add_test(tc, test_registry);
  tcase_add_test(tc, test_invalid_create);
  tcase_add_test(tc, test_invalid_solve_and_accessors);
  tcase_add_test(tc, test_inverse_diag_unsupported);
  tcase_add_test(tc, test_destroy_null_safe);
  tcase_add_test(tc, test_backend_direct);
  tcase_add_test(tc, test_ldlt_matches_lu_on_saddle);
  tcase_add_test(tc, test_ldlt_null_space);
  tcase_add_test(tc, test_owned_buffer);
  tcase_add_test(tc, test_dense_refactor);
  tcase_add_test(tc, test_options_layer);
  tcase_add_test(tc, test_sparse_rcond_estimate);
  suite_add_tcase(s, tc);
  return s;
}

int main(void) { return test_run_suite(solver_suite()); }
