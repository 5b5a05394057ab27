/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Domains for PDEs: the square, the disk and the simple polygon (built, read from a file,
 * measured, transformed), and the exact membership test.  The polygon's simplicity check is in
 * polygon_simple.c. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "../mesh/predicates.h"
#include "frond/points.h"
#include "domain_impl.h"
#include "polygon_simple.h"

#define COORD_MAX 1e300

static int bad_coord(double v) { return !isfinite(v) || fabs(v) > COORD_MAX; }

/* A power of two near 1 / v (v > 0 finite): v times it lies in [0.5, 1). */
static double inverse_pow2(double v)
{
  int e;
  frexp(v, &e);
  return ldexp(1.0, -e);
}

frond_status frond_domain_square(frond_domain **out, double x0, double y0, double side,
                                 frond_error *err)
{
  if (!out) return frond__fail(err, FROND_ERR_INVALID, "square: no output handle");
  *out = NULL;
  if (bad_coord(x0) || bad_coord(y0) || bad_coord(side))
    return frond__fail(err, FROND_ERR_INVALID,
                       "square: corner and side must be finite and within 1e300 in magnitude");
  if (!(side > 0)) return frond__fail(err, FROND_ERR_INVALID, "square: side must be > 0");
  double x1 = x0 + side, y1 = y0 + side;
  if (bad_coord(x1) || bad_coord(y1))
    return frond__fail(err, FROND_ERR_INVALID, "square: reaches beyond 1e300 in magnitude");
  /* a side below the corner's resolution would make a square of no extent */
  if (!(x1 > x0) || !(y1 > y0))
    return frond__fail(err, FROND_ERR_INVALID,
                       "square: side %g is below the resolution of the corner coordinates", side);
  frond_domain *d = calloc(1, sizeof *d);
  if (!d) return frond__fail(err, FROND_ERR_NOMEM, "square: out of memory");
  d->kind = FROND__DOMAIN_SQUARE;
  d->x0 = x0;
  d->y0 = y0;
  d->x1 = x1;
  d->y1 = y1;
  d->side = side;
  d->area = side * side;
  d->perimeter = 4 * side;
  d->box[0] = x0;
  d->box[1] = x1;
  d->box[2] = y0;
  d->box[3] = y1;
  *out = d;
  return FROND_OK;
}

frond_status frond_domain_disk(frond_domain **out, double cx, double cy, double radius,
                               frond_error *err)
{
  if (!out) return frond__fail(err, FROND_ERR_INVALID, "disk: no output handle");
  *out = NULL;
  if (bad_coord(cx) || bad_coord(cy) || bad_coord(radius))
    return frond__fail(err, FROND_ERR_INVALID,
                       "disk: centre and radius must be finite and within 1e300 in magnitude");
  if (!(radius > 0)) return frond__fail(err, FROND_ERR_INVALID, "disk: radius must be > 0");
  if (bad_coord(fabs(cx) + radius) || bad_coord(fabs(cy) + radius))
    return frond__fail(err, FROND_ERR_INVALID, "disk: reaches beyond 1e300 in magnitude");
  frond_domain *d = calloc(1, sizeof *d);
  if (!d) return frond__fail(err, FROND_ERR_NOMEM, "disk: out of memory");
  d->kind = FROND__DOMAIN_DISK;
  d->cx = cx;
  d->cy = cy;
  d->r = radius;
  d->rscale = inverse_pow2(radius);
  d->area = FROND__PI * radius * radius;
  d->perimeter = 2 * FROND__PI * radius;
  d->box[0] = cx - radius;
  d->box[1] = cx + radius;
  d->box[2] = cy - radius;
  d->box[3] = cy + radius;
  *out = d;
  return FROND_OK;
}

/* ---- the polygon ---------------------------------------------------------------------- */

static frond_index strip_of(const frond_domain *d, double y)
{
  double t = (y - d->sy0) / d->sh;
  if (!(t > 0)) return 0;
  if (t >= (double)d->nstrip) return d->nstrip - 1;
  return (frond_index)t;
}

