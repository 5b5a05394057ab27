/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The Clough-Tocher element and surface: polynomial reproduction (cubics by
 * the full element, quadratics only by the reduced one), interpolation of the
 * vertex and midpoint data, C1 across the inner micro-edges and across macro
 * edges, second derivatives against differences, surfaces over meshes, errors. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "frond/ct.h"
#include "frond/mesh.h"

/* ---- test data ------------------------------------------------------------ */

/* value, gradient and (fxx, fxy, fyy) of a fixed polynomial of degree d */
static void poly(int d, double x, double y, double out[6])
{
  double v = 0.5 + 1.5 * x - 0.7 * y, gx = 1.5, gy = -0.7, hxx = 0, hxy = 0, hyy = 0;
  if (d >= 2) {
    v += 0.8 * x * x - 1.1 * x * y + 0.3 * y * y;
    gx += 1.6 * x - 1.1 * y;
    gy += -1.1 * x + 0.6 * y;
    hxx += 1.6;
    hxy += -1.1;
    hyy += 0.6;
  }
  if (d >= 3) {
    v += 0.4 * x * x * x + 0.9 * x * x * y - 0.6 * x * y * y + 0.2 * y * y * y;
    gx += 1.2 * x * x + 1.8 * x * y - 0.6 * y * y;
    gy += 0.9 * x * x - 1.2 * x * y + 0.6 * y * y;
    hxx += 2.4 * x + 1.8 * y;
    hxy += 1.8 * x - 1.2 * y;
    hyy += -1.2 * x + 1.2 * y;
  }
  out[0] = v;
  out[1] = gx;
  out[2] = gy;
  out[3] = hxx;
  out[4] = hxy;
  out[5] = hyy;
}

/* A smooth non-polynomial function with its gradient. */
static void smooth(double x, double y, double out[3])
{
  out[0] = sin(2 * x) * cos(3 * y) + x * y;
  out[1] = 2 * cos(2 * x) * cos(3 * y) + y;
  out[2] = -3 * sin(2 * x) * sin(3 * y) + x;
}

/* Triangle shapes: plain, equilateral, obtuse, clockwise, thin slivers (the
 * small height at an edge and at a vertex), and far from the origin. */
#define NSHAPES 8
static const double shapes[NSHAPES][6] = {
    {0, 0, 1, 0, 0, 1},
    {0.1, 0.2, 1.1, 0.2, 0.6, 1.066025403784439},
    {0, 0, 2, 0, 1.7, 0.4},
    {0.3, -0.4, 0.1, 0.5, 1.0, -0.2},
    {0, 0, 1, 0, 0.5, 1e-3},
    {0.2, 0.1, 1.2, 0.102, 1.2, 0.098},
    {0.05, 0.9, 0.95, 0.1, 0.5, 0.5005},
    {1000.2, 2000.1, 1000.7, 2000.3, 1000.4, 2000.9},
};

/* poly(d) centred near triangle p: a test of relative accuracy for triangles
 * far from the origin, not of how large cubics grow there */
static void poly_near(int d, const double p[6], double x, double y, double o[6])
{
  poly(d, x - nearbyint(p[0]), y - nearbyint(p[1]), o);
}

/* data of poly_near(d) at the vertices (and exact midpoint gradients in mid) */
static void poly_data(int d, const double p[6], double f[3], double g[6], double mid[6])
{
  double o[6];
  for (int i = 0; i < 3; i++) {
    poly_near(d, p, p[2 * i], p[2 * i + 1], o);
    f[i] = o[0];
    g[2 * i] = o[1];
    g[2 * i + 1] = o[2];
  }
  for (int k = 0; k < 3; k++) {
    int i1 = (k + 1) % 3, i2 = (k + 2) % 3;
    poly_near(d, p, 0.5 * (p[2 * i1] + p[2 * i2]), 0.5 * (p[2 * i1 + 1] + p[2 * i2 + 1]), o);
    mid[2 * k] = o[1];
    mid[2 * k + 1] = o[2];
  }
}

/* a uniformly random point of triangle p */
static void random_point(const double p[6], unsigned long long *s, double q[2])
{
  double u = test_uniform(s), v = test_uniform(s);
  if (u + v > 1) {
    u = 1 - u;
    v = 1 - v;
  }
  q[0] = p[0] + u * (p[2] - p[0]) + v * (p[4] - p[0]);
  q[1] = p[1] + u * (p[3] - p[1]) + v * (p[5] - p[1]);
}

static void random_data(unsigned long long *s, double *v, int n)
{
  for (int i = 0; i < n; i++) v[i] = 4 * test_uniform(s) - 2;
}

/* height over longest edge: derivatives lose digits like its powers */
static double aspect(const double p[6])
{
  double det = (p[2] - p[0]) * (p[5] - p[1]) - (p[4] - p[0]) * (p[3] - p[1]);
  double l2 = 0;
  for (int k = 0; k < 3; k++) {
    double ex = p[2 * ((k + 2) % 3)] - p[2 * ((k + 1) % 3)];
    double ey = p[2 * ((k + 2) % 3) + 1] - p[2 * ((k + 1) % 3) + 1];
    l2 = fmax(l2, ex * ex + ey * ey);
  }
  return fabs(det) / l2;
}

/* Value and gradient tolerances for element e of arbitrary data: c times
 * the rounding of the ordinates (relative to the values' and gradients'
 * sizes fs, gs) and of the evaluation point's coordinates (size r) times the
 * first and second derivatives (gs, hs); arbitrary data on a sliver make hs
 * as large as 1 / height^2. */
static void tolerances(const frond_ct_element *e, double c, double *tv, double *tg)
{
  unsigned long long s = 999;
  double fs = 1, gs = 1, hs = 1, r = 1;
  for (int i = 0; i < 6; i++) r = fmax(r, fabs(e->p[i]));
  for (int n = 0; n < 300; n++) {
    double q[2], v, g[2], h[3];
    random_point(e->p, &s, q);
    frond_ct_element_eval(e, q[0], q[1], &v, g, h);
    fs = fmax(fs, fabs(v));
    gs = fmax(gs, fmax(fabs(g[0]), fabs(g[1])));
    hs = fmax(hs, fmax(fabs(h[0]), fmax(fabs(h[1]), fabs(h[2]))));
  }
  if (tv) *tv = c * DBL_EPSILON * (fs + gs * r);
  if (tg) *tg = c * DBL_EPSILON * (gs + hs * r);
}

static double grad_tol(const frond_ct_element *e, double c)
{
  double tg;
  tolerances(e, c, NULL, &tg);
  return tg;
}

/* Largest errors of element e against poly_near(d) at np random points: value and
 * gradient relative to the data's size, Hessian relative to its size. */
