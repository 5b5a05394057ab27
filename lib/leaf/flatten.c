/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Flattening a scan onto a parameter plane: the geodesic embedding
 * (geodesic.c) of every point; a coarse mesh of smoothed points,
 * triangulated in the embedding, flattened from its least-squares conformal
 * map by as-rigid-as-possible iterations (Sorkine and Alexa; Liu et al.'s
 * local/global parameterisation); every point mapped through it.  ARAP:
 * each triangle's
 * best rotation of its own shape in space, then the one sparse least-squares
 * solve that fits every triangle to its rotated shape, the cotangent
 * Laplacian factored once by the sparse Cholesky back end.  ARAP keeps
 * lengths, so areas and angles, as close as the surface allows: exactly on
 * developable surfaces (a rolled or folded blade), with the least stretch
 * on the rest.  The result is oriented and placed to match the leaf's
 * plane frame, so that a flat leaf's parameters are its plane coordinates. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "frond/mesh.h"
#include "frond/solver.h"
#include "leaf_impl.h"

enum { ARAP_ITERATIONS = 30, SMOOTH_K = 40 };
#define COARSE 2.5      /* the coarse mesh's vertices: at least this many spacings apart */
#define LONG_EDGE 3.0   /* triangles with a 3-D edge over this many median links go */
#define COT_MAX 100.0   /* cotangent weights clamped to [0, COT_MAX] */

/* A triangle's own shape: its vertices in an orthonormal frame of its
 * plane (x[0] at the origin, x[1] on the first axis). */
static int local_shape(const double *p0, const double *p1, const double *p2, double x[6])
{
  double e1[3], e2[3];
  for (int d = 0; d < 3; d++) e1[d] = p1[d] - p0[d], e2[d] = p2[d] - p0[d];
  double l1 = sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
  if (!(l1 > 0)) return -1;
  double a = (e2[0] * e1[0] + e2[1] * e1[1] + e2[2] * e1[2]) / l1;
  double c[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                 e1[0] * e2[1] - e1[1] * e2[0]};
  double b = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) / l1;
  if (!(b > 0)) return -1;
  x[0] = x[1] = 0, x[2] = l1, x[3] = 0, x[4] = a, x[5] = b;
  return 0;
}

/* Cotangent of the angle at vertex c of the triangle (a, b, c), in 2-D. */
static double cot_at(const double *a, const double *b, const double *c)
{
  double u[2] = {a[0] - c[0], a[1] - c[1]}, v[2] = {b[0] - c[0], b[1] - c[1]};
  double cr = fabs(u[0] * v[1] - u[1] * v[0]), dt = u[0] * v[0] + u[1] * v[1];
  double w = cr > 0 ? dt / cr : COT_MAX;
  return w < 0 ? 0 : w > COT_MAX ? COT_MAX : w;
}

typedef struct entry {
  frond_index r, c;
  double v;
} entry;

static int entry_cmp(const void *pa, const void *pb)
{
  const entry *a = pa, *b = pb;
  if (a->c != b->c) return a->c < b->c ? -1 : 1;
  return (a->r > b->r) - (a->r < b->r);
}

/* Entries (row >= column, repeats summed) as the lower triangle of a
 * symmetric positive definite CSC matrix of order nu; e is sorted. */
static frond_status csc_lower(entry *e, frond_index m, frond_index nu, frond_matrix *A,
                              frond_index **colptr, frond_index **rowind, double **values,
                              frond_error *err)
{
  qsort(e, (size_t)m, sizeof *e, entry_cmp);
  *colptr = frond__calloc_array(nu + 1, sizeof **colptr);
  *rowind = frond__malloc_array(m > 0 ? m : 1, sizeof **rowind);
  *values = frond__malloc_array(m > 0 ? m : 1, sizeof **values);
  if (!*colptr || !*rowind || !*values)
    return frond__fail(err, FROND_ERR_NOMEM, "out of memory in the flattening");
  frond_index nz = 0;
  for (frond_index k = 0; k < m; k++) {
    if (k > 0 && e[k].c == e[k - 1].c && e[k].r == e[k - 1].r) {
      (*values)[nz - 1] += e[k].v;
      continue;
    }
    (*rowind)[nz] = e[k].r;
    (*values)[nz++] = e[k].v;
    (*colptr)[e[k].c + 1]++;
  }
  for (frond_index c = 0; c < nu; c++) (*colptr)[c + 1] += (*colptr)[c];
  memset(A, 0, sizeof *A);
  A->format = FROND_MATRIX_CSC;
  A->n = nu;
  A->symmetric = 1;
  A->positive_definite = 1;
  A->colptr = *colptr;
  A->rowind = *rowind;
  A->values = *values;
  A->triangle = FROND_TRIANGLE_LOWER;
  return FROND_OK;
}

/* The sparse Cholesky back end (CHOLMOD, else UMFPACK's LU). */
static const frond_solver *sparse_solver(frond_error *err)
{
  const frond_solver *s = frond_solver_by_name("cholmod");
  if (!s) s = frond_solver_by_name("umfpack");
  if (!s)
    frond__fail(err, FROND_ERR_UNSUPPORTED,
                "flattening: needs a sparse direct solver (built without SuiteSparse)");
  return s;
}

