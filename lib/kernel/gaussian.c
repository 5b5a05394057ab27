/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Gaussian exp(-(r/c)^2), positive definite in every dimension.  It depends
 * on r only through u = r^2 / c^2, so the cores take r^2. */
#include "kernel_impl.h"

static inline double gaussian_core_phi(double r2, double c) { return exp(-r2 / (c * c)); }

static inline double gaussian_core_dphi_over_r(double r2, double c)
{
  double c2 = c * c;
  return -2.0 * exp(-r2 / c2) / c2;
}

static inline double gaussian_core_d2phi(double r2, double c)
{
  double c2 = c * c, u = r2 / c2;
  return 2.0 * exp(-u) * (2.0 * u - 1.0) / c2;
}

static inline double gaussian_core_lap(double r2, double c)
{
  double c2 = c * c, u = r2 / c2;
  return 4.0 * exp(-u) * (u - 1.0) / c2;
}

/* (phi'' - phi'/r) / r^2 = 4 u exp(-u) / (c^2 r^2) = 4 exp(-u) / c^4. */
static inline double gaussian_core_d2mix(double r2, double c)
{
  double c2 = c * c;
  return 4.0 * exp(-r2 / c2) / (c2 * c2);
}

FROND__KERNEL_FROM_R2(gaussian)

static const frond_kernel gaussian_kernel = {
  .name = "gaussian",
  .formula = "exp(-(r/c)^2)",
  .min_degree = -1,
  .uses_c = 1,
  .compact = 0,
  .positive_definite = 1,
  .sign = 1,
  FROND__KERNEL_FUNCTIONS(gaussian),
};

const frond_kernel *const frond_kernel_gaussian = &gaussian_kernel;
