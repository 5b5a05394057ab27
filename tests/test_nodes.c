/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Domains and node generation for PDEs (frond/nodes.h): the domains' geometry and refusals,
 * the generated sets' counts, spacings, boundary nodes and normals, determinism (also across
 * thread counts) and invariance to scale and shift, the mesh ratio against lattices and brute
 * force, and the mesh ratio the relaxation reaches. */
#include <math.h>
#ifdef _OPENMP
#include <omp.h>
#endif
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#define PI 3.14159265358979323846

/* ---- domains used throughout ------------------------------------------------------- */

static const double L_SHAPE[12] = {0, 0, 2, 0, 2, 1, 1, 1, 1, 2, 0, 2};

/* A leaf-like outline of 2 nv vertices: two serrated arcs from the base (0, 0) to the tip
 * (1, 0), so that base and tip are corners and the margin turns only a little per vertex.
 * scale and shift map it; caller frees. */
static double *leaf_outline(int nv, double scale, double sx, double sy)
{
  double *v = malloc(sizeof *v * 4 * (size_t)nv);
  ck_assert_ptr_nonnull(v);
  for (int k = 0; k < nv; k++) {
    double s = (double)k / nv;
    double y = 0.35 * sin(PI * s) * (1 - 0.3 * s) + 0.008 * sin(40 * PI * s) * sin(PI * s);
    v[2 * k] = s * scale + sx;
    v[2 * k + 1] = y * scale + sy;
    double s2 = 1 - s, y2 = -0.3 * sin(PI * s2) * (1 - 0.2 * s2);
    v[2 * (nv + k)] = s2 * scale + sx;
    v[2 * (nv + k) + 1] = y2 * scale + sy;
  }
  return v;
}

static frond_domain *make_square(void)
{
  frond_domain *d = NULL;
  frond_error err;
  ck_assert_int_eq(frond_domain_square(&d, 0, 0, 1, &err), FROND_OK);
  return d;
}

static frond_domain *make_disk(void)
{
  frond_domain *d = NULL;
  frond_error err;
  ck_assert_int_eq(frond_domain_disk(&d, 0.5, -0.25, 1, &err), FROND_OK);
  return d;
}

static frond_domain *make_polygon(frond_index nv, const double *xy)
{
  frond_domain *d = NULL;
  frond_error err;
  frond_status st = frond_domain_polygon(&d, nv, xy, &err);
  ck_assert_msg(st == FROND_OK, "polygon: %s", err.message);
  return d;
}

/* A circle sampled by a polygon of nv vertices (no corners: one closed stretch); caller
 * frees. */
static double *circle_polygon(int nv)
{
  double *v = malloc(sizeof *v * 2 * (size_t)nv);
  ck_assert_ptr_nonnull(v);
  for (int k = 0; k < nv; k++) {
    v[2 * k] = 0.7 * cos(2 * PI * k / nv);
    v[2 * k + 1] = 0.7 * sin(2 * PI * k / nv);
  }
  return v;
}

/* The domains of the property tests, by number, and their outlines (polygons only; caller
 * frees). */
#define NDOMAINS 5
static const char *domain_name[NDOMAINS] = {"square", "disk", "L-shape", "leaf", "500-gon"};
static double *domain_outline(int k, frond_index *nv)
{
  double *v = NULL;
  if (k == 2) {
    v = malloc(sizeof L_SHAPE);
    ck_assert_ptr_nonnull(v);
    memcpy(v, L_SHAPE, sizeof L_SHAPE);
    *nv = 6;
  } else if (k == 3) {
    v = leaf_outline(1000, 1, 0, 0);
    *nv = 2000;
  } else if (k == 4) {
    v = circle_polygon(500);
    *nv = 500;
  }
  return v;
}

static frond_domain *make_domain(int k)
{
  if (k == 0) return make_square();
  if (k == 1) return make_disk();
  frond_index nv;
  double *v = domain_outline(k, &nv);
  frond_domain *d = make_polygon(nv, v);
  free(v);
  return d;
}

static frond_nodes generate_any(const frond_domain *d, frond_index n, uint64_t seed)
{
  frond_nodes nodes;
  frond_error err;
  frond_status st = frond_nodes_generate(d, n, seed, &nodes, &err);
  ck_assert_msg(st == FROND_OK, "generate: %s", err.message);
  ck_assert_int_gt(nodes.nb, 0);
  ck_assert(nodes.h > 0);
  return nodes;
}

/* The front alone (no relaxation). */
static frond_nodes generate_front(const frond_domain *d, frond_index n, uint64_t seed)
{
  frond_nodes nodes;
  frond_error err;
  frond_nodes_options o = {0};
  frond_status st = frond_nodes_generate_opts(d, n, seed, &o, &nodes, &err);
  ck_assert_msg(st == FROND_OK, "generate: %s", err.message);
  ck_assert_int_gt(nodes.n, nodes.nb);
  return nodes;
}

/* A set with interior nodes. */
static frond_nodes generate(const frond_domain *d, frond_index n, uint64_t seed)
{
  frond_nodes nodes = generate_any(d, n, seed);
  ck_assert_int_gt(nodes.n, nodes.nb);
  return nodes;
}

/* ---- domains ------------------------------------------------------------------------------ */

