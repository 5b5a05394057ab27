/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The Clough-Tocher macro-element in Bernstein-Bezier form.
 *
 * Construction after G. Farin, "Triangular Bernstein-Bezier patches", CAGD 3
 * (1986), sec. 4.3, and M.-J. Lai & L. L. Schumaker, "Spline Functions on
 * Triangulations" (2007), ch. 6.1; the formulas below are derived here.
 *
 * The macro-triangle V0 V1 V2 is split at its centroid C into micro-triangles
 * T_k = (V[k+1], V[k+2], C), indices mod 3, so T_k lies on the edge opposite
 * V_k and holds the points whose k-th barycentric coordinate is the smallest.
 * A cubic on T_k has ten ordinates c_ijl (i + j + l = 3, exponents of the
 * micro-barycentrics of V[k+1], V[k+2], C); those on the micro-edges are
 * shared, leaving 19 distinct ones, stored in b[] as
 *
 *   b[0..2]    c300 at vertex i: the value f_i
 *   b[3+2k]    on macro-edge k, a third of the way from V[k+1] to V[k+2],
 *   b[4+2k]    and a third of the way back from V[k+2]: from the vertex gradients
 *   b[9+i]     on micro-edge V_i C, next to V_i: from the gradient at V_i
 *   b[12+k]    c111 of T_k: from the normal derivative at the midpoint of edge k
 *   b[15+i]    on micro-edge V_i C, next to C: C1 across that micro-edge
 *   b[18]      c003 at C: C1 at the centroid (the mean of b[15..17])
 *
 * The first twelve make the value and gradient at each vertex the given ones
 * (and so the cubic along each macro-edge depends on that edge's data only).
 * c111 of T_k follows from the derivative at the edge midpoint M in the
 * direction C - M, whose tangential part comes from that edge cubic and whose
 * normal part is the given one: the normal derivative along an edge is then
 * the quadratic through its values at the ends and the middle, which both
 * triangles sharing the edge agree on, hence C1 across macro-edges.  Across
 * the micro-edge V_i C the opposite vertices satisfy V[i+1] + V[i+2] =
 * 3C - V_i, so the C1 condition of the two cubics reads, for each pair of
 * ordinates next to the edge, (left + right) = 3 * (edge ordinate nearer C) -
 * (edge ordinate nearer V_i); at the row next to V_i it holds by construction,
 * at the middle row it fixes b[15+i], at the row at C it fixes b[18]. */
#include <float.h>
#include <math.h>

#include "ct_impl.h"
#include "core/internal.h"

/* Below this |det| / (longest edge)^2, i.e. this height-to-length ratio, a
 * triangle is degenerate to working precision: the barycentric coordinates
 * would carry no correct digits. */
#define DEGENERATE_RATIO (64 * DBL_EPSILON)

static int all_finite(int n, const double *v)
{
  for (int i = 0; i < n; i++)
    if (!isfinite(v[i])) return 0;
  return 1;
}

frond_status frond_ct_element_setup(frond_ct_element *e, const double p[6], const double f[3],
                                    const double g[6], const double mid[6])
{
  if (!e || !p || !f || !g) return FROND_ERR_INVALID;
  if (!all_finite(6, p) || !all_finite(3, f) || !all_finite(6, g)) return FROND_ERR_INVALID;
  if (mid && !all_finite(6, mid)) return FROND_ERR_INVALID;

  /* vertices relative to V0: keeps the differences exact for sites far from
   * the origin */
  double u[3][2] = {{0, 0}, {p[2] - p[0], p[3] - p[1]}, {p[4] - p[0], p[5] - p[1]}};
  double det = u[1][0] * u[2][1] - u[2][0] * u[1][1];
  double l2 = 0;
  for (int k = 0; k < 3; k++) {
    int i1 = (k + 1) % 3, i2 = (k + 2) % 3;
    double ex = u[i2][0] - u[i1][0], ey = u[i2][1] - u[i1][1];
    l2 = fmax(l2, ex * ex + ey * ey);
  }
  if (!isfinite(det) || !(fabs(det) > DEGENERATE_RATIO * l2)) return FROND_ERR_INVALID;

  double *b = e->b;
  double cx = (u[1][0] + u[2][0]) / 3, cy = (u[1][1] + u[2][1]) / 3;
  for (int i = 0; i < 3; i++) {
    b[i] = f[i];
    b[9 + i] = f[i] + (g[2 * i] * (cx - u[i][0]) + g[2 * i + 1] * (cy - u[i][1])) / 3;
  }
  for (int k = 0; k < 3; k++) {
    int i1 = (k + 1) % 3, i2 = (k + 2) % 3;
    double ex = u[i2][0] - u[i1][0], ey = u[i2][1] - u[i1][1];
    b[3 + 2 * k] = f[i1] + (g[2 * i1] * ex + g[2 * i1 + 1] * ey) / 3;
    b[4 + 2 * k] = f[i2] - (g[2 * i2] * ex + g[2 * i2 + 1] * ey) / 3;
  }
  for (int k = 0; k < 3; k++) {
    int i1 = (k + 1) % 3, i2 = (k + 2) % 3;
    double ex = u[i2][0] - u[i1][0], ey = u[i2][1] - u[i1][1];
    /* w = C - M = (V_k - M) / 3, M the midpoint of edge k */
    double wx = (u[k][0] - 0.5 * (u[i1][0] + u[i2][0])) / 3;
    double wy = (u[k][1] - 0.5 * (u[i1][1] + u[i2][1])) / 3;
    /* gradient . (-ey, ex): the normal derivative times the edge length;
     * only this component of mid is used */
    double gn = mid ? -mid[2 * k] * ey + mid[2 * k + 1] * ex
                    : 0.5 * (-(g[2 * i1] + g[2 * i2]) * ey + (g[2 * i1 + 1] + g[2 * i2 + 1]) * ex);
    double c300 = b[i1], c210 = b[3 + 2 * k], c120 = b[4 + 2 * k], c030 = b[i2];
    /* d/ds at s = 1/2 of the edge cubic, s = 0 at V[k+1], s = 1 at V[k+2] */
    double ds = 0.75 * (c030 + c120 - c210 - c300);
    double dw = (gn * (-ey * wx + ex * wy) + ds * (ex * wx + ey * wy)) / (ex * ex + ey * ey);
    /* the derivative of the cubic on T_k at M in the direction w, written with
     * its ordinates, solved for c111 */
    b[12 + k] = (2.0 / 3.0) * dw - 0.5 * (b[9 + i1] + b[9 + i2]) + 0.25 * (c300 + c030) +
                0.75 * (c210 + c120);
  }
  for (int i = 0; i < 3; i++)
    b[15 + i] = (b[12 + (i + 1) % 3] + b[12 + (i + 2) % 3] + b[9 + i]) / 3;
  b[18] = (b[15] + b[16] + b[17]) / 3;

  for (int i = 0; i < 6; i++) e->p[i] = p[i];
  return FROND_OK;
}

void frond_ct_element_eval(const frond_ct_element *e, double x, double y, double *val,
                           double grad[2], double hess[3])
{
  const double *p = e->p, *b = e->b;
  double d1x = p[2] - p[0], d1y = p[3] - p[1], d2x = p[4] - p[0], d2y = p[5] - p[1];
  /* det is written as both numerators are at the vertices, and divides them
   * rather than multiplying by its inverse, so that a vertex gets exactly
   * (1, 0, 0), (0, 1, 0) or (0, 0, 1): the surface then takes the data there
   * however large the gradients beside them (a rounded 1 - 2^-53 once missed
   * a value by 2e-10 of it next to gradients a million times the data's) */
  double det = d1x * d2y - d1y * d2x, inv = 1 / det;
  double dx = x - p[0], dy = y - p[1];
  double l[3];
  l[1] = (dx * d2y - dy * d2x) / det;
  l[2] = (d1x * dy - d1y * dx) / det;
  l[0] = 1 - l[1] - l[2];

  int k = 0;
  if (l[1] < l[k]) k = 1;
  if (l[2] < l[k]) k = 2;
  int i1 = k == 2 ? 0 : k + 1, i2 = k == 0 ? 2 : k - 1;

  /* micro-barycentrics: P = (l1 - lk) V[k+1] + (l2 - lk) V[k+2] + 3 lk C */
  double s = l[i1] - l[k], t = l[i2] - l[k], r = 3 * l[k];
  double c300 = b[i1], c210 = b[3 + 2 * k], c120 = b[4 + 2 * k], c030 = b[i2];
  double c201 = b[9 + i1], c111 = b[12 + k], c021 = b[9 + i2];
  double c102 = b[15 + i1], c012 = b[15 + i2], c003 = b[18];

  /* de Casteljau: the quadratic, then the linear ordinates at (s, t, r) */
  double q200 = s * c300 + t * c210 + r * c201;
  double q110 = s * c210 + t * c120 + r * c111;
  double q020 = s * c120 + t * c030 + r * c021;
  double q101 = s * c201 + t * c111 + r * c102;
  double q011 = s * c111 + t * c021 + r * c012;
  double q002 = s * c102 + t * c012 + r * c003;
  double a100 = s * q200 + t * q110 + r * q101;
  double a010 = s * q110 + t * q020 + r * q011;
  double a001 = s * q101 + t * q011 + r * q002;
  if (val) *val = s * a100 + t * a010 + r * a001;
  if (!grad && !hess) return;

  /* x and y derivatives of s and t (those of r are minus their sum) */
  double gl[3][2];
  gl[1][0] = d2y * inv;
  gl[1][1] = -d2x * inv;
  gl[2][0] = -d1y * inv;
  gl[2][1] = d1x * inv;
  gl[0][0] = -gl[1][0] - gl[2][0];
  gl[0][1] = -gl[1][1] - gl[2][1];
  double sx = gl[i1][0] - gl[k][0], sy = gl[i1][1] - gl[k][1];
  double tx = gl[i2][0] - gl[k][0], ty = gl[i2][1] - gl[k][1];

  /* D_v p = 3 sum_i v_i a_i over barycentric directions v (sum v_i = 0) */
  if (grad) {
    double ds = a100 - a001, dt = a010 - a001;
    grad[0] = 3 * (ds * sx + dt * tx);
    grad[1] = 3 * (ds * sy + dt * ty);
  }
  /* D_u D_v p = 6 sum_ij u_i v_j q_(ei+ej), with r eliminated */
  if (hess) {
    double hss = q200 - 2 * q101 + q002;
    double hst = q110 - q101 - q011 + q002;
    double htt = q020 - 2 * q011 + q002;
    hess[0] = 6 * (sx * sx * hss + 2 * sx * tx * hst + tx * tx * htt);
    hess[1] = 6 * (sx * sy * hss + (sx * ty + tx * sy) * hst + tx * ty * htt);
    hess[2] = 6 * (sy * sy * hss + 2 * sy * ty * hst + ty * ty * htt);
  }
}
