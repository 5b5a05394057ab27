/* Private prototypes of the Fortran BLAS and LAPACK routines libfrond calls,
 * and helpers shared by the dense solver back ends.  Not installed.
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
#ifndef FROND_SOLVER_LAPACK_H
#define FROND_SOLVER_LAPACK_H

#include <stddef.h>

#include "frond/solver.h"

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
void dsyrk_(const char *uplo, const char *trans, const int *n, const int *k, const double *alpha,
            const double *a, const int *lda, const double *beta, double *c, const int *ldc,
            size_t uplo_len, size_t trans_len);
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

/* ---- helpers shared by the dense back ends (defined in factor.c) ---------------------------- */

/* Copy with the defaults substituted for unset (<= 0 or NaN) fields; in may be NULL. */
void frond__solver_options_resolve(const frond_solver_options *in, frond_solver_options *out);

/* Check that A is a usable dense matrix for back end `who` and return a packed
 * n x n column-major copy (lda = n) in *copy, the caller's to free, and n as a
 * LAPACK int.  Non-finite entries are rejected here because LAPACK's
 * eigen/SVD drivers may loop or return garbage on them.  Errors:
 * FROND_ERR_INVALID, FROND_ERR_UNSUPPORTED (not dense), FROND_ERR_RANGE (n
 * too large for int), FROND_ERR_NOMEM. */
frond_status frond__dense_copy(const frond_matrix *A, const char *who, double **copy, int *n,
                               frond_error *err);

/* Check the right-hand-side block of a dense solve and narrow nrhs and ldb
 * to int.  nrhs = 0 is valid (nothing to do); B may then be NULL. */
frond_status frond__dense_rhs(int n, frond_index nrhs, const double *B, frond_index ldb,
                              const char *who, int *nrhs_out, int *ldb_out, frond_error *err);

#endif
