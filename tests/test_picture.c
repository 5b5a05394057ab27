/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Leaf pictures: a PNG of the right size whose panels are drawn, shaded and
 * seamless; every argument error is reported, and an unwritable file is an
 * I/O error that names it.  Skips (77) when frond was built without cairo. */
#define _GNU_SOURCE /* RTLD_DEFAULT */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "testutil.h"

#ifdef FROND_HAVE_CAIRO
#include <cairo/cairo.h>
#include <dlfcn.h>

/* The program is linked with libfrond.la alone, and Debian's libtool does
 * not hand a library's own dependencies (-lcairo) on to the programs linked
 * with it (link_all_deplibs=no), so direct calls to cairo do not link.  The
 * few cairo functions that read the picture back are looked up in the
 * running process instead, where libfrond brought cairo in. */
typedef struct cairo_api {
  cairo_surface_t *(*create_from_png)(const char *);
  cairo_status_t (*surface_status)(cairo_surface_t *);
  const char *(*status_to_string)(cairo_status_t);
  void (*surface_flush)(cairo_surface_t *);
  cairo_format_t (*get_format)(cairo_surface_t *);
  int (*get_width)(cairo_surface_t *);
  int (*get_height)(cairo_surface_t *);
  int (*get_stride)(cairo_surface_t *);
  unsigned char *(*get_data)(cairo_surface_t *);
  void (*surface_destroy)(cairo_surface_t *);
} cairo_api;

static void *cairo_symbol(const char *name)
{
  void *f = dlsym(RTLD_DEFAULT, name);
  ck_assert_msg(f != NULL, "%s is not loaded with libfrond", name);
  return f;
}

/* cairo and fontconfig keep their font caches for the life of the process,
 * in a form LeakSanitizer reports as leaks at exit (pointers fontconfig
 * stores as offsets); release them after each test.  Nothing of cairo's is
 * alive between tests, as cairo_debug_reset_static_data requires. */
static void release_font_caches(void)
{
  void (*reset)(void), (*fc_fini)(void);
  *(void **)(void *)&reset = dlsym(RTLD_DEFAULT, "cairo_debug_reset_static_data");
  *(void **)(void *)&fc_fini = dlsym(RTLD_DEFAULT, "FcFini");
  if (reset) reset();
  if (fc_fini) fc_fini();
}

#define CAIRO_FN(field, name) *(void **)(void *)&api->field = cairo_symbol(#name)

static void load_cairo(cairo_api *api)
{
  CAIRO_FN(create_from_png, cairo_image_surface_create_from_png);
  CAIRO_FN(surface_status, cairo_surface_status);
  CAIRO_FN(status_to_string, cairo_status_to_string);
  CAIRO_FN(surface_flush, cairo_surface_flush);
  CAIRO_FN(get_format, cairo_image_surface_get_format);
  CAIRO_FN(get_width, cairo_image_surface_get_width);
  CAIRO_FN(get_height, cairo_image_surface_get_height);
  CAIRO_FN(get_stride, cairo_image_surface_get_stride);
  CAIRO_FN(get_data, cairo_image_surface_get_data);
  CAIRO_FN(surface_destroy, cairo_surface_destroy);
}

/* ---- a synthetic leaf: a bump on a tilted grid ----------------------------------------- */

typedef struct scene {
  frond_leaf_picture pic;
  double *uvw, *normals, *outline, *tuv, *terr, *path;
  frond_index *tri, path_start[3];
} scene;

enum { LEN_U = 120, LEN_V = 70 };

static double bump(double u, double v, double *du, double *dv)
{
  double a = (u - 55) / 30, b = (v - 38) / 22, q = 1 + a * a + b * b;
  if (du) *du = -9 * 2 * a / 30 / (q * q) + 0.04;
  if (dv) *dv = -9 * 2 * b / 22 / (q * q);
  return 9 / q + 0.04 * u;
}

/* An n x m grid of cells (2nm triangles) over LEN_U x LEN_V, its boundary as
 * the outline, ntest tested points with a smooth signed error, and two
 * droplet paths running downhill from near the top of the bump. */
