/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The leaf pipeline (frond/leaf.h): exact on noiseless quadratic scans,
 * the plane frame, invariance under rigid motion and scaling, accuracy
 * against the synthetic leaf's truth, areas, outlines, outliers, the petiole
 * trim, the fold test, nodes, given boundaries, roles, the display surface,
 * the output files, errors, and droplets on the fitted leaf.
 *
 * Scans are made here (noiseless height fields over an ellipse or an L,
 * moved into "scanner" coordinates) or by frond_synth_leaf.  Where the fit
 * scheme cannot matter to the property tested, ct-lsq stands in for the
 * default ct-rbf-local: it fits in milliseconds where the default's shape
 * search takes most of a second. */
#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <math.h>
#include <pthread.h>
#ifdef _OPENMP
#include <omp.h>
#endif
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "testutil.h"

/* ---- helpers ------------------------------------------------------------------------ */

typedef double (*height_fn)(double x, double y);

/* R = Rz(a) Ry(b) Rx(c), row-major. */
static void rotation(double a, double b, double c, double R[9])
{
  double Z[9] = {cos(a), -sin(a), 0, sin(a), cos(a), 0, 0, 0, 1};
  double Y[9] = {cos(b), 0, sin(b), 0, 1, 0, -sin(b), 0, cos(b)};
  double X[9] = {1, 0, 0, 0, cos(c), -sin(c), 0, sin(c), cos(c)}, T[9];
  for (int i = 0; i < 9; i++) {
    T[i] = 0;
    for (int k = 0; k < 3; k++) T[i] += Z[3 * (i / 3) + k] * Y[3 * k + i % 3];
  }
  for (int i = 0; i < 9; i++) {
    R[i] = 0;
    for (int k = 0; k < 3; k++) R[i] += T[3 * (i / 3) + k] * X[3 * k + i % 3];
  }
}

/* p <- s R p + t for n points. */
static void move(frond_index n, double *p, const double R[9], const double t[3], double s)
{
  for (frond_index i = 0; i < n; i++) {
    double q[3] = {p[3 * i], p[3 * i + 1], p[3 * i + 2]};
    for (int k = 0; k < 3; k++)
      p[3 * i + k] = s * (R[3 * k] * q[0] + R[3 * k + 1] * q[1] + R[3 * k + 2] * q[2]) + t[k];
  }
}

/* The standard scanner pose of the hand-made scans. */
static void to_scanner(frond_index n, double *p)
{
  double R[9], t[3] = {120, -40, 300};
  rotation(0.7, 0.4, -0.3, R);
  move(n, p, R, t, 1);
}

/* A jittered grid (spacing h, jitter jit h) over the ellipse (x/a)^2 + (y/b)^2 <= 1,
 * heights f, in pairs (p, -p): with an even f the least-squares plane is the
 * xy-plane to rounding, so f is a quadratic in the pipeline's frame too (a
 * quadratic seen from a tilted plane is not a polynomial). */
static double *ellipse_scan(double a, double b, double h, double jit, height_fn f,
                            unsigned long long seed, frond_index *n)
{
  int nx = (int)(a / h) + 1, ny = (int)(b / h) + 1;
  double *p = malloc(sizeof(double) * 6 * (size_t)(2 * nx + 1) * (size_t)(ny + 1));
  frond_index m = 0;
  p[0] = p[1] = 0, p[2] = f(0, 0), m = 1;
  for (int j = 0; j <= ny; j++)
    for (int i = -nx; i <= nx; i++) {
      if (j == 0 && i <= 0) continue;
      double x = (i + jit * (test_uniform(&seed) - 0.5)) * h;
      double y = (j + jit * (test_uniform(&seed) - 0.5)) * h;
      if (j == 0) y = 0; /* the middle row on the axis: its mirror is the other half */
      if ((x / a) * (x / a) + (y / b) * (y / b) > 1) continue;
      for (int s = 1; s >= -1; s -= 2) {
        p[3 * m] = s * x, p[3 * m + 1] = s * y, p[3 * m + 2] = f(s * x, s * y);
        m++;
      }
    }
  *n = m;
  return p;
}

static double quadratic(double x, double y)
{
  return 1.5 + 0.004 * x * x + 0.003 * x * y - 0.006 * y * y;
}
static double flat(double x, double y) { (void)x, (void)y; return 0; }
static const double CAP_K = 0.02; /* the paraboloid cap z = k r^2 */
static double cap(double x, double y) { return CAP_K * (x * x + y * y); }

/* A synthetic leaf: defaults but for the seed, points, outliers and petiole. */
typedef struct synth {
  frond_index n;
  double *xyz, *truth, sigma;
} synth;

static synth make_synth(uint64_t seed, frond_index points, frond_index outliers, double petiole)
{
  frond_synth_leaf_options o;
  frond_synth_leaf_defaults(&o);
  o.seed = seed;
  if (points > 0) o.points = points;
  o.outliers = outliers;
  o.petiole = petiole;
  synth s;
  frond_error err;
  ck_assert_msg(frond_synth_leaf(&o, &s.n, &s.xyz, &s.truth, &s.sigma, &err) == FROND_OK, "synth: %s",
                err.message);
  return s;
}

static void free_synth(synth *s) { free(s->xyz), free(s->truth); }

/* A leaf with options (key, value pairs, NULL-terminated), run on the scan;
 * the run must succeed (warnings allowed). */
static frond_leaf *run_opts(frond_index n, const double *xyz, const char *const *opts)
{
  frond_leaf *L = NULL;
  ck_assert_int_eq(frond_leaf_create(&L, NULL), FROND_OK);
  for (int i = 0; opts && opts[i]; i += 2)
    ck_assert_msg(frond_leaf_set_option(L, opts[i], opts[i + 1]) == FROND_OK, "%s=%s: %s", opts[i],
                  opts[i + 1], frond_leaf_last_message(L));
  frond_status st = frond_leaf_run(L, n, xyz);
  ck_assert_msg(st >= 0, "run: %s", frond_leaf_last_message(L));
  ck_assert_ptr_nonnull(frond_leaf_report_of(L));
  return L;
}

#define OPTS(...) ((const char *const[]){__VA_ARGS__, NULL})
static const char *const FAST[] = {"scheme", "ct-lsq", NULL};

static int rel_close(double a, double b, double tol) { return fabs(a - b) <= tol * fmax(fabs(a), fabs(b)); }

/* For each mesh vertex, the kept point it sits on (-1: none). */
/* Each mesh vertex's kept point: frond_leaf_node_sources(), checked to be
 * the point itself or, for a vertex moved out to the blade's edge, on the
 * mesh's boundary within margin_gap of it (-1 otherwise). */
static frond_index *node_points(const frond_leaf *L)
{
  const frond_mesh *m = frond_leaf_mesh(L);
  frond_index nn = frond_mesh_npoints(m), np = frond_leaf_npoints(L);
  const double *xy = frond_mesh_xy(m), *uvw = frond_leaf_points_uvw(L);
  const frond_index *src = frond_leaf_node_sources(L);
  double gap = frond_leaf_report_of(L)->margin_gap;
  frond_index *at = malloc(sizeof *at * (size_t)nn);
  for (frond_index k = 0; k < nn; k++) {
    frond_index i = src[k];
    at[k] = -1;
    if (i < 0 || i >= np) continue;
    double d = hypot(uvw[3 * i] - xy[2 * k], uvw[3 * i + 1] - xy[2 * k + 1]);
    if (d == 0 || d <= gap * (1 + 1e-9)) at[k] = i;
  }
  return at;
}

/* Whether mesh vertex k sits on its own point (not moved to the edge). */
static int on_its_point(const frond_leaf *L, frond_index k, frond_index i)
{
  const double *xy = frond_mesh_xy(frond_leaf_mesh(L)), *uvw = frond_leaf_points_uvw(L);
  return uvw[3 * i] == xy[2 * k] && uvw[3 * i + 1] == xy[2 * k + 1];
}

static double polygon_area(frond_index n, const double *uv)
{
  double a = 0;
  for (frond_index i = 0, j = n - 1; i < n; j = i++) a += uv[2 * j] * uv[2 * i + 1] - uv[2 * i] * uv[2 * j + 1];
  return 0.5 * a;
}

/* Distance from (x, y) to the polygon's edges. */
static double polygon_distance(frond_index n, const double *uv, double x, double y)
{
  double best = INFINITY;
  for (frond_index i = 0, j = n - 1; i < n; j = i++) {
    double ex = uv[2 * i] - uv[2 * j], ey = uv[2 * i + 1] - uv[2 * j + 1];
    double q = fmin(1, fmax(0, ((x - uv[2 * j]) * ex + (y - uv[2 * j + 1]) * ey) / (ex * ex + ey * ey)));
    best = fmin(best, hypot(x - uv[2 * j] - q * ex, y - uv[2 * j + 1] - q * ey));
  }
  return best;
}

static int in_polygon(frond_index n, const double *uv, double x, double y)
{
  int in = 0;
  for (frond_index i = 0, j = n - 1; i < n; j = i++)
    if ((uv[2 * i + 1] > y) != (uv[2 * j + 1] > y) &&
        x < (uv[2 * j] - uv[2 * i]) * (y - uv[2 * i + 1]) / (uv[2 * j + 1] - uv[2 * i + 1]) + uv[2 * i])
      in = !in;
  return in;
}

/* ---- 1. exactness ------------------------------------------------------------------- */

/* A noiseless quadratic: the smoothed node values are local quadratic fits
 * of points on the quadratic, hence exact, and so is the noise floor. */
