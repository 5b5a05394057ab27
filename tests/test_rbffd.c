/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Check suite for the RBF-FD weights (frond/rbffd.h).
 *
 * The weights are tested through what they must do rather than against
 * stored numbers: reproduce every operator exactly on the polynomials of
 * the stencil's degree, converge at the order the degree promises on a
 * smooth function, equal the derivatives of the stencil's own cardinal
 * functions (finite differences of the interpolation weights in the
 * centre), transform correctly under motion and scaling, and refuse what
 * the header says they refuse. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#define NOPS 8
static const unsigned op_bits[NOPS] = {FROND_OP_VALUE, FROND_OP_DX,  FROND_OP_DY,
                                       FROND_OP_DXX,   FROND_OP_DXY, FROND_OP_DYY,
                                       FROND_OP_LAP,   FROND_OP_DN};
static const int op_order[NOPS] = {0, 1, 1, 2, 2, 2, 2, 1};
static const char *op_name[NOPS] = {"VALUE", "DX", "DY", "DXX", "DXY", "DYY", "LAP", "DN"};

/* The operators of order <= q. */
static unsigned ops_up_to(int q)
{
  unsigned ops = 0;
  for (int i = 0; i < NOPS; i++)
    if (op_order[i] <= q) ops |= op_bits[i];
  return ops;
}

/* The operators a kernel accepts at degree p: all of them with a shape
 * parameter, those of order <= p without. */
static unsigned ops_for(const frond_kernel *k, int p) { return k->uses_c ? FROND_OP_ALL : ops_up_to(p); }

/* A quasi-uniform random stencil: m nodes in the disc of radius h about
 * (cx, cy), no two closer than 0.5 h / sqrt(m) (dart throwing, as node
 * generators give), node 0 at the centre when with_centre. */
static void random_stencil(frond_index m, double cx, double cy, double h, int with_centre,
                           unsigned long long seed, double *xy)
{
  unsigned long long st = seed * 2654435761ull + 17;
  double dmin = 0.5 * h / sqrt((double)m);
  frond_index n = 0;
  if (with_centre) {
    xy[0] = cx;
    xy[1] = cy;
    n = 1;
  }
  int tries = 0;
  while (n < m) {
    double r = h * sqrt(test_uniform(&st)), t = 2 * M_PI * test_uniform(&st);
    double x = cx + r * cos(t), y = cy + r * sin(t);
    int ok = 1;
    for (frond_index j = 0; j < n && ok; j++)
      ok = hypot(x - xy[2 * j], y - xy[2 * j + 1]) >= dmin;
    if (!ok && ++tries < 100000) continue;
    xy[2 * n] = x;
    xy[2 * n + 1] = y;
    n++;
  }
}

/* x^a y^b and the eight operators applied to it at (x, y), n the normal. */
static double ipow(double x, int a) { return a < 0 ? 0.0 : pow(x, a); }
static void monomial_ops(int a, int b, double x, double y, const double n[2], double out[NOPS])
{
  double ux = a * ipow(x, a - 1) * ipow(y, b), uy = b * ipow(x, a) * ipow(y, b - 1);
  double uxx = a * (a - 1) * ipow(x, a - 2) * ipow(y, b);
  double uyy = b * (b - 1) * ipow(x, a) * ipow(y, b - 2);
  out[0] = ipow(x, a) * ipow(y, b);
  out[1] = ux;
  out[2] = uy;
  out[3] = uxx;
  out[4] = a * b * ipow(x, a - 1) * ipow(y, b - 1);
  out[5] = uyy;
  out[6] = uxx + uyy;
  out[7] = n[0] * ux + n[1] * uy;
}

/* Largest |w| of one operator's m weights. */
static double wmax(frond_index m, const double *w)
{
  double v = 0;
  for (frond_index j = 0; j < m; j++) v = fmax(v, fabs(w[j]));
  return v;
}

static const frond_kernel *exact_kernels[4];
static void init_kernels(void)
{
  exact_kernels[0] = frond_kernel_phs3;
  exact_kernels[1] = frond_kernel_phs5;
  exact_kernels[2] = frond_kernel_phs7;
  exact_kernels[3] = frond_kernel_mq;
}

/* Every operator is exact on every monomial x^a y^b, a + b <= p, for
 * p = 0..6 (from the kernel's minimum degree up), on random stencils of the
 * default size around a centre that is a node and one that is not (for PHS
 * the operators of order <= p, below the kernel's min_degree too).  The
 * residual is measured against the rounding scale of the sum,
 * sum_j |w_j u(x_j)| + |L u(x0)|; Bunch-Kaufman keeps it at a few eps
 * whatever rcond (measured: 5e-15 at worst, with rcond down to 1e-9), so
 * 1e-12 has a margin of 200 and still fails any wrong right-hand side. */
