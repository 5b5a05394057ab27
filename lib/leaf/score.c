/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Scoring and measuring the fitted leaf: the seed's Table 1 figures, the
 * noise floor, the surface and projected areas. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <math.h>
#include <stdlib.h>

#include "leaf_impl.h"

/* Dunavant's 7-point rule, exact for degree 5: barycentric points and
 * weights summing to 1. */
static const double quad_pts[7][3] = {
  {1.0 / 3, 1.0 / 3, 1.0 / 3},
  {0.059715871789770, 0.470142064105115, 0.470142064105115},
  {0.470142064105115, 0.059715871789770, 0.470142064105115},
  {0.470142064105115, 0.470142064105115, 0.059715871789770},
  {0.797426985353087, 0.101286507323456, 0.101286507323456},
  {0.101286507323456, 0.797426985353087, 0.101286507323456},
  {0.101286507323456, 0.101286507323456, 0.797426985353087}};
static const double quad_w[7] = {0.225,
                                 0.132394152788506, 0.132394152788506, 0.132394152788506,
                                 0.125939180544827, 0.125939180544827, 0.125939180544827};

/* The surface area: the integral of |S_s x S_t| over the mesh in (s, t)
 * (sqrt(1 + |grad w|^2) for a height field), each triangle split at its
 * centroid into the Clough-Tocher micro triangles, on each of which every
 * coordinate is one cubic. */
frond_status frond__leaf_area(const frond_leaf *L, const frond_mesh *m, double *area,
                              double *projected, frond_error *err)
{
  frond_index nt = frond_mesh_ntriangles(m);
  const frond_index *tri = frond_mesh_triangles(m);
  const double *xy = frond_mesh_xy(m);
  frond_index nq = nt * 3 * 7;
  double *q = frond__malloc_array(2 * nq, sizeof *q), *P = frond__malloc_array(3 * nq, sizeof *P);
  double *ds = frond__malloc_array(3 * nq, sizeof *ds), *dt = frond__malloc_array(3 * nq, sizeof *dt);
  double *wa = frond__malloc_array(nq, sizeof *wa);
  if (!q || !P || !ds || !dt || !wa) {
    free(q), free(P), free(ds), free(dt), free(wa);
    return frond__fail(err, FROND_ERR_NOMEM, "out of memory measuring the area");
  }
  double proj = 0;
  frond_index k = 0;
  for (frond_index t = 0; t < nt; t++) {
    const double *p[3] = {xy + 2 * tri[3 * t], xy + 2 * tri[3 * t + 1], xy + 2 * tri[3 * t + 2]};
    double c[2] = {(p[0][0] + p[1][0] + p[2][0]) / 3, (p[0][1] + p[1][1] + p[2][1]) / 3};
    for (int s = 0; s < 3; s++) {
      const double *a = p[s], *b = p[(s + 1) % 3];
      double ar = 0.5 * fabs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
      proj += ar;
      for (int j = 0; j < 7; j++, k++) {
        const double *l = quad_pts[j];
        q[2 * k] = l[0] * a[0] + l[1] * b[0] + l[2] * c[0];
        q[2 * k + 1] = l[0] * a[1] + l[1] * b[1] + l[2] * c[1];
        wa[k] = quad_w[j] * ar;
      }
    }
  }
  frond_status st = frond__leaf_surface_eval(L, nq, q, P, ds, dt);
  double s = 0;
  if (st >= 0)
    for (frond_index j = 0; j < nq; j++) {
      double e = frond__leaf_area_element(ds + 3 * j, dt + 3 * j, NULL);
      if (isfinite(P[3 * j]) && isfinite(e)) s += wa[j] * e;
    }
  free(q), free(P), free(ds), free(dt), free(wa);
  if (st < 0)
    return frond__fail(err, st, "evaluating the area: %s",
                       st == FROND_ERR_NOMEM ? "out of memory" : frond_interp_last_message(L->interp));
  *area = s;
  *projected = proj;
  return FROND_OK;
}

/* 1.4826 x the median magnitude of the finite v[i] with role[i] tested:
 * the RMS of normal noise, not moved by a few stray points. */
static double robust_rms(frond_index n, const double *v, const unsigned char *role, double *tmp)
{
  frond_index m = 0;
  for (frond_index i = 0; i < n; i++)
    if (role[i] == FROND_LEAF_TESTED && isfinite(v[i])) tmp[m++] = fabs(v[i]);
  return m ? 1.4826 * frond__median(tmp, m) : NAN;
}

/* The figures across the surface: the tested points' distances to it
 * (dist), and the noise floor they compare with, the leave-one-out
 * residuals of local quadratics in space along their own normal (res). */
static void across(frond_leaf *L, const double *dist, const double *res, double *tmp)
{
  frond_leaf_report *R = &L->report;
  frond_index n = L->n;
  double ss = 0;
  frond_index m = 0;
  for (frond_index i = 0; i < n; i++)
    if (L->role[i] == FROND_LEAF_TESTED && isfinite(dist[i])) ss += dist[i] * dist[i], m++;
  R->distance_rms = m ? sqrt(ss / (double)m) : NAN;
  R->distance_robust = robust_rms(n, dist, L->role, tmp);
  R->noise_normal = robust_rms(n, res, L->role, tmp);
  frond_index far = 0;
  for (frond_index i = 0; i < n; i++)
    far += L->role[i] == FROND_LEAF_TESTED && isfinite(dist[i]) && fabs(dist[i]) > 5 * R->noise_normal;
  R->far_share = m ? (double)far / (double)m : NAN;
}

