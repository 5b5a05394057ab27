/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond linear solvers: analyse a pattern once, factor its values (again and
 * again), solve many right-hand sides.
 *
 * A solver is a constant descriptor table whose flags say what it can do; a
 * factorization is an opaque frond_factor made from a frond_matrix, which is
 * dense (column-major), compressed sparse columns, or rows generated on
 * demand (so that a distributed back end asks each rank for its own rows and
 * no rank ever holds the whole matrix).  Each back end reports the numerical
 * rank it used, an estimate of the reciprocal condition number and its costs
 * (frond_factor_info), and may give the diagonal of the inverse (for
 * leave-one-out).
 *
 *   lu        dense LU with partial pivoting (LAPACK dgetrf)
 *   ldlt      dense symmetric-indefinite LDL^T (LAPACK dsytrf, Bunch-Kaufman)
 *   cholesky  dense Cholesky (LAPACK dpotrf), SPD only
 *   tsvd      truncated eigen/singular value decomposition, rank-revealing
 *   cholmod   sparse supernodal Cholesky (SuiteSparse CHOLMOD), SPD only
 *   umfpack   sparse LU (SuiteSparse UMFPACK), any nonsingular matrix
 *   petsc     Krylov methods over MPI (PETSc KSP), dense or sparse
 * The registry lists only the back ends this libfrond was built with. */
#ifndef FROND_SOLVER_H
#define FROND_SOLVER_H

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum frond_matrix_format {
  FROND_MATRIX_DENSE = 0, /* column-major a[i + j*lda] */
  FROND_MATRIX_CSC = 1,   /* compressed sparse columns, 0-based, rows ascending in a column */
  FROND_MATRIX_ROWS = 2   /* rows generated on demand by callbacks (frond_matrix_rows) */
} frond_matrix_format;

/* Which triangle a symmetric CSC matrix stores. */
typedef enum frond_triangle {
  FROND_TRIANGLE_BOTH = 0,  /* every entry (the only choice for unsymmetric matrices) */
  FROND_TRIANGLE_LOWER = 1, /* entries with row >= column */
  FROND_TRIANGLE_UPPER = 2  /* entries with row <= column */
} frond_triangle;

/* A matrix given by its rows, for back ends that assemble their own storage.
 * Every callback may be called from any rank of a distributed back end, for
 * any set of rows, and must be safe to call concurrently.  The petsc back end
 * keeps the values its analysis generated for the first numeric
 * factorization given the same frond_matrix_rows (so that costly rows are
 * computed once): change the rows' values in between only through another
 * frond_matrix_rows. */
typedef struct frond_matrix_rows {
  void *ctx;
  /* Dense: for k < nrows, row rows[k] of A into out[k + j*ld] for every
   * column j < n.  NULL for a sparse matrix. */
  frond_status (*dense)(void *ctx, frond_index nrows, const frond_index *rows, double *out,
                        frond_index ld);
  /* Sparse: count[k] = stored entries of row rows[k]; then those entries,
   * columns ascending, at cols/vals + ptr[k] (ptr: nrows + 1 offsets from
   * 0).  NULL for a dense matrix. */
  frond_status (*sparse_count)(void *ctx, frond_index nrows, const frond_index *rows,
                               frond_index *count);
  frond_status (*sparse_fill)(void *ctx, frond_index nrows, const frond_index *rows,
                              const frond_index *ptr, frond_index *cols, double *vals);
  /* Optional positions of the unknowns (xy interleaved) for the first
   * npositioned rows, which distributed back ends use to give each rank and
   * each subdomain a compact region; rows past them (polynomial
   * coefficients) have none. */
  frond_index npositioned;
  const double *xy;
} frond_matrix_rows;

