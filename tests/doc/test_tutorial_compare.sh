#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# doc/tutorial.md, walk-through 1: comparing interpolants on your own data (the command line and Python); run and
# checked by tests/doc/tutorial.sh.
exec "$(dirname "$0")/tutorial.sh" 1
