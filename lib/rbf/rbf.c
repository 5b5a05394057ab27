/* The global RBF interpolant: configuration, fit and leave-one-out errors. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "../core/internal.h"
#include "rbf_impl.h"

static void rbf_clear_fit(frond_rbf *r)
{
  free(r->xy);
  free(r->coef);
  free(r->wgrad);
  free(r->loo);
  r->xy = r->coef = r->wgrad = r->loo = NULL;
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
  r->kernel = k ? k : frond_kernel_mq;
  r->shape = frond_shape_rippa;
  r->c_fixed = NAN;
  r->degree_req = FROND_DEGREE_DEFAULT;
  r->solver = frond_solver_tsvd;
  frond_solver_options_default(&r->sopts);
  frond_shape_problem_init(&r->rippa);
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

frond_status frond_rbf_set_kernel(frond_rbf *r, const frond_kernel *k)
{
  RBF_CHECK(r);
  if (!k) return frond__fail(&r->err, FROND_ERR_INVALID, "kernel is NULL");
  rbf_clear_fit(r);
  r->kernel = k;
  return FROND_OK;
}

frond_status frond_rbf_set_c(frond_rbf *r, double c)
{
  RBF_CHECK(r);
  if (!(c > 0) || !isfinite(c))
    return frond__fail(&r->err, FROND_ERR_INVALID, "c must be a positive number, got %g", c);
  rbf_clear_fit(r);
  r->c_fixed = c;
  r->shape = NULL;
  return FROND_OK;
}

frond_status frond_rbf_set_shape(frond_rbf *r, const frond_shape *s)
{
  RBF_CHECK(r);
  if (!s) return frond__fail(&r->err, FROND_ERR_INVALID, "shape strategy is NULL");
  if (s == frond_shape_fixed && !(r->c_fixed > 0))
    return frond__fail(&r->err, FROND_ERR_INVALID,
                       "shape 'fixed' needs a value: use frond_rbf_set_c");
  rbf_clear_fit(r);
  r->shape = s == frond_shape_fixed ? NULL : s;
  return FROND_OK;
}

frond_status frond_rbf_set_degree(frond_rbf *r, int degree)
{
  RBF_CHECK(r);
  if (degree != FROND_DEGREE_DEFAULT && (degree < -1 || degree > 3))
    return frond__fail(&r->err, FROND_ERR_INVALID, "degree must be -1..3, got %d", degree);
  rbf_clear_fit(r);
  r->degree_req = degree;
  return FROND_OK;
}

frond_status frond_rbf_set_solver(frond_rbf *r, const frond_solver *s)
{
  RBF_CHECK(r);
  if (!s) return frond__fail(&r->err, FROND_ERR_INVALID, "solver is NULL");
  if (!(s->flags & FROND_SOLVER_DENSE))
    return frond__fail(&r->err, FROND_ERR_UNSUPPORTED,
                       "solver '%s' takes sparse matrices; the global RBF system is dense",
                       s->name);
  rbf_clear_fit(r);
  r->solver = s;
  return FROND_OK;
}

frond_status frond_rbf_set_solver_options(frond_rbf *r, const frond_solver_options *o)
{
  RBF_CHECK(r);
  if (!o) return frond__fail(&r->err, FROND_ERR_INVALID, "solver options are NULL");
  rbf_clear_fit(r);
  r->sopts = *o;
  return FROND_OK;
}

/* Strict number parsing for the string layer. */
static int parse_double(const char *s, double *v)
{
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  return s[0] != '\0' && *end == '\0' && errno == 0 && isfinite(*v);
}

static int parse_int(const char *s, int *v)
{
  char *end;
  errno = 0;
  long l = strtol(s, &end, 10);
  if (s[0] == '\0' || *end != '\0' || errno != 0 || l < -1000000 || l > 1000000) return 0;
  *v = (int)l;
  return 1;
}

typedef frond_status (*rbf_option_fn)(frond_rbf *r, const char *value);

static frond_status opt_kernel(frond_rbf *r, const char *v)
{
  const frond_kernel *k = frond_kernel_by_name(v);
  if (!k) return frond__fail(&r->err, FROND_ERR_UNKNOWN_NAME, "unknown kernel '%s'", v);
  return frond_rbf_set_kernel(r, k);
}

static frond_status opt_shape(frond_rbf *r, const char *v)
{
  double c;
  if (parse_double(v, &c)) return frond_rbf_set_c(r, c);
  const frond_shape *s = frond_shape_by_name(v);
  if (!s) return frond__fail(&r->err, FROND_ERR_UNKNOWN_NAME, "unknown shape strategy '%s'", v);
  return frond_rbf_set_shape(r, s);
}

static frond_status opt_c(frond_rbf *r, const char *v)
{
  double c;
  if (!parse_double(v, &c))
    return frond__fail(&r->err, FROND_ERR_INVALID, "c: not a number: '%s'", v);
  return frond_rbf_set_c(r, c);
}

static frond_status opt_degree(frond_rbf *r, const char *v)
{
  int d;
  if (!parse_int(v, &d))
    return frond__fail(&r->err, FROND_ERR_INVALID, "degree: not an integer: '%s'", v);
  return frond_rbf_set_degree(r, d);
}

