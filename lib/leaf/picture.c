/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Pictures of a fitted leaf: one PNG drawn with cairo (see frond/picture.h).
 *
 * The surface triangles do not go through cairo's path API.  Filling tens of
 * thousands of few-pixel paths costs microseconds apiece there, and
 * antialiased fills leave hairline seams between neighbours.  They are scan
 * converted here instead, back to front, into a buffer at twice the output
 * resolution with a pixel-centre rule that tiles shared edges exactly, then
 * averaged down into the cairo image, which antialiases the silhouette
 * without seams.  The leaf's footprint in the error map is drawn the same
 * way.  Text, colour bars, the outline, the tested points and the droplet
 * paths go through cairo. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/internal.h"
#include "frond/picture.h"

#ifdef FROND_HAVE_CAIRO
#include <cairo.h>
#endif

int frond_picture_available(void)
{
#ifdef FROND_HAVE_CAIRO
  return 1;
#else
  return 0;
#endif
}

#ifndef FROND_HAVE_CAIRO

frond_status frond_leaf_picture_write(const char *path, const frond_leaf_picture *pic, int width,
                                      int height, frond_error *err)
{
  return frond__fail(err, FROND_ERR_UNSUPPORTED,
                     "%s: cannot draw the leaf picture: frond was built without cairo",
                     path ? path : "leaf picture");
}

#else /* FROND_HAVE_CAIRO */

enum { PIC_MIN_SIZE = 200, PIC_MAX_SIZE = 8000 };

#define PIC_PI 3.14159265358979323846

/* The oblique view of the surface panel (degrees, matplotlib's convention:
 * the viewer looks from azimuth -60, i.e. from +u and -v, and from above). */
static const double VIEW_AZIMUTH = -60.0, VIEW_ELEVATION = 35.0;
/* along the first axis, a little to its side: a curl about it shows */
static const double CURL_AZIMUTH = -18.0, CURL_ELEVATION = 28.0;

/* Lambert shading: a light from the viewer's upper left, in view coordinates
 * (right, up, towards the viewer), plus an ambient term so that no face goes
 * black. */
static const double LIGHT_VIEW[3] = {-0.70, 0.55, 0.45};
static const double AMBIENT = 0.25, DIFFUSE = 0.80;

/* Supersampling of the triangle raster when a plot area is at most this
 * many pixels (the 2x2 buffer costs 16 bytes a pixel). */
static const double SUPERSAMPLE_MAX_PIXELS = 4.0e6;

/* viridis (van der Walt and Smith), 16 evenly spaced anchors. */
static const unsigned char VIRIDIS[16][3] = {
    {0x44, 0x01, 0x54}, {0x48, 0x1a, 0x6c}, {0x47, 0x2f, 0x7d}, {0x41, 0x44, 0x87},
    {0x39, 0x56, 0x8c}, {0x31, 0x68, 0x8e}, {0x2a, 0x78, 0x8e}, {0x23, 0x88, 0x8e},
    {0x1f, 0x98, 0x8b}, {0x22, 0xa8, 0x84}, {0x35, 0xb7, 0x79}, {0x54, 0xc5, 0x68},
    {0x7a, 0xd1, 0x51}, {0xa5, 0xdb, 0x36}, {0xd2, 0xe2, 0x1b}, {0xfd, 0xe7, 0x25}};

/* A diverging blue-white-red map (ColorBrewer RdBu, reversed), 11 anchors. */
static const unsigned char DIVERGING[11][3] = {
    {0x05, 0x30, 0x61}, {0x21, 0x66, 0xac}, {0x43, 0x93, 0xc3}, {0x92, 0xc5, 0xde},
    {0xd1, 0xe5, 0xf0}, {0xf7, 0xf7, 0xf7}, {0xfd, 0xdb, 0xc7}, {0xf4, 0xa5, 0x82},
    {0xd6, 0x60, 0x4d}, {0xb2, 0x18, 0x2b}, {0x67, 0x00, 0x1f}};

typedef struct colour_map {
  const unsigned char (*anchor)[3];
  int n;
} colour_map;

static const colour_map MAP_HEIGHT = {VIRIDIS, 16};
static const colour_map MAP_ERROR = {DIVERGING, 11};

/* The map at t in [0, 1] (clamped), channels in [0, 1]. */
static void map_colour(const colour_map *map, double t, double rgb[3])
{
  if (!(t > 0)) t = 0; /* also NaN */
  if (t > 1) t = 1;
  double x = t * (map->n - 1);
  int i = (int)x;
  if (i > map->n - 2) i = map->n - 2;
  double f = x - i;
  for (int c = 0; c < 3; c++)
    rgb[c] = ((1 - f) * map->anchor[i][c] + f * map->anchor[i + 1][c]) / 255.0;
}

static uint32_t pack_rgb(const double rgb[3])
{
  uint32_t v = 0xff000000u;
  for (int c = 0; c < 3; c++) {
    double x = rgb[c] * 255.0 + 0.5;
    uint32_t b = x <= 0 ? 0 : x >= 255 ? 255 : (uint32_t)x;
    v |= b << (16 - 8 * c);
  }
  return v;
}

/* ---- validation ------------------------------------------------------------------------ */

static frond_status check_finite(const double *x, frond_index n, int dim, const char *what,
                                 frond_error *err)
{
  for (frond_index i = 0; i < n * dim; i++)
    if (!isfinite(x[i]))
      return frond__fail(err, FROND_ERR_INVALID,
                         "leaf picture: %s %lld has a non-finite coordinate (%g)", what,
                         (long long)(i / dim), x[i]);
  return FROND_OK;
}

