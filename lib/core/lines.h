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
} frond__lines;

/* The next line, without its '\n'.  Returns 1 with the line (only its first
 * part, longer than max_line, when it is too long: the caller reports it),
 * 0 at end of input, or an error status (a read error, named file:line). */
int frond__lines_next(frond__lines *r, char **line, size_t *len);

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
