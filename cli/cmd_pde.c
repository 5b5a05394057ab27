/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond pde poisson: a Poisson problem with a manufactured solution on a generated node set,
 * solved by Kansa's collocation or RBF-FD, measured at check points that are not nodes, and
 * reported as one line of key=value pairs. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "cli.h"

static const char *const SUB = "pde";

enum {
  OPT_METHOD = 1,
  OPT_DOMAIN,
  OPT_NODES,
  OPT_DEGREE,
  OPT_STENCIL,
  OPT_KERNEL,
  OPT_SHAPE,
  OPT_SOLVER,
  OPT_BC,
  OPT_EXACT,
  OPT_OUT,
  OPT_CHECK,
  OPT_SEED,
  OPT_THREADS,
  OPT_OPTION,
  OPT_VERBOSE,
  OPT_HELP
};

static const cli_option options[] = {
  {"method", 0, 1, OPT_METHOD},   {"domain", 0, 1, OPT_DOMAIN},   {"nodes", 0, 1, OPT_NODES},
  {"degree", 0, 1, OPT_DEGREE},   {"stencil", 0, 1, OPT_STENCIL}, {"kernel", 0, 1, OPT_KERNEL},
  {"shape", 0, 1, OPT_SHAPE},     {"solver", 0, 1, OPT_SOLVER},   {"bc", 0, 1, OPT_BC},
  {"exact", 0, 1, OPT_EXACT},     {"out", 'o', 1, OPT_OUT},       {"check", 0, 1, OPT_CHECK},
  {"seed", 0, 1, OPT_SEED},       {"threads", 0, 1, OPT_THREADS}, {"option", 0, 1, OPT_OPTION},
  {"verbose", 'v', 0, OPT_VERBOSE}, {"help", 'h', 0, OPT_HELP},   {NULL, 0, 0, 0},
};

static void help(FILE *f)
{
  fprintf(f,
          "usage: frond pde poisson [options]\n"
          "\n"
          "Solve -Laplacian u = f on scattered nodes, with u = g (Dirichlet) or du/dn = g\n"
          "(Neumann) on the boundary, for a manufactured solution whose f and g are exact,\n"
          "and print one line:\n"
          "  nodes= h= max_error= rms_error= seconds= assembly_seconds= solve_seconds=\n"
          "  iterations= method= kernel= degree= stencil= c= rcond= backward_error=\n"
          "  refinement_steps= unknowns= ghosts=\n"
          "h = sqrt(area / nodes); the errors are measured at check points that are not nodes;\n"
          "seconds is the wall time of the solve (choosing c, assembly, solve); unknowns\n"
          "counts the nodes and the ghost nodes rbf-fd puts outside the Neumann boundary.\n"
          "\n"
          "options:\n"
          "  --method kansa|rbf-fd   global collocation (dense) or RBF-FD (sparse) [rbf-fd]\n"
          "  --domain D              square ([0,1]^2), disk (centre (0.5,0.5), radius 0.5)\n"
          "                          or polygon:FILE (rows x y, as frond leaf's outline.txt)\n"
          "                          [square]\n"
          "  --nodes N               about N nodes in all, boundary included [1000]\n"
          "  --kernel K              kansa: mq (default), imq, gaussian, phs3/5/7, wendland;\n"
          "                          rbf-fd: phs3 (default), phs5, phs7, or a kernel with c\n"
          "  --degree P              polynomial degree, -1..6 [kansa: the kernel's minimum;\n"
          "                          rbf-fd: 4]\n"
          "  --stencil K             rbf-fd nodes per stencil [2 binom(P+2, 2): 30 for P = 4]\n"
          "  --shape S               c: loo (kansa's leave-one-out, the default), franke,\n"
          "                          hardy (rbf-fd's default for a kernel with c) or a number\n"
          "  --solver S              kansa: tsvd (default), lu; rbf-fd: umfpack (default),\n"
          "                          petsc\n"
          "  --bc dirichlet|neumann-left  Neumann where the outward normal points left\n"
          "                          (n_x < -0.5), Dirichlet elsewhere [dirichlet]\n"
          "  --exact NAME            the manufactured solution: franke (default), trig, quad;\n"
          "                          put on the domain's bounding box as on the unit square\n"
          "  --check M               check points [2000]\n"
          "  --seed S                node generation seed [1]\n"
          "  --threads T             OpenMP threads [all]\n"
          "  --option KEY=VALUE      a solver or method option (tsvd.tol, petsc.ksp_type,\n"
          "                          petsc.pc_type, petsc.rtol, loo.cmin, loo.cmax, ...);\n"
          "                          repeatable\n"
          "  -o, --out DIR           write nodes.txt, check.txt and pde.png into DIR\n"
          "  -v, --verbose           report the stages on stderr\n"
          "  -h, --help              print this help\n");
}

