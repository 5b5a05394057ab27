/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* A balanced k-d tree over an index permutation: the points of a node are a
 * contiguous range, split at its middle element along the axis of the
 * range's largest extent (quickselect), down to leaves of at most LEAF
 * points.  A query descends to the nearer side first and visits the other
 * only while the splitting plane is closer than the k-th distance so far. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "grid.h"
#include "kdtree.h"
#include "knn_list.h"

enum { LEAF = 8 };

struct frond__kdtree {
  frond_index n;
  int e;              /* coordinates scaled by 2^e */
  double *p;          /* 3n scaled coordinates, in tree order */
  frond_index *id;    /* n: the caller's index of each */
  unsigned char *dim; /* n: split axis of the node whose middle is here */
};

static void swap_points(frond__kdtree *t, frond_index a, frond_index b)
{
  for (int d = 0; d < 3; d++) {
    double v = t->p[3 * a + d];
    t->p[3 * a + d] = t->p[3 * b + d];
    t->p[3 * b + d] = v;
  }
  frond_index i = t->id[a];
  t->id[a] = t->id[b];
  t->id[b] = i;
}

/* Points lo..hi-1 partially ordered along axis d so that the k-th is in
 * place (Hoare partition around a median of three; iterative). */
static void select_kth(frond__kdtree *t, frond_index lo, frond_index hi, frond_index k, int d)
{
  hi--;
  while (hi > lo) {
    frond_index mid = lo + (hi - lo) / 2;
    double a = t->p[3 * lo + d], b = t->p[3 * mid + d], c = t->p[3 * hi + d];
    double pivot = a < b ? (b < c ? b : (a < c ? c : a)) : (a < c ? a : (b < c ? c : b));
    frond_index i = lo, j = hi;
    while (i <= j) {
      while (t->p[3 * i + d] < pivot) i++;
      while (t->p[3 * j + d] > pivot) j--;
      if (i <= j) swap_points(t, i++, j--);
    }
    if (k <= j) hi = j;
    else if (k >= i) lo = i;
    else return;
  }
}

static void build(frond__kdtree *t, frond_index lo, frond_index hi)
{
  /* an explicit stack of ranges: the depth is about log2(n / LEAF) */
  frond_index stack[2 * 128];
  int top = 0;
  stack[top++] = lo, stack[top++] = hi;
  while (top) {
    hi = stack[--top], lo = stack[--top];
    if (hi - lo <= LEAF) continue;
    double mn[3] = {INFINITY, INFINITY, INFINITY}, mx[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (frond_index i = lo; i < hi; i++)
      for (int d = 0; d < 3; d++) mn[d] = fmin(mn[d], t->p[3 * i + d]), mx[d] = fmax(mx[d], t->p[3 * i + d]);
    int d = 0;
    for (int a = 1; a < 3; a++)
      if (mx[a] - mn[a] > mx[d] - mn[d]) d = a;
    frond_index mid = lo + (hi - lo) / 2;
    select_kth(t, lo, hi, mid, d);
    t->dim[mid] = (unsigned char)d;
    stack[top++] = lo, stack[top++] = mid;
    stack[top++] = mid + 1, stack[top++] = hi;
  }
}

frond_status frond__kdtree_create(frond__kdtree **out, frond_index n, const double *xyz,
                                  frond_error *err)
{
  *out = NULL;
  if (n < 1 || !xyz) return frond__fail(err, FROND_ERR_INVALID, "k-d tree: no points");
  frond__kdtree *t = calloc(1, sizeof *t);
  if (!t) return frond__fail(err, FROND_ERR_NOMEM, "k-d tree: out of memory");
  t->n = n;
  t->p = frond__malloc_array(3 * n, sizeof *t->p);
  t->id = frond__malloc_array(n, sizeof *t->id);
  t->dim = frond__calloc_array(n, 1);
  if (!t->p || !t->id || !t->dim) {
    frond__kdtree_destroy(&t);
    return frond__fail(err, FROND_ERR_NOMEM, "k-d tree: out of memory");
  }
  double big = 0;
  for (frond_index i = 0; i < 3 * n; i++) big = fmax(big, fabs(xyz[i]));
  t->e = big > 0 && isfinite(big) ? -ilogb(big) : 0;
  for (frond_index i = 0; i < n; i++) {
    for (int d = 0; d < 3; d++) t->p[3 * i + d] = ldexp(xyz[3 * i + d], t->e);
    t->id[i] = i;
  }
  build(t, 0, n);
  *out = t;
  return FROND_OK;
}

void frond__kdtree_destroy(frond__kdtree **t)
{
  if (!t || !*t) return;
  free((*t)->p), free((*t)->id), free((*t)->dim);
  free(*t);
  *t = NULL;
}

static void search(const frond__kdtree *t, frond_index lo, frond_index hi, const double q[3], frond__knn_list *b)
{
  if (hi - lo <= LEAF) {
    for (frond_index i = lo; i < hi; i++) {
      const double *p = t->p + 3 * i;
      double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
      frond__knn_offer(b, t->id[i], dx * dx + dy * dy + dz * dz);
    }
    return;
  }
  frond_index mid = lo + (hi - lo) / 2;
  int d = t->dim[mid];
  const double *p = t->p + 3 * mid;
  double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
  frond__knn_offer(b, t->id[mid], dx * dx + dy * dy + dz * dz);
  double off = q[d] - p[d];
  int first_low = off < 0;
  for (int side = 0; side < 2; side++) {
    int low = side == 0 ? first_low : !first_low;
    if (side == 1 && off * off > frond__knn_bound(b)) break;
    if (low) search(t, lo, mid, q, b);
    else search(t, mid + 1, hi, q, b);
  }
}

int frond__kdtree_knn(const frond__kdtree *t, const double q[3], int k, frond_index *idx,
                      double *d2)
{
  if (k > FROND__KNN_MAX) k = FROND__KNN_MAX;
  if (k > t->n) k = (int)t->n;
  if (k < 1) return 0;
  double dist[FROND__KNN_MAX];
  double qs[3] = {ldexp(q[0], t->e), ldexp(q[1], t->e), ldexp(q[2], t->e)};
  frond__knn_list b = {k, 0, idx, dist};
  search(t, 0, t->n, qs, &b);
  if (d2)
    for (int j = 0; j < b.len; j++) d2[j] = ldexp(dist[j], -2 * t->e);
  return b.len;
}
