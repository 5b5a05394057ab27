/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The leaf pipeline's files: report.json, points.txt, nodes.txt,
 * triangles.txt, surface.ply, surface.vtu and leaf.png. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "frond/picture.h"
#include "frond/scan.h"
#include "../core/outdir.h"
#include "leaf_impl.h"

enum { DISPLAY_REFINE = 6, PICTURE_W = 1600, PICTURE_H = 800 };
enum { PATH_ROOM = FROND__PATH_ROOM };

typedef struct out_file {
  FILE *f;
  char path[2 * PATH_ROOM];
} out_file;

static frond_status open_out(frond_leaf *L, out_file *o, const char *dir, const char *name)
{
  if (snprintf(o->path, sizeof o->path, "%s/%s", dir, name) >= (int)sizeof o->path)
    return frond__fail(&L->err, FROND_ERR_INVALID, "output directory name too long");
  o->f = fopen(o->path, "w");
  if (!o->f) return frond__fail(&L->err, FROND_ERR_IO, "%s: %s", o->path, FROND__STRERROR(errno));
  static const size_t buffer = 1 << 16;
  setvbuf(o->f, NULL, _IOFBF, buffer);
  return FROND_OK;
}

static frond_status close_out(frond_leaf *L, out_file *o)
{
  int bad = ferror(o->f);
  if (fclose(o->f) != 0) bad = 1;
  o->f = NULL;
  if (bad) return frond__fail(&L->err, FROND_ERR_IO, "%s: write failed", o->path);
  return FROND_OK;
}

/* The shortest digits that read back exactly, with JSON's null for a
 * non-finite number */
static void json_num(FILE *f, double v)
{
  char s[FROND_DOUBLE_CHARS];
  if (isfinite(v)) frond_format_double(s, v), fputs(s, f);
  else fputs("null", f);
}

static void put_num(FILE *f, double v)
{
  char s[FROND_DOUBLE_CHARS];
  if (isfinite(v)) frond_format_double(s, v), fputs(s, f);
  else fputs("nan", f);
}

