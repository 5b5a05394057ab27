/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The fitted surface refined for display: each triangle cut into refine^2
 * similar ones, vertices shared along edges, heights and normals from the
 * fit. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "leaf_impl.h"

/* The refined lattice of mesh m: nv points q (2nv) in the mesh's plane,
 * each with the centroid of a triangle it belongs to (inward, 2nv), and the
 * nt = refine^2 ntriangles sub-triangles (tri). */
typedef struct lattice {
  frond_index nv, nt;
  double *q, *inward;
  frond_index *tri;
} lattice;

static void lattice_free(lattice *lt)
{
  free(lt->q), free(lt->inward), free(lt->tri);
  lt->q = lt->inward = NULL;
  lt->tri = NULL;
}

static frond_status make_lattice(const frond_mesh *m, int refine, lattice *lt, frond_error *err)
{
  memset(lt, 0, sizeof *lt);
  if (refine < 1 || refine > 64) return frond__fail(err, FROND_ERR_INVALID, "display: refine must be 1..64");
  frond_index nn = frond_mesh_npoints(m), nt = frond_mesh_ntriangles(m);
  const frond_index *tri = frond_mesh_triangles(m), *nb = frond_mesh_neighbors(m);
  const double *xy = frond_mesh_xy(m);
  const int r = refine;
  /* number the edges: a triangle owns an edge on the boundary or when it
   * has the smaller index */
  frond_index *eid = frond__malloc_array(3 * nt, sizeof *eid), ne = 0;
  if (!eid) return frond__fail(err, FROND_ERR_NOMEM, "out of memory");
  for (frond_index t = 0; t < nt; t++)
    for (int k = 0; k < 3; k++) {
      frond_index u = nb[3 * t + k];
      eid[3 * t + k] = (u < 0 || t < u) ? ne++ : -1;
    }
  for (frond_index t = 0; t < nt; t++)
    for (int k = 0; k < 3; k++)
      if (eid[3 * t + k] < 0) {
        frond_index u = nb[3 * t + k];
        for (int j = 0; j < 3; j++)
          if (nb[3 * u + j] == t) eid[3 * t + k] = eid[3 * u + j];
      }
  frond_index per_edge = r - 1, per_tri = (frond_index)(r - 1) * (r - 2) / 2;
  frond_index ebase = nn, tbase = nn + ne * per_edge;
  frond_index nv = tbase + nt * per_tri, ns = nt * (frond_index)r * r;
  double *q = frond__malloc_array(2 * nv, sizeof *q);
  double *inward = frond__malloc_array(2 * nv, sizeof *inward);
  frond_index *sub = frond__malloc_array(3 * ns, sizeof *sub);
  frond_index *lat = frond__malloc_array((frond_index)(r + 1) * (r + 1), sizeof *lat);
  if (!q || !inward || !sub || !lat) {
    free(eid), free(q), free(inward), free(sub), free(lat);
    return frond__fail(err, FROND_ERR_NOMEM, "out of memory");
  }
  frond_index w = 0;
  for (frond_index t = 0; t < nt; t++) {
    const frond_index *v = tri + 3 * t;
    const double *A = xy + 2 * v[0], *B = xy + 2 * v[1], *C = xy + 2 * v[2];
    double cx = (A[0] + B[0] + C[0]) / 3, cy = (A[1] + B[1] + C[1]) / 3;
    frond_index tk = 0;
    for (int j = 0; j <= r; j++)
      for (int i = 0; i + j <= r; i++) {
        frond_index g, edge_a = -1, edge_b = -1;
        int edge_s = 0;
        if (i == 0 && j == 0) g = v[0];
        else if (i == r) g = v[1];
        else if (j == r) g = v[2];
        else {
          int k = -1, s = 0; /* edge opposite vertex k, position s from vertex (k+1)%3 */
          if (j == 0) k = 2, s = i;            /* v0 -> v1 */
          else if (i + j == r) k = 0, s = j;   /* v1 -> v2 */
          else if (i == 0) k = 1, s = r - j;   /* v2 -> v0 */
          if (k >= 0) {
            frond_index a = v[(k + 1) % 3], b = v[(k + 2) % 3];
            if (a > b) s = r - s; /* count from the lower-numbered vertex */
            g = ebase + eid[3 * t + k] * per_edge + (s - 1);
            edge_a = a < b ? a : b, edge_b = a < b ? b : a, edge_s = s;
          } else {
            g = tbase + t * per_tri + tk++;
          }
        }
        lat[j * (r + 1) + i] = g;
        /* mesh vertices exactly, edge points from the edge's lower-numbered
         * end, so that both triangles of an edge make the same point */
        if (g < nn) {
          q[2 * g] = xy[2 * g], q[2 * g + 1] = xy[2 * g + 1];
        } else if (edge_a >= 0) {
          const double *P = xy + 2 * edge_a, *Q = xy + 2 * edge_b;
          double l = (double)edge_s / r;
          q[2 * g] = P[0] + l * (Q[0] - P[0]), q[2 * g + 1] = P[1] + l * (Q[1] - P[1]);
        } else {
          double l1 = (double)i / r, l2 = (double)j / r;
          q[2 * g] = A[0] + l1 * (B[0] - A[0]) + l2 * (C[0] - A[0]);
          q[2 * g + 1] = A[1] + l1 * (B[1] - A[1]) + l2 * (C[1] - A[1]);
        }
        inward[2 * g] = cx, inward[2 * g + 1] = cy;
      }
    for (int j = 0; j < r; j++)
      for (int i = 0; i + j < r; i++) {
        frond_index *s3 = sub + 3 * w++;
        s3[0] = lat[j * (r + 1) + i], s3[1] = lat[j * (r + 1) + i + 1], s3[2] = lat[(j + 1) * (r + 1) + i];
        if (i + j < r - 1) {
          s3 = sub + 3 * w++;
          s3[0] = lat[j * (r + 1) + i + 1], s3[1] = lat[(j + 1) * (r + 1) + i + 1];
          s3[2] = lat[(j + 1) * (r + 1) + i];
        }
      }
  }
  free(eid), free(lat);
  *lt = (lattice){nv, ns, q, inward, sub};
  return FROND_OK;
}

