/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* NumPy .npy files of 2-D float64 arrays: the header, batches of rows,
 * whole point files, and the writer.  The format: the magic "\x93NUMPY",
 * a version byte pair, the header length (2 bytes little-endian in 1.0, 4
 * in 2.0 and 3.0), a Python dictionary literal {'descr': '<f8',
 * 'fortran_order': False, 'shape': (R, C), } padded with spaces and ended
 * by '\n', then the R x C numbers. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif
#define _FILE_OFFSET_BITS 64
#define _POSIX_C_SOURCE 200809L /* fileno, fseeko, ftello */

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>

#include "internal.h"
#include "npy.h"
#include "points_impl.h"

static const char MAGIC[6] = {'\x93', 'N', 'U', 'M', 'P', 'Y'};

/* Rows read at a time into the scratch buffer of a whole-file read. */
#define CHUNK_ROWS 8192
/* Dimensions the header parser holds: more is an error anyway. */
#define DIMS_MAX 32

struct frond__npy_in {
  FILE *f;
  const char *name;
  frond_index rows;
  int cols;
  int fortran;
  int regular;       /* a regular file: its size was checked at open */
  long long data_at; /* the offset of the first number (Fortran order: seeks from it) */
  frond_index next;  /* rows returned so far */
  frond_status sticky;
};

static int host_little(void)
{
  const uint16_t one = 1;
  unsigned char b;
  memcpy(&b, &one, 1);
  return b == 1;
}

/* Little-endian float64 in place, on any host. */
static void from_little(double *v, size_t n)
{
  if (host_little()) return;
  for (size_t i = 0; i < n; i++) {
    unsigned char b[8], t;
    memcpy(b, &v[i], 8);
    for (int k = 0; k < 4; k++) t = b[k], b[k] = b[7 - k], b[7 - k] = t;
    memcpy(&v[i], b, 8);
  }
}

static frond_status io_error(frond_error *err, const char *name, const char *what, int e)
{
  return frond__fail(err, FROND_ERR_IO, "%s: %s: %s", name, what,
                     e ? FROND__STRERROR(e) : "unexpected end of file");
}

/* The data ended after `have` of its bytes. */
static frond_status truncated(const char *name, long long have, long long rows, long long cols,
                              frond_error *err)
{
  return frond__fail(err, FROND_ERR_PARSE,
                     "%s: truncated .npy data: %lld of the %lld bytes that shape (%lld, %lld) needs",
                     name, have, 8 * rows * cols, rows, cols);
}

/* ---- the header dictionary ------------------------------------------------------------------ */

typedef struct cursor {
  const char *p, *e;
} cursor;

static void skip_blank(cursor *c)
{
  while (c->p < c->e && (*c->p == ' ' || *c->p == '\t' || *c->p == '\n' || *c->p == '\r')) c->p++;
}

static int accept(cursor *c, char ch)
{
  skip_blank(c);
  if (c->p < c->e && *c->p == ch) {
    c->p++;
    return 1;
  }
  return 0;
}

/* A quoted string without escapes into out (size bytes): 1, or 0. */
static int quoted(cursor *c, char *out, size_t size)
{
  skip_blank(c);
  if (c->p == c->e || (*c->p != '\'' && *c->p != '"')) return 0;
  char q = *c->p++;
  size_t k = 0;
  while (c->p < c->e && *c->p != q) {
    if (*c->p == '\\' || *c->p == '\n' || k + 1 >= size) return 0;
    out[k++] = *c->p++;
  }
  if (c->p == c->e) return 0;
  c->p++;
  out[k] = '\0';
  return 1;
}

static int word(cursor *c, const char *w)
{
  skip_blank(c);
  size_t n = strlen(w);
  if ((size_t)(c->e - c->p) < n || memcmp(c->p, w, n) != 0) return 0;
  const char *after = c->p + n;
  if (after < c->e && (*after == '_' || (*after >= 'a' && *after <= 'z') ||
                       (*after >= 'A' && *after <= 'Z') || (*after >= '0' && *after <= '9')))
    return 0;
  c->p = after;
  return 1;
}

