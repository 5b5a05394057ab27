/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Vertex gradients by the global minimum-norm network of G. M. Nielson, "A
 * method for interpolating scattered data based upon a minimum norm network",
 * Math. Comp. 40 (1983) 253-271; the estimator behind scipy's
 * CloughTocher2DInterpolator (estimate_gradients_2d_global).
 *
 * Along an edge from p_i to p_j (e = p_j - p_i, L = |e|) the network is the
 * cubic Hermite curve with end values f_i, f_j and end slopes given by the
 * tangential parts of the vertex gradients.  In t in [0, 1] its end
 * derivatives are a = e.g_i and b = e.g_j; with D = f_j - f_i its second
 * t-derivative is linear, 6D - 4a - 2b at t = 0 and -6D + 2a + 4b at t = 1, so
 * with s = L t
 *
 *   int_E (W'')^2 ds = L^-3 int_0^1 W_tt^2 dt = 4 L^-3 (a^2 + ab + b^2 - 3D(a + b) + 3D^2).
 *
 * The gradients minimise the sum of this over the edges of the triangulation
 * (each edge once).  Its derivative with respect to g_i vanishes when
 *
 *   [sum_j 2 e e^T / L^3] g_i = sum_j (3D - e.g_j) e / L^3,
 *
 * a 2x2 system per vertex with the neighbours' gradients held fixed: one step
 * of block Gauss-Seidel.  The form is positive definite (it vanishes only when
 * every tangential slope does, i.e. g = 0), so the sweeps converge from any
 * start; and since a^2 + ab + b^2 lies between (a^2 + b^2)/2 and 3(a^2 + b^2)/2
 * the form is spectrally equivalent to its block diagonal, so the rate depends
 * on the local geometry only, not on the number of vertices.
 *
 * scipy starts from zero gradients; here the sweeps start from a local
 * estimate that is exact for linear data (see start_estimate), so that linear
 * functions come out exact to rounding rather than to the tolerance.  Both
 * visit the vertices in index order and stop at the same minimiser to within
 * about the tolerance times the gradient scale. */
#include <math.h>
#include <stdlib.h>

#include "core/internal.h"
#include "gradient_impl.h"
#include "mesh/mesh_impl.h"

#define DEFAULT_TOL 1e-6
#define DEFAULT_MAX_ITER 400

/* Below this ratio of its eigenvalues a vertex's 2x2 matrix is treated as
 * rank one: its incident edges are collinear to working precision (a vertex
 * whose triangles are all slivers), and the gradient across them is left to
 * the minimum-norm choice, zero, rather than amplified rounding. */
#define RANK_TOL 1e-12


/* The (pseudo-)inverse of the symmetric matrix [q0 q1; q1 q2] into inv[3]. */
static void sym2_pinv(double q0, double q1, double q2, double inv[3])
{
  double half_tr = 0.5 * (q0 + q2), dd = 0.5 * (q0 - q2);
  double rad = sqrt(dd * dd + q1 * q1);
  double lmax = half_tr + rad, lmin = half_tr - rad;
  if (!(lmax > 0)) {
    inv[0] = inv[1] = inv[2] = 0;
  } else if (lmin > RANK_TOL * lmax) {
    double det = q0 * q2 - q1 * q1;
    inv[0] = q2 / det;
    inv[1] = -q1 / det;
    inv[2] = q0 / det;
  } else {
    /* unit eigenvector of lmax: (q1, lmax - q0) or (lmax - q2, q1), whichever is longer */
    double vx = q1, vy = lmax - q0, wx = lmax - q2, wy = q1;
    if (wx * wx + wy * wy > vx * vx + vy * vy) {
      vx = wx;
      vy = wy;
    }
    double s = 1 / (lmax * (vx * vx + vy * vy));
    inv[0] = vx * vx * s;
    inv[1] = vx * vy * s;
    inv[2] = vy * vy * s;
  }
}

