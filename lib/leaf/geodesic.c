/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* A first flattening of a scan that is not a height field: distances along
 * the surface (shortest paths in the graph of each point's nearest
 * neighbours in space), and landmark classical scaling of them to the
 * plane (de Silva and Tenenbaum's landmark Isomap).  Distances along a
 * rolled or curled leaf are the distances in its unrolled blade, so the
 * embedding is close to isometric for the near-developable surfaces of
 * leaves; flatten.c refines it. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/blas.h"
#include "leaf_impl.h"

enum { GRAPH_K = 10, LANDMARKS = 48 };

/* ---- the neighbour graph ------------------------------------------------------ */

/* Each point linked to its GRAPH_K nearest in space, links made symmetric:
 * CSR adjacency (ptr n + 1, adj and len ptr[n]). */
typedef struct graph {
  frond_index n, *ptr, *adj;
  double *len;
} graph;

static void graph_free(graph *g) { free(g->ptr), free(g->adj), free(g->len); }

static frond_status graph_build(const frond__kdtree *t, frond_index n, const double *xyz, graph *g,
                                frond_error *err)
{
  memset(g, 0, sizeof *g);
  g->n = n;
  frond_index *nb = frond__malloc_array(n * GRAPH_K, sizeof *nb);
  frond_index *deg = frond__calloc_array(n + 1, sizeof *deg);
  if (!nb || !deg) goto nomem;
#pragma omp parallel for schedule(static) if (n > 4000)
  for (frond_index i = 0; i < n; i++) {
    frond_index idx[GRAPH_K + 1];
    int m = frond__kdtree_knn(t, xyz + 3 * i, GRAPH_K + 1, idx, NULL), w = 0;
    for (int j = 0; j < m; j++)
      if (idx[j] != i && w < GRAPH_K) nb[i * GRAPH_K + w++] = idx[j];
    for (; w < GRAPH_K; w++) nb[i * GRAPH_K + w] = -1;
  }
  /* both directions of every link, duplicates removed after sorting */
  for (frond_index i = 0; i < n; i++)
    for (int j = 0; j < GRAPH_K; j++)
      if (nb[i * GRAPH_K + j] >= 0) deg[i]++, deg[nb[i * GRAPH_K + j]]++;
  g->ptr = frond__malloc_array(n + 1, sizeof *g->ptr);
  if (!g->ptr) goto nomem;
  g->ptr[0] = 0;
  for (frond_index i = 0; i < n; i++) g->ptr[i + 1] = g->ptr[i] + deg[i];
  g->adj = frond__malloc_array(g->ptr[n] > 0 ? g->ptr[n] : 1, sizeof *g->adj);
  g->len = frond__malloc_array(g->ptr[n] > 0 ? g->ptr[n] : 1, sizeof *g->len);
  if (!g->adj || !g->len) goto nomem;
  for (frond_index i = 0; i < n; i++) deg[i] = g->ptr[i];
  for (frond_index i = 0; i < n; i++)
    for (int j = 0; j < GRAPH_K; j++) {
      frond_index o = nb[i * GRAPH_K + j];
      if (o < 0) continue;
      g->adj[deg[i]++] = o;
      g->adj[deg[o]++] = i;
    }
  /* sort each list (insertion: short lists) and drop repeats */
  frond_index w = 0;
  for (frond_index i = 0; i < n; i++) {
    frond_index a = g->ptr[i], b = g->ptr[i + 1];
    for (frond_index p = a + 1; p < b; p++)
      for (frond_index q = p; q > a && g->adj[q - 1] > g->adj[q]; q--) {
        frond_index s = g->adj[q];
        g->adj[q] = g->adj[q - 1];
        g->adj[q - 1] = s;
      }
    g->ptr[i] = w;
    for (frond_index p = a; p < b; p++)
      if (p == a || g->adj[p] != g->adj[p - 1]) {
        frond_index o = g->adj[p];
        const double *u = xyz + 3 * i, *v = xyz + 3 * o;
        g->adj[w] = o;
        g->len[w++] = hypot(hypot(u[0] - v[0], u[1] - v[1]), u[2] - v[2]);
      }
  }
  g->ptr[n] = w;
  free(nb), free(deg);
  return FROND_OK;
nomem:
  free(nb), free(deg);
  graph_free(g);
  return frond__fail(err, FROND_ERR_NOMEM, "out of memory in the flattening");
}

/* ---- shortest paths ---------------------------------------------------------- */

/* Dijkstra from src over g: dist (n, INFINITY where unreached), with a
 * binary heap of (distance, point) entries, stale ones skipped. */
typedef struct heap_item {
  double d;
  frond_index i;
} heap_item;

static void heap_push(heap_item *h, frond_index *m, heap_item x)
{
  frond_index k = (*m)++;
  while (k > 0) {
    frond_index p = (k - 1) / 2;
    if (h[p].d <= x.d) break;
    h[k] = h[p];
    k = p;
  }
  h[k] = x;
}

static heap_item heap_pop(heap_item *h, frond_index *m)
{
  heap_item top = h[0], x = h[--(*m)];
  frond_index k = 0;
  for (;;) {
    frond_index c = 2 * k + 1;
    if (c >= *m) break;
    if (c + 1 < *m && h[c + 1].d < h[c].d) c++;
    if (h[c].d >= x.d) break;
    h[k] = h[c];
    k = c;
  }
  if (*m > 0) h[k] = x;
  return top;
}

static void dijkstra(const graph *g, frond_index src, double *dist, heap_item *heap)
{
  for (frond_index i = 0; i < g->n; i++) dist[i] = INFINITY;
  frond_index m = 0;
  dist[src] = 0;
  heap_push(heap, &m, (heap_item){0, src});
  while (m > 0) {
    heap_item x = heap_pop(heap, &m);
    if (x.d > dist[x.i]) continue;
    for (frond_index p = g->ptr[x.i]; p < g->ptr[x.i + 1]; p++) {
      double d = x.d + g->len[p];
      frond_index o = g->adj[p];
      if (d < dist[o]) {
        dist[o] = d;
        heap_push(heap, &m, (heap_item){d, o});
      }
    }
  }
}

/* ---- landmark scaling -------------------------------------------------------- */

frond_status frond__leaf_geodesic_embedding(const frond__kdtree *t, frond_index n,
                                            const double *xyz, double *uv,
                                            frond_index *reached, frond_error *err)
{
  *reached = 0;
  graph g;
  frond_status st = graph_build(t, n, xyz, &g, err);
  if (st != FROND_OK) return st;
  const int L = n < LANDMARKS ? (int)n : LANDMARKS;
  double *D = frond__malloc_array((frond_index)L * n, sizeof *D); /* squared, landmark-major */
  double *near = frond__malloc_array(n, sizeof *near), *dist = frond__malloc_array(n, sizeof *dist);
  heap_item *heap = frond__malloc_array(g.ptr[n] + 1, sizeof *heap);
  double *B = frond__malloc_array((frond_index)L * L, sizeof *B);
  frond_index *land = frond__malloc_array(L, sizeof *land);
  if (!D || !near || !dist || !heap || !B || !land) {
    st = frond__fail(err, FROND_ERR_NOMEM, "out of memory in the flattening");
    goto done;
  }
  /* the first landmark: the point nearest the centroid (a property of the
   * point set, not of its order); then each next one farthest along the
   * surface from those chosen */
  double c[3] = {0, 0, 0};
  for (frond_index i = 0; i < n; i++)
    for (int d = 0; d < 3; d++) c[d] += xyz[3 * i + d] / (double)n;
  frond_index first = 0;
  frond__kdtree_knn(t, c, 1, &first, NULL);
  for (frond_index i = 0; i < n; i++) near[i] = INFINITY;
  frond_index next = first;
  for (int l = 0; l < L; l++) {
    land[l] = next;
    dijkstra(&g, next, dist, heap);
    for (frond_index i = 0; i < n; i++) {
      D[(frond_index)l * n + i] = dist[i] * dist[i];
      near[i] = fmin(near[i], dist[i]);
    }
    next = -1;
    for (frond_index i = 0; i < n; i++)
      if (isfinite(near[i]) && (next < 0 || near[i] > near[next])) next = i;
  }
  for (frond_index i = 0; i < n; i++) *reached += isfinite(near[i]);
  if (*reached < n) { /* the caller says what it means */
    st = FROND_OK;
    goto done;
  }
  /* classical scaling of the landmarks: B = -1/2 J D J, its two leading
   * eigenvectors scaled by the roots of their eigenvalues */
  for (int a = 0; a < L; a++)
    for (int b = 0; b < L; b++) B[a + (frond_index)L * b] = D[(frond_index)a * n + land[b]];
  double all = 0, *cm = near; /* reuse: column means of the landmark block */
  for (int b = 0; b < L; b++) {
    cm[b] = 0;
    for (int a = 0; a < L; a++) cm[b] += B[a + (frond_index)L * b] / L;
    all += cm[b] / L;
  }
  for (int a = 0; a < L; a++)
    for (int b = 0; b < L; b++)
      B[a + (frond_index)L * b] = -0.5 * (B[a + (frond_index)L * b] - cm[a] - cm[b] + all);
  double *ev = frond__malloc_array(L, sizeof *ev), wq;
  int nL = L, info = 0, lwork = -1, liwork = -1, iwq;
  dsyevd_("V", "U", &nL, B, &nL, ev, &wq, &lwork, &iwq, &liwork, &info, 1, 1);
  lwork = (int)wq, liwork = iwq;
  double *work = frond__malloc_array(lwork > 0 ? lwork : 1, sizeof *work);
  int *iwork = frond__malloc_array(liwork > 0 ? liwork : 1, sizeof *iwork);
  if (!ev || !work || !iwork) {
    free(ev), free(work), free(iwork);
    st = frond__fail(err, FROND_ERR_NOMEM, "out of memory in the flattening");
    goto done;
  }
  dsyevd_("V", "U", &nL, B, &nL, ev, work, &lwork, iwork, &liwork, &info, 1, 1);
  free(work), free(iwork);
  if (info != 0 || L < 3 || !(ev[L - 1] > 0) || !(ev[L - 2] > 0)) {
    st = frond__fail(err, info ? FROND_ERR_LAPACK : FROND_ERR_INVALID,
                     "flattening: the distances along the scan span no plane (eigenvalues "
                     "%.3g and %.3g, LAPACK info %d)",
                     L > 1 ? ev[L - 1] : 0.0, L > 1 ? ev[L - 2] : 0.0, info);
    free(ev);
    goto done;
  }
  /* every point placed from its squared distances to the landmarks:
   * uv_k = -1/2 v_k . (D_i - cm) / sqrt(lambda_k) */
  for (int k = 0; k < 2; k++) {
    const double *v = B + (frond_index)L * (L - 1 - k), s = -0.5 / sqrt(ev[L - 1 - k]);
    for (frond_index i = 0; i < n; i++) {
      double acc = 0;
      for (int a = 0; a < L; a++) acc += v[a] * (D[(frond_index)a * n + i] - cm[a]);
      uv[2 * i + k] = s * acc;
    }
  }
  free(ev);
done:
  graph_free(&g);
  free(D), free(near), free(dist), free(heap), free(B), free(land);
  return st;
}
