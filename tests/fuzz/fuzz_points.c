/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Fuzz the point-file reader (frond_points_read_stream) in every read mode.
 * The first byte picks the mode and the merge flag; the rest is the file.
 * A read either gives finite sites of the mode's shape (distinct unless the
 * mode keeps repeats) or refuses with one line naming the file. */
#include "fuzz_util.h"

#include <math.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  if (size < 1) return 0;
  static const frond_read_mode modes[3] = {FROND_READ_XY, FROND_READ_XYF, FROND_READ_XYF_ANY};
  frond_read_mode mode = modes[data[0] % 3];
  unsigned flags = (data[0] / 3) % 2 ? FROND_READ_MERGE_DUPLICATES : 0;
  FILE *f = fuzz_stream(data + 1, size - 1);
  frond_points *p = NULL;
  frond_error err;
  frond_status st = frond_points_read_stream(&p, f, "in.txt", mode, flags, &err);
  fclose(f);
  if (st != FROND_OK) {
    fuzz_check_refusal(st, err.message, "in.txt");
    FUZZ_REQUIRE(p == NULL, "a refused read left a point set");
    return 0;
  }
  fuzz_check_points(p, mode);
  if (mode != FROND_READ_XY) {
    frond_index a = 0, b = 0;
    frond_status d = frond_points_find_duplicate(p, &a, &b, &err);
    FUZZ_REQUIRE(d == FROND_OK, "sites %lld and %lld coincide after a value-mode read",
                 (long long)a, (long long)b);
  }
  frond_points_destroy(&p);
  FUZZ_REQUIRE(p == NULL, "destroy left the pointer");
  return 0;
}
