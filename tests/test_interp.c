/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond_interp: every scheme behind one interface; C1 of the CT schemes
 * across edges; NaN outside the hull and extrapolation; caller meshes. */
#include <math.h>
#include <pthread.h>
#ifdef _OPENMP
#include <omp.h>
#endif
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static frond_points *sample(frond_index n, unsigned long long seed, int fn)
{
  double *xy = test_random_sites(n, seed), *f = malloc(sizeof(double) * (size_t)n);
  for (frond_index i = 0; i < n; i++) f[i] = test_function(fn, xy[2 * i], xy[2 * i + 1]);
  frond_points *p = NULL;
  ck_assert_int_eq(frond_points_create(&p, n, 1, xy, f, NULL), FROND_OK);
  free(xy);
  free(f);
  return p;
}

static frond_interp *fitted(const char *scheme, const frond_points *p)
{
  frond_interp *it = NULL;
  ck_assert_int_eq(frond_interp_create(&it, frond_scheme_by_name(scheme), NULL), FROND_OK);
  frond_status st = frond_interp_fit(it, p);
  ck_assert_msg(st >= 0, "%s: %s", scheme, frond_interp_last_message(it));
  return it;
}

static const char *const schemes[] = {"ct-rbf-local", "ct-rbf-global", "ct-nielson", "ct-lsq",
                                      "linear", "rbf", "pu-rbf"};
enum { NSCHEMES = sizeof schemes / sizeof schemes[0] };

START_TEST(exact_at_sites)
{
  frond_points *p = sample(150, 3, 1);
  frond_interp *it = fitted(schemes[_i], p);
  frond_index n = frond_points_count(p);
  double *v = malloc(sizeof(double) * n);
  ck_assert_int_eq(frond_interp_eval(it, n, frond_points_xy(p), v, NULL), FROND_OK);
  for (frond_index i = 0; i < n; i++)
    ck_assert_msg(fabs(v[i] - frond_points_values(p)[i]) < 1e-7, "%s site %lld: %g vs %g",
                  schemes[_i], (long long)i, v[i], frond_points_values(p)[i]);
  free(v);
  frond_interp_destroy(&it);
  frond_points_destroy(&p);
}
END_TEST

/* RMS error on Franke's function at 2000 random points inside the hull, or
 * (inset > 0) in the square [inset, 1 - inset]^2, away from the long thin
 * triangles along the hull where every CT variant is at its worst. */
static double rms_error_in(const char *scheme, int n, double inset)
{
  frond_points *p = sample(n, 11, 1);
  frond_interp *it = fitted(scheme, p);
  enum { M = 2000 };
  double *q = test_random_sites(M, 12), v[M], s = 0;
  for (int i = 0; i < 2 * M; i++) q[i] = inset + (1 - 2 * inset) * q[i];
  int in = 0;
  frond_interp_eval(it, M, q, v, NULL);
  for (int i = 0; i < M; i++)
    if (!isnan(v[i])) {
      s += pow(v[i] - test_function(1, q[2 * i], q[2 * i + 1]), 2);
      in++;
    }
  free(q);
  frond_interp_destroy(&it);
  frond_points_destroy(&p);
  return sqrt(s / in);
}

static double rms_error(const char *scheme, int n) { return rms_error_in(scheme, n, 0); }

START_TEST(ct_beats_linear)
{
  double lin = rms_error("linear", 400);
  for (int i = 0; i < 4; i++) {
    double e = rms_error(schemes[i], 400);
    ck_assert_msg(e < 0.5 * lin, "%s rms %g vs linear %g", schemes[i], e, lin);
  }
}
END_TEST

START_TEST(local_patches_beyond_the_global_rippa_limit)
{
  /* past 1000 sites c comes from patches and the patch solves take the small
   * LU path: the surface must stay as accurate as Nielson's */
  double local = rms_error_in("ct-rbf-local", 3000, 0.05);
  double nielson = rms_error_in("ct-nielson", 3000, 0.05);
  ck_assert_msg(local < 0.5 * nielson, "ct-rbf-local rms %g vs ct-nielson %g", local, nielson);
}
END_TEST

/* A smooth function, where flat kernels (large c) are the accurate ones. */
static double smooth_fn(double x, double y) { return sin(3 * x) * cos(2 * y) + 0.3 * x * x; }

/* Max error of ct-rbf-local's gradients with c fixed, on 3000 random sites
 * of smooth_fn, at those sites in [0.1, 0.9]^2: the gradients the patch
 * fits estimated there. */
