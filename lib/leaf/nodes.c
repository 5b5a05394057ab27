/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Triangulation nodes: the seed's quality-mesh route (Gmsh, snapped to scan
 * points) or greedy error-driven insertion, then the tail problem. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/blas.h"
#include "frond/mesh.h"
#include "frond/qmesh.h"
#include "leaf_impl.h"

/* ---- a Delaunay triangulation restricted to the outline ------------------------ */

/* Delaunay triangulations put flat slivers between nearly collinear
 * boundary nodes and the chord across them; a Clough-Tocher element in one
 * is badly shaped (its error dominates a fit).  Peel every boundary triangle
 * whose angle opposite a boundary edge exceeds 150 degrees, until none is
 * left.  ntri triples in tri are compacted in place. */
static frond_status peel_slivers(frond_index n, const double *xy, frond_index *ntri, frond_index *tri,
                                 frond_error *err)
{
  const double flat = -0.8660254; /* cos 150 degrees */
  for (;;) {
    frond_mesh *mm = NULL;
    frond_status st = frond_mesh_from_triangles(&mm, n, xy, *ntri, tri, err);
    if (st != FROND_OK) return st;
    const frond_index *t3 = frond_mesh_triangles(mm), *nb = frond_mesh_neighbors(mm);
    frond_index w = 0;
    for (frond_index t = 0; t < *ntri; t++) {
      int sliver = 0;
      for (int k = 0; k < 3 && !sliver; k++) {
        if (nb[3 * t + k] >= 0) continue;
        const double *a = xy + 2 * t3[3 * t + k], *b = xy + 2 * t3[3 * t + (k + 1) % 3],
                     *c = xy + 2 * t3[3 * t + (k + 2) % 3];
        double ux = b[0] - a[0], uy = b[1] - a[1], vx = c[0] - a[0], vy = c[1] - a[1];
        sliver = ux * vx + uy * vy < flat * hypot(ux, uy) * hypot(vx, vy);
      }
      if (!sliver) memcpy(tri + 3 * w++, t3 + 3 * t, 3 * sizeof *tri);
    }
    frond_mesh_destroy(&mm);
    if (w == *ntri) return FROND_OK;
    if (w == 0) return frond__fail(err, FROND_ERR_TOO_FEW, "nodes: only slivers inside the outline");
    *ntri = w;
  }
}

frond_status frond__leaf_triangulate(const double *uvw, const double *poly, frond_index npoly,
                                     frond_index *nnodes, frond_index *nodes, frond_index *ntri,
                                     frond_index **tri, frond_error *err)
{
  frond_index m = *nnodes;
  *ntri = 0;
  *tri = NULL;
  double *xy = frond__malloc_array(2 * m, sizeof *xy);
  frond_index *map = frond__malloc_array(m, sizeof *map);
  frond_mesh *mesh = NULL;
  frond_status st = FROND_ERR_NOMEM;
  frond_index *keep = NULL;
  if (!xy || !map) goto done;
  for (frond_index i = 0; i < m; i++) {
    xy[2 * i] = uvw[3 * nodes[i]];
    xy[2 * i + 1] = uvw[3 * nodes[i] + 1];
  }
  if ((st = frond_mesh_delaunay(&mesh, m, xy, FROND_DELAUNAY_INCREMENTAL, err)) != FROND_OK) {
    frond__error_prefix(err, "nodes");
    goto done;
  }
  frond_index nt = frond_mesh_ntriangles(mesh);
  const frond_index *t3 = frond_mesh_triangles(mesh);
  st = FROND_ERR_NOMEM;
  keep = frond__malloc_array(3 * nt, sizeof *keep);
  if (!keep) goto done;
  frond_index k = 0;
  for (frond_index t = 0; t < nt; t++) {
    const frond_index *v = t3 + 3 * t;
    double cx = (xy[2 * v[0]] + xy[2 * v[1]] + xy[2 * v[2]]) / 3,
           cy = (xy[2 * v[0] + 1] + xy[2 * v[1] + 1] + xy[2 * v[2] + 1]) / 3;
    if (!poly || frond__point_in_polygon(npoly, poly, cx, cy)) {
      memcpy(keep + 3 * k, v, 3 * sizeof *v);
      k++;
    }
  }
  if (k == 0) {
    st = frond__fail(err, FROND_ERR_TOO_FEW, "nodes: no triangle inside the outline");
    goto done;
  }
  if ((st = peel_slivers(m, xy, &k, keep, err)) != FROND_OK) goto done;
  /* drop nodes in no triangle, renumber */
  for (frond_index i = 0; i < m; i++) map[i] = -1;
  for (frond_index j = 0; j < 3 * k; j++) map[keep[j]] = 0;
  frond_index w = 0;
  for (frond_index i = 0; i < m; i++)
    if (map[i] == 0) {
      map[i] = w;
      nodes[w++] = nodes[i];
    }
  for (frond_index j = 0; j < 3 * k; j++) keep[j] = map[keep[j]];
  *nnodes = w;
  *ntri = k;
  *tri = keep;
  keep = NULL;
  st = FROND_OK;
done:
  if (st == FROND_ERR_NOMEM) frond__fail(err, st, "out of memory in the triangulation");
  frond_mesh_destroy(&mesh);
  free(xy), free(map), free(keep);
  return st;
}

