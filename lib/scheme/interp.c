/* frond_interp: one face over every interpolation scheme.  A scheme is a row
 * of a table: its family (global RBF, Clough-Tocher, piecewise linear) gives
 * the fit and evaluation, and CT rows name their gradient estimator.
 *
 * The triangulated families work in a power-of-two frame: the mesh's sites
 * scaled by 2^k so that their largest coordinate lies in [1/2, 1).  The
 * scaling is exact, so the triangulation and every value are those of the
 * caller's units at any scale (1e-300 to 1e300), where the Clough-Tocher
 * element's cubed edge lengths and the gradient estimators' products
 * would underflow or overflow; gradients are mapped back by 2^k, lengths
 * (c, Rippa's interval) by 2^-k.  The global RBF normalizes on its own. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "../core/threads.h"
#include "frond/ct.h"
#include "frond/interp.h"
#include "frond/rbf.h"

typedef struct scheme_family scheme_family;

struct frond_scheme {
  const char *name;
  const char *description;
  const scheme_family *family;
  const char *estimator; /* CT rows: the gradient estimator's name */
};

struct frond_interp {
  const frond_scheme *scheme;
  frond_rbf_settings set; /* kernel, shape, c, degree, solver: passed on to the fit */
  frond_rbf *model;       /* rbf: the fitted RBF; ct-rbf-global: its global RBF outside */
  int extrapolate, neighbors, per_patch_c, reduced;
  int threads;            /* OpenMP threads of its calls; 0: the caller's */
  frond_index global_c_max;
  frond_delaunay_method delaunay;
  const double *user_grad, *user_mid;
  /* the fit */
  int fitted;
  frond_mesh *mesh;       /* owned when made by the fit */
  const frond_mesh *use;  /* the mesh in use (owned or the caller's), in the caller's units */
  int k;                  /* the families' frame: the caller's coordinates times 2^k */
  frond_mesh *scaled;     /* use in that frame (owned; NULL when k = 0) */
  const frond_mesh *wm;   /* the mesh the families work on: scaled, or use */
  frond_rbf_settings wset; /* the settings in that frame (c and Rippa's interval scaled) */
  double *wgrad, *wmid;   /* ct-user's gradients in that frame */
  frond_index *boundary;  /* extrapolation: the boundary edges of wm, as 3 t + k (the edge
                             opposite vertex k of triangle t) */
  frond_index nboundary;
  frond_locator *loc;
  frond_ct *ct;
  double *f;              /* values at the mesh vertices (linear, extrapolation) */
  int global_outside;     /* ct-rbf-global: model holds the fitted global RBF */
  double c;
  frond_error err;
};

struct scheme_family {
  frond_status (*fit)(frond_interp *it, const frond_mesh *mesh, const double *f);
  frond_status (*eval)(const frond_interp *it, frond_index m, const double *q, double *val,
                       double *grad);
};

/* ---- the families ------------------------------------------------------------ */

/* The global RBF of the settings through the sites, in it->model. */
static frond_status model_fit(frond_interp *it, frond_index n, const double *xy, int nvalues,
                              const double *f)
{
  frond_status st = it->model ? FROND_OK : frond_rbf_create(&it->model, NULL, &it->err);
  if (st >= 0) st = frond_rbf_set_settings(it->model, &it->wset);
  if (st >= 0) st = frond_rbf_fit(it->model, n, xy, nvalues, f);
  if (st != FROND_OK && it->model) frond__fail(&it->err, st, "%s", frond_rbf_last_message(it->model));
  if (st >= 0) it->c = frond_rbf_c(it->model);
  return st;
}

static frond_status rbf_fit(frond_interp *it, const frond_mesh *mesh, const double *f)
{
  return model_fit(it, frond_mesh_npoints(mesh), frond_mesh_xy(mesh), 1, f);
}

static frond_status rbf_eval(const frond_interp *it, frond_index m, const double *q, double *val,
                             double *grad)
{
  return frond_rbf_eval(it->model, m, q, val, grad, NULL);
}

/* Outside the triangulation: a local RBF on the nearest sites of each point. */
enum { EXTRAPOLATE_SITES = 20 };

