/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The global RBF interpolant: exactness, polynomial reproduction, derivatives
 * against finite differences for every kernel, LOOCV against refits, errors. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#define NK 10

/* A length scale that suits kernel i on ~60 sites in the unit square. */
static double kernel_c(const frond_kernel *k)
{
  if (k->compact) return 0.9;
  if (!strcmp(k->name, "gaussian")) return 0.35;
  return 0.4;
}

static double smooth(double x, double y) { return sin(2 * x) * cos(3 * y) + x * y; }

static frond_rbf *fit_kernel(const frond_kernel *k, frond_index n, const double *xy,
                             const double *f, const frond_solver *s)
{
  frond_rbf *r = NULL;
  ck_assert_int_eq(frond_rbf_create(&r, k, NULL), FROND_OK);
  if (k->uses_c) ck_assert_int_eq(frond_rbf_set_c(r, kernel_c(k)), FROND_OK);
  if (s) ck_assert_int_eq(frond_rbf_set_solver(r, s), FROND_OK);
  frond_status st = frond_rbf_fit(r, n, xy, 1, f);
  ck_assert_msg(st >= 0, "%s: fit failed: %s", k->name, frond_rbf_last_message(r));
  return r;
}

/* {xmin, xmax, ymin, ymax} of n sites */
static void frond_bbox_test(frond_index n, const double *xy, double b[4])
{
  b[0] = b[2] = INFINITY;
  b[1] = b[3] = -INFINITY;
  for (frond_index i = 0; i < n; i++) {
    b[0] = fmin(b[0], xy[2 * i]), b[1] = fmax(b[1], xy[2 * i]);
    b[2] = fmin(b[2], xy[2 * i + 1]), b[3] = fmax(b[3], xy[2 * i + 1]);
  }
}

static double *values_of(frond_index n, const double *xy, double (*fn)(double, double))
{
  double *f = malloc(sizeof(double) * (size_t)n);
  for (frond_index i = 0; i < n; i++) f[i] = fn(xy[2 * i], xy[2 * i + 1]);
  return f;
}

START_TEST(exact_at_sites)
{
  const frond_kernel *k = frond_kernel_at(_i);
  frond_index n = 60;
  double *xy = test_random_sites(n, 11), *f = values_of(n, xy, smooth), *s = malloc(sizeof(double) * n);
  frond_rbf *r = fit_kernel(k, n, xy, f, frond_solver_lu);
  ck_assert_int_eq(frond_rbf_eval(r, n, xy, s, NULL, NULL), FROND_OK);
  for (frond_index i = 0; i < n; i++)
    ck_assert_msg(fabs(s[i] - f[i]) < 1e-8, "%s: site %d: %g vs %g", k->name, (int)i, s[i], f[i]);
  frond_rbf_destroy(&r);
  ck_assert_ptr_null(r);
  free(xy); free(f); free(s);
}
END_TEST

/* p(x, y) of total degree d with non-trivial coefficients */
static double poly_d(int d, double x, double y)
{
  double v = 0.5;
  if (d >= 1) v += 1.5 * x - 0.7 * y;
  if (d >= 2) v += 0.8 * x * x - 1.1 * x * y + 0.3 * y * y;
  if (d >= 3) v += 0.4 * x * x * x + 0.9 * x * x * y - 0.6 * x * y * y + 0.2 * y * y * y;
  return v;
}

START_TEST(reproduces_polynomials)
{
  /* every kernel with augmentation of degree d reproduces degree-d polynomials */
  static const char *kernels[] = {"phs3", "phs5", "phs7", "tps", "mq", "gaussian"};
  for (int d = 0; d <= 3; d++) {
    const frond_kernel *k = frond_kernel_by_name(kernels[_i]);
    if (d < k->min_degree) continue;
    frond_index n = 50, m = 40;
    double *xy = test_random_sites(n, 5 + d), *q = test_random_sites(m, 99);
    double f[50], s[40], g[80];
    for (int i = 0; i < n; i++) f[i] = poly_d(d, xy[2 * i], xy[2 * i + 1]);
    frond_rbf *r = NULL;
    ck_assert_int_eq(frond_rbf_create(&r, k, NULL), FROND_OK);
    if (k->uses_c) frond_rbf_set_c(r, 0.5);
    frond_rbf_set_degree(r, d);
    frond_rbf_set_solver(r, frond_solver_lu);
    ck_assert_int_ge(frond_rbf_fit(r, n, xy, 1, f), 0);
    ck_assert_int_eq(frond_rbf_degree(r), d);
    frond_rbf_eval(r, m, q, s, g, NULL);
    for (int i = 0; i < m; i++) {
      double x = q[2 * i], y = q[2 * i + 1], h = 1e-6;
      ck_assert_msg(fabs(s[i] - poly_d(d, x, y)) < 1e-7, "%s d=%d: %g vs %g", k->name, d, s[i],
                    poly_d(d, x, y));
      double gx = (poly_d(d, x + h, y) - poly_d(d, x - h, y)) / (2 * h);
      ck_assert_msg(fabs(g[2 * i] - gx) < 1e-5, "%s d=%d grad", k->name, d);
    }
    frond_rbf_destroy(&r);
    free(xy); free(q);
  }
}
END_TEST

