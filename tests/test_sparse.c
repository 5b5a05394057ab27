/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Check suite for the sparse side: the radius search, compressed-column
 * assembly of compactly supported kernels, the CHOLMOD and UMFPACK back
 * ends against dense Cholesky and LU on the same systems, evaluation over
 * supports against brute force, and the errors of bad sparse input.
 * Private headers are included for the white-box parts (search, assembly). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "basis/basis.h"
#include "neighbor/grid.h"
#include "solver/solver_impl.h"
#include "testutil.h"

static const frond_solver *cholmod(void) { return frond_solver_by_name("cholmod"); }
static const frond_solver *umfpack(void) { return frond_solver_by_name("umfpack"); }

/* Sites with clusters and a few isolated ones: supports of very different sizes. */
static double *clustered_sites(frond_index n, unsigned long long seed)
{
  double *xy = malloc(sizeof(double) * 2 * (size_t)n);
  unsigned long long s = seed;
  for (frond_index i = 0; i < n; i++) {
    double u = test_uniform(&s), v = test_uniform(&s);
    if (i % 3 == 0) { /* a tight cluster */
      u = 0.3 + 0.05 * u;
      v = 0.6 + 0.05 * v;
    }
    xy[2 * i] = u;
    xy[2 * i + 1] = v;
  }
  return xy;
}

/* ---- radius search ---------------------------------------------------------------------------- */

static int cmp_index(const void *a, const void *b)
{
  frond_index x = *(const frond_index *)a, y = *(const frond_index *)b;
  return x < y ? -1 : x > y;
}

START_TEST(radius_matches_brute_force)
{
  const frond_index n = 3000;
  double *xy = _i == 0 ? test_random_sites(n, 7) : clustered_sites(n, 7);
  static const double radii[] = {0.001, 0.02, 0.1, 0.7, 3.0};
  static const double cells[] = {0, 0.01, 0.05};
  frond_index *idx = malloc(sizeof(frond_index) * (size_t)n), *ref = malloc(sizeof(frond_index) * (size_t)n);
  double *d2 = malloc(sizeof(double) * (size_t)n);
  for (int ci = 0; ci < 3; ci++) {
    frond__grid *g = NULL;
    ck_assert_int_eq(frond__grid_create(&g, n, xy, cells[ci], NULL), FROND_OK);
    unsigned long long s = 99;
    for (int qi = 0; qi < 60; qi++) {
      /* queries inside, on sites, and outside the box */
      double x = 1.4 * test_uniform(&s) - 0.2, y = 1.4 * test_uniform(&s) - 0.2;
      if (qi % 5 == 0) x = xy[2 * qi], y = xy[2 * qi + 1];
      for (int ri = 0; ri < 5; ri++) {
        double r = radii[ri];
        frond_index m = 0;
        for (frond_index i = 0; i < n; i++) {
          double dx = xy[2 * i] - x, dy = xy[2 * i + 1] - y;
          if (dx * dx + dy * dy < r * r) ref[m++] = i;
        }
        frond_index count = frond__grid_radius(g, x, y, r, 0, NULL, NULL);
        REQUIRE_EQ(count, m);
        frond_index got = frond__grid_radius(g, x, y, r, n, idx, d2);
        REQUIRE_EQ(got, m);
        for (frond_index t = 0; t < got; t++) {
          double dx = xy[2 * idx[t]] - x, dy = xy[2 * idx[t] + 1] - y;
          REQUIRE(d2[t] == dx * dx + dy * dy);
        }
        qsort(idx, (size_t)got, sizeof *idx, cmp_index);
        for (frond_index t = 0; t < got; t++) REQUIRE_EQ(idx[t], ref[t]);
        /* a short buffer: the count is still the whole count */
        if (m > 2) REQUIRE_EQ(frond__grid_radius(g, x, y, r, 2, idx, d2), m);
      }
    }
    frond__grid_destroy(&g);
  }
  free(idx);
  free(ref);
  free(d2);
  free(xy);
}
END_TEST