static frond_status validate(const char *path, const frond_leaf_picture *pic, int width,
                             int height, frond_error *err)
{
  frond_status st;
  if (!path || !*path) return frond__fail(err, FROND_ERR_INVALID, "leaf picture: no file name");
  if (!pic) return frond__fail(err, FROND_ERR_INVALID, "%s: no picture description", path);
  if (width < PIC_MIN_SIZE || width > PIC_MAX_SIZE || height < PIC_MIN_SIZE ||
      height > PIC_MAX_SIZE)
    return frond__fail(err, FROND_ERR_INVALID,
                       "leaf picture: size %dx%d outside %d..%d pixels a side", width, height,
                       PIC_MIN_SIZE, PIC_MAX_SIZE);
  if (pic->nvertices < 0 || pic->ntriangles < 0 || pic->noutline < 0 || pic->ntested < 0 ||
      pic->npaths < 0)
    return frond__fail(err, FROND_ERR_INVALID, "leaf picture: a negative count");
  if (pic->ntriangles == 0) return frond__fail(err, FROND_ERR_INVALID, "leaf picture: no triangles");
  if (!pic->uvw || !pic->triangles)
    return frond__fail(err, FROND_ERR_INVALID, "leaf picture: no vertices or no triangles");
  if ((st = check_finite(pic->uvw, pic->nvertices, 3, "vertex", err))) return st;
  if (pic->domain_uv && (st = check_finite(pic->domain_uv, pic->nvertices, 2, "domain vertex", err)))
    return st;
  if (pic->normals && (st = check_finite(pic->normals, pic->nvertices, 3, "normal", err)))
    return st;
  for (frond_index t = 0; t < pic->ntriangles; t++)
    for (int k = 0; k < 3; k++) {
      frond_index v = pic->triangles[3 * t + k];
      if (v < 0 || v >= pic->nvertices)
        return frond__fail(err, FROND_ERR_INVALID,
                           "leaf picture: triangle %lld: vertex index %lld outside 0..%lld",
                           (long long)t, (long long)v, (long long)pic->nvertices - 1);
    }
  if (pic->noutline > 0) {
    if (!pic->outline_uv) return frond__fail(err, FROND_ERR_INVALID, "leaf picture: no outline");
    if ((st = check_finite(pic->outline_uv, pic->noutline, 2, "outline point", err))) return st;
  }
  if (pic->ntested > 0) {
    if (!pic->tested_uv || !pic->tested_error)
      return frond__fail(err, FROND_ERR_INVALID, "leaf picture: no tested points or errors");
    /* a non-finite error is drawn grey, outside the scale; a position must be finite */
    if ((st = check_finite(pic->tested_uv, pic->ntested, 2, "tested point", err))) return st;
  }
  if (pic->npaths > 0) {
    if (!pic->path_start || !pic->path_uvw)
      return frond__fail(err, FROND_ERR_INVALID, "leaf picture: no path points");
    if (pic->path_start[0] < 0)
      return frond__fail(err, FROND_ERR_INVALID, "leaf picture: path_start[0] = %lld is negative",
                         (long long)pic->path_start[0]);
    for (frond_index k = 0; k < pic->npaths; k++)
      if (pic->path_start[k + 1] < pic->path_start[k])
        return frond__fail(err, FROND_ERR_INVALID,
                           "leaf picture: path_start decreases at path %lld (%lld > %lld)",
                           (long long)k, (long long)pic->path_start[k],
                           (long long)pic->path_start[k + 1]);
    frond_index p0 = pic->path_start[0], p1 = pic->path_start[pic->npaths];
    if ((st = check_finite(pic->path_uvw + 3 * p0, p1 - p0, 3, "path point", err))) return st;
  }
  return FROND_OK;
}

/* ---- triangle raster --------------------------------------------------------------------- */

typedef struct raster {
  uint32_t *px;
  int w, h;
  ptrdiff_t stride; /* in pixels */
} raster;

/* Vertices ordered by (y, x): an edge shared by two triangles then has the
 * same first and second end in both, and edge_x gives both the same bits. */
static inline int vertex_before(const double *p, const double *q)
{
  return p[1] < q[1] || (p[1] == q[1] && p[0] < q[0]);
}

static inline double edge_x(const double *p, const double *q, double y)
{
  return p[0] + (y - p[1]) * ((q[0] - p[0]) / (q[1] - p[1]));
}

static inline void fill_span(uint32_t *row, int w, double xl, double xr, uint32_t colour)
{
  if (xl > xr) {
    double t = xl;
    xl = xr;
    xr = t;
  }
  double a = ceil(xl - 0.5), b = ceil(xr - 0.5);
  int i0 = a < 0 ? 0 : a > w ? w : (int)a;
  int i1 = b < 0 ? 0 : b > w ? w : (int)b;
  for (int i = i0; i < i1; i++) row[i] = colour;
}

/* Fill the pixels whose centres lie in the triangle (half-open on the
 * right and bottom, so neighbours tile without gaps or overlaps). */
static void fill_triangle(const raster *r, const double *a, const double *b, const double *c,
                          uint32_t colour)
{
  const double *t;
  if (vertex_before(b, a)) t = a, a = b, b = t;
  if (vertex_before(c, b)) t = b, b = c, c = t;
  if (vertex_before(b, a)) t = a, a = b, b = t;
  double ylo = ceil(a[1] - 0.5), yhi = ceil(c[1] - 0.5);
  if (ylo < 0) ylo = 0;
  if (yhi > r->h) yhi = r->h;
  for (int y = (int)ylo; y < (int)yhi; y++) {
    double yc = y + 0.5;
    double x1 = edge_x(a, c, yc);
    double x2 = yc < b[1] ? edge_x(a, b, yc) : edge_x(b, c, yc);
    fill_span(r->px + y * r->stride, r->w, x1, x2, colour);
  }
}

/* Average a 2x2-supersampled buffer (alpha byte set where covered) into
 * dst, blending partly covered pixels with what dst holds. */
static void resolve_supersampled(const uint32_t *src, int w, int h, uint32_t *dst,
                                 ptrdiff_t dstride)
{
  for (int y = 0; y < h; y++) {
    const uint32_t *s0 = src + (ptrdiff_t)(2 * y) * (2 * w), *s1 = s0 + 2 * w;
    uint32_t *d = dst + y * dstride;
    for (int x = 0; x < w; x++) {
      uint32_t q[4] = {s0[2 * x], s0[2 * x + 1], s1[2 * x], s1[2 * x + 1]};
      if (!((q[0] | q[1] | q[2] | q[3]) >> 24)) continue;
      if (q[0] == q[1] && q[0] == q[2] && q[0] == q[3]) {
        d[x] = q[0];
        continue;
      }
      unsigned sum[3] = {0, 0, 0};
      for (int j = 0; j < 4; j++) {
        uint32_t v = (q[j] >> 24) ? q[j] : d[x];
        for (int c = 0; c < 3; c++) sum[c] += (v >> (16 - 8 * c)) & 0xffu;
      }
      d[x] = 0xff000000u | ((sum[0] + 2) / 4) << 16 | ((sum[1] + 2) / 4) << 8 | ((sum[2] + 2) / 4);
    }
  }
}

/* The plot area of a panel in device pixels and its raster: a 2x2 buffer
 * (shared by both panels) resolved into the image afterwards, or the image
 * itself when there is no buffer. */
typedef struct plot_raster {
  raster r;
  int ss;           /* 1 or 2 */
  uint32_t *buffer; /* the 2x2 buffer, or NULL */
} plot_raster;

