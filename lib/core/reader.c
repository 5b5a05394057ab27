/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Text reader for point files: rows "x y [f ...]", whole or in batches. */
#define _POSIX_C_SOURCE 200809L /* fileno, fstat */
#include <errno.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "decimal.h"
#include "lines.h"
#include "points_impl.h"
#include "reader.h"

/* Reading in large blocks and splitting lines ourselves (rather than fgets)
 * lets us see NUL bytes, which fgets hides, and keeps the per-line cost to
 * the parse.  A block must hold a whole accepted line plus its "\r\n"; at
 * 256 KiB a read costs little beside the parsing of the block. */
#define READ_BLOCK (256 * 1024)
#if READ_BLOCK < FROND_READ_LINE_MAX + 2
#error "READ_BLOCK must exceed FROND_READ_LINE_MAX + 2"
#endif

/* A line of FROND_READ_LINE_MAX bytes holds at most this many fields. */
#define ROW_MAX (FROND_READ_LINE_MAX / 2 + 1)
/* Fields the fast path takes; longer rows go the careful way. */
#define FAST_MAX 8

#define INITIAL_CAPACITY 1024

struct frond__text_rows {
  frond__lines in; /* the file, its name and the line being processed */

  frond_read_mode mode;
  int ncols;            /* columns of the first data row; 0 before it */
  long long ncols_line; /* where that row was */
  int nvalues;
  int track_lines;
  long long size; /* bytes of a regular file, for the first allocation; else 0 */

  /* Whole files: every row, growing.  Batches: the caller's rows. */
  frond_index n, cap;
  double *xy;   /* 2 per point */
  double *vals; /* nvalues per point, row-major until the end */

  double *batch;           /* batches: ncols per row, row-major; NULL for whole files */
  frond_index batch_n;     /* rows in the batch so far */
  frond_index batch_max;   /* rows it holds */
  frond_status sticky;     /* batches: the first error, returned again */
  int done;                /* batches: the input is used up */

  /* Source lines, only for the duplicate message: point i from breaks[k].point
   * on sits on line i + breaks[k].offset, so a file costs one entry per run of
   * skipped lines rather than one per point. */
  struct line_break {
    frond_index point;
    long long offset;
  } * breaks;
  size_t nbreaks, cap_breaks;
  double row[ROW_MAX];
};

typedef struct frond__text_rows reader;

static void reader_free(reader *r)
{
  if (!r) return;
  free(r->in.buf);
  free(r->xy);
  free(r->vals);
  free(r->breaks);
  free(r);
}

/* Rows a regular file of r->size bytes probably holds: its size over the
 * mean length of the lines buffered now, and a little more. */
static frond_index estimate_rows(const reader *r)
{
  const char *s = r->in.buf + r->in.start, *e = r->in.buf + r->in.end;
  size_t lines = 0;
  for (const char *p = s; (p = memchr(p, '\n', (size_t)(e - p))) != NULL; p++) lines++;
  if (r->size <= 0 || lines < 16) return INITIAL_CAPACITY;
  double rows = (double)r->size / ((double)(e - s) / (double)lines);
  if (!(rows < 1e15)) return INITIAL_CAPACITY;
  frond_index est = (frond_index)(1.05 * rows) + INITIAL_CAPACITY;
  return est > r->size / 2 + 1 ? r->size / 2 + 1 : est;
}

