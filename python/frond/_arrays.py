# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
"""Array conversions shared by the package's classes and functions."""

import ctypes

import numpy as np

from . import _errors, _lib


def float_array(a, what):
    """a as a C-contiguous float64 array, without a copy when it already is one."""
    arr = np.asarray(a)
    if np.iscomplexobj(arr):
        raise TypeError("%s: complex numbers are not supported" % what)
    if arr.dtype != np.float64:
        try:
            arr = arr.astype(np.float64)
        except (TypeError, ValueError) as e:
            raise TypeError("%s: not an array of numbers (%s)" % (what, e)) from None
    return np.ascontiguousarray(arr)


def sites(points, what="points", ncols=2):
    """(n, ncols) float64 C-contiguous sites."""
    p = float_array(points, what)
    if p.ndim != 2 or p.shape[1] != ncols:
        raise ValueError("%s must have shape (n, %d), got %s" % (what, ncols, p.shape))
    return p


def value_columns(values, n, what="values"):
    """values of shape (n,) or (n, k): the array and k (None for 1-D)."""
    v = float_array(values, what)
    if v.ndim == 1:
        if v.shape[0] != n:
            raise ValueError("%s must have one entry per site: shape (%d,) or (%d, k), got %s"
                             % (what, n, n, v.shape))
        return v, None
    if v.ndim == 2 and v.shape[0] == n and v.shape[1] >= 1:
        return v, v.shape[1]
    raise ValueError("%s must have shape (%d,) or (%d, k) with k >= 1, got %s"
                     % (what, n, n, v.shape))


def queries(args):
    """The query points of a call as an (m, 2) C-contiguous array and the shape
    of the result (without the value and gradient axes).

    Accepted, as scipy.interpolate's N-d interpolators accept them: one array
    of shape (..., 2); a tuple (x, y) of arrays that broadcast together; or x
    and y as two arguments.
    """
    if len(args) == 2:
        coords = tuple(args)
    elif len(args) == 1 and isinstance(args[0], tuple):
        coords = args[0]
        if len(coords) != 2:
            raise ValueError("a tuple of coordinates must be (x, y), got %d arrays" % len(coords))
    elif len(args) == 1:
        q = float_array(args[0], "xi")
        if q.ndim < 1 or q.shape[-1] != 2:
            raise ValueError("xi must have shape (..., 2) (or be a tuple (x, y)), got %s"
                             % (q.shape,))
        shape = q.shape[:-1]
        return q.reshape(-1, 2), shape
    else:
        raise TypeError("expected xi, (x, y) or x, y; got %d arguments" % len(args))
    x = float_array(coords[0], "x")
    y = float_array(coords[1], "y")
    try:
        x, y = np.broadcast_arrays(x, y)
    except ValueError:
        raise ValueError("x and y do not broadcast together: shapes %s and %s"
                         % (x.shape, y.shape)) from None
    shape = x.shape
    q = np.empty(shape + (2,), dtype=np.float64)
    q[..., 0] = x
    q[..., 1] = y
    return q.reshape(-1, 2), shape


def option_text(key, value):
    """A Python option value as frond's string layer takes it."""
    if isinstance(value, (bool, np.bool_)):
        return "1" if value else "0"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return repr(float(value))  # the shortest text that reads back as the same double
    if isinstance(value, str):
        return value
    raise TypeError("option %s: expected a str, number or bool, got %s"
                    % (key, type(value).__name__))


def make_points(xy, column):
    """A frond_points of n sites and one value column (a handle to destroy)."""
    n = xy.shape[0]
    h = ctypes.c_void_p()
    err = _errors.new_error()
    st = _lib.lib.frond_points_create(ctypes.byref(h), n, 1, _lib.dptr(xy), _lib.dptr(column),
                                      err)
    _errors.check(st, _errors.error_message(err))
    return h


def destroy_points(h):
    _lib.lib.frond_points_destroy(ctypes.byref(h))


def copy_doubles(ptr, count, shape):
    """A new array holding count doubles at ptr, reshaped."""
    if count == 0 or not ptr:
        return np.empty(shape, dtype=np.float64)
    return np.ctypeslib.as_array(ptr, shape=(count,)).copy().reshape(shape)


def copy_indices(ptr, count, shape):
    if count == 0 or not ptr:
        return np.empty(shape, dtype=np.int64)
    return np.ctypeslib.as_array(ptr, shape=(count,)).copy().reshape(shape)
