/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The nielson and lsq gradient estimators, called through their descriptors:
 * polynomial reproduction (linear for nielson, quadratic for lsq), finite
 * results on lattices and thin strips, convergence, agreement of nielson with
 * a dense solve of its normal equations and with scipy's
 * estimate_gradients_2d_global on fixed data, accuracy on Franke's function,
 * invariance under changes of units, and the error paths. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "frond/gradient.h"
#include "frond/mesh.h"

extern const frond_gradient_estimator frond__gradient_nielson_desc;
extern const frond_gradient_estimator frond__gradient_lsq_desc;

#define NIELSON (&frond__gradient_nielson_desc)
#define LSQ (&frond__gradient_lsq_desc)

/* ---- helpers -------------------------------------------------------------- */

static double lin(double x, double y) { return 0.5 + 1.5 * x - 0.7 * y; }
static void lin_grad(double x, double y, double g[2])
{
  (void)x;
  (void)y;
  g[0] = 1.5;
  g[1] = -0.7;
}

static double quad(double x, double y)
{
  return 0.5 + 1.5 * x - 0.7 * y + 0.8 * x * x - 1.1 * x * y + 0.3 * y * y;
}
static void quad_grad(double x, double y, double g[2])
{
  g[0] = 1.5 + 1.6 * x - 1.1 * y;
  g[1] = -0.7 - 1.1 * x + 0.6 * y;
}

static double franke(double x, double y) { return test_function(1, x, y); }
/* central differences: truncation and rounding both near 1e-10 here */
static void franke_grad(double x, double y, double g[2])
{
  const double h = 1e-6;
  g[0] = (franke(x + h, y) - franke(x - h, y)) / (2 * h);
  g[1] = (franke(x, y + h) - franke(x, y - h)) / (2 * h);
}

/* A problem with every field at its default. */
static void problem(frond_gradient_problem *p, const frond_mesh *m, const double *f)
{
  frond_gradient_problem_init(p);
  p->mesh = m;
  p->f = f;
}

static frond_mesh *delaunay(frond_index n, const double *xy)
{
  frond_mesh *m = NULL;
  frond_error err;
  frond_status st = frond_mesh_delaunay(&m, n, xy, FROND_DELAUNAY_INCREMENTAL, &err);
  ck_assert_msg(st == FROND_OK, "delaunay: %s", err.message);
  return m;
}

static double *values(frond_index n, const double *xy, double (*fn)(double, double))
{
  double *f = malloc(sizeof *f * (size_t)n);
  for (frond_index i = 0; i < n; i++) f[i] = fn(xy[2 * i], xy[2 * i + 1]);
  return f;
}

/* Run est and return the largest gradient error against exact (NULL: only
 * check that everything is finite, returning 0). */
static double max_error(const frond_gradient_estimator *est, const frond_gradient_problem *p,
                        void (*exact)(double, double, double[2]), frond_status want)
{
  frond_index n = frond_mesh_npoints(p->mesh);
  const double *xy = frond_mesh_xy(p->mesh);
  double *g = malloc(sizeof *g * 2 * (size_t)n);
  frond_error err;
  frond_status st = est->estimate(p, g, NULL, &err);
  ck_assert_msg(st == want, "%s: status %d (%s)", est->name, st, st ? err.message : "");
  double worst = 0;
  for (frond_index i = 0; i < n; i++) {
    ck_assert_msg(isfinite(g[2 * i]) && isfinite(g[2 * i + 1]), "%s: gradient %lld not finite",
                  est->name, (long long)i);
    if (exact) {
      double t[2];
      exact(xy[2 * i], xy[2 * i + 1], t);
      worst = fmax(worst, fmax(fabs(g[2 * i] - t[0]), fabs(g[2 * i + 1] - t[1])));
    }
  }
  free(g);
  return worst;
}

