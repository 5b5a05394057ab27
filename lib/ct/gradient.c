/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The registry of gradient estimators, problem defaults, and the "user"
 * estimator (gradients given by the caller). */
#include <math.h>
#include <string.h>

#include "../core/internal.h"
#include "gradient_impl.h"

static const frond_gradient_estimator *const gradient_registry[] = {
    &frond__gradient_rbf_local_desc, &frond__gradient_rbf_global_desc,
    &frond__gradient_nielson_desc,   &frond__gradient_lsq_desc,
    &frond__gradient_user_desc,
};
enum { GRADIENT_COUNT = sizeof gradient_registry / sizeof gradient_registry[0] };

const frond_gradient_estimator *frond_gradient_by_name(const char *name)
{
  if (!name) return NULL;
  for (int i = 0; i < GRADIENT_COUNT; i++)
    if (!strcmp(gradient_registry[i]->name, name)) return gradient_registry[i];
  return NULL;
}

const frond_gradient_estimator *frond_gradient_at(int i)
{
  return i >= 0 && i < GRADIENT_COUNT ? gradient_registry[i] : NULL;
}

void frond_gradient_problem_init(frond_gradient_problem *p)
{
  if (!p) return;
  memset(p, 0, sizeof *p);
  p->global_c_max = 1000;
}

frond_status frond__gradient_check(const frond_gradient_problem *p, const char *who,
                                   frond_error *err)
{
  if (!p || !p->mesh || !p->f)
    return frond__fail(err, FROND_ERR_INVALID, "%s: the problem needs a mesh and values", who);
  frond_index n = frond_mesh_npoints(p->mesh);
  for (frond_index i = 0; i < n; i++)
    if (!isfinite(p->f[i]))
      return frond__fail(err, FROND_ERR_INVALID, "%s: value %lld is not finite", who,
                         (long long)i);
  return FROND_OK;
}

static frond_status user_estimate(const frond_gradient_problem *p, double *grad, double *mid,
                                  frond_error *err)
{
  frond_status st = frond__gradient_check(p, "user", err);
  if (st < 0) return st;
  if (!p->user_grad)
    return frond__fail(err, FROND_ERR_INVALID, "user: no gradients were given");
  frond_index n = frond_mesh_npoints(p->mesh), nt = frond_mesh_ntriangles(p->mesh);
  for (frond_index i = 0; i < 2 * n; i++)
    if (!isfinite(p->user_grad[i]))
      return frond__fail(err, FROND_ERR_INVALID, "user: gradient of vertex %lld is not finite",
                         (long long)(i / 2));
  memcpy(grad, p->user_grad, sizeof(double) * 2 * (size_t)n);
  if (mid && p->user_mid) memcpy(mid, p->user_mid, sizeof(double) * 6 * (size_t)nt);
  return FROND_OK;
}

const frond_gradient_estimator frond__gradient_user_desc = {
    .name = "user",
    .description = "gradients given by the caller (midpoint gradients optional)",
    .gives_midpoints = 0, /* only when the caller gives them: see user_mid */
    .estimate = user_estimate,
};

const frond_gradient_estimator *const frond_gradient_rbf_global = &frond__gradient_rbf_global_desc;
const frond_gradient_estimator *const frond_gradient_rbf_local = &frond__gradient_rbf_local_desc;
const frond_gradient_estimator *const frond_gradient_nielson = &frond__gradient_nielson_desc;
const frond_gradient_estimator *const frond_gradient_lsq = &frond__gradient_lsq_desc;
const frond_gradient_estimator *const frond_gradient_user = &frond__gradient_user_desc;

void frond__for_each_edge(const frond_mesh *m, frond__edge_fn fn, void *ctx)
{
  const frond_index nt = frond_mesh_ntriangles(m);
  const frond_index *nb = frond_mesh_neighbors(m);
  for (frond_index t = 0; t < nt; t++)
    for (int k = 0; k < 3; k++) {
      frond_index u = nb[3 * t + k];
      if (u >= 0 && u < t) continue; /* seen from the other side */
      int k2 = -1;
      if (u >= 0)
        for (int j = 0; j < 3; j++)
          if (nb[3 * u + j] == t) k2 = j;
      fn(ctx, t, k, u >= 0 && k2 >= 0 ? u : -1, k2);
    }
}
