/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The leaf's outline: the convex hull or a concave outline of the scan in
 * its plane, as a loop of scan points. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "frond/mesh.h"
#include "leaf_impl.h"
#include "../mesh/predicates.h"

int frond__point_in_polygon(frond_index n, const double *poly, double x, double y)
{
  int in = 0;
  for (frond_index i = 0, j = n - 1; i < n; j = i++) {
    double xi = poly[2 * i], yi = poly[2 * i + 1], xj = poly[2 * j], yj = poly[2 * j + 1];
    if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) in = !in;
  }
  return in;
}

typedef struct keyed {
  double u, v;
  frond_index i;
} keyed;

static int cmp_keyed(const void *a, const void *b)
{
  const keyed *p = a, *q = b;
  if (p->u != q->u) return p->u < q->u ? -1 : 1;
  if (p->v != q->v) return p->v < q->v ? -1 : 1;
  return p->i < q->i ? -1 : p->i > q->i;
}

/* Sites with distinct uv: rep[i] is the index in the unique list of point
 * i's site; returns the count, xy filled with the unique sites. */
static frond_index unique_sites(frond_index n, const double *uvw, frond_index *rep, double *xy,
                                frond_index *first)
{
  keyed *k = frond__malloc_array(n, sizeof *k);
  if (!k) return -1;
  for (frond_index i = 0; i < n; i++) k[i] = (keyed){uvw[3 * i], uvw[3 * i + 1], i};
  qsort(k, (size_t)n, sizeof *k, cmp_keyed);
  frond_index m = 0;
  for (frond_index s = 0; s < n; s++) {
    if (s == 0 || k[s].u != k[s - 1].u || k[s].v != k[s - 1].v) {
      xy[2 * m] = k[s].u;
      xy[2 * m + 1] = k[s].v;
      first[m] = k[s].i;
      m++;
    }
    rep[k[s].i] = m - 1;
  }
  free(k);
  return m;
}

/* A max-heap of boundary edges keyed by length. */
typedef struct edge_item {
  double len;
  frond_index t;
  int k;
} edge_item;

static void heap_push(edge_item *h, frond_index *n, edge_item e)
{
  frond_index i = (*n)++;
  while (i > 0) {
    frond_index p = (i - 1) / 2;
    if (h[p].len >= e.len) break;
    h[i] = h[p];
    i = p;
  }
  h[i] = e;
}

static edge_item heap_pop(edge_item *h, frond_index *n)
{
  edge_item top = h[0], last = h[--(*n)];
  frond_index i = 0;
  for (;;) {
    frond_index c = 2 * i + 1;
    if (c >= *n) break;
    if (c + 1 < *n && h[c + 1].len > h[c].len) c++;
    if (h[c].len <= last.len) break;
    h[i] = h[c];
    i = c;
  }
  if (*n > 0) h[i] = last;
  return top;
}