static double local_max_error_with_c(double c)
{
  enum { N = 3000 };
  double *xy = test_random_sites(N, 11), *f = malloc(sizeof(double) * N);
  double *g = malloc(sizeof(double) * 2 * N), *v = malloc(sizeof(double) * N), e = 0;
  for (int i = 0; i < N; i++) f[i] = smooth_fn(xy[2 * i], xy[2 * i + 1]);
  frond_points *p = NULL;
  ck_assert_int_eq(frond_points_create(&p, N, 1, xy, f, NULL), FROND_OK);
  frond_interp *it = NULL;
  ck_assert_int_eq(frond_interp_create(&it, frond_scheme_ct_rbf_local, NULL), FROND_OK);
  ck_assert_int_eq(frond_interp_set_c(it, c), FROND_OK);
  frond_status st = frond_interp_fit(it, p);
  ck_assert_msg(st >= 0, "c %g: %s", c, frond_interp_last_message(it));
  ck_assert_int_eq(frond_interp_eval(it, N, xy, v, g), FROND_OK);
  for (int i = 0; i < N; i++) {
    double x = xy[2 * i], y = xy[2 * i + 1];
    if (x < 0.1 || x > 0.9 || y < 0.1 || y > 0.9) continue;
    double gx = 3 * cos(3 * x) * cos(2 * y) + 0.6 * x, gy = -2 * sin(3 * x) * sin(2 * y);
    e = fmax(e, hypot(g[2 * i] - gx, g[2 * i + 1] - gy));
  }
  free(xy), free(f), free(g), free(v);
  frond_interp_destroy(&it);
  frond_points_destroy(&p);
  return e;
}

START_TEST(flat_patches_not_left_to_lu)
{
  /* c of 500 spacings (Rippa's median picks about 80 at 2e6 sites) makes
   * most patch systems far worse conditioned than tsvd.tol.  When a pivot-ratio
   * test let LU keep them, its noisy solutions gave gradients 12 times as
   * far off as at c = 1; tsvd's, 3.5 times. */
  double flat = local_max_error_with_c(10.0), moderate = local_max_error_with_c(1.0);
  ck_assert_msg(flat < 6 * moderate, "max gradient error %g at c = 10 vs %g at c = 1", flat,
                moderate);
}
END_TEST

/* ct-rbf-local's c on n sites of smooth_fn, taken in the order perm (NULL:
 * as drawn), their coordinates times scale. */
static double local_c_in_order(int n, const int *perm, double scale)
{
  double *xy = test_random_sites(n, 21), *pxy = malloc(sizeof(double) * 2 * (size_t)n);
  double *f = malloc(sizeof(double) * (size_t)n);
  for (int i = 0; i < n; i++) {
    int j = perm ? perm[i] : i;
    f[i] = smooth_fn(xy[2 * j], xy[2 * j + 1]);
    pxy[2 * i] = xy[2 * j] * scale, pxy[2 * i + 1] = xy[2 * j + 1] * scale;
  }
  frond_points *p = NULL;
  ck_assert_int_eq(frond_points_create(&p, n, 1, pxy, f, NULL), FROND_OK);
  frond_interp *it = NULL;
  ck_assert_int_eq(frond_interp_create(&it, frond_scheme_ct_rbf_local, NULL), FROND_OK);
  ck_assert_int_ge(frond_interp_fit(it, p), 0);
  double c = frond_interp_c(it);
  frond_interp_destroy(&it);
  frond_points_destroy(&p);
  free(xy), free(pxy), free(f);
  return c;
}

START_TEST(local_c_ignores_point_order)
{
  /* past global_c_max c is the median over patches, which are chosen by
   * where they are: reversed or shuffled sites give the same c (by triangle
   * numbers, three orders gave three c's, 7% apart at 2e6 sites) */
  enum { N = 3000 };
  int *perm = malloc(sizeof(int) * N);
  double c0 = local_c_in_order(N, NULL, 1);
  ck_assert(c0 > 0 && isfinite(c0));
  for (int i = 0; i < N; i++) perm[i] = N - 1 - i;
  double c1 = local_c_in_order(N, perm, 1);
  unsigned long long st = 99;
  for (int i = N - 1; i > 0; i--) {
    int j = (int)(test_uniform(&st) * (i + 1)), t = perm[i];
    perm[i] = perm[j], perm[j] = t;
  }
  double c2 = local_c_in_order(N, perm, 1);
  free(perm);
  ck_assert_msg(c1 == c0 && c2 == c0, "c %.17g as drawn, %.17g reversed, %.17g shuffled", c0, c1,
                c2);
  /* and in any units: the same patches, c scaled with the sites, to
   * within what rounding does to Rippa's minimum on these flat cost curves
   * (the units, or OpenBLAS on one thread or two, moved it by up to 0.3%) */
  static const double scales[] = {1e-300, 1e-150, 1e50, 1e300};
  for (int k = 0; k < 4; k++) {
    double cs = local_c_in_order(N, NULL, scales[k]) / scales[k];
    ck_assert_msg(fabs(cs - c0) <= 1e-2 * c0, "c / scale %.17g at scale %g vs %.17g", cs,
                  scales[k], c0);
  }
}
END_TEST

