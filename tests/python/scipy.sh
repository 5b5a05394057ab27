#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# The Python package against scipy.interpolate where the methods coincide
# (tests/python/test_scipy.py); skipped without scipy (Debian: python3-scipy).
. "$(dirname "$0")/common.sh"
if ! "$py" -c 'import scipy.interpolate' 2>/dev/null; then
  echo "SKIP: $py cannot import scipy (Debian: python3-scipy)"
  exit 77
fi
cd "${TMPDIR:-/tmp}" || exit 99
exec "$py" -m unittest -v test_scipy
