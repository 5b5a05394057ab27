/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond leaf: a leaf scan to a measured, pictured C1 surface. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"

static const char *const SUB = "leaf";

enum {
  OPT_OUT = 1,
  OPT_SCHEME,
  OPT_VALUES,
  OPT_BOUNDARY,
  OPT_ALPHA,
  OPT_NODES,
  OPT_EDGE,
  OPT_NODE_FRACTION,
  OPT_MAX_FRACTION,
  OPT_TOLERANCE,
  OPT_GUIDE,
  OPT_PETIOLE,
  OPT_OUTLIERS,
  OPT_SMOOTH_K,
  OPT_FOLD_MAX,
  OPT_OUTLIERS_MAX,
  OPT_PETIOLE_MAX,
  OPT_SURFACE,
  OPT_OPTION,
  OPT_FRAME,
  OPT_TRUTH,
  OPT_VERBOSE,
  OPT_QUIET,
  OPT_HELP
};

static const cli_option options[] = {
  {"out", 'o', 1, OPT_OUT},
  {"scheme", 0, 1, OPT_SCHEME},
  {"values", 0, 1, OPT_VALUES},
  {"boundary", 0, 1, OPT_BOUNDARY},
  {"alpha", 0, 1, OPT_ALPHA},
  {"nodes", 0, 1, OPT_NODES},
  {"edge", 0, 1, OPT_EDGE},
  {"node-fraction", 0, 1, OPT_NODE_FRACTION},
  {"max-fraction", 0, 1, OPT_MAX_FRACTION},
  {"tolerance", 0, 1, OPT_TOLERANCE},
  {"guide", 0, 1, OPT_GUIDE},
  {"petiole", 0, 1, OPT_PETIOLE},
  {"outliers", 0, 1, OPT_OUTLIERS},
  {"smooth-k", 0, 1, OPT_SMOOTH_K},
  {"fold-max", 0, 1, OPT_FOLD_MAX},
  {"outliers-max", 0, 1, OPT_OUTLIERS_MAX},
  {"petiole-max", 0, 1, OPT_PETIOLE_MAX},
  {"surface", 0, 1, OPT_SURFACE},
  {"option", 0, 1, OPT_OPTION},
  {"frame", 0, 1, OPT_FRAME},
  {"truth", 0, 1, OPT_TRUTH},
  {"verbose", 'v', 0, OPT_VERBOSE},
  {"quiet", 'q', 0, OPT_QUIET},
  {"help", 'h', 0, OPT_HELP},
  {NULL, 0, 0, 0},
};

