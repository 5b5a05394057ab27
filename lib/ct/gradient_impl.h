/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Private declarations of the gradient estimators. */
#ifndef FROND_GRADIENT_IMPL_H
#define FROND_GRADIENT_IMPL_H

#include "frond/gradient.h"

extern const frond_gradient_estimator frond__gradient_rbf_global_desc;
extern const frond_gradient_estimator frond__gradient_rbf_local_desc;
extern const frond_gradient_estimator frond__gradient_nielson_desc;
extern const frond_gradient_estimator frond__gradient_lsq_desc;
extern const frond_gradient_estimator frond__gradient_user_desc;

/* Common argument checks: a mesh and finite values. */
frond_status frond__gradient_check(const frond_gradient_problem *p, const char *who,
                                   frond_error *err);

/* For each triangle edge slot (t, k), call back once per edge: the slots of
 * both triangles sharing it (t2 = -1 on the hull).  Used to give every edge
 * one midpoint gradient. */
typedef void (*frond__edge_fn)(void *ctx, frond_index t, int k, frond_index t2, int k2);
void frond__for_each_edge(const frond_mesh *m, frond__edge_fn fn, void *ctx);

#endif
