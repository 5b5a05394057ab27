/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* pu-rbf: the partition-of-unity scheme.  Continuity of values and
 * gradients (no jumps where patches begin or end), gradients against
 * finite differences, convergence, coverage of clustered data and of its
 * empty corners, sites on a line, NaN outside the box and continuous
 * extrapolation, its options, MQ with a Rippa c per patch, a row with one
 * site barely off it and planes on it, planes on a row of sites scattered
 * barely across it. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static frond_interp *pu(const char *const *opts)
{
  frond_interp *it = NULL;
  ck_assert_int_eq(frond_interp_create(&it, frond_scheme_pu_rbf, NULL), FROND_OK);
  for (; opts && *opts; opts += 2)
    ck_assert_msg(frond_interp_set_option(it, opts[0], opts[1]) == FROND_OK, "%s=%s: %s",
                  opts[0], opts[1], frond_interp_last_message(it));
  return it;
}

static frond_points *franke_points(frond_index n, const double *xy)
{
  double *f = malloc(sizeof(double) * (size_t)n);
  for (frond_index i = 0; i < n; i++) f[i] = test_function(1, xy[2 * i], xy[2 * i + 1]);
  frond_points *p = NULL;
  ck_assert_int_eq(frond_points_create(&p, n, 1, xy, f, NULL), FROND_OK);
  free(f);
  return p;
}

static frond_interp *fit_franke(frond_index n, unsigned long long seed, const char *const *opts)
{
  double *xy = test_random_sites(n, seed);
  frond_points *p = franke_points(n, xy);
  frond_interp *it = pu(opts);
  frond_status st = frond_interp_fit(it, p);
  /* MQ's systems may warn (ill-conditioned): the fit stands */
  ck_assert_msg(st >= 0, "fit: %d %s", st, frond_interp_last_message(it));
  frond_points_destroy(&p);
  free(xy);
  return it;
}

START_TEST(continuous_with_gradients)
{
  /* pairs of points 1e-9 apart all over the box: a patch edge inside a pair
   * would show as a jump; the gradient against central differences */
  frond_interp *it = fit_franke(3000, 3, NULL);
  enum { M = 20000 };
  double *q = test_random_sites(M, 4), *a = malloc(sizeof(double) * 2 * M),
         *ga = malloc(sizeof(double) * 4 * M);
  double *b = a + M, *gb = ga + 2 * M, *q2 = malloc(sizeof(double) * 2 * M);
  for (int i = 0; i < 2 * M; i++) q[i] = 0.05 + 0.9 * q[i]; /* inside the sites' box */
  for (int i = 0; i < M; i++) {
    q2[2 * i] = q[2 * i] + 1e-9 * cos(i);
    q2[2 * i + 1] = q[2 * i + 1] + 1e-9 * sin(i);
  }
  ck_assert_int_eq(frond_interp_eval(it, M, q, a, ga), FROND_OK);
  ck_assert_int_eq(frond_interp_eval(it, M, q2, b, gb), FROND_OK);
  double jump = 0, gjump = 0;
  for (int i = 0; i < M; i++) {
    ck_assert(isfinite(a[i]) && isfinite(ga[2 * i]) && isfinite(ga[2 * i + 1]));
    jump = fmax(jump, fabs(a[i] - b[i]));
    gjump = fmax(gjump, fmax(fabs(ga[2 * i] - gb[2 * i]), fabs(ga[2 * i + 1] - gb[2 * i + 1])));
  }
  /* |grad| <= 10 on Franke's function: 1e-8 is a slope's worth of 1e-9 */
  ck_assert_msg(jump < 2e-8, "a jump of %g", jump);
  ck_assert_msg(gjump < 1e-5, "a gradient jump of %g", gjump);
  /* central differences, h = 1e-5: error h^2 |s'''| + eps |s| / h */
  double fd = 0;
  for (int i = 0; i < 200; i++) {
    double h = 1e-5, p4[8] = {q[2 * i] + h, q[2 * i + 1], q[2 * i] - h, q[2 * i + 1],
                              q[2 * i], q[2 * i + 1] + h, q[2 * i], q[2 * i + 1] - h},
           v[4];
    ck_assert_int_eq(frond_interp_eval(it, 4, p4, v, NULL), FROND_OK);
    fd = fmax(fd, fabs((v[0] - v[1]) / (2 * h) - ga[2 * i]));
    fd = fmax(fd, fabs((v[2] - v[3]) / (2 * h) - ga[2 * i + 1]));
  }
  ck_assert_msg(fd < 1e-5, "gradient against central differences: %g", fd);
  frond_interp_destroy(&it);
  free(q), free(q2), free(a), free(ga);
}
END_TEST

static double rms_franke(const frond_interp *it)
{
  enum { M = 4000 };
  double *q = test_random_sites(M, 99), v[M], s = 0;
  for (int i = 0; i < 2 * M; i++) q[i] = 0.05 + 0.9 * q[i]; /* inside the sites' box */
  ck_assert_int_eq(frond_interp_eval(it, M, q, v, NULL), FROND_OK);
  for (int i = 0; i < M; i++) s += pow(v[i] - test_function(1, q[2 * i], q[2 * i + 1]), 2);
  free(q);
  return sqrt(s / M);
}

