/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond-qmesh: the Gmsh session behind frond_qmesh_polygon, as a program of
 * its own.  libfrond starts it for each mesh (lib/mesh/qmesh_spawn.c) and
 * talks to it over its standard input and output (lib/mesh/qmesh_wire.h), so
 * that Gmsh's process-wide state (one current model, one option table, its
 * changes to the environment, LC_NUMERIC, the stack limit and the OpenMP
 * thread count) lives and dies with this process, never the caller's.
 *
 * Geometry arrives checked (simple, the guide strictly inside) and in a unit
 * frame; this program only meshes it with Gmsh's built-in kernel and its
 * Frontal-Delaunay algorithm, and sends the mesh back as Gmsh made it: the
 * library puts the caller's exact vertices back and orients the triangles.
 * It is not meant to be run by hand: it reads binary and writes binary. */
#include <gmshc.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qmesh_wire.h"

#if defined(__GNUC__)
#define PRINTF_LIKE __attribute__((format(printf, 1, 2)))
#else
#define PRINTF_LIKE
#endif
static int fail(const char *fmt, ...) PRINTF_LIKE;
static int out_of_memory(const char *fmt, ...) PRINTF_LIKE;

typedef struct request {
  int64_t nb, ng;
  double h;
  double *xy; /* 2 (nb + ng): polygon, then guide */
} request;

/* A mesh as it is sent back. */
typedef struct reply {
  int64_t n, ntri;
  double *xy;         /* 2 n */
  unsigned char *onb; /* n */
  int64_t *vnode;     /* nb + ng */
  int64_t *tri;       /* 3 ntri */
} reply;

static int put(const void *p, size_t size) { return fwrite(p, 1, size, stdout) == size ? 0 : -1; }

static int put_i64(int64_t v) { return put(&v, sizeof v); }

/* A failure reply, code QMESH_WIRE_FAILED or QMESH_WIRE_NOMEM.  The steps
 * below return -1 to go on, or, once a failure reply is sent, the exit
 * status: 0 (the reply says what went wrong), 2 if even that could not be
 * written. */
static int fail_code(int64_t code, const char *fmt, va_list ap)
{
  char msg[QMESH_WIRE_MAX_MESSAGE];
  int len = vsnprintf(msg, sizeof msg, fmt, ap);
  if (len < 0) len = 0;
  if (len >= (int)sizeof msg) len = (int)sizeof msg - 1;
  int bad = put(QMESH_WIRE_REPLY, QMESH_WIRE_MAGIC_LEN) || put_i64(code) || put_i64(len) ||
            put(msg, (size_t)len) || fflush(stdout);
  return bad ? 2 : 0;
}

static int fail(const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  int r = fail_code(QMESH_WIRE_FAILED, fmt, ap);
  va_end(ap);
  return r;
}

static int out_of_memory(const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  int r = fail_code(QMESH_WIRE_NOMEM, fmt, ap);
  va_end(ap);
  return r;
}

/* Gmsh's last error (it persists across calls, so ask only when a call just
 * failed) as a failure reply. */
static int gmsh_failure(const char *call)
{
  int ierr = 0;
  char *msg = NULL;
  gmshLoggerGetLastError(&msg, &ierr);
  int r = fail("Gmsh failed in %s: %s", call, !ierr && msg && msg[0] ? msg : "(no message)");
  if (msg) gmshFree(msg);
  return r;
}

static int read_request(request *q)
{
  char magic[QMESH_WIRE_MAGIC_LEN];
  memset(q, 0, sizeof *q);
  if (qmesh_wire_read(0, magic, sizeof magic) || memcmp(magic, QMESH_WIRE_REQUEST, sizeof magic))
    return -1;
  if (qmesh_wire_read(0, &q->nb, sizeof q->nb) || qmesh_wire_read(0, &q->ng, sizeof q->ng) ||
      qmesh_wire_read(0, &q->h, sizeof q->h))
    return -1;
  if (q->nb < 3 || q->ng < 0 || q->nb + q->ng > QMESH_WIRE_MAX_COUNT || q->nb > INT_MAX / 2 ||
      !(q->h > 0) || !isfinite(q->h))
    return -1;
  size_t m = 2 * (size_t)(q->nb + q->ng);
  q->xy = malloc(m * sizeof *q->xy);
  if (!q->xy || qmesh_wire_read(0, q->xy, m * sizeof *q->xy)) return -1;
  return 0;
}

static void set_option(const char *name, double value, int *bad)
{
  int ierr = 0;
  gmshOptionSetNumber(name, value, &ierr);
  if (ierr) *bad = 1;
}

