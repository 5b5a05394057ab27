/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* PLY reader for scans: the vertex element's x, y, z, whatever else the file holds.
 *
 * Elements are read in order up to and including the vertex element; what
 * follows it (faces, usually) is not read at all.  ASCII bodies are read one
 * element instance per line, as every common writer lays them out, so that a
 * short or long line is reported where it is instead of shifting every
 * value after it.  Vertex numbers in messages are 0-based, like the indices
 * in a PLY face list. */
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
#include "internal.h"
#include "ply.h"

#define PLY_BLOCK (1 << 18)
#define PLY_LINE_MAX (PLY_BLOCK / 2) /* header lines and ASCII body lines */
#define NAME_SHOW 40

enum { T_I8, T_U8, T_I16, T_U16, T_I32, T_U32, T_F32, T_F64, T_NTYPES };

static const struct ply_type {
  const char *name, *alias;
  unsigned size;
} ply_types[T_NTYPES] = {
  {"char", "int8", 1},    {"uchar", "uint8", 1},  {"short", "int16", 2},   {"ushort", "uint16", 2},
  {"int", "int32", 4},    {"uint", "uint32", 4},  {"float", "float32", 4}, {"double", "float64", 8},
};

typedef struct ply_prop {
  int type;       /* the value type, or the item type of a list */
  int count_type; /* -1 for a scalar */
  int coord;      /* 0, 1, 2 for x, y, z of the vertex element; -1 otherwise */
} ply_prop;

typedef struct ply_element {
  char name[NAME_SHOW + 1]; /* shortened for messages */
  uint64_t count;
  size_t first, nprops; /* into the property array */
  int has_list;
  size_t record; /* bytes per instance when it has no list */
  long long line;
} ply_element;

typedef struct ply_in {
  FILE *f;
  const char *name;
  frond_error *err;
  unsigned char *buf; /* PLY_BLOCK + 1 */
  size_t start, end;
  int eof, io_failed;
  long long line; /* header line, then ASCII body line */
  enum { PLY_ASCII, PLY_LE, PLY_BE } format;
  int swap;
  ply_element *el;
  size_t nel, cap_el;
  ply_prop *prop;
  size_t nprop, cap_prop;
  frond_index n, cap;
  double *xyz;
} ply_in;

static int host_is_little(void)
{
  const uint16_t one = 1;
  unsigned char c;
  memcpy(&c, &one, 1);
  return c == 1;
}

/* Make want <= PLY_BLOCK bytes available from start; returns how many are (fewer only at end of
 * file), or -1 after recording a read error. */
static long fill(ply_in *r, size_t want)
{
  size_t avail = r->end - r->start;
  if (avail >= want || r->eof) return (long)(avail < want ? avail : want);
  memmove(r->buf, r->buf + r->start, avail);
  r->start = 0;
  r->end = avail;
  while (r->end < want && !r->eof) {
    size_t ask = PLY_BLOCK - r->end, got = fread(r->buf + r->end, 1, ask, r->f);
    r->end += got;
    if (got < ask) {
      if (ferror(r->f)) {
        int e = errno;
        frond__fail(r->err, FROND_ERR_IO, "%s: read error: %s", r->name,
                    e ? FROND__STRERROR(e) : "unknown error");
        r->io_failed = 1;
        return -1;
      }
      r->eof = 1;
    }
  }
  return (long)(r->end < want ? r->end : want);
}

/* Next line without "\n" or "\r\n", NUL-terminated in place: 1, 0 at end of file, or an error. */
static int next_line(ply_in *r, char **line, size_t *len)
{
  for (;;) {
    size_t avail = r->end - r->start;
    unsigned char *s = r->buf + r->start, *nl = avail ? memchr(s, '\n', avail) : NULL;
    if (nl || r->eof) {
      if (!nl && avail == 0) return 0;
      size_t k = nl ? (size_t)(nl - s) : avail;
      r->start += nl ? k + 1 : k;
      r->line++;
      if (k > PLY_LINE_MAX)
        return frond__fail(r->err, FROND_ERR_PARSE, "%s:%lld: line longer than %d bytes",
                           r->name, r->line, PLY_LINE_MAX);
      if (k > 0 && s[k - 1] == '\r') k--;
      s[k] = '\0'; /* the '\n', '\r' or the spare byte after the block */
      *line = (char *)s;
      *len = k;
      return 1;
    }
    if (avail > PLY_LINE_MAX + 1)
      return frond__fail(r->err, FROND_ERR_PARSE, "%s:%lld: line longer than %d bytes", r->name,
                         r->line + 1, PLY_LINE_MAX);
    if (fill(r, avail + 1) < 0) return FROND_ERR_IO;
  }
}

