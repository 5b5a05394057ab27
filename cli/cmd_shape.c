/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond shape: run one shape-parameter strategy on DATA and print the chosen
 * c as the last token of one line. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static const char *const SUB = "shape";

enum {
  OPT_STRATEGY = 1,
  OPT_KERNEL,
  OPT_DEGREE,
  OPT_SOLVER,
  OPT_NORM,
  OPT_CMIN,
  OPT_CMAX,
  OPT_SCAN,
  OPT_SITES,
  OPT_TSVD_TOL,
  OPT_CURVE,
  OPT_MERGE,
  OPT_VERBOSE,
  OPT_HELP
};

static const cli_option options[] = {
  {"strategy", 0, 1, OPT_STRATEGY},
  {"kernel", 0, 1, OPT_KERNEL},
  {"degree", 0, 1, OPT_DEGREE},
  {"solver", 0, 1, OPT_SOLVER},
  {"norm", 0, 1, OPT_NORM},
  {"cmin", 0, 1, OPT_CMIN},
  {"cmax", 0, 1, OPT_CMAX},
  {"scan", 0, 1, OPT_SCAN},
  {"sites", 0, 1, OPT_SITES},
  {"tsvd-tol", 0, 1, OPT_TSVD_TOL},
  {"curve", 0, 1, OPT_CURVE},
  {"merge-duplicates", 0, 0, OPT_MERGE},
  {"verbose", 'v', 0, OPT_VERBOSE},
  {"help", 'h', 0, OPT_HELP},
  {NULL, 0, 0, 0},
};

/* Room for the cost curve: a coarse scan plus Brent's refinement is well
 * under this; a longer curve is cut, which --curve users can live with. */
#define CURVE_CAPACITY 4096

static void help(FILE *f)
{
  fprintf(f, "usage: frond shape [--strategy NAME] [options] DATA\n"
             "\n"
             "Choose the kernel length scale c for DATA and print one line whose last token\n"
             "is c: \"rippa mq cost 0.00123 c 0.0823\" or \"franke c 0.125\".\n"
             "DATA rows are x y f (rippa) or x y [f ...] (franke, hardy).\n"
             "\n"
             "strategies (--strategy, default rippa):\n");
  for (int i = 0; frond_shape_at(i); i++) {
    const frond_shape *s = frond_shape_at(i);
    if (s == frond_shape_fixed) continue;
    fprintf(f, "  %-10s %s\n", s->name, s->description ? s->description : "");
  }
  fprintf(f, "\n"
             "rippa options (ignored by the other strategies; kernel and solver also decide\n"
             "what auto picks):\n"
             "  --kernel NAME    kernel whose c is chosen (default mq)\n"
             "  --degree D       polynomial degree, -1..6 (default: the kernel's minimum)\n"
             "  --solver NAME    solver of the fit (default auto); rippa's trials use it when\n"
             "                   it is dense, else lu\n"
             "  --tsvd-tol X     tsvd truncation, relative to the largest singular value\n"
             "  --norm l1|l2     norm of the leave-one-out errors (default l1)\n"
             "  --cmin X --cmax X  search interval (default 10^-2..10^2 around Franke's c)\n"
             "  --scan N         points of the coarse scan (default 48)\n"
             "  --curve FILE     write every sampled \"c cost\" pair, in order of c\n"
             "density options:\n"
             "  --sites K        sites a support should hold (default 100)\n"
             "other options:\n"
             "  --merge-duplicates  average the values of coincident sites instead of failing\n"
             "  -v, --verbose    report evaluations and search details on stderr\n"
             "  -h, --help       print this help\n");
}

typedef struct shape_args {
  const char *strategy, *kernel, *degree, *solver, *norm, *cmin, *cmax, *scan, *tsvd_tol, *curve,
      *sites;
  int merge, verbose;
  const char *data;
} shape_args;

