/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Adaptive exact orientation and in-circle predicates, after J. R. Shewchuk,
 * "Adaptive Precision Floating-Point Arithmetic and Fast Robust Geometric
 * Predicates", Discrete Comput. Geom. 18 (1997).
 *
 * A number is carried as an expansion: a sum of doubles, nonoverlapping and
 * sorted by increasing magnitude, whose sign is the sign of its largest
 * component.  Each predicate first evaluates its determinant in plain floating
 * point (stage A, inline in predicates.h); when the result is within the
 * proven error bound of zero it recomputes with the rounded coordinate
 * differences exactly (B), adds the first-order terms of the differences'
 * roundoff (C), and only then evaluates the determinant exactly (D).  Each
 * stage is entered only when the previous one could not certify the sign.
 *
 * Requires IEEE 754 double arithmetic with round-to-nearest-even and no extra
 * precision (SSE2 on x86-64; not x87, not -ffast-math).  Products are made
 * exact with fma where the target has one, because then the compiler may
 * also contract a*b+c across statements on its own (GCC does by default),
 * which would break Dekker's splitting; otherwise with Dekker/Veltkamp
 * splitting.  Against underflow and overflow, a predicate whose largest
 * coordinate difference lies outside a safe range (FROND__CCW_RANGE,
 * FROND__ICC_RANGE) is evaluated on the points scaled by a power of two,
 * which is exact: the sign does not depend on the units, from subnormal
 * coordinates to about 1e300.  What stays out of reach is one call whose
 * differences span more than about 1e120 (incircle) or 1e270 (orient2d)
 * at once, where the smallest products would underflow whatever the
 * scale. */
#include <math.h>

#include "predicates.h"

#define EPS FROND__EPS
#define RESULT_BOUND ((3.0 + 8.0 * EPS) * EPS)
#define CCW_BOUND_B ((2.0 + 12.0 * EPS) * EPS)
#define CCW_BOUND_C ((9.0 + 64.0 * EPS) * EPS * EPS)
#define ICC_BOUND_B ((4.0 + 48.0 * EPS) * EPS)
#define ICC_BOUND_C ((44.0 + 576.0 * EPS) * EPS * EPS)

#if defined(FP_FAST_FMA) || defined(__FP_FAST_FMA) || defined(__FMA__) || defined(__ARM_FEATURE_FMA)
#define USE_FMA 1
#else
#define USE_FMA 0
/* 2^ceil(53/2) + 1 splits a double into two halves of at most 26 bits. */
#define SPLITTER 134217729.0
#endif

/* ---- error-free transformations ------------------------------------------ */

/* x + y == a + b exactly, x = fl(a + b); requires |a| >= |b| (or a == 0). */
static inline void fast_two_sum(double a, double b, double *x, double *y)
{
  double s = a + b;
  *x = s;
  *y = b - (s - a);
}

/* x + y == a + b exactly, any magnitudes (Knuth). */
static inline void two_sum(double a, double b, double *x, double *y)
{
  double s = a + b;
  double bv = s - a, av = s - bv;
  *x = s;
  *y = (a - av) + (b - bv);
}

/* The roundoff of x = fl(a - b): a - b == x + tail exactly. */
static inline double two_diff_tail(double a, double b, double x)
{
  double bv = a - x, av = x + bv;
  return (a - av) + (bv - b);
}

/* x + y == a * b exactly, x = fl(a * b). */
static inline void two_product(double a, double b, double *x, double *y)
{
  double p = a * b;
  *x = p;
#if USE_FMA
  *y = fma(a, b, -p);
#else
  double c = SPLITTER * a, ahi = c - (c - a), alo = a - ahi;
  double d = SPLITTER * b, bhi = d - (d - b), blo = b - bhi;
  *y = alo * blo - (((p - ahi * bhi) - alo * bhi) - ahi * blo);
#endif
}

/* The four-component expansion x of (a1 + a0) - (b1 + b0), smallest first
 * (components may be zero). */
static inline void two_two_diff(double a1, double a0, double b1, double b0, double x[4])
{
  double i, j, k, l, m;
  two_sum(a0, -b0, &i, &x[0]);
  two_sum(a1, i, &j, &k);
  two_sum(k, -b1, &l, &x[1]);
  two_sum(j, l, &m, &x[2]);
  x[3] = m;
}

/* ---- expansion arithmetic ------------------------------------------------- */

