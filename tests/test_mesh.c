/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Check suite for the triangulation module: exact predicates, incremental
 * and Qhull Delaunay triangulations, caller meshes, point location.
 *
 * The predicates are compared against an independent exact evaluation: the
 * coordinates (doubles, hence dyadic rationals) are scaled to integers and
 * the determinants evaluated in 1280-bit two's-complement integers, so that
 * a wrong expansion stage cannot hide behind a second copy of itself. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "frond/mesh.h"
#include "frond/points.h"
#include "testutil.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif


/* ---- exact reference arithmetic --------------------------------------------- */

#define BIG_LIMBS 40
typedef struct big {
  uint32_t w[BIG_LIMBS]; /* two's complement, least significant limb first */
} big;

static void big_neg(big *a)
{
  uint64_t carry = 1;
  for (int i = 0; i < BIG_LIMBS; i++) {
    uint64_t s = (uint64_t)(uint32_t)~a->w[i] + carry;
    a->w[i] = (uint32_t)s;
    carry = s >> 32;
  }
}

/* v * 2^shift, which must be an integer of magnitude below 2^1200. */
static big big_from(double v, int shift)
{
  big r;
  memset(&r, 0, sizeof r);
  double a = ldexp(fabs(v), shift);
  REQUIRE(a == floor(a));
  for (int i = 0; i < BIG_LIMBS && a > 0; i++) {
    double limb = fmod(a, 4294967296.0);
    r.w[i] = (uint32_t)limb;
    a = (a - limb) / 4294967296.0;
  }
  if (v < 0) big_neg(&r);
  return r;
}

static big big_add(big a, big b)
{
  uint64_t carry = 0;
  for (int i = 0; i < BIG_LIMBS; i++) {
    uint64_t s = (uint64_t)a.w[i] + b.w[i] + carry;
    a.w[i] = (uint32_t)s;
    carry = s >> 32;
  }
  return a;
}

static big big_sub(big a, big b)
{
  big_neg(&b);
  return big_add(a, b);
}

/* a * b modulo 2^1280: exact for two's complement when the product fits. */
static big big_mul(big a, big b)
{
  big r;
  memset(&r, 0, sizeof r);
  for (int i = 0; i < BIG_LIMBS; i++) {
    uint64_t carry = 0;
    if (!a.w[i]) continue;
    for (int j = 0; i + j < BIG_LIMBS; j++) {
      uint64_t s = (uint64_t)a.w[i] * b.w[j] + r.w[i + j] + carry;
      r.w[i + j] = (uint32_t)s;
      carry = s >> 32;
    }
  }
  return r;
}

static int big_sign(const big *a)
{
  if (a->w[BIG_LIMBS - 1] & 0x80000000u) return -1;
  for (int i = 0; i < BIG_LIMBS; i++)
    if (a->w[i]) return 1;
  return 0;
}

/* The shift that makes every coordinate an integer. */
static int common_shift(const double *v, int n)
{
  int s = 0;
  for (int i = 0; i < n; i++) {
    if (v[i] == 0) continue;
    int e;
    double f = frexp(fabs(v[i]), &e);
    uint64_t m = (uint64_t)ldexp(f, 53);
    int low = e - 53;
    while (!(m & 1)) {
      m >>= 1;
      low++;
    }
    if (-low > s) s = -low;
  }
  return s;
}

static int sign_of(double x) { return (x > 0) - (x < 0); }

static int exact_orient(const double *a, const double *b, const double *c)
{
  double v[6] = {a[0], a[1], b[0], b[1], c[0], c[1]};
  int s = common_shift(v, 6);
  big ax = big_from(a[0], s), ay = big_from(a[1], s), bx = big_from(b[0], s);
  big by = big_from(b[1], s), cx = big_from(c[0], s), cy = big_from(c[1], s);
  big det = big_sub(big_mul(big_sub(ax, cx), big_sub(by, cy)),
                    big_mul(big_sub(ay, cy), big_sub(bx, cx)));
  return big_sign(&det);
}

static int exact_incircle(const double *a, const double *b, const double *c, const double *d)
{
  double v[8] = {a[0], a[1], b[0], b[1], c[0], c[1], d[0], d[1]};
  int s = common_shift(v, 8);
  big dx = big_from(d[0], s), dy = big_from(d[1], s);
  big ax = big_sub(big_from(a[0], s), dx), ay = big_sub(big_from(a[1], s), dy);
  big bx = big_sub(big_from(b[0], s), dx), by = big_sub(big_from(b[1], s), dy);
  big cx = big_sub(big_from(c[0], s), dx), cy = big_sub(big_from(c[1], s), dy);
  big al = big_add(big_mul(ax, ax), big_mul(ay, ay));
  big bl = big_add(big_mul(bx, bx), big_mul(by, by));
  big cl = big_add(big_mul(cx, cx), big_mul(cy, cy));
  big det = big_add(big_add(big_mul(al, big_sub(big_mul(bx, cy), big_mul(cx, by))),
                            big_mul(bl, big_sub(big_mul(cx, ay), big_mul(ax, cy)))),
                    big_mul(cl, big_sub(big_mul(ax, by), big_mul(bx, ay))));
  return big_sign(&det);
}

/* ---- helpers ---------------------------------------------------------------------- */

static frond_index count_hull_edges(const frond_mesh *m)
{
  const frond_index *nb = frond_mesh_neighbors(m);
  frond_index h = 0;
  for (frond_index i = 0; i < 3 * frond_mesh_ntriangles(m); i++) h += nb[i] < 0;
  return h;
}

/* Validate structure and the Delaunay property, and Euler's count: a
 * triangulation of n sites with h on the hull boundary has 2n - 2 - h triangles. */
static void check_delaunay(const frond_mesh *m, frond_index n)
{
  frond_error err;
  frond_status st = frond_mesh_validate(m, 1, &err);
  ck_assert_msg(st == FROND_OK, "validate: %s", err.message);
  frond_index h = count_hull_edges(m);
  ck_assert_int_eq(frond_mesh_npoints(m), n);
  ck_assert_int_eq(frond_mesh_ntriangles(m), 2 * n - 2 - h);
}

static frond_mesh *delaunay_ok(frond_index n, const double *xy, frond_delaunay_method method)
{
  frond_mesh *m = NULL;
  frond_error err;
  frond_status st = frond_mesh_delaunay(&m, n, xy, method, &err);
  ck_assert_msg(st == FROND_OK, "delaunay(%lld): %s", (long long)n, err.message);
  ck_assert_ptr_nonnull(m);
  return m;
}

static int cmp_triple(const void *pa, const void *pb)
{
  const frond_index *a = pa, *b = pb;
  for (int k = 0; k < 3; k++)
    if (a[k] != b[k]) return a[k] < b[k] ? -1 : 1;
  return 0;
}

/* The triangles as sorted vertex triples, sorted: a canonical form. */
static frond_index *canonical_triangles(const frond_mesh *m)
{
  frond_index nt = frond_mesh_ntriangles(m);
  frond_index *t = malloc(sizeof *t * 3 * (size_t)nt);
  memcpy(t, frond_mesh_triangles(m), sizeof *t * 3 * (size_t)nt);
  /* min, max and the rest, not a swap loop: clang 14 -march=native
   * (AVX-512) miscompiles the three-element bubble sort */
  for (frond_index i = 0; i < nt; i++) {
    frond_index *v = t + 3 * i, a = v[0], b = v[1], c = v[2];
    frond_index lo = a < b ? (a < c ? a : c) : (b < c ? b : c);
    frond_index hi = a > b ? (a > c ? a : c) : (b > c ? b : c);
    v[0] = lo;
    v[1] = a + b + c - lo - hi;
    v[2] = hi;
  }
  qsort(t, (size_t)nt, 3 * sizeof *t, cmp_triple);
  return t;
}

