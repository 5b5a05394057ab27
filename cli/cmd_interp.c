/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond interp: fit DATA (x y f) and evaluate at QUERY (x y), one output line
 * per query in query order. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

static const char *const SUB = "interp";

/* Schemes come from the library's registry. */
#define DEFAULT_SCHEME "ct-rbf-local"

enum {
  OPT_SCHEME = 1,
  OPT_KERNEL,
  OPT_SHAPE,
  OPT_SOLVER,
  OPT_DEGREE,
  OPT_GRADIENT,
  OPT_LAPLACIAN,
  OPT_EXTRAPOLATE,
  OPT_TSVD_TOL,
  OPT_NORM,
  OPT_MERGE,
  OPT_OPTION,
  OPT_VERBOSE,
  OPT_OUTPUT,
  OPT_QUIET,
  OPT_HELP
};

static const cli_option options[] = {
  {"scheme", 0, 1, OPT_SCHEME},
  {"kernel", 0, 1, OPT_KERNEL},
  {"shape", 0, 1, OPT_SHAPE},
  {"solver", 0, 1, OPT_SOLVER},
  {"degree", 0, 1, OPT_DEGREE},
  {"gradient", 0, 0, OPT_GRADIENT},
  {"laplacian", 0, 0, OPT_LAPLACIAN},
  {"extrapolate", 0, 0, OPT_EXTRAPOLATE},
  {"tsvd-tol", 0, 1, OPT_TSVD_TOL},
  {"norm", 0, 1, OPT_NORM},
  {"merge-duplicates", 0, 0, OPT_MERGE},
  {"option", 0, 1, OPT_OPTION},
  {"verbose", 'v', 0, OPT_VERBOSE},
  {"output", 'o', 1, OPT_OUTPUT},
  {"quiet", 'q', 0, OPT_QUIET},
  {"help", 'h', 0, OPT_HELP},
  {NULL, 0, 0, 0},
};