START_TEST(radius_degenerate)
{
  /* collinear sites (zero area), one site, and a tiny cell that the cap grows */
  double line[20];
  for (int i = 0; i < 10; i++) line[2 * i] = i, line[2 * i + 1] = 2 * i;
  frond__grid *g = NULL;
  ck_assert_int_eq(frond__grid_create(&g, 10, line, 1e-9, NULL), FROND_OK);
  frond_index idx[10];
  ck_assert_int_eq(frond__grid_radius(g, 0, 0, 2.3, 10, idx, NULL), 2); /* (0,0), (1,2) */
  ck_assert_int_eq(frond__grid_radius(g, 4.5, 9, 100, 10, idx, NULL), 10);
  ck_assert_int_eq(frond__grid_radius(g, 4.5, 9, 0, 10, idx, NULL), 0);
  ck_assert_int_eq(frond__grid_radius(g, 4.5, 9, NAN, 10, idx, NULL), 0);
  frond__grid_destroy(&g);
  double one[2] = {5, 5};
  ck_assert_int_eq(frond__grid_create(&g, 1, one, 0, NULL), FROND_OK);
  ck_assert_int_eq(frond__grid_radius(g, 5, 5.5, 1, 10, idx, NULL), 1);
  ck_assert_int_eq(frond__grid_radius(g, 50, 5, 1, 10, idx, NULL), 0);
  frond__grid_destroy(&g);
  ck_assert_int_eq(frond__grid_create(&g, 0, one, 0, NULL), FROND_ERR_INVALID);
}
END_TEST

/* ---- assembly ------------------------------------------------------------------------------- */

START_TEST(csc_equals_dense_assembly)
{
  static const int degrees[] = {-1, 0, 2};
  static const frond_triangle tris[] = {FROND_TRIANGLE_BOTH, FROND_TRIANGLE_LOWER,
                                        FROND_TRIANGLE_UPPER};
  const frond_index n = 700;
  double *xy = clustered_sites(n, 3);
  const double c = 0.08;
  frond__grid *g = NULL;
  ck_assert_int_eq(frond__grid_create(&g, n, xy, 0.5 * c, NULL), FROND_OK);
  for (int di = 0; di < 3; di++) {
    frond__system s;
    memset(&s, 0, sizeof s);
    s.kernel = frond_kernel_wendland_c2;
    s.c = c;
    s.n = n;
    s.xy = xy;
    s.degree = degrees[di];
    s.npoly = frond_poly_count(s.degree);
    frond__frame_of(n, xy, &s.frame);
    s.grid = g;
    frond_index N = n + s.npoly;
    double *M = malloc(sizeof(double) * (size_t)(N * N));
    ck_assert_int_eq(frond__assemble(s.kernel, c, n, xy, s.degree, &s.frame, M, N, NULL), FROND_OK);
    for (int ti = 0; ti < 3; ti++) {
      frond_index *cp, *ri;
      double *v;
      ck_assert_int_eq(frond__assemble_csc(&s, tris[ti], &cp, &ri, &v, NULL), FROND_OK);
      /* every stored entry equals the dense one; every nonzero dense entry
       * of the triangle is stored, once, rows ascending */
      frond_index stored = 0;
      for (frond_index j = 0; j < N; j++) {
        frond_index prev = -1;
        for (frond_index p = cp[j]; p < cp[j + 1]; p++) {
          frond_index i = ri[p];
          REQUIRE(i > prev);
          prev = i;
          if (tris[ti] == FROND_TRIANGLE_LOWER) REQUIRE(i >= j);
          if (tris[ti] == FROND_TRIANGLE_UPPER) REQUIRE(i <= j);
          REQUIRE(fabs(v[p] - M[i + j * N]) <= 1e-15);
          stored++;
        }
      }
      frond_index want = 0;
      for (frond_index j = 0; j < N; j++)
        for (frond_index i = 0; i < N; i++) {
          if (tris[ti] == FROND_TRIANGLE_LOWER && i < j) continue;
          if (tris[ti] == FROND_TRIANGLE_UPPER && i > j) continue;
          if (M[i + j * N] != 0 || (i == j && i >= n)) want++; /* the zero polynomial diagonal */
        }
      REQUIRE_EQ(stored, want);
      free(cp);
      free(ri);
      free(v);
    }
    /* the row callbacks give the same rows */
    frond_matrix_rows rows;
    frond__system_rows(&s, &rows);
    ck_assert_ptr_null(rows.dense);
    frond_index pick[4] = {0, n / 2, n - 1, N - 1}, count[4], ptr[5] = {0};
    ck_assert_int_eq(rows.sparse_count(rows.ctx, 4, pick, count), FROND_OK);
    for (int k = 0; k < 4; k++) ptr[k + 1] = ptr[k] + count[k];
    frond_index *cols = malloc(sizeof(frond_index) * (size_t)ptr[4]);
    double *vals = malloc(sizeof(double) * (size_t)ptr[4]);
    ck_assert_int_eq(rows.sparse_fill(rows.ctx, 4, pick, ptr, cols, vals), FROND_OK);
    for (int k = 0; k < 4; k++) {
      frond_index i = pick[k], nz = 0;
      for (frond_index j = 0; j < N; j++) nz += M[i + j * N] != 0 || (i == j && i >= n);
      REQUIRE_EQ(count[k], nz);
      for (frond_index p = ptr[k]; p < ptr[k + 1]; p++) {
        if (p > ptr[k]) REQUIRE(cols[p] > cols[p - 1]);
        REQUIRE(fabs(vals[p] - M[i + cols[p] * N]) <= 1e-15);
      }
    }
    free(cols);
    free(vals);
    free(M);
  }
  frond__grid_destroy(&g);
  free(xy);
}
END_TEST

