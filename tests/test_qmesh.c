/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Check suite for quality meshing of polygons with Gmsh (frond_qmesh_polygon).
 *
 * The meshes are judged by properties, not golden numbers: the polygon's
 * vertices are nodes, the triangles are counter-clockwise and tile the
 * polygon exactly (areas add up, every edge is shared by two triangles or lies
 * on the polygon), edges are near h and angles well away from zero, the
 * boundary flags agree with geometry, a guide polyline is followed by mesh
 * edges.  Skips (77) when frond was built without Gmsh. */
#define _POSIX_C_SOURCE 200809L /* dup, fileno, sigaction, setenv, mkstemp */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <locale.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "frond/mesh.h"
#include "frond/qmesh.h"
#include "testutil.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif


typedef struct qm {
  frond_index n, ntri;
  double *xy;
  unsigned char *onb;
  frond_index *tri;
} qm;

static void qm_free(qm *m)
{
  free(m->xy);
  free(m->onb);
  free(m->tri);
  memset(m, 0, sizeof *m);
}

static frond_status qm_run(qm *m, frond_index nb, const double *bd, double h, frond_index ng,
                           const double *gd, frond_error *err)
{
  memset(m, 0, sizeof *m);
  return frond_qmesh_polygon(nb, bd, h, ng, gd, &m->n, &m->xy, &m->onb, &m->ntri, &m->tri, err);
}

static qm qm_ok(frond_index nb, const double *bd, double h, frond_index ng, const double *gd)
{
  qm m;
  frond_error err;
  frond_status st = qm_run(&m, nb, bd, h, ng, gd, &err);
  ck_assert_msg(st == FROND_OK, "qmesh: %s (%s)", err.message, frond_strerror(st));
  ck_assert_ptr_nonnull(m.xy);
  ck_assert_ptr_nonnull(m.onb);
  ck_assert_ptr_nonnull(m.tri);
  ck_assert_int_ge(m.n, nb);
  ck_assert_int_ge(m.ntri, 1);
  return m;
}

/* ---- polygons ------------------------------------------------------------------ */

static const double square[] = {0, 0, 1, 0, 1, 1, 0, 1};
static const double lshape[] = {0, 0, 2, 0, 2, 1, 1, 1, 1, 2, 0, 2};

#define LEAF_N 120
/* An ellipse (semi-axes 1 and 0.5) with a wavy rim: a leaf-like outline with
 * concave and convex stretches, vertices about 0.04 apart. */
static void leaf(double *bd)
{
  for (int i = 0; i < LEAF_N; i++) {
    double t = 2 * M_PI * i / LEAF_N, r = 1 + 0.03 * sin(9 * t);
    bd[2 * i] = r * cos(t);
    bd[2 * i + 1] = 0.5 * r * sin(t);
  }
}

static double *reversed(frond_index nb, const double *bd)
{
  double *r = malloc(sizeof *r * 2 * (size_t)nb);
  for (frond_index i = 0; i < nb; i++) {
    r[2 * i] = bd[2 * (nb - 1 - i)];
    r[2 * i + 1] = bd[2 * (nb - 1 - i) + 1];
  }
  return r;
}

/* The shoelace formula about the first vertex: no cancellation far from the
 * origin. */
static double polygon_area(frond_index nb, const double *bd)
{
  double a = 0;
  for (frond_index i = 0; i < nb; i++) {
    const double *p = bd + 2 * i, *q = bd + 2 * ((i + 1) % nb);
    a += (p[0] - bd[0]) * (q[1] - bd[1]) - (q[0] - bd[0]) * (p[1] - bd[1]);
  }
  return 0.5 * fabs(a);
}

static double polygon_perimeter(frond_index nb, const double *bd)
{
  double s = 0;
  for (frond_index i = 0; i < nb; i++) {
    const double *p = bd + 2 * i, *q = bd + 2 * ((i + 1) % nb);
    s += hypot(q[0] - p[0], q[1] - p[1]);
  }
  return s;
}

/* Distance from p to the segment ab. */
static double seg_dist(const double *p, const double *a, const double *b, double *t_out)
{
  double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
  double t = ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2;
  t = t < 0 ? 0 : t > 1 ? 1 : t;
  if (t_out) *t_out = t;
  return hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy);
}

static double boundary_dist(frond_index nb, const double *bd, const double *p)
{
  double d = INFINITY;
  for (frond_index i = 0; i < nb; i++)
    d = fmin(d, seg_dist(p, bd + 2 * i, bd + 2 * ((i + 1) % nb), NULL));
  return d;
}

/* ---- mesh checks ----------------------------------------------------------------- */

typedef struct edge {
  frond_index a, b; /* a < b */
  int count;
} edge;

static int cmp_edge(const void *pa, const void *pb)
{
  const edge *x = pa, *y = pb;
  if (x->a != y->a) return x->a < y->a ? -1 : 1;
  return (x->b > y->b) - (x->b < y->b);
}

/* The unique edges of the mesh with the number of triangles using each. */
static edge *mesh_edges(const qm *m, frond_index *ne)
{
  edge *e = malloc(sizeof *e * 3 * (size_t)m->ntri);
  for (frond_index t = 0; t < m->ntri; t++)
    for (int k = 0; k < 3; k++) {
      frond_index u = m->tri[3 * t + k], v = m->tri[3 * t + (k + 1) % 3];
      e[3 * t + k].a = u < v ? u : v;
      e[3 * t + k].b = u < v ? v : u;
      e[3 * t + k].count = 1;
    }
  qsort(e, 3 * (size_t)m->ntri, sizeof *e, cmp_edge);
  frond_index w = 0;
  for (frond_index i = 0; i < 3 * m->ntri; i++) {
    if (w > 0 && e[w - 1].a == e[i].a && e[w - 1].b == e[i].b)
      e[w - 1].count++;
    else
      e[w++] = e[i];
  }
  *ne = w;
  return e;
}

