/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The bucket grid of neighbour searches: sites counting-sorted by cell.
 * kNN: rings of cells searched outwards until the k-th distance found is
 * within reach, O(k) expected per query for reasonably spread sites.
 * Radius: the cells the query disc's bounding square covers. */
#include <math.h>
#include <stdlib.h>

#include "../core/internal.h"
#include "grid.h"

struct frond__grid {
  const double *xy;
  frond_index n, gx, gy;
  double x0, y0, h;
  frond_index *start; /* gx*gy + 1 */
  frond_index *idx;   /* n, sites by cell */
};

static frond_index cell(double v, double v0, double h, frond_index g)
{
  double t = (v - v0) / h;
  if (!(t > 0)) return 0;
  if (t >= (double)g) return g - 1;
  return (frond_index)t;
}

frond_status frond__grid_create(frond__grid **out, frond_index n, const double *xy, double cell_size,
                                frond_error *err)
{
  *out = NULL;
  if (n < 1 || !xy) return frond__fail(err, FROND_ERR_INVALID, "neighbour grid: no sites");
  frond__grid *g = calloc(1, sizeof *g);
  if (!g) return frond__fail(err, FROND_ERR_NOMEM, "neighbour grid: out of memory");
  double b[4];
  frond__bbox(n, xy, b);
  double w = b[1] - b[0], hh = b[3] - b[2], area = w * hh;
  double h = cell_size;
  if (!(h > 0) || !isfinite(h))
    h = area > 0 ? sqrt(2.0 * area / (double)n) : fmax(w, hh) / (double)n;
  if (!(h > 0) || !isfinite(h)) h = 1.0;
  /* at most about 4n cells: grow h (the searches stay exact) */
  double cap = 4.0 * (double)n + 16.0;
  while ((w / h + 1) * (hh / h + 1) > cap) h *= 1.5;
  g->xy = xy;
  g->n = n;
  g->x0 = b[0];
  g->y0 = b[2];
  g->h = h;
  g->gx = (frond_index)(w / h) + 1;
  g->gy = (frond_index)(hh / h) + 1;
  frond_index cells = g->gx * g->gy;
  g->start = frond__calloc_array(cells + 1, sizeof(frond_index));
  g->idx = frond__malloc_array(n, sizeof(frond_index));
  frond_index *fill = frond__malloc_array(cells, sizeof(frond_index));
  if (!g->start || !g->idx || !fill) {
    free(fill);
    frond__grid_destroy(&g);
    return frond__fail(err, FROND_ERR_NOMEM, "neighbour grid: out of memory");
  }
  for (frond_index i = 0; i < n; i++)
    g->start[cell(xy[2 * i + 1], g->y0, h, g->gy) * g->gx + cell(xy[2 * i], g->x0, h, g->gx) + 1]++;
  for (frond_index c = 0; c < cells; c++) g->start[c + 1] += g->start[c];
  for (frond_index c = 0; c < cells; c++) fill[c] = g->start[c];
  for (frond_index i = 0; i < n; i++)
    g->idx[fill[cell(xy[2 * i + 1], g->y0, h, g->gy) * g->gx + cell(xy[2 * i], g->x0, h, g->gx)]++] =
        i;
  free(fill);
  *out = g;
  return FROND_OK;
}

void frond__grid_destroy(frond__grid **g)
{
  if (!g || !*g) return;
  free((*g)->start);
  free((*g)->idx);
  free(*g);
  *g = NULL;
}

frond_index frond__grid_count(const frond__grid *g) { return g ? g->n : 0; }

/* Insert (i, d) into the sorted arrays of length *len (capacity k). */
static void keep(frond_index *idx, double *dd, int *len, int k, frond_index i, double d)
{
  if (*len == k && d >= dd[k - 1]) return;
  int j = *len < k ? (*len)++ : k - 1;
  while (j > 0 && dd[j - 1] > d) {
    dd[j] = dd[j - 1];
    idx[j] = idx[j - 1];
    j--;
  }
  dd[j] = d;
  idx[j] = i;
}