START_TEST(ct_is_c1_across_edges)
{
  /* value and gradient from both sides of every interior edge, at 3 points */
  frond_points *p = sample(120, 5, 3);
  frond_interp *it = fitted(schemes[_i], p);
  const frond_mesh *m = frond_interp_mesh(it);
  const frond_index *tri = frond_mesh_triangles(m), *nb = frond_mesh_neighbors(m);
  const double *xy = frond_mesh_xy(m);
  double worst_v = 0, worst_g = 0;
  for (frond_index t = 0; t < frond_mesh_ntriangles(m); t++)
    for (int k = 0; k < 3; k++) {
      frond_index u = nb[3 * t + k];
      if (u < t) continue;
      frond_index a = tri[3 * t + (k + 1) % 3], b = tri[3 * t + (k + 2) % 3];
      double ex = xy[2 * b] - xy[2 * a], ey = xy[2 * b + 1] - xy[2 * a + 1];
      double len = hypot(ex, ey), nx = ey / len, ny = -ex / len, h = 1e-12 * len;
      for (int s = 1; s <= 3; s++) {
        double px = xy[2 * a] + ex * s / 4.0, py = xy[2 * a + 1] + ey * s / 4.0;
        double q[4] = {px - h * nx, py - h * ny, px + h * nx, py + h * ny}, v[2], g[4];
        frond_interp_eval(it, 2, q, v, g);
        worst_v = fmax(worst_v, fabs(v[0] - v[1]));
        worst_g = fmax(worst_g, hypot(g[0] - g[2], g[1] - g[3]));
      }
    }
  /* the points sit 2e-12 edge lengths apart, so even the steep cubics of thin
   * hull triangles change by far less than these bounds between them */
  ck_assert_msg(worst_v < 1e-10, "%s: value jump %g", schemes[_i], worst_v);
  ck_assert_msg(worst_g < 1e-7, "%s: gradient jump %g", schemes[_i], worst_g);
  frond_interp_destroy(&it);
  frond_points_destroy(&p);
}
END_TEST

START_TEST(outside_is_nan_unless_extrapolating)
{
  frond_points *p = sample(80, 7, 4);
  frond_interp *it = fitted("ct-rbf-local", p);
  ck_assert(frond_interp_c(it) > 0); /* one global Rippa run on 80 nodes */
  double q[4] = {1.5, 0.5, -0.2, -0.3}, v[2], g[4];
  ck_assert_int_eq(frond_interp_eval(it, 2, q, v, g), FROND_OK);
  ck_assert(isnan(v[0]) && isnan(v[1]) && isnan(g[0]));
  ck_assert_int_eq(frond_interp_set_option(it, "extrapolate", "1"), FROND_OK);
  ck_assert_int_ge(frond_interp_fit(it, p), 0);
  ck_assert_int_eq(frond_interp_eval(it, 2, q, v, g), FROND_OK);
  ck_assert(isfinite(v[0]) && isfinite(v[1]) && isfinite(g[0]) && isfinite(g[3]));
  /* function 4 is smooth: a short extrapolation stays close */
  ck_assert_double_eq_tol(v[0], test_function(4, 1.5, 0.5), 0.2);
  frond_interp_destroy(&it);
  frond_points_destroy(&p);
}
END_TEST

/* Boundary edge e of mesh m (an edge slot 3 t + k with no neighbour): its
 * ends a, b in counter-clockwise order; 0 for an interior slot. */
static int boundary_edge(const frond_mesh *m, frond_index e, const double **a, const double **b)
{
  if (frond_mesh_neighbors(m)[e] >= 0) return 0;
  const frond_index *v = frond_mesh_triangles(m) + 3 * (e / 3);
  *a = frond_mesh_xy(m) + 2 * v[(e % 3 + 1) % 3];
  *b = frond_mesh_xy(m) + 2 * v[(e % 3 + 2) % 3];
  return 1;
}

START_TEST(global_hybrid_extrapolates_with_its_rbf)
{
  /* outside the hull ct-rbf-global follows its global RBF (the rbf scheme's):
   * its value at the nearest boundary point plus the RBF's change from there,
   * so that outside values differ from the RBF's by what the hybrid and the
   * RBF differ by on the boundary, and gradients are the RBF's */
  frond_points *p = sample(60, 8, 4);
  frond_interp *ct = NULL, *rbf = NULL, *inner = fitted("ct-rbf-global", p);
  /* the hybrid's default MQ has a linear polynomial (linear precision) */
  frond_interp_create(&rbf, frond_scheme_rbf, NULL);
  frond_interp_set_option(rbf, "degree", "1");
  ck_assert_int_ge(frond_interp_fit(rbf, p), 0);
  frond_interp_create(&ct, frond_scheme_ct_rbf_global, NULL);
  frond_interp_set_option(ct, "extrapolate", "1");
  ck_assert_int_ge(frond_interp_fit(ct, p), 0);
  double q[4] = {1.3, 0.4, 0.5, -0.25}, a[2], b[2], ga[4], gb[4];
  frond_interp_eval(ct, 2, q, a, ga);
  frond_interp_eval(rbf, 2, q, b, gb);
  for (int k = 0; k < 4; k++) ck_assert_double_eq_tol(ga[k], gb[k], 1e-12);
  /* the largest difference of the hybrid and the RBF along the boundary,
   * sampled 1e-9 inside it at 64 points per edge, bounds the outside one */
  const frond_mesh *m = frond_interp_mesh(inner);
  double gap = 0;
  for (frond_index e = 0; e < 3 * frond_mesh_ntriangles(m); e++) {
    const double *pa, *pb;
    if (!boundary_edge(m, e, &pa, &pb)) continue;
    double ex = pb[0] - pa[0], ey = pb[1] - pa[1], len = hypot(ex, ey);
    for (int k = 0; k <= 64; k++) {
      double t = k / 64.0, pt[2] = {pa[0] + t * ex + 1e-9 * ey / len * -1,
                                     pa[1] + t * ey + 1e-9 * ex / len};
      double u, w;
      frond_interp_eval(inner, 1, pt, &u, NULL);
      frond_interp_eval(rbf, 1, pt, &w, NULL);
      if (!isnan(u)) gap = fmax(gap, fabs(u - w));
    }
  }
  for (int k = 0; k < 2; k++)
    ck_assert_msg(fabs(a[k] - b[k]) <= 1.05 * gap + 1e-12, "outside %g, RBF %g, boundary gap %g",
                  a[k], b[k], gap);
  frond_interp_destroy(&inner);
  /* the same c, reported by both */
  ck_assert(frond_interp_c(ct) > 0);
  ck_assert_double_eq_tol(frond_interp_c(ct), frond_interp_c(rbf), 1e-12);
  frond_interp_destroy(&ct);
  frond_interp_destroy(&rbf);
  frond_points_destroy(&p);
}
END_TEST

