# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# Sourced by the Python package's test wrappers (core.sh, scipy.sh): find the
# interpreter and the build tree's copy of the package, or skip (exit 77)
# visibly when Python 3 or NumPy is missing.
#
# automake sets FROND_PYTHON (configure's PYTHON, ':' when none was found),
# FROND_BUILDDIR and FROND; run by hand, they default to /usr/bin/python3 and
# ../../_build.
PY_TEST_DIR=$(cd "$(dirname "$0")" && pwd)
: "${FROND_BUILDDIR:=$PY_TEST_DIR/../../_build}"
: "${FROND:=$FROND_BUILDDIR/cli/frond}"
py=${FROND_PYTHON-/usr/bin/python3}

if [ -z "$py" ] || [ "$py" = : ]; then
  echo "SKIP: configure found no Python 3, so the Python package was not built"
  exit 77
fi
if ! "$py" -c 'import numpy' 2>/dev/null; then
  echo "SKIP: $py cannot import NumPy (Debian: python3-numpy)"
  exit 77
fi
if [ ! -f "$FROND_BUILDDIR/python/frond/_buildpath.py" ]; then
  echo "ERROR: no package in the build tree ($FROND_BUILDDIR/python/frond): run make first"
  exit 99
fi
# the build tree's package and library, whatever the environment says
unset FROND_LIBRARY
PYTHONPATH=$FROND_BUILDDIR/python:$PY_TEST_DIR
PYTHONDONTWRITEBYTECODE=1
export PYTHONPATH PYTHONDONTWRITEBYTECODE FROND
: "${OPENBLAS_NUM_THREADS:=1}"
export OPENBLAS_NUM_THREADS