typedef struct frond_matrix {
  frond_matrix_format format;
  frond_index n;  /* square, n x n */
  int symmetric;  /* 1: symmetric, which lets back ends use symmetric algorithms */
  int positive_definite; /* 1 when known to be SPD (iterative back ends may pick CG) */
  int kernel_matrix;     /* 1 for a kernel's interpolation matrix: positive off-diagonal
                            entries and a spectrum that algebraic multigrid does not
                            resolve, so iterative back ends default to a direct method */
  /* dense: both triangles stored */
  const double *a;
  frond_index lda;
  /* dense, optional: a buffer the caller gives away (owned == a, lda == n,
   * from malloc).  Back ends with FROND_SOLVER_TAKES_BUFFER factor in it
   * instead of copying (half the peak memory); others free it.  Either way
   * the caller must not touch it once frond_factor_create or
   * frond_factor_numeric is called, even when the call fails. */
  double *owned;
  /* CSC */
  const frond_index *colptr; /* n+1 entries */
  const frond_index *rowind; /* colptr[n] entries */
  const double *values;      /* colptr[n] entries */
  frond_triangle triangle;   /* symmetric CSC: the stored triangle */
  /* rows */
  const frond_matrix_rows *rows;
  /* optional, any format: positions (xy interleaved) of the first
   * npositioned unknowns, and the distance below which two of them may
   * couple (a kernel's support radius; 0: unknown).  Sparse direct back
   * ends then order by geometric nested dissection, distributed ones
   * partition by region.  Unknowns past npositioned have no position. */
  frond_index npositioned;
  const double *xy;
  double coupling_radius;
  /* optional, dense symmetric: A = [K P; P^T 0] with its last nconstraint
   * rows and columns the zero block, and definite_sign * K positive
   * definite on the null space of P^T (a conditionally positive definite
   * kernel with a unisolvent polynomial block; with nconstraint 0,
   * definite_sign * A is SPD).  0: nothing known.  ldlt then factors by a
   * null-space Cholesky, falling back to Bunch-Kaufman when rounding
   * leaves the projected block indefinite. */
  frond_index nconstraint;
  int definite_sign;
} frond_matrix;

/* Options every back end reads what it needs from; one value, copied with
 * the settings that carry it.  Start from frond_solver_options_default();
 * zero or empty fields mean "the back end's default".  The string layer
 * (frond_solver_options_set) records which back end each option belongs
 * to, so that frond_solver_options_check can refuse an option that the
 * chosen solver would ignore. */
typedef struct frond_solver_options {
  double tsvd_tol;   /* tsvd: drop singular values / |eigenvalues| below tsvd_tol times the
                        largest; <= 0: 1e-14 (about 50 eps) */
  double warn_rcond; /* warn FROND_WARN_ILL_CONDITIONED below this reciprocal condition
                        estimate; <= 0: 1e-13 */
  /* sparse direct back ends (cholmod, umfpack) */
  char ordering[16]; /* "": geometric when the matrix gives positions and a coupling radius,
                        else the back end's choice; geometric, amd, metis, nesdis, colamd,
                        natural */
  int supernodal;    /* cholmod: 0 as CHOLMOD chooses, 1 supernodal, -1 simplicial */
  /* iterative and distributed back end (petsc) */
  char ksp_type[32]; /* "": gmres for dense systems, cg for SPD sparse ones, else gmres;
                        preonly with a direct pc_type */
  char pc_type[32];  /* "": asm (restricted additive Schwarz, LU blocks) for dense systems;
                        for sparse ones gamg, or MUMPS's parallel Cholesky/LU for a
                        kernel matrix (bjacobi with per-rank factors without MUMPS) */
  double rtol;       /* relative residual tolerance; <= 0: 1e-10 */
  double atol;       /* absolute residual tolerance; <= 0: 1e-50 */
  int max_it;        /* iteration limit; <= 0: 10000 */
  int restart;       /* gmres restart; <= 0: 200 */
  int overlap;       /* asm: nearest sites added around each subdomain; 0: 256, < 0: none */
  int block;         /* asm: sites per subdomain for dense systems; <= 0: 1000 */
  char prefix[32];   /* PETSc options prefix; "": "frond_" */
  char petsc_args[1024]; /* PETSc options ("-frond_ksp_monitor ..."), read after
                            PETSC_OPTIONS into the factorization's own options database */
  int comm_set;      /* 1 when comm_f holds the communicator (frond/mpi.h) */
  int comm_f;        /* MPI communicator as a Fortran handle (MPI_Comm_c2f); default
                        PETSC_COMM_WORLD */
  unsigned set_mask; /* bit per back-end option set by frond_solver_options_set */
} frond_solver_options;

/* Fill opts with the defaults. */
void frond_solver_options_default(frond_solver_options *opts);

/* The string layer.  Keys: tsvd.tol, rcond.warn (every solver); ordering
 * (cholmod, umfpack); cholmod.supernodal (auto|yes|no); petsc.ksp_type,
 * petsc.pc_type, petsc.rtol, petsc.atol, petsc.max_it, petsc.restart,
 * petsc.overlap, petsc.block, petsc.prefix, petsc.options (appended).
 * FROND_ERR_UNKNOWN_NAME for an unknown key, FROND_ERR_INVALID for a bad
 * value. */
