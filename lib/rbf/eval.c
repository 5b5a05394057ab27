/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Blocked evaluation of the global RBF interpolant.
 *
 * Queries are split into chunks of EVAL_QB points, one chunk per OpenMP task;
 * for each chunk the sites are taken EVAL_SB at a time: squared distances
 * fill a small tile, one kernel call turns the whole tile into kernel values
 * (vectorised inside the kernel file), and the tile is multiplied by the
 * coefficients.  The tile stays in the core's L2 cache, so the kernel matrix
 * never goes to memory.  With several value sets the tile product is a BLAS
 * dgemm; with one or two it is a plain dot product, which is faster at that
 * width.  No BLAS call runs threaded here, so OpenMP's and OpenBLAS's thread
 * pools never compete for the cores. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "../core/threads.h"
#include "../core/blas.h"
#include "rbf_impl.h"

enum {
  EVAL_QB = 32,  /* queries per tile */
  EVAL_SB = 512, /* sites per tile: 32 x 512 doubles = 128 KiB */
  EVAL_BLAS_MIN_SETS = 3
};

/* acc (qb x nw, column-major, leading dimension EVAL_QB) += T^T W, with T the
 * sb x qb tile (T[j + i*EVAL_SB]) and W the sb x nw weights (leading dim ldw). */
FROND_VECTOR_CLONES static void tile_product(frond_index qb, frond_index sb, int nw, const double *T, const double *W,
                         frond_index ldw, double *acc)
{
  if (nw >= EVAL_BLAS_MIN_SETS) {
    int m = (int)qb, n = nw, k = (int)sb, ldt = EVAL_SB, lw = (int)ldw, lc = EVAL_QB;
    double one = 1.0;
    dgemm_("T", "N", &m, &n, &k, &one, T, &ldt, W, &lw, &one, acc, &lc, 1, 1);
    return;
  }
  for (int s = 0; s < nw; s++) {
    const double *w = W + s * ldw;
    for (frond_index i = 0; i < qb; i++) {
      const double *t = T + i * EVAL_SB;
      double sum = 0;
      for (frond_index j = 0; j < sb; j++) sum += t[j] * w[j];
      acc[s * EVAL_QB + i] += sum;
    }
  }
}

/* T[j + i*EVAL_SB] = f(|q_i - x_j|^2) for qb queries and sb sites. */
FROND_VECTOR_CLONES static void tile_kernel(frond_kernel_block_fn f, double c, frond_index qb, const double *q,
                        frond_index sb, const double *x, double *T)
{
  for (frond_index i = 0; i < qb; i++) {
    double qx = q[2 * i], qy = q[2 * i + 1], *t = T + i * EVAL_SB;
    for (frond_index j = 0; j < sb; j++) {
      double dx = qx - x[2 * j], dy = qy - x[2 * j + 1];
      t[j] = dx * dx + dy * dy;
    }
  }
  if (sb == EVAL_SB) {
    f(qb * EVAL_SB, T, c, T);
  } else {
    for (frond_index i = 0; i < qb; i++) f(sb, T + i * EVAL_SB, c, T + i * EVAL_SB);
  }
}

/* Everything for one chunk of queries: RBF part through the tiles, then the
 * polynomial part, in the normalized frame; outputs back in the caller's
 * units.  acc holds EVAL_QB x (5 nv) accumulators. */
