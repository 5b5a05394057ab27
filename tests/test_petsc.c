/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The PETSc back end, serially and under MPI (tests/mpi/run.sh runs this
 * suite on one rank, on two, and with a host that initialized PETSc or MPI
 * itself).  Check runs without fork (fork under MPI is unsafe); every rank
 * runs every test in the same order, since the calls are collective, and
 * only rank 0 prints.  The exit status sums the failures of all ranks.
 *
 * FROND_TEST_HOST=petsc: main calls PetscInitialize before the suite and
 * checks that frond left PETSc initialized, then finalizes it itself.
 * FROND_TEST_HOST=mpi: main calls MPI_Init; frond starts PETSc and must
 * finalize it inside the host's MPI_Finalize. */
#define _POSIX_C_SOURCE 200809L
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <petscsys.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "frond/mpi.h"
#include "testutil.h"

static int rank_, size_; /* test-program state */

static const frond_solver *petsc(void) { return frond_solver_by_name("petsc"); }

#define SAY(...)                                                                                  \
  do {                                                                                            \
    if (rank_ == 0) {                                                                             \
      printf(__VA_ARGS__);                                                                        \
      fflush(stdout);                                                                             \
    }                                                                                             \
  } while (0)

/* ---- helpers ------------------------------------------------------------------------ */

/* max |a - b| / max |b| */
static double rel_diff(frond_index n, const double *a, const double *b)
{
  double d = 0, m = 0;
  for (frond_index i = 0; i < n; i++) {
    d = fmax(d, fabs(a[i] - b[i]));
    m = fmax(m, fabs(b[i]));
  }
  return m > 0 ? d / m : d;
}

/* Redirect stderr to a file, to show that a failing call prints nothing. */
static int saved_fd = -1;
static char cap_path[64];

static void capture_begin(void)
{
  fflush(stderr);
  snprintf(cap_path, sizeof cap_path, "/tmp/frond-petsc-err-XXXXXX");
  int fd = mkstemp(cap_path);
  ck_assert_int_ge(fd, 0);
  saved_fd = dup(2);
  dup2(fd, 2);
  close(fd);
}

static long capture_end(void)
{
  fflush(stderr);
  dup2(saved_fd, 2);
  close(saved_fd);
  saved_fd = -1;
  struct stat st;
  long size = stat(cap_path, &st) == 0 ? (long)st.st_size : -1;
  unlink(cap_path);
  return size;
}

/* X = A^-1 B by the serial dense LU (the reference). */
static void lu_solve(frond_index n, const double *a, frond_index lda, frond_index nrhs, double *B,
                     frond_index ldb)
{
  frond_matrix A;
  memset(&A, 0, sizeof A);
  A.format = FROND_MATRIX_DENSE;
  A.n = n;
  A.a = a;
  A.lda = lda;
  frond_factor *f = NULL;
  frond_error e;
  ck_assert_int_ge(frond_factor_create(&f, frond_solver_lu, &A, NULL, &e), 0);
  ck_assert_int_eq(frond_factor_solve(f, nrhs, B, ldb, &e), FROND_OK);
  frond_factor_destroy(&f);
}

/* A diagonally dominant unsymmetric (or symmetric) dense matrix. */
static double *dense_matrix(frond_index n, frond_index lda, int symmetric, unsigned long long seed)
{
  double *a = calloc((size_t)(lda * n), sizeof(double));
  unsigned long long s = seed;
  for (frond_index j = 0; j < n; j++)
    for (frond_index i = 0; i < n; i++) a[i + j * lda] = (test_uniform(&s) - 0.5) / (double)n;
  for (frond_index j = 0; j < n && symmetric; j++)
    for (frond_index i = 0; i < j; i++) a[i + j * lda] = a[j + i * lda];
  for (frond_index i = 0; i < n; i++) a[i + i * lda] += 2.0 + test_uniform(&s);
  return a;
}

/* nrhs columns of ldb entries (the padding too, to see it is left alone) */
static double *random_rhs(frond_index nrhs, frond_index ldb, unsigned long long seed)
{
  double *B = malloc(sizeof(double) * (size_t)(ldb * nrhs));
  unsigned long long s = seed;
  for (frond_index i = 0; i < ldb * nrhs; i++) B[i] = test_uniform(&s) - 0.5;
  return B;
}

/* Compressed columns of the entries of a that are nonzero or diagonal. */
typedef struct csc {
  frond_index *cp, *ri;
  double *v;
} csc;

static csc to_csc(frond_index n, const double *a, frond_index lda)
{
  csc c;
  c.cp = calloc((size_t)n + 1, sizeof(frond_index));
  frond_index nnz = 0;
  for (frond_index j = 0; j < n; j++)
    for (frond_index i = 0; i < n; i++) nnz += a[i + j * lda] != 0 || i == j;
  c.ri = malloc(sizeof(frond_index) * (size_t)nnz);
  c.v = malloc(sizeof(double) * (size_t)nnz);
  nnz = 0;
  for (frond_index j = 0; j < n; j++) {
    for (frond_index i = 0; i < n; i++)
      if (a[i + j * lda] != 0 || i == j) {
        c.ri[nnz] = i;
        c.v[nnz++] = a[i + j * lda];
      }
    c.cp[j + 1] = nnz;
  }
  return c;
}

static void csc_free(csc *c)
{
  free(c->cp);
  free(c->ri);
  free(c->v);
}

static frond_matrix csc_matrix(frond_index n, const csc *c, int symmetric, int spd)
{
  frond_matrix A;
  memset(&A, 0, sizeof A);
  A.format = FROND_MATRIX_CSC;
  A.n = n;
  A.symmetric = symmetric;
  A.positive_definite = spd;
  A.colptr = c->cp;
  A.rowind = c->ri;
  A.values = c->v;
  A.triangle = FROND_TRIANGLE_BOTH;
  return A;
}