frond_status frond__leaf_outline(frond_index n, const double *uvw, double alpha,
                                 frond_index *nloop, frond_index **loop, unsigned char *inside,
                                 frond_error *err)
{
  *nloop = 0;
  *loop = NULL;
  frond_status st = FROND_ERR_NOMEM;
  frond_mesh *mesh = NULL;
  frond_index *rep = frond__malloc_array(n, sizeof *rep), *first = frond__malloc_array(n, sizeof *first);
  double *xy = frond__malloc_array(2 * n, sizeof *xy);
  unsigned char *alive = NULL, *onb = NULL;
  edge_item *heap = NULL;
  frond_index *next = NULL, *out = NULL;
  if (!rep || !first || !xy) goto fail;
  frond_index m = unique_sites(n, uvw, rep, xy, first);
  if (m < 0) goto fail;
  if ((st = frond_mesh_delaunay(&mesh, m, xy, FROND_DELAUNAY_INCREMENTAL, err)) != FROND_OK) {
    frond__error_prefix(err, "outline");
    goto fail;
  }
  frond_index nt = frond_mesh_ntriangles(mesh);
  const frond_index *tri = frond_mesh_triangles(mesh), *nb = frond_mesh_neighbors(mesh);
  st = FROND_ERR_NOMEM;
  alive = malloc((size_t)nt);
  onb = calloc((size_t)m, 1);
  heap = frond__malloc_array(3 * nt + 3, sizeof *heap);
  next = frond__malloc_array(m, sizeof *next);
  if (!alive || !onb || !heap || !next) goto fail;
  memset(alive, 1, (size_t)nt);
  frond_index nheap = 0;
#define EDGE_LEN(t, k)                                                                             \
  hypot(xy[2 * tri[3 * (t) + ((k) + 1) % 3]] - xy[2 * tri[3 * (t) + ((k) + 2) % 3]],                \
        xy[2 * tri[3 * (t) + ((k) + 1) % 3] + 1] - xy[2 * tri[3 * (t) + ((k) + 2) % 3] + 1])
  for (frond_index t = 0; t < nt; t++)
    for (int k = 0; k < 3; k++)
      if (nb[3 * t + k] < 0) {
        onb[tri[3 * t + (k + 1) % 3]] = 1;
        heap_push(heap, &nheap, (edge_item){EDGE_LEN(t, k), t, k});
      }
  if (alpha > 0) {
    /* the unit: the mean spacing of the sites over their hull, sqrt(area / m) */
    double area = 0;
    for (frond_index t = 0; t < nt; t++) {
      const double *a = xy + 2 * tri[3 * t], *b = xy + 2 * tri[3 * t + 1], *c = xy + 2 * tri[3 * t + 2];
      area += 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
    }
    double limit = alpha * sqrt(area / (double)m);
    frond_index left = nt;
    while (nheap > 0 && heap[0].len > limit && left > 1) {
      edge_item e = heap_pop(heap, &nheap);
      frond_index t = e.t;
      if (!alive[t]) continue;
      int nbound = 0, inner[3], ninner = 0;
      for (int k = 0; k < 3; k++) {
        frond_index u = nb[3 * t + k];
        if (u < 0 || !alive[u]) nbound++;
        else inner[ninner++] = k;
      }
      if (nbound == 3) continue;
      /* the edge must still be a boundary edge of t */
      frond_index across = nb[3 * t + e.k];
      if (across >= 0 && alive[across]) continue;
      frond_index apex = tri[3 * t + e.k];
      if (nbound == 1) {
        /* removing t puts its apex on the boundary: refused when the apex
         * is there already, which would pinch the outline */
        if (onb[apex]) continue;
        onb[apex] = 1;
      } else {
        /* two boundary edges: the vertex between them leaves the leaf */
        frond_index v = tri[3 * t + inner[0]]; /* opposite the inner edge */
        onb[v] = 0;
      }
      alive[t] = 0;
      left--;
      for (int j = 0; j < ninner; j++) {
        frond_index u = nb[3 * t + inner[j]];
        for (int k = 0; k < 3; k++)
          if (nb[3 * u + k] == t) heap_push(heap, &nheap, (edge_item){EDGE_LEN(u, k), u, k});
      }
    }
  }
#undef EDGE_LEN
  /* trace the loop: each boundary edge runs from vertex k+1 to k+2 with
   * the leaf on its left */
  for (frond_index v = 0; v < m; v++) next[v] = -1;
  frond_index start = -1, nedges = 0;
  for (frond_index t = 0; t < nt; t++) {
    if (!alive[t]) continue;
    for (int k = 0; k < 3; k++) {
      frond_index u = nb[3 * t + k];
      if (u >= 0 && alive[u]) continue;
      frond_index a = tri[3 * t + (k + 1) % 3], b = tri[3 * t + (k + 2) % 3];
      next[a] = b;
      start = a;
      nedges++;
    }
  }
  st = FROND_ERR_NOMEM;
  out = frond__malloc_array(nedges + 1, sizeof *out);
  if (!out) goto fail;
  frond_index len = 0, v = start;
  do {
    out[len++] = first[v];
    v = next[v];
  } while (v >= 0 && v != start && len <= nedges);
  if (v != start || len != nedges) {
    st = frond__fail(err, FROND_ERR_INVALID, "outline: the boundary is not one simple loop");
    goto fail;
  }
  /* inside: a vertex of a kept triangle (duplicates follow their site) */
  unsigned char *site_in = onb; /* reuse */
  memset(site_in, 0, (size_t)m);
  for (frond_index t = 0; t < nt; t++)
    if (alive[t])
      for (int k = 0; k < 3; k++) site_in[tri[3 * t + k]] = 1;
  for (frond_index i = 0; i < n; i++) inside[i] = site_in[rep[i]];
  *nloop = len;
  *loop = out;
  out = NULL;
  st = FROND_OK;
fail:
  if (st == FROND_ERR_NOMEM) frond__fail(err, st, "out of memory in the outline");
  frond_mesh_destroy(&mesh);
  free(rep), free(first), free(xy), free(alive), free(onb), free(heap), free(next), free(out);
  return st;
}

/* Whether segments ab and cd cross or touch (they share no endpoint). */
static int segments_meet(const double *a, const double *b, const double *c, const double *d)
{
  double o1 = frond__orient2d(a, b, c), o2 = frond__orient2d(a, b, d);
  double o3 = frond__orient2d(c, d, a), o4 = frond__orient2d(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0)))
    return 1;
  /* collinear touching */
  const double *p[4] = {c, d, a, b}, *s0[4] = {a, a, c, c}, *s1[4] = {b, b, d, d};
  double o[4] = {o1, o2, o3, o4};
  for (int k = 0; k < 4; k++)
    if (o[k] == 0 && fmin(s0[k][0], s1[k][0]) <= p[k][0] && p[k][0] <= fmax(s0[k][0], s1[k][0]) &&
        fmin(s0[k][1], s1[k][1]) <= p[k][1] && p[k][1] <= fmax(s0[k][1], s1[k][1]))
      return 1;
  return 0;
}

