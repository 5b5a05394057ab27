/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Sparse Cholesky by SuiteSparse CHOLMOD (64-bit "_l_" interface, since
 * frond_index is 64-bit): a fill-reducing ordering and the symbolic
 * factorization once (cholmod_l_analyze), then supernodal numeric
 * factorizations of any matrix with that pattern (cholmod_l_factorize), for
 * the SPD systems of compactly supported kernels without polynomials.  It
 * reads the lower triangle only.  CHOLMOD's own state (its common object)
 * belongs to the factorization, so that factorizations in different
 * threads never share it.  Licence: CHOLMOD's Supernodal module is GPL
 * (configure says so in its summary). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <suitesparse/cholmod.h>

#include "../core/internal.h"
#include "solver_impl.h"

typedef struct cholmod_state {
  cholmod_common c;
  int started;
  frond_index n;
  cholmod_factor *L;
  double anorm, rcond;
  char ordering[16];
} cholmod_state;

static void chol_destroy(void *state)
{
  cholmod_state *s = state;
  if (!s) return;
  if (s->started) {
    if (s->L) cholmod_l_free_factor(&s->L, &s->c);
    cholmod_l_finish(&s->c);
  }
  free(s);
}

/* A cholmod_sparse header over the caller's arrays: no copy. */
static cholmod_sparse view(const frond_matrix *A)
{
  cholmod_sparse S;
  memset(&S, 0, sizeof S);
  S.nrow = S.ncol = (size_t)A->n;
  S.nzmax = (size_t)A->colptr[A->n];
  S.p = (void *)A->colptr;
  S.i = (void *)A->rowind;
  S.x = (void *)A->values;
  S.stype = A->triangle == FROND_TRIANGLE_UPPER ? 1 : -1; /* BOTH: CHOLMOD reads the lower one */
  S.itype = CHOLMOD_LONG;
  S.xtype = CHOLMOD_REAL;
  S.dtype = CHOLMOD_DOUBLE;
  S.sorted = 1;
  S.packed = 1;
  return S;
}

static const char *ordering_name(int o)
{
  switch (o) {
  case CHOLMOD_NATURAL: return "natural";
  case CHOLMOD_AMD: return "amd";
  case CHOLMOD_METIS: return "metis";
  case CHOLMOD_NESDIS: return "nesdis";
  case CHOLMOD_COLAMD: return "colamd";
  case CHOLMOD_POSTORDERED: return "postordered";
  default: return "given";
  }
}

static frond_status chol_fail(cholmod_state *s, const char *what, frond_error *err)
{
  if (s->c.status == CHOLMOD_OUT_OF_MEMORY)
    return frond__fail(err, FROND_ERR_NOMEM, "cholmod: out of memory in %s (n = %lld)", what,
                       (long long)s->n);
  return frond__fail(err, FROND_ERR_INVALID, "cholmod: %s failed (status %d)", what, s->c.status);
}

static frond_status chol_analyze(void **state, const frond_matrix *A,
                                 const frond_solver_options *opts, frond_error *err)
{
  if (A->format != FROND_MATRIX_CSC)
    return frond__fail(err, FROND_ERR_UNSUPPORTED, "cholmod: takes compressed sparse columns");
  cholmod_state *s = calloc(1, sizeof *s);
  if (!s) return frond__fail(err, FROND_ERR_NOMEM, "cholmod: out of memory");
  s->n = A->n;
  cholmod_l_start(&s->c);
  s->started = 1;
  s->c.print = 0; /* the library never prints: errors come back as codes */
  s->c.error_handler = NULL;
  s->c.quick_return_if_not_posdef = 1;
  s->c.supernodal = opts->supernodal > 0   ? CHOLMOD_SUPERNODAL
                    : opts->supernodal < 0 ? CHOLMOD_SIMPLICIAL
                                           : CHOLMOD_AUTO;
  static const struct {
    const char *name;
    int code;
  } orderings[] = {{"amd", CHOLMOD_AMD},       {"metis", CHOLMOD_METIS},
                   {"nesdis", CHOLMOD_NESDIS}, {"colamd", CHOLMOD_COLAMD},
                   {"natural", CHOLMOD_NATURAL}};
  /* geometric nested dissection when the matrix says where its unknowns are */
  int geometric = !strcmp(opts->ordering, "geometric") ||
                  (!opts->ordering[0] && A->xy && A->npositioned > 0 && A->coupling_radius > 0);
  SuiteSparse_long *perm = NULL;
  if (geometric) {
    if (!A->xy || A->npositioned < 1 || !(A->coupling_radius > 0)) {
      chol_destroy(s);
      return frond__fail(err, FROND_ERR_INVALID,
                         "cholmod: ordering geometric needs the unknowns' positions");
    }
    perm = frond__malloc_array(A->n, sizeof *perm);
    SuiteSparse_long *block = frond__malloc_array(A->n, sizeof *block);
    frond_status st = perm && block ? frond__geometric_nd(A->npositioned, A->xy, A->coupling_radius,
                                                          (frond_index *)perm, (frond_index *)block, err)
                                    : frond__fail(err, FROND_ERR_NOMEM, "cholmod: out of memory");
    SuiteSparse_long nb = 0;
    for (frond_index i = 0; st >= 0 && i < A->npositioned; i++) nb = block[i] + 1 > nb ? block[i] + 1 : nb;
    for (frond_index i = A->npositioned; st >= 0 && i < A->n; i++) {
      perm[i] = (SuiteSparse_long)i;
      block[i] = nb;
    }
    free(block);
    if (st < 0) {
      free(perm);
      chol_destroy(s);
      return st;
    }
    s->c.nmethods = 1;
    s->c.method[0].ordering = CHOLMOD_GIVEN;
    s->c.postorder = 1;
  } else if (opts->ordering[0]) {
    int found = 0;
    for (size_t i = 0; i < sizeof orderings / sizeof orderings[0]; i++)
      if (!strcmp(opts->ordering, orderings[i].name)) {
        s->c.nmethods = 1;
        s->c.method[0].ordering = orderings[i].code;
        s->c.postorder = 1;
        found = 1;
      }
    if (!found) {
      chol_destroy(s);
      return frond__fail(err, FROND_ERR_INVALID, "cholmod: unknown ordering '%s'", opts->ordering);
    }
  }
  cholmod_sparse S = view(A);
  s->L = perm ? cholmod_l_analyze_p(&S, perm, NULL, 0, &s->c) : cholmod_l_analyze(&S, &s->c);
  free(perm);
  if (!s->L) {
    frond_status st = chol_fail(s, "the analysis", err);
    chol_destroy(s);
    return st;
  }
  snprintf(s->ordering, sizeof s->ordering, "%s",
           geometric ? "geometric" : ordering_name(s->c.method[s->c.selected].ordering));
  *state = s;
  return FROND_OK;
}

