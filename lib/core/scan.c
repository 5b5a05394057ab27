/* Scan reader: dispatch on the PLY magic line, and the x y z text reader. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "decimal.h"
#include "frond/scan.h"
#include "internal.h"
#include "ply.h"


/* Extra columns are ignored, so lines may be long; a block holds the longest
 * accepted line plus its "\r\n". */
#define SCAN_LINE_MAX 65536
#define SCAN_BLOCK (4 * SCAN_LINE_MAX)
#define TOKEN_SHOW 40

typedef struct text_in {
  FILE *f;
  const char *name;
  frond_error *err;
  char *buf; /* SCAN_BLOCK + 1: room for a NUL after an unterminated last line */
  size_t start, end;
  int eof;
  long long line;
  frond_index n, cap;
  double *xyz;
} text_in;

static int is_sep(char c) { return c == ' ' || c == ',' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

/* Control bytes mean the file is not text; \t \v \f \r are layout. */
static int is_binary(unsigned char c) { return (c < 0x20 && (c < '\t' || c > '\r')) || c == 0x7f; }

/* Next line without its '\n': 1 with the line (only its first part when it
 * exceeds SCAN_LINE_MAX), 0 at end of input, or an error status. */
static int next_line(text_in *r, char **line, size_t *len)
{
  for (;;) {
    char *s = r->buf + r->start;
    size_t avail = r->end - r->start;
    char *nl = avail ? memchr(s, '\n', avail) : NULL;
    if (nl || r->eof || avail >= SCAN_LINE_MAX + 2) {
      if (!nl && avail == 0) return 0;
      *line = s;
      *len = nl ? (size_t)(nl - s) : avail;
      r->start += nl ? *len + 1 : avail;
      r->line++;
      return 1;
    }
    memmove(r->buf, s, avail);
    r->start = 0;
    r->end = avail;
    size_t want = SCAN_BLOCK - avail, got = fread(r->buf + avail, 1, want, r->f);
    r->end += got;
    if (got < want) {
      if (ferror(r->f)) {
        int e = errno;
        return frond__fail(r->err, FROND_ERR_IO, "%s:%lld: read error: %s", r->name, r->line + 1,
                           e ? strerror(e) : "unknown error");
      }
      r->eof = 1;
    }
  }
}

static frond_status parse_coord(text_in *r, char *t, size_t tlen, double *v)
{
  if (frond__parse_decimal(t, t + tlen, v)) return FROND_OK;
  const char *q = t + (*t == '+' || *t == '-');
  char *endp = NULL;
  int hex = q[0] == '0' && (q[1] == 'x' || q[1] == 'X'); /* strtod's hex floats are garbage here */
  if (!hex) *v = strtod(t, &endp);
  int shown = tlen > TOKEN_SHOW ? TOKEN_SHOW : (int)tlen;
  const char *more = tlen > TOKEN_SHOW ? "..." : "";
  if (hex || endp != t + tlen)
    return frond__fail(r->err, FROND_ERR_PARSE, "%s:%lld: not a number: '%.*s%s'", r->name,
                       r->line, shown, t, more);
  if (!isfinite(*v))
    return frond__fail(r->err, FROND_ERR_PARSE, "%s:%lld: non-finite coordinate '%.*s%s'",
                       r->name, r->line, shown, t, more);
  return FROND_OK;
}

static frond_status text_line(text_in *r, char *line, size_t len)
{
  if (len > SCAN_LINE_MAX)
    return frond__fail(r->err, FROND_ERR_PARSE, "%s:%lld: line longer than %d bytes", r->name,
                       r->line, SCAN_LINE_MAX);
  for (size_t i = 0; i < len; i++)
    if (is_binary((unsigned char)line[i]))
      return frond__fail(r->err, FROND_ERR_PARSE, "%s:%lld: binary data (byte 0x%02x)", r->name,
                         r->line, (unsigned char)line[i]);
  char *p = line, *e = line + len;
  if (r->line == 1 && len >= 3 && memcmp(p, "\xef\xbb\xbf", 3) == 0) p += 3; /* UTF-8 BOM */
  char *hash = memchr(p, '#', (size_t)(e - p));
  if (hash) e = hash;

  double c[3];
  int k = 0;
  while (k < 3) { /* the rest of the row is ignored */
    while (p < e && is_sep(*p)) p++;
    if (p == e) break;
    char *t = p;
    while (p < e && !is_sep(*p)) p++;
    /* Writable: *p is a separator, '#', '\n' or the spare byte after the block. */
    char saved = *p;
    *p = '\0';
    frond_status st = parse_coord(r, t, (size_t)(p - t), &c[k++]);
    *p = saved;
    if (st) return st;
  }
  if (k == 0) return FROND_OK;
  if (k < 3)
    return frond__fail(r->err, FROND_ERR_PARSE,
                       "%s:%lld: expected at least 3 columns (x y z), found %d", r->name, r->line,
                       k);
  if (r->n == r->cap) {
    frond_index cap = r->cap ? 2 * r->cap : 4096;
    double *x = (size_t)cap <= SIZE_MAX / (3 * sizeof(double))
                    ? realloc(r->xyz, (size_t)cap * 3 * sizeof(double))
                    : NULL;
    if (!x)
      return frond__fail(r->err, FROND_ERR_NOMEM, "%s:%lld: out of memory after %lld points",
                         r->name, r->line, (long long)r->n);
    r->xyz = x;
    r->cap = cap;
  }
  memcpy(r->xyz + 3 * r->n, c, sizeof c);
  r->n++;
  return FROND_OK;
}

/* Text rows; the first nhead bytes of the file are already in buf. */
static frond_status read_text(FILE *f, const char *name, char *buf, size_t nhead, int eof,
                              frond_index *n, double **xyz, frond_error *err)
{
  text_in r = {.f = f, .name = name, .err = err, .buf = buf, .end = nhead, .eof = eof};
  frond_status st = FROND_OK;
  for (;;) {
    char *line = NULL;
    size_t len = 0;
    int got = next_line(&r, &line, &len);
    if (got <= 0) {
      st = (frond_status)got;
      break;
    }
    if ((st = text_line(&r, line, len)) != FROND_OK) break;
  }
  if (st == FROND_OK && r.n == 0) st = frond__fail(err, FROND_ERR_PARSE, "%s: no points", name);
  if (st) {
    free(r.xyz);
    return st;
  }
  double *shrunk = realloc(r.xyz, (size_t)r.n * 3 * sizeof(double));
  *xyz = shrunk ? shrunk : r.xyz;
  *n = r.n;
  return FROND_OK;
}

frond_status frond_scan_read(const char *path, frond_index *n, double **xyz, frond_error *err)
{
  frond_error_clear(err);
  if (n) *n = 0;
  if (xyz) *xyz = NULL;
  if (!path) return frond__fail(err, FROND_ERR_INVALID, "scan_read: path is NULL");
  if (!n || !xyz)
    return frond__fail(err, FROND_ERR_INVALID, "%s: scan_read: %s is NULL", path, !n ? "n" : "xyz");
  FILE *f = fopen(path, "rb");
  if (!f) {
    int e = errno;
    return frond__fail(err, FROND_ERR_IO, "%s: cannot open: %s", path,
                       e ? strerror(e) : "unknown error");
  }
  char *buf = malloc(SCAN_BLOCK + 1);
  if (!buf) {
    fclose(f);
    return frond__fail(err, FROND_ERR_NOMEM, "%s: out of memory", path);
  }
  /* Look at no more than the magic line, "ply\n" or "ply\r\n", so that the
   * PLY reader can go on from the stream (pipes cannot be rewound) and the
   * text reader from these bytes. */
  size_t got = fread(buf, 1, 4, f);
  if (got == 4 && memcmp(buf, "ply\r", 4) == 0) got += fread(buf + 4, 1, 1, f);
  frond_status st;
  if (ferror(f)) {
    int e = errno;
    st = frond__fail(err, FROND_ERR_IO, "%s: read error: %s", path,
                     e ? strerror(e) : "unknown error");
  } else if ((got == 3 && memcmp(buf, "ply", 3) == 0) ||
             (got == 4 && memcmp(buf, "ply\n", 4) == 0) ||
             (got == 5 && memcmp(buf, "ply\r\n", 5) == 0)) {
    free(buf);
    buf = NULL;
    st = frond__ply_read(f, path, n, xyz, err);
  } else {
    st = read_text(f, path, buf, got, feof(f), n, xyz, err);
  }
  free(buf);
  fclose(f);
  if (st) {
    *n = 0;
    *xyz = NULL;
  }
  return st;
}
