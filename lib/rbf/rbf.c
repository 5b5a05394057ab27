/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The global RBF interpolant: configuration, fit (dense, sparse or
 * generated rows, by what the solver takes), refits and leave-one-out
 * errors. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "../core/threads.h"
#include "rbf_impl.h"

/* Dense systems above this order would need more than 80 GB. */
#define RBF_DENSE_MAX 100000
/* Sites up to which a truncated fit's leave-one-out errors are computed by
 * refits (n dense fits: about 10 s at this size with tsvd). */
#define RBF_LOO_REFIT_MAX 300

static void rbf_clear_fit(frond_rbf *r)
{
  free(r->xy);
  free(r->coef);
  free(r->wgrad);
  free(r->loo);
  free(r->vals);
  r->xy = r->coef = r->wgrad = r->loo = r->vals = NULL;
  frond__grid_destroy(&r->grid);
  frond_factor_destroy(&r->factor);
  r->fitted = 0;
  r->has_shape_result = 0;
}

frond_status frond_rbf_create(frond_rbf **out, const frond_kernel *k, frond_error *err)
{
  if (!out) return frond__fail(err, FROND_ERR_INVALID, "frond_rbf_create: out is NULL");
  *out = NULL;
  frond_rbf *r = calloc(1, sizeof *r);
  if (!r) return frond__fail(err, FROND_ERR_NOMEM, "out of memory creating an RBF");
  frond_rbf_settings_default(&r->set);
  if (k) r->set.kernel = k;
  *out = r;
  return FROND_OK;
}

void frond_rbf_destroy(frond_rbf **r)
{
  if (!r || !*r) return;
  rbf_clear_fit(*r);
  free(*r);
  *r = NULL;
}

#define RBF_CHECK(r)                                                                          \
  do {                                                                                        \
    if (!(r)) return FROND_ERR_INVALID;                                                       \
  } while (0)

frond_status frond_rbf_set_settings(frond_rbf *r, const frond_rbf_settings *s)
{
  RBF_CHECK(r);
  if (!s) return frond__fail(&r->err, FROND_ERR_INVALID, "settings are NULL");
  rbf_clear_fit(r);
  r->set = *s;
  return FROND_OK;
}

const frond_rbf_settings *frond_rbf_settings_of(const frond_rbf *r) { return r ? &r->set : NULL; }

frond_status frond_rbf_set_kernel(frond_rbf *r, const frond_kernel *k)
{
  RBF_CHECK(r);
  if (!k) return frond__fail(&r->err, FROND_ERR_INVALID, "kernel is NULL");
  rbf_clear_fit(r);
  r->set.kernel = k;
  return FROND_OK;
}

frond_status frond_rbf_set_c(frond_rbf *r, double c)
{
  RBF_CHECK(r);
  if (!(c >= DBL_MIN) || !isfinite(c))
    return frond__fail(&r->err, FROND_ERR_INVALID,
                       "c must be a positive normal double (%g to %g), got %g", DBL_MIN, DBL_MAX,
                       c);
  rbf_clear_fit(r);
  r->set.c = c;
  r->set.shape = NULL;
  return FROND_OK;
}

frond_status frond_rbf_set_shape(frond_rbf *r, const frond_shape *s)
{
  RBF_CHECK(r);
  if (!s) return frond__fail(&r->err, FROND_ERR_INVALID, "shape strategy is NULL");
  if (s == frond_shape_fixed && !(r->set.c > 0))
    return frond__fail(&r->err, FROND_ERR_INVALID,
                       "shape 'fixed' needs a value: use frond_rbf_set_c");
  rbf_clear_fit(r);
  r->set.shape = s == frond_shape_fixed ? NULL : s;
  return FROND_OK;
}

frond_status frond_rbf_set_degree(frond_rbf *r, int degree)
{
  RBF_CHECK(r);
  if (degree != FROND_DEGREE_DEFAULT && (degree < -1 || degree > FROND_DEGREE_MAX))
    return frond__fail(&r->err, FROND_ERR_INVALID, "degree must be -1..%d, got %d",
                       FROND_DEGREE_MAX, degree);
  rbf_clear_fit(r);
  r->set.degree = degree;
  return FROND_OK;
}

