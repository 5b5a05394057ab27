/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Leaves that are no height field: the parametric fit (lib/leaf/flatten.c,
 * distance.c, score.c) on rolled and cupped blades, flat ones beside them.
 *
 * The scans are made here, independently of frond_synth_leaf: a blade of
 * half-width hw(t) = W/2 K t^0.6 (1 - t)^1.2 along a midrib of length L,
 * sampled on a jittered grid of the flat blade, then
 * - rolled: wrapped onto a cylinder of radius R around the midrib (an
 *   isometry: the area is the outline's), margins turning up to 120 degrees;
 * - cupped: laid on a sphere of radius R by the inverse azimuthal
 *   equidistant map about the blade's middle (area element R sin(r/R) / r);
 * - flat: left in its plane;
 * with isotropic normal noise of sigma, then moved by a random rotation,
 * scale and shift.  Each run is scored against the truth: the area with
 * the margin within 2% of the true area, the RMS distance of the true
 * points to the surface at most 0.4 sigma, at least 98% of a dense
 * noiseless sample of the blade, out to its very edge, within 3 sigma + 2%
 * of the spacing of the surface, and no more than 1% of the points removed. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "leaf/leaf_impl.h"
#include "testutil.h"

enum { FLAT, ROLLED, CUPPED, DROOPED, TWISTED };

typedef struct shape {
  int kind;
  double R;     /* roll or cup radius, mm */
  double width; /* W, mm */
  double noise; /* sigma, mm */
  frond_index points;
} shape;

static const double LEN = 70;

static double half_width(double width, double t)
{
  /* K: the widest point, at t = 1/3, is W/2 */
  const double t0 = 1.0 / 3, K = 1 / (pow(t0, 0.6) * pow(1 - t0, 1.2));
  return t <= 0 || t >= 1 ? 0 : 0.5 * width * K * pow(t, 0.6) * pow(1 - t, 1.2);
}

/* The point of the bent blade over flat (x, y). */
static void place(const shape *S, double x, double y, double q[3])
{
  if (S->kind == ROLLED) {
    q[0] = x, q[1] = S->R * sin(y / S->R), q[2] = S->R * (1 - cos(y / S->R));
  } else if (S->kind == CUPPED) {
    double dx = x - 0.4 * LEN, r = hypot(dx, y), f = r > 0 ? S->R * sin(r / S->R) / r : 1;
    q[0] = 0.4 * LEN + f * dx, q[1] = f * y, q[2] = S->R * (1 - cos(r / S->R));
  } else if (S->kind == DROOPED) {
    q[0] = S->R * sin(x / S->R), q[1] = y, q[2] = S->R * (1 - cos(x / S->R));
  } else if (S->kind == TWISTED) {
    double a = x / S->R; /* R: the length over which the blade turns one radian */
    q[0] = x, q[1] = y * cos(a), q[2] = y * sin(a);
  } else {
    q[0] = x, q[1] = y, q[2] = 0;
  }
}

/* The blade's true area: the area element over the flat blade, midpoint
 * rule on a fine grid of each cross-section. */
static double true_area(const shape *S)
{
  enum { NX = 3000, NY = 600 };
  double a = 0;
  for (int i = 0; i < NX; i++) {
    double x = (i + 0.5) * LEN / NX, hw = half_width(S->width, x / LEN);
    for (int j = 0; j < NY; j++) {
      double y = -hw + (j + 0.5) * 2 * hw / NY, J = 1;
      if (S->kind == CUPPED) {
        double r = hypot(x - 0.4 * LEN, y);
        J = r > 0 ? S->R * sin(r / S->R) / r : 1;
      }
      if (S->kind == TWISTED) J = sqrt(1 + (y / S->R) * (y / S->R));
      a += J * (2 * hw / NY) * (LEN / NX);
    }
  }
  return a;
}

static double normal(unsigned long long *s)
{
  double u = test_uniform(s), v = test_uniform(s);
  return sqrt(-2 * log(u > 1e-300 ? u : 1e-300)) * cos(6.283185307179586 * v);
}

typedef struct motion {
  double R[9], scale, shift[3];
} motion;

/* A random rotation (a uniform unit quaternion), a scale and a shift. */
static motion random_motion(unsigned long long *s, double scale)
{
  double q[4], n = 0;
  for (int k = 0; k < 4; k++) q[k] = normal(s), n += q[k] * q[k];
  n = sqrt(n);
  for (int k = 0; k < 4; k++) q[k] /= n;
  double a = q[0], b = q[1], c = q[2], d = q[3];
  motion m = {{a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c),
               2 * (b * c + a * d), a * a - b * b + c * c - d * d, 2 * (c * d - a * b),
               2 * (b * d - a * c), 2 * (c * d + a * b), a * a - b * b - c * c + d * d},
              scale,
              {0, 0, 0}};
  for (int k = 0; k < 3; k++) m.shift[k] = scale * (200 * test_uniform(s) - 100);
  return m;
}