static frond_status grow(reader *r)
{
  /* One allocation of about the right size for a regular file: from
   * frond__malloc_array, which asks for huge pages, since first touching a
   * 10^7-line file's 240 MB in 4 KiB pages took about 0.6 s on a virtual
   * machine, more than the parsing.  Then doubling, if the guess was short. */
  frond_index cap = r->cap ? 2 * r->cap : estimate_rows(r);
  size_t per_point = sizeof(double) * (2 + (size_t)r->nvalues);
  if (r->cap > INT64_MAX / 4 || cap > INT64_MAX / 4 || (size_t)cap > SIZE_MAX / per_point)
    return frond__fail(r->in.err, FROND_ERR_RANGE, "%s:%lld: too many points", r->in.name, r->in.line);
  /* Each result is kept as soon as it succeeds, so a later failure leaves
   * every array valid for reader_free. */
  double *xy = r->cap ? realloc(r->xy, (size_t)cap * 2 * sizeof(double))
                      : frond__malloc_array(2 * cap, sizeof(double));
  if (xy) r->xy = xy;
  double *v = NULL;
  if (xy && r->nvalues > 0) {
    v = r->cap ? realloc(r->vals, (size_t)cap * (size_t)r->nvalues * sizeof(double))
               : frond__malloc_array(cap * r->nvalues, sizeof(double));
    if (v) r->vals = v;
  }
  if (!xy || (r->nvalues > 0 && !v))
    return frond__fail(r->in.err, FROND_ERR_NOMEM, "%s:%lld: out of memory after %lld points",
                       r->in.name, r->in.line, (long long)r->n);
  r->cap = cap;
  return FROND_OK;
}

static frond_status check_columns(reader *r, int k)
{
  switch (r->mode) {
  case FROND_READ_XY:
    if (k != 2)
      return frond__fail(r->in.err, FROND_ERR_PARSE, "%s:%lld: expected 2 columns (x y), found %d",
                         r->in.name, r->in.line, k);
    break;
  case FROND_READ_XYF:
    if (k != 3)
      return frond__fail(r->in.err, FROND_ERR_PARSE,
                         "%s:%lld: expected 3 columns (x y f), found %d", r->in.name, r->in.line, k);
    break;
  case FROND_READ_XYF_ANY:
    if (r->ncols == 0 && k < 3)
      return frond__fail(r->in.err, FROND_ERR_PARSE,
                         "%s:%lld: expected at least 3 columns (x y f ...), found %d", r->in.name,
                         r->in.line, k);
    if (r->ncols != 0 && k != r->ncols)
      return frond__fail(r->in.err, FROND_ERR_PARSE,
                         "%s:%lld: ragged rows: %d columns here, %d on line %lld", r->in.name,
                         r->in.line, k, r->ncols, r->ncols_line);
    break;
  }
  if (r->ncols == 0) {
    r->ncols = k;
    r->ncols_line = r->in.line;
    r->nvalues = k - 2;
  }
  return FROND_OK;
}

/* Keep the k numbers of the row on line r->in.line. */
static frond_status store(reader *r, const double *row, int k)
{
  if (k == 0) return FROND_OK;
  frond_status st = (r->ncols == k && r->mode != FROND_READ_XYF_ANY) ? FROND_OK
                                                                       : check_columns(r, k);
  if (st) return st;
  if (r->batch) {
    memcpy(r->batch + (size_t)r->batch_n * (size_t)k, row, sizeof(double) * (size_t)k);
    r->batch_n++;
    r->n++;
    return FROND_OK;
  }
  if (r->n == r->cap && (st = grow(r)) != FROND_OK) return st;
  r->xy[2 * r->n] = row[0];
  r->xy[2 * r->n + 1] = row[1];
  if (r->nvalues == 1)
    r->vals[r->n] = row[2];
  else if (r->nvalues > 0)
    memcpy(r->vals + (size_t)r->n * (size_t)r->nvalues, row + 2,
           sizeof(double) * (size_t)r->nvalues);
  if (r->track_lines && (r->nbreaks == 0 || r->breaks[r->nbreaks - 1].offset != r->in.line - r->n)) {
    if (r->nbreaks == r->cap_breaks) {
      size_t cap = r->cap_breaks ? 2 * r->cap_breaks : 64;
      struct line_break *nb = cap < SIZE_MAX / sizeof *nb ? realloc(r->breaks, cap * sizeof *nb)
                                                          : NULL;
      if (!nb)
        return frond__fail(r->in.err, FROND_ERR_NOMEM, "%s:%lld: out of memory", r->in.name, r->in.line);
      r->breaks = nb;
      r->cap_breaks = cap;
    }
    r->breaks[r->nbreaks].point = r->n;
    r->breaks[r->nbreaks].offset = r->in.line - r->n;
    r->nbreaks++;
  }
  r->n++;
  return FROND_OK;
}

