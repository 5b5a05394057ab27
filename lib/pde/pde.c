/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The Poisson solver object: its options, the checks of a problem, the frame the methods work
 * in, and the accessors.  The methods themselves are in kansa.c and rbffd.c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../basis/basis.h"
#include "../core/internal.h"
#include "../core/threads.h"
#include "frond/rbffd.h"
#include "pde_impl.h"

#define PDE_CHECK(p)                                                                            \
  do {                                                                                          \
    if (!(p)) return FROND_ERR_INVALID;                                                         \
  } while (0)

static void clear_result(frond_pde *p)
{
  free(p->xi);
  free(p->xy);
  free(p->normal);
  free(p->kind);
  free(p->u);
  free(p->coef);
  frond__grid_destroy(&p->grid);
  p->xi = p->u = p->coef = p->xy = p->normal = NULL;
  p->kind = NULL;
  p->solved = 0;
  p->n = p->nb = 0;
  p->npoly = 0;
  memset(&p->info, 0, sizeof p->info);
  p->info.backward_error = NAN;
}

frond_status frond_pde_create(frond_pde **out, frond_error *err)
{
  if (!out) return frond__fail(err, FROND_ERR_INVALID, "frond_pde_create: out is NULL");
  frond_pde *p = calloc(1, sizeof *p);
  if (!p) return frond__fail(err, FROND_ERR_NOMEM, "frond_pde_create: out of memory");
  p->method = PDE_RBFFD;
  frond_rbf_settings_default(&p->rbf);
  p->rbf.kernel = NULL;
  p->rbf.solver = NULL;
  p->rbf.degree = FROND_DEGREE_DEFAULT;
  p->shape_mode = PDE_SHAPE_LOO;
  p->c_given = NAN;
  p->loo_cmin = 0.5;
  p->loo_cmax = 40;
  p->loo_scan = 24;
  *out = p;
  return FROND_OK;
}

void frond_pde_destroy(frond_pde **pp)
{
  if (!pp || !*pp) return;
  clear_result(*pp);
  free(*pp);
  *pp = NULL;
}

static frond_status set_positive(frond_pde *p, const char *key, const char *value, double *out)
{
  double v;
  if (!frond__parse_double(value, &v) || !(v > 0) || v > 1e6)
    return frond__fail(&p->err, FROND_ERR_INVALID, "%s must be a number in (0, 1e6], got '%s'",
                       key, value);
  *out = v;
  return FROND_OK;
}

