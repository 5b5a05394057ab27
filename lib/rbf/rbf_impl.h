/* Private state of the global RBF interpolant and the assembly routines that
 * the Rippa strategy shares with it. */
#ifndef FROND_RBF_IMPL_H
#define FROND_RBF_IMPL_H

#include "frond/rbf.h"

/* Centre and scale of the polynomial coordinates u = (x - cx) / s. */
typedef struct frond__frame {
  double cx, cy, scale;
} frond__frame;

struct frond_rbf {
  /* configuration */
  const frond_kernel *kernel;
  const frond_shape *shape; /* NULL: c fixed at c_fixed */
  double c_fixed;
  int degree_req;
  const frond_solver *solver;
  frond_solver_options sopts;
  frond_shape_problem rippa; /* norm, interval, scan size, tolerance */

  /* the fit */
  int fitted;
  frond_index n;
  int nvalues, degree, npoly;
  double c;
  frond__frame frame;
  double *xy;    /* 2n, the sites */
  double *coef;  /* (n + npoly) * nvalues, leading dimension n + npoly */
  double *wgrad; /* n * 3 * nvalues: a, a*x, a*y per value set, for gradients */
  frond_factor *factor;
  double *loo;   /* n * nvalues once computed */
  frond_shape_result shape_result;
  int has_shape_result;
  frond_error err;
};

/* The frame of the polynomial coordinates: bounding-box centre, half extent. */
void frond__frame_of(frond_index n, const double *xy, frond__frame *f);

/* Monomials of total degree <= degree at (u, v), ordered 1, u, v, u^2, uv,
 * v^2, ...; with derivatives in u and v and the Laplacian when the outputs
 * are not NULL.  Each output holds frond_poly_count(degree) numbers. */
void frond__poly_eval(int degree, double u, double v, double *p, double *pu, double *pv,
                      double *plap);

/* Check that the polynomial block has full column rank on the sites.
 * FROND_ERR_NOT_UNISOLVENT (with the reason) when it does not. */
frond_status frond__check_unisolvent(frond_index n, const double *xy, int degree,
                                     const frond__frame *f, frond_error *err);

/* Assemble the symmetric (n + npoly)^2 system [A P; P^T 0] in M, column-major
 * with leading dimension ld >= n + npoly. */
frond_status frond__assemble(const frond_kernel *k, double c, frond_index n, const double *xy,
                             int degree, const frond__frame *f, double *M, frond_index ld,
                             frond_error *err);

/* Copy the value sets into B ((n + npoly) x nvalues, padded with zeros for
 * the polynomial side conditions). */
void frond__rhs(frond_index n, int npoly, int nvalues, const double *values, double *B);

/* The index of the first coincident pair of sites, or FROND_OK. */
frond_status frond__check_distinct(frond_index n, const double *xy, frond_error *err);

#endif