static void help(FILE *f)
{
  fprintf(f,
          "usage: frond interp [options] DATA QUERY\n"
          "\n"
          "Fit the scattered data in DATA (rows x y f; x y f df/dx df/dy for --scheme\n"
          "ct-user) and print one line per row of QUERY\n"
          "(rows x y), in query order: x y value [dfdx dfdy] [laplacian].  Fields are\n"
          "separated by spaces, tabs or commas; '#' starts a comment; blank lines are\n"
          "skipped.  Either file may be '-' for standard input.  A file named *.npy is\n"
          "NumPy's format instead: a 2-D float64 array ('<f8') of those columns.\n"
          "Queries are read, evaluated and written in batches, so that their number\n"
          "is not bounded by memory.\n"
          "\n"
          "options:\n"
          "  --scheme NAME       interpolation scheme (default " DEFAULT_SCHEME "):\n");
  for (int i = 0; frond_scheme_at(i); i++)
    fprintf(f, "                        %-14s %s\n", frond_scheme_name(frond_scheme_at(i)),
            frond_scheme_description(frond_scheme_at(i)));
  fprintf(f, "  --kernel NAME       radial kernel (default mq; phs3 for pu-rbf):\n");
  for (int i = 0; frond_kernel_at(i); i++) {
    const frond_kernel *k = frond_kernel_at(i);
    fprintf(f, "                        %-14s %s\n", k->name, k->formula ? k->formula : "");
  }
  fprintf(f,
          "  --shape S           c for kernels with a length scale: auto (default: rippa;\n"
          "                      density for a compact kernel on a sparse solver), rippa,\n"
          "                      franke, hardy, density, or a positive number (Wendland:\n"
          "                      the support radius)\n"
          "  --solver NAME       linear solver (default auto), those built in:\n");
  for (int i = 0; frond_solver_at(i); i++)
    fprintf(f, "                        %-14s %s\n", frond_solver_at(i)->name,
            frond_solver_at(i)->description);
  fprintf(f,
          "  --degree D          polynomial augmentation degree, -1..6 (default: the\n"
          "                      kernel's minimum; at least 1 for the ct-rbf schemes and\n"
          "                      pu-rbf, 3 for pu-rbf's PHS)\n"
          "  --gradient          also print df/dx df/dy\n"
          "  --laplacian         also print the Laplacian (last column; scheme rbf)\n"
          "  --extrapolate       outside the triangulation, evaluate a local RBF on the\n"
          "                      nearest sites instead of printing nan (pu-rbf: outside\n"
          "                      the sites' box, its nearest patches; rbf always\n"
          "                      extrapolates)\n"
          "  --tsvd-tol X        tsvd: drop singular values below X times the largest\n"
          "  --norm l1|l2        rippa: norm of the leave-one-out errors (default l1)\n"
          "  --merge-duplicates  average the values of coincident sites instead of failing\n"
          "  --option KEY=VALUE  set a library option (repeatable): kernel, shape, c, degree,\n"
          "                      solver, tsvd.tol, rcond.warn, rippa.norm, rippa.cmin,\n"
          "                      rippa.cmax, rippa.scan, density.sites; sparse solvers\n"
          "                      ordering (auto|geometric|amd|metis|nesdis|colamd|natural),\n"
          "                      cholmod.supernodal (auto|yes|no); petsc: petsc.ksp_type,\n"
          "                      petsc.pc_type, petsc.rtol, petsc.atol, petsc.max_it,\n"
          "                      petsc.restart, petsc.overlap, petsc.block, petsc.prefix;\n"
          "                      triangulation schemes also delaunay (incremental|qhull),\n"
          "                      the ct-* schemes element (full|reduced), ct-rbf-local\n"
          "                      local.neighbors, local.per_patch_c, local.global_c_max;\n"
          "                      pu-rbf also pu.leaf (sites per cell, 8), pu.overlap\n"
          "                      (patch radius over the cell's half-diagonal, 1.5),\n"
          "                      pu.sites (fewest sites per patch; 0: 3 per monomial,\n"
          "                      at least 24), pu.max_sites (0: 4 x pu.sites)\n"
          "  -o, --output FILE   write the results to FILE instead of standard output:\n"
          "                      text lines, or a .npy array (rows x y value [dfdx dfdy]\n"
          "                      [laplacian]) when FILE ends in .npy; written under a\n"
          "                      temporary name and renamed when complete, never over\n"
          "                      DATA or QUERY\n"
          "  -q, --quiet         no progress lines (shown on a terminal for long fits and\n"
          "                      evaluations)\n"
          "  -v, --verbose       report c, degree, rank, condition and the solver's costs\n"
          "  -h, --help          print this help\n"
          "  -- ARGS             PETSc options for --solver petsc, prefixed -frond_ (e.g.\n"
          "                      -- -frond_ksp_type cg -frond_ksp_monitor); PETSC_OPTIONS is\n"
          "                      read too.  Run over MPI as mpirun -n P frond interp ...\n"
          "                      --solver petsc: rank 0 prints, in query order\n"
          "\n"
          "Exit status: 0 success (warnings go to stderr), 1 bad input or failed fit,\n"
          "2 wrong command line.\n");
}

typedef struct interp_args {
  const char *scheme;
  const char *kernel;
  const char *shape;
  const char *solver;
  const char *degree;
  const char *tsvd_tol;
  const char *norm;
  int gradient, laplacian, extrapolate, merge, verbose, quiet;
  const char *output; /* --output, or NULL: standard output */
  const char **keyvals; /* --option arguments, in order */
  int nkeyvals;
  const char *positional[2];
  int npositional;
  char **petsc_args; /* everything after "--": options for the petsc solver */
  int npetsc;
} interp_args;