static int tri_contains(const frond_mesh *m, frond_index t, const double *q)
{
  const frond_index *v = frond_mesh_triangles(m) + 3 * t;
  const double *xy = frond_mesh_xy(m);
  return frond_orient2d(xy + 2 * v[0], xy + 2 * v[1], q) >= 0 &&
         frond_orient2d(xy + 2 * v[1], xy + 2 * v[2], q) >= 0 &&
         frond_orient2d(xy + 2 * v[2], xy + 2 * v[0], q) >= 0;
}

/* A located answer is right: t holds q by the exact predicates and the
 * barycentric coordinates are nonnegative, sum to one and give back q; -1
 * only when no triangle holds q (by scanning them all). */
static void check_located(const frond_mesh *m, const double *q, frond_index t, const double *bary)
{
  if (t < 0) {
    for (frond_index u = 0; u < frond_mesh_ntriangles(m); u++)
      if (tri_contains(m, u, q))
        ck_abort_msg("(%.17g, %.17g) reported outside but in %lld", q[0], q[1], (long long)u);
    if (bary) REQUIRE(isnan(bary[0]) && isnan(bary[1]) && isnan(bary[2]));
    return;
  }
  REQUIRE(t < frond_mesh_ntriangles(m));
  if (!tri_contains(m, t, q))
    ck_abort_msg("(%.17g, %.17g) not in triangle %lld", q[0], q[1], (long long)t);
  if (!bary) return;
  const frond_index *v = frond_mesh_triangles(m) + 3 * t;
  const double *xy = frond_mesh_xy(m);
  double sum = 0, x = 0, y = 0;
  for (int k = 0; k < 3; k++) {
    REQUIRE(bary[k] >= -1e-12);
    sum += bary[k];
    x += bary[k] * xy[2 * v[k]];
    y += bary[k] * xy[2 * v[k] + 1];
  }
  REQUIRE(fabs(sum - 1.0) <= 1e-12);
  REQUIRE(fabs(x - q[0]) <= 1e-9 && fabs(y - q[1]) <= 1e-9);
}

/* ---- predicates ------------------------------------------------------------------- */

/* Kettner et al.'s classic: p scanned ulp by ulp around (0.5, 0.5) against
 * q = (12, 12), r = (24, 24); naive floating point gets a third of these wrong. */
START_TEST(test_orient2d_ulp_scan)
{
  const double u = ldexp(1.0, -53);
  double q[2] = {12, 12}, r[2] = {24, 24};
  int zeros = 0, pos = 0, neg = 0;
  for (int i = 0; i < 256; i++)
    for (int j = 0; j < 256; j++) {
      double p[2] = {0.5 + i * u, 0.5 + j * u};
      int want = exact_orient(p, q, r);
      REQUIRE_EQ(sign_of(frond_orient2d(p, q, r)), want);
      REQUIRE_EQ(sign_of(frond_orient2d(q, r, p)), want);
      REQUIRE_EQ(sign_of(frond_orient2d(r, q, p)), -want);
      zeros += want == 0;
      pos += want > 0;
      neg += want < 0;
    }
  ck_assert_int_eq(zeros, 256); /* the diagonal i == j */
  ck_assert_int_gt(pos, 0);
  ck_assert_int_gt(neg, 0);
}
END_TEST

/* Points on a random line, rounded and nudged by a few ulps. */
START_TEST(test_orient2d_near_line)
{
  unsigned long long s = 7;
  for (int trial = 0; trial < 20000; trial++) {
    double a[2] = {test_uniform(&s), test_uniform(&s)};
    double b[2] = {a[0] + 10 * test_uniform(&s), a[1] + 10 * test_uniform(&s)};
    double t = test_uniform(&s) * 3 - 1;
    double c[2] = {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])};
    int dx = (int)(test_uniform(&s) * 5) - 2, dy = (int)(test_uniform(&s) * 5) - 2;
    for (int k = 0; k < abs(dx); k++) c[0] = nextafter(c[0], dx > 0 ? INFINITY : -INFINITY);
    for (int k = 0; k < abs(dy); k++) c[1] = nextafter(c[1], dy > 0 ? INFINITY : -INFINITY);
    int want = exact_orient(a, b, c);
    REQUIRE_EQ(sign_of(frond_orient2d(a, b, c)), want);
    REQUIRE_EQ(sign_of(frond_orient2d(b, c, a)), want);
    REQUIRE_EQ(sign_of(frond_orient2d(b, a, c)), -want);
  }
  /* exactly collinear, though no difference is exact */
  double a[2] = {0.1, 0.1}, b[2] = {0.2, 0.2}, c[2] = {0.3, 0.3};
  ck_assert(frond_orient2d(a, b, c) == 0);
}
END_TEST

/* Integer points on one circle give exactly 0, and a unit nudge the right sign,
 * even where the terms (~2^100) swamp double precision. */
START_TEST(test_incircle_cocircular_integer)
{
  const double c0 = 33554467.0, c1 = 47185939.0, k = 1048576.0; /* centre ~2^25, radius 5 * 2^20 */
  const int tri[8][2] = {{3, 4}, {4, 3}, {5, 0}, {0, 5}, {-3, 4}, {-4, -3}, {0, -5}, {3, -4}};
  double p[8][2];
  for (int i = 0; i < 8; i++) {
    p[i][0] = c0 + tri[i][0] * k;
    p[i][1] = c1 + tri[i][1] * k;
  }
  for (int a = 0; a < 8; a++)
    for (int b = 0; b < 8; b++)
      for (int c = 0; c < 8; c++)
        for (int d = 0; d < 8; d++) {
          if (a == b || b == c || a == c) continue;
          REQUIRE(frond_incircle(p[a], p[b], p[c], p[d]) == 0);
          for (int e = 0; e < 4; e++) {
            double q[2] = {p[d][0] + (e == 0) - (e == 1), p[d][1] + (e == 2) - (e == 3)};
            REQUIRE_EQ(sign_of(frond_incircle(p[a], p[b], p[c], q)),
                             exact_incircle(p[a], p[b], p[c], q));
          }
        }
  /* inside and outside, counter-clockwise a b c */
  double in[2] = {c0, c1}, out[2] = {c0 + 6 * k, c1};
  ck_assert(frond_incircle(p[2], p[3], p[5], in) > 0);
  ck_assert(frond_incircle(p[2], p[3], p[5], out) < 0);
  ck_assert(frond_incircle(p[3], p[2], p[5], in) < 0);
}
END_TEST

/* d scanned ulp by ulp around a point of the circle through a, b, c, with
 * the circle moved off the origin so that every difference rounds: the
 * roundoff-tail stages (C, D) decide. */
START_TEST(test_incircle_ulp_scan)
{
  const double ox[3] = {0.0, 3.3, -1234.567}, oy[3] = {0.0, 7.1, 0.001};
  for (int o = 0; o < 3; o++) {
    double a[2] = {ox[o] + 1, oy[o]}, b[2] = {ox[o], oy[o] + 1}, c[2] = {ox[o] - 1, oy[o]};
    double d0[2] = {ox[o] + 0.6, oy[o] - 0.8};
    int inside = 0, outside = 0;
    for (int i = -12; i <= 12; i++)
      for (int j = -12; j <= 12; j++) {
        double d[2] = {d0[0], d0[1]};
        for (int k = 0; k < abs(i); k++) d[0] = nextafter(d[0], i > 0 ? INFINITY : -INFINITY);
        for (int k = 0; k < abs(j); k++) d[1] = nextafter(d[1], j > 0 ? INFINITY : -INFINITY);
        int want = exact_incircle(a, b, c, d);
        REQUIRE_EQ(sign_of(frond_incircle(a, b, c, d)), want);
        REQUIRE_EQ(sign_of(frond_incircle(b, c, a, d)), want);
        REQUIRE_EQ(sign_of(frond_incircle(b, a, c, d)), -want);
        inside += want > 0;
        outside += want < 0;
      }
    /* the scan straddles the circle */
    ck_assert_int_gt(inside, 0);
    ck_assert_int_gt(outside, 0);
  }
}
END_TEST

