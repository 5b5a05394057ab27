/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* A global RBF fitted across MPI ranks with frond's petsc solver: the way a
 * program that already uses MPI (or PETSc) calls frond.
 *
 * The host owns MPI.  It calls MPI_Init and MPI_Finalize; frond starts
 * PETSc on first use only if the host has not (and then finalizes it inside
 * the host's MPI_Finalize), so a PETSc program calls PetscInitialize and
 * PetscFinalize as usual and frond uses its PETSc, never finalizing it.
 *
 * The host picks the ranks.  frond_solver_options_set_comm (<frond/mpi.h>)
 * gives the solver a communicator; without it the solver works on
 * MPI_COMM_WORLD (or a PETSc host's PETSC_COMM_WORLD).  Every rank of that communicator, and no other, makes
 * the collective calls (fit, evaluation, destroy) with the same arguments:
 * here every rank holds all the sites and values.  Each rank then builds
 * and factors only its own rows of the system, a compact region of sites
 * (frond renumbers them by coordinate bisection), and the Krylov solver
 * (GMRES with additive Schwarz blocks of neighbouring sites) runs across
 * the ranks.  Keep the communicator valid until the fits made with it are
 * destroyed.
 *
 * The second fit below splits MPI_COMM_WORLD with MPI_Comm_split: each
 * group of ranks fits its own data set on its own communicator, at the
 * same time.  (When frond starts PETSc itself, PETSc's world is each
 * process alone, so a first fit on a sub-communicator involves only its
 * ranks; a host that starts PETSc chooses PETSC_COMM_WORLD itself.)
 *
 * Run: mpirun -n 2 examples/mpi_rbf (any rank count; 1 works too).  Built
 * and run by `make check` when frond is built with PETSc; it exits non-zero
 * when an error is above its bound. */
#include <frond.h>
#include <frond/mpi.h>
#include <math.h>
#include <mpi.h>
#include <stdio.h>

enum { N = 2500, GRID = 40 };
#define C 0.05          /* the multiquadric's length scale, fixed: Rippa's leave-one-out
                           choice of c needs a direct solver */
#define BOUND 5e-3      /* the accuracy this example must reach, relative to max |f|
                           (the interpolant's own error is about 1e-3) */

/* The data: a smooth bump on a slope, shifted per data set. */
static double f(double x, double y, double shift)
{
  return exp(-3 * ((x - 0.4 - shift) * (x - 0.4 - shift) + (y - 0.6) * (y - 0.6))) +
         0.5 * sin(3 * x);
}

/* The radical inverse of i in base b: a Halton sequence spreads sites
 * evenly without a random generator, the same on every rank. */
static double halton(int i, int b)
{
  double r = 0, scale = 1.0 / b;
  for (; i > 0; i /= b, scale /= b) r += scale * (i % b);
  return r;
}

/* Fit the data set `shift` on comm (collective: every rank of comm calls
 * it with the same arguments); on success *error is the largest error on a
 * GRID x GRID lattice relative to max |f|, and the solver's report is in
 * *info.  Returns 0, or 1 after printing why (rank 0 of comm). */
static int fit_on(MPI_Comm comm, double shift, double *error, frond_factor_info *info)
{
  int rank;
  MPI_Comm_rank(comm, &rank);
  static double xy[2 * N], val[N], q[2 * GRID * GRID], s[GRID * GRID];
  for (int i = 0; i < N; i++) {
    xy[2 * i] = halton(i + 1, 2);
    xy[2 * i + 1] = halton(i + 1, 3);
    val[i] = f(xy[2 * i], xy[2 * i + 1], shift);
  }

  frond_rbf_settings set;
  frond_rbf_settings_default(&set);
  set.kernel = frond_kernel_mq;
  set.shape = NULL; /* c fixed at set.c */
  set.c = C;
  set.degree = 0;
  set.solver = frond_solver_by_name("petsc"); /* registered when frond is built with PETSc */
  frond_solver_options_set_comm(&set.solver_opts, comm);
  /* Schwarz blocks of about 1000 sites (the default) overlapping by 256
   * sites, not 64: a multiquadric's blocks couple strongly, and the wider
   * overlap cuts GMRES's iterations tenfold */
  set.solver_opts.overlap = 256;

  frond_rbf *rbf = NULL;
  frond_error err;
  frond_status st = frond_rbf_create(&rbf, NULL, &err);
  if (st < 0) {
    if (rank == 0) fprintf(stderr, "mpi_rbf: %s\n", err.message);
    return 1;
  }
  if (!set.solver) {
    st = FROND_ERR_UNSUPPORTED;
    if (rank == 0) fprintf(stderr, "mpi_rbf: this libfrond has no petsc solver\n");
  } else if ((st = frond_rbf_set_settings(rbf, &set)) >= 0) {
    st = frond_rbf_fit(rbf, N, xy, 1, val); /* collective */
  }
  /* a failure on any rank is reported on every rank of comm, with one message */
  if (st < 0 && set.solver && rank == 0)
    fprintf(stderr, "mpi_rbf: %s\n", frond_rbf_last_message(rbf));
  if (st > 0 && rank == 0) fprintf(stderr, "mpi_rbf: warning: %s\n", frond_rbf_last_message(rbf));

  if (st >= 0) {
    for (int i = 0; i < GRID; i++)
      for (int j = 0; j < GRID; j++) {
        q[2 * (i * GRID + j)] = (i + 0.5) / GRID;
        q[2 * (i * GRID + j) + 1] = (j + 0.5) / GRID;
      }
    /* each rank evaluates its share of q; every rank receives all of s */
    st = frond_rbf_eval_distributed(rbf, GRID * GRID, q, s, NULL, NULL);
    if (st < 0 && rank == 0) fprintf(stderr, "mpi_rbf: evaluation: %s\n", frond_strerror(st));
  }
  if (st >= 0) {
    double worst = 0, scale = 0;
    for (int k = 0; k < GRID * GRID; k++) {
      double exact = f(q[2 * k], q[2 * k + 1], shift);
      worst = fmax(worst, fabs(s[k] - exact));
      scale = fmax(scale, fabs(exact));
    }
    *error = worst / scale;
    frond_rbf_factor_info(rbf, info);
  }
  frond_rbf_destroy(&rbf); /* collective too */
  return st < 0;
}

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  int rank, size, failed = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);

  /* 1. one fit across every rank */
  double error = 0;
  frond_factor_info info;
  failed = fit_on(MPI_COMM_WORLD, 0.0, &error, &info);
  if (!failed && rank == 0) {
    printf("mpi_rbf: %d sites on %d rank%s: %s\n", N, size, size == 1 ? "" : "s", info.method);
    printf("mpi_rbf: %d iterations to relative residual %.2e; max error %.2e (bound %.0e)\n",
           info.iterations, info.residual, error, BOUND);
  }
  failed = failed || !(error <= BOUND);

  /* 2. groups of ranks, each fitting its own data set on its own
   * communicator: here ranks of even and odd number */
  int groups = size > 1 ? 2 : 1, group = rank % groups;
  MPI_Comm sub;
  MPI_Comm_split(MPI_COMM_WORLD, group, rank, &sub);
  double sub_error = 0, worst = 0;
  frond_factor_info sub_info;
  int sub_failed = fit_on(sub, 0.1 * group, &sub_error, &sub_info);
  MPI_Comm_free(&sub); /* after the fit made with it is destroyed */
  if (sub_failed) sub_error = INFINITY;
  MPI_Reduce(&sub_error, &worst, 1, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
  if (rank == 0) {
    printf("mpi_rbf: %d group%s of ranks, one data set each: worst max error %.2e\n", groups,
           groups == 1 ? "" : "s", worst);
    failed = failed || !(worst <= BOUND);
  }

  /* every rank exits with the same status */
  int any = 0;
  MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  int gone = 0;
  MPI_Finalized(&gone); /* MPI is the host's: frond never finalizes it */
  if (gone) {
    fprintf(stderr, "mpi_rbf: MPI was finalized behind the host's back\n");
    return 1;
  }
  MPI_Finalize(); /* frond finalizes the PETSc it started here, before MPI goes */
  return any;
}