/* ---- the back ends against dense ------------------------------------------------------------ */

static double *franke_values(frond_index n, const double *xy)
{
  double *f = malloc(sizeof(double) * (size_t)n);
  for (frond_index i = 0; i < n; i++) f[i] = test_function(1, xy[2 * i], xy[2 * i + 1]);
  return f;
}

static double rel_diff(frond_index n, const double *a, const double *b)
{
  double num = 0, den = 0;
  for (frond_index i = 0; i < n; i++) {
    num = fmax(num, fabs(a[i] - b[i]));
    den = fmax(den, fabs(b[i]));
  }
  return num / den;
}

static frond_rbf *fit_with(const frond_solver *s, int degree, double c, frond_index n,
                           const double *xy, const double *f)
{
  frond_rbf *r = NULL;
  ck_assert_int_eq(frond_rbf_create(&r, frond_kernel_wendland_c2, NULL), FROND_OK);
  ck_assert_int_eq(frond_rbf_set_c(r, c), FROND_OK);
  ck_assert_int_eq(frond_rbf_set_degree(r, degree), FROND_OK);
  ck_assert_int_eq(frond_rbf_set_solver(r, s), FROND_OK);
  frond_status st = frond_rbf_fit(r, n, xy, 1, f);
  ck_assert_msg(st >= 0, "%s: %s", s->name, frond_rbf_last_message(r));
  return r;
}

/* The target: CHOLMOD agrees with dense Cholesky to 1e-8 relative on 4,000 sites. */
START_TEST(cholmod_matches_dense_cholesky)
{
  if (!cholmod()) {
    fprintf(stderr, "cholmod not built: skipped\n");
    return;
  }
  const frond_index n = 4000;
  double *xy = test_random_sites(n, 11), *f = franke_values(n, xy);
  /* about 100 sites per support */
  double c = sqrt(100.0 / (M_PI * (double)n));
  frond_rbf *a = fit_with(cholmod(), -1, c, n, xy, f);
  frond_rbf *b = fit_with(frond_solver_cholesky, -1, c, n, xy, f);
  frond_index na, nb;
  const double *ca = frond_rbf_coefficients(a, &na), *cb = frond_rbf_coefficients(b, &nb);
  ck_assert_int_eq(na, nb);
  double d = rel_diff(n, ca, cb);
  ck_assert_msg(d < 1e-8, "coefficients differ by %g", d);
  /* values and gradients at queries, over supports (cholmod) and as the dense fit does */
  enum { M = 500 };
  double *q = test_random_sites(M, 12), va[M], vb[M], ga[2 * M], gb[2 * M];
  ck_assert_int_eq(frond_rbf_eval(a, M, q, va, ga, NULL), FROND_OK);
  ck_assert_int_eq(frond_rbf_eval(b, M, q, vb, gb, NULL), FROND_OK);
  ck_assert_double_lt(rel_diff(M, va, vb), 1e-8);
  ck_assert_double_lt(rel_diff(2 * M, ga, gb), 1e-7);
  /* the report: nonzeros, fill, an rcond close to the dense estimate */
  frond_factor_info ia, ib;
  frond_rbf_factor_info(a, &ia);
  frond_rbf_factor_info(b, &ib);
  ck_assert_int_gt(ia.nnz, n);
  ck_assert_int_lt(ia.nnz, n * 130 / 2); /* one triangle of ~100 per column */
  ck_assert_int_gt(ia.nnz_factor, ia.nnz);
  ck_assert_double_gt(ia.fill, 1);
  ck_assert_ptr_nonnull(strstr(ia.method, "CHOLMOD"));
  ck_assert_msg(ia.rcond > 0.1 * ib.rcond && ia.rcond < 10 * ib.rcond, "rcond %g vs %g", ia.rcond,
                ib.rcond);
  frond_rbf_destroy(&a);
  frond_rbf_destroy(&b);
  free(q);
  free(xy);
  free(f);
}
END_TEST

