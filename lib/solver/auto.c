/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The default dense solver: the null-space Cholesky where it is safe, the
 * truncated decomposition where it is needed.
 *
 * tsvd (the seed's solver) is rank-revealing, and costs an eigen-
 * decomposition: at n = 3,000 about ten times ldlt's null-space Cholesky
 * (saddle.h).  Yet where tsvd truncates nothing its solution is the exact
 * one, which the Cholesky gives too, to rounding.  So this back end
 * factors by ldlt first when the matrix says it is a definite saddle
 * system (frond_matrix.definite_sign, set by the RBF fits) and is dense,
 * then measures what tsvd would compare: the smallest |eigenvalue| of the
 * matrix (inverse iteration with ldlt's solves) against tsvd.tol times the
 * largest (power iteration).  It keeps the Cholesky when the ratio is at
 * least AUTO_MARGIN times tsvd.tol: there tsvd would have truncated
 * nothing.  Anything else (an indefinite or unmarked matrix, a failed
 * Cholesky, a ratio near the threshold) goes to tsvd, on the original
 * values.  Results are then tsvd's, to rounding, at ldlt's cost (and a few
 * dozen solves)
 * wherever the system is well conditioned. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "dense.h"

/* How far above tsvd's threshold the measured ratio must be: inverse
 * iteration approaches the smallest |eigenvalue| from above, and stops
 * within INV_TOL of it (or after INV_ITS solves). */
#define AUTO_MARGIN 4.0
#define INV_TOL 1e-2
#define INV_ITS 40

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

/* min |lambda| / max |lambda| of the dense symmetric A factored in s, or
 * 0 when it cannot be told (out of memory, a failed solve). */
static double eigen_ratio(const auto_state *s, const frond_matrix *A)
{
  const int n = (int)A->n, one = 1;
  const double big = frond__norm2_sym(n, A->a, (int)A->lda);
  double *x = frond__malloc_array(n, sizeof *x), mu = 0;
  frond_error quiet;
  if (!x || !(big > 0)) {
    free(x);
    return 0;
  }
  unsigned long long r = 0x9e3779b97f4a7c15ull;
  for (int i = 0; i < n; i++) { /* no structure to be orthogonal to */
    r = r * 6364136223846793005ull + 1442695040888963407ull;
    x[i] = (double)(r >> 11) / 9007199254740992.0 - 0.5;
  }
  for (int it = 0; it < INV_ITS; it++) {
    double nx = dnrm2_(&n, x, &one);
    if (!(nx > 0)) break;
    for (int i = 0; i < n; i++) x[i] /= nx;
    if (s->used->solve(s->inner, 1, x, n, &quiet) < 0) {
      mu = 0;
      break;
    }
    double ny = dnrm2_(&n, x, &one); /* ||A^-1 x|| -> 1 / min |lambda| */
    int done = it > 0 && fabs(ny - mu) <= INV_TOL * ny;
    mu = ny;
    if (done) break;
  }
  free(x);
  return mu > 0 && isfinite(mu) ? 1.0 / (mu * big) : 0.0;
}

static frond_status auto_numeric(void *state, const frond_matrix *A, frond_error *err)
{
  auto_state *s = state;
  inner_free(s);
  const int saddle = A->symmetric && A->definite_sign != 0 && A->format == FROND_MATRIX_DENSE;
  if (saddle) {
    /* ldlt reads a copy, so that the values stay for tsvd */
    frond_matrix plain = *A;
    plain.owned = NULL;
    frond_error quiet;
    frond_error_clear(&quiet);
    if (factor_with(s, frond_solver_ldlt, &plain, &quiet) >= 0) {
      if (eigen_ratio(s, A) >= AUTO_MARGIN * s->opts.tsvd_tol) {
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
  .flags = FROND_SOLVER_DENSE | FROND_SOLVER_RANK_REVEALING | FROND_SOLVER_TAKES_BUFFER,
  .analyze = auto_analyze,
  .numeric = auto_numeric,
  .solve = auto_solve,
  .inverse_diag = auto_inverse_diag,
  .info = auto_info,
  .destroy = auto_destroy,
};

const frond_solver *const frond_solver_auto = &auto_solver;
