/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The polynomial part of the RBF system: frame, monomials, unisolvency. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/blas.h"
#include "../core/internal.h"
#include "basis.h"
#include "frond/points.h"
#include "frond/rbf.h"

int frond_poly_count(int degree) { return degree < 0 ? 0 : (degree + 1) * (degree + 2) / 2; }

void frond__frame_of(frond_index n, const double *xy, frond__frame *f)
{
  double b[4];
  frond__bbox(n, xy, b);
  f->cx = 0.5 * (b[0] + b[1]);
  f->cy = 0.5 * (b[2] + b[3]);
  f->scale = 0.5 * fmax(b[1] - b[0], b[3] - b[2]);
  if (!(f->scale > 0)) f->scale = 1.0;
}

void frond__frame_apply(const frond__frame *f, frond_index n, const double *xy, double *u)
{
  for (frond_index i = 0; i < n; i++) {
    u[2 * i] = (xy[2 * i] - f->cx) / f->scale;
    u[2 * i + 1] = (xy[2 * i + 1] - f->cy) / f->scale;
  }
}

void frond__poly_eval2(int degree, double u, double v, double *p, double *pu, double *pv,
                       double *puu, double *puv, double *pvv)
{
  /* powers up to FROND__DEGREE_MAX; up[a] = u^a */
  double up[FROND__DEGREE_MAX + 1], vp[FROND__DEGREE_MAX + 1];
  up[0] = vp[0] = 1;
  for (int a = 1; a <= degree && a <= FROND__DEGREE_MAX; a++) {
    up[a] = up[a - 1] * u;
    vp[a] = vp[a - 1] * v;
  }
  int k = 0;
  for (int d = 0; d <= degree && d <= FROND__DEGREE_MAX; d++) {
    for (int b = 0; b <= d; b++) {
      int a = d - b;
      if (p) p[k] = up[a] * vp[b];
      if (pu) pu[k] = a > 0 ? a * up[a - 1] * vp[b] : 0.0;
      if (pv) pv[k] = b > 0 ? b * up[a] * vp[b - 1] : 0.0;
      if (puu) puu[k] = a > 1 ? a * (a - 1) * up[a - 2] * vp[b] : 0.0;
      if (puv) puv[k] = a > 0 && b > 0 ? a * b * up[a - 1] * vp[b - 1] : 0.0;
      if (pvv) pvv[k] = b > 1 ? b * (b - 1) * up[a] * vp[b - 2] : 0.0;
      k++;
    }
  }
}

void frond__poly_eval(int degree, double u, double v, double *p, double *pu, double *pv,
                      double *plap)
{
  if (!plap) {
    frond__poly_eval2(degree, u, v, p, pu, pv, NULL, NULL, NULL);
    return;
  }
  double puu[FROND__POLY_MAX], pvv[FROND__POLY_MAX];
  frond__poly_eval2(degree, u, v, p, pu, pv, puu, NULL, pvv);
  int np = frond_poly_count(degree);
  for (int k = 0; k < np; k++) plap[k] = puu[k] + pvv[k];
}

frond_status frond__check_unisolvent(frond_index n, const double *xy, int degree,
                                     const frond__frame *f, frond_error *err)
{
  int np = frond_poly_count(degree);
  if (np == 0) return FROND_OK;
  if (degree > FROND__DEGREE_MAX)
    return frond__fail(err, FROND_ERR_INVALID, "polynomial degree %d is above the maximum %d",
                       degree, FROND__DEGREE_MAX);
  if (n < np)
    return frond__fail(err, FROND_ERR_NOT_UNISOLVENT,
                       "%lld sites cannot determine a degree-%d polynomial (%d coefficients)",
                       (long long)n, degree, np);
  /* The Gram matrix P^T P of the scaled monomials; its eigenvalues tell
   * whether P has full column rank (np <= 28, so this is cheap). */
  double G[FROND__POLY_MAX * FROND__POLY_MAX], p[FROND__POLY_MAX];
  memset(G, 0, sizeof G);
  for (frond_index i = 0; i < n; i++) {
    frond__poly_eval(degree, (xy[2 * i] - f->cx) / f->scale, (xy[2 * i + 1] - f->cy) / f->scale,
                     p, NULL, NULL, NULL);
    for (int a = 0; a < np; a++)
      for (int b = 0; b < np; b++) G[a + b * np] += p[a] * p[b];
  }
  enum { LWORK = 1 + 6 * FROND__POLY_MAX + 2 * FROND__POLY_MAX * FROND__POLY_MAX,
         LIWORK = 3 + 5 * FROND__POLY_MAX };
  double w[FROND__POLY_MAX], work[LWORK];
  int nn = np, lwork = LWORK, iwork[LIWORK], liwork = LIWORK, info = 0;
  dsyevd_("N", "L", &nn, G, &nn, w, work, &lwork, iwork, &liwork, &info, 1, 1);
  if (info != 0) return frond__fail(err, FROND_ERR_LAPACK, "dsyevd failed (info %d)", info);
  /* the scaled monomials of degree d span about 10^-d of their range on
   * a unit box: the threshold follows that */
  double tol = 1e-12;
  for (int d = 4; d <= degree; d++) tol *= 1e-2;
  if (!(w[0] > tol * w[np - 1]))
    return frond__fail(err, FROND_ERR_NOT_UNISOLVENT,
                       "sites are not unisolvent for degree-%d polynomials (%s): "
                       "use a lower --degree",
                       degree, degree == 1 ? "they are collinear" : "they lie on a low-degree curve");
  return FROND_OK;
}

frond_status frond__check_distinct(frond_index n, const double *xy, frond_error *err)
{
  frond_points *p = NULL;
  frond_status st = frond_points_create(&p, n, 0, xy, NULL, err);
  if (st < 0) return st;
  frond_index a = -1, b = -1;
  st = frond_points_find_duplicate(p, &a, &b, err);
  frond_points_destroy(&p);
  if (st == FROND_ERR_DUPLICATE)
    return frond__fail(err, st, "sites %lld and %lld coincide at (%g, %g)", (long long)a,
                       (long long)b, xy[2 * a], xy[2 * a + 1]);
  return st;
}
