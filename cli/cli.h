/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Shared pieces of the frond command: option parsing, strict number parsing,
 * one-line diagnostics, buffered output.  Private to cli/. */
#ifndef FROND_CLI_H
#define FROND_CLI_H

#include <math.h>
#include <stdio.h>

#include "frond.h"

#if defined(__GNUC__)
#define CLI_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define CLI_PRINTF(a, b)
#endif

/* Exit statuses.  Scripts tell a wrong command line (2) from a command that
 * ran and failed on its input or at run time (1). */
enum { CLI_EXIT_OK = 0, CLI_EXIT_FAIL = 1, CLI_EXIT_USAGE = 2 };

/* A subcommand: argv[0] is its name, the rest its arguments. */
typedef int (*cli_command_fn)(int argc, char **argv);

/* ---- option parsing ------------------------------------------------------ */

/* One accepted option.  Tables end with an entry whose name is NULL. */
typedef struct cli_option {
  const char *name; /* long name without the dashes: "kernel" */
  char short_name;  /* 'v' for -v, or 0 */
  int has_value;    /* 1: takes a value ("--k v" or "--k=v"); 0: a flag */
  int id;           /* > 0, returned by cli_next */
} cli_option;

enum {
  CLI_POSITIONAL = 0, /* *value is a positional argument */
  CLI_END = -1,       /* no arguments left */
  CLI_ERROR = -2      /* a usage error, already printed */
};

typedef struct cli_parser {
  const char *sub; /* subcommand name, for messages */
  int argc;
  char **argv;
  int index;           /* next argv entry to look at */
  int options_done;    /* after "--" everything is positional */
  const char *current; /* the option as the user spelled it, for messages */
} cli_parser;

/* Start parsing argv[1..argc-1] (argv[0] is the subcommand's name). */
void cli_parser_init(cli_parser *p, const char *sub, int argc, char **argv);

/* The next option id, CLI_POSITIONAL, CLI_END or CLI_ERROR.  *value gets the
 * option's value (NULL for flags) or the positional argument.  An option that
 * takes a value consumes the next argument whatever it looks like, so that
 * "--shape -1" reaches the range check instead of becoming an unknown option.
 * A lone "-" is positional (standard input). */
int cli_next(cli_parser *p, const cli_option *opts, const char **value);

/* ---- diagnostics ----------------------------------------------------------- */

/* "frond SUB: message" (or "frond: message" when sub is NULL) on stderr, as
 * exactly one line: control characters and newlines in the message (which may
 * quote bytes from a corrupt file) are replaced, and long text is cut. */
void cli_error(const char *sub, const char *fmt, ...) CLI_PRINTF(2, 3);
/* "frond SUB: message" for --verbose notes. */
void cli_note(const char *sub, const char *fmt, ...) CLI_PRINTF(2, 3);
/* "frond SUB: warning: message". */
void cli_warning(const char *sub, const char *fmt, ...) CLI_PRINTF(2, 3);
/* Under MPI: rank 0 writes every message (the library agrees on errors across ranks). */
void cli_set_rank(int rank, int size);
int cli_rank(void);
/* cli_error with " (try frond SUB --help)" appended, for a malformed command
 * line; returns CLI_EXIT_USAGE. */
int cli_usage_error(const char *sub, const char *fmt, ...) CLI_PRINTF(2, 3);
/* cli_error for a well-formed option with a bad value; returns CLI_EXIT_USAGE. */
int cli_bad_value(const char *sub, const char *fmt, ...) CLI_PRINTF(2, 3);

/* The best message for a failed library call: the record's message when it
 * has one, else the status description. */
const char *cli_message(const frond_error *err, frond_status st);

/* ---- values ---------------------------------------------------------------- */

/* Strict conversions: the whole token, no surrounding blanks, finite for
 * doubles, in range for ints.  Return 0 on success, -1 otherwise. */
int cli_parse_double(const char *text, double *out);
int cli_parse_int(const char *text, int *out);

