/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Neighbour search over a fixed point set: a bucket grid, searched in
 * growing square rings for the k nearest sites, or over the cells a disc
 * covers for every site within a radius (the supports of compactly
 * supported kernels).  The lowest geometric module: shape strategies, RBF
 * assembly and evaluation, gradient estimators and the leaf pipeline all
 * search through it.  Private to libfrond. */
#ifndef FROND_NEIGHBOR_GRID_H
#define FROND_NEIGHBOR_GRID_H

#include "frond/core.h"

typedef struct frond__grid frond__grid;

/* Index n sites (xy must outlive the index).  cell <= 0 picks a cell size
 * for kNN queries (about two sites per cell); a radius search is fastest
 * with cells of about half the radius.  The cell count is capped near 4n
 * (larger cells for sparse sites): queries stay correct, only slower. */
frond_status frond__grid_create(frond__grid **out, frond_index n, const double *xy, double cell,
                                frond_error *err);
void frond__grid_destroy(frond__grid **g);
frond_index frond__grid_count(const frond__grid *g);

/* The k nearest sites to (x, y), nearest first, in idx[0..] (and squared
 * distances in d2 when not NULL); returns how many were found (min(k, n)).
 * k <= FROND__KNN_MAX.  Thread-safe. */
#define FROND__KNN_MAX 256
int frond__grid_knn(const frond__grid *g, double x, double y, int k, frond_index *idx, double *d2);

/* The sites at distance < r from (x, y), in grid order, written to idx (and
 * squared distances to d2 when not NULL) up to cap of them; returns how many
 * there are, which may exceed cap (cap = 0 counts only).  Thread-safe. */
frond_index frond__grid_radius(const frond__grid *g, double x, double y, double r,
                               frond_index cap, frond_index *idx, double *d2);

#endif