static void eval_chunk(const frond_rbf *r, frond_index i0, frond_index qb, const double *q,
                       frond_index m, double *val, double *grad, double *lap, double *T,
                       double *acc)
{
  const frond_index n = r->n, N = n + r->npoly;
  const int nv = r->nvalues;
  const frond_kernel *k = frond_rbf_settings_kernel(&r->set);
  double *av = acc, *ag = acc + EVAL_QB * nv, *al = acc + 4 * EVAL_QB * nv;
  memset(acc, 0, sizeof(double) * EVAL_QB * 5 * (size_t)nv);
  double qc[2 * EVAL_QB];
  frond__frame_apply(&r->frame, qb, q + 2 * i0, qc);
  for (frond_index j0 = 0; j0 < n; j0 += EVAL_SB) {
    frond_index sb = n - j0 < EVAL_SB ? n - j0 : EVAL_SB;
    const double *x = r->xy + 2 * j0;
    if (val) {
      tile_kernel(k->phi_block, r->cu, qb, qc, sb, x, T);
      tile_product(qb, sb, nv, T, r->coef + j0, N, av);
    }
    if (grad) {
      tile_kernel(k->dphi_over_r_block, r->cu, qb, qc, sb, x, T);
      tile_product(qb, sb, 3 * nv, T, r->wgrad + j0, n, ag);
    }
    if (lap) {
      tile_kernel(k->lap_block, r->cu, qb, qc, sb, x, T);
      tile_product(qb, sb, nv, T, r->coef + j0, N, al);
    }
  }
  /* d/dx = (1/scale) d/du: the units of each output */
  const double fv = r->fscale, fg = r->fscale / r->frame.scale, fl2 = fg / r->frame.scale;
  for (frond_index i = 0; i < qb; i++) {
    double qx = qc[2 * i], qy = qc[2 * i + 1];
    double p[FROND__POLY_MAX] = {0}, pu[FROND__POLY_MAX] = {0}, pv[FROND__POLY_MAX] = {0},
           pl[FROND__POLY_MAX] = {0};
    if (r->npoly > 0) frond__poly_eval(r->degree, qx, qy, p, pu, pv, pl);
    for (int s = 0; s < nv; s++) {
      const double *b = r->coef + s * N + n;
      double f = 0, fu = 0, fvv = 0, fl = 0;
      for (int a = 0; a < r->npoly; a++) {
        f += b[a] * p[a];
        fu += b[a] * pu[a];
        fvv += b[a] * pv[a];
        fl += b[a] * pl[a];
      }
      frond_index o = s * m + i0 + i;
      if (val) val[o] = fv * (av[s * EVAL_QB + i] + f);
      if (grad) {
        /* grad s(q) = q' (G a) - G (a x') with x' centred: see make_wgrad */
        const double *g = ag + 3 * s * EVAL_QB;
        grad[2 * o] = fg * (qx * g[i] - g[EVAL_QB + i] + fu);
        grad[2 * o + 1] = fg * (qy * g[i] - g[2 * EVAL_QB + i] + fvv);
      }
      if (lap) lap[o] = fl2 * (al[s * EVAL_QB + i] + fl);
    }
  }
}

/* Compact kernels: each query sums over the sites of its support only,
 * found by the radius grid; polynomial part as in the dense path.  The
 * scratch (*idx, *d2, room *cap) grows when a support is larger than any
 * seen; returns 0, or -1 when it cannot. */
static int eval_compact(const frond_rbf *r, frond_index i0, frond_index i1, const double *q,
                        frond_index m, double *val, double *grad, double *lap, frond_index **idx,
                        double **d2, frond_index *cap)
{
  const frond_index n = r->n, N = n + r->npoly;
  const int nv = r->nvalues;
  const frond_kernel *k = frond_rbf_settings_kernel(&r->set);
  const double c = r->cu;
  const double fv = r->fscale, fg = r->fscale / r->frame.scale, fl2 = fg / r->frame.scale;
  for (frond_index i = i0; i < i1; i++) {
    double x = (q[2 * i] - r->frame.cx) / r->frame.scale;
    double y = (q[2 * i + 1] - r->frame.cy) / r->frame.scale;
    frond_index got = frond__grid_radius(r->grid, x, y, c, *cap, *idx, *d2);
    if (got > *cap) {
      frond_index room = got + got / 2;
      frond_index *ni = realloc(*idx, sizeof(frond_index) * (size_t)room);
      if (ni) *idx = ni;
      double *nd = ni ? realloc(*d2, sizeof(double) * (size_t)room) : NULL;
      if (nd) *d2 = nd;
      if (!ni || !nd) return -1;
      *cap = room;
      got = frond__grid_radius(r->grid, x, y, c, *cap, *idx, *d2);
    }
    const frond_index *id = *idx;
    const double *dd = *d2;
    double p[FROND__POLY_MAX], pu[FROND__POLY_MAX], pv[FROND__POLY_MAX], pl[FROND__POLY_MAX];
    if (r->npoly > 0) frond__poly_eval(r->degree, x, y, p, pu, pv, pl);
    for (int s = 0; s < nv; s++) {
      const double *a = r->coef + s * N, *b = a + n;
      double f = 0, gx = 0, gy = 0, fl = 0;
      for (frond_index t = 0; t < got; t++) {
        frond_index j = id[t];
        double rr = sqrt(dd[t]);
        if (val) f += a[j] * k->phi(rr, c);
        if (grad) {
          double w = a[j] * k->dphi_over_r(rr, c);
          gx += w * (x - r->xy[2 * j]);
          gy += w * (y - r->xy[2 * j + 1]);
        }
        if (lap) fl += a[j] * k->lap(rr, c);
      }
      for (int e = 0; e < r->npoly; e++) {
        f += b[e] * p[e];
        gx += b[e] * pu[e];
        gy += b[e] * pv[e];
        fl += b[e] * pl[e];
      }
      frond_index o = s * m + i;
      if (val) val[o] = fv * f;
      if (grad) {
        grad[2 * o] = fg * gx;
        grad[2 * o + 1] = fg * gy;
      }
      if (lap) lap[o] = fl2 * fl;
    }
  }
  return 0;
}

