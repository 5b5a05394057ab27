/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* RBF-FD for the Poisson problem: at every node the weights of its row's operator on the
 * stencil of its k nearest nodes (-Lap at interior nodes; at a Neumann node -Lap and the
 * normal derivative combined through a ghost node, ghosts.c, or the normal derivative alone
 * where a ghost has no room; a Dirichlet row is the identity), assembled straight into
 * compressed sparse rows and turned into the compressed sparse columns (64-bit indices) the
 * sparse back ends take.  Stencils are computed in parallel, each thread with its own weight
 * workspace. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/blas.h"
#include "../core/internal.h"
#include "../solver/solver_impl.h"
#include "frond/rbffd.h"
#include "ghosts.h"

/* The rows of the matrix as the solver layer's callbacks (frond_matrix_rows): the serial
 * path asks for every row and turns them into columns; a distributed back end (PETSc) asks
 * each rank for its own rows only, so that no rank computes or holds another's stencils. */
typedef struct rbffd_rows {
  frond_pde *p;
  const double *normal;
  const unsigned char *neumann;
  const frond__ghost_rows *ghosts;
  frond_index k;
  frond_status st;   /* the first failure of a callback, with its message */
  frond_index bad;   /* its row */
  frond_error err;
  double fill_seconds; /* wall time spent computing stencils (inside a back end's analysis
                          when it asks for rows) */
} rbffd_rows;

typedef enum { ROW_IDENTITY, ROW_LAP, ROW_DN, ROW_GHOSTED } row_op;

static row_op row_kind(const rbffd_rows *R, frond_index i)
{
  if (i >= R->p->nb) return ROW_LAP;
  if (!(R->neumann && R->neumann[i])) return ROW_IDENTITY;
  return R->ghosts->slot && R->ghosts->slot[i] >= 0 ? ROW_GHOSTED : ROW_DN;
}

static frond_index row_count(const rbffd_rows *R, frond_index i)
{
  row_op op = row_kind(R, i);
  return op == ROW_IDENTITY ? 1 : op == ROW_GHOSTED ? R->ghosts->width : R->k;
}

void frond__pde_sort_row(frond_index m, frond_index *cols, double *vals)
{
  for (frond_index a = 1; a < m; a++) { /* an insertion sort of k entries */
    frond_index ca = cols[a];
    double va = vals[a];
    frond_index b = a - 1;
    for (; b >= 0 && cols[b] > ca; b--) {
      cols[b + 1] = cols[b];
      vals[b + 1] = vals[b];
    }
    cols[b + 1] = ca;
    vals[b + 1] = va;
  }
}

/* Weights of row i into cols/vals (columns ascending), as many as row_count says. */
static frond_status row_weights(rbffd_rows *R, frond_rbffd_work *work, frond_index i,
                                frond_index *cols, double *vals, double *stencil_xy,
                                frond_error *err)
{
  const frond_pde *p = R->p;
  row_op op = row_kind(R, i);
  if (op == ROW_IDENTITY) {
    cols[0] = i;
    vals[0] = 1;
    return FROND_OK;
  }
  if (op == ROW_GHOSTED) {
    const frond__ghost_rows *g = R->ghosts;
    memcpy(cols, g->cols + g->slot[i] * g->width, (size_t)g->width * sizeof *cols);
    memcpy(vals, g->vals + g->slot[i] * g->width, (size_t)g->width * sizeof *vals);
    return FROND_OK;
  }
  double x = p->xi[2 * i], y = p->xi[2 * i + 1];
  int m = frond__grid_knn(p->grid, x, y, (int)R->k, cols, NULL);
  for (int j = 0; j < m; j++) {
    stencil_xy[2 * j] = p->xi[2 * cols[j]];
    stencil_xy[2 * j + 1] = p->xi[2 * cols[j] + 1];
  }
  frond_status st = frond_rbffd_weights(work, p->kernel, p->c_xi, p->degree, m, stencil_xy, x, y,
                                        op == ROW_DN ? R->normal + 2 * i : NULL,
                                        op == ROW_DN ? FROND_OP_DN : FROND_OP_LAP, vals, NULL, err);
  if (st < 0) return st;
  if (op == ROW_LAP)
    for (int j = 0; j < m; j++) vals[j] = -vals[j];
  frond__pde_sort_row(m, cols, vals);
  return FROND_OK;
}

static frond_status rows_count(void *ctx, frond_index nrows, const frond_index *rows,
                               frond_index *count)
{
  const rbffd_rows *R = ctx;
  for (frond_index r = 0; r < nrows; r++) count[r] = row_count(R, rows[r]);
  return FROND_OK;
}