/* A Python tuple of non-negative integers (a trailing 'L' allowed, as the
 * headers of Python 2's numpy have): 1 with the dimensions, or 0. */
static int tuple(cursor *c, long long *dims, int *ndim)
{
  *ndim = 0;
  if (!accept(c, '(')) return 0;
  for (;;) {
    if (accept(c, ')')) return 1;
    skip_blank(c);
    if (c->p == c->e || *c->p < '0' || *c->p > '9' || *ndim == DIMS_MAX) return 0;
    long long v = 0;
    for (; c->p < c->e && *c->p >= '0' && *c->p <= '9'; c->p++) {
      if (v > (INT64_MAX - 9) / 10) return 0;
      v = 10 * v + (*c->p - '0');
    }
    if (c->p < c->e && *c->p == 'L') c->p++;
    dims[(*ndim)++] = v;
    if (accept(c, ')')) return *ndim > 1; /* (5) is no tuple, (5,) is */
    if (!accept(c, ',')) return 0;
  }
}

static void shape_text(char *buf, size_t size, const long long *dims, int ndim)
{
  size_t k = (size_t)snprintf(buf, size, "(");
  for (int i = 0; i < ndim && k < size; i++)
    k += (size_t)snprintf(buf + k, size - k, "%s%lld", i ? ", " : "", dims[i]);
  if (k < size) snprintf(buf + k, size - k, ndim == 1 ? ",)" : ")");
}

typedef struct header {
  char descr[64];
  int fortran;
  long long dims[DIMS_MAX];
  int ndim;
} header;

static frond_status malformed(frond_error *err, const char *name, const char *why)
{
  return frond__fail(err, FROND_ERR_PARSE, "%s: malformed .npy header: %s", name, why);
}

static frond_status parse_dict(const char *text, size_t len, const char *name, header *h,
                               frond_error *err)
{
  cursor c = {text, text + len};
  int have_descr = 0, have_order = 0, have_shape = 0;
  if (!accept(&c, '{')) return malformed(err, name, "no dictionary");
  for (;;) {
    if (accept(&c, '}')) break;
    char key[32];
    if (!quoted(&c, key, sizeof key)) return malformed(err, name, "a key is not a quoted name");
    if (!accept(&c, ':')) return malformed(err, name, "no ':' after a key");
    if (!strcmp(key, "descr")) {
      if (have_descr++) return malformed(err, name, "'descr' given twice");
      skip_blank(&c);
      if (c.p < c.e && *c.p == '[')
        return frond__fail(err, FROND_ERR_UNSUPPORTED,
                           "%s: dtype is a structured type, not float64 '<f8'", name);
      if (!quoted(&c, h->descr, sizeof h->descr))
        return malformed(err, name, "'descr' is not a quoted type string");
    } else if (!strcmp(key, "fortran_order")) {
      if (have_order++) return malformed(err, name, "'fortran_order' given twice");
      if (word(&c, "True")) h->fortran = 1;
      else if (word(&c, "False")) h->fortran = 0;
      else return malformed(err, name, "'fortran_order' is not True or False");
    } else if (!strcmp(key, "shape")) {
      if (have_shape++) return malformed(err, name, "'shape' given twice");
      if (!tuple(&c, h->dims, &h->ndim))
        return malformed(err, name, "'shape' is not a tuple of integers");
    } else {
      char why[96];
      snprintf(why, sizeof why, "unexpected key '%s'", key);
      return malformed(err, name, why);
    }
    if (accept(&c, '}')) break;
    if (!accept(&c, ',')) return malformed(err, name, "no ',' between entries");
  }
  skip_blank(&c);
  if (c.p != c.e) return malformed(err, name, "bytes after the dictionary (a header length that lies?)");
  if (!have_descr) return malformed(err, name, "no 'descr'");
  if (!have_order) return malformed(err, name, "no 'fortran_order'");
  if (!have_shape) return malformed(err, name, "no 'shape'");
  return FROND_OK;
}

