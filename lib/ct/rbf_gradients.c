/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* RBF gradient estimators for the Clough-Tocher schemes.
 *
 * rbf-global: one RBF through every node; vertex and edge-midpoint gradients
 * are those of the RBF, so every edge gets one midpoint gradient and the CT
 * surface is C1.
 *
 * rbf-local: the seed paper's local variant.  For each triangle, the nearest
 * `neighbors` (5) nodes to each vertex and to the centroid form a stencil of
 * about 20 nodes; a small RBF on it gives gradients at the triangle's vertices
 * and edge midpoints.  Neighbouring triangles' stencils differ, so their
 * estimates at a shared vertex or edge differ too, which would break C1.  We
 * resolve it by averaging: a vertex gets the mean of its triangles'
 * estimates, an edge midpoint the mean of its two triangles' estimates.  This
 * keeps the seed's stencils and cost (one small solve per triangle) and makes
 * the surface C1.  c comes from one run of the shape strategy over all nodes,
 * as in the seed, for up to global_c_max nodes; beyond that a dense run is out of
 * reach and c is the median of the strategy's choice on RIPPA_PATCHES patches
 * spread over the sites' box (rippa_triangles); per_patch_c runs it on every
 * patch. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "../neighbor/grid.h"
#include "../basis/basis.h"
#include "../solver/solver_impl.h"
#include "frond/rbf.h"
#include "gradient_impl.h"

enum { RIPPA_PATCHES = 64, STENCIL_SEEDS = 4 };

/* How far above tsvd.tol a patch's reciprocal condition must be for the
 * small LU to take it: the auto solver's margin (lib/solver/auto.c). */
#define LU_MARGIN 4.0

/* ---- shared configuration ------------------------------------------------------- */

static const frond_kernel *kernel_of(const frond_gradient_problem *p)
{
  return frond_rbf_settings_kernel(p->rbf);
}

static int degree_of(const frond_gradient_problem *p) { return frond_rbf_settings_degree(p->rbf); }

/* The patch systems are small and dense: the settings' solver when it takes
 * them serially, else the dense rank-revealing one. */
static const frond_solver *patch_solver(const frond_gradient_problem *p)
{
  const frond_solver *s = frond_rbf_settings_solver(p->rbf);
  if ((s->flags & FROND_SOLVER_DENSE) && !(s->flags & FROND_SOLVER_DISTRIBUTED)) return s;
  return frond_solver_find(FROND_SOLVER_DENSE | FROND_SOLVER_RANK_REVEALING,
                           FROND_SOLVER_DISTRIBUTED);
}

static const frond_solver_options *solver_opts_of(const frond_gradient_problem *p)
{
  return p->rbf ? &p->rbf->solver_opts : NULL;
}

/* The shape strategy of the settings (NULL: c fixed). */
static const frond_shape *shape_of(const frond_gradient_problem *p)
{
  return p->rbf ? p->rbf->shape : frond_shape_auto;
}

/* ---- rbf-global --------------------------------------------------------------------- */

typedef struct edge_list {
  const frond_mesh *m;
  frond_index count;
  double *xy;        /* midpoints */
  frond_index *slot; /* 2 per edge: 3t+k of both sides (-1 on the hull) */
} edge_list;

static void edge_collect(void *ctx, frond_index t, int k, frond_index t2, int k2)
{
  edge_list *e = ctx;
  const frond_index *tri = frond_mesh_triangles(e->m);
  const double *xy = frond_mesh_xy(e->m);
  frond_index a = tri[3 * t + (k + 1) % 3], b = tri[3 * t + (k + 2) % 3];
  e->xy[2 * e->count] = 0.5 * (xy[2 * a] + xy[2 * b]);
  e->xy[2 * e->count + 1] = 0.5 * (xy[2 * a + 1] + xy[2 * b + 1]);
  e->slot[2 * e->count] = 3 * t + k;
  e->slot[2 * e->count + 1] = t2 >= 0 ? 3 * t2 + k2 : -1;
  e->count++;
}