/* The root-mean-square length of the gradient error, and of the gradient. */
static double rms_error(const frond_gradient_estimator *est, const frond_gradient_problem *p,
                        void (*exact)(double, double, double[2]), double *rms_grad)
{
  frond_index n = frond_mesh_npoints(p->mesh);
  const double *xy = frond_mesh_xy(p->mesh);
  double *g = malloc(sizeof *g * 2 * (size_t)n);
  ck_assert_int_eq(est->estimate(p, g, NULL, NULL), FROND_OK);
  double se = 0, sg = 0;
  for (frond_index i = 0; i < n; i++) {
    double t[2];
    exact(xy[2 * i], xy[2 * i + 1], t);
    se += pow(g[2 * i] - t[0], 2) + pow(g[2 * i + 1] - t[1], 2);
    sg += t[0] * t[0] + t[1] * t[1];
  }
  free(g);
  *rms_grad = sqrt(sg / (double)n);
  return sqrt(se / (double)n);
}

/* An nx x ny lattice with spacing hx, hy, rotated by angle (cocircular
 * quadruples everywhere: the Delaunay triangulation is not unique). */
static double *lattice(int nx, int ny, double hx, double hy, double angle)
{
  double *xy = malloc(sizeof *xy * 2 * (size_t)nx * (size_t)ny);
  double c = cos(angle), s = sin(angle);
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++) {
      double x = i * hx, y = j * hy;
      xy[2 * (j * nx + i)] = c * x - s * y;
      xy[2 * (j * nx + i) + 1] = s * x + c * y;
    }
  return xy;
}

/* ---- nielson: polynomial reproduction -------------------------------------- */

START_TEST(nielson_reproduces_linear)
{
  /* exact to rounding, not to the tolerance: the sweeps start from a local
   * estimate that is exact for linear data */
  frond_index n = 300;
  double *xy = test_random_sites(n, 11);
  frond_mesh *m = delaunay(n, xy);
  double *f = values(n, xy, lin);
  frond_gradient_problem p;
  problem(&p, m, f);
  ck_assert_double_le(max_error(NIELSON, &p, lin_grad, FROND_OK), 1e-9);
  /* a loose tolerance changes nothing: the start is already the minimiser */
  p.tol = 1e-2;
  ck_assert_double_le(max_error(NIELSON, &p, lin_grad, FROND_OK), 1e-9);
  free(f);
  frond_mesh_destroy(&m);
  free(xy);
}
END_TEST

START_TEST(nielson_constant_gives_zero)
{
  frond_index n = 50;
  double *xy = test_random_sites(n, 12), *f = malloc(sizeof *f * (size_t)n), g[100];
  for (frond_index i = 0; i < n; i++) f[i] = 3.25;
  frond_mesh *m = delaunay(n, xy);
  frond_gradient_problem p;
  problem(&p, m, f);
  ck_assert_int_eq(NIELSON->estimate(&p, g, NULL, NULL), FROND_OK);
  for (int i = 0; i < 2 * n; i++) ck_assert_double_eq(g[i], 0);
  ck_assert_int_eq(LSQ->estimate(&p, g, NULL, NULL), FROND_OK);
  for (int i = 0; i < 2 * n; i++) ck_assert_double_eq(g[i], 0);
  free(f);
  frond_mesh_destroy(&m);
  free(xy);
}
END_TEST

/* A caller's triangulation (quads split along alternating diagonals, not
 * Delaunay), with one site that no triangle uses. */
