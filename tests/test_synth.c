/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Synthetic leaf scans: determinism, counts, the true surface (recovered
 * frame-free from scans that differ in one shape option only), the noise
 * level, the outliers, rigidity of the motion, the roll (curl), the true
 * area, option validation. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "leaf/synth_impl.h"
#include "testutil.h"

#define PI 3.14159265358979323846

typedef struct scan {
  frond_index n;
  double *xyz, *truth, sigma;
} scan;

static scan make(const frond_synth_leaf_options *o)
{
  scan s = {0, NULL, NULL, 0};
  frond_error err;
  frond_error_clear(&err);
  frond_status st = frond_synth_leaf(o, &s.n, &s.xyz, &s.truth, &s.sigma, &err);
  ck_assert_msg(st == FROND_OK, "synth: %s", err.message);
  return s;
}

static void drop(scan *s)
{
  free(s->xyz);
  free(s->truth);
  s->xyz = s->truth = NULL;
}

/* A plain leaf: no noise, no outliers, nothing on the surface. */
static void plain(frond_synth_leaf_options *o, uint64_t seed)
{
  frond_synth_leaf_defaults(o);
  o->fold = o->bend = o->undulation = o->noise = 0;
  o->outliers = 0;
  o->seed = seed;
}

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void cross3(const double *a, const double *b, double *c)
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

static double norm3(const double *a) { return sqrt(dot3(a, a)); }

/* The unit normal along which the differences b - a point (the largest one
 * fixes it); every difference must be parallel to it. */
static void normal_of_differences(const scan *a, const scan *b, double n[3])
{
  double best = -1;
  for (frond_index i = 0; i < a->n; i++) {
    if (isnan(a->truth[3 * i])) continue;
    double d[3] = {b->truth[3 * i] - a->truth[3 * i], b->truth[3 * i + 1] - a->truth[3 * i + 1],
                   b->truth[3 * i + 2] - a->truth[3 * i + 2]};
    double len = norm3(d);
    if (len > best) {
      best = len;
      for (int k = 0; k < 3; k++) n[k] = d[k] / len;
    }
  }
  ck_assert(best > 0);
  for (frond_index i = 0; i < a->n; i++) {
    if (isnan(a->truth[3 * i])) continue;
    double d[3] = {b->truth[3 * i] - a->truth[3 * i], b->truth[3 * i + 1] - a->truth[3 * i + 1],
                   b->truth[3 * i + 2] - a->truth[3 * i + 2]}, c[3];
    cross3(d, n, c);
    ck_assert_msg(norm3(c) < 1e-9, "difference %lld not along the normal: %g", (long long)i,
                  norm3(c));
  }
}

/* Small dense solve with partial pivoting (n <= 6). */
static void solve(int n, double *A, double *b)
{
  for (int k = 0; k < n; k++) {
    int p = k;
    for (int i = k + 1; i < n; i++)
      if (fabs(A[i * n + k]) > fabs(A[p * n + k])) p = i;
    for (int j = 0; j < n; j++) {
      double t = A[k * n + j];
      A[k * n + j] = A[p * n + j];
      A[p * n + j] = t;
    }
    double t = b[k];
    b[k] = b[p];
    b[p] = t;
    for (int i = k + 1; i < n; i++) {
      double f = A[i * n + k] / A[k * n + k];
      for (int j = k; j < n; j++) A[i * n + j] -= f * A[k * n + j];
      b[i] -= f * b[k];
    }
  }
  for (int k = n - 1; k >= 0; k--) {
    for (int j = k + 1; j < n; j++) b[k] -= A[k * n + j] * b[j];
    b[k] /= A[k * n + k];
  }
}

/* The leaf frame, recovered from a plain scan and a bend-only scan of the
 * same seed: both have the same sample positions in the leaf plane, so the
 * bend scan's heights are z = bend/2 (x - L/2)^2 + bend/8 y^2 exactly.  A
 * quadratic fit gives the centre (L/2, 0) and the midrib direction; the base
 * is the end the centroid leans to (the blade is widest at 0.375 L). */
typedef struct frame {
  double n[3], o[3], ex[3], ey[3]; /* normal; centre of the blade (x = L/2, y = 0); axes */
} frame;

