/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Geometric nested dissection for matrices whose unknowns have positions
 * and couple only within a known radius (the kernel matrices of compactly
 * supported kernels): split the sites at the median of their longer extent;
 * the sites within half the radius of the cut form a separator, since no
 * site left of that strip is within the radius of one right of it; order
 * the two halves recursively, then the separator.  Written here because a
 * graph partitioner cannot know the geometry: METIS needs about ten seconds
 * on the graph of 200,000 sites with 100 neighbours each, and the strips
 * give separators of the same size (the graph's thickness is the radius)
 * in a fraction of a second.  The strips are the separators of the
 * continuum; METIS's graph separators exploit the sites' randomness and
 * give about a quarter less fill on uniform random sites (1.15e8 against
 * 1.53e8 entries at 200,000 sites), which its ten seconds do not repay. */
#include <math.h>
#include <stdlib.h>

#include "../core/internal.h"
#include "solver_impl.h"

enum { ND_LEAF = 64 };

typedef struct nd_work {
  const double *xy;
  double half; /* half the coupling radius */
  frond_index *out, pos;
  frond_index *block, nblocks; /* block of each site in elimination order, or NULL */
  double *key;  /* scratch: coordinates for the median */
  frond_index *tmp;
} nd_work;

static void emit(nd_work *w, const frond_index *idx, frond_index m)
{
  for (frond_index t = 0; t < m; t++) {
    if (w->block) w->block[idx[t]] = w->nblocks;
    w->out[w->pos++] = idx[t];
  }
  w->nblocks++;
}

/* Order the m sites idx[] (idx is reordered in place). */
static void dissect(nd_work *w, frond_index *idx, frond_index m, int depth)
{
  if (m <= ND_LEAF || depth > 60) {
    emit(w, idx, m);
    return;
  }
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (frond_index t = 0; t < m; t++) {
    double x = w->xy[2 * idx[t]], y = w->xy[2 * idx[t] + 1];
    xmin = fmin(xmin, x), xmax = fmax(xmax, x);
    ymin = fmin(ymin, y), ymax = fmax(ymax, y);
  }
  int axis = (xmax - xmin) >= (ymax - ymin) ? 0 : 1;
  for (frond_index t = 0; t < m; t++) w->key[t] = w->xy[2 * idx[t] + axis];
  double cut = frond__nth(w->key, m, m / 2);
  /* three-way partition into left | right | separator, via scratch */
  frond_index nl = 0, nr = 0, ns = 0;
  for (frond_index t = 0; t < m; t++) {
    double v = w->xy[2 * idx[t] + axis];
    if (v < cut - w->half) idx[nl++] = idx[t];
    else if (v > cut + w->half) w->tmp[nr++] = idx[t];
    else w->tmp[m - 1 - ns++] = idx[t];
  }
  /* a separator as large as the halves: the set is no wider than the
   * support, and its block is dense anyway */
  if (ns > m / 2 || nl == 0 || nr == 0) {
    for (frond_index t = 0; t < nr; t++) idx[nl + t] = w->tmp[t];
    for (frond_index t = 0; t < ns; t++) idx[nl + nr + t] = w->tmp[m - 1 - t];
    emit(w, idx, m);
    return;
  }
  for (frond_index t = 0; t < nr; t++) idx[nl + t] = w->tmp[t];
  for (frond_index t = 0; t < ns; t++) idx[nl + nr + t] = w->tmp[m - 1 - t];
  dissect(w, idx, nl, depth + 1);
  dissect(w, idx + nl, nr, depth + 1);
  emit(w, idx + nl + nr, ns);
}

frond_status frond__geometric_nd(frond_index n, const double *xy, double radius, frond_index *perm,
                                 frond_index *block, frond_error *err)
{
  if (n < 1 || !xy || !perm || !(radius > 0) || !isfinite(radius))
    return frond__fail(err, FROND_ERR_INVALID, "geometric ordering: needs sites and a radius");
  nd_work w = {xy, 0.5 * radius, perm, 0, block, 0, frond__malloc_array(n, sizeof(double)),
               frond__malloc_array(n, sizeof(frond_index))};
  frond_index *idx = frond__malloc_array(n, sizeof(frond_index));
  if (!w.key || !w.tmp || !idx) {
    free(w.key);
    free(w.tmp);
    free(idx);
    return frond__fail(err, FROND_ERR_NOMEM, "geometric ordering: out of memory");
  }
  for (frond_index i = 0; i < n; i++) idx[i] = i;
  dissect(&w, idx, n, 0);
  free(w.key);
  free(w.tmp);
  free(idx);
  return FROND_OK;
}