static frond_status rbf_global_estimate(const frond_gradient_problem *p, double *grad,
                                        double *mid, frond_error *err)
{
  frond_status st = frond__gradient_check(p, "rbf-global", err);
  if (st < 0) return st;
  const frond_mesh *m = p->mesh;
  frond_index n = frond_mesh_npoints(m), nt = frond_mesh_ntriangles(m);
  frond_rbf *r = NULL;
  st = frond_rbf_create(&r, NULL, err);
  if (st < 0) return st;
  if (p->rbf) st = frond_rbf_set_settings(r, p->rbf);
  frond_status warn = st >= 0 ? frond_rbf_fit(r, n, frond_mesh_xy(m), 1, p->f) : st;
  if (warn < 0) {
    frond__fail(err, warn, "rbf-global: %s", frond_rbf_last_message(r));
    frond_rbf_destroy(&r);
    return warn;
  }
  char note[FROND_MESSAGE_MAX];
  snprintf(note, sizeof note, "%s", frond_rbf_last_message(r));
  if (p->c_used) *p->c_used = kernel_of(p)->uses_c ? frond_rbf_c(r) : NAN;
  st = frond_rbf_eval(r, n, frond_mesh_xy(m), NULL, grad, NULL);
  if (st >= 0 && mid) {
    /* each edge once: the midpoint gradient must be the same from both sides */
    edge_list e = {m, 0, frond__malloc_array(2 * 3 * nt, sizeof(double)),
                   frond__malloc_array(2 * 3 * nt, sizeof(frond_index))};
    double *g = frond__malloc_array(2 * 3 * nt, sizeof(double));
    if (!e.xy || !e.slot || !g) st = FROND_ERR_NOMEM;
    if (st >= 0) {
      frond__for_each_edge(m, edge_collect, &e);
      st = frond_rbf_eval(r, e.count, e.xy, NULL, g, NULL);
    }
    for (frond_index i = 0; st >= 0 && i < e.count; i++)
      for (int side = 0; side < 2; side++) {
        frond_index s = e.slot[2 * i + side];
        if (s < 0) continue;
        mid[2 * s] = g[2 * i];
        mid[2 * s + 1] = g[2 * i + 1];
      }
    free(e.xy);
    free(e.slot);
    free(g);
  }
  if (st >= 0 && p->keep_rbf) *p->keep_rbf = r;
  else frond_rbf_destroy(&r);
  if (st < 0) return frond__fail(err, st, "rbf-global: %s", frond_strerror(st));
  if (warn > 0) frond__fail(err, warn, "rbf-global: %s", note);
  return warn;
}

const frond_gradient_estimator frond__gradient_rbf_global_desc = {
    .name = "rbf-global",
    .description = "one RBF through every node (the seed's global hybrid)",
    .gives_midpoints = 1,
    .estimate = rbf_global_estimate,
};

/* ---- rbf-local ------------------------------------------------------------------------ */

/* Scratch for one local fit, sized for the largest stencil. */
typedef struct local_work {
  int cap;           /* stencil capacity */
  frond_index *idx;  /* stencil node indices */
  double *sxy, *sf;  /* stencil sites and values */
  double *M, *B;     /* system and right-hand side */
  double *LU;        /* LU factors of M */
  int *piv;
  frond_index knn[FROND__KNN_MAX];
} local_work;

static void local_free(local_work *w)
{
  free(w->idx);
  free(w->sxy);
  free(w->sf);
  free(w->M);
  free(w->B);
  free(w->LU);
  free(w->piv);
}

static int local_alloc(local_work *w, int cap)
{
  memset(w, 0, sizeof *w);
  w->cap = cap;
  int N = cap + FROND__POLY_MAX;
  w->idx = malloc(sizeof(frond_index) * (size_t)cap);
  w->sxy = malloc(sizeof(double) * 2 * (size_t)cap);
  w->sf = malloc(sizeof(double) * (size_t)cap);
  w->M = malloc(sizeof(double) * (size_t)N * (size_t)N);
  w->B = malloc(sizeof(double) * (size_t)N);
  w->LU = malloc(sizeof(double) * (size_t)N * (size_t)N);
  w->piv = malloc(sizeof(int) * (size_t)N);
  return w->idx && w->sxy && w->sf && w->M && w->B && w->LU && w->piv;
}

/* Where stencils come from: the grid for the centroids, and each vertex's
 * nearest nodes found once (a vertex belongs to about six triangles). */
typedef struct stencil_source {
  const frond__grid *knn;
  int k;
  frond_index *vnn; /* k per vertex, -1 past the end when n < k */
} stencil_source;

static void source_free(stencil_source *src)
{
  free(src->vnn);
  src->vnn = NULL;
}