/* The extrapolant for the outside point q at q and at p: the local RBF of
 * q's nearest sites (or ct-rbf-global's own RBF), eq and its gradient at q,
 * ep at p. */
static frond_status extrapolant(const frond_interp *it, const double *q, const double *p,
                                double *eq, double *grad, double *ep)
{
  if (it->global_outside) {
    frond_status st = frond_rbf_eval(it->model, 1, q, eq, grad, NULL);
    if (st >= 0) st = frond_rbf_eval(it->model, 1, p, ep, NULL, NULL);
    return st < 0 ? st : FROND_OK;
  }
  const frond_mesh *m = it->wm;
  const double *xy = frond_mesh_xy(m);
  frond_index n = frond_mesh_npoints(m), k = n < EXTRAPOLATE_SITES ? n : EXTRAPOLATE_SITES;
  /* k nearest by a partial selection: outside points are few, and this keeps
   * the evaluation free of shared mutable state */
  frond_index idx[EXTRAPOLATE_SITES];
  double d2[EXTRAPOLATE_SITES];
  int len = 0;
  for (frond_index i = 0; i < n; i++) {
    double dx = xy[2 * i] - q[0], dy = xy[2 * i + 1] - q[1], d = dx * dx + dy * dy;
    if (len == k && d >= d2[k - 1]) continue;
    int j = len < k ? len++ : (int)k - 1;
    while (j > 0 && d2[j - 1] > d) {
      d2[j] = d2[j - 1];
      idx[j] = idx[j - 1];
      j--;
    }
    d2[j] = d;
    idx[j] = i;
  }
  double sxy[2 * EXTRAPOLATE_SITES], sf[EXTRAPOLATE_SITES];
  for (int j = 0; j < len; j++) {
    sxy[2 * j] = xy[2 * idx[j]];
    sxy[2 * j + 1] = xy[2 * idx[j] + 1];
    sf[j] = it->f[idx[j]];
  }
  frond_rbf *r = NULL;
  const frond_kernel *kern = frond_rbf_settings_kernel(&it->wset);
  frond_status st = frond_rbf_create(&r, kern, NULL);
  if (st < 0) return st;
  if (kern->uses_c) {
    if (it->c > 0) st = frond_rbf_set_c(r, it->c);
    else st = frond_rbf_set_shape(r, frond_shape_franke);
  }
  if (st >= 0) st = frond_rbf_fit(r, len, sxy, 1, sf);
  if (st >= 0) st = frond_rbf_eval(r, 1, q, eq, grad, NULL);
  if (st >= 0) st = frond_rbf_eval(r, 1, p, ep, NULL, NULL);
  frond_rbf_destroy(&r);
  return st < 0 ? st : FROND_OK;
}

/* The point of the mesh boundary nearest to q, moved a hair (1e-10 of the
 * way to its triangle's centroid) inside, where the interpolant is defined. */
static void boundary_point(const frond_interp *it, const double *q, double p[2])
{
  const frond_mesh *m = it->wm;
  const double *xy = frond_mesh_xy(m);
  const frond_index *tri = frond_mesh_triangles(m);
  double best = INFINITY;
  p[0] = q[0], p[1] = q[1];
  for (frond_index e = 0; e < it->nboundary; e++) {
    const frond_index *v = tri + 3 * (it->boundary[e] / 3);
    const int k = (int)(it->boundary[e] % 3);
    const double *a = xy + 2 * v[(k + 1) % 3], *b = xy + 2 * v[(k + 2) % 3], *c = xy + 2 * v[k];
    double ex = b[0] - a[0], ey = b[1] - a[1], len2 = ex * ex + ey * ey;
    double t = len2 > 0 ? ((q[0] - a[0]) * ex + (q[1] - a[1]) * ey) / len2 : 0;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    double px = a[0] + t * ex, py = a[1] + t * ey, d = hypot(q[0] - px, q[1] - py);
    if (!(d < best)) continue;
    best = d;
    double cx = (a[0] + b[0] + c[0]) / 3, cy = (a[1] + b[1] + c[1]) / 3;
    p[0] = px + 1e-10 * (cx - px);
    p[1] = py + 1e-10 * (cy - py);
  }
}

