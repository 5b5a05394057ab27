/* Blocked evaluation of the global RBF interpolant: kernel matrices for a
 * block of queries are formed in parallel, then BLAS multiplies them by the
 * coefficients of every value set at once. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "../solver/lapack.h"
#include "rbf_impl.h"

/* Queries per block: about 4 MiB of kernel matrix, so a block stays in cache
 * while BLAS reads it, and at least 8 rows so the product is not a dot. */
static frond_index block_rows(frond_index n)
{
  frond_index b = (frond_index)(524288 / (n > 0 ? n : 1));
  if (b < 8) b = 8;
  if (b > 1024) b = 1024;
  return b;
}

/* K[i + j*m] = f(|q_i - x_j|^2) for a block of m queries, parallel over sites. */
static void kernel_block(frond_kernel_block_fn f, double c, frond_index m, const double *q,
                         frond_index n, const double *xy, double *K)
{
#pragma omp parallel for schedule(static) if (m * n >= (1 << 18))
  for (frond_index j = 0; j < n; j++) {
    double *col = K + j * m;
    double xj = xy[2 * j], yj = xy[2 * j + 1];
    for (frond_index i = 0; i < m; i++) {
      double dx = q[2 * i] - xj, dy = q[2 * i + 1] - yj;
      col[i] = dx * dx + dy * dy;
    }
    f(m, col, c, col);
  }
}

/* C (m x k, ldc) = K (m x n) * W (n x k, ldw) */
static void gemm(frond_index m, frond_index k, frond_index n, const double *K, const double *W,
                 frond_index ldw, double *C, frond_index ldc)
{
  int im = (int)m, ik = (int)k, in = (int)n, ilw = (int)ldw, ilc = (int)ldc;
  double one = 1.0, zero = 0.0;
  dgemm_("N", "N", &im, &ik, &in, &one, K, &im, W, &ilw, &zero, C, &ilc, 1, 1);
}

frond_status frond_rbf_eval(const frond_rbf *r, frond_index m, const double *q, double *val,
                            double *grad, double *lap)
{
  if (!r) return FROND_ERR_INVALID;
  if (!r->fitted) return FROND_ERR_STATE;
  if (m < 0 || (m > 0 && !q)) return FROND_ERR_INVALID;
  if (m == 0 || (!val && !grad && !lap)) return FROND_OK;
  const frond_index n = r->n, N = n + r->npoly, nv = r->nvalues;
  const frond_index B = block_rows(n);
  const frond_kernel *k = r->kernel;
  double *K = frond__malloc_array(B * n, sizeof(double));
  double *C = frond__malloc_array(B * 3 * nv, sizeof(double));
  if (!K || !C) {
    free(K);
    free(C);
    return FROND_ERR_NOMEM;
  }
  const double sc = r->frame.scale;
  for (frond_index i0 = 0; i0 < m; i0 += B) {
    frond_index mb = m - i0 < B ? m - i0 : B;
    const double *qb = q + 2 * i0;
    if (val) {
      kernel_block(k->phi_block, r->c, mb, qb, n, r->xy, K);
      gemm(mb, nv, n, K, r->coef, N, C, mb);
      for (frond_index s = 0; s < nv; s++) memcpy(val + s * m + i0, C + s * mb, sizeof(double) * (size_t)mb);
    }
    if (grad) {
      kernel_block(k->dphi_over_r_block, r->c, mb, qb, n, r->xy, K);
      gemm(mb, 3 * nv, n, K, r->wgrad, n, C, mb);
      for (frond_index s = 0; s < nv; s++) {
        const double *ga = C + 3 * s * mb, *gx = ga + mb, *gy = gx + mb;
        for (frond_index i = 0; i < mb; i++) {
          double *g = grad + 2 * (s * m + i0 + i);
          g[0] = (qb[2 * i] - r->frame.cx) * ga[i] - gx[i];
          g[1] = (qb[2 * i + 1] - r->frame.cy) * ga[i] - gy[i];
        }
      }
    }
    if (lap) {
      kernel_block(k->lap_block, r->c, mb, qb, n, r->xy, K);
      gemm(mb, nv, n, K, r->coef, N, C, mb);
      for (frond_index s = 0; s < nv; s++) memcpy(lap + s * m + i0, C + s * mb, sizeof(double) * (size_t)mb);
    }
    if (r->npoly > 0) {
      double p[10], pu[10], pv[10], pl[10];
      for (frond_index i = 0; i < mb; i++) {
        double u = (qb[2 * i] - r->frame.cx) / sc, v = (qb[2 * i + 1] - r->frame.cy) / sc;
        frond__poly_eval(r->degree, u, v, p, pu, pv, pl);
        for (frond_index s = 0; s < nv; s++) {
          const double *b = r->coef + s * N + n;
          double f = 0, fu = 0, fv = 0, fl = 0;
          for (int a = 0; a < r->npoly; a++) {
            f += b[a] * p[a];
            fu += b[a] * pu[a];
            fv += b[a] * pv[a];
            fl += b[a] * pl[a];
          }
          if (val) val[s * m + i0 + i] += f;
          if (grad) {
            grad[2 * (s * m + i0 + i)] += fu / sc;
            grad[2 * (s * m + i0 + i) + 1] += fv / sc;
          }
          if (lap) lap[s * m + i0 + i] += fl / (sc * sc);
        }
      }
    }
  }
  free(K);
  free(C);
  return FROND_OK;
}