/* h = e + f (Shewchuk's Fast-Expansion-Sum with zero elimination).  h has at
 * most elen + flen components and must not alias e or f. */
static int expansion_sum(int elen, const double *e, int flen, const double *f, double *h)
{
  int i = 0, j = 0, k = 0;
  double q, g, hh;
  /* merge the components of e and f by increasing magnitude */
#define NEXT_COMPONENT(out)                                                                       \
  do {                                                                                            \
    if (j >= flen || (i < elen && fabs(e[i]) < fabs(f[j]))) (out) = e[i++];                       \
    else (out) = f[j++];                                                                          \
  } while (0)
  NEXT_COMPONENT(q);
  if (i + j < elen + flen) {
    NEXT_COMPONENT(g);
    fast_two_sum(g, q, &q, &hh); /* |g| >= |q|: they come out of the merge in that order */
    if (hh != 0.0) h[k++] = hh;
  }
  while (i + j < elen + flen) {
    NEXT_COMPONENT(g);
    two_sum(q, g, &q, &hh);
    if (hh != 0.0) h[k++] = hh;
  }
#undef NEXT_COMPONENT
  if (q != 0.0 || k == 0) h[k++] = q;
  return k;
}

/* h = b * e (Scale-Expansion with zero elimination); h holds 2 * elen and
 * must not alias e. */
static int scale_expansion(int elen, const double *e, double b, double *h)
{
  int k = 0;
  double q, hh, p1, p0, s;
  two_product(e[0], b, &q, &hh);
  if (hh != 0.0) h[k++] = hh;
  for (int i = 1; i < elen; i++) {
    two_product(e[i], b, &p1, &p0);
    two_sum(q, p0, &s, &hh);
    if (hh != 0.0) h[k++] = hh;
    fast_two_sum(p1, s, &q, &hh);
    if (hh != 0.0) h[k++] = hh;
  }
  if (q != 0.0 || k == 0) h[k++] = q;
  return k;
}

/* h = e * f, as the sum over f's components of e scaled by each; h holds
 * 2 * elen * flen.  tmp (2 * elen) and acc (2 * elen * flen) are scratch. */
static int expansion_product(int elen, const double *e, int flen, const double *f, double *h,
                             double *tmp, double *acc)
{
  int hlen = scale_expansion(elen, e, f[0], h);
  for (int j = 1; j < flen; j++) {
    int tlen = scale_expansion(elen, e, f[j], tmp);
    int alen = expansion_sum(hlen, h, tlen, tmp, acc);
    for (int i = 0; i < alen; i++) h[i] = acc[i];
    hlen = alen;
  }
  return hlen;
}

static double estimate(int elen, const double *e)
{
  double s = e[0];
  for (int i = 1; i < elen; i++) s += e[i];
  return s;
}

/* ---- orient2d ------------------------------------------------------------- */

double frond__orient2d_adapt(const double *a, const double *b, const double *c, double detsum)
{
  double acx = a[0] - c[0], bcx = b[0] - c[0];
  double acy = a[1] - c[1], bcy = b[1] - c[1];
  double l1, l0, r1, r0, B[4];

  /* B: the determinant of the rounded differences, exactly */
  two_product(acx, bcy, &l1, &l0);
  two_product(acy, bcx, &r1, &r0);
  two_two_diff(l1, l0, r1, r0, B);
  double det = estimate(4, B);
  double bound = CCW_BOUND_B * detsum;
  if (det >= bound || -det >= bound) return det;

  double acxt = two_diff_tail(a[0], c[0], acx), bcxt = two_diff_tail(b[0], c[0], bcx);
  double acyt = two_diff_tail(a[1], c[1], acy), bcyt = two_diff_tail(b[1], c[1], bcy);
  if (acxt == 0.0 && acyt == 0.0 && bcxt == 0.0 && bcyt == 0.0) return det;

  /* C: first-order corrections from the differences' roundoff */
  bound = CCW_BOUND_C * detsum + RESULT_BOUND * fabs(det);
  det += (acx * bcyt + bcy * acxt) - (acy * bcxt + bcx * acyt);
  if (det >= bound || -det >= bound) return det;

  /* D: the remaining terms, exactly: (acx + acxt)(bcy + bcyt) - (acy + acyt)(bcx + bcxt) */
  double u[4], C1[8], C2[12], D[16];
  two_product(acxt, bcy, &l1, &l0);
  two_product(acyt, bcx, &r1, &r0);
  two_two_diff(l1, l0, r1, r0, u);
  int c1 = expansion_sum(4, B, 4, u, C1);
  two_product(acx, bcyt, &l1, &l0);
  two_product(acy, bcxt, &r1, &r0);
  two_two_diff(l1, l0, r1, r0, u);
  int c2 = expansion_sum(c1, C1, 4, u, C2);
  two_product(acxt, bcyt, &l1, &l0);
  two_product(acyt, bcxt, &r1, &r0);
  two_two_diff(l1, l0, r1, r0, u);
  int dl = expansion_sum(c2, C2, 4, u, D);
  return D[dl - 1];
}