START_TEST(quadratic_scan_is_reproduced)
{
  frond_index n;
  double *p = ellipse_scan(32, 20, 1.0, 0.6, quadratic, 7, &n);
  to_scanner(n, p);
  ck_assert_int_gt(n, 1900);
  /* 0: defaults; 1: quadratic augmentation of the local RBF gradients; 2: ct-lsq */
  const char *const *opts[3] = {NULL, OPTS("fit.degree", "2"), FAST};
  frond_leaf *L = run_opts(n, p, opts[_i]);
  const frond_leaf_report *r = frond_leaf_report_of(L);
  ck_assert_int_gt(r->points_tested, n / 2);
  /* node values: each equals its scan point's height up to rounding of a
   * well-conditioned 6x6 solve (heights ~10, rounding ~1e-14) */
  frond_index *at = node_points(L), nn = frond_mesh_npoints(frond_leaf_mesh(L));
  const double *uvw = frond_leaf_points_uvw(L), *nv = frond_leaf_node_values(L);
  /* (the nodes moved out to the edge are local quadratics there, exact as
   * well, but off the scan) */
  frond_index own = 0;
  for (frond_index k = 0; k < nn; k++) {
    ck_assert_int_ge(at[k], 0);
    if (!on_its_point(L, k, at[k])) continue;
    own++;
    ck_assert_msg(fabs(nv[k] - uvw[3 * at[k] + 2]) < 1e-9 * r->height_range, "node %lld: %g vs %g",
                  (long long)k, nv[k], uvw[3 * at[k] + 2]);
  }
  ck_assert_int_gt(own, nn / 2);
  free(at);
  /* the noise floor is rounding: leave-one-out quadratics of exact data */
  ck_assert_double_lt(r->noise_floor, 1e-10);
  /* With exact node values the surface's error is the gradient estimator's.
   * The default's (MQ with constant augmentation, Rippa's c ~430 on nodes
   * ~3 apart: a nearly flat, truncated kernel) does not reproduce
   * quadratics: scaled RMS 1e-6 to 4e-5 over the scans tried (3.7e-5 on
   * this one, max 7e-4), hence 2e-4 and 5e-3.  A quadratic augmentation, or
   * ct-lsq's quadratic least-squares gradients, are exact: rounding only
   * (2e-15 measured). */
  double tol = _i == 0 ? 2e-4 : 1e-10, tolmax = _i == 0 ? 5e-3 : 1e-9;
  ck_assert_msg(r->scaled_rms < tol, "scaled rms %g (case %d)", r->scaled_rms, _i);
  ck_assert_msg(r->scaled_max < tolmax, "scaled max %g (case %d)", r->scaled_max, _i);
  frond_leaf_destroy(&L);
  free(p);
}
END_TEST

/* ---- 2 and 5a. the plane frame; a flat scan's areas --------------------------------- */

START_TEST(frame_of_a_tilted_plane)
{
  frond_index n;
  double *p = ellipse_scan(30, 20, 1.0, 0.6, flat, 3, &n), R[9], t[3] = {10, 20, 30};
  rotation(0.3, 0.9, 0.2, R);
  move(n, p, R, t, 1);
  frond_leaf *L = run_opts(n, p, FAST);
  const frond_leaf_report *r = frond_leaf_report_of(L);
  const double *Q = r->rotation;
  /* orthonormal rows and a right-handed frame (rounding of a 3x3 eigensolve) */
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      double d = Q[3 * a] * Q[3 * b] + Q[3 * a + 1] * Q[3 * b + 1] + Q[3 * a + 2] * Q[3 * b + 2];
      ck_assert_double_eq_tol(d, a == b, 1e-12);
    }
  double det = Q[0] * (Q[4] * Q[8] - Q[5] * Q[7]) - Q[1] * (Q[3] * Q[8] - Q[5] * Q[6]) +
               Q[2] * (Q[3] * Q[7] - Q[4] * Q[6]);
  ck_assert_double_eq_tol(det, 1, 1e-12);
  /* the normal is the plane's (R's third column), up to sign */
  double dot = Q[6] * R[2] + Q[7] * R[5] + Q[8] * R[8];
  ck_assert_double_eq_tol(fabs(dot), 1, 1e-12);
  /* the points lie in the uv-plane; the frame maps are inverse (coordinates
   * ~300: 1e-11 is a few hundred ulps) */
  const double *uvw = frond_leaf_points_uvw(L);
  const frond_index *src = frond_leaf_points_source(L);
  double *back = malloc(sizeof(double) * 3 * (size_t)n), *fwd = malloc(sizeof(double) * 3 * (size_t)n);
  frond_index m = frond_leaf_npoints(L);
  frond_leaf_to_scanner(r, m, uvw, back);
  for (frond_index i = 0; i < m; i++) {
    ck_assert_double_eq_tol(uvw[3 * i + 2], 0, 1e-11);
    for (int d = 0; d < 3; d++) ck_assert_double_eq_tol(back[3 * i + d], p[3 * src[i] + d], 1e-11);
  }
  /* arbitrary points, and in == out */
  unsigned long long s = 5;
  for (frond_index i = 0; i < 3 * m; i++) back[i] = 1000 * (test_uniform(&s) - 0.5);
  frond_leaf_to_plane(r, m, back, fwd);
  frond_leaf_to_scanner(r, m, fwd, fwd);
  for (frond_index i = 0; i < 3 * m; i++) ck_assert_double_eq_tol(fwd[i], back[i], 1e-11);
  /* flat: the surface is the plane, its area the projected area (rounding) */
  ck_assert_msg(rel_close(r->surface_area, r->projected_area, 1e-9), "areas %.15g %.15g",
                r->surface_area, r->projected_area);
  ck_assert_double_eq(r->fold_fraction, 0);
  free(back), free(fwd), free(p);
  frond_leaf_destroy(&L);
}
END_TEST

/* ---- 3. invariance -------------------------------------------------------------------- */

START_TEST(invariant_under_motion_and_scale)
{
  synth s = make_synth(1, 2500, 3, 0);
  frond_leaf *A = run_opts(s.n, s.xyz, NULL);
  double R[9], t[3] = {-500, 20, 77};
  rotation(2.1, -0.8, 0.5, R);
  move(s.n, s.xyz, R, t, 2.5);
  frond_leaf *B = run_opts(s.n, s.xyz, NULL);
  const frond_leaf_report *a = frond_leaf_report_of(A), *b = frond_leaf_report_of(B);
  ck_assert_int_eq(a->points_tested, b->points_tested);
  ck_assert_int_eq(a->triangulation_points, b->triangulation_points);
  ck_assert_int_eq(a->triangles, b->triangles);
  ck_assert_int_eq(a->outliers_removed, b->outliers_removed);
  ck_assert_int_eq(a->outside_points, b->outside_points);
  /* the scaled RMS to 1e-4: ct-rbf-local's c, the median of 64 patches' Rippa
   * minima, can step to a neighbouring patch's minimum under rounding-level
   * changes (0.9% in c with one BLAS thread, where the cost is flat: 1.5e-5
   * in the RMS) */
  ck_assert_msg(rel_close(a->c * 2.5, b->c, 0.02), "c %.12g %.12g", a->c, b->c);
  ck_assert_msg(rel_close(a->scaled_rms, b->scaled_rms, 1e-4), "%.12g %.12g", a->scaled_rms, b->scaled_rms);
  /* the same mesh up to rounding: 1e-6 leaves room for the shape search and
   * Gmsh meeting rounding-level differences (1e-11 measured) */
  ck_assert_msg(rel_close(a->noise_floor, b->noise_floor, 1e-6), "%.12g %.12g", a->noise_floor, b->noise_floor);
  ck_assert_msg(rel_close(6.25 * a->surface_area, b->surface_area, 1e-6), "%.12g %.12g", a->surface_area, b->surface_area);
  ck_assert_msg(rel_close(6.25 * a->projected_area, b->projected_area, 1e-6), "%.12g %.12g", a->projected_area, b->projected_area);
  ck_assert_msg(rel_close(2.5 * a->edge, b->edge, 1e-6), "%.12g %.12g", a->edge, b->edge);
  frond_leaf_destroy(&A);
  frond_leaf_destroy(&B);
  free_synth(&s);
}
END_TEST

/* ---- 4. truth ------------------------------------------------------------------------- */

/* On the default synthetic leaf (4000 points) the smoothed surface is closer
 * to the truth than the noise: 0.29 and 0.31 sigma measured for seeds 1 and
 * 2 (the figure grows as the scan thins: 0.34 to 0.39 at 2500 points), so
 * 0.35 sigma is a real bar.  Raw node heights carry the noise of one point
 * each: 0.85 to 0.88 sigma (compared on seed 1 only, to save a run). */
START_TEST(closer_to_truth_than_the_noise)
{
  synth s = make_synth(1 + (uint64_t)_i, 0, 3, 0);
  double rms[2] = {0, 0};
  for (int raw = 0; raw < (_i == 0 ? 2 : 1); raw++) {
    frond_leaf *L = run_opts(s.n, s.xyz, raw ? OPTS("values", "raw") : NULL);
    frond_index count = 0;
    ck_assert_int_eq(frond_leaf_truth_rms(L, s.n, s.truth, s.sigma, &rms[raw], &count), FROND_OK);
    const frond_leaf_report *r = frond_leaf_report_of(L);
    ck_assert_int_eq(r->raw_values, raw);
    /* every tested point has a truth; a few true positions may fall just
     * outside the mesh */
    ck_assert_int_ge(count, r->points_tested - r->points_tested / 100);
    ck_assert_double_eq(r->truth_rms, rms[raw]);
    ck_assert_double_eq(r->truth_sigma, s.sigma);
    double scratch;
    ck_assert_int_eq(frond_leaf_truth_rms(L, s.n - 1, s.truth, s.sigma, &scratch, &count), FROND_ERR_INVALID);
    ck_assert_int_eq(frond_leaf_truth_rms(L, s.n, NULL, s.sigma, &scratch, &count), FROND_ERR_INVALID);
    frond_leaf_destroy(&L);
  }
  ck_assert_msg(rms[0] < 0.35 * s.sigma, "seed %d: truth rms %g sigma %g", 1 + _i, rms[0], s.sigma);
  if (_i == 0) ck_assert_msg(rms[1] > rms[0], "raw %g smooth %g", rms[1], rms[0]);
  free_synth(&s);
}
END_TEST

/* Distances across the surface: the report's RMS is the brute-force RMS
 * of each tested point's distance to the fitted surface (a grid search
 * around it, refined three times); on a synthetic scan the robust RMS and
 * the local-quadric noise floor are both near the noise's sigma. */
