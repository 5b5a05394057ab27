/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Droplet paths: steepest descent under gravity on a fitted surface
 * (frond/droplet.h).
 *
 * The surface X(u, v) = (u, v, w(u, v)) has the upward normal
 * n = (-w_u, -w_v, 1) / sqrt(1 + w_u^2 + w_v^2).  Gravity's tangential part
 * g_t = g - (g.n) n is tangent to the surface, so its z component equals
 * w_u g_t.x + w_v g_t.y, and a parameter velocity (u', v') = (g_t.x, g_t.y)
 * / |g_t| moves the 3-D point with velocity X' = g_t / |g_t|: unit speed, so
 * the independent variable is the 3-D arc length s.  Along the exact path the
 * potential g.X grows at the rate |g_t| (> 0 away from hollows), which is how
 * an oscillation in a hollow shows itself numerically: a step that loses more
 * potential than its error allows is rejected and retried shorter, and a path
 * whose potential grows at a mean rate below hollow x |g| over its last 32
 * steps is hopping about a hollow and stops there.
 *
 * Dormand-Prince 5(4) with FSAL, local extrapolation, and the usual step
 * control (safety 0.9, step changes between 0.2x and 5x, no growth after a
 * rejection), with the error measured in u, v against tol x the mesh size
 * (the diagonal of the mesh's bounding box).  A point is inside when the
 * mesh contains it (an own locator, so that an interpolant that extrapolates
 * still stops at the edge) and the interpolant gives finite values there. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/internal.h"
#include "frond/droplet.h"

/* Steps are at most this fraction of the mesh size, so that the recorded
 * polyline follows the path closely enough to be drawn and measured. */
#define STEP_MAX_FRACTION 0.02
/* Near the edge, a step this small (x mesh size) that still leaves the mesh
 * ends the path with a bisection for the exit point. */
#define EDGE_STEP_FRACTION 1e-6
#define EXIT_FRACTION 1e-9
/* Error-controlled steps below this (x mesh size) mean the direction field
 * is discontinuous where the path stands: a crease it cannot leave. */
#define STEP_MIN_FRACTION 1e-12
/* Accepted steps over which the path must make progress (see below). */
#define STALL_WINDOW 32

void frond_droplet_defaults(frond_droplet_options *o)
{
  if (!o) return;
  memset(o, 0, sizeof *o);
  o->gravity[0] = 0;
  o->gravity[1] = 0;
  o->gravity[2] = -1;
  o->tol = 1e-6;
  o->max_length = 0; /* 0: 20 x the mesh size, fixed when the mesh is known */
  o->max_steps = 100000;
  o->hollow = 1e-4;
}

typedef struct field_ctx {
  const frond_interp *part[3]; /* x(s, t), y(s, t), z(s, t); NULL: x = s, y = t */
  const frond_locator *loc;
  double g[3], gnorm;
} field_ctx;

/* The direction field at p: 1 inside (dir, the surface point X, and
 * |g_t| / |g| set), 0 outside.  dir solves X_s dir[0] + X_t dir[1] =
 * g_t / |g_t| (g_t lies in the tangent plane): the normal equations with
 * the metric [X_s.X_s X_s.X_t; X_s.X_t X_t.X_t]. */
static int field(const field_ctx *c, const double p[2], double dir[2], double X[3], double *ratio)
{
  if (!isfinite(p[0]) || !isfinite(p[1])) return 0;
  if (frond_locate(c->loc, p[0], p[1], NULL) < 0) return 0;
  double Xs[3], Xt[3];
  for (int k = 0; k < 3; k++) {
    if (!c->part[k]) {
      X[k] = p[k], Xs[k] = k == 0, Xt[k] = k == 1;
      continue;
    }
    double val, grad[2];
    if (frond_interp_eval(c->part[k], 1, p, &val, grad) < 0) return 0;
    if (!isfinite(val) || !isfinite(grad[0]) || !isfinite(grad[1])) return 0;
    X[k] = val, Xs[k] = grad[0], Xt[k] = grad[1];
  }
  /* g_t = g - (g.n) n with n = m / |m|, m = X_s x X_t */
  double m[3] = {Xs[1] * Xt[2] - Xs[2] * Xt[1], Xs[2] * Xt[0] - Xs[0] * Xt[2],
                 Xs[0] * Xt[1] - Xs[1] * Xt[0]};
  double mm = m[0] * m[0] + m[1] * m[1] + m[2] * m[2];
  dir[0] = dir[1] = 0;
  if (!(mm > 0)) { /* the parameterisation folds here: no direction */
    *ratio = 0;
    return 1;
  }
  double k = (c->g[0] * m[0] + c->g[1] * m[1] + c->g[2] * m[2]) / mm;
  double t[3] = {c->g[0] - k * m[0], c->g[1] - k * m[1], c->g[2] - k * m[2]};
  double tn = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
  *ratio = tn / c->gnorm;
  if (tn > 0) {
    double E = Xs[0] * Xs[0] + Xs[1] * Xs[1] + Xs[2] * Xs[2];
    double F = Xs[0] * Xt[0] + Xs[1] * Xt[1] + Xs[2] * Xt[2];
    double G = Xt[0] * Xt[0] + Xt[1] * Xt[1] + Xt[2] * Xt[2];
    double a = (Xs[0] * t[0] + Xs[1] * t[1] + Xs[2] * t[2]) / tn;
    double b = (Xt[0] * t[0] + Xt[1] * t[1] + Xt[2] * t[2]) / tn, det = E * G - F * F;
    dir[0] = (G * a - F * b) / det;
    dir[1] = (E * b - F * a) / det;
  }
  return 1;
}

typedef struct path_buf {
  double *p;
  frond_index n, cap;
} path_buf;

static int push(path_buf *b, const double X[3])
{
  if (b->n == b->cap) {
    frond_index cap = b->cap ? 2 * b->cap : 256;
    double *q = frond__malloc_array(3 * cap, sizeof *q);
    if (!q) return -1;
    if (b->n) memcpy(q, b->p, sizeof *q * 3 * (size_t)b->n);
    free(b->p);
    b->p = q;
    b->cap = cap;
  }
  memcpy(b->p + 3 * b->n, X, 3 * sizeof *X);
  b->n++;
  return 0;
}

/* Dormand-Prince 5(4): nodes, stages, the 5th-order weights (= the last row,
 * FSAL) and the differences to the embedded 4th-order weights. */
static const double DP_A[7][6] = {
  {0, 0, 0, 0, 0, 0},
  {1.0 / 5, 0, 0, 0, 0, 0},
  {3.0 / 40, 9.0 / 40, 0, 0, 0, 0},
  {44.0 / 45, -56.0 / 15, 32.0 / 9, 0, 0, 0},
  {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729, 0, 0},
  {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656, 0},
  {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84},
};
static const double DP_E[7] = {71.0 / 57600,  0,           -71.0 / 16695, 71.0 / 1920,
                               -17253.0 / 339200, 22.0 / 525, -1.0 / 40};

static double potential(const double g[3], const double X[3])
{
  return g[0] * X[0] + g[1] * X[1] + g[2] * X[2];
}

static frond_status check_options(const frond_droplet_options *o, frond_error *err)
{
  for (int k = 0; k < 3; k++)
    if (!isfinite(o->gravity[k]))
      return frond__fail(err, FROND_ERR_INVALID, "droplet: gravity must be finite");
  if (!(o->gravity[0] != 0 || o->gravity[1] != 0 || o->gravity[2] != 0))
    return frond__fail(err, FROND_ERR_INVALID, "droplet: gravity is zero");
  if (!(o->tol > 0 && o->tol <= 0.1))
    return frond__fail(err, FROND_ERR_INVALID, "droplet: tol must be in (0, 0.1], got %g", o->tol);
  if (!(o->max_length >= 0 && o->max_length < INFINITY))
    return frond__fail(err, FROND_ERR_INVALID,
                       "droplet: max_length must be finite and >= 0 (0: default), got %g",
                       o->max_length);
  if (o->max_steps < 1)
    return frond__fail(err, FROND_ERR_INVALID, "droplet: max_steps must be >= 1, got %lld",
                       (long long)o->max_steps);
  if (!(o->hollow >= 0 && o->hollow < 1))
    return frond__fail(err, FROND_ERR_INVALID, "droplet: hollow must be in [0, 1), got %g",
                       o->hollow);
  return FROND_OK;
}

/* A part's fitness for a path: triangulated, with gradients, fitted. */
static frond_status check_part(const frond_interp *it, const double start[2], frond_error *err)
{
  const unsigned flags = frond_scheme_flags(frond_interp_scheme(it));
  if (!(flags & FROND_SCHEME_TRIANGULATED) || !(flags & FROND_SCHEME_GRADIENTS))
    return frond__fail(err, FROND_ERR_INVALID,
                       "droplet: needs a triangulated scheme with gradients (the path ends at "
                       "the mesh's edge), not %s",
                       frond_scheme_name(frond_interp_scheme(it)));
  double v0, g0[2];
  frond_status st = frond_interp_eval(it, 1, start, &v0, g0);
  if (st == FROND_ERR_STATE)
    return frond__fail(err, FROND_ERR_STATE, "droplet: the interpolant is not fitted");
  if (st < 0)
    return frond__fail(err, FROND_ERR_INVALID, "droplet: the interpolant gives no gradients: %s",
                       frond_interp_last_message(it));
  if (!frond_interp_mesh(it))
    return frond__fail(err, FROND_ERR_INVALID,
                       "droplet: needs a triangulated scheme (the path ends at the mesh's edge)");
  return FROND_OK;
}

frond_status frond_droplet_path(const frond_interp *it, const double start[2],
                                const frond_droplet_options *o, frond_index *npoints,
                                double **uvw, frond_droplet_stop *stop, frond_error *err)
{
  const frond_interp *part[3] = {NULL, NULL, it};
  if (!it) return frond__fail(err, FROND_ERR_INVALID, "droplet: NULL argument");
  return frond_droplet_path_surface(part, start, o, npoints, uvw, stop, err);
}

frond_status frond_droplet_path_surface(const frond_interp *const part[3], const double start[2],
                                        const frond_droplet_options *o, frond_index *npoints,
                                        double **uvw, frond_droplet_stop *stop, frond_error *err)
{
  if (npoints) *npoints = 0;
  if (uvw) *uvw = NULL;
  if (!part || !part[2] || !start || !npoints || !uvw || !stop || (!part[0] != !part[1]))
    return frond__fail(err, FROND_ERR_INVALID, "droplet: NULL argument");
  frond_droplet_options def;
  if (!o) {
    frond_droplet_defaults(&def);
    o = &def;
  }
  frond_status st = check_options(o, err);
  if (st) return st;
  if (!isfinite(start[0]) || !isfinite(start[1]))
    return frond__fail(err, FROND_ERR_INVALID, "droplet: the start point is not finite");
  for (int k = 0; k < 3; k++)
    if (part[k] && (st = check_part(part[k], start, err)) != FROND_OK) return st;
  const frond_mesh *mesh = frond_interp_mesh(part[2]);
  for (int k = 0; k < 2; k++)
    if (part[k] && (frond_mesh_npoints(frond_interp_mesh(part[k])) != frond_mesh_npoints(mesh) ||
                    frond_mesh_ntriangles(frond_interp_mesh(part[k])) != frond_mesh_ntriangles(mesh)))
      return frond__fail(err, FROND_ERR_INVALID, "droplet: the surface's parts are on different meshes");

  double box[4];
  frond__bbox(frond_mesh_npoints(mesh), frond_mesh_xy(mesh), box);
  const double D = hypot(box[1] - box[0], box[3] - box[2]);
  if (!(D > 0)) return frond__fail(err, FROND_ERR_INVALID, "droplet: the mesh has no extent");

  frond_locator *loc = NULL;
  st = frond_locator_create(&loc, mesh, err);
  if (st < 0) return st;

  field_ctx c;
  for (int k = 0; k < 3; k++) c.part[k] = part[k];
  c.loc = loc;
  for (int k = 0; k < 3; k++) c.g[k] = o->gravity[k];
  c.gnorm = sqrt(c.g[0] * c.g[0] + c.g[1] * c.g[1] + c.g[2] * c.g[2]);

  path_buf b = {NULL, 0, 0};
  double y[2] = {start[0], start[1]}, k[7][2], X[3], ratio;
  if (!field(&c, y, k[0], X, &ratio)) {
    frond_locator_destroy(&loc);
    return frond__fail(err, FROND_ERR_INVALID,
                       "droplet: the start (%g, %g) is outside the mesh", start[0], start[1]);
  }

  const double atol = o->tol * D, hmax = STEP_MAX_FRACTION * D, h_edge = EDGE_STEP_FRACTION * D;
  const double h_min = STEP_MIN_FRACTION * D, exit_tol = EXIT_FRACTION * D;
  const double max_length = o->max_length > 0 ? o->max_length : 20 * D;
  /* a rise of the potential beyond what the local error allows (|g| x the
   * position error) */
  const double rise_tol = atol * c.gnorm;
  const frond_index max_attempts = 20 * o->max_steps + 1000;
  double h = fmin(hmax, 1e-2 * D), s = 0, pot = potential(c.g, X);
  double win_pot[STALL_WINDOW], win_s[STALL_WINDOW];
  frond_index steps = 0, attempts = 0;
  int rejected = 0;
  frond_droplet_stop why;

  win_pot[0] = pot;
  win_s[0] = 0;
  if (push(&b, X)) goto nomem;
  for (;;) {
    if (ratio < o->hollow) {
      why = FROND_DROPLET_HOLLOW;
      break;
    }
    if (steps >= o->max_steps || s >= max_length * (1 - 1e-12) || attempts >= max_attempts) {
      why = FROND_DROPLET_MAX_STEPS;
      break;
    }
    attempts++;
    double hh = fmin(h, max_length - s);

    /* the stages; k[0] is the field at y (FSAL) */
    double ys[2], Xn[3] = {0, 0, 0}, rn = 0;
    int outside = 0;
    for (int i = 1; i < 7 && !outside; i++) {
      ys[0] = y[0];
      ys[1] = y[1];
      for (int j = 0; j < i; j++) {
        ys[0] += hh * DP_A[i][j] * k[j][0];
        ys[1] += hh * DP_A[i][j] * k[j][1];
      }
      double Xi[3], ri;
      if (!field(&c, ys, k[i], Xi, &ri))
        outside = 1;
      else if (i == 6)
        memcpy(Xn, Xi, sizeof Xn), rn = ri;
    }

    if (outside) {
      if (hh > h_edge) {
        h = 0.25 * hh;
        rejected = 1;
        continue;
      }
      /* At the edge: look one small step ahead along the path's direction. */
      double q[2] = {y[0] + 2 * h_edge * k[0][0], y[1] + 2 * h_edge * k[0][1]};
      double dq[2], Xq[3], rq;
      if (field(&c, q, dq, Xq, &rq)) {
        /* the path runs along the edge: an Euler step this small is within
         * the tolerance (its error is h^2 x curvature) */
        if (push(&b, Xq)) goto nomem;
        s += sqrt((Xq[0] - X[0]) * (Xq[0] - X[0]) + (Xq[1] - X[1]) * (Xq[1] - X[1]) +
                  (Xq[2] - X[2]) * (Xq[2] - X[2]));
        steps++;
        y[0] = q[0];
        y[1] = q[1];
        memcpy(X, Xq, sizeof X);
        ratio = rq;
        pot = potential(c.g, X);
        win_pot[steps % STALL_WINDOW] = pot;
        win_s[steps % STALL_WINDOW] = s;
        k[0][0] = dq[0];
        k[0][1] = dq[1];
        h = h_edge;
        rejected = 0;
        continue;
      }
      /* bisection between y (inside) and q (outside) */
      double lo[2] = {y[0], y[1]}, hi[2] = {q[0], q[1]}, Xl[3];
      memcpy(Xl, X, sizeof Xl);
      while (hypot(hi[0] - lo[0], hi[1] - lo[1]) > exit_tol) {
        double mid[2] = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])}, dm[2], Xm[3], rm;
        if (field(&c, mid, dm, Xm, &rm)) {
          lo[0] = mid[0];
          lo[1] = mid[1];
          memcpy(Xl, Xm, sizeof Xl);
        } else {
          hi[0] = mid[0];
          hi[1] = mid[1];
        }
      }
      if ((lo[0] != y[0] || lo[1] != y[1]) && push(&b, Xl)) goto nomem;
      why = FROND_DROPLET_LEFT_LEAF;
      break;
    }

    /* the error of the embedded 4th-order solution, and the step change */
    double e0 = 0, e1 = 0;
    for (int i = 0; i < 7; i++) {
      e0 += DP_E[i] * k[i][0];
      e1 += DP_E[i] * k[i][1];
    }
    double errn = hh * fmax(fabs(e0), fabs(e1)) / atol;
    double fac = errn > 0 ? 0.9 * pow(errn, -0.2) : 5;
    fac = fmin(5, fmax(0.2, fac));
    if (!(errn <= 1)) {
      h = hh * fmin(fac, 0.9);
      rejected = 1;
      if (h < h_min) {
        why = FROND_DROPLET_HOLLOW;
        break;
      }
      continue;
    }

    /* accepted: the 5th-order point is the last stage's */
    double yn[2] = {y[0], y[1]};
    for (int j = 0; j < 6; j++) {
      yn[0] += hh * DP_A[6][j] * k[j][0];
      yn[1] += hh * DP_A[6][j] * k[j][1];
    }
    double potn = potential(c.g, Xn);
    if (potn < pot - rise_tol) {
      /* Climbing back: the exact path never does, so the step overshot a
       * hollow or a sharp valley that the error estimate missed.  Smaller
       * steps follow a valley (the field is continuous where g_t is not
       * zero); in a hollow they shrink until nothing is left. */
      h = 0.25 * hh;
      rejected = 1;
      if (h < h_min) {
        why = FROND_DROPLET_HOLLOW;
        break;
      }
      continue;
    }
    if (push(&b, Xn)) goto nomem;
    s += hh;
    steps++;
    y[0] = yn[0];
    y[1] = yn[1];
    memcpy(X, Xn, sizeof X);
    ratio = rn;
    pot = potn;
    /* Over the last STALL_WINDOW steps the exact path gains potential at a
     * mean rate |g_t| > hollow |g|; a path that gains less is hopping about a
     * hollow (or a flat spot) at the resolution of the tolerance. */
    if (steps >= STALL_WINDOW) {
      int old = (int)(steps % STALL_WINDOW);
      if (pot - win_pot[old] <= o->hollow * c.gnorm * (s - win_s[old])) {
        why = FROND_DROPLET_HOLLOW;
        break;
      }
    }
    win_pot[steps % STALL_WINDOW] = pot;
    win_s[steps % STALL_WINDOW] = s;
    k[0][0] = k[6][0];
    k[0][1] = k[6][1];
    h = fmin(hmax, hh * (rejected ? fmin(fac, 1) : fac));
    rejected = 0;
  }

  frond_locator_destroy(&loc);
  *npoints = b.n;
  *uvw = b.p;
  *stop = why;
  return FROND_OK;

nomem:
  frond_locator_destroy(&loc);
  free(b.p);
  return frond__fail(err, FROND_ERR_NOMEM, "droplet: out of memory for the path");
}
