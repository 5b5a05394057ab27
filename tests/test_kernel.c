/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Check suite for the RBF kernels and their registry.
 *
 * Derivatives are checked against finite differences rather than against a
 * second copy of the formulas, so a wrong closed form cannot hide behind a
 * matching wrong expectation.  Every finite-difference tolerance is
 *   1e-6 * |exact|  +  a bound on the rounding error of the difference,
 * where the step is chosen so that the truncation error is far below 1e-6
 * relative: a wrong formula is off by O(1), a right one by ~1e-9. */
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#define NKERNELS 10
#define REL_TOL 1e-6
/* Error of one kernel evaluation, in units of its magnitude: a few ulps of
 * libm plus the arithmetic of the closed form, with a safety margin. */
#define EVAL_EPS (16.0 * DBL_EPSILON)

/* The kernels by their exported pointers, independent of the registry. */
static const frond_kernel *kernel(int i)
{
  const frond_kernel *const all[NKERNELS] = {
    frond_kernel_mq,          frond_kernel_imq,         frond_kernel_gaussian,
    frond_kernel_tps,         frond_kernel_phs3,        frond_kernel_phs5,
    frond_kernel_phs7,        frond_kernel_wendland_c2, frond_kernel_wendland_c4,
    frond_kernel_wendland_c6,
  };
  return all[i];
}

/* Kernels whose phi(|x|) is C-infinity at x = 0; the others (TPS, PHS,
 * Wendland: odd powers of r) need stencils that stay off the origin. */
static int smooth_at_origin(const frond_kernel *k)
{
  return k == frond_kernel_mq || k == frond_kernel_imq || k == frond_kernel_gaussian;
}

static const double test_c[] = {0.05, 1.0, 7.0};
static const double test_s[] = {0.0, 0.01, 0.3, 0.9, 1.5, 5.0}; /* r / c */
#define NC ((int)(sizeof test_c / sizeof test_c[0]))
#define NS ((int)(sizeof test_s / sizeof test_s[0]))

/* Distance over which the kernel is smooth around r: c, but no more than
 * the distance to the origin (where needed) or to the edge of the support,
 * so that finite-difference stencils never straddle a kink. */
static double local_scale(const frond_kernel *k, double r, double c)
{
  double L = c;
  if (!smooth_at_origin(k) && r < L) L = r;
  if (k->compact && fabs(r - c) < L) L = fabs(r - c);
  return L;
}

static double phi_prime(const frond_kernel *k, double r, double c)
{
  return r * k->dphi_over_r(r, c);
}

#define CHECK_CLOSE(k, what, r, c, got, want, tol)                                              \
  ck_assert_msg(fabs((got) - (want)) <= (tol),                                                 \
                "%s %s at r=%.17g c=%g: got %.17g, want %.17g (|diff| %.3g > tol %.3g)",       \
                (k)->name, what, (double)(r), (double)(c), (double)(got), (double)(want),      \
                fabs((got) - (want)), (double)(tol))

/* Fourth-order central difference of g at r with step h, and in *bound the
 * rounding error it can carry: each g value may be off by EVAL_EPS times its
 * size plus the effect of rounding the abscissa (t |g'|). */
static double fd1(double (*g)(const frond_kernel *, double, double), const frond_kernel *k,
                  double r, double c, double h, double gprime, double *bound)
{
  static const double w[4] = {1.0 / 12, -8.0 / 12, 8.0 / 12, -1.0 / 12};
  static const double off[4] = {-2, -1, 1, 2};
  double d = 0, b = 0;
  for (int j = 0; j < 4; j++) {
    double t = r + off[j] * h;
    double v = g(k, t, c);
    d += w[j] * v;
    b += fabs(w[j]) * (fabs(v) + t * fabs(gprime));
  }
  *bound = EVAL_EPS * b / h;
  return d / h;
}

static double g_phi(const frond_kernel *k, double t, double c) { return k->phi(t, c); }
static double g_phi_prime(const frond_kernel *k, double t, double c) { return phi_prime(k, t, c); }

/* phi'(r) = r * dphi_over_r(r) against a finite difference of phi. */
START_TEST(test_dphi_fd)
{
  const frond_kernel *k = kernel(_i);
  for (int ic = 0; ic < NC; ic++) {
    for (int is = 0; is < NS; is++) {
      double c = test_c[ic], r = test_s[is] * c;
      if (r == 0) continue; /* the limit at 0 is test_values_at_zero's */
      double h = 1e-3 * local_scale(k, r, c), bound;
      double want = phi_prime(k, r, c);
      double got = fd1(g_phi, k, r, c, h, want, &bound);
      CHECK_CLOSE(k, "phi'", r, c, got, want, REL_TOL * fabs(want) + bound);
    }
  }
}
END_TEST

/* phi''(r) against a finite difference of phi'. */
START_TEST(test_d2phi_fd)
{
  const frond_kernel *k = kernel(_i);
  for (int ic = 0; ic < NC; ic++) {
    for (int is = 0; is < NS; is++) {
      double c = test_c[ic], r = test_s[is] * c;
      if (r == 0) continue;
      double h = 1e-3 * local_scale(k, r, c), bound;
      double want = k->d2phi(r, c);
      double got = fd1(g_phi_prime, k, r, c, h, want, &bound);
      CHECK_CLOSE(k, "phi''", r, c, got, want, REL_TOL * fabs(want) + bound);
    }
  }
}
END_TEST