START_TEST(nielson_user_triangulation)
{
  enum { NX = 8 };
  double xy[2 * (2 * NX + 1)];
  frond_index tri[3 * 2 * (NX - 1)];
  for (int i = 0; i < NX; i++) {
    xy[4 * i] = i;
    xy[4 * i + 1] = 0;
    xy[4 * i + 2] = i + 0.3 * (i % 2);
    xy[4 * i + 3] = 1;
  }
  xy[4 * NX] = 50; /* unused */
  xy[4 * NX + 1] = 50;
  for (int i = 0; i + 1 < NX; i++) { /* quads split along their long diagonals, alternating */
    frond_index a = 2 * i, b = 2 * i + 2, c = 2 * i + 3, d = 2 * i + 1;
    frond_index *t = tri + 6 * i;
    if (i % 2) {
      t[0] = a, t[1] = b, t[2] = c, t[3] = a, t[4] = c, t[5] = d;
    } else {
      t[0] = a, t[1] = b, t[2] = d, t[3] = b, t[4] = c, t[5] = d;
    }
  }
  frond_mesh *m = NULL;
  frond_error err;
  frond_status st = frond_mesh_from_triangles(&m, 2 * NX + 1, xy, 2 * (NX - 1), tri, &err);
  ck_assert_msg(st == FROND_OK, "%s", err.message);
  double f[2 * NX + 1], g[2 * (2 * NX + 1)];
  for (int i = 0; i < 2 * NX + 1; i++) f[i] = lin(xy[2 * i], xy[2 * i + 1]);
  frond_gradient_problem p;
  problem(&p, m, f);
  ck_assert_int_eq(NIELSON->estimate(&p, g, NULL, NULL), FROND_OK);
  for (int i = 0; i < 2 * NX; i++) {
    ck_assert_double_eq_tol(g[2 * i], 1.5, 1e-9);
    ck_assert_double_eq_tol(g[2 * i + 1], -0.7, 1e-9);
  }
  /* the site in no triangle has no edges: zero, not NaN */
  ck_assert_double_eq(g[4 * NX], 0);
  ck_assert_double_eq(g[4 * NX + 1], 0);
  ck_assert_int_eq(LSQ->estimate(&p, g, NULL, NULL), FROND_OK);
  for (int i = 0; i < 2 * NX; i++) { /* 15 others: the quadratic fit, exact for linear data */
    ck_assert_double_eq_tol(g[2 * i], 1.5, 1e-9);
    ck_assert_double_eq_tol(g[2 * i + 1], -0.7, 1e-9);
  }
  ck_assert_double_eq(g[4 * NX], 0);
  ck_assert_double_eq(g[4 * NX + 1], 0);
  frond_mesh_destroy(&m);
}
END_TEST

/* ---- lsq: polynomial reproduction ------------------------------------------- */

START_TEST(lsq_reproduces_quadratics)
{
  frond_index n = 400;
  double *xy = test_random_sites(n, 13);
  frond_mesh *m = delaunay(n, xy);
  double *f = values(n, xy, quad);
  frond_gradient_problem p;
  problem(&p, m, f);
  ck_assert_double_le(max_error(LSQ, &p, quad_grad, FROND_OK), 1e-9);
  static const int ks[] = {5, 6, 20, 40};
  for (int i = 0; i < 4; i++) {
    p.neighbors = ks[i];
    ck_assert_double_le(max_error(LSQ, &p, quad_grad, FROND_OK), 1e-9);
  }
  free(f);
  frond_mesh_destroy(&m);
  free(xy);
}
END_TEST

START_TEST(lsq_reproduces_quadratics_on_lattice)
{
  double *xy = lattice(12, 12, 1.0 / 11, 1.0 / 11, 0.3);
  frond_mesh *m = delaunay(144, xy);
  double *f = values(144, xy, quad);
  frond_gradient_problem p;
  problem(&p, m, f);
  ck_assert_double_le(max_error(LSQ, &p, quad_grad, FROND_OK), 1e-9);
  free(f);
  frond_mesh_destroy(&m);
  free(xy);
}
END_TEST

/* Five sites: four neighbours are too few for the quadratic; the linear
 * fallback still reproduces linear data. */
START_TEST(lsq_small_mesh)
{
  const double xy[] = {0, 0, 1, 0.1, 0.2, 1, 1.1, 1.2, 0.5, 0.45};
  frond_mesh *m = delaunay(5, xy);
  double *f = values(5, xy, lin);
  frond_gradient_problem p;
  problem(&p, m, f);
  ck_assert_double_le(max_error(LSQ, &p, lin_grad, FROND_OK), 1e-12);
  ck_assert_double_le(max_error(NIELSON, &p, lin_grad, FROND_OK), 1e-12);
  free(f);
  frond_mesh_destroy(&m);
}
END_TEST

/* ---- degenerate geometry ------------------------------------------------------- */

