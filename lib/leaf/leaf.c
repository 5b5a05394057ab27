/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The leaf pipeline object: options, the run, the results. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "frond/qmesh.h"
#include "leaf_impl.h"
#include "../core/threads.h"
#include "../mesh/qmesh_impl.h"

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void clear_results(frond_leaf *L)
{
  L->have_result = 0;
  free(L->uvw), free(L->fit), free(L->role), free(L->removed_xyz), free(L->node_point);
  free(L->node_values), free(L->outline), free(L->source);
  free(L->param), free(L->nearest), free(L->dist), free(L->error), free(L->node_uvw);
  L->source = NULL;
  L->uvw = L->fit = L->removed_xyz = L->node_values = L->outline = NULL;
  L->param = L->nearest = L->dist = L->error = L->node_uvw = NULL;
  L->role = NULL;
  L->node_point = NULL;
  L->n = L->nremoved = L->noutline = 0;
  frond_interp_destroy(&L->interp);
  frond_interp_destroy(&L->part[0]);
  frond_interp_destroy(&L->part[1]);
  frond_mesh_destroy(&L->mesh);
}

frond_status frond_leaf_create(frond_leaf **out, frond_error *err)
{
  if (!out) return frond__fail(err, FROND_ERR_INVALID, "NULL output pointer");
  frond_leaf *L = calloc(1, sizeof *L);
  if (!L) return frond__fail(err, FROND_ERR_NOMEM, "out of memory");
  L->outlier_sigmas = 8;
  L->petiole = 1;
  L->boundary = LEAF_BOUNDARY_CONCAVE;
  L->alpha = 4;
  L->nodes = LEAF_NODES_AUTO;
  L->node_fraction = 0.09;
  L->max_fraction = 0.10;
  L->guide = LEAF_GUIDE_NONE;
  L->smooth_k = 60;
  L->noise_k = 30;
  L->stencil_k = 5;
  L->scheme = frond_scheme_ct_rbf_local;
  L->fold_max = 0.05;
  L->steep_max = 0.05;
  L->outliers_max = 0.02;
  L->petiole_max = 0.15;
  *out = L;
  return FROND_OK;
}

void frond_leaf_destroy(frond_leaf **L)
{
  if (!L || !*L) return;
  clear_results(*L);
  for (int i = 0; i < (*L)->nfit_opts; i++) free((*L)->fit_opts[i].key), free((*L)->fit_opts[i].value);
  free((*L)->fit_opts);
  free((*L)->given);
  free((*L)->guide_uv);
  free(*L);
  *L = NULL;
}

const char *frond_leaf_last_message(const frond_leaf *L) { return L ? L->err.message : ""; }

static int parse_number(const char *s, double *v)
{
  char *end;
  double x = strtod(s, &end);
  if (end == s || *end || !isfinite(x)) return -1;
  *v = x;
  return 0;
}

static frond_status bad_value(frond_leaf *L, const char *key, const char *value, const char *want)
{
  return frond__fail(&L->err, FROND_ERR_INVALID, "option %s: '%s' is not %s", key, value, want);
}

/* Whether scheme s takes fit option key=value (frond_interp's string
 * layer on a scratch interpolator); the message names the option. */
static frond_status probe_fit_option(frond_leaf *L, const frond_scheme *s, const char *key,
                                     const char *value)
{
  frond_interp *probe = NULL;
  frond_status st = frond_interp_create(&probe, s, &L->err);
  if (st == FROND_OK) st = frond_interp_set_option(probe, key, value);
  if (st != FROND_OK && probe)
    frond__fail(&L->err, st, "option fit.%s: %s", key, frond_interp_last_message(probe));
  frond_interp_destroy(&probe);
  return st;
}

