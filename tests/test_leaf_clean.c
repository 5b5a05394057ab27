/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The leaf pipeline's cleaning (lib/leaf/clean.c, petiole.c): a fold is
 * measured before anything is removed, outlier removal keeps the margins of
 * a curled blade, removals are capped, pointed and acuminate tips are no
 * petiole while a stalk is, and the resampled outline stays simple.
 *
 * The scans are made here, independently of frond_synth_leaf: a blade
 * hw(t) = W/2 K t^a (1 - t)^b (t along the midrib, K normalising the
 * widest point to W/2) sampled on a jittered grid, optionally with a
 * straight stalk of constant width, optionally rolled around the midrib,
 * with normal noise, then moved by a rigid motion.  The fits use ct-lsq:
 * the scheme does not matter to cleaning. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "leaf/leaf_impl.h"
#include "testutil.h"

typedef struct blade {
  double a, b, width, petiole, stalk_width, roll, noise;
  frond_index outliers;
  double stalk_gap; /* mm of the stalk's middle left unscanned */
} blade;

static double normal(unsigned long long *s)
{
  double u = test_uniform(s), v = test_uniform(s);
  return sqrt(-2 * log(u > 1e-300 ? u : 1e-300)) * cos(6.283185307179586 * v);
}

static double true_surface_area(const blade *B, double env_max);

/* The scan (malloc'ed), its point count, and how many are stalk points and
 * outliers (those come last). */
static double *blade_scan(const blade *B, unsigned long long seed, frond_index *n,
                          frond_index *nstalk, double *surface)
{
  const double L = 80, W = B->width;
  double env_max = 0;
  for (int i = 1; i < 2000; i++) {
    double t = i / 2000.0;
    env_max = fmax(env_max, pow(t, B->a) * pow(1 - t, B->b));
  }
  double area = 0; /* the blade's outline area, midpoint rule */
  for (int i = 0; i < 2000; i++) {
    double t = (i + 0.5) / 2000;
    area += W * pow(t, B->a) * pow(1 - t, B->b) / env_max * L / 2000;
  }
  const double h = sqrt(area / 4000);
  int nx = (int)((L + B->petiole) / h) + 3, ny = (int)(W / h) + 3;
  double *p = malloc(sizeof(double) * 3 * ((size_t)nx * (size_t)ny + (size_t)B->outliers + 1));
  frond_index m = 0, ms = 0;
  for (int pass = 0; pass < 2; pass++) /* the blade, then the stalk */
    for (int i = 0; i < nx; i++)
      for (int j = 0; j < ny; j++) {
        double x = -B->petiole + (i + 0.8 * (test_uniform(&seed) - 0.5)) * h;
        double y = -0.5 * W + (j + 0.8 * (test_uniform(&seed) - 0.5)) * h, t = x / L;
        int in_blade = t > 0 && t < 1 && fabs(y) < 0.5 * W * pow(t, B->a) * pow(1 - t, B->b) / env_max;
        int in_stalk = x <= 0 && x >= -B->petiole && fabs(y) < 0.5 * B->stalk_width &&
                       !(fabs(x + 0.5 * B->petiole) < 0.5 * B->stalk_gap);
        if (pass == 0 ? !in_blade : !in_stalk || in_blade) continue;
        double z = 0.002 * (x - L / 2) * (x - L / 2) + 0.01 * y * y + B->noise * normal(&seed);
        double *q = p + 3 * m++;
        if (B->roll > 0) { /* the blade wrapped onto a cylinder along the midrib */
          double R = B->roll, th = y / R;
          q[0] = x, q[1] = (R - z) * sin(th), q[2] = R - (R - z) * cos(th);
        } else {
          q[0] = x, q[1] = y, q[2] = z;
        }
        ms += pass == 1;
      }
  for (frond_index k = 0; k < B->outliers; k++) { /* 2 to 8 leaf lengths from the centre */
    double u = 2 * test_uniform(&seed) - 1, ph = 6.283185307179586 * test_uniform(&seed);
    double r = L * (2 + 6 * test_uniform(&seed)), s = sqrt(1 - u * u), *q = p + 3 * m++;
    q[0] = L / 2 + r * s * cos(ph), q[1] = r * s * sin(ph), q[2] = r * u;
  }
  /* a rigid motion: rotation about (1, 2, 2)/3 by 50 degrees, then a shift */
  double k[3] = {1 / 3.0, 2 / 3.0, 2 / 3.0}, c = cos(0.87), s = sin(0.87), R[9];
  for (int r = 0; r < 3; r++)
    for (int q = 0; q < 3; q++) R[3 * r + q] = (r == q ? c : 0) + (1 - c) * k[r] * k[q];
  R[1] -= s * k[2], R[2] += s * k[1], R[3] += s * k[2], R[5] -= s * k[0], R[6] -= s * k[1],
      R[7] += s * k[0];
  for (frond_index i = 0; i < m; i++) {
    double *q = p + 3 * i, v[3] = {q[0], q[1], q[2]};
    for (int r = 0; r < 3; r++) q[r] = R[3 * r] * v[0] + R[3 * r + 1] * v[1] + R[3 * r + 2] * v[2] + 100 * r;
  }
  *n = m;
  if (nstalk) *nstalk = ms;
  if (surface) *surface = true_surface_area(B, env_max);
  return p;
}