START_TEST(user_gradients_reproduce_a_cubic)
{
  /* exact vertex and midpoint gradients of a cubic: the full CT element is exact */
  frond_index n = 60;
  double *xy = test_random_sites(n, 9), f[60], g[120];
#define CUBIC(x, y) (1 + (x) - 2 * (y) + (x) * (y) + 0.5 * (x) * (x) * (x) - (x) * (y) * (y))
  for (int i = 0; i < n; i++) {
    double x = xy[2 * i], y = xy[2 * i + 1];
    f[i] = CUBIC(x, y);
    g[2 * i] = 1 + y + 1.5 * x * x - y * y;
    g[2 * i + 1] = -2 + x - 2 * x * y;
  }
  frond_mesh *m = NULL;
  ck_assert_int_eq(frond_mesh_delaunay(&m, n, xy, FROND_DELAUNAY_INCREMENTAL, NULL), FROND_OK);
  frond_index nt = frond_mesh_ntriangles(m);
  const frond_index *tri = frond_mesh_triangles(m);
  double *mid = malloc(sizeof(double) * 6 * nt);
  for (frond_index t = 0; t < nt; t++)
    for (int k = 0; k < 3; k++) {
      frond_index a = tri[3 * t + (k + 1) % 3], b = tri[3 * t + (k + 2) % 3];
      double x = 0.5 * (xy[2 * a] + xy[2 * b]), y = 0.5 * (xy[2 * a + 1] + xy[2 * b + 1]);
      mid[6 * t + 2 * k] = 1 + y + 1.5 * x * x - y * y;
      mid[6 * t + 2 * k + 1] = -2 + x - 2 * x * y;
    }
  frond_interp *it = NULL;
  frond_interp_create(&it, frond_scheme_ct_user, NULL);
  frond_interp_set_gradients(it, g, mid);
  ck_assert_int_eq(frond_interp_fit_mesh(it, m, f), FROND_OK);
  double *q = test_random_sites(300, 10), v[300];
  frond_interp_eval(it, 300, q, v, NULL);
  for (int i = 0; i < 300; i++)
    if (!isnan(v[i])) ck_assert_double_eq_tol(v[i], CUBIC(q[2 * i], q[2 * i + 1]), 1e-11);
  frond_interp_destroy(&it);
  frond_mesh_destroy(&m);
  free(mid);
  free(xy);
  free(q);
}
END_TEST

