/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Pictures of a fitted leaf (PNG through cairo).
 *
 * The left panel shows the surface: its triangles drawn back to front in an
 * oblique view, Lambert-shaded from the vertex normals and coloured by height
 * with a perceptual colour map and a colour bar.  The right panel is a map,
 * seen from above, of the signed errors at the tested points (a diverging
 * colour map, symmetric about zero, with its bar) over the mesh outline.
 * Droplet paths, when given, are drawn over both panels. */
#ifndef FROND_PICTURE_H
#define FROND_PICTURE_H

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct frond_leaf_picture {
  /* the display surface, in the plane frame (u, v, w) */
  frond_index nvertices;
  const double *uvw;            /* 3 * nvertices */
  const double *normals;        /* 3 * nvertices unit normals, or NULL (computed) */
  frond_index ntriangles;
  const frond_index *triangles; /* 3 * ntriangles */
  /* the outline of the mesh (a closed polygon, not repeated at the end), or 0 */
  frond_index noutline;
  const double *outline_uv;     /* 2 * noutline */
  /* signed errors (fit - data) at the tested points, or 0 points */
  frond_index ntested;
  const double *tested_uv;      /* 2 * ntested */
  const double *tested_error;   /* ntested */
  /* droplet paths, or 0 paths: path k has points path_start[k] .. path_start[k+1]-1 */
  frond_index npaths;
  const frond_index *path_start; /* npaths + 1 */
  const double *path_uvw;        /* 3 * path_start[npaths] */
  const char *title;             /* top line, or NULL */
  const char *height_label;      /* colour bar label of the left panel, or NULL ("height") */
  const char *error_label;       /* colour bar label of the right panel, or NULL ("error") */
} frond_leaf_picture;

/* 1 when pictures are built in (cairo was found at configure time). */
int frond_picture_available(void);

/* Draw pic into a width x height PNG (both 200..8000).  Errors:
 * FROND_ERR_INVALID (bad sizes or indices, non-finite vertices),
 * FROND_ERR_UNSUPPORTED (built without cairo), FROND_ERR_IO (cannot write
 * path; the message names it), FROND_ERR_NOMEM. */
frond_status frond_leaf_picture_write(const char *path, const frond_leaf_picture *pic, int width,
                                      int height, frond_error *err);

#ifdef __cplusplus
}
#endif
#endif
