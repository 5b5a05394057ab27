/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond_rbf_settings: everything that says how an RBF is fitted (kernel,
 * how c is chosen, polynomial degree, solver and its options), as one
 * value.  The global RBF keeps one, the schemes and gradient estimators pass
 * theirs on, the shape strategies read it; nobody copies fields out of
 * another module's private state.  The string layer (frond_rbf_settings_set)
 * is the one the CLI and frond_rbf_set_option use. */
/**
 * @file frond/settings.h
 * @brief #frond_rbf_settings: everything that says how an RBF is fitted
 *        (kernel, how c is chosen, polynomial degree, solver and their
 *        options), as one value, with its string layer.
 *
 * The global RBF keeps one, the schemes and gradient estimators pass theirs
 * on, the shape strategies read it.  The string layer
 * (frond_rbf_settings_set()) is the one the CLI's --option and
 * frond_rbf_set_option() use.  A settings value is plain data: copy it
 * freely; it holds only pointers to constant descriptor tables.
 */
#ifndef FROND_SETTINGS_H
#define FROND_SETTINGS_H

#include "core.h"
#include "kernel.h"
#include "solver.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief frond_rbf_settings::degree value meaning "the kernel's minimum degree". */
#define FROND_DEGREE_DEFAULT (-2)
/** @brief The highest polynomial degree of the augmentation. */
#define FROND_DEGREE_MAX 6

struct frond_shape;

/**
 * @brief The number of monomials of total degree <= degree in 2-D.
 * @param degree the degree
 * @return (degree + 1)(degree + 2) / 2, or 0 for a negative degree
 */
int frond_poly_count(int degree);

/** @brief Options of the shape strategies (frond_rbf_settings::shape_opts). */
typedef struct frond_shape_options {
  int norm;          /**< rippa: the norm of the leave-one-out errors, 1 or 2; 0 means 1 */
  double c_min;      /**< rippa: lower end of the search interval; <= 0: automatic,
                          Franke's c times 10^-2 */
  double c_max;      /**< rippa: upper end of the search interval; <= 0: automatic,
                          Franke's c times 10^2 */
  int scan_points;   /**< rippa: coarse scan size; <= 0: 48 (at least 3) */
  double rel_tol;    /**< rippa: Brent's tolerance in log c; <= 0: 1e-4 */
  int density_sites; /**< density: sites a support should hold; <= 0: 100 */
} frond_shape_options;

/**
 * @brief How an RBF is fitted.
 *
 * Start from frond_rbf_settings_default(); NULL pointers mean the defaults
 * named below.
 */
typedef struct frond_rbf_settings {
  const frond_kernel *kernel;      /**< the kernel; NULL: mq */
  const struct frond_shape *shape; /**< how c is chosen; NULL: c is fixed at #c */
  double c;                        /**< the fixed c when #shape is NULL (NaN by default) */
  int degree;                      /**< polynomial degree, -1..#FROND_DEGREE_MAX, or
                                        #FROND_DEGREE_DEFAULT */
  const frond_solver *solver;      /**< the linear solver; NULL: tsvd */
  frond_solver_options solver_opts; /**< the solver's options */
  frond_shape_options shape_opts;   /**< the shape strategies' options */
} frond_rbf_settings;

/**
 * @brief Fill settings with the defaults.
 *
 * Kernel mq, shape auto (rippa, or density for a compactly supported kernel
 * on a solver that takes no dense matrix), c NaN, the kernel's minimum
 * degree, solver tsvd with frond_solver_options_default(), rippa's L1 norm.
 *
 * @param s the settings to fill; NULL does nothing
 */
void frond_rbf_settings_default(frond_rbf_settings *s);

/**
 * @brief Set one setting from strings (the layer shared with the CLI).
 *
 * Keys: `kernel` (a kernel's name), `shape` (a strategy's name or a
 * positive number, which fixes c), `c` (a positive number: fixes c and sets
 * #frond_rbf_settings::shape to NULL), `degree` (-1..6), `solver` (a built-in
 * solver's name), `rippa.norm` (1, 2, l1, l2), `rippa.cmin`, `rippa.cmax`
 * (positive numbers), `rippa.scan` (3..10000), `density.sites` (1..255), and
 * every key of frond_solver_options_set() (`tsvd.tol`, `ordering`,
 * `petsc.ksp_type`, ...).
 *
 * @param s the settings to change
 * @param key the option's name
 * @param value its value
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_UNKNOWN_NAME for an unknown key ("unknown
 *         option" in the message) or an unknown kernel, strategy or solver
 *         name; #FROND_ERR_UNSUPPORTED for a solver this build lacks;
 *         #FROND_ERR_INVALID for a bad value or a NULL argument;
 *         #FROND_ERR_RANGE for a number that is not a positive normal
 *         double given as `shape`
 */
frond_status frond_rbf_settings_set(frond_rbf_settings *s, const char *key, const char *value,
                                    frond_error *err);
/**
 * @brief Whether a key names a setting.
 * @param key the name (NULL gives 0)
 * @return 1 when frond_rbf_settings_set() takes @p key, else 0
 */
int frond_rbf_settings_has_key(const char *key);

/**
 * @brief The kernel in effect.
 * @param s the settings (may be NULL)
 * @return the settings' kernel, or mq when it (or @p s) is NULL
 */
const frond_kernel *frond_rbf_settings_kernel(const frond_rbf_settings *s);
/**
 * @brief The solver in effect.
 * @param s the settings (may be NULL)
 * @return the settings' solver, or tsvd when it (or @p s) is NULL
 */
const frond_solver *frond_rbf_settings_solver(const frond_rbf_settings *s);
/**
 * @brief The polynomial degree in effect.
 * @param s the settings (may be NULL)
 * @return the settings' degree, or the kernel's minimum degree for
 *         #FROND_DEGREE_DEFAULT (or NULL settings)
 */
int frond_rbf_settings_degree(const frond_rbf_settings *s);

/**
 * @brief Check that the settings make sense together.
 *
 * The solver reads every solver option set; a fixed c is positive and
 * finite where the kernel uses c; a sparse-only solver has a compactly
 * supported kernel; an SPD-only solver has an SPD system (a positive
 * definite kernel and degree -1).
 *
 * @param s the settings
 * @param err receives the reason on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID, #FROND_ERR_UNSUPPORTED or
 *         #FROND_ERR_NOT_POSDEF with the reason
 */
frond_status frond_rbf_settings_check(const frond_rbf_settings *s, frond_error *err);

#ifdef __cplusplus
}
#endif
#endif