START_TEST(test_exact_on_polynomials)
{
  init_kernels();
  const frond_kernel *k = exact_kernels[_i];
  const double n[2] = {0.6, -0.8};
  frond_rbffd_work *work = NULL;
  ck_assert_int_eq(frond_rbffd_work_create(&work, frond_rbffd_default_stencil(6), 6, NULL), 0);
  double xy[2 * 56], w[NOPS * 56], want[NOPS];
  for (int p = 0; p <= 6; p++) {
    frond_index m = frond_rbffd_default_stencil(p);
    unsigned ops = ops_for(k, p);
    for (int centre = 0; centre < 2; centre++) {
      for (unsigned long long seed = 1; seed <= 3; seed++) {
        const double cx = 0.4, cy = -0.3, h = 0.25;
        random_stencil(m, cx, cy, h, centre, seed + 10 * p, xy);
        double rc = 0;
        frond_error err;
        frond_status st =
            frond_rbffd_weights(work, k, 0.5 * h, p, m, xy, cx, cy, n, ops, w, &rc, &err);
        ck_assert_msg(st == FROND_OK, "%s p=%d: %s", k->name, p, err.message);
        ck_assert_msg(rc > 1e-15 && rc <= 1.0, "%s p=%d rcond %g", k->name, p, rc);
        for (int d = 0; d <= p; d++) {
          for (int b = 0; b <= d; b++) {
            int a = d - b, io = 0;
            monomial_ops(a, b, cx, cy, n, want);
            for (int i = 0; i < NOPS; i++) {
              if (!(ops & op_bits[i])) continue;
              const double *wi = w + io++ * m;
              double sum = 0, scale = fabs(want[i]);
              for (frond_index j = 0; j < m; j++) {
                double u[NOPS];
                monomial_ops(a, b, xy[2 * j], xy[2 * j + 1], n, u);
                sum += wi[j] * u[0];
                scale += fabs(wi[j] * u[0]);
              }
              double res = fabs(sum - want[i]) / scale;
              if (!(res <= 1e-12))
                ck_abort_msg("%s p=%d %s on x^%d y^%d (centre %s a node): residual %.3g "
                             "(rcond %.3g)",
                             k->name, p, op_name[i], a, b, centre ? "is" : "is not", res, rc);
            }
          }
        }
      }
    }
  }
  frond_rbffd_work_destroy(&work);
  ck_assert_ptr_null(work);
}
END_TEST

/* u = exp(x) sin(2y), Lap u = -3 u: the LAP weights of PHS r^3 with
 * degree p converge like h^{p-1} (Flyer et al. 2016) as a stencil pattern
 * shrinks about a fixed centre.  The observed order is the least-squares
 * slope of log(RMS error over four patterns) against log h, for stencil
 * radii 0.05 .. 0.00625.  The error is C h^{p-1} (1 + O(h)), and on these
 * stencils the local orders approach p - 1 from below (1.95, 1.98, 1.99,
 * 2.00 for p = 3 from h = 0.4 down): the test allows 0.05 under p - 1,
 * which still fails an order short by one, the mark of a wrong weight. */
static double u_test(double x, double y) { return exp(x) * sin(2 * y); }

static double observed_order(const frond_kernel *k, int p, unsigned op, double *errs, int nh)
{
  const double cx = 0.3, cy = 0.2;
  frond_index m = frond_rbffd_default_stencil(p);
  frond_rbffd_work *work = NULL;
  ck_assert_int_eq(frond_rbffd_work_create(&work, m, p, NULL), 0);
  double *pat = malloc(2 * m * sizeof *pat), *xy = malloc(2 * m * sizeof *xy);
  double *w = malloc(m * sizeof *w);
  ck_assert(pat && xy && w);
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int ih = 0; ih < nh; ih++) {
    double h = 0.05 * pow(0.5, ih), e2 = 0;
    for (unsigned long long seed = 1; seed <= 4; seed++) {
      random_stencil(m, 0, 0, 1, 0, 100 + seed, pat);
      for (frond_index j = 0; j < 2 * m; j += 2) {
        xy[j] = cx + h * pat[j];
        xy[j + 1] = cy + h * pat[j + 1];
      }
      frond_error err;
      frond_status st = frond_rbffd_weights(work, k, 0, p, m, xy, cx, cy, NULL, op, w, NULL, &err);
      ck_assert_msg(st == FROND_OK, "%s p=%d h=%g: %s", k->name, p, h, err.message);
      double sum = 0;
      for (frond_index j = 0; j < m; j++) sum += w[j] * u_test(xy[2 * j], xy[2 * j + 1]);
      double e = sum - (-3.0 * u_test(cx, cy));
      e2 += e * e;
    }
    double e = sqrt(e2 / 4);
    if (errs) errs[ih] = e;
    double lx = log(h), ly = log(e);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  free(pat);
  free(xy);
  free(w);
  frond_rbffd_work_destroy(&work);
  return (nh * sxy - sx * sy) / (nh * sxx - sx * sx);
}