/* The sweeps' starting point: at each vertex the area-weighted mean of the
 * gradients of the linear interpolant on its triangles.  It is exact for
 * linear data, which the minimiser then reproduces to rounding in one sweep.
 * On smooth data it is rough (long slivers on the hull spoil it there) and
 * saves no sweeps over a zero start; the sweeps converge fast from either.
 * area (n doubles) is scratch. */
static void start_estimate(const frond_mesh *m, const double *f, double *grad, double *area)
{
  frond_index n = frond_mesh_npoints(m), ntri = frond_mesh_ntriangles(m);
  const frond_index *tri = frond_mesh_triangles(m);
  const double *xy = frond_mesh_xy(m);
  for (frond_index i = 0; i < n; i++) grad[2 * i] = grad[2 * i + 1] = area[i] = 0;
  for (frond_index t = 0; t < ntri; t++) {
    const frond_index *v = tri + 3 * t;
    /* twice the area times the gradient: sum_k f_k times the edge opposite k turned outward */
    double gx = 0, gy = 0;
    for (int k = 0; k < 3; k++) {
      const double *a = xy + 2 * v[(k + 1) % 3], *b = xy + 2 * v[(k + 2) % 3];
      gx += f[v[k]] * (a[1] - b[1]);
      gy += f[v[k]] * (b[0] - a[0]);
    }
    const double *p0 = xy + 2 * v[0], *p1 = xy + 2 * v[1], *p2 = xy + 2 * v[2];
    double a2 = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p2[0] - p0[0]) * (p1[1] - p0[1]);
    for (int k = 0; k < 3; k++) {
      grad[2 * v[k]] += gx;
      grad[2 * v[k] + 1] += gy;
      area[v[k]] += a2;
    }
  }
  for (frond_index i = 0; i < n; i++)
    if (area[i] > 0) {
      grad[2 * i] /= area[i];
      grad[2 * i + 1] /= area[i];
    }
}

