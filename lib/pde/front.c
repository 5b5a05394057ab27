/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The advancing front of Slak and Kosec: every node in turn, in the order they were made,
 * proposes 12 candidates on the circle of radius h about itself (evenly spaced, rotated by a
 * random angle per node), and a candidate is kept when it lies in the domain and no node is
 * nearer than h.  Nearness is looked up in a background grid of cells of side just over h,
 * so that a candidate's rivals lie in the 3 x 3 cells about it: O(1) per candidate, O(N) in
 * all.  The grid of lib/neighbor indexes a fixed set; this one grows as nodes are made, so it
 * is a linked list per cell (head per cell, next per node). */
#include <math.h>
#include <stdlib.h>

#include "../core/internal.h"
#include "nodes_impl.h"

/* A candidate nearer than h (1 - NEAR_TOL) to a node is refused: the tolerance absorbs the
 * rounding of the candidate's distance to its own parent, which is h to rounding. */
#define NEAR_TOL 1e-12

typedef struct cell_grid {
  double x0, y0, c;
  frond_index gx, gy;
  frond_index *head; /* gx * gy, -1 for empty */
  frond_index *next; /* per node */
  frond_index cap;
} cell_grid;

static void grid_insert(cell_grid *G, const double *xy, frond_index i)
{
  frond_index k =
      frond__cell_1d(xy[2 * i + 1], G->y0, G->c, G->gy) * G->gx + frond__cell_1d(xy[2 * i], G->x0, G->c, G->gx);
  G->next[i] = G->head[k];
  G->head[k] = i;
}

/* 1 when some node lies nearer than sqrt(r2) to (x, y). */
static int grid_near(const cell_grid *G, const double *xy, double x, double y, double r2)
{
  frond_index cx = frond__cell_1d(x, G->x0, G->c, G->gx), cy = frond__cell_1d(y, G->y0, G->c, G->gy);
  frond_index ylo = cy > 0 ? cy - 1 : 0, yhi = cy + 1 < G->gy ? cy + 1 : cy;
  frond_index xlo = cx > 0 ? cx - 1 : 0, xhi = cx + 1 < G->gx ? cx + 1 : cx;
  for (frond_index yy = ylo; yy <= yhi; yy++)
    for (frond_index xx = xlo; xx <= xhi; xx++)
      for (frond_index i = G->head[yy * G->gx + xx]; i >= 0; i = G->next[i]) {
        double dx = xy[2 * i] - x, dy = xy[2 * i + 1] - y;
        if (dx * dx + dy * dy < r2) return 1;
      }
  return 0;
}

/* splitmix64: a small, well-mixed generator whose sequence is the same everywhere. */
static uint64_t next_random(uint64_t *state)
{
  uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

frond_status frond__front_fill(const frond_domain *t, double h, uint64_t seed,
                               frond__node_list *L, frond_error *err)
{
  /* the 12 directions at multiples of 30 degrees, written out so that no libm enters */
  static const double S3 = 0.86602540378443864676; /* sqrt(3) / 2 */
  static const double dir[12][2] = {{1, 0},     {S3, 0.5},  {0.5, S3},   {0, 1},
                                    {-0.5, S3}, {-S3, 0.5}, {-1, 0},     {-S3, -0.5},
                                    {-0.5, -S3}, {0, -1},   {0.5, -S3},  {S3, -0.5}};
  /* tan(15 deg): the rotation's half-angle tangent runs over [0, T15), angles over [0, 30) */
  static const double T15 = 0.26794919243112270647;
  const double *box = t->box;
  double w = box[1] - box[0], hh = box[3] - box[2];
  double area = fmax(t->area, h * h);
  /* cells of side just over h (so that rivals nearer than h lie in adjacent cells despite
   * rounding), larger when a thin domain's box would need far more cells than nodes */
  double c = 1.001 * h;
  double want = 4.0 * area / (h * h) + 1024.0;
  if ((w / c + 1) * (hh / c + 1) > want) c = fmax(c, sqrt(w * hh / want) * 1.01);
  while ((w / c + 1) * (hh / c + 1) > 4 * want) c *= 1.5;
  cell_grid G = {box[0] - c, box[2] - c, c, 0, 0, NULL, NULL, 0};
  G.gx = (frond_index)(w / c) + 3;
  G.gy = (frond_index)(hh / c) + 3;
  G.head = frond__malloc_array(G.gx * G.gy, sizeof *G.head);
  G.cap = L->cap;
  G.next = frond__malloc_array(G.cap, sizeof *G.next);
  if (!G.head || !G.next) {
    free(G.head);
    free(G.next);
    return frond__fail(err, FROND_ERR_NOMEM, "nodes: out of memory for the background grid");
  }
  for (frond_index k = 0; k < G.gx * G.gy; k++) G.head[k] = -1;
  for (frond_index i = 0; i < L->n; i++) grid_insert(&G, L->xy, i);
  double r2 = h * h * (1 - 2 * NEAR_TOL);
  /* most candidates fail the nearness test; a polygon's membership test costs more than it,
   * a square's or disk's less: the cheaper test goes first (the outcome is the same) */
  int contains_first = t->kind != FROND__DOMAIN_POLYGON;
  uint64_t state = seed;
  frond_status st = FROND_OK;
  for (frond_index i = 0; i < L->n; i++) {
    /* the rotation as a rational function of a uniform number: (cos a, sin a) with
     * a = 2 atan(u) */
    double u = (double)(next_random(&state) >> 11) * 0x1p-53 * T15;
    double q = 1 + u * u, rc = (1 - u * u) / q, rs = 2 * u / q;
    double px = L->xy[2 * i], py = L->xy[2 * i + 1];
    for (int k = 0; k < 12; k++) {
      double dx = rc * dir[k][0] - rs * dir[k][1], dy = rs * dir[k][0] + rc * dir[k][1];
      double x = px + h * dx, y = py + h * dy;
      if (contains_first ? !frond_domain_contains(t, x, y) || grid_near(&G, L->xy, x, y, r2)
                         : grid_near(&G, L->xy, x, y, r2) || !frond_domain_contains(t, x, y))
        continue;
      if (L->n == L->cap) {
        st = frond__node_list_reserve(L, 1, err);
        if (st != FROND_OK) goto done;
        frond_index *nx = realloc(G.next, sizeof *nx * (size_t)L->cap);
        if (!nx) {
          st = frond__fail(err, FROND_ERR_NOMEM, "nodes: out of memory for the background grid");
          goto done;
        }
        G.next = nx;
        G.cap = L->cap;
      }
      frond_index j = L->n++;
      L->xy[2 * j] = x;
      L->xy[2 * j + 1] = y;
      grid_insert(&G, L->xy, j);
    }
  }
done:
  free(G.head);
  free(G.next);
  return st;
}