static void move(const motion *m, double *q)
{
  double v[3] = {q[0], q[1], q[2]};
  for (int r = 0; r < 3; r++)
    q[r] = m->scale * (m->R[3 * r] * v[0] + m->R[3 * r + 1] * v[1] + m->R[3 * r + 2] * v[2]) +
           m->shift[r];
}

/* The jittered grid of the flat blade at spacing h (jitter 0: a plain
 * grid), placed, with noise of sigma when xyz is not truth; *n points. */
static void sample(const shape *S, double h, double jitter, unsigned long long *seed,
                   const motion *m, double **xyz, double **truth, frond_index *n)
{
  double W = S->width;
  int nx = (int)(LEN / h) + 2, ny = (int)(W / h) + 2;
  double *p = malloc(sizeof(double) * 3 * ((size_t)nx * ny + 3));
  double *t = truth ? malloc(sizeof(double) * 3 * ((size_t)nx * ny + 3)) : NULL;
  frond_index k = 0;
  for (int i = 0; i < nx; i++)
    for (int j = 0; j < ny; j++) {
      double x = (i + 0.5 + jitter * (test_uniform(seed) - 0.5)) * h;
      double y = -0.5 * W + (j + 0.5 + jitter * (test_uniform(seed) - 0.5)) * h;
      if (!(fabs(y) < half_width(W, x / LEN))) continue;
      double q[3];
      place(S, x, y, q);
      if (t) {
        memcpy(t + 3 * k, q, sizeof q);
        move(m, t + 3 * k);
        for (int d = 0; d < 3; d++) q[d] += S->noise * normal(seed);
      }
      memcpy(p + 3 * k, q, sizeof q);
      move(m, p + 3 * k);
      k++;
    }
  if (t) /* three far outliers, no truth */
    for (int o = 0; o < 3; o++) {
      double q[3] = {LEN * (3 + o), -2 * LEN, LEN * (1 + 2 * o)};
      memcpy(p + 3 * k, q, sizeof q);
      move(m, p + 3 * k);
      t[3 * k] = t[3 * k + 1] = t[3 * k + 2] = NAN;
      k++;
    }
  *xyz = p;
  if (truth) *truth = t;
  *n = k;
}

typedef struct score {
  double area_error, truth_sigmas, covered, removed;
  int parametric;
} score;

/* The share of the dense noiseless points (scanner frame) within tol of
 * the run's surface: each searched from the parameters of its nearest
 * kept scan point. */
static double coverage(frond_leaf *L, frond_index m, const double *dense, double tol)
{
  frond__kdtree *t = NULL;
  REQUIRE(frond__kdtree_create(&t, L->n, L->uvw, NULL) == FROND_OK);
  double *p = malloc(sizeof(double) * 3 * (size_t)m), *st = malloc(sizeof(double) * 2 * (size_t)m);
  double *d = malloc(sizeof(double) * (size_t)m), *near = malloc(sizeof(double) * 3 * (size_t)m);
  frond_leaf_to_plane(&L->report, m, dense, p);
  for (frond_index i = 0; i < m; i++) {
    frond_index j;
    frond__kdtree_knn(t, p + 3 * i, 1, &j, NULL);
    st[2 * i] = L->param[2 * j], st[2 * i + 1] = L->param[2 * j + 1];
  }
  REQUIRE(frond__leaf_nearest(L, m, p, st, d, near, NULL) == FROND_OK);
  frond_index in = 0;
  for (frond_index i = 0; i < m; i++) {
    double e = 0;
    for (int k = 0; k < 3; k++) e += (p[3 * i + k] - near[3 * i + k]) * (p[3 * i + k] - near[3 * i + k]);
    in += isfinite(e) && sqrt(e) <= tol;
  }
  frond__kdtree_destroy(&t);
  free(p), free(st), free(d), free(near);
  return (double)in / (double)m;
}

/* A scan of blade S with noise and 3 outliers, moved by a random motion
 * from seed (scale 1), with its truth; *n points. */
static void moved_scan(const shape *S, unsigned long long seed, double **xyz, double **truth,
                       frond_index *n)
{
  unsigned long long s = seed;
  motion m = random_motion(&s, 1);
  sample(S, sqrt(true_area(S) / (double)S->points), 0.8, &s, &m, xyz, truth, n);
}

