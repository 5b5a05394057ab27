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
/**
 * @file frond/solver.h
 * @brief Linear solvers: analyse a pattern once, factor its values (again
 *        and again), solve many right-hand sides.
 *
 * A solver is a constant descriptor table (#frond_solver) whose flags
 * (`FROND_SOLVER_*`) say what it takes and can do; a factorization is an
 * opaque #frond_factor made from a #frond_matrix, which is dense
 * (column-major), compressed sparse columns, or rows generated on demand (so
 * that a distributed back end asks each rank for its own rows and no rank
 * ever holds the whole matrix).  Each back end reports the numerical rank it
 * used, an estimate of the reciprocal condition number and its costs
 * (#frond_factor_info), and may give the diagonal of the inverse (for
 * leave-one-out).
 *
 * | name     | method | flags of note |
 * |----------|--------|---------------|
 * | lu       | dense LU with partial pivoting (LAPACK dgetrf) | takes a buffer |
 * | ldlt     | dense symmetric-indefinite LDL^T (LAPACK dsytrf, Bunch-Kaufman) | symmetric; also generated rows |
 * | cholesky | dense Cholesky (LAPACK dpotrf) | SPD only |
 * | tsvd     | truncated eigen/singular value decomposition | rank-revealing: never fails on singular input |
 * | cholmod  | sparse supernodal Cholesky (SuiteSparse CHOLMOD) | SPD only, one triangle, refactors |
 * | umfpack  | sparse LU (SuiteSparse UMFPACK) | refactors |
 * | petsc    | Krylov methods over MPI (PETSc KSP) | dense, sparse or rows; distributed, iterative |
 *
 * The registry (frond_solver_by_name(), frond_solver_at()) lists only the
 * back ends this libfrond was built with; the dense four are always there
 * and exported as #frond_solver_lu, #frond_solver_ldlt,
 * #frond_solver_cholesky and #frond_solver_tsvd.  A factorization may be
 * used from one thread at a time; different factorizations are independent.
 */
#ifndef FROND_SOLVER_H
#define FROND_SOLVER_H

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief How a #frond_matrix stores its entries. */
typedef enum frond_matrix_format {
  FROND_MATRIX_DENSE = 0, /**< column-major, `a[i + j*lda]` */
  FROND_MATRIX_CSC = 1,   /**< compressed sparse columns, 0-based, rows ascending in a column */
  FROND_MATRIX_ROWS = 2   /**< rows generated on demand by callbacks (#frond_matrix_rows) */
} frond_matrix_format;

/** @brief Which triangle a symmetric CSC matrix stores. */
typedef enum frond_triangle {
  FROND_TRIANGLE_BOTH = 0,  /**< every entry (the only choice for unsymmetric matrices) */
  FROND_TRIANGLE_LOWER = 1, /**< entries with row >= column */
  FROND_TRIANGLE_UPPER = 2  /**< entries with row <= column */
} frond_triangle;

/**
 * @brief A matrix given by its rows, for back ends that assemble their own
 *        storage (#FROND_MATRIX_ROWS).
 *
 * Every callback may be called from any rank of a distributed back end, for
 * any set of rows, and must be safe to call concurrently; each returns
 * #FROND_OK or an error that the factorization passes on.  The petsc back
 * end keeps the values its analysis generated for the first numeric
 * factorization given the same frond_matrix_rows (so that costly rows are
 * computed once): change the rows' values in between only through another
 * frond_matrix_rows.
 */
