/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Exact k-nearest-neighbour search among points in 3-D: a balanced k-d
 * tree.  The 2-D bucket grid (grid.h) serves points spread over a plane; a
 * scan of a curled leaf is a surface in space, where a 3-D bucket grid is
 * mostly empty cells.  Written here because the C libraries at hand are
 * either approximate by default and C++ underneath (FLANN) or C++ only
 * (nanoflann, CGAL), and the tree is short.  Private to libfrond. */
#ifndef FROND_NEIGHBOR_KDTREE_H
#define FROND_NEIGHBOR_KDTREE_H

#include "frond/core.h"

typedef struct frond__kdtree frond__kdtree;

/* Index n points (3n coordinates, copied).  The copy is scaled by a power
 * of two to magnitudes near 1, so that squared distances neither underflow
 * nor overflow at any units. */
frond_status frond__kdtree_create(frond__kdtree **out, frond_index n, const double *xyz,
                                  frond_error *err);
void frond__kdtree_destroy(frond__kdtree **t);

/* The k nearest points to q, nearest first (ties by index), in idx (and
 * their squared distances, in the caller's units, in d2 when not NULL);
 * returns how many were found, min(k, n).  k <= FROND__KNN_MAX (grid.h).
 * Thread-safe. */
int frond__kdtree_knn(const frond__kdtree *t, const double q[3], int k, frond_index *idx,
                      double *d2);

#endif
