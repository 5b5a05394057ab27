/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The mesh object: construction from a caller's triangles, neighbours,
 * accessors and the structural / Delaunay check. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mesh_impl.h"
#include "predicates.h"

frond_status frond__mesh_alloc(frond_mesh **out, frond_index n, const double *xy, frond_index ntri,
                               frond_error *err)
{
  frond_mesh *m = calloc(1, sizeof *m);
  if (!m) return frond__fail(err, FROND_ERR_NOMEM, "out of memory creating a mesh");
  m->n = n;
  m->ntri = ntri;
  m->xy = frond__malloc_array(2 * n, sizeof *m->xy);
  m->tri = frond__malloc_array(3 * ntri, sizeof *m->tri);
  m->nb = frond__malloc_array(3 * ntri, sizeof *m->nb);
  if (!m->xy || !m->tri || !m->nb) {
    frond_mesh_destroy(&m);
    return frond__fail(err, FROND_ERR_NOMEM, "out of memory for a mesh of %lld triangles",
                       (long long)ntri);
  }
  memcpy(m->xy, xy, sizeof *m->xy * 2 * (size_t)n);
  *out = m;
  return FROND_OK;
}

void frond_mesh_destroy(frond_mesh **m)
{
  if (!m || !*m) return;
  free((*m)->xy);
  free((*m)->tri);
  free((*m)->nb);
  free(*m);
  *m = NULL;
}

frond_index frond_mesh_npoints(const frond_mesh *m) { return m ? m->n : 0; }
frond_index frond_mesh_ntriangles(const frond_mesh *m) { return m ? m->ntri : 0; }
const double *frond_mesh_xy(const frond_mesh *m) { return m ? m->xy : NULL; }
const frond_index *frond_mesh_triangles(const frond_mesh *m) { return m ? m->tri : NULL; }
const frond_index *frond_mesh_neighbors(const frond_mesh *m) { return m ? m->nb : NULL; }

/* Vertex -> incident triangles in compressed rows: list[start[v] .. start[v+1]). */
static frond_status vertex_triangles(const frond_mesh *m, frond_index **start_out,
                                     frond_index **list_out)
{
  frond_index n = m->n, nt = m->ntri;
  frond_index *start = frond__calloc_array(n + 1, sizeof *start);
  frond_index *list = frond__malloc_array(3 * nt, sizeof *list);
  if (!start || !list) {
    free(start);
    free(list);
    return FROND_ERR_NOMEM;
  }
  for (frond_index i = 0; i < 3 * nt; i++) start[m->tri[i] + 1]++;
  for (frond_index v = 0; v < n; v++) start[v + 1] += start[v];
  /* fill advancing each row's start, then shift the starts back by one row */
  for (frond_index i = 0; i < 3 * nt; i++) list[start[m->tri[i]]++] = i / 3;
  for (frond_index v = n; v > 0; v--) start[v] = start[v - 1];
  start[0] = 0;
  *start_out = start;
  *list_out = list;
  return FROND_OK;
}