frond_status frond_pde_set_option(frond_pde *p, const char *key, const char *value)
{
  PDE_CHECK(p);
  if (!key || !value) return frond__fail(&p->err, FROND_ERR_INVALID, "option key or value is NULL");
  if (!strcmp(key, "method")) {
    if (!strcmp(value, "kansa")) p->method = PDE_KANSA;
    else if (!strcmp(value, "rbf-fd")) p->method = PDE_RBFFD;
    else
      return frond__fail(&p->err, FROND_ERR_UNKNOWN_NAME,
                         "unknown method '%s' (kansa, rbf-fd)", value);
    return FROND_OK;
  }
  if (!strcmp(key, "shape") || !strcmp(key, "c")) {
    double c;
    if (frond__parse_double(value, &c)) {
      if (!(c > 0) || c > 1e300)
        return frond__fail(&p->err, FROND_ERR_INVALID, "shape parameter c must be > 0, got '%s'",
                           value);
      p->shape_mode = PDE_SHAPE_NUMBER;
      p->c_given = c;
      p->shape_set = 1;
      return FROND_OK;
    }
    if (!strcmp(key, "shape") && !strcmp(value, "loo")) {
      p->shape_mode = PDE_SHAPE_LOO;
      p->shape_set = 1;
      return FROND_OK;
    }
    const frond_shape *s = frond_shape_by_name(value);
    if (!strcmp(key, "shape") && s && !s->needs_values && s != frond_shape_fixed &&
        s != frond_shape_auto && s != frond_shape_density) {
      p->shape_mode = PDE_SHAPE_GEOMETRIC;
      p->geometric = s;
      p->shape_set = 1;
      return FROND_OK;
    }
    return frond__fail(&p->err, FROND_ERR_UNKNOWN_NAME,
                       "unknown shape '%s' for a PDE (loo, franke, hardy or a number)", value);
  }
  if (!strcmp(key, "stencil")) {
    int k;
    if (!frond__parse_int(value, &k) || k < 3 || k > FROND__KNN_MAX)
      return frond__fail(&p->err, FROND_ERR_INVALID, "stencil must be an integer 3..%d, got '%s'",
                         FROND__KNN_MAX, value);
    p->stencil = k;
    return FROND_OK;
  }
  if (!strcmp(key, "loo.cmin")) return set_positive(p, key, value, &p->loo_cmin);
  if (!strcmp(key, "loo.cmax")) return set_positive(p, key, value, &p->loo_cmax);
  if (!strcmp(key, "loo.scan")) {
    int k;
    if (!frond__parse_int(value, &k) || k < 3 || k > 1000)
      return frond__fail(&p->err, FROND_ERR_INVALID, "loo.scan must be an integer 3..1000, got '%s'",
                         value);
    p->loo_scan = k;
    return FROND_OK;
  }
  if (!strcmp(key, "threads")) {
    int k;
    if (!frond__parse_threads(value, &k))
      return frond__fail(&p->err, FROND_ERR_INVALID, "threads must be an integer 0..1024, got '%s'",
                         value);
    p->threads = k;
    return FROND_OK;
  }
  /* The kernel, degree, solver and solver options have the RBF settings' string layer; the
   * RBF's own shape and Rippa keys do not apply to a PDE and are refused. */
  if (strcmp(key, "kernel") && strcmp(key, "degree") && strcmp(key, "solver") &&
      !frond_solver_options_has_key(key))
    return frond__fail(&p->err, FROND_ERR_UNKNOWN_NAME, "unknown option '%s' for a PDE", key);
  frond_rbf_settings s = p->rbf;
  frond_status st = frond_rbf_settings_set(&s, key, value, &p->err);
  if (st != FROND_OK) return st;
  p->rbf = s;
  if (!strcmp(key, "kernel")) p->kernel_set = 1;
  if (!strcmp(key, "degree")) p->degree_set = 1;
  if (!strcmp(key, "solver")) p->solver_set = 1;
  return FROND_OK;
}

void frond__pde_frame_of(frond_index n, const double *xy, pde_frame *f)
{
  double box[4];
  frond__bbox(n, xy, box);
  f->cx = 0.5 * box[0] + 0.5 * box[1];
  f->cy = 0.5 * box[2] + 0.5 * box[3];
  double half = fmax(0.5 * box[1] - 0.5 * box[0], 0.5 * box[3] - 0.5 * box[2]);
  int e = 0;
  frexp(half > 0 ? half : 1, &e);
  f->scale = ldexp(1.0, e); /* a power of two >= half the extent: xi within [-1, 1] */
}

