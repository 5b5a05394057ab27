/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Shape-parameter strategies: Franke's and Hardy's c on sets with known
 * answers and against brute force; Rippa's cost against refits and a grid. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static frond_shape_problem geometry(frond_index n, const double *xy)
{
  frond_shape_problem p;
  frond_shape_problem_init(&p);
  p.n = n;
  p.xy = xy;
  return p;
}

START_TEST(franke_unit_square)
{
  double xy[8] = {0, 0, 1, 0, 0, 1, 1, 1};
  frond_shape_problem p = geometry(4, xy);
  frond_shape_result r;
  ck_assert_int_eq(frond_shape_choose(frond_shape_franke, &p, &r, NULL), FROND_OK);
  ck_assert_double_eq_tol(r.c, 1.25 * sqrt(2.0) / 2.0, 1e-14);
}
END_TEST

START_TEST(enclosing_circle_of_a_circle)
{
  /* 50 points on a circle of radius 2 about (3, -1) and 200 inside */
  double xy[500];
  unsigned long long s = 5;
  for (int i = 0; i < 250; i++) {
    double t = 2 * M_PI * test_uniform(&s), rad = i < 50 ? 2.0 : 1.9 * sqrt(test_uniform(&s));
    xy[2 * i] = 3 + rad * cos(t);
    xy[2 * i + 1] = -1 + rad * sin(t);
  }
  double cx, cy, r;
  ck_assert_int_eq(frond_min_enclosing_circle(250, xy, &cx, &cy, &r, NULL), FROND_OK);
  ck_assert_double_eq_tol(r, 2.0, 1e-10);
  ck_assert_double_eq_tol(cx, 3.0, 1e-9);
  ck_assert_double_eq_tol(cy, -1.0, 1e-9);
}
END_TEST

/* O(n^4) reference: the smallest circle on two or three points enclosing all */
static double brute_radius(int n, const double *p)
{
  double best = INFINITY;
  for (int i = 0; i < n; i++)
    for (int j = i + 1; j < n; j++) {
      for (int k = j; k < n; k++) {
        double cx, cy, r;
        if (k == j) {
          cx = 0.5 * (p[2 * i] + p[2 * j]);
          cy = 0.5 * (p[2 * i + 1] + p[2 * j + 1]);
        } else {
          double ax = p[2 * i], ay = p[2 * i + 1], bx = p[2 * j] - ax, by = p[2 * j + 1] - ay;
          double qx = p[2 * k] - ax, qy = p[2 * k + 1] - ay, d = 2 * (bx * qy - by * qx);
          if (fabs(d) < 1e-12) continue;
          double b2 = bx * bx + by * by, q2 = qx * qx + qy * qy;
          cx = ax + (qy * b2 - by * q2) / d;
          cy = ay + (bx * q2 - qx * b2) / d;
        }
        r = hypot(p[2 * i] - cx, p[2 * i + 1] - cy);
        if (r >= best) continue;
        int ok = 1;
        for (int t = 0; t < n && ok; t++) ok = hypot(p[2 * t] - cx, p[2 * t + 1] - cy) <= r * (1 + 1e-10);
        if (ok) best = r;
      }
    }
  return best;
}

START_TEST(enclosing_circle_brute_force)
{
  for (int trial = 0; trial < 20; trial++) {
    int n = 3 + trial;
    double *xy = test_random_sites(n, 100 + trial), cx, cy, r;
    ck_assert_int_eq(frond_min_enclosing_circle(n, xy, &cx, &cy, &r, NULL), FROND_OK);
    ck_assert_double_eq_tol(r, brute_radius(n, xy), 1e-10);
    for (int i = 0; i < n; i++) ck_assert(hypot(xy[2 * i] - cx, xy[2 * i + 1] - cy) <= r * (1 + 1e-9));
    free(xy);
  }
}
END_TEST

START_TEST(enclosing_circle_degenerate)
{
  double line[10] = {0, 0, 1, 1, 2, 2, 3, 3, 4, 4}, cx, cy, r;
  ck_assert_int_eq(frond_min_enclosing_circle(5, line, &cx, &cy, &r, NULL), FROND_OK);
  ck_assert_double_eq_tol(r, 2 * sqrt(2.0), 1e-12);
  ck_assert_double_eq_tol(cx, 2, 1e-12);
  double one[2] = {7, 8};
  ck_assert_int_eq(frond_min_enclosing_circle(1, one, &cx, &cy, &r, NULL), FROND_OK);
  ck_assert_double_eq(r, 0);
  ck_assert_int_eq(frond_min_enclosing_circle(0, one, &cx, &cy, &r, NULL), FROND_ERR_INVALID);
}
END_TEST