static void poly_errors(const frond_ct_element *e, int d, int np, unsigned long long seed,
                        double err[3])
{
  unsigned long long s = seed;
  double o[6], scale = 1;
  for (int i = 0; i < 3; i++) {
    poly_near(d, e->p, e->p[2 * i], e->p[2 * i + 1], o);
    scale = fmax(scale, fmax(fabs(o[0]), fmax(fabs(o[1]), fabs(o[2]))));
  }
  err[0] = err[1] = err[2] = 0;
  for (int n = 0; n < np; n++) {
    double q[2], v, g[2], h[3];
    random_point(e->p, &s, q);
    frond_ct_element_eval(e, q[0], q[1], &v, g, h);
    poly_near(d, e->p, q[0], q[1], o);
    err[0] = fmax(err[0], fabs(v - o[0]) / scale);
    err[1] = fmax(err[1], fmax(fabs(g[0] - o[1]), fabs(g[1] - o[2])) / scale);
    double hs = fmax(1, fmax(fabs(o[3]), fmax(fabs(o[4]), fabs(o[5]))));
    err[2] = fmax(err[2], fmax(fabs(h[0] - o[3]), fmax(fabs(h[1] - o[4]), fabs(h[2] - o[5]))) / hs);
  }
}

/* ---- the element ------------------------------------------------------------ */

START_TEST(full_reproduces_cubics)
{
  const double *p = shapes[_i];
  double f[3], g[6], mid[6], err[3];
  frond_ct_element e;
  poly_data(3, p, f, g, mid);
  ck_assert_int_eq(frond_ct_element_setup(&e, p, f, g, mid), FROND_OK);
  poly_errors(&e, 3, 500, 7 + _i, err);
  double a = aspect(p);
  ck_assert_msg(err[0] < 1e-12, "shape %d: value error %g", _i, err[0]);
  /* gradients of a thin triangle lose digits like its aspect ratio, second
   * derivatives like its square */
  ck_assert_msg(err[1] < 1e-12 * fmax(1, 1e-2 / a), "shape %d: gradient error %g", _i, err[1]);
  ck_assert_msg(err[2] < 1e-12 / (a * a), "shape %d: Hessian error %g", _i, err[2]);
}
END_TEST

/* x^i y^j with its derivatives (as poly's out) */
static void monomial(int i, int j, double x, double y, double o[6])
{
  double xi[4] = {1, x, x * x, x * x * x}, yj[4] = {1, y, y * y, y * y * y};
  o[0] = xi[i] * yj[j];
  o[1] = i >= 1 ? i * xi[i - 1] * yj[j] : 0;
  o[2] = j >= 1 ? j * xi[i] * yj[j - 1] : 0;
  o[3] = i >= 2 ? i * (i - 1) * xi[i - 2] * yj[j] : 0;
  o[4] = i >= 1 && j >= 1 ? i * j * xi[i - 1] * yj[j - 1] : 0;
  o[5] = j >= 2 ? j * (j - 1) * xi[i] * yj[j - 2] : 0;
}

START_TEST(full_reproduces_each_cubic_monomial)
{
  /* by linearity, every cubic: the ten monomials about the first vertex */
  const double *p = shapes[_i];
  double a = aspect(p), tg = 1e-12 * fmax(1, 1e-2 / a);
  for (int i = 0; i <= 3; i++)
    for (int j = 0; i + j <= 3; j++) {
      double f[3], g[6], mid[6], o[6];
      for (int v = 0; v < 3; v++) {
        monomial(i, j, p[2 * v] - p[0], p[2 * v + 1] - p[1], o);
        f[v] = o[0], g[2 * v] = o[1], g[2 * v + 1] = o[2];
      }
      for (int k = 0; k < 3; k++) {
        int i1 = (k + 1) % 3, i2 = (k + 2) % 3;
        monomial(i, j, 0.5 * (p[2 * i1] + p[2 * i2]) - p[0],
                 0.5 * (p[2 * i1 + 1] + p[2 * i2 + 1]) - p[1], o);
        mid[2 * k] = o[1], mid[2 * k + 1] = o[2];
      }
      frond_ct_element e;
      ck_assert_int_eq(frond_ct_element_setup(&e, p, f, g, mid), FROND_OK);
      unsigned long long s = 31;
      for (int n = 0; n < 100; n++) {
        double q[2], val, gr[2];
        random_point(p, &s, q);
        frond_ct_element_eval(&e, q[0], q[1], &val, gr, NULL);
        monomial(i, j, q[0] - p[0], q[1] - p[1], o);
        ck_assert_msg(fabs(val - o[0]) < 1e-12, "shape %d x^%d y^%d: %g vs %g", _i, i, j, val,
                      o[0]);
        ck_assert_msg(fabs(gr[0] - o[1]) < tg && fabs(gr[1] - o[2]) < tg,
                      "shape %d x^%d y^%d: gradient (%g %g) vs (%g %g)", _i, i, j, gr[0], gr[1],
                      o[1], o[2]);
      }
    }
}
END_TEST

START_TEST(reduced_reproduces_quadratics)
{
  const double *p = shapes[_i];
  double f[3], g[6], mid[6], err[3];
  frond_ct_element e;
  for (int d = 1; d <= 2; d++) {
    poly_data(d, p, f, g, mid);
    ck_assert_int_eq(frond_ct_element_setup(&e, p, f, g, NULL), FROND_OK);
    poly_errors(&e, d, 500, 3 + _i, err);
    double a = aspect(p);
    ck_assert_msg(err[0] < 1e-12, "shape %d degree %d: value error %g", _i, d, err[0]);
    ck_assert_msg(err[1] < 1e-12 * fmax(1, 1e-2 / a), "shape %d: gradient error %g", _i, err[1]);
    ck_assert_msg(err[2] < 1e-12 / (a * a), "shape %d: Hessian error %g", _i, err[2]);
  }
}
END_TEST

START_TEST(reduced_misses_cubics)
{
  /* the test above can fail: the reduced element does not reproduce a cubic
   * whose normal derivative is not linear along the edges, while the full one
   * does on the same triangle */
  const double *p = shapes[_i];
  double f[3], g[6], mid[6], err[3], err_full[3];
  frond_ct_element e;
  poly_data(3, p, f, g, mid);
  ck_assert_int_eq(frond_ct_element_setup(&e, p, f, g, NULL), FROND_OK);
  poly_errors(&e, 3, 200, 5, err);
  ck_assert_int_eq(frond_ct_element_setup(&e, p, f, g, mid), FROND_OK);
  poly_errors(&e, 3, 200, 5, err_full);
  ck_assert_msg(err[0] > 1e-8, "shape %d: reduced value error only %g", _i, err[0]);
  ck_assert_msg(err[1] > 1e-6, "shape %d: reduced gradient error only %g", _i, err[1]);
  ck_assert_msg(err_full[0] < 1e-12, "shape %d: full value error %g", _i, err_full[0]);
}
END_TEST

START_TEST(interpolates_vertex_data)
{
  unsigned long long s = 101 + _i;
  const double *p = shapes[_i];
  double f[3], g[6], mid[6];
  random_data(&s, f, 3);
  random_data(&s, g, 6);
  random_data(&s, mid, 6);
  for (int full = 0; full <= 1; full++) {
    frond_ct_element e;
    ck_assert_int_eq(frond_ct_element_setup(&e, p, f, g, full ? mid : NULL), FROND_OK);
    for (int i = 0; i < 3; i++) {
      double v, gr[2];
      frond_ct_element_eval(&e, p[2 * i], p[2 * i + 1], &v, gr, NULL);
      ck_assert_double_eq_tol(v, f[i], 1e-13);
      double tol = grad_tol(&e, 64);
      ck_assert_double_eq_tol(gr[0], g[2 * i], tol);
      ck_assert_double_eq_tol(gr[1], g[2 * i + 1], tol);
    }
  }
}
END_TEST

