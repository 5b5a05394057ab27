/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Meshing in a child process: libfrond starts its Gmsh helper, frond-qmesh,
 * for each mesh and talks to it over a socket pair (lib/mesh/qmesh_wire.h).
 *
 * Gmsh's C API is a process-wide singleton, and initializing it changes the
 * environment, LC_NUMERIC, the stack limit and the OpenMP thread count of the
 * whole process, under the caller's other threads.  A child keeps all of
 * that to itself, so libfrond holds no lock, no loaded Gmsh and no saved
 * process state, and concurrent meshes run in parallel.  The cost is one
 * process start and Gmsh's loading (about 0.2 s) per mesh.
 *
 * The child is made with posix_spawn (no fork of a threaded process), with
 * a clean signal mask and default signal actions, its standard error on
 * /dev/null (frond prints nothing); every descriptor made here is
 * close-on-exec, so a mesh started by another thread at the same time
 * inherits none of them.  Writes use send(MSG_NOSIGNAL): a helper that dies
 * early is an error here, never a SIGPIPE in the caller's process. */
#define _GNU_SOURCE /* SOCK_CLOEXEC, MSG_NOSIGNAL, F_DUPFD_CLOEXEC */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include "../core/internal.h"
#include "qmesh_impl.h"
#include "qmesh_wire.h"

extern char **environ;

#ifndef FROND_QMESH_INSTALLED
#define FROND_QMESH_INSTALLED ""
#endif
#ifndef FROND_QMESH_BUILT
#define FROND_QMESH_BUILT ""
#endif

const char *frond__qmesh_helper(char *buf, size_t size)
{
  const char *env = getenv("FROND_QMESH");
  const char *cand[3] = {env && env[0] ? env : NULL, FROND_QMESH_INSTALLED, FROND_QMESH_BUILT};
  for (int k = 0; k < 3; k++) {
    if (!cand[k] || !cand[k][0]) continue;
    if (access(cand[k], X_OK) == 0 && (size_t)snprintf(buf, size, "%s", cand[k]) < size)
      return buf;
    if (k == 0) { /* a FROND_QMESH that cannot run is reported, not passed over */
      snprintf(buf, size, "FROND_QMESH=%s is not an executable file", cand[k]);
      return NULL;
    }
  }
  if (!FROND_QMESH_INSTALLED[0])
    snprintf(buf, size, "frond was built without Gmsh (install libgmsh-dev and reconfigure)");
  else
    snprintf(buf, size, "the Gmsh helper %s is missing (frond's installation is incomplete; "
                        "FROND_QMESH names another)", FROND_QMESH_INSTALLED);
  return NULL;
}

void frond__qmesh_raw_free(frond__qmesh_raw *raw)
{
  free(raw->xy);
  free(raw->on_boundary);
  free(raw->vertex_node);
  free(raw->tri);
  memset(raw, 0, sizeof *raw);
}

static int send_all(int fd, const void *buf, size_t size)
{
  const char *p = buf;
  while (size > 0) {
    ssize_t w = send(fd, p, size, MSG_NOSIGNAL);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return -1;
    p += w;
    size -= (size_t)w;
  }
  return 0;
}

static int read_i64(int fd, frond_index *v)
{
  int64_t x;
  if (qmesh_wire_read(fd, &x, sizeof x)) return -1;
  *v = (frond_index)x;
  return 0;
}

/* A descriptor at 3 or above: posix_spawn's dup2 onto 0 or 1 would leave a
 * descriptor that already is 0 or 1 close-on-exec. */
static int above_stdio(int fd)
{
  if (fd > 2) return fd;
  int d = fcntl(fd, F_DUPFD_CLOEXEC, 3);
  close(fd);
  return d;
}

/* Start the helper with its standard input and output on sock. */
static int start(const char *path, int sock, pid_t *pid)
{
  posix_spawn_file_actions_t fa;
  posix_spawnattr_t at;
  int e = posix_spawn_file_actions_init(&fa);
  if (e) return e;
  e = posix_spawnattr_init(&at);
  if (e) {
    posix_spawn_file_actions_destroy(&fa);
    return e;
  }
  sigset_t none, all;
  sigemptyset(&none);
  sigfillset(&all);
  if (!(e = posix_spawn_file_actions_adddup2(&fa, sock, 0)) &&
      !(e = posix_spawn_file_actions_adddup2(&fa, sock, 1)) &&
      !(e = posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0)) &&
      !(e = posix_spawnattr_setsigmask(&at, &none)) &&
      !(e = posix_spawnattr_setsigdefault(&at, &all)) &&
      !(e = posix_spawnattr_setflags(&at, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF))) {
    char *argv[] = {(char *)path, NULL};
    e = posix_spawn(pid, path, &fa, &at, argv, environ);
  }
  posix_spawnattr_destroy(&at);
  posix_spawn_file_actions_destroy(&fa);
  return e;
}

/* How the child ended, for a message when its reply fell short. */
static void ended(pid_t pid, char *buf, size_t size)
{
  int status = 0;
  pid_t r;
  do r = waitpid(pid, &status, 0);
  while (r < 0 && errno == EINTR);
  if (r != pid)
    snprintf(buf, size, "its exit status is unknown");
  else if (WIFSIGNALED(status))
    snprintf(buf, size, "it was killed by signal %d", WTERMSIG(status));
  else if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
    snprintf(buf, size, "it could not start (exit status 127: are Gmsh's libraries installed?)");
  else if (WIFEXITED(status))
    snprintf(buf, size, "it exited with status %d", WEXITSTATUS(status));
  else
    snprintf(buf, size, "it stopped");
}

/* Read a reply into raw; 0, or the helper's failure code (> 0), or -1 when
 * the reply is short or makes no sense. */
