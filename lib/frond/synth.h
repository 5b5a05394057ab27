/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Synthetic leaf scans with a known true surface.
 *
 * A virtual leaf in its own frame (x along the midrib from the petiole to
 * the tip, y across, z up): an ovate outline with a wavy margin, a V-shaped
 * fold along the midrib, a bend of the blade towards the tip and across, a
 * gentle random undulation, optionally rolled around the midrib onto a
 * cylinder (curl), sampled by a virtual line scanner (parallel scan lines
 * with jitter along them), given normal noise along z, a few gross outliers,
 * an optional petiole, and finally moved by a rigid motion into "scanner"
 * coordinates.  Every random choice comes from the seed, so a seed
 * reproduces a scan on every machine (private xoshiro256** streams, no
 * global state; the coordinates go through libm, so another C library may
 * change their last bit).  The formulas and constants are written out at the
 * top of lib/leaf/synth.c. */
/**
 * @file frond/synth.h
 * @brief Synthetic leaf scans with a known true surface (what `frond
 *        synth-leaf` writes).
 *
 * A virtual leaf in its own frame (x along the midrib from the petiole to
 * the tip, y across, z up): an ovate outline with a wavy margin, a V-shaped
 * fold along the midrib, a bend of the blade towards the tip and across, a
 * gentle random undulation, optionally rolled around the midrib onto a
 * cylinder (curl), sampled by a virtual line scanner (parallel scan lines
 * with jitter along them), given normal noise along z, a few gross outliers,
 * an optional petiole, and finally moved by a rigid motion into "scanner"
 * coordinates.  Every random choice comes from the seed, so a seed
 * reproduces a scan on every machine (private xoshiro256** streams, no
 * global state; the coordinates go through libm, so another C library may
 * change their last bit).  The formulas and constants are written out at the
 * top of lib/leaf/synth.c.
 */
#ifndef FROND_SYNTH_H
#define FROND_SYNTH_H

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief The virtual leaf and scanner; start from frond_synth_leaf_defaults(). */
typedef struct frond_synth_leaf_options {
  frond_index points;   /**< scan points on the blade, 100..10^7 (default 4000) */
  double length;        /**< blade length, mm, in (0, 1e6] (default 80) */
  double width;         /**< blade width at its widest, mm, in (0, 1e6] (default 45) */
  double fold;          /**< midrib fold: rise of the margin per unit |y| (default 0.12) */
  double bend;          /**< curvature of the blade along the midrib, 1/mm (default 0.004) */
  double curl;          /**< radius of a roll of the blade around its midrib, mm: the leaf
                             wrapped onto a cylinder of that radius, its axis parallel to
                             the midrib and that high above it, the margins curling up;
                             finite, >= 0 (0: no roll, the default).  Refused when the
                             roll would fold the blade onto itself: a margin turning
                             beyond 162 degrees (curl < half-width / (0.9 pi)), or curl
                             below twice the leaf's greatest height above its plane */
  double wave;          /**< margin wave amplitude relative to the local half-width, in
                             [0, 0.5] (default 0.03) */
  int waves;            /**< number of margin waves along each side, 0..1000 (default 7) */
  double undulation;    /**< amplitude of the random surface undulation, mm (default 0.6) */
  double noise;         /**< noise sigma as a fraction of the height range, in [0, 0.2]
                             (default 0.005) */
  frond_index outliers; /**< gross outliers, 0..10^7 (default 3) */
  double petiole;       /**< petiole length, mm, in [0, 10 x length] (0: none, the default) */
  double tilt;          /**< tilt of the leaf plane in the scanner frame, degrees, in
                             [-90, 90] (default 25) */
  uint64_t seed;        /**< random seed (default 1) */
} frond_synth_leaf_options;

/**
 * @brief Fill synthetic-leaf options with the defaults.
 * @param o the options; NULL does nothing
 */
void frond_synth_leaf_defaults(frond_synth_leaf_options *o);

/**
 * @brief Make a scan.
 * @param o the options
 * @param n receives the number of points (the blade's, the petiole's and
 *        the outliers)
 * @param xyz receives 3 * *n noisy points, scanner coordinates, the
 *        caller's to frond_free()
 * @param truth receives 3 * *n noiseless points they were made from (the
 *        true surface point each scan point measures), NaN for the gross
 *        outliers; the caller's to frond_free()
 * @param sigma receives the noise standard deviation in scanner units:
 *        noise times the height range of the kept blade points before the
 *        roll, so that a rolled leaf has the noise of its unrolled version
 *        (the noise is added along z before the roll, so that on a rolled
 *        leaf it lies along the cylinder's radius through the point)
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID (NULL arguments, an option out of
 *         range, fold, bend or undulation so large the leaf is not a height
 *         field over its own plane, a curl that folds the blade onto
 *         itself); #FROND_ERR_NOMEM
 *
 * Scans that differ only in curl have the same sample positions in the leaf
 * plane, noise draws and rigid motion: they differ only by the roll.
 */
frond_status frond_synth_leaf(const frond_synth_leaf_options *o, frond_index *n, double **xyz,
                              double **truth, double *sigma, frond_error *err);

/**
 * @brief The true surface area of the blade that frond_synth_leaf scans.
 *
 * The area of the blade's surface (folded, bent, undulating and rolled as
 * the options say; the petiole excluded), not of its outline: the reference
 * for a fitted surface's area.  Computed by composite Gauss-Legendre
 * quadrature of the area element over the blade's outline, to a relative
 * accuracy better than 1e-9 (5e5 evaluations, a few tens of ms, for the
 * default leaf); a rigid motion does not change it, so it is the scan's area
 * in scanner units (mm^2).  The options that only sample or move the leaf
 * (points, noise, outliers, petiole, tilt) do not change it.
 * @param o the options, checked as frond_synth_leaf checks them
 * @param area receives the area, mm^2 (NaN on failure)
 * @param err receives the message on failure or warning (may be NULL)
 * @return #FROND_OK; #FROND_WARN_NOT_CONVERGED (the area is computed, but the
 *         shape is so wavy, e.g. a blade many times wider than long with
 *         hundreds of margin waves and an undulation, that the quadrature
 *         stopped at its budget of 5e7 evaluations and the 1e-9 is not
 *         assured); #FROND_ERR_INVALID (NULL arguments, options that
 *         frond_synth_leaf refuses)
 */
frond_status frond_synth_leaf_area(const frond_synth_leaf_options *o, double *area,
                                   frond_error *err);

#ifdef __cplusplus
}
#endif
#endif