static frond_status source_init(stencil_source *src, const frond_mesh *m, const frond__grid *knn,
                                int k, frond_error *err)
{
  frond_index n = frond_mesh_npoints(m);
  const double *xy = frond_mesh_xy(m);
  src->knn = knn;
  src->k = k;
  src->vnn = frond__malloc_array(n * k, sizeof(frond_index));
  if (!src->vnn) return frond__fail(err, FROND_ERR_NOMEM, "rbf-local: out of memory");
#pragma omp parallel for schedule(static) if (n > 4096)
  for (frond_index i = 0; i < n; i++) {
    frond_index *row = src->vnn + i * k;
    int got = frond__grid_knn(knn, xy[2 * i], xy[2 * i + 1], k, row, NULL);
    for (int j = got; j < k; j++) row[j] = -1;
  }
  return FROND_OK;
}

static void stencil_add(local_work *w, int *len, const frond_index *cand, int count)
{
  for (int j = 0; j < count && cand[j] >= 0; j++) {
    int seen = 0;
    for (int q = 0; q < *len && !seen; q++) seen = w->idx[q] == cand[j];
    if (!seen && *len < w->cap) w->idx[(*len)++] = cand[j];
  }
}

/* The stencil of triangle t: nearest nodes of its vertices and centroid,
 * without repeats.  Returns its size. */
static int local_stencil(const frond_gradient_problem *p, const stencil_source *src,
                         frond_index t, local_work *w)
{
  const frond_index *tri = frond_mesh_triangles(p->mesh);
  const double *xy = frond_mesh_xy(p->mesh);
  int len = 0, k = src->k;
  double cx = 0, cy = 0;
  for (int v = 0; v < 3; v++) {
    frond_index i = tri[3 * t + v];
    stencil_add(w, &len, src->vnn + i * k, k);
    cx += xy[2 * i] / 3;
    cy += xy[2 * i + 1] / 3;
  }
  int got = frond__grid_knn(src->knn, cx, cy, k, w->knn, NULL);
  stencil_add(w, &len, w->knn, got);
  for (int j = 0; j < len; j++) {
    w->sxy[2 * j] = xy[2 * w->idx[j]];
    w->sxy[2 * j + 1] = xy[2 * w->idx[j] + 1];
    w->sf[j] = p->f[w->idx[j]];
  }
  return len;
}

/* frond__small_lu's factors of a symmetric patch matrix, for
 * frond__rcond_estimate's solves: A^-T = A^-1. */
typedef struct small_lu_ctx {
  const double *a;
  const int *piv;
  int N;
} small_lu_ctx;

static frond_status small_lu_solve_one(void *ctx, double *x, int transpose, frond_error *err)
{
  (void)transpose, (void)err;
  const small_lu_ctx *c = ctx;
  frond__small_lu_solve(c->N, c->a, c->piv, x);
  return FROND_OK;
}

/* Solve the patch system M x = [f; 0] into w->B by LU with partial pivoting
 * (lib/basis/small_lu.c: LAPACK's, called from OpenMP threads, hands even
 * these order-20 steps to OpenBLAS's own thread pool, which then fights
 * OpenMP's threads for the cores), when that gives what the configured
 * solver would: the reciprocal condition must be at least LU_MARGIN times
 * tsvd.tol, the auto solver's test, so that tsvd would have truncated
 * nothing.  Worse patches are common (Rippa's c spans many node spacings)
 * and LU's solutions of them are noise.  Returns -1, leaving the
 * patch to the configured solver, otherwise.  M is symmetric, so its
 * column-major array is also the row-major one small_lu takes. */
static int small_lu_solve(local_work *w, int N, int m, int np, double tol)
{
  double *a = w->LU;
  memcpy(a, w->M, sizeof(double) * (size_t)N * (size_t)N);
  if (frond__small_lu(N, a, w->piv) != 0) return -1;
  double anorm = 0, rcond = 0;
  for (int j = 0; j < N; j++) {
    double s = 0;
    for (int i = 0; i < N; i++) s += fabs(w->M[i + j * N]);
    anorm = fmax(anorm, s);
  }
  small_lu_ctx ctx = {a, w->piv, N};
  /* Hager and Higham's estimate, as LAPACK's dgecon: within a factor of 3
   * in practice; an allocation failure leaves the patch to the solver */
  if (frond__rcond_estimate(N, anorm, small_lu_solve_one, &ctx, &rcond, NULL) < 0 ||
      !(rcond >= LU_MARGIN * tol))
    return -1;
  double *x = w->B;
  memcpy(x, w->sf, sizeof(double) * (size_t)m);
  for (int i = 0; i < np; i++) x[m + i] = 0;
  frond__small_lu_solve(N, a, w->piv, x);
  return 0;
}

