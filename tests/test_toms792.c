/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Renka & Brown's TOMS 792 suite: global MQ with Rippa's c and TSVD on the
 * published node sets, errors on the 33 x 33 grid (needs ../shared/data;
 * skipped, visibly, when it is absent). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "testutil.h"

/* Mean SSE/SSM over the ten functions for node set file, default scheme. */
static double mean_sse_ssm(const char *file, int *warnings)
{
  char path[4096];
  frond_points *p = NULL;
  frond_error err;
  ck_assert_ptr_nonnull(test_data_path(path, sizeof path, file));
  ck_assert_msg(frond_points_read(&p, path, FROND_READ_XY, 0, &err) == FROND_OK, "%s", err.message);
  frond_index n = frond_points_count(p);
  const double *xy = frond_points_xy(p);
  double q[2 * 1089], v[1089], *f = malloc(sizeof(double) * (size_t)n), mean = 0;
  for (int i = 0; i < 33; i++)
    for (int j = 0; j < 33; j++) {
      q[2 * (i * 33 + j)] = j / 32.0;
      q[2 * (i * 33 + j) + 1] = i / 32.0;
    }
  for (int k = 1; k <= 10; k++) {
    for (frond_index i = 0; i < n; i++) f[i] = test_function(k, xy[2 * i], xy[2 * i + 1]);
    frond_rbf *r = NULL;
    frond_rbf_create(&r, frond_kernel_mq, NULL);
    frond_rbf_set_shape(r, frond_shape_rippa);
    frond_rbf_set_solver(r, frond_solver_tsvd);
    frond_status st = frond_rbf_fit(r, n, xy, 1, f);
    ck_assert_msg(st >= 0, "%s f%d: %s", file, k, frond_rbf_last_message(r));
    if (st > 0) (*warnings)++;
    ck_assert_int_eq(frond_rbf_eval(r, 1089, q, v, NULL, NULL), FROND_OK);
    double tm = 0, sse = 0, ssm = 0;
    for (int i = 0; i < 1089; i++) tm += test_function(k, q[2 * i], q[2 * i + 1]) / 1089;
    for (int i = 0; i < 1089; i++) {
      double t = test_function(k, q[2 * i], q[2 * i + 1]);
      ck_assert(isfinite(v[i]));
      sse += (v[i] - t) * (v[i] - t);
      ssm += (t - tm) * (t - tm);
    }
    mean += sse / ssm / 10;
    frond_rbf_destroy(&r);
  }
  free(f);
  frond_points_destroy(&p);
  return mean;
}

/* The same for a frond_interp scheme, over the grid points inside the hull
 * (triangulated schemes give NaN outside). */
static double scheme_sse_ssm(const char *file, const char *scheme)
{
  char path[4096];
  frond_points *p = NULL;
  frond_error err;
  ck_assert_ptr_nonnull(test_data_path(path, sizeof path, file));
  ck_assert_msg(frond_points_read(&p, path, FROND_READ_XY, 0, &err) == FROND_OK, "%s", err.message);
  frond_index n = frond_points_count(p);
  const double *xy = frond_points_xy(p);
  double q[2 * 1089], v[1089], t[1089], *f = malloc(sizeof(double) * (size_t)n), mean = 0;
  for (int i = 0; i < 1089; i++) {
    q[2 * i] = (i % 33) / 32.0;
    q[2 * i + 1] = (i / 33) / 32.0;
  }
  for (int k = 1; k <= 10; k++) {
    for (frond_index i = 0; i < n; i++) f[i] = test_function(k, xy[2 * i], xy[2 * i + 1]);
    frond_points *pk = NULL;
    ck_assert_int_eq(frond_points_create(&pk, n, 1, xy, f, NULL), FROND_OK);
    frond_interp *it = NULL;
    frond_interp_create(&it, frond_scheme_by_name(scheme), NULL);
    frond_status st = frond_interp_fit(it, pk);
    ck_assert_msg(st >= 0, "%s %s f%d: %s", file, scheme, k, frond_interp_last_message(it));
    ck_assert_int_eq(frond_interp_eval(it, 1089, q, v, NULL), FROND_OK);
    double tm = 0, sse = 0, ssm = 0;
    int in = 0;
    for (int i = 0; i < 1089; i++)
      if (!isnan(v[i])) {
        t[i] = test_function(k, q[2 * i], q[2 * i + 1]);
        tm += t[i];
        in++;
      }
    tm /= in;
    for (int i = 0; i < 1089; i++)
      if (!isnan(v[i])) {
        ck_assert(isfinite(v[i]));
        sse += (v[i] - t[i]) * (v[i] - t[i]);
        ssm += (t[i] - tm) * (t[i] - tm);
      }
    ck_assert_int_gt(in, 800); /* the hull of each set covers most of the square */
    mean += sse / ssm / 10;
    frond_interp_destroy(&it);
    frond_points_destroy(&pk);
  }
  free(f);
  frond_points_destroy(&p);
  return mean;
}