static int has_edge(const edge *e, frond_index ne, frond_index u, frond_index v)
{
  edge key = {u < v ? u : v, u < v ? v : u, 0};
  return bsearch(&key, e, (size_t)ne, sizeof *e, cmp_edge) != NULL;
}

/* The node at exactly p, or -1. */
static frond_index find_node(const qm *m, const double *p)
{
  for (frond_index k = 0; k < m->n; k++)
    if (m->xy[2 * k] == p[0] && m->xy[2 * k + 1] == p[1]) return k;
  return -1;
}

static double min_angle_deg(const double *a, const double *b, const double *c)
{
  double la = hypot(b[0] - c[0], b[1] - c[1]), lb = hypot(a[0] - c[0], a[1] - c[1]);
  double lc = hypot(a[0] - b[0], a[1] - b[1]);
  double A = acos(fmax(-1, fmin(1, (lb * lb + lc * lc - la * la) / (2 * lb * lc))));
  double B = acos(fmax(-1, fmin(1, (la * la + lc * lc - lb * lb) / (2 * la * lc))));
  double C = M_PI - A - B;
  return fmin(A, fmin(B, C)) * 180 / M_PI;
}

/* Every property a mesh of the polygon (and guide) must have; with quality,
 * also edges near h, angles above 20 degrees and the expected node count. */
static void check_mesh_q(const qm *m, frond_index nb, const double *bd, double h, frond_index ng,
                         const double *gd, int quality)
{
  double scale = 0;
  for (frond_index i = 0; i < 2 * nb; i++) scale = fmax(scale, fabs(bd[i]));
  const double tol = 1e-12 * scale; /* max |coordinate| >= half the extent */

  /* the polygon's vertices are nodes, exactly, and flagged */
  for (frond_index i = 0; i < nb; i++) {
    frond_index k = find_node(m, bd + 2 * i);
    if (k < 0) ck_abort_msg("polygon vertex %lld is not a node", (long long)i);
    REQUIRE(m->onb[k] == 1);
  }
  /* nodes are distinct finite points */
  for (frond_index k = 0; k < 2 * m->n; k++) REQUIRE(isfinite(m->xy[k]));

  /* triangles: valid indices, counter-clockwise with positive area, tiling
   * the polygon */
  double sum = 0;
  frond_index good_angle = 0;
  for (frond_index t = 0; t < m->ntri; t++) {
    const frond_index *v = m->tri + 3 * t;
    for (int c = 0; c < 3; c++) REQUIRE(v[c] >= 0 && v[c] < m->n);
    const double *a = m->xy + 2 * v[0], *b = m->xy + 2 * v[1], *c = m->xy + 2 * v[2];
    REQUIRE(frond_orient2d(a, b, c) > 0);
    sum += 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]));
    good_angle += min_angle_deg(a, b, c) > 20;
  }
  double area = polygon_area(nb, bd);
  ck_assert_msg(fabs(sum - area) <= 1e-9 * area, "triangle area %.17g, polygon %.17g", sum, area);
  if (quality)
    ck_assert_msg(good_angle >= 0.99 * (double)m->ntri,
                  "%lld of %lld triangles have angles > 20 deg", (long long)good_angle,
                  (long long)m->ntri);

  /* edges: two triangles each inside, one on the polygon; lengths near h */
  frond_index ne, good_len = 0;
  edge *e = mesh_edges(m, &ne);
  for (frond_index i = 0; i < ne; i++) {
    const double *a = m->xy + 2 * e[i].a, *b = m->xy + 2 * e[i].b;
    REQUIRE(e[i].count == 1 || e[i].count == 2);
    if (e[i].count == 1) {
      REQUIRE(m->onb[e[i].a] && m->onb[e[i].b]);
      double mid[2] = {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])};
      REQUIRE(boundary_dist(nb, bd, mid) <= tol);
    }
    double len = hypot(b[0] - a[0], b[1] - a[1]);
    good_len += len >= 0.5 * h && len <= 1.6 * h;
  }
  if (quality)
    ck_assert_msg(good_len >= 0.95 * (double)ne, "%lld of %lld edges in [0.5h, 1.6h]",
                  (long long)good_len, (long long)ne);
  /* Euler for a disc: n - edges + triangles = 1 */
  ck_assert_int_eq(m->n - ne + m->ntri, 1);

  /* node count against the area-based estimate for equilateral triangles of
   * side h: area / (sqrt(3)/2 h^2) + perimeter / (2h) + 1 */
  double est = area / (sqrt(3) / 2 * h * h) + polygon_perimeter(nb, bd) / (2 * h) + 1;
  if (quality)
    ck_assert_msg(fabs((double)m->n - est) <= 0.4 * est, "%lld nodes, estimate %.0f",
                  (long long)m->n, est);

  /* on_boundary says exactly which nodes lie on the polygon's edges */
  for (frond_index k = 0; k < m->n; k++) {
    double d = boundary_dist(nb, bd, m->xy + 2 * k);
    if (m->onb[k]) {
      if (!(d <= tol))
        ck_abort_msg("node %lld flagged on the boundary at distance %g", (long long)k, d);
    } else if (!(d > 1e3 * tol)) {
      ck_abort_msg("node %lld not flagged but at distance %g from the polygon", (long long)k, d);
    }
  }

  /* the guide: its vertices are nodes, its segments chains of mesh edges */
  for (frond_index j = 0; j < ng; j++) {
    frond_index k = find_node(m, gd + 2 * j);
    if (k < 0) ck_abort_msg("guide vertex %lld is not a node", (long long)j);
    REQUIRE(m->onb[k] == 0);
  }
  for (frond_index j = 0; j + 1 < ng; j++) {
    const double *a = gd + 2 * j, *b = gd + 2 * j + 2;
    frond_index cnt = 0, *on = malloc(sizeof *on * (size_t)m->n);
    double *par = malloc(sizeof *par * (size_t)m->n);
    for (frond_index k = 0; k < m->n; k++) {
      double t;
      if (seg_dist(m->xy + 2 * k, a, b, &t) <= tol) {
        on[cnt] = k;
        par[cnt++] = t;
      }
    }
    /* sort the nodes on the segment along it (few: insertion sort) */
    for (frond_index p = 1; p < cnt; p++)
      for (frond_index q = p; q > 0 && par[q - 1] > par[q]; q--) {
        double tp = par[q];
        par[q] = par[q - 1];
        par[q - 1] = tp;
        frond_index tk = on[q];
        on[q] = on[q - 1];
        on[q - 1] = tk;
      }
    REQUIRE(cnt >= 2 && par[0] == 0 && par[cnt - 1] == 1);
    for (frond_index p = 0; p + 1 < cnt; p++) {
      if (!has_edge(e, ne, on[p], on[p + 1]))
        ck_abort_msg("guide segment %lld: nodes %lld and %lld are not joined by a mesh edge",
                     (long long)j, (long long)on[p], (long long)on[p + 1]);
      REQUIRE(m->onb[on[p]] == 0);
    }
    free(on);
    free(par);
  }
  free(e);
}