START_TEST(options_and_errors)
{
  frond_interp *it = NULL;
  ck_assert_int_eq(frond_interp_create(&it, NULL, NULL), FROND_OK);
  ck_assert_int_eq(frond_interp_set_option(it, "local.neighbors", "8"), FROND_OK);
  ck_assert_int_eq(frond_interp_set_option(it, "local.neighbors", "0"), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_interp_set_option(it, "extrapolate", "maybe"), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_interp_set_option(it, "delaunay", "qhull"), FROND_OK);
  ck_assert_int_eq(frond_interp_set_option(it, "delaunay", "magic"), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_interp_set_option(it, "element", "reduced"), FROND_OK);
  ck_assert_int_eq(frond_interp_set_option(it, "kernel", "phs3"), FROND_OK);
  ck_assert_int_eq(frond_interp_set_option(it, "kernel", "nope"), FROND_ERR_UNKNOWN_NAME);
  ck_assert_int_eq(frond_interp_set_option(it, "bogus", "1"), FROND_ERR_UNKNOWN_NAME);
  ck_assert_ptr_nonnull(strstr(frond_interp_last_message(it), "bogus"));
  double q[2] = {0.5, 0.5}, v;
  ck_assert_int_eq(frond_interp_eval(it, 1, q, &v, NULL), FROND_ERR_STATE);
  /* collinear sites cannot be triangulated */
  double line[8] = {0, 0, 1, 1, 2, 2, 3, 3}, f[4] = {1, 2, 3, 4};
  frond_points *p = NULL;
  frond_points_create(&p, 4, 1, line, f, NULL);
  ck_assert_int_lt(frond_interp_fit(it, p), 0);
  ck_assert_ptr_nonnull(strstr(frond_interp_last_message(it), "collinear"));
  frond_points_destroy(&p);
  frond_interp_destroy(&it);
  frond_interp_destroy(&it);
  /* an option the scheme does not read is refused, naming it */
  static const struct {
    const char *scheme, *key, *value;
  } unread[] = {{"linear", "kernel", "tps"},         {"ct-nielson", "rippa.cmin", "5"},
                {"ct-lsq", "solver", "lu"},          {"ct-user", "shape", "franke"},
                {"linear", "rippa.norm", "2"},       {"ct-nielson", "tsvd.tol", "1e-10"},
                {"ct-rbf-global", "local.neighbors", "8"}, {"linear", "element", "reduced"},
                {"rbf", "delaunay", "qhull"},        {"rbf", "local.per_patch_c", "1"}};
  for (size_t k = 0; k < sizeof unread / sizeof unread[0]; k++) {
    ck_assert_int_eq(frond_interp_create(&it, frond_scheme_by_name(unread[k].scheme), NULL),
                     FROND_OK);
    ck_assert_msg(frond_interp_set_option(it, unread[k].key, unread[k].value) == FROND_ERR_INVALID,
                  "%s took %s", unread[k].scheme, unread[k].key);
    ck_assert_msg(strstr(frond_interp_last_message(it), unread[k].key), "%s: %s", unread[k].key,
                  frond_interp_last_message(it));
    frond_interp_destroy(&it);
  }
  ck_assert_int_eq(frond_interp_create(&it, frond_scheme_linear, NULL), FROND_OK);
  ck_assert_int_eq(frond_interp_set_kernel(it, frond_kernel_tps), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_interp_set_c(it, 0.5), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_interp_set_option(it, "extrapolate", "1"), FROND_OK);
  ck_assert_int_eq(frond_interp_set_option(it, "delaunay", "qhull"), FROND_OK);
  frond_interp_destroy(&it);
  /* the global hybrid reads Rippa's interval: an empty one is refused at the fit */
  ck_assert_int_eq(frond_interp_create(&it, frond_scheme_ct_rbf_global, NULL), FROND_OK);
  ck_assert_int_eq(frond_interp_set_option(it, "rippa.cmin", "5"), FROND_OK);
  ck_assert_int_eq(frond_interp_set_option(it, "rippa.cmax", "1"), FROND_OK);
  frond_points *sp = sample(60, 5, 1);
  ck_assert_int_lt(frond_interp_fit(it, sp), 0);
  ck_assert_ptr_nonnull(strstr(frond_interp_last_message(it), "empty interval"));
  frond_points_destroy(&sp);
  frond_interp_destroy(&it);
  ck_assert_ptr_nonnull(frond_scheme_by_name("linear"));
  ck_assert_ptr_null(frond_scheme_by_name("no-such-scheme"));
}
END_TEST

/* Every scheme gives the same answer in any units: sites and queries scaled
 * by s from 2^-1000 to 2^990 (values unchanged, gradients times 1/s), the
 * RMS errors of values and gradients against Franke's function within 2x
 * of the unscaled run's, the same queries outside the hull, and with
 * --extrapolate values there too.  ct-user gets its gradients scaled, and
 * ct-rbf-local a fixed c scaled with the sites. */
static const double unit_scales[] = {0x1p-1000, 1e-300, 1e-150, 1e-100, 1e-80,
                                     1e-12,     1e20,   1e50,   1e200,  0x1p+990};
enum { NSCALES = sizeof unit_scales / sizeof unit_scales[0], SCALE_N = 200, SCALE_M = 400 };

typedef struct scaled_run {
  double v[SCALE_M], g[2 * SCALE_M];
  double err_v, err_g; /* RMS against Franke inside the hull */
  int outside;         /* queries where the value is NaN */
} scaled_run;