START_TEST(vertex_values_exact_under_steep_gradients)
{
  /* The vertices' barycentric coordinates are exact, so the element takes
   * its data there whatever the gradients: with det 49, for which 49 * (1/49)
   * rounds to 1 - 2^-53, vertex 1 once got a weight of 1.1e-16 at vertex 0,
   * which gradients 1e12 times the data's turned into an error of 1e-3 (the
   * fuzzer met it next to an ill-posed patch's gradients, fuzz_interp). */
  const double p[6] = {0, 0, 7, 0, 0, 7}, f[3] = {0.25, -0.5, 1};
  const double g[6] = {3e12, -1e12, -2e12, 5e11, 1e12, 4e12};
  for (int full = 0; full <= 1; full++) {
    frond_ct_element e;
    ck_assert_int_eq(frond_ct_element_setup(&e, p, f, g, full ? g : NULL), FROND_OK);
    for (int i = 0; i < 3; i++) {
      double v;
      frond_ct_element_eval(&e, p[2 * i], p[2 * i + 1], &v, NULL, NULL);
      ck_assert_msg(v == f[i], "vertex %d: %.17g, data %.17g", i, v, f[i]);
    }
  }
}
END_TEST

START_TEST(midpoint_normal_derivative)
{
  unsigned long long s = 211 + _i;
  const double *p = shapes[_i];
  double f[3], g[6], mid[6];
  random_data(&s, f, 3);
  random_data(&s, g, 6);
  random_data(&s, mid, 6);
  for (int full = 0; full <= 1; full++) {
    frond_ct_element e;
    ck_assert_int_eq(frond_ct_element_setup(&e, p, f, g, full ? mid : NULL), FROND_OK);
    for (int k = 0; k < 3; k++) {
      int i1 = (k + 1) % 3, i2 = (k + 2) % 3;
      double ex = p[2 * i2] - p[2 * i1], ey = p[2 * i2 + 1] - p[2 * i1 + 1];
      double len = hypot(ex, ey), nx = -ey / len, ny = ex / len;
      double gr[2], mx = 0.5 * (p[2 * i1] + p[2 * i2]), my = 0.5 * (p[2 * i1 + 1] + p[2 * i2 + 1]);
      frond_ct_element_eval(&e, mx, my, NULL, gr, NULL);
      double want = full ? mid[2 * k] * nx + mid[2 * k + 1] * ny
                         : 0.5 * ((g[2 * i1] + g[2 * i2]) * nx +
                                  (g[2 * i1 + 1] + g[2 * i2 + 1]) * ny);
      double tol = grad_tol(&e, 64);
      ck_assert_msg(fabs(gr[0] * nx + gr[1] * ny - want) < tol, "shape %d edge %d: %.17g vs %.17g",
                    _i, k, gr[0] * nx + gr[1] * ny, want);
    }
  }
}
END_TEST

/* The one-sided limit at q of the cubic holding q + h n for small h > 0: the
 * value and gradient along that line are polynomials of degree at most 3, so
 * cubic extrapolation from four samples is exact up to rounding. */
static void one_sided(const frond_ct_element *e, const double q[2], const double n[2], double h,
                      double out[3])
{
  static const double w[4] = {4, -6, 4, -1};
  out[0] = out[1] = out[2] = 0;
  for (int j = 0; j < 4; j++) {
    double v, g[2];
    frond_ct_element_eval(e, q[0] + (j + 1) * h * n[0], q[1] + (j + 1) * h * n[1], &v, g, NULL);
    out[0] += w[j] * v;
    out[1] += w[j] * g[0];
    out[2] += w[j] * g[1];
  }
}

START_TEST(c1_across_micro_edges)
{
  unsigned long long s = 307 + _i;
  const double *p = shapes[_i];
  double f[3], g[6], mid[6];
  random_data(&s, f, 3);
  random_data(&s, g, 6);
  random_data(&s, mid, 6);
  double cx = (p[0] + p[2] + p[4]) / 3, cy = (p[1] + p[3] + p[5]) / 3;
  double a = aspect(p);
  for (int full = 0; full <= 1; full++) {
    frond_ct_element e;
    ck_assert_int_eq(frond_ct_element_setup(&e, p, f, g, full ? mid : NULL), FROND_OK);
    for (int i = 0; i < 3; i++) {
      double ex = cx - p[2 * i], ey = cy - p[2 * i + 1], len = hypot(ex, ey);
      double n[2] = {-ey / len, ex / len}, m[2] = {ey / len, -ex / len};
      for (int j = 1; j <= 9; j++) {
        double tau = 0.1 * j, q[2] = {p[2 * i] + tau * ex, p[2 * i + 1] + tau * ey};
        /* steps small enough to stay in the two micro-triangles at this point */
        double h = 1e-3 * a * len * fmin(tau, 1 - tau);
        double l[3], r[3];
        one_sided(&e, q, n, h, l);
        one_sided(&e, q, m, h, r);
        /* the extrapolation weights sum to 15 in magnitude */
        double tolv, tol;
        tolerances(&e, 1024, &tolv, &tol);
        ck_assert_msg(fabs(l[0] - r[0]) < tolv, "edge %d at %g: value jump %g", i, tau,
                      l[0] - r[0]);
        ck_assert_msg(fabs(l[1] - r[1]) < tol && fabs(l[2] - r[2]) < tol,
                      "shape %d edge %d at %g: gradient jump %g %g", _i, i, tau, l[1] - r[1],
                      l[2] - r[2]);
      }
    }
  }
}
END_TEST