/* Bucket the edges in horizontal strips.  The strip of a height is a monotone function of it
 * (rounding is monotone), so an edge whose closed y-range holds y is listed in y's strip
 * whatever the rounding.  Fewer strips are taken when long edges would make the lists large,
 * which keeps the memory O(nv). */
static frond_status build_strips(frond_domain *d, frond_error *err)
{
  frond_index nv = d->nv;
  const double *v = d->xy;
  d->sy0 = d->box[2];
  frond_index nstrip = nv;
  double total;
  for (;;) {
    d->nstrip = nstrip;
    d->sh = (d->box[3] - d->box[2]) / (double)nstrip;
    if (!(d->sh > 0)) d->sh = 1.0; /* cannot happen for a polygon of positive area */
    total = 0;
    for (frond_index i = 0; i < nv; i++) {
      frond_index j = (i + 1) % nv;
      frond_index k0 = strip_of(d, fmin(v[2 * i + 1], v[2 * j + 1]));
      frond_index k1 = strip_of(d, fmax(v[2 * i + 1], v[2 * j + 1]));
      total += (double)(k1 - k0 + 1);
    }
    if (total <= 16.0 * (double)nv + 64.0 || nstrip == 1) break;
    nstrip = nstrip / 2 > 1 ? nstrip / 2 : 1;
  }
  d->strip_start = frond__calloc_array(nstrip + 1, sizeof *d->strip_start);
  d->strip_edge = frond__malloc_array((frond_index)total, sizeof *d->strip_edge);
  if (!d->strip_start || !d->strip_edge)
    return frond__fail(err, FROND_ERR_NOMEM, "polygon: out of memory for %lld vertices",
                       (long long)nv);
  for (frond_index i = 0; i < nv; i++) {
    frond_index j = (i + 1) % nv;
    frond_index k0 = strip_of(d, fmin(v[2 * i + 1], v[2 * j + 1]));
    frond_index k1 = strip_of(d, fmax(v[2 * i + 1], v[2 * j + 1]));
    for (frond_index k = k0; k <= k1; k++) d->strip_start[k + 1]++;
  }
  for (frond_index k = 0; k < nstrip; k++) d->strip_start[k + 1] += d->strip_start[k];
  frond_index *fill = frond__malloc_array(nstrip, sizeof *fill);
  if (!fill) return frond__fail(err, FROND_ERR_NOMEM, "polygon: out of memory");
  memcpy(fill, d->strip_start, sizeof *fill * (size_t)nstrip);
  for (frond_index i = 0; i < nv; i++) {
    frond_index j = (i + 1) % nv;
    frond_index k0 = strip_of(d, fmin(v[2 * i + 1], v[2 * j + 1]));
    frond_index k1 = strip_of(d, fmax(v[2 * i + 1], v[2 * j + 1]));
    for (frond_index k = k0; k <= k1; k++) d->strip_edge[fill[k]++] = i;
  }
  free(fill);
  return FROND_OK;
}

/* Box, perimeter, signed area and strips of d->xy (d->nv vertices).  The shoelace sum runs on
 * differences from vertex 0 scaled by a power of two, so that neither its products nor its
 * cancellation depend on where or how large the polygon is. */
static frond_status polygon_finish(frond_domain *d, frond_error *err)
{
  frond_index nv = d->nv;
  const double *v = d->xy;
  frond__bbox(nv, v, d->box);
  double ext = fmax(d->box[1] - d->box[0], d->box[3] - d->box[2]);
  double s = inverse_pow2(ext);
  double sum = 0, per = 0;
  for (frond_index i = 0; i < nv; i++) {
    frond_index j = (i + 1) % nv;
    double ax = (v[2 * i] - v[0]) * s, ay = (v[2 * i + 1] - v[1]) * s;
    double bx = (v[2 * j] - v[0]) * s, by = (v[2 * j + 1] - v[1]) * s;
    sum += ax * by - ay * bx;
    per += hypot(v[2 * j] - v[2 * i], v[2 * j + 1] - v[2 * i + 1]);
  }
  d->orient = sum > 0 ? 1 : -1;
  d->area = fabs(sum) * 0.5 / s / s;
  d->perimeter = per;
  return build_strips(d, err);
}