static void run_scaled(const char *scheme, double s, int extrapolate, int fixed_c, scaled_run *r)
{
  double *xy = test_random_sites(SCALE_N, 41), *q = test_random_sites(SCALE_M, 42);
  double f[SCALE_N], g[2 * SCALE_N];
  for (int i = 0; i < SCALE_N; i++) {
    double x = xy[2 * i], y = xy[2 * i + 1], h = 1e-6;
    f[i] = test_function(1, x, y);
    g[2 * i] = (test_function(1, x + h, y) - test_function(1, x - h, y)) / (2 * h) / s;
    g[2 * i + 1] = (test_function(1, x, y + h) - test_function(1, x, y - h)) / (2 * h) / s;
  }
  for (int i = 0; i < 2 * SCALE_N; i++) xy[i] *= s;
  for (int i = 0; i < 2 * SCALE_M; i++) q[i] = (-0.05 + 1.1 * q[i]) * s;
  frond_points *p = NULL;
  ck_assert_int_eq(frond_points_create(&p, SCALE_N, 1, xy, f, NULL), FROND_OK);
  frond_interp *it = NULL;
  ck_assert_int_eq(frond_interp_create(&it, frond_scheme_by_name(scheme), NULL), FROND_OK);
  if (extrapolate) ck_assert_int_eq(frond_interp_set_option(it, "extrapolate", "1"), FROND_OK);
  if (fixed_c) ck_assert_int_eq(frond_interp_set_c(it, 0.25 * s), FROND_OK);
  if (!strcmp(scheme, "ct-user")) ck_assert_int_eq(frond_interp_set_gradients(it, g, NULL), 0);
  frond_status st = frond_interp_fit(it, p);
  ck_assert_msg(st >= 0, "%s at scale %g: %s", scheme, s, frond_interp_last_message(it));
  st = frond_interp_eval(it, SCALE_M, q, r->v, r->g);
  ck_assert_msg(st >= 0, "%s at scale %g: eval: %s", scheme, s, frond_interp_last_message(it));
  double ev = 0, eg = 0;
  int in = 0;
  r->outside = 0;
  for (int i = 0; i < SCALE_M; i++) {
    if (isnan(r->v[i])) {
      r->outside++;
      continue;
    }
    double x = q[2 * i] / s, y = q[2 * i + 1] / s, h = 1e-6;
    double gx = (test_function(1, x + h, y) - test_function(1, x - h, y)) / (2 * h);
    double gy = (test_function(1, x, y + h) - test_function(1, x, y - h)) / (2 * h);
    ev += pow(r->v[i] - test_function(1, x, y), 2);
    eg += pow(r->g[2 * i] * s - gx, 2) + pow(r->g[2 * i + 1] * s - gy, 2);
    in++;
  }
  ck_assert_int_gt(in, SCALE_M / 2);
  r->err_v = sqrt(ev / in);
  r->err_g = sqrt(eg / in);
  frond_interp_destroy(&it);
  frond_points_destroy(&p);
  free(xy), free(q);
}

static const char *const all_schemes[] = {"ct-rbf-local", "ct-rbf-global", "ct-nielson", "ct-lsq",
                                          "ct-user",      "linear",        "rbf",    "pu-rbf"};

START_TEST(scale_invariance)
{
  const char *scheme = all_schemes[_i];
  for (int variant = 0; variant < 3; variant++) {
    int extrapolate = variant == 1, fixed_c = variant == 2;
    if (fixed_c && strncmp(scheme, "ct-rbf", 6) && strcmp(scheme, "rbf")) continue;
    if (extrapolate && !strcmp(scheme, "rbf")) continue;
    scaled_run one, r;
    run_scaled(scheme, 1.0, extrapolate, fixed_c, &one);
    ck_assert(isfinite(one.err_v) && isfinite(one.err_g));
    for (int k = 0; k < NSCALES; k++) {
      double s = unit_scales[k];
      run_scaled(scheme, s, extrapolate, fixed_c, &r);
      ck_assert_msg(r.outside == one.outside, "%s (variant %d) at scale %g: %d outside, not %d",
                    scheme, variant, s, r.outside, one.outside);
      ck_assert_msg(r.err_v <= 2 * one.err_v + 1e-14,
                    "%s (variant %d) at scale %g: value RMS %g against %g", scheme, variant, s,
                    r.err_v, one.err_v);
      ck_assert_msg(r.err_g <= 2 * one.err_g + 1e-12,
                    "%s (variant %d) at scale %g: gradient RMS %g against %g", scheme, variant, s,
                    r.err_g, one.err_g);
    }
  }
}
END_TEST

/* With extrapolation every triangulated scheme is continuous across the
 * boundary of its triangulation: points 1e-9 inside and outside the middle
 * of each boundary edge differ by what the slope makes of 2e-9 (the
 * extrapolant used to jump by up to 0.05 for CT, 0.34 for linear); and
 * values inside are those without extrapolation. */
START_TEST(extrapolation_is_continuous)
{
  const char *scheme = schemes[_i];
  if (!frond_scheme_is_triangulated(frond_scheme_by_name(scheme))) return; /* tests/test_pu.c */
  frond_points *p = sample(300, 21, 1);
  for (int pass = 0; pass < 2; pass++) {
    frond_interp *it = NULL, *plain = NULL;
    ck_assert_int_eq(frond_interp_create(&it, frond_scheme_by_name(scheme), NULL), FROND_OK);
    ck_assert_int_eq(frond_interp_set_option(it, "extrapolate", "1"), FROND_OK);
    ck_assert_int_ge(frond_interp_fit(it, p), 0);
    plain = fitted(scheme, p);
    const frond_mesh *m = frond_interp_mesh(it);
    double worst = 0;
    int edges = 0;
    for (frond_index e = 0; e < 3 * frond_mesh_ntriangles(m); e++) {
      const double *a, *b;
      if (!boundary_edge(m, e, &a, &b)) continue;
      double ex = b[0] - a[0], ey = b[1] - a[1], len = hypot(ex, ey);
      /* counter-clockwise triangles: the outward normal is (ey, -ex) */
      double nx = ey / len, ny = -ex / len, mx = 0.5 * (a[0] + b[0]), my = 0.5 * (a[1] + b[1]);
      double q[4] = {mx - 1e-9 * nx, my - 1e-9 * ny, mx + 1e-9 * nx, my + 1e-9 * ny}, val[2], v0;
      ck_assert_int_eq(frond_interp_eval(it, 2, q, val, NULL), FROND_OK);
      ck_assert_int_eq(frond_interp_eval(plain, 1, q, &v0, NULL), FROND_OK);
      ck_assert_msg(val[0] == v0, "%s: extrapolation changed a value inside", scheme);
      worst = fmax(worst, fabs(val[1] - val[0]));
      edges++;
    }
    ck_assert_int_gt(edges, 10);
    ck_assert_msg(worst < 1e-6, "%s: a jump of %g across the boundary", scheme, worst);
    frond_interp_destroy(&it);
    frond_interp_destroy(&plain);
  }
  frond_points_destroy(&p);
}
END_TEST

