# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
"""frond's status codes as Python exceptions and warnings."""

import warnings

from . import _lib

# lib/frond/core.h
OK = 0
ERR_NOMEM = -1
ERR_INVALID = -2
ERR_IO = -3
ERR_PARSE = -4
ERR_DUPLICATE = -5
ERR_SINGULAR = -6
ERR_NOT_UNISOLVENT = -7
ERR_NOT_POSDEF = -8
ERR_UNKNOWN_NAME = -9
ERR_LAPACK = -10
ERR_STATE = -11
ERR_TOO_FEW = -12
ERR_UNSUPPORTED = -13
ERR_RANGE = -14
WARN_ILL_CONDITIONED = 1
WARN_RANK_DEFICIENT = 2
WARN_NOT_CONVERGED = 3
WARN_FAR_FIELD = 4

STATUS_NAMES = {
    OK: "FROND_OK",
    ERR_NOMEM: "FROND_ERR_NOMEM",
    ERR_INVALID: "FROND_ERR_INVALID",
    ERR_IO: "FROND_ERR_IO",
    ERR_PARSE: "FROND_ERR_PARSE",
    ERR_DUPLICATE: "FROND_ERR_DUPLICATE",
    ERR_SINGULAR: "FROND_ERR_SINGULAR",
    ERR_NOT_UNISOLVENT: "FROND_ERR_NOT_UNISOLVENT",
    ERR_NOT_POSDEF: "FROND_ERR_NOT_POSDEF",
    ERR_UNKNOWN_NAME: "FROND_ERR_UNKNOWN_NAME",
    ERR_LAPACK: "FROND_ERR_LAPACK",
    ERR_STATE: "FROND_ERR_STATE",
    ERR_TOO_FEW: "FROND_ERR_TOO_FEW",
    ERR_UNSUPPORTED: "FROND_ERR_UNSUPPORTED",
    ERR_RANGE: "FROND_ERR_RANGE",
    WARN_ILL_CONDITIONED: "FROND_WARN_ILL_CONDITIONED",
    WARN_RANK_DEFICIENT: "FROND_WARN_RANK_DEFICIENT",
    WARN_NOT_CONVERGED: "FROND_WARN_NOT_CONVERGED",
    WARN_FAR_FIELD: "FROND_WARN_FAR_FIELD",
}


class FrondError(Exception):
    """Base class of the exceptions frond raises for its error statuses.

    Attributes
    ----------
    code : int
        frond's status code (negative), e.g. -2 for ``FROND_ERR_INVALID``.
    status : str
        Its name, e.g. ``"FROND_ERR_INVALID"``.
    message : str
        frond's message: the object's last message, or the error record's.
    """

    def __init__(self, message, code=None):
        super().__init__(message)
        self.message = message
        self.code = code
        self.status = STATUS_NAMES.get(code, "status %d" % code)


class FrondValueError(FrondError, ValueError):
    """Bad input: ``FROND_ERR_INVALID``, ``PARSE``, ``DUPLICATE``,
    ``NOT_UNISOLVENT``, ``UNKNOWN_NAME``, ``TOO_FEW`` and ``RANGE`` (a problem
    too large for the back end, or a number out of range)."""


class FrondRuntimeError(FrondError, RuntimeError):
    """A failure on acceptable input: ``FROND_ERR_SINGULAR``, ``NOT_POSDEF``,
    ``LAPACK`` (numerical failures) and ``STATE`` (a call out of order)."""


class FrondMemoryError(FrondError, MemoryError):
    """``FROND_ERR_NOMEM``: an allocation failed."""


class FrondNotImplementedError(FrondError, NotImplementedError):
    """``FROND_ERR_UNSUPPORTED``: a feature this build lacks or that does not
    apply (NotImplementedError is a RuntimeError)."""


class FrondOSError(FrondError, OSError):
    """``FROND_ERR_IO``: a file or directory cannot be opened, read or written."""

    def __init__(self, message, code=None):
        OSError.__init__(self, message)
        self.message = message
        self.code = code
        self.status = STATUS_NAMES.get(code, "status %d" % code)

    def __str__(self):
        return self.message


class FrondWarning(UserWarning):
    """frond's warnings (positive statuses): the result is usable, but the
    caller should know, e.g. an ill-conditioned system
    (``FROND_WARN_ILL_CONDITIONED``) or a truncated solve
    (``FROND_WARN_RANK_DEFICIENT``).

    Attributes
    ----------
    code : int
        frond's status code (positive).
    """

    def __init__(self, message, code=None):
        super().__init__(message)
        self.code = code


_CLASS = {
    ERR_NOMEM: FrondMemoryError,
    ERR_INVALID: FrondValueError,
    ERR_IO: FrondOSError,
    ERR_PARSE: FrondValueError,
    ERR_DUPLICATE: FrondValueError,
    ERR_SINGULAR: FrondRuntimeError,
    ERR_NOT_UNISOLVENT: FrondValueError,
    ERR_NOT_POSDEF: FrondRuntimeError,
    ERR_UNKNOWN_NAME: FrondValueError,
    ERR_LAPACK: FrondRuntimeError,
    ERR_STATE: FrondRuntimeError,
    ERR_TOO_FEW: FrondValueError,
    ERR_UNSUPPORTED: FrondNotImplementedError,
    ERR_RANGE: FrondValueError,
}


def strerror(code):
    """frond's static description of a status code."""
    return _lib.text(_lib.lib.frond_strerror(code))


def check(status, message="", stacklevel=3):
    """Raise for a negative status, warn for a positive one; return status.

    message is frond's message for the call (the object's last message or the
    error record's); when empty, frond_strerror's description is used.
    """
    if status == OK:
        return status
    if not message:
        message = strerror(status)
    if status < 0:
        raise _CLASS.get(status, FrondRuntimeError)(message, status)
    warnings.warn(FrondWarning(message, status), stacklevel=stacklevel)
    return status


def new_error():
    err = _lib.Error()
    _lib.lib.frond_error_clear(err)
    return err


def error_message(err):
    return _lib.text(err.message)