/* The five-point Laplacian of phi(|x - x0|) at x with step h; *bound as in
 * fd1, with rho |phi'(rho)| for the rounding of the distance. */
static double five_point(const frond_kernel *k, double c, const double x[2], const double x0[2],
                         double h, double *bound)
{
  static const double dx[5] = {0, 1, -1, 0, 0}, dy[5] = {0, 0, 0, 1, -1};
  static const double w[5] = {-4, 1, 1, 1, 1};
  double sum = 0, b = 0;
  for (int j = 0; j < 5; j++) {
    double rho = hypot(x[0] + dx[j] * h - x0[0], x[1] + dy[j] * h - x0[1]);
    double v = k->phi(rho, c);
    sum += w[j] * v;
    b += fabs(w[j]) * (fabs(v) + fabs(rho * phi_prime(k, rho, c)));
  }
  *bound = EVAL_EPS * b / (h * h);
  return sum / (h * h);
}

/* lap against a Richardson-extrapolated five-point Laplacian (O(h^4), so
 * the step can stay large enough for rounding not to dominate), at points
 * off the centre x0 in several directions. */
START_TEST(test_lap_fd)
{
  const frond_kernel *k = kernel(_i);
  for (int ic = 0; ic < NC; ic++) {
    for (int is = 0; is < NS; is++) {
      double c = test_c[ic], r = test_s[is] * c;
      if (r == 0) continue;
      double theta = 0.4 + 1.3 * is + 0.7 * ic;
      double x0[2] = {0.3 * c, -0.2 * c};
      double x[2] = {x0[0] + r * cos(theta), x0[1] + r * sin(theta)};
      double rr = hypot(x[0] - x0[0], x[1] - x0[1]);
      double h = 1e-2 * local_scale(k, rr, c), b1, b2;
      double coarse = five_point(k, c, x, x0, h, &b1);
      double fine = five_point(k, c, x, x0, 0.5 * h, &b2);
      double got = (4.0 * fine - coarse) / 3.0;
      double want = k->lap(rr, c);
      CHECK_CLOSE(k, "lap", rr, c, got, want, REL_TOL * fabs(want) + (4.0 * b2 + b1) / 3.0);
      /* lap is defined as phi'' + phi'/r: the two tables must agree. */
      double sum = k->d2phi(rr, c) + k->dphi_over_r(rr, c);
      CHECK_CLOSE(k, "lap - (phi'' + phi'/r)", rr, c, want, sum,
                  1e-13 * (fabs(k->d2phi(rr, c)) + fabs(k->dphi_over_r(rr, c))) + DBL_MIN);
    }
  }
}
END_TEST

/* The mixed second difference of phi(|x|) at x with step h (O(h^2)), and
 * in *bound its rounding error as in five_point. */
static double mixed_difference(const frond_kernel *k, double c, const double x[2], double h,
                               double *bound)
{
  static const double sx[4] = {1, 1, -1, -1}, sy[4] = {1, -1, 1, -1};
  double sum = 0, b = 0;
  for (int j = 0; j < 4; j++) {
    double rho = hypot(x[0] + sx[j] * h, x[1] + sy[j] * h);
    double v = k->phi(rho, c);
    sum += sx[j] * sy[j] * v;
    b += fabs(v) + fabs(rho * phi_prime(k, rho, c));
  }
  *bound = EVAL_EPS * b / (4.0 * h * h);
  return sum / (4.0 * h * h);
}

/* d2mix against finite differences of phi itself: the Hessian's
 * off-diagonal entry d2/dxdy phi(|x|) = d2mix(r) x y, from a Richardson-
 * extrapolated mixed difference (O(h^4)) at points whose x y is not small
 * against r^2, so that dividing by x y does not magnify the error. */
START_TEST(test_d2mix_fd)
{
  const frond_kernel *k = kernel(_i);
  static const double angles[] = {0.35, 1.1, 2.2, 4.0};
  for (int ic = 0; ic < NC; ic++) {
    for (int is = 0; is < NS; is++) {
      double c = test_c[ic], r = test_s[is] * c;
      if (r == 0) continue; /* test_d2mix_at_zero's */
      for (int ia = 0; ia < 4; ia++) {
        double x[2] = {r * cos(angles[ia]), r * sin(angles[ia])};
        double rr = hypot(x[0], x[1]), xy = x[0] * x[1];
        double h = 1e-2 * local_scale(k, rr, c), b1, b2;
        double coarse = mixed_difference(k, c, x, h, &b1);
        double fine = mixed_difference(k, c, x, 0.5 * h, &b2);
        double got = (4.0 * fine - coarse) / 3.0 / xy;
        double want = k->d2mix(rr, c);
        CHECK_CLOSE(k, "d2mix", rr, c, got, want,
                    REL_TOL * fabs(want) + (4.0 * b2 + b1) / 3.0 / fabs(xy));
      }
    }
  }
}
END_TEST