/* The unrolled blade's surface area: sqrt(1 + |grad z|^2) by the midpoint
 * rule on a fine grid of each cross-section (z = 0.002 (x - 40)^2 + 0.01 y^2). */
static double true_surface_area(const blade *B, double env_max)
{
  const double L = 80;
  double s = 0;
  enum { NX = 4000, NY = 400 };
  for (int i = 0; i < NX; i++) {
    double x = (i + 0.5) * L / NX, t = x / L;
    double hw = 0.5 * B->width * pow(t, B->a) * pow(1 - t, B->b) / env_max, zx = 0.004 * (x - 40);
    for (int j = 0; j < NY; j++) {
      double y = -hw + (j + 0.5) * 2 * hw / NY, zy = 0.02 * y;
      s += sqrt(1 + zx * zx + zy * zy) * (2 * hw / NY) * (L / NX);
    }
  }
  return s;
}

static const blade FLAT = {0.5, 1.8, 40, 0, 1.5, 0, 0.02, 0, 0};

static frond_leaf *leaf_with(const char *const *opts)
{
  frond_leaf *L = NULL;
  ck_assert_int_eq(frond_leaf_create(&L, NULL), FROND_OK);
  ck_assert_int_eq(frond_leaf_set_option(L, "scheme", "ct-lsq"), FROND_OK);
  for (int i = 0; opts && opts[i]; i += 2)
    ck_assert_msg(frond_leaf_set_option(L, opts[i], opts[i + 1]) == FROND_OK, "%s", opts[i]);
  return L;
}

#define OPTS(...) ((const char *const[]){__VA_ARGS__, NULL})

/* ---- folds and outliers ----------------------------------------------------------- */

/* A blade rolled to 95 degrees at its margins: the margins hang over the
 * blade, far from its plane but with close neighbours of their own.  The
 * outlier tests take the three far outliers and almost nothing else; the
 * fold test, which sees the whole scan, refuses a height field, and the
 * parametric fit takes it. */