/* The cotangent Laplacian of the triangles over their vertices but
 * `pinned` (unknowns renumbered by idx; -1 for it and for vertices in no
 * triangle, which keep their place), its
 * lower triangle in CSC; *w gets the weights of each triangle's edges
 * (opposite vertex k's edge in w[3t + k]). */
static frond_status laplacian(frond_index nv, frond_index nt, const frond_index *tri,
                              const double *shape, frond_index pinned, frond_index *idx,
                              frond_matrix *A, frond_index **colptr, frond_index **rowind,
                              double **values, double *w, frond_error *err)
{
  entry *e = frond__malloc_array(9 * nt + nv, sizeof *e);
  if (!e) return frond__fail(err, FROND_ERR_NOMEM, "out of memory in the flattening");
  frond_index m = 0, nu = 0;
  for (frond_index i = 0; i < nv; i++) idx[i] = -2; /* in no triangle */
  for (frond_index k = 0; k < 3 * nt; k++) idx[tri[k]] = 0;
  for (frond_index i = 0; i < nv; i++) idx[i] = i == pinned || idx[i] == -2 ? -1 : nu++;
  for (frond_index t = 0; t < nt; t++) {
    const double *x = shape + 6 * t;
    for (int k = 0; k < 3; k++) {
      int a = (k + 1) % 3, b = (k + 2) % 3;
      double wk = 0.5 * cot_at(x + 2 * a, x + 2 * b, x + 2 * k);
      w[3 * t + k] = wk;
      frond_index i = idx[tri[3 * t + a]], j = idx[tri[3 * t + b]];
      if (i >= 0) e[m++] = (entry){i, i, wk};
      if (j >= 0) e[m++] = (entry){j, j, wk};
      if (i >= 0 && j >= 0) e[m++] = (entry){i > j ? i : j, i > j ? j : i, -wk};
    }
  }
  /* a tiny diagonal shift keeps a vertex whose weights all clamped to 0
   * from making the matrix singular */
  for (frond_index i = 0; i < nu; i++) e[m++] = (entry){i, i, 1e-12};
  frond_status st = csc_lower(e, m, nu, A, colptr, rowind, values, err);
  free(e);
  return st;
}

/* Least-squares conformal map (Levy et al. 2002) of the triangles: the sum
 * over triangles of area |grad u rotated by 90 degrees - grad v|^2, each a
 * sum of squares of linear forms in the triangle's six unknowns (so the
 * matrix is positive semidefinite whatever the triangles' shapes), with two
 * vertices pinned where uv has them: the two farthest apart along uv's
 * first axis.  uv (2 nv) is updated at the triangles' vertices; the
 * triangles must be counter-clockwise in uv.  One sparse solve: on a flat
 * scan the map is exactly a similarity, so ARAP needs one round after it. */
