/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Is a polygon simple?  Coincident vertices by sorting them, collinear (zero-area) outlines by
 * the exact orientation predicate, and pairs of edges that meet other than at a shared vertex
 * by a sweep over the edges' bounding boxes in x: only pairs whose boxes overlap are tested,
 * which for an outline is O(nv) pairs after the O(nv log nv) sort. */
#include <math.h>
#include <stdlib.h>

#include "../core/internal.h"
#include "../mesh/predicates.h"
#include "polygon_simple.h"

typedef struct vertex_key {
  double x, y;
  frond_index i;
} vertex_key;

static int cmp_vertex(const void *pa, const void *pb)
{
  const vertex_key *a = pa, *b = pb;
  if (a->x != b->x) return a->x < b->x ? -1 : 1;
  if (a->y != b->y) return a->y < b->y ? -1 : 1;
  return a->i < b->i ? -1 : a->i > b->i;
}

typedef struct edge_box {
  double xmin, xmax, ymin, ymax;
  frond_index i;
} edge_box;

static int cmp_edge(const void *pa, const void *pb)
{
  const edge_box *a = pa, *b = pb;
  if (a->xmin != b->xmin) return a->xmin < b->xmin ? -1 : 1;
  return a->i < b->i ? -1 : a->i > b->i;
}

static int sign(double v) { return (v > 0) - (v < 0); }

static const char *MSG = "polygon is not simple: ";

/* How edges i and j (i != j) of the polygon meet: 0 not at all (or only at the vertex they
 * share), else a word for the message. */
static const char *meet(frond_index nv, const double *v, frond_index i, frond_index j)
{
  frond_index i1 = (i + 1) % nv, j1 = (j + 1) % nv;
  const double *p = v + 2 * i, *p1 = v + 2 * i1, *q = v + 2 * j, *q1 = v + 2 * j1;
  if (i1 == j || j1 == i) {
    /* consecutive: a, b, c with b shared; they overlap only when c folds back along b->a */
    const double *a = i1 == j ? p : q, *b = i1 == j ? p1 : q1, *c = i1 == j ? q1 : p1;
    if (frond__orient2d(a, b, c) != 0) return 0;
    int same = a[0] != b[0] ? (c[0] > b[0]) == (a[0] > b[0]) : (c[1] > b[1]) == (a[1] > b[1]);
    return same ? "overlap (the outline folds back)" : 0;
  }
  int o1 = sign(frond__orient2d(p, p1, q)), o2 = sign(frond__orient2d(p, p1, q1));
  int o3 = sign(frond__orient2d(q, q1, p)), o4 = sign(frond__orient2d(q, q1, p1));
  if (o1 == 0 && o2 == 0) {
    /* collinear: the caller's box test already found the projections overlapping */
    return "overlap";
  }
  if (o1 * o2 > 0 || o3 * o4 > 0) return 0;
  if (o1 && o2 && o3 && o4) return "cross";
  return "touch";
}

frond_status frond__polygon_check_simple(frond_index nv, const double *v, frond_error *err)
{
  for (frond_index i = 0; i < nv; i++) {
    frond_index j = (i + 1) % nv;
    if (v[2 * i] == v[2 * j] && v[2 * i + 1] == v[2 * j + 1])
      return frond__fail(err, FROND_ERR_INVALID,
                         "polygon has a zero-length edge: consecutive vertices %lld and %lld "
                         "coincide",
                         (long long)(i < j ? i : j), (long long)(i < j ? j : i));
  }
  /* collinear outline: every vertex on the line through vertices 0 and 1 */
  frond_index k = 2;
  while (k < nv && frond__orient2d(v, v + 2, v + 2 * k) == 0) k++;
  if (k == nv)
    return frond__fail(err, FROND_ERR_INVALID,
                       "polygon has zero area: its %lld vertices are collinear", (long long)nv);

  vertex_key *keys = frond__malloc_array(nv, sizeof *keys);
  if (!keys) return frond__fail(err, FROND_ERR_NOMEM, "polygon: out of memory");
  for (frond_index i = 0; i < nv; i++) keys[i] = (vertex_key){v[2 * i], v[2 * i + 1], i};
  qsort(keys, (size_t)nv, sizeof *keys, cmp_vertex);
  for (frond_index t = 0; t + 1 < nv; t++)
    if (keys[t].x == keys[t + 1].x && keys[t].y == keys[t + 1].y) {
      frond_index a = keys[t].i, b = keys[t + 1].i;
      double x = keys[t].x, y = keys[t].y;
      free(keys);
      return frond__fail(err, FROND_ERR_INVALID, "%svertices %lld and %lld coincide at (%g, %g)",
                         MSG, (long long)a, (long long)b, x, y);
    }
  free(keys);

  edge_box *e = frond__malloc_array(nv, sizeof *e);
  if (!e) return frond__fail(err, FROND_ERR_NOMEM, "polygon: out of memory");
  for (frond_index i = 0; i < nv; i++) {
    frond_index j = (i + 1) % nv;
    double ax = v[2 * i], ay = v[2 * i + 1], bx = v[2 * j], by = v[2 * j + 1];
    e[i] = (edge_box){fmin(ax, bx), fmax(ax, bx), fmin(ay, by), fmax(ay, by), i};
  }
  qsort(e, (size_t)nv, sizeof *e, cmp_edge);
  for (frond_index s = 0; s < nv; s++)
    for (frond_index t = s + 1; t < nv && e[t].xmin <= e[s].xmax; t++) {
      if (e[t].ymin > e[s].ymax || e[t].ymax < e[s].ymin) continue;
      const char *how = meet(nv, v, e[s].i, e[t].i);
      if (!how) continue;
      frond_index a = e[s].i < e[t].i ? e[s].i : e[t].i, b = e[s].i < e[t].i ? e[t].i : e[s].i;
      free(e);
      return frond__fail(err, FROND_ERR_INVALID,
                         "%sedges %lld (vertices %lld-%lld) and %lld (vertices %lld-%lld) %s", MSG,
                         (long long)a, (long long)a, (long long)((a + 1) % nv), (long long)b,
                         (long long)b, (long long)((b + 1) % nv), how);
    }
  free(e);
  return FROND_OK;
}
