/* Odd polyharmonic splines r^k, k = 3, 5, 7.
 *
 * phi'/r = k r^{k-2}, phi'' = k(k-1) r^{k-2}, lap = k^2 r^{k-2}: all
 * vanish at r = 0, so no special case is needed.  r^k is conditionally
 * positive definite of order ceil(k/2) with sign (-1)^ceil(k/2), which gives
 * the min_degree and sign fields below.  The scale c is ignored. */
#include "kernel_impl.h"

static inline double phs3_core_phi(double r, double c) { return r * r * r; }
static inline double phs3_core_dphi_over_r(double r, double c) { return 3.0 * r; }
static inline double phs3_core_d2phi(double r, double c) { return 6.0 * r; }
static inline double phs3_core_lap(double r, double c) { return 9.0 * r; }

static inline double phs5_core_phi(double r, double c)
{
  double r2 = r * r;
  return r2 * r2 * r;
}
static inline double phs5_core_dphi_over_r(double r, double c) { return 5.0 * r * r * r; }
static inline double phs5_core_d2phi(double r, double c) { return 20.0 * r * r * r; }
static inline double phs5_core_lap(double r, double c) { return 25.0 * r * r * r; }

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