static void scene_make(scene *s, int n, int m, frond_index ntest, int flat)
{
  memset(s, 0, sizeof *s);
  frond_index nv = (frond_index)(n + 1) * (m + 1), nt = 2 * (frond_index)n * m;
  s->uvw = malloc(sizeof(double) * 3 * nv);
  s->normals = malloc(sizeof(double) * 3 * nv);
  s->tri = malloc(sizeof(frond_index) * 3 * nt);
  ck_assert(s->uvw && s->normals && s->tri);
  for (int j = 0; j <= m; j++)
    for (int i = 0; i <= n; i++) {
      frond_index k = (frond_index)j * (n + 1) + i;
      double u = LEN_U * (double)i / n, v = LEN_V * (double)j / m, du, dv;
      double w = flat ? 2.0 : bump(u, v, &du, &dv);
      if (flat) du = dv = 0;
      double len = sqrt(du * du + dv * dv + 1);
      s->uvw[3 * k] = u, s->uvw[3 * k + 1] = v, s->uvw[3 * k + 2] = w;
      s->normals[3 * k] = -du / len, s->normals[3 * k + 1] = -dv / len;
      s->normals[3 * k + 2] = 1 / len;
    }
  frond_index t = 0;
  for (int j = 0; j < m; j++)
    for (int i = 0; i < n; i++) {
      frond_index a = (frond_index)j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      frond_index *p = s->tri + 3 * t;
      p[0] = a, p[1] = b, p[2] = d, p[3] = a, p[4] = d, p[5] = c;
      t += 2;
    }
  frond_index nout = 2 * (frond_index)(n + m);
  s->outline = malloc(sizeof(double) * 2 * nout);
  for (frond_index k = 0; k < nout; k++) {
    double u, v;
    if (k < n) u = LEN_U * (double)k / n, v = 0;
    else if (k < n + m) u = LEN_U, v = LEN_V * (double)(k - n) / m;
    else if (k < 2 * n + m) u = LEN_U * (1 - (double)(k - n - m) / n), v = LEN_V;
    else u = 0, v = LEN_V * (1 - (double)(k - 2 * n - m) / m);
    s->outline[2 * k] = u, s->outline[2 * k + 1] = v;
  }
  s->tuv = malloc(sizeof(double) * 2 * (ntest + 1));
  s->terr = malloc(sizeof(double) * (ntest + 1));
  unsigned long long seed = 12345;
  for (frond_index k = 0; k < ntest; k++) {
    double u = LEN_U * test_uniform(&seed), v = LEN_V * test_uniform(&seed);
    s->tuv[2 * k] = u, s->tuv[2 * k + 1] = v;
    s->terr[k] = 0.02 * sin(u / 9) * cos(v / 7) + 0.004 * (test_uniform(&seed) - 0.5);
  }
  if (ntest > 10) s->terr[3] = 0.5, s->terr[7] = -0.4; /* outliers beyond the 98th percentile */

  /* two paths of 60 steps downhill on the bump */
  enum { STEPS = 60 };
  s->path = malloc(sizeof(double) * 3 * 2 * STEPS);
  const double start[2][2] = {{58, 42}, {50, 33}};
  for (int p = 0; p < 2; p++) {
    double u = start[p][0], v = start[p][1];
    for (int k = 0; k < STEPS; k++) {
      double du, dv, w = bump(u, v, &du, &dv), g = sqrt(du * du + dv * dv) + 1e-12;
      double *q = s->path + 3 * (p * STEPS + k);
      q[0] = u, q[1] = v, q[2] = w;
      u -= 1.2 * du / g, v -= 1.2 * dv / g;
      if (u < 0) u = 0;
      if (u > LEN_U) u = LEN_U;
      if (v < 0) v = 0;
      if (v > LEN_V) v = LEN_V;
    }
  }
  s->path_start[0] = 0, s->path_start[1] = STEPS, s->path_start[2] = 2 * STEPS;

  frond_leaf_picture *pic = &s->pic;
  pic->nvertices = nv;
  pic->uvw = s->uvw;
  pic->normals = s->normals;
  pic->ntriangles = nt;
  pic->triangles = s->tri;
  pic->noutline = nout;
  pic->outline_uv = s->outline;
  pic->ntested = ntest;
  pic->tested_uv = s->tuv;
  pic->tested_error = s->terr;
  pic->npaths = 2;
  pic->path_start = s->path_start;
  pic->path_uvw = s->path;
  pic->title = "synthetic leaf: a bump on a tilted plane";
  pic->height_label = "height (mm)";
  pic->error_label = "fit \xe2\x88\x92 data (mm)";
}

