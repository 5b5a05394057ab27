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
/**
 * @file frond/droplet.h
 * @brief Droplet paths: steepest descent under gravity on a fitted C1
 *        surface (what `frond droplet` draws).
 *
 * The surface is w(u, v) over its plane frame, given by a triangulated
 * frond_interp with gradients (NaN outside the mesh).  Gravity g is a vector
 * in the same frame.  A droplet moves along the component of g tangent to
 * the surface, g_t = g - (g.n) n with n the unit normal; its parameter
 * velocity is the (u, v) part of g_t, normalised to unit 3-D speed.  The
 * path is integrated in 3-D arc length with an embedded Runge-Kutta pair
 * (Dormand-Prince 5(4)) under error control.  The "mesh size" below is the
 * diagonal of the mesh's bounding box.  frond_droplet_path() is reentrant:
 * several paths on one fitted surface may run in parallel.
 */
#ifndef FROND_DROPLET_H
#define FROND_DROPLET_H

#include "core.h"
#include "interp.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief Why a droplet path ended. */
typedef enum frond_droplet_stop {
  FROND_DROPLET_LEFT_LEAF = 1,  /**< the path crossed the edge of the mesh */
  FROND_DROPLET_HOLLOW = 2,     /**< the tangential pull vanished: a hollow or a flat spot */
  FROND_DROPLET_MAX_STEPS = 3   /**< the step limit (or the length limit) was reached */
} frond_droplet_stop;

/** @brief Options of frond_droplet_path(); start from frond_droplet_defaults(). */
typedef struct frond_droplet_options {
  double gravity[3];   /**< gravity in the plane frame, finite, not zero; need not be unit
                            (default 0, 0, -1) */
  double tol;          /**< local error tolerance relative to the mesh size, in (0, 0.1]
                            (default 1e-6) */
  double max_length;   /**< stop after this arc length; 0 (the default): 20 x the mesh size */
  frond_index max_steps; /**< step limit, >= 1 (default 100000) */
  double hollow;       /**< in [0, 1): stop when |g_t| / |g| falls below this, or when over
                            the last 32 steps the potential fell at a mean rate below
                            hollow |g| (default 1e-4) */
} frond_droplet_options;

/**
 * @brief Fill droplet options with the defaults.
 * @param o the options; NULL does nothing
 */
void frond_droplet_defaults(frond_droplet_options *o);

/**
 * @brief Integrate one droplet path.
 *
 * @param it a fitted triangulated interpolator with gradients
 * @param start the start (u, v), inside the mesh
 * @param o the options (NULL: the defaults)
 * @param npoints receives the number of points
 * @param uvw receives 3 * *npoints numbers, points on the surface: the
 *        first the start, the last on the edge of the leaf when the path
 *        leaves it (found by bisection to 1e-9 of the mesh size); the
 *        caller's to frond_free()
 * @param stop receives why the path ended
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID (NULL arguments, bad options, a
 *         start outside the mesh, a scheme without a triangulation or
 *         gradients, zero gravity); #FROND_ERR_STATE (@p it not fitted);
 *         #FROND_ERR_NOMEM
 */
frond_status frond_droplet_path(const frond_interp *it, const double start[2],
                                const frond_droplet_options *o, frond_index *npoints,
                                double **uvw, frond_droplet_stop *stop, frond_error *err);

/**
 * @brief Integrate one droplet path on a parametric surface
 *        X(s, t) = (x(s, t), y(s, t), z(s, t)) (what a parametric leaf fit
 *        is: frond_leaf_surface_part()).
 *
 * As frond_droplet_path(), with the parameter velocity that moves X at unit
 * speed along g_t = g - (g.n) n, n the unit normal X_s x X_t / |X_s x X_t|.
 * The error is controlled in (s, t), the path ends at the mesh's edge in
 * (s, t), and a point where X_s x X_t vanishes counts as a hollow.
 *
 * @param part the three coordinates' fitted interpolators on one mesh over
 *        (s, t); part[0] and part[1] both NULL for a height field (x = s,
 *        y = t, the same as frond_droplet_path() on part[2])
 * @param start the start (s, t), inside the mesh
 * @param o the options (NULL: the defaults)
 * @param npoints receives the number of points
 * @param uvw receives 3 * *npoints numbers, points X on the surface, the
 *        caller's to frond_free()
 * @param stop receives why the path ended
 * @param err receives the message on failure (may be NULL)
 * @return as frond_droplet_path(); #FROND_ERR_INVALID too for parts on
 *         meshes of different sizes or only one of part[0], part[1]
 */
frond_status frond_droplet_path_surface(const frond_interp *const part[3], const double start[2],
                                        const frond_droplet_options *o, frond_index *npoints,
                                        double **uvw, frond_droplet_stop *stop, frond_error *err);

#ifdef __cplusplus
}
#endif
#endif
