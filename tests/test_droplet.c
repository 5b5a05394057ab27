/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Droplet paths on fitted surfaces: straight lines down planes (under any
 * gravity), into the hollow of a bowl, limits, points on the surface, unit
 * 3-D speed, argument errors. */
#define _GNU_SOURCE /* RTLD_DEFAULT */
#include <dlfcn.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

typedef double (*surface_fn)(double u, double v);

static const double PA = 0.3, PB = -0.2; /* the plane's slopes */
static double plane(double u, double v) { return PA * u + PB * v; }
static double bowl(double u, double v) { return u * u + v * v; }
static double level(double u, double v) { (void)u, (void)v; return 0.5; }
static double franke(double u, double v) { return test_function(1, u, v); }

/* ct-rbf-local on n sites, in the unit disc (disc != 0) or the unit square,
 * with linear augmentation so that planes are reproduced exactly. */
static frond_interp *fit_ex(surface_fn fn, int n, int disc, unsigned long long seed,
                            int extrapolate)
{
  double *xy = malloc(sizeof(double) * 2 * (size_t)n), *f = malloc(sizeof(double) * (size_t)n);
  unsigned long long st = seed;
  for (int i = 0; i < n;) {
    double u = test_uniform(&st), v = test_uniform(&st);
    if (disc) {
      u = 2 * u - 1;
      v = 2 * v - 1;
      if (u * u + v * v > 1) continue;
    }
    xy[2 * i] = u;
    xy[2 * i + 1] = v;
    f[i] = fn(u, v);
    i++;
  }
  frond_points *p = NULL;
  ck_assert_int_eq(frond_points_create(&p, n, 1, xy, f, NULL), FROND_OK);
  frond_interp *it = NULL;
  frond_error err;
  ck_assert_int_eq(frond_interp_create(&it, frond_scheme_ct_rbf_local, &err), FROND_OK);
  ck_assert_int_eq(frond_interp_set_degree(it, 1), FROND_OK);
  if (extrapolate) ck_assert_int_eq(frond_interp_set_option(it, "extrapolate", "1"), FROND_OK);
  frond_status s = frond_interp_fit(it, p);
  ck_assert_msg(s >= 0, "fit: %s", frond_interp_last_message(it));
  frond_points_destroy(&p);
  free(xy);
  free(f);
  return it;
}

static frond_interp *fit(surface_fn fn, int n, int disc, unsigned long long seed)
{
  return fit_ex(fn, n, disc, seed, 0);
}

typedef struct path {
  frond_index n;
  double *p;
  frond_droplet_stop stop;
} path;

static path run(const frond_interp *it, double u, double v, const frond_droplet_options *o)
{
  path r = {0, NULL, 0};
  double start[2] = {u, v};
  frond_error err;
  frond_error_clear(&err);
  frond_status st = frond_droplet_path(it, start, o, &r.n, &r.p, &r.stop, &err);
  ck_assert_msg(st == FROND_OK, "droplet: %s", err.message);
  ck_assert_int_ge(r.n, 1);
  ck_assert_double_eq(r.p[0], u);
  ck_assert_double_eq(r.p[1], v);
  return r;
}

/* Every point on the fitted surface: w is the interpolant's value there. */
static void check_on_surface(const frond_interp *it, const path *r)
{
  for (frond_index i = 0; i < r->n; i++) {
    double w;
    ck_assert_int_eq(frond_interp_eval(it, 1, r->p + 3 * i, &w, NULL), FROND_OK);
    ck_assert_msg(fabs(w - r->p[3 * i + 2]) <= 1e-12 * (1 + fabs(w)), "point %lld: w %g vs %g",
                  (long long)i, r->p[3 * i + 2], w);
  }
}

static double chord_sum(const path *r)
{
  double s = 0;
  for (frond_index i = 1; i < r->n; i++) {
    const double *a = r->p + 3 * (i - 1), *b = r->p + 3 * i;
    s += sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) +
              (b[2] - a[2]) * (b[2] - a[2]));
  }
  return s;
}