/* The careful way, for any line: every check with its message. */
static frond_status process_line(reader *r, char *line, size_t len)
{
  if (len > 0 && line[len - 1] == '\r') len--;
  /* Scan no further than the limit so that a long line gives the same
   * verdict wherever the block boundaries fall. */
  size_t scan = len > FROND_READ_LINE_MAX ? FROND_READ_LINE_MAX + 1 : len;
  const unsigned char *bad = frond__find_binary((const unsigned char *)line, scan);
  if (bad)
    return frond__fail(r->in.err, FROND_ERR_PARSE, "%s:%lld: binary data (byte 0x%02x)", r->in.name,
                       r->in.line, *bad);
  if (len > FROND_READ_LINE_MAX)
    return frond__fail(r->in.err, FROND_ERR_PARSE, "%s:%lld: line longer than %d bytes", r->in.name,
                       r->in.line, FROND_READ_LINE_MAX);

  char *p = line, *e = line + len;
  /* A UTF-8 byte-order mark from a Windows editor is not data. */
  if (r->in.line == 1 && len >= 3 && memcmp(p, "\xef\xbb\xbf", 3) == 0) p += 3;
  char *hash = memchr(p, '#', (size_t)(e - p));
  if (hash) e = hash;

  int k = 0;
  for (;;) {
    while (p < e && frond__is_sep(*p)) p++;
    if (p == e) break;
    char *t = p;
    while (p < e && !frond__is_sep(*p)) p++;
    /* Writable: *p is a separator, '#', '\r', '\n' or the spare byte after the block. */
    *p = '\0';
    if (k == ROW_MAX)
      return frond__fail(r->in.err, FROND_ERR_PARSE, "%s:%lld: too many columns", r->in.name, r->in.line);
    frond_status st = frond__lines_number(&r->in, t, (size_t)(p - t), "value", &r->row[k]);
    if (st) return st;
    k++;
    if (p < e) p++;
  }
  return store(r, r->row, k);
}

/* The fast way, for the lines of a well-formed file: separators and plain
 * decimals (frond__scan_decimal's, so the values are the careful way's to
 * the bit) up to the '\n' that ends [s, end).  Returns that '\n' with the
 * row in row[0..*k-1], or NULL for anything else (a comment, a NaN, a
 * binary byte, a long line, more than FAST_MAX fields), which the careful
 * way then reads and judges. */
static const char *fast_line(const char *s, const char *end, double *row, int *k)
{
  const char *p = s;
  int n = 0;
  for (;;) {
    while (frond__is_sep(*p)) p++;
    if (*p == '\n') break;
    const char *stop;
    if (n == FAST_MAX || !frond__scan_decimal(p, end, &row[n], &stop)) return NULL;
    p = stop;
    if (*p != '\n' && !frond__is_sep(*p)) return NULL;
    n++;
  }
  if (p - s > FROND_READ_LINE_MAX) return NULL;
  *k = n;
  return p;
}

/* Read lines until the batch is full (batches) or the input ends: 1 when
 * the input ended, 0 when the batch filled first, or an error status. */