START_TEST(gradient_matches_fd)
{
  const frond_kernel *k = frond_kernel_at(_i);
  frond_index n = 40, m = 25;
  double *xy = test_random_sites(n, 21), *f = values_of(n, xy, smooth);
  double *q = test_random_sites(m, 77), s[4], g[2 * 25], v[25];
  frond_rbf *r = fit_kernel(k, n, xy, f, frond_solver_lu);
  frond_rbf_eval(r, m, q, v, g, NULL);
  for (int i = 0; i < m; i++) {
    double h = 1e-5, p[8] = {q[2 * i] + h, q[2 * i + 1], q[2 * i] - h, q[2 * i + 1],
                             q[2 * i], q[2 * i + 1] + h, q[2 * i], q[2 * i + 1] - h};
    frond_rbf_eval(r, 4, p, s, NULL, NULL);
    double fx = (s[0] - s[1]) / (2 * h), fy = (s[2] - s[3]) / (2 * h);
    double scale = 1 + fabs(fx) + fabs(fy);
    ck_assert_msg(fabs(g[2 * i] - fx) < 1e-5 * scale && fabs(g[2 * i + 1] - fy) < 1e-5 * scale,
                  "%s: grad (%g, %g) vs fd (%g, %g)", k->name, g[2 * i], g[2 * i + 1], fx, fy);
  }
  frond_rbf_destroy(&r);
  free(xy); free(f); free(q);
}
END_TEST

START_TEST(laplacian_matches_fd)
{
  const frond_kernel *k = frond_kernel_at(_i);
  frond_index n = 40, m = 20;
  double *xy = test_random_sites(n, 31), *f = values_of(n, xy, smooth);
  double *q = test_random_sites(m, 55), s[5], lap[20];
  frond_rbf *r = fit_kernel(k, n, xy, f, frond_solver_lu);
  frond_rbf_eval(r, m, q, NULL, NULL, lap);
  for (int i = 0; i < m; i++) {
    double h = 1e-3, x = q[2 * i], y = q[2 * i + 1];
    double p[10] = {x, y, x + h, y, x - h, y, x, y + h, x, y - h};
    frond_rbf_eval(r, 5, p, s, NULL, NULL);
    double fd = (s[1] + s[2] + s[3] + s[4] - 4 * s[0]) / (h * h);
    /* Wendland C2 is only C2 at r = c and TPS's Laplacian is log-singular at
     * the sites: both get a looser tolerance */
    double tol = (!strcmp(k->name, "tps") || !strcmp(k->name, "wendland-c2")) ? 2e-2 : 2e-3;
    ck_assert_msg(fabs(lap[i] - fd) < tol * (1 + fabs(fd)), "%s: lap %g vs fd %g", k->name,
                  lap[i], fd);
  }
  frond_rbf_destroy(&r);
  free(xy); free(f); free(q);
}
END_TEST

START_TEST(several_value_sets_share_a_fit)
{
  frond_index n = 50, m = 30;
  double *xy = test_random_sites(n, 3), *q = test_random_sites(m, 4);
  double f[150], v3[90], g3[180], one[30], g1[60];
  for (int s = 0; s < 3; s++)
    for (int i = 0; i < n; i++) f[s * n + i] = test_function(s + 1, xy[2 * i], xy[2 * i + 1]);
  frond_rbf *r = NULL;
  frond_rbf_create(&r, frond_kernel_mq, NULL);
  frond_rbf_set_c(r, 0.3);
  ck_assert_int_ge(frond_rbf_fit(r, n, xy, 3, f), 0);
  ck_assert_int_eq(frond_rbf_nvalues(r), 3);
  frond_rbf_eval(r, m, q, v3, g3, NULL);
  for (int s = 0; s < 3; s++) {
    frond_rbf *r1 = NULL;
    frond_rbf_create(&r1, frond_kernel_mq, NULL);
    frond_rbf_set_c(r1, 0.3);
    ck_assert_int_ge(frond_rbf_fit(r1, n, xy, 1, f + s * n), 0);
    frond_rbf_eval(r1, m, q, one, g1, NULL);
    for (int i = 0; i < m; i++) {
      ck_assert_double_eq_tol(v3[s * m + i], one[i], 1e-10);
      ck_assert_double_eq_tol(g3[2 * (s * m + i)], g1[2 * i], 1e-8);
      ck_assert_double_eq_tol(g3[2 * (s * m + i) + 1], g1[2 * i + 1], 1e-8);
    }
    frond_rbf_destroy(&r1);
  }
  frond_rbf_destroy(&r);
  free(xy); free(q);
}
END_TEST

START_TEST(loo_errors_match_refits)
{
  static const int degrees[] = {-1, 0, 1};
  frond_index n = 30;
  double *xy = test_random_sites(n, 8), *f = values_of(n, xy, smooth), E[30];
  double sub[60], fs[30], s;
  frond_rbf *r = NULL;
  frond_rbf_create(&r, frond_kernel_mq, NULL);
  frond_rbf_set_c(r, 0.25);
  frond_rbf_set_degree(r, degrees[_i]);
  frond_rbf_set_solver(r, frond_solver_lu);
  ck_assert_int_ge(frond_rbf_fit(r, n, xy, 1, f), 0);
  ck_assert_int_eq(frond_rbf_loo_errors(r, E), FROND_OK);
  for (int k = 0; k < n; k++) {
    int m = 0;
    for (int i = 0; i < n; i++)
      if (i != k) {
        sub[2 * m] = xy[2 * i];
        sub[2 * m + 1] = xy[2 * i + 1];
        fs[m++] = f[i];
      }
    frond_rbf *rk = NULL;
    frond_rbf_create(&rk, frond_kernel_mq, NULL);
    frond_rbf_set_c(rk, 0.25);
    frond_rbf_set_degree(rk, degrees[_i]);
    frond_rbf_set_solver(rk, frond_solver_lu);
    ck_assert_int_ge(frond_rbf_fit(rk, m, sub, 1, fs), 0);
    frond_rbf_eval(rk, 1, xy + 2 * k, &s, NULL, NULL);
    double brute = f[k] - s;
    ck_assert_msg(fabs(E[k] - brute) <= 1e-8 * fabs(brute) + 1e-13, "k=%d: %.12g vs %.12g", k,
                  E[k], brute);
    frond_rbf_destroy(&rk);
  }
  frond_rbf_destroy(&r);
  free(xy); free(f);
}
END_TEST

