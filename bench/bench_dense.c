/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* bench_dense: frond's dense global MQ fit against LAPACK's dgetrf alone, the
 * LDL^T and truncated-eigen fits beside it, and the throughput of
 * frond_rbf_eval.
 *
 *   bench/bench_dense [-m QUERIES] [-r REPEATS] [N ...]     (default N: 1000 2000 4000)
 *
 * For each n: n pseudo-random sites in the unit square (fixed seed) with
 * Franke's function, c = 1.25 D / sqrt(n) (Franke; D from
 * frond_min_enclosing_circle).
 *
 *   fit     frond_rbf_fit (kernel mq, fixed c, solver lu, degree 0): checks,
 *           assembly, factorization, condition estimate and solve, against
 *           dgetrf alone on the same (n+1) x (n+1) matrix [A 1; 1^T 0], which
 *           this file assembles itself with the MQ formula (its assembly time,
 *           one thread, into memory already touched, is shown for scale).  The
 *           ratio is the price of everything frond does beyond the LU
 *           factorization.
 *   eval    frond_rbf_eval of m queries (default 100,000): values only, and
 *           values with gradients; Mevals/s = m n / time / 1e6.  For scale, a
 *           plain fused single-threaded loop sum_j a_j sqrt(c^2 + r_j^2) over
 *           frond's own coefficients is timed as well.
 *
 * Every time is wall clock (CLOCK_MONOTONIC), the minimum of the repeats
 * (default 5; the LU fit, the LDL^T fit and dgetrf alone take turns in each
 * round, so that their ratios see the same load).  Output is Markdown tables.  Machines are shared and noisy:
 * read the ratios, not the seconds; nothing here is an assertion. */
#define _DEFAULT_SOURCE /* fork, pipe */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <frond.h>

