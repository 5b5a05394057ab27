/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Point location: a bucket grid of start triangles and a walk.
 *
 * The locator keeps its own copy of the triangles, one 64-byte record each
 * (vertex coordinates, neighbours, the mesh's number), laid out along a
 * Hilbert curve through their centroids: a walk step then touches one cache
 * line, usually near the last one, instead of the mesh's three arrays and the
 * caller-ordered coordinates.
 *
 * The grid has about one cell per two sites over the sites' bounding box;
 * each cell keeps a triangle whose centroid lies in it, so a query walks
 * only the few triangles between that one and itself, whatever the query
 * order.
 *
 * The walk is the remembering stochastic visibility walk (Devillers, Pion and
 * Teillaud 2002): cross an edge that has the query strictly on its far side,
 * never straight back, trying the edges from a random one.  It ends with
 * probability one on any triangulation; a step limit guards against folded
 * input, after which a scan decides.
 *
 * Leaving through a boundary edge proves the point outside only when the
 * mesh is convex (every Delaunay mesh is); for other meshes (a caller's, with
 * holes or concavities) the locator also keeps, per cell of a second grid,
 * the triangles whose bounding boxes meet the cell, and scans those. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "hilbert.h"
#include "mesh_impl.h"
#include "predicates.h"

/* Queries per locate_many call above which threads are worth starting. */
#define PARALLEL_MIN 4096

typedef struct loc_tri {
  double p[6];   /* vertex coordinates, counter-clockwise */
  int32_t nb[3]; /* neighbouring records across the edge opposite vertex k, -1 on the boundary */
  int32_t id;    /* the mesh's number of this triangle */
} loc_tri;

struct frond_locator {
  const frond_mesh *m;
  loc_tri *rec;
  int32_t nrec;
  int convex;
  double x0, y0, sx, sy; /* cell of (x, y): floor((x - x0) * sx), floor((y - y0) * sy) */
  frond_index nx, ny;
  int32_t *start; /* nx * ny start records */
  /* non-convex meshes only: records by cell of a grid of lnx * lny cells */
  double lsx, lsy;
  frond_index lnx, lny;
  frond_index *lrow; /* lnx * lny + 1 offsets into lrec */
  int32_t *lrec;
};

static inline frond_index cell_coord(double v, double v0, double s, frond_index nc)
{
  double f = (v - v0) * s;
  if (!(f >= 0)) return 0;
  if (f >= (double)nc) return nc - 1;
  return (frond_index)f;
}

static inline uint32_t walk_rand(uint32_t *s)
{
  uint32_t x = *s;
  x ^= x << 13;
  x ^= x >> 17;
  x ^= x << 5;
  return *s = x;
}

static int contains(const loc_tri *r, const double *q)
{
  return frond__orient2d(r->p, r->p + 2, q) >= 0 && frond__orient2d(r->p + 2, r->p + 4, q) >= 0 &&
         frond__orient2d(r->p + 4, r->p, q) >= 0;
}

enum { WALK_OUTSIDE = -1, WALK_LOST = -2 };

/* Walk from record t to q: the record holding q, or WALK_OUTSIDE (left
 * through a boundary edge), or WALK_LOST (step limit); *stop is the last
 * record visited. */
static int32_t walk(const frond_locator *L, int32_t t, const double *q, int32_t *stop)
{
  static const int mod3[5] = {0, 1, 2, 0, 1};
  uint64_t bits;
  memcpy(&bits, q, sizeof bits);
  uint32_t rng = (uint32_t)(bits ^ (bits >> 32)) | 1u; /* per query: no shared state */
  int entry = -1;
  for (int32_t steps = 0; steps <= L->nrec + 64; steps++) {
    const loc_tri *r = L->rec + t;
    int k0 = (int)(walk_rand(&rng) % 3u), k = -1;
    for (int j = 0; j < 3; j++) {
      int e = mod3[k0 + j];
      if (e != entry && frond__orient2d(r->p + 2 * mod3[e + 1], r->p + 2 * mod3[e + 2], q) < 0) {
        k = e;
        break;
      }
    }
    if (k < 0) return *stop = t;
    int32_t u = r->nb[k];
    if (u < 0) {
      *stop = t;
      return WALK_OUTSIDE;
    }
    /* two triangles share at most one edge: the one back to t is the entry */
    const loc_tri *s = L->rec + u;
    entry = s->nb[0] == t ? 0 : s->nb[1] == t ? 1 : 2;
    t = u;
  }
  *stop = t;
  return WALK_LOST;
}

/* The complete answer when walking cannot give one. */
static int32_t scan(const frond_locator *L, const double *q)
{
  if (L->lrow) {
    frond_index c = cell_coord(q[1], L->y0, L->lsy, L->lny) * L->lnx +
                    cell_coord(q[0], L->x0, L->lsx, L->lnx);
    for (frond_index r = L->lrow[c]; r < L->lrow[c + 1]; r++)
      if (contains(L->rec + L->lrec[r], q)) return L->lrec[r];
    return -1;
  }
  for (int32_t t = 0; t < L->nrec; t++)
    if (contains(L->rec + t, q)) return t;
  return -1;
}

/* The sub-areas of the triangles q makes with each edge of record r, in
 * units of scale (1: as they come); their sum, or 0 when none survived the
 * rounding. */
static double sub_areas(const loc_tri *r, const double *q, double scale, double w[3])
{
  for (int k = 0; k < 3; k++) {
    const double *a = r->p + 2 * ((k + 1) % 3), *b = r->p + 2 * ((k + 2) % 3);
    double ax = (a[0] - q[0]) / scale, ay = (a[1] - q[1]) / scale;
    double bx = (b[0] - q[0]) / scale, by = (b[1] - q[1]) / scale;
    double s = ax * by - ay * bx;
    w[k] = s > 0 ? s : 0;
  }
  return w[0] + w[1] + w[2];
}

/* Barycentric coordinates of q in record r, which holds q by the exact
 * predicates: each is a sub-triangle's area taken relative to q (accurate
 * where it is small), clamped at 0 where roundoff made it negative.  When
 * the products under- or overflow they are taken again in units of the
 * triangle's size.  A triangle flat to working precision (a sliver on a hull
 * of nearly collinear sites) has sub-areas with no correct digits: it is a
 * segment with its third vertex between the ends of its longest edge, and q
 * gets the coordinates of its projection on the nearer of the two short
 * edges, so that each vertex, a vertex of slivers only included, still has
 * weight 1 at itself (it once got the mean of the three). */
static void barycentric(const loc_tri *r, const double *q, double bary[3])
{
  double w[3], sum = sub_areas(r, q, 1, w);
  if (!(sum > 0) || !isfinite(sum)) {
    double scale = 0;
    for (int k = 0; k < 3; k++)
      scale = fmax(scale, fmax(fabs(r->p[2 * k] - q[0]), fabs(r->p[2 * k + 1] - q[1])));
    sum = scale > 0 && isfinite(scale) ? sub_areas(r, q, scale, w) : 0;
  }
  if (sum > 0 && isfinite(sum)) {
    for (int k = 0; k < 3; k++) bary[k] = w[k] / sum;
    return;
  }
  int m = 0; /* the vertex opposite the longest edge */
  double longest = -1;
  for (int k = 0; k < 3; k++) {
    const double *a = r->p + 2 * ((k + 1) % 3), *b = r->p + 2 * ((k + 2) % 3);
    double l = fmax(fabs(b[0] - a[0]), fabs(b[1] - a[1]));
    if (l > longest) longest = l, m = k;
  }
  int best = -1;
  double best_dist = INFINITY, best_u = 0;
  for (int side = 1; side <= 2; side++) {
    /* the short edge from vertex m to vertex m + side, in its own units */
    const double *a = r->p + 2 * m, *b = r->p + 2 * ((m + side) % 3);
    double dx = b[0] - a[0], dy = b[1] - a[1], s = fmax(fabs(dx), fabs(dy));
    if (!(s > 0) || !isfinite(s)) continue;
    double ex = dx / s, ey = dy / s, qx = (q[0] - a[0]) / s, qy = (q[1] - a[1]) / s;
    double u = (qx * ex + qy * ey) / (ex * ex + ey * ey);
    u = u < 0 ? 0 : u > 1 ? 1 : u;
    double dist = s * hypot(qx - u * ex, qy - u * ey);
    if (best < 0 || dist < best_dist) best = side, best_dist = dist, best_u = u;
  }
  if (best < 0) { /* no edge of usable length: no triangle a mesh accepts */
    bary[0] = bary[1] = bary[2] = 1.0 / 3;
    return;
  }
  bary[m] = 1 - best_u;
  bary[(m + best) % 3] = best_u;
  bary[(m + 3 - best) % 3] = 0;
}

static inline frond_index start_cell(const frond_locator *L, double x, double y)
{
  return cell_coord(y, L->y0, L->sy, L->ny) * L->nx + cell_coord(x, L->x0, L->sx, L->nx);
}

/* Locate q from record t; the answer and bary as frond_locate gives them. */
static frond_index locate_from(const frond_locator *L, int32_t t, const double *q, double *bary)
{
  int32_t stop;
  t = walk(L, t, q, &stop);
  if (t == WALK_OUTSIDE && L->convex) t = -1;
  else if (t < 0) t = scan(L, q);
  if (t < 0) {
    if (bary) bary[0] = bary[1] = bary[2] = NAN;
    return -1;
  }
  if (bary) barycentric(L->rec + t, q, bary);
  return L->rec[t].id;
}

frond_index frond_locate(const frond_locator *L, double x, double y, double bary[3])
{
  double q[2] = {x, y};
  if (!L || !isfinite(x) || !isfinite(y)) {
    if (bary) bary[0] = bary[1] = bary[2] = NAN;
    return -1;
  }
  return locate_from(L, L->start[start_cell(L, x, y)], q, bary);
}

#if defined(__GNUC__)
#define PREFETCH(p) __builtin_prefetch(p)
#else
#define PREFETCH(p) ((void)(p))
#endif

/* Queries go in batches: the start records of a whole batch are requested
 * from memory before the first walk needs one, so that their cache misses
 * overlap instead of following one another (random queries on a large mesh
 * are bound by memory latency, not by arithmetic). */
#define BATCH FROND__LOCATE_BATCH

void frond__locate_batch(const frond_locator *L, frond_index len, const double *q,
                         frond_index *tri, double *bary)
{
  frond_index cell[BATCH];
  int32_t st[BATCH];
  for (frond_index j = 0; j < len; j++) {
    const double *p = q + 2 * j;
    cell[j] = isfinite(p[0]) && isfinite(p[1]) ? start_cell(L, p[0], p[1]) : -1;
    if (cell[j] >= 0) PREFETCH(L->start + cell[j]);
  }
  for (frond_index j = 0; j < len; j++)
    if (cell[j] >= 0) {
      st[j] = L->start[cell[j]];
      PREFETCH(L->rec + st[j]);
    }
  for (frond_index j = 0; j < len; j++) {
    double *bj = bary ? bary + 3 * j : NULL;
    if (cell[j] < 0) {
      tri[j] = -1;
      if (bj) bj[0] = bj[1] = bj[2] = NAN;
    } else {
      tri[j] = locate_from(L, st[j], q + 2 * j, bj);
    }
  }
}

frond_status frond_locate_many(const frond_locator *L, frond_index m, const double *q,
                               frond_index *tri, double *bary)
{
  if (!L || m < 0 || (m > 0 && (!q || !tri))) return FROND_ERR_INVALID;
  frond_index nbatch = (m + BATCH - 1) / BATCH;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) if (m >= PARALLEL_MIN)
#endif
  for (frond_index b = 0; b < nbatch; b++) {
    frond_index i0 = b * BATCH, len = m - i0 < BATCH ? m - i0 : BATCH;
    frond__locate_batch(L, len, q + 2 * i0, tri + i0, bary ? bary + 3 * i0 : NULL);
  }
  return FROND_OK;
}