static frond_matrix dense_of(frond_index n, const double *a, frond_index lda, int symmetric)
{
  frond_matrix A;
  memset(&A, 0, sizeof A);
  A.format = FROND_MATRIX_DENSE;
  A.n = n;
  A.a = a;
  A.lda = lda;
  A.symmetric = symmetric;
  return A;
}

/* Solve with petsc and with LU; returns the relative difference. */
static double petsc_vs_lu(const frond_matrix *A, const double *dense, frond_index lda,
                          const frond_solver_options *o, frond_index nrhs, frond_index ldb,
                          frond_factor **keep)
{
  frond_index n = A->n;
  double *B = random_rhs(nrhs, ldb, 5), *X = malloc(sizeof(double) * (size_t)(ldb * nrhs));
  memcpy(X, B, sizeof(double) * (size_t)(ldb * nrhs));
  frond_factor *f = NULL;
  frond_error e;
  frond_status st = frond_factor_create(&f, petsc(), A, o, &e);
  ck_assert_msg(st == FROND_OK, "create: %d %s", st, e.message);
  st = frond_factor_solve(f, nrhs, X, ldb, &e);
  ck_assert_msg(st == FROND_OK, "solve: %d %s", st, e.message);
  lu_solve(n, dense, lda, nrhs, B, ldb);
  double worst = 0;
  for (frond_index j = 0; j < nrhs; j++) worst = fmax(worst, rel_diff(n, X + j * ldb, B + j * ldb));
  /* the padding past n is left alone */
  double *B0 = random_rhs(nrhs, ldb, 5);
  for (frond_index j = 0; j < nrhs; j++)
    for (frond_index i = n; i < ldb; i++) REQUIRE(X[i + j * ldb] == B0[i + j * ldb]);
  free(B0);
  free(B);
  free(X);
  if (keep)
    *keep = f;
  else
    frond_factor_destroy(&f);
  return worst;
}

static frond_rbf *fit(const frond_kernel *k, double c, int degree, const char *solver,
                      frond_index n, const double *xy, const double *f, const char *const *opts)
{
  frond_rbf *r = NULL;
  ck_assert_int_eq(frond_rbf_create(&r, k, NULL), FROND_OK);
  ck_assert_int_eq(frond_rbf_set_c(r, c), FROND_OK);
  ck_assert_int_eq(frond_rbf_set_degree(r, degree), FROND_OK);
  ck_assert_int_eq(frond_rbf_set_option(r, "solver", solver), FROND_OK);
  for (int i = 0; opts && opts[i]; i += 2)
    ck_assert_int_eq(frond_rbf_set_option(r, opts[i], opts[i + 1]), FROND_OK);
  frond_status st = frond_rbf_fit(r, n, xy, 1, f);
  ck_assert_msg(st == FROND_OK, "%s fit: %d %s", solver, st, frond_rbf_last_message(r));
  return r;
}

/* Fit with petsc and lu; coefficients and values at m queries agree to tol. */
static void rbf_agreement(const char *label, const frond_kernel *k, double c, int degree,
                          const char *const *opts, double tol, const char *want_method)
{
  const frond_index n = 800, m = 1000;
  double *xy = test_random_sites(n, 21), *q = test_random_sites(m, 77);
  double *f = malloc(sizeof(double) * n), *vl = malloc(sizeof(double) * m),
         *vp = malloc(sizeof(double) * m), *vd = malloc(sizeof(double) * m);
  for (frond_index i = 0; i < n; i++) f[i] = test_function(1, xy[2 * i], xy[2 * i + 1]);
  frond_rbf *lu = fit(k, c, degree, "lu", n, xy, f, NULL);
  frond_rbf *pt = fit(k, c, degree, "petsc", n, xy, f, opts);
  frond_index nl = 0, np = 0;
  const double *al = frond_rbf_coefficients(lu, &nl), *ap = frond_rbf_coefficients(pt, &np);
  ck_assert_int_eq(nl, np);
  double dcoef = rel_diff(nl, ap, al);
  ck_assert_int_eq(frond_rbf_eval(lu, m, q, vl, NULL, NULL), FROND_OK);
  ck_assert_int_eq(frond_rbf_eval(pt, m, q, vp, NULL, NULL), FROND_OK);
  double dval = rel_diff(m, vp, vl);
  ck_assert_int_eq(frond_rbf_eval_distributed(pt, m, q, vd, NULL, NULL), FROND_OK);
  double ddist = rel_diff(m, vd, vp);
  frond_factor_info info;
  frond_rbf_factor_info(pt, &info);
  SAY("# %s, %d rank%s: coefficients %.2e, values %.2e, distributed eval %.1e; lu rcond %.1e; "
      "%d iterations, residual %.1e; %s\n",
      label, size_, size_ > 1 ? "s" : "", dcoef, dval, ddist, frond_rbf_rcond(lu),
      info.iterations, info.residual, info.method);
  ck_assert_msg(dcoef < tol, "%s: coefficients differ by %g", label, dcoef);
  ck_assert_msg(dval < tol, "%s: values differ by %g", label, dval);
  ck_assert_msg(ddist < 1e-13, "%s: distributed evaluation differs by %g", label, ddist);
  ck_assert_int_eq(info.ranks, size_);
  ck_assert_int_eq(info.n, n + frond_poly_count(degree));
  ck_assert_msg(strstr(info.method, want_method), "%s: method '%s'", label, info.method);
  int r = -1, z = -1;
  frond_rbf_comm(pt, &r, &z);
  ck_assert_int_eq(r, rank_);
  ck_assert_int_eq(z, size_);
  frond_rbf_destroy(&lu);
  frond_rbf_destroy(&pt);
  free(xy);
  free(q);
  free(f);
  free(vl);
  free(vp);
  free(vd);
}