frond_status frond_leaf_set_option(frond_leaf *L, const char *key, const char *value)
{
  if (!L) return FROND_ERR_INVALID;
  if (!key || !value) return frond__fail(&L->err, FROND_ERR_INVALID, "option key or value is NULL");
  double x = 0;
  int isnum = parse_number(value, &x) == 0;
  if (!strncmp(key, "fit.", 4)) {
    /* checked now on a scratch interpolator, applied at fit time */
    frond_status st = probe_fit_option(L, L->scheme, key + 4, value);
    if (st != FROND_OK) return st;
    leaf_fit_option *o = realloc(L->fit_opts, (size_t)(L->nfit_opts + 1) * sizeof *o);
    if (!o) return frond__fail(&L->err, FROND_ERR_NOMEM, "out of memory");
    L->fit_opts = o;
    o[L->nfit_opts].key = strdup(key + 4);
    o[L->nfit_opts].value = strdup(value);
    if (!o[L->nfit_opts].key || !o[L->nfit_opts].value) {
      free(o[L->nfit_opts].key), free(o[L->nfit_opts].value);
      return frond__fail(&L->err, FROND_ERR_NOMEM, "out of memory");
    }
    if (!strcmp(key + 4, "local.neighbors")) L->stencil_k = atoi(value);
    L->nfit_opts++;
    return FROND_OK;
  }
  if (!strcmp(key, "outliers")) {
    if (!strcmp(value, "off")) L->outlier_sigmas = 0;
    else if (isnum && x > 0) L->outlier_sigmas = x;
    else return bad_value(L, key, value, "a positive number or off");
  } else if (!strcmp(key, "petiole")) {
    if (strcmp(value, "0") && strcmp(value, "1")) return bad_value(L, key, value, "0 or 1");
    L->petiole = value[0] == '1';
  } else if (!strcmp(key, "boundary")) {
    if (!strcmp(value, "concave")) L->boundary = LEAF_BOUNDARY_CONCAVE;
    else if (!strcmp(value, "convex")) L->boundary = LEAF_BOUNDARY_CONVEX;
    else if (!strcmp(value, "given")) L->boundary = LEAF_BOUNDARY_GIVEN;
    else return bad_value(L, key, value, "concave, convex or given");
  } else if (!strcmp(key, "alpha")) {
    if (!isnum || x < 1) return bad_value(L, key, value, "a number >= 1");
    L->alpha = x;
  } else if (!strcmp(key, "nodes")) {
    if (!strcmp(value, "auto")) L->nodes = LEAF_NODES_AUTO;
    else if (!strcmp(value, "gmsh")) {
      char why[4096];
      if (!frond__qmesh_helper(why, sizeof why))
        return frond__fail(&L->err, FROND_ERR_UNSUPPORTED, "nodes gmsh: %s", why);
      L->nodes = LEAF_NODES_GMSH;
    } else if (!strcmp(value, "greedy")) L->nodes = LEAF_NODES_GREEDY;
    else return bad_value(L, key, value, "gmsh, greedy or auto");
  } else if (!strcmp(key, "edge")) {
    if (!isnum || x < 0) return bad_value(L, key, value, "a number >= 0");
    L->edge = x;
  } else if (!strcmp(key, "node_fraction")) {
    if (!isnum || !(x > 0) || x > 1) return bad_value(L, key, value, "in (0, 1]");
    L->node_fraction = x;
  } else if (!strcmp(key, "max_fraction")) {
    if (!isnum || !(x > 0) || x > 1) return bad_value(L, key, value, "in (0, 1]");
    L->max_fraction = x;
  } else if (!strcmp(key, "tolerance")) {
    if (!isnum || x < 0) return bad_value(L, key, value, "a number >= 0");
    L->tolerance = x;
  } else if (!strcmp(key, "guide")) {
    if (!strcmp(value, "none")) L->guide = LEAF_GUIDE_NONE;
    else if (!strcmp(value, "u")) L->guide = LEAF_GUIDE_U;
    else if (!strcmp(value, "v")) L->guide = LEAF_GUIDE_V;
    else return bad_value(L, key, value, "none, u or v");
  } else if (!strcmp(key, "values")) {
    if (!strcmp(value, "smooth")) L->raw_values = 0;
    else if (!strcmp(value, "raw")) L->raw_values = 1;
    else return bad_value(L, key, value, "smooth or raw");
  } else if (!strcmp(key, "smooth.k") || !strcmp(key, "noise.k")) {
    int lim = !strcmp(key, "smooth.k") ? LEAF_KNN_MAX : LEAF_KNN_MAX - 1;
    if (!isnum || x != floor(x) || x < 6 || x > lim) {
      char want[48];
      snprintf(want, sizeof want, "an integer in 6..%d", lim);
      return bad_value(L, key, value, want);
    }
    if (key[0] == 's') L->smooth_k = (int)x;
    else L->noise_k = (int)x;
  } else if (!strcmp(key, "scheme")) {
    const frond_scheme *s = frond_scheme_by_name(value);
    if (!s) return frond__fail(&L->err, FROND_ERR_UNKNOWN_NAME, "scheme: no scheme '%s'", value);
    const unsigned flags = frond_scheme_flags(s);
    if (!(flags & FROND_SCHEME_TRIANGULATED) || !(flags & FROND_SCHEME_GRADIENTS) ||
        (flags & FROND_SCHEME_USER_GRADIENTS))
      return frond__fail(&L->err, FROND_ERR_INVALID,
                         "scheme %s: the leaf pipeline needs a triangulated scheme that makes "
                         "its own gradients (ct-rbf-local, ct-rbf-global, ct-nielson, ct-lsq, "
                         "linear)",
                         value);
    for (int i = 0; i < L->nfit_opts; i++) { /* the fit options given so far must apply */
      frond_status st = probe_fit_option(L, s, L->fit_opts[i].key, L->fit_opts[i].value);
      if (st != FROND_OK) return st;
    }
    L->scheme = s;
  } else if (!strcmp(key, "surface")) {
    if (!strcmp(value, "auto")) L->surface = LEAF_SURFACE_AUTO;
    else if (!strcmp(value, "height")) L->surface = LEAF_SURFACE_HEIGHT;
    else if (!strcmp(value, "parametric")) L->surface = LEAF_SURFACE_PARAMETRIC;
    else return bad_value(L, key, value, "auto, height or parametric");
  } else if (!strcmp(key, "threads")) {
    if (!frond__parse_threads(value, &L->threads))
      return bad_value(L, key, value, "an integer in 0..1024");
  } else if (!strcmp(key, "fold.max") || !strcmp(key, "outliers.max") ||
             !strcmp(key, "petiole.max") || !strcmp(key, "steep.max")) {
    if (!isnum || x < 0 || x > 1) return bad_value(L, key, value, "in [0, 1]");
    *(key[0] == 'f'   ? &L->fold_max
      : key[0] == 'o' ? &L->outliers_max
      : key[0] == 's' ? &L->steep_max
                      : &L->petiole_max) = x;
  } else {
    return frond__fail(&L->err, FROND_ERR_UNKNOWN_NAME, "no leaf option '%s'", key);
  }
  return FROND_OK;
}

frond_status frond_leaf_set_boundary(frond_leaf *L, frond_index n, int dim, const double *pts)
{
  if (!L) return FROND_ERR_INVALID;
  if (n < 3 || (dim != 2 && dim != 3) || !pts)
    return frond__fail(&L->err, FROND_ERR_INVALID, "boundary: need 3 or more points of 2 or 3 numbers");
  double *c = frond__malloc_array(n * dim, sizeof *c);
  if (!c) return frond__fail(&L->err, FROND_ERR_NOMEM, "out of memory");
  for (frond_index i = 0; i < n * dim; i++)
    if (!isfinite(pts[i])) {
      free(c);
      return frond__fail(&L->err, FROND_ERR_INVALID, "boundary point %lld is not finite",
                         (long long)(i / dim + 1));
    }
  memcpy(c, pts, (size_t)(n * dim) * sizeof *c);
  free(L->given);
  L->given = c;
  L->ngiven = n;
  L->given_dim = dim;
  L->boundary = LEAF_BOUNDARY_GIVEN;
  return FROND_OK;
}

frond_status frond_leaf_set_guide(frond_leaf *L, frond_index n, const double *uv)
{
  if (!L) return FROND_ERR_INVALID;
  if (n < 2 || !uv) return frond__fail(&L->err, FROND_ERR_INVALID, "guide: need 2 or more points");
  double *c = frond__malloc_array(2 * n, sizeof *c);
  if (!c) return frond__fail(&L->err, FROND_ERR_NOMEM, "out of memory");
  memcpy(c, uv, (size_t)(2 * n) * sizeof *c);
  free(L->guide_uv);
  L->guide_uv = c;
  L->nguide = n;
  return FROND_OK;
}

frond_status frond_leaf_set_progress(frond_leaf *L, frond_leaf_progress_fn fn, void *ctx)
{
  if (!L) return FROND_ERR_INVALID;
  L->progress = fn;
  L->progress_ctx = ctx;
  return FROND_OK;
}

/* ---- accessors ----------------------------------------------------------------- */

const frond_leaf_report *frond_leaf_report_of(const frond_leaf *L)
{
  return L && L->have_result ? &L->report : NULL;
}
frond_index frond_leaf_npoints(const frond_leaf *L) { return L && L->have_result ? L->n : 0; }
const double *frond_leaf_points_uvw(const frond_leaf *L) { return L && L->have_result ? L->uvw : NULL; }
const double *frond_leaf_points_fit(const frond_leaf *L) { return L && L->have_result ? L->fit : NULL; }
const unsigned char *frond_leaf_points_role(const frond_leaf *L)
{
  return L && L->have_result ? L->role : NULL;
}
frond_index frond_leaf_nremoved(const frond_leaf *L) { return L && L->have_result ? L->nremoved : 0; }
const double *frond_leaf_removed_xyz(const frond_leaf *L)
{
  return L && L->have_result ? L->removed_xyz : NULL;
}
const frond_index *frond_leaf_points_source(const frond_leaf *L)
{
  return L && L->have_result ? L->source : NULL;
}