#define MAX_KEYVALS 64

typedef struct pde_args {
  const char *method, *domain, *kernel, *shape, *solver, *bc, *exact, *out, *degree, *stencil;
  const char *threads;
  int nodes, check, verbose;
  unsigned long long seed;
  const char *keyvals[MAX_KEYVALS];
  int nkeyvals;
} pde_args;

static int parse_args(int argc, char **argv, pde_args *a)
{
  cli_parser p;
  const char *v;
  int id, problem = 0;
  cli_parser_init(&p, SUB, argc, argv);
  while ((id = cli_next(&p, options, &v)) != CLI_END) {
    switch (id) {
    case CLI_ERROR: return CLI_EXIT_USAGE;
    case CLI_POSITIONAL:
      if (problem) return cli_usage_error(SUB, "unexpected argument '%s'", v);
      if (strcmp(v, "poisson") != 0)
        return cli_usage_error(SUB, "unknown problem '%s' (poisson)", v);
      problem = 1;
      break;
    case OPT_METHOD: a->method = v; break;
    case OPT_DOMAIN: a->domain = v; break;
    case OPT_NODES:
      if (cli_parse_int(v, &a->nodes) != 0 || a->nodes < 10 || a->nodes > 100000000)
        return cli_bad_value(SUB, "--nodes must be an integer 10..100000000, got '%s'", v);
      break;
    case OPT_DEGREE: a->degree = v; break;
    case OPT_STENCIL: a->stencil = v; break;
    case OPT_KERNEL: a->kernel = v; break;
    case OPT_SHAPE: a->shape = v; break;
    case OPT_SOLVER: a->solver = v; break;
    case OPT_BC: a->bc = v; break;
    case OPT_EXACT: a->exact = v; break;
    case OPT_OUT: a->out = v; break;
    case OPT_CHECK:
      if (cli_parse_int(v, &a->check) != 0 || a->check < 1 || a->check > 10000000)
        return cli_bad_value(SUB, "--check must be an integer 1..10000000, got '%s'", v);
      break;
    case OPT_SEED: {
      char *end;
      errno = 0;
      a->seed = strtoull(v, &end, 10);
      if (*v == '\0' || *v == '-' || *end != '\0' || errno)
        return cli_bad_value(SUB, "--seed must be a non-negative integer, got '%s'", v);
      break;
    }
    case OPT_THREADS: a->threads = v; break;
    case OPT_OPTION:
      if (a->nkeyvals == MAX_KEYVALS)
        return cli_usage_error(SUB, "more than %d --option settings", MAX_KEYVALS);
      if (!strchr(v, '=') || v[0] == '=')
        return cli_bad_value(SUB, "--option takes KEY=VALUE, got '%s'", v);
      a->keyvals[a->nkeyvals++] = v;
      break;
    case OPT_VERBOSE: a->verbose = 1; break;
    case OPT_HELP: help(stdout); return CLI_EXIT_OK;
    default: return cli_usage_error(SUB, "internal error: option id %d", id);
    }
  }
  if (!problem) return cli_usage_error(SUB, "missing the problem: frond pde poisson [options]");
  return -1;
}

