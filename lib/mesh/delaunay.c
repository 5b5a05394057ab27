/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Incremental Delaunay triangulation (Bowyer-Watson) with exact predicates.
 *
 * The hull is exact because the triangulation is closed into a sphere with a
 * ghost vertex G "at infinity": every hull edge (x, y) carries a ghost triangle
 * (x, y, G) on its outer side, so a site outside the hull is handled like one
 * inside.  A ghost triangle conflicts with a new site p when p lies strictly
 * outside its hull edge, or on the edge strictly between its ends (the limit
 * of a circle through x, y and a point far away).  With exact predicates the
 * conflict region of p is then a star-shaped disk whose boundary p sees
 * strictly, so no zero-area triangle is ever made: collinear runs on the hull
 * stay hull vertices, and cocircular sites (incircle == 0, not a conflict) end
 * in one of their valid triangulations.
 *
 * Sites are inserted in a biased randomised order (BRIO, Amenta-Choi-Rote
 * 2003: rounds of geometrically growing size) with a Hilbert-curve order
 * inside each round, so that consecutive sites are near one another and the
 * walk from the last created triangle is short.  Coordinates are copied in
 * insertion order for locality; a triangle is one flat record of vertices,
 * visit stamp and neighbours (one cache line touched per triangle visited),
 * neighbours as "corners" naming the edge on the other side, so that every
 * link update is O(1). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "mesh_impl.h"
#include "hilbert.h"
#include "predicates.h"

typedef int32_t ix;

/* Coordinates beyond this could make a difference overflow; below it the
 * predicates keep their exact sign at any scale (they rescale by powers of
 * two), down to subnormal coordinates. */
#define COORD_LIMIT 1e300
/* Sites in the first BRIO round at least; rounds grow by ROUND_RATIO. */
#define FIRST_ROUND 64
#define ROUND_RATIO 8
/* Runs of equal Hilbert keys longer than this are re-sorted on their own box. */
#define TIE_RUN 16

typedef struct dt {
  ix n;         /* sites */
  ix ghost;     /* the vertex at infinity: n */
  double *p;    /* 2 (n + 1) coordinates in insertion order */
  ix *perm;     /* insertion position -> caller's index (owns vmap and id too) */
  ix *tr;       /* triangle records, REC ints each (below) */
  ix ntri, cap; /* triangles in use (ghosts included) and allocated */
  ix *vmap;     /* n + 1: scratch, new triangle by its first vertex */
  ix *id;       /* cap: compact numbers of the solid triangles, at the end */
  ix *cav;      /* cavity triangles */
  ix *bnd;      /* cavity boundary: 3 per edge (a, b, outer corner) */
  ix ncav_cap, nbnd_cap;
  uint32_t rng; /* walk's edge choice: deterministic, per triangulation */
} dt;

#define P(d, i) ((d)->p + 2 * (size_t)(i))

static inline uint32_t next_rand(uint32_t *s)
{
  uint32_t x = *s;
  x ^= x << 13;
  x ^= x >> 17;
  x ^= x << 5;
  return *s = x;
}

/* ---- insertion order -------------------------------------------------------- */

/* Each site is packed into one word, sorted by its top 36 bits:
 * [BRIO round: 4 | Hilbert index: 32 | site: 28]. */
#define IDX_BITS 28
#define IDX_MASK ((UINT64_C(1) << IDX_BITS) - 1)
#define KEY_SHIFT IDX_BITS
#define ROUND_SHIFT (IDX_BITS + 32)

/* A box and the scale that maps it onto the 2^16 grid; boxes narrower
 * than about 4e-300, whose scale would overflow, divide by their extent
 * instead. */
typedef struct grid_box {
  double x0, y0, scale, ext;
  int divide;
} grid_box;

static inline uint32_t box_key(const frond__hilbert_table *h, const grid_box *b, const double *q)
{
  double fx, fy;
  if (b->divide) {
    fx = (q[0] - b->x0) / b->ext * 65535.0;
    fy = (q[1] - b->y0) / b->ext * 65535.0;
  } else {
    fx = (q[0] - b->x0) * b->scale;
    fy = (q[1] - b->y0) * b->scale;
  }
  uint32_t cx = fx >= 65535.0 ? 65535u : (uint32_t)fx, cy = fy >= 65535.0 ? 65535u : (uint32_t)fy;
  return frond__hilbert_key(h, cx, cy);
}

