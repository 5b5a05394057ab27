/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Rippa's leave-one-out choice of c (Rippa 1999): minimise ||E(c)|| with
 * E_k = a_k / (M^-1)_kk, from one factorization of the (augmented) system
 * per trial c.  A coarse log-spaced scan brackets the global minimum, which
 * the cost curve's many local minima make necessary; Brent's method (golden
 * section with parabolic steps) refines it in log c.
 *
 * The trials run in a normalized frame: sites mapped to the unit box
 * (c with them), values divided by their largest magnitude.  The
 * interpolant is the same function, but the kernel block is then of the
 * polynomial block's size whatever the units: in raw units at 1e-6 the
 * kernel entries were a millionth of the polynomial ones, the truncation
 * relative to the largest eigenvalue cut the kernel's spectrum, and the
 * search chose another c (cost 0.049 against 0.00051 at unit scale). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "../basis/basis.h"
#include "shape_impl.h"

/* Local minima of the coarse scan that Brent's method refines. */
#define RIPPA_REFINE 4

/* Buffers reused across trial values of c. */
typedef struct rippa_work {
  const frond_shape_problem *p;
  const frond_rbf_settings *rbf;
  const frond_kernel *kernel;
  const frond_solver *trial, *fallback; /* dense; the fallback rank-revealing */
  frond_factor *f_trial, *f_fallback;   /* analysed once, refactored per trial c */
  int norm;
  int degree, npoly;
  frond_index N;
  frond__frame frame;   /* of the sites: u = (x - centre) / scale */
  double *u;            /* 2n, the normalized sites */
  double *f;            /* n * nvalues, the values over fscale */
  double fscale;        /* the largest |value| (1 when all are 0) */
  double *M, *B, *d;
  int tsvd_trials, evaluations;
  int curve_len;
  double *curve_t, *curve_f; /* every evaluation, in log c */
  int curve_cap;
} rippa_work;

static void work_free(rippa_work *w)
{
  frond_factor_destroy(&w->f_trial);
  frond_factor_destroy(&w->f_fallback);
  free(w->u);
  free(w->f);
  free(w->M);
  free(w->B);
  free(w->d);
  free(w->curve_t);
  free(w->curve_f);
}

/* Trials run with the settings' solver when it is dense, serial and gives
 * diag(A^-1); else with the first such registered solver (lu).  Either way
 * a trial that fails or warns falls back to the dense rank-revealing one. */
static const frond_solver *trial_solver(const frond_solver *s)
{
  if ((s->flags & FROND_SOLVER_DENSE) && !(s->flags & FROND_SOLVER_DISTRIBUTED) && s->inverse_diag)
    return s;
  return frond_solver_find(FROND_SOLVER_DENSE,
                           FROND_SOLVER_DISTRIBUTED | FROND_SOLVER_NEEDS_SPD |
                               FROND_SOLVER_RANK_REVEALING);
}

static frond_status work_init(rippa_work *w, const frond_shape_problem *p,
                              const frond_rbf_settings *rbf, frond_error *err)
{
  memset(w, 0, sizeof *w);
  w->p = p;
  w->rbf = rbf;
  w->kernel = frond_rbf_settings_kernel(rbf);
  w->norm = rbf->shape_opts.norm == 2 ? 2 : 1;
  w->fallback = frond_solver_find(FROND_SOLVER_DENSE | FROND_SOLVER_RANK_REVEALING,
                                  FROND_SOLVER_DISTRIBUTED);
  w->trial = trial_solver(frond_rbf_settings_solver(rbf));
  if (!w->trial || !w->fallback)
    return frond__fail(err, FROND_ERR_UNSUPPORTED, "rippa: no dense solver for the trials");
  if (w->trial->flags & FROND_SOLVER_NEEDS_SPD &&
      (frond_poly_count(frond_rbf_settings_degree(rbf)) > 0 || !w->kernel->positive_definite))
    w->trial = w->fallback;
  w->degree = frond_rbf_settings_degree(rbf);
  if (w->degree > FROND_DEGREE_MAX)
    return frond__fail(err, FROND_ERR_INVALID, "rippa: degree must be -1..%d, got %d",
                       FROND_DEGREE_MAX, w->degree);
  w->npoly = frond_poly_count(w->degree);
  w->N = p->n + w->npoly;
  if (!frond__fits_int(w->N) || w->N > 100000)
    return frond__fail(err, FROND_ERR_RANGE, "rippa: %lld sites is too many for a dense system",
                       (long long)p->n);
  frond__frame_of(p->n, p->xy, &w->frame);
  frond_status st = frond__check_unisolvent(p->n, p->xy, w->degree, &w->frame, err);
  if (st < 0) return st;
  w->u = frond__malloc_array(2 * p->n, sizeof(double));
  w->f = frond__malloc_array(p->n * p->nvalues, sizeof(double));
  if (!w->u || !w->f) return frond__fail(err, FROND_ERR_NOMEM, "rippa: out of memory");
  frond__frame_apply(&w->frame, p->n, p->xy, w->u);
  w->fscale = 0;
  for (frond_index i = 0; i < p->n * p->nvalues; i++) w->fscale = fmax(w->fscale, fabs(p->values[i]));
  if (!(w->fscale > 0) || !isfinite(w->fscale)) w->fscale = 1;
  for (frond_index i = 0; i < p->n * p->nvalues; i++) w->f[i] = p->values[i] / w->fscale;
  w->M = frond__malloc_array(w->N * w->N, sizeof(double));
  w->B = frond__malloc_array(w->N * p->nvalues, sizeof(double));
  w->d = frond__malloc_array(w->N, sizeof(double));
  if (!w->M || !w->B || !w->d) return frond__fail(err, FROND_ERR_NOMEM, "rippa: out of memory");
  return FROND_OK;
}

