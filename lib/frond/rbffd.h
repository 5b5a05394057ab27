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
/**
 * @file frond/rbffd.h
 * @brief RBF-FD weights: finite-difference weights of linear differential
 *        operators on scattered stencils, from a radial kernel augmented
 *        with polynomials.
 *
 * For a stencil x_1..x_m around a centre x_0 and an operator L, the weights
 * w solve
 *
 *     [ A   P ] [ w ]   [ L phi(|x - x_j|) at x_0 ]
 *     [ P^T 0 ] [ g ] = [ L p_a at x_0           ]
 *
 * with A_ij = phi(|x_i - x_j|) and P_ia = p_a(x_i) the bivariate monomials of
 * total degree <= p (Flyer, Fornberg, Bayona, Barnett: "On the role of
 * polynomials in RBF-FD approximations", J. Comput. Phys. 321, 2016), so that
 * sum_j w_j u(x_j) is exact for every polynomial u of degree <= p.  The
 * system is solved in the stencil's own frame (centre x_0, scale the largest
 * distance from x_0), so the weights are invariant to motion and scale:
 * w(s x + t) = w(x) / s^order; the c of MQ, IMQ, the Gaussian and Wendland
 * is a length in the stencil's units, so w(s x + t; s c) = w(x; c) / s^order.
 *
 * Operators (any combination in one call; the weights come out in the order
 * of the bits): #FROND_OP_VALUE u, #FROND_OP_DX du/dx, #FROND_OP_DY du/dy,
 * #FROND_OP_DXX, #FROND_OP_DXY, #FROND_OP_DYY, #FROND_OP_LAP the Laplacian,
 * #FROND_OP_DN n . grad u.  Thread-safe: no shared state; a
 * #frond_rbffd_work holds one thread's scratch.
 */
#ifndef FROND_RBFFD_H
#define FROND_RBFFD_H

#include "core.h"
#include "kernel.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief The operators of frond_rbffd_weights(), as bits of a mask. */
enum {
  FROND_OP_VALUE = 1u << 0, /**< u (interpolation to x_0, which need not be a stencil node) */
  FROND_OP_DX = 1u << 1,    /**< du/dx */
  FROND_OP_DY = 1u << 2,    /**< du/dy */
  FROND_OP_DXX = 1u << 3,   /**< d2u/dx2 */
  FROND_OP_DXY = 1u << 4,   /**< d2u/dxdy */
  FROND_OP_DYY = 1u << 5,   /**< d2u/dy2 */
  FROND_OP_LAP = 1u << 6,   /**< d2u/dx2 + d2u/dy2 */
  FROND_OP_DN = 1u << 7     /**< n . grad u, with the vector n given */
};
/** @brief Every operator bit. */
#define FROND_OP_ALL 0xffu

/**
 * @brief The number of operators in a mask.
 * @param ops a mask of `FROND_OP_*` bits (bits past #FROND_OP_ALL are not
 *        counted)
 * @return the number of operator bits set
 */
int frond_rbffd_op_count(unsigned ops);

/**
 * @brief Opaque scratch for stencils up to a size and degree: the system,
 *        the right-hand sides and LAPACK's workspace, so that
 *        frond_rbffd_weights() never allocates.
 */
typedef struct frond_rbffd_work frond_rbffd_work;
/**
 * @brief Create a workspace.
 * @param out receives the workspace (NULL after a failure)
 * @param m_max the largest stencil, >= 1
 * @param degree_max the highest polynomial degree, -1..6
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID (m_max < 1, degree_max out of
 *         range); #FROND_ERR_RANGE (the dense system of m_max +
 *         binom(degree_max + 2, 2) unknowns is too large for LAPACK's int);
 *         #FROND_ERR_NOMEM
 */
frond_status frond_rbffd_work_create(frond_rbffd_work **out, frond_index m_max, int degree_max,
                                     frond_error *err);
/**
 * @brief Free a workspace and set `*w` to NULL.
 * @param w the workspace's handle; NULL or a NULL handle does nothing
 */
void frond_rbffd_work_destroy(frond_rbffd_work **w);

/**
 * @brief The weights of a stencil for one or more operators.
 *
 * TPS: when x0 is a node, the second-derivative weights use the kernel's
 * convention phi''(0) = lap(0) = d2mix(0) = 0 for the true, divergent values
 * (frond/kernel.h); they are still exact on the polynomials, but
 * collocation at nodes wants a PHS kernel.
 *
 * @param work a workspace large enough for m and p
 * @param k the kernel
 * @param c the shape parameter, finite and > 0 for a kernel that uses one
 *        (ignored otherwise)
 * @param p the polynomial degree, -1 (none) to 6
 * @param m the number of stencil nodes
 * @param xy 2m coordinates, interleaved
 * @param x0 the centre's x
 * @param y0 the centre's y
 * @param normal the vector n of #FROND_OP_DN, used as given (pass a unit
 *        vector for the normal derivative); NULL unless DN is asked
 * @param ops the operators, a non-empty mask within #FROND_OP_ALL
 * @param w receives m weights per operator, operator-major: `w[i*m + j]`
 *        for the i-th operator set in @p ops
 * @param rcond receives LAPACK's estimate (dsycon, 1-norm) of the
 *        reciprocal condition number of the scaled system, or 0 when the
 *        call is refused before the factorization (may be NULL)
 * @param err receives the message on failure, saying which (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID (NULL arguments, m < 1 or past the
 *         work's m_max, p outside -1..6 or past the work's degree_max, ops
 *         empty or with bits past #FROND_OP_ALL, a non-finite coordinate,
 *         centre or normal, a bad c or c / radius out of range, a kernel
 *         without the derivatives asked for, or an operator whose order the
 *         polynomials cannot carry: for a kernel without a shape parameter
 *         (PHS, TPS) the degree must reach the operator's order, p >= 2 for
 *         second derivatives; a degree below the kernel's min_degree is
 *         allowed, the condition estimate guards it);
 *         #FROND_ERR_NOT_UNISOLVENT (fewer nodes than polynomials, or nodes
 *         not unisolvent for degree p: collinear nodes for p >= 1, ...);
 *         #FROND_ERR_DUPLICATE (two stencil nodes coincide exactly; nearly
 *         coincident nodes show in rcond); #FROND_ERR_SINGULAR (rcond below
 *         DBL_EPSILON); #FROND_ERR_RANGE (the weights overflow: a stencil
 *         radius below about 1e-150 for second derivatives)
 */
frond_status frond_rbffd_weights(frond_rbffd_work *work, const frond_kernel *k, double c, int p,
                                 frond_index m, const double *xy, double x0, double y0,
                                 const double *normal, unsigned ops, double *w, double *rcond,
                                 frond_error *err);

/**
 * @brief The smallest stencil that carries degree p with room for the RBF
 *        part.
 * @param p the polynomial degree
 * @return 2 binom(p + 2, 2) (12, 20, 30, 42, 56 for p = 2..6), at least 7
 *         (p <= 1); 0 for p outside -1..6
 */
frond_index frond_rbffd_default_stencil(int p);

#ifdef __cplusplus
}
#endif
#endif