static frond_status write_report(frond_leaf *L, const char *dir, int scanner)
{
  out_file o;
  frond_status st = open_out(L, &o, dir, "report.json");
  if (st != FROND_OK) return st;
  const frond_leaf_report *R = &L->report;
  FILE *f = o.f;
  fputs("{\n", f);
#define NUM(name, v) fputs("  \"" name "\": ", f), json_num(f, v), fputs(",\n", f)
#define INT(name, v) fprintf(f, "  \"" name "\": %lld,\n", (long long)(v))
  NUM("scaled_rms", R->scaled_rms);
  NUM("scaled_max", R->scaled_max);
  INT("boundary_points", R->boundary_points);
  INT("points_tested", R->points_tested);
  INT("triangulation_points", R->triangulation_points);
  INT("outside_points", R->outside_points);
  INT("triangles", R->triangles);
  NUM("surface_area", R->surface_area);
  NUM("projected_area", R->projected_area);
  fprintf(f, "  \"surface\": \"%s\",\n", R->parametric ? "parametric" : "height");
  NUM("domain_area", R->projected_area);
  NUM("area_distortion", R->area_distortion);
  NUM("area_distortion_p95", R->area_distortion_p95);
  NUM("angle_distortion", R->angle_distortion);
  NUM("angle_distortion_p95", R->angle_distortion_p95);
  NUM("margin_gap", R->margin_gap);
  NUM("surface_area_margin", R->surface_area_margin);
  NUM("projected_area_margin", R->projected_area_margin);
  NUM("distance_rms", R->distance_rms);
  NUM("distance_robust", R->distance_robust);
  NUM("noise_normal", R->noise_normal);
  NUM("far_share", R->far_share);
  INT("duplicates_removed", R->duplicates_removed);
  INT("outliers_removed", R->outliers_removed);
  INT("isolated_removed", R->isolated_removed);
  INT("petiole_removed", R->petiole_removed);
  INT("points", R->points);
  NUM("rms", R->rms);
  NUM("max_error", R->max_error);
  NUM("height_range", R->height_range);
  NUM("noise_floor", R->noise_floor);
  NUM("noise_rms", R->noise_rms);
  NUM("fold_fraction", R->fold_fraction);
  NUM("steep_fraction", R->steep_fraction);
  INT("flattening_refused", R->flattening_refused);
  NUM("edge", R->edge);
  NUM("c", R->c);
  INT("tail_nodes_dropped", L->tails_dropped);
  if (isfinite(R->truth_rms)) {
    NUM("truth_rms", R->truth_rms);
    NUM("truth_sigma", R->truth_sigma);
    NUM("truth_rms_sigmas", R->truth_rms / R->truth_sigma);
    NUM("truth_distance", R->truth_distance);
    NUM("truth_distance_sigmas", R->truth_distance / R->truth_sigma);
  }
  fprintf(f, "  \"scheme\": \"%s\",\n", frond_scheme_name(L->scheme));
  fprintf(f, "  \"values\": \"%s\",\n", L->raw_values ? "raw" : "smooth");
  /* what frond droplet needs to refit the same surface from nodes.txt */
  fputs("  \"fit_options\": [", f);
  int nopt = 0;
  if (frond_scheme_takes_option(L->scheme, "local.global_c_max")) /* as the fit step sets it */
    fprintf(f, "%s\"local.global_c_max=150\"", nopt++ ? ", " : "");
  for (int i = 0; i < L->nfit_opts; i++)
    fprintf(f, "%s\"%s=%s\"", nopt++ ? ", " : "", L->fit_opts[i].key, L->fit_opts[i].value);
  fputs("],\n", f);
  fprintf(f, "  \"coordinates\": \"%s\",\n", scanner ? "scanner" : "plane");
#undef NUM
#undef INT
  fputs("  \"frame\": {\n    \"origin\": [", f);
  for (int d = 0; d < 3; d++) json_num(f, R->origin[d]), fputs(d < 2 ? ", " : "],\n", f);
  fputs("    \"rotation\": [", f);
  for (int r = 0; r < 3; r++) {
    fputs("[", f);
    for (int c = 0; c < 3; c++) json_num(f, R->rotation[3 * r + c]), fputs(c < 2 ? ", " : "]", f);
    fputs(r < 2 ? ", " : "]\n", f);
  }
  fputs("  }\n}\n", f);
  return close_out(L, &o);
}

/* A point in the output frame: uvw itself, or moved back to the scanner's. */
static void out_point(const frond_leaf *L, int scanner, const double uvw[3], double out[3])
{
  if (scanner) frond_leaf_to_scanner(&L->report, 1, uvw, out);
  else out[0] = uvw[0], out[1] = uvw[1], out[2] = uvw[2];
}

