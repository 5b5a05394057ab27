/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The Poisson solver: manufactured solutions against finite differences, Kansa and RBF-FD
 * accuracy and convergence on generated nodes, exactness on quadratics, invariance to motion,
 * scale and node order, Neumann conditions, the refusals, and the output files. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "testutil.h"

typedef struct problem {
  frond_domain *d;
  frond_nodes nodes;
  unsigned char *neumann;
  double *src; /* the source at every node */
  double *g;   /* the boundary data */
  frond_pde_frame frame;
  const frond_pde_exact *e;
} problem;

static void problem_make_seeded(problem *P, frond_domain *d, frond_index n, const char *exact,
                                int neumann_left, unsigned long long seed)
{
  memset(P, 0, sizeof *P);
  frond_error err;
  P->d = d;
  ck_assert_msg(frond_nodes_generate(d, n, seed, &P->nodes, &err) == FROND_OK, "%s",
                err.message);
  P->e = frond_pde_exact_by_name(exact);
  ck_assert_ptr_nonnull(P->e);
  P->neumann = calloc((size_t)P->nodes.nb, 1);
  P->src = malloc((size_t)P->nodes.n * sizeof *P->src);
  P->g = malloc((size_t)P->nodes.nb * sizeof *P->g);
  ck_assert(P->neumann && P->src && P->g);
  if (neumann_left)
    for (frond_index i = 0; i < P->nodes.nb; i++) P->neumann[i] = P->nodes.normal[2 * i] < -0.5;
  frond_pde_frame_of(&P->nodes, &P->frame);
  frond_pde_manufacture(P->e, &P->frame, &P->nodes, neumann_left ? P->neumann : NULL, P->src,
                        P->g);
}

static void problem_make(problem *P, frond_domain *d, frond_index n, const char *exact,
                         int neumann_left)
{
  problem_make_seeded(P, d, n, exact, neumann_left, 7);
}

static void problem_free(problem *P)
{
  frond_nodes_free(&P->nodes);
  frond_domain_destroy(&P->d);
  free(P->neumann);
  free(P->src);
  free(P->g);
}

static frond_domain *square(double x0, double y0, double side)
{
  frond_domain *d = NULL;
  frond_error err;
  ck_assert(frond_domain_square(&d, x0, y0, side, &err) == FROND_OK);
  return d;
}

static frond_domain *disk(double cx, double cy, double r)
{
  frond_domain *d = NULL;
  frond_error err;
  ck_assert(frond_domain_disk(&d, cx, cy, r, &err) == FROND_OK);
  return d;
}

/* The largest error at m Halton points of the domain's box that lie inside it. */
static double max_error(const frond_pde *p, const problem *P, int m)
{
  double box[4] = {INFINITY, -INFINITY, INFINITY, -INFINITY};
  for (frond_index i = 0; i < P->nodes.n; i++) {
    box[0] = fmin(box[0], P->nodes.xy[2 * i]);
    box[1] = fmax(box[1], P->nodes.xy[2 * i]);
    box[2] = fmin(box[2], P->nodes.xy[2 * i + 1]);
    box[3] = fmax(box[3], P->nodes.xy[2 * i + 1]);
  }
  double *xy = malloc(2 * (size_t)m * sizeof *xy), *u = malloc((size_t)m * sizeof *u);
  int got = 0;
  for (int k = 1; got < m; k++) {
    double h2 = 0, h3 = 0, f = 0.5;
    for (int j = k; j; j /= 2, f *= 0.5) h2 += f * (j % 2);
    f = 1.0 / 3;
    for (int j = k; j; j /= 3, f /= 3) h3 += f * (j % 3);
    double x = box[0] + h2 * (box[1] - box[0]), y = box[2] + h3 * (box[3] - box[2]);
    if (!frond_domain_contains(P->d, x, y)) continue;
    xy[2 * got] = x;
    xy[2 * got + 1] = y;
    got++;
  }
  ck_assert(frond_pde_eval(p, m, xy, u) == FROND_OK);
  double e = 0;
  for (int i = 0; i < m; i++) {
    double d = fabs(u[i] - frond_pde_exact_value(P->e, &P->frame, xy[2 * i], xy[2 * i + 1]));
    if (!(d <= e)) e = d;
  }
  free(xy);
  free(u);
  return e;
}