static frond_status lscm(frond_index nv, frond_index nt, const frond_index *tri,
                         const double *shape, double *uv, frond_error *err)
{
  frond_index *idx = frond__malloc_array(nv, sizeof *idx), pin[2] = {-1, -1};
  entry *e = frond__malloc_array(36 * nt, sizeof *e);
  double *rhs = NULL, *values = NULL;
  frond_index *colptr = NULL, *rowind = NULL;
  frond_factor *f = NULL;
  frond_status st = FROND_OK;
  if (!idx || !e) {
    st = frond__fail(err, FROND_ERR_NOMEM, "out of memory in the flattening");
    goto done;
  }
  for (frond_index i = 0; i < nv; i++) idx[i] = -2;
  for (frond_index k = 0; k < 3 * nt; k++) {
    frond_index v = tri[k];
    idx[v] = 0;
    if (pin[0] < 0 || uv[2 * v] < uv[2 * pin[0]]) pin[0] = v;
    if (pin[1] < 0 || uv[2 * v] > uv[2 * pin[1]]) pin[1] = v;
  }
  frond_index nf = 0;
  for (frond_index i = 0; i < nv; i++) idx[i] = idx[i] == -2 || i == pin[0] || i == pin[1] ? -1 : nf++;
  rhs = frond__calloc_array(2 * (nf > 0 ? nf : 1), sizeof *rhs);
  if (!rhs) {
    st = frond__fail(err, FROND_ERR_NOMEM, "out of memory in the flattening");
    goto done;
  }
  frond_index m = 0;
  for (frond_index t = 0; t < nt; t++) {
    const double *x = shape + 6 * t;
    /* grad u = E^-T (u1 - u0, u2 - u0), E = [x1 - x0, x2 - x0] */
    double E[4] = {x[2] - x[0], x[4] - x[0], x[3] - x[1], x[5] - x[1]};
    double det = E[0] * E[3] - E[1] * E[2], area = 0.5 * fabs(det);
    double Ei[4] = {E[3] / det, -E[2] / det, -E[1] / det, E[0] / det}; /* E^-T, row-major */
    double G[2][3]; /* grad u = G (u0, u1, u2) */
    for (int r = 0; r < 2; r++) {
      G[r][1] = Ei[2 * r], G[r][2] = Ei[2 * r + 1], G[r][0] = -G[r][1] - G[r][2];
    }
    /* the two rows of (rot90 grad u - grad v): rot90 (a, b) = (-b, a) */
    double D[2][6];
    for (int k = 0; k < 3; k++) {
      D[0][k] = -G[1][k], D[0][3 + k] = -G[0][k];
      D[1][k] = G[0][k], D[1][3 + k] = -G[1][k];
    }
    const frond_index *v = tri + 3 * t;
    frond_index var[6]; /* unknown index or -1 (pinned); u first, then v */
    double known[6];
    for (int k = 0; k < 3; k++) {
      var[k] = idx[v[k]] >= 0 ? idx[v[k]] : -1;
      var[3 + k] = idx[v[k]] >= 0 ? nf + idx[v[k]] : -1;
      known[k] = uv[2 * v[k]], known[3 + k] = uv[2 * v[k] + 1];
    }
    for (int a = 0; a < 6; a++)
      for (int b = 0; b < 6; b++) {
        double q = area * (D[0][a] * D[0][b] + D[1][a] * D[1][b]);
        if (var[a] < 0) continue;
        if (var[b] < 0) rhs[var[a]] -= q * known[b];
        else if (var[a] >= var[b]) e[m++] = (entry){var[a], var[b], q};
      }
  }
  frond_matrix A;
  if ((st = csc_lower(e, m, 2 * nf, &A, &colptr, &rowind, &values, err)) != FROND_OK) goto done;
  const frond_solver *chol = sparse_solver(err);
  if (!chol) {
    st = FROND_ERR_UNSUPPORTED;
    goto done;
  }
  if ((st = frond_factor_create(&f, chol, &A, NULL, err)) < 0) goto done;
  if ((st = frond_factor_solve(f, 1, rhs, 2 * nf, err)) < 0) goto done;
  st = FROND_OK;
  for (frond_index i = 0; i < nv; i++)
    if (idx[i] >= 0) uv[2 * i] = rhs[idx[i]], uv[2 * i + 1] = rhs[nf + idx[i]];
done:
  frond_factor_destroy(&f);
  free(idx), free(e), free(rhs), free(values), free(colptr), free(rowind);
  return st;
}

/* The rotation closest to the 2x2 matrix S (row-major): angle of S's
 * rotational part. */
static void closest_rotation(const double S[4], double R[4])
{
  double th = atan2(S[2] - S[1], S[0] + S[3]), c = cos(th), s = sin(th);
  R[0] = c, R[1] = -s, R[2] = s, R[3] = c;
}