/* The Hessian d2mix x x^T + (phi'/r) I has the Laplacian as its trace, at
 * every r including 0 (where d2mix is multiplied by r^2 = 0), and d2mix
 * agrees with its definition (phi'' - phi'/r) / r^2 where that form is not
 * swamped by cancellation. */
START_TEST(test_hessian_trace)
{
  const frond_kernel *k = kernel(_i);
  static const double more[] = {1e-6, 1e-3, 0.1, 0.7, 1.0, 2.0};
  for (int ic = 0; ic < NC; ic++) {
    for (int is = 0; is < NS + 6; is++) {
      double c = test_c[ic], r = (is < NS ? test_s[is] : more[is - NS]) * c;
      double d2m = k->d2mix(r, c), dor = k->dphi_over_r(r, c), lap = k->lap(r, c);
      double trace = d2m * r * r + 2.0 * dor;
      CHECK_CLOSE(k, "Hessian trace - lap", r, c, trace, lap,
                  1e-13 * (fabs(d2m * r * r) + 2.0 * fabs(dor) + fabs(lap)) + DBL_MIN);
      if (r > 0) {
        double d2 = k->d2phi(r, c), def = (d2 - dor) / (r * r);
        CHECK_CLOSE(k, "d2mix - (phi'' - phi'/r)/r^2", r, c, d2m, def,
                    1e-13 * (fabs(d2) + fabs(dor)) / (r * r) + DBL_MIN);
      }
    }
  }
}
END_TEST

/* d2mix at r = 0: the limits (times c^-4, c^-3, c^-5) where they exist,
 * reached continuously; 0 by convention for phs3, wendland-c2 and tps,
 * where it diverges, and there the Hessian term d2mix r^2 is bounded
 * (-> 0 for phs3 and C2, == 2 for TPS), which is what makes 0 right. */
START_TEST(test_d2mix_at_zero)
{
  struct {
    const frond_kernel *k;
    double value;
    int power, diverges;
  } z[] = {
    {frond_kernel_mq, -1, -3, 0},          {frond_kernel_imq, 3, -5, 0},
    {frond_kernel_gaussian, 4, -4, 0},     {frond_kernel_tps, 0, 0, 1},
    {frond_kernel_phs3, 0, 0, 1},          {frond_kernel_phs5, 0, 0, 0},
    {frond_kernel_phs7, 0, 0, 0},          {frond_kernel_wendland_c2, 0, 0, 1},
    {frond_kernel_wendland_c4, 1680, -4, 0}, {frond_kernel_wendland_c6, 528, -4, 0},
  };
  for (int i = 0; i < NKERNELS; i++) {
    const frond_kernel *k = z[i].k;
    for (int ic = 0; ic < NC; ic++) {
      double c = test_c[ic], want = z[i].value * pow(c, z[i].power);
      CHECK_CLOSE(k, "d2mix(0)", 0.0, c, k->d2mix(0.0, c), want, 1e-14 * fabs(want) + DBL_MIN);
      double r = 1e-8 * c, near = k->d2mix(r, c);
      if (!z[i].diverges) {
        /* 15 r and 35 r^3 for phs5 and phs7: the limit 0, approached linearly */
        CHECK_CLOSE(k, "d2mix near 0", r, c, near, want, 1e-6 * fabs(want) + 16.0 * r);
      } else {
        ck_assert_msg(fabs(near) > 1e6 * (fabs(k->dphi_over_r(c, c)) + 1.0) / (c * c),
                      "%s: d2mix(%g) = %g should diverge", k->name, r, near);
        double term = near * r * r;
        if (k == frond_kernel_tps)
          CHECK_CLOSE(k, "d2mix r^2", r, c, term, 2.0, 1e-14);
        else
          ck_assert_msg(fabs(term) <= 100.0 * r / (c * c * c) + 3.0 * r,
                        "%s: d2mix r^2 = %g at r = %g", k->name, term, r);
      }
    }
  }
}
END_TEST

/* Block forms against the scalars on an array that includes 0, points on
 * and beyond a Wendland support, and an odd length for any vector tail.
 * r2 = r * r exactly, and sqrt(fl(r * r)) == r in IEEE arithmetic, so both
 * forms see the same arguments; the vectorised block clones may contract
 * a*b+c into fused multiply-adds, so they agree to rounding (a few ulps of
 * the terms, relative to the result where the Laplacian cancels), not bit
 * for bit. */
START_TEST(test_block_matches_scalar)
{
  const frond_kernel *k = kernel(_i);
  enum { M = 37 };
  static const double fixed[] = {0.0, 1e-8, 1e-3, 0.01, 0.3, 0.5, 0.9, 1.0, 1.2, 1.5, 5.0, 20.0};
  const int nfixed = (int)(sizeof fixed / sizeof fixed[0]);
  for (int ic = 0; ic < NC; ic++) {
    double c = test_c[ic], r[M], r2[M], out[M];
    unsigned long long state = 12345 + (unsigned long long)ic;
    for (int i = 0; i < M; i++) {
      r[i] = c * (i < nfixed ? fixed[i] : 3.0 * test_uniform(&state));
      r2[i] = r[i] * r[i];
    }
    static const char *what[4] = {"phi block", "dphi_over_r block", "lap block",
                                  "d2mix block"};
    frond_kernel_block_fn block[4] = {k->phi_block, k->dphi_over_r_block, k->lap_block,
                                      k->d2mix_block};
    frond_kernel_fn scalar[4] = {k->phi, k->dphi_over_r, k->lap, k->d2mix};
    for (int f = 0; f < 4; f++) {
      block[f](M, r2, c, out);
      for (int i = 0; i < M; i++) {
        double want = scalar[f](sqrt(r2[i]), c);
        CHECK_CLOSE(k, what[f], r[i], c, out[i], want, 1e-13 * fabs(want) + 1e-16 * fabs(c) + DBL_MIN);
      }
    }
  }
}
END_TEST

