/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Pairs of sites closer than a fraction of their extent (see internal.h).
 * Sites are binned in square cells of that size and sorted by cell, so that
 * each site is compared with the sites of its own and its neighbouring cells
 * only: O(n log n), where sorting by one coordinate would compare a whole
 * lattice column. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "internal.h"

typedef struct cell_rec {
  int64_t cx, cy;
  frond_index i;
} cell_rec;

static int cell_cmp(const void *pa, const void *pb)
{
  const cell_rec *a = pa, *b = pb;
  if (a->cx != b->cx) return a->cx < b->cx ? -1 : 1;
  if (a->cy != b->cy) return a->cy < b->cy ? -1 : 1;
  return (a->i > b->i) - (a->i < b->i);
}

/* The first record at or after cell (cx, cy). */
static frond_index lower_bound(const cell_rec *r, frond_index n, int64_t cx, int64_t cy)
{
  frond_index lo = 0, hi = n;
  while (lo < hi) {
    frond_index mid = lo + (hi - lo) / 2;
    if (r[mid].cx < cx || (r[mid].cx == cx && r[mid].cy < cy)) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

int frond__find_near_sites(frond_index n, const double *xy, double rel, frond_index *first,
                           frond_index *second, double *distance)
{
  if (n < 2 || !(rel > 0)) return 0;
  double box[4];
  frond__bbox(n, xy, box);
  const double extent = fmax(box[1] - box[0], box[3] - box[2]), h = rel * extent;
  if (!(h > 0) || !isfinite(h) || extent / h > 4e18) return 0;
  cell_rec *r = frond__malloc_array(n, sizeof *r);
  if (!r) return FROND_ERR_NOMEM;
  for (frond_index k = 0; k < n; k++)
    r[k] = (cell_rec){(int64_t)floor((xy[2 * k] - box[0]) / h),
                      (int64_t)floor((xy[2 * k + 1] - box[2]) / h), k};
  qsort(r, (size_t)n, sizeof *r, cell_cmp);
  /* each pair once: the same cell after k, the cell above, the next column's three */
  static const int nb[4][2] = {{0, 1}, {1, -1}, {1, 0}, {1, 1}};
  int found = 0;
  double best = INFINITY;
  for (frond_index k = 0; k < n; k++) {
    const double *p = xy + 2 * r[k].i;
    for (int c = -1; c < 4; c++) {
      int64_t cx = r[k].cx + (c < 0 ? 0 : nb[c][0]), cy = r[k].cy + (c < 0 ? 0 : nb[c][1]);
      for (frond_index m = c < 0 ? k + 1 : lower_bound(r, n, cx, cy);
           m < n && r[m].cx == cx && r[m].cy == cy; m++) {
        const double *q = xy + 2 * r[m].i;
        double d = hypot(p[0] - q[0], p[1] - q[1]);
        if (d > 0 && d <= h && d < best) {
          best = d;
          *first = r[k].i < r[m].i ? r[k].i : r[m].i;
          *second = r[k].i < r[m].i ? r[m].i : r[k].i;
          found = 1;
        }
      }
    }
  }
  free(r);
  if (found && distance) *distance = best;
  return found;
}