/* Factor the trial matrix with s: the analysis is made once per solver and
 * kept across trials, the numeric factorization is redone. */
static frond_status factor_with(const frond_solver *s, frond_factor **f, rippa_work *w,
                                frond_error *err)
{
  frond_matrix A = {.format = FROND_MATRIX_DENSE, .n = w->N, .symmetric = 1, .a = w->M,
                    .lda = w->N};
  frond__mark_saddle(&A, w->kernel, w->degree, w->npoly);
  if (!*f) {
    frond_status st = frond_factor_analyze(f, s, &A, &w->rbf->solver_opts, err);
    if (st < 0) return st;
  }
  return frond_factor_numeric(*f, &A, err);
}

/* The cost at one c; E (n * nvalues) written when not NULL. */
static frond_status work_cost(rippa_work *w, double c, double *cost, double *E, int *used_tsvd,
                              frond_error *err)
{
  const frond_shape_problem *p = w->p;
  const frond_index n = p->n, N = w->N;
  const frond__frame unit = {0, 0, 1};
  frond_status st = frond__assemble(w->kernel, c / w->frame.scale, n, w->u, w->degree, &unit,
                                    w->M, N, err);
  if (st < 0) return st;
  frond_factor *f = NULL;
  int tsvd = w->trial == w->fallback;
  st = factor_with(w->trial, tsvd ? &w->f_fallback : &w->f_trial, w, err);
  f = tsvd ? w->f_fallback : w->f_trial;
  /* The small-c end is ill-conditioned: a solver that fails or warns there is
   * replaced by the truncated decomposition rather than stopping the search. */
  if (!tsvd && (st < 0 || st == FROND_WARN_ILL_CONDITIONED)) {
    /* factorizations read a copy of M, which stays intact */
    frond_error_clear(err);
    st = factor_with(w->fallback, &w->f_fallback, w, err);
    f = w->f_fallback;
    tsvd = 1;
  }
  if (st < 0) return st;
  w->tsvd_trials += tsvd;
  if (used_tsvd) *used_tsvd = tsvd;
  frond__rhs(n, w->npoly, p->nvalues, w->f, w->B);
  st = frond_factor_solve(f, p->nvalues, w->B, N, err);
  if (st >= 0) st = frond_factor_inverse_diag(f, w->d, err);
  int truncated = frond_factor_rank(f) < N;
  if (st < 0) return st;
  double total = 0;
  for (int v = 0; v < p->nvalues; v++) {
    const double *a = w->B + v * N;
    double acc = 0;
    for (frond_index k = 0; k < n; k++) {
      double e = a[k] / w->d[k];
      if (E) E[v * n + k] = e * w->fscale;
      /* A truncated solution no longer interpolates: its error at the site
       * itself, |f_k - s(x_k)|, is added, or heavy truncation (a flat,
       * low-rank fit whose a_k and (A+)_kk are both small) would look
       * deceptively good. */
      if (truncated) {
        double s_k = 0;
        for (frond_index j = 0; j < N; j++) s_k += w->M[k + j * N] * a[j];
        e = fabs(e) + fabs(w->f[v * n + k] - s_k);
      }
      acc += w->norm == 2 ? e * e : fabs(e);
    }
    total += acc;
  }
  if (w->norm == 2) total = sqrt(total);
  total *= w->fscale; /* back in the values' units */
  *cost = isfinite(total) ? total : INFINITY;
  w->evaluations++;
  return FROND_OK;
}