/* Append s to the comma-separated list in buf (size bytes, NUL-terminated),
 * quietly stopping when full: the lists name registry entries for messages. */
void cli_list_append(char *buf, size_t size, const char *s);

/* The kernel named name, or an error line listing the valid names (returns
 * CLI_EXIT_USAGE). */
int cli_find_kernel(const char *sub, const char *name, const frond_kernel **out);
/* The solver named name.  A solver frond knows but was built without gives
 * CLI_EXIT_FAIL (the request is fine, this build cannot do it); an unknown
 * name gives CLI_EXIT_USAGE with the valid names. */
int cli_find_solver(const char *sub, const char *name, const frond_solver **out);
/* Validate a fixed c for --shape: a finite number > 0.  Returns 0, or prints
 * an error and returns CLI_EXIT_USAGE.  *is_number tells a number from a name. */
int cli_check_shape_value(const char *sub, const char *text, int *is_number, double *c);
/* --tsvd-tol: a number in (0, 1), as the solver options take it; CLI_EXIT_OK
 * and *t, or one line of error and CLI_EXIT_USAGE. */
int cli_check_tsvd_tol(const char *sub, const char *text, double *t);

/* ---- input and output ------------------------------------------------------- */

/* Read a point file; "-" is standard input.  Prints the reader's message and
 * returns CLI_EXIT_FAIL on error.  A name ending in ".npy" is read as
 * NumPy's format (2-D float64 '<f8', the columns of a text row). */
int cli_read_points(const char *sub, frond_points **out, const char *path, frond_read_mode mode,
                    unsigned flags);

/* 1 when path names a .npy file (it ends in ".npy"): read and written in
 * NumPy's format.  Standard input and output are text. */
int cli_is_npy(const char *path);

/* Sites from a .npy file, where the columns choose as a text file's first
 * row does for frond shape and frond compare: x y for 2, x y f ... for 3
 * or more (frond_points_nvalues says which).  As cli_read_points. */
int cli_read_npy_sites(const char *sub, frond_points **out, const char *path, unsigned flags);

/* Rows in batches from a text or .npy file ("-": text on standard input),
 * for inputs that need not fit in memory.  mode FROND_READ_XY (queries) or
 * FROND_READ_XYF.  Every function prints its one line of error. */
typedef struct cli_rows cli_rows;
int cli_rows_open(const char *sub, cli_rows **out, const char *path, frond_read_mode mode);
/* The next rows, at most max, into rows (row by row): *got, 0 at the end. */
int cli_rows_next(cli_rows *r, frond_index max, double *rows, frond_index *got);
/* The number of rows when the format says it (.npy), else -1. */
frond_index cli_rows_total(const cli_rows *r);
/* The share of a regular file's bytes read so far (0..1), or -1. */
double cli_rows_fraction(const cli_rows *r);
const char *cli_rows_name(const cli_rows *r);
void cli_rows_close(cli_rows **r);

/* Rows of cols numbers written as text lines (standard output when path
 * is NULL or "-"; each row as cli_put_row) or, for a path ending in ".npy",
 * as a .npy array.  A file is written beside its name and renamed over it
 * by cli_out_close(&o, 1) (cli_open_atomic), so that a failed run leaves
 * no partial file; the .npy header's row count is set at the end, so the
 * count need not be known up front.  Each prints its one line of error. */
typedef struct cli_out cli_out;
int cli_out_open(const char *sub, cli_out **out, const char *path, int cols);
int cli_out_rows(cli_out *o, frond_index m, const double *rows);
/* Finish (ok != 0: the header, the rename) or discard (ok == 0: the
 * temporary file removed); NULL-safe.  CLI_EXIT_OK or CLI_EXIT_FAIL. */
int cli_out_close(cli_out **o, int ok);

/* A progress line on stderr, rewritten in place ("\rfrond SUB: text");
 * cli_progress_end ends it with a newline.  Any other message ends it
 * first.  Callers decide when (a terminal, a long run, no --quiet). */