static void scene_free(scene *s)
{
  free(s->uvw);
  free(s->normals);
  free(s->tri);
  free(s->outline);
  free(s->tuv);
  free(s->terr);
  free(s->path);
}

/* ---- files ----------------------------------------------------------------------------- */

/* A fresh temporary directory per test, and a file name in it. */
static char tmpdir[64];

static void make_tmpdir(void)
{
  snprintf(tmpdir, sizeof tmpdir, "/tmp/frond-picture-XXXXXX");
  ck_assert_ptr_nonnull(mkdtemp(tmpdir));
}

static const char *tmpfile_path(char *buf, size_t size, const char *name)
{
  snprintf(buf, size, "%s/%s", tmpdir, name);
  return buf;
}

static void remove_tmp(const char *file)
{
  if (file) remove(file);
  rmdir(tmpdir);
}

static int file_exists(const char *path)
{
  struct stat st;
  return stat(path, &st) == 0;
}

/* Check the PNG signature and the IHDR size. */
static void expect_png_header(const char *path, int width, int height)
{
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  unsigned char h[24];
  FILE *f = fopen(path, "rb");
  ck_assert_msg(f != NULL, "%s was not written", path);
  size_t got = fread(h, 1, sizeof h, f);
  fclose(f);
  ck_assert_uint_eq(got, sizeof h);
  ck_assert_msg(memcmp(h, sig, 8) == 0, "%s: no PNG signature", path);
  ck_assert_msg(memcmp(h + 12, "IHDR", 4) == 0, "%s: first chunk is not IHDR", path);
  unsigned long w = (unsigned long)h[16] << 24 | h[17] << 16 | h[18] << 8 | h[19];
  unsigned long hh = (unsigned long)h[20] << 24 | h[21] << 16 | h[22] << 8 | h[23];
  ck_assert_uint_eq(w, (unsigned long)width);
  ck_assert_uint_eq(hh, (unsigned long)height);
}

/* The picture read back, as 0xRRGGBB pixels (caller frees). */
static uint32_t *read_pixels(const char *path, int *width, int *height)
{
  cairo_api cairo;
  load_cairo(&cairo);
  cairo_surface_t *img = cairo.create_from_png(path);
  ck_assert_msg(cairo.surface_status(img) == CAIRO_STATUS_SUCCESS, "%s: %s", path,
                cairo.status_to_string(cairo.surface_status(img)));
  cairo.surface_flush(img);
  cairo_format_t format = cairo.get_format(img);
  ck_assert_msg(format == CAIRO_FORMAT_RGB24 || format == CAIRO_FORMAT_ARGB32,
                "%s: unexpected pixel format %d", path, (int)format);
  int w = cairo.get_width(img), h = cairo.get_height(img), stride = cairo.get_stride(img);
  const unsigned char *data = cairo.get_data(img);
  uint32_t *px = malloc(sizeof(uint32_t) * (size_t)w * (size_t)h);
  ck_assert_ptr_nonnull(px);
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      px[(size_t)y * w + x] = *(const uint32_t *)(const void *)(data + (size_t)y * stride + 4 * x) &
                              0xffffffu;
  cairo.surface_destroy(img);
  *width = w;
  *height = h;
  return px;
}

static int compare_u32(const void *a, const void *b)
{
  uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
  return (x > y) - (x < y);
}

/* Pixels of columns x0..x1-1 that are not white, and how many distinct
 * colours they have. */
static void count_ink(const uint32_t *px, int w, int h, int x0, int x1, long *ink, long *distinct)
{
  uint32_t *c = malloc(sizeof(uint32_t) * (size_t)(x1 - x0) * (size_t)h);
  long n = 0;
  for (int y = 0; y < h; y++)
    for (int x = x0; x < x1; x++)
      if (px[(size_t)y * w + x] != 0xffffffu) c[n++] = px[(size_t)y * w + x];
  qsort(c, (size_t)n, sizeof *c, compare_u32);
  long d = 0;
  for (long i = 0; i < n; i++)
    if (i == 0 || c[i] != c[i - 1]) d++;
  free(c);
  *ink = n;
  *distinct = d;
}