static void check_mesh(const qm *m, frond_index nb, const double *bd, double h, frond_index ng,
                       const double *gd)
{
  check_mesh_q(m, nb, bd, h, ng, gd, 1);
}

/* ---- happy paths ------------------------------------------------------------------ */

START_TEST(test_square)
{
  qm m = qm_ok(4, square, 0.1, 0, NULL);
  check_mesh(&m, 4, square, 0.1, 0, NULL);
  /* the unit square's sides are cut into about 1 / h segments each */
  frond_index nbnd = 0;
  for (frond_index k = 0; k < m.n; k++) nbnd += m.onb[k];
  ck_assert_int_ge(nbnd, 36);
  ck_assert_int_le(nbnd, 48);
  qm_free(&m);
  /* coarse and fine */
  m = qm_ok(4, square, 0.5, 0, NULL);
  check_mesh(&m, 4, square, 0.5, 0, NULL);
  qm_free(&m);
  m = qm_ok(4, square, 0.02, 0, NULL);
  check_mesh(&m, 4, square, 0.02, 0, NULL);
  qm_free(&m);
}
END_TEST

START_TEST(test_lshape)
{
  qm m = qm_ok(6, lshape, 0.1, 0, NULL);
  check_mesh(&m, 6, lshape, 0.1, 0, NULL);
  qm_free(&m);
  /* shifted far from the origin and scaled: the same mesh, in other units */
  double far[12];
  for (int i = 0; i < 6; i++) {
    far[2 * i] = 1000 + 50 * lshape[2 * i];
    far[2 * i + 1] = -2000 + 50 * lshape[2 * i + 1];
  }
  m = qm_ok(6, far, 5.0, 0, NULL);
  check_mesh(&m, 6, far, 5.0, 0, NULL);
  qm_free(&m);
}
END_TEST

START_TEST(test_leaf)
{
  double bd[2 * LEAF_N];
  leaf(bd);
  const double h = 0.04;
  qm m = qm_ok(LEAF_N, bd, h, 0, NULL);
  check_mesh(&m, LEAF_N, bd, h, 0, NULL);
  /* vertices about h apart: the outline is not subdivided */
  frond_index nbnd = 0;
  for (frond_index k = 0; k < m.n; k++) nbnd += m.onb[k];
  ck_assert_int_le(nbnd, LEAF_N + 12);
  qm_free(&m);
}
END_TEST

static double *rotated(frond_index nb, const double *bd, frond_index shift)
{
  double *r = malloc(sizeof *r * 2 * (size_t)nb);
  for (frond_index i = 0; i < nb; i++) {
    r[2 * i] = bd[2 * ((i + shift) % nb)];
    r[2 * i + 1] = bd[2 * ((i + shift) % nb) + 1];
  }
  return r;
}

static void same_mesh(const qm *a, const qm *b)
{
  ck_assert_int_eq(a->n, b->n);
  ck_assert_int_eq(a->ntri, b->ntri);
  ck_assert_mem_eq(a->xy, b->xy, sizeof *a->xy * 2 * (size_t)a->n);
  ck_assert_mem_eq(a->onb, b->onb, (size_t)a->n);
  ck_assert_mem_eq(a->tri, b->tri, sizeof *a->tri * 3 * (size_t)a->ntri);
}

/* Either orientation, any starting vertex: the same node count (in fact the
 * same mesh, since Gmsh is handed one canonical order). */
START_TEST(test_orientation)
{
  double bd[2 * LEAF_N];
  leaf(bd);
  struct {
    frond_index nb;
    const double *bd;
    double h;
  } cases[] = {{LEAF_N, bd, 0.04}, {6, lshape, 0.1}, {4, square, 0.1}};
  for (int c = 0; c < 3; c++) {
    frond_index nb = cases[c].nb;
    double h = cases[c].h;
    double *r = reversed(nb, cases[c].bd), *s = rotated(nb, cases[c].bd, nb / 3 + 1);
    double *rs = rotated(nb, r, 2);
    qm a = qm_ok(nb, cases[c].bd, h, 0, NULL), b = qm_ok(nb, r, h, 0, NULL);
    check_mesh(&b, nb, r, h, 0, NULL);
    ck_assert_int_eq(a.n, b.n);
    same_mesh(&a, &b);
    qm_free(&b);
    b = qm_ok(nb, s, h, 0, NULL);
    same_mesh(&a, &b);
    qm_free(&b);
    b = qm_ok(nb, rs, h, 0, NULL);
    same_mesh(&a, &b);
    qm_free(&b);
    qm_free(&a);
    free(r);
    free(s);
    free(rs);
  }
}
END_TEST

