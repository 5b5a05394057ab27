/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond compare: every scheme on one data set, one table row each: the errors
 * against a known truth (a test function on a grid, or held-out data), the
 * number of points they were measured at, and the fit and evaluation times. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static const char *const SUB = "compare";

/* The grid of TOMS 792's test driver: G x G points on the unit square. */
enum { GRID = 33, NGRID = GRID * GRID };
/* Sites a fit needs at the least (a triangle; the degree-1 polynomial of the
 * conditionally positive definite kernels). */
enum { MIN_FIT_SITES = 3 };
#define DEFAULT_HOLDOUT 0.2


/* ---- the rows ------------------------------------------------------------------ */

/* One row of the table: a scheme, and for rbf the kernel (its default shape
 * strategy, Rippa's, where the kernel has a c). */
typedef struct row_spec {
  char name[32];
  const frond_scheme *scheme;
  const char *kernel; /* NULL: the scheme's default */
} row_spec;

static const char *const rbf_kernels[] = {"mq", "tps", "phs3"};
enum { NRBF_KERNELS = (int)(sizeof rbf_kernels / sizeof rbf_kernels[0]) };

/* Every row compare can run, in registry order: each scheme but ct-user
 * (its gradients come from the caller), rbf once per kernel above.  Returns
 * the count; rows has room for max. */
static int all_rows(row_spec *rows, int max)
{
  int n = 0;
  for (int i = 0; frond_scheme_at(i); i++) {
    const frond_scheme *s = frond_scheme_at(i);
    if (frond_scheme_flags(s) & FROND_SCHEME_USER_GRADIENTS) continue;
    if (s == frond_scheme_rbf) {
      for (int k = 0; k < NRBF_KERNELS && n < max; k++, n++) {
        snprintf(rows[n].name, sizeof rows[n].name, "%s %s", frond_scheme_name(s), rbf_kernels[k]);
        rows[n].scheme = s;
        rows[n].kernel = rbf_kernels[k];
      }
    } else if (n < max) {
      snprintf(rows[n].name, sizeof rows[n].name, "%s", frond_scheme_name(s));
      rows[n].scheme = s;
      rows[n].kernel = NULL;
      n++;
    }
  }
  return n;
}

/* Room for every row: each scheme once, rbf once per kernel. */
static int max_rows(void)
{
  int n = 0;
  while (frond_scheme_at(n)) n++;
  return n + NRBF_KERNELS;
}

/* Does the --schemes token tok (len bytes) name row r?  "rbf mq", "rbf-mq"
 * and "rbf:mq" all name the row "rbf mq"; plain "rbf" names every rbf row. */
static int token_names_row(const char *tok, size_t len, const row_spec *r)
{
  const char *sname = frond_scheme_name(r->scheme);
  size_t slen = strlen(sname);
  if (len == slen && strncmp(tok, sname, len) == 0) return 1;
  if (!r->kernel) return 0;
  size_t klen = strlen(r->kernel);
  return len == slen + 1 + klen && strncmp(tok, sname, slen) == 0 &&
         (tok[slen] == ' ' || tok[slen] == '-' || tok[slen] == ':') &&
         strncmp(tok + slen + 1, r->kernel, klen) == 0;
}

/* The rows --schemes LIST asks for, in its order, each once.  Returns the
 * count, or -1 after printing an error. */
