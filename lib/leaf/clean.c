/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Cleaning a scan: gross outliers and the petiole. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "leaf_impl.h"

enum { OUTLIER_K = 8, OUTLIER_CANDIDATES = 24 };

/* The mean 3-D distance to the OUTLIER_K nearest neighbours, found among
 * the OUTLIER_CANDIDATES nearest in uv: a point far above or below the leaf
 * has near uv-neighbours but far 3-D ones, and a point far off in uv has
 * neither, so both stand out. */
static double knn_mean_distance(const frond__grid *g, const double *uvw, frond_index i)
{
  frond_index idx[OUTLIER_CANDIDATES];
  double best[OUTLIER_K];
  int nb = 0;
  int m = frond__grid_knn(g, uvw[3 * i], uvw[3 * i + 1], OUTLIER_CANDIDATES, idx, NULL);
  for (int j = 0; j < m; j++) {
    if (idx[j] == i) continue;
    double dx = uvw[3 * idx[j]] - uvw[3 * i], dy = uvw[3 * idx[j] + 1] - uvw[3 * i + 1],
           dz = uvw[3 * idx[j] + 2] - uvw[3 * i + 2];
    double r = sqrt(dx * dx + dy * dy + dz * dz);
    /* insertion into the sorted list of the OUTLIER_K smallest */
    if (nb == OUTLIER_K && r >= best[OUTLIER_K - 1]) continue;
    int p = nb < OUTLIER_K ? nb++ : OUTLIER_K - 1;
    while (p > 0 && best[p - 1] > r) {
      best[p] = best[p - 1];
      p--;
    }
    best[p] = r;
  }
  double s = 0;
  for (int j = 0; j < nb; j++) s += best[j];
  return nb ? s / nb : INFINITY;
}

frond_status frond__leaf_outliers(frond_index n, const double *uvw, double sigmas,
                                  unsigned char *keep, frond_index *removed, frond_error *err)
{
  *removed = 0;
  if (sigmas <= 0 || n < 2 * OUTLIER_K) return FROND_OK;
  double *xy = frond__malloc_array(2 * n, sizeof *xy);
  double *d = frond__malloc_array(n, sizeof *d);
  double *t = frond__malloc_array(n, sizeof *t);
  frond__grid *g = NULL;
  frond_status st = FROND_ERR_NOMEM;
  if (!xy || !d || !t) goto done;
  for (frond_index i = 0; i < n; i++) {
    xy[2 * i] = uvw[3 * i];
    xy[2 * i + 1] = uvw[3 * i + 1];
  }
  if ((st = frond__grid_create(&g, n, xy, 0, err)) != FROND_OK) goto done;
  for (frond_index i = 0; i < n; i++) d[i] = knn_mean_distance(g, uvw, i);
  frond_index nfinite = 0;
  for (frond_index i = 0; i < n; i++)
    if (isfinite(d[i])) t[nfinite++] = d[i];
  double med = frond__median(t, nfinite);
  for (frond_index i = 0; i < nfinite; i++) t[i] = fabs(t[i] - med);
  /* scan lines make the distances skewed; a MAD floor of 5% of the median
   * keeps a perfectly regular scan from flagging rounding noise */
  double mad = fmax(1.4826 * frond__median(t, nfinite), 0.05 * med);
  /* isolated points: the distances are skewed by the sparse margin and
   * petiole (up to 6 medians on the shared scans), so the isolation test
   * asks three times as many robust sigmas as the height test */
  double limit = med + 3 * sigmas * mad;
  for (frond_index i = 0; i < n; i++)
    if (keep[i] && !(d[i] <= limit)) {
      keep[i] = 0;
      (*removed)++;
    }
  /* spikes: a height far off the local quadratic of the other points
   * (leave-one-out, 30 neighbours) in robust sigmas of those residuals */
  frond__grid_destroy(&g);
  frond_index m = 0, *id = frond__malloc_array(n, sizeof *id);
  double *sub = frond__malloc_array(3 * n, sizeof *sub), *res = d;
  if (!id || !sub) {
    free(id), free(sub);
    st = FROND_ERR_NOMEM;
    goto done;
  }
  for (frond_index i = 0; i < n; i++)
    if (keep[i]) {
      memcpy(sub + 3 * m, uvw + 3 * i, 3 * sizeof *sub);
      xy[2 * m] = uvw[3 * i], xy[2 * m + 1] = uvw[3 * i + 1];
      id[m++] = i;
    }
  st = m > 50 ? frond__grid_create(&g, m, xy, 0, err) : FROND_ERR_TOO_FEW;
  if (st == FROND_OK) st = frond__leaf_loo_residuals(g, m, sub, 30, res, err);
  if (st == FROND_OK) {
    frond_index nr = 0;
    for (frond_index j = 0; j < m; j++)
      if (isfinite(res[j])) t[nr++] = res[j];
    double rmed = frond__median(t, nr);
    for (frond_index j = 0; j < nr; j++) t[j] = fabs(t[j] - rmed);
    /* a floor for noiseless scans, whose residuals are rounding */
    double wlo = INFINITY, whi = -INFINITY;
    for (frond_index j = 0; j < m; j++) wlo = fmin(wlo, sub[3 * j + 2]), whi = fmax(whi, sub[3 * j + 2]);
    double rs = fmax(1.4826 * frond__median(t, nr), 1e-6 * (whi - wlo));
    for (frond_index j = 0; j < m; j++)
      if (rs > 0 && fabs(res[j] - rmed) > sigmas * rs) {
        keep[id[j]] = 0;
        (*removed)++;
      }
  }
  if (st == FROND_ERR_TOO_FEW) st = FROND_OK; /* too few for the height test */
  free(id), free(sub);
done:
  if (st == FROND_ERR_NOMEM) frond__fail(err, st, "out of memory in the outlier test");
  frond__grid_destroy(&g);
  free(xy);
  free(d);
  free(t);
  return st;
}

