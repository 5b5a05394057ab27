/* Point location: a bucket grid of start triangles and a walk.
 *
 * The grid has about one cell per two sites over the vertices' bounding box;
 * each cell keeps the triangle holding its centre (found at construction by
 * walking from cell to cell in serpentine order), so a query walks only the
 * few triangles between the centre and itself, whatever the query order.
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

#include "mesh_impl.h"
#include "predicates.h"

/* Queries per locate_many call above which threads are worth starting. */
#define PARALLEL_MIN 4096

struct frond_locator {
  const frond_mesh *m;
  int convex;
  double x0, y0, sx, sy; /* cell of (x, y): floor((x - x0) * sx), floor((y - y0) * sy) */
  frond_index nx, ny;
  frond_index *start; /* nx * ny start triangles */
  /* non-convex meshes only: triangles by cell of a grid of lnx * lny cells */
  double lsx, lsy;
  frond_index lnx, lny;
  frond_index *lrow; /* lnx * lny + 1 offsets into ltri */
  frond_index *ltri;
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

static inline const double *vxy(const frond_mesh *m, frond_index v) { return m->xy + 2 * v; }

static int contains(const frond_mesh *m, frond_index t, const double *q)
{
  const frond_index *v = m->tri + 3 * t;
  return frond__orient2d(vxy(m, v[0]), vxy(m, v[1]), q) >= 0 &&
         frond__orient2d(vxy(m, v[1]), vxy(m, v[2]), q) >= 0 &&
         frond__orient2d(vxy(m, v[2]), vxy(m, v[0]), q) >= 0;
}

enum { WALK_OUTSIDE = -1, WALK_LOST = -2 };

/* Walk from t to q: the triangle holding q, or WALK_OUTSIDE (left through a
 * boundary edge), or WALK_LOST (step limit); *stop is the last triangle. */
static frond_index walk(const frond_mesh *m, frond_index t, const double *q, frond_index *stop)
{
  static const int mod3[5] = {0, 1, 2, 0, 1};
  uint64_t bits;
  memcpy(&bits, q, sizeof bits);
  uint32_t rng = (uint32_t)(bits ^ (bits >> 32)) | 1u;
  int entry = -1;
  frond_index limit = m->ntri + 64;
  for (frond_index steps = 0; steps <= limit; steps++) {
    const frond_index *v = m->tri + 3 * t;
    int k0 = (int)(walk_rand(&rng) % 3u), k = -1;
    for (int j = 0; j < 3; j++) {
      int e = mod3[k0 + j];
      if (e != entry && frond__orient2d(vxy(m, v[mod3[e + 1]]), vxy(m, v[mod3[e + 2]]), q) < 0) {
        k = e;
        break;
      }
    }
    if (k < 0) return *stop = t;
    frond_index u = m->nb[3 * t + k];
    if (u < 0) {
      *stop = t;
      return WALK_OUTSIDE;
    }
    /* two triangles share at most one edge: the one back to t is the entry */
    entry = m->nb[3 * u] == t ? 0 : m->nb[3 * u + 1] == t ? 1 : 2;
    t = u;
  }
  *stop = t;
  return WALK_LOST;
}

/* The complete answer when walking cannot give one. */
static frond_index scan(const frond_locator *L, const double *q)
{
  const frond_mesh *m = L->m;
  if (L->lrow) {
    frond_index cx = cell_coord(q[0], L->x0, L->lsx, L->lnx);
    frond_index cy = cell_coord(q[1], L->y0, L->lsy, L->lny);
    frond_index c = cy * L->lnx + cx;
    for (frond_index r = L->lrow[c]; r < L->lrow[c + 1]; r++)
      if (contains(m, L->ltri[r], q)) return L->ltri[r];
    return -1;
  }
  for (frond_index t = 0; t < m->ntri; t++)
    if (contains(m, t, q)) return t;
  return -1;
}

static frond_index locate_from(const frond_locator *L, frond_index t, const double *q)
{
  frond_index stop, r = walk(L->m, t, q, &stop);
  if (r >= 0) return r;
  if (r == WALK_OUTSIDE && L->convex) return -1;
  return scan(L, q);
}

/* Barycentric coordinates of q in triangle t, which holds q by the exact
 * predicates: each is a sub-triangle's area taken relative to q (accurate
 * where it is small), clamped at 0 where roundoff made it negative. */
static void barycentric(const frond_mesh *m, frond_index t, const double *q, double bary[3])
{
  const frond_index *v = m->tri + 3 * t;
  double w[3];
  for (int k = 0; k < 3; k++) {
    const double *a = vxy(m, v[(k + 1) % 3]), *b = vxy(m, v[(k + 2) % 3]);
    double s = (a[0] - q[0]) * (b[1] - q[1]) - (a[1] - q[1]) * (b[0] - q[0]);
    w[k] = s > 0 ? s : 0;
  }
  double sum = w[0] + w[1] + w[2];
  if (!(sum > 0) || !isfinite(sum)) {
    bary[0] = bary[1] = bary[2] = 1.0 / 3; /* sub-areas underflowed: a tiny triangle */
    return;
  }
  for (int k = 0; k < 3; k++) bary[k] = w[k] / sum;
}

frond_index frond_locate(const frond_locator *L, double x, double y, double bary[3])
{
  double q[2] = {x, y};
  frond_index t = -1;
  if (L && isfinite(x) && isfinite(y)) {
    frond_index c = cell_coord(y, L->y0, L->sy, L->ny) * L->nx + cell_coord(x, L->x0, L->sx, L->nx);
    t = locate_from(L, L->start[c], q);
  }
  if (bary) {
    if (t >= 0) barycentric(L->m, t, q, bary);
    else bary[0] = bary[1] = bary[2] = NAN;
  }
  return t;
}

frond_status frond_locate_many(const frond_locator *L, frond_index m, const double *q,
                               frond_index *tri, double *bary)
{
  if (!L || m < 0 || (m > 0 && (!q || !tri))) return FROND_ERR_INVALID;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) if (m >= PARALLEL_MIN)
#endif
  for (frond_index i = 0; i < m; i++)
    tri[i] = frond_locate(L, q[2 * i], q[2 * i + 1], bary ? bary + 3 * i : NULL);
  return FROND_OK;
}