static double luminance(uint32_t p)
{
  return (0.2126 * (p >> 16 & 0xff) + 0.7152 * (p >> 8 & 0xff) + 0.0722 * (p & 0xff)) / 255;
}

/* Write s's picture to name in the temp dir; returns the status and the path. */
static frond_status write_scene(const scene *s, const char *name, int w, int h, char *path,
                                size_t psize, frond_error *err)
{
  tmpfile_path(path, psize, name);
  return frond_leaf_picture_write(path, &s->pic, w, h, err);
}

/* Both panels inked (over a tenth of each), the surface in over 300 colours,
 * and the error map using both ends of its diverging colour map. */
static void expect_panels(const uint32_t *px, int w, int h)
{
  long ink_left, distinct_left, ink_right, distinct_right;
  count_ink(px, w, h, 0, w / 2, &ink_left, &distinct_left);
  count_ink(px, w, h, w / 2, w, &ink_right, &distinct_right);
  long panel = (long)(w / 2) * h;
  ck_assert_msg(ink_left > panel / 10, "left panel nearly empty: %ld pixels drawn", ink_left);
  ck_assert_msg(ink_right > panel / 10, "right panel nearly empty: %ld pixels drawn", ink_right);
  ck_assert_msg(distinct_left > 300, "left panel has only %ld colours", distinct_left);
  ck_assert_msg(distinct_right > 20, "right panel has only %ld colours", distinct_right);
  long blue = 0, red = 0;
  for (size_t i = 0; i < (size_t)w * h; i++) {
    if ((int)(i % w) < w / 2) continue;
    int r = px[i] >> 16 & 0xff, g = px[i] >> 8 & 0xff, b = px[i] & 0xff;
    if (b > r + 60 && b > g + 20) blue++;
    if (r > b + 60 && r > g + 60) red++;
  }
  ck_assert_msg(blue > 100 && red > 100, "error map: %ld blue, %ld red pixels", blue, red);
}

/* ---- the picture ----------------------------------------------------------------------- */

START_TEST(test_writes_png)
{
  scene s;
  scene_make(&s, 100, 100, 2500, 0); /* 20000 triangles */
  make_tmpdir();
  char path[256];
  frond_error err;
  frond_status st = write_scene(&s, "leaf.png", 1000, 520, path, sizeof path, &err);
  ck_assert_msg(st == FROND_OK, "status %d: %s", (int)st, err.message);
  ck_assert_int_eq(err.code, FROND_OK);
  expect_png_header(path, 1000, 520);

  int w, h;
  uint32_t *px = read_pixels(path, &w, &h);
  ck_assert_int_eq(w, 1000);
  ck_assert_int_eq(h, 520);
  /* height colours and shading: many colours, dark and light */
  expect_panels(px, w, h);
  double lmin = 1, lmax = 0;
  for (int y = h / 4; y < 3 * h / 4; y++)
    for (int x = w / 8; x < 3 * w / 8; x++) {
      uint32_t p = px[(size_t)y * w + x];
      if (p == 0xffffffu) continue;
      lmin = fmin(lmin, luminance(p));
      lmax = fmax(lmax, luminance(p));
    }
  ck_assert_msg(lmax - lmin > 0.4, "left panel luminance only spans %g..%g", lmin, lmax);
  free(px);
  remove_tmp(path);
  scene_free(&s);
}
END_TEST