/* The seed's vertical guide line through the leaf, and a bent guide in the L. */
START_TEST(test_guide)
{
  double bd[2 * LEAF_N];
  leaf(bd);
  const double guide[] = {0, -0.4, 0, -0.2, 0, 0, 0, 0.2, 0, 0.4};
  qm m = qm_ok(LEAF_N, bd, 0.04, 5, guide);
  check_mesh(&m, LEAF_N, bd, 0.04, 5, guide);
  qm_free(&m);
  /* two vertices only: Gmsh subdivides the segment */
  const double two[] = {-0.6, 0.013, 0.7, -0.021};
  m = qm_ok(LEAF_N, bd, 0.04, 2, two);
  check_mesh(&m, LEAF_N, bd, 0.04, 2, two);
  qm_free(&m);
  const double bent[] = {0.5, 0.2, 0.5, 1.5, 0.2, 1.8};
  m = qm_ok(6, lshape, 0.1, 3, bent);
  check_mesh(&m, 6, lshape, 0.1, 3, bent);
  qm_free(&m);
  /* reversed polygon, reversed guide: the same mesh */
  double *r = reversed(LEAF_N, bd), *rg = reversed(5, guide);
  qm a = qm_ok(LEAF_N, bd, 0.04, 5, guide), b = qm_ok(LEAF_N, r, 0.04, 5, guide);
  ck_assert_int_eq(a.n, b.n);
  same_mesh(&a, &b);
  qm_free(&b);
  b = qm_ok(LEAF_N, r, 0.04, 5, rg);
  check_mesh(&b, LEAF_N, r, 0.04, 5, rg);
  same_mesh(&a, &b);
  qm_free(&a);
  qm_free(&b);
  free(r);
  free(rg);
}
END_TEST

/* Collinear vertices along a side are kept; a triangle works. */
START_TEST(test_small_polygons)
{
  const double tri[] = {0, 0, 1, 0, 0.3, 0.8};
  qm m = qm_ok(3, tri, 0.1, 0, NULL);
  check_mesh(&m, 3, tri, 0.1, 0, NULL);
  qm_free(&m);
  const double coll[] = {0, 0, 0.5, 0, 1, 0, 1, 1, 0, 1};
  m = qm_ok(5, coll, 0.1, 0, NULL);
  check_mesh(&m, 5, coll, 0.1, 0, NULL);
  qm_free(&m);
}
END_TEST

/* Units do not matter: a leaf a trillion times smaller or larger, or ten
 * million units from the origin, gets the same quality mesh; scaled by a
 * power of two, exactly the same mesh scaled. */
START_TEST(test_scale_and_offset)
{
  double bd[2 * LEAF_N], t[2 * LEAF_N];
  leaf(bd);
  const double h = 0.04;
  qm ref = qm_ok(LEAF_N, bd, h, 0, NULL);
  const double factors[] = {0x1p-40, 0x1p40, 1e-12, 1e12, 3.7};
  for (int f = 0; f < 5; f++) {
    double c = factors[f];
    for (int i = 0; i < 2 * LEAF_N; i++) t[i] = c * bd[i];
    qm m = qm_ok(LEAF_N, t, c * h, 0, NULL);
    check_mesh(&m, LEAF_N, t, c * h, 0, NULL);
    if (f < 2) {
      ck_assert_int_eq(m.n, ref.n);
      ck_assert_int_eq(m.ntri, ref.ntri);
      ck_assert_mem_eq(m.tri, ref.tri, sizeof *m.tri * 3 * (size_t)m.ntri);
      ck_assert_mem_eq(m.onb, ref.onb, (size_t)m.n);
      for (frond_index k = 0; k < 2 * m.n; k++) REQUIRE(m.xy[k] == c * ref.xy[k]);
    } else {
      ck_assert_msg(fabs((double)(m.n - ref.n)) <= 0.03 * (double)ref.n, "%lld vs %lld nodes",
                    (long long)m.n, (long long)ref.n);
    }
    qm_free(&m);
  }
  const double offsets[] = {1e3, -1e5, 1e7};
  for (int f = 0; f < 3; f++) {
    for (int i = 0; i < LEAF_N; i++) {
      t[2 * i] = bd[2 * i] + offsets[f];
      t[2 * i + 1] = bd[2 * i + 1] - 0.5 * offsets[f];
    }
    const double guide[] = {offsets[f], -0.4 - 0.5 * offsets[f], offsets[f],
                            0.4 - 0.5 * offsets[f]};
    qm m = qm_ok(LEAF_N, t, h, 2, guide);
    check_mesh(&m, LEAF_N, t, h, 2, guide);
    ck_assert_msg(fabs((double)(m.n - ref.n)) <= 0.05 * (double)ref.n, "%lld vs %lld nodes",
                  (long long)m.n, (long long)ref.n);
    qm_free(&m);
  }
  qm_free(&ref);
}
END_TEST

/* Valid but nasty input: an edge 1e-13 long, a notch whose tip nearly
 * touches the opposite side, a guide ending next to the boundary.  The mesh
 * cannot be pretty there, but it must be a correct tiling. */
START_TEST(test_nasty_geometry)
{
  const double tiny[] = {0, 0, 1, 0, 1, 1e-13, 1, 1, 0, 1};
  qm m = qm_ok(5, tiny, 0.1, 0, NULL);
  check_mesh_q(&m, 5, tiny, 0.1, 0, NULL, 0);
  qm_free(&m);
  const double notch[] = {0, 0, 1, 0, 1, 1, 0.5, 1e-6, 0, 1};
  m = qm_ok(5, notch, 0.1, 0, NULL);
  check_mesh_q(&m, 5, notch, 0.1, 0, NULL, 0);
  qm_free(&m);
  const double guide[] = {0.5, 1e-6, 0.5, 0.5};
  m = qm_ok(4, square, 0.1, 2, guide);
  check_mesh_q(&m, 4, square, 0.1, 2, guide, 0);
  qm_free(&m);
  /* h far larger than the polygon: the vertices and little else */
  m = qm_ok(4, square, 1e6, 0, NULL);
  check_mesh_q(&m, 4, square, 1e6, 0, NULL, 0);
  ck_assert_int_le(m.n, 5);
  qm_free(&m);
}
END_TEST