/* Parse argv into a; returns -1 to go on, else an exit status. */
static int parse_args(int argc, char **argv, interp_args *a)
{
  cli_parser p;
  const char *v;
  int id;
  /* what follows "--" belongs to PETSc, not to frond */
  for (int i = 1; i < argc; i++)
    if (strcmp(argv[i], "--") == 0) {
      a->petsc_args = argv + i + 1;
      a->npetsc = argc - i - 1;
      argc = i;
      break;
    }
  cli_parser_init(&p, SUB, argc, argv);
  while ((id = cli_next(&p, options, &v)) != CLI_END) {
    switch (id) {
    case CLI_ERROR: return CLI_EXIT_USAGE;
    case CLI_POSITIONAL:
      if (a->npositional == 2)
        return cli_usage_error(SUB, "unexpected argument '%s': expected DATA QUERY", v);
      a->positional[a->npositional++] = v;
      break;
    case OPT_SCHEME: a->scheme = v; break;
    case OPT_KERNEL: a->kernel = v; break;
    case OPT_SHAPE: a->shape = v; break;
    case OPT_SOLVER: a->solver = v; break;
    case OPT_DEGREE: a->degree = v; break;
    case OPT_GRADIENT: a->gradient = 1; break;
    case OPT_LAPLACIAN: a->laplacian = 1; break;
    case OPT_EXTRAPOLATE: a->extrapolate = 1; break;
    case OPT_TSVD_TOL: a->tsvd_tol = v; break;
    case OPT_NORM: a->norm = v; break;
    case OPT_MERGE: a->merge = 1; break;
    case OPT_OPTION: a->keyvals[a->nkeyvals++] = v; break;
    case OPT_VERBOSE: a->verbose = 1; break;
    case OPT_OUTPUT: a->output = v; break;
    case OPT_QUIET: a->quiet = 1; break;
    case OPT_HELP: help(stdout); return CLI_EXIT_OK;
    default: return cli_usage_error(SUB, "internal error: option id %d", id);
    }
  }
  if (a->npositional == 0) return cli_usage_error(SUB, "missing DATA and QUERY arguments");
  if (a->npositional == 1) return cli_usage_error(SUB, "missing QUERY argument");
  if (strcmp(a->positional[0], "-") == 0 && strcmp(a->positional[1], "-") == 0)
    return cli_usage_error(SUB, "DATA and QUERY cannot both be standard input");
  /* the inputs by whatever name they are given */
  for (int i = 0; i < 2 && a->output && strcmp(a->output, "-") != 0; i++)
    if (strcmp(a->positional[i], "-") != 0 && cli_same_file(a->positional[i], a->output))
      return cli_usage_error(SUB, "--output %s would overwrite the input %s", a->output,
                             a->positional[i]);
  return -1;
}

/* Check everything that needs no file, so that a typo costs no fit. */
static int validate(const interp_args *a, const frond_kernel **kernel, const frond_scheme **scheme)
{
  int rc;
  const char *sname = a->scheme ? a->scheme : DEFAULT_SCHEME;
  *scheme = frond_scheme_by_name(sname);
  if (!*scheme) {
    char names[256] = "";
    for (int i = 0; frond_scheme_at(i); i++)
      cli_list_append(names, sizeof names, frond_scheme_name(frond_scheme_at(i)));
    return cli_bad_value(SUB, "unknown scheme '%s' (valid: %s)", sname, names);
  }
  if (a->laplacian && !(frond_scheme_flags(*scheme) & FROND_SCHEME_LAPLACIANS))
    return cli_usage_error(SUB, "--laplacian needs --scheme rbf");

  if ((rc = cli_find_kernel(SUB, a->kernel ? a->kernel : "mq", kernel)) != CLI_EXIT_OK) return rc;

  if (a->shape) {
    int is_number;
    double c;
    if ((rc = cli_check_shape_value(SUB, a->shape, &is_number, &c)) != CLI_EXIT_OK) return rc;
    const frond_shape *s = is_number ? NULL : frond_shape_by_name(a->shape);
    /* "fixed" is what a number means; as a bare name it would have no c. */
    if (!is_number && (!s || s == frond_shape_fixed)) {
      char names[256] = "";
      for (int i = 0; frond_shape_at(i); i++)
        if (frond_shape_at(i) != frond_shape_fixed)
          cli_list_append(names, sizeof names, frond_shape_at(i)->name);
      return cli_bad_value(SUB, "unknown shape strategy '%s' (valid: %s, or a positive number)",
                           a->shape, names);
    }
  }

  if (a->solver) {
    const frond_solver *s;
    if ((rc = cli_find_solver(SUB, a->solver, &s)) != CLI_EXIT_OK) return rc;
  }

  if (a->degree) {
    int d;
    if (cli_parse_int(a->degree, &d) != 0 || d < -1 || d > FROND_DEGREE_MAX)
      return cli_bad_value(SUB, "--degree must be an integer from -1 to %d, got '%s'",
                           FROND_DEGREE_MAX, a->degree);
  }

  if (a->tsvd_tol) {
    double t;
    if ((rc = cli_check_tsvd_tol(SUB, a->tsvd_tol, &t)) != CLI_EXIT_OK) return rc;
  }

  if (a->norm && strcmp(a->norm, "l1") != 0 && strcmp(a->norm, "l2") != 0)
    return cli_bad_value(SUB, "--norm must be l1 or l2, got '%s'", a->norm);

  for (int i = 0; i < a->nkeyvals; i++) {
    const char *eq = strchr(a->keyvals[i], '=');
    if (!eq || eq == a->keyvals[i])
      return cli_usage_error(SUB, "--option needs KEY=VALUE, got '%s'", a->keyvals[i]);
  }
  return CLI_EXIT_OK;
}