static void plot_raster_begin(plot_raster *pr, uint32_t *buffer, size_t buffer_pixels,
                              cairo_surface_t *surf, int x0, int y0, int w, int h)
{
  cairo_surface_flush(surf);
  size_t need = (size_t)4 * (size_t)w * (size_t)h;
  if (buffer && need <= buffer_pixels) {
    memset(buffer, 0, need * sizeof *buffer);
    pr->ss = 2;
    pr->buffer = buffer;
    pr->r.px = buffer;
    pr->r.w = 2 * w;
    pr->r.h = 2 * h;
    pr->r.stride = 2 * w;
  } else {
    ptrdiff_t stride = cairo_image_surface_get_stride(surf) / 4;
    pr->ss = 1;
    pr->buffer = NULL;
    pr->r.px = (uint32_t *)(void *)cairo_image_surface_get_data(surf) + y0 * stride + x0;
    pr->r.w = w;
    pr->r.h = h;
    pr->r.stride = stride;
  }
}

static void plot_raster_end(plot_raster *pr, cairo_surface_t *surf, int x0, int y0)
{
  if (pr->ss == 2) {
    ptrdiff_t stride = cairo_image_surface_get_stride(surf) / 4;
    uint32_t *dst = (uint32_t *)(void *)cairo_image_surface_get_data(surf) + y0 * stride + x0;
    resolve_supersampled(pr->buffer, pr->r.w / 2, pr->r.h / 2, dst, stride);
  }
  cairo_surface_mark_dirty(surf);
}

/* ---- sorting ---------------------------------------------------------------------------- */

/* Triangles back to front by a radix sort on 32-bit keys: the depths are
 * quantised to 2^32 levels of the depth range, far finer than a pixel. */
static frond_status depth_order(frond_index n, const double *depth, frond_index *order)
{
  double lo = INFINITY, hi = -INFINITY;
  for (frond_index i = 0; i < n; i++) {
    if (depth[i] < lo) lo = depth[i];
    if (depth[i] > hi) hi = depth[i];
  }
  double scale = hi > lo ? 4294967295.0 / (hi - lo) : 0;
  uint32_t *key = frond__malloc_array(2 * n, sizeof(uint32_t));
  frond_index *tmp = frond__malloc_array(n, sizeof(frond_index));
  if (!key || !tmp) {
    free(key);
    free(tmp);
    return FROND_ERR_NOMEM;
  }
  uint32_t *k2 = key + n;
  for (frond_index i = 0; i < n; i++) {
    double q = (depth[i] - lo) * scale;
    key[i] = q >= 4294967295.0 ? 0xffffffffu : (uint32_t)q;
    order[i] = i;
  }
  /* four stable passes of 8 bits, ping-ponging order/tmp and key/k2 */
  frond_index *src = order, *dst = tmp;
  uint32_t *ksrc = key, *kdst = k2;
  for (int pass = 0; pass < 4; pass++) {
    frond_index count[257] = {0};
    int shift = 8 * pass;
    for (frond_index i = 0; i < n; i++) count[((ksrc[i] >> shift) & 0xffu) + 1]++;
    for (int b = 0; b < 256; b++) count[b + 1] += count[b];
    for (frond_index i = 0; i < n; i++) {
      frond_index j = count[(ksrc[i] >> shift) & 0xffu]++;
      dst[j] = src[i];
      kdst[j] = ksrc[i];
    }
    frond_index *t = src;
    src = dst;
    dst = t;
    uint32_t *kt = ksrc;
    ksrc = kdst;
    kdst = kt;
  }
  /* after an even number of passes the result is back in order */
  free(key);
  free(tmp);
  return FROND_OK;
}

static int compare_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* ---- text and colour bars ------------------------------------------------------------- */

static const double INK[3] = {0.13, 0.13, 0.15};

