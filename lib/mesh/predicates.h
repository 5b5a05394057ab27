/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Exact geometric predicates: the floating-point filter (stage A of Shewchuk's
 * adaptive scheme) inline, so that the triangulation's hot loops pay a call
 * only for the rare near-degenerate case.  Not installed. */
#ifndef FROND_MESH_PREDICATES_H
#define FROND_MESH_PREDICATES_H

#include <float.h>
#include <math.h>

#include "frond/mesh.h"

/* Half an ulp of 1: the relative rounding error of one IEEE double operation. */
#define FROND__EPS (DBL_EPSILON * 0.5)
#define FROND__CCW_BOUND_A ((3.0 + 16.0 * FROND__EPS) * FROND__EPS)
#define FROND__ICC_BOUND_A ((10.0 + 96.0 * FROND__EPS) * FROND__EPS)

/* Stages B-D, entered when the filter cannot decide; detsum / permanent are
 * the magnitudes the filter already computed. */
double frond__orient2d_adapt(const double *a, const double *b, const double *c, double detsum);
double frond__incircle_adapt(const double *a, const double *b, const double *c, const double *d,
                             double permanent);

/* The entry points for differences of a magnitude that the stages could
 * underflow or overflow in: the points are scaled by a power of two
 * (exactly) so that the largest difference is near 1, which keeps the
 * sign and scales the determinant by a power of four (orient2d) or of
 * sixteen (incircle). */
double frond__orient2d_rescaled(const double *a, const double *b, const double *c);
double frond__incircle_rescaled(const double *a, const double *b, const double *c,
                                const double *d);

/* Differences whose products (orient2d) and fourth powers (incircle),
 * roundoff tails included, stay normal and finite. */
#define FROND__CCW_RANGE(m) ((m) >= 0x1p-400 && (m) <= 0x1p+500)
#define FROND__ICC_RANGE(m) ((m) >= 0x1p-180 && (m) <= 0x1p+250)

static inline double frond__orient2d(const double *a, const double *b, const double *c)
{
  double acx = a[0] - c[0], bcy = b[1] - c[1], acy = a[1] - c[1], bcx = b[0] - c[0];
  double m = fmax(fmax(fabs(acx), fabs(bcy)), fmax(fabs(acy), fabs(bcx)));
  if (!FROND__CCW_RANGE(m)) return m == 0 ? 0.0 : frond__orient2d_rescaled(a, b, c);
  double detleft = acx * bcy;
  double detright = acy * bcx;
  double det = detleft - detright, detsum;
  /* opposite signs (or a zero) cannot cancel: the rounded sign is right */
  if (detleft > 0) {
    if (detright <= 0) return det;
    detsum = detleft + detright;
  } else if (detleft < 0) {
    if (detright >= 0) return det;
    detsum = -detleft - detright;
  } else {
    return det;
  }
  double bound = FROND__CCW_BOUND_A * detsum;
  if (det >= bound || -det >= bound) return det;
  return frond__orient2d_adapt(a, b, c, detsum);
}

static inline double frond__incircle(const double *a, const double *b, const double *c,
                                     const double *d)
{
  double adx = a[0] - d[0], bdx = b[0] - d[0], cdx = c[0] - d[0];
  double ady = a[1] - d[1], bdy = b[1] - d[1], cdy = c[1] - d[1];
  double m = fmax(fmax(fmax(fabs(adx), fabs(bdx)), fmax(fabs(cdx), fabs(ady))),
                  fmax(fabs(bdy), fabs(cdy)));
  if (!FROND__ICC_RANGE(m)) return m == 0 ? 0.0 : frond__incircle_rescaled(a, b, c, d);
  double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy, alift = adx * adx + ady * ady;
  double cdxady = cdx * ady, adxcdy = adx * cdy, blift = bdx * bdx + bdy * bdy;
  double adxbdy = adx * bdy, bdxady = bdx * ady, clift = cdx * cdx + cdy * cdy;
  double det = alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy) + clift * (adxbdy - bdxady);
  double permanent = (fabs(bdxcdy) + fabs(cdxbdy)) * alift +
                     (fabs(cdxady) + fabs(adxcdy)) * blift +
                     (fabs(adxbdy) + fabs(bdxady)) * clift;
  double bound = FROND__ICC_BOUND_A * permanent;
  if (det > bound || -det > bound) return det;
  return frond__incircle_adapt(a, b, c, d, permanent);
}

#endif