START_TEST(distances_across_the_surface)
{
  synth s = make_synth(5, 2500, 3, 0);
  frond_leaf *L = run_opts(s.n, s.xyz, FAST);
  const frond_leaf_report *r = frond_leaf_report_of(L);
  const frond_interp *it = frond_leaf_surface(L);
  const double *uvw = frond_leaf_points_uvw(L);
  const unsigned char *role = frond_leaf_points_role(L);
  enum { G = 11 };
  double q[2 * G * G], f[G * G], ss = 0;
  frond_index m = 0;
  for (frond_index i = 0; i < frond_leaf_npoints(L); i++) {
    if (role[i] != FROND_LEAF_TESTED) continue;
    const double *p = uvw + 3 * i;
    double c[2] = {p[0], p[1]}, w0;
    ck_assert_int_ge(frond_interp_eval(it, 1, c, &w0, NULL), 0);
    double rad = 2 * fabs(p[2] - w0) + 1e-12, best = INFINITY;
    for (int round = 0; round < 4; round++, rad *= 0.25) {
      for (int a = 0; a < G; a++)
        for (int b = 0; b < G; b++)
          q[2 * (a * G + b)] = c[0] + rad * (2.0 * a / (G - 1) - 1),
                        q[2 * (a * G + b) + 1] = c[1] + rad * (2.0 * b / (G - 1) - 1);
      ck_assert_int_ge(frond_interp_eval(it, G * G, q, f, NULL), 0);
      for (int k = 0; k < G * G; k++) {
        if (!isfinite(f[k])) continue;
        double d = hypot(hypot(q[2 * k] - p[0], q[2 * k + 1] - p[1]), f[k] - p[2]);
        if (d < best) best = d, c[0] = q[2 * k], c[1] = q[2 * k + 1];
      }
    }
    ss += best * best, m++;
  }
  double brute = sqrt(ss / (double)m);
  ck_assert_msg(fabs(brute - r->distance_rms) <= 1e-3 * brute, "distance RMS %g, brute force %g",
                r->distance_rms, brute);
  ck_assert_msg(r->noise_normal > 0.85 * s.sigma && r->noise_normal < 1.2 * s.sigma,
                "noise floor %g, sigma %g", r->noise_normal, s.sigma);
  ck_assert_msg(r->distance_robust > 0.7 * s.sigma && r->distance_robust < 1.05 * s.sigma,
                "robust distance %g, sigma %g", r->distance_robust, s.sigma);
  ck_assert_double_le(r->far_share, 0.005);
  frond_leaf_destroy(&L);
  free_synth(&s);
}
END_TEST

/* ---- 5b. the area of a curved cap ----------------------------------------------------- */

/* The area of z = k r^2 over the mesh's own triangles, by Dunavant's
 * degree-5 rule on 16 sub-triangles each with the exact gradient: the
 * integrand is smooth and varies by under 1% over a sub-triangle, so the
 * rule's error is orders below the 1e-4 compared. */
static double cap_area_over(const frond_mesh *m)
{
  static const double P[7][3] = {{1.0 / 3, 1.0 / 3, 1.0 / 3},
                                 {0.059715871789770, 0.470142064105115, 0.470142064105115},
                                 {0.470142064105115, 0.059715871789770, 0.470142064105115},
                                 {0.470142064105115, 0.470142064105115, 0.059715871789770},
                                 {0.797426985353087, 0.101286507323456, 0.101286507323456},
                                 {0.101286507323456, 0.797426985353087, 0.101286507323456},
                                 {0.101286507323456, 0.101286507323456, 0.797426985353087}};
  static const double W[7] = {0.225, 0.132394152788506, 0.132394152788506, 0.132394152788506,
                              0.125939180544827, 0.125939180544827, 0.125939180544827};
  const int r = 4;
  const frond_index *tri = frond_mesh_triangles(m);
  const double *xy = frond_mesh_xy(m);
  double s = 0;
  for (frond_index t = 0; t < frond_mesh_ntriangles(m); t++) {
    const double *A = xy + 2 * tri[3 * t], *B = xy + 2 * tri[3 * t + 1], *C = xy + 2 * tri[3 * t + 2];
    double e1[2] = {(B[0] - A[0]) / r, (B[1] - A[1]) / r}, e2[2] = {(C[0] - A[0]) / r, (C[1] - A[1]) / r};
    double ar = 0.5 * fabs(e1[0] * e2[1] - e1[1] * e2[0]);
    for (int j = 0; j < r; j++)
      for (int i = 0; i + j < r; i++)
        for (int up = 0; up < 2; up++) {
          if (up && i + j == r - 1) continue;
          /* the sub-triangle's corners in lattice steps */
          double c[3][2] = {{i, j}, {i + 1, j}, {i, j + 1}};
          if (up) c[0][0] = i + 1, c[0][1] = j + 1;
          for (int q = 0; q < 7; q++) {
            double a = P[q][0] * c[0][0] + P[q][1] * c[1][0] + P[q][2] * c[2][0];
            double b = P[q][0] * c[0][1] + P[q][1] * c[1][1] + P[q][2] * c[2][1];
            double x = A[0] + a * e1[0] + b * e2[0], y = A[1] + a * e1[1] + b * e2[1];
            s += W[q] * ar * sqrt(1 + 4 * CAP_K * CAP_K * (x * x + y * y));
          }
        }
  }
  return s;
}

START_TEST(area_of_a_paraboloid_cap)
{
  frond_index n;
  double *p = ellipse_scan(20, 20, 0.8, 0.6, cap, 5, &n);
  to_scanner(n, p);
  frond_leaf *L = run_opts(n, p, NULL);
  const frond_leaf_report *r = frond_leaf_report_of(L);
  const frond_mesh *m = frond_leaf_mesh(L);
  double proj = 0;
  const frond_index *tri = frond_mesh_triangles(m);
  const double *xy = frond_mesh_xy(m);
  for (frond_index t = 0; t < frond_mesh_ntriangles(m); t++) {
    const double *A = xy + 2 * tri[3 * t], *B = xy + 2 * tri[3 * t + 1], *C = xy + 2 * tri[3 * t + 2];
    proj += 0.5 * ((B[0] - A[0]) * (C[1] - A[1]) - (B[1] - A[1]) * (C[0] - A[0]));
  }
  /* the mesh reaches the edge: its area is the one with the margin */
  ck_assert_msg(rel_close(r->projected_area_margin, proj, 1e-12), "projected %.15g vs %.15g",
                r->projected_area_margin, proj);
  ck_assert_double_lt(r->projected_area, r->projected_area_margin);
  /* the pipeline's frame is the cap's own (by symmetry its axis is the
   * plane normal), so the exact area over the mesh is the integral above;
   * what differs is the fitted surface's gradient error (5e-7 relative
   * measured, the default scheme not being exact on quadratics): 1e-4 */
  double exact = cap_area_over(m);
  ck_assert_msg(rel_close(r->surface_area_margin, exact, 1e-4), "area %.12g vs exact %.12g",
                r->surface_area_margin, exact);
  ck_assert_double_gt(r->surface_area, 1.05 * r->projected_area);
  frond_leaf_destroy(&L);
  free(p);
}
END_TEST

/* ---- 6. outlines ------------------------------------------------------------------------ */

/* An L: [0,40]^2 without (15,40]^2, a grid at 0.625 (15 and 40 are
 * multiples) jittered by 0.15 of it and pushed back into the L, so that the
 * scan reaches the L's edges.  Areas 975 (the L), 1287.5 (its hull).  Flat,
 * so that the plane frame's projected areas are the L's own (a curved scan
 * projected on a tilted plane has a larger shadow). */
static double *l_scan(frond_index *n)
{
  const double h = 0.625;
  double *p = malloc(sizeof(double) * 3 * 65 * 65);
  unsigned long long s = 9;
  frond_index m = 0;
  for (int j = 0; j <= 64; j++)
    for (int i = 0; i <= 64; i++) {
      if (i > 24 && j > 24) continue;
      double x = fmin(40, fmax(0, (i + 0.3 * (test_uniform(&s) - 0.5)) * h));
      double y = fmin(40, fmax(0, (j + 0.3 * (test_uniform(&s) - 0.5)) * h));
      if (x > 15 && y > 15) {
        if (x < y) x = 15;
        else y = 15;
      }
      p[3 * m] = x, p[3 * m + 1] = y, p[3 * m + 2] = 0;
      m++;
    }
  *n = m;
  to_scanner(m, p);
  return p;
}

START_TEST(outline_of_an_l)
{
  frond_index n;
  double *p = l_scan(&n);
  /* no outlier test: on exact data it removes points for rounding (see
   * noiseless_scan_keeps_every_point), which would move the outline */
  frond_leaf *C = run_opts(n, p, OPTS("outliers", "off", "scheme", "ct-lsq"));
  frond_leaf *X = run_opts(n, p, OPTS("outliers", "off", "boundary", "convex", "scheme", "ct-lsq"));
  const frond_leaf_report *c = frond_leaf_report_of(C), *x = frond_leaf_report_of(X);
  const double *uv;
  frond_index no = frond_leaf_outline(C, &uv);
  /* the outline runs through scan points on the L's edges: its area is the
   * L's but for corners between scan points (0.1% measured) */
  double oc = fabs(polygon_area(no, uv));
  ck_assert_msg(fabs(oc - 975) < 0.01 * 975, "concave outline area %g", oc);
  no = frond_leaf_outline(X, &uv);
  double ox = fabs(polygon_area(no, uv));
  ck_assert_msg(fabs(ox - 1287.5) < 0.01 * 1287.5, "convex outline area %g", ox);
  /* the mesh's boundary nodes are outline points about an edge length
   * apart: corners are cut by up to half an edge squared each, a few %.
   * Over the hull's empty notch nodes snap to the notch's edges, and the
   * flat triangles they leave against the hull's chord are peeled as
   * slivers: 13% of the hull goes (87.2% kept, measured), so 80%.  The
   * concave mesh: 0.3%. */
  ck_assert_msg(fabs(c->projected_area - 975) < 0.03 * 975, "concave area %g", c->projected_area);
  ck_assert_msg(x->projected_area > 0.8 * 1287.5 && x->projected_area <= ox * (1 + 1e-12),
                "convex area %g", x->projected_area);
  ck_assert_double_gt(x->projected_area, c->projected_area);
  ck_assert_msg(c->outside_points < n / 25, "outside %lld of %lld", (long long)c->outside_points, (long long)n);
  frond_leaf_destroy(&C);
  frond_leaf_destroy(&X);
  free(p);
}
END_TEST

/* ---- 7. outliers ------------------------------------------------------------------------- */

