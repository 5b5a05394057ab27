# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
"""Loading libfrond and declaring the C functions the package calls.

The library is found, in this order, at

1. the path in the environment variable ``FROND_LIBRARY``;
2. the build tree the package was copied into (``_buildpath.py``, written by
   ``make`` next to the build tree's copy of the package, never installed);
3. the library directory the package was installed with (``_config.py``,
   written at ``make`` time with configure's ``libdir``);
4. wherever the dynamic loader finds ``libfrond`` (``ctypes.util.find_library``).

Every function is declared with its argument and result types, so that a
wrong call fails in Python rather than in C.  The structures mirrored here
(``frond_error``, ``frond_shape_problem``, ``frond_shape_result``,
``frond_leaf_report``, ``frond_synth_leaf_options``) follow the public headers
field by field; ``frond_rbf_settings`` is never laid out here: it lives in an
opaque buffer filled and read by the library's own calls.

ctypes releases the GIL around every call into a ``ctypes.CDLL`` library, so
fits and evaluations run while other Python threads go on.
"""

import ctypes
import ctypes.util
import os

c_index = ctypes.c_int64  # frond_index
c_status = ctypes.c_int   # frond_status (an enum: int in the C ABI)
c_double_p = ctypes.POINTER(ctypes.c_double)
c_index_p = ctypes.POINTER(c_index)
c_void_pp = ctypes.POINTER(ctypes.c_void_p)

FROND_MESSAGE_MAX = 512


class Error(ctypes.Structure):
    """``frond_error`` (lib/frond/core.h)."""

    _fields_ = [("code", c_status), ("message", ctypes.c_char * FROND_MESSAGE_MAX)]


class ShapeProblem(ctypes.Structure):
    """``frond_shape_problem`` (lib/frond/shape.h)."""

    _fields_ = [
        ("n", c_index),
        ("xy", c_double_p),
        ("nvalues", ctypes.c_int),
        ("values", c_double_p),
        ("rbf", ctypes.c_void_p),
        ("curve_capacity", ctypes.c_int),
        ("curve_c", c_double_p),
        ("curve_cost", c_double_p),
    ]


class ShapeResult(ctypes.Structure):
    """``frond_shape_result`` (lib/frond/shape.h)."""

    _fields_ = [
        ("c", ctypes.c_double),
        ("cost", ctypes.c_double),
        ("evaluations", ctypes.c_int),
        ("tsvd_trials", ctypes.c_int),
        ("curve_len", ctypes.c_int),
        ("at_bound", ctypes.c_int),
        ("used", ctypes.c_void_p),  # const struct frond_shape *: its first field is the name
    ]


class LeafReport(ctypes.Structure):
    """``frond_leaf_report`` (lib/frond/leaf.h)."""

    _fields_ = [
        ("scaled_rms", ctypes.c_double),
        ("scaled_max", ctypes.c_double),
        ("rms", ctypes.c_double),
        ("max_error", ctypes.c_double),
        ("height_range", ctypes.c_double),
        ("boundary_points", c_index),
        ("points_tested", c_index),
        ("triangulation_points", c_index),
        ("outside_points", c_index),
        ("triangles", c_index),
        ("points", c_index),
        ("outliers_removed", c_index),
        ("petiole_removed", c_index),
        ("duplicates_removed", c_index),
        ("surface_area", ctypes.c_double),
        ("projected_area", ctypes.c_double),
        ("noise_floor", ctypes.c_double),
        ("noise_rms", ctypes.c_double),
        ("fold_fraction", ctypes.c_double),
        ("edge", ctypes.c_double),
        ("c", ctypes.c_double),
        ("origin", ctypes.c_double * 3),
        ("rotation", ctypes.c_double * 9),
        ("scheme", ctypes.c_char_p),
        ("raw_values", ctypes.c_int),
        ("truth_rms", ctypes.c_double),
        ("truth_sigma", ctypes.c_double),
        ("isolated_removed", c_index),
        ("margin_gap", ctypes.c_double),
        ("surface_area_margin", ctypes.c_double),
        ("projected_area_margin", ctypes.c_double),
        ("distance_rms", ctypes.c_double),
        ("distance_robust", ctypes.c_double),
        ("noise_normal", ctypes.c_double),
        ("far_share", ctypes.c_double),
        ("parametric", ctypes.c_int),
        ("area_distortion", ctypes.c_double),
        ("area_distortion_p95", ctypes.c_double),
        ("angle_distortion", ctypes.c_double),
        ("angle_distortion_p95", ctypes.c_double),
        ("steep_fraction", ctypes.c_double),
        ("truth_distance", ctypes.c_double),
        ("flattening_refused", ctypes.c_int),
    ]


