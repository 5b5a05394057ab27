/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond RBF kernels: one constant descriptor table per kernel.
 *
 * A kernel is phi(r; c) with r >= 0 the distance and c a length scale
 * (ignored by the polyharmonic splines and TPS):
 *   mq          sqrt(c^2 + r^2)                 min degree 0
 *   imq         1 / sqrt(c^2 + r^2)             positive definite
 *   gaussian    exp(-(r/c)^2)                   positive definite
 *   tps         r^2 log r                       min degree 1
 *   phs3/5/7    r^3, r^5, r^7                   min degree 1, 2, 3
 *   wendland-c2 (1-r/c)^4_+ (4r/c+1)            positive definite in 2-D (and 3-D),
 *   wendland-c4 (1-r/c)^6_+ (35(r/c)^2+18r/c+3)   support radius c
 *   wendland-c6 (1-r/c)^8_+ (32(r/c)^3+25(r/c)^2+8r/c+1)
 *
 * For each kernel the table gives phi, phi'(r)/r (finite at r = 0; gradient
 * of phi(|x - y|) is (phi'(r)/r)(x - y)), phi''(r), and the 2-D Laplacian
 * phi'' + phi'/r.  Block versions take squared distances, which lets MQ,
 * IMQ and the Gaussian skip the square root and lets the compiler vectorise;
 * they may be called in place (out == r2).  c must be > 0 for the kernels
 * that use it.  TPS at r = 0: phi'/r is taken as 0 (it multiplies x - y = 0),
 * and phi'' and the Laplacian, which diverge like log r there, are defined
 * as 0; collocation at the centres needs a PHS kernel instead.
 *
 * d2mix(r) = (phi''(r) - phi'(r)/r) / r^2 completes the Hessian:
 *   d2/dx_i dx_j phi(|x|) = d2mix(r) x_i x_j + (phi'(r)/r) delta_ij,
 * whose trace is phi'' + phi'/r = lap.  Each kernel writes it in closed form
 * (no difference of the two large terms), finite at r = 0 where the limit
 * exists:
 *   mq          -1 / q^{3/2},  q = c^2 + r^2
 *   imq          3 / q^{5/2}
 *   gaussian     4 exp(-(r/c)^2) / c^4
 *   wendland-c4  1680 (1-s)^4_+ / c^4,  s = r/c
 *   wendland-c6  528 (1-s)^6_+ (6s + 1) / c^4
 *   phs5, phs7   15 r, 35 r^3
 * and, where it diverges at r = 0, a convention that keeps the Hessian right:
 *   phs3         3 / r;  wendland-c2  60 (1-s)^2_+ / (c^3 r)
 *                The Hessian term d2mix x_i x_j is 3 x_i x_j / r (resp.
 *                60 x_i x_j (1-s)^2 / (c^3 r)), bounded by 3 r and tending
 *                to 0, and the true Hessian at 0 is 0 (phs3) or
 *                -20 delta_ij / c^2 (C2, from phi'/r): d2mix(0) is defined
 *                as 0, so that every product d2mix * x_i x_j is exact there.
 *   tps          2 / r^2: the term 2 x_i x_j / r^2 stays bounded but has
 *                no limit (it depends on the direction), and phi'/r =
 *                2 log r + 1 diverges: the TPS Hessian is singular at its
 *                centre.  d2mix(0) is defined as 0, like phi''(0), phi'/r(0)
 *                and lap(0), only to keep matrices finite.
 * The block form d2mix_block takes squared distances like the others. */
/**
 * @file frond/kernel.h
 * @brief Radial basis function kernels: one constant descriptor table per
 *        kernel, found by name in a registry.
 *
 * A kernel is phi(r; c), r >= 0 the distance and c > 0 a length scale
 * (ignored by the polyharmonic splines and TPS):
 *
 * | name        | phi(r)                                  | kind |
 * |-------------|-----------------------------------------|------|
 * | mq          | sqrt(c^2 + r^2)                         | conditionally positive definite, min degree 0 |
 * | imq         | 1 / sqrt(c^2 + r^2)                     | positive definite |
 * | gaussian    | exp(-(r/c)^2)                           | positive definite |
 * | tps         | r^2 log r                               | min degree 1 |
 * | phs3, phs5, phs7 | r^3, r^5, r^7                      | min degree 1, 2, 3 |
 * | wendland-c2 | (1-r/c)^4_+ (4r/c+1)                    | positive definite in 2-D, support radius c |
 * | wendland-c4 | (1-r/c)^6_+ (35(r/c)^2+18r/c+3)         | positive definite in 2-D, support radius c |
 * | wendland-c6 | (1-r/c)^8_+ (32(r/c)^3+25(r/c)^2+8r/c+1) | positive definite in 2-D, support radius c |
 *
 * Each table gives phi, phi'(r)/r (finite at r = 0: the gradient of
 * phi(|x - y|) is (phi'(r)/r)(x - y)), phi''(r), the 2-D Laplacian
 * phi'' + phi'/r and d2mix(r) = (phi''(r) - phi'(r)/r) / r^2, which
 * completes the Hessian:
 * d2/dx_i dx_j phi(|x|) = d2mix(r) x_i x_j + (phi'(r)/r) delta_ij.
 * Where a quantity diverges at r = 0 (TPS's phi'', phi'/r and Laplacian,
 * phs3's and wendland-c2's d2mix) it is defined as 0 there, only to keep
 * matrices finite; collocation at the centres then needs a PHS kernel
 * rather than TPS.  The opening comment of this header gives every closed
 * form and convention.  The tables are constant: they may be used from any
 * number of threads.
 */
#ifndef FROND_KERNEL_H
#define FROND_KERNEL_H

#include "core.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * @brief A scalar kernel function of the distance.
 * @param r the distance, >= 0
 * @param c the length scale (> 0 for the kernels that use it)
 * @return the function's value at r
 */
typedef double (*frond_kernel_fn)(double r, double c);
/**
 * @brief A block kernel function of squared distances:
 *        `out[i] = f(sqrt(r2[i]))` for `i < m`.
 *
 * Squared distances let MQ, IMQ and the Gaussian skip the square root and
 * let the compiler vectorise; the call may be made in place
 * (`out == r2`).
 *
 * @param m the number of values
 * @param r2 m squared distances
 * @param c the length scale
 * @param out receives m values
 */
typedef void (*frond_kernel_block_fn)(frond_index m, const double *r2, double c, double *out);

/**
 * @brief A kernel's descriptor table: its name, properties and functions.
 *
 * Callers branch on the properties, never on the identity of a kernel.
 * Every function pointer is set for every registered kernel.
 */
typedef struct frond_kernel {
  const char *name;         /**< registry name: "mq", "wendland-c2", ... */
  const char *formula;      /**< human-readable formula, for --help and docs */
  int min_degree;           /**< lowest polynomial degree that makes the system
                                 uniquely solvable: the order of conditional positive
                                 definiteness minus one; -1 for positive definite kernels */
  int uses_c;               /**< 1 when c is a length scale of the kernel */
  int compact;              /**< 1 when phi vanishes for r >= c */
  int positive_definite;    /**< 1 when the plain kernel matrix is SPD (Cholesky applies) */
  int sign;                 /**< +1 or -1: sign * A (with its polynomial block) is
                                 conditionally positive definite; MQ's is -1 */
  frond_kernel_fn phi;         /**< phi(r) */
  frond_kernel_fn dphi_over_r; /**< phi'(r)/r, finite at r = 0 (TPS: 0 there) */
  frond_kernel_fn d2phi;       /**< phi''(r) (TPS: 0 at r = 0) */
  frond_kernel_fn lap;         /**< phi''(r) + phi'(r)/r, the 2-D Laplacian (TPS: 0 at r = 0) */
  frond_kernel_fn d2mix;       /**< (phi''(r) - phi'(r)/r) / r^2, the Hessian's x_i x_j
                                    term, in closed form; 0 at r = 0 where it diverges */
  frond_kernel_block_fn phi_block;         /**< phi of squared distances */
  frond_kernel_block_fn dphi_over_r_block; /**< phi'/r of squared distances */
  frond_kernel_block_fn lap_block;         /**< the Laplacian of squared distances */
  frond_kernel_block_fn d2mix_block;       /**< d2mix of squared distances */
} frond_kernel;

/** @brief Multiquadric sqrt(c^2 + r^2) (Hardy's), minimum degree 0, sign -1. */
extern const frond_kernel *const frond_kernel_mq;
/** @brief Inverse multiquadric 1 / sqrt(c^2 + r^2), positive definite. */
extern const frond_kernel *const frond_kernel_imq;
/** @brief Gaussian exp(-(r/c)^2), positive definite. */
extern const frond_kernel *const frond_kernel_gaussian;
/** @brief Thin-plate spline r^2 log r, minimum degree 1; ignores c. */
extern const frond_kernel *const frond_kernel_tps;
/** @brief Polyharmonic spline r^3, minimum degree 1; ignores c. */
extern const frond_kernel *const frond_kernel_phs3;
/** @brief Polyharmonic spline r^5, minimum degree 2; ignores c. */
extern const frond_kernel *const frond_kernel_phs5;
/** @brief Polyharmonic spline r^7, minimum degree 3; ignores c. */
extern const frond_kernel *const frond_kernel_phs7;
/** @brief Wendland C2 (1-r/c)^4_+ (4r/c+1), compactly supported (radius c),
 *         positive definite in 2-D. */
extern const frond_kernel *const frond_kernel_wendland_c2;
/** @brief Wendland C4 (1-r/c)^6_+ (35(r/c)^2+18r/c+3), compactly supported
 *         (radius c), positive definite in 2-D. */
extern const frond_kernel *const frond_kernel_wendland_c4;
/** @brief Wendland C6 (1-r/c)^8_+ (32(r/c)^3+25(r/c)^2+8r/c+1), compactly
 *         supported (radius c), positive definite in 2-D. */
extern const frond_kernel *const frond_kernel_wendland_c6;

/**
 * @brief The kernel registered under a name.
 * @param name a kernel's name ("mq", "phs3", ...); NULL gives NULL
 * @return the kernel, or NULL when no kernel has that name
 */
const frond_kernel *frond_kernel_by_name(const char *name);

/**
 * @brief The registered kernels, one by one.
 * @param i a 0-based index
 * @return the i-th kernel, or NULL for i < 0 or past the end
 */
const frond_kernel *frond_kernel_at(int i);

#ifdef __cplusplus
}
#endif
#endif
