/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Flattening a scan onto its parameter plane (lib/leaf/geodesic.c,
 * flatten.c): a plane is its own parameters, a rolled sheet unrolls to its
 * sheet, a spherical cap has the distortion it must have, and the result
 * does not depend on motion, scale or point order. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "leaf/leaf_impl.h"
#include "testutil.h"

/* A jittered grid over the rectangle [0, a] x [-b, b] at spacing h, in
 * sheet coordinates (x, y), into *sheet (2 per point). */
static frond_index sheet_points(double a, double b, double h, unsigned long long seed, double **sheet)
{
  int nx = (int)(a / h) + 1, ny = (int)(2 * b / h) + 1;
  double *s = malloc(sizeof(double) * 2 * (size_t)nx * (size_t)ny);
  frond_index m = 0;
  for (int i = 0; i < nx; i++)
    for (int j = 0; j < ny; j++) {
      s[2 * m] = (i + 0.5 + 0.6 * (test_uniform(&seed) - 0.5)) * h;
      s[2 * m + 1] = -b + (j + 0.5 + 0.6 * (test_uniform(&seed) - 0.5)) * h;
      m++;
    }
  *sheet = s;
  return m;
}

/* The sheet rolled around the x axis with radius R (R = 0: flat). */
static double *roll(frond_index n, const double *sheet, double R)
{
  double *p = malloc(sizeof(double) * 3 * (size_t)n);
  for (frond_index i = 0; i < n; i++) {
    double x = sheet[2 * i], y = sheet[2 * i + 1];
    p[3 * i] = x;
    p[3 * i + 1] = R > 0 ? R * sin(y / R) : y;
    p[3 * i + 2] = R > 0 ? R - R * cos(y / R) : 0;
  }
  return p;
}

/* RMS of uv - (rotation, shift) of ref over the best such motion
 * (Procrustes, mirror allowed when `mirror`). */
static double rms_after_motion(frond_index n, const double *uv, const double *ref, int mirror)
{
  double best = INFINITY;
  for (int m = 0; m <= mirror; m++) {
    double mu[2] = {0, 0}, mr[2] = {0, 0}, sxx = 0, sxy = 0;
    for (frond_index i = 0; i < n; i++)
      for (int d = 0; d < 2; d++) mu[d] += uv[2 * i + d] / n, mr[d] += ref[2 * i + d] / n;
    for (frond_index i = 0; i < n; i++) {
      double p[2] = {uv[2 * i] - mu[0], (m ? -1 : 1) * (uv[2 * i + 1] - mu[1])};
      double q[2] = {ref[2 * i] - mr[0], ref[2 * i + 1] - mr[1]};
      sxx += p[0] * q[0] + p[1] * q[1];
      sxy += p[0] * q[1] - p[1] * q[0];
    }
    double th = atan2(sxy, sxx), c = cos(th), s = sin(th), ss = 0;
    for (frond_index i = 0; i < n; i++) {
      double p[2] = {uv[2 * i] - mu[0], (m ? -1 : 1) * (uv[2 * i + 1] - mu[1])};
      double dx = c * p[0] - s * p[1] - (ref[2 * i] - mr[0]);
      double dy = s * p[0] + c * p[1] - (ref[2 * i + 1] - mr[1]);
      ss += dx * dx + dy * dy;
    }
    best = fmin(best, sqrt(ss / n));
  }
  return best;
}

START_TEST(a_plane_is_its_own_parameters)
{
  double *sheet;
  frond_index n = sheet_points(60, 20, 1.0, 3, &sheet);
  double *p = roll(n, sheet, 0), *uv = malloc(sizeof(double) * 2 * (size_t)n);
  frond__flattening f;
  ck_assert_int_eq(frond__leaf_flatten(n, p, uv, &f, NULL), FROND_OK);
  /* the parameters are the plane coordinates themselves, not only up to a
   * motion: the flattening is placed on the plane frame */
  double worst = 0;
  for (frond_index i = 0; i < n; i++)
    worst = fmax(worst, hypot(uv[2 * i] - sheet[2 * i], uv[2 * i + 1] - sheet[2 * i + 1]));
  ck_assert_msg(worst <= 1e-8 * 60, "a plane moved by %g", worst);
  ck_assert_double_le(f.area_distortion, 1e-9);
  ck_assert_double_le(f.angle_distortion, 1e-9);
  ck_assert_double_eq_tol(f.area_ratio, 1, 1e-9);
  ck_assert_int_gt(f.triangles, n / 10); /* the coarse mesh's */
  free(sheet), free(p), free(uv);
}
END_TEST