static int make_domain(const char *spec, frond_domain **d)
{
  frond_error err = {0};
  frond_status st;
  if (!strcmp(spec, "square")) st = frond_domain_square(d, 0, 0, 1, &err);
  else if (!strcmp(spec, "disk")) st = frond_domain_disk(d, 0.5, 0.5, 0.5, &err);
  else if (!strncmp(spec, "polygon:", 8) && spec[8]) st = frond_domain_read_polygon(d, spec + 8, &err);
  else return cli_bad_value(SUB, "--domain must be square, disk or polygon:FILE, got '%s'", spec);
  if (st != FROND_OK) {
    cli_error(SUB, "%s", cli_message(&err, st));
    return CLI_EXIT_FAIL;
  }
  return CLI_EXIT_OK;
}

/* Check points: a Halton sequence (bases 2 and 3) over the nodes' bounding box, kept where it
 * lies inside the domain: spread evenly, and not nodes. */
static double *check_points(const frond_domain *d, const frond_nodes *nd, int m)
{
  double box[4] = {INFINITY, -INFINITY, INFINITY, -INFINITY};
  for (frond_index i = 0; i < nd->n; i++) {
    box[0] = fmin(box[0], nd->xy[2 * i]);
    box[1] = fmax(box[1], nd->xy[2 * i]);
    box[2] = fmin(box[2], nd->xy[2 * i + 1]);
    box[3] = fmax(box[3], nd->xy[2 * i + 1]);
  }
  double *xy = malloc(2 * (size_t)m * sizeof *xy);
  if (!xy) return NULL;
  int got = 0;
  for (unsigned long k = 1; got < m && k < 1000UL * (unsigned long)m + 100000UL; k++) {
    double h2 = 0, h3 = 0, f = 0.5;
    for (unsigned long j = k; j; j /= 2, f *= 0.5) h2 += f * (double)(j % 2);
    f = 1.0 / 3;
    for (unsigned long j = k; j; j /= 3, f /= 3) h3 += f * (double)(j % 3);
    double x = box[0] + h2 * (box[1] - box[0]), y = box[2] + h3 * (box[3] - box[2]);
    if (!frond_domain_contains(d, x, y)) continue;
    xy[2 * got] = x;
    xy[2 * got + 1] = y;
    got++;
  }
  if (got < m) {
    free(xy);
    return NULL;
  }
  return xy;
}

static int set_option(frond_pde *p, const char *key, const char *value)
{
  if (!value) return CLI_EXIT_OK;
  frond_status st = frond_pde_set_option(p, key, value);
  if (st == FROND_OK) return CLI_EXIT_OK;
  cli_error(SUB, "%s", frond_pde_last_message(p));
  return st == FROND_ERR_UNSUPPORTED ? CLI_EXIT_FAIL : CLI_EXIT_USAGE;
}

static int configure(frond_pde *p, const pde_args *a)
{
  int rc;
  if ((rc = set_option(p, "method", a->method)) || (rc = set_option(p, "kernel", a->kernel)) ||
      (rc = set_option(p, "degree", a->degree)) || (rc = set_option(p, "stencil", a->stencil)) ||
      (rc = set_option(p, "shape", a->shape)) || (rc = set_option(p, "solver", a->solver)) ||
      (rc = set_option(p, "threads", a->threads)))
    return rc;
  for (int i = 0; i < a->nkeyvals; i++) {
    char key[128];
    const char *eq = strchr(a->keyvals[i], '=');
    size_t len = (size_t)(eq - a->keyvals[i]);
    if (len >= sizeof key) return cli_bad_value(SUB, "--option key too long: '%s'", a->keyvals[i]);
    memcpy(key, a->keyvals[i], len);
    key[len] = '\0';
    if ((rc = set_option(p, key, eq + 1))) return rc;
  }
  return CLI_EXIT_OK;
}