/* What options are set on: the rbf scheme's frond_rbf or a frond_interp,
 * both through the library's string layer, so that the CLI and the library
 * agree on names and ranges. */
typedef struct option_target {
  void *obj;
  frond_status (*set)(void *obj, const char *key, const char *value);
  const char *(*message)(const void *obj);
} option_target;

static frond_status rbf_set(void *o, const char *k, const char *v)
{
  return frond_rbf_set_option(o, k, v);
}
static const char *rbf_msg(const void *o) { return frond_rbf_last_message(o); }
static frond_status interp_set(void *o, const char *k, const char *v)
{
  return frond_interp_set_option(o, k, v);
}
static const char *interp_msg(const void *o) { return frond_interp_last_message(o); }

static int set_option(const option_target *t, const char *what, const char *key,
                      const char *value)
{
  frond_status st = t->set(t->obj, key, value);
  if (st >= 0) return CLI_EXIT_OK;
  const char *msg = t->message(t->obj);
  if (!msg || !*msg) msg = frond_strerror(st);
  cli_error(SUB, "%s: %s", what, msg);
  return st == FROND_ERR_INVALID || st == FROND_ERR_UNKNOWN_NAME ? CLI_EXIT_USAGE : CLI_EXIT_FAIL;
}

static int configure(const option_target *t, const interp_args *a)
{
  int rc;
  if (a->kernel && (rc = set_option(t, "--kernel", "kernel", a->kernel))) return rc;
  if (a->shape && (rc = set_option(t, "--shape", "shape", a->shape))) return rc;
  if (a->solver && (rc = set_option(t, "--solver", "solver", a->solver))) return rc;
  if (a->degree && (rc = set_option(t, "--degree", "degree", a->degree))) return rc;
  if (a->tsvd_tol && (rc = set_option(t, "--tsvd-tol", "tsvd.tol", a->tsvd_tol))) return rc;
  if (a->norm && (rc = set_option(t, "--norm", "rippa.norm", a->norm))) return rc;
  for (int i = 0; i < a->nkeyvals; i++) {
    const char *kv = a->keyvals[i];
    const char *eq = strchr(kv, '=');
    char key[128];
    size_t len = (size_t)(eq - kv);
    if (len >= sizeof key) return cli_bad_value(SUB, "--option: key too long: '%s'", kv);
    memcpy(key, kv, len);
    key[len] = '\0';
    if ((rc = set_option(t, "--option", key, eq + 1))) return rc;
  }
  for (int i = 0; i < a->npetsc; i++)
    if ((rc = set_option(t, "--", "petsc.options", a->petsc_args[i]))) return rc;
  return CLI_EXIT_OK;
}

static void report_fit(const frond_rbf *r, double seconds)
{
  const frond_kernel *k = frond_rbf_kernel(r);
  int degree = frond_rbf_degree(r);
  frond_index n = frond_rbf_count(r);
  frond_index size = n + frond_poly_count(degree);
  char cpart[64] = "";
  if (k && k->uses_c) snprintf(cpart, sizeof cpart, ", c %.6g", frond_rbf_c(r));
  char rippa[96] = "";
  const frond_shape_result *sr = frond_rbf_shape_result(r);
  if (k && k->uses_c && sr && sr->cost == sr->cost)
    snprintf(rippa, sizeof rippa, ", loo cost %.6g after %d evaluations%s", sr->cost,
             sr->evaluations, sr->at_bound ? " (at the search bound)" : "");
  char rcond[48] = "rcond not estimated (iterative solver)";
  if (frond_rbf_rcond(r) == frond_rbf_rcond(r))
    snprintf(rcond, sizeof rcond, "rcond %.3g", frond_rbf_rcond(r));
  cli_note(SUB, "kernel %s%s%s, degree %d, rank %lld of %lld, %s, fit %.3f s",
           k ? k->name : "?", cpart, rippa, degree, (long long)frond_rbf_rank(r),
           (long long)size, rcond, seconds);
  frond_factor_info fi;
  frond_rbf_factor_info(r, &fi);
  char iter[96] = "";
  if (fi.iterations > 0)
    snprintf(iter, sizeof iter, ", %d iterations to relative residual %.2e", fi.iterations,
             fi.residual);
  char fill[96] = "";
  if (fi.nnz_factor > 0)
    snprintf(fill, sizeof fill, ", factor %lld entries (fill %.2f)", (long long)fi.nnz_factor,
             fi.fill);
  cli_note(SUB, "solver %s: %s; matrix %lld entries%s; analysis %.3f s, factorization %.3f s%s",
           frond_rbf_settings_solver(frond_rbf_settings_of(r))->name, fi.method,
           (long long)fi.nnz, fill, fi.seconds_analyze,
           fi.seconds_numeric, iter);
}