class SynthLeafOptions(ctypes.Structure):
    """``frond_synth_leaf_options`` (lib/frond/synth.h)."""

    _fields_ = [
        ("points", c_index),
        ("length", ctypes.c_double),
        ("width", ctypes.c_double),
        ("fold", ctypes.c_double),
        ("bend", ctypes.c_double),
        ("curl", ctypes.c_double),
        ("wave", ctypes.c_double),
        ("waves", ctypes.c_int),
        ("undulation", ctypes.c_double),
        ("noise", ctypes.c_double),
        ("outliers", c_index),
        ("petiole", ctypes.c_double),
        ("tilt", ctypes.c_double),
        ("seed", ctypes.c_uint64),
    ]


# frond_rbf_settings is passed by pointer only; this is more room than it needs
# (about 1.3 KB in this release), so that a grown struct still fits.
RBF_SETTINGS_BYTES = 16384

Error_p = ctypes.POINTER(Error)

# name: (result type, argument types)
_PROTOTYPES = {
    # core
    "frond_version": (ctypes.c_char_p, []),
    "frond_strerror": (ctypes.c_char_p, [c_status]),
    "frond_error_clear": (None, [Error_p]),
    "frond_free": (None, [ctypes.c_void_p]),
    "frond_test_function": (ctypes.c_double, [ctypes.c_int, ctypes.c_double, ctypes.c_double]),
    "frond_test_function_name": (ctypes.c_char_p, [ctypes.c_int]),
    # points
    "frond_points_create": (c_status, [c_void_pp, c_index, ctypes.c_int, c_double_p, c_double_p,
                                       Error_p]),
    "frond_points_destroy": (None, [c_void_pp]),
    # registries
    "frond_kernel_by_name": (ctypes.c_void_p, [ctypes.c_char_p]),
    "frond_kernel_at": (ctypes.c_void_p, [ctypes.c_int]),
    "frond_solver_at": (ctypes.c_void_p, [ctypes.c_int]),
    "frond_shape_by_name": (ctypes.c_void_p, [ctypes.c_char_p]),
    "frond_shape_at": (ctypes.c_void_p, [ctypes.c_int]),
    "frond_scheme_by_name": (ctypes.c_void_p, [ctypes.c_char_p]),
    "frond_scheme_at": (ctypes.c_void_p, [ctypes.c_int]),
    "frond_scheme_name": (ctypes.c_char_p, [ctypes.c_void_p]),
    "frond_scheme_description": (ctypes.c_char_p, [ctypes.c_void_p]),
    "frond_scheme_is_triangulated": (ctypes.c_int, [ctypes.c_void_p]),
    "frond_scheme_flags": (ctypes.c_uint, [ctypes.c_void_p]),
    # settings
    "frond_rbf_settings_default": (None, [ctypes.c_void_p]),
    "frond_rbf_settings_set": (c_status, [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_char_p,
                                          Error_p]),
    "frond_rbf_settings_kernel": (ctypes.c_void_p, [ctypes.c_void_p]),
    "frond_rbf_settings_degree": (ctypes.c_int, [ctypes.c_void_p]),
    # interp
    "frond_interp_create": (c_status, [c_void_pp, ctypes.c_void_p, Error_p]),
    "frond_interp_destroy": (None, [c_void_pp]),
    "frond_interp_set_option": (c_status, [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_char_p]),
    "frond_interp_set_gradients": (c_status, [ctypes.c_void_p, c_double_p, c_double_p]),
    "frond_interp_fit": (c_status, [ctypes.c_void_p, ctypes.c_void_p]),
    "frond_interp_fit_mesh": (c_status, [ctypes.c_void_p, ctypes.c_void_p, c_double_p]),
    "frond_interp_eval": (c_status, [ctypes.c_void_p, c_index, c_double_p, c_double_p,
                                     c_double_p]),
    "frond_interp_last_message": (ctypes.c_char_p, [ctypes.c_void_p]),
    "frond_interp_mesh": (ctypes.c_void_p, [ctypes.c_void_p]),
    "frond_interp_c": (ctypes.c_double, [ctypes.c_void_p]),
    "frond_interp_settings": (ctypes.c_void_p, [ctypes.c_void_p]),
    # rbf
    "frond_rbf_create": (c_status, [c_void_pp, ctypes.c_void_p, Error_p]),
    "frond_rbf_destroy": (None, [c_void_pp]),
    "frond_rbf_set_option": (c_status, [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_char_p]),
    "frond_rbf_fit": (c_status, [ctypes.c_void_p, c_index, c_double_p, ctypes.c_int, c_double_p]),
    "frond_rbf_eval": (c_status, [ctypes.c_void_p, c_index, c_double_p, c_double_p, c_double_p,
                                  c_double_p]),
    "frond_rbf_loo_errors": (c_status, [ctypes.c_void_p, c_double_p]),
    "frond_rbf_c": (ctypes.c_double, [ctypes.c_void_p]),
    "frond_rbf_degree": (ctypes.c_int, [ctypes.c_void_p]),
    "frond_rbf_count": (c_index, [ctypes.c_void_p]),
    "frond_rbf_nvalues": (ctypes.c_int, [ctypes.c_void_p]),
    "frond_rbf_rank": (c_index, [ctypes.c_void_p]),
    "frond_rbf_rcond": (ctypes.c_double, [ctypes.c_void_p]),
    "frond_rbf_kernel": (ctypes.c_void_p, [ctypes.c_void_p]),
    "frond_rbf_shape_result": (ctypes.POINTER(ShapeResult), [ctypes.c_void_p]),
    "frond_rbf_last_message": (ctypes.c_char_p, [ctypes.c_void_p]),
    # shape
    "frond_shape_problem_init": (None, [ctypes.POINTER(ShapeProblem)]),
    "frond_shape_choose": (c_status, [ctypes.c_void_p, ctypes.POINTER(ShapeProblem),
                                      ctypes.POINTER(ShapeResult), Error_p]),
    # mesh
    "frond_mesh_npoints": (c_index, [ctypes.c_void_p]),
    "frond_mesh_ntriangles": (c_index, [ctypes.c_void_p]),
    "frond_mesh_xy": (c_double_p, [ctypes.c_void_p]),
    "frond_mesh_triangles": (c_index_p, [ctypes.c_void_p]),
    "frond_locator_create": (c_status, [c_void_pp, ctypes.c_void_p, Error_p]),
    "frond_locator_destroy": (None, [c_void_pp]),
    "frond_locate_many": (c_status, [ctypes.c_void_p, c_index, c_double_p, c_index_p,
                                     c_double_p]),
    # synthetic leaves
    "frond_synth_leaf_defaults": (None, [ctypes.POINTER(SynthLeafOptions)]),
    "frond_synth_leaf": (c_status, [ctypes.POINTER(SynthLeafOptions), c_index_p,
                                    ctypes.POINTER(c_double_p), ctypes.POINTER(c_double_p),
                                    c_double_p, Error_p]),
    "frond_synth_leaf_area": (c_status, [ctypes.POINTER(SynthLeafOptions), c_double_p, Error_p]),
    # the leaf pipeline
    "frond_leaf_create": (c_status, [c_void_pp, Error_p]),
    "frond_leaf_destroy": (None, [c_void_pp]),
    "frond_leaf_set_option": (c_status, [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_char_p]),
    "frond_leaf_set_boundary": (c_status, [ctypes.c_void_p, c_index, ctypes.c_int, c_double_p]),
    "frond_leaf_run": (c_status, [ctypes.c_void_p, c_index, c_double_p]),
    "frond_leaf_last_message": (ctypes.c_char_p, [ctypes.c_void_p]),
    "frond_leaf_report_of": (ctypes.POINTER(LeafReport), [ctypes.c_void_p]),
    "frond_leaf_npoints": (c_index, [ctypes.c_void_p]),
    "frond_leaf_points_uvw": (c_double_p, [ctypes.c_void_p]),
    "frond_leaf_points_fit": (c_double_p, [ctypes.c_void_p]),
    "frond_leaf_points_param": (c_double_p, [ctypes.c_void_p]),
    "frond_leaf_points_nearest": (c_double_p, [ctypes.c_void_p]),
    "frond_leaf_points_distance": (c_double_p, [ctypes.c_void_p]),
    "frond_leaf_points_role": (ctypes.POINTER(ctypes.c_ubyte), [ctypes.c_void_p]),
    "frond_leaf_points_source": (c_index_p, [ctypes.c_void_p]),
    "frond_leaf_truth_rms": (c_status, [ctypes.c_void_p, c_index, c_double_p, ctypes.c_double,
                                        c_double_p, c_index_p]),
    "frond_leaf_nremoved": (c_index, [ctypes.c_void_p]),
    "frond_leaf_removed_xyz": (c_double_p, [ctypes.c_void_p]),
    "frond_leaf_mesh": (ctypes.c_void_p, [ctypes.c_void_p]),
    "frond_leaf_node_values": (c_double_p, [ctypes.c_void_p]),
    "frond_leaf_outline": (c_index, [ctypes.c_void_p, ctypes.POINTER(c_double_p)]),
    "frond_leaf_surface": (ctypes.c_void_p, [ctypes.c_void_p]),
    "frond_leaf_evaluate": (c_status, [ctypes.c_void_p, c_index, c_double_p, c_double_p,
                                       c_double_p]),
    "frond_leaf_node_points": (c_double_p, [ctypes.c_void_p]),
    "frond_leaf_node_sources": (c_index_p, [ctypes.c_void_p]),
    "frond_leaf_display": (c_status, [ctypes.c_void_p, ctypes.c_int, c_index_p,
                                      ctypes.POINTER(c_double_p), ctypes.POINTER(c_double_p),
                                      c_index_p, ctypes.POINTER(c_index_p)]),
    "frond_leaf_write": (c_status, [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int]),
}


