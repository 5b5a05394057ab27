/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Decimal output: the shortest digits (15 to 17 significant) that read
 * back as the same double, without snprintf's cost, for the surface
 * writers and every number frond prints. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "decimal.h"
#include "frond/core.h"

size_t frond__put_uint(char *s, uint64_t d)
{
  static const char pairs[] = "00010203040506070809101112131415161718192021222324252627282930313233"
                              "34353637383940414243444546474849505152535455565758596061626364656667"
                              "6869707172737475767778798081828384858687888990919293949596979899";
  char t[20];
  size_t k = 20;
  for (; d >= 100; d /= 100) {
    k -= 2;
    memcpy(t + k, pairs + 2 * (d % 100), 2);
  }
  if (d >= 10) {
    k -= 2;
    memcpy(t + k, pairs + 2 * d, 2);
  } else {
    t[--k] = (char)('0' + d);
  }
  memcpy(s, t + k, 20 - k);
  return 20 - k;
}

/* ---- shortest-round-trip-ish decimal output ------------------------------------------------
 *
 * snprintf("%.17g") costs about 300 ns, most of the time of a large .vtu.
 * Here x = v / 10^q, a number of 17 digits before the point, comes from one
 * long double scaling (with x86's 64-bit significand the error is below 0.04
 * units of the last digit), and its 15-, 16- and 17-digit roundings are
 * candidates in that order.  A candidate reads back as v when it lies within
 * half the gap to the neighbouring doubles, which x tells well enough to skip
 * the hopeless ones; the first of the others that frond__parse_decimal
 * (correctly rounded) reads back as v is printed.  So the output always reads
 * back exactly, even where long double is no wider than double (or valgrind
 * makes it so), and is almost always the shortest.  Magnitudes outside
 * [1e-100, 1e100], and the rare value no candidate fits, go to snprintf. */

static const long double pow10_ld[28] = {
  1e0L,  1e1L,  1e2L,  1e3L,  1e4L,  1e5L,  1e6L,  1e7L,  1e8L,  1e9L,  1e10L, 1e11L, 1e12L, 1e13L,
  1e14L, 1e15L, 1e16L, 1e17L, 1e18L, 1e19L, 1e20L, 1e21L, 1e22L, 1e23L, 1e24L, 1e25L, 1e26L, 1e27L,
};

static long double scaled(double a, int p) /* a * 10^p */
{
  long double x = a;
  for (; p > 27; p -= 27) x *= pow10_ld[27];
  for (; p < -27; p += 27) x /= pow10_ld[27];
  return p >= 0 ? x * pow10_ld[p] : x / pow10_ld[-p];
}

static int reads_back(uint64_t d, int q, double v) /* d * 10^q */
{
  char s[32];
  size_t k = frond__put_uint(s, d);
  s[k++] = 'e';
  if (q < 0) s[k++] = '-';
  k += frond__put_uint(s + k, (uint64_t)(q < 0 ? -q : q));
  double w;
  return frond__parse_decimal(s, s + k, &w) && w == v;
}

/* The rare magnitudes outside the fast path. */
static size_t slow_shortest(char *s, double a)
{
  int len = 0;
  for (int prec = 15; prec <= 17; prec++) {
    len = snprintf(s, 32, "%.*g", prec, a);
    if (strtod(s, NULL) == a) break;
  }
  /* The caller's locale may use a decimal comma; data files never do. */
  for (int i = 0; i < len; i++)
    if (s[i] == ',') s[i] = '.';
  return (size_t)len;
}

size_t frond__format_shortest(char *s, double v)
{
  if (isnan(v)) return memcpy(s, "nan", 3), 3;
  size_t k = 0;
  if (signbit(v)) s[k++] = '-';
  double a = fabs(v);
  if (isinf(a)) return memcpy(s + k, "inf", 3), k + 3;
  if (a < 9007199254740992.0 && a == floor(a)) return k + frond__put_uint(s + k, (uint64_t)a);
  if (!(a >= 1e-100 && a <= 1e100)) return k + slow_shortest(s + k, a);

  int e2;
  double m = frexp(a, &e2);
  int q = (int)floor((e2 - 1) * 0.30102999566398120) - 16; /* floor(log10 a) - 16, or one less */
  long double x = scaled(a, -q);
  if (x >= 1e17L) x = scaled(a, -++q);
  long double half_above = x / a * ldexp(1.0, e2 - 54);            /* half an ulp, in units */
  long double half_below = m == 0.5 ? half_above / 2 : half_above; /* below a power of two */
  uint64_t d17 = (uint64_t)llrintl(x);
  const uint64_t cand[5] = {(d17 + 50) / 100, (d17 + 5) / 10, d17, d17 + 1, d17 - 1};
  const int shift[5] = {2, 1, 0, 0, 0};
  uint64_t d = 0;
  for (int i = 0; i < 5 && d == 0; i++) {
    long double diff = (long double)(int64_t)cand[i] * pow10_ld[shift[i]] - x;
    long double half = diff < 0 ? half_below : half_above;
    if (i < 2 && (diff < 0 ? -diff : diff) > half + 0.04L) continue;
    if (reads_back(cand[i], q + shift[i], a)) d = cand[i], q += shift[i];
  }
  if (d == 0) return k + slow_shortest(s + k, a);
  while (d % 10 == 0) d /= 10, q++;

  char dig[20];
  int len = (int)frond__put_uint(dig, d), e10 = q + len - 1; /* v = d.ddd * 10^e10 */
  if (e10 < -5 || e10 >= 17) {
    s[k++] = dig[0];
    if (len > 1) {
      s[k++] = '.';
      memcpy(s + k, dig + 1, (size_t)len - 1);
      k += (size_t)len - 1;
    }
    s[k++] = 'e';
    if (e10 < 0) s[k++] = '-';
    return k + frond__put_uint(s + k, (uint64_t)(e10 < 0 ? -e10 : e10));
  }
  if (q >= 0) { /* an integer of 2^53 or more */
    memcpy(s + k, dig, (size_t)len);
    memset(s + k + len, '0', (size_t)q);
    return k + (size_t)len + (size_t)q;
  }
  if (e10 >= 0) {
    memcpy(s + k, dig, (size_t)e10 + 1);
    k += (size_t)e10 + 1;
    s[k++] = '.';
    memcpy(s + k, dig + e10 + 1, (size_t)(len - e10 - 1));
    return k + (size_t)(len - e10 - 1);
  }
  s[k++] = '0';
  s[k++] = '.';
  memset(s + k, '0', (size_t)(-e10 - 1));
  k += (size_t)(-e10 - 1);
  memcpy(s + k, dig, (size_t)len);
  return k + (size_t)len;
}

size_t frond_format_double(char *buf, double v)
{
  size_t k = frond__format_shortest(buf, v);
  buf[k] = '\0';
  return k;
}