static frond_status rows_fill(void *ctx, frond_index nrows, const frond_index *rows,
                              const frond_index *ptr, frond_index *cols, double *vals)
{
  rbffd_rows *R = ctx;
  frond_status first = FROND_OK;
  double t0 = frond__seconds();
  int parallel = frond__blas_concurrent_ok();
#pragma omp parallel if (parallel)
  {
    frond_rbffd_work *work = NULL;
    frond_error e = {0};
    double *sxy = frond__malloc_array(2 * R->k, sizeof *sxy);
    frond_status st =
        sxy ? frond_rbffd_work_create(&work, R->k, R->p->degree, &e) : FROND_ERR_NOMEM;
    if (st == FROND_ERR_NOMEM && !e.message[0])
      frond__fail(&e, st, "out of memory for the stencil workspaces");
    frond_index bad = -1;
#pragma omp for schedule(dynamic, 256)
    for (frond_index r = 0; r < nrows; r++) {
      if (st < 0) continue;
      st = row_weights(R, work, rows[r], cols + ptr[r], vals + ptr[r], sxy, &e);
      if (st < 0) bad = rows[r];
    }
#pragma omp critical(frond_pde_rbffd_rows)
    {
      if (st < 0 && (R->st >= 0 || (bad >= 0 && bad < R->bad))) {
        R->st = st;
        R->bad = bad;
        R->err = e;
      }
      if (st < 0) first = st;
    }
    frond_rbffd_work_destroy(&work);
    free(sxy);
  }
  R->fill_seconds += frond__seconds() - t0;
  return first;
}

/* The message of a failed stencil, named by its node. */
static void stencil_error(frond_pde *p, const rbffd_rows *R)
{
  p->err = R->err;
  if (R->bad >= 0) {
    char where[64];
    snprintf(where, sizeof where, "the stencil of node %lld", (long long)R->bad);
    frond__error_prefix(&p->err, where);
  }
}

/* Every row, as compressed sparse columns: the rows are counted and filled, then turned
 * into columns by a counting sort (rows visited in order, so each column's rows come out
 * ascending). */
static frond_status assemble_csc(rbffd_rows *R, frond_index **colptr, frond_index **rowind,
                                 double **values, frond_error *err)
{
  frond_index n = R->p->n;
  frond_index *all = frond__malloc_array(n, sizeof *all);
  frond_index *rp = frond__calloc_array(n + 1, sizeof *rp);
  if (!all || !rp) {
    free(all);
    free(rp);
    return frond__fail(err, FROND_ERR_NOMEM, "out of memory for %lld rows", (long long)n);
  }
  for (frond_index i = 0; i < n; i++) all[i] = i;
  rows_count(R, n, all, rp + 1);
  for (frond_index i = 0; i < n; i++) rp[i + 1] += rp[i];
  frond_index nnz = rp[n];
  frond_index *ci = frond__malloc_array(nnz, sizeof *ci);
  double *cv = frond__malloc_array(nnz, sizeof *cv);
  frond_index *cp = frond__calloc_array(n + 1, sizeof *cp);
  frond_index *ri = frond__malloc_array(nnz, sizeof *ri);
  double *v = frond__malloc_array(nnz, sizeof *v);
  frond_status st = FROND_OK;
  if (!ci || !cv || !cp || !ri || !v)
    st = frond__fail(err, FROND_ERR_NOMEM, "out of memory for a sparse matrix of %lld entries",
                     (long long)nnz);
  if (st == FROND_OK && rows_fill(R, n, all, rp, ci, cv) < 0) st = R->st;
  if (st == FROND_OK) {
    for (frond_index q = 0; q < nnz; q++) cp[ci[q] + 1]++;
    for (frond_index j = 0; j < n; j++) cp[j + 1] += cp[j];
    frond_index *next = all; /* reused: the column cursors */
    memcpy(next, cp, (size_t)n * sizeof *next);
    for (frond_index i = 0; i < n; i++)
      for (frond_index q = rp[i]; q < rp[i + 1]; q++) {
        frond_index at = next[ci[q]]++;
        ri[at] = i;
        v[at] = cv[q];
      }
  }
  free(all);
  free(rp);
  free(ci);
  free(cv);
  if (st != FROND_OK) {
    free(cp);
    free(ri);
    free(v);
    return st;
  }
  *colptr = cp;
  *rowind = ri;
  *values = v;
  return FROND_OK;
}