frond_status frond_leaf_truth_rms(frond_leaf *L, frond_index n, const double *truth, double sigma,
                                  double *rms, frond_index *count)
{
  if (!L || !truth || !rms) return FROND_ERR_INVALID;
  if (!L->have_result) return frond__fail(&L->err, FROND_ERR_STATE, "no result to compare");
  if (n != L->report.points)
    return frond__fail(&L->err, FROND_ERR_INVALID, "truth has %lld points, the scan %lld",
                       (long long)n, (long long)L->report.points);
  frond_index m = 0;
  double *q = frond__malloc_array(2 * L->n, sizeof *q), *w = frond__malloc_array(L->n, sizeof *w);
  double *f = frond__malloc_array(L->n, sizeof *f);
  if (!q || !w || !f) {
    free(q), free(w), free(f);
    return frond__fail(&L->err, FROND_ERR_NOMEM, "out of memory");
  }
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (frond_index i = 0; i < L->n; i++) {
    const double *t = truth + 3 * L->source[i], *u = L->uvw + 3 * i;
    for (int a = 0; a < 3; a++) lo[a] = fmin(lo[a], u[a]), hi[a] = fmax(hi[a], u[a]);
    if (L->role[i] != FROND_LEAF_TESTED || !isfinite(t[0] + t[1] + t[2])) continue;
    double p[3];
    frond_leaf_to_plane(&L->report, 1, t, p);
    q[2 * m] = p[0], q[2 * m + 1] = p[1], w[m] = p[2];
    /* f holds each truth point's distance from its scan point, for now */
    f[m++] = sqrt((p[0] - u[0]) * (p[0] - u[0]) + (p[1] - u[1]) * (p[1] - u[1]) +
                  (p[2] - u[2]) * (p[2] - u[2]));
  }
  /* A truth that cannot be the noiseless form of this scan is refused
   * rather than scored: no finite point, or points a median of more than
   * 5% of the scan's extent from their scan points. */
  double extent = sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                       (hi[2] - lo[2]) * (hi[2] - lo[2]));
  double median = m > 0 ? frond__nth(f, m, m / 2) : NAN;
  if (m == 0 || !(median <= 0.05 * extent)) {
    free(q), free(w), free(f);
    if (m == 0)
      return frond__fail(&L->err, FROND_ERR_INVALID,
                         "the truth has no finite point where the scan has a tested one");
    return frond__fail(&L->err, FROND_ERR_INVALID,
                       "the truth is not this scan's: its points lie a median %.3g from the "
                       "scan's (%.1f%% of the scan's extent %.3g)",
                       median, 100 * median / extent, extent);
  }
  /* across the surface: each true point's distance to it, from its scan
   * point's parameters */
  double *tp = frond__malloc_array(3 * m, sizeof *tp), *st0 = frond__malloc_array(2 * m, sizeof *st0);
  double *dist = frond__malloc_array(m, sizeof *dist);
  frond_status st = FROND_OK;
  if (!tp || !st0 || !dist) st = frond__fail(&L->err, FROND_ERR_NOMEM, "out of memory");
  for (frond_index i = 0, j = 0; i < L->n && st == FROND_OK; i++) {
    const double *t = truth + 3 * L->source[i];
    if (L->role[i] != FROND_LEAF_TESTED || !isfinite(t[0] + t[1] + t[2])) continue;
    frond_leaf_to_plane(&L->report, 1, t, tp + 3 * j);
    st0[2 * j] = L->param[2 * i], st0[2 * j + 1] = L->param[2 * i + 1];
    j++;
  }
  if (st == FROND_OK) st = frond__leaf_nearest(L, m, tp, st0, dist, NULL, &L->err);
  /* the seed's figure for a height field: the height at the true point's
   * (u, v) (the surface - truth along the normal for a parametric fit) */
  if (st == FROND_OK && !L->report.parametric && (st = frond_interp_eval(L->interp, m, q, f, NULL)) < 0)
    frond__fail(&L->err, st, "%s", frond_interp_last_message(L->interp));
  double ss = 0, sd = 0;
  frond_index used = 0, dused = 0;
  for (frond_index j = 0; j < m && st >= 0; j++) {
    if (L->report.parametric) f[j] = dist[j], w[j] = 0;
    if (isfinite(f[j])) ss += (f[j] - w[j]) * (f[j] - w[j]), used++;
    if (isfinite(dist[j])) sd += dist[j] * dist[j], dused++;
  }
  free(q), free(w), free(f), free(tp), free(st0), free(dist);
  if (st < 0) return st;
  *rms = used ? sqrt(ss / (double)used) : NAN;
  if (count) *count = used;
  L->report.truth_distance = dused ? sqrt(sd / (double)dused) : NAN;
  L->report.truth_rms = *rms;
  L->report.truth_sigma = sigma;
  return FROND_OK;
}

const double *frond_leaf_points_param(const frond_leaf *L)
{
  return L && L->have_result ? L->param : NULL;
}
const double *frond_leaf_points_nearest(const frond_leaf *L)
{
  return L && L->have_result ? L->nearest : NULL;
}
const double *frond_leaf_points_distance(const frond_leaf *L)
{
  return L && L->have_result ? L->dist : NULL;
}
const frond_index *frond_leaf_node_sources(const frond_leaf *L)
{
  return L && L->have_result ? L->node_point : NULL;
}
const double *frond_leaf_node_points(const frond_leaf *L)
{
  return L && L->have_result ? L->node_uvw : NULL;
}
const frond_interp *frond_leaf_surface_part(const frond_leaf *L, int k)
{
  if (!L || !L->have_result || k < 0 || k > 2) return NULL;
  return k == 2 ? L->interp : L->part[k];
}

frond_status frond_leaf_evaluate(const frond_leaf *L, frond_index m, const double *st, double *uvw,
                                 double *normal)
{
  if (!L || (m > 0 && (!st || !uvw)) || m < 0) return FROND_ERR_INVALID;
  if (!L->have_result) return FROND_ERR_STATE;
  double *ds = NULL, *dt = NULL;
  if (normal) {
    ds = frond__malloc_array(3 * (m ? m : 1), sizeof *ds);
    dt = frond__malloc_array(3 * (m ? m : 1), sizeof *dt);
    if (!ds || !dt) {
      free(ds), free(dt);
      return FROND_ERR_NOMEM;
    }
  }
  frond_status rc = frond__leaf_surface_eval(L, m, st, uvw, ds, dt);
  for (frond_index i = 0; normal && rc == FROND_OK && i < m; i++) {
    frond__leaf_area_element(ds + 3 * i, dt + 3 * i, normal + 3 * i);
    if (!isfinite(uvw[3 * i])) normal[3 * i] = normal[3 * i + 1] = normal[3 * i + 2] = NAN;
  }
  free(ds), free(dt);
  return rc;
}

const frond_mesh *frond_leaf_mesh(const frond_leaf *L) { return L && L->have_result ? L->mesh : NULL; }
const double *frond_leaf_node_values(const frond_leaf *L)
{
  return L && L->have_result ? L->node_values : NULL;
}
frond_index frond_leaf_outline(const frond_leaf *L, const double **uv)
{
  if (uv) *uv = L && L->have_result ? L->outline : NULL;
  return L && L->have_result ? L->noutline : 0;
}
const frond_interp *frond_leaf_surface(const frond_leaf *L)
{
  return L && L->have_result ? L->interp : NULL;
}

/* ---- the run ------------------------------------------------------------------- */

typedef struct step_clock {
  frond_leaf *L;
  const char *name;
  double t0;
} step_clock;