typedef struct frond_matrix_rows {
  void *ctx; /**< the callbacks' first argument */
  /** Dense rows: for `k < nrows`, row `rows[k]` of A into `out[k + j*ld]`
   *  for every column `j < n`.  NULL for a sparse matrix. */
  frond_status (*dense)(void *ctx, frond_index nrows, const frond_index *rows, double *out,
                        frond_index ld);
  /** Sparse rows, first pass: `count[k]` = the stored entries of row
   *  `rows[k]`.  NULL for a dense matrix. */
  frond_status (*sparse_count)(void *ctx, frond_index nrows, const frond_index *rows,
                               frond_index *count);
  /** Sparse rows, second pass: the entries of row `rows[k]`, columns
   *  ascending, at `cols + ptr[k]` and `vals + ptr[k]` (`ptr`: nrows + 1
   *  offsets from 0, from the counts).  NULL for a dense matrix. */
  frond_status (*sparse_fill)(void *ctx, frond_index nrows, const frond_index *rows,
                              const frond_index *ptr, frond_index *cols, double *vals);
  /** Optional: the number of leading rows that have positions in #xy;
   *  distributed back ends use them to give each rank and each subdomain a
   *  compact region.  Rows past them (polynomial coefficients) have none. */
  frond_index npositioned;
  const double *xy; /**< positions of the first #npositioned unknowns, interleaved, or NULL */
} frond_matrix_rows;

/**
 * @brief A square matrix as a solver takes it: dense, CSC or generated rows,
 *        with what is known of its structure.
 *
 * Start from a zeroed struct and set the fields of its format; the optional
 * fields may stay 0.  Back ends never keep pointers into it (but for an
 * #owned buffer, which becomes theirs).
 */
typedef struct frond_matrix {
  frond_matrix_format format; /**< which of the storage fields below hold the entries */
  frond_index n;  /**< the order: the matrix is n x n, n >= 1 */
  int symmetric;  /**< 1: symmetric, which lets back ends use symmetric algorithms (and
                       which the symmetric-only back ends require) */
  int positive_definite; /**< 1 when known to be SPD (iterative back ends may pick CG) */
  int kernel_matrix;     /**< 1 for a kernel's interpolation matrix: positive off-diagonal
                              entries and a spectrum that algebraic multigrid does not
                              resolve, so iterative back ends default to a direct method */
  const double *a; /**< dense: the entries, column-major, both triangles stored */
  frond_index lda; /**< dense: the leading dimension, >= n */
  /** Dense, optional: a buffer the caller gives away (owned == a, lda == n,
   *  from malloc).  Back ends with #FROND_SOLVER_TAKES_BUFFER factor in it
   *  instead of copying (half the peak memory); others free it.  Either way
   *  the caller must not touch it once frond_factor_create() or
   *  frond_factor_numeric() is called, even when the call fails. */
  double *owned;
  const frond_index *colptr; /**< CSC: n+1 column offsets */
  const frond_index *rowind; /**< CSC: colptr[n] row indices, ascending within a column */
  const double *values;      /**< CSC: colptr[n] entries */
  frond_triangle triangle;   /**< symmetric CSC: the stored triangle */
  const frond_matrix_rows *rows; /**< rows: the callbacks */
  /** Optional, any format: the number of leading unknowns whose positions
   *  are in #xy.  Sparse direct back ends then order by geometric nested
   *  dissection, distributed ones partition by region.  Unknowns past
   *  npositioned have no position. */
  frond_index npositioned;
  const double *xy; /**< positions of the first #npositioned unknowns, interleaved, or NULL */
  double coupling_radius; /**< the distance below which two positioned unknowns may couple
                               (a kernel's support radius); 0: unknown */
  /** Optional, dense symmetric: A = [K P; P^T 0] with its last nconstraint
   *  rows and columns the zero block, and #definite_sign * K positive
   *  definite on the null space of P^T (a conditionally positive definite
   *  kernel with a unisolvent polynomial block; with nconstraint 0,
   *  definite_sign * A is SPD).  ldlt then factors by a null-space Cholesky,
   *  falling back to Bunch-Kaufman when rounding leaves the projected block
   *  indefinite. */
  frond_index nconstraint;
  int definite_sign; /**< +1 or -1 as above; 0: nothing known */
} frond_matrix;