frond_status frond_rbf_set_solver(frond_rbf *r, const frond_solver *s)
{
  RBF_CHECK(r);
  if (!s) return frond__fail(&r->err, FROND_ERR_INVALID, "solver is NULL");
  rbf_clear_fit(r);
  r->set.solver = s;
  return FROND_OK;
}

frond_status frond_rbf_set_solver_options(frond_rbf *r, const frond_solver_options *o)
{
  RBF_CHECK(r);
  if (!o) return frond__fail(&r->err, FROND_ERR_INVALID, "solver options are NULL");
  rbf_clear_fit(r);
  r->set.solver_opts = *o;
  return FROND_OK;
}

frond_status frond_rbf_set_threads(frond_rbf *r, int threads)
{
  RBF_CHECK(r);
  if (threads < 0 || threads > 1024)
    return frond__fail(&r->err, FROND_ERR_INVALID, "threads must be 0..1024, got %d", threads);
  r->threads = threads;
  return FROND_OK;
}

frond_status frond_rbf_set_option(frond_rbf *r, const char *key, const char *value)
{
  RBF_CHECK(r);
  if (key && value && !strcmp(key, "threads")) {
    int k;
    if (!frond__parse_threads(value, &k))
      return frond__fail(&r->err, FROND_ERR_INVALID, "threads must be an integer 0..1024, got '%s'",
                         value);
    r->threads = k;
    return FROND_OK;
  }
  frond_rbf_settings s = r->set;
  frond_status st = frond_rbf_settings_set(&s, key, value, &r->err);
  if (st < 0) return st;
  rbf_clear_fit(r);
  r->set = s;
  return FROND_OK;
}

/* Choose c, in the caller's units, by the configured strategy (or the
 * fixed value). */
static frond_status rbf_choose_c(frond_rbf *r, const double *xy, const double *values)
{
  const frond_kernel *k = frond_rbf_settings_kernel(&r->set);
  if (!k->uses_c) {
    r->c = 0.0; /* the kernel has no length scale */
    return FROND_OK;
  }
  if (!r->set.shape) {
    r->c = r->set.c;
    return FROND_OK;
  }
  frond_shape_problem p;
  frond_shape_problem_init(&p);
  p.n = r->n;
  p.xy = xy; /* the caller's units: the strategies normalize themselves */
  p.nvalues = r->nvalues;
  p.values = values;
  p.rbf = &r->set;
  frond_status st = frond_shape_choose(r->set.shape, &p, &r->shape_result, &r->err);
  if (st < 0) return st;
  r->has_shape_result = 1;
  r->c = r->shape_result.c;
  return st;
}

/* The solution weights for dense gradients: grad s(q) = q' (G a) - G (a x')
 * per axis, in the normalized frame (centred on the sites, which keeps the
 * difference free of cancellation for sites far from the origin). */
/* The far-field rounding bound's terms (eval.c): the sites' largest
 * distance from the frame's centre and the largest sum |a_j|. */
static void far_field_terms(frond_rbf *r)
{
  const frond_index n = r->n, N = n + r->npoly;
  r->umax = 0, r->amax = 0;
  for (frond_index j = 0; j < n; j++) r->umax = fmax(r->umax, hypot(r->xy[2 * j], r->xy[2 * j + 1]));
  for (int s = 0; s < r->nvalues; s++) {
    double sum = 0;
    for (frond_index j = 0; j < n; j++) sum += fabs(r->coef[s * N + j]);
    r->amax = fmax(r->amax, sum);
  }
}

static frond_status make_wgrad(frond_rbf *r)
{
  free(r->wgrad);
  r->wgrad = NULL;
  if (frond__rbf_compact_eval(r)) return FROND_OK;
  const frond_index n = r->n, N = n + r->npoly;
  r->wgrad = frond__malloc_array(n * 3 * r->nvalues, sizeof(double));
  if (!r->wgrad) return frond__fail(&r->err, FROND_ERR_NOMEM, "out of memory");
  for (int s = 0; s < r->nvalues; s++) {
    const double *a = r->coef + s * N;
    double *w = r->wgrad + 3 * s * n;
    for (frond_index i = 0; i < n; i++) {
      w[i] = a[i];
      w[n + i] = a[i] * r->xy[2 * i];
      w[2 * n + i] = a[i] * r->xy[2 * i + 1];
    }
  }
  return FROND_OK;
}

