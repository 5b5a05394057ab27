/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The text reader's two ways (the fast one for plain rows, the careful one
 * for the rest) give strtod's values to the bit, wherever the blocks end,
 * and the batch reader (lib/core/reader.h) gives the whole-file reader's
 * rows and messages. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "core/reader.h"
#include "testutil.h"

static unsigned long long rng = 12345;
static unsigned pick(unsigned n) { return (unsigned)(test_uniform(&rng) * n); }

/* A number token of a random form; its value by strtod. */
static size_t token(char *t, double *v)
{
  size_t k = 0;
  unsigned form = pick(8);
  if (pick(4) == 0) t[k++] = "+-"[pick(2)];
  if (form == 0) { /* more digits than the fast path takes */
    for (int i = 0; i < 22; i++) t[k++] = (char)('0' + pick(10));
  } else if (form == 1) { /* exponents outside its table, subnormals */
    k += (size_t)sprintf(t + k, "%u.%ue-%u", 1 + pick(9), pick(1000), 300 + pick(23));
  } else if (form == 2) {
    k += (size_t)sprintf(t + k, "%ue%u", pick(100), 200 + pick(100));
  } else if (form == 3) {
    k += (size_t)sprintf(t + k, ".%05u", pick(100000));
  } else if (form == 4) {
    k += (size_t)sprintf(t + k, "%u.", pick(1000));
  } else { /* the usual: shortest round-trip digits */
    char s[FROND_DOUBLE_CHARS];
    size_t n = frond_format_double(s, test_uniform(&rng) * pow(10, (int)pick(30) - 15));
    memcpy(t + k, s, n);
    k += n;
  }
  t[k] = '\0';
  *v = strtod(t, NULL);
  return k;
}

/* rows lines of x y in random layouts, with comments, blank and CRLF lines
 * and, when long_lines, lines near the 4096-byte limit; values in want. */
static size_t make_file(char *text, size_t cap, int rows, double *want, int long_lines)
{
  size_t k = 0;
  const char *seps[] = {" ", "\t", ",", ", ", "  \t ", " ,"};
  for (int i = 0; i < rows; i++) {
    if (pick(10) == 0) k += (size_t)sprintf(text + k, "# comment %d\n", i);
    if (pick(20) == 0) k += (size_t)sprintf(text + k, pick(2) ? "\n" : " \t\r\n");
    if (pick(5) == 0) text[k++] = ' ';
    k += token(text + k, &want[2 * i]);
    const char *sep = seps[pick(6)];
    if (long_lines && pick(3) == 0) {
      size_t pad = 3000 + pick(1000);
      memset(text + k, ' ', pad);
      k += pad;
    } else {
      k += (size_t)sprintf(text + k, "%s", sep);
    }
    k += token(text + k, &want[2 * i + 1]);
    if (pick(8) == 0) k += (size_t)sprintf(text + k, " # trailing");
    else if (pick(6) == 0) text[k++] = ' ';
    k += (size_t)sprintf(text + k, pick(4) == 0 ? "\r\n" : "\n");
    ck_assert(k < cap - 8200);
  }
  return k;
}

