/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* PETSc's own process-wide runtime, for the PETSc back end (petsc.c), and
 * how PETSc's and MPI's errors become frond statuses agreed on by every
 * rank.
 *
 * The runtime.  If the host has not initialized PETSc, the back end does
 * (with its signal handler off) and finalizes it at exit, or at the start
 * of the host's MPI_Finalize when the host started MPI itself (an attribute
 * on MPI_COMM_SELF: the hook the MPI standard gives libraries); a host's
 * PETSc is used and never finalized.  PETSc's runtime is process-wide by
 * PETSc's design (one PetscInitialize per process), so whether frond
 * started it is process-wide too: the flags below, set once under
 * pthread_once (and once more at finalization), are the back end's only
 * process-wide state, and this file is the only one that touches them.
 *
 * Errors.  PETSc's default error handler prints; the back end's entry
 * points push PetscReturnErrorHandler and turn a PetscErrorCode into a
 * frond status with PETSc's own message (frond__petsc_fail).  A failure on
 * one rank is agreed on by all (the first failing rank's status and
 * message: frond__petsc_agree), so that no rank is left waiting in a
 * collective call. */
#define _POSIX_C_SOURCE 200809L
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "petsc_impl.h"

/* ---- PETSc's runtime ------------------------------------------------------------------- */

/* Process-wide because PETSc's runtime is: written by runtime_start under
 * runtime_once, and runtime_done by runtime_stop at exit or MPI_Finalize. */
static pthread_once_t runtime_once = PTHREAD_ONCE_INIT;
static PetscErrorCode runtime_error;    /* PetscInitialize's failure, when frond called it */
static int runtime_was_finalized;       /* PETSc had been finalized before frond's first use */
static int runtime_ours, runtime_done;  /* frond started PETSc; and has finalized it */
static int runtime_mpi_ours;            /* frond started MPI too (finalized after PETSc) */

static void runtime_stop(void)
{
  if (!runtime_ours || runtime_done) return;
  runtime_done = 1;
  PetscBool up = PETSC_FALSE;
  int mpi_gone = 0;
  if (PetscInitialized(&up) || !up) return;
  /* the host finalized MPI without frond's hook: PETSc cannot shut down cleanly */
  if (MPI_Finalized(&mpi_gone) != MPI_SUCCESS || mpi_gone) return;
  PetscPushErrorHandler(PetscReturnErrorHandler, NULL);
  (void)PetscFinalize();
  if (runtime_mpi_ours) (void)MPI_Finalize();
}

/* MPI_Finalize deletes MPI_COMM_SELF's attributes first, while MPI still works. */
static int self_delete(MPI_Comm comm, int keyval, void *value, void *extra)
{
  (void)comm;
  (void)keyval;
  (void)value;
  (void)extra;
  runtime_stop();
  return MPI_SUCCESS;
}

/* PETSc keeps pointers to its arguments: static storage. */
static char runtime_arg0[] = "frond", runtime_arg1[] = "-no_signal_handler";
static char *runtime_argv[] = {runtime_arg0, runtime_arg1, NULL};
static int runtime_argc = 2;

static void runtime_start(void)
{
  PetscBool up = PETSC_FALSE, gone = PETSC_FALSE;
  PetscInitialized(&up);
  if (up) return; /* the host's PETSc: used, never finalized here */
  PetscFinalized(&gone);
  if (gone) {
    runtime_was_finalized = 1;
    return;
  }
  int mpi_up = 0;
  MPI_Initialized(&mpi_up);
  /* PETSc's start-up is collective over PETSC_COMM_WORLD; frond's fits may
   * run on a sub-communicator of the host's, so PETSc's world is this
   * process alone and every factorization names its own communicator.
   * PETSC_COMM_WORLD may only be set once MPI runs: start MPI first. */
  if (!mpi_up) {
    if (MPI_Init(NULL, NULL) != MPI_SUCCESS) {
      runtime_error = PETSC_ERR_LIB;
      return;
    }
    runtime_mpi_ours = 1;
  }
  PETSC_COMM_WORLD = MPI_COMM_SELF;
  char **argv = runtime_argv;
  /* PetscInitialize reads PETSC_OPTIONS itself; the argument turns the signal handler off */
  PetscErrorCode ierr = PetscInitialize(&runtime_argc, &argv, NULL, NULL);
  if (ierr) {
    runtime_error = ierr;
    return;
  }
  runtime_ours = 1;
  if (mpi_up) { /* the host's MPI: stop PETSc when the host finalizes MPI */
    int key;
    if (MPI_Comm_create_keyval(MPI_COMM_NULL_COPY_FN, self_delete, &key, NULL) == MPI_SUCCESS) {
      MPI_Comm_set_attr(MPI_COMM_SELF, key, NULL);
      MPI_Comm_free_keyval(&key);
    }
  }
  atexit(runtime_stop);
}