/* A distributed solver (petsc under mpirun): every rank makes the same nodes and computes
 * the stencils of its own rows; rank 0 alone prints and writes. */
static int distributed_setup(const pde_args *a)
{
  const frond_solver *s = a->solver ? frond_solver_by_name(a->solver) : NULL;
  if (!s || !(s->flags & FROND_SOLVER_DISTRIBUTED)) return CLI_EXIT_OK;
  int rank = 0, size = 1;
  frond_error err = {0};
  frond_status st = frond_solver_comm(s, NULL, &rank, &size, &err);
  if (st < 0) {
    cli_error(SUB, "%s", cli_message(&err, st));
    return CLI_EXIT_FAIL;
  }
  cli_set_rank(rank, size);
  return CLI_EXIT_OK;
}

/* The output directory: made now, before any work, and never over the input polygon. */
static int check_out(const pde_args *a)
{
  const char *poly = a->domain && !strncmp(a->domain, "polygon:", 8) ? a->domain + 8 : NULL;
  for (int i = 0; poly && frond_pde_output_files()[i]; i++) {
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", a->out, frond_pde_output_files()[i]);
    if (cli_same_file(path, poly))
      return cli_usage_error(SUB, "--out %s would overwrite the input %s (as %s)", a->out, poly,
                             frond_pde_output_files()[i]);
  }
  return cli_make_dir(SUB, a->out);
}