frond_status frond__leaf_score(frond_leaf *L, const double *loo, const double *normal_res)
{
  frond_leaf_report *R = &L->report;
  frond_index n = L->n;
  L->fit = frond__malloc_array(n, sizeof *L->fit);
  L->error = frond__malloc_array(n, sizeof *L->error);
  L->nearest = frond__malloc_array(3 * n, sizeof *L->nearest);
  L->role = malloc((size_t)n);
  double *P = frond__malloc_array(3 * n, sizeof *P), *dist = frond__malloc_array(n, sizeof *dist);
  frond_status st = FROND_OK;
  if (!L->fit || !L->error || !L->nearest || !L->role || !P || !dist) {
    st = frond__fail(&L->err, FROND_ERR_NOMEM, "out of memory scoring the fit");
    goto done;
  }
  if ((st = frond__leaf_surface_eval(L, n, L->param, P, NULL, NULL)) < 0) {
    frond__fail(&L->err, st, "evaluating the fit: %s",
                st == FROND_ERR_NOMEM ? "out of memory" : frond_interp_last_message(L->interp));
    goto done;
  }
  if ((st = frond__leaf_nearest(L, n, L->uvw, L->param, dist, L->nearest, &L->err)) != FROND_OK)
    goto done;
  for (frond_index i = 0; i < n; i++) {
    L->role[i] = isfinite(P[3 * i]) ? FROND_LEAF_TESTED : FROND_LEAF_OUTSIDE;
    /* the seed's error is the height difference over the point; across a
     * surface that overhangs there is no "over", and the error is the
     * distance along the normal (surface minus point) */
    if (L->report.parametric) {
      if (!isfinite(dist[i])) L->role[i] = FROND_LEAF_OUTSIDE; /* no normal there */
      L->fit[i] = L->nearest[3 * i + 2];
      L->error[i] = L->role[i] == FROND_LEAF_TESTED ? -dist[i] : NAN;
    } else {
      L->fit[i] = P[3 * i + 2];
      L->error[i] = L->fit[i] - L->uvw[3 * i + 2];
    }
  }
  frond_index nn = frond_mesh_npoints(L->mesh);
  for (frond_index i = 0; i < nn; i++) L->role[L->node_point[i]] = FROND_LEAF_NODE;
  double lo = INFINITY, hi = -INFINITY, ss = 0, mx = 0, noise = 0;
  frond_index tested = 0, outside = 0;
  for (frond_index i = 0; i < n; i++) {
    if (L->role[i] == FROND_LEAF_OUTSIDE) outside++;
    if (L->role[i] != FROND_LEAF_TESTED) continue;
    double w = L->uvw[3 * i + 2], e = L->error[i];
    lo = fmin(lo, w), hi = fmax(hi, w);
    ss += e * e;
    mx = fmax(mx, fabs(e));
    if (isfinite(loo[i])) noise += loo[i] * loo[i];
    tested++;
  }
  R->points_tested = tested;
  R->outside_points = outside;
  R->height_range = tested > 1 ? hi - lo : NAN;
  R->rms = tested ? sqrt(ss / (double)tested) : NAN;
  R->max_error = tested ? mx : NAN;
  R->noise_rms = tested ? sqrt(noise / (double)tested) : NAN;
  /* a flat scan (every tested height equal) has no range to scale by: an
   * exact fit scores 0 there, any error infinitely much */
  double range = R->height_range;
  R->scaled_rms = range > 0 ? R->rms / range : R->rms == 0 ? 0 : INFINITY;
  R->scaled_max = range > 0 ? R->max_error / range : R->max_error == 0 ? 0 : INFINITY;
  R->noise_floor = range > 0 ? R->noise_rms / range : R->noise_rms == 0 ? 0 : INFINITY;
  /* boundary points: the mesh's vertices on its boundary edges */
  const frond_index *tri = frond_mesh_triangles(L->mesh), *nb = frond_mesh_neighbors(L->mesh);
  unsigned char *onb = calloc((size_t)nn, 1);
  if (!onb) {
    st = frond__fail(&L->err, FROND_ERR_NOMEM, "out of memory");
    goto done;
  }
  for (frond_index t = 0; t < frond_mesh_ntriangles(L->mesh); t++)
    for (int k = 0; k < 3; k++)
      if (nb[3 * t + k] < 0) onb[tri[3 * t + (k + 1) % 3]] = onb[tri[3 * t + (k + 2) % 3]] = 1;
  R->boundary_points = 0;
  for (frond_index i = 0; i < nn; i++) R->boundary_points += onb[i];
  free(onb);
  if ((st = frond__leaf_area(L, L->mesh, &R->surface_area, &R->projected_area, &L->err)) != FROND_OK)
    goto done;
  across(L, dist, normal_res, P); /* P: scratch now */
  L->dist = dist;
  dist = NULL;
done:
  free(P), free(dist);
  return st;
}