void frond_domain_destroy(frond_domain **d)
{
  if (!d || !*d) return;
  free((*d)->xy);
  free((*d)->strip_start);
  free((*d)->strip_edge);
  free(*d);
  *d = NULL;
}

frond_status frond_domain_polygon(frond_domain **out, frond_index nv, const double *xy,
                                  frond_error *err)
{
  if (!out) return frond__fail(err, FROND_ERR_INVALID, "polygon: no output handle");
  *out = NULL;
  if (nv < 3)
    return frond__fail(err, FROND_ERR_INVALID, "polygon needs at least 3 vertices, got %lld",
                       (long long)nv);
  if (!xy) return frond__fail(err, FROND_ERR_INVALID, "polygon: no vertices");
  for (frond_index i = 0; i < 2 * nv; i++)
    if (bad_coord(xy[i]))
      return frond__fail(err, FROND_ERR_INVALID,
                         "polygon vertex %lld: coordinate %g is not finite or beyond 1e300",
                         (long long)(i / 2), xy[i]);
  frond_status st = frond__polygon_check_simple(nv, xy, err);
  if (st != FROND_OK) return st;
  frond_domain *d = calloc(1, sizeof *d);
  if (!d) return frond__fail(err, FROND_ERR_NOMEM, "polygon: out of memory");
  d->kind = FROND__DOMAIN_POLYGON;
  d->nv = nv;
  d->xy = frond__malloc_array(2 * nv, sizeof *d->xy);
  if (!d->xy) {
    frond_domain_destroy(&d);
    return frond__fail(err, FROND_ERR_NOMEM, "polygon: out of memory for %lld vertices",
                       (long long)nv);
  }
  memcpy(d->xy, xy, sizeof *xy * 2 * (size_t)nv);
  st = polygon_finish(d, err);
  if (st != FROND_OK) {
    frond_domain_destroy(&d);
    return st;
  }
  *out = d;
  return FROND_OK;
}

frond_status frond_domain_read_polygon(frond_domain **out, const char *path, frond_error *err)
{
  if (!out) return frond__fail(err, FROND_ERR_INVALID, "polygon: no output handle");
  *out = NULL;
  if (!path) return frond__fail(err, FROND_ERR_INVALID, "polygon: no file name");
  frond_points *pts = NULL;
  frond_status st = frond_points_read(&pts, path, FROND_READ_XY, 0, err);
  if (st != FROND_OK) return st; /* the reader's messages start with the file's name */
  frond_index n = frond_points_count(pts);
  const double *xy = frond_points_xy(pts);
  /* a closed outline repeats its first vertex last */
  if (n >= 2 && xy[2 * (n - 1)] == xy[0] && xy[2 * (n - 1) + 1] == xy[1]) n--;
  st = frond_domain_polygon(out, n, xy, err);
  frond_points_destroy(&pts);
  if (st != FROND_OK) frond__error_prefix(err, path);
  return st;
}

double frond_domain_area(const frond_domain *d) { return d ? d->area : NAN; }
double frond_domain_perimeter(const frond_domain *d) { return d ? d->perimeter : NAN; }