static frond_pde *solver(const char *method, const char *const *kv)
{
  frond_pde *p = NULL;
  ck_assert(frond_pde_create(&p, NULL) == FROND_OK);
  ck_assert(frond_pde_set_option(p, "method", method) == FROND_OK);
  for (int i = 0; kv && kv[i]; i += 2)
    ck_assert_msg(frond_pde_set_option(p, kv[i], kv[i + 1]) == FROND_OK, "%s=%s: %s", kv[i],
                  kv[i + 1], frond_pde_last_message(p));
  return p;
}

static double solve_error(const char *method, const char *const *kv, problem *P, int neumann)
{
  frond_pde *p = solver(method, kv);
  frond_status st =
      frond_pde_solve_poisson(p, &P->nodes, neumann ? P->neumann : NULL, P->src, P->g);
  ck_assert_msg(st >= 0, "%s: %s", method, frond_pde_last_message(p));
  double e = max_error(p, P, 1000);
  frond_pde_destroy(&p);
  return e;
}

START_TEST(exact_solutions_match_differences)
{
  for (int k = 0; frond_pde_exact_at(k); k++) {
    const frond_pde_exact *e = frond_pde_exact_at(k);
    for (int t = 0; t < 20; t++) {
      double x = 0.05 * t, y = 1 - 0.045 * t, h = 1e-4, ux, uy;
      e->grad(x, y, &ux, &uy);
      double dx = (e->u(x + h, y) - e->u(x - h, y)) / (2 * h);
      double dy = (e->u(x, y + h) - e->u(x, y - h)) / (2 * h);
      double lap = (e->u(x + h, y) + e->u(x - h, y) + e->u(x, y + h) + e->u(x, y - h) -
                    4 * e->u(x, y)) / (h * h);
      REQUIRE(fabs(ux - dx) < 1e-6 * (1 + fabs(ux)));
      REQUIRE(fabs(uy - dy) < 1e-6 * (1 + fabs(uy)));
      REQUIRE(fabs(e->lap(x, y) - lap) < 1e-4 * (1 + fabs(lap)));
    }
  }
  ck_assert_ptr_null(frond_pde_exact_by_name("nope"));
}
END_TEST

START_TEST(kansa_accurate_on_the_square)
{
  problem P;
  problem_make(&P, square(0, 0, 1), 400, "franke", 0);
  double e = solve_error("kansa", NULL, &P, 0);
  /* measured over node seeds 1..8 at this size: 5e-5 to 2.5e-4 (and 7e-7 to 1.1e-5 at 800
   * nodes, the size bench/pde.py reports) */
  ck_assert_msg(e < 5e-4, "kansa franke max error %g at n = %lld", e, (long long)P.nodes.n);
  double en = solve_error("kansa", NULL, &P, 0);
  ck_assert(e == en); /* deterministic */
  problem_free(&P);

  problem_make(&P, square(0, 0, 1), 400, "franke", 1);
  double eneu = solve_error("kansa", NULL, &P, 1);
  ck_assert_msg(eneu < 1e-3, "kansa Neumann-left max error %g", eneu);
  const char *lu[] = {"solver", "lu", NULL};
  double elu = solve_error("kansa", lu, &P, 1);
  ck_assert_msg(elu < 1e-3, "kansa lu max error %g", elu);
  problem_free(&P);
}
END_TEST

START_TEST(kansa_loo_beats_a_poor_c)
{
  problem P;
  problem_make(&P, square(0, 0, 1), 300, "franke", 0);
  double e_loo = solve_error("kansa", NULL, &P, 0);
  const char *small[] = {"shape", "0.02", NULL};
  double e_small = solve_error("kansa", small, &P, 0);
  ck_assert_msg(e_loo < 0.1 * e_small, "loo %g against c = 0.02: %g", e_loo, e_small);
  problem_free(&P);
}
END_TEST

