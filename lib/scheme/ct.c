/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The Clough-Tocher schemes: the cubic element on a triangulation, with
 * vertex gradients (and, for the full element, edge-midpoint normal
 * derivatives) from one of the gradient estimators.  The five descriptors
 * differ only in the estimator. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "frond/ct.h"
#include "tri.h"

typedef struct ct_state {
  const frond_scheme *self;
  const frond_gradient_estimator *est;
  /* options */
  int neighbors, per_patch_c, reduced;
  frond_index global_c_max;
  /* the fit */
  frond__tri tri;
  frond_ct *ct;
  frond_rbf *global; /* ct-rbf-global with extrapolation: its RBF, for outside */
} ct_state;

static frond_status ct_create(const frond_scheme *s, void **state, frond_error *err)
{
  ct_state *c = calloc(1, sizeof *c);
  if (!c) return frond__fail(err, FROND_ERR_NOMEM, "out of memory");
  c->est = frond_gradient_by_name(s->variant);
  if (!c->est) {
    free(c);
    return frond__fail(err, FROND_ERR_UNKNOWN_NAME, "no estimator '%s'", (const char *)s->variant);
  }
  c->self = s;
  c->global_c_max = 1000;
  *state = c;
  return FROND_OK;
}

static void ct_clear(void *state)
{
  ct_state *c = state;
  frond_ct_destroy(&c->ct);
  frond_rbf_destroy(&c->global);
  frond__tri_clear(&c->tri);
}

static void ct_destroy(void *state)
{
  if (!state) return;
  ct_clear(state);
  free(state);
}

static frond_status ct_set_option(void *state, const char *key, const char *value,
                                  frond_error *err)
{
  ct_state *c = state;
  if (!strcmp(key, "element")) {
    if (strcmp(value, "full") && strcmp(value, "reduced"))
      return frond__fail(err, FROND_ERR_INVALID, "element must be full or reduced, got '%s'",
                         value);
    c->reduced = value[0] == 'r';
    return FROND_OK;
  }
  if (!strcmp(key, "local.per_patch_c")) {
    if (!frond__parse_flag(value, &c->per_patch_c))
      return frond__fail(err, FROND_ERR_INVALID, "%s must be 0 or 1, got '%s'", key, value);
    return FROND_OK;
  }
  char *end;
  if (!strcmp(key, "local.global_c_max")) {
    long long k = strtoll(value, &end, 10);
    if (*value == '\0' || *end != '\0' || k < 0)
      return frond__fail(err, FROND_ERR_INVALID,
                         "local.global_c_max must be an integer >= 0, got '%s'", value);
    c->global_c_max = (frond_index)k;
    return FROND_OK;
  }
  /* local.neighbors */
  long k = strtol(value, &end, 10);
  if (*value == '\0' || *end != '\0' || k < 1 || k > 64)
    return frond__fail(err, FROND_ERR_INVALID, "local.neighbors must be 1..64, got '%s'", value);
  c->neighbors = (int)k;
  return FROND_OK;
}

