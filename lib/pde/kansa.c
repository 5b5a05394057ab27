/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Kansa's unsymmetric collocation for the Poisson problem, in the nodes' unit frame:
 *     u(x) = sum_j a_j phi(|x - x_j|) + sum_a b_a p_a(x),
 * one row per node (-Lap at interior nodes, the value at Dirichlet nodes, the normal
 * derivative at Neumann nodes) and, with polynomials, the side conditions
 * sum_j a_j p_a(x_j) = 0 that make the square system well posed.  The dense unsymmetric
 * matrix is solved by TSVD (LAPACK dgesdd, truncated: the usual cure for the ill-conditioned
 * matrices of flat MQ) or LU.  The shape parameter, when not given, minimises the
 * leave-one-out cost of the collocation equations (Fasshauer and Zhang's extension of
 * Rippa's formula): E_k = a_k / (A^-1)_kk, over a log-spaced scan then golden-section steps. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../basis/basis.h"
#include "../core/internal.h"
#include "../solver/solver_impl.h"
#include "pde_impl.h"

typedef struct kansa_sys {
  const frond_kernel *k;
  int degree, npoly;
  frond_index n, nb, N;
  const double *xi;
  const double *normal;
  const unsigned char *neumann;
} kansa_sys;

enum { ROW_INTERIOR, ROW_DIRICHLET, ROW_NEUMANN };

static int row_kind(const kansa_sys *s, frond_index i)
{
  if (i >= s->nb) return ROW_INTERIOR;
  return s->neumann && s->neumann[i] ? ROW_NEUMANN : ROW_DIRICHLET;
}

/* The N x N collocation matrix at c, column-major. */
static void assemble(const kansa_sys *s, double c, double *M)
{
  const frond_kernel *k = s->k;
  frond_index n = s->n, N = s->N;
#pragma omp parallel for schedule(static)
  for (frond_index j = 0; j < n; j++) {
    double *col = M + j * N;
    double xj = s->xi[2 * j], yj = s->xi[2 * j + 1];
    for (frond_index i = 0; i < n; i++) {
      double dx = s->xi[2 * i] - xj, dy = s->xi[2 * i + 1] - yj;
      double r = sqrt(dx * dx + dy * dy);
      switch (row_kind(s, i)) {
      case ROW_INTERIOR: col[i] = -k->lap(r, c); break;
      case ROW_DIRICHLET: col[i] = k->phi(r, c); break;
      default: {
        const double *nv = s->normal + 2 * i;
        col[i] = r > 0 ? k->dphi_over_r(r, c) * (dx * nv[0] + dy * nv[1]) : 0;
      }
      }
    }
    double p[FROND__POLY_MAX];
    frond__poly_eval(s->degree, xj, yj, p, NULL, NULL, NULL);
    for (int a = 0; a < s->npoly; a++) col[n + a] = p[a];
  }
  for (frond_index i = 0; i < n; i++) {
    double p[FROND__POLY_MAX], pu[FROND__POLY_MAX], pv[FROND__POLY_MAX], pl[FROND__POLY_MAX];
    if (s->npoly == 0) break;
    frond__poly_eval(s->degree, s->xi[2 * i], s->xi[2 * i + 1], p, pu, pv, pl);
    int kind = row_kind(s, i);
    for (int a = 0; a < s->npoly; a++) {
      double v = p[a];
      if (kind == ROW_INTERIOR) v = -pl[a];
      else if (kind == ROW_NEUMANN)
        v = pu[a] * s->normal[2 * i] + pv[a] * s->normal[2 * i + 1];
      M[i + (n + a) * N] = v;
    }
  }
  for (int a = 0; a < s->npoly; a++)
    for (int b = 0; b < s->npoly; b++) M[n + a + (n + b) * N] = 0;
}

/* Factor the matrix at c with solver sv (the buffer M is given away) and solve for the
 * coefficients x (N numbers, the right-hand side on entry). */
static frond_status factor_solve(const kansa_sys *s, const frond_solver *sv,
                                 const frond_solver_options *opts, double *M, double *x,
                                 frond_factor **f, frond_error *err)
{
  frond_matrix A = {.format = FROND_MATRIX_DENSE, .n = s->N, .symmetric = 0, .a = M,
                    .lda = s->N, .owned = M};
  frond_status st = frond_factor_create(f, sv, &A, opts, err);
  if (st < 0) return st;
  frond_status st2 = frond_factor_solve(*f, 1, x, s->N, err);
  return st2 < 0 ? st2 : st;
}

/* Rows of the N x N column-major M, and b, scaled to a largest entry of 1 before the final
 * solve.  Interior rows (the Laplacian, about 1/c) and boundary rows (values, about c) differ
 * by orders of magnitude, and TSVD truncates relative to the largest singular value: balanced,
 * it keeps the boundary's part of the spectrum.  Measured with `frond pde poisson --method
 * kansa --nodes 1612 --shape 0.355` (the square, MQ, TSVD): the max error fell from 8.9e-7 to
 * 1.9e-7; at 803 nodes (c = 0.3794) it stayed 7.5e-7.  The coefficients solve the same
 * system; without memory for the weights the rows stay as they are. */
static void equilibrate(frond_index N, double *M, double *b)
{
  double *w = frond__calloc_array(N, sizeof *w);
  if (!w) return;
  for (frond_index j = 0; j < N; j++)
    for (frond_index i = 0; i < N; i++) w[i] = fmax(w[i], fabs(M[i + j * N]));
  for (frond_index i = 0; i < N; i++) w[i] = w[i] > 0 ? 1 / w[i] : 1;
  for (frond_index j = 0; j < N; j++)
    for (frond_index i = 0; i < N; i++) M[i + j * N] *= w[i];
  for (frond_index i = 0; i < N; i++) b[i] *= w[i];
  free(w);
}

typedef struct loo_work {
  const kansa_sys *s;
  const double *rhs; /* N numbers, zero past n */
  const frond_solver_options *opts;
  double *x, *d;
  int evaluations;
  int conditioned_only; /* the final solver is not rank-revealing: a c whose matrix LU finds
                           singular to working precision (rcond < 1e-15) costs infinity */
} loo_work;

/* The leave-one-out cost at c: the mean of |a_k / (A^-1)_kk| over the collocation rows.
 * Trials run with LU for speed (LAPACK dgetrf and dgetri: about 2 n^3 flops) and are redone
 * by TSVD only when LU fails or gives a cost that is not finite: at large c the matrix is
 * ill-conditioned, but the cost LU gives there is large and the search moves away from it,
 * while TSVD would cost ten times as much at every such trial. */
static frond_status loo_trial(loo_work *w, const frond_solver *sv, double c, double *cost,
                              frond_error *err)
{
  const kansa_sys *s = w->s;
  double *M = frond__malloc_array(s->N * s->N, sizeof *M);
  if (!M) return frond__fail(err, FROND_ERR_NOMEM, "out of memory for the loo trials");
  assemble(s, c, M);
  memcpy(w->x, w->rhs, (size_t)s->N * sizeof *w->x);
  frond_factor *f = NULL;
  frond_status st = factor_solve(s, sv, w->opts, M, w->x, &f, err);
  frond_factor_info info;
  frond_factor_get_info(f, &info);
  if (st >= 0 && w->conditioned_only && !(info.rcond >= 1e-15)) st = FROND_ERR_SINGULAR;
  if (st >= 0) st = frond_factor_inverse_diag(f, w->d, err);
  frond_factor_destroy(&f);
  if (st < 0) return st;
  double sum = 0;
  for (frond_index k = 0; k < s->n; k++) sum += fabs(w->x[k] / w->d[k]);
  *cost = sum / (double)s->n;
  return FROND_OK;
}

static frond_status loo_cost(loo_work *w, double c, double *cost, frond_error *err)
{
  frond_error e = {0};
  w->evaluations++;
  frond_status st = loo_trial(w, frond_solver_lu, c, cost, &e);
  if (st == FROND_ERR_NOMEM) return frond__fail(err, st, "%s", e.message);
  if (st >= 0 && isfinite(*cost)) return FROND_OK;
  if (w->conditioned_only) {
    *cost = INFINITY;
    return FROND_OK;
  }
  st = loo_trial(w, frond_solver_tsvd, c, cost, err);
  if (st < 0) return st;
  if (!isfinite(*cost)) *cost = INFINITY;
  return FROND_OK;
}

/* c minimising the cost over [lo, hi] (frame units): a log scan, then golden section in
 * log c on the bracket around the best scan point. */
static frond_status loo_search(loo_work *w, double lo, double hi, int scan, double *c_best,
                               frond_error *err)
{
  double l0 = log(lo), l1 = log(hi), best = INFINITY;
  int ib = 0;
  double *costs = frond__malloc_array(scan, sizeof *costs);
  if (!costs) return frond__fail(err, FROND_ERR_NOMEM, "out of memory for the loo scan");
  for (int i = 0; i < scan; i++) {
    double lc = l0 + (l1 - l0) * i / (scan - 1);
    frond_status st = loo_cost(w, exp(lc), &costs[i], err);
    if (st < 0) {
      free(costs);
      return st;
    }
    if (costs[i] < best) {
      best = costs[i];
      ib = i;
    }
  }
  free(costs);
  if (!isfinite(best))
    return frond__fail(err, FROND_ERR_SINGULAR,
                       "loo: the collocation system is singular at every c of the scan");
  double step = (l1 - l0) / (scan - 1);
  double a = l0 + step * (ib > 0 ? ib - 1 : 0), b = l0 + step * (ib < scan - 1 ? ib + 1 : ib);
  double g = 0.5 * (sqrt(5.0) - 1), lbest = l0 + step * ib;
  double x1 = b - g * (b - a), x2 = a + g * (b - a), f1, f2;
  frond_status st = loo_cost(w, exp(x1), &f1, err);
  if (st >= 0) st = loo_cost(w, exp(x2), &f2, err);
  for (int it = 0; st >= 0 && it < 10; it++) {
    if (f1 < f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - g * (b - a);
      st = loo_cost(w, exp(x1), &f1, err);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + g * (b - a);
      st = loo_cost(w, exp(x2), &f2, err);
    }
  }
  if (st < 0) return st;
  if (f1 < best) {
    best = f1;
    lbest = x1;
  }
  if (f2 < best) lbest = x2;
  *c_best = exp(lbest);
  return FROND_OK;
}

static frond_status choose_c(frond_pde *p, const kansa_sys *s, const double *rhs)
{
  if (!p->kernel->uses_c || p->shape_mode != PDE_SHAPE_LOO) return frond__pde_fixed_c(p, &p->c_xi);
  double box[4];
  frond__bbox(s->n, s->xi, box);
  double h = sqrt((box[1] - box[0]) * (box[3] - box[2]) / (double)s->n);
  if (!(h > 0)) h = 2.0 / sqrt((double)s->n);
  if (!(p->loo_cmin < p->loo_cmax))
    return frond__fail(&p->err, FROND_ERR_INVALID,
                       "loo.cmin (%g) must be below loo.cmax (%g)", p->loo_cmin, p->loo_cmax);
  loo_work w = {s, rhs, &p->rbf.solver_opts, NULL, NULL, 0,
                !(p->rbf.solver->flags & FROND_SOLVER_RANK_REVEALING)};
  w.x = frond__malloc_array(s->N, sizeof *w.x);
  w.d = frond__malloc_array(s->N, sizeof *w.d);
  frond_status st = FROND_ERR_NOMEM;
  if (w.x && w.d)
    st = loo_search(&w, p->loo_cmin * h, p->loo_cmax * h, p->loo_scan, &p->c_xi, &p->err);
  else
    frond__fail(&p->err, st, "out of memory for the loo search");
  free(w.x);
  free(w.d);
  p->info.shape_evaluations = w.evaluations;
  return st;
}

frond_status frond__pde_kansa_solve(frond_pde *p, const double *normal,
                                    const unsigned char *neumann, const double *rhs)
{
  kansa_sys s = {p->kernel, p->degree, frond_poly_count(p->degree), p->n, p->nb, 0, p->xi,
                 normal, neumann};
  s.N = s.n + s.npoly;
  if (s.npoly > 0) {
    frond__frame unit = {0, 0, 1};
    frond_status st = frond__check_unisolvent(s.n, s.xi, s.degree, &unit, &p->err);
    if (st != FROND_OK) return st;
  }
  double *b = frond__calloc_array(s.N, sizeof *b);
  if (!b) return frond__fail(&p->err, FROND_ERR_NOMEM, "out of memory for the right-hand side");
  memcpy(b, rhs, (size_t)s.n * sizeof *b);

  double t0 = frond__seconds();
  frond_status st = choose_c(p, &s, b);
  double t1 = frond__seconds();
  p->info.shape_seconds = t1 - t0;
  double c = isnan(p->c_xi) ? 1 : p->c_xi;
  double *M = st >= 0 ? frond__malloc_array(s.N * s.N, sizeof *M) : NULL;
  if (st >= 0 && !M)
    st = frond__fail(&p->err, FROND_ERR_NOMEM, "out of memory for a %lld x %lld system",
                     (long long)s.N, (long long)s.N);
  if (st < 0) {
    free(b);
    return st;
  }
  assemble(&s, c, M);
  for (frond_index i = 0; i < s.N * s.N; i++)
    if (!isfinite(M[i])) {
      free(M);
      free(b);
      return frond__fail(&p->err, FROND_ERR_INVALID,
                         "kernel %s at c = %g gives a non-finite collocation entry",
                         s.k->name, c * p->frame.scale);
    }
  equilibrate(s.N, M, b);
  double t2 = frond__seconds();
  frond_factor *f = NULL;
  st = factor_solve(&s, p->rbf.solver, &p->rbf.solver_opts, M, b, &f, &p->err);
  double t3 = frond__seconds();
  frond_factor_info fi;
  frond_factor_get_info(f, &fi);
  frond_factor_destroy(&f);
  if (st < 0) {
    free(b);
    return st;
  }
  p->coef = b;
  p->npoly = s.npoly;
  p->info.assembly_seconds = t2 - t1;
  p->info.solve_seconds = t3 - t2;
  p->info.unknowns = s.N;
  p->info.nnz = s.N * s.N;
  p->info.rcond = fi.rcond;
  p->info.rank = fi.rank;
  frond_status ev = frond__pde_kansa_eval(p, s.n, s.xi, p->u);
  if (ev < 0) return frond__fail(&p->err, ev, "evaluating the solution at the nodes failed");
  double warn = p->rbf.solver_opts.warn_rcond > 0 ? p->rbf.solver_opts.warn_rcond : 1e-13;
  if (fi.rcond < warn) st = frond__worse(st, FROND_WARN_ILL_CONDITIONED);
  if (st > 0) {
    char rank[80] = "";
    if (fi.rank < s.N)
      snprintf(rank, sizeof rank, "; %s kept rank %lld of %lld", p->rbf.solver->name,
               (long long)fi.rank, (long long)s.N);
    frond__fail(&p->err, st, "kansa: the collocation matrix is ill-conditioned (rcond %.2g at c = %.4g%s)",
                fi.rcond, isnan(p->c_xi) ? NAN : c * p->frame.scale, rank);
  }
  return st;
}

frond_status frond__pde_kansa_eval(const frond_pde *p, frond_index m, const double *xi, double *u)
{
  const frond_kernel *k = p->kernel;
  double c = isnan(p->c_xi) ? 1 : p->c_xi;
  frond_index n = p->n;
#pragma omp parallel for schedule(static)
  for (frond_index q = 0; q < m; q++) {
    double x = xi[2 * q], y = xi[2 * q + 1], sum = 0;
    for (frond_index j = 0; j < n; j++) {
      double dx = x - p->xi[2 * j], dy = y - p->xi[2 * j + 1];
      sum += p->coef[j] * k->phi(sqrt(dx * dx + dy * dy), c);
    }
    if (p->npoly > 0) {
      double pp[FROND__POLY_MAX];
      frond__poly_eval(p->degree, x, y, pp, NULL, NULL, NULL);
      for (int a = 0; a < p->npoly; a++) sum += p->coef[n + a] * pp[a];
    }
    u[q] = sum;
  }
  return FROND_OK;
}