/* Random points on a coarse grid of awkward doubles: many exact degeneracies. */
START_TEST(test_predicates_random_degenerate)
{
  unsigned long long s = 11;
  const double base = 0.1, step = 1.0 / 3;
  int zeros_o = 0, zeros_i = 0;
  for (int trial = 0; trial < 30000; trial++) {
    double p[4][2];
    for (int k = 0; k < 4; k++) {
      p[k][0] = base + step * (int)(test_uniform(&s) * 5);
      p[k][1] = base + step * (int)(test_uniform(&s) * 5);
    }
    int wo = exact_orient(p[0], p[1], p[2]);
    REQUIRE_EQ(sign_of(frond_orient2d(p[0], p[1], p[2])), wo);
    int wi = exact_incircle(p[0], p[1], p[2], p[3]);
    REQUIRE_EQ(sign_of(frond_incircle(p[0], p[1], p[2], p[3])), wi);
    zeros_o += wo == 0;
    zeros_i += wi == 0;
  }
  ck_assert_int_gt(zeros_o, 1000);
  ck_assert_int_gt(zeros_i, 1000);
}
END_TEST

/* ---- incremental Delaunay ------------------------------------------------------------ */

START_TEST(test_delaunay_random)
{
  const frond_index sizes[] = {3, 4, 10, 1000, 20000};
  for (int i = 0; i < 5; i++) {
    frond_index n = sizes[i];
    double *xy = test_random_sites(n, 100 + (unsigned)i);
    frond_mesh *m = delaunay_ok(n, xy, FROND_DELAUNAY_INCREMENTAL);
    check_delaunay(m, n);
    /* the sites are copied, not kept */
    ck_assert(frond_mesh_xy(m) != xy);
    ck_assert(memcmp(frond_mesh_xy(m), xy, sizeof *xy * 2 * (size_t)n) == 0);
    frond_mesh_destroy(&m);
    ck_assert_ptr_null(m);
    free(xy);
  }
}
END_TEST

START_TEST(test_delaunay_matches_qhull)
{
  const frond_index sizes[] = {500, 20000};
  for (int i = 0; i < 2; i++) {
    frond_index n = sizes[i];
    double *xy = test_random_sites(n, 7 + (unsigned)i);
    frond_mesh *a = delaunay_ok(n, xy, FROND_DELAUNAY_INCREMENTAL), *b = NULL;
    check_delaunay(a, n);
    frond_error err;
    frond_status st = frond_mesh_delaunay(&b, n, xy, FROND_DELAUNAY_QHULL, &err);
#ifdef FROND_HAVE_QHULL
    ck_assert_msg(st == FROND_OK, "qhull: %s", err.message);
    check_delaunay(b, n);
    ck_assert_int_eq(frond_mesh_ntriangles(a), frond_mesh_ntriangles(b));
    frond_index *ta = canonical_triangles(a), *tb = canonical_triangles(b);
    ck_assert(memcmp(ta, tb, sizeof *ta * 3 * (size_t)frond_mesh_ntriangles(a)) == 0);
    free(ta);
    free(tb);
#else
    ck_assert_int_eq(st, FROND_ERR_UNSUPPORTED);
    ck_assert_ptr_null(b);
#endif
    frond_mesh_destroy(&a);
    frond_mesh_destroy(&b);
    free(xy);
  }
}
END_TEST

/* Nearly collinear and nearly coincident sites: exact predicates triangulate
 * them; Qhull may give up within its precision, and then says why. */
START_TEST(test_delaunay_near_degenerate)
{
  double line[100], pair[8] = {0, 0, 1, 0, 0, 1, 1e-17, 0};
  for (int i = 0; i < 50; i++) {
    line[2 * i] = i;
    line[2 * i + 1] = 2.0 * i + 1;
  }
  line[2 * 25 + 1] += 1e-13;
  const double *sets[2] = {line, pair};
  const frond_index sizes[2] = {50, 4};
  for (int k = 0; k < 2; k++) {
    frond_mesh *m = delaunay_ok(sizes[k], sets[k], FROND_DELAUNAY_INCREMENTAL);
    check_delaunay(m, sizes[k]);
    frond_mesh_destroy(&m);
    frond_error err;
    frond_status st = frond_mesh_delaunay(&m, sizes[k], sets[k], FROND_DELAUNAY_QHULL, &err);
    if (st == FROND_OK) {
      check_delaunay(m, sizes[k]);
      frond_mesh_destroy(&m);
    } else if (st != FROND_ERR_UNSUPPORTED) {
      ck_assert_int_eq(st, FROND_ERR_INVALID);
      ck_assert_msg(strstr(err.message, "Qhull"), "message: %s", err.message);
      ck_assert_ptr_null(m);
    }
  }
}
END_TEST

/* k x k integer lattices: every unit square is cocircular. */
START_TEST(test_delaunay_lattice)
{
  const int sizes[] = {2, 3, 50, 100};
  for (int s = 0; s < 4; s++) {
    int k = sizes[s];
    frond_index n = (frond_index)k * k;
    double *xy = malloc(sizeof *xy * 2 * (size_t)n);
    for (int i = 0; i < k; i++)
      for (int j = 0; j < k; j++) {
        xy[2 * (i * k + j)] = j;
        xy[2 * (i * k + j) + 1] = i;
      }
    frond_mesh *m = delaunay_ok(n, xy, FROND_DELAUNAY_INCREMENTAL);
    check_delaunay(m, n);
    /* every boundary point stays a hull vertex: 4 (k - 1) hull edges, and
     * all triangles are half squares */
    ck_assert_int_eq(count_hull_edges(m), 4 * (k - 1));
    ck_assert_int_eq(frond_mesh_ntriangles(m), 2 * (frond_index)(k - 1) * (k - 1));
    frond_mesh_destroy(&m);
    /* the same lattice scaled by an awkward factor and shifted: rounded, no
     * longer exactly cocircular, still valid */
    for (frond_index i = 0; i < 2 * n; i++) xy[i] = xy[i] * 0.1 + 0.37;
    m = delaunay_ok(n, xy, FROND_DELAUNAY_INCREMENTAL);
    check_delaunay(m, n);
    frond_mesh_destroy(&m);
    free(xy);
  }
}
END_TEST

/* All lattice points on x^2 + y^2 = 1105^2 (exactly cocircular, 108 of them),
 * then 2000 rounded points of a circle. */
START_TEST(test_delaunay_circle)
{
  const long r = 1105;
  double *xy = malloc(sizeof *xy * 2 * 4 * 1106);
  frond_index n = 0;
  for (long x = -r; x <= r; x++) {
    long y2 = r * r - x * x, y = (long)floor(sqrt((double)y2) + 0.5);
    if (y * y != y2) continue;
    xy[2 * n] = (double)x;
    xy[2 * n++ + 1] = (double)y;
    if (y != 0) {
      xy[2 * n] = (double)x;
      xy[2 * n++ + 1] = (double)-y;
    }
  }
  ck_assert_int_eq(n, 108);
  frond_mesh *m = delaunay_ok(n, xy, FROND_DELAUNAY_INCREMENTAL);
  check_delaunay(m, n);
  ck_assert_int_eq(count_hull_edges(m), n);
  ck_assert_int_eq(frond_mesh_ntriangles(m), n - 2);
  frond_mesh_destroy(&m);
  free(xy);

  n = 2000;
  xy = malloc(sizeof *xy * 2 * (size_t)n);
  for (frond_index i = 0; i < n; i++) {
    double t = 2 * M_PI * (double)i / (double)n;
    xy[2 * i] = 0.5 + 0.5 * cos(t);
    xy[2 * i + 1] = 0.5 + 0.5 * sin(t);
  }
  m = delaunay_ok(n, xy, FROND_DELAUNAY_INCREMENTAL);
  check_delaunay(m, n);
  frond_mesh_destroy(&m);
  /* and the centre, inside every circumcircle: one huge cavity */
  xy[0] = xy[1] = 0.5;
  m = delaunay_ok(n, xy, FROND_DELAUNAY_INCREMENTAL);
  check_delaunay(m, n);
  frond_mesh_destroy(&m);
  free(xy);
}
END_TEST

