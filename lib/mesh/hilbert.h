/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Hilbert-curve indices on a 2^16 x 2^16 grid, for spatially coherent orders
 * (insertion order of the triangulation, record order of the locator).
 * Not installed. */
#ifndef FROND_MESH_HILBERT_H
#define FROND_MESH_HILBERT_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

/* The Hilbert curve as a 4-state automaton (the state is the reflection and
 * transposition accumulated so far), tabulated for 4 bits of x and y at a
 * time: 4 lookups index a 2^16 x 2^16 grid. */
typedef struct frond__hilbert_table {
  uint8_t digits[4][256];
  uint8_t state[4][256];
} frond__hilbert_table;

static inline void frond__hilbert_init(frond__hilbert_table *h)
{
  for (unsigned s0 = 0; s0 < 4; s0++)
    for (unsigned in = 0; in < 256; in++) {
      unsigned swap = s0 & 1, flip = s0 >> 1, d = 0;
      for (int bit = 3; bit >= 0; bit--) {
        unsigned tx = ((in >> (4 + bit)) & 1) ^ flip, ty = ((in >> bit) & 1) ^ flip;
        if (swap) {
          unsigned t = tx;
          tx = ty;
          ty = t;
        }
        d = (d << 2) | ((3 * tx) ^ ty);
        if (!ty) {
          flip ^= tx;
          swap ^= 1;
        }
      }
      h->digits[s0][in] = (uint8_t)d;
      h->state[s0][in] = (uint8_t)(swap | flip << 1);
    }
}

static inline uint32_t frond__hilbert_key(const frond__hilbert_table *h, uint32_t x, uint32_t y)
{
  uint32_t st = 0, d = 0;
  for (int shift = 12; shift >= 0; shift -= 4) {
    uint32_t in = ((x >> shift) & 15) << 4 | ((y >> shift) & 15);
    d = d << 8 | h->digits[st][in];
    st = h->state[st][in];
  }
  return d;
}

/* LSD radix sort of words by bits [lo, hi), 8 at a time; a pass whose digit
 * is the same for all is skipped. */
static inline void frond__radix_sort(uint64_t *a, uint64_t *tmp, size_t n, int lo, int hi)
{
  if (n < 2) return;
  for (int shift = lo; shift < hi; shift += 8) {
    size_t count[257] = {0};
    uint64_t mask = (hi - shift >= 8 ? 255u : (1u << (hi - shift)) - 1);
    for (size_t i = 0; i < n; i++) count[((a[i] >> shift) & mask) + 1]++;
    if (count[((a[0] >> shift) & mask) + 1] == n) continue;
    for (int b = 0; b < 256; b++) count[b + 1] += count[b];
    for (size_t i = 0; i < n; i++) tmp[count[(a[i] >> shift) & mask]++] = a[i];
    memcpy(a, tmp, n * sizeof *a);
  }
}

#endif