/* Outside the triangulation, continuous across its boundary: the
 * interpolant at the nearest boundary point p, plus the extrapolant's
 * change from p to q; the gradient is the extrapolant's.  inside()
 * evaluates the interpolant where it is defined (NaN elsewhere). */
static frond_status extrapolate_outside(const frond_interp *it, frond_index m, const double *q,
                                        double *val, double *grad,
                                        frond_status (*inside)(const frond_interp *,
                                                               const double *, double *))
{
  for (frond_index i = 0; i < m; i++) {
    if (!isnan(val[i])) continue;
    double g[2], p[2], eq, ep, sp;
    boundary_point(it, q + 2 * i, p);
    frond_status st = extrapolant(it, q + 2 * i, p, &eq, grad ? g : NULL, &ep);
    if (st >= 0) st = inside(it, p, &sp);
    if (st < 0) return st;
    val[i] = isnan(sp) ? eq : sp + (eq - ep);
    if (grad) {
      grad[2 * i] = g[0];
      grad[2 * i + 1] = g[1];
    }
  }
  return FROND_OK;
}

static frond_status mesh_setup(frond_interp *it, const frond_mesh *mesh, const double *f)
{
  frond_index n = frond_mesh_npoints(mesh), nt = frond_mesh_ntriangles(mesh);
  it->f = frond__malloc_array(n, sizeof(double));
  if (!it->f) return frond__fail(&it->err, FROND_ERR_NOMEM, "out of memory");
  memcpy(it->f, f, sizeof(double) * (size_t)n);
  if (it->extrapolate) {
    const frond_index *nb = frond_mesh_neighbors(mesh);
    frond_index count = 0;
    for (frond_index e = 0; e < 3 * nt; e++) count += nb[e] < 0;
    it->boundary = frond__malloc_array(count, sizeof *it->boundary);
    if (!it->boundary) return frond__fail(&it->err, FROND_ERR_NOMEM, "out of memory");
    for (frond_index e = 0; e < 3 * nt; e++)
      if (nb[e] < 0) it->boundary[it->nboundary++] = e;
  }
  return frond_locator_create(&it->loc, mesh, &it->err);
}

static frond_status ct_fit(frond_interp *it, const frond_mesh *mesh, const double *f)
{
  frond_status st = mesh_setup(it, mesh, f);
  if (st < 0) return st;
  const frond_gradient_estimator *est = frond_gradient_by_name(it->scheme->estimator);
  if (!est) return frond__fail(&it->err, FROND_ERR_UNKNOWN_NAME, "no estimator '%s'",
                               it->scheme->estimator);
  const frond_solver *sv = frond_rbf_settings_solver(&it->set);
  if (est == frond_gradient_rbf_local &&
      (!(sv->flags & FROND_SOLVER_DENSE) || (sv->flags & FROND_SOLVER_DISTRIBUTED)))
    return frond__fail(&it->err, FROND_ERR_UNSUPPORTED,
                       "scheme %s solves small dense patch systems, which solver %s does not "
                       "take: use --scheme rbf or ct-rbf-global with it",
                       it->scheme->name, sv->name);
  frond_gradient_problem p;
  frond_gradient_problem_init(&p);
  p.mesh = mesh;
  p.f = f;
  p.rbf = &it->wset;
  p.neighbors = it->neighbors;
  p.per_patch_c = it->per_patch_c;
  p.global_c_max = it->global_c_max;
  p.user_grad = it->wgrad;
  p.user_mid = it->wmid;
  double c_used = NAN;
  p.c_used = &c_used;
  frond_index n = frond_mesh_npoints(mesh), nt = frond_mesh_ntriangles(mesh);
  double *grad = frond__malloc_array(2 * n, sizeof(double));
  int with_mid = !it->reduced && (est->gives_midpoints || (p.user_mid != NULL));
  double *mid = with_mid ? frond__malloc_array(6 * nt, sizeof(double)) : NULL;
  if (!grad || (with_mid && !mid)) {
    free(grad);
    free(mid);
    return frond__fail(&it->err, FROND_ERR_NOMEM, "out of memory");
  }
  frond_status warn = est->estimate(&p, grad, mid, &it->err);
  char note[FROND_MESSAGE_MAX] = "";
  if (warn > 0) snprintf(note, sizeof note, "%s", it->err.message);
  if (warn >= 0) st = frond_ct_create(&it->ct, mesh, f, grad, mid, &it->err);
  free(grad);
  free(mid);
  if (warn < 0) return warn;
  if (st < 0) return st;
  it->c = c_used;
  if (it->extrapolate && est == frond_gradient_rbf_global) {
    /* outside the hull, ct-rbf-global evaluates its own global RBF */
    st = model_fit(it, frond_mesh_npoints(mesh), frond_mesh_xy(mesh), 1, f);
    if (st < 0) return st;
    it->global_outside = 1;
  }
  if (warn > 0) frond__fail(&it->err, warn, "%s", note);
  return warn;
}