START_TEST(solvers_agree)
{
  frond_index n = 60, m = 50;
  double *xy = test_random_sites(n, 13), *f = values_of(n, xy, smooth), *q = test_random_sites(m, 2);
  double a[50], b[50], c[50];
  frond_rbf *lu = fit_kernel(frond_kernel_gaussian, n, xy, f, frond_solver_lu);
  frond_rbf *ts = fit_kernel(frond_kernel_gaussian, n, xy, f, frond_solver_tsvd);
  frond_rbf *ch = fit_kernel(frond_kernel_gaussian, n, xy, f, frond_solver_cholesky);
  frond_rbf_eval(lu, m, q, a, NULL, NULL);
  frond_rbf_eval(ts, m, q, b, NULL, NULL);
  frond_rbf_eval(ch, m, q, c, NULL, NULL);
  for (int i = 0; i < m; i++) {
    ck_assert_double_eq_tol(a[i], b[i], 1e-8);
    ck_assert_double_eq_tol(a[i], c[i], 1e-8);
  }
  ck_assert_int_eq(frond_rbf_rank(ts), n);
  frond_rbf_destroy(&lu); frond_rbf_destroy(&ts); frond_rbf_destroy(&ch);
  free(xy); free(f); free(q);
}
END_TEST

/* ldlt against lu for every kernel at its default degree, on enough sites
 * for several blocks of generated rows: the same values at queries, the
 * same leave-one-out errors; the definite saddles factored in packed
 * storage.  An overflowing c is named as the dense assembly names it. */
START_TEST(ldlt_agrees_with_lu)
{
  const frond_kernel *k = frond_kernel_at(_i);
  frond_index n = 300, m = 40;
  double *xy = test_random_sites(n, 23), *f = values_of(n, xy, smooth), *q = test_random_sites(m, 4);
  double a[40], b[40], *ea = malloc(sizeof(double) * n), *eb = malloc(sizeof(double) * n);
  frond_rbf *lu = NULL, *ld = NULL;
  for (int which = 0; which < 2; which++) {
    frond_rbf **r = which ? &ld : &lu;
    ck_assert_int_eq(frond_rbf_create(r, k, NULL), FROND_OK);
    if (k->uses_c) /* five times the sites of kernel_c's: narrower */
      ck_assert_int_eq(frond_rbf_set_c(*r, kernel_c(k) * (k->compact ? 1 : 0.45)), FROND_OK);
    ck_assert_int_eq(frond_rbf_set_solver(*r, which ? frond_solver_ldlt : frond_solver_lu),
                     FROND_OK);
    ck_assert_msg(frond_rbf_fit(*r, n, xy, 1, f) >= 0, "%s: %s", k->name,
                  frond_rbf_last_message(*r));
  }
  ck_assert_int_eq(frond_rbf_eval(lu, m, q, a, NULL, NULL), FROND_OK);
  ck_assert_int_eq(frond_rbf_eval(ld, m, q, b, NULL, NULL), FROND_OK);
  frond_factor_info info;
  frond_rbf_factor_info(lu, &info);
  double tol = 1e3 * 2.2e-16 / info.rcond, fmax_ = 0;
  for (frond_index i = 0; i < n; i++) fmax_ = fmax(fmax_, fabs(f[i]));
  for (int i = 0; i < m; i++)
    ck_assert_msg(fabs(a[i] - b[i]) <= tol * fmax_ + 1e-12, "%s: query %d: lu %.17g ldlt %.17g",
                  k->name, i, a[i], b[i]);
  ck_assert_int_eq(frond_rbf_loo_errors(lu, ea), FROND_OK);
  ck_assert_int_eq(frond_rbf_loo_errors(ld, eb), FROND_OK);
  for (frond_index i = 0; i < n; i++)
    ck_assert_msg(fabs(ea[i] - eb[i]) <= 10 * tol * fmax_ + 1e-12, "%s: loo %d: %g vs %g",
                  k->name, (int)i, ea[i], eb[i]);
  frond_rbf_factor_info(ld, &info);
  if (!k->compact && frond_rbf_degree(ld) >= k->min_degree)
    ck_assert_msg(strstr(info.method, "packed"), "%s: %s", k->name, info.method);
  frond_rbf_destroy(&lu);
  frond_rbf_destroy(&ld);
  if (k->uses_c && !k->compact) {
    frond_rbf *r = NULL;
    ck_assert_int_eq(frond_rbf_create(&r, k, NULL), FROND_OK);
    ck_assert_int_eq(frond_rbf_set_c(r, 1e200), FROND_OK);
    ck_assert_int_eq(frond_rbf_set_solver(r, frond_solver_ldlt), FROND_OK);
    frond_status st = frond_rbf_fit(r, n, xy, 1, f);
    if (st < 0)
      ck_assert_msg(strstr(frond_rbf_last_message(r), "non-finite matrix entry") ||
                        strstr(frond_rbf_last_message(r), "singular"),
                    "%s: %s", k->name, frond_rbf_last_message(r));
    frond_rbf_destroy(&r);
  }
  free(xy), free(f), free(q), free(ea), free(eb);
}
END_TEST

/* A fit that TSVD truncates (MQ, c = 1.5 on 60 sites: rank about 52 of 61)
 * no longer interpolates, and a_k / (M^+)_kk is no refit's error: the LOO
 * errors are those of refits without each site, at the same c and solver.
 * Two value sets at once; over 300 sites a truncated fit refuses. */
