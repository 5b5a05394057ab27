/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Private declarations of the shape-strategy module. */
#ifndef FROND_SHAPE_IMPL_H
#define FROND_SHAPE_IMPL_H

#include "frond/shape.h"

/* The descriptor tables themselves, so that the registry can list their
 * addresses in a static initialiser. */
extern const frond_shape frond__shape_franke_desc;
extern const frond_shape frond__shape_hardy_desc;
extern const frond_shape frond__shape_rippa_desc;
extern const frond_shape frond__shape_fixed_desc;
extern const frond_shape frond__shape_density_desc;
extern const frond_shape frond__shape_auto_desc;

/* The settings in effect: p->rbf, or the defaults (in *scratch). */
const frond_rbf_settings *frond__shape_settings(const frond_shape_problem *p,
                                                frond_rbf_settings *scratch);

/* Franke's c for the sites of p, used by rippa to centre its search. */
frond_status frond__franke_c(frond_index n, const double *xy, double *c, frond_error *err);

#endif
