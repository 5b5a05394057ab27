/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* How far the scan lies from the fitted surface, measured across it: each
 * point's distance to its nearest surface point, beside the seed's height
 * differences (which count a steep part's error too high).  The nearest
 * point of a height field w = f(u, v) to p is where p - S(u, v) is normal
 * to the surface: Gauss-Newton on |S(u, v) - p|^2 from p's own (u, v),
 * with J = [1 0; 0 1; f_u f_v], every point's step in one batch of
 * evaluations. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "leaf_impl.h"

enum { NEWTON_STEPS = 8, HALVINGS = 4 };

frond_status frond__leaf_surface_distance(const frond_interp *it, frond_index n, const double *uvw,
                                          double *dist, frond_error *err)
{
  double *q = frond__malloc_array(2 * n, sizeof *q), *t = frond__malloc_array(2 * n, sizeof *t);
  double *f = frond__malloc_array(n, sizeof *f), *g = frond__malloc_array(2 * n, sizeof *g);
  double *ft = frond__malloc_array(n, sizeof *ft), *gt = frond__malloc_array(2 * n, sizeof *gt);
  double *step = frond__malloc_array(2 * n, sizeof *step);
  frond_status st = FROND_OK;
  if (!q || !t || !f || !g || !ft || !gt || !step) {
    st = frond__fail(err, FROND_ERR_NOMEM, "out of memory measuring distances");
    goto done;
  }
  for (frond_index i = 0; i < n; i++) q[2 * i] = uvw[3 * i], q[2 * i + 1] = uvw[3 * i + 1];
  if ((st = frond_interp_eval(it, n, q, f, g)) < 0) goto fail;
  for (int k = 0; k < NEWTON_STEPS; k++) {
    /* the Gauss-Newton step of every point (0 outside the surface) */
    for (frond_index i = 0; i < n; i++) {
      double fu = g[2 * i], fv = g[2 * i + 1];
      step[2 * i] = step[2 * i + 1] = 0;
      if (!isfinite(f[i]) || !isfinite(fu) || !isfinite(fv)) continue;
      double r[3] = {q[2 * i] - uvw[3 * i], q[2 * i + 1] - uvw[3 * i + 1], f[i] - uvw[3 * i + 2]};
      double a = 1 + fu * fu, b = fu * fv, c = 1 + fv * fv, det = a * c - b * b;
      double ju = r[0] + fu * r[2], jv = r[1] + fv * r[2];
      step[2 * i] = -(c * ju - b * jv) / det;
      step[2 * i + 1] = -(a * jv - b * ju) / det;
    }
    /* taken where it stays on the surface and does not lengthen the
     * distance, else halved */
    for (int h = 0; h < HALVINGS; h++) {
      for (frond_index i = 0; i < 2 * n; i++) t[i] = q[i] + step[i];
      if ((st = frond_interp_eval(it, n, t, ft, gt)) < 0) goto fail;
      for (frond_index i = 0; i < n; i++) {
        if (step[2 * i] == 0 && step[2 * i + 1] == 0) continue;
        double d0 = 0, d1 = 0;
        for (int a = 0; a < 2; a++) {
          double e0 = q[2 * i + a] - uvw[3 * i + a], e1 = t[2 * i + a] - uvw[3 * i + a];
          d0 += e0 * e0, d1 += e1 * e1;
        }
        d0 += (f[i] - uvw[3 * i + 2]) * (f[i] - uvw[3 * i + 2]);
        d1 += (ft[i] - uvw[3 * i + 2]) * (ft[i] - uvw[3 * i + 2]);
        if (isfinite(ft[i]) && d1 <= d0) {
          q[2 * i] = t[2 * i], q[2 * i + 1] = t[2 * i + 1];
          f[i] = ft[i], g[2 * i] = gt[2 * i], g[2 * i + 1] = gt[2 * i + 1];
          step[2 * i] = step[2 * i + 1] = 0;
        } else {
          step[2 * i] *= 0.5, step[2 * i + 1] *= 0.5;
        }
      }
    }
  }
  /* the distance along the normal at the nearest point: signed, + above */
  for (frond_index i = 0; i < n; i++) {
    double fu = g[2 * i], fv = g[2 * i + 1];
    if (!isfinite(f[i]) || !isfinite(fu) || !isfinite(fv)) {
      dist[i] = NAN;
      continue;
    }
    double r[3] = {uvw[3 * i] - q[2 * i], uvw[3 * i + 1] - q[2 * i + 1], uvw[3 * i + 2] - f[i]};
    dist[i] = (-fu * r[0] - fv * r[1] + r[2]) / sqrt(1 + fu * fu + fv * fv);
  }
  st = FROND_OK;
  goto done;
fail:
  frond__fail(err, st, "measuring distances: %s", frond_interp_last_message(it));
done:
  free(q), free(t), free(f), free(g), free(ft), free(gt), free(step);
  return st;
}
