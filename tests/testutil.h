/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Shared helpers for frond's Check suites. */
#ifndef FROND_TESTUTIL_H
#define FROND_TESTUTIL_H

#include <check.h>

#include "frond.h"

/* Check's assertions report every pass to the parent process (a write per
 * call), which would dominate loops of millions of checks: inside loops,
 * test and only call into Check on failure. */
#define REQUIRE(e)                                                                                \
  do {                                                                                            \
    if (!(e)) ck_abort_msg("line %d: %s", __LINE__, #e);                                          \
  } while (0)
#define REQUIRE_EQ(a, b)                                                                          \
  do {                                                                                            \
    long long a_ = (a), b_ = (b);                                                                 \
    if (a_ != b_) ck_abort_msg("line %d: %s == %s (%lld, %lld)", __LINE__, #a, #b, a_, b_);      \
  } while (0)

/* Exit status that automake reads as "skipped". */
#define TEST_SKIP 77

/* The shared data folder (FROND_DATA, else ../shared/data beside the source
 * tree), or NULL when it is absent. */
const char *test_data_dir(void);

/* Path of a file in the shared data folder, in buf; NULL when absent. */
const char *test_data_path(char *buf, size_t size, const char *relative);

/* Test function k (1..10) of Renka & Brown's TOMS 792 suite at (x, y). */
double test_function(int k, double x, double y);

/* Deterministic uniform numbers in [0, 1): a 64-bit LCG step. */
double test_uniform(unsigned long long *state);

/* n pseudo-random sites in [0,1]^2 (xy interleaved, caller frees). */
double *test_random_sites(frond_index n, unsigned long long seed);

/* Run a suite, print Check's summary, return the process exit status. */
int test_run_suite(Suite *s);

/* Write text to a fresh temporary file; returns its path in buf. */
const char *test_write_temp(char *buf, size_t size, const char *text, size_t len);

#endif
