/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The triangulated schemes' shared part: vertex values, the locator, and
 * extrapolation.
 *
 * Outside the triangulation a point q gets the interpolant at p, the
 * nearest point of the boundary (moved a hair inside), plus the
 * extrapolant's change from p to q: continuous across the boundary.  The
 * extrapolant is a local RBF on the sites nearest to a cell of a grid of
 * about twice the sites' spacing, shared by every outside point whose p
 * falls in that cell (ct-rbf-global uses its global RBF instead).  The nearest
 * boundary point comes from a grid of the boundary edges, the nearest sites
 * from the neighbour grid: an outside point costs O(1), not O(n). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/blas.h"
#include "../core/internal.h"
#include "../neighbor/grid.h"
#include "tri.h"

enum { EXTRAPOLATE_SITES = 20 };

/* The boundary edges' grid: each edge listed in every cell its bounding box
 * meets (CSR: cell c holds items[start[c] .. start[c + 1])). */
typedef struct edge_grid {
  double x0, y0, h;
  frond_index nx, ny, *start, *items;
} edge_grid;

struct frond__tri_ext {
  edge_grid eg;
  frond__grid *sites; /* the mesh vertices */
  double cell;        /* the cell of shared extrapolants */
};

static void edge_ends(const frond__tri *t, frond_index e, const double **a, const double **b,
                      const double **c)
{
  const double *xy = frond_mesh_xy(t->mesh);
  const frond_index *v = frond_mesh_triangles(t->mesh) + 3 * (t->boundary[e] / 3);
  const int k = (int)(t->boundary[e] % 3);
  *a = xy + 2 * v[(k + 1) % 3];
  *b = xy + 2 * v[(k + 2) % 3];
  if (c) *c = xy + 2 * v[k];
}

static frond_index clampi(double v, frond_index n)
{
  if (!(v > 0)) return 0;
  return v >= (double)(n - 1) ? n - 1 : (frond_index)v;
}

static frond_status edge_grid_build(const frond__tri *t, edge_grid *g, frond_error *err)
{
  double box[4] = {INFINITY, -INFINITY, INFINITY, -INFINITY}, len = 0;
  for (frond_index e = 0; e < t->nboundary; e++) {
    const double *a, *b;
    edge_ends(t, e, &a, &b, NULL);
    box[0] = fmin(box[0], fmin(a[0], b[0]));
    box[1] = fmax(box[1], fmax(a[0], b[0]));
    box[2] = fmin(box[2], fmin(a[1], b[1]));
    box[3] = fmax(box[3], fmax(a[1], b[1]));
    len += hypot(b[0] - a[0], b[1] - a[1]);
  }
  /* cells of about the mean edge length, at most about 4 per edge */
  double h = len / (double)t->nboundary, w = box[1] - box[0], ht = box[3] - box[2];
  double side = fmax(w, ht);
  if (!(h > side / (2.0 * (double)t->nboundary + 1))) h = side / (2.0 * (double)t->nboundary + 1);
  if (!(h > 0)) h = 1;
  g->x0 = box[0];
  g->y0 = box[2];
  g->h = h;
  g->nx = (frond_index)(w / h) + 1;
  g->ny = (frond_index)(ht / h) + 1;
  g->start = calloc((size_t)(g->nx * g->ny + 1), sizeof *g->start);
  if (!g->start) return frond__fail(err, FROND_ERR_NOMEM, "out of memory");
  for (int pass = 0; pass < 2; pass++) {
    for (frond_index e = 0; e < t->nboundary; e++) {
      const double *a, *b;
      edge_ends(t, e, &a, &b, NULL);
      frond_index i0 = clampi((fmin(a[0], b[0]) - g->x0) / h, g->nx);
      frond_index i1 = clampi((fmax(a[0], b[0]) - g->x0) / h, g->nx);
      frond_index j0 = clampi((fmin(a[1], b[1]) - g->y0) / h, g->ny);
      frond_index j1 = clampi((fmax(a[1], b[1]) - g->y0) / h, g->ny);
      for (frond_index j = j0; j <= j1; j++)
        for (frond_index i = i0; i <= i1; i++) {
          frond_index c = j * g->nx + i;
          if (pass == 0) g->start[c + 1]++;
          else g->items[g->start[c]++] = e;
        }
    }
    if (pass == 0) {
      for (frond_index c = 0; c < g->nx * g->ny; c++) g->start[c + 1] += g->start[c];
      g->items = frond__malloc_array(g->start[g->nx * g->ny] + 1, sizeof *g->items);
      if (!g->items) return frond__fail(err, FROND_ERR_NOMEM, "out of memory");
    } else {
      for (frond_index c = g->nx * g->ny; c > 0; c--) g->start[c] = g->start[c - 1];
      g->start[0] = 0;
    }
  }
  return FROND_OK;
}