START_TEST(test_convergence_lap)
{
  int p = 2 + _i;
  double errs[4];
  double order = observed_order(frond_kernel_phs3, p, FROND_OP_LAP, errs, 4);
  ck_assert_msg(order >= p - 1 - 0.05,
                "phs3 p=%d: observed order %.3f < %d (errors %.3g %.3g %.3g %.3g)", p, order,
                p - 1, errs[0], errs[1], errs[2], errs[3]);
  /* and the errors are small, not just falling: |Lap u| is about 1.6 */
  ck_assert_msg(errs[3] < 2e-2 * pow(0.1, p - 2), "phs3 p=%d: error %.3g at the finest h", p,
                errs[3]);
}
END_TEST

/* The weights of a stencil are L applied to its cardinal functions at x0,
 * so they equal finite differences of the VALUE weights in the centre:
 * a check of the kernel side of every right-hand side (exactness on
 * polynomials only sees the polynomial side).  x0 is not a node, so the
 * cardinal functions are smooth about it. */
START_TEST(test_cardinal_derivatives)
{
  const frond_kernel *ks[3] = {frond_kernel_mq, frond_kernel_phs3, frond_kernel_gaussian};
  const frond_kernel *k = ks[_i];
  const int p = k == frond_kernel_gaussian ? -1 : 2;
  const frond_index m = 15;
  const double cx = -0.2, cy = 0.7, rad = 0.3, c = 0.2, n[2] = {0.28, 0.96};
  double xy[30], w[NOPS * 15], wv[9][15];
  random_stencil(m, cx, cy, rad, 0, 7, xy);
  frond_rbffd_work *work = NULL;
  ck_assert_int_eq(frond_rbffd_work_create(&work, m, 2, NULL), 0);
  ck_assert_int_eq(frond_rbffd_weights(work, k, c, p, m, xy, cx, cy, n, FROND_OP_ALL, w, NULL, NULL),
                   0);
  /* VALUE weights on the 3x3 grid x0 + h (i, j), i, j in -1..1 */
  const double h = 1e-3 * rad;
  for (int a = -1; a <= 1; a++)
    for (int b = -1; b <= 1; b++)
      ck_assert_int_eq(frond_rbffd_weights(work, k, c, p, m, xy, cx + a * h, cy + b * h, NULL,
                                           FROND_OP_VALUE, wv[(a + 1) * 3 + (b + 1)], NULL, NULL),
                       0);
#define WV(a, b, j) wv[((a) + 1) * 3 + ((b) + 1)][j]
  for (int i = 0; i < NOPS; i++) {
    double fd[15];
    for (frond_index j = 0; j < m; j++) {
      double dx = (WV(1, 0, j) - WV(-1, 0, j)) / (2 * h);
      double dy = (WV(0, 1, j) - WV(0, -1, j)) / (2 * h);
      double dxx = (WV(1, 0, j) - 2 * WV(0, 0, j) + WV(-1, 0, j)) / (h * h);
      double dyy = (WV(0, 1, j) - 2 * WV(0, 0, j) + WV(0, -1, j)) / (h * h);
      double dxy = (WV(1, 1, j) - WV(1, -1, j) - WV(-1, 1, j) + WV(-1, -1, j)) / (4 * h * h);
      double v[NOPS] = {WV(0, 0, j), dx, dy, dxx, dxy, dyy, dxx + dyy, n[0] * dx + n[1] * dy};
      fd[j] = v[i];
    }
    double scale = wmax(m, w + i * m);
    for (frond_index j = 0; j < m; j++)
      ck_assert_msg(fabs(w[i * m + j] - fd[j]) <= 1e-4 * scale,
                    "%s %s weight %lld: %.10g, finite difference of VALUE weights %.10g",
                    k->name, op_name[i], (long long)j, w[i * m + j], fd[j]);
  }
#undef WV
  frond_rbffd_work_destroy(&work);
}
END_TEST