/* ---- reading -------------------------------------------------------------------------------- */

static const char *columns_wanted(frond_read_mode mode)
{
  switch (mode) {
  case FROND_READ_XY: return "2 columns (x y)";
  case FROND_READ_XYF: return "3 columns (x y f)";
  case FROND_READ_XYF_ANY: return "at least 3 columns (x y f ...)";
  }
  return mode == FROND__NPY_SITES ? "at least 2 columns (x y ...)" : "?";
}

static int columns_fit(frond_read_mode mode, long long cols)
{
  switch (mode) {
  case FROND_READ_XY: return cols == 2;
  case FROND_READ_XYF: return cols == 3;
  case FROND_READ_XYF_ANY: return cols >= 3 && cols <= FROND_READ_LINE_MAX / 2 + 1;
  }
  return mode == FROND__NPY_SITES && cols >= 2 && cols <= FROND_READ_LINE_MAX / 2 + 1;
}

/* Read exactly n bytes: 1, 0 at a short read (*got says how many), -1 on an error. */
static int read_exact(FILE *f, void *buf, size_t n, size_t *got)
{
  *got = fread(buf, 1, n, f);
  if (*got == n) return 1;
  return ferror(f) ? -1 : 0;
}

static frond_status open_header(frond__npy_in *r, frond_read_mode mode, frond_error *err)
{
  const char *name = r->name;
  unsigned char pre[12];
  size_t got;
  int rc = read_exact(r->f, pre, 8, &got);
  if (rc < 0) return io_error(err, name, "read error", errno);
  if (rc == 0 && (got < sizeof MAGIC || memcmp(pre, MAGIC, sizeof MAGIC) == 0))
    return frond__fail(err, FROND_ERR_PARSE, "%s: file too short for a .npy header (%zu bytes)",
                       name, got);
  if (memcmp(pre, MAGIC, sizeof MAGIC) != 0)
    return frond__fail(err, FROND_ERR_PARSE, "%s: not a .npy file (bad magic)", name);
  int major = pre[6], minor = pre[7];
  if ((major != 1 && major != 2 && major != 3) || minor != 0)
    return frond__fail(err, FROND_ERR_UNSUPPORTED,
                       "%s: unsupported .npy version %d.%d (1.0, 2.0 and 3.0 are read)", name,
                       major, minor);
  size_t lenbytes = major == 1 ? 2 : 4;
  rc = read_exact(r->f, pre + 8, lenbytes, &got);
  if (rc < 0) return io_error(err, name, "read error", errno);
  if (rc == 0)
    return frond__fail(err, FROND_ERR_PARSE, "%s: truncated .npy header (no header length)", name);
  unsigned long hlen = major == 1 ? (unsigned long)pre[8] | (unsigned long)pre[9] << 8
                                  : (unsigned long)pre[8] | (unsigned long)pre[9] << 8 |
                                        (unsigned long)pre[10] << 16 | (unsigned long)pre[11] << 24;
  if (hlen > FROND__NPY_HEADER_MAX)
    return frond__fail(err, FROND_ERR_PARSE, "%s: .npy header length %lu is more than %d bytes",
                       name, hlen, FROND__NPY_HEADER_MAX);
  char *text = malloc(hlen + 1);
  if (!text) return frond__fail(err, FROND_ERR_NOMEM, "%s: out of memory", name);
  rc = read_exact(r->f, text, hlen, &got);
  if (rc <= 0) {
    free(text);
    if (rc < 0) return io_error(err, name, "read error", errno);
    return frond__fail(err, FROND_ERR_PARSE,
                       "%s: truncated .npy header: %zu of the %lu bytes its length says", name, got,
                       hlen);
  }
  header h;
  memset(&h, 0, sizeof h);
  frond_status st = parse_dict(text, hlen, name, &h, err);
  free(text);
  if (st) return st;

  if (strcmp(h.descr, "<f8") != 0)
    return frond__fail(err, FROND_ERR_UNSUPPORTED,
                       "%s: dtype '%s' is not float64 little-endian ('<f8'); convert with "
                       "a.astype('<f8')",
                       name, h.descr);
  char shape[64 * 4];
  shape_text(shape, sizeof shape, h.dims, h.ndim);
  if (h.ndim != 2)
    return frond__fail(err, FROND_ERR_PARSE, "%s: %d-D array, shape %s: expected 2-D (rows, %s)",
                       name, h.ndim, shape, columns_wanted(mode));
  if (!columns_fit(mode, h.dims[1]))
    return frond__fail(err, FROND_ERR_PARSE, "%s: shape %s: expected %s", name, shape,
                       columns_wanted(mode));
  long long rows = h.dims[0], cols = h.dims[1];
  if (rows > INT64_MAX / 8 / cols)
    return frond__fail(err, FROND_ERR_RANGE, "%s: shape %s: too many numbers", name, shape);
  r->rows = rows;
  r->cols = (int)cols;
  r->fortran = h.fortran;
  r->data_at = (long long)(8 + lenbytes + hlen);

  /* A regular file's size tells a truncated or padded file before any work. */
  struct stat sb;
  long long pos = ftello(r->f);
  if (fstat(fileno(r->f), &sb) == 0 && S_ISREG(sb.st_mode) && pos >= 0) {
    r->regular = 1;
    r->data_at = pos;
    long long have = (long long)sb.st_size - pos, need = rows * cols * 8;
    if (have < need) return truncated(name, have, rows, cols, err);
    if (have > need)
      return frond__fail(err, FROND_ERR_PARSE,
                         "%s: %lld bytes after the data that shape %s holds", name, have - need,
                         shape);
  }
  return FROND_OK;
}