static frond_status opt_solver(frond_rbf *r, const char *v)
{
  const frond_solver *s = frond_solver_by_name(v);
  if (!s && frond_solver_known(v))
    return frond__fail(&r->err, FROND_ERR_UNSUPPORTED, "solver '%s' is not built in this frond",
                       v);
  if (!s) return frond__fail(&r->err, FROND_ERR_UNKNOWN_NAME, "unknown solver '%s'", v);
  return frond_rbf_set_solver(r, s);
}

static frond_status opt_tsvd_tol(frond_rbf *r, const char *v)
{
  double t;
  if (!parse_double(v, &t) || !(t > 0) || t >= 1)
    return frond__fail(&r->err, FROND_ERR_INVALID, "tsvd.tol must be in (0, 1), got '%s'", v);
  rbf_clear_fit(r);
  r->sopts.tsvd_tol = t;
  return FROND_OK;
}

static frond_status opt_norm(frond_rbf *r, const char *v)
{
  int norm = 0;
  if (!strcasecmp(v, "1") || !strcasecmp(v, "l1")) norm = 1;
  if (!strcasecmp(v, "2") || !strcasecmp(v, "l2")) norm = 2;
  if (!norm) return frond__fail(&r->err, FROND_ERR_INVALID, "rippa.norm must be l1 or l2, got '%s'", v);
  rbf_clear_fit(r);
  r->rippa.norm = norm;
  return FROND_OK;
}

static frond_status opt_positive(frond_rbf *r, const char *v, double *dst, const char *key)
{
  double x;
  if (!parse_double(v, &x) || !(x > 0))
    return frond__fail(&r->err, FROND_ERR_INVALID, "%s must be a positive number, got '%s'", key,
                       v);
  rbf_clear_fit(r);
  *dst = x;
  return FROND_OK;
}

static frond_status opt_cmin(frond_rbf *r, const char *v)
{
  return opt_positive(r, v, &r->rippa.c_min, "rippa.cmin");
}

static frond_status opt_cmax(frond_rbf *r, const char *v)
{
  return opt_positive(r, v, &r->rippa.c_max, "rippa.cmax");
}

static frond_status opt_scan(frond_rbf *r, const char *v)
{
  int k;
  if (!parse_int(v, &k) || k < 3 || k > 10000)
    return frond__fail(&r->err, FROND_ERR_INVALID, "rippa.scan must be 3..10000, got '%s'", v);
  rbf_clear_fit(r);
  r->rippa.scan_points = k;
  return FROND_OK;
}

static const struct {
  const char *key;
  rbf_option_fn set;
} rbf_options[] = {
    {"kernel", opt_kernel},       {"shape", opt_shape},       {"c", opt_c},
    {"degree", opt_degree},       {"solver", opt_solver},     {"tsvd.tol", opt_tsvd_tol},
    {"rippa.norm", opt_norm},     {"rippa.cmin", opt_cmin},   {"rippa.cmax", opt_cmax},
    {"rippa.scan", opt_scan},
};

frond_status frond_rbf_set_option(frond_rbf *r, const char *key, const char *value)
{
  RBF_CHECK(r);
  if (!key || !value) return frond__fail(&r->err, FROND_ERR_INVALID, "option key or value is NULL");
  for (size_t i = 0; i < sizeof rbf_options / sizeof rbf_options[0]; i++)
    if (!strcmp(key, rbf_options[i].key)) return rbf_options[i].set(r, value);
  return frond__fail(&r->err, FROND_ERR_UNKNOWN_NAME, "unknown rbf option '%s'", key);
}

/* Choose c by the configured strategy (or the fixed value). */
static frond_status rbf_choose_c(frond_rbf *r, const double *values)
{
  if (!r->kernel->uses_c) {
    r->c = 0.0; /* the kernel has no length scale */
    return FROND_OK;
  }
  if (!r->shape) {
    if (!(r->c_fixed > 0))
      return frond__fail(&r->err, FROND_ERR_INVALID, "no shape strategy and no fixed c");
    r->c = r->c_fixed;
    return FROND_OK;
  }
  frond_shape_problem p = r->rippa;
  p.n = r->n;
  p.xy = r->xy;
  p.nvalues = r->nvalues;
  p.values = values;
  p.kernel = r->kernel;
  p.degree = r->degree;
  p.solver = r->solver;
  p.solver_opts = &r->sopts;
  frond_status st = frond_shape_choose(r->shape, &p, &r->shape_result, &r->err);
  if (st < 0) return st;
  r->has_shape_result = 1;
  r->c = r->shape_result.c;
  return st;
}