/* ---- construction ----------------------------------------------------------- */

/* One boundary loop with no reflex turn and no turn back (a crack: collinear
 * boundary edges that double back, as a vertex on another triangle's edge
 * makes): then leaving through a boundary edge proves a point outside the
 * mesh.  -1 when out of memory. */
static int is_convex(const frond_mesh *m)
{
  frond_index n = m->n, nbound = 0, first = -1;
  frond_index *next = frond__malloc_array(n, sizeof *next);
  if (!next) return -1;
  for (frond_index v = 0; v < n; v++) next[v] = -1;
  int convex = 1;
  for (frond_index i = 0; i < 3 * m->ntri && convex; i++) {
    if (m->nb[i] >= 0) continue;
    frond_index t = i / 3, k = i % 3;
    frond_index a = m->tri[3 * t + (k + 1) % 3], b = m->tri[3 * t + (k + 2) % 3];
    if (next[a] >= 0) convex = 0; /* a pinched vertex */
    next[a] = b;
    first = a;
    nbound++;
  }
  const double *xy = m->xy;
  for (frond_index a = 0; a < n && convex; a++) {
    if (next[a] < 0) continue;
    frond_index b = next[a], c = next[b];
    if (c < 0) {
      convex = 0;
      continue;
    }
    const double *pa = xy + 2 * a, *pb = xy + 2 * b, *pc = xy + 2 * c;
    double turn = frond__orient2d(pa, pb, pc);
    /* collinear edges: the products' signs agree, so the sign is exact */
    double ahead = (pb[0] - pa[0]) * (pc[0] - pb[0]) + (pb[1] - pa[1]) * (pc[1] - pb[1]);
    if (turn < 0 || (turn == 0 && !(ahead > 0))) convex = 0;
  }
  if (convex && first >= 0) {
    frond_index len = 0, v = first;
    do {
      v = next[v];
      len++;
    } while (v != first && len <= nbound);
    convex = len == nbound;
  }
  free(next);
  return convex;
}

