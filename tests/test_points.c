/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Point sets and the text reader: every error path names the file and line. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

/* Stands in for a stale handle, to check that failures reset *out to NULL. */
static char not_a_point_set;
#define STALE ((frond_points *)(void *)&not_a_point_set)

/* Write text to a temporary file, read it, remove the file; the path stays in path. */
static frond_status read_text(char *path, size_t psize, const char *text, size_t len,
                              frond_read_mode mode, unsigned flags, frond_points **pts,
                              frond_error *err)
{
  ck_assert_ptr_nonnull(test_write_temp(path, psize, text, len));
  frond_status st = frond_points_read(pts, path, mode, flags, err);
  remove(path);
  return st;
}

/* Read text and require failure with code, a message that starts with
 * "FILE:LINE: " (or "FILE: " when line is 0), contains needle, is one line,
 * and left no object behind. */
static void expect_error_at(const char *where, const char *text, size_t len, frond_read_mode mode,
                            unsigned flags, frond_status code, long line, const char *needle)
{
  char path[256], prefix[300];
  frond_points *pts = STALE;
  frond_error err;
  frond_status st = read_text(path, sizeof path, text, len, mode, flags, &pts, &err);
  ck_assert_msg(st == code, "%s: status %d, expected %d; message '%s'", where, (int)st,
                (int)code, err.message);
  ck_assert_msg(err.code == code, "%s: err.code %d, expected %d", where, (int)err.code, (int)code);
  ck_assert_msg(pts == NULL, "%s: *out not reset on failure", where);
  if (line > 0) snprintf(prefix, sizeof prefix, "%s:%ld: ", path, line);
  else snprintf(prefix, sizeof prefix, "%s: ", path);
  ck_assert_msg(strncmp(err.message, prefix, strlen(prefix)) == 0,
                "%s: message '%s' does not start with '%s'", where, err.message, prefix);
  ck_assert_msg(strstr(err.message, needle) != NULL, "%s: message '%s' lacks '%s'", where,
                err.message, needle);
  ck_assert_msg(strchr(err.message, '\n') == NULL, "%s: message spans lines", where);
}

