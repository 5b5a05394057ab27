/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Private layout of frond_mesh and helpers shared by lib/mesh; not installed. */
#ifndef FROND_MESH_IMPL_H
#define FROND_MESH_IMPL_H

#include "../core/internal.h"
#include "frond/mesh.h"

struct frond_mesh {
  frond_index n;    /* sites */
  frond_index ntri; /* triangles */
  double *xy;       /* 2n, a copy of the caller's sites */
  frond_index *tri; /* 3 ntri vertex indices, counter-clockwise */
  frond_index *nb;  /* 3 ntri: nb[3t+k] across the edge opposite vertex k, -1 on the boundary */
};

/* A mesh with a copy of xy and room for ntri triangles (tri and nb left
 * uninitialised).  FROND_ERR_NOMEM. */
frond_status frond__mesh_alloc(frond_mesh **out, frond_index n, const double *xy, frond_index ntri,
                               frond_error *err);

/* Fill m->nb from m->tri, whose triangles must already be counter-clockwise
 * and non-degenerate.  FROND_ERR_INVALID for an edge shared by more than two
 * triangles or by two triangles on the same side; FROND_ERR_NOMEM. */
frond_status frond__mesh_build_neighbors(frond_mesh *m, frond_error *err);

/* Some pair of coincident sites (i < j) among n, by sorting; 0 when there is
 * none, 1 when found, FROND_ERR_NOMEM. */
int frond__find_duplicate(frond_index n, const double *xy, frond_index *i, frond_index *j);

#ifdef FROND_HAVE_QHULL
/* The Delaunay triangulation by Qhull; the caller has checked n >= 3, finite
 * coordinates, no duplicates and not all collinear. */
frond_status frond__delaunay_qhull(frond_mesh **out, frond_index n, const double *xy,
                                   frond_error *err);
#endif

/* Locate len <= FROND__LOCATE_BATCH points q (interleaved) into tri (and
 * bary when not NULL) without threads: the start triangles of the whole batch
 * are prefetched before any walk, so their memory latencies overlap.  For
 * callers that already run in parallel (the CT evaluation). */
#define FROND__LOCATE_BATCH 16
void frond__locate_batch(const frond_locator *L, frond_index len, const double *q,
                         frond_index *tri, double *bary);

/* The vertex adjacency of m: every edge once, stored in both directions,
 * start[r]..start[r+1] indexing adj, in the numbering rank (vertex v is
 * rank[v]; NULL for the mesh's own).  Interior edges are taken from the
 * triangle of lower index.  The caller frees both arrays. */
frond_status frond__mesh_vertex_adjacency(const frond_mesh *m, const frond_index *rank,
                                          frond_index **start_out, frond_index **adj_out);

#endif
