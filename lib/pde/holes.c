/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The holes the polish leaves.  On some seeds at 10^5 nodes and more, one hole of about 0.8 h
 * survives beside the boundary, in a stretch of the boundary band the front left a few nodes
 * short (bench/bench_nodes -S 12 100000: a hole of 0.8075 h, the mesh ratio 0.824; 9 of 48
 * square and disk sets at 10^5 and 2 x 10^5 nodes, seeds 1 to 12, measured above 0.8).  The
 * polish moves one node at a time, and no single node can close such a hole without coming
 * nearer than 0.98 h to a neighbour; 32 passes in place of 8 changed nothing, and 200 global
 * relaxation sweeps in place of 100 still left 1 of the 48 sets above 0.8 at 1.6 times the
 * time.  Here the nodes within HOLE_REACH h of each remaining hole relax again, HOLE_SWEEPS
 * sweeps with their surroundings fixed, so that the band's nodes spread out together, and the
 * polish runs again; up to HOLE_ROUNDS rounds.  Only the nodes near the holes are relaxed
 * (their own neighbour grid over their box), so the cost is one Delaunay triangulation for
 * the search, and for a set with holes the polish's passes once more. */
#include <math.h>
#include <stdlib.h>

#include "../core/internal.h"
#include "frond/mesh.h"
#include "nodes_impl.h"

/* holes above this (in h) are repaired: the polish's target is 0.772 h, and a set whose holes
 * all reached it is left exactly as the polish made it */
#define HOLE_LIMIT 0.776
#define HOLE_REACH 6.0
#define HOLE_SWEEPS 100
#define HOLE_ROUNDS 3

/* The circumcentres in t of the Delaunay triangles of L whose circumradius exceeds HOLE_LIMIT h,
 * into *centres (2 *count numbers, malloc'd; NULL when none).  FROND_ERR_NOMEM. */
static frond_status find_holes(const frond_domain *t, double h, const frond__node_list *L,
                               double **centres, frond_index *count, frond_error *err)
{
  *centres = NULL;
  *count = 0;
  frond_mesh *m = NULL;
  frond_status st = frond_mesh_delaunay(&m, L->n, L->xy, FROND_DELAUNAY_INCREMENTAL, err);
  if (st != FROND_OK) return st;
  frond_index nt = frond_mesh_ntriangles(m), cap = 0;
  const frond_index *tri = frond_mesh_triangles(m);
  double lim2 = HOLE_LIMIT * h * HOLE_LIMIT * h, *c = NULL;
  for (frond_index k = 0; k < nt && st == FROND_OK; k++) {
    const frond_index *v = tri + 3 * k;
    const double *a = L->xy + 2 * v[0];
    double ux, uy;
    if (!frond__circumcentre(a, L->xy + 2 * v[1], L->xy + 2 * v[2], &ux, &uy)) continue;
    if (!(ux * ux + uy * uy > lim2) || !frond_domain_contains(t, a[0] + ux, a[1] + uy)) continue;
    if (*count == cap) {
      cap = cap ? 2 * cap : 16;
      double *g = realloc(c, (size_t)(2 * cap) * sizeof *g);
      if (!g) {
        st = frond__fail(err, FROND_ERR_NOMEM, "nodes: out of memory for the holes");
        break;
      }
      c = g;
    }
    c[2 * *count] = a[0] + ux;
    c[2 * *count + 1] = a[1] + uy;
    (*count)++;
  }
  frond_mesh_destroy(&m);
  if (st != FROND_OK) {
    free(c);
    *count = 0;
    return st;
  }
  *centres = c;
  return FROND_OK;
}

/* The squared distance from (x, y) to the nearest of the nh centres. */
static double nearest2(const double *c, frond_index nh, double x, double y)
{
  double best = INFINITY;
  for (frond_index k = 0; k < nh; k++) {
    double dx = x - c[2 * k], dy = y - c[2 * k + 1], d2 = dx * dx + dy * dy;
    if (d2 < best) best = d2;
  }
  return best;
}

/* Relax the nodes of L within HOLE_REACH h of the nh centres, those a little farther (within
 * the force's reach) held fixed, as a list of their own. */
static frond_status relax_about(const frond_domain *t, double h, const frond__relax_params *P,
                                frond__node_list *L, const double *c, frond_index nh,
                                frond_error *err)
{
  frond_index n = L->n, nb = L->nb;
  double a = frond__relax_scale(t, n, nb); /* the whole set's, not the sub-list's */
  double reach = HOLE_REACH * h, outer = reach + 2 * P->cutoff * a;
  frond_index *idx = frond__malloc_array(n, sizeof *idx);
  if (!idx) return frond__fail(err, FROND_ERR_NOMEM, "nodes: out of memory for the holes");
  frond_index m = 0, mb = 0;
  for (int pass = 0; pass < 2; pass++) /* boundary nodes first, as a node list wants */
    for (frond_index i = pass ? nb : 0; i < (pass ? n : nb); i++)
      if (nearest2(c, nh, L->xy[2 * i], L->xy[2 * i + 1]) < outer * outer) {
        idx[m++] = i;
        if (!pass) mb++;
      }
  frond__node_list S = {m, m, mb, frond__malloc_array(2 * m, sizeof(double)), NULL, NULL, NULL};
  unsigned char *mov = frond__calloc_array(m, 1);
  frond_status st = FROND_OK;
  if (!S.xy || !mov) {
    st = frond__fail(err, FROND_ERR_NOMEM, "nodes: out of memory for the holes");
  } else if (m > mb) {
    double box[4] = {INFINITY, -INFINITY, INFINITY, -INFINITY};
    for (frond_index k = 0; k < m; k++) {
      double x = L->xy[2 * idx[k]], y = L->xy[2 * idx[k] + 1];
      S.xy[2 * k] = x;
      S.xy[2 * k + 1] = y;
      mov[k] = k >= mb && nearest2(c, nh, x, y) < reach * reach;
      box[0] = fmin(box[0], x), box[1] = fmax(box[1], x);
      box[2] = fmin(box[2], y), box[3] = fmax(box[3], y);
    }
    frond__relax_params Q = *P;
    Q.sweeps = HOLE_SWEEPS;
    Q.movable = mov;
    Q.force_a = a;
    Q.box = box;
    st = frond__relax(t, h, &Q, &S, err);
    for (frond_index k = mb; st == FROND_OK && k < m; k++) {
      L->xy[2 * idx[k]] = S.xy[2 * k];
      L->xy[2 * idx[k] + 1] = S.xy[2 * k + 1];
    }
  }
  free(S.xy);
  free(mov);
  free(idx);
  return st;
}

frond_status frond__repair_holes(const frond_domain *t, double h, const frond__relax_params *P,
                                 frond__node_list *L, frond_error *err)
{
  if (L->n - L->nb <= 0 || L->n < 3) return FROND_OK;
  frond_status st = FROND_OK;
  for (int round = 0; round < HOLE_ROUNDS && st == FROND_OK; round++) {
    double *c = NULL;
    frond_index nh = 0;
    st = find_holes(t, h, L, &c, &nh, err);
    if (st != FROND_OK || nh == 0) {
      free(c);
      break;
    }
    st = relax_about(t, h, P, L, c, nh, err);
    free(c);
    if (st == FROND_OK) st = frond__polish(t, h, P->boundary_gap * h, L, err);
  }
  return st;
}