/* 0 when the box is a point (all sites coincide). */
static int make_box(grid_box *b, double x0, double y0, double x1, double y1)
{
  double ext = fmax(x1 - x0, y1 - y0);
  b->x0 = x0;
  b->y0 = y0;
  b->ext = ext;
  b->scale = ext > 0 ? 65535.0 / ext : 0;
  b->divide = !isfinite(b->scale);
  return ext > 0;
}

/* Runs of sites that share a round and a Hilbert cell are ordered again on
 * their own box, so that clustered sites keep a spatially coherent order. */
static void refine_ties(const double *xy, const frond__hilbert_table *h, uint64_t *w, uint64_t *tmp,
                        size_t m, int depth)
{
  for (size_t i = 0; i < m;) {
    size_t j = i + 1;
    while (j < m && (w[j] >> KEY_SHIFT) == (w[i] >> KEY_SHIFT)) j++;
    if (j - i > TIE_RUN && depth < 3) {
      double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
      for (size_t k = i; k < j; k++) {
        const double *q = xy + 2 * (w[k] & IDX_MASK);
        x0 = q[0] < x0 ? q[0] : x0;
        x1 = q[0] > x1 ? q[0] : x1;
        y0 = q[1] < y0 ? q[1] : y0;
        y1 = q[1] > y1 ? q[1] : y1;
      }
      grid_box b;
      if (make_box(&b, x0, y0, x1, y1)) {
        uint64_t keep = ~(UINT64_C(0xffffffff) << KEY_SHIFT);
        for (size_t k = i; k < j; k++)
          w[k] = (w[k] & keep) | (uint64_t)box_key(h, &b, xy + 2 * (w[k] & IDX_MASK)) << KEY_SHIFT;
        frond__radix_sort(w + i, tmp, j - i, KEY_SHIFT, KEY_SHIFT + 32);
        refine_ties(xy, h, w + i, tmp, j - i, depth + 1);
      }
    }
    i = j;
  }
}

/* The insertion order (BRIO): each site joins round r from the last with
 * probability (1 - 1/R) R^-r, rounds go first to last, Hilbert order inside. */
static frond_status insertion_order(ix n, const double *xy, ix *order)
{
  /* one block, not two: large blocks get huge pages, and first-touch page
   * faults cost more than the sort on some virtual machines */
  uint64_t *w = frond__malloc_array(2 * (frond_index)n, sizeof *w);
  if (!w) return FROND_ERR_NOMEM;
  uint64_t *tmp = w + n;
  frond__hilbert_table h;
  frond__hilbert_init(&h);
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (ix i = 0; i < n; i++) {
    double x = xy[2 * (size_t)i], y = xy[2 * (size_t)i + 1];
    x0 = x < x0 ? x : x0;
    x1 = x > x1 ? x : x1;
    y0 = y < y0 ? y : y0;
    y1 = y > y1 ? y : y1;
  }
  grid_box b;
  make_box(&b, x0, y0, x1, y1);
  int levels = 0; /* rounds after the first */
  for (ix m = n / ROUND_RATIO; m >= FIRST_ROUND && levels < 15; m /= ROUND_RATIO) levels++;
  uint32_t s = 0x9e3779b9u;
  for (ix i = 0; i < n; i++) {
    /* level l with probability 7/8 * 8^-l: count zero octal digits */
    uint32_t r = next_rand(&s);
    int lev = 0;
    while (lev < levels && (r & 7) == 0) {
      lev++;
      r >>= 3;
    }
    uint64_t round = (uint64_t)(levels - lev);
    w[i] = round << ROUND_SHIFT | (uint64_t)box_key(&h, &b, xy + 2 * (size_t)i) << KEY_SHIFT |
           (uint64_t)i;
  }
  frond__radix_sort(w, tmp, (size_t)n, KEY_SHIFT, 64);
  refine_ties(xy, &h, w, tmp, (size_t)n, 0);
  for (ix i = 0; i < n; i++) order[i] = (ix)(w[i] & IDX_MASK);
  free(w);
  return FROND_OK;
}

/* ---- the triangulation --------------------------------------------------------- */