START_TEST(loo_errors_under_truncation)
{
  frond_index n = 60;
  double *xy = test_random_sites(n, 18), f[120], E[120], sub[118], fs[118], s[2];
  for (int i = 0; i < n; i++) {
    f[i] = smooth(xy[2 * i], xy[2 * i + 1]);
    f[n + i] = 1e3 * xy[2 * i] * xy[2 * i] - 2e3 * xy[2 * i + 1];
  }
  frond_rbf *r = NULL;
  frond_rbf_create(&r, frond_kernel_mq, NULL);
  frond_rbf_set_c(r, 1.5);
  frond_rbf_set_solver(r, frond_solver_tsvd);
  ck_assert_int_ge(frond_rbf_fit(r, n, xy, 2, f), 0);
  ck_assert_int_lt(frond_rbf_rank(r), n + 1);
  ck_assert_int_eq(frond_rbf_loo_errors(r, E), FROND_OK);
  double worst = 0, scale = 0;
  for (int k = 0; k < n; k++) {
    int m = 0;
    for (int i = 0; i < n; i++)
      if (i != k) {
        sub[2 * m] = xy[2 * i];
        sub[2 * m + 1] = xy[2 * i + 1];
        fs[m] = f[i];
        fs[(n - 1) + m++] = f[n + i];
      }
    frond_rbf *rk = NULL;
    frond_rbf_create(&rk, frond_kernel_mq, NULL);
    frond_rbf_set_c(rk, 1.5);
    frond_rbf_set_solver(rk, frond_solver_tsvd);
    ck_assert_int_ge(frond_rbf_fit(rk, m, sub, 2, fs), 0);
    frond_rbf_eval(rk, 1, xy + 2 * k, s, NULL, NULL);
    for (int v = 0; v < 2; v++) {
      double brute = f[v * n + k] - s[v];
      worst = fmax(worst, fabs(E[v * n + k] - brute));
      scale = fmax(scale, fabs(brute));
    }
    frond_rbf_destroy(&rk);
  }
  /* a truncated solution moves by about eps / tsvd.tol under rounding: the refits here and
   * in the library see the same system in different frames (they differed by 3e-4 to 2e-3
   * of the largest error across builds; Rippa's formula was off by 12%) */
  ck_assert_msg(worst <= 1e-2 * scale, "LOO errors off refits by %g (largest %g)", worst, scale);
  frond_rbf_destroy(&r);
  free(xy);
  /* beyond 300 sites: a clear refusal */
  frond_index big = 320;
  double *bxy = test_random_sites(big, 19), *bf = values_of(big, bxy, smooth);
  double *bE = malloc(sizeof(double) * (size_t)big);
  frond_rbf_create(&r, frond_kernel_mq, NULL);
  frond_rbf_set_c(r, 3.0);
  frond_rbf_set_solver(r, frond_solver_tsvd);
  ck_assert_int_ge(frond_rbf_fit(r, big, bxy, 1, bf), 0);
  if (frond_rbf_rank(r) < big + 1) {
    ck_assert_int_eq(frond_rbf_loo_errors(r, bE), FROND_ERR_UNSUPPORTED);
    ck_assert_ptr_nonnull(strstr(frond_rbf_last_message(r), "truncated"));
  }
  frond_rbf_destroy(&r);
  free(bxy), free(bf), free(bE);
}
END_TEST

START_TEST(threads_setting)
{
  frond_index n = 300;
  double *xy = test_random_sites(n, 61), *f = values_of(n, xy, smooth), *q = test_random_sites(2000, 62);
  double *a = malloc(sizeof(double) * 2000), *b = malloc(sizeof(double) * 2000);
  frond_rbf *one = NULL, *dflt = NULL;
  for (int k = 0; k < 2; k++) {
    frond_rbf **r = k ? &dflt : &one;
    ck_assert_int_eq(frond_rbf_create(r, frond_kernel_mq, NULL), FROND_OK);
    ck_assert_int_eq(frond_rbf_set_c(*r, 0.2), FROND_OK);
    ck_assert_int_eq(frond_rbf_set_solver(*r, frond_solver_lu), FROND_OK);
  }
  ck_assert_int_eq(frond_rbf_set_threads(one, -1), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_rbf_set_option(one, "threads", "x"), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_rbf_set_option(one, "threads", "1"), FROND_OK);
  ck_assert_int_ge(frond_rbf_fit(one, n, xy, 1, f), 0);
  ck_assert_int_ge(frond_rbf_fit(dflt, n, xy, 1, f), 0);
  ck_assert_int_eq(frond_rbf_eval(one, 2000, q, a, NULL, NULL), FROND_OK);
  ck_assert_int_eq(frond_rbf_eval(dflt, 2000, q, b, NULL, NULL), FROND_OK);
  ck_assert(!memcmp(a, b, sizeof(double) * 2000));
  frond_rbf_destroy(&one);
  frond_rbf_destroy(&dflt);
  free(xy), free(f), free(q), free(a), free(b);
}
END_TEST

/* Far from the sites a growing kernel's sum cancels down to rounding: such
 * queries give NaN and FROND_WARN_FAR_FIELD (MQ printed -3.6e9 at
 * (1e20, 1e20)); near and inside the sites nothing changes, and a decaying
 * kernel is never flagged. */