START_TEST(c1_across_macro_edges)
{
  /* triangles (V0, V1, V2) and (V3, V2, V1) share the edge opposite their first
   * vertex; any vertex data and one midpoint gradient on it make them C1,
   * and another gradient on the other side breaks it (the test can fail) */
  static const double v[4][2] = {{0, 0}, {1, 0}, {0.3, 0.9}, {1.2, 0.8}};
  unsigned long long s = 401;
  double fv[4], gv[8], mida[6], midb[6];
  random_data(&s, fv, 4);
  random_data(&s, gv, 8);
  random_data(&s, mida, 6);
  random_data(&s, midb, 6);
  midb[0] = mida[0];
  midb[1] = mida[1];
  const int ia[3] = {0, 1, 2}, ib[3] = {3, 2, 1};
  double pa[6], pb[6], fa[3], fb[3], ga[6], gb[6];
  for (int j = 0; j < 3; j++) {
    pa[2 * j] = v[ia[j]][0], pa[2 * j + 1] = v[ia[j]][1];
    pb[2 * j] = v[ib[j]][0], pb[2 * j + 1] = v[ib[j]][1];
    fa[j] = fv[ia[j]], fb[j] = fv[ib[j]];
    ga[2 * j] = gv[2 * ia[j]], ga[2 * j + 1] = gv[2 * ia[j] + 1];
    gb[2 * j] = gv[2 * ib[j]], gb[2 * j + 1] = gv[2 * ib[j] + 1];
  }
  for (int variant = 0; variant < 3; variant++) {
    frond_ct_element A, B;
    const double *ma = variant == 1 ? NULL : mida, *mb = variant == 1 ? NULL : midb;
    double other[6];
    if (variant == 2) {
      memcpy(other, midb, sizeof other);
      other[0] += 0.5;
      mb = other;
    }
    ck_assert_int_eq(frond_ct_element_setup(&A, pa, fa, ga, ma), FROND_OK);
    ck_assert_int_eq(frond_ct_element_setup(&B, pb, fb, gb, mb), FROND_OK);
    double jump_v = 0, jump_g = 0;
    for (int j = 0; j < 20; j++) {
      double t = (j + 0.5) / 20;
      double x = v[1][0] + t * (v[2][0] - v[1][0]), y = v[1][1] + t * (v[2][1] - v[1][1]);
      double va, vb, gra[2], grb[2];
      frond_ct_element_eval(&A, x, y, &va, gra, NULL);
      frond_ct_element_eval(&B, x, y, &vb, grb, NULL);
      jump_v = fmax(jump_v, fabs(va - vb));
      jump_g = fmax(jump_g, fmax(fabs(gra[0] - grb[0]), fabs(gra[1] - grb[1])));
    }
    ck_assert_msg(jump_v < 1e-13, "variant %d: value jump %g", variant, jump_v);
    if (variant < 2)
      ck_assert_msg(jump_g < 1e-12, "variant %d: gradient jump %g", variant, jump_g);
    else
      ck_assert_msg(jump_g > 1e-2, "different midpoint gradients: gradient jump only %g",
                    jump_g);
  }
}
END_TEST

START_TEST(hessian_matches_differences)
{
  unsigned long long s = 503 + _i;
  const double *p = shapes[_i];
  double f[3], g[6], mid[6];
  random_data(&s, f, 3);
  random_data(&s, g, 6);
  random_data(&s, mid, 6);
  double a = aspect(p);
  double len = fmax(hypot(p[2] - p[0], p[3] - p[1]), hypot(p[4] - p[0], p[5] - p[1]));
  /* the gradient is quadratic on a micro-triangle, so central differences are
   * exact there up to rounding; keep the stencil clear of the micro-edges */
  double h = 1e-4 * a * len;
  for (int full = 0; full <= 1; full++) {
    frond_ct_element e;
    ck_assert_int_eq(frond_ct_element_setup(&e, p, f, g, full ? mid : NULL), FROND_OK);
    for (int tested = 0; tested < 100;) {
      double u = test_uniform(&s), w = test_uniform(&s);
      double l[3] = {1 - u - w, u, w};
      if (l[0] < 0.01) continue;
      /* the two smallest barycentrics must differ by more than the stencil moves them */
      double lo = fmin(l[0], fmin(l[1], l[2])), mid2 = l[0] + l[1] + l[2] - lo -
                                                      fmax(l[0], fmax(l[1], l[2]));
      if (mid2 - lo < 0.01) continue;
      tested++;
      double x = l[0] * p[0] + l[1] * p[2] + l[2] * p[4];
      double y = l[0] * p[1] + l[1] * p[3] + l[2] * p[5];
      double hs[3], gxp[2], gxm[2], gyp[2], gym[2];
      frond_ct_element_eval(&e, x, y, NULL, NULL, hs);
      frond_ct_element_eval(&e, x + h, y, NULL, gxp, NULL);
      frond_ct_element_eval(&e, x - h, y, NULL, gxm, NULL);
      frond_ct_element_eval(&e, x, y + h, NULL, gyp, NULL);
      frond_ct_element_eval(&e, x, y - h, NULL, gym, NULL);
      double fd[4] = {(gxp[0] - gxm[0]) / (2 * h), (gyp[0] - gym[0]) / (2 * h),
                      (gxp[1] - gxm[1]) / (2 * h), (gyp[1] - gym[1]) / (2 * h)};
      double scale = fmax(1, fmax(fabs(hs[0]), fmax(fabs(hs[1]), fabs(hs[2]))));
      double tol = 1e-7 * scale;
      ck_assert_msg(fabs(fd[0] - hs[0]) < tol, "shape %d: fxx %g vs %g", _i, hs[0], fd[0]);
      ck_assert_msg(fabs(fd[1] - hs[1]) < tol, "shape %d: fxy %g vs %g", _i, hs[1], fd[1]);
      ck_assert_msg(fabs(fd[2] - hs[1]) < tol, "shape %d: fyx %g vs %g", _i, hs[1], fd[2]);
      ck_assert_msg(fabs(fd[3] - hs[2]) < tol, "shape %d: fyy %g vs %g", _i, hs[2], fd[3]);
    }
  }
}
END_TEST

START_TEST(vertex_order_is_immaterial)
{
  /* a rotation and a reflection of the vertex order (the reflection makes the
   * triangle clockwise) describe the same element */
  static const int perm[3][3] = {{0, 1, 2}, {1, 2, 0}, {0, 2, 1}};
  unsigned long long s = 601 + _i;
  const double *p = shapes[_i];
  double f[3], g[6], mid[6];
  random_data(&s, f, 3);
  random_data(&s, g, 6);
  random_data(&s, mid, 6);
  frond_ct_element e[3][2];
  for (int r = 0; r < 3; r++) {
    double pp[6], fp[3], gp[6], mp[6];
    for (int j = 0; j < 3; j++) {
      int o = perm[r][j]; /* edge opposite vertex j is the edge opposite o before */
      pp[2 * j] = p[2 * o], pp[2 * j + 1] = p[2 * o + 1];
      fp[j] = f[o];
      gp[2 * j] = g[2 * o], gp[2 * j + 1] = g[2 * o + 1];
      mp[2 * j] = mid[2 * o], mp[2 * j + 1] = mid[2 * o + 1];
    }
    ck_assert_int_eq(frond_ct_element_setup(&e[r][0], pp, fp, gp, mp), FROND_OK);
    ck_assert_int_eq(frond_ct_element_setup(&e[r][1], pp, fp, gp, NULL), FROND_OK);
  }
  double tol = fmax(grad_tol(&e[0][0], 64), grad_tol(&e[0][1], 64));
  for (int n = 0; n < 200; n++) {
    double q[2];
    random_point(p, &s, q);
    for (int full = 0; full <= 1; full++) {
      double v0, g0[2];
      frond_ct_element_eval(&e[0][full], q[0], q[1], &v0, g0, NULL);
      for (int r = 1; r < 3; r++) {
        double v, gr[2];
        frond_ct_element_eval(&e[r][full], q[0], q[1], &v, gr, NULL);
        ck_assert_double_eq_tol(v, v0, 1e-12);
        ck_assert_double_eq_tol(gr[0], g0[0], tol);
        ck_assert_double_eq_tol(gr[1], g0[1], tol);
      }
    }
  }
}
END_TEST

