/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Private state of the global RBF interpolant (fit in rbf.c, evaluation in
 * eval.c).
 *
 * The fit works in a normalized frame: sites u = (x - centre) / scale in the
 * unit box (c / scale with them), values divided by their largest
 * magnitude.  The interpolant is the same function (every kernel is
 * homogeneous in (r, c), up to polynomials the side conditions absorb),
 * but the system is then of unit size whatever the units: no
 * underflow of squared distances at 1e-150, no overflow of values near
 * 1e305, and the kernel block of the polynomial block's size, which the
 * relative truncation of tsvd needs. */
#ifndef FROND_RBF_IMPL_H
#define FROND_RBF_IMPL_H

#include "../basis/basis.h"
#include "frond/rbf.h"

struct frond_rbf {
  frond_rbf_settings set; /* the configuration */
  int threads;            /* OpenMP threads of its calls; 0: the caller's */

  /* the fit */
  int fitted;
  frond_index n;
  int nvalues, degree, npoly;
  double c;          /* in the caller's units */
  double cu;         /* c / frame.scale: the normalized frame's */
  frond__frame frame;
  double fscale;     /* the values' largest magnitude (1 when all are 0) */
  double *xy;        /* 2n, the normalized sites u */
  double *coef;      /* (n + npoly) * nvalues, leading dimension n + npoly: normalized */
  double *wgrad;     /* dense evaluation: n * 3 * nvalues, a, a*u, a*v per value set */
  frond__grid *grid; /* compact evaluation: the normalized sites by cells of about cu / 2 */
  frond_factor *factor;
  double *loo;       /* n * nvalues once computed */
  double *vals;      /* n * nvalues: the values fitted, over fscale (leave-one-out refits) */
  double umax, amax; /* the far-field bound's terms: max |u_j|, max over value sets of sum |a_j| */
  frond_shape_result shape_result;
  int has_shape_result;
  frond_error err;
};

/* 1 when evaluation sums over each query's support rather than all sites. */
static inline int frond__rbf_compact_eval(const frond_rbf *r) { return r->grid != NULL; }

#endif
