/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Quality meshing of a simple polygon with Gmsh's built-in geometry kernel and
 * its Frontal-Delaunay 2-D algorithm: the seed's EasyMesh step.
 *
 * Everything Gmsh is told is checked here first (simplicity by exact
 * orientation predicates, the guide strictly inside, a bounded node count),
 * so that a Gmsh error means Gmsh itself gave up, not that it was handed
 * nonsense.  Gmsh itself runs in a child process (lib/mesh/qmesh_spawn.c and
 * the helper lib/mesh/qmesh_helper.c): its process-wide state never touches
 * the caller's process. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "frond/qmesh.h"
#include "predicates.h"
#include "qmesh_impl.h"

/* Beyond this many nodes the mesh is refused (FROND_ERR_RANGE). */
#define QMESH_MAX_NODES 1e7
/* An equilateral triangle of side h covers sqrt(3)/4 h^2 ~ 0.433 h^2, and a
 * mesh has about twice as many triangles as nodes: one node per 0.87 h^2.
 * The contract's estimate, area / (0.43 h^2) + perimeter / h, counts about
 * twice the nodes Gmsh makes: a margin, not a prediction. */
#define QMESH_AREA_PER_NODE 0.43

/* ---- validation ----------------------------------------------------------------- */

/* A segment of the polygon (kind 0, edge i from vertex i to i+1 mod nb) or
 * of the guide (kind 1, segment i from guide vertex i to i+1). */
typedef struct qseg {
  double xmin, xmax, ymin, ymax;
  frond_index i;
  int kind;
} qseg;

static int cmp_seg_xmin(const void *pa, const void *pb)
{
  const qseg *a = pa, *b = pb;
  if (a->xmin != b->xmin) return a->xmin < b->xmin ? -1 : 1;
  if (a->kind != b->kind) return a->kind - b->kind;
  return (a->i > b->i) - (a->i < b->i);
}

static int sgn(double v) { return (v > 0) - (v < 0); }

/* c, collinear with a and b, lies on the closed segment ab. */
static int on_segment(const double *a, const double *b, const double *c)
{
  return fmin(a[0], b[0]) <= c[0] && c[0] <= fmax(a[0], b[0]) && fmin(a[1], b[1]) <= c[1] &&
         c[1] <= fmax(a[1], b[1]);
}

/* The closed segments ab and cd share a point (exact). */
static int segments_meet(const double *a, const double *b, const double *c, const double *d)
{
  int o1 = sgn(frond__orient2d(a, b, c)), o2 = sgn(frond__orient2d(a, b, d));
  int o3 = sgn(frond__orient2d(c, d, a)), o4 = sgn(frond__orient2d(c, d, b));
  if (o1 * o2 < 0 && o3 * o4 < 0) return 1;
  return (o1 == 0 && on_segment(a, b, c)) || (o2 == 0 && on_segment(a, b, d)) ||
         (o3 == 0 && on_segment(c, d, a)) || (o4 == 0 && on_segment(c, d, b));
}

/* Two segments sharing the endpoint b, with far ends a and c, overlap
 * beyond b: collinear and leaving b in the same direction (exact). */
static int fold_back(const double *a, const double *b, const double *c)
{
  if (frond__orient2d(a, b, c) != 0) return 0;
  int sx = sgn(a[0] - b[0]) * sgn(c[0] - b[0]); /* signs of differences are exact */
  int sy = sgn(a[1] - b[1]) * sgn(c[1] - b[1]);
  return sx > 0 || sy > 0;
}

static void seg_ends(const qseg *s, frond_index nb, const double *bd, const double *gd,
                     const double **p, const double **q)
{
  if (s->kind == 0) {
    *p = bd + 2 * s->i;
    *q = bd + 2 * ((s->i + 1) % nb);
  } else {
    *p = gd + 2 * s->i;
    *q = gd + 2 * (s->i + 1);
  }
}

/* Report the first pair of segments that meet where they should not:
 * polygon edges other than at a shared vertex, guide segments likewise, a
 * guide segment and a polygon edge anywhere.  A sort on xmin and a sweep:
 * O(m log m) for outlines, O(m^2) only for pathological stripes. */
