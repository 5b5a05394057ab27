/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond droplet: droplet paths down a leaf surface fitted by frond leaf. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static const char *const SUB = "droplet";

enum { OPT_START = 1, OPT_STARTS, OPT_GRAVITY, OPT_HELP };

static const cli_option options[] = {
  {"start", 0, 1, OPT_START},
  {"starts", 0, 1, OPT_STARTS},
  {"gravity", 0, 1, OPT_GRAVITY},
  {"help", 'h', 0, OPT_HELP},
  {NULL, 0, 0, 0},
};

static void help(FILE *f)
{
  fprintf(f, "usage: frond droplet DIR [--start FILE | --starts N] [--gravity GX,GY,GZ]\n"
             "\n"
             "Follow water droplets down the C1 leaf surface that `frond leaf SCAN --out DIR`\n"
             "fitted (written in the plane frame): steepest descent under gravity, integrated\n"
             "with an adaptive Dormand-Prince Runge-Kutta method until the path leaves the\n"
             "leaf or stops in a hollow.  The surface is refitted from DIR's nodes.txt and\n"
             "triangles.txt with the scheme in report.json (u, v and w over (s, t) for a\n"
             "parametric fit).  Writes DIR/droplets.txt (rows\n"
             "\"path u v w\", a comment line per path with its stop reason) and redraws\n"
             "DIR/leaf.png with the paths; prints one line per path.\n"
             "\n"
             "  --start FILE      start points, u v per line (plane frame; s t on the\n"
             "                    flattened leaf of a parametric fit)\n"
             "  --starts N        N start points spread over the leaf [12]\n"
             "  --gravity G       gravity in the scanner frame [0,0,-1]\n"
             "  -h, --help        print this help\n");
}

/* The numbers after "key": in report.json (a flat parse of frond's own file). */
static int json_numbers(const char *text, const char *key, double *v, int n)
{
  char pat[64];
  snprintf(pat, sizeof pat, "\"%s\":", key);
  const char *p = strstr(text, pat);
  if (!p) return 0;
  p += strlen(pat);
  int got = 0;
  while (got < n && *p) {
    while (*p && !(*p == '-' || *p == '.' || (*p >= '0' && *p <= '9'))) p++;
    char *end;
    double x = strtod(p, &end);
    if (end == p) break;
    v[got++] = x;
    p = end;
  }
  return got;
}

static char *slurp(const char *path)
{
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 1 << 14, len = 0;
  char *s = malloc(cap);
  size_t r;
  while (s && (r = fread(s + len, 1, cap - len - 1, f)) > 0) {
    len += r;
    if (len + 1 == cap) {
      char *t = realloc(s, cap *= 2);
      if (!t) {
        free(s);
        s = NULL;
      } else {
        s = t;
      }
    }
  }
  fclose(f);
  if (s) s[len] = 0;
  return s;
}

/* A fit like frond leaf's: the scheme and the fit options of its
 * report.json, on the mesh with the given node values. */
static int refit(const char *dir, const char *report, const char *scheme, const frond_mesh *mesh,
                 const double *values, frond_interp **it)
{
  frond_error err;
  frond_error_clear(&err);
  if (frond_interp_create(it, frond_scheme_by_name(scheme), &err) != FROND_OK) {
    cli_error(SUB, "%s/report.json: scheme %s: %s", dir, scheme, err.message);
    return -1;
  }
  const char *fo = strstr(report, "\"fit_options\": [");
  if (fo) {
    fo += strlen("\"fit_options\": [");
    while (*fo && *fo != ']') {
      const char *q0 = strchr(fo, '"');
      if (!q0) break;
      const char *q1 = strchr(q0 + 1, '"');
      const char *eq = q1 ? memchr(q0 + 1, '=', (size_t)(q1 - q0 - 1)) : NULL;
      if (!q1 || !eq) break;
      char key[128], val[128];
      snprintf(key, sizeof key, "%.*s", (int)(eq - q0 - 1), q0 + 1);
      snprintf(val, sizeof val, "%.*s", (int)(q1 - eq - 1), eq + 1);
      if (frond_interp_set_option(*it, key, val) != FROND_OK) {
        cli_error(SUB, "%s/report.json: fit option %s=%s: %s", dir, key, val, frond_interp_last_message(*it));
        return -1;
      }
      fo = q1 + 1;
    }
  }
  if (frond_interp_fit_mesh(*it, mesh, values) < 0) {
    cli_error(SUB, "refitting the surface: %s", frond_interp_last_message(*it));
    return -1;
  }
  return 0;
}