/* ---- RBF systems through frond_rbf_fit ---------------------------------------------------- */

START_TEST(dense_mq_matches_lu)
{
  /* the target: PETSc on 1 and 2 ranks agrees with the serial LU to 1e-6 */
  rbf_agreement("dense mq c=0.05 degree 0", frond_kernel_mq, 0.05, 0, NULL, 1e-6,
                "ksp gmres, pc asm");
}
END_TEST

START_TEST(dense_mq_many_blocks)
{
  static const char *const opts[] = {"petsc.block", "120", "petsc.overlap", "40", NULL};
  rbf_agreement("dense mq c=0.05, blocks of 120", frond_kernel_mq, 0.05, 0, opts, 1e-6,
                "overlap 40)");
}
END_TEST

/* A kernel matrix defaults to MUMPS's direct factorization (Cholesky for
 * SPD, LU with polynomials); the iterative methods stay one option away. */
START_TEST(sparse_wendland_spd)
{
  rbf_agreement("wendland-c2 c=0.08 degree -1", frond_kernel_by_name("wendland-c2"), 0.08, -1, NULL,
                1e-8, "ksp preonly, pc cholesky (mumps)");
  static const char *const gamg[] = {"petsc.ksp_type", "cg", "petsc.pc_type", "gamg", NULL};
  rbf_agreement("wendland-c2 c=0.08 degree -1, cg + gamg", frond_kernel_by_name("wendland-c2"),
                0.08, -1, gamg, 1e-8, "ksp cg, pc gamg");
}
END_TEST

START_TEST(sparse_wendland_degree1)
{
  rbf_agreement("wendland-c2 c=0.08 degree 1", frond_kernel_by_name("wendland-c2"), 0.08, 1, NULL,
                1e-8, "ksp preonly, pc lu (mumps)");
  static const char *const opts[] = {"petsc.block", "200", "petsc.ksp_type", "gmres",
                                     "petsc.pc_type", "asm", NULL};
  rbf_agreement("wendland-c2 c=0.08 degree 1, gmres + asm", frond_kernel_by_name("wendland-c2"),
                0.08, 1, opts, 1e-8, "ksp gmres, pc asm");
}
END_TEST

/* ---- generated rows: each rank asks for its own rows only ------------------------------ */

typedef struct gen {
  frond_index n;
  const double *xy;
  frond_index asked; /* rows requested on this rank */
  double shift;
} gen;

/* a Gaussian kernel matrix plus a diagonal, with the last row and column a
 * constant side condition (unpositioned) */
static frond_status gen_dense(void *ctx, frond_index nrows, const frond_index *rows, double *out,
                              frond_index ld)
{
  gen *g = ctx;
  const frond_index n = g->n, N = n + 1;
  for (frond_index k = 0; k < nrows; k++) {
    frond_index i = rows[k];
    if (i < 0 || i >= N) return FROND_ERR_INVALID;
    for (frond_index j = 0; j < N; j++) {
      double v;
      if (i == n || j == n) {
        v = i == n && j == n ? 0.0 : 1.0;
      } else {
        double dx = g->xy[2 * i] - g->xy[2 * j], dy = g->xy[2 * i + 1] - g->xy[2 * j + 1];
        v = exp(-(dx * dx + dy * dy) / 0.01) + (i == j ? g->shift : 0.0);
      }
      out[k + j * ld] = v;
    }
  }
  g->asked += nrows;
  return FROND_OK;
}

START_TEST(rows_own_rows_only)
{
  const frond_index n = 300, N = n + 1;
  double *xy = test_random_sites(n, 3);
  gen g = {n, xy, 0, 0.5};
  frond_matrix_rows rows;
  memset(&rows, 0, sizeof rows);
  rows.ctx = &g;
  rows.dense = gen_dense;
  rows.npositioned = n;
  rows.xy = xy;
  frond_matrix A;
  memset(&A, 0, sizeof A);
  A.format = FROND_MATRIX_ROWS;
  A.n = N;
  A.symmetric = 1;
  A.rows = &rows;
  /* the reference: the whole matrix, serially */
  double *M = malloc(sizeof(double) * (size_t)(N * N));
  frond_index *all = malloc(sizeof(frond_index) * (size_t)N);
  for (frond_index i = 0; i < N; i++) all[i] = i;
  gen_dense(&g, N, all, M, N);
  g.asked = 0;
  frond_solver_options o;
  frond_solver_options_default(&o);
  frond_error e;
  ck_assert_int_eq(frond_solver_options_set(&o, "petsc.block", "50", &e), FROND_OK);
  frond_factor *f = NULL;
  double d = petsc_vs_lu(&A, M, N, &o, 2, N + 3, &f);
  SAY("# generated dense rows, %d rank%s: agreement %.2e\n", size_, size_ > 1 ? "s" : "", d);
  ck_assert_double_lt(d, 1e-8);
  /* PetscSplitOwnership: N/size rows, one more on the first N % size ranks */
  frond_index share = N / size_ + (rank_ < N % size_);
  ck_assert_int_eq(g.asked, share);
  /* a refactorization asks for the same rows again, with new values */
  g.shift = 2.0;
  g.asked = 0;
  ck_assert_int_eq(frond_factor_numeric(f, &A, &e), FROND_OK);
  ck_assert_int_eq(g.asked, share);
  frond_factor_info info;
  frond_factor_get_info(f, &info);
  ck_assert_int_eq(info.refactorizations, 1);
  ck_assert_int_eq(info.nnz, N * N);
  frond_factor_destroy(&f);
  free(M);
  free(all);
  free(xy);
}
END_TEST