frond_status frond__mesh_build_neighbors(frond_mesh *m, frond_error *err)
{
  frond_index *start, *list;
  if (vertex_triangles(m, &start, &list) != FROND_OK)
    return frond__fail(err, FROND_ERR_NOMEM, "out of memory finding triangle neighbours");
  const frond_index *tri = m->tri;
  frond_index *nb = m->nb;
  for (frond_index i = 0; i < 3 * m->ntri; i++) nb[i] = -2; /* not yet known */
  frond_status st = FROND_OK;
  for (frond_index t = 0; t < m->ntri && st == FROND_OK; t++) {
    for (int k = 0; k < 3; k++) {
      if (nb[3 * t + k] != -2) continue;
      frond_index a = tri[3 * t + (k + 1) % 3], b = tri[3 * t + (k + 2) % 3];
      frond_index other = -1, same = -1;
      int count = 0, kother = 0;
      /* the triangles of a that also hold b share the edge a-b */
      for (frond_index r = start[a]; r < start[a + 1]; r++) {
        frond_index u = list[r];
        if (u == t) continue;
        int ka = tri[3 * u] == a ? 0 : tri[3 * u + 1] == a ? 1 : 2;
        if (tri[3 * u + (ka + 2) % 3] == b) {
          other = u;
          kother = (ka + 1) % 3;
          count++;
        } else if (tri[3 * u + (ka + 1) % 3] == b) {
          same = u;
          count++;
        }
      }
      if (count > 1) {
        st = frond__fail(err, FROND_ERR_INVALID,
                         "edge (%lld, %lld) is shared by more than two triangles (triangle %lld)",
                         (long long)a, (long long)b, (long long)t);
        break;
      }
      if (same >= 0) {
        /* both counter-clockwise with the edge in the same direction: they lie on
         * the same side of it and overlap */
        st = frond__fail(err, FROND_ERR_INVALID,
                         "triangles %lld and %lld overlap at edge (%lld, %lld)", (long long)t,
                         (long long)same, (long long)a, (long long)b);
        break;
      }
      nb[3 * t + k] = other;
      if (other >= 0) nb[3 * other + kother] = t;
    }
  }
  free(start);
  free(list);
  return st;
}

frond_status frond_mesh_from_triangles(frond_mesh **out, frond_index n, const double *xy,
                                       frond_index ntri, const frond_index *tri,
                                       frond_error *err)
{
  if (!out) return frond__fail(err, FROND_ERR_INVALID, "frond_mesh_from_triangles: out is NULL");
  *out = NULL;
  if (n < 3 || !xy) return frond__fail(err, FROND_ERR_INVALID, "a mesh needs at least 3 sites");
  if (ntri < 1 || !tri) return frond__fail(err, FROND_ERR_INVALID, "a mesh needs triangles");
  if (n > INT64_MAX / 6 || ntri > INT64_MAX / 6)
    return frond__fail(err, FROND_ERR_RANGE, "mesh too large");
  for (frond_index i = 0; i < 2 * n; i++)
    if (!isfinite(xy[i]))
      return frond__fail(err, FROND_ERR_INVALID, "site %lld has a non-finite coordinate",
                         (long long)(i / 2));
  frond_mesh *m;
  frond_status st = frond__mesh_alloc(&m, n, xy, ntri, err);
  if (st != FROND_OK) return st;
  for (frond_index t = 0; t < ntri; t++) {
    frond_index a = tri[3 * t], b = tri[3 * t + 1], c = tri[3 * t + 2];
    if (a < 0 || a >= n || b < 0 || b >= n || c < 0 || c >= n) {
      frond_mesh_destroy(&m);
      return frond__fail(err, FROND_ERR_INVALID,
                         "triangle %lld (%lld, %lld, %lld): vertex index out of range 0..%lld",
                         (long long)t, (long long)a, (long long)b, (long long)c,
                         (long long)(n - 1));
    }
    double o = a == b || b == c || a == c ? 0.0
                                          : frond__orient2d(xy + 2 * a, xy + 2 * b, xy + 2 * c);
    if (o == 0.0) {
      frond_mesh_destroy(&m);
      return frond__fail(err, FROND_ERR_INVALID,
                         "triangle %lld (%lld, %lld, %lld) is degenerate (zero area)", (long long)t,
                         (long long)a, (long long)b, (long long)c);
    }
    m->tri[3 * t] = a;
    m->tri[3 * t + 1] = o > 0 ? b : c;
    m->tri[3 * t + 2] = o > 0 ? c : b;
  }
  st = frond__mesh_build_neighbors(m, err);
  if (st != FROND_OK) {
    frond_mesh_destroy(&m);
    return st;
  }
  *out = m;
  return FROND_OK;
}

/* ---- validation ---------------------------------------------------------- */

