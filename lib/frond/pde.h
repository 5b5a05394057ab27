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
 *           p - 1 in h; scales to millions of nodes.  A Neumann node collocates the PDE as
 *           well as du/dn = g, through a ghost node outside the boundary.
 * Both work in the nodes' own frame (centre of the bounding box, scale a power of two), so a
 * problem moved or scaled by any factor gives the same solution, scaled, to rounding.
 *
 * The shape parameter of kernels that have one (Kansa's MQ, IMQ, Gaussian): a number, or
 * "loo" (the default for Kansa), which chooses c minimising the leave-one-out cost of the
 * collocation system, Rippa's formula E_k = a_k / (A^-1)_kk applied to the unsymmetric
 * collocation matrix (Fasshauer and Zhang, "On choosing 'optimal' shape parameters for RBF
 * approximation", Numer. Algorithms 45, 2007); or a geometric strategy (franke, hardy) of
 * frond/shape.h computed on the nodes. */
/**
 * @file frond/pde.h
 * @brief The Poisson problem on scattered nodes by strong-form collocation
 *        (Kansa or RBF-FD), with manufactured solutions to measure it.
 *
 * -Laplacian u = f at the interior nodes, u = g at Dirichlet boundary
 * nodes, du/dn = g at Neumann boundary nodes (n the outward unit normal).
 *
 * Two methods:
 * - **kansa**: Kansa's global unsymmetric collocation: u = sum_j a_j
 *   phi(‖x - x_j‖) plus a polynomial, one dense system of the node count,
 *   solved by TSVD (default) or LU; spectrally accurate for smooth problems
 *   and smooth kernels; for up to a few thousand nodes.
 * - **rbf-fd**: RBF-generated finite differences: at each node the weights
 *   of the operator on its k nearest nodes, from a polyharmonic spline (PHS
 *   r^3 by default) augmented with polynomials of degree p (default 4),
 *   assembled into a sparse matrix with 64-bit indices and solved by UMFPACK
 *   (default) or PETSc; accuracy of order about p - 1 in h; scales to
 *   millions of nodes.
 *
 * Both work in the nodes' own frame (centre of the bounding box, scale a
 * power of two), so a problem moved or scaled by any factor gives the same
 * solution, scaled, to rounding.  The shape parameter of kernels that have
 * one: a number, or "loo" (Kansa's default), which minimises the
 * leave-one-out cost of the collocation system (Rippa's formula applied to
 * the unsymmetric collocation matrix, Fasshauer and Zhang 2007), or a
 * geometric strategy (franke, hardy) computed on the nodes.  A #frond_pde
 * is used by one thread at a time; the manufactured solutions are constant
 * tables.
 */
#ifndef FROND_PDE_H
#define FROND_PDE_H

#include "core.h"
#include "nodes.h"
#include "settings.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- manufactured solutions ---------------------------------------------------------- */

/**
 * @brief A manufactured solution with its gradient and Laplacian, defined on
 *        the unit square and smooth on the whole plane.
 */
typedef struct frond_pde_exact {
  const char *name;    /**< registry name: "franke", "trig", "quad" */
  const char *formula; /**< human-readable formula */
  double (*u)(double x, double y);                            /**< the solution */
  void (*grad)(double x, double y, double *ux, double *uy);  /**< its gradient */
  double (*lap)(double x, double y);                          /**< its Laplacian */
} frond_pde_exact;

/**
 * @brief A manufactured solution by name.
 *
 * franke: Franke's exponential (test function 1 of TOMS 792), the CLI's
 * default; trig: sin(3x) cos(2y); quad: 1 + x - 2y + x^2 + xy - y^2 / 2,
 * which RBF-FD with p >= 2 reproduces exactly.
 *
 * @param name the name (NULL gives NULL)
 * @return the solution, or NULL
 */
const frond_pde_exact *frond_pde_exact_by_name(const char *name);
/**
 * @brief The manufactured solutions, one by one.
 * @param i a 0-based index
 * @return the i-th solution, or NULL for i < 0 or past the end
 */
const frond_pde_exact *frond_pde_exact_at(int i);

/**
 * @brief Where a domain puts the unit square of an exact solution.
 *
 * The solution used on a domain is U(x, y) = u((x - x0) / L, (y - y0) / L)
 * with (x0, y0) the lower-left corner of the domain's bounding box and L
 * its larger side (the square and the disk of the CLI, [0,1]^2 and the disk
 * of centre (0.5, 0.5) and radius 0.5, map to themselves).
 */
typedef struct frond_pde_frame {
  double x0; /**< the bounding box's lower-left x */
  double y0; /**< the bounding box's lower-left y */
  double L;  /**< the box's larger side (1 for a box of no extent) */
} frond_pde_frame;

/**
 * @brief The frame of a node set's bounding box.
 * @param nodes the node set (NULL: the empty box, L = 1)
 * @param f receives the frame
 */
void frond_pde_frame_of(const frond_nodes *nodes, frond_pde_frame *f);
/**
 * @brief U in a frame.
 * @param e the solution
 * @param f the frame
 * @param x the point's x
 * @param y the point's y
 * @return U(x, y)
 */
double frond_pde_exact_value(const frond_pde_exact *e, const frond_pde_frame *f, double x,
                             double y);
/**
 * @brief The gradient of U in a frame.
 * @param e the solution
 * @param f the frame
 * @param x the point's x
 * @param y the point's y
 * @param ux receives dU/dx
 * @param uy receives dU/dy
 */
void frond_pde_exact_grad(const frond_pde_exact *e, const frond_pde_frame *f, double x, double y,
                          double *ux, double *uy);
/**
 * @brief The Laplacian of U in a frame.
 * @param e the solution
 * @param f the frame
 * @param x the point's x
 * @param y the point's y
 * @return Laplacian U at (x, y)
 */
double frond_pde_exact_lap(const frond_pde_exact *e, const frond_pde_frame *f, double x, double y);

/**
 * @brief The data of the Poisson problem whose solution is U.
 *
 * src[i] = -Laplacian U at every node; g[i] = U at Dirichlet boundary nodes,
 * dU/dn at Neumann ones.
 *
 * @param e the solution
 * @param f its frame
 * @param nodes the node set (with normals when @p neumann is given)
 * @param neumann nb flags (1: Neumann), or NULL for Dirichlet everywhere
 * @param src receives nodes->n numbers, the source f of -Laplacian u = f
 * @param g receives nodes->nb numbers, the boundary data
 */
void frond_pde_manufacture(const frond_pde_exact *e, const frond_pde_frame *f,
                           const frond_nodes *nodes, const unsigned char *neumann, double *src,
                           double *g);

/* ---- the solver ---------------------------------------------------------------------- */

/** @brief An opaque Poisson solver with its options and last solution. */
typedef struct frond_pde frond_pde;

/** @brief What a solve used and cost (frond_pde_get_info()). */
typedef struct frond_pde_info {
  const char *method;     /**< "kansa" or "rbf-fd" */
  const char *kernel;     /**< the kernel's name */
  const char *solver;     /**< the linear solver's name */
  double c;               /**< the shape parameter used, in the nodes' units (NaN: none) */
  int degree;             /**< polynomial degree */
  frond_index stencil;    /**< rbf-fd: nodes per stencil (0 for kansa) */
  frond_index unknowns;   /**< order of the linear system */
  frond_index ghosts;     /**< rbf-fd: Neumann nodes collocated through a ghost node
                               (the others keep a plain du/dn row); 0 for kansa */
  frond_index nnz;        /**< its stored entries */
  double rcond;           /**< reciprocal condition estimate of the system (NaN: none) */
  frond_index rank;       /**< numerical rank used (tsvd may truncate) */
  int iterations;         /**< Krylov iterations (0 for direct solvers) */
  int refinement_steps;   /**< rbf-fd with a direct solver: steps of iterative refinement */
  double backward_error;  /**< ... and the backward error |b - Au| / (|A| |u| + |b|) after
                               them (inf-norms; NaN when not measured) */
  int shape_evaluations;  /**< loo: cost evaluations made */
  double shape_seconds;   /**< seconds spent choosing c */
  double assembly_seconds; /**< seconds spent on the weights and the matrix */
  double solve_seconds;   /**< seconds spent on the factorization and solve */
} frond_pde_info;

/**
 * @brief Create a solver with the default options (rbf-fd).
 * @param out receives the solver
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID (@p out NULL); #FROND_ERR_NOMEM
 */
frond_status frond_pde_create(frond_pde **out, frond_error *err);
/**
 * @brief Free a solver and set `*p` to NULL.
 * @param p the solver's handle; NULL or a NULL handle does nothing
 */
void frond_pde_destroy(frond_pde **p);

/**
 * @brief Set one option from strings (the CLI's).
 *
 * Keys:
 * - `method`: kansa | rbf-fd (default rbf-fd);
 * - `kernel`: any kernel with a finite Laplacian at r = 0; default mq for
 *   kansa, phs3 for rbf-fd;
 * - `shape` (or `c`): loo (kansa only; its default) | franke | hardy | a
 *   number (the c of kernels that have one);
 * - `degree`: -1..6, at least the kernel's minimum; default: kansa the
 *   kernel's minimum (0 for MQ), rbf-fd 4;
 * - `stencil`: rbf-fd nodes per stencil, 3..256 and at least the polynomial
 *   count + 1; default frond_rbffd_default_stencil(degree);
 * - `solver`: tsvd | lu for kansa (default tsvd); umfpack | petsc for rbf-fd
 *   (default umfpack when built, else petsc; petsc's preconditioner
 *   defaults to hypre's BoomerAMG for rbf-fd, petsc.pc_type names another);
 * - `loo.cmin`, `loo.cmax`: the interval of the loo search in multiples of
 *   the spacing h = sqrt(area / n) (default 0.5 and 40); `loo.scan`: the
 *   coarse scan size, 3..1000 (24);
 * - `threads`: OpenMP threads for the stencils, 0..1024 (0: the caller's);
 * - every solver option (tsvd.tol, petsc.ksp_type, petsc.pc_type,
 *   petsc.rtol, ...).
 *
 * Combinations are checked at solve time.
 *
 * @param p the solver
 * @param key the option's name
 * @param value its value
 * @return #FROND_OK; #FROND_ERR_UNKNOWN_NAME (an unknown key or name);
 *         #FROND_ERR_INVALID (a bad value); #FROND_ERR_UNSUPPORTED (a
 *         solver this build lacks); the message is in
 *         frond_pde_last_message()
 */
frond_status frond_pde_set_option(frond_pde *p, const char *key, const char *value);

/**
 * @brief Solve -Laplacian u = f with the boundary conditions above.
 *
 * The first nb nodes are the boundary nodes, with their normals; at least
 * one must be Dirichlet.  The nodes are copied.
 *
 * rbf-fd puts a ghost node outside each Neumann node, on its normal at the
 * distance of the node's nearest neighbour, and collocates both
 * -Laplacian u = f and du/dn = g at the node on a stencil that holds the
 * ghost; the ghost's value is eliminated in that stencil at once, so the
 * system keeps one unknown per node (one-sided normal-derivative rows alone
 * leave some node sets with an error many times the Dirichlet problem's and
 * no sign of it in the system).  A Neumann node whose ghost would fall
 * within half that distance of another node (a concave corner) keeps the
 * plain normal-derivative row.
 *
 * @param p the solver
 * @param nodes the node set
 * @param neumann nb flags (1: Neumann, 0: Dirichlet), or NULL for Dirichlet
 *        everywhere
 * @param src nodes->n numbers: the source f at every node (used at the
 *        interior and Neumann nodes; the entries of Dirichlet nodes are not
 *        read)
 * @param g nodes->nb numbers: the boundary data
 * @return #FROND_OK; #FROND_WARN_ILL_CONDITIONED (solved; the system's
 *         rcond is below 1e-13: the message says so);
 *         #FROND_WARN_NOT_CONVERGED (an iterative solver stopped at its
 *         limit); errors #FROND_ERR_INVALID (bad arguments, non-finite data,
 *         a kernel without the derivatives or a combination that cannot
 *         converge, all boundary nodes Neumann, a solver the method cannot
 *         use), #FROND_ERR_DUPLICATE, #FROND_ERR_NOT_UNISOLVENT (a stencil),
 *         #FROND_ERR_SINGULAR, #FROND_ERR_UNSUPPORTED (no sparse solver
 *         built), #FROND_ERR_NOMEM, solver errors
 */
frond_status frond_pde_solve_poisson(frond_pde *p, const frond_nodes *nodes,
                                     const unsigned char *neumann, const double *src,
                                     const double *g);

/**
 * @brief The solution at the nodes.
 * @param p the solver
 * @return n numbers, owned by @p p; NULL before a solve
 */
const double *frond_pde_solution(const frond_pde *p);

/**
 * @brief The solution anywhere: kansa evaluates its expansion; rbf-fd
 *        interpolates with the value weights of the k nearest nodes.
 * @param p the solver, after a solve
 * @param m the number of points
 * @param xy 2m coordinates, interleaved
 * @param u receives m values
 * @return #FROND_OK; #FROND_ERR_STATE before a solve; #FROND_ERR_INVALID;
 *         #FROND_ERR_NOMEM
 */
frond_status frond_pde_eval(const frond_pde *p, frond_index m, const double *xy, double *u);

/**
 * @brief What the last solve used and cost.
 * @param p the solver
 * @param info receives the report: zeros (c and rcond NaN) before a solve;
 *         NULL does nothing
 */
void frond_pde_get_info(const frond_pde *p, frond_pde_info *info);

/**
 * @brief Write the last solution into a directory, whole.
 *
 * The files are staged and renamed into place under dir/.frond-pde.lock, so
 * that a failed run leaves @p dir as it was and a concurrent run is
 * refused:
 * - nodes.txt: x y kind nx ny u [exact error] for every node (kind 0
 *   interior, 1 Dirichlet, 2 Neumann; the normal is 0 0 inside);
 * - check.txt: x y u exact error at the m check points (when @p e is given
 *   and m > 0);
 * - pde.png: the solution as a shaded surface over the domain (the nodes'
 *   Delaunay triangles whose centroid lies in @p d; all of them when @p d is
 *   NULL) and a map of the error at the check points (when pictures are
 *   built in).
 *
 * @param p the solver, after a solve
 * @param dir an existing directory
 * @param d the domain (may be NULL)
 * @param e the exact solution, or NULL
 * @param f the exact solution's frame (required with @p e)
 * @param m the number of check points, >= 0
 * @param check_xy 2m coordinates (may be NULL when m is 0)
 * @return #FROND_OK; #FROND_ERR_STATE before a solve; #FROND_ERR_IO (the
 *         message names the file); #FROND_ERR_INVALID; #FROND_ERR_NOMEM
 */
frond_status frond_pde_write(frond_pde *p, const char *dir, const frond_domain *d,
                             const frond_pde_exact *e, const frond_pde_frame *f, frond_index m,
                             const double *check_xy);

/**
 * @brief The names of the files frond_pde_write() may write.
 * @return a static NULL-terminated array of file names
 */
const char *const *frond_pde_output_files(void);
/**
 * @brief The message of the last failed call, or of the last solve's
 *        warning.
 * @param p the solver
 * @return a string owned by @p p, "" if none (and for NULL)
 */
const char *frond_pde_last_message(const frond_pde *p);

#ifdef __cplusplus
}
#endif
#endif