static int is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

/* Split s in place into at most max whitespace-separated tokens; returns how many it found
 * (max + 1 when there are more). */
static int split(char *s, char **tok, int max)
{
  int k = 0;
  for (;;) {
    while (is_space(*s)) s++;
    if (!*s) return k;
    if (k == max) return max + 1;
    tok[k++] = s;
    while (*s && !is_space(*s)) s++;
    if (*s) *s++ = '\0';
  }
}

static int type_by_name(const char *s)
{
  for (int t = 0; t < T_NTYPES; t++)
    if (strcmp(s, ply_types[t].name) == 0 || strcmp(s, ply_types[t].alias) == 0) return t;
  return -1;
}

static double load(const unsigned char *p, int type, int swap)
{
  unsigned char b[8];
  unsigned size = ply_types[type].size;
  if (swap)
    for (unsigned i = 0; i < size; i++) b[i] = p[size - 1 - i];
  else
    memcpy(b, p, size);
  switch (type) {
  case T_I8: return (int8_t)b[0];
  case T_U8: return b[0];
  case T_I16: { int16_t v; memcpy(&v, b, 2); return v; }
  case T_U16: { uint16_t v; memcpy(&v, b, 2); return v; }
  case T_I32: { int32_t v; memcpy(&v, b, 4); return v; }
  case T_U32: { uint32_t v; memcpy(&v, b, 4); return v; }
  case T_F32: { float v; memcpy(&v, b, 4); return v; }
  default: { double v; memcpy(&v, b, 8); return v; }
  }
}

static void *grow_array(void *p, size_t *cap, size_t need, size_t size)
{
  if (need <= *cap) return p;
  size_t c = *cap ? 2 * *cap : 16;
  if (c < need) c = need;
  if (c > SIZE_MAX / size) return NULL;
  void *q = realloc(p, c * size);
  if (q) *cap = c;
  return q;
}

/* ---- header ------------------------------------------------------------------------------ */

static frond_status header_error(ply_in *r, const char *what, const char *tok)
{
  return frond__fail(r->err, FROND_ERR_PARSE, "%s:%lld: %s%s%.*s%s", r->name, r->line, what,
                     tok ? " '" : "", NAME_SHOW, tok ? tok : "",
                     tok ? (strlen(tok) > NAME_SHOW ? "...'" : "'") : "");
}

static frond_status header_element(ply_in *r, char **tok, int k)
{
  if (k != 3) return header_error(r, "expected 'element NAME COUNT'", NULL);
  uint64_t count = 0;
  const char *c = tok[2];
  if (!*c) return header_error(r, "bad element count", c);
  for (; *c; c++) {
    if (*c < '0' || *c > '9') return header_error(r, "bad element count", tok[2]);
    if (count > (UINT64_MAX - 9) / 10) return header_error(r, "element count overflows:", tok[2]);
    count = 10 * count + (uint64_t)(*c - '0');
  }
  int is_vertex = strcmp(tok[1], "vertex") == 0;
  for (size_t e = 0; is_vertex && e < r->nel; e++)
    if (strcmp(r->el[e].name, "vertex") == 0)
      return header_error(r, "second vertex element", NULL);
  /* Three doubles per vertex must be addressable, whatever the file claims. */
  if (is_vertex && (count > (uint64_t)INT64_MAX || count > SIZE_MAX / (3 * sizeof(double))))
    return header_error(r, "vertex count overflows:", tok[2]);
  ply_element *el = grow_array(r->el, &r->cap_el, r->nel + 1, sizeof *el);
  if (!el) return frond__fail(r->err, FROND_ERR_NOMEM, "%s: out of memory", r->name);
  r->el = el;
  el = &r->el[r->nel++];
  memset(el, 0, sizeof *el);
  snprintf(el->name, sizeof el->name, "%s", tok[1]);
  el->count = count;
  el->first = r->nprop;
  el->line = r->line;
  return FROND_OK;
}

