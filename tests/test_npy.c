/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The .npy reader and writer (lib/core/npy.c): bit-exact round trips, C and
 * Fortran order, files and pipes, and one message naming the file and the
 * reason for every malformed file. */
#define _POSIX_C_SOURCE 200809L
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/npy.h"
#include "testutil.h"

/* ---- building files ---------------------------------------------------------------------- */

/* A .npy file by hand: magic, version major.0, the dictionary padded to a
 * multiple of 64 (or hlen_lie bytes when >= 0), then nbytes of data. */
static size_t make_npy(unsigned char *buf, int major, const char *dict, long hlen_lie,
                       const void *data, size_t nbytes)
{
  size_t pre = major == 1 ? 10 : 12, len = strlen(dict) + 1;
  size_t total = (pre + len + 63) / 64 * 64, hlen = total - pre;
  memcpy(buf, "\x93NUMPY", 6);
  buf[6] = (unsigned char)major;
  buf[7] = 0;
  unsigned long h = hlen_lie >= 0 ? (unsigned long)hlen_lie : (unsigned long)hlen;
  buf[8] = (unsigned char)(h & 0xff);
  buf[9] = (unsigned char)(h >> 8 & 0xff);
  if (major != 1) {
    buf[10] = (unsigned char)(h >> 16 & 0xff);
    buf[11] = (unsigned char)(h >> 24 & 0xff);
  }
  memcpy(buf + pre, dict, len - 1);
  memset(buf + pre + len - 1, ' ', hlen - len);
  buf[pre + hlen - 1] = '\n';
  if (nbytes) memcpy(buf + pre + hlen, data, nbytes);
  return pre + hlen + nbytes;
}

static char last_path[256];

static FILE *temp_file(const unsigned char *bytes, size_t n)
{
  ck_assert_ptr_nonnull(test_write_temp(last_path, sizeof last_path, (const char *)bytes, n));
  FILE *f = fopen(last_path, "rb");
  ck_assert_ptr_nonnull(f);
  return f;
}

/* A stream that is not a regular file (no size to check up front), as a pipe is. */
static FILE *memory_stream(unsigned char *bytes, size_t n)
{
  FILE *f = fmemopen(bytes, n, "rb");
  ck_assert_ptr_nonnull(f);
  return f;
}

static const char DICT_C3[] = "{'descr': '<f8', 'fortran_order': False, 'shape': (4, 3), }";
static const double ROWS4[12] = {0.1, 0.2, 1.5, 0.9, 0.3, -2.25, 0.4, 0.8, 1e-300, 0.7, 0.6, 5e300};

/* Open bytes (from a file, or a memory stream when pipe) and require the
 * failure code with a message "NAME: ...needle...", on one line. */
static void expect_open_error(const char *where, unsigned char *bytes, size_t n, int pipe,
                              frond_read_mode mode, frond_status code, const char *needle)
{
  FILE *f = pipe ? memory_stream(bytes, n) : temp_file(bytes, n);
  frond__npy_in *r = NULL;
  frond_error err;
  frond_status st = frond__npy_open(&r, f, "data.npy", mode, &err);
  if (st == FROND_OK) { /* a pipe finds some errors only while reading */
    double rows[64];
    frond_index got = 1;
    while (st == FROND_OK && got > 0) st = frond__npy_next(r, 4, rows, &got, &err);
    frond__npy_close(&r);
  }
  fclose(f);
  if (!pipe) remove(last_path);
  ck_assert_msg(st == code, "%s: status %d, expected %d: %s", where, (int)st, (int)code,
                err.message);
  ck_assert_msg(strncmp(err.message, "data.npy: ", 10) == 0, "%s: '%s' does not name the file",
                where, err.message);
  ck_assert_msg(strstr(err.message, needle) != NULL, "%s: '%s' lacks '%s'", where, err.message,
                needle);
  ck_assert_msg(strchr(err.message, '\n') == NULL, "%s: message spans lines", where);
  ck_assert_ptr_null(r);
}

static void expect_points_error(const char *where, unsigned char *bytes, size_t n,
                                frond_read_mode mode, unsigned flags, frond_status code,
                                const char *needle)
{
  FILE *f = temp_file(bytes, n);
  frond_points *p = NULL;
  frond_error err;
  frond_status st = frond__npy_read_points(&p, f, "data.npy", mode, flags, &err);
  fclose(f);
  remove(last_path);
  ck_assert_msg(st == code, "%s: status %d, expected %d: %s", where, (int)st, (int)code,
                err.message);
  ck_assert_msg(strncmp(err.message, "data.npy: ", 10) == 0, "%s: '%s'", where, err.message);
  ck_assert_msg(strstr(err.message, needle) != NULL, "%s: '%s' lacks '%s'", where, err.message,
                needle);
  ck_assert_ptr_null(p);
}

