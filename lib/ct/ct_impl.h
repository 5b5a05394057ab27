/* Private state of Clough-Tocher surfaces. */
#ifndef FROND_CT_IMPL_H
#define FROND_CT_IMPL_H

#include "frond/ct.h"

struct frond_ct {
  const frond_mesh *mesh; /* borrowed; must outlive the surface */
  frond_index ntri;
  frond_ct_element *el;   /* ntri, in the mesh's triangle order: contiguous for the eval loop */
};

#endif
