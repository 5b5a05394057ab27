/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Synthetic leaf scans with a known true surface (frond/synth.h).
 *
 * The leaf frame: x along the midrib (0 at the base, L = length at the tip),
 * y across, z up.  With t = x / L and W = width,
 *
 *   half-width   hw(t) = W/2 * K t^0.6 (1 - t) * (1 + wave sin(2 pi waves t + phase))
 *                (K normalises the envelope's maximum, at t = 0.375, to 1; the
 *                left and right margins have their own phase; t^0.6 gives a
 *                rounded base, (1 - t) a pointed tip)
 *   height       z(x, y) = fold (sqrt(y^2 + d^2) - d)           d = 0.05 W
 *                        + bend/2 (x - L/2)^2 + cross/2 y^2       cross = 0.25 bend
 *                        + sum_k a_k sin(kx_k x + ky_k y + phi_k)  (4 terms)
 *                the undulation terms have wavelengths 0.6 L .. 1.5 L in random
 *                directions and amplitudes summing to `undulation`.
 *   petiole      x in [-petiole, 0], |y| <= r = min(1 mm, 0.05 W):
 *                z = z(0, 0) + z_x(0, 0) x - x^2 / (4 petiole) + sqrt(r^2 - y^2) - r
 *   roll         with curl = R > 0, every point (x, y, z) of that surface (blade and
 *                petiole) goes to
 *                  P = (x, (R - z) sin(y / R), R - (R - z) cos(y / R)):
 *                the leaf wrapped onto a cylinder of radius R whose axis is the line
 *                y = 0, z = R, margins curling up.  The midrib (y = 0) stays, a
 *                point at height 0 keeps its distance y from the midrib as arc length
 *                (for z = 0 the roll is an isometry), and the margin at half-width
 *                hw turns by hw / R radians (beyond 90 degrees when R < hw / (pi/2)).
 *                The map is one-to-one and regular while R - z > 0 and |y| / R < pi;
 *                check_roll asks for room to spare: hw / R <= 0.9 pi and R >= 2 max z.
 *                curl = 0, the default, is no roll.
 *   true area    frond_synth_leaf_area integrates |P_x x P_y| over the blade.  With
 *                th = y / R and s = 1 - z / R,
 *                  P_x = (1, -z_x sin th, z_x cos th)
 *                  P_y = (0, s cos th - z_y sin th, s sin th + z_y cos th)
 *                  P_x x P_y = (-s z_x, -(s sin th + z_y cos th), s cos th - z_y sin th)
 *                  |P_x x P_y| = sqrt(s^2 (1 + z_x^2) + z_y^2)
 *                (without the roll s = 1: the height field's sqrt(1 + z_x^2 + z_y^2)).
 *
 * A virtual line scanner sweeps parallel lines across the leaf (at a random
 * angle within 20 degrees of the y axis), with points every h/2 along a line,
 * jittered, and lines h apart, h chosen so that at least `points` points fall
 * on the blade; a random selection of exactly `points` of them is kept (all
 * petiole points are kept).  The samples are placed in the unrolled leaf
 * plane.  Noise is normal along the leaf's z, with sigma = noise * (max z -
 * min z over the kept blade points), z the heights above before the roll, so
 * that a rolled leaf has the noise of its unrolled version.  It is added to z
 * before the roll: a noisy point is P(x, y, z + e), its true point P(x, y, z),
 * so on a rolled leaf the error lies along the cylinder's radius through the
 * point (the image of the leaf frame's z axis; like the unrolled leaf's error
 * along z, that is the surface's normal where the surface is level).
 * Outliers sit 2 to 8 leaf lengths from the blade's centre (L/2, 0, 0), which
 * the roll leaves in place (they are not rolled), in uniformly random
 * directions, at random positions in the scan order.  Finally every point is
 * moved by X' = Q (X - (L/2, 0, 0)) + T, Q = Rz(psi) R_a(tilt) with a a random
 * horizontal axis, psi random, T uniform in [100, 300]^3 mm.
 *
 * Each kind of random choice draws from its own xoshiro256** stream (seeded
 * by splitmix64 from the seed and a stream number), so that for one seed the
 * sample positions in the leaf plane and the rigid motion do not depend on
 * fold, bend, curl, undulation, noise or outliers: scans that differ only in
 * fold, bend or undulation differ only along the leaf's normal, and scans
 * that differ only in curl differ only by the roll map.  The streams are
 * bit-identical on every machine; the coordinates go through libm (sin, cos,
 * pow, log), whose last bit may differ between C libraries. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/internal.h"
#include "frond/synth.h"
#include "leaf/synth_impl.h"

#define PI 3.14159265358979323846
#define NUND 4          /* undulation terms */
#define ENV_A 0.6       /* envelope exponents: t^A (1 - t)^B */
#define ENV_TMAX 0.375  /* A / (A + B) with B = 1 */
#define JITTER 0.8      /* jitter along a line, in units of the point spacing */
#define MAX_GRADIENT 2.0
#define MAX_TURN (0.9 * PI) /* of a rolled margin: 162 degrees, 36 short of meeting the other */

/* ---- random numbers --------------------------------------------------------- */

typedef struct rng {
  uint64_t s[4];
} rng;

static uint64_t splitmix64(uint64_t *x)
{
  uint64_t z = (*x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

static void rng_seed(rng *r, uint64_t seed, uint64_t stream)
{
  uint64_t x = seed ^ (stream * 0xD1B54A32D192ED03ULL);
  for (int i = 0; i < 4; i++) r->s[i] = splitmix64(&x);
  if (!(r->s[0] | r->s[1] | r->s[2] | r->s[3])) r->s[0] = 1; /* never all zero */
}

static inline uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

static uint64_t rng_next(rng *r)
{
  uint64_t *s = r->s;
  uint64_t result = rotl(s[1] * 5, 7) * 9;
  uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = rotl(s[3], 45);
  return result;
}

/* Uniform in [0, 1). */
static double rng_uniform(rng *r) { return (double)(rng_next(r) >> 11) * 0x1.0p-53; }

/* Standard normal, Marsaglia's polar method (one value per call: simpler
 * state, and the stream stays a pure function of the call count). */
static double rng_normal(rng *r)
{
  for (;;) {
    double u = 2 * rng_uniform(r) - 1, v = 2 * rng_uniform(r) - 1, s = u * u + v * v;
    if (s > 0 && s < 1) return u * sqrt(-2 * log(s) / s);
  }
}

enum { STREAM_SHAPE = 1, STREAM_SAMPLE, STREAM_SELECT, STREAM_NOISE, STREAM_OUTLIER, STREAM_MOTION };

/* ---- the model ------------------------------------------------------------------ */

typedef struct leaf_model {
  double L, W, fold, bend, cross, d, wave, waves, env_k;
  double roll;                           /* its radius R, mm; 0: none */
  double phase[2];                       /* margin phase: [0] y < 0, [1] y >= 0 */
  double ua[NUND], ukx[NUND], uky[NUND], uph[NUND];
  double petiole, pr;                    /* petiole length and half-width */
  double z0, zx0;                        /* blade height and slope at the base */
} leaf_model;

static double half_width(const leaf_model *m, double x, int side)
{
  double t = x / m->L;
  if (!(t > 0 && t < 1)) return 0;
  double env = m->env_k * pow(t, ENV_A) * (1 - t);
  return 0.5 * m->W * env * (1 + m->wave * sin(2 * PI * m->waves * t + m->phase[side]));
}

static int in_blade(const leaf_model *m, double x, double y)
{
  if (!(x > 0 && x < m->L)) return 0;
  return y >= 0 ? y <= half_width(m, x, 1) : -y <= half_width(m, x, 0);
}

static int in_petiole(const leaf_model *m, double x, double y)
{
  return m->petiole > 0 && x >= -m->petiole && x <= 0 && fabs(y) <= m->pr;
}

/* Blade height and (when g is not NULL) its gradient. */
static double blade_z(const leaf_model *m, double x, double y, double *g)
{
  double q = sqrt(y * y + m->d * m->d), xc = x - 0.5 * m->L;
  double z = m->fold * (q - m->d) + 0.5 * m->bend * xc * xc + 0.5 * m->cross * y * y;
  double gx = m->bend * xc, gy = m->fold * y / q + m->cross * y;
  for (int k = 0; k < NUND; k++) {
    double arg = m->ukx[k] * x + m->uky[k] * y + m->uph[k];
    z += m->ua[k] * sin(arg);
    if (g) {
      double c = m->ua[k] * cos(arg);
      gx += c * m->ukx[k];
      gy += c * m->uky[k];
    }
  }
  if (g) {
    g[0] = gx;
    g[1] = gy;
  }
  return z;
}

static double petiole_z(const leaf_model *m, double x, double y)
{
  double c = m->pr * m->pr - y * y;
  return m->z0 + m->zx0 * x - x * x / (4 * m->petiole) + sqrt(c > 0 ? c : 0) - m->pr;
}

static void model_init(leaf_model *m, const frond_synth_leaf_options *o)
{
  rng r;
  rng_seed(&r, o->seed, STREAM_SHAPE);
  m->L = o->length;
  m->W = o->width;
  m->fold = o->fold;
  m->bend = o->bend;
  m->cross = 0.25 * o->bend;
  m->roll = o->curl;
  m->d = 0.05 * o->width;
  m->wave = o->wave;
  m->waves = o->waves;
  m->env_k = 1 / (pow(ENV_TMAX, ENV_A) * (1 - ENV_TMAX));
  m->phase[0] = 2 * PI * rng_uniform(&r);
  m->phase[1] = 2 * PI * rng_uniform(&r);
  double w[NUND], wsum = 0;
  for (int k = 0; k < NUND; k++) {
    w[k] = 0.5 + 0.5 * rng_uniform(&r);
    wsum += w[k];
    double lambda = o->length * (0.6 + 0.9 * rng_uniform(&r));
    double dir = 2 * PI * rng_uniform(&r);
    m->ukx[k] = 2 * PI / lambda * cos(dir);
    m->uky[k] = 2 * PI / lambda * sin(dir);
    m->uph[k] = 2 * PI * rng_uniform(&r);
  }
  for (int k = 0; k < NUND; k++) m->ua[k] = o->undulation * w[k] / wsum;
  m->petiole = o->petiole;
  m->pr = fmin(1.0, 0.05 * o->width);
  double g[2];
  m->z0 = blade_z(m, 0, 0, g);
  m->zx0 = g[0];
}

/* What the checks need of the leaf: the steepest slope of the blade (on a
 * grid over it and along its margins: the leaf must stay a height field over
 * its own plane), its greatest height (the petiole's too: both are rolled)
 * and its widest half-width (on a finer grid, so as to catch the crests of
 * the margin's waves; the roll turns the margin there the most).  The area's
 * rule needs the margins' total variation. */
typedef struct leaf_survey {
  double slope, zmax, hwmax;
  double hwvar; /* total variation of the half-width along x, the larger side */
} leaf_survey;

static leaf_survey survey(const leaf_model *m)
{
  enum { NX = 240, NY = 120 };
  double hwmax = 0.5 * m->W * (1 + m->wave), g[2];
  leaf_survey sv = {0, -INFINITY, 0, 0};
  for (int i = 0; i <= NX; i++) {
    double x = m->L * i / NX;
    for (int j = 0; j <= NY; j++) {
      double y = -hwmax + 2 * hwmax * j / NY;
      if (!in_blade(m, x, y)) continue;
      sv.zmax = fmax(sv.zmax, blade_z(m, x, y, g));
      sv.slope = fmax(sv.slope, hypot(g[0], g[1]));
    }
    for (int side = 0; side < 2; side++) {
      double y = half_width(m, x, side) * (side ? 1 : -1);
      sv.zmax = fmax(sv.zmax, blade_z(m, x, y, g));
      sv.slope = fmax(sv.slope, hypot(g[0], g[1]));
    }
    if (m->petiole > 0) sv.zmax = fmax(sv.zmax, petiole_z(m, -m->petiole * i / NX, 0));
  }
  int nw = 4000 + 40 * (int)m->waves; /* >= 40 samples a margin wave */
  for (int side = 0; side < 2; side++) {
    double prev = 0, var = 0;
    for (int i = 1; i <= nw; i++) {
      double hw = half_width(m, m->L * i / nw, side);
      sv.hwmax = fmax(sv.hwmax, hw);
      var += fabs(hw - prev);
      prev = hw;
    }
    sv.hwvar = fmax(sv.hwvar, var);
  }
  return sv;
}

/* Area of the blade outline (midpoint rule; the envelope is smooth inside). */
static double blade_area(const leaf_model *m)
{
  enum { N = 4000 };
  double s = 0;
  for (int i = 0; i < N; i++) {
    double x = m->L * (i + 0.5) / N;
    s += half_width(m, x, 0) + half_width(m, x, 1);
  }
  return s * m->L / N;
}

/* ---- the scanner ------------------------------------------------------------- */

typedef struct scanner {
  double h;          /* line spacing (points are h/2 apart along a line) */
  double cx, radius; /* the swept disc: centre (cx, 0) */
  double dir[2];     /* along a line */
  double nrm[2];     /* across the lines */
} scanner;

/* One sweep.  Counts blade and petiole points, and when out is not NULL
 * stores them in scan order (x, y, kind: 0 blade, 1 petiole). */
typedef struct sweep_out {
  double *xy;
  unsigned char *kind;
} sweep_out;

static void sweep(const leaf_model *m, const scanner *sc, rng r, frond_index *nblade,
                  frond_index *npet, sweep_out *out)
{
  double h = sc->h, a = 0.5 * h, R = sc->radius;
  frond_index nb = 0, np = 0;
  double o0 = h * rng_uniform(&r);
  for (frond_index line = 0;; line++) {
    double off = -R + o0 + h * (double)line;
    if (off > R) break;
    double r0 = a * rng_uniform(&r);
    double px = sc->cx + off * sc->nrm[0], py = off * sc->nrm[1];
    for (frond_index j = 0;; j++) {
      double s = -R + r0 + a * ((double)j + JITTER * (rng_uniform(&r) - 0.5));
      if (s > R) break;
      double x = px + s * sc->dir[0], y = py + s * sc->dir[1];
      int k;
      if (in_blade(m, x, y))
        k = 0;
      else if (in_petiole(m, x, y))
        k = 1;
      else
        continue;
      if (out) {
        frond_index i = nb + np;
        out->xy[2 * i] = x;
        out->xy[2 * i + 1] = y;
        out->kind[i] = (unsigned char)k;
      }
      if (k == 0)
        nb++;
      else
        np++;
    }
  }
  *nblade = nb;
  *npet = np;
}

/* ---- validation ------------------------------------------------------------------ */

void frond_synth_leaf_defaults(frond_synth_leaf_options *o)
{
  if (!o) return;
  memset(o, 0, sizeof *o);
  o->points = 4000;
  o->length = 80;
  o->width = 45;
  o->fold = 0.12;
  o->bend = 0.004;
  o->wave = 0.03;
  o->waves = 7;
  o->undulation = 0.6;
  o->noise = 0.005;
  o->outliers = 3;
  o->petiole = 0;
  o->tilt = 25;
  o->seed = 1;
}

#define SIZE_MAX_MM 1e6

static frond_status check_options(const frond_synth_leaf_options *o, frond_error *err)
{
  if (o->points < 100 || o->points > 10000000)
    return frond__fail(err, FROND_ERR_INVALID, "points must be 100..10^7, got %lld",
                       (long long)o->points);
  if (!(o->length > 0 && o->length <= SIZE_MAX_MM))
    return frond__fail(err, FROND_ERR_INVALID, "length must be in (0, 1e6] mm, got %g",
                       o->length);
  if (!(o->width > 0 && o->width <= SIZE_MAX_MM))
    return frond__fail(err, FROND_ERR_INVALID, "width must be in (0, 1e6] mm, got %g",
                       o->width);
  if (!isfinite(o->fold))
    return frond__fail(err, FROND_ERR_INVALID, "fold must be finite");
  if (!isfinite(o->bend))
    return frond__fail(err, FROND_ERR_INVALID, "bend must be finite");
  if (!(o->curl >= 0 && isfinite(o->curl)))
    return frond__fail(err, FROND_ERR_INVALID,
                       "curl must be a finite radius >= 0 mm (0: no roll), got %g", o->curl);
  if (!(o->wave >= 0 && o->wave <= 0.5))
    return frond__fail(err, FROND_ERR_INVALID, "wave must be in [0, 0.5], got %g",
                       o->wave);
  if (o->waves < 0 || o->waves > 1000)
    return frond__fail(err, FROND_ERR_INVALID, "waves must be 0..1000, got %d", o->waves);
  if (!(o->undulation >= 0 && o->undulation <= SIZE_MAX_MM))
    return frond__fail(err, FROND_ERR_INVALID, "undulation must be >= 0, got %g",
                       o->undulation);
  if (!(o->noise >= 0 && o->noise <= 0.2))
    return frond__fail(err, FROND_ERR_INVALID, "noise must be in [0, 0.2], got %g",
                       o->noise);
  if (o->outliers < 0 || o->outliers > 10000000)
    return frond__fail(err, FROND_ERR_INVALID, "outliers must be 0..10^7, got %lld",
                       (long long)o->outliers);
  if (!(o->petiole >= 0 && o->petiole <= 10 * o->length))
    return frond__fail(err, FROND_ERR_INVALID,
                       "petiole must be in [0, 10 x length], got %g", o->petiole);
  if (!(o->tilt >= -90 && o->tilt <= 90))
    return frond__fail(err, FROND_ERR_INVALID, "tilt must be in [-90, 90] degrees, got %g",
                       o->tilt);
  return FROND_OK;
}

/* The roll must leave a leaf: P is one-to-one and regular where every point
 * keeps a positive distance R - z from the axis and no margin turns half a
 * turn (|y| / R < pi).  Both hold with room to spare:
 *  - hw / R <= 0.9 pi: each margin turns at most 162 degrees, and the two
 *    stay 36 degrees of the cylinder apart;
 *  - R >= 2 max z.  The axis is at height R above the leaf plane z = 0, not
 *    above the local midrib (which the bend and the undulation raise), so the
 *    bound is on the height itself.  The roll scales lengths across the
 *    midrib by s = 1 - z / R (the area element); s >= 1/2 keeps that within a
 *    factor 2 and the rolled blade's curvature across, 1 / (R - z) where it
 *    is level, within 2 / R, well away from s = 0, where the blade would pinch
 *    onto the axis and turn inside out.  With the default shape (max z 3.8 to
 *    4.2 mm for seeds 1 to 10) the turn mostly binds: R >= about 8.2 mm. */
static frond_status check_roll(const leaf_model *m, const leaf_survey *sv, frond_error *err)
{
  double R = m->roll;
  if (R == 0) return FROND_OK;
  if (!(sv->hwmax <= MAX_TURN * R))
    return frond__fail(err, FROND_ERR_INVALID,
                       "curl %g mm rolls too tight: the margin %.3g mm from the midrib would "
                       "turn by %.0f degrees (at most %.0f: curl >= %.3g mm)",
                       R, sv->hwmax, sv->hwmax / R * 180 / PI, MAX_TURN * 180 / PI,
                       sv->hwmax / MAX_TURN);
  if (!(2 * sv->zmax <= R))
    return frond__fail(err, FROND_ERR_INVALID,
                       "curl %g mm rolls too tight: the leaf rises %.3g mm above its plane and "
                       "the roll's radius must be at least twice that (curl >= %.3g mm)",
                       R, sv->zmax, 2 * sv->zmax);
  return FROND_OK;
}

/* The options checked and the model made: the ranges, then the shape (a
 * height field over the leaf plane before the roll, and a roll that does not
 * fold the blade onto itself). */
static frond_status checked_model(const frond_synth_leaf_options *o, leaf_model *m,
                                  leaf_survey *sv, frond_error *err)
{
  frond_status st = check_options(o, err);
  if (st) return st;
  model_init(m, o);
  *sv = survey(m);
  if (!(sv->slope <= MAX_GRADIENT))
    return frond__fail(err, FROND_ERR_INVALID,
                       "the blade's slope reaches %.3g (> %g): fold, bend or "
                       "undulation too large for a height field over the leaf plane",
                       sv->slope, MAX_GRADIENT);
  return check_roll(m, sv, err);
}

/* The roll P of a leaf-frame point, in place.  R - (R - z) cos th is computed
 * as 2 R sin^2(th/2) + z cos th: the same value, without the cancellation
 * that would leave only ~1e-7 mm of z when R is 1e9 mm. */
static void roll_point(double R, double *p)
{
  double th = p[1] / R, r = R - p[2], h = sin(0.5 * th);
  p[1] = r * sin(th);
  p[2] = 2 * R * h * h + p[2] * cos(th);
}

/* ---- the scan ---------------------------------------------------------------------- */

/* Keep k of the n items in order (Knuth's selection sampling, algorithm S). */
static void select_k(rng *r, frond_index n, frond_index k, unsigned char *keep)
{
  for (frond_index i = 0; i < n; i++) {
    if ((double)(n - i) * rng_uniform(r) < (double)k) {
      keep[i] = 1;
      k--;
    } else {
      keep[i] = 0;
    }
  }
}

static void rotation(rng *r, double tilt_deg, double R[9])
{
  double alpha = 2 * PI * rng_uniform(r), psi = 2 * PI * rng_uniform(r);
  double t = tilt_deg * PI / 180, c = cos(t), s = sin(t);
  double k[3] = {cos(alpha), sin(alpha), 0};
  /* Rodrigues: A = c I + s [k]x + (1 - c) k k^T */
  double A[9] = {c + (1 - c) * k[0] * k[0], (1 - c) * k[0] * k[1], s * k[1],
                 (1 - c) * k[0] * k[1],     c + (1 - c) * k[1] * k[1], -s * k[0],
                 -s * k[1],                 s * k[0],                  c};
  double cz = cos(psi), sz = sin(psi);
  double Z[9] = {cz, -sz, 0, sz, cz, 0, 0, 0, 1};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double v = 0;
      for (int l = 0; l < 3; l++) v += Z[3 * i + l] * A[3 * l + j];
      R[3 * i + j] = v;
    }
}

frond_status frond_synth_leaf(const frond_synth_leaf_options *o, frond_index *n, double **xyz,
                              double **truth, double *sigma, frond_error *err)
{
  if (n) *n = 0;
  if (xyz) *xyz = NULL;
  if (truth) *truth = NULL;
  if (sigma) *sigma = 0;
  if (!o || !n || !xyz || !truth || !sigma)
    return frond__fail(err, FROND_ERR_INVALID, "NULL argument");
  leaf_model m;
  leaf_survey sv;
  frond_status st = checked_model(o, &m, &sv, err);
  if (st) return st;

  /* The scanner: line spacing from the blade's area, refined until the blade
   * gets enough points. */
  rng rs;
  rng_seed(&rs, o->seed, STREAM_SAMPLE);
  double theta = (rng_uniform(&rs) - 0.5) * (40 * PI / 180);
  scanner sc;
  sc.nrm[0] = cos(theta);
  sc.nrm[1] = sin(theta);
  sc.dir[0] = -sc.nrm[1];
  sc.dir[1] = sc.nrm[0];
  double hwmax = 0.5 * o->width * (1 + o->wave);
  double area = blade_area(&m);
  sc.h = sqrt(2 * area / (double)o->points);
  sc.cx = 0.5 * (o->length - o->petiole);
  sc.radius = 0.5 * hypot(o->length + o->petiole, 2 * hwmax) + sc.h;
  frond_index nb = 0, np = 0;
  for (int pass = 0;; pass++) {
    sweep(&m, &sc, rs, &nb, &np, NULL);
    if (nb >= o->points) break;
    if (pass == 60)
      return frond__fail(err, FROND_ERR_INVALID, "cannot place %lld points",
                         (long long)o->points);
    double f = nb > 0 ? sqrt((double)nb / (double)o->points) : 0.5;
    sc.h *= fmin(0.995 * f, 0.999);
  }

  frond_index total = o->points + np + o->outliers;
  double *pts = frond__malloc_array(2 * (nb + np), sizeof *pts);
  unsigned char *kind = frond__malloc_array(nb + np, 1);
  unsigned char *keep = frond__malloc_array(nb, 1);
  unsigned char *is_out = frond__malloc_array(total, 1);
  double *X = frond__malloc_array(3 * total, sizeof *X);
  double *T = frond__malloc_array(3 * total, sizeof *T);
  if (!pts || !kind || !keep || !is_out || !X || !T) {
    free(pts);
    free(kind);
    free(keep);
    free(is_out);
    free(X);
    free(T);
    return frond__fail(err, FROND_ERR_NOMEM, "out of memory for %lld points",
                       (long long)total);
  }
  sweep_out so = {pts, kind};
  frond_index nb2, np2;
  sweep(&m, &sc, rs, &nb2, &np2, &so);

  rng rsel, rout, rnoise, rmot;
  rng_seed(&rsel, o->seed, STREAM_SELECT);
  rng_seed(&rout, o->seed, STREAM_OUTLIER);
  rng_seed(&rnoise, o->seed, STREAM_NOISE);
  rng_seed(&rmot, o->seed, STREAM_MOTION);
  select_k(&rsel, nb, o->points, keep);
  select_k(&rout, total, o->outliers, is_out);

  /* True points in the leaf frame, in scan order with the outliers' slots
   * left for later. */
  double zmin = INFINITY, zmax = -INFINITY;
  frond_index slot = 0, ib = 0;
  for (frond_index i = 0; i < nb + np; i++) {
    int blade = kind[i] == 0;
    if (blade && !keep[ib++]) continue;
    while (is_out[slot]) slot++;
    double x = pts[2 * i], y = pts[2 * i + 1];
    double z = blade ? blade_z(&m, x, y, NULL) : petiole_z(&m, x, y);
    if (blade) {
      zmin = fmin(zmin, z);
      zmax = fmax(zmax, z);
    }
    T[3 * slot] = x;
    T[3 * slot + 1] = y;
    T[3 * slot + 2] = z;
    slot++;
  }
  free(pts);
  free(kind);
  free(keep);

  double sd = o->noise * (zmax - zmin);
  double c0[3] = {0.5 * o->length, 0, 0};
  for (frond_index i = 0; i < total; i++) {
    if (is_out[i]) {
      /* uniform direction on the sphere, 2..8 leaf lengths out */
      double zc = 2 * rng_uniform(&rout) - 1, ph = 2 * PI * rng_uniform(&rout);
      double rad = o->length * (2 + 6 * rng_uniform(&rout)), s = sqrt(fmax(0, 1 - zc * zc));
      X[3 * i] = c0[0] + rad * s * cos(ph);
      X[3 * i + 1] = c0[1] + rad * s * sin(ph);
      X[3 * i + 2] = c0[2] + rad * zc;
      T[3 * i] = T[3 * i + 1] = T[3 * i + 2] = NAN;
    } else {
      X[3 * i] = T[3 * i];
      X[3 * i + 1] = T[3 * i + 1];
      X[3 * i + 2] = T[3 * i + 2] + sd * rng_normal(&rnoise);
    }
  }
  /* the roll after the noise: the error stays along the rolled leaf's z */
  if (m.roll > 0)
    for (frond_index i = 0; i < total; i++)
      if (!is_out[i]) {
        roll_point(m.roll, X + 3 * i);
        roll_point(m.roll, T + 3 * i);
      }
  free(is_out);

  double R[9], tr[3];
  rotation(&rmot, o->tilt, R);
  for (int k = 0; k < 3; k++) tr[k] = 100 + 200 * rng_uniform(&rmot);
  for (frond_index i = 0; i < total; i++)
    for (int which = 0; which < 2; which++) {
      double *p = (which ? T : X) + 3 * i;
      if (isnan(p[0])) continue;
      double q[3] = {p[0] - c0[0], p[1] - c0[1], p[2] - c0[2]};
      for (int k = 0; k < 3; k++)
        p[k] = R[3 * k] * q[0] + R[3 * k + 1] * q[1] + R[3 * k + 2] * q[2] + tr[k];
    }

  *n = total;
  *xyz = X;
  *truth = T;
  *sigma = sd;
  return FROND_OK;
}

/* ---- the true area --------------------------------------------------------------- */

/* Gauss-Legendre nodes and weights of order n on [0, 1]: Newton's method on
 * P_n from the usual cosine guesses, converged to rounding. */
static void gauss_legendre(int n, double *t, double *w)
{
  for (int i = 0; i < (n + 1) / 2; i++) {
    double x = cos(PI * (i + 0.75) / (n + 0.5)), dp = 1;
    for (int it = 0; it < 100; it++) {
      double p0 = 1, p1 = 0;
      for (int k = 1; k <= n; k++) {
        double p2 = p1;
        p1 = p0;
        p0 = ((2 * k - 1) * x * p1 - (k - 1) * p2) / k;
      }
      dp = n * (x * p0 - p1) / (x * x - 1);
      double dx = p0 / dp;
      x -= dx;
      if (fabs(dx) <= 1e-16) break;
    }
    t[i] = 0.5 * (1 - x);
    t[n - 1 - i] = 0.5 * (1 + x);
    w[i] = w[n - 1 - i] = 1 / ((1 - x * x) * dp * dp);
  }
}

/* The blade's area element |P_x x P_y| (the top comment). */
static double area_element(const leaf_model *m, double x, double y)
{
  double g[2], z = blade_z(m, x, y, g);
  double s = m->roll > 0 ? 1 - z / m->roll : 1;
  return sqrt(s * s * (1 + g[0] * g[0]) + g[1] * g[1]);
}

/* The composite rule: Gauss orders and panel counts. */
enum { AREA_QMAX = 16 };
typedef struct area_rule {
  int base, main, ny;   /* panels: base and rest of [0, L], each side of the midrib */
  int qx, qy;           /* Gauss orders */
  double tx[AREA_QMAX], wx[AREA_QMAX], ty[AREA_QMAX], wy[AREA_QMAX];
} area_rule;

/* The panels grow with the waves the integrand meets (at least 4 panels, a
 * quarter wave each, which an 8-point Gauss rule integrates to ~1e-15) and
 * with refine.  Across the blade, the waves of the undulation: their lengths
 * scale with the blade's length, so a blade much wider than long meets many.
 * Along it, the margin's own waves, the undulation's along x, and the
 * undulation's across that the margin sweeps through as the half-width
 * changes (its total variation times k_y), since the slice integral's end
 * runs through them.  At refine 1 the rule is converged to 1e-10 or better
 * on every shape tried (tests: area_converges), at about 5e5 evaluations of
 * the area element for the default leaf.  Shapes so wavy that the rule would
 * need more than AREA_BUDGET evaluations (a blade many times wider than long,
 * undulating, with hundreds of margin waves) get fewer panels, in proportion:
 * returns 1 then, 0 when the rule is the full one. */
#define AREA_BUDGET 5e7 /* evaluations at refine 1: about 2 s */
static int area_rule_init(area_rule *r, const leaf_model *m, const leaf_survey *sv, int refine,
                          double *along, double *across)
{
  double kx = 0, ky = 0;
  for (int k = 0; k < NUND; k++) {
    /* a term whose slope and height change the area element by < 1e-12 is
     * no wave to resolve */
    double kk = hypot(m->ukx[k], m->uky[k]);
    if (m->ua[k] * (kk + (m->roll > 0 ? 1 / m->roll : 0)) > 1e-12) {
      kx = fmax(kx, fabs(m->ukx[k]));
      ky = fmax(ky, fabs(m->uky[k]));
    }
  }
  *across = sv->hwmax * ky / (2 * PI);
  *along = m->waves + (m->L * kx + sv->hwvar * ky) / (2 * PI);
  r->qx = 8;
  r->qy = 10;
  double nb = 40 + 2 * *along, nm = 400 + 4 * *along, ny = 4 + 4 * *across;
  double work = (nb + nm) * r->qx * 2 * ny * r->qy;
  double f = work > AREA_BUDGET ? sqrt(AREA_BUDGET / work) : 1; /* x and y alike */
  r->base = refine * (int)ceil(f * nb);
  r->main = refine * (int)ceil(f * nm);
  r->ny = refine * (int)ceil(f * ny);
  gauss_legendre(r->qx, r->tx, r->wx);
  gauss_legendre(r->qy, r->ty, r->wy);
  return f < 1;
}

/* The integral across the blade at x.  Each side of the midrib on its own:
 * the fold's sqrt(y^2 + d^2) bends sharply at y = 0, so the panels end there
 * and its complex singularities (y = +-i d) lie off their ends, at a
 * distance; the panels are graded, (j / ny)^2 of the half-width, for the same
 * reason. */
static double area_slice(const leaf_model *m, const area_rule *r, double x)
{
  double s = 0;
  for (int side = 0; side < 2; side++) {
    double hw = half_width(m, x, side), sign = side ? 1 : -1;
    if (!(hw > 0)) continue;
    for (int j = 0; j < r->ny; j++) {
      double a = (double)j / r->ny, b = (double)(j + 1) / r->ny;
      double y0 = hw * a * a, h = hw * (b * b - a * a);
      for (int k = 0; k < r->qy; k++)
        s += h * r->wy[k] * area_element(m, x, sign * (y0 + h * r->ty[k]));
    }
  }
  return s;
}

/* The blade's area.  On [0, xb] x = xb u^5: the half-width grows like x^0.6 at
 * the base, an unbounded slope that would cost the Gauss rule its order, and
 * x^0.6 = xb^0.6 u^3 makes the slice integral a smooth function of u
 * (dx = 5 xb u^4 du).  The rest in equal panels; the tip, where the
 * half-width goes to 0 like L - x, needs nothing special. */
static double blade_true_area(const leaf_model *m, const area_rule *r)
{
  double xb = 0.1 * m->L, sum = 0;
  for (int i = 0; i < r->base; i++)
    for (int k = 0; k < r->qx; k++) {
      double u = (i + r->tx[k]) / r->base, u4 = u * u * u * u;
      sum += r->wx[k] / r->base * 5 * xb * u4 * area_slice(m, r, xb * u4 * u);
    }
  double h = (m->L - xb) / r->main;
  for (int i = 0; i < r->main; i++)
    for (int k = 0; k < r->qx; k++)
      sum += h * r->wx[k] * area_slice(m, r, xb + h * (i + r->tx[k]));
  return sum;
}

frond_status frond__synth_leaf_area_refined(const frond_synth_leaf_options *o, int refine,
                                            double *area, frond_error *err)
{
  if (area) *area = NAN;
  if (!o || !area) return frond__fail(err, FROND_ERR_INVALID, "NULL argument");
  if (refine < 1 || refine > 64)
    return frond__fail(err, FROND_ERR_INVALID, "refine must be 1..64, got %d", refine);
  leaf_model m;
  leaf_survey sv;
  frond_status st = checked_model(o, &m, &sv, err);
  if (st) return st;
  area_rule r;
  double along, across;
  int capped = area_rule_init(&r, &m, &sv, refine, &along, &across);
  *area = blade_true_area(&m, &r);
  if (capped)
    return frond__fail(err, FROND_WARN_NOT_CONVERGED,
                       "the area's quadrature stopped at its limit of %.0e evaluations (the "
                       "area element meets %.3g waves along the blade and %.3g across it): "
                       "it may be off by more than 1e-9",
                       AREA_BUDGET, along, across);
  return FROND_OK;
}

frond_status frond_synth_leaf_area(const frond_synth_leaf_options *o, double *area,
                                   frond_error *err)
{
  return frond__synth_leaf_area_refined(o, 1, area, err);
}