/* The records in Hilbert order of the triangles' centroids.  0 or NOMEM. */
static frond_status build_records(frond_locator *L, double x0, double y0, double ext)
{
  const frond_mesh *m = L->m;
  int32_t nt = (int32_t)m->ntri;
  uint64_t *w = frond__malloc_array(2 * (frond_index)nt, sizeof *w);
  L->rec = frond__malloc_array(nt, sizeof *L->rec);
  if (!w || !L->rec) {
    free(w);
    return FROND_ERR_NOMEM;
  }
  frond__hilbert_table h;
  frond__hilbert_init(&h);
  double scale = 65535.0 / ext;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) if (nt >= 16 * PARALLEL_MIN)
#endif
  for (int32_t t = 0; t < nt; t++) {
    const frond_index *v = m->tri + 3 * (size_t)t;
    double cx = 0, cy = 0;
    for (int k = 0; k < 3; k++) {
      cx += m->xy[2 * v[k]];
      cy += m->xy[2 * v[k] + 1];
    }
    double fx = (cx / 3 - x0) * scale, fy = (cy / 3 - y0) * scale;
    uint32_t ix = fx >= 65535.0 ? 65535u : fx > 0 ? (uint32_t)fx : 0u;
    uint32_t iy = fy >= 65535.0 ? 65535u : fy > 0 ? (uint32_t)fy : 0u;
    w[t] = (uint64_t)frond__hilbert_key(&h, ix, iy) << 32 | (uint32_t)t;
  }
  frond__radix_sort(w, w + nt, (size_t)nt, 32, 64);
  /* the record number of each mesh triangle, in the second half of w; the
   * records are then written in mesh order, reading the mesh sequentially */
  int32_t *pos = (int32_t *)(w + nt);
  for (int32_t j = 0; j < nt; j++) pos[(uint32_t)w[j]] = j;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) if (nt >= 16 * PARALLEL_MIN)