static int read_lines(reader *r)
{
  for (;;) {
    if (r->batch && r->batch_n == r->batch_max) return 0;
    char *s, *e;
    int span = frond__lines_span(&r->in, &s, &e);
    if (span < 0) return span;
    if (span == 0) { /* the last line, or one too long: the careful way */
      char *line = NULL;
      size_t len = 0;
      int got = frond__lines_next(&r->in, &line, &len);
      if (got <= 0) return got < 0 ? got : 1;
      frond_status st = process_line(r, line, len);
      if (st) return st;
      continue;
    }
    char *const buf = r->in.buf;
    while (s < e) {
      double row[FAST_MAX];
      int k = 0;
      r->in.line++;
      const char *nl = r->in.line > 1 ? fast_line(s, e, row, &k) : NULL; /* line 1: a BOM? */
      frond_status st;
      if (nl) {
        st = store(r, row, k);
      } else {
        nl = memchr(s, '\n', (size_t)(e - s));
        st = process_line(r, s, (size_t)(nl - s));
      }
      s = (char *)nl + 1;
      r->in.start = (size_t)(s - buf);
      if (st) return st;
      if (r->batch && r->batch_n == r->batch_max) return 0;
    }
  }
}

/* ---- whole files -------------------------------------------------------------------------- */

/* Average the values of coincident sites into the first occurrence, in place:
 * the kept index k never exceeds i, and a site's representative comes before
 * it, so every row is read before it is overwritten. */
static frond_index merge_duplicates(frond_index n, int nv, double *xy, double *vals,
                                    frond_index *rep, frond_index *count)
{
  frond_index k = 0;
  for (frond_index i = 0; i < n; i++) {
    double *src = vals + (size_t)i * (size_t)nv;
    if (rep[i] == i) {
      rep[i] = k; /* from here on rep[] of a first occurrence is its new index */
      xy[2 * k] = xy[2 * i];
      xy[2 * k + 1] = xy[2 * i + 1];
      memmove(vals + (size_t)k * (size_t)nv, src, sizeof(double) * (size_t)nv);
      count[k] = 1;
      k++;
    } else {
      frond_index j = rep[rep[i]];
      double *dst = vals + (size_t)j * (size_t)nv;
      double c = (double)++count[j];
      /* A running mean in this form cannot overflow where the values do not. */
      for (int s = 0; s < nv; s++) dst[s] += src[s] / c - dst[s] / c;
    }
  }
  return k;
}

frond_status frond__points_from_rows(frond_points **out, const frond__rows_built *b,
                                     frond_error *err)
{
  frond_index n = b->n;
  int nv = b->nvalues;
  double *xy = b->xy, *vals = b->vals;
  frond_status st = FROND_OK;
  if (n == 0) {
    st = frond__fail(err, FROND_ERR_PARSE, "%s: no data points", b->name);
    goto fail;
  }

  if (b->mode != FROND_READ_XY) {
    /* Nearly every file has no coincident sites: a cheap test says so
     * before the grouping, which costs three times its memory. */
    int some = frond__points_any_coincident(xy, n);
    frond_index *rep = some > 0 ? frond__malloc_array(n, sizeof *rep) : NULL;
    frond_index distinct = some == 0 ? n : rep ? frond__points_coincident(xy, n, rep) : -1;
    if (distinct < 0) {
      free(rep);
      st = frond__fail(err, FROND_ERR_NOMEM, "%s: out of memory checking %lld sites", b->name,
                       (long long)n);
      goto fail;
    }
    if (distinct < n && !(b->flags & FROND_READ_MERGE_DUPLICATES)) {
      frond_index i = 0;
      while (rep[i] == i) i++;
      frond_index j = rep[i];
      free(rep);
      char sx[32], sy[32];
      frond__format_double(sx, sizeof sx, xy[2 * i]);
      frond__format_double(sy, sizeof sy, xy[2 * i + 1]);
      st = frond__fail(err, FROND_ERR_DUPLICATE, "%s: duplicate sites at %s %lld and %lld%s: (%s, %s)",
                       b->name, b->unit, b->where(b->ctx, j), b->where(b->ctx, i), b->unit_note,
                       sx, sy);
      goto fail;
    }
    if (distinct < n) {
      frond_index *count = frond__malloc_array(n, sizeof *count);
      if (!count) {
        free(rep);
        st = frond__fail(err, FROND_ERR_NOMEM, "%s: out of memory merging duplicates", b->name);
        goto fail;
      }
      n = merge_duplicates(n, nv, xy, vals, rep, count);
      free(count);
    }
    free(rep);
  }

  double *shrunk = realloc(xy, sizeof(double) * 2 * (size_t)n);
  if (shrunk) xy = shrunk; /* shrinking cannot really fail; if it does keep the larger block */
  double *values = NULL;
  if (nv == 1) {
    values = vals;
    shrunk = realloc(values, sizeof(double) * (size_t)n);
    if (shrunk) values = shrunk;
  } else if (nv > 1) {
    /* Rows were appended site by site; the public layout is one column per value set. */
    values = frond__malloc_array(n * nv, sizeof(double));
    if (!values) {
      free(vals);
      free(xy);
      return frond__fail(err, FROND_ERR_NOMEM, "%s: out of memory for %lld points", b->name,
                         (long long)n);
    }
    for (frond_index i = 0; i < n; i++) {
      const double *row = vals + (size_t)i * (size_t)nv;
      for (int s = 0; s < nv; s++) values[(size_t)s * (size_t)n + (size_t)i] = row[s];
    }
    free(vals);
  } else {
    free(vals);
  }
  return frond__points_adopt(out, n, nv, xy, values, err);

fail:
  free(xy);
  free(vals);
  return st;
}