/* ---- the writer's header -------------------------------------------------------------------- */

START_TEST(test_header_bytes)
{
  char h[FROND__NPY_HEADER_BYTES];
  ck_assert_int_eq(frond__npy_header(h, 1000, 3), 0);
  ck_assert(memcmp(h, "\x93NUMPY\x01\x00", 8) == 0);
  ck_assert_int_eq((unsigned char)h[8] | (unsigned char)h[9] << 8, FROND__NPY_HEADER_BYTES - 10);
  ck_assert_int_eq(FROND__NPY_HEADER_BYTES % 64, 0);
  const char dict[] = "{'descr': '<f8', 'fortran_order': False, 'shape': (1000, 3), }";
  ck_assert(memcmp(h + 10, dict, sizeof dict - 1) == 0);
  for (size_t k = 10 + sizeof dict - 1; k < FROND__NPY_HEADER_BYTES - 1; k++)
    ck_assert_int_eq(h[k], ' ');
  ck_assert_int_eq(h[FROND__NPY_HEADER_BYTES - 1], '\n');
  /* the largest count still fits the same 128 bytes */
  ck_assert_int_eq(frond__npy_header(h, INT64_MAX, 6), 0);
  ck_assert_ptr_nonnull(strstr(h + 10, "(9223372036854775807, 6)"));
  ck_assert_int_eq(frond__npy_header(h, -1, 3), -1);
  ck_assert_int_eq(frond__npy_header(h, 5, 0), -1);
}
END_TEST

/* ---- round trips ---------------------------------------------------------------------------- */

/* Doubles that text handles with care: every bit must survive. */
static double tricky(unsigned long long *s, int k)
{
  static const double fixed[] = {0.0, -0.0, DBL_MIN, DBL_TRUE_MIN, -DBL_MAX, DBL_MAX, 0.1,
                                 1.0 / 3, 4.9406564584124654e-324, 2.2250738585072009e-308};
  if (k < (int)(sizeof fixed / sizeof fixed[0])) return fixed[k];
  for (;;) { /* any finite bit pattern */
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    uint64_t bits = *s ^ (*s >> 29);
    double v;
    memcpy(&v, &bits, sizeof v);
    if (isfinite(v)) return v;
  }
}

START_TEST(test_round_trip_bits)
{
  enum { N = 5000, C = 5 };
  double *v = malloc(sizeof *v * N * C), *back = malloc(sizeof *back * N * C);
  unsigned long long s = 7;
  for (int k = 0; k < N * C; k++) v[k] = tricky(&s, k);
  char path[256];
  ck_assert_ptr_nonnull(test_write_temp(path, sizeof path, "", 0));
  FILE *f = fopen(path, "w+b");
  frond_error err;
  /* the row count is not known up front: 0 now, the true one at the end */
  ck_assert_int_eq(frond__npy_write_header(f, path, 0, C, &err), FROND_OK);
  ck_assert_int_eq(frond__npy_write_rows(f, path, 1234, C, v, &err), FROND_OK);
  ck_assert_int_eq(frond__npy_write_rows(f, path, N - 1234, C, v + 1234 * C, &err), FROND_OK);
  ck_assert_int_eq(frond__npy_set_rows(f, path, N, C, &err), FROND_OK);
  ck_assert_int_eq(fclose(f), 0);

  f = fopen(path, "rb");
  frond__npy_in *r = NULL;
  ck_assert_int_eq(frond__npy_open(&r, f, path, FROND_READ_XYF_ANY, &err), FROND_OK);
  ck_assert_int_eq(frond__npy_rows(r), N);
  ck_assert_int_eq(frond__npy_columns(r), C);
  ck_assert_int_eq(frond__npy_fortran(r), 0);
  frond_index total = 0, got;
  do { /* odd batches */
    ck_assert_int_eq(frond__npy_next(r, 777, back + total * C, &got, &err), FROND_OK);
    total += got;
  } while (got > 0);
  ck_assert_int_eq(total, N);
  ck_assert(memcmp(v, back, sizeof *v * N * C) == 0);
  frond__npy_close(&r);
  ck_assert_ptr_null(r);
  fclose(f);
  remove(path);
  free(v);
  free(back);
}
END_TEST

