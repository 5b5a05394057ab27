/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Scan reader (text and PLY) and surface writers (PLY, VTU): every error names the file. */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

/* ---- helpers ----------------------------------------------------------------------------- */

/* Bytes built up by a test: text, or a binary PLY body value by value. */
typedef struct bytes {
  unsigned char *b;
  size_t n, cap;
  int big; /* byte order of the numbers put */
} bytes;

static void put_raw(bytes *s, const void *p, size_t k)
{
  if (s->n + k > s->cap) {
    s->cap = 2 * (s->n + k) + 64;
    s->b = realloc(s->b, s->cap);
    ck_assert_ptr_nonnull(s->b);
  }
  memcpy(s->b + s->n, p, k);
  s->n += k;
}

static void put_text(bytes *s, const char *t) { put_raw(s, t, strlen(t)); }

/* The low nbytes of bits, one byte at a time in s's byte order. */
static void put_bits(bytes *s, uint64_t bits, int nbytes)
{
  for (int i = 0; i < nbytes; i++) {
    int shift = 8 * (s->big ? nbytes - 1 - i : i);
    unsigned char c = (unsigned char)(bits >> shift);
    put_raw(s, &c, 1);
  }
}

static void put_f32(bytes *s, float v)
{
  uint32_t u;
  memcpy(&u, &v, 4);
  put_bits(s, u, 4);
}

static void put_f64(bytes *s, double v)
{
  uint64_t u;
  memcpy(&u, &v, 8);
  put_bits(s, u, 8);
}

static char *read_whole(const char *path, size_t *len)
{
  FILE *f = fopen(path, "rb");
  ck_assert_ptr_nonnull(f);
  fseek(f, 0, SEEK_END);
  long size = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *buf = malloc((size_t)size + 1);
  ck_assert_ptr_nonnull(buf);
  ck_assert_uint_eq(fread(buf, 1, (size_t)size, f), (size_t)size);
  buf[size] = '\0';
  fclose(f);
  if (len) *len = (size_t)size;
  return buf;
}

/* Stands in for stale outputs, to check that failures reset them. */
static double stale_array[1];
#define STALE_XYZ stale_array

static frond_status scan_bytes(char *path, size_t psize, const void *data, size_t len,
                               frond_index *n, double **xyz, frond_error *err)
{
  ck_assert_ptr_nonnull(test_write_temp(path, psize, data, len));
  frond_status st = frond_scan_read(path, n, xyz, err);
  remove(path);
  return st;
}

/* Read data that must parse; returns the points (caller frees) and their count in *n. */
static double *scan_ok_at(const char *where, const void *data, size_t len, frond_index *n)
{
  char path[256];
  double *xyz = STALE_XYZ;
  frond_error err;
  frond_status st = scan_bytes(path, sizeof path, data, len, n, &xyz, &err);
  ck_assert_msg(st == FROND_OK, "%s: status %d: %s", where, (int)st, err.message);
  ck_assert_msg(xyz != NULL && xyz != STALE_XYZ, "%s: no points", where);
  ck_assert_int_eq(err.code, FROND_OK);
  return xyz;
}

#define SCAN_OK(text, n) scan_ok_at(#text, text, sizeof(text) - 1, n)

/* Read data that must fail with code; the message must start with "FILE:LINE: " (line > 0) or
 * "FILE: ", contain needle, and be one line; the outputs must be reset. */
static void expect_error_at(const char *where, const void *data, size_t len, frond_status code,
                            long line, const char *needle)
{
  char path[256], prefix[300];
  frond_index n = 99;
  double *xyz = STALE_XYZ;
  frond_error err;
  frond_status st = scan_bytes(path, sizeof path, data, len, &n, &xyz, &err);
  ck_assert_msg(st == code, "%s: status %d, expected %d; message '%s'", where, (int)st, (int)code,
                err.message);
  ck_assert_msg(err.code == code, "%s: err.code %d", where, (int)err.code);
  ck_assert_msg(xyz == NULL && n == 0, "%s: outputs not reset on failure", where);
  if (line > 0) snprintf(prefix, sizeof prefix, "%s:%ld: ", path, line);
  else snprintf(prefix, sizeof prefix, "%s: ", path);
  ck_assert_msg(strncmp(err.message, prefix, strlen(prefix)) == 0,
                "%s: message '%s' does not start with '%s'", where, err.message, prefix);
  ck_assert_msg(strstr(err.message, needle) != NULL, "%s: message '%s' lacks '%s'", where,
                err.message, needle);
  ck_assert_msg(strchr(err.message, '\n') == NULL, "%s: message spans lines", where);
}

