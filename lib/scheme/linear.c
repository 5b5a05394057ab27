/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* linear: the piecewise linear interpolant on a triangulation. */
#include <math.h>
#include <stdlib.h>

#include "../core/internal.h"
#include "tri.h"

typedef struct linear_state {
  frond__tri tri;
} linear_state;

static frond_status linear_create(const frond_scheme *s, void **state, frond_error *err)
{
  (void)s;
  *state = calloc(1, sizeof(linear_state));
  return *state ? FROND_OK : frond__fail(err, FROND_ERR_NOMEM, "out of memory");
}

static void linear_clear(void *state) { frond__tri_clear(&((linear_state *)state)->tri); }

static void linear_destroy(void *state)
{
  if (!state) return;
  linear_clear(state);
  free(state);
}

static frond_status linear_fit(void *state, const frond__fit_input *in, double *c,
                               frond_error *err)
{
  linear_state *l = state;
  *c = NAN;
  l->tri.ext_kernel = NULL; /* MQ at Franke's c outside */
  l->tri.ext_c = 0;
  return frond__tri_setup(&l->tri, in, err);
}

/* The piecewise linear interpolant, NaN outside the triangulation. */
static frond_status linear_values(const linear_state *l, frond_index m, const double *q,
                                  double *val, double *grad)
{
  const frond_index *tri = frond_mesh_triangles(l->tri.mesh);
  const double *xy = frond_mesh_xy(l->tri.mesh), *f = l->tri.f;
#pragma omp parallel for schedule(static) if (m > 4096)
  for (frond_index i = 0; i < m; i++) {
    double b[3];
    frond_index t = frond_locate(l->tri.loc, q[2 * i], q[2 * i + 1], b);
    if (t < 0) {
      val[i] = NAN;
      if (grad) grad[2 * i] = grad[2 * i + 1] = NAN;
      continue;
    }
    const frond_index *v = tri + 3 * t;
    double f0 = f[v[0]], f1 = f[v[1]], f2 = f[v[2]];
    val[i] = b[0] * f0 + b[1] * f1 + b[2] * f2;
    if (grad) {
      /* the plane through the three vertices */
      double x0 = xy[2 * v[0]], y0 = xy[2 * v[0] + 1];
      double x1 = xy[2 * v[1]] - x0, y1 = xy[2 * v[1] + 1] - y0;
      double x2 = xy[2 * v[2]] - x0, y2 = xy[2 * v[2] + 1] - y0;
      double det = x1 * y2 - x2 * y1;
      grad[2 * i] = ((f1 - f0) * y2 - (f2 - f0) * y1) / det;
      grad[2 * i + 1] = ((f2 - f0) * x1 - (f1 - f0) * x2) / det;
    }
  }
  return FROND_OK;
}

static frond_status linear_inside(const void *state, const double *p, double *v)
{
  return linear_values(state, 1, p, v, NULL);
}

static frond_status linear_eval(const void *state, frond_index m, const double *q, double *val,
                                double *grad, double *lap)
{
  (void)lap;
  const linear_state *l = state;
  frond_status st = linear_values(l, m, q, val, grad);
  if (st < 0 || !l->tri.extrapolate) return st;
  return frond__tri_extrapolate(&l->tri, m, q, val, grad, linear_inside, l);
}

const frond_scheme frond__scheme_linear = {
    .name = "linear",
    .description = "piecewise linear on the Delaunay triangulation",
    .flags = FROND_SCHEME_TRIANGULATED | FROND_SCHEME_GRADIENTS | FROND_SCHEME_BOUNDED,
    .create = linear_create,
    .destroy = linear_destroy,
    .clear = linear_clear,
    .fit = linear_fit,
    .eval = linear_eval,
};
const frond_scheme *const frond_scheme_linear = &frond__scheme_linear;