START_TEST(spikes_and_a_far_point_are_removed)
{
  synth s = make_synth(3, 2500, 0, 0);
  /* the plane frame of a first run gives the leaf's normal to within its
   * slope; 50 sigma along it is at least 40 sigma off the surface */
  frond_leaf *L = run_opts(s.n, s.xyz, FAST);
  frond_index base = frond_leaf_report_of(L)->outliers_removed;
  frond_leaf_report frame = *frond_leaf_report_of(L);
  frond_leaf_destroy(&L);
  enum { SPIKES = 6 };
  frond_index n = s.n + SPIKES + 1;
  double *p = malloc(sizeof(double) * 3 * (size_t)n), added[3 * (SPIKES + 1)];
  memcpy(p, s.xyz, sizeof(double) * 3 * (size_t)s.n);
  for (int k = 0; k < SPIKES; k++) {
    double q[3];
    frond_leaf_to_plane(&frame, 1, s.truth + 3 * (frond_index)(k * (s.n / SPIKES) + 17), q);
    q[2] += (k % 2 ? -50 : 50) * s.sigma;
    frond_leaf_to_scanner(&frame, 1, q, added + 3 * k);
  }
  double far[3] = {0, 0, 400}; /* 5 leaf lengths along the normal */
  frond_leaf_to_scanner(&frame, 1, far, added + 3 * SPIKES);
  memcpy(p + 3 * s.n, added, sizeof added);
  L = run_opts(n, p, FAST);
  const frond_leaf_report *r = frond_leaf_report_of(L);
  /* every added point is among the removed ones */
  const double *rx = frond_leaf_removed_xyz(L);
  for (int k = 0; k <= SPIKES; k++) {
    int found = 0;
    for (frond_index i = 0; i < frond_leaf_nremoved(L) && !found; i++)
      found = !memcmp(rx + 3 * i, added + 3 * k, 3 * sizeof(double));
    ck_assert_msg(found, "added point %d kept", k);
  }
  /* and few others: at most 0.5% of the scan (7 measured: the far point
   * takes good neighbours with it, see a_far_point_goes_alone) */
  ck_assert_int_le(r->outliers_removed - (SPIKES + 1), n / 200);
  ck_assert_int_le(base, s.n / 200);
  ck_assert_int_eq(frond_leaf_nremoved(L), r->outliers_removed + r->petiole_removed);
  ck_assert_int_eq(frond_leaf_npoints(L) + frond_leaf_nremoved(L), n);
  frond_leaf_destroy(&L);
  /* outliers=off keeps them all */
  L = run_opts(n, p, OPTS("outliers", "off", "scheme", "ct-lsq"));
  ck_assert_int_eq(frond_leaf_report_of(L)->outliers_removed, 0);
  frond_leaf_destroy(&L);
  free(p);
  free_synth(&s);
}
END_TEST

/* ---- 8. petiole ----------------------------------------------------------------------------- */

START_TEST(petiole_is_trimmed)
{
  /* no synthetic outliers: every removed point is the petiole or a false
   * outlier; the petiole's points are the scan's beyond the blade's count */
  synth s = make_synth(4, 2500, 0, 30);
  frond_index np = s.n - 2500;
  ck_assert_int_gt(np, 40);
  frond_leaf *L = run_opts(s.n, s.xyz, FAST);
  const frond_leaf_report *r = frond_leaf_report_of(L);
  /* The trim takes most of the stalk (52 to 54 of 60 points over seeds 4
   * to 6); the outlier test, run first, takes a few of its points (a thin
   * line is off every 30-point local quadratic); together nearly all, and
   * a few blade points at the base at most. */
  frond_index gone = r->petiole_removed + r->outliers_removed;
  ck_assert_msg(r->petiole_removed >= np / 2 && gone >= np - np / 5 && gone <= np + np / 4,
                "petiole %lld points, %lld trimmed, %lld outliers", (long long)np,
                (long long)r->petiole_removed, (long long)r->outliers_removed);
  frond_leaf_destroy(&L);
  L = run_opts(s.n, s.xyz, OPTS("petiole", "0", "scheme", "ct-lsq"));
  ck_assert_int_eq(frond_leaf_report_of(L)->petiole_removed, 0);
  frond_leaf_destroy(&L);
  free_synth(&s);
  /* a blade alone loses nothing to the trim */
  s = make_synth(4, 2500, 0, 0);
  L = run_opts(s.n, s.xyz, FAST);
  ck_assert_int_eq(frond_leaf_report_of(L)->petiole_removed, 0);
  frond_leaf_destroy(&L);
  free_synth(&s);
}
END_TEST

/* ---- 9. folds -------------------------------------------------------------------------------- */

START_TEST(a_curled_scan_is_fitted_or_refused)
{
  /* a cylinder of radius 10 wrapped 300 degrees, 40 mm tall: fitted as a
   * parametric surface, or refused when a height field is asked for */
  enum { NA = 80, NZ = 40 };
  double *p = malloc(sizeof(double) * 3 * NA * NZ);
  unsigned long long s = 3;
  for (int j = 0; j < NZ; j++)
    for (int i = 0; i < NA; i++) {
      double a = (i + 0.5 * test_uniform(&s)) / NA * 300 * M_PI / 180, *q = p + 3 * (j * NA + i);
      q[0] = 10 * cos(a), q[1] = 10 * sin(a), q[2] = j + 0.5 * test_uniform(&s);
    }
  frond_leaf *L = NULL;
  ck_assert_int_eq(frond_leaf_create(&L, NULL), FROND_OK);
  ck_assert_int_eq(frond_leaf_set_option(L, "surface", "height"), FROND_OK);
  ck_assert_int_eq(frond_leaf_run(L, NA * NZ, p), FROND_ERR_INVALID);
  const char *msg = frond_leaf_last_message(L);
  const char *pct = strchr(msg, '%');
  ck_assert_msg(strstr(msg, "folds") && pct && pct > msg && pct[-1] >= '0' && pct[-1] <= '9',
                "message: %s", msg);
  ck_assert_ptr_null(frond_leaf_report_of(L));
  ck_assert_ptr_null(frond_leaf_mesh(L));
  /* raising fold.max lets the height field through */
  ck_assert_int_eq(frond_leaf_set_option(L, "fold.max", "1"), FROND_OK);
  ck_assert_int_eq(frond_leaf_set_option(L, "scheme", "ct-lsq"), FROND_OK);
  frond_status st = frond_leaf_run(L, NA * NZ, p);
  ck_assert_msg(st >= 0 || !strstr(frond_leaf_last_message(L), "folds"), "%s", frond_leaf_last_message(L));
  if (st >= 0) ck_assert_double_gt(frond_leaf_report_of(L)->fold_fraction, 0.05);
  frond_leaf_destroy(&L);
  /* by default: the parametric fit, its area R theta H within 2% (the
   * points span 0..300 degrees and 0..39.5 mm, the margin half a spacing
   * beyond) */
  ck_assert_int_eq(frond_leaf_create(&L, NULL), FROND_OK);
  st = frond_leaf_run(L, NA * NZ, p);
  ck_assert_msg(st >= 0, "%s", frond_leaf_last_message(L));
  const frond_leaf_report *r = frond_leaf_report_of(L);
  ck_assert_int_eq(r->parametric, 1);
  double area = 10 * (300 * M_PI / 180) * 39.75;
  ck_assert_msg(fabs(r->surface_area_margin / area - 1) < 0.02, "area %g, cylinder %g",
                r->surface_area_margin, area);
  ck_assert_msg(r->distance_rms < 0.02, "distance RMS %g", r->distance_rms);
  ck_assert_int_eq(r->outliers_removed + r->petiole_removed, 0);
  frond_leaf_destroy(&L);
  free(p);
}
END_TEST

/* ---- 10. nodes ----------------------------------------------------------------------------- */

/* Nodes are distinct kept points with role NODE, one per mesh vertex; with
 * raw values a node's value is its point's height. */
static void check_nodes_are_points(const frond_leaf *L, int raw)
{
  const frond_mesh *m = frond_leaf_mesh(L);
  frond_index nn = frond_mesh_npoints(m), *at = node_points(L), nodes = 0;
  const unsigned char *role = frond_leaf_points_role(L);
  const double *uvw = frond_leaf_points_uvw(L), *nv = frond_leaf_node_values(L);
  ck_assert_int_eq(nn, frond_leaf_report_of(L)->triangulation_points);
  for (frond_index k = 0; k < nn; k++) {
    ck_assert_msg(at[k] >= 0, "mesh vertex %lld is no scan point", (long long)k);
    ck_assert_int_eq(role[at[k]], FROND_LEAF_NODE);
    for (frond_index j = 0; j < k; j++) ck_assert_int_ne(at[j], at[k]);
    if (raw) ck_assert_double_eq(nv[k], uvw[3 * at[k] + 2]);
  }
  for (frond_index i = 0; i < frond_leaf_npoints(L); i++) nodes += role[i] == FROND_LEAF_NODE;
  ck_assert_int_eq(nodes, nn);
  free(at);
}

START_TEST(nodes_respect_the_budget)
{
  synth s = make_synth(5, 2500, 3, 0);
  struct {
    const char *const *opts;
    double share; /* the budget, a share of the kept points */
  } cases[] = {
    {FAST, 0.10},
    {OPTS("values", "raw", "max_fraction", "0.05", "scheme", "ct-lsq"), 0.05},
    {OPTS("nodes", "greedy", "scheme", "ct-lsq"), 0.09},
    {OPTS("nodes", "greedy", "max_fraction", "0.04", "values", "raw", "scheme", "ct-lsq"), 0.04},
    {OPTS("guide", "v", "scheme", "ct-lsq"), 0.10},
    {OPTS("guide", "u", "scheme", "ct-lsq"), 0.10},
  };
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    frond_leaf *L = run_opts(s.n, s.xyz, cases[c].opts);
    const frond_leaf_report *r = frond_leaf_report_of(L);
    frond_index cap = (frond_index)floor(cases[c].share * (double)frond_leaf_npoints(L));
    ck_assert_msg(r->triangulation_points <= cap, "case %d: %lld nodes, budget %lld", (int)c,
                  (long long)r->triangulation_points, (long long)cap);
    /* and not far below it: the meshes aim at the budget */
    ck_assert_msg(r->triangulation_points >= cap / 2, "case %d: %lld nodes, budget %lld", (int)c,
                  (long long)r->triangulation_points, (long long)cap);
    check_nodes_are_points(L, c == 1 || c == 3);
    frond_leaf_destroy(&L);
  }
  /* a looser greedy tolerance stops earlier */
  frond_leaf *G = run_opts(s.n, s.xyz, OPTS("nodes", "greedy", "tolerance", "1", "scheme", "ct-lsq"));
  frond_leaf *H = run_opts(s.n, s.xyz, OPTS("nodes", "greedy", "tolerance", "0.05", "scheme", "ct-lsq"));
  ck_assert_int_lt(frond_leaf_report_of(G)->triangulation_points, frond_leaf_report_of(H)->triangulation_points);
  frond_leaf_destroy(&G);
  frond_leaf_destroy(&H);
  /* a shorter edge, more nodes: about (4/2)^2 times as many */
  frond_leaf *A = run_opts(s.n, s.xyz, OPTS("edge", "2", "max_fraction", "1", "scheme", "ct-lsq"));
  frond_leaf *B = run_opts(s.n, s.xyz, OPTS("edge", "4", "max_fraction", "1", "scheme", "ct-lsq"));
  const frond_leaf_report *a = frond_leaf_report_of(A), *b = frond_leaf_report_of(B);
  ck_assert_double_eq(a->edge, 2);
  ck_assert_double_eq(b->edge, 4);
  ck_assert_msg(a->triangulation_points > 2 * b->triangulation_points, "edge 2: %lld nodes, edge 4: %lld",
                (long long)a->triangulation_points, (long long)b->triangulation_points);
  frond_leaf_destroy(&A);
  frond_leaf_destroy(&B);
  /* a guide polyline of the caller's */
  frond_leaf *L = NULL;
  ck_assert_int_eq(frond_leaf_create(&L, NULL), FROND_OK);
  double guide[6] = {-20, 0, 0, 1, 20, 0};
  ck_assert_int_eq(frond_leaf_set_guide(L, 3, guide), FROND_OK);
  ck_assert_int_eq(frond_leaf_set_option(L, "scheme", "ct-lsq"), FROND_OK);
  ck_assert_msg(frond_leaf_run(L, s.n, s.xyz) >= 0, "%s", frond_leaf_last_message(L));
  check_nodes_are_points(L, 0);
  frond_leaf_destroy(&L);
  free_synth(&s);
}
END_TEST