static frond_status header_property(ply_in *r, char **tok, int k)
{
  if (r->nel == 0) return header_error(r, "property before any element", NULL);
  ply_element *el = &r->el[r->nel - 1];
  ply_prop p = {.count_type = -1, .coord = -1};
  const char *name;
  if (k == 5 && strcmp(tok[1], "list") == 0) {
    if ((p.count_type = type_by_name(tok[2])) < 0) return header_error(r, "unknown type", tok[2]);
    if (p.count_type >= T_F32) return header_error(r, "list count must be an integer type:", tok[2]);
    if ((p.type = type_by_name(tok[3])) < 0) return header_error(r, "unknown type", tok[3]);
    name = tok[4];
    el->has_list = 1;
  } else if (k == 3) {
    if ((p.type = type_by_name(tok[1])) < 0) return header_error(r, "unknown type", tok[1]);
    name = tok[2];
    el->record += ply_types[p.type].size;
  } else {
    return header_error(r, "expected 'property TYPE NAME' or 'property list CTYPE TYPE NAME'",
                        NULL);
  }
  if (strcmp(el->name, "vertex") == 0 && name[0] >= 'x' && name[0] <= 'z' && !name[1]) {
    p.coord = name[0] - 'x';
    if (p.count_type >= 0) return header_error(r, "vertex coordinate is a list:", name);
    for (size_t i = el->first; i < r->nprop; i++)
      if (r->prop[i].coord == p.coord) return header_error(r, "property declared twice:", name);
  }
  ply_prop *pr = grow_array(r->prop, &r->cap_prop, r->nprop + 1, sizeof *pr);
  if (!pr) return frond__fail(r->err, FROND_ERR_NOMEM, "%s: out of memory", r->name);
  r->prop = pr;
  r->prop[r->nprop++] = p;
  el->nprops++;
  return FROND_OK;
}

/* Reads the header up to end_header; returns the index of the vertex element in *vertex. */
static frond_status read_header(ply_in *r, size_t *vertex)
{
  int have_format = 0;
  for (;;) {
    char *line, *tok[6];
    size_t len;
    int got = next_line(r, &line, &len);
    if (got < 0) return (frond_status)got;
    if (got == 0)
      return frond__fail(r->err, FROND_ERR_PARSE, "%s:%lld: header ends without end_header",
                         r->name, r->line);
    for (size_t i = 0; i < len; i++)
      if ((unsigned char)line[i] < 0x20 && !is_space(line[i]))
        return header_error(r, "binary data in the header", NULL);
    int k = split(line, tok, 5);
    if (k == 0) continue;
    frond_status st = FROND_OK;
    if (strcmp(tok[0], "comment") == 0 || strcmp(tok[0], "obj_info") == 0) {
      continue;
    } else if (strcmp(tok[0], "format") == 0) {
      if (k != 3) return header_error(r, "expected 'format TYPE 1.0'", NULL);
      if (have_format) return header_error(r, "second format line", NULL);
      if (strcmp(tok[1], "ascii") == 0) r->format = PLY_ASCII;
      else if (strcmp(tok[1], "binary_little_endian") == 0) r->format = PLY_LE;
      else if (strcmp(tok[1], "binary_big_endian") == 0) r->format = PLY_BE;
      else return header_error(r, "unsupported PLY format", tok[1]);
      if (strcmp(tok[2], "1.0") != 0 && strcmp(tok[2], "1") != 0)
        return header_error(r, "unsupported PLY format version", tok[2]);
      have_format = 1;
    } else if (strcmp(tok[0], "element") == 0) {
      st = header_element(r, tok, k);
    } else if (strcmp(tok[0], "property") == 0) {
      st = header_property(r, tok, k);
    } else if (strcmp(tok[0], "end_header") == 0) {
      break;
    } else {
      st = header_error(r, "unknown header keyword", tok[0]);
    }
    if (st) return st;
  }
  if (!have_format) return header_error(r, "no format line before end_header", NULL);
  r->swap = (r->format == PLY_LE) != host_is_little();
  size_t v = 0;
  while (v < r->nel && strcmp(r->el[v].name, "vertex") != 0) v++;
  if (v == r->nel) return header_error(r, "no vertex element before end_header", NULL);
  const ply_element *el = &r->el[v];
  int seen[3] = {0, 0, 0};
  for (size_t i = el->first; i < el->first + el->nprops; i++)
    if (r->prop[i].coord >= 0) seen[r->prop[i].coord] = 1;
  for (int c = 0; c < 3; c++)
    if (!seen[c])
      return frond__fail(r->err, FROND_ERR_PARSE, "%s:%lld: vertex element has no property %c",
                         r->name, el->line, 'x' + c);
  if (el->count == 0)
    return frond__fail(r->err, FROND_ERR_PARSE, "%s:%lld: no points (vertex count is 0)", r->name,
                       el->line);
  *vertex = v;
  return FROND_OK;
}