/* Where the ray from (u, v) along d first meets the mesh's boundary. */
static double ray_to_boundary(const frond_mesh *m, double u, double v, const double d[2])
{
  const frond_index *tri = frond_mesh_triangles(m), *nb = frond_mesh_neighbors(m);
  const double *xy = frond_mesh_xy(m);
  double best = INFINITY;
  for (frond_index t = 0; t < frond_mesh_ntriangles(m); t++)
    for (int k = 0; k < 3; k++) {
      if (nb[3 * t + k] >= 0) continue;
      const double *a = xy + 2 * tri[3 * t + (k + 1) % 3], *b = xy + 2 * tri[3 * t + (k + 2) % 3];
      double ex = b[0] - a[0], ey = b[1] - a[1], det = d[0] * (-ey) - d[1] * (-ex);
      if (det == 0) continue;
      double rx = a[0] - u, ry = a[1] - v;
      double s = (rx * (-ey) - ry * (-ex)) / det, q = (d[0] * ry - d[1] * rx) / det;
      if (s > 0 && q >= 0 && q <= 1) best = fmin(best, s);
    }
  return best;
}

/* Distance from (u, v) to the nearest boundary edge of m. */
static double distance_to_boundary(const frond_mesh *m, double u, double v)
{
  const frond_index *tri = frond_mesh_triangles(m), *nb = frond_mesh_neighbors(m);
  const double *xy = frond_mesh_xy(m);
  double best = INFINITY;
  for (frond_index t = 0; t < frond_mesh_ntriangles(m); t++)
    for (int k = 0; k < 3; k++) {
      if (nb[3 * t + k] >= 0) continue;
      const double *a = xy + 2 * tri[3 * t + (k + 1) % 3], *b = xy + 2 * tri[3 * t + (k + 2) % 3];
      double ex = b[0] - a[0], ey = b[1] - a[1], l2 = ex * ex + ey * ey;
      double q = fmin(1, fmax(0, ((u - a[0]) * ex + (v - a[1]) * ey) / l2));
      best = fmin(best, hypot(u - a[0] - q * ex, v - a[1] - q * ey));
    }
  return best;
}

/* The unit 3-D direction of the tangential part of g on the plane. */
static void plane_direction(const double g[3], double t[3])
{
  double m[3] = {-PA, -PB, 1}, mm = PA * PA + PB * PB + 1;
  double gm = g[0] * m[0] + g[1] * m[1] + g[2] * m[2];
  for (int k = 0; k < 3; k++) t[k] = g[k] - gm / mm * m[k];
  double l = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
  for (int k = 0; k < 3; k++) t[k] /= l;
}

/* Every chord along t, the path ends on the boundary where the exact line
 * meets it, and the chords add up to the straight distance. */
static void check_straight(const frond_interp *it, const path *r, const double t[3])
{
  ck_assert_int_eq(r->stop, FROND_DROPLET_LEFT_LEAF);
  ck_assert_int_ge(r->n, 3);
  check_on_surface(it, r);
  const double *p0 = r->p;
  for (frond_index i = 1; i < r->n; i++) {
    const double *p = r->p + 3 * i;
    double d[3] = {p[0] - p0[0], p[1] - p0[1], p[2] - p0[2]};
    double along = d[0] * t[0] + d[1] * t[1] + d[2] * t[2];
    double off = sqrt(fmax(0, d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - along * along));
    ck_assert_msg(off < 1e-6, "point %lld is %g off the line", (long long)i, off);
    ck_assert(along > 0);
    ck_assert_double_eq_tol(p[2], plane(p[0], p[1]), 1e-8);
  }
  double dir[2] = {t[0] / hypot(t[0], t[1]), t[1] / hypot(t[0], t[1])};
  double reach = ray_to_boundary(frond_interp_mesh(it), p0[0], p0[1], dir);
  const double *e = r->p + 3 * (r->n - 1);
  ck_assert_msg(hypot(e[0] - (p0[0] + reach * dir[0]), e[1] - (p0[1] + reach * dir[1])) < 1e-6,
                "exit (%.12g, %.12g) vs (%.12g, %.12g)", e[0], e[1], p0[0] + reach * dir[0],
                p0[1] + reach * dir[1]);
  double d[3] = {e[0] - p0[0], e[1] - p0[1], e[2] - p0[2]};
  ck_assert_double_eq_tol(chord_sum(r), sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), 1e-9);
}