/* ---- the petiole ------------------------------------------------------------ */

/* The projected points rasterised at a cell about the scan's spacing; an
 * opening (erosion then dilation by a disc of radius r) removes every part
 * narrower than 2r, the petiole among them.  Removed parts that stay close
 * to the opened blade (the tip, teeth of the margin) come back; a part that
 * reaches more than 3.5 r from the blade is the petiole.  On the shared scans
 * and synthetic leaves, tips and teeth reach at most 3.1 r and petioles,
 * the short stub of soybean pot1_36 among them, at least 4.0 r: the
 * threshold sits in the middle of that gap, so that the cell-level rounding
 * of a moved scan does not flip the decision. */
#define PETIOLE_REACH 3.5
typedef struct grid {
  frond_index nx, ny;
  double x0, y0, cell;
} grid;

static frond_index cell_of(const grid *G, double x, double y)
{
  frond_index i = (frond_index)((x - G->x0) / G->cell), j = (frond_index)((y - G->y0) / G->cell);
  if (i < 0) i = 0;
  if (j < 0) j = 0;
  if (i >= G->nx) i = G->nx - 1;
  if (j >= G->ny) j = G->ny - 1;
  return j * G->nx + i;
}

/* Squared Euclidean distance transform of the cells where mask == value
 * (distance, in cells squared, to the nearest cell where mask != value):
 * Felzenszwalb & Huttenlocher's two-pass lower envelope. */
static void distance_1d(const double *f, frond_index n, double *out, frond_index *v, double *z)
{
  frond_index k = 0;
  v[0] = 0;
  z[0] = -INFINITY;
  z[1] = INFINITY;
  for (frond_index q = 1; q < n; q++) {
    double s;
    for (;;) { /* z[0] = -inf ends the loop at k = 0 */
      frond_index p = v[k];
      s = ((f[q] + (double)(q * q)) - (f[p] + (double)(p * p))) / (2.0 * (double)(q - p));
      if (s > z[k]) break;
      k--;
    }
    k++;
    v[k] = q;
    z[k] = s;
    z[k + 1] = INFINITY;
  }
  k = 0;
  for (frond_index q = 0; q < n; q++) {
    while (z[k + 1] < (double)q) k++;
    double d = (double)(q - v[k]);
    out[q] = d * d + f[v[k]];
  }
}