/**
 * @brief Options that every back end reads what it needs from; one value,
 *        copied with the settings that carry it.
 *
 * Start from frond_solver_options_default(); zero or empty fields mean "the
 * back end's default".  The string layer (frond_solver_options_set())
 * records which back end each option belongs to (#set_mask), so that
 * frond_solver_options_check() can refuse an option that the chosen solver
 * would ignore.
 */
typedef struct frond_solver_options {
  double tsvd_tol;   /**< tsvd: drop singular values / |eigenvalues| below tsvd_tol times
                          the largest; <= 0: 1e-14 (about 50 eps) */
  double warn_rcond; /**< warn #FROND_WARN_ILL_CONDITIONED below this reciprocal condition
                          estimate; <= 0: 1e-13 */
  char ordering[16]; /**< cholmod, umfpack: "" (auto): geometric when the matrix gives
                          positions and a coupling radius, else the back end's choice;
                          or geometric, amd, metis, nesdis, colamd, natural */
  int supernodal;    /**< cholmod: 0 as CHOLMOD chooses, 1 supernodal, -1 simplicial */
  char ksp_type[32]; /**< petsc: "": gmres for dense systems, cg for SPD sparse ones, else
                          gmres; preonly with a direct pc_type */
  char pc_type[32];  /**< petsc: "": asm (restricted additive Schwarz, LU blocks) for dense
                          systems; for sparse ones gamg, or MUMPS's parallel Cholesky/LU for
                          a kernel matrix (bjacobi with per-rank factors without MUMPS) */
  double rtol;       /**< petsc: relative residual tolerance; <= 0: 1e-10 */
  double atol;       /**< petsc: absolute residual tolerance; <= 0: 1e-50 */
  int max_it;        /**< petsc: iteration limit; <= 0: 10000 */
  int restart;       /**< petsc: gmres restart; <= 0: 200 */
  int overlap;       /**< petsc asm: nearest sites added around each subdomain; 0: 256,
                          < 0: none (the string layer's 0) */
  int block;         /**< petsc asm: sites per subdomain for dense systems; <= 0: 1000 */
  char prefix[32];   /**< petsc: the PETSc options prefix; "": "frond_" */
  char petsc_args[1024]; /**< petsc: PETSc options ("-frond_ksp_monitor ..."), read after
                              PETSC_OPTIONS into the factorization's own options database */
  int comm_set;      /**< 1 when #comm_f holds the communicator (see frond/mpi.h) */
  int comm_f;        /**< petsc: the MPI communicator as a Fortran handle
                          (MPI_Comm_c2f); default PETSC_COMM_WORLD */
  unsigned set_mask; /**< one bit per back-end option set by frond_solver_options_set() */
} frond_solver_options;

/**
 * @brief Fill a solver options value with the defaults (tsvd_tol 1e-14,
 *        warn_rcond 1e-13, everything else zero or empty).
 * @param opts the value to fill; NULL does nothing
 */
void frond_solver_options_default(frond_solver_options *opts);

/**
 * @brief Set one solver option from strings (the layer the CLI's --option
 *        uses).
 *
 * Keys: `tsvd.tol` and `rcond.warn` (every solver; numbers in (0, 1));
 * `ordering` (cholmod, umfpack: auto, geometric, amd, metis, nesdis, colamd,
 * natural); `cholmod.supernodal` (auto, yes, no); `petsc.ksp_type`,
 * `petsc.pc_type` (names), `petsc.rtol`, `petsc.atol` (in (0, 1)),
 * `petsc.max_it`, `petsc.restart`, `petsc.block` (integers >= 1),
 * `petsc.overlap` (an integer >= 0; 0: none), `petsc.prefix` (a name ending
 * in '_'), `petsc.options` (appended to #frond_solver_options::petsc_args).
 *
 * @param opts the options to change
 * @param key the option's name
 * @param value its value
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_UNKNOWN_NAME for an unknown key;
 *         #FROND_ERR_INVALID for a bad value or a NULL argument;
 *         #FROND_ERR_RANGE when `petsc.options` would pass 1023 characters
 */