static frond_status validate_boundary(const frond_mesh *m, frond_error *err)
{
  frond_index n = m->n;
  frond_index *next = frond__malloc_array(n, sizeof *next);
  unsigned char *used = frond__calloc_array(n, 1);
  if (!next || !used) {
    free(next);
    free(used);
    return frond__fail(err, FROND_ERR_NOMEM, "out of memory validating a mesh");
  }
  frond_status st = FROND_OK;
  frond_index nbound = 0, first = -1;
  for (frond_index v = 0; v < n; v++) next[v] = -1;
  for (frond_index i = 0; i < 3 * m->ntri; i++) used[m->tri[i]] = 1;
  for (frond_index v = 0; v < n && st == FROND_OK; v++)
    if (!used[v])
      st = frond__fail(err, FROND_ERR_INVALID, "site %lld is not a vertex of any triangle",
                       (long long)v);
  for (frond_index t = 0; t < m->ntri && st == FROND_OK; t++)
    for (int k = 0; k < 3; k++) {
      if (m->nb[3 * t + k] >= 0) continue;
      frond_index a = m->tri[3 * t + (k + 1) % 3], b = m->tri[3 * t + (k + 2) % 3];
      if (next[a] >= 0) {
        st = frond__fail(err, FROND_ERR_INVALID,
                         "vertex %lld starts two boundary edges (triangle %lld)", (long long)a,
                         (long long)t);
        break;
      }
      next[a] = b;
      nbound++;
      first = a;
    }
  /* a Delaunay triangulation covers the convex hull: one boundary loop without
   * a reflex turn */
  for (frond_index a = 0; a < n && st == FROND_OK; a++) {
    if (next[a] < 0) continue;
    frond_index b = next[a], c = next[b];
    if (c < 0) {
      st = frond__fail(err, FROND_ERR_INVALID, "boundary edge (%lld, %lld) does not continue",
                       (long long)a, (long long)b);
    } else if (frond__orient2d(m->xy + 2 * a, m->xy + 2 * b, m->xy + 2 * c) < 0) {
      st = frond__fail(err, FROND_ERR_INVALID, "boundary is not convex at vertex %lld",
                       (long long)b);
    }
  }
  if (st == FROND_OK && first >= 0) {
    frond_index len = 0, v = first;
    do {
      v = next[v];
      len++;
    } while (v != first && len <= nbound);
    if (len != nbound)
      st = frond__fail(err, FROND_ERR_INVALID,
                       "boundary has more than one loop (%lld of %lld edges in the first)",
                       (long long)len, (long long)nbound);
  }
  free(next);
  free(used);
  return st;
}

frond_status frond_mesh_validate(const frond_mesh *m, int delaunay, frond_error *err)
{
  if (!m) return frond__fail(err, FROND_ERR_INVALID, "frond_mesh_validate: mesh is NULL");
  const frond_index *tri = m->tri, *nb = m->nb;
  const double *xy = m->xy;
  for (frond_index t = 0; t < m->ntri; t++) {
    const frond_index *v = tri + 3 * t;
    for (int k = 0; k < 3; k++)
      if (v[k] < 0 || v[k] >= m->n)
        return frond__fail(err, FROND_ERR_INVALID, "triangle %lld: vertex index %lld out of range",
                           (long long)t, (long long)v[k]);
    if (frond__orient2d(xy + 2 * v[0], xy + 2 * v[1], xy + 2 * v[2]) <= 0)
      return frond__fail(err, FROND_ERR_INVALID,
                         "triangle %lld (%lld, %lld, %lld) is not counter-clockwise", (long long)t,
                         (long long)v[0], (long long)v[1], (long long)v[2]);
  }
  for (frond_index t = 0; t < m->ntri; t++) {
    const frond_index *v = tri + 3 * t;
    for (int k = 0; k < 3; k++) {
      frond_index u = nb[3 * t + k];
      if (u == -1) continue;
      if (u < 0 || u >= m->ntri)
        return frond__fail(err, FROND_ERR_INVALID, "triangle %lld: neighbour %lld out of range",
                           (long long)t, (long long)u);
      frond_index a = v[(k + 1) % 3], b = v[(k + 2) % 3];
      const frond_index *w = tri + 3 * u;
      int j = -1;
      for (int q = 0; q < 3; q++)
        if (nb[3 * u + q] == t && w[(q + 1) % 3] == b && w[(q + 2) % 3] == a) j = q;
      if (j < 0)
        return frond__fail(err, FROND_ERR_INVALID,
                           "triangles %lld and %lld: neighbour link across edge (%lld, %lld) "
                           "is not mutual",
                           (long long)t, (long long)u, (long long)a, (long long)b);
      if (delaunay && t < u &&
          frond__incircle(xy + 2 * v[0], xy + 2 * v[1], xy + 2 * v[2], xy + 2 * w[j]) > 0)
        return frond__fail(err, FROND_ERR_INVALID,
                           "triangles %lld and %lld: edge (%lld, %lld) is not locally Delaunay",
                           (long long)t, (long long)u, (long long)a, (long long)b);
    }
  }
  return delaunay ? validate_boundary(m, err) : FROND_OK;
}

