/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Odd polyharmonic splines r^k, k = 3, 5, 7.
 *
 * phi'/r = k r^{k-2}, phi'' = k(k-1) r^{k-2}, lap = k^2 r^{k-2}: all
 * vanish at r = 0, so no special case is needed.  The Hessian's d2mix =
 * (phi'' - phi'/r) / r^2 = k(k-2) r^{k-4} is 15 r and 35 r^3 for k = 5, 7;
 * for k = 3 it is 3 / r, which diverges, but its Hessian term 3 x_i x_j / r
 * is bounded by 3 r and the Hessian of r^3 at 0 is 0: d2mix(0) = 0 makes the
 * products exact.  r^k is conditionally
 * positive definite of order ceil(k/2) with sign (-1)^ceil(k/2), which gives
 * the min_degree and sign fields below.  The scale c is ignored. */
#include "kernel_impl.h"

static inline double phs3_core_phi(double r, double c) { return r * r * r; }
static inline double phs3_core_dphi_over_r(double r, double c) { return 3.0 * r; }
static inline double phs3_core_d2phi(double r, double c) { return 6.0 * r; }
static inline double phs3_core_lap(double r, double c) { return 9.0 * r; }
static inline double phs3_core_d2mix(double r, double c) { return r > 0.0 ? 3.0 / r : 0.0; }

static inline double phs5_core_phi(double r, double c)
{
  double r2 = r * r;
  return r2 * r2 * r;
}
static inline double phs5_core_dphi_over_r(double r, double c) { return 5.0 * r * r * r; }
static inline double phs5_core_d2phi(double r, double c) { return 20.0 * r * r * r; }
static inline double phs5_core_lap(double r, double c) { return 25.0 * r * r * r; }
static inline double phs5_core_d2mix(double r, double c) { return 15.0 * r; }

static inline double phs7_core_phi(double r, double c)
{
  double r2 = r * r;
  return r2 * r2 * r2 * r;
}
static inline double phs7_core_dphi_over_r(double r, double c)
{
  double r2 = r * r;
  return 7.0 * r2 * r2 * r;
}
static inline double phs7_core_d2phi(double r, double c)
{
  double r2 = r * r;
  return 42.0 * r2 * r2 * r;
}
static inline double phs7_core_lap(double r, double c)
{
  double r2 = r * r;
  return 49.0 * r2 * r2 * r;
}
static inline double phs7_core_d2mix(double r, double c) { return 35.0 * r * r * r; }

FROND__KERNEL_FROM_R(phs3)
FROND__KERNEL_FROM_R(phs5)
FROND__KERNEL_FROM_R(phs7)

static const frond_kernel phs3_kernel = {
  .name = "phs3",
  .formula = "r^3",
  .min_degree = 1,
  .uses_c = 0,
  .compact = 0,
  .positive_definite = 0,
  .sign = 1,
  FROND__KERNEL_FUNCTIONS(phs3),
};

static const frond_kernel phs5_kernel = {
  .name = "phs5",
  .formula = "r^5",
  .min_degree = 2,
  .uses_c = 0,
  .compact = 0,
  .positive_definite = 0,
  .sign = -1,
  FROND__KERNEL_FUNCTIONS(phs5),
};

static const frond_kernel phs7_kernel = {
  .name = "phs7",
  .formula = "r^7",
  .min_degree = 3,
  .uses_c = 0,
  .compact = 0,
  .positive_definite = 0,
  .sign = 1,
  FROND__KERNEL_FUNCTIONS(phs7),
};

const frond_kernel *const frond_kernel_phs3 = &phs3_kernel;
const frond_kernel *const frond_kernel_phs5 = &phs5_kernel;
const frond_kernel *const frond_kernel_phs7 = &phs7_kernel;
