/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Fuzz the scan reader (frond_scan_read_stream): x y z text and PLY in its
 * three formats, told apart by the "ply" magic line as the reader does.  A
 * read either gives n >= 1 finite points or refuses with one line naming
 * the file, leaving nothing allocated. */
#include "fuzz_util.h"

#include <math.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  FILE *f = fuzz_stream(data, size);
  frond_index n = -1;
  double *xyz = (double *)&n; /* the reader must overwrite both */
  frond_error err;
  frond_status st = frond_scan_read_stream(f, "scan.ply", &n, &xyz, &err);
  fclose(f);
  if (st != FROND_OK) {
    fuzz_check_refusal(st, err.message, "scan.ply");
    FUZZ_REQUIRE(n == 0 && xyz == NULL, "a refused read left n = %lld", (long long)n);
    return 0;
  }
  FUZZ_REQUIRE(n >= 1 && xyz != NULL, "FROND_OK with n = %lld", (long long)n);
  for (frond_index i = 0; i < 3 * n; i++) FUZZ_REQUIRE(isfinite(xyz[i]), "coordinate %lld", (long long)i);
  free(xyz);
  return 0;
}
