# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
"""frond: scattered-data interpolation in the plane, leaf-surface
reconstruction, from Python.

A binding of libfrond through ctypes (no compiler needed), with NumPy arrays
in and out.  The interpolators are shaped like scipy.interpolate's::

    import frond
    f = frond.Interpolator(points, values, scheme="ct-rbf-local")   # fit
    v = f(xi)                          # values at xi, shape (m, 2) or (x, y)
    v, g = f(xi, gradient=True)        # and gradients

Public names
------------
Interpolator     every scheme of frond_interp (rbf, ct-rbf-local, ct-rbf-global,
                 ct-nielson, ct-lsq, linear)
RBF              the global RBF interpolant, with gradients and Laplacians
shape            choose the shape parameter c (frond shape)
compare          every scheme on one data set (frond compare)
holdout_split    frond compare's held-out split
test_function    Renka and Brown's test functions
leaf             the leaf pipeline (frond leaf)
synth_leaf       a synthetic leaf scan with its truth (frond synth-leaf)
synth_leaf_area  the true surface area of its blade
schemes, kernels, solvers   what this libfrond provides
FrondError, FrondWarning    frond's errors and warnings
library_path     the libfrond the package loaded

Threads: every call into libfrond releases the GIL (ctypes does so for a
ctypes.CDLL library), so fits and evaluations in several Python threads run
at once; a fitted object may be evaluated from several threads.
"""

try:
    import numpy as _numpy  # noqa: F401
except ImportError as _e:  # a clearer message than numpy's absence deep in a module
    import sys as _sys

    raise ImportError("frond needs NumPy, which %s cannot import (Debian: apt install "
                      "python3-numpy)" % _sys.executable) from _e

from ._lib import path as library_path, version as _version
from ._errors import (FrondError, FrondMemoryError, FrondNotImplementedError, FrondOSError,
                      FrondRuntimeError, FrondValueError, FrondWarning, strerror)
from ._interp import RBF, Interpolator, Mesh, kernels, schemes, solvers
from ._tools import ShapeResult, compare, holdout_split, shape, test_function
from ._leaf import LeafResult, SyntheticScan, leaf, synth_leaf, synth_leaf_area

__version__ = _version()
"""The version of the libfrond the package binds ("MAJOR.MINOR.PATCH")."""

#: Point roles in :func:`leaf`'s ``points_role`` array.
leaf_roles = {"tested": 0, "node": 1, "outside": 2}

__all__ = ["Interpolator", "RBF", "Mesh", "shape", "ShapeResult", "compare", "holdout_split",
           "test_function", "leaf", "LeafResult", "synth_leaf", "synth_leaf_area", "SyntheticScan",
           "schemes", "kernels", "solvers", "FrondError", "FrondValueError", "FrondRuntimeError",
           "FrondMemoryError", "FrondNotImplementedError", "FrondOSError", "FrondWarning",
           "strerror", "library_path", "leaf_roles", "__version__"]