/* A point on the mesh's boundary can round to just outside it: the
 * lattice point a hair towards its triangle's centroid. */
static void nudge(const lattice *lt, frond_index g, double p[2])
{
  p[0] = lt->q[2 * g] + 1e-9 * (lt->inward[2 * g] - lt->q[2 * g]);
  p[1] = lt->q[2 * g + 1] + 1e-9 * (lt->inward[2 * g + 1] - lt->q[2 * g + 1]);
}

frond_status frond_surface_display(const frond_interp *it, int refine, frond_index *nv_out,
                                   double **uvw_out, double **normals_out, frond_index *nt_out,
                                   frond_index **tri_out, frond_error *err)
{
  const frond_interp *part[3] = {NULL, NULL, it}; /* the height field (u, v, w(u, v)) */
  return frond_surface_display_parts(part, refine, nv_out, uvw_out, normals_out, NULL, nt_out,
                                     tri_out, err);
}

frond_status frond_surface_display_parts(const frond_interp *const part[3], int refine,
                                         frond_index *nv_out, double **uvw_out,
                                         double **normals_out, double **st_out,
                                         frond_index *nt_out, frond_index **tri_out,
                                         frond_error *err)
{
  *nv_out = *nt_out = 0;
  *uvw_out = NULL;
  if (normals_out) *normals_out = NULL;
  if (st_out) *st_out = NULL;
  *tri_out = NULL;
  const frond_mesh *m = part && part[2] ? frond_interp_mesh(part[2]) : NULL;
  if (!m) return frond__fail(err, FROND_ERR_STATE, "display: no fitted triangulated surface");
  lattice lt;
  frond_status st = make_lattice(m, refine, &lt, err);
  if (st != FROND_OK) return st;
  frond_index nv = lt.nv;
  double *uvw = frond__malloc_array(3 * nv, sizeof *uvw), *ds = frond__malloc_array(3 * nv, sizeof *ds);
  double *dt = frond__malloc_array(3 * nv, sizeof *dt), *nrm = NULL;
  if (normals_out) nrm = frond__malloc_array(3 * nv, sizeof *nrm);
  if (!uvw || !ds || !dt || (normals_out && !nrm)) {
    st = frond__fail(err, FROND_ERR_NOMEM, "out of memory");
    goto fail;
  }
  if ((st = frond__surface_parts_eval(part, nv, lt.q, uvw, ds, dt)) < 0) goto fail_eval;
  for (frond_index g = 0; g < nv; g++) {
    if (isfinite(uvw[3 * g])) continue;
    double p[2];
    nudge(&lt, g, p);
    if ((st = frond__surface_parts_eval(part, 1, p, uvw + 3 * g, ds + 3 * g, dt + 3 * g)) < 0)
      goto fail_eval;
  }
  for (frond_index g = 0; g < nv; g++) {
    double n[3];
    int ok = isfinite(uvw[3 * g]) && frond__leaf_area_element(ds + 3 * g, dt + 3 * g, n) > 0;
    if (!isfinite(uvw[3 * g])) /* still outside: the lattice point on the plane */
      uvw[3 * g] = lt.q[2 * g], uvw[3 * g + 1] = lt.q[2 * g + 1], uvw[3 * g + 2] = 0;
    if (nrm)
      for (int k = 0; k < 3; k++) nrm[3 * g + k] = ok ? n[k] : k == 2;
  }
  free(ds), free(dt), free(lt.inward);
  *nv_out = nv;
  *uvw_out = uvw;
  if (normals_out) *normals_out = nrm;
  if (st_out) *st_out = lt.q;
  else free(lt.q);
  *nt_out = lt.nt;
  *tri_out = lt.tri;
  return FROND_OK;
fail_eval:
  frond__fail(err, st, "display: %s",
              st == FROND_ERR_NOMEM ? "out of memory" : frond_interp_last_message(part[2]));
fail:
  free(uvw), free(ds), free(dt), free(nrm);
  lattice_free(&lt);
  return st;
}

frond_status frond__leaf_surface_display(const frond_leaf *L, int refine, frond_index *nv_out,
                                         double **uvw_out, double **normals_out, double **st_out,
                                         frond_index *nt_out, frond_index **tri_out,
                                         frond_error *err)
{
  const frond_interp *part[3] = {L->part[0], L->part[1], L->interp};
  return frond_surface_display_parts(part, refine, nv_out, uvw_out, normals_out, st_out, nt_out,
                                     tri_out, err);
}

frond_status frond_leaf_display(const frond_leaf *L, int refine, frond_index *nv, double **uvw,
                                double **normals, frond_index *nt, frond_index **tri)
{
  if (!L || !nv || !uvw || !nt || !tri) return FROND_ERR_INVALID;
  if (!L->have_result) return FROND_ERR_STATE;
  return frond__leaf_surface_display(L, refine, nv, uvw, normals, NULL, nt, tri, NULL);
}