START_TEST(lattice_gives_finite_gradients)
{
  /* axis-aligned and rotated lattices: cocircular everywhere */
  for (int r = 0; r < 2; r++) {
    double *xy = lattice(20, 20, 0.05, 0.05, r ? 0.7 : 0);
    frond_mesh *m = delaunay(400, xy);
    double *f = values(400, xy, franke);
    frond_gradient_problem p;
    problem(&p, m, f);
    max_error(NIELSON, &p, NULL, FROND_OK);
    max_error(LSQ, &p, NULL, FROND_OK);
    free(f);
    f = values(400, xy, quad);
    p.f = f;
    ck_assert_double_le(max_error(LSQ, &p, quad_grad, FROND_OK), 1e-9);
    free(f);
    f = values(400, xy, lin);
    p.f = f;
    ck_assert_double_le(max_error(NIELSON, &p, lin_grad, FROND_OK), 1e-9);
    free(f);
    frond_mesh_destroy(&m);
    free(xy);
  }
}
END_TEST

START_TEST(thin_strip_gives_finite_gradients)
{
  /* two rows 1e-3 apart: no stencil can see curvature across the strip, so
   * lsq falls back to linear fits, which still reproduce linear data */
  double *xy = lattice(200, 2, 1.0 / 199, 1e-3, 0.2);
  frond_mesh *m = delaunay(400, xy);
  double *f = values(400, xy, franke);
  frond_gradient_problem p;
  problem(&p, m, f);
  max_error(NIELSON, &p, NULL, FROND_OK);
  max_error(LSQ, &p, NULL, FROND_OK);
  free(f);
  f = values(400, xy, lin);
  p.f = f;
  ck_assert_double_le(max_error(LSQ, &p, lin_grad, FROND_OK), 1e-8);
  ck_assert_double_le(max_error(NIELSON, &p, lin_grad, FROND_OK), 1e-8);
  free(f);
  frond_mesh_destroy(&m);
  free(xy);

  /* random sites in a 1 x 1e-4 strip: nearly collinear stencils */
  frond_index n = 300;
  xy = test_random_sites(n, 14);
  for (frond_index i = 0; i < n; i++) xy[2 * i + 1] *= 1e-4;
  m = delaunay(n, xy);
  f = values(n, xy, franke);
  problem(&p, m, f);
  max_error(NIELSON, &p, NULL, FROND_OK);
  max_error(LSQ, &p, NULL, FROND_OK);
  free(f);
  frond_mesh_destroy(&m);
  free(xy);
}
END_TEST

/* ---- nielson: convergence and the reference solutions ------------------------ */

START_TEST(nielson_converges)
{
  frond_index n = 500;
  double *xy = test_random_sites(n, 15);
  frond_mesh *m = delaunay(n, xy);
  double *f = values(n, xy, franke);
  frond_gradient_problem p;
  problem(&p, m, f);
  /* Franke's gradients to a tenth of their size on 500 sites (an RMS error
   * of 0.069 against an RMS gradient of 1.53 when this was written), and
   * the default tolerance stops where a much tighter one (close to
   * rounding, still within the default 400 sweeps) changes the error by
   * under 1% of itself: the iteration has converged */
  double rg, e_default = rms_error(NIELSON, &p, franke_grad, &rg);
  ck_assert_msg(e_default < 0.1 * rg, "RMS gradient error %g against RMS gradient %g",
                e_default, rg);
  p.tol = 1e-13;
  double e_tight = rms_error(NIELSON, &p, franke_grad, &rg);
  ck_assert_msg(fabs(e_tight - e_default) < 0.01 * e_default, "default %g, tight %g", e_default,
                e_tight);
  free(f);
  frond_mesh_destroy(&m);
  free(xy);
}
END_TEST

START_TEST(nielson_not_converged)
{
  frond_index n = 200;
  double *xy = test_random_sites(n, 16);
  frond_mesh *m = delaunay(n, xy);
  double *f = values(n, xy, franke), *g = malloc(sizeof *g * 2 * (size_t)n);
  frond_gradient_problem p;
  problem(&p, m, f);
  p.max_iter = 2;
  frond_error err;
  ck_assert_int_eq(NIELSON->estimate(&p, g, NULL, &err), FROND_WARN_NOT_CONVERGED);
  ck_assert_int_eq(err.code, FROND_WARN_NOT_CONVERGED);
  ck_assert_ptr_nonnull(strstr(err.message, "2 sweeps"));
  for (frond_index i = 0; i < 2 * n; i++) ck_assert(isfinite(g[i]));
  free(g);
  free(f);
  frond_mesh_destroy(&m);
  free(xy);
}
END_TEST