/* ---- construction ----------------------------------------------------------- */

/* One boundary loop with no reflex turn: then leaving through a boundary edge
 * proves a point outside the mesh. */
static int is_convex(const frond_mesh *m, int *nomem)
{
  frond_index n = m->n, nbound = 0, first = -1;
  frond_index *next = frond__malloc_array(n, sizeof *next);
  if (!next) {
    *nomem = 1;
    return 0;
  }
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
  for (frond_index a = 0; a < n && convex; a++) {
    if (next[a] < 0) continue;
    frond_index b = next[a], c = next[b];
    if (c < 0 || frond__orient2d(vxy(m, a), vxy(m, b), vxy(m, c)) < 0) convex = 0;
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

static void tri_cells(const frond_locator *L, const frond_mesh *m, frond_index t, frond_index *c)
{
  const frond_index *v = m->tri + 3 * t;
  double bx0 = INFINITY, by0 = INFINITY, bx1 = -INFINITY, by1 = -INFINITY;
  for (int k = 0; k < 3; k++) {
    const double *p = vxy(m, v[k]);
    bx0 = fmin(bx0, p[0]);
    bx1 = fmax(bx1, p[0]);
    by0 = fmin(by0, p[1]);
    by1 = fmax(by1, p[1]);
  }
  c[0] = cell_coord(bx0, L->x0, L->lsx, L->lnx);
  c[1] = cell_coord(bx1, L->x0, L->lsx, L->lnx);
  c[2] = cell_coord(by0, L->y0, L->lsy, L->lny);
  c[3] = cell_coord(by1, L->y0, L->lsy, L->lny);
}

/* Triangles by cell for non-convex meshes.  A grid as fine as the start grid
 * unless long triangles would make the lists too big: then coarser. */
static frond_status build_lists(frond_locator *L)
{
  const frond_mesh *m = L->m;
  frond_index budget = 16 * m->ntri + L->nx * L->ny, total;
  L->lnx = L->nx;
  L->lny = L->ny;
  for (;;) {
    L->lsx = L->sx * (double)L->lnx / (double)L->nx;
    L->lsy = L->sy * (double)L->lny / (double)L->ny;
    total = 0;
    for (frond_index t = 0; t < m->ntri; t++) {
      frond_index c[4];
      tri_cells(L, m, t, c);
      total += (c[1] - c[0] + 1) * (c[3] - c[2] + 1);
    }
    if (total <= budget || (L->lnx == 1 && L->lny == 1)) break;
    L->lnx = (L->lnx + 1) / 2;
    L->lny = (L->lny + 1) / 2;
  }
  frond_index ncell = L->lnx * L->lny;
  L->lrow = frond__calloc_array(ncell + 1, sizeof *L->lrow);
  L->ltri = frond__malloc_array(total, sizeof *L->ltri);
  if (!L->lrow || !L->ltri) return FROND_ERR_NOMEM;
  for (frond_index t = 0; t < m->ntri; t++) {
    frond_index c[4];
    tri_cells(L, m, t, c);
    for (frond_index cy = c[2]; cy <= c[3]; cy++)
      for (frond_index cx = c[0]; cx <= c[1]; cx++) L->lrow[cy * L->lnx + cx + 1]++;
  }
  for (frond_index c = 0; c < ncell; c++) L->lrow[c + 1] += L->lrow[c];
  for (frond_index t = 0; t < m->ntri; t++) {
    frond_index c[4];
    tri_cells(L, m, t, c);
    for (frond_index cy = c[2]; cy <= c[3]; cy++)
      for (frond_index cx = c[0]; cx <= c[1]; cx++) L->ltri[L->lrow[cy * L->lnx + cx]++] = t;
  }
  for (frond_index c = ncell; c > 0; c--) L->lrow[c] = L->lrow[c - 1];
  L->lrow[0] = 0;
  return FROND_OK;
}

void frond_locator_destroy(frond_locator **L)
{
  if (!L || !*L) return;
  free((*L)->start);
  free((*L)->lrow);
  free((*L)->ltri);
  free(*L);
  *L = NULL;
}

frond_status frond_locator_create(frond_locator **out, const frond_mesh *m, frond_error *err)
{
  if (!out) return frond__fail(err, FROND_ERR_INVALID, "frond_locator_create: out is NULL");
  *out = NULL;
  if (!m || m->ntri < 1)
    return frond__fail(err, FROND_ERR_INVALID, "frond_locator_create: no mesh or no triangles");
  frond_locator *L = calloc(1, sizeof *L);
  if (!L) return frond__fail(err, FROND_ERR_NOMEM, "out of memory creating a locator");
  L->m = m;
  int nomem = 0;
  L->convex = is_convex(m, &nomem);

  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (frond_index i = 0; i < 3 * m->ntri; i++) {
    const double *p = vxy(m, m->tri[i]);
    x0 = fmin(x0, p[0]);
    x1 = fmax(x1, p[0]);
    y0 = fmin(y0, p[1]);
    y1 = fmax(y1, p[1]);
  }
  double w = x1 - x0, h = y1 - y0;
  if (!(w > 0 && h > 0)) {
    frond_locator_destroy(&L);
    return frond__fail(err, FROND_ERR_INVALID, "frond_locator_create: the mesh has no area");
  }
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
  if (nomem || !L->start || (!L->convex && build_lists(L) != FROND_OK)) {
    frond_locator_destroy(&L);
    return frond__fail(err, FROND_ERR_NOMEM, "out of memory creating a locator");
  }

  /* serpentine over the cells, each walk starting where the last one ended */
  frond_index t = 0;
  for (frond_index cy = 0; cy < L->ny; cy++) {
    for (frond_index j = 0; j < L->nx; j++) {
      frond_index cx = cy % 2 ? L->nx - 1 - j : j, stop;
      double q[2] = {x0 + (cx + 0.5) * (w / (double)L->nx), y0 + (cy + 0.5) * (h / (double)L->ny)};
      frond_index r = walk(m, t, q, &stop);
      if (r < 0 && !L->convex) {
        /* a centre in a hole or beyond a concavity: a triangle meeting the cell */
        frond_index c = cell_coord(q[1], L->y0, L->lsy, L->lny) * L->lnx +
                        cell_coord(q[0], L->x0, L->lsx, L->lnx);
        if (L->lrow[c + 1] > L->lrow[c]) stop = L->ltri[L->lrow[c]];
      }
      L->start[cy * L->nx + cx] = t = r >= 0 ? r : stop;
    }
  }
  *out = L;
  return FROND_OK;
}