static int parse_args(int argc, char **argv, shape_args *a)
{
  cli_parser p;
  const char *v;
  int id;
  cli_parser_init(&p, SUB, argc, argv);
  while ((id = cli_next(&p, options, &v)) != CLI_END) {
    switch (id) {
    case CLI_ERROR: return CLI_EXIT_USAGE;
    case CLI_POSITIONAL:
      if (a->data) return cli_usage_error(SUB, "unexpected argument '%s': expected one DATA", v);
      a->data = v;
      break;
    case OPT_STRATEGY: a->strategy = v; break;
    case OPT_KERNEL: a->kernel = v; break;
    case OPT_DEGREE: a->degree = v; break;
    case OPT_SOLVER: a->solver = v; break;
    case OPT_NORM: a->norm = v; break;
    case OPT_CMIN: a->cmin = v; break;
    case OPT_CMAX: a->cmax = v; break;
    case OPT_SCAN: a->scan = v; break;
    case OPT_SITES: a->sites = v; break;
    case OPT_TSVD_TOL: a->tsvd_tol = v; break;
    case OPT_CURVE: a->curve = v; break;
    case OPT_MERGE: a->merge = 1; break;
    case OPT_VERBOSE: a->verbose = 1; break;
    case OPT_HELP: help(stdout); return CLI_EXIT_OK;
    default: return cli_usage_error(SUB, "internal error: option id %d", id);
    }
  }
  if (!a->data) return cli_usage_error(SUB, "missing DATA argument");
  return -1;
}

/* Everything the strategy needs besides the points. */
typedef struct shape_setup {
  const frond_shape *strategy;
  frond_shape_problem problem;
  frond_rbf_settings rbf; /* kernel, degree, solver and the strategies' options */
} shape_setup;

static int parse_positive(const char *opt, const char *text, double *out)
{
  if (cli_parse_double(text, out) != 0 || !(*out > 0))
    return cli_bad_value(SUB, "%s must be a positive number, got '%s'", opt, text);
  return CLI_EXIT_OK;
}

static int validate(const shape_args *a, shape_setup *s)
{
  int rc;
  const char *name = a->strategy ? a->strategy : "rippa";
  s->strategy = frond_shape_by_name(name);
  if (!s->strategy || s->strategy == frond_shape_fixed) {
    char names[256] = "";
    for (int i = 0; frond_shape_at(i); i++)
      if (frond_shape_at(i) != frond_shape_fixed)
        cli_list_append(names, sizeof names, frond_shape_at(i)->name);
    return cli_bad_value(SUB, "unknown strategy '%s' (valid: %s)", name, names);
  }

  frond_shape_problem *p = &s->problem;
  frond_shape_problem_init(p);
  frond_rbf_settings *rbf = &s->rbf;
  frond_rbf_settings_default(rbf);
  p->rbf = rbf;

  /* Options of the value-reading strategies are checked even when another
   * strategy ignores them: a typo should not wait for the day it matters. */
  const frond_kernel *k;
  if ((rc = cli_find_kernel(SUB, a->kernel ? a->kernel : "mq", &k))) return rc;
  rbf->kernel = k;
  if (a->degree) {
    if (cli_parse_int(a->degree, &rbf->degree) != 0 || rbf->degree < -1 ||
        rbf->degree > FROND_DEGREE_MAX)
      return cli_bad_value(SUB, "--degree must be an integer from -1 to %d, got '%s'",
                           FROND_DEGREE_MAX, a->degree);
  }
  if (a->solver && (rc = cli_find_solver(SUB, a->solver, &rbf->solver))) return rc;
  if (a->tsvd_tol) {
    double t;
    if ((rc = cli_check_tsvd_tol(SUB, a->tsvd_tol, &t)) != CLI_EXIT_OK) return rc;
    rbf->solver_opts.tsvd_tol = t;
  }
  frond_shape_options *so = &rbf->shape_opts;
  if (a->norm) {
    if (strcmp(a->norm, "l1") == 0)
      so->norm = 1;
    else if (strcmp(a->norm, "l2") == 0)
      so->norm = 2;
    else
      return cli_bad_value(SUB, "--norm must be l1 or l2, got '%s'", a->norm);
  }
  if (!a->cmin != !a->cmax) return cli_usage_error(SUB, "--cmin and --cmax go together");
  if (a->cmin) {
    if ((rc = parse_positive("--cmin", a->cmin, &so->c_min))) return rc;
    if ((rc = parse_positive("--cmax", a->cmax, &so->c_max))) return rc;
    if (!(so->c_min < so->c_max))
      return cli_bad_value(SUB, "--cmin must be below --cmax, got %s and %s", a->cmin, a->cmax);
  }
  if (a->sites) {
    if (cli_parse_int(a->sites, &so->density_sites) != 0 || so->density_sites < 1 ||
        so->density_sites > 255)
      return cli_bad_value(SUB, "--sites must be an integer from 1 to 255, got '%s'", a->sites);
  }
  if (a->scan) {
    if (cli_parse_int(a->scan, &so->scan_points) != 0 || so->scan_points < 3 ||
        so->scan_points > 10000)
      return cli_bad_value(SUB, "--scan must be an integer from 3 to 10000, got '%s'", a->scan);
  }

  if (s->strategy->needs_values) {
    if (!k->uses_c)
      return cli_bad_value(SUB, "kernel %s has no shape parameter to choose", k->name);
  } else if (a->curve) {
    return cli_usage_error(SUB, "--curve needs a strategy with a cost curve (rippa), not %s",
                           s->strategy->name);
  }
  return CLI_EXIT_OK;
}