/* ---- 11. a given boundary ------------------------------------------------------------------- */

START_TEST(given_boundary_is_used)
{
  frond_index n;
  double *p = ellipse_scan(40, 25, 1.0, 0.6, quadratic, 11, &n);
  to_scanner(n, p);
  /* a hexagon well inside the ellipse, on the surface, in scanner coordinates */
  double hex[18];
  for (int k = 0; k < 6; k++) {
    double a = k * M_PI / 3 + 0.2;
    hex[3 * k] = 25 * cos(a), hex[3 * k + 1] = 15 * sin(a);
    hex[3 * k + 2] = quadratic(hex[3 * k], hex[3 * k + 1]);
  }
  to_scanner(6, hex);
  frond_index tested[2];
  double area[2];
  frond_leaf_report frame;
  for (int dim = 3; dim >= 2; dim--) {
    frond_leaf *L = NULL;
    ck_assert_int_eq(frond_leaf_create(&L, NULL), FROND_OK);
    ck_assert_int_eq(frond_leaf_set_option(L, "scheme", "ct-lsq"), FROND_OK);
    double given[18];
    if (dim == 3) memcpy(given, hex, sizeof hex);
    else
      for (int k = 0; k < 6; k++) {
        double q[3];
        frond_leaf_to_plane(&frame, 1, hex + 3 * k, q);
        given[2 * k] = q[0], given[2 * k + 1] = q[1];
      }
    ck_assert_int_eq(frond_leaf_set_boundary(L, 6, dim, given), FROND_OK);
    ck_assert_msg(frond_leaf_run(L, n, p) >= 0, "%s", frond_leaf_last_message(L));
    const frond_leaf_report *r = frond_leaf_report_of(L);
    if (dim == 3) frame = *r;
    const double *uv;
    frond_index no = frond_leaf_outline(L, &uv);
    ck_assert_int_eq(no, 6);
    /* the outline's corners are the scan points nearest the given ones
     * (spacing 1: within a spacing) */
    for (int k = 0; k < 6; k++) {
      double q[3], best = INFINITY;
      frond_leaf_to_plane(r, 1, hex + 3 * k, q);
      for (frond_index j = 0; j < no; j++) best = fmin(best, hypot(uv[2 * j] - q[0], uv[2 * j + 1] - q[1]));
      ck_assert_double_lt(best, 1.0);
    }
    /* no point outside the snapped hexagon is tested (1e-9: on an edge) */
    const double *uvw = frond_leaf_points_uvw(L);
    const unsigned char *role = frond_leaf_points_role(L);
    for (frond_index i = 0; i < frond_leaf_npoints(L); i++)
      if (role[i] == FROND_LEAF_TESTED)
        ck_assert_msg(in_polygon(no, uv, uvw[3 * i], uvw[3 * i + 1]) ||
                          polygon_distance(no, uv, uvw[3 * i], uvw[3 * i + 1]) < 1e-9,
                      "tested point %lld outside the given boundary", (long long)i);
    /* the mesh fills the snapped hexagon but for corners the tail fix may
     * cut (none expected in a convex polygon this size) */
    ck_assert_msg(r->projected_area > 0.9 * fabs(polygon_area(no, uv)) &&
                      r->projected_area <= fabs(polygon_area(no, uv)) * (1 + 1e-12),
                  "mesh %g outline %g", r->projected_area, fabs(polygon_area(no, uv)));
    tested[3 - dim] = r->points_tested;
    area[3 - dim] = r->projected_area;
    frond_leaf_destroy(&L);
  }
  /* the same boundary given either way: the same result */
  ck_assert_int_eq(tested[0], tested[1]);
  ck_assert_double_eq_tol(area[0], area[1], 1e-9 * area[0]);
  free(p);
}
END_TEST

/* ---- 12. roles and the report ----------------------------------------------------------------- */

START_TEST(roles_agree_with_the_report)
{
  synth s = make_synth(6, 3000, 3, 0);
  frond_leaf *L = run_opts(s.n, s.xyz, FAST);
  const frond_leaf_report *r = frond_leaf_report_of(L);
  frond_index m = frond_leaf_npoints(L), count[3] = {0, 0, 0}, tested = 0;
  const unsigned char *role = frond_leaf_points_role(L);
  const double *uvw = frond_leaf_points_uvw(L), *fit = frond_leaf_points_fit(L);
  const frond_index *src = frond_leaf_points_source(L);
  ck_assert_int_eq(r->points, s.n);
  ck_assert_int_eq(m + frond_leaf_nremoved(L), s.n);
  ck_assert_int_eq(frond_leaf_nremoved(L), r->outliers_removed + r->petiole_removed);
  double lo = INFINITY, hi = -INFINITY, ss = 0, mx = 0;
  unsigned char *seen = calloc((size_t)s.n, 1);
  for (frond_index i = 0; i < m; i++) {
    ck_assert_int_le(role[i], 2);
    count[role[i]]++;
    ck_assert_msg(src[i] >= 0 && src[i] < s.n && !seen[src[i]], "source %lld", (long long)src[i]);
    seen[src[i]] = 1;
    double q[3];
    frond_leaf_to_plane(r, 1, s.xyz + 3 * src[i], q);
    for (int d = 0; d < 3; d++) ck_assert_double_eq_tol(q[d], uvw[3 * i + d], 1e-12);
    if (role[i] == FROND_LEAF_OUTSIDE) ck_assert(isnan(fit[i]));
    else ck_assert(isfinite(fit[i]));
    if (role[i] != FROND_LEAF_TESTED) continue;
    double e = fit[i] - uvw[3 * i + 2];
    lo = fmin(lo, uvw[3 * i + 2]), hi = fmax(hi, uvw[3 * i + 2]);
    ss += e * e, mx = fmax(mx, fabs(e));
    tested++;
  }
  /* the removed points are the input points no kept point comes from */
  const double *rx = frond_leaf_removed_xyz(L);
  for (frond_index k = 0; k < frond_leaf_nremoved(L); k++) {
    int found = 0;
    for (frond_index i = 0; i < s.n && !found; i++)
      found = !seen[i] && !memcmp(s.xyz + 3 * i, rx + 3 * k, 3 * sizeof(double));
    ck_assert_msg(found, "removed point %lld", (long long)k);
  }
  free(seen);
  ck_assert_int_eq(count[FROND_LEAF_TESTED], r->points_tested);
  ck_assert_int_eq(count[FROND_LEAF_OUTSIDE], r->outside_points);
  ck_assert_int_eq(count[FROND_LEAF_NODE], r->triangulation_points);
  ck_assert_int_eq(frond_mesh_ntriangles(frond_leaf_mesh(L)), r->triangles);
  ck_assert_int_gt(r->boundary_points, 2);
  ck_assert_int_lt(r->boundary_points, r->triangulation_points);
  /* the same sums in another order: rounding only */
  double rms = sqrt(ss / (double)tested);
  ck_assert_msg(rel_close(rms, r->rms, 1e-12), "rms %.17g vs %.17g", rms, r->rms);
  ck_assert_double_eq(mx, r->max_error);
  ck_assert_double_eq(hi - lo, r->height_range);
  ck_assert_msg(rel_close(rms / (hi - lo), r->scaled_rms, 1e-12), "scaled %.17g vs %.17g", rms / (hi - lo), r->scaled_rms);
  ck_assert_msg(rel_close(mx / (hi - lo), r->scaled_max, 1e-12), "scaled max");
  /* the fitted surface interpolates the node values at the nodes */
  frond_index *at = node_points(L);
  const double *nv = frond_leaf_node_values(L);
  const frond_mesh *mesh = frond_leaf_mesh(L);
  double *vp = malloc(sizeof(double) * 3 * (size_t)r->triangulation_points);
  ck_assert_int_eq(frond_leaf_evaluate(L, r->triangulation_points, frond_mesh_xy(mesh), vp, NULL),
                   FROND_OK);
  for (frond_index k = 0; k < r->triangulation_points; k++) {
    ck_assert_int_ge(at[k], 0);
    ck_assert_double_eq_tol(vp[3 * k + 2], nv[k], 1e-9 * r->height_range);
    if (on_its_point(L, k, at[k])) ck_assert_double_eq_tol(fit[at[k]], nv[k], 1e-9 * r->height_range);
  }
  free(vp);
  free(at);
  ck_assert_str_eq(r->scheme, "ct-lsq");
  ck_assert(isnan(r->truth_rms));
  frond_leaf_destroy(&L);
  free_synth(&s);
}
END_TEST

/* ---- 13. the display surface ------------------------------------------------------------------- */