frond_status frond_rippa_cost(const frond_shape_problem *p, double c, double *cost, double *E,
                              int *used_tsvd, frond_error *err)
{
  if (!p || !cost || !p->xy || !p->values || p->nvalues < 1 || p->n < 2)
    return frond__fail(err, FROND_ERR_INVALID, "rippa_cost: incomplete problem");
  if (!(c > 0) || !isfinite(c))
    return frond__fail(err, FROND_ERR_INVALID, "rippa_cost: c must be positive, got %g", c);
  frond_rbf_settings scratch;
  rippa_work w;
  frond_status st = work_init(&w, p, frond__shape_settings(p, &scratch), err);
  if (st >= 0) st = work_cost(&w, c, cost, E, used_tsvd, err);
  work_free(&w);
  return st;
}

/* Evaluate at t = log c and record the point on the curve. */
static frond_status eval_t(rippa_work *w, double t, double *f, frond_error *err)
{
  frond_status st = work_cost(w, exp(t), f, NULL, NULL, err);
  if (st < 0) return st;
  if (w->curve_len == w->curve_cap) {
    int cap = w->curve_cap ? 2 * w->curve_cap : 64;
    double *nt = realloc(w->curve_t, sizeof(double) * (size_t)cap);
    if (!nt) return frond__fail(err, FROND_ERR_NOMEM, "rippa: out of memory");
    w->curve_t = nt;
    double *nf = realloc(w->curve_f, sizeof(double) * (size_t)cap);
    if (!nf) return frond__fail(err, FROND_ERR_NOMEM, "rippa: out of memory");
    w->curve_f = nf;
    w->curve_cap = cap;
  }
  w->curve_t[w->curve_len] = t;
  w->curve_f[w->curve_len] = *f;
  w->curve_len++;
  return FROND_OK;
}

/* Brent's minimisation on [a, b] starting from x (f(x) = fx known), to an
 * absolute tolerance tol in t.  Returns the best point found. */
static frond_status brent(rippa_work *w, double a, double b, double x, double fx, double tol,
                          double *xbest, double *fbest, frond_error *err)
{
  const double golden = 0.3819660112501051; /* (3 - sqrt 5) / 2 */
  double v = x, wv = x, fv = fx, fw = fx, d = 0, e = 0;
  for (int iter = 0; iter < 60; iter++) {
    double m = 0.5 * (a + b), tol1 = tol + 1e-10 * fabs(x), tol2 = 2 * tol1;
    if (fabs(x - m) <= tol2 - 0.5 * (b - a)) break;
    int golden_step = 1;
    if (fabs(e) > tol1) {
      /* parabola through x, wv, v */
      double r = (x - wv) * (fx - fv), q = (x - v) * (fx - fw), pp = (x - v) * q - (x - wv) * r;
      q = 2 * (q - r);
      if (q > 0) pp = -pp;
      q = fabs(q);
      double etemp = e;
      e = d;
      if (fabs(pp) < fabs(0.5 * q * etemp) && pp > q * (a - x) && pp < q * (b - x)) {
        d = pp / q;
        double u = x + d;
        if (u - a < tol2 || b - u < tol2) d = x < m ? tol1 : -tol1;
        golden_step = 0;
      }
    }
    if (golden_step) {
      e = x >= m ? a - x : b - x;
      d = golden * e;
    }
    double u = fabs(d) >= tol1 ? x + d : x + (d > 0 ? tol1 : -tol1), fu;
    frond_status st = eval_t(w, u, &fu, err);
    if (st < 0) return st;
    if (fu <= fx) {
      if (u >= x) a = x; else b = x;
      v = wv; fv = fw;
      wv = x; fw = fx;
      x = u; fx = fu;
    } else {
      if (u < x) a = u; else b = u;
      if (fu <= fw || wv == x) {
        v = wv; fv = fw;
        wv = u; fw = fu;
      } else if (fu <= fv || v == x || v == wv) {
        v = u; fv = fu;
      }
    }
  }
  *xbest = x;
  *fbest = fx;
  return FROND_OK;
}

/* Sort the recorded curve by c (insertion sort: a few dozen points). */
static void sort_curve(rippa_work *w)
{
  for (int i = 1; i < w->curve_len; i++) {
    double t = w->curve_t[i], f = w->curve_f[i];
    int j = i - 1;
    while (j >= 0 && w->curve_t[j] > t) {
      w->curve_t[j + 1] = w->curve_t[j];
      w->curve_f[j + 1] = w->curve_f[j];
      j--;
    }
    w->curve_t[j + 1] = t;
    w->curve_f[j + 1] = f;
  }
}

