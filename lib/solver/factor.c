/* The solver-independent face of a factorization: argument checks, option
 * defaults, and the conditioning warnings, so that every back end reports
 * them the same way. */
#include <float.h>
#include <math.h>
#include <stdlib.h>

#include "core/internal.h"
#include "solver/lapack.h"

#define FROND_TSVD_TOL_DEFAULT 1e-14
#define FROND_WARN_RCOND_DEFAULT 1e-13

struct frond_factor {
  const frond_solver *solver;
  void *state;
  frond_index n;
  frond_index rank;
  double rcond;
  frond_solver_options opts; /* resolved: no unset fields */
};

void frond_solver_options_default(frond_solver_options *opts)
{
  if (!opts) return;
  opts->tsvd_tol = FROND_TSVD_TOL_DEFAULT;
  opts->warn_rcond = FROND_WARN_RCOND_DEFAULT;
}

void frond__solver_options_resolve(const frond_solver_options *in, frond_solver_options *out)
{
  frond_solver_options_default(out);
  if (!in) return;
  /* !(x > 0) also catches NaN, which would otherwise silently disable truncation. */
  if (in->tsvd_tol > 0) out->tsvd_tol = in->tsvd_tol;
  if (in->warn_rcond > 0) out->warn_rcond = in->warn_rcond;
}

frond_status frond__dense_copy(const frond_matrix *A, const char *who, double **copy, int *n,
                               frond_error *err)
{
  *copy = NULL;
  *n = 0;
  if (!A) return frond__fail(err, FROND_ERR_INVALID, "%s: matrix is NULL", who);
  if (A->format != FROND_MATRIX_DENSE)
    return frond__fail(err, FROND_ERR_UNSUPPORTED, "%s: takes a dense matrix only", who);
  if (A->n < 1)
    return frond__fail(err, FROND_ERR_INVALID, "%s: matrix order n = %lld, must be at least 1",
                       who, (long long)A->n);
  if (!A->a) return frond__fail(err, FROND_ERR_INVALID, "%s: matrix entries are NULL", who);
  if (A->lda < A->n)
    return frond__fail(err, FROND_ERR_INVALID, "%s: lda = %lld is less than n = %lld", who,
                       (long long)A->lda, (long long)A->n);
  if (!frond__fits_int(A->n))
    return frond__fail(err, FROND_ERR_RANGE, "%s: n = %lld exceeds LAPACK's int range", who,
                       (long long)A->n);

  frond_index nn = A->n;
  double *c = frond__malloc_array(nn * nn, sizeof *c);
  if (!c)
    return frond__fail(err, FROND_ERR_NOMEM, "%s: cannot allocate a %lld x %lld copy", who,
                       (long long)nn, (long long)nn);
  for (frond_index j = 0; j < nn; j++) {
    const double *src = A->a + j * A->lda;
    double *dst = c + j * nn;
    for (frond_index i = 0; i < nn; i++) {
      if (!isfinite(src[i])) {
        free(c);
        return frond__fail(err, FROND_ERR_INVALID,
                           "%s: matrix entry A(%lld,%lld) = %g is not finite", who,
                           (long long)i + 1, (long long)j + 1, src[i]);
      }
      dst[i] = src[i];
    }
  }
  *copy = c;
  *n = (int)nn;
  return FROND_OK;
}

frond_status frond__dense_rhs(int n, frond_index nrhs, const double *B, frond_index ldb,
                              const char *who, int *nrhs_out, int *ldb_out, frond_error *err)
{
  *nrhs_out = 0;
  *ldb_out = 1;
  if (nrhs < 0)
    return frond__fail(err, FROND_ERR_INVALID, "%s: nrhs = %lld is negative", who,
                       (long long)nrhs);
  if (nrhs == 0) return FROND_OK;
  if (!B) return frond__fail(err, FROND_ERR_INVALID, "%s: right-hand sides are NULL", who);
  if (ldb < n)
    return frond__fail(err, FROND_ERR_INVALID, "%s: ldb = %lld is less than n = %d", who,
                       (long long)ldb, n);
  if (!frond__fits_int(nrhs) || !frond__fits_int(ldb))
    return frond__fail(err, FROND_ERR_RANGE, "%s: nrhs = %lld or ldb = %lld exceeds LAPACK's int",
                       who, (long long)nrhs, (long long)ldb);
  *nrhs_out = (int)nrhs;
  *ldb_out = (int)ldb;
  return FROND_OK;
}

