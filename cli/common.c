/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Helpers shared by the frond subcommands. */
#define _GNU_SOURCE /* RTLD_DEFAULT */
#include <errno.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include <sys/stat.h>

#include "cli.h"
/* The .npy format and the batch reader are libfrond's private modules,
 * linked from the same build: the command is their only user outside the
 * library. */
#include "core/npy.h"
#include "core/reader.h"

/* ---- option parsing ------------------------------------------------------ */

void cli_parser_init(cli_parser *p, const char *sub, int argc, char **argv)
{
  p->sub = sub;
  p->argc = argc;
  p->argv = argv;
  p->index = 1;
  p->options_done = 0;
  p->current = NULL;
}

static const cli_option *find_long(const cli_option *opts, const char *name, size_t len)
{
  for (const cli_option *o = opts; o->name; o++)
    if (strlen(o->name) == len && strncmp(o->name, name, len) == 0) return o;
  return NULL;
}

static const cli_option *find_short(const cli_option *opts, char c)
{
  for (const cli_option *o = opts; o->name; o++)
    if (o->short_name && o->short_name == c) return o;
  return NULL;
}

int cli_next(cli_parser *p, const cli_option *opts, const char **value)
{
  *value = NULL;
  if (p->index >= p->argc) return CLI_END;
  const char *arg = p->argv[p->index++];
  p->current = arg;

  if (p->options_done || arg[0] != '-' || arg[1] == '\0') {
    *value = arg;
    return CLI_POSITIONAL;
  }
  if (strcmp(arg, "--") == 0) {
    p->options_done = 1;
    return cli_next(p, opts, value);
  }

  const cli_option *o;
  const char *inline_value = NULL;
  if (arg[1] == '-') {
    const char *name = arg + 2;
    const char *eq = strchr(name, '=');
    size_t len = eq ? (size_t)(eq - name) : strlen(name);
    o = find_long(opts, name, len);
    if (!o) {
      if (eq)
        return cli_usage_error(p->sub, "unknown option '--%.*s'", (int)len, name), CLI_ERROR;
      return cli_usage_error(p->sub, "unknown option '%s'", arg), CLI_ERROR;
    }
    if (eq) inline_value = eq + 1;
  } else {
    /* Short options stand alone ("-v"); bundling would make "-vx" ambiguous
     * with values for no gain at this size. */
    o = arg[2] == '\0' ? find_short(opts, arg[1]) : NULL;
    if (!o) return cli_usage_error(p->sub, "unknown option '%s'", arg), CLI_ERROR;
  }

  if (!o->has_value) {
    if (inline_value)
      return cli_usage_error(p->sub, "option '--%s' takes no value", o->name), CLI_ERROR;
    return o->id;
  }
  if (inline_value) {
    *value = inline_value;
    return o->id;
  }
  if (p->index >= p->argc)
    return cli_usage_error(p->sub, "option '%s' needs a value", arg), CLI_ERROR;
  *value = p->argv[p->index++];
  return o->id;
}

/* ---- diagnostics ----------------------------------------------------------- */

/* Room for a message quoting a file name and a token; longer text is cut. */
#define CLI_LINE_MAX 1024

/* Write "frond SUB: TAG TEXT SUFFIX" as one printable line: a message may
 * quote bytes of a corrupt file or argument, and scripts rely on "one line
 * per error". */
/* A progress line is open on stderr (no newline yet): program state of the
 * command, like the rank below. */
static int progress_open = 0, progress_len = 0;

void cli_progress_end(void)
{
  if (!progress_open) return;
  fputc('\n', stderr);
  fflush(stderr);
  progress_open = 0;
  progress_len = 0;
}