START_TEST(degenerate_triangles_rejected)
{
  static const double bad[][6] = {
      {0, 0, 1, 1, 2, 2},           /* collinear */
      {0, 0, 1, 0, 0, 0},           /* two vertices coincide */
      {3, 3, 3, 3, 3, 3},           /* all coincide */
      {0, 0, 1, 0, 0.5, 1e-18},     /* collinear to working precision */
      {1e6, 1e6, 1e6 + 1, 1e6, 1e6 + 2, 1e6},
      {0, 0, 1, 0, NAN, 1},
      {0, 0, INFINITY, 0, 0, 1},
  };
  double f[3] = {1, 2, 3}, g[6] = {0}, mid[6] = {0};
  frond_ct_element e;
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    ck_assert_msg(frond_ct_element_setup(&e, bad[i], f, g, mid) == FROND_ERR_INVALID, "case %zu",
                  i);
    ck_assert_msg(frond_ct_element_setup(&e, bad[i], f, g, NULL) == FROND_ERR_INVALID,
                  "case %zu (reduced)", i);
  }
  /* thin but sound triangles pass */
  ck_assert_int_eq(frond_ct_element_setup(&e, shapes[4], f, g, NULL), FROND_OK);
  ck_assert_int_eq(frond_ct_element_setup(&e, shapes[5], f, g, NULL), FROND_OK);
}
END_TEST

START_TEST(bad_element_data_rejected)
{
  const double *p = shapes[0];
  frond_ct_element e;
  double f[3] = {1, 2, 3}, g[6] = {0}, mid[6] = {0};
  ck_assert_int_eq(frond_ct_element_setup(NULL, p, f, g, mid), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_ct_element_setup(&e, NULL, f, g, mid), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_ct_element_setup(&e, p, NULL, g, mid), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_ct_element_setup(&e, p, f, NULL, mid), FROND_ERR_INVALID);
  f[1] = NAN;
  ck_assert_int_eq(frond_ct_element_setup(&e, p, f, g, mid), FROND_ERR_INVALID);
  f[1] = 2;
  g[3] = INFINITY;
  ck_assert_int_eq(frond_ct_element_setup(&e, p, f, g, NULL), FROND_ERR_INVALID);
  g[3] = 0;
  mid[5] = NAN;
  ck_assert_int_eq(frond_ct_element_setup(&e, p, f, g, mid), FROND_ERR_INVALID);
  /* NaN midpoint data do not matter to the reduced element, which ignores mid */
  ck_assert_int_eq(frond_ct_element_setup(&e, p, f, g, NULL), FROND_OK);
}
END_TEST

/* ---- surfaces ------------------------------------------------------------ */

/* f, grad and per-triangle midpoint gradients of poly(d) on mesh m */
static void mesh_poly_data(const frond_mesh *m, int d, double **f, double **g, double **mid)
{
  frond_index n = frond_mesh_npoints(m), nt = frond_mesh_ntriangles(m);
  const double *xy = frond_mesh_xy(m);
  const frond_index *tri = frond_mesh_triangles(m);
  double o[6];
  *f = malloc(sizeof(double) * (size_t)n);
  *g = malloc(sizeof(double) * 2 * (size_t)n);
  *mid = malloc(sizeof(double) * 6 * (size_t)nt);
  for (frond_index i = 0; i < n; i++) {
    poly(d, xy[2 * i], xy[2 * i + 1], o);
    (*f)[i] = o[0];
    (*g)[2 * i] = o[1];
    (*g)[2 * i + 1] = o[2];
  }
  for (frond_index t = 0; t < nt; t++)
    for (int k = 0; k < 3; k++) {
      frond_index a = tri[3 * t + (k + 1) % 3], b = tri[3 * t + (k + 2) % 3];
      poly(d, 0.5 * (xy[2 * a] + xy[2 * b]), 0.5 * (xy[2 * a + 1] + xy[2 * b + 1]), o);
      (*mid)[6 * t + 2 * k] = o[1];
      (*mid)[6 * t + 2 * k + 1] = o[2];
    }
}

/* Query points over [-0.25, 1.25]^2: inside and outside the mesh of the unit square. */
static double *query_points(frond_index nq, unsigned long long seed)
{
  double *q = test_random_sites(nq, seed);
  for (frond_index i = 0; i < 2 * nq; i++) q[i] = 1.5 * q[i] - 0.25;
  return q;
}

/* The surface of poly(d) data on m (full when full) against poly(d), and NaN
 * exactly where the locator says outside. */
static void check_surface_poly(const frond_mesh *m, int d, int full)
{
  double *f, *g, *mid;
  mesh_poly_data(m, d, &f, &g, &mid);
  frond_ct *ct = NULL;
  frond_locator *L = NULL;
  frond_error err;
  ck_assert_int_eq(frond_ct_create(&ct, m, f, g, full ? mid : NULL, &err), FROND_OK);
  ck_assert_int_eq(frond_locator_create(&L, m, &err), FROND_OK);
  frond_index nq = 3000;
  double *q = query_points(nq, 17 + d), *val = malloc(sizeof(double) * nq);
  double *grad = malloc(sizeof(double) * 2 * nq);
  frond_index *tri = malloc(sizeof(frond_index) * nq);
  ck_assert_int_eq(frond_ct_eval(ct, L, nq, q, val, grad, tri), FROND_OK);
  frond_index inside = 0, outside = 0;
  for (frond_index i = 0; i < nq; i++) {
    double o[6];
    ck_assert_int_eq(tri[i], frond_locate(L, q[2 * i], q[2 * i + 1], NULL));
    if (tri[i] < 0) {
      outside++;
      ck_assert(isnan(val[i]) && isnan(grad[2 * i]) && isnan(grad[2 * i + 1]));
      continue;
    }
    inside++;
    poly(d, q[2 * i], q[2 * i + 1], o);
    /* Delaunay meshes of random sites hold slivers: a looser gradient bound */
    ck_assert_msg(fabs(val[i] - o[0]) < 1e-11, "point %lld: %.17g vs %.17g", (long long)i,
                  val[i], o[0]);
    ck_assert_msg(fabs(grad[2 * i] - o[1]) < 1e-9 && fabs(grad[2 * i + 1] - o[2]) < 1e-9,
                  "point %lld: gradient (%g %g) vs (%g %g)", (long long)i, grad[2 * i],
                  grad[2 * i + 1], o[1], o[2]);
  }
  ck_assert(inside > nq / 4 && outside > nq / 10);
  /* values only, no triangle indices */
  ck_assert_int_eq(frond_ct_eval(ct, L, nq, q, val, NULL, NULL), FROND_OK);
  frond_ct_destroy(&ct);
  ck_assert_ptr_null(ct);
  frond_locator_destroy(&L);
  free(q); free(val); free(grad); free(tri); free(f); free(g); free(mid);
}