/* Motion and scale: the same problem moved and scaled by 1e-100 and 1e50 (the solution
 * carried along in its frame) is solved as well. */
START_TEST(invariant_to_motion_and_scale)
{
  const double scales[] = {1, 1e-100, 1e-150, 1e50};
  const char *methods[] = {"kansa", "rbf-fd"};
  for (int m = 0; m < 2; m++) {
    double e1 = 0;
    for (int s = 0; s < 4; s++) {
      problem P;
      problem_make(&P, square(3 * scales[s], -7 * scales[s], scales[s]), 400, "franke", 1);
      double e = solve_error(methods[m], NULL, &P, 1);
      if (s == 0) e1 = e;
      ck_assert_msg(isfinite(e) && e < 3 * e1 + 1e-12, "%s at scale %g: %g against %g",
                    methods[m], scales[s], e, e1);
      problem_free(&P);
    }
  }
}
END_TEST

START_TEST(rbffd_exact_on_quadratics)
{
  const char *degrees[] = {"2", "3", "4", "6"};
  for (int k = 0; k < 4; k++) {
    const char *kv[] = {"degree", degrees[k], NULL};
    for (int neu = 0; neu < 2; neu++) {
      problem P;
      problem_make(&P, disk(0.5, 0.5, 0.5), 600, "quad", neu);
      double e = solve_error("rbf-fd", kv, &P, neu);
      ck_assert_msg(e < 1e-9, "degree %s neumann %d: quadratic missed by %g", degrees[k], neu, e);
      problem_free(&P);
    }
  }
}
END_TEST

/* The observed order between 1000 and 4000 nodes on the disk, PHS r^3 with p = 4: the
 * reference observed 3.2 with 30 nodes per stencil. */
START_TEST(rbffd_converges_on_the_disk)
{
  double e[2];
  frond_index n[2];
  for (int k = 0; k < 2; k++) {
    problem P;
    problem_make(&P, disk(0.5, 0.5, 0.5), k ? 4000 : 1000, "franke", 0);
    n[k] = P.nodes.n;
    e[k] = solve_error("rbf-fd", NULL, &P, 0);
    problem_free(&P);
  }
  double order = log(e[0] / e[1]) / (0.5 * log((double)n[1] / (double)n[0]));
  ck_assert_msg(order > 2.5 && e[1] < 1e-3, "errors %g, %g: order %.2f", e[0], e[1], order);
}
END_TEST

/* RBF-FD with a kernel that has a width: Hardy's c by default, or a number. */
START_TEST(rbffd_with_mq)
{
  problem P;
  problem_make(&P, disk(0.5, 0.5, 0.5), 1000, "franke", 0);
  const char *hardy[] = {"kernel", "mq", NULL};
  double e = solve_error("rbf-fd", hardy, &P, 0);
  ck_assert_msg(e < 1e-2, "mq rbf-fd, hardy c: max error %g", e);
  const char *fixed[] = {"kernel", "mq", "shape", "0.05", NULL};
  frond_pde *p = solver("rbf-fd", fixed);
  ck_assert(frond_pde_solve_poisson(p, &P.nodes, NULL, P.src, P.g) >= 0);
  frond_pde_info in;
  frond_pde_get_info(p, &in);
  ck_assert_msg(fabs(in.c - 0.05) < 1e-12, "c reported %g", in.c);
  ck_assert(max_error(p, &P, 500) < 1e-2);
  frond_pde_destroy(&p);
  problem_free(&P);
}
END_TEST

