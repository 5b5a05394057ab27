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
static void emit_text(const char *sub, const char *tag, const char *suffix, char *text)
{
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
  } else {
    st = frond_points_read(out, path, mode, flags, &err);
  }
  if (st >= 0) {
    if (st > 0) cli_warning(sub, "%s", cli_message(&err, st));
    return CLI_EXIT_OK;
  }
  const char *msg = cli_message(&err, st);
  /* The reader names the file in its messages; make sure of it, since the
   * user may have given two. */
  if (strstr(msg, name))
    cli_error(sub, "%s", msg);
  else
    cli_error(sub, "%s: %s", name, msg);
  return CLI_EXIT_FAIL;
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