static frond_status write_points(frond_leaf *L, const char *dir, int scanner)
{
  out_file o;
  frond_status st = open_out(L, &o, dir, "points.txt");
  if (st != FROND_OK) return st;
  FILE *f = o.f;
  const int par = L->report.parametric;
  if (scanner)
    fprintf(f, "# x y z x_fit y_fit z_fit tested s t x_near y_near z_near distance   (scanner "
            "frame; fit: %s; near: the nearest surface point, distance: signed, along its "
            "normal; s t: the point's parameters; removed points last, with nan)\n",
            par ? "the nearest surface point" : "the surface point over the scan point's plane position");
  else
    fprintf(f, "# u v w_data w_fit tested s t u_near v_near w_near distance   (plane frame; "
            "w_fit: %s; near: the nearest surface point, distance: signed, along its normal; "
            "s t: the point's parameters; removed repeats, outliers and petiole last, with "
            "nan)\n",
            par ? "the nearest surface point's w" : "the surface over (u, v)");
  for (frond_index i = 0; i < L->n; i++) {
    const double *p = L->uvw + 3 * i, *near = L->nearest + 3 * i;
    double a[3], b[3], fitp[3] = {p[0], p[1], L->fit[i]};
    if (par) memcpy(fitp, near, sizeof fitp);
    if (scanner) {
      out_point(L, 1, p, a);
      out_point(L, 1, fitp, b);
      for (int d = 0; d < 3; d++) put_num(f, a[d]), fputc(' ', f);
      for (int d = 0; d < 3; d++) put_num(f, b[d]), fputc(' ', f);
    } else {
      for (int d = 0; d < 3; d++) put_num(f, p[d]), fputc(' ', f);
      put_num(f, L->fit[i]), fputc(' ', f);
    }
    fputs(L->role[i] == FROND_LEAF_TESTED ? "1 " : "0 ", f);
    put_num(f, L->param[2 * i]), fputc(' ', f);
    put_num(f, L->param[2 * i + 1]), fputc(' ', f);
    if (isfinite(near[0])) out_point(L, scanner, near, a);
    else a[0] = a[1] = a[2] = NAN;
    for (int d = 0; d < 3; d++) put_num(f, a[d]), fputc(' ', f);
    put_num(f, L->dist[i]), fputc('\n', f);
  }
  for (frond_index i = 0; i < L->nremoved; i++) {
    double p[3];
    if (scanner) memcpy(p, L->removed_xyz + 3 * i, sizeof p);
    else frond_leaf_to_plane(&L->report, 1, L->removed_xyz + 3 * i, p);
    for (int d = 0; d < 3; d++) put_num(f, p[d]), fputc(' ', f);
    fputs(scanner ? "nan nan nan 0 nan nan nan nan nan nan\n" : "nan 0 nan nan nan nan nan nan\n", f);
  }
  return close_out(L, &o);
}

static frond_status write_mesh_text(frond_leaf *L, const char *dir, int scanner)
{
  out_file o;
  frond_status st = open_out(L, &o, dir, "nodes.txt");
  if (st != FROND_OK) return st;
  frond_index nn = frond_mesh_npoints(L->mesh);
  const double *xy = frond_mesh_xy(L->mesh);
  const int par = L->report.parametric;
  /* a parametric fit's nodes carry their parameters first */
  fprintf(o.f, "# %s%s (node values: %s)\n", par ? "s t " : "", scanner ? "x y z" : "u v w",
          L->raw_values ? "raw" : "smooth");
  for (frond_index i = 0; i < nn; i++) {
    double q[3];
    out_point(L, scanner, L->node_uvw + 3 * i, q);
    if (par) put_num(o.f, xy[2 * i]), fputc(' ', o.f), put_num(o.f, xy[2 * i + 1]), fputc(' ', o.f);
    for (int d = 0; d < 3; d++) put_num(o.f, q[d]), fputc(d < 2 ? ' ' : '\n', o.f);
  }
  if ((st = close_out(L, &o)) != FROND_OK) return st;
  if ((st = open_out(L, &o, dir, "triangles.txt")) != FROND_OK) return st;
  fprintf(o.f, "# i j k: 0-based rows of nodes.txt, counter-clockwise in %s\n",
          par ? "the parameters (s, t)" : "the plane frame");
  const frond_index *t = frond_mesh_triangles(L->mesh);
  for (frond_index k = 0; k < frond_mesh_ntriangles(L->mesh); k++)
    fprintf(o.f, "%lld %lld %lld\n", (long long)t[3 * k], (long long)t[3 * k + 1], (long long)t[3 * k + 2]);
  return close_out(L, &o);
}

/* The outline polygon, the domain of a PDE on the leaf (frond pde --domain
 * polygon:FILE reads it): always in the plane frame, where it is a plane
 * polygon (in the scanner frame it would be a curve in space); for a
 * parametric fit in (s, t), the flattened leaf. */
