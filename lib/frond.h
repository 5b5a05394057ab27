/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond: scattered-data interpolation and PDEs on scattered nodes.
 * The umbrella header: include this one. */
/**
 * @file frond.h
 * @brief The umbrella header: `#include <frond.h>` gives the whole public
 *        API (but frond/mpi.h, which needs `<mpi.h>`).
 */
/**
 * @mainpage frond: scattered-data interpolation and PDEs on scattered nodes
 *
 * libfrond fits interpolants to scattered data in the plane (global RBFs,
 * Clough-Tocher schemes with pluggable gradient estimators, piecewise linear,
 * partition of unity), turns leaf scans into measured C1 surfaces, and
 * solves the Poisson problem on scattered nodes (Kansa, RBF-FD).  Programs
 * include `<frond.h>` and link with `pkg-config --cflags --libs frond`.
 *
 * @section mainpage_headers The headers
 *
 * | header | what it holds |
 * |--------|---------------|
 * | frond/core.h     | #frond_index, #frond_status, #frond_error, frond_free(), frond_version() |
 * | frond/points.h   | point sets (#frond_points) and the text reader |
 * | frond/interp.h   | #frond_interp: one interface over every scheme; start here |
 * | frond/rbf.h      | the global RBF interpolant #frond_rbf |
 * | frond/kernel.h   | RBF kernels (#frond_kernel) |
 * | frond/shape.h    | shape-parameter strategies (#frond_shape) |
 * | frond/settings.h | #frond_rbf_settings: kernel, shape, degree, solver as one value |
 * | frond/solver.h   | linear solvers (#frond_solver) and factorizations (#frond_factor) |
 * | frond/mesh.h     | Delaunay triangulations, exact predicates, point location |
 * | frond/ct.h       | Clough-Tocher elements and surfaces |
 * | frond/gradient.h | gradient estimators of the Clough-Tocher schemes |
 * | frond/leaf.h     | the leaf pipeline (#frond_leaf) |
 * | frond/synth.h    | synthetic leaf scans with their truth |
 * | frond/scan.h     | scan readers (PLY, text) and surface writers (PLY, VTU) |
 * | frond/picture.h  | the leaf picture (PNG) |
 * | frond/droplet.h  | droplet paths down a fitted surface |
 * | frond/qmesh.h    | Gmsh quality meshes of polygons |
 * | frond/nodes.h    | domains and node sets for PDEs |
 * | frond/rbffd.h    | RBF-FD weights |
 * | frond/pde.h      | the Poisson solver (#frond_pde) and manufactured solutions |
 * | frond/testfun.h  | Renka and Brown's test functions |
 * | frond/mpi.h      | the petsc solver's MPI communicator (PETSc builds only) |
 *
 * @section mainpage_conventions Conventions
 *
 * - **Status codes.** Every fallible call returns a #frond_status: #FROND_OK
 *   (0), a negative error, or a positive warning whose result is usable
 *   (e.g.\ #FROND_WARN_ILL_CONDITIONED).  frond_strerror() names a code.
 * - **Messages.** Objects keep the message of their last failure or warning
 *   (frond_interp_last_message(), frond_rbf_last_message(), ...); free
 *   functions fill a #frond_error when given one (NULL is allowed).  The
 *   library never prints, aborts or exits.
 * - **Lifecycle.** Objects are opaque handles: `create`, setters and string
 *   options (`set_option(obj, "key", "value")`, the layer the CLI shares),
 *   a fit, many evaluations, `destroy(&p)`, which is NULL-safe and sets the
 *   pointer to NULL.  A failed create frees what it allocated.
 * - **Ownership.** Inputs are copied unless a function says otherwise.
 *   Pointers returned by accessors belong to the object and live until its
 *   next fit or its destruction.  Arrays a function allocates for the
 *   caller (scans, display surfaces, droplet paths, meshes read from files)
 *   are freed with frond_free().
 * - **Threads.** No global mutable state: different objects may be used
 *   from different threads at once, and a fitted interpolant may be
 *   evaluated from several threads at once; a setter or a fit needs its
 *   object to itself.  OpenMP threads are set per object with the option
 *   "threads"; BLAS threads are the BLAS library's (OPENBLAS_NUM_THREADS).
 * - **Layouts.** Points are interleaved (x0 y0 x1 y1 ...); several value
 *   sets are stored column by column (value set s of site i at
 *   `values[s * n + i]`); gradients are (df/dx, df/dy) pairs.
 *
 * @section mainpage_example An example
 *
 * @code
 * #include <stdio.h>
 * #include <frond.h>
 *
 * int main(void)
 * {
 *   double xy[] = {0, 0, 1, 0, 0, 1, 1, 1, 0.5, 0.5}, f[] = {0, 1, 1, 2, 1};
 *   frond_points *pts = NULL;
 *   frond_interp *it = NULL;
 *   frond_error err;
 *   if (frond_points_create(&pts, 5, 1, xy, f, &err) != FROND_OK ||
 *       frond_interp_create(&it, frond_scheme_ct_nielson, &err) != FROND_OK) {
 *     fprintf(stderr, "%s\n", err.message);
 *     return 1;
 *   }
 *   if (frond_interp_fit(it, pts) < 0) {
 *     fprintf(stderr, "%s\n", frond_interp_last_message(it));
 *     return 1;
 *   }
 *   double q[2] = {0.25, 0.75}, v, g[2];
 *   frond_interp_eval(it, 1, q, &v, g);
 *   printf("%g (gradient %g %g)\n", v, g[0], g[1]);  // the plane x + y: 1 (1 1)
 *   frond_interp_destroy(&it);
 *   frond_points_destroy(&pts);
 *   return 0;
 * }
 * @endcode
 *
 * doc/tutorial.md in the source tree walks through this and more, from C,
 * from Python and from the command line; doc/manual.md is the manual and
 * `man frond` the command's reference.
 */
#ifndef FROND_H
#define FROND_H

#include <frond/version.h>
#include <frond/core.h>
#include <frond/points.h>
#include <frond/kernel.h>
#include <frond/solver.h>
#include <frond/settings.h>
#include <frond/shape.h>
#include <frond/rbf.h>
#include <frond/mesh.h>
#include <frond/ct.h>
#include <frond/gradient.h>
#include <frond/interp.h>
#include <frond/testfun.h>
#include <frond/scan.h>
#include <frond/picture.h>
#include <frond/qmesh.h>
#include <frond/synth.h>
#include <frond/droplet.h>
#include <frond/leaf.h>
#include <frond/nodes.h>
#include <frond/rbffd.h>
#include <frond/pde.h>

#endif
