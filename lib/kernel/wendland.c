/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Wendland's compactly supported functions phi_{3,k}, k = 1, 2, 3 (C2, C4,
 * C6), with support radius c and s = r/c; positive definite in up to three
 * dimensions.  The polynomials are the standard unnormalised ones
 * (phi(0) = 1, 3, 1).
 *
 * Each derivative keeps its factor (1-s)^j explicit, so phi'/r has no 0/0 at
 * r = 0 and every function is exactly 0 for r >= c.  t = max(1 - s, 0) rather
 * than a branch on s keeps the block loops free of control flow. */
#include "kernel_impl.h"

static inline double wendland_t(double s)
{
  double t = 1.0 - s;
  return t > 0.0 ? t : 0.0;
}

/* C2: (1-s)^4 (4s+1); d/ds = -20 s (1-s)^3. */
static inline double wc2_core_phi(double r, double c)
{
  double s = r / c, t = wendland_t(s), t2 = t * t;
  return t2 * t2 * (4.0 * s + 1.0);
}

static inline double wc2_core_dphi_over_r(double r, double c)
{
  double s = r / c, t = wendland_t(s);
  return -20.0 * t * t * t / (c * c);
}

static inline double wc2_core_d2phi(double r, double c)
{
  double s = r / c, t = wendland_t(s);
  return -20.0 * t * t * (1.0 - 4.0 * s) / (c * c);
}

static inline double wc2_core_lap(double r, double c)
{
  double s = r / c, t = wendland_t(s);
  return -20.0 * t * t * (2.0 - 5.0 * s) / (c * c);
}

/* (phi'' - phi'/r) / r^2 = 60 s t^2 / (c^2 r^2) = 60 t^2 / (c^3 r): C2 has an
 * s^3 term, so this diverges like PHS r^3's 3/r, while its Hessian term
 * 60 x_i x_j t^2 / (c^3 r) tends to 0: d2mix(0) = 0 (kernel.h).  Divided in
 * turn rather than by c^3 r, whose product can underflow. */
static inline double wc2_core_d2mix(double r, double c)
{
  double s = r / c, t = wendland_t(s);
  return r > 0.0 ? 60.0 * t * t / c / c / c / r : 0.0;
}

/* C4: (1-s)^6 (35s^2+18s+3); d/ds = -56 s (1-s)^5 (5s+1). */
static inline double wc4_core_phi(double r, double c)
{
  double s = r / c, t = wendland_t(s), t2 = t * t;
  return t2 * t2 * t2 * ((35.0 * s + 18.0) * s + 3.0);
}

static inline double wc4_core_dphi_over_r(double r, double c)
{
  double s = r / c, t = wendland_t(s), t2 = t * t;
  return -56.0 * t2 * t2 * t * (5.0 * s + 1.0) / (c * c);
}

static inline double wc4_core_d2phi(double r, double c)
{
  double s = r / c, t = wendland_t(s), t2 = t * t;
  return -56.0 * t2 * t2 * ((-35.0 * s + 4.0) * s + 1.0) / (c * c);
}

static inline double wc4_core_lap(double r, double c)
{
  double s = r / c, t = wendland_t(s), t2 = t * t;
  return -112.0 * t2 * t2 * ((-20.0 * s + 4.0) * s + 1.0) / (c * c);
}

/* (phi'' - phi'/r) / r^2 = 1680 s^2 t^4 / (c^2 r^2) = 1680 t^4 / c^4. */
static inline double wc4_core_d2mix(double r, double c)
{
  double s = r / c, t = wendland_t(s), t2 = t * t, c2 = c * c;
  return 1680.0 * t2 * t2 / (c2 * c2);
}

/* C6: (1-s)^8 (32s^3+25s^2+8s+1); d/ds = -22 s (1-s)^7 (16s^2+7s+1). */
static inline double wc6_core_phi(double r, double c)
{
  double s = r / c, t = wendland_t(s), t2 = t * t, t4 = t2 * t2;
  return t4 * t4 * (((32.0 * s + 25.0) * s + 8.0) * s + 1.0);
}

static inline double wc6_core_dphi_over_r(double r, double c)
{
  double s = r / c, t = wendland_t(s), t2 = t * t;
  return -22.0 * t2 * t2 * t2 * t * ((16.0 * s + 7.0) * s + 1.0) / (c * c);
}

static inline double wc6_core_d2phi(double r, double c)
{
  double s = r / c, t = wendland_t(s), t2 = t * t;
  return -22.0 * t2 * t2 * t2 * (((-160.0 * s - 15.0) * s + 6.0) * s + 1.0) / (c * c);
}

static inline double wc6_core_lap(double r, double c)
{
  double s = r / c, t = wendland_t(s), t2 = t * t;
  return -44.0 * t2 * t2 * t2 * (((-88.0 * s - 3.0) * s + 6.0) * s + 1.0) / (c * c);
}

/* (phi'' - phi'/r) / r^2 = 528 s^2 t^6 (6s + 1) / (c^2 r^2) = 528 t^6 (6s + 1) / c^4. */
static inline double wc6_core_d2mix(double r, double c)
{
  double s = r / c, t = wendland_t(s), t2 = t * t, c2 = c * c;
  return 528.0 * t2 * t2 * t2 * (6.0 * s + 1.0) / (c2 * c2);
}

FROND__KERNEL_FROM_R(wc2)
FROND__KERNEL_FROM_R(wc4)
FROND__KERNEL_FROM_R(wc6)

static const frond_kernel wendland_c2_kernel = {
  .name = "wendland-c2",
  .formula = "(1 - r/c)^4_+ (4 r/c + 1)",
  .min_degree = -1,
  .uses_c = 1,
  .compact = 1,
  .positive_definite = 1,
  .sign = 1,
  FROND__KERNEL_FUNCTIONS(wc2),
};

static const frond_kernel wendland_c4_kernel = {
  .name = "wendland-c4",
  .formula = "(1 - r/c)^6_+ (35 (r/c)^2 + 18 r/c + 3)",
  .min_degree = -1,
  .uses_c = 1,
  .compact = 1,
  .positive_definite = 1,
  .sign = 1,
  FROND__KERNEL_FUNCTIONS(wc4),
};

static const frond_kernel wendland_c6_kernel = {
  .name = "wendland-c6",
  .formula = "(1 - r/c)^8_+ (32 (r/c)^3 + 25 (r/c)^2 + 8 r/c + 1)",
  .min_degree = -1,
  .uses_c = 1,
  .compact = 1,
  .positive_definite = 1,
  .sign = 1,
  FROND__KERNEL_FUNCTIONS(wc6),
};

const frond_kernel *const frond_kernel_wendland_c2 = &wendland_c2_kernel;
const frond_kernel *const frond_kernel_wendland_c4 = &wendland_c4_kernel;
const frond_kernel *const frond_kernel_wendland_c6 = &wendland_c6_kernel;
