/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The version three ways: the library's frond_version(), the header's
 * FROND_VERSION macros and configure's PACKAGE_VERSION (config.h, from
 * AC_INIT) are one "MAJOR.MINOR.PATCH". */
#include <stdio.h>
#include <string.h>

#include "config.h"
#include "testutil.h"

START_TEST(test_library_is_package)
{
  ck_assert_ptr_nonnull(frond_version());
  ck_assert_str_eq(frond_version(), PACKAGE_VERSION);
}
END_TEST

START_TEST(test_header_is_package)
{
  ck_assert_str_eq(FROND_VERSION, PACKAGE_VERSION);
  char parts[64];
  snprintf(parts, sizeof parts, "%d.%d.%d", FROND_VERSION_MAJOR, FROND_VERSION_MINOR,
           FROND_VERSION_PATCH);
  ck_assert_str_eq(parts, FROND_VERSION);
  ck_assert_int_ge(FROND_VERSION_MAJOR, 0);
  ck_assert_int_ge(FROND_VERSION_MINOR, 0);
  ck_assert_int_ge(FROND_VERSION_PATCH, 0);
}
END_TEST

/* The macros are integer constants that #if can compare. */
#if !FROND_VERSION_AT_LEAST(FROND_VERSION_MAJOR, FROND_VERSION_MINOR, FROND_VERSION_PATCH)
#error "FROND_VERSION_AT_LEAST is false for the version itself"
#endif

START_TEST(test_at_least)
{
  const int M = FROND_VERSION_MAJOR, m = FROND_VERSION_MINOR, p = FROND_VERSION_PATCH;
  ck_assert(FROND_VERSION_AT_LEAST(M, m, p));
  ck_assert(FROND_VERSION_AT_LEAST(0, 0, 0));
  ck_assert(!FROND_VERSION_AT_LEAST(M, m, p + 1));
  ck_assert(!FROND_VERSION_AT_LEAST(M, m + 1, 0));
  ck_assert(!FROND_VERSION_AT_LEAST(M + 1, 0, 0));
  if (p > 0) ck_assert(FROND_VERSION_AT_LEAST(M, m, p - 1));
  if (m > 0) ck_assert(FROND_VERSION_AT_LEAST(M, m - 1, p + 100));
  if (M > 0) ck_assert(FROND_VERSION_AT_LEAST(M - 1, m + 100, p + 100));
}
END_TEST

static Suite *version_suite(void)
{
  Suite *s = suite_create("version");
  TCase *tc = tcase_create("version");
  tcase_add_test(tc, test_library_is_package);
  tcase_add_test(tc, test_header_is_package);
  tcase_add_test(tc, test_at_least);
  suite_add_tcase(s, tc);
  return s;
}

int main(void) { return test_run_suite(version_suite()); }