START_TEST(hardy_grid)
{
  double xy[18];
  for (int i = 0; i < 9; i++) {
    xy[2 * i] = i % 3;
    xy[2 * i + 1] = i / 3;
  }
  frond_shape_problem p = geometry(9, xy);
  frond_shape_result r;
  ck_assert_int_eq(frond_shape_choose(frond_shape_hardy, &p, &r, NULL), FROND_OK);
  ck_assert_double_eq_tol(r.c, 0.815, 1e-14);
}
END_TEST

START_TEST(nearest_distance_brute_force)
{
  /* clustered and uniform sets, and a collinear one */
  for (int trial = 0; trial < 3; trial++) {
    int n = 500;
    double *xy = test_random_sites(n, 7 + trial);
    for (int i = 0; i < n; i++) {
      if (trial == 1 && i < 250) { xy[2 * i] *= 0.01; xy[2 * i + 1] *= 0.01; }
      if (trial == 2) xy[2 * i + 1] = 2 * xy[2 * i];
    }
    double sum = 0, mean;
    for (int i = 0; i < n; i++) {
      double best = INFINITY;
      for (int j = 0; j < n; j++)
        if (j != i) best = fmin(best, hypot(xy[2 * i] - xy[2 * j], xy[2 * i + 1] - xy[2 * j + 1]));
      sum += best;
    }
    ck_assert_int_eq(frond_mean_nearest_distance(n, xy, &mean, NULL), FROND_OK);
    ck_assert_double_eq_tol(mean, sum / n, 1e-14 * (sum / n));
    free(xy);
  }
}
END_TEST

START_TEST(hardy_duplicates_and_too_few)
{
  double xy[6] = {0, 0, 1, 1, 0, 0}, mean;
  frond_error err;
  ck_assert_int_eq(frond_mean_nearest_distance(3, xy, &mean, &err), FROND_ERR_DUPLICATE);
  ck_assert_ptr_nonnull(strstr(err.message, "duplicated"));
  frond_shape_problem p = geometry(1, xy);
  frond_shape_result r;
  ck_assert_int_eq(frond_shape_choose(frond_shape_hardy, &p, &r, NULL), FROND_ERR_TOO_FEW);
}
END_TEST

START_TEST(fixed_strategy)
{
  double xy[4] = {0, 0, 1, 1};
  frond_shape_problem p = geometry(2, xy);
  frond_shape_result r;
  ck_assert_int_eq(frond_shape_choose(frond_shape_fixed, &p, &r, NULL), FROND_ERR_INVALID);
  frond_rbf_settings set;
  frond_rbf_settings_default(&set);
  p.rbf = &set;
  ck_assert_int_eq(frond_shape_choose(frond_shape_fixed, &p, &r, NULL), FROND_ERR_INVALID);
  set.c = 0.5;
  ck_assert_int_eq(frond_shape_choose(frond_shape_fixed, &p, &r, NULL), FROND_OK);
  ck_assert_double_eq(r.c, 0.5);
  set.c = -2;
  ck_assert_int_eq(frond_shape_choose(frond_shape_fixed, &p, &r, NULL), FROND_ERR_INVALID);
}
END_TEST

START_TEST(registry)
{
  static const char *names[] = {"auto", "rippa", "franke", "hardy", "density", "fixed"};
  int count = 0;
  while (frond_shape_at(count)) count++;
  ck_assert_int_eq(count, 6);
  for (int i = 0; i < 6; i++) {
    const frond_shape *s = frond_shape_by_name(names[i]);
    ck_assert_ptr_nonnull(s);
    ck_assert_str_eq(s->name, names[i]);
  }
  ck_assert_ptr_null(frond_shape_by_name("ripa"));
  ck_assert_ptr_null(frond_shape_by_name(NULL));
  ck_assert_ptr_null(frond_shape_at(-1));
  ck_assert_ptr_eq(frond_shape_by_name("rippa"), frond_shape_rippa);
}
END_TEST

/* A Rippa problem on MQ with solver lu; set must outlive the problem. */
static frond_shape_problem rippa_problem(frond_index n, const double *xy, const double *f,
                                         int degree, frond_rbf_settings *set)
{
  frond_shape_problem p = geometry(n, xy);
  p.nvalues = 1;
  p.values = f;
  frond_rbf_settings_default(set);
  set->kernel = frond_kernel_mq;
  set->degree = degree;
  set->solver = frond_solver_lu;
  p.rbf = set;
  return p;
}

