/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The density strategy: the support radius of a compactly supported kernel
 * chosen so that a support holds about k sites.  c is the median, over up
 * to DENSITY_SAMPLES sites spread through the input order, of the distance
 * to the k-th nearest other site: the median keeps a few isolated or
 * clustered sites from setting the scale, and sampling keeps the cost
 * O(n + samples k^2) at any n. */
#include <math.h>
#include <stdlib.h>

#include "../core/internal.h"
#include "../neighbor/grid.h"
#include "shape_impl.h"

enum { DENSITY_SAMPLES = 2000, DENSITY_DEFAULT = 100 };

static frond_status density_choose(const frond_shape_problem *p, frond_shape_result *res,
                                   frond_error *err)
{
  frond_rbf_settings scratch;
  const frond_rbf_settings *rbf = frond__shape_settings(p, &scratch);
  int k = rbf->shape_opts.density_sites > 0 ? rbf->shape_opts.density_sites : DENSITY_DEFAULT;
  if (k >= FROND__KNN_MAX)
    return frond__fail(err, FROND_ERR_INVALID, "density: density.sites must be below %d, got %d",
                       FROND__KNN_MAX, k);
  /* the site itself comes first: its k-th other neighbour is number k + 1 */
  int want = k + 1 < p->n ? k + 1 : (int)p->n;
  /* in the unit box, where squared distances neither underflow nor overflow */
  double b[4];
  frond__bbox(p->n, p->xy, b);
  double ox = 0.5 * (b[0] + b[1]), oy = 0.5 * (b[2] + b[3]);
  double sc = 0.5 * fmax(b[1] - b[0], b[3] - b[2]);
  if (!(sc > 0) || !isfinite(sc)) sc = 1;
  double *u = frond__malloc_array(2 * p->n, sizeof(double));
  if (!u) return frond__fail(err, FROND_ERR_NOMEM, "density: out of memory");
  for (frond_index i = 0; i < p->n; i++) {
    u[2 * i] = (p->xy[2 * i] - ox) / sc;
    u[2 * i + 1] = (p->xy[2 * i + 1] - oy) / sc;
  }
  frond__grid *g = NULL;
  frond_status st = frond__grid_create(&g, p->n, u, 0, err);
  if (st < 0) {
    free(u);
    return st;
  }
  frond_index m = p->n < DENSITY_SAMPLES ? p->n : DENSITY_SAMPLES;
  double *d = frond__malloc_array(m, sizeof(double));
  if (!d) {
    frond__grid_destroy(&g);
    free(u);
    return frond__fail(err, FROND_ERR_NOMEM, "density: out of memory");
  }
  int nomem = 0;
#pragma omp parallel reduction(| : nomem) if (m > 256)
  {
    frond_index *idx = frond__malloc_array(want, sizeof(frond_index));
    double *d2 = frond__malloc_array(want, sizeof(double));
    if (!idx || !d2) nomem = 1;
#pragma omp for schedule(static)
    for (frond_index s = 0; s < m; s++) {
      if (!idx || !d2) continue;
      frond_index i = (frond_index)((double)s * (double)p->n / (double)m);
      int got = frond__grid_knn(g, u[2 * i], u[2 * i + 1], want, idx, d2);
      d[s] = got > 0 ? sqrt(d2[got - 1]) : 0;
    }
    free(idx);
    free(d2);
  }
  frond__grid_destroy(&g);
  free(u);
  double c = nomem ? NAN : sc * frond__median(d, m);
  free(d);
  if (nomem) return frond__fail(err, FROND_ERR_NOMEM, "density: out of memory");
  if (!(c > 0))
    return frond__fail(err, FROND_ERR_DUPLICATE,
                       "density: the sites' %d nearest neighbours coincide with them", k);
  res->c = c;
  return FROND_OK;
}

const frond_shape frond__shape_density_desc = {
    .name = "density",
    .description = "c such that a support holds about density.sites (100) sites: the median "
                   "distance to the k-th nearest site",
    .needs_values = 0,
    .choose = density_choose,
};