static int cmp_edge(const void *a, const void *b)
{
  const frond_index *x = a, *y = b;
  if (x[0] != y[0]) return x[0] < y[0] ? -1 : 1;
  return (x[1] > y[1]) - (x[1] < y[1]);
}

/* Solve the dense n x n system A x = b (A overwritten) by Gaussian elimination
 * with partial pivoting. */
static void dense_solve(int n, double *A, double *b)
{
  for (int k = 0; k < n; k++) {
    int piv = k;
    for (int i = k + 1; i < n; i++)
      if (fabs(A[i * n + k]) > fabs(A[piv * n + k])) piv = i;
    for (int j = 0; j < n; j++) {
      double t = A[k * n + j];
      A[k * n + j] = A[piv * n + j];
      A[piv * n + j] = t;
    }
    double t = b[k];
    b[k] = b[piv];
    b[piv] = t;
    for (int i = k + 1; i < n; i++) {
      double l = A[i * n + k] / A[k * n + k];
      for (int j = k; j < n; j++) A[i * n + j] -= l * A[k * n + j];
      b[i] -= l * b[k];
    }
  }
  for (int k = n - 1; k >= 0; k--) {
    for (int j = k + 1; j < n; j++) b[k] -= A[k * n + j] * b[j];
    b[k] /= A[k * n + k];
  }
}

/* The minimiser of sum_E 4 L^-3 (a^2 + ab + b^2 - 3D(a + b) + 3D^2) over all
 * gradients at once, assembled from the edges found by sorting the
 * triangles' sides (independently of the estimator's adjacency), against
 * the estimator's Gauss-Seidel sweeps. */
START_TEST(nielson_matches_dense_solve)
{
  enum { N = 30 };
  double *xy = test_random_sites(N, 17);
  frond_mesh *m = delaunay(N, xy);
  double *f = values(N, xy, franke);
  frond_index ntri = frond_mesh_ntriangles(m), ne = 0;
  const frond_index *tri = frond_mesh_triangles(m);
  frond_index *edges = malloc(sizeof *edges * 6 * (size_t)ntri);
  for (frond_index t = 0; t < ntri; t++)
    for (int k = 0; k < 3; k++) {
      frond_index a = tri[3 * t + k], b = tri[3 * t + (k + 1) % 3];
      edges[2 * ne] = a < b ? a : b;
      edges[2 * ne + 1] = a < b ? b : a;
      ne++;
    }
  qsort(edges, (size_t)ne, 2 * sizeof *edges, cmp_edge);
  static double H[2 * N * 2 * N], r[2 * N];
  memset(H, 0, sizeof H);
  memset(r, 0, sizeof r);
  for (frond_index e = 0; e < ne; e++) {
    if (e > 0 && !cmp_edge(edges + 2 * e, edges + 2 * e - 2)) continue;
    int i = (int)edges[2 * e], j = (int)edges[2 * e + 1];
    double ev[2] = {xy[2 * j] - xy[2 * i], xy[2 * j + 1] - xy[2 * i + 1]};
    double l3 = pow(hypot(ev[0], ev[1]), 3), d = f[j] - f[i];
    /* Hessian of the edge term: 4/L^3 [2 ee^T, ee^T; ee^T, 2 ee^T] doubled */
    for (int a = 0; a < 2; a++) {
      for (int b = 0; b < 2; b++) {
        double q = ev[a] * ev[b] / l3;
        H[(2 * i + a) * 2 * N + 2 * i + b] += 8 * q;
        H[(2 * j + a) * 2 * N + 2 * j + b] += 8 * q;
        H[(2 * i + a) * 2 * N + 2 * j + b] += 4 * q;
        H[(2 * j + a) * 2 * N + 2 * i + b] += 4 * q;
      }
      r[2 * i + a] += 12 * d * ev[a] / l3;
      r[2 * j + a] += 12 * d * ev[a] / l3;
    }
  }
  dense_solve(2 * N, H, r);

  double g[2 * N], scale = 0;
  for (int i = 0; i < 2 * N; i++) scale = fmax(scale, fabs(r[i]));
  frond_gradient_problem p;
  problem(&p, m, f);
  p.tol = 1e-14;
  p.max_iter = 10000;
  ck_assert_int_eq(NIELSON->estimate(&p, g, NULL, NULL), FROND_OK);
  for (int i = 0; i < 2 * N; i++) ck_assert_double_eq_tol(g[i], r[i], 1e-10 * scale);
  /* the default tolerance bounds the relative change per sweep; the sweeps
   * contract fast, so the error stays within a few times that */
  problem(&p, m, f);
  ck_assert_int_eq(NIELSON->estimate(&p, g, NULL, NULL), FROND_OK);
  for (int i = 0; i < 2 * N; i++) ck_assert_double_eq_tol(g[i], r[i], 1e-5 * scale);
  free(edges);
  free(f);
  frond_mesh_destroy(&m);
  free(xy);
}
END_TEST