START_TEST(rbffd_solution_independent_of_node_order)
{
  problem P;
  problem_make(&P, square(0, 0, 1), 500, "trig", 1);
  frond_pde *a = solver("rbf-fd", NULL);
  ck_assert(frond_pde_solve_poisson(a, &P.nodes, P.neumann, P.src, P.g) >= 0);
  /* reverse the interior nodes and their data */
  frond_index nb = P.nodes.nb, n = P.nodes.n;
  for (frond_index i = nb, j = n - 1; i < j; i++, j--) {
    for (int c = 0; c < 2; c++) {
      double t = P.nodes.xy[2 * i + c];
      P.nodes.xy[2 * i + c] = P.nodes.xy[2 * j + c];
      P.nodes.xy[2 * j + c] = t;
    }
    double t = P.src[i];
    P.src[i] = P.src[j];
    P.src[j] = t;
  }
  frond_pde *b = solver("rbf-fd", NULL);
  ck_assert(frond_pde_solve_poisson(b, &P.nodes, P.neumann, P.src, P.g) >= 0);
  const double *ua = frond_pde_solution(a), *ub = frond_pde_solution(b);
  for (frond_index i = 0; i < n; i++) {
    frond_index j = i < nb ? i : n - 1 - (i - nb);
    REQUIRE(fabs(ua[i] - ub[j]) < 1e-9);
  }
  frond_pde_destroy(&a);
  frond_pde_destroy(&b);
  problem_free(&P);
}
END_TEST

/* A Neumann side costs no accuracy: on node sets of 500 and 1000 square nodes the error with
 * Neumann data on the left side stays within 1.5 times the Dirichlet problem's on the same
 * nodes (at most 1.22 over 40 seeds: bench/pde.py --neumann-only).  With one-sided du/dn rows
 * alone, seeds 3 and 7 to 10 at 500 nodes and 1 and 11 at 1000 had errors of 0.03 to 0.2,
 * where no seed's Dirichlet error reaches 0.011, with status 0. */
START_TEST(rbffd_neumann_as_accurate_as_dirichlet)
{
  for (int size = 0; size < 2; size++)
    for (unsigned seed = 1; seed <= 12; seed++) {
      problem P;
      problem_make_seeded(&P, square(0, 0, 1), size ? 1000 : 500, "franke", 1, seed);
      frond_index nn = 0;
      for (frond_index i = 0; i < P.nodes.nb; i++) nn += P.neumann[i];
      frond_pde *p = solver("rbf-fd", NULL);
      ck_assert(frond_pde_solve_poisson(p, &P.nodes, P.neumann, P.src, P.g) >= 0);
      frond_pde_info in;
      frond_pde_get_info(p, &in);
      ck_assert_int_eq(in.ghosts, nn); /* a convex side: every Neumann node has room */
      ck_assert_int_eq(in.unknowns, P.nodes.n);
      double en = max_error(p, &P, 1000);
      frond_pde_destroy(&p);
      frond_pde_manufacture(P.e, &P.frame, &P.nodes, NULL, P.src, P.g); /* Dirichlet data */
      double ed = solve_error("rbf-fd", NULL, &P, 0);
      if (!(en <= 1.5 * ed))
        ck_abort_msg("%lld nodes, seed %u: Neumann error %.3g, Dirichlet %.3g",
                     (long long)P.nodes.n, seed, en, ed);
      problem_free(&P);
    }
}
END_TEST

static void expect_refusal(const char *method, const char *const *kv, problem *P, int neumann,
                           frond_status want, const char *words)
{
  frond_pde *p = NULL;
  ck_assert(frond_pde_create(&p, NULL) == FROND_OK);
  ck_assert(frond_pde_set_option(p, "method", method) == FROND_OK);
  for (int i = 0; kv && kv[i]; i += 2) ck_assert(frond_pde_set_option(p, kv[i], kv[i + 1]) == FROND_OK);
  frond_status st =
      frond_pde_solve_poisson(p, &P->nodes, neumann ? P->neumann : NULL, P->src, P->g);
  ck_assert_msg(st == want, "%s: status %d, message '%s'", method, st, frond_pde_last_message(p));
  ck_assert_msg(strstr(frond_pde_last_message(p), words), "message '%s' lacks '%s'",
                frond_pde_last_message(p), words);
  ck_assert_ptr_null(frond_pde_solution(p));
  frond_pde_destroy(&p);
}

