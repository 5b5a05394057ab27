/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Relaxation of the interior nodes after the advancing front: sweeps in which every interior
 * node moves along the sum of repulsive forces from its neighbours within a cutoff, boundary
 * nodes staying fixed.  The front leaves holes of radius up to about 1.08 h beside nodes
 * exactly h apart; pushing nodes apart evens the pattern towards a hexagonal one, which lowers
 * the mesh ratio (bench/bench_nodes: from 1.02-1.08 to about 0.82-0.86 at 10^5 and 10^6
 * nodes; the polish after it, polish.c, takes that to 0.79).
 *
 * The sweeps are gradient steps with momentum (the heavy ball: a move is the force step plus
 * P->momentum times the node's previous move), then a last P->plain_fraction of them without,
 * which damps what the momentum leaves swinging.  Plain steps creep: 400 of them reached the
 * mesh ratio that 100 with momentum 0.9 reach (0.80 at 10^4 nodes, measured on squares and
 * disks), and 60 plain ones stopped at 0.88.
 *
 * Each sweep computes every move from the old positions and then applies them all (Jacobi),
 * so that the result depends neither on the order of the nodes nor on the number of OpenMP
 * threads.  Neighbours come from a cell grid rebuilt every sweep: a counting sort of the
 * positions by cell into a packed copy, so that the inner loop reads contiguous memory (the
 * grid of lib/neighbor returns indices, and one more indirection per pair costs more than the
 * force).  O(N) per sweep. */
#include <math.h>
#include <stdlib.h>

#include "../core/internal.h"
#include "nodes_impl.h"

/* below this many interior nodes a sweep is too short to be worth a parallel region */
#define PARALLEL_MIN 4096

typedef struct packed_grid {
  double x0, y0, c;
  frond_index gx, gy;
  frond_index *start;   /* gx * gy + 1: cell k holds packed nodes start[k] .. start[k+1]-1 */
  double *pxy;          /* the positions sorted by cell, interleaved */
  unsigned char *pb;    /* 1 for a boundary node, by packed position */
  frond_index *cell_of; /* per node, scratch for the sort */
} packed_grid;

static void grid_fill(packed_grid *G, frond_index n, frond_index nb, const double *xy)
{
  frond_index cells = G->gx * G->gy;
  for (frond_index k = 0; k <= cells; k++) G->start[k] = 0;
  for (frond_index i = 0; i < n; i++) {
    frond_index k = frond__cell_1d(xy[2 * i + 1], G->y0, G->c, G->gy) * G->gx +
                    frond__cell_1d(xy[2 * i], G->x0, G->c, G->gx);
    G->cell_of[i] = k;
    G->start[k + 1]++;
  }
  for (frond_index k = 0; k < cells; k++) G->start[k + 1] += G->start[k];
  /* start[k] runs ahead while filling, to start[k + 1]; shifted back afterwards */
  for (frond_index i = 0; i < n; i++) {
    frond_index p = G->start[G->cell_of[i]]++;
    G->pxy[2 * p] = xy[2 * i];
    G->pxy[2 * p + 1] = xy[2 * i + 1];
    G->pb[p] = i < nb;
  }
  for (frond_index k = cells; k > 0; k--) G->start[k] = G->start[k - 1];
  G->start[0] = 0;
}

static void grid_free(packed_grid *G)
{
  free(G->start);
  free(G->pxy);
  free(G->pb);
  free(G->cell_of);
}

/* The new position of interior node (x, y) after one sweep, given its previous move vel
 * (updated) and the momentum mu of this sweep. */
static void move_node(const packed_grid *G, const frond_domain *t, const frond__relax_params *P,
                      double a, double rc2, double floor_w, double cap, double gap, double x,
                      double y, double mu, double *vel, double *out)
{
  frond_index cx = frond__cell_1d(x, G->x0, G->c, G->gx), cy = frond__cell_1d(y, G->y0, G->c, G->gy);
  frond_index xlo = cx > 0 ? cx - 1 : 0, xhi = cx + 1 < G->gx ? cx + 1 : cx;
  double a2 = a * a, fx = 0, fy = 0, near_b2 = INFINITY;
  for (frond_index yy = cy > 0 ? cy - 1 : 0; yy <= cy + 1 && yy < G->gy; yy++) {
    /* the three cells of a row are consecutive in the packed order */
    frond_index lo = G->start[yy * G->gx + xlo], hi = G->start[yy * G->gx + xhi + 1];
    for (frond_index p = lo; p < hi; p++) {
      double dx = x - G->pxy[2 * p], dy = y - G->pxy[2 * p + 1], r2 = dx * dx + dy * dy;
      if (!(r2 < rc2) || r2 == 0) continue;
      if (G->pb[p] && r2 < near_b2) near_b2 = r2;
      /* magnitude (r / a) ((a / r)^4 - (a / rc)^4): like (a / r)^3 near, zero at the cutoff
       * so that nodes crossing it do not jolt, and no square root */
      double q = a2 / r2, f = (q * q - floor_w) / a;
      fx += f * dx;
      fy += f * dy;
    }
  }
  double mx = P->step * a * fx + mu * vel[0], my = P->step * a * fy + mu * vel[1];
  double m2 = mx * mx + my * my;
  /* no closer than gap to a boundary node: the move is at most the distance to spare */
  double room = isfinite(near_b2) ? sqrt(near_b2) - gap : cap;
  if (room > cap) room = cap;
  if (!(room > 0)) {
    mx = my = 0;
  } else if (m2 > room * room) {
    double s = room / sqrt(m2);
    mx *= s;
    my *= s;
  }
  out[0] = x + mx;
  out[1] = y + my;
  vel[0] = mx;
  vel[1] = my;
  if (!frond_domain_contains(t, out[0], out[1])) { /* refused: the node stops */
    out[0] = x;
    out[1] = y;
    vel[0] = vel[1] = 0;
  }
}

double frond__relax_scale(const frond_domain *t, frond_index n, frond_index nb)
{
  return sqrt(2 * t->area / (1.7320508075688772 * ((double)(n - nb) + 0.5 * (double)nb)));
}

frond_status frond__relax(const frond_domain *t, double h, const frond__relax_params *P,
                          frond__node_list *L, frond_error *err)
{
  frond_index n = L->n, nb = L->nb, ni = n - nb;
  if (P->sweeps <= 0 || ni <= 0) return FROND_OK;
  /* the force's length scale: the spacing of a hexagonal pattern of the interior's density
   * (boundary nodes taken as half in the domain), which the relaxed nodes approach; so the
   * pattern's shape does not depend on how dense the front made it */
  double a = P->force_a > 0 ? P->force_a : frond__relax_scale(t, n, nb);
  if (!(a > 0) || !isfinite(a)) return FROND_OK;
  double rc = P->cutoff * a, gap = P->boundary_gap * h;
  /* a node farther than the cutoff from every boundary node cannot reach the gap in one move */
  double cap = fmin(P->max_move * a, rc - gap);
  if (!(cap > 0)) return FROND_OK;
  const double *box = P->box ? P->box : t->box;
  double w = box[1] - box[0], hh = box[3] - box[2];
  /* cells of side just over the cutoff, so that neighbours lie in the 3 x 3 cells about a
   * node; larger (still correct, slower) when a thin domain's box would need far more cells
   * than nodes */
  double c = rc * 1.001;
  double want = 4.0 * (double)n + 1024.0;
  while ((w / c + 3) * (hh / c + 3) > want) c *= 1.5;
  packed_grid G = {box[0] - c, box[2] - c, c, 0, 0, NULL, NULL, NULL, NULL};
  G.gx = (frond_index)(w / c) + 3;
  G.gy = (frond_index)(hh / c) + 3;
  G.start = frond__malloc_array(G.gx * G.gy + 1, sizeof *G.start);
  G.pxy = frond__malloc_array(2 * n, sizeof *G.pxy);
  G.pb = frond__malloc_array(n, sizeof *G.pb);
  G.cell_of = frond__malloc_array(n, sizeof *G.cell_of);
  double *moved = frond__malloc_array(2 * ni, sizeof *moved);
  double *vel = frond__calloc_array(2 * ni, sizeof *vel);
  if (!G.start || !G.pxy || !G.pb || !G.cell_of || !moved || !vel) {
    grid_free(&G);
    free(moved);
    free(vel);
    return frond__fail(err, FROND_ERR_NOMEM, "nodes: out of memory for the relaxation");
  }
  double rc2 = rc * rc, floor_w = (a * a / rc2) * (a * a / rc2);
  int plain_from = P->sweeps - (int)(P->plain_fraction * P->sweeps);
  for (int sweep = 0; sweep < P->sweeps; sweep++) {
    grid_fill(&G, n, nb, L->xy);
    const double *xy = L->xy;
    double mu = sweep < plain_from ? P->momentum : 0;
#pragma omp parallel for schedule(static) if (ni >= PARALLEL_MIN)
    for (frond_index i = nb; i < n; i++) {
      if (P->movable && !P->movable[i]) {
        moved[2 * (i - nb)] = xy[2 * i];
        moved[2 * (i - nb) + 1] = xy[2 * i + 1];
        continue;
      }
      move_node(&G, t, P, a, rc2, floor_w, cap, gap, xy[2 * i], xy[2 * i + 1], mu,
                vel + 2 * (i - nb), moved + 2 * (i - nb));
    }
    for (frond_index k = 0; k < 2 * ni; k++) L->xy[2 * nb + k] = moved[k];
  }
  grid_free(&G);
  free(moved);
  free(vel);
  return FROND_OK;
}
