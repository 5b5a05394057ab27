/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Franke's shape parameter c = 1.25 D / sqrt(n), D the diameter of the
 * minimal enclosing circle, found exactly by Welzl's algorithm (the
 * iterative move-to-front form, expected O(n) after a random shuffle). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "shape_impl.h"

typedef struct circle {
  double x, y, r;
} circle;

/* Inside, with a relative slack so that points on the circle count. */
static int inside(const circle *c, double px, double py)
{
  double d = hypot(px - c->x, py - c->y);
  return d <= c->r * (1 + 1e-12) + 1e-300;
}

static circle from2(const double *a, const double *b)
{
  circle c = {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0};
  c.r = 0.5 * hypot(a[0] - b[0], a[1] - b[1]);
  return c;
}

/* The circle through three points; for (nearly) collinear points the circle
 * on the farthest pair, which then encloses the third. */
static circle from3(const double *a, const double *b, const double *c)
{
  double bx = b[0] - a[0], by = b[1] - a[1], cx = c[0] - a[0], cy = c[1] - a[1];
  double d = 2 * (bx * cy - by * cx);
  double scale = (bx * bx + by * by) * (cx * cx + cy * cy);
  if (fabs(d) * fabs(d) <= 1e-24 * scale || d == 0) {
    circle ab = from2(a, b), ac = from2(a, c), bc = from2(b, c);
    circle best = ab;
    if (ac.r > best.r) best = ac;
    if (bc.r > best.r) best = bc;
    return best;
  }
  double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
  double ux = (cy * b2 - by * c2) / d, uy = (bx * c2 - cx * b2) / d;
  circle out = {a[0] + ux, a[1] + uy, hypot(ux, uy)};
  return out;
}

frond_status frond_min_enclosing_circle(frond_index n, const double *xy, double *cx, double *cy,
                                        double *radius, frond_error *err)
{
  if (n < 1 || !xy || !cx || !cy || !radius)
    return frond__fail(err, FROND_ERR_INVALID, "min_enclosing_circle: needs at least one site");
  double *p = frond__malloc_array(2 * n, sizeof(double));
  if (!p) return frond__fail(err, FROND_ERR_NOMEM, "out of memory");
  /* in the unit box: the circle tests square products of coordinates, which
   * underflow below 1e-150 and overflow above 1e150 */
  double b[4];
  frond__bbox(n, xy, b);
  double ox = 0.5 * (b[0] + b[1]), oy = 0.5 * (b[2] + b[3]);
  double sc = 0.5 * fmax(b[1] - b[0], b[3] - b[2]);
  if (!(sc > 0) || !isfinite(sc)) sc = 1;
  for (frond_index i = 0; i < n; i++) {
    p[2 * i] = (xy[2 * i] - ox) / sc;
    p[2 * i + 1] = (xy[2 * i + 1] - oy) / sc;
  }
  /* A fixed-seed shuffle: the expected-linear bound needs a random order, and
   * a local generator keeps the library deterministic and free of globals. */
  unsigned long long s = 0x9E3779B97F4A7C15ULL ^ (unsigned long long)n;
  for (frond_index i = n - 1; i > 0; i--) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    frond_index j = (frond_index)((s >> 33) % (unsigned long long)(i + 1));
    double tx = p[2 * i], ty = p[2 * i + 1];
    p[2 * i] = p[2 * j];
    p[2 * i + 1] = p[2 * j + 1];
    p[2 * j] = tx;
    p[2 * j + 1] = ty;
  }
  circle c = {p[0], p[1], 0};
  for (frond_index i = 1; i < n; i++) {
    if (inside(&c, p[2 * i], p[2 * i + 1])) continue;
    c = (circle){p[2 * i], p[2 * i + 1], 0};
    for (frond_index j = 0; j < i; j++) {
      if (inside(&c, p[2 * j], p[2 * j + 1])) continue;
      c = from2(p + 2 * i, p + 2 * j);
      for (frond_index k = 0; k < j; k++) {
        if (inside(&c, p[2 * k], p[2 * k + 1])) continue;
        c = from3(p + 2 * i, p + 2 * j, p + 2 * k);
      }
    }
  }
  free(p);
  *cx = ox + sc * c.x;
  *cy = oy + sc * c.y;
  *radius = sc * c.r;
  return FROND_OK;
}

frond_status frond__franke_c(frond_index n, const double *xy, double *c, frond_error *err)
{
  double cx, cy, r;
  frond_status st = frond_min_enclosing_circle(n, xy, &cx, &cy, &r, err);
  if (st < 0) return st;
  if (!(r > 0)) return frond__fail(err, FROND_ERR_DUPLICATE, "franke: all sites coincide");
  *c = 1.25 * (2 * r) / sqrt((double)n);
  return FROND_OK;
}

static frond_status franke_choose(const frond_shape_problem *p, frond_shape_result *res,
                                  frond_error *err)
{
  return frond__franke_c(p->n, p->xy, &res->c, err);
}

const frond_shape frond__shape_franke_desc = {
    .name = "franke",
    .description = "c = 1.25 D / sqrt(n), D the diameter of the minimal enclosing circle",
    .needs_values = 0,
    .choose = franke_choose,
};
