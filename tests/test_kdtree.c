/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The 3-D k-d tree (lib/neighbor/kdtree.c) against brute force: points in a
 * box, on a curled surface, with repeats, at extreme scales; k above n. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "neighbor/grid.h"
#include "neighbor/kdtree.h"
#include "testutil.h"

typedef struct cand {
  double d2;
  frond_index i;
} cand;

static int cand_cmp(const void *a, const void *b)
{
  const cand *x = a, *y = b;
  if (x->d2 != y->d2) return x->d2 < y->d2 ? -1 : 1;
  return (x->i > y->i) - (x->i < y->i);
}

/* n points: 0 a box, 1 a rolled sheet, 2 a lattice with every point twice */
static double *make_points(int kind, frond_index n, double scale, unsigned long long *seed)
{
  double *p = malloc(sizeof(double) * 3 * (size_t)n);
  for (frond_index i = 0; i < n; i++) {
    double *q = p + 3 * i, u = test_uniform(seed), v = test_uniform(seed);
    if (kind == 0) {
      q[0] = u, q[1] = v, q[2] = test_uniform(seed);
    } else if (kind == 1) {
      double a = 5 * v; /* 286 degrees around the axis */
      q[0] = 3 * u, q[1] = (1 - 0.1 * a) * sin(a), q[2] = (1 - 0.1 * a) * cos(a);
    } else {
      frond_index j = i / 2; /* ties of distance and coincident points */
      q[0] = (double)(j % 10), q[1] = (double)((j / 10) % 10), q[2] = (double)(j / 100);
    }
    for (int d = 0; d < 3; d++) q[d] = scale * (q[d] + 0.25);
  }
  return p;
}

START_TEST(knn_matches_brute_force)
{
  static const double scales[] = {1, 1e-150, 1e50};
  static const int ks[] = {1, 8, 33};
  unsigned long long seed = 1234 + (unsigned long long)_i;
  const int kind = _i % 3;
  const double scale = scales[_i / 3];
  const frond_index n = kind == 2 ? 1000 : 1500;
  double *p = make_points(kind, n, scale, &seed);
  frond__kdtree *t = NULL;
  ck_assert_int_eq(frond__kdtree_create(&t, n, p, NULL), FROND_OK);
  cand *all = malloc(sizeof *all * (size_t)n);
  for (int trial = 0; trial < 60; trial++) {
    double q[3];
    if (trial % 2) { /* a point of the set, or a random spot near the set */
      memcpy(q, p + 3 * (frond_index)(test_uniform(&seed) * (double)n), sizeof q);
    } else {
      for (int d = 0; d < 3; d++) q[d] = scale * (1.4 * test_uniform(&seed) - 0.2);
    }
    /* brute force in the tree's own scaled units, so that ties agree */
    int e = -ilogb(scale * 10.25);
    for (frond_index i = 0; i < n; i++) {
      double s = 0;
      for (int d = 0; d < 3; d++) {
        double dd = ldexp(p[3 * i + d], e) - ldexp(q[d], e);
        s += dd * dd;
      }
      all[i].d2 = s, all[i].i = i;
    }
    qsort(all, (size_t)n, sizeof *all, cand_cmp);
    for (int kk = 0; kk < 3; kk++) {
      frond_index idx[64];
      double d2[64];
      int got = frond__kdtree_knn(t, q, ks[kk], idx, d2);
      ck_assert_int_eq(got, ks[kk]);
      for (int j = 0; j < got; j++) {
        ck_assert_msg(idx[j] == all[j].i, "kind %d scale %g trial %d k %d: rank %d is %lld, not %lld",
                      kind, scale, trial, ks[kk], j, (long long)idx[j], (long long)all[j].i);
        double want = ldexp(all[j].d2, -2 * e);
        ck_assert(fabs(d2[j] - want) <= 1e-12 * want || (want < 1e-300 && d2[j] < 1e-300));
      }
    }
  }
  free(all);
  frond__kdtree_destroy(&t);
  ck_assert_ptr_null(t);
  free(p);
}
END_TEST

START_TEST(small_sets)
{
  double p[] = {0, 0, 0, 1, 0, 0, 0, 2, 0};
  frond__kdtree *t = NULL;
  frond_error err;
  ck_assert_int_eq(frond__kdtree_create(&t, 0, p, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond__kdtree_create(&t, 3, p, NULL), FROND_OK);
  frond_index idx[8];
  double q[3] = {0.9, 0.1, 0}, d2[8];
  ck_assert_int_eq(frond__kdtree_knn(t, q, 8, idx, d2), 3); /* k above n */
  ck_assert_int_eq(idx[0], 1);
  ck_assert_int_eq(idx[1], 0);
  ck_assert_int_eq(idx[2], 2);
  ck_assert_int_eq(frond__kdtree_knn(t, q, 0, idx, d2), 0);
  frond__kdtree_destroy(&t);
  frond__kdtree_destroy(&t); /* a NULL handle does nothing */
}
END_TEST

static Suite *suite(void)
{
  Suite *s = suite_create("kdtree");
  TCase *t = tcase_create("kdtree");
  tcase_set_timeout(t, 60);
  tcase_add_loop_test(t, knn_matches_brute_force, 0, 9);
  tcase_add_test(t, small_sets);
  suite_add_tcase(s, t);
  return s;
}

int main(void) { return test_run_suite(suite()); }