/* The method's kernel, degree and solver, and the checks that they go together. */
static frond_status resolve(frond_pde *p)
{
  const frond_kernel *k = p->rbf.kernel;
  if (!p->kernel_set) k = p->method == PDE_KANSA ? frond_kernel_mq : frond_kernel_phs3;
  /* The Laplacian must have a finite limit at r = 0 (the diagonal of the interior rows):
   * TPS's 4 log r + 4 has none, and a value defined there would be arbitrary. */
  double l0 = k->lap ? k->lap(1e-100, 1) : NAN, l1 = k->lap ? k->lap(1e-200, 1) : NAN;
  if (!isfinite(l0) || !isfinite(l1) || fabs(l1 - l0) > 1e-6 * (1 + fabs(l0)))
    return frond__fail(&p->err, FROND_ERR_INVALID,
                       "kernel %s has no finite Laplacian at r = 0: collocation needs one", k->name);
  int degree = p->rbf.degree;
  if (!p->degree_set || degree == FROND_DEGREE_DEFAULT)
    degree = p->method == PDE_KANSA ? (k->min_degree > 0 ? k->min_degree : 0) : 4;
  if (degree < k->min_degree)
    return frond__fail(&p->err, FROND_ERR_INVALID,
                       "kernel %s needs polynomial degree >= %d, got %d", k->name, k->min_degree,
                       degree);
  if (!k->uses_c && p->shape_set)
    return frond__fail(&p->err, FROND_ERR_INVALID,
                       "kernel %s has no shape parameter: the shape option does not apply",
                       k->name);
  if (p->method == PDE_RBFFD && p->shape_set && p->shape_mode == PDE_SHAPE_LOO)
    return frond__fail(&p->err, FROND_ERR_INVALID,
                       "shape loo applies to kansa; rbf-fd takes a number, franke or hardy");
  const frond_solver *s = p->rbf.solver;
  if (!p->solver_set) {
    s = p->method == PDE_KANSA ? frond_solver_tsvd : frond_solver_by_name("umfpack");
    if (!s && p->method == PDE_RBFFD) s = frond_solver_by_name("petsc");
    if (!s)
      return frond__fail(&p->err, FROND_ERR_UNSUPPORTED,
                         "rbf-fd needs a sparse solver (umfpack or petsc): this build has none");
  }
  if (p->method == PDE_KANSA &&
      (!(s->flags & FROND_SOLVER_DENSE) || (s->flags & FROND_SOLVER_NEEDS_SYMMETRIC) ||
       (s->flags & FROND_SOLVER_DISTRIBUTED)))
    return frond__fail(&p->err, FROND_ERR_INVALID,
                       "solver %s cannot take Kansa's dense unsymmetric system (tsvd, lu)", s->name);
  if (p->method == PDE_RBFFD &&
      (!(s->flags & FROND_SOLVER_SPARSE) || (s->flags & FROND_SOLVER_NEEDS_SYMMETRIC)))
    return frond__fail(&p->err, FROND_ERR_INVALID,
                       "solver %s cannot take RBF-FD's sparse unsymmetric system (umfpack, petsc)",
                       s->name);
  frond_status st = frond_solver_options_check(&p->rbf.solver_opts, s, &p->err);
  if (st != FROND_OK) return st;
  /* RBF-FD under PETSc: BoomerAMG (hypre) unless a preconditioner is named.  GMRES with GAMG,
   * PETSc's own multigrid, took 220 iterations on 40,000 nodes and BoomerAMG 15 (17 on 10^6). */
  if (p->method == PDE_RBFFD && (s->flags & FROND_SOLVER_DISTRIBUTED) &&
      !p->rbf.solver_opts.pc_type[0])
    snprintf(p->rbf.solver_opts.pc_type, sizeof p->rbf.solver_opts.pc_type, "hypre");
  p->kernel = k;
  p->degree = degree;
  p->rbf.solver = s;
  return FROND_OK;
}