static frame recover_frame(uint64_t seed, double bend)
{
  frond_synth_leaf_options o;
  plain(&o, seed);
  scan a = make(&o);
  o.bend = bend;
  scan b = make(&o);
  ck_assert_int_eq(a.n, b.n);
  frame f;
  normal_of_differences(&a, &b, f.n);
  /* any in-plane basis */
  double t[3] = {1, 0, 0}, e1[3], e2[3];
  if (fabs(f.n[0]) > 0.9) t[0] = 0, t[1] = 1;
  cross3(f.n, t, e1);
  double l = norm3(e1);
  for (int k = 0; k < 3; k++) e1[k] /= l;
  cross3(f.n, e1, e2);
  double c[3] = {0, 0, 0};
  for (frond_index i = 0; i < a.n; i++)
    for (int k = 0; k < 3; k++) c[k] += a.truth[3 * i + k] / (double)a.n;
  /* z = A + B1 p + B2 q + H11 p^2/2 + H12 p q + H22 q^2/2, p and q scaled by L */
  double L = o.length, M[36] = {0}, r[6] = {0};
  for (frond_index i = 0; i < a.n; i++) {
    double d[3] = {a.truth[3 * i] - c[0], a.truth[3 * i + 1] - c[1], a.truth[3 * i + 2] - c[2]};
    double p = dot3(d, e1) / L, q = dot3(d, e2) / L;
    double z = dot3(b.truth + 3 * i, f.n) - dot3(a.truth + 3 * i, f.n);
    double phi[6] = {1, p, q, 0.5 * p * p, p * q, 0.5 * q * q};
    for (int j = 0; j < 6; j++) {
      r[j] += phi[j] * z;
      for (int k = 0; k < 6; k++) M[6 * j + k] += phi[j] * phi[k];
    }
  }
  solve(6, M, r);
  double worst = 0;
  for (frond_index i = 0; i < a.n; i++) {
    double d[3] = {a.truth[3 * i] - c[0], a.truth[3 * i + 1] - c[1], a.truth[3 * i + 2] - c[2]};
    double p = dot3(d, e1) / L, q = dot3(d, e2) / L;
    double z = dot3(b.truth + 3 * i, f.n) - dot3(a.truth + 3 * i, f.n);
    double fit = r[0] + r[1] * p + r[2] * q + 0.5 * r[3] * p * p + r[4] * p * q + 0.5 * r[5] * q * q;
    worst = fmax(worst, fabs(fit - z));
  }
  ck_assert_msg(worst < 1e-9, "the bend is not a quadratic: residual %g", worst);
  /* Hessian (per mm^2) and its eigenvalues: bend along the midrib, bend/4 across */
  double h11 = r[3] / (L * L), h12 = r[4] / (L * L), h22 = r[5] / (L * L);
  double mean = 0.5 * (h11 + h22), dev = hypot(0.5 * (h11 - h22), h12);
  ck_assert_double_eq_tol(mean + dev, bend, 1e-9 * bend);
  ck_assert_double_eq_tol(mean - dev, 0.25 * bend, 1e-9 * bend);
  /* centre: H s = -B (s in mm) */
  double b1 = r[1] / L, b2 = r[2] / L, det = h11 * h22 - h12 * h12;
  double s1 = (-b1 * h22 + b2 * h12) / det, s2 = (-b2 * h11 + b1 * h12) / det;
  ck_assert_double_eq_tol(r[0] + 0.5 * (b1 * s1 + b2 * s2), 0, 1e-9);
  for (int k = 0; k < 3; k++) f.o[k] = c[k] + s1 * e1[k] + s2 * e2[k];
  /* eigenvector of bend: (h12, bend - h11) or (bend - h22, h12) */
  double v1 = mean + dev - h22, v2 = h12;
  if (hypot(v1, v2) < 1e-3 * bend) v1 = h12, v2 = mean + dev - h11;
  double vl = hypot(v1, v2);
  v1 /= vl;
  v2 /= vl;
  for (int k = 0; k < 3; k++) f.ex[k] = v1 * e1[k] + v2 * e2[k];
  double lean = 0;
  for (frond_index i = 0; i < a.n; i++) {
    double d[3] = {a.truth[3 * i] - f.o[0], a.truth[3 * i + 1] - f.o[1], a.truth[3 * i + 2] - f.o[2]};
    lean += dot3(d, f.ex);
  }
  if (lean > 0)
    for (int k = 0; k < 3; k++) f.ex[k] = -f.ex[k];
  cross3(f.n, f.ex, f.ey);
  drop(&a);
  drop(&b);
  return f;
}

/* Leaf-frame coordinates of a point that lies in the plain leaf's plane. */
static void leaf_xy(const frame *f, double L, const double *p, double *x, double *y)
{
  double d[3] = {p[0] - f->o[0], p[1] - f->o[1], p[2] - f->o[2]};
  *x = 0.5 * L + dot3(d, f->ex);
  *y = dot3(d, f->ey);
}

/* Leaf-frame coordinates (x, y, z) of any point. */
static void leaf_xyz(const frame *f, double L, const double *p, double *q)
{
  double d[3] = {p[0] - f->o[0], p[1] - f->o[1], p[2] - f->o[2]};
  q[0] = 0.5 * L + dot3(d, f->ex);
  q[1] = dot3(d, f->ey);
  q[2] = dot3(d, f->n);
}

/* The documented roll, written as in the issue: (x, y, z) to
 * (x, (R - z) sin(y / R), R - (R - z) cos(y / R)). */
static void roll_map(double R, const double *p, double *q)
{
  q[0] = p[0];
  q[1] = (R - p[2]) * sin(p[1] / R);
  q[2] = R - (R - p[2]) * cos(p[1] / R);
}

static double area_of(const frond_synth_leaf_options *o)
{
  double a = 0;
  frond_error err;
  frond_error_clear(&err);
  ck_assert_msg(frond_synth_leaf_area(o, &a, &err) == FROND_OK, "area: %s", err.message);
  return a;
}

START_TEST(determinism)
{
  frond_synth_leaf_options o;
  frond_synth_leaf_defaults(&o);
  o.petiole = 12;
  scan a = make(&o), b = make(&o);
  ck_assert_int_eq(a.n, b.n);
  ck_assert_int_eq(memcmp(a.xyz, b.xyz, sizeof(double) * 3 * (size_t)a.n), 0);
  ck_assert_int_eq(memcmp(a.truth, b.truth, sizeof(double) * 3 * (size_t)a.n), 0);
  ck_assert(a.sigma == b.sigma);
  o.seed = 2;
  scan c = make(&o);
  int differ = c.n != a.n;
  for (frond_index i = 0; !differ && i < 3 * a.n; i++) differ = a.xyz[i] != c.xyz[i];
  ck_assert_msg(differ, "seeds 1 and 2 gave the same scan");
  ck_assert(isfinite(a.xyz[0]) && isfinite(a.sigma) && a.sigma > 0);
  drop(&a);
  drop(&b);
  drop(&c);
}
END_TEST

START_TEST(counts)
{
  frond_synth_leaf_options o;
  frond_synth_leaf_defaults(&o);
  for (int k = 0; k < 3; k++) {
    o.points = k == 0 ? 100 : k == 1 ? 4000 : 25000;
    o.outliers = k == 0 ? 0 : k == 1 ? 3 : 40;
    o.seed = 7 + (uint64_t)k;
    scan s = make(&o);
    ck_assert_int_eq(s.n, o.points + o.outliers);
    frond_index nans = 0;
    for (frond_index i = 0; i < s.n; i++) nans += isnan(s.truth[3 * i]);
    ck_assert_int_eq(nans, o.outliers);
    drop(&s);
  }
  /* a petiole adds its own points: about its area (2 mm x petiole) times the
   * blade's point density (points / ~0.6 L W) */
  o.points = 4000;
  o.outliers = 3;
  o.petiole = 20;
  scan s = make(&o);
  frond_index extra = s.n - o.points - o.outliers;
  double expect = 2 * o.petiole * o.points / (0.6 * o.length * o.width);
  ck_assert_msg(extra > 0.5 * expect && extra < 2 * expect, "petiole points %lld, expected ~%g",
                (long long)extra, expect);
  drop(&s);
}
END_TEST