/* tri and ntri may be NULL; the nodes are the same. */
START_TEST(test_no_triangles)
{
  qm a = qm_ok(6, lshape, 0.1, 0, NULL);
  frond_index n = 0, nt = -1;
  double *xy = NULL;
  unsigned char *onb = NULL;
  frond_status st = frond_qmesh_polygon(6, lshape, 0.1, 0, NULL, &n, &xy, &onb, &nt, NULL, NULL);
  ck_assert_int_eq(st, FROND_OK);
  ck_assert_int_eq(n, a.n);
  ck_assert_int_eq(nt, a.ntri);
  ck_assert_mem_eq(xy, a.xy, sizeof *xy * 2 * (size_t)n);
  ck_assert_mem_eq(onb, a.onb, (size_t)n);
  free(xy);
  free(onb);
  st = frond_qmesh_polygon(6, lshape, 0.1, 0, NULL, &n, &xy, &onb, NULL, NULL, NULL);
  ck_assert_int_eq(st, FROND_OK);
  ck_assert_int_eq(n, a.n);
  free(xy);
  free(onb);
  qm_free(&a);
}
END_TEST

/* ---- errors ------------------------------------------------------------------------- */

static void expect_error(frond_status want, frond_index nb, const double *bd, double h,
                         frond_index ng, const double *gd, const char *what)
{
  qm m;
  frond_error err;
  frond_status st = qm_run(&m, nb, bd, h, ng, gd, &err);
  ck_assert_msg(st == want, "%s: got %d (%s), want %d", what, st, err.message, want);
  ck_assert_int_eq(err.code, want);
  ck_assert_msg(strlen(err.message) > 0, "%s: empty message", what);
  ck_assert_ptr_null(m.xy);
  ck_assert_ptr_null(m.onb);
  ck_assert_ptr_null(m.tri);
  ck_assert_int_eq(m.n, 0);
  ck_assert_int_eq(m.ntri, 0);
}

START_TEST(test_errors)
{
  expect_error(FROND_ERR_INVALID, 2, square, 0.1, 0, NULL, "two vertices");
  expect_error(FROND_ERR_INVALID, 0, square, 0.1, 0, NULL, "no vertices");
  expect_error(FROND_ERR_INVALID, 4, NULL, 0.1, 0, NULL, "NULL boundary");
  double nan_sq[8];
  memcpy(nan_sq, square, sizeof nan_sq);
  nan_sq[5] = NAN;
  expect_error(FROND_ERR_INVALID, 4, nan_sq, 0.1, 0, NULL, "NaN vertex");
  nan_sq[5] = INFINITY;
  expect_error(FROND_ERR_INVALID, 4, nan_sq, 0.1, 0, NULL, "infinite vertex");
  expect_error(FROND_ERR_INVALID, 4, square, 0, 0, NULL, "h = 0");
  expect_error(FROND_ERR_INVALID, 4, square, -0.1, 0, NULL, "h < 0");
  expect_error(FROND_ERR_INVALID, 4, square, NAN, 0, NULL, "h NaN");
  expect_error(FROND_ERR_INVALID, 4, square, INFINITY, 0, NULL, "h infinite");
  const double bowtie[] = {0, 0, 1, 1, 1, 0, 0, 1};
  expect_error(FROND_ERR_INVALID, 4, bowtie, 0.1, 0, NULL, "bowtie");
  /* a figure eight touching itself at one vertex */
  const double eight[] = {0, 0, 1, 0, 1, 1, 2, 1, 2, 2, 1, 2, 1, 1, 0, 1};
  expect_error(FROND_ERR_INVALID, 8, eight, 0.1, 0, NULL, "touching at a vertex");
  /* a vertex on a non-adjacent edge */
  const double tee[] = {0, 0, 2, 0, 2, 1, 1, 0, 0, 1};
  expect_error(FROND_ERR_INVALID, 5, tee, 0.1, 0, NULL, "vertex on an edge");
  /* a spike folding back along its own edge */
  const double spike[] = {0, 0, 2, 0, 1, 0, 1, 1};
  expect_error(FROND_ERR_INVALID, 4, spike, 0.1, 0, NULL, "fold back");
  const double closed[] = {0, 0, 1, 0, 1, 1, 0, 1, 0, 0};
  expect_error(FROND_ERR_INVALID, 5, closed, 0.1, 0, NULL, "first vertex repeated");
  const double flat[] = {0, 0, 1, 0, 2, 0};
  expect_error(FROND_ERR_INVALID, 3, flat, 0.1, 0, NULL, "collinear triangle");

  /* guides */
  const double outside[] = {2, 2, 3, 3};
  expect_error(FROND_ERR_INVALID, 4, square, 0.1, 2, outside, "guide outside");
  const double crossing[] = {0.5, 0.5, 1.5, 0.5};
  expect_error(FROND_ERR_INVALID, 4, square, 0.1, 2, crossing, "guide crossing the boundary");
  const double through[] = {-0.5, 0.5, 1.5, 0.5};
  expect_error(FROND_ERR_INVALID, 4, square, 0.1, 2, through, "guide through the polygon");
  const double touching[] = {0.5, 0.5, 1, 0.5};
  expect_error(FROND_ERR_INVALID, 4, square, 0.1, 2, touching, "guide ending on the boundary");
  const double corner[] = {0.5, 0.5, 0.5, 1.5, 1.5, 0.5};
  expect_error(FROND_ERR_INVALID, 6, lshape, 0.1, 3, corner, "guide through a reflex corner");
  const double cutting[] = {0.5, 1.5, 1.5, 0.5};
  expect_error(FROND_ERR_INVALID, 6, lshape, 0.1, 2, cutting, "guide outside between inside ends");
  const double self[] = {0.2, 0.2, 0.8, 0.8, 0.8, 0.2, 0.2, 0.8};
  expect_error(FROND_ERR_INVALID, 4, square, 0.1, 4, self, "guide crossing itself");
  const double gdup[] = {0.2, 0.2, 0.2, 0.2};
  expect_error(FROND_ERR_INVALID, 4, square, 0.1, 2, gdup, "guide of one point");
  const double one[] = {0.5, 0.5};
  expect_error(FROND_ERR_INVALID, 4, square, 0.1, 1, one, "one guide vertex");
  expect_error(FROND_ERR_INVALID, 4, square, 0.1, 2, NULL, "NULL guide");
  expect_error(FROND_ERR_INVALID, 4, square, 0.1, -1, NULL, "negative guide count");
  const double gnan[] = {0.5, 0.5, NAN, 0.6};
  expect_error(FROND_ERR_INVALID, 4, square, 0.1, 2, gnan, "NaN guide");

  /* absurdly small h */
  expect_error(FROND_ERR_RANGE, 4, square, 1e-6, 0, NULL, "h = 1e-6");
  expect_error(FROND_ERR_RANGE, 4, square, 1e-300, 0, NULL, "h = 1e-300");

  /* NULL outputs */
  frond_index n;
  double *xy;
  unsigned char *onb;
  frond_error err;
  ck_assert_int_eq(frond_qmesh_polygon(4, square, 0.1, 0, NULL, NULL, &xy, &onb, NULL, NULL, &err),
                   FROND_ERR_INVALID);
  ck_assert_int_eq(frond_qmesh_polygon(4, square, 0.1, 0, NULL, &n, NULL, &onb, NULL, NULL, &err),
                   FROND_ERR_INVALID);
  ck_assert_int_eq(frond_qmesh_polygon(4, square, 0.1, 0, NULL, &n, &xy, NULL, NULL, NULL, &err),
                   FROND_ERR_INVALID);
  /* err may be NULL */
  ck_assert_int_eq(frond_qmesh_polygon(4, bowtie, 0.1, 0, NULL, &n, &xy, &onb, NULL, NULL, NULL),
                   FROND_ERR_INVALID);
}
END_TEST

