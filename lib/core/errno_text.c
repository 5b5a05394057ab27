/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* A thread-safe strerror: the library reports I/O errors from any thread. */
#include <stdio.h>
#include <string.h>

#include "internal.h"

/* glibc gives the GNU strerror_r (a char *, maybe a static string) under
 * _GNU_SOURCE and the XSI one (an int) otherwise: take either. */
static const char *from_xsi(int r, char *buf) { return r == 0 ? buf : NULL; }
static const char *from_gnu(char *p, char *buf)
{
  (void)buf;
  return p;
}

const char *frond__strerror(int e, char *buf, size_t size)
{
  if (!buf || size == 0) return "unknown error";
  buf[0] = '\0';
  const char *t = _Generic(strerror_r(e, buf, size), int: from_xsi, char *: from_gnu)(
      strerror_r(e, buf, size), buf);
  if (!t || !*t) {
    snprintf(buf, size, "error %d", e);
    t = buf;
  }
  return t;
}