frond_status frond__npy_open(frond__npy_in **out, FILE *f, const char *name, frond_read_mode mode,
                             frond_error *err)
{
  frond_error_clear(err);
  if (!name) name = "(stream)";
  if (!out) return frond__fail(err, FROND_ERR_INVALID, "%s: npy_open: out is NULL", name);
  *out = NULL;
  if (!f) return frond__fail(err, FROND_ERR_INVALID, "%s: npy_open: stream is NULL", name);
  if (mode != FROND_READ_XY && mode != FROND_READ_XYF && mode != FROND_READ_XYF_ANY &&
      mode != FROND__NPY_SITES)
    return frond__fail(err, FROND_ERR_INVALID, "%s: npy_open: unknown mode %d", name, (int)mode);
  frond__npy_in *r = calloc(1, sizeof *r);
  if (!r) return frond__fail(err, FROND_ERR_NOMEM, "%s: out of memory", name);
  r->f = f;
  r->name = name;
  frond_status st = open_header(r, mode, err);
  if (st) {
    free(r);
    return st;
  }
  *out = r;
  return FROND_OK;
}

frond_index frond__npy_rows(const frond__npy_in *r) { return r ? r->rows : 0; }
int frond__npy_columns(const frond__npy_in *r) { return r ? r->cols : 0; }
int frond__npy_fortran(const frond__npy_in *r) { return r ? r->fortran : 0; }

void frond__npy_close(frond__npy_in **r)
{
  if (!r) return;
  free(*r);
  *r = NULL;
}



/* The first non-finite number of v (m rows of cols, from row first), as an error. */
static frond_status check_finite(const frond__npy_in *r, const double *v, frond_index m, int cols,
                                 frond_index first, int column0, frond_error *err)
{
  for (size_t k = 0; k < (size_t)m * (size_t)cols; k++)
    if (!isfinite(v[k])) {
      frond_index row = first + (frond_index)(k / (size_t)cols);
      int col = column0 + (int)(k % (size_t)cols);
      return frond__fail(err, FROND_ERR_PARSE,
                         "%s: row %lld, column %d (numbered from 0): non-finite value %s", r->name,
                         (long long)row, col, isnan(v[k]) ? "nan" : v[k] > 0 ? "inf" : "-inf");
    }
  return FROND_OK;
}