static step_clock step_begin(frond_leaf *L, const char *name)
{
  if (L->progress) L->progress(L->progress_ctx, name, 0, 0.0);
  return (step_clock){L, name, now()};
}

static void step_end(step_clock c)
{
  if (c.L->progress) c.L->progress(c.L->progress_ctx, c.name, 1, now() - c.t0);
}

/* Keep the points with keep[i]: move the others (scanner coordinates) to
 * the removed list. */
static frond_status split_kept(frond_leaf *L, frond_index n, const double *xyz,
                               const unsigned char *keep, double **kept, frond_index *nkept)
{
  /* the kept points' indices in the run's input: composed over splits */
  frond_index *src = frond__malloc_array(n, sizeof *src);
  if (!src) return frond__fail(&L->err, FROND_ERR_NOMEM, "out of memory");
  frond_index ks = 0;
  for (frond_index i = 0; i < n; i++)
    if (keep[i]) src[ks++] = L->source ? L->source[i] : i;
  free(L->source);
  L->source = src;
  frond_index m = 0;
  for (frond_index i = 0; i < n; i++) m += keep[i] != 0;
  double *k = frond__malloc_array(3 * (m ? m : 1), sizeof *k);
  double *r = realloc(L->removed_xyz, (size_t)(3 * (L->nremoved + n - m) + 3) * sizeof *r);
  if (!k || !r) {
    free(k);
    if (r) L->removed_xyz = r;
    return frond__fail(&L->err, FROND_ERR_NOMEM, "out of memory");
  }
  L->removed_xyz = r;
  frond_index w = 0;
  for (frond_index i = 0; i < n; i++) {
    double *dst = keep[i] ? k + 3 * w++ : r + 3 * L->nremoved++;
    memcpy(dst, xyz + 3 * i, 3 * sizeof *dst);
  }
  *kept = k;
  *nkept = m;
  return FROND_OK;
}

/* The plane frame of the points with keep[i] (keep NULL: all); uvw filled
 * for all n. */
static frond_status make_frame(frond_leaf *L, frond_index n, const double *xyz,
                               const unsigned char *keep, double *uvw)
{
  frond_status st = frond__leaf_plane(n, xyz, keep, L->report.origin, L->report.rotation, &L->err);
  if (st == FROND_OK) frond_leaf_to_plane(&L->report, n, xyz, uvw);
  return st;
}

static frond_status uv_knn(frond_index n, const double *uvw, double **xy, frond__grid **g,
                           frond_error *err)
{
  *xy = frond__malloc_array(2 * n, sizeof **xy);
  if (!*xy) return frond__fail(err, FROND_ERR_NOMEM, "out of memory");
  for (frond_index i = 0; i < n; i++) (*xy)[2 * i] = uvw[3 * i], (*xy)[2 * i + 1] = uvw[3 * i + 1];
  return frond__grid_create(g, n, *xy, 0, err);
}

/* Given boundary points to a loop of kept points: moved into the plane
 * frame, snapped to the nearest scan point (in space for a parametric fit,
 * else over the plane; 2-D points over the domain), repeats dropped,
 * counter-clockwise in the domain dom. */
static frond_status given_loop(frond_leaf *L, const frond__grid *g, const frond__kdtree *tree,
                               const double *dom, frond_index *nloop, frond_index **loop)
{
  frond_index *lp = frond__malloc_array(L->ngiven, sizeof *lp);
  if (!lp) return frond__fail(&L->err, FROND_ERR_NOMEM, "out of memory");
  frond_index m = 0;
  for (frond_index i = 0; i < L->ngiven; i++) {
    double p[3];
    frond_index q;
    if (L->given_dim == 3) frond_leaf_to_plane(&L->report, 1, L->given + 3 * i, p);
    else p[0] = L->given[2 * i], p[1] = L->given[2 * i + 1];
    if (L->given_dim == 3 && L->report.parametric) frond__kdtree_knn(tree, p, 1, &q, NULL);
    else frond__grid_knn(g, p[0], p[1], 1, &q, NULL);
    int seen = 0;
    for (frond_index j = 0; j < m && !seen; j++) seen = lp[j] == q;
    if (!seen) lp[m++] = q;
  }
  if (m < 3) {
    free(lp);
    return frond__fail(&L->err, FROND_ERR_INVALID,
                       "boundary: the given points snap to fewer than 3 distinct scan points");
  }
  double area = 0;
  for (frond_index i = 0, j = m - 1; i < m; j = i++)
    area += dom[3 * lp[j]] * dom[3 * lp[i] + 1] - dom[3 * lp[i]] * dom[3 * lp[j] + 1];
  if (area < 0)
    for (frond_index i = 0; i < m / 2; i++) {
      frond_index t = lp[i];
      lp[i] = lp[m - 1 - i];
      lp[m - 1 - i] = t;
    }
  *nloop = m;
  *loop = lp;
  return FROND_OK;
}

/* The parameters of a parametric fit: the kept points flattened, with the
 * flattening's distortion in the report. */
static frond_status flatten(frond_leaf *L)
{
  frond__flattening fl;
  frond_status st = frond__leaf_flatten(L->n, L->uvw, L->param, &fl, &L->err);
  if (st != FROND_OK) return st;
  frond_leaf_report *R = &L->report;
  R->area_distortion = fl.area_distortion;
  R->area_distortion_p95 = fl.area_distortion_p95;
  R->angle_distortion = fl.angle_distortion;
  R->angle_distortion_p95 = fl.angle_distortion_p95;
  return FROND_OK;
}

/* The domain the steps before the fit see: each point's parameters and its
 * height, dom = (s, t, w), with its grid over (s, t). */
static frond_status make_domain(frond_leaf *L, double *dom, double **xy, frond__grid **g)
{
  for (frond_index i = 0; i < L->n; i++) {
    dom[3 * i] = L->param[2 * i], dom[3 * i + 1] = L->param[2 * i + 1];
    dom[3 * i + 2] = L->uvw[3 * i + 2];
  }
  return uv_knn(L->n, dom, xy, g, &L->err);
}

/* The scan's spacing, the unit of the domain's thresholds: in space for a
 * height field; over the domain for a parametric fit, whose thresholds
 * (outline, petiole) are distances in (s, t). */
static double domain_spacing(frond_leaf *L, const frond__grid *g, const double *dom)
{
  if (!L->report.parametric) return frond__leaf_spacing(g, L->n, L->uvw);
  double *flat = frond__malloc_array(3 * L->n, sizeof *flat);
  if (!flat) return NAN;
  for (frond_index i = 0; i < L->n; i++)
    flat[3 * i] = dom[3 * i], flat[3 * i + 1] = dom[3 * i + 1], flat[3 * i + 2] = 0;
  double h = frond__leaf_spacing(g, L->n, flat);
  free(flat);
  return h;
}

/* The node values of coordinate c (0, 1, 2: u, v, w) into node_uvw at the
 * nodes' positions xy (2 nn: a node's own parameters, or moved out to the
 * margin): the nodes' own coordinates (raw), the greedy insertion's
 * smoothed heights (target, w only, unmoved nodes), or a local quadratic of
 * the coordinate over the domain at the position. */