/* The values' largest magnitude, the unit of the normalized frame. */
static double value_scale(frond_index count, const double *v)
{
  double m = 0;
  for (frond_index i = 0; i < count; i++) m = fmax(m, fabs(v[i]));
  return m > 0 ? m : 1.0;
}

/* Assemble in the form the solver takes and factor. */
static frond_status rbf_factor(frond_rbf *r, const frond_kernel *k, const frond_solver *s)
{
  const frond_index n = r->n, N = n + r->npoly;
  const frond__frame unit = {0, 0, 1};
  frond__system sys = {k, r->cu, n, r->xy, r->degree, r->npoly, unit, r->grid};
  frond_matrix A;
  memset(&A, 0, sizeof A);
  A.n = N;
  A.symmetric = 1;
  A.positive_definite = k->positive_definite && r->npoly == 0;
  A.kernel_matrix = 1;
  frond__mark_saddle(&A, k, r->degree, (int)r->npoly);
  if (k->compact) { /* where the unknowns are: geometric orderings and partitions */
    A.npositioned = n;
    A.xy = r->xy;
    A.coupling_radius = r->cu;
  }
  frond_status st;
  const int sparse = k->compact && (s->flags & FROND_SOLVER_SPARSE);
  if (!sparse && !(s->flags & FROND_SOLVER_DISTRIBUTED) &&
      (!frond__fits_int(N) || N > RBF_DENSE_MAX))
    return frond__fail(&r->err, FROND_ERR_RANGE,
                       "%lld sites is too many for a dense global RBF (use a compactly "
                       "supported kernel with a sparse solver, or a local scheme)",
                       (long long)n);
  if ((s->flags & FROND_SOLVER_ROWS) && !sparse) {
    /* the generated rows are never checked whole: an overflowing c shows
     * at the nearest and farthest pairs */
    if ((st = frond__kernel_range_check(k, r->cu, n, r->xy, &r->err)) < 0) return st;
    frond_matrix_rows rows;
    frond__system_rows(&sys, &rows);
    A.format = FROND_MATRIX_ROWS;
    A.rows = &rows;
    return frond_factor_create(&r->factor, s, &A, &r->set.solver_opts, &r->err);
  }
  if (sparse) {
    frond_index *cp, *ri;
    double *v;
    A.triangle = s->flags & FROND_SOLVER_LOWER_ONLY ? FROND_TRIANGLE_LOWER : FROND_TRIANGLE_BOTH;
    st = frond__assemble_csc(&sys, A.triangle, &cp, &ri, &v, &r->err);
    if (st < 0) return st;
    A.format = FROND_MATRIX_CSC;
    A.colptr = cp;
    A.rowind = ri;
    A.values = v;
    st = frond_factor_create(&r->factor, s, &A, &r->set.solver_opts, &r->err);
    free(cp);
    free(ri);
    free(v);
    return st;
  }
  if (!(s->flags & FROND_SOLVER_DENSE))
    return frond__fail(&r->err, FROND_ERR_UNSUPPORTED, "solver %s takes no dense matrix",
                       s->name);
  double *M = frond__malloc_array(N * N, sizeof(double));
  if (!M)
    return frond__fail(&r->err, FROND_ERR_NOMEM, "out of memory for a %lld x %lld system",
                       (long long)N, (long long)N);
  st = frond__assemble(k, r->cu, n, r->xy, r->degree, &unit, M, N, &r->err);
  if (st < 0) {
    free(M);
    return st;
  }
  /* the matrix is not needed again: the factorization may take it */
  A.format = FROND_MATRIX_DENSE;
  A.a = M;
  A.lda = N;
  A.owned = M;
  return frond_factor_create(&r->factor, s, &A, &r->set.solver_opts, &r->err);
}

