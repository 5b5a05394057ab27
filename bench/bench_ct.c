/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* bench_ct: how frond's Clough-Tocher interpolation scales with n, through
 * the library API.
 *
 *   bench/bench_ct [-m QUERIES] [-r REPEATS] [N ...]
 *                                  (default N: 10000 30000 100000 300000 1000000)
 *
 * For each n: n pseudo-random sites uniform in the unit square (fixed seed)
 * carrying Franke's function 1, and m queries (default 1,000,000) uniform in
 * the unit square in random order (a few fall outside the hull: NaN).
 *
 *   build   frond_mesh_delaunay (incremental) alone; frond_locator_create on
 *           that mesh; frond_interp_fit for ct-rbf-local (the default options:
 *           mq, Rippa c per patch set, tsvd) and for ct-nielson, which
 *           includes the Delaunay triangulation, and frond_interp_fit_mesh on
 *           the benchmark's own mesh, which is everything but the Delaunay:
 *           locator, gradient estimate and CT elements.  Each time is also
 *           shown over n log2 n (in ns), so that O(n log n) work gives a flat
 *           column.
 *   eval    frond_interp_eval of the m queries on the ct-rbf-local fit, values
 *           only and values with gradients, on omp_get_max_threads() threads
 *           and on one (omp_set_num_threads(1) around the call); the rate is
 *           queries per second per thread.  The RMS error against Franke's
 *           function over the queries inside the hull, and over those in
 *           [0.05, 0.95]^2 (away from the thin triangles along the hull), is
 *           shown for both schemes, with the count of non-finite values inside
 *           the hull or finite ones outside it (should be 0).
 *
 * OpenBLAS runs on one thread, as the CLI sets it (the local fits are small
 * dense systems); OPENBLAS_NUM_THREADS, when set, wins.  Times are wall clock
 * (CLOCK_MONOTONIC), the minimum of the repeats: -r, default 2 for n <= 10^5
 * and 1 above for the builds, 2 for every evaluation.  Output is Markdown.
 * Machines are shared and noisy: nothing here is an assertion. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <frond.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#define MAXSIZES 32

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* splitmix64, as bench_dense */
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
    fprintf(stderr, "bench_ct: out of memory (%zu bytes)\n", n);
    exit(1);
  }
  return p;
}

static void die(const char *what, frond_status st, const char *msg)
{
  fprintf(stderr, "bench_ct: %s: %s%s%s\n", what, frond_strerror(st), msg && *msg ? ": " : "",
          msg ? msg : "");
  exit(1);
}

static const char *env_or_unset(const char *name)
{
  const char *v = getenv(name);
  return v ? v : "(unset)";
}

/* As cli/common.c's cli_blas_single_thread(1): looked up at run time, since
 * frond links any LAPACK; a thread count the user asked for wins. */
static const char *blas_single_thread(void)
{
  void (*set)(int) = (void (*)(int))dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
  if (!set) return "not OpenBLAS: left as it is";
  if (getenv("OPENBLAS_NUM_THREADS")) return "OPENBLAS_NUM_THREADS set: left as it is";
  set(1);
  return "OpenBLAS set to 1 thread";
}

