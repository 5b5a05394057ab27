/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Surface writers: binary PLY for MeshLab, VTK XML .vtu for ParaView. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "decimal.h"
#include "frond/scan.h"
#include "internal.h"

#define OUT_BLOCK (1 << 20)
#define OUT_ITEM 64 /* the longest single item put at once (a number, a short tag) */
#define FIELD_NAME_MAX 255

/* Output through our own large buffer: one fwrite per megabyte, and the first failure kept. */
typedef struct out {
  FILE *f;
  char *buf;
  size_t len;
  int errnum, failed;
} out;

static void out_flush(out *o)
{
  if (o->len && !o->failed && fwrite(o->buf, 1, o->len, o->f) != o->len) {
    o->failed = 1;
    o->errnum = errno;
  }
  o->len = 0;
}

static char *out_room(out *o, size_t k)
{
  if (o->len + k > OUT_BLOCK) out_flush(o);
  return o->buf + o->len;
}

static void out_str(out *o, const char *s)
{
  size_t k = strlen(s);
  memcpy(out_room(o, k), s, k); /* k < OUT_BLOCK: only fixed tags and header lines come here */
  o->len += k;
}

static void out_double(out *o, double v, char after)
{
  char *s = out_room(o, OUT_ITEM);
  size_t k = frond__format_shortest(s, v);
  s[k++] = after;
  o->len += k;
}

static void out_uint(out *o, uint64_t v, char after)
{
  char *s = out_room(o, OUT_ITEM);
  size_t k = frond__put_uint(s, v);
  s[k++] = after;
  o->len += k;
}

/* Little-endian bytes whatever the host's order. */
static void out_le(out *o, uint64_t bits, int nbytes)
{
  unsigned char *s = (unsigned char *)out_room(o, 8);
  for (int i = 0; i < nbytes; i++) s[i] = (unsigned char)(bits >> (8 * i));
  o->len += (size_t)nbytes;
}

static void out_f64(out *o, double v)
{
  uint64_t bits;
  memcpy(&bits, &v, sizeof bits);
  out_le(o, bits, 8);
}

/* ---- validation and the file ------------------------------------------------------------ */

static int valid_name(const char *s)
{
  if (!((*s >= 'A' && *s <= 'Z') || (*s >= 'a' && *s <= 'z') || *s == '_')) return 0;
  size_t k = 1;
  for (; s[k]; k++)
    if (!((s[k] >= 'A' && s[k] <= 'Z') || (s[k] >= 'a' && s[k] <= 'z') ||
          (s[k] >= '0' && s[k] <= '9') || s[k] == '_'))
      return 0;
  return k <= FIELD_NAME_MAX;
}

static frond_status validate(const char *path, const frond_surface_data *s, int ply,
                             frond_error *err)
{
  const char *fn = ply ? "surface_write_ply" : "surface_write_vtu";
  if (!path) return frond__fail(err, FROND_ERR_INVALID, "%s: path is NULL", fn);
  if (!s) return frond__fail(err, FROND_ERR_INVALID, "%s: %s: surface is NULL", path, fn);
  if (s->nvertices < 0 || s->ntriangles < 0 || s->nfields < 0)
    return frond__fail(err, FROND_ERR_INVALID,
                       "%s: %s: negative size (nvertices %lld, ntriangles %lld, nfields %d)",
                       path, fn, (long long)s->nvertices, (long long)s->ntriangles, s->nfields);
  if ((s->nvertices > 0 && !s->xyz) || (s->ntriangles > 0 && !s->triangles) ||
      (s->nfields > 0 && (!s->field_names || !s->fields)))
    return frond__fail(err, FROND_ERR_INVALID, "%s: %s: %s is NULL", path, fn,
                       s->nvertices > 0 && !s->xyz            ? "xyz"
                       : s->ntriangles > 0 && !s->triangles ? "triangles"
                       : !s->field_names                    ? "field_names"
                                                            : "fields");
  /* PLY faces hold int indices. */
  if (ply && s->nvertices > (frond_index)INT32_MAX + 1)
    return frond__fail(err, FROND_ERR_INVALID,
                       "%s: %s: %lld vertices do not fit PLY's int vertex indices", path, fn,
                       (long long)s->nvertices);
  for (int k = 0; k < s->nfields; k++) {
    const char *name = s->field_names[k];
    if (!name || !valid_name(name))
      return frond__fail(err, FROND_ERR_INVALID,
                         "%s: %s: field %d: bad name '%.40s' (want [A-Za-z_][A-Za-z0-9_]*, at "
                         "most %d characters)",
                         path, fn, k, name ? name : "(null)", FIELD_NAME_MAX);
    if (ply && (!strcmp(name, "x") || !strcmp(name, "y") || !strcmp(name, "z")))
      return frond__fail(err, FROND_ERR_INVALID,
                         "%s: %s: field %d: name '%s' clashes with a vertex coordinate", path, fn,
                         k, name);
    for (int j = 0; j < k; j++)
      if (strcmp(s->field_names[j], name) == 0)
        return frond__fail(err, FROND_ERR_INVALID, "%s: %s: fields %d and %d are both named '%s'",
                           path, fn, j, k, name);
    if (s->nvertices > 0 && !s->fields[k])
      return frond__fail(err, FROND_ERR_INVALID, "%s: %s: field %d ('%s') is NULL", path, fn, k,
                         name);
  }
  for (frond_index i = 0; i < 3 * s->nvertices; i++)
    if (!isfinite(s->xyz[i]))
      return frond__fail(err, FROND_ERR_INVALID, "%s: %s: vertex %lld: non-finite coordinate",
                         path, fn, (long long)(i / 3));
  for (frond_index t = 0; t < 3 * s->ntriangles; t++)
    if (s->triangles[t] < 0 || s->triangles[t] >= s->nvertices)
      return frond__fail(err, FROND_ERR_INVALID,
                         "%s: %s: triangle %lld: vertex index %lld outside [0, %lld)", path, fn,
                         (long long)(t / 3), (long long)s->triangles[t],
                         (long long)s->nvertices);
  return FROND_OK;
}