/* ---- the Gmsh route ------------------------------------------------------------- */

/* Snap each mesh node to a scan point: boundary nodes to the nearest outline
 * point (noutline 0: like the rest), the rest to the nearest point inside; a
 * point claimed twice is used once.  Returns the count. */
static frond_status snap_nodes(const double *uvw, frond_index n, const unsigned char *inside,
                               const frond_index *outline, frond_index noutline, frond_index m,
                               const double *xy, const unsigned char *onb, frond_index *nodes,
                               frond_index *count, frond_error *err)
{
  frond_index nin = 0;
  for (frond_index i = 0; i < n; i++) nin += inside[i] != 0;
  double *pin = frond__malloc_array(2 * nin, sizeof *pin);
  double *pout = frond__malloc_array(2 * noutline + 2, sizeof *pout);
  frond_index *ids = frond__malloc_array(nin, sizeof *ids);
  unsigned char *used = calloc((size_t)n, 1);
  frond__grid *gin = NULL, *gout = NULL;
  frond_status st = FROND_ERR_NOMEM;
  if (!pin || !pout || !ids || !used) goto done;
  frond_index j = 0;
  for (frond_index i = 0; i < n; i++)
    if (inside[i]) {
      pin[2 * j] = uvw[3 * i], pin[2 * j + 1] = uvw[3 * i + 1];
      ids[j++] = i;
    }
  for (frond_index i = 0; i < noutline; i++)
    pout[2 * i] = uvw[3 * outline[i]], pout[2 * i + 1] = uvw[3 * outline[i] + 1];
  if ((st = frond__grid_create(&gin, nin, pin, 0, err)) != FROND_OK) goto done;
  if (noutline > 0 && (st = frond__grid_create(&gout, noutline, pout, 0, err)) != FROND_OK) goto done;
  frond_index c = 0;
  /* boundary nodes first, so that the outline keeps its points */
  for (int pass = 0; pass < 2; pass++)
    for (frond_index i = 0; i < m; i++) {
      if ((onb[i] != 0) != (pass == 0)) continue;
      frond_index q;
      if (pass == 0 && gout) {
        frond__grid_knn(gout, xy[2 * i], xy[2 * i + 1], 1, &q, NULL);
        q = outline[q];
      } else {
        frond__grid_knn(gin, xy[2 * i], xy[2 * i + 1], 1, &q, NULL);
        q = ids[q];
      }
      if (used[q]) continue;
      used[q] = 1;
      nodes[c++] = q;
    }
  *count = c;
  st = FROND_OK;
done:
  if (st == FROND_ERR_NOMEM) frond__fail(err, st, "out of memory snapping nodes");
  frond__grid_destroy(&gin);
  frond__grid_destroy(&gout);
  free(pin), free(pout), free(ids), free(used);
  return st;
}

