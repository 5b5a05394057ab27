/* RBF-FD for the Poisson problem: at every node the weights of its row's operator (-Lap at
 * interior nodes, the normal derivative at Neumann nodes; a Dirichlet row is the identity)
 * on the stencil of its k nearest nodes, assembled straight into compressed sparse rows and
 * turned into the compressed sparse columns (64-bit indices) the sparse back ends take.
 * Stencils are computed in parallel, each thread with its own weight workspace. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "../solver/solver_impl.h"
#include "frond/rbffd.h"
#include "pde_impl.h"

typedef struct rbffd_rows {
  frond_index n, k;
  frond_index *cols; /* n * k: row i's columns at i * k (Dirichlet rows use one) */
  double *vals;
  frond_index *len;  /* entries in row i */
  double radius;     /* the largest stencil radius (the coupling distance) */
} rbffd_rows;

/* Weights of one row.  Returns a status; err is the caller's per-row error. */
static frond_status row_weights(const frond_pde *p, frond_rbffd_work *work, const double *normal,
                                const unsigned char *neumann, frond_index i, rbffd_rows *R,
                                double *stencil_xy, double *radius, frond_error *err)
{
  frond_index *cols = R->cols + i * R->k;
  double *vals = R->vals + i * R->k;
  int dirichlet = i < p->nb && !(neumann && neumann[i]);
  if (dirichlet) {
    cols[0] = i;
    vals[0] = 1;
    R->len[i] = 1;
    *radius = 0;
    return FROND_OK;
  }
  double x = p->xi[2 * i], y = p->xi[2 * i + 1];
  double d2[FROND__KNN_MAX];
  int m = frond__grid_knn(p->grid, x, y, (int)R->k, cols, d2);
  for (int j = 0; j < m; j++) {
    stencil_xy[2 * j] = p->xi[2 * cols[j]];
    stencil_xy[2 * j + 1] = p->xi[2 * cols[j] + 1];
  }
  *radius = sqrt(d2[m - 1]);
  unsigned op = i >= p->nb ? FROND_OP_LAP : FROND_OP_DN;
  frond_status st = frond_rbffd_weights(work, p->kernel, p->c_xi, p->degree, m, stencil_xy, x, y,
                                        op == FROND_OP_DN ? normal + 2 * i : NULL, op, vals, NULL,
                                        err);
  if (st < 0) return st;
  if (op == FROND_OP_LAP)
    for (int j = 0; j < m; j++) vals[j] = -vals[j];
  /* columns ascending, for the transposition below */
  for (int a = 1; a < m; a++) {
    frond_index ca = cols[a];
    double va = vals[a];
    int b = a - 1;
    for (; b >= 0 && cols[b] > ca; b--) {
      cols[b + 1] = cols[b];
      vals[b + 1] = vals[b];
    }
    cols[b + 1] = ca;
    vals[b + 1] = va;
  }
  R->len[i] = m;
  return FROND_OK;
}

static frond_status assemble_rows(frond_pde *p, const double *normal, const unsigned char *neumann,
                                  rbffd_rows *R)
{
  frond_status first = FROND_OK;
  frond_index bad = -1;
  frond_error first_err = {0};
  double radius = 0;
#pragma omp parallel
  {
    frond_rbffd_work *work = NULL;
    frond_error e = {0};
    double *sxy = frond__malloc_array(2 * R->k, sizeof *sxy);
    frond_status st = sxy ? frond_rbffd_work_create(&work, R->k, p->degree, &e) : FROND_ERR_NOMEM;
    double rmax = 0;
#pragma omp for schedule(dynamic, 256)
    for (frond_index i = 0; i < R->n; i++) {
      if (st < 0) continue;
      double r = 0;
      st = row_weights(p, work, normal, neumann, i, R, sxy, &r, &e);
      if (st < 0) {
#pragma omp critical(frond_pde_rbffd_err)
        if (bad < 0 || i < bad) {
          bad = i;
          first = st;
          first_err = e;
        }
      }
      if (r > rmax) rmax = r;
    }
    if (st == FROND_ERR_NOMEM && bad < 0) {
#pragma omp critical(frond_pde_rbffd_err)
      {
        first = FROND_ERR_NOMEM;
        frond__fail(&first_err, first, "out of memory for the stencil workspaces");
      }
    }
#pragma omp critical(frond_pde_rbffd_radius)
    if (rmax > radius) radius = rmax;
    frond_rbffd_work_destroy(&work);
    free(sxy);
  }
  R->radius = radius;
  if (first < 0) {
    p->err = first_err;
    if (bad >= 0) {
      char where[64];
      snprintf(where, sizeof where, "the stencil of node %lld", (long long)bad);
      frond__error_prefix(&p->err, where);
    }
    return first;
  }
  return FROND_OK;
}