START_TEST(display_refines_the_mesh)
{
  synth s = make_synth(7, 1500, 3, 0);
  frond_leaf *L = run_opts(s.n, s.xyz, FAST);
  const frond_mesh *m = frond_leaf_mesh(L);
  const frond_interp *it = frond_leaf_surface(L);
  frond_index nn = frond_mesh_npoints(m), nt = frond_mesh_ntriangles(m), half = 0;
  const frond_index *nb = frond_mesh_neighbors(m), *mt = frond_mesh_triangles(m);
  for (frond_index k = 0; k < 3 * nt; k++) half += nb[k] < 0;
  frond_index ne = (3 * nt + half) / 2; /* interior edges counted twice */
  const double *mxy = frond_mesh_xy(m);
  double area = 0;
  for (frond_index t = 0; t < nt; t++) {
    const double *A = mxy + 2 * mt[3 * t], *B = mxy + 2 * mt[3 * t + 1], *C = mxy + 2 * mt[3 * t + 2];
    area += 0.5 * ((B[0] - A[0]) * (C[1] - A[1]) - (B[1] - A[1]) * (C[0] - A[0]));
  }
  double range = frond_leaf_report_of(L)->height_range;
  const int refine[2] = {1, 4};
  for (int c = 0; c < 2; c++) {
    int r = refine[c];
    frond_index nv = 0, ns = 0, *tri = NULL;
    double *uvw = NULL, *nrm = NULL;
    ck_assert_int_eq(frond_leaf_display(L, r, &nv, &uvw, &nrm, &ns, &tri), FROND_OK);
    ck_assert_int_eq(nv, nn + ne * (r - 1) + nt * (r - 1) * (r - 2) / 2);
    ck_assert_int_eq(ns, nt * r * r);
    /* the sub-triangles tile the mesh: counter-clockwise, total area the
     * mesh's, every vertex used (shared vertices sit where both sides put them) */
    unsigned char *used = calloc((size_t)nv, 1);
    double sum = 0;
    for (frond_index t = 0; t < ns; t++) {
      for (int k = 0; k < 3; k++) {
        ck_assert(tri[3 * t + k] >= 0 && tri[3 * t + k] < nv);
        used[tri[3 * t + k]] = 1;
      }
      const double *A = uvw + 3 * tri[3 * t], *B = uvw + 3 * tri[3 * t + 1], *C = uvw + 3 * tri[3 * t + 2];
      double a = 0.5 * ((B[0] - A[0]) * (C[1] - A[1]) - (B[1] - A[1]) * (C[0] - A[0]));
      ck_assert_double_gt(a, 0);
      sum += a;
    }
    for (frond_index g = 0; g < nv; g++) ck_assert(used[g]);
    free(used);
    ck_assert_msg(rel_close(sum, area, 1e-9), "display area %.15g mesh %.15g", sum, area);
    /* heights and normals from the surface; a vertex on the mesh's edge
     * that rounds outside is asked again a hair inside (skipped here) */
    double *q = malloc(sizeof(double) * 2 * (size_t)nv), *val = malloc(sizeof(double) * (size_t)nv);
    double *grad = malloc(sizeof(double) * 2 * (size_t)nv);
    for (frond_index g = 0; g < nv; g++) q[2 * g] = uvw[3 * g], q[2 * g + 1] = uvw[3 * g + 1];
    ck_assert_int_ge(frond_interp_eval(it, nv, q, val, grad), 0);
    frond_index skipped = 0;
    for (frond_index g = 0; g < nv; g++) {
      const double *n3 = nrm + 3 * g;
      ck_assert_double_eq_tol(n3[0] * n3[0] + n3[1] * n3[1] + n3[2] * n3[2], 1, 1e-12);
      ck_assert_double_gt(n3[2], 0);
      if (!isfinite(val[g])) {
        skipped++;
        continue;
      }
      ck_assert_double_eq_tol(uvw[3 * g + 2], val[g], 1e-12 * range);
      double s3 = 1 / sqrt(1 + grad[2 * g] * grad[2 * g] + grad[2 * g + 1] * grad[2 * g + 1]);
      ck_assert_double_eq_tol(n3[0], -grad[2 * g] * s3, 1e-12);
      ck_assert_double_eq_tol(n3[1], -grad[2 * g + 1] * s3, 1e-12);
    }
    ck_assert_int_le(skipped, half * r); /* at most the boundary's vertices */
    if (r == 1) {
      /* the mesh itself, with the node values (a corner is computed as
       * A + (B - A): an ulp off B; coordinates ~50) */
      const double *nvals = frond_leaf_node_values(L);
      for (frond_index g = 0; g < nn; g++) {
        ck_assert_double_eq_tol(uvw[3 * g], mxy[2 * g], 1e-12);
        ck_assert_double_eq_tol(uvw[3 * g + 1], mxy[2 * g + 1], 1e-12);
        ck_assert_double_eq_tol(uvw[3 * g + 2], nvals[g], 1e-9 * range);
      }
    }
    free(q), free(val), free(grad), free(uvw), free(nrm), free(tri);
  }
  frond_index nv, ns, *tri;
  double *uvw;
  ck_assert_int_eq(frond_leaf_display(L, 0, &nv, &uvw, NULL, &ns, &tri), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_leaf_display(L, 65, &nv, &uvw, NULL, &ns, &tri), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_leaf_display(L, 2, NULL, &uvw, NULL, &ns, &tri), FROND_ERR_INVALID);
  /* normals are optional */
  ck_assert_int_eq(frond_leaf_display(L, 2, &nv, &uvw, NULL, &ns, &tri), FROND_OK);
  free(uvw), free(tri);
  frond_leaf_destroy(&L);
  free_synth(&s);
}
END_TEST

/* ---- 14. output files ------------------------------------------------------------------------- */

/* Rows that are not '#' comments; -1 when the file cannot be read. */
static long data_rows(const char *dir, const char *name)
{
  char path[512], line[4096];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  long n = 0;
  while (fgets(line, sizeof line, f))
    if (line[0] != '#' && line[0] != '\n') n++;
  fclose(f);
  return n;
}

static void remove_dir(const char *dir)
{
  DIR *d = opendir(dir);
  struct dirent *e;
  char path[512];
  while (d && (e = readdir(d)))
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
      snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
      unlink(path);
    }
  if (d) closedir(d);
  rmdir(dir);
}

START_TEST(writes_every_file)
{
  synth s = make_synth(8, 1500, 3, 0);
  frond_leaf *L = run_opts(s.n, s.xyz, FAST);
  const frond_leaf_report *r = frond_leaf_report_of(L);
  static const char *const files[] = {"report.json", "points.txt",  "nodes.txt",
                                      "triangles.txt", "outline.txt", "surface.ply",
                                      "surface.vtu", "leaf.png"};
  int pictures = frond_picture_available();
  for (int scanner = 0; scanner < 2; scanner++) {
    char dir[] = "/tmp/frond-leaf-XXXXXX";
    ck_assert_ptr_nonnull(mkdtemp(dir));
    ck_assert_msg(frond_leaf_write(L, dir, scanner) == FROND_OK, "%s", frond_leaf_last_message(L));
    /* the outputs and the lock file, no staging directory left behind */
    int entries = 0, lock = 0;
    DIR *d = opendir(dir);
    struct dirent *e;
    while ((e = readdir(d))) {
      if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
      if (!strcmp(e->d_name, ".frond-leaf.lock")) lock = 1;
      else entries++;
    }
    closedir(d);
    ck_assert_int_eq(lock, 1);
    ck_assert_int_eq(entries, 7 + pictures);
    for (int k = 0; k < 8; k++) {
      char path[512];
      struct stat st;
      snprintf(path, sizeof path, "%s/%s", dir, files[k]);
      int there = stat(path, &st) == 0 && st.st_size > 0;
      ck_assert_msg(there == (k < 7 || pictures), "%s: %d", files[k], there);
    }
    /* report.json holds the report's figures, %.17g */
    char path[512], text[8192];
    snprintf(path, sizeof path, "%s/report.json", dir);
    FILE *f = fopen(path, "r");
    size_t len = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[len] = 0;
    const char *at = strstr(text, "\"scaled_rms\":");
    ck_assert_ptr_nonnull(at);
    ck_assert_double_eq(strtod(at + strlen("\"scaled_rms\":"), NULL), r->scaled_rms);
    ck_assert_ptr_nonnull(strstr(text, scanner ? "\"scanner\"" : "\"plane\""));
    /* one row per input point (removed ones last), per node, per triangle */
    ck_assert_int_eq(data_rows(dir, "points.txt"), s.n);
    ck_assert_int_eq(data_rows(dir, "nodes.txt"), r->triangulation_points);
    ck_assert_int_eq(data_rows(dir, "triangles.txt"), r->triangles);
    const double *ouv;
    ck_assert_int_eq(data_rows(dir, "outline.txt"), frond_leaf_outline(L, &ouv));
    remove_dir(dir);
  }
  ck_assert_int_eq(frond_leaf_write(L, "/nonexistent-frond-dir/x", 0), FROND_ERR_IO);
  ck_assert_int_eq(frond_leaf_write(L, NULL, 0), FROND_ERR_INVALID);
  /* a directory whose lock another writer holds is refused, and left as it was */
  char dir[] = "/tmp/frond-leaf-XXXXXX", lock[64];
  ck_assert_ptr_nonnull(mkdtemp(dir));
  snprintf(lock, sizeof lock, "%s/.frond-leaf.lock", dir);
  int fd = open(lock, O_RDWR | O_CREAT, 0644);
  ck_assert_int_ge(fd, 0);
  ck_assert_int_eq(flock(fd, LOCK_EX | LOCK_NB), 0);
  ck_assert_int_eq(frond_leaf_write(L, dir, 0), FROND_ERR_IO);
  ck_assert_ptr_nonnull(strstr(frond_leaf_last_message(L), "in use by another frond leaf run"));
  int entries = 0;
  DIR *d = opendir(dir);
  while (readdir(d)) entries++;
  closedir(d);
  ck_assert_int_eq(entries, 3); /* ., .. and the lock */
  close(fd);
  ck_assert_int_eq(frond_leaf_write(L, dir, 0), FROND_OK);
  remove_dir(dir);
  frond_leaf_destroy(&L);
  free_synth(&s);
}
END_TEST

/* ---- 15. errors ---------------------------------------------------------------------------- */