/* Queries per evaluation call: large enough for BLAS to pay off, small
 * enough that 10^7 queries need no 10^7-sized scratch. */
#define CHUNK 4096
/* Queries read, evaluated and written at a time (FROND_INTERP_BATCH sets
 * another, for tests): a multiple of CHUNK, so that the evaluation calls
 * are those of one batch holding every query, and so are the results. */
#define BATCH (16 * CHUNK)
/* Batches from which a terminal shows progress. */
#define PROGRESS_BATCHES 4

typedef frond_status (*eval_fn)(const void *obj, frond_index m, const double *q, double *val,
                                double *grad, double *lap);
typedef const char *(*message_fn)(const void *obj);

static frond_status rbf_eval(const void *o, frond_index m, const double *q, double *val,
                             double *grad, double *lap)
{
  /* every rank passes the same chunk; the ranks share it (serial: plain) */
  return frond_rbf_eval_distributed((frond_rbf *)o, m, q, val, grad, lap);
}

static frond_status interp_eval(const void *o, frond_index m, const double *q, double *val,
                                double *grad, double *lap)
{
  (void)lap; /* validate() allows --laplacian with rbf only */
  return frond_interp_eval(o, m, q, val, grad);
}

/* The queries as they stream through: the batch in hand, where the results go. */
typedef struct query_stream {
  cli_rows *rows;
  frond_index batch; /* rows per batch */
  double *q;         /* batch x 2 */
  frond_index m;     /* rows in q */
  cli_out *out;      /* rank 0 only */
  int cols;          /* x y value [dfdx dfdy] [laplacian] */
  double *res;       /* batch x cols, rank 0 only */
  int progress;      /* a terminal may show progress */
} query_stream;

static void show_progress(const query_stream *s, frond_index done, int batches, int last,
                          double *shown_at)
{
  frond_index total = cli_rows_total(s->rows);
  if (!s->progress || (total >= 0 ? total <= PROGRESS_BATCHES * s->batch
                                  : batches < PROGRESS_BATCHES && !*shown_at))
    return;
  double t = cli_seconds();
  if (!last && t - *shown_at < 0.2) return;
  *shown_at = t;
  double frac = cli_rows_fraction(s->rows);
  if (total > 0)
    cli_progress(SUB, "evaluated %lld of %lld queries (%d%%)", (long long)done,
                 (long long)total, (int)(100.0 * (double)done / (double)total));
  else if (frac >= 0)
    cli_progress(SUB, "evaluated %lld queries (%d%% of %s)", (long long)done, (int)(100 * frac),
                 cli_rows_name(s->rows));
  else
    cli_progress(SUB, "evaluated %lld queries", (long long)done);
  if (last) cli_progress_end();
}