static frond_status check_simple(frond_index nb, const double *bd, frond_index ng, const double *gd,
                                 frond_error *err)
{
  frond_index m = nb + (ng > 0 ? ng - 1 : 0);
  qseg *s = frond__malloc_array(m, sizeof *s);
  if (!s)
    return frond__fail(err, FROND_ERR_NOMEM, "qmesh: out of memory for %lld segments",
                       (long long)m);
  for (frond_index k = 0; k < m; k++) {
    s[k].kind = k >= nb;
    s[k].i = k < nb ? k : k - nb;
    const double *p, *q;
    seg_ends(&s[k], nb, bd, gd, &p, &q);
    s[k].xmin = fmin(p[0], q[0]);
    s[k].xmax = fmax(p[0], q[0]);
    s[k].ymin = fmin(p[1], q[1]);
    s[k].ymax = fmax(p[1], q[1]);
  }
  qsort(s, (size_t)m, sizeof *s, cmp_seg_xmin);
  frond_status st = FROND_OK;
  for (frond_index a = 0; a < m && st == FROND_OK; a++) {
    for (frond_index b = a + 1; b < m && s[b].xmin <= s[a].xmax; b++) {
      if (s[b].ymin > s[a].ymax || s[b].ymax < s[a].ymin) continue;
      const qseg *u = &s[a], *v = &s[b];
      if (u->kind > v->kind || (u->kind == v->kind && u->i > v->i)) {
        const qseg *t = u;
        u = v;
        v = t;
      }
      const double *p, *q, *r, *t;
      seg_ends(u, nb, bd, gd, &p, &q);
      seg_ends(v, nb, bd, gd, &r, &t);
      if (u->kind != v->kind) {
        if (segments_meet(p, q, r, t))
          st = frond__fail(err, FROND_ERR_INVALID,
                           "qmesh: guide segment %lld touches or crosses polygon edge %lld "
                           "(the guide must lie strictly inside the polygon)",
                           (long long)v->i, (long long)u->i);
      } else {
        const char *what = u->kind == 0 ? "polygon is not simple: edges"
                                        : "guide polyline intersects itself: segments";
        int next = v->i == u->i + 1;                            /* u's end is v's start */
        int wrap = u->kind == 0 && u->i == 0 && v->i == nb - 1; /* v's end is u's start */
        if (next ? fold_back(p, q, t) : wrap ? fold_back(q, p, r) : segments_meet(p, q, r, t))
          st = frond__fail(err, FROND_ERR_INVALID, "qmesh: %s %lld and %lld %s", what,
                           (long long)u->i, (long long)v->i,
                           next || wrap ? "fold back onto each other" : "intersect");
      }
      if (st != FROND_OK) break;
    }
  }
  free(s);
  return st;
}

/* p strictly inside or outside the polygon (p is known not to be on it):
 * the winding number by exact orientation tests. */
static int point_inside(frond_index nb, const double *bd, const double *p)
{
  long long wn = 0;
  for (frond_index i = 0; i < nb; i++) {
    const double *a = bd + 2 * i, *b = bd + 2 * ((i + 1) % nb);
    if (a[1] <= p[1]) {
      if (b[1] > p[1] && frond__orient2d(a, b, p) > 0) wn++;
    } else if (b[1] <= p[1] && frond__orient2d(a, b, p) < 0) {
      wn--;
    }
  }
  return wn != 0;
}

static frond_status validate(frond_index nb, const double *bd, double h, frond_index ng,
                             const double *gd, frond_error *err)
{
  if (nb < 3)
    return frond__fail(err, FROND_ERR_INVALID,
                       "qmesh: a polygon needs at least 3 vertices, got %lld", (long long)nb);
  if (!bd) return frond__fail(err, FROND_ERR_INVALID, "qmesh: boundary is NULL");
  if (!(h > 0) || !isfinite(h))
    return frond__fail(err, FROND_ERR_INVALID,
                       "qmesh: edge length h must be finite and > 0, got %g", h);
  if (ng < 0 || ng == 1)
    return frond__fail(err, FROND_ERR_INVALID,
                       "qmesh: a guide needs 0 or at least 2 vertices, got %lld", (long long)ng);
  if (ng > 0 && !gd) return frond__fail(err, FROND_ERR_INVALID, "qmesh: guide is NULL");
  if ((double)nb + (double)ng > QMESH_MAX_NODES)
    return frond__fail(err, FROND_ERR_RANGE,
                       "qmesh: %lld polygon and %lld guide vertices exceed the limit of %.0f nodes",
                       (long long)nb, (long long)ng, QMESH_MAX_NODES);
  for (frond_index i = 0; i < 2 * nb; i++)
    if (!isfinite(bd[i]))
      return frond__fail(err, FROND_ERR_INVALID, "qmesh: polygon vertex %lld is not finite",
                         (long long)(i / 2));
  for (frond_index i = 0; i < 2 * ng; i++)
    if (!isfinite(gd[i]))
      return frond__fail(err, FROND_ERR_INVALID, "qmesh: guide vertex %lld is not finite",
                         (long long)(i / 2));
  /* area about the first vertex (less cancellation), and the perimeter */
  double area = 0, per = 0;
  for (frond_index i = 0; i < nb; i++) {
    const double *a = bd + 2 * i, *b = bd + 2 * ((i + 1) % nb);
    if (a[0] == b[0] && a[1] == b[1])
      return frond__fail(err, FROND_ERR_INVALID,
                         "qmesh: polygon vertices %lld and %lld coincide (do not repeat the "
                         "first vertex at the end)",
                         (long long)i, (long long)((i + 1) % nb));
    area += (a[0] - bd[0]) * (b[1] - bd[1]) - (b[0] - bd[0]) * (a[1] - bd[1]);
    per += hypot(b[0] - a[0], b[1] - a[1]);
  }
  area = 0.5 * fabs(area);
  for (frond_index i = 0; i + 1 < ng; i++)
    if (gd[2 * i] == gd[2 * i + 2] && gd[2 * i + 1] == gd[2 * i + 3])
      return frond__fail(err, FROND_ERR_INVALID, "qmesh: guide vertices %lld and %lld coincide",
                         (long long)i, (long long)(i + 1));
  double est = area / (QMESH_AREA_PER_NODE * h * h) + per / h;
  if (!(est <= QMESH_MAX_NODES))
    return frond__fail(err, FROND_ERR_RANGE,
                       "qmesh: h = %g would make about %.3g nodes (area %g, perimeter %g); the "
                       "limit is %.0f",
                       h, est, area, per, QMESH_MAX_NODES);
  frond_status st = check_simple(nb, bd, ng, gd, err);
  if (st != FROND_OK) return st;
  if (!(area > 0)) return frond__fail(err, FROND_ERR_INVALID, "qmesh: the polygon has no area");
  if (ng > 0 && !point_inside(nb, bd, gd))
    return frond__fail(err, FROND_ERR_INVALID, "qmesh: the guide lies outside the polygon");
  return FROND_OK;
}