START_TEST(plain_leaf_is_flat_and_tilted)
{
  frond_synth_leaf_options o;
  plain(&o, 3);
  o.tilt = 25;
  scan a = make(&o);
  o.fold = 0.1;
  scan b = make(&o);
  double n[3];
  normal_of_differences(&a, &b, n);
  /* the plain leaf lies in the plane through its centroid with normal n */
  double c[3] = {0, 0, 0}, worst = 0;
  for (frond_index i = 0; i < a.n; i++)
    for (int k = 0; k < 3; k++) c[k] += a.truth[3 * i + k] / (double)a.n;
  for (frond_index i = 0; i < a.n; i++) {
    double d[3] = {a.truth[3 * i] - c[0], a.truth[3 * i + 1] - c[1], a.truth[3 * i + 2] - c[2]};
    worst = fmax(worst, fabs(dot3(d, n)));
  }
  ck_assert_msg(worst < 1e-9, "plain leaf off its plane by %g", worst);
  ck_assert_double_eq_tol(acos(fabs(n[2])) * 180 / 3.14159265358979323846, 25, 1e-9);
  /* noise 0: the scan is the truth */
  ck_assert_int_eq(memcmp(a.xyz, a.truth, sizeof(double) * 3 * (size_t)a.n), 0);
  ck_assert(a.sigma == 0);
  drop(&a);
  drop(&b);
}
END_TEST

START_TEST(truth_is_the_documented_surface)
{
  const uint64_t seed = 5;
  frond_synth_leaf_options o;
  plain(&o, seed);
  const double L = o.length, W = o.width, d = 0.05 * W, bend = 0.004, fold = 0.12;
  frame f = recover_frame(seed, bend);
  scan a = make(&o);

  /* outline: 0 <= x <= L, |y| <= W/2 K t^0.6 (1 - t) (1 + wave), and the blade
   * fills it (widest near t = 0.375, reaching the tip and the base) */
  double K = 1 / (pow(0.375, 0.6) * 0.625), xmin = INFINITY, xmax = -INFINITY, ymax = 0, xat = 0;
  double *x = malloc(sizeof(double) * (size_t)a.n), *y = malloc(sizeof(double) * (size_t)a.n);
  for (frond_index i = 0; i < a.n; i++) {
    leaf_xy(&f, L, a.truth + 3 * i, &x[i], &y[i]);
    double t = x[i] / L;
    ck_assert_msg(t > -1e-9 && t < 1 + 1e-9, "point %lld at t = %g", (long long)i, t);
    double hw = 0.5 * W * K * pow(fmax(t, 0), 0.6) * (1 - t) * (1 + o.wave);
    ck_assert_msg(fabs(y[i]) <= hw + 1e-9, "point %lld outside the outline: |y| %g > %g",
                  (long long)i, fabs(y[i]), hw);
    xmin = fmin(xmin, x[i]);
    xmax = fmax(xmax, x[i]);
    if (fabs(y[i]) > ymax) ymax = fabs(y[i]), xat = x[i];
  }
  ck_assert_msg(xmin < 0.03 * L && xmax > 0.97 * L, "x range %g..%g", xmin, xmax);
  ck_assert_msg(ymax > 0.45 * W * (1 - o.wave) && xat > 0.2 * L && xat < 0.55 * L,
                "widest %g at x %g", ymax, xat);

  /* the fold, exactly: z = fold (sqrt(y^2 + d^2) - d) */
  o.fold = fold;
  scan b = make(&o);
  double worst = 0;
  for (frond_index i = 0; i < a.n; i++) {
    double z = dot3(b.truth + 3 * i, f.n) - dot3(a.truth + 3 * i, f.n);
    worst = fmax(worst, fabs(z - fold * (sqrt(y[i] * y[i] + d * d) - d)));
  }
  ck_assert_msg(worst < 1e-9, "fold surface off by %g", worst);
  drop(&b);

  /* the undulation: bounded by its amplitude, and present */
  o.fold = 0;
  o.undulation = 0.6;
  b = make(&o);
  double zmax = 0;
  for (frond_index i = 0; i < a.n; i++) {
    double z = dot3(b.truth + 3 * i, f.n) - dot3(a.truth + 3 * i, f.n);
    ck_assert(fabs(z) <= o.undulation * (1 + 1e-12));
    zmax = fmax(zmax, fabs(z));
  }
  ck_assert_msg(zmax > 0.2 * o.undulation, "undulation only %g", zmax);
  drop(&b);

  /* everything together: fold + bend terms, plus an undulation within bounds */
  o.fold = fold;
  o.bend = bend;
  b = make(&o);
  for (frond_index i = 0; i < a.n; i++) {
    double z = dot3(b.truth + 3 * i, f.n) - dot3(a.truth + 3 * i, f.n);
    double xc = x[i] - 0.5 * L;
    double known = fold * (sqrt(y[i] * y[i] + d * d) - d) + 0.5 * bend * xc * xc +
                   0.125 * bend * y[i] * y[i];
    ck_assert(fabs(z - known) <= o.undulation * (1 + 1e-9) + 1e-9);
  }
  drop(&b);
  free(x);
  free(y);
  drop(&a);
}
END_TEST

