/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The mesh ratio of a node set in a domain: the fill distance (the radius of the largest
 * empty circle centred in the domain) over the smallest node spacing.  The distance to the
 * nearest node is largest at a Voronoi vertex inside the domain (a Delaunay circumcentre),
 * where a Voronoi edge meets the boundary, or at a boundary vertex; the first come from the
 * exact Delaunay triangulation of lib/mesh, the others from a search along the boundary.
 * Everything runs in the domain's unit frame (the ratio does not depend on it), so that no
 * squared distance underflows or overflows at any scale. */
#include <math.h>
#include <stdlib.h>

#include "../core/internal.h"
#include "../neighbor/grid.h"
#include "domain_impl.h"
#include "frond/mesh.h"

/* A piece of the boundary: a segment from a to b, or the whole circle of centre a, radius r. */
typedef struct piece {
  int circle;
  double a[2], b[2], r;
} piece;

static void piece_at(const piece *p, double t, double q[2])
{
  if (p->circle) {
    double th = 2 * FROND__PI * t;
    q[0] = p->a[0] + p->r * cos(th);
    q[1] = p->a[1] + p->r * sin(th);
  } else {
    q[0] = p->a[0] + t * (p->b[0] - p->a[0]);
    q[1] = p->a[1] + t * (p->b[1] - p->a[1]);
  }
}

static double piece_length(const piece *p)
{
  return p->circle ? 2 * FROND__PI * p->r : hypot(p->b[0] - p->a[0], p->b[1] - p->a[1]);
}

typedef struct search {
  const double *xy;
  const frond__grid *g;
  double tol_t; /* the bisection's tolerance in the piece's parameter */
  double fill;  /* the largest nearest-node distance found so far */
} search;

static double d2_to(const double *xy, frond_index i, const double q[2])
{
  double dx = q[0] - xy[2 * i], dy = q[1] - xy[2 * i + 1];
  return dx * dx + dy * dy;
}

/* Between parameters ta (nearest node i) and tb (nearest node j != i), find the boundary
 * point equidistant from i and j by bisection; when a third node is nearer there, the
 * stretch crosses its cell: recurse on both sides of it. */
static void refine(search *S, const piece *p, double ta, frond_index i, double tb,
                   frond_index j, int depth)
{
  double lo = ta, hi = tb, q[2];
  for (int it = 0; it < 200 && hi - lo > S->tol_t; it++) {
    double mid = 0.5 * (lo + hi);
    piece_at(p, mid, q);
    if (d2_to(S->xy, i, q) <= d2_to(S->xy, j, q)) lo = mid;
    else hi = mid;
  }
  double tm = 0.5 * (lo + hi);
  piece_at(p, tm, q);
  double di = sqrt(d2_to(S->xy, i, q)), dj = sqrt(d2_to(S->xy, j, q));
  frond_index k;
  double dk2;
  frond__grid_knn(S->g, q[0], q[1], 1, &k, &dk2);
  double dk = sqrt(dk2);
  if (k != i && k != j && dk < fmin(di, dj) * (1 - 1e-12) && depth < 64) {
    refine(S, p, ta, i, tm, k, depth + 1);
    refine(S, p, tm, k, tb, j, depth + 1);
    return;
  }
  double f = fmin(dk, fmin(di, dj));
  if (f > S->fill) S->fill = f;
}

/* Samples along piece p spaced about hs, their nearest nodes, and the refinement between
 * samples with different nearest nodes. */
static void search_piece(search *S, const piece *p, double hs, double spacing)
{
  double len = piece_length(p);
  double mm = ceil(len / hs);
  frond_index m = mm < 1 ? 1 : (frond_index)mm;
  S->tol_t = 1e-12 * spacing / len;
  frond_index prev = -1;
  double tprev = 0;
  for (frond_index k = 0; k <= m; k++) {
    double t = (double)k / (double)m, q[2], d2;
    frond_index i;
    piece_at(p, t, q);
    frond__grid_knn(S->g, q[0], q[1], 1, &i, &d2);
    double f = sqrt(d2);
    if (f > S->fill) S->fill = f; /* the samples (vertices among them) are candidates too */
    if (prev >= 0 && i != prev) refine(S, p, tprev, prev, t, i, 0);
    prev = i;
    tprev = t;
  }
}

/* The largest of the circumradii of Delaunay triangles whose circumcentre is in domain t, and
 * the shortest Delaunay edge (the closest pair of nodes is a Delaunay edge). */