frond_status frond_solver_options_set(frond_solver_options *opts, const char *key,
                                      const char *value, frond_error *err);
/* 1 when key names a solver option (one frond_solver_options_set takes). */
int frond_solver_options_has_key(const char *key);
/* FROND_ERR_INVALID, naming the option, when opts sets an option that
 * solver s does not read. */
struct frond_solver;
frond_status frond_solver_options_check(const frond_solver_options *opts,
                                        const struct frond_solver *s, frond_error *err);

typedef struct frond_factor frond_factor;

/* Flags in frond_solver.flags: what a back end takes and can do.  Callers
 * branch on these, never on the identity of a solver. */
enum {
  FROND_SOLVER_DENSE = 1u << 0,          /* takes FROND_MATRIX_DENSE */
  FROND_SOLVER_SPARSE = 1u << 1,         /* takes FROND_MATRIX_CSC */
  FROND_SOLVER_ROWS = 1u << 2,           /* takes FROND_MATRIX_ROWS */
  FROND_SOLVER_NEEDS_SYMMETRIC = 1u << 3, /* the matrix must be symmetric */
  FROND_SOLVER_NEEDS_SPD = 1u << 4,      /* ... and positive definite */
  FROND_SOLVER_RANK_REVEALING = 1u << 5, /* never fails on singular input: truncates */
  FROND_SOLVER_DISTRIBUTED = 1u << 6,    /* runs across MPI ranks (fit and solve collective) */
  FROND_SOLVER_REFACTOR = 1u << 7,       /* numeric() again reuses the analysis */
  FROND_SOLVER_ITERATIVE = 1u << 8,      /* solves to a tolerance (may not converge) */
  FROND_SOLVER_TAKES_BUFFER = 1u << 9,   /* factors a dense matrix in the owned buffer */
  FROND_SOLVER_LOWER_ONLY = 1u << 10     /* symmetric CSC: reads one triangle, so the lower
                                            one is enough (half the memory) */
};

/* What a factorization cost and found, for reports.  Counts a back end does
 * not know are 0 (or NaN for the doubles). */
typedef struct frond_factor_info {
  frond_index n;          /* order */
  frond_index rank;       /* numerical rank used (n unless truncated) */
  double rcond;           /* reciprocal condition estimate (1-norm), NaN if none */
  frond_index nnz;        /* stored entries of the matrix given (n^2 dense) */
  frond_index nnz_factor; /* stored entries of the factors */
  double fill;            /* nnz_factor / nnz */
  double flops;           /* floating-point operations of the factorization */
  int iterations;         /* iterative: iterations of the last solve */
  double residual;        /* iterative: relative residual of the last solve */
  int ranks;              /* MPI ranks sharing the work (1 serial) */
  int refactorizations;   /* numeric() calls on this analysis after the first */
  double seconds_analyze; /* wall time of the analysis, of the last numeric factorization */
  double seconds_numeric;
  char method[96];        /* e.g. "supernodal, ordering metis", "ksp gmres, pc asm" */
} frond_factor_info;

/* A back end.  analyze() allocates its private state from the matrix's
 * pattern (dense back ends: its order); numeric() factors its values and may
 * be called again for another matrix with the same pattern; the remaining
 * calls take the state.  Back ends never keep pointers into the caller's
 * matrix (but for an owned buffer, which is theirs).  inverse_diag, comm and
 * allgather may be NULL. */
typedef struct frond_solver {
  const char *name;
  const char *description;
  unsigned flags;
  frond_status (*analyze)(void **state, const frond_matrix *A, const frond_solver_options *opts,
                          frond_error *err);
  frond_status (*numeric)(void *state, const frond_matrix *A, frond_error *err);
  /* Solve A X = B in place; B is n x nrhs column-major with leading dim ldb
   * (every rank passes all of B; every rank receives all of X). */
  frond_status (*solve)(void *state, frond_index nrhs, double *B, frond_index ldb,
                        frond_error *err);
  /* d[i] = (A^-1)_ii (the pseudo-inverse for tsvd). */
  frond_status (*inverse_diag)(void *state, double *d, frond_error *err);
  void (*info)(const void *state, frond_factor_info *info);
  void (*destroy)(void *state);
  /* Distributed back ends: this process's rank and the rank count, without a
   * factorization (starting the back end's runtime if needed). */
  frond_status (*comm)(const frond_solver_options *opts, int *rank, int *size,
                       frond_error *err);
  /* Collective: every rank gives count doubles; all receives them in rank
   * order on every rank (counts may differ between ranks). */
  frond_status (*allgather)(void *state, const double *local, frond_index count, double *all,
                            frond_error *err);
} frond_solver;