/* Rows [first, first + m) of column c of a Fortran-order array into dst (stride cols). */
static frond_status read_column_part(frond__npy_in *r, int c, frond_index first, frond_index m,
                                     double *dst, int stride, double *scratch, frond_error *err)
{
  long long at = r->data_at + 8 * ((long long)c * r->rows + first);
  if (fseeko(r->f, (off_t)at, SEEK_SET) != 0) return io_error(err, r->name, "cannot seek", errno);
  size_t got;
  int rc = read_exact(r->f, scratch, sizeof(double) * (size_t)m, &got);
  if (rc < 0) return io_error(err, r->name, "read error", errno);
  if (rc == 0) return truncated(r->name, at - r->data_at + (long long)got, r->rows, r->cols, err);
  from_little(scratch, (size_t)m);
  frond_status st = check_finite(r, scratch, m, 1, first, c, err);
  if (st) return st;
  for (frond_index i = 0; i < m; i++) dst[(size_t)i * (size_t)stride] = scratch[i];
  return FROND_OK;
}

frond_status frond__npy_next(frond__npy_in *r, frond_index max, double *rows, frond_index *got,
                             frond_error *err)
{
  frond_error_clear(err);
  if (got) *got = 0;
  if (!r || !rows || !got || max < 1)
    return frond__fail(err, FROND_ERR_INVALID, "npy_next: %s",
                       !r ? "reader is NULL" : max < 1 ? "max < 1" : "rows or got is NULL");
  if (r->sticky) return frond__fail(err, r->sticky, "%s: read again after an error", r->name);
  if (r->rows == 0) {
    r->sticky = FROND_ERR_PARSE;
    return frond__fail(err, FROND_ERR_PARSE, "%s: no data points", r->name);
  }
  if (r->fortran && !r->regular) {
    r->sticky = FROND_ERR_UNSUPPORTED;
    return frond__fail(err, FROND_ERR_UNSUPPORTED,
                       "%s: a fortran_order array is read in batches from a file, not a pipe; "
                       "save it with numpy.ascontiguousarray", r->name);
  }
  frond_index m = r->rows - r->next < max ? r->rows - r->next : max;
  frond_status st = FROND_OK;
  if (m > 0 && !r->fortran) {
    size_t n;
    int rc = read_exact(r->f, rows, sizeof(double) * (size_t)m * (size_t)r->cols, &n);
    if (rc < 0) st = io_error(err, r->name, "read error", errno);
    else if (rc == 0)
      st = truncated(r->name, 8 * (long long)r->next * r->cols + (long long)n, r->rows, r->cols, err);
    if (!st) {
      from_little(rows, (size_t)m * (size_t)r->cols);
      st = check_finite(r, rows, m, r->cols, r->next, 0, err);
    }
  } else if (m > 0) {
    double *scratch = frond__malloc_array(m, sizeof *scratch);
    if (!scratch) st = frond__fail(err, FROND_ERR_NOMEM, "%s: out of memory", r->name);
    for (int c = 0; !st && c < r->cols; c++)
      st = read_column_part(r, c, r->next, m, rows + c, r->cols, scratch, err);
    free(scratch);
  }
  if (!st && m == 0 && !r->regular) {
    /* a pipe: nothing may follow the data */
    if (getc(r->f) != EOF)
      st = frond__fail(err, FROND_ERR_PARSE, "%s: bytes after the data that shape (%lld, %d) holds",
                       r->name, (long long)r->rows, r->cols);
    else if (ferror(r->f))
      st = io_error(err, r->name, "read error", errno);
  }
  if (st) {
    r->sticky = st;
    return st;
  }
  r->next += m;
  *got = m;
  return FROND_OK;
}

/* ---- whole point files ---------------------------------------------------------------------- */

static long long row_of(const void *ctx, frond_index i)
{
  (void)ctx;
  return i;
}