/* LAPACK, declared here so that the benchmark depends on no private header. */
void dgetrf_(const int *m, const int *n, double *a, const int *lda, int *ipiv, int *info);
void dgetrs_(const char *trans, const int *n, const int *nrhs, const double *a, const int *lda,
             const int *ipiv, double *b, const int *ldb, int *info, size_t trans_len);

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* splitmix64: a small, fixed, portable generator */
static uint64_t rng_state;
static double rng_uniform(void)
{
  uint64_t z = (rng_state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return (double)(z >> 11) * 0x1.0p-53;
}

static double franke(double x, double y)
{
  return 0.75 * exp(-((9 * x - 2) * (9 * x - 2) + (9 * y - 2) * (9 * y - 2)) / 4) +
         0.75 * exp(-(9 * x + 1) * (9 * x + 1) / 49 - (9 * y + 1) / 10) +
         0.5 * exp(-((9 * x - 7) * (9 * x - 7) + (9 * y - 3) * (9 * y - 3)) / 4) -
         0.2 * exp(-(9 * x - 4) * (9 * x - 4) - (9 * y - 7) * (9 * y - 7));
}

static void *xmalloc(size_t n)
{
  void *p = malloc(n ? n : 1);
  if (!p) {
    fprintf(stderr, "bench_dense: out of memory (%zu bytes)\n", n);
    exit(1);
  }
  return p;
}

static void die(const char *what, frond_status st, const frond_rbf *r)
{
  fprintf(stderr, "bench_dense: %s: %s%s%s\n", what, frond_strerror(st), r ? ": " : "",
          r ? frond_rbf_last_message(r) : "");
  exit(1);
}

/* The augmented MQ system [A 1; 1^T 0], column-major, N = n + 1. */
static void assemble_mq(int n, const double *xy, double c, double *M)
{
  const size_t N = (size_t)n + 1;
  for (int j = 0; j < n; j++) {
    for (int i = 0; i < n; i++) {
      double dx = xy[2 * i] - xy[2 * j], dy = xy[2 * i + 1] - xy[2 * j + 1];
      M[i + j * N] = sqrt(c * c + dx * dx + dy * dy);
    }
    M[n + j * N] = 1.0;
    M[j + n * N] = 1.0;
  }
  M[n + n * N] = 0.0;
}

typedef struct result {
  int n;
  double c, t_fit, t_getrf, t_asm, coef_diff;
  double t_ldlt, t_tsvd;            /* the other dense fits */
  double mb_lu, mb_ldlt, mb_tsvd;   /* peak resident MB of a process that only fits */
  double mb_none;                   /* ... of the same process without the fit */
  double t_val, t_grad, t_ref;
} result;

/* Fit once with solver s and return the best of `repeats` times. */
static double time_fit(frond_rbf *r, const frond_solver *s, int n, const double *xy,
                       const double *f, int repeats)
{
  frond_status st = frond_rbf_set_solver(r, s);
  if (st < 0) die("rbf_set_solver", st, r);
  double best = INFINITY;
  for (int k = 0; k < repeats; k++) {
    double t0 = now();
    st = frond_rbf_fit(r, n, xy, 1, f);
    double t = now() - t0;
    if (st < 0) die("rbf_fit", st, r);
    if (t < best) best = t;
  }
  return best;
}

/* The peak resident memory (MB) of a fresh process (this program run again
 * with --fit-child: a plain fork would inherit dead OpenBLAS and OpenMP
 * thread pools and hang) that makes one fit with solver s: the figure
 * beside each time, so that copies show.  The child reports its own
 * high-water mark (VmHWM) through a pipe: the rusage of a forked child
 * carries the parent's resident set at the fork into ru_maxrss through the
 * exec, which would put this benchmark's own arrays into every figure. */
static double peak_mb(const char *solver, int n)
{
  fflush(NULL);
  char ns[32];
  snprintf(ns, sizeof ns, "%d", n);
  int fd[2];
  if (pipe(fd) < 0) return NAN;
  pid_t pid = fork();
  if (pid < 0) {
    close(fd[0]), close(fd[1]);
    return NAN;
  }
  if (pid == 0) {
    close(fd[0]);
    if (dup2(fd[1], STDOUT_FILENO) < 0) _exit(127);
    execl("/proc/self/exe", "bench_dense", "--fit-child", solver, ns, (char *)NULL);
    _exit(127);
  }
  close(fd[1]);
  char buf[64] = {0};
  ssize_t got = 0, r;
  while (got < (ssize_t)sizeof buf - 1 && (r = read(fd[0], buf + got, sizeof buf - 1 - got)) > 0)
    got += r;
  close(fd[0]);
  int status = 0;
  if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return NAN;
  double kb = strtod(buf, NULL);
  return kb > 0 ? kb / 1024.0 : NAN;
}

/* The benchmark's data at size n (sites, Franke's values, Franke's c): the
 * same in the parent and in the measuring children. */
static double make_data(int n, double **xy_out, double **f_out)
{
  rng_state = 20240607u + (uint64_t)n;
  double *xy = xmalloc(sizeof(double) * 2 * (size_t)n);
  double *f = xmalloc(sizeof(double) * (size_t)n);
  for (int i = 0; i < n; i++) {
    xy[2 * i] = rng_uniform();
    xy[2 * i + 1] = rng_uniform();
    f[i] = franke(xy[2 * i], xy[2 * i + 1]);
  }
  double cx, cy, rad;
  frond_error err;
  frond_status st = frond_min_enclosing_circle(n, xy, &cx, &cy, &rad, &err);
  if (st < 0) die("min_enclosing_circle", st, NULL);
  *xy_out = xy;
  *f_out = f;
  return 1.25 * (2.0 * rad) / sqrt((double)n);
}

/* --fit-child SOLVER N: one fit and exit (0 on success), for peak_mb. */
static int fit_child(const char *solver, int n)
{
  double *xy, *f;
  double c = make_data(n, &xy, &f);
  frond_rbf *r = NULL;
  const int fit = strcmp(solver, "none") != 0; /* none: the process without a fit */
  if (frond_rbf_create(&r, frond_kernel_mq, NULL) < 0 || frond_rbf_set_c(r, c) < 0 ||
      frond_rbf_set_degree(r, 0) < 0 ||
      (fit && (!frond_solver_by_name(solver) ||
               frond_rbf_set_solver(r, frond_solver_by_name(solver)) < 0)))
    return 1;
  if (fit && frond_rbf_fit(r, n, xy, 1, f) < 0) return 1;
  FILE *st = fopen("/proc/self/status", "r");
  char line[256];
  long kb = -1;
  while (st && fgets(line, sizeof line, st))
    if (!strncmp(line, "VmHWM:", 6)) kb = strtol(line + 6, NULL, 10);
  if (st) fclose(st);
  printf("%ld\n", kb);
  return kb > 0 ? 0 : 1;
}

static void bench_one(int n, frond_index m, int repeats, result *res)
{
  double *xy, *f;
  const double c = make_data(n, &xy, &f);
  frond_error err;
  frond_status st;
  res->n = n;
  res->c = c;

  /* frond's fit */
  frond_rbf *r = NULL;
  st = frond_rbf_create(&r, frond_kernel_mq, &err);
  if (st < 0) die("rbf_create", st, NULL);
  if ((st = frond_rbf_set_c(r, c)) < 0 || (st = frond_rbf_set_degree(r, 0)) < 0)
    die("rbf setters", st, r);
  res->t_tsvd = n <= 4000 ? time_fit(r, frond_solver_tsvd, n, xy, f, repeats) : NAN;
  res->mb_lu = peak_mb(frond_solver_lu->name, n);
  res->mb_ldlt = peak_mb(frond_solver_ldlt->name, n);
  res->mb_tsvd = n <= 4000 ? peak_mb(frond_solver_tsvd->name, n) : NAN;
  res->mb_none = peak_mb("none", n);

  /* The LU fit, the LDL^T fit and dgetrf alone on the same matrix (assembly
   * and copies not timed with it) take turns in each round, so that the
   * ratios compare runs under the same load of this shared machine; the
   * minimum of each over the rounds. */
  const int N = n + 1;
  const size_t NN = (size_t)N * (size_t)N;
  double *M0 = xmalloc(sizeof(double) * NN), *M = xmalloc(sizeof(double) * NN);
  int *ipiv = xmalloc(sizeof(int) * (size_t)N);
  res->t_asm = INFINITY;
  for (int k = 0; k < repeats; k++) {
    double t0 = now();
    assemble_mq(n, xy, c, M0);
    double t = now() - t0;
    if (t < res->t_asm) res->t_asm = t;
  }
  frond_rbf *rl = NULL;
  if ((st = frond_rbf_create(&rl, frond_kernel_mq, &err)) < 0) die("rbf_create", st, NULL);
  if ((st = frond_rbf_set_c(rl, c)) < 0 || (st = frond_rbf_set_degree(rl, 0)) < 0)
    die("rbf setters", st, rl);
  res->t_fit = res->t_ldlt = res->t_getrf = INFINITY;
  for (int k = 0; k < repeats; k++) {
    res->t_fit = fmin(res->t_fit, time_fit(r, frond_solver_lu, n, xy, f, 1)); /* r kept below */
    res->t_ldlt = fmin(res->t_ldlt, time_fit(rl, frond_solver_ldlt, n, xy, f, 1));
    memcpy(M, M0, sizeof(double) * NN);
    int info = 0;
    double t0 = now();
    dgetrf_(&N, &N, M, &N, ipiv, &info);
    double t = now() - t0;
    if (info != 0) {
      fprintf(stderr, "bench_dense: dgetrf info %d at n = %d\n", info, n);
      exit(1);
    }
    if (t < res->t_getrf) res->t_getrf = t;
  }
  frond_rbf_destroy(&rl);
  /* Same system? Solve it and compare with frond's coefficients. */
  double *b = xmalloc(sizeof(double) * (size_t)N);
  memcpy(b, f, sizeof(double) * (size_t)n);
  b[n] = 0.0;
  int one = 1, info = 0;
  dgetrs_("N", &N, &one, M, &N, ipiv, b, &N, &info, 1);
  frond_index ncoef = 0;
  const double *a = frond_rbf_coefficients(r, &ncoef);
  /* frond's coefficients are those of its normalized frame (sites over
   * scale, values over fscale): the MQ part maps back by fscale / scale */
  double fr_scale, fr_fscale;
  frond_rbf_frame(r, NULL, NULL, &fr_scale, &fr_fscale);
  double dmax = 0, amax = 0;
  for (int i = 0; i < n; i++) {
    dmax = fmax(dmax, fabs(a[i] * fr_fscale / fr_scale - b[i]));
    amax = fmax(amax, fabs(b[i]));
  }
  res->coef_diff = amax > 0 ? dmax / amax : dmax;
  free(M0);
  free(M);
  free(ipiv);
  free(b);

  /* evaluation */
  double *q = xmalloc(sizeof(double) * 2 * (size_t)m);
  rng_state = 7;
  for (frond_index i = 0; i < 2 * m; i++) q[i] = rng_uniform();
  double *val = xmalloc(sizeof(double) * (size_t)m);
  double *grad = xmalloc(sizeof(double) * 2 * (size_t)m);
  res->t_val = res->t_grad = res->t_ref = INFINITY;
  for (int k = 0; k < repeats; k++) {
    double t0 = now();
    st = frond_rbf_eval(r, m, q, val, NULL, NULL);
    double t1 = now();
    if (st < 0) die("rbf_eval", st, r);
    st = frond_rbf_eval(r, m, q, val, grad, NULL);
    double t2 = now();
    if (st < 0) die("rbf_eval (gradient)", st, r);
    res->t_val = fmin(res->t_val, t1 - t0);
    res->t_grad = fmin(res->t_grad, t2 - t1);
  }
  /* the reference: one thread, one fused loop, no blocking, over frond's
   * coefficients mapped back to the caller's units */
  double *ac = xmalloc(sizeof(double) * (size_t)n);
  for (int j = 0; j < n; j++) ac[j] = a[j] * fr_fscale / fr_scale;
  const double c2 = c * c, a0 = a[n] * fr_fscale;
  volatile double sink = 0;
  for (int k = 0; k < repeats; k++) {
    double t0 = now(), acc = 0;
    for (frond_index i = 0; i < m; i++) {
      double qx = q[2 * i], qy = q[2 * i + 1], s = 0;
      for (int j = 0; j < n; j++) {
        double dx = qx - xy[2 * j], dy = qy - xy[2 * j + 1];
        s += ac[j] * sqrt(c2 + dx * dx + dy * dy);
      }
      acc += s + a0;
    }
    double t = now() - t0;
    sink = acc;
    res->t_ref = fmin(res->t_ref, t);
  }
  (void)sink;
  free(ac);
  frond_rbf_destroy(&r);
  free(q);
  free(val);
  free(grad);
  free(xy);
  free(f);
}

static const char *env_or_unset(const char *name)
{
  const char *v = getenv(name);
  return v ? v : "(unset)";
}

int main(int argc, char **argv)
{
  if (argc == 4 && !strcmp(argv[1], "--fit-child")) return fit_child(argv[2], atoi(argv[3]));
  frond_index m = 100000;
  int repeats = 5;
  int sizes[64], ns = 0;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "-m") && i + 1 < argc) {
      m = strtoll(argv[++i], NULL, 10);
    } else if (!strcmp(argv[i], "-r") && i + 1 < argc) {
      repeats = atoi(argv[++i]);
    } else if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
      printf("usage: bench_dense [-m QUERIES] [-r REPEATS] [N ...]"
             "   (default N: 1000 2000 4000)\n");
      return 0;
    } else {
      char *end;
      long v = strtol(argv[i], &end, 10);
      if (*end || v < 2 || v > 40000 || ns >= 64) {
        fprintf(stderr, "bench_dense: bad size '%s' (2..40000)\n", argv[i]);
        return 2;
      }
      sizes[ns++] = (int)v;
    }
  }
  if (m < 1 || repeats < 1) {
    fprintf(stderr, "bench_dense: -m and -r must be positive\n");
    return 2;
  }
  if (ns == 0) {
    sizes[ns++] = 1000;
    sizes[ns++] = 2000;
    sizes[ns++] = 4000;
  }

  printf("<!-- bench_dense: frond %s; OPENBLAS_NUM_THREADS=%s OMP_NUM_THREADS=%s "
         "OPENBLAS_CORETYPE=%s; minimum of %d runs -->\n\n",
         frond_version(), env_or_unset("OPENBLAS_NUM_THREADS"), env_or_unset("OMP_NUM_THREADS"),
         env_or_unset("OPENBLAS_CORETYPE"), repeats);
  fflush(stdout);
  result *res = xmalloc(sizeof(result) * (size_t)ns);
  for (int k = 0; k < ns; k++) {
    bench_one(sizes[k], m, repeats, &res[k]);
    fprintf(stderr, "bench_dense: n = %d done\n", sizes[k]);
  }

  printf("### Fit: frond_rbf_fit (mq, fixed c, lu, degree 0) vs dgetrf alone\n\n");
  printf("| n | c | frond fit s | dgetrf s | frond fit / dgetrf "
         "| bench assembly s (1 thread, warm memory) "
         "| coef rel diff |\n");
  printf("|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int k = 0; k < ns; k++)
    printf("| %d | %.4g | %.3f | %.3f | %.2f | %.3f | %.1e |\n", res[k].n, res[k].c, res[k].t_fit,
           res[k].t_getrf, res[k].t_fit / res[k].t_getrf, res[k].t_asm, res[k].coef_diff);
  printf("\n### The dense solvers: whole fits (mq, fixed c, degree 0) and peak memory\n\n");
  printf("| n | lu fit s | ldlt fit s | ldlt / lu | tsvd fit s | tsvd / lu "
         "| lu peak MB | ldlt peak MB | tsvd peak MB | no fit peak MB | one n^2 array MB |\n");
  printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int k = 0; k < ns; k++) {
    double N = res[k].n + 1.0;
    printf("| %d | %.3f | %.3f | %.2f | %.3f | %.2f | %.0f | %.0f | %.0f | %.0f | %.0f |\n",
           res[k].n, res[k].t_fit, res[k].t_ldlt, res[k].t_ldlt / res[k].t_fit, res[k].t_tsvd,
           res[k].t_tsvd / res[k].t_fit, res[k].mb_lu, res[k].mb_ldlt, res[k].mb_tsvd,
           res[k].mb_none, 8.0 * N * N / (1024.0 * 1024.0));
  }
  printf("\n### Evaluation: frond_rbf_eval of %lld points\n\n", (long long)m);
  printf("| n | values s | values Mevals/s | values+grad s | values+grad Mevals/s "
         "| fused loop s (1 thread) | fused loop Mevals/s |\n");
  printf("|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int k = 0; k < ns; k++) {
    double w = (double)m * res[k].n / 1e6;
    printf("| %d | %.3f | %.0f | %.3f | %.0f | %.3f | %.0f |\n", res[k].n, res[k].t_val,
           w / res[k].t_val, res[k].t_grad, w / res[k].t_grad, res[k].t_ref, w / res[k].t_ref);
  }

  /* what these show, from the numbers above only */
  double rlo = INFINITY, rhi = 0, dmax = 0, vlo = INFINITY, vhi = 0, glo = INFINITY, ghi = 0;
  double llo = INFINITY, lhi = 0, mlo = INFINITY, mhi = 0;
  for (int k = 0; k < ns; k++) {
    double mr = (res[k].mb_ldlt - res[k].mb_none) / (res[k].mb_lu - res[k].mb_none);
    mlo = fmin(mlo, mr);
    mhi = fmax(mhi, mr);
    llo = fmin(llo, res[k].t_ldlt / res[k].t_fit);
    lhi = fmax(lhi, res[k].t_ldlt / res[k].t_fit);
    double r = res[k].t_fit / res[k].t_getrf;
    rlo = fmin(rlo, r);
    rhi = fmax(rhi, r);
    dmax = fmax(dmax, res[k].coef_diff);
    vlo = fmin(vlo, res[k].t_ref / res[k].t_val);
    vhi = fmax(vhi, res[k].t_ref / res[k].t_val);
    glo = fmin(glo, res[k].t_grad / res[k].t_val);
    ghi = fmax(ghi, res[k].t_grad / res[k].t_val);
  }
  printf("\nWhat these show: over n = %d to %d, frond's whole fit took %.2f to %.2f times "
         "dgetrf alone on the same matrix, and its coefficients differed from the benchmark's "
         "own dgetrs solution by at most %.1e (relative).  frond_rbf_eval ran %.2f to %.2f "
         "times as fast (on its OpenMP threads) as the plain single-threaded loop over the "
         "same coefficients, and "
         "values with gradients took %.2f to %.2f times as long as values alone.  The LDL^T "
         "fit took %.2f to %.2f times the LU fit, and above the same process without a fit "
         "its peak memory was %.2f to %.2f times the LU fit's.\n",
         res[0].n, res[ns - 1].n, rlo, rhi, dmax, vlo, vhi, glo, ghi, llo, lhi, mlo, mhi);
  free(res);
  return 0;
}
