/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Prototypes of the Fortran BLAS and LAPACK routines libfrond calls: the shim
 * any module may include.  Not installed.
 *
 * ABI: 32-bit Fortran INTEGER (LP64 OpenBLAS / reference LAPACK, which is
 * what Debian ships), every argument by reference, and one hidden string
 * length per CHARACTER argument appended after the visible arguments.
 * gfortran >= 8 types those lengths as size_t; omitting them happens to work
 * on x86-64 until a routine's tail call reads the stack slot (GCC PR 90329),
 * so declare and pass them.  We write our own prototypes rather than include
 * <lapack.h>/<cblas.h> because Debian's OpenBLAS does not ship lapack.h and
 * the reference LAPACKE headers differ between releases; do not include
 * either of those in the same translation unit as this file. */
#ifndef FROND_CORE_BLAS_H
#define FROND_CORE_BLAS_H

#include <stddef.h>

/* ---- BLAS level 1 --------------------------------------------------------------------------- */
double ddot_(const int *n, const double *x, const int *incx, const double *y, const int *incy);
double dnrm2_(const int *n, const double *x, const int *incx);
void daxpy_(const int *n, const double *alpha, const double *x, const int *incx, double *y,
            const int *incy);
void dscal_(const int *n, const double *alpha, double *x, const int *incx);
void dcopy_(const int *n, const double *x, const int *incx, double *y, const int *incy);

/* ---- BLAS level 2 --------------------------------------------------------------------------- */
void dgemv_(const char *trans, const int *m, const int *n, const double *alpha, const double *a,
            const int *lda, const double *x, const int *incx, const double *beta, double *y,
            const int *incy, size_t trans_len);
void dsymv_(const char *uplo, const int *n, const double *alpha, const double *a, const int *lda,
            const double *x, const int *incx, const double *beta, double *y, const int *incy,
            size_t uplo_len);

/* ---- BLAS level 3 --------------------------------------------------------------------------- */
void dgemm_(const char *transa, const char *transb, const int *m, const int *n, const int *k,
            const double *alpha, const double *a, const int *lda, const double *b, const int *ldb,
            const double *beta, double *c, const int *ldc, size_t transa_len, size_t transb_len);
void dsymm_(const char *side, const char *uplo, const int *m, const int *n, const double *alpha,
            const double *a, const int *lda, const double *b, const int *ldb, const double *beta,
            double *c, const int *ldc, size_t side_len, size_t uplo_len);
void dsyr2k_(const char *uplo, const char *trans, const int *n, const int *k, const double *alpha,
             const double *a, const int *lda, const double *b, const int *ldb, const double *beta,
             double *c, const int *ldc, size_t uplo_len, size_t trans_len);
void dsyrk_(const char *uplo, const char *trans, const int *n, const int *k, const double *alpha,
            const double *a, const int *lda, const double *beta, double *c, const int *ldc,
            size_t uplo_len, size_t trans_len);
void dtrmm_(const char *side, const char *uplo, const char *transa, const char *diag, const int *m,
            const int *n, const double *alpha, const double *a, const int *lda, double *b,
            const int *ldb, size_t side_len, size_t uplo_len, size_t transa_len, size_t diag_len);
void dtrsm_(const char *side, const char *uplo, const char *transa, const char *diag, const int *m,
            const int *n, const double *alpha, const double *a, const int *lda, double *b,
            const int *ldb, size_t side_len, size_t uplo_len, size_t transa_len, size_t diag_len);

/* ---- LAPACK: auxiliaries -------------------------------------------------------------------- */
double dlamch_(const char *cmach, size_t cmach_len);
double dlange_(const char *norm, const int *m, const int *n, const double *a, const int *lda,
               double *work, size_t norm_len);
double dlansy_(const char *norm, const char *uplo, const int *n, const double *a, const int *lda,
               double *work, size_t norm_len, size_t uplo_len);

/* ---- LAPACK: LU ----------------------------------------------------------------------------- */
void dgetrf_(const int *m, const int *n, double *a, const int *lda, int *ipiv, int *info);
void dgetrs_(const char *trans, const int *n, const int *nrhs, const double *a, const int *lda,
             const int *ipiv, double *b, const int *ldb, int *info, size_t trans_len);
void dgecon_(const char *norm, const int *n, const double *a, const int *lda, const double *anorm,
             double *rcond, double *work, int *iwork, int *info, size_t norm_len);
void dgetri_(const int *n, double *a, const int *lda, const int *ipiv, double *work,
             const int *lwork, int *info);