/* The same numbers from C and Fortran order, as points and in batches, from
 * files and from pipes. */
START_TEST(test_points_c_and_fortran)
{
  unsigned char buf[1024];
  double fort[12];
  for (int i = 0; i < 4; i++)
    for (int c = 0; c < 3; c++) fort[c * 4 + i] = ROWS4[i * 3 + c];
  const char dict_f[] = "{'descr': '<f8', 'fortran_order': True, 'shape': (4, 3), }";
  for (int order = 0; order < 2; order++)
    for (int pipe = 0; pipe < 2; pipe++) {
      size_t n = order ? make_npy(buf, 1, dict_f, -1, fort, sizeof fort)
                       : make_npy(buf, 1, DICT_C3, -1, ROWS4, sizeof ROWS4);
      FILE *f = pipe ? memory_stream(buf, n) : temp_file(buf, n);
      frond_points *p = NULL;
      frond_error err;
      ck_assert_msg(frond__npy_read_points(&p, f, "d.npy", FROND_READ_XYF, 0, &err) == FROND_OK,
                    "%s", err.message);
      fclose(f);
      if (!pipe) remove(last_path);
      ck_assert_int_eq(frond_points_count(p), 4);
      ck_assert_int_eq(frond_points_nvalues(p), 1);
      const double *xy = frond_points_xy(p), *val = frond_points_values(p);
      for (int i = 0; i < 4; i++) {
        ck_assert(memcmp(&xy[2 * i], &ROWS4[3 * i], 16) == 0);
        ck_assert(memcmp(&val[i], &ROWS4[3 * i + 2], 8) == 0);
      }
      frond_points_destroy(&p);
    }
  /* batches of a Fortran-order file: rows as in C order */
  size_t n = make_npy(buf, 2, dict_f, -1, fort, sizeof fort);
  FILE *f = temp_file(buf, n);
  frond__npy_in *r = NULL;
  frond_error err;
  ck_assert_int_eq(frond__npy_open(&r, f, "d.npy", FROND_READ_XYF, &err), FROND_OK);
  ck_assert_int_eq(frond__npy_fortran(r), 1);
  double rows[12];
  frond_index got;
  ck_assert_int_eq(frond__npy_next(r, 3, rows, &got, &err), FROND_OK);
  ck_assert_int_eq(got, 3);
  ck_assert_int_eq(frond__npy_next(r, 3, rows + 9, &got, &err), FROND_OK);
  ck_assert_int_eq(got, 1);
  ck_assert(memcmp(rows, ROWS4, sizeof rows) == 0);
  ck_assert_int_eq(frond__npy_next(r, 3, rows, &got, &err), FROND_OK);
  ck_assert_int_eq(got, 0);
  frond__npy_close(&r);
  fclose(f);
  remove(last_path);
}
END_TEST

START_TEST(test_points_values_and_versions)
{
  unsigned char buf[1024];
  /* x y f1 f2 f3: value sets column by column in the point set; version 3.0 */
  const double rows[10] = {0, 0, 1, 2, 3, 1, 0.5, 4, 5, 6};
  size_t n = make_npy(buf, 3, "{\"shape\": (2, 5), \"fortran_order\": False, \"descr\": \"<f8\"}",
                      -1, rows, sizeof rows);
  FILE *f = temp_file(buf, n);
  frond_points *p = NULL;
  frond_error err;
  ck_assert_int_eq(frond__npy_read_points(&p, f, "d.npy", FROND_READ_XYF_ANY, 0, &err), FROND_OK);
  fclose(f);
  remove(last_path);
  ck_assert_int_eq(frond_points_nvalues(p), 3);
  const double *v = frond_points_values(p);
  const double want[6] = {1, 4, 2, 5, 3, 6};
  for (int k = 0; k < 6; k++) ck_assert_double_eq(v[k], want[k]);
  frond_points_destroy(&p);

  /* queries: x y, repeats kept; a Python 2 header ("4L") */
  const double q[6] = {0.5, 0.5, 0.5, 0.5, 1, 2};
  n = make_npy(buf, 1, "{'descr':'<f8','fortran_order':False,'shape':(3L,2L)}", -1, q, sizeof q);
  f = temp_file(buf, n);
  ck_assert_int_eq(frond__npy_read_points(&p, f, "q.npy", FROND_READ_XY, 0, &err), FROND_OK);
  fclose(f);
  remove(last_path);
  ck_assert_int_eq(frond_points_count(p), 3);
  ck_assert_ptr_null(frond_points_values(p));
  frond_points_destroy(&p);
}
END_TEST

