/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The RBF settings value: defaults, the string layer, and the check that
 * its parts fit together.  It lives with the shape strategies, the lowest
 * module that reads every part of it (kernel, solver and the strategies'
 * own options), so that the global RBF, the schemes and the estimators above
 * share it without a cycle. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <float.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "../core/internal.h"
#include "shape_impl.h"

void frond_rbf_settings_default(frond_rbf_settings *s)
{
  if (!s) return;
  memset(s, 0, sizeof *s);
  s->kernel = frond_kernel_mq;
  s->shape = frond_shape_auto;
  s->c = NAN;
  s->degree = FROND_DEGREE_DEFAULT;
  s->solver = frond_solver_auto;
  frond_solver_options_default(&s->solver_opts);
  s->shape_opts.norm = 1;
}

const frond_kernel *frond_rbf_settings_kernel(const frond_rbf_settings *s)
{
  return s && s->kernel ? s->kernel : frond_kernel_mq;
}

const frond_solver *frond_rbf_settings_solver(const frond_rbf_settings *s)
{
  return s && s->solver ? s->solver : frond_solver_auto;
}

int frond_rbf_settings_degree(const frond_rbf_settings *s)
{
  int d = s ? s->degree : FROND_DEGREE_DEFAULT;
  return d < -1 ? frond_rbf_settings_kernel(s)->min_degree : d;
}


typedef frond_status (*set_fn)(frond_rbf_settings *s, const char *key, const char *v,
                               frond_error *err);

static frond_status set_kernel(frond_rbf_settings *s, const char *key, const char *v,
                               frond_error *err)
{
  const frond_kernel *k = frond_kernel_by_name(v);
  if (!k) return frond__fail(err, FROND_ERR_UNKNOWN_NAME, "unknown kernel '%s'", v);
  s->kernel = k;
  return FROND_OK;
}

static frond_status set_c(frond_rbf_settings *s, const char *key, const char *v,
                          frond_error *err)
{
  double c;
  if (!frond__parse_double(v, &c) || !(c >= DBL_MIN))
    return frond__fail(err, FROND_ERR_INVALID,
                       "%s must be a positive normal double (%g to %g), got '%s'", key, DBL_MIN,
                       DBL_MAX, v);
  s->c = c;
  s->shape = NULL;
  return FROND_OK;
}

static frond_status set_shape(frond_rbf_settings *s, const char *key, const char *v,
                              frond_error *err)
{
  double c;
  if (frond__parse_double(v, &c)) return set_c(s, key, v, err);
  char *end;
  if (v[0] != '\0' && (strtod(v, &end), *end == '\0')) /* a number, but out of range */
    return frond__fail(err, FROND_ERR_RANGE,
                       "%s: c = %s is not a positive normal double (%g to %g)", key, v, DBL_MIN,
                       DBL_MAX);
  const frond_shape *sh = frond_shape_by_name(v);
  if (!sh) return frond__fail(err, FROND_ERR_UNKNOWN_NAME, "unknown shape strategy '%s'", v);
  if (sh == frond_shape_fixed)
    return frond__fail(err, FROND_ERR_INVALID, "shape 'fixed' needs a value: give the number");
  s->shape = sh;
  return FROND_OK;
}

static frond_status set_degree(frond_rbf_settings *s, const char *key, const char *v,
                               frond_error *err)
{
  int d;
  if (!frond__parse_int(v, &d) || d < -1 || d > FROND_DEGREE_MAX)
    return frond__fail(err, FROND_ERR_INVALID, "degree must be an integer from -1 to %d, got '%s'",
                       FROND_DEGREE_MAX, v);
  s->degree = d;
  return FROND_OK;
}

static frond_status set_solver(frond_rbf_settings *s, const char *key, const char *v,
                               frond_error *err)
{
  const frond_solver *sv = frond_solver_by_name(v);
  if (!sv && frond_solver_unavailable(v))
    return frond__fail(err, FROND_ERR_UNSUPPORTED, "%s", frond_solver_unavailable(v));
  if (!sv) {
    char names[256] = "";
    size_t len = 0;
    for (int i = 0; frond_solver_at(i) && len + 32 < sizeof names; i++)
      len += (size_t)snprintf(names + len, sizeof names - len, "%s%s", i ? ", " : "",
                              frond_solver_at(i)->name);
    return frond__fail(err, FROND_ERR_UNKNOWN_NAME, "unknown solver '%s' (built in: %s)", v,
                       names);
  }
  s->solver = sv;
  return FROND_OK;
}

static frond_status set_norm(frond_rbf_settings *s, const char *key, const char *v,
                             frond_error *err)
{
  int norm = 0;
  if (!strcasecmp(v, "1") || !strcasecmp(v, "l1")) norm = 1;
  if (!strcasecmp(v, "2") || !strcasecmp(v, "l2")) norm = 2;
  if (!norm) return frond__fail(err, FROND_ERR_INVALID, "%s must be l1 or l2, got '%s'", key, v);
  s->shape_opts.norm = norm;
  return FROND_OK;
}

