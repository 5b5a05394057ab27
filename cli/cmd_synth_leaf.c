/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond synth-leaf: write a synthetic leaf scan (x y z lines) and, on
 * request, the noiseless points it was made from. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static const char *const SUB = "synth-leaf";

enum {
  OPT_POINTS = 1,
  OPT_LENGTH,
  OPT_WIDTH,
  OPT_FOLD,
  OPT_BEND,
  OPT_CURL,
  OPT_WAVE,
  OPT_WAVES,
  OPT_UNDULATION,
  OPT_NOISE,
  OPT_OUTLIERS,
  OPT_PETIOLE,
  OPT_TILT,
  OPT_SEED,
  OPT_OUT,
  OPT_TRUTH,
  OPT_HELP
};

static const cli_option options[] = {
  {"points", 0, 1, OPT_POINTS},
  {"length", 0, 1, OPT_LENGTH},
  {"width", 0, 1, OPT_WIDTH},
  {"fold", 0, 1, OPT_FOLD},
  {"bend", 0, 1, OPT_BEND},
  {"curl", 0, 1, OPT_CURL},
  {"wave", 0, 1, OPT_WAVE},
  {"waves", 0, 1, OPT_WAVES},
  {"undulation", 0, 1, OPT_UNDULATION},
  {"noise", 0, 1, OPT_NOISE},
  {"outliers", 0, 1, OPT_OUTLIERS},
  {"petiole", 0, 1, OPT_PETIOLE},
  {"tilt", 0, 1, OPT_TILT},
  {"seed", 0, 1, OPT_SEED},
  {"out", 'o', 1, OPT_OUT},
  {"truth", 0, 1, OPT_TRUTH},
  {"help", 'h', 0, OPT_HELP},
  {NULL, 0, 0, 0},
};

static void help(FILE *f)
{
  frond_synth_leaf_options d;
  frond_synth_leaf_defaults(&d);
  fprintf(f,
          "usage: frond synth-leaf [options] [--out FILE] [--truth FILE]\n"
          "\n"
          "Write a virtual line-scanner scan of one leaf with a known true surface: an\n"
          "ovate blade with a wavy margin, folded along the midrib, bent, gently\n"
          "undulating, optionally rolled around its midrib, with normal noise, a few\n"
          "gross outliers and an optional petiole, moved by a random rigid motion into\n"
          "scanner coordinates.  Output: comment lines starting with '#' (seed, points,\n"
          "sigma, the blade's true surface area true_area in mm^2, the options), then one\n"
          "\"x y z\" line per point.  The same seed gives the same scan.\n"
          "\n"
          "options (defaults in brackets):\n"
          "  --points N       scan points on the blade, 100..10^7 [%lld]\n"
          "  --length MM      blade length [%g]\n"
          "  --width MM       blade width at its widest [%g]\n"
          "  --fold F         rise of the margin per unit distance from the midrib [%g]\n"
          "  --bend K         curvature along the midrib, 1/mm [%g]\n"
          "  --curl R         roll the blade around its midrib with radius R mm, 0 for none [%g]\n"
          "  --wave A         margin wave amplitude, fraction of the half-width, 0..0.5 [%g]\n"
          "  --waves N        margin waves along each side, 0..1000 [%d]\n"
          "  --undulation MM  amplitude of the random surface undulation [%g]\n"
          "  --noise S        noise sigma as a fraction of the height range, 0..0.2 [%g]\n"
          "  --outliers N     gross outliers, 0..10^7 [%lld]\n"
          "  --petiole MM     petiole length, 0 for none [%g]\n"
          "  --tilt DEG       tilt of the leaf plane in the scanner frame, -90..90 [%g]\n"
          "  --seed N         random seed, 0..2^64-1 [%" PRIu64 "]\n"
          "  -o, --out FILE   write the scan to FILE ('-': standard output, the default)\n"
          "  --truth FILE     write the noiseless point of each scan point, in the same\n"
          "                   order (\"nan nan nan\" for the outliers)\n"
          "  -h, --help       print this help\n",
          (long long)d.points, d.length, d.width, d.fold, d.bend, d.curl, d.wave, d.waves,
          d.undulation, d.noise, (long long)d.outliers, d.petiole, d.tilt, d.seed);
}