/* Points scaled by 2^k, k putting the largest difference m near 1. */
static int rescale_exponent(double m) { return m > 0 && isfinite(m) ? -ilogb(m) : 0; }

static void scaled(const double *p, int k, double *out)
{
  out[0] = ldexp(p[0], k);
  out[1] = ldexp(p[1], k);
}

double frond__orient2d_rescaled(const double *a, const double *b, const double *c)
{
  double m = fmax(fmax(fabs(a[0] - c[0]), fabs(b[1] - c[1])),
                  fmax(fabs(a[1] - c[1]), fabs(b[0] - c[0])));
  int k = rescale_exponent(m);
  if (k == 0) /* NaN or infinite differences: the plain formula says so */
    return (a[0] - c[0]) * (b[1] - c[1]) - (a[1] - c[1]) * (b[0] - c[0]);
  double sa[2], sb[2], sc[2];
  scaled(a, k, sa), scaled(b, k, sb), scaled(c, k, sc);
  return frond__orient2d(sa, sb, sc);
}

double frond_orient2d(const double *a, const double *b, const double *c)
{
  return frond__orient2d(a, b, c);
}

/* ---- incircle ------------------------------------------------------------- */

/* lift * (bx * cy - by * cx) exactly for rounded differences (stage B term):
 * 32 components at most. */
static int lifted_cross(double ax, double ay, double bx, double by, double cx, double cy,
                        double *out)
{
  double l1, l0, r1, r0, bc[4], t8[8], t16x[16], t16y[16];
  two_product(bx, cy, &l1, &l0);
  two_product(cx, by, &r1, &r0);
  two_two_diff(l1, l0, r1, r0, bc);
  int n8 = scale_expansion(4, bc, ax, t8);
  int nx = scale_expansion(n8, t8, ax, t16x);
  n8 = scale_expansion(4, bc, ay, t8);
  int ny = scale_expansion(n8, t8, ay, t16y);
  return expansion_sum(nx, t16x, ny, t16y, out);
}

/* A coordinate difference and its roundoff as an expansion of 1 or 2 terms. */
static int diff_expansion(double hi, double tail, double *e)
{
  if (tail == 0.0) {
    e[0] = hi;
    return 1;
  }
  e[0] = tail;
  e[1] = hi;
  return 2;
}

/* (ax^2 + ay^2) * (bx * cy - by * cx) exactly for two-term differences:
 * at most 512 components. */
static int lifted_cross_exact(int axl, const double *ax, int ayl, const double *ay, int bxl,
                              const double *bx, int byl, const double *by, int cxl,
                              const double *cx, int cyl, const double *cy, double *out)
{
  double tmp[32], acc[512], p[8], q[8], lift[16], cross[16];
  int pl = expansion_product(bxl, bx, cyl, cy, p, tmp, acc);
  int ql = expansion_product(byl, by, cxl, cx, q, tmp, acc);
  for (int i = 0; i < ql; i++) q[i] = -q[i];
  int crl = expansion_sum(pl, p, ql, q, cross);
  pl = expansion_product(axl, ax, axl, ax, p, tmp, acc);
  ql = expansion_product(ayl, ay, ayl, ay, q, tmp, acc);
  int lil = expansion_sum(pl, p, ql, q, lift);
  return expansion_product(lil, lift, crl, cross, out, tmp, acc);
}

