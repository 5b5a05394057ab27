/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The kernel registry: the one table the CLI and the option layer search by
 * name.  Adding a kernel is one line here plus its file.
 *
 * The table holds the addresses of the exported pointers, not their values:
 * the pointers live in other translation units and are not constant
 * expressions in C, but their addresses are. */
#include <string.h>

#include "kernel_impl.h"

static const frond_kernel *const *const registry[] = {
  &frond_kernel_mq,          &frond_kernel_imq,         &frond_kernel_gaussian,
  &frond_kernel_tps,         &frond_kernel_phs3,        &frond_kernel_phs5,
  &frond_kernel_phs7,        &frond_kernel_wendland_c2, &frond_kernel_wendland_c4,
  &frond_kernel_wendland_c6,
};

enum { REGISTRY_SIZE = (int)(sizeof registry / sizeof registry[0]) };

/* The kernel registered under name, or NULL. */
const frond_kernel *frond_kernel_by_name(const char *name)
{
  if (!name) return NULL;
  for (int i = 0; i < REGISTRY_SIZE; i++)
    if (strcmp((*registry[i])->name, name) == 0) return *registry[i];
  return NULL;
}

/* The i-th registered kernel (0-based), or NULL past the end. */
const frond_kernel *frond_kernel_at(int i)
{
  if (i < 0 || i >= REGISTRY_SIZE) return NULL;
  return *registry[i];
}