static void help(FILE *f)
{
  fprintf(f,
          "usage: frond leaf SCAN --out DIR [options]\n"
          "\n"
          "Fit a C1 surface to a laser scan of one leaf and measure it, as in the seed\n"
          "paper: clean the scan, rotate it into its least-squares plane, find its\n"
          "outline, choose triangulation nodes among the scan points (at most 10%%),\n"
          "give them values, fit a Clough-Tocher scheme, and test the surface on every\n"
          "scan point that is not a node.  SCAN: x y z text (extra columns ignored) or\n"
          "PLY (ASCII or binary), - for standard input.  Prints the seed's Table 1\n"
          "figures; writes into DIR (created if missing): report.json, points.txt\n"
          "(u v w_data w_fit tested s t u_near v_near w_near distance), nodes.txt,\n"
          "triangles.txt, outline.txt, surface.ply, surface.vtu and leaf.png.\n"
          "\n"
          "options (defaults in brackets):\n"
          "  -o, --out DIR        the output directory (required; created if missing)\n"
          "  --scheme NAME        ct-rbf-local | ct-rbf-global | ct-nielson | ct-lsq | linear\n"
          "                       [ct-rbf-local]\n"
          "  --values smooth|raw  node heights: a robust local quadratic fit of the\n"
          "                       neighbouring scan points, or the seed's raw heights [smooth]\n"
          "  --boundary concave|convex|FILE\n"
          "                       outline: concave (alpha shape), the convex hull, or given\n"
          "                       points (x y z scanner or u v plane coordinates, in order\n"
          "                       along the margin), snapped to scan points [concave]\n"
          "  --alpha X            concave outline: longest boundary edge kept, in mean\n"
          "                       spacings [4]\n"
          "  --nodes gmsh|greedy|auto\n"
          "                       a Gmsh quality mesh snapped to scan points (the seed's\n"
          "                       EasyMesh route), or greedy error-driven insertion [auto:\n"
          "                       gmsh when built in]\n"
          "  --edge H             target edge length, plane units [from --node-fraction]\n"
          "  --node-fraction F    share of the points to use as nodes [0.09]\n"
          "  --max-fraction F     hard cap on that share [0.10]\n"
          "  --tolerance T        greedy: stop when every error is below T [0]\n"
          "  --guide none|u|v     the seed's guide line through the centre [none]\n"
          "  --petiole trim|keep  cut the petiole off the blade before fitting (a stalk of\n"
          "                       nearly constant width that an opening of the outline cuts\n"
          "                       off; a tapering tip is no stalk) or keep it [trim]\n"
          "  --petiole-max F      largest share of the points the trim may cut; past it\n"
          "                       the run stops [0.15]\n"
          "  --outliers S|off     gross-outlier threshold in robust sigmas: points off their\n"
          "                       neighbours' surface by S sigmas, or with no neighbour\n"
          "                       within S spacings [8]\n"
          "  --outliers-max F     largest share of the points the outlier test may remove;\n"
          "                       past it the run stops [0.02]\n"
          "  --smooth-k K         neighbours of a smoothed node value [60]\n"
          "  --surface auto|height|parametric\n"
          "                       the fit: a height field w(u, v) over the plane, or u, v\n"
          "                       and w each fitted over the flattened leaf (s, t), for\n"
          "                       leaves that curl or fold [auto: parametric when more\n"
          "                       than --fold-max of the points fold]\n"
          "  --fold-max F         largest share of folded points a height field takes\n"
          "                       [0.05]\n"
          "  --option KEY=VALUE   any leaf option (noise.k, ...) or fit.KEY for the scheme\n"
          "                       (fit.local.neighbors=6, fit.shape=franke, ...)\n"
          "  --frame plane|scanner coordinates of the written files [plane]\n"
          "  --truth FILE         the noiseless points of a synthetic scan (frond synth-leaf\n"
          "                       --truth): also report the RMS error against the truth\n"
          "  -v, --verbose        time every step on stderr (steps over 1 s always are)\n"
          "  -q, --quiet          print nothing on stdout\n"
          "  -h, --help           print this help\n"
          "\n"
          "A scan that folds over its plane (a curled leaf; the share of its points that\n"
          "fold is measured before any point is removed) is flattened by an as-rigid-as-\n"
          "possible map and fitted as a parametric surface; --surface height refuses it\n"
          "instead.  Then the errors are distances along the surface's normal, the\n"
          "outline, nodes and triangles lie in (s, t), and points.txt gives each point's\n"
          "nearest surface point.  Refusals are printed on stderr, --quiet or not.  Exit status: 0 done, 1 bad input or\n"
          "failure, 2 usage.\n");
}

typedef struct progress_ctx {
  int verbose;
} progress_ctx;

static void progress(void *ctx, const char *step, int done, double seconds)
{
  const progress_ctx *p = ctx;
  if (done && (p->verbose || seconds > 1.0)) cli_note(SUB, "%-8s %.2f s", step, seconds);
}

/* Given boundary points: 2 columns are plane coordinates (u v), 3 or more
 * scanner coordinates (x y z, or a PLY file). */