static int select_rows(const char *list, const row_spec *all, int nall, row_spec *out)
{
  int n = 0;
  char *taken = calloc((size_t)nall, 1);
  if (!taken) {
    cli_error(SUB, "out of memory");
    return -1;
  }
  const char *p = list;
  for (;;) {
    const char *end = strchr(p, ',');
    size_t len = end ? (size_t)(end - p) : strlen(p);
    while (len > 0 && (*p == ' ' || *p == '\t')) p++, len--;
    while (len > 0 && (p[len - 1] == ' ' || p[len - 1] == '\t')) len--;
    if (len == 0) {
      free(taken);
      cli_bad_value(SUB, "--schemes: empty scheme name in '%s'", list);
      return -1;
    }
    int matched = 0;
    for (int i = 0; i < nall; i++) {
      if (!token_names_row(p, len, &all[i])) continue;
      matched = 1;
      if (!taken[i]) {
        taken[i] = 1;
        out[n++] = all[i];
      }
    }
    if (!matched) {
      free(taken);
      if (len == strlen(frond_scheme_name(frond_scheme_ct_user)) &&
          strncmp(p, frond_scheme_name(frond_scheme_ct_user), len) == 0) {
        cli_bad_value(SUB, "--schemes: ct-user takes its gradients from the caller; "
                           "compare cannot run it");
        return -1;
      }
      char names[512] = "";
      for (int i = 0; i < nall; i++) {
        if (all[i].kernel && all[i].kernel == rbf_kernels[0])
          cli_list_append(names, sizeof names, frond_scheme_name(all[i].scheme));
        if (all[i].kernel) {
          char alias[40];
          snprintf(alias, sizeof alias, "%s-%s", frond_scheme_name(all[i].scheme),
                   all[i].kernel);
          cli_list_append(names, sizeof names, alias);
        } else {
          cli_list_append(names, sizeof names, all[i].name);
        }
      }
      cli_bad_value(SUB, "--schemes: unknown scheme '%.*s' (valid: %s)", (int)len, p, names);
      return -1;
    }
    if (!end) break;
    p = end + 1;
  }
  free(taken);
  return n;
}

/* ---- measuring one row ------------------------------------------------------------ */

/* The truth the rows are measured against: m points q with true values t. */
typedef struct test_set {
  frond_index m;
  double *q, *t;
} test_set;

typedef struct row_result {
  int ok;
  char message[FROND_MESSAGE_MAX + 64]; /* the failure */
  double max_err, mean_abs, sse_ssm, fit_s, eval_s;
  frond_index tested;
} row_result;

static void row_fail(row_result *res, const char *fmt, const char *msg)
{
  res->ok = 0;
  snprintf(res->message, sizeof res->message, fmt, msg);
}

static void run_row(const row_spec *row, const frond_points *fit, const test_set *ts,
                    double *val, unsigned char *inside, row_result *res)
{
  memset(res, 0, sizeof *res);
  frond_interp *it = NULL;
  frond_error err;
  frond_error_clear(&err);
  frond_status st = frond_interp_create(&it, row->scheme, &err);
  if (st < 0) {
    row_fail(res, "%s", cli_message(&err, st));
    return;
  }
  int tri = frond_scheme_is_triangulated(row->scheme);
  if (row->kernel && (st = frond_interp_set_option(it, "kernel", row->kernel)) < 0) {
    const char *msg = frond_interp_last_message(it);
    row_fail(res, "%s", msg && *msg ? msg : frond_strerror(st));
    frond_interp_destroy(&it);
    return;
  }
  /* as frond interp does: threads pay off only for large dense systems */
  cli_blas_single_thread(tri || frond_points_count(fit) < CLI_BLAS_THREADS_MIN);

  double t0 = cli_seconds();
  st = frond_interp_fit(it, fit);
  double t1 = cli_seconds();
  res->fit_s = t1 - t0;
  if (st != FROND_OK) {
    const char *msg = frond_interp_last_message(it);
    if (!msg || !*msg) msg = frond_strerror(st);
    if (st < 0) {
      row_fail(res, "%s", msg);
      frond_interp_destroy(&it);
      return;
    }
    cli_warning(SUB, "%s: %s", row->name, msg);
  }
  t0 = cli_seconds();
  st = frond_interp_eval(it, ts->m, ts->q, val, NULL);
  res->eval_s = cli_seconds() - t0;
  if (st < 0) {
    const char *msg = frond_interp_last_message(it);
    row_fail(res, "evaluation: %s", msg && *msg ? msg : frond_strerror(st));
    frond_interp_destroy(&it);
    return;
  }

  /* Which test points count: all for rbf; for a triangulation those inside
   * it (the convex hull of the fitted sites), for pu-rbf those inside the
   * sites' bounding box: where the scheme is defined without extrapolation.
   * Located independently of the values, so that a NaN inside shows as a
   * failure, not as a point left out. */
  for (frond_index i = 0; i < ts->m; i++) inside[i] = 1;
  if (!tri && (frond_scheme_flags(row->scheme) & FROND_SCHEME_BOUNDED)) {
    double box[4] = {INFINITY, -INFINITY, INFINITY, -INFINITY};
    const double *xy = frond_points_xy(fit);
    for (frond_index i = 0; i < frond_points_count(fit); i++) {
      box[0] = fmin(box[0], xy[2 * i]), box[1] = fmax(box[1], xy[2 * i]);
      box[2] = fmin(box[2], xy[2 * i + 1]), box[3] = fmax(box[3], xy[2 * i + 1]);
    }
    for (frond_index i = 0; i < ts->m; i++) {
      const double x = ts->q[2 * i], y = ts->q[2 * i + 1];
      inside[i] = x >= box[0] && x <= box[1] && y >= box[2] && y <= box[3];
    }
  }
  if (tri) {
    frond_locator *loc = NULL;
    st = frond_locator_create(&loc, frond_interp_mesh(it), &err);
    if (st < 0) {
      row_fail(res, "locating the test points: %s", cli_message(&err, st));
      frond_interp_destroy(&it);
      return;
    }
    for (frond_index i = 0; i < ts->m; i++)
      inside[i] = frond_locate(loc, ts->q[2 * i], ts->q[2 * i + 1], NULL) >= 0;
    frond_locator_destroy(&loc);
  }
  frond_interp_destroy(&it);

  double mean = 0, emax = 0, eabs = 0, sse = 0, ssm = 0;
  frond_index n = 0;
  for (frond_index i = 0; i < ts->m; i++) {
    if (!inside[i]) continue;
    if (!isfinite(val[i])) {
      char where[96];
      snprintf(where, sizeof where, "(%.6g, %.6g)", ts->q[2 * i], ts->q[2 * i + 1]);
      row_fail(res, "non-finite value at %s", where);
      return;
    }
    n++;
    mean += (ts->t[i] - mean) / (double)n;
  }
  if (n == 0) {
    row_fail(res, "%s", "no test point inside the region of the fitted sites");
    return;
  }
  for (frond_index i = 0; i < ts->m; i++) {
    if (!inside[i]) continue;
    double e = fabs(val[i] - ts->t[i]), d = ts->t[i] - mean;
    emax = fmax(emax, e);
    eabs += e;
    sse += e * e;
    ssm += d * d;
  }
  res->ok = 1;
  res->tested = n;
  res->max_err = emax;
  res->mean_abs = eabs / (double)n;
  res->sse_ssm = ssm > 0 ? sse / ssm : NAN; /* constant truth: no scale to measure against */
}