/* ---- raw factorizations --------------------------------------------------------------- */

START_TEST(raw_dense)
{
  const frond_index n = 60, lda = n + 3, nrhs = 3, ldb = n + 7;
  double *a = dense_matrix(n, lda, 0, 11);
  frond_matrix A = dense_of(n, a, lda, 0);
  frond_factor *f = NULL;
  double d = petsc_vs_lu(&A, a, lda, NULL, nrhs, ldb, &f);
  ck_assert_double_lt(d, 1e-8);
  frond_factor_info info;
  frond_factor_get_info(f, &info);
  ck_assert_int_eq(info.n, n);
  ck_assert_int_eq(info.rank, n);
  ck_assert(isnan(info.rcond));
  ck_assert_int_eq(info.nnz, n * n);
  ck_assert_int_eq(info.ranks, size_);
  ck_assert_int_ge(info.iterations, 1);
  ck_assert_double_lt(info.residual, 1e-9);
  ck_assert_int_eq(info.refactorizations, 0);
  ck_assert_msg(!strncmp(info.method, "PETSc ksp gmres, pc asm", 23), "%s", info.method);
  ck_assert(isnan(frond_factor_rcond(f)));
  int r = -1, z = -1;
  frond_factor_comm(f, &r, &z);
  ck_assert_int_eq(r, rank_);
  ck_assert_int_eq(z, size_);

  /* a refactorization with new values: the result changes, correctly */
  double *a2 = dense_matrix(n, lda, 0, 12);
  for (frond_index i = 0; i < n; i++) a2[i + i * lda] += 1.5;
  frond_matrix A2 = dense_of(n, a2, lda, 0);
  frond_error e;
  ck_assert_int_eq(frond_factor_numeric(f, &A2, &e), FROND_OK);
  double *B = random_rhs(nrhs, ldb, 5), *X = malloc(sizeof(double) * (size_t)(ldb * nrhs)),
         *X1 = malloc(sizeof(double) * (size_t)(ldb * nrhs));
  memcpy(X, B, sizeof(double) * (size_t)(ldb * nrhs));
  memcpy(X1, B, sizeof(double) * (size_t)(ldb * nrhs));
  ck_assert_int_eq(frond_factor_solve(f, nrhs, X, ldb, &e), FROND_OK);
  lu_solve(n, a2, lda, nrhs, B, ldb);
  lu_solve(n, a, lda, nrhs, X1, ldb);
  for (frond_index j = 0; j < nrhs; j++) {
    ck_assert_double_lt(rel_diff(n, X + j * ldb, B + j * ldb), 1e-8);
    ck_assert_double_gt(rel_diff(n, X + j * ldb, X1 + j * ldb), 1e-3);
  }
  frond_factor_get_info(f, &info);
  ck_assert_int_eq(info.refactorizations, 1);
  frond_factor_destroy(&f);
  ck_assert_ptr_null(f);
  free(a);
  free(a2);
  free(B);
  free(X);
  free(X1);
}
END_TEST

/* the 5-point Laplacian on a k x k grid plus shift: SPD, sparse */
static double *laplacian(int k, double shift)
{
  frond_index n = (frond_index)k * k;
  double *a = calloc((size_t)(n * n), sizeof(double));
  for (int y = 0; y < k; y++)
    for (int x = 0; x < k; x++) {
      frond_index i = (frond_index)y * k + x;
      a[i + i * n] = 4 + shift;
      if (x > 0) a[i + (i - 1) * n] = -1;
      if (x < k - 1) a[i + (i + 1) * n] = -1;
      if (y > 0) a[i + (i - k) * n] = -1;
      if (y < k - 1) a[i + (i + k) * n] = -1;
    }
  return a;
}

START_TEST(raw_csc_spd)
{
  const int k = 12;
  const frond_index n = (frond_index)k * k, nrhs = 2, ldb = n + 2;
  double *a = laplacian(k, 0.1);
  csc c = to_csc(n, a, n);
  frond_matrix A = csc_matrix(n, &c, 1, 1);
  frond_factor *f = NULL;
  double d = petsc_vs_lu(&A, a, n, NULL, nrhs, ldb, &f);
  ck_assert_double_lt(d, 1e-8);
  frond_factor_info info;
  frond_factor_get_info(f, &info);
  ck_assert_int_eq(info.nnz, c.cp[n]);
  ck_assert_msg(strstr(info.method, "ksp cg, pc gamg"), "%s", info.method);
  /* new values, same pattern */
  for (frond_index p = 0; p < c.cp[n]; p++) c.v[p] *= 2;
  for (frond_index i = 0; i < n * n; i++) a[i] *= 2;
  frond_error e;
  ck_assert_int_eq(frond_factor_numeric(f, &A, &e), FROND_OK);
  double *B = random_rhs(1, n, 9), *X = malloc(sizeof(double) * (size_t)n);
  memcpy(X, B, sizeof(double) * (size_t)n);
  ck_assert_int_eq(frond_factor_solve(f, 1, X, n, &e), FROND_OK);
  lu_solve(n, a, n, 1, B, n);
  ck_assert_double_lt(rel_diff(n, X, B), 1e-8);
  /* a different pattern (same count) is refused, and the factorization recovers */
  csc c2 = to_csc(n, a, n);
  ck_assert_int_eq(c2.ri[c2.cp[1] - 1], k); /* column 0: rows 0, 1, k */
  c2.ri[c2.cp[1] - 1] = k + 1;
  frond_matrix A2 = csc_matrix(n, &c2, 1, 1);
  A2.symmetric = 0;
  capture_begin();
  frond_status st = frond_factor_numeric(f, &A2, &e);
  long printed = capture_end();
  ck_assert_int_eq(st, FROND_ERR_INVALID);
  ck_assert_int_eq(printed, 0);
  SAY("# changed pattern: %s\n", e.message);
  ck_assert_int_eq(frond_factor_numeric(f, &A, &e), FROND_OK);
  memcpy(X, B, sizeof(double) * (size_t)n);
  lu_solve(n, a, n, 1, X, n); /* B holds A^-1 b: X = A^-2 b, a new right-hand side */
  memcpy(B, X, sizeof(double) * (size_t)n);
  ck_assert_int_eq(frond_factor_solve(f, 1, X, n, &e), FROND_OK);
  lu_solve(n, a, n, 1, B, n);
  ck_assert_double_lt(rel_diff(n, X, B), 1e-8);
  frond_factor_destroy(&f);
  csc_free(&c2);
  csc_free(&c);
  free(a);
  free(B);
  free(X);
}
END_TEST