START_TEST(converges)
{
  /* h halves from n to 4n: the error falls by more than 4 (measured about 16) */
  double e[3];
  for (int k = 0; k < 3; k++) {
    frond_interp *it = fit_franke(1000 << (2 * k), 10 + (unsigned long long)k, NULL);
    e[k] = rms_franke(it);
    frond_interp_destroy(&it);
  }
  ck_assert_msg(e[1] < e[0] / 4 && e[2] < e[1] / 4, "RMS %g %g %g", e[0], e[1], e[2]);
  ck_assert_msg(e[2] < 1e-6, "RMS at 16000 sites %g", e[2]);
}
END_TEST

START_TEST(clustered_data_is_covered)
{
  /* three tight clusters of 2000 sites, and 6 lonely sites in the box's
   * corners: every query of the box is covered, every site reproduced */
  enum { NC = 6000, N = NC + 6, G = 120 };
  double *xy = malloc(sizeof(double) * 2 * N), f[N];
  unsigned long long st = 8;
  const double cx[3] = {0.2, 0.7, 0.45}, cy[3] = {0.3, 0.75, 0.5};
  for (int i = 0; i < NC; i++) {
    double r = 0.01 * sqrt(-2 * log(1 - test_uniform(&st))), t = 2 * M_PI * test_uniform(&st);
    xy[2 * i] = cx[i % 3] + r * cos(t);
    xy[2 * i + 1] = cy[i % 3] + r * sin(t);
  }
  const double lone[12] = {-1, -1, 2, -1, -1, 2, 2, 2, 0.5, -1, -1, 0.6};
  memcpy(xy + 2 * NC, lone, sizeof lone);
  for (int i = 0; i < N; i++) f[i] = sin(3 * xy[2 * i]) + xy[2 * i + 1] * xy[2 * i + 1];
  frond_points *p = NULL;
  ck_assert_int_eq(frond_points_create(&p, N, 1, xy, f, NULL), FROND_OK);
  frond_interp *it = pu(NULL);
  ck_assert_int_ge(frond_interp_fit(it, p), 0);
  double *q = malloc(sizeof(double) * 2 * G * G), *v = malloc(sizeof(double) * G * G);
  for (int i = 0; i < G; i++)
    for (int j = 0; j < G; j++) {
      q[2 * (i * G + j)] = -1 + 3.0 * i / (G - 1);
      q[2 * (i * G + j) + 1] = -1 + 3.0 * j / (G - 1);
    }
  ck_assert_int_eq(frond_interp_eval(it, G * G, q, v, NULL), FROND_OK);
  for (int i = 0; i < G * G; i++)
    ck_assert_msg(isfinite(v[i]), "(%g, %g) not covered", q[2 * i], q[2 * i + 1]);
  double *vs = malloc(sizeof(double) * N), worst = 0;
  ck_assert_int_eq(frond_interp_eval(it, N, xy, vs, NULL), FROND_OK);
  for (int i = 0; i < N; i++) worst = fmax(worst, fabs(vs[i] - f[i]));
  ck_assert_msg(worst < 1e-8, "a site missed by %g", worst);
  frond_interp_destroy(&it);
  frond_points_destroy(&p);
  free(xy), free(q), free(v), free(vs);
}
END_TEST

START_TEST(sites_on_a_line)
{
  /* on the diagonal: the box is the square around it, the values along the
   * line follow the data, off it they are finite */
  enum { N = 60 };
  double xy[2 * N], f[N];
  for (int i = 0; i < N; i++) {
    double t = i / (N - 1.0);
    xy[2 * i] = xy[2 * i + 1] = t;
    f[i] = sin(3 * t);
  }
  frond_points *p = NULL;
  ck_assert_int_eq(frond_points_create(&p, N, 1, xy, f, NULL), FROND_OK);
  frond_interp *it = pu(NULL);
  ck_assert_int_ge(frond_interp_fit(it, p), 0);
  double q[6] = {0.3, 0.3, 0.505, 0.505, 0.2, 0.8}, v[3], g[6];
  ck_assert_int_ge(frond_interp_eval(it, 3, q, v, g), 0);
  ck_assert_double_eq_tol(v[0], sin(0.9), 1e-6);
  ck_assert_double_eq_tol(v[1], sin(1.515), 1e-5);
  ck_assert(isfinite(v[2]) && isfinite(g[4]) && isfinite(g[5]));
  /* the slope along the line: d/dt sin(3t) shared by x and y */
  ck_assert_double_eq_tol(g[0] + g[1], 3 * cos(0.9), 1e-4);
  frond_interp_destroy(&it);
  /* on a horizontal line the box is the segment: off it NaN, unless
   * extrapolating */
  for (int i = 0; i < N; i++) xy[2 * i + 1] = 0.5;
  frond_points_destroy(&p);
  ck_assert_int_eq(frond_points_create(&p, N, 1, xy, f, NULL), FROND_OK);
  const char *ext[] = {"extrapolate", "1", NULL};
  for (int e = 0; e < 2; e++) {
    it = pu(e ? ext : NULL);
    ck_assert_int_ge(frond_interp_fit(it, p), 0);
    double q2[4] = {0.3, 0.5, 0.3, 0.6}, v2[2];
    ck_assert_int_ge(frond_interp_eval(it, 2, q2, v2, NULL), 0);
    ck_assert_double_eq_tol(v2[0], sin(0.9), 1e-6);
    ck_assert(e ? isfinite(v2[1]) : isnan(v2[1]));
    frond_interp_destroy(&it);
  }
  frond_points_destroy(&p);
}
END_TEST

