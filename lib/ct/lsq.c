/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Vertex gradients by local weighted least squares, after R. J. Renka, "Multivariate
 * interpolation of large sets of scattered data", ACM TOMS 14 (1988) 139-148
 * (QSHEP2D's nodal functions): at vertex i the quadratic
 *
 *   q(x, y) = f_i + a dx + b dy + c dx^2 + d dx dy + e dy^2,   (dx, dy) = (x, y) - p_i,
 *
 * which takes the vertex's own value exactly, is fitted to its k nearest other
 * vertices with weights ((R - d)/(R d))^2, where d is the distance to p_i and R
 * lies just beyond the k-th distance; the gradient is (a, b).  The fit is exact
 * for quadratics.  Where the stencil cannot tell the quadratic terms apart
 * (neighbours nearly on a line or a conic through p_i, as on two rows of a thin
 * strip) it falls back to the linear fit.  Where even that is undetermined
 * (every neighbour on one line through p_i, as beside a row of collinear
 * sites) the nearest vertex adjacent to p_i off that line joins the linear
 * fit: some triangle at p_i is not flat, so one exists, and the fit then
 * reproduces planes whatever the triangulation.
 *
 * Neighbours are found by a best-first search of the vertex adjacency: in a
 * Delaunay triangulation the (j+1)-th nearest neighbour of a site is adjacent
 * to the site itself or to one of its j nearest (Dickerson, Drysdale and Sack,
 * 1992), so expanding the nearest unvisited candidate finds the k nearest in
 * O(k log k) expected time; on other triangulations the same search gives
 * near neighbours, which is all the fit needs. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "core/internal.h"
#include "gradient_impl.h"
#include "mesh/mesh_impl.h"

#define DEFAULT_NEIGHBORS 12
#define MIN_NEIGHBORS 5 /* unknowns of the quadratic */
#define NCOEF 5

/* R over the k-th distance: the k-th neighbour keeps a small weight (1/100
 * of the weight at distance R/2) instead of Renka's zero, so that k is the
 * number of points that count. */
#define RADIUS_FACTOR 1.1

/* Smallest acceptable reciprocal condition of the column-scaled quadratic
 * fit (|R_55 / R_11| of the pivoted QR).  The fitting error of a smooth
 * non-quadratic function is amplified by about its inverse, so this stops
 * well short of rounding trouble.  Measured on 12-point stencils: uniform
 * random sites and lattices 0.1 and more, random sites in a 1 x 1e-3 strip
 * 0.02 and more, in a 1 x 1e-6 strip 2e-4 and more; two rows of a strip (no
 * curvature across it can be seen) give rounding-level values. */
#define QUAD_RCOND 1e-4

/* Below this eigenvalue ratio the linear fit's 2x2 normal matrix is treated
 * as rank one (every neighbour on one line through p_i). */
#define RANK_TOL 1e-12

/* Fewer vertices than this are not worth the threads. */
#define PARALLEL_MIN 2048


/* One thread's scratch: search state and the fitting matrix. */
typedef struct workspace {
  unsigned char *seen; /* n flags, all clear between vertices */
  frond_index *cand;   /* vertices flagged by the current search (to clear them) */
  double *cd2;         /* their squared distances */
  frond_index *heap;   /* positions in cand, a min-heap on cd2 */
  frond_index cap;     /* room in cand, cd2 and heap */
  frond_index *nbr;    /* the stencil, nearest first */
  double *dist;
  double *a, *rhs; /* k x NCOEF column-major, k */
} workspace;

static void workspace_free(workspace *w)
{
  free(w->seen);
  free(w->cand);
  free(w->cd2);
  free(w->heap);
  free(w->nbr);
  free(w->dist);
  free(w->a);
  free(w->rhs);
}

static int workspace_alloc(workspace *w, frond_index n, int k)
{
  memset(w, 0, sizeof *w);
  w->cap = 256;
  w->seen = frond__calloc_array(n, 1);
  w->cand = frond__malloc_array(w->cap, sizeof *w->cand);
  w->cd2 = frond__malloc_array(w->cap, sizeof *w->cd2);
  w->heap = frond__malloc_array(w->cap, sizeof *w->heap);
  w->nbr = frond__malloc_array(k + 1, sizeof *w->nbr);
  w->dist = frond__malloc_array(k + 1, sizeof *w->dist);
  /* room for one more neighbour: the linear fit's vertex off a line */
  w->a = frond__malloc_array((frond_index)(k + 1) * NCOEF, sizeof *w->a);
  w->rhs = frond__malloc_array(k + 1, sizeof *w->rhs);
  return w->seen && w->cand && w->cd2 && w->heap && w->nbr && w->dist && w->a && w->rhs;
}

/* Room for one more candidate; grows only around vertices of high degree. */
static int workspace_reserve(workspace *w, frond_index used)
{
  if (used < w->cap) return 1;
  frond_index cap = 2 * w->cap;
  frond_index *cand = realloc(w->cand, (size_t)cap * sizeof *cand);
  if (cand) w->cand = cand;
  double *cd2 = realloc(w->cd2, (size_t)cap * sizeof *cd2);
  if (cd2) w->cd2 = cd2;
  frond_index *heap = realloc(w->heap, (size_t)cap * sizeof *heap);
  if (heap) w->heap = heap;
  if (!cand || !cd2 || !heap) return 0;
  w->cap = cap;
  return 1;
}

static void heap_push(workspace *w, frond_index *size, frond_index c)
{
  frond_index h = (*size)++;
  while (h > 0) {
    frond_index up = (h - 1) / 2;
    if (w->cd2[w->heap[up]] <= w->cd2[c]) break;
    w->heap[h] = w->heap[up];
    h = up;
  }
  w->heap[h] = c;
}

static frond_index heap_pop(workspace *w, frond_index *size)
{
  frond_index top = w->heap[0], last = w->heap[--(*size)], h = 0;
  for (;;) {
    frond_index c = 2 * h + 1;
    if (c >= *size) break;
    if (c + 1 < *size && w->cd2[w->heap[c + 1]] < w->cd2[w->heap[c]]) c++;
    if (w->cd2[w->heap[c]] >= w->cd2[last]) break;
    w->heap[h] = w->heap[c];
    h = c;
  }
  if (*size > 0) w->heap[h] = last;
  return top;
}

/* Fill w->nbr and w->dist with the (up to) k nearest other vertices of i;
 * returns how many, or -1 when out of memory. */
static int nearest(workspace *w, const double *xy, const frond_index *start,
                   const frond_index *adj, frond_index i, int k)
{
  frond_index ncand = 0, size = 0;
  int found = 0, ok = 1;
  double x = xy[2 * i], y = xy[2 * i + 1];
  w->seen[i] = 1;
  frond_index from = i;
  for (;;) {
    for (frond_index a = start[from]; a < start[from + 1]; a++) {
      frond_index j = adj[a];
      if (w->seen[j]) continue;
      if (!workspace_reserve(w, ncand)) {
        ok = 0;
        break;
      }
      w->seen[j] = 1;
      double dx = xy[2 * j] - x, dy = xy[2 * j + 1] - y;
      w->cand[ncand] = j;
      w->cd2[ncand] = dx * dx + dy * dy;
      heap_push(w, &size, ncand++);
    }
    if (!ok || found == k || size == 0) break;
    frond_index c = heap_pop(w, &size);
    from = w->cand[c];
    /* a caller's triangulation may hold a copy of the site elsewhere: pass
     * through it, but it adds nothing to the fit */
    if (w->cd2[c] == 0) continue;
    w->nbr[found] = from;
    w->dist[found++] = sqrt(w->cd2[c]);
    if (found == k) break;
  }
  w->seen[i] = 0;
  for (frond_index c = 0; c < ncand; c++) w->seen[w->cand[c]] = 0;
  return ok ? found : -1;
}

/* Least squares min |A x - b| for the m x p column-major A (overwritten),
 * by Householder QR with column pivoting after scaling the columns to unit
 * length.  Returns the reciprocal condition estimate |R_pp / R_11|; x is
 * written only when it is at least rcond_min. */
static double qr_solve(double *A, double *b, int m, int p, double rcond_min, double *x)
{
  double scl[NCOEF], diag[NCOEF];
  int perm[NCOEF];
  for (int c = 0; c < p; c++) {
    double s = 0;
    for (int r = 0; r < m; r++) s += A[c * m + r] * A[c * m + r];
    scl[c] = s > 0 ? 1 / sqrt(s) : 0;
    for (int r = 0; r < m; r++) A[c * m + r] *= scl[c];
    perm[c] = c;
  }
  for (int j = 0; j < p; j++) {
    int best = j;
    double best_norm = -1;
    for (int c = j; c < p; c++) {
      double s = 0;
      for (int r = j; r < m; r++) s += A[c * m + r] * A[c * m + r];
      if (s > best_norm) {
        best_norm = s;
        best = c;
      }
    }
    if (best != j) {
      for (int r = 0; r < m; r++) {
        double t = A[j * m + r];
        A[j * m + r] = A[best * m + r];
        A[best * m + r] = t;
      }
      int t = perm[j];
      perm[j] = perm[best];
      perm[best] = t;
    }
    double *v = A + j * m, norm = sqrt(best_norm);
    if (norm == 0) return 0;
    double alpha = v[j] > 0 ? -norm : norm;
    v[j] -= alpha; /* v = x - alpha e_j, and |v|^2 = 2 norm (norm + |x_j|) */
    double vnorm2 = 2 * norm * (norm + fabs(v[j] + alpha));
    for (int c = j + 1; c < p; c++) {
      double *col = A + c * m, s = 0;
      for (int r = j; r < m; r++) s += v[r] * col[r];
      s *= 2 / vnorm2;
      for (int r = j; r < m; r++) col[r] -= s * v[r];
    }
    double s = 0;
    for (int r = j; r < m; r++) s += v[r] * b[r];
    s *= 2 / vnorm2;
    for (int r = j; r < m; r++) b[r] -= s * v[r];
    diag[j] = alpha;
  }
  double rcond = fabs(diag[p - 1] / diag[0]);
  if (!(rcond >= rcond_min)) return rcond;
  double z[NCOEF];
  for (int j = p - 1; j >= 0; j--) {
    double s = b[j];
    for (int c = j + 1; c < p; c++) s -= A[c * m + j] * z[c];
    z[j] = s / diag[j];
  }
  for (int j = 0; j < p; j++) x[perm[j]] = z[j] * scl[perm[j]];
  return rcond;
}

/* The linear weighted fit from the 2x2 normal equations (scaled coordinates
 * keep them well conditioned); rank one keeps only the seen direction,
 * (dir[0], dir[1]) when dir is not NULL.  Returns the rank: 2, 1 or 0. */
static int linear_fit(const double *du, const double *dv, const double *sw, const double *df,
                      int m, double g[2], double dir[2])
{
  double q0 = 0, q1 = 0, q2 = 0, r0 = 0, r1 = 0;
  for (int j = 0; j < m; j++) {
    double w = sw[j] * sw[j];
    q0 += w * du[j] * du[j];
    q1 += w * du[j] * dv[j];
    q2 += w * dv[j] * dv[j];
    r0 += w * du[j] * df[j];
    r1 += w * dv[j] * df[j];
  }
  double half_tr = 0.5 * (q0 + q2), dd = 0.5 * (q0 - q2);
  double rad = sqrt(dd * dd + q1 * q1), lmax = half_tr + rad, lmin = half_tr - rad;
  if (!(lmax > 0)) {
    g[0] = g[1] = 0;
    return 0;
  }
  if (lmin > RANK_TOL * lmax) {
    double det = q0 * q2 - q1 * q1;
    g[0] = (q2 * r0 - q1 * r1) / det;
    g[1] = (q0 * r1 - q1 * r0) / det;
    return 2;
  }
  {
    double vx = q1, vy = lmax - q0, wx = lmax - q2, wy = q1;
    if (wx * wx + wy * wy > vx * vx + vy * vy) {
      vx = wx;
      vy = wy;
    }
    double s = (vx * r0 + vy * r1) / (lmax * (vx * vx + vy * vy));
    g[0] = vx * s;
    g[1] = vy * s;
    if (dir) {
      double len = sqrt(vx * vx + vy * vy);
      dir[0] = vx / len, dir[1] = vy / len;
    }
  }
  return 1;
}

/* The vertex adjacent to i nearest to it among those off the line through
 * p_i along the unit vector dir (farther from it than a rounding-level
 * fraction of their distance), or -1. */
static frond_index off_line_neighbor(const double *xy, const frond_index *start,
                                     const frond_index *adj, frond_index i, const double dir[2])
{
  frond_index best = -1;
  double best_d2 = INFINITY, x = xy[2 * i], y = xy[2 * i + 1];
  for (frond_index a = start[i]; a < start[i + 1]; a++) {
    frond_index j = adj[a];
    double dx = xy[2 * j] - x, dy = xy[2 * j + 1] - y, d2 = dx * dx + dy * dy;
    double across = dx * dir[1] - dy * dir[0];
    if (d2 > 0 && across * across > 1e-20 * d2 && d2 < best_d2) best = j, best_d2 = d2;
  }
  return best;
}

/* The gradient at vertex i from its stencil of m neighbours in w (and,
 * when they lie on one line through p_i, a vertex adjacent to i off it). */
static void fit_vertex(workspace *w, const double *xy, const double *f, const frond_index *start,
                       const frond_index *adj, frond_index i, int m, double g[2])
{
  g[0] = g[1] = 0;
  if (m == 0) return; /* a vertex in no triangle: nothing to fit */
  /* lengths in units of the stencil radius, so every column is O(1) */
  double h = w->dist[m - 1], x = xy[2 * i], y = xy[2 * i + 1];
  double *du, *dv, *sw, *df;
  double *A = w->a, *b = w->rhs;
  if (m >= MIN_NEIGHBORS) {
    for (int j = 0; j < m; j++) {
      frond_index v = w->nbr[j];
      double u0 = (xy[2 * v] - x) / h, v0 = (xy[2 * v + 1] - y) / h, rho = w->dist[j] / h;
      double s = (RADIUS_FACTOR - rho) / (RADIUS_FACTOR * rho);
      A[j] = s * u0;
      A[m + j] = s * v0;
      A[2 * m + j] = s * u0 * u0;
      A[3 * m + j] = s * u0 * v0;
      A[4 * m + j] = s * v0 * v0;
      b[j] = s * (f[v] - f[i]);
    }
    double coef[NCOEF];
    if (qr_solve(A, b, m, NCOEF, QUAD_RCOND, coef) >= QUAD_RCOND) {
      g[0] = coef[0] / h;
      g[1] = coef[1] / h;
      return;
    }
  }
  /* the QR overwrote A: rebuild the linear data in its columns, which
   * have room for m + 1 rows */
  du = w->a, dv = w->a + (m + 1), sw = w->a + 2 * (m + 1), df = w->a + 3 * (m + 1);
  double dir[2];
  for (int pass = 0; pass < 2; pass++) {
    for (int j = 0; j < m; j++) {
      frond_index v = w->nbr[j];
      double rho = w->dist[j] / h;
      du[j] = (xy[2 * v] - x) / h;
      dv[j] = (xy[2 * v + 1] - y) / h;
      sw[j] = (RADIUS_FACTOR - rho) / (RADIUS_FACTOR * rho);
      df[j] = f[v] - f[i];
    }
    if (linear_fit(du, dv, sw, df, m, g, dir) != 1 || pass == 1) break;
    frond_index v = off_line_neighbor(xy, start, adj, i, dir);
    if (v < 0) break;
    /* the stencil's radius reaches the new vertex, which takes the
     * weight of the last neighbour */
    w->nbr[m] = v;
    w->dist[m] = hypot(xy[2 * v] - x, xy[2 * v + 1] - y);
    if (w->dist[m] > h) h = w->dist[m];
    m++;
  }
  g[0] /= h;
  g[1] /= h;
}

/* The n sites in the order of the serpentine rows of a bucket grid (about
 * two sites a cell), as order[r] = site and rank[site] = r.  The sites,
 * values and adjacency are copied in this order, so that consecutive
 * vertices share most of their neighbourhoods and a search finds them in
 * cache: on 10^5 sites given in random order it cuts the time threefold.
 * Returns 0 when out of memory. */
static int spatial_order(frond_index n, const double *xy, frond_index *order, frond_index *rank)
{
  frond_index *cell = rank; /* the cell of each site until the ranks are known */
  frond_index g = (frond_index)ceil(sqrt(0.5 * (double)n));
  if (g < 1) g = 1;
  frond_index *count = frond__calloc_array(g * g + 1, sizeof *count);
  if (!count) return 0;
  double b[4];
  frond__bbox(n, xy, b);
  double x0 = b[0], x1 = b[1], y0 = b[2], y1 = b[3];
  double sx = x1 > x0 ? (double)g / (x1 - x0) : 0, sy = y1 > y0 ? (double)g / (y1 - y0) : 0;
  for (frond_index i = 0; i < n; i++) {
    frond_index cx = (frond_index)((xy[2 * i] - x0) * sx);
    frond_index cy = (frond_index)((xy[2 * i + 1] - y0) * sy);
    if (cx >= g) cx = g - 1;
    if (cy >= g) cy = g - 1;
    if (cy % 2) cx = g - 1 - cx;
    cell[i] = cy * g + cx;
    count[cell[i] + 1]++;
  }
  for (frond_index c = 0; c < g * g; c++) count[c + 1] += count[c];
  for (frond_index i = 0; i < n; i++) order[count[cell[i]]++] = i;
  for (frond_index r = 0; r < n; r++) rank[order[r]] = r;
  free(count);
  return 1;
}

static frond_status lsq_estimate(const frond_gradient_problem *p, double *grad, double *mid,
                                 frond_error *err)
{
  (void)mid;
  if (!p || !p->mesh || !p->f || !grad)
    return frond__fail(err, FROND_ERR_INVALID, "lsq: NULL %s",
                       !p ? "problem" : !p->mesh ? "mesh" : !p->f ? "values" : "gradient output");
  if (p->neighbors < 0 || (p->neighbors > 0 && p->neighbors < MIN_NEIGHBORS))
    return frond__fail(err, FROND_ERR_INVALID,
                       "lsq: %d neighbours; a quadratic needs at least %d (0: %d)", p->neighbors,
                       MIN_NEIGHBORS, DEFAULT_NEIGHBORS);
  const frond_mesh *m = p->mesh;
  const double *f = p->f, *xy = frond_mesh_xy(m);
  frond_index n = frond_mesh_npoints(m);
  for (frond_index i = 0; i < n; i++)
    if (!isfinite(f[i]))
      return frond__fail(err, FROND_ERR_INVALID, "lsq: value %lld is not finite", (long long)i);
  int k = p->neighbors > 0 ? p->neighbors : DEFAULT_NEIGHBORS;
  if (k > n - 1) k = (int)(n - 1); /* small meshes: every other vertex */

  frond_index *order = frond__malloc_array(n, sizeof *order);
  frond_index *rank = frond__malloc_array(n, sizeof *rank);
  double *xs = frond__malloc_array(2 * n, sizeof *xs), *fs = frond__malloc_array(n, sizeof *fs);
  frond_index *start = NULL, *adj = NULL;
  int nthreads = 1;
#ifdef _OPENMP
  if (n >= PARALLEL_MIN) nthreads = omp_get_max_threads();
#endif
  workspace *ws = calloc((size_t)nthreads, sizeof *ws);
  int nomem = !order || !rank || !xs || !fs || !ws || !spatial_order(n, xy, order, rank) ||
              frond__mesh_vertex_adjacency(m, rank, &start, &adj) != FROND_OK;
  for (int t = 0; t < nthreads && !nomem; t++) nomem = !workspace_alloc(&ws[t], n, k);

  if (!nomem) {
    for (frond_index r = 0; r < n; r++) {
      xs[2 * r] = xy[2 * order[r]];
      xs[2 * r + 1] = xy[2 * order[r] + 1];
      fs[r] = f[order[r]];
    }
#ifdef _OPENMP
#pragma omp parallel for num_threads(nthreads) schedule(dynamic, 512)
#endif
    for (frond_index r = 0; r < n; r++) {
      int tid = 0;
#ifdef _OPENMP
      tid = omp_get_thread_num();
#endif
      workspace *w = &ws[tid];
      double *g = grad + 2 * order[r];
      int found = nearest(w, xs, start, adj, r, k);
      if (found < 0) {
#ifdef _OPENMP
#pragma omp atomic write
#endif
        nomem = 1;
        g[0] = g[1] = NAN;
        continue;
      }
      fit_vertex(w, xs, fs, start, adj, r, found, g);
    }
  }
  for (int t = 0; ws && t < nthreads; t++) workspace_free(&ws[t]);
  free(ws);
  free(order);
  free(rank);
  free(xs);
  free(fs);
  free(start);
  free(adj);
  if (nomem) return frond__fail(err, FROND_ERR_NOMEM, "lsq: out of memory");
  return FROND_OK;
}

const frond_gradient_estimator frond__gradient_lsq_desc = {
    .name = "lsq",
    .description = "local weighted quadratic least squares (Renka 1988)",
    .gives_midpoints = 0,
    .estimate = lsq_estimate,
};