static frond_status gmsh_nodes(frond_leaf *L, const double *uvw, const unsigned char *inside,
                               frond_index nb, const frond_index *boundary, double h,
                               const frond_index *outline, frond_index noutline,
                               frond_index *nnodes, frond_index **nodes)
{
  double *poly = frond__malloc_array(2 * nb, sizeof *poly);
  if (!poly) return frond__fail(&L->err, FROND_ERR_NOMEM, "out of memory");
  for (frond_index i = 0; i < nb; i++)
    poly[2 * i] = uvw[3 * boundary[i]], poly[2 * i + 1] = uvw[3 * boundary[i] + 1];
  double guide[4], *g = NULL;
  frond_index ng = 0;
  if (L->nguide >= 2) {
    g = L->guide_uv;
    ng = L->nguide;
  } else if (L->guide != LEAF_GUIDE_NONE) {
    /* the seed's line: through the centroid of the outline, along u or v,
     * stopped a little short of the boundary */
    double cx = 0, cy = 0;
    for (frond_index i = 0; i < nb; i++) cx += poly[2 * i], cy += poly[2 * i + 1];
    cx /= (double)nb, cy /= (double)nb;
    int axis = L->guide == LEAF_GUIDE_U ? 0 : 1;
    double lo = INFINITY, hi = -INFINITY, c = axis ? cx : cy;
    for (frond_index i = 0, j = nb - 1; i < nb; j = i++) {
      /* crossings of the line (coordinate 1-axis fixed at c) with edge j-i */
      double a0 = poly[2 * j + !axis], a1 = poly[2 * i + !axis];
      if ((a0 > c) == (a1 > c)) continue;
      double t = (c - a0) / (a1 - a0);
      double x = poly[2 * j + axis] + t * (poly[2 * i + axis] - poly[2 * j + axis]);
      lo = fmin(lo, x), hi = fmax(hi, x);
    }
    if (hi - lo > 4 * h) {
      lo += h, hi -= h;
      guide[axis] = lo, guide[!axis] = c, guide[2 + axis] = hi, guide[2 + !axis] = c;
      if (frond__point_in_polygon(nb, poly, guide[0], guide[1]) &&
          frond__point_in_polygon(nb, poly, guide[2], guide[3])) {
        g = guide;
        ng = 2;
      }
    }
  }
  frond_index m = 0, nt = 0;
  double *xy = NULL;
  unsigned char *onb = NULL;
  frond_status st = frond_qmesh_polygon(nb, poly, h, ng, g, &m, &xy, &onb, &nt, NULL, &L->err);
  free(poly);
  if (st != FROND_OK) {
    frond__error_prefix(&L->err, "nodes (gmsh)");
    return st;
  }
  frond_index n = L->n;
  *nodes = frond__malloc_array(m, sizeof **nodes);
  if (!*nodes) st = frond__fail(&L->err, FROND_ERR_NOMEM, "out of memory");
  else
    /* a traced outline is dense: boundary nodes go to its points; a given
     * boundary is a few corners, and its edges' nodes go to the nearest scan
     * points, as the seed's Step 3 does */
    st = snap_nodes(uvw, n, inside, outline, L->boundary == LEAF_BOUNDARY_GIVEN ? 0 : noutline, m,
                    xy, onb, *nodes, nnodes, &L->err);
  free(xy), free(onb);
  return st;
}

/* ---- greedy insertion ----------------------------------------------------------- */

typedef struct candidate {
  double err;
  frond_index point;
} candidate;

static int cmp_candidate(const void *a, const void *b)
{
  const candidate *p = a, *q = b;
  if (p->err != q->err) return p->err > q->err ? -1 : 1;
  return p->point < q->point ? -1 : p->point > q->point;
}

