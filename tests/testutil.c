/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

const char *test_data_dir(void)
{
  static char buf[4096]; /* test-program state, not library state */
  struct stat st;
  const char *env = getenv("FROND_DATA");
  if (env && *env) {
    snprintf(buf, sizeof buf, "%s", env);
  } else {
    const char *src = getenv("FROND_SRCDIR");
    snprintf(buf, sizeof buf, "%s/../shared/data", src && *src ? src : ".");
  }
  if (stat(buf, &st) != 0 || !S_ISDIR(st.st_mode)) return NULL;
  return buf;
}

const char *test_data_path(char *buf, size_t size, const char *relative)
{
  const char *dir = test_data_dir();
  struct stat st;
  if (!dir) return NULL;
  snprintf(buf, size, "%s/%s", dir, relative);
  if (stat(buf, &st) != 0) return NULL;
  return buf;
}

double test_function(int k, double x, double y) { return frond_test_function(k, x, y); }

double test_uniform(unsigned long long *state)
{
  *state = *state * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*state >> 11) / 9007199254740992.0;
}

double *test_random_sites(frond_index n, unsigned long long seed)
{
  double *xy = malloc(sizeof(double) * 2 * (size_t)n);
  unsigned long long s = seed * 2654435761ULL + 1;
  for (frond_index i = 0; i < 2 * n; i++) xy[i] = test_uniform(&s);
  return xy;
}

int test_run_suite(Suite *s)
{
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  int failed = srunner_ntests_failed(sr);
  srunner_free(sr);
  return failed == 0 ? 0 : 1;
}

const char *test_write_temp(char *buf, size_t size, const char *text, size_t len)
{
  snprintf(buf, size, "/tmp/frond-test-XXXXXX");
  int fd = mkstemp(buf);
  if (fd < 0) return NULL;
  FILE *f = fdopen(fd, "wb");
  if (!f) return NULL;
  fwrite(text, 1, len, f);
  fclose(f);
  return buf;
}