/* Triangle t is the record tr[8t .. 8t+8): vertices 0-2, the visit stamp at
 * 3, the neighbour corners at 4-6 (the corner across the edge opposite vertex
 * k sits at 4 + k), one spare word so that a record is half a cache line.  A
 * corner c = 8t + k names vertex k of t and, through tr[c + 4], its opposite
 * edge's far side. */
#define REC 8
#define MARK 3
#define NB 4

static inline int is_ghost_tri(const dt *d, ix t)
{
  const ix *v = d->tr + REC * (size_t)t;
  return v[0] == d->ghost || v[1] == d->ghost || v[2] == d->ghost;
}

/* p on the segment x-y strictly between its ends; p is known collinear with
 * them, so comparing one varying coordinate is exact. */
static inline int strictly_between(const double *x, const double *y, const double *p)
{
  int c = x[0] != y[0] ? 0 : 1;
  return (x[c] < p[c] && p[c] < y[c]) || (y[c] < p[c] && p[c] < x[c]);
}

/* The conflict test of the Bowyer-Watson cavity: p strictly inside the
 * circumcircle; for a ghost (x, y, G), outside its hull edge x-y. */
#if defined(__GNUC__)
#define ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define ALWAYS_INLINE inline
#endif

static ALWAYS_INLINE int in_conflict(const dt *d, const ix *v, const double *p)
{
  ix g = d->ghost, x, y;
  if (v[0] == g) {
    x = v[1];
    y = v[2];
  } else if (v[1] == g) {
    x = v[2];
    y = v[0];
  } else if (v[2] == g) {
    x = v[0];
    y = v[1];
  } else {
    return frond__incircle(P(d, v[0]), P(d, v[1]), P(d, v[2]), p) > 0;
  }
  double o = frond__orient2d(P(d, x), P(d, y), p);
  if (o != 0) return o > 0;
  return strictly_between(P(d, x), P(d, y), p);
}

/* Last resort when a walk runs too long (it should not on a Delaunay
 * triangulation): scan for a triangle that holds p or a ghost in conflict. */
static ix scan_locate(const dt *d, const double *p)
{
  for (ix t = 0; t < d->ntri; t++) {
    const ix *v = d->tr + REC * (size_t)t;
    if (is_ghost_tri(d, t)) {
      if (in_conflict(d, v, p)) return t;
      continue;
    }
    if (frond__orient2d(P(d, v[0]), P(d, v[1]), p) >= 0 &&
        frond__orient2d(P(d, v[1]), P(d, v[2]), p) >= 0 &&
        frond__orient2d(P(d, v[2]), P(d, v[0]), p) >= 0)
      return t;
  }
  return -1;
}

/* Visibility walk from the solid triangle t towards p: cross any edge that has
 * p strictly on its far side, never back through the entry edge, starting the
 * edge tests at a random one so that no cyclic pattern can persist.  Returns a
 * solid triangle holding p (closed) or the ghost beyond the hull edge crossed. */
static ix walk(dt *d, ix t, const double *p)
{
  static const int mod3[5] = {0, 1, 2, 0, 1};
  const ix *tr = d->tr;
  int entry = -1;
  size_t steps = 0, limit = (size_t)d->ntri + 64;
  for (;;) {
    const ix *v = tr + REC * (size_t)t;
    int k0 = (int)(next_rand(&d->rng) % 3u), moved = 0;
    for (int j = 0; j < 3; j++) {
      int k = mod3[k0 + j];
      if (k == entry) continue;
      if (frond__orient2d(P(d, v[mod3[k + 1]]), P(d, v[mod3[k + 2]]), p) < 0) {
        ix c = v[NB + k];
        t = c / REC;
        entry = c % REC;
        if (tr[c] == d->ghost) return t; /* the far vertex of the triangle entered */
        moved = 1;
        break;
      }
    }
    if (!moved) return t;
    if (++steps > limit) return scan_locate(d, p);
  }
}

static int grow(ix **a, ix *cap, ix need)
{
  if (need <= *cap) return 0;
  ix nc = *cap * 2 > need ? *cap * 2 : need;
  ix *b = realloc(*a, sizeof *b * (size_t)nc);
  if (!b) return -1;
  *a = b;
  *cap = nc;
  return 0;
}