/* Positions given with a dense or CSC matrix renumber it (each rank a
 * region): the solution still comes back in the caller's numbering. */
START_TEST(raw_positioned)
{
  const int k = 10;
  const frond_index n = (frond_index)k * k;
  double *a = laplacian(k, 0.3), *xy = malloc(sizeof(double) * 2 * (size_t)n);
  /* unknown i sits at the grid point of its Laplacian row; the positions
   * make the back end renumber by coordinate bisection */
  for (frond_index i = 0; i < n; i++) {
    xy[2 * i] = (double)(i % k);
    xy[2 * i + 1] = (double)(i / k);
  }
  frond_matrix D = dense_of(n, a, n, 1);
  D.npositioned = n;
  D.xy = xy;
  D.coupling_radius = 1.5;
  double d = petsc_vs_lu(&D, a, n, NULL, 2, n, NULL);
  ck_assert_msg(d < 1e-8, "dense, positioned: %g", d);
  csc c = to_csc(n, a, n);
  frond_matrix C = csc_matrix(n, &c, 1, 1);
  C.npositioned = n;
  C.xy = xy;
  C.coupling_radius = 1.5;
  d = petsc_vs_lu(&C, a, n, NULL, 2, n, NULL);
  ck_assert_msg(d < 1e-8, "csc, positioned: %g", d);
  csc_free(&c);
  free(a);
  free(xy);
}
END_TEST

START_TEST(raw_csc_unsymmetric)
{
  const frond_index n = 50, nrhs = 2, ldb = n + 1;
  double *a = calloc((size_t)(n * n), sizeof(double));
  for (frond_index i = 0; i < n; i++) {
    a[i + i * n] = 4;
    if (i + 1 < n) a[i + (i + 1) * n] = -1.3;
    if (i > 0) a[i + (i - 1) * n] = -0.7;
    a[i + ((i + 7) % n) * n] += 0.3;
  }
  csc c = to_csc(n, a, n);
  frond_matrix A = csc_matrix(n, &c, 0, 0);
  frond_solver_options o;
  frond_solver_options_default(&o);
  frond_error e;
  ck_assert_int_eq(frond_solver_options_set(&o, "petsc.block", "10", &e), FROND_OK);
  frond_factor *f = NULL;
  double d = petsc_vs_lu(&A, a, n, &o, nrhs, ldb, &f);
  ck_assert_double_lt(d, 1e-8);
  frond_factor_info info;
  frond_factor_get_info(f, &info);
  ck_assert_msg(strstr(info.method, "ksp gmres, pc asm (") && strstr(info.method, "graph overlap"),
                "%s", info.method);
  SAY("# unsymmetric csc: %s\n", info.method);
  /* refactor with other values */
  for (frond_index j = 0; j < n; j++)
    for (frond_index p = c.cp[j]; p < c.cp[j + 1]; p++)
      if (c.ri[p] != j) c.v[p] *= -0.5;
  for (frond_index j = 0; j < n; j++)
    for (frond_index i = 0; i < n; i++)
      if (i != j) a[i + j * n] *= -0.5;
  ck_assert_int_eq(frond_factor_numeric(f, &A, &e), FROND_OK);
  double *B = random_rhs(1, n, 4), *X = malloc(sizeof(double) * (size_t)n);
  memcpy(X, B, sizeof(double) * (size_t)n);
  ck_assert_int_eq(frond_factor_solve(f, 1, X, n, &e), FROND_OK);
  lu_solve(n, a, n, 1, B, n);
  ck_assert_double_lt(rel_diff(n, X, B), 1e-8);
  frond_factor_destroy(&f);
  csc_free(&c);
  free(a);
  free(B);
  free(X);
}
END_TEST

/* ---- options -------------------------------------------------------------------------- */

/* The method a dense SPD system gets with these option strings. */
static void method_with(const char *key1, const char *v1, const char *key2, const char *v2,
                        char *method, size_t size)
{
  const frond_index n = 40;
  double *a = dense_matrix(n, n, 1, 31);
  frond_matrix A = dense_of(n, a, n, 1);
  frond_solver_options o;
  frond_solver_options_default(&o);
  frond_error e;
  if (key1) ck_assert_int_eq(frond_solver_options_set(&o, key1, v1, &e), FROND_OK);
  if (key2) ck_assert_int_eq(frond_solver_options_set(&o, key2, v2, &e), FROND_OK);
  frond_factor *f = NULL;
  double d = petsc_vs_lu(&A, a, n, &o, 1, n, &f);
  ck_assert_double_lt(d, 1e-8);
  frond_factor_info info;
  frond_factor_get_info(f, &info);
  snprintf(method, size, "%s", info.method);
  frond_factor_destroy(&f);
  free(a);
}