/* m = 0 touches nothing; out == r2 (in place) gives the same answer. */
START_TEST(test_block_edge_cases)
{
  const frond_kernel *k = kernel(_i);
  double sentinel[2] = {-7.0, -7.0}, r2[5] = {0.0, 0.04, 0.25, 1.0, 9.0}, buf[5], out[5];
  k->phi_block(0, r2, 1.0, sentinel);
  k->dphi_over_r_block(0, r2, 1.0, sentinel);
  k->lap_block(0, r2, 1.0, sentinel);
  k->d2mix_block(0, r2, 1.0, sentinel);
  ck_assert_double_eq(sentinel[0], -7.0);
  ck_assert_double_eq(sentinel[1], -7.0);
  frond_kernel_block_fn block[4] = {k->phi_block, k->dphi_over_r_block, k->lap_block,
                                    k->d2mix_block};
  for (int f = 0; f < 4; f++) {
    memcpy(buf, r2, sizeof buf);
    block[f](5, r2, 0.7, out);
    block[f](5, buf, 0.7, buf);
    for (int i = 0; i < 5; i++) ck_assert_double_eq(buf[i], out[i]);
  }
}
END_TEST

START_TEST(test_finite_at_zero)
{
  static const double cs[] = {1e-3, 0.05, 1.0, 7.0, 1e3};
  for (int i = 0; i < NKERNELS; i++) {
    const frond_kernel *k = kernel(i);
    for (int ic = 0; ic < (int)(sizeof cs / sizeof cs[0]); ic++) {
      double c = cs[ic], zero = 0.0, out[4];
      ck_assert_msg(isfinite(k->phi(0, c)), "%s phi(0, %g)", k->name, c);
      ck_assert_msg(isfinite(k->dphi_over_r(0, c)), "%s dphi_over_r(0, %g)", k->name, c);
      ck_assert_msg(isfinite(k->d2phi(0, c)), "%s d2phi(0, %g)", k->name, c);
      ck_assert_msg(isfinite(k->lap(0, c)), "%s lap(0, %g)", k->name, c);
      ck_assert_msg(isfinite(k->d2mix(0, c)), "%s d2mix(0, %g)", k->name, c);
      k->phi_block(1, &zero, c, &out[0]);
      k->dphi_over_r_block(1, &zero, c, &out[1]);
      k->lap_block(1, &zero, c, &out[2]);
      k->d2mix_block(1, &zero, c, &out[3]);
      for (int f = 0; f < 4; f++)
        ck_assert_msg(isfinite(out[f]), "%s block %d at r2=0, c=%g", k->name, f, c);
    }
  }
}
END_TEST

/* The limits at r = 0 (closed forms worked out by hand), and continuity:
 * the value at a tiny r agrees, so no 0/0 form loses accuracy there.  TPS's
 * zeros are the documented convention, not limits. */
START_TEST(test_values_at_zero)
{
  struct {
    const frond_kernel *k;
    double phi, dor, d2, lap; /* times c^-p below */
    int p_phi, p_d;
  } z[] = {
    {frond_kernel_mq, 1, 1, 1, 2, 1, -1},
    {frond_kernel_imq, 1, -1, -1, -2, -1, -3},
    {frond_kernel_gaussian, 1, -2, -2, -4, 0, -2},
    {frond_kernel_tps, 0, 0, 0, 0, 0, 0},
    {frond_kernel_phs3, 0, 0, 0, 0, 0, 0},
    {frond_kernel_phs5, 0, 0, 0, 0, 0, 0},
    {frond_kernel_phs7, 0, 0, 0, 0, 0, 0},
    {frond_kernel_wendland_c2, 1, -20, -20, -40, 0, -2},
    {frond_kernel_wendland_c4, 3, -56, -56, -112, 0, -2},
    {frond_kernel_wendland_c6, 1, -22, -22, -44, 0, -2},
  };
  for (int i = 0; i < NKERNELS; i++) {
    const frond_kernel *k = z[i].k;
    for (int ic = 0; ic < NC; ic++) {
      double c = test_c[ic], sp = pow(c, z[i].p_phi), sd = pow(c, z[i].p_d);
      double want[4] = {z[i].phi * sp, z[i].dor * sd, z[i].d2 * sd, z[i].lap * sd};
      frond_kernel_fn fn[4] = {k->phi, k->dphi_over_r, k->d2phi, k->lap};
      static const char *what[4] = {"phi(0)", "dphi_over_r(0)", "d2phi(0)", "lap(0)"};
      for (int f = 0; f < 4; f++) {
        double got = fn[f](0.0, c);
        CHECK_CLOSE(k, what[f], 0.0, c, got, want[f], 1e-14 * fabs(want[f]) + DBL_MIN);
        if (k->uses_c) {
          double near = fn[f](1e-8 * c, c);
          CHECK_CLOSE(k, what[f], 1e-8 * c, c, near, want[f], 1e-6 * fabs(want[f]));
        }
      }
    }
  }
}
END_TEST