static frond_status write_outline(frond_leaf *L, const char *dir)
{
  out_file o;
  frond_status st = open_out(L, &o, dir, "outline.txt");
  if (st != FROND_OK) return st;
  fputs(L->report.parametric
            ? "# s t   (the flattened leaf: the outline polygon, counter-clockwise, not closed)\n"
            : "# u v   (plane frame: the outline polygon, counter-clockwise, not closed)\n",
        o.f);
  for (frond_index i = 0; i < L->noutline; i++) {
    put_num(o.f, L->outline[2 * i]);
    fputc(' ', o.f);
    put_num(o.f, L->outline[2 * i + 1]);
    fputc('\n', o.f);
  }
  return close_out(L, &o);
}

/* The signed error of the tested point nearest in the parameters, for
 * colouring a display vertex (parameters vst, 2nv). */
static frond_status nearest_errors(frond_leaf *L, frond_index nv, const double *vst, double *err_out)
{
  frond_index nt = 0;
  for (frond_index i = 0; i < L->n; i++) nt += L->role[i] == FROND_LEAF_TESTED;
  if (nt == 0) {
    for (frond_index g = 0; g < nv; g++) err_out[g] = NAN;
    return FROND_OK;
  }
  double *xy = frond__malloc_array(2 * nt, sizeof *xy), *e = frond__malloc_array(nt, sizeof *e);
  frond__grid *g = NULL;
  frond_status st = FROND_ERR_NOMEM;
  if (xy && e) {
    frond_index k = 0;
    for (frond_index i = 0; i < L->n; i++)
      if (L->role[i] == FROND_LEAF_TESTED) {
        xy[2 * k] = L->param[2 * i], xy[2 * k + 1] = L->param[2 * i + 1];
        e[k++] = L->error[i];
      }
    st = frond__grid_create(&g, nt, xy, 0, &L->err);
    if (st == FROND_OK)
      for (frond_index v = 0; v < nv; v++) {
        frond_index j;
        frond__grid_knn(g, vst[2 * v], vst[2 * v + 1], 1, &j, NULL);
        err_out[v] = e[j];
      }
  }
  if (st == FROND_ERR_NOMEM) frond__fail(&L->err, st, "out of memory");
  frond__grid_destroy(&g);
  free(xy), free(e);
  return st;
}