static int evaluate(const void *obj, eval_fn eval, message_fn message, query_stream *s,
                    int gradient, int laplacian)
{
  /* Static rather than 128 KiB of stack; the command is single-threaded. */
  static double val[CHUNK], grad[2 * CHUNK], lap[CHUNK];
  frond_index far = 0, done = 0;
  int batches = 0, k = s->cols;
  double shown_at = 0;
  while (s->m > 0) {
    frond_index m = s->m;
    for (frond_index start = 0; start < m; start += CHUNK) {
      frond_index len = m - start < CHUNK ? m - start : CHUNK;
      const double *qc = s->q + 2 * start;
      frond_status st = eval(obj, len, qc, val, gradient ? grad : NULL, laplacian ? lap : NULL);
      if (st < 0) {
        const char *msg = message(obj);
        cli_error(SUB, "evaluation failed: %s", msg && *msg ? msg : frond_strerror(st));
        return CLI_EXIT_FAIL;
      }
      if (st == FROND_WARN_FAR_FIELD)
        for (frond_index i = 0; i < len; i++) far += val[i] != val[i];
      if (cli_rank() != 0) continue; /* rank 0 writes, in query order */
      double *row = s->res + (size_t)start * (size_t)k;
      for (frond_index i = 0; i < len; i++, row += k) {
        int c = 0;
        row[c++] = qc[2 * i], row[c++] = qc[2 * i + 1], row[c++] = val[i];
        if (gradient) row[c++] = grad[2 * i], row[c++] = grad[2 * i + 1];
        if (laplacian) row[c++] = lap[i];
      }
    }
    /* Numbers in the shortest form that reads back exactly (text), or the
     * doubles themselves (.npy): the formatting, not the RBF, dominates the
     * time for cheap kernels and many queries. */
    if (cli_rank() == 0 && cli_out_rows(s->out, m, s->res) != CLI_EXIT_OK)
      return CLI_EXIT_FAIL; /* a write error: said, or said by main for stdout */
    done += m;
    batches++;
    show_progress(s, done, batches, 0, &shown_at);
    if (cli_rows_next(s->rows, s->batch, s->q, &s->m) != CLI_EXIT_OK) return CLI_EXIT_FAIL;
  }
  if (shown_at) show_progress(s, done, batches, 1, &shown_at);
  if (far > 0)
    cli_warning(SUB, "%lld of %lld queries lie so far from the sites that rounding swamps the "
                     "value: printed as nan",
                (long long)far, (long long)done);
  return CLI_EXIT_OK;
}

/* A fit's status as one stderr line: an error (exit 1) or a warning (go on). */
static int report_status(frond_status st, const char *msg, const char *data_name)
{
  if (st == FROND_OK) return CLI_EXIT_OK;
  if (!msg || !*msg) msg = frond_strerror(st);
  if (st > 0) {
    cli_warning(SUB, "%s: %s", data_name, msg);
    return CLI_EXIT_OK;
  }
  cli_error(SUB, "%s: %s", data_name, msg);
  return CLI_EXIT_FAIL;
}

/* Fit with the rbf scheme (frond_rbf: Laplacians, fit diagnostics). */
static int run_rbf(const interp_args *a, const frond_kernel *kernel, const frond_points *data,
                   query_stream *query, const char *data_name)
{
  frond_rbf *r = NULL;
  frond_error err;
  frond_error_clear(&err);
  frond_status st = frond_rbf_create(&r, kernel, &err);
  if (st < 0) {
    cli_error(SUB, "%s", cli_message(&err, st));
    return CLI_EXIT_FAIL;
  }
  option_target t = {r, rbf_set, rbf_msg};
  /* threads pay off from a few thousand sites (LU, evaluation) */
  cli_blas_single_thread(frond_points_count(data) < CLI_BLAS_THREADS_MIN);
  int rc = configure(&t, a);
  const frond_kernel *used = frond_rbf_kernel(r);
  if (!rc && a->shape && used && !used->uses_c)
    cli_warning(SUB, "kernel %s has no shape parameter; --shape ignored", used->name);
  if (!rc && a->verbose)
    cli_note(SUB, "fitting %lld sites...", (long long)frond_points_count(data));
  double t0 = cli_seconds();
  st = rc ? FROND_OK : frond_rbf_fit_points(r, data);
  double t1 = cli_seconds();
  if (!rc) rc = report_status(st, frond_rbf_last_message(r), data_name);
  if (!rc && a->verbose) report_fit(r, t1 - t0);
  if (!rc) rc = evaluate(r, rbf_eval, rbf_msg, query, a->gradient, a->laplacian);
  frond_rbf_destroy(&r);
  return rc;
}

/* The fit's progress on a terminal. */
static void fit_progress(void *user, double done, double total)
{
  const char *scheme = user;
  if (done >= total) {
    cli_progress_end();
    return;
  }
  cli_progress(SUB, "%s: fitted %.0f of %.0f patches (%d%%)", scheme, done, total,
               (int)(100 * done / total));
}