/* Rows of the C-order array in chunks, spread into xy and vals (row-major). */
static frond_status read_rows_c(frond__npy_in *r, double *xy, double *vals, frond_error *err)
{
  int cols = r->cols, nv = cols - 2;
  frond_index chunk = r->rows < CHUNK_ROWS ? r->rows : CHUNK_ROWS;
  double *buf = frond__malloc_array(chunk * cols, sizeof *buf);
  if (!buf) return frond__fail(err, FROND_ERR_NOMEM, "%s: out of memory", r->name);
  frond_status st = FROND_OK;
  for (frond_index done = 0; !st && done < r->rows;) {
    frond_index m;
    st = frond__npy_next(r, chunk, buf, &m, err);
    for (frond_index i = 0; !st && i < m; i++) {
      const double *row = buf + (size_t)i * (size_t)cols;
      xy[2 * (done + i)] = row[0];
      xy[2 * (done + i) + 1] = row[1];
      for (int s = 0; s < nv; s++) vals[(size_t)(done + i) * (size_t)nv + (size_t)s] = row[2 + s];
    }
    done += m;
  }
  free(buf);
  return st;
}

/* The Fortran-order array column by column, in order: no seeks, so a pipe does too. */
static frond_status read_rows_fortran(frond__npy_in *r, double *xy, double *vals, frond_error *err)
{
  int cols = r->cols, nv = cols - 2;
  frond_index chunk = r->rows < CHUNK_ROWS ? r->rows : CHUNK_ROWS;
  double *buf = frond__malloc_array(chunk, sizeof *buf);
  if (!buf) return frond__fail(err, FROND_ERR_NOMEM, "%s: out of memory", r->name);
  frond_status st = FROND_OK;
  for (int c = 0; !st && c < cols; c++)
    for (frond_index done = 0; !st && done < r->rows; done += chunk) {
      frond_index m = r->rows - done < chunk ? r->rows - done : chunk;
      size_t got;
      int rc = read_exact(r->f, buf, sizeof(double) * (size_t)m, &got);
      if (rc < 0) st = io_error(err, r->name, "read error", errno);
      else if (rc == 0)
        st = truncated(r->name, 8 * ((long long)c * r->rows + done) + (long long)got, r->rows, cols,
                       err);
      if (st) break;
      from_little(buf, (size_t)m);
      if ((st = check_finite(r, buf, m, 1, done, c, err)) != FROND_OK) break;
      double *dst = c < 2 ? xy + c : vals + (c - 2);
      size_t stride = c < 2 ? 2 : (size_t)nv;
      for (frond_index i = 0; i < m; i++) dst[(size_t)(done + i) * stride] = buf[i];
    }
  free(buf);
  if (!st && !r->regular) {
    if (getc(r->f) != EOF)
      st = frond__fail(err, FROND_ERR_PARSE, "%s: bytes after the data that shape (%lld, %d) holds",
                       r->name, (long long)r->rows, r->cols);
    else if (ferror(r->f))
      st = io_error(err, r->name, "read error", errno);
  }
  return st;
}

frond_status frond__npy_read_points(frond_points **out, FILE *f, const char *name,
                                    frond_read_mode mode, unsigned flags, frond_error *err)
{
  frond_error_clear(err);
  if (!name) name = "(stream)";
  if (!out) return frond__fail(err, FROND_ERR_INVALID, "%s: npy_read_points: out is NULL", name);
  *out = NULL;
  if (flags & ~(unsigned)FROND_READ_MERGE_DUPLICATES)
    return frond__fail(err, FROND_ERR_INVALID, "%s: npy_read_points: unknown flags 0x%x", name,
                       flags);
  frond__npy_in *r = NULL;
  frond_status st = frond__npy_open(&r, f, name, mode, err);
  if (st) return st;
  frond_index n = r->rows;
  int nv = r->cols - 2;
  if (mode == FROND__NPY_SITES) mode = nv == 0 ? FROND_READ_XY : FROND_READ_XYF_ANY;
  double *xy = frond__malloc_array(2 * n, sizeof *xy);
  double *vals = nv > 0 ? frond__malloc_array(n * nv, sizeof *vals) : NULL;
  if (!xy || (nv > 0 && !vals)) {
    st = frond__fail(err, FROND_ERR_NOMEM, "%s: out of memory for %lld points", name, (long long)n);
  } else if (n > 0) {
    st = r->fortran ? read_rows_fortran(r, xy, vals, err) : read_rows_c(r, xy, vals, err);
    if (!st && !r->fortran) { /* the end of a pipe */
      frond_index m;
      double spare[8];
      st = frond__npy_next(r, 1, spare, &m, err);
    }
  }
  frond__npy_close(&r);
  if (st) {
    free(xy);
    free(vals);
    return st;
  }
  frond__rows_built b = {n, nv, xy, vals, mode, flags, name, "rows", " (numbered from 0)", row_of, NULL};
  return frond__points_from_rows(out, &b, err);
}

