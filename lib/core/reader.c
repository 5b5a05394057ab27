/* Text reader for point files: rows "x y [f ...]". */
#include <errno.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lines.h"
#include "points_impl.h"

/* Reading in large blocks and splitting lines ourselves (rather than fgets)
 * lets us see NUL bytes, which fgets hides, and keeps the per-line cost to a
 * memchr.  A block must hold a whole accepted line plus its "\r\n". */
#define READ_BLOCK 65536
#if READ_BLOCK < FROND_READ_LINE_MAX + 2
#error "READ_BLOCK must exceed FROND_READ_LINE_MAX + 2"
#endif

/* A line of FROND_READ_LINE_MAX bytes holds at most this many fields. */
#define ROW_MAX (FROND_READ_LINE_MAX / 2 + 1)

#define INITIAL_CAPACITY 1024

typedef struct reader {
  frond__lines in; /* the file, its name and the line being processed */

  frond_read_mode mode;
  int ncols;            /* columns of the first data row; 0 before it */
  long long ncols_line; /* where that row was */
  int nvalues;
  int track_lines;

  frond_index n, cap;
  double *xy;   /* 2 per point */
  double *vals; /* nvalues per point, row-major until the end */

  /* Source lines, only for the duplicate message: point i from breaks[k].point
   * on sits on line i + breaks[k].offset, so a file costs one entry per run of
   * skipped lines rather than one per point. */
  struct line_break {
    frond_index point;
    long long offset;
  } * breaks;
  size_t nbreaks, cap_breaks;
  double row[ROW_MAX];
} reader;

static void reader_free(reader *r)
{
  free(r->in.buf);
  free(r->xy);
  free(r->vals);
  free(r->breaks);
  free(r);
}