/* Insert site i (insertion position); returns the caller's index of the site
 * it coincides with, -1 when inserted, -2 when out of memory, -3 when no
 * triangle holds it (impossible for a valid triangulation). */
static ix insert_site(dt *d, ix i, ix *last)
{
  const double *p = P(d, i);
  ix *tr = d->tr;
  ix t0 = walk(d, *last, p);
  if (t0 < 0) return -3;
  if (!is_ghost_tri(d, t0)) {
    const ix *v = tr + REC * (size_t)t0;
    for (int k = 0; k < 3; k++) {
      const double *q = P(d, v[k]);
      if (q[0] == p[0] && q[1] == p[1]) return d->perm[v[k]];
    }
  }
  const ix in = 2 * i, out = 2 * i + 1; /* visit stamps unique to this insertion */

  /* the cavity, breadth first; t0 conflicts by construction */
  ix ncav = 1, nbnd = 0;
  d->cav[0] = t0;
  tr[REC * (size_t)t0 + MARK] = in;
  for (ix ci = 0; ci < ncav; ci++) {
    const ix *v = tr + REC * (size_t)d->cav[ci];
    for (int k = 0; k < 3; k++) {
      ix c = v[NB + k];
      ix *u = tr + (c & ~(REC - 1));
      if (u[MARK] == in) continue;
      if (u[MARK] != out && in_conflict(d, u, p)) {
        if (grow(&d->cav, &d->ncav_cap, ncav + 1)) return -2;
        u[MARK] = in;
        d->cav[ncav++] = c / REC;
        continue;
      }
      u[MARK] = out;
      if (grow(&d->bnd, &d->nbnd_cap, 3 * (nbnd + 1))) return -2;
      ix *e = d->bnd + 3 * (size_t)nbnd++;
      e[0] = v[(k + 1) % 3];
      e[1] = v[(k + 2) % 3];
      e[2] = c;
    }
  }

  /* a disk of ncav triangles without inner vertices has ncav + 2 boundary
   * edges: reuse the cavity's slots and take two fresh ones */
  for (ix j = 0; j < nbnd; j++) {
    const ix *e = d->bnd + 3 * (size_t)j;
    ix T = j < ncav ? d->cav[j] : d->ntri++;
    ix *v = tr + REC * (size_t)T;
    v[0] = e[0];
    v[1] = e[1];
    v[2] = i;
    v[MARK] = in;
    v[NB + 2] = e[2];
    tr[e[2] + NB] = REC * T + 2;
    d->vmap[e[0]] = T;
    if (e[0] != d->ghost && e[1] != d->ghost) *last = T;
  }
  /* new (a, b, p) meets (b, c, p) across b-p: its edge opposite a, their edge opposite c */
  for (ix j = 0; j < nbnd; j++) {
    const ix *e = d->bnd + 3 * (size_t)j;
    ix T = d->vmap[e[0]], Tn = d->vmap[e[1]];
    tr[REC * (size_t)T + NB] = REC * Tn + 1;
    tr[REC * (size_t)Tn + NB + 1] = REC * T;
  }
  return -1;
}

static void dt_free(dt *d)
{
  free(d->p);
  free(d->perm);
  free(d->tr);
  free(d->cav);
  free(d->bnd);
}

/* All sites collinear or some coincide: tell which. */
static frond_status degenerate_input(frond_index n, const double *xy, frond_error *err)
{
  frond_index i, j;
  int dup = frond__find_duplicate(n, xy, &i, &j);
  if (dup < 0) return frond__fail(err, FROND_ERR_NOMEM, "out of memory checking duplicates");
  if (dup)
    return frond__fail(err, FROND_ERR_DUPLICATE, "sites %lld and %lld coincide", (long long)i,
                       (long long)j);
  return frond__fail(err, FROND_ERR_INVALID, "sites are collinear");
}

static frond_status fail_duplicate(frond_error *err, frond_index i0, frond_index i1)
{
  return frond__fail(err, FROND_ERR_DUPLICATE, "sites %lld and %lld coincide",
                     (long long)(i0 < i1 ? i0 : i1), (long long)(i0 < i1 ? i1 : i0));
}

/* The triangle (0, 1, 2) and the ghosts on its three edges:
 * 0 = (0, 1, 2), 1 = (1, 0, G), 2 = (2, 1, G), 3 = (0, 2, G). */
