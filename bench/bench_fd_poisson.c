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
 * line, method=fd5-pmis, solves the Laplacian with RBF-FD's set-up too.  A fourth,
 * method=fv-nodes, solves the second-order finite-volume Laplacian on RBF-FD's own nodes (the
 * cotangent weights of their Delaunay triangulation, about 7 entries per row, boundary rows
 * the identity as RBF-FD's): what the scattered nodes alone cost the solver, apart from
 * RBF-FD's 30-entry rows.  A fifth, method=rbf-fd-p2, is RBF-FD with quadratics (12-node
 * stencils), second order as the Laplacian is; method=rbf-fd has the default, p = 4. */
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

/* Factor and solve A x = b (b overwritten by x) with sv: the seconds both took, the
 * iterations. */
static frond_status timed_solve(const frond_solver *sv, const frond_solver_options *opts,
                                const frond_matrix *A, double *b, double *seconds,
                                int *iterations, frond_error *err)
{
  frond_factor *f = NULL;
  double t0 = wall();
  frond_status st = frond_factor_create(&f, sv, A, opts, err);
  if (st >= 0) st = frond_factor_solve(f, 1, b, A->n, err);
  *seconds = wall() - t0;
  frond_factor_info in;
  frond_factor_get_info(f, &in);
  *iterations = in.iterations;
  frond_factor_destroy(&f);
  return st;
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
  double t;
  int iterations;
  if (timed_solve(sv, opts, &A, b, &t, &iterations, &err) < 0) {
    if (rank == 0) fprintf(stderr, "bench_fd_poisson: fd5: %s\n", err.message);
    return 1;
  }
  double worst = 0;
  for (frond_index i = 0; i < n; i++)
    worst = fmax(worst, fabs(b[i] - e->u(xy[2 * i], xy[2 * i + 1])));
  if (rank == 0 && name)
    printf("method=%s unknowns=%lld solve_seconds=%.4g per_unknown_us=%.4g iterations=%d "
           "max_error=%.3g\n",
           name, (long long)n, t, 1e6 * t / (double)n, iterations, worst);
  free(cp), free(ri), free(v), free(b), free(xy);
  return 0;
}

/* CSR rows (rp, ci, cv) of order n as CSC (the solver layer's sparse format). */
static void csr_to_csc(frond_index n, const frond_index *rp, const frond_index *ci,
                       const double *cv, frond_index *cp, frond_index *ri, double *v)
{
  for (frond_index j = 0; j <= n; j++) cp[j] = 0;
  for (frond_index q = 0; q < rp[n]; q++) cp[ci[q] + 1]++;
  for (frond_index j = 0; j < n; j++) cp[j + 1] += cp[j];
  for (frond_index i = 0; i < n; i++) /* rows ascending, so each column's rows ascend */
    for (frond_index q = rp[i]; q < rp[i + 1]; q++) {
      frond_index at = cp[ci[q]]++;
      ri[at] = i;
      v[at] = cv[q];
    }
  for (frond_index j = n; j > 0; j--) cp[j] = cp[j - 1];
  cp[0] = 0;
}

/* The finite-volume Laplacian on nodes: -Lap u at an interior node i is
 * (1 / A_i) sum_j w_ij (u_i - u_j), w_ij the half-sums of the cotangents of the angles facing
 * edge ij in the Delaunay triangulation and A_i a third of the areas of i's triangles; a
 * boundary row is the identity with the exact value as its right-hand side. */