START_TEST(far_field_is_flagged)
{
  frond_index n = 100;
  double *xy = test_random_sites(n, 71), *f = values_of(n, xy, smooth);
  double q[8] = {0.5, 0.5, 3, -2, 1e20, 1e20, -1e30, 2}, v[4], g[8];
  frond_rbf *r = NULL;
  frond_rbf_create(&r, frond_kernel_mq, NULL);
  frond_rbf_set_c(r, 0.2);
  frond_rbf_set_solver(r, frond_solver_lu);
  ck_assert_int_ge(frond_rbf_fit(r, n, xy, 1, f), 0);
  ck_assert_int_eq(frond_rbf_eval(r, 2, q, v, g, NULL), FROND_OK);
  ck_assert(isfinite(v[0]) && isfinite(v[1]) && isfinite(g[2]));
  ck_assert_int_eq(frond_rbf_eval(r, 4, q, v, g, NULL), FROND_WARN_FAR_FIELD);
  ck_assert(isfinite(v[0]) && isfinite(v[1]) && isnan(v[2]) && isnan(v[3]) && isnan(g[5]));
  frond_rbf_destroy(&r);
  frond_rbf_create(&r, frond_kernel_gaussian, NULL);
  frond_rbf_set_c(r, 0.3);
  frond_rbf_set_solver(r, frond_solver_lu);
  ck_assert_int_ge(frond_rbf_fit(r, n, xy, 1, f), 0);
  ck_assert_int_eq(frond_rbf_eval(r, 4, q, v, NULL, NULL), FROND_OK);
  ck_assert(fabs(v[2]) < 1e-12); /* a decaying kernel's sum vanishes far away */
  frond_rbf_destroy(&r);
  free(xy), free(f);
}
END_TEST

/* The far-field mask spares the sites' own radius: an 8-site phs5 fit with
 * rcond 2e-12, which reports no warning, once gave NaN (and
 * FROND_WARN_FAR_FIELD) at half of its own sites (the fuzzer's find,
 * fuzz_interp). */
START_TEST(far_field_spares_the_sites)
{
  double xy[16] = {0.0006256103515625, 0, 0, 0, 0.0038909912109375, 0.375,
                   0.843536376953125, 0.8432464599609375, 0.87249755859375, 0.7328948974609375,
                   0.059967041015625, 0.9742889404296875, 0.070587158203125, 0.5369415283203125,
                   0.002716064453125, 0};
  double f[8] = {-2, -0.796875, 0.375, 0.53125, -0.5, 0.53125, 0.53125, 0.53125}, v[8];
  frond_rbf *r = NULL;
  frond_rbf_create(&r, frond_kernel_by_name("phs5"), NULL);
  frond_rbf_set_degree(r, 2);
  ck_assert_int_eq(frond_rbf_fit(r, 8, xy, 1, f), FROND_OK);
  ck_assert_int_eq(frond_rbf_eval(r, 8, xy, v, NULL, NULL), FROND_OK);
  /* interpolation to the fit's condition */
  double tol = 64 * 8 * DBL_EPSILON / frond_rbf_rcond(r);
  for (int i = 0; i < 8; i++)
    ck_assert_msg(fabs(v[i] - f[i]) <= tol * 2, "site %d: %g, data %g", i, v[i], f[i]);
  frond_rbf_destroy(&r);
}
END_TEST

START_TEST(cholesky_rejects_indefinite_system)
{
  double *xy = test_random_sites(20, 1), f[20] = {0};
  frond_rbf *r = NULL;
  frond_rbf_create(&r, frond_kernel_mq, NULL);
  frond_rbf_set_c(r, 0.3);
  frond_rbf_set_solver(r, frond_solver_cholesky);
  ck_assert_int_eq(frond_rbf_fit(r, 20, xy, 1, f), FROND_ERR_NOT_POSDEF);
  ck_assert_ptr_nonnull(strstr(frond_rbf_last_message(r), "positive definite"));
  frond_rbf_destroy(&r);
  free(xy);
}
END_TEST

START_TEST(duplicates_and_collinear_rejected)
{
  double xy[8] = {0, 0, 1, 0, 0, 0, 0.5, 0.5}, f[4] = {1, 2, 3, 4};
  frond_rbf *r = NULL;
  frond_rbf_create(&r, frond_kernel_tps, NULL);
  ck_assert_int_eq(frond_rbf_fit(r, 4, xy, 1, f), FROND_ERR_DUPLICATE);
  ck_assert_ptr_nonnull(strstr(frond_rbf_last_message(r), "coincide"));
  double line[10] = {0, 0, 1, 1, 2, 2, 3, 3, 4, 4}, g[5] = {1, 2, 3, 4, 5};
  ck_assert_int_eq(frond_rbf_fit(r, 5, line, 1, g), FROND_ERR_NOT_UNISOLVENT);
  ck_assert_ptr_nonnull(strstr(frond_rbf_last_message(r), "collinear"));
  double two[4] = {0, 0, 1, 0};
  ck_assert_int_eq(frond_rbf_fit(r, 2, two, 1, g), FROND_ERR_NOT_UNISOLVENT);
  double s;
  ck_assert_int_eq(frond_rbf_eval(r, 1, two, &s, NULL, NULL), FROND_ERR_STATE);
  frond_rbf_destroy(&r);
}
END_TEST