static frond_status distance_transform(const grid *G, const unsigned char *mask, unsigned char value,
                                       double *dist)
{
  frond_index len = G->nx > G->ny ? G->nx : G->ny;
  double *f = frond__malloc_array(len, sizeof *f), *o = frond__malloc_array(len, sizeof *o);
  double *z = frond__malloc_array(len + 1, sizeof *z);
  frond_index *v = frond__malloc_array(len, sizeof *v);
  if (!f || !o || !z || !v) {
    free(f), free(o), free(z), free(v);
    return FROND_ERR_NOMEM;
  }
  const double big = 1e30;
  for (frond_index j = 0; j < G->ny; j++) {
    for (frond_index i = 0; i < G->nx; i++) f[i] = mask[j * G->nx + i] == value ? big : 0;
    distance_1d(f, G->nx, o, v, z);
    for (frond_index i = 0; i < G->nx; i++) dist[j * G->nx + i] = o[i];
  }
  for (frond_index i = 0; i < G->nx; i++) {
    for (frond_index j = 0; j < G->ny; j++) f[j] = dist[j * G->nx + i];
    distance_1d(f, G->ny, o, v, z);
    for (frond_index j = 0; j < G->ny; j++) dist[j * G->nx + i] = o[j];
  }
  free(f), free(o), free(z), free(v);
  return FROND_OK;
}

/* Label 4-connected components of cells with mask set; returns the count,
 * label[c] = component (0-based) or -1. */
static frond_index components(const grid *G, const unsigned char *mask, frond_index *label,
                              frond_index *stack)
{
  frond_index ncell = G->nx * G->ny, ncomp = 0;
  for (frond_index c = 0; c < ncell; c++) label[c] = -1;
  for (frond_index c = 0; c < ncell; c++) {
    if (!mask[c] || label[c] >= 0) continue;
    frond_index top = 0;
    stack[top++] = c;
    label[c] = ncomp;
    while (top) {
      frond_index e = stack[--top], i = e % G->nx, j = e / G->nx;
      frond_index nbr[4] = {i > 0 ? e - 1 : -1, i + 1 < G->nx ? e + 1 : -1,
                            j > 0 ? e - G->nx : -1, j + 1 < G->ny ? e + G->nx : -1};
      for (int k = 0; k < 4; k++)
        if (nbr[k] >= 0 && mask[nbr[k]] && label[nbr[k]] < 0) {
          label[nbr[k]] = ncomp;
          stack[top++] = nbr[k];
        }
    }
    ncomp++;
  }
  return ncomp;
}

