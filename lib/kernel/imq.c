/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Inverse multiquadric 1 / sqrt(c^2 + r^2), positive definite in every
 * dimension.  Like MQ, the derivatives are powers of q = c^2 + r^2. */
#include "kernel_impl.h"

static inline double imq_core_phi(double r2, double c) { return 1.0 / sqrt(c * c + r2); }

static inline double imq_core_dphi_over_r(double r2, double c)
{
  double q = c * c + r2;
  return -1.0 / (q * sqrt(q));
}

static inline double imq_core_d2phi(double r2, double c)
{
  double c2 = c * c, q = c2 + r2;
  return (2.0 * r2 - c2) / (q * q * sqrt(q));
}

static inline double imq_core_lap(double r2, double c)
{
  double c2 = c * c, q = c2 + r2;
  return (r2 - 2.0 * c2) / (q * q * sqrt(q));
}

/* (phi'' - phi'/r) / r^2 = 3 r^2 / (r^2 q^{5/2}) = 3 / q^{5/2}. */
static inline double imq_core_d2mix(double r2, double c)
{
  double q = c * c + r2;
  return 3.0 / (q * q * sqrt(q));
}

FROND__KERNEL_FROM_R2(imq)

static const frond_kernel imq_kernel = {
  .name = "imq",
  .formula = "1 / sqrt(c^2 + r^2)",
  .min_degree = -1,
  .uses_c = 1,
  .compact = 0,
  .positive_definite = 1,
  .sign = 1,
  FROND__KERNEL_FUNCTIONS(imq),
};

const frond_kernel *const frond_kernel_imq = &imq_kernel;