START_TEST(outside_and_extrapolation)
{
  double *xy = test_random_sites(800, 5);
  frond_points *p = franke_points(800, xy);
  const char *ext[] = {"extrapolate", "1", NULL};
  frond_interp *plain = pu(NULL), *it = pu(ext);
  ck_assert_int_ge(frond_interp_fit(plain, p), 0);
  ck_assert_int_ge(frond_interp_fit(it, p), 0);
  double box[4];
  box[0] = box[2] = INFINITY, box[1] = box[3] = -INFINITY;
  for (int i = 0; i < 800; i++) {
    box[0] = fmin(box[0], xy[2 * i]), box[1] = fmax(box[1], xy[2 * i]);
    box[2] = fmin(box[2], xy[2 * i + 1]), box[3] = fmax(box[3], xy[2 * i + 1]);
  }
  /* across each edge of the box, 1e-9 inside and outside, at 50 places */
  double worst = 0;
  for (int e = 0; e < 4; e++)
    for (int k = 0; k < 50; k++) {
      double t = (k + 0.5) / 50, q[4], v[2], v0;
      double x = box[0] + t * (box[1] - box[0]), y = box[2] + t * (box[3] - box[2]);
      if (e < 2) {
        double edge = box[e], out = e == 0 ? -1 : 1;
        q[0] = edge - out * 1e-9, q[1] = y, q[2] = edge + out * 1e-9, q[3] = y;
      } else {
        double edge = box[e], out = e == 2 ? -1 : 1;
        q[0] = x, q[1] = edge - out * 1e-9, q[2] = x, q[3] = edge + out * 1e-9;
      }
      ck_assert_int_eq(frond_interp_eval(it, 2, q, v, NULL), FROND_OK);
      ck_assert_int_eq(frond_interp_eval(plain, 1, q + 2, &v0, NULL), FROND_OK);
      ck_assert(isnan(v0));
      ck_assert(isfinite(v[1]));
      worst = fmax(worst, fabs(v[1] - v[0]));
      ck_assert_int_eq(frond_interp_eval(plain, 1, q, &v0, NULL), FROND_OK);
      ck_assert_msg(v0 == v[0], "extrapolation changed a value inside");
    }
  ck_assert_msg(worst < 1e-7, "a jump of %g across the box's edge", worst);
  frond_interp_destroy(&plain);
  frond_interp_destroy(&it);
  frond_points_destroy(&p);
  free(xy);
}
END_TEST

START_TEST(options_take_effect_or_are_refused)
{
  frond_interp *it = pu(NULL);
  ck_assert_int_eq(frond_interp_set_option(it, "pu.overlap", "1"), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_interp_set_option(it, "pu.leaf", "0"), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_interp_set_option(it, "pu.sites", "300"), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_interp_set_option(it, "local.neighbors", "8"), FROND_ERR_INVALID);
  ck_assert_ptr_nonnull(strstr(frond_interp_last_message(it), "ct-rbf-local only"));
  ck_assert_int_eq(frond_interp_set_option(it, "element", "full"), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_interp_set_option(it, "delaunay", "qhull"), FROND_ERR_INVALID);
  frond_interp_destroy(&it);
  frond_interp *ct = NULL;
  ck_assert_int_eq(frond_interp_create(&ct, frond_scheme_ct_nielson, NULL), FROND_OK);
  ck_assert_int_eq(frond_interp_set_option(ct, "pu.sites", "30"), FROND_ERR_INVALID);
  ck_assert_ptr_nonnull(strstr(frond_interp_last_message(ct), "pu-rbf only"));
  frond_interp_destroy(&ct);
  /* each option changes the fit */
  const char *sets[][5] = {{"pu.sites", "40", NULL},   {"pu.max_sites", "30", NULL},
                           {"pu.leaf", "3", NULL},     {"pu.overlap", "2.5", NULL},
                           {"degree", "2", NULL},      {"kernel", "phs5", NULL},
                           {"kernel", "mq", "c", "0.2", NULL}};
  frond_interp *base = fit_franke(500, 6, NULL);
  double *q = test_random_sites(50, 7), v0[50], v[50];
  ck_assert_int_eq(frond_interp_eval(base, 50, q, v0, NULL), FROND_OK);
  for (size_t s = 0; s < sizeof sets / sizeof sets[0]; s++) {
    frond_interp *o = fit_franke(500, 6, sets[s]);
    ck_assert_int_eq(frond_interp_eval(o, 50, q, v, NULL), FROND_OK);
    ck_assert_msg(memcmp(v, v0, sizeof v), "%s=%s changed nothing", sets[s][0], sets[s][1]);
    frond_interp_destroy(&o);
  }
  frond_interp_destroy(&base);
  free(q);
}
END_TEST