static frond_status rbf_eval_compact(const frond_rbf *r, frond_index m, const double *q,
                                     double *val, double *grad, double *lap)
{
  enum { BLOCK = 256 };
  const frond_index blocks = (m + BLOCK - 1) / BLOCK;
  int nomem = 0;
#pragma omp parallel reduction(| : nomem) if (m > 1024)
  {
    frond_index cap = 256;
    frond_index *idx = frond__malloc_array(cap, sizeof(frond_index));
    double *d2 = frond__malloc_array(cap, sizeof(double));
    if (!idx || !d2) nomem = 1;
#pragma omp for schedule(dynamic, 4)
    for (frond_index bk = 0; bk < blocks; bk++) {
      if (nomem) continue;
      frond_index i0 = bk * BLOCK, i1 = i0 + BLOCK < m ? i0 + BLOCK : m;
      if (eval_compact(r, i0, i1, q, m, val, grad, lap, &idx, &d2, &cap) != 0) nomem = 1;
    }
    free(idx);
    free(d2);
  }
  return nomem ? FROND_ERR_NOMEM : FROND_OK;
}

/* Far from the sites, the kernel sum of a growing kernel cancels (its
 * coefficients sum to zero against the polynomials) down to rounding:
 * about eps sqrt(n) sum |a_j| phi(R), R the query's largest distance to a
 * site, which at (1e20, 1e20) swamped MQ's true value by nine orders.  A
 * query whose bound passes a thousandth of the values' largest magnitude
 * gets NaN, and the call FROND_WARN_FAR_FIELD; inside and near the sites
 * the bound is far below (it reaches 1e-3 only at about 1e13 site
 * extents for a well-scaled MQ fit).  Within the sites' own radius a query
 * is never far: there the bound says how well conditioned the fit is, which
 * the fit reports (an 8-site phs5 fit with rcond 2e-12 once gave NaN at
 * half of its own sites). */
static frond_status mask_far_field(const frond_rbf *r, frond_index m, const double *q,
                                   double *val, double *grad, double *lap)
{
  const frond_kernel *k = frond_rbf_settings_kernel(&r->set);
  const double umax = r->umax, amax = r->amax;
  const double phi0 = fabs(k->phi(0, r->cu)), scale = 8 * DBL_EPSILON * sqrt((double)r->n) * amax;
  frond_index far = 0;
  for (frond_index i = 0; i < m; i++) {
    double ux = (q[2 * i] - r->frame.cx) / r->frame.scale, uy = (q[2 * i + 1] - r->frame.cy) / r->frame.scale;
    if (hypot(ux, uy) <= umax) continue;
    double R = hypot(ux, uy) + umax, noise = scale * fmax(fabs(k->phi(R, r->cu)), phi0);
    if (!(noise > 1e-3)) continue;
    far++;
    for (int s = 0; s < r->nvalues; s++) {
      frond_index o = s * m + i;
      if (val) val[o] = NAN;
      if (grad) grad[2 * o] = grad[2 * o + 1] = NAN;
      if (lap) lap[o] = NAN;
    }
  }
  return far ? FROND_WARN_FAR_FIELD : FROND_OK;
}