/* Gmsh's options for the whole session. */
static int configure(double h)
{
  int bad = 0;
  /* silence first: initialize turns the terminal on */
  set_option("General.Terminal", 0, &bad);
  set_option("General.Verbosity", 0, &bad);
  /* 2: errors become exceptions the C API turns into ierr (never exit()) */
  set_option("General.AbortOnError", 2, &bad);
  /* never stop to ask on the terminal ("very large mesh, continue?") */
  set_option("General.ExpertMode", 1, &bad);
  set_option("General.NoPopup", 1, &bad);
  set_option("General.NumThreads", 1, &bad); /* reproducible */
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
  /* the geometry was checked exactly; no tolerance-based merging of points */
  set_option("Geometry.AutoCoherence", 0, &bad);
  return bad;
}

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

#define GMSH_CALL(expr, name)                                                                      \
  do {                                                                                             \
    ierr = 0;                                                                                      \
    expr;                                                                                          \
    if (ierr) return gmsh_failure(name);                                                           \
  } while (0)

/* Build the geometry and mesh it; the mesh stays in Gmsh's model. */
static int build(const request *q)
{
  const int nb = (int)q->nb, ng = (int)q->ng;
  const double *bd = q->xy, *gd = q->xy + 2 * q->nb, h = q->h;
  int ierr = 0, loop = 0, surf = 0;
  GMSH_CALL(gmshModelAdd("frond_qmesh", &ierr), "model/add");
  /* tags: polygon points and lines 1..nb (line i from point i to i+1), guide
   * points nb+1..nb+ng and lines nb+1..nb+ng-1 */
  int *tags = malloc((size_t)(nb + ng) * sizeof *tags);
  if (!tags) return out_of_memory("out of memory");
  for (int i = 0; i < nb; i++)
    GMSH_CALL(gmshModelGeoAddPoint(bd[2 * i], bd[2 * i + 1], 0, h, i + 1, &ierr), "geo/addPoint");
  for (int i = 0; i < nb; i++) {
    const double *a = bd + 2 * i, *b = bd + 2 * ((i + 1) % nb);
    GMSH_CALL(gmshModelGeoAddLine(i + 1, (i + 1) % nb + 1, i + 1, &ierr), "geo/addLine");
    GMSH_CALL(gmshModelGeoMeshSetTransfiniteCurve(i + 1, segments(a, b, h) + 1, "Progression",
                                                  1.0, &ierr),
              "geo/mesh/setTransfiniteCurve");
    tags[i] = i + 1;
  }
  GMSH_CALL(loop = gmshModelGeoAddCurveLoop(tags, (size_t)nb, 1, 0, &ierr), "geo/addCurveLoop");
  GMSH_CALL(surf = gmshModelGeoAddPlaneSurface(&loop, 1, 1, &ierr), "geo/addPlaneSurface");
  for (int k = 0; k < ng; k++)
    GMSH_CALL(gmshModelGeoAddPoint(gd[2 * k], gd[2 * k + 1], 0, h, nb + 1 + k, &ierr),
              "geo/addPoint");
  for (int k = 0; k + 1 < ng; k++) {
    GMSH_CALL(gmshModelGeoAddLine(nb + 1 + k, nb + 2 + k, nb + 1 + k, &ierr), "geo/addLine");
    GMSH_CALL(gmshModelGeoMeshSetTransfiniteCurve(
                  nb + 1 + k, segments(gd + 2 * k, gd + 2 * k + 2, h) + 1, "Progression", 1.0,
                  &ierr),
              "geo/mesh/setTransfiniteCurve");
    tags[k] = nb + 1 + k;
  }
  GMSH_CALL(gmshModelGeoSynchronize(&ierr), "geo/synchronize");
  if (ng > 0)
    GMSH_CALL(gmshModelMeshEmbed(1, tags, (size_t)(ng - 1), 2, surf, &ierr), "mesh/embed");
  free(tags);
  GMSH_CALL(gmshModelMeshGenerate(2, &ierr), "mesh/generate");
  return -1; /* no reply sent: go on */
}

/* Gmsh's node tags mapped to 0..n-1 in Gmsh's order. */
typedef struct tagmap {
  int64_t *node;
  size_t maxtag;
} tagmap;

static int64_t node_of(const tagmap *m, size_t tag) { return tag <= m->maxtag ? m->node[tag] : -1; }

