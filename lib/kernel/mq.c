/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Hardy's multiquadric sqrt(c^2 + r^2).
 *
 * With q = c^2 + r^2 every derivative is a rational function of q, so the
 * cores take r^2 and the block form needs no square root beyond sqrt(q). */
#include "kernel_impl.h"

static inline double mq_core_phi(double r2, double c) { return sqrt(c * c + r2); }

static inline double mq_core_dphi_over_r(double r2, double c) { return 1.0 / sqrt(c * c + r2); }

/* phi'' = c^2 / q^{3/2}: written without the r^2/q^{3/2} cancellation of the
 * textbook form 1/q^{1/2} - r^2/q^{3/2}. */
static inline double mq_core_d2phi(double r2, double c)
{
  double c2 = c * c, q = c2 + r2;
  return c2 / (q * sqrt(q));
}

static inline double mq_core_lap(double r2, double c)
{
  double c2 = c * c, q = c2 + r2;
  return (2.0 * c2 + r2) / (q * sqrt(q));
}

/* (phi'' - phi'/r) / r^2 = (c^2 - q) / (r^2 q^{3/2}) = -1 / q^{3/2}: the r^2
 * cancels in closed form, so there is nothing to lose at r -> 0. */
static inline double mq_core_d2mix(double r2, double c)
{
  double q = c * c + r2;
  return -1.0 / (q * sqrt(q));
}

FROND__KERNEL_FROM_R2(mq)

/* -MQ is conditionally positive definite of order 1, hence sign -1 and the
 * constant in the polynomial part. */
static const frond_kernel mq_kernel = {
  .name = "mq",
  .formula = "sqrt(c^2 + r^2)",
  .min_degree = 0,
  .uses_c = 1,
  .compact = 0,
  .positive_definite = 0,
  .sign = -1,
  FROND__KERNEL_FUNCTIONS(mq),
};

const frond_kernel *const frond_kernel_mq = &mq_kernel;