/* The VALUE weights at a node are the unit vector of that node (the
 * interpolant takes the data there), for every kernel. */
START_TEST(test_value_at_node)
{
  const frond_kernel *k = frond_kernel_at(_i);
  ck_assert_ptr_nonnull(k);
  int p = k->min_degree < 0 ? -1 : k->min_degree;
  if (!k->uses_c && p < 0) p = 0;
  const frond_index m = 12;
  double xy[24], w[12];
  random_stencil(m, 1.0, 2.0, 0.1, 1, 3, xy);
  frond_rbffd_work *work = NULL;
  ck_assert_int_eq(frond_rbffd_work_create(&work, m, 3, NULL), 0);
  for (frond_index node = 0; node < m; node += 5) {
    frond_error err;
    frond_status st = frond_rbffd_weights(work, k, 0.15, p, m, xy, xy[2 * node], xy[2 * node + 1],
                                          NULL, FROND_OP_VALUE, w, NULL, &err);
    ck_assert_msg(st == FROND_OK, "%s: %s", k->name, err.message);
    for (frond_index j = 0; j < m; j++)
      ck_assert_msg(fabs(w[j] - (j == node)) <= 1e-10, "%s: VALUE at node %lld: w[%lld] = %g",
                    k->name, (long long)node, (long long)j, w[j]);
  }
  frond_rbffd_work_destroy(&work);
}
END_TEST

/* Several operators in one call come out operator-major and equal the
 * calls one operator at a time; DN = nx DX + ny DY. */
START_TEST(test_layout_and_dn)
{
  const frond_index m = frond_rbffd_default_stencil(3);
  double xy[40], all[NOPS * 20], one[20];
  const double n[2] = {-0.6, 0.8};
  random_stencil(m, 0.5, 0.5, 0.05, 1, 11, xy);
  frond_rbffd_work *work = NULL;
  ck_assert_int_eq(frond_rbffd_work_create(&work, m, 3, NULL), 0);
  ck_assert_int_eq(frond_rbffd_op_count(FROND_OP_ALL), 8);
  ck_assert_int_eq(frond_rbffd_op_count(FROND_OP_DX | FROND_OP_LAP | 0x100u), 2);
  ck_assert_int_eq(frond_rbffd_op_count(0), 0);
  ck_assert_int_eq(
      frond_rbffd_weights(work, frond_kernel_phs5, 0, 3, m, xy, 0.5, 0.5, n, FROND_OP_ALL, all, NULL, NULL),
      0);
  for (int i = 0; i < NOPS; i++) {
    ck_assert_int_eq(frond_rbffd_weights(work, frond_kernel_phs5, 0, 3, m, xy, 0.5, 0.5, n,
                                         op_bits[i], one, NULL, NULL),
                     0);
    double s = wmax(m, one);
    for (frond_index j = 0; j < m; j++)
      ck_assert_msg(fabs(all[i * m + j] - one[j]) <= 1e-12 * s, "%s alone differs", op_name[i]);
  }
  double s = wmax(m, all + 7 * m);
  for (frond_index j = 0; j < m; j++) {
    double want = n[0] * all[1 * m + j] + n[1] * all[2 * m + j];
    ck_assert_msg(fabs(all[7 * m + j] - want) <= 1e-12 * s, "DN weight %lld: %g vs %g",
                  (long long)j, all[7 * m + j], want);
  }
  frond_rbffd_work_destroy(&work);
}
END_TEST

/* Largest |a - b| over one operator's weights, relative to max |a|. */
static double rel_diff(frond_index m, const double *a, const double *b)
{
  double d = 0;
  for (frond_index j = 0; j < m; j++) d = fmax(d, fabs(a[j] - b[j]));
  return d / wmax(m, a);
}

/* w(x + t) = w(x), w(R x) = w(x) for the rotation-invariant VALUE and LAP
 * (and DN with the normal rotated too), w(s x) = w(x) / s^order for s in
 * 1e-100..1e50, with c scaled alongside for MQ. */