START_TEST(rippa_errors_match_refits)
{
  /* E_k = a_k / (A^-1)_kk against n refits without site k, well conditioned */
  static const int degrees[] = {-1, 0, 1};
  int n = 36;
  double *xy = test_random_sites(n, 3), f[36], E[36], cost;
  for (int i = 0; i < n; i++) f[i] = test_function(3, xy[2 * i], xy[2 * i + 1]);
  frond_rbf_settings set;
  frond_shape_problem p = rippa_problem(n, xy, f, degrees[_i], &set);
  ck_assert_int_eq(frond_rippa_cost(&p, 0.2, &cost, E, NULL, NULL), FROND_OK);
  double l1 = 0;
  for (int k = 0; k < n; k++) {
    double sub[72], fs[36], s;
    int m = 0;
    for (int i = 0; i < n; i++)
      if (i != k) { sub[2 * m] = xy[2 * i]; sub[2 * m + 1] = xy[2 * i + 1]; fs[m++] = f[i]; }
    frond_rbf *r = NULL;
    frond_rbf_create(&r, frond_kernel_mq, NULL);
    frond_rbf_set_c(r, 0.2);
    frond_rbf_set_degree(r, degrees[_i]);
    frond_rbf_set_solver(r, frond_solver_lu);
    ck_assert_int_ge(frond_rbf_fit(r, m, sub, 1, fs), 0);
    frond_rbf_eval(r, 1, xy + 2 * k, &s, NULL, NULL);
    ck_assert_msg(fabs(E[k] - (f[k] - s)) <= 1e-8 * fabs(f[k] - s) + 1e-14, "k %d: %.12g %.12g",
                  k, E[k], f[k] - s);
    l1 += fabs(f[k] - s);
    frond_rbf_destroy(&r);
  }
  ck_assert_double_eq_tol(cost, l1, 1e-8 * l1);
  free(xy);
}
END_TEST

START_TEST(rippa_near_grid_optimum)
{
  /* the chosen c's cost is within 1% of the best of a fine brute-force grid */
  int n = 60;
  double *xy = test_random_sites(n, 9), f[60];
  for (int i = 0; i < n; i++) f[i] = test_function(1 + _i, xy[2 * i], xy[2 * i + 1]);
  frond_rbf_settings set;
  frond_shape_problem p = rippa_problem(n, xy, f, 0, &set);
  set.solver = frond_solver_tsvd;
  double cc[200], cf[200];
  p.curve_capacity = 200;
  p.curve_c = cc;
  p.curve_cost = cf;
  frond_shape_result r;
  frond_status st = frond_shape_choose(frond_shape_rippa, &p, &r, NULL);
  ck_assert_msg(st >= 0, "rippa failed %d", st);
  ck_assert(r.curve_len >= 32);
  for (int i = 1; i < r.curve_len; i++) ck_assert(cc[i] >= cc[i - 1]);
  double c0;
  frond_shape_result fr;
  frond_shape_choose(frond_shape_franke, &p, &fr, NULL);
  c0 = fr.c;
  double best = INFINITY;
  for (int k = 0; k <= 200; k++) {
    double c = c0 * pow(10.0, -2 + 4.0 * k / 200), cost;
    ck_assert_int_eq(frond_rippa_cost(&p, c, &cost, NULL, NULL, NULL), FROND_OK);
    best = fmin(best, cost);
  }
  ck_assert_msg(r.cost <= 1.01 * best, "function %d: rippa %g at c=%g, grid %g", 1 + _i, r.cost,
                r.c, best);
  free(xy);
}
END_TEST

START_TEST(rippa_l2_and_fallback)
{
  int n = 50;
  double *xy = test_random_sites(n, 19), f[50];
  for (int i = 0; i < n; i++) f[i] = test_function(4, xy[2 * i], xy[2 * i + 1]);
  frond_rbf_settings set;
  frond_shape_problem p = rippa_problem(n, xy, f, 0, &set);
  set.shape_opts.norm = 2;
  frond_shape_result r;
  frond_status st = frond_shape_choose(frond_shape_rippa, &p, &r, NULL);
  ck_assert_int_ge(st, 0);
  ck_assert(r.c > 0 && isfinite(r.cost));
  /* LU at the flat end is ill-conditioned: those trials must go through tsvd */
  ck_assert_int_gt(r.tsvd_trials, 0);
  double E[50], cost;
  ck_assert_int_eq(frond_rippa_cost(&p, r.c, &cost, E, NULL, NULL), FROND_OK);
  double ss = 0;
  for (int i = 0; i < n; i++) ss += E[i] * E[i];
  ck_assert_double_eq_tol(cost, sqrt(ss), 1e-12 * cost);
  free(xy);
}
END_TEST

