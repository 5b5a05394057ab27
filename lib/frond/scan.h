/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Scan point clouds in, display surfaces out.
 *
 * Scanners and CloudCompare write PLY; most other tools write x y z text.
 * frond_scan_read reads either (PLY is recognised by its "ply" magic line,
 * not by the file name) into an n x 3 array of doubles.  The surface
 * writers write a triangle mesh with per-vertex scalar fields for MeshLab
 * (PLY) and ParaView (VTK XML unstructured grid, .vtu). */
#ifndef FROND_SCAN_H
#define FROND_SCAN_H

#include <stdio.h>

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Read a scan: PLY (format ascii 1.0, binary_little_endian 1.0 or
 * binary_big_endian 1.0; the vertex element's x, y, z properties of any
 * numeric type; other elements and properties are skipped) or text rows of
 * at least 3 numbers "x y z [...]" (extra columns, such as normals or colour,
 * are ignored unparsed; '#' comments and blank lines are skipped; separators
 * spaces, tabs or commas; lines up to 65536 bytes).  A PLY file is read up to
 * the end of its vertex element: a damaged element after it does not matter.  On success *xyz is an array of 3 * *n doubles
 * the caller frees with frond_free.  Every error names the file and, for text, the line (for
 * PLY, the header line or the vertex number, counted from 0 as PLY's face
 * indices are): unreadable file, truncated
 * binary body, missing x/y/z, non-finite coordinates, fewer than 3 columns,
 * no points.  Errors: FROND_ERR_IO, FROND_ERR_PARSE, FROND_ERR_INVALID,
 * FROND_ERR_NOMEM; *xyz is NULL and *n is 0 then. */
frond_status frond_scan_read(const char *path, frond_index *n, double **xyz, frond_error *err);
/* The same from an open stream (standard input, a pipe), named name in
 * messages; the stream is read to its end and not closed. */
frond_status frond_scan_read_stream(FILE *f, const char *name, frond_index *n, double **xyz,
                                    frond_error *err);

/* A triangle mesh with named per-vertex scalar fields, for the writers. */
typedef struct frond_surface_data {
  frond_index nvertices;
  const double *xyz;            /* 3 * nvertices */
  frond_index ntriangles;
  const frond_index *triangles; /* 3 * ntriangles, 0-based */
  int nfields;
  const char *const *field_names; /* nfields names ([A-Za-z_][A-Za-z0-9_]*) */
  const double *const *fields;    /* nfields arrays of nvertices values (NaN allowed) */
} frond_surface_data;

/* Write binary little-endian PLY: vertex x y z (double) plus one double
 * property per field, face vertex_indices (uchar count, int indices).
 * Errors: FROND_ERR_INVALID (bad sizes, index out of range, bad field name),
 * FROND_ERR_IO (cannot write; the message names the file). */
frond_status frond_surface_write_ply(const char *path, const frond_surface_data *s,
                                     frond_error *err);

/* Write a VTK XML UnstructuredGrid (.vtu, ASCII data arrays) with the fields
 * as PointData.  Errors as frond_surface_write_ply. */
frond_status frond_surface_write_vtu(const char *path, const frond_surface_data *s,
                                     frond_error *err);

#ifdef __cplusplus
}
#endif
#endif
