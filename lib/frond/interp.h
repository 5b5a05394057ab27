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

typedef struct frond_scheme frond_scheme;
typedef struct frond_interp frond_interp;

extern const frond_scheme *const frond_scheme_rbf;
extern const frond_scheme *const frond_scheme_ct_rbf_local;
extern const frond_scheme *const frond_scheme_ct_rbf_global;
extern const frond_scheme *const frond_scheme_ct_nielson;
extern const frond_scheme *const frond_scheme_ct_lsq;
extern const frond_scheme *const frond_scheme_ct_user;
extern const frond_scheme *const frond_scheme_linear;

extern const frond_scheme *const frond_scheme_pu_rbf;

/* What a scheme needs and gives (frond_scheme_flags). */
enum {
  FROND_SCHEME_MESHLESS = 1 << 0,     /* works on the sites alone, never on a mesh */
  FROND_SCHEME_TRIANGULATED = 1 << 1, /* works on a triangulation of the sites (its own
                                         Delaunay one, or the caller's) */
  FROND_SCHEME_GRADIENTS = 1 << 2,    /* gives gradients */
  FROND_SCHEME_LAPLACIANS = 1 << 3,   /* gives Laplacians (frond_interp_eval_laplacian) */
  FROND_SCHEME_FITS_RBF = 1 << 4,     /* reads the RBF settings (kernel, shape, c, ...) */
  FROND_SCHEME_BOUNDED = 1 << 5,      /* NaN outside its region unless extrapolating */
  FROND_SCHEME_USER_GRADIENTS = 1 << 6 /* needs frond_interp_set_gradients */
};

/* The registered schemes: by name, by index (NULL past the end). */
const frond_scheme *frond_scheme_by_name(const char *name);
const frond_scheme *frond_scheme_at(int i);
const char *frond_scheme_name(const frond_scheme *s);
const char *frond_scheme_description(const frond_scheme *s);
/* The FROND_SCHEME_* flags (0 for NULL). */
unsigned frond_scheme_flags(const frond_scheme *s);
/* 1 when the scheme works on a triangulation: flags & FROND_SCHEME_TRIANGULATED. */
int frond_scheme_is_triangulated(const frond_scheme *s);
/* 1 when key is one of the scheme's own options (local.*, element, pu.*):
 * those frond_interp_set_option routes to the scheme's state. */
int frond_scheme_takes_option(const frond_scheme *s, const char *key);

/* Create an interpolator for scheme s (NULL: ct-rbf-local).  Defaults: kernel
 * mq (pu-rbf: phs3), shape auto (rippa), the default degree (see the string
 * layer below), solver tsvd, no extrapolation. */
frond_status frond_interp_create(frond_interp **out, const frond_scheme *s, frond_error *err);
void frond_interp_destroy(frond_interp **it);
/* The scheme the interpolator was created with. */
const frond_scheme *frond_interp_scheme(const frond_interp *it);

/* The RBF settings, for the schemes that fit an RBF (rbf, ct-rbf-local,
 * ct-rbf-global); the others (linear, ct-nielson, ct-lsq, ct-user) refuse
 * them with FROND_ERR_INVALID rather than ignore them, and extrapolate
 * outside the hull with MQ at Franke's c. */
frond_status frond_interp_set_kernel(frond_interp *it, const frond_kernel *k);
frond_status frond_interp_set_shape(frond_interp *it, const frond_shape *s);
frond_status frond_interp_set_c(frond_interp *it, double c);
frond_status frond_interp_set_degree(frond_interp *it, int degree);
frond_status frond_interp_set_solver(frond_interp *it, const frond_solver *s);
/* All of the RBF settings at once, and the settings in use. */
frond_status frond_interp_set_settings(frond_interp *it, const frond_rbf_settings *s);
const frond_rbf_settings *frond_interp_settings(const frond_interp *it);
/* Gradients for ct-user: grad (2 per site) and optional mid (6 per triangle
 * of the triangulation the fit makes or is given); copied at fit time, so
 * they must stay valid until then. */
frond_status frond_interp_set_gradients(frond_interp *it, const double *grad, const double *mid);

/* The string layer shared with the CLI.  Keys: those of frond_rbf_settings_set
 * (kernel, shape, c, degree, solver, the solver options, rippa.norm,
 * rippa.cmin, rippa.cmax, rippa.scan, density.sites), plus extrapolate (0|1), local.neighbors (1..64),
 * local.per_patch_c (0|1), local.global_c_max (nodes up to which rbf-local's c
 * comes from one global run of the shape strategy, default 1000; beyond, the
 * median over 64 patches), delaunay (incremental|qhull), element (full|reduced),
 * pu.leaf (1..64: sites per cell, 8), pu.overlap ((1, 16]: a patch's radius
 * over its cell's half-diagonal, 1.5), pu.sites (0 or 1..256: the fewest
 * sites a patch holds; 0: 3 per monomial, at least 24), pu.max_sites (0 or
 * 1..256; 0: 4 x pu.sites), threads (0..1024: the OpenMP threads of this
 * object's fits and evaluations, set on the calling thread for each call's
 * duration; 0, the default, leaves the caller's).
 * An option the scheme does not read is refused (FROND_ERR_INVALID): the RBF
 * settings by the schemes that fit no RBF, a scheme's own options
 * (frond_scheme_takes_option: local.*, element, pu.*) by the others,
 * delaunay by the meshless ones.  Defaults of the RBF settings are the
 * library's (frond_rbf_settings_default), but for pu-rbf's kernel (phs3);
 * with the default degree, ct-rbf-local and ct-rbf-global use at least a
 * linear polynomial, pu-rbf cubics for the polyharmonic kernels. */
frond_status frond_interp_set_option(frond_interp *it, const char *key, const char *value);

/* Progress of long fits (pu-rbf's patches): fn(user, done, total) is called
 * now and then from the calling thread during frond_interp_fit, and once
 * with done == total at the end; NULL stops it.  The library never prints. */
typedef void (*frond_progress_fn)(void *user, double done, double total);
frond_status frond_interp_set_progress(frond_interp *it, frond_progress_fn fn, void *user);

/* Fit the sites and the first value set of p.  Triangulation schemes build
 * the Delaunay triangulation of the sites. */
frond_status frond_interp_fit(frond_interp *it, const frond_points *p);
/* Fit on a triangulation the caller made (its vertices are the sites, with
 * values f): the leaf pipeline's meshes. */
frond_status frond_interp_fit_mesh(frond_interp *it, const frond_mesh *mesh, const double *f);

/* Values (and gradients, 2 per point, when grad is not NULL) at m points. */
frond_status frond_interp_eval(const frond_interp *it, frond_index m, const double *q,
                               double *val, double *grad);
/* The same, with Laplacians (one per point) when lap is not NULL: schemes
 * flagged FROND_SCHEME_LAPLACIANS; the others give FROND_ERR_UNSUPPORTED. */
frond_status frond_interp_eval_laplacian(const frond_interp *it, frond_index m, const double *q,
                                         double *val, double *grad, double *lap);

const char *frond_interp_last_message(const frond_interp *it);
/* The triangulation of the fit (NULL for rbf or before a fit). */
const frond_mesh *frond_interp_mesh(const frond_interp *it);
/* The c used (NaN where none applies: kernels without c, the nielson, lsq
 * and linear schemes, and rbf-local with a c per patch). */
double frond_interp_c(const frond_interp *it);

#ifdef __cplusplus
}
#endif
#endif