/* Structural checks of a CSC matrix, so that sparse back ends can trust the
 * index arrays; numerical checks are theirs. */
static frond_status check_csc(const frond_matrix *A, const char *who, frond_error *err)
{
  if (!A->colptr || !A->rowind || !A->values)
    return frond__fail(err, FROND_ERR_INVALID, "%s: CSC arrays colptr/rowind/values are NULL",
                       who);
  if (A->colptr[0] != 0)
    return frond__fail(err, FROND_ERR_INVALID, "%s: CSC colptr[0] = %lld, must be 0", who,
                       (long long)A->colptr[0]);
  for (frond_index j = 0; j < A->n; j++) {
    if (A->colptr[j + 1] < A->colptr[j])
      return frond__fail(err, FROND_ERR_INVALID, "%s: CSC colptr decreases at column %lld", who,
                         (long long)j);
    for (frond_index p = A->colptr[j]; p < A->colptr[j + 1]; p++)
      if (A->rowind[p] < 0 || A->rowind[p] >= A->n)
        return frond__fail(err, FROND_ERR_INVALID,
                           "%s: CSC row index %lld out of range in column %lld", who,
                           (long long)A->rowind[p], (long long)j);
  }
  return FROND_OK;
}

static frond_status check_matrix(const frond_solver *s, const frond_matrix *A, frond_error *err)
{
  const char *who = s->name ? s->name : "solver";
  if (!A) return frond__fail(err, FROND_ERR_INVALID, "%s: matrix is NULL", who);
  if (A->n < 1)
    return frond__fail(err, FROND_ERR_INVALID, "%s: matrix order n = %lld, must be at least 1",
                       who, (long long)A->n);
  switch (A->format) {
  case FROND_MATRIX_DENSE:
    if (!(s->flags & FROND_SOLVER_DENSE))
      return frond__fail(err, FROND_ERR_UNSUPPORTED,
                         "%s: takes compressed sparse columns, not a dense matrix", who);
    if (!A->a) return frond__fail(err, FROND_ERR_INVALID, "%s: matrix entries are NULL", who);
    if (A->lda < A->n)
      return frond__fail(err, FROND_ERR_INVALID, "%s: lda = %lld is less than n = %lld", who,
                         (long long)A->lda, (long long)A->n);
    if (!frond__fits_int(A->n))
      return frond__fail(err, FROND_ERR_RANGE, "%s: n = %lld exceeds LAPACK's int range", who,
                         (long long)A->n);
    break;
  case FROND_MATRIX_CSC:
    if (!(s->flags & FROND_SOLVER_SPARSE))
      return frond__fail(err, FROND_ERR_UNSUPPORTED,
                         "%s: takes a dense matrix, not compressed sparse columns", who);
    {
      frond_status st = check_csc(A, who, err);
      if (st < 0) return st;
    }
    break;
  default:
    return frond__fail(err, FROND_ERR_INVALID, "%s: unknown matrix format %d", who,
                       (int)A->format);
  }
  if ((s->flags & FROND_SOLVER_NEEDS_SPD) && !A->symmetric)
    return frond__fail(err, FROND_ERR_UNSUPPORTED,
                       "%s: needs a symmetric positive definite matrix; this one is not flagged "
                       "symmetric",
                       who);
  return FROND_OK;
}