static void emit_text(const char *sub, const char *tag, const char *suffix, char *text)
{
  cli_progress_end(); /* a message never lands inside a progress line */
  for (char *s = text; *s; s++) {
    unsigned char ch = (unsigned char)*s;
    if (ch == '\t' || ch == '\n' || ch == '\r')
      *s = ' ';
    else if (ch < 0x20 || ch == 0x7f)
      *s = '?';
  }
  fflush(stdout); /* keep stdout and stderr in order on a terminal */
  fprintf(stderr, "frond%s%s: %s%s%s\n", sub ? " " : "", sub ? sub : "", tag, text,
          suffix ? suffix : "");
  fflush(stderr);
}

static void format_text(char *buf, size_t size, const char *fmt, va_list ap)
{
  int len = vsnprintf(buf, size, fmt, ap);
  if (len < 0)
    snprintf(buf, size, "(message could not be formatted)");
  else if ((size_t)len >= size)
    memcpy(buf + size - 4, "...", 4);
}

static void emit_line(const char *sub, const char *tag, const char *suffix, const char *fmt,
                      va_list ap)
{
  char buf[CLI_LINE_MAX];
  format_text(buf, sizeof buf, fmt, ap);
  emit_text(sub, tag, suffix, buf);
}

/* Under MPI every rank runs the command on the same input and the library
 * agrees on every error across ranks: rank 0 speaks for all of them (a
 * message that only one rank failed ends in "[rank N]").  Program state of
 * the CLI, not of the library. */
static int mpi_rank = 0, mpi_size = 1;

void cli_set_rank(int rank, int size)
{
  mpi_rank = rank;
  mpi_size = size;
}

int cli_rank(void) { return mpi_rank; }

void cli_error(const char *sub, const char *fmt, ...)
{
  if (mpi_rank != 0) return;
  va_list ap;
  va_start(ap, fmt);
  emit_line(sub, "", NULL, fmt, ap);
  va_end(ap);
}

void cli_note(const char *sub, const char *fmt, ...)
{
  if (mpi_rank != 0) return;
  va_list ap;
  va_start(ap, fmt);
  emit_line(sub, "", NULL, fmt, ap);
  va_end(ap);
}

void cli_warning(const char *sub, const char *fmt, ...)
{
  if (mpi_rank != 0) return;
  char buf[CLI_LINE_MAX];
  va_list ap;
  va_start(ap, fmt);
  format_text(buf, sizeof buf, fmt, ap);
  va_end(ap);
  /* Library warnings quote frond_strerror(), which says "warning: " itself;
   * once per line is enough. */
  static const char word[] = "warning: ";
  char *hit;
  const size_t wlen = sizeof word - 1;
  while ((hit = strstr(buf, word)) != NULL) memmove(hit, hit + wlen, strlen(hit + wlen) + 1);
  emit_text(sub, "warning: ", NULL, buf);
}

void cli_progress(const char *sub, const char *fmt, ...)
{
  if (mpi_rank != 0) return;
  char buf[256];
  va_list ap;
  va_start(ap, fmt);
  format_text(buf, sizeof buf, fmt, ap);
  va_end(ap);
  int len = fprintf(stderr, "\rfrond %s: %s", sub, buf);
  /* blanks over the rest of a longer line before */
  if (len > 0 && len < progress_len) fprintf(stderr, "%*s", progress_len - len, "");
  fflush(stderr);
  if (len > progress_len) progress_len = len;
  progress_open = 1;
}

int cli_usage_error(const char *sub, const char *fmt, ...)
{
  char suffix[64];
  snprintf(suffix, sizeof suffix, " (try frond%s%s --help)", sub ? " " : "", sub ? sub : "");
  va_list ap;
  va_start(ap, fmt);
  emit_line(sub, "", suffix, fmt, ap);
  va_end(ap);
  return CLI_EXIT_USAGE;
}

int cli_bad_value(const char *sub, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  emit_line(sub, "", NULL, fmt, ap);
  va_end(ap);
  return CLI_EXIT_USAGE;
}

const char *cli_message(const frond_error *err, frond_status st)
{
  if (err && err->message[0]) return err->message;
  return frond_strerror(st);
}

/* ---- values ---------------------------------------------------------------- */

