/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The polish after the relaxation: a few passes that repair the worst spots one node at a
 * time.  The relaxed pattern is nearly hexagonal in the bulk, but its grain boundaries and
 * the band along the boundary leave a few dozen holes per 10^5 nodes larger than 0.8 of the
 * smallest spacing, or pairs nearer than the rest: and the mesh ratio is decided by the worst
 * of each (bench/bench_nodes: 0.82-0.86 after the relaxation at 10^5 nodes, 0.80 and below
 * after this on most seeds; holes.c repairs the holes a single-node move cannot close).  No
 * relaxation sweep fixes them in reasonable time, since the forces there nearly balance.
 *
 * A pass triangulates the nodes (the exact Delaunay triangulation of lib/mesh), marks every
 * interior node of a triangle whose circumcentre lies in the domain with a circumradius over
 * HOLE * h, or of an edge shorter than SPACING * h, and moves each marked node, in index
 * order, to the best of a few trial positions about it: the one that minimises
 *   max(largest circumradius of its triangles / (HOLE h), SPACING h / distance to its nearest
 * neighbour),
 * never nearer than the boundary gap to a boundary node, never out of the domain, and never
 * when no trial improves on where it is.  Serial and in a fixed order, so the result depends
 * neither on the threads nor on anything but the nodes. */
#include <math.h>
#include <stdlib.h>

#include "../core/internal.h"
#include "frond/mesh.h"
#include "nodes_impl.h"

/* the targets, in units of h: holes up to HOLE h beside spacings of SPACING h (a ratio of
 * HOLE / SPACING = 0.788 where both hold; 0.792 left more sets just over 0.8) */
#define SPACING 0.98
#define HOLE (0.8 * 0.985 * SPACING)
#define MAX_PASSES 8
#define TRIAL_DIRECTIONS 16

/* the trial moves: 16 directions at multiples of 22.5 degrees (written out, so that no libm
 * enters and other machines give the same nodes), at 0.01, 0.03 and 0.08 h */
#define C1 0.92387953251128675613 /* cos 22.5 degrees */
#define S1 0.38268343236508977173 /* sin 22.5 degrees */
#define H2 0.70710678118654752440 /* cos 45 degrees */
static const double TRIAL_DIR[TRIAL_DIRECTIONS][2] = {
    {1, 0},   {C1, S1},   {H2, H2},   {S1, C1},   {0, 1},   {-S1, C1}, {-H2, H2}, {-C1, S1},
    {-1, 0},  {-C1, -S1}, {-H2, -H2}, {-S1, -C1}, {0, -1},  {S1, -C1}, {H2, -H2}, {C1, -S1}};
static const double TRIAL_RADII[3] = {0.01, 0.03, 0.08};

/* The circumcentre u of triangle abc and its squared radius; u NaN and r2 infinite when the
 * triangle is flat. */
static void circumcentre(const double *a, const double *b, const double *c, double *u,
                         double *r2)
{
  double ux, uy;
  if (!frond__circumcentre(a, b, c, &ux, &uy)) {
    u[0] = u[1] = NAN;
    *r2 = INFINITY;
    return;
  }
  u[0] = a[0] + ux;
  u[1] = a[1] + uy;
  *r2 = ux * ux + uy * uy;
}

typedef struct star {
  const frond_index *tri; /* the mesh's triangles */
  const frond_index *vt;  /* the triangles of each vertex: vt[vp[i]] .. vt[vp[i + 1]] - 1 */
  const frond_index *vp;
} star;

/* The score of node i at (x, y) among its triangles' other vertices in xy (see above), and
 * through *dmin the distance to its nearest neighbour, *dbound that to its nearest boundary
 * node (INFINITY when none). */
static double score(const star *S, const frond_domain *t, const double *xy, frond_index nb,
                    frond_index i, double x, double y, double h, double *dmin, double *dbound)
{
  double worst_r2 = 0, d2 = INFINITY, b2 = INFINITY, p[2] = {x, y};
  *dmin = *dbound = 0;
  for (frond_index q = S->vp[i]; q < S->vp[i + 1]; q++) {
    const frond_index *v = S->tri + 3 * S->vt[q];
    const double *w[3];
    for (int k = 0; k < 3; k++) {
      w[k] = v[k] == i ? p : xy + 2 * v[k];
      if (v[k] == i) continue;
      double dx = xy[2 * v[k]] - x, dy = xy[2 * v[k] + 1] - y, e2 = dx * dx + dy * dy;
      if (e2 < d2) d2 = e2;
      if (v[k] < nb && e2 < b2) b2 = e2;
    }
    double u[2], r2;
    circumcentre(w[0], w[1], w[2], u, &r2);
    if (!isfinite(r2)) return INFINITY; /* a flat triangle: never a place to move to */
    if (r2 > worst_r2 && frond_domain_contains(t, u[0], u[1])) worst_r2 = r2;
  }
  *dmin = sqrt(d2);
  *dbound = sqrt(b2);
  return fmax(sqrt(worst_r2) / (HOLE * h), SPACING * h / *dmin);
}

