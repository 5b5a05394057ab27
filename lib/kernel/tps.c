/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Duchon's thin-plate spline r^2 log r, written as (r^2/2) log(r^2) so that
 * the block form works on squared distances without a square root.
 *
 * The kernel is singular at r = 0 in its derivatives, and each core returns
 * a finite convention there:
 *   phi(0) = 0             the true limit;
 *   phi'(r)/r at 0 = 0     2 log r + 1 diverges, but it multiplies x - y = 0,
 *                          and the true gradient of phi(|x - y|) at x = y is 0;
 *   phi''(0) = 0           2 log r + 3 diverges (no finite limit);
 *   lap(0) = 0             4 log r + 4 diverges (no finite limit): the
 *                          Laplacian of the TPS is truly singular at its centre,
 *                          so 0 only keeps collocation matrices finite;
 *   d2mix(0) = 0           2 / r^2 diverges, and d2mix x_i x_j = 2 x_i x_j / r^2
 *                          has no limit (it depends on the direction): the
 *                          Hessian is singular at the centre like the Laplacian.
 * The scale c is ignored. */
#include "kernel_impl.h"

static inline double tps_core_phi(double r2, double c)
{
  return r2 == 0.0 ? 0.0 : 0.5 * r2 * log(r2);
}

static inline double tps_core_dphi_over_r(double r2, double c)
{
  return r2 == 0.0 ? 0.0 : log(r2) + 1.0;
}

static inline double tps_core_d2phi(double r2, double c)
{
  return r2 == 0.0 ? 0.0 : log(r2) + 3.0;
}

static inline double tps_core_lap(double r2, double c)
{
  return r2 == 0.0 ? 0.0 : 2.0 * log(r2) + 4.0;
}

/* phi'' - phi'/r = 2 exactly, so d2mix = 2 / r^2; at 0 see the header. */
static inline double tps_core_d2mix(double r2, double c)
{
  return r2 == 0.0 ? 0.0 : 2.0 / r2;
}

FROND__KERNEL_FROM_R2(tps)

/* r^2 log r is conditionally positive definite of order 2 with sign +1. */
static const frond_kernel tps_kernel = {
  .name = "tps",
  .formula = "r^2 log r",
  .min_degree = 1,
  .uses_c = 0,
  .compact = 0,
  .positive_definite = 0,
  .sign = 1,
  FROND__KERNEL_FUNCTIONS(tps),
};

const frond_kernel *const frond_kernel_tps = &tps_kernel;
