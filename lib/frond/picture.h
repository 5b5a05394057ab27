/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Pictures of a fitted leaf (PNG through cairo).
 *
 * The left panel shows the surface: its triangles drawn back to front in an
 * oblique view, Lambert-shaded from the vertex normals and coloured by height
 * with a perceptual colour map and a colour bar.  The right panel is a map,
 * seen from above, of the signed errors at the tested points (a diverging
 * colour map, symmetric about zero, with its bar) over the mesh outline.
 * Droplet paths, when given, are drawn over both panels. */
/**
 * @file frond/picture.h
 * @brief Pictures of a fitted leaf: a PNG (through cairo) of the shaded
 *        surface beside a map of the errors.
 *
 * The left panel shows the surface: its triangles drawn back to front in an
 * oblique view, Lambert-shaded from the vertex normals and coloured by
 * height with a perceptual colour map and a colour bar.  The right panel is
 * a map, seen from above, of the signed errors at the tested points (a
 * diverging colour map, symmetric about zero, clamped at the 98th
 * percentile of |error|, with its bar) over the mesh outline.  Droplet
 * paths, when given, are drawn over both panels.  This is leaf.png of
 * frond_leaf_write() and `frond droplet`; frond_pde_write() draws pde.png
 * with the same code.
 */
#ifndef FROND_PICTURE_H
#define FROND_PICTURE_H

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief What a leaf picture shows; the arrays are the caller's and only read. */
typedef struct frond_leaf_picture {
  frond_index nvertices;        /**< vertices of the display surface (plane frame u, v, w) */
  const double *uvw;            /**< 3 * nvertices coordinates */
  const double *normals;        /**< 3 * nvertices unit normals, or NULL (computed) */
  frond_index ntriangles;       /**< triangles of the display surface */
  const frond_index *triangles; /**< 3 * ntriangles vertex indices */
  frond_index noutline;         /**< vertices of the mesh's outline (a closed polygon, not
                                     repeated at the end), or 0 */
  const double *outline_uv;     /**< 2 * noutline coordinates */
  frond_index ntested;          /**< tested points of the error map, or 0 */
  const double *tested_uv;      /**< 2 * ntested coordinates */
  const double *tested_error;   /**< ntested signed errors (fit - data) */
  frond_index npaths;           /**< droplet paths, or 0 */
  const frond_index *path_start; /**< npaths + 1 offsets: path k has points path_start[k]
                                      to path_start[k+1]-1 */
  const double *path_uvw;        /**< 3 * path_start[npaths] coordinates */
  const char *title;             /**< the top line, or NULL */
  const char *height_label;      /**< the left panel's colour bar label, or NULL ("height") */
  const char *error_label;       /**< the right panel's colour bar label, or NULL ("error") */
  const double *domain_uv;       /**< 2 * nvertices coordinates of the vertices in the right
                                     panel's plane (the flattened leaf's (s, t)), or NULL: their
                                     (u, v) */
  const char *domain_label;      /**< what the right panel's (u, v) are, in its caption
                                      ("flattened leaf (s, t)"), or NULL (the plane) */
  int curl_view;                 /**< 1: view the surface along its first axis u, from
                                      above it, where a leaf's curl about its midrib shows;
                                      0: the oblique view */
} frond_leaf_picture;

/**
 * @brief Whether pictures are built in.
 * @return 1 when cairo was found at configure time, else 0
 */
int frond_picture_available(void);

/**
 * @brief Draw a picture into a PNG file.
 *
 * The file is written under a temporary name and renamed into place, so a
 * reader never sees half a picture and a failure leaves an older file as it
 * was.
 *
 * @param path the PNG file's name
 * @param pic what to draw
 * @param width the width in pixels, 200..8000
 * @param height the height in pixels, 200..8000
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID (bad sizes or indices, non-finite
 *         vertices, a path too long); #FROND_ERR_UNSUPPORTED (built without
 *         cairo); #FROND_ERR_IO (cannot write @p path; the message names
 *         it); #FROND_ERR_NOMEM
 */
frond_status frond_leaf_picture_write(const char *path, const frond_leaf_picture *pic, int width,
                                      int height, frond_error *err);

#ifdef __cplusplus
}
#endif
#endif
