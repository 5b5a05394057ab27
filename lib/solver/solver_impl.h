/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Private helpers shared by the solver back ends (dense, sparse and
 * distributed); not installed. */
#ifndef FROND_SOLVER_IMPL_H
#define FROND_SOLVER_IMPL_H

#include "frond/solver.h"

/* Copy with the defaults substituted for unset (<= 0 or NaN) fields; in may be NULL. */
void frond__solver_options_resolve(const frond_solver_options *in, frond_solver_options *out);

/* Hager and Higham's 1-norm estimate of ||A^-1||, from LAPACK's dlacn2 and
 * the back end's own solves: solve(ctx, x, transpose) overwrites x (n
 * entries) with A^-1 x, or A^-T x when transpose is 1.  rcond = 1 /
 * (anorm ||A^-1||_1 estimate); 0 when the estimate is infinite.  About five
 * solves; O(n) memory.  Errors come from solve, or FROND_ERR_NOMEM. */
typedef frond_status (*frond__solve_fn)(void *ctx, double *x, int transpose, frond_error *err);
frond_status frond__rcond_estimate(frond_index n, double anorm, frond__solve_fn solve, void *ctx,
                                   double *rcond, frond_error *err);

/* Wall-clock seconds (CLOCK_MONOTONIC). */
double frond__seconds(void);

/* Structural checks of a CSC matrix, so that sparse back ends can trust the
 * index arrays (rows in range and ascending within each column, no
 * repeats, the stored triangle respected); values are checked finite. */
frond_status frond__check_csc(const frond_matrix *A, const char *who, frond_error *err);

/* The 1-norm of a CSC matrix, counting the mirrored triangle of a
 * symmetric one stored as one triangle (work: n doubles). */
double frond__csc_norm1(const frond_matrix *A, double *work);

/* A fill-reducing order of n positioned unknowns that couple within radius:
 * perm[k] is the k-th unknown to eliminate (geometric nested dissection,
 * O(n log n)); when block is not NULL, block[i] numbers the dissection's
 * parts (leaves and separators) in elimination order, for a constrained
 * minimum-degree pass within each.  See nd.c. */
frond_status frond__geometric_nd(frond_index n, const double *xy, double radius, frond_index *perm,
                                 frond_index *block, frond_error *err);

/* The registered descriptors of the optional back ends (defined in their
 * own files when built). */
extern const frond_solver *const frond__solver_cholmod;
extern const frond_solver *const frond__solver_umfpack;
extern const frond_solver *const frond__solver_petsc;

/* The PETSc back end's own table, from the module (lib/solver/petsc.c), which
 * the registered frond__solver_petsc forwards to.  Its flags are those of
 * frond__solver_petsc; its inverse_diag is NULL. */
const frond_solver *frond__petsc_backend(void);

#endif