frond_status frond_solver_options_set(frond_solver_options *opts, const char *key,
                                      const char *value, frond_error *err);
/**
 * @brief Whether a key names a solver option.
 * @param key the name (NULL gives 0)
 * @return 1 when frond_solver_options_set() takes @p key, else 0
 */
int frond_solver_options_has_key(const char *key);
struct frond_solver;
/**
 * @brief Check that a solver reads every back-end option that was set.
 * @param opts the options (NULL passes)
 * @param s the solver that will use them (NULL passes)
 * @param err receives the message naming the option on failure (may be NULL)
 * @return #FROND_OK, or #FROND_ERR_INVALID when @p opts sets an option
 *         (through frond_solver_options_set()) that @p s does not read
 */
frond_status frond_solver_options_check(const frond_solver_options *opts,
                                        const struct frond_solver *s, frond_error *err);

/**
 * @brief An opaque factorization: made by frond_factor_create() (or
 *        frond_factor_analyze() and frond_factor_numeric()), freed by
 *        frond_factor_destroy().
 */
typedef struct frond_factor frond_factor;

/**
 * @brief Flags in frond_solver::flags: what a back end takes and can do.
 *
 * Callers branch on these, never on the identity of a solver.
 */
enum {
  FROND_SOLVER_DENSE = 1u << 0,          /**< takes #FROND_MATRIX_DENSE */
  FROND_SOLVER_SPARSE = 1u << 1,         /**< takes #FROND_MATRIX_CSC */
  FROND_SOLVER_ROWS = 1u << 2,           /**< takes #FROND_MATRIX_ROWS */
  FROND_SOLVER_NEEDS_SYMMETRIC = 1u << 3, /**< the matrix must be symmetric */
  FROND_SOLVER_NEEDS_SPD = 1u << 4,      /**< ... and positive definite */
  FROND_SOLVER_RANK_REVEALING = 1u << 5, /**< never fails on singular input: truncates */
  FROND_SOLVER_DISTRIBUTED = 1u << 6,    /**< runs across MPI ranks (fit and solve are
                                              collective) */
  FROND_SOLVER_REFACTOR = 1u << 7,       /**< numeric() again reuses the analysis */
  FROND_SOLVER_ITERATIVE = 1u << 8,      /**< solves to a tolerance (may not converge) */
  FROND_SOLVER_TAKES_BUFFER = 1u << 9,   /**< factors a dense matrix in the owned buffer */
  FROND_SOLVER_LOWER_ONLY = 1u << 10     /**< symmetric CSC: reads one triangle, so the lower
                                              one is enough (half the memory) */
};

/**
 * @brief What a factorization cost and found, for reports.
 *
 * Counts a back end does not know are 0, doubles NaN.
 */
typedef struct frond_factor_info {
  frond_index n;          /**< the order */
  frond_index rank;       /**< numerical rank used (n unless truncated; 0 before a numeric
                               factorization) */
  double rcond;           /**< reciprocal condition estimate (1-norm), NaN if none */
  frond_index nnz;        /**< stored entries of the matrix given (n^2 dense) */
  frond_index nnz_factor; /**< stored entries of the factors */
  double fill;            /**< nnz_factor / nnz */
  double flops;           /**< floating-point operations of the factorization */
  int iterations;         /**< iterative: iterations of the last solve */
  double residual;        /**< iterative: relative residual of the last solve */
  int ranks;              /**< MPI ranks sharing the work (1 serial) */
  int refactorizations;   /**< numeric() calls on this analysis after the first */
  double seconds_analyze; /**< wall time of the analysis */
  double seconds_numeric; /**< wall time of the last numeric factorization */
  char method[96];        /**< e.g.\ "supernodal, ordering metis", "ksp gmres, pc asm" */
} frond_factor_info;