static int fv_nodes(const frond_solver *sv, const frond_solver_options *opts,
                    const frond_nodes *nodes, int rank)
{
  const frond_pde_exact *e = frond_pde_exact_by_name("franke");
  frond_index n = nodes->n;
  const double *xy = nodes->xy;
  frond_error err = {0};
  frond_mesh *m = NULL;
  if (frond_mesh_delaunay(&m, n, xy, FROND_DELAUNAY_INCREMENTAL, &err) != FROND_OK) {
    if (rank == 0) fprintf(stderr, "bench_fd_poisson: fv-nodes: %s\n", err.message);
    return 1;
  }
  frond_index nt = frond_mesh_ntriangles(m);
  const frond_index *tri = frond_mesh_triangles(m);
  /* each node's edges, one entry per triangle side (an inner edge twice), then merged */
  frond_index *deg = calloc((size_t)n + 1, sizeof *deg), *nb = malloc(6 * (size_t)nt * sizeof *nb);
  double *w = malloc(6 * (size_t)nt * sizeof *w), *area = calloc((size_t)n, sizeof *area);
  const size_t cap = 6 * (size_t)nt + (size_t)n; /* entries: the edges, the diagonal */
  frond_index *rp = malloc(((size_t)n + 1) * sizeof *rp), *ci = malloc(cap * sizeof *ci);
  double *cv = malloc(cap * sizeof *cv), *b = malloc((size_t)n * sizeof *b);
  if (!deg || !nb || !w || !area || !rp || !ci || !cv || !b) return 1;
  for (frond_index t = 0; t < nt; t++)
    for (int k = 0; k < 3; k++) deg[tri[3 * t + k] + 1] += 2;
  for (frond_index i = 0; i < n; i++) deg[i + 1] += deg[i];
  for (frond_index t = 0; t < nt; t++) {
    const frond_index *v = tri + 3 * t;
    for (int k = 0; k < 3; k++) { /* the angle at v[k] faces edge v[k+1] v[k+2] */
      frond_index a = v[(k + 1) % 3], c = v[(k + 2) % 3], o = v[k];
      double ux = xy[2 * a] - xy[2 * o], uy = xy[2 * a + 1] - xy[2 * o + 1];
      double vx = xy[2 * c] - xy[2 * o], vy = xy[2 * c + 1] - xy[2 * o + 1];
      double cross = fabs(ux * vy - uy * vx), half_cot = 0.5 * (ux * vx + uy * vy) / cross;
      area[o] += cross / 6;
      nb[deg[a]] = c, w[deg[a]++] = half_cot;
      nb[deg[c]] = a, w[deg[c]++] = half_cot;
    }
  }
  for (frond_index i = n; i > 0; i--) deg[i] = deg[i - 1];
  deg[0] = 0;
  frond_pde_frame fr;
  frond_pde_frame_of(nodes, &fr);
  frond_index q = 0;
  for (frond_index i = 0; i < n; i++) {
    rp[i] = q;
    if (i < nodes->nb) { /* boundary: the identity */
      ci[q] = i, cv[q++] = 1;
      continue;
    }
    /* merge i's neighbours (few: a quadratic pass is cheapest), the diagonal in order */
    frond_index first = q;
    ci[q] = i, cv[q++] = 0;
    for (frond_index p = deg[i]; p < deg[i + 1]; p++) {
      frond_index j = nb[p], at = first;
      while (at < q && ci[at] != j) at++;
      if (at == q) ci[q] = j, cv[q++] = 0;
      cv[at] -= w[p] / area[i];
      cv[first] += w[p] / area[i];
    }
    for (frond_index a = first + 1; a < q; a++) /* columns ascending */
      for (frond_index c = a; c > first && ci[c - 1] > ci[c]; c--) {
        frond_index tj = ci[c];
        double tv = cv[c];
        ci[c] = ci[c - 1], cv[c] = cv[c - 1];
        ci[c - 1] = tj, cv[c - 1] = tv;
      }
  }
  rp[n] = q;
  double *g = malloc((size_t)nodes->nb * sizeof *g);
  if (!g) return 1;
  frond_pde_manufacture(e, &fr, nodes, NULL, b, g); /* the source, then the boundary values */
  memcpy(b, g, (size_t)nodes->nb * sizeof *b);
  free(g);
  frond_index *cp = malloc(((size_t)n + 1) * sizeof *cp), *ri = malloc((size_t)q * sizeof *ri);
  double *v = malloc((size_t)q * sizeof *v);
  if (!cp || !ri || !v) return 1;
  csr_to_csc(n, rp, ci, cv, cp, ri, v);
  frond_matrix A = {.format = FROND_MATRIX_CSC, .n = n, .colptr = cp, .rowind = ri, .values = v,
                    .npositioned = n, .xy = xy};
  double t;
  int iterations, rc = 0;
  if (timed_solve(sv, opts, &A, b, &t, &iterations, &err) < 0) {
    if (rank == 0) fprintf(stderr, "bench_fd_poisson: fv-nodes: %s\n", err.message);
    rc = 1;
  } else if (rank == 0) {
    double worst = 0;
    for (frond_index i = 0; i < n; i++)
      worst = fmax(worst, fabs(b[i] - frond_pde_exact_value(e, &fr, xy[2 * i], xy[2 * i + 1])));
    printf("method=fv-nodes unknowns=%lld solve_seconds=%.4g per_unknown_us=%.4g iterations=%d "
           "max_error=%.3g entries_per_row=%.2f\n",
           (long long)n, t, 1e6 * t / (double)n, iterations, worst, (double)q / (double)n);
  }
  frond_mesh_destroy(&m);
  free(deg), free(nb), free(w), free(area), free(rp), free(ci), free(cv), free(b);
  free(cp), free(ri), free(v);
  return rc;
}