/* ---- body -------------------------------------------------------------------------------- */

/* Room for vertex i; grows geometrically so that a count the body does not bear out fails as a
 * truncated file, not as an attempt to allocate what the header claims. */
static frond_status reserve(ply_in *r, uint64_t total)
{
  if (r->n < r->cap) return FROND_OK;
  uint64_t cap = r->cap ? 2 * (uint64_t)r->cap : 65536;
  if (cap > total) cap = total; /* total fits: checked with the header */
  double *x = realloc(r->xyz, (size_t)cap * 3 * sizeof(double));
  if (!x)
    return frond__fail(r->err, FROND_ERR_NOMEM, "%s: out of memory after %lld vertices", r->name,
                       (long long)r->n);
  r->xyz = x;
  r->cap = (frond_index)cap;
  return FROND_OK;
}

static frond_status finite_or_fail(ply_in *r, const double *c, uint64_t i)
{
  for (int k = 0; k < 3; k++)
    if (!isfinite(c[k])) {
      if (r->format == PLY_ASCII)
        return frond__fail(r->err, FROND_ERR_PARSE, "%s:%lld: vertex %llu: non-finite %c = %g",
                           r->name, r->line, (unsigned long long)i, 'x' + k, c[k]);
      return frond__fail(r->err, FROND_ERR_PARSE, "%s: vertex %llu: non-finite %c = %g", r->name,
                         (unsigned long long)i, 'x' + k, c[k]);
    }
  return FROND_OK;
}

static frond_status truncated(ply_in *r, const ply_element *el, uint64_t i)
{
  if (r->io_failed) return FROND_ERR_IO;
  return frond__fail(r->err, FROND_ERR_PARSE,
                     "%s: %s %llu: unexpected end of file (truncated binary body; the header "
                     "declares %llu)",
                     r->name, el->name, (unsigned long long)i, (unsigned long long)el->count);
}

/* Consume nbytes of binary body; returns how many were missing when the file ended first. */
static uint64_t skip(ply_in *r, uint64_t nbytes)
{
  while (nbytes > 0) {
    size_t avail = r->end - r->start;
    if (avail == 0) {
      long got = fill(r, PLY_BLOCK);
      if (got <= 0) return nbytes;
      avail = (size_t)got;
    }
    size_t k = nbytes < avail ? (size_t)nbytes : avail;
    r->start += k;
    nbytes -= k;
  }
  return 0;
}

static frond_status binary_element(ply_in *r, const ply_element *el, int is_vertex)
{
  const ply_prop *props = r->prop + el->first;
  if (!is_vertex && !el->has_list) {
    if (el->record != 0 && el->count > UINT64_MAX / el->record) return truncated(r, el, 0);
    uint64_t total = el->count * el->record, missing = skip(r, total);
    return missing ? truncated(r, el, (total - missing) / el->record) : FROND_OK;
  }
  int fixed = !el->has_list && el->record <= PLY_BLOCK;
  for (uint64_t i = 0; i < el->count; i++) {
    double c[3];
    if (fixed) {
      /* The common case, one fill per vertex: */
      if (fill(r, el->record) < (long)el->record) return truncated(r, el, i);
      const unsigned char *p = r->buf + r->start;
      for (size_t j = 0; j < el->nprops; j++) {
        if (props[j].coord >= 0) c[props[j].coord] = load(p, props[j].type, r->swap);
        p += ply_types[props[j].type].size;
      }
      r->start += el->record;
    } else {
      for (size_t j = 0; j < el->nprops; j++) {
        const ply_prop *q = &props[j];
        if (q->count_type < 0) {
          unsigned size = ply_types[q->type].size;
          if (fill(r, size) < (long)size) return truncated(r, el, i);
          if (q->coord >= 0) c[q->coord] = load(r->buf + r->start, q->type, r->swap);
          r->start += size;
          continue;
        }
        unsigned csize = ply_types[q->count_type].size;
        if (fill(r, csize) < (long)csize) return truncated(r, el, i);
        double count = load(r->buf + r->start, q->count_type, r->swap);
        r->start += csize;
        if (count < 0)
          return frond__fail(r->err, FROND_ERR_PARSE, "%s: %s %llu: negative list count %g",
                             r->name, el->name, (unsigned long long)i, count);
        if (skip(r, (uint64_t)count * ply_types[q->type].size)) return truncated(r, el, i);
      }
    }
    if (is_vertex) {
      frond_status st = finite_or_fail(r, c, i);
      if (!st) st = reserve(r, el->count);
      if (st) return st;
      memcpy(r->xyz + 3 * r->n++, c, sizeof c);
    }
  }
  return FROND_OK;
}