/* ---- output ------------------------------------------------------------------------- */

static const char *const headers[] = {"scheme",        "max error",   "mean abs error", "SSE/SSM",
                                      "points tested", "fit seconds", "eval seconds"};

/* msg with control characters as blanks (and '|' escaped for Markdown). */
static void put_message(FILE *f, const char *msg, int markdown)
{
  for (const char *c = msg; *c; c++) {
    if ((unsigned char)*c < 0x20 || *c == 0x7f)
      fputc(' ', f);
    else if (markdown && *c == '|')
      fputs("\\|", f);
    else
      fputc(*c, f);
  }
}

static void print_header(FILE *f, int markdown)
{
  if (markdown) {
    fputc('|', f);
    for (int i = 0; i < 7; i++) fprintf(f, " %s |", headers[i]);
    fputs("\n|---|---:|---:|---:|---:|---:|---:|\n", f);
  } else {
    fprintf(f, "%-14s %11s %14s %11s %13s %11s %12s\n", headers[0], headers[1], headers[2],
            headers[3], headers[4], headers[5], headers[6]);
  }
}

static void print_row(FILE *f, const row_spec *row, const row_result *r, int markdown)
{
  if (markdown) {
    fprintf(f, "| %s |", row->name);
    if (!r->ok) {
      fputs(" failed: ", f);
      put_message(f, r->message, 1);
      fputs(" | | | | | |\n", f);
      return;
    }
    fprintf(f, " %.3e | %.3e | %.3e | %lld | %.4f | %.4f |\n", r->max_err, r->mean_abs,
            cli_num(r->sse_ssm), (long long)r->tested, r->fit_s, r->eval_s);
    return;
  }
  fprintf(f, "%-14s ", row->name);
  if (!r->ok) {
    fputs("failed: ", f);
    put_message(f, r->message, 0);
    fputc('\n', f);
    return;
  }
  fprintf(f, "%11.3e %14.3e %11.3e %13lld %11.4f %12.4f\n", r->max_err, r->mean_abs,
          cli_num(r->sse_ssm), (long long)r->tested, r->fit_s, r->eval_s);
}