/* A failure leaves Gmsh usable: the next call works. */
START_TEST(test_recovers_after_error)
{
  const double bowtie[] = {0, 0, 1, 1, 1, 0, 0, 1};
  expect_error(FROND_ERR_INVALID, 4, bowtie, 0.1, 0, NULL, "bowtie");
  qm m = qm_ok(4, square, 0.1, 0, NULL);
  check_mesh(&m, 4, square, 0.1, 0, NULL);
  qm_free(&m);
}
END_TEST

/* ---- process state and threads ------------------------------------------------------- */

/* What the caller's process looks like, as far as Gmsh would change it. */
typedef struct proc_state {
  char numeric[256];
  char path[8192], py[8192];
  int had_path, had_py, omp;
  struct rlimit stack;
} proc_state;

static void proc_state_get(proc_state *p)
{
  memset(p, 0, sizeof *p);
  snprintf(p->numeric, sizeof p->numeric, "%s", setlocale(LC_NUMERIC, NULL));
  const char *e = getenv("PATH");
  p->had_path = e != NULL;
  snprintf(p->path, sizeof p->path, "%s", e ? e : "");
  e = getenv("PYTHONPATH");
  p->had_py = e != NULL;
  snprintf(p->py, sizeof p->py, "%s", e ? e : "");
  getrlimit(RLIMIT_STACK, &p->stack);
#ifdef _OPENMP
  p->omp = omp_get_max_threads();
#endif
}

static int proc_state_same(const proc_state *a, const proc_state *b)
{
  return !strcmp(a->numeric, b->numeric) && a->had_path == b->had_path &&
         !strcmp(a->path, b->path) && a->had_py == b->had_py && !strcmp(a->py, b->py) &&
         a->stack.rlim_cur == b->stack.rlim_cur && a->stack.rlim_max == b->stack.rlim_max;
}

typedef struct watch {
  const proc_state *ref;
  volatile int stop;
  int changed, looks;
} watch;

/* Another thread of the caller's, looking at the process while meshes run. */
static void *watcher(void *arg)
{
  watch *w = arg;
  while (!w->stop) {
    proc_state now;
    proc_state_get(&now);
    w->looks++;
    if (!proc_state_same(&now, w->ref)) w->changed++;
  }
  return NULL;
}

/* Gmsh changes the stack limit, LC_NUMERIC, PATH and PYTHONPATH and the
 * calling thread's OpenMP thread count; it runs in a child process, so the
 * caller's process never sees any of it: not after a mesh, and not during
 * one, from another thread.  Signal dispositions are left alone too. */