/**
 * @brief A back end's descriptor table.
 *
 * analyze() allocates its private state from the matrix's pattern (dense
 * back ends: its order); numeric() factors its values and may be called
 * again for another matrix with the same pattern; the remaining calls take
 * the state.  Back ends never keep pointers into the caller's matrix (but
 * for an owned buffer, which is theirs).  inverse_diag, comm and allgather
 * may be NULL.  Programs call the back end through the frond_factor_*()
 * functions, which check arguments, resolve option defaults, time the calls
 * and turn the condition estimate into warnings.
 */
typedef struct frond_solver {
  const char *name;        /**< registry name: "lu", "tsvd", ... */
  const char *description; /**< one line, for --help */
  unsigned flags;          /**< the `FROND_SOLVER_*` flags */
  /** Allocate `*state` from A's pattern and the resolved options. */
  frond_status (*analyze)(void **state, const frond_matrix *A, const frond_solver_options *opts,
                          frond_error *err);
  /** Factor A's values (same format, order and pattern as analysed). */
  frond_status (*numeric)(void *state, const frond_matrix *A, frond_error *err);
  /** Solve A X = B in place; B is n x nrhs column-major with leading
   *  dimension ldb (every rank passes all of B; every rank receives all of
   *  X). */
  frond_status (*solve)(void *state, frond_index nrhs, double *B, frond_index ldb,
                        frond_error *err);
  /** d[i] = (A^-1)_ii (the pseudo-inverse for tsvd); NULL when the back end
   *  cannot give it. */
  frond_status (*inverse_diag)(void *state, double *d, frond_error *err);
  /** Fill the back end's part of a #frond_factor_info. */
  void (*info)(const void *state, frond_factor_info *info);
  /** Free the state. */
  void (*destroy)(void *state);
  /** Distributed back ends: this process's rank and the rank count, without
   *  a factorization (starting the back end's runtime if needed); NULL for
   *  serial ones. */
  frond_status (*comm)(const frond_solver_options *opts, int *rank, int *size,
                       frond_error *err);
  /** Collective: every rank gives count doubles; all receives them in rank
   *  order on every rank (counts may differ between ranks); NULL for serial
   *  back ends. */
  frond_status (*allgather)(void *state, const double *local, frond_index count, double *all,
                            frond_error *err);
} frond_solver;

/** @brief Dense LU with partial pivoting (LAPACK dgetrf); any nonsingular matrix. */
extern const frond_solver *const frond_solver_lu;
/** @brief Dense symmetric-indefinite LDL^T (LAPACK dsytrf), half lu's work; also
 *         takes generated rows. */
extern const frond_solver *const frond_solver_ldlt;
/** @brief Dense Cholesky (LAPACK dpotrf); SPD matrices only. */
extern const frond_solver *const frond_solver_cholesky;
/** @brief Truncated eigen/singular value decomposition: rank-revealing
 *         (the seed's solver).  A symmetric saddle matrix with a polynomial
 *         block of full rank is truncated in the polynomials' null space, so
 *         that the polynomial part is never cut. */
extern const frond_solver *const frond_solver_tsvd;
/** @brief The default of the RBF fits: ldlt's null-space Cholesky where the
 *         ratio of the smallest to the largest |eigenvalue| (inverse and power
 *         iteration) is at least 4 times tsvd.tol, so that tsvd would truncate
 *         nothing; else tsvd.  Rank-revealing; dense matrices. */
extern const frond_solver *const frond_solver_auto;

/**
 * @brief The solver registered under a name.
 *
 * Only built-in back ends are registered; frond_solver_unavailable() tells
 * why a known name is missing.
 *
 * @param name a solver's name (NULL gives NULL)
 * @return the solver, or NULL
 */
const frond_solver *frond_solver_by_name(const char *name);
/**
 * @brief The registered solvers, one by one, in order of preference.
 * @param i a 0-based index
 * @return the i-th solver, or NULL for i < 0 or past the end
 */