static frond_status nielson_estimate(const frond_gradient_problem *p, double *grad, double *mid,
                                     frond_error *err)
{
  (void)mid;
  if (!p || !p->mesh || !p->f || !grad)
    return frond__fail(err, FROND_ERR_INVALID, "nielson: NULL %s",
                       !p ? "problem" : !p->mesh ? "mesh" : !p->f ? "values" : "gradient output");
  const frond_mesh *m = p->mesh;
  const double *xy = frond_mesh_xy(m);
  frond_index n = frond_mesh_npoints(m);
  for (frond_index i = 0; i < n; i++)
    if (!isfinite(p->f[i]))
      return frond__fail(err, FROND_ERR_INVALID, "nielson: value %lld is not finite",
                         (long long)i);
  /* The sweeps run on values of unit magnitude (differences over cubed
   * edge lengths overflow for values near 1e305), the gradients are scaled
   * back at the end. */
  double fscale = 0;
  for (frond_index i = 0; i < n; i++) fscale = fmax(fscale, fabs(p->f[i]));
  if (!(fscale > 0)) fscale = 1;
  double *fs = frond__malloc_array(n, sizeof *fs);
  if (!fs) return frond__fail(err, FROND_ERR_NOMEM, "nielson: out of memory");
  for (frond_index i = 0; i < n; i++) fs[i] = p->f[i] / fscale;
  const double *f = fs;
  double tol = p->tol > 0 ? p->tol : DEFAULT_TOL; /* NaN also takes the default */
  int max_iter = p->max_iter > 0 ? p->max_iter : DEFAULT_MAX_ITER;

  frond_index *start = NULL, *adj = NULL;
  if (frond__mesh_vertex_adjacency(m, NULL, &start, &adj) != FROND_OK) {
    free(fs);
    return frond__fail(err, FROND_ERR_NOMEM, "nielson: out of memory");
  }
  frond_index nadj = start[n];
  /* Per directed edge u = e / L^(3/2), so that (e.g_j) e / L^3 = (u.g_j) u;
   * per vertex the constant part of the right-hand side and the inverse of
   * its matrix, which the sweeps do not change. */
  double *u = frond__malloc_array(2 * nadj, sizeof *u);
  double *rhs0 = frond__malloc_array(2 * n, sizeof *rhs0);
  double *qinv = frond__malloc_array(3 * n, sizeof *qinv);
  if (!u || !rhs0 || !qinv) {
    free(start);
    free(adj);
    free(u);
    free(rhs0);
    free(qinv);
    free(fs);
    return frond__fail(err, FROND_ERR_NOMEM, "nielson: out of memory");
  }
  start_estimate(m, f, grad, rhs0);
  double slope = 0; /* the steepest secant: the data's own gradient scale */
  for (frond_index i = 0; i < n; i++) {
    double q0 = 0, q1 = 0, q2 = 0, c0 = 0, c1 = 0;
    for (frond_index a = start[i]; a < start[i + 1]; a++) {
      frond_index j = adj[a];
      double ex = xy[2 * j] - xy[2 * i], ey = xy[2 * j + 1] - xy[2 * i + 1];
      double l2 = ex * ex + ey * ey, l3 = l2 * sqrt(l2), s = 1 / sqrt(l3);
      double ux = ex * s, uy = ey * s;
      u[2 * a] = ux;
      u[2 * a + 1] = uy;
      q0 += ux * ux;
      q1 += ux * uy;
      q2 += uy * uy;
      double w = 3 * (f[j] - f[i]) / l3;
      slope = fmax(slope, fabs(f[j] - f[i]) / sqrt(l2));
      c0 += w * ex;
      c1 += w * ey;
    }
    sym2_pinv(2 * q0, 2 * q1, 2 * q2, qinv + 3 * i);
    rhs0[2 * i] = c0;
    rhs0[2 * i + 1] = c1;
  }

  /* Equal values along every edge: the minimiser is zero, which the sweeps
   * would only approach from the rounding in the start. */
  if (slope == 0)
    for (frond_index i = 0; i < 2 * n; i++) grad[i] = 0;

  /* Stop when the sweep's largest change is below tol times the larger of
   * the largest gradient and the steepest secant: relative to the field as a
   * whole, so that the test does not depend on the units of x, y or f (scipy
   * divides by max(1, |g_i|) instead). */
  double change = 0, scale = slope;
  int sweep = 0;
  for (; sweep < max_iter && slope > 0; sweep++) {
    change = 0;
    scale = slope;
    for (frond_index i = 0; i < n; i++) {
      double r0 = rhs0[2 * i], r1 = rhs0[2 * i + 1];
      for (frond_index a = start[i]; a < start[i + 1]; a++) {
        const double *g = grad + 2 * adj[a];
        double ux = u[2 * a], uy = u[2 * a + 1], d = ux * g[0] + uy * g[1];
        r0 -= d * ux;
        r1 -= d * uy;
      }
      const double *qi = qinv + 3 * i;
      double gx = qi[0] * r0 + qi[1] * r1, gy = qi[1] * r0 + qi[2] * r1;
      change = fmax(change, fmax(fabs(gx - grad[2 * i]), fabs(gy - grad[2 * i + 1])));
      scale = fmax(scale, fmax(fabs(gx), fabs(gy)));
      grad[2 * i] = gx;
      grad[2 * i + 1] = gy;
    }
    if (change <= tol * scale) break;
  }
  free(start);
  free(adj);
  free(u);
  free(rhs0);
  free(qinv);
  free(fs);
  for (frond_index i = 0; i < 2 * n; i++) grad[i] *= fscale;
  if (sweep == max_iter)
    return frond__fail(err, FROND_WARN_NOT_CONVERGED,
                       "nielson: relative change %.3g after %d sweeps, above tol %.3g",
                       change / scale, max_iter, tol);
  return FROND_OK;
}

const frond_gradient_estimator frond__gradient_nielson_desc = {
    .name = "nielson",
    .description = "global minimum-norm network (Nielson 1983), as scipy's CloughTocher2D",
    .gives_midpoints = 0,
    .estimate = nielson_estimate,
};
