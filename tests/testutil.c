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

double test_function(int k, double x, double y)
{
  switch (k) {
  case 1:
    return 0.75 * exp(-(pow(9 * x - 2, 2) + pow(9 * y - 2, 2)) / 4) +
           0.75 * exp(-pow(9 * x + 1, 2) / 49 - (9 * y + 1) / 10) +
           0.5 * exp(-(pow(9 * x - 7, 2) + pow(9 * y - 3, 2)) / 4) -
           0.2 * exp(-pow(9 * x - 4, 2) - pow(9 * y - 7, 2));
  case 2: return (tanh(9 * (y - x)) + 1) / 9;
  case 3: return (1.25 + cos(5.4 * y)) / (6 + 6 * pow(3 * x - 1, 2));
  case 4: return exp(-5.0625 * (pow(x - .5, 2) + pow(y - .5, 2))) / 3;
  case 5: return exp(-20.25 * (pow(x - .5, 2) + pow(y - .5, 2))) / 3;
  case 6: return sqrt(64 - 81 * (pow(x - .5, 2) + pow(y - .5, 2))) / 9 - 0.5;
  case 7: return 2 * cos(10 * x) * sin(10 * y) + sin(10 * x * y);
  case 8: {
    double t1 = exp(-pow(5 - 10 * x, 2) / 2), t2 = exp(-pow(5 - 10 * y, 2) / 2);
    return t1 + 0.75 * t2 * (1 + t1);
  }
  case 9: {
    double t1 = exp((10 - 20 * x) / 3), t2 = exp((10 - 20 * y) / 3);
    double t3 = 1 / (1 + t1), t4 = 1 / (1 + t2);
    return pow(pow(20.0 / 3, 3) * t1 * t2, 2) * pow(t3 * t4, 5) * (t1 - 2 * t3) * (t2 - 2 * t4);
  }
  case 10: {
    double r = sqrt(pow(80 * x - 40, 2) + pow(90 * y - 45, 2));
    return exp(-0.04 * r) * cos(0.15 * r);
  }
  }
  return NAN;
}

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