/* Fit with a scheme through frond_interp. */
static int run_interp(const interp_args *a, const frond_scheme *scheme, const frond_points *data,
                      query_stream *query, const char *data_name)
{
  frond_interp *it = NULL;
  frond_error err;
  frond_error_clear(&err);
  frond_status st = frond_interp_create(&it, scheme, &err);
  if (st < 0) {
    cli_error(SUB, "%s", cli_message(&err, st));
    return CLI_EXIT_FAIL;
  }
  option_target t = {it, interp_set, interp_msg};
  cli_blas_single_thread(1); /* only small dense systems here */
  int rc = configure(&t, a);
  if (!rc && a->extrapolate) rc = set_option(&t, "--extrapolate", "extrapolate", "1");
  if (!rc && a->verbose)
    cli_note(SUB, "%s: fitting %lld sites...", frond_scheme_name(scheme),
             (long long)frond_points_count(data));
  /* ct-user: DATA's 4th and 5th columns are the gradients at the sites */
  double *grad = NULL;
  if (!rc && scheme == frond_scheme_ct_user) {
    frond_index n = frond_points_count(data);
    const double *v = frond_points_values(data);
    if (!(grad = malloc(sizeof *grad * 2 * (size_t)n))) {
      cli_error(SUB, "out of memory");
      rc = CLI_EXIT_FAIL;
    } else {
      for (frond_index i = 0; i < n; i++) grad[2 * i] = v[n + i], grad[2 * i + 1] = v[2 * n + i];
      if (frond_interp_set_gradients(it, grad, NULL) < 0) {
        cli_error(SUB, "%s", frond_interp_last_message(it));
        rc = CLI_EXIT_FAIL;
      }
    }
  }
  if (!rc && !a->quiet && isatty(fileno(stderr)))
    frond_interp_set_progress(it, fit_progress, (void *)frond_scheme_name(scheme));
  double t0 = cli_seconds();
  st = rc ? FROND_OK : frond_interp_fit(it, data);
  free(grad); /* copied by the fit */
  if (!rc) rc = report_status(st, frond_interp_last_message(it), data_name);
  if (!rc && a->verbose) {
    const frond_mesh *m = frond_interp_mesh(it);
    char cpart[48] = "";
    if (isfinite(frond_interp_c(it))) snprintf(cpart, sizeof cpart, ", c %.6g", frond_interp_c(it));
    if (m)
      cli_note(SUB, "%s: %lld sites, %lld triangles%s, fit %.3f s", frond_scheme_name(scheme),
               (long long)frond_mesh_npoints(m), (long long)frond_mesh_ntriangles(m), cpart,
               cli_seconds() - t0);
    else
      cli_note(SUB, "%s: %lld sites%s, fit %.3f s", frond_scheme_name(scheme),
               (long long)frond_points_count(data), cpart, cli_seconds() - t0);
  }
  if (!rc) rc = evaluate(it, interp_eval, interp_msg, query, a->gradient, 0);
  frond_interp_destroy(&it);
  return rc;
}

/* The solver the command line names (--solver or --option solver=), or NULL. */
static const frond_solver *named_solver(const interp_args *a)
{
  const char *name = a->solver;
  for (int i = 0; i < a->nkeyvals; i++)
    if (!strncmp(a->keyvals[i], "solver=", 7)) name = a->keyvals[i] + 7;
  return name ? frond_solver_by_name(name) : NULL;
}

/* A distributed solver: start its runtime now, so that only rank 0 speaks
 * and standard input (which only rank 0 can read) is refused up front. */
static int distributed_setup(const interp_args *a)
{
  const frond_solver *s = named_solver(a);
  int distributed = s && (s->flags & FROND_SOLVER_DISTRIBUTED);
  if (a->npetsc > 0 && !(s && frond_solver_by_name("petsc") == s))
    return cli_usage_error(SUB, "options after -- are PETSc's: they need --solver petsc");
  if (!distributed) return CLI_EXIT_OK;
  int rank = 0, size = 1;
  frond_error err;
  frond_error_clear(&err);
  frond_status st = frond_solver_comm(s, NULL, &rank, &size, &err);
  if (st < 0) {
    cli_error(SUB, "%s", cli_message(&err, st));
    return CLI_EXIT_FAIL;
  }
  cli_set_rank(rank, size);
  if (size > 1 && (!strcmp(a->positional[0], "-") || !strcmp(a->positional[1], "-")))
    return cli_usage_error(SUB, "under MPI every rank reads DATA and QUERY: give files, not -");
  return CLI_EXIT_OK;
}