START_TEST(test_known_values_mq)
{
  const frond_kernel *k = frond_kernel_mq;
  /* 3-4-5 triangle: q = 25, sqrt(q) = 5. */
  ck_assert_double_eq_tol(k->phi(3, 4), 5.0, 1e-15);
  ck_assert_double_eq_tol(k->dphi_over_r(3, 4), 0.2, 1e-16);
  ck_assert_double_eq_tol(k->d2phi(3, 4), 16.0 / 125.0, 1e-16);
  ck_assert_double_eq_tol(k->lap(3, 4), 41.0 / 125.0, 1e-16);
  ck_assert_double_eq_tol(k->phi(0, 2), 2.0, 1e-15);
  ck_assert_double_eq_tol(k->phi(1e8, 1), 1e8, 1e-7);
}
END_TEST

START_TEST(test_known_values_imq_gaussian)
{
  ck_assert_double_eq_tol(frond_kernel_imq->phi(3, 4), 0.2, 1e-16);
  ck_assert_double_eq_tol(frond_kernel_imq->dphi_over_r(3, 4), -1.0 / 125.0, 1e-17);
  ck_assert_double_eq_tol(frond_kernel_imq->d2phi(3, 4), 2.0 / 3125.0, 1e-18); /* (18-16)/5^5 */
  ck_assert_double_eq_tol(frond_kernel_imq->lap(3, 4), -23.0 / 3125.0, 1e-17); /* (9-32)/5^5 */
  ck_assert_double_eq_tol(frond_kernel_gaussian->phi(2, 2), exp(-1.0), 1e-16);
  ck_assert_double_eq_tol(frond_kernel_gaussian->phi(2, 1), exp(-4.0), 1e-17);
  ck_assert_double_eq_tol(frond_kernel_gaussian->phi(0.5, 0.25), exp(-4.0), 1e-17);
  ck_assert_double_eq_tol(frond_kernel_gaussian->dphi_over_r(1, 1), -2.0 * exp(-1.0), 1e-15);
  ck_assert_double_eq_tol(frond_kernel_gaussian->d2phi(1, 1), 2.0 * exp(-1.0), 1e-15);
  ck_assert_double_eq_tol(frond_kernel_gaussian->lap(1, 1), 0.0, 1e-15);
  ck_assert_double_eq(frond_kernel_gaussian->phi(100, 1), 0.0); /* underflows cleanly */
}
END_TEST

START_TEST(test_known_values_tps_phs_wendland)
{
  const double e = exp(1.0);
  ck_assert_double_eq_tol(frond_kernel_tps->phi(e, 0), e * e, 1e-14);
  ck_assert_double_eq_tol(frond_kernel_tps->phi(1, 0), 0.0, 1e-16);
  ck_assert_double_eq_tol(frond_kernel_tps->dphi_over_r(e, 0), 3.0, 1e-14);
  ck_assert_double_eq_tol(frond_kernel_tps->d2phi(e, 0), 5.0, 1e-14);
  ck_assert_double_eq_tol(frond_kernel_tps->lap(e, 0), 8.0, 1e-14);
  ck_assert_double_eq_tol(frond_kernel_phs3->phi(2, 0), 8.0, 1e-14);
  ck_assert_double_eq_tol(frond_kernel_phs5->phi(2, 0), 32.0, 1e-14);
  ck_assert_double_eq_tol(frond_kernel_phs7->phi(2, 0), 128.0, 1e-13);
  ck_assert_double_eq_tol(frond_kernel_phs3->lap(2, 0), 18.0, 1e-14);
  ck_assert_double_eq_tol(frond_kernel_phs5->lap(2, 0), 200.0, 1e-13);
  ck_assert_double_eq_tol(frond_kernel_phs7->lap(2, 0), 1568.0, 1e-12);
  /* s = 1/2: (1/2)^4 * 3, (1/2)^6 * 20.75, (1/2)^8 * 15.25. */
  ck_assert_double_eq_tol(frond_kernel_wendland_c2->phi(1, 2), 0.1875, 1e-16);
  ck_assert_double_eq_tol(frond_kernel_wendland_c4->phi(1, 2), 0.32421875, 1e-16);
  ck_assert_double_eq_tol(frond_kernel_wendland_c6->phi(1, 2), 0.0595703125, 1e-16);
}
END_TEST

