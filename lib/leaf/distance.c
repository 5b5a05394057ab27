/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The fitted surface as a map from the parameters to the plane frame, and
 * how far the scan lies from it, measured across it: each point's distance
 * to its nearest surface point, beside the seed's height differences
 * (which count a steep part's error too high).  The nearest point of
 * S(s, t) to p is where p - S is normal to the surface: Gauss-Newton on
 * |S(s, t) - p|^2 from p's own parameters, J = [S_s S_t], every point's
 * step in one batch of evaluations. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "leaf_impl.h"

enum { NEWTON_STEPS = 8, HALVINGS = 4 };

frond_status frond__leaf_surface_eval(const frond_leaf *L, frond_index m, const double *st,
                                      double *p, double *ds, double *dt)
{
  const frond_interp *part[3] = {L->part[0], L->part[1], L->interp};
  return frond__surface_parts_eval(part, m, st, p, ds, dt);
}

frond_status frond__surface_parts_eval(const frond_interp *const part[3], frond_index m,
                                       const double *st, double *p, double *ds, double *dt)
{
  double *val = frond__malloc_array(m ? m : 1, sizeof *val);
  double *grad = frond__malloc_array(2 * (m ? m : 1), sizeof *grad);
  frond_status rc = FROND_OK;
  if (!val || !grad) {
    free(val), free(grad);
    return FROND_ERR_NOMEM;
  }
  for (int c = 2; c >= 0 && rc >= 0; c--) {
    const frond_interp *it = part[c];
    if (it) {
      rc = frond_interp_eval(it, m, st, val, ds || dt ? grad : NULL);
      if (rc < 0) break;
      for (frond_index i = 0; i < m; i++) {
        p[3 * i + c] = val[i];
        if (ds) ds[3 * i + c] = grad[2 * i];
        if (dt) dt[3 * i + c] = grad[2 * i + 1];
      }
    } else { /* a height field: S = (s, t, w(s, t)) */
      for (frond_index i = 0; i < m; i++) {
        p[3 * i + c] = st[2 * i + c];
        if (ds) ds[3 * i + c] = c == 0;
        if (dt) dt[3 * i + c] = c == 1;
      }
    }
  }
  /* a point where any coordinate is undefined is outside the surface */
  for (frond_index i = 0; i < m && rc >= 0; i++)
    if (!isfinite(p[3 * i] + p[3 * i + 1] + p[3 * i + 2]))
      p[3 * i] = p[3 * i + 1] = p[3 * i + 2] = NAN;
  free(val), free(grad);
  return rc < 0 ? rc : FROND_OK;
}

double frond__leaf_area_element(const double *a, const double *b, double *normal)
{
  double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  double len = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
  if (normal)
    for (int k = 0; k < 3; k++) normal[k] = len > 0 ? c[k] / len : NAN;
  return len;
}

static double dist2(const double *a, const double *b)
{
  double s = 0;
  for (int k = 0; k < 3; k++) s += (a[k] - b[k]) * (a[k] - b[k]);
  return s;
}

frond_status frond__leaf_nearest(const frond_leaf *L, frond_index n, const double *uvw,
                                 const double *start, double *dist, double *nearest,
                                 frond_error *err)
{
  double *q = frond__malloc_array(2 * n, sizeof *q), *t = frond__malloc_array(2 * n, sizeof *t);
  double *S = frond__malloc_array(3 * n, sizeof *S), *Ss = frond__malloc_array(3 * n, sizeof *Ss);
  double *St = frond__malloc_array(3 * n, sizeof *St), *T = frond__malloc_array(3 * n, sizeof *T);
  double *Ts = frond__malloc_array(3 * n, sizeof *Ts), *Tt = frond__malloc_array(3 * n, sizeof *Tt);
  double *step = frond__malloc_array(2 * n, sizeof *step);
  frond_status st = FROND_OK;
  if (!q || !t || !S || !Ss || !St || !T || !Ts || !Tt || !step) {
    st = frond__fail(err, FROND_ERR_NOMEM, "out of memory measuring distances");
    goto done;
  }
  memcpy(q, start, (size_t)(2 * n) * sizeof *q);
  if ((st = frond__leaf_surface_eval(L, n, q, S, Ss, St)) < 0) goto fail;
  for (int k = 0; k < NEWTON_STEPS; k++) {
    /* the Gauss-Newton step of every point (0 outside the surface) */
    for (frond_index i = 0; i < n; i++) {
      const double *a = Ss + 3 * i, *b = St + 3 * i, *s = S + 3 * i, *p = uvw + 3 * i;
      step[2 * i] = step[2 * i + 1] = 0;
      if (!isfinite(s[0]) || !isfinite(a[0] + a[1] + a[2] + b[0] + b[1] + b[2])) continue;
      double r[3] = {s[0] - p[0], s[1] - p[1], s[2] - p[2]};
      double aa = a[0] * a[0] + a[1] * a[1] + a[2] * a[2], ab = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
      double bb = b[0] * b[0] + b[1] * b[1] + b[2] * b[2], det = aa * bb - ab * ab;
      double ja = a[0] * r[0] + a[1] * r[1] + a[2] * r[2], jb = b[0] * r[0] + b[1] * r[1] + b[2] * r[2];
      if (!(det > 0)) continue;
      step[2 * i] = -(bb * ja - ab * jb) / det;
      step[2 * i + 1] = -(aa * jb - ab * ja) / det;
    }
    /* taken where it stays on the surface and does not lengthen the
     * distance, else halved */
    for (int h = 0; h < HALVINGS; h++) {
      for (frond_index i = 0; i < 2 * n; i++) t[i] = q[i] + step[i];
      if ((st = frond__leaf_surface_eval(L, n, t, T, Ts, Tt)) < 0) goto fail;
      for (frond_index i = 0; i < n; i++) {
        if (step[2 * i] == 0 && step[2 * i + 1] == 0) continue;
        if (isfinite(T[3 * i]) && dist2(T + 3 * i, uvw + 3 * i) <= dist2(S + 3 * i, uvw + 3 * i)) {
          q[2 * i] = t[2 * i], q[2 * i + 1] = t[2 * i + 1];
          memcpy(S + 3 * i, T + 3 * i, 3 * sizeof *S);
          memcpy(Ss + 3 * i, Ts + 3 * i, 3 * sizeof *S);
          memcpy(St + 3 * i, Tt + 3 * i, 3 * sizeof *S);
          step[2 * i] = step[2 * i + 1] = 0;
        } else {
          step[2 * i] *= 0.5, step[2 * i + 1] *= 0.5;
        }
      }
    }
  }
  /* the distance along the normal at the nearest point: signed, + on the
   * side the normal S_s x S_t points to */
  for (frond_index i = 0; i < n; i++) {
    double nrm[3];
    const double *s = S + 3 * i, *p = uvw + 3 * i;
    if (!isfinite(s[0]) || !(frond__leaf_area_element(Ss + 3 * i, St + 3 * i, nrm) > 0)) {
      dist[i] = NAN;
      if (nearest) nearest[3 * i] = nearest[3 * i + 1] = nearest[3 * i + 2] = NAN;
      continue;
    }
    dist[i] = (p[0] - s[0]) * nrm[0] + (p[1] - s[1]) * nrm[1] + (p[2] - s[2]) * nrm[2];
    if (nearest) memcpy(nearest + 3 * i, s, 3 * sizeof *s);
  }
  st = FROND_OK;
  goto done;
fail:
  frond__fail(err, st, "measuring distances: %s",
              st == FROND_ERR_NOMEM ? "out of memory" : frond_interp_last_message(L->interp));
done:
  free(q), free(t), free(S), free(Ss), free(St), free(T), free(Ts), free(Tt), free(step);
  return st;
}