START_TEST(test_duplicates)
{
  unsigned char buf[1024];
  const double rows[12] = {0, 0, 1, 1, 0, 2, 0, 0, 3, 0, 1, 4};
  size_t n = make_npy(buf, 1, DICT_C3, -1, rows, sizeof rows);
  expect_points_error("duplicate", buf, n, FROND_READ_XYF, 0, FROND_ERR_DUPLICATE,
                      "duplicate sites at rows 0 and 2 (numbered from 0): (0, 0)");
  FILE *f = temp_file(buf, n);
  frond_points *p = NULL;
  frond_error err;
  ck_assert_int_eq(frond__npy_read_points(&p, f, "d.npy", FROND_READ_XYF,
                                          FROND_READ_MERGE_DUPLICATES, &err),
                   FROND_OK);
  fclose(f);
  remove(last_path);
  ck_assert_int_eq(frond_points_count(p), 3);
  ck_assert_double_eq(frond_points_values(p)[0], 2.0); /* (1 + 3) / 2 */
  frond_points_destroy(&p);
}
END_TEST

/* ---- malformed files ------------------------------------------------------------------------ */

#define HDR(dict) make_npy(buf, 1, dict, -1, ROWS4, sizeof ROWS4)

START_TEST(test_refusals)
{
  unsigned char buf[2048];
  size_t n;
  expect_open_error("empty", buf, 0, 0, FROND_READ_XYF, FROND_ERR_PARSE,
                    "file too short for a .npy header (0 bytes)");
  n = HDR(DICT_C3);
  expect_open_error("short", buf, 7, 0, FROND_READ_XYF, FROND_ERR_PARSE, "file too short");
  buf[5] = 'Z';
  expect_open_error("magic", buf, n, 0, FROND_READ_XYF, FROND_ERR_PARSE,
                    "not a .npy file (bad magic)");
  memcpy(buf, "x y f\n0 0 1\n", 12);
  expect_open_error("text", buf, 12, 0, FROND_READ_XYF, FROND_ERR_PARSE, "bad magic");
  n = HDR(DICT_C3);
  buf[6] = 4;
  expect_open_error("version", buf, n, 0, FROND_READ_XYF, FROND_ERR_UNSUPPORTED,
                    "unsupported .npy version 4.0");
  n = HDR(DICT_C3);
  buf[7] = 1;
  expect_open_error("minor", buf, n, 0, FROND_READ_XYF, FROND_ERR_UNSUPPORTED, "version 1.1");

  n = HDR("{'descr': '<f4', 'fortran_order': False, 'shape': (4, 3), }");
  expect_open_error("f4", buf, n, 0, FROND_READ_XYF, FROND_ERR_UNSUPPORTED,
                    "dtype '<f4' is not float64 little-endian ('<f8')");
  n = HDR("{'descr': '>f8', 'fortran_order': False, 'shape': (4, 3), }");
  expect_open_error("big-endian", buf, n, 0, FROND_READ_XYF, FROND_ERR_UNSUPPORTED,
                    "dtype '>f8'");
  n = HDR("{'descr': '<i8', 'fortran_order': False, 'shape': (4, 3), }");
  expect_open_error("int", buf, n, 0, FROND_READ_XYF, FROND_ERR_UNSUPPORTED, "dtype '<i8'");
  n = HDR("{'descr': [('x', '<f8'), ('y', '<f8')], 'fortran_order': False, 'shape': (4,), }");
  expect_open_error("structured", buf, n, 0, FROND_READ_XYF, FROND_ERR_UNSUPPORTED,
                    "structured type");

  n = HDR("{'descr': '<f8', 'fortran_order': False, 'shape': (12,), }");
  expect_open_error("1-D", buf, n, 0, FROND_READ_XYF, FROND_ERR_PARSE,
                    "1-D array, shape (12,): expected 2-D (rows, 3 columns (x y f))");
  n = HDR("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 2, 3), }");
  expect_open_error("3-D", buf, n, 0, FROND_READ_XYF, FROND_ERR_PARSE, "3-D array, shape (2, 2, 3)");
  n = HDR("{'descr': '<f8', 'fortran_order': False, 'shape': (), }");
  expect_open_error("0-D", buf, n, 0, FROND_READ_XYF, FROND_ERR_PARSE, "0-D array, shape ()");
  n = HDR("{'descr': '<f8', 'fortran_order': False, 'shape': (6, 2), }");
  expect_open_error("columns", buf, n, 0, FROND_READ_XYF, FROND_ERR_PARSE,
                    "shape (6, 2): expected 3 columns (x y f)");
  n = HDR(DICT_C3);
  expect_open_error("query columns", buf, n, 0, FROND_READ_XY, FROND_ERR_PARSE,
                    "shape (4, 3): expected 2 columns (x y)");
  n = HDR("{'descr': '<f8', 'fortran_order': False, 'shape': (4, 2), }");
  expect_open_error("any columns", buf, n, 0, FROND_READ_XYF_ANY, FROND_ERR_PARSE,
                    "expected at least 3 columns (x y f ...)");

  /* the data do not match the shape */
  n = HDR("{'descr': '<f8', 'fortran_order': False, 'shape': (5, 3), }");
  expect_open_error("truncated", buf, n, 0, FROND_READ_XYF, FROND_ERR_PARSE,
                    "truncated .npy data: 96 of the 120 bytes that shape (5, 3) needs");
  expect_open_error("truncated pipe", buf, n, 1, FROND_READ_XYF, FROND_ERR_PARSE,
                    "truncated .npy data: 96 of the 120 bytes");
  n = HDR("{'descr': '<f8', 'fortran_order': False, 'shape': (3, 3), }");
  expect_open_error("trailing", buf, n, 0, FROND_READ_XYF, FROND_ERR_PARSE,
                    "24 bytes after the data that shape (3, 3) holds");
  expect_open_error("trailing pipe", buf, n, 1, FROND_READ_XYF, FROND_ERR_PARSE,
                    "bytes after the data that shape (3, 3) holds");
  n = make_npy(buf, 1, DICT_C3, -1, ROWS4, 30);
  expect_open_error("mid-number", buf, n, 0, FROND_READ_XYF, FROND_ERR_PARSE,
                    "truncated .npy data: 30 of the 96 bytes");

  /* the header length lies */
  n = make_npy(buf, 1, DICT_C3, 5000, ROWS4, sizeof ROWS4);
  expect_open_error("length beyond the file", buf, n, 0, FROND_READ_XYF, FROND_ERR_PARSE,
                    "truncated .npy header: 214 of the 5000 bytes its length says");
  n = make_npy(buf, 1, DICT_C3, 128 - 10 + 16, ROWS4, sizeof ROWS4);
  expect_open_error("length into the data", buf, n, 0, FROND_READ_XYF, FROND_ERR_PARSE,
                    "malformed .npy header: bytes after the dictionary");
  n = make_npy(buf, 1, DICT_C3, 30, ROWS4, sizeof ROWS4);
  expect_open_error("length too short", buf, n, 0, FROND_READ_XYF, FROND_ERR_PARSE,
                    "malformed .npy header");
  n = make_npy(buf, 2, DICT_C3, 0x7fffffffL, ROWS4, sizeof ROWS4);
  expect_open_error("absurd length", buf, n, 0, FROND_READ_XYF, FROND_ERR_PARSE,
                    "header length 2147483647 is more than");
  expect_open_error("no length", buf, 9, 0, FROND_READ_XYF, FROND_ERR_PARSE,
                    "truncated .npy header (no header length)");

  /* malformed dictionaries */
  n = HDR("{'descr': '<f8', 'fortran_order': False}");
  expect_open_error("no shape", buf, n, 0, FROND_READ_XYF, FROND_ERR_PARSE, "no 'shape'");
  n = HDR("{'descr': '<f8', 'fortran_order': 0, 'shape': (4, 3)}");
  expect_open_error("order", buf, n, 0, FROND_READ_XYF, FROND_ERR_PARSE,
                    "'fortran_order' is not True or False");
  n = HDR("{'descr': '<f8', 'fortran_order': False, 'shape': (4, 3), 'x': 1}");
  expect_open_error("key", buf, n, 0, FROND_READ_XYF, FROND_ERR_PARSE, "unexpected key 'x'");
  n = HDR("{'descr': '<f8', 'fortran_order': False, 'shape': (4, -3)}");
  expect_open_error("negative", buf, n, 0, FROND_READ_XYF, FROND_ERR_PARSE,
                    "'shape' is not a tuple of integers");
  n = HDR("{'descr': '<f8', 'fortran_order': False, 'shape': (4)}");
  expect_open_error("not a tuple", buf, n, 0, FROND_READ_XYF, FROND_ERR_PARSE,
                    "'shape' is not a tuple");
  n = HDR("{'descr': '<f8', 'descr': '<f8', 'fortran_order': False, 'shape': (4, 3)}");
  expect_open_error("twice", buf, n, 0, FROND_READ_XYF, FROND_ERR_PARSE, "'descr' given twice");
  n = HDR("'descr': '<f8'");
  expect_open_error("no dict", buf, n, 0, FROND_READ_XYF, FROND_ERR_PARSE, "no dictionary");

  /* a Fortran-order stream of batches needs seeks */
  n = HDR("{'descr': '<f8', 'fortran_order': True, 'shape': (4, 3), }");
  expect_open_error("fortran pipe", buf, n, 1, FROND_READ_XYF, FROND_ERR_UNSUPPORTED,
                    "a fortran_order array is read in batches from a file, not a pipe");
  /* no rows */
  n = make_npy(buf, 1, "{'descr': '<f8', 'fortran_order': False, 'shape': (0, 2), }", -1, NULL, 0);
  expect_open_error("no rows", buf, n, 0, FROND_READ_XY, FROND_ERR_PARSE, "no data points");
  n = make_npy(buf, 1, "{'descr': '<f8', 'fortran_order': False, 'shape': (0, 3), }", -1, NULL, 0);
  expect_points_error("no points", buf, n, FROND_READ_XYF, 0, FROND_ERR_PARSE, "no data points");
}
END_TEST

