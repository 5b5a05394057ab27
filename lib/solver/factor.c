/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The solver-independent face of a factorization: argument checks, option
 * defaults, timing, and the conditioning warnings, so that every back end
 * reports them the same way. */
#define _POSIX_C_SOURCE 200809L
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../core/internal.h"
#include "solver_impl.h"

struct frond_factor {
  const frond_solver *solver;
  void *state;
  frond_index n;
  frond_matrix_format format;
  frond_index nnz;  /* pattern size at analysis: what numeric() must match */
  int numeric_done; /* a usable factorization is in place */
  int numeric_calls;
  frond_index rank;
  double rcond;
  double seconds_analyze, seconds_numeric;
  frond_solver_options opts; /* resolved: no unset fields */
};

double frond__seconds(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static const char *name_of(const frond_solver *s) { return s && s->name ? s->name : "solver"; }

static frond_status check_matrix(const frond_solver *s, const frond_matrix *A, frond_error *err)
{
  const char *who = name_of(s);
  if (!A) return frond__fail(err, FROND_ERR_INVALID, "%s: matrix is NULL", who);
  if (A->n < 1)
    return frond__fail(err, FROND_ERR_INVALID, "%s: matrix order n = %lld, must be at least 1",
                       who, (long long)A->n);
  switch (A->format) {
  case FROND_MATRIX_DENSE:
    if (!(s->flags & FROND_SOLVER_DENSE))
      return frond__fail(err, FROND_ERR_UNSUPPORTED, "%s: takes %s, not a dense matrix", who,
                         s->flags & FROND_SOLVER_SPARSE ? "compressed sparse columns"
                                                        : "generated rows");
    if (!A->a) return frond__fail(err, FROND_ERR_INVALID, "%s: matrix entries are NULL", who);
    if (A->lda < A->n)
      return frond__fail(err, FROND_ERR_INVALID, "%s: lda = %lld is less than n = %lld", who,
                         (long long)A->lda, (long long)A->n);
    break;
  case FROND_MATRIX_CSC:
    if (!(s->flags & FROND_SOLVER_SPARSE))
      return frond__fail(err, FROND_ERR_UNSUPPORTED,
                         "%s: takes a dense matrix, not compressed sparse columns", who);
    if (A->triangle != FROND_TRIANGLE_BOTH && !A->symmetric)
      return frond__fail(err, FROND_ERR_INVALID,
                         "%s: only a symmetric matrix may store one triangle", who);
    if (A->triangle != FROND_TRIANGLE_BOTH && !(s->flags & FROND_SOLVER_LOWER_ONLY))
      return frond__fail(err, FROND_ERR_UNSUPPORTED,
                         "%s: needs both triangles of a symmetric sparse matrix", who);
    break;
  case FROND_MATRIX_ROWS:
    if (!(s->flags & FROND_SOLVER_ROWS))
      return frond__fail(err, FROND_ERR_UNSUPPORTED, "%s: does not take generated rows", who);
    if (!A->rows || (!A->rows->dense && (!A->rows->sparse_count || !A->rows->sparse_fill)))
      return frond__fail(err, FROND_ERR_INVALID, "%s: generated rows without callbacks", who);
    break;
  default:
    return frond__fail(err, FROND_ERR_INVALID, "%s: unknown matrix format %d", who,
                       (int)A->format);
  }
  if ((s->flags & (FROND_SOLVER_NEEDS_SYMMETRIC | FROND_SOLVER_NEEDS_SPD)) && !A->symmetric)
    return frond__fail(err, FROND_ERR_UNSUPPORTED,
                       "%s: needs a symmetric%s matrix; this one is not flagged symmetric", who,
                       s->flags & FROND_SOLVER_NEEDS_SPD ? " positive definite" : "");
  return FROND_OK;
}

static frond_index pattern_size(const frond_matrix *A)
{
  if (A->format == FROND_MATRIX_CSC && A->colptr) return A->colptr[A->n];
  if (A->format == FROND_MATRIX_DENSE) return A->n * A->n;
  return 0;
}

frond_status frond_factor_analyze(frond_factor **out, const frond_solver *s,
                                  const frond_matrix *A, const frond_solver_options *opts,
                                  frond_error *err)
{
  frond_error_clear(err);
  if (!out) return frond__fail(err, FROND_ERR_INVALID, "frond_factor_analyze: out is NULL");
  *out = NULL;
  if (!s) return frond__fail(err, FROND_ERR_INVALID, "frond_factor_analyze: solver is NULL");
  if (!s->analyze || !s->numeric || !s->solve)
    return frond__fail(err, FROND_ERR_INVALID, "%s: solver table lacks analyze, numeric or solve",
                       name_of(s));
  frond_status st = check_matrix(s, A, err);
  if (st < 0) return st;
  if (A->format == FROND_MATRIX_CSC && (st = frond__check_csc(A, name_of(s), err)) < 0) return st;

  frond_factor *f = calloc(1, sizeof *f);
  if (!f) return frond__fail(err, FROND_ERR_NOMEM, "%s: cannot allocate a factor", name_of(s));
  f->solver = s;
  f->n = A->n;
  f->format = A->format;
  f->nnz = pattern_size(A);
  f->rcond = NAN;
  frond__solver_options_resolve(opts, &f->opts);
  double t0 = frond__seconds();
  st = s->analyze(&f->state, A, &f->opts, err);
  f->seconds_analyze = frond__seconds() - t0;
  if (st < 0) {
    /* A back end that failed owns nothing, but be safe if it left state behind. */
    if (f->state && s->destroy) s->destroy(f->state);
    free(f);
    return st;
  }
  *out = f;
  return st;
}

/* The conditioning verdict after a numeric factorization. */
static frond_status verdict(frond_factor *f, frond_error *err)
{
  const frond_solver *s = f->solver;
  frond_factor_info info;
  memset(&info, 0, sizeof info);
  info.rank = f->n;
  info.rcond = NAN;
  if (s->info) s->info(f->state, &info);
  f->rank = info.rank;
  f->rcond = info.rcond;
  /* As LAPACK's expert drivers do, a matrix whose reciprocal condition is
   * below the machine epsilon is singular to working precision: a direct
   * solver that cannot truncate would return digits that mean nothing. */
  if (!(s->flags & (FROND_SOLVER_RANK_REVEALING | FROND_SOLVER_ITERATIVE)) &&
      f->rcond < DBL_EPSILON) {
    const frond_solver *rr = frond_solver_find(FROND_SOLVER_DENSE | FROND_SOLVER_RANK_REVEALING, 0);
    return frond__fail(err, FROND_ERR_SINGULAR,
                       "%s: singular to working precision (rcond = %.3g)%s%s%s", s->name, f->rcond,
                       rr ? ": use the " : "", rr ? rr->name : "", rr ? " solver" : "");
  }
  /* NaN rcond (a back end without an estimate) must not warn: test with <. */
  int deficient = f->rank < f->n;
  int ill = f->rcond < f->opts.warn_rcond;
  if (deficient && ill)
    return frond__fail(err, FROND_WARN_RANK_DEFICIENT,
                       "%s: rank-deficient: kept %lld of %lld (tol %.3g); ill-conditioned, "
                       "rcond = %.3g",
                       s->name, (long long)f->rank, (long long)f->n, f->opts.tsvd_tol, f->rcond);
  if (deficient)
    return frond__fail(err, FROND_WARN_RANK_DEFICIENT,
                       "%s: rank-deficient: kept %lld of %lld (tol %.3g)", s->name,
                       (long long)f->rank, (long long)f->n, f->opts.tsvd_tol);
  if (ill)
    return frond__fail(err, FROND_WARN_ILL_CONDITIONED, "%s: ill-conditioned, rcond = %.3g",
                       s->name, f->rcond);
  return FROND_OK;
}

frond_status frond_factor_numeric(frond_factor *f, const frond_matrix *A, frond_error *err)
{
  frond_error_clear(err);
  double *owned = A ? A->owned : NULL;
  frond_status st = FROND_OK;
  if (!f) {
    st = frond__fail(err, FROND_ERR_INVALID, "frond_factor_numeric: factor is NULL");
    goto fail;
  }
  const frond_solver *s = f->solver;
  if ((st = check_matrix(s, A, err)) < 0) goto fail;
  if (A->format != f->format || A->n != f->n || pattern_size(A) != f->nnz) {
    st = frond__fail(err, FROND_ERR_INVALID,
                     "%s: the matrix differs in format, order or pattern from the analysed one",
                     s->name);
    goto fail;
  }
  if (A->format == FROND_MATRIX_CSC && (st = frond__check_csc(A, s->name, err)) < 0) goto fail;
  f->numeric_done = 0;
  double t0 = frond__seconds();
  if (owned && !(s->flags & FROND_SOLVER_TAKES_BUFFER)) {
    /* the back end copies: hand it the buffer as plain values, free it after */
    frond_matrix plain = *A;
    plain.owned = NULL;
    st = s->numeric(f->state, &plain, err);
    free(owned);
  } else {
    st = s->numeric(f->state, A, err); /* the back end keeps or frees owned */
  }
  owned = NULL;
  f->seconds_numeric = frond__seconds() - t0;
  f->numeric_calls++;
  if (st < 0) return st;
  frond_status v = verdict(f, err);
  if (v < 0) return v;
  f->numeric_done = 1;
  return frond__worse(st, v);

fail:
  free(owned);
  return st;
}

frond_status frond_factor_create(frond_factor **out, const frond_solver *s, const frond_matrix *A,
                                 const frond_solver_options *opts, frond_error *err)
{
  frond_status st = frond_factor_analyze(out, s, A, opts, err);
  if (st < 0) {
    if (A) free(A->owned);
    return st;
  }
  st = frond_factor_numeric(*out, A, err);
  if (st < 0) frond_factor_destroy(out);
  return st;
}

frond_status frond_factor_solve(frond_factor *f, frond_index nrhs, double *B, frond_index ldb,
                                frond_error *err)
{
  frond_error_clear(err);
  if (!f) return frond__fail(err, FROND_ERR_INVALID, "frond_factor_solve: factor is NULL");
  if (!f->numeric_done)
    return frond__fail(err, FROND_ERR_STATE, "%s: solve before a numeric factorization",
                       f->solver->name);
  if (nrhs < 0)
    return frond__fail(err, FROND_ERR_INVALID, "%s: nrhs = %lld is negative", f->solver->name,
                       (long long)nrhs);
  if (nrhs == 0) return FROND_OK;
  if (!B)
    return frond__fail(err, FROND_ERR_INVALID, "%s: right-hand sides are NULL", f->solver->name);
  if (ldb < f->n)
    return frond__fail(err, FROND_ERR_INVALID, "%s: ldb = %lld is less than n = %lld",
                       f->solver->name, (long long)ldb, (long long)f->n);
  return f->solver->solve(f->state, nrhs, B, ldb, err);
}

frond_status frond_factor_inverse_diag(frond_factor *f, double *d, frond_error *err)
{
  frond_error_clear(err);
  if (!f) return frond__fail(err, FROND_ERR_INVALID, "frond_factor_inverse_diag: factor is NULL");
  if (!f->numeric_done)
    return frond__fail(err, FROND_ERR_STATE, "%s: inverse_diag before a numeric factorization",
                       f->solver->name);
  if (!d)
    return frond__fail(err, FROND_ERR_INVALID, "%s: output array d is NULL", f->solver->name);
  if (!f->solver->inverse_diag)
    return frond__fail(err, FROND_ERR_UNSUPPORTED, "%s: cannot give the diagonal of the inverse",
                       f->solver->name);
  return f->solver->inverse_diag(f->state, d, err);
}

frond_status frond_factor_allgather(frond_factor *f, const double *local, frond_index count,
                                    double *all, frond_error *err)
{
  if (!f || count < 0 || (count > 0 && (!local || !all)))
    return frond__fail(err, FROND_ERR_INVALID, "frond_factor_allgather: bad arguments");
  if (f->solver->allgather) return f->solver->allgather(f->state, local, count, all, err);
  if (count > 0 && all != local) memmove(all, local, sizeof(double) * (size_t)count);
  return FROND_OK;
}

frond_index frond_factor_n(const frond_factor *f) { return f ? f->n : 0; }

frond_index frond_factor_rank(const frond_factor *f) { return f && f->numeric_done ? f->rank : 0; }

double frond_factor_rcond(const frond_factor *f) { return f && f->numeric_done ? f->rcond : NAN; }

const frond_solver *frond_factor_solver(const frond_factor *f) { return f ? f->solver : NULL; }

void frond_factor_get_info(const frond_factor *f, frond_factor_info *info)
{
  if (!info) return;
  memset(info, 0, sizeof *info);
  info->rcond = info->fill = info->flops = info->residual = NAN;
  info->ranks = 1;
  if (!f) return;
  info->n = f->n;
  info->rank = f->n;
  info->nnz = f->nnz;
  if (f->solver->info) f->solver->info(f->state, info);
  if (!f->numeric_done) info->rank = 0;
  if (info->nnz > 0 && info->nnz_factor > 0 && isnan(info->fill))
    info->fill = (double)info->nnz_factor / (double)info->nnz;
  info->refactorizations = f->numeric_calls > 1 ? f->numeric_calls - 1 : 0;
  info->seconds_analyze = f->seconds_analyze;
  info->seconds_numeric = f->seconds_numeric;
}

void frond_factor_comm(const frond_factor *f, int *rank, int *size)
{
  if (rank) *rank = 0;
  if (size) *size = 1;
  if (!f || !(f->solver->flags & FROND_SOLVER_DISTRIBUTED)) return;
  frond_solver_comm(f->solver, &f->opts, rank, size, NULL);
}

void frond_factor_destroy(frond_factor **f)
{
  if (!f || !*f) return;
  if ((*f)->solver->destroy) (*f)->solver->destroy((*f)->state);
  free(*f);
  *f = NULL;
}
