/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The leaf's reference plane and the tests made in its frame: spacing and
 * folds. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/blas.h"
#include "leaf_impl.h"

/* Eigenvalues (ascending, in ev) and eigenvectors (the columns of a,
 * overwritten) of a symmetric 3x3 matrix; LAPACK's info. */
static int sym3_eigen(double a[9], double ev[3])
{
  int three = 3, info = 0, lwork = 64, liwork = 32, iwork[32];
  double work[64];
  dsyevd_("V", "U", &three, a, &three, ev, work, &lwork, iwork, &liwork, &info, 1, 1);
  return info;
}

int frond__leaf_local_axes(int m, const frond_index *idx, const double *xyz, double axes[9])
{
  double c[3] = {0, 0, 0}, dmax = 0;
  for (int j = 0; j < m; j++)
    for (int d = 0; d < 3; d++) c[d] += xyz[3 * idx[j] + d];
  for (int d = 0; d < 3; d++) c[d] /= m;
  for (int j = 0; j < m; j++)
    for (int d = 0; d < 3; d++) dmax = fmax(dmax, fabs(xyz[3 * idx[j] + d] - c[d]));
  if (!(dmax > 0) || !isfinite(dmax)) return -1;
  /* deviations scaled by a power of two to magnitudes near 1 (see below) */
  const int e = -ilogb(dmax);
  double a[9] = {0}, ev[3];
  for (int j = 0; j < m; j++) {
    double p[3];
    for (int d = 0; d < 3; d++) p[d] = ldexp(xyz[3 * idx[j] + d] - c[d], e);
    for (int r = 0; r < 3; r++)
      for (int s = 0; s < 3; s++) a[3 * r + s] += p[r] * p[s];
  }
  if (sym3_eigen(a, ev) != 0 || !(ev[1] > 1e-12 * ev[2])) return -1;
  for (int k = 0; k < 3; k++)
    for (int d = 0; d < 3; d++) axes[3 * k + d] = a[3 * (2 - k) + d];
  return 0;
}

frond_status frond__leaf_plane(frond_index n, const double *xyz, const unsigned char *keep,
                               double origin[3], double rotation[9], frond_error *err)
{
  double c[3] = {0, 0, 0};
  frond_index m = 0;
  for (frond_index i = 0; i < n; i++) {
    if (keep && !keep[i]) continue;
    for (int d = 0; d < 3; d++) c[d] += xyz[3 * i + d];
    m++;
  }
  if (m < 3) return frond__fail(err, FROND_ERR_TOO_FEW, "fewer than 3 points for a plane");
  for (int d = 0; d < 3; d++) c[d] /= (double)m;
  /* The covariance's eigenvectors are the SVD's right singular vectors of
   * the centred points; the 3x3 eigenproblem is the cheap way to them.  The
   * deviations are scaled by a power of two (exactly) to magnitudes near 1,
   * so that their products neither underflow nor overflow at any units. */
  double dmax = 0;
  for (frond_index i = 0; i < n; i++) {
    if (keep && !keep[i]) continue;
    for (int d = 0; d < 3; d++) dmax = fmax(dmax, fabs(xyz[3 * i + d] - c[d]));
  }
  const int e = dmax > 0 && isfinite(dmax) ? -ilogb(dmax) : 0;
  double a[9] = {0};
  for (frond_index i = 0; i < n; i++) {
    if (keep && !keep[i]) continue;
    double p[3] = {ldexp(xyz[3 * i] - c[0], e), ldexp(xyz[3 * i + 1] - c[1], e),
                   ldexp(xyz[3 * i + 2] - c[2], e)};
    for (int r = 0; r < 3; r++)
      for (int s = 0; s < 3; s++) a[3 * r + s] += p[r] * p[s];
  }
  double ev[3];
  int info = sym3_eigen(a, ev);
  if (info != 0) return frond__fail(err, FROND_ERR_LAPACK, "dsyevd failed (info %d)", info);
  /* A scan must spread in two directions: points on one line (a width
   * below 1e-6 of the length) or at one spot have no plane to fit, and the
   * steps after this one would search them for neighbours in vain. */
  if (!(ev[2] > 0))
    return frond__fail(err, FROND_ERR_INVALID, "all %lld scan points coincide", (long long)m);
  if (!(ev[1] > 1e-12 * ev[2]))
    return frond__fail(err, FROND_ERR_INVALID,
                       "the scan points lie on a line (width %.3g against length %.3g)",
                       ldexp(sqrt(fmax(ev[1], 0) / (double)m), -e),
                       ldexp(sqrt(ev[2] / (double)m), -e));
  /* eigenvalues ascend: column 2 is the longest axis, column 0 the normal */
  double axis[3][3];
  for (int k = 0; k < 3; k++)
    for (int d = 0; d < 3; d++) axis[k][d] = a[3 * (2 - k) + d];
  /* Sign each in-plane axis by the third moment along it: a property of
   * the cloud, so that moving the scan moves the frame with it. */
  for (int k = 0; k < 2; k++) {
    double m3 = 0;
    for (frond_index i = 0; i < n; i++) {
      if (keep && !keep[i]) continue;
      double t = 0;
      for (int d = 0; d < 3; d++) t += ldexp(xyz[3 * i + d] - c[d], e) * axis[k][d];
      m3 += t * t * t;
    }
    if (m3 < 0)
      for (int d = 0; d < 3; d++) axis[k][d] = -axis[k][d];
  }
  /* a right-handed frame: normal = u x v */
  axis[2][0] = axis[0][1] * axis[1][2] - axis[0][2] * axis[1][1];
  axis[2][1] = axis[0][2] * axis[1][0] - axis[0][0] * axis[1][2];
  axis[2][2] = axis[0][0] * axis[1][1] - axis[0][1] * axis[1][0];
  memcpy(origin, c, sizeof c);
  for (int k = 0; k < 3; k++)
    for (int d = 0; d < 3; d++) rotation[3 * k + d] = axis[k][d];
  return FROND_OK;
}