static frond_status node_values(frond_leaf *L, const frond__grid *g, const double *dom, int c,
                                const double *target, frond_index nn, const double *xy)
{
  double *v = frond__malloc_array(nn, sizeof *v);
  double *aug = frond__malloc_array(3 * (L->n + nn), sizeof *aug);
  frond_index *q = frond__malloc_array(nn, sizeof *q);
  frond_status st = FROND_OK;
  if (!v || !aug || !q) {
    free(v), free(aug), free(q);
    return frond__fail(&L->err, FROND_ERR_NOMEM, "out of memory");
  }
  if (L->raw_values) {
    for (frond_index i = 0; i < nn; i++) v[i] = L->uvw[3 * L->node_point[i] + c];
  } else {
    /* the points as (s, t, coordinate), then the positions to query: the
     * grid g holds the points only */
    for (frond_index i = 0; i < L->n; i++)
      aug[3 * i] = dom[3 * i], aug[3 * i + 1] = dom[3 * i + 1], aug[3 * i + 2] = L->uvw[3 * i + c];
    for (frond_index i = 0; i < nn; i++)
      aug[3 * (L->n + i)] = xy[2 * i], aug[3 * (L->n + i) + 1] = xy[2 * i + 1], q[i] = L->n + i;
    st = frond__leaf_smooth(g, aug, L->smooth_k, nn, q, v, &L->err);
    for (frond_index i = 0; target && c == 2 && i < nn; i++) {
      const double *own = L->param + 2 * L->node_point[i];
      if (xy[2 * i] == own[0] && xy[2 * i + 1] == own[1]) v[i] = target[L->node_point[i]];
    }
  }
  for (frond_index i = 0; i < nn && st == FROND_OK; i++)
    L->node_uvw[3 * i + c] = isfinite(v[i]) ? v[i] : L->uvw[3 * L->node_point[i] + c];
  free(v), free(aug), free(q);
  return st;
}

/* Fit one coordinate's node values on the mesh with the run's scheme and
 * fit options; a warning is kept in L->err and returned (> 0). */
static frond_status fit_part(frond_leaf *L, const double *values, frond_interp **it)
{
  frond_status st = frond_interp_create(it, L->scheme, &L->err);
  if (st != FROND_OK) return st;
  /* a global Rippa run costs n^3 per trial c: beyond a few hundred nodes
   * the patches' median keeps the pipeline within seconds */
  if (frond_scheme_takes_option(L->scheme, "local.global_c_max")) /* also in output.c */
    st = frond_interp_set_option(*it, "local.global_c_max", "150");
  for (int i = 0; i < L->nfit_opts && st == FROND_OK; i++)
    st = frond_interp_set_option(*it, L->fit_opts[i].key, L->fit_opts[i].value);
  if (st == FROND_OK) st = frond_interp_fit_mesh(*it, L->mesh, values);
  if (st != FROND_OK) frond__fail(&L->err, st, "fit: %s", frond_interp_last_message(*it));
  return st;
}

/* The target edge length for about `want` nodes: an equilateral mesh of
 * area A and perimeter P has about A / (0.866 h^2) + P / (2h) nodes. */
static double edge_for_nodes(double area, double perim, double want)
{
  /* want = cp x^2 + pp x with x = 1/h */
  double cp = area / 0.8660254, pp = perim / 2;
  double x = (-pp + sqrt(pp * pp + 4 * cp * want)) / (2 * cp);
  return 1.0 / x;
}

/* The median |log area change| of a flattening past which auto takes the
 * height field for a leaf that does not fold: rolled and cupped blades
 * flatten at 0.00 to 0.04, the shared scans at 0.015 to 0.027 but for one
 * of overlapping layers (0.14). */
#define FLAT_DISTORTION_MAX 0.08

/* in frond_leaf_run: fail the run for an allocation that came back NULL */
#define NOMEM()                                                                                   \
  do {                                                                                            \
    st = frond__fail(&L->err, FROND_ERR_NOMEM, "out of memory");                                  \
    goto done;                                                                                    \
  } while (0)

typedef struct xyz_rec {
  double p[3];
  frond_index i;
} xyz_rec;

static int xyz_cmp(const void *pa, const void *pb)
{
  const xyz_rec *a = pa, *b = pb;
  for (int d = 0; d < 3; d++)
    if (a->p[d] != b->p[d]) return a->p[d] < b->p[d] ? -1 : 1;
  return (a->i > b->i) - (a->i < b->i);
}

/* The scan without exact repeats of a point (the first of each kept, in
 * scan order), into *out (NULL when there are none) with *m points;
 * L->source maps them to the scan's indices.  A repeated point would
 * double its weight in every fit and halve the spacing the thresholds
 * are measured in. */
static frond_status drop_repeats(frond_leaf *L, frond_index n, const double *xyz, double **out,
                                 frond_index *m)
{
  *out = NULL;
  xyz_rec *r = frond__malloc_array(n, sizeof *r);
  unsigned char *first = calloc((size_t)n, 1);
  if (!r || !first) {
    free(r), free(first);
    return frond__fail(&L->err, FROND_ERR_NOMEM, "out of memory");
  }
  for (frond_index i = 0; i < n; i++) {
    memcpy(r[i].p, xyz + 3 * i, sizeof r[i].p);
    r[i].i = i;
  }
  qsort(r, (size_t)n, sizeof *r, xyz_cmp);
  frond_index repeats = 0;
  for (frond_index k = 0; k < n; k++) {
    int same = k > 0 && r[k].p[0] == r[k - 1].p[0] && r[k].p[1] == r[k - 1].p[1] &&
               r[k].p[2] == r[k - 1].p[2];
    if (same) repeats++;
    else first[r[k].i] = 1;
  }
  free(r);
  L->report.duplicates_removed = repeats;
  frond_status st = FROND_OK;
  if (n > 1 && repeats == n - 1) {
    free(first);
    return frond__fail(&L->err, FROND_ERR_INVALID, "all %lld scan points coincide", (long long)n);
  }
  if (repeats > 0) {
    double *u = frond__malloc_array(3 * (n - repeats), sizeof *u);
    double *rm = frond__malloc_array(3 * repeats, sizeof *rm);
    frond_index *src = frond__malloc_array(n - repeats, sizeof *src);
    if (!u || !rm || !src) {
      free(u), free(rm), free(src);
      st = frond__fail(&L->err, FROND_ERR_NOMEM, "out of memory");
    } else { /* the repeats are listed with the removed points */
      frond_index w = 0, d = 0;
      for (frond_index i = 0; i < n; i++)
        if (first[i]) {
          memcpy(u + 3 * w, xyz + 3 * i, 3 * sizeof *u);
          src[w++] = i;
        } else {
          memcpy(rm + 3 * d++, xyz + 3 * i, 3 * sizeof *rm);
        }
      free(L->source);
      L->source = src;
      free(L->removed_xyz);
      L->removed_xyz = rm;
      L->nremoved = d;
      *out = u;
      *m = w;
    }
  }
  free(first);
  return st;
}

/* A removal step may take at most a share cap of the scan's points: past
 * it the run stops and says which option raises the cap. */