/* RBF-FD's Poisson problem on the nodes, with polynomials of the given degree (its default
 * stencil size), printed as method=NAME. */
static int rbffd(const char *solver, const frond_nodes *nodes_in, int degree, const char *name,
                 int rank)
{
  frond_error err = {0};
  const frond_nodes nodes = *nodes_in;
  const frond_pde_exact *e = frond_pde_exact_by_name("franke");
  frond_pde_frame fr;
  frond_pde_frame_of(&nodes, &fr);
  double *src = malloc((size_t)(nodes.n + nodes.nb) * sizeof *src), *g = src + nodes.n;
  frond_pde_manufacture(e, &fr, &nodes, NULL, src, g);
  frond_pde *p = NULL;
  frond_pde_create(&p, &err);
  frond_pde_set_option(p, "method", "rbf-fd");
  frond_pde_set_option(p, "solver", solver);
  char deg[16];
  snprintf(deg, sizeof deg, "%d", degree);
  frond_pde_set_option(p, "degree", deg);
  if (!strcmp(solver, "petsc")) frond_pde_set_option(p, "petsc.rtol", "1e-10");
  frond_status st = frond_pde_solve_poisson(p, &nodes, NULL, src, g);
  int rc = 0;
  if (st < 0) {
    if (rank == 0) fprintf(stderr, "bench_fd_poisson: %s: %s\n", name, frond_pde_last_message(p));
    rc = 1;
  } else if (rank == 0) {
    frond_pde_info in;
    frond_pde_get_info(p, &in);
    const double *u = frond_pde_solution(p);
    double worst = 0;
    for (frond_index i = 0; i < nodes.n; i++)
      worst = fmax(worst, fabs(u[i] - frond_pde_exact_value(e, &fr, nodes.xy[2 * i],
                                                             nodes.xy[2 * i + 1])));
    printf("method=%s unknowns=%lld solve_seconds=%.4g per_unknown_us=%.4g iterations=%d "
           "max_error=%.3g assembly_seconds=%.4g\n",
           name, (long long)nodes.n, in.solve_seconds, 1e6 * in.solve_seconds / (double)nodes.n,
           in.iterations, worst, in.assembly_seconds);
  }
  frond_pde_destroy(&p);
  free(src);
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
  /* RBF-FD's nodes, for it and for the finite-volume Laplacian */
  frond_domain *d = NULL;
  frond_nodes nodes;
  if (frond_domain_square(&d, 0, 0, 1, &err) != FROND_OK ||
      frond_nodes_generate(d, m * m, 1, &nodes, &err) != FROND_OK) {
    if (rank == 0) fprintf(stderr, "bench_fd_poisson: %s\n", err.message);
    return 1;
  }
  rc |= fv_nodes(sv, &opts, &nodes, rank);
  rc |= rbffd(name, &nodes, 4, "rbf-fd", rank);
  rc |= rbffd(name, &nodes, 2, "rbf-fd-p2", rank);
  frond_nodes_free(&nodes);
  frond_domain_destroy(&d);
  return rc;
}