START_TEST(rolled_margins_are_not_outliers)
{
  blade B = FLAT;
  B.roll = 12, B.outliers = 3;
  frond_index n;
  double *p = blade_scan(&B, 7, &n, NULL, NULL);
  unsigned char *keep = malloc((size_t)n);
  memset(keep, 1, (size_t)n);
  frond__kdtree *t = NULL;
  ck_assert_int_eq(frond__kdtree_create(&t, n, p, NULL), FROND_OK);
  frond_index isolated = 0, spikes = 0;
  ck_assert_int_eq(frond__leaf_isolated(t, n, p, 8, keep, &isolated, NULL), FROND_OK);
  ck_assert_int_eq(frond__leaf_spikes(n, p, 8, keep, &spikes, NULL), FROND_OK);
  for (frond_index i = n - 3; i < n; i++) ck_assert_msg(!keep[i], "outlier %lld kept", (long long)i);
  ck_assert_int_eq(isolated, 3);
  ck_assert_msg(spikes <= n / 200, "%lld blade points taken for spikes", (long long)spikes);
  frond__kdtree_destroy(&t);
  free(keep);

  frond_leaf *L = leaf_with(OPTS("surface", "height"));
  ck_assert_int_eq(frond_leaf_run(L, n, p), FROND_ERR_INVALID);
  const char *msg = frond_leaf_last_message(L);
  ck_assert_msg(strstr(msg, "folds") && strstr(msg, "fold.max"), "message: %s", msg);
  frond_leaf_destroy(&L);
  /* fitted as it is, the roll loses only the outliers */
  L = leaf_with(NULL);
  ck_assert_msg(frond_leaf_run(L, n, p) >= 0, "%s", frond_leaf_last_message(L));
  ck_assert_int_eq(frond_leaf_report_of(L)->parametric, 1);
  ck_assert_int_le(frond_leaf_report_of(L)->outliers_removed, 3 + n / 200);
  ck_assert_int_eq(frond_leaf_report_of(L)->petiole_removed, 0);
  frond_leaf_destroy(&L);
  free(p);
}
END_TEST

/* Past outliers.max the run stops and names the option; raising it lets
 * the test remove them all. */
START_TEST(outlier_removal_is_capped)
{
  blade B = FLAT;
  B.outliers = 200; /* 5% */
  frond_index n;
  double *p = blade_scan(&B, 8, &n, NULL, NULL);
  frond_leaf *L = leaf_with(NULL);
  ck_assert_int_eq(frond_leaf_run(L, n, p), FROND_ERR_INVALID);
  const char *msg = frond_leaf_last_message(L);
  ck_assert_msg(strstr(msg, "outliers.max") && strstr(msg, "more than the 2% allowed"), "message: %s", msg);
  ck_assert_ptr_null(frond_leaf_report_of(L));
  frond_leaf_destroy(&L);
  L = leaf_with(OPTS("outliers.max", "0.1"));
  ck_assert_int_ge(frond_leaf_run(L, n, p), 0);
  const frond_leaf_report *r = frond_leaf_report_of(L);
  ck_assert_int_ge(r->outliers_removed, 200);
  ck_assert_int_le(r->outliers_removed, 200 + n / 200);
  ck_assert_int_ge(r->isolated_removed, 200);
  frond_leaf_destroy(&L);
  /* off: no test and no cap (200 far points kept tilt the plane, and the
   * fold test or a later step may refuse the scan, but not the cap) */
  L = leaf_with(OPTS("outliers", "off"));
  if (frond_leaf_run(L, n, p) < 0)
    ck_assert_ptr_null(strstr(frond_leaf_last_message(L), "outliers.max"));
  else
    ck_assert_int_eq(frond_leaf_report_of(L)->outliers_removed, 0);
  frond_leaf_destroy(&L);
  free(p);
}
END_TEST

/* ---- the petiole ---------------------------------------------------------------- */

/* Pointed tips, straight and acuminate, on a blade without a stalk: the
 * trim cuts nothing, nothing else goes either, and the area with the
 * margin's band is the blade's to 1.5%. */
