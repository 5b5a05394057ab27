/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Clough-Tocher surfaces: one macro-element per triangle of a mesh. */
#include <math.h>
#include <stdlib.h>

#include "../mesh/mesh_impl.h"
#include "ct_impl.h"
#include "core/internal.h"

/* Below this many queries the threads cost more than they save. */
#define PARALLEL_MIN 4096

/* A sliver is a segment to working precision, with its third vertex between
 * the ends of its longest edge: a point in it takes the surface's own edge
 * cubic along the short edge nearest to it (the cubic Hermite of the ends'
 * values and tangential derivatives, which every element sharing that edge
 * takes on it too), and a normal derivative interpolated linearly between
 * the ends.  So the surface takes the data at every vertex, slivers' included
 * (one whose triangles are all slivers, on a hull of nearly collinear sites,
 * had no sound cubic that holds it), and meets the sound triangles across
 * the short edges.  e holds the vertices in p, the values in b[0..2] and the
 * gradients in b[3..8]. */
static void sliver_eval(const frond_ct_element *e, double x, double y, double *val, double *grad)
{
  const double *p = e->p, *f = e->b, *g = e->b + 3;
  int r = 0; /* the vertex opposite the longest edge */
  double longest = -1;
  for (int k = 0; k < 3; k++) {
    int a = (k + 1) % 3, b = (k + 2) % 3;
    double dx = p[2 * b] - p[2 * a], dy = p[2 * b + 1] - p[2 * a + 1], l = fmax(fabs(dx), fabs(dy));
    if (l > longest) longest = l, r = k;
  }
  int best_i = -1, best_j = -1;
  double best_dist = INFINITY, best_u = 0, m = 1, ux = 0, uy = 0, l2 = 1;
  for (int side = 0; side < 2; side++) {
    int i = side ? r : (r + 1) % 3, j = side ? (r + 2) % 3 : r;
    /* in units of the edge's larger component: no underflow or overflow */
    double dx = p[2 * j] - p[2 * i], dy = p[2 * j + 1] - p[2 * i + 1], s = fmax(fabs(dx), fabs(dy));
    if (!(s > 0)) continue;
    double ex = dx / s, ey = dy / s, qx = (x - p[2 * i]) / s, qy = (y - p[2 * i + 1]) / s;
    double el2 = ex * ex + ey * ey, u = (qx * ex + qy * ey) / el2;
    u = u < 0 ? 0 : u > 1 ? 1 : u;
    double dist = s * hypot(qx - u * ex, qy - u * ey);
    if (dist < best_dist || best_i < 0) {
      best_dist = dist, best_i = i, best_j = j, best_u = u, m = s, ux = ex, uy = ey, l2 = el2;
    }
  }
  if (best_i < 0) { /* three coincident vertices: no triangle of a mesh */
    if (val) *val = NAN;
    if (grad) grad[0] = grad[1] = NAN;
    return;
  }
  int i = best_i, j = best_j;
  double u = best_u, v = 1 - u;
  /* tangential derivatives times the edge vector d = m (ux, uy) */
  double ti = m * (g[2 * i] * ux + g[2 * i + 1] * uy), tj = m * (g[2 * j] * ux + g[2 * j + 1] * uy);
  double c0 = f[i], c1 = f[i] + ti / 3, c2 = f[j] - tj / 3, c3 = f[j];
  if (val) *val = v * v * v * c0 + 3 * v * u * (v * c1 + u * c2) + u * u * u * c3;
  if (grad) {
    /* d/du of the cubic is the derivative along d; over |d|^2 it is the
     * tangential part of the gradient per unit vector d */
    double du = 3 * (v * v * (c1 - c0) + 2 * u * v * (c2 - c1) + u * u * (c3 - c2));
    double tang = du / (m * m * l2);
    double len = sqrt(l2), nx = -uy / len, ny = ux / len;
    double gn = v * (g[2 * i] * nx + g[2 * i + 1] * ny) + u * (g[2 * j] * nx + g[2 * j + 1] * ny);
    grad[0] = tang * m * ux + gn * nx;
    grad[1] = tang * m * uy + gn * ny;
  }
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
    /* what sliver_eval needs, in the element's slot */
    for (int j = 0; j < 6; j++) ct->el[t].p[j] = p[j];
    for (int j = 0; j < 19; j++) ct->el[t].b[j] = j < 3 ? fv[j] : j < 9 ? gv[j - 3] : NAN;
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
      if (ct->sliver && ct->sliver[e[j]])
        sliver_eval(&el[e[j]], q[2 * i], q[2 * i + 1], &val[i], grad ? &grad[2 * i] : NULL);
      else
        frond_ct_element_eval(&el[e[j]], q[2 * i], q[2 * i + 1], &val[i],
                              grad ? &grad[2 * i] : NULL, NULL);
    }
  }
  return FROND_OK;
}
