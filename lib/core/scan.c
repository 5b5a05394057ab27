/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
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

#include "frond/scan.h"
#include "internal.h"
#include "lines.h"
#include "ply.h"

/* Extra columns are ignored, so lines may be long; a block holds the longest
 * accepted line plus its "\r\n". */
#define SCAN_LINE_MAX 65536
#define SCAN_BLOCK (4 * SCAN_LINE_MAX)

typedef struct text_in {
  frond__lines in; /* buf: SCAN_BLOCK + 1 bytes */
  frond_index n, cap;
  double *xyz;
} text_in;

static frond_status text_line(text_in *r, char *line, size_t len)
{
  if (len > SCAN_LINE_MAX)
    return frond__fail(r->in.err, FROND_ERR_PARSE, "%s:%lld: line longer than %d bytes", r->in.name,
                       r->in.line, SCAN_LINE_MAX);
  for (size_t i = 0; i < len; i++)
    if (frond__is_binary((unsigned char)line[i]))
      return frond__fail(r->in.err, FROND_ERR_PARSE, "%s:%lld: binary data (byte 0x%02x)", r->in.name,
                         r->in.line, (unsigned char)line[i]);
  char *p = line, *e = line + len;
  if (r->in.line == 1 && len >= 3 && memcmp(p, "\xef\xbb\xbf", 3) == 0) p += 3; /* UTF-8 BOM */
  char *hash = memchr(p, '#', (size_t)(e - p));
  if (hash) e = hash;

  double c[3];
  int k = 0;
  while (k < 3) { /* the rest of the row is ignored */
    while (p < e && frond__is_sep(*p)) p++;
    if (p == e) break;
    char *t = p;
    while (p < e && !frond__is_sep(*p)) p++;
    /* Writable: *p is a separator, '#', '\n' or the spare byte after the block. */
    char saved = *p;
    *p = '\0';
    frond_status st = frond__lines_number(&r->in, t, (size_t)(p - t), "coordinate", &c[k++]);
    *p = saved;
    if (st) return st;
  }
  if (k == 0) return FROND_OK;
  if (k < 3)
    return frond__fail(r->in.err, FROND_ERR_PARSE,
                       "%s:%lld: expected at least 3 columns (x y z), found %d", r->in.name, r->in.line,
                       k);
  if (r->n == r->cap) {
    frond_index cap = r->cap ? 2 * r->cap : 4096;
    double *x = (size_t)cap <= SIZE_MAX / (3 * sizeof(double))
                    ? realloc(r->xyz, (size_t)cap * 3 * sizeof(double))
                    : NULL;
    if (!x)
      return frond__fail(r->in.err, FROND_ERR_NOMEM, "%s:%lld: out of memory after %lld points",
                         r->in.name, r->in.line, (long long)r->n);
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
  text_in r = {.in = {.f = f, .name = name, .err = err, .buf = buf, .block = SCAN_BLOCK,
                      .max_line = SCAN_LINE_MAX, .end = nhead, .eof = eof}};
  frond_status st = FROND_OK;
  for (;;) {
    char *line = NULL;
    size_t len = 0;
    int got = frond__lines_next(&r.in, &line, &len);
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
                       e ? FROND__STRERROR(e) : "unknown error");
  }
  frond_status st = frond_scan_read_stream(f, path, n, xyz, err);
  fclose(f);
  return st;
}

frond_status frond_scan_read_stream(FILE *f, const char *name, frond_index *n, double **xyz,
                                    frond_error *err)
{
  frond_error_clear(err);
  if (n) *n = 0;
  if (xyz) *xyz = NULL;
  const char *path = name ? name : "<stream>";
  if (!f) return frond__fail(err, FROND_ERR_INVALID, "%s: scan_read: the stream is NULL", path);
  if (!n || !xyz)
    return frond__fail(err, FROND_ERR_INVALID, "%s: scan_read: %s is NULL", path, !n ? "n" : "xyz");
  char *buf = malloc(SCAN_BLOCK + 1);
  if (!buf) return frond__fail(err, FROND_ERR_NOMEM, "%s: out of memory", path);
  /* Look at no more than the magic line, "ply\n" or "ply\r\n", so that the
   * PLY reader can go on from the stream (pipes cannot be rewound) and the
   * text reader from these bytes. */
  size_t got = fread(buf, 1, 4, f);
  if (got == 4 && memcmp(buf, "ply\r", 4) == 0) got += fread(buf + 4, 1, 1, f);
  frond_status st;
  if (ferror(f)) {
    int e = errno;
    st = frond__fail(err, FROND_ERR_IO, "%s: read error: %s", path,
                     e ? FROND__STRERROR(e) : "unknown error");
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
  if (st) {
    *n = 0;
    *xyz = NULL;
  }
  return st;
}