START_TEST(a_pointed_tip_is_no_petiole)
{
  static const double tips[] = {1.0, 1.8, 2.2, 3.0};
  blade B = FLAT;
  B.b = tips[_i % 4];
  frond_index n;
  double truth;
  double *p = blade_scan(&B, 20 + (unsigned long long)_i, &n, NULL, &truth);
  frond_leaf *L = leaf_with(NULL);
  ck_assert_msg(frond_leaf_run(L, n, p) >= 0, "%s", frond_leaf_last_message(L));
  const frond_leaf_report *r = frond_leaf_report_of(L);
  ck_assert_msg(r->petiole_removed == 0, "tip exponent %g: %lld points trimmed", B.b,
                (long long)r->petiole_removed);
  ck_assert_int_le(r->outliers_removed, n / 500);
  /* the outline runs through the outermost points: the area over the
   * mesh falls short of the blade's, the margin's band makes it up */
  ck_assert_msg(r->surface_area < 0.99 * truth, "area %g against %g", r->surface_area, truth);
  ck_assert_msg(fabs(r->surface_area_margin / truth - 1) <= 0.015,
                "tip exponent %g: area with the margin %g against %g (%+.2f%%; without %+.2f%%)",
                B.b, r->surface_area_margin, truth, 100 * (r->surface_area_margin / truth - 1),
                100 * (r->surface_area / truth - 1));
  ck_assert_double_gt(r->margin_gap, 0);
  frond_leaf_destroy(&L);
  free(p);
}
END_TEST

/* A stalk of constant width at the base is trimmed, whatever the tip:
 * within 25% of its points (the cut runs where the stalk meets the blade). */
START_TEST(a_stalk_is_trimmed)
{
  static const double tips[] = {1.0, 3.0};
  blade B = FLAT;
  B.b = tips[_i % 2], B.petiole = 15;
  frond_index n, ns;
  double *p = blade_scan(&B, 40 + (unsigned long long)_i, &n, &ns, NULL);
  frond_leaf *L = leaf_with(NULL);
  ck_assert_msg(frond_leaf_run(L, n, p) >= 0, "%s", frond_leaf_last_message(L));
  const frond_leaf_report *r = frond_leaf_report_of(L);
  ck_assert_msg(r->petiole_removed >= 0.75 * ns && r->petiole_removed <= 1.25 * ns,
                "tip exponent %g: %lld of a stalk of %lld trimmed", B.b,
                (long long)r->petiole_removed, (long long)ns);
  frond_leaf_destroy(&L);
  free(p);
}
END_TEST

/* A stalk with a stretch the scanner missed falls into two pieces: both
 * are cut, the far one as the stalk's continuation across the gap. */
START_TEST(a_stalk_across_a_gap_is_trimmed)
{
  blade B = FLAT;
  B.petiole = 30, B.stalk_gap = 4;
  frond_index n, ns;
  double *p = blade_scan(&B, 44, &n, &ns, NULL);
  frond_leaf *L = leaf_with(NULL);
  ck_assert_msg(frond_leaf_run(L, n, p) >= 0, "%s", frond_leaf_last_message(L));
  const frond_leaf_report *r = frond_leaf_report_of(L);
  ck_assert_msg(r->petiole_removed + r->outliers_removed >= 0.85 * ns &&
                    r->petiole_removed <= 1.25 * ns,
                "%lld trimmed and %lld outliers of a stalk of %lld", (long long)r->petiole_removed,
                (long long)r->outliers_removed, (long long)ns);
  frond_leaf_destroy(&L);
  free(p);
}
END_TEST

/* Past petiole.max the run stops and names the option. */
START_TEST(petiole_trim_is_capped)
{
  blade B = FLAT;
  B.petiole = 120, B.stalk_width = 3.5; /* about 18% of the points */
  frond_index n, ns;
  double *p = blade_scan(&B, 9, &n, &ns, NULL);
  ck_assert_int_gt(ns, (3 * n) / 20);
  frond_leaf *L = leaf_with(NULL);
  ck_assert_int_eq(frond_leaf_run(L, n, p), FROND_ERR_INVALID);
  const char *msg = frond_leaf_last_message(L);
  ck_assert_msg(strstr(msg, "petiole.max") && strstr(msg, "petiole trim"), "message: %s", msg);
  frond_leaf_destroy(&L);
  L = leaf_with(OPTS("petiole.max", "0.3"));
  ck_assert_msg(frond_leaf_run(L, n, p) >= 0, "%s", frond_leaf_last_message(L));
  ck_assert_int_ge(frond_leaf_report_of(L)->petiole_removed, 0.75 * ns);
  frond_leaf_destroy(&L);
  free(p);
}
END_TEST