static void triangles(const frond_mesh *m, const frond_domain *t, double *fill, double *hmin)
{
  const double *xy = frond_mesh_xy(m);
  const frond_index *tri = frond_mesh_triangles(m);
  frond_index nt = frond_mesh_ntriangles(m);
  double best = 0, shortest = INFINITY;
  for (frond_index k = 0; k < nt; k++) {
    const double *a = xy + 2 * tri[3 * k], *b = xy + 2 * tri[3 * k + 1],
                 *c = xy + 2 * tri[3 * k + 2];
    shortest = fmin(shortest, hypot(b[0] - a[0], b[1] - a[1]));
    shortest = fmin(shortest, hypot(c[0] - b[0], c[1] - b[1]));
    shortest = fmin(shortest, hypot(a[0] - c[0], a[1] - c[1]));
    double ux, uy;
    if (!frond__circumcentre(a, b, c, &ux, &uy)) continue;
    if (!frond_domain_contains(t, a[0] + ux, a[1] + uy)) continue;
    best = fmax(best, hypot(ux, uy));
  }
  *fill = best;
  *hmin = shortest;
}

/* The boundary pieces of domain t: the square's and polygon's edges, the disk's circle. */
static frond_index make_pieces(const frond_domain *t, piece **out)
{
  frond_index np = t->kind == FROND__DOMAIN_DISK ? 1 : t->kind == FROND__DOMAIN_SQUARE ? 4 : t->nv;
  piece *p = frond__malloc_array(np, sizeof *p);
  *out = p;
  if (!p) return -1;
  if (t->kind == FROND__DOMAIN_DISK) {
    p[0] = (piece){1, {t->cx, t->cy}, {0, 0}, t->r};
  } else if (t->kind == FROND__DOMAIN_SQUARE) {
    const double c[5][2] = {{t->x0, t->y0}, {t->x1, t->y0}, {t->x1, t->y1}, {t->x0, t->y1},
                            {t->x0, t->y0}};
    for (int k = 0; k < 4; k++)
      p[k] = (piece){0, {c[k][0], c[k][1]}, {c[k + 1][0], c[k + 1][1]}, 0};
  } else {
    for (frond_index k = 0; k < np; k++) {
      frond_index l = k + 1 == np ? 0 : k + 1;
      p[k] = (piece){0, {t->xy[2 * k], t->xy[2 * k + 1]}, {t->xy[2 * l], t->xy[2 * l + 1]}, 0};
    }
  }
  return np;
}

frond_status frond_nodes_mesh_ratio(const frond_nodes *nodes, const frond_domain *d,
                                    double *ratio, frond_error *err)
{
  if (ratio) *ratio = NAN;
  if (!nodes || !d || !ratio || (nodes->n > 0 && !nodes->xy))
    return frond__fail(err, FROND_ERR_INVALID, "mesh ratio: NULL argument");
  frond_index n = nodes->n;
  if (n < 3)
    return frond__fail(err, FROND_ERR_INVALID, "mesh ratio: needs at least 3 nodes, got %lld",
                       (long long)n);
  double tx, ty, s;
  frond__domain_unit_frame(d, &tx, &ty, &s);
  double *xy = frond__malloc_array(2 * n, sizeof *xy);
  frond_domain *t = NULL;
  frond_mesh *m = NULL;
  frond__grid *g = NULL;
  piece *pieces = NULL;
  if (!xy) return frond__fail(err, FROND_ERR_NOMEM, "mesh ratio: out of memory");
  for (frond_index i = 0; i < n; i++) {
    xy[2 * i] = (nodes->xy[2 * i] - tx) * s;
    xy[2 * i + 1] = (nodes->xy[2 * i + 1] - ty) * s;
  }
  frond_status st = frond__domain_transformed(&t, d, tx, ty, s, err);
  if (st != FROND_OK) goto done;
  st = frond_mesh_delaunay(&m, n, xy, FROND_DELAUNAY_INCREMENTAL, err);
  if (st != FROND_OK) {
    frond__error_prefix(err, "mesh ratio");
    goto done;
  }
  double fill, hmin;
  triangles(m, t, &fill, &hmin);
  st = frond__grid_create(&g, n, xy, 0, err);
  if (st != FROND_OK) goto done;
  frond_index np = make_pieces(t, &pieces);
  if (np < 0) {
    st = frond__fail(err, FROND_ERR_NOMEM, "mesh ratio: out of memory");
    goto done;
  }
  /* boundary samples h/8 apart, h the set's spacing (its smallest spacing when it has none),
   * but no more than about 64 per node in all */
  double h = nodes->h * s;
  if (!(h > 0) || !isfinite(h)) h = hmin;
  double hs = h / 8, per = 0;
  for (frond_index k = 0; k < np; k++) per += piece_length(&pieces[k]);
  double most = 64.0 * (double)n + 4096.0;
  if (per / hs > most) hs = per / most;
  search S = {xy, g, 0, fill};
  for (frond_index k = 0; k < np; k++) search_piece(&S, &pieces[k], hs, h);
  *ratio = S.fill / hmin;
done:
  free(pieces);
  frond__grid_destroy(&g);
  frond_mesh_destroy(&m);
  frond_domain_destroy(&t);
  free(xy);
  return st;
}