START_TEST(petiole_surface)
{
  /* The motion does not depend on the petiole, so the frame of the plain
   * leaf is the frame of a leaf with a petiole too. */
  const uint64_t seed = 9;
  const double bend = 0.004;
  frond_synth_leaf_options o;
  plain(&o, seed);
  frame f = recover_frame(seed, bend);
  o.bend = bend;
  o.petiole = 25;
  scan s = make(&o);
  const double L = o.length, P = o.petiole, r = fmin(1.0, 0.05 * o.width);
  const double z0 = 0.5 * bend * 0.25 * L * L, zx0 = -0.5 * bend * L;
  frond_index npet = 0;
  double xlo = 0;
  for (frond_index i = 0; i < s.n; i++) {
    double x, y, z = dot3(s.truth + 3 * i, f.n) - dot3(f.o, f.n);
    leaf_xy(&f, L, s.truth + 3 * i, &x, &y);
    double expect;
    if (x <= 1e-9) {
      npet++;
      xlo = fmin(xlo, x);
      ck_assert_msg(x >= -P - 1e-9 && fabs(y) <= r + 1e-9, "petiole point at (%g, %g)", x, y);
      double c = r * r - y * y;
      expect = z0 + zx0 * x - x * x / (4 * P) + sqrt(c > 0 ? c : 0) - r;
    } else {
      double xc = x - 0.5 * L;
      expect = 0.5 * bend * xc * xc + 0.125 * bend * y * y;
    }
    ck_assert_msg(fabs(z - expect) < 1e-9, "point %lld at (%g, %g): z %g, expected %g",
                  (long long)i, x, y, z, expect);
  }
  ck_assert_int_eq(npet, s.n - o.points);
  ck_assert_msg(xlo < -0.95 * P, "petiole reaches only %g", xlo);
  drop(&s);
}
END_TEST

START_TEST(noise_level)
{
  const uint64_t seed = 11;
  frond_synth_leaf_options o;
  frond_synth_leaf_defaults(&o);
  o.seed = seed;
  o.noise = 0.01;
  o.points = 20000;
  scan s = make(&o);
  /* the leaf normal, from the same leaf without its fold */
  frond_synth_leaf_options p = o;
  p.fold = 0;
  p.noise = 0;
  scan q = make(&p);
  double n[3];
  normal_of_differences(&q, &s, n);
  /* height range of the true blade, in the leaf frame: sigma / noise */
  double zlo = INFINITY, zhi = -INFINITY;
  frame f = recover_frame(seed, 0.004);
  for (frond_index i = 0; i < s.n; i++) {
    if (isnan(s.truth[3 * i])) continue;
    double z = dot3(s.truth + 3 * i, f.n) - dot3(f.o, f.n);
    zlo = fmin(zlo, z);
    zhi = fmax(zhi, z);
  }
  ck_assert_double_eq_tol(s.sigma, o.noise * (zhi - zlo), 1e-9 * s.sigma);
  /* residuals lie along the normal, mean 0, std sigma */
  double sum = 0, sum2 = 0;
  frond_index m = 0;
  for (frond_index i = 0; i < s.n; i++) {
    if (isnan(s.truth[3 * i])) continue;
    double r[3] = {s.xyz[3 * i] - s.truth[3 * i], s.xyz[3 * i + 1] - s.truth[3 * i + 1],
                   s.xyz[3 * i + 2] - s.truth[3 * i + 2]}, c[3];
    cross3(r, n, c);
    ck_assert(norm3(c) < 1e-9);
    double e = dot3(r, n);
    sum += e;
    sum2 += e * e;
    m++;
  }
  double mean = sum / (double)m, sd = sqrt(sum2 / (double)m - mean * mean);
  ck_assert_msg(fabs(sd / s.sigma - 1) < 0.1, "noise std %g vs sigma %g", sd, s.sigma);
  ck_assert_msg(fabs(mean) < 5 * s.sigma / sqrt((double)m), "noise mean %g", mean);
  /* normal tails: about 4.6% beyond 2 sigma */
  frond_index beyond = 0;
  for (frond_index i = 0; i < s.n; i++)
    if (!isnan(s.truth[3 * i])) {
      double r[3] = {s.xyz[3 * i] - s.truth[3 * i], s.xyz[3 * i + 1] - s.truth[3 * i + 1],
                     s.xyz[3 * i + 2] - s.truth[3 * i + 2]};
      beyond += fabs(dot3(r, n)) > 2 * s.sigma;
    }
  ck_assert_msg(fabs((double)beyond / (double)m - 0.0455) < 0.01, "%lld beyond 2 sigma",
                (long long)beyond);
  drop(&s);
  drop(&q);
}
END_TEST

START_TEST(outliers_are_far)
{
  frond_synth_leaf_options o;
  frond_synth_leaf_defaults(&o);
  o.outliers = 50;
  o.seed = 13;
  scan s = make(&o);
  double c[3] = {0, 0, 0};
  frond_index m = 0, nans = 0, first = -1, last = -1;
  for (frond_index i = 0; i < s.n; i++)
    if (!isnan(s.truth[3 * i])) {
      for (int k = 0; k < 3; k++) c[k] += s.truth[3 * i + k];
      m++;
    }
  for (int k = 0; k < 3; k++) c[k] /= (double)m;
  for (frond_index i = 0; i < s.n; i++) {
    if (!isnan(s.truth[3 * i])) continue;
    ck_assert(isnan(s.truth[3 * i + 1]) && isnan(s.truth[3 * i + 2]));
    double d[3] = {s.xyz[3 * i] - c[0], s.xyz[3 * i + 1] - c[1], s.xyz[3 * i + 2] - c[2]};
    double r = norm3(d) / o.length;
    ck_assert_msg(r > 1.5 && r < 8.5, "outlier %lld at %g leaf lengths", (long long)i, r);
    ck_assert(isfinite(s.xyz[3 * i]) && isfinite(s.xyz[3 * i + 1]) && isfinite(s.xyz[3 * i + 2]));
    if (first < 0) first = i;
    last = i;
    nans++;
  }
  ck_assert_int_eq(nans, o.outliers);
  /* scattered through the scan, not appended */
  ck_assert(first < s.n / 4 && last > 3 * s.n / 4);
  drop(&s);
}
END_TEST

