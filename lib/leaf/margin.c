/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The surface out to the blade's edge: the outline runs through the
 * outermost scan points, about half a row spacing inside the true margin
 * (frond__leaf_margin_gap), so a surface over it misses a band along the
 * whole edge, 1.5% to 2.5% of a leaf's area at 4,000 points.  The mesh's
 * boundary vertices are moved out by that gap along the outline's outward
 * normal, and the fit covers the band: an area without that bias, and a
 * surface that reaches the edge. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "leaf_impl.h"

/* Twice the signed area of triangle t with vertices at xy. */
static double area2(const double *xy, const frond_index *t)
{
  const double *a = xy + 2 * t[0], *b = xy + 2 * t[1], *c = xy + 2 * t[2];
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

frond_index frond__leaf_extend_margin(const frond_mesh *m, double gap, double *xy)
{
  frond_index nn = frond_mesh_npoints(m), nt = frond_mesh_ntriangles(m);
  const frond_index *tri = frond_mesh_triangles(m), *nb = frond_mesh_neighbors(m);
  const double *xy0 = frond_mesh_xy(m);
  memcpy(xy, xy0, (size_t)(2 * nn) * sizeof *xy);
  if (!(gap > 0)) return 0;
  double *dir = frond__calloc_array(2 * nn, sizeof *dir), *scale = frond__malloc_array(nn, sizeof *scale);
  if (!dir || !scale) {
    free(dir), free(scale);
    return -1;
  }
  /* each boundary vertex: the sum of its boundary edges' outward unit
   * normals (right of a counter-clockwise edge), normalised */
  for (frond_index t = 0; t < nt; t++)
    for (int k = 0; k < 3; k++) {
      if (nb[3 * t + k] >= 0) continue;
      frond_index a = tri[3 * t + (k + 1) % 3], b = tri[3 * t + (k + 2) % 3];
      double e[2] = {xy0[2 * b] - xy0[2 * a], xy0[2 * b + 1] - xy0[2 * a + 1]}, l = hypot(e[0], e[1]);
      if (!(l > 0)) continue;
      double o[2] = {e[1] / l, -e[0] / l};
      dir[2 * a] += o[0], dir[2 * a + 1] += o[1];
      dir[2 * b] += o[0], dir[2 * b + 1] += o[1];
    }
  frond_index moved = 0;
  for (frond_index v = 0; v < nn; v++) {
    double l = hypot(dir[2 * v], dir[2 * v + 1]);
    scale[v] = l > 1e-12 ? 1 : 0; /* a vertex where the edge turns back on itself stays */
    if (l > 1e-12) dir[2 * v] /= l, dir[2 * v + 1] /= l;
  }
  /* no triangle may lose more than 70% of its area or turn over: the moves
   * of its vertices are halved until none does (four times, then dropped) */
  for (int round = 0; round < 6; round++) {
    for (frond_index v = 0; v < nn; v++) {
      xy[2 * v] = xy0[2 * v] + scale[v] * gap * dir[2 * v];
      xy[2 * v + 1] = xy0[2 * v + 1] + scale[v] * gap * dir[2 * v + 1];
    }
    int bad = 0;
    for (frond_index t = 0; t < nt; t++) {
      const frond_index *tv = tri + 3 * t;
      if (!(scale[tv[0]] > 0 || scale[tv[1]] > 0 || scale[tv[2]] > 0)) continue;
      if (area2(xy, tv) >= 0.3 * area2(xy0, tv)) continue;
      bad = 1;
      for (int k = 0; k < 3; k++) scale[tv[k]] = round < 4 ? 0.5 * scale[tv[k]] : 0;
    }
    if (!bad) break;
  }
  for (frond_index v = 0; v < nn; v++) {
    xy[2 * v] = xy0[2 * v] + scale[v] * gap * dir[2 * v];
    xy[2 * v + 1] = xy0[2 * v + 1] + scale[v] * gap * dir[2 * v + 1];
    moved += scale[v] > 0;
  }
  /* a move undone beside one kept may still turn a triangle over: then
   * none is made */
  for (frond_index t = 0; t < nt && moved > 0; t++)
    if (!(area2(xy, tri + 3 * t) > 0)) {
      memcpy(xy, xy0, (size_t)(2 * nn) * sizeof *xy);
      moved = 0;
    }
  free(dir), free(scale);
  return moved;
}