/* UMFPACK takes the indefinite systems with polynomials; against dense LU. */
START_TEST(umfpack_matches_dense_lu)
{
  if (!umfpack()) {
    fprintf(stderr, "umfpack not built: skipped\n");
    return;
  }
  static const int degrees[] = {-1, 0, 1, 3};
  const frond_index n = 1500;
  double *xy = clustered_sites(n, 21), *f = franke_values(n, xy);
  double c = 0.12;
  frond_rbf *a = fit_with(umfpack(), degrees[_i], c, n, xy, f);
  frond_rbf *b = fit_with(frond_solver_lu, degrees[_i], c, n, xy, f);
  frond_index na, nb;
  const double *ca = frond_rbf_coefficients(a, &na), *cb = frond_rbf_coefficients(b, &nb);
  ck_assert_int_eq(na, nb);
  /* coefficients agree to what the conditioning allows, values at queries
   * (far better conditioned) to 1e-10 */
  double tol = 1e3 * 2.2e-16 / frond_rbf_rcond(b);
  ck_assert_msg(rel_diff(na, ca, cb) < tol, "degree %d: %g (tol %g)", degrees[_i],
                rel_diff(na, ca, cb), tol);
  enum { M = 400 };
  double *q = test_random_sites(M, 22), qa[M], qb[M];
  ck_assert_int_eq(frond_rbf_eval(a, M, q, qa, NULL, NULL), FROND_OK);
  ck_assert_int_eq(frond_rbf_eval(b, M, q, qb, NULL, NULL), FROND_OK);
  ck_assert_msg(rel_diff(M, qa, qb) < 1e-10, "degree %d: values %g", degrees[_i],
                rel_diff(M, qa, qb));
  free(q);
  /* exact at the sites */
  double *v = malloc(sizeof(double) * (size_t)n);
  ck_assert_int_eq(frond_rbf_eval(a, n, xy, v, NULL, NULL), FROND_OK);
  ck_assert_double_lt(rel_diff(n, v, f), 1e-9);
  free(v);
  frond_rbf_destroy(&a);
  frond_rbf_destroy(&b);
  free(xy);
  free(f);
}
END_TEST

/* Evaluation over supports equals the brute-force sum of every term. */
START_TEST(compact_eval_matches_brute_force)
{
  const frond_index n = 900;
  double *xy = clustered_sites(n, 31), *f = franke_values(n, xy);
  const frond_solver *s = umfpack() ? umfpack() : frond_solver_lu;
  frond_rbf *r = fit_with(s, 1, 0.1, n, xy, f);
  frond_index nc;
  const double *coef = frond_rbf_coefficients(r, &nc);
  enum { M = 300 };
  double *q = test_random_sites(M, 32), v[M], g[2 * M], l[M];
  ck_assert_int_eq(frond_rbf_eval(r, M, q, v, g, l), FROND_OK);
  const frond_kernel *k = frond_kernel_wendland_c2;
  /* the coefficients are those of the normalized frame */
  double cx, cy, sc, fs;
  frond_rbf_frame(r, &cx, &cy, &sc, &fs);
  const double cu = 0.1 / sc;
  for (int i = 0; i < M; i++) {
    double x = (q[2 * i] - cx) / sc, y = (q[2 * i + 1] - cy) / sc;
    double bv = 0, gx = 0, gy = 0, bl = 0;
    for (frond_index j = 0; j < n; j++) {
      double uj = (xy[2 * j] - cx) / sc, vj = (xy[2 * j + 1] - cy) / sc;
      double dx = x - uj, dy = y - vj, rr = sqrt(dx * dx + dy * dy);
      bv += coef[j] * k->phi(rr, cu);
      gx += coef[j] * k->dphi_over_r(rr, cu) * dx;
      gy += coef[j] * k->dphi_over_r(rr, cu) * dy;
      bl += coef[j] * k->lap(rr, cu);
    }
    bv = fs * (bv + coef[n] + coef[n + 1] * x + coef[n + 2] * y);
    gx = fs / sc * (gx + coef[n + 1]);
    gy = fs / sc * (gy + coef[n + 2]);
    bl = fs / (sc * sc) * bl;
    REQUIRE(fabs(v[i] - bv) <= 1e-12 * (1 + fabs(bv)));
    REQUIRE(fabs(g[2 * i] - gx) <= 1e-10 * (1 + fabs(gx)));
    REQUIRE(fabs(g[2 * i + 1] - gy) <= 1e-10 * (1 + fabs(gy)));
    REQUIRE(fabs(l[i] - bl) <= 1e-9 * (1 + fabs(bl)));
  }
  frond_rbf_destroy(&r);
  free(q);
  free(xy);
  free(f);
}
END_TEST