START_TEST(errors_and_states)
{
  frond_leaf *L = NULL;
  ck_assert_int_eq(frond_leaf_create(NULL, NULL), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_leaf_create(&L, NULL), FROND_OK);
  /* before a run: nothing */
  ck_assert_ptr_null(frond_leaf_report_of(L));
  ck_assert_int_eq(frond_leaf_npoints(L), 0);
  ck_assert_ptr_null(frond_leaf_points_uvw(L));
  ck_assert_ptr_null(frond_leaf_points_fit(L));
  ck_assert_ptr_null(frond_leaf_points_role(L));
  ck_assert_ptr_null(frond_leaf_points_source(L));
  ck_assert_int_eq(frond_leaf_nremoved(L), 0);
  ck_assert_ptr_null(frond_leaf_removed_xyz(L));
  ck_assert_ptr_null(frond_leaf_mesh(L));
  ck_assert_ptr_null(frond_leaf_node_values(L));
  ck_assert_ptr_null(frond_leaf_surface(L));
  const double *uv = (const double *)1;
  ck_assert_int_eq(frond_leaf_outline(L, &uv), 0);
  ck_assert_ptr_null(uv);
  frond_index nv, nt, *tri;
  double *uvw, rms, t3[3] = {0, 0, 0};
  ck_assert_int_eq(frond_leaf_display(L, 2, &nv, &uvw, NULL, &nt, &tri), FROND_ERR_STATE);
  ck_assert_int_eq(frond_leaf_write(L, "/tmp", 0), FROND_ERR_STATE);
  ck_assert_int_eq(frond_leaf_truth_rms(L, 1, t3, 1, &rms, NULL), FROND_ERR_STATE);
  ck_assert_ptr_null(frond_leaf_report_of(NULL));
  ck_assert_int_eq(frond_leaf_npoints(NULL), 0);
  ck_assert_str_eq(frond_leaf_last_message(NULL), "");

  /* options */
  ck_assert_int_eq(frond_leaf_set_option(L, "no_such_option", "1"), FROND_ERR_UNKNOWN_NAME);
  ck_assert_int_eq(frond_leaf_set_option(L, "scheme", "no-such-scheme"), FROND_ERR_UNKNOWN_NAME);
  ck_assert_int_eq(frond_leaf_set_option(L, "fit.no_such_key", "1"), FROND_ERR_UNKNOWN_NAME);
  static const char *const bad[][2] = {
    {"outliers", "-1"}, {"outliers", "on"}, {"outliers", "8x"}, {"petiole", "2"}, {"petiole", "yes"},
    {"boundary", "round"}, {"alpha", "0.5"}, {"alpha", "nan"}, {"nodes", "delaunay"}, {"edge", "-1"},
    {"edge", "inf"}, {"node_fraction", "0"}, {"node_fraction", "1.5"}, {"max_fraction", "0"},
    {"max_fraction", "2"}, {"tolerance", "-0.1"}, {"guide", "w"}, {"values", "cooked"},
    {"smooth.k", "5"}, {"smooth.k", "65"}, {"smooth.k", "6.5"}, {"noise.k", "64"}, {"noise.k", ""},
    {"scheme", "rbf"}, {"scheme", "ct-user"}, {"fold.max", "1.5"}, {"fold.max", "-0.1"},
    {"fit.local.neighbors", "0"}};
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++)
    ck_assert_msg(frond_leaf_set_option(L, bad[k][0], bad[k][1]) == FROND_ERR_INVALID, "%s=%s accepted",
                  bad[k][0], bad[k][1]);
  ck_assert_ptr_nonnull(strstr(frond_leaf_last_message(L), "local.neighbors"));
  ck_assert_int_eq(frond_leaf_set_option(L, NULL, "1"), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_leaf_set_option(L, "alpha", NULL), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_leaf_set_option(NULL, "alpha", "2"), FROND_ERR_INVALID);
  static const char *const good[][2] = {
    {"outliers", "off"}, {"outliers", "6"}, {"petiole", "0"}, {"boundary", "convex"}, {"alpha", "3"},
    {"nodes", "greedy"}, {"nodes", "auto"}, {"edge", "0"}, {"node_fraction", "0.2"},
    {"max_fraction", "1"}, {"tolerance", "0"}, {"guide", "none"}, {"values", "raw"},
    {"smooth.k", "6"}, {"smooth.k", "64"}, {"noise.k", "63"}, {"scheme", "ct-rbf-local"},
    {"fold.max", "0"}, {"fit.local.neighbors", "8"}};
  for (size_t k = 0; k < sizeof good / sizeof good[0]; k++)
    ck_assert_msg(frond_leaf_set_option(L, good[k][0], good[k][1]) == FROND_OK, "%s=%s: %s", good[k][0],
                  good[k][1], frond_leaf_last_message(L));

  /* a fit option the scheme does not read is refused, whichever comes first */
  ck_assert_int_eq(frond_leaf_set_option(L, "scheme", "linear"), FROND_ERR_INVALID);
  ck_assert_ptr_nonnull(strstr(frond_leaf_last_message(L), "local.neighbors"));
  frond_leaf *L2 = NULL;
  ck_assert_int_eq(frond_leaf_create(&L2, NULL), FROND_OK);
  ck_assert_int_eq(frond_leaf_set_option(L2, "scheme", "ct-nielson"), FROND_OK);
  ck_assert_int_eq(frond_leaf_set_option(L2, "fit.kernel", "tps"), FROND_ERR_INVALID);
  ck_assert_ptr_nonnull(strstr(frond_leaf_last_message(L2), "fits no RBF"));
  ck_assert_int_eq(frond_leaf_set_option(L2, "fit.element", "reduced"), FROND_OK);
  frond_leaf_destroy(&L2);

  /* boundary and guide arguments */
  double pts[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0}, nanpts[9] = {0, 0, 0, NAN, 0, 0, 0, 1, 0};
  ck_assert_int_eq(frond_leaf_set_boundary(L, 2, 3, pts), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_leaf_set_boundary(L, 3, 4, pts), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_leaf_set_boundary(L, 3, 3, NULL), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_leaf_set_boundary(L, 3, 3, nanpts), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_leaf_set_boundary(NULL, 3, 3, pts), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_leaf_set_guide(L, 1, pts), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_leaf_set_guide(L, 2, NULL), FROND_ERR_INVALID);
  frond_leaf_destroy(&L);
  ck_assert_ptr_null(L);

  /* scans the pipeline refuses */
  ck_assert_int_eq(frond_leaf_create(&L, NULL), FROND_OK);
  synth s = make_synth(9, 1500, 3, 0);
  ck_assert_int_eq(frond_leaf_run(L, s.n, NULL), FROND_ERR_TOO_FEW);
  ck_assert_int_eq(frond_leaf_run(L, 0, s.xyz), FROND_ERR_TOO_FEW);
  ck_assert_int_eq(frond_leaf_run(L, 40, s.xyz + 300), FROND_ERR_TOO_FEW);
  ck_assert_int_eq(frond_leaf_run(NULL, s.n, s.xyz), FROND_ERR_INVALID);
  double keep = s.xyz[3 * 100 + 1];
  s.xyz[3 * 100 + 1] = NAN;
  ck_assert_int_eq(frond_leaf_run(L, s.n, s.xyz), FROND_ERR_INVALID);
  ck_assert_ptr_nonnull(strstr(frond_leaf_last_message(L), "101"));
  s.xyz[3 * 100 + 1] = INFINITY;
  ck_assert_int_eq(frond_leaf_run(L, s.n, s.xyz), FROND_ERR_INVALID);
  s.xyz[3 * 100 + 1] = keep;
  /* boundary given but never set */
  ck_assert_int_eq(frond_leaf_set_option(L, "boundary", "given"), FROND_OK);
  ck_assert_int_eq(frond_leaf_run(L, s.n, s.xyz), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_leaf_set_option(L, "boundary", "concave"), FROND_OK);
  /* a success, then a failure: the old results go */
  ck_assert_int_eq(frond_leaf_set_option(L, "scheme", "ct-lsq"), FROND_OK);
  ck_assert_int_ge(frond_leaf_run(L, s.n, s.xyz), 0);
  ck_assert_ptr_nonnull(frond_leaf_report_of(L));
  ck_assert_int_eq(frond_leaf_run(L, 10, s.xyz), FROND_ERR_TOO_FEW);
  ck_assert_ptr_null(frond_leaf_report_of(L));
  ck_assert_ptr_null(frond_leaf_mesh(L));
  ck_assert_int_eq(frond_leaf_npoints(L), 0);
  ck_assert_int_eq(frond_leaf_write(L, "/tmp", 0), FROND_ERR_STATE);
  free_synth(&s);

  /* destroy is NULL-safe and nulls the pointer */
  frond_leaf_destroy(&L);
  ck_assert_ptr_null(L);
  frond_leaf_destroy(&L);
  frond_leaf_destroy(NULL);
}
END_TEST

/* ---- 16. droplets on the fitted leaf --------------------------------------------------------- */

START_TEST(droplets_run_down_the_leaf)
{
  synth s = make_synth(1, 2500, 3, 0);
  frond_leaf *L = run_opts(s.n, s.xyz, NULL);
  const frond_leaf_report *r = frond_leaf_report_of(L);
  const frond_interp *it = frond_leaf_surface(L);
  const frond_mesh *m = frond_leaf_mesh(L);
  /* the scanner's down, (0, 0, -1), in the plane frame */
  frond_droplet_options o;
  frond_droplet_defaults(&o);
  for (int k = 0; k < 3; k++) o.gravity[k] = -r->rotation[3 * k + 2];
  /* interior nodes: on no boundary edge */
  frond_index nn = frond_mesh_npoints(m), nt = frond_mesh_ntriangles(m);
  const frond_index *tri = frond_mesh_triangles(m), *nb = frond_mesh_neighbors(m);
  const double *xy = frond_mesh_xy(m);
  unsigned char *onb = calloc((size_t)nn, 1);
  for (frond_index t = 0; t < nt; t++)
    for (int k = 0; k < 3; k++)
      if (nb[3 * t + k] < 0) onb[tri[3 * t + (k + 1) % 3]] = onb[tri[3 * t + (k + 2) % 3]] = 1;
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (frond_index i = 0; i < nn; i++)
    for (int d = 0; d < 2; d++) lo[d] = fmin(lo[d], xy[2 * i + d]), hi[d] = fmax(hi[d], xy[2 * i + d]);
  /* a step may lose potential up to tol x mesh size x |g| (the path's own
   * rejection threshold); twice that allows for the exit bisection */
  double diag = hypot(hi[0] - lo[0], hi[1] - lo[1]), slack = 2 * o.tol * diag;
  int paths = 0;
  for (frond_index i = nn / 7; i < nn && paths < 4; i += nn / 5) {
    frond_index v = i;
    while (v < nn && onb[v]) v++;
    if (v == nn) break;
    frond_index np = 0;
    double *p = NULL;
    frond_droplet_stop stop = 0;
    frond_error err;
    ck_assert_msg(frond_droplet_path(it, xy + 2 * v, &o, &np, &p, &stop, &err) == FROND_OK, "%s", err.message);
    ck_assert_msg(stop == FROND_DROPLET_LEFT_LEAF || stop == FROND_DROPLET_HOLLOW, "stop %d", (int)stop);
    ck_assert_double_eq(p[0], xy[2 * v]);
    ck_assert_double_eq(p[1], xy[2 * v + 1]);
    double prev = -INFINITY;
    for (frond_index j = 0; j < np; j++) {
      double pot = o.gravity[0] * p[3 * j] + o.gravity[1] * p[3 * j + 1] + o.gravity[2] * p[3 * j + 2];
      ck_assert_msg(pot >= prev - slack, "path %d point %lld: g.X %.15g after %.15g", paths, (long long)j,
                    pot, prev);
      prev = fmax(prev, pot);
      double w;
      ck_assert_int_ge(frond_interp_eval(it, 1, p + 3 * j, &w, NULL), 0);
      if (isfinite(w)) ck_assert_double_eq_tol(w, p[3 * j + 2], 1e-10 * r->height_range);
    }
    free(p);
    paths++;
  }
  ck_assert_int_ge(paths, 3);
  free(onb);
  frond_leaf_destroy(&L);
  free_synth(&s);
}
END_TEST