START_TEST(test_values_exact)
{
  for (int long_lines = 0; long_lines < 2; long_lines++) {
    int rows = long_lines ? 1500 : 40000;
    size_t cap = long_lines ? 8u << 20 : 4u << 20;
    char *text = malloc(cap), path[256];
    double *want = malloc(sizeof *want * 2 * (size_t)rows);
    size_t len = make_file(text, cap, rows, want, long_lines);
    ck_assert_ptr_nonnull(test_write_temp(path, sizeof path, text, len));
    frond_points *p = NULL;
    frond_error err;
    ck_assert_msg(frond_points_read(&p, path, FROND_READ_XY, 0, &err) == FROND_OK, "%s",
                  err.message);
    ck_assert_int_eq(frond_points_count(p), rows);
    const double *xy = frond_points_xy(p);
    for (int i = 0; i < 2 * rows; i++)
      if (memcmp(&xy[i], &want[i], sizeof(double)) != 0)
        ck_abort_msg("number %d: %.17g, strtod %.17g", i, xy[i], want[i]);

    /* in batches: the same rows */
    FILE *f = fopen(path, "rb");
    frond__text_rows *t = NULL;
    ck_assert_int_eq(frond__text_rows_open(&t, f, path, FROND_READ_XY, &err), FROND_OK);
    ck_assert_int_eq(frond__text_rows_columns(t), 2);
    double *rowsbuf = malloc(sizeof *rowsbuf * 2 * 997);
    frond_index total = 0, got;
    do {
      ck_assert_int_eq(frond__text_rows_next(t, 997, rowsbuf, &got, &err), FROND_OK);
      ck_assert(got == 997 || total + got == rows);
      ck_assert(memcmp(rowsbuf, xy + 2 * total, sizeof(double) * 2 * (size_t)got) == 0);
      total += got;
    } while (got > 0);
    ck_assert_int_eq(total, rows);
    ck_assert_int_eq(frond__text_rows_offset(t), (long long)len);
    frond__text_rows_close(&t);
    ck_assert_ptr_null(t);
    fclose(f);
    remove(path);
    free(rowsbuf);
    frond_points_destroy(&p);
    free(want);
    free(text);
  }
}
END_TEST

/* Read path in batches of `batch` rows until an error: its message. */
static frond_status batches_until_error(const char *path, frond_read_mode mode, int batch,
                                        frond_index *before, frond_error *err)
{
  FILE *f = fopen(path, "rb");
  frond__text_rows *t = NULL;
  ck_assert_int_eq(frond__text_rows_open(&t, f, path, mode, err), FROND_OK);
  double rows[3 * 64];
  frond_index got = 0;
  frond_status st;
  *before = 0;
  while ((st = frond__text_rows_next(t, batch, rows, &got, err)) == FROND_OK && got > 0)
    *before += got;
  ck_assert_int_eq(got, 0);
  if (st) { /* and again */
    frond_error again;
    ck_assert_int_eq(frond__text_rows_next(t, batch, rows, &got, &again), st);
  }
  frond__text_rows_close(&t);
  fclose(f);
  return st;
}

START_TEST(test_batch_errors)
{
  char text[65536], path[256], want[512];
  size_t k = 0;
  for (int i = 1; i <= 1499; i++) k += (size_t)sprintf(text + k, "%d.5 %d\n", i, i);
  k += (size_t)sprintf(text + k, "1 x\n2 2\n");
  ck_assert_ptr_nonnull(test_write_temp(path, sizeof path, text, k));
  frond_error err;
  frond_index before;
  ck_assert_int_eq(batches_until_error(path, FROND_READ_XY, 64, &before, &err), FROND_ERR_PARSE);
  snprintf(want, sizeof want, "%s:1500: not a number: 'x'", path);
  ck_assert_str_eq(err.message, want);
  ck_assert_int_eq(before, 1472); /* the batches before the one holding line 1500 */
  remove(path);

  k = (size_t)sprintf(text, "1 2\n3 4 5\n");
  ck_assert_ptr_nonnull(test_write_temp(path, sizeof path, text, k));
  ck_assert_int_eq(batches_until_error(path, FROND_READ_XY, 64, &before, &err), FROND_ERR_PARSE);
  snprintf(want, sizeof want, "%s:2: expected 2 columns (x y), found 3", path);
  ck_assert_str_eq(err.message, want);
  remove(path);

  k = (size_t)sprintf(text, "# nothing\n\n  \n");
  ck_assert_ptr_nonnull(test_write_temp(path, sizeof path, text, k));
  ck_assert_int_eq(batches_until_error(path, FROND_READ_XY, 64, &before, &err), FROND_ERR_PARSE);
  snprintf(want, sizeof want, "%s: no data points", path);
  ck_assert_str_eq(err.message, want);
  remove(path);

  k = (size_t)sprintf(text, "1 2 3\n4 5 nan\n");
  ck_assert_ptr_nonnull(test_write_temp(path, sizeof path, text, k));
  ck_assert_int_eq(batches_until_error(path, FROND_READ_XYF, 1, &before, &err), FROND_ERR_PARSE);
  snprintf(want, sizeof want, "%s:2: non-finite value 'nan'", path);
  ck_assert_str_eq(err.message, want);
  ck_assert_int_eq(before, 1);
  remove(path);

  /* an unterminated last line, a BOM, and a NUL byte after good rows */
  memcpy(text, "\xef\xbb\xbf" "1 2\n3 4", 10);
  ck_assert_ptr_nonnull(test_write_temp(path, sizeof path, text, 10));
  ck_assert_int_eq(batches_until_error(path, FROND_READ_XY, 64, &before, &err), FROND_OK);
  ck_assert_int_eq(before, 2);
  remove(path);
  memcpy(text, "1 2\n3 4\n5\0 6\n", 13);
  ck_assert_ptr_nonnull(test_write_temp(path, sizeof path, text, 13));
  ck_assert_int_eq(batches_until_error(path, FROND_READ_XY, 64, &before, &err), FROND_ERR_PARSE);
  snprintf(want, sizeof want, "%s:3: binary data (byte 0x00)", path);
  ck_assert_str_eq(err.message, want);
  remove(path);
}
END_TEST