/* ---- the command ------------------------------------------------------------------------ */

enum { OPT_FUNCTION = 1, OPT_HOLDOUT, OPT_SCHEMES, OPT_SEED, OPT_MARKDOWN, OPT_VERBOSE, OPT_HELP };

static const cli_option options[] = {
    {"function", 0, 1, OPT_FUNCTION}, {"holdout", 0, 1, OPT_HOLDOUT},
    {"schemes", 0, 1, OPT_SCHEMES},   {"seed", 0, 1, OPT_SEED},
    {"markdown", 0, 0, OPT_MARKDOWN}, {"verbose", 'v', 0, OPT_VERBOSE},
    {"help", 'h', 0, OPT_HELP},       {NULL, 0, 0, 0},
};

static void help(FILE *f)
{
  fprintf(f,
          "usage: frond compare DATA [--function K | --holdout FRACTION] [--schemes LIST]\n"
          "                          [--seed N] [--markdown] [-v]\n"
          "\n"
          "Run every interpolation scheme on one data set and print a table: scheme, max\n"
          "error, mean absolute error, SSE/SSM (the sum of squared errors over the sum of\n"
          "squared deviations of the true values from their mean), the number of points\n"
          "tested, and the fit and evaluation times in seconds.  A scheme that fails shows\n"
          "'failed: reason' in its row and the others go on.\n"
          "\n"
          "  --function K        replace DATA's values by Renka & Brown's test function K\n"
          "                      (1..10; DATA may then be x y rows) and measure the errors\n"
          "                      on the %dx%d grid of the unit square\n",
          GRID, GRID);
  for (int k = 0; k < 10; k++) fprintf(f, "                        %2d  %s\n", k + 1,
                                       frond_test_function_name(k + 1));
  fprintf(f,
          "  --holdout FRACTION  (the default, %.1f) fit DATA (x y f) without a pseudo-random\n"
          "                      FRACTION of its points, in (0, 1), and measure the errors\n"
          "                      at those\n"
          "  --seed N            the held-out subset's seed, an integer >= 0 (default 1)\n"
          "  --schemes LIST      comma-separated rows to run (default: all):\n",
          DEFAULT_HOLDOUT);
  int nmax = max_rows();
  row_spec *rows = malloc(sizeof *rows * (size_t)nmax);
  if (rows) {
    int n = all_rows(rows, nmax);
    for (int i = 0; i < n; i++) {
      if (rows[i].kernel)
        fprintf(f, "                        %-14s rbf-%s: %s, kernel %s%s\n", rows[i].name,
                rows[i].kernel, frond_scheme_description(rows[i].scheme), rows[i].kernel,
                strcmp(rows[i].kernel, "mq") == 0 ? " (c by Rippa's LOOCV)" : "");
      else
        fprintf(f, "                        %-14s %s\n", rows[i].name,
                frond_scheme_description(rows[i].scheme));
    }
    free(rows);
  }
  fprintf(f,
          "                      'rbf' alone names its three rows\n"
          "  --markdown          print a Markdown table\n"
          "  -v, --verbose       one progress line per scheme on stderr\n"
          "  -h, --help          print this help\n"
          "\n"
          "Triangulated schemes (all but rbf) are measured only at the test points inside\n"
          "the convex hull of the fitted sites ('points tested' counts them); rbf at all.\n"
          "Defaults as in frond interp: kernel mq, c by Rippa, solver auto.\n"
          "\n"
          "Exit status: 0 when at least one scheme ran, 1 bad input or every scheme\n"
          "failed, 2 wrong command line.\n");
}

typedef struct compare_args {
  const char *data;
  const char *schemes;
  int function; /* 0: holdout mode */
  double holdout;
  int holdout_given, seed_given;
  unsigned long long seed;
  int markdown, verbose;
} compare_args;