static int read_reply(int fd, frond_index nv, frond__qmesh_raw *raw, char *msg, size_t msize)
{
  char magic[QMESH_WIRE_MAGIC_LEN];
  frond_index code, len;
  msg[0] = '\0';
  if (qmesh_wire_read(fd, magic, sizeof magic)) return -1;
  if (memcmp(magic, QMESH_WIRE_REPLY, sizeof magic)) {
    snprintf(msg, msize, "it speaks another protocol (a helper from another build?)");
    return -1;
  }
  if (read_i64(fd, &code)) return -1;
  if (code != QMESH_WIRE_MESH) {
    if (read_i64(fd, &len) || len < 0 || len >= QMESH_WIRE_MAX_MESSAGE || (size_t)len >= msize ||
        qmesh_wire_read(fd, msg, (size_t)len))
      return -1;
    msg[len] = '\0';
    return code == QMESH_WIRE_NOMEM || code == QMESH_WIRE_FAILED ? (int)code : -1;
  }
  if (read_i64(fd, &raw->n) || read_i64(fd, &raw->ntri)) return -1;
  if (raw->n < 3 || raw->n > QMESH_WIRE_MAX_COUNT || raw->ntri < 1 ||
      raw->ntri > 3 * QMESH_WIRE_MAX_COUNT)
    return -1;
  raw->xy = frond__malloc_array(2 * raw->n, sizeof *raw->xy);
  raw->on_boundary = frond__malloc_array(raw->n, 1);
  raw->vertex_node = frond__malloc_array(nv, sizeof *raw->vertex_node);
  raw->tri = frond__malloc_array(3 * raw->ntri, sizeof *raw->tri);
  if (!raw->xy || !raw->on_boundary || !raw->vertex_node || !raw->tri) {
    snprintf(msg, msize, "out of memory for a mesh of %lld nodes", (long long)raw->n);
    return QMESH_WIRE_NOMEM;
  }
  _Static_assert(sizeof(frond_index) == sizeof(int64_t), "frond_index is int64_t");
  if (qmesh_wire_read(fd, raw->xy, 2 * (size_t)raw->n * sizeof *raw->xy) ||
      qmesh_wire_read(fd, raw->on_boundary, (size_t)raw->n) ||
      qmesh_wire_read(fd, raw->vertex_node, (size_t)nv * sizeof *raw->vertex_node) ||
      qmesh_wire_read(fd, raw->tri, 3 * (size_t)raw->ntri * sizeof *raw->tri))
    return -1;
  for (frond_index k = 0; k < nv; k++)
    if (raw->vertex_node[k] < -1 || raw->vertex_node[k] >= raw->n) return -1;
  for (frond_index k = 0; k < 3 * raw->ntri; k++)
    if (raw->tri[k] < 0 || raw->tri[k] >= raw->n) {
      snprintf(msg, msize, "Gmsh triangle %lld has an unknown node", (long long)(k / 3));
      return QMESH_WIRE_FAILED;
    }
  return 0;
}

frond_status frond__qmesh_spawn(frond_index nb, frond_index ng, double h, const double *unit,
                                frond__qmesh_raw *raw, frond_error *err)
{
  char path[4096], msg[QMESH_WIRE_MAX_MESSAGE + 256];
  memset(raw, 0, sizeof *raw);
  if (!frond__qmesh_helper(path, sizeof path))
    return frond__fail(err, FROND_ERR_UNSUPPORTED, "qmesh: %s", path);
  int sv[2];
  if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0)
    return frond__fail(err, FROND_ERR_INVALID, "qmesh: cannot make a socket pair for %s: %s",
                       path, FROND__STRERROR(errno));
  sv[0] = above_stdio(sv[0]);
  sv[1] = above_stdio(sv[1]);
  if (sv[0] < 0 || sv[1] < 0) {
    int e = errno;
    if (sv[0] >= 0) close(sv[0]);
    if (sv[1] >= 0) close(sv[1]);
    return frond__fail(err, FROND_ERR_INVALID, "qmesh: cannot set up the pipe to %s: %s", path,
                       FROND__STRERROR(e));
  }
  pid_t pid;
  int e = start(path, sv[1], &pid);
  close(sv[1]);
  if (e) {
    close(sv[0]);
    return frond__fail(err, FROND_ERR_UNSUPPORTED, "qmesh: cannot run the Gmsh helper %s: %s",
                       path, FROND__STRERROR(e));
  }
  /* the request; a helper that quits early (and says why) cuts it short */
  int64_t counts[2] = {nb, ng};
  if (!send_all(sv[0], QMESH_WIRE_REQUEST, QMESH_WIRE_MAGIC_LEN) &&
      !send_all(sv[0], counts, sizeof counts) && !send_all(sv[0], &h, sizeof h))
    send_all(sv[0], unit, 2 * (size_t)(nb + ng) * sizeof *unit);
  shutdown(sv[0], SHUT_WR);
  int code = read_reply(sv[0], nb + ng, raw, msg, sizeof msg);
  close(sv[0]); /* a helper still writing gets SIGPIPE and ends */
  char how[160];
  ended(pid, how, sizeof how);
  if (code == 0) return FROND_OK;
  frond__qmesh_raw_free(raw);
  if (code == QMESH_WIRE_NOMEM) return frond__fail(err, FROND_ERR_NOMEM, "qmesh: %s", msg);
  if (code == QMESH_WIRE_FAILED) return frond__fail(err, FROND_ERR_INVALID, "qmesh: %s", msg);
  return frond__fail(err, FROND_ERR_INVALID, "qmesh: the Gmsh helper %s sent no mesh: %s", path,
                     msg[0] ? msg : how);
}