static int max_threads(void)
{
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

typedef struct result {
  frond_index n, ntri;
  double t_del, t_loc;
  double t_fit[2], t_fitmesh[2]; /* [0] ct-rbf-local, [1] ct-nielson */
  double rms[2], rms_in[2]; /* over the hull; over [0.05, 0.95]^2 */
  frond_index bad[2], outside;
  double t_val, t_grad, t_val1, t_grad1; /* eval: threads, one thread */
} result;

static const char *const scheme_names[2] = {"ct-rbf-local", "ct-nielson"};

static frond_interp *make_interp(int s)
{
  frond_interp *it = NULL;
  frond_error err;
  frond_status st = frond_interp_create(&it, frond_scheme_by_name(scheme_names[s]), &err);
  if (st != FROND_OK) die("frond_interp_create", st, err.message);
  return it;
}

/* Time one eval of m queries; nthreads 0: as OpenMP has it, else that many. */
static double time_eval(const frond_interp *it, frond_index m, const double *q, double *val,
                        double *grad, int nthreads)
{
#ifdef _OPENMP
  int saved = omp_get_max_threads();
  if (nthreads > 0) omp_set_num_threads(nthreads);
#else
  (void)nthreads;
#endif
  double t0 = now();
  frond_status st = frond_interp_eval(it, m, q, val, grad);
  double t = now() - t0;
#ifdef _OPENMP
  if (nthreads > 0) omp_set_num_threads(saved);
#endif
  if (st < 0) die("frond_interp_eval", st, frond_interp_last_message(it));
  return t;
}

static void bench_one(frond_index n, frond_index m, const double *q, int repeats, result *r)
{
  memset(r, 0, sizeof *r);
  r->n = n;
  double *xy = xmalloc(sizeof *xy * 2 * (size_t)n), *f = xmalloc(sizeof *f * (size_t)n);
  rng_state = 20240607u + (uint64_t)n;
  for (frond_index i = 0; i < n; i++) {
    xy[2 * i] = rng_uniform();
    xy[2 * i + 1] = rng_uniform();
    f[i] = franke(xy[2 * i], xy[2 * i + 1]);
  }
  frond_points *p = NULL;
  frond_error err;
  frond_status st = frond_points_create(&p, n, 1, xy, f, &err);
  if (st != FROND_OK) die("frond_points_create", st, err.message);

  frond_mesh *mesh = NULL;
  r->t_del = r->t_loc = INFINITY;
  for (int k = 0; k < repeats; k++) {
    frond_mesh_destroy(&mesh);
    double t0 = now();
    st = frond_mesh_delaunay(&mesh, n, xy, FROND_DELAUNAY_INCREMENTAL, &err);
    double t = now() - t0;
    if (st != FROND_OK) die("frond_mesh_delaunay", st, err.message);
    r->t_del = fmin(r->t_del, t);
    frond_locator *L = NULL;
    t0 = now();
    st = frond_locator_create(&L, mesh, &err);
    t = now() - t0;
    if (st != FROND_OK) die("frond_locator_create", st, err.message);
    r->t_loc = fmin(r->t_loc, t);
    frond_locator_destroy(&L);
  }
  r->ntri = frond_mesh_ntriangles(mesh);

  double *val = xmalloc(sizeof *val * (size_t)m), *grad = xmalloc(sizeof *grad * 2 * (size_t)m);
  const int eval_repeats = 2;
  for (int s = 0; s < 2; s++) {
    frond_interp *it = NULL;
    r->t_fit[s] = r->t_fitmesh[s] = INFINITY;
    for (int k = 0; k < repeats; k++) {
      frond_interp_destroy(&it);
      it = make_interp(s);
      double t0 = now();
      st = frond_interp_fit_mesh(it, mesh, f);
      double t = now() - t0;
      if (st < 0) die("frond_interp_fit_mesh", st, frond_interp_last_message(it));
      r->t_fitmesh[s] = fmin(r->t_fitmesh[s], t);
      frond_interp_destroy(&it);
      it = make_interp(s);
      t0 = now();
      st = frond_interp_fit(it, p);
      t = now() - t0;
      if (st < 0) die("frond_interp_fit", st, frond_interp_last_message(it));
      r->t_fit[s] = fmin(r->t_fit[s], t);
    }
    if (s == 0) {
      r->t_val = r->t_grad = r->t_val1 = r->t_grad1 = INFINITY;
      for (int k = 0; k < eval_repeats; k++) {
        r->t_val = fmin(r->t_val, time_eval(it, m, q, val, NULL, 0));
        r->t_grad = fmin(r->t_grad, time_eval(it, m, q, val, grad, 0));
        r->t_val1 = fmin(r->t_val1, time_eval(it, m, q, val, NULL, 1));
        r->t_grad1 = fmin(r->t_grad1, time_eval(it, m, q, val, grad, 1));
      }
    }
    /* accuracy on the values of a fresh eval; inside and outside from a
     * locator of the fit's own mesh */
    time_eval(it, m, q, val, NULL, 0);
    const frond_locator *L = NULL;
    frond_locator *own = NULL;
    st = frond_locator_create(&own, frond_interp_mesh(it), &err);
    if (st != FROND_OK) die("frond_locator_create", st, err.message);
    L = own;
    double sum = 0, sum_in = 0;
    frond_index inside = 0, interior = 0, bad = 0, outside = 0;
    for (frond_index i = 0; i < m; i++) {
      if (frond_locate(L, q[2 * i], q[2 * i + 1], NULL) < 0) {
        outside++;
        if (!isnan(val[i])) bad++; /* outside must be NaN */
        continue;
      }
      if (!isfinite(val[i])) {
        bad++;
        continue;
      }
      double e = val[i] - franke(q[2 * i], q[2 * i + 1]);
      sum += e * e;
      inside++;
      if (q[2 * i] >= 0.05 && q[2 * i] <= 0.95 && q[2 * i + 1] >= 0.05 && q[2 * i + 1] <= 0.95) {
        sum_in += e * e;
        interior++;
      }
    }
    frond_locator_destroy(&own);
    r->rms[s] = sqrt(sum / (double)(inside ? inside : 1));
    r->rms_in[s] = sqrt(sum_in / (double)(interior ? interior : 1));
    r->bad[s] = bad;
    r->outside = outside;
    frond_interp_destroy(&it);
  }
  free(val);
  free(grad);
  frond_mesh_destroy(&mesh);
  frond_points_destroy(&p);
  free(xy);
  free(f);
}

static double nlogn(frond_index n) { return (double)n * log2((double)n); }

int main(int argc, char **argv)
{
  frond_index m = 1000000, sizes[MAXSIZES];
  int ns = 0, repeats = 0;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "-m") && i + 1 < argc) m = (frond_index)atof(argv[++i]);
    else if (!strcmp(argv[i], "-r") && i + 1 < argc) repeats = atoi(argv[++i]);
    else if (argv[i][0] != '-' && ns < MAXSIZES) {
      double v = atof(argv[i]);
      if (!(v >= 3 && v <= 1e8)) {
        fprintf(stderr, "bench_ct: bad size '%s' (3..1e8)\n", argv[i]);
        return 2;
      }
      sizes[ns++] = (frond_index)v;
    } else {
      printf("usage: bench_ct [-m QUERIES] [-r REPEATS] [N ...]"
             " (default N: 10000 30000 100000 300000 1000000)\n");
      return !strcmp(argv[i], "-h") || !strcmp(argv[i], "--help") ? 0 : 2;
    }
  }
  if (m < 1 || repeats < 0) {
    fprintf(stderr, "bench_ct: -m must be positive and -r not negative\n");
    return 2;
  }
  if (ns == 0) {
    const frond_index def[] = {10000, 30000, 100000, 300000, 1000000};
    for (int k = 0; k < 5; k++) sizes[ns++] = def[k];
  }
  const char *blas = blas_single_thread();
  const int threads = max_threads();

  double *q = xmalloc(sizeof *q * 2 * (size_t)m);
  rng_state = 777;
  for (frond_index i = 0; i < 2 * m; i++) q[i] = rng_uniform();

  char rep_text[32] = "2 (n <= 1e5) or 1";
  if (repeats) snprintf(rep_text, sizeof rep_text, "%d", repeats);
  printf("<!-- bench_ct: frond %s; OMP_NUM_THREADS=%s (omp_get_max_threads %d) "
         "OPENBLAS_NUM_THREADS=%s OPENBLAS_CORETYPE=%s; %s; builds: minimum of %s runs, "
         "evaluations: minimum of 2 -->\n\n",
         frond_version(), env_or_unset("OMP_NUM_THREADS"), threads,
         env_or_unset("OPENBLAS_NUM_THREADS"), env_or_unset("OPENBLAS_CORETYPE"), blas, rep_text);
  fflush(stdout);
  result *res = xmalloc(sizeof *res * (size_t)ns);
  for (int k = 0; k < ns; k++) {
    int rep = repeats ? repeats : (sizes[k] <= 100000 ? 2 : 1);
    double t0 = now();
    bench_one(sizes[k], m, q, rep, &res[k]);
    fprintf(stderr, "bench_ct: n = %lld done (%.1f s)\n", (long long)sizes[k], now() - t0);
  }

  printf("### Build: Delaunay, locator, gradients and CT elements (%d threads)\n\n", threads);
  printf("| n | triangles | Delaunay s | locator s | ct-rbf-local fit s | ct-rbf-local fit_mesh s "
         "| ct-nielson fit s | ct-nielson fit_mesh s |\n");
  printf("|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int k = 0; k < ns; k++) {
    const result *r = &res[k];
    printf("| %lld | %lld | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f |\n", (long long)r->n,
           (long long)r->ntri, r->t_del, r->t_loc, r->t_fit[0], r->t_fitmesh[0], r->t_fit[1],
           r->t_fitmesh[1]);
  }
  printf("\nThe same times over n log2 n, in ns (a flat column is O(n log n)):\n\n");
  printf("| n | n log2 n | Delaunay | locator | ct-rbf-local fit | ct-rbf-local fit_mesh "
         "| ct-nielson fit | ct-nielson fit_mesh |\n");
  printf("|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int k = 0; k < ns; k++) {
    const result *r = &res[k];
    double d = nlogn(r->n) / 1e9;
    printf("| %lld | %.3g | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f |\n", (long long)r->n,
           nlogn(r->n), r->t_del / d, r->t_loc / d, r->t_fit[0] / d, r->t_fitmesh[0] / d,
           r->t_fit[1] / d, r->t_fitmesh[1] / d);
  }

  printf("\n### Evaluation: frond_interp_eval of %lld random-order queries (ct-rbf-local fit)\n\n",
         (long long)m);
  printf("| n | values s (%d thr) | values Mq/s/thread | values+grad s (%d thr) "
         "| values+grad Mq/s/thread | values s (1 thr) | values Mq/s (1 thr) "
         "| values+grad s (1 thr) | values+grad Mq/s (1 thr) | ns/query (1 thr, values) |\n",
         threads, threads);
  printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int k = 0; k < ns; k++) {
    const result *r = &res[k];
    double mq = (double)m / 1e6;
    printf("| %lld | %.3f | %.2f | %.3f | %.2f | %.3f | %.2f | %.3f | %.2f | %.0f |\n",
           (long long)r->n, r->t_val, mq / r->t_val / threads, r->t_grad,
           mq / r->t_grad / threads, r->t_val1, mq / r->t_val1, r->t_grad1, mq / r->t_grad1,
           r->t_val1 / (double)m * 1e9);
  }

  printf("\n### Accuracy on the same queries (Franke's function 1)\n\n");
  printf("| n | queries outside the hull | ct-rbf-local RMS error | ct-nielson RMS error "
         "| ct-nielson / ct-rbf-local | ct-rbf-local interior RMS | ct-nielson interior RMS "
         "| ct-nielson / ct-rbf-local (interior) | non-finite inside, or finite outside |\n");
  printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  int failed = 0;
  for (int k = 0; k < ns; k++) {
    const result *r = &res[k];
    printf("| %lld | %lld | %.2e | %.2e | %.2f | %.2e | %.2e | %.2f | %lld, %lld |\n",
           (long long)r->n, (long long)r->outside, r->rms[0], r->rms[1], r->rms[1] / r->rms[0],
           r->rms_in[0], r->rms_in[1], r->rms_in[1] / r->rms_in[0], (long long)r->bad[0],
           (long long)r->bad[1]);
    failed |= r->bad[0] || r->bad[1];
  }

  /* what these show, from the numbers above only */
  const result *a = &res[0], *b = &res[ns - 1];
  printf("\nWhat these show: from n = %lld to n = %lld (%.0fx the sites) the Delaunay "
         "triangulation took %.3f s to %.3f s (%.1f to %.1f ns per n log2 n), the whole "
         "ct-rbf-local fit %.3f s to %.3f s (%.1f to %.1f ns per n log2 n; %.0f%% of it the "
         "Delaunay at the largest n) and the ct-nielson fit %.3f s to %.3f s (%.1f to %.1f). ",
         (long long)a->n, (long long)b->n, (double)b->n / (double)a->n, a->t_del, b->t_del,
         a->t_del / nlogn(a->n) * 1e9, b->t_del / nlogn(b->n) * 1e9, a->t_fit[0], b->t_fit[0],
         a->t_fit[0] / nlogn(a->n) * 1e9, b->t_fit[0] / nlogn(b->n) * 1e9,
         100 * b->t_del / b->t_fit[0], a->t_fit[1], b->t_fit[1],
         a->t_fit[1] / nlogn(a->n) * 1e9, b->t_fit[1] / nlogn(b->n) * 1e9);
  printf("Evaluating %lld random-order queries on one thread ran at %.2f M/s at n = %lld and "
         "%.2f M/s at n = %lld (values only; %.2f and %.2f M/s with gradients); on %d threads "
         "the per-thread rate was %.2f M/s at n = %lld. ",
         (long long)m, m / a->t_val1 / 1e6, (long long)a->n, m / b->t_val1 / 1e6,
         (long long)b->n, m / a->t_grad1 / 1e6, m / b->t_grad1 / 1e6, threads,
         m / b->t_val / 1e6 / threads, (long long)b->n);
  printf("The RMS error over the hull went from %.2e to %.2e (ct-rbf-local) and from %.2e to "
         "%.2e (ct-nielson) over that range, and over the interior [0.05, 0.95]^2 from %.2e to "
         "%.2e and from %.2e to %.2e%s.\n",
         a->rms[0], b->rms[0], a->rms[1], b->rms[1], a->rms_in[0], b->rms_in[0], a->rms_in[1],
         b->rms_in[1],
         failed ? "; SOME VALUES WERE NON-FINITE INSIDE THE HULL OR FINITE OUTSIDE IT"
                : ", with no non-finite value inside the hull and NaN at every query outside");
  free(res);
  free(q);
  return failed;
}