static int parse_args(int argc, char **argv, compare_args *a)
{
  cli_parser p;
  const char *v;
  int id;
  a->holdout = DEFAULT_HOLDOUT;
  a->seed = 1;
  cli_parser_init(&p, SUB, argc, argv);
  while ((id = cli_next(&p, options, &v)) != CLI_END) {
    switch (id) {
    case CLI_ERROR: return CLI_EXIT_USAGE;
    case CLI_POSITIONAL:
      if (a->data) return cli_usage_error(SUB, "unexpected argument '%s': expected DATA", v);
      a->data = v;
      break;
    case OPT_FUNCTION:
      if (cli_parse_int(v, &a->function) != 0 || a->function < 1 || a->function > 10)
        return cli_bad_value(SUB, "--function must be an integer from 1 to 10, got '%s'", v);
      break;
    case OPT_HOLDOUT:
      if (cli_parse_double(v, &a->holdout) != 0 || !(a->holdout > 0 && a->holdout < 1))
        return cli_bad_value(SUB, "--holdout must be a number in (0, 1), got '%s'", v);
      a->holdout_given = 1;
      break;
    case OPT_SCHEMES: a->schemes = v; break;
    case OPT_SEED: {
      int s;
      if (cli_parse_int(v, &s) != 0 || s < 0)
        return cli_bad_value(SUB, "--seed must be an integer >= 0, got '%s'", v);
      a->seed = (unsigned long long)s;
      a->seed_given = 1;
      break;
    }
    case OPT_MARKDOWN: a->markdown = 1; break;
    case OPT_VERBOSE: a->verbose = 1; break;
    case OPT_HELP: help(stdout); return CLI_EXIT_OK;
    default: return cli_usage_error(SUB, "internal error: option id %d", id);
    }
  }
  if (!a->data) return cli_usage_error(SUB, "missing DATA argument");
  if (a->function && a->holdout_given)
    return cli_usage_error(SUB, "--function and --holdout exclude each other");
  return -1;
}


/* --function: DATA as x y or x y f... (values to be replaced). */
static int distinct_sites(const char *name, frond_points **out);

static int read_sites(const char *path, frond_points **out)
{
  const char *name = strcmp(path, "-") == 0 ? "<stdin>" : path;
  if (cli_is_npy(path)) { /* the columns choose, as a text file's first row does */
    int rc = cli_read_npy_sites(SUB, out, path, 0);
    return rc || frond_points_nvalues(*out) > 0 ? rc : distinct_sites(name, out);
  }
  FILE *f = NULL;
  if (strcmp(path, "-") == 0) {
    /* standard input cannot be read twice: keep a copy to look at first */
    f = cli_spool(stdin);
    if (!f) {
      cli_error(SUB, "<stdin>: cannot read it into a temporary copy");
      return CLI_EXIT_FAIL;
    }
  } else {
    f = fopen(path, "rb");
    /* cannot open: let the reader say why, in its words */
    if (!f) return cli_read_points(SUB, out, path, FROND_READ_XY, 0);
  }
  int fields = cli_count_columns(f);
  frond_read_mode mode = fields <= 2 ? FROND_READ_XY : FROND_READ_XYF_ANY;
  int rc;
  if (f != NULL && strcmp(path, "-") != 0) {
    fclose(f);
    rc = cli_read_points(SUB, out, path, mode, 0);
  } else {
    rewind(f);
    frond_error err;
    frond_error_clear(&err);
    frond_status st = frond_points_read_stream(out, f, name, mode, 0, &err);
    fclose(f);
    rc = CLI_EXIT_OK;
    if (st > 0) cli_warning(SUB, "%s", cli_message(&err, st));
    if (st < 0) {
      const char *msg = cli_message(&err, st);
      if (strstr(msg, name))
        cli_error(SUB, "%s", msg);
      else
        cli_error(SUB, "%s: %s", name, msg);
      rc = CLI_EXIT_FAIL;
    }
  }
  if (rc != CLI_EXIT_OK || mode != FROND_READ_XY) return rc;
  return distinct_sites(name, out);
}

/* The x y reader keeps repeated points (query files); sites must differ. */
static int distinct_sites(const char *name, frond_points **out)
{
  frond_error err;
  frond_error_clear(&err);
  frond_index i, j;
  frond_status st = frond_points_find_duplicate(*out, &i, &j, &err);
  if (st == FROND_ERR_DUPLICATE) {
    const double *xy = frond_points_xy(*out);
    cli_error(SUB, "%s: data rows %lld and %lld are the same site (%.15g, %.15g)", name,
              (long long)i + 1,
              (long long)j + 1, xy[2 * i], xy[2 * i + 1]);
  } else if (st < 0) {
    cli_error(SUB, "%s: %s", name, cli_message(&err, st));
  }
  if (st < 0) {
    frond_points_destroy(out);
    return CLI_EXIT_FAIL;
  }
  return CLI_EXIT_OK;
}

