/* The RBF system's building blocks, below every method that assembles one
 * (the global RBF, Rippa's strategy, the local patches of the CT estimators,
 * later the PDE collocation): the frame of the polynomial coordinates, the
 * monomial basis to degree 6, the unisolvency test, and the kernel matrix
 *   [A P; P^T 0],  A_ij = phi(|x_i - x_j|; c),  P_ia = p_a((x_i - centre) / scale)
 * assembled dense, as compressed sparse columns from a radius search (for
 * compactly supported kernels), or row by row on demand.  Private. */
#ifndef FROND_BASIS_H
#define FROND_BASIS_H

#include "../neighbor/grid.h"
#include "frond/kernel.h"
#include "frond/solver.h"

#define FROND__DEGREE_MAX 6
#define FROND__POLY_MAX 28 /* monomials of degree <= 6 in 2-D */

/* Centre and scale of the polynomial coordinates u = (x - cx) / s. */
typedef struct frond__frame {
  double cx, cy, scale;
} frond__frame;

/* The frame of the polynomial coordinates: bounding-box centre, half extent. */
void frond__frame_of(frond_index n, const double *xy, frond__frame *f);
/* u = (xy - centre) / scale for n points (u may be xy). */
void frond__frame_apply(const frond__frame *f, frond_index n, const double *xy, double *u);

/* Monomials of total degree <= degree (<= FROND__DEGREE_MAX) at (u, v),
 * ordered 1, u, v, u^2, uv, v^2, ...; with derivatives in u and v and the
 * Laplacian when the outputs are not NULL.  Each output holds
 * frond_poly_count(degree) numbers. */
void frond__poly_eval(int degree, double u, double v, double *p, double *pu, double *pv,
                      double *plap);
/* The same with the second derivatives u u, u v and v v. */
void frond__poly_eval2(int degree, double u, double v, double *p, double *pu, double *pv,
                       double *puu, double *puv, double *pvv);

/* Check that the polynomial block has full column rank on the sites.
 * FROND_ERR_NOT_UNISOLVENT (with the reason) when it does not. */
frond_status frond__check_unisolvent(frond_index n, const double *xy, int degree,
                                     const frond__frame *f, frond_error *err);

/* The index of the first coincident pair of sites, or FROND_OK. */
frond_status frond__check_distinct(frond_index n, const double *xy, frond_error *err);

/* Assemble the symmetric (n + npoly)^2 system [A P; P^T 0] in M, column-major
 * with leading dimension ld >= n + npoly. */
frond_status frond__assemble(const frond_kernel *k, double c, frond_index n, const double *xy,
                             int degree, const frond__frame *f, double *M, frond_index ld,
                             frond_error *err);

/* Copy the value sets into B ((n + npoly) x nvalues, padded with zeros for
 * the polynomial side conditions). */
void frond__rhs(frond_index n, int npoly, int nvalues, const double *values, double *B);

/* A kernel system, for the sparse and generated forms. */
typedef struct frond__system {
  const frond_kernel *kernel;
  double c;
  frond_index n;
  const double *xy;
  int degree, npoly;
  frond__frame frame;
  const frond__grid *grid; /* radius search over xy: compact kernels (support c) */
} frond__system;

/* The kernel block of a compact kernel as compressed sparse columns, with
 * the polynomial rows and columns, 64-bit indices, rows ascending; one
 * triangle (tri LOWER or UPPER) or both.  The polynomial block's diagonal is
 * stored as explicit zeros.  No dense intermediate: a radius search per
 * column, then one transposition, which sorts the rows.  *colptr (N + 1),
 * *rowind and *values (colptr[N]) are the caller's to free. */
frond_status frond__assemble_csc(const frond__system *s, frond_triangle tri, frond_index **colptr,
                                 frond_index **rowind, double **values, frond_error *err);

/* Callbacks that generate the rows of s: dense for kernels without compact
 * support, sparse (a radius search per row) for compact ones. */
void frond__system_rows(const frond__system *s, frond_matrix_rows *rows);

/* Mark a kernel's interpolation matrix (npoly polynomial columns, sites
 * unisolvent for the degree) for the solvers: definite_sign * K is
 * positive definite on the polynomials' null space when the degree reaches
 * the kernel's order of conditional definiteness, and the zero block is
 * npoly wide. */
static inline void frond__mark_saddle(frond_matrix *A, const frond_kernel *k, int degree,
                                      int npoly)
{
  A->nconstraint = npoly;
  A->definite_sign = degree >= k->min_degree ? k->sign : 0;
}

#endif