/* The backward error of the direct solve, |b - A u|_inf / (|A|_inf |u|_inf + |b|_inf), and
 * up to three steps of iterative refinement while it exceeds 1e-12: sparse LU with the pivot
 * tolerances that keep fill low can lose digits to element growth on RBF-FD's unsymmetric
 * stencils without its condition estimate showing it (UMFPACK with AMD ordering left an O(1)
 * error on 256,000 square nodes, METIS none).  A backward error still above 1e-8 is a
 * warning. */
static frond_status refine(frond_pde *p, frond_factor *f, const frond_matrix *A, const double *b)
{
  frond_index n = A->n;
  double *r = frond__malloc_array(n, sizeof *r), *rowsum = frond__calloc_array(n, sizeof *rowsum);
  if (!r || !rowsum) {
    free(r);
    free(rowsum);
    return frond__fail(&p->err, FROND_ERR_NOMEM, "out of memory for the residual");
  }
  for (frond_index j = 0; j < n; j++)
    for (frond_index q = A->colptr[j]; q < A->colptr[j + 1]; q++)
      rowsum[A->rowind[q]] += fabs(A->values[q]);
  double anorm = 0, bnorm = 0, berr = INFINITY;
  for (frond_index i = 0; i < n; i++) {
    anorm = fmax(anorm, rowsum[i]);
    bnorm = fmax(bnorm, fabs(b[i]));
  }
  frond_status st = FROND_OK;
  for (int step = 0; step <= 3; step++) {
    memcpy(r, b, (size_t)n * sizeof *r);
    for (frond_index j = 0; j < n; j++)
      for (frond_index q = A->colptr[j]; q < A->colptr[j + 1]; q++)
        r[A->rowind[q]] -= A->values[q] * p->u[j];
    double rnorm = 0, unorm = 0;
    for (frond_index i = 0; i < n; i++) {
      rnorm = fmax(rnorm, fabs(r[i]));
      unorm = fmax(unorm, fabs(p->u[i]));
    }
    berr = rnorm / (anorm * unorm + bnorm);
    p->info.refinement_steps = step;
    p->info.backward_error = berr;
    if (!(berr > 1e-12) || step == 3) break;
    st = frond_factor_solve(f, 1, r, n, &p->err);
    if (st < 0) break;
    for (frond_index i = 0; i < n; i++) p->u[i] += r[i];
  }
  free(r);
  free(rowsum);
  if (st < 0) return st;
  if (!(berr <= 1e-8))
    return frond__fail(&p->err, FROND_WARN_ILL_CONDITIONED,
                       "rbf-fd: the sparse solve keeps a backward error of %.2g after %d steps of "
                       "refinement: the solution may be inaccurate (try --option ordering=metis "
                       "or --solver petsc)",
                       berr, p->info.refinement_steps);
  return FROND_OK;
}

static frond_index stencil_size(const frond_pde *p)
{
  frond_index k = p->stencil > 0 ? p->stencil : frond_rbffd_default_stencil(p->degree);
  return k < p->n ? k : p->n;
}