/* Read the mesh out of Gmsh into r; a failure reply is sent on error. */
static int extract(const request *q, reply *r)
{
  const int nb = (int)q->nb, ng = (int)q->ng;
  int ierr = 0;
  size_t *tags = NULL, ntags = 0, *ttags = NULL, nttags = 0, *etags = NULL, netags = 0;
  double *coord = NULL;
  GMSH_CALL(get_nodes(&tags, &ntags, &coord, -1, -1, &ierr), "mesh/getNodes");
  GMSH_CALL(gmshModelMeshGetElementsByType(2, &etags, &netags, &ttags, &nttags, -1, 0, 1, &ierr),
            "mesh/getElementsByType");
  if (etags) gmshFree(etags);
  r->n = (int64_t)ntags;
  r->ntri = (int64_t)(nttags / 3);
  if (r->n < 3 || r->ntri < 1) return fail("Gmsh made no triangles");
  if (r->n > QMESH_WIRE_MAX_COUNT || r->ntri > 3 * QMESH_WIRE_MAX_COUNT)
    return fail("Gmsh made %lld nodes, too many", (long long)r->n);
  tagmap map = {NULL, 0};
  for (size_t k = 0; k < ntags; k++)
    if (tags[k] > map.maxtag) map.maxtag = tags[k];
  map.node = malloc((map.maxtag + 1) * sizeof *map.node);
  r->xy = malloc(2 * ntags * sizeof *r->xy);
  r->onb = calloc(ntags, 1);
  r->vnode = malloc((size_t)(nb + ng) * sizeof *r->vnode);
  r->tri = malloc(3 * (size_t)r->ntri * sizeof *r->tri);
  if (!map.node || !r->xy || !r->onb || !r->vnode || !r->tri)
    return out_of_memory("out of memory for a mesh of %lld nodes", (long long)r->n);
  for (size_t t = 0; t <= map.maxtag; t++) map.node[t] = -1;
  for (size_t k = 0; k < ntags; k++) {
    map.node[tags[k]] = (int64_t)k;
    r->xy[2 * k] = coord[3 * k];
    r->xy[2 * k + 1] = coord[3 * k + 1];
  }
  for (int64_t t = 0; t < 3 * r->ntri; t++) r->tri[t] = node_of(&map, ttags[t]);
  /* the input vertices, each a point entity of its own */
  for (int i = 0; i < nb + ng; i++) {
    size_t *vt = NULL, nvt = 0;
    GMSH_CALL(get_nodes(&vt, &nvt, NULL, 0, i + 1, &ierr), "mesh/getNodes");
    r->vnode[i] = nvt == 1 ? node_of(&map, vt[0]) : -1;
    if (vt) gmshFree(vt);
    if (i < nb && r->vnode[i] >= 0) r->onb[r->vnode[i]] = 1;
  }
  /* nodes inside curves lie on the polygon, unless on a guide curve */
  size_t *ctags = NULL, nctags = 0;
  GMSH_CALL(get_nodes(&ctags, &nctags, NULL, 1, -1, &ierr), "mesh/getNodes");
  for (size_t c = 0; c < nctags; c++) {
    int64_t k = node_of(&map, ctags[c]);
    if (k >= 0) r->onb[k] = 1;
  }
  if (ctags) gmshFree(ctags);
  for (int j = 0; j + 1 < ng; j++) {
    GMSH_CALL(get_nodes(&ctags, &nctags, NULL, 1, nb + 1 + j, &ierr), "mesh/getNodes");
    for (size_t c = 0; c < nctags; c++) {
      int64_t k = node_of(&map, ctags[c]);
      if (k >= 0) r->onb[k] = 0;
    }
    if (ctags) gmshFree(ctags);
  }
  free(map.node);
  gmshFree(tags);
  gmshFree(coord);
  gmshFree(ttags);
  return -1;
}
#undef GMSH_CALL

static int send_mesh(const request *q, const reply *r)
{
  int bad = put(QMESH_WIRE_REPLY, QMESH_WIRE_MAGIC_LEN) || put_i64(QMESH_WIRE_MESH) ||
            put_i64(r->n) || put_i64(r->ntri) ||
            put(r->xy, 2 * (size_t)r->n * sizeof *r->xy) || put(r->onb, (size_t)r->n) ||
            put(r->vnode, (size_t)(q->nb + q->ng) * sizeof *r->vnode) ||
            put(r->tri, 3 * (size_t)r->ntri * sizeof *r->tri) || fflush(stdout);
  return bad ? 2 : 0;
}

int main(int argc, char **argv)
{
  (void)argv;
  if (argc != 1) {
    fprintf(stderr, "frond-qmesh: libfrond's Gmsh helper; it takes no arguments and speaks a "
                    "binary protocol on its standard input and output\n");
    return 2;
  }
  request q;
  if (read_request(&q)) return fail("a malformed request (is this helper from another build?)");
  static char outbuf[1 << 16];
  setvbuf(stdout, outbuf, _IOFBF, sizeof outbuf);
  /* readConfigFiles = 0: no ~/.gmshrc; argc = 0: no command line.  Gmsh 4.8
   * installs no signal handlers. */
  int ierr = 0;
  gmshInitialize(0, NULL, 0, &ierr);
  if (ierr) return gmsh_failure("gmshInitialize");
  if (configure(q.h)) return fail("Gmsh rejected an option (Gmsh version?)");
  int r = build(&q);
  if (r >= 0) return r;
  reply m;
  memset(&m, 0, sizeof m);
  r = extract(&q, &m);
  if (r >= 0) return r;
  r = send_mesh(&q, &m);
  /* the process ends here: Gmsh's model and the arrays go with it */
  return r;
}