/* Sites on the boundary of a square (collinear runs on the hull) plus
 * random interior sites: the runs stay hull vertices, no zero-area triangle. */
START_TEST(test_delaunay_collinear_hull)
{
  const int side = 64;
  frond_index nin = 3000, n = 4 * side + nin;
  double *xy = test_random_sites(n, 5);
  for (int i = 0; i < side; i++) {
    double t = (double)i / side;
    double pts[4][2] = {{t, 0}, {1, t}, {1 - t, 1}, {0, 1 - t}};
    for (int e = 0; e < 4; e++) {
      xy[2 * (4 * i + e)] = pts[e][0];
      xy[2 * (4 * i + e) + 1] = pts[e][1];
    }
  }
  for (frond_index i = 4 * side; i < n; i++) {
    xy[2 * i] = 0.001 + 0.998 * xy[2 * i];
    xy[2 * i + 1] = 0.001 + 0.998 * xy[2 * i + 1];
  }
  frond_mesh *m = delaunay_ok(n, xy, FROND_DELAUNAY_INCREMENTAL);
  check_delaunay(m, n);
  ck_assert_int_eq(count_hull_edges(m), 4 * side);
  frond_mesh_destroy(&m);
  /* and a run of sites on one line with a single site off it */
  frond_index k = 200;
  double *line = malloc(sizeof *line * 2 * (size_t)(k + 1));
  for (frond_index i = 0; i < k; i++) {
    line[2 * i] = (double)((i * 37) % k);
    line[2 * i + 1] = 2 * line[2 * i] + 1;
  }
  line[2 * k] = 3;
  line[2 * k + 1] = -5;
  m = delaunay_ok(k + 1, line, FROND_DELAUNAY_INCREMENTAL);
  check_delaunay(m, k + 1);
  ck_assert_int_eq(frond_mesh_ntriangles(m), k - 1);
  frond_mesh_destroy(&m);
  free(line);
  free(xy);
}
END_TEST

/* Tight clusters far apart (ties in the insertion order's grid). */
START_TEST(test_delaunay_clusters)
{
  frond_index n = 6000;
  double *xy = test_random_sites(n, 21);
  for (frond_index i = 0; i < n; i++) {
    double cx = (double)(i % 3), cy = (double)(i % 2) * 1e6;
    double scale = i % 3 == 0 ? 1e-9 : i % 3 == 1 ? 1e-3 : 1;
    xy[2 * i] = cx + scale * xy[2 * i];
    xy[2 * i + 1] = cy + scale * xy[2 * i + 1];
  }
  frond_mesh *m = delaunay_ok(n, xy, FROND_DELAUNAY_INCREMENTAL);
  check_delaunay(m, n);
  frond_mesh_destroy(&m);
  free(xy);
}
END_TEST

START_TEST(test_delaunay_collinear_error)
{
  double xy[40];
  for (int i = 0; i < 20; i++) {
    xy[2 * i] = 0.25 * ((i * 7) % 20);
    xy[2 * i + 1] = -0.5 * xy[2 * i] + 3;
  }
  for (int method = 0; method < 2; method++) {
    frond_mesh *m = (frond_mesh *)&m; /* set to NULL on failure */
    frond_error err;
    frond_status st = frond_mesh_delaunay(&m, 20, xy, (frond_delaunay_method)method, &err);
    ck_assert_ptr_null(m);
    if (method == 1 && st == FROND_ERR_UNSUPPORTED) continue;
    ck_assert_int_eq(st, FROND_ERR_INVALID);
    ck_assert_msg(strstr(err.message, "collinear"), "message: %s", err.message);
  }
  /* collinear with a repeated site: the duplicate is the first thing wrong */
  xy[2 * 5] = xy[2 * 9];
  xy[2 * 5 + 1] = xy[2 * 9 + 1];
  frond_mesh *m;
  frond_error err;
  ck_assert_int_eq(frond_mesh_delaunay(&m, 20, xy, FROND_DELAUNAY_INCREMENTAL, &err),
                   FROND_ERR_DUPLICATE);
  ck_assert_msg(strstr(err.message, "5") && strstr(err.message, "9"), "message: %s", err.message);
}
END_TEST

START_TEST(test_delaunay_duplicates)
{
  frond_index n = 1000;
  double *xy = test_random_sites(n, 3);
  xy[2 * 500] = xy[2 * 17];
  xy[2 * 500 + 1] = xy[2 * 17 + 1];
  for (int method = 0; method < 2; method++) {
    frond_mesh *m = NULL;
    frond_error err;
    frond_status st = frond_mesh_delaunay(&m, n, xy, (frond_delaunay_method)method, &err);
    ck_assert_ptr_null(m);
    if (method == 1 && st == FROND_ERR_UNSUPPORTED) continue;
    ck_assert_int_eq(st, FROND_ERR_DUPLICATE);
    ck_assert_msg(strstr(err.message, "sites 17 and 500"), "message: %s", err.message);
  }
  /* -0.0 and 0.0 are one point; three coincident sites */
  double z[8] = {0.0, 1.0, -0.0, 1.0, 1, 0, 0.5, 0.5};
  frond_mesh *m = NULL;
  frond_error err;
  ck_assert_int_eq(frond_mesh_delaunay(&m, 4, z, FROND_DELAUNAY_INCREMENTAL, &err),
                   FROND_ERR_DUPLICATE);
  double same[6] = {2, 2, 2, 2, 2, 2};
  ck_assert_int_eq(frond_mesh_delaunay(&m, 3, same, FROND_DELAUNAY_INCREMENTAL, &err),
                   FROND_ERR_DUPLICATE);
  free(xy);
}
END_TEST

START_TEST(test_delaunay_bad_arguments)
{
  double xy[8] = {0, 0, 1, 0, 0, 1, 1, 1};
  frond_mesh *m = NULL;
  frond_error err;
  ck_assert_int_eq(frond_mesh_delaunay(&m, 2, xy, FROND_DELAUNAY_INCREMENTAL, &err),
                   FROND_ERR_TOO_FEW);
  ck_assert_int_eq(frond_mesh_delaunay(&m, 0, NULL, FROND_DELAUNAY_INCREMENTAL, &err),
                   FROND_ERR_TOO_FEW);
  ck_assert_int_eq(frond_mesh_delaunay(NULL, 4, xy, FROND_DELAUNAY_INCREMENTAL, &err),
                   FROND_ERR_INVALID);
  ck_assert_int_eq(frond_mesh_delaunay(&m, 4, NULL, FROND_DELAUNAY_INCREMENTAL, NULL),
                   FROND_ERR_INVALID);
  ck_assert_int_eq(frond_mesh_delaunay(&m, 4, xy, (frond_delaunay_method)7, &err),
                   FROND_ERR_INVALID);
  xy[3] = NAN;
  ck_assert_int_eq(frond_mesh_delaunay(&m, 4, xy, FROND_DELAUNAY_INCREMENTAL, &err),
                   FROND_ERR_INVALID);
  ck_assert_msg(strstr(err.message, "site 1"), "message: %s", err.message);
  xy[3] = 1e301; /* a difference could overflow */
  ck_assert_int_eq(frond_mesh_delaunay(&m, 4, xy, FROND_DELAUNAY_INCREMENTAL, &err),
                   FROND_ERR_INVALID);
  ck_assert_ptr_null(m);
  ck_assert_msg(strstr(err.message, "1e300"), "message: %s", err.message);
  xy[3] = 1e200; /* far from the others, but every predicate keeps its sign */
  ck_assert_int_eq(frond_mesh_delaunay(&m, 4, xy, FROND_DELAUNAY_INCREMENTAL, &err), FROND_OK);
  ck_assert_int_eq(frond_mesh_validate(m, 1, NULL), FROND_OK);
  frond_mesh_destroy(&m);
  /* accessors and destroy are NULL-safe */
  ck_assert_int_eq(frond_mesh_npoints(NULL), 0);
  ck_assert_int_eq(frond_mesh_ntriangles(NULL), 0);
  ck_assert_ptr_null(frond_mesh_triangles(NULL));
  frond_mesh_destroy(NULL);
  frond_mesh_destroy(&m);
  ck_assert_int_eq(frond_mesh_validate(NULL, 0, &err), FROND_ERR_INVALID);
}
END_TEST

