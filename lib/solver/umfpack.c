/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Sparse LU by SuiteSparse UMFPACK (64-bit "dl" interface): for sparse
 * systems that are unsymmetric or indefinite, such as compactly supported
 * kernels with polynomials and PDE collocation matrices.  The symbolic
 * analysis (ordering and supernodal column elimination tree) is made once;
 * numeric factorizations of any matrix with that pattern reuse it.  The
 * factorization keeps its own copy of the matrix so that solves can use
 * UMFPACK's iterative refinement.  Licence: UMFPACK is GPL (configure says
 * so in its summary). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <suitesparse/umfpack.h>

#include "../core/internal.h"
#include "solver_impl.h"

typedef struct umf_state {
  frond_index n;
  SuiteSparse_long *ap, *ai; /* the pattern (both triangles) */
  double *ax;                /* the values of the last numeric factorization */
  void *symbolic, *numeric;
  double control[UMFPACK_CONTROL], info[UMFPACK_INFO];
  double rcond;
  double *x; /* one solution vector of scratch: solves are not concurrent */
} umf_state;

static void umf_destroy(void *state)
{
  umf_state *s = state;
  if (!s) return;
  if (s->numeric) umfpack_dl_free_numeric(&s->numeric);
  if (s->symbolic) umfpack_dl_free_symbolic(&s->symbolic);
  free(s->ap);
  free(s->ai);
  free(s->ax);
  free(s->x);
  free(s);
}

static frond_status umf_fail(SuiteSparse_long status, const char *what, frond_error *err)
{
  if (status == UMFPACK_ERROR_out_of_memory)
    return frond__fail(err, FROND_ERR_NOMEM, "umfpack: out of memory in %s", what);
  return frond__fail(err, FROND_ERR_INVALID, "umfpack: %s failed (status %ld)", what,
                     (long)status);
}

static frond_status umf_analyze(void **state, const frond_matrix *A,
                                const frond_solver_options *opts, frond_error *err)
{
  if (A->format != FROND_MATRIX_CSC || A->triangle != FROND_TRIANGLE_BOTH)
    return frond__fail(err, FROND_ERR_UNSUPPORTED,
                       "umfpack: takes compressed sparse columns with both triangles");
  umf_state *s = calloc(1, sizeof *s);
  if (!s) return frond__fail(err, FROND_ERR_NOMEM, "umfpack: out of memory");
  frond_index n = A->n, nnz = A->colptr[n];
  s->n = n;
  s->ap = frond__malloc_array(n + 1, sizeof(SuiteSparse_long));
  s->ai = frond__malloc_array(nnz, sizeof(SuiteSparse_long));
  s->ax = frond__malloc_array(nnz, sizeof(double));
  s->x = frond__malloc_array(n, sizeof(double));
  if (!s->ap || !s->ai || !s->ax || !s->x) {
    umf_destroy(s);
    return frond__fail(err, FROND_ERR_NOMEM, "umfpack: out of memory for %lld entries",
                       (long long)nnz);
  }
  for (frond_index j = 0; j <= n; j++) s->ap[j] = (SuiteSparse_long)A->colptr[j];
  for (frond_index p = 0; p < nnz; p++) s->ai[p] = (SuiteSparse_long)A->rowind[p];
  umfpack_dl_defaults(s->control);
  s->control[UMFPACK_PRL] = 0; /* the library never prints */
  /* A matrix whose values are not symmetric (RBF-FD's) gets the unsymmetric strategy and a
   * stricter partial-pivoting threshold than UMFPACK's 0.1: with 0.1, element growth left an
   * O(1) error and a backward error of 0.016 on the RBF-FD matrix of 256,000 square nodes
   * (p = 4), which iterative refinement could not repair; 0.5 gave a backward error of 1e-16
   * in the same time. */
  if (A->symmetric) {
    s->control[UMFPACK_STRATEGY] = UMFPACK_STRATEGY_SYMMETRIC;
  } else {
    s->control[UMFPACK_STRATEGY] = UMFPACK_STRATEGY_UNSYMMETRIC;
    s->control[UMFPACK_PIVOT_TOLERANCE] = 0.5;
  }
  static const struct {
    const char *name;
    int code;
  } orderings[] = {{"amd", UMFPACK_ORDERING_AMD}, /* AMD, or COLAMD for the unsymmetric strategy */
                   {"metis", UMFPACK_ORDERING_METIS},
                   {"natural", UMFPACK_ORDERING_NONE}};
  int geometric = !strcmp(opts->ordering, "geometric") ||
                  (!opts->ordering[0] && A->xy && A->npositioned > 0 && A->coupling_radius > 0);
  SuiteSparse_long *qinit = NULL;
  if (geometric) {
    if (!A->xy || A->npositioned < 1 || !(A->coupling_radius > 0)) {
      umf_destroy(s);
      return frond__fail(err, FROND_ERR_INVALID,
                         "umfpack: ordering geometric needs the unknowns' positions");
    }
    qinit = frond__malloc_array(n, sizeof *qinit);
    frond_status st = qinit ? frond__geometric_nd(A->npositioned, A->xy, A->coupling_radius,
                                                  (frond_index *)qinit, NULL, err)
                            : frond__fail(err, FROND_ERR_NOMEM, "umfpack: out of memory");
    if (st < 0) {
      free(qinit);
      umf_destroy(s);
      return st;
    }
    for (frond_index i = A->npositioned; i < n; i++) qinit[i] = (SuiteSparse_long)i;
    s->control[UMFPACK_ORDERING] = UMFPACK_ORDERING_GIVEN;
  } else if (opts->ordering[0]) {
    int found = 0;
    for (size_t i = 0; i < sizeof orderings / sizeof orderings[0]; i++)
      if (!strcmp(opts->ordering, orderings[i].name)) {
        s->control[UMFPACK_ORDERING] = orderings[i].code;
        found = 1;
      }
    if (!found) {
      umf_destroy(s);
      return frond__fail(err, FROND_ERR_INVALID,
                         "umfpack: ordering must be auto, geometric, amd, metis or natural, got '%s'",
                         opts->ordering);
    }
  }
  SuiteSparse_long st =
      qinit ? umfpack_dl_qsymbolic(n, n, s->ap, s->ai, NULL, qinit, &s->symbolic, s->control,
                                   s->info)
            : umfpack_dl_symbolic(n, n, s->ap, s->ai, NULL, &s->symbolic, s->control, s->info);
  free(qinit);
  if (st != UMFPACK_OK) {
    umf_destroy(s);
    return umf_fail(st, "the symbolic analysis", err);
  }
  *state = s;
  return FROND_OK;
}