START_TEST(test_invariance)
{
  init_kernels();
  const frond_kernel *k = exact_kernels[_i];
  const int p = k->min_degree < 2 ? 2 : k->min_degree;
  const frond_index m = frond_rbffd_default_stencil(p);
  const double cx = 0.25, cy = -0.5, h = 0.1, c = 0.07, n[2] = {0.8, 0.6};
  double xy[2 * 20], xy2[2 * 20], w0[NOPS * 20], w1[NOPS * 20];
  frond_rbffd_work *work = NULL;
  ck_assert_int_eq(frond_rbffd_work_create(&work, m, p, NULL), 0);
  for (int centre = 0; centre < 2; centre++) {
    random_stencil(m, cx, cy, h, centre, 21 + centre, xy);
    ck_assert_int_eq(frond_rbffd_weights(work, k, c, p, m, xy, cx, cy, n, FROND_OP_ALL, w0, NULL, NULL), 0);

    /* shift by t: the coordinates round, by eps |t| / h relative */
    const double t[2] = {3.25, -1.5};
    for (frond_index j = 0; j < m; j++) {
      xy2[2 * j] = xy[2 * j] + t[0];
      xy2[2 * j + 1] = xy[2 * j + 1] + t[1];
    }
    ck_assert_int_eq(frond_rbffd_weights(work, k, c, p, m, xy2, cx + t[0], cy + t[1], n,
                                         FROND_OP_ALL, w1, NULL, NULL),
                     0);
    for (int i = 0; i < NOPS; i++) {
      double d = rel_diff(m, w0 + i * m, w1 + i * m);
      ck_assert_msg(d <= 1e-9, "%s shift: %s weights change by %.3g", k->name, op_name[i], d);
    }

    /* rotation about the centre */
    const double th = 0.7, co = cos(th), si = sin(th);
    for (frond_index j = 0; j < m; j++) {
      double dx = xy[2 * j] - cx, dy = xy[2 * j + 1] - cy;
      xy2[2 * j] = cx + co * dx - si * dy;
      xy2[2 * j + 1] = cy + si * dx + co * dy;
    }
    const double nr[2] = {co * n[0] - si * n[1], si * n[0] + co * n[1]};
    const unsigned rot = FROND_OP_VALUE | FROND_OP_LAP | FROND_OP_DN;
    ck_assert_int_eq(frond_rbffd_weights(work, k, c, p, m, xy2, cx, cy, nr, rot, w1, NULL, NULL), 0);
    const int idx[3] = {0, 6, 7};
    for (int q = 0; q < 3; q++) {
      double d = rel_diff(m, w0 + idx[q] * m, w1 + q * m);
      ck_assert_msg(d <= 1e-9, "%s rotation: %s weights change by %.3g", k->name,
                    op_name[idx[q]], d);
    }
    /* and the gradient turns with the nodes: DX' = cos DX - sin DY */
    ck_assert_int_eq(frond_rbffd_weights(work, k, c, p, m, xy2, cx, cy, NULL, FROND_OP_DX, w1, NULL, NULL), 0);
    double gx[20];
    for (frond_index j = 0; j < m; j++) gx[j] = co * w0[1 * m + j] - si * w0[2 * m + j];
    double d = rel_diff(m, gx, w1);
    ck_assert_msg(d <= 1e-9, "%s rotation: DX weights do not turn (%.3g)", k->name, d);

    /* scale */
    static const double f[] = {1e-100, 1e-20, 1e-3, 7.3, 1e10, 1e50};
    for (int is = 0; is < 6; is++) {
      for (frond_index j = 0; j < 2 * m; j++) xy2[j] = f[is] * xy[j];
      ck_assert_int_eq(frond_rbffd_weights(work, k, f[is] * c, p, m, xy2, f[is] * cx, f[is] * cy,
                                           n, FROND_OP_ALL, w1, NULL, NULL),
                       0);
      for (int i = 0; i < NOPS; i++) {
        double back[20];
        for (frond_index j = 0; j < m; j++) {
          back[j] = w1[i * m + j];
          for (int o = 0; o < op_order[i]; o++) back[j] *= f[is];
        }
        double dd = rel_diff(m, w0 + i * m, back);
        ck_assert_msg(dd <= 1e-9, "%s scale %g: %s weights * s^%d change by %.3g", k->name,
                      f[is], op_name[i], op_order[i], dd);
      }
    }
  }
  frond_rbffd_work_destroy(&work);
}
END_TEST

/* One work serves stencils of every size and degree up to its limits, in
 * any order, with the answers of a fresh work. */