static score fit_and_score(const shape *S, unsigned long long seed, double scale,
                           const char *surface)
{
  unsigned long long s = seed;
  motion m = random_motion(&s, scale);
  double A = true_area(S), h = sqrt(A / (double)S->points);
  double *xyz, *truth, *dense;
  frond_index n, nd;
  sample(S, h, 0.8, &s, &m, &xyz, &truth, &n);
  sample(S, h / 2, 0, &s, &m, &dense, NULL, &nd);
  frond_leaf *L = NULL;
  ck_assert_int_eq(frond_leaf_create(&L, NULL), FROND_OK);
  if (surface) ck_assert_int_eq(frond_leaf_set_option(L, "surface", surface), FROND_OK);
  frond_status st = frond_leaf_run(L, n, xyz);
  ck_assert_msg(st >= 0, "kind %d R %g seed %llu: %s", S->kind, S->R, seed, frond_leaf_last_message(L));
  const frond_leaf_report *r = frond_leaf_report_of(L);
  score sc;
  double rms;
  ck_assert_int_eq(frond_leaf_truth_rms(L, n, truth, S->noise * scale, &rms, NULL), FROND_OK);
  sc.truth_sigmas = r->truth_distance / (S->noise * scale);
  sc.area_error = r->surface_area_margin / (scale * scale) / A - 1;
  sc.covered = coverage(L, nd, dense, scale * (3 * S->noise + 0.02 * h));
  sc.removed = (double)(r->outliers_removed - 3 + r->petiole_removed) / (double)(n - 3);
  sc.parametric = r->parametric;
  fprintf(stderr,
          "kind %d R %g seed %llu scale %g: %s, area %+.2f%%, truth %.3f sigma, covered %.2f%%, "
          "removed %.2f%% (%lld outliers), fold %.3f, steep %.3f, distortion %.3f/%.3f\n",
          S->kind, S->R, seed, scale, r->parametric ? "parametric" : "height", 100 * sc.area_error,
          sc.truth_sigmas, 100 * sc.covered, 100 * sc.removed, (long long)r->outliers_removed,
          r->fold_fraction, r->steep_fraction, r->area_distortion, r->angle_distortion);
  frond_leaf_destroy(&L);
  free(xyz), free(truth), free(dense);
  return sc;
}

static void check_targets(score sc)
{
  ck_assert_msg(fabs(sc.area_error) <= 0.02, "area %+.2f%%", 100 * sc.area_error);
  ck_assert_msg(sc.truth_sigmas <= 0.4, "truth %.3f sigma", sc.truth_sigmas);
  ck_assert_msg(sc.covered >= 0.98, "covered %.2f%%", 100 * sc.covered);
  ck_assert_msg(sc.removed <= 0.01, "removed %.2f%%", 100 * sc.removed);
}

/* Rolled blades, margins turned 57 to 115 degrees, moved and scaled: the
 * steep ones fitted as parametric surfaces on their own, all to the
 * targets. */
START_TEST(rolled_blades_meet_the_targets)
{
  const double radius[] = {20, 14, 10};
  const double scale[] = {1, 1e-3, 1e4};
  shape S = {ROLLED, radius[_i], 40, 0.02, 4000};
  score sc = fit_and_score(&S, 11 + (unsigned long long)_i, scale[_i], NULL);
  /* margins steeper than 60 degrees need the parametric fit; a gentler
   * roll may take the height field */
  if (0.5 * S.width / S.R > M_PI / 3) ck_assert_int_eq(sc.parametric, 1);
  check_targets(sc);
}
END_TEST

/* A cupped blade (on a sphere: no flattening keeps every length) and a
 * flat one forced through the parametric route. */
START_TEST(cupped_and_flat_blades_meet_the_targets)
{
  shape cup = {CUPPED, 28, 40, 0.02, 4000};
  score sc = fit_and_score(&cup, 21, 1, "parametric");
  ck_assert_int_eq(sc.parametric, 1);
  check_targets(sc);
  shape flat = {FLAT, 0, 40, 0.02, 4000};
  sc = fit_and_score(&flat, 22, 10, "parametric");
  check_targets(sc);
  sc = fit_and_score(&flat, 22, 10, NULL);
  ck_assert_int_eq(sc.parametric, 0);
  check_targets(sc);
}
END_TEST

/* Bent along the midrib (the tip drooping 100 and 160 degrees from the
 * base) and twisted about it (the tip turned 70 degrees): kinds of curl
 * the fit was not tuned on. */