static void first_triangle(dt *d)
{
  static const ix verts[4][3] = {{0, 1, 2}, {1, 0, -1}, {2, 1, -1}, {0, 2, -1}};
  static const ix links[4][3][2] = {{{2, 2}, {3, 2}, {1, 2}},
                                    {{3, 1}, {2, 0}, {0, 2}},
                                    {{1, 1}, {3, 0}, {0, 0}},
                                    {{2, 1}, {1, 0}, {0, 1}}};
  for (int t = 0; t < 4; t++) {
    ix *v = d->tr + REC * t;
    for (int k = 0; k < 3; k++) {
      v[k] = verts[t][k] < 0 ? d->ghost : verts[t][k];
      v[NB + k] = REC * links[t][k][0] + links[t][k][1];
    }
    v[MARK] = -1;
    v[7] = 0;
  }
  d->ntri = 4;
}

static frond_status delaunay_incremental(frond_mesh **out, frond_index n, const double *xy,
                                         frond_error *err)
{
  /* corners 8t + k of 2n triangles must fit the 32-bit index */
  if (n > INT32_MAX / (2 * REC) - 16)
    return frond__fail(err, FROND_ERR_RANGE, "%lld sites: too many for the incremental method",
                       (long long)n);
  dt d = {0};
  frond_status st = FROND_OK;
  d.n = (ix)n;
  d.ghost = (ix)n;
  d.cap = 2 * d.n + 2;
  d.ncav_cap = 64;
  d.nbnd_cap = 3 * 64;
  d.rng = 0x2545f491u;
  d.p = frond__malloc_array(2 * (n + 1), sizeof *d.p);
  d.perm = frond__malloc_array(n + (n + 1) + d.cap, sizeof *d.perm);
  d.tr = frond__malloc_array(REC * (frond_index)d.cap, sizeof *d.tr);
  d.cav = frond__malloc_array(d.ncav_cap, sizeof *d.cav);
  d.bnd = frond__malloc_array(d.nbnd_cap, sizeof *d.bnd);
  if (d.perm) {
    d.vmap = d.perm + n;
    d.id = d.vmap + n + 1;
  }
  if (!d.p || !d.perm || !d.tr || !d.cav || !d.bnd ||
      insertion_order(d.n, xy, d.perm) != FROND_OK) {
    dt_free(&d);
    return frond__fail(err, FROND_ERR_NOMEM, "out of memory triangulating %lld sites",
                       (long long)n);
  }

  /* a first triangle: the first two sites and the first one off their line */
  ix *perm = d.perm;
  const double *a = xy + 2 * (size_t)perm[0], *b = xy + 2 * (size_t)perm[1];
  if (a[0] == b[0] && a[1] == b[1]) {
    st = fail_duplicate(err, perm[0], perm[1]);
    dt_free(&d);
    return st;
  }
  ix third = -1;
  double o = 0;
  for (ix j = 2; j < d.n && third < 0; j++) {
    o = frond__orient2d(a, b, xy + 2 * (size_t)perm[j]);
    if (o != 0) third = j;
  }
  if (third < 0) {
    dt_free(&d);
    return degenerate_input(n, xy, err);
  }
  ix sw = perm[2];
  perm[2] = perm[third];
  perm[third] = sw;
  if (o < 0) {
    sw = perm[0];
    perm[0] = perm[1];
    perm[1] = sw;
  }
  for (ix j = 0; j < d.n; j++) {
    d.p[2 * (size_t)j] = xy[2 * (size_t)perm[j]];
    d.p[2 * (size_t)j + 1] = xy[2 * (size_t)perm[j] + 1];
  }
  d.p[2 * (size_t)n] = d.p[2 * (size_t)n + 1] = 0;
  first_triangle(&d);

  ix last = 0;
  for (ix i = 3; i < d.n && st == FROND_OK; i++) {
    ix r = insert_site(&d, i, &last);
    if (r >= 0) st = fail_duplicate(err, r, perm[i]);
    else if (r == -2)
      st = frond__fail(err, FROND_ERR_NOMEM, "out of memory inserting site %lld",
                       (long long)perm[i]);
    else if (r == -3)
      st = frond__fail(err, FROND_ERR_INVALID, "internal error: site %lld not located",
                       (long long)perm[i]);
  }
  if (st != FROND_OK) {
    dt_free(&d);
    return st;
  }

  /* compact: drop the ghosts, number the solid triangles, restore the
   * caller's site indices.  Triangles are numbered by their latest vertex in
   * insertion order (a counting sort), which follows the Hilbert curve of the
   * last BRIO round: users that walk the mesh (point location, surfaces)
   * find neighbours near in memory.  The numbers go in an array of their
   * own: looking a neighbour's number up there misses the cache far less
   * often than in the records. */
  ix nsolid = 0, *id = d.id, *count = d.vmap;
  memset(count, 0, sizeof *count * ((size_t)n + 1));
  for (ix t = 0; t < d.ntri; t++) {
    const ix *v = d.tr + REC * (size_t)t;
    if (is_ghost_tri(&d, t)) continue;
    ix top = v[0] > v[1] ? v[0] : v[1];
    count[(top > v[2] ? top : v[2]) + 1]++;
  }
  for (ix i = 0; i < d.n; i++) count[i + 1] += count[i];
  for (ix t = 0; t < d.ntri; t++) {
    const ix *v = d.tr + REC * (size_t)t;
    if (is_ghost_tri(&d, t)) {
      id[t] = -1;
      continue;
    }
    ix top = v[0] > v[1] ? v[0] : v[1];
    id[t] = count[top > v[2] ? top : v[2]]++;
    nsolid++;
  }
  frond_mesh *m;
  st = frond__mesh_alloc(&m, n, xy, nsolid, err);
  if (st != FROND_OK) {
    dt_free(&d);
    return st;
  }
  for (ix t = 0; t < d.ntri; t++) {
    if (id[t] < 0) continue;
    const ix *v = d.tr + REC * (size_t)t;
    frond_index *mt = m->tri + 3 * (size_t)id[t], *mn = m->nb + 3 * (size_t)id[t];
    for (int k = 0; k < 3; k++) {
      mt[k] = perm[v[k]];
      mn[k] = id[v[NB + k] / REC];
    }
  }
  dt_free(&d);
  *out = m;
  return FROND_OK;
}

