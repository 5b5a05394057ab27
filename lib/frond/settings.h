/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond_rbf_settings: everything that says how an RBF is fitted (kernel,
 * how c is chosen, polynomial degree, solver and its options), as one
 * value.  The global RBF keeps one, the schemes and gradient estimators pass
 * theirs on, the shape strategies read it; nobody copies fields out of
 * another module's private state.  The string layer (frond_rbf_settings_set)
 * is the one the CLI and frond_rbf_set_option use. */
#ifndef FROND_SETTINGS_H
#define FROND_SETTINGS_H

#include "core.h"
#include "kernel.h"
#include "solver.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FROND_DEGREE_DEFAULT (-2) /* the kernel's minimum degree */
#define FROND_DEGREE_MAX 6

struct frond_shape;

/* Number of monomials of total degree <= degree in 2-D (0 for degree -1). */
int frond_poly_count(int degree);

/* Options of the shape strategies. */
typedef struct frond_shape_options {
  int norm;          /* rippa: 1 (default when 0) or 2 */
  double c_min, c_max; /* rippa search interval; <= 0: automatic, a span of 10^-2..10^2
                          around Franke's c */
  int scan_points;   /* rippa coarse scan size; <= 0: 48 */
  double rel_tol;    /* rippa: Brent's relative tolerance in c; <= 0: 1e-4 */
  int density_sites; /* density: sites a support should hold; <= 0: 100 */
} frond_shape_options;

typedef struct frond_rbf_settings {
  const frond_kernel *kernel;      /* NULL: mq */
  const struct frond_shape *shape; /* how c is chosen; NULL: c is fixed at c */
  double c;                        /* the fixed c when shape is NULL */
  int degree;                      /* -1..FROND_DEGREE_MAX, or FROND_DEGREE_DEFAULT */
  const frond_solver *solver;      /* NULL: tsvd */
  frond_solver_options solver_opts;
  frond_shape_options shape_opts;
} frond_rbf_settings;

/* The defaults: kernel mq, shape auto (rippa, or density for a compactly
 * supported kernel on a solver that takes no dense matrix), the kernel's
 * minimum degree, solver tsvd with its default options. */
void frond_rbf_settings_default(frond_rbf_settings *s);

/* The string layer.  Keys: kernel, shape (a strategy name or a number),
 * c, degree, solver, rippa.norm (1|2|l1|l2), rippa.cmin, rippa.cmax,
 * rippa.scan, density.sites, and every solver option
 * (frond_solver_options_set: tsvd.tol, ordering, petsc.ksp_type...).
 * FROND_ERR_UNKNOWN_NAME for an unknown key or name ("unknown option" in
 * the message for a key), FROND_ERR_UNSUPPORTED for a solver this build
 * lacks, FROND_ERR_INVALID for a bad value. */
frond_status frond_rbf_settings_set(frond_rbf_settings *s, const char *key, const char *value,
                                    frond_error *err);
/* 1 when key names an option frond_rbf_settings_set takes. */
int frond_rbf_settings_has_key(const char *key);

/* The kernel, solver and degree in effect (defaults resolved). */
const frond_kernel *frond_rbf_settings_kernel(const frond_rbf_settings *s);
const frond_solver *frond_rbf_settings_solver(const frond_rbf_settings *s);
int frond_rbf_settings_degree(const frond_rbf_settings *s);

/* Check that the settings make sense together: the solver reads every solver
 * option set, a sparse-only solver has a compactly supported kernel, an SPD
 * solver has an SPD system.  FROND_ERR_INVALID, FROND_ERR_UNSUPPORTED or
 * FROND_ERR_NOT_POSDEF with the reason. */
frond_status frond_rbf_settings_check(const frond_rbf_settings *s, frond_error *err);

#ifdef __cplusplus
}
#endif
#endif