#define EXPECT_ERROR(text, code, line, needle)                                                     \
  expect_error_at(#text, text, sizeof(text) - 1, code, line, needle)

static void expect_points(const double *xyz, frond_index n, const double *want, frond_index nwant)
{
  ck_assert_int_eq(n, nwant);
  for (frond_index i = 0; i < 3 * n; i++)
    ck_assert_msg(xyz[i] == want[i], "coordinate %lld: %.17g, expected %.17g", (long long)i,
                  xyz[i], want[i]);
}

/* ---- text -------------------------------------------------------------------------------- */

START_TEST(test_text_columns_commas_comments)
{
  frond_index n = 0;
  double *xyz = SCAN_OK("\xef\xbb\xbf# scan export\n"
                        "1 2 3 0.1 0.2 0.9 255 128 0\n"
                        "\n"
                        "  4,5,6  # trailing comment\r\n"
                        "7\t8\t9\t10\n"
                        "-1.5e2, +2.25 ,3E-1,extra,words\n"
                        "1 2 3\n" /* duplicates are part of scans */
                        "0.1 0.2 0.3",
                        &n);
  const double want[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, -150, 2.25, 0.3, 1, 2, 3, 0.1, 0.2, 0.3};
  expect_points(xyz, n, want, 6);
  frond_free(xyz);
}
END_TEST

START_TEST(test_text_large)
{
  /* Many blocks of input, values that need all 17 digits. */
  frond_index m = 120000, n = 0;
  unsigned long long seed = 5;
  bytes b = {0};
  double *want = malloc(sizeof(double) * 3 * (size_t)m);
  ck_assert_ptr_nonnull(want);
  char line[128];
  for (frond_index i = 0; i < m; i++) {
    for (int c = 0; c < 3; c++) want[3 * i + c] = test_uniform(&seed) * 1000 - 500;
    snprintf(line, sizeof line, "%.17g %.17g %.17g %lld\n", want[3 * i], want[3 * i + 1],
             want[3 * i + 2], (long long)i);
    put_text(&b, line);
  }
  double *xyz = scan_ok_at("large text", b.b, b.n, &n);
  expect_points(xyz, n, want, m);
  frond_free(xyz);
  free(want);
  free(b.b);
}
END_TEST

START_TEST(test_text_errors)
{
  EXPECT_ERROR("1 2 3\n4 5 abc\n", FROND_ERR_PARSE, 2, "not a number: 'abc'");
  EXPECT_ERROR("1 2 3\n0x10 5 6\n", FROND_ERR_PARSE, 2, "not a number");
  EXPECT_ERROR("# c\n1 2 3\n1 nan 3\n", FROND_ERR_PARSE, 3, "non-finite coordinate 'nan'");
  EXPECT_ERROR("1 2 inf 4\n", FROND_ERR_PARSE, 1, "non-finite");
  EXPECT_ERROR("1 2 3\n\n4 5\n", FROND_ERR_PARSE, 3, "at least 3 columns (x y z), found 2");
  EXPECT_ERROR("1,2 # 3\n", FROND_ERR_PARSE, 1, "found 2");
  EXPECT_ERROR("1 2 3\n4 5 6\x01\n", FROND_ERR_PARSE, 2, "binary data (byte 0x01)");
  EXPECT_ERROR("1 2 3\n4 \0 5 6\n", FROND_ERR_PARSE, 2, "binary data (byte 0x00)");
  EXPECT_ERROR("# nothing\n\n   \n", FROND_ERR_PARSE, 0, "no points");
  EXPECT_ERROR("", FROND_ERR_PARSE, 0, "no points");
  EXPECT_ERROR("pl", FROND_ERR_PARSE, 1, "not a number: 'pl'");
  EXPECT_ERROR("plyx 1 2\n", FROND_ERR_PARSE, 1, "not a number: 'plyx'");

  /* Lines up to 65536 bytes are accepted (extra columns can be many). */
  size_t len = 70000;
  char *big = malloc(len + 16);
  ck_assert_ptr_nonnull(big);
  memset(big, ' ', len);
  memcpy(big, "1 2 3\n4 5 6", 11);
  big[len] = '\n';
  expect_error_at("long line", big, len + 1, FROND_ERR_PARSE, 2, "line longer than 65536 bytes");
  frond_index n = 0;
  double *xyz = scan_ok_at("long but accepted", big, 60000, &n);
  ck_assert_int_eq(n, 2);
  frond_free(xyz);
  free(big);
}
END_TEST

START_TEST(test_unreadable)
{
  frond_index n = 5;
  double *xyz = STALE_XYZ;
  frond_error err;
  ck_assert_int_eq(frond_scan_read("/nonexistent/scan.ply", &n, &xyz, &err), FROND_ERR_IO);
  ck_assert_ptr_null(xyz);
  ck_assert_int_eq(n, 0);
  ck_assert_msg(strstr(err.message, "/nonexistent/scan.ply: cannot open"), "%s", err.message);
  xyz = STALE_XYZ;
  ck_assert_int_eq(frond_scan_read("/tmp", &n, &xyz, &err), FROND_ERR_IO);
  ck_assert_ptr_null(xyz);
  ck_assert_msg(strncmp(err.message, "/tmp:", 5) == 0, "%s", err.message);
  ck_assert_int_eq(frond_scan_read(NULL, &n, &xyz, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_scan_read("x", NULL, &xyz, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_scan_read("x", &n, NULL, NULL), FROND_ERR_INVALID);
}
END_TEST

/* ---- PLY ascii --------------------------------------------------------------------------- */

START_TEST(test_ply_ascii_normals_colour_faces)
{
  frond_index n = 0;
  /* A face element before the vertex element and another after: lists of
   * different lengths must be skipped exactly. */
  double *xyz = SCAN_OK("ply\n"
                        "format ascii 1.0\n"
                        "comment made by hand\n"
                        "obj_info scanner 7\n"
                        "element face 2\n"
                        "property list uchar int vertex_indices\n"
                        "property uchar flags\n"
                        "element vertex 3\n"
                        "property float nx\n"
                        "property float x\n"
                        "property float y\n"
                        "property float z\n"
                        "property float ny\n"
                        "property float nz\n"
                        "property uchar red\n"
                        "property uint8 green\n"
                        "property uchar blue\n"
                        "element edge 1\n"
                        "property int vertex1\n"
                        "property int vertex2\n"
                        "end_header\n"
                        "3 0 1 2 7\n"
                        "4 0 1 2 0 9\n"
                        "0 1.5 2.5 3.5 0 1 255 0 0\n"
                        "\n"
                        "0 -1 -2 -3e2 0 1 0 255 0\r\n"
                        "1 0.1 0.2 0.3 0 0 0 0 255\n"
                        "0 1\n",
                        &n);
  const double want[] = {1.5, 2.5, 3.5, -1, -2, -300, 0.1, 0.2, 0.3};
  expect_points(xyz, n, want, 3);
  frond_free(xyz);

  /* CRLF header, integer coordinates, a list property inside the vertex element. */
  xyz = SCAN_OK("ply\r\nformat ascii 1\r\nelement vertex 2\r\nproperty int x\r\n"
                "property list uchar float extra\r\nproperty short y\r\nproperty char z\r\n"
                "end_header\r\n1 2 0.5 0.5 2 3\r\n-4 0 5 -6\r\n",
                &n);
  const double want2[] = {1, 2, 3, -4, 5, -6};
  expect_points(xyz, n, want2, 2);
  frond_free(xyz);
}
END_TEST

START_TEST(test_ply_ascii_large)
{
  frond_index m = 30000, n = 0;
  bytes b = {0};
  char line[512];
  snprintf(line, sizeof line,
           "ply\nformat ascii 1.0\nelement vertex %lld\nproperty double x\nproperty double y\n"
           "property double z\nproperty uchar red\nelement face 1\n"
           "property list uchar int vertex_indices\nend_header\n",
           (long long)m);
  put_text(&b, line);
  for (frond_index i = 0; i < m; i++) {
    snprintf(line, sizeof line, "%.17g %lld %.17g 7\n", 0.1 * (double)i, (long long)-i,
             1.0 / (double)(i + 1));
    put_text(&b, line);
  }
  put_text(&b, "3 0 1 2\n");
  double *xyz = scan_ok_at("large ascii ply", b.b, b.n, &n);
  ck_assert_int_eq(n, m);
  for (frond_index i = 0; i < m; i++) {
    ck_assert(xyz[3 * i] == 0.1 * (double)i);
    ck_assert(xyz[3 * i + 1] == (double)-i);
    ck_assert(xyz[3 * i + 2] == 1.0 / (double)(i + 1));
  }
  frond_free(xyz);
  free(b.b);
}
END_TEST

/* ---- PLY binary -------------------------------------------------------------------------- */

/* A binary PLY, byte order big or little, with mixed property types: a face
 * element with lists before the vertex element, float x y z, uchar colour, a
 * double and a short among them, and a face element after.  Returns the
 * header's length; the first face takes 23 bytes, the second 19, a vertex 25. */
static size_t make_binary(bytes *b, int big, int nvert)
{
  char line[64];
  memset(b, 0, sizeof *b);
  put_text(b, "ply\n");
  put_text(b, big ? "format binary_big_endian 1.0\n" : "format binary_little_endian 1.0\n");
  put_text(b, "comment mixed types\nelement face 2\nproperty list uchar int vertex_indices\n"
              "property list ushort double weights\n");
  snprintf(line, sizeof line, "element vertex %d\n", nvert);
  put_text(b, line);
  put_text(b, "property uchar red\nproperty float x\nproperty float32 y\nproperty double quality\n"
              "property float z\nproperty int16 label\nproperty uint8 green\nproperty uchar blue\n"
              "element face 1\nproperty list uint8 uint32 vertex_indices\nend_header\n");
  size_t header = b->n;
  b->big = big;
  put_bits(b, 3, 1); /* face 0: 3 indices, 1 weight */
  for (int k = 0; k < 3; k++) put_bits(b, (uint64_t)k, 4);
  put_bits(b, 1, 2);
  put_f64(b, 0.5);
  put_bits(b, 4, 1); /* face 1: 4 indices, no weights */
  for (int k = 0; k < 4; k++) put_bits(b, (uint64_t)k, 4);
  put_bits(b, 0, 2);
  for (int i = 0; i < nvert; i++) {
    put_bits(b, 200, 1);
    put_f32(b, 0.25f * (float)i);
    put_f32(b, -1.5f - (float)i);
    put_f64(b, 1e300);
    put_f32(b, 1.0f / 3.0f);
    put_bits(b, (uint64_t)(uint16_t)(int16_t)-7, 2);
    put_bits(b, 17, 1);
    put_bits(b, 255, 1);
  }
  put_bits(b, 3, 1);
  for (int k = 0; k < 3; k++) put_bits(b, (uint64_t)k, 4);
  return header;
}

static void check_binary_points(const double *xyz, frond_index n, int nvert)
{
  ck_assert_int_eq(n, nvert);
  for (int i = 0; i < nvert; i++) {
    ck_assert(xyz[3 * i] == (double)(0.25f * (float)i));
    ck_assert(xyz[3 * i + 1] == (double)(-1.5f - (float)i));
    ck_assert(xyz[3 * i + 2] == (double)(1.0f / 3.0f));
  }
}

START_TEST(test_ply_binary_le_be)
{
  for (int big = 0; big <= 1; big++) {
    for (int nvert = 1; nvert <= 50000; nvert += 49999) { /* 1, then a body of many blocks */
      bytes b;
      frond_index n = 0;
      make_binary(&b, big, nvert);
      double *xyz = scan_ok_at(big ? "big endian" : "little endian", b.b, b.n, &n);
      check_binary_points(xyz, n, nvert);
      frond_free(xyz);
      free(b.b);
    }
  }
}
END_TEST

START_TEST(test_ply_binary_every_type)
{
  /* Each numeric type, in both spellings, as a coordinate. */
  static const struct {
    const char *a, *b;
    int size;
    uint64_t bits;
    double value;
  } types[] = {
    {"char", "int8", 1, 0x9c, -100},          {"uchar", "uint8", 1, 0xfa, 250},
    {"short", "int16", 2, 0x8000, -32768},    {"ushort", "uint16", 2, 0xffff, 65535},
    {"int", "int32", 4, 0xfffffffe, -2},      {"uint", "uint32", 4, 0xffffffff, 4294967295.0},
    {"float", "float32", 4, 0x3e800000, 0.25}, {"double", "float64", 8, 0x3fb999999999999aULL, 0.1},
  };
  for (int big = 0; big <= 1; big++)
    for (size_t t = 0; t < sizeof types / sizeof *types; t++)
      for (int spelling = 0; spelling <= 1; spelling++) {
        bytes b = {0};
        char head[256];
        const char *name = spelling ? types[t].b : types[t].a;
        snprintf(head, sizeof head,
                 "ply\nformat %s 1.0\nelement vertex 1\nproperty %s x\nproperty %s y\n"
                 "property double z\nend_header\n",
                 big ? "binary_big_endian" : "binary_little_endian", name, name);
        put_text(&b, head);
        b.big = big;
        put_bits(&b, types[t].bits, types[t].size);
        put_bits(&b, types[t].bits, types[t].size);
        put_f64(&b, -0.5);
        frond_index n = 0;
        double *xyz = scan_ok_at(name, b.b, b.n, &n);
        ck_assert_int_eq(n, 1);
        ck_assert_msg(xyz[0] == types[t].value && xyz[1] == types[t].value && xyz[2] == -0.5,
                      "%s (%s): %.17g", name, big ? "BE" : "LE", xyz[0]);
        frond_free(xyz);
        free(b.b);
      }
}
END_TEST

/* ---- PLY errors -------------------------------------------------------------------------- */

START_TEST(test_ply_header_errors)
{
  EXPECT_ERROR("ply\nformat ascii 2.0\nelement vertex 1\nproperty float x\nend_header\n",
               FROND_ERR_PARSE, 2, "unsupported PLY format version '2.0'");
  EXPECT_ERROR("ply\nformat binary_middle_endian 1.0\nend_header\n", FROND_ERR_PARSE, 2,
               "unsupported PLY format 'binary_middle_endian'");
  EXPECT_ERROR("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float z\n"
               "end_header\n1 2\n3 4\n",
               FROND_ERR_PARSE, 3, "no property y");
  EXPECT_ERROR("ply\nformat ascii 1.0\nelement face 0\nproperty float x\nproperty float y\n"
               "property float z\nend_header\n",
               FROND_ERR_PARSE, 7, "no vertex element");
  EXPECT_ERROR("ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
               "property float z\nend_header\n",
               FROND_ERR_PARSE, 3, "no points");
  EXPECT_ERROR("ply\nformat ascii 1.0\nelement vertex 99999999999999999999\n", FROND_ERR_PARSE, 3,
               "element count overflows");
  EXPECT_ERROR("ply\nformat binary_little_endian 1.0\nelement vertex 9000000000000000000\n"
               "property float x\nproperty float y\nproperty float z\nend_header\n",
               FROND_ERR_PARSE, 3, "vertex count overflows");
  EXPECT_ERROR("ply\nformat ascii 1.0\nelement vertex -3\n", FROND_ERR_PARSE, 3,
               "bad element count '-3'");
  EXPECT_ERROR("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", FROND_ERR_PARSE, 4,
               "header ends without end_header");
  EXPECT_ERROR("ply", FROND_ERR_PARSE, 1, "without end_header");
  EXPECT_ERROR("ply\nformat ascii 1.0\nproperty float x\n", FROND_ERR_PARSE, 3,
               "property before any element");
  EXPECT_ERROR("ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\n", FROND_ERR_PARSE,
               4, "unknown type 'float128'");
  EXPECT_ERROR("ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar float x\n",
               FROND_ERR_PARSE, 4, "vertex coordinate is a list");
  EXPECT_ERROR("ply\nformat ascii 1.0\nelement face 1\nproperty list float int idx\n",
               FROND_ERR_PARSE, 4, "list count must be an integer type");
  EXPECT_ERROR("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty double x\n",
               FROND_ERR_PARSE, 5, "declared twice");
  EXPECT_ERROR("ply\nformat ascii 1.0\nmaterial red\n", FROND_ERR_PARSE, 3,
               "unknown header keyword 'material'");
  EXPECT_ERROR("ply\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
               "end_header\n1 2 3\n",
               FROND_ERR_PARSE, 6, "no format line");
  EXPECT_ERROR("ply\nformat ascii 1.0\ncomment \x01\x02\n", FROND_ERR_PARSE, 3, "binary data");
}
END_TEST

#define XYZ_FLOAT "property float x\nproperty float y\nproperty float z\n"

START_TEST(test_ply_body_errors)
{
  /* ASCII: line and vertex number (0-based). */
  EXPECT_ERROR("ply\nformat ascii 1.0\nelement vertex 3\n" XYZ_FLOAT "end_header\n1 2 3\n4 5 6\n",
               FROND_ERR_PARSE, 9, "vertex 2: unexpected end of file");
  EXPECT_ERROR("ply\nformat ascii 1.0\nelement vertex 2\n" XYZ_FLOAT "end_header\n1 2 3\n4 nan 6\n",
               FROND_ERR_PARSE, 9, "vertex 1: non-finite y");
  EXPECT_ERROR("ply\nformat ascii 1.0\nelement vertex 2\n" XYZ_FLOAT "end_header\n1 2 3\n4 5\n",
               FROND_ERR_PARSE, 9, "vertex 1: the line ends before the last property");
  EXPECT_ERROR("ply\nformat ascii 1.0\nelement vertex 1\n" XYZ_FLOAT "end_header\n1 2 3 4\n",
               FROND_ERR_PARSE, 8, "vertex 0: more values than the header declares");
  EXPECT_ERROR("ply\nformat ascii 1.0\nelement vertex 1\n" XYZ_FLOAT "end_header\n1 two 3\n",
               FROND_ERR_PARSE, 8, "vertex 0: not a number: 'two'");
  EXPECT_ERROR("ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
               "element vertex 1\n" XYZ_FLOAT "end_header\n-1 0 1 2\n1 2 3\n",
               FROND_ERR_PARSE, 10, "face 0: bad list count");
  EXPECT_ERROR("ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
               "element vertex 1\n" XYZ_FLOAT "end_header\n4 0 1 2\n1 2 3\n",
               FROND_ERR_PARSE, 10, "face 0: the line ends before the last property");

  /* Binary: vertex number; the header declares more than the body holds.
   * What follows the vertex element is not read, so a cut there is harmless. */
  bytes b;
  size_t header = make_binary(&b, 0, 10), full = b.n;
  frond_index n = 0;
  double *xyz = scan_ok_at("cut in the face after the vertices", b.b, full - 2, &n);
  check_binary_points(xyz, n, 10);
  frond_free(xyz);
  expect_error_at("cut in the last vertex", b.b, full - 13 - 5, FROND_ERR_PARSE, 0,
                  "vertex 9: unexpected end of file (truncated binary body; the header declares 10)");
  expect_error_at("cut before the vertices", b.b, header + 42, FROND_ERR_PARSE, 0,
                  "vertex 0: unexpected end of file");
  free(b.b);
  header = make_binary(&b, 1, 10);
  expect_error_at("cut in the first face", b.b, header + 20, FROND_ERR_PARSE, 0,
                  "face 0: unexpected end of file");
  expect_error_at("cut in the second face", b.b, header + 30, FROND_ERR_PARSE, 0,
                  "face 1: unexpected end of file");
  free(b.b);

  /* A non-finite binary coordinate, and a negative list count. */
  memset(&b, 0, sizeof b);
  put_text(&b, "ply\nformat binary_little_endian 1.0\nelement vertex 2\n" XYZ_FLOAT "end_header\n");
  for (int k = 0; k < 5; k++) put_f32(&b, 1.0f);
  put_f32(&b, INFINITY);
  expect_error_at("binary inf", b.b, b.n, FROND_ERR_PARSE, 0, "vertex 1: non-finite z = inf");
  free(b.b);
  memset(&b, 0, sizeof b);
  put_text(&b, "ply\nformat binary_little_endian 1.0\nelement face 1\n"
               "property list char int vertex_indices\nelement vertex 1\n" XYZ_FLOAT
               "end_header\n");
  put_bits(&b, 0xff, 1);
  for (int k = 0; k < 3; k++) put_f32(&b, 1.0f);
  expect_error_at("negative count", b.b, b.n, FROND_ERR_PARSE, 0, "face 0: negative list count");
  free(b.b);
}
END_TEST

/* ---- writers ----------------------------------------------------------------------------- */

/* A grid surface of m x m vertices with two fields, one of them with NaNs. */
typedef struct grid {
  frond_index nv, nt;
  double *xyz, *height, *curv;
  frond_index *tri;
  const char *names[2];
  const double *fields[2];
  frond_surface_data s;
} grid;

static void grid_make(grid *g, frond_index m)
{
  unsigned long long seed = 11;
  g->nv = m * m;
  g->nt = 2 * (m - 1) * (m - 1);
  g->xyz = malloc(sizeof(double) * 3 * (size_t)g->nv);
  g->height = malloc(sizeof(double) * (size_t)g->nv);
  g->curv = malloc(sizeof(double) * (size_t)g->nv);
  g->tri = malloc(sizeof(frond_index) * 3 * (size_t)g->nt);
  ck_assert(g->xyz && g->height && g->curv && g->tri);
  for (frond_index i = 0; i < g->nv; i++) {
    g->xyz[3 * i] = (double)(i % m) / (double)(m - 1);
    g->xyz[3 * i + 1] = (double)(i / m) / (double)(m - 1) - 0.5;
    g->xyz[3 * i + 2] = test_uniform(&seed) * 1e-3 - 2e-4;
    g->height[i] = test_function(1, g->xyz[3 * i], g->xyz[3 * i + 1]);
    g->curv[i] = i % 7 == 3 ? NAN : test_uniform(&seed) * 200 - 100;
  }
  frond_index t = 0;
  for (frond_index r = 0; r + 1 < m; r++)
    for (frond_index c = 0; c + 1 < m; c++) {
      frond_index v = r * m + c;
      frond_index quad[6] = {v, v + 1, v + m + 1, v, v + m + 1, v + m};
      memcpy(g->tri + 3 * t, quad, sizeof quad);
      t += 2;
    }
  g->names[0] = "height";
  g->names[1] = "curvature_2";
  g->fields[0] = g->height;
  g->fields[1] = g->curv;
  g->s = (frond_surface_data){g->nv, g->xyz, g->nt, g->tri, 2, g->names, g->fields};
}

static void grid_free(grid *g)
{
  free(g->xyz);
  free(g->height);
  free(g->curv);
  free(g->tri);
}

static int same_bits(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

START_TEST(test_write_ply_roundtrip)
{
  grid g;
  grid_make(&g, 300); /* 90000 vertices: several MB through the buffers */
  char path[256];
  ck_assert_ptr_nonnull(test_write_temp(path, sizeof path, "", 0));
  frond_error err;
  ck_assert_int_eq(frond_surface_write_ply(path, &g.s, &err), FROND_OK);
  ck_assert_int_eq(err.code, FROND_OK);

  frond_index n = 0;
  double *xyz = NULL;
  ck_assert_int_eq(frond_scan_read(path, &n, &xyz, &err), FROND_OK);
  ck_assert_int_eq(n, g.nv);
  ck_assert_msg(memcmp(xyz, g.xyz, sizeof(double) * 3 * (size_t)n) == 0, "coordinates differ");
  frond_free(xyz);

  /* The header, then the body byte for byte: fields and faces too. */
  size_t len;
  char *file = read_whole(path, &len);
  const char *end = strstr(file, "end_header\n");
  ck_assert_ptr_nonnull(end);
  ck_assert_msg(strncmp(file, "ply\nformat binary_little_endian 1.0\n", 36) == 0, "%.60s", file);
  ck_assert_ptr_nonnull(strstr(file, "element vertex 90000\nproperty double x\nproperty double y\n"
                                     "property double z\nproperty double height\n"
                                     "property double curvature_2\nelement face 178802\n"
                                     "property list uchar int vertex_indices\nend_header\n"));
  const unsigned char *body = (const unsigned char *)end + strlen("end_header\n");
  size_t want = (size_t)g.nv * 5 * 8 + (size_t)g.nt * 13;
  ck_assert_uint_eq(len - (size_t)(body - (const unsigned char *)file), want);
  for (frond_index i = 0; i < g.nv; i += 997) {
    double v[5];
    for (int k = 0; k < 5; k++) {
      uint64_t bits = 0;
      for (int j = 7; j >= 0; j--) bits = bits << 8 | body[(size_t)(5 * i + k) * 8 + (size_t)j];
      memcpy(&v[k], &bits, 8);
    }
    ck_assert(same_bits(v[0], g.xyz[3 * i]) && same_bits(v[2], g.xyz[3 * i + 2]));
    ck_assert(same_bits(v[3], g.height[i]) && same_bits(v[4], g.curv[i]));
  }
  const unsigned char *faces = body + (size_t)g.nv * 40;
  for (frond_index t = 0; t < g.nt; t += 1009) {
    const unsigned char *f = faces + 13 * (size_t)t;
    ck_assert_int_eq(f[0], 3);
    for (int c = 0; c < 3; c++) {
      uint32_t u = (uint32_t)f[1 + 4 * c] | (uint32_t)f[2 + 4 * c] << 8 |
                   (uint32_t)f[3 + 4 * c] << 16 | (uint32_t)f[4 + 4 * c] << 24;
      ck_assert_int_eq((frond_index)u, g.tri[3 * t + c]);
    }
  }
  free(file);
  remove(path);
  grid_free(&g);
}
END_TEST

/* The text of the first <DataArray ... Name="name" ...> (or the one after "after") up to its
 * closing tag, parsed as numbers into out; returns the count. */
static size_t vtu_array(const char *file, const char *tag, double *out, size_t max)
{
  const char *p = strstr(file, tag);
  ck_assert_msg(p != NULL, "no %s", tag);
  p = strchr(p, '>') + 1;
  const char *end = strstr(p, "</DataArray>");
  ck_assert_ptr_nonnull(end);
  size_t k = 0;
  while (p < end) {
    char *q;
    double v = strtod(p, &q);
    if (q == p) break;
    ck_assert_uint_lt(k, max);
    out[k++] = v;
    p = q;
  }
  while (p < end && (*p == ' ' || *p == '\n')) p++;
  ck_assert_msg(p == end, "junk in %s: '%.20s'", tag, p);
  return k;
}

START_TEST(test_write_vtu_parses_back)
{
  grid g;
  grid_make(&g, 120);
  char path[256];
  ck_assert_ptr_nonnull(test_write_temp(path, sizeof path, "", 0));
  frond_error err;
  ck_assert_int_eq(frond_surface_write_vtu(path, &g.s, &err), FROND_OK);
  char *file = read_whole(path, NULL);
  ck_assert_ptr_nonnull(strstr(file, "<VTKFile type=\"UnstructuredGrid\""));
  ck_assert_ptr_nonnull(strstr(file, "<Piece NumberOfPoints=\"14400\" NumberOfCells=\"28322\">"));
  ck_assert_ptr_nonnull(strstr(file, "</VTKFile>\n"));

  size_t max = (size_t)(3 * g.nt);
  double *v = malloc(sizeof(double) * max);
  ck_assert_ptr_nonnull(v);
  ck_assert_uint_eq(vtu_array(file, "NumberOfComponents=\"3\"", v, max), 3 * (size_t)g.nv);
  for (frond_index i = 0; i < 3 * g.nv; i++) ck_assert(same_bits(v[i], g.xyz[i]));
  ck_assert_uint_eq(vtu_array(file, "Name=\"height\"", v, max), (size_t)g.nv);
  for (frond_index i = 0; i < g.nv; i++) ck_assert(same_bits(v[i], g.height[i]));
  ck_assert_uint_eq(vtu_array(file, "Name=\"curvature_2\"", v, max), (size_t)g.nv);
  for (frond_index i = 0; i < g.nv; i++)
    ck_assert(isnan(g.curv[i]) ? isnan(v[i]) : same_bits(v[i], g.curv[i]));
  ck_assert_uint_eq(vtu_array(file, "Name=\"connectivity\"", v, max), 3 * (size_t)g.nt);
  for (frond_index i = 0; i < 3 * g.nt; i++) ck_assert(v[i] == (double)g.tri[i]);
  ck_assert_uint_eq(vtu_array(file, "Name=\"offsets\"", v, max), (size_t)g.nt);
  for (frond_index t = 0; t < g.nt; t++) ck_assert(v[t] == 3.0 * (double)(t + 1));
  ck_assert_uint_eq(vtu_array(file, "Name=\"types\"", v, max), (size_t)g.nt);
  for (frond_index t = 0; t < g.nt; t++) ck_assert(v[t] == 5);
  ck_assert_ptr_nonnull(strstr(file, "type=\"Float64\" Name=\"height\" format=\"ascii\""));
  ck_assert_ptr_nonnull(strstr(file, "nan"));
  free(v);
  free(file);
  remove(path);
  grid_free(&g);
}
END_TEST

START_TEST(test_write_vtu_numbers)
{
  /* Every value reads back bit for bit, in few digits where few suffice: random bit patterns,
   * random decimals, every binary exponent from 2^-200 to 2^200, and the awkward cases. */
  enum { NV = 7000 };
  static const double special[] = {0.1, -0.0, 0.0, 1e16, 1e17, 123456.789, 2.5e-6, 1e-7,
                                   5e-324, 2.2250738585072014e-308, 1.7976931348623157e308,
                                   9007199254740993.0, 0.3, 1.0 / 3.0, -1e-100, 1e100, 1e-101,
                                   INFINITY, -INFINITY, NAN};
  size_t ns = sizeof special / sizeof *special;
  double *xyz = malloc(sizeof(double) * 3 * NV), *field = malloc(sizeof(double) * NV);
  double *back = malloc(sizeof(double) * 3 * NV);
  ck_assert(xyz && field && back);
  unsigned long long seed = 3;
  for (size_t i = 0; i < 3 * NV; i++) {
    uint64_t bits = (uint64_t)(test_uniform(&seed) * 18446744073709551616.0);
    double v;
    memcpy(&v, &bits, 8);
    if (i % 3 == 1) v = test_uniform(&seed) * 1000;
    if (i % 3 == 2) v = ldexp(test_uniform(&seed), (int)(i % 401) - 200);
    if (i < ns) v = special[i];
    if (i < NV) field[i] = v; /* NaN and Inf allowed in fields */
    xyz[i] = isfinite(v) ? v : 0.5;
  }
  const char *names[] = {"v"};
  const double *fields[] = {field};
  frond_surface_data s = {NV, xyz, 0, NULL, 1, names, fields};
  char path[256];
  ck_assert_ptr_nonnull(test_write_temp(path, sizeof path, "", 0));
  frond_error err;
  ck_assert_int_eq(frond_surface_write_vtu(path, &s, &err), FROND_OK);
  char *file = read_whole(path, NULL);
  ck_assert_uint_eq(vtu_array(file, "NumberOfComponents=\"3\"", back, 3 * NV), 3 * NV);
  for (size_t i = 0; i < 3 * NV; i++)
    ck_assert_msg(same_bits(back[i], xyz[i]), "%.17g read back as %.17g", xyz[i], back[i]);
  ck_assert_uint_eq(vtu_array(file, "Name=\"v\"", back, 3 * NV), NV);
  for (size_t i = 0; i < NV; i++)
    ck_assert_msg(isnan(field[i]) ? isnan(back[i]) : same_bits(back[i], field[i]),
                  "field %zu: %.17g read back as %.17g", i, field[i], back[i]);
  /* Short forms: "0.1", not "0.10000000000000001", where long double is wider than double
   * (valgrind narrows it: then the writer falls back to longer forms, still exact). */
  volatile long double one = 1.0L, eps = LDBL_EPSILON;
  if (one + eps != one && LDBL_MANT_DIG >= 64) {
    ck_assert_ptr_nonnull(strstr(file, "\n0.1 -0 0\n10000000000000000 1e17 123456.789\n"));
    ck_assert_ptr_nonnull(
        strstr(file, "\n0.1 -0 0 10000000000000000 1e17 123456.789\n2.5e-6 1e-7 "));
    ck_assert_ptr_nonnull(strstr(file, "\n0.3 0.3333333333333333 -1e-100 1e100 1e-101 inf\n"));
  }
  ck_assert_ptr_nonnull(strstr(file, " inf\n-inf nan ")); /* as VTK reads them */
  free(file);
  frond_free(xyz);
  free(field);
  free(back);
  remove(path);
}
END_TEST

static void expect_write_invalid(const frond_surface_data *s, const char *needle)
{
  frond_error err;
  const char *path = "/tmp/frond-test-never-written.out";
  remove(path);
  for (int vtu = 0; vtu <= 1; vtu++) {
    frond_status st = vtu ? frond_surface_write_vtu(path, s, &err)
                          : frond_surface_write_ply(path, s, &err);
    ck_assert_msg(st == FROND_ERR_INVALID, "%s: status %d: %s", needle, (int)st, err.message);
    ck_assert_msg(strncmp(err.message, path, strlen(path)) == 0 && strstr(err.message, needle),
                  "message '%s' lacks the file or '%s'", err.message, needle);
    ck_assert_msg(fopen(path, "rb") == NULL, "%s: file created anyway", needle);
  }
}

START_TEST(test_write_validation)
{
  double xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  double f[] = {1, 2, 3};
  frond_index tri[] = {0, 1, 2};
  const char *names[] = {"a", "b"};
  const double *fields[] = {f, f};
  frond_surface_data good = {3, xyz, 1, tri, 2, names, fields}, s;
  frond_error err;
  ck_assert_int_eq(frond_surface_write_ply(NULL, &good, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_surface_write_vtu("/tmp/x.vtu", NULL, &err), FROND_ERR_INVALID);
  ck_assert_ptr_nonnull(strstr(err.message, "/tmp/x.vtu"));

  s = good, s.nvertices = -1;
  expect_write_invalid(&s, "negative size");
  s = good, s.xyz = NULL;
  expect_write_invalid(&s, "xyz is NULL");
  s = good, s.triangles = NULL;
  expect_write_invalid(&s, "triangles is NULL");
  s = good, s.fields = NULL;
  expect_write_invalid(&s, "fields is NULL");
  tri[2] = 3;
  expect_write_invalid(&good, "triangle 0: vertex index 3 outside [0, 3)");
  tri[2] = -1;
  expect_write_invalid(&good, "vertex index -1");
  tri[2] = 2;
  xyz[4] = NAN;
  expect_write_invalid(&good, "vertex 1: non-finite");
  xyz[4] = 0;
  const char *bad[] = {"1abc", "a-b", "", "with space", "b"};
  for (size_t k = 0; k < sizeof bad / sizeof *bad; k++) {
    names[k == 4 ? 0 : 1] = bad[k];
    expect_write_invalid(&good, k == 4 ? "fields 0 and 1 are both named 'b'" : "field 1: bad name");
    names[0] = "a";
    names[1] = "b";
  }
  names[1] = NULL;
  expect_write_invalid(&good, "bad name '(null)'");
  names[1] = "b";
  fields[1] = NULL;
  expect_write_invalid(&good, "field 1 ('b') is NULL");
  fields[1] = f;

  /* x, y, z are taken in PLY only. */
  names[1] = "z";
  ck_assert_int_eq(frond_surface_write_ply("/tmp/frond-test-z.ply", &good, &err),
                   FROND_ERR_INVALID);
  ck_assert_ptr_nonnull(strstr(err.message, "clashes with a vertex coordinate"));
  ck_assert_int_eq(frond_surface_write_vtu("/tmp/frond-test-z.vtu", &good, &err), FROND_OK);
  remove("/tmp/frond-test-z.vtu");
}
END_TEST

START_TEST(test_write_io_errors)
{
  grid g;
  grid_make(&g, 40);
  frond_error err;
  ck_assert_int_eq(frond_surface_write_ply("/nonexistent/dir/s.ply", &g.s, &err), FROND_ERR_IO);
  ck_assert_msg(strstr(err.message, "/nonexistent/dir/s.ply: cannot open for writing"), "%s",
                err.message);
  FILE *full = fopen("/dev/full", "wb");
  if (full) {
    /* A full disk: small files fail only when the buffer is flushed at close. */
    fclose(full);
    for (int vtu = 0; vtu <= 1; vtu++) {
      frond_status st = vtu ? frond_surface_write_vtu("/dev/full", &g.s, &err)
                            : frond_surface_write_ply("/dev/full", &g.s, &err);
      ck_assert_int_eq(st, FROND_ERR_IO);
      ck_assert_msg(strstr(err.message, "/dev/full: write error"), "%s", err.message);
    }
  }
  grid_free(&g);
}
END_TEST

START_TEST(test_write_empty_fields)
{
  /* No fields, no triangles: still a readable file. */
  double xyz[] = {1, 2, 3, 4, 5, 6};
  frond_surface_data s = {2, xyz, 0, NULL, 0, NULL, NULL};
  char path[256];
  ck_assert_ptr_nonnull(test_write_temp(path, sizeof path, "", 0));
  frond_error err;
  ck_assert_int_eq(frond_surface_write_ply(path, &s, &err), FROND_OK);
  frond_index n = 0;
  double *back = NULL;
  ck_assert_int_eq(frond_scan_read(path, &n, &back, &err), FROND_OK);
  expect_points(back, n, xyz, 2);
  free(back);
  ck_assert_int_eq(frond_surface_write_vtu(path, &s, &err), FROND_OK);
  char *file = read_whole(path, NULL);
  ck_assert_ptr_null(strstr(file, "<PointData"));
  ck_assert_ptr_nonnull(strstr(file, "NumberOfPoints=\"2\" NumberOfCells=\"0\""));
  free(file);
  remove(path);
}
END_TEST

static Suite *scan_suite(void)
{
  Suite *s = suite_create("scan");
  TCase *tc = tcase_create("text");
  tcase_set_timeout(tc, 60);
  tcase_add_test(tc, test_text_columns_commas_comments);
  tcase_add_test(tc, test_text_large);
  tcase_add_test(tc, test_text_errors);
  tcase_add_test(tc, test_unreadable);
  suite_add_tcase(s, tc);

  tc = tcase_create("ply");
  tcase_set_timeout(tc, 60);
  tcase_add_test(tc, test_ply_ascii_normals_colour_faces);
  tcase_add_test(tc, test_ply_ascii_large);
  tcase_add_test(tc, test_ply_binary_le_be);
  tcase_add_test(tc, test_ply_binary_every_type);
  tcase_add_test(tc, test_ply_header_errors);
  tcase_add_test(tc, test_ply_body_errors);
  suite_add_tcase(s, tc);

  tc = tcase_create("write");
  tcase_set_timeout(tc, 60);
  tcase_add_test(tc, test_write_ply_roundtrip);
  tcase_add_test(tc, test_write_vtu_parses_back);
  tcase_add_test(tc, test_write_vtu_numbers);
  tcase_add_test(tc, test_write_validation);
  tcase_add_test(tc, test_write_io_errors);
  tcase_add_test(tc, test_write_empty_fields);
  suite_add_tcase(s, tc);
  return s;
}

int main(void) { return test_run_suite(scan_suite()); }