/* Sites for the strategies that need no values: "x y" files and "x y f ..."
 * files both make sense, so the first data line decides the reader mode. */
static int read_sites(const char *path, unsigned flags, frond_points **out)
{
  if (cli_is_npy(path)) return cli_read_npy_sites(SUB, out, path, flags); /* by its columns */
  int is_stdin = strcmp(path, "-") == 0;
  const char *name = is_stdin ? "<stdin>" : path;
  FILE *f = is_stdin ? stdin : fopen(path, "rb");
  if (!f) {
    cli_error(SUB, "%s: cannot open: %s", name, strerror(errno));
    return CLI_EXIT_FAIL;
  }
  FILE *src = f;
  long start = ftell(f);
  if (start < 0 || fseek(f, start, SEEK_SET) != 0) {
    src = cli_spool(f);
    start = 0;
    if (!src) {
      cli_error(SUB, "%s: cannot read: %s", name, strerror(errno));
      if (!is_stdin) fclose(f);
      return CLI_EXIT_FAIL;
    }
  }
  int columns = cli_count_columns(src);
  int rc = CLI_EXIT_OK;
  if (ferror(src) || fseek(src, start, SEEK_SET) != 0) {
    cli_error(SUB, "%s: cannot read: %s", name, strerror(errno));
    rc = CLI_EXIT_FAIL;
  } else {
    frond_read_mode mode = columns <= 2 ? FROND_READ_XY : FROND_READ_XYF_ANY;
    frond_error err;
    frond_error_clear(&err);
    frond_status st = frond_points_read_stream(out, src, name, mode, flags, &err);
    if (st < 0) {
      const char *msg = cli_message(&err, st);
      if (strstr(msg, name))
        cli_error(SUB, "%s", msg);
      else
        cli_error(SUB, "%s: %s", name, msg);
      rc = CLI_EXIT_FAIL;
    } else if (st > 0) {
      cli_warning(SUB, "%s", cli_message(&err, st));
    }
  }
  if (src != f) fclose(src);
  if (!is_stdin) fclose(f);
  return rc;
}

