#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# doc/tutorial.md, walk-through 3: calling the library from C with pkg-config; run and
# checked by tests/doc/tutorial.sh.
exec "$(dirname "$0")/tutorial.sh" 3