/* ---- caller meshes --------------------------------------------------------------- */

/*  3---2
 *  | / |      sites 0..3 of the unit square; triangle 1 given clockwise
 *  0---1 */
START_TEST(test_from_triangles_orientation)
{
  const double xy[8] = {0, 0, 1, 0, 1, 1, 0, 1};
  const frond_index tri[6] = {0, 1, 2, 0, 2, 3};
  const frond_index cw[6] = {0, 1, 2, 3, 2, 0};
  for (int variant = 0; variant < 2; variant++) {
    frond_mesh *m;
    frond_error err;
    ck_assert_int_eq(frond_mesh_from_triangles(&m, 4, xy, 2, variant ? cw : tri, &err), FROND_OK);
    ck_assert_int_eq(frond_mesh_validate(m, 0, &err), FROND_OK);
    ck_assert_int_eq(frond_mesh_validate(m, 1, &err), FROND_OK); /* cocircular square */
    const frond_index *t = frond_mesh_triangles(m), *nb = frond_mesh_neighbors(m);
    for (int k = 0; k < 2; k++)
      REQUIRE(frond_orient2d(xy + 2 * t[3 * k], xy + 2 * t[3 * k + 1], xy + 2 * t[3 * k + 2]) > 0);
    /* the shared edge 0-2 is opposite vertex 1 in triangle 0 and vertex 3 in triangle 1 */
    for (int k = 0; k < 3; k++) {
      ck_assert_int_eq(nb[k], t[k] == 1 ? 1 : -1);
      ck_assert_int_eq(nb[3 + k], t[3 + k] == 3 ? 0 : -1);
    }
    frond_mesh_destroy(&m);
  }
}
END_TEST

/* A fan and a strip: neighbours found by the mesh equal those found by hand. */
START_TEST(test_from_triangles_neighbors)
{
  frond_index n = 400;
  double *xy = test_random_sites(n, 9);
  frond_mesh *d = delaunay_ok(n, xy, FROND_DELAUNAY_INCREMENTAL);
  frond_index nt = frond_mesh_ntriangles(d);
  /* rebuild from its triangles with every other one reversed */
  frond_index *t = malloc(sizeof *t * 3 * (size_t)nt);
  memcpy(t, frond_mesh_triangles(d), sizeof *t * 3 * (size_t)nt);
  for (frond_index i = 0; i < nt; i += 2) {
    frond_index s = t[3 * i + 1];
    t[3 * i + 1] = t[3 * i + 2];
    t[3 * i + 2] = s;
  }
  frond_mesh *m;
  frond_error err;
  ck_assert_int_eq(frond_mesh_from_triangles(&m, n, xy, nt, t, &err), FROND_OK);
  check_delaunay(m, n);
  const frond_index *a = frond_mesh_triangles(d), *b = frond_mesh_triangles(m);
  const frond_index *na = frond_mesh_neighbors(d), *nbb = frond_mesh_neighbors(m);
  for (frond_index i = 0; i < nt; i++)
    for (int k = 0; k < 3; k++) {
      /* vertex k of d's triangle i sits at some position j of m's */
      int j = b[3 * i] == a[3 * i + k] ? 0 : b[3 * i + 1] == a[3 * i + k] ? 1 : 2;
      REQUIRE_EQ(b[3 * i + j], a[3 * i + k]);
      REQUIRE_EQ(nbb[3 * i + j], na[3 * i + k]);
    }
  frond_mesh_destroy(&m);
  frond_mesh_destroy(&d);
  free(t);
  free(xy);
}
END_TEST

