/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Gross outliers: points with no close neighbours in space, and points far
 * off the surface their own neighbours in space describe.  Both tests are
 * local and in 3-D, so that a margin that curls over the blade, far from
 * the leaf's reference plane but with close neighbours of its own, stays. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "leaf_impl.h"

/* median and the robust spread (1.4826 MAD) of the finite values of v */
static void median_spread(const double *v, frond_index n, double *t, double *med, double *spread)
{
  frond_index m = 0;
  for (frond_index i = 0; i < n; i++)
    if (isfinite(v[i])) t[m++] = v[i];
  *med = frond__median(t, m);
  for (frond_index i = 0; i < m; i++) t[i] = fabs(t[i] - *med);
  *spread = 1.4826 * frond__median(t, m);
}

/* ---- isolated points -------------------------------------------------------- */

/* The leaf is what its points' close neighbours hold together: points are
 * linked to those of their ISOLATION_K nearest within sigmas median
 * nearest-neighbour distances, and a linked piece of fewer than
 * min(50, 1% of the points) points (at least 5) is not part of it.  A thin
 * tip or a sparse stalk is a chain of close neighbours and stays; a stray
 * point or a small cluster of them away from the leaf goes. */
enum { ISOLATION_K = 16 };

static frond_index find_root(frond_index *parent, frond_index i)
{
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

frond_status frond__leaf_isolated(const frond__kdtree *t, frond_index n, const double *xyz,
                                  double sigmas, unsigned char *keep, frond_index *removed,
                                  frond_error *err)
{
  *removed = 0;
  if (sigmas <= 0 || n < 2) return FROND_OK;
  frond_index *nb = frond__malloc_array(n * ISOLATION_K, sizeof *nb);
  frond_index *parent = frond__malloc_array(n, sizeof *parent);
  double *dist = frond__malloc_array(n * ISOLATION_K, sizeof *dist);
  double *d1 = frond__malloc_array(n, sizeof *d1);
  if (!nb || !parent || !dist || !d1) {
    free(nb), free(parent), free(dist), free(d1);
    return frond__fail(err, FROND_ERR_NOMEM, "out of memory in the outlier test");
  }
#pragma omp parallel for schedule(static) if (n > 4000)
  for (frond_index i = 0; i < n; i++) {
    frond_index idx[ISOLATION_K + 1];
    int m = frond__kdtree_knn(t, xyz + 3 * i, ISOLATION_K + 1, idx, NULL), w = 0;
    d1[i] = INFINITY;
    for (int j = 0; j < m; j++) {
      if (idx[j] == i || w == ISOLATION_K) continue;
      const double *p = xyz + 3 * idx[j], *q = xyz + 3 * i;
      double r = hypot(hypot(p[0] - q[0], p[1] - q[1]), p[2] - q[2]);
      nb[i * ISOLATION_K + w] = idx[j];
      dist[i * ISOLATION_K + w++] = r;
      d1[i] = fmin(d1[i], r);
    }
    for (; w < ISOLATION_K; w++) nb[i * ISOLATION_K + w] = -1;
  }
  double reach = sigmas * frond__median(d1, n); /* d1 reordered: not used after */
  for (frond_index i = 0; i < n; i++) parent[i] = i;
  for (frond_index i = 0; i < n; i++)
    for (int j = 0; j < ISOLATION_K; j++) {
      frond_index o = nb[i * ISOLATION_K + j];
      if (o < 0 || !(dist[i * ISOLATION_K + j] <= reach)) continue;
      frond_index a = find_root(parent, i), b = find_root(parent, o);
      if (a != b) parent[a < b ? b : a] = a < b ? a : b;
    }
  frond_index *size = nb; /* reused: the pieces' sizes by root */
  for (frond_index i = 0; i < n; i++) size[i] = 0;
  for (frond_index i = 0; i < n; i++) size[find_root(parent, i)]++;
  double small = fmax(5.0, fmin(50.0, 0.01 * (double)n));
  for (frond_index i = 0; i < n; i++)
    if (keep[i] && (double)size[find_root(parent, i)] < small) {
      keep[i] = 0;
      (*removed)++;
    }
  free(nb), free(parent), free(dist), free(d1);
  return FROND_OK;
}

/* ---- spikes ------------------------------------------------------------------- */

frond_status frond__leaf_normal_residuals(const frond__kdtree *t, frond_index n, const double *xyz,
                                          int k, double *res, frond_error *err)
{
  if (k + 1 > LEAF_KNN_MAX) return frond__fail(err, FROND_ERR_INVALID, "noise.k too large");
  if (k < 6) return frond__fail(err, FROND_ERR_INVALID, "noise.k must be at least 6");
#pragma omp parallel for schedule(static) if (n > 4000)
  for (frond_index i = 0; i < n; i++) {
    frond_index idx[LEAF_KNN_MAX + 1], loc_id[LEAF_KNN_MAX];
    double loc[3 * LEAF_KNN_MAX];
    int nb = frond__kdtree_knn(t, xyz + 3 * i, k + 1, idx, NULL), w = 0;
    for (int j = 0; j < nb; j++) /* the point itself left out */
      if (idx[j] != i && w < k) idx[w++] = idx[j];
    double axes[9];
    if (w < 3 || frond__leaf_local_axes(w, idx, xyz, axes) != 0) {
      res[i] = NAN;
      continue;
    }
    /* the neighbours in the frame (longest axis, second, normal) at the point */
    const double *q = xyz + 3 * i;
    for (int j = 0; j < w; j++) {
      const double *p = xyz + 3 * idx[j];
      double dp[3] = {p[0] - q[0], p[1] - q[1], p[2] - q[2]};
      for (int a = 0; a < 3; a++)
        loc[3 * j + a] = axes[3 * a] * dp[0] + axes[3 * a + 1] * dp[1] + axes[3 * a + 2] * dp[2];
      loc_id[j] = j;
    }
    double v;
    frond__local_poly(loc, loc_id, w, NULL, 0, 0, &v);
    res[i] = v; /* the fit at the point minus the point's own offset, 0 */
  }
  return FROND_OK;
}

frond_status frond__leaf_spikes(frond_index n, const double *xyz, double sigmas,
                                unsigned char *keep, frond_index *removed, frond_error *err)
{
  *removed = 0;
  if (sigmas <= 0) return FROND_OK;
  frond_index m = 0;
  for (frond_index i = 0; i < n; i++) m += keep[i] != 0;
  if (m <= 50) return FROND_OK; /* too few for a local surface */
  frond_index *id = frond__malloc_array(m, sizeof *id);
  double *sub = frond__malloc_array(3 * m, sizeof *sub), *res = frond__malloc_array(m, sizeof *res);
  double *tmp = frond__malloc_array(m, sizeof *tmp);
  frond__kdtree *t = NULL;
  frond_status st = FROND_ERR_NOMEM;
  if (!id || !sub || !res || !tmp) goto done;
  m = 0;
  for (frond_index i = 0; i < n; i++)
    if (keep[i]) {
      memcpy(sub + 3 * m, xyz + 3 * i, 3 * sizeof *sub);
      id[m++] = i;
    }
  if ((st = frond__kdtree_create(&t, m, sub, err)) != FROND_OK) goto done;
  if ((st = frond__leaf_normal_residuals(t, m, sub, 30, res, err)) != FROND_OK) goto done;
  double med, spread;
  median_spread(res, m, tmp, &med, &spread);
  /* A floor for noiseless scans: their residuals are the local quadric's
   * own error, tiny inside and larger at the rim, where 8 of their robust
   * spreads would cut the rim away.  1% of the median spacing: a real spike
   * stands off by several sigmas of a real scan's noise, a tenth of the
   * spacing and more. */
  frond_index nd = 0;
  for (frond_index j = 0; j < m; j++) {
    frond_index two[2];
    if (frond__kdtree_knn(t, sub + 3 * j, 2, two, NULL) < 2) continue;
    const double *p = sub + 3 * (two[0] == j ? two[1] : two[0]), *q = sub + 3 * j;
    tmp[nd++] = hypot(hypot(p[0] - q[0], p[1] - q[1]), p[2] - q[2]);
  }
  double rs = fmax(spread, 0.01 * frond__median(tmp, nd));
  for (frond_index j = 0; j < m; j++)
    if (rs > 0 && fabs(res[j] - med) > sigmas * rs) {
      keep[id[j]] = 0;
      (*removed)++;
    }
  st = FROND_OK;
done:
  if (st == FROND_ERR_NOMEM) frond__fail(err, st, "out of memory in the outlier test");
  frond__kdtree_destroy(&t);
  free(id), free(sub), free(res), free(tmp);
  return st;
}
