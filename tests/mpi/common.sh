# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# Sourced by the MPI tests (tests/mpi/cli.sh, tests/mpi/pde.sh): the CLI tests' helpers, a
# skip (exit 77) without mpiexec or the petsc solver, and the environment two ranks need.
# MPIEXEC comes from configure through the test environment.
. "$(dirname "${BASH_SOURCE[0]}")/../cli/common.sh"

if [ -z "${MPIEXEC-}" ] || [ "$MPIEXEC" = no ] || ! command -v "$MPIEXEC" >/dev/null 2>&1; then
  echo "SKIP: no mpiexec found by configure (MPIEXEC='${MPIEXEC-}')" >&2
  exit 77
fi
if ! "$FROND" interp --help | grep -q '^ *petsc  '; then
  echo "SKIP: the petsc solver is not built in" >&2
  exit 77
fi
# Open MPI refuses root without these (containers, CI); one BLAS/OpenMP
# thread per rank, as two ranks share the two cores of a CI runner
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1} OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1}
unset PETSC_OPTIONS
# under AddressSanitizer: slow unwinding, so that .ci/run's suppressions of
# Open MPI's own leaks match (see tests/mpi/run.sh)
case ${ASAN_OPTIONS:-} in
  '' | *fast_unwind_on_malloc*) ;;
  *) export ASAN_OPTIONS="$ASAN_OPTIONS:fast_unwind_on_malloc=0:malloc_context_size=64" ;;
esac
mpi2() { "$MPIEXEC" -n 2 --oversubscribe "$@"; }
