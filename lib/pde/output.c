/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The Poisson solver's files: nodes.txt, check.txt and pde.png, written whole into an output
 * directory (lib/core/outdir.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "../core/internal.h"
#include "../core/outdir.h"
#include "frond/mesh.h"
#include "frond/picture.h"
#include "pde_impl.h"

enum { PICTURE_W = 1600, PICTURE_H = 800 };

static const char *const output_names[] = {"nodes.txt", "check.txt", "pde.png", NULL};

const char *const *frond_pde_output_files(void) { return output_names; }

static void put_num(FILE *f, double v)
{
  char s[FROND_DOUBLE_CHARS];
  if (isfinite(v)) frond_format_double(s, v), fputs(s, f);
  else fputs("nan", f);
}

static frond_status write_nodes(frond_pde *p, const frond__outdir *o, const frond_pde_exact *e,
                                const frond_pde_frame *f)
{
  char path[2 * FROND__PATH_ROOM];
  FILE *out = frond__outdir_open(o, "nodes.txt", path, sizeof path, &p->err);
  if (!out) return p->err.code;
  fprintf(out, "# x y kind nx ny u%s   (kind 0 interior, 1 Dirichlet, 2 Neumann; %s, %lld nodes)\n",
          e ? " exact error" : "", p->info.method, (long long)p->n);
  for (frond_index i = 0; i < p->n; i++) {
    double x = p->xy[2 * i], y = p->xy[2 * i + 1];
    put_num(out, x), fputc(' ', out), put_num(out, y);
    fprintf(out, " %d ", p->kind[i]);
    put_num(out, p->normal[2 * i]), fputc(' ', out), put_num(out, p->normal[2 * i + 1]);
    fputc(' ', out), put_num(out, p->u[i]);
    if (e) {
      double ex = frond_pde_exact_value(e, f, x, y);
      fputc(' ', out), put_num(out, ex), fputc(' ', out), put_num(out, p->u[i] - ex);
    }
    fputc('\n', out);
  }
  return frond__outdir_close(out, path, &p->err);
}

static frond_status write_check(frond_pde *p, const frond__outdir *o, const frond_pde_exact *e,
                                const frond_pde_frame *f, frond_index m, const double *xy,
                                const double *u)
{
  char path[2 * FROND__PATH_ROOM];
  FILE *out = frond__outdir_open(o, "check.txt", path, sizeof path, &p->err);
  if (!out) return p->err.code;
  fprintf(out, "# x y u exact error   (%lld check points, not nodes)\n", (long long)m);
  for (frond_index i = 0; i < m; i++) {
    double ex = frond_pde_exact_value(e, f, xy[2 * i], xy[2 * i + 1]);
    put_num(out, xy[2 * i]), fputc(' ', out), put_num(out, xy[2 * i + 1]);
    fputc(' ', out), put_num(out, u[i]), fputc(' ', out), put_num(out, ex);
    fputc(' ', out), put_num(out, u[i] - ex), fputc('\n', out);
  }
  return frond__outdir_close(out, path, &p->err);
}

/* The solution over the nodes' Delaunay triangles inside the domain, in the unit box of the
 * nodes (so that the view does not depend on the units), and the errors at the check points. */
static frond_status write_picture(frond_pde *p, const frond__outdir *o, const frond_domain *d,
                                  const frond_pde_exact *e, const frond_pde_frame *f,
                                  frond_index m, const double *xy, const double *u)
{
  frond_mesh *mesh = NULL;
  frond_status st = frond_mesh_delaunay(&mesh, p->n, p->xy, FROND_DELAUNAY_INCREMENTAL, &p->err);
  if (st != FROND_OK) return st;
  frond_index nt = frond_mesh_ntriangles(mesh), kept = 0;
  const frond_index *tri = frond_mesh_triangles(mesh);
  frond_index *inside = frond__malloc_array(3 * nt, sizeof *inside);
  double *uvw = frond__malloc_array(3 * p->n, sizeof *uvw);
  double *tuv = frond__malloc_array(2 * (m > 0 ? m : 1), sizeof *tuv);
  double *terr = frond__malloc_array(m > 0 ? m : 1, sizeof *terr);
  double *ring = frond__malloc_array(2 * p->nb, sizeof *ring);
  if (!inside || !uvw || !tuv || !terr || !ring) {
    st = frond__fail(&p->err, FROND_ERR_NOMEM, "out of memory for the picture");
    goto done;
  }
  pde_frame unit;
  frond__pde_frame_of(p->n, p->xy, &unit);
  for (frond_index i = 0; i < p->n; i++) {
    uvw[3 * i] = (p->xy[2 * i] - unit.cx) / unit.scale;
    uvw[3 * i + 1] = (p->xy[2 * i + 1] - unit.cy) / unit.scale;
    uvw[3 * i + 2] = p->u[i];
  }
  for (frond_index t = 0; t < nt; t++) {
    const frond_index *v = tri + 3 * t;
    double cx = (p->xy[2 * v[0]] + p->xy[2 * v[1]] + p->xy[2 * v[2]]) / 3;
    double cy = (p->xy[2 * v[0] + 1] + p->xy[2 * v[1] + 1] + p->xy[2 * v[2] + 1]) / 3;
    if (d && !frond_domain_contains(d, cx, cy)) continue;
    for (int k = 0; k < 3; k++) inside[3 * kept + k] = v[k];
    kept++;
  }
  for (frond_index i = 0; i < p->nb; i++) {
    ring[2 * i] = uvw[3 * i];
    ring[2 * i + 1] = uvw[3 * i + 1];
  }
  frond_index ntested = e ? m : 0;
  for (frond_index i = 0; i < ntested; i++) {
    tuv[2 * i] = (xy[2 * i] - unit.cx) / unit.scale;
    tuv[2 * i + 1] = (xy[2 * i + 1] - unit.cy) / unit.scale;
    terr[i] = u[i] - frond_pde_exact_value(e, f, xy[2 * i], xy[2 * i + 1]);
  }
  char title[160];
  snprintf(title, sizeof title, "Poisson problem, %s (%s), %lld nodes", p->info.method,
           p->info.kernel, (long long)p->n);
  frond_leaf_picture pic = {0};
  pic.nvertices = p->n;
  pic.uvw = uvw;
  pic.ntriangles = kept;
  pic.triangles = inside;
  pic.noutline = p->nb;
  pic.outline_uv = ring;
  pic.ntested = ntested;
  pic.tested_uv = tuv;
  pic.tested_error = terr;
  pic.title = title;
  pic.height_label = "solution u";
  pic.error_label = "error u - exact";
  char path[2 * FROND__PATH_ROOM];
  frond__outdir_path(o, "pde.png", path, sizeof path);
  st = kept > 0 ? frond_leaf_picture_write(path, &pic, PICTURE_W, PICTURE_H, &p->err)
                : frond__fail(&p->err, FROND_ERR_INVALID, "no triangle of the nodes lies in the domain");
done:
  free(inside);
  free(uvw);
  free(tuv);
  free(terr);
  free(ring);
  frond_mesh_destroy(&mesh);
  return st;
}

frond_status frond_pde_write(frond_pde *p, const char *dir, const frond_domain *d,
                             const frond_pde_exact *e, const frond_pde_frame *f, frond_index m,
                             const double *check_xy)
{
  if (!p || !dir) return FROND_ERR_INVALID;
  if (!p->solved) return frond__fail(&p->err, FROND_ERR_STATE, "no solution to write");
  if (e && !f) return frond__fail(&p->err, FROND_ERR_INVALID, "an exact solution needs its frame");
  if (m < 0 || (m > 0 && !check_xy)) return frond__fail(&p->err, FROND_ERR_INVALID, "bad check points");
  double *u = frond__malloc_array(m > 0 ? m : 1, sizeof *u);
  if (!u) return frond__fail(&p->err, FROND_ERR_NOMEM, "out of memory for the check points");
  frond_status st = frond_pde_eval(p, m, check_xy, u);
  if (st < 0) {
    free(u);
    return frond__fail(&p->err, st, "evaluating the solution at the check points failed");
  }
  frond__outdir o;
  st = frond__outdir_begin(&o, dir, "pde", output_names, &p->err);
  if (st == FROND_OK) {
    st = write_nodes(p, &o, e, f);
    if (st == FROND_OK && e && m > 0) st = write_check(p, &o, e, f, m, check_xy, u);
    if (st == FROND_OK && frond_picture_available())
      st = write_picture(p, &o, d, e, f, e ? m : 0, check_xy, u);
    st = frond__outdir_end(&o, st, NULL, &p->err);
  }
  free(u);
  return st;
}