START_TEST(test_work_reuse)
{
  frond_rbffd_work *big = NULL, *fresh = NULL;
  ck_assert_int_eq(frond_rbffd_work_create(&big, 60, 6, NULL), 0);
  double xy[2 * 56], a[NOPS * 56], b[NOPS * 56];
  const int ps[5] = {6, 2, 4, 3, 5};
  for (int q = 0; q < 5; q++) {
    int p = ps[q];
    frond_index m = frond_rbffd_default_stencil(p);
    random_stencil(m, 0, 0, 1, q & 1, 40 + q, xy);
    ck_assert_int_eq(frond_rbffd_work_create(&fresh, m, p, NULL), 0);
    ck_assert_int_eq(frond_rbffd_weights(big, frond_kernel_phs3, 0, p, m, xy, 0, 0, NULL,
                                         FROND_OP_ALL & ~FROND_OP_DN, a, NULL, NULL),
                     0);
    ck_assert_int_eq(frond_rbffd_weights(fresh, frond_kernel_phs3, 0, p, m, xy, 0, 0, NULL,
                                         FROND_OP_ALL & ~FROND_OP_DN, b, NULL, NULL),
                     0);
    for (frond_index j = 0; j < 7 * m; j++) ck_assert_double_eq(a[j], b[j]);
    frond_rbffd_work_destroy(&fresh);
  }
  frond_rbffd_work_destroy(&big);
  frond_rbffd_work_destroy(&big); /* NULL-safe */
  frond_rbffd_work_destroy(NULL);
}
END_TEST

START_TEST(test_default_stencil)
{
  static const frond_index want[8] = {7, 7, 7, 12, 20, 30, 42, 56};
  for (int p = -1; p <= 6; p++) ck_assert_int_eq(frond_rbffd_default_stencil(p), want[p + 1]);
  ck_assert_int_eq(frond_rbffd_default_stencil(7), 0);
  ck_assert_int_eq(frond_rbffd_default_stencil(-2), 0);
}
END_TEST

/* A refusal: the status, and a message that says something.  The call is
 * expanded inside the block, so it names the record e_ declared here. */
#define REFUSED(call, want_)                                                                       \
  do {                                                                                            \
    frond_error e_;                                                                               \
    memset(&e_, 0, sizeof e_);                                                                    \
    frond_status s_ = (call);                                                                     \
    ck_assert_msg(s_ == (want_), "line %d: status %d, want %d (%s)", __LINE__, (int)s_, (int)(want_), \
                  e_.message);                                                                    \
    ck_assert_int_eq(e_.code, (want_));                                                            \
    ck_assert_msg(strlen(e_.message) > 10, "line %d: message '%s'", __LINE__, e_.message);        \
  } while (0)

