/* Quality meshing of a simple polygon with Gmsh's built-in geometry kernel and
 * its Frontal-Delaunay 2-D algorithm: the seed's EasyMesh step.
 *
 * Everything Gmsh is told is checked here first (simplicity by exact
 * orientation predicates, the guide strictly inside, a bounded node count),
 * so that a Gmsh error means Gmsh itself gave up, not that it was handed
 * nonsense.  Gmsh keeps its model, options and messages in process-wide
 * singletons; one mutex serialises whole sessions, and the process-wide
 * settings that Gmsh changes behind the caller's back (stack limit,
 * LC_NUMERIC, PATH and PYTHONPATH, and the calling thread's OpenMP thread
 * count, which Gmsh 4.8 leaves at 1 and which frond's own loops use) are put
 * back before the lock is released. */
#define _POSIX_C_SOURCE 200809L /* setenv, unsetenv, getrlimit */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "frond/qmesh.h"
#include "predicates.h"

#ifdef FROND_HAVE_GMSH
#include <dlfcn.h>
#include <gmshc.h>
#include <locale.h>
#include <pthread.h>
#include <sys/resource.h>
#ifdef _OPENMP
#include <omp.h>
#endif

/* Gmsh is loaded when first needed, not linked: Debian's libgmsh pulls in
 * some ninety libraries (OpenCASCADE, FLTK, ...) whose loading would cost
 * every program linked with libfrond about 0.2 s at start-up, meshing or
 * not.  The handle and the resolved entry points are process-wide, set once
 * under qmesh_lock and never changed after. */
#define GMSH_FUNCTIONS(X) \
  X(gmshInitialize) \
  X(gmshFinalize) \
  X(gmshFree) \
  X(gmshLoggerGetLastError) \
  X(gmshModelAdd) \
  X(gmshModelGeoAddCurveLoop) \
  X(gmshModelGeoAddLine) \
  X(gmshModelGeoAddPlaneSurface) \
  X(gmshModelGeoAddPoint) \
  X(gmshModelGeoMeshSetTransfiniteCurve) \
  X(gmshModelGeoSynchronize) \
  X(gmshModelMeshEmbed) \
  X(gmshModelMeshGenerate) \
  X(gmshModelMeshGetElementsByType) \
  X(gmshModelMeshGetNodes) \
  X(gmshOptionSetNumber)
typedef struct gmsh_api {
  int tried, ok;
  char why[256];
#define GMSH_MEMBER(f) __typeof__(f) *p_##f;
  GMSH_FUNCTIONS(GMSH_MEMBER)
#undef GMSH_MEMBER
} gmsh_api;
static gmsh_api gmsh_lib;
#define GMSH_USE(f) (*gmsh_lib.p_##f)
#define gmshInitialize GMSH_USE(gmshInitialize)
#define gmshFinalize GMSH_USE(gmshFinalize)
#define gmshFree GMSH_USE(gmshFree)
#define gmshLoggerGetLastError GMSH_USE(gmshLoggerGetLastError)
#define gmshModelAdd GMSH_USE(gmshModelAdd)
#define gmshModelGeoAddCurveLoop GMSH_USE(gmshModelGeoAddCurveLoop)
#define gmshModelGeoAddLine GMSH_USE(gmshModelGeoAddLine)
#define gmshModelGeoAddPlaneSurface GMSH_USE(gmshModelGeoAddPlaneSurface)
#define gmshModelGeoAddPoint GMSH_USE(gmshModelGeoAddPoint)
#define gmshModelGeoMeshSetTransfiniteCurve GMSH_USE(gmshModelGeoMeshSetTransfiniteCurve)
#define gmshModelGeoSynchronize GMSH_USE(gmshModelGeoSynchronize)
#define gmshModelMeshEmbed GMSH_USE(gmshModelMeshEmbed)
#define gmshModelMeshGenerate GMSH_USE(gmshModelMeshGenerate)
#define gmshModelMeshGetElementsByType GMSH_USE(gmshModelMeshGetElementsByType)
#define gmshModelMeshGetNodes GMSH_USE(gmshModelMeshGetNodes)
#define gmshOptionSetNumber GMSH_USE(gmshOptionSetNumber)

#ifndef FROND_GMSH_SONAME
#define FROND_GMSH_SONAME "libgmsh.so"
#endif