/* splitmix64: a small, well-mixed generator whose sequence depends on the
 * seed alone, so that a held-out subset is the same on every machine. */
static uint64_t splitmix64(uint64_t *s)
{
  uint64_t z = (*s += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/* Build the fitted points and the test set.  Returns an exit status. */
static int make_problem(const compare_args *a, const frond_points *data, frond_points **fit,
                        test_set *ts, char *what, size_t what_size)
{
  frond_error err;
  frond_error_clear(&err);
  frond_index n = frond_points_count(data);
  const double *xy = frond_points_xy(data);
  const char *name = strcmp(a->data, "-") == 0 ? "<stdin>" : a->data;
  if (a->function) {
    if (n < MIN_FIT_SITES) {
      cli_error(SUB, "%s: %lld site%s; at least %d are needed to fit", name, (long long)n,
                n == 1 ? "" : "s", MIN_FIT_SITES);
      return CLI_EXIT_FAIL;
    }
    double *f = malloc(sizeof *f * (size_t)n);
    ts->q = malloc(sizeof *ts->q * 2 * NGRID);
    ts->t = malloc(sizeof *ts->t * NGRID);
    if (!f || !ts->q || !ts->t) {
      free(f);
      cli_error(SUB, "out of memory");
      return CLI_EXIT_FAIL;
    }
    for (frond_index i = 0; i < n; i++) f[i] = frond_test_function(a->function, xy[2 * i], xy[2 * i + 1]);
    frond_status st = frond_points_create(fit, n, 1, xy, f, &err);
    free(f);
    if (st < 0) {
      /* e.g. f6 is NaN far outside the unit square */
      cli_error(SUB, "%s: f%d at the sites: %s", name, a->function, cli_message(&err, st));
      return CLI_EXIT_FAIL;
    }
    ts->m = NGRID;
    for (int i = 0; i < NGRID; i++) {
      ts->q[2 * i] = (i % GRID) / (GRID - 1.0);
      ts->q[2 * i + 1] = (i / GRID) / (GRID - 1.0);
      ts->t[i] = frond_test_function(a->function, ts->q[2 * i], ts->q[2 * i + 1]);
    }
    snprintf(what, what_size,
             "f%d (%s) at the %lld sites of %s; errors on the %dx%d grid of the unit square",
             a->function, frond_test_function_name(a->function), (long long)n, name, GRID, GRID);
    return CLI_EXIT_OK;
  }

  frond_index h = (frond_index)floor(a->holdout * (double)n + 0.5);
  if (h < 1) h = 1;
  if (n - h < MIN_FIT_SITES) {
    cli_error(SUB, "%s: holding out %lld of %lld points leaves %lld to fit; at least %d are needed",
              name, (long long)h, (long long)n, (long long)(n - h), MIN_FIT_SITES);
    return CLI_EXIT_FAIL;
  }
  const double *f = frond_points_values(data);
  frond_index *perm = malloc(sizeof *perm * (size_t)n);
  unsigned char *held = calloc((size_t)n, 1);
  double *fxy = malloc(sizeof *fxy * 2 * (size_t)(n - h));
  double *ff = malloc(sizeof *ff * (size_t)(n - h));
  ts->q = malloc(sizeof *ts->q * 2 * (size_t)h);
  ts->t = malloc(sizeof *ts->t * (size_t)h);
  if (!perm || !held || !fxy || !ff || !ts->q || !ts->t) {
    free(perm), free(held), free(fxy), free(ff);
    cli_error(SUB, "out of memory");
    return CLI_EXIT_FAIL;
  }
  /* the first h entries of a seeded partial Fisher-Yates shuffle */
  uint64_t state = a->seed;
  for (frond_index i = 0; i < n; i++) perm[i] = i;
  for (frond_index i = 0; i < h; i++) {
    double u = (double)(splitmix64(&state) >> 11) / 9007199254740992.0;
    frond_index j = i + (frond_index)(u * (double)(n - i));
    if (j >= n) j = n - 1;
    frond_index tmp = perm[i];
    perm[i] = perm[j];
    perm[j] = tmp;
    held[perm[i]] = 1;
  }
  /* both parts in file order */
  frond_index nf = 0, nt = 0;
  for (frond_index i = 0; i < n; i++) {
    if (held[i]) {
      ts->q[2 * nt] = xy[2 * i];
      ts->q[2 * nt + 1] = xy[2 * i + 1];
      ts->t[nt++] = f[i];
    } else {
      fxy[2 * nf] = xy[2 * i];
      fxy[2 * nf + 1] = xy[2 * i + 1];
      ff[nf++] = f[i];
    }
  }
  ts->m = nt;
  frond_status st = frond_points_create(fit, nf, 1, fxy, ff, &err);
  free(perm), free(held), free(fxy), free(ff);
  if (st < 0) {
    cli_error(SUB, "%s: %s", name, cli_message(&err, st));
    return CLI_EXIT_FAIL;
  }
  snprintf(what, what_size,
           "%s: %lld of %lld points held out (fraction %g, seed %llu), %lld fitted; errors at "
           "the held-out points",
           name, (long long)h, (long long)n, a->holdout, a->seed, (long long)nf);
  return CLI_EXIT_OK;
}

static int run(const compare_args *a)
{
  int nmax = max_rows();
  row_spec *all = malloc(sizeof *all * (size_t)nmax), *rows = malloc(sizeof *rows * (size_t)nmax);
  if (!all || !rows) {
    free(all), free(rows);
    cli_error(SUB, "out of memory");
    return CLI_EXIT_FAIL;
  }
  int nall = all_rows(all, nmax), nrows = nall;
  if (a->schemes)
    nrows = select_rows(a->schemes, all, nall, rows);
  else
    memcpy(rows, all, sizeof *rows * (size_t)nall);
  free(all);
  if (nrows < 0) {
    free(rows);
    return CLI_EXIT_USAGE;
  }
  if (a->function && a->seed_given) cli_warning(SUB, "--seed has no effect with --function");

  frond_points *data = NULL, *fit = NULL;
  test_set ts = {0, NULL, NULL};
  char what[1024];
  int rc = a->function ? read_sites(a->data, &data)
                       : cli_read_points(SUB, &data, a->data, FROND_READ_XYF, 0);
  if (rc == CLI_EXIT_OK) rc = make_problem(a, data, &fit, &ts, what, sizeof what);
  frond_points_destroy(&data);
  double *val = NULL;
  unsigned char *inside = NULL;
  if (rc == CLI_EXIT_OK) {
    val = malloc(sizeof *val * (size_t)ts.m);
    inside = malloc((size_t)ts.m);
    if (!val || !inside) {
      cli_error(SUB, "out of memory");
      rc = CLI_EXIT_FAIL;
    }
  }
  if (rc == CLI_EXIT_OK) {
    FILE *out = stdout;
    if (a->markdown)
      fprintf(out, "frond compare: %s (triangulated schemes: at the points inside the convex "
                   "hull of the fitted sites; pu-rbf: inside their bounding box).\n\n", what);
    else
      fprintf(out, "# frond compare: %s (triangulated schemes: at the points inside the convex "
                   "hull of the fitted sites; pu-rbf: inside their bounding box)\n", what);
    print_header(out, a->markdown);
    fflush(out);
    int ran = 0;
    for (int i = 0; i < nrows; i++) {
      if (a->verbose)
        cli_note(SUB, "[%d/%d] %s: fitting %lld sites, testing at %lld points", i + 1, nrows,
                 rows[i].name, (long long)frond_points_count(fit), (long long)ts.m);
      row_result res;
      run_row(&rows[i], fit, &ts, val, inside, &res);
      ran += res.ok;
      print_row(out, &rows[i], &res, a->markdown);
      fflush(out); /* a long run shows its rows as they come */
    }
    if (!ran) {
      cli_error(SUB, "every scheme failed");
      rc = CLI_EXIT_FAIL;
    }
  }
  free(val);
  free(inside);
  free(ts.q);
  free(ts.t);
  frond_points_destroy(&fit);
  free(rows);
  return rc;
}

int cli_cmd_compare(int argc, char **argv)
{
  compare_args a;
  memset(&a, 0, sizeof a);
  int rc = parse_args(argc, argv, &a);
  if (rc < 0) rc = run(&a);
  return rc;
}