START_TEST(test_batch_invalid)
{
  frond__text_rows *t = NULL;
  frond_error err;
  ck_assert_int_eq(frond__text_rows_open(&t, NULL, "q", FROND_READ_XY, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond__text_rows_open(&t, stdin, "q", FROND_READ_XYF_ANY, &err),
                   FROND_ERR_INVALID);
  ck_assert_ptr_null(t);
  frond_index got = 3;
  double v[2];
  ck_assert_int_eq(frond__text_rows_next(NULL, 1, v, &got, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(got, 0);
  frond__text_rows_close(&t);
  frond__text_rows_close(NULL);
}
END_TEST

/* Sites that coincide only by hash would be a false alarm; sites that do
 * coincide among many must be found.  (frond_points_find_duplicate's quick
 * test, then the grouping.) */
START_TEST(test_duplicates_large)
{
  enum { N = 300000 };
  double *xy = test_random_sites(N, 3);
  frond_points *p = NULL;
  frond_error err;
  frond_index a, b;
  ck_assert_int_eq(frond_points_create(&p, N, 0, xy, NULL, &err), FROND_OK);
  ck_assert_int_eq(frond_points_find_duplicate(p, &a, &b, &err), FROND_OK);
  frond_points_destroy(&p);
  xy[2 * 250000] = xy[2 * 1234];
  xy[2 * 250000 + 1] = xy[2 * 1234 + 1];
  ck_assert_int_eq(frond_points_create(&p, N, 0, xy, NULL, &err), FROND_OK);
  ck_assert_int_eq(frond_points_find_duplicate(p, &a, &b, &err), FROND_ERR_DUPLICATE);
  ck_assert_int_eq(a, 1234);
  ck_assert_int_eq(b, 250000);
  frond_points_destroy(&p);
  xy[2 * 250000] = -0.0 * xy[2 * 1234]; /* -0 and 0 are one site */
  xy[2 * 1234] = 0.0;
  ck_assert_int_eq(frond_points_create(&p, N, 0, xy, NULL, &err), FROND_OK);
  ck_assert_int_eq(frond_points_find_duplicate(p, &a, &b, &err), FROND_ERR_DUPLICATE);
  frond_points_destroy(&p);
  free(xy);
}
END_TEST

static Suite *reader_suite(void)
{
  Suite *s = suite_create("reader");
  TCase *tc = tcase_create("reader");
  tcase_set_timeout(tc, 60);
  tcase_add_test(tc, test_values_exact);
  tcase_add_test(tc, test_batch_errors);
  tcase_add_test(tc, test_batch_invalid);
  tcase_add_test(tc, test_duplicates_large);
  suite_add_tcase(s, tc);
  return s;
}

int main(void) { return test_run_suite(reader_suite()); }
