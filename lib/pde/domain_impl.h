/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The private layout of frond_domain, shared by the domain, node-generation and mesh-ratio
 * files of lib/pde.  Not installed. */
#ifndef FROND_PDE_DOMAIN_IMPL_H
#define FROND_PDE_DOMAIN_IMPL_H

#include "frond/nodes.h"

#define FROND__PI 3.14159265358979323846

typedef enum frond__domain_kind {
  FROND__DOMAIN_SQUARE = 0,
  FROND__DOMAIN_DISK = 1,
  FROND__DOMAIN_POLYGON = 2
} frond__domain_kind;

struct frond_domain {
  frond__domain_kind kind;
  /* square: [x0, x1] x [y0, y1] with x1 = x0 + side and y1 = y0 + side as rounded once, so
   * that membership is four exact comparisons */
  double x0, y0, x1, y1, side;
  /* disk: centre and radius; rscale is a power of two near 1 / r, by which the membership
   * test scales its differences so that r^2 neither overflows nor underflows */
  double cx, cy, r, rscale;
  /* polygon: nv vertices as given (edge i from vertex i to i + 1); orient is +1 when they
   * run counter-clockwise, -1 when clockwise */
  frond_index nv;
  double *xy;
  int orient;
  /* the edges bucketed in nstrip horizontal strips of height sh from sy0: strip k lists in
   * strip_edge[strip_start[k] .. strip_start[k + 1]) every edge whose closed y-range meets it */
  frond_index nstrip;
  double sy0, sh;
  frond_index *strip_start, *strip_edge;
  double area, perimeter;
  double box[4]; /* xmin, xmax, ymin, ymax */
};

/* A copy of d mapped by (x, y) -> ((x - tx) * s, (y - ty) * s), s a power of two; used by node
 * generation to work in a unit frame.  FROND_ERR_NOMEM. */
frond_status frond__domain_transformed(frond_domain **out, const frond_domain *d, double tx,
                                       double ty, double s, frond_error *err);

/* The unit frame of d: the shift (tx, ty) to the centre of its box and the power of two s that
 * brings the box's larger side into [0.5, 1). */
void frond__domain_unit_frame(const frond_domain *d, double *tx, double *ty, double *s);

/* The circumcentre of triangle abc as its offset (ux, uy) from a (so that coordinates far from
 * 0 lose nothing); 0, setting nothing, when the triangle is flat.  The mesh ratio's holes and
 * the polish's. */
static inline int frond__circumcentre(const double *a, const double *b, const double *c,
                                      double *ux, double *uy)
{
  double bx = b[0] - a[0], by = b[1] - a[1], cx = c[0] - a[0], cy = c[1] - a[1];
  double D = 2 * (bx * cy - by * cx);
  if (!(D != 0)) return 0;
  double bb = bx * bx + by * by, cc = cx * cx + cy * cy;
  *ux = (cy * bb - by * cc) / D;
  *uy = (bx * cc - cx * bb) / D;
  return 1;
}

#endif