/* ---- the canonical copy ---------------------------------------------------------- */

static int lex_less(const double *a, const double *b)
{
  return a[0] < b[0] || (a[0] == b[0] && a[1] < b[1]);
}

/* The polygon counter-clockwise from its lexicographically lowest vertex
 * (unique: a simple polygon repeats none), the guide from its lower end. */
static void canonical_order(frond_index nb, const double *bd, frond_index ng, const double *gd,
                            double *cb, double *cg)
{
  frond_index s = 0;
  for (frond_index i = 1; i < nb; i++)
    if (lex_less(bd + 2 * i, bd + 2 * s)) s = i;
  /* at the lowest vertex the polygon is convex: its turn gives the orientation */
  const double *prev = bd + 2 * ((s + nb - 1) % nb), *next = bd + 2 * ((s + 1) % nb);
  int ccw = frond__orient2d(prev, bd + 2 * s, next) > 0;
  for (frond_index j = 0; j < nb; j++) {
    frond_index i = ccw ? (s + j) % nb : (s + nb - j) % nb;
    cb[2 * j] = bd[2 * i];
    cb[2 * j + 1] = bd[2 * i + 1];
  }
  int flip = ng > 0 && lex_less(gd + 2 * (ng - 1), gd);
  for (frond_index j = 0; j < ng; j++) {
    frond_index i = flip ? ng - 1 - j : j;
    cg[2 * j] = gd[2 * i];
    cg[2 * j + 1] = gd[2 * i + 1];
  }
}


int frond_qmesh_available(void)
{
  char why[4096];
  return frond__qmesh_helper(why, sizeof why) != NULL;
}

/* x rounded to a multiple of 2^-32 (|x| <= 1 here: exact in a double) */
static double quantize(double x) { return ldexp(nearbyint(ldexp(x, 32)), -32); }

/* Back in the caller's frame: nodes mapped out of the unit frame, the
 * polygon's and guide's vertices exactly the caller's values, triangles
 * counter-clockwise by the exact predicate on the final coordinates. */