/* One pass over the marked nodes; *moved counts the moves.  FROND_ERR_NOMEM. */
static frond_status pass(const frond_domain *t, double h, double gap, frond__node_list *L,
                         frond_index *moved, frond_error *err)
{
  frond_index n = L->n, nb = L->nb;
  frond_mesh *m = NULL;
  frond_status st = frond_mesh_delaunay(&m, n, L->xy, FROND_DELAUNAY_INCREMENTAL, err);
  if (st != FROND_OK) return st;
  frond_index nt = frond_mesh_ntriangles(m);
  const frond_index *tri = frond_mesh_triangles(m);
  frond_index *vp = frond__calloc_array(n + 1, sizeof *vp);
  frond_index *vt = frond__malloc_array(3 * nt + 1, sizeof *vt);
  unsigned char *mark = frond__calloc_array(n, 1);
  if (!vp || !vt || !mark) {
    st = frond__fail(err, FROND_ERR_NOMEM, "nodes: out of memory for the polish");
    goto done;
  }
  const double *xy = L->xy;
  double hole2 = HOLE * h * HOLE * h, short2 = SPACING * h * SPACING * h;
  for (frond_index k = 0; k < nt; k++) {
    const frond_index *v = tri + 3 * k;
    double u[2], r2;
    circumcentre(xy + 2 * v[0], xy + 2 * v[1], xy + 2 * v[2], u, &r2);
    int big = r2 > hole2 && isfinite(u[0]) && frond_domain_contains(t, u[0], u[1]);
    for (int e = 0; e < 3; e++) {
      vp[v[e] + 1]++;
      frond_index a = v[e], b = v[(e + 1) % 3];
      double dx = xy[2 * a] - xy[2 * b], dy = xy[2 * a + 1] - xy[2 * b + 1];
      if (dx * dx + dy * dy < short2) mark[a] = mark[b] = 1;
      if (big) mark[v[e]] = 1;
    }
  }
  for (frond_index i = 0; i < n; i++) vp[i + 1] += vp[i];
  for (frond_index k = 0; k < nt; k++)
    for (int e = 0; e < 3; e++) vt[vp[tri[3 * k + e]]++] = k;
  for (frond_index i = n; i > 0; i--) vp[i] = vp[i - 1];
  vp[0] = 0;
  star S = {tri, vt, vp};
  for (frond_index i = nb; i < n; i++) {
    if (!mark[i]) continue;
    double x = L->xy[2 * i], y = L->xy[2 * i + 1], d0, b0;
    double best = score(&S, t, L->xy, nb, i, x, y, h, &d0, &b0), bx = x, by = y;
    /* a trial may not bring the node nearer a neighbour than both where it is and the
     * target spacing, nor nearer a boundary node than the gap */
    double floor_d = fmin(d0, SPACING * h);
    for (int r = 0; r < 3; r++)
      for (int k = 0; k < TRIAL_DIRECTIONS; k++) {
        double px = x + TRIAL_RADII[r] * h * TRIAL_DIR[k][0];
        double py = y + TRIAL_RADII[r] * h * TRIAL_DIR[k][1], d, db;
        if (!frond_domain_contains(t, px, py)) continue;
        double s = score(&S, t, L->xy, nb, i, px, py, h, &d, &db);
        if (s < best && d >= floor_d && db >= gap) {
          best = s;
          bx = px;
          by = py;
        }
      }
    if (bx != x || by != y) {
      L->xy[2 * i] = bx;
      L->xy[2 * i + 1] = by;
      (*moved)++;
    }
  }
done:
  free(vp);
  free(vt);
  free(mark);
  frond_mesh_destroy(&m);
  return st;
}

frond_status frond__polish(const frond_domain *t, double h, double gap, frond__node_list *L,
                           frond_error *err)
{
  if (L->n - L->nb <= 0 || L->n < 3) return FROND_OK;
  for (int k = 0; k < MAX_PASSES; k++) {
    frond_index moved = 0;
    frond_status st = pass(t, h, gap, L, &moved, err);
    if (st != FROND_OK) return st;
    if (moved == 0) break;
  }
  return FROND_OK;
}
