/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The default dense solver: the null-space Cholesky where it is safe, the
 * truncated decomposition where it is needed.
 *
 * tsvd (the seed's solver) is rank-revealing, and costs an eigen-
 * decomposition: at n = 3,000 about ten times ldlt's null-space Cholesky
 * (saddle.h).  Yet on a system whose reciprocal condition is far above
 * tsvd's truncation threshold tsvd truncates nothing, and its solution is
 * the exact one, which the Cholesky gives too, to rounding.  So this back
 * end factors by ldlt first when the matrix says it is a definite saddle
 * system (frond_matrix.definite_sign, set by the RBF fits), estimates the
 * full matrix's reciprocal condition (ldlt's Hager-Higham estimate, within
 * a small factor of the true one), and keeps that factorization when the
 * estimate is at least AUTO_MARGIN times tsvd.tol: there tsvd would have
 * truncated nothing.  Anything else (an indefinite or unmarked matrix, a
 * failed Cholesky, a condition near the threshold) goes to tsvd, on the
 * original values.  Results are then tsvd's, to rounding, at ldlt's cost
 * wherever the system is well conditioned. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "solver_impl.h"

/* How far above tsvd's threshold the estimate must be (the 1-norm
 * estimate may be off by a factor of order n^(1/2) from the 2-norm
 * condition that tsvd's threshold is about, and is itself an estimate). */
#define AUTO_MARGIN 1e3

typedef struct auto_state {
  frond_solver_options opts;
  const frond_solver *used; /* ldlt or tsvd, after numeric */
  void *inner;
} auto_state;

static void inner_free(auto_state *s)
{
  if (s->inner) s->used->destroy(s->inner);
  s->inner = NULL;
  s->used = NULL;
}

static void auto_destroy(void *state)
{
  auto_state *s = state;
  if (!s) return;
  inner_free(s);
  free(s);
}

static frond_status auto_analyze(void **state, const frond_matrix *A,
                                 const frond_solver_options *opts, frond_error *err)
{
  (void)A;
  auto_state *s = calloc(1, sizeof *s);
  if (!s) return frond__fail(err, FROND_ERR_NOMEM, "auto: cannot allocate state");
  frond__solver_options_resolve(opts, &s->opts);
  *state = s;
  return FROND_OK;
}

/* Analyse and factor A with back end b into s. */
static frond_status factor_with(auto_state *s, const frond_solver *b, const frond_matrix *A,
                                frond_error *err)
{
  void *inner = NULL;
  frond_status st = b->analyze(&inner, A, &s->opts, err);
  if (st < 0) {
    free(A->owned); /* numeric was to take it */
    return st;
  }
  st = b->numeric(inner, A, err);
  if (st < 0) {
    if (inner) b->destroy(inner);
    return st;
  }
  s->used = b;
  s->inner = inner;
  return st;
}

static frond_status auto_numeric(void *state, const frond_matrix *A, frond_error *err)
{
  auto_state *s = state;
  inner_free(s);
  const int saddle = A->symmetric && A->definite_sign != 0 &&
                     (A->format == FROND_MATRIX_DENSE || A->format == FROND_MATRIX_ROWS);
  if (saddle) {
    /* ldlt reads a copy, so that the values stay for tsvd */
    frond_matrix plain = *A;
    plain.owned = NULL;
    frond_error quiet;
    frond_error_clear(&quiet);
    if (factor_with(s, frond_solver_ldlt, &plain, &quiet) >= 0) {
      frond_factor_info info;
      memset(&info, 0, sizeof info);
      s->used->info(s->inner, &info);
      if (info.rcond >= AUTO_MARGIN * s->opts.tsvd_tol) {
        free(A->owned); /* given to this back end, and not needed */
        return FROND_OK;
      }
      inner_free(s);
    }
  }
  return factor_with(s, frond_solver_tsvd, A, err); /* tsvd takes an owned buffer */
}

static frond_status auto_solve(void *state, frond_index nrhs, double *B, frond_index ldb,
                               frond_error *err)
{
  auto_state *s = state;
  if (!s || !s->inner) return frond__fail(err, FROND_ERR_STATE, "auto: solve before a factorization");
  return s->used->solve(s->inner, nrhs, B, ldb, err);
}

static frond_status auto_inverse_diag(void *state, double *d, frond_error *err)
{
  auto_state *s = state;
  if (!s || !s->inner)
    return frond__fail(err, FROND_ERR_STATE, "auto: inverse_diag before a factorization");
  return s->used->inverse_diag(s->inner, d, err);
}

static void auto_info(const void *state, frond_factor_info *info)
{
  const auto_state *s = state;
  if (!s->inner) return;
  s->used->info(s->inner, info);
  char inner[sizeof info->method];
  memcpy(inner, info->method, sizeof inner);
  /* the inner method names its LAPACK routines, which tell ldlt from tsvd */
  snprintf(info->method, sizeof info->method, "auto: %.*s", (int)sizeof inner - 7, inner);
}

static const frond_solver auto_solver = {
  .name = "auto",
  .description = "ldlt's null-space Cholesky where tsvd would truncate nothing, else tsvd",
  .flags = FROND_SOLVER_DENSE | FROND_SOLVER_ROWS | FROND_SOLVER_RANK_REVEALING |
           FROND_SOLVER_TAKES_BUFFER,
  .analyze = auto_analyze,
  .numeric = auto_numeric,
  .solve = auto_solve,
  .inverse_diag = auto_inverse_diag,
  .info = auto_info,
  .destroy = auto_destroy,
};

const frond_solver *const frond_solver_auto = &auto_solver;