/* A flat surface has one colour: any other colour inside it would be a seam. */
START_TEST(test_no_seams)
{
  scene s;
  scene_make(&s, 90, 60, 0, 1);
  s.pic.npaths = 0;
  s.pic.title = NULL;
  make_tmpdir();
  char path[256];
  frond_error err;
  ck_assert_int_eq(write_scene(&s, "flat.png", 800, 600, path, sizeof path, &err), FROND_OK);
  int w, h;
  uint32_t *px = read_pixels(path, &w, &h);
  /* the surface is one colour: a convex parallelogram in which every row
   * and every column of that colour must be one unbroken run */
  uint32_t c = px[(size_t)(h / 2) * w + w / 4];
  ck_assert_uint_ne(c, 0xffffffu);
  long n = 0, rows = 0, cols = 0;
  for (int y = 0; y < h; y++) {
    int first = -1, last = -1;
    for (int x = 0; x < w / 2; x++)
      if (px[(size_t)y * w + x] == c) {
        if (first < 0) first = x;
        last = x;
        n++;
      }
    if (first < 0) continue;
    rows++;
    for (int x = first; x <= last; x++)
      ck_assert_msg(px[(size_t)y * w + x] == c, "a seam at (%d, %d): %06x inside %06x", x, y,
                    (unsigned)px[(size_t)y * w + x], (unsigned)c);
  }
  for (int x = 0; x < w / 2; x++) {
    int first = -1, last = -1;
    for (int y = 0; y < h; y++)
      if (px[(size_t)y * w + x] == c) {
        if (first < 0) first = y;
        last = y;
      }
    if (first < 0) continue;
    cols++;
    for (int y = first; y <= last; y++)
      ck_assert_msg(px[(size_t)y * w + x] == c, "a seam at (%d, %d): %06x inside %06x", x, y,
                    (unsigned)px[(size_t)y * w + x], (unsigned)c);
  }
  ck_assert_msg(n > (long)w * h / 20 && rows > h / 5 && cols > w / 5,
                "the flat surface covers only %ld pixels, %ld rows, %ld columns", n, rows, cols);
  free(px);
  remove_tmp(path);
  scene_free(&s);
}
END_TEST

START_TEST(test_null_normals_no_points_no_paths)
{
  scene s;
  scene_make(&s, 60, 40, 0, 0);
  s.pic.normals = NULL;
  s.pic.ntested = 0;
  s.pic.npaths = 0;
  s.pic.noutline = 0;
  s.pic.title = NULL;
  s.pic.height_label = NULL;
  s.pic.error_label = NULL;
  make_tmpdir();
  char path[256];
  frond_error err;
  frond_status st = write_scene(&s, "bare.png", 640, 400, path, sizeof path, &err);
  ck_assert_msg(st == FROND_OK, "status %d: %s", (int)st, err.message);
  expect_png_header(path, 640, 400);
  int w, h;
  uint32_t *px = read_pixels(path, &w, &h);
  long ink, distinct;
  count_ink(px, w, h, 0, w / 2, &ink, &distinct);
  ck_assert_msg(distinct > 100, "computed normals: only %ld colours", distinct);
  count_ink(px, w, h, w / 2, w, &ink, &distinct);
  ck_assert_msg(ink > (long)(w / 2) * h / 10, "footprint missing: %ld pixels", ink);
  free(px);
  remove(path);

  /* also with paths but no tested points, and points whose errors are all
   * zero or not finite */
  scene_free(&s);
  scene_make(&s, 60, 40, 50, 0);
  s.pic.normals = NULL;
  for (int k = 0; k < 50; k++) s.terr[k] = k % 2 ? 0.0 : NAN;
  st = write_scene(&s, "zero.png", 640, 400, path, sizeof path, &err);
  ck_assert_msg(st == FROND_OK, "status %d: %s", (int)st, err.message);
  expect_png_header(path, 640, 400);
  for (int k = 0; k < 50; k++) s.terr[k] = NAN;
  ck_assert_int_eq(write_scene(&s, "nan.png", 640, 400, path, sizeof path, &err), FROND_OK);
  remove(path);
  tmpfile_path(path, sizeof path, "zero.png");
  remove_tmp(path);
  scene_free(&s);
}
END_TEST

START_TEST(test_size_limits)
{
  scene s;
  scene_make(&s, 20, 10, 30, 0);
  make_tmpdir();
  char path[256];
  frond_error err;
  ck_assert_int_eq(write_scene(&s, "min.png", 200, 200, path, sizeof path, &err), FROND_OK);
  expect_png_header(path, 200, 200);
  remove(path);
  ck_assert_int_eq(write_scene(&s, "wide.png", 3000, 200, path, sizeof path, &err), FROND_OK);
  expect_png_header(path, 3000, 200);
  remove(path);
  static const int bad[][2] = {{199, 400}, {400, 199}, {8001, 400}, {400, 8001}, {0, 0}, {-5, 300}};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    ck_assert_int_eq(write_scene(&s, "bad.png", bad[i][0], bad[i][1], path, sizeof path, &err),
                     FROND_ERR_INVALID);
    ck_assert_int_eq(err.code, FROND_ERR_INVALID);
    ck_assert_msg(strstr(err.message, "size"), "message '%s'", err.message);
    ck_assert_msg(!file_exists(path), "a file was left for size %dx%d", bad[i][0], bad[i][1]);
  }
  remove_tmp(NULL);
  scene_free(&s);
}
END_TEST