static frond_status write_surface_and_picture(frond_leaf *L, const char *dir, int scanner)
{
  frond_index nv = 0, nt = 0, *tri = NULL;
  double *uvw = NULL, *nrm = NULL, *vst = NULL, *height = NULL, *errs = NULL, *xyz = NULL;
  frond_status st = frond__leaf_surface_display(L, DISPLAY_REFINE, &nv, &uvw, &nrm, &vst, &nt,
                                                &tri, &L->err);
  if (st != FROND_OK) return st;
  const int par = L->report.parametric;
  height = frond__malloc_array(nv, sizeof *height);
  errs = frond__malloc_array(nv, sizeof *errs);
  xyz = frond__malloc_array(3 * nv, sizeof *xyz);
  double *tuv = frond__malloc_array(2 * L->n, sizeof *tuv), *te = frond__malloc_array(L->n, sizeof *te);
  if (!height || !errs || !xyz || !tuv || !te) {
    st = frond__fail(&L->err, FROND_ERR_NOMEM, "out of memory");
    goto done;
  }
  if ((st = nearest_errors(L, nv, vst, errs)) != FROND_OK) goto done;
  for (frond_index v = 0; v < nv; v++) {
    height[v] = uvw[3 * v + 2];
    out_point(L, scanner, uvw + 3 * v, xyz + 3 * v);
  }
  const char *names[4] = {"height", "error", "s", "t"};
  double *sv = par ? frond__malloc_array(2 * nv, sizeof *sv) : NULL;
  if (par && !sv) {
    st = frond__fail(&L->err, FROND_ERR_NOMEM, "out of memory");
    goto done;
  }
  for (frond_index v = 0; par && v < nv; v++) sv[v] = vst[2 * v], sv[nv + v] = vst[2 * v + 1];
  const double *fields[4] = {height, errs, sv, sv ? sv + nv : NULL};
  frond_surface_data s = {nv, xyz, nt, tri, par ? 4 : 2, names, fields};
  char path[2 * PATH_ROOM];
  snprintf(path, sizeof path, "%s/surface.ply", dir);
  st = frond_surface_write_ply(path, &s, &L->err);
  snprintf(path, sizeof path, "%s/surface.vtu", dir);
  if (st == FROND_OK) st = frond_surface_write_vtu(path, &s, &L->err);
  free(sv);
  if (st != FROND_OK) goto done;
  if (frond_picture_available()) {
    frond_index k = 0;
    for (frond_index i = 0; i < L->n; i++)
      if (L->role[i] == FROND_LEAF_TESTED && isfinite(L->error[i])) {
        tuv[2 * k] = L->param[2 * i], tuv[2 * k + 1] = L->param[2 * i + 1];
        te[k++] = L->error[i];
      }
    char title[256];
    if (par)
      snprintf(title, sizeof title, "%s, parametric, %s values: RMS distance %.3g (noise %.3g), "
               "%lld nodes, %lld tested points",
               frond_scheme_name(L->scheme), L->raw_values ? "raw" : "smooth",
               L->report.distance_rms, L->report.noise_normal,
               (long long)L->report.triangulation_points, (long long)L->report.points_tested);
    else
      snprintf(title, sizeof title, "%s, %s values: scaled RMS %.4f (noise floor %.4f), %lld nodes, "
               "%lld tested points",
               frond_scheme_name(L->scheme), L->raw_values ? "raw" : "smooth", L->report.scaled_rms,
               L->report.noise_floor, (long long)L->report.triangulation_points,
               (long long)L->report.points_tested);
    frond_leaf_picture pic = {0};
    pic.nvertices = nv, pic.uvw = uvw, pic.normals = nrm, pic.ntriangles = nt, pic.triangles = tri;
    pic.noutline = L->noutline, pic.outline_uv = L->outline;
    pic.ntested = k, pic.tested_uv = tuv, pic.tested_error = te;
    pic.title = title;
    pic.height_label = "height w";
    pic.error_label = par ? "surface - scan, along the normal" : "fit - scan";
    pic.domain_label = par ? "flattened leaf (s, t)" : NULL;
    pic.domain_uv = par ? vst : NULL;
    pic.curl_view = par;
    snprintf(path, sizeof path, "%s/leaf.png", dir);
    st = frond_leaf_picture_write(path, &pic, PICTURE_W, PICTURE_H, &L->err);
  }
done:
  free(uvw), free(nrm), free(vst), free(tri), free(height), free(errs), free(xyz), free(tuv), free(te);
  return st;
}

static const char *const output_names[] = {"report.json", "points.txt",  "nodes.txt",
                                           "triangles.txt", "outline.txt", "surface.ply",
                                           "surface.vtu", "leaf.png",    NULL};
/* what an earlier run's surface gave (frond droplet), which this run's does not replace */
static const char *const stale_names[] = {"droplets.txt", NULL};

const char *const *frond_leaf_output_files(void) { return output_names; }

/* The files are written whole into dir, under its lock (lib/core/outdir.h): a failed run
 * leaves dir as it was, and two runs never mix their files. */
frond_status frond_leaf_write(frond_leaf *L, const char *dir, int scanner)
{
  if (!L || !dir) return FROND_ERR_INVALID;
  if (!L->have_result) return frond__fail(&L->err, FROND_ERR_STATE, "no result to write");
  frond__outdir o;
  frond_status st = frond__outdir_begin(&o, dir, "leaf", output_names, &L->err);
  if (st != FROND_OK) return st;
  const char *stage = o.stage;
  st = write_report(L, stage, scanner);
  if (st == FROND_OK) st = write_points(L, stage, scanner);
  if (st == FROND_OK) st = write_mesh_text(L, stage, scanner);
  if (st == FROND_OK) st = write_outline(L, stage);
  if (st == FROND_OK) st = write_surface_and_picture(L, stage, scanner);
  return frond__outdir_end(&o, st, stale_names, &L->err);
}