/* A decimal uint64 and nothing else (strtoull would accept "-1" and blanks). */
static int parse_seed(const char *text, uint64_t *out)
{
  if (!text || !*text) return -1;
  for (const char *c = text; *c; c++)
    if (*c < '0' || *c > '9') return -1;
  errno = 0;
  char *end;
  unsigned long long v = strtoull(text, &end, 10);
  if (*end != '\0' || errno == ERANGE) return -1;
  *out = (uint64_t)v;
  return 0;
}

static int get_double(const char *opt, const char *text, double *out)
{
  if (cli_parse_double(text, out) != 0)
    return cli_bad_value(SUB, "%s must be a finite number, got '%s'", opt, text);
  return CLI_EXIT_OK;
}

static int get_int(const char *opt, const char *text, int lo, int hi, int *out)
{
  if (cli_parse_int(text, out) != 0 || *out < lo || *out > hi)
    return cli_bad_value(SUB, "%s must be an integer from %d to %d, got '%s'", opt, lo, hi, text);
  return CLI_EXIT_OK;
}

typedef struct synth_args {
  frond_synth_leaf_options o;
  const char *out, *truth;
} synth_args;

/* Parse and range-check the command line; returns -1 to go on, else an exit
 * status.  Ranges are those of frond_synth_leaf, checked here too so that a
 * bad value names its option. */
static int parse_args(int argc, char **argv, synth_args *a)
{
  cli_parser p;
  const char *v;
  int id, rc, iv;
  frond_synth_leaf_options *o = &a->o;
  cli_parser_init(&p, SUB, argc, argv);
  while ((id = cli_next(&p, options, &v)) != CLI_END) {
    rc = CLI_EXIT_OK;
    switch (id) {
    case CLI_ERROR: return CLI_EXIT_USAGE;
    case CLI_POSITIONAL: return cli_usage_error(SUB, "unexpected argument '%s'", v);
    case OPT_POINTS:
      if (!(rc = get_int("--points", v, 100, 10000000, &iv))) o->points = iv;
      break;
    case OPT_LENGTH:
      if (!(rc = get_double("--length", v, &o->length)) && !(o->length > 0 && o->length <= 1e6))
        rc = cli_bad_value(SUB, "--length must be in (0, 1e6] mm, got '%s'", v);
      break;
    case OPT_WIDTH:
      if (!(rc = get_double("--width", v, &o->width)) && !(o->width > 0 && o->width <= 1e6))
        rc = cli_bad_value(SUB, "--width must be in (0, 1e6] mm, got '%s'", v);
      break;
    case OPT_FOLD: rc = get_double("--fold", v, &o->fold); break;
    case OPT_BEND: rc = get_double("--bend", v, &o->bend); break;
    case OPT_CURL:
      if (!(rc = get_double("--curl", v, &o->curl)) && !(o->curl >= 0))
        rc = cli_bad_value(SUB, "--curl must be a radius >= 0 mm (0: no roll), got '%s'", v);
      break;
    case OPT_WAVE:
      if (!(rc = get_double("--wave", v, &o->wave)) && !(o->wave >= 0 && o->wave <= 0.5))
        rc = cli_bad_value(SUB, "--wave must be in [0, 0.5], got '%s'", v);
      break;
    case OPT_WAVES: rc = get_int("--waves", v, 0, 1000, &o->waves); break;
    case OPT_UNDULATION:
      if (!(rc = get_double("--undulation", v, &o->undulation)) && !(o->undulation >= 0))
        rc = cli_bad_value(SUB, "--undulation must be >= 0, got '%s'", v);
      break;
    case OPT_NOISE:
      if (!(rc = get_double("--noise", v, &o->noise)) && !(o->noise >= 0 && o->noise <= 0.2))
        rc = cli_bad_value(SUB, "--noise must be in [0, 0.2], got '%s'", v);
      break;
    case OPT_OUTLIERS:
      if (!(rc = get_int("--outliers", v, 0, 10000000, &iv))) o->outliers = iv;
      break;
    case OPT_PETIOLE:
      if (!(rc = get_double("--petiole", v, &o->petiole)) && !(o->petiole >= 0))
        rc = cli_bad_value(SUB, "--petiole must be >= 0, got '%s'", v);
      break;
    case OPT_TILT:
      if (!(rc = get_double("--tilt", v, &o->tilt)) && !(o->tilt >= -90 && o->tilt <= 90))
        rc = cli_bad_value(SUB, "--tilt must be in [-90, 90] degrees, got '%s'", v);
      break;
    case OPT_SEED:
      if (parse_seed(v, &o->seed) != 0)
        rc = cli_bad_value(SUB, "--seed must be an integer from 0 to 2^64-1, got '%s'", v);
      break;
    case OPT_OUT: a->out = v; break;
    case OPT_TRUTH: a->truth = v; break;
    case OPT_HELP: help(stdout); return CLI_EXIT_OK;
    default: return cli_usage_error(SUB, "internal error: option id %d", id);
    }
    if (rc) return rc;
  }
  if (a->out && a->truth && strcmp(a->out, "-") != 0 && strcmp(a->truth, "-") != 0 &&
      cli_same_file(a->out, a->truth))
    return cli_usage_error(SUB, "--out %s and --truth %s name the same file", a->out, a->truth);
  if (a->truth && strcmp(a->truth, "-") == 0 && (!a->out || strcmp(a->out, "-") == 0))
    return cli_usage_error(SUB, "--out and --truth cannot both be standard output");
  return -1;
}

