/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Linear precision: every registered scheme reproduces a plane to
 * rounding with default options (the global rbf, whose MQ default has only
 * a constant, with degree 1), on random sites, on layouts whose Delaunay triangulations look
 * degenerate (slivers between two rows, cocircular lattices, a nearly
 * collinear row, an exactly collinear row with one site beside it), and on
 * a caller's fan triangulation of slivers. */
#include <math.h>
#include <stdlib.h>

#include "testutil.h"

enum { NMAX = 400, NQ = 400 };

/* Two planes: a truncated fit may keep one by luck and lose the other. */
static const double planes[2][3] = {{3.0, -2.0, 0.5}, {0.3, -1.1, 0.7}};
static int which; /* the plane of the current test */
static double plane(double x, double y)
{
  return planes[which][0] + planes[which][1] * x + planes[which][2] * y;
}

/* Layout k: n sites in xy. */
static frond_index layout(int k, double *xy)
{
  unsigned long long st = 77 + (unsigned long long)k;
  frond_index n = 0;
  switch (k) {
  case 0: /* random */
    for (n = 0; n < 300; n++) {
      xy[2 * n] = test_uniform(&st);
      xy[2 * n + 1] = test_uniform(&st);
    }
    break;
  case 1: /* two long rows: every triangle a sliver */
    for (int i = 0; i < 60; i++, n++) {
      xy[2 * n] = test_uniform(&st);
      xy[2 * n + 1] = (i % 2) * 0.02;
    }
    break;
  case 2: /* a lattice: cocircular quadruples, arbitrary diagonals */
    for (int i = 0; i < 15; i++)
      for (int j = 0; j < 15; j++, n++) {
        xy[2 * n] = i / 14.0;
        xy[2 * n + 1] = j / 14.0;
      }
    break;
  case 4: /* an exactly collinear dyadic row and one site beside it: the
           * stencils on the row see one line, and a truncated global RBF
           * must keep its plane */
    for (int i = 0; i < 40; i++, n++) {
      double t = (double)((37 * i + 5) % 256) / 32; /* distinct, shuffled */
      xy[2 * n] = xy[2 * n + 1] = t;
    }
    xy[2 * n] = 8.59375, xy[2 * n + 1] = 7.09375, n++;
    break;
  case 5: { /* a row on which the global RBF's system is truncated (rank 22 of
             * 31 at Rippa's c), which once lost its plane by 0.9 */
    static const double row[27] = {0.25,    0.3125,  0.65625, 0.75,    0.90625, 1.25,    1.375,
                                   1.40625, 1.4375,  1.875,   2.09375, 2.65625, 3.125,   3.34375,
                                   3.4375,  3.59375, 3.8125,  4.125,   4.65625, 4.6875,  4.96875,
                                   5.3125,  5.53125, 5.875,   6.40625, 6.46875, 6.9375};
    for (int i = 0; i < 27; i++, n++) xy[2 * n] = xy[2 * n + 1] = row[i];
    xy[2 * n] = 7.59375, xy[2 * n + 1] = 7.09375, n++;
    break;
  }
  default: /* a nearly collinear row plus a few sites off it */
    for (int i = 0; i < 80; i++, n++) {
      xy[2 * n] = i / 79.0;
      xy[2 * n + 1] = 1e-6 * sin(7.0 * i);
    }
    for (int i = 0; i < 5; i++, n++) {
      xy[2 * n] = 0.1 + 0.2 * i;
      xy[2 * n + 1] = 0.3 * (1 + (i % 2));
    }
    break;
  }
  return n;
}

/* The largest error of the values (and, in *gerr, of the gradients) at
 * queries inside the sites' hull: the centroids of consecutive sites'
 * triples, then convex combinations of three random sites. */
static double plane_error(const frond_interp *it, frond_index n, const double *xy, double *gerr)
{
  unsigned long long st = 5;
  double q[2 * NQ], v[NQ], g[2 * NQ], worst = 0;
  *gerr = 0;
  for (int i = 0; i < NQ; i++) {
    double w[3] = {1, 1, 1};
    frond_index a[3] = {i % n, (i + 1) % n, (i + 2) % n};
    if (i >= NQ / 2)
      for (int j = 0; j < 3; j++) {
        w[j] = test_uniform(&st);
        a[j] = (frond_index)(test_uniform(&st) * (double)n);
      }
    double s = w[0] + w[1] + w[2];
    q[2 * i] = q[2 * i + 1] = 0;
    for (int j = 0; j < 3; j++) {
      q[2 * i] += w[j] / s * xy[2 * a[j]];
      q[2 * i + 1] += w[j] / s * xy[2 * a[j] + 1];
    }
  }
  ck_assert_int_ge(frond_interp_eval(it, NQ, q, v, g), 0);
  for (int i = 0; i < NQ; i++) {
    if (isnan(v[i])) continue; /* on the hull's edge by rounding: outside */
    worst = fmax(worst, fabs(v[i] - plane(q[2 * i], q[2 * i + 1])));
    *gerr = fmax(*gerr, fmax(fabs(g[2 * i] - planes[which][1]), fabs(g[2 * i + 1] - planes[which][2])));
  }
  return worst;
}