/* For the condition estimate: x = A^-1 x (A symmetric, so no transpose). */
static frond_status solve_one(void *ctx, double *x, int transpose, frond_error *err)
{
  cholmod_state *s = ctx;
  (void)transpose;
  cholmod_dense B;
  memset(&B, 0, sizeof B);
  B.nrow = (size_t)s->n;
  B.ncol = 1;
  B.nzmax = (size_t)s->n;
  B.d = (size_t)s->n;
  B.x = x;
  B.xtype = CHOLMOD_REAL;
  B.dtype = CHOLMOD_DOUBLE;
  cholmod_dense *X = cholmod_l_solve(CHOLMOD_A, s->L, &B, &s->c);
  if (!X) return chol_fail(s, "the solve", err);
  memcpy(x, X->x, sizeof(double) * (size_t)s->n);
  cholmod_l_free_dense(&X, &s->c);
  return FROND_OK;
}

static frond_status chol_numeric(void *state, const frond_matrix *A, frond_error *err)
{
  cholmod_state *s = state;
  cholmod_sparse S = view(A);
  int ok = cholmod_l_factorize(&S, s->L, &s->c);
  if (!ok) return chol_fail(s, "the factorization", err);
  frond_index minor = s->c.status == CHOLMOD_NOT_POSDEF ? (frond_index)s->L->minor : s->n;
  if (!s->L->is_super && !s->L->is_ll) {
    /* a simplicial LDL^T of an indefinite matrix succeeds with D < 0:
     * positive definiteness is D > 0 throughout */
    const SuiteSparse_long *lp = s->L->p;
    const double *lx = s->L->x;
    for (frond_index j = 0; j < minor; j++)
      if (!(lx[lp[j]] > 0)) minor = j;
  }
  if (minor < s->n)
    return frond__fail(err, FROND_ERR_NOT_POSDEF,
                       "cholmod: the matrix is not positive definite (pivot %lld of %lld): use "
                       "umfpack for indefinite or polynomial-augmented systems",
                       (long long)minor + 1, (long long)s->n);
  double *work = frond__malloc_array(A->n, sizeof(double));
  if (!work) return frond__fail(err, FROND_ERR_NOMEM, "cholmod: out of memory");
  s->anorm = frond__csc_norm1(A, work);
  free(work);
  return frond__rcond_estimate(s->n, s->anorm, solve_one, s, &s->rcond, err);
}

static frond_status chol_solve(void *state, frond_index nrhs, double *B, frond_index ldb,
                               frond_error *err)
{
  cholmod_state *s = state;
  cholmod_dense D;
  memset(&D, 0, sizeof D);
  D.nrow = (size_t)s->n;
  D.ncol = (size_t)nrhs;
  D.d = (size_t)ldb;
  D.nzmax = (size_t)ldb * (size_t)nrhs;
  D.x = B;
  D.xtype = CHOLMOD_REAL;
  D.dtype = CHOLMOD_DOUBLE;
  cholmod_dense *X = cholmod_l_solve(CHOLMOD_A, s->L, &D, &s->c);
  if (!X) return chol_fail(s, "the solve", err);
  const double *x = X->x;
  for (frond_index j = 0; j < nrhs; j++)
    memcpy(B + j * ldb, x + j * (frond_index)X->d, sizeof(double) * (size_t)s->n);
  cholmod_l_free_dense(&X, &s->c);
  return FROND_OK;
}

static void chol_info(const void *state, frond_factor_info *info)
{
  const cholmod_state *s = state;
  info->rank = s->n;
  info->rcond = s->rcond;
  info->nnz_factor = (frond_index)s->c.lnz;
  info->flops = s->c.fl;
  snprintf(info->method, sizeof info->method, "CHOLMOD %s, ordering %s",
           s->L && s->L->is_super ? "supernodal" : "simplicial", s->ordering);
}

static const frond_solver cholmod_solver = {
  .name = "cholmod",
  .description = "sparse supernodal Cholesky (CHOLMOD), SPD compact-kernel systems",
  .flags = FROND_SOLVER_SPARSE | FROND_SOLVER_NEEDS_SYMMETRIC | FROND_SOLVER_NEEDS_SPD |
           FROND_SOLVER_REFACTOR | FROND_SOLVER_LOWER_ONLY,
  .analyze = chol_analyze,
  .numeric = chol_numeric,
  .solve = chol_solve,
  .info = chol_info,
  .destroy = chol_destroy,
};

const frond_solver *const frond__solver_cholmod = &cholmod_solver;