static frond_mesh *random_delaunay(frond_index n, unsigned long long seed)
{
  double *xy = test_random_sites(n, seed);
  frond_mesh *m = NULL;
  frond_error err;
  ck_assert_int_eq(frond_mesh_delaunay(&m, n, xy, FROND_DELAUNAY_INCREMENTAL, &err), FROND_OK);
  free(xy);
  return m;
}

/* A jittered lattice of (k+1)^2 sites on the unit square, two triangles per cell. */
static frond_mesh *lattice_mesh(int k)
{
  frond_index n = (frond_index)(k + 1) * (k + 1), nt = 2 * (frond_index)k * k;
  double *xy = malloc(sizeof(double) * 2 * n);
  frond_index *tri = malloc(sizeof(frond_index) * 3 * nt);
  unsigned long long s = 77;
  for (int j = 0; j <= k; j++)
    for (int i = 0; i <= k; i++) {
      frond_index v = (frond_index)j * (k + 1) + i;
      double jx = (i > 0 && i < k) ? 0.3 * (test_uniform(&s) - 0.5) : 0;
      double jy = (j > 0 && j < k) ? 0.3 * (test_uniform(&s) - 0.5) : 0;
      xy[2 * v] = (i + jx) / k;
      xy[2 * v + 1] = (j + jy) / k;
    }
  frond_index t = 0;
  for (int j = 0; j < k; j++)
    for (int i = 0; i < k; i++) {
      frond_index a = (frond_index)j * (k + 1) + i, b = a + 1, c = a + k + 1, d = c + 1;
      frond_index tt[6] = {a, b, d, a, d, c};
      memcpy(tri + 3 * t, tt, sizeof tt);
      t += 2;
    }
  frond_mesh *m = NULL;
  frond_error err;
  ck_assert_int_eq(frond_mesh_from_triangles(&m, n, xy, nt, tri, &err), FROND_OK);
  free(xy);
  free(tri);
  return m;
}

START_TEST(surface_reproduces_cubics)
{
  frond_mesh *m = random_delaunay(300, 5);
  check_surface_poly(m, 3, 1);
  frond_mesh_destroy(&m);
  m = lattice_mesh(9);
  check_surface_poly(m, 3, 1);
  frond_mesh_destroy(&m);
}
END_TEST

START_TEST(reduced_surface_reproduces_quadratics)
{
  frond_mesh *m = random_delaunay(300, 6);
  check_surface_poly(m, 2, 0);
  frond_mesh_destroy(&m);
  m = lattice_mesh(7);
  check_surface_poly(m, 2, 0);
  frond_mesh_destroy(&m);
}
END_TEST

START_TEST(surface_c1_across_mesh_edges)
{
  /* data of a smooth non-polynomial function: each interior edge gets the
   * same midpoint gradient from both of its triangles */
  frond_mesh *m = random_delaunay(120, 8);
  frond_index n = frond_mesh_npoints(m), nt = frond_mesh_ntriangles(m);
  const double *xy = frond_mesh_xy(m);
  const frond_index *tri = frond_mesh_triangles(m), *nb = frond_mesh_neighbors(m);
  double *f = malloc(sizeof(double) * n), *g = malloc(sizeof(double) * 2 * n);
  double *mid = malloc(sizeof(double) * 6 * nt), o[3];
  for (frond_index i = 0; i < n; i++) {
    smooth(xy[2 * i], xy[2 * i + 1], o);
    f[i] = o[0], g[2 * i] = o[1], g[2 * i + 1] = o[2];
  }
  for (frond_index t = 0; t < nt; t++)
    for (int k = 0; k < 3; k++) {
      frond_index a = tri[3 * t + (k + 1) % 3], b = tri[3 * t + (k + 2) % 3];
      smooth(0.5 * (xy[2 * a] + xy[2 * b]), 0.5 * (xy[2 * a + 1] + xy[2 * b + 1]), o);
      mid[6 * t + 2 * k] = o[1], mid[6 * t + 2 * k + 1] = o[2];
    }
  for (int full = 0; full <= 1; full++) {
    frond_ct *ct = NULL;
    ck_assert_int_eq(frond_ct_create(&ct, m, f, g, full ? mid : NULL, NULL), FROND_OK);
    int edges = 0;
    for (frond_index t = 0; t < nt; t++)
      for (int k = 0; k < 3; k++) {
        frond_index u = nb[3 * t + k];
        if (u <= t) continue; /* hull edges, and each interior edge once */
        edges++;
        frond_index a = tri[3 * t + (k + 1) % 3], b = tri[3 * t + (k + 2) % 3];
        const frond_ct_element *A = frond_ct_element_of(ct, t), *B = frond_ct_element_of(ct, u);
        for (int j = 0; j < 20; j++) {
          double s = (j + 0.5) / 20;
          double x = xy[2 * a] + s * (xy[2 * b] - xy[2 * a]);
          double y = xy[2 * a + 1] + s * (xy[2 * b + 1] - xy[2 * a + 1]);
          double va, vb, ga[2], gb[2];
          frond_ct_element_eval(A, x, y, &va, ga, NULL);
          frond_ct_element_eval(B, x, y, &vb, gb, NULL);
          ck_assert_msg(fabs(va - vb) < 1e-13, "edge %lld-%lld: value jump %g", (long long)a,
                        (long long)b, va - vb);
          /* slivers of random sites amplify rounding in gradients */
          ck_assert_msg(fabs(ga[0] - gb[0]) < 1e-10 && fabs(ga[1] - gb[1]) < 1e-10,
                        "edge %lld-%lld: gradient jump %g %g", (long long)a, (long long)b,
                        ga[0] - gb[0], ga[1] - gb[1]);
        }
      }
    ck_assert(edges > 100);
    frond_ct_destroy(&ct);
  }
  frond_mesh_destroy(&m);
  free(f); free(g); free(mid);
}
END_TEST

START_TEST(surface_matches_elements)
{
  /* many queries (the threaded path) give exactly the elements' values */
  frond_mesh *m = random_delaunay(500, 9);
  frond_index n = frond_mesh_npoints(m);
  const double *xy = frond_mesh_xy(m);
  double *f = malloc(sizeof(double) * n), *g = malloc(sizeof(double) * 2 * n), o[3];
  for (frond_index i = 0; i < n; i++) {
    smooth(xy[2 * i], xy[2 * i + 1], o);
    f[i] = o[0], g[2 * i] = o[1], g[2 * i + 1] = o[2];
  }
  frond_ct *ct = NULL;
  frond_locator *L = NULL;
  ck_assert_int_eq(frond_ct_create(&ct, m, f, g, NULL, NULL), FROND_OK);
  ck_assert_int_eq(frond_locator_create(&L, m, NULL), FROND_OK);
  frond_index nq = 20000;
  double *q = query_points(nq, 23), *val = malloc(sizeof(double) * nq);
  double *grad = malloc(sizeof(double) * 2 * nq);
  frond_index *tri = malloc(sizeof(frond_index) * nq);
  ck_assert_int_eq(frond_ct_eval(ct, L, nq, q, val, grad, tri), FROND_OK);
  for (frond_index i = 0; i < nq; i++) {
    if (tri[i] < 0) {
      ck_assert(isnan(val[i]));
      continue;
    }
    double v, gr[2];
    frond_ct_element_eval(frond_ct_element_of(ct, tri[i]), q[2 * i], q[2 * i + 1], &v, gr, NULL);
    ck_assert(v == val[i] && gr[0] == grad[2 * i] && gr[1] == grad[2 * i + 1]);
    smooth(q[2 * i], q[2 * i + 1], o);
    ck_assert_msg(fabs(v - o[0]) < 0.05, "point %lld: %g vs %g", (long long)i, v, o[0]);
  }
  frond_ct_destroy(&ct);
  frond_locator_destroy(&L);
  frond_mesh_destroy(&m);
  free(f); free(g); free(q); free(val); free(grad); free(tri);
}
END_TEST