START_TEST(mq_with_rippa_per_patch)
{
  const char *mq[] = {"kernel", "mq", NULL};
  frond_interp *it = fit_franke(1500, 12, mq);
  double e = rms_franke(it);
  ck_assert_msg(e < 1e-3, "MQ, Rippa per patch: RMS %g", e);
  frond_interp_destroy(&it);
}
END_TEST

START_TEST(coincident_sites_refused)
{
  double *xy = test_random_sites(100, 13);
  xy[2 * 40] = xy[2 * 3], xy[2 * 40 + 1] = xy[2 * 3 + 1];
  frond_points *p = franke_points(100, xy);
  frond_interp *it = pu(NULL);
  frond_status st = frond_interp_fit(it, p);
  /* frond_points may merge exact repeats with equal values; if it keeps
   * them, the fit names them */
  if (frond_points_count(p) == 100) {
    ck_assert_int_eq(st, FROND_ERR_DUPLICATE);
    ck_assert_ptr_nonnull(strstr(frond_interp_last_message(it), "sites 3 and 40"));
  }
  frond_interp_destroy(&it);
  frond_points_destroy(&p);
  free(xy);
}
END_TEST

typedef struct progress_log {
  int calls;
  double last_done, last_total, max_done;
} progress_log;

static void log_progress(void *user, double done, double total)
{
  progress_log *l = user;
  l->calls++;
  ck_assert(done <= total && done >= l->max_done);
  l->max_done = done;
  l->last_done = done;
  l->last_total = total;
}

START_TEST(fit_progress)
{
  /* reported from the calling thread, in order, ending at done == total;
   * the fit is the same with and without it */
  double *xy = test_random_sites(20000, 14), *q = test_random_sites(100, 15), a[100], b[100];
  frond_points *p = franke_points(20000, xy);
  frond_interp *it = pu(NULL), *plain = pu(NULL);
  progress_log log = {0, 0, 0, 0};
  ck_assert_int_eq(frond_interp_set_progress(it, log_progress, &log), FROND_OK);
  ck_assert_int_ge(frond_interp_fit(it, p), 0);
  ck_assert_int_ge(frond_interp_fit(plain, p), 0);
  ck_assert_int_gt(log.calls, 1);
  ck_assert(log.last_done == log.last_total && log.last_total > 1000);
  ck_assert_int_ge(frond_interp_eval(it, 100, q, a, NULL), 0);
  ck_assert_int_ge(frond_interp_eval(plain, 100, q, b, NULL), 0);
  ck_assert(!memcmp(a, b, sizeof a));
  frond_interp_destroy(&it);
  frond_interp_destroy(&plain);
  frond_points_destroy(&p);
  free(xy), free(q);
}
END_TEST

START_TEST(plane_on_a_row_and_one_far_site)
{
  /* an exactly collinear dyadic row and one site far off it: every patch
   * whose disc reaches that site must fit it (the disc of the k-th nearest
   * site once rounded it out, and those patches, knowing nothing across the
   * row, missed the plane by 2%) */
  enum { N = 28 };
  static const double row[N - 1] = {0.25,    0.3125,  0.65625, 0.75,    0.90625, 1.25,    1.375,
                                    1.40625, 1.4375,  1.875,   2.09375, 2.65625, 3.125,   3.34375,
                                    3.4375,  3.59375, 3.8125,  4.125,   4.65625, 4.6875,  4.96875,
                                    5.3125,  5.53125, 5.875,   6.40625, 6.46875, 6.9375};
  double xy[2 * N], f[N];
  for (int i = 0; i < N - 1; i++) xy[2 * i] = xy[2 * i + 1] = row[i];
  xy[2 * (N - 1)] = 7.59375, xy[2 * (N - 1) + 1] = 7.09375;
  for (int i = 0; i < N; i++) f[i] = 0.3 - 1.1 * xy[2 * i] + 0.7 * xy[2 * i + 1];
  frond_points *p = NULL;
  ck_assert_int_eq(frond_points_create(&p, N, 1, xy, f, NULL), FROND_OK);
  frond_interp *it = pu(NULL);
  ck_assert_int_ge(frond_interp_fit(it, p), 0);
  double worst = 0;
  for (int i = 0; i < N; i++) {
    int j = (i + 1) % N, k = (i + 2) % N;
    double q[2] = {(xy[2 * i] + xy[2 * j] + xy[2 * k]) / 3,
                   (xy[2 * i + 1] + xy[2 * j + 1] + xy[2 * k + 1]) / 3},
           v;
    ck_assert_int_eq(frond_interp_eval(it, 1, q, &v, NULL), FROND_OK);
    worst = fmax(worst, fabs(v - (0.3 - 1.1 * q[0] + 0.7 * q[1])));
  }
  ck_assert_msg(worst < 1e-12, "the plane missed by %g", worst);
  frond_interp_destroy(&it);
  frond_points_destroy(&p);
}
END_TEST