static frond_status check_problem(frond_pde *p, const frond_nodes *nodes,
                                  const unsigned char *neumann, const double *src, const double *g)
{
  if (!nodes || !src || !g || !nodes->xy)
    return frond__fail(&p->err, FROND_ERR_INVALID,
                       "frond_pde_solve_poisson: nodes, src or g is NULL");
  if (nodes->n < 3 || nodes->nb < 1 || nodes->nb > nodes->n)
    return frond__fail(&p->err, FROND_ERR_INVALID,
                       "a Poisson problem needs at least 3 nodes, 1 of them on the boundary "
                       "(n = %lld, nb = %lld)",
                       (long long)nodes->n, (long long)nodes->nb);
  if (neumann && !nodes->normal)
    return frond__fail(&p->err, FROND_ERR_INVALID, "Neumann conditions need the boundary normals");
  int dirichlet = 0;
  for (frond_index i = 0; i < nodes->n; i++) {
    const double *q = nodes->xy + 2 * i;
    if (!isfinite(q[0]) || !isfinite(q[1]) || fabs(q[0]) > 1e300 || fabs(q[1]) > 1e300)
      return frond__fail(&p->err, FROND_ERR_INVALID, "node %lld has a non-finite coordinate",
                         (long long)i);
    int is_neumann = i < nodes->nb && neumann && neumann[i];
    if ((i < nodes->nb && !isfinite(g[i])) || ((i >= nodes->nb || is_neumann) && !isfinite(src[i])))
      return frond__fail(&p->err, FROND_ERR_INVALID, "the %s at node %lld is not finite",
                         i < nodes->nb && !isfinite(g[i]) ? "boundary data" : "source",
                         (long long)i);
    if (is_neumann) {
      const double *nv = nodes->normal + 2 * i;
      double len = hypot(nv[0], nv[1]);
      if (!(fabs(len - 1) < 1e-6))
        return frond__fail(&p->err, FROND_ERR_INVALID,
                           "the normal at boundary node %lld is not a unit vector", (long long)i);
    } else if (i < nodes->nb) {
      dirichlet = 1;
    }
  }
  if (!dirichlet)
    return frond__fail(&p->err, FROND_ERR_INVALID,
                       "every boundary node is Neumann: the solution is not unique (make one "
                       "part of the boundary Dirichlet)");
  return FROND_OK;
}

frond_status frond_pde_solve_poisson(frond_pde *p, const frond_nodes *nodes,
                                     const unsigned char *neumann, const double *src,
                                     const double *g)
{
  PDE_CHECK(p);
  clear_result(p);
  frond_status st = check_problem(p, nodes, neumann, src, g);
  if (st == FROND_OK) st = resolve(p);
  if (st != FROND_OK) return st;

  frond_index n = nodes->n;
  p->xi = frond__malloc_array(2 * n, sizeof *p->xi);
  p->u = frond__malloc_array(n, sizeof *p->u);
  p->xy = frond__malloc_array(2 * n, sizeof *p->xy);
  p->normal = frond__calloc_array(2 * n, sizeof *p->normal);
  p->kind = frond__calloc_array(n, sizeof *p->kind);
  double *b = frond__malloc_array(n, sizeof *b);
  double *fb = frond__calloc_array(nodes->nb, sizeof *fb); /* the source at Neumann nodes */
  if (!p->xi || !p->u || !p->xy || !p->normal || !p->kind || !b || !fb) {
    free(b);
    free(fb);
    clear_result(p);
    return frond__fail(&p->err, FROND_ERR_NOMEM, "out of memory for %lld nodes", (long long)n);
  }
  memcpy(p->xy, nodes->xy, (size_t)(2 * n) * sizeof *p->xy);
  for (frond_index i = 0; i < nodes->nb; i++) {
    p->kind[i] = neumann && neumann[i] ? 2 : 1;
    if (nodes->normal) {
      p->normal[2 * i] = nodes->normal[2 * i];
      p->normal[2 * i + 1] = nodes->normal[2 * i + 1];
    }
  }
  frond__pde_frame_of(n, nodes->xy, &p->frame);
  double s = p->frame.scale;
  for (frond_index i = 0; i < n; i++) {
    p->xi[2 * i] = (nodes->xy[2 * i] - p->frame.cx) / s;
    p->xi[2 * i + 1] = (nodes->xy[2 * i + 1] - p->frame.cy) / s;
    /* -Lap_x u = f is -Lap_xi u = s^2 f; du/dn in x is (du/dn in xi) / s. */
    int is_neumann = i < nodes->nb && neumann && neumann[i];
    if (i >= nodes->nb) b[i] = src[i] * s * s;
    else if (is_neumann) b[i] = g[i] * s;
    else b[i] = g[i];
    if (is_neumann) fb[i] = src[i] * s * s;
    if (!isfinite(b[i]) || (is_neumann && !isfinite(fb[i]))) {
      free(b);
      free(fb);
      clear_result(p);
      return frond__fail(&p->err, FROND_ERR_INVALID,
                         "the data at node %lld overflows in the nodes' unit frame (f times the "
                         "squared extent)",
                         (long long)i);
    }
  }
  st = frond__check_distinct(n, p->xi, &p->err);
  if (st != FROND_OK) {
    free(b);
    free(fb);
    clear_result(p);
    return st;
  }
  p->n = n;
  p->nb = nodes->nb;
  p->c_xi = NAN;

  frond__threads th = frond__threads_enter(p->threads);
  if (p->method == PDE_KANSA) st = frond__pde_kansa_solve(p, nodes->normal, neumann, b);
  else st = frond__pde_rbffd_solve(p, nodes->normal, neumann, b, fb);
  frond__threads_leave(th);
  free(b);
  free(fb);
  if (st < 0) {
    frond_error keep = p->err;
    clear_result(p);
    p->err = keep;
    return st;
  }
  p->info.method = p->method == PDE_KANSA ? "kansa" : "rbf-fd";
  p->info.kernel = p->kernel->name;
  p->info.solver = p->rbf.solver->name;
  p->info.degree = p->degree;
  p->info.c = isnan(p->c_xi) ? NAN : p->c_xi * s;
  p->solved = 1;
  return st;
}

