#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# Runs the MPI example (examples/mpi_rbf.c) on two ranks for `make check`.
# MPIEXEC comes from configure through the test environment; without it the
# test is skipped (exit 77).  MPI_RBF overrides the program's path.
prog=${MPI_RBF:-./examples/mpi_rbf}
if [ -z "$MPIEXEC" ] || [ "$MPIEXEC" = no ] || ! command -v "$MPIEXEC" >/dev/null 2>&1; then
  echo "examples/mpi_rbf.sh: skipped: no mpiexec found by configure (MPIEXEC='$MPIEXEC')" >&2
  exit 77
fi
if [ ! -x "$prog" ]; then
  echo "examples/mpi_rbf.sh: $prog is not built" >&2
  exit 1
fi
# Open MPI refuses root without these (containers, CI); one BLAS/OpenMP
# thread per rank, as two ranks share the two cores of a CI runner
OMPI_ALLOW_RUN_AS_ROOT=1
OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1}
export OMPI_ALLOW_RUN_AS_ROOT OMPI_ALLOW_RUN_AS_ROOT_CONFIRM OMP_NUM_THREADS OPENBLAS_NUM_THREADS
unset PETSC_OPTIONS
# under AddressSanitizer: slow unwinding, so that .ci/run's suppressions of
# Open MPI's own leaks match (see tests/mpi/run.sh)
case ${ASAN_OPTIONS:-} in
  '' | *fast_unwind_on_malloc*) ;;
  *) ASAN_OPTIONS="$ASAN_OPTIONS:fast_unwind_on_malloc=0:malloc_context_size=64"
     export ASAN_OPTIONS ;;
esac
exec "$MPIEXEC" -n 2 --oversubscribe "$prog"