int frond__grid_knn(const frond__grid *g, double x, double y, int k, frond_index *idx, double *d2)
{
  if (k > FROND__KNN_MAX) k = FROND__KNN_MAX;
  if (k > g->n) k = (int)g->n;
  if (k < 1) return 0;
  double dd[FROND__KNN_MAX];
  int len = 0;
  frond_index cx = cell(x, g->x0, g->h, g->gx), cy = cell(y, g->y0, g->h, g->gy);
  /* distance from the query to the edges of its own cell: a ring r is at
   * least (r - 1) * h + that margin away */
  double mx = fmin(x - (g->x0 + (double)cx * g->h), g->x0 + (double)(cx + 1) * g->h - x);
  double my = fmin(y - (g->y0 + (double)cy * g->h), g->y0 + (double)(cy + 1) * g->h - y);
  double margin = fmax(0.0, fmin(mx, my));
  frond_index rmax = g->gx > g->gy ? g->gx : g->gy;
  for (frond_index r = 0; r <= rmax; r++) {
    frond_index ylo = cy - r, yhi = cy + r;
    for (frond_index yy = ylo; yy <= yhi; yy++) {
      if (yy < 0 || yy >= g->gy) continue;
      int edge = (yy == ylo || yy == yhi);
      for (frond_index xx = cx - r; xx <= cx + r; xx += (edge || r == 0) ? 1 : 2 * r) {
        if (xx < 0 || xx >= g->gx) continue;
        frond_index c = yy * g->gx + xx;
        for (frond_index t = g->start[c]; t < g->start[c + 1]; t++) {
          frond_index i = g->idx[t];
          double dx = g->xy[2 * i] - x, dy = g->xy[2 * i + 1] - y;
          keep(idx, dd, &len, k, i, dx * dx + dy * dy);
        }
      }
    }
    double reach = (double)r * g->h + margin;
    if (len == k && dd[k - 1] <= reach * reach) break;
  }
  if (d2)
    for (int j = 0; j < len; j++) d2[j] = dd[j];
  return len;
}

frond_index frond__grid_radius(const frond__grid *g, double x, double y, double r,
                               frond_index cap, frond_index *idx, double *d2)
{
  if (!(r > 0)) return 0;
  double r2 = r * r;
  /* the cells the disc's bounding square meets, clipped to the grid */
  double tx0 = (x - r - g->x0) / g->h, tx1 = (x + r - g->x0) / g->h;
  double ty0 = (y - r - g->y0) / g->h, ty1 = (y + r - g->y0) / g->h;
  if (!(tx1 >= 0) || !(ty1 >= 0) || !(tx0 < (double)g->gx) || !(ty0 < (double)g->gy)) return 0;
  frond_index cx0 = tx0 > 0 ? (frond_index)tx0 : 0, cy0 = ty0 > 0 ? (frond_index)ty0 : 0;
  frond_index cx1 = tx1 < (double)(g->gx - 1) ? (frond_index)tx1 : g->gx - 1;
  frond_index cy1 = ty1 < (double)(g->gy - 1) ? (frond_index)ty1 : g->gy - 1;
  frond_index found = 0;
  for (frond_index yy = cy0; yy <= cy1; yy++) {
    /* one run of cells per row: contiguous in the sorted site list */
    frond_index t0 = g->start[yy * g->gx + cx0], t1 = g->start[yy * g->gx + cx1 + 1];
    for (frond_index t = t0; t < t1; t++) {
      frond_index i = g->idx[t];
      double dx = g->xy[2 * i] - x, dy = g->xy[2 * i + 1] - y, d = dx * dx + dy * dy;
      if (!(d < r2)) continue;
      if (found < cap) {
        idx[found] = i;
        if (d2) d2[found] = d;
      }
      found++;
    }
  }
  return found;
}