/* Load Gmsh once (call with qmesh_lock held); 1 when usable. */
static int gmsh_load(void)
{
  if (gmsh_lib.tried) return gmsh_lib.ok;
  gmsh_lib.tried = 1;
  void *h = dlopen(FROND_GMSH_SONAME, RTLD_NOW | RTLD_LOCAL);
  if (!h) h = dlopen("libgmsh.so", RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char *e = dlerror();
    snprintf(gmsh_lib.why, sizeof gmsh_lib.why, "cannot load %s: %s", FROND_GMSH_SONAME,
             e ? e : "unknown error");
    return 0;
  }
#define GMSH_RESOLVE(f)                                                                           \
  if (!(*(void **)&gmsh_lib.p_##f = dlsym(h, #f))) {                                             \
    snprintf(gmsh_lib.why, sizeof gmsh_lib.why, "%s has no %s", FROND_GMSH_SONAME, #f);          \
    return 0;                                                                                     \
  }
  GMSH_FUNCTIONS(GMSH_RESOLVE)
#undef GMSH_RESOLVE
  gmsh_lib.ok = 1;
  return 1;
}
#endif

/* Beyond this many nodes the mesh is refused (FROND_ERR_RANGE). */
#define QMESH_MAX_NODES 1e7
/* An equilateral triangle of side h covers sqrt(3)/4 h^2 ~ 0.433 h^2, and a
 * mesh has about twice as many triangles as nodes: one node per 0.87 h^2.
 * The contract's estimate, area / (0.43 h^2) + perimeter / h, counts about
 * twice the nodes Gmsh makes: a margin, not a prediction. */
#define QMESH_AREA_PER_NODE 0.43

/* ---- validation ----------------------------------------------------------------- */

/* A segment of the polygon (kind 0, edge i from vertex i to i+1 mod nb) or
 * of the guide (kind 1, segment i from guide vertex i to i+1). */
typedef struct qseg {
  double xmin, xmax, ymin, ymax;
  frond_index i;
  int kind;
} qseg;

static int cmp_seg_xmin(const void *pa, const void *pb)
{
  const qseg *a = pa, *b = pb;
  if (a->xmin != b->xmin) return a->xmin < b->xmin ? -1 : 1;
  if (a->kind != b->kind) return a->kind - b->kind;
  return (a->i > b->i) - (a->i < b->i);
}

static int sgn(double v) { return (v > 0) - (v < 0); }

/* c, collinear with a and b, lies on the closed segment ab. */
static int on_segment(const double *a, const double *b, const double *c)
{
  return fmin(a[0], b[0]) <= c[0] && c[0] <= fmax(a[0], b[0]) && fmin(a[1], b[1]) <= c[1] &&
         c[1] <= fmax(a[1], b[1]);
}

/* The closed segments ab and cd share a point (exact). */
static int segments_meet(const double *a, const double *b, const double *c, const double *d)
{
  int o1 = sgn(frond__orient2d(a, b, c)), o2 = sgn(frond__orient2d(a, b, d));
  int o3 = sgn(frond__orient2d(c, d, a)), o4 = sgn(frond__orient2d(c, d, b));
  if (o1 * o2 < 0 && o3 * o4 < 0) return 1;
  return (o1 == 0 && on_segment(a, b, c)) || (o2 == 0 && on_segment(a, b, d)) ||
         (o3 == 0 && on_segment(c, d, a)) || (o4 == 0 && on_segment(c, d, b));
}

/* Two segments sharing the endpoint b, with far ends a and c, overlap
 * beyond b: collinear and leaving b in the same direction (exact). */
static int fold_back(const double *a, const double *b, const double *c)
{
  if (frond__orient2d(a, b, c) != 0) return 0;
  int sx = sgn(a[0] - b[0]) * sgn(c[0] - b[0]); /* signs of differences are exact */
  int sy = sgn(a[1] - b[1]) * sgn(c[1] - b[1]);
  return sx > 0 || sy > 0;
}

static void seg_ends(const qseg *s, frond_index nb, const double *bd, const double *gd,
                     const double **p, const double **q)
{
  if (s->kind == 0) {
    *p = bd + 2 * s->i;
    *q = bd + 2 * ((s->i + 1) % nb);
  } else {
    *p = gd + 2 * s->i;
    *q = gd + 2 * (s->i + 1);
  }
}

/* Report the first pair of segments that meet where they should not:
 * polygon edges other than at a shared vertex, guide segments likewise, a
 * guide segment and a polygon edge anywhere.  A sort on xmin and a sweep:
 * O(m log m) for outlines, O(m^2) only for pathological stripes. */
static frond_status check_simple(frond_index nb, const double *bd, frond_index ng, const double *gd,
                                 frond_error *err)
{
  frond_index m = nb + (ng > 0 ? ng - 1 : 0);
  qseg *s = frond__malloc_array(m, sizeof *s);
  if (!s)
    return frond__fail(err, FROND_ERR_NOMEM, "qmesh: out of memory for %lld segments",
                       (long long)m);
  for (frond_index k = 0; k < m; k++) {
    s[k].kind = k >= nb;
    s[k].i = k < nb ? k : k - nb;
    const double *p, *q;
    seg_ends(&s[k], nb, bd, gd, &p, &q);
    s[k].xmin = fmin(p[0], q[0]);
    s[k].xmax = fmax(p[0], q[0]);
    s[k].ymin = fmin(p[1], q[1]);
    s[k].ymax = fmax(p[1], q[1]);
  }
  qsort(s, (size_t)m, sizeof *s, cmp_seg_xmin);
  frond_status st = FROND_OK;
  for (frond_index a = 0; a < m && st == FROND_OK; a++) {
    for (frond_index b = a + 1; b < m && s[b].xmin <= s[a].xmax; b++) {
      if (s[b].ymin > s[a].ymax || s[b].ymax < s[a].ymin) continue;
      const qseg *u = &s[a], *v = &s[b];
      if (u->kind > v->kind || (u->kind == v->kind && u->i > v->i)) {
        const qseg *t = u;
        u = v;
        v = t;
      }
      const double *p, *q, *r, *t;
      seg_ends(u, nb, bd, gd, &p, &q);
      seg_ends(v, nb, bd, gd, &r, &t);
      if (u->kind != v->kind) {
        if (segments_meet(p, q, r, t))
          st = frond__fail(err, FROND_ERR_INVALID,
                           "qmesh: guide segment %lld touches or crosses polygon edge %lld "
                           "(the guide must lie strictly inside the polygon)",
                           (long long)v->i, (long long)u->i);
      } else {
        const char *what = u->kind == 0 ? "polygon is not simple: edges"
                                        : "guide polyline intersects itself: segments";
        int next = v->i == u->i + 1;                            /* u's end is v's start */
        int wrap = u->kind == 0 && u->i == 0 && v->i == nb - 1; /* v's end is u's start */
        if (next ? fold_back(p, q, t) : wrap ? fold_back(q, p, r) : segments_meet(p, q, r, t))
          st = frond__fail(err, FROND_ERR_INVALID, "qmesh: %s %lld and %lld %s", what,
                           (long long)u->i, (long long)v->i,
                           next || wrap ? "fold back onto each other" : "intersect");
      }
      if (st != FROND_OK) break;
    }
  }
  free(s);
  return st;
}

/* p strictly inside or outside the polygon (p is known not to be on it):
 * the winding number by exact orientation tests. */
static int point_inside(frond_index nb, const double *bd, const double *p)
{
  long long wn = 0;
  for (frond_index i = 0; i < nb; i++) {
    const double *a = bd + 2 * i, *b = bd + 2 * ((i + 1) % nb);
    if (a[1] <= p[1]) {
      if (b[1] > p[1] && frond__orient2d(a, b, p) > 0) wn++;
    } else if (b[1] <= p[1] && frond__orient2d(a, b, p) < 0) {
      wn--;
    }
  }
  return wn != 0;
}

static frond_status validate(frond_index nb, const double *bd, double h, frond_index ng,
                             const double *gd, frond_error *err)
{
  if (nb < 3)
    return frond__fail(err, FROND_ERR_INVALID,
                       "qmesh: a polygon needs at least 3 vertices, got %lld", (long long)nb);
  if (!bd) return frond__fail(err, FROND_ERR_INVALID, "qmesh: boundary is NULL");
  if (!(h > 0) || !isfinite(h))
    return frond__fail(err, FROND_ERR_INVALID,
                       "qmesh: edge length h must be finite and > 0, got %g", h);
  if (ng < 0 || ng == 1)
    return frond__fail(err, FROND_ERR_INVALID,
                       "qmesh: a guide needs 0 or at least 2 vertices, got %lld", (long long)ng);
  if (ng > 0 && !gd) return frond__fail(err, FROND_ERR_INVALID, "qmesh: guide is NULL");
  if ((double)nb + (double)ng > QMESH_MAX_NODES)
    return frond__fail(err, FROND_ERR_RANGE,
                       "qmesh: %lld polygon and %lld guide vertices exceed the limit of %.0f nodes",
                       (long long)nb, (long long)ng, QMESH_MAX_NODES);
  for (frond_index i = 0; i < 2 * nb; i++)
    if (!isfinite(bd[i]))
      return frond__fail(err, FROND_ERR_INVALID, "qmesh: polygon vertex %lld is not finite",
                         (long long)(i / 2));
  for (frond_index i = 0; i < 2 * ng; i++)
    if (!isfinite(gd[i]))
      return frond__fail(err, FROND_ERR_INVALID, "qmesh: guide vertex %lld is not finite",
                         (long long)(i / 2));
  /* area about the first vertex (less cancellation), and the perimeter */
  double area = 0, per = 0;
  for (frond_index i = 0; i < nb; i++) {
    const double *a = bd + 2 * i, *b = bd + 2 * ((i + 1) % nb);
    if (a[0] == b[0] && a[1] == b[1])
      return frond__fail(err, FROND_ERR_INVALID,
                         "qmesh: polygon vertices %lld and %lld coincide (do not repeat the "
                         "first vertex at the end)",
                         (long long)i, (long long)((i + 1) % nb));
    area += (a[0] - bd[0]) * (b[1] - bd[1]) - (b[0] - bd[0]) * (a[1] - bd[1]);
    per += hypot(b[0] - a[0], b[1] - a[1]);
  }
  area = 0.5 * fabs(area);
  for (frond_index i = 0; i + 1 < ng; i++)
    if (gd[2 * i] == gd[2 * i + 2] && gd[2 * i + 1] == gd[2 * i + 3])
      return frond__fail(err, FROND_ERR_INVALID, "qmesh: guide vertices %lld and %lld coincide",
                         (long long)i, (long long)(i + 1));
  double est = area / (QMESH_AREA_PER_NODE * h * h) + per / h;
  if (!(est <= QMESH_MAX_NODES))
    return frond__fail(err, FROND_ERR_RANGE,
                       "qmesh: h = %g would make about %.3g nodes (area %g, perimeter %g); the "
                       "limit is %.0f",
                       h, est, area, per, QMESH_MAX_NODES);
  frond_status st = check_simple(nb, bd, ng, gd, err);
  if (st != FROND_OK) return st;
  if (!(area > 0)) return frond__fail(err, FROND_ERR_INVALID, "qmesh: the polygon has no area");
  if (ng > 0 && !point_inside(nb, bd, gd))
    return frond__fail(err, FROND_ERR_INVALID, "qmesh: the guide lies outside the polygon");
  return FROND_OK;
}

/* ---- Gmsh ------------------------------------------------------------------------- */

#ifdef FROND_HAVE_GMSH


/* Gmsh's API is process-global: one lock for each whole session (and the
 * library's loading). */
static pthread_mutex_t qmesh_lock = PTHREAD_MUTEX_INITIALIZER;

int frond_qmesh_available(void)
{
  if (pthread_mutex_lock(&qmesh_lock) != 0) return 0;
  int ok = gmsh_load();
  pthread_mutex_unlock(&qmesh_lock);
  return ok;
}

static int lex_less(const double *a, const double *b)
{
  return a[0] < b[0] || (a[0] == b[0] && a[1] < b[1]);
}

/* The polygon counter-clockwise from its lexicographically lowest vertex
 * (unique: a simple polygon repeats none), the guide from its lower end. */
static void canonical_order(frond_index nb, const double *bd, frond_index ng, const double *gd,
                            double *cb, double *cg)
{
  frond_index s = 0;
  for (frond_index i = 1; i < nb; i++)
    if (lex_less(bd + 2 * i, bd + 2 * s)) s = i;
  /* at the lowest vertex the polygon is convex: its turn gives the orientation */
  const double *prev = bd + 2 * ((s + nb - 1) % nb), *next = bd + 2 * ((s + 1) % nb);
  int ccw = frond__orient2d(prev, bd + 2 * s, next) > 0;
  for (frond_index j = 0; j < nb; j++) {
    frond_index i = ccw ? (s + j) % nb : (s + nb - j) % nb;
    cb[2 * j] = bd[2 * i];
    cb[2 * j + 1] = bd[2 * i + 1];
  }
  int flip = ng > 0 && lex_less(gd + 2 * (ng - 1), gd);
  for (frond_index j = 0; j < ng; j++) {
    frond_index i = flip ? ng - 1 - j : j;
    cg[2 * j] = gd[2 * i];
    cg[2 * j + 1] = gd[2 * i + 1];
  }
}

/* The one piece of global state in libfrond: Gmsh's API is a process-wide
 * singleton (one current model, one option table, one logger), so two
 * sessions must never overlap.  Callers are otherwise free to call frond from
 * many threads. */

/* Process-wide settings gmshInitialize changes, saved to be put back. */
typedef struct saved_process {
  struct rlimit stack;
  int have_stack;
  char numeric[256];
  char *path, *pythonpath; /* NULL: unset */
  int omp_threads;         /* this thread's omp_get_max_threads() */
} saved_process;

static char *dup_env(const char *name, int *ok)
{
  const char *v = getenv(name);
  if (!v) return NULL;
  char *c = malloc(strlen(v) + 1);
  if (!c)
    *ok = 0;
  else
    strcpy(c, v);
  return c;
}

static int save_process(saved_process *s)
{
  int ok = 1;
  memset(s, 0, sizeof *s);
  s->have_stack = getrlimit(RLIMIT_STACK, &s->stack) == 0;
#ifdef _OPENMP
  s->omp_threads = omp_get_max_threads();
#endif
  const char *loc = setlocale(LC_NUMERIC, NULL);
  if (loc && strlen(loc) < sizeof s->numeric) strcpy(s->numeric, loc);
  s->path = dup_env("PATH", &ok);
  s->pythonpath = dup_env("PYTHONPATH", &ok);
  if (!ok) {
    free(s->path);
    free(s->pythonpath);
  }
  return ok;
}

static void restore_env(const char *name, const char *old)
{
  const char *now = getenv(name);
  if (!old) {
    if (now) unsetenv(name);
  } else if (!now || strcmp(now, old) != 0) {
    setenv(name, old, 1);
  }
}

/* Put back only what changed, so that a quiet Gmsh costs no setenv. */
static void restore_process(saved_process *s)
{
  struct rlimit now;
  if (s->have_stack && getrlimit(RLIMIT_STACK, &now) == 0 &&
      (now.rlim_cur != s->stack.rlim_cur || now.rlim_max != s->stack.rlim_max))
    setrlimit(RLIMIT_STACK, &s->stack);
  const char *loc = setlocale(LC_NUMERIC, NULL);
  if (s->numeric[0] && (!loc || strcmp(loc, s->numeric) != 0)) setlocale(LC_NUMERIC, s->numeric);
  restore_env("PATH", s->path);
  restore_env("PYTHONPATH", s->pythonpath);
#ifdef _OPENMP
  if (omp_get_max_threads() != s->omp_threads) omp_set_num_threads(s->omp_threads);
#endif
  free(s->path);
  free(s->pythonpath);
  s->path = s->pythonpath = NULL;
}

/* What a session hands back; Gmsh's own arrays, released with gmshFree. */
typedef struct gmsh_out {
  size_t *tags, ntags;   /* every node */
  double *coord;         /* 3 per node */
  size_t *ctags, nctags; /* nodes inside curves (polygon and guide) */
  size_t *gtags, ngtags; /* nodes inside the guide's curves (one curve at a time) */
  size_t *ttags, nttags; /* triangle node tags, 3 per triangle */
} gmsh_out;

/* Record Gmsh's last error (it persists across sessions, so ask only when a
 * call just failed). */
static frond_status gmsh_failure(frond_error *err, const char *call)
{
  int ierr = 0;
  char *msg = NULL;
  gmshLoggerGetLastError(&msg, &ierr);
  frond_status st = frond__fail(err, FROND_ERR_INVALID, "qmesh: Gmsh failed in %s: %s", call,
                                !ierr && msg && msg[0] ? msg : "(no message)");
  if (msg) gmshFree(msg);
  return st;
}

#define GMSH_CALL(expr, name)                                                                      \
  do {                                                                                             \
    ierr = 0;                                                                                      \
    expr;                                                                                          \
    if (ierr) {                                                                                    \
      st = gmsh_failure(err, name);                                                                \
      goto done;                                                                                   \
    }                                                                                              \
  } while (0)

/* The nodes classified on entity (dim, tag) (all entities when negative);
 * coordinates only when coord is not NULL. */
static void get_nodes(size_t **tags, size_t *ntags, double **coord, int dim, int tag, int *ierr)
{
  double *c = NULL, *pc = NULL;
  size_t nc = 0, npc = 0;
  *tags = NULL;
  *ntags = 0;
  gmshModelMeshGetNodes(tags, ntags, &c, &nc, &pc, &npc, dim, tag, 0, 0, ierr);
  if (pc) gmshFree(pc);
  if (coord)
    *coord = c;
  else if (c)
    gmshFree(c);
}

/* Equal segments of a straight edge, as many as make them closest to h.
 * Gmsh's own 1-D rule (about ceil(length / size)) cuts an edge of 1.02 h into
 * two halves of 0.51 h; rounding keeps boundary edges within [2h/3, 3h/2]
 * (or the caller's own shorter edges). */
static int segments(const double *a, const double *b, double h)
{
  double k = floor(hypot(b[0] - a[0], b[1] - a[1]) / h + 0.5);
  return k < 1 ? 1 : k > INT_MAX - 2 ? INT_MAX - 2 : (int)k;
}

static void set_option(const char *name, double value, int *bad)
{
  int ierr = 0;
  gmshOptionSetNumber(name, value, &ierr);
  if (ierr) *bad = 1;
}

/* What Gmsh is handed: the canonical polygon and guide (exact, the caller's
 * values) and the same moved to the origin and scaled by a power of two to
 * unit size, for Gmsh's absolute tolerances: at an offset of 1e7 a unit leaf
 * came out with a sixth of its nodes, and at 1e-12 scale Gmsh asked on the
 * terminal whether to continue. */
typedef struct qinput {
  frond_index nb, ng;
  const double *exact;     /* 2 * (nb + ng): boundary, then guide */
  const double *unit;      /* the same, (p - centre) / scale */
  double h, cx, cy, scale; /* h in unit coordinates */
} qinput;

/* One Gmsh session, with the lock held: build the geometry, mesh it, copy
 * the mesh out into frond's arrays in the caller's coordinates. */
static frond_status gmsh_session(const qinput *in, frond_index *n, double **xy_out,
                                 unsigned char **onb_out, frond_index *ntri_out,
                                 frond_index **tri_out, frond_error *err)
{
  const frond_index nb = in->nb, ng = in->ng;
  const double *bd = in->unit, *gd = in->unit + 2 * nb, h = in->h;
  int ierr = 0, bad = 0;
  frond_status st = FROND_OK;
  gmsh_out g;
  memset(&g, 0, sizeof g);
  frond_index *map = NULL, *tri = NULL;
  double *xy = NULL;
  unsigned char *onb = NULL;
  int *tags = NULL, loop = 0, surf = 0;
  frond_index nn = 0, ntri = 0;
  size_t maxtag = 0;

  /* readConfigFiles = 0: no ~/.gmshrc; argc = 0: no command line.  Gmsh 4.8
   * installs no signal handlers and its "run" argument does not exist yet. */
  gmshInitialize(0, NULL, 0, &ierr);
  if (ierr) return gmsh_failure(err, "gmshInitialize");
  /* silence first: initialize turns the terminal on */
  set_option("General.Terminal", 0, &bad);
  set_option("General.Verbosity", 0, &bad);
  /* 2: errors become exceptions the C API turns into ierr (never exit()) */
  set_option("General.AbortOnError", 2, &bad);
  /* never stop to ask on the terminal ("very large mesh, continue?") */
  set_option("General.ExpertMode", 1, &bad);
  set_option("General.NoPopup", 1, &bad);
  set_option("General.NumThreads", 1, &bad); /* reproducible, and no nested OpenMP */
  set_option("Mesh.MaxNumThreads2D", 1, &bad);
  set_option("Mesh.Algorithm", 6, &bad); /* Frontal-Delaunay: the best-shaped triangles */
  set_option("Mesh.AlgorithmSwitchOnFailure", 1, &bad);
  /* One size, h, everywhere inside.  Curves are cut by transfinite counts
   * (segments() below), so point sizes only document h.  Not extended from
   * the boundary: Gmsh would interpolate the 1-D edge lengths across the
   * whole surface, and an outline sampled at 0.3 h then gave nine times the
   * nodes asked for; Frontal-Delaunay grades from short boundary edges to h
   * by itself. */
  set_option("Mesh.MeshSizeFromPoints", 1, &bad);
  set_option("Mesh.MeshSizeExtendFromBoundary", 0, &bad);
  set_option("Mesh.MeshSizeFromCurvature", 0, &bad);
  set_option("Mesh.MeshSizeFactor", 1, &bad);
  set_option("Mesh.MeshSizeMin", h, &bad);
  set_option("Mesh.MeshSizeMax", h, &bad);
  set_option("Mesh.ElementOrder", 1, &bad);
  set_option("Mesh.RecombineAll", 0, &bad);
  /* Laplacian smoothing moves only nodes inside the surface; curve and
   * point nodes stay where the 1-D mesh put them */
  set_option("Mesh.Smoothing", 1, &bad);
  set_option("Mesh.Optimize", 0, &bad); /* 3-D only; keep Gmsh from looking */
  set_option("Mesh.RandomSeed", 1, &bad);
  /* we checked the geometry exactly; no tolerance-based merging of points */
  set_option("Geometry.AutoCoherence", 0, &bad);
  if (bad) {
    st = frond__fail(err, FROND_ERR_INVALID, "qmesh: Gmsh rejected an option (Gmsh version?)");
    goto done;
  }
  GMSH_CALL(gmshModelAdd("frond_qmesh", &ierr), "model/add");

  /* tags: polygon points and lines 1..nb (line i from point i to i+1), guide
   * points nb+1..nb+ng and lines nb+1..nb+ng-1 */
  frond_index nt = nb + (ng > 0 ? ng : 0);
  tags = frond__malloc_array(nt, sizeof *tags);
  if (!tags) {
    st = frond__fail(err, FROND_ERR_NOMEM, "qmesh: out of memory");
    goto done;
  }
  for (frond_index i = 0; i < nb; i++)
    GMSH_CALL(gmshModelGeoAddPoint(bd[2 * i], bd[2 * i + 1], 0, h, (int)(i + 1), &ierr),
              "geo/addPoint");
  for (frond_index i = 0; i < nb; i++) {
    const double *a = bd + 2 * i, *b = bd + 2 * ((i + 1) % nb);
    GMSH_CALL(gmshModelGeoAddLine((int)(i + 1), (int)((i + 1) % nb + 1), (int)(i + 1), &ierr),
              "geo/addLine");
    GMSH_CALL(gmshModelGeoMeshSetTransfiniteCurve((int)(i + 1), segments(a, b, h) + 1,
                                                  "Progression", 1.0, &ierr),
              "geo/mesh/setTransfiniteCurve");
    tags[i] = (int)(i + 1);
  }
  GMSH_CALL(loop = gmshModelGeoAddCurveLoop(tags, (size_t)nb, 1, 0, &ierr), "geo/addCurveLoop");
  GMSH_CALL(surf = gmshModelGeoAddPlaneSurface(&loop, 1, 1, &ierr), "geo/addPlaneSurface");
  for (frond_index k = 0; k < ng; k++)
    GMSH_CALL(gmshModelGeoAddPoint(gd[2 * k], gd[2 * k + 1], 0, h, (int)(nb + 1 + k), &ierr),
              "geo/addPoint");
  for (frond_index k = 0; k + 1 < ng; k++) {
    GMSH_CALL(gmshModelGeoAddLine((int)(nb + 1 + k), (int)(nb + 2 + k), (int)(nb + 1 + k), &ierr),
              "geo/addLine");
    GMSH_CALL(gmshModelGeoMeshSetTransfiniteCurve((int)(nb + 1 + k),
                                                  segments(gd + 2 * k, gd + 2 * k + 2, h) + 1,
                                                  "Progression", 1.0, &ierr),
              "geo/mesh/setTransfiniteCurve");
    tags[k] = (int)(nb + 1 + k);
  }
  GMSH_CALL(gmshModelGeoSynchronize(&ierr), "geo/synchronize");
  if (ng > 0)
    GMSH_CALL(gmshModelMeshEmbed(1, tags, (size_t)(ng - 1), 2, surf, &ierr), "mesh/embed");
  GMSH_CALL(gmshModelMeshGenerate(2, &ierr), "mesh/generate");

  GMSH_CALL(get_nodes(&g.tags, &g.ntags, &g.coord, -1, -1, &ierr), "mesh/getNodes");
  size_t *etags = NULL, netags = 0;
  GMSH_CALL(
      gmshModelMeshGetElementsByType(2, &etags, &netags, &g.ttags, &g.nttags, -1, 0, 1, &ierr),
      "mesh/getElementsByType");
  if (etags) gmshFree(etags);
  GMSH_CALL(get_nodes(&g.ctags, &g.nctags, NULL, 1, -1, &ierr), "mesh/getNodes");

  /* ---- copy out: nodes renumbered 0..n-1 in Gmsh's order --------------------- */
  nn = (frond_index)g.ntags;
  ntri = (frond_index)(g.nttags / 3);
  if (nn < 3 || ntri < 1) {
    st = frond__fail(err, FROND_ERR_INVALID, "qmesh: Gmsh made no triangles");
    goto done;
  }
  for (size_t k = 0; k < g.ntags; k++)
    if (g.tags[k] > maxtag) maxtag = g.tags[k];
  map = frond__malloc_array((frond_index)maxtag + 1, sizeof *map);
  xy = frond__malloc_array(2 * nn, sizeof *xy);
  onb = frond__calloc_array(nn, 1);
  if (ntri_out || tri_out) tri = frond__malloc_array(3 * ntri, sizeof *tri);
  if (!map || !xy || !onb || ((ntri_out || tri_out) && !tri)) {
    st = frond__fail(err, FROND_ERR_NOMEM, "qmesh: out of memory for a mesh of %lld nodes",
                     (long long)nn);
    goto done;
  }
  for (size_t t = 0; t <= maxtag; t++) map[t] = -1;
  for (frond_index k = 0; k < nn; k++) {
    map[g.tags[k]] = k;
    xy[2 * k] = in->cx + in->scale * g.coord[3 * k];
    xy[2 * k + 1] = in->cy + in->scale * g.coord[3 * k + 1];
  }
#define NODE_OF(tag) ((tag) <= maxtag ? map[(tag)] : -1)
  /* the polygon's vertices: exactly the caller's coordinates, on the boundary */
  for (frond_index i = 0; i < nb + ng; i++) {
    size_t *vt = NULL, nvt = 0;
    GMSH_CALL(get_nodes(&vt, &nvt, NULL, 0, (int)(i + 1), &ierr), "mesh/getNodes");
    frond_index k = nvt == 1 ? NODE_OF(vt[0]) : -1;
    if (vt) gmshFree(vt);
    if (k < 0) {
      st = frond__fail(err, FROND_ERR_INVALID, "qmesh: Gmsh lost the %s vertex (%.17g, %.17g)",
                       i < nb ? "polygon" : "guide", in->exact[2 * i], in->exact[2 * i + 1]);
      goto done;
    }
    xy[2 * k] = in->exact[2 * i];
    xy[2 * k + 1] = in->exact[2 * i + 1];
    if (i < nb) onb[k] = 1;
  }
  /* nodes inside curves lie on the polygon, unless on a guide curve */
  for (size_t c = 0; c < g.nctags; c++) {
    frond_index k = NODE_OF(g.ctags[c]);
    if (k >= 0) onb[k] = 1;
  }
  for (frond_index j = 0; j + 1 < ng; j++) {
    GMSH_CALL(get_nodes(&g.gtags, &g.ngtags, NULL, 1, (int)(nb + 1 + j), &ierr), "mesh/getNodes");
    for (size_t c = 0; c < g.ngtags; c++) {
      frond_index k = NODE_OF(g.gtags[c]);
      if (k >= 0) onb[k] = 0;
    }
    gmshFree(g.gtags);
    g.gtags = NULL;
  }
  /* triangles, counter-clockwise */
  if (tri) {
    for (frond_index t = 0; t < ntri; t++) {
      frond_index v[3];
      for (int c = 0; c < 3; c++) {
        v[c] = NODE_OF(g.ttags[3 * t + c]);
        if (v[c] < 0) {
          st = frond__fail(err, FROND_ERR_INVALID, "qmesh: Gmsh triangle %lld has an unknown node",
                           (long long)t);
          goto done;
        }
      }
      double o = frond__orient2d(xy + 2 * v[0], xy + 2 * v[1], xy + 2 * v[2]);
      if (o == 0) {
        st = frond__fail(err, FROND_ERR_INVALID, "qmesh: Gmsh made a degenerate triangle %lld",
                         (long long)t);
        goto done;
      }
      tri[3 * t] = v[0];
      tri[3 * t + 1] = o > 0 ? v[1] : v[2];
      tri[3 * t + 2] = o > 0 ? v[2] : v[1];
    }
  }
#undef NODE_OF
  *n = nn;
  *xy_out = xy;
  *onb_out = onb;
  if (ntri_out) *ntri_out = ntri;
  if (tri_out)
    *tri_out = tri;
  else
    free(tri);
  xy = NULL;
  onb = NULL;
  tri = NULL;

done:
  if (g.tags) gmshFree(g.tags);
  if (g.coord) gmshFree(g.coord);
  if (g.ctags) gmshFree(g.ctags);
  if (g.gtags) gmshFree(g.gtags);
  if (g.ttags) gmshFree(g.ttags);
  free(tags);
  free(map);
  free(xy);
  free(onb);
  free(tri);
  ierr = 0;
  gmshFinalize(&ierr);
  if (ierr && st == FROND_OK) st = gmsh_failure(err, "gmshFinalize");
  return st;
}
#undef GMSH_CALL

#else /* !FROND_HAVE_GMSH */

int frond_qmesh_available(void) { return 0; }

#endif

frond_status frond_qmesh_polygon(frond_index nb, const double *boundary, double h,
                                 frond_index nguide, const double *guide, frond_index *n,
                                 double **xy, unsigned char **on_boundary, frond_index *ntri,
                                 frond_index **tri, frond_error *err)
{
  frond_error_clear(err);
  if (n) *n = 0;
  if (xy) *xy = NULL;
  if (on_boundary) *on_boundary = NULL;
  if (ntri) *ntri = 0;
  if (tri) *tri = NULL;
  if (!n || !xy || !on_boundary)
    return frond__fail(err, FROND_ERR_INVALID, "qmesh: n, xy and on_boundary must not be NULL");
  frond_status st = validate(nb, boundary, h, nguide, guide, err);
  if (st != FROND_OK) return st;
#ifdef FROND_HAVE_GMSH
  /* Frontal-Delaunay's result depends on the order it is handed the curves:
   * give Gmsh one canonical copy (counter-clockwise from the lowest vertex,
   * the guide from its lower end) so that the mesh depends on the polygon
   * and guide as point sets only, not on orientation or starting vertex */
  frond_index nv = nb + nguide;
  double *cb = frond__malloc_array(4 * nv, sizeof *cb);
  if (!cb) return frond__fail(err, FROND_ERR_NOMEM, "qmesh: out of memory");
  canonical_order(nb, boundary, nguide, guide, cb, cb + 2 * nb);
  double box[4];
  frond__bbox(nb, cb, box);
  qinput in = {nb, nguide, cb, cb + 2 * nv, 0, 0.5 * (box[0] + box[1]), 0.5 * (box[2] + box[3]), 1};
  int e;
  frexp(fmax(box[1] - box[0], box[3] - box[2]), &e);
  in.scale = ldexp(1.0, e); /* a power of two: scaling is exact */
  in.h = h / in.scale;
  double *unit = cb + 2 * nv;
  for (frond_index i = 0; i < nv; i++) {
    unit[2 * i] = (cb[2 * i] - in.cx) / in.scale;
    unit[2 * i + 1] = (cb[2 * i + 1] - in.cy) / in.scale;
  }
  saved_process saved;
  if (pthread_mutex_lock(&qmesh_lock) != 0) {
    free(cb);
    return frond__fail(err, FROND_ERR_INVALID, "qmesh: cannot take the Gmsh lock");
  }
  if (!gmsh_load()) {
    pthread_mutex_unlock(&qmesh_lock);
    free(cb);
    return frond__fail(err, FROND_ERR_UNSUPPORTED, "qmesh: %s", gmsh_lib.why);
  }
  if (!save_process(&saved)) {
    pthread_mutex_unlock(&qmesh_lock);
    free(cb);
    return frond__fail(err, FROND_ERR_NOMEM, "qmesh: out of memory");
  }
  st = gmsh_session(&in, n, xy, on_boundary, ntri, tri, err);
  restore_process(&saved);
  pthread_mutex_unlock(&qmesh_lock);
  free(cb);
  return st;
#else
  return frond__fail(err, FROND_ERR_UNSUPPORTED,
                     "qmesh: frond was built without Gmsh (install libgmsh-dev and reconfigure)");
#endif
}