static frond_status ct_inside(const frond_interp *it, const double *p, double *v)
{
  return frond_ct_eval(it->ct, it->loc, 1, p, v, NULL, NULL);
}

static frond_status ct_eval(const frond_interp *it, frond_index m, const double *q, double *val,
                            double *grad)
{
  frond_status st = frond_ct_eval(it->ct, it->loc, m, q, val, grad, NULL);
  if (st < 0 || !it->extrapolate) return st;
  return extrapolate_outside(it, m, q, val, grad, ct_inside);
}

static frond_status linear_fit(frond_interp *it, const frond_mesh *mesh, const double *f)
{
  return mesh_setup(it, mesh, f);
}

static frond_status linear_values(const frond_interp *it, frond_index m, const double *q,
                                  double *val, double *grad);

static frond_status linear_inside(const frond_interp *it, const double *p, double *v)
{
  return linear_values(it, 1, p, v, NULL);
}

static frond_status linear_eval(const frond_interp *it, frond_index m, const double *q,
                                double *val, double *grad)
{
  frond_status st = linear_values(it, m, q, val, grad);
  if (st < 0 || !it->extrapolate) return st;
  return extrapolate_outside(it, m, q, val, grad, linear_inside);
}

/* The piecewise linear interpolant, NaN outside the triangulation. */
static frond_status linear_values(const frond_interp *it, frond_index m, const double *q,
                                  double *val, double *grad)
{
  const frond_index *tri = frond_mesh_triangles(it->wm);
  const double *xy = frond_mesh_xy(it->wm);
#pragma omp parallel for schedule(static) if (m > 4096)
  for (frond_index i = 0; i < m; i++) {
    double b[3];
    frond_index t = frond_locate(it->loc, q[2 * i], q[2 * i + 1], b);
    if (t < 0) {
      val[i] = NAN;
      if (grad) grad[2 * i] = grad[2 * i + 1] = NAN;
      continue;
    }
    const frond_index *v = tri + 3 * t;
    double f0 = it->f[v[0]], f1 = it->f[v[1]], f2 = it->f[v[2]];
    val[i] = b[0] * f0 + b[1] * f1 + b[2] * f2;
    if (grad) {
      /* the plane through the three vertices */
      double x0 = xy[2 * v[0]], y0 = xy[2 * v[0] + 1];
      double x1 = xy[2 * v[1]] - x0, y1 = xy[2 * v[1] + 1] - y0;
      double x2 = xy[2 * v[2]] - x0, y2 = xy[2 * v[2] + 1] - y0;
      double det = x1 * y2 - x2 * y1;
      grad[2 * i] = ((f1 - f0) * y2 - (f2 - f0) * y1) / det;
      grad[2 * i + 1] = ((f2 - f0) * x1 - (f1 - f0) * x2) / det;
    }
  }
  return FROND_OK;
}

static const scheme_family family_rbf = {rbf_fit, rbf_eval};
static const scheme_family family_ct = {ct_fit, ct_eval};
static const scheme_family family_linear = {linear_fit, linear_eval};