static frond_status frond_rbf_eval_body(const frond_rbf *r, frond_index m, const double *q, double *val,
                            double *grad, double *lap)
{
  if (!r) return FROND_ERR_INVALID;
  if (!r->fitted) return FROND_ERR_STATE;
  if (m < 0 || (m > 0 && !q)) return FROND_ERR_INVALID;
  if (m == 0 || (!val && !grad && !lap)) return FROND_OK;
  if (frond__rbf_compact_eval(r)) return rbf_eval_compact(r, m, q, val, grad, lap);
  const frond_index chunks = (m + EVAL_QB - 1) / EVAL_QB;
  const int nv = r->nvalues;
  int nomem = 0;
  /* threads only pay off once there are a few hundred thousand kernel values */
#pragma omp parallel reduction(| : nomem) if (m * r->n >= (1 << 18) && chunks > 1)
  {
    double *T = frond__malloc_array(EVAL_QB * EVAL_SB, sizeof(double));
    double *acc = frond__malloc_array(EVAL_QB * 5 * nv, sizeof(double));
    if (!T || !acc) nomem = 1;
#pragma omp for schedule(dynamic, 4)
    for (frond_index c = 0; c < chunks; c++) {
      if (!T || !acc) continue;
      frond_index i0 = c * EVAL_QB, qb = m - i0 < EVAL_QB ? m - i0 : EVAL_QB;
      eval_chunk(r, i0, qb, q, m, val, grad, lap, T, acc);
    }
    free(T);
    free(acc);
  }
  return nomem ? FROND_ERR_NOMEM : mask_far_field(r, m, q, val, grad, lap);
}

frond_status frond_rbf_eval(const frond_rbf *r, frond_index m, const double *q, double *val,
                            double *grad, double *lap)
{
  if (!r) return FROND_ERR_INVALID;
  frond__threads t = frond__threads_enter(r->threads);
  frond_status st = frond_rbf_eval_body(r, m, q, val, grad, lap);
  frond__threads_leave(t);
  return st;
}

frond_status frond_rbf_eval_distributed(frond_rbf *r, frond_index m, const double *q,
                                        double *val, double *grad, double *lap)
{
  if (!r) return FROND_ERR_INVALID;
  if (!r->fitted) return FROND_ERR_STATE;
  int rank = 0, size = 1;
  frond_factor_comm(r->factor, &rank, &size);
  if (size <= 1 || m < 0) return frond_rbf_eval(r, m, q, val, grad, lap);
  /* this rank's share, in rank order, so that the gathers concatenate */
  frond_index i0 = (frond_index)((double)m * rank / size);
  frond_index i1 = (frond_index)((double)m * (rank + 1) / size);
  if (rank == size - 1) i1 = m;
  frond_index ml = i1 - i0;
  const int nv = r->nvalues;
  double *lv = val ? frond__malloc_array(ml * nv, sizeof(double)) : NULL;
  double *lg = grad ? frond__malloc_array(2 * ml * nv, sizeof(double)) : NULL;
  double *ll = lap ? frond__malloc_array(ml * nv, sizeof(double)) : NULL;
  /* every rank must reach the gathers, even after a local failure: the
   * flags of up to 64 ranks live on the stack (beyond, a process that
   * cannot allocate 8 bytes a rank has failed already) */
  double fixed[64], *flags = size <= 64 ? fixed : frond__malloc_array(size, sizeof(double));
  if (!flags) {
    free(lv);
    free(lg);
    free(ll);
    return FROND_ERR_NOMEM;
  }
  frond_status st = FROND_OK;
  if ((val && !lv) || (grad && !lg) || (lap && !ll)) st = FROND_ERR_NOMEM;
  frond_status local = st >= 0 ? frond_rbf_eval(r, ml, q + 2 * i0, lv, lg, ll) : st;
  double flag = local < 0 ? 1.0 : 0.0;
  st = frond_factor_allgather(r->factor, &flag, 1, flags, &r->err);
  int failed = st < 0;
  for (int k = 0; k < size && !failed; k++) failed = flags[k] != 0;
  if (flags != fixed) free(flags);
  for (int s = 0; s < nv && !failed && st >= 0; s++) {
    if (val) st = frond_factor_allgather(r->factor, lv + s * ml, ml, val + s * m, &r->err);
    if (grad && st >= 0)
      st = frond_factor_allgather(r->factor, lg + 2 * s * ml, 2 * ml, grad + 2 * s * m, &r->err);
    if (lap && st >= 0) st = frond_factor_allgather(r->factor, ll + s * ml, ml, lap + s * m, &r->err);
  }
  free(lv);
  free(lg);
  free(ll);
  if (failed && st >= 0) st = local < 0 ? local : FROND_ERR_NOMEM;
  return st;
}
