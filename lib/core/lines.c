/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Buffered text lines and number tokens for the readers. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "decimal.h"
#include "internal.h"
#include "lines.h"

/* Longest token quoted in a message, so that a garbage line cannot crowd the
 * file name and line number out of the fixed-size message. */
#define TOKEN_SHOW 40

/* Keep the unread bytes, moved to the front, and read up to a block. */
static frond_status refill(frond__lines *r)
{
  size_t avail = r->end - r->start;
  memmove(r->buf, r->buf + r->start, avail);
  r->dropped += (long long)r->start;
  r->start = 0;
  r->end = avail;
  size_t want = r->block - avail, got = fread(r->buf + avail, 1, want, r->f);
  r->end += got;
  if (got < want) {
    if (ferror(r->f)) {
      int e = errno;
      return frond__fail(r->err, FROND_ERR_IO, "%s:%lld: read error: %s", r->name, r->line + 1,
                         e ? FROND__STRERROR(e) : "unknown error");
    }
    r->eof = 1;
  }
  return FROND_OK;
}

int frond__lines_next(frond__lines *r, char **line, size_t *len)
{
  for (;;) {
    char *s = r->buf + r->start;
    size_t avail = r->end - r->start;
    char *nl = avail ? memchr(s, '\n', avail) : NULL;
    /* a line, the last one, or one too long even if the next byte ended it
     * (then stop instead of buffering the rest) */
    if (nl || r->eof || avail >= r->max_line + 2) {
      if (!nl && avail == 0) return 0;
      *line = s;
      *len = nl ? (size_t)(nl - s) : avail;
      r->start += nl ? *len + 1 : avail;
      r->line++;
      return 1;
    }
    frond_status st = refill(r);
    if (st) return st;
  }
}

int frond__lines_span(frond__lines *r, char **p, char **end)
{
  for (;;) {
    char *s = r->buf + r->start, *e = r->buf + r->end;
    while (e > s && e[-1] != '\n') e--; /* the unfinished last line: short, as a rule */
    if (e > s) {
      *p = s;
      *end = e;
      return 1;
    }
    if (r->eof || r->end - r->start >= r->max_line + 2) return 0;
    frond_status st = refill(r);
    if (st) return st;
  }
}

/* Eight bytes at a time: a word with no byte below 0x20 and none equal to
 * 0x7f is plain text, which is nearly every word of a data file; only the
 * others (tabs, say) are looked at bytewise. */
const unsigned char *frond__find_binary(const unsigned char *s, size_t n)
{
  const uint64_t ones = UINT64_C(0x0101010101010101), highs = UINT64_C(0x8080808080808080);
  size_t k = 0;
  for (; k + 8 <= n; k += 8) {
    uint64_t v, d;
    memcpy(&v, s + k, sizeof v);
    d = v ^ (0x7f * ones);
    /* Exact tests for "some byte < 0x20" and "some byte == 0x7f" (Mycroft). */
    if ((((v - 0x20 * ones) & ~v) | ((d - ones) & ~d)) & highs)
      for (size_t j = k; j < k + 8; j++)
        if (frond__is_binary(s[j])) return s + j;
  }
  for (; k < n; k++)
    if (frond__is_binary(s[k])) return s + k;
  return NULL;
}

frond_status frond__lines_number(const frond__lines *r, const char *t, size_t tlen,
                                 const char *what, double *v)
{
  if (frond__parse_decimal(t, t + tlen, v)) return FROND_OK;
  const char *q = t + (*t == '+' || *t == '-');
  char *endp = NULL;
  /* strtod accepts C99 hex floats; a data file holding one is more likely garbage. */
  int hex = q[0] == '0' && (q[1] == 'x' || q[1] == 'X');
  if (!hex) *v = strtod(t, &endp);
  int shown = tlen > TOKEN_SHOW ? TOKEN_SHOW : (int)tlen;
  const char *more = tlen > TOKEN_SHOW ? "..." : "";
  if (hex || endp != t + tlen)
    return frond__fail(r->err, FROND_ERR_PARSE, "%s:%lld: not a number: '%.*s%s'", r->name,
                       r->line, shown, t, more);
  if (!isfinite(*v))
    return frond__fail(r->err, FROND_ERR_PARSE, "%s:%lld: non-finite %s '%.*s%s'", r->name,
                       r->line, what, shown, t, more);
  return FROND_OK;
}