static const char *stop_name(frond_droplet_stop s)
{
  return s == FROND_DROPLET_LEFT_LEAF ? "left-leaf" : s == FROND_DROPLET_HOLLOW ? "hollow" : "max-steps";
}

int cli_cmd_droplet(int argc, char **argv)
{
  cli_parser p;
  cli_parser_init(&p, SUB, argc, argv);
  const char *dir = NULL, *startfile = NULL;
  int nstarts = 12;
  double gs[3] = {0, 0, -1};
  int id;
  const char *value;
  while ((id = cli_next(&p, options, &value)) != CLI_END) {
    switch (id) {
    case CLI_ERROR: return CLI_EXIT_USAGE;
    case CLI_POSITIONAL:
      if (dir) return cli_usage_error(SUB, "one DIR only");
      dir = value;
      break;
    case OPT_START: startfile = value; break;
    case OPT_STARTS:
      if (cli_parse_int(value, &nstarts) || nstarts < 1 || nstarts > 10000)
        return cli_bad_value(SUB, "--starts: '%s' is not an integer in 1..10000", value);
      break;
    case OPT_GRAVITY: {
      int used = 0;
      if (sscanf(value, "%lf,%lf,%lf%n", &gs[0], &gs[1], &gs[2], &used) != 3 ||
          value[used] != '\0' || !isfinite(gs[0] + gs[1] + gs[2]) ||
          !(gs[0] * gs[0] + gs[1] * gs[1] + gs[2] * gs[2] > 0))
        return cli_bad_value(SUB, "--gravity: '%s' is not three finite numbers GX,GY,GZ, not all 0",
                             value);
      break;
    }
    case OPT_HELP: help(stdout); return CLI_EXIT_OK;
    default: break;
    }
  }
  if (!dir) return cli_usage_error(SUB, "no DIR given (the --out of frond leaf)");
  char path[4096];
  snprintf(path, sizeof path, "%s/report.json", dir);
  char *report = slurp(path);
  if (!report) {
    cli_error(SUB, "%s: %s", path, strerror(errno));
    return CLI_EXIT_FAIL;
  }
  int rc = CLI_EXIT_FAIL;
  frond_points *nodes = NULL, *starts = NULL;
  frond_mesh *mesh = NULL;
  frond_interp *part[3] = {NULL, NULL, NULL};
  double *rows = NULL;
  frond_index *tri = NULL, *pstart = NULL, nv = 0, nt = 0, *dtri = NULL;
  double *puvw = NULL, *duvw = NULL, *dnrm = NULL, *tuv = NULL, *te = NULL, *s0 = NULL, *dst = NULL;
  frond_error err;
  frond_error_clear(&err);
  double rot[9];
  char scheme[64] = "ct-rbf-local";
  const char *sp = strstr(report, "\"scheme\": \"");
  if (sp) sscanf(sp + 11, "%63[^\"]", scheme);
  if (!strstr(report, "\"coordinates\": \"plane\"") || json_numbers(report, "rotation", rot, 9) != 9) {
    cli_error(SUB, "%s: not a plane-frame frond leaf report (rerun frond leaf without --frame scanner)",
              path);
    goto done;
  }
  /* a parametric fit's nodes.txt holds s t u v w; a height field's u v w */
  const int par = strstr(report, "\"surface\": \"parametric\"") != NULL;
  snprintf(path, sizeof path, "%s/nodes.txt", dir);
  frond_index nn = 0, ntri = 0;
  if (par) {
    if (!(rows = cli_read_rows(SUB, path, 5, &nn, NULL, NULL))) goto done;
  } else {
    if (cli_read_points(SUB, &nodes, path, FROND_READ_XYF, 0) != CLI_EXIT_OK) goto done;
    nn = frond_points_count(nodes);
  }
  double *nst = malloc((size_t)(2 * nn + 2) * sizeof *nst), *col = malloc((size_t)(nn + 1) * sizeof *col);
  if (!nst || !col) {
    free(nst), free(col);
    cli_error(SUB, "out of memory");
    goto done;
  }
  for (frond_index i = 0; i < nn; i++) {
    nst[2 * i] = par ? rows[5 * i] : frond_points_xy(nodes)[2 * i];
    nst[2 * i + 1] = par ? rows[5 * i + 1] : frond_points_xy(nodes)[2 * i + 1];
  }
  snprintf(path, sizeof path, "%s/triangles.txt", dir);
  if (frond_mesh_read_triangles(path, nn, &ntri, &tri, &err) != FROND_OK) {
    cli_error(SUB, "%s", cli_message(&err, err.code));
    frond_error_clear(&err);
    free(nst), free(col);
    goto done;
  }
  frond_status mst = frond_mesh_from_triangles(&mesh, nn, nst, ntri, tri, &err);
  free(nst);
  if (mst != FROND_OK) {
    free(col);
    cli_error(SUB, "%s: %s", path, err.message);
    frond_error_clear(&err); /* said once: not again at done */
    goto done;
  }
  /* the same fits as frond leaf's: w, and u and v for a parametric surface */
  cli_blas_single_thread(1);
  int bad = 0;
  for (int c = par ? 0 : 2; c < 3 && !bad; c++) {
    for (frond_index i = 0; i < nn; i++) col[i] = par ? rows[5 * i + 2 + c] : frond_points_values(nodes)[i];
    bad = refit(dir, report, scheme, mesh, col, &part[c]);
  }
  free(col);
  if (bad) goto done;
  /* gravity into the plane frame: g_plane = R g_scanner */
  frond_droplet_options o;
  frond_droplet_defaults(&o);
  for (int k = 0; k < 3; k++) o.gravity[k] = rot[3 * k] * gs[0] + rot[3 * k + 1] * gs[1] + rot[3 * k + 2] * gs[2];
  frond_index ns = 0;
  if (startfile) {
    if (cli_read_points(SUB, &starts, startfile, FROND_READ_XY, 0) != CLI_EXIT_OK) goto done;
    ns = frond_points_count(starts);
    s0 = malloc((size_t)(2 * ns) * sizeof *s0);
    if (!s0) goto done;
    memcpy(s0, frond_points_xy(starts), (size_t)(2 * ns) * sizeof *s0);
  } else {
    /* spread over the leaf: triangle centroids at even steps */
    ns = nstarts < ntri ? nstarts : ntri;
    s0 = malloc((size_t)(2 * ns) * sizeof *s0);
    if (!s0) goto done;
    const double *xy = frond_mesh_xy(mesh);
    for (frond_index k = 0; k < ns; k++) {
      frond_index t = (frond_index)((k + 0.5) * (double)ntri / (double)ns);
      s0[2 * k] = (xy[2 * tri[3 * t]] + xy[2 * tri[3 * t + 1]] + xy[2 * tri[3 * t + 2]]) / 3;
      s0[2 * k + 1] = (xy[2 * tri[3 * t] + 1] + xy[2 * tri[3 * t + 1] + 1] + xy[2 * tri[3 * t + 2] + 1]) / 3;
    }
  }
  /* written beside its name and renamed when complete (cli_open_atomic) */
  snprintf(path, sizeof path, "%s/droplets.txt", dir);
  char tmp[sizeof path + 8];
  FILE *out = cli_open_atomic(SUB, path, tmp, sizeof tmp);
  if (!out) goto done;
  pstart = calloc((size_t)ns + 1, sizeof *pstart);
  if (!pstart) {
    fclose(out);
    remove(tmp);
    goto done;
  }
  fprintf(out, "# path u v w   (plane frame; gravity %g,%g,%g in the scanner frame)\n", gs[0], gs[1], gs[2]);
  for (frond_index k = 0; k < ns; k++) {
    frond_index np = 0;
    double *uvw = NULL;
    frond_droplet_stop stop = FROND_DROPLET_MAX_STEPS;
    frond_status st = frond_droplet_path_surface((const frond_interp *const *)part, s0 + 2 * k, &o,
                                                 &np, &uvw, &stop, &err);
    pstart[k + 1] = pstart[k];
    if (st < 0) {
      cli_warning(SUB, "start %lld (%g, %g): %s", (long long)k + 1, s0[2 * k], s0[2 * k + 1], err.message);
      continue;
    }
    double len = 0;
    for (frond_index j = 1; j < np; j++) {
      double d[3] = {uvw[3 * j] - uvw[3 * j - 3], uvw[3 * j + 1] - uvw[3 * j - 2], uvw[3 * j + 2] - uvw[3 * j - 1]};
      len += sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    }
    fprintf(out, "# path %lld: %lld points, length %.6g, %s\n", (long long)k + 1, (long long)np, len, stop_name(stop));
    for (frond_index j = 0; j < np; j++) {
      fprintf(out, "%lld ", (long long)k + 1);
      cli_put_row(out, 3, uvw + 3 * j);
    }
    printf("path %lld: from (%.4g, %.4g) to (%.4g, %.4g), length %.4g, %s\n", (long long)k + 1,
           uvw[0], uvw[1], uvw[3 * np - 3], uvw[3 * np - 2], len, stop_name(stop));
    double *grown = realloc(puvw, (size_t)(3 * (pstart[k] + np)) * sizeof *grown);
    if (!grown) {
      free(uvw);
      fclose(out);
      remove(tmp);
      goto done;
    }
    puvw = grown;
    memcpy(puvw + 3 * pstart[k], uvw, (size_t)(3 * np) * sizeof *uvw);
    pstart[k + 1] = pstart[k] + np;
    free(uvw);
  }
  if (cli_close_atomic(SUB, out, tmp, path) != CLI_EXIT_OK) goto done;
  /* redraw leaf.png with the paths */
  if (frond_picture_available()) {
    if (frond_surface_display_parts((const frond_interp *const *)part, 6, &nv, &duvw, &dnrm,
                                    par ? &dst : NULL, &nt, &dtri, &err) != FROND_OK)
      goto done;
    snprintf(path, sizeof path, "%s/points.txt", dir);
    frond_index ntest = 0, m = 0;
    /* u v w_data w_fit tested s t u_near v_near w_near distance */
    double *v = cli_read_rows(SUB, path, 11, &m, NULL, NULL);
    if (v) {
      tuv = malloc((size_t)(2 * m + 1) * sizeof *tuv);
      te = malloc((size_t)(m + 1) * sizeof *te);
      if (tuv && te)
        for (frond_index i = 0; i < m; i++) {
          const double *r = v + 11 * i;
          if (r[4] != 1) continue;
          tuv[2 * ntest] = par ? r[5] : r[0], tuv[2 * ntest + 1] = par ? r[6] : r[1];
          te[ntest++] = par ? -r[10] : r[3] - r[2];
        }
      free(v);
    }
    frond_leaf_picture pic = {0};
    pic.nvertices = nv, pic.uvw = duvw, pic.normals = dnrm, pic.ntriangles = nt, pic.triangles = dtri;
    pic.ntested = ntest, pic.tested_uv = tuv, pic.tested_error = te;
    pic.npaths = ns, pic.path_start = pstart, pic.path_uvw = puvw;
    pic.title = "droplet paths (steepest descent under gravity)";
    pic.height_label = "height w";
    pic.error_label = par ? "surface - scan, along the normal" : "fit - scan";
    pic.domain_uv = dst;
    pic.domain_label = par ? "flattened leaf (s, t)" : NULL;
    pic.curl_view = par;
    snprintf(path, sizeof path, "%s/leaf.png", dir);
    if (frond_leaf_picture_write(path, &pic, 1600, 800, &err) != FROND_OK) {
      cli_error(SUB, "%s", err.message);
      goto done;
    }
  }
  rc = CLI_EXIT_OK;
done:
  if (rc != CLI_EXIT_OK && err.message[0] && !part[2]) cli_error(SUB, "%s", err.message);
  free(report), free(tri), free(puvw), free(pstart), free(duvw), free(dnrm), free(dtri), free(dst);
  free(rows);
  free(tuv), free(te), free(s0);
  frond_points_destroy(&nodes);
  frond_points_destroy(&starts);
  for (int c = 0; c < 3; c++) frond_interp_destroy(&part[c]);
  frond_mesh_destroy(&mesh);
  return rc;
}