static void set_font(cairo_t *cr, double size, int bold)
{
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

static double text_width(cairo_t *cr, const char *s)
{
  cairo_text_extents_t e;
  cairo_text_extents(cr, s, &e);
  return e.x_advance;
}

/* Show s with its baseline at y, anchored at x by ax (0 left, 0.5 centre, 1 right). */
static void show_text(cairo_t *cr, const char *s, double x, double y, double ax)
{
  cairo_move_to(cr, x - ax * text_width(cr, s), y);
  cairo_show_text(cr, s);
}

/* Set a font size no larger than size at which s fits in maxw; returns it. */
static double fit_font(cairo_t *cr, const char *s, double size, int bold, double maxw)
{
  set_font(cr, size, bold);
  double w = text_width(cr, s);
  if (w > maxw && w > 0) set_font(cr, size = fmax(1.0, size * maxw / w), bold);
  return size;
}

/* Round tick values in [lo, hi]: steps of 1, 2, 2.5 or 5 times a power of
 * ten, 4 to 6 ticks when possible.  Returns the count (at most 8) and the
 * number of decimals that shows the step exactly (or -1: use %g). */
static int nice_ticks(double lo, double hi, double ticks[8], int *decimals)
{
  static const double mant[4] = {1, 2, 2.5, 5};
  double span = hi - lo, mag = pow(10, floor(log10(span / 5)));
  double best_step = span, best_score = INFINITY, best_first = lo;
  int best_n = 0;
  for (int d = -1; d <= 1; d++)
    for (int m = 0; m < 4; m++) {
      double step = mant[m] * mag * pow(10, d);
      double first = ceil(lo / step - 1e-9), last = floor(hi / step + 1e-9);
      double n = last - first + 1;
      if (n < 2 || n > 8) continue;
      double score = fabs(n - 5) + (n < 4 || n > 6 ? 10 : 0) + (m == 2 ? 0.6 : 0);
      if (score < best_score) {
        best_score = score;
        best_step = step;
        best_first = first;
        best_n = (int)n;
      }
    }
  if (best_n == 0) { /* cannot happen for a finite span; be safe */
    ticks[0] = lo;
    ticks[1] = hi;
    *decimals = -1;
    return 2;
  }
  double vmax = 0;
  for (int i = 0; i < best_n; i++) {
    double v = (best_first + i) * best_step;
    if (fabs(v) < 1e-9 * best_step) v = 0; /* no "-0" */
    ticks[i] = v;
    vmax = fmax(vmax, fabs(v));
  }
  int dec = 0;
  for (double s = best_step; dec <= 7; dec++, s *= 10)
    if (fabs(s - round(s)) <= 1e-6 * s) break;
  *decimals = dec > 6 || vmax >= 1e6 ? -1 : dec;
  return best_n;
}

/* A tick label, with a true minus sign (U+2212) for negative values. */
static void format_tick(char *buf, size_t size, double v, int decimals)
{
  const char *minus = v < 0 ? "\xe2\x88\x92" : "";
  if (decimals < 0) snprintf(buf, size, "%s%.3g", minus, fabs(v));
  else snprintf(buf, size, "%s%.*f", minus, decimals, fabs(v));
}

typedef struct colour_bar {
  const colour_map *map;
  double lo, hi;
  const char *label;
  int nticks, decimals;
  double ticks[8];
  double label_width; /* widest tick label */
} colour_bar;

static void colour_bar_init(cairo_t *cr, colour_bar *bar, const colour_map *map, double lo,
                            double hi, const char *label, double fs)
{
  char buf[64];
  bar->map = map;
  bar->lo = lo;
  bar->hi = hi;
  bar->label = label;
  bar->nticks = nice_ticks(lo, hi, bar->ticks, &bar->decimals);
  set_font(cr, fs, 0);
  bar->label_width = 0;
  for (int i = 0; i < bar->nticks; i++) {
    format_tick(buf, sizeof buf, bar->ticks[i], bar->decimals);
    bar->label_width = fmax(bar->label_width, text_width(cr, buf));
  }
}

/* Width of the strip right of a plot that holds a bar, its ticks and label. */
static double colour_bar_strip(const colour_bar *bar, double fs)
{
  return fs * 0.9 + fs * 1.0 + fs * 0.35 + fs * 0.25 + bar->label_width + fs * 0.7 + fs * 1.0;
}

/* Draw the bar in the strip starting at x, spanning y0..y1 (bottom = lo). */
static void colour_bar_draw(cairo_t *cr, const colour_bar *bar, double x, double y0, double y1,
                            double fs)
{
  char buf[64];
  double bx = round(x + fs * 0.9), bw = round(fs * 1.0);
  y0 = round(y0);
  y1 = round(y1);
  cairo_pattern_t *grad = cairo_pattern_create_linear(0, y1, 0, y0);
  for (int i = 0; i < bar->map->n; i++)
    cairo_pattern_add_color_stop_rgb(grad, (double)i / (bar->map->n - 1),
                                     bar->map->anchor[i][0] / 255.0,
                                     bar->map->anchor[i][1] / 255.0,
                                     bar->map->anchor[i][2] / 255.0);
  cairo_rectangle(cr, bx, y0, bw, y1 - y0);
  cairo_set_source(cr, grad);
  cairo_fill(cr);
  cairo_pattern_destroy(grad);

  double lw = fmax(1.0, round(fs / 14));
  cairo_set_line_width(cr, lw);
  cairo_set_source_rgb(cr, INK[0], INK[1], INK[2]);
  cairo_rectangle(cr, bx + lw / 2, y0 + lw / 2, bw - lw, y1 - y0 - lw);
  cairo_stroke(cr);

  set_font(cr, fs, 0);
  cairo_text_extents_t digit;
  cairo_text_extents(cr, "0", &digit);
  double tx = bx + bw, tl = fs * 0.35;
  for (int i = 0; i < bar->nticks; i++) {
    double y = y1 - (bar->ticks[i] - bar->lo) / (bar->hi - bar->lo) * (y1 - y0);
    double ys = floor(y) + 0.5 * fmod(lw, 2.0);
    cairo_move_to(cr, tx, ys);
    cairo_line_to(cr, tx + tl, ys);
    cairo_stroke(cr);
    format_tick(buf, sizeof buf, bar->ticks[i], bar->decimals);
    show_text(cr, buf, tx + tl + fs * 0.25, y + digit.height / 2, 0);
  }

  /* the label, reading upwards, right of the tick labels */
  double lx = tx + tl + fs * 0.25 + bar->label_width + fs * 0.7;
  fit_font(cr, bar->label, fs, 0, y1 - y0);
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  cairo_save(cr);
  cairo_translate(cr, lx + fe.ascent * 0.85, (y0 + y1) / 2);
  cairo_rotate(cr, -PIC_PI / 2);
  show_text(cr, bar->label, 0, 0, 0.5);
  cairo_restore(cr);
}

/* ---- droplet paths ---------------------------------------------------------------------- */

/* A 2-D projection: device x, y of a point (u, v, w). */
typedef struct projection {
  int oblique;             /* 1: the 3-D view; 0: seen from above */
  double right[3], up[3];  /* view axes (oblique) */
  double centre[3], lift;  /* world centre; lift of paths along w */
  double scale, ox, oy;    /* device = (ox + s * x, oy - s * y) */
} projection;

static void project(const projection *p, const double *uvw, double *x, double *y)
{
  double q[3] = {uvw[0] - p->centre[0], uvw[1] - p->centre[1], 0};
  double sx, sy;
  if (p->oblique) {
    q[2] = uvw[2] + p->lift - p->centre[2];
    sx = q[0] * p->right[0] + q[1] * p->right[1] + q[2] * p->right[2];
    sy = q[0] * p->up[0] + q[1] * p->up[1] + q[2] * p->up[2];
  } else {
    sx = q[0];
    sy = q[1];
  }
  *x = p->ox + p->scale * sx;
  *y = p->oy - p->scale * sy;
}

static void draw_paths(cairo_t *cr, const frond_leaf_picture *pic, const projection *proj,
                       double x0, double y0, double w, double h, double fs)
{
  if (pic->npaths == 0) return;
  double lw = fmax(1.5, fs * 0.14), halo = lw + 2 * fmax(1.0, fs * 0.09);
  double dot = fmax(2.5, fs * 0.28);
  cairo_save(cr);
  cairo_rectangle(cr, x0, y0, w, h);
  cairo_clip(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (int layer = 0; layer < 2; layer++) {
    for (frond_index k = 0; k < pic->npaths; k++) {
      frond_index a = pic->path_start[k], b = pic->path_start[k + 1];
      if (b - a < 2) continue;
      for (frond_index i = a; i < b; i++) {
        double x, y;
        project(proj, pic->path_uvw + 3 * i, &x, &y);
        if (i == a) cairo_move_to(cr, x, y);
        else cairo_line_to(cr, x, y);
      }
    }
    if (layer == 0) {
      cairo_set_source_rgba(cr, 0.04, 0.04, 0.10, 0.85);
      cairo_set_line_width(cr, halo);
    } else {
      cairo_set_source_rgb(cr, 0.10, 0.92, 1.00);
      cairo_set_line_width(cr, lw);
    }
    cairo_stroke(cr);
  }
  /* a dot at each start */
  for (frond_index k = 0; k < pic->npaths; k++) {
    frond_index a = pic->path_start[k];
    if (pic->path_start[k + 1] <= a) continue;
    double x, y;
    project(proj, pic->path_uvw + 3 * a, &x, &y);
    cairo_new_sub_path(cr);
    cairo_arc(cr, x, y, dot, 0, 2 * PIC_PI);
  }
  cairo_set_source_rgb(cr, 0.10, 0.92, 1.00);
  cairo_fill_preserve(cr);
  cairo_set_source_rgba(cr, 0.04, 0.04, 0.10, 0.9);
  cairo_set_line_width(cr, fmax(1.0, fs * 0.09));
  cairo_stroke(cr);
  cairo_restore(cr);
}

/* ---- layout ----------------------------------------------------------------------------- */

typedef struct panel {
  int x0, y0, w, h;  /* the plot area, device pixels */
  double strip_x;    /* where the colour bar strip starts */
} panel;

/* Split [left, right] x [top, bottom] into a plot area and a bar strip. */
static void panel_layout(panel *p, double left, double right, double top, double bottom,
                         double strip)
{
  p->x0 = (int)ceil(left);
  p->y0 = (int)ceil(top);
  p->w = (int)floor(right - strip) - p->x0;
  p->h = (int)floor(bottom) - p->y0;
  if (p->w < 1) p->w = 1;
  if (p->h < 1) p->h = 1;
  p->strip_x = p->x0 + p->w;
}

/* The colour bar stands right of what the panel drew (ext: top, bottom,
 * left, right), so that a narrow drawing and its bar stay together in the
 * middle of the panel, and spans its height, but at least 12 text lines
 * and at most 90% of the plot height.  Returns the strip's left edge. */
static double bar_extent(const panel *p, double ext[4], double fs)
{
  double hi = 0.9 * p->h, lo = fmin(hi, 12 * fs), len = ext[1] - ext[0];
  double x = fmin(p->strip_x, ceil(ext[3]));
  double mid = 0.5 * (ext[0] + ext[1]);
  if (!(len >= lo)) len = lo;
  if (len > hi) len = hi;
  if (mid - 0.5 * len < p->y0) mid = p->y0 + 0.5 * len;
  if (mid + 0.5 * len > p->y0 + p->h) mid = p->y0 + p->h - 0.5 * len;
  ext[0] = mid - 0.5 * len;
  ext[1] = mid + 0.5 * len;
  return x;
}

/* ---- the surface panel ------------------------------------------------------------------ */

typedef struct surface_view {
  double right[3], up[3], eye[3], light[3];
  double centre[3];      /* bounding-box centre of the drawn vertices */
  double extent;         /* largest side of that box */
  double wmin, wmax;     /* height range of the drawn vertices */
} surface_view;

static void surface_view_init(surface_view *sv, const frond_leaf_picture *pic)
{
  double az = (pic->curl_view ? CURL_AZIMUTH : VIEW_AZIMUTH) * PIC_PI / 180;
  double el = (pic->curl_view ? CURL_ELEVATION : VIEW_ELEVATION) * PIC_PI / 180;
  double e[3] = {cos(el) * cos(az), cos(el) * sin(az), sin(el)};
  double r[3] = {-sin(az), cos(az), 0};
  double u[3] = {-sin(el) * cos(az), -sin(el) * sin(az), cos(el)};
  double ln = sqrt(LIGHT_VIEW[0] * LIGHT_VIEW[0] + LIGHT_VIEW[1] * LIGHT_VIEW[1] +
                   LIGHT_VIEW[2] * LIGHT_VIEW[2]);
  for (int c = 0; c < 3; c++) {
    sv->eye[c] = e[c];
    sv->right[c] = r[c];
    sv->up[c] = u[c];
    sv->light[c] = (LIGHT_VIEW[0] * r[c] + LIGHT_VIEW[1] * u[c] + LIGHT_VIEW[2] * e[c]) / ln;
  }
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (frond_index i = 0; i < 3 * pic->ntriangles; i++) {
    const double *p = pic->uvw + 3 * pic->triangles[i];
    for (int c = 0; c < 3; c++) {
      if (p[c] < lo[c]) lo[c] = p[c];
      if (p[c] > hi[c]) hi[c] = p[c];
    }
  }
  sv->extent = 0;
  for (int c = 0; c < 3; c++) {
    sv->centre[c] = 0.5 * (lo[c] + hi[c]);
    sv->extent = fmax(sv->extent, hi[c] - lo[c]);
  }
  sv->wmin = lo[2];
  sv->wmax = hi[2];
}

/* The colour of triangle t: viridis by mean height, Lambert-shaded. */
static uint32_t triangle_colour(const frond_leaf_picture *pic, const surface_view *sv,
                                frond_index t, double wlo, double wspan)
{
  const frond_index *tri = pic->triangles + 3 * t;
  const double *a = pic->uvw + 3 * tri[0], *b = pic->uvw + 3 * tri[1], *c = pic->uvw + 3 * tri[2];
  double n[3] = {0, 0, 0}, len = 0;
  if (pic->normals) {
    for (int k = 0; k < 3; k++) {
      n[k] = pic->normals[3 * tri[0] + k] + pic->normals[3 * tri[1] + k] +
             pic->normals[3 * tri[2] + k];
      len += n[k] * n[k];
    }
  }
  if (!(len > 1e-12)) { /* no normals, or they cancel: the face normal */
    double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    n[0] = e1[1] * e2[2] - e1[2] * e2[1];
    n[1] = e1[2] * e2[0] - e1[0] * e2[2];
    n[2] = e1[0] * e2[1] - e1[1] * e2[0];
    len = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    if (!(len > 0)) n[0] = n[1] = 0, n[2] = len = 1;
  }
  len = sqrt(len);
  double facing = n[0] * sv->eye[0] + n[1] * sv->eye[1] + n[2] * sv->eye[2];
  double lambert = (n[0] * sv->light[0] + n[1] * sv->light[1] + n[2] * sv->light[2]) / len;
  if (facing < 0) lambert = -lambert; /* light the side the viewer sees */
  double shade = AMBIENT + DIFFUSE * (lambert > 0 ? lambert : 0);
  if (shade > 1) shade = 1;
  double rgb[3];
  map_colour(&MAP_HEIGHT, ((a[2] + b[2] + c[2]) / 3 - wlo) / wspan, rgb);
  for (int k = 0; k < 3; k++) rgb[k] *= shade;
  return pack_rgb(rgb);
}

/* Draw the surface into the plot area of pn; ext receives the top,
 * bottom, left and right of what was drawn (device pixels). */
static frond_status draw_surface_panel(cairo_t *cr, cairo_surface_t *surf, uint32_t *buffer,
                                       size_t buffer_pixels, const frond_leaf_picture *pic,
                                       const surface_view *sv, const panel *pn, double wlo,
                                       double whi, double fs, double ext[4])
{
  frond_index nv = pic->nvertices, nt = pic->ntriangles;
  double lift = 0.004 * sv->extent;
  double *xy = frond__malloc_array(2 * nv, sizeof(double));
  double *depth = frond__malloc_array(nt, sizeof(double));
  frond_index *order = frond__malloc_array(nt, sizeof(frond_index));
  if (!xy || !depth || !order) {
    free(xy);
    free(depth);
    free(order);
    return FROND_ERR_NOMEM;
  }

  /* view coordinates, and their bounding box over what is drawn */
  for (frond_index i = 0; i < nv; i++) {
    const double *p = pic->uvw + 3 * i;
    double q[3] = {p[0] - sv->centre[0], p[1] - sv->centre[1], p[2] - sv->centre[2]};
    xy[2 * i] = q[0] * sv->right[0] + q[1] * sv->right[1] + q[2] * sv->right[2];
    xy[2 * i + 1] = q[0] * sv->up[0] + q[1] * sv->up[1] + q[2] * sv->up[2];
  }
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (frond_index i = 0; i < 3 * nt; i++) {
    const double *q = xy + 2 * pic->triangles[i];
    for (int c = 0; c < 2; c++) {
      if (q[c] < lo[c]) lo[c] = q[c];
      if (q[c] > hi[c]) hi[c] = q[c];
    }
  }
  projection proj = {.oblique = 1, .lift = lift, .scale = 1};
  for (int c = 0; c < 3; c++) {
    proj.right[c] = sv->right[c];
    proj.up[c] = sv->up[c];
    proj.centre[c] = sv->centre[c];
  }
  if (pic->npaths > 0)
    for (frond_index i = pic->path_start[0]; i < pic->path_start[pic->npaths]; i++) {
      double x, y;
      project(&proj, pic->path_uvw + 3 * i, &x, &y);
      y = -y; /* project() flips y for the device */
      lo[0] = fmin(lo[0], x), hi[0] = fmax(hi[0], x);
      lo[1] = fmin(lo[1], y), hi[1] = fmax(hi[1], y);
    }
  double dx = hi[0] - lo[0], dy = hi[1] - lo[1];
  double s = dx > 0 && dy > 0 ? fmin(pn->w / dx, pn->h / dy)
             : dx > 0        ? pn->w / dx
             : dy > 0        ? pn->h / dy
                             : 1;
  proj.scale = s;
  proj.ox = pn->x0 + 0.5 * pn->w - s * 0.5 * (lo[0] + hi[0]);
  proj.oy = pn->y0 + 0.5 * pn->h + s * 0.5 * (lo[1] + hi[1]);
  ext[0] = pn->y0 + 0.5 * (pn->h - s * dy);
  ext[1] = pn->y0 + 0.5 * (pn->h + s * dy);
  ext[2] = pn->x0 + 0.5 * (pn->w - s * dx);
  ext[3] = pn->x0 + 0.5 * (pn->w + s * dx);

  plot_raster pr;
  plot_raster_begin(&pr, buffer, buffer_pixels, surf, pn->x0, pn->y0, pn->w, pn->h);
  /* raster coordinates: device minus the plot corner, times ss */
  double k = pr.ss * s, kx = pr.ss * (proj.ox - pn->x0), ky = pr.ss * (proj.oy - pn->y0);
  for (frond_index i = 0; i < nv; i++) {
    xy[2 * i] = kx + k * xy[2 * i];
    xy[2 * i + 1] = ky - k * xy[2 * i + 1];
  }

  for (frond_index t = 0; t < nt; t++) {
    double d = 0;
    for (int j = 0; j < 3; j++) {
      const double *p = pic->uvw + 3 * pic->triangles[3 * t + j];
      d += (p[0] - sv->centre[0]) * sv->eye[0] + (p[1] - sv->centre[1]) * sv->eye[1] +
           (p[2] - sv->centre[2]) * sv->eye[2];
    }
    depth[t] = d;
  }
  frond_status st = depth_order(nt, depth, order);
  if (st == FROND_OK) {
    double wspan = whi - wlo;
    for (frond_index j = 0; j < nt; j++) {
      frond_index t = order[j];
      const frond_index *tri = pic->triangles + 3 * t;
      fill_triangle(&pr.r, xy + 2 * tri[0], xy + 2 * tri[1], xy + 2 * tri[2],
                    triangle_colour(pic, sv, t, wlo, wspan));
    }
  }
  plot_raster_end(&pr, surf, pn->x0, pn->y0);
  free(xy);
  free(depth);
  free(order);
  if (st) return st;

  draw_paths(cr, pic, &proj, pn->x0, pn->y0, pn->w, pn->h, fs);
  return FROND_OK;
}

/* ---- the error panel ------------------------------------------------------------------- */

/* The colour scale of the errors: the 98th percentile of |error| over the
 * finite errors (nearest rank), or 0 when there are none. */
static frond_status error_scale(const frond_leaf_picture *pic, double *scale, frond_index *nfinite)
{
  *scale = 0;
  *nfinite = 0;
  if (pic->ntested == 0) return FROND_OK;
  double *a = frond__malloc_array(pic->ntested, sizeof(double));
  if (!a) return FROND_ERR_NOMEM;
  frond_index n = 0;
  for (frond_index i = 0; i < pic->ntested; i++)
    if (isfinite(pic->tested_error[i])) a[n++] = fabs(pic->tested_error[i]);
  if (n > 0) {
    qsort(a, (size_t)n, sizeof(double), compare_double);
    frond_index r = (frond_index)ceil(0.98 * (double)n) - 1;
    if (r < 0) r = 0;
    *scale = a[r] > 0 ? a[r] : a[n - 1];
  }
  *nfinite = n;
  free(a);
  return FROND_OK;
}

enum { ERROR_LEVELS = 64 }; /* colour levels each side of zero */

/* Draw the error map into the plot area of pn; ext as for the surface. */
static frond_status draw_error_panel(cairo_t *cr, cairo_surface_t *surf, uint32_t *buffer,
                                     size_t buffer_pixels, const frond_leaf_picture *pic,
                                     const panel *pn, double scale, int square, double fs,
                                     double ext[4])
{
  frond_index nv = pic->nvertices, nt = pic->ntriangles;
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
#define GROW(p)                                                                                   \
  do {                                                                                            \
    for (int c_ = 0; c_ < 2; c_++) {                                                              \
      if ((p)[c_] < lo[c_]) lo[c_] = (p)[c_];                                                     \
      if ((p)[c_] > hi[c_]) hi[c_] = (p)[c_];                                                     \
    }                                                                                             \
  } while (0)
  /* the footprint: the vertices' domain coordinates, else their (u, v) */
  const double *fp = pic->domain_uv ? pic->domain_uv : pic->uvw;
  const int fstride = pic->domain_uv ? 2 : 3;
  for (frond_index i = 0; i < 3 * nt; i++) GROW(fp + fstride * pic->triangles[i]);
  for (frond_index i = 0; i < pic->noutline; i++) GROW(pic->outline_uv + 2 * i);
  for (frond_index i = 0; i < pic->ntested; i++) GROW(pic->tested_uv + 2 * i);
  if (pic->npaths > 0)
    for (frond_index i = pic->path_start[0]; i < pic->path_start[pic->npaths]; i++)
      GROW(pic->path_uvw + 3 * i);
#undef GROW
  double dx = hi[0] - lo[0], dy = hi[1] - lo[1];
  /* a little room so that squares and lines on the edge are whole */
  double pad = 0.5 * square + 2;
  double aw = pn->w - 2 * pad, ah = pn->h - 2 * pad;
  double s = dx > 0 && dy > 0 ? fmin(aw / dx, ah / dy)
             : dx > 0        ? aw / dx
             : dy > 0        ? ah / dy
                             : 1;
  projection proj = {.oblique = 0, .scale = s};
  proj.centre[0] = 0.5 * (lo[0] + hi[0]);
  proj.centre[1] = 0.5 * (lo[1] + hi[1]);
  proj.ox = pn->x0 + 0.5 * pn->w;
  proj.oy = pn->y0 + 0.5 * pn->h;
  ext[0] = pn->y0 + 0.5 * (pn->h - s * dy) - pad;
  ext[1] = pn->y0 + 0.5 * (pn->h + s * dy) + pad;
  ext[2] = pn->x0 + 0.5 * (pn->w - s * dx) - pad;
  ext[3] = pn->x0 + 0.5 * (pn->w + s * dx) + pad;

  /* the leaf's footprint, light grey */
  double *xy = frond__malloc_array(2 * nv, sizeof(double));
  if (!xy) return FROND_ERR_NOMEM;
  plot_raster pr;
  plot_raster_begin(&pr, buffer, buffer_pixels, surf, pn->x0, pn->y0, pn->w, pn->h);
  for (frond_index i = 0; i < nv; i++) {
    double x, y, q[3] = {fp[fstride * i], fp[fstride * i + 1], 0};
    project(&proj, q, &x, &y);
    xy[2 * i] = pr.ss * (x - pn->x0);
    xy[2 * i + 1] = pr.ss * (y - pn->y0);
  }
  const double footprint[3] = {0.87, 0.87, 0.86};
  uint32_t grey = pack_rgb(footprint);
  for (frond_index t = 0; t < nt; t++) {
    const frond_index *tri = pic->triangles + 3 * t;
    fill_triangle(&pr.r, xy + 2 * tri[0], xy + 2 * tri[1], xy + 2 * tri[2], grey);
  }
  plot_raster_end(&pr, surf, pn->x0, pn->y0);
  free(xy);

  cairo_save(cr);
  cairo_rectangle(cr, pn->x0, pn->y0, pn->w, pn->h);
  cairo_clip(cr);
  /* the tested points, small squares binned by colour (one fill per level,
   * small errors first so that large ones stay on top; grey for NaN) */
  if (pic->ntested > 0) {
    enum { NBINS = 2 * ERROR_LEVELS + 2 };
    frond_index count[NBINS + 1] = {0};
    int *bin = frond__malloc_array(pic->ntested, sizeof(int));
    frond_index *sorted = frond__malloc_array(pic->ntested, sizeof(frond_index));
    if (!bin || !sorted) {
      free(bin);
      free(sorted);
      cairo_restore(cr);
      return FROND_ERR_NOMEM;
    }
    /* bin 0: non-finite; then levels by |level| ascending: 0, -1, +1, -2, +2, ... */
    for (frond_index i = 0; i < pic->ntested; i++) {
      double e = pic->tested_error[i];
      int b = 0;
      if (isfinite(e)) {
        double q = scale > 0 ? e / scale : 0;
        if (q > 1) q = 1;
        if (q < -1) q = -1;
        int level = (int)lround(q * ERROR_LEVELS);
        b = level == 0 ? 1 : level < 0 ? 2 * (-level) : 2 * level + 1;
      }
      bin[i] = b;
      count[b + 1]++;
    }
    for (int b = 0; b < NBINS; b++) count[b + 1] += count[b];
    frond_index start[NBINS + 1];
    memcpy(start, count, sizeof start);
    for (frond_index i = 0; i < pic->ntested; i++) sorted[count[bin[i]]++] = i;
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
    double half = 0.5 * square;
    for (int b = 0; b < NBINS; b++) {
      if (start[b + 1] == start[b]) continue;
      for (frond_index j = start[b]; j < start[b + 1]; j++) {
        frond_index i = sorted[j];
        double x, y, p[3] = {pic->tested_uv[2 * i], pic->tested_uv[2 * i + 1], 0};
        project(&proj, p, &x, &y);
        cairo_rectangle(cr, round(x - half), round(y - half), square, square);
      }
      double rgb[3] = {0.55, 0.55, 0.55};
      if (b > 0) {
        int level = b == 1 ? 0 : (b % 2 == 0 ? -(b / 2) : (b - 1) / 2);
        map_colour(&MAP_ERROR, 0.5 + 0.5 * level / (double)ERROR_LEVELS, rgb);
      }
      cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
      cairo_fill(cr);
    }
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
    free(bin);
    free(sorted);
  }

  /* the outline over the points, so that it stays whole */
  if (pic->noutline > 1) {
    for (frond_index i = 0; i < pic->noutline; i++) {
      double x, y, p[3] = {pic->outline_uv[2 * i], pic->outline_uv[2 * i + 1], 0};
      project(&proj, p, &x, &y);
      if (i == 0) cairo_move_to(cr, x, y);
      else cairo_line_to(cr, x, y);
    }
    cairo_close_path(cr);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_width(cr, fmax(1.0, fs * 0.1));
    cairo_set_source_rgb(cr, 0.30, 0.30, 0.30);
    cairo_stroke(cr);
  }

  cairo_restore(cr);

  /* paths are points in space: on the flattened leaf only the surface panel has them */
  if (!pic->domain_uv) draw_paths(cr, pic, &proj, pn->x0, pn->y0, pn->w, pn->h, fs);
  return FROND_OK;
}

/* ---- the picture ------------------------------------------------------------------------ */

static frond_status draw(cairo_t *cr, cairo_surface_t *surf, const frond_leaf_picture *pic,
                         int width, int height)
{
  frond_status st;
  double fs = 0.021 * fmin(width / 2.0, height);
  if (fs < 7) fs = 7;
  if (fs > 72) fs = 72;
  double margin = round(fs * 0.9);
  int square = (int)lround(fmin(width, height) / 270.0);
  if (square < 2) square = 2;
  if (square > 8) square = 8;

  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);

  surface_view sv;
  surface_view_init(&sv, pic);
  double wlo = sv.wmin, whi = sv.wmax;
  if (!(whi - wlo > 1e-12 * fmax(1.0, fabs(wlo)))) { /* flat: a unit span around it */
    double d = fabs(wlo) > 0 ? 0.01 * fabs(wlo) : 0.5;
    wlo -= d;
    whi += d;
  }
  double scale;
  frond_index nfinite;
  if ((st = error_scale(pic, &scale, &nfinite))) return st;

  double top = margin;
  cairo_set_source_rgb(cr, INK[0], INK[1], INK[2]);
  if (pic->title && *pic->title) {
    double tfs = fs * 1.35;
    fit_font(cr, pic->title, tfs, 1, width - 2 * margin);
    cairo_font_extents_t fe;
    cairo_font_extents(cr, &fe);
    show_text(cr, pic->title, width / 2.0, top + fe.ascent, 0.5);
    top += fe.ascent + fe.descent + fs * 0.6;
  }

  /* panel captions */
  char left_caption[128], right_caption[256];
  snprintf(left_caption, sizeof left_caption, "surface: %lld triangles, %s",
           (long long)pic->ntriangles, pic->curl_view ? "view along its axis" : "oblique view");
  const int on = pic->domain_label && *pic->domain_label;
  if (nfinite > 0)
    snprintf(right_caption, sizeof right_caption,
             "error at %lld tested points%s%s, colours clamped at \xc2\xb1%.3g "
             "(98th percentile of |error|)",
             (long long)pic->ntested, on ? " on the " : "", on ? pic->domain_label : "", scale);
  else if (pic->ntested > 0)
    snprintf(right_caption, sizeof right_caption, "%lld tested points, no finite error",
             (long long)pic->ntested);
  else
    snprintf(right_caption, sizeof right_caption, "no tested points");
  double cfs = fmax(fs * 0.85, 6.5), half = width / 2.0;
  set_font(cr, cfs, 0);
  cairo_font_extents_t cfe;
  cairo_font_extents(cr, &cfe);
  cairo_set_source_rgb(cr, 0.35, 0.35, 0.38);
  /* (left out where they would be too small to read) */
  if (fit_font(cr, left_caption, cfs, 0, half - 2 * margin) >= 6)
    show_text(cr, left_caption, margin, top + cfe.ascent, 0);
  if (fit_font(cr, right_caption, cfs, 0, half - 2 * margin) >= 6)
    show_text(cr, right_caption, half + margin, top + cfe.ascent, 0);
  top += cfe.ascent + cfe.descent + fs * 0.8;

  colour_bar hbar, ebar;
  colour_bar_init(cr, &hbar, &MAP_HEIGHT, wlo, whi,
                  pic->height_label && *pic->height_label ? pic->height_label : "height", fs);
  double es = scale > 0 ? scale : 1;
  colour_bar_init(cr, &ebar, &MAP_ERROR, -es, es,
                  pic->error_label && *pic->error_label ? pic->error_label : "error", fs);

  panel left, right;
  double bottom = height - margin;
  panel_layout(&left, margin, half - margin * 0.5, top, bottom, colour_bar_strip(&hbar, fs));
  panel_layout(&right, half + margin * 0.5, width - margin, top, bottom,
               colour_bar_strip(&ebar, fs));

  /* one 2x2 raster buffer for both panels, when it is not too large */
  size_t npx = (size_t)4 * (size_t)fmax((double)left.w * left.h, (double)right.w * right.h);
  uint32_t *buffer = NULL;
  if ((double)npx <= 4 * SUPERSAMPLE_MAX_PIXELS)
    buffer = frond__malloc_array((frond_index)npx, sizeof(uint32_t));
  if (!buffer) npx = 0; /* draw without the smooth silhouette rather than fail */

  double ext[4], x;
  st = draw_surface_panel(cr, surf, buffer, npx, pic, &sv, &left, wlo, whi, fs, ext);
  if (st == FROND_OK) {
    x = bar_extent(&left, ext, fs);
    colour_bar_draw(cr, &hbar, x, ext[0], ext[1], fs);
    st = draw_error_panel(cr, surf, buffer, npx, pic, &right, scale, square, fs, ext);
  }
  if (st == FROND_OK && nfinite > 0) {
    x = bar_extent(&right, ext, fs);
    colour_bar_draw(cr, &ebar, x, ext[0], ext[1], fs);
  }
  free(buffer);
  return st;
}

frond_status frond_leaf_picture_write(const char *path, const frond_leaf_picture *pic, int width,
                                      int height, frond_error *err)
{
  frond_error_clear(err);
  frond_status st = validate(path, pic, width, height, err);
  if (st) return st;

  cairo_surface_t *surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  if (cairo_surface_status(surf) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(surf);
    return frond__fail(err, FROND_ERR_NOMEM, "%s: cannot allocate a %dx%d image", path, width,
                       height);
  }
  cairo_t *cr = cairo_create(surf);
  st = draw(cr, surf, pic, width, height);
  if (st == FROND_OK && cairo_status(cr) != CAIRO_STATUS_SUCCESS)
    st = cairo_status(cr) == CAIRO_STATUS_NO_MEMORY ? FROND_ERR_NOMEM : FROND_ERR_INVALID;
  const char *why = cairo_status_to_string(cairo_status(cr));
  cairo_destroy(cr);
  if (st) {
    cairo_surface_destroy(surf);
    if (st == FROND_ERR_NOMEM)
      return frond__fail(err, st, "%s: out of memory drawing the leaf picture", path);
    return frond__fail(err, st, "%s: drawing failed: %s", path, why);
  }

  /* into a temporary file beside path, renamed over it when complete: a
   * reader never sees half a picture, a failure leaves the old one */
  char tmp[4200];
  if (snprintf(tmp, sizeof tmp, "%s.XXXXXX", path) >= (int)sizeof tmp) {
    cairo_surface_destroy(surf);
    return frond__fail(err, FROND_ERR_INVALID, "%s: path too long", path);
  }
  int fd = mkstemp(tmp);
  if (fd < 0) {
    int e = errno;
    cairo_surface_destroy(surf);
    return frond__fail(err, FROND_ERR_IO, "%s: cannot create a temporary file: %s", path,
                       FROND__STRERROR(e));
  }
  fchmod(fd, 0644); /* mkstemp's 0600 would make the picture private */
  close(fd);
  errno = 0;
  cairo_status_t cs = cairo_surface_write_to_png(surf, tmp);
  int e = errno;
  cairo_surface_destroy(surf);
  if (cs == CAIRO_STATUS_SUCCESS && rename(tmp, path) != 0) {
    e = errno;
    cs = CAIRO_STATUS_WRITE_ERROR;
  }
  if (cs != CAIRO_STATUS_SUCCESS) {
    remove(tmp);
    return frond__fail(err, cs == CAIRO_STATUS_NO_MEMORY ? FROND_ERR_NOMEM : FROND_ERR_IO,
                       "%s: cannot write the PNG: %s", path,
                       e ? FROND__STRERROR(e) : cairo_status_to_string(cs));
  }
  return FROND_OK;
}

#endif /* FROND_HAVE_CAIRO */
