/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The k nearest sites found so far by a tree search, sorted by squared
 * distance and then by index (so that ties come out the same whatever the
 * tree's shape): what the partition-of-unity tree (lib/scheme/pu_tree.c)
 * and the 3-D k-d tree (kdtree.c) share.  Private to libfrond. */
#ifndef FROND_NEIGHBOR_KNN_LIST_H
#define FROND_NEIGHBOR_KNN_LIST_H

#include <math.h>

#include "frond/core.h"

typedef struct frond__knn_list {
  int k, len;       /* capacity (k >= 1) and how many are held */
  frond_index *idx; /* k slots */
  double *d2;       /* k slots */
} frond__knn_list;

/* The worst distance held, once the list is full (INFINITY before). */
static inline double frond__knn_bound(const frond__knn_list *h)
{
  return h->len == h->k ? h->d2[h->len - 1] : INFINITY;
}

/* Insert site i at squared distance d if it is among the k nearest. */
static inline void frond__knn_offer(frond__knn_list *h, frond_index i, double d)
{
  if (h->len == h->k && (d > h->d2[h->len - 1] || (d == h->d2[h->len - 1] && i > h->idx[h->len - 1])))
    return;
  int j = h->len < h->k ? h->len++ : h->k - 1;
  while (j > 0 && (h->d2[j - 1] > d || (h->d2[j - 1] == d && h->idx[j - 1] > i))) {
    h->d2[j] = h->d2[j - 1];
    h->idx[j] = h->idx[j - 1];
    j--;
  }
  h->d2[j] = d;
  h->idx[j] = i;
}

#endif