frond_status frond__petsc_runtime(frond_error *err)
{
  pthread_once(&runtime_once, runtime_start);
  if (runtime_error)
    return frond__fail(err, FROND_ERR_UNSUPPORTED, "petsc: PetscInitialize failed (PETSc error %d)",
                       (int)runtime_error);
  PetscBool up = PETSC_FALSE;
  PetscInitialized(&up);
  if (runtime_was_finalized || !up)
    return frond__fail(err, FROND_ERR_STATE,
                       "petsc: PETSc has been finalized in this process and cannot start again");
  return FROND_OK;
}

/* The default communicator: the host's PETSC_COMM_WORLD when the host
 * started PETSc, else MPI_COMM_WORLD (frond's PETSc world is one process). */
MPI_Comm frond__petsc_base_comm(const frond_solver_options *o)
{
  if (o && o->comm_set) return MPI_Comm_f2c(o->comm_f);
  return runtime_ours ? MPI_COMM_WORLD : PETSC_COMM_WORLD;
}

/* ---- errors ---------------------------------------------------------------------------- */

frond_status frond__petsc_fail(frond_error *e, PetscErrorCode ierr, const char *what)
{
  const char *text = NULL;
  char *specific = NULL;
  PetscErrorMessage(ierr, &text, &specific);
  char msg[400];
  snprintf(msg, sizeof msg, "%s", specific && *specific ? specific : "error");
  for (size_t len = strlen(msg); len > 0 && (msg[len - 1] == '\n' || msg[len - 1] == ' ');)
    msg[--len] = '\0';
  frond_status code = FROND_ERR_INVALID;
  switch (ierr) {
  case PETSC_ERR_MEM: code = FROND_ERR_NOMEM; break;
  case PETSC_ERR_MAT_LU_ZRPVT:
  case PETSC_ERR_MAT_CH_ZRPVT: code = FROND_ERR_SINGULAR; break;
  case PETSC_ERR_ARG_UNKNOWN_TYPE: code = FROND_ERR_UNKNOWN_NAME; break;
  default: break;
  }
  return frond__fail(e, code, "petsc: %s: %s (%s)", what, msg, text ? text : "PETSc error");
}

frond_status frond__petsc_mpi_fail(frond_error *e, int rc, const char *what)
{
  char text[MPI_MAX_ERROR_STRING] = "";
  int len = 0;
  if (MPI_Error_string(rc, text, &len) != MPI_SUCCESS) snprintf(text, sizeof text, "code %d", rc);
  return frond__fail(e, FROND_ERR_INVALID, "petsc: %s: MPI error: %s", what, text);
}

/* Collective: the first (lowest) rank's error, with its message, on every
 * rank; a status >= 0 when no rank failed. */
frond_status frond__petsc_agree(MPI_Comm comm, frond_status st, frond_error *e)
{
  int size = 1;
  MPI_Comm_size(comm, &size);
  if (size == 1) return st;
  struct {
    int st, rank;
  } in, out;
  MPI_Comm_rank(comm, &in.rank);
  in.st = st < 0 ? (int)st : 0;
  int rc = MPI_Allreduce(&in, &out, 1, MPI_2INT, MPI_MINLOC, comm);
  if (rc != MPI_SUCCESS) return frond__petsc_mpi_fail(e, rc, "agreeing on a status");
  if (out.st >= 0) return st;
  rc = MPI_Bcast(e->message, FROND_MESSAGE_MAX, MPI_CHAR, out.rank, comm);
  if (rc != MPI_SUCCESS) return frond__petsc_mpi_fail(e, rc, "sharing an error");
  e->message[FROND_MESSAGE_MAX - 1] = '\0';
  e->code = (frond_status)out.st;
  /* name the rank when not every rank failed */
  int worst = in.st, best = 0;
  if ((rc = MPI_Allreduce(&worst, &best, 1, MPI_INT, MPI_MAX, comm)) != MPI_SUCCESS)
    return frond__petsc_mpi_fail(e, rc, "agreeing on a status");
  size_t len = strlen(e->message);
  if (best >= 0 && len + 16 < FROND_MESSAGE_MAX)
    snprintf(e->message + len, FROND_MESSAGE_MAX - len, " [rank %d]", out.rank);
  return (frond_status)out.st;
}