static int set_boundary(frond_leaf *L, const char *path)
{
  FILE *f = fopen(path, "r");
  if (!f) {
    cli_error(SUB, "%s: %s", path, strerror(errno));
    return CLI_EXIT_FAIL;
  }
  int plane = cli_count_columns(f) == 2;
  fclose(f);
  frond_points *bp = NULL;
  frond_index n = 0;
  double *b = NULL;
  frond_error err;
  frond_error_clear(&err);
  if (plane) {
    if (cli_read_points(SUB, &bp, path, FROND_READ_XY, 0) != CLI_EXIT_OK) return CLI_EXIT_FAIL;
    n = frond_points_count(bp);
  } else if (frond_scan_read(path, &n, &b, &err) != FROND_OK) {
    cli_error(SUB, "%s", cli_message(&err, err.code));
    return CLI_EXIT_FAIL;
  }
  frond_status st = frond_leaf_set_boundary(L, n, plane ? 2 : 3, plane ? frond_points_xy(bp) : b);
  if (st != FROND_OK) cli_error(SUB, "%s: %s", path, frond_leaf_last_message(L));
  frond_points_destroy(&bp);
  free(b);
  return st == FROND_OK ? CLI_EXIT_OK : CLI_EXIT_FAIL;
}

/* leaf option name for each option id that maps onto one */
static const char *leaf_key(int id)
{
  switch (id) {
  case OPT_SCHEME: return "scheme";
  case OPT_VALUES: return "values";
  case OPT_ALPHA: return "alpha";
  case OPT_NODES: return "nodes";
  case OPT_EDGE: return "edge";
  case OPT_NODE_FRACTION: return "node_fraction";
  case OPT_MAX_FRACTION: return "max_fraction";
  case OPT_TOLERANCE: return "tolerance";
  case OPT_GUIDE: return "guide";
  case OPT_OUTLIERS: return "outliers";
  case OPT_SMOOTH_K: return "smooth.k";
  case OPT_FOLD_MAX: return "fold.max";
  case OPT_OUTLIERS_MAX: return "outliers.max";
  case OPT_PETIOLE_MAX: return "petiole.max";
  case OPT_SURFACE: return "surface";
  default: return NULL;
  }
}

static void print_table(const frond_leaf_report *R, const char *scheme, int raw, double truth_rms,
                        double sigma)
{
  printf("scheme                %s (%s values)\n", scheme, raw ? "raw" : "smooth");
  if (R->parametric)
    printf("surface               parametric over the flattened leaf (area distortion %.3f, "
           "angle %.3f; medians)\n",
           R->area_distortion, R->angle_distortion);
  else
    printf("surface               height field over the plane\n");
  printf("fold fraction         %.4f (steeper than 60 degrees: %.4f)\n", R->fold_fraction,
         R->steep_fraction);
  printf("scaled RMS            %.5f\n", R->scaled_rms);
  printf("scaled maximum error  %.5f\n", R->scaled_max);
  printf("noise floor (scaled)  %.5f\n", R->noise_floor);
  printf("distance to surface   %.4g robust RMS, %.3f noise floors (RMS %.4g; %.1f%% of the points\n"
         "                      beyond 5 floors)\n",
         R->distance_robust, R->distance_robust / R->noise_normal, R->distance_rms,
         100 * R->far_share);
  printf("boundary points       %lld\n", (long long)R->boundary_points);
  printf("points tested         %lld\n", (long long)R->points_tested);
  printf("triangulation points  %lld\n", (long long)R->triangulation_points);
  printf("outside points        %lld\n", (long long)R->outside_points);
  printf("triangles             %lld\n", (long long)R->triangles);
  printf("duplicates removed    %lld\n", (long long)R->duplicates_removed);
  printf("outliers removed      %lld\n", (long long)R->outliers_removed);
  printf("  of them isolated    %lld\n", (long long)R->isolated_removed);
  printf("petiole points        %lld\n", (long long)R->petiole_removed);
  printf("surface area          %.6g\n", R->surface_area);
  printf("%s%.6g\n", R->parametric ? "domain area           " : "projected area        ",
         R->projected_area);
  printf("  with the margin     %.6g surface, %.6g %s (the edge %.3g beyond the outline)\n",
         R->surface_area_margin, R->projected_area_margin, R->parametric ? "domain" : "projected",
         R->margin_gap);
  if (isfinite(truth_rms)) {
    printf("RMS vs truth          %.6g", truth_rms);
    if (sigma > 0) printf(" (%.3f sigma)", truth_rms / sigma);
    printf("\n");
    printf("distance to truth     %.6g RMS", R->truth_distance);
    if (sigma > 0) printf(" (%.3f sigma)", R->truth_distance / sigma);
    printf("\n");
  }
}