/* ---- duplicates ----------------------------------------------------------- */

typedef struct site_rec {
  double x, y;
  frond_index i;
} site_rec;

static int site_cmp(const void *pa, const void *pb)
{
  const site_rec *a = pa, *b = pb;
  if (a->x != b->x) return a->x < b->x ? -1 : 1;
  if (a->y != b->y) return a->y < b->y ? -1 : 1;
  return (a->i > b->i) - (a->i < b->i);
}

int frond__find_duplicate(frond_index n, const double *xy, frond_index *i, frond_index *j)
{
  site_rec *r = frond__malloc_array(n, sizeof *r);
  if (!r) return FROND_ERR_NOMEM;
  for (frond_index k = 0; k < n; k++) r[k] = (site_rec){xy[2 * k], xy[2 * k + 1], k};
  qsort(r, (size_t)n, sizeof *r, site_cmp);
  int found = 0;
  for (frond_index k = 0; k + 1 < n && !found; k++)
    if (r[k].x == r[k + 1].x && r[k].y == r[k + 1].y) {
      *i = r[k].i;
      *j = r[k + 1].i;
      found = 1;
    }
  free(r);
  return found;
}

frond_status frond__mesh_vertex_adjacency(const frond_mesh *m, const frond_index *rank,
                                          frond_index **start_out, frond_index **adj_out)
{
  frond_index n = frond_mesh_npoints(m), ntri = frond_mesh_ntriangles(m);
  const frond_index *tri = frond_mesh_triangles(m), *nb = frond_mesh_neighbors(m);
  frond_index *start = frond__calloc_array(n + 1, sizeof *start);
  frond_index *adj = frond__malloc_array(6 * ntri, sizeof *adj);
  frond_index *fill = frond__malloc_array(n, sizeof *fill);
  if (!start || !adj || !fill) {
    free(start);
    free(adj);
    free(fill);
    return FROND_ERR_NOMEM;
  }
#define FROND__RANK(v) (rank ? rank[v] : (v))
  for (frond_index t = 0; t < ntri; t++)
    for (int k = 0; k < 3; k++)
      if (nb[3 * t + k] < 0 || nb[3 * t + k] > t) {
        start[FROND__RANK(tri[3 * t + (k + 1) % 3]) + 1]++;
        start[FROND__RANK(tri[3 * t + (k + 2) % 3]) + 1]++;
      }
  for (frond_index i = 0; i < n; i++) start[i + 1] += start[i];
  memcpy(fill, start, (size_t)n * sizeof *fill);
  for (frond_index t = 0; t < ntri; t++)
    for (int k = 0; k < 3; k++)
      if (nb[3 * t + k] < 0 || nb[3 * t + k] > t) {
        frond_index a = FROND__RANK(tri[3 * t + (k + 1) % 3]);
        frond_index b = FROND__RANK(tri[3 * t + (k + 2) % 3]);
        adj[fill[a]++] = b;
        adj[fill[b]++] = a;
      }
#undef FROND__RANK
  free(fill);
  *start_out = start;
  *adj_out = adj;
  return FROND_OK;
}