frond_status frond__leaf_petiole(frond_index n, const double *uvw, double spacing,
                                 unsigned char *keep, frond_index *removed, frond_error *err)
{
  *removed = 0;
  double box[4] = {INFINITY, -INFINITY, INFINITY, -INFINITY};
  frond_index m = 0;
  for (frond_index i = 0; i < n; i++) {
    if (!keep[i]) continue;
    box[0] = fmin(box[0], uvw[3 * i]), box[1] = fmax(box[1], uvw[3 * i]);
    box[2] = fmin(box[2], uvw[3 * i + 1]), box[3] = fmax(box[3], uvw[3 * i + 1]);
    m++;
  }
  if (m < 50) return FROND_OK;
  grid G;
  G.cell = 1.5 * spacing;
  double ext = fmax(box[1] - box[0], box[3] - box[2]);
  if (!(G.cell > 0) || ext / G.cell > 4000) G.cell = ext / 4000; /* a bounded raster */
  G.x0 = box[0] - 2 * G.cell;
  G.y0 = box[2] - 2 * G.cell;
  G.nx = (frond_index)((box[1] - G.x0) / G.cell) + 3;
  G.ny = (frond_index)((box[3] - G.y0) / G.cell) + 3;
  frond_index ncell = G.nx * G.ny;
  unsigned char *occ = frond__calloc_array(ncell, 1), *open = frond__calloc_array(ncell, 1);
  double *dist = frond__malloc_array(ncell, sizeof *dist);
  frond_index *label = frond__malloc_array(ncell, sizeof *label);
  frond_index *stack = frond__malloc_array(ncell, sizeof *stack);
  frond_status st = FROND_ERR_NOMEM;
  if (!occ || !open || !dist || !label || !stack) goto done;
  for (frond_index i = 0; i < n; i++)
    if (keep[i]) occ[cell_of(&G, uvw[3 * i], uvw[3 * i + 1])] = 1;
  /* close the raster's pinholes (cells the scan lines skipped): a dilation
   * by one cell and an erosion back */
  if (distance_transform(&G, occ, 0, dist) != FROND_OK) goto done;
  for (frond_index c = 0; c < ncell; c++) open[c] = dist[c] <= 2.0;
  if (distance_transform(&G, open, 1, dist) != FROND_OK) goto done;
  for (frond_index c = 0; c < ncell; c++) occ[c] = dist[c] > 2.0;
  /* the blade's width: twice the largest inscribed radius */
  if (distance_transform(&G, occ, 1, dist) != FROND_OK) goto done;
  double rmax = 0;
  for (frond_index c = 0; c < ncell; c++) rmax = fmax(rmax, dist[c]);
  rmax = sqrt(rmax);
  /* a petiole is a few percent of the blade's width wide: open by 18% of
   * the inscribed radius (at least 3 cells) */
  double r = fmax(3.0, 0.18 * rmax);
  for (frond_index c = 0; c < ncell; c++) open[c] = dist[c] > r * r;
  /* keep the largest piece of the eroded blade, dilate it back */
  frond_index ncomp = components(&G, open, label, stack);
  if (ncomp == 0) {
    st = FROND_OK;
    goto done;
  }
  frond_index *size = frond__calloc_array(ncomp, sizeof *size);
  if (!size) goto done;
  for (frond_index c = 0; c < ncell; c++)
    if (label[c] >= 0) size[label[c]]++;
  frond_index big = 0;
  for (frond_index k = 1; k < ncomp; k++)
    if (size[k] > size[big]) big = k;
  free(size);
  for (frond_index c = 0; c < ncell; c++) open[c] = label[c] == big;
  if (distance_transform(&G, open, 0, dist) != FROND_OK) goto done;
  /* cells of the blade: within r of the eroded blade; the rest of the
   * raster's leaf is cut off, and keeps the parts that stay within 3.5 r */
  unsigned char *cut = open; /* reuse: cut-off cells */
  for (frond_index c = 0; c < ncell; c++) cut[c] = occ[c] && dist[c] > (r + 1) * (r + 1);
  ncomp = components(&G, cut, label, stack);
  double *reach = frond__calloc_array(ncomp > 0 ? ncomp : 1, sizeof *reach);
  if (!reach) goto done;
  for (frond_index c = 0; c < ncell; c++)
    if (label[c] >= 0) reach[label[c]] = fmax(reach[label[c]], sqrt(dist[c]));
  frond_index cut_points = 0;
  for (frond_index i = 0; i < n; i++) {
    if (!keep[i]) continue;
    frond_index c = cell_of(&G, uvw[3 * i], uvw[3 * i + 1]);
    cut_points += label[c] >= 0 && reach[label[c]] > PETIOLE_REACH * r;
  }
  /* a petiole is a small part of a scan: a cut of over a quarter of the
   * points means the outline is not a blade with a stalk (two leaves, a
   * lobed or strongly curved outline), and nothing is trimmed */
  if (cut_points <= m / 4)
    for (frond_index i = 0; i < n; i++) {
      if (!keep[i]) continue;
      frond_index c = cell_of(&G, uvw[3 * i], uvw[3 * i + 1]);
      if (label[c] >= 0 && reach[label[c]] > PETIOLE_REACH * r) {
        keep[i] = 0;
        (*removed)++;
      }
    }
  free(reach);
  st = FROND_OK;
done:
  if (st == FROND_ERR_NOMEM) frond__fail(err, st, "out of memory in the petiole trim");
  free(occ), free(open), free(dist), free(label), free(stack);
  return st;
}
