/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Droplet paths: steepest descent under gravity on a fitted C1 surface.
 *
 * The surface is w(u, v) over its plane frame, given by a triangulated
 * frond_interp (value and gradient; NaN outside the mesh).  Gravity g is a
 * vector in the same frame.  A droplet moves along the component of g
 * tangent to the surface: with n the unit normal, the tangential gravity is
 * g_t = g - (g.n) n, and because the surface is the graph (u, v, w(u, v)) the
 * parameter velocity is the (u, v) part of g_t, normalised to unit 3-D speed.
 * The path is integrated in 3-D arc length with an embedded Runge-Kutta pair
 * (Dormand-Prince 5(4)) under error control. */
#ifndef FROND_DROPLET_H
#define FROND_DROPLET_H

#include "core.h"
#include "interp.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum frond_droplet_stop {
  FROND_DROPLET_LEFT_LEAF = 1,  /* the path crossed the edge of the mesh */
  FROND_DROPLET_HOLLOW = 2,     /* the tangential pull vanished: a hollow or a flat spot */
  FROND_DROPLET_MAX_STEPS = 3   /* the step limit was reached */
} frond_droplet_stop;

typedef struct frond_droplet_options {
  double gravity[3];   /* in the plane frame; need not be unit (default 0, 0, -1) */
  double tol;          /* local error tolerance relative to the mesh size (default 1e-6) */
  double max_length;   /* stop after this arc length; 0 (the default): 20 x the mesh size */
  frond_index max_steps; /* default 100000 */
  double hollow;       /* stop when |g_t| / |g| falls below this, or when over the last 32
                          steps the potential fell at a mean rate below hollow |g| (default
                          1e-4) */
} frond_droplet_options;

void frond_droplet_defaults(frond_droplet_options *o);

/* Integrate one path from start (u, v), which must be inside the mesh.
 * *uvw gets 3 * *npoints points on the surface (for the caller to frond_free),
 * the first the start and the last on the edge of the leaf when the path
 * leaves it (found by bisection to 1e-9 of the mesh size); *stop says why it
 * ended.  Errors: FROND_ERR_INVALID (start outside the mesh, a scheme without
 * gradients, zero gravity), FROND_ERR_STATE (it not fitted), FROND_ERR_NOMEM. */
frond_status frond_droplet_path(const frond_interp *it, const double start[2],
                                const frond_droplet_options *o, frond_index *npoints,
                                double **uvw, frond_droplet_stop *stop, frond_error *err);

#ifdef __cplusplus
}
#endif
#endif
