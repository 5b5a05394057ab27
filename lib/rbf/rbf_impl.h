/* Private state of the global RBF interpolant (fit in rbf.c, evaluation in
 * eval.c). */
#ifndef FROND_RBF_IMPL_H
#define FROND_RBF_IMPL_H

#include "../basis/basis.h"
#include "frond/rbf.h"

struct frond_rbf {
  frond_rbf_settings set; /* the configuration */

  /* the fit */
  int fitted;
  frond_index n;
  int nvalues, degree, npoly;
  double c;
  frond__frame frame;
  double *xy;        /* 2n, the sites */
  double *coef;      /* (n + npoly) * nvalues, leading dimension n + npoly */
  double *wgrad;     /* dense evaluation: n * 3 * nvalues, a, a*x, a*y per value set */
  frond__grid *grid; /* compact evaluation: the sites by cells of about c / 2 */
  frond_factor *factor;
  double *loo;       /* n * nvalues once computed */
  frond_shape_result shape_result;
  int has_shape_result;
  frond_error err;
};

/* 1 when evaluation sums over each query's support rather than all sites. */
static inline int frond__rbf_compact_eval(const frond_rbf *r) { return r->grid != NULL; }

#endif
