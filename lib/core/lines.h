/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Buffered text lines and number tokens, shared by the point-file reader and
 * the scan reader.  Private to libfrond. */
#ifndef FROND_LINES_H
#define FROND_LINES_H

#include <stddef.h>
#include <stdio.h>

#include "frond/core.h"

typedef struct frond__lines {
  FILE *f;
  const char *name; /* for messages */
  frond_error *err;
  char *buf;        /* block + 1 bytes: room for a NUL after an unterminated last line */
  size_t block;     /* bytes read at a time; more than max_line + 2 */
  size_t max_line;  /* longest line the caller accepts */
  size_t start, end; /* the unread bytes are buf[start, end) */
  int eof;
  long long line;   /* number of the line last returned, 1-based */
  long long dropped; /* bytes of the stream before buf[0] */
} frond__lines;

/* The next line, without its '\n'.  Returns 1 with the line (only its first
 * part, longer than max_line, when it is too long: the caller reports it),
 * 0 at end of input, or an error status (a read error, named file:line). */
int frond__lines_next(frond__lines *r, char **line, size_t *len);

/* The complete lines buffered from the current position, for callers that
 * split lines themselves: [*p, *end), *end just past the last buffered
 * '\n'.  The caller consumes them by advancing r->start and counts r->line
 * itself.  Reads a block first when no complete line is buffered.  Returns
 * 1 with a span; 0 when the next line is not complete in the buffer (the
 * last line, without '\n', a line too long, or the end of input), which
 * frond__lines_next then returns; or an error status (a read error). */
int frond__lines_span(frond__lines *r, char **p, char **end);

/* Bytes of the stream consumed so far (before buf[start]). */
static inline long long frond__lines_offset(const frond__lines *r)
{
  return r->dropped + (long long)r->start;
}

/* Field separators: blanks, tabs, commas (and the other layout bytes). */
static inline int frond__is_sep(char c)
{
  return c == ' ' || c == ',' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

/* Control bytes mean the file is not text; \t \v \f \r are layout and allowed. */
static inline int frond__is_binary(unsigned char c)
{
  return (c < 0x20 && (c < '\t' || c > '\r')) || c == 0x7f;
}

/* The first binary byte of s[0, n), or NULL. */
const unsigned char *frond__find_binary(const unsigned char *s, size_t n);

/* The number in token t (tlen bytes, NUL-terminated at t[tlen]): the
 * correctly rounded decimal fast path, else strtod (hex floats refused).
 * FROND_ERR_PARSE names r's file and line: "not a number: 'tok'" or
 * "non-finite WHAT 'tok'". */
frond_status frond__lines_number(const frond__lines *r, const char *t, size_t tlen,
                                 const char *what, double *v);

#endif