/* A fuzzed set: 36 dyadic sites on the line t (5, 7) / 16, t in [3, 255] / 16,
 * and a 37th, t = 5 / 16, 2^-k off it in x (k = 0: on it). */
enum { FUZZED_ROW_N = 37 };
static void fuzzed_row(int k, double *uv)
{
  static const unsigned char t16[FUZZED_ROW_N] = {
      143, 60, 117, 244, 250, 181, 134, 227, 123, 102, 222, 241, 30,  132, 20,  213, 174, 220, 42,
      255, 216, 253, 128, 149, 137, 63, 3,   100, 140, 120, 179, 242, 109, 247, 23,  142, 5};
  for (int i = 0; i < FUZZED_ROW_N; i++) {
    uv[2 * i] = t16[i] / 16.0 * (5.0 / 16);
    uv[2 * i + 1] = t16[i] / 16.0 * (7.0 / 16);
  }
  if (k > 0) uv[2 * (FUZZED_ROW_N - 1)] += ldexp(1, -k);
}

START_TEST(row_with_a_site_barely_off_it)
{
  /* a fuzzed set: 36 dyadic sites on one line and a 37th 2^-36 off it (3e-12
   * of a patch radius), the data along the line not on a line.  The
   * collinear patches' slope across then comes to 1e10 per patch radius,
   * and the term was added after the fit: it is zero at the sites only to
   * rounding, so the values there missed the data by 2e-6 with no warning.
   * At any scale the fit meets its sites to its 1e-9 promise, or warns. */
  enum { N = FUZZED_ROW_N };
  double uv[2 * N], xy[2 * N], f[N], v[N];
  fuzzed_row(36, uv);
  for (int i = 0; i < N; i++) f[i] = ldexp(i == 0 ? 0.1875 : -2, 99);
  const char *mq[] = {"kernel", "mq", "shape", "hardy", NULL}; /* the fuzzer's */
  const double scales[] = {0x1p-212, 1e-150, 1, 1e50};
  for (int c = 0; c < 2; c++)
    for (int s = 0; s < 4; s++) {
      for (int i = 0; i < 2 * N; i++) xy[i] = uv[i] * scales[s];
      frond_points *p = NULL;
      ck_assert_int_eq(frond_points_create(&p, N, 1, xy, f, NULL), FROND_OK);
      frond_interp *it = pu(c ? mq : NULL);
      frond_status st = frond_interp_fit(it, p);
      ck_assert_msg(st >= 0, "%s", frond_interp_last_message(it));
      ck_assert_int_eq(frond_interp_eval(it, N, xy, v, NULL), FROND_OK);
      double miss = 0;
      for (int i = 0; i < N; i++) miss = fmax(miss, fabs(v[i] - f[i]) / ldexp(2, 99));
      ck_assert_msg(st > 0 || miss <= 1e-9, "%s at scale %g: status %d, the sites missed by %g",
                    c ? "mq" : "phs3", scales[s], (int)st, miss);
      /* MQ meets them to 3e-13: no cause to warn */
      if (c) ck_assert_msg(st == FROND_OK, "%s", frond_interp_last_message(it));
      frond_interp_destroy(&it);
      frond_points_destroy(&p);
    }
}
END_TEST