/* Two sites 1e-15 apart with different values: the triangulated schemes
 * refuse them as coincident (ct-nielson gave 1e13 at the centre), at any
 * units; 1e-9 of the extent apart they are taken.  rbf warns and
 * truncates. */
START_TEST(near_coincident_sites)
{
  const int n = 51;
  for (int scale = 0; scale < 2; scale++) {
    double s = scale ? 1e-200 : 1.0, gap[2] = {1e-15, 1e-9};
    for (int g = 0; g < 2; g++) {
      double *xy = test_random_sites(n, 77), f[51];
      for (int i = 0; i < n; i++) f[i] = sin(3 * xy[2 * i]) * cos(2 * xy[2 * i + 1]);
      xy[2 * 50] = xy[2 * 7] + gap[g];
      xy[2 * 50 + 1] = xy[2 * 7 + 1];
      f[50] = f[7] + 0.5;
      for (int i = 0; i < 2 * n; i++) xy[i] *= s;
      frond_points *p = NULL;
      ck_assert_int_eq(frond_points_create(&p, n, 1, xy, f, NULL), FROND_OK);
      for (size_t k = 0; k < NSCHEMES; k++) {
        frond_interp *it = NULL;
        ck_assert_int_eq(frond_interp_create(&it, frond_scheme_by_name(schemes[k]), NULL), 0);
        frond_status st = frond_interp_fit(it, p);
        if (!strcmp(schemes[k], "rbf")) {
          ck_assert_int_ge(st, 0);
        } else if (g == 0) {
          ck_assert_msg(st == FROND_ERR_DUPLICATE, "%s took sites 1e-15 apart", schemes[k]);
          ck_assert_ptr_nonnull(strstr(frond_interp_last_message(it), "sites 7 and 50"));
        } else {
          ck_assert_msg(st >= 0, "%s: %s", schemes[k], frond_interp_last_message(it));
        }
        frond_interp_destroy(&it);
      }
      frond_points_destroy(&p);
      free(xy);
    }
  }
}
END_TEST

/* The configurations the predicates lost to underflow: a square of side
 * 3e-100 and a centre site interpolate linearly (0.5 half way), and a
 * square of side 1e-200 is no collinear set. */
START_TEST(tiny_squares)
{
  double xy[10] = {0, 0, 3e-100, 0, 0, 3e-100, 3e-100, 3e-100, 1e-100, 2e-100};
  double f[5] = {0, 0, 0, 0, 1}, q[2] = {1e-100, 1e-100}, v;
  frond_points *p = NULL;
  ck_assert_int_eq(frond_points_create(&p, 5, 1, xy, f, NULL), FROND_OK);
  frond_interp *it = fitted("linear", p);
  ck_assert_int_eq(frond_interp_eval(it, 1, q, &v, NULL), FROND_OK);
  /* (1e-100, 1e-100) lies in the triangle (0,0), (3e-100,0), (1e-100,2e-100) half way
   * up to the centre site: 0.5 */
  ck_assert_double_eq_tol(v, 0.5, 1e-12);
  frond_interp_destroy(&it);
  frond_points_destroy(&p);
  double sq[8] = {0, 0, 1e-200, 0, 0, 1e-200, 1e-200, 1e-200};
  frond_mesh *m = NULL;
  frond_error err;
  ck_assert_msg(frond_mesh_delaunay(&m, 4, sq, FROND_DELAUNAY_INCREMENTAL, &err) == FROND_OK,
                "%s", err.message);
  ck_assert_int_eq(frond_mesh_ntriangles(m), 2);
  ck_assert_int_eq(frond_mesh_validate(m, 1, NULL), FROND_OK);
  frond_mesh_destroy(&m);
  /* subnormal coordinates: still exact */
  double sub[8] = {0, 0, 0x1p-1070, 0, 0, 0x1p-1070, 0x1p-1070, 0x1p-1070};
  ck_assert_int_eq(frond_mesh_delaunay(&m, 4, sub, FROND_DELAUNAY_INCREMENTAL, NULL), FROND_OK);
  ck_assert_int_eq(frond_mesh_ntriangles(m), 2);
  frond_mesh_destroy(&m);
  double col[6] = {0, 0, 1e-200, 1e-200, 2e-200, 2e-200};
  ck_assert_int_eq(frond_mesh_delaunay(&m, 3, col, FROND_DELAUNAY_INCREMENTAL, &err),
                   FROND_ERR_INVALID);
  ck_assert_ptr_nonnull(strstr(err.message, "collinear"));
}
END_TEST

