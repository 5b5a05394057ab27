/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond's reference test functions: Renka & Brown's ten bivariate functions
 * on the unit square (ACM TOMS Algorithm 792, 1999), the standard suite for
 * comparing scattered-data interpolants. */
/**
 * @file frond/testfun.h
 * @brief Renka and Brown's ten bivariate test functions on the unit square
 *        (ACM TOMS Algorithm 792, 1999), the standard suite for comparing
 *        scattered-data interpolants (`frond compare --function K`).
 */
#ifndef FROND_TESTFUN_H
#define FROND_TESTFUN_H

#ifdef __cplusplus
extern "C" {
#endif

/**
 * @brief Test function k at a point.
 *
 * 1 Franke's exponential, 2 cliff, 3 saddle, 4 gentle, 5 steep, 6 sphere,
 * 7 trig, 8 synergistic Gaussian, 9 cloverleaf asymmetric peak/valley,
 * 10 cosine peak.  Thread-safe.
 *
 * @param k the function, 1..10
 * @param x the point's x
 * @param y the point's y
 * @return the value; NaN for k outside 1..10
 */
double frond_test_function(int k, double x, double y);

/**
 * @brief A test function's name.
 * @param k the function, 1..10
 * @return a static name, or NULL for k outside 1..10
 */
const char *frond_test_function_name(int k);

#ifdef __cplusplus
}
#endif
#endif