START_TEST(plane_beside_a_row_with_a_site_barely_off_it)
{
  /* planes on the fuzzed row.  The patches holding the site off the row
   * are not collinear to the tree's tolerance, but their monomials drop v
   * (2^-36 is 3e-12 of their radius), so they had no slope across the row
   * at all: their kernel took the site for one on the row with other data,
   * and 7u - 5v, zero on the row, was missed by 1.5 times its largest value
   * at the sites between them and by half its range away from the row,
   * with no warning.  Offsets from 2^-20 (v kept) to 2^-38 (3.5 times the
   * tolerance), at four scales: the plane at the sites and the midpoints of
   * every two, to 1e-9 of the data and rounding of the plane's range, and
   * on a grid over the box, to rounding amplified by the row's length over
   * the offset.  At 2^-50, under the tolerance, and at 0 the sites count as
   * on one line: the plane is met along it, to the plane's change over a
   * few times the tolerance, and off it nothing determines its slope. */
  enum { N = FUZZED_ROW_N, G = 12, M = N * (N + 1) / 2 + (G + 1) * (G + 1) };
  const int offsets[] = {20, 30, 36, 38, 50, 0};
  const double scales[] = {0x1p-212, 1e-150, 1, 1e50};
  const double planes[][3] = {{0, 1, 0}, {0, 0, 1}, {0, 1, 1}, {0, 7, -5}, {3, 7, -5}};
  static double uv[2 * N], xy[2 * N], f[N], q[2 * M], v[M];
  for (int o = 0; o < 6; o++)
    for (int s = 0; s < 4; s++)
      for (int pl = 0; pl < 5; pl++) {
        const double sc = scales[s], *P = planes[pl];
        const int collinear = offsets[o] == 0 || offsets[o] > 40;
        fuzzed_row(offsets[o], uv);
        double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY}, vs = 0;
        for (int i = 0; i < N; i++) {
          xy[2 * i] = uv[2 * i] * sc, xy[2 * i + 1] = uv[2 * i + 1] * sc;
          f[i] = P[0] + (P[1] * xy[2 * i] + P[2] * xy[2 * i + 1]) / sc;
          vs = fmax(vs, fabs(f[i]));
          for (int d = 0; d < 2; d++)
            lo[d] = fmin(lo[d], xy[2 * i + d]), hi[d] = fmax(hi[d], xy[2 * i + d]);
        }
        /* the plane's change across the box */
        const double range = hypot(P[1], P[2]) * hypot(hi[0] - lo[0], hi[1] - lo[1]) / sc;
        int m = 0, near;
        for (int i = 0; i < N; i++)
          for (int j = i; j < N; j++, m++)
            for (int d = 0; d < 2; d++) q[2 * m + d] = 0.5 * (xy[2 * i + d] + xy[2 * j + d]);
        near = m;
        for (int a = 0; a <= G && !collinear; a++)
          for (int b = 0; b <= G; b++, m++) {
            q[2 * m] = lo[0] + (hi[0] - lo[0]) * a / G;
            q[2 * m + 1] = lo[1] + (hi[1] - lo[1]) * b / G;
          }
        frond_points *p = NULL;
        ck_assert_int_eq(frond_points_create(&p, N, 1, xy, f, NULL), FROND_OK);
        frond_interp *it = pu(NULL);
        frond_status st = frond_interp_fit(it, p);
        ck_assert_msg(st == FROND_OK, "offset 2^-%d (0: none), scale %g: %s", offsets[o], sc,
                      frond_interp_last_message(it));
        ck_assert_int_eq(frond_interp_eval(it, m, q, v, NULL), FROND_OK);
        const double tol_near = 1e-9 * vs + (collinear ? 8e-13 : 64 * DBL_EPSILON) * range;
        const double tol_box = 64 * DBL_EPSILON * range * hypot(hi[0] - lo[0], hi[1] - lo[1]) /
                               (ldexp(1, -offsets[o]) * sc);
        for (int i = 0; i < m; i++) {
          double want = P[0] + (P[1] * q[2 * i] + P[2] * q[2 * i + 1]) / sc;
          double tol = i < near ? tol_near : tol_box;
          if (!(fabs(v[i] - want) <= tol))
            ck_abort_msg("offset 2^-%d (0: none), scale %g, plane %g + %g u + %g v: at (%g, %g) "
                         "%.17g, want %.17g (off by %.2g of the data, %.2g of the plane's range; "
                         "tolerance %.2g)",
                         offsets[o], sc, P[0], P[1], P[2], q[2 * i] / sc, q[2 * i + 1] / sc, v[i],
                         want, fabs(v[i] - want) / vs, fabs(v[i] - want) / range, tol);
        }
        frond_interp_destroy(&it);
        frond_points_destroy(&p);
      }
}
END_TEST