/* scipy 1.10's estimate_gradients_2d_global(tri, f, maxiter=10000, tol=1e-14)
 * on these sites, with tri = scipy.spatial.Delaunay(xy).simplices (given here
 * as found, some clockwise) and f = sin 2x cos 3y + xy rounded to 6 places. */
START_TEST(nielson_matches_scipy)
{
  static const double xy[] = {0.676, 0.214, 0.309, 0.799, 0.996, 0.142, 0.079, 0.181,
                              0.360, 0.170, 0.589, 0.617, 0.105, 0.566, 0.005, 0.465,
                              0.976, 0.799, 0.597, 0.325, 0.206, 0.443, 0.278, 0.875};
  static const double f[] = {0.926470, -0.179183, 0.972467, 0.149011, 0.636674, 0.107923,
                             0.032985, 0.004074,  0.097246, 0.715826, 0.187143, -0.215670};
  static const frond_index tri[] = {8, 9, 2,  3, 10, 7,  4, 3, 2,  10, 4, 9,  4, 10, 3,  6, 11, 7,
                                    10, 6, 7,  5, 10, 9,  5, 8, 11,  5, 9, 8,  9, 0, 2,  0, 4, 2,
                                    4, 0, 9,  1, 5, 11,  5, 1, 10,  6, 1, 11,  1, 6, 10};
  static const double want[] = {
      0.49019602786145955,  -1.2908041060832673,  -0.34104427730784426, -0.77834801958016264,
      -0.15690727246760183, -1.0762501837380367,  1.6910312888951273,   -0.16850932106863309,
      1.3968372243631844,   -1.0268612875247145,  0.356913583890626,    -1.8921066178158812,
      0.52099567921647705,  -0.74465120050005196, 0.82693563042457907,  -0.39041739238973172,
      0.69038753681303544,  -1.5433401658025176,  0.69654846210202748,  -1.6780926219467296,
      0.78003918068174538,  -0.91642718032750814, -0.19826740566807854, -0.59830205852142493};
  frond_mesh *m = NULL;
  frond_error err;
  frond_status st = frond_mesh_from_triangles(&m, 12, xy, 17, tri, &err);
  ck_assert_msg(st == FROND_OK, "%s", err.message);
  frond_gradient_problem p;
  problem(&p, m, f);
  p.tol = 1e-14;
  p.max_iter = 10000;
  double g[24];
  ck_assert_int_eq(NIELSON->estimate(&p, g, NULL, NULL), FROND_OK);
  for (int i = 0; i < 24; i++) ck_assert_double_eq_tol(g[i], want[i], 1e-12);
  /* at the defaults of both (tol 1e-6, 400 sweeps), within 1e-6 */
  problem(&p, m, f);
  ck_assert_int_eq(NIELSON->estimate(&p, g, NULL, NULL), FROND_OK);
  for (int i = 0; i < 24; i++) ck_assert_double_eq_tol(g[i], want[i], 1e-6);
  frond_mesh_destroy(&m);
}
END_TEST

/* ---- accuracy and invariance ----------------------------------------------------- */