const frond_solver *frond_solver_at(int i);
/**
 * @brief Why a solver frond knows is missing from this build.
 * @param name a solver's name
 * @return for a back end frond knows but this build lacks ("cholmod" in a
 *         build without SuiteSparse), a static sentence saying so; NULL
 *         otherwise (a built-in solver, an unknown name, NULL)
 */
const char *frond_solver_unavailable(const char *name);
/**
 * @brief The first registered solver with some flags and without others.
 *
 * E.g.\ the dense rank-revealing fallback:
 * `frond_solver_find(FROND_SOLVER_DENSE | FROND_SOLVER_RANK_REVEALING, FROND_SOLVER_DISTRIBUTED)`.
 *
 * @param need flags the solver must have (all of them)
 * @param avoid flags the solver must not have (any of them)
 * @return the solver, or NULL when none qualifies
 */
const frond_solver *frond_solver_find(unsigned need, unsigned avoid);
/**
 * @brief Whether a solver has every flag in a set.
 * @param s the solver (NULL gives 0)
 * @param flags `FROND_SOLVER_*` flags
 * @return 1 when `s->flags` includes all of @p flags, else 0
 */
int frond_solver_has(const frond_solver *s, unsigned flags);
/**
 * @brief The rank and rank count this process would use with a solver.
 * @param s the solver
 * @param opts its options (may be NULL: the defaults)
 * @param rank receives the rank, 0 for serial back ends (may be NULL)
 * @param size receives the rank count, 1 for serial back ends (may be NULL)
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID (@p s NULL); errors of a distributed
 *         back end's runtime
 */
frond_status frond_solver_comm(const frond_solver *s, const frond_solver_options *opts,
                               int *rank, int *size, frond_error *err);

/**
 * @brief Analyse and factor a matrix.
 *
 * A direct solver that can neither truncate nor iterate refuses a matrix
 * whose reciprocal condition estimate is below the machine epsilon
 * (#FROND_ERR_SINGULAR, naming the rank-revealing solver to use).  A dense
 * #frond_matrix::owned buffer is the library's from this call on, even when
 * it fails.
 *
 * @param out receives the factorization (NULL after a failure)
 * @param s the solver
 * @param A the matrix
 * @param opts the options (NULL: the defaults)
 * @param err receives the message on failure or warning (may be NULL)
 * @return #FROND_OK; warnings #FROND_WARN_ILL_CONDITIONED (rcond below
 *         frond_solver_options::warn_rcond) and #FROND_WARN_RANK_DEFICIENT
 *         (tsvd truncated), with a usable factorization; errors
 *         #FROND_ERR_SINGULAR, #FROND_ERR_NOT_POSDEF, #FROND_ERR_UNSUPPORTED
 *         (a format or property the back end does not take),
 *         #FROND_ERR_INVALID (bad arguments, non-finite entries),
 *         #FROND_ERR_RANGE (too large for the back end's index type),
 *         #FROND_ERR_NOMEM, #FROND_ERR_LAPACK
 */
frond_status frond_factor_create(frond_factor **out, const frond_solver *s, const frond_matrix *A,
                                 const frond_solver_options *opts, frond_error *err);
/**
 * @brief The first half of frond_factor_create(): analyse a matrix's pattern
 *        (its values are not read).
 *
 * Solves before the first frond_factor_numeric() are #FROND_ERR_STATE.
 *
 * @param out receives the factorization (NULL after a failure)
 * @param s the solver
 * @param A the matrix
 * @param opts the options (NULL: the defaults)
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID, #FROND_ERR_UNSUPPORTED,
 *         #FROND_ERR_RANGE, #FROND_ERR_NOMEM, or a back end's error
 */
frond_status frond_factor_analyze(frond_factor **out, const frond_solver *s,
                                  const frond_matrix *A, const frond_solver_options *opts,
                                  frond_error *err);