static const frond_scheme scheme_table[] = {
    {"ct-rbf-local", "Clough-Tocher with local RBF gradients (the seed's local hybrid)",
     &family_ct, "rbf-local"},
    {"ct-rbf-global", "Clough-Tocher with global RBF gradients (the seed's global hybrid)",
     &family_ct, "rbf-global"},
    {"ct-nielson", "Clough-Tocher with Nielson's minimum-norm-network gradients (scipy's estimate)",
     &family_ct, "nielson"},
    {"ct-lsq", "Clough-Tocher with local quadratic least-squares gradients", &family_ct, "lsq"},
    {"ct-user", "Clough-Tocher with gradients given by the caller", &family_ct, "user"},
    {"linear", "piecewise linear on the Delaunay triangulation", &family_linear, NULL},
    {"rbf", "the global RBF interpolant", &family_rbf, NULL},
};
enum { SCHEME_COUNT = sizeof scheme_table / sizeof scheme_table[0] };

const frond_scheme *const frond_scheme_ct_rbf_local = &scheme_table[0];
const frond_scheme *const frond_scheme_ct_rbf_global = &scheme_table[1];
const frond_scheme *const frond_scheme_ct_nielson = &scheme_table[2];
const frond_scheme *const frond_scheme_ct_lsq = &scheme_table[3];
const frond_scheme *const frond_scheme_ct_user = &scheme_table[4];
const frond_scheme *const frond_scheme_linear = &scheme_table[5];
const frond_scheme *const frond_scheme_rbf = &scheme_table[6];

const frond_scheme *frond_scheme_by_name(const char *name)
{
  if (!name) return NULL;
  for (int i = 0; i < SCHEME_COUNT; i++)
    if (!strcmp(scheme_table[i].name, name)) return &scheme_table[i];
  return NULL;
}

const frond_scheme *frond_scheme_at(int i)
{
  return i >= 0 && i < SCHEME_COUNT ? &scheme_table[i] : NULL;
}

const char *frond_scheme_name(const frond_scheme *s) { return s ? s->name : NULL; }
const char *frond_scheme_description(const frond_scheme *s) { return s ? s->description : NULL; }
int frond_scheme_is_triangulated(const frond_scheme *s) { return s && s->family != &family_rbf; }

/* ---- the object -------------------------------------------------------------------- */

static void clear_fit(frond_interp *it)
{
  frond_ct_destroy(&it->ct);
  frond_locator_destroy(&it->loc);
  frond_mesh_destroy(&it->mesh);
  frond_mesh_destroy(&it->scaled);
  free(it->f);
  free(it->wgrad);
  free(it->wmid);
  free(it->boundary);
  it->boundary = NULL;
  it->nboundary = 0;
  it->f = it->wgrad = it->wmid = NULL;
  it->use = it->wm = NULL;
  it->k = 0;
  it->fitted = 0;
  it->global_outside = 0;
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
  it->global_c_max = 1000;
  it->c = NAN;
  *out = it;
  return FROND_OK;
}

void frond_interp_destroy(frond_interp **it)
{
  if (!it || !*it) return;
  clear_fit(*it);
  frond_rbf_destroy(&(*it)->model);
  free(*it);
  *it = NULL;
}

/* Whether the scheme fits an RBF (so that the RBF settings take effect):
 * rbf itself and the CT schemes with RBF gradients.  The others refuse
 * them rather than ignore them; outside the hull they extrapolate with
 * MQ at Franke's c. */
static int uses_rbf(const frond_scheme *s)
{
  return s->family == &family_rbf || (s->estimator && !strncmp(s->estimator, "rbf-", 4));
}

