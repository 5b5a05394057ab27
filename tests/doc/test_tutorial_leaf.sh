#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# doc/tutorial.md, walk-through 2: fitting a leaf scan, its report and pictures; run and
# checked by tests/doc/tutorial.sh.
exec "$(dirname "$0")/tutorial.sh" 2