/* Two threads fit and evaluate different objects at once and get the
 * serial results, bit for bit, for every scheme (the library keeps no
 * shared mutable state). */
typedef struct thread_job {
  const char *scheme;
  unsigned long long seed;
  double val[300], grad[600];
  int status;
} thread_job;

static void *run_job(void *arg)
{
  thread_job *j = arg;
  frond_points *p = sample(250, j->seed, 1);
  double *q = test_random_sites(300, j->seed + 1);
  frond_interp *it = NULL;
  j->status = frond_interp_create(&it, frond_scheme_by_name(j->scheme), NULL);
  if (j->status >= 0) j->status = frond_interp_fit(it, p);
  if (j->status >= 0) j->status = frond_interp_eval(it, 300, q, j->val, j->grad);
  frond_interp_destroy(&it);
  frond_points_destroy(&p);
  free(q);
  return NULL;
}

START_TEST(two_threads_bit_identical)
{
  const char *scheme = schemes[_i];
  thread_job serial[2] = {{scheme, 31, {0}, {0}, 0}, {scheme, 47, {0}, {0}, 0}};
  thread_job both[2] = {{scheme, 31, {0}, {0}, 0}, {scheme, 47, {0}, {0}, 0}};
  for (int k = 0; k < 2; k++) run_job(&serial[k]);
  for (int round = 0; round < 3; round++) {
    pthread_t t[2];
    for (int k = 0; k < 2; k++) ck_assert_int_eq(pthread_create(&t[k], NULL, run_job, &both[k]), 0);
    for (int k = 0; k < 2; k++) ck_assert_int_eq(pthread_join(t[k], NULL), 0);
    for (int k = 0; k < 2; k++) {
      ck_assert_msg(serial[k].status >= 0 && both[k].status == serial[k].status, "%s: status %d",
                    scheme, both[k].status);
      ck_assert_msg(!memcmp(serial[k].val, both[k].val, sizeof serial[k].val) &&
                        !memcmp(serial[k].grad, both[k].grad, sizeof serial[k].grad),
                    "%s: a concurrent run differs from the serial one", scheme);
    }
  }
}
END_TEST

/* The threads option of every scheme: refused out of range, results equal
 * to the default's bit for bit, the caller's OpenMP setting untouched. */
START_TEST(threads_option)
{
  const char *scheme = schemes[_i];
  frond_points *p = sample(400, 91, 1);
  double *q = test_random_sites(5000, 92), *a = malloc(sizeof(double) * 5000),
         *b = malloc(sizeof(double) * 5000);
  frond_interp *one = NULL, *dflt = fitted(scheme, p);
  ck_assert_int_eq(frond_interp_create(&one, frond_scheme_by_name(scheme), NULL), FROND_OK);
  ck_assert_int_eq(frond_interp_set_option(one, "threads", "1025"), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_interp_set_option(one, "threads", "1"), FROND_OK);
#ifdef _OPENMP
  omp_set_num_threads(2);
#endif
  ck_assert_int_ge(frond_interp_fit(one, p), 0);
  ck_assert_int_ge(frond_interp_eval(one, 5000, q, a, NULL), 0);
#ifdef _OPENMP
  ck_assert_int_eq(omp_get_max_threads(), 2);
#endif
  ck_assert_int_ge(frond_interp_eval(dflt, 5000, q, b, NULL), 0);
  ck_assert_msg(!memcmp(a, b, sizeof(double) * 5000), "%s: threads=1 changed the values", scheme);
  frond_interp_destroy(&one);
  frond_interp_destroy(&dflt);
  frond_points_destroy(&p);
  free(q), free(a), free(b);
}
END_TEST

static Suite *suite(void)
{
  Suite *s = suite_create("interp");
  TCase *t = tcase_create("interp");
  tcase_set_timeout(t, 120);
  tcase_add_loop_test(t, exact_at_sites, 0, NSCHEMES);
  tcase_add_test(t, ct_beats_linear);
  tcase_add_test(t, local_patches_beyond_the_global_rippa_limit);
  tcase_add_test(t, flat_patches_not_left_to_lu);
  tcase_add_test(t, local_c_ignores_point_order);
  tcase_add_loop_test(t, ct_is_c1_across_edges, 0, 4);
  tcase_add_test(t, outside_is_nan_unless_extrapolating);
  tcase_add_test(t, user_gradients_reproduce_a_cubic);
  tcase_add_test(t, global_hybrid_extrapolates_with_its_rbf);
  tcase_add_test(t, options_and_errors);
  tcase_add_loop_test(t, scale_invariance, 0, sizeof all_schemes / sizeof all_schemes[0]);
  tcase_add_test(t, tiny_squares);
  tcase_add_test(t, near_coincident_sites);
  tcase_add_loop_test(t, extrapolation_is_continuous, 0, NSCHEMES);
  tcase_add_loop_test(t, two_threads_bit_identical, 0, NSCHEMES);
  tcase_add_loop_test(t, threads_option, 0, NSCHEMES);
  suite_add_tcase(s, t);
  return s;
}

int main(void) { return test_run_suite(suite()); }