/* ---- writing -------------------------------------------------------------------------------- */

int frond__npy_header(char *buf, frond_index rows, int cols)
{
  if (rows < 0 || cols < 1 || cols > 1000000) return -1;
  const int hlen = FROND__NPY_HEADER_BYTES - 10;
  char dict[FROND__NPY_HEADER_BYTES];
  int k = snprintf(dict, sizeof dict, "{'descr': '<f8', 'fortran_order': False, 'shape': (%lld, %d), }",
                   (long long)rows, cols);
  if (k < 0 || k >= hlen) return -1;
  memcpy(buf, MAGIC, sizeof MAGIC);
  buf[6] = 1;
  buf[7] = 0;
  buf[8] = (char)(hlen & 0xff);
  buf[9] = (char)(hlen >> 8);
  memcpy(buf + 10, dict, (size_t)k);
  memset(buf + 10 + k, ' ', (size_t)(hlen - k - 1));
  buf[FROND__NPY_HEADER_BYTES - 1] = '\n';
  return 0;
}

frond_status frond__npy_write_header(FILE *f, const char *name, frond_index rows, int cols,
                                     frond_error *err)
{
  if (!name) name = "(stream)";
  char buf[FROND__NPY_HEADER_BYTES];
  if (!f || frond__npy_header(buf, rows, cols) != 0)
    return frond__fail(err, FROND_ERR_INVALID, "%s: npy_write_header: bad arguments", name);
  if (fwrite(buf, 1, sizeof buf, f) != sizeof buf) return io_error(err, name, "write error", errno);
  return FROND_OK;
}

frond_status frond__npy_write_rows(FILE *f, const char *name, frond_index rows, int cols,
                                   const double *v, frond_error *err)
{
  if (!name) name = "(stream)";
  if (!f || rows < 0 || cols < 1 || (rows > 0 && !v))
    return frond__fail(err, FROND_ERR_INVALID, "%s: npy_write_rows: bad arguments", name);
  size_t n = (size_t)rows * (size_t)cols;
  if (host_little()) {
    if (fwrite(v, sizeof(double), n, f) != n) return io_error(err, name, "write error", errno);
    return FROND_OK;
  }
  double buf[512];
  for (size_t k = 0; k < n; k += 512) {
    size_t m = n - k < 512 ? n - k : 512;
    memcpy(buf, v + k, m * sizeof(double));
    from_little(buf, m); /* the same swap */
    if (fwrite(buf, sizeof(double), m, f) != m) return io_error(err, name, "write error", errno);
  }
  return FROND_OK;
}

frond_status frond__npy_set_rows(FILE *f, const char *name, frond_index rows, int cols,
                                 frond_error *err)
{
  if (!name) name = "(stream)";
  char buf[FROND__NPY_HEADER_BYTES];
  if (!f || frond__npy_header(buf, rows, cols) != 0)
    return frond__fail(err, FROND_ERR_INVALID, "%s: npy_set_rows: bad arguments", name);
  if (fflush(f) != 0) return io_error(err, name, "write error", errno);
  if (fseeko(f, 0, SEEK_SET) != 0) return io_error(err, name, "cannot seek", errno);
  if (fwrite(buf, 1, sizeof buf, f) != sizeof buf) return io_error(err, name, "write error", errno);
  if (fseeko(f, 0, SEEK_END) != 0) return io_error(err, name, "cannot seek", errno);
  return FROND_OK;
}