/* Queries per batch: BATCH, or FROND_INTERP_BATCH rounded up to a multiple
 * of CHUNK; 0 after an error line. */
static frond_index batch_size(void)
{
  const char *env = getenv("FROND_INTERP_BATCH");
  if (!env || !*env) return BATCH;
  int v;
  if (cli_parse_int(env, &v) != 0 || v < 1) {
    cli_bad_value(SUB, "FROND_INTERP_BATCH must be a positive integer, got '%s'", env);
    return 0;
  }
  return ((frond_index)v + CHUNK - 1) / CHUNK * CHUNK;
}

static int run(const interp_args *a)
{
  const frond_kernel *kernel = NULL;
  const frond_scheme *scheme = NULL;
  frond_points *data = NULL;
  query_stream qs;
  memset(&qs, 0, sizeof qs);
  int rc = validate(a, &kernel, &scheme);
  if (rc != CLI_EXIT_OK) return rc;
  if (!(qs.batch = batch_size())) return CLI_EXIT_USAGE;
  if ((rc = distributed_setup(a)) != CLI_EXIT_OK) return rc;
  const char *data_path = a->positional[0], *query_path = a->positional[1];
  unsigned flags = a->merge ? FROND_READ_MERGE_DUPLICATES : 0;
  const int user = scheme == frond_scheme_ct_user; /* rows x y f df/dx df/dy */
  rc = cli_read_points(SUB, &data, data_path, user ? FROND_READ_XYF_ANY : FROND_READ_XYF, flags);
  if (!rc && user && frond_points_nvalues(data) != 3) {
    cli_error(SUB, "%s: --scheme ct-user takes rows x y f df/dx df/dy (5 columns), not %d",
              strcmp(data_path, "-") == 0 ? "<stdin>" : data_path,
              2 + frond_points_nvalues(data));
    rc = CLI_EXIT_FAIL;
  }
  /* The first batch before the fit, so that a bad query file (of up to a
   * batch, which is most) costs no fit and writes nothing. */
  qs.cols = 3 + 2 * (a->gradient != 0) + (a->laplacian != 0);
  if (!rc) rc = cli_rows_open(SUB, &qs.rows, query_path, FROND_READ_XY);
  if (!rc && !(qs.q = malloc(sizeof *qs.q * 2 * (size_t)qs.batch))) {
    cli_error(SUB, "out of memory");
    rc = CLI_EXIT_FAIL;
  }
  if (!rc) rc = cli_rows_next(qs.rows, qs.batch, qs.q, &qs.m);
  if (!rc && cli_rank() == 0) {
    if (!(qs.res = malloc(sizeof *qs.res * (size_t)qs.cols * (size_t)qs.batch))) {
      cli_error(SUB, "out of memory");
      rc = CLI_EXIT_FAIL;
    }
    if (!rc) rc = cli_out_open(SUB, &qs.out, a->output, qs.cols);
  }
  /* progress on a terminal, unless the results go to that terminal too */
  int to_tty = (!a->output || !strcmp(a->output, "-")) && isatty(fileno(stdout));
  qs.progress = !a->quiet && !to_tty && isatty(fileno(stderr));
  if (!rc) {
    const char *data_name = strcmp(data_path, "-") == 0 ? "<stdin>" : data_path;
    rc = scheme == frond_scheme_rbf ? run_rbf(a, kernel, data, &qs, data_name)
                                    : run_interp(a, scheme, data, &qs, data_name);
  }
  int closed = cli_out_close(&qs.out, rc == CLI_EXIT_OK);
  if (!rc) rc = closed;
  cli_progress_end();
  cli_rows_close(&qs.rows);
  free(qs.q);
  free(qs.res);
  frond_points_destroy(&data);
  return rc;
}

int cli_cmd_interp(int argc, char **argv)
{
  interp_args a;
  memset(&a, 0, sizeof a);
  /* Every --option takes an argument, so argc bounds their number. */
  a.keyvals = malloc(sizeof *a.keyvals * (size_t)(argc > 0 ? argc : 1));
  if (!a.keyvals) {
    cli_error(SUB, "out of memory");
    return CLI_EXIT_FAIL;
  }
  int rc = parse_args(argc, argv, &a);
  if (rc < 0) rc = run(&a);
  free(a.keyvals);
  return rc;
}