START_TEST(surface_over_slivers)
{
  /* a rotated lattice: its hull sites are collinear up to rounding, so the
   * Delaunay mesh holds triangles that are valid to exact predicates but flat
   * to working precision, which no element accepts; the surface evaluates
   * them along their short edges instead of failing */
  int k = 30;
  frond_index n = (frond_index)(k + 1) * (k + 1);
  double *xy = malloc(sizeof(double) * 2 * n), c = cos(0.3), sn = sin(0.3);
  for (int j = 0; j <= k; j++)
    for (int i = 0; i <= k; i++) {
      frond_index v = (frond_index)j * (k + 1) + i;
      xy[2 * v] = c * (0.1 * i) - sn * (0.1 * j);
      xy[2 * v + 1] = sn * (0.1 * i) + c * (0.1 * j);
    }
  frond_mesh *m = NULL;
  ck_assert_int_eq(frond_mesh_delaunay(&m, n, xy, FROND_DELAUNAY_INCREMENTAL, NULL), FROND_OK);
  double *f, *g, *mid;
  mesh_poly_data(m, 2, &f, &g, &mid);
  frond_ct *ct = NULL;
  frond_locator *L = NULL;
  frond_error err;
  ck_assert_int_eq(frond_ct_create(&ct, m, f, g, NULL, &err), FROND_OK);
  ck_assert_int_eq(frond_locator_create(&L, m, NULL), FROND_OK);
  const double *mxy = frond_mesh_xy(m);
  const frond_index *tri = frond_mesh_triangles(m);
  frond_index nt = frond_mesh_ntriangles(m);
  unsigned char *sliver = calloc((size_t)nt, 1);
  int slivers = 0;
  for (frond_index t = 0; t < nt; t++) {
    double p[6], fv[3] = {0}, gv[6] = {0};
    for (int j = 0; j < 3; j++)
      p[2 * j] = mxy[2 * tri[3 * t + j]], p[2 * j + 1] = mxy[2 * tri[3 * t + j] + 1];
    frond_ct_element e;
    sliver[t] = frond_ct_element_setup(&e, p, fv, gv, NULL) != FROND_OK;
    /* a sliver has no element of its own */
    ck_assert((frond_ct_element_of(ct, t) == NULL) == sliver[t]);
    slivers += sliver[t];
  }
  ck_assert_msg(slivers > 0, "the lattice gave no slivers: the test tests nothing");
  /* at the vertices, edge midpoints and centroid of each sliver: those the
   * locator puts inside (some fall outside the hull by rounding) get the
   * values of the quadratic */
  int hits = 0;
  for (frond_index t = 0; t < nt; t++) {
    if (!sliver[t]) continue;
    const double *a = mxy + 2 * tri[3 * t], *b = mxy + 2 * tri[3 * t + 1];
    const double *d = mxy + 2 * tri[3 * t + 2];
    double q[14] = {a[0], a[1], b[0], b[1], d[0], d[1],
                    (a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (b[0] + d[0]) / 2, (b[1] + d[1]) / 2,
                    (d[0] + a[0]) / 2, (d[1] + a[1]) / 2,
                    (a[0] + b[0] + d[0]) / 3, (a[1] + b[1] + d[1]) / 3};
    double v[7], gr[14];
    frond_index tl[7];
    ck_assert_int_eq(frond_ct_eval(ct, L, 7, q, v, gr, tl), FROND_OK);
    for (int j = 0; j < 7; j++) {
      double o[6];
      if (tl[j] < 0) {
        ck_assert(isnan(v[j]));
        continue;
      }
      hits += sliver[tl[j]];
      poly(2, q[2 * j], q[2 * j + 1], o);
      ck_assert_msg(fabs(v[j] - o[0]) < 1e-12, "sliver %lld: %.17g vs %.17g", (long long)t, v[j],
                    o[0]);
      ck_assert_msg(fabs(gr[2 * j] - o[1]) < 1e-10 && fabs(gr[2 * j + 1] - o[2]) < 1e-10,
                    "sliver %lld: gradient (%g %g) vs (%g %g)", (long long)t, gr[2 * j],
                    gr[2 * j + 1], o[1], o[2]);
    }
  }
  ck_assert_msg(hits > 0, "no query fell in a sliver: the test tests nothing");
  free(sliver);
  frond_ct_destroy(&ct);
  frond_locator_destroy(&L);
  frond_mesh_destroy(&m);
  free(xy); free(f); free(g); free(mid);
}
END_TEST

START_TEST(surface_takes_data_on_sliver_fans)
{
  /* Sites on a line and one just off it (the fuzzer's find, fuzz_interp):
   * the fan's far triangles are slivers, and the far sites are vertices of
   * slivers only.  The surface must still take the data there, whatever the
   * data (it once extended the cubic of the sound triangles near the apex,
   * which missed them by a hundred times the data). */
  enum { K = 17 };
  double xy[2 * (K + 1)], f[K + 1], g[2 * (K + 1)];
  for (int i = 0; i < K; i++) xy[2 * i] = i / 16.0, xy[2 * i + 1] = 0;
  xy[2 * K] = 1.0 / 32, xy[2 * K + 1] = ldexp(1, -46);
  for (int i = 0; i <= K; i++) {
    f[i] = sin(3.0 * i);
    g[2 * i] = cos(5.0 * i);
    g[2 * i + 1] = 1e13 * sin(7.0 * i); /* the size a gradient estimate takes across the fan */
  }
  frond_mesh *m = NULL;
  frond_error err;
  ck_assert_int_eq(frond_mesh_delaunay(&m, K + 1, xy, FROND_DELAUNAY_INCREMENTAL, &err), FROND_OK);
  frond_ct *ct = NULL;
  frond_locator *L = NULL;
  ck_assert_int_eq(frond_ct_create(&ct, m, f, g, NULL, &err), FROND_OK);
  ck_assert_int_eq(frond_locator_create(&L, m, &err), FROND_OK);
  int slivers = 0;
  for (frond_index t = 0; t < frond_mesh_ntriangles(m); t++) slivers += frond_ct_element_of(ct, t) == NULL;
  ck_assert_msg(slivers > 0 && slivers < frond_mesh_ntriangles(m), "%d slivers of %lld triangles",
                slivers, (long long)frond_mesh_ntriangles(m));
  double v[K + 1], gr[2 * (K + 1)];
  ck_assert_int_eq(frond_ct_eval(ct, L, K + 1, xy, v, gr, NULL), FROND_OK);
  for (int i = 0; i <= K; i++) {
    ck_assert_msg(fabs(v[i] - f[i]) <= 1e-12, "site %d: %.17g, data %.17g", i, v[i], f[i]);
    ck_assert_msg(isfinite(gr[2 * i]) && isfinite(gr[2 * i + 1]), "site %d: gradient (%g %g)", i,
                  gr[2 * i], gr[2 * i + 1]);
  }
  /* between the sites along the line: the edge cubic of the nearer edge */
  for (int i = 0; i + 1 < K; i++) {
    double q[2] = {(i + 0.5) / 16.0, 0}, w;
    ck_assert_int_eq(frond_ct_eval(ct, L, 1, q, &w, NULL, NULL), FROND_OK);
    double d = 1.0 / 16, c0 = f[i], c1 = f[i] + g[2 * i] * d / 3, c2 = f[i + 1] - g[2 * i + 2] * d / 3;
    double want = (c0 + 3 * c1 + 3 * c2 + f[i + 1]) / 8;
    ck_assert_msg(fabs(w - want) <= 1e-12, "between sites %d and %d: %.17g, the edge cubic %.17g", i,
                  i + 1, w, want);
  }
  frond_locator_destroy(&L);
  frond_ct_destroy(&ct);
  frond_mesh_destroy(&m);
}
END_TEST

START_TEST(surface_errors)
{
  frond_mesh *m = lattice_mesh(3);
  frond_index n = frond_mesh_npoints(m), nt = frond_mesh_ntriangles(m);
  double *f, *g, *mid;
  mesh_poly_data(m, 2, &f, &g, &mid);
  frond_ct *ct = NULL;
  frond_error err;

  ck_assert_int_eq(frond_ct_create(NULL, m, f, g, mid, &err), FROND_ERR_INVALID);
  /* a failed create leaves NULL in the output, whatever it held */
  ck_assert_int_eq(frond_ct_create(&ct, m, f, g, NULL, &err), FROND_OK);
  frond_ct *keep = ct;
  ck_assert_int_eq(frond_ct_create(&ct, NULL, f, g, mid, &err), FROND_ERR_INVALID);
  ck_assert_ptr_null(ct);
  frond_ct_destroy(&keep);
  ck_assert_int_eq(frond_ct_create(&ct, m, NULL, g, mid, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_ct_create(&ct, m, f, NULL, mid, NULL), FROND_ERR_INVALID);

  f[n - 1] = NAN;
  ck_assert_int_eq(frond_ct_create(&ct, m, f, g, mid, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(err.code, FROND_ERR_INVALID);
  ck_assert_msg(strstr(err.message, "value") != NULL, "message: %s", err.message);
  ck_assert_ptr_null(ct);
  f[n - 1] = 1;
  g[3] = INFINITY;
  ck_assert_int_eq(frond_ct_create(&ct, m, f, g, mid, &err), FROND_ERR_INVALID);
  ck_assert_msg(strstr(err.message, "gradient 1") != NULL, "message: %s", err.message);
  g[3] = 0;
  mid[6 * (nt - 1) + 4] = NAN;
  ck_assert_int_eq(frond_ct_create(&ct, m, f, g, mid, &err), FROND_ERR_INVALID);
  ck_assert_msg(strstr(err.message, "midpoint") != NULL, "message: %s", err.message);
  ck_assert_ptr_null(ct);

  ck_assert_int_eq(frond_ct_create(&ct, m, f, g, NULL, &err), FROND_OK);
  ck_assert_ptr_nonnull(frond_ct_element_of(ct, 0));
  ck_assert_ptr_nonnull(frond_ct_element_of(ct, nt - 1));
  ck_assert_ptr_null(frond_ct_element_of(ct, nt));
  ck_assert_ptr_null(frond_ct_element_of(ct, -1));
  ck_assert_ptr_null(frond_ct_element_of(NULL, 0));

  frond_locator *L = NULL;
  ck_assert_int_eq(frond_locator_create(&L, m, &err), FROND_OK);
  double q[2] = {0.5, 0.5}, v;
  ck_assert_int_eq(frond_ct_eval(ct, L, 0, NULL, NULL, NULL, NULL), FROND_OK);
  ck_assert_int_eq(frond_ct_eval(NULL, L, 1, q, &v, NULL, NULL), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_ct_eval(ct, NULL, 1, q, &v, NULL, NULL), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_ct_eval(ct, L, -1, q, &v, NULL, NULL), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_ct_eval(ct, L, 1, NULL, &v, NULL, NULL), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_ct_eval(ct, L, 1, q, NULL, NULL, NULL), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_ct_eval(ct, L, 1, q, &v, NULL, NULL), FROND_OK);
  ck_assert(isfinite(v));

  frond_ct_destroy(&ct);
  ck_assert_ptr_null(ct);
  frond_ct_destroy(&ct);
  frond_ct_destroy(NULL);
  frond_locator_destroy(&L);
  frond_mesh_destroy(&m);
  free(f); free(g); free(mid);
}
END_TEST

static Suite *ct_suite(void)
{
  Suite *s = suite_create("ct");
  TCase *el = tcase_create("element");
  tcase_add_loop_test(el, full_reproduces_cubics, 0, NSHAPES);
  tcase_add_loop_test(el, full_reproduces_each_cubic_monomial, 0, NSHAPES);
  tcase_add_loop_test(el, reduced_reproduces_quadratics, 0, NSHAPES);
  tcase_add_loop_test(el, reduced_misses_cubics, 0, NSHAPES);
  tcase_add_loop_test(el, interpolates_vertex_data, 0, NSHAPES);
  tcase_add_test(el, vertex_values_exact_under_steep_gradients);
  tcase_add_loop_test(el, midpoint_normal_derivative, 0, NSHAPES);
  tcase_add_loop_test(el, c1_across_micro_edges, 0, NSHAPES);
  tcase_add_test(el, c1_across_macro_edges);
  tcase_add_loop_test(el, hessian_matches_differences, 0, NSHAPES);
  tcase_add_loop_test(el, vertex_order_is_immaterial, 0, NSHAPES);
  tcase_add_test(el, degenerate_triangles_rejected);
  tcase_add_test(el, bad_element_data_rejected);
  suite_add_tcase(s, el);

  TCase *sf = tcase_create("surface");
  tcase_set_timeout(sf, 60);
  tcase_add_test(sf, surface_reproduces_cubics);
  tcase_add_test(sf, reduced_surface_reproduces_quadratics);
  tcase_add_test(sf, surface_c1_across_mesh_edges);
  tcase_add_test(sf, surface_matches_elements);
  tcase_add_test(sf, surface_over_slivers);
  tcase_add_test(sf, surface_takes_data_on_sliver_fans);
  tcase_add_test(sf, surface_errors);
  suite_add_tcase(s, sf);
  return s;
}

int main(void) { return test_run_suite(ct_suite()); }
