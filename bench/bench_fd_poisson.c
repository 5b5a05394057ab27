/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The solver cost of RBF-FD against the classic 5-point finite-difference Laplacian: both
 * Poisson problems on the unit square with about N unknowns (Franke's function, Dirichlet),
 * solved by the same frond solver with the same options (default: petsc, GMRES with hypre's
 * BoomerAMG, relative tolerance 1e-10), so that the solve time per unknown compares the
 * matrices, not the solvers.  Run under mpirun for several ranks; rank 0 prints.
 *
 *   bench/bench_fd_poisson [N [SOLVER]]      (N default 100000, SOLVER default petsc)
 *
 * Prints key=value lines, method=fd5 and method=rbf-fd: unknowns, solve_seconds (the
 * solver's setup and solve; RBF-FD's stencils are not counted), per_unknown_us, iterations,
 * max_error at the unknowns.  Under petsc frond's BoomerAMG set-up depends on the rows'
 * density (PMIS coarsening for RBF-FD's, PETSc's classical one for the Laplacian's); a third
 * line, method=fd5-pmis, solves the Laplacian with RBF-FD's set-up too. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <frond.h>

static double wall(void)
{
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* The 5-point Laplacian on the m x m interior points of the unit square, as CSC (columns of
 * the symmetric stencil), the boundary values moved to the right-hand side. */
static int fd5(const frond_solver *sv, const frond_solver_options *opts, const char *name,
               frond_index m, int rank)
{
  const frond_pde_exact *e = frond_pde_exact_by_name("franke");
  frond_index n = m * m;
  double h = 1.0 / (double)(m + 1), ih2 = 1 / (h * h);
  frond_index *cp = malloc((size_t)(n + 1) * sizeof *cp);
  frond_index *ri = malloc((size_t)(5 * n) * sizeof *ri);
  double *v = malloc((size_t)(5 * n) * sizeof *v), *b = malloc((size_t)n * sizeof *b);
  double *xy = malloc((size_t)(2 * n) * sizeof *xy);
  if (!cp || !ri || !v || !b || !xy) return 1;
  frond_index q = 0;
  for (frond_index j = 0; j < n; j++) { /* column j: rows of its neighbours, ascending */
    frond_index jx = j % m, jy = j / m;
    cp[j] = q;
    const frond_index rows[5] = {jy > 0 ? j - m : -1, jx > 0 ? j - 1 : -1, j,
                                 jx < m - 1 ? j + 1 : -1, jy < m - 1 ? j + m : -1};
    for (int k = 0; k < 5; k++)
      if (rows[k] >= 0) {
        ri[q] = rows[k];
        v[q++] = rows[k] == j ? 4 * ih2 : -ih2;
      }
    double x = (double)(jx + 1) * h, y = (double)(jy + 1) * h;
    xy[2 * j] = x;
    xy[2 * j + 1] = y;
    b[j] = -e->lap(x, y);
    if (jx == 0) b[j] += e->u(0, y) * ih2;
    if (jx == m - 1) b[j] += e->u(1, y) * ih2;
    if (jy == 0) b[j] += e->u(x, 0) * ih2;
    if (jy == m - 1) b[j] += e->u(x, 1) * ih2;
  }
  cp[n] = q;
  frond_matrix A = {.format = FROND_MATRIX_CSC, .n = n, .colptr = cp, .rowind = ri, .values = v,
                    .npositioned = n, .xy = xy};
  frond_error err = {0};
  frond_factor *f = NULL;
  double t0 = wall();
  frond_status st = frond_factor_create(&f, sv, &A, opts, &err);
  if (st >= 0) st = frond_factor_solve(f, 1, b, n, &err);
  double t = wall() - t0;
  frond_factor_info in;
  frond_factor_get_info(f, &in);
  frond_factor_destroy(&f);
  if (st < 0) {
    if (rank == 0) fprintf(stderr, "bench_fd_poisson: fd5: %s\n", err.message);
    return 1;
  }
  double worst = 0;
  for (frond_index i = 0; i < n; i++)
    worst = fmax(worst, fabs(b[i] - e->u(xy[2 * i], xy[2 * i + 1])));
  if (rank == 0 && name)
    printf("method=%s unknowns=%lld solve_seconds=%.4g per_unknown_us=%.4g iterations=%d "
           "max_error=%.3g\n",
           name, (long long)n, t, 1e6 * t / (double)n, in.iterations, worst);
  free(cp), free(ri), free(v), free(b), free(xy);
  return 0;
}

static int rbffd(const char *solver, frond_index n_target, int rank)
{
  frond_error err = {0};
  frond_domain *d = NULL;
  frond_nodes nodes;
  if (frond_domain_square(&d, 0, 0, 1, &err) != FROND_OK ||
      frond_nodes_generate(d, n_target, 1, &nodes, &err) != FROND_OK) {
    if (rank == 0) fprintf(stderr, "bench_fd_poisson: %s\n", err.message);
    return 1;
  }
  const frond_pde_exact *e = frond_pde_exact_by_name("franke");
  frond_pde_frame fr;
  frond_pde_frame_of(&nodes, &fr);
  double *rhs = malloc((size_t)nodes.n * sizeof *rhs);
  frond_pde_manufacture(e, &fr, &nodes, NULL, rhs);
  frond_pde *p = NULL;
  frond_pde_create(&p, &err);
  frond_pde_set_option(p, "method", "rbf-fd");
  frond_pde_set_option(p, "solver", solver);
  frond_pde_set_option(p, "petsc.rtol", "1e-10");
  frond_status st = frond_pde_solve_poisson(p, &nodes, NULL, rhs);
  int rc = 0;
  if (st < 0) {
    if (rank == 0) fprintf(stderr, "bench_fd_poisson: rbf-fd: %s\n", frond_pde_last_message(p));
    rc = 1;
  } else if (rank == 0) {
    frond_pde_info in;
    frond_pde_get_info(p, &in);
    const double *u = frond_pde_solution(p);
    double worst = 0;
    for (frond_index i = 0; i < nodes.n; i++)
      worst = fmax(worst, fabs(u[i] - frond_pde_exact_value(e, &fr, nodes.xy[2 * i],
                                                             nodes.xy[2 * i + 1])));
    printf("method=rbf-fd unknowns=%lld solve_seconds=%.4g per_unknown_us=%.4g iterations=%d "
           "max_error=%.3g assembly_seconds=%.4g\n",
           (long long)nodes.n, in.solve_seconds, 1e6 * in.solve_seconds / (double)nodes.n,
           in.iterations, worst, in.assembly_seconds);
  }
  frond_pde_destroy(&p);
  frond_nodes_free(&nodes);
  frond_domain_destroy(&d);
  free(rhs);
  return rc;
}

int main(int argc, char **argv)
{
  frond_index n = argc > 1 ? atoll(argv[1]) : 100000;
  const char *name = argc > 2 ? argv[2] : "petsc";
  const frond_solver *sv = frond_solver_by_name(name);
  if (n < 100 || !sv) {
    fprintf(stderr, "usage: bench_fd_poisson [N >= 100 [SOLVER]] (solver '%s' not built?)\n",
            name);
    return 2;
  }
  frond_error err = {0};
  int rank = 0, size = 1;
  if (frond_solver_comm(sv, NULL, &rank, &size, &err) < 0) {
    fprintf(stderr, "bench_fd_poisson: %s\n", err.message);
    return 1;
  }
  frond_solver_options opts;
  frond_solver_options_default(&opts);
  if (sv->flags & FROND_SOLVER_DISTRIBUTED) { /* what frond_pde uses for RBF-FD */
    frond_solver_options_set(&opts, "petsc.pc_type", "hypre", &err);
    frond_solver_options_set(&opts, "petsc.rtol", "1e-10", &err);
  }
  frond_index m = (frond_index)llround(sqrt((double)n));
  /* one solve first, unprinted: the first of a size pays for loading and starting the
   * solver's libraries and for first touching its memory (measured: the first of two equal
   * solves of 10^5 unknowns took 1.5 to 2 times the second), no part of either method's cost */
  int rc = fd5(sv, &opts, NULL, m, rank);
  rc |= fd5(sv, &opts, "fd5", m, rank);
  if (sv->flags & FROND_SOLVER_DISTRIBUTED) {
    frond_solver_options pmis = opts;
    frond_solver_options_set(&pmis, "petsc.options",
                             "-frond_pc_hypre_boomeramg_coarsen_type PMIS "
                             "-frond_pc_hypre_boomeramg_interp_type ext+i "
                             "-frond_pc_hypre_boomeramg_P_max 4",
                             &err);
    rc |= fd5(sv, &pmis, "fd5-pmis", m, rank);
  }
  rc |= rbffd(name, m * m, rank);
  return rc;
}