START_TEST(refusals)
{
  problem P;
  problem_make(&P, square(0, 0, 1), 200, "franke", 0);
  const char *phs3_p1[] = {"degree", "1", NULL};
  expect_refusal("rbf-fd", phs3_p1, &P, 0, FROND_ERR_INVALID, "degree");
  const char *tps[] = {"kernel", "tps", NULL};
  expect_refusal("kansa", tps, &P, 0, FROND_ERR_INVALID, "Laplacian");
  const char *shape_phs[] = {"kernel", "phs3", "shape", "0.5", NULL};
  expect_refusal("rbf-fd", shape_phs, &P, 0, FROND_ERR_INVALID, "no shape parameter");
  const char *loo_fd[] = {"kernel", "mq", "shape", "loo", NULL};
  expect_refusal("rbf-fd", loo_fd, &P, 0, FROND_ERR_INVALID, "loo");
  const char *ldlt[] = {"solver", "ldlt", NULL};
  expect_refusal("kansa", ldlt, &P, 0, FROND_ERR_INVALID, "unsymmetric");
  expect_refusal("rbf-fd", ldlt, &P, 0, FROND_ERR_INVALID, "sparse");
  const char *small[] = {"stencil", "10", NULL};
  expect_refusal("rbf-fd", small, &P, 0, FROND_ERR_INVALID, "--stencil 16");
  /* every boundary node Neumann */
  memset(P.neumann, 1, (size_t)P.nodes.nb);
  expect_refusal("rbf-fd", NULL, &P, 1, FROND_ERR_INVALID, "every boundary node is Neumann");
  /* non-finite data, a duplicate node */
  P.src[P.nodes.n - 1] = NAN;
  expect_refusal("kansa", NULL, &P, 0, FROND_ERR_INVALID, "source at node");
  frond_pde_manufacture(P.e, &P.frame, &P.nodes, NULL, P.src, P.g);
  P.g[0] = INFINITY;
  expect_refusal("rbf-fd", NULL, &P, 0, FROND_ERR_INVALID, "boundary data at node 0");
  frond_pde_manufacture(P.e, &P.frame, &P.nodes, NULL, P.src, P.g);
  P.nodes.xy[2 * (P.nodes.n - 1)] = P.nodes.xy[2 * (P.nodes.n - 2)];
  P.nodes.xy[2 * (P.nodes.n - 1) + 1] = P.nodes.xy[2 * (P.nodes.n - 2) + 1];
  expect_refusal("rbf-fd", NULL, &P, 0, FROND_ERR_DUPLICATE, "");
  problem_free(&P);

  frond_pde *p = solver("kansa", NULL);
  double q[2] = {0.5, 0.5}, u;
  ck_assert(frond_pde_eval(p, 1, q, &u) == FROND_ERR_STATE);
  ck_assert(frond_pde_set_option(p, "method", "fem") == FROND_ERR_UNKNOWN_NAME);
  ck_assert(frond_pde_set_option(p, "rippa.cmin", "1") == FROND_ERR_UNKNOWN_NAME);
  ck_assert(frond_pde_set_option(p, "shape", "rippa") == FROND_ERR_UNKNOWN_NAME);
  ck_assert(frond_pde_set_option(p, "shape", "-1") == FROND_ERR_INVALID);
  ck_assert(frond_pde_set_option(p, "stencil", "2") == FROND_ERR_INVALID);
  ck_assert(frond_pde_set_option(p, "degree", "7") == FROND_ERR_INVALID);
  ck_assert(frond_pde_set_option(p, "kernel", "nope") == FROND_ERR_UNKNOWN_NAME);
  ck_assert(frond_pde_set_option(p, "loo.scan", "2") == FROND_ERR_INVALID);
  frond_pde_destroy(&p);
}
END_TEST