double frond__incircle_adapt(const double *a, const double *b, const double *c, const double *d,
                             double permanent)
{
  double adx = a[0] - d[0], bdx = b[0] - d[0], cdx = c[0] - d[0];
  double ady = a[1] - d[1], bdy = b[1] - d[1], cdy = c[1] - d[1];
  double adet[32], bdet[32], cdet[32], ab[64], fin[96];

  /* B: exact in the rounded differences */
  int al = lifted_cross(adx, ady, bdx, bdy, cdx, cdy, adet);
  int bl = lifted_cross(bdx, bdy, cdx, cdy, adx, ady, bdet);
  int cl = lifted_cross(cdx, cdy, adx, ady, bdx, bdy, cdet);
  int abl = expansion_sum(al, adet, bl, bdet, ab);
  int fl = expansion_sum(abl, ab, cl, cdet, fin);
  double det = estimate(fl, fin);
  double bound = ICC_BOUND_B * permanent;
  if (det >= bound || -det >= bound) return det;

  double adxt = two_diff_tail(a[0], d[0], adx), adyt = two_diff_tail(a[1], d[1], ady);
  double bdxt = two_diff_tail(b[0], d[0], bdx), bdyt = two_diff_tail(b[1], d[1], bdy);
  double cdxt = two_diff_tail(c[0], d[0], cdx), cdyt = two_diff_tail(c[1], d[1], cdy);
  if (adxt == 0.0 && bdxt == 0.0 && cdxt == 0.0 && adyt == 0.0 && bdyt == 0.0 && cdyt == 0.0)
    return det;

  /* C: the determinant is sum over (a, b, c) cyclically of lift(a) * cross(b, c);
   * add the first-order change of each factor under the differences' roundoff */
  bound = ICC_BOUND_C * permanent + RESULT_BOUND * fabs(det);
  det += ((adx * adx + ady * ady) * ((bdx * cdyt + cdy * bdxt) - (bdy * cdxt + cdx * bdyt)) +
          2.0 * (adx * adxt + ady * adyt) * (bdx * cdy - bdy * cdx)) +
         ((bdx * bdx + bdy * bdy) * ((cdx * adyt + ady * cdxt) - (cdy * adxt + adx * cdyt)) +
          2.0 * (bdx * bdxt + bdy * bdyt) * (cdx * ady - cdy * adx)) +
         ((cdx * cdx + cdy * cdy) * ((adx * bdyt + bdy * adxt) - (ady * bdxt + bdx * adyt)) +
          2.0 * (cdx * cdxt + cdy * cdyt) * (adx * bdy - ady * bdx));
  if (det >= bound || -det >= bound) return det;

  /* D: exactly, with every difference carried as value + roundoff */
  double ax[2], ay[2], bx[2], by[2], cx[2], cy[2];
  int axl = diff_expansion(adx, adxt, ax), ayl = diff_expansion(ady, adyt, ay);
  int bxl = diff_expansion(bdx, bdxt, bx), byl = diff_expansion(bdy, bdyt, by);
  int cxl = diff_expansion(cdx, cdxt, cx), cyl = diff_expansion(cdy, cdyt, cy);
  double ta[512], tb[512], tc[512], sab[1024], all[1536];
  int tal = lifted_cross_exact(axl, ax, ayl, ay, bxl, bx, byl, by, cxl, cx, cyl, cy, ta);
  int tbl = lifted_cross_exact(bxl, bx, byl, by, cxl, cx, cyl, cy, axl, ax, ayl, ay, tb);
  int tcl = lifted_cross_exact(cxl, cx, cyl, cy, axl, ax, ayl, ay, bxl, bx, byl, by, tc);
  int sl = expansion_sum(tal, ta, tbl, tb, sab);
  int tl = expansion_sum(sl, sab, tcl, tc, all);
  return all[tl - 1];
}

double frond__incircle_rescaled(const double *a, const double *b, const double *c,
                                const double *d)
{
  double m = 0;
  const double *p[3] = {a, b, c};
  for (int i = 0; i < 3; i++) m = fmax(m, fmax(fabs(p[i][0] - d[0]), fabs(p[i][1] - d[1])));
  int k = rescale_exponent(m);
  if (k == 0) return NAN; /* NaN or infinite differences */
  double sa[2], sb[2], sc[2], sd[2];
  scaled(a, k, sa), scaled(b, k, sb), scaled(c, k, sc), scaled(d, k, sd);
  return frond__incircle(sa, sb, sc, sd);
}

double frond_incircle(const double *a, const double *b, const double *c, const double *d)
{
  return frond__incircle(a, b, c, d);
}
