/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Private state of Clough-Tocher surfaces. */
#ifndef FROND_CT_IMPL_H
#define FROND_CT_IMPL_H

#include "frond/ct.h"

struct frond_ct {
  const frond_mesh *mesh; /* borrowed; must outlive the surface */
  frond_index ntri;
  frond_ct_element *el;   /* ntri, in the mesh's triangle order: contiguous for the eval loop */
  /* NULL when every triangle has an element.  Otherwise sliver[t] is 1 for a
   * triangle that the mesh's exact predicates accept but that is flat to
   * working precision (as on the hull of a rotated lattice), which no element
   * accepts: a query there is evaluated along the sliver's short edges, with
   * the edge cubics the sound elements take on them (surface.c, sliver_eval).
   * A sliver's element slot holds its vertices and their values and gradients. */
  unsigned char *sliver;
  frond_index nsliver;
};

#endif
