/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Order statistics for the robust tests (medians, MADs, percentiles). */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <errno.h>
#include <math.h>
#include <stdlib.h>

#include "internal.h"

/* Hoare's selection: expected linear time, partial reordering of a. */
double frond__nth(double *a, frond_index n, frond_index k)
{
  frond_index lo = 0, hi = n - 1;
  while (lo < hi) {
    double pivot = a[lo + (hi - lo) / 2];
    frond_index i = lo, j = hi;
    while (i <= j) {
      while (a[i] < pivot) i++;
      while (a[j] > pivot) j--;
      if (i <= j) {
        double t = a[i];
        a[i] = a[j];
        a[j] = t;
        i++;
        j--;
      }
    }
    if (k <= j) hi = j;
    else if (k >= i) lo = i;
    else break;
  }
  return a[k];
}

double frond__median(double *a, frond_index n)
{
  if (n <= 0) return 0.0 / 0.0;
  double hi = frond__nth(a, n, n / 2);
  if (n % 2) return hi;
  /* the largest of the lower half, which selection left below index n/2 */
  double lo = a[0];
  for (frond_index i = 1; i < n / 2; i++)
    if (a[i] > lo) lo = a[i];
  return 0.5 * (lo + hi);
}

int frond__parse_double(const char *s, double *v)
{
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  return s[0] != '\0' && *end == '\0' && errno == 0 && isfinite(*v);
}

int frond__parse_int(const char *s, int *v)
{
  char *end;
  errno = 0;
  long l = strtol(s, &end, 10);
  if (s[0] == '\0' || *end != '\0' || errno != 0 || l < -1000000000L || l > 1000000000L)
    return 0;
  *v = (int)l;
  return 1;
}
