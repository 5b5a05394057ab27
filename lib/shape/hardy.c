/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Hardy's shape parameter c = 0.815 d, d the mean nearest-neighbour
 * distance, with the nearest neighbours from the shared bucket-grid index:
 * O(n) expected for reasonably spread sites. */
#include <math.h>
#include <stdlib.h>

#include "../core/internal.h"
#include "../neighbor/grid.h"
#include "shape_impl.h"

frond_status frond_mean_nearest_distance(frond_index n, const double *xy, double *mean,
                                         frond_error *err)
{
  if (!xy || !mean) return frond__fail(err, FROND_ERR_INVALID, "mean_nearest_distance: NULL");
  if (n < 2) return frond__fail(err, FROND_ERR_TOO_FEW, "nearest neighbours need 2 sites");
  /* in the unit box, where squared distances neither underflow nor overflow */
  double b[4];
  frond__bbox(n, xy, b);
  double ox = 0.5 * (b[0] + b[1]), oy = 0.5 * (b[2] + b[3]);
  double sc = 0.5 * fmax(b[1] - b[0], b[3] - b[2]);
  if (!(sc > 0) || !isfinite(sc)) sc = 1;
  double *u = frond__malloc_array(2 * n, sizeof(double));
  if (!u) return frond__fail(err, FROND_ERR_NOMEM, "out of memory");
  for (frond_index i = 0; i < n; i++) {
    u[2 * i] = (xy[2 * i] - ox) / sc;
    u[2 * i + 1] = (xy[2 * i + 1] - oy) / sc;
  }
  frond__grid *g = NULL;
  frond_status st = frond__grid_create(&g, n, u, 0, err);
  if (st < 0) {
    free(u);
    return st;
  }
  double sum = 0;
  frond_index zero = -1;
  for (frond_index i = 0; i < n; i++) {
    /* the two nearest: the site itself and its neighbour (at distance 0
     * when the two coincide, whichever of them comes first) */
    frond_index idx[2];
    double d2[2];
    frond__grid_knn(g, u[2 * i], u[2 * i + 1], 2, idx, d2);
    double d = sqrt(d2[1]);
    if (d == 0 && zero < 0) zero = i;
    sum += d;
  }
  frond__grid_destroy(&g);
  free(u);
  if (zero >= 0)
    return frond__fail(err, FROND_ERR_DUPLICATE, "site %lld at (%g, %g) is duplicated",
                       (long long)zero, xy[2 * zero], xy[2 * zero + 1]);
  *mean = sc * sum / (double)n;
  return FROND_OK;
}

static frond_status hardy_choose(const frond_shape_problem *p, frond_shape_result *res,
                                 frond_error *err)
{
  double d;
  frond_status st = frond_mean_nearest_distance(p->n, p->xy, &d, err);
  if (st < 0) return st;
  res->c = 0.815 * d;
  return FROND_OK;
}

const frond_shape frond__shape_hardy_desc = {
    .name = "hardy",
    .description = "c = 0.815 d, d the mean nearest-neighbour distance",
    .needs_values = 0,
    .choose = hardy_choose,
};