START_TEST(plane_straight_down)
{
  frond_interp *it = fit(plane, 2000, 1, 21);
  frond_droplet_options o;
  frond_droplet_defaults(&o);
  double t[3];
  plane_direction(o.gravity, t);
  /* straight down the slope: along -(a, b) in the plane */
  ck_assert_double_eq_tol(t[0] / hypot(t[0], t[1]), -PA / hypot(PA, PB), 1e-15);
  ck_assert_double_eq_tol(t[1] / hypot(t[0], t[1]), -PB / hypot(PA, PB), 1e-15);
  const double starts[3][2] = {{0.1, 0.2}, {-0.5, 0.4}, {0.6, -0.6}};
  for (int k = 0; k < 3; k++) {
    path r = run(it, starts[k][0], starts[k][1], NULL);
    check_straight(it, &r, t);
    free(r.p);
  }
  frond_interp_destroy(&it);
  /* an interpolant that extrapolates still stops at the mesh's edge */
  it = fit_ex(plane, 2000, 1, 21, 1);
  double q[2] = {2, 0}, w;
  ck_assert_int_eq(frond_interp_eval(it, 1, q, &w, NULL), FROND_OK);
  ck_assert(isfinite(w));
  path r = run(it, 0.1, 0.2, &o);
  check_straight(it, &r, t);
  free(r.p);
  frond_interp_destroy(&it);
}
END_TEST

START_TEST(plane_tilted_gravity)
{
  frond_interp *it = fit(plane, 2000, 1, 22);
  const double gs[4][3] = {{0.4, 0.1, -1}, {0, 1, 0.2}, {-3, 0, 0}, {0.2, -0.3, -10}};
  for (int k = 0; k < 4; k++) {
    frond_droplet_options o;
    frond_droplet_defaults(&o);
    memcpy(o.gravity, gs[k], sizeof o.gravity);
    double t[3];
    plane_direction(o.gravity, t);
    path r = run(it, -0.2, 0.1, &o);
    check_straight(it, &r, t);
    free(r.p);
  }
  frond_interp_destroy(&it);
}
END_TEST

static double bowl_arc(double r) { return 0.5 * r * sqrt(1 + 4 * r * r) + 0.25 * asinh(2 * r); }

START_TEST(bowl_into_the_hollow)
{
  frond_interp *it = fit(bowl, 2000, 1, 23);
  const double starts[3][2] = {{0.6, 0.3}, {-0.2, -0.7}, {0.05, 0.02}};
  for (int k = 0; k < 3; k++) {
    double u0 = starts[k][0], v0 = starts[k][1], r0 = hypot(u0, v0);
    path r = run(it, u0, v0, NULL);
    ck_assert_int_eq(r.stop, FROND_DROPLET_HOLLOW);
    check_on_surface(it, &r);
    const double *e = r.p + 3 * (r.n - 1);
    ck_assert_msg(hypot(e[0], e[1]) < 1e-3, "stopped at (%g, %g)", e[0], e[1]);
    for (frond_index i = 1; i < r.n; i++) {
      const double *p = r.p + 3 * i;
      /* downhill all the way, and radially */
      ck_assert(p[2] <= p[-1] + 1e-12);
      ck_assert_msg(fabs(p[0] * v0 - p[1] * u0) / r0 < 2e-3, "point %lld off the radius by %g",
                    (long long)i, fabs(p[0] * v0 - p[1] * u0) / r0);
    }
    /* the chords add up to the arc length of the parabola r -> r^2 */
    double arc = bowl_arc(r0) - bowl_arc(hypot(e[0], e[1]));
    ck_assert_msg(fabs(chord_sum(&r) - arc) < 1e-3 * arc, "chords %g, arc %g", chord_sum(&r), arc);
    free(r.p);
  }
  frond_interp_destroy(&it);
}
END_TEST

