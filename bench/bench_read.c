/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* bench_read: the point-file reader against the disk (page-cache) throughput.
 *
 *   make -C _build bench/bench_read && _build/bench/bench_read [-n LINES] [-r REPEATS] [FILE]
 *                                          (default: 10^7 lines, 3 repeats,
 *                                           FILE $TMPDIR/frond-bench-read.txt)
 *
 * When FILE does not exist it is written first: LINES rows "x y f", x and y uniform in [0, 1)
 * and f = sin(7x) cos(5y), each in the shortest form that reads back exactly (16-17
 * significant digits, as frond writes them), so that no two sites coincide.  Then, each the
 * best (minimum) of REPEATS runs with the file in the page cache:
 *
 *   read2   read(2) of the whole file into a 1 MiB buffer: what the disk or cache delivers
 *   wc      `wc -l FILE`, a line splitter with no number parsing
 *   frond   frond_points_read(FILE, FROND_READ_XYF): parsing, the duplicate check, the point set
 *   npy     the same points from FILE.npy (written first when absent: the n x 3 array in
 *           NumPy's format), through the .npy reader (lib/core/npy.c)
 *
 * each as one line of key=value pairs: seconds, MB/s (10^6 bytes of text per second),
 * ns_per_line, and for frond the peak memory (VmHWM of a child process that only reads, in
 * MiB) beside the point set's own size (24 bytes a point).  Each run is a child process, so
 * that one run's heap does not inflate the next one's peak.  Machines are shared and noisy;
 * nothing here is an assertion. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <frond.h>

#include "core/npy.h" /* libfrond's private .npy module, from the same build */

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Peak resident memory of this process in kB, from /proc/self/status (0 if unknown). */
static long vm_hwm_kb(void)
{
  FILE *f = fopen("/proc/self/status", "r");
  char line[256];
  long kb = 0;
  if (!f) return 0;
  while (fgets(line, sizeof line, f))
    if (strncmp(line, "VmHWM:", 6) == 0) kb = atol(line + 6);
  fclose(f);
  return kb;
}

static uint64_t rng_state = 0x9e3779b97f4a7c15u;
static double uniform(void) /* splitmix64, 53 bits */
{
  uint64_t z = (rng_state += 0x9e3779b97f4a7c15u);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
  z ^= z >> 31;
  return (double)(z >> 11) * 0x1.0p-53;
}

static int generate(const char *path, long lines)
{
  char tmp[4200];
  if (snprintf(tmp, sizeof tmp, "%s.part", path) >= (int)sizeof tmp) return -1;
  FILE *f = fopen(tmp, "w");
  if (!f) return -1;
  static char buf[1 << 20];
  setvbuf(f, buf, _IOFBF, sizeof buf);
  char line[3 * FROND_DOUBLE_CHARS + 4];
  for (long i = 0; i < lines; i++) {
    double x = uniform(), y = uniform(), v = sin(7 * x) * cos(5 * y);
    size_t k = frond_format_double(line, x);
    line[k++] = ' ';
    k += frond_format_double(line + k, y);
    line[k++] = ' ';
    k += frond_format_double(line + k, v);
    line[k++] = '\n';
    fwrite(line, 1, k, f);
  }
  if (fclose(f) != 0 || rename(tmp, path) != 0) return -1;
  return 0;
}

/* One measurement in a child: *seconds, the child's VmHWM in kB; -1 on failure. */
typedef int (*job_fn)(const char *path, double *seconds);

static int run_child(job_fn job, const char *path, double *seconds, long *hwm_kb)
{
  int fd[2];
  if (pipe(fd) != 0) return -1;
  pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    close(fd[0]);
    double s = 0;
    int rc = job(path, &s);
    double msg[2] = {rc == 0 ? s : -1, (double)vm_hwm_kb()};
    if (write(fd[1], msg, sizeof msg) != (ssize_t)sizeof msg) _exit(1);
    _exit(rc == 0 ? 0 : 1);
  }
  close(fd[1]);
  double msg[2] = {-1, 0};
  ssize_t got = read(fd[0], msg, sizeof msg);
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (got != (ssize_t)sizeof msg || msg[0] < 0 || !WIFEXITED(status) || WEXITSTATUS(status))
    return -1;
  *seconds = msg[0];
  *hwm_kb = (long)msg[1];
  return 0;
}

static int job_read2(const char *path, double *seconds)
{
  static char buf[1 << 20];
  double t0 = now();
  int fd = open(path, O_RDONLY);
  if (fd < 0) return -1;
  ssize_t got;
  unsigned long sum = 0;
  while ((got = read(fd, buf, sizeof buf)) > 0) sum += (unsigned char)buf[got - 1];
  close(fd);
  *seconds = now() - t0;
  return got < 0 || sum == 1 ? -1 : 0; /* sum: keep the loop */
}

static int job_wc(const char *path, double *seconds)
{
  char cmd[4200];
  snprintf(cmd, sizeof cmd, "wc -l '%s' > /dev/null", path);
  double t0 = now();
  int rc = system(cmd);
  *seconds = now() - t0;
  return rc == 0 ? 0 : -1;
}

static int job_nothing(const char *path, double *seconds)
{
  (void)path;
  *seconds = 0;
  return 0;
}