/* Compact kernels are evaluated over each query's support when a support
 * covers under a quarter of the sites' bounding box. */
static frond_status maybe_grid(frond_rbf *r, const frond_kernel *k, const frond_solver *s)
{
  if (!k->compact) return FROND_OK;
  double b[4];
  frond__bbox(r->n, r->xy, b);
  double area = (b[1] - b[0]) * (b[3] - b[2]);
  int sparse_system = (s->flags & (FROND_SOLVER_SPARSE | FROND_SOLVER_ROWS)) != 0;
  int small = area > 0 && M_PI * r->cu * r->cu < 0.25 * area;
  if (!small && !sparse_system) return FROND_OK;
  return frond__grid_create(&r->grid, r->n, r->xy, 0.5 * r->cu, &r->err);
}

static frond_status frond_rbf_fit_body(frond_rbf *r, frond_index n, const double *xy, int nvalues,
                           const double *values)
{
  RBF_CHECK(r);
  frond_error_clear(&r->err);
  rbf_clear_fit(r);
  if (!xy || (nvalues > 0 && !values) || nvalues < 1)
    return frond__fail(&r->err, FROND_ERR_INVALID, "fit needs sites and at least one value set");
  if (n < 1) return frond__fail(&r->err, FROND_ERR_TOO_FEW, "no sites to fit");
  for (frond_index i = 0; i < n * nvalues; i++)
    if (!isfinite(values[i]))
      return frond__fail(&r->err, FROND_ERR_INVALID, "value %lld is not finite", (long long)i);
  frond_status st = frond_rbf_settings_check(&r->set, &r->err);
  if (st < 0) return st;
  st = frond__check_distinct(n, xy, &r->err);
  if (st < 0) return st;

  const frond_kernel *k = frond_rbf_settings_kernel(&r->set);
  const frond_solver *s = frond_rbf_settings_solver(&r->set);
  r->n = n;
  r->nvalues = nvalues;
  r->degree = frond_rbf_settings_degree(&r->set);
  r->npoly = frond_poly_count(r->degree);
  frond_index N = n + r->npoly;
  r->xy = frond__malloc_array(2 * n, sizeof(double));
  r->coef = frond__malloc_array(N * nvalues, sizeof(double));
  if (!r->xy || !r->coef) {
    st = frond__fail(&r->err, FROND_ERR_NOMEM, "out of memory");
    goto fail;
  }
  frond__frame_of(n, xy, &r->frame);
  frond__frame_apply(&r->frame, n, xy, r->xy);
  st = frond__check_unisolvent(n, xy, r->degree, &r->frame, &r->err);
  if (st < 0) goto fail;

  frond_status warn = rbf_choose_c(r, xy, values);
  if (warn < 0) {
    st = warn;
    goto fail;
  }
  /* later calls reset the record: keep the strategy's warning for the end */
  char shape_note[FROND_MESSAGE_MAX] = "";
  if (warn > 0) snprintf(shape_note, sizeof shape_note, "%s", r->err.message);

  r->cu = r->c / r->frame.scale;
  if (k->uses_c && !(r->cu > 0 && isfinite(r->cu))) {
    st = frond__fail(&r->err, FROND_ERR_RANGE,
                     "c = %g is not representable in the sites' frame (scale %g)", r->c,
                     r->frame.scale);
    goto fail;
  }
  if ((st = maybe_grid(r, k, s)) < 0) goto fail;
  st = rbf_factor(r, k, s);
  if (st < 0) goto fail;
  frond_status factor_warn = st;
  warn = frond__worse(warn, st);
  r->fscale = value_scale(n * nvalues, values);
  if (!(r->vals = frond__malloc_array(n * nvalues, sizeof(double)))) {
    st = frond__fail(&r->err, FROND_ERR_NOMEM, "out of memory");
    goto fail;
  }
  for (frond_index i = 0; i < n * nvalues; i++) r->vals[i] = values[i] / r->fscale;
  frond__rhs(n, r->npoly, nvalues, values, r->coef);
  for (frond_index i = 0; i < N * nvalues; i++) r->coef[i] /= r->fscale;
  st = frond_factor_solve(r->factor, nvalues, r->coef, N, &r->err);
  if (st < 0) goto fail;
  char solve_note[FROND_MESSAGE_MAX] = "";
  if (st > 0) snprintf(solve_note, sizeof solve_note, "%s", r->err.message);
  warn = frond__worse(warn, st);
  if ((st = make_wgrad(r)) < 0) goto fail;
  far_field_terms(r);
  r->fitted = 1;
  if (warn > 0) {
    /* the factorization's verdict (rank, condition), the solve's, the
     * shape strategy's: each that has something to say */
    char fnote[FROND_MESSAGE_MAX] = "";
    if (factor_warn == FROND_WARN_ILL_CONDITIONED || factor_warn == FROND_WARN_RANK_DEFICIENT) {
      char cnote[64] = ""; /* kernels without a shape parameter have no c to name */
      if (k->uses_c) snprintf(cnote, sizeof cnote, "c = %.6g: ", r->c);
      snprintf(fnote, sizeof fnote, "%s%s (rcond %.2e, rank %lld of %lld)", cnote,
               frond_strerror(factor_warn), frond_factor_rcond(r->factor),
               (long long)frond_factor_rank(r->factor), (long long)N);
    }
    const char *parts[3] = {fnote, solve_note, shape_note};
    char msg[FROND_MESSAGE_MAX] = "";
    size_t len = 0;
    for (int i = 0; i < 3; i++)
      if (parts[i][0] && len < sizeof msg)
        len += (size_t)snprintf(msg + len, sizeof msg - len, "%s%s", len ? "; " : "", parts[i]);
    frond__fail(&r->err, warn, "%s", msg);
  }
  return warn;

fail:
  {
    frond_error keep = r->err;
    rbf_clear_fit(r);
    r->err = keep;
  }
  return st;
}