/* Several value sets share one factorization; a refit of new values reuses it. */
START_TEST(refit_values_reuses_the_factor)
{
  const frond_solver *s = cholmod() ? cholmod() : frond_solver_cholesky;
  const frond_index n = 1200;
  double *xy = test_random_sites(n, 41), *f = franke_values(n, xy);
  double *g = malloc(sizeof(double) * 2 * (size_t)n);
  for (frond_index i = 0; i < n; i++) {
    g[i] = f[i];
    g[n + i] = test_function(5, xy[2 * i], xy[2 * i + 1]);
  }
  frond_rbf *both = NULL;
  ck_assert_int_eq(frond_rbf_create(&both, frond_kernel_wendland_c2, NULL), FROND_OK);
  frond_rbf_set_c(both, 0.1);
  frond_rbf_set_degree(both, -1);
  frond_rbf_set_solver(both, s);
  ck_assert_int_ge(frond_rbf_fit(both, n, xy, 2, g), 0);
  frond_rbf *one = fit_with(s, -1, 0.1, n, xy, f);
  frond_index nb, no;
  const double *cb = frond_rbf_coefficients(both, &nb);
  ck_assert_int_eq(nb, 2 * n);
  /* the coefficients of the normalized frames: each fit's values' scale */
  double fb, fo;
  frond_rbf_frame(both, NULL, NULL, NULL, &fb);
  frond_rbf_frame(one, NULL, NULL, NULL, &fo);
  double *ub = malloc(sizeof(double) * 2 * (size_t)n), *uo = malloc(sizeof(double) * (size_t)n);
  for (frond_index i = 0; i < 2 * n; i++) ub[i] = fb * cb[i];
  const double *co = frond_rbf_coefficients(one, &no);
  for (frond_index i = 0; i < n; i++) uo[i] = fo * co[i];
  ck_assert_double_lt(rel_diff(n, ub, uo), 1e-12);
  double t_numeric;
  frond_factor_info info;
  frond_rbf_factor_info(one, &info);
  t_numeric = info.seconds_numeric;
  /* the second value set alone, through the first fit's factorization */
  ck_assert_int_ge(frond_rbf_refit_values(one, 1, g + n), 0);
  frond_rbf_factor_info(one, &info);
  ck_assert_int_eq(info.refactorizations, 0);
  ck_assert_double_eq(info.seconds_numeric, t_numeric);
  frond_rbf_frame(one, NULL, NULL, NULL, &fo);
  co = frond_rbf_coefficients(one, &no);
  for (frond_index i = 0; i < n; i++) uo[i] = fo * co[i];
  ck_assert_double_lt(rel_diff(n, uo, ub + n), 1e-12);
  free(ub);
  free(uo);
  double bad[2] = {NAN, 1};
  ck_assert_int_eq(frond_rbf_refit_values(one, 1, bad), FROND_ERR_INVALID);
  frond_rbf *fresh = NULL;
  frond_rbf_create(&fresh, NULL, NULL);
  ck_assert_int_eq(frond_rbf_refit_values(fresh, 1, f), FROND_ERR_STATE);
  frond_rbf_destroy(&fresh);
  frond_rbf_destroy(&one);
  frond_rbf_destroy(&both);
  free(g);
  free(xy);
  free(f);
}
END_TEST

/* The 1-D Laplacian-like tridiagonal matrix (SPD), as CSC with both triangles
 * or the lower one; scale changes its values, not its pattern. */
static void tridiag(frond_index n, double scale, frond_triangle tri, frond_index *cp,
                    frond_index *ri, double *v)
{
  frond_index p = 0;
  for (frond_index j = 0; j < n; j++) {
    cp[j] = p;
    if (j > 0 && tri != FROND_TRIANGLE_LOWER) ri[p] = j - 1, v[p++] = -scale;
    ri[p] = j, v[p++] = (2.0 + 0.01 * (double)j) * scale;
    if (j < n - 1 && tri != FROND_TRIANGLE_UPPER) ri[p] = j + 1, v[p++] = -scale;
  }
  cp[n] = p;
}

static frond_matrix csc(frond_index n, const frond_index *cp, const frond_index *ri,
                        const double *v, int symmetric, frond_triangle tri)
{
  frond_matrix A;
  memset(&A, 0, sizeof A);
  A.format = FROND_MATRIX_CSC;
  A.n = n;
  A.symmetric = symmetric;
  A.colptr = cp;
  A.rowind = ri;
  A.values = v;
  A.triangle = tri;
  return A;
}

