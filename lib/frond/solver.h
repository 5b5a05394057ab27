/* frond linear solvers: factor once, solve many right-hand sides.
 *
 * A solver is a constant descriptor table; a factorization is an opaque
 * frond_factor made from a frond_matrix.  Dense back ends (lu, cholesky,
 * tsvd) read a column-major array; sparse back ends (cholmod, umfpack) and
 * the distributed one (petsc) read compressed sparse columns.  Each reports
 * the numerical rank it used and an estimate of the reciprocal condition
 * number, and may give the diagonal of the inverse (for leave-one-out). */
#ifndef FROND_SOLVER_H
#define FROND_SOLVER_H

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum frond_matrix_format {
  FROND_MATRIX_DENSE = 0, /* column-major a[i + j*lda] */
  FROND_MATRIX_CSC = 1    /* compressed sparse columns, 0-based */
} frond_matrix_format;

typedef struct frond_matrix {
  frond_matrix_format format;
  frond_index n;      /* square, n x n */
  int symmetric;      /* 1: symmetric, which lets back ends use symmetric
                         algorithms; dense matrices are always stored full
                         (both triangles), CSC ones with both triangles */
  /* dense */
  const double *a;
  frond_index lda;
  /* CSC */
  const frond_index *colptr; /* n+1 entries */
  const frond_index *rowind; /* colptr[n] entries */
  const double *values;      /* colptr[n] entries */
} frond_matrix;

typedef struct frond_solver_options {
  double tsvd_tol;  /* tsvd: drop singular values / |eigenvalues| below
                       tsvd_tol * largest; <= 0 means the default, 1e-14
                       relative (about 50 eps) */
  double warn_rcond; /* warn FROND_WARN_ILL_CONDITIONED when the reciprocal
                        condition estimate is below this; <= 0 means 1e-13 */
} frond_solver_options;

/* Fill opts with the defaults. */
void frond_solver_options_default(frond_solver_options *opts);

typedef struct frond_factor frond_factor;

/* Flags in frond_solver.flags */
enum {
  FROND_SOLVER_DENSE = 1u << 0,        /* takes FROND_MATRIX_DENSE */
  FROND_SOLVER_SPARSE = 1u << 1,       /* takes FROND_MATRIX_CSC */
  FROND_SOLVER_NEEDS_SPD = 1u << 2,    /* the matrix must be symmetric positive definite */
  FROND_SOLVER_RANK_REVEALING = 1u << 3, /* never fails on singular input: truncates */
  FROND_SOLVER_DISTRIBUTED = 1u << 4   /* may run across MPI ranks */
};

/* A back end.  factor() allocates its private state; the remaining calls take
 * it.  inverse_diag may be NULL where the back end cannot give diag(A^-1)
 * cheaply.  Back ends never keep pointers into the caller's matrix. */
typedef struct frond_solver {
  const char *name;
  const char *description;
  unsigned flags;
  frond_status (*factor)(void **state, const frond_matrix *A, const frond_solver_options *opts,
                         frond_error *err);
  /* Solve A X = B in place; B is n x nrhs column-major with leading dim ldb. */
  frond_status (*solve)(void *state, frond_index nrhs, double *B, frond_index ldb,
                        frond_error *err);
  /* d[i] = (A^-1)_ii (the pseudo-inverse for tsvd). */
  frond_status (*inverse_diag)(void *state, double *d, frond_error *err);
  frond_index (*rank)(const void *state);
  double (*rcond)(const void *state);
  void (*destroy)(void *state);
} frond_solver;

extern const frond_solver *const frond_solver_lu;
extern const frond_solver *const frond_solver_cholesky;
extern const frond_solver *const frond_solver_tsvd;

/* The solver registered under name, or NULL (also for back ends not built in:
 * frond_solver_known() tells those apart). */
const frond_solver *frond_solver_by_name(const char *name);
/* 1 when name is a solver frond knows of, built in or not. */
int frond_solver_known(const char *name);
const frond_solver *frond_solver_at(int i);

/* Factor A with solver s (opts may be NULL for defaults).  On success (or a
 * positive warning) *out holds the factorization.  Errors: FROND_ERR_SINGULAR,
 * FROND_ERR_NOT_POSDEF, FROND_ERR_UNSUPPORTED (wrong matrix format),
 * FROND_ERR_INVALID (bad arguments, non-finite entries), FROND_ERR_RANGE (too
 * large for LAPACK's int), FROND_ERR_NOMEM, FROND_ERR_LAPACK.  Returns FROND_WARN_ILL_CONDITIONED when
 * rcond < opts->warn_rcond, FROND_WARN_RANK_DEFICIENT when tsvd truncated. */
frond_status frond_factor_create(frond_factor **out, const frond_solver *s, const frond_matrix *A,
                                 const frond_solver_options *opts, frond_error *err);
frond_status frond_factor_solve(frond_factor *f, frond_index nrhs, double *B, frond_index ldb,
                                frond_error *err);
/* FROND_ERR_UNSUPPORTED when the back end has no inverse_diag. */
frond_status frond_factor_inverse_diag(frond_factor *f, double *d, frond_error *err);
/* Accessors; for NULL, n and rank are 0 and rcond is NaN. */
frond_index frond_factor_n(const frond_factor *f);
frond_index frond_factor_rank(const frond_factor *f);
double frond_factor_rcond(const frond_factor *f);
const frond_solver *frond_factor_solver(const frond_factor *f);
void frond_factor_destroy(frond_factor **f);

#ifdef __cplusplus
}
#endif
#endif