static frond_status set_positive(double *dst, const char *key, const char *v, frond_error *err)
{
  double x;
  if (!frond__parse_double(v, &x) || !(x > 0))
    return frond__fail(err, FROND_ERR_INVALID, "%s must be a positive number, got '%s'", key, v);
  *dst = x;
  return FROND_OK;
}

static frond_status set_cmin(frond_rbf_settings *s, const char *key, const char *v,
                             frond_error *err)
{
  return set_positive(&s->shape_opts.c_min, key, v, err);
}

static frond_status set_cmax(frond_rbf_settings *s, const char *key, const char *v,
                             frond_error *err)
{
  return set_positive(&s->shape_opts.c_max, key, v, err);
}

static frond_status set_scan(frond_rbf_settings *s, const char *key, const char *v,
                             frond_error *err)
{
  int k;
  if (!frond__parse_int(v, &k) || k < 3 || k > 10000)
    return frond__fail(err, FROND_ERR_INVALID, "%s must be 3..10000, got '%s'", key, v);
  s->shape_opts.scan_points = k;
  return FROND_OK;
}

static frond_status set_density(frond_rbf_settings *s, const char *key, const char *v,
                                frond_error *err)
{
  int k;
  if (!frond__parse_int(v, &k) || k < 1 || k >= 256)
    return frond__fail(err, FROND_ERR_INVALID, "%s must be 1..255, got '%s'", key, v);
  s->shape_opts.density_sites = k;
  return FROND_OK;
}

static const struct {
  const char *key;
  set_fn set;
} table[] = {
  {"kernel", set_kernel},     {"shape", set_shape},         {"c", set_c},
  {"degree", set_degree},     {"solver", set_solver},       {"rippa.norm", set_norm},
  {"rippa.cmin", set_cmin},   {"rippa.cmax", set_cmax},     {"rippa.scan", set_scan},
  {"density.sites", set_density},
};

frond_status frond_rbf_settings_set(frond_rbf_settings *s, const char *key, const char *value,
                                    frond_error *err)
{
  if (!s || !key || !value)
    return frond__fail(err, FROND_ERR_INVALID, "option key or value is NULL");
  for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
    if (!strcmp(key, table[i].key)) return table[i].set(s, key, value, err);
  if (frond_solver_options_has_key(key))
    return frond_solver_options_set(&s->solver_opts, key, value, err);
  return frond__fail(err, FROND_ERR_UNKNOWN_NAME, "unknown option '%s'", key);
}

int frond_rbf_settings_has_key(const char *key)
{
  if (!key) return 0;
  for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
    if (!strcmp(key, table[i].key)) return 1;
  return frond_solver_options_has_key(key);
}

frond_status frond_rbf_settings_check(const frond_rbf_settings *s, frond_error *err)
{
  if (!s) return frond__fail(err, FROND_ERR_INVALID, "settings are NULL");
  const frond_kernel *k = frond_rbf_settings_kernel(s);
  const frond_solver *sv = frond_rbf_settings_solver(s);
  int degree = frond_rbf_settings_degree(s);
  if (degree > FROND_DEGREE_MAX)
    return frond__fail(err, FROND_ERR_INVALID, "degree must be -1..%d, got %d", FROND_DEGREE_MAX,
                       degree);
  frond_status st = frond_solver_options_check(&s->solver_opts, sv, err);
  if (st < 0) return st;
  if (!s->shape && k->uses_c && !(s->c > 0 && isfinite(s->c)))
    return frond__fail(err, FROND_ERR_INVALID, "no shape strategy and no fixed c");
  if (!(sv->flags & (FROND_SOLVER_DENSE | FROND_SOLVER_ROWS)) && !k->compact)
    return frond__fail(err, FROND_ERR_UNSUPPORTED,
                       "solver %s takes sparse matrices, and kernel %s has no compact support: "
                       "use a wendland kernel, or a dense solver",
                       sv->name, k->name);
  if ((sv->flags & FROND_SOLVER_NEEDS_SPD) && (frond_poly_count(degree) > 0 || !k->positive_definite))
    return frond__fail(err, FROND_ERR_NOT_POSDEF,
                       "solver %s needs a positive definite system: kernel %s with degree %d is "
                       "not (use a positive definite kernel with --degree -1, or %s)",
                       sv->name, k->name, degree,
                       !(sv->flags & FROND_SOLVER_SPARSE) ? "lu, ldlt or tsvd"
                       : frond_solver_by_name("umfpack") ? "umfpack"
                                                         : "a dense solver");
  return FROND_OK;
}