START_TEST(test_invalid_input)
{
  scene s;
  scene_make(&s, 20, 10, 30, 0);
  make_tmpdir();
  char path[256];
  frond_error err;
  tmpfile_path(path, sizeof path, "bad.png");

  ck_assert_int_eq(frond_leaf_picture_write(NULL, &s.pic, 400, 300, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_leaf_picture_write("", &s.pic, 400, 300, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_leaf_picture_write(path, NULL, 400, 300, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_leaf_picture_write(path, NULL, 400, 300, NULL), FROND_ERR_INVALID);

  /* vertex index out of range, either side */
  frond_index keep = s.tri[7];
  s.tri[7] = s.pic.nvertices;
  ck_assert_int_eq(write_scene(&s, "bad.png", 400, 300, path, sizeof path, &err),
                   FROND_ERR_INVALID);
  ck_assert_msg(strstr(err.message, "triangle 2") && strstr(err.message, "index"), "'%s'",
                err.message);
  s.tri[7] = -1;
  ck_assert_int_eq(write_scene(&s, "bad.png", 400, 300, path, sizeof path, &err),
                   FROND_ERR_INVALID);
  s.tri[7] = keep;

  /* non-finite vertex, normal, outline point, tested position and path point */
  double *slots[] = {&s.uvw[3 * 5 + 2], &s.normals[3 * 4], &s.outline[3], &s.tuv[8], &s.path[7]};
  const char *names[] = {"vertex 5", "normal 4", "outline point 1", "tested point 4",
                         "path point 2"};
  for (int k = 0; k < 5; k++) {
    double old = *slots[k];
    *slots[k] = k == 1 ? INFINITY : NAN;
    ck_assert_int_eq(write_scene(&s, "bad.png", 400, 300, path, sizeof path, &err),
                     FROND_ERR_INVALID);
    ck_assert_msg(strstr(err.message, names[k]), "message '%s' lacks '%s'", err.message,
                  names[k]);
    *slots[k] = old;
  }

  /* paths: decreasing starts, a negative first start, missing arrays */
  s.path_start[1] = 130;
  ck_assert_int_eq(write_scene(&s, "bad.png", 400, 300, path, sizeof path, &err),
                   FROND_ERR_INVALID);
  ck_assert_msg(strstr(err.message, "path_start"), "'%s'", err.message);
  s.path_start[1] = 60;
  s.path_start[0] = -1;
  ck_assert_int_eq(write_scene(&s, "bad.png", 400, 300, path, sizeof path, &err),
                   FROND_ERR_INVALID);
  s.path_start[0] = 0;
  s.pic.path_uvw = NULL;
  ck_assert_int_eq(write_scene(&s, "bad.png", 400, 300, path, sizeof path, &err),
                   FROND_ERR_INVALID);
  s.pic.path_uvw = s.path;

  /* counts and arrays */
  s.pic.ntriangles = 0;
  ck_assert_int_eq(write_scene(&s, "bad.png", 400, 300, path, sizeof path, &err),
                   FROND_ERR_INVALID);
  s.pic.ntriangles = -3;
  ck_assert_int_eq(write_scene(&s, "bad.png", 400, 300, path, sizeof path, &err),
                   FROND_ERR_INVALID);
  s.pic.ntriangles = 400;
  s.pic.triangles = NULL;
  ck_assert_int_eq(write_scene(&s, "bad.png", 400, 300, path, sizeof path, &err),
                   FROND_ERR_INVALID);
  s.pic.triangles = s.tri;
  s.pic.tested_error = NULL;
  ck_assert_int_eq(write_scene(&s, "bad.png", 400, 300, path, sizeof path, &err),
                   FROND_ERR_INVALID);
  s.pic.tested_error = s.terr;
  s.pic.outline_uv = NULL;
  ck_assert_int_eq(write_scene(&s, "bad.png", 400, 300, path, sizeof path, &err),
                   FROND_ERR_INVALID);
  s.pic.outline_uv = s.outline;
  ck_assert_msg(!file_exists(path), "a file was written for invalid input");

  /* and, restored, it draws */
  ck_assert_int_eq(write_scene(&s, "bad.png", 400, 300, path, sizeof path, &err), FROND_OK);
  ck_assert_int_eq(err.code, FROND_OK);
  remove_tmp(path);
  scene_free(&s);
}
END_TEST

START_TEST(test_unwritable_path)
{
  scene s;
  scene_make(&s, 20, 10, 30, 0);
  make_tmpdir();
  char path[256];
  frond_error err;
  snprintf(path, sizeof path, "%s/no-such-dir/leaf.png", tmpdir);
  ck_assert_int_eq(frond_leaf_picture_write(path, &s.pic, 400, 300, &err), FROND_ERR_IO);
  ck_assert_int_eq(err.code, FROND_ERR_IO);
  ck_assert_msg(strstr(err.message, path), "message '%s' does not name %s", err.message, path);
  ck_assert_msg(strchr(err.message, '\n') == NULL, "message spans lines");
  /* a directory where the file should be */
  ck_assert_int_eq(frond_leaf_picture_write(tmpdir, &s.pic, 400, 300, &err), FROND_ERR_IO);
  ck_assert_msg(strstr(err.message, tmpdir), "message '%s'", err.message);
  remove_tmp(NULL);
  scene_free(&s);
}
END_TEST

/* The size the leaf pipeline draws (1600 x 800, 60k triangles, 7000 tested
 * points); `time tests/test_picture` shows the cost, no timing is asserted. */
START_TEST(test_pipeline_size)
{
  scene s;
  scene_make(&s, 220, 136, 7000, 0); /* 59840 triangles */
  make_tmpdir();
  char path[256];
  frond_error err;
  frond_status st = write_scene(&s, "big.png", 1600, 800, path, sizeof path, &err);
  ck_assert_msg(st == FROND_OK, "status %d: %s", (int)st, err.message);
  expect_png_header(path, 1600, 800);
  /* at the pipeline's size the whole surface and the error map are drawn:
   * both panels inked, shaded in many colours, both ends of the error map */
  int w, h;
  uint32_t *px = read_pixels(path, &w, &h);
  ck_assert_int_eq(w, 1600);
  ck_assert_int_eq(h, 800);
  expect_panels(px, w, h);
  free(px);
  remove_tmp(path);
  scene_free(&s);
}
END_TEST

START_TEST(test_available)
{
  ck_assert_int_eq(frond_picture_available(), 1);
}
END_TEST

static Suite *picture_suite(void)
{
  Suite *s = suite_create("picture");
  TCase *tc = tcase_create("draw");
  tcase_set_timeout(tc, 60);
  tcase_add_checked_fixture(tc, NULL, release_font_caches);
  tcase_add_test(tc, test_available);
  tcase_add_test(tc, test_writes_png);
  tcase_add_test(tc, test_no_seams);
  tcase_add_test(tc, test_null_normals_no_points_no_paths);
  tcase_add_test(tc, test_pipeline_size);
  suite_add_tcase(s, tc);

  tc = tcase_create("errors");
  tcase_set_timeout(tc, 60);
  tcase_add_checked_fixture(tc, NULL, release_font_caches);
  tcase_add_test(tc, test_size_limits);
  tcase_add_test(tc, test_invalid_input);
  tcase_add_test(tc, test_unwritable_path);
  suite_add_tcase(s, tc);
  return s;
}

int main(void) { return test_run_suite(picture_suite()); }

#else /* no cairo: the library must say so, and the suite is skipped */

int main(void)
{
  frond_leaf_picture pic;
  frond_error err;
  memset(&pic, 0, sizeof pic);
  if (frond_picture_available() != 0) return 1;
  if (frond_leaf_picture_write("/tmp/frond-picture-unused.png", &pic, 400, 300, &err) !=
      FROND_ERR_UNSUPPORTED)
    return 1;
  fprintf(stderr, "test_picture: frond was built without cairo: skipped (%s)\n", err.message);
  return TEST_SKIP;
}

#endif