/* Kernels without a length scale must not depend on the c passed. */
START_TEST(test_c_ignored)
{
  for (int i = 0; i < NKERNELS; i++) {
    const frond_kernel *k = kernel(i);
    if (k->uses_c) continue;
    for (int is = 0; is < NS; is++) {
      double r = test_s[is] * 0.7;
      ck_assert_double_eq(k->phi(r, 0.1), k->phi(r, 10.0));
      ck_assert_double_eq(k->dphi_over_r(r, 0.1), k->dphi_over_r(r, 10.0));
      ck_assert_double_eq(k->d2phi(r, 0.1), k->d2phi(r, 0.0));
      ck_assert_double_eq(k->lap(r, 0.1), k->lap(r, -3.0));
      ck_assert_double_eq(k->d2mix(r, 0.1), k->d2mix(r, 10.0));
    }
  }
}
END_TEST

START_TEST(test_wendland_support)
{
  const frond_kernel *w[3] = {frond_kernel_wendland_c2, frond_kernel_wendland_c4,
                              frond_kernel_wendland_c6};
  static const double beyond[] = {1.0, 1.0 + 1e-12, 1.5, 10.0, 1e6};
  const int nb = (int)(sizeof beyond / sizeof beyond[0]);
  for (int j = 0; j < 3; j++) {
    const frond_kernel *k = w[j];
    for (int ic = 0; ic < NC; ic++) {
      double c = test_c[ic], r2[5], out[5];
      for (int b = 0; b < nb; b++) {
        double r = beyond[b] * c;
        r2[b] = r * r;
        ck_assert_double_eq(k->phi(r, c), 0.0);
        ck_assert_double_eq(k->dphi_over_r(r, c), 0.0);
        ck_assert_double_eq(k->d2phi(r, c), 0.0);
        ck_assert_double_eq(k->lap(r, c), 0.0);
        ck_assert_double_eq(k->d2mix(r, c), 0.0);
      }
      frond_kernel_block_fn block[4] = {k->phi_block, k->dphi_over_r_block, k->lap_block,
                                        k->d2mix_block};
      for (int f = 0; f < 4; f++) {
        block[f](nb, r2, c, out);
        for (int b = 0; b < nb; b++) ck_assert_double_eq(out[b], 0.0);
      }
      ck_assert(k->phi((1 - 1e-3) * c, c) > 0.0); /* and not zero inside */
    }
  }
}
END_TEST

/* At the support edge phi, phi' and phi'' all tend to 0 from inside (so
 * the kernel is C2 across r = c); C2 vanishes there like t^4, t^3, t^2 with
 * t = 1 - r/c, C4 and C6 faster. */
START_TEST(test_wendland_smooth_at_support)
{
  const frond_kernel *w[3] = {frond_kernel_wendland_c2, frond_kernel_wendland_c4,
                              frond_kernel_wendland_c6};
  static const double ts[] = {1e-2, 1e-3, 1e-4};
  for (int j = 0; j < 3; j++) {
    const frond_kernel *k = w[j];
    for (int ic = 0; ic < NC; ic++) {
      double c = test_c[ic], c2 = c * c;
      for (int it = 0; it < 3; it++) {
        double t = ts[it], r = (1 - t) * c;
        ck_assert_msg(fabs(k->phi(r, c)) <= 10 * pow(t, 4), "%s phi near c", k->name);
        ck_assert_msg(fabs(phi_prime(k, r, c)) <= 40 * pow(t, 3) / c, "%s phi' near c", k->name);
        ck_assert_msg(fabs(k->d2phi(r, c)) <= 100 * t * t / c2, "%s phi'' near c", k->name);
        ck_assert_msg(fabs(k->lap(r, c)) <= 100 * t * t / c2, "%s lap near c", k->name);
      }
      /* C2 exactly: phi'' -> 60 t^2 / c^2 from inside, so it is continuous but
       * the second difference across c still sees it, at the right size. */
      if (k == frond_kernel_wendland_c2) {
        double t = 1e-3, r = (1 - t) * c;
        double lead = 60 * t * t / c2;
        CHECK_CLOSE(k, "phi'' near c", r, c, k->d2phi(r, c), lead, 1e-2 * lead);
        double h = 1e-3 * c;
        double d2 = (k->phi(c + h, c) - 2 * k->phi(c, c) + k->phi(c - h, c)) / (h * h);
        ck_assert_msg(fabs(d2) <= 10 * (h / c) * (h / c) / c2, "C2 second difference at c");
      }
    }
  }
}
END_TEST

START_TEST(test_registry_names)
{
  static const char *names[NKERNELS] = {"mq",   "imq",  "gaussian",    "tps",         "phs3",
                                        "phs5", "phs7", "wendland-c2", "wendland-c4",
                                        "wendland-c6"};
  for (int i = 0; i < NKERNELS; i++) {
    const frond_kernel *k = frond_kernel_by_name(names[i]);
    ck_assert_msg(k != NULL, "kernel '%s' not found", names[i]);
    ck_assert_ptr_eq(k, kernel(i));
    ck_assert_str_eq(k->name, names[i]);
  }
}
END_TEST

START_TEST(test_registry_unknown)
{
  static const char *bad[] = {"", "MQ", "mq ", " mq", "wendland", "wendland_c2", "phs",
                              "phs9", "thin-plate", "gaussian2"};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
    ck_assert_msg(frond_kernel_by_name(bad[i]) == NULL, "'%s' should be unknown", bad[i]);
  ck_assert_ptr_null(frond_kernel_by_name(NULL));
}
END_TEST

