/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* pu-rbf: partition of unity (Wendland 1999; Cavoretto and De Rossi's
 * RBF-PU).  The sites' bounding box is cut into the leaf cells of a
 * sliding-midpoint kd-tree (pu_tree.c: a few sites per cell, cells small
 * where the sites are dense), and each cell gets a patch: a disc about the
 * cell's centre, of radius R = max(overlap x the cell's half-diagonal, the
 * distance to its k-th nearest site), so that every point of the box lies
 * in at least one patch and every patch holds at least k sites.  On each
 * patch a local RBF interpolates its sites (PHS r^3 with cubics by
 * default, on at least 30 sites; any kernel, with c given or chosen per patch by the shape
 * strategy, Rippa's for MQ), in the patch's coordinates u = (x - centre) / R.
 * The patches are blended by Shepard weights of the compactly supported
 * Wendland C2 function psi(|x - centre| / R):
 *   s(x) = sum_j w_j(x) s_j(x),   w_j = psi_j / sum_k psi_k,
 * which is C2 where the local fits are, with the gradient
 *   grad s = sum_j (w_j grad s_j + s_j grad w_j).
 * Each local fit reproduces polynomials of its degree, so s does: linear
 * precision with every default.  A patch whose sites do not determine
 * every monomial (sites on a line) keeps the largest subset of monomials
 * they do, lowest degrees first, chosen by Gram-Schmidt, and takes its
 * slope across the line from the sites off it as a term of its own (see
 * across_slope).
 *
 * Outside the box: NaN, or, extrapolating, the weights frozen at the
 * nearest point p of the box with the local fits evaluated at the point
 * itself (continuous across the box's edge). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../basis/basis.h"
#include "../core/blas.h"
#include "../core/internal.h"
#include "../core/threads.h"
#include "frond/shape.h"
#include "pu_tree.h"
#include "scheme_impl.h"

enum { LEAF_DEFAULT = 8, SITES_MAX = FROND__PU_KNN_MAX };
/* a patch's slope across a line, b (n . u - d), after its monomials'
 * coefficients: b, n_x, n_y, d (see across_slope) */
enum { ACROSS_TERMS = 4 };
#define OVERLAP_DEFAULT 1.5
#define RANK_TOL 1e-10 /* a monomial whose residual falls below this (times sqrt(k)) is dropped */
#define SITE_ERR_WARN 1e-9 /* a patch whose values at its sites may be off by more than this
                              share of its data counts as ill-conditioned */
#define TIE 1e-4 /* sites nearer each other than this many patch radii may share one kernel
                    term (tie_sites) ... */
#define TIE_DATA 1e-13 /* ... when the fit so gives every datum to this share of the largest */

typedef struct patch {
  double cx, cy, R;  /* the centre and the support radius, in the frame */
  double c;          /* the kernel's c in patch units (0 where unused) */
  double fscale;     /* the values' scale: coefficients are for f / fscale */
  frond_index first; /* its sites in idx[first ..], its coefficients in coef[cfirst ..] */
  frond_index cfirst;
  int32_t count;
  int32_t extra;     /* -1, or the site off the line of a collinear patch (see across_slope) */
  int32_t across;    /* 1 when coef ends in a term across a line (see across_slope) */
  uint32_t mono;     /* the monomials kept, as bits of frond__poly_eval's order */
} patch;

typedef struct pu_state {
  /* options */
  int leaf, sites, max_sites;
  double overlap;
  /* the fit */
  frond__pu_tree tree;
  double *f;         /* values in tree order */
  patch *patches;    /* one per leaf */
  int32_t *idx;
  double *coef;
  const frond_kernel *kernel;
  int degree, npoly, extrapolate;
} pu_state;

static frond_status pu_create(const frond_scheme *s, void **state, frond_error *err)
{
  (void)s;
  pu_state *p = calloc(1, sizeof *p);
  if (!p) return frond__fail(err, FROND_ERR_NOMEM, "out of memory");
  p->leaf = LEAF_DEFAULT;
  p->overlap = OVERLAP_DEFAULT;
  *state = p;
  return FROND_OK;
}

static void pu_clear(void *state)
{
  pu_state *p = state;
  frond__pu_tree_free(&p->tree);
  free(p->f);
  free(p->patches);
  free(p->idx);
  free(p->coef);
  p->f = NULL;
  p->patches = NULL;
  p->idx = NULL;
  p->coef = NULL;
}

static void pu_destroy(void *state)
{
  if (!state) return;
  pu_clear(state);
  free(state);
}

static frond_status pu_set_option(void *state, const char *key, const char *value,
                                  frond_error *err)
{
  pu_state *p = state;
  char *end;
  if (!strcmp(key, "pu.overlap")) {
    double x = strtod(value, &end);
    if (*value == '\0' || *end != '\0' || !(x > 1 && x <= 16))
      return frond__fail(err, FROND_ERR_INVALID,
                         "pu.overlap must be a number in (1, 16] (a patch's radius over its "
                         "cell's half-diagonal), got '%s'",
                         value);
    p->overlap = x;
    return FROND_OK;
  }
  long k = strtol(value, &end, 10);
  int ok = *value != '\0' && *end == '\0';
  if (!strcmp(key, "pu.leaf")) {
    if (!ok || k < 1 || k > 64)
      return frond__fail(err, FROND_ERR_INVALID, "pu.leaf must be 1..64 (sites per cell), got '%s'",
                         value);
    p->leaf = (int)k;
  } else if (!strcmp(key, "pu.sites")) {
    if (!ok || k < 0 || k > SITES_MAX)
      return frond__fail(err, FROND_ERR_INVALID,
                         "pu.sites must be 0 (automatic) or 1..%d (the fewest sites a patch "
                         "holds), got '%s'",
                         SITES_MAX, value);
    p->sites = (int)k;
  } else { /* pu.max_sites */
    if (!ok || k < 0 || k > SITES_MAX)
      return frond__fail(err, FROND_ERR_INVALID,
                         "pu.max_sites must be 0 (automatic) or 1..%d, got '%s'", SITES_MAX,
                         value);
    p->max_sites = (int)k;
  }
  return FROND_OK;
}

/* ---- one patch ------------------------------------------------------------------ */

/* Per-thread room for one patch's system. */
typedef struct work {
  frond_index *idx;
  double *d2, *u, *f, *A, *A0, *P, *T, *rhs;
  double *rhs0; /* the right-hand side again, for the fit with near sites tied (tie_sites) */
  double *pu; /* where the monomials are evaluated: u, or u projected onto a line (mono_at) */
  int *piv;
  unsigned char *tied; /* per site: 1 when its kernel coefficient is held at 0 (see tie_sites) */
} work;

static int work_alloc(work *w, int kmax, int npoly)
{
  int nn = kmax + npoly;
  w->idx = malloc(sizeof(frond_index) * (size_t)kmax);
  w->d2 = malloc(sizeof(double) * (size_t)kmax);
  w->u = malloc(sizeof(double) * 2 * (size_t)kmax);
  w->pu = malloc(sizeof(double) * 2 * (size_t)kmax);
  w->f = malloc(sizeof(double) * (size_t)kmax);
  w->A = malloc(sizeof(double) * (size_t)nn * (size_t)nn);
  w->A0 = malloc(sizeof(double) * (size_t)nn * (size_t)nn);
  w->P = malloc(sizeof(double) * (size_t)kmax * (size_t)(npoly > 0 ? npoly : 1));
  w->T = malloc(sizeof(double) * (size_t)(npoly > 0 ? npoly * npoly : 1));
  w->rhs = malloc(sizeof(double) * (size_t)nn);
  w->rhs0 = malloc(sizeof(double) * (size_t)nn);
  w->piv = malloc(sizeof(int) * (size_t)nn);
  w->tied = malloc((size_t)kmax);
  return w->idx && w->d2 && w->u && w->pu && w->f && w->A && w->A0 && w->P && w->T && w->rhs &&
         w->rhs0 && w->piv && w->tied;
}

static void work_free(work *w)
{
  free(w->idx);
  free(w->d2);
  free(w->u);
  free(w->pu);
  free(w->f);
  free(w->A);
  free(w->A0);
  free(w->tied);
  free(w->P);
  free(w->T);
  free(w->rhs);
  free(w->rhs0);
  free(w->piv);
}

/* The sites of patch j (centre and radius set): all within R, or the
 * nearest kmax when more; in w->idx, returns the count. */
static int gather(const pu_state *p, const patch *pt, int kmax, work *w)
{
  frond_index count = frond__pu_tree_radius(&p->tree, pt->cx, pt->cy, pt->R, kmax, w->idx, w->d2);
  if (count > kmax) count = frond__pu_tree_knn(&p->tree, pt->cx, pt->cy, kmax, w->idx, w->d2);
  return (int)count;
}

/* The monomials the k sites determine (u: patch coordinates, |u| <= 1, so
 * that a monomial's column has a norm of about sqrt(k)): Gram-Schmidt in
 * the monomials' order, which is by degree, keeping a monomial while its
 * residual exceeds RANK_TOL sqrt(k).  Lower degrees come first, so that the
 * linear ones, and linear precision, are kept whenever the sites determine
 * them.  Returns the bit set; P's kept columns become the orthonormal Q
 * (k x m) and T (m x m, upper triangular, column-major) the factor with
 * P_kept = Q T, so that the system can be solved in the well-conditioned
 * basis Q (sites nearly on a line make P's columns nearly dependent) and
 * its coefficients mapped back by T^-1. */
static uint32_t monomials(int k, const double *u, int degree, double *P, double *T)
{
  const int np = frond_poly_count(degree);
  double row[FROND__POLY_MAX];
  for (int i = 0; i < k; i++) {
    frond__poly_eval(degree, u[2 * i], u[2 * i + 1], row, NULL, NULL, NULL);
    for (int a = 0; a < np; a++) P[a * k + i] = row[a];
  }
  uint32_t kept = 0;
  int rank = 0, order[FROND__POLY_MAX];
  for (int a = 0; a < np && rank < k; a++) {
    double *c = P + a * k, t[FROND__POLY_MAX] = {0};
    for (int r = 0; r < rank; r++) {
      const double *q = P + order[r] * k;
      /* twice, for orthogonality in rounding */
      for (int pass = 0; pass < 2; pass++) {
        double d = 0;
        for (int i = 0; i < k; i++) d += q[i] * c[i];
        for (int i = 0; i < k; i++) c[i] -= d * q[i];
        t[r] += d;
      }
    }
    double res = 0;
    for (int i = 0; i < k; i++) res += c[i] * c[i];
    if (!(res > RANK_TOL * RANK_TOL * (double)k)) continue;
    double nr = sqrt(res);
    for (int i = 0; i < k; i++) c[i] /= nr;
    t[rank] = nr;
    for (int r = 0; r <= rank; r++) T[rank * np + r] = t[r]; /* column rank, leading dim np */
    order[rank++] = a;
    kept |= 1u << a;
  }
  return kept;
}

static int popcount32(uint32_t x)
{
  int c = 0;
  for (; x; x &= x - 1) c++;
  return c;
}

/* The kernel's c in patch units: given (set->c, in the frame), or chosen
 * on the patch by the settings' strategy. */
static frond_status patch_c(const pu_state *p, const frond_rbf_settings *set, int k,
                            const double *u, const double *f, double R, int degree, double *c,
                            frond_error *err)
{
  if (!p->kernel->uses_c) return *c = 0, FROND_OK;
  if (!set->shape) return *c = set->c / R, FROND_OK;
  frond_rbf_settings local = *set;
  local.kernel = p->kernel;
  local.degree = degree;
  /* Rippa's interval, given in the frame, in patch units */
  if (local.shape_opts.c_min > 0) local.shape_opts.c_min /= R;
  if (local.shape_opts.c_max > 0) local.shape_opts.c_max /= R;
  frond_shape_problem sp;
  frond_shape_problem_init(&sp);
  sp.n = k;
  sp.xy = u;
  sp.nvalues = 1;
  sp.values = f;
  sp.rbf = &local;
  frond_shape_result res;
  frond_status st = frond_shape_choose(frond_shape_resolve(set->shape, &local), &sp, &res, err);
  if (st < 0) return st;
  *c = res.c;
  return FROND_OK;
}

/* A patch whose k sites lie on one line L knows its data along L only; the
 * fit there keeps the monomials the line determines, and extends across L
 * as the kernel does.  The nearest site off L, x_e, sets the slope across:
 * with sigma the signed distance from L, b the slope across L of the
 * least-squares plane l(t) + b sigma through the sites and x_e (t the
 * position along L; x_e alone has sigma, so b = (f_e - l(t_e)) / sigma_e
 * with l the least-squares line of the data along L), the fit is
 *   s(x) = kernel terms(x) + p(P x) + b sigma(x),
 * p the kept monomials evaluated at P x, the projection of x onto L (mono_at), so that
 * they vary along L alone, and it gives back any plane l(t) + b sigma exactly: the data
 * less b sigma are l(t), which p takes whole (its kernel terms vanish).  With the monomials
 * at x itself, x a site barely off L, the data less b sigma were no polynomial there, and
 * the kernel took the remainder: a dipole on a near pair, and a plane missed by 1.2e-5 of
 * its values along the row.  b comes from the data, not from a fit, whose cubic and kernel
 * terms would be evaluated at x_e, far outside the patch, and amplify rounding there.
 * sigma vanishes at the sites only to rounding (and to the tree's line_tol), and b may be
 * steep (data off a line along L, x_e barely off it: 1e10 per patch radius), so fit_patch
 * fits the kernel and the monomials to the data less the term's values at the sites.
 *
 * A patch whose sites are off one line by more than line_tol, but by so
 * little that its monomials lack u or v (RANK_TOL), has its slope across
 * in its own sites, and without the term had none: its kernel, with
 * monomials of the position along L alone, took a site 3e-12 radii off L
 * for one on it with other data, a spike along L, and a plane through the
 * row and that site was missed by 1.5 times its largest value at the
 * sites between them, and by half its range across the box.  Such a patch
 * takes the term too, L through its two sites farthest apart and b from
 * the least-squares plane through all of its sites: those within line_tol
 * of L may be off it by as much as the others (L through a site off a row
 * has the row off it, and counting it on L tilted b by 2%). */
typedef struct line_frame {
  double ax, ay, nx, ny; /* L through a with the unit normal n, in patch coordinates */
  double dx, dy;         /* along L */
} line_frame;

/* L through sites la and lb (la != lb). */
static void line_through(const pu_state *p, const patch *pt, frond_index la, frond_index lb,
                         line_frame *L)
{
  const double *xy = p->tree.xy;
  L->ax = (xy[2 * la] - pt->cx) / pt->R, L->ay = (xy[2 * la + 1] - pt->cy) / pt->R;
  double dx = (xy[2 * lb] - xy[2 * la]) / pt->R, dy = (xy[2 * lb + 1] - xy[2 * la + 1]) / pt->R;
  double len = hypot(dx, dy);
  L->dx = dx / len, L->dy = dy / len;
  L->nx = -L->dy, L->ny = L->dx;
}

static double line_sigma(const line_frame *L, double ux, double uy)
{
  return (ux - L->ax) * L->nx + (uy - L->ay) * L->ny;
}

/* the position along L */
static double line_t(const line_frame *L, double ux, double uy)
{
  return (ux - L->ax) * L->dx + (uy - L->ay) * L->dy;
}

/* b, the slope across L of the least-squares plane l(t) + b sigma through
 * the patch's k sites and, when e >= 0, site e (outside the patch).
 * Returns 0, setting nothing, when sigma there does not vary but with t
 * (the points on one line, to rounding). */
static int across_slope(const pu_state *p, const patch *pt, int k, const work *w,
                        const line_frame *L, frond_index e, double *b)
{
  double t[SITES_MAX + 1], s[SITES_MAX + 1], f[SITES_MAX + 1];
  int m = 0;
  for (int i = 0; i < k; i++, m++) {
    double ux = w->u[2 * i], uy = w->u[2 * i + 1];
    t[m] = line_t(L, ux, uy);
    s[m] = line_sigma(L, ux, uy);
    f[m] = w->f[i];
  }
  if (e >= 0) {
    const double *xy = p->tree.xy;
    double ux = (xy[2 * e] - pt->cx) / pt->R, uy = (xy[2 * e + 1] - pt->cy) / pt->R;
    t[m] = line_t(L, ux, uy);
    s[m] = line_sigma(L, ux, uy);
    f[m++] = p->f[e] / pt->fscale;
  }
  /* centred, sigma in units of its largest; then sigma less its part along
   * t (twice, for orthogonality in rounding): b = (s . f) / (s . s) */
  double tm = 0, sm = 0, smax = 0;
  for (int j = 0; j < m; j++) tm += t[j], sm += s[j];
  tm /= m, sm /= m;
  for (int j = 0; j < m; j++) t[j] -= tm, s[j] -= sm, smax = fmax(smax, fabs(s[j]));
  if (!(smax > 0)) return 0;
  double tt = 0;
  for (int j = 0; j < m; j++) s[j] /= smax, tt += t[j] * t[j];
  for (int pass = 0; pass < 2 && tt > 0; pass++) {
    double ts = 0;
    for (int j = 0; j < m; j++) ts += t[j] * s[j];
    for (int j = 0; j < m; j++) s[j] -= ts / tt * t[j];
  }
  double ss = 0, sf = 0;
  for (int j = 0; j < m; j++) ss += s[j] * s[j], sf += s[j] * f[j];
  if (!(ss > 0) || !isfinite(sf / ss / smax)) return 0;
  *b = sf / ss / smax;
  return 1;
}

/* The across term at patch coordinates (ux, uy), as evaluation forms it. */
static double across_value(const double *term, double ux, double uy)
{
  return term[0] * (term[1] * ux + term[2] * uy - term[3]);
}

/* Where patch pt evaluates its monomials: at (ux, uy), or, with a term across a line, at its
 * projection onto the line, so that they are a function of the position along it alone (see
 * across_slope). */
static void mono_at(const patch *pt, const double *term, double ux, double uy, double *px,
                    double *py)
{
  *px = ux, *py = uy;
  if (!pt->across) return; /* term is not read: it may lie past the patch's coefficients */
  double sg = term[1] * ux + term[2] * uy - term[3];
  *px -= sg * term[1];
  *py -= sg * term[2];
}

/* Solve the factored patch system for rhs (the data at the k sites, then
 * zeros), in place, and map its polynomial part from the basis Q back to
 * the m kept monomials: T^-1. */
static void solve_patch(const pu_state *p, int k, int m, const work *w, double *rhs)
{
  for (int i = 0; i < k; i++)
    if (w->tied[i]) rhs[i] = 0;
  frond__small_lu_solve(k + m, w->A, w->piv, rhs);
  double *bq = rhs + k;
  for (int r = m - 1; r >= 0; r--) {
    double v = bq[r];
    for (int c = r + 1; c < m; c++) v -= w->T[c * p->npoly + r] * bq[c];
    bq[r] = v / w->T[r * p->npoly + r];
  }
}

/* Sites of a patch nearer each other than TIE patch radii: the later of each pair keeps no
 * kernel term of its own (its row and column of the patch system A, of order nn, become the
 * identity's), so that its value is the nearer one's, to the tie's distance times the slope.
 * Returns how many are tied; when any are, A becomes A0 (the untied system) with their rows
 * and columns so replaced, and is left alone otherwise.  fit_patch keeps the tied fit only when it gives every datum,
 * the tied ones too, to TIE_DATA (or as well as the fit without ties does).
 * Why: a near pair's data must be honoured by a difference quotient across the pair, and
 * their rounding (or any noise) divided by their distance spreads over the patch: three
 * sites, two of them 8e-11 patch radii apart and symmetric about the third, with phs5 and
 * data from a plane, got coefficients of +-1e33 and values between the sites 1e16 times the
 * data; four sites on a row, one of them 2^-30 off it beside another, phs3 and a plane,
 * kernel coefficients of +-4e3 and the plane missed by 4e-8 along the row; no warning in
 * either.  A pair that carries information (a slope across the others' line, a curvature)
 * is not given to rounding without its kernel term, and stays untied. */
static int tie_sites(int k, int nn, const double *u, const double *A0, double *A,
                     unsigned char *tied)
{
  int count = 0;
  for (int j = 0; j < k; j++) {
    tied[j] = 0;
    for (int i = 0; i < j && !tied[j]; i++) {
      double dx = u[2 * i] - u[2 * j], dy = u[2 * i + 1] - u[2 * j + 1];
      tied[j] = !tied[i] && dx * dx + dy * dy < TIE * TIE;
    }
    count += tied[j];
  }
  if (!count) return 0;
  memcpy(A, A0, sizeof(double) * (size_t)nn * (size_t)nn);
  for (int j = 0; j < k; j++)
    if (tied[j]) {
      for (int c = 0; c < nn; c++) A[j * nn + c] = A[c * nn + j] = 0;
      A[j * nn + j] = 1;
    }
  return count;
}

/* How far the patch's values at its sites, as evaluation forms them (kernel terms, then
 * monomials, then the term across a line) with coefficients c, are from its data. */
static double site_error(const pu_state *p, const patch *pt, int k, int nn, const work *w,
                         const double *c, const double *term)
{
  double worst = 0;
  for (int i = 0; i < k; i++) {
    double s = 0, mono[FROND__POLY_MAX];
    for (int j = 0; j < k; j++) s += w->A0[i * nn + j] * c[j];
    if (nn > k) {
      frond__poly_eval(p->degree, w->pu[2 * i], w->pu[2 * i + 1], mono, NULL, NULL, NULL);
      for (int a = 0, col = k; a < p->npoly; a++)
        if (pt->mono & (1u << a)) s += mono[a] * c[col++];
    }
    if (pt->across) s += across_value(term, w->u[2 * i], w->u[2 * i + 1]);
    worst = fmax(worst, fabs(s - w->f[i]));
  }
  return isfinite(worst) ? worst : INFINITY;
}

/* Fit patch pt on its sites: its coefficients into coef (count + kept
 * monomials, then for a collinear patch the ACROSS_TERMS of its slope
 * across the line).  *site_err: how far its values at its sites are from
 * the data, as a share of their largest, computed as evaluation forms them
 * with every coefficient the patch keeps. */
static frond_status fit_patch(const pu_state *p, const frond_rbf_settings *set, patch *pt,
                              int32_t *idx, double *coef, work *w, double *site_err,
                              frond_error *err)
{
  const int k = pt->count;
  double fbig = 0;
  for (int i = 0; i < k; i++) {
    frond_index s = w->idx[i];
    idx[i] = (int32_t)s;
    w->u[2 * i] = (p->tree.xy[2 * s] - pt->cx) / pt->R;
    w->u[2 * i + 1] = (p->tree.xy[2 * s + 1] - pt->cy) / pt->R;
    fbig = fmax(fbig, fabs(p->f[s]));
  }
  /* the site off a collinear patch's line is data of the patch too: its
   * value sets the slope across (see across_slope) */
  if (pt->extra >= 0) fbig = fmax(fbig, fabs(p->f[pt->extra]));
  pt->fscale = fbig > 0 ? fbig : 1;
  for (int i = 0; i < k; i++) w->f[i] = p->f[w->idx[i]] / pt->fscale;
  pt->mono = p->degree >= 0 ? monomials(k, w->u, p->degree, w->P, w->T) : 0;
  /* whether the patch takes a slope across a line (see across_slope): a
   * collinear patch from the site off its line, a patch whose sites are
   * off one line by so little that its monomials lack u or v from them */
  frond_index e = -1;
  int across = 0;
  line_frame L = {0};
  if (p->npoly >= 3 && k > 1 && (pt->extra >= 0 || (pt->mono & 6u) != 6u)) {
    int32_t la, lb;
    if (frond__pu_tree_line_of(&p->tree, w->idx, k, &la, &lb)) {
      if (pt->extra >= 0 && la != lb) {
        across = 1, e = pt->extra;
        line_through(p, pt, la, lb, &L);
      }
    } else if ((pt->mono & 6u) != 6u) {
      frond_index ia, ib;
      frond__pu_tree_span(&p->tree, w->idx, k, &ia, &ib);
      across = 1;
      line_through(p, pt, ia, ib, &L);
    }
  }
  double slope = 0, term[ACROSS_TERMS] = {0};
  if (across) across = across_slope(p, pt, k, w, &L, e, &slope);
  pt->across = across;
  if (across) {
    term[0] = slope;
    term[1] = L.nx;
    term[2] = L.ny;
    term[3] = L.nx * L.ax + L.ny * L.ay;
  }
  /* with a term across, the monomials are those of the sites projected onto L */
  for (int i = 0; i < k; i++)
    mono_at(pt, term, w->u[2 * i], w->u[2 * i + 1], &w->pu[2 * i], &w->pu[2 * i + 1]);
  if (across) pt->mono = monomials(k, w->pu, p->degree, w->P, w->T);
  const int m = popcount32(pt->mono);
  const int nn = k + m;
  frond_status st = patch_c(p, set, k, w->u, w->f, pt->R, p->degree, &pt->c, err);
  if (st < 0) return st;
  double *A = w->A;
  for (int i = 0; i < k; i++) {
    for (int j = 0; j < k; j++) {
      double dx = w->u[2 * i] - w->u[2 * j], dy = w->u[2 * i + 1] - w->u[2 * j + 1];
      A[i * nn + j] = p->kernel->phi(sqrt(dx * dx + dy * dy), pt->c);
    }
    for (int a = 0, col = k; a < p->npoly; a++)
      if (pt->mono & (1u << a)) {
        A[i * nn + col] = w->P[a * k + i];
        A[col * nn + i] = w->P[a * k + i];
        col++;
      }
  }
  for (int a = k; a < nn; a++)
    for (int b = k; b < nn; b++) A[a * nn + b] = 0;
  memcpy(w->A0, A, sizeof(double) * (size_t)nn * (size_t)nn);
  /* the kernel and the monomials take the data less the term across (whose values at the
   * sites of a collinear patch are zero only to rounding: times a steep slope, that alone
   * missed the data by 1e-6, a site 3e-12 patch radii off the line, data along it off a
   * line) */
  for (int i = 0; i < nn; i++)
    w->rhs[i] =
        i < k ? w->f[i] - (across ? across_value(term, w->u[2 * i], w->u[2 * i + 1]) : 0) : 0;
  memcpy(w->rhs0, w->rhs, sizeof(double) * (size_t)nn);
  memset(w->tied, 0, (size_t)k);
  if (frond__small_lu(nn, A, w->piv) < 0)
    return frond__fail(err, FROND_ERR_SINGULAR,
                       "pu-rbf: the system of the patch at (%g, %g) with %d sites is singular",
                       pt->cx, pt->cy, k);
  solve_patch(p, k, m, w, w->rhs);
  *site_err = site_error(p, pt, k, nn, w, w->rhs, term);
  /* again with near sites tied (tie_sites), kept if it still gives the data */
  if (tie_sites(k, nn, w->u, w->A0, A, w->tied) && frond__small_lu(nn, A, w->piv) >= 0) {
    double *tied_fit = w->rhs0;
    solve_patch(p, k, m, w, tied_fit);
    double tied_err = site_error(p, pt, k, nn, w, tied_fit, term);
    if (tied_err <= fmax(TIE_DATA, *site_err)) {
      memcpy(w->rhs, tied_fit, sizeof(double) * (size_t)nn);
      *site_err = tied_err;
    }
  }
  memcpy(coef, w->rhs, sizeof(double) * (size_t)nn);
  if (across) memcpy(coef + nn, term, sizeof term);
  return FROND_OK;
}

/* ---- the fit -------------------------------------------------------------------- */

static frond_status pu_fit(void *state, const frond__fit_input *in, double *c_out,
                           frond_error *err)
{
  pu_state *p = state;
  const frond_rbf_settings *set = in->set;
  *c_out = NAN;
  p->extrapolate = in->extrapolate;
  /* cubics for the polyharmonic kernels (PHS r^3 is the default: on Franke's
   * function at 10^4 sites, 5x more accurate than quadratics at the same
   * cost); the kernel's minimum degree, and at least linear precision,
   * otherwise */
  p->kernel = frond_rbf_settings_kernel(set);
  if (set->degree == FROND_DEGREE_DEFAULT) {
    int want = p->kernel->uses_c ? 1 : 3;
    p->degree = p->kernel->min_degree > want ? p->kernel->min_degree : want;
  } else {
    p->degree = set->degree;
  }
  if (p->degree < p->kernel->min_degree)
    return frond__fail(err, FROND_ERR_INVALID,
                       "pu-rbf: kernel %s needs polynomial degree >= %d, got %d",
                       p->kernel->name, p->kernel->min_degree, p->degree);
  if (p->kernel->uses_c && !set->shape && !(set->c > 0))
    return frond__fail(err, FROND_ERR_INVALID, "pu-rbf: kernel %s needs c > 0 or a shape strategy",
                       p->kernel->name);
  const frond_solver *sv = frond_rbf_settings_solver(set);
  if (!(sv->flags & FROND_SOLVER_DENSE) || (sv->flags & FROND_SOLVER_DISTRIBUTED))
    return frond__fail(err, FROND_ERR_UNSUPPORTED,
                       "pu-rbf solves small dense patch systems (and runs the shape strategy's "
                       "trials on them), which solver %s does not take",
                       sv->name);
  /* the patches are solved by small_lu; a solver only runs a per-patch
   * shape strategy's trials, and would otherwise be ignored */
  if (sv != frond_solver_auto && !(p->kernel->uses_c && set->shape))
    return frond__fail(err, FROND_ERR_INVALID,
                       "pu-rbf solves its patches itself; solver %s would only run the trials "
                       "of a shape strategy choosing c per patch, and kernel %s has %s",
                       sv->name, p->kernel->name, p->kernel->uses_c ? "c given" : "no c");
  p->npoly = p->degree >= 0 ? frond_poly_count(p->degree) : 0;
  int kmin = p->sites > 0 ? p->sites : (3 * p->npoly > 24 ? 3 * p->npoly : 24);
  int kmax = p->max_sites > 0 ? p->max_sites : 4 * kmin;
  if (kmax > SITES_MAX) kmax = SITES_MAX;
  if (kmin > kmax)
    return frond__fail(err, FROND_ERR_INVALID, "pu-rbf: pu.sites (%d) exceeds pu.max_sites (%d)",
                       kmin, kmax);

  frond_status st = frond__pu_tree_build(&p->tree, in->n, in->xy, p->leaf, p->overlap, kmax, err);
  if (st < 0) return st;
  const frond_index n = in->n;
  const int32_t np = p->tree.nleaves;
  /* coincident sites share every cell, so they share a leaf */
  for (int32_t j = 0; j < np; j++) {
    const frond__pu_node *nd = &p->tree.nodes[p->tree.leaf_node[j]];
    for (frond_index a = nd->begin; a < nd->end; a++)
      for (frond_index b = a + 1; b < nd->end; b++)
        if (p->tree.xy[2 * a] == p->tree.xy[2 * b] && p->tree.xy[2 * a + 1] == p->tree.xy[2 * b + 1]) {
          frond_index i = p->tree.perm[a], k = p->tree.perm[b];
          return frond__fail(err, FROND_ERR_DUPLICATE, "sites %lld and %lld coincide",
                             (long long)(i < k ? i : k), (long long)(i < k ? k : i));
        }
  }
  p->f = frond__malloc_array(n, sizeof(double));
  p->patches = frond__malloc_array(np, sizeof(patch));
  if (!p->f || !p->patches) return frond__fail(err, FROND_ERR_NOMEM, "out of memory for pu-rbf");
  for (frond_index i = 0; i < n; i++) p->f[i] = in->f[p->tree.perm[i]];

  /* pass 1: each patch's centre, radius and site count */
  int failed = 0;
#pragma omp parallel
  {
    frond_index kidx[SITES_MAX];
    double kd2[SITES_MAX];
#pragma omp for schedule(dynamic, 256)
    for (int32_t j = 0; j < np; j++) {
      const double *cell = p->tree.cell + 4 * j;
      patch *pt = &p->patches[j];
      pt->cx = 0.5 * (cell[0] + cell[1]);
      pt->cy = 0.5 * (cell[2] + cell[3]);
      double hd = 0.5 * hypot(cell[1] - cell[0], cell[3] - cell[2]);
      int got = frond__pu_tree_knn(&p->tree, pt->cx, pt->cy, kmin, kidx, kd2);
      /* the k-th site inside the disc: sqrt then squaring may round it out */
      double R = fmax(p->overlap * hd, sqrt(kd2[got - 1]) * (1 + 1e-12));
      /* one distinct site: any radius covers the (point) box */
      pt->R = R > 0 ? R : 1;
      /* sites on one line determine no plane: the nearest site off it
       * gives the patch its slope across the line (see across_slope), so
       * that planes, and linear precision, are kept beside a collinear row */
      int32_t la, lb;
      pt->extra = -1;
      pt->across = 0;
      if (got > 1 && frond__pu_tree_line_of(&p->tree, kidx, got, &la, &lb) && la != lb)
        pt->extra = (int32_t)frond__pu_tree_off_line(&p->tree, pt->cx, pt->cy, la, lb);
      frond_index count = frond__pu_tree_radius(&p->tree, pt->cx, pt->cy, pt->R, 0, NULL, NULL);
      pt->count = (int32_t)(count < kmax ? count : kmax);
    }
  }
  frond_index total = 0, ctotal = 0;
  for (int32_t j = 0; j < np; j++) {
    p->patches[j].first = total;
    p->patches[j].cfirst = ctotal;
    total += p->patches[j].count;
    /* room for a term across a line in every patch: whether a patch's
     * sites off one line drop u or v is known only once it is fitted */
    ctotal += p->patches[j].count + p->npoly + (p->npoly >= 3 ? ACROSS_TERMS : 0);
  }
  p->idx = frond__malloc_array(total, sizeof(int32_t));
  p->coef = frond__malloc_array(ctotal, sizeof(double));
  if (!p->idx || !p->coef) return frond__fail(err, FROND_ERR_NOMEM, "out of memory for pu-rbf");

  /* pass 2: the local fits; a shape strategy runs LAPACK, which runs in
   * parallel only where that does not contend (lib/core/blas.h) */
  const int lapack = p->kernel->uses_c && set->shape != NULL;
  const int parallel = !lapack || frond__blas_concurrent_ok();
  (void)parallel; /* read by the pragma alone: unused in a build without OpenMP */
  frond_index ill = 0, done = 0;
  double worst = 0;
  const frond_index report_every = np / 100 > 64 ? np / 100 : 64;
  frond_error first_err;
  frond_error_clear(&first_err);
  frond_status bad = FROND_OK;
#pragma omp parallel if (parallel) reduction(+ : ill) reduction(max : worst)
  {
    work w;
    int ok = work_alloc(&w, kmax, p->npoly);
    if (!ok) {
#pragma omp atomic write
      failed = 1;
    }
#pragma omp for schedule(dynamic, 64)
    for (int32_t j = 0; j < np; j++) {
      int stop;
#pragma omp atomic read
      stop = failed;
      if (!ok || stop) continue;
      patch *pt = &p->patches[j];
      int got = gather(p, pt, kmax, &w);
      pt->count = got < pt->count ? got : pt->count;
      double site_err = 0;
      frond_error e;
      frond_status s = fit_patch(p, set, pt, p->idx + pt->first, p->coef + pt->cfirst, &w,
                                 &site_err, &e);
      ill += site_err > SITE_ERR_WARN;
      worst = fmax(worst, site_err);
      frond_index now;
#pragma omp atomic capture
      now = ++done;
      /* the calling thread reports, now and then */
      if (in->progress && now % report_every == 0 && frond__thread_is_caller())
        in->progress(in->progress_user, (double)now, (double)np);
      if (s < 0) {
#pragma omp critical(frond_pu_fit)
        if (bad == FROND_OK) {
          bad = s;
          first_err = e;
        }
#pragma omp atomic write
        failed = 1;
      }
    }
    work_free(&w);
  }
  if (bad < 0) {
    *err = first_err;
    return bad;
  }
  if (failed) return frond__fail(err, FROND_ERR_NOMEM, "out of memory for pu-rbf's patches");
  if (in->progress) in->progress(in->progress_user, (double)np, (double)np);
  for (int32_t j = 0; j < np; j++) {
    const patch *pt = &p->patches[j];
    double *sup = p->tree.nodes[p->tree.leaf_node[j]].sup;
    sup[0] = pt->cx - pt->R;
    sup[1] = pt->cx + pt->R;
    sup[2] = pt->cy - pt->R;
    sup[3] = pt->cy + pt->R;
  }
  frond__pu_tree_supports(&p->tree);
  if (ill > 0)
    return frond__fail(err, FROND_WARN_ILL_CONDITIONED,
                       "pu-rbf: %lld of %d patch systems are ill-conditioned: their values at "
                       "their sites are off by up to %.1e of the data",
                       (long long)ill, np, worst);
  return FROND_OK;
}

/* ---- evaluation ----------------------------------------------------------------- */

typedef struct blend {
  const pu_state *p;
  double q[2], at[2]; /* the point, and where the weights are taken */
  int free_x, free_y; /* the weights move with q in x / in y (not clamped) */
  int grad;
  double S, Sx, Sy, A, Ax, Ay, B, Bx, By;
} blend;

/* Patch j's local fit at q: value and gradient (in the frame). */
static void local_fit(const pu_state *p, const patch *pt, const double *q, double *v,
                      double *gx, double *gy, int grad)
{
  const int k = pt->count;
  const double *a = p->coef + pt->cfirst;
  const int32_t *idx = p->idx + pt->first;
  double ux = (q[0] - pt->cx) / pt->R, uy = (q[1] - pt->cy) / pt->R;
  double s = 0, sx = 0, sy = 0;
  for (int i = 0; i < k; i++) {
    double dx = ux - (p->tree.xy[2 * idx[i]] - pt->cx) / pt->R;
    double dy = uy - (p->tree.xy[2 * idx[i] + 1] - pt->cy) / pt->R;
    double r = sqrt(dx * dx + dy * dy);
    s += a[i] * p->kernel->phi(r, pt->c);
    if (grad) {
      double g = a[i] * p->kernel->dphi_over_r(r, pt->c);
      sx += g * dx;
      sy += g * dy;
    }
  }
  const double *term = a + k + popcount32(pt->mono); /* with a term across a line */
  if (pt->mono) {
    double m[FROND__POLY_MAX], mu[FROND__POLY_MAX], mv[FROND__POLY_MAX], px, py, gu = 0, gv = 0;
    mono_at(pt, term, ux, uy, &px, &py);
    frond__poly_eval(p->degree, px, py, m, grad ? mu : NULL, grad ? mv : NULL, NULL);
    for (int b = 0, col = k; b < p->npoly; b++)
      if (pt->mono & (1u << b)) {
        s += a[col] * m[b];
        if (grad) {
          gu += a[col] * mu[b];
          gv += a[col] * mv[b];
        }
        col++;
      }
    if (grad && pt->across) { /* the gradient along the line alone */
      double gn = gu * term[1] + gv * term[2];
      gu -= gn * term[1], gv -= gn * term[2];
    }
    sx += gu, sy += gv;
  }
  if (pt->across) { /* the slope across the line */
    s += across_value(term, ux, uy);
    if (grad) {
      sx += term[0] * term[1];
      sy += term[0] * term[2];
    }
  }
  *v = s * pt->fscale;
  *gx = sx * pt->fscale / pt->R;
  *gy = sy * pt->fscale / pt->R;
}

static void blend_patch(void *ctx, int32_t j)
{
  blend *b = ctx;
  const patch *pt = &b->p->patches[j];
  double dx = b->at[0] - pt->cx, dy = b->at[1] - pt->cy;
  double rho = sqrt(dx * dx + dy * dy) / pt->R;
  if (!(rho < 1)) return;
  /* Wendland C2: psi = (1 - rho)^4 (4 rho + 1), grad psi = -20 (1 - rho)^3 (x - c) / R^2 */
  double t = 1 - rho, t3 = t * t * t, psi = t3 * t * (4 * rho + 1);
  double v, gx, gy;
  local_fit(b->p, pt, b->q, &v, &gx, &gy, b->grad);
  b->S += psi;
  b->A += psi * v;
  if (b->grad) {
    double c = -20 * t3 / (pt->R * pt->R);
    double px = b->free_x ? c * dx : 0, py = b->free_y ? c * dy : 0;
    b->Sx += px;
    b->Sy += py;
    b->Ax += px * v;
    b->Ay += py * v;
    b->Bx += psi * gx;
    b->By += psi * gy;
  }
}

static frond_status pu_eval(const void *state, frond_index m, const double *q, double *val,
                            double *grad, double *lap)
{
  (void)lap;
  const pu_state *p = state;
  const double *box = p->tree.box;
#pragma omp parallel for schedule(dynamic, 1024) if (m > 2048)
  for (frond_index i = 0; i < m; i++) {
    double x = q[2 * i], y = q[2 * i + 1];
    double *g = grad ? grad + 2 * i : NULL;
    int inside = x >= box[0] && x <= box[1] && y >= box[2] && y <= box[3];
    if (!(isfinite(x) && isfinite(y)) || (!inside && !p->extrapolate)) {
      val[i] = NAN;
      if (g) g[0] = g[1] = NAN;
      continue;
    }
    blend b;
    memset(&b, 0, sizeof b);
    b.p = p;
    b.q[0] = x, b.q[1] = y;
    b.at[0] = fmin(fmax(x, box[0]), box[1]);
    b.at[1] = fmin(fmax(y, box[2]), box[3]);
    b.free_x = b.at[0] == x;
    b.free_y = b.at[1] == y;
    b.grad = g != NULL;
    frond__pu_tree_cover(&p->tree, b.at[0], b.at[1], blend_patch, &b);
    if (!(b.S > 0)) {
      val[i] = NAN;
      if (g) g[0] = g[1] = NAN;
      continue;
    }
    val[i] = b.A / b.S;
    if (g) {
      g[0] = (b.Ax + b.Bx) / b.S - b.A * b.Sx / (b.S * b.S);
      g[1] = (b.Ay + b.By) / b.S - b.A * b.Sy / (b.S * b.S);
    }
  }
  return FROND_OK;
}

static void pu_defaults(frond_rbf_settings *s) { s->kernel = frond_kernel_phs3; }

static const char *const pu_options[] = {"pu.leaf", "pu.overlap", "pu.sites", "pu.max_sites",
                                         NULL};

const frond_scheme frond__scheme_pu_rbf = {
    .name = "pu-rbf",
    .description = "partition of unity: local RBFs (PHS r^3 with cubics by default) on "
                   "overlapping patches, Wendland-blended",
    .flags = FROND_SCHEME_MESHLESS | FROND_SCHEME_GRADIENTS | FROND_SCHEME_FITS_RBF |
             FROND_SCHEME_BOUNDED,
    .options = pu_options,
    .defaults = pu_defaults,
    .create = pu_create,
    .destroy = pu_destroy,
    .clear = pu_clear,
    .set_option = pu_set_option,
    .fit = pu_fit,
    .eval = pu_eval,
};
const frond_scheme *const frond_scheme_pu_rbf = &frond__scheme_pu_rbf;