frond_status frond_mesh_delaunay(frond_mesh **out, frond_index n, const double *xy,
                                 frond_delaunay_method method, frond_error *err)
{
  if (!out) return frond__fail(err, FROND_ERR_INVALID, "frond_mesh_delaunay: out is NULL");
  *out = NULL;
  if (n < 3)
    return frond__fail(err, FROND_ERR_TOO_FEW, "a triangulation needs 3 sites, got %lld",
                       (long long)n);
  if (!xy) return frond__fail(err, FROND_ERR_INVALID, "frond_mesh_delaunay: xy is NULL");
  for (frond_index i = 0; i < 2 * n; i++)
    if (!(fabs(xy[i]) <= COORD_LIMIT))
      return frond__fail(err, FROND_ERR_INVALID, "site %lld: coordinate %g is %s",
                         (long long)(i / 2), xy[i],
                         isfinite(xy[i]) ? "beyond 1e300 in magnitude" : "not finite");
  switch (method) {
  case FROND_DELAUNAY_INCREMENTAL: return delaunay_incremental(out, n, xy, err);
  case FROND_DELAUNAY_QHULL: {
#ifdef FROND_HAVE_QHULL
    frond_index i, j;
    int dup = frond__find_duplicate(n, xy, &i, &j);
    if (dup < 0) return frond__fail(err, FROND_ERR_NOMEM, "out of memory checking duplicates");
    if (dup)
      return frond__fail(err, FROND_ERR_DUPLICATE, "sites %lld and %lld coincide", (long long)i,
                         (long long)j);
    frond_index k = 2;
    while (k < n && frond__orient2d(xy, xy + 2, xy + 2 * k) == 0) k++;
    if (k == n) return frond__fail(err, FROND_ERR_INVALID, "sites are collinear");
    return frond__delaunay_qhull(out, n, xy, err);
#else
    return frond__fail(err, FROND_ERR_UNSUPPORTED, "Qhull was not found when frond was built");
#endif
  }
  }
  return frond__fail(err, FROND_ERR_INVALID, "unknown Delaunay method %d", (int)method);
}