/* Analyse once, factor twice (new values, same pattern): both solves right. */
START_TEST(refactor_same_pattern)
{
  const frond_solver *solvers[2] = {cholmod(), umfpack()};
  const frond_solver *s = solvers[_i];
  if (!s) return;
  enum { N = 200 };
  frond_index cp[N + 1], ri[3 * N];
  double v[3 * N], b[N], x[N];
  frond_triangle tri = s->flags & FROND_SOLVER_LOWER_ONLY ? FROND_TRIANGLE_LOWER : FROND_TRIANGLE_BOTH;
  tridiag(N, 1.0, tri, cp, ri, v);
  frond_matrix A = csc(N, cp, ri, v, 1, tri);
  frond_factor *f = NULL;
  frond_error err;
  ck_assert_int_eq(frond_factor_analyze(&f, s, &A, NULL, &err), FROND_OK);
  ck_assert_int_eq(frond_factor_solve(f, 1, b, N, &err), FROND_ERR_STATE);
  for (int round = 0; round < 2; round++) {
    double scale = round ? 4.0 : 1.0;
    tridiag(N, scale, tri, cp, ri, v);
    ck_assert_int_eq(frond_factor_numeric(f, &A, &err), FROND_OK);
    /* b = A * ones, so x = ones */
    for (int i = 0; i < N; i++)
      b[i] = scale * ((2.0 + 0.01 * i) - (i > 0) - (i < N - 1));
    memcpy(x, b, sizeof b);
    ck_assert_int_eq(frond_factor_solve(f, 1, x, N, &err), FROND_OK);
    for (int i = 0; i < N; i++) REQUIRE(fabs(x[i] - 1) < 1e-12);
  }
  frond_factor_info info;
  frond_factor_get_info(f, &info);
  ck_assert_int_eq(info.refactorizations, 1);
  ck_assert_int_eq(info.nnz, cp[N]);
  ck_assert_double_gt(info.rcond, 0);
  /* another pattern is refused */
  frond_index cp2[N + 1];
  memcpy(cp2, cp, sizeof cp2);
  cp2[N] -= 1;
  frond_matrix B = csc(N, cp2, ri, v, 1, tri);
  ck_assert_int_eq(frond_factor_numeric(f, &B, &err), FROND_ERR_INVALID);
  frond_factor_destroy(&f);
}
END_TEST

START_TEST(orderings_take_effect)
{
  if (!cholmod()) return;
  static const char *names[] = {"amd", "metis", "nesdis", "natural"};
  enum { N = 300 };
  frond_index cp[N + 1], ri[3 * N];
  double v[3 * N];
  tridiag(N, 1.0, FROND_TRIANGLE_LOWER, cp, ri, v);
  frond_matrix A = csc(N, cp, ri, v, 1, FROND_TRIANGLE_LOWER);
  for (int k = 0; k < 4; k++) {
    frond_solver_options o;
    frond_solver_options_default(&o);
    ck_assert_int_eq(frond_solver_options_set(&o, "ordering", names[k], NULL), FROND_OK);
    ck_assert_int_eq(frond_solver_options_check(&o, cholmod(), NULL), FROND_OK);
    ck_assert_int_eq(frond_solver_options_check(&o, frond_solver_lu, NULL), FROND_ERR_INVALID);
    frond_factor *f = NULL;
    ck_assert_int_eq(frond_factor_create(&f, cholmod(), &A, &o, NULL), FROND_OK);
    frond_factor_info info;
    frond_factor_get_info(f, &info);
    ck_assert_msg(strstr(info.method, names[k]), "%s: %s", names[k], info.method);
    frond_factor_destroy(&f);
  }
  frond_solver_options o;
  frond_solver_options_default(&o);
  frond_error err;
  ck_assert_int_eq(frond_solver_options_set(&o, "cholmod.supernodal", "yes", NULL), FROND_OK);
  frond_factor *f = NULL;
  ck_assert_int_eq(frond_factor_create(&f, cholmod(), &A, &o, NULL), FROND_OK);
  frond_factor_info info;
  frond_factor_get_info(f, &info);
  ck_assert_ptr_nonnull(strstr(info.method, "supernodal"));
  frond_factor_destroy(&f);
  ck_assert_int_eq(frond_solver_options_set(&o, "cholmod.supernodal", "no", NULL), FROND_OK);
  ck_assert_int_eq(frond_factor_create(&f, cholmod(), &A, &o, NULL), FROND_OK);
  frond_factor_get_info(f, &info);
  ck_assert_ptr_nonnull(strstr(info.method, "simplicial"));
  frond_factor_destroy(&f);
  ck_assert_int_eq(frond_solver_options_set(&o, "cholmod.supernodal", "maybe", &err),
                   FROND_ERR_INVALID);
  if (umfpack()) {
    frond_solver_options_default(&o);
    frond_solver_options_set(&o, "ordering", "nesdis", NULL);
    tridiag(N, 1.0, FROND_TRIANGLE_BOTH, cp, ri, v);
    frond_matrix B = csc(N, cp, ri, v, 1, FROND_TRIANGLE_BOTH);
    ck_assert_int_eq(frond_factor_create(&f, umfpack(), &B, &o, &err), FROND_ERR_INVALID);
    ck_assert_ptr_nonnull(strstr(err.message, "ordering"));
    ck_assert_ptr_null(f);
  }
}
END_TEST

