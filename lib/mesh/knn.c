/* k-nearest neighbours by a bucket grid: about two sites per cell, rings of
 * cells searched outwards until the k-th distance found is within reach.
 * O(k) expected per query for reasonably spread sites. */
#include <math.h>
#include <stdlib.h>

#include "../core/internal.h"
#include "knn.h"

struct frond__knn {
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
  frond_index c = (frond_index)t;
  return c >= g ? g - 1 : c;
}

frond_status frond__knn_create(frond__knn **out, frond_index n, const double *xy,
                               frond_error *err)
{
  *out = NULL;
  if (n < 1 || !xy) return frond__fail(err, FROND_ERR_INVALID, "knn: no sites");
  frond__knn *g = calloc(1, sizeof *g);
  if (!g) return frond__fail(err, FROND_ERR_NOMEM, "knn: out of memory");
  double b[4];
  frond__bbox(n, xy, b);
  double xmin = b[0], xmax = b[1], ymin = b[2], ymax = b[3];
  double w = xmax - xmin, hh = ymax - ymin, area = w * hh;
  double h = area > 0 ? sqrt(2.0 * area / (double)n) : fmax(w, hh) / (double)n;
  if (!(h > 0)) h = 1.0;
  g->xy = xy;
  g->n = n;
  g->x0 = xmin;
  g->y0 = ymin;
  g->h = h;
  g->gx = (frond_index)(w / h) + 1;
  g->gy = (frond_index)(hh / h) + 1;
  if (g->gx > 2 * n + 1) g->gx = 2 * n + 1;
  if (g->gy > 2 * n + 1) g->gy = 2 * n + 1;
  frond_index cells = g->gx * g->gy;
  g->start = frond__calloc_array(cells + 1, sizeof(frond_index));
  g->idx = frond__malloc_array(n, sizeof(frond_index));
  frond_index *fill = frond__malloc_array(cells, sizeof(frond_index));
  if (!g->start || !g->idx || !fill) {
    free(fill);
    frond__knn_destroy(&g);
    return frond__fail(err, FROND_ERR_NOMEM, "knn: out of memory");
  }
  for (frond_index i = 0; i < n; i++)
    g->start[cell(xy[2 * i + 1], ymin, h, g->gy) * g->gx + cell(xy[2 * i], xmin, h, g->gx) + 1]++;
  for (frond_index c = 0; c < cells; c++) g->start[c + 1] += g->start[c];
  for (frond_index c = 0; c < cells; c++) fill[c] = g->start[c];
  for (frond_index i = 0; i < n; i++)
    g->idx[fill[cell(xy[2 * i + 1], ymin, h, g->gy) * g->gx + cell(xy[2 * i], xmin, h, g->gx)]++] =
        i;
  free(fill);
  *out = g;
  return FROND_OK;
}

void frond__knn_destroy(frond__knn **g)
{
  if (!g || !*g) return;
  free((*g)->start);
  free((*g)->idx);
  free(*g);
  *g = NULL;
}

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

int frond__knn_query(const frond__knn *g, double x, double y, int k, frond_index *idx,
                     double *d2)
{
  if (k > FROND__KNN_MAX) k = FROND__KNN_MAX;
  if (k > g->n) k = (int)g->n;
  if (k < 1) return 0;
  double dd[FROND__KNN_MAX];
  int len = 0;
  frond_index cx = cell(x, g->x0, g->h, g->gx), cy = cell(y, g->y0, g->h, g->gy);
  /* distance from the query to the edges of its own cell: a ring r is at
   * least (r - 1) * h + that margin away */
  double mx = fmin(x - (g->x0 + cx * g->h), g->x0 + (cx + 1) * g->h - x);
  double my = fmin(y - (g->y0 + cy * g->h), g->y0 + (cy + 1) * g->h - y);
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
