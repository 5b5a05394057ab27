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
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "../solver/lapack.h"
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
 * polynomial part.  acc holds EVAL_QB x (5 nv) accumulators. */
static void eval_chunk(const frond_rbf *r, frond_index i0, frond_index qb, const double *q,
                       frond_index m, double *val, double *grad, double *lap, double *T,
                       double *acc)
{
  const frond_index n = r->n, N = n + r->npoly;
  const int nv = r->nvalues;
  const frond_kernel *k = r->kernel;
  double *av = acc, *ag = acc + EVAL_QB * nv, *al = acc + 4 * EVAL_QB * nv;
  memset(acc, 0, sizeof(double) * EVAL_QB * 5 * (size_t)nv);
  const double *qc = q + 2 * i0;
  for (frond_index j0 = 0; j0 < n; j0 += EVAL_SB) {
    frond_index sb = n - j0 < EVAL_SB ? n - j0 : EVAL_SB;
    const double *x = r->xy + 2 * j0;
    if (val) {
      tile_kernel(k->phi_block, r->c, qb, qc, sb, x, T);
      tile_product(qb, sb, nv, T, r->coef + j0, N, av);
    }
    if (grad) {
      tile_kernel(k->dphi_over_r_block, r->c, qb, qc, sb, x, T);
      tile_product(qb, sb, 3 * nv, T, r->wgrad + j0, n, ag);
    }
    if (lap) {
      tile_kernel(k->lap_block, r->c, qb, qc, sb, x, T);
      tile_product(qb, sb, nv, T, r->coef + j0, N, al);
    }
  }
  const double sc = r->frame.scale;
  for (frond_index i = 0; i < qb; i++) {
    double qx = qc[2 * i] - r->frame.cx, qy = qc[2 * i + 1] - r->frame.cy;
    double p[10], pu[10], pv[10], pl[10];
    if (r->npoly > 0) frond__poly_eval(r->degree, qx / sc, qy / sc, p, pu, pv, pl);
    for (int s = 0; s < nv; s++) {
      const double *b = r->coef + s * N + n;
      double f = 0, fu = 0, fv = 0, fl = 0;
      for (int a = 0; a < r->npoly; a++) {
        f += b[a] * p[a];
        fu += b[a] * pu[a];
        fv += b[a] * pv[a];
        fl += b[a] * pl[a];
      }
      frond_index o = s * m + i0 + i;
      if (val) val[o] = av[s * EVAL_QB + i] + f;
      if (grad) {
        /* grad s(q) = q' (G a) - G (a x') with x' centred: see frond_rbf_fit */
        const double *g = ag + 3 * s * EVAL_QB;
        grad[2 * o] = qx * g[i] - g[EVAL_QB + i] + fu / sc;
        grad[2 * o + 1] = qy * g[i] - g[2 * EVAL_QB + i] + fv / sc;
      }
      if (lap) lap[o] = al[s * EVAL_QB + i] + fl / (sc * sc);
    }
  }
}

frond_status frond_rbf_eval(const frond_rbf *r, frond_index m, const double *q, double *val,
                            double *grad, double *lap)
{
  if (!r) return FROND_ERR_INVALID;
  if (!r->fitted) return FROND_ERR_STATE;
  if (m < 0 || (m > 0 && !q)) return FROND_ERR_INVALID;
  if (m == 0 || (!val && !grad && !lap)) return FROND_OK;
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
  return nomem ? FROND_ERR_NOMEM : FROND_OK;
}
