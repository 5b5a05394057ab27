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

static inline double frond__orient2d(const double *a, const double *b, const double *c)
{
  double detleft = (a[0] - c[0]) * (b[1] - c[1]);
  double detright = (a[1] - c[1]) * (b[0] - c[0]);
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