frond_status frond__pde_fixed_c(frond_pde *p, double *c_xi)
{
  *c_xi = NAN;
  if (!p->kernel->uses_c) return FROND_OK;
  if (p->shape_mode == PDE_SHAPE_NUMBER) {
    *c_xi = p->c_given / p->frame.scale;
    if (!(*c_xi > 0) || !isfinite(*c_xi))
      return frond__fail(&p->err, FROND_ERR_INVALID,
                         "c = %g is out of range for nodes of extent %g", p->c_given,
                         p->frame.scale);
    return FROND_OK;
  }
  /* A geometric strategy, or rbf-fd's default for a kernel with a width: Hardy's, from the
   * mean nearest-node distance. */
  const frond_shape *s = p->shape_mode == PDE_SHAPE_GEOMETRIC ? p->geometric : frond_shape_hardy;
  frond_shape_problem sp;
  frond_shape_problem_init(&sp);
  sp.n = p->n;
  sp.xy = p->xi;
  frond_shape_result res;
  frond_status st = frond_shape_choose(s, &sp, &res, &p->err);
  if (st != FROND_OK) return st;
  *c_xi = res.c;
  return FROND_OK;
}

const double *frond_pde_solution(const frond_pde *p) { return p && p->solved ? p->u : NULL; }

frond_status frond_pde_eval(const frond_pde *p, frond_index m, const double *xy, double *u)
{
  PDE_CHECK(p);
  if (!p->solved) return FROND_ERR_STATE;
  if (m < 0 || (m > 0 && (!xy || !u))) return FROND_ERR_INVALID;
  double *q = frond__malloc_array(2 * (m > 0 ? m : 1), sizeof *q);
  if (!q) return FROND_ERR_NOMEM;
  for (frond_index i = 0; i < m; i++) {
    q[2 * i] = (xy[2 * i] - p->frame.cx) / p->frame.scale;
    q[2 * i + 1] = (xy[2 * i + 1] - p->frame.cy) / p->frame.scale;
  }
  frond__threads th = frond__threads_enter(p->threads);
  frond_status st = p->method == PDE_KANSA && p->coef ? frond__pde_kansa_eval(p, m, q, u)
                                                       : frond__pde_rbffd_eval(p, m, q, u);
  frond__threads_leave(th);
  free(q);
  return st;
}

void frond_pde_get_info(const frond_pde *p, frond_pde_info *info)
{
  if (!info) return;
  if (p && p->solved) {
    *info = p->info;
    return;
  }
  memset(info, 0, sizeof *info);
  info->c = info->rcond = NAN;
}

const char *frond_pde_last_message(const frond_pde *p) { return p ? p->err.message : ""; }