/* Start from the boundary and the point nearest the centroid; in rounds,
 * put into every triangle the point where the piecewise-linear surface of
 * the nodes misses the target heights most, worst first, until the budget
 * or the tolerance is met.  The target is the smoothed scan, so noise does
 * not attract nodes. */
static frond_status greedy_nodes(frond_leaf *L, const double *uvw, const unsigned char *inside,
                                 frond_index nb, const frond_index *boundary, frond_index budget,
                                 const double *target, const double *poly, frond_index npoly,
                                 frond_index *nnodes, frond_index **nodes_out)
{
  frond_index n = L->n;
  frond_index *nodes = frond__malloc_array(budget + nb + 1, sizeof *nodes);
  unsigned char *isnode = calloc((size_t)n, 1);
  candidate *cand = NULL;
  frond_index *where = frond__malloc_array(n, sizeof *where);
  double *q = frond__malloc_array(2 * n, sizeof *q), *bary = frond__malloc_array(3 * n, sizeof *bary);
  frond_index *qidx = frond__malloc_array(n, sizeof *qidx);
  frond_status st = FROND_ERR_NOMEM;
  if (!nodes || !isnode || !where || !q || !bary || !qidx) goto fail;
  frond_index m = 0;
  for (frond_index i = 0; i < nb; i++)
    if (!isnode[boundary[i]]) isnode[boundary[i]] = 1, nodes[m++] = boundary[i];
  double cx = 0, cy = 0;
  frond_index nin = 0;
  for (frond_index i = 0; i < n; i++)
    if (inside[i]) cx += uvw[3 * i], cy += uvw[3 * i + 1], nin++;
  cx /= (double)nin, cy /= (double)nin;
  frond_index best = -1;
  double bd = INFINITY;
  for (frond_index i = 0; i < n; i++) {
    if (!inside[i] || isnode[i]) continue;
    double d = hypot(uvw[3 * i] - cx, uvw[3 * i + 1] - cy);
    if (d < bd) bd = d, best = i;
  }
  if (best >= 0) isnode[best] = 1, nodes[m++] = best;
  for (int round = 0; m < budget && round < 200; round++) {
    frond_index ntri = 0, *tri = NULL, mm = m;
    frond_index *work = frond__malloc_array(m, sizeof *work);
    if (!work) goto fail;
    memcpy(work, nodes, (size_t)m * sizeof *work);
    st = frond__leaf_triangulate(uvw, poly, npoly, &mm, work, &ntri, &tri, &L->err);
    if (st != FROND_OK) {
      free(work);
      goto fail;
    }
    double *xy = frond__malloc_array(2 * mm, sizeof *xy);
    frond_mesh *mesh = NULL;
    frond_locator *loc = NULL;
    st = FROND_ERR_NOMEM;
    if (xy) {
      for (frond_index i = 0; i < mm; i++) xy[2 * i] = uvw[3 * work[i]], xy[2 * i + 1] = uvw[3 * work[i] + 1];
      st = frond_mesh_from_triangles(&mesh, mm, xy, ntri, tri, &L->err);
      if (st == FROND_OK) st = frond_locator_create(&loc, mesh, &L->err);
    }
    frond_index nq = 0;
    for (frond_index i = 0; i < n; i++)
      if (inside[i] && !isnode[i]) {
        q[2 * nq] = uvw[3 * i], q[2 * nq + 1] = uvw[3 * i + 1];
        qidx[nq++] = i;
      }
    if (st == FROND_OK) st = frond_locate_many(loc, nq, q, where, bary);
    candidate *c = NULL;
    frond_index nc = 0;
    if (st == FROND_OK) {
      st = FROND_ERR_NOMEM;
      c = frond__malloc_array(ntri, sizeof *c);
      if (c) {
        st = FROND_OK;
        for (frond_index t = 0; t < ntri; t++) c[t] = (candidate){-1, -1};
        const frond_index *t3 = frond_mesh_triangles(mesh);
        for (frond_index j = 0; j < nq; j++) {
          frond_index t = where[j];
          if (t < 0) continue;
          double f = 0;
          for (int k = 0; k < 3; k++) f += bary[3 * j + k] * target[work[t3[3 * t + k]]];
          double e = fabs(f - target[qidx[j]]);
          if (e > c[t].err) c[t] = (candidate){e, qidx[j]};
        }
        for (frond_index t = 0; t < ntri; t++)
          if (c[t].point >= 0 && c[t].err > L->tolerance) c[nc++] = c[t];
        qsort(c, (size_t)nc, sizeof *c, cmp_candidate);
      }
    }
    frond_locator_destroy(&loc);
    frond_mesh_destroy(&mesh);
    free(xy), free(tri), free(work);
    if (st != FROND_OK) {
      free(c);
      goto fail;
    }
    if (nc == 0) {
      free(c);
      break;
    }
    /* at most half as many new nodes as there are, so that each round's
     * errors are measured on a surface close to the final one */
    frond_index add = nc < (m + 1) / 2 + 4 ? nc : (m + 1) / 2 + 4;
    if (add > budget - m) add = budget - m;
    for (frond_index j = 0; j < add; j++) {
      isnode[c[j].point] = 1;
      nodes[m++] = c[j].point;
    }
    free(c);
  }
  *nnodes = m;
  *nodes_out = nodes;
  nodes = NULL;
  st = FROND_OK;
fail:
  if (st == FROND_ERR_NOMEM) frond__fail(&L->err, st, "out of memory in greedy insertion");
  free(nodes), free(isnode), free(cand), free(where), free(q), free(bary), free(qidx);
  return st;
}