int cli_cmd_leaf(int argc, char **argv)
{
  cli_parser p;
  cli_parser_init(&p, SUB, argc, argv);
  const char *scan = NULL, *out = NULL, *boundary = NULL, *frame = "plane", *truth = NULL;
  int verbose = 0, quiet = 0;
  frond_leaf *L = NULL;
  frond_error err;
  frond_error_clear(&err);
  if (frond_leaf_create(&L, &err) != FROND_OK) {
    cli_error(SUB, "%s", err.message);
    return CLI_EXIT_FAIL;
  }
  int rc = CLI_EXIT_OK, id;
  const char *value;
  while ((id = cli_next(&p, options, &value)) != CLI_END) {
    if (id == CLI_ERROR) {
      rc = CLI_EXIT_USAGE;
      goto done;
    }
    const char *key = leaf_key(id);
    if (key) {
      if (frond_leaf_set_option(L, key, value) != FROND_OK) {
        rc = cli_bad_value(SUB, "--%s: %s", p.current ? p.current + 2 : key, frond_leaf_last_message(L));
        goto done;
      }
      continue;
    }
    switch (id) {
    case CLI_POSITIONAL:
      if (scan) {
        rc = cli_usage_error(SUB, "one SCAN only ('%s' and '%s')", scan, value);
        goto done;
      }
      scan = value;
      break;
    case OPT_OUT: out = value; break;
    case OPT_BOUNDARY: boundary = value; break;
    case OPT_PETIOLE:
      if (strcmp(value, "trim") && strcmp(value, "keep")) {
        rc = cli_bad_value(SUB, "--petiole: '%s' is not trim or keep", value);
        goto done;
      }
      frond_leaf_set_option(L, "petiole", value[0] == 't' ? "1" : "0");
      break;
    case OPT_FRAME:
      if (strcmp(value, "plane") && strcmp(value, "scanner")) {
        rc = cli_bad_value(SUB, "--frame: '%s' is not plane or scanner", value);
        goto done;
      }
      frame = value;
      break;
    case OPT_TRUTH: truth = value; break;
    case OPT_OPTION: {
      const char *eq = strchr(value, '=');
      if (!eq || eq == value) {
        rc = cli_usage_error(SUB, "--option wants KEY=VALUE, not '%s'", value);
        goto done;
      }
      char k[128];
      size_t len = (size_t)(eq - value);
      if (len >= sizeof k) len = sizeof k - 1;
      memcpy(k, value, len);
      k[len] = 0;
      if (frond_leaf_set_option(L, k, eq + 1) != FROND_OK) {
        /* the library's "option KEY: ..." would repeat what this line names */
        const char *m = frond_leaf_last_message(L);
        size_t kl = strlen(k);
        if (!strncmp(m, "option ", 7) && !strncmp(m + 7, k, kl) && !strncmp(m + 7 + kl, ": ", 2))
          m += 7 + kl + 2;
        rc = cli_bad_value(SUB, "--option %s: %s", value, m);
        goto done;
      }
      break;
    }
    case OPT_VERBOSE: verbose = 1; break;
    case OPT_QUIET: quiet = 1; break;
    case OPT_HELP:
      help(stdout);
      goto done;
    default: break;
    }
  }
  if (!scan) {
    rc = cli_usage_error(SUB, "no SCAN given");
    goto done;
  }
  if (!out) {
    rc = cli_usage_error(SUB, "no --out DIR given");
    goto done;
  }
  /* no output may be one of the inputs, by whatever name they are given
   * (nor the earlier run's droplets.txt, which the writer removes) */
  const char *const *outputs = frond_leaf_output_files();
  for (int k = 0; k == 0 || outputs[k - 1]; k++) {
    const char *name = outputs[k] ? outputs[k] : "droplets.txt";
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", out, name);
    const char *inputs[3] = {scan, truth, boundary};
    for (int i = 0; i < 3; i++)
      if (inputs[i] && strcmp(inputs[i], "-") != 0 && cli_same_file(inputs[i], path)) {
        rc = cli_usage_error(SUB, "--out %s would overwrite the input %s (as %s)", out,
                             inputs[i], name);
        goto done;
      }
  }
  if (boundary) {
    if (!strcmp(boundary, "concave") || !strcmp(boundary, "convex")) {
      frond_leaf_set_option(L, "boundary", boundary);
    } else {
      if ((rc = set_boundary(L, boundary)) != CLI_EXIT_OK) goto done;
    }
  }
  double t0 = cli_seconds();
  frond_index n = 0;
  double *xyz = NULL;
  frond_status rst = strcmp(scan, "-") == 0
                         ? frond_scan_read_stream(stdin, "<stdin>", &n, &xyz, &err)
                         : frond_scan_read(scan, &n, &xyz, &err);
  if (rst != FROND_OK) {
    cli_error(SUB, "%s", cli_message(&err, err.code));
    rc = CLI_EXIT_FAIL;
    goto done;
  }
  if (verbose) cli_note(SUB, "read %lld points in %.2f s", (long long)n, cli_seconds() - t0);
  /* the patches are small dense systems: one BLAS thread (see cli.h) */
  cli_blas_single_thread(1);
  progress_ctx pc = {verbose};
  frond_leaf_set_progress(L, progress, &pc);
  frond_status st = frond_leaf_run(L, n, xyz);
  if (st < 0) {
    cli_error(SUB, "%s: %s", scan, frond_leaf_last_message(L));
    free(xyz);
    rc = CLI_EXIT_FAIL;
    goto done;
  }
  if (st > 0) cli_warning(SUB, "%s", frond_leaf_last_message(L));
  double truth_rms = NAN, sigma = NAN;
  if (truth) {
    frond_index nt = 0;
    double *tp = NULL;
    /* the truth of a synthetic scan: nan for its outliers, sigma in its header */
    if (!(tp = cli_read_rows(SUB, truth, 3, &nt, "sigma", &sigma))) {
      rc = CLI_EXIT_FAIL;
      free(xyz);
      goto done;
    }
    frond_index used = 0;
    if (frond_leaf_truth_rms(L, nt, tp, sigma, &truth_rms, &used) != FROND_OK) {
      cli_error(SUB, "%s: %s", truth, frond_leaf_last_message(L));
      free(tp);
      free(xyz);
      rc = CLI_EXIT_FAIL;
      goto done;
    }
    free(tp);
  }
  free(xyz);
  if ((rc = cli_make_dir(SUB, out)) != CLI_EXIT_OK) goto done;
  double tw = cli_seconds();
  if (frond_leaf_write(L, out, !strcmp(frame, "scanner")) != FROND_OK) {
    cli_error(SUB, "%s", frond_leaf_last_message(L));
    rc = CLI_EXIT_FAIL;
    goto done;
  }
  double dt = cli_seconds() - tw;
  if (verbose || dt > 1.0) cli_note(SUB, "%-8s %.2f s", "write", dt);
  if (!quiet) {
    const frond_leaf_report *R = frond_leaf_report_of(L);
    print_table(R, R->scheme, R->raw_values, truth_rms, sigma);
    printf("outputs in            %s\n", out);
  }
  if (verbose) cli_note(SUB, "total %.2f s", cli_seconds() - t0);
done:
  frond_leaf_destroy(&L);
  return rc;
}