START_TEST(test_domain_measures)
{
  frond_domain *sq = NULL, *dk = NULL, *L = NULL;
  frond_error err;
  ck_assert_int_eq(frond_domain_square(&sq, -1, 2, 3, &err), FROND_OK);
  ck_assert_double_eq(frond_domain_area(sq), 9);
  ck_assert_double_eq(frond_domain_perimeter(sq), 12);
  ck_assert_int_eq(frond_domain_disk(&dk, 1, 1, 2, &err), FROND_OK);
  ck_assert_double_eq_tol(frond_domain_area(dk), 4 * PI, 1e-14);
  ck_assert_double_eq_tol(frond_domain_perimeter(dk), 4 * PI, 1e-14);
  L = make_polygon(6, L_SHAPE);
  ck_assert_double_eq_tol(frond_domain_area(L), 3, 1e-15);
  ck_assert_double_eq_tol(frond_domain_perimeter(L), 8, 1e-15);
  ck_assert(isnan(frond_domain_area(NULL)));
  ck_assert(isnan(frond_domain_perimeter(NULL)));

  /* closed domains: boundary points are inside, exactly */
  ck_assert(frond_domain_contains(sq, -1, 2));
  ck_assert(frond_domain_contains(sq, 2, 5));
  ck_assert(frond_domain_contains(sq, 0.5, 5));
  ck_assert(!frond_domain_contains(sq, nextafter(2, 3), 3));
  ck_assert(!frond_domain_contains(sq, NAN, 3));
  ck_assert(frond_domain_contains(dk, 3, 1));
  ck_assert(frond_domain_contains(dk, 1, -1));
  ck_assert(!frond_domain_contains(dk, 3.000001, 1));
  ck_assert(!frond_domain_contains(dk, INFINITY, 1));
  ck_assert(frond_domain_contains(L, 1, 1));     /* the reflex corner */
  ck_assert(frond_domain_contains(L, 1.5, 1));   /* on an edge */
  ck_assert(frond_domain_contains(L, 1, 1.5));   /* on an edge */
  ck_assert(frond_domain_contains(L, 0, 2));     /* a corner */
  ck_assert(frond_domain_contains(L, 0.5, 1.5));
  ck_assert(!frond_domain_contains(L, 1.5, 1.5)); /* the notch */
  ck_assert(!frond_domain_contains(L, nextafter(1, 2), nextafter(1, 2)));
  ck_assert(!frond_domain_contains(L, -1e-300, 0.5));
  ck_assert(!frond_domain_contains(L, 0.5, nextafter(2, 3)));
  ck_assert(!frond_domain_contains(NULL, 0, 0));
  frond_domain_destroy(&sq);
  frond_domain_destroy(&dk);
  frond_domain_destroy(&L);
  ck_assert_ptr_null(sq);
  frond_domain_destroy(NULL);
  frond_domain_destroy(&sq);
}
END_TEST

/* An independent even-odd test (no boundary cases: points are random). */
static int brute_inside(frond_index nv, const double *v, double x, double y)
{
  int in = 0;
  for (frond_index i = 0, j = nv - 1; i < nv; j = i++) {
    double xi = v[2 * i], yi = v[2 * i + 1], xj = v[2 * j], yj = v[2 * j + 1];
    if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) in = !in;
  }
  return in;
}

START_TEST(test_polygon_contains_matches_brute_force)
{
  double *v = leaf_outline(1000, 1, 0, 0);
  frond_domain *d = make_polygon(2000, v);
  /* the same outline clockwise */
  double *w = malloc(sizeof *w * 4000);
  ck_assert_ptr_nonnull(w);
  for (int k = 0; k < 2000; k++) {
    w[2 * k] = v[2 * (1999 - k)];
    w[2 * k + 1] = v[2 * (1999 - k) + 1];
  }
  frond_domain *dc = make_polygon(2000, w);
  ck_assert_double_eq_tol(frond_domain_area(d), frond_domain_area(dc), 1e-15);
  unsigned long long state = 7;
  int inside = 0;
  for (int k = 0; k < 200000; k++) {
    double x = -0.1 + 1.2 * test_uniform(&state), y = -0.45 + 0.9 * test_uniform(&state);
    int b = brute_inside(2000, v, x, y);
    REQUIRE_EQ(frond_domain_contains(d, x, y), b);
    REQUIRE_EQ(frond_domain_contains(dc, x, y), b);
    inside += b;
  }
  ck_assert_int_gt(inside, 50000);
  frond_domain_destroy(&d);
  frond_domain_destroy(&dc);
  free(v);
  free(w);
}
END_TEST

/* A polygon that must be refused with FROND_ERR_INVALID and a message holding needle. */
static void expect_refused(const char *what, frond_index nv, const double *xy,
                           const char *needle)
{
  frond_domain *d = (frond_domain *)(void *)&nv;
  frond_error err;
  frond_status st = frond_domain_polygon(&d, nv, xy, &err);
  ck_assert_msg(st == FROND_ERR_INVALID, "%s: status %d (%s)", what, (int)st, err.message);
  ck_assert_ptr_null(d);
  ck_assert_int_eq(err.code, FROND_ERR_INVALID);
  ck_assert_msg(strstr(err.message, needle) != NULL, "%s: message '%s' lacks '%s'", what,
                err.message, needle);
}

START_TEST(test_polygon_refusals)
{
  const double bowtie[8] = {0, 0, 1, 1, 1, 0, 0, 1};
  expect_refused("bowtie", 4, bowtie, "polygon is not simple: edges 0 (vertices 0-1) and 2 "
                                      "(vertices 2-3) cross");
  const double repeated[12] = {0, 0, 2, 0, 1, 1, 2, 2, 0, 2, 1, 1};
  expect_refused("repeated vertex", 6, repeated, "vertices 2 and 5 coincide");
  const double line[6] = {0, 0, 1, 0, 3, 0};
  expect_refused("zero area", 3, line, "zero area");
  const double consecutive[8] = {0, 0, 1, 0, 1, 0, 0, 1};
  expect_refused("zero-length edge", 4, consecutive, "vertices 1 and 2 coincide");
  /* vertex 4 pokes down onto edge 0 */
  const double touch[14] = {0, 0, 4, 0, 4, 4, 3, 4, 2, 0, 1, 4, 0, 4};
  expect_refused("vertex on an edge", 7, touch, "edges 0 (vertices 0-1) and ");
  expect_refused("vertex on an edge", 7, touch, "touch");
  /* a spike up the right side that folds back: its tip's next vertex lies on it */
  const double spike[10] = {0, 0, 2, 0, 2, 2, 2, 3, 2, 2.5};
  expect_refused("spike folding back", 5, spike, "not simple");
  const double overlap[12] = {0, 0, 3, 0, 3, 1, 2, 0, 1, 0, 0, 1};
  expect_refused("collinear edges", 6, overlap, "not simple");
  const double two[4] = {0, 0, 1, 0};
  expect_refused("two vertices", 2, two, "at least 3 vertices");
  const double inf[6] = {0, 0, 1, INFINITY, 0, 1};
  expect_refused("infinite", 3, inf, "vertex 1");
  const double huge[6] = {0, 0, 2e300, 0, 0, 1};
  expect_refused("beyond 1e300", 3, huge, "vertex 1");
  frond_error err;
  ck_assert_int_eq(frond_domain_polygon(NULL, 3, two, &err), FROND_ERR_INVALID);
  frond_domain *d = NULL;
  ck_assert_int_eq(frond_domain_polygon(&d, 3, NULL, &err), FROND_ERR_INVALID);

  /* a triangle, both orientations, and a polygon with a straight (180 degree) vertex */
  const double tri[6] = {0, 0, 1, 0, 0, 1}, tric[6] = {0, 0, 0, 1, 1, 0};
  const double straight[8] = {0, 0, 1, 0, 2, 0, 1, 1};
  frond_domain *a = make_polygon(3, tri), *b = make_polygon(3, tric);
  frond_domain *c = make_polygon(4, straight);
  ck_assert_double_eq(frond_domain_area(a), 0.5);
  ck_assert_double_eq(frond_domain_area(b), 0.5);
  ck_assert_double_eq(frond_domain_area(c), 1);
  frond_domain_destroy(&a);
  frond_domain_destroy(&b);
  frond_domain_destroy(&c);
}
END_TEST