/* ---- the tail problem ------------------------------------------------------------ */

/* 1 when the stencil (idx, m nodes) determines a quadratic around (x0, y0)
 * well: the scaled Vandermonde matrix's squared condition number, from the
 * eigenvalues of its normal matrix, below 1e10. */
static int stencil_ok(const double *uvw, const frond_index *nodes, const frond_index *idx, int m,
                      double x0, double y0)
{
  if (m < 6) return 0;
  double h = 0;
  for (int j = 0; j < m; j++)
    h = fmax(h, hypot(uvw[3 * nodes[idx[j]]] - x0, uvw[3 * nodes[idx[j]] + 1] - y0));
  if (!(h > 0)) return 0;
  double a[36] = {0};
  for (int j = 0; j < m; j++) {
    double x = (uvw[3 * nodes[idx[j]]] - x0) / h, y = (uvw[3 * nodes[idx[j]] + 1] - y0) / h;
    double p[6] = {1, x, y, x * x, x * y, y * y};
    for (int r = 0; r < 6; r++)
      for (int c = 0; c < 6; c++) a[6 * r + c] += p[r] * p[c];
  }
  int six = 6, info = 0, lwork = 256, liwork = 64, iwork[64];
  double ev[6], work[256];
  dsyevd_("N", "U", &six, a, &six, ev, work, &lwork, iwork, &liwork, &info, 1, 1);
  return info == 0 && ev[0] > 1e-10 * ev[5];
}

enum { TAIL_ROUNDS = 40 };