START_TEST(options_ksp_type)
{
  char m[96];
  method_with(NULL, NULL, NULL, NULL, m, sizeof m);
  ck_assert_msg(strstr(m, "ksp gmres"), "%s", m);
  method_with("petsc.options", "-frond_ksp_type cg", NULL, NULL, m, sizeof m);
  ck_assert_msg(strstr(m, "ksp cg"), "%s", m);
  method_with("petsc.ksp_type", "bcgs", NULL, NULL, m, sizeof m);
  ck_assert_msg(strstr(m, "ksp bcgs"), "%s", m);
  /* run-time options override the programmatic ones */
  method_with("petsc.ksp_type", "bcgs", "petsc.options", "-frond_ksp_type cg", m, sizeof m);
  ck_assert_msg(strstr(m, "ksp cg"), "%s", m);
  method_with("petsc.options", "-frond_pc_type jacobi", NULL, NULL, m, sizeof m);
  ck_assert_msg(strstr(m, "pc jacobi"), "%s", m);
}
END_TEST

START_TEST(options_prefix)
{
  char m[96];
  method_with("petsc.prefix", "my_", "petsc.options", "-my_ksp_type bcgs -frond_ksp_type cg", m,
              sizeof m);
  ck_assert_msg(strstr(m, "ksp bcgs"), "%s", m);
}
END_TEST

START_TEST(options_environment)
{
  char m[96];
  setenv("PETSC_OPTIONS", "-frond_ksp_type tfqmr", 1);
  method_with(NULL, NULL, NULL, NULL, m, sizeof m);
  ck_assert_msg(strstr(m, "ksp tfqmr"), "%s", m);
  /* the caller's options come after PETSC_OPTIONS */
  method_with("petsc.options", "-frond_ksp_type bcgs", NULL, NULL, m, sizeof m);
  ck_assert_msg(strstr(m, "ksp bcgs"), "%s", m);
  unsetenv("PETSC_OPTIONS");
  method_with(NULL, NULL, NULL, NULL, m, sizeof m);
  ck_assert_msg(strstr(m, "ksp gmres"), "%s", m);
}
END_TEST

START_TEST(options_unknown_type)
{
  const frond_index n = 20;
  double *a = dense_matrix(n, n, 0, 2);
  frond_matrix A = dense_of(n, a, n, 0);
  frond_solver_options o;
  frond_solver_options_default(&o);
  frond_error e;
  ck_assert_int_eq(frond_solver_options_set(&o, "petsc.ksp_type", "nosuchksp", &e), FROND_OK);
  frond_factor *f = NULL;
  capture_begin();
  frond_status st = frond_factor_create(&f, petsc(), &A, &o, &e);
  long printed = capture_end();
  ck_assert_int_eq(st, FROND_ERR_UNKNOWN_NAME);
  ck_assert_ptr_null(f);
  ck_assert_msg(strstr(e.message, "nosuchksp"), "%s", e.message);
  ck_assert_int_eq(printed, 0);
  SAY("# unknown KSP type: %s\n", e.message);

  frond_solver_options_default(&o);
  ck_assert_int_eq(frond_solver_options_set(&o, "petsc.options", "-frond_pc_type nosuchpc", &e),
                   FROND_OK);
  capture_begin();
  st = frond_factor_create(&f, petsc(), &A, &o, &e);
  printed = capture_end();
  ck_assert_int_lt(st, 0);
  ck_assert_ptr_null(f);
  ck_assert_msg(strstr(e.message, "nosuchpc"), "%s", e.message);
  ck_assert_int_eq(printed, 0);

  /* the solvers PETSc nests inside the preconditioner read the same options:
   * Schwarz blocks (dense: ASM) and multigrid smoothers (SPD sparse: GAMG) */
  frond_solver_options_default(&o);
  ck_assert_int_eq(
    frond_solver_options_set(&o, "petsc.options", "-frond_sub_ksp_type nosuchsub", &e), FROND_OK);
  capture_begin();
  st = frond_factor_create(&f, petsc(), &A, &o, &e);
  printed = capture_end();
  ck_assert_int_eq(st, FROND_ERR_UNKNOWN_NAME);
  ck_assert_msg(strstr(e.message, "nosuchsub"), "%s", e.message);
  ck_assert_int_eq(printed, 0);
  double *l = laplacian(10, 0.1);
  csc c = to_csc(100, l, 100);
  frond_matrix S = csc_matrix(100, &c, 1, 1);
  frond_solver_options_default(&o);
  ck_assert_int_eq(frond_solver_options_set(&o, "petsc.options",
                                            "-frond_mg_levels_ksp_type nosuchsmoother", &e),
                   FROND_OK);
  capture_begin();
  st = frond_factor_create(&f, petsc(), &S, &o, &e);
  printed = capture_end();
  ck_assert_int_eq(st, FROND_ERR_UNKNOWN_NAME);
  ck_assert_msg(strstr(e.message, "nosuchsmoother"), "%s", e.message);
  ck_assert_int_eq(printed, 0);
  csc_free(&c);
  free(l);
  free(a);
}
END_TEST