frond_index frond__leaf_resample_loop(const double *uvw, frond_index nloop, frond_index *loop,
                                      double h)
{
  double perim = 0;
  for (frond_index i = 0; i < nloop; i++) {
    frond_index a = loop[i], b = loop[(i + 1) % nloop];
    perim += hypot(uvw[3 * b] - uvw[3 * a], uvw[3 * b + 1] - uvw[3 * a + 1]);
  }
  frond_index m = (frond_index)floor(perim / h + 0.5);
  if (m < 3) m = 3;
  if (m >= nloop) return nloop;
  unsigned char *pick = calloc((size_t)nloop, 1);
  frond_index *at = frond__malloc_array(nloop, sizeof *at);
  if (!pick || !at) { /* keep the whole loop: simple, only denser */
    free(pick), free(at);
    return nloop;
  }
  /* the loop vertex nearest each arc-length target k perim / m */
  frond_index i = 0;
  double s = 0, step = perim / (double)m;
  for (frond_index k = 0; k < m; k++) {
    double target = k * step;
    while (i + 1 < nloop) {
      frond_index a = loop[i], b = loop[i + 1];
      double d = hypot(uvw[3 * b] - uvw[3 * a], uvw[3 * b + 1] - uvw[3 * a + 1]);
      if (s + 0.5 * d > target) break;
      s += d;
      i++;
    }
    pick[i] = 1;
  }
  /* Chords across a thin tip can cross the other side's: where two edges
   * of the resampled loop meet, the loop vertices they skipped come back,
   * until none meet (the full loop is simple, so this ends). */
  for (int changed = 1; changed;) {
    changed = 0;
    frond_index w = 0;
    for (frond_index j = 0; j < nloop; j++)
      if (pick[j]) at[w++] = j;
    for (frond_index e = 0; e < w && !changed; e++)
      for (frond_index f = e + 2; f < w && !changed; f++) {
        if (e == 0 && f == w - 1) continue; /* neighbours through the start */
        frond_index e1 = (e + 1) % w, f1 = (f + 1) % w;
        const double *pa = uvw + 3 * loop[at[e]], *pb = uvw + 3 * loop[at[e1]];
        const double *pc = uvw + 3 * loop[at[f]], *pd = uvw + 3 * loop[at[f1]];
        if (!segments_meet(pa, pb, pc, pd)) continue;
        for (frond_index j = at[e]; j != at[e1]; j = (j + 1) % nloop) pick[j] = 1;
        for (frond_index j = at[f]; j != at[f1]; j = (j + 1) % nloop) pick[j] = 1;
        changed = 1;
      }
  }
  frond_index w = 0;
  for (frond_index j = 0; j < nloop; j++)
    if (pick[j]) loop[w++] = loop[j];
  free(pick), free(at);
  return w;
}

/* The outline runs through the outermost scan points, and the blade's edge
 * lies beyond them: on a lattice of spacing s whose rows run along the
 * edge at a random offset, by s / 2 on average.  At each outline vertex the
 * spacing of the rows inward is the least distance inward (along the
 * outline's inward normal there) to one of its 12 nearest points within 60
 * degrees of that normal: s for a lattice's row, s / sqrt(2) across its
 * diagonal, the across-line or along-line spacing of a line scanner as the
 * edge runs.  The gap is half its mean along the outline (weighted by the
 * outline's length at each vertex). */
double frond__leaf_margin_gap(const frond__grid *g, const double *uvw, frond_index nloop,
                              const frond_index *loop)
{
  enum { K = 12 };
  double sum = 0, wsum = 0;
  for (frond_index i = 0; i < nloop; i++) {
    const double *a = uvw + 3 * loop[(i + nloop - 1) % nloop], *v = uvw + 3 * loop[i];
    const double *b = uvw + 3 * loop[(i + 1) % nloop];
    double t[2] = {b[0] - a[0], b[1] - a[1]}, tl = hypot(t[0], t[1]);
    if (!(tl > 0)) continue;
    double nrm[2] = {-t[1] / tl, t[0] / tl}; /* left of a counter-clockwise loop: inward */
    frond_index idx[K];
    int m = frond__grid_knn(g, v[0], v[1], K, idx, NULL);
    double best = INFINITY;
    for (int j = 0; j < m; j++) {
      const double *p = uvw + 3 * idx[j];
      double d[2] = {p[0] - v[0], p[1] - v[1]}, c = d[0] * nrm[0] + d[1] * nrm[1];
      if (c > 0.5 * hypot(d[0], d[1])) best = fmin(best, c);
    }
    if (!isfinite(best)) continue;
    double w = 0.5 * (hypot(v[0] - a[0], v[1] - a[1]) + hypot(b[0] - v[0], b[1] - v[1]));
    sum += w * best, wsum += w;
  }
  return wsum > 0 ? 0.5 * sum / wsum : 0;
}