START_TEST(writes_its_files)
{
  problem P;
  problem_make(&P, disk(0.5, 0.5, 0.5), 300, "franke", 1);
  frond_pde *p = solver("rbf-fd", NULL);
  ck_assert(frond_pde_solve_poisson(p, &P.nodes, P.neumann, P.src, P.g) >= 0);
  char dir[] = "/tmp/frond-test-pde-XXXXXX";
  ck_assert_ptr_nonnull(mkdtemp(dir));
  double check[6] = {0.5, 0.5, 0.3, 0.6, 0.7, 0.2};
  ck_assert_msg(frond_pde_write(p, dir, P.d, P.e, &P.frame, 3, check) == FROND_OK, "%s",
                frond_pde_last_message(p));
  char path[512], line[512];
  snprintf(path, sizeof path, "%s/nodes.txt", dir);
  FILE *f = fopen(path, "r");
  ck_assert_ptr_nonnull(f);
  frond_index rows = 0, neumann_rows = 0;
  while (fgets(line, sizeof line, f))
    if (line[0] != '#') {
      double x, y, nx, ny, u, ex, er;
      int kind;
      ck_assert_int_eq(sscanf(line, "%lf %lf %d %lf %lf %lf %lf %lf", &x, &y, &kind, &nx, &ny, &u,
                              &ex, &er),
                       8);
      REQUIRE(fabs(u - ex - er) < 1e-12);
      neumann_rows += kind == 2;
      rows++;
    }
  fclose(f);
  ck_assert_int_eq(rows, P.nodes.n);
  ck_assert(neumann_rows > 0);
  snprintf(path, sizeof path, "%s/check.txt", dir);
  struct stat sb;
  ck_assert(stat(path, &sb) == 0);
  snprintf(path, sizeof path, "%s/pde.png", dir);
  ck_assert_int_eq(stat(path, &sb) == 0, frond_picture_available());
  for (int i = 0; frond_pde_output_files()[i]; i++) {
    snprintf(path, sizeof path, "%s/%s", dir, frond_pde_output_files()[i]);
    remove(path);
  }
  snprintf(path, sizeof path, "%s/.frond-pde.lock", dir);
  remove(path);
  ck_assert_int_eq(rmdir(dir), 0); /* nothing else was left behind */
  /* a directory that does not exist, and a write before any solve */
  ck_assert(frond_pde_write(p, "/nonexistent/frond-pde", P.d, P.e, &P.frame, 3, check) ==
            FROND_ERR_IO);
  ck_assert_msg(strstr(frond_pde_last_message(p), "/nonexistent/frond-pde"), "%s",
                frond_pde_last_message(p));
  frond_pde *fresh = solver("kansa", NULL);
  ck_assert(frond_pde_write(fresh, "/tmp", NULL, NULL, NULL, 0, NULL) == FROND_ERR_STATE);
  frond_pde_destroy(&fresh);
  frond_pde_destroy(&p);
  problem_free(&P);
}
END_TEST

/* PETSc (serially and on two MPI ranks, against UMFPACK) is tested by tests/mpi/pde.sh, where
 * MPI's own allocations are told apart from frond's. */

static Suite *suite(void)
{
  Suite *s = suite_create("pde");
  TCase *t = tcase_create("poisson");
  tcase_set_timeout(t, 300);
  tcase_add_test(t, exact_solutions_match_differences);
  tcase_add_test(t, kansa_accurate_on_the_square);
  tcase_add_test(t, kansa_loo_beats_a_poor_c);
  tcase_add_test(t, invariant_to_motion_and_scale);
  tcase_add_test(t, rbffd_exact_on_quadratics);
  tcase_add_test(t, rbffd_converges_on_the_disk);
  tcase_add_test(t, rbffd_with_mq);
  tcase_add_test(t, rbffd_solution_independent_of_node_order);
  tcase_add_test(t, rbffd_neumann_as_accurate_as_dirichlet);
  tcase_add_test(t, refusals);
  tcase_add_test(t, writes_its_files);
  suite_add_tcase(s, t);
  return s;
}

int main(void) { return test_run_suite(suite()); }