START_TEST(motion_is_rigid)
{
  /* the same leaf (same seed) under two tilts: both are rigid images of one
   * set of leaf points, so pairwise distances agree, while the points moved */
  frond_synth_leaf_options o;
  frond_synth_leaf_defaults(&o);
  o.seed = 17;
  o.petiole = 10;
  scan a = make(&o);
  o.tilt = -60;
  scan b = make(&o);
  o.tilt = 0;
  scan c = make(&o);
  ck_assert_int_eq(a.n, b.n);
  ck_assert_int_eq(a.n, c.n);
  unsigned long long st = 99;
  double moved = 0, worst = 0;
  for (int k = 0; k < 20000; k++) {
    frond_index i = (frond_index)(test_uniform(&st) * (double)a.n);
    frond_index j = (frond_index)(test_uniform(&st) * (double)a.n);
    if (isnan(a.truth[3 * i]) || isnan(a.truth[3 * j])) continue;
    double da[3], db[3], dc[3];
    for (int l = 0; l < 3; l++) {
      da[l] = a.truth[3 * i + l] - a.truth[3 * j + l];
      db[l] = b.truth[3 * i + l] - b.truth[3 * j + l];
      dc[l] = c.truth[3 * i + l] - c.truth[3 * j + l];
    }
    worst = fmax(worst, fabs(norm3(da) - norm3(db)));
    worst = fmax(worst, fabs(norm3(da) - norm3(dc)));
    moved = fmax(moved, fabs(a.truth[3 * i + 2] - b.truth[3 * i + 2]));
  }
  ck_assert_msg(worst < 1e-9, "pairwise distances changed by %g", worst);
  ck_assert(moved > 1);
  /* sigma is a length: the same under every motion */
  ck_assert_double_eq_tol(a.sigma, b.sigma, 1e-12 * a.sigma);
  /* scanner coordinates: the leaf sits 100..300 mm out */
  for (frond_index i = 0; i < a.n; i++)
    if (!isnan(a.truth[3 * i]))
      for (int l = 0; l < 3; l++) ck_assert(a.truth[3 * i + l] > 0 && a.truth[3 * i + l] < 400);
  drop(&a);
  drop(&b);
  drop(&c);
}
END_TEST

START_TEST(roll_is_the_documented_map)
{
  /* Scans that differ only in curl: the same samples, noise draws and
   * motion, so in the leaf frame (recovered from plain scans, which the roll
   * does not concern) the rolled truth is roll(x, y, z) of the unrolled one
   * and the rolled scan point roll(x, y, z + e), e the unrolled scan's error
   * along z; the outliers stay where they were, and sigma is unchanged. */
  const uint64_t seed = 19;
  const double R = 12;
  frond_synth_leaf_options o;
  frond_synth_leaf_defaults(&o);
  frame f = recover_frame(seed, o.bend);
  o.seed = seed;
  o.petiole = 10;
  o.noise = 0.02;
  o.outliers = 7;
  scan a = make(&o);
  o.curl = R;
  scan b = make(&o);
  ck_assert_int_eq(a.n, b.n);
  ck_assert(a.sigma == b.sigma && a.sigma > 0);
  const double L = o.length;
  double worst = 0, moved = 0;
  frond_index nout = 0;
  for (frond_index i = 0; i < a.n; i++) {
    if (isnan(a.truth[3 * i])) {
      REQUIRE(isnan(b.truth[3 * i]) && isnan(b.truth[3 * i + 1]) && isnan(b.truth[3 * i + 2]));
      for (int k = 0; k < 3; k++) REQUIRE(a.xyz[3 * i + k] == b.xyz[3 * i + k]);
      nout++;
      continue;
    }
    double t0[3], t1[3], x0[3], x1[3], want[3];
    leaf_xyz(&f, L, a.truth + 3 * i, t0);
    leaf_xyz(&f, L, b.truth + 3 * i, t1);
    leaf_xyz(&f, L, a.xyz + 3 * i, x0);
    leaf_xyz(&f, L, b.xyz + 3 * i, x1);
    roll_map(R, t0, want);
    for (int k = 0; k < 3; k++) worst = fmax(worst, fabs(t1[k] - want[k]));
    /* the unrolled scan's error is along z; rolled, the noisy point is
     * roll(x, y, z + e) */
    double noisy[3] = {t0[0], t0[1], x0[2]};
    worst = fmax(worst, fmax(fabs(x0[0] - t0[0]), fabs(x0[1] - t0[1])));
    roll_map(R, noisy, want);
    for (int k = 0; k < 3; k++) worst = fmax(worst, fabs(x1[k] - want[k]));
    moved = fmax(moved, fabs(t1[2] - t0[2]));
  }
  ck_assert_int_eq(nout, o.outliers);
  ck_assert_msg(worst < 1e-8, "rolled scan off the roll of the unrolled one by %g mm", worst);
  ck_assert_msg(moved > 10, "the roll moved points by only %g mm", moved);
  drop(&a);
  drop(&b);
}
END_TEST

