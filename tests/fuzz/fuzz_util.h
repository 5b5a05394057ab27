/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Helpers shared by the libFuzzer targets: the input as a stream or as a
 * byte supply, and the checks that make libFuzzer report a broken promise.
 * Test code: it prints and aborts, which the library never does. */
#ifndef FROND_FUZZ_UTIL_H
#define FROND_FUZZ_UTIL_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <frond.h>

/* abort() is what libFuzzer turns into a report with the input saved. */
#define FUZZ_REQUIRE(cond, ...)                                                                   \
  do {                                                                                            \
    if (!(cond)) {                                                                                \
      fprintf(stderr, "fuzz invariant failed at %s:%d: %s\n  ", __FILE__, __LINE__, #cond);      \
      fprintf(stderr, __VA_ARGS__);                                                               \
      fputc('\n', stderr);                                                                        \
      abort();                                                                                    \
    }                                                                                             \
  } while (0)

/* The bytes as a read-only stream.  fmemopen refuses an empty buffer on some
 * C libraries, and an empty file is an input worth reading. */
static inline FILE *fuzz_stream(const uint8_t *data, size_t size)
{
  FILE *f = size ? fmemopen((void *)data, size, "rb") : fopen("/dev/null", "rb");
  FUZZ_REQUIRE(f != NULL, "cannot open the input as a stream");
  return f;
}

/* A refusal must say why in one line that names the input. */
static inline void fuzz_check_refusal(frond_status st, const char *message, const char *name)
{
  FUZZ_REQUIRE(st < 0, "not a refusal: status %d", (int)st);
  FUZZ_REQUIRE(message && message[0], "status %d (%s) without a message", (int)st,
               frond_strerror(st));
  FUZZ_REQUIRE(!strchr(message, '\n'), "a message of more than one line: '%s'", message);
  if (name) FUZZ_REQUIRE(strstr(message, name) != NULL, "the message does not name %s: '%s'", name, message);
}

/* The input consumed a byte at a time; 0 once it runs out, so that every
 * prefix decodes to something. */
typedef struct fuzz_bytes {
  const uint8_t *p;
  size_t n;
} fuzz_bytes;

static inline unsigned fuzz_byte(fuzz_bytes *b)
{
  if (!b->n) return 0;
  b->n--;
  return *b->p++;
}

static inline unsigned fuzz_u16(fuzz_bytes *b)
{
  unsigned lo = fuzz_byte(b);
  return lo | fuzz_byte(b) << 8;
}

/* What a point read in mode promises: at least one site, the mode's value
 * columns, every number finite. */
static inline void fuzz_check_points(const frond_points *p, frond_read_mode mode)
{
  FUZZ_REQUIRE(p != NULL, "no point set after FROND_OK");
  frond_index n = frond_points_count(p);
  int nv = frond_points_nvalues(p);
  FUZZ_REQUIRE(n >= 1, "%lld points", (long long)n);
  FUZZ_REQUIRE(mode == FROND_READ_XY ? nv == 0 : mode == FROND_READ_XYF ? nv == 1 : nv >= 1,
               "mode %d gave %d value columns", (int)mode, nv);
  const double *xy = frond_points_xy(p), *v = frond_points_values(p);
  for (frond_index i = 0; i < 2 * n; i++)
    FUZZ_REQUIRE(isfinite(xy[i]), "coordinate %lld", (long long)i);
  for (frond_index i = 0; i < n * nv; i++) FUZZ_REQUIRE(isfinite(v[i]), "value %lld", (long long)i);
}

#endif