#endif
  for (int32_t t = 0; t < nt; t++) {
    loc_tri *r = L->rec + pos[t];
    for (int k = 0; k < 3; k++) {
      frond_index v = m->tri[3 * (size_t)t + k], u = m->nb[3 * (size_t)t + k];
      r->p[2 * k] = m->xy[2 * v];
      r->p[2 * k + 1] = m->xy[2 * v + 1];
      r->nb[k] = u >= 0 ? pos[u] : -1;
    }
    r->id = t;
  }
  free(w);
  return FROND_OK;
}

static void rec_cells(const frond_locator *L, const loc_tri *r, frond_index *c)
{
  double bx0 = r->p[0], by0 = r->p[1], bx1 = r->p[0], by1 = r->p[1];
  for (int k = 1; k < 3; k++) {
    double x = r->p[2 * k], y = r->p[2 * k + 1];
    bx0 = x < bx0 ? x : bx0;
    bx1 = x > bx1 ? x : bx1;
    by0 = y < by0 ? y : by0;
    by1 = y > by1 ? y : by1;
  }
  c[0] = cell_coord(bx0, L->x0, L->lsx, L->lnx);
  c[1] = cell_coord(bx1, L->x0, L->lsx, L->lnx);
  c[2] = cell_coord(by0, L->y0, L->lsy, L->lny);
  c[3] = cell_coord(by1, L->y0, L->lsy, L->lny);
}

