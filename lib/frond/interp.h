/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond_interp: one interface over every interpolation scheme.
 *
 *   rbf            the global RBF interpolant (frond_rbf)
 *   ct-rbf-local   Clough-Tocher on the Delaunay triangulation, gradients from
 *                  local RBFs (the seed's local hybrid; the default)
 *   ct-rbf-global  Clough-Tocher, gradients and edge-midpoint normal
 *                  derivatives from one global RBF (the seed's global hybrid)
 *   ct-nielson     Clough-Tocher, Nielson's minimum-norm-network gradients
 *                  (the gradients scipy's CloughTocher2DInterpolator uses; its
 *                  element's edge condition differs from frond's reduced one)
 *   ct-lsq         Clough-Tocher, local weighted quadratic least squares
 *   ct-user        Clough-Tocher, gradients given by the caller
 *   linear         piecewise linear on the Delaunay triangulation
 *   pu-rbf         partition of unity: local RBFs on overlapping patches,
 *                  blended by Wendland weights (10^7 sites)
 *
 * A scheme is a descriptor: its flags (frond_scheme_flags) say what it
 * needs and gives, and it keeps its own state and options.  The bounded
 * schemes (the triangulated ones, pu-rbf) give NaN outside their region
 * (the convex hull, the sites' bounding box) unless extrapolation is on
 * ("extrapolate" option): then ct-rbf-global evaluates its global RBF there,
 * pu-rbf its nearest patches, and the other schemes a local RBF on the
 * nearest sites (for ct-rbf-local, the kind of RBF its own patches use). */
/**
 * @file frond/interp.h
 * @brief #frond_interp: one interface over every interpolation scheme.
 *
 * | scheme        | method |
 * |---------------|--------|
 * | rbf           | the global RBF interpolant (#frond_rbf) |
 * | ct-rbf-local  | Clough-Tocher on the Delaunay triangulation, gradients from local RBFs (the seed's local hybrid; the default) |
 * | ct-rbf-global | Clough-Tocher, gradients and edge-midpoint normal derivatives from one global RBF (the seed's global hybrid) |
 * | ct-nielson    | Clough-Tocher, Nielson's minimum-norm-network gradients (those scipy's CloughTocher2DInterpolator uses; its element's edge condition differs from frond's reduced one) |
 * | ct-lsq        | Clough-Tocher, local weighted quadratic least squares |
 * | ct-user       | Clough-Tocher, gradients given by the caller |
 * | linear        | piecewise linear on the Delaunay triangulation |
 * | pu-rbf        | partition of unity: local RBFs on overlapping patches, blended by Wendland weights (10^7 sites) |
 *
 * A scheme is a descriptor: its flags (frond_scheme_flags()) say what it
 * needs and gives, and it keeps its own state and options.  The bounded
 * schemes (the triangulated ones, pu-rbf) give NaN outside their region
 * (the convex hull, the sites' bounding box) unless extrapolation is on
 * (option "extrapolate"): then ct-rbf-global evaluates its global RBF
 * there, pu-rbf its nearest patches, and the other schemes a local RBF on
 * the 20 nearest sites (for ct-rbf-local, the kind of RBF its own patches
 * use; for the schemes that fit no RBF, MQ at Franke's c).  Every scheme
 * but rbf refuses sites nearer to each other than 1e-12 of their extent
 * (#FROND_ERR_DUPLICATE).
 *
 * Lifecycle: frond_interp_create(), setters and options (each invalidates a
 * previous fit), frond_interp_fit() or frond_interp_fit_mesh(), any number
 * of frond_interp_eval() calls, frond_interp_destroy().  A fitted
 * interpolator may be evaluated from several threads at once; setters and
 * fits need it to themselves.  A failed call leaves its message in
 * frond_interp_last_message() (but the evaluations, which take a const
 * object).
 */
#ifndef FROND_INTERP_H
#define FROND_INTERP_H

#include "core.h"
#include "gradient.h"
#include "kernel.h"
#include "mesh.h"
#include "points.h"
#include "settings.h"
#include "shape.h"
#include "solver.h"

#ifdef __cplusplus
extern "C" {
#endif

/** @brief An opaque scheme descriptor; the registered ones are constant. */
typedef struct frond_scheme frond_scheme;
/** @brief An opaque interpolator, created by frond_interp_create(). */
typedef struct frond_interp frond_interp;

/** @brief rbf: the global RBF interpolant. */
extern const frond_scheme *const frond_scheme_rbf;
/** @brief ct-rbf-local: Clough-Tocher with local RBF gradients (the default). */
extern const frond_scheme *const frond_scheme_ct_rbf_local;
/** @brief ct-rbf-global: Clough-Tocher with global RBF gradients. */
extern const frond_scheme *const frond_scheme_ct_rbf_global;
/** @brief ct-nielson: Clough-Tocher with Nielson's minimum-norm-network gradients. */
extern const frond_scheme *const frond_scheme_ct_nielson;
/** @brief ct-lsq: Clough-Tocher with local quadratic least-squares gradients. */
extern const frond_scheme *const frond_scheme_ct_lsq;
/** @brief ct-user: Clough-Tocher with the caller's gradients (frond_interp_set_gradients()). */
extern const frond_scheme *const frond_scheme_ct_user;
/** @brief linear: piecewise linear on the Delaunay triangulation. */
extern const frond_scheme *const frond_scheme_linear;

/** @brief pu-rbf: partition of unity of local RBFs (PHS r^3 with cubics by default). */
extern const frond_scheme *const frond_scheme_pu_rbf;

/** @brief What a scheme needs and gives: the bits of frond_scheme_flags(). */
enum {
  FROND_SCHEME_MESHLESS = 1 << 0,     /**< works on the sites alone, never on a mesh */
  FROND_SCHEME_TRIANGULATED = 1 << 1, /**< works on a triangulation of the sites (its own
                                           Delaunay one, or the caller's) */
  FROND_SCHEME_GRADIENTS = 1 << 2,    /**< gives gradients */
  FROND_SCHEME_LAPLACIANS = 1 << 3,   /**< gives Laplacians (frond_interp_eval_laplacian()) */
  FROND_SCHEME_FITS_RBF = 1 << 4,     /**< reads the RBF settings (kernel, shape, c, ...) */
  FROND_SCHEME_BOUNDED = 1 << 5,      /**< NaN outside its region unless extrapolating */
  FROND_SCHEME_USER_GRADIENTS = 1 << 6 /**< needs frond_interp_set_gradients() */
};

/**
 * @brief The scheme registered under a name.
 * @param name a scheme's name ("ct-rbf-local", ...; NULL gives NULL)
 * @return the scheme, or NULL
 */
const frond_scheme *frond_scheme_by_name(const char *name);
/**
 * @brief The registered schemes, one by one, in the order --help lists
 *        them.
 * @param i a 0-based index
 * @return the i-th scheme, or NULL for i < 0 or past the end
 */
const frond_scheme *frond_scheme_at(int i);
/**
 * @brief A scheme's name.
 * @param s the scheme
 * @return its static name, or NULL for NULL
 */
const char *frond_scheme_name(const frond_scheme *s);
/**
 * @brief A scheme's one-line description.
 * @param s the scheme
 * @return its static description, or NULL for NULL
 */
const char *frond_scheme_description(const frond_scheme *s);
/**
 * @brief A scheme's flags.
 * @param s the scheme
 * @return the `FROND_SCHEME_*` flags, 0 for NULL
 */
unsigned frond_scheme_flags(const frond_scheme *s);
/**
 * @brief Whether a scheme works on a triangulation.
 * @param s the scheme
 * @return 1 when `flags & FROND_SCHEME_TRIANGULATED`, else 0
 */
int frond_scheme_is_triangulated(const frond_scheme *s);
/**
 * @brief Whether a key is one of the scheme's own options (those
 *        frond_interp_set_option() routes to the scheme's state).
 *
 * ct-rbf-local: element, local.neighbors, local.per_patch_c,
 * local.global_c_max; the other Clough-Tocher schemes: element; pu-rbf:
 * pu.leaf, pu.overlap, pu.sites, pu.max_sites.
 *
 * @param s the scheme
 * @param key an option's name
 * @return 1 when the scheme takes @p key as its own, else 0 (also for NULL)
 */
int frond_scheme_takes_option(const frond_scheme *s, const char *key);

/**
 * @brief Create an interpolator for a scheme.
 *
 * Defaults: kernel mq (pu-rbf: phs3), shape auto (rippa), the default
 * degree (see frond_interp_set_option()), solver tsvd, the incremental
 * Delaunay triangulation, no extrapolation.
 *
 * @param out receives the interpolator (NULL after a failure)
 * @param s the scheme (NULL: ct-rbf-local)
 * @param err receives the message on failure (may be NULL)
 * @return #FROND_OK; #FROND_ERR_INVALID (@p out NULL); #FROND_ERR_NOMEM
 */
frond_status frond_interp_create(frond_interp **out, const frond_scheme *s, frond_error *err);
/**
 * @brief Free an interpolator and set `*it` to NULL.
 * @param it the interpolator's handle; NULL or a NULL handle does nothing
 */
void frond_interp_destroy(frond_interp **it);
/**
 * @brief The scheme an interpolator was created with.
 * @param it the interpolator
 * @return the scheme (NULL for NULL)
 */
const frond_scheme *frond_interp_scheme(const frond_interp *it);

/**
 * @brief Set the RBF's kernel.
 *
 * The RBF setters apply to the schemes flagged #FROND_SCHEME_FITS_RBF (rbf,
 * ct-rbf-local, ct-rbf-global, pu-rbf); the others (linear, ct-nielson,
 * ct-lsq, ct-user) refuse them with #FROND_ERR_INVALID rather than ignore
 * them.  They accept exactly the values the frond_rbf_set_*() functions
 * accept.
 *
 * @param it the interpolator
 * @param k the kernel
 * @return #FROND_OK; #FROND_ERR_INVALID
 */
frond_status frond_interp_set_kernel(frond_interp *it, const frond_kernel *k);
/**
 * @brief Set the shape strategy (see frond_interp_set_kernel() for the
 *        schemes that take it).
 * @param it the interpolator
 * @param s the strategy
 * @return #FROND_OK; #FROND_ERR_INVALID
 */
frond_status frond_interp_set_shape(frond_interp *it, const frond_shape *s);
/**
 * @brief Fix c (see frond_interp_set_kernel() for the schemes that take it).
 * @param it the interpolator
 * @param c a positive normal double, in the sites' units
 * @return #FROND_OK; #FROND_ERR_INVALID
 */
frond_status frond_interp_set_c(frond_interp *it, double c);
/**
 * @brief Set the polynomial degree (see frond_interp_set_kernel() for the
 *        schemes that take it).
 * @param it the interpolator
 * @param degree -1..#FROND_DEGREE_MAX or #FROND_DEGREE_DEFAULT
 * @return #FROND_OK; #FROND_ERR_INVALID
 */
frond_status frond_interp_set_degree(frond_interp *it, int degree);
/**
 * @brief Set the linear solver (see frond_interp_set_kernel() for the
 *        schemes that take it).
 * @param it the interpolator
 * @param s the solver
 * @return #FROND_OK; #FROND_ERR_INVALID
 */
frond_status frond_interp_set_solver(frond_interp *it, const frond_solver *s);
/**
 * @brief Set all of the RBF settings at once (copied; checked at fit time).
 * @param it the interpolator
 * @param s the settings
 * @return #FROND_OK; #FROND_ERR_INVALID (NULL arguments, or a scheme that
 *         fits no RBF)
 */
frond_status frond_interp_set_settings(frond_interp *it, const frond_rbf_settings *s);
/**
 * @brief The RBF settings in use.
 * @param it the interpolator
 * @return the settings, owned by @p it (NULL for NULL)
 */
const frond_rbf_settings *frond_interp_settings(const frond_interp *it);
/**
 * @brief Gradients for ct-user.
 *
 * The arrays are not copied here but at fit time, so they must stay valid
 * until frond_interp_fit() or frond_interp_fit_mesh() returns.
 *
 * @param it the interpolator
 * @param grad 2 gradient components per site
 * @param mid 6 midpoint gradient components per triangle of the
 *        triangulation the fit makes or is given (see
 *        frond_ct_element_setup()), or NULL for the reduced element
 * @return #FROND_OK; #FROND_ERR_INVALID (@p it NULL)
 */
frond_status frond_interp_set_gradients(frond_interp *it, const double *grad, const double *mid);

/**
 * @brief Set one option from strings (the layer shared with the CLI's
 *        --option).
 *
 * Keys:
 * - those of frond_rbf_settings_set() (kernel, shape, c, degree, solver,
 *   the solver options, rippa.norm, rippa.cmin, rippa.cmax, rippa.scan,
 *   density.sites), for the schemes flagged #FROND_SCHEME_FITS_RBF;
 * - `extrapolate` (0|1, also no|yes, false|true);
 * - `threads` (0..1024: the OpenMP threads of this object's fits and
 *   evaluations, set on the calling thread for each call's duration; 0, the
 *   default, leaves the caller's);
 * - `delaunay` (incremental|qhull), for the triangulated schemes;
 * - `element` (full|reduced), for the Clough-Tocher schemes;
 * - `local.neighbors` (1..64), `local.per_patch_c` (0|1) and
 *   `local.global_c_max` (nodes up to which the local RBFs' c comes from one
 *   global run of the shape strategy, default 1000; beyond, the median over
 *   64 patches spread over the sites' box), for ct-rbf-local;
 * - `pu.leaf` (1..64: sites per cell, 8), `pu.overlap` ((1, 16]: a patch's
 *   radius over its cell's half-diagonal, 1.5), `pu.sites` (0 or 1..256:
 *   the fewest sites a patch holds; 0: 3 per monomial, at least 24),
 *   `pu.max_sites` (0 or 1..256; 0: 4 x pu.sites), for pu-rbf.
 *
 * An option the scheme does not read is refused: the RBF settings by the
 * schemes that fit no RBF, a scheme's own options
 * (frond_scheme_takes_option()) by the others, delaunay by the meshless
 * ones.  Defaults of the RBF settings are the library's
 * (frond_rbf_settings_default()), but for pu-rbf's kernel (phs3); with the
 * default degree, ct-rbf-local and ct-rbf-global use at least a linear
 * polynomial, pu-rbf cubics for the polyharmonic kernels.
 *
 * @param it the interpolator
 * @param key the option's name
 * @param value its value
 * @return #FROND_OK; #FROND_ERR_INVALID (a bad value, an option the scheme
 *         does not read, NULL arguments); #FROND_ERR_UNKNOWN_NAME (an
 *         unknown key or name); #FROND_ERR_UNSUPPORTED (a solver this build
 *         lacks); #FROND_ERR_RANGE; the message is in
 *         frond_interp_last_message()
 */
frond_status frond_interp_set_option(frond_interp *it, const char *key, const char *value);

/**
 * @brief A progress callback of long fits.
 * @param user the pointer given to frond_interp_set_progress()
 * @param done the work done so far (pu-rbf: patches fitted)
 * @param total the whole work
 */
typedef void (*frond_progress_fn)(void *user, double done, double total);
/**
 * @brief Report the progress of long fits (pu-rbf's patches).
 *
 * @p fn is called now and then from the calling thread during
 * frond_interp_fit(), and once with done == total at the end.  The library
 * never prints.
 *
 * @param it the interpolator
 * @param fn the callback; NULL stops the reports
 * @param user passed to @p fn
 * @return #FROND_OK; #FROND_ERR_INVALID (@p it NULL)
 */
frond_status frond_interp_set_progress(frond_interp *it, frond_progress_fn fn, void *user);

/**
 * @brief Fit the sites and the first value column of a point set.
 *
 * Triangulated schemes build the Delaunay triangulation of the sites.  A
 * failed fit leaves the interpolator unfitted.
 *
 * @param it the interpolator
 * @param p the point set (at least one value column; only the first is
 *        fitted)
 * @return #FROND_OK, or a warning with a usable fit (the RBF fits' and the
 *         gradient estimators' warnings: #FROND_WARN_ILL_CONDITIONED,
 *         #FROND_WARN_RANK_DEFICIENT, #FROND_WARN_NOT_CONVERGED); errors
 *         #FROND_ERR_INVALID (no values, NULL arguments, bad settings),
 *         #FROND_ERR_DUPLICATE (coincident or nearly coincident sites),
 *         #FROND_ERR_TOO_FEW, the triangulation's errors
 *         (frond_mesh_delaunay()), the RBF fits' errors (frond_rbf_fit()),
 *         #FROND_ERR_UNSUPPORTED (a solver the scheme cannot use),
 *         #FROND_ERR_NOMEM.  The message is in frond_interp_last_message().
 */
frond_status frond_interp_fit(frond_interp *it, const frond_points *p);
/**
 * @brief Fit on a triangulation the caller made (the leaf pipeline's
 *        meshes).
 *
 * Meshless schemes fit the mesh's vertices and ignore its triangles.
 *
 * @param it the interpolator
 * @param mesh the triangulation, whose vertices are the sites; it must
 *        outlive the fit (frond_interp_mesh() returns it)
 * @param f one value per vertex
 * @return as frond_interp_fit()
 */
frond_status frond_interp_fit_mesh(frond_interp *it, const frond_mesh *mesh, const double *f);

/**
 * @brief Evaluate at m points.
 *
 * Thread-safe on a fitted interpolator.
 *
 * @param it the fitted interpolator
 * @param m the number of points (0 does nothing)
 * @param q 2m coordinates, interleaved
 * @param val receives m values (NaN outside a bounded scheme's region
 *        without extrapolation)
 * @param grad receives 2m gradient components (df/dx, df/dy per point), or
 *        NULL
 * @return #FROND_OK; #FROND_WARN_FAR_FIELD (rbf: some values NaN);
 *         #FROND_ERR_STATE before a fit; #FROND_ERR_INVALID (NULL @p it,
 *         @p q or @p val with m > 0, m < 0); #FROND_ERR_NOMEM
 */
frond_status frond_interp_eval(const frond_interp *it, frond_index m, const double *q,
                               double *val, double *grad);
/**
 * @brief frond_interp_eval() with Laplacians.
 * @param it the fitted interpolator
 * @param m the number of points
 * @param q 2m coordinates, interleaved
 * @param val receives m values
 * @param grad receives 2m gradient components, or NULL
 * @param lap receives m Laplacians, or NULL; only the schemes flagged
 *        #FROND_SCHEME_LAPLACIANS (rbf) give them
 * @return as frond_interp_eval(); #FROND_ERR_UNSUPPORTED for @p lap with
 *         another scheme
 */
frond_status frond_interp_eval_laplacian(const frond_interp *it, frond_index m, const double *q,
                                         double *val, double *grad, double *lap);

/**
 * @brief The message of the last failed call, or of the last fit's warning.
 * @param it the interpolator
 * @return a string owned by @p it, "" if none (and for NULL)
 */
const char *frond_interp_last_message(const frond_interp *it);
/**
 * @brief The triangulation of the fit.
 * @param it the interpolator
 * @return the mesh (owned by @p it, or the caller's given to
 *         frond_interp_fit_mesh()); NULL for meshless schemes or before a
 *         fit
 */
const frond_mesh *frond_interp_mesh(const frond_interp *it);
/**
 * @brief The c used by the fit, in the sites' units.
 * @param it the interpolator
 * @return c; NaN before a fit and where no single c applies: kernels
 *         without a length scale (but scheme rbf gives 0 there, as
 *         frond_rbf_c() does), the nielson, lsq and linear schemes, pu-rbf
 *         (which reports none), and ct-rbf-local with a c per patch
 */
double frond_interp_c(const frond_interp *it);

#ifdef __cplusplus
}
#endif
#endif