START_TEST(test_nonfinite)
{
  unsigned char buf[1024];
  double rows[12];
  const double bad[3] = {NAN, INFINITY, -INFINITY};
  const char *word[3] = {"nan", "inf", "-inf"};
  for (int b = 0; b < 3; b++)
    for (int order = 0; order < 2; order++) {
      memcpy(rows, ROWS4, sizeof rows);
      char needle[96];
      snprintf(needle, sizeof needle, "row 2, column 1 (numbered from 0): non-finite value %s",
               word[b]);
      size_t n;
      if (order == 0) {
        rows[2 * 3 + 1] = bad[b];
        n = make_npy(buf, 1, DICT_C3, -1, rows, sizeof rows);
      } else {
        double fort[12];
        for (int i = 0; i < 4; i++)
          for (int c = 0; c < 3; c++) fort[c * 4 + i] = ROWS4[i * 3 + c];
        fort[1 * 4 + 2] = bad[b];
        n = make_npy(buf, 1, "{'descr': '<f8', 'fortran_order': True, 'shape': (4, 3), }", -1,
                     fort, sizeof fort);
      }
      expect_open_error(word[b], buf, n, 0, FROND_READ_XYF, FROND_ERR_PARSE, needle);
      expect_points_error(word[b], buf, n, FROND_READ_XYF, 0, FROND_ERR_PARSE, needle);
    }
}
END_TEST