static frond_status removal_cap(frond_leaf *L, const char *what, frond_index removed,
                                frond_index points, double cap, const char *option,
                                const char *alt)
{
  if (!((double)removed > cap * (double)points)) return FROND_OK;
  /* the share with the decimals that tell it from the cap */
  double share = 100.0 * (double)removed / (double)points;
  int digits = 1;
  while (digits < 4 && floor(share * pow(10, digits) + 0.5) <= floor(100 * cap * pow(10, digits) + 0.5))
    digits++;
  return frond__fail(&L->err, FROND_ERR_INVALID,
                     "%s would remove %.*f%% of the scan's points (%lld of %lld), more than "
                     "the %g%% allowed (option %s%s%s)",
                     what, digits, share, (long long)removed, (long long)points, 100 * cap, option,
                     alt ? "; or " : "", alt ? alt : "");
}

/* Step 1 after the repeats: isolated points, the fold test, spikes, and
 * the kept points (scanner coordinates) into *kept, L->n of them. */
static frond_status clean_scan(frond_leaf *L, frond_index n, const double *xyz, double **kept)
{
  frond_leaf_report *R = &L->report;
  unsigned char *keep = malloc((size_t)n);
  double *uvw = frond__malloc_array(3 * n, sizeof *uvw), *xy = NULL;
  frond__kdtree *t = NULL;
  frond__grid *g = NULL;
  frond_status st = FROND_OK;
  if (!keep || !uvw) {
    st = frond__fail(&L->err, FROND_ERR_NOMEM, "out of memory");
    goto done;
  }
  memset(keep, 1, (size_t)n);
  frond_index isolated = 0, spikes = 0;
  if ((st = frond__kdtree_create(&t, n, xyz, &L->err)) != FROND_OK) goto done;
  if ((st = frond__leaf_isolated(t, n, xyz, L->outlier_sigmas, keep, &isolated, &L->err)))
    goto done;
  /* the fold test sees every point, in the plane of the points with
   * neighbours (a far outlier would tilt it), before anything that tests
   * heights could remove a fold */
  if ((st = make_frame(L, n, xyz, isolated < n ? keep : NULL, uvw)) != FROND_OK) goto done;
  if ((st = uv_knn(n, uvw, &xy, &g, &L->err)) != FROND_OK) goto done;
  R->fold_fraction = frond__leaf_fold_fraction(g, n, uvw, frond__leaf_spacing(g, n, uvw));
  /* a leaf that is no height field over its plane is fitted as a
   * parametric surface, unless a height field was asked for */
  R->steep_fraction = frond__leaf_steep_fraction(t, n, xyz, isolated < n ? keep : NULL,
                                                 R->rotation + 6);
  R->parametric = L->surface == LEAF_SURFACE_PARAMETRIC ||
                  (L->surface == LEAF_SURFACE_AUTO &&
                   (R->fold_fraction > L->fold_max || R->steep_fraction > L->steep_max));
  if (!R->parametric && R->fold_fraction > L->fold_max) {
    st = frond__fail(&L->err, FROND_ERR_INVALID,
                     "the leaf folds over its least-squares plane: %.1f%% of its points lie "
                     "over or under another part of it (at most %.1f%% allowed, option "
                     "fold.max); a height-field fit would be wrong there (option surface "
                     "parametric or auto fits it)",
                     100 * R->fold_fraction, 100 * L->fold_max);
    goto done;
  }
  if ((st = frond__leaf_spikes(n, xyz, L->outlier_sigmas, keep, &spikes, &L->err))) goto done;
  R->isolated_removed = isolated;
  R->outliers_removed = isolated + spikes;
  if ((st = removal_cap(L, "the outlier test", R->outliers_removed, n, L->outliers_max,
                        "outliers.max", "turn the test off, option outliers off")) != FROND_OK)
    goto done;
  if ((st = split_kept(L, n, xyz, keep, kept, &L->n)) != FROND_OK) goto done;
  if (L->n < 50)
    st = frond__fail(&L->err, FROND_ERR_TOO_FEW, "only %lld points after cleaning (50 needed)",
                     (long long)L->n);
done:
  frond__kdtree_destroy(&t);
  frond__grid_destroy(&g);
  free(keep), free(uvw), free(xy);
  return st;
}

/* The parameters of a height field: each point's (u, v). */
static void plane_params(frond_leaf *L)
{
  for (frond_index i = 0; i < L->n; i++)
    L->param[2 * i] = L->uvw[3 * i], L->param[2 * i + 1] = L->uvw[3 * i + 1];
}

/* Trim the petiole over the parameters (the plane's (u, v) when plane),
 * capped; the kept points (*pts, scanner frame) and their parameters, and
 * the frame again without it.  dom is scratch. */
static frond_status trim_petiole(frond_leaf *L, double **pts, double *dom, int plane)
{
  frond_leaf_report *R = &L->report;
  double *xy = NULL;
  frond__grid *g = NULL;
  unsigned char *keep = malloc((size_t)L->n);
  frond_status st = keep ? make_domain(L, dom, &xy, &g) : FROND_ERR_NOMEM;
  if (st == FROND_OK) {
    memset(keep, 1, (size_t)L->n);
    st = frond__leaf_petiole(L->n, dom, domain_spacing(L, g, dom), keep, &R->petiole_removed,
                             &L->err);
  }
  if (st == FROND_OK)
    st = removal_cap(L, "the petiole trim", R->petiole_removed, R->points - R->duplicates_removed,
                     L->petiole_max, "petiole.max", "turn the trim off, option petiole 0");
  if (st == FROND_OK && R->petiole_removed > 0) {
    double *rest = NULL;
    frond_index m = 0, w = 0;
    for (frond_index i = 0; i < L->n; i++)
      if (keep[i]) L->param[2 * w] = L->param[2 * i], L->param[2 * w + 1] = L->param[2 * i + 1], w++;
    if ((st = split_kept(L, L->n, *pts, keep, &rest, &m)) == FROND_OK) {
      free(*pts);
      *pts = rest;
      L->n = m;
      st = make_frame(L, L->n, *pts, NULL, L->uvw);
      if (st == FROND_OK && plane) plane_params(L);
    }
  }
  if (st == FROND_ERR_NOMEM && !keep) frond__fail(&L->err, st, "out of memory");
  frond__grid_destroy(&g);
  free(xy), free(keep);
  return st;
}

