/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Private helpers shared by the kernel files; not installed.
 *
 * Each kernel file writes its four functions once, as static inline "core"
 * functions, and lets one of the macros below generate the scalar entry
 * points (argument r) and the block entry points (argument r^2) from them.
 * Keeping a single definition means the scalar and block forms cannot drift
 * apart, and inlining the core into the block loop lets the compiler hoist
 * the c-dependent constants and vectorise.
 *
 * A kernel file defines, for a prefix P,
 *   static inline double P_core_phi(double x, double c);
 *   static inline double P_core_dphi_over_r(double x, double c);
 *   static inline double P_core_d2phi(double x, double c);
 *   static inline double P_core_lap(double x, double c);
 *   static inline double P_core_d2mix(double x, double c);
 * where x is r^2 after FROND__KERNEL_FROM_R2(P) (kernels that never need r
 * itself: the block form then takes no square root) or r after
 * FROND__KERNEL_FROM_R(P) (odd powers of r, Wendland's (1 - r/c)).
 *
 * The generated block functions read r2[i] before writing out[i], so calling
 * them in place (out == r2) is safe. */
#ifndef FROND_KERNEL_IMPL_H
#define FROND_KERNEL_IMPL_H

#include <math.h>

#include "../core/internal.h"
#include "frond/kernel.h"

#if defined(__GNUC__) && !defined(__clang__)
#define FROND__IVDEP _Pragma("GCC ivdep")
#else
#define FROND__IVDEP
#endif

#define FROND__KERNEL_BLOCK(P, fn, arg)                                                         \
  FROND_VECTOR_CLONES static void P##_##fn##_block(frond_index m, const double *r2, double c,  \
                                                   double *out)                               \
  {                                                                                            \
    /* in place (out == r2) is fine elementwise: ivdep keeps it vectorised */                  \
    FROND__IVDEP                                                                               \
    for (frond_index i = 0; i < m; i++) {                                                      \
      double x = r2[i];                                                                        \
      out[i] = P##_core_##fn(arg, c);                                                          \
    }                                                                                          \
  }

#define FROND__KERNEL_SCALAR(P, fn, arg)                                                        \
  static double P##_##fn(double r, double c) { return P##_core_##fn(arg, c); }

/* Cores written in x = r^2.  The scalar form squares r; the block form passes
 * r2[i] straight through. */
#define FROND__KERNEL_FROM_R2(P)                                                                \
  FROND__KERNEL_SCALAR(P, phi, r * r)                                                          \
  FROND__KERNEL_SCALAR(P, dphi_over_r, r * r)                                                  \
  FROND__KERNEL_SCALAR(P, d2phi, r * r)                                                        \
  FROND__KERNEL_SCALAR(P, lap, r * r)                                                          \
  FROND__KERNEL_SCALAR(P, d2mix, r * r)                                                        \
  FROND__KERNEL_BLOCK(P, phi, x)                                                               \
  FROND__KERNEL_BLOCK(P, dphi_over_r, x)                                                       \
  FROND__KERNEL_BLOCK(P, lap, x)                                                               \
  FROND__KERNEL_BLOCK(P, d2mix, x)

/* Cores written in x = r.  The block form takes the square root once per
 * element. */
#define FROND__KERNEL_FROM_R(P)                                                                 \
  FROND__KERNEL_SCALAR(P, phi, r)                                                              \
  FROND__KERNEL_SCALAR(P, dphi_over_r, r)                                                      \
  FROND__KERNEL_SCALAR(P, d2phi, r)                                                            \
  FROND__KERNEL_SCALAR(P, lap, r)                                                              \
  FROND__KERNEL_SCALAR(P, d2mix, r)                                                            \
  FROND__KERNEL_BLOCK(P, phi, sqrt(x))                                                         \
  FROND__KERNEL_BLOCK(P, dphi_over_r, sqrt(x))                                                 \
  FROND__KERNEL_BLOCK(P, lap, sqrt(x))                                                         \
  FROND__KERNEL_BLOCK(P, d2mix, sqrt(x))

/* The function-pointer members of a descriptor, for a designated initialiser. */
#define FROND__KERNEL_FUNCTIONS(P)                                                              \
  .phi = P##_phi, .dphi_over_r = P##_dphi_over_r, .d2phi = P##_d2phi, .lap = P##_lap,          \
  .d2mix = P##_d2mix, .phi_block = P##_phi_block, .dphi_over_r_block = P##_dphi_over_r_block,  \
  .lap_block = P##_lap_block, .d2mix_block = P##_d2mix_block

#endif