static frond_status grow(reader *r)
{
  frond_index cap = r->cap ? 2 * r->cap : INITIAL_CAPACITY;
  size_t per_point = sizeof(double) * (2 + (size_t)r->nvalues);
  if (r->cap > INT64_MAX / 4 || (size_t)cap > SIZE_MAX / per_point)
    return frond__fail(r->in.err, FROND_ERR_RANGE, "%s:%lld: too many points", r->in.name, r->in.line);
  /* Each realloc result is kept as soon as it succeeds, so a later failure
   * leaves every array valid for reader_free. */
  double *xy = realloc(r->xy, (size_t)cap * 2 * sizeof(double));
  if (xy) r->xy = xy;
  double *v = NULL;
  if (xy && r->nvalues > 0) {
    v = realloc(r->vals, (size_t)cap * (size_t)r->nvalues * sizeof(double));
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
  if (k == 0) return FROND_OK;

  frond_status st = check_columns(r, k);
  if (st) return st;
  if (r->n == r->cap && (st = grow(r)) != FROND_OK) return st;
  r->xy[2 * r->n] = r->row[0];
  r->xy[2 * r->n + 1] = r->row[1];
  if (r->nvalues > 0)
    memcpy(r->vals + (size_t)r->n * (size_t)r->nvalues, r->row + 2,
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

/* Average the values of coincident sites into the first occurrence, in place:
 * the kept index k never exceeds i, and a site's representative comes before
 * it, so every row is read before it is overwritten. */
static frond_status merge_duplicates(reader *r, frond_index *rep)
{
  frond_index *count = frond__malloc_array(r->n, sizeof *count);
  if (!count)
    return frond__fail(r->in.err, FROND_ERR_NOMEM, "%s: out of memory merging duplicates", r->in.name);
  int nv = r->nvalues;
  frond_index k = 0;
  for (frond_index i = 0; i < r->n; i++) {
    double *src = r->vals + (size_t)i * (size_t)nv;
    if (rep[i] == i) {
      rep[i] = k; /* from here on rep[] of a first occurrence is its new index */
      r->xy[2 * k] = r->xy[2 * i];
      r->xy[2 * k + 1] = r->xy[2 * i + 1];
      memmove(r->vals + (size_t)k * (size_t)nv, src, sizeof(double) * (size_t)nv);
      count[k] = 1;
      k++;
    } else {
      frond_index j = rep[rep[i]];
      double *dst = r->vals + (size_t)j * (size_t)nv;
      double c = (double)++count[j];
      /* A running mean in this form cannot overflow where the values do not. */
      for (int s = 0; s < nv; s++) dst[s] += src[s] / c - dst[s] / c;
    }
  }
  free(count);
  r->n = k;
  return FROND_OK;
}

static long long line_of(const reader *r, frond_index i)
{
  size_t lo = 0, hi = r->nbreaks; /* the last break at or before point i */
  while (hi - lo > 1) {
    size_t mid = lo + (hi - lo) / 2;
    if (r->breaks[mid].point <= i) lo = mid;
    else hi = mid;
  }
  return i + r->breaks[lo].offset;
}

static frond_status finish(reader *r, unsigned flags, frond_points **out)
{
  if (r->n == 0) return frond__fail(r->in.err, FROND_ERR_PARSE, "%s: no data points", r->in.name);

  if (r->mode != FROND_READ_XY) {
    frond_index *rep = frond__malloc_array(r->n, sizeof *rep);
    frond_index distinct = rep ? frond__points_coincident(r->xy, r->n, rep) : -1;
    if (distinct < 0) {
      free(rep);
      return frond__fail(r->in.err, FROND_ERR_NOMEM, "%s: out of memory checking %lld sites",
                         r->in.name, (long long)r->n);
    }
    if (distinct < r->n && !(flags & FROND_READ_MERGE_DUPLICATES)) {
      frond_index i = 0;
      while (rep[i] == i) i++;
      frond_index j = rep[i];
      free(rep);
      char sx[32], sy[32];
      frond__format_double(sx, sizeof sx, r->xy[2 * i]);
      frond__format_double(sy, sizeof sy, r->xy[2 * i + 1]);
      return frond__fail(r->in.err, FROND_ERR_DUPLICATE,
                         "%s: duplicate sites at lines %lld and %lld: (%s, %s)", r->in.name,
                         line_of(r, j), line_of(r, i), sx, sy);
    }
    if (distinct < r->n) {
      frond_status st = merge_duplicates(r, rep);
      if (st) {
        free(rep);
        return st;
      }
    }
    free(rep);
  }

  frond_index n = r->n;
  int nv = r->nvalues;
  double *xy = realloc(r->xy, sizeof(double) * 2 * (size_t)n);
  if (xy) r->xy = xy; /* shrinking cannot really fail; if it does keep the larger block */
  double *values = NULL;
  if (nv == 1) {
    values = r->vals;
    r->vals = NULL;
    double *shrunk = realloc(values, sizeof(double) * (size_t)n);
    if (shrunk) values = shrunk;
  } else if (nv > 1) {
    /* Rows were appended site by site; the public layout is one column per value set. */
    values = frond__malloc_array(n * nv, sizeof(double));
    if (!values)
      return frond__fail(r->in.err, FROND_ERR_NOMEM, "%s: out of memory for %lld points", r->in.name,
                         (long long)n);
    for (frond_index i = 0; i < n; i++) {
      const double *row = r->vals + (size_t)i * (size_t)nv;
      for (int s = 0; s < nv; s++) values[(size_t)s * (size_t)n + (size_t)i] = row[s];
    }
  }
  xy = r->xy;
  r->xy = NULL;
  return frond__points_adopt(out, n, nv, xy, values, r->in.err);
}

frond_status frond_points_read_stream(frond_points **out, FILE *f, const char *name,
                                      frond_read_mode mode, unsigned flags, frond_error *err)
{
  frond_error_clear(err);
  if (!name) name = "(stream)";
  if (!out) return frond__fail(err, FROND_ERR_INVALID, "%s: points_read: out is NULL", name);
  *out = NULL;
  if (!f) return frond__fail(err, FROND_ERR_INVALID, "%s: points_read: stream is NULL", name);
  if (mode != FROND_READ_XY && mode != FROND_READ_XYF && mode != FROND_READ_XYF_ANY)
    return frond__fail(err, FROND_ERR_INVALID, "%s: points_read: unknown mode %d", name,
                       (int)mode);
  if (flags & ~(unsigned)FROND_READ_MERGE_DUPLICATES)
    return frond__fail(err, FROND_ERR_INVALID, "%s: points_read: unknown flags 0x%x", name,
                       flags);

  reader *r = calloc(1, sizeof *r);
  if (r) r->in.buf = malloc(READ_BLOCK + 1);
  if (r) {
    r->in.block = READ_BLOCK;
    r->in.max_line = FROND_READ_LINE_MAX;
  }
  if (!r || !r->in.buf) {
    free(r);
    return frond__fail(err, FROND_ERR_NOMEM, "%s: out of memory", name);
  }
  r->in.f = f;
  r->in.name = name;
  r->in.err = err;
  r->mode = mode;
  r->track_lines = mode != FROND_READ_XY && !(flags & FROND_READ_MERGE_DUPLICATES);

  frond_status st = FROND_OK;
  for (;;) {
    char *line = NULL;
    size_t len = 0;
    int got = frond__lines_next(&r->in, &line, &len);
    if (got < 0) {
      st = (frond_status)got;
      break;
    }
    if (got == 0) {
      st = finish(r, flags, out);
      break;
    }
    if ((st = process_line(r, line, len)) != FROND_OK) break;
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