START_TEST(plane_on_a_scattered_row)
{
  /* 60 random sites along a line, each off it by up to 1e-10 .. 3e-13 (of
   * a unit row; the tree's tolerance is 1.4e-13): the patches' monomials
   * drop one of the linear ones, and without a term across the line their
   * planes had no slope across it, missed by half the plane's range away
   * from the row.  The plane at the sites and between them to rounding,
   * and on a grid over the box to rounding amplified by the row's length
   * over its width. */
  enum { N = 60, G = 10 };
  const double widths[] = {1e-10, 1e-11, 1e-12, 3e-13};
  for (int w = 0; w < 4; w++) {
    double *r = test_random_sites(N, 20 + w), xy[2 * N], f[N];
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY}, vs = 0;
    for (int i = 0; i < N; i++) {
      double t = r[2 * i], off = widths[w] * (2 * r[2 * i + 1] - 1);
      xy[2 * i] = 0.6 * t - 0.8 * off, xy[2 * i + 1] = 0.8 * t + 0.6 * off;
      for (int d = 0; d < 2; d++)
        lo[d] = fmin(lo[d], xy[2 * i + d]), hi[d] = fmax(hi[d], xy[2 * i + d]);
    }
    free(r);
    /* 0.5 + 3 sigma: constant along the row, slope 3 across it */
    for (int i = 0; i < N; i++) {
      f[i] = 0.5 - 2.4 * xy[2 * i] + 1.8 * xy[2 * i + 1];
      vs = fmax(vs, fabs(f[i]));
    }
    frond_points *p = NULL;
    ck_assert_int_eq(frond_points_create(&p, N, 1, xy, f, NULL), FROND_OK);
    frond_interp *it = pu(NULL);
    frond_status st = frond_interp_fit(it, p);
    ck_assert_msg(st == FROND_OK, "width %g: %s", widths[w], frond_interp_last_message(it));
    const double diag = hypot(hi[0] - lo[0], hi[1] - lo[1]), range = 3 * diag;
    for (int i = 0; i < N + (G + 1) * (G + 1); i++) {
      double q[2], v, tol;
      if (i < N) { /* a site and the next one's midpoint */
        int j = (i + 1) % N;
        q[0] = 0.5 * (xy[2 * i] + xy[2 * j]), q[1] = 0.5 * (xy[2 * i + 1] + xy[2 * j + 1]);
        tol = 64 * DBL_EPSILON * (vs + range);
        double at = 0;
        ck_assert_int_eq(frond_interp_eval(it, 1, xy + 2 * i, &at, NULL), FROND_OK);
        ck_assert_msg(fabs(at - f[i]) <= 1e-9 * vs, "width %g: site %d missed by %g", widths[w],
                      i, fabs(at - f[i]));
      } else {
        int a = (i - N) / (G + 1), b = (i - N) % (G + 1);
        q[0] = lo[0] + (hi[0] - lo[0]) * a / G, q[1] = lo[1] + (hi[1] - lo[1]) * b / G;
        tol = 64 * DBL_EPSILON * range * diag / widths[w];
      }
      ck_assert_int_eq(frond_interp_eval(it, 1, q, &v, NULL), FROND_OK);
      double want = 0.5 - 2.4 * q[0] + 1.8 * q[1];
      ck_assert_msg(fabs(v - want) <= tol,
                    "width %g: at (%g, %g) %.17g, want %.17g (off by %.2g of the plane's range; "
                    "tolerance %.2g)",
                    widths[w], q[0], q[1], v, want, fabs(v - want) / range, tol / range);
    }
    frond_interp_destroy(&it);
    frond_points_destroy(&p);
  }
}
END_TEST

/* A fuzzed set: three sites, two of them 2^-k apart (8e-11 patch radii at k = 35) and
 * symmetric about the third, data from a plane, phs5.  The near pair's rows of the patch
 * system differ only by phs5 at their distance (1e-51): the fit gave them coefficients of
 * +-1e33 and values between the sites 1e16 times the data, with no warning.  Every spacing
 * from 2^-20 to 2^-40 now reproduces the plane, at any scale. */
START_TEST(plane_on_three_sites_two_nearly_coincident)
{
  const char *phs5[] = {"kernel", "phs5", NULL};
  const double scales[] = {0x1p-1000, 1, 0x1p500};
  for (int k = 20; k <= 40; k++)
    for (int s = 0; s < 3; s++) {
      double d = ldexp(1, -k), sc = scales[s];
      double uv[6] = {0.50390625, 0, 0, 0, 0, d}, xy[6], f[3];
      for (int i = 0; i < 3; i++) {
        xy[2 * i] = uv[2 * i] * sc;
        xy[2 * i + 1] = uv[2 * i + 1] * sc;
        f[i] = 0.0625 - 2.6875 * uv[2 * i] - 4 * uv[2 * i + 1];
      }
      frond_points *p = NULL;
      ck_assert_int_eq(frond_points_create(&p, 3, 1, xy, f, NULL), FROND_OK);
      frond_interp *it = pu(phs5);
      frond_status st = frond_interp_fit(it, p);
      ck_assert_msg(st >= 0, "%s", frond_interp_last_message(it));
      double q[2] = {0.2 * sc, 0.3 * d * sc}, v;
      ck_assert_int_eq(frond_interp_eval(it, 1, q, &v, NULL), FROND_OK);
      double want = 0.0625 - 2.6875 * 0.2 - 4 * 0.3 * d;
      ck_assert_msg(st > 0 || fabs(v - want) <= 1e-12, "2^-%d at scale %g: %.17g, want %.17g",
                    k, sc, v, want);
      frond_interp_destroy(&it);
      frond_points_destroy(&p);
    }
}
END_TEST

/* A fuzzed set: four sites on a row, the last moved 2^-k off it in x beside another.  The
 * patch keeps the monomials of x alone (1, x, x^2) and takes its slope across the row as a
 * term of its own; the data less that term are a function of the position along the row,
 * but not of x off it, so the kernel took the moved site's remainder (1e-9) as data: a dipole
 * of +-2e6 on the near pair, and the plane the data came from missed by 5.7e-4 between the
 * sites (1.2e-5 of the data) with status 0.  With the monomials on the row, the near pair
 * still carried the data's rounding over its distance (up to 6e-6 of the data off) until it
 * was tied.  Every offset from 2^-20 to 2^-37, at any scale, now gives the plane along the
 * row to rounding; nearer ones are refused. */