frond_status frond__leaf_fix_tails(const double *uvw, const double *poly, frond_index npoly,
                                   int stencil_k, frond_index *nnodes, frond_index *nodes,
                                   frond_index *ntri, frond_index **tri, frond_index *dropped,
                                   frond_error *err)
{
  *dropped = 0;
  if (stencil_k < 1) stencil_k = 5;
  if (stencil_k > 16) stencil_k = 16;
  frond_status st = FROND_OK;
  for (int round = 0; round < TAIL_ROUNDS; round++) {
    frond_index m = *nnodes, nt = *ntri;
    const frond_index *t3 = *tri;
    double *xy = frond__malloc_array(2 * m, sizeof *xy), *angle = frond__calloc_array(m, sizeof *angle);
    unsigned char *onb = calloc((size_t)m, 1), *drop = calloc((size_t)m, 1);
    frond_mesh *mesh = NULL;
    frond__grid *g = NULL;
    st = FROND_ERR_NOMEM;
    if (!xy || !angle || !onb || !drop) goto round_done;
    for (frond_index i = 0; i < m; i++) xy[2 * i] = uvw[3 * nodes[i]], xy[2 * i + 1] = uvw[3 * nodes[i] + 1];
    if ((st = frond_mesh_from_triangles(&mesh, m, xy, nt, t3, err)) != FROND_OK) goto round_done;
    if ((st = frond__grid_create(&g, m, xy, 0, err)) != FROND_OK) goto round_done;
    const frond_index *tt = frond_mesh_triangles(mesh), *nbr = frond_mesh_neighbors(mesh);
    for (frond_index t = 0; t < nt; t++)
      for (int k = 0; k < 3; k++) {
        frond_index a = tt[3 * t + k], b = tt[3 * t + (k + 1) % 3], c = tt[3 * t + (k + 2) % 3];
        if (nbr[3 * t + k] < 0) onb[b] = onb[c] = 1;
        double ux = xy[2 * b] - xy[2 * a], uy = xy[2 * b + 1] - xy[2 * a + 1];
        double vx = xy[2 * c] - xy[2 * a], vy = xy[2 * c + 1] - xy[2 * a + 1];
        angle[a] += atan2(fabs(ux * vy - uy * vx), ux * vx + uy * vy);
      }
    frond_index bad = 0;
    for (frond_index t = 0; t < nt; t++) {
      const frond_index *v = tt + 3 * t;
      /* the stencil of ct-rbf-local: the nearest nodes to each vertex and
       * to the centroid */
      frond_index idx[4 * 16], tmp[16];
      int ns = 0;
      double px[4], py[4];
      for (int k = 0; k < 3; k++) px[k] = xy[2 * v[k]], py[k] = xy[2 * v[k] + 1];
      px[3] = (px[0] + px[1] + px[2]) / 3, py[3] = (py[0] + py[1] + py[2]) / 3;
      for (int k = 0; k < 4; k++) {
        int got = frond__grid_knn(g, px[k], py[k], stencil_k, tmp, NULL);
        for (int j = 0; j < got; j++) {
          int seen = 0;
          for (int r = 0; r < ns && !seen; r++) seen = idx[r] == tmp[j];
          if (!seen) idx[ns++] = tmp[j];
        }
      }
      if (stencil_ok(uvw, nodes, idx, ns, px[3], py[3])) continue;
      /* the seed's remedy: drop the sharpest boundary node of the triangle,
       * so that bigger triangles with enough data replace the tail's */
      frond_index pick = -1;
      for (int k = 0; k < 3; k++)
        if (onb[v[k]] && (pick < 0 || angle[v[k]] < angle[pick])) pick = v[k];
      if (pick >= 0 && !drop[pick]) {
        drop[pick] = 1;
        bad++;
      }
    }
    if (bad == 0) {
      st = FROND_OK;
    } else {
      frond_index w = 0;
      for (frond_index i = 0; i < m; i++)
        if (!drop[i]) nodes[w++] = nodes[i];
      *dropped += m - w;
      *nnodes = w;
      free(*tri);
      *tri = NULL;
      st = frond__leaf_triangulate(uvw, poly, npoly, nnodes, nodes, ntri, tri, err);
    }
  round_done:
    if (st == FROND_ERR_NOMEM) frond__fail(err, st, "out of memory in the tail check");
    frond__grid_destroy(&g);
    frond_mesh_destroy(&mesh);
    free(xy), free(angle), free(onb), free(drop);
    if (st != FROND_OK || bad == 0) return st;
  }
  return st;
}

/* ---- the step ---------------------------------------------------------------------- */