static frond_status rippa_choose(const frond_shape_problem *p, frond_shape_result *res,
                                 frond_error *err)
{
  frond_rbf_settings scratch;
  const frond_rbf_settings *rbf = frond__shape_settings(p, &scratch);
  const frond_shape_options *so = &rbf->shape_opts;
  if (so->norm != 0 && so->norm != 1 && so->norm != 2)
    return frond__fail(err, FROND_ERR_INVALID, "rippa: norm must be 1 or 2, got %d", so->norm);
  if (!frond_rbf_settings_kernel(rbf)->uses_c)
    return frond__fail(err, FROND_ERR_INVALID, "rippa: kernel %s has no shape parameter",
                       frond_rbf_settings_kernel(rbf)->name);
  frond_shape_problem q = *p;
  rippa_work w;
  frond_status st = work_init(&w, &q, rbf, err);
  if (st < 0) {
    work_free(&w);
    return st;
  }
  double c0;
  st = frond__franke_c(q.n, q.xy, &c0, err);
  double lo = so->c_min > 0 ? so->c_min : c0 * 1e-2, hi = so->c_max > 0 ? so->c_max : c0 * 1e2;
  if (st >= 0 && !(lo < hi))
    st = frond__fail(err, FROND_ERR_INVALID, "rippa: empty interval [%g, %g]", lo, hi);
  int K = so->scan_points > 0 ? so->scan_points : 48;
  if (K < 3) K = 3;
  double tlo = log(lo), thi = log(hi), dt = (thi - tlo) / (K - 1);
  double *fs = frond__malloc_array(K, sizeof(double));
  if (!fs && st >= 0) st = frond__fail(err, FROND_ERR_NOMEM, "rippa: out of memory");
  double ft = INFINITY, tbest = tlo;
  int kbest = 0;
  for (int k = 0; k < K && st >= 0; k++) {
    st = eval_t(&w, tlo + k * dt, &fs[k], err);
    if (st >= 0 && fs[k] < ft) {
      ft = fs[k];
      tbest = tlo + k * dt;
      kbest = k;
    }
  }
  if (st >= 0 && !isfinite(ft))
    st = frond__fail(err, FROND_ERR_SINGULAR,
                     "rippa: the leave-one-out cost is not finite anywhere in [%g, %g]", lo, hi);
  /* The curve has several local minima (and, where truncation changes the
   * rank, narrow ones): refine the deepest few of the scan, not just one. */
  const double tol = so->rel_tol > 0 ? so->rel_tol : 1e-4;
  for (int round = 0; round < RIPPA_REFINE && st >= 0; round++) {
    int kmin = -1;
    for (int k = 0; k < K; k++) {
      int local = (k == 0 || fs[k] <= fs[k - 1]) && (k == K - 1 || fs[k] <= fs[k + 1]);
      if (local && isfinite(fs[k]) && (kmin < 0 || fs[k] < fs[kmin])) kmin = k;
    }
    if (kmin < 0) break;
    double a = tlo + (kmin > 0 ? kmin - 1 : 0) * dt;
    double b = tlo + (kmin < K - 1 ? kmin + 1 : K - 1) * dt, tb, fb;
    st = brent(&w, a, b, tlo + kmin * dt, fs[kmin], tol, &tb, &fb, err);
    if (st >= 0 && fb < ft) {
      ft = fb;
      tbest = tb;
    }
    fs[kmin] = INFINITY; /* done: the next round takes the next deepest */
  }
  free(fs);
  /* Brent's last bracket is a few tol wide: a minimum at an end of the
   * interval leaves the refined point within 10 tol of the end. */
  if (st >= 0)
    res->at_bound = (kbest == 0 || kbest == K - 1) &&
                    (fabs(tbest - tlo) < 10 * tol || fabs(tbest - thi) < 10 * tol);
  if (st >= 0) {
    res->c = exp(tbest);
    res->cost = ft;
    res->evaluations = w.evaluations;
    res->tsvd_trials = w.tsvd_trials;
    sort_curve(&w);
    int m = w.curve_len < q.curve_capacity ? w.curve_len : q.curve_capacity;
    if (q.curve_c && q.curve_cost) {
      for (int i = 0; i < m; i++) {
        q.curve_c[i] = exp(w.curve_t[i]);
        q.curve_cost[i] = w.curve_f[i];
      }
      res->curve_len = m;
    }
    st = res->at_bound ? FROND_WARN_NOT_CONVERGED : FROND_OK;
    if (res->at_bound)
      frond__fail(err, st, "rippa: the cost is smallest at the end of the search interval "
                  "(c = %g); widen it with rippa.cmin / rippa.cmax", res->c);
  }
  work_free(&w);
  return st;
}

const frond_shape frond__shape_rippa_desc = {
    .name = "rippa",
    .description = "c minimising the leave-one-out cost (Rippa 1999)",
    .needs_values = 1,
    .choose = rippa_choose,
};