static frond_interp *create(const frond_scheme *s, frond_index n)
{
  frond_interp *it = NULL;
  ck_assert_int_eq(frond_interp_create(&it, s, NULL), FROND_OK);
  if (s == frond_scheme_rbf) ck_assert_int_eq(frond_interp_set_degree(it, 1), FROND_OK);
  if (frond_scheme_flags(s) & FROND_SCHEME_USER_GRADIENTS) {
    static double grad[2 * NMAX];
    for (frond_index i = 0; i < n; i++) grad[2 * i] = planes[which][1], grad[2 * i + 1] = planes[which][2];
    frond_interp_set_gradients(it, grad, NULL);
  }
  return it;
}

START_TEST(planes_on_every_layout)
{
  const frond_scheme *s = frond_scheme_at(_i);
  for (int k = 0; k < 12; k++) {
    double xy[2 * NMAX], f[NMAX];
    which = k % 2;
    frond_index n = layout(k / 2, xy);
    for (frond_index i = 0; i < n; i++) f[i] = plane(xy[2 * i], xy[2 * i + 1]);
    frond_points *p = NULL;
    ck_assert_int_eq(frond_points_create(&p, n, 1, xy, f, NULL), FROND_OK);
    frond_interp *it = create(s, n);
    frond_status st = frond_interp_fit(it, p);
    ck_assert_msg(st >= 0, "%s layout %d: %s", frond_scheme_name(s), k / 2,
                  frond_interp_last_message(it));
    double ge, e = plane_error(it, n, xy, &ge);
    /* on the row 1e-6 thick (layout 3) y-slopes rest on 1e-6 height
     * differences: there even ct-nielson's gradients are off by 5e-7, and
     * ct-rbf-local's patches, far below tsvd.tol, by 1.1e-6 after tsvd */
    double gtol = k / 2 == 3 ? 3e-6 : 1e-6;
    ck_assert_msg(e < 1e-9 && ge < gtol, "%s layout %d, plane %d: missed by %g (gradient %g)",
                  frond_scheme_name(s), k / 2, which, e, ge);
    frond_interp_destroy(&it);
    frond_points_destroy(&p);
  }
}
END_TEST

START_TEST(planes_on_a_fan_of_slivers)
{
  /* a convex 40-gon on a circle, triangulated as a fan from one vertex */
  const frond_scheme *s = frond_scheme_at(_i);
  if (s == frond_scheme_rbf || !frond_scheme_is_triangulated(s)) return;
  enum { NV = 40 };
  double xy[2 * NV], f[NV];
  frond_index tri[3 * (NV - 2)];
  for (int i = 0; i < NV; i++) {
    xy[2 * i] = cos(2 * M_PI * i / NV);
    xy[2 * i + 1] = sin(2 * M_PI * i / NV);
    f[i] = plane(xy[2 * i], xy[2 * i + 1]);
  }
  for (int t = 0; t < NV - 2; t++) tri[3 * t] = 0, tri[3 * t + 1] = t + 1, tri[3 * t + 2] = t + 2;
  frond_mesh *m = NULL;
  ck_assert_int_eq(frond_mesh_from_triangles(&m, NV, xy, NV - 2, tri, NULL), FROND_OK);
  frond_interp *it = create(s, NV);
  frond_status st = frond_interp_fit_mesh(it, m, f);
  ck_assert_msg(st >= 0, "%s: %s", frond_scheme_name(s), frond_interp_last_message(it));
  double ge, e = plane_error(it, NV, xy, &ge);
  ck_assert_msg(e < 1e-9 && ge < 1e-6, "%s on the fan: a plane missed by %g (gradient %g)",
                frond_scheme_name(s), e, ge);
  frond_interp_destroy(&it);
  frond_mesh_destroy(&m);
}
END_TEST

static Suite *suite(void)
{
  Suite *s = suite_create("linear_precision");
  TCase *t = tcase_create("linear_precision");
  tcase_set_timeout(t, 120);
  int count = 0;
  while (frond_scheme_at(count)) count++;
  tcase_add_loop_test(t, planes_on_every_layout, 0, count);
  tcase_add_loop_test(t, planes_on_a_fan_of_slivers, 0, count);
  suite_add_tcase(s, t);
  return s;
}

int main(void) { return test_run_suite(suite()); }
