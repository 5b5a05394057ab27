/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Boundary nodes of a domain in the unit frame: every corner of a polygon (or square) is a
 * node, and between corners nodes are spaced evenly in arc length, m = round(L / h) pieces
 * over a stretch of length L; round a disk (or a polygon without corners) m = round(P / h)
 * pieces, at least 3.  Also the growing node list both node-generation stages fill. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "nodes_impl.h"

/* A vertex is a corner when the boundary turns there by more than this (radians, 20 deg). */
#define CORNER_TURN (20.0 * FROND__PI / 180.0)

static frond_status grow(void **p, frond_index cap, size_t size)
{
  if (cap < 0 || (size_t)cap > SIZE_MAX / size) return FROND_ERR_NOMEM;
  void *q = realloc(*p, (size_t)cap * size + 1);
  if (!q) return FROND_ERR_NOMEM;
  *p = q;
  return FROND_OK;
}

frond_status frond__node_list_reserve(frond__node_list *L, frond_index extra, frond_error *err)
{
  if (L->n + extra <= L->cap) return FROND_OK;
  frond_index cap = L->cap + L->cap / 2 + 64;
  if (cap < L->n + extra) cap = L->n + extra;
  if (grow((void **)&L->xy, 2 * cap, sizeof *L->xy) != FROND_OK)
    return frond__fail(err, FROND_ERR_NOMEM, "nodes: out of memory for %lld nodes",
                       (long long)cap);
  L->cap = cap;
  return FROND_OK;
}

void frond__node_list_free(frond__node_list *L)
{
  free(L->xy);
  free(L->normal);
  free(L->part);
  free(L->vtx);
  memset(L, 0, sizeof *L);
}

/* The outline of a square or polygon: vertex k at v[2k], nv of them, orient +1 for
 * counter-clockwise. */
typedef struct outline {
  frond_index nv;
  const double *v;
  int orient;
  int square; /* the square's corners 1 and 3 belong to the bottom and top sides */
} outline;

static void edge_normal(const outline *o, frond_index e, double n[2])
{
  frond_index f = e + 1 == o->nv ? 0 : e + 1;
  double dx = o->v[2 * f] - o->v[2 * e], dy = o->v[2 * f + 1] - o->v[2 * e + 1];
  double len = hypot(dx, dy);
  n[0] = o->orient * dy / len;
  n[1] = -o->orient * dx / len;
}

/* Turn angle at vertex k (between edge k-1 and edge k) exceeds the corner threshold. */
static int is_corner(const outline *o, frond_index k)
{
  frond_index a = k == 0 ? o->nv - 1 : k - 1, b = k + 1 == o->nv ? 0 : k + 1;
  double ux = o->v[2 * k] - o->v[2 * a], uy = o->v[2 * k + 1] - o->v[2 * a + 1];
  double wx = o->v[2 * b] - o->v[2 * k], wy = o->v[2 * b + 1] - o->v[2 * k + 1];
  return fabs(atan2(ux * wy - uy * wx, ux * wx + uy * wy)) > CORNER_TURN;
}

static frond_index pieces(double len, double h, frond_index least)
{
  double m = round(len / h);
  if (!(m >= (double)least)) return least;
  return m > 4e9 ? (frond_index)4e9 : (frond_index)m;
}

/* Record boundary node j of L at (x, y), on edge e (at vertex e when at_vertex). */
static void put_outline_node(const outline *o, frond__node_list *L, double x, double y,
                             frond_index e, int at_vertex)
{
  frond_index j = L->n++;
  L->xy[2 * j] = x;
  L->xy[2 * j + 1] = y;
  double n[2];
  edge_normal(o, e, n);
  if (at_vertex) {
    /* the bisector of the two edges' normals */
    double m[2];
    edge_normal(o, e == 0 ? o->nv - 1 : e - 1, m);
    double bx = n[0] + m[0], by = n[1] + m[1], len = hypot(bx, by);
    if (len > 1e-8) {
      n[0] = bx / len;
      n[1] = by / len;
    }
  }
  L->normal[2 * j] = n[0];
  L->normal[2 * j + 1] = n[1];
  int part = (int)e;
  if (o->square && at_vertex && (e == 1 || e == 3)) part = (int)e - 1;
  L->part[j] = part;
  L->vtx[j] = at_vertex ? e : -1;
}

