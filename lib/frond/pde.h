/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The Poisson problem on scattered nodes, by strong-form collocation:
 *     -Laplacian u = f   at the interior nodes,
 *     u = g              at Dirichlet boundary nodes,
 *     du/dn = g          at Neumann boundary nodes (n the outward unit normal).
 * Two methods:
 *   kansa   Kansa's global unsymmetric collocation: u = sum_j a_j phi(|x - x_j|) plus a
 *           polynomial, one dense system of the node count, solved by TSVD (default) or LU.
 *           Spectrally accurate for smooth problems and smooth kernels; dense, so for up to
 *           a few thousand nodes.
 *   rbf-fd  RBF-generated finite differences: at each node the weights of the operator on
 *           its k nearest nodes, from a polyharmonic spline (PHS r^3 by default) augmented
 *           with polynomials of degree p (default 4), assembled into a sparse matrix with
 *           64-bit indices and solved by UMFPACK (default) or PETSc.  Accuracy of order about
 *           p - 1 in h; scales to millions of nodes.
 * Both work in the nodes' own frame (centre of the bounding box, scale a power of two), so a
 * problem moved or scaled by any factor gives the same solution, scaled, to rounding.
 *
 * The shape parameter of kernels that have one (Kansa's MQ, IMQ, Gaussian): a number, or
 * "loo" (the default for Kansa), which chooses c minimising the leave-one-out cost of the
 * collocation system, Rippa's formula E_k = a_k / (A^-1)_kk applied to the unsymmetric
 * collocation matrix (Fasshauer and Zhang, "On choosing 'optimal' shape parameters for RBF
 * approximation", Numer. Algorithms 45, 2007); or a geometric strategy (franke, hardy) of
 * frond/shape.h computed on the nodes. */
#ifndef FROND_PDE_H
#define FROND_PDE_H

#include "core.h"
#include "nodes.h"
#include "settings.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- manufactured solutions ---------------------------------------------------------- */

/* A solution with its gradient and Laplacian, defined on the unit square and smooth on the
 * whole plane. */
typedef struct frond_pde_exact {
  const char *name;
  const char *formula;
  double (*u)(double x, double y);
  void (*grad)(double x, double y, double *ux, double *uy);
  double (*lap)(double x, double y);
} frond_pde_exact;

/* franke   Franke's exponential (test function 1 of TOMS 792), the default
 * trig     sin(3x) cos(2y)
 * quad     1 + x - 2y + x^2 + xy - y^2 / 2, which RBF-FD with p >= 2 reproduces exactly */
const frond_pde_exact *frond_pde_exact_by_name(const char *name);
const frond_pde_exact *frond_pde_exact_at(int i); /* NULL past the end */

/* Where a domain puts the unit square of an exact solution: the solution used on domain d is
 * U(x, y) = u((x - x0) / L, (y - y0) / L) with (x0, y0) the lower-left corner of the domain's
 * bounding box and L its larger side (the square and the disk of the CLI, [0,1]^2 and the
 * disk of centre (0.5, 0.5) and radius 0.5, map to themselves). */
typedef struct frond_pde_frame {
  double x0, y0, L;
} frond_pde_frame;

/* The frame of n nodes' bounding box. */
void frond_pde_frame_of(const frond_nodes *nodes, frond_pde_frame *f);
/* U, its gradient and its Laplacian in the frame. */
double frond_pde_exact_value(const frond_pde_exact *e, const frond_pde_frame *f, double x,
                             double y);
void frond_pde_exact_grad(const frond_pde_exact *e, const frond_pde_frame *f, double x, double y,
                          double *ux, double *uy);
double frond_pde_exact_lap(const frond_pde_exact *e, const frond_pde_frame *f, double x, double y);

/* The data of the Poisson problem whose solution is U: rhs[i] = -Laplacian U at interior
 * nodes, U at Dirichlet boundary nodes, dU/dn at Neumann ones (neumann: nb flags, or NULL for
 * Dirichlet everywhere).  rhs holds nodes->n numbers. */
void frond_pde_manufacture(const frond_pde_exact *e, const frond_pde_frame *f,
                           const frond_nodes *nodes, const unsigned char *neumann, double *rhs);

/* ---- the solver ---------------------------------------------------------------------- */

typedef struct frond_pde frond_pde;

typedef struct frond_pde_info {
  const char *method;     /* "kansa" or "rbf-fd" */
  const char *kernel;     /* the kernel's name */
  const char *solver;     /* the linear solver's name */
  double c;               /* the shape parameter used, in the nodes' units (NaN: none) */
  int degree;             /* polynomial degree */
  frond_index stencil;    /* rbf-fd: nodes per stencil (0 for kansa) */
  frond_index unknowns;   /* order of the linear system */
  frond_index nnz;        /* its stored entries */
  double rcond;           /* reciprocal condition estimate of the system (NaN: none) */
  frond_index rank;       /* numerical rank used (tsvd may truncate) */
  int iterations;         /* Krylov iterations (0 for direct solvers) */
  int refinement_steps;   /* rbf-fd with a direct solver: steps of iterative refinement */
  double backward_error;  /* ... and the backward error |b - Au| / (|A| |u| + |b|) after them
                             (inf-norms; NaN when not measured) */
  int shape_evaluations;  /* loo: cost evaluations made */
  double shape_seconds;   /* choosing c */
  double assembly_seconds; /* weights and matrix */
  double solve_seconds;   /* factorization and solve */
} frond_pde_info;

frond_status frond_pde_create(frond_pde **out, frond_error *err);
void frond_pde_destroy(frond_pde **p);

/* Options (string layer, as the CLI's):
 *   method   kansa | rbf-fd (default rbf-fd)
 *   kernel   any kernel with a Laplacian; default mq for kansa, phs3 for rbf-fd
 *   shape    loo | franke | hardy | a number (the c of kernels that have one); default loo
 *   degree   -1..6: the polynomial degree; default: kansa the kernel's minimum (0 for MQ),
 *            rbf-fd 4
 *   stencil  rbf-fd nodes per stencil, >= the polynomial count + 1; default
 *            frond_rbffd_default_stencil(degree)
 *   solver   tsvd | lu for kansa (default tsvd); umfpack | petsc for rbf-fd (default
 *            umfpack when built, else petsc; petsc's preconditioner defaults to hypre's
 *            BoomerAMG for rbf-fd: petsc.pc_type names another)
 *   loo.cmin, loo.cmax  the interval of the loo search in multiples of the spacing
 *            h = sqrt(area / n) (default 0.5 and 40); loo.scan  coarse scan size (24)
 *   threads  OpenMP threads for the stencils (0: the caller's)
 *   and every solver option (tsvd.tol, petsc.ksp_type, petsc.pc_type, petsc.rtol, ...).
 * FROND_ERR_UNKNOWN_NAME for an unknown key or name, FROND_ERR_INVALID for a bad value,
 * FROND_ERR_UNSUPPORTED for a solver this build lacks; the message is in
 * frond_pde_last_message. */
frond_status frond_pde_set_option(frond_pde *p, const char *key, const char *value);

/* Solve -Laplacian u = f with the boundary conditions above on the nodes (the first nb are
 * the boundary nodes, with their normals).  neumann: nb flags (1: Neumann, 0: Dirichlet) or
 * NULL for Dirichlet everywhere; at least one node must be Dirichlet.  rhs: n numbers, f at
 * interior nodes and g at boundary nodes.  The nodes are copied.  Returns FROND_OK,
 * FROND_WARN_ILL_CONDITIONED (solved; the system's rcond is below 1e-13: the message says
 * so), FROND_WARN_NOT_CONVERGED (an iterative solver stopped at its limit), or an error:
 * FROND_ERR_INVALID (bad arguments, non-finite data, a kernel without the derivatives or a
 * combination that cannot converge, all boundary nodes Neumann), FROND_ERR_DUPLICATE,
 * FROND_ERR_NOT_UNISOLVENT (a stencil), FROND_ERR_SINGULAR, FROND_ERR_NOMEM, solver errors. */
frond_status frond_pde_solve_poisson(frond_pde *p, const frond_nodes *nodes,
                                     const unsigned char *neumann, const double *rhs);

/* The solution at the nodes (n numbers), NULL before a solve. */
const double *frond_pde_solution(const frond_pde *p);

/* The solution anywhere: kansa evaluates its expansion; rbf-fd interpolates with the value
 * weights of the k nearest nodes.  FROND_ERR_STATE before a solve. */
frond_status frond_pde_eval(const frond_pde *p, frond_index m, const double *xy, double *u);

void frond_pde_get_info(const frond_pde *p, frond_pde_info *info);

/* Write the last solution into directory dir (which must exist), whole: the files are staged
 * and renamed into place under dir/.frond-pde.lock, so that a failed run leaves dir as it was
 * and a concurrent run is refused.
 *   nodes.txt     x y kind nx ny u [exact error]: every node (kind 0 interior, 1 Dirichlet,
 *                 2 Neumann; the normal is 0 0 inside)
 *   check.txt     x y u exact error at the m check points (when e is given and m > 0)
 *   pde.png       the solution as a shaded surface over the domain (the nodes' Delaunay
 *                 triangles whose centroid lies in d; all of them when d is NULL) and a map of
 *                 the error at the check points (when pictures are built in)
 * e (with its frame f) is the exact solution, or NULL.  Errors: FROND_ERR_STATE before a
 * solve, FROND_ERR_IO (the message names the file), FROND_ERR_NOMEM. */
frond_status frond_pde_write(frond_pde *p, const char *dir, const frond_domain *d,
                             const frond_pde_exact *e, const frond_pde_frame *f, frond_index m,
                             const double *check_xy);

/* The names of the files frond_pde_write may write, NULL-terminated. */
const char *const *frond_pde_output_files(void);
const char *frond_pde_last_message(const frond_pde *p);

#ifdef __cplusplus
}
#endif
#endif