frond_status frond_rbf_fit(frond_rbf *r, frond_index n, const double *xy, int nvalues,
                           const double *values)
{
  if (!r) return FROND_ERR_INVALID;
  frond__threads t = frond__threads_enter(r->threads);
  frond_status st = frond_rbf_fit_body(r, n, xy, nvalues, values);
  frond__threads_leave(t);
  return st;
}

frond_status frond_rbf_fit_points(frond_rbf *r, const frond_points *p)
{
  RBF_CHECK(r);
  if (!p) return frond__fail(&r->err, FROND_ERR_INVALID, "points are NULL");
  if (frond_points_nvalues(p) < 1)
    return frond__fail(&r->err, FROND_ERR_INVALID, "points carry no values to fit");
  return frond_rbf_fit(r, frond_points_count(p), frond_points_xy(p), frond_points_nvalues(p),
                       frond_points_values(p));
}

static frond_status frond_rbf_refit_values_body(frond_rbf *r, int nvalues, const double *values)
{
  RBF_CHECK(r);
  frond_error_clear(&r->err);
  if (!r->fitted) return frond__fail(&r->err, FROND_ERR_STATE, "refit before a fit");
  if (nvalues < 1 || !values)
    return frond__fail(&r->err, FROND_ERR_INVALID, "refit needs at least one value set");
  const frond_index n = r->n, N = n + r->npoly;
  for (frond_index i = 0; i < n * nvalues; i++)
    if (!isfinite(values[i]))
      return frond__fail(&r->err, FROND_ERR_INVALID, "value %lld is not finite", (long long)i);
  double *coef = frond__malloc_array(N * nvalues, sizeof(double));
  double *vals = frond__malloc_array(n * nvalues, sizeof(double));
  if (!coef || !vals) {
    free(coef), free(vals);
    return frond__fail(&r->err, FROND_ERR_NOMEM, "out of memory");
  }
  double fscale = value_scale(n * nvalues, values);
  for (frond_index i = 0; i < n * nvalues; i++) vals[i] = values[i] / fscale;
  frond__rhs(n, r->npoly, nvalues, values, coef);
  for (frond_index i = 0; i < N * nvalues; i++) coef[i] /= fscale;
  frond_status st = frond_factor_solve(r->factor, nvalues, coef, N, &r->err);
  if (st < 0) {
    free(coef), free(vals);
    return st;
  }
  free(r->coef);
  free(r->loo);
  free(r->vals);
  r->loo = NULL;
  r->vals = vals;
  r->coef = coef;
  r->fscale = fscale;
  r->nvalues = nvalues;
  frond_status g = make_wgrad(r);
  far_field_terms(r);
  if (g < 0) {
    frond_error keep = r->err;
    rbf_clear_fit(r);
    r->err = keep;
    return g;
  }
  return st;
}