/* ---- the outline --------------------------------------------------------------- */

static int crossing(const double *a, const double *b, const double *c, const double *d)
{
  double o1 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  double o2 = (b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0]);
  double o3 = (d[0] - c[0]) * (a[1] - c[1]) - (d[1] - c[1]) * (a[0] - c[0]);
  double o4 = (d[0] - c[0]) * (b[1] - c[1]) - (d[1] - c[1]) * (b[0] - c[0]);
  return o1 * o2 <= 0 && o3 * o4 <= 0;
}

/* A loop with a thin hooked spike (a tip bent through 270 degrees, its two
 * sides 0.1 apart, vertices jittered) and a body closing it: resampled at
 * steps of 0.8 to 1.15, chords of the outer side would cut across the inner
 * one; the resampled loop never self-intersects. */
START_TEST(resampled_outline_is_simple)
{
  unsigned long long seed = 5 + (unsigned long long)_i;
  enum { SIDE = 150 };
  const double sweep = 1.5 * 3.141592653589793;
  double uvw[3 * (2 * SIDE + 3)];
  frond_index loop[2 * SIDE + 3], m = 0;
  for (int side = 0; side < 2; side++) /* the outer side out, the inner back */
    for (int i = 0; i < SIDE; i++) {
      double t = (side ? SIDE - 1 - i : i) / (SIDE - 1.0), a = sweep * t;
      double r = (side ? 0.95 : 1.05) + 0.01 * (test_uniform(&seed) - 0.5);
      uvw[3 * m] = r * cos(a), uvw[3 * m + 1] = r * sin(a), uvw[3 * m + 2] = 0;
      m++;
    }
  static const double body[3][2] = {{0.6, -0.6}, {1.2, -0.9}, {1.6, -0.3}};
  for (int i = 0; i < 3; i++) uvw[3 * m] = body[i][0], uvw[3 * m + 1] = body[i][1], uvw[3 * m++ + 2] = 0;
  for (frond_index i = 0; i < m; i++) loop[i] = i;
  double h = 0.8 + 0.05 * _i;
  frond_index w = frond__leaf_resample_loop(uvw, m, loop, h);
  ck_assert_int_ge(w, 3);
  ck_assert_int_lt(w, m);
  for (frond_index e = 0; e < w; e++)
    for (frond_index f = e + 2; f < w; f++) {
      if (e == 0 && f == w - 1) continue;
      ck_assert_msg(!crossing(uvw + 3 * loop[e], uvw + 3 * loop[(e + 1) % w], uvw + 3 * loop[f],
                              uvw + 3 * loop[(f + 1) % w]),
                    "h %g: edges %lld and %lld cross", h, (long long)e, (long long)f);
    }
}
END_TEST

static Suite *suite(void)
{
  Suite *s = suite_create("leaf_clean");
  TCase *t = tcase_create("leaf_clean");
  tcase_set_timeout(t, 300);
  tcase_add_test(t, rolled_margins_are_not_outliers);
  tcase_add_test(t, outlier_removal_is_capped);
  tcase_add_loop_test(t, a_pointed_tip_is_no_petiole, 0, 8);
  tcase_add_loop_test(t, a_stalk_is_trimmed, 0, 4);
  tcase_add_test(t, a_stalk_across_a_gap_is_trimmed);
  tcase_add_test(t, petiole_trim_is_capped);
  tcase_add_loop_test(t, resampled_outline_is_simple, 0, 8);
  suite_add_tcase(s, t);
  return s;
}

int main(void) { return test_run_suite(suite()); }