/**
 * @brief The second half: factor a matrix's values.
 *
 * May be called again with a matrix of the same format, order and pattern;
 * back ends without #FROND_SOLVER_REFACTOR redo their whole factorization.
 * After a failure the factorization cannot solve until a numeric call
 * succeeds.
 *
 * @param f the analysed factorization
 * @param A the matrix (its #frond_matrix::owned buffer becomes the library's)
 * @param err receives the message on failure or warning (may be NULL)
 * @return as frond_factor_create(), and #FROND_ERR_INVALID for a matrix
 *         whose format, order or pattern differs from the analysed one
 */
frond_status frond_factor_numeric(frond_factor *f, const frond_matrix *A, frond_error *err);
/**
 * @brief Solve A X = B in place.
 * @param f the factorization
 * @param nrhs the number of right-hand sides (0 does nothing)
 * @param B n x nrhs numbers, column-major; receives X
 * @param ldb the leading dimension of B, >= n
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_STATE before a numeric factorization;
 *         #FROND_ERR_INVALID (NULL, negative nrhs, ldb < n);
 *         #FROND_WARN_NOT_CONVERGED or a back end's error
 */
frond_status frond_factor_solve(frond_factor *f, frond_index nrhs, double *B, frond_index ldb,
                                frond_error *err);
/**
 * @brief The diagonal of the inverse (of the pseudo-inverse for tsvd), for
 *        leave-one-out formulas.
 * @param f the factorization
 * @param d receives n numbers
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_UNSUPPORTED when the back end has no
 *         inverse_diag; #FROND_ERR_STATE before a numeric factorization;
 *         #FROND_ERR_INVALID (NULL arguments)
 */
frond_status frond_factor_inverse_diag(frond_factor *f, double *d, frond_error *err);
/**
 * @brief Collective gather (see frond_solver::allgather); serial back ends
 *        copy @p local to @p all.
 * @param f the factorization
 * @param local this rank's count numbers
 * @param count the number of numbers this rank gives, >= 0
 * @param all receives every rank's numbers in rank order
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID (bad arguments); a back end's error
 */
frond_status frond_factor_allgather(frond_factor *f, const double *local, frond_index count,
                                    double *all, frond_error *err);
/**
 * @brief The order of a factorization's matrix.
 * @param f the factorization (NULL gives 0)
 * @return n
 */
frond_index frond_factor_n(const frond_factor *f);
/**
 * @brief The numerical rank used.
 * @param f the factorization (NULL gives 0)
 * @return n unless truncated; 0 before a numeric factorization
 */
frond_index frond_factor_rank(const frond_factor *f);
/**
 * @brief The reciprocal condition estimate (1-norm).
 * @param f the factorization (NULL gives NaN)
 * @return the estimate; NaN before a numeric factorization or when the
 *         back end gives none
 */
double frond_factor_rcond(const frond_factor *f);
/**
 * @brief The solver of a factorization.
 * @param f the factorization (NULL gives NULL)
 * @return the solver
 */
const frond_solver *frond_factor_solver(const frond_factor *f);
/**
 * @brief MPI rank and rank count of a factorization.
 * @param f the factorization
 * @param rank receives the rank, 0 when serial (may be NULL)
 * @param size receives the rank count, 1 when serial (may be NULL)
 */
void frond_factor_comm(const frond_factor *f, int *rank, int *size);
/**
 * @brief A factorization's report.
 * @param f the factorization (NULL gives zeros, NaN doubles and one rank)
 * @param info receives the report (NULL does nothing)
 */
void frond_factor_get_info(const frond_factor *f, frond_factor_info *info);
/**
 * @brief Free a factorization and set `*f` to NULL (collective for a
 *        distributed back end).
 * @param f the factorization's handle; NULL or a NULL handle does nothing
 */
void frond_factor_destroy(frond_factor **f);

#ifdef __cplusplus
}
#endif
#endif