/* Franke's function at 400 random sites (spacing about 0.05, against bumps
 * of width about 0.2 and gradients up to 3).  Measured on these sites: RMS
 * gradient error 0.069 for nielson and 0.089 for lsq against an RMS gradient
 * of 1.58 (0.067..0.080 and 0.085..0.098 on three other seeds; at 2000 and
 * 10^4 sites 0.029, 0.013 for nielson and 0.017, 0.0037 for lsq: orders h and
 * h^2).  The bound, a tenth of the gradient scale, leaves room for another
 * triangulation of the same sites but not for a wrong formula: the
 * area-weighted gradients of the piecewise linear interpolant miss by 0.38. */
START_TEST(franke_accuracy)
{
  frond_index n = 400;
  double *xy = test_random_sites(n, 18);
  frond_mesh *m = delaunay(n, xy);
  double *f = values(n, xy, franke), gscale;
  frond_gradient_problem p;
  problem(&p, m, f);
  double e_n = rms_error(NIELSON, &p, franke_grad, &gscale);
  double e_l = rms_error(LSQ, &p, franke_grad, &gscale);
  ck_assert_double_le(e_n, 0.1 * gscale);
  ck_assert_double_le(e_l, 0.1 * gscale);
  free(f);
  frond_mesh_destroy(&m);
  free(xy);
}
END_TEST

/* Scaling the sites by s and the values by v scales the gradients by v / s:
 * the fits are in the stencil's own units, and nielson's stopping test is
 * relative, so it takes the same sweeps whatever the units. */
START_TEST(units_do_not_matter)
{
  frond_index n = 300;
  double *xy = test_random_sites(n, 19), *xy2 = malloc(sizeof *xy2 * 2 * (size_t)n);
  const double s = 1e3, v = 1e-4;
  for (frond_index i = 0; i < 2 * n; i++) xy2[i] = s * xy[i];
  frond_mesh *m = delaunay(n, xy), *m2 = delaunay(n, xy2);
  double *f = values(n, xy, franke), *f2 = malloc(sizeof *f2 * (size_t)n);
  for (frond_index i = 0; i < n; i++) f2[i] = v * f[i];
  double *g = malloc(sizeof *g * 2 * (size_t)n), *g2 = malloc(sizeof *g2 * 2 * (size_t)n);
  const frond_gradient_estimator *est[2] = {NIELSON, LSQ};
  for (int e = 0; e < 2; e++) {
    frond_gradient_problem p, p2;
    problem(&p, m, f);
    problem(&p2, m2, f2);
    ck_assert_int_eq(est[e]->estimate(&p, g, NULL, NULL), FROND_OK);
    ck_assert_int_eq(est[e]->estimate(&p2, g2, NULL, NULL), FROND_OK);
    for (frond_index i = 0; i < 2 * n; i++)
      ck_assert_double_eq_tol(g2[i] * s / v, g[i], 1e-9 * (1 + fabs(g[i])));
  }
  free(g);
  free(g2);
  free(f);
  free(f2);
  frond_mesh_destroy(&m);
  frond_mesh_destroy(&m2);
  free(xy);
  free(xy2);
}
END_TEST

/* ---- descriptors and errors ------------------------------------------------------ */

START_TEST(descriptors)
{
  ck_assert_str_eq(NIELSON->name, "nielson");
  ck_assert_str_eq(LSQ->name, "lsq");
  ck_assert_int_eq(NIELSON->gives_midpoints, 0);
  ck_assert_int_eq(LSQ->gives_midpoints, 0);
  ck_assert_ptr_nonnull(NIELSON->estimate);
  ck_assert_ptr_nonnull(LSQ->estimate);
  ck_assert_ptr_nonnull(NIELSON->description);
  ck_assert_ptr_nonnull(LSQ->description);

  /* mid is not written */
  frond_index n = 40;
  double *xy = test_random_sites(n, 20);
  frond_mesh *m = delaunay(n, xy);
  double *f = values(n, xy, franke), g[80];
  frond_index ntri = frond_mesh_ntriangles(m);
  double *mid = malloc(sizeof *mid * 6 * (size_t)ntri);
  for (frond_index i = 0; i < 6 * ntri; i++) mid[i] = -12345;
  frond_gradient_problem p;
  problem(&p, m, f);
  ck_assert_int_eq(NIELSON->estimate(&p, g, mid, NULL), FROND_OK);
  ck_assert_int_eq(LSQ->estimate(&p, g, mid, NULL), FROND_OK);
  for (frond_index i = 0; i < 6 * ntri; i++) ck_assert_double_eq(mid[i], -12345);
  free(mid);
  free(f);
  frond_mesh_destroy(&m);
  free(xy);
}
END_TEST