extern const frond_solver *const frond_solver_lu;
extern const frond_solver *const frond_solver_ldlt;
extern const frond_solver *const frond_solver_cholesky;
extern const frond_solver *const frond_solver_tsvd;

/* The solver registered under name, or NULL.  Only built-in back ends are
 * registered; frond_solver_unavailable tells why a known name is missing. */
const frond_solver *frond_solver_by_name(const char *name);
const frond_solver *frond_solver_at(int i);
/* For a back end frond knows but this build lacks ("cholmod" in a build
 * without SuiteSparse), a sentence saying so; NULL otherwise. */
const char *frond_solver_unavailable(const char *name);
/* The first registered solver whose flags include all of `need` and none of
 * `avoid`, or NULL.  E.g. the dense rank-revealing fallback:
 * frond_solver_find(FROND_SOLVER_DENSE | FROND_SOLVER_RANK_REVEALING,
 * FROND_SOLVER_DISTRIBUTED). */
const frond_solver *frond_solver_find(unsigned need, unsigned avoid);
/* 1 when s has every flag in `flags`. */
int frond_solver_has(const frond_solver *s, unsigned flags);
/* The rank and rank count this process would use with solver s and opts
 * (0 and 1 for serial back ends). */
frond_status frond_solver_comm(const frond_solver *s, const frond_solver_options *opts,
                               int *rank, int *size, frond_error *err);

/* Analyse and factor A with solver s (opts may be NULL for defaults).  On
 * success (or a positive warning) *out holds the factorization.  Errors:
 * FROND_ERR_SINGULAR, FROND_ERR_NOT_POSDEF, FROND_ERR_UNSUPPORTED (a format
 * or property the back end does not take), FROND_ERR_INVALID (bad
 * arguments, non-finite entries), FROND_ERR_RANGE (too large for the back
 * end's index type), FROND_ERR_NOMEM, FROND_ERR_LAPACK.  Warnings:
 * FROND_WARN_ILL_CONDITIONED when rcond < opts->warn_rcond,
 * FROND_WARN_RANK_DEFICIENT when tsvd truncated. */
frond_status frond_factor_create(frond_factor **out, const frond_solver *s, const frond_matrix *A,
                                 const frond_solver_options *opts, frond_error *err);
/* The two halves: analyse A's pattern (values are not read), then factor
 * values.  frond_factor_numeric may be called again with a matrix of the
 * same format, order and pattern; back ends without FROND_SOLVER_REFACTOR
 * redo their whole factorization.  Solves before the first numeric call are
 * FROND_ERR_STATE. */
frond_status frond_factor_analyze(frond_factor **out, const frond_solver *s,
                                  const frond_matrix *A, const frond_solver_options *opts,
                                  frond_error *err);
frond_status frond_factor_numeric(frond_factor *f, const frond_matrix *A, frond_error *err);
frond_status frond_factor_solve(frond_factor *f, frond_index nrhs, double *B, frond_index ldb,
                                frond_error *err);
/* FROND_ERR_UNSUPPORTED when the back end has no inverse_diag. */
frond_status frond_factor_inverse_diag(frond_factor *f, double *d, frond_error *err);
/* Collective gather (see frond_solver.allgather); serial back ends copy. */
frond_status frond_factor_allgather(frond_factor *f, const double *local, frond_index count,
                                    double *all, frond_error *err);
/* Accessors; for NULL, n and rank are 0 and rcond is NaN. */
frond_index frond_factor_n(const frond_factor *f);
frond_index frond_factor_rank(const frond_factor *f);
double frond_factor_rcond(const frond_factor *f);
const frond_solver *frond_factor_solver(const frond_factor *f);
/* MPI rank and rank count of the factorization (0 and 1 when serial). */
void frond_factor_comm(const frond_factor *f, int *rank, int *size);
void frond_factor_get_info(const frond_factor *f, frond_factor_info *info);
void frond_factor_destroy(frond_factor **f);

#ifdef __cplusplus
}
#endif
#endif