START_TEST(plane_on_a_row_with_a_site_nudged_off_it)
{
  const double scales[] = {0x1p-1000, 1, 0x1p500};
  const double t[4] = {15.0625, 5.4375, 15.9375, 15.9375};
  for (int k = 20; k <= 40; k++)
    for (int s = 0; s < 3; s++) {
      double sc = scales[s], xy[8], f[4], vs = 0;
      for (int i = 0; i < 4; i++) {
        double x = 0.6875 * t[i] + (i == 3 ? ldexp(1, -k) : 0), y = 0.375 * t[i];
        xy[2 * i] = x * sc, xy[2 * i + 1] = y * sc;
        f[i] = -2.9375 - 3.96875 * x;
        vs = fmax(vs, fabs(f[i]));
      }
      frond_points *p = NULL;
      ck_assert_int_eq(frond_points_create(&p, 4, 1, xy, f, NULL), FROND_OK);
      frond_interp *it = pu((const char *[]){"kernel", "phs3", NULL});
      frond_status st = frond_interp_fit(it, p);
      /* under 1e-12 of the row's length apart, refused */
      ck_assert_msg(k >= 38 ? st == FROND_ERR_DUPLICATE : st == FROND_OK, "2^-%d: %s", k,
                    frond_interp_last_message(it));
      for (int j = 0; st == FROND_OK && j <= 32; j++) { /* along the row, 5.4375 to 15.9375 */
        double tq = 5.4375 + (15.9375 - 5.4375) * j / 32;
        double q[2] = {0.6875 * tq * sc, 0.375 * tq * sc};
        double v, want = -2.9375 - 3.96875 * 0.6875 * tq;
        ck_assert_int_eq(frond_interp_eval(it, 1, q, &v, NULL), FROND_OK);
        ck_assert_msg(fabs(v - want) <= 64 * DBL_EPSILON * vs,
                      "2^-%d at scale %g, t = %g: %.17g, want %.17g (off by %.2g of the data)", k,
                      sc, tq, v, want, fabs(v - want) / vs);
      }
      frond_interp_destroy(&it);
      frond_points_destroy(&p);
    }
}
END_TEST

START_TEST(fit_refusals)
{
  /* what only the fit can refuse: a sparse solver, pu.sites above
   * pu.max_sites, a degree under the kernel's minimum, a dense solver where
   * no shape strategy runs (it would be ignored) */
  double *xy = test_random_sites(200, 16);
  frond_points *p = franke_points(200, xy);
  const char *cases[][7] = {{"pu.sites", "100", "pu.max_sites", "50", NULL},
                            {"kernel", "phs5", "degree", "1", NULL},
                            {"solver", "lu", NULL},
                            {"kernel", "mq", "c", "0.1", "solver", "lu", NULL}};
  for (int c = 0; c < 4; c++) {
    frond_interp *it = pu(cases[c]);
    ck_assert_int_eq(frond_interp_fit(it, p), FROND_ERR_INVALID);
    ck_assert_ptr_nonnull(strstr(frond_interp_last_message(it), "pu-rbf"));
    frond_interp_destroy(&it);
  }
  /* ... but a solver runs Rippa's trials with MQ */
  frond_interp *it = pu((const char *[]){"kernel", "mq", "solver", "lu", NULL});
  ck_assert_int_ge(frond_interp_fit(it, p), 0);
  frond_interp_destroy(&it);
  it = pu(NULL);
  if (frond_interp_set_option(it, "solver", "umfpack") == FROND_OK) {
    ck_assert_int_eq(frond_interp_fit(it, p), FROND_ERR_UNSUPPORTED);
    ck_assert_ptr_nonnull(strstr(frond_interp_last_message(it), "small dense patch systems"));
  }
  frond_interp_destroy(&it);
  frond_points_destroy(&p);
  free(xy);
}
END_TEST

static Suite *suite(void)
{
  Suite *s = suite_create("pu");
  TCase *t = tcase_create("pu");
  tcase_set_timeout(t, 120);
  tcase_add_test(t, continuous_with_gradients);
  tcase_add_test(t, converges);
  tcase_add_test(t, clustered_data_is_covered);
  tcase_add_test(t, sites_on_a_line);
  tcase_add_test(t, outside_and_extrapolation);
  tcase_add_test(t, options_take_effect_or_are_refused);
  tcase_add_test(t, mq_with_rippa_per_patch);
  tcase_add_test(t, coincident_sites_refused);
  tcase_add_test(t, fit_progress);
  tcase_add_test(t, plane_on_a_row_and_one_far_site);
  tcase_add_test(t, row_with_a_site_barely_off_it);
  tcase_add_test(t, plane_beside_a_row_with_a_site_barely_off_it);
  tcase_add_test(t, plane_on_a_scattered_row);
  tcase_add_test(t, plane_on_three_sites_two_nearly_coincident);
  tcase_add_test(t, plane_on_a_row_with_a_site_nudged_off_it);
  tcase_add_test(t, fit_refusals);
  suite_add_tcase(s, t);
  return s;
}

int main(void) { return test_run_suite(suite()); }
