/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Fuzz the PLY reader on its own: every input is made to start with the
 * "ply" magic line (prepended when missing), so that no execution is spent
 * in the text reader.  The checks are fuzz_scan's. */
#include "fuzz_util.h"

#include <math.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  static const char magic[] = "ply\n";
  int has = size >= 3 && memcmp(data, "ply", 3) == 0;
  uint8_t *buf = malloc(size + 4);
  FUZZ_REQUIRE(buf != NULL, "out of memory");
  size_t len = 0;
  if (!has) {
    memcpy(buf, magic, 4);
    len = 4;
  }
  memcpy(buf + len, data, size);
  len += size;
  FILE *f = fuzz_stream(buf, len);
  frond_index n = -1;
  double *xyz = (double *)&n;
  frond_error err;
  frond_status st = frond_scan_read_stream(f, "leaf.ply", &n, &xyz, &err);
  fclose(f);
  free(buf);
  if (st != FROND_OK) {
    fuzz_check_refusal(st, err.message, "leaf.ply");
    FUZZ_REQUIRE(n == 0 && xyz == NULL, "a refused read left n = %lld", (long long)n);
    return 0;
  }
  FUZZ_REQUIRE(n >= 1 && xyz != NULL, "FROND_OK with n = %lld", (long long)n);
  for (frond_index i = 0; i < 3 * n; i++) FUZZ_REQUIRE(isfinite(xyz[i]), "coordinate %lld", (long long)i);
  free(xyz);
  return 0;
}