/* Fit the stencil's RBF and write its gradient at npt points pts into g.
 * The degree drops (to 0, then -1) when the stencil cannot carry it.  The
 * patch is fitted in its own normalized frame (sites in the unit box, c
 * with them, values of unit magnitude), as the global RBF is, so that the
 * gradients do not depend on the units; w's stencil sites and values are
 * overwritten by their normalized forms. */
static frond_status local_fit(const frond_gradient_problem *p, double c, double tol, int m,
                              local_work *w, int npt, const double *pts, double *g,
                              frond_error *err)
{
  const frond_kernel *k = kernel_of(p);
  frond__frame fr;
  frond__frame_of(m, w->sxy, &fr);
  frond__frame_apply(&fr, m, w->sxy, w->sxy);
  const frond__frame unit = {0, 0, 1};
  double fs = 0;
  for (int j = 0; j < m; j++) fs = fmax(fs, fabs(w->sf[j]));
  if (!(fs > 0)) fs = 1;
  for (int j = 0; j < m; j++) w->sf[j] /= fs;
  const double cu = c / fr.scale, gscale = fs / fr.scale;
  int degree = degree_of(p);
  while (degree >= 0 && frond__check_unisolvent(m, w->sxy, degree, &unit, NULL) < 0) degree--;
  int np = frond_poly_count(degree);
  frond_index N = m + np;
  frond_status st = frond__assemble(k, cu, m, w->sxy, degree, &unit, w->M, N, err);
  if (st < 0) return st;
  frond_matrix A = {.format = FROND_MATRIX_DENSE, .n = N, .symmetric = 1, .a = w->M, .lda = N};
  if (small_lu_solve(w, (int)N, m, np, tol) != 0) {
    /* singular or ill-conditioned for LU: the configured solver (auto by
     * default, which takes tsvd here), and the rank-revealing one when that
     * fails or warns */
    const frond_solver *s = patch_solver(p);
    frond_factor *f = NULL;
    st = frond_factor_create(&f, s, &A, solver_opts_of(p), err);
    if (!(s->flags & FROND_SOLVER_RANK_REVEALING) && st != FROND_OK) {
      frond_factor_destroy(&f);
      st = frond_factor_create(&f, frond_solver_find(FROND_SOLVER_DENSE | FROND_SOLVER_RANK_REVEALING,
                                                     FROND_SOLVER_DISTRIBUTED),
                               &A, solver_opts_of(p), err);
    }
    if (st < 0) return st;
    memcpy(w->B, w->sf, sizeof(double) * (size_t)m);
    for (int a = 0; a < np; a++) w->B[m + a] = 0;
    st = frond_factor_solve(f, 1, w->B, N, err);
    frond_factor_destroy(&f);
    if (st < 0) return st;
  }
  for (int q = 0; q < npt; q++) {
    double x = (pts[2 * q] - fr.cx) / fr.scale, y = (pts[2 * q + 1] - fr.cy) / fr.scale;
    double gx = 0, gy = 0;
    for (int j = 0; j < m; j++) {
      double dx = x - w->sxy[2 * j], dy = y - w->sxy[2 * j + 1];
      double d = k->dphi_over_r(sqrt(dx * dx + dy * dy), cu) * w->B[j];
      gx += d * dx;
      gy += d * dy;
    }
    if (np > 0) {
      double pu[FROND__POLY_MAX], pv[FROND__POLY_MAX];
      frond__poly_eval(degree, x, y, NULL, pu, pv, NULL);
      for (int a = 0; a < np; a++) {
        gx += w->B[m + a] * pu[a];
        gy += w->B[m + a] * pv[a];
      }
    }
    g[2 * q] = gscale * gx;
    g[2 * q + 1] = gscale * gy;
  }
  return FROND_OK;
}

/* Sort a stencil's sites (and values) by x, then y: the strategy's choice
 * on a patch then does not depend on the order in which its nodes came,
 * down to the rounding. */