START_TEST(test_square_disk_refusals)
{
  frond_domain *d = NULL;
  frond_error err;
  ck_assert_int_eq(frond_domain_square(&d, 0, 0, 0, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_domain_square(&d, 0, 0, -1, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_domain_square(&d, NAN, 0, 1, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_domain_square(&d, 0, 2e300, 1, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_domain_square(&d, 1, 0, 1e-20, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_domain_square(NULL, 0, 0, 1, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_domain_disk(&d, 0, 0, 0, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_domain_disk(&d, 0, INFINITY, 1, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_domain_disk(&d, 0, 0, NAN, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_domain_disk(NULL, 0, 0, 1, &err), FROND_ERR_INVALID);
  ck_assert_ptr_null(d);
  ck_assert(strlen(err.message) > 0);
}
END_TEST

/* Write text to a temporary file and read it as a polygon; the path stays in path. */
static frond_status read_polygon_text(char *path, size_t size, const char *text,
                                      frond_domain **d, frond_error *err)
{
  ck_assert_ptr_nonnull(test_write_temp(path, size, text, strlen(text)));
  frond_status st = frond_domain_read_polygon(d, path, err);
  remove(path);
  return st;
}

static void expect_read_error(const char *text, frond_status code, const char *after_path)
{
  char path[256], prefix[400];
  frond_domain *d = NULL;
  frond_error err;
  frond_status st = read_polygon_text(path, sizeof path, text, &d, &err);
  ck_assert_msg(st == code, "status %d, expected %d: %s", (int)st, (int)code, err.message);
  ck_assert_ptr_null(d);
  snprintf(prefix, sizeof prefix, "%s%s", path, after_path);
  ck_assert_msg(strncmp(err.message, prefix, strlen(prefix)) == 0,
                "message '%s' does not start with '%s'", err.message, prefix);
}

START_TEST(test_read_polygon)
{
  char path[256];
  frond_domain *d = NULL;
  frond_error err;
  /* a closed outline: the repeated last row is dropped; commas, comments, blank lines */
  const char *text = "# L-shape\n0 0\n2,0\n2\t1\n\n1 1\n1 2\n0 2\n0 0\n";
  frond_status st = read_polygon_text(path, sizeof path, text, &d, &err);
  ck_assert_msg(st == FROND_OK, "%s", err.message);
  ck_assert_double_eq_tol(frond_domain_area(d), 3, 1e-15);
  ck_assert_double_eq_tol(frond_domain_perimeter(d), 8, 1e-15);
  frond_domain_destroy(&d);

  expect_read_error("0 0\n1 0\nabc 1\n", FROND_ERR_PARSE, ":3: ");
  expect_read_error("0 0\n1 1\n1 0\n0 1\n", FROND_ERR_INVALID,
                    ": polygon is not simple: edges 0 (vertices 0-1) and 2 (vertices 2-3) cross");
  expect_read_error("0 0\n1 0\n0 0\n", FROND_ERR_INVALID, ": polygon needs at least 3");
  expect_read_error("0 0 1\n1 0 1\n0 1 1\n", FROND_ERR_PARSE, ":1: ");
  expect_read_error("# nothing\n", FROND_ERR_PARSE, ":");

  st = frond_domain_read_polygon(&d, "/nonexistent/poly.txt", &err);
  ck_assert_int_eq(st, FROND_ERR_IO);
  ck_assert_ptr_null(d);
  ck_assert_msg(strncmp(err.message, "/nonexistent/poly.txt", 21) == 0, "%s", err.message);
  ck_assert_int_eq(frond_domain_read_polygon(&d, NULL, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_domain_read_polygon(NULL, "x", &err), FROND_ERR_INVALID);
}
END_TEST

/* ---- generated node sets ------------------------------------------------------------ */

START_TEST(test_counts_near_target)
{
  const frond_index targets[3] = {200, 2000, 20000};
  for (int k = 0; k < NDOMAINS; k++) {
    frond_domain *d = make_domain(k);
    for (int t = 0; t < 3; t++) {
      frond_nodes nodes = generate(d, targets[t], 1);
      double miss = fabs((double)(nodes.n - targets[t])) / (double)targets[t];
      ck_assert_msg(miss <= (targets[t] < 1000 ? 0.05 : 0.03), "%s, target %lld: %lld nodes",
                    domain_name[k], (long long)targets[t], (long long)nodes.n);
      frond_nodes_free(&nodes);
      ck_assert_ptr_null(nodes.xy);
      ck_assert_int_eq(nodes.n, 0);
    }
    frond_domain_destroy(&d);
  }
}
END_TEST

/* Smallest distances among interior nodes, between interior and boundary nodes, and between
 * consecutive boundary nodes of a set, brute force, in units of h. */
static void spacings(const frond_nodes *s, double *ii, double *ib, double *bb_next)
{
  *ii = *ib = *bb_next = INFINITY;
  for (frond_index i = 0; i < s->n; i++)
    for (frond_index j = i + 1; j < s->n; j++) {
      double dd = hypot(s->xy[2 * i] - s->xy[2 * j], s->xy[2 * i + 1] - s->xy[2 * j + 1]);
      if (i >= s->nb) *ii = fmin(*ii, dd);
      else if (j >= s->nb) *ib = fmin(*ib, dd);
    }
  for (frond_index i = 0; i < s->nb; i++) {
    frond_index j = (i + 1) % s->nb;
    double dd = hypot(s->xy[2 * i] - s->xy[2 * j], s->xy[2 * i + 1] - s->xy[2 * j + 1]);
    *bb_next = fmin(*bb_next, dd);
  }
  *ii /= s->h;
  *ib /= s->h;
  *bb_next /= s->h;
}

START_TEST(test_spacing_and_inside)
{
  for (int k = 0; k < NDOMAINS; k++) {
    frond_domain *d = make_domain(k);
    /* relaxed (the default): interior nodes kept at least 0.8 h from boundary nodes by
     * construction; their spacing is measured, not guaranteed (0.84 h and more in the
     * benchmarks), and checked here at a bound with some room */
    frond_nodes s = generate(d, 3000, 42);
    double ii, ib, bb;
    spacings(&s, &ii, &ib, &bb);
    ck_assert_msg(ii >= 0.8, "%s: interior spacing %g h", domain_name[k], ii);
    ck_assert_msg(ib >= 0.8 * (1 - 1e-12), "%s: interior-boundary spacing %.15g h",
                  domain_name[k], ib);
    ck_assert_msg(bb >= 0.75, "%s: boundary spacing %g h", domain_name[k], bb);
    for (frond_index i = 0; i < s.n; i++)
      ck_assert_msg(frond_domain_contains(d, s.xy[2 * i], s.xy[2 * i + 1]),
                    "%s: node %lld (%.17g, %.17g) outside", domain_name[k], (long long)i,
                    s.xy[2 * i], s.xy[2 * i + 1]);
    /* the front alone keeps h exactly (to rounding), from the same boundary */
    frond_nodes f = generate_front(d, 3000, 42);
    double fii, fib, fbb;
    spacings(&f, &fii, &fib, &fbb);
    ck_assert_msg(fii >= 1 - 1e-12, "%s: front's interior spacing %.15g h", domain_name[k], fii);
    ck_assert_msg(fib >= 1 - 1e-12, "%s: front's interior-boundary spacing %.15g h",
                  domain_name[k], fib);
    ck_assert_int_eq(f.n, s.n);
    ck_assert_int_eq(f.nb, s.nb);
    ck_assert(memcmp(f.xy, s.xy, sizeof *f.xy * 2 * (size_t)f.nb) == 0);
    ck_assert(memcmp(f.normal, s.normal, sizeof *f.normal * 2 * (size_t)f.nb) == 0);
    ck_assert(memcmp(f.part, s.part, sizeof *f.part * (size_t)f.nb) == 0);
    for (frond_index i = 0; i < f.n; i++)
      REQUIRE(frond_domain_contains(d, f.xy[2 * i], f.xy[2 * i + 1]));
    frond_nodes_free(&f);
    frond_nodes_free(&s);
    frond_domain_destroy(&d);
  }
}
END_TEST

/* Normals are unit and outward: node + eps n is outside, node - eps n inside. */
static void check_normals(const char *name, const frond_domain *d, const frond_nodes *s)
{
  double eps = 1e-6 * s->h;
  for (frond_index i = 0; i < s->nb; i++) {
    double x = s->xy[2 * i], y = s->xy[2 * i + 1], nx = s->normal[2 * i], ny = s->normal[2 * i + 1];
    ck_assert_msg(fabs(hypot(nx, ny) - 1) < 1e-14, "%s: normal %lld not unit", name, (long long)i);
    ck_assert_msg(!frond_domain_contains(d, x + eps * nx, y + eps * ny),
                  "%s: node %lld + eps normal is inside", name, (long long)i);
    ck_assert_msg(frond_domain_contains(d, x - eps * nx, y - eps * ny),
                  "%s: node %lld - eps normal is outside", name, (long long)i);
  }
}

START_TEST(test_normals_outward)
{
  for (int k = 0; k < NDOMAINS; k++) {
    frond_domain *d = make_domain(k);
    frond_nodes s = generate(d, 2000, 3);
    check_normals(domain_name[k], d, &s);
    frond_nodes_free(&s);
    frond_domain_destroy(&d);
  }
  /* a clockwise L-shape */
  double cw[12];
  for (int k = 0; k < 6; k++) {
    cw[2 * k] = L_SHAPE[2 * (5 - k)];
    cw[2 * k + 1] = L_SHAPE[2 * (5 - k) + 1];
  }
  frond_domain *d = make_polygon(6, cw);
  frond_nodes s = generate(d, 500, 3);
  check_normals("clockwise L", d, &s);
  frond_nodes_free(&s);
  frond_domain_destroy(&d);
}
END_TEST

START_TEST(test_square_boundary)
{
  frond_domain *d = NULL;
  frond_error err;
  ck_assert_int_eq(frond_domain_square(&d, 0.25, -1, 2, &err), FROND_OK);
  frond_nodes s = generate(d, 1000, 5);
  int corners = 0;
  const double r = sqrt(0.5);
  for (frond_index i = 0; i < s.nb; i++) {
    double x = s.xy[2 * i], y = s.xy[2 * i + 1], nx = s.normal[2 * i], ny = s.normal[2 * i + 1];
    int p = s.part[i];
    int left = x == 0.25, right = x == 2.25, bottom = y == -1, top = y == 1;
    ck_assert_msg(left || right || bottom || top, "node %lld not on a side", (long long)i);
    if ((left || right) && (bottom || top)) {
      corners++;
      ck_assert_int_eq(p, bottom ? 0 : 2);
      ck_assert_double_eq_tol(nx, left ? -r : r, 1e-15);
      ck_assert_double_eq_tol(ny, bottom ? -r : r, 1e-15);
    } else {
      ck_assert_int_eq(p, bottom ? 0 : right ? 1 : top ? 2 : 3);
      ck_assert_double_eq(nx, left ? -1 : right ? 1 : 0);
      ck_assert_double_eq(ny, bottom ? -1 : top ? 1 : 0);
    }
  }
  ck_assert_int_eq(corners, 4);
  /* evenly spaced: every side has the same count, about 2 / h of them */
  ck_assert_int_eq(s.nb % 4, 0);
  ck_assert(fabs((double)s.nb / 4 - 2 / s.h) <= 0.5 + 1e-9);
  frond_nodes_free(&s);
  frond_domain_destroy(&d);
}
END_TEST

/* Distance from (x, y) to the segment a-b. */
static double segment_distance(const double *a, const double *b, double x, double y)
{
  double ux = b[0] - a[0], uy = b[1] - a[1];
  double t = ((x - a[0]) * ux + (y - a[1]) * uy) / (ux * ux + uy * uy);
  t = fmin(1, fmax(0, t));
  return hypot(a[0] + t * ux - x, a[1] + t * uy - y);
}

START_TEST(test_polygon_boundary)
{
  for (int k = 2; k < NDOMAINS; k++) {
    frond_domain *d = make_domain(k);
    frond_index nv;
    double *vx = domain_outline(k, &nv);
    frond_nodes s = generate(d, 2000, 9);
    /* every node lies on the edge its part names, and corners are nodes */
    for (frond_index i = 0; i < s.nb; i++) {
      int e = s.part[i];
      ck_assert(e >= 0 && e < nv);
      const double *a = vx + 2 * e, *b = vx + 2 * ((e + 1) % nv);
      double dist = segment_distance(a, b, s.xy[2 * i], s.xy[2 * i + 1]);
      ck_assert_msg(dist <= 1e-14, "%s: node %lld is %g from edge %d", domain_name[k],
                    (long long)i, dist, e);
    }
    /* the corners: all of the L-shape's vertices; the leaf's base (vertex 0) and tip (1000);
     * none on the 500-gon, whose nodes are evenly spaced from vertex 0 */
    frond_index corner[6] = {0, 1, 2, 3, 4, 5}, nc = k == 2 ? 6 : k == 3 ? 2 : 1;
    if (k == 3) corner[1] = 1000;
    if (k == 4) {
      double step = frond_domain_perimeter(d) / (double)s.nb;
      for (frond_index i = 0; i < s.nb; i++) {
        frond_index j = (i + 1) % s.nb;
        double dd = hypot(s.xy[2 * i] - s.xy[2 * j], s.xy[2 * i + 1] - s.xy[2 * j + 1]);
        REQUIRE(dd <= step * (1 + 1e-12) && dd >= step * 0.999);
      }
    }
    for (frond_index c = 0; c < nc; c++) {
      int found = 0;
      for (frond_index i = 0; i < s.nb; i++)
        if (s.xy[2 * i] == vx[2 * corner[c]] && s.xy[2 * i + 1] == vx[2 * corner[c] + 1]) {
          found = 1;
          ck_assert_int_eq(s.part[i], (int)corner[c]);
        }
      ck_assert_msg(found, "%s: corner %lld is not a node", domain_name[k], (long long)corner[c]);
    }
    free(vx);
    frond_nodes_free(&s);
    frond_domain_destroy(&d);
  }
}
END_TEST

START_TEST(test_thin_domains)
{
  /* a strip 2000 times longer than wide: no interior at these counts, all boundary */
  const double strip[8] = {0, 0, 100, 0, 100, 0.05, 0, 0.05};
  frond_domain *d = make_polygon(4, strip);
  const frond_index targets[2] = {300, 2000};
  for (int t = 0; t < 2; t++) {
    frond_nodes s = generate_any(d, targets[t], 4);
    ck_assert_msg(fabs((double)(s.n - targets[t])) <= 0.03 * (double)targets[t],
                  "strip, target %lld: %lld nodes", (long long)targets[t], (long long)s.n);
    for (frond_index i = 0; i < s.n; i++)
      REQUIRE(frond_domain_contains(d, s.xy[2 * i], s.xy[2 * i + 1]));
    check_normals("strip", d, &s);
    frond_nodes_free(&s);
  }
  frond_domain_destroy(&d);
  /* a comb of 50 teeth 10 long and 1 wide at the base */
  double comb[204];
  int k = 0;
  for (int tooth = 0; tooth < 50; tooth++) {
    comb[k++] = tooth;
    comb[k++] = 0;
    comb[k++] = tooth + 0.5;
    comb[k++] = 10;
  }
  comb[k++] = 50;
  comb[k++] = -1;
  comb[k++] = 0;
  comb[k++] = -1;
  d = make_polygon(102, comb);
  frond_nodes s = generate_any(d, 3000, 4);
  ck_assert_msg(fabs((double)(s.n - 3000)) <= 0.05 * 3000, "comb: %lld nodes", (long long)s.n);
  double ii, ib, bb;
  spacings(&s, &ii, &ib, &bb);
  ck_assert_msg(ii >= 0.8 && ib >= 0.8 * (1 - 1e-12), "comb: spacings %g h, %g h", ii, ib);
  for (frond_index i = 0; i < s.n; i++)
    REQUIRE(frond_domain_contains(d, s.xy[2 * i], s.xy[2 * i + 1]));
  frond_nodes_free(&s);
  frond_domain_destroy(&d);
}
END_TEST

START_TEST(test_deterministic)
{
  for (int k = 0; k < NDOMAINS; k++) {
    frond_domain *d = make_domain(k);
    frond_nodes a = generate(d, 1500, 77), b = generate(d, 1500, 77), c = generate(d, 1500, 78);
    ck_assert_int_eq(a.n, b.n);
    ck_assert_int_eq(a.nb, b.nb);
    ck_assert(memcmp(a.xy, b.xy, sizeof *a.xy * 2 * (size_t)a.n) == 0);
    ck_assert(memcmp(a.normal, b.normal, sizeof *a.normal * 2 * (size_t)a.nb) == 0);
    ck_assert(memcmp(a.part, b.part, sizeof *a.part * (size_t)a.nb) == 0);
    /* another seed: the same boundary, another interior */
    ck_assert_int_eq(a.nb, c.nb);
    ck_assert(memcmp(a.xy, c.xy, sizeof *a.xy * 2 * (size_t)a.nb) == 0);
    ck_assert(c.n != a.n || memcmp(a.xy, c.xy, sizeof *a.xy * 2 * (size_t)a.n) != 0);
    frond_nodes_free(&a);
    frond_nodes_free(&b);
    frond_nodes_free(&c);
    frond_domain_destroy(&d);
  }
}
END_TEST

/* The relaxation's moves are computed from the old positions, so the thread count does not
 * matter: bit for bit, above the size at which sweeps run in parallel. */
START_TEST(test_deterministic_threads)
{
#ifdef _OPENMP
  frond_domain *d = make_disk();
  int before = omp_get_max_threads();
  omp_set_num_threads(1);
  frond_nodes a = generate(d, 20000, 5);
  omp_set_num_threads(3);
  frond_nodes b = generate(d, 20000, 5);
  omp_set_num_threads(before);
  ck_assert_int_eq(a.n, b.n);
  ck_assert(memcmp(a.xy, b.xy, sizeof *a.xy * 2 * (size_t)a.n) == 0);
  frond_nodes_free(&a);
  frond_nodes_free(&b);
  frond_domain_destroy(&d);
#endif
}
END_TEST

/* Node set b, of the domain scaled by scale and shifted by (sx, sy), equals a mapped so. */
static void expect_mapped(const char *what, const frond_nodes *a, const frond_nodes *b,
                          double scale, double sx, double sy)
{
  ck_assert_msg(a->n == b->n && a->nb == b->nb, "%s: %lld/%lld nodes against %lld/%lld", what,
                (long long)b->n, (long long)b->nb, (long long)a->n, (long long)a->nb);
  ck_assert_double_eq_tol(b->h / scale, a->h, 1e-12 * a->h);
  double worst = 0;
  for (frond_index i = 0; i < a->n; i++) {
    worst = fmax(worst, fabs((b->xy[2 * i] - sx) / scale - a->xy[2 * i]));
    worst = fmax(worst, fabs((b->xy[2 * i + 1] - sy) / scale - a->xy[2 * i + 1]));
  }
  /* a shift such as 1234.5 rounds the domain's coordinates by about 1e-13 of it, 1e-11 h;
   * the relaxation's 100 sweeps carry that on (measured up to 1.03e-9 h) */
  ck_assert_msg(worst <= 1e-8 * a->h, "%s: nodes differ by %g h", what, worst / a->h);
  for (frond_index i = 0; i < a->nb; i++) {
    REQUIRE(a->part[i] == b->part[i]);
    /* the leaf's edges are 1e-3 of its size, so the rounding of its shifted vertices moves
     * their directions by about 1e-10 */
    REQUIRE(fabs(a->normal[2 * i] - b->normal[2 * i]) < 1e-8);
    REQUIRE(fabs(a->normal[2 * i + 1] - b->normal[2 * i + 1]) < 1e-8);
  }
}

START_TEST(test_invariant_to_scale_and_shift)
{
  const double scales[4] = {1e-100, 1e50, 1, 3.0e-7};
  const double shifts[4][2] = {{0.3e-100, -7.1e-100}, {2e50, 1e49}, {1234.5, -987.25}, {0, 0}};
  frond_error err;
  for (int k = 0; k < 4; k++) {
    double sc = scales[k], sx = shifts[k][0], sy = shifts[k][1];
    char what[64];
    /* the square */
    frond_domain *a = make_square(), *b = NULL;
    ck_assert_int_eq(frond_domain_square(&b, sx, sy, sc, &err), FROND_OK);
    frond_nodes na = generate(a, 1200, 11), nb = generate(b, 1200, 11);
    snprintf(what, sizeof what, "square scale %g", sc);
    expect_mapped(what, &na, &nb, sc, sx, sy);
    check_normals(what, b, &nb);
    frond_nodes_free(&na);
    frond_nodes_free(&nb);
    frond_domain_destroy(&a);
    frond_domain_destroy(&b);
    /* the disk */
    a = make_disk();
    ck_assert_int_eq(frond_domain_disk(&b, 0.5 * sc + sx, -0.25 * sc + sy, sc, &err), FROND_OK);
    na = generate(a, 1200, 11);
    nb = generate(b, 1200, 11);
    snprintf(what, sizeof what, "disk scale %g", sc);
    expect_mapped(what, &na, &nb, sc, sx, sy);
    frond_nodes_free(&na);
    frond_nodes_free(&nb);
    frond_domain_destroy(&a);
    frond_domain_destroy(&b);
    /* the leaf */
    double *v = leaf_outline(1000, 1, 0, 0), *w = leaf_outline(1000, sc, sx, sy);
    a = make_polygon(2000, v);
    b = make_polygon(2000, w);
    na = generate(a, 1200, 11);
    nb = generate(b, 1200, 11);
    snprintf(what, sizeof what, "leaf scale %g", sc);
    expect_mapped(what, &na, &nb, sc, sx, sy);
    for (frond_index i = 0; i < nb.n; i++)
      REQUIRE(frond_domain_contains(b, nb.xy[2 * i], nb.xy[2 * i + 1]));
    double ra, rb;
    ck_assert_int_eq(frond_nodes_mesh_ratio(&na, a, &ra, &err), FROND_OK);
    ck_assert_int_eq(frond_nodes_mesh_ratio(&nb, b, &rb, &err), FROND_OK);
    ck_assert_double_eq_tol(ra, rb, 1e-9);
    frond_nodes_free(&na);
    frond_nodes_free(&nb);
    frond_domain_destroy(&a);
    frond_domain_destroy(&b);
    free(v);
    free(w);
  }
}
END_TEST

START_TEST(test_generate_errors)
{
  frond_domain *d = make_square();
  frond_nodes s;
  frond_error err;
  memset(&s, 0xff, sizeof s);
  ck_assert_int_eq(frond_nodes_generate(d, 9, 1, &s, &err), FROND_ERR_RANGE);
  ck_assert_ptr_null(s.xy);
  ck_assert_int_eq(s.n, 0);
  ck_assert_msg(strstr(err.message, "10..1e8") != NULL, "%s", err.message);
  ck_assert_int_eq(frond_nodes_generate(d, 100000001, 1, &s, &err), FROND_ERR_RANGE);
  ck_assert_int_eq(frond_nodes_generate(d, -5, 1, &s, &err), FROND_ERR_RANGE);
  ck_assert_int_eq(frond_nodes_generate(NULL, 100, 1, &s, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_nodes_generate(d, 100, 1, NULL, &err), FROND_ERR_INVALID);
  frond_nodes_options o = {-1};
  ck_assert_int_eq(frond_nodes_generate_opts(d, 100, 1, &o, &s, &err), FROND_ERR_INVALID);
  ck_assert_msg(strstr(err.message, "relax_sweeps") != NULL, "%s", err.message);
  o.relax_sweeps = 10001;
  ck_assert_int_eq(frond_nodes_generate_opts(d, 100, 1, &o, &s, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_nodes_generate_opts(d, 9, 1, NULL, &s, &err), FROND_ERR_RANGE);
  ck_assert_int_eq(frond_nodes_generate_opts(NULL, 100, 1, NULL, &s, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_nodes_generate_h(d, 0, 1, &s, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_nodes_generate_h(d, NAN, 1, &s, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_nodes_generate_h(d, INFINITY, 1, &s, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_nodes_generate_h(d, 1e-5, 1, &s, &err), FROND_ERR_RANGE);
  ck_assert_ptr_null(s.xy);
  frond_nodes_free(&s);
  frond_nodes_free(NULL);

  /* the smallest target, and a spacing larger than the domain: corners only */
  ck_assert_int_eq(frond_nodes_generate(d, 10, 1, &s, &err), FROND_OK);
  ck_assert_msg(s.n >= 8 && s.n <= 16, "%lld nodes (%lld on the boundary)", (long long)s.n,
                (long long)s.nb);
  frond_nodes_free(&s);
  ck_assert_int_eq(frond_nodes_generate_h(d, 5, 1, &s, &err), FROND_OK);
  ck_assert_int_eq(s.nb, 4);
  ck_assert_int_eq(s.n, 4);
  ck_assert_double_eq(s.h, 5);
  frond_nodes_free(&s);
  ck_assert_int_eq(frond_nodes_generate_h(d, 0.05, 1, &s, &err), FROND_OK);
  ck_assert_double_eq(s.h, 0.05);
  ck_assert_int_eq(s.nb, 80);
  frond_nodes_free(&s);
  frond_domain_destroy(&d);
}
END_TEST

/* ---- the mesh ratio ----------------------------------------------------------------------- */

static frond_nodes lattice(int hex, double a, double lo, double hi)
{
  frond_nodes s = {0};
  int m = (int)((hi - lo) / a + 1.5) + 1;
  s.xy = malloc(sizeof *s.xy * 2 * (size_t)m * (size_t)m);
  ck_assert_ptr_nonnull(s.xy);
  for (int j = 0; j < m; j++)
    for (int i = 0; i < m; i++) {
      double x = lo + a * i + (hex && (j & 1) ? 0.5 * a : 0);
      double y = lo + a * j * (hex ? sqrt(0.75) : 1);
      if (x > hi + 1e-9 || y > hi + 1e-9) continue;
      s.xy[2 * s.n] = x;
      s.xy[2 * s.n + 1] = y;
      s.n++;
    }
  s.h = a;
  return s;
}

START_TEST(test_mesh_ratio_lattices)
{
  frond_domain *d = make_square();
  frond_error err;
  double r;
  /* a square grid on the square's own sides */
  frond_nodes g = lattice(0, 0.1, 0, 1);
  ck_assert_int_eq(g.n, 121);
  ck_assert_int_eq(frond_nodes_mesh_ratio(&g, d, &r, &err), FROND_OK);
  ck_assert_double_eq_tol(r, sqrt(0.5), 1e-9);
  free(g.xy);
  /* a hexagonal lattice over a larger square: the holes are its triangles' circumcircles */
  g = lattice(1, 0.05, -0.2, 1.2);
  ck_assert_int_eq(frond_nodes_mesh_ratio(&g, d, &r, &err), FROND_OK);
  ck_assert_double_eq_tol(r, 1 / sqrt(3.0), 1e-9);
  free(g.xy);
  /* fill on the boundary: four nodes about the centre, the farthest points are the corners */
  frond_nodes f = {0};
  double xy[8] = {0.2, 0.5, 0.8, 0.5, 0.5, 0.2, 0.5, 0.8};
  f.n = 4;
  f.xy = xy;
  f.h = 0.3;
  ck_assert_int_eq(frond_nodes_mesh_ratio(&f, d, &r, &err), FROND_OK);
  ck_assert_double_eq_tol(r, hypot(0.2, 0.5) / (0.3 * sqrt(2.0)), 1e-9);
  frond_domain_destroy(&d);
}
END_TEST

/* The fill distance by brute force: the largest nearest-node distance over a fine grid of the
 * domain's box, restricted to the domain. */
static double brute_fill(const frond_domain *d, const frond_nodes *s, const double box[4], int m)
{
  double best = 0;
  for (int j = 0; j <= m; j++)
    for (int i = 0; i <= m; i++) {
      double x = box[0] + (box[1] - box[0]) * i / m, y = box[2] + (box[3] - box[2]) * j / m;
      if (!frond_domain_contains(d, x, y)) continue;
      double near = INFINITY;
      for (frond_index k = 0; k < s->n; k++)
        near = fmin(near, hypot(x - s->xy[2 * k], y - s->xy[2 * k + 1]));
      best = fmax(best, near);
    }
  return best;
}

static double brute_min_spacing(const frond_nodes *s)
{
  double best = INFINITY;
  for (frond_index i = 0; i < s->n; i++)
    for (frond_index j = i + 1; j < s->n; j++)
      best = fmin(best, hypot(s->xy[2 * i] - s->xy[2 * j], s->xy[2 * i + 1] - s->xy[2 * j + 1]));
  return best;
}

START_TEST(test_mesh_ratio_brute_force)
{
  /* random nodes (many outside, so that the fill is often on the boundary) in three domains */
  const double boxes[3][4] = {{0, 1, 0, 1}, {-0.5, 1.5, -1.25, 0.75}, {0, 2, 0, 2}};
  for (int k = 0; k < 3; k++) {
    frond_domain *d = make_domain(k);
    for (int trial = 0; trial < 4; trial++) {
      frond_nodes s = {0};
      s.n = 40;
      s.xy = malloc(sizeof *s.xy * 80);
      ck_assert_ptr_nonnull(s.xy);
      unsigned long long state = 1000 * (unsigned long long)k + (unsigned long long)trial + 1;
      const double *b = boxes[k];
      for (int i = 0; i < 40; i++) {
        s.xy[2 * i] = b[0] - 0.1 + (b[1] - b[0] + 0.2) * test_uniform(&state);
        s.xy[2 * i + 1] = b[2] - 0.1 + (b[3] - b[2] + 0.2) * test_uniform(&state);
      }
      s.h = 0.1;
      double r;
      frond_error err;
      ck_assert_int_eq(frond_nodes_mesh_ratio(&s, d, &r, &err), FROND_OK);
      double q = brute_min_spacing(&s), fill = brute_fill(d, &s, b, 300);
      /* the grid search is a lower bound within about a grid step */
      double step = (b[1] - b[0]) / 300;
      ck_assert_msg(r * q >= fill - 1e-12 && r * q <= fill + step,
                    "%s trial %d: fill %.9g, brute force %.9g", domain_name[k], trial, r * q, fill);
      free(s.xy);
    }
    frond_domain_destroy(&d);
  }
}
END_TEST

START_TEST(test_mesh_ratio_generated)
{
  for (int k = 0; k < NDOMAINS; k++) {
    frond_domain *d = make_domain(k);
    frond_nodes s = generate(d, 5000, 2), f = generate_front(d, 5000, 2);
    double r, rf;
    frond_error err;
    ck_assert_int_eq(frond_nodes_mesh_ratio(&s, d, &r, &err), FROND_OK);
    ck_assert_int_eq(frond_nodes_mesh_ratio(&f, d, &rf, &err), FROND_OK);
    /* the front: holes hardly larger than h, spacing h; relaxed and polished: clearly lower
     * on every domain (0.78-0.80 measured at 5000 nodes, the front alone 1.02-1.08) */
    ck_assert_msg(rf > 0.95 && rf < 1.3, "%s: front's mesh ratio %g", domain_name[k], rf);
    ck_assert_msg(r < 0.93 && r < rf - 0.12, "%s: mesh ratio %g relaxed, %g front only",
                  domain_name[k], r, rf);
    frond_nodes_free(&s);
    frond_nodes_free(&f);
    frond_domain_destroy(&d);
  }
}
END_TEST

/* The mesh ratio on the square and the disk across sizes and seeds: at most 0.8, the goal
 * (bench/bench_nodes measured 0.77-0.80 over 200 to 10^6 nodes and seeds 1 to 8 up to 10^4). */
START_TEST(test_mesh_ratio_relaxed_sizes)
{
  const frond_index sizes[4] = {300, 2000, 7000, 50000};
  for (int k = 0; k < 2; k++) {
    frond_domain *d = make_domain(k);
    for (int t = 0; t < 4; t++) {
      frond_nodes s = generate(d, sizes[t], 3 + (uint64_t)t);
      double r;
      frond_error err;
      ck_assert_int_eq(frond_nodes_mesh_ratio(&s, d, &r, &err), FROND_OK);
      ck_assert_msg(r <= 0.8, "%s, %lld nodes: mesh ratio %g", domain_name[k],
                    (long long)s.n, r);
      frond_nodes_free(&s);
    }
    frond_domain_destroy(&d);
  }
}
END_TEST

/* Held-out seeds at 10^5 nodes and more: before holes.c, one hole of about 0.8 h beside the
 * boundary survived the polish on 9 of 48 square and disk sets (seeds 1 to 12, 10^5 and
 * 2 x 10^5 nodes, bench/bench_nodes -S S): square seed 12 at 10^5 nodes measured 0.824, seed 5
 * at 2 x 10^5 0.824.  (The larger set is skipped with FROND_TEST_LARGE=0.) */
START_TEST(test_mesh_ratio_held_out_seeds)
{
  const char *large = getenv("FROND_TEST_LARGE");
  const frond_index sizes[2] = {100000, 200000};
  const uint64_t seeds[2] = {12, 5};
  frond_domain *d = make_square();
  for (int t = 0; t < (large && !strcmp(large, "0") ? 1 : 2); t++) {
    frond_nodes s = generate(d, sizes[t], seeds[t]);
    double r;
    frond_error err;
    ck_assert_int_eq(frond_nodes_mesh_ratio(&s, d, &r, &err), FROND_OK);
    ck_assert_msg(r <= 0.8, "square, %lld nodes, seed %llu: mesh ratio %g", (long long)s.n,
                  (unsigned long long)seeds[t], r);
    frond_nodes_free(&s);
  }
  frond_domain_destroy(&d);
}
END_TEST

START_TEST(test_mesh_ratio_errors)
{
  frond_domain *d = make_square();
  frond_error err;
  double r = 0;
  double xy[8] = {0, 0, 1, 0, 0, 1, 1, 0};
  frond_nodes s = {0};
  s.xy = xy;
  s.n = 2;
  ck_assert_int_eq(frond_nodes_mesh_ratio(&s, d, &r, &err), FROND_ERR_INVALID);
  ck_assert(isnan(r));
  s.n = 4;
  ck_assert_int_eq(frond_nodes_mesh_ratio(&s, d, &r, &err), FROND_ERR_DUPLICATE);
  double line[6] = {0, 0, 0.5, 0.5, 1, 1};
  s.xy = line;
  s.n = 3;
  ck_assert_int_eq(frond_nodes_mesh_ratio(&s, d, &r, &err), FROND_ERR_INVALID);
  ck_assert_msg(strstr(err.message, "collinear") != NULL, "%s", err.message);
  ck_assert_int_eq(frond_nodes_mesh_ratio(NULL, d, &r, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_nodes_mesh_ratio(&s, NULL, &r, &err), FROND_ERR_INVALID);
  ck_assert_int_eq(frond_nodes_mesh_ratio(&s, d, NULL, &err), FROND_ERR_INVALID);
  frond_domain_destroy(&d);
}
END_TEST

static Suite *nodes_suite(void)
{
  Suite *s = suite_create("nodes");
  TCase *tc = tcase_create("domain");
  tcase_add_test(tc, test_domain_measures);
  tcase_add_test(tc, test_polygon_contains_matches_brute_force);
  tcase_add_test(tc, test_polygon_refusals);
  tcase_add_test(tc, test_square_disk_refusals);
  tcase_add_test(tc, test_read_polygon);
  suite_add_tcase(s, tc);
  tc = tcase_create("generate");
  tcase_set_timeout(tc, 120);
  tcase_add_test(tc, test_counts_near_target);
  tcase_add_test(tc, test_spacing_and_inside);
  tcase_add_test(tc, test_normals_outward);
  tcase_add_test(tc, test_square_boundary);
  tcase_add_test(tc, test_polygon_boundary);
  tcase_add_test(tc, test_thin_domains);
  tcase_add_test(tc, test_deterministic);
  tcase_add_test(tc, test_deterministic_threads);
  tcase_add_test(tc, test_invariant_to_scale_and_shift);
  tcase_add_test(tc, test_generate_errors);
  suite_add_tcase(s, tc);
  tc = tcase_create("mesh ratio");
  tcase_set_timeout(tc, 120);
  tcase_add_test(tc, test_mesh_ratio_lattices);
  tcase_add_test(tc, test_mesh_ratio_brute_force);
  tcase_add_test(tc, test_mesh_ratio_generated);
  tcase_add_test(tc, test_mesh_ratio_relaxed_sizes);
  tcase_add_test(tc, test_mesh_ratio_held_out_seeds);
  tcase_add_test(tc, test_mesh_ratio_errors);
  suite_add_tcase(s, tc);
  return s;
}

int main(void) { return test_run_suite(nodes_suite()); }