START_TEST(test_from_triangles_errors)
{
  const double xy[10] = {0, 0, 1, 0, 1, 1, 0, 1, 0.5, 0.5};
  frond_mesh *m = NULL;
  frond_error err;
  const frond_index bad_index[3] = {0, 1, 5};
  ck_assert_int_eq(frond_mesh_from_triangles(&m, 5, xy, 1, bad_index, &err), FROND_ERR_INVALID);
  ck_assert_msg(strstr(err.message, "out of range"), "message: %s", err.message);
  const frond_index neg[3] = {0, -1, 2};
  ck_assert_int_eq(frond_mesh_from_triangles(&m, 5, xy, 1, neg, &err), FROND_ERR_INVALID);
  const frond_index repeated[3] = {0, 1, 1};
  ck_assert_int_eq(frond_mesh_from_triangles(&m, 5, xy, 1, repeated, &err), FROND_ERR_INVALID);
  ck_assert_msg(strstr(err.message, "degenerate"), "message: %s", err.message);
  const frond_index flat[3] = {0, 4, 2}; /* on the diagonal */
  ck_assert_int_eq(frond_mesh_from_triangles(&m, 5, xy, 1, flat, &err), FROND_ERR_INVALID);
  ck_assert_msg(strstr(err.message, "degenerate"), "message: %s", err.message);
  /* edge 0-1 in three triangles */
  const frond_index three[9] = {0, 1, 4, 0, 1, 3, 1, 0, 2};
  ck_assert_int_eq(frond_mesh_from_triangles(&m, 5, xy, 3, three, &err), FROND_ERR_INVALID);
  ck_assert_msg(strstr(err.message, "more than two"), "message: %s", err.message);
  /* two triangles on the same side of edge 0-1 */
  const frond_index overlap[6] = {0, 1, 4, 0, 1, 2};
  ck_assert_int_eq(frond_mesh_from_triangles(&m, 5, xy, 2, overlap, &err), FROND_ERR_INVALID);
  ck_assert_msg(strstr(err.message, "overlap"), "message: %s", err.message);
  ck_assert_int_eq(frond_mesh_from_triangles(&m, 5, xy, 0, overlap, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_mesh_from_triangles(NULL, 5, xy, 1, overlap, &err), FROND_ERR_INVALID);
  ck_assert_ptr_null(m);
}
END_TEST

START_TEST(test_validate_detects)
{
  /* a convex quadrilateral, not cocircular, split along the wrong diagonal */
  const double xy[8] = {0, 0, 2, 0, 2.2, 1, 0, 1.3};
  const frond_index good[6] = {0, 1, 3, 1, 2, 3}, bad[6] = {0, 1, 2, 0, 2, 3};
  frond_mesh *m;
  frond_error err;
  ck_assert_int_eq(frond_mesh_from_triangles(&m, 4, xy, 2, bad, &err), FROND_OK);
  ck_assert_int_eq(frond_mesh_validate(m, 0, &err), FROND_OK);
  ck_assert_int_eq(frond_mesh_validate(m, 1, &err), FROND_ERR_INVALID);
  ck_assert_msg(strstr(err.message, "not locally Delaunay"), "message: %s", err.message);
  frond_mesh_destroy(&m);
  ck_assert_int_eq(frond_mesh_from_triangles(&m, 4, xy, 2, good, &err), FROND_OK);
  ck_assert_int_eq(frond_mesh_validate(m, 1, &err), FROND_OK);
  frond_mesh_destroy(&m);
  /* an unused site, and a non-convex boundary, are not Delaunay */
  const double xy5[10] = {0, 0, 2, 0, 2.2, 1, 0, 1.3, 5, 5};
  ck_assert_int_eq(frond_mesh_from_triangles(&m, 5, xy5, 2, good, &err), FROND_OK);
  ck_assert_int_eq(frond_mesh_validate(m, 0, &err), FROND_OK);
  ck_assert_int_eq(frond_mesh_validate(m, 1, &err), FROND_ERR_INVALID);
  ck_assert_msg(strstr(err.message, "site 4"), "message: %s", err.message);
  frond_mesh_destroy(&m);
  const double vee[8] = {0, 0, 2, 0, 1, 0.2, 1, 2}; /* 2 reflex seen from 0-1 */
  const frond_index two[6] = {0, 2, 3, 2, 1, 3};
  ck_assert_int_eq(frond_mesh_from_triangles(&m, 4, vee, 2, two, &err), FROND_OK);
  ck_assert_int_eq(frond_mesh_validate(m, 1, &err), FROND_ERR_INVALID);
  ck_assert_msg(strstr(err.message, "convex"), "message: %s", err.message);
  frond_mesh_destroy(&m);
}
END_TEST

/* ---- point location ------------------------------------------------------------------ */

static frond_locator *locator_ok(const frond_mesh *m)
{
  frond_locator *L = NULL;
  frond_error err;
  ck_assert_msg(frond_locator_create(&L, m, &err) == FROND_OK, "locator: %s", err.message);
  return L;
}

/* 2000 random queries (some outside the hull) against scanning all triangles. */
START_TEST(test_locate_brute_force)
{
  frond_index n = 5000, nq = 2000;
  double *xy = test_random_sites(n, 31);
  frond_mesh *m = delaunay_ok(n, xy, FROND_DELAUNAY_INCREMENTAL);
  frond_locator *L = locator_ok(m);
  unsigned long long s = 99;
  int outside = 0;
  for (frond_index i = 0; i < nq; i++) {
    double q[2] = {-0.05 + 1.1 * test_uniform(&s), -0.05 + 1.1 * test_uniform(&s)}, bary[3];
    frond_index t = frond_locate(L, q[0], q[1], bary);
    check_located(m, q, t, bary);
    outside += t < 0;
    REQUIRE_EQ(frond_locate(L, q[0], q[1], NULL), t);
  }
  ck_assert_int_gt(outside, 50);
  frond_locator_destroy(&L);
  ck_assert_ptr_null(L);
  frond_locator_destroy(&L);
  frond_mesh_destroy(&m);
  free(xy);
}
END_TEST

START_TEST(test_locate_outside)
{
  frond_index n = 3000;
  double *xy = test_random_sites(n, 41);
  frond_mesh *m = delaunay_ok(n, xy, FROND_DELAUNAY_INCREMENTAL);
  frond_locator *L = locator_ok(m);
  const double far[][2] = {{-1, 0.5}, {2, 0.5}, {0.5, -3}, {0.5, 7}, {1e30, -1e30}, {-1e300, 0}};
  for (int i = 0; i < 6; i++) {
    double bary[3];
    ck_assert_int_eq(frond_locate(L, far[i][0], far[i][1], bary), -1);
    ck_assert(isnan(bary[0]));
  }
  ck_assert_int_eq(frond_locate(L, NAN, 0.5, NULL), -1);
  ck_assert_int_eq(frond_locate(L, 0.5, INFINITY, NULL), -1);
  ck_assert_int_eq(frond_locate(NULL, 0.5, 0.5, NULL), -1);
  /* just beyond each hull edge's midpoint, and just inside */
  const frond_index *t = frond_mesh_triangles(m), *nb = frond_mesh_neighbors(m);
  for (frond_index i = 0; i < 3 * frond_mesh_ntriangles(m); i++) {
    if (nb[i] >= 0) continue;
    frond_index tt = i / 3, k = i % 3;
    const double *a = xy + 2 * t[3 * tt + (k + 1) % 3], *b = xy + 2 * t[3 * tt + (k + 2) % 3];
    double ex = b[0] - a[0], ey = b[1] - a[1];
    double q[2] = {0.5 * (a[0] + b[0]) + 1e-9 * ey, 0.5 * (a[1] + b[1]) - 1e-9 * ex};
    double bary[3];
    check_located(m, q, frond_locate(L, q[0], q[1], bary), bary);
    double qi[2] = {0.5 * (a[0] + b[0]) - 1e-9 * ey, 0.5 * (a[1] + b[1]) + 1e-9 * ex};
    frond_index ti = frond_locate(L, qi[0], qi[1], bary);
    REQUIRE(ti >= 0);
    check_located(m, qi, ti, bary);
  }
  frond_locator_destroy(&L);
  frond_mesh_destroy(&m);
  free(xy);
}
END_TEST

/* locate_many in random and in sorted order gives the single-query answers. */
START_TEST(test_locate_many_orders)
{
  frond_index n = 20000, nq = 50000;
  double *xy = test_random_sites(n, 51), *q = test_random_sites(nq, 52);
  frond_mesh *m = delaunay_ok(n, xy, FROND_DELAUNAY_INCREMENTAL);
  frond_locator *L = locator_ok(m);
  frond_index *tri = malloc(sizeof *tri * (size_t)nq);
  double *bary = malloc(sizeof *bary * 3 * (size_t)nq);
  q[2 * 1000] = NAN; /* a non-finite query is outside */
  q[2 * 2001 + 1] = -INFINITY;
  ck_assert_int_eq(frond_locate_many(L, nq, q, tri, bary), FROND_OK);
  ck_assert(tri[1000] == -1 && isnan(bary[3 * 1000]) && tri[2001] == -1);
  q[2 * 1000] = q[2 * 2001 + 1] = 0.5;
  ck_assert_int_eq(frond_locate_many(L, nq, q, tri, bary), FROND_OK);
  for (frond_index i = 0; i < nq; i += 97) check_located(m, q + 2 * i, tri[i], bary + 3 * i);
  for (frond_index i = 0; i < nq; i++) {
    double b[3];
    REQUIRE_EQ(frond_locate(L, q[2 * i], q[2 * i + 1], b), tri[i]);
    for (int k = 0; k < 3; k++)
      REQUIRE(b[k] == bary[3 * i + k] || (tri[i] < 0 && isnan(b[k]) && isnan(bary[3 * i + k])));
  }
  /* sorted by x, then by y within rows: the answers follow the queries */
  double *qs = malloc(sizeof *qs * 2 * (size_t)nq);
  frond_index *ts = malloc(sizeof *ts * (size_t)nq);
  for (frond_index i = 0; i < nq; i++) {
    qs[2 * i] = (double)(i / 250) / 200.0 + 1e-3;
    qs[2 * i + 1] = (double)(i % 250) / 250.0 + 1e-3;
  }
  ck_assert_int_eq(frond_locate_many(L, nq, qs, ts, NULL), FROND_OK);
  for (frond_index i = 0; i < nq; i += 13) check_located(m, qs + 2 * i, ts[i], NULL);
  ck_assert_int_eq(frond_locate_many(L, 0, NULL, NULL, NULL), FROND_OK);
  ck_assert_int_eq(frond_locate_many(NULL, 1, qs, ts, NULL), FROND_ERR_INVALID);
  free(qs);
  free(ts);
  free(tri);
  free(bary);
  frond_locator_destroy(&L);
  frond_mesh_destroy(&m);
  free(xy);
  free(q);
}
END_TEST

/* Every vertex and every edge midpoint is inside (closed triangles). */
START_TEST(test_locate_vertices_edges)
{
  for (int lattice = 0; lattice < 2; lattice++) {
    frond_index n = lattice ? 900 : 2000;
    double *xy = test_random_sites(n, 61);
    if (lattice)
      for (frond_index i = 0; i < n; i++) {
        xy[2 * i] = (double)(i % 30);
        xy[2 * i + 1] = (double)(i / 30);
      }
    frond_mesh *m = delaunay_ok(n, xy, FROND_DELAUNAY_INCREMENTAL);
    frond_locator *L = locator_ok(m);
    for (frond_index v = 0; v < n; v++) {
      double bary[3];
      frond_index t = frond_locate(L, xy[2 * v], xy[2 * v + 1], bary);
      REQUIRE(t >= 0);
      check_located(m, xy + 2 * v, t, bary);
      const frond_index *tv = frond_mesh_triangles(m) + 3 * t;
      for (int k = 0; k < 3; k++)
        if (tv[k] == v) REQUIRE(bary[k] == 1.0);
    }
    const frond_index *tri = frond_mesh_triangles(m);
    for (frond_index i = 0; i < 3 * frond_mesh_ntriangles(m); i++) {
      frond_index t = i / 3, k = i % 3;
      const double *a = xy + 2 * tri[3 * t + (k + 1) % 3], *b = xy + 2 * tri[3 * t + (k + 2) % 3];
      double q[2] = {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])}, bary[3];
      frond_index found = frond_locate(L, q[0], q[1], bary);
      /* a rounded midpoint of a hull edge may fall just outside */
      if (lattice || frond_mesh_neighbors(m)[i] >= 0) REQUIRE(found >= 0);
      check_located(m, q, found, bary);
    }
    frond_locator_destroy(&L);
    frond_mesh_destroy(&m);
    free(xy);
  }
}
END_TEST