START_TEST(flat_spot_and_limits)
{
  frond_interp *flat = fit(level, 500, 0, 24);
  path r = run(flat, 0.5, 0.5, NULL);
  ck_assert_int_eq(r.stop, FROND_DROPLET_HOLLOW);
  ck_assert_int_eq(r.n, 1);
  ck_assert_double_eq_tol(r.p[2], 0.5, 1e-12);
  free(r.p);
  frond_interp_destroy(&flat);

  frond_interp *it = fit(plane, 2000, 1, 25);
  frond_droplet_options o;
  frond_droplet_defaults(&o);
  o.max_steps = 3;
  r = run(it, 0.1, 0.1, &o);
  ck_assert_int_eq(r.stop, FROND_DROPLET_MAX_STEPS);
  ck_assert_int_eq(r.n, 4);
  check_on_surface(it, &r);
  free(r.p);
  frond_droplet_defaults(&o);
  o.max_length = 0.3;
  r = run(it, 0.1, 0.1, &o);
  ck_assert_int_eq(r.stop, FROND_DROPLET_MAX_STEPS);
  /* unit 3-D speed: the arc length integrated is the length walked */
  ck_assert_double_eq_tol(chord_sum(&r), 0.3, 1e-9);
  free(r.p);
  frond_interp_destroy(&it);
}
END_TEST

START_TEST(franke_paths_go_downhill)
{
  frond_interp *it = fit(franke, 2000, 0, 26);
  const frond_mesh *m = frond_interp_mesh(it);
  /* the potential never rises by more than the local error allows:
   * |g| tol x the mesh size (about sqrt 2 here) */
  const double rise = 1e-6 * sqrt(2.0) * (1 + 1e-6);
  unsigned long long st = 5;
  int left = 0, hollow = 0;
  for (int k = 0; k < 12; k++) {
    double u = 0.1 + 0.8 * test_uniform(&st), v = 0.1 + 0.8 * test_uniform(&st);
    path r = run(it, u, v, NULL);
    ck_assert_int_ne(r.stop, FROND_DROPLET_MAX_STEPS);
    check_on_surface(it, &r);
    for (frond_index i = 1; i < r.n; i++) ck_assert(r.p[3 * i + 2] <= r.p[3 * i - 1] + rise);
    ck_assert(r.n == 1 || r.p[3 * r.n - 1] < r.p[2]);
    const double *e = r.p + 3 * (r.n - 1);
    if (r.stop == FROND_DROPLET_LEFT_LEAF) {
      left++;
      ck_assert_msg(distance_to_boundary(m, e[0], e[1]) < 1e-8, "exit %g from the edge",
                    distance_to_boundary(m, e[0], e[1]));
    } else {
      hollow++;
      /* a hollow: the gradient (nearly) vanishes, or the point is a local
       * minimum among its neighbours */
      double q[10] = {e[0], e[1], e[0] + 1e-3, e[1], e[0] - 1e-3, e[1], e[0], e[1] + 1e-3,
                      e[0], e[1] - 1e-3}, w[5];
      frond_interp_eval(it, 5, q, w, NULL);
      for (int j = 1; j < 5; j++)
        if (!isnan(w[j])) ck_assert(w[j] >= w[0] - 1e-6);
    }
    free(r.p);
  }
  ck_assert_int_eq(left + hollow, 12);
  frond_interp_destroy(&it);
}
END_TEST