/* The distance from q to edge e, and its nearest point. */
static double edge_distance(const frond__tri *t, frond_index e, const double *q, double p[2])
{
  const double *a, *b;
  edge_ends(t, e, &a, &b, NULL);
  double ex = b[0] - a[0], ey = b[1] - a[1], len2 = ex * ex + ey * ey;
  double s = len2 > 0 ? ((q[0] - a[0]) * ex + (q[1] - a[1]) * ey) / len2 : 0;
  s = s < 0 ? 0 : s > 1 ? 1 : s;
  p[0] = a[0] + s * ex;
  p[1] = a[1] + s * ey;
  return hypot(q[0] - p[0], q[1] - p[1]);
}

/* The point of the boundary nearest to q, moved a hair (1e-10 of the way to
 * its triangle's centroid) inside, where the interpolant is defined.  The
 * cells are searched in square rings around the cell of q's projection on
 * the grid's box, until no unsearched cell can hold a nearer edge: every
 * point x of the box satisfies |q - x|^2 >= |q - q'|^2 + |q' - x|^2 for q's
 * projection q' on the (convex) box, and the ring r lies (r - 1) h from q'. */
static void boundary_point(const frond__tri *t, const double *q, double p[2])
{
  const edge_grid *g = &t->ext->eg;
  double qx = fmin(fmax(q[0], g->x0), g->x0 + (double)g->nx * g->h);
  double qy = fmin(fmax(q[1], g->y0), g->y0 + (double)g->ny * g->h);
  double d0 = hypot(q[0] - qx, q[1] - qy), best = INFINITY;
  frond_index ci = clampi((qx - g->x0) / g->h, g->nx), cj = clampi((qy - g->y0) / g->h, g->ny);
  frond_index be = 0, rmax = g->nx > g->ny ? g->nx : g->ny;
  p[0] = q[0], p[1] = q[1];
  for (frond_index r = 0; r <= rmax; r++) {
    double reach = r > 0 ? (double)(r - 1) * g->h : 0;
    if (best <= sqrt(d0 * d0 + reach * reach)) break;
    for (frond_index j = cj - r; j <= cj + r; j++) {
      if (j < 0 || j >= g->ny) continue;
      int edge_row = j == cj - r || j == cj + r;
      for (frond_index i = ci - r; i <= ci + r; i += edge_row ? 1 : 2 * r) {
        if (i >= 0 && i < g->nx) {
          frond_index c = j * g->nx + i;
          for (frond_index s = g->start[c]; s < g->start[c + 1]; s++) {
            double pp[2], d = edge_distance(t, g->items[s], q, pp);
            if (d < best || (d == best && g->items[s] < be)) {
              best = d;
              be = g->items[s];
              p[0] = pp[0], p[1] = pp[1];
            }
          }
        }
        if (r == 0) break;
      }
    }
  }
  if (!(best < INFINITY)) return;
  const double *a, *b, *c;
  edge_ends(t, be, &a, &b, &c);
  double cx = (a[0] + b[0] + c[0]) / 3, cy = (a[1] + b[1] + c[1]) / 3;
  p[0] += 1e-10 * (cx - p[0]);
  p[1] += 1e-10 * (cy - p[1]);
}