/* Count (L NULL) or place the nodes of an outline.  Returns the count, -1 out of memory. */
static frond_index outline_nodes(const outline *o, double h, frond__node_list *L)
{
  frond_index nv = o->nv, count = 0;
  const double *v = o->v;
  double *len = frond__malloc_array(nv, sizeof *len);
  frond_index *corner = frond__malloc_array(nv, sizeof *corner);
  if (!len || !corner) {
    free(len);
    free(corner);
    return -1;
  }
  frond_index nc = 0;
  for (frond_index k = 0; k < nv; k++) {
    frond_index f = k + 1 == nv ? 0 : k + 1;
    len[k] = hypot(v[2 * f] - v[2 * k], v[2 * f + 1] - v[2 * k + 1]);
    if (is_corner(o, k)) corner[nc++] = k;
  }
  /* no corner: one closed stretch from vertex 0 */
  int closed = nc == 0;
  if (closed) corner[nc++] = 0;
  for (frond_index c = 0; c < nc; c++) {
    frond_index first = corner[c], last = c + 1 < nc ? corner[c + 1] : corner[0];
    /* edges first .. last-1 (cyclically); the whole loop when there is one corner */
    frond_index nedge = last > first ? last - first : last + nv - first;
    double L_len = 0;
    for (frond_index t = 0, e = first; t < nedge; t++, e = e + 1 == nv ? 0 : e + 1) L_len += len[e];
    frond_index m = pieces(L_len, h, closed ? 3 : 1);
    count += m;
    if (!L) continue;
    frond_index e = first, t_edge = 0;
    double acc = 0; /* arc length at the start of edge e */
    for (frond_index j = 0; j < m; j++) {
      double s = (double)j * L_len / (double)m;
      while (t_edge + 1 < nedge && acc + len[e] <= s) {
        acc += len[e];
        e = e + 1 == nv ? 0 : e + 1;
        t_edge++;
      }
      double u = (s - acc) / len[e];
      if (u <= 0) {
        put_outline_node(o, L, v[2 * e], v[2 * e + 1], e, 1);
      } else {
        frond_index f = e + 1 == nv ? 0 : e + 1;
        if (u > 1) u = 1;
        put_outline_node(o, L, v[2 * e] + u * (v[2 * f] - v[2 * e]),
                         v[2 * e + 1] + u * (v[2 * f + 1] - v[2 * e + 1]), e, 0);
      }
    }
  }
  free(len);
  free(corner);
  return count;
}

/* The square as a counter-clockwise outline of 4 vertices (in sq, 8 numbers). */
static outline square_outline(const frond_domain *t, double sq[8])
{
  const double c[8] = {t->x0, t->y0, t->x1, t->y0, t->x1, t->y1, t->x0, t->y1};
  memcpy(sq, c, sizeof c);
  return (outline){4, sq, 1, 1};
}

static frond_index disk_pieces(const frond_domain *t, double h)
{
  return pieces(2 * FROND__PI * t->r, h, 3);
}

frond_index frond__boundary_count(const frond_domain *t, double h)
{
  double sq[8];
  switch (t->kind) {
  case FROND__DOMAIN_SQUARE: {
    outline o = square_outline(t, sq);
    return outline_nodes(&o, h, NULL);
  }
  case FROND__DOMAIN_DISK: return disk_pieces(t, h);
  case FROND__DOMAIN_POLYGON: {
    outline o = {t->nv, t->xy, t->orient, 0};
    return outline_nodes(&o, h, NULL);
  }
  }
  return 0;
}

frond_status frond__boundary_nodes(const frond_domain *t, double h, frond__node_list *L,
                                   frond_error *err)
{
  frond_index nb = frond__boundary_count(t, h);
  if (nb < 0) return frond__fail(err, FROND_ERR_NOMEM, "nodes: out of memory");
  frond_status st = frond__node_list_reserve(L, nb, err);
  if (st != FROND_OK) return st;
  L->normal = frond__malloc_array(2 * nb, sizeof *L->normal);
  L->part = frond__malloc_array(nb, sizeof *L->part);
  L->vtx = frond__malloc_array(nb, sizeof *L->vtx);
  if (!L->normal || !L->part || !L->vtx)
    return frond__fail(err, FROND_ERR_NOMEM, "nodes: out of memory for %lld boundary nodes",
                       (long long)nb);
  double sq[8];
  if (t->kind == FROND__DOMAIN_DISK) {
    for (frond_index j = 0; j < nb; j++) {
      double a = 2 * FROND__PI * (double)j / (double)nb, c = cos(a), s = sin(a);
      L->xy[2 * j] = t->cx + t->r * c;
      L->xy[2 * j + 1] = t->cy + t->r * s;
      L->normal[2 * j] = c;
      L->normal[2 * j + 1] = s;
      L->part[j] = 0;
      L->vtx[j] = -1;
    }
    L->n = nb;
  } else {
    outline o = t->kind == FROND__DOMAIN_SQUARE ? square_outline(t, sq)
                                                : (outline){t->nv, t->xy, t->orient, 0};
    if (outline_nodes(&o, h, L) < 0)
      return frond__fail(err, FROND_ERR_NOMEM, "nodes: out of memory");
  }
  L->nb = L->n;
  return FROND_OK;
}
