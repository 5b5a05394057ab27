/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* lib/leaf/synth.c's internals that the tests use. */
#ifndef FROND_SYNTH_IMPL_H
#define FROND_SYNTH_IMPL_H

#include "frond/synth.h"

/* frond_synth_leaf_area with every panel count of its quadrature times refine
 * (1..64; 1 is frond_synth_leaf_area's rule): the convergence test's handle. */
frond_status frond__synth_leaf_area_refined(const frond_synth_leaf_options *o, int refine,
                                            double *area, frond_error *err);

#endif