START_TEST(rippa_argument_errors)
{
  double xy[6] = {0, 0, 1, 0, 0, 1}, f[3] = {1, 2, 3}, cost;
  frond_rbf_settings set, set2;
  frond_shape_problem p = rippa_problem(3, xy, f, 0, &set);
  frond_shape_result r;
  ck_assert_int_eq(frond_rippa_cost(&p, -1, &cost, NULL, NULL, NULL), FROND_ERR_INVALID);
  p.values = NULL;
  ck_assert_int_eq(frond_shape_choose(frond_shape_rippa, &p, &r, NULL), FROND_ERR_INVALID);
  p.values = f;
  set.shape_opts.norm = 3;
  ck_assert_int_eq(frond_shape_choose(frond_shape_rippa, &p, &r, NULL), FROND_ERR_INVALID);
  set.shape_opts.norm = 1;
  set.shape_opts.c_min = 2;
  set.shape_opts.c_max = 1;
  ck_assert_int_eq(frond_shape_choose(frond_shape_rippa, &p, &r, NULL), FROND_ERR_INVALID);
  /* a kernel without a length scale has nothing to choose */
  set.shape_opts.c_min = set.shape_opts.c_max = 0;
  set.kernel = frond_kernel_tps;
  ck_assert_int_eq(frond_shape_choose(frond_shape_rippa, &p, &r, NULL), FROND_ERR_INVALID);
  double line[8] = {0, 0, 1, 1, 2, 2, 3, 3}, g[4] = {1, 2, 3, 4};
  frond_shape_problem q = rippa_problem(4, line, g, 1, &set2);
  ck_assert_int_eq(frond_shape_choose(frond_shape_rippa, &q, &r, NULL), FROND_ERR_NOT_UNISOLVENT);
}
END_TEST

/* density: on a regular grid of spacing h, the 100th neighbour lies at a
 * distance with about 100 grid points inside the disc: pi c^2 / h^2 ~ 101;
 * brute force gives the same median. */
START_TEST(density_matches_brute_force)
{
  int n = 1500; /* below the strategy's sample count: every site is measured */
  double *xy = test_random_sites(n, 41);
  frond_rbf_settings set;
  frond_rbf_settings_default(&set);
  set.shape_opts.density_sites = 50 + 25 * _i;
  int k = set.shape_opts.density_sites;
  frond_shape_problem p = geometry(n, xy);
  p.rbf = &set;
  frond_shape_result r;
  ck_assert_int_eq(frond_shape_choose(frond_shape_density, &p, &r, NULL), FROND_OK);
  /* brute force: the k-th nearest other site of every site, median */
  double *dk = malloc(sizeof(double) * (size_t)n), *d = malloc(sizeof(double) * (size_t)n);
  for (int i = 0; i < n; i++) {
    for (int j = 0; j < n; j++) d[j] = hypot(xy[2 * i] - xy[2 * j], xy[2 * i + 1] - xy[2 * j + 1]);
    /* selection by partial sort: small n */
    for (int a = 0; a <= k; a++)
      for (int b = a + 1; b < n; b++)
        if (d[b] < d[a]) { double t = d[a]; d[a] = d[b]; d[b] = t; }
    dk[i] = d[k]; /* d[0] = 0 is the site itself */
  }
  for (int a = 0; a < n; a++)
    for (int b = a + 1; b < n; b++)
      if (dk[b] < dk[a]) { double t = dk[a]; dk[a] = dk[b]; dk[b] = t; }
  double med = 0.5 * (dk[n / 2 - 1] + dk[n / 2]);
  ck_assert_double_eq_tol(r.c, med, 1e-12);
  /* and the support holds about k sites on average away from the edges */
  double expect = M_PI * r.c * r.c * n;
  ck_assert_msg(fabs(expect - k) < 0.2 * k, "k %d: %g", k, expect);
  free(d);
  free(dk);
  free(xy);
}
END_TEST