START_TEST(test_registry_enumerate)
{
  int n = 0;
  while (frond_kernel_at(n)) n++;
  ck_assert_int_eq(n, NKERNELS);
  ck_assert_ptr_null(frond_kernel_at(NKERNELS));
  ck_assert_ptr_null(frond_kernel_at(NKERNELS + 1));
  ck_assert_ptr_null(frond_kernel_at(INT_MAX));
  ck_assert_ptr_null(frond_kernel_at(-1));
  ck_assert_ptr_null(frond_kernel_at(INT_MIN));
  for (int i = 0; i < n; i++) {
    const frond_kernel *k = frond_kernel_at(i);
    ck_assert_ptr_eq(frond_kernel_by_name(k->name), k); /* round trip */
    for (int j = i + 1; j < n; j++) {
      ck_assert_ptr_ne(k, frond_kernel_at(j));
      ck_assert_str_ne(k->name, frond_kernel_at(j)->name);
    }
  }
  /* Every exported kernel is registered. */
  for (int i = 0; i < NKERNELS; i++) {
    int found = 0;
    for (int j = 0; j < n; j++) found += frond_kernel_at(j) == kernel(i);
    ck_assert_int_eq(found, 1);
  }
}
END_TEST

START_TEST(test_flags)
{
  struct {
    const frond_kernel *k;
    int min_degree, uses_c, compact, pd, sign;
  } want[NKERNELS] = {
    {frond_kernel_mq, 0, 1, 0, 0, -1},          {frond_kernel_imq, -1, 1, 0, 1, 1},
    {frond_kernel_gaussian, -1, 1, 0, 1, 1},    {frond_kernel_tps, 1, 0, 0, 0, 1},
    {frond_kernel_phs3, 1, 0, 0, 0, 1},         {frond_kernel_phs5, 2, 0, 0, 0, -1},
    {frond_kernel_phs7, 3, 0, 0, 0, 1},         {frond_kernel_wendland_c2, -1, 1, 1, 1, 1},
    {frond_kernel_wendland_c4, -1, 1, 1, 1, 1}, {frond_kernel_wendland_c6, -1, 1, 1, 1, 1},
  };
  for (int i = 0; i < NKERNELS; i++) {
    const frond_kernel *k = want[i].k;
    ck_assert_msg(k->min_degree == want[i].min_degree, "%s min_degree %d", k->name, k->min_degree);
    ck_assert_msg(k->uses_c == want[i].uses_c, "%s uses_c", k->name);
    ck_assert_msg(k->compact == want[i].compact, "%s compact", k->name);
    ck_assert_msg(k->positive_definite == want[i].pd, "%s positive_definite", k->name);
    ck_assert_msg(k->sign == want[i].sign, "%s sign", k->name);
    ck_assert_msg((k->positive_definite != 0) == (k->min_degree == -1), "%s pd/degree", k->name);
    ck_assert_msg(k->formula && k->formula[0], "%s formula", k->name);
    ck_assert(k->phi && k->dphi_over_r && k->d2phi && k->lap && k->d2mix);
    ck_assert(k->phi_block && k->dphi_over_r_block && k->lap_block && k->d2mix_block);
  }
}
END_TEST

static void kernel_matrix(const frond_kernel *k, double c, int n, const double *xy, double *a)
{
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++)
      a[i * n + j] = k->phi(hypot(xy[2 * i] - xy[2 * j], xy[2 * i + 1] - xy[2 * j + 1]), c);
}

/* In-place Cholesky of the n x n row-major a; 1 when every pivot is > 0. */
static int cholesky_ok(int n, double *a)
{
  for (int j = 0; j < n; j++) {
    double d = a[j * n + j];
    for (int k = 0; k < j; k++) d -= a[j * n + k] * a[j * n + k];
    if (!(d > 0)) return 0;
    double l = sqrt(d);
    a[j * n + j] = l;
    for (int i = j + 1; i < n; i++) {
      double s = a[i * n + j];
      for (int k = 0; k < j; k++) s -= a[i * n + k] * a[j * n + k];
      a[i * n + j] = s / l;
    }
  }
  return 1;
}

START_TEST(test_pd_cholesky)
{
  enum { N = 6 };
  double a[N * N];
  for (unsigned long long seed = 1; seed <= 5; seed++) {
    double *xy = test_random_sites(N, seed);
    for (int i = 0; i < NKERNELS; i++) {
      const frond_kernel *k = kernel(i);
      if (!k->positive_definite) continue;
      /* A wide support (dense matrix) and a narrow one (sparse). */
      const double cs[2] = {k->compact ? 1.5 : 0.8, k->compact ? 0.4 : 0.2};
      for (int ic = 0; ic < 2; ic++) {
        kernel_matrix(k, cs[ic], N, xy, a);
        for (int p = 0; p < N; p++)
          for (int q = 0; q < p; q++) ck_assert_double_eq(a[p * N + q], a[q * N + p]);
        ck_assert_msg(cholesky_ok(N, a), "%s, c=%g, seed %llu: not SPD", k->name, cs[ic], seed);
      }
    }
    /* The check can fail: MQ's matrix has one positive eigenvalue only. */
    kernel_matrix(frond_kernel_mq, 0.5, N, xy, a);
    ck_assert_msg(!cholesky_ok(N, a), "MQ matrix unexpectedly SPD");
    free(xy);
  }
}
END_TEST