START_TEST(argument_errors)
{
  frond_droplet_options d, o;
  frond_droplet_defaults(&d);
  ck_assert_double_eq(d.gravity[2], -1);
  ck_assert_double_eq(d.tol, 1e-6);
  ck_assert_int_eq(d.max_steps, 100000);
  ck_assert_double_eq(d.hollow, 1e-4);
  frond_droplet_defaults(NULL);

  frond_interp *it = fit(plane, 400, 1, 27);
  frond_index n = 7;
  double *p = (double *)&n, start[2] = {0.1, 0.1};
  frond_droplet_stop stop;
  frond_error err;

#define BAD(code, ...)                                                               \
  do {                                                                               \
    frond_error_clear(&err);                                                         \
    ck_assert_int_eq(frond_droplet_path(__VA_ARGS__, &n, &p, &stop, &err), code);    \
    ck_assert_ptr_null(p);                                                           \
    ck_assert_int_eq(n, 0);                                                          \
    ck_assert_msg(err.message[0] != '\0', "no message");                             \
  } while (0)

  double outside[2] = {3, 0}, bad[2] = {NAN, 0};
  BAD(FROND_ERR_INVALID, it, outside, &d);
  ck_assert_ptr_nonnull(strstr(err.message, "outside"));
  BAD(FROND_ERR_INVALID, it, bad, &d);
  o = d;
  o.gravity[2] = 0;
  BAD(FROND_ERR_INVALID, it, start, &o);
  ck_assert_ptr_nonnull(strstr(err.message, "gravity"));
  o = d;
  o.gravity[0] = NAN;
  BAD(FROND_ERR_INVALID, it, start, &o);
  o = d;
  o.tol = 0;
  BAD(FROND_ERR_INVALID, it, start, &o);
  o = d;
  o.tol = NAN;
  BAD(FROND_ERR_INVALID, it, start, &o);
  o = d;
  o.max_steps = 0;
  BAD(FROND_ERR_INVALID, it, start, &o);
  o = d;
  o.max_length = -1;
  BAD(FROND_ERR_INVALID, it, start, &o);
  o = d;
  o.hollow = -0.1;
  BAD(FROND_ERR_INVALID, it, start, &o);
  BAD(FROND_ERR_INVALID, NULL, start, &d);
  BAD(FROND_ERR_INVALID, it, NULL, &d);
  ck_assert_int_eq(frond_droplet_path(it, start, &d, NULL, &p, &stop, NULL), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_droplet_path(it, start, &d, &n, NULL, &stop, NULL), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_droplet_path(it, start, &d, &n, &p, NULL, NULL), FROND_ERR_INVALID);
  frond_interp_destroy(&it);

  /* not fitted */
  ck_assert_int_eq(frond_interp_create(&it, frond_scheme_ct_rbf_local, NULL), FROND_OK);
  BAD(FROND_ERR_STATE, it, start, &d);
  frond_interp_destroy(&it);

  /* no triangulation to end on */
  double xy[8] = {0, 0, 1, 0, 0, 1, 1, 1}, f[4] = {0, 1, 2, 3};
  frond_points *pts = NULL;
  ck_assert_int_eq(frond_points_create(&pts, 4, 1, xy, f, NULL), FROND_OK);
  ck_assert_int_eq(frond_interp_create(&it, frond_scheme_rbf, NULL), FROND_OK);
  ck_assert_int_ge(frond_interp_fit(it, pts), 0);
  double mid[2] = {0.5, 0.5};
  BAD(FROND_ERR_INVALID, it, mid, &d);
  frond_interp_destroy(&it);
  frond_points_destroy(&pts);
#undef BAD
}
END_TEST

static Suite *suite(void)
{
  Suite *s = suite_create("droplet");
  TCase *t = tcase_create("droplet");
  tcase_set_timeout(t, 120);
  tcase_add_test(t, plane_straight_down);
  tcase_add_test(t, plane_tilted_gravity);
  tcase_add_test(t, bowl_into_the_hollow);
  tcase_add_test(t, flat_spot_and_limits);
  tcase_add_test(t, franke_paths_go_downhill);
  tcase_add_test(t, argument_errors);
  suite_add_tcase(s, t);
  return s;
}

int main(void)
{
  /* The fits solve many small dense systems, where a threaded OpenBLAS only
   * spins (the CLI asks for one thread too). */
  void (*set_threads)(int) = (void (*)(int))dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
  if (set_threads && !getenv("OPENBLAS_NUM_THREADS")) set_threads(1);
  return test_run_suite(suite());
}
