/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* pu-rbf's tree: a sliding-midpoint kd-tree over the sites.  Its leaves are
 * the cells of the partition of unity (at most `leaf` sites; small where the sites are dense, large where they are sparse),
 * and every node keeps the bounding box of the patch supports below it, so
 * that the patches covering a point are found in O(log n).  Private. */
#ifndef FROND_SCHEME_PU_TREE_H
#define FROND_SCHEME_PU_TREE_H

#include <stdint.h>

#include "frond/core.h"

#define FROND__PU_DEPTH_MAX 400

typedef struct frond__pu_node {
  double sup[4];        /* the patch supports below: x0, x1, y0, y1 */
  double split;         /* internal: the split coordinate */
  int32_t left, right;  /* internal: the children (larger indices than the node); right -1: leaf */
  int32_t dim;          /* internal: 0 splits x, 1 splits y; leaf: its patch */
  frond_index begin, end; /* the sites below, in tree order */
  /* every site below lies on the line through sites la and lb (la = lb:
   * they coincide), or la = -1 (not collinear), -2 (no sites) */
  int32_t la, lb;
} frond__pu_node;

typedef struct frond__pu_tree {
  frond_index n;
  double *xy;           /* the sites in tree order */
  frond_index *perm;    /* perm[i]: the caller's index of tree site i */
  double box[4];        /* the root cell: the sites' bounding box */
  frond__pu_node *nodes;
  int32_t nnodes, nleaves, capacity;
  int32_t *leaf_node;   /* leaf j's node */
  double *cell;         /* leaf j's cell: x0, x1, y0, y1 (4 per leaf) */
  double line_tol;      /* a site within this of a line lies on it (the box's diagonal x 1e-13) */
} frond__pu_tree;

/* Build over n sites (copied) with at most leaf sites per cell, and cells
 * split further until the disc of overlap x a cell's half-diagonal about
 * its centre holds at most kmax sites (such cells may be empty). */
frond_status frond__pu_tree_build(frond__pu_tree *t, frond_index n, const double *xy, int leaf,
                                  double overlap, int kmax, frond_error *err);
void frond__pu_tree_free(frond__pu_tree *t);

/* The k nearest sites to (x, y) (tree indices, nearest first, ties by
 * index), and their squared distances; returns how many (min(k, n)).
 * k <= FROND__PU_KNN_MAX.  Thread-safe. */
#define FROND__PU_KNN_MAX 256
int frond__pu_tree_knn(const frond__pu_tree *t, double x, double y, int k, frond_index *idx,
                       double *d2);

/* The sites at distance <= r from (x, y), in tree order, up to cap of
 * them (idx and d2 may be NULL when cap is 0); returns how many there are. */
frond_index frond__pu_tree_radius(const frond__pu_tree *t, double x, double y, double r,
                                  frond_index cap, frond_index *idx, double *d2);

/* 1 when site p lies on the line through sites a and b (tree indices;
 * a = b: p coincides with it), to the tree's line_tol. */
int frond__pu_tree_on_line(const frond__pu_tree *t, frond_index a, frond_index b, frond_index p);

/* Two of the k >= 1 sites s[] (tree indices) about as far apart as any two
 * (the farthest from the farthest from s[0]): the line through them is the
 * one the sites lie on, when they lie on one. */
void frond__pu_tree_span(const frond__pu_tree *t, const frond_index *s, int k, frond_index *la,
                         frond_index *lb);

/* When every one of the k sites s[] (tree indices) lies on one line, the
 * two farthest apart in *la, *lb (equal when they all coincide) and 1;
 * else -1 in both and 0. */
int frond__pu_tree_line_of(const frond__pu_tree *t, const frond_index *s, int k, int32_t *la,
                           int32_t *lb);

/* The site nearest to (x, y) that is off the line through sites a and b
 * (a != b), or -1 when every site is on it.  Subtrees wholly on the line
 * are skipped, so that a long collinear row costs O(log n), not its
 * length.  Thread-safe. */
frond_index frond__pu_tree_off_line(const frond__pu_tree *t, double x, double y, frond_index a,
                                    frond_index b);

/* After the patches are set, each node's support box from its leaves':
 * sup of leaf j's node must be set first. */
void frond__pu_tree_supports(frond__pu_tree *t);

/* Call visit(ctx, j) for each leaf j whose node's support box holds (x, y). */
void frond__pu_tree_cover(const frond__pu_tree *t, double x, double y,
                          void (*visit)(void *ctx, int32_t leaf), void *ctx);

#endif