/* ---- LAPACK: symmetric indefinite (Bunch-Kaufman) -------------------------------------------- */
void dsytrf_(const char *uplo, const int *n, double *a, const int *lda, int *ipiv, double *work,
             const int *lwork, int *info, size_t uplo_len);
void dsytrs_(const char *uplo, const int *n, const int *nrhs, const double *a, const int *lda,
             const int *ipiv, double *b, const int *ldb, int *info, size_t uplo_len);
void dsycon_(const char *uplo, const int *n, const double *a, const int *lda, const int *ipiv,
             const double *anorm, double *rcond, double *work, int *iwork, int *info,
             size_t uplo_len);
void dsytri2_(const char *uplo, const int *n, double *a, const int *lda, const int *ipiv,
              double *work, const int *lwork, int *info, size_t uplo_len);

/* ---- LAPACK: the 1-norm estimator (reverse communication) ---------------------------------- */
void dlacn2_(const int *n, double *v, double *x, int *isgn, double *est, int *kase, int *isave);

/* ---- LAPACK: Cholesky ----------------------------------------------------------------------- */
void dpotrf_(const char *uplo, const int *n, double *a, const int *lda, int *info,
             size_t uplo_len);
void dpotrs_(const char *uplo, const int *n, const int *nrhs, const double *a, const int *lda,
             double *b, const int *ldb, int *info, size_t uplo_len);
void dpocon_(const char *uplo, const int *n, const double *a, const int *lda, const double *anorm,
             double *rcond, double *work, int *iwork, int *info, size_t uplo_len);
void dpotri_(const char *uplo, const int *n, double *a, const int *lda, int *info,
             size_t uplo_len);
void dtrtri_(const char *uplo, const char *diag, const int *n, double *a, const int *lda,
             int *info, size_t uplo_len, size_t diag_len);
void dtrcon_(const char *norm, const char *uplo, const char *diag, const int *n, const double *a,
             const int *lda, double *rcond, double *work, int *iwork, int *info, size_t norm_len,
             size_t uplo_len, size_t diag_len);

/* ---- LAPACK: rectangular full packed (RFP) storage, half of a full square ------------------- */
void dpftrf_(const char *transr, const char *uplo, const int *n, double *a, int *info,
             size_t transr_len, size_t uplo_len);
void dpftrs_(const char *transr, const char *uplo, const int *n, const int *nrhs, const double *a,
             double *b, const int *ldb, int *info, size_t transr_len, size_t uplo_len);
void dsfrk_(const char *transr, const char *uplo, const char *trans, const int *n, const int *k,
            const double *alpha, const double *a, const int *lda, const double *beta, double *c,
            size_t transr_len, size_t uplo_len, size_t trans_len);
void dtfttr_(const char *transr, const char *uplo, const int *n, const double *arf, double *a,
             const int *lda, int *info, size_t transr_len, size_t uplo_len);

/* ---- LAPACK: QR with Householder reflectors ------------------------------------------------ */
void dgeqrf_(const int *m, const int *n, double *a, const int *lda, double *tau, double *work,
             const int *lwork, int *info);
void dlarft_(const char *direct, const char *storev, const int *n, const int *k, const double *v,
             const int *ldv, const double *tau, double *t, const int *ldt, size_t direct_len,
             size_t storev_len);
void dormqr_(const char *side, const char *trans, const int *m, const int *n, const int *k,
             const double *a, const int *lda, const double *tau, double *c, const int *ldc,
             double *work, const int *lwork, int *info, size_t side_len, size_t trans_len);

/* ---- LAPACK: symmetric eigenproblems and the SVD -------------------------------------------- */
void dsyevd_(const char *jobz, const char *uplo, const int *n, double *a, const int *lda,
             double *w, double *work, const int *lwork, int *iwork, const int *liwork, int *info,
             size_t jobz_len, size_t uplo_len);
void dsyevr_(const char *jobz, const char *range, const char *uplo, const int *n, double *a,
             const int *lda, const double *vl, const double *vu, const int *il, const int *iu,
             const double *abstol, int *m, double *w, double *z, const int *ldz, int *isuppz,
             double *work, const int *lwork, int *iwork, const int *liwork, int *info,
             size_t jobz_len, size_t range_len, size_t uplo_len);
void dgesdd_(const char *jobz, const int *m, const int *n, double *a, const int *lda, double *s,
             double *u, const int *ldu, double *vt, const int *ldvt, double *work,
             const int *lwork, int *iwork, int *info, size_t jobz_len);

/* 1 when BLAS and LAPACK may be called from several OpenMP threads at once without the
 * threads contending for a BLAS thread pool (lib/core/blas_threads.c): loops of small solves
 * run in parallel only then. */
int frond__blas_concurrent_ok(void);

#endif
