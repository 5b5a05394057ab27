/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Status codes and error records. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

const char *frond_strerror(frond_status code)
{
  switch (code) {
  case FROND_OK: return "success";
  case FROND_ERR_NOMEM: return "out of memory";
  case FROND_ERR_INVALID: return "invalid argument";
  case FROND_ERR_IO: return "input/output error";
  case FROND_ERR_PARSE: return "malformed input";
  case FROND_ERR_DUPLICATE: return "duplicate sites";
  case FROND_ERR_SINGULAR: return "singular system";
  case FROND_ERR_NOT_UNISOLVENT: return "sites not unisolvent for the polynomial part";
  case FROND_ERR_NOT_POSDEF: return "matrix not positive definite";
  case FROND_ERR_UNKNOWN_NAME: return "unknown name";
  case FROND_ERR_LAPACK: return "LAPACK failure";
  case FROND_ERR_STATE: return "call out of order";
  case FROND_ERR_TOO_FEW: return "too few points";
  case FROND_ERR_UNSUPPORTED: return "not supported";
  case FROND_ERR_RANGE: return "problem too large";
  case FROND_WARN_ILL_CONDITIONED: return "ill-conditioned system";
  case FROND_WARN_RANK_DEFICIENT: return "rank-deficient system, truncated";
  case FROND_WARN_NOT_CONVERGED: return "iteration did not converge";
  case FROND_WARN_FAR_FIELD: return "queries too far from the sites, rounding swamps the value";
  }
  return "unknown status code";
}

void frond_error_clear(frond_error *err)
{
  if (!err) return;
  err->code = FROND_OK;
  err->message[0] = '\0';
}

frond_status frond__vfail(frond_error *err, frond_status code, const char *fmt, va_list ap)
{
  if (err) {
    err->code = code;
    vsnprintf(err->message, sizeof err->message, fmt, ap);
  }
  return code;
}

frond_status frond__fail(frond_error *err, frond_status code, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  frond__vfail(err, code, fmt, ap);
  va_end(ap);
  return code;
}

void frond__error_prefix(frond_error *err, const char *prefix)
{
  char tmp[FROND_MESSAGE_MAX];
  if (!err || !prefix) return;
  /* the bound on the copied message keeps the result within one record */
  snprintf(tmp, sizeof tmp, "%s: %.*s", prefix, (int)(sizeof tmp - 3 - strlen(prefix) % sizeof tmp),
           err->message);
  memcpy(err->message, tmp, sizeof tmp);
}

const char *frond_version(void) { return PACKAGE_VERSION; }