static long long line_of(const void *ctx, frond_index i)
{
  const reader *r = ctx;
  size_t lo = 0, hi = r->nbreaks; /* the last break at or before point i */
  while (hi - lo > 1) {
    size_t mid = lo + (hi - lo) / 2;
    if (r->breaks[mid].point <= i) lo = mid;
    else hi = mid;
  }
  return i + r->breaks[lo].offset;
}

static frond_status reader_new(reader **out, FILE *f, const char *name, frond_read_mode mode,
                               frond_error *err)
{
  reader *r = calloc(1, sizeof *r);
  if (r) r->in.buf = malloc(READ_BLOCK + 1);
  if (!r || !r->in.buf) {
    free(r);
    return frond__fail(err, FROND_ERR_NOMEM, "%s: out of memory", name);
  }
  r->in.block = READ_BLOCK;
  r->in.max_line = FROND_READ_LINE_MAX;
  r->in.f = f;
  r->in.name = name;
  r->in.err = err;
  r->mode = mode;
  struct stat sb;
  long long at = ftell(f);
  if (fstat(fileno(f), &sb) == 0 && S_ISREG(sb.st_mode) && at >= 0 && sb.st_size > at)
    r->size = (long long)sb.st_size - at;
  if (mode == FROND_READ_XY) r->ncols = 2;
  if (mode == FROND_READ_XYF) r->ncols = 3, r->nvalues = 1;
  *out = r;
  return FROND_OK;
}

static frond_status check_call(const char *name, const char *what, const void *out, FILE *f,
                               frond_read_mode mode, frond_error *err)
{
  if (!out) return frond__fail(err, FROND_ERR_INVALID, "%s: %s: out is NULL", name, what);
  if (!f) return frond__fail(err, FROND_ERR_INVALID, "%s: %s: stream is NULL", name, what);
  if (mode != FROND_READ_XY && mode != FROND_READ_XYF && mode != FROND_READ_XYF_ANY)
    return frond__fail(err, FROND_ERR_INVALID, "%s: %s: unknown mode %d", name, what, (int)mode);
  return FROND_OK;
}