START_TEST(test_refusals)
{
  const frond_index m = 12;
  double xy[2 * 13], w[NOPS * 13], rc = -1;
  const double n[2] = {1, 0};
  random_stencil(m, 0, 0, 1, 1, 5, xy);
  frond_rbffd_work *work = NULL;
  frond_error e;
  ck_assert_int_eq(frond_rbffd_work_create(&work, m, 2, &e), 0);

  /* the degree must carry the operator for PHS/TPS, not for MQ */
  REFUSED(frond_rbffd_weights(work, frond_kernel_phs3, 0, 1, m, xy, 0.1, 0, NULL, FROND_OP_LAP, w, &rc, &e_),
          FROND_ERR_INVALID);
  REFUSED(frond_rbffd_weights(work, frond_kernel_tps, 0, 1, m, xy, 0.1, 0, NULL, FROND_OP_DXY, w, NULL, &e_),
          FROND_ERR_INVALID);
  REFUSED(frond_rbffd_weights(work, frond_kernel_phs3, 0, 0, m, xy, 0.1, 0, NULL, FROND_OP_DX, w, NULL, &e_),
          FROND_ERR_INVALID);
  /* below phs5's min_degree 2 but carrying DX: allowed */
  ck_assert_int_eq(frond_rbffd_weights(work, frond_kernel_phs5, 0, 1, m, xy, 0.1, 0, NULL, FROND_OP_DX,
                                       w, NULL, &e),
                   0);
  ck_assert_int_eq(frond_rbffd_weights(work, frond_kernel_phs3, 0, 1, m, xy, 0.1, 0, NULL, FROND_OP_DX,
                                       w, &rc, &e),
                   0);
  ck_assert(rc > 0 && rc <= 1);
  ck_assert_int_eq(frond_rbffd_weights(work, frond_kernel_mq, 0.5, 0, m, xy, 0.1, 0, NULL, FROND_OP_LAP,
                                       w, NULL, &e),
                   0);
  ck_assert_int_eq(frond_rbffd_weights(work, frond_kernel_mq, 0.5, -1, m, xy, 0.1, 0, NULL,
                                       FROND_OP_ALL & ~FROND_OP_DN, w, NULL, &e),
                   0);
  {
    frond_error e_;
    frond_status st = frond_rbffd_weights(work, frond_kernel_phs3, 0, 1, m, xy, 0.1, 0, NULL,
                                          FROND_OP_VALUE | FROND_OP_LAP, w, NULL, &e_);
    ck_assert_int_eq(st, FROND_ERR_INVALID);
    ck_assert_msg(strstr(e_.message, "LAP") && strstr(e_.message, "phs3"), "%s", e_.message);
  }

  /* collinear nodes cannot carry degree 1; fewer nodes than monomials */
  double line[2 * 12];
  for (int j = 0; j < 12; j++) {
    line[2 * j] = 0.1 * j;
    line[2 * j + 1] = 0.05 * j - 0.2;
  }
  REFUSED(frond_rbffd_weights(work, frond_kernel_phs3, 0, 1, m, line, 0.3, -0.05, NULL, FROND_OP_DX, w, NULL, &e_),
          FROND_ERR_NOT_UNISOLVENT);
  REFUSED(frond_rbffd_weights(work, frond_kernel_phs3, 0, 2, 5, xy, 0, 0, NULL, FROND_OP_LAP, w, NULL, &e_),
          FROND_ERR_NOT_UNISOLVENT);

  /* duplicates */
  double dup[2 * 12];
  memcpy(dup, xy, sizeof dup);
  dup[2 * 9] = dup[2 * 4];
  dup[2 * 9 + 1] = dup[2 * 4 + 1];
  REFUSED(frond_rbffd_weights(work, frond_kernel_phs3, 0, 2, m, dup, 0, 0, NULL, FROND_OP_LAP, w, NULL, &e_),
          FROND_ERR_DUPLICATE);
  REFUSED(frond_rbffd_weights(work, frond_kernel_mq, 0.3, 0, m, dup, 0, 0, NULL, FROND_OP_VALUE, w, NULL, &e_),
          FROND_ERR_DUPLICATE);

  /* past the work's limits */
  double more[2 * 13];
  random_stencil(13, 0, 0, 1, 0, 6, more);
  REFUSED(frond_rbffd_weights(work, frond_kernel_phs3, 0, 2, 13, more, 0, 0, NULL, FROND_OP_LAP, w, NULL, &e_),
          FROND_ERR_INVALID);
  REFUSED(frond_rbffd_weights(work, frond_kernel_phs3, 0, 3, m, xy, 0, 0, NULL, FROND_OP_LAP, w, NULL, &e_),
          FROND_ERR_INVALID);
  REFUSED(frond_rbffd_weights(work, frond_kernel_phs3, 0, 7, m, xy, 0, 0, NULL, FROND_OP_LAP, w, NULL, &e_),
          FROND_ERR_INVALID);
  REFUSED(frond_rbffd_weights(work, frond_kernel_phs3, 0, -2, m, xy, 0, 0, NULL, FROND_OP_LAP, w, NULL, &e_),
          FROND_ERR_INVALID);
  REFUSED(frond_rbffd_weights(work, frond_kernel_phs3, 0, 2, 0, xy, 0, 0, NULL, FROND_OP_LAP, w, NULL, &e_),
          FROND_ERR_INVALID);

  /* bad arguments */
  REFUSED(frond_rbffd_weights(NULL, frond_kernel_phs3, 0, 2, m, xy, 0, 0, NULL, FROND_OP_LAP, w, NULL, &e_),
          FROND_ERR_INVALID);
  REFUSED(frond_rbffd_weights(work, NULL, 0, 2, m, xy, 0, 0, NULL, FROND_OP_LAP, w, NULL, &e_),
          FROND_ERR_INVALID);
  REFUSED(frond_rbffd_weights(work, frond_kernel_phs3, 0, 2, m, NULL, 0, 0, NULL, FROND_OP_LAP, w, NULL, &e_),
          FROND_ERR_INVALID);
  REFUSED(frond_rbffd_weights(work, frond_kernel_phs3, 0, 2, m, xy, 0, 0, NULL, FROND_OP_LAP, NULL, NULL, &e_),
          FROND_ERR_INVALID);
  REFUSED(frond_rbffd_weights(work, frond_kernel_phs3, 0, 2, m, xy, 0, 0, NULL, 0, w, NULL, &e_),
          FROND_ERR_INVALID);
  REFUSED(frond_rbffd_weights(work, frond_kernel_phs3, 0, 2, m, xy, 0, 0, NULL, 0x100u, w, NULL, &e_),
          FROND_ERR_INVALID);
  REFUSED(frond_rbffd_weights(work, frond_kernel_phs3, 0, 2, m, xy, 0, 0, NULL, FROND_OP_DN, w, NULL, &e_),
          FROND_ERR_INVALID); /* DN without a normal */
  const double badn[2] = {NAN, 1};
  REFUSED(frond_rbffd_weights(work, frond_kernel_phs3, 0, 2, m, xy, 0, 0, badn, FROND_OP_DN, w, NULL, &e_),
          FROND_ERR_INVALID);
  REFUSED(frond_rbffd_weights(work, frond_kernel_phs3, 0, 2, m, xy, NAN, 0, n, FROND_OP_DN, w, NULL, &e_),
          FROND_ERR_INVALID);
  double bad[2 * 12];
  memcpy(bad, xy, sizeof bad);
  bad[7] = INFINITY;
  REFUSED(frond_rbffd_weights(work, frond_kernel_phs3, 0, 2, m, bad, 0, 0, NULL, FROND_OP_LAP, w, NULL, &e_),
          FROND_ERR_INVALID);
  REFUSED(frond_rbffd_weights(work, frond_kernel_mq, 0, 2, m, xy, 0, 0, NULL, FROND_OP_LAP, w, NULL, &e_),
          FROND_ERR_INVALID); /* MQ needs c > 0 */
  REFUSED(frond_rbffd_weights(work, frond_kernel_gaussian, NAN, 2, m, xy, 0, 0, NULL, FROND_OP_LAP, w, NULL, &e_),
          FROND_ERR_INVALID);
  /* a nearly flat Gaussian: singular to working precision */
  REFUSED(frond_rbffd_weights(work, frond_kernel_gaussian, 1e4, -1, m, xy, 0.1, 0, NULL, FROND_OP_LAP, w, &rc, &e_),
          FROND_ERR_SINGULAR);
  ck_assert(rc < DBL_EPSILON);

  /* work_create */
  frond_rbffd_work *bad_work = (frond_rbffd_work *)&e;
  REFUSED(frond_rbffd_work_create(&bad_work, 0, 2, &e_), FROND_ERR_INVALID);
  ck_assert_ptr_null(bad_work);
  REFUSED(frond_rbffd_work_create(&bad_work, 10, 7, &e_), FROND_ERR_INVALID);
  REFUSED(frond_rbffd_work_create(&bad_work, 10, -2, &e_), FROND_ERR_INVALID);
  REFUSED(frond_rbffd_work_create(NULL, 10, 2, &e_), FROND_ERR_INVALID);
  REFUSED(frond_rbffd_work_create(&bad_work, (frond_index)1 << 40, 2, &e_), FROND_ERR_RANGE);
  ck_assert_ptr_null(bad_work);

  /* a NULL error record is fine */
  ck_assert_int_eq(frond_rbffd_weights(work, frond_kernel_phs3, 0, 1, m, xy, 0, 0, NULL, FROND_OP_LAP,
                                       w, NULL, NULL),
                   FROND_ERR_INVALID);
  frond_rbffd_work_destroy(&work);
}
END_TEST

static Suite *rbffd_suite(void)
{
  Suite *s = suite_create("rbffd");
  TCase *tc = tcase_create("exactness");
  tcase_set_timeout(tc, 120);
  tcase_add_loop_test(tc, test_exact_on_polynomials, 0, 4);
  tcase_add_loop_test(tc, test_value_at_node, 0, 10);
  tcase_add_loop_test(tc, test_cardinal_derivatives, 0, 3);
  tcase_add_test(tc, test_layout_and_dn);
  suite_add_tcase(s, tc);

  tc = tcase_create("convergence");
  tcase_set_timeout(tc, 120);
  tcase_add_loop_test(tc, test_convergence_lap, 0, 3);
  suite_add_tcase(s, tc);

  tc = tcase_create("invariance");
  tcase_add_loop_test(tc, test_invariance, 0, 4);
  suite_add_tcase(s, tc);

  tc = tcase_create("work");
  tcase_add_test(tc, test_work_reuse);
  tcase_add_test(tc, test_default_stencil);
  tcase_add_test(tc, test_refusals);
  suite_add_tcase(s, tc);
  return s;
}

int main(void) { return test_run_suite(rbffd_suite()); }