START_TEST(max_it_warns)
{
  const frond_index n = 200;
  double *a = dense_matrix(n, n, 0, 8);
  for (frond_index j = 0; j < n; j++) /* stronger off-diagonal part: Jacobi needs many steps */
    for (frond_index i = 0; i < n; i++)
      if (i != j) a[i + j * n] *= 20;
  frond_matrix A = dense_of(n, a, n, 0);
  frond_solver_options o;
  frond_solver_options_default(&o);
  frond_error e;
  ck_assert_int_eq(frond_solver_options_set(&o, "petsc.max_it", "2", &e), FROND_OK);
  ck_assert_int_eq(frond_solver_options_set(&o, "petsc.pc_type", "jacobi", &e), FROND_OK);
  frond_factor *f = NULL;
  ck_assert_int_eq(frond_factor_create(&f, petsc(), &A, &o, &e), FROND_OK);
  double *B = random_rhs(2, n, 3), *B0 = random_rhs(2, n, 3);
  capture_begin();
  frond_status st = frond_factor_solve(f, 2, B, n, &e);
  long printed = capture_end();
  ck_assert_int_eq(st, FROND_WARN_NOT_CONVERGED);
  ck_assert_msg(strstr(e.message, "2 iterations"), "%s", e.message);
  ck_assert_int_eq(printed, 0);
  SAY("# max_it 2: %s\n", e.message);
  for (frond_index i = 0; i < 2 * n; i++) REQUIRE(isfinite(B[i]));
  ck_assert_double_gt(rel_diff(2 * n, B, B0), 0); /* the iterate came back */
  frond_factor_info info;
  frond_factor_get_info(f, &info);
  ck_assert_int_eq(info.iterations, 2);
  ck_assert_double_gt(info.residual, 1e-10);
  frond_factor_destroy(&f);
  free(a);
  free(B);
  free(B0);
}
END_TEST

/* ---- errors --------------------------------------------------------------------------- */

START_TEST(singular_sparse)
{
  const frond_index n = 40;
  double *a = calloc((size_t)(n * n), sizeof(double));
  for (frond_index i = 0; i < n; i++) {
    a[i + i * n] = 3;
    if (i + 1 < n) a[i + (i + 1) * n] = a[i + 1 + i * n] = -1;
  }
  csc c = to_csc(n, a, n);
  frond_matrix A = csc_matrix(n, &c, 1, 0);
  frond_factor *f = NULL, *g = NULL;
  frond_error e;
  ck_assert_int_eq(frond_factor_create(&g, petsc(), &A, NULL, &e), FROND_OK);
  const frond_index z = 27; /* a zero row and column (its zero diagonal stored) */
  double *good = malloc(sizeof(double) * (size_t)c.cp[n]);
  memcpy(good, c.v, sizeof(double) * (size_t)c.cp[n]);
  for (frond_index j = 0; j < n; j++)
    for (frond_index p = c.cp[j]; p < c.cp[j + 1]; p++)
      if (j == z || c.ri[p] == z) c.v[p] = 0;
  capture_begin();
  frond_status st = frond_factor_create(&f, petsc(), &A, NULL, &e);
  long printed = capture_end();
  SAY("# singular sparse: %d %s\n", st, e.message);
  ck_assert_int_eq(st, FROND_ERR_SINGULAR);
  ck_assert_ptr_null(f);
  ck_assert_int_eq(printed, 0);
  /* a refactorization meets the same zero pivot, and the next one recovers */
  ck_assert_int_eq(frond_factor_numeric(g, &A, &e), FROND_ERR_SINGULAR);
  ck_assert_int_eq(frond_factor_solve(g, 0, NULL, n, &e), FROND_ERR_STATE);
  memcpy(c.v, good, sizeof(double) * (size_t)c.cp[n]);
  ck_assert_int_eq(frond_factor_numeric(g, &A, &e), FROND_OK);
  double *B = random_rhs(1, n, 2), *X = malloc(sizeof(double) * (size_t)n);
  memcpy(X, B, sizeof(double) * (size_t)n);
  ck_assert_int_eq(frond_factor_solve(g, 1, X, n, &e), FROND_OK);
  lu_solve(n, a, n, 1, B, n);
  ck_assert_double_lt(rel_diff(n, X, B), 1e-8);
  frond_factor_destroy(&g);
  free(B);
  free(X);
  free(good);
  csc_free(&c);
  /* dense, with a zero row */
  double *d = dense_matrix(n, n, 0, 6);
  for (frond_index j = 0; j < n; j++) d[z + j * n] = 0;
  frond_matrix D = dense_of(n, d, n, 0);
  capture_begin();
  st = frond_factor_create(&f, petsc(), &D, NULL, &e);
  printed = capture_end();
  SAY("# singular dense: %d %s\n", st, e.message);
  ck_assert_int_eq(st, FROND_ERR_SINGULAR);
  ck_assert_int_eq(printed, 0);
  free(a);
  free(d);
}
END_TEST

START_TEST(non_finite)
{
  const frond_index n = 30;
  double *a = dense_matrix(n, n, 0, 1);
  a[3 + 4 * n] = NAN;
  frond_matrix A = dense_of(n, a, n, 0);
  frond_factor *f = NULL;
  frond_error e;
  capture_begin();
  frond_status st = frond_factor_create(&f, petsc(), &A, NULL, &e);
  long printed = capture_end();
  ck_assert_int_eq(st, FROND_ERR_INVALID);
  ck_assert_int_eq(printed, 0);
  a[3 + 4 * n] = 0.01;
  ck_assert_int_eq(frond_factor_create(&f, petsc(), &A, NULL, &e), FROND_OK);
  double *B = random_rhs(1, n, 1);
  B[5] = INFINITY;
  capture_begin();
  st = frond_factor_solve(f, 1, B, n, &e);
  printed = capture_end();
  ck_assert_int_lt(st, 0);
  ck_assert_int_eq(printed, 0);
  SAY("# infinite right-hand side: %s\n", e.message);
  frond_factor_destroy(&f);
  free(a);
  free(B);
}
END_TEST

/* ---- communicators and gathers -------------------------------------------------------- */