frond_status frond_rbf_fit(frond_rbf *r, frond_index n, const double *xy, int nvalues,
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
  frond_status st = frond__check_distinct(n, xy, &r->err);
  if (st < 0) return st;

  r->n = n;
  r->nvalues = nvalues;
  r->degree = r->degree_req == FROND_DEGREE_DEFAULT ? r->kernel->min_degree : r->degree_req;
  r->npoly = frond_poly_count(r->degree);
  frond_index N = n + r->npoly;
  if (!frond__fits_int(N) || N > 100000)
    return frond__fail(&r->err, FROND_ERR_RANGE,
                       "%lld sites is too many for a dense global RBF (use a local scheme)",
                       (long long)n);
  r->xy = frond__malloc_array(2 * n, sizeof(double));
  if (!r->xy) return frond__fail(&r->err, FROND_ERR_NOMEM, "out of memory");
  memcpy(r->xy, xy, sizeof(double) * 2 * (size_t)n);
  frond__frame_of(n, xy, &r->frame);
  st = frond__check_unisolvent(n, xy, r->degree, &r->frame, &r->err);
  if (st < 0) goto fail;
  if (r->solver->flags & FROND_SOLVER_NEEDS_SPD && (r->npoly > 0 || !r->kernel->positive_definite)) {
    st = frond__fail(&r->err, FROND_ERR_NOT_POSDEF,
                     "solver '%s' needs a positive definite system: kernel %s with degree %d "
                     "is not (use a positive definite kernel with --degree -1, or lu/tsvd)",
                     r->solver->name, r->kernel->name, r->degree);
    goto fail;
  }

  frond_status warn = rbf_choose_c(r, values);
  if (warn < 0) {
    st = warn;
    goto fail;
  }
  /* later calls reset the record: keep the strategy's warning for the end */
  char shape_note[FROND_MESSAGE_MAX] = "";
  if (warn > 0) snprintf(shape_note, sizeof shape_note, "%s", r->err.message);

  double *M = frond__malloc_array(N * N, sizeof(double));
  r->coef = frond__malloc_array(N * nvalues, sizeof(double));
  if (!M || !r->coef) {
    free(M);
    st = frond__fail(&r->err, FROND_ERR_NOMEM, "out of memory for a %lld x %lld system",
                     (long long)N, (long long)N);
    goto fail;
  }
  st = frond__assemble(r->kernel, r->c, n, xy, r->degree, &r->frame, M, N, &r->err);
  if (st >= 0) {
    frond_matrix A = {.format = FROND_MATRIX_DENSE, .n = N, .symmetric = 1, .a = M, .lda = N};
    st = frond_factor_create(&r->factor, r->solver, &A, &r->sopts, &r->err);
  }
  free(M);
  if (st < 0) goto fail;
  warn = frond__worse(warn, st);
  frond__rhs(n, r->npoly, nvalues, values, r->coef);
  st = frond_factor_solve(r->factor, nvalues, r->coef, N, &r->err);
  if (st < 0) goto fail;

  /* Gradient weights: grad s(q) = q' * (G a) - G (a * x') per axis, with
   * coordinates x' relative to the frame centre (which keeps the difference
   * free of cancellation for sites far from the origin); the products are
   * formed once here. */
  r->wgrad = frond__malloc_array(n * 3 * nvalues, sizeof(double));
  if (!r->wgrad) {
    st = frond__fail(&r->err, FROND_ERR_NOMEM, "out of memory");
    goto fail;
  }
  for (int s = 0; s < nvalues; s++) {
    const double *a = r->coef + s * N;
    double *w = r->wgrad + 3 * s * n;
    for (frond_index i = 0; i < n; i++) {
      w[i] = a[i];
      w[n + i] = a[i] * (xy[2 * i] - r->frame.cx);
      w[2 * n + i] = a[i] * (xy[2 * i + 1] - r->frame.cy);
    }
  }
  r->fitted = 1;
  if (warn == FROND_WARN_ILL_CONDITIONED || warn == FROND_WARN_RANK_DEFICIENT)
    frond__fail(&r->err, warn, "c = %.6g: %s (rcond %.2e, rank %lld of %lld)%s%s", r->c,
                frond_strerror(warn), frond_factor_rcond(r->factor),
                (long long)frond_factor_rank(r->factor), (long long)N,
                shape_note[0] ? "; " : "", shape_note);
  else if (warn > 0)
    frond__fail(&r->err, warn, "%s", shape_note);
  return warn;

fail:
  {
    frond_error keep = r->err;
    rbf_clear_fit(r);
    r->err = keep;
  }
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

frond_status frond_rbf_loo_errors(frond_rbf *r, double *E)
{
  RBF_CHECK(r);
  if (!r->fitted) return frond__fail(&r->err, FROND_ERR_STATE, "loo_errors before fit");
  if (!E) return frond__fail(&r->err, FROND_ERR_INVALID, "E is NULL");
  frond_index n = r->n, N = n + r->npoly;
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
        r->loo[s * n + k] = d[k] != 0 ? r->coef[s * N + k] / d[k] : INFINITY;
    free(d);
  }
  memcpy(E, r->loo, sizeof(double) * (size_t)(n * r->nvalues));
  return FROND_OK;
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
const frond_kernel *frond_rbf_kernel(const frond_rbf *r) { return r ? r->kernel : NULL; }
const frond_shape_result *frond_rbf_shape_result(const frond_rbf *r)
{
  return r && r->fitted && r->has_shape_result ? &r->shape_result : NULL;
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