static frond_status finish(const double *exact, frond_index nv, frond_index nb, double cx,
                           double cy, double scale, frond__qmesh_raw *raw, frond_error *err)
{
  for (frond_index k = 0; k < raw->n; k++) {
    raw->xy[2 * k] = cx + scale * raw->xy[2 * k];
    raw->xy[2 * k + 1] = cy + scale * raw->xy[2 * k + 1];
  }
  /* Gmsh meshed the rounded polygon and guide (see quantize()): its nodes
   * on their edges go back onto the exact edges, the nearest one within a
   * few rounding steps */
  const double slack = ldexp(scale, -29);
  for (frond_index k = 0; k < raw->n; k++) {
    double *q = raw->xy + 2 * k, best = slack, proj[2] = {q[0], q[1]};
    for (frond_index i = 0; i < nv; i++) {
      frond_index j = i + 1; /* the polygon closes; the guide is open */
      if (i == nb - 1) j = 0;
      else if (j == nv) break;
      const double *a = exact + 2 * i, *b = exact + 2 * j;
      if (q[0] < fmin(a[0], b[0]) - best || q[0] > fmax(a[0], b[0]) + best ||
          q[1] < fmin(a[1], b[1]) - best || q[1] > fmax(a[1], b[1]) + best)
        continue;
      double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
      double t = l2 > 0 ? ((q[0] - a[0]) * dx + (q[1] - a[1]) * dy) / l2 : 0;
      t = t < 0 ? 0 : t > 1 ? 1 : t;
      double p[2] = {a[0] + t * dx, a[1] + t * dy}, d = hypot(q[0] - p[0], q[1] - p[1]);
      if (d < best) best = d, proj[0] = p[0], proj[1] = p[1];
    }
    if (best < slack) q[0] = proj[0], q[1] = proj[1];
  }
  for (frond_index i = 0; i < nv; i++) {
    frond_index k = raw->vertex_node[i];
    if (k < 0)
      return frond__fail(err, FROND_ERR_INVALID, "qmesh: Gmsh lost the %s vertex (%.17g, %.17g)",
                         i < nb ? "polygon" : "guide", exact[2 * i], exact[2 * i + 1]);
    raw->xy[2 * k] = exact[2 * i];
    raw->xy[2 * k + 1] = exact[2 * i + 1];
  }
  for (frond_index t = 0; t < raw->ntri; t++) {
    frond_index *v = raw->tri + 3 * t;
    double o = frond__orient2d(raw->xy + 2 * v[0], raw->xy + 2 * v[1], raw->xy + 2 * v[2]);
    if (o == 0)
      return frond__fail(err, FROND_ERR_INVALID, "qmesh: Gmsh made a degenerate triangle %lld",
                         (long long)t);
    if (o < 0) {
      frond_index s = v[1];
      v[1] = v[2];
      v[2] = s;
    }
  }
  return FROND_OK;
}


frond_status frond_qmesh_polygon(frond_index nb, const double *boundary, double h,
                                 frond_index nguide, const double *guide, frond_index *n,
                                 double **xy, unsigned char **on_boundary, frond_index *ntri,
                                 frond_index **tri, frond_error *err)
{
  frond_error_clear(err);
  if (n) *n = 0;
  if (xy) *xy = NULL;
  if (on_boundary) *on_boundary = NULL;
  if (ntri) *ntri = 0;
  if (tri) *tri = NULL;
  if (!n || !xy || !on_boundary)
    return frond__fail(err, FROND_ERR_INVALID, "qmesh: n, xy and on_boundary must not be NULL");
  frond_status st = validate(nb, boundary, h, nguide, guide, err);
  if (st != FROND_OK) return st;
  /* Frontal-Delaunay's result depends on the order it is handed the curves:
   * give Gmsh one canonical copy (counter-clockwise from the lowest vertex,
   * the guide from its lower end) so that the mesh depends on the polygon
   * and guide as point sets only, not on orientation or starting vertex.
   * Gmsh gets it moved to the origin and scaled to unit size, for its
   * absolute tolerances: at an offset of 1e7 a unit leaf came out with a
   * sixth of its nodes, and at 1e-12 scale Gmsh asked on the terminal
   * whether to continue.  The unit coordinates and size are rounded to
   * multiples of 2^-32: Gmsh's frontal algorithm turned a difference of
   * 1e-15 (a scan moved by a rigid motion) into a mesh with two more nodes,
   * and a scan scaled by any factor must get the same mesh, scaled. */
  frond_index nv = nb + nguide;
  double *cb = frond__malloc_array(4 * nv, sizeof *cb);
  if (!cb) return frond__fail(err, FROND_ERR_NOMEM, "qmesh: out of memory");
  canonical_order(nb, boundary, nguide, guide, cb, cb + 2 * nb);
  double box[4];
  frond__bbox(nb, cb, box);
  double cx = 0.5 * (box[0] + box[1]), cy = 0.5 * (box[2] + box[3]);
  double scale = fmax(box[1] - box[0], box[3] - box[2]);
  double *unit = cb + 2 * nv;
  for (frond_index i = 0; i < nv; i++) {
    unit[2 * i] = quantize((cb[2 * i] - cx) / scale);
    unit[2 * i + 1] = quantize((cb[2 * i + 1] - cy) / scale);
  }
  frond__qmesh_raw raw;
  st = frond__qmesh_spawn(nb, nguide, quantize(h / scale), unit, &raw, err);
  if (st == FROND_OK) st = finish(cb, nv, nb, cx, cy, scale, &raw, err);
  free(cb);
  if (st != FROND_OK) {
    frond__qmesh_raw_free(&raw);
    return st;
  }
  *n = raw.n;
  *xy = raw.xy;
  *on_boundary = raw.on_boundary;
  if (ntri) *ntri = raw.ntri;
  if (tri) {
    *tri = raw.tri;
  } else {
    free(raw.tri);
  }
  free(raw.vertex_node);
  return FROND_OK;
}