frond_status frond_rbf_refit_values(frond_rbf *r, int nvalues, const double *values)
{
  if (!r) return FROND_ERR_INVALID;
  frond__threads t = frond__threads_enter(r->threads);
  frond_status st = frond_rbf_refit_values_body(r, nvalues, values);
  frond__threads_leave(t);
  return st;
}

/* Leave-one-out errors by n refits (in the normalized frame, at the fit's
 * c, degree and solver): a truncated fit no longer interpolates, and
 * Rippa's a_k / (M^+)_kk is then no error of any refit. */
static frond_status loo_by_refits(frond_rbf *r, double *loo)
{
  const frond_index n = r->n;
  const int nv = r->nvalues;
  double *xy = frond__malloc_array(2 * (n - 1), sizeof(double));
  double *f = frond__malloc_array((n - 1) * nv, sizeof(double));
  double *s = frond__malloc_array(nv, sizeof(double));
  frond_rbf *sub = NULL;
  frond_status st = FROND_OK;
  if (!xy || !f || !s) {
    st = frond__fail(&r->err, FROND_ERR_NOMEM, "out of memory");
    goto done;
  }
  frond_rbf_settings set = r->set;
  set.shape = NULL; /* the fit's c, in the frame's units */
  set.c = r->cu > 0 ? r->cu : 1.0;
  set.degree = r->degree;
  if ((st = frond_rbf_create(&sub, NULL, &r->err)) < 0 ||
      (st = frond_rbf_set_settings(sub, &set)) < 0)
    goto done;
  for (frond_index k = 0; k < n; k++) {
    for (frond_index i = 0, j = 0; i < n; i++) {
      if (i == k) continue;
      xy[2 * j] = r->xy[2 * i];
      xy[2 * j + 1] = r->xy[2 * i + 1];
      for (int v = 0; v < nv; v++) f[v * (n - 1) + j] = r->vals[v * n + i];
      j++;
    }
    st = frond_rbf_fit(sub, n - 1, xy, nv, f);
    if (st >= 0) st = frond_rbf_eval(sub, 1, r->xy + 2 * k, s, NULL, NULL);
    if (st < 0) {
      frond__fail(&r->err, st, "leave-one-out refit without site %lld: %s", (long long)k,
                  frond_rbf_last_message(sub));
      goto done;
    }
    for (int v = 0; v < nv; v++) loo[v * n + k] = (r->vals[v * n + k] - s[v]) * r->fscale;
  }
  st = FROND_OK;
done:
  frond_rbf_destroy(&sub);
  free(xy), free(f), free(s);
  return st;
}