frond_status frond_points_read_stream(frond_points **out, FILE *f, const char *name,
                                      frond_read_mode mode, unsigned flags, frond_error *err)
{
  frond_error_clear(err);
  if (!name) name = "(stream)";
  if (out) *out = NULL;
  frond_status st = check_call(name, "points_read", out, f, mode, err);
  if (st) return st;
  if (flags & ~(unsigned)FROND_READ_MERGE_DUPLICATES)
    return frond__fail(err, FROND_ERR_INVALID, "%s: points_read: unknown flags 0x%x", name,
                       flags);

  reader *r = NULL;
  if ((st = reader_new(&r, f, name, mode, err)) != FROND_OK) return st;
  r->track_lines = mode != FROND_READ_XY && !(flags & FROND_READ_MERGE_DUPLICATES);
  int got = read_lines(r);
  if (got == 1) {
    frond__rows_built b = {r->n,     r->nvalues, r->xy,   r->vals, mode,   flags,
                           name,     "lines",    "",      line_of, r};
    r->xy = r->vals = NULL; /* adopted, freed on failure */
    st = frond__points_from_rows(out, &b, err);
  } else {
    st = (frond_status)got;
  }
  reader_free(r);
  return st;
}

frond_status frond_points_read(frond_points **out, const char *path, frond_read_mode mode,
                               unsigned flags, frond_error *err)
{
  frond_error_clear(err);
  if (!out) return frond__fail(err, FROND_ERR_INVALID, "points_read: out is NULL");
  *out = NULL;
  if (!path) return frond__fail(err, FROND_ERR_INVALID, "points_read: path is NULL");
  FILE *f = fopen(path, "rb");
  if (!f) {
    int e = errno;
    return frond__fail(err, FROND_ERR_IO, "%s: cannot open: %s", path,
                       e ? FROND__STRERROR(e) : "unknown error");
  }
  frond_status st = frond_points_read_stream(out, f, path, mode, flags, err);
  fclose(f);
  return st;
}

/* ---- batches ------------------------------------------------------------------------------ */

frond_status frond__text_rows_open(frond__text_rows **out, FILE *f, const char *name,
                                   frond_read_mode mode, frond_error *err)
{
  frond_error_clear(err);
  if (!name) name = "(stream)";
  if (out) *out = NULL;
  frond_status st = check_call(name, "text_rows_open", out, f, mode, err);
  if (st) return st;
  if (mode == FROND_READ_XYF_ANY)
    return frond__fail(err, FROND_ERR_INVALID, "%s: text_rows_open: batches need a fixed column count",
                       name);
  return reader_new(out, f, name, mode, err);
}

int frond__text_rows_columns(const frond__text_rows *t) { return t ? t->ncols : 0; }

long long frond__text_rows_offset(const frond__text_rows *t)
{
  return t ? frond__lines_offset(&t->in) : 0;
}

frond_status frond__text_rows_next(frond__text_rows *t, frond_index max, double *rows,
                                   frond_index *got, frond_error *err)
{
  frond_error_clear(err);
  if (got) *got = 0;
  if (!t || !rows || !got || max < 1)
    return frond__fail(err, FROND_ERR_INVALID, "text_rows_next: %s",
                       !t ? "reader is NULL" : max < 1 ? "max < 1" : "rows or got is NULL");
  t->in.err = err;
  if (t->sticky) {
    const char *name = t->in.name;
    return frond__fail(err, t->sticky, "%s: read again after an error", name);
  }
  if (t->done) return FROND_OK;
  t->batch = rows;
  t->batch_n = 0;
  t->batch_max = max;
  int st = read_lines(t);
  *got = t->batch_n;
  t->batch = NULL;
  if (st < 0) {
    t->sticky = (frond_status)st;
    *got = 0;
    return (frond_status)st;
  }
  if (st == 1) {
    t->done = 1;
    if (t->n == 0) {
      t->sticky = FROND_ERR_PARSE;
      return frond__fail(err, FROND_ERR_PARSE, "%s: no data points", t->in.name);
    }
  }
  return FROND_OK;
}

void frond__text_rows_close(frond__text_rows **t)
{
  if (!t) return;
  reader_free(*t);
  *t = NULL;
}