frond_status frond__tri_setup(frond__tri *t, const frond__fit_input *in, frond_error *err)
{
  const frond_mesh *mesh = in->mesh;
  frond_index n = frond_mesh_npoints(mesh), nt = frond_mesh_ntriangles(mesh);
  t->mesh = mesh;
  t->extrapolate = in->extrapolate;
  t->f = frond__malloc_array(n, sizeof(double));
  if (!t->f) return frond__fail(err, FROND_ERR_NOMEM, "out of memory");
  memcpy(t->f, in->f, sizeof(double) * (size_t)n);
  if (t->extrapolate) {
    const frond_index *nb = frond_mesh_neighbors(mesh);
    frond_index count = 0;
    for (frond_index e = 0; e < 3 * nt; e++) count += nb[e] < 0;
    t->boundary = frond__malloc_array(count + 1, sizeof *t->boundary);
    t->ext = calloc(1, sizeof *t->ext);
    if (!t->boundary || !t->ext) return frond__fail(err, FROND_ERR_NOMEM, "out of memory");
    for (frond_index e = 0; e < 3 * nt; e++)
      if (nb[e] < 0) t->boundary[t->nboundary++] = e;
    frond_status st = edge_grid_build(t, &t->ext->eg, err);
    if (st >= 0) st = frond__grid_create(&t->ext->sites, n, frond_mesh_xy(mesh), 0, err);
    if (st < 0) return st;
    double box[4];
    frond__bbox(n, frond_mesh_xy(mesh), box);
    double area = fmax((box[1] - box[0]) * (box[3] - box[2]), 0);
    double side = fmax(box[1] - box[0], box[3] - box[2]);
    /* a few sites' spacing: outside points this close share their extrapolant */
    t->ext->cell = 2 * fmax(sqrt(area / (double)n), side / (double)n);
    if (!(t->ext->cell > 0)) t->ext->cell = 1;
  }
  return frond_locator_create(&t->loc, mesh, err);
}

void frond__tri_clear(frond__tri *t)
{
  free(t->f);
  free(t->boundary);
  frond_locator_destroy(&t->loc);
  if (t->ext) {
    free(t->ext->eg.start);
    free(t->ext->eg.items);
    frond__grid_destroy(&t->ext->sites);
    free(t->ext);
  }
  const frond_kernel *k = t->ext_kernel;
  double c = t->ext_c;
  memset(t, 0, sizeof *t);
  t->ext_kernel = k;
  t->ext_c = c;
}

/* An outside point: its index, its boundary point and that point's cell. */
typedef struct outside {
  frond_index i;
  long long cx, cy;
  double p[2];
} outside;

static int by_cell(const void *a, const void *b)
{
  const outside *u = a, *v = b;
  if (u->cx != v->cx) return u->cx < v->cx ? -1 : 1;
  if (u->cy != v->cy) return u->cy < v->cy ? -1 : 1;
  return u->i < v->i ? -1 : u->i > v->i;
}

/* The local RBF on the sites nearest to (x, y). */
static frond_status local_extrapolant(const frond__tri *t, double x, double y, frond_rbf **out)
{
  frond_index idx[EXTRAPOLATE_SITES];
  int len = frond__grid_knn(t->ext->sites, x, y, EXTRAPOLATE_SITES, idx, NULL);
  double sxy[2 * EXTRAPOLATE_SITES], sf[EXTRAPOLATE_SITES];
  const double *xy = frond_mesh_xy(t->mesh);
  for (int j = 0; j < len; j++) {
    sxy[2 * j] = xy[2 * idx[j]];
    sxy[2 * j + 1] = xy[2 * idx[j] + 1];
    sf[j] = t->f[idx[j]];
  }
  const frond_kernel *kern = t->ext_kernel ? t->ext_kernel : frond_kernel_mq;
  frond_status st = frond_rbf_create(out, kern, NULL);
  if (st < 0) return st;
  if (kern->uses_c) {
    if (t->ext_c > 0) st = frond_rbf_set_c(*out, t->ext_c);
    else st = frond_rbf_set_shape(*out, frond_shape_franke);
  }
  if (st >= 0) st = frond_rbf_fit(*out, len, sxy, 1, sf);
  if (st < 0) frond_rbf_destroy(out);
  return st < 0 ? st : FROND_OK;
}