/* Node set 1 with the hybrid: ct-rbf-global at most 0.0029 (60% of CSHEP2D's
 * published 0.0049); both hybrids better than Nielson's gradients (the
 * estimator of scipy's CloughTocher2DInterpolator), the global one by 40%. */
START_TEST(hybrid_node_sets_1_and_4)
{
  static const char *sets[] = {"toms792/nodes1_franke100.txt", "toms792/nodes4_random100.txt"};
  for (int s = 0; s < 2; s++) {
    double g = scheme_sse_ssm(sets[s], "ct-rbf-global");
    double l = scheme_sse_ssm(sets[s], "ct-rbf-local");
    double nl = scheme_sse_ssm(sets[s], "ct-nielson");
    printf("%s: ct-rbf-global %.6f, ct-rbf-local %.6f, ct-nielson %.6f\n", sets[s], g, l, nl);
    if (s == 0) ck_assert_msg(g <= 0.0029, "ct-rbf-global %g > 0.0029", g);
    ck_assert_msg(g <= 0.6 * nl, "%s: ct-rbf-global %g vs nielson %g", sets[s], g, nl);
    ck_assert_msg(l <= nl, "%s: ct-rbf-local %g vs nielson %g", sets[s], l, nl);
  }
}
END_TEST

/* Node set 1: the target is a mean SSE/SSM of at most 0.001 (CSHEP2D's
 * published figure is 0.004865). */
START_TEST(node_set_1)
{
  int w = 0;
  double m = mean_sse_ssm("toms792/nodes1_franke100.txt", &w);
  printf("toms792 node set 1: mean SSE/SSM %.6f (%d fits warned)\n", m, w);
  ck_assert_msg(m <= 0.001, "mean SSE/SSM %g > 0.001", m);
}
END_TEST

/* Node sets 4 (random, 100) and 5 (9 x 9 grid): better than CSHEP2D's
 * published averages (0.007787 and 0.002129) by a clear margin. */
START_TEST(node_sets_4_and_5)
{
  int w = 0;
  double m4 = mean_sse_ssm("toms792/nodes4_random100.txt", &w);
  double m5 = mean_sse_ssm("toms792/nodes5_grid81.txt", &w);
  printf("toms792 node set 4: %.6f, node set 5: %.6f\n", m4, m5);
  ck_assert_msg(m4 <= 0.007787 / 3, "set 4: %g", m4);
  ck_assert_msg(m5 <= 0.002129 / 2, "set 5: %g", m5);
}
END_TEST

/* Node sets 2 and 3 (33 and 25 nodes) cannot resolve functions 7-10: the
 * check is that the fit stays at least as good as CSHEP2D's (0.24696, 0.20631). */
START_TEST(node_sets_2_and_3)
{
  int w = 0;
  double m2 = mean_sse_ssm("toms792/nodes2_franke33.txt", &w);
  double m3 = mean_sse_ssm("toms792/nodes3_lawson25.txt", &w);
  printf("toms792 node set 2: %.6f, node set 3: %.6f\n", m2, m3);
  ck_assert_msg(m2 <= 0.24696, "set 2: %g", m2);
  ck_assert_msg(m3 <= 0.20631, "set 3: %g", m3);
}
END_TEST

int main(void)
{
  if (!test_data_dir()) {
    printf("SKIP: ../shared/data not found (set FROND_DATA): TOMS 792 tests skipped\n");
    return TEST_SKIP;
  }
  Suite *s = suite_create("toms792");
  TCase *t = tcase_create("toms792");
  tcase_set_timeout(t, 300);
  tcase_add_test(t, node_set_1);
  tcase_add_test(t, node_sets_4_and_5);
  tcase_add_test(t, node_sets_2_and_3);
  tcase_add_test(t, hybrid_node_sets_1_and_4);
  suite_add_tcase(s, t);
  return test_run_suite(s);
}
