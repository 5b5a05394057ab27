/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond's reference test functions: Renka & Brown's ten bivariate functions
 * on the unit square (ACM TOMS Algorithm 792, 1999), the standard suite for
 * comparing scattered-data interpolants. */
#ifndef FROND_TESTFUN_H
#define FROND_TESTFUN_H

#ifdef __cplusplus
extern "C" {
#endif

/* Test function k (1..10) at (x, y): 1 Franke's exponential, 2 cliff,
 * 3 saddle, 4 gentle, 5 steep, 6 sphere, 7 trig, 8 synergistic Gaussian,
 * 9 cloverleaf asymmetric peak/valley, 10 cosine peak.  NaN for other k. */
double frond_test_function(int k, double x, double y);

/* Its name, or NULL for k outside 1..10. */
const char *frond_test_function_name(int k);

#ifdef __cplusplus
}
#endif
#endif