/* One group of outside points sharing a cell: one extrapolant. */
static frond_status extrapolate_group(const frond__tri *t, const outside *o, frond_index len,
                                      const double *q, double *val, double *grad,
                                      frond__tri_inside_fn inside, const void *state)
{
  frond_rbf *local = NULL;
  const frond_rbf *r = t->global;
  frond_status st = FROND_OK;
  if (!r) {
    /* fitted at the cell's centre, so that a point's value never depends on
     * the other points of the call */
    const double *xy = frond_mesh_xy(t->mesh), h = t->ext->cell;
    st = local_extrapolant(t, xy[0] + ((double)o[0].cx + 0.5) * h,
                           xy[1] + ((double)o[0].cy + 0.5) * h, &local);
    r = local;
  }
  for (frond_index j = 0; j < len && st >= 0; j++) {
    const frond_index i = o[j].i;
    double g[2], eq, ep, sp;
    st = frond_rbf_eval(r, 1, q + 2 * i, &eq, grad ? g : NULL, NULL);
    if (st >= 0) st = frond_rbf_eval(r, 1, o[j].p, &ep, NULL, NULL);
    if (st >= 0) st = inside(state, o[j].p, &sp);
    if (st < 0) break;
    st = FROND_OK;
    val[i] = isnan(sp) ? eq : sp + (eq - ep);
    if (grad) {
      grad[2 * i] = g[0];
      grad[2 * i + 1] = g[1];
    }
  }
  frond_rbf_destroy(&local);
  return st;
}

frond_status frond__tri_extrapolate(const frond__tri *t, frond_index m, const double *q,
                                    double *val, double *grad, frond__tri_inside_fn inside,
                                    const void *state)
{
  frond_index count = 0;
  for (frond_index i = 0; i < m; i++) count += isnan(val[i]) && isfinite(q[2 * i]) &&
                                               isfinite(q[2 * i + 1]);
  if (count == 0) return FROND_OK;
  outside *o = frond__malloc_array(count, sizeof *o);
  if (!o) return FROND_ERR_NOMEM;
  count = 0;
  const double h = t->ext->cell, *xy = frond_mesh_xy(t->mesh);
  for (frond_index i = 0; i < m; i++) {
    if (!(isnan(val[i]) && isfinite(q[2 * i]) && isfinite(q[2 * i + 1]))) continue;
    outside *u = &o[count++];
    u->i = i;
    boundary_point(t, q + 2 * i, u->p);
    u->cx = (long long)floor((u->p[0] - xy[0]) / h);
    u->cy = (long long)floor((u->p[1] - xy[1]) / h);
  }
  qsort(o, (size_t)count, sizeof *o, by_cell);
  /* the groups; their extrapolants are fitted in parallel where small LAPACK
   * solves may run concurrently */
  frond_index ngroups = 0;
  frond_index *first = frond__malloc_array(count + 1, sizeof *first);
  if (!first) {
    free(o);
    return FROND_ERR_NOMEM;
  }
  for (frond_index j = 0; j < count; j++)
    if (j == 0 || o[j - 1].cx != o[j].cx || o[j - 1].cy != o[j].cy)
      first[ngroups++] = j;
  first[ngroups] = count;
  frond_status st = FROND_OK;
  const int parallel = !t->global && ngroups > 1 && frond__blas_concurrent_ok();
  (void)parallel; /* read by the pragma alone: unused in a build without OpenMP */
#pragma omp parallel for schedule(dynamic, 4) if (parallel)
  for (frond_index g = 0; g < ngroups; g++) {
    frond_status s = extrapolate_group(t, o + first[g], first[g + 1] - first[g], q, val, grad,
                                       inside, state);
    if (s < 0) {
#pragma omp critical(frond_tri_extrapolate)
      st = s;
    }
  }
  free(first);
  free(o);
  return st;
}