static int is_blank(char c)
{
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

int cli_parse_double(const char *text, double *out)
{
  char *end;
  if (!text || !*text || is_blank(text[0])) return -1;
  errno = 0;
  double v = strtod(text, &end);
  /* ERANGE on underflow still gives a usable tiny number; overflow gives
   * HUGE_VAL, which the finiteness test rejects. */
  if (*end != '\0' || !isfinite(v)) return -1;
  *out = v;
  return 0;
}

int cli_parse_int(const char *text, int *out)
{
  char *end;
  if (!text || !*text || is_blank(text[0])) return -1;
  errno = 0;
  long v = strtol(text, &end, 10);
  if (*end != '\0' || errno == ERANGE || v < INT_MIN || v > INT_MAX) return -1;
  *out = (int)v;
  return 0;
}

void cli_list_append(char *buf, size_t size, const char *s)
{
  size_t used = strlen(buf);
  if (used + 1 >= size) return;
  snprintf(buf + used, size - used, "%s%s", used ? ", " : "", s);
}

int cli_find_kernel(const char *sub, const char *name, const frond_kernel **out)
{
  *out = frond_kernel_by_name(name);
  if (*out) return CLI_EXIT_OK;
  char names[512] = "";
  for (int i = 0; frond_kernel_at(i); i++)
    cli_list_append(names, sizeof names, frond_kernel_at(i)->name);
  return cli_bad_value(sub, "unknown kernel '%s' (valid: %s)", name, names);
}

int cli_find_solver(const char *sub, const char *name, const frond_solver **out)
{
  *out = frond_solver_by_name(name);
  if (*out) return CLI_EXIT_OK;
  if (frond_solver_unavailable(name)) {
    cli_error(sub, "%s", frond_solver_unavailable(name));
    return CLI_EXIT_FAIL;
  }
  char names[512] = "";
  for (int i = 0; frond_solver_at(i); i++)
    cli_list_append(names, sizeof names, frond_solver_at(i)->name);
  return cli_bad_value(sub, "unknown solver '%s' (built in: %s)", name, names);
}

/* Text that reads as an attempt at a number ("-1", ".5", "nan", "1e999"), so
 * that a bad number is reported as such rather than as an unknown name. */
static int looks_numeric(const char *text)
{
  const char *s = text;
  if (*s == '+' || *s == '-') s++;
  if ((*s >= '0' && *s <= '9') || *s == '.') return 1;
  char *end;
  (void)strtod(text, &end);
  return end != text && *end == '\0'; /* nan, inf, infinity */
}

int cli_check_shape_value(const char *sub, const char *text, int *is_number, double *c)
{
  *is_number = looks_numeric(text);
  if (!*is_number) return CLI_EXIT_OK;
  double v;
  if (cli_parse_double(text, &v) != 0)
    return cli_bad_value(sub, "--shape: c must be a finite number, got '%s'", text);
  if (!(v > 0)) return cli_bad_value(sub, "--shape: c must be positive, got %s", text);
  if (v < DBL_MIN)
    return cli_bad_value(sub, "--shape: c = %s is below the smallest normal double (%g)", text,
                         DBL_MIN);
  *c = v;
  return CLI_EXIT_OK;
}

int cli_check_tsvd_tol(const char *sub, const char *text, double *t)
{
  if (cli_parse_double(text, t) != 0 || !(*t > 0) || *t >= 1)
    return cli_bad_value(sub, "--tsvd-tol must be a number in (0, 1), got '%s'", text);
  return CLI_EXIT_OK;
}

/* ---- input and output ------------------------------------------------------- */

/* A reader's failure as one line, which names the file. */
static int read_failed(const char *sub, const char *name, const frond_error *err, frond_status st)
{
  const char *msg = cli_message(err, st);
  /* The reader names the file in its messages; make sure of it, since the
   * user may have given two. */
  if (strstr(msg, name))
    cli_error(sub, "%s", msg);
  else
    cli_error(sub, "%s: %s", name, msg);
  return CLI_EXIT_FAIL;
}

int cli_is_npy(const char *path)
{
  size_t n = path ? strlen(path) : 0;
  return n > 4 && strcmp(path + n - 4, ".npy") == 0;
}

/* path opened for reading, or NULL with the reader's message in err. */
static FILE *open_input(const char *path, frond_error *err)
{
  FILE *f = fopen(path, "rb");
  if (!f) {
    int e = errno;
    snprintf(err->message, sizeof err->message, "%s: cannot open: %s", path,
             e ? strerror(e) : "unknown error");
    err->code = FROND_ERR_IO;
  }
  return f;
}

static int read_npy_points(const char *sub, frond_points **out, const char *path,
                           frond_read_mode mode, unsigned flags)
{
  frond_error err;
  frond_error_clear(&err);
  *out = NULL;
  FILE *f = open_input(path, &err);
  frond_status st = f ? frond__npy_read_points(out, f, path, mode, flags, &err) : FROND_ERR_IO;
  if (f) fclose(f);
  if (st < 0) return read_failed(sub, path, &err, st);
  return CLI_EXIT_OK;
}

int cli_read_npy_sites(const char *sub, frond_points **out, const char *path, unsigned flags)
{
  return read_npy_points(sub, out, path, FROND__NPY_SITES, flags);
}

int cli_read_points(const char *sub, frond_points **out, const char *path, frond_read_mode mode,
                    unsigned flags)
{
  frond_error err;
  frond_error_clear(&err);
  frond_status st;
  const char *name = path;
  if (strcmp(path, "-") == 0) {
    name = "<stdin>";
    st = frond_points_read_stream(out, stdin, name, mode, flags, &err);
  } else if (cli_is_npy(path)) {
    return read_npy_points(sub, out, path, mode, flags);
  } else {
    st = frond_points_read(out, path, mode, flags, &err);
  }
  if (st >= 0) {
    if (st > 0) cli_warning(sub, "%s", cli_message(&err, st));
    return CLI_EXIT_OK;
  }
  return read_failed(sub, name, &err, st);
}

struct cli_rows {
  const char *sub, *name;
  FILE *f; /* NULL: standard input */
  frond__text_rows *text;
  frond__npy_in *npy;
  long long size; /* a regular file's bytes, else 0 */
  long long npy_rows_done;
};

int cli_rows_open(const char *sub, cli_rows **out, const char *path, frond_read_mode mode)
{
  *out = NULL;
  cli_rows *r = calloc(1, sizeof *r);
  if (!r) {
    cli_error(sub, "out of memory");
    return CLI_EXIT_FAIL;
  }
  r->sub = sub;
  int is_stdin = strcmp(path, "-") == 0;
  r->name = is_stdin ? "<stdin>" : path;
  frond_error err;
  frond_error_clear(&err);
  FILE *f = is_stdin ? stdin : open_input(path, &err);
  frond_status st = FROND_ERR_IO;
  if (f) {
    r->f = is_stdin ? NULL : f;
    struct stat sb;
    if (fstat(fileno(f), &sb) == 0 && S_ISREG(sb.st_mode)) r->size = (long long)sb.st_size;
    st = !is_stdin && cli_is_npy(path) ? frond__npy_open(&r->npy, f, r->name, mode, &err)
                                       : frond__text_rows_open(&r->text, f, r->name, mode, &err);
  }
  if (st < 0) {
    read_failed(sub, r->name, &err, st);
    cli_rows_close(&r);
    return CLI_EXIT_FAIL;
  }
  *out = r;
  return CLI_EXIT_OK;
}

int cli_rows_next(cli_rows *r, frond_index max, double *rows, frond_index *got)
{
  frond_error err;
  frond_error_clear(&err);
  frond_status st = r->npy ? frond__npy_next(r->npy, max, rows, got, &err)
                           : frond__text_rows_next(r->text, max, rows, got, &err);
  if (st < 0) return read_failed(r->sub, r->name, &err, st);
  r->npy_rows_done += *got;
  return CLI_EXIT_OK;
}

frond_index cli_rows_total(const cli_rows *r) { return r->npy ? frond__npy_rows(r->npy) : -1; }

double cli_rows_fraction(const cli_rows *r)
{
  if (r->npy) {
    frond_index n = frond__npy_rows(r->npy);
    return n > 0 ? (double)r->npy_rows_done / (double)n : -1;
  }
  if (r->size <= 0) return -1;
  double f = (double)frond__text_rows_offset(r->text) / (double)r->size;
  return f < 1 ? f : 1;
}

const char *cli_rows_name(const cli_rows *r) { return r->name; }

void cli_rows_close(cli_rows **r)
{
  if (!r || !*r) return;
  frond__text_rows_close(&(*r)->text);
  frond__npy_close(&(*r)->npy);
  if ((*r)->f) fclose((*r)->f);
  free(*r);
  *r = NULL;
}

struct cli_out {
  const char *sub, *path, *name;
  FILE *f;
  int npy, cols;
  frond_index rows;
  char tmp[4200];
};

int cli_out_open(const char *sub, cli_out **out, const char *path, int cols)
{
  *out = NULL;
  cli_out *o = calloc(1, sizeof *o);
  if (!o) {
    cli_error(sub, "out of memory");
    return CLI_EXIT_FAIL;
  }
  o->sub = sub;
  o->cols = cols;
  if (!path || strcmp(path, "-") == 0) {
    o->f = stdout; /* main flushes it and reports a write error */
    o->name = "standard output";
    *out = o;
    return CLI_EXIT_OK;
  }
  o->path = o->name = path;
  o->npy = cli_is_npy(path);
  o->f = cli_open_atomic(sub, path, o->tmp, sizeof o->tmp);
  if (!o->f) {
    free(o);
    return CLI_EXIT_FAIL;
  }
  setvbuf(o->f, NULL, _IOFBF, 1 << 20);
  frond_error err;
  frond_error_clear(&err);
  /* the row count comes at the end (cli_out_close) */
  if (o->npy && frond__npy_write_header(o->f, path, 0, cols, &err) < 0) {
    cli_error(sub, "%s", cli_message(&err, err.code));
    cli_out_close(&o, 0);
    return CLI_EXIT_FAIL;
  }
  *out = o;
  return CLI_EXIT_OK;
}

int cli_out_rows(cli_out *o, frond_index m, const double *rows)
{
  if (o->npy) {
    frond_error err;
    frond_error_clear(&err);
    if (frond__npy_write_rows(o->f, o->name, m, o->cols, rows, &err) < 0) {
      cli_error(o->sub, "%s", cli_message(&err, err.code));
      return CLI_EXIT_FAIL;
    }
  } else {
    for (frond_index i = 0; i < m; i++) cli_put_row(o->f, o->cols, rows + (size_t)i * (size_t)o->cols);
  }
  o->rows += m;
  if (o->f == stdout) return ferror(stdout) ? CLI_EXIT_FAIL : CLI_EXIT_OK; /* main reports it */
  if (ferror(o->f)) {
    cli_error(o->sub, "write error on %s: %s", o->name, errno ? strerror(errno) : "unknown error");
    return CLI_EXIT_FAIL;
  }
  return CLI_EXIT_OK;
}

int cli_out_close(cli_out **po, int ok)
{
  if (!po || !*po) return CLI_EXIT_OK;
  cli_out *o = *po;
  *po = NULL;
  int rc = CLI_EXIT_OK;
  if (o->f != stdout) {
    if (ok && o->npy) {
      frond_error err;
      frond_error_clear(&err);
      if (frond__npy_set_rows(o->f, o->name, o->rows, o->cols, &err) < 0) {
        cli_error(o->sub, "%s", cli_message(&err, err.code));
        ok = 0;
        rc = CLI_EXIT_FAIL;
      }
    }
    if (ok) {
      rc = cli_close_atomic(o->sub, o->f, o->tmp, o->path);
    } else {
      fclose(o->f);
      remove(o->tmp);
      if (rc == CLI_EXIT_OK) rc = CLI_EXIT_FAIL;
    }
  }
  free(o);
  return rc;
}

void cli_buffer_stdout(void)
{
  static char buffer[1 << 20]; /* process-wide on purpose: stdout is */
  setvbuf(stdout, buffer, _IOFBF, sizeof buffer);
}

void cli_put_double(FILE *f, double v)
{
  char s[FROND_DOUBLE_CHARS];
  frond_format_double(s, cli_num(v));
  fputs(s, f);
}

void cli_put_row(FILE *f, int k, const double *v)
{
  char line[8 * FROND_DOUBLE_CHARS];
  size_t len = 0;
  for (int i = 0; i < k; i++) {
    if (len + FROND_DOUBLE_CHARS > sizeof line) fwrite(line, 1, len, f), len = 0;
    len += frond_format_double(line + len, cli_num(v[i]));
    line[len++] = i + 1 < k ? ' ' : '\n';
  }
  fwrite(line, 1, len, f);
}

int cli_close_output(const char *sub, FILE *f, const char *name)
{
  errno = 0;
  int bad = fflush(f) != 0 || ferror(f);
  int saved = errno;
  if (f != stdout && f != stderr) bad = (fclose(f) != 0) || bad;
  if (!bad) return CLI_EXIT_OK;
  if (saved == 0) saved = errno;
  cli_error(sub, "write error on %s: %s", name, saved ? strerror(saved) : "unknown error");
  return CLI_EXIT_FAIL;
}

double cli_seconds(void)
{
  struct timespec ts;
  if (timespec_get(&ts, TIME_UTC) != TIME_UTC) return 0.0;
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void cli_blas_single_thread(int single)
{
  /* Looked up at run time: frond links any LAPACK, not only OpenBLAS. */
  void (*set)(int) = (void (*)(int))dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
  int (*procs)(void) = (int (*)(void))dlsym(RTLD_DEFAULT, "openblas_get_num_procs");
  /* a thread count the user asked for wins */
  if (set && procs && !getenv("OPENBLAS_NUM_THREADS")) set(single ? 1 : procs());
}

int cli_count_columns(FILE *f)
{
  int ch, fields = 0, in_field = 0, in_comment = 0;
  while ((ch = getc(f)) != EOF) {
    if (ch == '\n') {
      if (fields > 0) return fields;
      in_field = in_comment = 0;
      continue;
    }
    if (in_comment) continue;
    if (ch == '#') {
      in_comment = 1;
      in_field = 0;
    } else if (ch == ' ' || ch == '\t' || ch == ',' || ch == '\r') {
      in_field = 0;
    } else if (!in_field) {
      in_field = 1;
      fields++;
    }
  }
  return fields;
}

FILE *cli_spool(FILE *f)
{
  FILE *t = tmpfile();
  if (!t) return NULL;
  char buf[65536];
  size_t got;
  while ((got = fread(buf, 1, sizeof buf, f)) > 0)
    if (fwrite(buf, 1, got, t) != got) {
      fclose(t);
      return NULL;
    }
  if (ferror(f) || fflush(t) != 0) {
    fclose(t);
    return NULL;
  }
  rewind(t);
  return t;
}

double *cli_read_rows(const char *sub, const char *path, int ncols, frond_index *nrows,
                      const char *header_key, double *header_value)
{
  FILE *f = fopen(path, "r");
  if (!f) {
    cli_error(sub, "%s: %s", path, strerror(errno));
    return NULL;
  }
  frond_index cap = 1024, m = 0;
  double *v = malloc((size_t)(cap * ncols) * sizeof *v);
  char line[FROND_READ_LINE_MAX + 2];
  long lineno = 0;
  size_t klen = header_key ? strlen(header_key) : 0;
  while (v && fgets(line, sizeof line, f)) {
    lineno++;
    char *p = line;
    while (*p == ' ' || *p == '\t') p++;
    if (*p == '#') {
      char *q = klen ? strstr(p, header_key) : NULL;
      if (q && q[klen] == '=' && header_value) *header_value = strtod(q + klen + 1, NULL);
      continue;
    }
    if (*p == '\n' || *p == '\r' || !*p) continue;
    if (m == cap) {
      double *t = realloc(v, (size_t)(2 * cap * ncols) * sizeof *v);
      if (!t) {
        free(v);
        v = NULL;
        break;
      }
      v = t, cap *= 2;
    }
    for (int c = 0; c < ncols; c++) {
      char *end;
      while (*p == ' ' || *p == '\t' || *p == ',') p++;
      v[m * ncols + c] = strtod(p, &end);
      if (end == p) {
        cli_error(sub, "%s:%ld: expected %d numbers (nan allowed)", path, lineno, ncols);
        free(v);
        fclose(f);
        return NULL;
      }
      p = end;
    }
    m++;
  }
  fclose(f);
  if (!v) cli_error(sub, "%s: out of memory", path);
  *nrows = m;
  return v;
}

/* dir's resolved path and the last component of path; 0 when the
 * directory does not resolve. */
static int resolve_parent(const char *path, char *dir, size_t size, const char **base)
{
  const char *slash = strrchr(path, '/');
  char parent[4096];
  if (!slash) snprintf(parent, sizeof parent, ".");
  else if (slash == path) snprintf(parent, sizeof parent, "/");
  else snprintf(parent, sizeof parent, "%.*s", (int)(slash - path), path);
  *base = slash ? slash + 1 : path;
  char *r = realpath(parent, NULL);
  if (!r) return 0;
  snprintf(dir, size, "%s", r);
  free(r);
  return 1;
}

int cli_same_file(const char *a, const char *b)
{
  struct stat sa, sb;
  int ha = stat(a, &sa) == 0, hb = stat(b, &sb) == 0;
  if (ha && hb) return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  if (ha != hb) return 0;
  char da[4096], db[4096];
  const char *ba, *bb;
  if (!resolve_parent(a, da, sizeof da, &ba) || !resolve_parent(b, db, sizeof db, &bb)) return 0;
  return strcmp(da, db) == 0 && strcmp(ba, bb) == 0;
}

FILE *cli_open_atomic(const char *sub, const char *path, char *tmp, size_t size)
{
  if (snprintf(tmp, size, "%s.XXXXXX", path) >= (int)size) {
    cli_error(sub, "%s: path too long", path);
    return NULL;
  }
  int fd = mkstemp(tmp);
  if (fd < 0) {
    cli_error(sub, "%s: cannot create a temporary file: %s", path, strerror(errno));
    return NULL;
  }
  fchmod(fd, 0644); /* mkstemp's 0600 would make the output private */
  FILE *f = fdopen(fd, "w");
  if (!f) {
    cli_error(sub, "%s: %s", tmp, strerror(errno));
    close(fd);
    remove(tmp);
  }
  return f;
}

int cli_close_atomic(const char *sub, FILE *f, const char *tmp, const char *path)
{
  if (cli_close_output(sub, f, path) != CLI_EXIT_OK) {
    remove(tmp);
    return CLI_EXIT_FAIL;
  }
  if (rename(tmp, path) != 0) {
    cli_error(sub, "%s: %s", path, strerror(errno));
    remove(tmp);
    return CLI_EXIT_FAIL;
  }
  return CLI_EXIT_OK;
}

int cli_make_dir(const char *sub, const char *dir)
{
  struct stat sb;
  if (stat(dir, &sb) == 0) {
    if (S_ISDIR(sb.st_mode)) return CLI_EXIT_OK;
    cli_error(sub, "%s: exists and is not a directory", dir);
    return CLI_EXIT_FAIL;
  }
  if (mkdir(dir, 0777) != 0) {
    cli_error(sub, "%s: cannot create: %s", dir, strerror(errno));
    return CLI_EXIT_FAIL;
  }
  return CLI_EXIT_OK;
}