START_TEST(roll_of_a_flat_leaf_is_an_isometry)
{
  /* z = 0: the blade wraps onto the cylinder of radius R about the line
   * y = 0, z = R without stretching: every truth point is R from the axis,
   * at arc length y from the midrib, chords are those of the cylinder, and
   * the area is the flat leaf's. */
  const uint64_t seed = 23;
  const double R = 15;
  frond_synth_leaf_options o;
  plain(&o, seed);
  frame f = recover_frame(seed, 0.004);
  scan a = make(&o);
  o.curl = R;
  scan b = make(&o);
  double worst = 0, ymax = 0;
  for (frond_index i = 0; i < a.n; i++) {
    double p[3], q[3];
    leaf_xyz(&f, o.length, a.truth + 3 * i, p);
    leaf_xyz(&f, o.length, b.truth + 3 * i, q);
    worst = fmax(worst, fabs(hypot(q[1], q[2] - R) - R));        /* on the cylinder */
    worst = fmax(worst, fabs(R * atan2(q[1], R - q[2]) - p[1])); /* at arc length y */
    worst = fmax(worst, fabs(q[0] - p[0]));
    ymax = fmax(ymax, fabs(p[1]));
  }
  ck_assert_msg(worst < 1e-8, "flat leaf rolled off the cylinder's isometry by %g mm", worst);
  ck_assert(ymax > 20);
  /* pairwise, frame-free: the chord between the rolled images of (x, y)
   * and (x', y') is sqrt(dx^2 + (2 R sin(dy / 2R))^2) */
  unsigned long long st = 5;
  double chord = 0;
  for (int k = 0; k < 5000; k++) {
    frond_index i = (frond_index)(test_uniform(&st) * (double)a.n);
    frond_index j = (frond_index)(test_uniform(&st) * (double)a.n);
    double d0[3], d1[3];
    for (int l = 0; l < 3; l++) {
      d0[l] = a.truth[3 * i + l] - a.truth[3 * j + l];
      d1[l] = b.truth[3 * i + l] - b.truth[3 * j + l];
    }
    double dx = dot3(d0, f.ex), dy = dot3(d0, f.ey);
    chord = fmax(chord, fabs(norm3(d1) - hypot(dx, 2 * R * sin(dy / (2 * R)))));
  }
  ck_assert_msg(chord < 1e-8, "chords off by %g mm", chord);
  o.curl = 0;
  double flat = area_of(&o);
  o.curl = R;
  double rolled = area_of(&o);
  ck_assert_msg(fabs(rolled - flat) <= 1e-12 * flat, "area %.15g rolled, %.15g flat", rolled,
                flat);
  drop(&a);
  drop(&b);
}
END_TEST

START_TEST(strong_roll_turns_the_margins_over)
{
  /* R = 10 mm on the default 45 mm wide leaf: the margins turn by up to
   * 23 / 10 rad = 133 degrees.  A point has turned past 90 degrees exactly
   * when it lies above the axis (z > R in the leaf frame, as R - z > 0),
   * which must be the points with |y| > pi R / 2 in the unrolled scan, on
   * both sides. */
  const uint64_t seed = 29;
  const double R = 10;
  frond_synth_leaf_options o;
  frond_synth_leaf_defaults(&o);
  frame f = recover_frame(seed, o.bend);
  o.seed = seed;
  o.outliers = 0;
  scan a = make(&o);
  o.curl = R;
  scan b = make(&o);
  frond_index over[2] = {0, 0};
  double most = 0;
  for (frond_index i = 0; i < a.n; i++) {
    double p[3], q[3];
    leaf_xyz(&f, o.length, a.truth + 3 * i, p);
    leaf_xyz(&f, o.length, b.truth + 3 * i, q);
    int beyond = q[2] > R;
    REQUIRE(beyond == (fabs(p[1]) > 0.5 * PI * R));
    if (beyond) {
      REQUIRE((q[1] > 0) == (p[1] > 0)); /* each margin turns on its own side */
      over[p[1] > 0]++;
    }
    most = fmax(most, fabs(atan2(q[1], R - q[2])));
  }
  ck_assert_msg(over[0] > 50 && over[1] > 50,
                "points turned past 90 degrees: %lld left, %lld right", (long long)over[0],
                (long long)over[1]);
  ck_assert_msg(most > 0.65 * PI && most <= 0.9 * PI, "the margins turn by %g degrees",
                most * 180 / PI);
  drop(&a);
  drop(&b);
}
END_TEST

START_TEST(huge_curl_is_no_roll)
{
  frond_synth_leaf_options o;
  frond_synth_leaf_defaults(&o);
  o.seed = 31;
  o.petiole = 8;
  scan a = make(&o);
  double flat = area_of(&o);
  o.curl = 1e9;
  scan b = make(&o);
  double rolled = area_of(&o);
  ck_assert_int_eq(a.n, b.n);
  ck_assert(a.sigma == b.sigma);
  double worst = 0;
  for (frond_index i = 0; i < 3 * a.n; i++) {
    if (isnan(a.truth[i]))
      REQUIRE(isnan(b.truth[i]));
    else
      worst = fmax(worst, fabs(a.truth[i] - b.truth[i]));
    worst = fmax(worst, fabs(a.xyz[i] - b.xyz[i]));
  }
  ck_assert_msg(worst < 1e-6 * o.length, "curl 1e9 moved points by %g mm", worst);
  ck_assert_msg(fabs(rolled - flat) < 1e-6 * flat, "area %.15g, unrolled %.15g", rolled, flat);
  drop(&a);
  drop(&b);
}
END_TEST

START_TEST(flat_area_is_the_outline_area)
{
  /* fold = bend = undulation = 0 and no wave: the area is the outline's,
   * 2 int_0^L W/2 K t^0.6 (1 - t) dx = W L K (1/1.6 - 1/2.6) */
  const double K = 1 / (pow(0.375, 0.6) * 0.625);
  const double size[3][2] = {{80, 45}, {200, 12}, {0.5, 3}};
  for (int k = 0; k < 3; k++) {
    frond_synth_leaf_options o;
    plain(&o, 37 + (uint64_t)k);
    o.wave = 0;
    o.length = size[k][0];
    o.width = size[k][1];
    double want = o.width * o.length * K * (1 / 1.6 - 1 / 2.6), got = area_of(&o);
    ck_assert_msg(fabs(got - want) <= 1e-9 * want, "%g x %g leaf: area %.15g, outline %.15g",
                  o.length, o.width, got, want);
    /* a wavy margin changes the outline; the sampling, the motion and the
     * petiole change nothing */
    o.wave = 0.2;
    o.waves = 5;
    double wavy = area_of(&o);
    ck_assert(fabs(wavy - want) > 1e-6 * want);
    o.points = 200;
    o.noise = 0.1;
    o.outliers = 50;
    o.tilt = -80;
    o.petiole = 2 * o.length;
    ck_assert(area_of(&o) == wavy);
  }
}
END_TEST