/* Records by cell for non-convex meshes.  A grid as fine as the start grid
 * unless long triangles would make the lists too big: then coarser. */
static frond_status build_lists(frond_locator *L)
{
  frond_index budget = 16 * (frond_index)L->nrec + L->nx * L->ny, total;
  L->lnx = L->nx;
  L->lny = L->ny;
  for (;;) {
    L->lsx = L->sx * (double)L->lnx / (double)L->nx;
    L->lsy = L->sy * (double)L->lny / (double)L->ny;
    total = 0;
    for (int32_t t = 0; t < L->nrec; t++) {
      frond_index c[4];
      rec_cells(L, L->rec + t, c);
      total += (c[1] - c[0] + 1) * (c[3] - c[2] + 1);
    }
    if (total <= budget || (L->lnx == 1 && L->lny == 1)) break;
    L->lnx = (L->lnx + 1) / 2;
    L->lny = (L->lny + 1) / 2;
  }
  frond_index ncell = L->lnx * L->lny;
  L->lrow = frond__calloc_array(ncell + 1, sizeof *L->lrow);
  L->lrec = frond__malloc_array(total, sizeof *L->lrec);
  if (!L->lrow || !L->lrec) return FROND_ERR_NOMEM;
  for (int32_t t = 0; t < L->nrec; t++) {
    frond_index c[4];
    rec_cells(L, L->rec + t, c);
    for (frond_index cy = c[2]; cy <= c[3]; cy++)
      for (frond_index cx = c[0]; cx <= c[1]; cx++) L->lrow[cy * L->lnx + cx + 1]++;
  }
  for (frond_index c = 0; c < ncell; c++) L->lrow[c + 1] += L->lrow[c];
  for (int32_t t = 0; t < L->nrec; t++) {
    frond_index c[4];
    rec_cells(L, L->rec + t, c);
    for (frond_index cy = c[2]; cy <= c[3]; cy++)
      for (frond_index cx = c[0]; cx <= c[1]; cx++) L->lrec[L->lrow[cy * L->lnx + cx]++] = t;
  }
  for (frond_index c = ncell; c > 0; c--) L->lrow[c] = L->lrow[c - 1];
  L->lrow[0] = 0;
  return FROND_OK;
}

/* Each cell starts from a triangle whose centroid lies in it (records are
 * visited in memory order, so this is one sequential pass); the few cells
 * without one borrow from the nearest filled cell of their row, or row. */