/* Rows to columns by a counting sort: rows are visited in order, so each column's rows come
 * out ascending. */
static frond_status to_csc(const rbffd_rows *R, frond_index **colptr, frond_index **rowind,
                           double **values, frond_error *err)
{
  frond_index n = R->n, nnz = 0;
  for (frond_index i = 0; i < n; i++) nnz += R->len[i];
  frond_index *cp = frond__calloc_array(n + 1, sizeof *cp);
  frond_index *ri = frond__malloc_array(nnz, sizeof *ri);
  double *v = frond__malloc_array(nnz, sizeof *v);
  frond_index *next = frond__malloc_array(n, sizeof *next);
  if (!cp || !ri || !v || !next) {
    free(cp);
    free(ri);
    free(v);
    free(next);
    return frond__fail(err, FROND_ERR_NOMEM, "out of memory for a sparse matrix of %lld entries",
                       (long long)nnz);
  }
  for (frond_index i = 0; i < n; i++)
    for (frond_index a = 0; a < R->len[i]; a++) cp[R->cols[i * R->k + a] + 1]++;
  for (frond_index j = 0; j < n; j++) cp[j + 1] += cp[j];
  memcpy(next, cp, (size_t)n * sizeof *next);
  for (frond_index i = 0; i < n; i++)
    for (frond_index a = 0; a < R->len[i]; a++) {
      frond_index j = R->cols[i * R->k + a], at = next[j]++;
      ri[at] = i;
      v[at] = R->vals[i * R->k + a];
    }
  free(next);
  *colptr = cp;
  *rowind = ri;
  *values = v;
  return FROND_OK;
}

static frond_index stencil_size(const frond_pde *p)
{
  frond_index k = p->stencil > 0 ? p->stencil : frond_rbffd_default_stencil(p->degree);
  return k < p->n ? k : p->n;
}

frond_status frond__pde_rbffd_solve(frond_pde *p, const double *normal,
                                    const unsigned char *neumann, const double *rhs)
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
  rbffd_rows R = {n, k, NULL, NULL, NULL, 0};
  R.cols = frond__malloc_array(n * k, sizeof *R.cols);
  R.vals = frond__malloc_array(n * k, sizeof *R.vals);
  R.len = frond__malloc_array(n, sizeof *R.len);
  frond_index *colptr = NULL, *rowind = NULL;
  double *values = NULL;
  if (!R.cols || !R.vals || !R.len)
    st = frond__fail(&p->err, FROND_ERR_NOMEM, "out of memory for %lld stencils of %lld nodes",
                     (long long)n, (long long)k);
  if (st >= 0) st = assemble_rows(p, normal, neumann, &R);
  if (st >= 0) st = to_csc(&R, &colptr, &rowind, &values, &p->err);
  free(R.cols);
  free(R.vals);
  free(R.len);
  double t1 = frond__seconds();
  if (st < 0) return st;

  frond_matrix A = {.format = FROND_MATRIX_CSC, .n = n, .symmetric = 0, .colptr = colptr,
                    .rowind = rowind, .values = values, .triangle = FROND_TRIANGLE_BOTH,
                    .npositioned = n, .xy = p->xi, .coupling_radius = R.radius};
  frond_factor *f = NULL;
  memcpy(p->u, rhs, (size_t)n * sizeof *p->u);
  st = frond_factor_create(&f, p->rbf.solver, &A, &p->rbf.solver_opts, &p->err);
  if (st >= 0) {
    frond_status s2 = frond_factor_solve(f, 1, p->u, n, &p->err);
    st = s2 < 0 ? s2 : frond__worse(st, s2);
  }
  double t2 = frond__seconds();
  frond_factor_info fi;
  frond_factor_get_info(f, &fi);
  frond_factor_destroy(&f);
  p->info.stencil = k;
  p->info.unknowns = n;
  p->info.nnz = colptr[n];
  p->info.rcond = fi.rcond;
  p->info.rank = fi.rank;
  p->info.iterations = fi.iterations;
  p->info.assembly_seconds = t1 - t0;
  p->info.solve_seconds = t2 - t1;
  free(colptr);
  free(rowind);
  free(values);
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
#pragma omp parallel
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