#define EXPECT_ERROR(text, mode, flags, code, line, needle)                                       \
  expect_error_at(#text, text, sizeof(text) - 1, mode, flags, code, line, needle)

/* Read text that must parse; returns the point set. */
static frond_points *read_ok_at(const char *where, const char *text, size_t len,
                                frond_read_mode mode, unsigned flags)
{
  char path[256];
  frond_points *pts = STALE;
  frond_error err;
  frond_status st = read_text(path, sizeof path, text, len, mode, flags, &pts, &err);
  ck_assert_msg(st == FROND_OK, "%s: status %d: %s", where, (int)st, err.message);
  ck_assert_msg(pts != NULL && pts != STALE, "%s: no point set", where);
  ck_assert_int_eq(err.code, FROND_OK);
  return pts;
}

#define READ_OK(text, mode, flags) read_ok_at(#text, text, sizeof(text) - 1, mode, flags)

/* Compare a point set with expected rows (x y f1 .. fnv per row). */
static void expect_rows(const frond_points *pts, frond_index n, int nv, const double *rows)
{
  ck_assert_int_eq(frond_points_count(pts), n);
  ck_assert_int_eq(frond_points_nvalues(pts), nv);
  const double *xy = frond_points_xy(pts), *v = frond_points_values(pts);
  if (nv == 0) ck_assert_ptr_null(v);
  for (frond_index i = 0; i < n; i++) {
    const double *row = rows + i * (2 + nv);
    ck_assert_double_eq(xy[2 * i], row[0]);
    ck_assert_double_eq(xy[2 * i + 1], row[1]);
    for (int s = 0; s < nv; s++) ck_assert_double_eq(v[s * n + i], row[2 + s]);
  }
}

/* ---- frond_points_create and friends ----------------------------------------------------- */

START_TEST(test_create_copies)
{
  double xy[] = {0, 0, 1, 0, 0, 1}, val[] = {1, 2, 3, 10, 20, 30};
  frond_points *p = NULL;
  frond_error err;
  ck_assert_int_eq(frond_points_create(&p, 3, 2, xy, val, &err), FROND_OK);
  xy[2] = 99;
  val[4] = 99;
  const double rows[] = {0, 0, 1, 10, 1, 0, 2, 20, 0, 1, 3, 30};
  expect_rows(p, 3, 2, rows);
  frond_points_destroy(&p);
  ck_assert_ptr_null(p);

  ck_assert_int_eq(frond_points_create(&p, 3, 0, xy, NULL, NULL), FROND_OK);
  ck_assert_int_eq(frond_points_nvalues(p), 0);
  ck_assert_ptr_null(frond_points_values(p));
  frond_points_destroy(&p);
}
END_TEST

START_TEST(test_create_validation)
{
  double xy[] = {0, 0, 1, 1}, val[] = {1, 2};
  frond_points *p = STALE;
  frond_error err;
  ck_assert_int_eq(frond_points_create(NULL, 2, 1, xy, val, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_points_create(&p, -1, 1, xy, val, &err), FROND_ERR_INVALID);
  ck_assert_ptr_null(p);
  ck_assert_int_eq(err.code, FROND_ERR_INVALID);
  ck_assert_int_eq(frond_points_create(&p, 0, 1, xy, val, &err), FROND_ERR_TOO_FEW);
  ck_assert_int_eq(frond_points_create(&p, 2, 1, NULL, val, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_points_create(&p, 2, -1, xy, val, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_points_create(&p, 2, 1, xy, NULL, &err), FROND_ERR_INVALID);
  ck_assert_ptr_null(p);
  ck_assert_int_eq(frond_points_create(&p, 2, 1, xy, val, NULL), FROND_OK);
  frond_points_destroy(&p);
}
END_TEST

START_TEST(test_create_rejects_nonfinite)
{
  double xy[] = {0, 0, 1, 1, 2, 2}, val[] = {1, 2, 3, 4, 5, 6};
  frond_points *p = STALE;
  frond_error err;
  xy[3] = NAN;
  ck_assert_int_eq(frond_points_create(&p, 3, 2, xy, val, &err), FROND_ERR_INVALID);
  ck_assert_ptr_null(p);
  ck_assert_msg(strstr(err.message, "xy[3]") && strstr(err.message, "site 1"), "%s",
                err.message);
  xy[3] = 1;
  val[4] = INFINITY;
  ck_assert_int_eq(frond_points_create(&p, 3, 2, xy, val, &err), FROND_ERR_INVALID);
  ck_assert_msg(strstr(err.message, "values[4]") && strstr(err.message, "site 1"), "%s",
                err.message);
  val[4] = -INFINITY;
  ck_assert_int_eq(frond_points_create(&p, 3, 2, xy, val, &err), FROND_ERR_INVALID);
  ck_assert_ptr_null(p);
}
END_TEST

START_TEST(test_destroy_null_safe)
{
  frond_points *p = NULL;
  frond_points_destroy(NULL);
  frond_points_destroy(&p);
  ck_assert_ptr_null(p);
  ck_assert_int_eq(frond_points_count(NULL), 0);
  ck_assert_ptr_null(frond_points_xy(NULL));
}
END_TEST

START_TEST(test_find_duplicate_planted)
{
  frond_index n = 1000, a = -7, b = -7;
  double *xy = test_random_sites(n, 42);
  frond_points *p = NULL;
  frond_error err;
  xy[2 * 700] = xy[2 * 123];
  xy[2 * 700 + 1] = xy[2 * 123 + 1];
  ck_assert_int_eq(frond_points_create(&p, n, 0, xy, NULL, &err), FROND_OK);
  ck_assert_int_eq(frond_points_find_duplicate(p, &a, &b, &err), FROND_ERR_DUPLICATE);
  ck_assert_int_eq(a, 123);
  ck_assert_int_eq(b, 700);
  ck_assert_int_eq(err.code, FROND_ERR_DUPLICATE);
  ck_assert_msg(strstr(err.message, "123 and 700"), "%s", err.message);
  ck_assert_int_eq(frond_points_find_duplicate(p, NULL, NULL, NULL), FROND_ERR_DUPLICATE);
  frond_points_destroy(&p);

  /* Exact equality: -0.0 and 0.0 are the same site. */
  double z[] = {0.0, 1.0, 0.5, 0.5, -0.0, 1.0};
  ck_assert_int_eq(frond_points_create(&p, 3, 0, z, NULL, &err), FROND_OK);
  ck_assert_int_eq(frond_points_find_duplicate(p, &a, &b, &err), FROND_ERR_DUPLICATE);
  ck_assert_int_eq(a, 0);
  ck_assert_int_eq(b, 2);
  frond_points_destroy(&p);
  free(xy);
}
END_TEST

START_TEST(test_find_duplicate_none)
{
  frond_index n = 5000, a = 3, b = 3;
  double *xy = test_random_sites(n, 7);
  frond_points *p = NULL;
  frond_error err;
  /* Same x, different y, and vice versa, are not duplicates. */
  xy[2] = xy[0];
  xy[5] = xy[7];
  ck_assert_int_eq(frond_points_create(&p, n, 0, xy, NULL, &err), FROND_OK);
  ck_assert_int_eq(frond_points_find_duplicate(p, &a, &b, &err), FROND_OK);
  ck_assert_int_eq(a, -1);
  ck_assert_int_eq(b, -1);
  ck_assert_int_eq(frond_points_find_duplicate(NULL, &a, &b, &err), FROND_ERR_INVALID);
  frond_points_destroy(&p);
  free(xy);
}
END_TEST

START_TEST(test_find_duplicate_hash_collision)
{
  /* These two sites share the 32-bit hash that points.c groups by (found by
   * search); distinct sites in one hash bucket must still be told apart. */
  double xy[] = {57 / 1024.0, 739 / 1024.0, 104 / 1024.0, 432 / 1024.0, 0.5, 0.5,
                 57 / 1024.0, 739 / 1024.0};
  frond_points *p = NULL;
  frond_index a = -7, b = -7;
  ck_assert_int_eq(frond_points_create(&p, 3, 0, xy, NULL, NULL), FROND_OK);
  ck_assert_int_eq(frond_points_find_duplicate(p, &a, &b, NULL), FROND_OK);
  frond_points_destroy(&p);
  ck_assert_int_eq(frond_points_create(&p, 4, 0, xy, NULL, NULL), FROND_OK);
  ck_assert_int_eq(frond_points_find_duplicate(p, &a, &b, NULL), FROND_ERR_DUPLICATE);
  ck_assert_int_eq(a, 0);
  ck_assert_int_eq(b, 3);
  frond_points_destroy(&p);

  /* A regular grid with every site repeated: each is found, none confused. */
  frond_index m = 300, n = 2 * m * m;
  double *g = malloc(sizeof(double) * 2 * (size_t)n);
  ck_assert_ptr_nonnull(g);
  for (frond_index i = 0; i < m * m; i++) {
    g[2 * i] = g[2 * (i + m * m)] = 0.1 * (double)(i % m);
    g[2 * i + 1] = g[2 * (i + m * m) + 1] = 0.1 * (double)(i / m);
  }
  g[2 * (m * m + 17)] = -1; /* the repeat of site 17 moves away */
  ck_assert_int_eq(frond_points_create(&p, n, 0, g, NULL, NULL), FROND_OK);
  ck_assert_int_eq(frond_points_find_duplicate(p, &a, &b, NULL), FROND_ERR_DUPLICATE);
  ck_assert_int_eq(a, 0);
  ck_assert_int_eq(b, m * m);
  frond_points_destroy(&p);
  free(g);
}
END_TEST

/* ---- the reader: happy paths ------------------------------------------------------------- */

static const double rows3[] = {0, 0, 1, 1, 0, 2, 0.5, 0.25, -3};

START_TEST(test_read_spaces)
{
  frond_points *p = READ_OK("0 0 1\n1   0  2\n  0.5 0.25 -3   \n", FROND_READ_XYF, 0);
  expect_rows(p, 3, 1, rows3);
  frond_points_destroy(&p);
}
END_TEST

START_TEST(test_read_tabs)
{
  frond_points *p = READ_OK("0\t0\t1\n1\t\t0\t2\n\t0.5\t0.25\t-3\t\n", FROND_READ_XYF, 0);
  expect_rows(p, 3, 1, rows3);
  frond_points_destroy(&p);
}
END_TEST

START_TEST(test_read_commas)
{
  frond_points *p = READ_OK("0,0,1\n1 , 0 ,2\n0.5 ,0.25, -3,\n", FROND_READ_XYF, 0);
  expect_rows(p, 3, 1, rows3);
  frond_points_destroy(&p);
}
END_TEST

START_TEST(test_read_mixed_separators)
{
  /* \f and \v are layout, not binary data. */
  frond_points *p = READ_OK("0 \t, 0\t1\n1,\t0 ,\t 2\n0.5\f0.25\v-3\n", FROND_READ_XYF, 0);
  expect_rows(p, 3, 1, rows3);
  frond_points_destroy(&p);
}
END_TEST

START_TEST(test_read_comments_blank)
{
  frond_points *p = READ_OK("# x y f\n\n   \n0 0 1 # origin\n\t\n1 0 2#tight\n# 9 9 9\n"
                            "0.5 0.25 -3\n\n",
                            FROND_READ_XYF, 0);
  expect_rows(p, 3, 1, rows3);
  frond_points_destroy(&p);
}
END_TEST

START_TEST(test_read_crlf)
{
  frond_points *p = READ_OK("# dos\r\n0 0 1\r\n\r\n1,0,2\r\n0.5 0.25 -3 # c\r\n",
                            FROND_READ_XYF, 0);
  expect_rows(p, 3, 1, rows3);
  frond_points_destroy(&p);
}
END_TEST

START_TEST(test_read_scientific_plus)
{
  frond_points *p = READ_OK("1e-3 +2.5E+2 -3.25e0\n.5 5. 1E2\n+0 -0.0 1e-320\n",
                            FROND_READ_XYF, 0);
  const double rows[] = {1e-3, 250, -3.25, 0.5, 5, 100, 0, -0.0, 1e-320};
  expect_rows(p, 3, 1, rows);
  frond_points_destroy(&p);
}
END_TEST

START_TEST(test_read_rounding)
{
  /* Exact ties, long significands, extreme exponents: every value must be the
   * correctly rounded double, i.e. what the C library's strtod gives. */
  static const char *tokens[] = {"9007199254740993", "9007199254740995", "-9007199254740993e-3",
                                 "0.1", "0.3", "1e23", "8.41e21", "7.0420557077594588e-10",
                                 "3.0517578125e-05", "18446744073709551615",
                                 "123456789012345678901234567890",
                                 "1.00000000000000011102230246251565404236316680908203125",
                                 "2.2250738585072011e-308", "4.9e-324", "1.7976931348623157e308",
                                 "0.000000000000000000000000000000000000000000000000001234",
                                 "1e-129", "1e128", "00000000000000000000000001.5e0", "-0e99999"};
  size_t nt = sizeof tokens / sizeof *tokens, len = 0;
  char text[4096];
  for (size_t k = 0; k < nt; k++)
    len += (size_t)snprintf(text + len, sizeof text - len, "%zu 0 %s\n", k, tokens[k]);
  frond_points *p = read_ok_at("rounding", text, len, FROND_READ_XYF, 0);
  ck_assert_int_eq(frond_points_count(p), (frond_index)nt);
  for (size_t k = 0; k < nt; k++) {
    double want = strtod(tokens[k], NULL), got = frond_points_values(p)[k];
    ck_assert_msg(memcmp(&want, &got, sizeof got) == 0, "%s read as %.17g, not %.17g", tokens[k],
                  got, want);
  }
  frond_points_destroy(&p);
}
END_TEST

START_TEST(test_read_no_final_newline_and_bom)
{
  frond_points *p = READ_OK("\xef\xbb\xbf" "0 0 1\n1 0 2\n0.5 0.25 -3", FROND_READ_XYF, 0);
  expect_rows(p, 3, 1, rows3);
  frond_points_destroy(&p);
}
END_TEST

START_TEST(test_read_xy_mode)
{
  /* Queries may repeat and must all come back, in order. */
  frond_points *p = READ_OK("0 0\n0.5, 0.5\n0 0\n0.5 0.5 # again\n", FROND_READ_XY,
                            FROND_READ_MERGE_DUPLICATES);
  const double rows[] = {0, 0, 0.5, 0.5, 0, 0, 0.5, 0.5};
  expect_rows(p, 4, 0, rows);
  frond_points_destroy(&p);
  EXPECT_ERROR("0 0\n1 1 1\n", FROND_READ_XY, 0, FROND_ERR_PARSE, 2,
               "expected 2 columns (x y), found 3");
}
END_TEST

START_TEST(test_read_xyf_any)
{
  frond_points *p = READ_OK("# x y f g\n0 0 1 10\n1 0 2 20\n0.5 0.25 -3 -30\n",
                            FROND_READ_XYF_ANY, 0);
  const double rows[] = {0, 0, 1, 10, 1, 0, 2, 20, 0.5, 0.25, -3, -30};
  expect_rows(p, 3, 2, rows);
  /* Column-major: the second value set starts at n. */
  ck_assert_double_eq(frond_points_values(p)[3], 10);
  frond_points_destroy(&p);

  p = READ_OK("0 0 1\n1 0 2\n", FROND_READ_XYF_ANY, 0);
  ck_assert_int_eq(frond_points_nvalues(p), 1);
  frond_points_destroy(&p);
}
END_TEST

START_TEST(test_read_merge_duplicates)
{
  frond_points *p = READ_OK("0 0 1\n1 0 2\n0 0 4\n1 1 3\n-0.0 0 7\n1 0 6\n", FROND_READ_XYF,
                            FROND_READ_MERGE_DUPLICATES);
  const double rows[] = {0, 0, 4, 1, 0, 4, 1, 1, 3};
  expect_rows(p, 3, 1, rows);
  frond_points_destroy(&p);

  p = READ_OK("5 5 1 10\n2 2 0 0\n5 5 2 30\n", FROND_READ_XYF_ANY, FROND_READ_MERGE_DUPLICATES);
  const double rows2[] = {5, 5, 1.5, 20, 2, 2, 0, 0};
  expect_rows(p, 2, 2, rows2);
  frond_points_destroy(&p);
}
END_TEST

START_TEST(test_read_large_roundtrip)
{
  const frond_index n = 100000;
  double *xy = test_random_sites(n, 2024);
  size_t cap = (size_t)n * 80, len = 0;
  char *text = malloc(cap);
  ck_assert_ptr_nonnull(text);
  for (frond_index i = 0; i < n; i++) {
    double f = test_function(1 + (int)(i % 10), xy[2 * i], xy[2 * i + 1]) * 1e-7;
    len += (size_t)snprintf(text + len, cap - len, "%.17g %.17g %.17g\n", xy[2 * i],
                            xy[2 * i + 1], f);
  }
  frond_points *p = read_ok_at("large", text, len, FROND_READ_XYF, 0);
  ck_assert_int_eq(frond_points_count(p), n);
  const double *rxy = frond_points_xy(p), *rv = frond_points_values(p);
  frond_index bad = -1;
  for (frond_index i = 0; i < n && bad < 0; i++) {
    double f = test_function(1 + (int)(i % 10), xy[2 * i], xy[2 * i + 1]) * 1e-7;
    if (rxy[2 * i] != xy[2 * i] || rxy[2 * i + 1] != xy[2 * i + 1] || rv[i] != f) bad = i;
  }
  ck_assert_msg(bad < 0, "point %lld does not round-trip", (long long)bad);
  frond_points_destroy(&p);
  free(text);
  free(xy);
}
END_TEST

START_TEST(test_read_stream)
{
  FILE *f = tmpfile();
  ck_assert_ptr_nonnull(f);
  fputs("0 0 1\n1 0 2\n0.5 0.25 -3\n", f);
  rewind(f);
  frond_points *p = NULL;
  frond_error err;
  ck_assert_int_eq(frond_points_read_stream(&p, f, "-", FROND_READ_XYF, 0, &err), FROND_OK);
  expect_rows(p, 3, 1, rows3);
  frond_points_destroy(&p);

  rewind(f);
  ck_assert_int_eq(frond_points_read_stream(&p, f, "in.txt", FROND_READ_XY, 0, &err),
                   FROND_ERR_PARSE);
  ck_assert_str_eq(err.message, "in.txt:1: expected 2 columns (x y), found 3");
  ck_assert_ptr_null(p);
  fclose(f);
}
END_TEST

START_TEST(test_read_invalid_args)
{
  frond_points *p = STALE;
  frond_error err;
  ck_assert_int_eq(frond_points_read(NULL, "x", FROND_READ_XY, 0, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_points_read(&p, NULL, FROND_READ_XY, 0, &err), FROND_ERR_INVALID);
  ck_assert_ptr_null(p);
  ck_assert_int_eq(frond_points_read_stream(&p, NULL, "s", FROND_READ_XY, 0, &err),
                   FROND_ERR_INVALID);
  ck_assert_int_eq(frond_points_read_stream(&p, stdin, "s", (frond_read_mode)7, 0, &err),
                   FROND_ERR_INVALID);
  ck_assert_int_eq(frond_points_read_stream(&p, stdin, "s", FROND_READ_XY, 0x80u, &err),
                   FROND_ERR_INVALID);
  ck_assert_ptr_null(p);
}
END_TEST

/* ---- the reader: errors ------------------------------------------------------------------ */

START_TEST(test_err_missing_file)
{
  const char *path = "/nonexistent-frond-dir/data.txt";
  frond_points *p = STALE;
  frond_error err;
  ck_assert_int_eq(frond_points_read(&p, path, FROND_READ_XYF, 0, &err), FROND_ERR_IO);
  ck_assert_int_eq(err.code, FROND_ERR_IO);
  ck_assert_ptr_null(p);
  ck_assert_msg(strncmp(err.message, "/nonexistent-frond-dir/data.txt: cannot open: ", 46) == 0,
                "%s", err.message);
  /* No error record at all is allowed too. */
  ck_assert_int_eq(frond_points_read(&p, path, FROND_READ_XYF, 0, NULL), FROND_ERR_IO);
}
END_TEST

START_TEST(test_err_read_directory)
{
  /* A directory opens on some systems and fails on read; either way it is an I/O error. */
  frond_points *p = STALE;
  frond_error err;
  ck_assert_int_eq(frond_points_read(&p, "/tmp", FROND_READ_XYF, 0, &err), FROND_ERR_IO);
  ck_assert_ptr_null(p);
  ck_assert_msg(strncmp(err.message, "/tmp:", 5) == 0, "%s", err.message);
}
END_TEST

START_TEST(test_err_no_data)
{
  EXPECT_ERROR("", FROND_READ_XYF, 0, FROND_ERR_PARSE, 0, "no data points");
  EXPECT_ERROR("# only\n\n   \n# comments\r\n", FROND_READ_XY, 0, FROND_ERR_PARSE, 0,
               "no data points");
  EXPECT_ERROR("\n", FROND_READ_XYF_ANY, 0, FROND_ERR_PARSE, 0, "no data points");
}
END_TEST

START_TEST(test_err_long_line)
{
  size_t big = 100000;
  char *text = malloc(big + 64);
  ck_assert_ptr_nonnull(text);
  strcpy(text, "0 0 1\n1 1 2\n");
  size_t len = strlen(text);
  memset(text + len, '7', big);
  len += big;
  memcpy(text + len, "\n5 5 5\n", 7);
  expect_error_at("100000-char line 3", text, len + 7, FROND_READ_XYF, 0, FROND_ERR_PARSE, 3,
                  "line longer than 4096 bytes");
  /* ... and as the unterminated last line. */
  expect_error_at("100000-char last line", text, len, FROND_READ_XYF, 0, FROND_ERR_PARSE, 3,
                  "line longer than 4096 bytes");
  free(text);
}
END_TEST

START_TEST(test_line_limit_boundary)
{
  const size_t max = FROND_READ_LINE_MAX, filler = 16383;
  char *text = malloc(filler * 4 + max + 64);
  ck_assert_ptr_nonnull(text);
  /* Filler lines push the long line across the reader's internal block boundary. */
  size_t len = 0;
  for (size_t i = 0; i < filler; i++, len += 4) memcpy(text + len, "0 0\n", 4);
  size_t start = len;
  memcpy(text + len, "1 2 #", 5);
  memset(text + len + 5, 'c', max - 5);
  len += max;

  memcpy(text + len, "\n3 4\n", 5);
  frond_points *p = read_ok_at("exactly 4096", text, len + 5, FROND_READ_XY, 0);
  ck_assert_int_eq(frond_points_count(p), (frond_index)filler + 2);
  ck_assert_double_eq(frond_points_xy(p)[2 * filler + 1], 2);
  frond_points_destroy(&p);

  memcpy(text + len, "\r\n3 4\n", 6);
  p = read_ok_at("4096 + CRLF", text, len + 6, FROND_READ_XY, 0);
  ck_assert_int_eq(frond_points_count(p), (frond_index)filler + 2);
  frond_points_destroy(&p);

  p = read_ok_at("4096 at EOF", text, len, FROND_READ_XY, 0);
  ck_assert_int_eq(frond_points_count(p), (frond_index)filler + 1);
  frond_points_destroy(&p);

  memcpy(text + len, "c\n3 4\n", 6);
  expect_error_at("4097", text, len + 6, FROND_READ_XY, 0, FROND_ERR_PARSE, (long)filler + 1,
                  "line longer than 4096 bytes");
  expect_error_at("4097 alone", text + start, len + 6 - start, FROND_READ_XY, 0,
                  FROND_ERR_PARSE, 1, "line longer than 4096 bytes");

  /* The reader takes 64 KiB blocks: a full-length line whose "\r" ends the
   * first block has not been seen to end yet and must not be called too long.
   * Nearby alignments guard against off-by-one errors either way. */
  for (size_t at = 65536 - max - 1 - 3; at <= 65536 - max - 1 + 3; at++) {
    size_t k = 0, filled = 0;
    for (; at - k >= 6; k += 4, filled++) memcpy(text + k, "0 0\n", 4);
    memset(text + k, '#', at - k - 1); /* a comment line makes up the odd bytes */
    k = at;
    text[k - 1] = '\n';
    memcpy(text + k, "1 2 #", 5);
    memset(text + k + 5, 'c', max - 5);
    k += max;
    memcpy(text + k, "\r\n3 4\n", 6);
    p = read_ok_at("4096 + CRLF at the block end", text, k + 6, FROND_READ_XY, 0);
    ck_assert_int_eq(frond_points_count(p), (frond_index)filled + 2);
    frond_points_destroy(&p);
  }
  free(text);
}
END_TEST

START_TEST(test_err_binary)
{
  EXPECT_ERROR("0 0 1\n1 1 2\n2 \0 3\n4 4 4\n", FROND_READ_XYF, 0, FROND_ERR_PARSE, 3,
               "binary data (byte 0x00)");
  EXPECT_ERROR("0 0 1\x01\n", FROND_READ_XYF, 0, FROND_ERR_PARSE, 1, "binary data (byte 0x01)");
  EXPECT_ERROR("# ok\n0 0 1 # \x1b[0m\n", FROND_READ_XYF, 0, FROND_ERR_PARSE, 2,
               "binary data (byte 0x1b)");
  EXPECT_ERROR("0 0\n1 1\x7f\n", FROND_READ_XY, 0, FROND_ERR_PARSE, 2, "binary data (byte 0x7f)");
  /* Wherever in a line the byte sits (the scan works a word at a time). */
  for (int at = 0; at < 40; at++) {
    for (int which = 0; which < 3; which++) {
      char text[64], needle[40];
      const unsigned char bytes[] = {0x00, 0x08, 0x7f};
      size_t len = (size_t)snprintf(text, sizeof text, "0 0\n1 1 # a comment of forty bytes.\n");
      size_t line2 = 4, line2_len = len - line2 - 1;
      text[line2 + (size_t)at % line2_len] = (char)bytes[which];
      snprintf(needle, sizeof needle, "binary data (byte 0x%02x)", bytes[which]);
      expect_error_at("byte at offset", text, len, FROND_READ_XY, 0, FROND_ERR_PARSE, 2, needle);
    }
  }
  /* A binary file without newlines is binary data, not merely a long line. */
  char *zeros = calloc(1, 20000);
  ck_assert_ptr_nonnull(zeros);
  memcpy(zeros, "1 2 3\n", 6);
  expect_error_at("zeros", zeros, 20000, FROND_READ_XYF, 0, FROND_ERR_PARSE, 2,
                  "binary data (byte 0x00)");
  free(zeros);
}
END_TEST

START_TEST(test_err_not_a_number)
{
  EXPECT_ERROR("0 0 1\n1 1 abc\n", FROND_READ_XYF, 0, FROND_ERR_PARSE, 2,
               "not a number: 'abc'");
  EXPECT_ERROR("x y f\n0 0 1\n", FROND_READ_XYF, 0, FROND_ERR_PARSE, 1, "not a number: 'x'");
  EXPECT_ERROR("0 0 1.5x\n", FROND_READ_XYF, 0, FROND_ERR_PARSE, 1, "not a number: '1.5x'");
  EXPECT_ERROR("\n0 0 1e\n", FROND_READ_XYF, 0, FROND_ERR_PARSE, 2, "not a number: '1e'");
  EXPECT_ERROR("0 0 --1\n", FROND_READ_XYF, 0, FROND_ERR_PARSE, 1, "not a number: '--1'");
  EXPECT_ERROR("0 0 1..2\n", FROND_READ_XYF, 0, FROND_ERR_PARSE, 1, "not a number: '1..2'");
  /* Hex floats are rejected even though strtod takes them. */
  EXPECT_ERROR("0 0 1\n0x10 0 1\n", FROND_READ_XYF, 0, FROND_ERR_PARSE, 2,
               "not a number: '0x10'");
  EXPECT_ERROR("0 0 -0X1p3\n", FROND_READ_XYF, 0, FROND_ERR_PARSE, 1, "not a number: '-0X1p3'");
  EXPECT_ERROR("0 0 0x1p99999\n", FROND_READ_XYF, 0, FROND_ERR_PARSE, 1, "not a number");
  /* A long token is cut short in the message. */
  char text[400], shown[64];
  memset(text, 'q', 300);
  memcpy(text + 300, " 1 2\n", 6);
  snprintf(shown, sizeof shown, "not a number: '%.40s...'", text);
  expect_error_at("long token", text, strlen(text), FROND_READ_XYF, 0, FROND_ERR_PARSE, 1, shown);
}
END_TEST

START_TEST(test_err_nonfinite)
{
  static const char *spellings[] = {"nan",  "NaN",      "NAN",       "-nan",  "nan(0x1)", "inf",
                                    "Inf",  "infinity", "+Infinity", "-inf",  "1e999",    "-1e999",
                                    "INF"};
  for (size_t k = 0; k < sizeof spellings / sizeof *spellings; k++) {
    char text[128], needle[64];
    int len = snprintf(text, sizeof text, "0 0 1\n1 %s 2\n", spellings[k]);
    snprintf(needle, sizeof needle, "non-finite value '%s'", spellings[k]);
    expect_error_at(spellings[k], text, (size_t)len, FROND_READ_XYF, 0, FROND_ERR_PARSE, 2,
                    needle);
    len = snprintf(text, sizeof text, "#\n0 0\n%s 1\n", spellings[k]);
    expect_error_at(spellings[k], text, (size_t)len, FROND_READ_XY, 0, FROND_ERR_PARSE, 3, needle);
  }
}
END_TEST

START_TEST(test_err_columns)
{
  EXPECT_ERROR("0 0 1\n1 1\n", FROND_READ_XYF, 0, FROND_ERR_PARSE, 2,
               "expected 3 columns (x y f), found 2");
  EXPECT_ERROR("# h\n0 0 1 2\n", FROND_READ_XYF, 0, FROND_ERR_PARSE, 2,
               "expected 3 columns (x y f), found 4");
  EXPECT_ERROR("0\n", FROND_READ_XY, 0, FROND_ERR_PARSE, 1, "expected 2 columns (x y), found 1");
  EXPECT_ERROR("0 0\n", FROND_READ_XYF_ANY, 0, FROND_ERR_PARSE, 1,
               "expected at least 3 columns (x y f ...), found 2");
}
END_TEST

START_TEST(test_err_ragged)
{
  EXPECT_ERROR("# x y f\n0 0 1\n1 1 2\n\n2 2 3 4\n", FROND_READ_XYF_ANY, 0, FROND_ERR_PARSE, 5,
               "ragged rows: 4 columns here, 3 on line 2");
  EXPECT_ERROR("0 0 1 2\n1 1 2\n", FROND_READ_XYF_ANY, 0, FROND_ERR_PARSE, 2,
               "ragged rows: 3 columns here, 4 on line 1");
}
END_TEST

START_TEST(test_err_duplicate)
{
  EXPECT_ERROR("# sites\n0 0 1\n1 0 2\n0.5 0.5 3\n0 1 4\n\n1 1 5\n0.25 0.75 6\n0.5 0.5 7\n",
               FROND_READ_XYF, 0, FROND_ERR_DUPLICATE, 0,
               "duplicate sites at lines 4 and 9: (0.5, 0.5)");
  /* The earliest repeat is reported; numbers are shown in their shortest exact form. */
  EXPECT_ERROR("0.1 0.2 1\n3 3 1\n4 4 1\n3 3 2\n0.1 0.2 2\n", FROND_READ_XYF_ANY, 0,
               FROND_ERR_DUPLICATE, 0, "duplicate sites at lines 2 and 4: (3, 3)");
  EXPECT_ERROR("0.1 0.2 1\n5 5 1\n0.1 0.2 2\n", FROND_READ_XYF, 0, FROND_ERR_DUPLICATE, 0,
               "duplicate sites at lines 1 and 3: (0.1, 0.2)");
}
END_TEST


/* frond_format_double: the shortest digits that read back exactly (200,000
 * random bit patterns, powers of ten, the extremes), no decimal
 * comma, nan and the infinities by name. */
START_TEST(test_format_double_round_trips)
{
  char s[FROND_DOUBLE_CHARS];
  unsigned long long x = 88172645463325252ULL;
  for (int i = 0; i < 200000; i++) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    double v;
    memcpy(&v, &x, sizeof v);
    if (!isfinite(v)) continue;
    size_t k = frond_format_double(s, v);
    ck_assert_uint_eq(k, strlen(s));
    ck_assert_uint_lt(k, FROND_DOUBLE_CHARS);
    REQUIRE(strtod(s, NULL) == v && !strchr(s, ','));
  }
  const double cases[] = {0.1, 0.30000000000000004, 1.0 / 3, 1e-300, 4.9e-324, 2.2250738585072014e-308,
                          1.7976931348623157e308, -0.0, 123456789012345680.0, 1e23, 5e-324};
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    frond_format_double(s, cases[i]);
    ck_assert_msg(strtod(s, NULL) == cases[i] && signbit(strtod(s, NULL)) == signbit(cases[i]),
                  "%.17g printed as %s", cases[i], s);
  }
  frond_format_double(s, 0.1);
  ck_assert_str_eq(s, "0.1");
  frond_format_double(s, 0.30000000000000004);
  ck_assert_str_eq(s, "0.30000000000000004");
  frond_format_double(s, NAN);
  ck_assert_str_eq(s, "nan");
  frond_format_double(s, -INFINITY);
  ck_assert_str_eq(s, "-inf");
}
END_TEST

static Suite *points_suite(void)
{
  Suite *s = suite_create("points");
  TCase *tc = tcase_create("create");
  tcase_add_test(tc, test_create_copies);
  tcase_add_test(tc, test_create_validation);
  tcase_add_test(tc, test_create_rejects_nonfinite);
  tcase_add_test(tc, test_destroy_null_safe);
  tcase_add_test(tc, test_find_duplicate_planted);
  tcase_add_test(tc, test_find_duplicate_none);
  tcase_add_test(tc, test_find_duplicate_hash_collision);
  suite_add_tcase(s, tc);

  tc = tcase_create("read");
  tcase_set_timeout(tc, 60);
  tcase_add_test(tc, test_read_spaces);
  tcase_add_test(tc, test_read_tabs);
  tcase_add_test(tc, test_read_commas);
  tcase_add_test(tc, test_read_mixed_separators);
  tcase_add_test(tc, test_read_comments_blank);
  tcase_add_test(tc, test_read_crlf);
  tcase_add_test(tc, test_read_scientific_plus);
  tcase_add_test(tc, test_read_rounding);
  tcase_add_test(tc, test_read_no_final_newline_and_bom);
  tcase_add_test(tc, test_read_xy_mode);
  tcase_add_test(tc, test_read_xyf_any);
  tcase_add_test(tc, test_read_merge_duplicates);
  tcase_add_test(tc, test_read_large_roundtrip);
  tcase_add_test(tc, test_read_stream);
  tcase_add_test(tc, test_read_invalid_args);
  suite_add_tcase(s, tc);

  tc = tcase_create("read-errors");
  tcase_set_timeout(tc, 60); /* 200,000 round trips: past Check's 4 s under ASan on a busy machine */
  tcase_add_test(tc, test_err_missing_file);
  tcase_add_test(tc, test_err_read_directory);
  tcase_add_test(tc, test_err_no_data);
  tcase_add_test(tc, test_err_long_line);
  tcase_add_test(tc, test_line_limit_boundary);
  tcase_add_test(tc, test_err_binary);
  tcase_add_test(tc, test_err_not_a_number);
  tcase_add_test(tc, test_err_nonfinite);
  tcase_add_test(tc, test_err_columns);
  tcase_add_test(tc, test_err_ragged);
  tcase_add_test(tc, test_err_duplicate);
  tcase_add_test(tc, test_format_double_round_trips);
  suite_add_tcase(s, tc);
  return s;
}

int main(void) { return test_run_suite(points_suite()); }