/* A sheet rolled through 2 x 143 degrees unrolls to the sheet: a
 * triangulated cylinder is not exactly developable (its vertices' angle
 * defects are O((h/R)^2)), so the tolerances are a few (h/R)^2. */
START_TEST(a_rolled_sheet_unrolls)
{
  const double R = 8, h = 0.5;
  double *sheet;
  frond_index n = sheet_points(30, 20, h, 4, &sheet);
  double *p = roll(n, sheet, R), *uv = malloc(sizeof(double) * 2 * (size_t)n);
  frond__flattening f;
  ck_assert_int_eq(frond__leaf_flatten(n, p, uv, &f, NULL), FROND_OK);
  double e = rms_after_motion(n, uv, sheet, 0);
  ck_assert_msg(e <= 3 * (h / R) * (h / R) * 20, "RMS %g from the sheet", e);
  ck_assert_msg(f.area_distortion <= 3 * (h / R) * (h / R), "area distortion %g", f.area_distortion);
  ck_assert_msg(f.angle_distortion <= 3 * (h / R) * (h / R), "angle distortion %g", f.angle_distortion);
  ck_assert_double_eq_tol(f.area_ratio, 1, 3 * (h / R) * (h / R));
  free(sheet), free(p), free(uv);
}
END_TEST

/* A spherical cap of 60 degrees has no isometric flattening: the measures
 * say so, and stay moderate (ARAP's optimum of a cap that shallow stretches
 * by a few percent). */
START_TEST(a_cap_is_distorted)
{
  double *sheet;
  frond_index n = sheet_points(40, 20, 1.0, 5, &sheet), m = 0;
  double *p = malloc(sizeof(double) * 3 * (size_t)n), *uv = malloc(sizeof(double) * 2 * (size_t)n);
  const double R = 20;
  for (frond_index i = 0; i < n; i++) { /* the disc of radius 20 about (20, 0) */
    double x = sheet[2 * i] - 20, y = sheet[2 * i + 1], r = hypot(x, y);
    if (r > 20) continue;
    double th = r / R, s = r > 0 ? R * sin(th) / r : 1; /* geodesic polar coordinates */
    p[3 * m] = s * x, p[3 * m + 1] = s * y, p[3 * m + 2] = R * (1 - cos(th));
    m++;
  }
  frond__flattening f;
  ck_assert_int_eq(frond__leaf_flatten(m, p, uv, &f, NULL), FROND_OK);
  ck_assert_msg(f.area_distortion > 0.01 && f.area_distortion < 0.15, "area distortion %g",
                f.area_distortion);
  ck_assert_msg(f.angle_distortion > 0.005 && f.angle_distortion < 0.15, "angle distortion %g",
                f.angle_distortion);
  free(sheet), free(p), free(uv);
}
END_TEST

/* Shifted, scaled (1e-150 to 1e50) and reordered, a rolled sheet gets the
 * same parameters, shifted and scaled: the pipeline hands the flattening
 * plane-frame coordinates, which move with the scan, so a motion comes as
 * a shift and rounding. */