static void stencil_sort(local_work *w, int len)
{
  for (int i = 1; i < len; i++)
    for (int j = i; j > 0; j--) {
      double *a = w->sxy + 2 * (j - 1), *b = w->sxy + 2 * j;
      if (a[0] < b[0] || (a[0] == b[0] && a[1] <= b[1])) break;
      double t0 = a[0], t1 = a[1], tf = w->sf[j - 1];
      a[0] = b[0], a[1] = b[1], w->sf[j - 1] = w->sf[j];
      b[0] = t0, b[1] = t1, w->sf[j] = tf;
    }
}

/* The triangles whose patches give c past global_c_max, chosen by where they
 * are, not by their numbers (which follow the input's order): the sites'
 * box is cut into about RIPPA_PATCHES cells of its shape; each cell's centre
 * takes its nearest site, and that site the one of its triangles whose
 * centroid is nearest the centre.  For sites in general position (a unique
 * Delaunay triangulation and nearest neighbours) the choice, and so c, does
 * not depend on the order of the input.  Returns how many (distinct
 * sites; at least 1). */
static int rippa_triangles(const frond_mesh *m, const frond__grid *knn, frond_index *out)
{
  const frond_index n = frond_mesh_npoints(m), nt = frond_mesh_ntriangles(m);
  const double *xy = frond_mesh_xy(m);
  const frond_index *tri = frond_mesh_triangles(m);
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (frond_index i = 0; i < n; i++) {
    x0 = fmin(x0, xy[2 * i]), x1 = fmax(x1, xy[2 * i]);
    y0 = fmin(y0, xy[2 * i + 1]), y1 = fmax(y1, xy[2 * i + 1]);
  }
  /* gx columns by gy rows, gx / gy near the box's aspect; half widths, so
   * that nothing overflows even for sites at -1e308 and 1e308 */
  double w = x1 / 2 - x0 / 2, h = y1 / 2 - y0 / 2, aspect = w / h, size = fmax(w, h);
  if (!(size > 0)) size = 1;
  int gx = isfinite(aspect) ? (int)lround(sqrt(RIPPA_PATCHES * aspect)) : RIPPA_PATCHES;
  gx = gx < 1 ? 1 : gx > RIPPA_PATCHES ? RIPPA_PATCHES : gx;
  int gy = RIPPA_PATCHES / gx;
  frond_index site[RIPPA_PATCHES];
  double cx[RIPPA_PATCHES], cy[RIPPA_PATCHES], best[RIPPA_PATCHES];
  int got = 0;
  for (int r = 0; r < gy; r++)
    for (int c = 0; c < gx; c++) {
      double tx = (c + 0.5) / gx, ty = (r + 0.5) / gy;
      double x = x0 * (1 - tx) + x1 * tx, y = y0 * (1 - ty) + y1 * ty;
      frond_index i;
      if (frond__grid_knn(knn, x, y, 1, &i, NULL) < 1) continue;
      int seen = 0;
      for (int j = 0; j < got && !seen; j++) seen = site[j] == i;
      if (seen) continue;
      site[got] = i, cx[got] = x, cy[got] = y, best[got] = INFINITY, out[got] = -1;
      got++;
    }
  /* one pass over the triangles, a bit per site marking the chosen ones */
  unsigned char *mark = frond__calloc_array(n / 8 + 1, 1);
  for (int j = 0; mark && j < got; j++) mark[site[j] / 8] |= (unsigned char)(1u << (site[j] % 8));
  for (frond_index t = 0; t < nt; t++)
    for (int v = 0; v < 3; v++) {
      frond_index i = tri[3 * t + v];
      if (mark && !(mark[i / 8] & (1u << (i % 8)))) continue;
      for (int j = 0; j < got; j++)
        if (i == site[j]) {
          /* in half widths of the box, as above */
          const frond_index *T = tri + 3 * t;
          double mx = xy[2 * T[0]] / 3 + xy[2 * T[1]] / 3 + xy[2 * T[2]] / 3;
          double my = xy[2 * T[0] + 1] / 3 + xy[2 * T[1] + 1] / 3 + xy[2 * T[2] + 1] / 3;
          double dx = (mx / 2 - cx[j] / 2) / size, dy = (my / 2 - cy[j] / 2) / size;
          double d = dx * dx + dy * dy;
          if (d < best[j]) best[j] = d, out[j] = t;
        }
    }
  free(mark);
  int k = 0;
  for (int j = 0; j < got; j++)
    if (out[j] >= 0) out[k++] = out[j];
  if (k == 0) out[k++] = 0; /* a site on no triangle: cannot be, but the patch of triangle 0 */
  return k;
}

