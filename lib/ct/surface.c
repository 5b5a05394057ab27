/* Clough-Tocher surfaces: one macro-element per triangle of a mesh. */
#include <math.h>
#include <stdlib.h>

#include "ct_impl.h"
#include "core/internal.h"

/* Below this many queries the threads cost more than they save. */
#define PARALLEL_MIN 4096

frond_status frond_ct_create(frond_ct **out, const frond_mesh *m, const double *f,
                             const double *grad, const double *mid, frond_error *err)
{
  if (!out) return frond__fail(err, FROND_ERR_INVALID, "ct: NULL output pointer");
  *out = NULL;
  if (!m || !f || !grad)
    return frond__fail(err, FROND_ERR_INVALID, "ct: NULL %s", !m ? "mesh" : !f ? "values"
                                                                          : "gradients");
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

  frond_ct *ct = malloc(sizeof *ct);
  if (!ct) return frond__fail(err, FROND_ERR_NOMEM, "ct: out of memory");
  ct->mesh = m;
  ct->ntri = ntri;
  ct->el = frond__malloc_array(ntri, sizeof *ct->el);
  if (!ct->el) {
    free(ct);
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
    const double *mt = mid ? mid + 6 * t : NULL;
    if (frond_ct_element_setup(&ct->el[t], p, fv, gv, mt) != FROND_OK) {
      /* the data were checked above, so it is the midpoint data or the shape */
      int bad_mid = 0;
      for (int j = 0; mt && j < 6; j++) bad_mid |= !isfinite(mt[j]);
      frond_ct_destroy(&ct);
      if (bad_mid)
        return frond__fail(err, FROND_ERR_INVALID,
                           "ct: midpoint gradient of triangle %lld is not finite", (long long)t);
      return frond__fail(err, FROND_ERR_INVALID, "ct: triangle %lld is degenerate",
                         (long long)t);
    }
  }
  *out = ct;
  return FROND_OK;
}

void frond_ct_destroy(frond_ct **ct)
{
  if (!ct || !*ct) return;
  free((*ct)->el);
  free(*ct);
  *ct = NULL;
}

const frond_ct_element *frond_ct_element_of(const frond_ct *ct, frond_index t)
{
  if (!ct || t < 0 || t >= ct->ntri) return NULL;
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
    frond_index t[BLOCK];
    for (frond_index j = 0; j < m; j++) {
      frond_index tj = frond_locate(L, q[2 * (i0 + j)], q[2 * (i0 + j) + 1], NULL);
      /* a locator of another mesh must not send us out of bounds */
      t[j] = tj < ntri ? tj : -1;
#if defined(__GNUC__)
      if (t[j] >= 0) {
        const char *c = (const char *)&el[t[j]];
        for (size_t off = 0; off < sizeof *el; off += 64) __builtin_prefetch(c + off);
      }
#endif
    }
    for (frond_index j = 0; j < m; j++) {
      frond_index i = i0 + j;
      if (tri) tri[i] = t[j];
      if (t[j] < 0) {
        val[i] = NAN;
        if (grad) grad[2 * i] = grad[2 * i + 1] = NAN;
        continue;
      }
      frond_ct_element_eval(&el[t[j]], q[2 * i], q[2 * i + 1], &val[i],
                            grad ? &grad[2 * i] : NULL, NULL);
    }
  }
  return FROND_OK;
}