static int polygon_contains(const frond_domain *d, double x, double y)
{
  const double p[2] = {x, y};
  const double *v = d->xy;
  frond_index k = strip_of(d, y), nv = d->nv;
  int inside = 0;
  for (frond_index t = d->strip_start[k]; t < d->strip_start[k + 1]; t++) {
    frond_index i = d->strip_edge[t], j = i + 1 == nv ? 0 : i + 1;
    const double *a = v + 2 * i, *b = v + 2 * j;
    int up = a[1] <= y && y < b[1], down = b[1] <= y && y < a[1];
    int on_span = fmin(a[1], b[1]) <= y && y <= fmax(a[1], b[1]) && fmin(a[0], b[0]) <= x &&
                  x <= fmax(a[0], b[0]);
    if (!up && !down && !on_span) continue;
    double o = frond__orient2d(a, b, p);
    if (o == 0 && on_span) return 1; /* on the edge: the closed domain holds it */
    /* a crossing of the ray from p towards +x: p left of an upward edge, right of a
     * downward one (half-open in y, so that a vertex on the ray counts once) */
    if ((up && o > 0) || (down && o < 0)) inside ^= 1;
  }
  return inside;
}

int frond_domain_contains(const frond_domain *d, double x, double y)
{
  if (!d || !isfinite(x) || !isfinite(y)) return 0;
  if (x < d->box[0] || x > d->box[1] || y < d->box[2] || y > d->box[3]) return 0;
  switch (d->kind) {
  case FROND__DOMAIN_SQUARE: return 1; /* the box test was the square's */
  case FROND__DOMAIN_DISK: {
    double dx = (x - d->cx) * d->rscale, dy = (y - d->cy) * d->rscale, r = d->r * d->rscale;
    return dx * dx + dy * dy <= r * r;
  }
  case FROND__DOMAIN_POLYGON: return polygon_contains(d, x, y);
  }
  return 0;
}

void frond__domain_unit_frame(const frond_domain *d, double *tx, double *ty, double *s)
{
  const double *b = d->box;
  *tx = 0.5 * b[0] + 0.5 * b[1];
  *ty = 0.5 * b[2] + 0.5 * b[3];
  *s = inverse_pow2(fmax(b[1] - b[0], b[3] - b[2]));
}

frond_status frond__domain_transformed(frond_domain **out, const frond_domain *d, double tx,
                                       double ty, double s, frond_error *err)
{
  *out = NULL;
  frond_domain *t = calloc(1, sizeof *t);
  if (!t) return frond__fail(err, FROND_ERR_NOMEM, "domain: out of memory");
  t->kind = d->kind;
  switch (d->kind) {
  case FROND__DOMAIN_SQUARE:
    t->x0 = (d->x0 - tx) * s;
    t->y0 = (d->y0 - ty) * s;
    t->x1 = (d->x1 - tx) * s;
    t->y1 = (d->y1 - ty) * s;
    t->side = d->side * s;
    t->area = t->side * t->side;
    t->perimeter = 4 * t->side;
    t->box[0] = t->x0;
    t->box[1] = t->x1;
    t->box[2] = t->y0;
    t->box[3] = t->y1;
    break;
  case FROND__DOMAIN_DISK:
    t->cx = (d->cx - tx) * s;
    t->cy = (d->cy - ty) * s;
    t->r = d->r * s;
    t->rscale = inverse_pow2(t->r);
    t->area = FROND__PI * t->r * t->r;
    t->perimeter = 2 * FROND__PI * t->r;
    t->box[0] = t->cx - t->r;
    t->box[1] = t->cx + t->r;
    t->box[2] = t->cy - t->r;
    t->box[3] = t->cy + t->r;
    break;
  case FROND__DOMAIN_POLYGON: {
    t->nv = d->nv;
    t->xy = frond__malloc_array(2 * d->nv, sizeof *t->xy);
    if (!t->xy) {
      frond_domain_destroy(&t);
      return frond__fail(err, FROND_ERR_NOMEM, "domain: out of memory");
    }
    for (frond_index i = 0; i < d->nv; i++) {
      t->xy[2 * i] = (d->xy[2 * i] - tx) * s;
      t->xy[2 * i + 1] = (d->xy[2 * i + 1] - ty) * s;
    }
    frond_status st = polygon_finish(t, err);
    if (st != FROND_OK) {
      frond_domain_destroy(&t);
      return st;
    }
    t->orient = d->orient; /* the copy's rounded vertices keep the original's sense */
    break;
  }
  }
  *out = t;
  return FROND_OK;
}