static int write_curve(const char *path, const frond_shape_result *res, const double *cs,
                       const double *costs)
{
  char tmp[4200];
  FILE *f = cli_open_atomic(SUB, path, tmp, sizeof tmp);
  if (!f) return CLI_EXIT_FAIL;
  for (int i = 0; i < res->curve_len && i < CURVE_CAPACITY; i++) {
    cli_put_double(f, cs[i]);
    putc(' ', f);
    cli_put_double(f, costs[i]);
    putc('\n', f);
  }
  return cli_close_atomic(SUB, f, tmp, path);
}

static int run(const shape_args *a)
{
  shape_setup s;
  frond_points *pts = NULL;
  double *curve = NULL;
  int rc = validate(a, &s);
  if (rc) return rc;
  frond_shape_problem *p = &s.problem;
  unsigned flags = a->merge ? FROND_READ_MERGE_DUPLICATES : 0;
  if (s.strategy->needs_values)
    rc = cli_read_points(SUB, &pts, a->data, FROND_READ_XYF, flags);
  else
    rc = read_sites(a->data, flags, &pts);
  if (rc) return rc;

  p->n = frond_points_count(pts);
  p->xy = frond_points_xy(pts);
  p->nvalues = frond_points_nvalues(pts);
  p->values = frond_points_values(pts);
  if (a->curve) {
    curve = malloc(2 * CURVE_CAPACITY * sizeof *curve);
    if (!curve) {
      cli_error(SUB, "out of memory");
      rc = CLI_EXIT_FAIL;
      goto done;
    }
    p->curve_capacity = CURVE_CAPACITY;
    p->curve_c = curve;
    p->curve_cost = curve + CURVE_CAPACITY;
  }

  frond_shape_result res;
  memset(&res, 0, sizeof res);
  frond_error err;
  frond_error_clear(&err);
  const char *name = strcmp(a->data, "-") == 0 ? "<stdin>" : a->data;
  if (a->verbose) cli_note(SUB, "%s on %lld sites...", s.strategy->name, (long long)p->n);
  double t0 = cli_seconds();
  cli_blas_single_thread(p->n < CLI_BLAS_THREADS_MIN);
  frond_status st = frond_shape_choose(s.strategy, p, &res, &err);
  double t1 = cli_seconds();
  if (st < 0) {
    cli_error(SUB, "%s: %s", name, cli_message(&err, st));
    rc = CLI_EXIT_FAIL;
    goto done;
  }
  /* auto names the strategy it ran: print as that one */
  const frond_shape *used = res.used ? res.used : s.strategy;
  /* The library names its own options (rippa.cmin); this command's are flags.  Once. */
  if (used->needs_values && res.at_bound)
    cli_warning(SUB, "%s: the cost is smallest at an end of the search interval (c = %g); "
                "widen it with --cmin and --cmax", name, res.c);
  else if (st > 0)
    cli_warning(SUB, "%s: %s", name, cli_message(&err, st));
  if (a->verbose && used->needs_values)
    cli_note(SUB, "%d cost evaluations (%d solved with tsvd), %.3f s", res.evaluations,
             res.tsvd_trials, t1 - t0);
  if (a->verbose && used != s.strategy) cli_note(SUB, "auto chose %s", used->name);

  if (used->needs_values) {
    printf("%s %s cost ", s.strategy->name, s.rbf.kernel->name);
    cli_put_double(stdout, res.cost);
    fputs(" c ", stdout);
  } else {
    printf("%s c ", s.strategy->name);
  }
  cli_put_double(stdout, res.c);
  putchar('\n');

  if (a->curve) rc = write_curve(a->curve, &res, p->curve_c, p->curve_cost);

done:
  free(curve);
  frond_points_destroy(&pts);
  return rc;
}

int cli_cmd_shape(int argc, char **argv)
{
  shape_args a;
  memset(&a, 0, sizeof a);
  int rc = parse_args(argc, argv, &a);
  if (rc < 0) rc = run(&a);
  return rc;
}