static frond_status no_rbf(frond_interp *it, const char *what)
{
  return frond__fail(&it->err, FROND_ERR_INVALID,
                     "scheme %s fits no RBF: %s does not apply to it (it does to rbf, "
                     "ct-rbf-local and ct-rbf-global)",
                     it->scheme->name, what);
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

static int parse_flag(const char *v, int *out)
{
  if (!strcmp(v, "1") || !strcmp(v, "yes") || !strcmp(v, "true")) return *out = 1, 1;
  if (!strcmp(v, "0") || !strcmp(v, "no") || !strcmp(v, "false")) return *out = 0, 1;
  return 0;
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
  /* options that only some schemes read are refused by the others */
  const int ct = it->scheme->estimator != NULL, local = ct && !strcmp(it->scheme->estimator, "rbf-local");
  if (!strncmp(key, "local.", 6) && !local)
    return frond__fail(&it->err, FROND_ERR_INVALID,
                       "option %s applies to scheme ct-rbf-local only, not %s", key,
                       it->scheme->name);
  if (!strcmp(key, "element") && !ct)
    return frond__fail(&it->err, FROND_ERR_INVALID,
                       "option element applies to the Clough-Tocher schemes, not %s",
                       it->scheme->name);
  if (!strcmp(key, "delaunay") && !frond_scheme_is_triangulated(it->scheme))
    return frond__fail(&it->err, FROND_ERR_INVALID,
                       "option delaunay applies to the triangulated schemes, not %s",
                       it->scheme->name);
  if (!strcmp(key, "extrapolate") || !strcmp(key, "local.per_patch_c")) {
    int flag;
    if (!parse_flag(value, &flag))
      return frond__fail(&it->err, FROND_ERR_INVALID, "%s must be 0 or 1, got '%s'", key, value);
    clear_fit(it);
    *(key[0] == 'e' ? &it->extrapolate : &it->per_patch_c) = flag;
    return FROND_OK;
  }
  if (!strcmp(key, "local.global_c_max")) {
    char *end;
    long long k = strtoll(value, &end, 10);
    if (*value == '\0' || *end != '\0' || k < 0)
      return frond__fail(&it->err, FROND_ERR_INVALID,
                         "local.global_c_max must be an integer >= 0, got '%s'", value);
    clear_fit(it);
    it->global_c_max = (frond_index)k;
    return FROND_OK;
  }
  if (!strcmp(key, "local.neighbors")) {
    char *end;
    long k = strtol(value, &end, 10);
    if (*value == '\0' || *end != '\0' || k < 1 || k > 64)
      return frond__fail(&it->err, FROND_ERR_INVALID, "local.neighbors must be 1..64, got '%s'",
                         value);
    clear_fit(it);
    it->neighbors = (int)k;
    return FROND_OK;
  }
  if (!strcmp(key, "delaunay")) {
    if (strcmp(value, "incremental") && strcmp(value, "qhull"))
      return frond__fail(&it->err, FROND_ERR_INVALID,
                         "delaunay must be incremental or qhull, got '%s'", value);
    clear_fit(it);
    it->delaunay = value[0] == 'q' ? FROND_DELAUNAY_QHULL : FROND_DELAUNAY_INCREMENTAL;
    return FROND_OK;
  }
  if (!strcmp(key, "element")) {
    if (strcmp(value, "full") && strcmp(value, "reduced"))
      return frond__fail(&it->err, FROND_ERR_INVALID, "element must be full or reduced, got '%s'",
                         value);
    clear_fit(it);
    it->reduced = value[0] == 'r';
    return FROND_OK;
  }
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

/* The families' frame for mesh: the scaled mesh, settings and gradients. */
static frond_status make_frame(frond_interp *it, const frond_mesh *mesh)
{
  const frond_index n = frond_mesh_npoints(mesh), nt = frond_mesh_ntriangles(mesh);
  it->wset = it->set;
  it->k = it->scheme->family == &family_rbf ? 0 : frame_exponent(n, frond_mesh_xy(mesh));
  it->wm = mesh;
  const int k = it->k;
  frond_status st = scaled_copy(it->user_grad, 2 * n, -k, &it->wgrad, &it->err);
  if (st >= 0) st = scaled_copy(it->user_mid, 6 * nt, -k, &it->wmid, &it->err);
  if (st < 0 || k == 0) return st;
  if (it->wset.c > 0) it->wset.c = ldexp(it->wset.c, k);
  frond_shape_options *so = &it->wset.shape_opts;
  if (so->c_min > 0) so->c_min = ldexp(so->c_min, k);
  if (so->c_max > 0) so->c_max = ldexp(so->c_max, k);
  double *sxy = NULL;
  if ((st = scaled_copy(frond_mesh_xy(mesh), 2 * n, k, &sxy, &it->err)) < 0) return st;
  st = frond_mesh_from_triangles(&it->scaled, n, sxy, nt, frond_mesh_triangles(mesh), &it->err);
  free(sxy);
  if (st < 0) return st;
  it->wm = it->scaled;
  return FROND_OK;
}

/* Sites nearer than this fraction of their extent: a triangle between two
 * of them has a slope of (difference of values) / (a few rounding units),
 * so the triangulated schemes refuse them as they refuse coincident ones. */
#define NEAR_SITES_REL 1e-12

static frond_status check_near_sites(frond_interp *it, const frond_mesh *mesh)
{
  frond_index a = -1, b = -1;
  double d = 0;
  int near = frond__find_near_sites(frond_mesh_npoints(mesh), frond_mesh_xy(mesh),
                                    NEAR_SITES_REL, &a, &b, &d);
  if (near < 0) return frond__fail(&it->err, FROND_ERR_NOMEM, "out of memory");
  if (!near) return FROND_OK;
  return frond__fail(&it->err, FROND_ERR_DUPLICATE,
                     "sites %lld and %lld nearly coincide (%.3g apart, under %g of the sites' "
                     "extent): a triangle between them would have no meaningful slope; merge "
                     "or drop one",
                     (long long)a, (long long)b, d, NEAR_SITES_REL);
}

static frond_status fit_common(frond_interp *it, const frond_mesh *mesh, const double *f)
{
  it->use = mesh;
  frond_status st = frond_scheme_is_triangulated(it->scheme) ? check_near_sites(it, mesh) : 0;
  if (st >= 0) st = make_frame(it, mesh);
  if (st >= 0) st = it->scheme->family->fit(it, it->wm, f);
  if (st < 0) {
    frond_error keep = it->err;
    clear_fit(it);
    it->err = keep;
    return st;
  }
  it->fitted = 1;
  return st;
}

static frond_status frond_interp_fit_body(frond_interp *it, const frond_points *p)
{
  if (!it) return FROND_ERR_INVALID;
  frond_error_clear(&it->err);
  clear_fit(it);
  if (!p || frond_points_nvalues(p) < 1)
    return frond__fail(&it->err, FROND_ERR_INVALID, "fit needs points with values");
  if (it->scheme->family == &family_rbf) {
    it->wset = it->set;
    frond_status st = model_fit(it, frond_points_count(p), frond_points_xy(p), 1,
                                frond_points_values(p));
    if (st >= 0) it->fitted = 1;
    return st;
  }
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
                               double *val, double *grad)
{
  if (!it) return FROND_ERR_INVALID;
  if (!it->fitted) return FROND_ERR_STATE;
  if (m < 0 || (m > 0 && (!q || !val))) return FROND_ERR_INVALID;
  if (m == 0) return FROND_OK;
  if (it->k == 0) return it->scheme->family->eval(it, m, q, val, grad);
  /* in the families' frame, a block of queries at a time */
  enum { BLOCK = 65536 };
  double *sq = frond__malloc_array(2 * (m < BLOCK ? m : BLOCK), sizeof(double));
  if (!sq) return FROND_ERR_NOMEM;
  frond_status st = FROND_OK;
  for (frond_index i0 = 0; i0 < m && st >= 0; i0 += BLOCK) {
    frond_index len = m - i0 < BLOCK ? m - i0 : BLOCK;
    for (frond_index i = 0; i < 2 * len; i++) sq[i] = ldexp(q[2 * i0 + i], it->k);
    double *g = grad ? grad + 2 * i0 : NULL;
    st = it->scheme->family->eval(it, len, sq, val + i0, g);
    if (g)
      for (frond_index i = 0; i < 2 * len; i++) g[i] = ldexp(g[i], it->k);
  }
  free(sq);
  return st;
}

frond_status frond_interp_eval(const frond_interp *it, frond_index m, const double *q,
                               double *val, double *grad)
{
  if (!it) return FROND_ERR_INVALID;
  frond__threads t = frond__threads_enter(it->threads);
  frond_status st = frond_interp_eval_body(it, m, q, val, grad);
  frond__threads_leave(t);
  return st;
}

const char *frond_interp_last_message(const frond_interp *it) { return it ? it->err.message : ""; }
const frond_mesh *frond_interp_mesh(const frond_interp *it) { return it && it->fitted ? it->use : NULL; }
double frond_interp_c(const frond_interp *it)
{
  return it && it->fitted ? ldexp(it->c, -it->k) : NAN;
}