/* A caller's mesh with a hole and a notch: leaving through a boundary edge
 * proves nothing there, and the answers still match a full scan. */
START_TEST(test_locate_nonconvex)
{
  const int k = 20;
  frond_index n = (frond_index)(k + 1) * (k + 1);
  double *xy = malloc(sizeof *xy * 2 * (size_t)n);
  for (int i = 0; i <= k; i++)
    for (int j = 0; j <= k; j++) {
      xy[2 * (i * (k + 1) + j)] = j + 0.01 * sin(i * 7.0 + j);
      xy[2 * (i * (k + 1) + j) + 1] = i + 0.01 * cos(i * 3.0 - j);
    }
  frond_index *tri = malloc(sizeof *tri * 6 * (size_t)k * k), nt = 0;
  for (int i = 0; i < k; i++)
    for (int j = 0; j < k; j++) {
      int hole = i >= 6 && i < 12 && j >= 5 && j < 15, notch = j >= 8 && j < 12 && i >= 15;
      if (hole || notch) continue;
      frond_index a = i * (k + 1) + j, b = a + 1, c = a + k + 2, d = a + k + 1;
      frond_index quad[6] = {a, b, c, a, c, d};
      memcpy(tri + 3 * nt, quad, sizeof quad);
      nt += 2;
    }
  frond_mesh *m;
  frond_error err;
  ck_assert_int_eq(frond_mesh_from_triangles(&m, n, xy, nt, tri, &err), FROND_OK);
  ck_assert_int_eq(frond_mesh_validate(m, 0, &err), FROND_OK);
  frond_locator *L = locator_ok(m);
  unsigned long long s = 5;
  int outside = 0;
  for (int i = 0; i < 3000; i++) {
    double q[2] = {-1 + (k + 2) * test_uniform(&s), -1 + (k + 2) * test_uniform(&s)}, bary[3];
    frond_index t = frond_locate(L, q[0], q[1], bary);
    check_located(m, q, t, bary);
    outside += t < 0;
  }
  ck_assert_int_gt(outside, 300);
  double in_hole[2] = {10, 9}, in_notch[2] = {10, 18.5};
  ck_assert_int_eq(frond_locate(L, in_hole[0], in_hole[1], NULL), -1);
  ck_assert_int_eq(frond_locate(L, in_notch[0], in_notch[1], NULL), -1);
  frond_locator_destroy(&L);
  frond_mesh_destroy(&m);
  free(tri);
  free(xy);
}
END_TEST

/* A star: a fan of long triangles around a centre with spikes between them.
 * Non-convex, and the long triangles cross many cells, so the cell lists
 * are built on a coarser grid. */
START_TEST(test_locate_star)
{
  const int K = 1500;
  frond_index n = 2 * K + 1, nt = 2 * K;
  double *xy = malloc(sizeof *xy * 2 * (size_t)n);
  frond_index *tri = malloc(sizeof *tri * 3 * (size_t)nt);
  xy[0] = xy[1] = 0;
  for (int i = 0; i < K; i++) {
    double a = 2 * M_PI * i / K, b = 2 * M_PI * (i + 0.5) / K;
    xy[2 * (1 + i)] = 0.9 * cos(a);
    xy[2 * (1 + i) + 1] = 0.9 * sin(a);
    xy[2 * (1 + K + i)] = cos(b);
    xy[2 * (1 + K + i) + 1] = sin(b);
  }
  for (int i = 0; i < K; i++) {
    frond_index q0 = 1 + i, q1 = 1 + (i + 1) % K, p = 1 + K + i;
    frond_index fan[3] = {0, q0, q1}, spike[3] = {q0, p, q1};
    memcpy(tri + 6 * i, fan, sizeof fan);
    memcpy(tri + 6 * i + 3, spike, sizeof spike);
  }
  frond_mesh *m;
  frond_error err;
  ck_assert_int_eq(frond_mesh_from_triangles(&m, n, xy, nt, tri, &err), FROND_OK);
  frond_locator *L = locator_ok(m);
  unsigned long long s = 17;
  int outside = 0;
  for (int i = 0; i < 2000; i++) {
    double r = 0.85 + 0.2 * test_uniform(&s), t = 2 * M_PI * test_uniform(&s), bary[3];
    if (i % 4 == 0) r = 0.95 * test_uniform(&s);
    double q[2] = {r * cos(t), r * sin(t)};
    frond_index found = frond_locate(L, q[0], q[1], bary);
    check_located(m, q, found, bary);
    outside += found < 0;
  }
  ck_assert_int_gt(outside, 100);
  frond_locator_destroy(&L);
  frond_mesh_destroy(&m);
  free(tri);
  free(xy);
}
END_TEST

START_TEST(test_locator_errors)
{
  frond_locator *L = (frond_locator *)&L;
  frond_error err;
  ck_assert_int_eq(frond_locator_create(&L, NULL, &err), FROND_ERR_INVALID);
  ck_assert_ptr_null(L);
  ck_assert_int_eq(frond_locator_create(NULL, NULL, &err), FROND_ERR_INVALID);
}
END_TEST

START_TEST(test_locate_crack)
{
  /* A caller's mesh of a 4 x 4 lattice whose last triangle has lattice site
   * 10 on its edge from 6 to 14 (the fuzzer's find, fuzz_triangles): the
   * boundary runs 14 -> 6 -> 10, straight but back on itself, a crack that
   * the convexity test once took for a straight boundary, so that a walk
   * stopped at the crack said "outside" for points inside the mesh. */
  double xy[32];
  for (int i = 0; i < 16; i++) xy[2 * i] = i % 4, xy[2 * i + 1] = i / 4;
  const frond_index tri[] = {0, 1, 5, 0, 5, 4, 1, 2, 6,  1, 6,  5, 2, 3, 7,  2, 7,  6,
                             4, 5, 9, 4, 9, 8, 5, 6, 10, 5, 10, 9, 6, 7, 11, 6, 11, 14};
  frond_index nt = (frond_index)(sizeof tri / sizeof tri[0] / 3);
  frond_mesh *m = NULL;
  frond_error err;
  ck_assert_int_eq(frond_mesh_from_triangles(&m, 16, xy, nt, tri, &err), FROND_OK);
  frond_locator *L = locator_ok(m);
  const frond_index *mt = frond_mesh_triangles(m);
  for (frond_index t = 0; t < nt; t++) {
    const frond_index *v = mt + 3 * t;
    double q[2] = {(xy[2 * v[0]] + xy[2 * v[1]] + xy[2 * v[2]]) / 3,
                   (xy[2 * v[0] + 1] + xy[2 * v[1] + 1] + xy[2 * v[2] + 1]) / 3}, bary[3];
    frond_index found = frond_locate(L, q[0], q[1], bary);
    ck_assert_msg(found >= 0, "the centroid of triangle %lld is not found", (long long)t);
    check_located(m, q, found, bary);
  }
  frond_locator_destroy(&L);
  frond_mesh_destroy(&m);
}
END_TEST