static double wall(void)
{
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* "frond pde: STEP 1.23 s" on stderr after a step that took over a second (or any, with
 * --verbose): long runs show where they are. */
static void progress(const char *step, double seconds, int verbose)
{
  if (verbose || seconds > 1) cli_note(SUB, "%s %.2f s", step, seconds);
}

static int run(const pde_args *a)
{
  frond_domain *d = NULL;
  frond_nodes nd = {0};
  frond_pde *p = NULL;
  unsigned char *neumann = NULL;
  double *src = NULL, *cxy = NULL, *cu = NULL;
  frond_error err = {0};
  int rc = CLI_EXIT_FAIL;
  const frond_pde_exact *e = frond_pde_exact_by_name(a->exact ? a->exact : "franke");
  if (!e) {
    rc = cli_bad_value(SUB, "--exact must be franke, trig or quad, got '%s'", a->exact);
    goto done;
  }
  if (a->bc && strcmp(a->bc, "dirichlet") && strcmp(a->bc, "neumann-left")) {
    rc = cli_bad_value(SUB, "--bc must be dirichlet or neumann-left, got '%s'", a->bc);
    goto done;
  }
  if (frond_pde_create(&p, &err) != FROND_OK) {
    cli_error(SUB, "out of memory");
    goto done;
  }
  if ((rc = configure(p, a)) != CLI_EXIT_OK || (rc = distributed_setup(a)) != CLI_EXIT_OK)
    goto done;
  rc = CLI_EXIT_FAIL;
  if (a->out && cli_rank() == 0 && (rc = check_out(a)) != CLI_EXIT_OK) goto done;
  if ((rc = make_domain(a->domain ? a->domain : "square", &d)) != CLI_EXIT_OK) goto done;
  rc = CLI_EXIT_FAIL;
  if (a->verbose) cli_note(SUB, "generating about %d nodes", a->nodes);
  double tn = wall();
  frond_status st = frond_nodes_generate(d, a->nodes, a->seed, &nd, &err);
  progress("nodes", wall() - tn, a->verbose);
  if (st != FROND_OK) {
    cli_error(SUB, "%s", cli_message(&err, st));
    goto done;
  }
  if (a->verbose)
    cli_note(SUB, "%lld nodes, %lld on the boundary, spacing %.4g", (long long)nd.n,
             (long long)nd.nb, nd.h);
  int use_neumann = a->bc && !strcmp(a->bc, "neumann-left");
  neumann = calloc((size_t)nd.nb, 1);
  src = malloc((size_t)(nd.n + nd.nb) * sizeof *src); /* the source, then the boundary data */
  if (!neumann || !src) {
    cli_error(SUB, "out of memory for %lld nodes", (long long)nd.n);
    goto done;
  }
  if (use_neumann)
    for (frond_index i = 0; i < nd.nb; i++) neumann[i] = nd.normal[2 * i] < -0.5;
  frond_pde_frame fr;
  frond_pde_frame_of(&nd, &fr);
  frond_pde_manufacture(e, &fr, &nd, use_neumann ? neumann : NULL, src, src + nd.n);
  if (a->verbose) cli_note(SUB, "solving (%lld unknowns)", (long long)nd.n);
  double t0 = wall();
  st = frond_pde_solve_poisson(p, &nd, use_neumann ? neumann : NULL, src, src + nd.n);
  double seconds = wall() - t0;
  progress("solve", seconds, a->verbose);
  if (st < 0) {
    cli_error(SUB, "%s", frond_pde_last_message(p)[0] ? frond_pde_last_message(p)
                                                      : frond_strerror(st));
    goto done;
  }
  if (st > 0) cli_warning(SUB, "%s", frond_pde_last_message(p));
  int m = a->check > 0 ? a->check : 2000;
  cxy = check_points(d, &nd, m);
  cu = malloc((size_t)m * sizeof *cu);
  if (!cxy || !cu) {
    cli_error(SUB, "cannot place %d check points in the domain", m);
    goto done;
  }
  if (a->verbose) cli_note(SUB, "evaluating at %d check points", m);
  double tc = wall();
  st = frond_pde_eval(p, m, cxy, cu);
  progress("check", wall() - tc, a->verbose);
  if (st < 0) {
    cli_error(SUB, "evaluating the solution: %s", frond_strerror(st));
    goto done;
  }
  double emax = 0, ess = 0;
  for (int i = 0; i < m; i++) {
    double ei = fabs(cu[i] - frond_pde_exact_value(e, &fr, cxy[2 * i], cxy[2 * i + 1]));
    if (!(ei <= emax)) emax = ei; /* NaN wins */
    ess += ei * ei;
  }
  frond_pde_info in;
  frond_pde_get_info(p, &in);
  if (cli_rank() == 0)
    printf("nodes=%lld h=%.6g max_error=%.6g rms_error=%.6g seconds=%.6g assembly_seconds=%.6g "
         "solve_seconds=%.6g iterations=%d method=%s kernel=%s degree=%d stencil=%lld c=%.6g "
         "rcond=%.3g backward_error=%.3g refinement_steps=%d unknowns=%lld ghosts=%lld\n",
         (long long)nd.n, sqrt(frond_domain_area(d) / (double)nd.n), emax, sqrt(ess / m), seconds,
         in.assembly_seconds, in.solve_seconds, in.iterations, in.method, in.kernel, in.degree,
         (long long)in.stencil, in.c, in.rcond, in.backward_error, in.refinement_steps,
         (long long)in.unknowns, (long long)in.ghosts);
  if (a->out && cli_rank() == 0) {
    st = frond_pde_write(p, a->out, d, e, &fr, m, cxy);
    if (st != FROND_OK) {
      cli_error(SUB, "%s", frond_pde_last_message(p));
      goto done;
    }
    if (a->verbose) cli_note(SUB, "wrote %s", a->out);
  }
  rc = CLI_EXIT_OK;
done:
  free(cxy);
  free(cu);
  free(src);
  free(neumann);
  frond_nodes_free(&nd);
  frond_domain_destroy(&d);
  frond_pde_destroy(&p);
  return rc;
}

int cli_cmd_pde(int argc, char **argv)
{
  pde_args a = {0};
  a.nodes = 1000;
  a.check = 2000;
  a.seed = 1;
  int rc = parse_args(argc, argv, &a);
  if (rc >= 0) return rc;
  return run(&a);
}