START_TEST(test_process_state_kept)
{
  setlocale(LC_NUMERIC, "C.UTF-8"); /* may fail: then "C" is checked */
  setenv("PYTHONPATH", "/frond/test/canary", 1);
  struct rlimit low;
  ck_assert_int_eq(getrlimit(RLIMIT_STACK, &low), 0);
  if (low.rlim_cur == RLIM_INFINITY || low.rlim_cur > (rlim_t)4 << 20) {
    low.rlim_cur = (rlim_t)4 << 20; /* below what Gmsh asks for */
    setrlimit(RLIMIT_STACK, &low);
  }
#ifdef _OPENMP
  omp_set_num_threads(3);
#endif
  proc_state before, after;
  proc_state_get(&before);
  struct sigaction sig_before[32], sig_after;
  for (int k = 1; k < 32; k++) sigaction(k, NULL, &sig_before[k]);

  watch w = {&before, 0, 0, 0};
  pthread_t th;
  ck_assert_int_eq(pthread_create(&th, NULL, watcher, &w), 0);
  for (int r = 0; r < 3; r++) {
    qm m = qm_ok(6, lshape, 0.1, 0, NULL);
    qm_free(&m);
  }
  w.stop = 1;
  pthread_join(th, NULL);
  ck_assert_msg(w.looks > 0 && w.changed == 0,
                "another thread saw the process change %d times in %d looks", w.changed, w.looks);

  for (int k = 1; k < 32; k++) {
    sigaction(k, NULL, &sig_after);
    ck_assert_msg(sig_after.sa_handler == sig_before[k].sa_handler &&
                      sig_after.sa_flags == sig_before[k].sa_flags,
                  "signal %d's disposition changed", k);
  }
  proc_state_get(&after);
  ck_assert(proc_state_same(&before, &after));
#ifdef _OPENMP
  ck_assert_int_eq(omp_get_max_threads(), 3);
#endif
}
END_TEST

/* Gmsh is never loaded into the caller's process. */
START_TEST(test_gmsh_not_loaded)
{
  qm m = qm_ok(6, lshape, 0.1, 0, NULL);
  qm_free(&m);
  FILE *f = fopen("/proc/self/maps", "r");
  if (!f) return; /* not Linux */
  char line[4096];
  int found = 0;
  while (fgets(line, sizeof line, f))
    if (strstr(line, "libgmsh")) found = 1;
  fclose(f);
  ck_assert_msg(!found, "libgmsh is mapped into the process");
}
END_TEST

/* Mesh the square with FROND_QMESH=helper and expect the status want, with
 * a message containing text. */
static void expect_helper_error(const char *helper, frond_index nb, const double *bd,
                                frond_status want, const char *text)
{
  const char *old = getenv("FROND_QMESH");
  char keep[4096];
  snprintf(keep, sizeof keep, "%s", old ? old : "");
  setenv("FROND_QMESH", helper, 1);
  qm m;
  frond_error err;
  frond_status st = qm_run(&m, nb, bd, 0.1, 0, NULL, &err);
  if (old)
    setenv("FROND_QMESH", keep, 1);
  else
    unsetenv("FROND_QMESH");
  ck_assert_msg(st == want, "helper %s: status %d, want %d (%s)", helper, st, want, err.message);
  ck_assert_msg(strstr(err.message, text), "helper %s: message '%s' lacks '%s'", helper,
                err.message, text);
  ck_assert_ptr_null(m.xy);
  ck_assert_ptr_null(m.tri);
}

/* A helper that is missing, fails, dies, or speaks something else is an
 * error with a message, never a crash or a hang of the caller; one that
 * quits without reading a long request is no SIGPIPE in the caller (whose
 * SIGPIPE is at its default, fatal action here). */
START_TEST(test_helper_failures)
{
  signal(SIGPIPE, SIG_DFL);
  expect_helper_error("/nonexistent/frond-qmesh", 4, square, FROND_ERR_UNSUPPORTED,
                      "FROND_QMESH=/nonexistent/frond-qmesh");
  expect_helper_error("/bin/false", 4, square, FROND_ERR_INVALID, "exited with status 1");
  expect_helper_error("/bin/cat", 4, square, FROND_ERR_INVALID, "another protocol");
  char script[] = "/tmp/frond-qmesh-test-XXXXXX";
  int fd = mkstemp(script);
  ck_assert_int_ge(fd, 0);
  const char body[] = "#!/bin/sh\nkill -SEGV $$\n";
  ck_assert_int_eq(write(fd, body, sizeof body - 1), (int)(sizeof body - 1));
  close(fd);
  chmod(script, 0700);
  expect_helper_error(script, 4, square, FROND_ERR_INVALID, "killed by signal 11");
  unlink(script);
  enum { NBIG = 200000 }; /* a 3.2 MB request: more than a socket buffer */
  double *circle = malloc(2 * NBIG * sizeof *circle);
  ck_assert_ptr_nonnull(circle);
  for (int i = 0; i < NBIG; i++) {
    circle[2 * i] = cos(2 * M_PI * i / NBIG);
    circle[2 * i + 1] = sin(2 * M_PI * i / NBIG);
  }
  expect_helper_error("/bin/true", NBIG, circle, FROND_ERR_INVALID, "exited with status 0");
  free(circle);
  /* and the real helper works again */
  qm m = qm_ok(4, square, 0.1, 0, NULL);
  check_mesh(&m, 4, square, 0.1, 0, NULL);
  qm_free(&m);
}
END_TEST

/* The library never prints: not on success, not on errors, not for the
 * sizes that make Gmsh ask "do you really want to continue?". */