/* c for the local fits: see the file comment. */
static frond_status local_c(const frond_gradient_problem *p, const stencil_source *src, double *c,
                            frond_error *err)
{
  const frond_kernel *kern = kernel_of(p);
  if (!kern->uses_c) {
    *c = 0;
    return FROND_OK;
  }
  const frond_shape *shape = shape_of(p);
  if (!shape) {
    double cf = p->rbf->c;
    if (!(cf > 0) || !isfinite(cf))
      return frond__fail(err, FROND_ERR_INVALID, "rbf-local: c must be positive, got %g", cf);
    *c = cf;
    return FROND_OK;
  }
  frond_shape_problem sp;
  frond_shape_problem_init(&sp);
  sp.rbf = p->rbf;
  sp.nvalues = 1;
  frond_index n = frond_mesh_npoints(p->mesh);
  if (n <= p->global_c_max) {
    frond_shape_result res;
    sp.n = n;
    sp.xy = frond_mesh_xy(p->mesh);
    sp.values = p->f;
    frond_status st = frond_shape_choose(shape, &sp, &res, err);
    if (st < 0) return st;
    *c = res.c;
    return FROND_OK;
  }
  frond_index pt[RIPPA_PATCHES];
  int npatch = rippa_triangles(p->mesh, src->knn, pt);
  double cs[RIPPA_PATCHES];
#pragma omp parallel
  {
    local_work w;
    int ok = local_alloc(&w, STENCIL_SEEDS * src->k);
    frond_shape_problem q = sp;
#pragma omp for schedule(dynamic, 1)
    for (int i = 0; i < npatch; i++) {
      frond_shape_result res;
      cs[i] = NAN;
      if (!ok) continue;
      q.n = local_stencil(p, src, pt[i], &w);
      stencil_sort(&w, q.n);
      q.xy = w.sxy;
      q.values = w.sf;
      if (frond_shape_choose(shape, &q, &res, NULL) >= 0 && res.c > 0) cs[i] = res.c;
    }
    local_free(&w);
  }
  int got = 0;
  for (int i = 0; i < npatch; i++)
    if (cs[i] > 0) cs[got++] = cs[i];
  if (got == 0)
    return frond__fail(err, FROND_ERR_INVALID, "rbf-local: the %s strategy failed on every patch",
                       shape->name);
  for (int i = 1; i < got; i++) /* insertion sort for the median */
    for (int j = i; j > 0 && cs[j - 1] > cs[j]; j--) {
      double tmp = cs[j];
      cs[j] = cs[j - 1];
      cs[j - 1] = tmp;
    }
  *c = got % 2 ? cs[got / 2] : 0.5 * (cs[got / 2 - 1] + cs[got / 2]);
  return FROND_OK;
}