START_TEST(options_layer)
{
  frond_rbf *r = NULL;
  frond_rbf_create(&r, NULL, NULL);
  ck_assert_ptr_eq(frond_rbf_kernel(r), frond_kernel_mq);
  ck_assert_int_eq(frond_rbf_set_option(r, "kernel", "imq"), FROND_OK);
  ck_assert_ptr_eq(frond_rbf_kernel(r), frond_kernel_imq);
  ck_assert_int_eq(frond_rbf_set_option(r, "kernel", "nope"), FROND_ERR_UNKNOWN_NAME);
  ck_assert_int_eq(frond_rbf_set_option(r, "shape", "hardy"), FROND_OK);
  ck_assert_int_eq(frond_rbf_set_option(r, "shape", "0.25"), FROND_OK);
  ck_assert_int_eq(frond_rbf_set_option(r, "shape", "-1"), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_rbf_set_option(r, "shape", "zzz"), FROND_ERR_UNKNOWN_NAME);
  ck_assert_int_eq(frond_rbf_set_option(r, "degree", "7"), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_rbf_set_option(r, "degree", "6"), FROND_OK);
  ck_assert_int_eq(frond_rbf_set_option(r, "degree", "x"), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_rbf_set_option(r, "degree", "1"), FROND_OK);
  ck_assert_int_eq(frond_rbf_set_option(r, "solver", "lu"), FROND_OK);
  ck_assert_int_eq(frond_rbf_set_option(r, "solver", "bogus"), FROND_ERR_UNKNOWN_NAME);
  ck_assert_int_eq(frond_rbf_set_option(r, "tsvd.tol", "1e-12"), FROND_OK);
  ck_assert_int_eq(frond_rbf_set_option(r, "tsvd.tol", "2"), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_rbf_set_option(r, "rippa.norm", "l2"), FROND_OK);
  ck_assert_int_eq(frond_rbf_set_option(r, "rippa.norm", "l3"), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_rbf_set_option(r, "rippa.scan", "2"), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_rbf_set_option(r, "density.sites", "40"), FROND_OK);
  ck_assert_int_eq(frond_rbf_set_option(r, "density.sites", "0"), FROND_ERR_INVALID);
  /* solver options pass through; one for another back end is refused at fit */
  ck_assert_int_eq(frond_rbf_set_option(r, "ordering", "metis"), FROND_OK);
  ck_assert_int_eq(frond_rbf_set_option(r, "ordering", "best"), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_rbf_set_option(r, "petsc.rtol", "1e-9"), FROND_OK);
  ck_assert_int_eq(frond_rbf_set_option(r, "petsc.prefix", "-x"), FROND_ERR_INVALID);
  double xy[8] = {0, 0, 1, 0, 0, 1, 1, 1}, f[4] = {1, 2, 3, 4};
  ck_assert_int_eq(frond_rbf_fit(r, 4, xy, 1, f), FROND_ERR_INVALID);
  ck_assert_ptr_nonnull(strstr(frond_rbf_last_message(r), "ordering"));
  ck_assert_int_eq(frond_rbf_set_option(r, "no.such.key", "1"), FROND_ERR_UNKNOWN_NAME);
  ck_assert_ptr_nonnull(strstr(frond_rbf_last_message(r), "no.such.key"));
  frond_rbf_destroy(&r);
  frond_rbf_destroy(&r);
  frond_rbf_destroy(NULL);
}
END_TEST

START_TEST(ill_conditioned_warns_and_stays_finite)
{
  frond_index n = 80;
  double *xy = test_random_sites(n, 17), *f = values_of(n, xy, smooth), v[80];
  frond_rbf *r = NULL;
  frond_rbf_create(&r, frond_kernel_mq, NULL);
  frond_rbf_set_c(r, 2.0); /* too flat: rcond ~ 1e-18, truncated to rank ~ 44 */
  frond_status st = frond_rbf_fit(r, n, xy, 1, f);
  ck_assert_msg(st > 0, "expected a warning, got %d", st);
  ck_assert_ptr_nonnull(strstr(frond_rbf_last_message(r), "rcond"));
  ck_assert_int_lt(frond_rbf_rank(r), n + 1);
  frond_rbf_eval(r, n, xy, v, NULL, NULL);
  for (int i = 0; i < n; i++) {
    ck_assert(isfinite(v[i]));
    ck_assert_double_eq_tol(v[i], f[i], 1e-4);
  }
  frond_rbf_destroy(&r);
  free(xy); free(f);
}
END_TEST

START_TEST(far_from_origin)
{
  /* the same data shifted by 1e4: values and gradients agree with the unshifted fit */
  frond_index n = 50, m = 20;
  double *xy = test_random_sites(n, 41), *q = test_random_sites(m, 42), f[50];
  double xs[100], qs[40], v0[20], v1[20], g0[40], g1[40];
  for (int i = 0; i < n; i++) {
    f[i] = smooth(xy[2 * i], xy[2 * i + 1]);
    xs[2 * i] = xy[2 * i] + 1e4;
    xs[2 * i + 1] = xy[2 * i + 1] - 3e4;
  }
  for (int i = 0; i < m; i++) {
    qs[2 * i] = q[2 * i] + 1e4;
    qs[2 * i + 1] = q[2 * i + 1] - 3e4;
  }
  frond_rbf *a = fit_kernel(frond_kernel_mq, n, xy, f, frond_solver_lu);
  frond_rbf *b = fit_kernel(frond_kernel_mq, n, xs, f, frond_solver_lu);
  frond_rbf_eval(a, m, q, v0, g0, NULL);
  frond_rbf_eval(b, m, qs, v1, g1, NULL);
  for (int i = 0; i < m; i++) {
    ck_assert_double_eq_tol(v0[i], v1[i], 1e-7);
    ck_assert_double_eq_tol(g0[2 * i], g1[2 * i], 1e-5);
    ck_assert_double_eq_tol(g0[2 * i + 1], g1[2 * i + 1], 1e-5);
  }
  frond_rbf_destroy(&a); frond_rbf_destroy(&b);
  free(xy); free(q);
}
END_TEST

/* The fit does not depend on the units: sites and queries scaled by s from
 * 1e-150 to 1e50, with every default (Rippa's c included), give the
 * unscaled values, gradients scaled by 1/s and Laplacians by 1/s^2; values
 * scaled by 1e300 give scaled results.  Before the fit worked in a
 * normalized frame, the max error went from 2.9e-5 at unit scale to 3.9e-3
 * at 1e-6 and 0.11 at 1e-12. */