static frond_status solve_sys(umf_state *s, int sys, double *b, frond_error *err)
{
  SuiteSparse_long st = umfpack_dl_solve(sys, s->ap, s->ai, s->ax, s->x, b, s->numeric,
                                         s->control, s->info);
  if (st < 0) return umf_fail(st, "the solve", err);
  memcpy(b, s->x, sizeof(double) * (size_t)s->n);
  return FROND_OK;
}

static frond_status solve_one(void *ctx, double *x, int transpose, frond_error *err)
{
  return solve_sys(ctx, transpose ? UMFPACK_At : UMFPACK_A, x, err);
}

static frond_status umf_numeric(void *state, const frond_matrix *A, frond_error *err)
{
  umf_state *s = state;
  memcpy(s->ax, A->values, sizeof(double) * (size_t)A->colptr[A->n]);
  if (s->numeric) umfpack_dl_free_numeric(&s->numeric);
  SuiteSparse_long st =
      umfpack_dl_numeric(s->ap, s->ai, s->ax, s->symbolic, &s->numeric, s->control, s->info);
  if (st == UMFPACK_WARNING_singular_matrix)
    return frond__fail(err, FROND_ERR_SINGULAR,
                       "umfpack: the matrix is singular (a zero pivot in U)");
  if (st != UMFPACK_OK) return umf_fail(st, "the numeric factorization", err);
  double *work = frond__malloc_array(A->n, sizeof(double));
  if (!work) return frond__fail(err, FROND_ERR_NOMEM, "umfpack: out of memory");
  double anorm = frond__csc_norm1(A, work);
  free(work);
  return frond__rcond_estimate(s->n, anorm, solve_one, s, &s->rcond, err);
}

static frond_status umf_solve(void *state, frond_index nrhs, double *B, frond_index ldb,
                              frond_error *err)
{
  umf_state *s = state;
  for (frond_index j = 0; j < nrhs; j++) {
    frond_status st = solve_sys(s, UMFPACK_A, B + j * ldb, err);
    if (st < 0) return st;
  }
  return FROND_OK;
}

static void umf_info(const void *state, frond_factor_info *info)
{
  const umf_state *s = state;
  info->rank = s->n;
  info->rcond = s->rcond;
  info->nnz_factor = (frond_index)(s->info[UMFPACK_LNZ] + s->info[UMFPACK_UNZ]);
  info->flops = s->info[UMFPACK_FLOPS];
  int ord = (int)s->info[UMFPACK_ORDERING_USED];
  const char *oname = ord == UMFPACK_ORDERING_AMD     ? "amd/colamd"
                      : ord == UMFPACK_ORDERING_METIS ? "metis"
                      : ord == UMFPACK_ORDERING_NONE  ? "natural"
                      : ord == UMFPACK_ORDERING_GIVEN ? "geometric"
                                                      : "cholmod";
  snprintf(info->method, sizeof info->method, "UMFPACK, %s strategy, ordering %s",
           s->info[UMFPACK_STRATEGY_USED] == UMFPACK_STRATEGY_SYMMETRIC ? "symmetric"
                                                                        : "unsymmetric",
           oname);
}

static const frond_solver umfpack_solver = {
  .name = "umfpack",
  .description = "sparse LU (UMFPACK), unsymmetric or indefinite sparse systems",
  .flags = FROND_SOLVER_SPARSE | FROND_SOLVER_REFACTOR,
  .analyze = umf_analyze,
  .numeric = umf_numeric,
  .solve = umf_solve,
  .info = umf_info,
  .destroy = umf_destroy,
};

const frond_solver *const frond__solver_umfpack = &umfpack_solver;