/* Geometric nested dissection: a permutation; the default for positioned
 * matrices; refused without positions. */
START_TEST(geometric_ordering)
{
  const frond_index n = 5000;
  double *xy = clustered_sites(n, 51);
  frond_index *perm = malloc(sizeof(frond_index) * (size_t)n), *block = malloc(sizeof(frond_index) * (size_t)n);
  char *seen = calloc((size_t)n, 1);
  ck_assert_int_eq(frond__geometric_nd(n, xy, 0.02, perm, block, NULL), FROND_OK);
  for (frond_index k = 0; k < n; k++) {
    REQUIRE(perm[k] >= 0 && perm[k] < n && !seen[perm[k]]);
    seen[perm[k]] = 1;
    if (k > 0) REQUIRE(block[perm[k]] >= block[perm[k - 1]]); /* parts in order */
  }
  /* a separator cuts: no site of an earlier part couples with a later
   * part's site... checked through the factor: cholmod's default fill */
  ck_assert_int_eq(frond__geometric_nd(n, xy, 0, perm, NULL, NULL), FROND_ERR_INVALID);
  free(seen);
  free(perm);
  free(block);
  if (cholmod()) {
    double *f = franke_values(n, xy);
    frond_rbf *r = fit_with(cholmod(), -1, 0.03, n, xy, f);
    frond_factor_info info;
    frond_rbf_factor_info(r, &info);
    ck_assert_ptr_nonnull(strstr(info.method, "geometric"));
    /* and the fill is that of a nested dissection, not of no ordering */
    frond_rbf *a = NULL;
    frond_rbf_create(&a, frond_kernel_wendland_c2, NULL);
    frond_rbf_set_c(a, 0.03);
    frond_rbf_set_degree(a, -1);
    frond_rbf_set_solver(a, cholmod());
    frond_rbf_set_option(a, "ordering", "natural");
    ck_assert_int_ge(frond_rbf_fit(a, n, xy, 1, f), 0);
    frond_factor_info nat;
    frond_rbf_factor_info(a, &nat);
    ck_assert_msg(info.nnz_factor < nat.nnz_factor / 2, "geometric %lld, natural %lld",
                  (long long)info.nnz_factor, (long long)nat.nnz_factor);
    frond_rbf_destroy(&a);
    frond_rbf_destroy(&r);
    free(f);
    /* explicitly asked for without positions */
    enum { N = 50 };
    frond_index cp[N + 1], ri[3 * N];
    double v[3 * N];
    tridiag(N, 1.0, FROND_TRIANGLE_LOWER, cp, ri, v);
    frond_matrix A = csc(N, cp, ri, v, 1, FROND_TRIANGLE_LOWER);
    frond_solver_options o;
    frond_solver_options_default(&o);
    frond_solver_options_set(&o, "ordering", "geometric", NULL);
    frond_factor *fac = NULL;
    frond_error err;
    ck_assert_int_eq(frond_factor_create(&fac, cholmod(), &A, &o, &err), FROND_ERR_INVALID);
    ck_assert_ptr_nonnull(strstr(err.message, "positions"));
  }
  free(xy);
}
END_TEST

