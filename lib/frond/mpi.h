/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond and MPI: the communicator of the distributed solver (petsc).
 *
 * frond's other headers do not include <mpi.h> (most programs never use
 * MPI), so frond_solver_options carries the communicator as a Fortran
 * handle, an int that every MPI converts to and from its C handle.  This
 * header, installed only when frond is built with PETSc, converts for
 * programs that use MPI themselves:
 *
 *   frond_solver_options o;
 *   frond_solver_options_default(&o);
 *   frond_solver_options_set_comm(&o, MPI_COMM_SELF);  // one fit per rank
 *
 * Without it the petsc solver works on MPI_COMM_WORLD, or on the host's
 * PETSC_COMM_WORLD when the host initialized PETSc.  When frond starts
 * PETSc itself it makes PETSc's own world this one process, so that a fit
 * on a sub-communicator involves only that communicator's ranks. */
/**
 * @file frond/mpi.h
 * @brief The communicator of the distributed solver (petsc), for programs
 *        that use MPI themselves.
 *
 * frond's other headers do not include `<mpi.h>` (most programs never use
 * MPI), so #frond_solver_options carries the communicator as a Fortran
 * handle, an int that every MPI converts to and from its C handle.  This
 * header, installed only when frond is built with PETSc, converts:
 *
 * @code
 * frond_solver_options o;
 * frond_solver_options_default(&o);
 * frond_solver_options_set_comm(&o, MPI_COMM_SELF);  // one fit per rank
 * @endcode
 *
 * Without it the petsc solver works on MPI_COMM_WORLD, or on the host's
 * PETSC_COMM_WORLD when the host initialized PETSc.  When frond starts PETSc
 * itself it makes PETSc's own world this one process, so that a fit on a
 * sub-communicator involves only that communicator's ranks.
 */
#ifndef FROND_MPI_H
#define FROND_MPI_H

#include <mpi.h>

#include "solver.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * @brief Make the petsc back end work on a communicator.
 *
 * Every rank of @p comm, and no other, then takes part in the collective
 * calls (fit, factor, solve, gather, destroy).  Factorizations duplicate
 * @p comm, but frond_factor_comm() and frond_rbf_eval_distributed() read its
 * rank and size again: keep @p comm valid while fits made with @p o are
 * used.  See also frond_solver_comm().
 *
 * @param o the options to change; NULL does nothing
 * @param comm the communicator
 */
static inline void frond_solver_options_set_comm(frond_solver_options *o, MPI_Comm comm)
{
  if (!o) return;
  o->comm_f = (int)MPI_Comm_c2f(comm);
  o->comm_set = 1;
}

#ifdef __cplusplus
}
#endif
#endif