frond_status frond__pde_rbffd_solve(frond_pde *p, const double *normal,
                                    const unsigned char *neumann, double *rhs,
                                    const double *neumann_src)
{
  frond_index n = p->n, k = stencil_size(p);
  int npoly = frond_poly_count(p->degree);
  if (k < npoly + 1)
    return frond__fail(&p->err, FROND_ERR_INVALID,
                       "a stencil of %lld nodes cannot carry degree %d (%d polynomials): give "
                       "--stencil %d or more%s",
                       (long long)k, p->degree, npoly, npoly + 1,
                       k == n ? ", or more nodes" : "");
  frond_status st = frond__pde_fixed_c(p, &p->c_xi);
  if (st < 0) return st;
  double t0 = frond__seconds();
  st = frond__grid_create(&p->grid, n, p->xi, 0, &p->err);
  if (st < 0) return st;
  frond__ghost_rows ghosts;
  st = frond__pde_ghost_rows(p, normal, neumann, k, neumann_src, rhs, &ghosts, &p->err);
  if (st < 0) return st;
  rbffd_rows R = {p, normal, neumann, &ghosts, k, FROND_OK, -1, {0}, 0};
  frond_matrix_rows cb = {.ctx = &R, .sparse_count = rows_count, .sparse_fill = rows_fill,
                          .npositioned = n, .xy = p->xi};
  frond_matrix A = {.n = n, .symmetric = 0, .npositioned = n, .xy = p->xi};
  frond_index *colptr = NULL, *rowind = NULL;
  double *values = NULL;
  int by_rows = (p->rbf.solver->flags & FROND_SOLVER_DISTRIBUTED) &&
                (p->rbf.solver->flags & FROND_SOLVER_ROWS);
  if (by_rows) {
    A.format = FROND_MATRIX_ROWS;
    A.rows = &cb;
  } else {
    st = assemble_csc(&R, &colptr, &rowind, &values, &p->err);
    if (st < 0) {
      if (R.st < 0) stencil_error(p, &R);
      frond__pde_ghost_rows_free(&ghosts);
      return st;
    }
    A.format = FROND_MATRIX_CSC;
    A.colptr = colptr;
    A.rowind = rowind;
    A.values = values;
    A.triangle = FROND_TRIANGLE_BOTH;
    /* No coupling radius: the sparse back end then orders by its own choice (AMD/COLAMD for
     * UMFPACK), which on RBF-FD's unsymmetric stencils beat the geometric nested dissection
     * that a radius would select (6.9 s against 14.1 s for 64,000 disk nodes, p = 4). */
    A.coupling_radius = 0;
  }
  double t1 = frond__seconds();

  frond_factor *f = NULL;
  memcpy(p->u, rhs, (size_t)n * sizeof *p->u);
  st = frond_factor_create(&f, p->rbf.solver, &A, &p->rbf.solver_opts, &p->err);
  if (st < 0 && R.st < 0) stencil_error(p, &R);
  if (st >= 0) {
    frond_status s2 = frond_factor_solve(f, 1, p->u, n, &p->err);
    st = s2 < 0 ? s2 : frond__worse(st, s2);
  }
  if (st >= 0 && !by_rows) st = frond__worse(st, refine(p, f, &A, rhs));
  double t2 = frond__seconds();
  frond_factor_info fi;
  frond_factor_get_info(f, &fi);
  frond_factor_destroy(&f);
  p->info.stencil = k;
  p->info.unknowns = n;
  p->info.ghosts = ghosts.count;
  p->info.nnz = by_rows ? fi.nnz : colptr[n];
  p->info.rcond = fi.rcond;
  p->info.rank = fi.rank;
  p->info.iterations = fi.iterations;
  /* With rows generated by the back end, the stencils are computed inside its analysis: that
   * time is assembly, the rest solve. */
  p->info.assembly_seconds = by_rows ? t1 - t0 + R.fill_seconds : t1 - t0;
  p->info.solve_seconds = by_rows ? t2 - t1 - R.fill_seconds : t2 - t1;
  free(colptr);
  free(rowind);
  free(values);
  frond__pde_ghost_rows_free(&ghosts);
  if (st < 0) return st;
  for (frond_index i = 0; i < n; i++)
    if (!isfinite(p->u[i]))
      return frond__fail(&p->err, FROND_ERR_SINGULAR,
                         "rbf-fd: the solution is not finite at node %lld (the sparse system is "
                         "singular to working precision)",
                         (long long)i);
  return st;
}

frond_status frond__pde_rbffd_eval(const frond_pde *p, frond_index m, const double *xi, double *u)
{
  frond_index k = stencil_size(p);
  frond_status first = FROND_OK;
  int parallel = frond__blas_concurrent_ok();
#pragma omp parallel if (parallel)
  {
    frond_rbffd_work *work = NULL;
    frond_error e = {0};
    double *sxy = frond__malloc_array(2 * k, sizeof *sxy);
    double *w = frond__malloc_array(k, sizeof *w);
    frond_index idx[FROND__KNN_MAX];
    frond_status st = sxy && w ? frond_rbffd_work_create(&work, k, p->degree, &e) : FROND_ERR_NOMEM;
#pragma omp for schedule(dynamic, 256)
    for (frond_index q = 0; q < m; q++) {
      u[q] = NAN;
      if (st < 0) continue;
      int got = frond__grid_knn(p->grid, xi[2 * q], xi[2 * q + 1], (int)k, idx, NULL);
      for (int j = 0; j < got; j++) {
        sxy[2 * j] = p->xi[2 * idx[j]];
        sxy[2 * j + 1] = p->xi[2 * idx[j] + 1];
      }
      frond_status s2 = frond_rbffd_weights(work, p->kernel, p->c_xi, p->degree, got, sxy,
                                            xi[2 * q], xi[2 * q + 1], NULL, FROND_OP_VALUE, w,
                                            NULL, &e);
      if (s2 < 0) continue; /* NaN: this query's stencil is degenerate */
      double sum = 0;
      for (int j = 0; j < got; j++) sum += w[j] * p->u[idx[j]];
      u[q] = sum;
    }
    if (st < 0) {
#pragma omp critical(frond_pde_rbffd_eval)
      first = st;
    }
    frond_rbffd_work_destroy(&work);
    free(sxy);
    free(w);
  }
  return first;
}