START_TEST(invalid_problems)
{
  frond_index n = 20;
  double *xy = test_random_sites(n, 21);
  frond_mesh *m = delaunay(n, xy);
  double *f = values(n, xy, franke), g[40];
  const frond_gradient_estimator *est[2] = {NIELSON, LSQ};
  for (int e = 0; e < 2; e++) {
    frond_gradient_problem p;
    frond_error err;
    ck_assert_int_eq(est[e]->estimate(NULL, g, NULL, &err), FROND_ERR_INVALID);
    ck_assert_int_eq(err.code, FROND_ERR_INVALID);
    ck_assert_ptr_nonnull(strstr(err.message, "problem"));
    problem(&p, NULL, f);
    ck_assert_int_eq(est[e]->estimate(&p, g, NULL, &err), FROND_ERR_INVALID);
    ck_assert_ptr_nonnull(strstr(err.message, "mesh"));
    problem(&p, m, NULL);
    ck_assert_int_eq(est[e]->estimate(&p, g, NULL, &err), FROND_ERR_INVALID);
    ck_assert_ptr_nonnull(strstr(err.message, "values"));
    problem(&p, m, f);
    ck_assert_int_eq(est[e]->estimate(&p, NULL, NULL, &err), FROND_ERR_INVALID);
    ck_assert_int_eq(est[e]->estimate(&p, NULL, NULL, NULL), FROND_ERR_INVALID); /* NULL err */
    double keep = f[7];
    f[7] = NAN;
    ck_assert_int_eq(est[e]->estimate(&p, g, NULL, &err), FROND_ERR_INVALID);
    ck_assert_ptr_nonnull(strstr(err.message, "value 7"));
    f[7] = keep;
  }
  frond_gradient_problem p;
  frond_error err;
  problem(&p, m, f);
  p.neighbors = 4; /* fewer than a quadratic's five unknowns */
  ck_assert_int_eq(LSQ->estimate(&p, g, NULL, &err), FROND_ERR_INVALID);
  ck_assert_ptr_nonnull(strstr(err.message, "neighbours"));
  p.neighbors = -1;
  ck_assert_int_eq(LSQ->estimate(&p, g, NULL, &err), FROND_ERR_INVALID);
  /* nielson ignores neighbors; tol and max_iter <= 0 (or NaN tol) take defaults */
  p.tol = NAN;
  p.max_iter = -5;
  ck_assert_int_eq(NIELSON->estimate(&p, g, NULL, &err), FROND_OK);
  free(f);
  frond_mesh_destroy(&m);
  free(xy);
}
END_TEST

int main(void)
{
  Suite *s = suite_create("gradient");
  TCase *tn = tcase_create("nielson");
  tcase_add_test(tn, nielson_reproduces_linear);
  tcase_add_test(tn, nielson_constant_gives_zero);
  tcase_add_test(tn, nielson_user_triangulation);
  tcase_add_test(tn, nielson_converges);
  tcase_add_test(tn, nielson_not_converged);
  tcase_add_test(tn, nielson_matches_dense_solve);
  tcase_add_test(tn, nielson_matches_scipy);
  suite_add_tcase(s, tn);
  TCase *tl = tcase_create("lsq");
  tcase_add_test(tl, lsq_reproduces_quadratics);
  tcase_add_test(tl, lsq_reproduces_quadratics_on_lattice);
  tcase_add_test(tl, lsq_small_mesh);
  suite_add_tcase(s, tl);
  TCase *tb = tcase_create("both");
  tcase_add_test(tb, lattice_gives_finite_gradients);
  tcase_add_test(tb, thin_strip_gives_finite_gradients);
  tcase_add_test(tb, franke_accuracy);
  tcase_add_test(tb, units_do_not_matter);
  tcase_add_test(tb, descriptors);
  tcase_add_test(tb, invalid_problems);
  suite_add_tcase(s, tb);
  return test_run_suite(s);
}
