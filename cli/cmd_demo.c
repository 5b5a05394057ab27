/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond demo: a built-in accuracy table that needs no files.  Franke's test
 * function sampled at a Halton set of sites, fitted by every kernel with
 * its strategy for c, and measured on a 33 x 33 grid of the unit square. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static const char *demo_sub = "demo";

static const cli_option demo_options[] = {
    {"sites", 'n', 1, 1}, {"help", 'h', 0, 2}, {NULL, 0, 0, 0}};

static double franke(double x, double y) { return frond_test_function(1, x, y); }

/* The radical inverse of i in base b: a low-discrepancy coordinate. */
static double halton(long i, int b)
{
  double f = 1, r = 0;
  for (; i > 0; i /= b) {
    f /= b;
    r += f * (double)(i % b);
  }
  return r;
}

typedef struct demo_row {
  const char *kernel, *shape;
} demo_row;

static const demo_row demo_rows[] = {
    {"mq", "rippa"},          {"mq", "franke"},         {"mq", "hardy"},
    {"imq", "rippa"},         {"gaussian", "rippa"},    {"tps", "-"},
    {"phs3", "-"},            {"phs5", "-"},            {"phs7", "-"},
    {"wendland-c2", "rippa"}, {"wendland-c4", "rippa"}, {"wendland-c6", "rippa"},
};

static void demo_help(void)
{
  printf("usage: frond demo [--sites N]\n"
         "\n"
         "Fit Franke's function at N Halton sites (default 100) with every kernel\n"
         "(the global RBF interpolant, TSVD solver) and with every Clough-Tocher\n"
         "scheme, and print the errors on a 33 x 33 grid of the unit square.\n"
         "Needs no files.\n"
         "\n"
         "options:\n"
         "  -n, --sites N   Halton sites, 10..5000 [100]\n"
         "  -h, --help      print this help\n");
}

