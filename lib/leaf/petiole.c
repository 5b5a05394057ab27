/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The petiole trim: a stalk found on the raster of the projected points
 * and cut off the blade. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "leaf_impl.h"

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

/* A stalk keeps its width along its length; a blade's tip tapers to a
 * point.  Each cut-off piece that reaches far enough is cut by distance
 * from the blade (over the piece's own range of distances) into thirds,
 * and the width of the middle and the far third measured on their scan
 * points: the spread across the third's principal axis (the root of the
 * covariance's smaller eigenvalue).  A piece is a stalk when its far third
 * keeps at least STALK_WIDTH of its middle third's width.  A tip that
 * narrows linearly keeps about half of it, an acuminate tip less; a stalk
 * about all (on the shared scans' petioles and the synthetic ones, 0.75
 * and more).  A third with fewer than 3 points (a few points beyond a gap
 * in the raster) shows no stalk.  Pieces that are no stalk get reach 0, so
 * that nothing of them is cut. */
#define STALK_WIDTH 0.7

static frond_status stalks(const grid *G, const frond_index *label, frond_index ncomp,
                           const double *dist, double r, double *reach, frond_index n,
                           const double *uvw, const unsigned char *keep)
{
  /* per piece and third: count, sums of x, y, xx, xy, yy */
  enum { NSUM = 6 };
  frond_index nc = ncomp > 0 ? ncomp : 1;
  double *sum = frond__calloc_array(nc * 3 * NSUM, sizeof *sum);
  double *s0 = frond__malloc_array(nc, sizeof *s0); /* each piece's nearest distance */
  if (!sum || !s0) {
    free(sum), free(s0);
    return FROND_ERR_NOMEM;
  }
  const double limit = PETIOLE_REACH * r;
  for (frond_index k = 0; k < nc; k++) s0[k] = INFINITY;
  for (frond_index c = 0; c < G->nx * G->ny; c++)
    if (label[c] >= 0) s0[label[c]] = fmin(s0[label[c]], sqrt(dist[c]));
  for (frond_index i = 0; i < n; i++) {
    if (!keep[i]) continue;
    frond_index c = cell_of(G, uvw[3 * i], uvw[3 * i + 1]), k = label[c];
    if (k < 0 || !(reach[k] > limit) || !(reach[k] > s0[k])) continue;
    int third = (int)(3 * (sqrt(dist[c]) - s0[k]) / (reach[k] - s0[k]));
    third = third < 0 ? 0 : third > 2 ? 2 : third;
    /* coordinates from the raster's corner: small numbers, no cancellation */
    double x = uvw[3 * i] - G->x0, y = uvw[3 * i + 1] - G->y0, *q = sum + (k * 3 + third) * NSUM;
    q[0] += 1, q[1] += x, q[2] += y, q[3] += x * x, q[4] += x * y, q[5] += y * y;
  }
  for (frond_index k = 0; k < ncomp; k++) {
    if (!(reach[k] > limit)) continue;
    double w[3];
    for (int t = 0; t < 3; t++) {
      const double *q = sum + (k * 3 + t) * NSUM;
      if (q[0] < 3) {
        w[t] = NAN;
        continue;
      }
      double mx = q[1] / q[0], my = q[2] / q[0];
      double a = q[3] / q[0] - mx * mx, b = q[4] / q[0] - mx * my, d = q[5] / q[0] - my * my;
      double lmin = 0.5 * (a + d) - sqrt(0.25 * (a - d) * (a - d) + b * b);
      w[t] = sqrt(fmax(lmin, 0));
    }
    if (!(w[2] >= STALK_WIDTH * w[1])) reach[k] = 0; /* NaN: not measured, no stalk */
  }
  free(sum), free(s0);
  return FROND_OK;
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
  if ((st = stalks(&G, label, ncomp, dist, r, reach, n, uvw, keep)) != FROND_OK) {
    free(reach);
    goto done;
  }
  /* a leaf has one petiole: of the stalks, the one that reaches farthest
   * (a blade part that also passes is not cut) */
  frond_index best = -1;
  for (frond_index k = 0; k < ncomp; k++)
    if (reach[k] > PETIOLE_REACH * r && (best < 0 || reach[k] > reach[best])) best = k;
  /* and the rest of the stalk across gaps in the scan (a sparse stalk
   * falls apart on the raster): the cut pieces on its side of the blade
   * (their centres within 25 degrees of its, seen from the blade's) that
   * lie between the blade and it or beyond 80% of its reach */
  double *from = frond__malloc_array(ncomp > 0 ? ncomp : 1, sizeof *from);
  double *cen = frond__calloc_array(3 * (ncomp > 0 ? ncomp : 1), sizeof *cen);
  if (!from || !cen) {
    free(reach), free(from), free(cen);
    goto done;
  }
  double bc[3] = {0, 0, 0}; /* the blade's cells: count, sums of i and j */
  for (frond_index k = 0; k < ncomp; k++) from[k] = INFINITY;
  for (frond_index c = 0; c < ncell; c++) {
    double ci = (double)(c % G.nx), cj = (double)(c / G.nx);
    if (label[c] >= 0) {
      double *q = cen + 3 * label[c];
      from[label[c]] = fmin(from[label[c]], sqrt(dist[c]));
      q[0] += 1, q[1] += ci, q[2] += cj;
    } else if (occ[c]) {
      bc[0] += 1, bc[1] += ci, bc[2] += cj;
    }
  }
  double dir[2] = {0, 0};
  if (best >= 0 && bc[0] > 0) {
    dir[0] = cen[3 * best + 1] / cen[3 * best] - bc[1] / bc[0];
    dir[1] = cen[3 * best + 2] / cen[3 * best] - bc[2] / bc[0];
  }
  for (frond_index k = 0; k < ncomp; k++) {
    if (k == best) continue;
    int along = 0;
    if (best >= 0 && bc[0] > 0 && (reach[k] <= from[best] || from[k] >= 0.8 * reach[best])) {
      double d[2] = {cen[3 * k + 1] / cen[3 * k] - bc[1] / bc[0], cen[3 * k + 2] / cen[3 * k] - bc[2] / bc[0]};
      double dn = hypot(d[0], d[1]) * hypot(dir[0], dir[1]);
      along = dn > 0 && d[0] * dir[0] + d[1] * dir[1] >= cos(25 * M_PI / 180) * dn;
    }
    reach[k] = along ? reach[best] : 0;
  }
  free(from), free(cen);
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