START_TEST(drooping_and_twisted_blades_meet_the_targets)
{
  const shape shapes[] = {{DROOPED, 40, 40, 0.02, 4000},
                          {DROOPED, 25, 40, 0.02, 4000},
                          {TWISTED, 57, 40, 0.02, 4000}};
  const double scale[] = {1, 1e-2, 1e3};
  score sc = fit_and_score(&shapes[_i], 31 + (unsigned long long)_i, scale[_i], NULL);
  check_targets(sc);
}
END_TEST

/* Asked for a height field, a rolled blade is refused with the share that
 * folds and the option that fits it. */
START_TEST(a_height_field_refuses_a_roll)
{
  shape S = {ROLLED, 8, 40, 0.02, 3000};
  double *xyz, *truth;
  frond_index n;
  moved_scan(&S, 5, &xyz, &truth, &n);
  frond_leaf *L = NULL;
  ck_assert_int_eq(frond_leaf_create(&L, NULL), FROND_OK);
  ck_assert_int_eq(frond_leaf_set_option(L, "surface", "height"), FROND_OK);
  ck_assert_int_eq(frond_leaf_run(L, n, xyz), FROND_ERR_INVALID);
  const char *msg = frond_leaf_last_message(L);
  ck_assert_msg(strstr(msg, "folds") && strstr(msg, "surface parametric"), "%s", msg);
  ck_assert_int_eq(frond_leaf_set_option(L, "surface", "sideways"), FROND_ERR_INVALID);
  frond_leaf_destroy(&L);
  free(xyz), free(truth);
}
END_TEST

/* The parametric route does not depend on units or point order: a rolled
 * blade scaled by 1e-150 and 1e50, and its points reversed, give the same
 * counts and the same scaled figures (to 1e-4: Rippa's c moves with rounding). */
START_TEST(the_parametric_fit_ignores_units_and_order)
{
  shape S = {ROLLED, 10, 40, 0.02, 3000};
  double *xyz, *truth;
  frond_index n;
  moved_scan(&S, 9, &xyz, &truth, &n);
  double *q = malloc(sizeof(double) * 3 * (size_t)n);
  frond_leaf_report ref = {0};
  for (int run = 0; run < 4; run++) {
    const double scale = run == 1 ? 1e-150 : run == 2 ? 1e50 : 1;
    for (frond_index i = 0; i < n; i++) {
      frond_index j = run == 3 ? n - 1 - i : i;
      for (int d = 0; d < 3; d++) q[3 * i + d] = scale * xyz[3 * j + d];
    }
    frond_leaf *L = NULL;
    ck_assert_int_eq(frond_leaf_create(&L, NULL), FROND_OK);
    ck_assert_msg(frond_leaf_run(L, n, q) >= 0, "run %d: %s", run, frond_leaf_last_message(L));
    const frond_leaf_report *r = frond_leaf_report_of(L);
    ck_assert_int_eq(r->parametric, 1);
    if (run == 0) {
      ref = *r;
    } else {
      ck_assert_int_eq(r->triangulation_points, ref.triangulation_points);
      ck_assert_int_eq(r->points_tested, ref.points_tested);
      ck_assert_int_eq(r->outliers_removed, ref.outliers_removed);
      ck_assert_msg(fabs(r->scaled_rms / ref.scaled_rms - 1) < 1e-4, "run %d: scaled RMS %.17g vs %.17g",
                    run, r->scaled_rms, ref.scaled_rms);
      ck_assert_msg(fabs(r->surface_area_margin / (scale * scale) / ref.surface_area_margin - 1) < 1e-4,
                    "run %d: area", run);
      ck_assert_msg(fabs(r->area_distortion - ref.area_distortion) < 1e-6, "run %d: distortion", run);
    }
    frond_leaf_destroy(&L);
  }
  free(q), free(xyz), free(truth);
}
END_TEST

static Suite *suite(void)
{
  Suite *s = suite_create("leaf_curl");
  TCase *tc = tcase_create("core");
  tcase_set_timeout(tc, 600);
  tcase_add_loop_test(tc, rolled_blades_meet_the_targets, 0, 3);
  tcase_add_test(tc, cupped_and_flat_blades_meet_the_targets);
  tcase_add_loop_test(tc, drooping_and_twisted_blades_meet_the_targets, 0, 3);
  tcase_add_test(tc, a_height_field_refuses_a_roll);
  tcase_add_test(tc, the_parametric_fit_ignores_units_and_order);
  suite_add_tcase(s, tc);
  return s;
}

int main(void) { return test_run_suite(suite()); }