int cli_cmd_demo(int argc, char **argv)
{
  cli_parser p;
  cli_parser_init(&p, demo_sub, argc, argv);
  const char *value;
  int id, n = 100;
  while ((id = cli_next(&p, demo_options, &value)) != CLI_END) {
    if (id == CLI_ERROR) return CLI_EXIT_USAGE;
    if (id == 2) {
      demo_help();
      return CLI_EXIT_OK;
    }
    if (id == CLI_POSITIONAL) return cli_usage_error(demo_sub, "unexpected argument '%s'", value);
    if (cli_parse_int(value, &n) != 0 || n < 10 || n > 5000)
      return cli_bad_value(demo_sub, "--sites must be an integer in 10..5000, got '%s'", value);
  }
  enum { G = 33, M = G * G };
  double *xy = malloc(sizeof(double) * 2 * (size_t)n), *f = malloc(sizeof(double) * (size_t)n);
  double *q = malloc(sizeof(double) * 2 * M), *v = malloc(sizeof(double) * M), truth[M];
  if (!xy || !f || !q || !v) {
    free(xy), free(f), free(q), free(v);
    cli_error(demo_sub, "out of memory");
    return CLI_EXIT_FAIL;
  }
  for (int i = 0; i < n; i++) {
    xy[2 * i] = halton(i + 1, 2);
    xy[2 * i + 1] = halton(i + 1, 3);
    f[i] = franke(xy[2 * i], xy[2 * i + 1]);
  }
  double mean = 0, ssm = 0;
  for (int i = 0; i < M; i++) {
    q[2 * i] = (i % G) / (G - 1.0);
    q[2 * i + 1] = (i / G) / (G - 1.0);
    truth[i] = franke(q[2 * i], q[2 * i + 1]);
    mean += truth[i] / M;
  }
  for (int i = 0; i < M; i++) ssm += (truth[i] - mean) * (truth[i] - mean);

  cli_blas_single_thread(1); /* 100-site systems: threads only cost */
  printf("frond %s demo: Franke's function at %d Halton sites, errors on a %dx%d grid\n",
         frond_version(), n, G, G);
  printf("%-12s %-7s %10s %6s %11s %11s %11s %8s\n", "kernel", "c by", "c", "degree",
         "max error", "rms error", "SSE/SSM", "seconds");
  int status = CLI_EXIT_OK;
  for (size_t row = 0; row < sizeof demo_rows / sizeof demo_rows[0]; row++) {
    const demo_row *d = &demo_rows[row];
    frond_rbf *r = NULL;
    frond_error err;
    double t0 = cli_seconds();
    frond_status st = frond_rbf_create(&r, frond_kernel_by_name(d->kernel), &err);
    if (st == FROND_OK && strcmp(d->shape, "-") != 0) st = frond_rbf_set_option(r, "shape", d->shape);
    if (st == FROND_OK) st = frond_rbf_fit(r, n, xy, 1, f);
    if (st >= 0) st = frond_rbf_eval(r, M, q, v, NULL, NULL);
    double secs = cli_seconds() - t0;
    if (st < 0) {
      cli_error(demo_sub, "%s: %s", d->kernel, r ? frond_rbf_last_message(r) : err.message);
      status = CLI_EXIT_FAIL;
      frond_rbf_destroy(&r);
      continue;
    }
    double emax = 0, sse = 0;
    for (int i = 0; i < M; i++) {
      double e = v[i] - truth[i];
      emax = fmax(emax, fabs(e));
      sse += e * e;
    }
    char cbuf[32] = "-";
    if (frond_rbf_kernel(r)->uses_c) snprintf(cbuf, sizeof cbuf, "%.4g", frond_rbf_c(r));
    printf("%-12s %-7s %10s %6d %11.3e %11.3e %11.3e %8.3f\n", d->kernel, d->shape, cbuf,
           frond_rbf_degree(r), emax, sqrt(sse / M), sse / ssm, secs);
    frond_rbf_destroy(&r);
  }
  printf("(c by rippa: leave-one-out optimum; franke: 1.25 D/sqrt(n); hardy: 0.815 x mean "
         "nearest-neighbour distance)\n\n");

  /* the Clough-Tocher schemes on the same sites, errors inside the hull */
  frond_points *pts = NULL;
  frond_error perr;
  if (frond_points_create(&pts, n, 1, xy, f, &perr) < 0) {
    cli_error(demo_sub, "%s", perr.message);
    status = CLI_EXIT_FAIL;
  }
  printf("%-14s %11s %11s %11s %7s %8s\n", "scheme", "max error", "rms error", "SSE/SSM",
         "tested", "seconds");
  for (int i = 0; pts && frond_scheme_at(i); i++) {
    const frond_scheme *sch = frond_scheme_at(i);
    if (sch == frond_scheme_ct_user) continue;
    frond_interp *it = NULL;
    double t0 = cli_seconds();
    frond_status st = frond_interp_create(&it, sch, &perr);
    if (st >= 0) st = frond_interp_fit(it, pts);
    if (st >= 0) st = frond_interp_eval(it, M, q, v, NULL);
    double secs = cli_seconds() - t0;
    if (st < 0) {
      cli_error(demo_sub, "%s: %s", frond_scheme_name(sch),
                it ? frond_interp_last_message(it) : perr.message);
      status = CLI_EXIT_FAIL;
      frond_interp_destroy(&it);
      continue;
    }
    double emax = 0, sse = 0, tm = 0, ssm_in = 0;
    int in = 0;
    for (int j = 0; j < M; j++)
      if (!isnan(v[j])) tm += truth[j], in++;
    tm /= in > 0 ? in : 1;
    for (int j = 0; j < M; j++)
      if (!isnan(v[j])) {
        double e = v[j] - truth[j];
        emax = fmax(emax, fabs(e));
        sse += e * e;
        ssm_in += (truth[j] - tm) * (truth[j] - tm);
      }
    printf("%-14s %11.3e %11.3e %11.3e %7d %8.3f\n", frond_scheme_name(sch), emax,
           sqrt(sse / in), sse / ssm_in, in, secs);
    frond_interp_destroy(&it);
  }
  printf("(triangulation schemes are measured at the grid points inside the hull of the sites)\n");
  frond_points_destroy(&pts);
  free(xy), free(f), free(q), free(v);
  int out = cli_close_output(demo_sub, stdout, "standard output");
  return status != CLI_EXIT_OK ? status : out;
}
