/* Clough-Tocher surfaces: one macro-element per triangle of a mesh. */
#include <math.h>
#include <stdlib.h>

#include "../mesh/mesh_impl.h"
#include "ct_impl.h"
#include "core/internal.h"

/* Below this many queries the threads cost more than they save. */
#define PARALLEL_MIN 4096

/* How many slivers the search from one may cross; a hull of many nearly
 * collinear sites makes fans of them. */
#define SLIVER_REACH 256

/* Of the sound triangles bordering the slivers connected to sliver t0, the one
 * whose smallest barycentric coordinate of (x, y) is largest: the least
 * extrapolation.  -1 when there is none within reach. */
static frond_index sliver_element(const frond_ct *ct, frond_index t0, double x, double y)
{
  const frond_index *nb = frond_mesh_neighbors(ct->mesh);
  frond_index queue[SLIVER_REACH], best = -1;
  double best_min = -INFINITY;
  int head = 0, tail = 0;
  queue[tail++] = t0;
  while (head < tail) {
    frond_index t = queue[head++];
    for (int k = 0; k < 3; k++) {
      frond_index u = nb[3 * t + k];
      if (u < 0) continue;
      if (!ct->sliver[u]) {
        const double *p = ct->el[u].p;
        double d1x = p[2] - p[0], d1y = p[3] - p[1], d2x = p[4] - p[0], d2y = p[5] - p[1];
        double inv = 1 / (d1x * d2y - d2x * d1y), dx = x - p[0], dy = y - p[1];
        double l1 = (dx * d2y - dy * d2x) * inv, l2 = (d1x * dy - d1y * dx) * inv;
        double lo = fmin(1 - l1 - l2, fmin(l1, l2));
        if (lo > best_min) {
          best_min = lo;
          best = u;
        }
        continue;
      }
      int seen = 0;
      for (int j = 0; j < tail && !seen; j++) seen = queue[j] == u;
      if (!seen && tail < SLIVER_REACH) queue[tail++] = u;
    }
  }
  return best;
}

frond_status frond_ct_create(frond_ct **out, const frond_mesh *m, const double *f,
                             const double *grad, const double *mid, frond_error *err)
{
  if (!out) return frond__fail(err, FROND_ERR_INVALID, "ct: NULL output pointer");
  *out = NULL;
  if (!m || !f || !grad)
    return frond__fail(err, FROND_ERR_INVALID, "ct: NULL %s",
                       !m ? "mesh" : !f ? "values" : "gradients");
  frond_index n = frond_mesh_npoints(m), ntri = frond_mesh_ntriangles(m);
  const double *xy = frond_mesh_xy(m);
  const frond_index *tri = frond_mesh_triangles(m);
  for (frond_index i = 0; i < n; i++) {
    if (!isfinite(f[i]))
      return frond__fail(err, FROND_ERR_INVALID, "ct: value %lld is not finite", (long long)i);
    if (!isfinite(grad[2 * i]) || !isfinite(grad[2 * i + 1]))
      return frond__fail(err, FROND_ERR_INVALID, "ct: gradient %lld is not finite",
                         (long long)i);
  }
  for (frond_index i = 0; mid && i < 6 * ntri; i++)
    if (!isfinite(mid[i]))
      return frond__fail(err, FROND_ERR_INVALID,
                         "ct: midpoint gradient of triangle %lld is not finite",
                         (long long)(i / 6));

  frond_ct *ct = calloc(1, sizeof *ct);
  if (!ct) return frond__fail(err, FROND_ERR_NOMEM, "ct: out of memory");
  ct->mesh = m;
  ct->ntri = ntri;
  ct->el = frond__malloc_array(ntri, sizeof *ct->el);
  if (!ct->el) {
    frond_ct_destroy(&ct);
    return frond__fail(err, FROND_ERR_NOMEM, "ct: out of memory for %lld elements",
                       (long long)ntri);
  }

  for (frond_index t = 0; t < ntri; t++) {
    double p[6], fv[3], gv[6];
    for (int j = 0; j < 3; j++) {
      frond_index v = tri[3 * t + j];
      p[2 * j] = xy[2 * v];
      p[2 * j + 1] = xy[2 * v + 1];
      fv[j] = f[v];
      gv[2 * j] = grad[2 * v];
      gv[2 * j + 1] = grad[2 * v + 1];
    }
    if (frond_ct_element_setup(&ct->el[t], p, fv, gv, mid ? mid + 6 * t : NULL) == FROND_OK)
      continue;
    /* the data are finite, so the triangle is flat to working precision */
    if (!ct->sliver && !(ct->sliver = frond__calloc_array(ntri, 1))) {
      frond_ct_destroy(&ct);
      return frond__fail(err, FROND_ERR_NOMEM, "ct: out of memory");
    }
    ct->sliver[t] = 1;
    ct->nsliver++;
    for (int j = 0; j < 6; j++) ct->el[t].p[j] = NAN;
    for (int j = 0; j < 19; j++) ct->el[t].b[j] = NAN;
  }
  if (ntri > 0 && ct->nsliver == ntri) {
    frond_ct_destroy(&ct);
    return frond__fail(err, FROND_ERR_INVALID,
                       "ct: all %lld triangles are flat to working precision", (long long)ntri);
  }
  *out = ct;
  return FROND_OK;
}