static frond_status ct_fit(void *state, const frond__fit_input *in, double *c_out,
                           frond_error *err)
{
  ct_state *c = state;
  const frond_mesh *mesh = in->mesh;
  const frond_solver *sv = frond_rbf_settings_solver(in->set);
  if (c->est == frond_gradient_rbf_local &&
      (!(sv->flags & FROND_SOLVER_DENSE) || (sv->flags & FROND_SOLVER_DISTRIBUTED)))
    return frond__fail(err, FROND_ERR_UNSUPPORTED,
                       "scheme %s solves small dense patch systems, which solver %s does not "
                       "take: use --scheme rbf or ct-rbf-global with it",
                       c->self->name, sv->name);
  c->tri.ext_kernel = frond_rbf_settings_kernel(in->set);
  frond_status st = frond__tri_setup(&c->tri, in, err);
  if (st < 0) return st;
  /* linear precision by default: the RBF estimators' MQ (minimum degree 0)
   * is augmented with a linear polynomial unless a degree was asked for */
  frond_rbf_settings set = *in->set;
  if (set.degree == FROND_DEGREE_DEFAULT && frond_rbf_settings_kernel(&set)->min_degree < 1)
    set.degree = 1;
  frond_gradient_problem p;
  frond_gradient_problem_init(&p);
  p.mesh = mesh;
  p.f = in->f;
  p.rbf = &set;
  p.neighbors = c->neighbors;
  p.per_patch_c = c->per_patch_c;
  p.global_c_max = c->global_c_max;
  p.user_grad = in->user_grad;
  p.user_mid = in->user_mid;
  double c_used = NAN;
  p.c_used = &c_used;
  /* ct-rbf-global with extrapolation keeps its global RBF for outside */
  frond_rbf **keep = in->extrapolate && c->est == frond_gradient_rbf_global ? &c->global : NULL;
  p.keep_rbf = keep;
  frond_index n = frond_mesh_npoints(mesh), nt = frond_mesh_ntriangles(mesh);
  double *grad = frond__malloc_array(2 * n, sizeof(double));
  int with_mid = !c->reduced && (c->est->gives_midpoints || p.user_mid != NULL);
  double *mid = with_mid ? frond__malloc_array(6 * nt, sizeof(double)) : NULL;
  if (!grad || (with_mid && !mid)) {
    free(grad);
    free(mid);
    return frond__fail(err, FROND_ERR_NOMEM, "out of memory");
  }
  frond_status warn = c->est->estimate(&p, grad, mid, err);
  char note[FROND_MESSAGE_MAX] = "";
  if (warn > 0) snprintf(note, sizeof note, "%s", err->message);
  if (warn >= 0) st = frond_ct_create(&c->ct, mesh, in->f, grad, mid, err);
  free(grad);
  free(mid);
  if (warn < 0) return warn;
  if (st < 0) return st;
  *c_out = c_used;
  c->tri.ext_c = c_used;
  c->tri.global = c->global;
  if (warn > 0) frond__fail(err, warn, "%s", note);
  return warn;
}

static frond_status ct_inside(const void *state, const double *p, double *v)
{
  const ct_state *c = state;
  return frond_ct_eval(c->ct, c->tri.loc, 1, p, v, NULL, NULL);
}

static frond_status ct_eval(const void *state, frond_index m, const double *q, double *val,
                            double *grad, double *lap)
{
  (void)lap;
  const ct_state *c = state;
  frond_status st = frond_ct_eval(c->ct, c->tri.loc, m, q, val, grad, NULL);
  if (st < 0 || !c->tri.extrapolate) return st;
  return frond__tri_extrapolate(&c->tri, m, q, val, grad, ct_inside, c);
}

static const char *const ct_options[] = {"element", NULL};
static const char *const ct_local_options[] = {"element", "local.neighbors", "local.per_patch_c",
                                               "local.global_c_max", NULL};

#define CT_SCHEME(id, scheme_name, text, extra_flags, option_keys, estimator) \
  const frond_scheme frond__scheme_##id = {                                  \
      .name = scheme_name,                                                   \
      .description = text,                                                   \
      .flags = FROND_SCHEME_TRIANGULATED | FROND_SCHEME_GRADIENTS |          \
               FROND_SCHEME_BOUNDED | (extra_flags),                         \
      .options = option_keys,                                                \
      .variant = estimator,                                                  \
      .create = ct_create,                                                   \
      .destroy = ct_destroy,                                                 \
      .clear = ct_clear,                                                     \
      .set_option = ct_set_option,                                           \
      .fit = ct_fit,                                                         \
      .eval = ct_eval,                                                       \
  };                                                                         \
  const frond_scheme *const frond_scheme_##id = &frond__scheme_##id

CT_SCHEME(ct_rbf_local, "ct-rbf-local",
          "Clough-Tocher with local RBF gradients (the seed's local hybrid)",
          FROND_SCHEME_FITS_RBF, ct_local_options, "rbf-local");
CT_SCHEME(ct_rbf_global, "ct-rbf-global",
          "Clough-Tocher with global RBF gradients (the seed's global hybrid)",
          FROND_SCHEME_FITS_RBF, ct_options, "rbf-global");
CT_SCHEME(ct_nielson, "ct-nielson",
          "Clough-Tocher with Nielson's minimum-norm-network gradients (scipy's estimate)", 0,
          ct_options, "nielson");
CT_SCHEME(ct_lsq, "ct-lsq", "Clough-Tocher with local quadratic least-squares gradients", 0,
          ct_options, "lsq");
CT_SCHEME(ct_user, "ct-user", "Clough-Tocher with gradients given by the caller",
          FROND_SCHEME_USER_GRADIENTS, ct_options, "user");
