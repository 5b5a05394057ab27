/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Scan point clouds in, display surfaces out.
 *
 * Scanners and CloudCompare write PLY; most other tools write x y z text.
 * frond_scan_read reads either (PLY is recognised by its "ply" magic line,
 * not by the file name) into an n x 3 array of doubles.  The surface
 * writers write a triangle mesh with per-vertex scalar fields for MeshLab
 * (PLY) and ParaView (VTK XML unstructured grid, .vtu). */
/**
 * @file frond/scan.h
 * @brief Scan point clouds in (PLY or x y z text), triangle surfaces out
 *        (binary PLY for MeshLab, VTK XML .vtu for ParaView).
 *
 * Scanners and CloudCompare write PLY; most other tools write x y z text.
 * frond_scan_read() reads either (PLY is recognised by its "ply" magic
 * line, not by the file name) into an n x 3 array of doubles.  The surface
 * writers write a triangle mesh with per-vertex scalar fields.  All the
 * functions are reentrant.
 */
#ifndef FROND_SCAN_H
#define FROND_SCAN_H

#include <stdio.h>

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * @brief Read a scan from a file.
 *
 * PLY: format ascii 1.0, binary_little_endian 1.0 or binary_big_endian 1.0;
 * the vertex element's x, y, z properties of any numeric type; other
 * elements and properties are skipped; the file is read up to the end of
 * its vertex element, so a damaged element after it does not matter.
 * Text: rows of at least 3 numbers "x y z [...]" (extra columns, such as
 * normals or colour, are ignored unparsed; '#' comments and blank lines are
 * skipped; separators spaces, tabs or commas; lines up to 65536 bytes).
 * Every error names the file and, for text, the line (for PLY, the header
 * line or the vertex number, counted from 0 as PLY's face indices are):
 * unreadable file, truncated binary body, missing x/y/z, non-finite
 * coordinates, fewer than 3 columns, no points.
 *
 * @param path the file's name
 * @param n receives the number of points (0 after a failure)
 * @param xyz receives 3 * *n coordinates, the caller's to frond_free()
 *        (NULL after a failure)
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_IO; #FROND_ERR_PARSE; #FROND_ERR_INVALID
 *         (NULL arguments); #FROND_ERR_NOMEM
 */
frond_status frond_scan_read(const char *path, frond_index *n, double **xyz, frond_error *err);
/**
 * @brief frond_scan_read() from an open stream (standard input, a pipe),
 *        read to its end and not closed.
 * @param f the stream
 * @param name the stream's name in messages (NULL: "<stream>")
 * @param n receives the number of points
 * @param xyz receives 3 * *n coordinates, the caller's to frond_free()
 * @param err receives the message on failure (may be NULL)
 * @return as frond_scan_read()
 */
frond_status frond_scan_read_stream(FILE *f, const char *name, frond_index *n, double **xyz,
                                    frond_error *err);

/** @brief A triangle mesh with named per-vertex scalar fields, for the writers. */
typedef struct frond_surface_data {
  frond_index nvertices;          /**< the number of vertices */
  const double *xyz;              /**< 3 * nvertices coordinates */
  frond_index ntriangles;         /**< the number of triangles */
  const frond_index *triangles;   /**< 3 * ntriangles 0-based vertex indices */
  int nfields;                    /**< the number of scalar fields, >= 0 */
  const char *const *field_names; /**< nfields names, each matching [A-Za-z_][A-Za-z0-9_]* */
  const double *const *fields;    /**< nfields arrays of nvertices values (NaN allowed) */
} frond_surface_data;

/**
 * @brief Write binary little-endian PLY.
 *
 * Vertex x y z (double) plus one double property per field; face
 * vertex_indices (uchar count, int indices).
 *
 * @param path the file's name
 * @param s the surface
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID (bad sizes, an index out of range,
 *         a bad field name); #FROND_ERR_IO (cannot write; the message names
 *         the file)
 */
frond_status frond_surface_write_ply(const char *path, const frond_surface_data *s,
                                     frond_error *err);

/**
 * @brief Write a VTK XML UnstructuredGrid (.vtu, ASCII data arrays) with the
 *        fields as PointData.
 * @param path the file's name
 * @param s the surface
 * @param err receives the message on failure (may be NULL)
 * @return as frond_surface_write_ply()
 */
frond_status frond_surface_write_vtu(const char *path, const frond_surface_data *s,
                                     frond_error *err);

#ifdef __cplusplus
}
#endif
#endif