void frond_ct_destroy(frond_ct **ct)
{
  if (!ct || !*ct) return;
  free((*ct)->el);
  free((*ct)->sliver);
  free(*ct);
  *ct = NULL;
}

const frond_ct_element *frond_ct_element_of(const frond_ct *ct, frond_index t)
{
  /* a sliver has no element of its own */
  if (!ct || t < 0 || t >= ct->ntri || (ct->sliver && ct->sliver[t])) return NULL;
  return &ct->el[t];
}

/* Queries per block: all of a block are located before any is evaluated, so
 * that the elements' cache misses overlap instead of queueing behind the
 * walks. */
#define BLOCK 32

frond_status frond_ct_eval(const frond_ct *ct, const frond_locator *L, frond_index nq,
                           const double *q, double *val, double *grad, frond_index *tri)
{
  if (!ct || !L || nq < 0 || (nq > 0 && (!q || !val))) return FROND_ERR_INVALID;
  const frond_ct_element *el = ct->el;
  const frond_index ntri = ct->ntri, nblocks = (nq + BLOCK - 1) / BLOCK;

#ifdef _OPENMP
#pragma omp parallel for schedule(static) if (nq >= PARALLEL_MIN)
#endif
  for (frond_index blk = 0; blk < nblocks; blk++) {
    frond_index i0 = blk * BLOCK, m = nq - i0 < BLOCK ? nq - i0 : BLOCK;
    frond_index t[BLOCK], e[BLOCK];
    for (frond_index j = 0; j < m; j += FROND__LOCATE_BATCH) {
      frond_index len = m - j < FROND__LOCATE_BATCH ? m - j : FROND__LOCATE_BATCH;
      frond__locate_batch(L, len, q + 2 * (i0 + j), t + j, NULL);
    }
    for (frond_index j = 0; j < m; j++) {
      frond_index tj = t[j];
      /* a locator of another mesh must not send us out of bounds */
      t[j] = tj < ntri ? tj : -1;
      e[j] = t[j];
      if (e[j] >= 0 && ct->sliver && ct->sliver[e[j]])
        e[j] = sliver_element(ct, e[j], q[2 * (i0 + j)], q[2 * (i0 + j) + 1]);
#if defined(__GNUC__)
      if (e[j] >= 0) {
        const char *c = (const char *)&el[e[j]];
        for (size_t off = 0; off < sizeof *el; off += 64) __builtin_prefetch(c + off);
      }
#endif
    }
    for (frond_index j = 0; j < m; j++) {
      frond_index i = i0 + j;
      if (tri) tri[i] = t[j];
      if (e[j] < 0) {
        val[i] = NAN;
        if (grad) grad[2 * i] = grad[2 * i + 1] = NAN;
        continue;
      }
      frond_ct_element_eval(&el[e[j]], q[2 * i], q[2 * i + 1], &val[i],
                            grad ? &grad[2 * i] : NULL, NULL);
    }
  }
  return FROND_OK;
}
