/* Hardy's shape parameter c = 0.815 d, d the mean nearest-neighbour
 * distance.  Nearest neighbours come from a bucket grid searched in growing
 * square rings: O(n) expected for reasonably spread sites. */
#include <math.h>
#include <stdlib.h>

#include "../core/internal.h"
#include "shape_impl.h"

typedef struct grid {
  double x0, y0, h;
  frond_index gx, gy;
  frond_index *start; /* gx*gy + 1 offsets into idx */
  frond_index *idx;   /* site indices bucketed by cell */
} grid;

static frond_index cell_coord(double v, double v0, double h, frond_index g)
{
  frond_index c = (frond_index)((v - v0) / h);
  return c < 0 ? 0 : (c >= g ? g - 1 : c);
}

static frond_status grid_build(grid *g, frond_index n, const double *xy)
{
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (frond_index i = 0; i < n; i++) {
    xmin = fmin(xmin, xy[2 * i]);
    xmax = fmax(xmax, xy[2 * i]);
    ymin = fmin(ymin, xy[2 * i + 1]);
    ymax = fmax(ymax, xy[2 * i + 1]);
  }
  double w = xmax - xmin, hgt = ymax - ymin, area = w * hgt;
  /* about one site per cell; thin (collinear) sets get cells along the line */
  double h = area > 0 ? sqrt(area / (double)n) : fmax(w, hgt) / (double)n;
  if (!(h > 0)) h = 1.0;
  g->x0 = xmin;
  g->y0 = ymin;
  g->h = h;
  g->gx = (frond_index)(w / h) + 1;
  g->gy = (frond_index)(hgt / h) + 1;
  if (g->gx > 4 * n + 1) g->gx = 4 * n + 1;
  if (g->gy > 4 * n + 1) g->gy = 4 * n + 1;
  frond_index cells = g->gx * g->gy;
  g->start = frond__calloc_array(cells + 1, sizeof(frond_index));
  g->idx = frond__malloc_array(n, sizeof(frond_index));
  if (!g->start || !g->idx) return FROND_ERR_NOMEM;
  for (frond_index i = 0; i < n; i++) {
    frond_index cx = cell_coord(xy[2 * i], g->x0, h, g->gx);
    frond_index cy = cell_coord(xy[2 * i + 1], g->y0, h, g->gy);
    g->start[cy * g->gx + cx + 1]++;
  }
  for (frond_index c = 0; c < cells; c++) g->start[c + 1] += g->start[c];
  frond_index *fill = frond__malloc_array(cells, sizeof(frond_index));
  if (!fill) return FROND_ERR_NOMEM;
  for (frond_index c = 0; c < cells; c++) fill[c] = g->start[c];
  for (frond_index i = 0; i < n; i++) {
    frond_index cx = cell_coord(xy[2 * i], g->x0, h, g->gx);
    frond_index cy = cell_coord(xy[2 * i + 1], g->y0, h, g->gy);
    g->idx[fill[cy * g->gx + cx]++] = i;
  }
  free(fill);
  return FROND_OK;
}

/* Distance from site i to its nearest other site. */
static double grid_nearest(const grid *g, const double *xy, frond_index i)
{
  double px = xy[2 * i], py = xy[2 * i + 1], best2 = INFINITY;
  frond_index cx = cell_coord(px, g->x0, g->h, g->gx), cy = cell_coord(py, g->y0, g->h, g->gy);
  frond_index rmax = g->gx > g->gy ? g->gx : g->gy;
  for (frond_index ring = 0; ring <= rmax; ring++) {
    for (frond_index y = cy - ring; y <= cy + ring; y++) {
      if (y < 0 || y >= g->gy) continue;
      int edge_row = (y == cy - ring || y == cy + ring);
      frond_index step = edge_row ? 1 : 2 * ring;
      for (frond_index x = cx - ring; x <= cx + ring; x += step ? step : 1) {
        if (x >= 0 && x < g->gx) {
          frond_index c = y * g->gx + x;
          for (frond_index t = g->start[c]; t < g->start[c + 1]; t++) {
            frond_index j = g->idx[t];
            if (j == i) continue;
            double dx = xy[2 * j] - px, dy = xy[2 * j + 1] - py, d2 = dx * dx + dy * dy;
            if (d2 < best2) best2 = d2;
          }
        }
        if (step == 0) break;
      }
    }
    /* every site beyond this ring is at least ring*h away */
    double reach = (double)ring * g->h;
    if (best2 <= reach * reach) break;
  }
  return sqrt(best2);
}

frond_status frond_mean_nearest_distance(frond_index n, const double *xy, double *mean,
                                         frond_error *err)
{
  if (!xy || !mean) return frond__fail(err, FROND_ERR_INVALID, "mean_nearest_distance: NULL");
  if (n < 2) return frond__fail(err, FROND_ERR_TOO_FEW, "nearest neighbours need 2 sites");
  grid g = {0};
  frond_status st = grid_build(&g, n, xy);
  if (st < 0) {
    free(g.start);
    free(g.idx);
    return frond__fail(err, st, "out of memory");
  }
  double sum = 0;
  frond_index zero = -1;
  for (frond_index i = 0; i < n; i++) {
    double d = grid_nearest(&g, xy, i);
    if (d == 0 && zero < 0) zero = i;
    sum += d;
  }
  free(g.start);
  free(g.idx);
  if (zero >= 0)
    return frond__fail(err, FROND_ERR_DUPLICATE, "site %lld at (%g, %g) is duplicated",
                       (long long)zero, xy[2 * zero], xy[2 * zero + 1]);
  *mean = sum / (double)n;
  return FROND_OK;
}

static frond_status hardy_choose(const frond_shape_problem *p, frond_shape_result *res,
                                 frond_error *err)
{
  double d;
  frond_status st = frond_mean_nearest_distance(p->n, p->xy, &d, err);
  if (st < 0) return st;
  res->c = 0.815 * d;
  return FROND_OK;
}

const frond_shape frond__shape_hardy_desc = {
    .name = "hardy",
    .description = "c = 0.815 d, d the mean nearest-neighbour distance",
    .needs_values = 0,
    .choose = hardy_choose,
};