frond_status frond__leaf_arap(frond_index nv, const double *xyz, frond_index nt,
                              const frond_index *tri, double *uv, int *iterations,
                              frond_error *err)
{
  double *shape = frond__malloc_array(6 * nt, sizeof *shape), *w = frond__malloc_array(3 * nt, sizeof *w);
  double *rot = frond__malloc_array(4 * nt, sizeof *rot), *rhs = frond__malloc_array(2 * nv, sizeof *rhs);
  frond_index *idx = frond__malloc_array(nv, sizeof *idx), *colptr = NULL, *rowind = NULL;
  double *values = NULL;
  frond_factor *f = NULL;
  frond_status st = FROND_OK;
  *iterations = 0;
  if (!shape || !w || !rot || !rhs || !idx) {
    st = frond__fail(err, FROND_ERR_NOMEM, "out of memory in the flattening");
    goto done;
  }
  for (frond_index t = 0; t < nt; t++) {
    const frond_index *v = tri + 3 * t;
    if (local_shape(xyz + 3 * v[0], xyz + 3 * v[1], xyz + 3 * v[2], shape + 6 * t)) {
      st = frond__fail(err, FROND_ERR_INVALID, "flattening: triangle %lld is degenerate in space",
                       (long long)t);
      goto done;
    }
  }
  /* start from the conformal map: ARAP's rounds converge slowly from a
   * start far from the isometry */
  if ((st = lscm(nv, nt, tri, shape, uv, err)) != FROND_OK) goto done;
  const frond_index pinned = tri[0]; /* fixes the translation */
  frond_matrix A;
  if ((st = laplacian(nv, nt, tri, shape, pinned, idx, &A, &colptr, &rowind, &values, w, err)))
    goto done;
  const frond_solver *chol = sparse_solver(err);
  if (!chol) {
    st = FROND_ERR_UNSUPPORTED;
    goto done;
  }
  if ((st = frond_factor_create(&f, chol, &A, NULL, err)) < 0) goto done;
  st = FROND_OK;
  const frond_index nu = A.n;
  double prev = INFINITY;
  for (int it = 0; it < ARAP_ITERATIONS; it++) {
    /* local: each triangle's rotation; the energy of the current uv */
    double energy = 0;
    for (frond_index t = 0; t < nt; t++) {
      const frond_index *v = tri + 3 * t;
      const double *x = shape + 6 * t;
      double S[4] = {0, 0, 0, 0};
      for (int k = 0; k < 3; k++) {
        int a = (k + 1) % 3, b = (k + 2) % 3;
        double du[2] = {uv[2 * v[a]] - uv[2 * v[b]], uv[2 * v[a] + 1] - uv[2 * v[b] + 1]};
        double dx[2] = {x[2 * a] - x[2 * b], x[2 * a + 1] - x[2 * b + 1]};
        for (int r = 0; r < 2; r++)
          for (int c = 0; c < 2; c++) S[2 * r + c] += w[3 * t + k] * du[r] * dx[c];
      }
      closest_rotation(S, rot + 4 * t);
      const double *R = rot + 4 * t;
      for (int k = 0; k < 3; k++) {
        int a = (k + 1) % 3, b = (k + 2) % 3;
        double dx[2] = {x[2 * a] - x[2 * b], x[2 * a + 1] - x[2 * b + 1]};
        double ex = uv[2 * v[a]] - uv[2 * v[b]] - (R[0] * dx[0] + R[1] * dx[1]);
        double ey = uv[2 * v[a] + 1] - uv[2 * v[b] + 1] - (R[2] * dx[0] + R[3] * dx[1]);
        energy += w[3 * t + k] * (ex * ex + ey * ey);
      }
    }
    *iterations = it + 1;
    if (isfinite(prev) && energy <= prev && prev - energy <= 1e-9 * prev) break;
    prev = energy;
    /* global: L u = b, the pinned vertex's terms moved to the right */
    for (frond_index i = 0; i < 2 * nv; i++) rhs[i] = 0;
    for (frond_index t = 0; t < nt; t++) {
      const frond_index *v = tri + 3 * t;
      const double *x = shape + 6 * t, *R = rot + 4 * t;
      for (int k = 0; k < 3; k++) {
        int a = (k + 1) % 3, b = (k + 2) % 3;
        double dx[2] = {x[2 * a] - x[2 * b], x[2 * a + 1] - x[2 * b + 1]}, wk = w[3 * t + k];
        double g[2] = {wk * (R[0] * dx[0] + R[1] * dx[1]), wk * (R[2] * dx[0] + R[3] * dx[1])};
        frond_index i = idx[v[a]], j = idx[v[b]];
        for (int c = 0; c < 2; c++) {
          if (i >= 0) rhs[c * nu + i] += g[c] + (j < 0 ? wk * uv[2 * v[b] + c] : 0);
          if (j >= 0) rhs[c * nu + j] -= g[c] - (i < 0 ? wk * uv[2 * v[a] + c] : 0);
        }
      }
    }
    if ((st = frond_factor_solve(f, 2, rhs, nu, err)) < 0) goto done;
    st = FROND_OK;
    for (frond_index i = 0; i < nv; i++)
      if (idx[i] >= 0) uv[2 * i] = rhs[idx[i]], uv[2 * i + 1] = rhs[nu + idx[i]];
  }
done:
  frond_factor_destroy(&f);
  free(shape), free(w), free(rot), free(rhs), free(idx), free(colptr), free(rowind), free(values);
  return st;
}

/* ---- orientation and distortion -------------------------------------------------- */

/* Mirror uv when the coarse triangles' orientation in their parameters
 * cuv disagrees with their normals' side of the plane frame (+w up; cuvw
 * their corners' plane coordinates), by area; then the rotation and shift
 * that best match the n points' uv to their plane coordinates uvw
 * (Procrustes). */
static void orient(frond_index n, const double *uvw, frond_index nc, const double *cuvw,
                   frond_index nt, const frond_index *tri, const double *cuv, double *uv)
{
  (void)nc;
  double vote = 0;
  for (frond_index t = 0; t < nt; t++) {
    const frond_index *v = tri + 3 * t;
    const double *a = cuvw + 3 * v[0], *b = cuvw + 3 * v[1], *c = cuvw + 3 * v[2];
    double nz = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    double o = (cuv[2 * v[1]] - cuv[2 * v[0]]) * (cuv[2 * v[2] + 1] - cuv[2 * v[0] + 1]) -
               (cuv[2 * v[1] + 1] - cuv[2 * v[0] + 1]) * (cuv[2 * v[2]] - cuv[2 * v[0]]);
    vote += o > 0 ? nz : -nz;
  }
  if (vote < 0)
    for (frond_index i = 0; i < n; i++) uv[2 * i + 1] = -uv[2 * i + 1];
  double mu[2] = {0, 0}, mx[2] = {0, 0};
  for (frond_index i = 0; i < n; i++)
    for (int d = 0; d < 2; d++) mu[d] += uv[2 * i + d] / (double)n, mx[d] += uvw[3 * i + d] / (double)n;
  double sxx = 0, sxy = 0; /* the cross-covariance's rotation */
  for (frond_index i = 0; i < n; i++) {
    double p[2] = {uv[2 * i] - mu[0], uv[2 * i + 1] - mu[1]};
    double q[2] = {uvw[3 * i] - mx[0], uvw[3 * i + 1] - mx[1]};
    sxx += p[0] * q[0] + p[1] * q[1];
    sxy += p[0] * q[1] - p[1] * q[0];
  }
  double th = atan2(sxy, sxx), c = cos(th), s = sin(th);
  for (frond_index i = 0; i < n; i++) {
    double p[2] = {uv[2 * i] - mu[0], uv[2 * i + 1] - mu[1]};
    uv[2 * i] = mx[0] + c * p[0] - s * p[1];
    uv[2 * i + 1] = mx[1] + s * p[0] + c * p[1];
  }
}