START_TEST(test_locate_flat_slivers)
{
  /* Sites on a line and one off it by 2^-55 of their spread (the fuzzer's
   * find, fuzz_interp): every triangle is flat to working precision, and
   * their sub-areas round to nothing.  Each site must still get weight 1 at
   * itself, which the piecewise linear scheme's values at the sites are
   * made of (they once got the mean of their triangle's three values). */
  enum { N = 8 };
  double xy[2 * N];
  for (int i = 0; i < N; i++) xy[2 * i] = (i + 1) * 0.75, xy[2 * i + 1] = (i + 1) * 0.625;
  xy[2 * (N - 1)] = ldexp(1, -55), xy[2 * (N - 1) + 1] = 0;
  frond_mesh *m = NULL;
  frond_locator *L = NULL;
  frond_error err;
  ck_assert_int_eq(frond_mesh_delaunay(&m, N, xy, FROND_DELAUNAY_INCREMENTAL, &err), FROND_OK);
  ck_assert_int_eq(frond_locator_create(&L, m, &err), FROND_OK);
  const frond_index *tri = frond_mesh_triangles(m);
  for (int i = 0; i < N; i++) {
    double b[3];
    frond_index t = frond_locate(L, xy[2 * i], xy[2 * i + 1], b);
    ck_assert_msg(t >= 0, "site %d not found", i);
    for (int k = 0; k < 3; k++) {
      double want = tri[3 * t + k] == i ? 1 : 0;
      ck_assert_msg(b[k] == want, "site %d in triangle %lld: weight %.17g at vertex %lld", i,
                    (long long)t, b[k], (long long)tri[3 * t + k]);
    }
  }
  /* between two sites along the line: the coordinates of that segment */
  double q[2] = {1.5 * 0.75, 1.5 * 0.625}, b[3];
  frond_index t = frond_locate(L, q[0], q[1], b);
  ck_assert(t >= 0);
  double s = 0, x = 0;
  for (int k = 0; k < 3; k++) s += b[k], x += b[k] * xy[2 * tri[3 * t + k]];
  ck_assert_msg(fabs(s - 1) < 1e-15 && fabs(x - q[0]) < 1e-14, "sum %.17g, x %.17g for %.17g", s, x, q[0]);
  frond_locator_destroy(&L);
  frond_mesh_destroy(&m);
}
END_TEST

/* A string as a read-only stream. */
static FILE *text_stream(const char *text)
{
  FILE *f = tmpfile();
  ck_assert_ptr_nonnull(f);
  fputs(text, f);
  rewind(f);
  return f;
}

START_TEST(test_read_triangles)
{
  frond_index ntri = -1, *tri = NULL;
  frond_error err;
  FILE *f = text_stream("# i j k\n0 1 2\n\n2,1,3 # a comment\r\n3.0\t0  1e0\n");
  ck_assert_int_eq(frond_mesh_read_triangles_stream(f, "t.txt", 4, &ntri, &tri, &err), FROND_OK);
  fclose(f);
  ck_assert_int_eq(ntri, 3);
  const frond_index want[9] = {0, 1, 2, 2, 1, 3, 3, 0, 1};
  for (int k = 0; k < 9; k++) ck_assert_int_eq(tri[k], want[k]);
  free(tri);

  /* every refusal is one line naming the file and line, and leaves nothing */
  static const struct {
    const char *text, *says;
  } bad[] = {
      {"0 1 2\n0 1\n", "t.txt:2: expected 3 numbers"},
      {"0 1 2 3\n", "t.txt:1: expected 3 numbers (vertex indices i j k), found 4"},
      {"0 1 2\n\n1 2 4\n", "t.txt:3: triangle 2: vertex '4' is not a node index (0 to 3)"},
      {"0 1.5 2\n", "t.txt:1: triangle 1: vertex '1.5' is not a node index"},
      {"0 -1 2\n", "is not a node index"},
      {"0 x 2\n", "t.txt:1: not a number: 'x'"},
      {"0 nan 2\n", "t.txt:1: non-finite vertex index 'nan'"},
      {"0 1 2\n0\0011 2\n", "t.txt:2: binary data"},
      {"# nothing\n\n", "t.txt: no triangles"},
      {"", "t.txt: no triangles"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    f = text_stream(bad[i].text);
    tri = (frond_index *)&ntri;
    frond_status st = frond_mesh_read_triangles_stream(f, "t.txt", 4, &ntri, &tri, &err);
    fclose(f);
    ck_assert_msg(st == FROND_ERR_PARSE, "case %zu: status %d", i, (int)st);
    ck_assert_msg(strstr(err.message, bad[i].says) != NULL, "case %zu: '%s'", i, err.message);
    ck_assert(strchr(err.message, '\n') == NULL);
    ck_assert_int_eq(ntri, 0);
    ck_assert_ptr_null(tri);
  }
  /* a line past the limit */
  char *longline = malloc(FROND_READ_LINE_MAX + 16);
  memset(longline, ' ', FROND_READ_LINE_MAX + 8);
  memcpy(longline, "0 1 2", 5);
  strcpy(longline + FROND_READ_LINE_MAX + 8, "\n");
  f = text_stream(longline);
  free(longline);
  ck_assert_int_eq(frond_mesh_read_triangles_stream(f, "t.txt", 4, &ntri, &tri, &err), FROND_ERR_PARSE);
  fclose(f);
  ck_assert_msg(strstr(err.message, "t.txt:1: line longer than") != NULL, "'%s'", err.message);

  ck_assert_int_eq(frond_mesh_read_triangles_stream(NULL, "t.txt", 4, &ntri, &tri, &err), FROND_ERR_INVALID);
  f = text_stream("0 1 2\n");
  ck_assert_int_eq(frond_mesh_read_triangles_stream(f, NULL, 0, &ntri, &tri, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_mesh_read_triangles_stream(f, NULL, 4, NULL, &tri, &err), FROND_ERR_INVALID);
  fclose(f);
  ck_assert_int_eq(frond_mesh_read_triangles("/nonexistent/t.txt", 4, &ntri, &tri, &err), FROND_ERR_IO);
  ck_assert_msg(strstr(err.message, "/nonexistent/t.txt: cannot open") != NULL, "'%s'", err.message);
}
END_TEST

int main(void)
{
  Suite *s = suite_create("mesh");
  TCase *tc = tcase_create("predicates");
  tcase_set_timeout(tc, 120);
  tcase_add_test(tc, test_orient2d_ulp_scan);
  tcase_add_test(tc, test_orient2d_near_line);
  tcase_add_test(tc, test_incircle_cocircular_integer);
  tcase_add_test(tc, test_incircle_ulp_scan);
  tcase_add_test(tc, test_predicates_random_degenerate);
  suite_add_tcase(s, tc);

  tc = tcase_create("delaunay");
  tcase_set_timeout(tc, 120);
  tcase_add_test(tc, test_delaunay_random);
  tcase_add_test(tc, test_delaunay_matches_qhull);
  tcase_add_test(tc, test_delaunay_lattice);
  tcase_add_test(tc, test_delaunay_circle);
  tcase_add_test(tc, test_delaunay_collinear_hull);
  tcase_add_test(tc, test_delaunay_clusters);
  tcase_add_test(tc, test_delaunay_near_degenerate);
  tcase_add_test(tc, test_delaunay_collinear_error);
  tcase_add_test(tc, test_delaunay_duplicates);
  tcase_add_test(tc, test_delaunay_bad_arguments);
  suite_add_tcase(s, tc);

  tc = tcase_create("caller meshes");
  tcase_add_test(tc, test_from_triangles_orientation);
  tcase_add_test(tc, test_from_triangles_neighbors);
  tcase_add_test(tc, test_from_triangles_errors);
  tcase_add_test(tc, test_validate_detects);
  tcase_add_test(tc, test_read_triangles);
  suite_add_tcase(s, tc);

  tc = tcase_create("locate");
  tcase_set_timeout(tc, 120);
  tcase_add_test(tc, test_locate_brute_force);
  tcase_add_test(tc, test_locate_outside);
  tcase_add_test(tc, test_locate_many_orders);
  tcase_add_test(tc, test_locate_vertices_edges);
  tcase_add_test(tc, test_locate_nonconvex);
  tcase_add_test(tc, test_locate_star);
  tcase_add_test(tc, test_locator_errors);
  tcase_add_test(tc, test_locate_flat_slivers);
  tcase_add_test(tc, test_locate_crack);
  suite_add_tcase(s, tc);
  return test_run_suite(s);
}