static frond_status frond_leaf_run_body(frond_leaf *L, frond_index n, const double *xyz)
{
  if (!L) return FROND_ERR_INVALID;
  frond_error_clear(&L->err);
  clear_results(L);
  memset(&L->report, 0, sizeof L->report);
  if (!xyz || n < 1) return frond__fail(&L->err, FROND_ERR_TOO_FEW, "no scan points");
  for (frond_index i = 0; i < 3 * n; i++)
    if (!isfinite(xyz[i]))
      return frond__fail(&L->err, FROND_ERR_INVALID, "scan point %lld is not finite",
                         (long long)(i / 3 + 1));
  /* the pipeline's squared distances between neighbours must stay normal
   * doubles: a mean spacing (bounding-box diagonal over sqrt(n)) far below
   * 1e-154 or above 1e154 is refused before any step misreads it (scans
   * rescaled by 1e-158 and 1e150 give the unscaled results) */
  double lo[3] = {xyz[0], xyz[1], xyz[2]}, hi[3] = {xyz[0], xyz[1], xyz[2]};
  for (frond_index i = 1; i < n; i++)
    for (int d = 0; d < 3; d++)
      lo[d] = fmin(lo[d], xyz[3 * i + d]), hi[d] = fmax(hi[d], xyz[3 * i + d]);
  double diag = hypot(hypot(hi[0] - lo[0], hi[1] - lo[1]), hi[2] - lo[2]);
  double mean_spacing = diag / sqrt((double)n);
  if (diag > 0 && (mean_spacing < 1e-160 || mean_spacing > 1e152))
    return frond__fail(&L->err, FROND_ERR_RANGE,
                       "the scan's mean point spacing (about %.3g) is outside 1e-160 to 1e152, "
                       "where the pipeline's squared distances would underflow or overflow: "
                       "rescale the coordinates",
                       mean_spacing);
  frond_leaf_report *R = &L->report;
  R->points = n;
  R->scheme = frond_scheme_name(L->scheme);
  R->raw_values = L->raw_values;
  R->truth_rms = R->truth_sigma = R->truth_distance = NAN;
  frond_status st = FROND_OK, warn = FROND_OK;
  double *pts = NULL, *xy = NULL, *target = NULL, *loo = NULL, *nodexy = NULL, *uniq = NULL;
  double *dom = NULL, *nres = NULL;
  frond__kdtree *tree = NULL;
  frond_mesh *inner = NULL; /* the mesh before its boundary moved out to the edge */
  unsigned char *inside = NULL;
  frond_index *loop = NULL, *nodes = NULL, *tri = NULL, nloop = 0, nnodes = 0, ntri = 0;
  frond__grid *g = NULL;

  /* 1. clean: exact repeats dropped (a scan read twice, overlapping
   * passes); isolated points found; the fold test on the whole scan, in the
   * frame of the points that have neighbours; then the points far off
   * their neighbours' surface.  Each removal is capped. */
  step_clock clk = step_begin(L, "clean");
  if ((st = drop_repeats(L, n, xyz, &uniq, &n)) != FROND_OK) goto done;
  if (uniq) xyz = uniq;
  if ((st = clean_scan(L, n, xyz, &pts)) != FROND_OK) goto done;
  step_end(clk);

  /* 2. frame, petiole (then the frame again without it), parameters: the
   * steps up to the fit work on the domain dom = (s, t, w).  The petiole
   * is looked for over the plane where the leaf is single-valued over it
   * (a thin stalk keeps its length there, while a flattening may shorten
   * it), else over the flattened leaf. */
  clk = step_begin(L, "frame");
  L->uvw = frond__malloc_array(3 * L->n, sizeof *L->uvw);
  L->param = frond__malloc_array(2 * L->n, sizeof *L->param);
  dom = frond__malloc_array(3 * L->n, sizeof *dom);
  if (!L->uvw || !L->param || !dom) NOMEM();
  if ((st = make_frame(L, L->n, pts, NULL, L->uvw)) != FROND_OK) goto done;
  step_end(clk);
  const int plane_trim = R->fold_fraction <= L->fold_max;
  if (L->petiole && plane_trim) {
    clk = step_begin(L, "petiole");
    plane_params(L);
    if ((st = trim_petiole(L, &pts, dom, 1)) != FROND_OK) goto done;
    step_end(clk);
  }
  if (R->parametric) {
    clk = step_begin(L, "flatten");
    if ((st = flatten(L)) != FROND_OK) goto done;
    step_end(clk);
    /* a steep leaf that does not fold, but whose flattening tears or
     * stretches it (a median area change over FLAT_DISTORTION_MAX: scans
     * of overlapping layers), is better served by the height field */
    if (L->surface == LEAF_SURFACE_AUTO && R->fold_fraction <= L->fold_max &&
        R->area_distortion > FLAT_DISTORTION_MAX) {
      R->parametric = 0;
      R->flattening_refused = 1;
    }
  }
  if (!R->parametric) plane_params(L);
  if (L->petiole && !plane_trim) {
    clk = step_begin(L, "petiole");
    if ((st = trim_petiole(L, &pts, dom, !R->parametric)) != FROND_OK) goto done;
    step_end(clk);
  }
  if ((st = make_domain(L, dom, &xy, &g)) != FROND_OK) goto done;

  /* 3. noise floors: the leave-one-out residuals of local quadratics in
   * height (the seed's figures; across the surface for a parametric fit)
   * and across the surface */
  clk = step_begin(L, "noise");
  loo = frond__malloc_array(L->n, sizeof *loo);
  nres = frond__malloc_array(L->n, sizeof *nres);
  if (!loo || !nres) NOMEM();
  if ((st = frond__kdtree_create(&tree, L->n, L->uvw, &L->err)) != FROND_OK) goto done;
  if ((st = frond__leaf_normal_residuals(tree, L->n, L->uvw, L->noise_k, nres, &L->err)) != FROND_OK)
    goto done;
  if (R->parametric) memcpy(loo, nres, (size_t)L->n * sizeof *loo);
  else if ((st = frond__leaf_loo_residuals(g, L->n, L->uvw, L->noise_k, loo, &L->err)) != FROND_OK)
    goto done;
  step_end(clk);

  /* 4. outline */
  clk = step_begin(L, "outline");
  inside = malloc((size_t)L->n);
  if (!inside) NOMEM();
  if (L->boundary == LEAF_BOUNDARY_GIVEN) {
    if (!L->given) {
      st = frond__fail(&L->err, FROND_ERR_INVALID, "boundary given but no boundary points set");
      goto done;
    }
    if ((st = given_loop(L, g, tree, dom, &nloop, &loop)) != FROND_OK) goto done;
    double *poly = frond__malloc_array(2 * nloop, sizeof *poly);
    if (!poly) NOMEM();
    for (frond_index i = 0; i < nloop; i++)
      poly[2 * i] = dom[3 * loop[i]], poly[2 * i + 1] = dom[3 * loop[i] + 1];
    for (frond_index i = 0; i < L->n; i++)
      inside[i] = frond__point_in_polygon(nloop, poly, dom[3 * i], dom[3 * i + 1]);
    for (frond_index i = 0; i < nloop; i++) inside[loop[i]] = 1;
    free(poly);
  } else {
    double alpha = L->boundary == LEAF_BOUNDARY_CONVEX ? 0 : L->alpha;
    if ((st = frond__leaf_outline(L->n, dom, alpha, &nloop, &loop, inside, &L->err)) != FROND_OK)
      goto done;
  }
  double area = 0, perim = 0;
  for (frond_index i = 0, j = nloop - 1; i < nloop; j = i++) {
    const double *a = dom + 3 * loop[j], *b = dom + 3 * loop[i];
    area += 0.5 * (a[0] * b[1] - b[0] * a[1]);
    perim += hypot(b[0] - a[0], b[1] - a[1]);
  }
  L->outline = frond__malloc_array(2 * nloop, sizeof *L->outline);
  if (!L->outline) NOMEM();
  for (frond_index i = 0; i < nloop; i++)
    L->outline[2 * i] = dom[3 * loop[i]], L->outline[2 * i + 1] = dom[3 * loop[i] + 1];
  L->noutline = nloop;
  step_end(clk);

  /* 5. nodes */
  clk = step_begin(L, "nodes");
  frond_index nin = 0;
  for (frond_index i = 0; i < L->n; i++) nin += inside[i] != 0;
  frond_index cap = (frond_index)floor(L->max_fraction * (double)L->n);
  frond_index want = (frond_index)floor(L->node_fraction * (double)L->n);
  if (want > cap) want = cap;
  if (want < 10 || nin < 20) {
    st = frond__fail(&L->err, FROND_ERR_TOO_FEW, "too few points for a mesh: %lld inside the outline, "
                     "a budget of %lld nodes", (long long)nin, (long long)want);
    goto done;
  }
  double h = L->edge > 0 ? L->edge : edge_for_nodes(area, perim, (double)want);
  target = frond__malloc_array(L->n, sizeof *target);
  if (!target) NOMEM();
  int greedy = L->nodes == LEAF_NODES_GREEDY || (L->nodes == LEAF_NODES_AUTO && !frond_qmesh_available());
  if (greedy) {
    frond_index *all = frond__malloc_array(L->n, sizeof *all);
    if (!all) NOMEM();
    for (frond_index i = 0; i < L->n; i++) all[i] = i;
    st = frond__leaf_smooth(g, dom, L->smooth_k, L->n, all, target, &L->err);
    free(all);
    if (st != FROND_OK) goto done;
  }
  frond_index *bnd = frond__malloc_array(nloop, sizeof *bnd);
  if (!bnd) NOMEM();
  memcpy(bnd, loop, (size_t)nloop * sizeof *bnd);
  frond_index nb = L->boundary == LEAF_BOUNDARY_GIVEN ? nloop : frond__leaf_resample_loop(dom, nloop, bnd, h);
  st = frond__leaf_nodes(L, dom, inside, loop, nloop, nb, bnd, h, greedy ? want : cap, target,
                         &nnodes, &nodes, &ntri, &tri);
  free(bnd);
  if (st != FROND_OK) goto done;
  step_end(clk);

  /* 6. the mesh out to the blade's edge (smoothed values: raw ones are
   * the nodes' own), and the node values of every coordinate the surface
   * has as a function */
  clk = step_begin(L, "values");
  L->node_point = nodes;
  nodes = NULL;
  L->node_values = frond__malloc_array(nnodes, sizeof *L->node_values);
  L->node_uvw = frond__malloc_array(3 * nnodes, sizeof *L->node_uvw);
  nodexy = frond__malloc_array(2 * nnodes, sizeof *nodexy);
  double *edgexy = frond__malloc_array(2 * nnodes, sizeof *edgexy);
  if (!L->node_values || !L->node_uvw || !nodexy || !edgexy) {
    free(edgexy);
    NOMEM();
  }
  for (frond_index i = 0; i < nnodes; i++) {
    const double *q = L->param + 2 * L->node_point[i];
    nodexy[2 * i] = q[0], nodexy[2 * i + 1] = q[1];
  }
  R->margin_gap = frond__leaf_margin_gap(g, dom, nloop, loop);
  st = frond_mesh_from_triangles(&inner, nnodes, nodexy, ntri, tri, &L->err);
  frond_index moved = 0;
  /* a given boundary is the edge: the mesh stays inside it */
  if (st == FROND_OK && !L->raw_values && L->boundary != LEAF_BOUNDARY_GIVEN &&
      (moved = frond__leaf_extend_margin(inner, R->margin_gap, edgexy)) < 0)
    st = frond__fail(&L->err, FROND_ERR_NOMEM, "out of memory");
  if (st == FROND_OK && moved == 0) memcpy(edgexy, nodexy, (size_t)(2 * nnodes) * sizeof *edgexy);
  for (int c = R->parametric ? 0 : 2; c < 3 && st == FROND_OK; c++)
    st = node_values(L, g, dom, c, greedy ? target : NULL, nnodes, edgexy);
  for (frond_index i = 0; i < nnodes && st == FROND_OK; i++) {
    L->node_values[i] = L->node_uvw[3 * i + 2];
    if (!R->parametric) L->node_uvw[3 * i] = edgexy[2 * i], L->node_uvw[3 * i + 1] = edgexy[2 * i + 1];
  }
  if (st == FROND_OK) st = frond_mesh_from_triangles(&L->mesh, nnodes, edgexy, ntri, tri, &L->err);
  free(edgexy);
  if (st != FROND_OK) goto done;
  step_end(clk);

  /* 7. fit: w(s, t), and u(s, t), v(s, t) for a parametric surface */
  clk = step_begin(L, "fit");
  double *col = frond__malloc_array(nnodes, sizeof *col);
  if (!col) NOMEM();
  for (int c = R->parametric ? 0 : 2; c < 3 && st == FROND_OK; c++) {
    for (frond_index i = 0; i < nnodes; i++) col[i] = L->node_uvw[3 * i + c];
    frond_status fs = fit_part(L, col, c == 2 ? &L->interp : &L->part[c]);
    if (fs < 0) st = fs;
    else if (fs > 0 && warn == FROND_OK) warn = fs;
  }
  free(col);
  if (st != FROND_OK) goto done;
  R->c = frond_interp_c(L->interp);
  step_end(clk);

  /* 8. score and measure */
  clk = step_begin(L, "score");
  R->triangulation_points = nnodes;
  R->triangles = ntri;
  if ((st = frond__leaf_score(L, loo, nres)) != FROND_OK) goto done;
  if (moved > 0) {
    /* the surface reaches the edge: its area is the unbiased one, and the
     * area without the band is over the mesh of the nodes' own places */
    R->surface_area_margin = R->surface_area, R->projected_area_margin = R->projected_area;
    if ((st = frond__leaf_area(L, inner, &R->surface_area, &R->projected_area, &L->err)) != FROND_OK)
      goto done;
  } else {
    /* raw values (or no room to move): the band between the outline and
     * the blade's edge added at the mean slope */
    R->projected_area_margin = area + perim * R->margin_gap + M_PI * R->margin_gap * R->margin_gap;
    R->surface_area_margin =
        R->surface_area + (R->projected_area > 0 ? R->surface_area / R->projected_area : 1) *
                              (R->projected_area_margin - R->projected_area);
  }
  step_end(clk);
  L->have_result = 1;

done:
  frond__grid_destroy(&g);
  frond__kdtree_destroy(&tree);
  frond_mesh_destroy(&inner);
  free(pts), free(xy), free(target), free(loo), free(nodexy), free(inside), free(uniq);
  free(dom), free(nres);
  free(loop), free(nodes), free(tri);
  if (st != FROND_OK) {
    clear_results(L);
    return st;
  }
  return warn;
}

frond_status frond_leaf_run(frond_leaf *L, frond_index n, const double *xyz)
{
  if (!L) return FROND_ERR_INVALID;
  frond__threads t = frond__threads_enter(L->threads);
  frond_status st = frond_leaf_run_body(L, n, xyz);
  frond__threads_leave(t);
  return st;
}
#undef NOMEM
