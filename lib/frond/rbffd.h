/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* RBF-FD weights: the finite-difference weights of a linear differential operator on a
 * scattered stencil, from a radial kernel augmented with the bivariate polynomials of total
 * degree <= p (Flyer, Fornberg, Bayona, Barnett: "On the role of polynomials in RBF-FD
 * approximations", J. Comput. Phys. 321, 2016).  For a stencil x_1..x_m around a centre x_0
 * and an operator L, the weights w solve
 *     [ A   P ] [ w ]   [ L phi(|x - x_j|) at x_0 ]
 *     [ P^T 0 ] [ g ] = [ L p_a at x_0           ],
 * A_ij = phi(|x_i - x_j|), P_ia = p_a(x_i), so that sum_j w_j u(x_j) is exact for every
 * polynomial u of degree <= p and the RBF part controls the rest.  The system is solved in the
 * stencil's own frame (centre x_0, scale the largest distance from x_0), so that the weights
 * are invariant to motion and scale: w(s x + t) = w(x) / s^order.  The shape c of MQ, IMQ,
 * the Gaussian and Wendland is a length in the stencil's units, so it scales with them:
 * w(s x + t; s c) = w(x; c) / s^order.
 *
 * Operators (any combination in one call; the weights come out in the order of the bits):
 *   FROND_OP_VALUE  u            (interpolation to x_0, which need not be a stencil node)
 *   FROND_OP_DX     du/dx
 *   FROND_OP_DY     du/dy
 *   FROND_OP_DXX    d2u/dx2
 *   FROND_OP_DXY    d2u/dxdy
 *   FROND_OP_DYY    d2u/dy2
 *   FROND_OP_LAP    d2u/dx2 + d2u/dy2
 *   FROND_OP_DN     n . grad u, with the unit vector n given
 * Thread-safe: no shared state; a frond_rbffd_work holds one thread's scratch. */
#ifndef FROND_RBFFD_H
#define FROND_RBFFD_H

#include "core.h"
#include "kernel.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
  FROND_OP_VALUE = 1u << 0,
  FROND_OP_DX = 1u << 1,
  FROND_OP_DY = 1u << 2,
  FROND_OP_DXX = 1u << 3,
  FROND_OP_DXY = 1u << 4,
  FROND_OP_DYY = 1u << 5,
  FROND_OP_LAP = 1u << 6,
  FROND_OP_DN = 1u << 7
};
#define FROND_OP_ALL 0xffu

/* The number of operators in a mask (bits past FROND_OP_ALL are not counted). */
int frond_rbffd_op_count(unsigned ops);

/* Scratch for stencils of up to m_max nodes and degree <= degree_max (-1..6): the system,
 * the right-hand sides and LAPACK's workspace, so that frond_rbffd_weights never allocates.
 * FROND_ERR_INVALID for m_max < 1 or degree_max outside -1..6, FROND_ERR_RANGE when the
 * dense system of m_max + binom(degree_max + 2, 2) unknowns is too large for LAPACK's int,
 * FROND_ERR_NOMEM; *out is NULL after a failure.  destroy is NULL-safe and nulls *w. */
typedef struct frond_rbffd_work frond_rbffd_work;
frond_status frond_rbffd_work_create(frond_rbffd_work **out, frond_index m_max, int degree_max,
                                     frond_error *err);
void frond_rbffd_work_destroy(frond_rbffd_work **w);

/* Weights of the stencil xy (m nodes, interleaved) at the centre (x0, y0) for kernel k with
 * shape c (ignored by kernels without one) and polynomial degree p (-1: none; at most 6).
 * normal: the vector n of FROND_OP_DN, used as given (n . grad u: pass a unit vector for
 * the normal derivative); NULL unless DN is asked.  w receives m weights per operator,
 * operator-major: w[i*m + j] for the i-th operator set in ops.  rcond, when not NULL,
 * receives LAPACK's estimate (dsycon, 1-norm) of the reciprocal condition number of the
 * scaled system, or 0 when the call is refused before the factorization.
 * TPS: when x0 is a node, the second-derivative weights use the kernel's convention
 * phi''(0) = lap(0) = d2mix(0) = 0 for the true, divergent values (frond/kernel.h); they are
 * still exact on the polynomials, but collocation at nodes wants a PHS kernel.
 * Errors (the message says which):
 *   FROND_ERR_INVALID   NULL arguments, m < 1 or past the work's m_max, p outside -1..6 or
 *                       past the work's degree_max, ops empty or with bits past
 *                       FROND_OP_ALL, a non-finite coordinate, centre or normal, c not finite
 *                       and > 0 for a kernel that uses it (or c / radius out of range), a
 *                       kernel without the derivatives asked for, or an operator whose order
 *                       the polynomials cannot carry: for a kernel without a shape parameter
 *                       (PHS, TPS) the degree must reach the operator's order (p >= 2 for
 *                       second derivatives), or the weights do not converge (a degree
 *                       below the kernel's min_degree is allowed: the condition estimate
 *                       guards it);
 *   FROND_ERR_NOT_UNISOLVENT  fewer nodes than polynomials, or the nodes are not unisolvent
 *                       for degree p (collinear nodes for p >= 1, ...);
 *   FROND_ERR_DUPLICATE two stencil nodes coincide (exactly; nearly coincident nodes show in
 *                       rcond);
 *   FROND_ERR_SINGULAR  the system is singular to working precision (rcond < DBL_EPSILON);
 *   FROND_ERR_RANGE     the weights overflow (a stencil radius below about 1e-150 for second
 *                       derivatives). */
frond_status frond_rbffd_weights(frond_rbffd_work *work, const frond_kernel *k, double c, int p,
                                 frond_index m, const double *xy, double x0, double y0,
                                 const double *normal, unsigned ops, double *w, double *rcond,
                                 frond_error *err);

/* The smallest stencil that carries degree p with room for the RBF part: 2 binom(p + 2, 2)
 * (12, 20, 30, 42, 56 for p = 2..6), and at least 7 for p <= 1; 0 for p outside -1..6. */
frond_index frond_rbffd_default_stencil(int p);

#ifdef __cplusplus
}
#endif
#endif
