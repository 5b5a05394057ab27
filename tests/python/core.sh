#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# The Python package: agreement with the CLI for every scheme, errors,
# warnings, leaks, threads (tests/python/test_frond.py).
. "$(dirname "$0")/common.sh"
cd "${TMPDIR:-/tmp}" || exit 99
exec "$py" -m unittest -v test_frond
