#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# The PETSc back end's suite (tests/test_petsc) on one rank, on two ranks,
# and on two ranks with a host that initialized PETSc, or only MPI, itself.
# MPIEXEC comes from configure through the test environment; without it the
# test is skipped (exit 77).  TEST_PETSC overrides the program's path.
prog=${TEST_PETSC:-./tests/test_petsc}
if [ -z "$MPIEXEC" ] || [ "$MPIEXEC" = no ] || ! command -v "$MPIEXEC" >/dev/null 2>&1; then
  echo "tests/mpi/run.sh: skipped: no mpiexec found by configure (MPIEXEC='$MPIEXEC')" >&2
  exit 77
fi
if [ ! -x "$prog" ]; then
  echo "tests/mpi/run.sh: $prog is not built" >&2
  exit 1
fi
# Open MPI refuses root without these (containers, CI)
OMPI_ALLOW_RUN_AS_ROOT=1
OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_ALLOW_RUN_AS_ROOT OMPI_ALLOW_RUN_AS_ROOT_CONFIRM
# one OpenMP/BLAS thread per rank: two ranks share the two cores of a CI runner
OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1}
export OMP_NUM_THREADS OPENBLAS_NUM_THREADS
unset PETSC_OPTIONS FROND_TEST_HOST
# Under AddressSanitizer (the CI's sanitizer build sets ASAN_OPTIONS): Open
# MPI unloads its plugins in MPI_Finalize, and LeakSanitizer's reports name
# their callers (which .ci/run's suppressions match) only when stacks are
# unwound the slow way.
case ${ASAN_OPTIONS:-} in
  '' | *fast_unwind_on_malloc*) ;;
  *) ASAN_OPTIONS="$ASAN_OPTIONS:fast_unwind_on_malloc=0:malloc_context_size=64"
     export ASAN_OPTIONS ;;
esac

status=0
run() {
  echo "== $*"
  "$@" || status=1
}
run "$prog"
run "$MPIEXEC" -n 2 --oversubscribe "$prog"
run env FROND_TEST_HOST=petsc "$MPIEXEC" -n 2 --oversubscribe "$prog"
run env FROND_TEST_HOST=mpi "$MPIEXEC" -n 2 --oversubscribe "$prog"
exit $status