void cli_progress(const char *sub, const char *fmt, ...) CLI_PRINTF(2, 3);
void cli_progress_end(void);

/* Rows of at least ncols numbers, nan allowed, from one of frond's own output
 * files (points.txt, triangles.txt, a synthetic truth): blanks, tabs or commas
 * between them, '#' lines skipped.  When header_key is not NULL, the number
 * after "KEY=" on a '#' line goes to *header_value.  Returns the malloc'ed
 * rows (ncols each) and *nrows, or NULL after printing one line naming the
 * file and line. */
double *cli_read_rows(const char *sub, const char *path, int ncols, frond_index *nrows,
                      const char *header_key, double *header_value);

/* Fields on the first data row of stream f (0 when it has none), by the
 * reader's rules: blanks, tabs and commas separate, '#' starts a comment.
 * Consumes input: callers rewind or read from a spooled copy. */
int cli_count_columns(FILE *f);

/* A rewound temporary copy of the rest of f, so that a pipe can be read
 * twice; NULL on a read or write error. */
FILE *cli_spool(FILE *f);

/* Give stdout a large buffer: output is many short lines. */
void cli_buffer_stdout(void);

/* Open a fresh temporary file beside path (its name in tmp, size bytes)
 * for writing; NULL after one line of error.  cli_close_atomic closes it,
 * reports a write error, and renames it over path (removing it on error). */
FILE *cli_open_atomic(const char *sub, const char *path, char *tmp, size_t size);
int cli_close_atomic(const char *sub, FILE *f, const char *tmp, const char *path);

/* The output directory dir, made when missing: CLI_EXIT_OK, or one line of error (dir is a
 * file, or cannot be made) and CLI_EXIT_FAIL. */
int cli_make_dir(const char *sub, const char *dir);

/* 1 when paths a and b name the same file: the same device and inode when
 * both exist, else the same resolved directory and file name (so that
 * "s.xyz" and "./s.xyz" are one file before either is written). */
int cli_same_file(const char *a, const char *b);

/* Print v in the shortest form that reads back as the same double (17
 * significant digits at most); every NaN as "nan" whatever its sign bit. */
void cli_put_double(FILE *f, double v);
/* Print k numbers so, separated by spaces, and a newline. */
void cli_put_row(FILE *f, int k, const double *v);
/* v with the sign bit of a NaN cleared, so that "%.15g" prints "nan" and
 * never "-nan". */
static inline double cli_num(double v) { return v != v ? fabs(v) : v; }

/* Flush f and report a write error (full disk, closed pipe) as one line;
 * returns CLI_EXIT_OK or CLI_EXIT_FAIL.  name is used in the message. */
int cli_close_output(const char *sub, FILE *f, const char *name);

/* Ask a threaded OpenBLAS (when that is the BLAS loaded) for one thread
 * (single != 0) or for all cores.  Small dense systems, as in Rippa's search
 * on a few hundred sites or the Clough-Tocher schemes' patches, run several
 * times faster single-threaded: OpenBLAS wakes its whole pool for every small
 * call.  The library leaves this process-wide setting to the application. */
void cli_blas_single_thread(int single);
/* Sites from which a dense global fit uses every core. */
#define CLI_BLAS_THREADS_MIN 1500

/* Seconds on a monotonic-enough wall clock, for --verbose timings. */
double cli_seconds(void);

/* ---- subcommands ---------------------------------------------------------------- */

int cli_cmd_interp(int argc, char **argv);
int cli_cmd_shape(int argc, char **argv);
int cli_cmd_demo(int argc, char **argv);
int cli_cmd_compare(int argc, char **argv);
int cli_cmd_leaf(int argc, char **argv);
int cli_cmd_synth_leaf(int argc, char **argv);
int cli_cmd_droplet(int argc, char **argv);
int cli_cmd_pde(int argc, char **argv);

#endif