static void fill_start(frond_locator *L)
{
  frond_index nx = L->nx, ny = L->ny;
  int32_t *start = L->start;
  for (frond_index c = 0; c < nx * ny; c++) start[c] = -1;
  for (int32_t t = 0; t < L->nrec; t++) {
    const double *p = L->rec[t].p;
    double cx = (p[0] + p[2] + p[4]) / 3, cy = (p[1] + p[3] + p[5]) / 3;
    start[cell_coord(cy, L->y0, L->sy, ny) * nx + cell_coord(cx, L->x0, L->sx, nx)] = t;
  }
  frond_index last_row = -1;
  for (frond_index y = 0; y < ny; y++) {
    int32_t *row = start + y * nx, carry = -1;
    for (frond_index x = 0; x < nx; x++) {
      if (row[x] >= 0) carry = row[x];
      else row[x] = carry;
    }
    carry = -1;
    for (frond_index x = nx - 1; x >= 0; x--) {
      if (row[x] >= 0) carry = row[x];
      else row[x] = carry;
    }
    if (row[0] >= 0) {
      /* fill the empty rows above the previous filled one */
      for (frond_index e = last_row + 1; e < y; e++)
        memcpy(start + e * nx, row, sizeof *row * (size_t)nx);
      last_row = y;
    }
  }
  for (frond_index e = last_row + 1; e < ny; e++)
    memcpy(start + e * nx, start + last_row * nx, sizeof *start * (size_t)nx);
}

void frond_locator_destroy(frond_locator **L)
{
  if (!L || !*L) return;
  free((*L)->rec);
  free((*L)->start);
  free((*L)->lrow);
  free((*L)->lrec);
  free(*L);
  *L = NULL;
}

frond_status frond_locator_create(frond_locator **out, const frond_mesh *m, frond_error *err)
{
  if (!out) return frond__fail(err, FROND_ERR_INVALID, "frond_locator_create: out is NULL");
  *out = NULL;
  if (!m || m->ntri < 1)
    return frond__fail(err, FROND_ERR_INVALID, "frond_locator_create: no mesh or no triangles");
  if (m->ntri > INT32_MAX / 2)
    return frond__fail(err, FROND_ERR_RANGE, "frond_locator_create: %lld triangles are too many",
                       (long long)m->ntri);
  /* the sites' box (a site no triangle uses only widens the grid a little) */
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (frond_index i = 0; i < m->n; i++) {
    const double *p = m->xy + 2 * i;
    x0 = p[0] < x0 ? p[0] : x0;
    x1 = p[0] > x1 ? p[0] : x1;
    y0 = p[1] < y0 ? p[1] : y0;
    y1 = p[1] > y1 ? p[1] : y1;
  }
  double w = x1 - x0, h = y1 - y0;
  if (!(w > 0 && h > 0))
    return frond__fail(err, FROND_ERR_INVALID, "frond_locator_create: the mesh has no area");
  frond_locator *L = calloc(1, sizeof *L);
  if (!L) return frond__fail(err, FROND_ERR_NOMEM, "out of memory creating a locator");
  L->m = m;
  L->nrec = (int32_t)m->ntri;
  L->convex = is_convex(m);

  double cells = fmax(1.0, (double)m->n / 2);
  double fx = sqrt(cells * w / h);
  L->nx = fx < 1 ? 1 : fx > cells ? (frond_index)cells : (frond_index)fx;
  L->ny = (frond_index)ceil(cells / (double)L->nx);
  if (L->ny < 1) L->ny = 1;
  L->x0 = x0;
  L->y0 = y0;
  L->sx = (double)L->nx / w;
  L->sy = (double)L->ny / h;
  L->start = frond__malloc_array(L->nx * L->ny, sizeof *L->start);
  if (L->convex < 0 || !L->start || build_records(L, x0, y0, fmax(w, h)) != FROND_OK ||
      (!L->convex && build_lists(L) != FROND_OK)) {
    frond_locator_destroy(&L);
    return frond__fail(err, FROND_ERR_NOMEM, "out of memory creating a locator");
  }

  fill_start(L);
  *out = L;
  return FROND_OK;
}