static frond_status open_out(out *o, const char *path, frond_error *err)
{
  memset(o, 0, sizeof *o);
  o->buf = malloc(OUT_BLOCK);
  if (!o->buf) return frond__fail(err, FROND_ERR_NOMEM, "%s: out of memory", path);
  o->f = fopen(path, "wb");
  if (!o->f) {
    int e = errno;
    free(o->buf);
    return frond__fail(err, FROND_ERR_IO, "%s: cannot open for writing: %s", path,
                       e ? FROND__STRERROR(e) : "unknown error");
  }
  return FROND_OK;
}

/* Flush, close, and report the first failure: a full disk often shows only at fclose. */
static frond_status close_out(out *o, const char *path, frond_error *err)
{
  out_flush(o);
  if (!o->failed && (fflush(o->f) != 0 || ferror(o->f))) o->failed = 1, o->errnum = errno;
  if (fclose(o->f) != 0 && !o->failed) o->failed = 1, o->errnum = errno;
  free(o->buf);
  if (o->failed)
    return frond__fail(err, FROND_ERR_IO, "%s: write error: %s", path,
                       o->errnum ? FROND__STRERROR(o->errnum) : "unknown error");
  return FROND_OK;
}

/* ---- writers ----------------------------------------------------------------------------- */

frond_status frond_surface_write_ply(const char *path, const frond_surface_data *s,
                                     frond_error *err)
{
  frond_error_clear(err);
  out o;
  frond_status st = validate(path, s, 1, err);
  if (st || (st = open_out(&o, path, err)) != FROND_OK) return st;
  char line[FIELD_NAME_MAX + 64];
  snprintf(line, sizeof line,
           "ply\nformat binary_little_endian 1.0\ncomment frond %s\nelement vertex %lld\n",
           frond_version(), (long long)s->nvertices);
  out_str(&o, line);
  out_str(&o, "property double x\nproperty double y\nproperty double z\n");
  for (int k = 0; k < s->nfields; k++) {
    snprintf(line, sizeof line, "property double %s\n", s->field_names[k]);
    out_str(&o, line);
  }
  snprintf(line, sizeof line,
           "element face %lld\nproperty list uchar int vertex_indices\nend_header\n",
           (long long)s->ntriangles);
  out_str(&o, line);
  for (frond_index i = 0; i < s->nvertices; i++) {
    for (int c = 0; c < 3; c++) out_f64(&o, s->xyz[3 * i + c]);
    for (int k = 0; k < s->nfields; k++) out_f64(&o, s->fields[k][i]);
  }
  for (frond_index t = 0; t < s->ntriangles; t++) {
    out_le(&o, 3, 1);
    for (int c = 0; c < 3; c++) out_le(&o, (uint32_t)(int32_t)s->triangles[3 * t + c], 4);
  }
  return close_out(&o, path, err);
}

frond_status frond_surface_write_vtu(const char *path, const frond_surface_data *s,
                                     frond_error *err)
{
  frond_error_clear(err);
  out o;
  frond_status st = validate(path, s, 0, err);
  if (st || (st = open_out(&o, path, err)) != FROND_OK) return st;
  char line[FIELD_NAME_MAX + 128];
  out_str(&o, "<?xml version=\"1.0\"?>\n"
              "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
              "  <UnstructuredGrid>\n");
  snprintf(line, sizeof line, "    <Piece NumberOfPoints=\"%lld\" NumberOfCells=\"%lld\">\n",
           (long long)s->nvertices, (long long)s->ntriangles);
  out_str(&o, line);
  if (s->nfields > 0) {
    snprintf(line, sizeof line, "      <PointData Scalars=\"%s\">\n", s->field_names[0]);
    out_str(&o, line);
    for (int k = 0; k < s->nfields; k++) {
      snprintf(line, sizeof line,
               "        <DataArray type=\"Float64\" Name=\"%s\" format=\"ascii\">\n",
               s->field_names[k]);
      out_str(&o, line);
      for (frond_index i = 0; i < s->nvertices; i++)
        out_double(&o, s->fields[k][i], i % 6 == 5 || i == s->nvertices - 1 ? '\n' : ' ');
      out_str(&o, "        </DataArray>\n");
    }
    out_str(&o, "      </PointData>\n");
  }
  out_str(&o, "      <Points>\n"
              "        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (frond_index i = 0; i < 3 * s->nvertices; i++)
    out_double(&o, s->xyz[i], i % 3 == 2 ? '\n' : ' ');
  out_str(&o, "        </DataArray>\n      </Points>\n      <Cells>\n"
              "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
  for (frond_index t = 0; t < 3 * s->ntriangles; t++)
    out_uint(&o, (uint64_t)s->triangles[t], t % 3 == 2 ? '\n' : ' ');
  out_str(&o, "        </DataArray>\n"
              "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
  for (frond_index t = 0; t < s->ntriangles; t++)
    out_uint(&o, 3 * (uint64_t)(t + 1), t % 12 == 11 || t == s->ntriangles - 1 ? '\n' : ' ');
  out_str(&o, "        </DataArray>\n"
              "        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
  for (frond_index t = 0; t < s->ntriangles; t++) {
    memcpy(out_room(&o, 2), t % 32 == 31 || t == s->ntriangles - 1 ? "5\n" : "5 ", 2);
    o.len += 2;
  }
  out_str(&o, "        </DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n"
              "</VTKFile>\n");
  return close_out(&o, path, err);
}