typedef struct weighted {
  double v, w;
} weighted;

static int weighted_cmp(const void *pa, const void *pb)
{
  const weighted *a = pa, *b = pb;
  return (a->v > b->v) - (a->v < b->v);
}

/* The value below which a share q of the weight lies. */
static double weighted_quantile(weighted *x, frond_index n, double q)
{
  qsort(x, (size_t)n, sizeof *x, weighted_cmp);
  double total = 0, acc = 0;
  for (frond_index i = 0; i < n; i++) total += x[i].w;
  for (frond_index i = 0; i < n; i++)
    if ((acc += x[i].w) >= q * total) return x[i].v;
  return n ? x[n - 1].v : NAN;
}

static frond_status distortion(frond_index nt, const frond_index *tri, const double *xyz,
                               const double *uv, frond__flattening *s, frond_error *err)
{
  weighted *ar = frond__malloc_array(2 * (nt > 0 ? nt : 1), sizeof *ar), *an = ar + nt;
  if (!ar) return frond__fail(err, FROND_ERR_NOMEM, "out of memory in the flattening");
  double a3 = 0, a2 = 0;
  for (frond_index t = 0; t < nt; t++) {
    const frond_index *v = tri + 3 * t;
    double x[6];
    local_shape(xyz + 3 * v[0], xyz + 3 * v[1], xyz + 3 * v[2], x);
    /* J maps the triangle's own shape to its parameters: J X = U */
    double X[4] = {x[2], x[4], x[3], x[5]}; /* columns: edges 01 and 02 */
    double U[4] = {uv[2 * v[1]] - uv[2 * v[0]], uv[2 * v[2]] - uv[2 * v[0]],
                   uv[2 * v[1] + 1] - uv[2 * v[0] + 1], uv[2 * v[2] + 1] - uv[2 * v[0] + 1]};
    double det = X[0] * X[3] - X[1] * X[2];
    double Xi[4] = {X[3] / det, -X[1] / det, -X[2] / det, X[0] / det};
    double J[4] = {U[0] * Xi[0] + U[1] * Xi[2], U[0] * Xi[1] + U[1] * Xi[3],
                   U[2] * Xi[0] + U[3] * Xi[2], U[2] * Xi[1] + U[3] * Xi[3]};
    /* singular values of a 2x2 */
    double e = 0.5 * (J[0] + J[3]), f = 0.5 * (J[0] - J[3]), g = 0.5 * (J[2] + J[1]),
           h = 0.5 * (J[2] - J[1]);
    double q = hypot(e, h), r = hypot(f, g), s1 = q + r, s2 = fabs(q - r);
    double area = 0.5 * fabs(det);
    a3 += area;
    a2 += 0.5 * fabs(U[0] * U[3] - U[1] * U[2]);
    ar[t] = (weighted){fabs(log(s1 * s2)), area};
    an[t] = (weighted){s2 > 0 ? s1 / s2 - 1 : INFINITY, area};
  }
  s->area_distortion_p95 = weighted_quantile(ar, nt, 0.95);
  s->angle_distortion_p95 = weighted_quantile(an, nt, 0.95);
  s->area_distortion = weighted_quantile(ar, nt, 0.5);
  s->angle_distortion = weighted_quantile(an, nt, 0.5);
  s->area_ratio = a2 / a3;
  s->triangles = nt;
  free(ar);
  return FROND_OK;
}

/* ---- the flattening ------------------------------------------------------------ */

typedef struct tri_edge {
  frond_index a, b, t;
} tri_edge;

static int tri_edge_cmp(const void *pa, const void *pb)
{
  const tri_edge *x = pa, *y = pb;
  if (x->a != y->a) return x->a < y->a ? -1 : 1;
  if (x->b != y->b) return x->b < y->b ? -1 : 1;
  return (x->t > y->t) - (x->t < y->t);
}

