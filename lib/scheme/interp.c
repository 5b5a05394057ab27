/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond_interp: one object over every scheme (scheme_impl.h).  It owns
 * what the schemes share: the RBF settings (read by the schemes flagged
 * FROND_SCHEME_FITS_RBF, refused by the others), the Delaunay triangulation
 * of the triangulated schemes, extrapolation's switch, the thread count,
 * and the frame; the scheme's own options and fit live in its state.
 *
 * Schemes work in a power-of-two frame (but for those that normalize
 * themselves, own_frame): the sites scaled by 2^k so that their largest
 * coordinate lies in [1/2, 1).  The scaling is exact, so the triangulation
 * and every value are those of the caller's units at any scale (1e-300 to
 * 1e300), where the Clough-Tocher element's cubed edge lengths and the
 * gradient estimators' products would underflow or overflow; gradients are
 * mapped back by 2^k, Laplacians by 4^k, lengths (c, Rippa's interval) by
 * 2^-k. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "../core/threads.h"
#include "frond/rbf.h"
#include "scheme_impl.h"

struct frond_interp {
  const frond_scheme *scheme;
  void *state;            /* the scheme's options and fit */
  frond_rbf_settings set; /* kernel, shape, c, degree, solver: passed on to the fit */
  int extrapolate;
  int threads;            /* OpenMP threads of its calls; 0: the caller's */
  frond_delaunay_method delaunay;
  const double *user_grad, *user_mid;
  frond_progress_fn progress;
  void *progress_user;
  /* the fit */
  int fitted;
  frond_mesh *mesh;       /* owned when made by the fit */
  const frond_mesh *use;  /* the mesh in use (owned or the caller's), in the caller's units */
  int k;                  /* the frame: the caller's coordinates times 2^k */
  frond_mesh *scaled;     /* use in that frame (owned; NULL when k = 0) */
  const frond_mesh *wm;   /* the mesh the scheme works on: scaled, or use */
  double *wxy;            /* meshless schemes: the sites in the frame (owned; NULL when k = 0) */
  frond_rbf_settings wset; /* the settings in that frame (c and Rippa's interval scaled) */
  double *wgrad, *wmid;   /* ct-user's gradients in that frame */
  double c;
  frond_error err;
};

/* ---- the object -------------------------------------------------------------------- */

static void clear_fit(frond_interp *it)
{
  if (it->state) it->scheme->clear(it->state);
  frond_mesh_destroy(&it->mesh);
  frond_mesh_destroy(&it->scaled);
  free(it->wxy);
  free(it->wgrad);
  free(it->wmid);
  it->wxy = it->wgrad = it->wmid = NULL;
  it->use = it->wm = NULL;
  it->k = 0;
  it->fitted = 0;
  it->c = NAN;
}

frond_status frond_interp_create(frond_interp **out, const frond_scheme *s, frond_error *err)
{
  if (!out) return frond__fail(err, FROND_ERR_INVALID, "frond_interp_create: out is NULL");
  *out = NULL;
  frond_interp *it = calloc(1, sizeof *it);
  if (!it) return frond__fail(err, FROND_ERR_NOMEM, "out of memory");
  frond_rbf_settings_default(&it->set);
  it->scheme = s ? s : frond_scheme_ct_rbf_local;
  it->delaunay = FROND_DELAUNAY_INCREMENTAL;
  it->c = NAN;
  if (it->scheme->defaults) it->scheme->defaults(&it->set);
  frond_status st = it->scheme->create(it->scheme, &it->state, err);
  if (st < 0) {
    free(it);
    return st;
  }
  *out = it;
  return FROND_OK;
}

const frond_scheme *frond_interp_scheme(const frond_interp *it) { return it ? it->scheme : NULL; }

void frond_interp_destroy(frond_interp **it)
{
  if (!it || !*it) return;
  clear_fit(*it);
  (*it)->scheme->destroy((*it)->state);
  free(*it);
  *it = NULL;
}

/* Whether the scheme reads the RBF settings.  The others refuse them rather
 * than ignore them; outside the hull they extrapolate with MQ at Franke's c. */
static int uses_rbf(const frond_scheme *s) { return (s->flags & FROND_SCHEME_FITS_RBF) != 0; }

/* The names of the schemes for which pred holds, as "a, b and c". */
static void scheme_list(char *buf, size_t size, int (*pred)(const frond_scheme *, const void *),
                        const void *arg)
{
  int count = 0, total = 0;
  for (int i = 0; frond_scheme_at(i); i++) total += pred(frond_scheme_at(i), arg);
  buf[0] = '\0';
  for (int i = 0; frond_scheme_at(i); i++) {
    if (!pred(frond_scheme_at(i), arg)) continue;
    size_t len = strlen(buf);
    snprintf(buf + len, size - len, "%s%s", count == 0 ? "" : count == total - 1 ? " and " : ", ",
             frond_scheme_at(i)->name);
    count++;
  }
}

static int fits_rbf(const frond_scheme *s, const void *arg) { return (void)arg, uses_rbf(s); }
static int takes_key(const frond_scheme *s, const void *key)
{
  return frond_scheme_takes_option(s, key);
}

static frond_status no_rbf(frond_interp *it, const char *what)
{
  char names[256];
  scheme_list(names, sizeof names, fits_rbf, NULL);
  return frond__fail(&it->err, FROND_ERR_INVALID,
                     "scheme %s fits no RBF: %s does not apply to it (it does to %s)",
                     it->scheme->name, what, names);
}

/* The typed setters go through a scratch RBF, whose setters own the
 * validation, so that both objects accept exactly the same values. */
static frond_status through_rbf(frond_interp *it, frond_status (*set)(frond_rbf *, const void *),
                                const void *arg)
{
  if (!uses_rbf(it->scheme)) return no_rbf(it, "an RBF setting");
  frond_rbf *r = NULL;
  frond_status st = frond_rbf_create(&r, NULL, &it->err);
  if (st >= 0) st = frond_rbf_set_settings(r, &it->set);
  if (st >= 0) st = set(r, arg);
  if (st < 0 && r) frond__fail(&it->err, st, "%s", frond_rbf_last_message(r));
  if (st >= 0) {
    clear_fit(it);
    it->set = *frond_rbf_settings_of(r);
  }
  frond_rbf_destroy(&r);
  return st;
}

static frond_status set_kernel(frond_rbf *r, const void *a) { return frond_rbf_set_kernel(r, a); }
static frond_status set_shape(frond_rbf *r, const void *a) { return frond_rbf_set_shape(r, a); }
static frond_status set_c(frond_rbf *r, const void *a) { return frond_rbf_set_c(r, *(const double *)a); }
static frond_status set_degree(frond_rbf *r, const void *a)
{
  return frond_rbf_set_degree(r, *(const int *)a);
}
static frond_status set_solver(frond_rbf *r, const void *a) { return frond_rbf_set_solver(r, a); }

frond_status frond_interp_set_kernel(frond_interp *it, const frond_kernel *k)
{
  return it ? through_rbf(it, set_kernel, k) : FROND_ERR_INVALID;
}
frond_status frond_interp_set_shape(frond_interp *it, const frond_shape *s)
{
  return it ? through_rbf(it, set_shape, s) : FROND_ERR_INVALID;
}
frond_status frond_interp_set_c(frond_interp *it, double c)
{
  return it ? through_rbf(it, set_c, &c) : FROND_ERR_INVALID;
}
frond_status frond_interp_set_degree(frond_interp *it, int degree)
{
  return it ? through_rbf(it, set_degree, &degree) : FROND_ERR_INVALID;
}
frond_status frond_interp_set_solver(frond_interp *it, const frond_solver *s)
{
  return it ? through_rbf(it, set_solver, s) : FROND_ERR_INVALID;
}

frond_status frond_interp_set_settings(frond_interp *it, const frond_rbf_settings *s)
{
  if (!it) return FROND_ERR_INVALID;
  if (!s) return frond__fail(&it->err, FROND_ERR_INVALID, "settings are NULL");
  if (!uses_rbf(it->scheme)) return no_rbf(it, "frond_interp_set_settings");
  clear_fit(it);
  it->set = *s;
  return FROND_OK;
}

frond_status frond_interp_set_progress(frond_interp *it, frond_progress_fn fn, void *user)
{
  if (!it) return FROND_ERR_INVALID;
  it->progress = fn;
  it->progress_user = user;
  return FROND_OK;
}

const frond_rbf_settings *frond_interp_settings(const frond_interp *it)
{
  return it ? &it->set : NULL;
}

frond_status frond_interp_set_gradients(frond_interp *it, const double *grad, const double *mid)
{
  if (!it) return FROND_ERR_INVALID;
  clear_fit(it);
  it->user_grad = grad;
  it->user_mid = mid;
  return FROND_OK;
}

frond_status frond_interp_set_option(frond_interp *it, const char *key, const char *value)
{
  if (!it) return FROND_ERR_INVALID;
  if (!key || !value) return frond__fail(&it->err, FROND_ERR_INVALID, "option key or value is NULL");
  if (!strcmp(key, "threads")) {
    int k;
    if (!frond__parse_threads(value, &k))
      return frond__fail(&it->err, FROND_ERR_INVALID, "threads must be an integer 0..1024, got '%s'",
                         value);
    it->threads = k;
    return FROND_OK;
  }
  if (!strcmp(key, "extrapolate")) {
    int flag;
    if (!frond__parse_flag(value, &flag))
      return frond__fail(&it->err, FROND_ERR_INVALID, "%s must be 0 or 1, got '%s'", key, value);
    clear_fit(it);
    it->extrapolate = flag;
    return FROND_OK;
  }
  if (!strcmp(key, "delaunay")) {
    if (!frond_scheme_is_triangulated(it->scheme))
      return frond__fail(&it->err, FROND_ERR_INVALID,
                         "option delaunay applies to the triangulated schemes, not %s",
                         it->scheme->name);
    if (strcmp(value, "incremental") && strcmp(value, "qhull"))
      return frond__fail(&it->err, FROND_ERR_INVALID,
                         "delaunay must be incremental or qhull, got '%s'", value);
    clear_fit(it);
    it->delaunay = value[0] == 'q' ? FROND_DELAUNAY_QHULL : FROND_DELAUNAY_INCREMENTAL;
    return FROND_OK;
  }
  if (frond_scheme_takes_option(it->scheme, key)) {
    frond_status st = it->scheme->set_option(it->state, key, value, &it->err);
    if (st >= 0) clear_fit(it);
    return st;
  }
  /* a scheme's own option is refused by the others */
  char names[256];
  scheme_list(names, sizeof names, takes_key, key);
  if (names[0])
    return frond__fail(&it->err, FROND_ERR_INVALID, "option %s applies to %s %s only, not %s",
                       key, strchr(names, ' ') ? "schemes" : "scheme", names, it->scheme->name);
  if (!uses_rbf(it->scheme) && frond_rbf_settings_has_key(key)) {
    char what[96];
    snprintf(what, sizeof what, "option %s", key);
    return no_rbf(it, what);
  }
  frond_rbf_settings set = it->set;
  frond_status st = frond_rbf_settings_set(&set, key, value, &it->err);
  if (st < 0) return st;
  clear_fit(it);
  it->set = set;
  return FROND_OK;
}

/* The largest coordinate magnitude of n sites, as the k that puts it in
 * [1/2, 1) times 2^k; 0 for all-zero or non-finite coordinates. */
static int frame_exponent(frond_index n, const double *xy)
{
  double m = 0;
  for (frond_index i = 0; i < 2 * n; i++) m = fmax(m, fabs(xy[i]));
  return m > 0 && isfinite(m) ? -(ilogb(m) + 1) : 0;
}

/* A copy of n values (count per item) times 2^e; NULL in, NULL out. */
static frond_status scaled_copy(const double *v, frond_index count, int e, double **out,
                                frond_error *err)
{
  *out = NULL;
  if (!v) return FROND_OK;
  *out = frond__malloc_array(count, sizeof(double));
  if (!*out) return frond__fail(err, FROND_ERR_NOMEM, "out of memory");
  for (frond_index i = 0; i < count; i++) (*out)[i] = ldexp(v[i], e);
  return FROND_OK;
}

/* The settings' lengths (a fixed c, Rippa's interval) times 2^k. */
static void scale_lengths(frond_rbf_settings *s, int k)
{
  if (s->c > 0) s->c = ldexp(s->c, k);
  frond_shape_options *so = &s->shape_opts;
  if (so->c_min > 0) so->c_min = ldexp(so->c_min, k);
  if (so->c_max > 0) so->c_max = ldexp(so->c_max, k);
}

/* A fit's end: kept, or cleared with its message. */
static frond_status fit_done(frond_interp *it, frond_status st)
{
  if (st < 0) {
    frond_error keep = it->err;
    clear_fit(it);
    it->err = keep;
    return st;
  }
  it->fitted = 1;
  return st;
}

/* The scheme's frame for mesh: the scaled mesh, settings and gradients. */
static frond_status make_frame(frond_interp *it, const frond_mesh *mesh)
{
  const frond_index n = frond_mesh_npoints(mesh), nt = frond_mesh_ntriangles(mesh);
  it->wset = it->set;
  it->k = it->scheme->own_frame ? 0 : frame_exponent(n, frond_mesh_xy(mesh));
  it->wm = mesh;
  const int k = it->k;
  frond_status st = scaled_copy(it->user_grad, 2 * n, -k, &it->wgrad, &it->err);
  if (st >= 0) st = scaled_copy(it->user_mid, 6 * nt, -k, &it->wmid, &it->err);
  if (st < 0 || k == 0) return st;
  scale_lengths(&it->wset, k);
  double *sxy = NULL;
  if ((st = scaled_copy(frond_mesh_xy(mesh), 2 * n, k, &sxy, &it->err)) < 0) return st;
  st = frond_mesh_from_triangles(&it->scaled, n, sxy, nt, frond_mesh_triangles(mesh), &it->err);
  free(sxy);
  if (st < 0) return st;
  it->wm = it->scaled;
  return FROND_OK;
}

/* Sites nearer than this fraction of their extent: a triangle (or a local
 * fit) between two of them has a slope of (difference of values) / (a few
 * rounding units), so the schemes in the frame (all but rbf, which warns and
 * truncates) refuse them as they refuse coincident ones. */
#define NEAR_SITES_REL 1e-12

static frond_status check_near_sites(frond_interp *it, frond_index n, const double *xy)
{
  frond_index a = -1, b = -1;
  double d = 0;
  int near = frond__find_near_sites(n, xy, NEAR_SITES_REL, &a, &b, &d);
  if (near < 0) return frond__fail(&it->err, FROND_ERR_NOMEM, "out of memory");
  if (!near) return FROND_OK;
  return frond__fail(&it->err, FROND_ERR_DUPLICATE,
                     "sites %lld and %lld nearly coincide (%.3g apart, under %g of the sites' "
                     "extent): a slope between them would mean nothing; merge or drop one",
                     (long long)a, (long long)b, d, NEAR_SITES_REL);
}

/* The scheme's fit in the frame, its c mapped back. */
static frond_status scheme_fit(frond_interp *it, frond_index n, const double *xy,
                               const frond_mesh *mesh, const double *f)
{
  frond__fit_input in = {n,         xy,       f,               mesh,         &it->wset,
                         it->wgrad, it->wmid, it->extrapolate, it->progress, it->progress_user};
  double c = NAN;
  frond_status st = it->scheme->fit(it->state, &in, &c, &it->err);
  if (st >= 0) it->c = c;
  return st;
}

static frond_status fit_common(frond_interp *it, const frond_mesh *mesh, const double *f)
{
  it->use = mesh;
  frond_status st = it->scheme->own_frame
                        ? FROND_OK
                        : check_near_sites(it, frond_mesh_npoints(mesh), frond_mesh_xy(mesh));
  if (st >= 0) st = make_frame(it, mesh);
  if (st >= 0)
    st = scheme_fit(it, frond_mesh_npoints(it->wm), frond_mesh_xy(it->wm),
                    frond_scheme_is_triangulated(it->scheme) ? it->wm : NULL, f);
  return fit_done(it, st);
}

/* A meshless fit: the sites in the frame. */
static frond_status fit_points(frond_interp *it, const frond_points *p)
{
  const frond_index n = frond_points_count(p);
  const double *xy = frond_points_xy(p);
  it->wset = it->set;
  it->k = it->scheme->own_frame ? 0 : frame_exponent(n, xy);
  frond_status st = it->scheme->own_frame ? FROND_OK : check_near_sites(it, n, xy);
  if (st >= 0 && it->k != 0) {
    scale_lengths(&it->wset, it->k);
    st = scaled_copy(xy, 2 * n, it->k, &it->wxy, &it->err);
    xy = it->wxy;
  }
  if (st >= 0) st = scheme_fit(it, n, xy, NULL, frond_points_values(p));
  return fit_done(it, st);
}

static frond_status frond_interp_fit_body(frond_interp *it, const frond_points *p)
{
  if (!it) return FROND_ERR_INVALID;
  frond_error_clear(&it->err);
  clear_fit(it);
  if (!p || frond_points_nvalues(p) < 1)
    return frond__fail(&it->err, FROND_ERR_INVALID, "fit needs points with values");
  if (!frond_scheme_is_triangulated(it->scheme)) return fit_points(it, p);
  frond_status st = frond_mesh_delaunay(&it->mesh, frond_points_count(p), frond_points_xy(p),
                                        it->delaunay, &it->err);
  if (st < 0) return st;
  return fit_common(it, it->mesh, frond_points_values(p));
}

frond_status frond_interp_fit(frond_interp *it, const frond_points *p)
{
  if (!it) return FROND_ERR_INVALID;
  frond__threads t = frond__threads_enter(it->threads);
  frond_status st = frond_interp_fit_body(it, p);
  frond__threads_leave(t);
  return st;
}

static frond_status frond_interp_fit_mesh_body(frond_interp *it, const frond_mesh *mesh, const double *f)
{
  if (!it) return FROND_ERR_INVALID;
  frond_error_clear(&it->err);
  clear_fit(it);
  if (!mesh || !f) return frond__fail(&it->err, FROND_ERR_INVALID, "fit_mesh needs a mesh and values");
  return fit_common(it, mesh, f);
}

frond_status frond_interp_fit_mesh(frond_interp *it, const frond_mesh *mesh, const double *f)
{
  if (!it) return FROND_ERR_INVALID;
  frond__threads t = frond__threads_enter(it->threads);
  frond_status st = frond_interp_fit_mesh_body(it, mesh, f);
  frond__threads_leave(t);
  return st;
}

static frond_status frond_interp_eval_body(const frond_interp *it, frond_index m, const double *q,
                                           double *val, double *grad, double *lap)
{
  if (!it) return FROND_ERR_INVALID;
  if (!it->fitted) return FROND_ERR_STATE;
  if (m < 0 || (m > 0 && (!q || !val))) return FROND_ERR_INVALID;
  if (lap && !(it->scheme->flags & FROND_SCHEME_LAPLACIANS)) return FROND_ERR_UNSUPPORTED;
  if (m == 0) return FROND_OK;
  if (it->k == 0) return it->scheme->eval(it->state, m, q, val, grad, lap);
  /* in the scheme's frame, a block of queries at a time */
  enum { BLOCK = 65536 };
  double *sq = frond__malloc_array(2 * (m < BLOCK ? m : BLOCK), sizeof(double));
  if (!sq) return FROND_ERR_NOMEM;
  frond_status st = FROND_OK;
  for (frond_index i0 = 0; i0 < m && st >= 0; i0 += BLOCK) {
    frond_index len = m - i0 < BLOCK ? m - i0 : BLOCK;
    for (frond_index i = 0; i < 2 * len; i++) sq[i] = ldexp(q[2 * i0 + i], it->k);
    double *g = grad ? grad + 2 * i0 : NULL, *l = lap ? lap + i0 : NULL;
    st = it->scheme->eval(it->state, len, sq, val + i0, g, l);
    if (g)
      for (frond_index i = 0; i < 2 * len; i++) g[i] = ldexp(g[i], it->k);
    if (l)
      for (frond_index i = 0; i < len; i++) l[i] = ldexp(l[i], 2 * it->k);
  }
  free(sq);
  return st;
}

frond_status frond_interp_eval_laplacian(const frond_interp *it, frond_index m, const double *q,
                                         double *val, double *grad, double *lap)
{
  if (!it) return FROND_ERR_INVALID;
  frond__threads t = frond__threads_enter(it->threads);
  frond_status st = frond_interp_eval_body(it, m, q, val, grad, lap);
  frond__threads_leave(t);
  return st;
}

frond_status frond_interp_eval(const frond_interp *it, frond_index m, const double *q,
                               double *val, double *grad)
{
  return frond_interp_eval_laplacian(it, m, q, val, grad, NULL);
}

const char *frond_interp_last_message(const frond_interp *it) { return it ? it->err.message : ""; }
const frond_mesh *frond_interp_mesh(const frond_interp *it)
{
  return it && it->fitted && frond_scheme_is_triangulated(it->scheme) ? it->use : NULL;
}
double frond_interp_c(const frond_interp *it)
{
  return it && it->fitted ? ldexp(it->c, -it->k) : NAN;
}
