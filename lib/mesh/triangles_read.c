/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Text reader for triangle lists: rows "i j k" of 0-based vertex indices
 * (frond leaf's triangles.txt). */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/internal.h"
#include "core/lines.h"
#include "frond/mesh.h"
#include "frond/points.h"

/* The same line limit as the point files beside it; a block holds a whole
 * accepted line plus its "\r\n". */
#define TRI_BLOCK 65536
#define TRI_LINE_MAX FROND_READ_LINE_MAX

typedef struct tri_in {
  frond__lines in;
  frond_index nvertices;
  frond_index n, cap; /* triangles read, room for */
  frond_index *tri;
} tri_in;

static frond_status tri_line(tri_in *r, char *line, size_t len)
{
  if (len > 0 && line[len - 1] == '\r') len--;
  size_t scan = len > TRI_LINE_MAX ? TRI_LINE_MAX + 1 : len;
  const unsigned char *bad = frond__find_binary((const unsigned char *)line, scan);
  if (bad)
    return frond__fail(r->in.err, FROND_ERR_PARSE, "%s:%lld: binary data (byte 0x%02x)", r->in.name,
                       r->in.line, *bad);
  if (len > TRI_LINE_MAX)
    return frond__fail(r->in.err, FROND_ERR_PARSE, "%s:%lld: line longer than %d bytes", r->in.name,
                       r->in.line, TRI_LINE_MAX);
  char *p = line, *e = line + len;
  if (r->in.line == 1 && len >= 3 && memcmp(p, "\xef\xbb\xbf", 3) == 0) p += 3; /* UTF-8 BOM */
  char *hash = memchr(p, '#', (size_t)(e - p));
  if (hash) e = hash;

  double v[3];
  int k = 0; /* fields on the line; only the first three are parsed */
  for (;;) {
    while (p < e && frond__is_sep(*p)) p++;
    if (p == e) break;
    char *t = p;
    while (p < e && !frond__is_sep(*p)) p++;
    if (k < 3) {
      /* Writable: *p is a separator, '#', '\r', '\n' or the spare byte after the block. */
      char saved = *p;
      *p = '\0';
      frond_status st = frond__lines_number(&r->in, t, (size_t)(p - t), "vertex index", &v[k]);
      *p = saved;
      if (st) return st;
    }
    k++;
  }
  if (k == 0) return FROND_OK;
  if (k != 3)
    return frond__fail(r->in.err, FROND_ERR_PARSE,
                       "%s:%lld: expected 3 numbers (vertex indices i j k), found %d", r->in.name,
                       r->in.line, k);
  if (r->n == r->cap) {
    frond_index cap = r->cap ? 2 * r->cap : 1024;
    frond_index *t = (size_t)cap <= SIZE_MAX / (3 * sizeof *t)
                         ? realloc(r->tri, (size_t)cap * 3 * sizeof *t)
                         : NULL;
    if (!t)
      return frond__fail(r->in.err, FROND_ERR_NOMEM, "%s:%lld: out of memory after %lld triangles",
                         r->in.name, r->in.line, (long long)r->n);
    r->tri = t;
    r->cap = cap;
  }
  for (int c = 0; c < 3; c++) {
    /* a vertex index is a whole number naming a vertex, never truncated */
    if (!(v[c] >= 0 && v[c] < (double)r->nvertices && v[c] == floor(v[c])))
      return frond__fail(r->in.err, FROND_ERR_PARSE,
                         "%s:%lld: triangle %lld: vertex '%.17g' is not a node index (0 to %lld)",
                         r->in.name, r->in.line, (long long)r->n + 1, v[c],
                         (long long)r->nvertices - 1);
    r->tri[3 * r->n + c] = (frond_index)v[c];
  }
  r->n++;
  return FROND_OK;
}

frond_status frond_mesh_read_triangles_stream(FILE *f, const char *name, frond_index nvertices,
                                              frond_index *ntri, frond_index **tri,
                                              frond_error *err)
{
  frond_error_clear(err);
  if (!name) name = "(stream)";
  if (ntri) *ntri = 0;
  if (tri) *tri = NULL;
  if (!f || !ntri || !tri)
    return frond__fail(err, FROND_ERR_INVALID, "%s: read_triangles: %s is NULL", name,
                       !f ? "the stream" : !ntri ? "ntri" : "tri");
  if (nvertices < 1)
    return frond__fail(err, FROND_ERR_INVALID, "%s: read_triangles: no vertices to index", name);
  tri_in r = {.in = {.f = f, .name = name, .err = err, .block = TRI_BLOCK, .max_line = TRI_LINE_MAX},
              .nvertices = nvertices};
  r.in.buf = malloc(TRI_BLOCK + 1);
  if (!r.in.buf) return frond__fail(err, FROND_ERR_NOMEM, "%s: out of memory", name);
  frond_status st = FROND_OK;
  for (;;) {
    char *line = NULL;
    size_t len = 0;
    int got = frond__lines_next(&r.in, &line, &len);
    if (got <= 0) {
      st = (frond_status)got;
      break;
    }
    if ((st = tri_line(&r, line, len)) != FROND_OK) break;
  }
  free(r.in.buf);
  if (st == FROND_OK && r.n == 0) st = frond__fail(err, FROND_ERR_PARSE, "%s: no triangles", name);
  if (st != FROND_OK) {
    free(r.tri);
    return st;
  }
  frond_index *shrunk = realloc(r.tri, (size_t)r.n * 3 * sizeof *shrunk);
  *tri = shrunk ? shrunk : r.tri;
  *ntri = r.n;
  return FROND_OK;
}

frond_status frond_mesh_read_triangles(const char *path, frond_index nvertices, frond_index *ntri,
                                       frond_index **tri, frond_error *err)
{
  frond_error_clear(err);
  if (ntri) *ntri = 0;
  if (tri) *tri = NULL;
  if (!path) return frond__fail(err, FROND_ERR_INVALID, "read_triangles: path is NULL");
  FILE *f = fopen(path, "rb");
  if (!f) {
    int e = errno;
    return frond__fail(err, FROND_ERR_IO, "%s: cannot open: %s", path,
                       e ? FROND__STRERROR(e) : "unknown error");
  }
  frond_status st = frond_mesh_read_triangles_stream(f, path, nvertices, ntri, tri, err);
  fclose(f);
  return st;
}