static frond_status ascii_value(ply_in *r, const ply_element *el, uint64_t i, char *t, double *v)
{
  size_t len = strlen(t);
  if (frond__parse_decimal(t, t + len, v)) return FROND_OK;
  char *end = NULL;
  const char *q = t + (*t == '+' || *t == '-');
  if (!(q[0] == '0' && (q[1] == 'x' || q[1] == 'X'))) *v = strtod(t, &end);
  if (end == t + len) return FROND_OK;
  return frond__fail(r->err, FROND_ERR_PARSE, "%s:%lld: %s %llu: not a number: '%.*s%s'", r->name,
                     r->line, el->name, (unsigned long long)i, NAME_SHOW, t,
                     len > NAME_SHOW ? "..." : "");
}

static frond_status ascii_element(ply_in *r, const ply_element *el, int is_vertex)
{
  const ply_prop *props = r->prop + el->first;
  for (uint64_t i = 0; i < el->count; i++) {
    char *line, *p;
    size_t len;
    int got;
    do {
      got = next_line(r, &line, &len);
      if (got < 0) return (frond_status)got;
      if (got == 0)
        return frond__fail(r->err, FROND_ERR_PARSE,
                           "%s:%lld: %s %llu: unexpected end of file (the header declares %llu)",
                           r->name, r->line, el->name, (unsigned long long)i,
                           (unsigned long long)el->count);
      p = line;
      while (is_space(*p)) p++;
    } while (!*p); /* blank lines */
    double c[3];
    for (size_t j = 0; j < el->nprops; j++) {
      const ply_prop *q = &props[j];
      uint64_t items = 1;
      if (q->count_type >= 0) {
        char *t = p;
        while (*p >= '0' && *p <= '9') p++;
        if (p == t || (*p && !is_space(*p)) || p - t > 19)
          return frond__fail(r->err, FROND_ERR_PARSE, "%s:%lld: %s %llu: bad list count", r->name,
                             r->line, el->name, (unsigned long long)i);
        items = strtoull(t, NULL, 10);
      }
      for (uint64_t m = 0; m < items; m++) {
        while (is_space(*p)) p++;
        if (!*p)
          return frond__fail(r->err, FROND_ERR_PARSE,
                             "%s:%lld: %s %llu: the line ends before the last property",
                             r->name, r->line, el->name, (unsigned long long)i);
        char *t = p;
        while (*p && !is_space(*p)) p++;
        if (q->coord >= 0) {
          char saved = *p;
          *p = '\0';
          frond_status st = ascii_value(r, el, i, t, &c[q->coord]);
          *p = saved;
          if (st) return st;
        }
      }
      while (is_space(*p)) p++;
    }
    if (*p)
      return frond__fail(r->err, FROND_ERR_PARSE,
                         "%s:%lld: %s %llu: more values than the header declares", r->name,
                         r->line, el->name, (unsigned long long)i);
    if (is_vertex) {
      frond_status st = finite_or_fail(r, c, i);
      if (!st) st = reserve(r, el->count);
      if (st) return st;
      memcpy(r->xyz + 3 * r->n++, c, sizeof c);
    }
  }
  return FROND_OK;
}

frond_status frond__ply_read(FILE *f, const char *name, frond_index *n, double **xyz,
                             frond_error *err)
{
  ply_in r = {.f = f, .name = name, .err = err, .line = 1};
  r.buf = malloc(PLY_BLOCK + 1);
  if (!r.buf) return frond__fail(err, FROND_ERR_NOMEM, "%s: out of memory", name);
  size_t vertex = 0;
  frond_status st = read_header(&r, &vertex);
  for (size_t e = 0; st == FROND_OK && e <= vertex; e++)
    st = r.format == PLY_ASCII ? ascii_element(&r, &r.el[e], e == vertex)
                               : binary_element(&r, &r.el[e], e == vertex);
  free(r.buf);
  free(r.el);
  free(r.prop);
  if (st) {
    free(r.xyz);
    return st;
  }
  *n = r.n;
  *xyz = r.xyz;
  return FROND_OK;
}