static frond_index tri_root(frond_index *parent, frond_index i)
{
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

/* Keep the largest set of triangles joined through shared edges (a
 * piece hanging on by a vertex, or apart, would leave the solves
 * singular); *nt updated, tri compacted. */
static frond_status largest_piece(frond_index *nt, frond_index *tri, frond_error *err)
{
  frond_index n = *nt;
  tri_edge *e = frond__malloc_array(3 * n, sizeof *e);
  frond_index *parent = frond__malloc_array(n, sizeof *parent), *size = frond__calloc_array(n, sizeof *size);
  if (!e || !parent || !size) {
    free(e), free(parent), free(size);
    return frond__fail(err, FROND_ERR_NOMEM, "out of memory in the flattening");
  }
  for (frond_index t = 0; t < n; t++) {
    parent[t] = t;
    for (int k = 0; k < 3; k++) {
      frond_index a = tri[3 * t + k], b = tri[3 * t + (k + 1) % 3];
      e[3 * t + k] = (tri_edge){a < b ? a : b, a < b ? b : a, t};
    }
  }
  qsort(e, (size_t)(3 * n), sizeof *e, tri_edge_cmp);
  for (frond_index k = 1; k < 3 * n; k++)
    if (e[k].a == e[k - 1].a && e[k].b == e[k - 1].b) {
      frond_index x = tri_root(parent, e[k].t), y = tri_root(parent, e[k - 1].t);
      if (x != y) parent[x > y ? x : y] = x > y ? y : x;
    }
  frond_index big = 0;
  for (frond_index t = 0; t < n; t++) size[tri_root(parent, t)]++;
  for (frond_index t = 0; t < n; t++)
    if (size[t] > size[big]) big = t;
  frond_index w = 0;
  for (frond_index t = 0; t < n; t++)
    if (tri_root(parent, t) == big) memmove(tri + 3 * w++, tri + 3 * t, 3 * sizeof *tri);
  *nt = w;
  free(e), free(parent), free(size);
  return FROND_OK;
}

/* Each point moved onto the quadratic its k nearest neighbours in space
 * describe over their principal plane: a scan's noise can reach its
 * spacing (the shared soybean scans), and triangles of raw points would
 * be rough and skewed. */
static void smooth_positions(const frond__kdtree *t, frond_index n, const double *p, int k,
                             double *ps)
{
#pragma omp parallel for schedule(static) if (n > 4000)
  for (frond_index i = 0; i < n; i++) {
    frond_index idx[LEAF_KNN_MAX], id[LEAF_KNN_MAX];
    double loc[3 * LEAF_KNN_MAX], axes[9], v;
    int m = frond__kdtree_knn(t, p + 3 * i, k, idx, NULL);
    memcpy(ps + 3 * i, p + 3 * i, 3 * sizeof *ps);
    if (m < 6 || frond__leaf_local_axes(m, idx, p, axes) != 0) continue;
    const double *q = p + 3 * i;
    for (int j = 0; j < m; j++) {
      const double *r = p + 3 * idx[j];
      double d[3] = {r[0] - q[0], r[1] - q[1], r[2] - q[2]};
      for (int a = 0; a < 3; a++) loc[3 * j + a] = axes[3 * a] * d[0] + axes[3 * a + 1] * d[1] + axes[3 * a + 2] * d[2];
      id[j] = j;
    }
    if (frond__local_poly(loc, id, m, NULL, 0, 0, &v) < 0 || !isfinite(v)) continue;
    for (int a = 0; a < 3; a++) ps[3 * i + a] += v * axes[6 + a];
  }
}

typedef struct order_rec {
  double x[3];
  frond_index i;
} order_rec;

static int order_cmp(const void *pa, const void *pb)
{
  const order_rec *a = pa, *b = pb;
  for (int d = 0; d < 3; d++)
    if (a->x[d] != b->x[d]) return a->x[d] < b->x[d] ? -1 : 1;
  return (a->i > b->i) - (a->i < b->i);
}

/* The coarse mesh's vertices: points at least r apart, taken greedily in
 * the order of their coordinates (a property of the point set, not of its
 * order); their indices into *out, the count returned (-1: no memory). */
static frond_index coarse_vertices(const frond__kdtree *t, frond_index n, const double *p, double r,
                                   frond_index **out)
{
  order_rec *o = frond__malloc_array(n, sizeof *o);
  unsigned char *taken = calloc((size_t)n, 1);
  *out = frond__malloc_array(n, sizeof **out);
  if (!o || !taken || !*out) {
    free(o), free(taken), free(*out);
    *out = NULL;
    return -1;
  }
  for (frond_index i = 0; i < n; i++) memcpy(o[i].x, p + 3 * i, sizeof o[i].x), o[i].i = i;
  qsort(o, (size_t)n, sizeof *o, order_cmp);
  frond_index m = 0;
  for (frond_index k = 0; k < n; k++) {
    frond_index i = o[k].i, idx[64];
    double d2[64];
    int got = frond__kdtree_knn(t, p + 3 * i, 64, idx, d2), near = 0;
    for (int j = 0; j < got && !near; j++) near = taken[idx[j]] && d2[j] < r * r;
    if (near) continue;
    taken[i] = 1;
    (*out)[m++] = i;
  }
  free(o), free(taken);
  return m;
}

/* The points' parameters from the coarse mesh's: each point's triangle
 * found by locating its embedding among the coarse triangles' (or, for a
 * point in none, past a dropped triangle, a triangle at its nearest coarse
 * vertex), and the triangle's affine map applied to the point's (smoothed)
 * position in space projected on its plane: on a flat scan the parameters
 * are then exact, whatever the embedding's distortion. */
static frond_status map_points(frond_index n, const double *emb, const double *ps,
                               frond_index nc, const double *cemb, const double *cxyz,
                               const double *cuv, frond_index nt, const frond_index *tri,
                               double *uv, frond_error *err)
{
  frond_mesh *m = NULL;
  frond_locator *loc = NULL;
  frond__grid *g = NULL;
  frond_index *at = frond__malloc_array(nc, sizeof *at); /* a triangle at each vertex */
  frond_status st = FROND_OK;
  if (!at) return frond__fail(err, FROND_ERR_NOMEM, "out of memory in the flattening");
  for (frond_index v = 0; v < nc; v++) at[v] = -1;
  for (frond_index k = 0; k < 3 * nt; k++) at[tri[k]] = k / 3;
  if ((st = frond_mesh_from_triangles(&m, nc, cemb, nt, tri, err)) != FROND_OK) goto done;
  if ((st = frond_locator_create(&loc, m, err)) != FROND_OK) goto done;
  if ((st = frond__grid_create(&g, nc, cemb, 0, err)) != FROND_OK) goto done;
  for (frond_index i = 0; i < n; i++) {
    double b[3];
    const double *q = emb + 2 * i;
    frond_index k = frond_locate(loc, q[0], q[1], b);
    if (k < 0) { /* a triangle of the nearest vertex that has one */
      frond_index near[16];
      int got = frond__grid_knn(g, q[0], q[1], 16, near, NULL);
      for (int j = 0; j < got && k < 0; j++) k = at[near[j]];
      if (k < 0) k = 0;
    }
    const frond_index *v = tri + 3 * k;
    /* barycentric coordinates of the position projected on the triangle's
     * plane: the 2x2 normal equations of x - a = b1 (b - a) + b2 (c - a) */
    const double *a = cxyz + 3 * v[0], *pb = cxyz + 3 * v[1], *pc = cxyz + 3 * v[2], *x = ps + 3 * i;
    double e1[3], e2[3], r[3];
    for (int d = 0; d < 3; d++) e1[d] = pb[d] - a[d], e2[d] = pc[d] - a[d], r[d] = x[d] - a[d];
    double g11 = 0, g12 = 0, g22 = 0, h1 = 0, h2 = 0;
    for (int d = 0; d < 3; d++)
      g11 += e1[d] * e1[d], g12 += e1[d] * e2[d], g22 += e2[d] * e2[d], h1 += e1[d] * r[d],
          h2 += e2[d] * r[d];
    double det = g11 * g22 - g12 * g12;
    b[1] = (g22 * h1 - g12 * h2) / det;
    b[2] = (g11 * h2 - g12 * h1) / det;
    b[0] = 1 - b[1] - b[2];
    for (int d = 0; d < 2; d++)
      uv[2 * i + d] = b[0] * cuv[2 * v[0] + d] + b[1] * cuv[2 * v[1] + d] + b[2] * cuv[2 * v[2] + d];
  }
done:
  frond__grid_destroy(&g);
  frond_locator_destroy(&loc);
  frond_mesh_destroy(&m);
  free(at);
  return st;
}

frond_status frond__leaf_flatten(frond_index n, const double *uvw, double *uv,
                                 frond__flattening *stats, frond_error *err)
{
  memset(stats, 0, sizeof *stats);
  /* in units near the scan's size (a power of two: exact), from its centre,
   * so that squared distances neither underflow nor overflow */
  double c[3] = {0, 0, 0}, big = 0;
  for (frond_index i = 0; i < n; i++)
    for (int d = 0; d < 3; d++) c[d] += uvw[3 * i + d] / (double)n;
  for (frond_index i = 0; i < n; i++)
    for (int d = 0; d < 3; d++) big = fmax(big, fabs(uvw[3 * i + d] - c[d]));
  const int e = big > 0 ? -ilogb(big) : 0;
  double *p = frond__malloc_array(3 * n, sizeof *p), *ps = frond__malloc_array(3 * n, sizeof *ps);
  double *emb = frond__malloc_array(2 * n, sizeof *emb), *cxyz = NULL, *cemb = NULL, *cuv = NULL;
  frond__kdtree *t = NULL;
  frond_mesh *mesh = NULL;
  frond_index *keep = NULL, *cv = NULL, nt = 0, nc = 0;
  frond_status st = FROND_OK;
#define FLAT_NOMEM()                                                                              \
  do {                                                                                            \
    st = frond__fail(err, FROND_ERR_NOMEM, "out of memory in the flattening");                   \
    goto done;                                                                                    \
  } while (0)
  if (!p || !ps || !emb) FLAT_NOMEM();
  for (frond_index i = 0; i < n; i++)
    for (int d = 0; d < 3; d++) p[3 * i + d] = ldexp(uvw[3 * i + d] - c[d], e);
  if ((st = frond__kdtree_create(&t, n, p, err)) != FROND_OK) goto done;
  frond_index reached = 0;
  if ((st = frond__leaf_geodesic_embedding(t, n, p, emb, &reached, err)) != FROND_OK) goto done;
  if (reached < n) {
    st = frond__fail(err, FROND_ERR_INVALID,
                     "flattening: the scan is in pieces: %lld of its %lld points are not linked "
                     "to the rest by near neighbours",
                     (long long)(n - reached), (long long)n);
    goto done;
  }
  /* the coarse mesh: smoothed points COARSE spacings apart, their Delaunay
   * triangles in the embedding that are small in space */
  smooth_positions(t, n, p, SMOOTH_K, ps);
  double spacing = 0;
  {
    double *d1 = frond__malloc_array(n, sizeof *d1);
    if (!d1) FLAT_NOMEM();
    for (frond_index i = 0; i < n; i++) {
      frond_index two[2];
      double d2[2];
      d1[i] = frond__kdtree_knn(t, p + 3 * i, 2, two, d2) == 2 ? sqrt(d2[1]) : 0;
    }
    spacing = frond__median(d1, n);
    free(d1);
  }
  if ((nc = coarse_vertices(t, n, p, COARSE * spacing, &cv)) < 0) FLAT_NOMEM();
  cxyz = frond__malloc_array(3 * nc, sizeof *cxyz);
  cemb = frond__malloc_array(2 * nc, sizeof *cemb);
  cuv = frond__malloc_array(2 * nc, sizeof *cuv);
  if (!cxyz || !cemb || !cuv) FLAT_NOMEM();
  for (frond_index k = 0; k < nc; k++) {
    memcpy(cxyz + 3 * k, ps + 3 * cv[k], 3 * sizeof *cxyz);
    memcpy(cemb + 2 * k, emb + 2 * cv[k], 2 * sizeof *cemb);
  }
  if ((st = frond_mesh_delaunay(&mesh, nc, cemb, FROND_DELAUNAY_INCREMENTAL, err)) != FROND_OK)
    goto done;
  const frond_index mt = frond_mesh_ntriangles(mesh), *mtri = frond_mesh_triangles(mesh);
  double *len = frond__malloc_array(3 * mt, sizeof *len), *tmp = frond__malloc_array(3 * mt, sizeof *tmp);
  keep = frond__malloc_array(3 * mt, sizeof *keep);
  if (!len || !tmp || !keep) {
    free(len), free(tmp);
    FLAT_NOMEM();
  }
  for (frond_index k = 0; k < mt; k++)
    for (int a = 0; a < 3; a++) {
      const double *x = cxyz + 3 * mtri[3 * k + a], *y = cxyz + 3 * mtri[3 * k + (a + 1) % 3];
      len[3 * k + a] = hypot(hypot(x[0] - y[0], x[1] - y[1]), x[2] - y[2]);
    }
  memcpy(tmp, len, (size_t)(3 * mt) * sizeof *tmp);
  double limit = LONG_EDGE * frond__median(tmp, 3 * mt);
  free(tmp);
  for (frond_index k = 0; k < mt; k++) {
    const frond_index *v = mtri + 3 * k;
    double x[6];
    if (len[3 * k] <= limit && len[3 * k + 1] <= limit && len[3 * k + 2] <= limit &&
        local_shape(cxyz + 3 * v[0], cxyz + 3 * v[1], cxyz + 3 * v[2], x) == 0)
      memcpy(keep + 3 * nt++, v, 3 * sizeof *keep);
  }
  free(len);
  if (nt > 0 && (st = largest_piece(&nt, keep, err)) != FROND_OK) goto done;
  if (nt == 0) {
    st = frond__fail(err, FROND_ERR_INVALID, "flattening: no triangle of the scan is small in space");
    goto done;
  }
  memcpy(cuv, cemb, (size_t)(2 * nc) * sizeof *cuv);
  if ((st = frond__leaf_arap(nc, cxyz, nt, keep, cuv, &stats->iterations, err)) != FROND_OK)
    goto done;
  if ((st = distortion(nt, keep, cxyz, cuv, stats, err)) != FROND_OK) goto done;
  if ((st = map_points(n, emb, ps, nc, cemb, cxyz, cuv, nt, keep, uv, err)) != FROND_OK) goto done;
  for (frond_index i = 0; i < 2 * n; i++) uv[i] = ldexp(uv[i], -e);
  /* mirror and place: the coarse triangles' orientation against their
   * normals, in the unscaled frame */
  for (frond_index k = 0; k < 2 * nc; k++) cuv[k] = ldexp(cuv[k], -e);
  for (frond_index k = 0; k < nc; k++)
    for (int d = 0; d < 3; d++) cxyz[3 * k + d] = uvw[3 * cv[k] + d];
  orient(n, uvw, nc, cxyz, nt, keep, cuv, uv);
done:
#undef FLAT_NOMEM
  frond_mesh_destroy(&mesh);
  frond__kdtree_destroy(&t);
  free(p), free(ps), free(emb), free(keep), free(cv), free(cxyz), free(cemb), free(cuv);
  return st;
}