START_TEST(auto_picks_by_solver)
{
  frond_rbf_settings set;
  frond_rbf_settings_default(&set);
  ck_assert_ptr_eq(set.shape, frond_shape_auto);
  ck_assert_ptr_eq(frond_shape_resolve(frond_shape_auto, &set), frond_shape_rippa);
  ck_assert_ptr_eq(frond_shape_resolve(frond_shape_auto, NULL), frond_shape_rippa);
  set.kernel = frond_kernel_wendland_c2;
  ck_assert_ptr_eq(frond_shape_resolve(frond_shape_auto, &set), frond_shape_rippa); /* tsvd */
  const frond_solver *sparse = frond_solver_by_name("cholmod");
  if (sparse) {
    set.solver = sparse;
    ck_assert_ptr_eq(frond_shape_resolve(frond_shape_auto, &set), frond_shape_density);
    set.kernel = frond_kernel_mq; /* not compact: rippa (and the fit refuses the pair) */
    ck_assert_ptr_eq(frond_shape_resolve(frond_shape_auto, &set), frond_shape_rippa);
  }
  ck_assert_ptr_eq(frond_shape_resolve(frond_shape_hardy, &set), frond_shape_hardy);
  /* the result names the strategy that chose */
  int n = 40;
  double *xy = test_random_sites(n, 5), f[40];
  for (int i = 0; i < n; i++) f[i] = test_function(2, xy[2 * i], xy[2 * i + 1]);
  frond_rbf_settings_default(&set);
  frond_shape_problem p = geometry(n, xy);
  p.nvalues = 1;
  p.values = f;
  p.rbf = &set;
  frond_shape_result r;
  ck_assert_int_ge(frond_shape_choose(frond_shape_auto, &p, &r, NULL), 0);
  ck_assert_ptr_eq(r.used, frond_shape_rippa);
  frond_shape_result r2;
  ck_assert_int_ge(frond_shape_choose(frond_shape_rippa, &p, &r2, NULL), 0);
  ck_assert_double_eq(r.c, r2.c);
  free(xy);
}
END_TEST

/* Every strategy's c scales with the sites, from 1e-150 to 1e50 (Rippa's
 * search, Welzl's circle and the neighbour distances all work in the unit
 * box). */
START_TEST(strategies_scale_with_the_sites)
{
  static const double scales[] = {1e-150, 1e-8, 1e8, 1e50};
  const frond_shape *strategies[] = {frond_shape_rippa, frond_shape_franke, frond_shape_hardy,
                                     frond_shape_density};
  int n = 80;
  double *xy = test_random_sites(n, 23), f[80], xs[160];
  for (int i = 0; i < n; i++) f[i] = test_function(3, xy[2 * i], xy[2 * i + 1]);
  frond_rbf_settings set;
  frond_rbf_settings_default(&set);
  set.shape_opts.density_sites = 20;
  frond_shape_problem p = geometry(n, xy);
  p.nvalues = 1;
  p.values = f;
  p.rbf = &set;
  for (int k = 0; k < 4; k++) {
    frond_shape_result r0, r1;
    p.xy = xy;
    ck_assert_int_ge(frond_shape_choose(strategies[k], &p, &r0, NULL), 0);
    for (int si = 0; si < 4; si++) {
      for (int i = 0; i < 2 * n; i++) xs[i] = scales[si] * xy[i];
      p.xy = xs;
      ck_assert_int_ge(frond_shape_choose(strategies[k], &p, &r1, NULL), 0);
      ck_assert_msg(fabs(r1.c / scales[si] - r0.c) <= 1e-3 * r0.c, "%s at %g: %g vs %g",
                    strategies[k]->name, scales[si], r1.c / scales[si], r0.c);
      if (strategies[k] == frond_shape_rippa)
        ck_assert_double_eq_tol(r1.cost, r0.cost, 1e-3 * r0.cost);
    }
  }
  free(xy);
}
END_TEST

static Suite *suite(void)
{
  Suite *s = suite_create("shape");
  TCase *t = tcase_create("shape");
  tcase_set_timeout(t, 120);
  tcase_add_test(t, franke_unit_square);
  tcase_add_test(t, enclosing_circle_of_a_circle);
  tcase_add_test(t, enclosing_circle_brute_force);
  tcase_add_test(t, enclosing_circle_degenerate);
  tcase_add_test(t, hardy_grid);
  tcase_add_test(t, nearest_distance_brute_force);
  tcase_add_test(t, hardy_duplicates_and_too_few);
  tcase_add_test(t, fixed_strategy);
  tcase_add_test(t, registry);
  tcase_add_loop_test(t, rippa_errors_match_refits, 0, 3);
  tcase_add_loop_test(t, rippa_near_grid_optimum, 0, 4);
  tcase_add_test(t, rippa_l2_and_fallback);
  tcase_add_test(t, rippa_argument_errors);
  tcase_add_loop_test(t, density_matches_brute_force, 0, 3);
  tcase_add_test(t, auto_picks_by_solver);
  tcase_add_test(t, strategies_scale_with_the_sites);
  suite_add_tcase(s, t);
  return s;
}

int main(void) { return test_run_suite(suite()); }