frond_status frond__leaf_nodes(frond_leaf *L, const double *uvw, const unsigned char *inside,
                               const frond_index *outline, frond_index noutline,
                               frond_index nb, const frond_index *boundary, double h,
                               frond_index cap, const double *target, frond_index *nnodes,
                               frond_index **nodes, frond_index *ntri, frond_index **tri)
{
  *nnodes = 0;
  *nodes = NULL;
  *ntri = 0;
  *tri = NULL;
  double *poly = frond__malloc_array(2 * noutline, sizeof *poly);
  if (!poly) return frond__fail(&L->err, FROND_ERR_NOMEM, "out of memory");
  for (frond_index i = 0; i < noutline; i++)
    poly[2 * i] = uvw[3 * outline[i]], poly[2 * i + 1] = uvw[3 * outline[i] + 1];
  int route = L->nodes;
  if (route == LEAF_NODES_AUTO) route = frond_qmesh_available() ? LEAF_NODES_GMSH : LEAF_NODES_GREEDY;
  /* the boundary nodes, resampled from the outline at each edge length
   * tried (a given boundary is kept as given) */
  frond_index *bnd = frond__malloc_array(noutline > nb ? noutline : nb, sizeof *bnd);
  if (!bnd) {
    free(poly);
    return frond__fail(&L->err, FROND_ERR_NOMEM, "out of memory");
  }
  int given = L->boundary == LEAF_BOUNDARY_GIVEN;
  memcpy(bnd, boundary, (size_t)nb * sizeof *bnd);
  frond_status st;
  if (route == LEAF_NODES_GMSH) {
    /* coarsen until the node count is within the cap: max_fraction is a
     * hard limit, whatever edge length was asked for */
    for (int attempt = 0;; attempt++) {
      st = gmsh_nodes(L, uvw, inside, nb, bnd, h, outline, noutline, nnodes, nodes);
      if (st != FROND_OK || *nnodes <= cap || attempt == 12) break;
      h *= 1.02 * sqrt((double)*nnodes / (double)cap);
      free(*nodes);
      *nodes = NULL;
      if (!given) {
        memcpy(bnd, outline, (size_t)noutline * sizeof *bnd);
        nb = frond__leaf_resample_loop(uvw, noutline, bnd, h);
      }
    }
    if (st == FROND_OK && *nnodes > cap)
      st = frond__fail(&L->err, FROND_ERR_TOO_FEW,
                       "nodes: the outline needs %lld nodes, more than max_fraction allows (%lld)",
                       (long long)*nnodes, (long long)cap);
  } else {
    /* the boundary may take at most a third of the budget */
    if (!given && nb > cap / 3) {
      double perim = 0;
      for (frond_index i = 0; i < noutline; i++) {
        const double *a = uvw + 3 * outline[i], *b = uvw + 3 * outline[(i + 1) % noutline];
        perim += hypot(b[0] - a[0], b[1] - a[1]);
      }
      h = fmax(h, perim / (double)(cap / 3 > 3 ? cap / 3 : 3));
      memcpy(bnd, outline, (size_t)noutline * sizeof *bnd);
      nb = frond__leaf_resample_loop(uvw, noutline, bnd, h);
    }
    if (nb >= cap)
      st = frond__fail(&L->err, FROND_ERR_TOO_FEW,
                       "nodes: the given boundary has %lld points, more than max_fraction allows "
                       "(%lld nodes)", (long long)nb, (long long)cap);
    else
      st = greedy_nodes(L, uvw, inside, nb, bnd, cap, target, poly, noutline, nnodes, nodes);
  }
  L->report.edge = h;
  free(bnd);
  if (st == FROND_OK)
    st = frond__leaf_triangulate(uvw, poly, noutline, nnodes, *nodes, ntri, tri, &L->err);
  if (st == FROND_OK) {
    frond_index dropped = 0;
    st = frond__leaf_fix_tails(uvw, poly, noutline, L->stencil_k, nnodes, *nodes, ntri, tri,
                               &dropped, &L->err);
    L->tails_dropped = dropped;
  }
  free(poly);
  if (st != FROND_OK) {
    free(*nodes), free(*tri);
    *nodes = NULL, *tri = NULL;
    *nnodes = *ntri = 0;
  }
  return st;
}