void frond_leaf_to_plane(const frond_leaf_report *r, frond_index n, const double *xyz, double *uvw)
{
  for (frond_index i = 0; i < n; i++) {
    double p[3] = {xyz[3 * i] - r->origin[0], xyz[3 * i + 1] - r->origin[1],
                   xyz[3 * i + 2] - r->origin[2]};
    for (int k = 0; k < 3; k++)
      uvw[3 * i + k] = r->rotation[3 * k] * p[0] + r->rotation[3 * k + 1] * p[1] +
                       r->rotation[3 * k + 2] * p[2];
  }
}

void frond_leaf_to_scanner(const frond_leaf_report *r, frond_index n, const double *uvw, double *xyz)
{
  for (frond_index i = 0; i < n; i++) {
    double p[3] = {uvw[3 * i], uvw[3 * i + 1], uvw[3 * i + 2]};
    for (int d = 0; d < 3; d++)
      xyz[3 * i + d] = r->origin[d] + r->rotation[d] * p[0] + r->rotation[3 + d] * p[1] +
                       r->rotation[6 + d] * p[2];
  }
}

enum { SPACING_K = 8 };

double frond__leaf_spacing(const frond__grid *g, frond_index n, const double *uvw)
{
  double *d = frond__malloc_array(n, sizeof *d);
  if (!d) return NAN;
  frond_index idx[SPACING_K];
  for (frond_index i = 0; i < n; i++) {
    int m = frond__grid_knn(g, uvw[3 * i], uvw[3 * i + 1], SPACING_K, idx, NULL);
    double best = INFINITY;
    for (int j = 0; j < m; j++) {
      if (idx[j] == i) continue;
      double dx = uvw[3 * idx[j]] - uvw[3 * i], dy = uvw[3 * idx[j] + 1] - uvw[3 * i + 1],
             dz = uvw[3 * idx[j] + 2] - uvw[3 * i + 2];
      double r = hypot(hypot(dx, dy), dz); /* squares would underflow below 1e-154 */
      if (r > 0 && r < best) best = r;
    }
    d[i] = best;
  }
  double med = frond__median(d, n);
  free(d);
  return med;
}

enum { FOLD_K = 13 };
#define FOLD_RATIO 8.0

double frond__leaf_fold_fraction(const frond__grid *g, frond_index n, const double *uvw,
                                 double spacing)
{
  frond_index idx[FOLD_K];
  double d2[FOLD_K];
  frond_index folded = 0;
  for (frond_index i = 0; i < n; i++) {
    int m = frond__grid_knn(g, uvw[3 * i], uvw[3 * i + 1], FOLD_K, idx, d2);
    for (int j = 0; j < m; j++) {
      double dw = fabs(uvw[3 * idx[j] + 2] - uvw[3 * i + 2]);
      if (dw > FOLD_RATIO * (sqrt(d2[j]) + spacing)) {
        folded++;
        break;
      }
    }
  }
  return n > 0 ? (double)folded / (double)n : 0.0;
}

enum { STEEP_K = 30 };

double frond__leaf_steep_fraction(const frond__kdtree *t, frond_index n, const double *xyz,
                                  const unsigned char *keep, const double normal[3])
{
  frond_index idx[STEEP_K], m = 0, steep = 0;
  for (frond_index i = 0; i < n; i++) {
    if (keep && !keep[i]) continue;
    double axes[9];
    int k = frond__kdtree_knn(t, xyz + 3 * i, STEEP_K, idx, NULL);
    if (frond__leaf_local_axes(k, idx, xyz, axes) != 0) continue;
    double c = fabs(axes[6] * normal[0] + axes[7] * normal[1] + axes[8] * normal[2]);
    m++;
    steep += c < 0.5; /* the local normal over 60 degrees from the plane's */
  }
  return m ? (double)steep / (double)m : 0;
}
