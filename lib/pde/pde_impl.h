/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The Poisson solver's state, shared by the option layer (pde.c) and the two methods
 * (kansa.c, rbffd.c).  Private. */
#ifndef FROND_PDE_IMPL_H
#define FROND_PDE_IMPL_H

#include "../neighbor/grid.h"
#include "frond/pde.h"
#include "frond/shape.h"

typedef enum { PDE_KANSA = 0, PDE_RBFFD = 1 } pde_method;
typedef enum { PDE_SHAPE_LOO = 0, PDE_SHAPE_NUMBER = 1, PDE_SHAPE_GEOMETRIC = 2 } pde_shape_mode;

/* The nodes in the frame xi = (x - centre) / scale, scale a power of two. */
typedef struct pde_frame {
  double cx, cy, scale;
} pde_frame;

struct frond_pde {
  /* options */
  pde_method method;
  frond_rbf_settings rbf; /* kernel, degree, solver and solver options (NULL/DEFAULT: the
                             method's default) */
  int kernel_set, degree_set, solver_set;
  pde_shape_mode shape_mode;
  int shape_set;                /* the user chose the shape */
  double c_given;               /* PDE_SHAPE_NUMBER, in the nodes' units */
  const frond_shape *geometric; /* PDE_SHAPE_GEOMETRIC */
  double loo_cmin, loo_cmax;    /* multiples of the spacing */
  int loo_scan;
  frond_index stencil; /* 0: default */
  int threads;

  /* the last solve */
  int solved;
  frond_index n, nb;
  pde_frame frame;
  double *xi;  /* 2n node coordinates in the frame */
  double *xy;  /* 2n node coordinates as given */
  double *normal; /* 2n: the boundary normals as given, 0 inside */
  unsigned char *kind; /* n: 0 interior, 1 Dirichlet, 2 Neumann */
  double *u;   /* n values at the nodes */
  const frond_kernel *kernel;
  int degree;
  double c_xi;    /* c in the frame (NaN: none) */
  double *coef;   /* kansa: n + npoly expansion coefficients */
  int npoly;
  frond__grid *grid; /* rbf-fd: neighbour search over xi, for eval */
  frond_pde_info info;
  frond_error err;
};

/* The frame of n points: the centre of their bounding box and a power of two at least half
 * its larger side, so that xi lies in [-1, 1]^2 and scaling into it is exact. */
void frond__pde_frame_of(frond_index n, const double *xy, pde_frame *f);

/* c in the frame for a number or a geometric strategy (rbf-fd's default for a kernel with a
 * width: hardy); NaN for kernels without one. */
frond_status frond__pde_fixed_c(frond_pde *p, double *c_xi);

/* The methods.  xi and the flags are the frame's; rhs already scaled into the frame (interior
 * f * scale^2, Neumann g * scale, Dirichlet g); rbf-fd also takes neumann_src, f * scale^2
 * at the Neumann nodes (nb entries, 0 elsewhere), and may rewrite rhs (its ghosted Neumann
 * rows).  Each fills p->u, p->info's method fields and its own state; p->kernel, p->degree
 * are resolved. */
frond_status frond__pde_kansa_solve(frond_pde *p, const double *normal, const unsigned char *neumann,
                                    const double *rhs);
frond_status frond__pde_kansa_eval(const frond_pde *p, frond_index m, const double *xi,
                                   double *u);
frond_status frond__pde_rbffd_solve(frond_pde *p, const double *normal, const unsigned char *neumann,
                                    double *rhs, const double *neumann_src);
frond_status frond__pde_rbffd_eval(const frond_pde *p, frond_index m, const double *xi,
                                   double *u);

/* Sort m entries of a sparse row by column, ascending (rbffd.c). */
void frond__pde_sort_row(frond_index m, frond_index *cols, double *vals);

#endif