frond_status frond_factor_create(frond_factor **out, const frond_solver *s, const frond_matrix *A,
                                 const frond_solver_options *opts, frond_error *err)
{
  frond_error_clear(err);
  if (!out) return frond__fail(err, FROND_ERR_INVALID, "frond_factor_create: out is NULL");
  *out = NULL;
  if (!s) return frond__fail(err, FROND_ERR_INVALID, "frond_factor_create: solver is NULL");
  if (!s->factor || !s->solve)
    return frond__fail(err, FROND_ERR_INVALID, "%s: solver table has no factor or solve",
                       s->name ? s->name : "solver");
  frond_status st = check_matrix(s, A, err);
  if (st < 0) return st;

  frond_factor *f = calloc(1, sizeof *f);
  if (!f) return frond__fail(err, FROND_ERR_NOMEM, "%s: cannot allocate a factor", s->name);
  f->solver = s;
  f->n = A->n;
  frond__solver_options_resolve(opts, &f->opts);

  st = s->factor(&f->state, A, &f->opts, err);
  if (st < 0) {
    /* A back end that failed owns nothing, but be safe if it left state behind. */
    if (f->state && s->destroy) s->destroy(f->state);
    free(f);
    return st;
  }
  f->rank = s->rank ? s->rank(f->state) : f->n;
  f->rcond = s->rcond ? s->rcond(f->state) : NAN;

  /* As LAPACK's expert drivers do, a matrix whose reciprocal condition is
   * below the machine epsilon is singular to working precision: a solver
   * that cannot truncate would return digits that mean nothing. */
  if (!(s->flags & FROND_SOLVER_RANK_REVEALING) && f->rcond < DBL_EPSILON) {
    frond__fail(err, FROND_ERR_SINGULAR,
                "%s: singular to working precision (rcond = %.3g): use the tsvd solver",
                s->name, f->rcond);
    if (s->destroy) s->destroy(f->state);
    free(f);
    return FROND_ERR_SINGULAR;
  }
  /* NaN rcond (a back end without an estimate) must not warn: test with <. */
  int deficient = f->rank < f->n;
  int ill = f->rcond < f->opts.warn_rcond;
  if (deficient && ill) {
    st = frond__worse(st, frond__fail(err, FROND_WARN_RANK_DEFICIENT,
                                      "%s: rank-deficient: kept %lld of %lld (tol %.3g); "
                                      "ill-conditioned, rcond = %.3g",
                                      s->name, (long long)f->rank, (long long)f->n,
                                      f->opts.tsvd_tol, f->rcond));
  } else if (deficient) {
    st = frond__worse(st, frond__fail(err, FROND_WARN_RANK_DEFICIENT,
                                      "%s: rank-deficient: kept %lld of %lld (tol %.3g)", s->name,
                                      (long long)f->rank, (long long)f->n, f->opts.tsvd_tol));
  } else if (ill) {
    st = frond__worse(st, frond__fail(err, FROND_WARN_ILL_CONDITIONED,
                                      "%s: ill-conditioned, rcond = %.3g", s->name, f->rcond));
  }
  *out = f;
  return st;
}

frond_status frond_factor_solve(frond_factor *f, frond_index nrhs, double *B, frond_index ldb,
                                frond_error *err)
{
  frond_error_clear(err);
  if (!f) return frond__fail(err, FROND_ERR_INVALID, "frond_factor_solve: factor is NULL");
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
  if (!d)
    return frond__fail(err, FROND_ERR_INVALID, "%s: output array d is NULL", f->solver->name);
  if (!f->solver->inverse_diag)
    return frond__fail(err, FROND_ERR_UNSUPPORTED, "%s: cannot give the diagonal of the inverse",
                       f->solver->name);
  return f->solver->inverse_diag(f->state, d, err);
}

frond_index frond_factor_n(const frond_factor *f) { return f ? f->n : 0; }

frond_index frond_factor_rank(const frond_factor *f) { return f ? f->rank : 0; }

double frond_factor_rcond(const frond_factor *f) { return f ? f->rcond : NAN; }

const frond_solver *frond_factor_solver(const frond_factor *f) { return f ? f->solver : NULL; }

void frond_factor_destroy(frond_factor **f)
{
  if (!f || !*f) return;
  if ((*f)->solver->destroy) (*f)->solver->destroy((*f)->state);
  free(*f);
  *f = NULL;
}