/* The documented surface without undulation or wave (so in closed form) at
 * the parameters (a, b) in [0, 1] x [-1, 1]: x = L a^5, y = b hw(x) (hw ~
 * x^0.6 = L^0.6 a^3 is smooth in a), rolled by the formula. */
typedef struct closed_leaf {
  double L, W, fold, bend, R;
} closed_leaf;

static void closed_point(const closed_leaf *s, double a, double b, double *p)
{
  double K = 1 / (pow(0.375, 0.6) * 0.625), t = pow(a, 5), d = 0.05 * s->W, q[3];
  q[0] = s->L * t;
  q[1] = b * 0.5 * s->W * K * a * a * a * (1 - t);
  double xc = q[0] - 0.5 * s->L;
  q[2] = s->fold * (sqrt(q[1] * q[1] + d * d) - d) + 0.5 * s->bend * xc * xc +
         0.125 * s->bend * q[1] * q[1];
  if (s->R > 0)
    roll_map(s->R, q, p);
  else
    memcpy(p, q, sizeof q);
}

static double tri_area(const double *p, const double *q, const double *r)
{
  double u[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
  double v[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]}, c[3];
  cross3(u, v, c);
  return 0.5 * norm3(c);
}

/* The area of the surface triangulated on an n x n grid of (a, b). */
static double mesh_area(const closed_leaf *s, int n)
{
  size_t m = (size_t)n + 1;
  double *P = malloc(sizeof(double) * 3 * m * m), A = 0;
  ck_assert_ptr_nonnull(P);
  for (size_t i = 0; i < m; i++)
    for (size_t j = 0; j < m; j++)
      closed_point(s, (double)i / n, -1 + 2.0 * (double)j / n, P + 3 * (i * m + j));
  for (size_t i = 0; i + 1 < m; i++)
    for (size_t j = 0; j + 1 < m; j++) {
      const double *p00 = P + 3 * (i * m + j), *p01 = p00 + 3, *p10 = p00 + 3 * m, *p11 = p10 + 3;
      A += tri_area(p00, p10, p11) + tri_area(p00, p11, p01);
    }
  free(P);
  return A;
}

START_TEST(area_is_the_surface_area)
{
  /* Independent of the library's area element and quadrature: the area of
   * a fine triangulation of the folded, bent, rolled surface, Richardson-
   * extrapolated from grids of 400 and 800 (its error is O(h^2) for a
   * smooth parametrisation; the extrapolation agrees to about 3e-9). */
  const double R[3] = {0, 10, 25};
  for (int k = 0; k < 3; k++) {
    frond_synth_leaf_options o;
    frond_synth_leaf_defaults(&o);
    o.undulation = 0;
    o.wave = 0;
    o.fold = 0.2;
    o.curl = R[k];
    closed_leaf s = {o.length, o.width, o.fold, o.bend, R[k]};
    double m1 = mesh_area(&s, 400), m2 = mesh_area(&s, 800), mesh = (4 * m2 - m1) / 3;
    double got = area_of(&o);
    ck_assert_msg(fabs(got - mesh) <= 1e-7 * mesh, "curl %g: area %.12g, triangulation %.12g",
                  R[k], got, mesh);
    if (k == 1) { /* the roll shortens the blade across where it rises: s = 1 - z / R */
      o.curl = 0;
      ck_assert(got < 0.9 * area_of(&o));
    }
  }
}
END_TEST

START_TEST(area_converges)
{
  /* frond_synth_leaf_area's rule against the same rule with 2 and 3 times
   * the panels in x and y: converged far below the 1e-9 it promises, on
   * shapes that strain it (the default leaf, a roll near the tightest,
   * sharp margin waves, a large undulation, a wide short blade whose margin
   * sweeps through many of the undulation's waves, a narrow long one). */
  frond_synth_leaf_options o[6];
  for (int k = 0; k < 6; k++) frond_synth_leaf_defaults(&o[k]);
  o[1].curl = 8.5;
  o[2].wave = 0.5;
  o[2].waves = 60;
  o[2].fold = 0.4;
  o[2].curl = 30;
  o[3].undulation = 6;
  o[3].curl = 40;
  o[4].length = 20;
  o[4].width = 80;
  o[4].curl = 100;
  o[4].bend = 0.001;
  o[4].undulation = 1.5;
  o[5].length = 300;
  o[5].width = 8;
  o[5].bend = 0;
  o[5].fold = 1;
  o[5].curl = 8;
  for (int k = 0; k < 6; k++) {
    double a[3];
    frond_error err;
    for (int r = 0; r < 3; r++)
      ck_assert_msg(frond__synth_leaf_area_refined(&o[k], r + 1, &a[r], &err) == FROND_OK,
                    "shape %d: %s", k, err.message);
    ck_assert(a[0] == area_of(&o[k]));
    ck_assert_msg(fabs(a[0] - a[2]) <= 1e-11 * a[2] && fabs(a[1] - a[2]) <= 1e-11 * a[2],
                  "shape %d: %.15g, %.15g, %.15g", k, a[0], a[1], a[2]);
  }
}
END_TEST