START_TEST(test_invalid_calls)
{
  frond__npy_in *r = (frond__npy_in *)(void *)&r;
  frond_error err;
  ck_assert_int_eq(frond__npy_open(&r, NULL, "x.npy", FROND_READ_XY, &err), FROND_ERR_INVALID);
  ck_assert_ptr_null(r);
  ck_assert_int_eq(frond__npy_open(NULL, stdin, "x.npy", FROND_READ_XY, &err), FROND_ERR_INVALID);
  frond_index got = 5;
  double v[2];
  ck_assert_int_eq(frond__npy_next(NULL, 1, v, &got, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(got, 0);
  frond__npy_close(NULL);
  frond__npy_close(&r);
  ck_assert_int_eq(frond__npy_write_header(stdout, "o.npy", -1, 3, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond__npy_write_rows(stdout, "o.npy", 1, 3, NULL, &err), FROND_ERR_INVALID);
}
END_TEST

static Suite *npy_suite(void)
{
  Suite *s = suite_create("npy");
  TCase *tc = tcase_create("npy");
  tcase_add_test(tc, test_header_bytes);
  tcase_add_test(tc, test_round_trip_bits);
  tcase_add_test(tc, test_points_c_and_fortran);
  tcase_add_test(tc, test_points_values_and_versions);
  tcase_add_test(tc, test_duplicates);
  tcase_add_test(tc, test_refusals);
  tcase_add_test(tc, test_nonfinite);
  tcase_add_test(tc, test_invalid_calls);
  suite_add_tcase(s, tc);
  return s;
}

int main(void) { return test_run_suite(npy_suite()); }