static void put3(FILE *f, const double *p)
{
  cli_put_row(f, 3, p);
}

static int write_points(const char *path, const char *what, const frond_synth_leaf_options *o,
                        frond_index n, const double *p, double sigma, double area)
{
  int is_stdout = !path || strcmp(path, "-") == 0;
  const char *name = is_stdout ? "<stdout>" : path;
  char tmp[4200];
  FILE *f = is_stdout ? stdout : cli_open_atomic(SUB, path, tmp, sizeof tmp);
  if (!f) return CLI_EXIT_FAIL;
  fprintf(f,
          "# frond synth-leaf seed=%" PRIu64 " points=%lld sigma=%.9g true_area=%.10g "
          "outliers=%lld n=%lld%s\n",
          o->seed, (long long)o->points, sigma, area, (long long)o->outliers, (long long)n, what);
  fprintf(f,
          "# length=%.9g width=%.9g fold=%.9g bend=%.9g curl=%.9g wave=%.9g waves=%d "
          "undulation=%.9g noise=%.9g petiole=%.9g tilt=%.9g\n",
          o->length, o->width, o->fold, o->bend, o->curl, o->wave, o->waves, o->undulation,
          o->noise, o->petiole, o->tilt);
  for (frond_index i = 0; i < n; i++) put3(f, p + 3 * i);
  return is_stdout ? cli_close_output(SUB, f, name) : cli_close_atomic(SUB, f, tmp, path);
}

int cli_cmd_synth_leaf(int argc, char **argv)
{
  synth_args a;
  memset(&a, 0, sizeof a);
  frond_synth_leaf_defaults(&a.o);
  int rc = parse_args(argc, argv, &a);
  if (rc >= 0) return rc;

  frond_index n = 0;
  double *xyz = NULL, *truth = NULL, sigma = 0, area = 0;
  frond_error err;
  frond_error_clear(&err);
  /* the area first: it checks the options as the scan does, and costs less;
   * a warning (a shape too wavy for its quadrature's budget) is passed on */
  frond_status st = frond_synth_leaf_area(&a.o, &area, &err);
  if (st > 0) cli_warning(SUB, "%s", cli_message(&err, st));
  if (st >= 0) {
    frond_error_clear(&err);
    st = frond_synth_leaf(&a.o, &n, &xyz, &truth, &sigma, &err);
  }
  if (st < 0) {
    cli_error(SUB, "%s", cli_message(&err, st));
    return st == FROND_ERR_INVALID ? CLI_EXIT_USAGE : CLI_EXIT_FAIL;
  }
  cli_buffer_stdout();
  rc = write_points(a.out, "", &a.o, n, xyz, sigma, area);
  if (rc == CLI_EXIT_OK && a.truth)
    rc = write_points(a.truth, " truth", &a.o, n, truth, sigma, area);
  free(xyz);
  free(truth);
  return rc;
}
