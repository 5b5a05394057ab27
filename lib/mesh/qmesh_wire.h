/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The protocol between libfrond and its Gmsh helper, frond-qmesh
 * (lib/mesh/qmesh_helper.c).  Gmsh's API is a process-wide singleton that
 * also changes the environment, LC_NUMERIC, the stack limit and the OpenMP
 * thread count of its process, so libfrond never loads it: each mesh is made
 * by a child process that reads one request on its standard input and writes
 * one reply on its standard output (a socket pair), in native byte order:
 * both ends run on the same machine, from the same build.
 *
 * Request: QMESH_WIRE_REQUEST, then int64 nb, int64 ng, double h, and the 2 (nb + ng)
 *   coordinates (polygon, then guide) in the unit frame libfrond chose.
 * Reply: QMESH_WIRE_REPLY, then int64 code (QMESH_WIRE_MESH, or a failure,
 *   followed by int64 length and that many bytes of message, no NUL), and
 *   for a mesh int64 n, int64 ntri, 2 n doubles (the nodes, unit frame),
 *   n bytes (1: the node lies on the polygon), nb + ng int64 (the node of
 *   each input vertex, -1 if Gmsh lost it) and 3 ntri int64 (triangles'
 *   nodes, 0-based, in Gmsh's orientation). */
#ifndef FROND_QMESH_WIRE_H
#define FROND_QMESH_WIRE_H

#include <errno.h>
#include <stddef.h>
#include <stdint.h>
#include <unistd.h>

/* the version is part of the magics: a helper from another build is refused
 * (and a program that echoes its input is not taken for one) */
#define QMESH_WIRE_REQUEST "frond-qmesh/1 <\n"
#define QMESH_WIRE_REPLY "frond-qmesh/1 >\n"
#define QMESH_WIRE_MAGIC_LEN 16
/* beyond this many input vertices or mesh nodes a message is not believed */
#define QMESH_WIRE_MAX_COUNT 100000000LL
#define QMESH_WIRE_MAX_MESSAGE 4096
/* reply codes */
#define QMESH_WIRE_MESH 0
#define QMESH_WIRE_FAILED 1 /* Gmsh gave up, or the request was malformed */
#define QMESH_WIRE_NOMEM 2

/* Read exactly size bytes; 0 on success, -1 at an early end or an error. */
static inline int qmesh_wire_read(int fd, void *buf, size_t size)
{
  char *p = buf;
  while (size > 0) {
    ssize_t r = read(fd, p, size);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return -1;
    p += r;
    size -= (size_t)r;
  }
  return 0;
}

#endif