/* ---- regressions -------------------------------------------------------------------------- */

/* A noiseless scan has no outliers: the spike test's robust scale must not
 * fall to rounding level (it has a floor of 1e-6 of the height range), or
 * residuals of 1e-14 at the rim would be "8 sigmas". */
START_TEST(noiseless_scan_keeps_every_point)
{
  frond_index n;
  double *p = ellipse_scan(20, 20, 0.7, 0.6, cap, 5, &n);
  frond_leaf *L = run_opts(n, p, FAST);
  ck_assert_int_eq(frond_leaf_report_of(L)->outliers_removed, 0);
  frond_leaf_destroy(&L);
  free(p);
}
END_TEST

/* One far point above the leaf goes alone: the isolation test's sorted list
 * of the 8 nearest distances must be filled before it is compared with
 * (it once read an unset slot, and 9 good neighbours went too). */
START_TEST(a_far_point_goes_alone)
{
  synth s = make_synth(3, 2500, 0, 0);
  frond_leaf *L = run_opts(s.n, s.xyz, FAST);
  frond_leaf_report frame = *frond_leaf_report_of(L);
  ck_assert_int_eq(frame.outliers_removed, 0);
  frond_leaf_destroy(&L);
  double *p = malloc(sizeof(double) * 3 * (size_t)(s.n + 1)), far[3] = {20, 5, 40};
  memcpy(p, s.xyz, sizeof(double) * 3 * (size_t)s.n);
  frond_leaf_to_scanner(&frame, 1, far, p + 3 * s.n);
  L = run_opts(s.n + 1, p, FAST);
  ck_assert_int_eq(frond_leaf_report_of(L)->outliers_removed, 1);
  frond_leaf_destroy(&L);
  free(p);
  free_synth(&s);
}
END_TEST

/* max_fraction is a hard cap even when an explicit edge asks for more nodes:
 * both routes coarsen the boundary too (the outline was once resampled at
 * the asked edge only, and 97 (gmsh) or 85 (greedy) nodes came for a cap of
 * 50). */
START_TEST(explicit_edge_respects_the_cap)
{
  synth s = make_synth(5, 2500, 3, 0);
  for (int greedy = 0; greedy < 2; greedy++) {
    frond_leaf *L = run_opts(s.n, s.xyz, OPTS("edge", "1", "max_fraction", "0.02", "nodes",
                                              greedy ? "greedy" : "auto", "scheme", "ct-lsq"));
    frond_index cap = (frond_index)floor(0.02 * (double)frond_leaf_npoints(L));
    ck_assert_msg(frond_leaf_report_of(L)->triangulation_points <= cap, "%s: %lld nodes, cap %lld",
                  greedy ? "greedy" : "gmsh", (long long)frond_leaf_report_of(L)->triangulation_points,
                  (long long)cap);
    frond_leaf_destroy(&L);
  }
  free_synth(&s);
}
END_TEST

/* Two leaf pipelines at once (Gmsh's sessions serialised inside, everything
 * else concurrent) give the serial runs' results bit for bit. */
typedef struct leaf_job {
  const synth *scan;
  const char *nodes;
  frond_leaf_report report;
  double *node_values;
  frond_index nnodes;
  int status;
} leaf_job;

static void *run_leaf_job(void *arg)
{
  leaf_job *j = arg;
  frond_leaf *L = NULL;
  j->status = frond_leaf_create(&L, NULL);
  if (j->status >= 0) j->status = frond_leaf_set_option(L, "nodes", j->nodes);
  if (j->status >= 0) j->status = frond_leaf_run(L, j->scan->n, j->scan->xyz);
  if (j->status >= 0) {
    j->report = *frond_leaf_report_of(L);
    const frond_mesh *m = frond_leaf_mesh(L);
    j->nnodes = frond_mesh_npoints(m);
    j->node_values = malloc(sizeof(double) * (size_t)j->nnodes);
    memcpy(j->node_values, frond_leaf_node_values(L), sizeof(double) * (size_t)j->nnodes);
  }
  frond_leaf_destroy(&L);
  return NULL;
}

START_TEST(two_threads_bit_identical)
{
  synth a = make_synth(5, 3000, 0, 0), b = make_synth(6, 3500, 0, 0);
  const char *nodes = _i ? "greedy" : "auto";
  leaf_job serial[2] = {{.scan = &a, .nodes = nodes}, {.scan = &b, .nodes = nodes}};
  leaf_job both[2] = {{.scan = &a, .nodes = nodes}, {.scan = &b, .nodes = nodes}};
  for (int k = 0; k < 2; k++) run_leaf_job(&serial[k]);
  pthread_t t[2];
  for (int k = 0; k < 2; k++) ck_assert_int_eq(pthread_create(&t[k], NULL, run_leaf_job, &both[k]), 0);
  for (int k = 0; k < 2; k++) ck_assert_int_eq(pthread_join(t[k], NULL), 0);
  for (int k = 0; k < 2; k++) {
    ck_assert_msg(serial[k].status >= 0 && both[k].status == serial[k].status, "status %d",
                  both[k].status);
    const frond_leaf_report *r = &serial[k].report, *c = &both[k].report;
    ck_assert(r->scaled_rms == c->scaled_rms && r->surface_area == c->surface_area &&
              r->c == c->c && r->triangles == c->triangles);
    ck_assert_int_eq(serial[k].nnodes, both[k].nnodes);
    ck_assert(!memcmp(serial[k].node_values, both[k].node_values,
                      sizeof(double) * (size_t)serial[k].nnodes));
    free(serial[k].node_values), free(both[k].node_values);
  }
  free_synth(&a), free_synth(&b);
}
END_TEST

/* The threads option: in force during the run (as the progress callback
 * sees it), the caller's setting back afterwards, the same results. */
static void threads_seen(void *ctx, const char *step, int done, double seconds)
{
  (void)step, (void)done, (void)seconds;
#ifdef _OPENMP
  int *seen = ctx;
  if (omp_get_max_threads() != 1) *seen = omp_get_max_threads();
#else
  (void)ctx;
#endif
}

START_TEST(threads_option)
{
  synth a = make_synth(8, 2500, 0, 0);
  frond_leaf *one = NULL, *dflt = NULL;
  ck_assert_int_eq(frond_leaf_create(&one, NULL), FROND_OK);
  ck_assert_int_eq(frond_leaf_set_option(one, "threads", "1"), FROND_OK);
  ck_assert_int_eq(frond_leaf_set_option(one, "threads", "-1"), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_leaf_set_option(one, "threads", "two"), FROND_ERR_INVALID);
  int seen = 0;
  frond_leaf_set_progress(one, threads_seen, &seen);
#ifdef _OPENMP
  omp_set_num_threads(2);
#endif
  ck_assert_int_ge(frond_leaf_run(one, a.n, a.xyz), 0);
  ck_assert_msg(seen == 0, "a run with threads=1 saw %d OpenMP threads", seen);
#ifdef _OPENMP
  ck_assert_int_eq(omp_get_max_threads(), 2);
#endif
  ck_assert_int_eq(frond_leaf_create(&dflt, NULL), FROND_OK);
  ck_assert_int_ge(frond_leaf_run(dflt, a.n, a.xyz), 0);
  ck_assert(frond_leaf_report_of(one)->scaled_rms == frond_leaf_report_of(dflt)->scaled_rms);
  ck_assert(frond_leaf_report_of(one)->surface_area == frond_leaf_report_of(dflt)->surface_area);
  frond_leaf_destroy(&one);
  frond_leaf_destroy(&dflt);
  free_synth(&a);
}
END_TEST

static Suite *suite(void)
{
  Suite *s = suite_create("leaf");
  TCase *t = tcase_create("leaf");
  tcase_set_timeout(t, 120);
  tcase_add_loop_test(t, quadratic_scan_is_reproduced, 0, 3);
  tcase_add_test(t, frame_of_a_tilted_plane);
  tcase_add_loop_test(t, two_threads_bit_identical, 0, 2);
  tcase_add_test(t, threads_option);
  tcase_add_test(t, invariant_under_motion_and_scale);
  tcase_add_loop_test(t, closer_to_truth_than_the_noise, 0, 2);
  tcase_add_test(t, distances_across_the_surface);
  tcase_add_test(t, area_of_a_paraboloid_cap);
  tcase_add_test(t, outline_of_an_l);
  tcase_add_test(t, spikes_and_a_far_point_are_removed);
  tcase_add_test(t, petiole_is_trimmed);
  tcase_add_test(t, a_curled_scan_is_fitted_or_refused);
  tcase_add_test(t, nodes_respect_the_budget);
  tcase_add_test(t, given_boundary_is_used);
  tcase_add_test(t, roles_agree_with_the_report);
  tcase_add_test(t, display_refines_the_mesh);
  tcase_add_test(t, writes_every_file);
  tcase_add_test(t, errors_and_states);
  tcase_add_test(t, droplets_run_down_the_leaf);
  tcase_add_test(t, noiseless_scan_keeps_every_point);
  tcase_add_test(t, a_far_point_goes_alone);
  tcase_add_test(t, explicit_edge_respects_the_cap);
  suite_add_tcase(s, t);
  return s;
}

int main(void) { return test_run_suite(suite()); }