START_TEST(allgather_unequal)
{
  const frond_index n = 8;
  double *a = dense_matrix(n, n, 0, 1);
  frond_matrix A = dense_of(n, a, n, 0);
  frond_factor *f = NULL;
  frond_error e;
  ck_assert_int_eq(frond_factor_create(&f, petsc(), &A, NULL, &e), FROND_OK);
  frond_index count = rank_ + 1, total = (frond_index)size_ * (size_ + 1) / 2;
  double local[64], all[1024];
  for (frond_index k = 0; k < count; k++) local[k] = 100.0 * rank_ + (double)k;
  ck_assert_int_eq(frond_factor_allgather(f, local, count, all, &e), FROND_OK);
  frond_index p = 0;
  for (int r = 0; r < size_; r++)
    for (int k = 0; k <= r; k++) ck_assert_double_eq(all[p++], 100.0 * r + k);
  ck_assert_int_eq(p, total);
  /* a count past MPI's int is refused on every rank, before anything is read */
  ck_assert_int_eq(frond_factor_allgather(f, local, (frond_index)INT_MAX + 1, all, &e),
                   FROND_ERR_RANGE);
  frond_factor_destroy(&f);
  free(a);
}
END_TEST

START_TEST(comm_self)
{
  /* one independent factorization per rank, different on each */
  const frond_index n = 30 + 5 * rank_;
  double *a = dense_matrix(n, n, 0, 40 + (unsigned long long)rank_);
  frond_matrix A = dense_of(n, a, n, 0);
  frond_solver_options o;
  frond_solver_options_default(&o);
  frond_solver_options_set_comm(&o, MPI_COMM_SELF);
  int r = -1, z = -1;
  frond_error e;
  ck_assert_int_eq(frond_solver_comm(petsc(), &o, &r, &z, &e), FROND_OK);
  ck_assert_int_eq(r, 0);
  ck_assert_int_eq(z, 1);
  frond_factor *f = NULL;
  double d = petsc_vs_lu(&A, a, n, &o, 2, n, &f);
  ck_assert_double_lt(d, 1e-8);
  frond_factor_info info;
  frond_factor_get_info(f, &info);
  ck_assert_int_eq(info.ranks, 1);
  frond_factor_comm(f, &r, &z);
  ck_assert_int_eq(r, 0);
  ck_assert_int_eq(z, 1);
  frond_factor_destroy(&f);
  free(a);
}
END_TEST

START_TEST(comm_world)
{
  int r = -1, z = -1;
  frond_error e;
  ck_assert_int_eq(frond_solver_comm(petsc(), NULL, &r, &z, &e), FROND_OK);
  ck_assert_int_eq(r, rank_);
  ck_assert_int_eq(z, size_);
  ck_assert(frond_solver_has(petsc(), FROND_SOLVER_DISTRIBUTED | FROND_SOLVER_ITERATIVE |
                                        FROND_SOLVER_ROWS | FROND_SOLVER_REFACTOR));
}
END_TEST

static Suite *petsc_suite(void)
{
  Suite *s = suite_create("petsc");
  TCase *tc = tcase_create("mpi");
  tcase_add_test(tc, comm_world);
  tcase_add_test(tc, dense_mq_matches_lu);
  tcase_add_test(tc, dense_mq_many_blocks);
  tcase_add_test(tc, sparse_wendland_spd);
  tcase_add_test(tc, sparse_wendland_degree1);
  tcase_add_test(tc, rows_own_rows_only);
  tcase_add_test(tc, raw_dense);
  tcase_add_test(tc, raw_csc_spd);
  tcase_add_test(tc, raw_csc_unsymmetric);
  tcase_add_test(tc, raw_positioned);
  tcase_add_test(tc, options_ksp_type);
  tcase_add_test(tc, options_prefix);
  tcase_add_test(tc, options_environment);
  tcase_add_test(tc, options_unknown_type);
  tcase_add_test(tc, max_it_warns);
  tcase_add_test(tc, singular_sparse);
  tcase_add_test(tc, non_finite);
  tcase_add_test(tc, allgather_unequal);
  tcase_add_test(tc, comm_self);
  suite_add_tcase(s, tc);
  return s;
}

int main(int argc, char **argv)
{
  const char *host = getenv("FROND_TEST_HOST");
  int host_petsc = host && !strcmp(host, "petsc"), host_mpi = host && !strcmp(host, "mpi");
  if (host_petsc && PetscInitialize(&argc, &argv, NULL, NULL)) return 1;
  if (host_mpi && MPI_Init(&argc, &argv) != MPI_SUCCESS) return 1;
  if (!petsc()) {
    fprintf(stderr, "test_petsc: this libfrond has no petsc solver\n");
    return TEST_SKIP;
  }
  /* starts PETSc (and MPI) through frond unless the host did */
  frond_error e;
  if (frond_solver_comm(petsc(), NULL, &rank_, &size_, &e) < 0) {
    fprintf(stderr, "test_petsc: %s\n", e.message);
    return 1;
  }
  SRunner *sr = srunner_create(petsc_suite());
  srunner_set_fork_status(sr, CK_NOFORK);
  srunner_run_all(sr, rank_ == 0 ? CK_NORMAL : CK_SILENT);
  int failed = srunner_ntests_failed(sr), total = 0;
  srunner_free(sr);
  if (failed && rank_ != 0) fprintf(stderr, "test_petsc: rank %d: %d failed\n", rank_, failed);
  MPI_Allreduce(&failed, &total, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  if (host_petsc) {
    PetscBool up = PETSC_FALSE;
    PetscInitialized(&up);
    if (!up) {
      fprintf(stderr, "test_petsc: frond finalized the host's PETSc\n");
      total++;
    }
    if (PetscFinalize()) total++;
  }
  if (host_mpi) {
    MPI_Finalize();
    PetscBool gone = PETSC_FALSE;
    PetscFinalized(&gone);
    if (!gone) {
      fprintf(stderr, "test_petsc: PETSc was not finalized with the host's MPI\n");
      total++;
    }
  }
  return total == 0 ? 0 : 1;
}