START_TEST(invariant_to_units)
{
  static const double scales[] = {1e-150, 1e-12, 1e-6, 1e6, 1e50};
  static const frond_kernel *const *kernels[] = {&frond_kernel_mq, &frond_kernel_phs3,
                                                 &frond_kernel_tps, &frond_kernel_gaussian};
  const frond_kernel *k = *kernels[_i];
  frond_index n = 150, m = 60;
  double *xy = test_random_sites(n, 91), *q = test_random_sites(m, 92);
  double *f = values_of(n, xy, smooth);
  double xs[300], qs[120], v0[60], g0[120], l0[60], v1[60], g1[120], l1[60], fb[150];
  frond_rbf *a = NULL;
  ck_assert_int_eq(frond_rbf_create(&a, k, NULL), FROND_OK);
  if (k == frond_kernel_gaussian) frond_rbf_set_c(a, 0.3); /* Rippa's flat end is noise */
  ck_assert_int_ge(frond_rbf_fit(a, n, xy, 1, f), 0);
  ck_assert_int_eq(frond_rbf_eval(a, m, q, v0, g0, l0), FROND_OK);
  double vmax = 0, gmax = 0, lmax = 0;
  for (int i = 0; i < m; i++) {
    vmax = fmax(vmax, fabs(v0[i]));
    gmax = fmax(gmax, fmax(fabs(g0[2 * i]), fabs(g0[2 * i + 1])));
    lmax = fmax(lmax, fabs(l0[i]));
  }
  for (size_t si = 0; si < sizeof scales / sizeof scales[0]; si++) {
    double sc = scales[si];
    for (int i = 0; i < 2 * n; i++) xs[i] = sc * xy[i];
    for (int i = 0; i < 2 * m; i++) qs[i] = sc * q[i];
    /* Every default: Rippa's cost curve is jagged at rounding level where
     * truncation changes the rank (it agrees between scales to 1e-3 there),
     * so its minimum may move between neighbouring jags; the fit stays as
     * good.  Then c fixed at the unscaled choice times s: the same function. */
    for (int fixed = 0; fixed < 2; fixed++) {
      frond_rbf *b = NULL;
      frond_rbf_create(&b, k, NULL);
      if (k == frond_kernel_gaussian || fixed) frond_rbf_set_c(b, frond_rbf_c(a) * sc);
      ck_assert_int_ge(frond_rbf_fit(b, n, xs, 1, f), 0);
      if (k->uses_c) ck_assert_double_eq_tol(frond_rbf_c(b) / sc, frond_rbf_c(a), 0.1 * frond_rbf_c(a));
      ck_assert_int_eq(frond_rbf_eval(b, m, qs, v1, g1, l1), FROND_OK);
      double tol = fixed || !k->uses_c || k == frond_kernel_gaussian ? 1 : 100;
      for (int i = 0; i < m; i++) {
        REQUIRE(fabs(v1[i] - v0[i]) <= tol * 1e-6 * vmax);
        REQUIRE(fabs(g1[2 * i] * sc - g0[2 * i]) <= tol * 1e-5 * gmax);
        REQUIRE(fabs(g1[2 * i + 1] * sc - g0[2 * i + 1]) <= tol * 1e-5 * gmax);
        REQUIRE(fabs(l1[i] * sc * sc - l0[i]) <= tol * 1e-4 * lmax);
      }
      frond_rbf_destroy(&b);
    }
  }
  /* values near the top of the double range */
  for (int i = 0; i < n; i++) fb[i] = 1e300 * f[i];
  frond_rbf *c = NULL;
  frond_rbf_create(&c, k, NULL);
  if (k->uses_c) frond_rbf_set_c(c, frond_rbf_c(a));
  ck_assert_int_ge(frond_rbf_fit(c, n, xy, 1, fb), 0);
  ck_assert_int_eq(frond_rbf_eval(c, m, q, v1, g1, NULL), FROND_OK);
  for (int i = 0; i < m; i++) {
    REQUIRE(isfinite(v1[i]) && fabs(v1[i] / 1e300 - v0[i]) <= 1e-6 * vmax);
    REQUIRE(fabs(g1[2 * i] / 1e300 - g0[2 * i]) <= 1e-5 * gmax);
  }
  /* the coefficients are those of the normalized frame it reports */
  double cx, cy, scale, fscale, fmaxabs = 0;
  for (int i = 0; i < n; i++) fmaxabs = fmax(fmaxabs, fabs(fb[i]));
  frond_rbf_frame(c, &cx, &cy, &scale, &fscale);
  ck_assert_double_eq(fscale, fmaxabs);
  double b4[4];
  frond_bbox_test(n, xy, b4);
  ck_assert_double_eq_tol(cx, 0.5 * (b4[0] + b4[1]), 1e-15);
  ck_assert_double_eq_tol(scale, 0.5 * fmax(b4[1] - b4[0], b4[3] - b4[2]), 1e-15);
  frond_rbf_destroy(&c);
  frond_rbf_destroy(&a);
  free(xy);
  free(q);
  free(f);
}
END_TEST

/* A c that is a number but no usable length (subnormal) is refused as
 * such, through the string layer and the setter. */