static int job_frond(const char *path, double *seconds)
{
  frond_points *p = NULL;
  frond_error err;
  double t0 = now();
  frond_status st = frond_points_read(&p, path, FROND_READ_XYF, 0, &err);
  *seconds = now() - t0;
  if (st < 0) {
    fprintf(stderr, "bench_read: %s\n", err.message);
    return -1;
  }
  frond_points_destroy(&p);
  return 0;
}

static char npy_path[4300];

static int job_npy(const char *path, double *seconds)
{
  (void)path;
  frond_points *p = NULL;
  frond_error err;
  double t0 = now();
  FILE *f = fopen(npy_path, "rb");
  frond_status st = f ? frond__npy_read_points(&p, f, npy_path, FROND_READ_XYF, 0, &err) : -1;
  if (f) fclose(f);
  *seconds = now() - t0;
  if (st < 0) {
    fprintf(stderr, "bench_read: %s\n", f ? err.message : npy_path);
    return -1;
  }
  frond_points_destroy(&p);
  return 0;
}

/* FILE.npy from the points of FILE. */
static int write_npy(const char *path)
{
  frond_points *p = NULL;
  frond_error err;
  if (frond_points_read(&p, path, FROND_READ_XYF, 0, &err) < 0) return -1;
  frond_index n = frond_points_count(p);
  const double *xy = frond_points_xy(p), *v = frond_points_values(p);
  char tmp[4400];
  snprintf(tmp, sizeof tmp, "%s.part", npy_path);
  FILE *f = fopen(tmp, "wb");
  int rc = f && frond__npy_write_header(f, tmp, n, 3, &err) == FROND_OK ? 0 : -1;
  for (frond_index i = 0; rc == 0 && i < n; i++) {
    double row[3] = {xy[2 * i], xy[2 * i + 1], v[i]};
    if (frond__npy_write_rows(f, tmp, 1, 3, row, &err) != FROND_OK) rc = -1;
  }
  if (f && fclose(f) != 0) rc = -1;
  if (rc == 0 && rename(tmp, npy_path) != 0) rc = -1;
  frond_points_destroy(&p);
  return rc;
}

int main(int argc, char **argv)
{
  long lines = 10000000;
  int repeats = 3;
  const char *path = NULL;
  for (int a = 1; a < argc; a++) {
    if (!strcmp(argv[a], "-n") && a + 1 < argc) lines = atol(argv[++a]);
    else if (!strcmp(argv[a], "-r") && a + 1 < argc) repeats = atoi(argv[++a]);
    else path = argv[a];
  }
  if (repeats < 1) repeats = 1;
  char defpath[4096];
  if (!path) {
    const char *dir = getenv("TMPDIR");
    snprintf(defpath, sizeof defpath, "%s/frond-bench-read.txt", dir && *dir ? dir : "/tmp");
    path = defpath;
  }
  struct stat sb;
  if (stat(path, &sb) != 0) {
    double t0 = now();
    if (generate(path, lines) != 0 || stat(path, &sb) != 0) {
      fprintf(stderr, "bench_read: cannot write %s: %s\n", path, strerror(errno));
      return 1;
    }
    printf("generated file=%s lines=%ld bytes=%lld seconds=%.3f\n", path, lines,
           (long long)sb.st_size, now() - t0);
  }
  double bytes = (double)sb.st_size;
  snprintf(npy_path, sizeof npy_path, "%s.npy", path);
  struct stat nb;
  if (stat(npy_path, &nb) != 0 && write_npy(path) != 0) {
    fprintf(stderr, "bench_read: cannot write %s\n", npy_path);
    return 1;
  }
  double npy_bytes = stat(npy_path, &nb) == 0 ? (double)nb.st_size : 0;

  /* the line count, and the file into the page cache */
  double warm;
  long base_kb = 0, kb;
  if (run_child(job_read2, path, &warm, &kb) != 0) return 1;
  run_child(job_nothing, path, &warm, &base_kb);
  FILE *f = fopen(path, "rb");
  long nlines = 0;
  if (f) {
    static char buf[1 << 20];
    size_t got;
    while ((got = fread(buf, 1, sizeof buf, f)) > 0)
      for (char *p = buf; (p = memchr(p, '\n', (size_t)(buf + got - p))); p++) nlines++;
    fclose(f);
  }

  const char *names[4] = {"read2", "wc", "frond", "npy"};
  job_fn jobs[4] = {job_read2, job_wc, job_frond, job_npy};
  for (int j = 0; j < 4; j++) {
    double best = INFINITY;
    long peak = 0;
    for (int r = 0; r < repeats; r++) {
      double s;
      if (run_child(jobs[j], path, &s, &kb) != 0) {
        fprintf(stderr, "bench_read: %s failed\n", names[j]);
        return 1;
      }
      if (s < best) best = s;
      if (kb > peak) peak = kb;
    }
    double b = jobs[j] == job_npy ? npy_bytes : bytes;
    printf("%-6s lines=%ld MB=%.1f seconds=%.3f MBps=%.0f ns_per_line=%.1f", names[j], nlines,
           b / 1e6, best, b / 1e6 / best, 1e9 * best / (double)(nlines ? nlines : 1));
    if (jobs[j] == job_frond || jobs[j] == job_npy)
      printf(" peak_MiB=%.1f baseline_MiB=%.1f points_MiB=%.1f", peak / 1024.0, base_kb / 1024.0,
             24.0 * (double)nlines / (1024.0 * 1024.0));
    printf("\n");
    fflush(stdout);
  }
  return 0;
}