static frond_status frond_rbf_loo_errors_body(frond_rbf *r, double *E)
{
  RBF_CHECK(r);
  if (!r->fitted) return frond__fail(&r->err, FROND_ERR_STATE, "loo_errors before fit");
  if (!E) return frond__fail(&r->err, FROND_ERR_INVALID, "E is NULL");
  frond_index n = r->n, N = n + r->npoly;
  if (!r->loo && frond_factor_rank(r->factor) < N) {
    if (n > RBF_LOO_REFIT_MAX)
      return frond__fail(&r->err, FROND_ERR_UNSUPPORTED,
                         "the fit is truncated (rank %lld of %lld), where leave-one-out errors "
                         "take one refit per site, and %lld sites is over the %d allowed: use "
                         "a solver that does not truncate",
                         (long long)frond_factor_rank(r->factor), (long long)N, (long long)n,
                         RBF_LOO_REFIT_MAX);
    if (n < 2)
      return frond__fail(&r->err, FROND_ERR_TOO_FEW, "leave-one-out needs 2 sites");
    if (!(r->loo = frond__malloc_array(n * r->nvalues, sizeof(double))))
      return frond__fail(&r->err, FROND_ERR_NOMEM, "out of memory");
    frond_status st = loo_by_refits(r, r->loo);
    if (st < 0) {
      free(r->loo);
      r->loo = NULL;
      return st;
    }
  }
  if (!r->loo) {
    double *d = frond__malloc_array(N, sizeof(double));
    r->loo = frond__malloc_array(n * r->nvalues, sizeof(double));
    if (!d || !r->loo) {
      free(d);
      free(r->loo);
      r->loo = NULL;
      return frond__fail(&r->err, FROND_ERR_NOMEM, "out of memory");
    }
    frond_status st = frond_factor_inverse_diag(r->factor, d, &r->err);
    if (st < 0) {
      free(d);
      free(r->loo);
      r->loo = NULL;
      return st;
    }
    for (int s = 0; s < r->nvalues; s++)
      for (frond_index k = 0; k < n; k++)
        r->loo[s * n + k] = d[k] != 0 ? r->coef[s * N + k] / d[k] * r->fscale : INFINITY;
    free(d);
  }
  memcpy(E, r->loo, sizeof(double) * (size_t)(n * r->nvalues));
  return FROND_OK;
}

frond_status frond_rbf_loo_errors(frond_rbf *r, double *E)
{
  if (!r) return FROND_ERR_INVALID;
  frond__threads t = frond__threads_enter(r->threads);
  frond_status st = frond_rbf_loo_errors_body(r, E);
  frond__threads_leave(t);
  return st;
}

double frond_rbf_c(const frond_rbf *r) { return r && r->fitted ? r->c : NAN; }
int frond_rbf_degree(const frond_rbf *r) { return r && r->fitted ? r->degree : FROND_DEGREE_DEFAULT; }
frond_index frond_rbf_count(const frond_rbf *r) { return r && r->fitted ? r->n : 0; }
int frond_rbf_nvalues(const frond_rbf *r) { return r && r->fitted ? r->nvalues : 0; }
frond_index frond_rbf_rank(const frond_rbf *r)
{
  return r && r->fitted ? frond_factor_rank(r->factor) : 0;
}
double frond_rbf_rcond(const frond_rbf *r)
{
  return r && r->fitted ? frond_factor_rcond(r->factor) : NAN;
}
const frond_kernel *frond_rbf_kernel(const frond_rbf *r)
{
  return r ? frond_rbf_settings_kernel(&r->set) : NULL;
}
void frond_rbf_factor_info(const frond_rbf *r, frond_factor_info *info)
{
  frond_factor_get_info(r && r->fitted ? r->factor : NULL, info);
}
void frond_rbf_comm(const frond_rbf *r, int *rank, int *size)
{
  frond_factor_comm(r && r->fitted ? r->factor : NULL, rank, size);
}
const frond_shape_result *frond_rbf_shape_result(const frond_rbf *r)
{
  return r && r->fitted && r->has_shape_result ? &r->shape_result : NULL;
}
void frond_rbf_frame(const frond_rbf *r, double *cx, double *cy, double *scale, double *fscale)
{
  int ok = r && r->fitted;
  if (cx) *cx = ok ? r->frame.cx : NAN;
  if (cy) *cy = ok ? r->frame.cy : NAN;
  if (scale) *scale = ok ? r->frame.scale : NAN;
  if (fscale) *fscale = ok ? r->fscale : NAN;
}

const double *frond_rbf_coefficients(const frond_rbf *r, frond_index *ncoef)
{
  if (!r || !r->fitted) {
    if (ncoef) *ncoef = 0;
    return NULL;
  }
  if (ncoef) *ncoef = (r->n + r->npoly) * r->nvalues;
  return r->coef;
}
const char *frond_rbf_last_message(const frond_rbf *r) { return r ? r->err.message : ""; }