def _candidates():
    env = os.environ.get("FROND_LIBRARY")
    if env:
        # an explicit choice: no fallback that would hide a typo
        return [env], "FROND_LIBRARY=" + env
    paths = []
    try:
        from . import _buildpath  # the build tree's copy of the package

        paths.append(_buildpath.LIBRARY)
    except ImportError:
        pass
    try:
        from . import _config  # the installed package

        paths.append(os.path.join(_config.LIBDIR, "libfrond.so." + _config.SOVERSION))
        paths.append(os.path.join(_config.LIBDIR, "libfrond.so"))
    except ImportError:
        pass
    found = ctypes.util.find_library("frond")
    if found:
        paths.append(found)
    return paths, None


def _load():
    paths, explicit = _candidates()
    tried = []
    for p in paths:
        if explicit is None and os.path.isabs(p) and not os.path.exists(p):
            tried.append(p + " (absent)")
            continue
        try:
            return ctypes.CDLL(p), p
        except OSError as e:
            tried.append("%s (%s)" % (p, e))
            if explicit is not None:
                break
    raise ImportError(
        "frond: cannot load libfrond (tried: %s); set FROND_LIBRARY to the path of "
        "libfrond.so (in a build tree: lib/.libs/libfrond.so)" % ("; ".join(tried) or "nothing found"))


lib, path = _load()
for _name, (_res, _args) in _PROTOTYPES.items():
    _fn = getattr(lib, _name)
    _fn.restype = _res
    _fn.argtypes = _args
del _name, _res, _args, _fn


def dptr(a):
    """A ``double *`` to the data of a float64 array (None for None)."""
    if a is None:
        return None
    return a.ctypes.data_as(c_double_p)


def iptr(a):
    """A ``frond_index *`` to the data of an int64 array."""
    return a.ctypes.data_as(c_index_p)


def text(b):
    """A C string as str ('' for NULL)."""
    return b.decode("utf-8", "replace") if b else ""


def name_of(descriptor):
    """The name of a registry descriptor (kernel, shape, solver): its first field."""
    if not descriptor:
        return None
    return text(ctypes.cast(descriptor, ctypes.POINTER(ctypes.c_char_p))[0])


def version():
    return text(lib.frond_version())
