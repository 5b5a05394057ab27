/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Fuzz the NumPy .npy reader (lib/core/npy.c): whole point files, as
 * frond_points_read takes them, and the batched reader the CLI streams
 * queries with.  The first byte picks the read mode, the merge flag and the
 * batch size; the rest is the file.  A read either gives finite sites of
 * the mode's shape (distinct unless the mode keeps repeats) or refuses with
 * one line naming the file; batches add up to the header's row count. */
#include "fuzz_util.h"

#include <math.h>

#include "core/npy.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  if (size < 1) return 0;
  static const frond_read_mode modes[3] = {FROND_READ_XY, FROND_READ_XYF, FROND_READ_XYF_ANY};
  frond_read_mode mode = modes[data[0] % 3];
  unsigned flags = (data[0] / 3) % 2 ? FROND_READ_MERGE_DUPLICATES : 0;
  frond_index batch = 1 + (data[0] / 6) % 7;
  frond_error err;

  FILE *f = fuzz_stream(data + 1, size - 1);
  frond_points *p = NULL;
  frond_status st = frond__npy_read_points(&p, f, "in.npy", mode, flags, &err);
  fclose(f);
  if (st != FROND_OK) {
    fuzz_check_refusal(st, err.message, "in.npy");
    FUZZ_REQUIRE(p == NULL, "a refused read left a point set");
  } else {
    fuzz_check_points(p, mode);
    frond_points_destroy(&p);
  }

  /* the batched reader */
  f = fuzz_stream(data + 1, size - 1);
  frond__npy_in *r = NULL;
  st = frond__npy_open(&r, f, "in.npy", mode, &err);
  if (st != FROND_OK) {
    fuzz_check_refusal(st, err.message, "in.npy");
    FUZZ_REQUIRE(r == NULL, "a refused open left a reader");
  } else {
    const frond_index rows = frond__npy_rows(r);
    const int cols = frond__npy_columns(r);
    FUZZ_REQUIRE(rows >= 0 && cols >= 1, "shape (%lld, %d)", (long long)rows, cols);
    double *buf = malloc(sizeof(double) * (size_t)batch * (size_t)cols);
    FUZZ_REQUIRE(buf != NULL, "out of memory");
    frond_index total = 0, got = 0;
    do {
      st = frond__npy_next(r, batch, buf, &got, &err);
      if (st != FROND_OK) break;
      FUZZ_REQUIRE(got >= 0 && got <= batch, "a batch of %lld", (long long)got);
      for (frond_index i = 0; i < got * cols; i++) FUZZ_REQUIRE(isfinite(buf[i]), "a batch value");
      total += got;
    } while (got > 0);
    if (st != FROND_OK) fuzz_check_refusal(st, err.message, "in.npy");
    else FUZZ_REQUIRE(total == rows, "batches gave %lld of %lld rows", (long long)total, (long long)rows);
    free(buf);
    frond__npy_close(&r);
  }
  fclose(f);
  return 0;
}