START_TEST(test_silent)
{
  fflush(stdout);
  fflush(stderr);
  FILE *cap = tmpfile();
  ck_assert_ptr_nonnull(cap);
  int out = dup(1), errfd = dup(2);
  dup2(fileno(cap), 1);
  dup2(fileno(cap), 2);
  double bd[2 * LEAF_N], t[2 * LEAF_N];
  leaf(bd);
  for (int i = 0; i < 2 * LEAF_N; i++) t[i] = 1e-12 * bd[i];
  const double bowtie[] = {0, 0, 1, 1, 1, 0, 0, 1}, tiny[] = {0, 0, 1, 0, 1, 1e-13, 1, 1, 0, 1};
  qm m;
  frond_error err;
  frond_status s1 = qm_run(&m, LEAF_N, bd, 0.04, 0, NULL, &err);
  qm_free(&m);
  frond_status s2 = qm_run(&m, LEAF_N, t, 0.04e-12, 0, NULL, &err);
  qm_free(&m);
  frond_status s3 = qm_run(&m, 4, bowtie, 0.1, 0, NULL, &err);
  frond_status s4 = qm_run(&m, 5, tiny, 0.1, 0, NULL, &err);
  qm_free(&m);
  frond_status s5 = qm_run(&m, 4, square, 1e-7, 0, NULL, &err);
  ck_assert_int_eq(write(2, "x", 1), 1); /* proof that the capture works */
  fflush(stdout);
  fflush(stderr);
  dup2(out, 1);
  dup2(errfd, 2);
  close(out);
  close(errfd);
  fseek(cap, 0, SEEK_END);
  long size = ftell(cap);
  char text[200] = "";
  rewind(cap);
  size_t got = fread(text, 1, sizeof text - 1, cap);
  text[got] = 0;
  fclose(cap);
  ck_assert_int_eq(s1, FROND_OK);
  ck_assert_int_eq(s2, FROND_OK);
  ck_assert_int_eq(s3, FROND_ERR_INVALID);
  ck_assert_int_eq(s4, FROND_OK);
  ck_assert_int_eq(s5, FROND_ERR_RANGE);
  ck_assert_msg(size == 1 && text[0] == 'x', "the library printed %ld bytes: '%s'", size - 1, text);
}
END_TEST

typedef struct job {
  const double *bd, *gd;
  frond_index nb, ng;
  double h;
  int rounds;
  frond_status st;
  qm m;
} job;

static void *run_job(void *arg)
{
  job *j = arg;
  for (int r = 0; r < j->rounds; r++) {
    qm m;
    frond_error err;
    j->st = qm_run(&m, j->nb, j->bd, j->h, j->ng, j->gd, &err);
    if (j->st != FROND_OK) return NULL;
    if (r == 0) {
      j->m = m;
    } else {
      int same = m.n == j->m.n && m.ntri == j->m.ntri &&
                 !memcmp(m.xy, j->m.xy, sizeof *m.xy * 2 * (size_t)m.n) &&
                 !memcmp(m.tri, j->m.tri, sizeof *m.tri * 3 * (size_t)m.ntri);
      qm_free(&m);
      if (!same) {
        j->st = FROND_ERR_STATE; /* a repeat differed */
        return NULL;
      }
    }
  }
  return NULL;
}

/* Concurrent callers mesh at once, each in a process of its own, and get
 * what a lone caller gets, bit for bit. */
START_TEST(test_threads)
{
  double bd[2 * LEAF_N];
  leaf(bd);
  const double guide[] = {0, -0.4, 0, 0, 0, 0.4};
  qm ref_leaf = qm_ok(LEAF_N, bd, 0.04, 3, guide);
  qm ref_l = qm_ok(6, lshape, 0.05, 0, NULL);
  enum { NT = 4 };
  job jobs[NT];
  pthread_t th[NT];
  for (int t = 0; t < NT; t++) {
    memset(&jobs[t], 0, sizeof jobs[t]);
    jobs[t].rounds = 5;
    if (t % 2 == 0) {
      jobs[t].bd = bd;
      jobs[t].nb = LEAF_N;
      jobs[t].h = 0.04;
      jobs[t].gd = guide;
      jobs[t].ng = 3;
    } else {
      jobs[t].bd = lshape;
      jobs[t].nb = 6;
      jobs[t].h = 0.05;
    }
    ck_assert_int_eq(pthread_create(&th[t], NULL, run_job, &jobs[t]), 0);
  }
  for (int t = 0; t < NT; t++) ck_assert_int_eq(pthread_join(th[t], NULL), 0);
  for (int t = 0; t < NT; t++) {
    ck_assert_msg(jobs[t].st == FROND_OK, "thread %d: status %d", t, jobs[t].st);
    same_mesh(&jobs[t].m, t % 2 == 0 ? &ref_leaf : &ref_l);
    qm_free(&jobs[t].m);
  }
  qm_free(&ref_leaf);
  qm_free(&ref_l);
}
END_TEST

int main(void)
{
  if (!frond_qmesh_available()) {
    qm m;
    frond_error err;
    frond_status st = qm_run(&m, 4, square, 0.1, 0, NULL, &err);
    if (st != FROND_ERR_UNSUPPORTED) {
      fprintf(stderr, "qmesh: no Gmsh, but status %d (%s)\n", st, err.message);
      return 1;
    }
    fprintf(stderr, "qmesh: frond built without Gmsh; skipping\n");
    return TEST_SKIP;
  }
  Suite *s = suite_create("qmesh");
  TCase *tc = tcase_create("meshes");
  tcase_set_timeout(tc, 120);
  tcase_add_test(tc, test_square);
  tcase_add_test(tc, test_lshape);
  tcase_add_test(tc, test_leaf);
  tcase_add_test(tc, test_orientation);
  tcase_add_test(tc, test_guide);
  tcase_add_test(tc, test_small_polygons);
  tcase_add_test(tc, test_no_triangles);
  tcase_add_test(tc, test_scale_and_offset);
  tcase_add_test(tc, test_nasty_geometry);
  suite_add_tcase(s, tc);

  tc = tcase_create("errors");
  tcase_set_timeout(tc, 60);
  tcase_add_test(tc, test_errors);
  tcase_add_test(tc, test_recovers_after_error);
  suite_add_tcase(s, tc);

  tc = tcase_create("process");
  tcase_set_timeout(tc, 120);
  tcase_add_test(tc, test_process_state_kept);
  tcase_add_test(tc, test_gmsh_not_loaded);
  tcase_add_test(tc, test_helper_failures);
  tcase_add_test(tc, test_silent);
  tcase_add_test(tc, test_threads);
  suite_add_tcase(s, tc);
  return test_run_suite(s);
}