static frond_status rbf_local_estimate(const frond_gradient_problem *p, double *grad, double *mid,
                                       frond_error *err)
{
  frond_status st = frond__gradient_check(p, "rbf-local", err);
  if (st < 0) return st;
  const frond_mesh *m = p->mesh;
  const frond_index n = frond_mesh_npoints(m), nt = frond_mesh_ntriangles(m);
  const frond_index *tri = frond_mesh_triangles(m), *nb = frond_mesh_neighbors(m);
  const double *xy = frond_mesh_xy(m);
  int k = p->neighbors > 0 ? p->neighbors : 5;
  if (k > FROND__KNN_MAX) k = FROND__KNN_MAX;
  frond_solver_options so;
  frond__solver_options_resolve(solver_opts_of(p), &so);
  const double tol = so.tsvd_tol;
  frond__grid *knn = NULL;
  st = frond__grid_create(&knn, n, xy, 0, err);
  if (st < 0) return st;
  stencil_source src = {knn, k, NULL};
  st = source_init(&src, m, knn, k, err);
  double c = 0;
  if (st >= 0) st = local_c(p, &src, &c, err);
  if (st >= 0 && p->c_used)
    *p->c_used = kernel_of(p)->uses_c && !p->per_patch_c ? c : NAN;
  /* per triangle: gradients at its 3 vertices and 3 edge midpoints */
  double *tg = st >= 0 ? frond__malloc_array(12 * nt, sizeof(double)) : NULL;
  if (st >= 0 && !tg) st = frond__fail(err, FROND_ERR_NOMEM, "rbf-local: out of memory");
  int failed = 0;
  frond_error first = {FROND_OK, ""};
#pragma omp parallel if (nt > 64)
  {
    local_work w;
    memset(&w, 0, sizeof w);
    int ok = st >= 0 && local_alloc(&w, STENCIL_SEEDS * k);
#pragma omp for schedule(dynamic, 64)
    for (frond_index t = 0; t < nt; t++) {
      int stop;
#pragma omp atomic read
      stop = failed;
      if (!ok || stop) continue;
      double pts[12];
      for (int v = 0; v < 3; v++) {
        frond_index a = tri[3 * t + (v + 1) % 3], b = tri[3 * t + (v + 2) % 3], i = tri[3 * t + v];
        pts[2 * v] = xy[2 * i];
        pts[2 * v + 1] = xy[2 * i + 1];
        pts[6 + 2 * v] = 0.5 * (xy[2 * a] + xy[2 * b]);
        pts[6 + 2 * v + 1] = 0.5 * (xy[2 * a + 1] + xy[2 * b + 1]);
      }
      int len = local_stencil(p, &src, t, &w);
      double ct = c;
      frond_error e = {FROND_OK, ""};
      frond_status ts = FROND_OK;
      if (p->per_patch_c && shape_of(p) && kernel_of(p)->uses_c) {
        frond_shape_problem sp;
        frond_shape_result res;
        frond_shape_problem_init(&sp);
        sp.n = len, sp.xy = w.sxy, sp.nvalues = 1, sp.values = w.sf, sp.rbf = p->rbf;
        ts = frond_shape_choose(shape_of(p), &sp, &res, &e);
        if (ts >= 0) ct = res.c;
      }
      if (ts >= 0) ts = local_fit(p, ct, tol, len, &w, 6, pts, tg + 12 * t, &e);
      if (ts < 0) {
        if (e.code == FROND_OK) e.code = ts;
#pragma omp critical(frond_rbf_local)
        if (first.code == FROND_OK) {
          first = e;
          frond__error_prefix(&first, "rbf-local");
#pragma omp atomic write
          failed = 1;
        }
      }
    }
    local_free(&w);
    if (!ok && st >= 0) {
#pragma omp atomic write
      failed = 1;
    }
  }
  if (st >= 0 && failed) {
    st = first.code < 0 ? first.code : FROND_ERR_NOMEM;
    if (err) *err = first;
  }
  if (st >= 0) {
    /* average the triangles' estimates at shared vertices and edges: C1 */
    frond_index *count = frond__calloc_array(n, sizeof(frond_index));
    if (!count) st = frond__fail(err, FROND_ERR_NOMEM, "rbf-local: out of memory");
    for (frond_index i = 0; st >= 0 && i < 2 * n; i++) grad[i] = 0;
    for (frond_index t = 0; st >= 0 && t < nt; t++)
      for (int v = 0; v < 3; v++) {
        frond_index i = tri[3 * t + v];
        grad[2 * i] += tg[12 * t + 2 * v];
        grad[2 * i + 1] += tg[12 * t + 2 * v + 1];
        count[i]++;
      }
    for (frond_index i = 0; st >= 0 && i < n; i++)
      if (count[i] > 0) {
        grad[2 * i] /= (double)count[i];
        grad[2 * i + 1] /= (double)count[i];
      }
    free(count);
    for (frond_index t = 0; st >= 0 && mid && t < nt; t++)
      for (int e = 0; e < 3; e++) {
        frond_index u = nb[3 * t + e];
        double gx = tg[12 * t + 6 + 2 * e], gy = tg[12 * t + 6 + 2 * e + 1];
        if (u >= 0)
          for (int j = 0; j < 3; j++)
            if (nb[3 * u + j] == t) {
              gx = 0.5 * (gx + tg[12 * u + 6 + 2 * j]);
              gy = 0.5 * (gy + tg[12 * u + 6 + 2 * j + 1]);
            }
        mid[6 * t + 2 * e] = gx;
        mid[6 * t + 2 * e + 1] = gy;
      }
  }
  free(tg);
  source_free(&src);
  frond__grid_destroy(&knn);
  return st;
}

const frond_gradient_estimator frond__gradient_rbf_local_desc = {
    .name = "rbf-local",
    .description = "small RBFs on nearest-node stencils per triangle, averaged at shared "
                   "vertices and edges (the seed's local hybrid, made C1)",
    .gives_midpoints = 1,
    .estimate = rbf_local_estimate,
};