START_TEST(invariant_under_shift_scale_and_order)
{
  static const double scales[] = {1, 1e-150, 1e50, 3.7};
  double *sheet;
  frond_index n = sheet_points(30, 15, 0.7, 6, &sheet);
  double *p = roll(n, sheet, 9), *uv = malloc(sizeof(double) * 2 * (size_t)n);
  frond__flattening f0, f;
  ck_assert_int_eq(frond__leaf_flatten(n, p, uv, &f0, NULL), FROND_OK);
  const double s = scales[_i];
  double *q = malloc(sizeof(double) * 3 * (size_t)n), *uv2 = malloc(sizeof(double) * 2 * (size_t)n);
  for (frond_index i = 0; i < n; i++) {
    const double *a = p + 3 * (n - 1 - i);
    q[3 * i] = s * (a[0] + 5), q[3 * i + 1] = s * (a[1] - 2), q[3 * i + 2] = s * (a[2] + 1);
  }
  ck_assert_int_eq(frond__leaf_flatten(n, q, uv2, &f, NULL), FROND_OK);
  double worst = 0;
  for (frond_index i = 0; i < n; i++) {
    const double *a = uv + 2 * (n - 1 - i);
    worst = fmax(worst, hypot(uv2[2 * i] / s - (a[0] + 5), uv2[2 * i + 1] / s - (a[1] - 2)));
  }
  ck_assert_msg(worst <= 1e-6 * 30, "scale %g: parameters moved by %g", s, worst);
  ck_assert_double_eq_tol(f.area_distortion, f0.area_distortion, 1e-6);
  ck_assert_int_eq(f.triangles, f0.triangles);
  free(sheet), free(p), free(q), free(uv), free(uv2);
}
END_TEST

/* Turned within its plane, the sheet gets another coarse mesh (its
 * vertices are taken in coordinate order), and parameters that differ by
 * the flattening's own error: RMS within 0.5% of the sheet's width. */
START_TEST(turning_changes_little)
{
  double *sheet;
  frond_index n = sheet_points(30, 15, 0.7, 6, &sheet);
  double *p = roll(n, sheet, 9), *uv = malloc(sizeof(double) * 2 * (size_t)n);
  frond__flattening f;
  ck_assert_int_eq(frond__leaf_flatten(n, p, uv, &f, NULL), FROND_OK);
  double c = cos(0.6), sn = sin(0.6), ss = 0;
  double *q = malloc(sizeof(double) * 3 * (size_t)n), *uv2 = malloc(sizeof(double) * 2 * (size_t)n);
  for (frond_index i = 0; i < n; i++) {
    const double *a = p + 3 * i;
    q[3 * i] = c * a[0] - sn * a[1], q[3 * i + 1] = sn * a[0] + c * a[1], q[3 * i + 2] = a[2];
  }
  ck_assert_int_eq(frond__leaf_flatten(n, q, uv2, &f, NULL), FROND_OK);
  for (frond_index i = 0; i < n; i++) {
    const double *a = uv + 2 * i;
    double dx = uv2[2 * i] - (c * a[0] - sn * a[1]), dy = uv2[2 * i + 1] - (sn * a[0] + c * a[1]);
    ss += dx * dx + dy * dy;
  }
  ck_assert_msg(sqrt(ss / n) <= 0.005 * 30, "RMS change %g", sqrt(ss / n));
  free(sheet), free(p), free(q), free(uv), free(uv2);
}
END_TEST

START_TEST(pieces_are_refused)
{
  double *sheet;
  frond_index n = sheet_points(40, 10, 1.0, 7, &sheet);
  double *p = roll(n, sheet, 0), *uv = malloc(sizeof(double) * 2 * (size_t)n);
  for (frond_index i = 0; i < n; i++)
    if (p[3 * i] > 20) p[3 * i] += 50; /* two halves, far apart */
  frond__flattening f;
  frond_error err;
  ck_assert_int_eq(frond__leaf_flatten(n, p, uv, &f, &err), FROND_ERR_INVALID);
  ck_assert_ptr_nonnull(strstr(err.message, "pieces"));
  free(sheet), free(p), free(uv);
}
END_TEST

static Suite *suite(void)
{
  Suite *s = suite_create("flatten");
  TCase *t = tcase_create("flatten");
  tcase_set_timeout(t, 120);
  tcase_add_test(t, a_plane_is_its_own_parameters);
  tcase_add_test(t, a_rolled_sheet_unrolls);
  tcase_add_test(t, a_cap_is_distorted);
  tcase_add_loop_test(t, invariant_under_shift_scale_and_order, 0, 4);
  tcase_add_test(t, turning_changes_little);
  tcase_add_test(t, pieces_are_refused);
  suite_add_tcase(s, t);
  return s;
}

int main(void) { return test_run_suite(suite()); }