START_TEST(option_errors)
{
  frond_synth_leaf_options d, o;
  frond_synth_leaf_defaults(&d);
  ck_assert_int_eq(d.points, 4000);
  ck_assert_double_eq(d.length, 80);
  ck_assert_double_eq(d.width, 45);
  ck_assert_int_eq(d.waves, 7);
  ck_assert_int_eq(d.outliers, 3);
  ck_assert(d.seed == 1);
  frond_index n = 5;
  double *xyz = (double *)&n, *truth = (double *)&n, sigma = 1;
  frond_error err;

#define BAD(field, value, word)                                                               \
  do {                                                                                        \
    o = d;                                                                                    \
    o.field = value;                                                                          \
    frond_error_clear(&err);                                                                  \
    ck_assert_int_eq(frond_synth_leaf(&o, &n, &xyz, &truth, &sigma, &err), FROND_ERR_INVALID); \
    ck_assert_ptr_null(xyz);                                                                  \
    ck_assert_ptr_null(truth);                                                                \
    ck_assert_int_eq(n, 0);                                                                   \
    ck_assert_msg(strstr(err.message, word), "%s = %s: '%s'", #field, #value, err.message);   \
  } while (0)

  BAD(points, 99, "points");
  BAD(points, 10000001, "points");
  BAD(length, 0, "length");
  BAD(length, -5, "length");
  BAD(length, NAN, "length");
  BAD(length, INFINITY, "length");
  BAD(width, 0, "width");
  BAD(width, NAN, "width");
  BAD(fold, NAN, "fold");
  BAD(bend, INFINITY, "bend");
  BAD(wave, -0.01, "wave");
  BAD(wave, 0.6, "wave");
  BAD(waves, -1, "waves");
  BAD(undulation, -1, "undulation");
  BAD(noise, -0.001, "noise");
  BAD(noise, 0.21, "noise");
  BAD(noise, NAN, "noise");
  BAD(outliers, -1, "outliers");
  BAD(petiole, -1, "petiole");
  BAD(tilt, 91, "tilt");
  BAD(tilt, NAN, "tilt");
  /* not a height field over the leaf plane */
  BAD(fold, 2.5, "slope");
  BAD(fold, -2.5, "slope");
  BAD(bend, 0.06, "slope");
  BAD(undulation, 100, "slope");
  /* the roll: a radius >= 0, and not so tight that the blade folds onto
   * itself (the default leaf needs about 8.2 mm) */
  BAD(curl, -1, "curl must be a finite radius >= 0");
  BAD(curl, -1e-300, "curl must be a finite radius >= 0");
  BAD(curl, NAN, "curl must be a finite radius >= 0");
  BAD(curl, INFINITY, "curl must be a finite radius >= 0");
  BAD(curl, 1e-300, "would turn by");
  BAD(curl, 5, "curl 5 mm rolls too tight: the margin");
  BAD(curl, 8, "would turn by");
  d.width = 10; /* a narrow blade turns little, but its ends rise 3.2 mm with the bend */
  BAD(curl, 3, "curl 3 mm rolls too tight: the leaf rises");
  d.width = 45;
#undef BAD

  /* the area checks as the scan does */
  double area = 1;
  const double bad_curl[5] = {-1, NAN, INFINITY, 5, 1e-300};
  for (int k = 0; k < 5; k++) {
    o = d;
    o.curl = bad_curl[k];
    frond_error_clear(&err);
    ck_assert_int_eq(frond_synth_leaf_area(&o, &area, &err), FROND_ERR_INVALID);
    ck_assert(isnan(area));
    ck_assert_msg(strstr(err.message, "curl"), "'%s'", err.message);
  }
  o = d;
  o.fold = 2.5;
  ck_assert_int_eq(frond_synth_leaf_area(&o, &area, &err), FROND_ERR_INVALID);
  ck_assert(strstr(err.message, "slope"));
  o.fold = NAN;
  ck_assert_int_eq(frond_synth_leaf_area(&o, &area, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_synth_leaf_area(NULL, &area, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_synth_leaf_area(&d, NULL, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond__synth_leaf_area_refined(&d, 0, &area, &err), FROND_ERR_INVALID);
  o = d;
  o.curl = 9; /* just loose enough */
  ck_assert_int_eq(frond_synth_leaf_area(&o, &area, NULL), FROND_OK);
  ck_assert(area > 0);

  /* the edges of the ranges are fine */
  o = d;
  o.points = 100;
  o.noise = 0.2;
  o.wave = 0.5;
  o.waves = 0;
  o.outliers = 0;
  o.tilt = -90;
  o.fold = -0.3;
  o.bend = -0.01;
  ck_assert_int_eq(frond_synth_leaf(&o, &n, &xyz, &truth, &sigma, NULL), FROND_OK);
  ck_assert_int_eq(n, 100);
  free(xyz);
  free(truth);

  /* NULL arguments */
  ck_assert_int_eq(frond_synth_leaf(NULL, &n, &xyz, &truth, &sigma, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_synth_leaf(&d, NULL, &xyz, &truth, &sigma, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_synth_leaf(&d, &n, NULL, &truth, &sigma, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_synth_leaf(&d, &n, &xyz, NULL, &sigma, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_synth_leaf(&d, &n, &xyz, &truth, NULL, &err), FROND_ERR_INVALID);
  frond_synth_leaf_defaults(NULL);
}
END_TEST

static Suite *suite(void)
{
  Suite *s = suite_create("synth");
  TCase *t = tcase_create("synth");
  tcase_set_timeout(t, 120);
  tcase_add_test(t, determinism);
  tcase_add_test(t, counts);
  tcase_add_test(t, plain_leaf_is_flat_and_tilted);
  tcase_add_test(t, truth_is_the_documented_surface);
  tcase_add_test(t, petiole_surface);
  tcase_add_test(t, noise_level);
  tcase_add_test(t, outliers_are_far);
  tcase_add_test(t, motion_is_rigid);
  tcase_add_test(t, roll_is_the_documented_map);
  tcase_add_test(t, roll_of_a_flat_leaf_is_an_isometry);
  tcase_add_test(t, strong_roll_turns_the_margins_over);
  tcase_add_test(t, huge_curl_is_no_roll);
  tcase_add_test(t, flat_area_is_the_outline_area);
  tcase_add_test(t, area_is_the_surface_area);
  tcase_add_test(t, area_converges);
  tcase_add_test(t, option_errors);
  suite_add_tcase(s, t);
  return s;
}

int main(void) { return test_run_suite(suite()); }