/* sign * alpha^T A alpha > 0 for every nonzero alpha orthogonal to the
 * polynomials of degree min_degree: the meaning of the sign and
 * min_degree fields, checked on random alphas. */
START_TEST(test_cpd_sign)
{
  const frond_kernel *k = kernel(_i);
  enum { N = 20, MAXP = 10 };
  double a[N * N], q[MAXP][N], alpha[N];
  double *xy = test_random_sites(N, 77);
  const double c = k->compact ? 1.5 : 0.5;
  kernel_matrix(k, c, N, xy, a);
  /* Orthonormal basis of the polynomial space on the sites, by modified
   * Gram-Schmidt applied twice. */
  int np = 0;
  for (int d = 0; d <= k->min_degree; d++) {
    for (int ey = 0; ey <= d; ey++, np++) {
      for (int i = 0; i < N; i++) q[np][i] = pow(xy[2 * i], d - ey) * pow(xy[2 * i + 1], ey);
      for (int pass = 0; pass < 2; pass++) {
        for (int m = 0; m < np; m++) {
          double dot = 0;
          for (int i = 0; i < N; i++) dot += q[m][i] * q[np][i];
          for (int i = 0; i < N; i++) q[np][i] -= dot * q[m][i];
        }
      }
      double nrm = 0;
      for (int i = 0; i < N; i++) nrm += q[np][i] * q[np][i];
      nrm = sqrt(nrm);
      ck_assert(nrm > 1e-8);
      for (int i = 0; i < N; i++) q[np][i] /= nrm;
    }
  }
  double amax = 0;
  for (int i = 0; i < N * N; i++) amax = fmax(amax, fabs(a[i]));
  unsigned long long state = 4242;
  for (int trial = 0; trial < 20; trial++) {
    for (int i = 0; i < N; i++) alpha[i] = test_uniform(&state) - 0.5;
    for (int pass = 0; pass < 2; pass++) {
      for (int m = 0; m < np; m++) {
        double dot = 0;
        for (int i = 0; i < N; i++) dot += q[m][i] * alpha[i];
        for (int i = 0; i < N; i++) alpha[i] -= dot * q[m][i];
      }
    }
    double form = 0, nrm2 = 0;
    for (int i = 0; i < N; i++) {
      nrm2 += alpha[i] * alpha[i];
      for (int j = 0; j < N; j++) form += alpha[i] * a[i * N + j] * alpha[j];
    }
    /* Well above the rounding of the form (~ N^2 eps amax |alpha|^2). */
    ck_assert_msg(k->sign * form > 1e-9 * amax * nrm2, "%s: sign * form = %g (amax %g, |a|^2 %g)",
                  k->name, k->sign * form, amax, nrm2);
  }
  free(xy);
}
END_TEST

static Suite *kernel_suite(void)
{
  Suite *s = suite_create("kernel");

  TCase *tc = tcase_create("registry");
  tcase_add_test(tc, test_registry_names);
  tcase_add_test(tc, test_registry_unknown);
  tcase_add_test(tc, test_registry_enumerate);
  tcase_add_test(tc, test_flags);
  suite_add_tcase(s, tc);

  tc = tcase_create("values");
  tcase_add_test(tc, test_known_values_mq);
  tcase_add_test(tc, test_known_values_imq_gaussian);
  tcase_add_test(tc, test_known_values_tps_phs_wendland);
  tcase_add_test(tc, test_finite_at_zero);
  tcase_add_test(tc, test_values_at_zero);
  tcase_add_test(tc, test_c_ignored);
  suite_add_tcase(s, tc);

  tc = tcase_create("derivatives");
  tcase_add_loop_test(tc, test_dphi_fd, 0, NKERNELS);
  tcase_add_loop_test(tc, test_d2phi_fd, 0, NKERNELS);
  tcase_add_loop_test(tc, test_lap_fd, 0, NKERNELS);
  tcase_add_loop_test(tc, test_d2mix_fd, 0, NKERNELS);
  tcase_add_loop_test(tc, test_hessian_trace, 0, NKERNELS);
  tcase_add_test(tc, test_d2mix_at_zero);
  suite_add_tcase(s, tc);

  tc = tcase_create("block");
  tcase_add_loop_test(tc, test_block_matches_scalar, 0, NKERNELS);
  tcase_add_loop_test(tc, test_block_edge_cases, 0, NKERNELS);
  suite_add_tcase(s, tc);

  tc = tcase_create("wendland");
  tcase_add_test(tc, test_wendland_support);
  tcase_add_test(tc, test_wendland_smooth_at_support);
  suite_add_tcase(s, tc);

  tc = tcase_create("definiteness");
  tcase_add_test(tc, test_pd_cholesky);
  tcase_add_loop_test(tc, test_cpd_sign, 0, NKERNELS);
  suite_add_tcase(s, tc);

  return s;
}

int main(void) { return test_run_suite(kernel_suite()); }