/* Bad sparse input: each a clear error, never an answer. */
START_TEST(bad_sparse_input)
{
  frond_error err;
  frond_factor *f = NULL;
  /* a singular matrix: two equal columns */
  frond_index cp[4] = {0, 2, 4, 5}, ri[5] = {0, 1, 0, 1, 2};
  double v[5] = {1, 2, 1, 2, 3};
  frond_matrix S = csc(3, cp, ri, v, 0, FROND_TRIANGLE_BOTH);
  if (umfpack()) {
    ck_assert_int_eq(frond_factor_create(&f, umfpack(), &S, NULL, &err), FROND_ERR_SINGULAR);
    ck_assert_ptr_nonnull(strstr(err.message, "singular"));
    ck_assert_ptr_null(f);
    /* nearly singular: refused as singular to working precision */
    double w[5] = {1, 2, 1, 2 + 1e-17, 3};
    frond_matrix T = csc(3, cp, ri, w, 0, FROND_TRIANGLE_BOTH);
    ck_assert_int_lt(frond_factor_create(&f, umfpack(), &T, NULL, &err), 0);
    ck_assert_ptr_null(f);
  }
  if (cholmod()) {
    /* an indefinite symmetric matrix [[1 2][2 1]] */
    frond_index cq[3] = {0, 2, 3}, rq[3] = {0, 1, 1};
    double vq[3] = {1, 2, 1};
    frond_matrix I = csc(2, cq, rq, vq, 1, FROND_TRIANGLE_LOWER);
    ck_assert_int_eq(frond_factor_create(&f, cholmod(), &I, NULL, &err), FROND_ERR_NOT_POSDEF);
    ck_assert_ptr_nonnull(strstr(err.message, "positive definite"));
    ck_assert_ptr_null(f);
    /* not flagged symmetric */
    I.symmetric = 0;
    I.triangle = FROND_TRIANGLE_BOTH;
    ck_assert_int_eq(frond_factor_create(&f, cholmod(), &I, NULL, &err), FROND_ERR_UNSUPPORTED);
    /* a kernel without compact support: refused with the reason */
    double xy[8] = {0, 0, 1, 0, 0, 1, 1, 1}, fv[4] = {1, 2, 3, 4};
    frond_rbf *r = NULL;
    frond_rbf_create(&r, frond_kernel_mq, NULL);
    frond_rbf_set_solver(r, cholmod());
    ck_assert_int_eq(frond_rbf_fit(r, 4, xy, 1, fv), FROND_ERR_UNSUPPORTED);
    ck_assert_ptr_nonnull(strstr(frond_rbf_last_message(r), "compact support"));
    /* a compact kernel with polynomials is not SPD */
    frond_rbf_set_kernel(r, frond_kernel_wendland_c2);
    frond_rbf_set_degree(r, 1);
    ck_assert_int_eq(frond_rbf_fit(r, 4, xy, 1, fv), FROND_ERR_NOT_POSDEF);
    ck_assert_ptr_nonnull(strstr(frond_rbf_last_message(r), "umfpack"));
    frond_rbf_destroy(&r);
  }
  /* malformed CSC: rows out of order, out of range, a non-finite value,
   * an entry outside the stored triangle */
  const frond_solver *s = umfpack() ? umfpack() : cholmod();
  if (!s) return;
  frond_index cb[3] = {0, 2, 3}, rb[3] = {1, 0, 1};
  double vb[3] = {2, 1, 2};
  frond_matrix B = csc(2, cb, rb, vb, 1, FROND_TRIANGLE_BOTH);
  ck_assert_int_eq(frond_factor_create(&f, s, &B, NULL, &err), FROND_ERR_INVALID);
  ck_assert_ptr_nonnull(strstr(err.message, "ascending"));
  rb[0] = 0, rb[1] = 5;
  ck_assert_int_eq(frond_factor_create(&f, s, &B, NULL, &err), FROND_ERR_INVALID);
  ck_assert_ptr_nonnull(strstr(err.message, "out of range"));
  rb[1] = 1, vb[2] = INFINITY;
  ck_assert_int_eq(frond_factor_create(&f, s, &B, NULL, &err), FROND_ERR_INVALID);
  ck_assert_ptr_nonnull(strstr(err.message, "not finite"));
  if (cholmod()) {
    vb[2] = 2;
    frond_matrix L = csc(2, cb, rb, vb, 1, FROND_TRIANGLE_LOWER); /* (0,1) is upper */
    frond_index cl[3] = {0, 1, 3}, rl[3] = {0, 0, 1};
    L.colptr = cl;
    L.rowind = rl;
    ck_assert_int_eq(frond_factor_create(&f, cholmod(), &L, NULL, &err), FROND_ERR_INVALID);
    ck_assert_ptr_nonnull(strstr(err.message, "triangle"));
  }
  ck_assert_ptr_null(f);
}
END_TEST

static Suite *suite(void)
{
  Suite *s = suite_create("sparse");
  TCase *t = tcase_create("sparse");
  tcase_set_timeout(t, 120);
  tcase_add_loop_test(t, radius_matches_brute_force, 0, 2);
  tcase_add_test(t, radius_degenerate);
  tcase_add_test(t, csc_equals_dense_assembly);
  tcase_add_test(t, cholmod_matches_dense_cholesky);
  tcase_add_loop_test(t, umfpack_matches_dense_lu, 0, 4);
  tcase_add_test(t, compact_eval_matches_brute_force);
  tcase_add_test(t, refit_values_reuses_the_factor);
  tcase_add_loop_test(t, refactor_same_pattern, 0, 2);
  tcase_add_test(t, orderings_take_effect);
  tcase_add_test(t, geometric_ordering);
  tcase_add_test(t, bad_sparse_input);
  suite_add_tcase(s, t);
  return s;
}

int main(void) { return test_run_suite(suite()); }