START_TEST(subnormal_c_refused)
{
  frond_rbf_settings set;
  frond_rbf_settings_default(&set);
  frond_error err;
  ck_assert_int_eq(frond_rbf_settings_set(&set, "shape", "1e-320", &err), FROND_ERR_RANGE);
  ck_assert_ptr_nonnull(strstr(err.message, "positive normal double"));
  ck_assert_int_eq(frond_rbf_settings_set(&set, "c", "1e-320", &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_rbf_settings_set(&set, "shape", "1e-3", &err), FROND_OK);
  frond_rbf *r = NULL;
  ck_assert_int_eq(frond_rbf_create(&r, frond_kernel_mq, NULL), FROND_OK);
  ck_assert_int_eq(frond_rbf_set_c(r, 1e-320), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_rbf_set_c(r, 2.5e-308), FROND_OK);
  frond_rbf_destroy(&r);
}
END_TEST

START_TEST(blocked_eval_matches_pointwise)
{
  /* more queries than one block holds, against one-at-a-time evaluation */
  frond_index n = 700, m = 2100;
  double *xy = test_random_sites(n, 61), *f = values_of(n, xy, smooth), *q = test_random_sites(m, 62);
  double *v = malloc(sizeof(double) * m), *g = malloc(sizeof(double) * 2 * m);
  frond_rbf *r = NULL;
  frond_rbf_create(&r, frond_kernel_phs3, NULL);
  ck_assert_int_ge(frond_rbf_fit(r, n, xy, 1, f), 0);
  frond_rbf_eval(r, m, q, v, g, NULL);
  for (frond_index i = 0; i < m; i += 97) {
    double s, gs[2];
    frond_rbf_eval(r, 1, q + 2 * i, &s, gs, NULL);
    ck_assert_double_eq_tol(s, v[i], 1e-12);
    ck_assert_double_eq_tol(gs[0], g[2 * i], 1e-10);
  }
  frond_rbf_destroy(&r);
  free(xy); free(f); free(q); free(v); free(g);
}
END_TEST

START_TEST(rippa_default_fit_is_accurate)
{
  /* the default interpolant (MQ, Rippa's c, TSVD) on Franke's function */
  frond_index n = 100, m = 400;
  double *xy = test_random_sites(n, 71), *q = test_random_sites(m, 72), f[100], v[400];
  for (int i = 0; i < n; i++) f[i] = test_function(1, xy[2 * i], xy[2 * i + 1]);
  frond_rbf *r = NULL;
  frond_rbf_create(&r, NULL, NULL);
  frond_status st = frond_rbf_fit(r, n, xy, 1, f);
  ck_assert_msg(st >= 0, "%s", frond_rbf_last_message(r));
  ck_assert_ptr_nonnull(frond_rbf_shape_result(r));
  ck_assert(frond_rbf_c(r) > 0);
  frond_rbf_eval(r, m, q, v, NULL, NULL);
  double err2 = 0;
  for (int i = 0; i < m; i++) err2 += pow(v[i] - test_function(1, q[2 * i], q[2 * i + 1]), 2);
  ck_assert_msg(sqrt(err2 / m) < 1e-2, "rms %g", sqrt(err2 / m));
  frond_rbf_destroy(&r);
  free(xy); free(q);
}
END_TEST

START_TEST(warnings_carry_a_message)
{
  /* collinear sites, degree 0: Rippa's cost keeps falling towards flat c */
  double xy[8] = {0, 0, 1, 1, 2, 2, 3, 3}, f[4] = {1, 2, 3, 4};
  frond_rbf *r = NULL;
  frond_rbf_create(&r, frond_kernel_mq, NULL);
  frond_status st = frond_rbf_fit(r, 4, xy, 1, f);
  ck_assert_int_gt(st, 0);
  ck_assert_ptr_nonnull(strstr(frond_rbf_last_message(r), "end of the search interval"));
  frond_rbf_destroy(&r);
  /* lu on a system singular to working precision fails instead of guessing */
  double *sites = test_random_sites(30, 23), g[30];
  for (int i = 0; i < 30; i++) g[i] = smooth(sites[2 * i], sites[2 * i + 1]);
  frond_rbf_create(&r, frond_kernel_gaussian, NULL);
  frond_rbf_set_solver(r, frond_solver_lu);
  frond_rbf_set_c(r, 5.0);
  ck_assert_int_eq(frond_rbf_fit(r, 30, sites, 1, g), FROND_ERR_SINGULAR);
  ck_assert_ptr_nonnull(strstr(frond_rbf_last_message(r), "tsvd"));
  frond_rbf_set_solver(r, frond_solver_tsvd);
  ck_assert_int_gt(frond_rbf_fit(r, 30, sites, 1, g), 0);
  frond_rbf_destroy(&r);
  free(sites);
}
END_TEST

static Suite *suite(void)
{
  Suite *s = suite_create("rbf");
  TCase *t = tcase_create("rbf");
  tcase_set_timeout(t, 120);
  tcase_add_loop_test(t, exact_at_sites, 0, NK);
  tcase_add_loop_test(t, reproduces_polynomials, 0, 6);
  tcase_add_loop_test(t, gradient_matches_fd, 0, NK);
  tcase_add_loop_test(t, laplacian_matches_fd, 0, NK);
  tcase_add_test(t, several_value_sets_share_a_fit);
  tcase_add_loop_test(t, loo_errors_match_refits, 0, 3);
  tcase_add_test(t, loo_errors_under_truncation);
  tcase_add_test(t, threads_setting);
  tcase_add_test(t, far_field_is_flagged);
  tcase_add_test(t, far_field_spares_the_sites);
  tcase_add_test(t, solvers_agree);
  tcase_add_test(t, cholesky_rejects_indefinite_system);
  tcase_add_test(t, duplicates_and_collinear_rejected);
  tcase_add_test(t, options_layer);
  tcase_add_test(t, ill_conditioned_warns_and_stays_finite);
  tcase_add_test(t, far_from_origin);
  tcase_add_test(t, blocked_eval_matches_pointwise);
  tcase_add_test(t, subnormal_c_refused);
  tcase_add_loop_test(t, ldlt_agrees_with_lu, 0, NK);
  tcase_add_loop_test(t, invariant_to_units, 0, 4);
  tcase_add_test(t, rippa_default_fit_is_accurate);
  tcase_add_test(t, warnings_carry_a_message);
  suite_add_tcase(s, t);
  return s;
}

int main(void) { return test_run_suite(suite()); }
