/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Local polynomial fits of the scan: smoothed node values and the noise
 * floor.  The 6x6 normal equations are solved here by hand: one LAPACK call
 * per tiny system costs more than the solve, and in scaled local
 * coordinates the normal equations are well enough conditioned for a
 * quadratic (the pivot test below drops the degree when they are not). */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <math.h>
#include <stdlib.h>

#include "leaf_impl.h"

/* Cholesky solve of the leading nb x nb block of the 6x6 system a x = b in
 * place; 0 when a pivot falls below 1e-10 of its diagonal (degenerate). */
static int cholesky_solve(double a[6][6], double b[6], int nb)
{
  for (int j = 0; j < nb; j++) {
    double d = a[j][j];
    for (int k = 0; k < j; k++) d -= a[j][k] * a[j][k];
    if (!(d > 1e-10 * a[j][j])) return 0;
    d = sqrt(d);
    a[j][j] = d;
    for (int i = j + 1; i < nb; i++) {
      double s = a[i][j];
      for (int k = 0; k < j; k++) s -= a[i][k] * a[j][k];
      a[i][j] = s / d;
    }
  }
  for (int i = 0; i < nb; i++) {
    double s = b[i];
    for (int k = 0; k < i; k++) s -= a[i][k] * b[k];
    b[i] = s / a[i][i];
  }
  for (int i = nb - 1; i >= 0; i--) {
    double s = b[i];
    for (int k = i + 1; k < nb; k++) s -= a[k][i] * b[k];
    b[i] = s / a[i][i];
  }
  return 1;
}

/* The fit's coefficients in the local coordinates ((x - x0) h, (y - y0) h)
 * with h = 1 / the largest distance; unused terms are 0.  Returns the degree
 * (-1: none). */
static int local_poly_coef(const double *uvw, const frond_index *idx, int m, const double *wt,
                           double x0, double y0, double coef[6], double *scale)
{
  double h = 0;
  for (int j = 0; j < m; j++) {
    double dx = uvw[3 * idx[j]] - x0, dy = uvw[3 * idx[j] + 1] - y0;
    h = fmax(h, dx * dx + dy * dy);
  }
  h = h > 0 ? 1.0 / sqrt(h) : 1.0;
  double a[6][6] = {{0}}, b[6] = {0};
  for (int j = 0; j < m; j++) {
    double x = (uvw[3 * idx[j]] - x0) * h, y = (uvw[3 * idx[j] + 1] - y0) * h;
    double p[6] = {1, x, y, x * x, x * y, y * y};
    double w = wt ? wt[j] : 1.0, f = uvw[3 * idx[j] + 2];
    for (int r = 0; r < 6; r++) {
      double wp = w * p[r];
      b[r] += wp * f;
      for (int c = 0; c <= r; c++) a[r][c] += wp * p[c];
    }
  }
  for (int r = 0; r < 6; r++)
    for (int c = r + 1; c < 6; c++) a[r][c] = a[c][r];
  static const int terms[3] = {6, 3, 1};
  for (int t = 0; t < 3; t++) {
    if (m < terms[t]) continue;
    double aa[6][6], bb[6];
    for (int r = 0; r < 6; r++) {
      bb[r] = b[r];
      for (int c = 0; c < 6; c++) aa[r][c] = a[r][c];
    }
    if (cholesky_solve(aa, bb, terms[t])) {
      for (int r = 0; r < 6; r++) coef[r] = r < terms[t] ? bb[r] : 0;
      *scale = h;
      return 2 - t;
    }
  }
  for (int r = 0; r < 6; r++) coef[r] = NAN;
  *scale = h;
  return -1;
}

int frond__local_poly(const double *uvw, const frond_index *idx, int m, const double *wt,
                      double x0, double y0, double *value)
{
  double coef[6], h;
  int deg = local_poly_coef(uvw, idx, m, wt, x0, y0, coef, &h);
  *value = coef[0];
  return deg;
}

enum { ROBUST_PASSES = 2 };

frond_status frond__leaf_smooth(const frond__grid *g, const double *uvw, int k, frond_index m,
                                const frond_index *q, double *value, frond_error *err)
{
  if (k > LEAF_KNN_MAX) k = LEAF_KNN_MAX;
  if (k < 6) return frond__fail(err, FROND_ERR_INVALID, "smooth.k must be at least 6");
#pragma omp parallel for schedule(dynamic, 64) if (m > 2000)
  for (frond_index i = 0; i < m; i++) {
    frond_index idx[LEAF_KNN_MAX];
    double d2[LEAF_KNN_MAX], wt[LEAF_KNN_MAX], res[LEAF_KNN_MAX];
    double x0 = uvw[3 * q[i]], y0 = uvw[3 * q[i] + 1];
    int nb = frond__grid_knn(g, x0, y0, k, idx, d2);
    double h2 = 1.21 * d2[nb - 1];
    double base[LEAF_KNN_MAX];
    for (int j = 0; j < nb; j++) {
      double t = h2 > 0 ? sqrt(d2[j] / h2) : 0;
      double c = 1 - t * t * t;
      base[j] = wt[j] = c * c * c; /* tricube */
    }
    double coef[6], hs;
    local_poly_coef(uvw, idx, nb, wt, x0, y0, coef, &hs);
    /* Tukey's biweight on the fit's residuals (scale 6 MADs): a stray point
     * that the outlier test let through cannot pull a node */
    for (int pass = 0; pass < ROBUST_PASSES && isfinite(coef[0]); pass++) {
      double tmp[LEAF_KNN_MAX];
      for (int j = 0; j < nb; j++) {
        double x = (uvw[3 * idx[j]] - x0) * hs, y = (uvw[3 * idx[j] + 1] - y0) * hs;
        double p = coef[0] + coef[1] * x + coef[2] * y + coef[3] * x * x + coef[4] * x * y +
                   coef[5] * y * y;
        tmp[j] = res[j] = fabs(uvw[3 * idx[j] + 2] - p);
      }
      double s = 6.0 * 1.4826 * frond__median(tmp, nb);
      if (!(s > 0)) break;
      for (int j = 0; j < nb; j++) {
        double u = res[j] / s;
        wt[j] = base[j] * (u < 1 ? (1 - u * u) * (1 - u * u) : 0);
      }
      local_poly_coef(uvw, idx, nb, wt, x0, y0, coef, &hs);
    }
    double v = coef[0];
    value[i] = v;
  }
  return FROND_OK;
}

frond_status frond__leaf_loo_residuals(const frond__grid *g, frond_index n, const double *uvw,
                                       int k, double *res, frond_error *err)
{
  if (k + 1 > LEAF_KNN_MAX) return frond__fail(err, FROND_ERR_INVALID, "noise.k too large");
  if (k < 6) return frond__fail(err, FROND_ERR_INVALID, "noise.k must be at least 6");
#pragma omp parallel for schedule(static) if (n > 4000)
  for (frond_index i = 0; i < n; i++) {
    frond_index idx[LEAF_KNN_MAX + 1];
    double x0 = uvw[3 * i], y0 = uvw[3 * i + 1];
    int nb = frond__grid_knn(g, x0, y0, k + 1, idx, NULL);
    /* leave the point itself out (it is normally first; a coincident twin
     * may come before it) */
    int w = 0;
    for (int j = 0; j < nb; j++)
      if (idx[j] != i) idx[w++] = idx[j];
    if (w > k) w = k;
    double v;
    frond__local_poly(uvw, idx, w, NULL, x0, y0, &v);
    res[i] = v - uvw[3 * i + 2];
  }
  return FROND_OK;
}
