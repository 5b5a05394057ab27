#!/bin/bash
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# tutorial.sh N: run walk-through N of doc/tutorial.md (the section "## N. ...") against the
# build tree, as a reader would, and check what the text says of the results.
#
# In the section, fenced blocks tagged sh run with bash (-e, pipefail) in one working
# directory (a fresh temporary one), in order; blocks tagged python are saved under the name
# their first line gives ("# file: NAME.py") and run with configure's Python and the build
# tree's package (PYTHONPATH=BUILD/python); blocks tagged c are saved under the name their
# first line gives ("/* file: NAME.c"). Blocks with other tags (shell, text) are only shown.
# A comment "<!-- check: COMMAND -->" runs COMMAND with bash after the blocks above it, in the
# working directory, with $OUT the standard output of the last block run and
# $FROND_HAVE_PICTURES 1 or 0; it must succeed. "<!-- needs: c -->" makes the section need
# a C compiler, pkg-config and a shared libfrond.
#
# The frond command is the build tree's (cli/ first on PATH). The C blocks are compiled with
# `cc ... $(pkg-config --cflags --libs frond)` against an uninstalled copy of the build
# tree's frond.pc (the one configure wrote from frond.pc.in, with includedir set to the source
# tree's lib/, the build tree's lib/ (the generated frond/version.h) added to Cflags, and
# libdir to the build tree's lib/.libs), found through PKG_CONFIG_PATH, and
# run with LD_LIBRARY_PATH naming that libdir.
#
# Exit status: 0 when every block and check passed; 1 when one failed; 77 (a visible skip)
# when nothing failed but something could not run (Python without NumPy, no compiler); 99
# when the test itself cannot start.  automake sets FROND, FROND_SRCDIR, FROND_BUILDDIR and
# FROND_PYTHON; run by hand, they default to ../../_build and /usr/bin/python3.
set -u
section=${1:?usage: tutorial.sh SECTION-NUMBER}
here=$(cd "$(dirname "$0")" && pwd)
: "${FROND_SRCDIR:=$here/../..}"
: "${FROND_BUILDDIR:=$FROND_SRCDIR/_build}"
: "${FROND:=$FROND_BUILDDIR/cli/frond}"
FROND_SRCDIR=$(cd "$FROND_SRCDIR" && pwd)
FROND_BUILDDIR=$(cd "$FROND_BUILDDIR" && pwd)
md=$FROND_SRCDIR/doc/tutorial.md
py=${FROND_PYTHON-/usr/bin/python3}

if [ ! -x "$FROND" ]; then
  echo "ERROR: FROND=$FROND is not an executable"
  exit 99
fi
if [ ! -r "$md" ]; then
  echo "ERROR: no tutorial at $md"
  exit 99
fi
tmp=$(mktemp -d "${TMPDIR:-/tmp}/frond-tutorial.XXXXXX") || exit 99
trap 'rm -rf "$tmp"' EXIT
run=$tmp/run
meta=$tmp/meta
mkdir "$run" "$meta" "$tmp/bin" "$tmp/pkgconfig"

# ---- the environment of a reader with frond installed, pointed at the build tree ----------
PATH=$(cd "$(dirname "$FROND")" && pwd):$PATH
unset FROND_LIBRARY
PYTHONPATH=$FROND_BUILDDIR/python
PYTHONDONTWRITEBYTECODE=1
: "${OPENBLAS_NUM_THREADS:=1}"
FROND_HAVE_PICTURES=0
grep -q '^#define FROND_HAVE_CAIRO 1' "$FROND_BUILDDIR/config.h" 2>/dev/null && FROND_HAVE_PICTURES=1
export PATH PYTHONPATH PYTHONDONTWRITEBYTECODE OPENBLAS_NUM_THREADS FROND_HAVE_PICTURES

# Python: configure's interpreter, with NumPy and the build tree's package
py_missing=
if [ -z "$py" ] || [ "$py" = : ]; then
  py_missing="configure found no Python 3"
elif ! "$py" -c 'import numpy' 2>/dev/null; then
  py_missing="$py cannot import NumPy (Debian: python3-numpy)"
elif [ ! -f "$FROND_BUILDDIR/python/frond/_buildpath.py" ]; then
  py_missing="no Python package in the build tree ($FROND_BUILDDIR/python/frond)"
fi

# C: a compiler, pkg-config, and a shared libfrond to link and run
c_missing=
libdir=$FROND_BUILDDIR/lib/.libs
if ! command -v cc >/dev/null 2>&1; then
  c_missing="no C compiler (cc)"
elif ! command -v pkg-config >/dev/null 2>&1; then
  c_missing="no pkg-config"
elif [ ! -r "$FROND_BUILDDIR/frond.pc" ]; then
  c_missing="no frond.pc in the build tree"
elif ! ls "$libdir"/libfrond.so* >/dev/null 2>&1; then
  c_missing="the build has no shared libfrond (configured with --disable-shared)"
else
  # configure writes lib/frond/version.h into the build tree: its lib/ goes first
  sed -e "s|^includedir=.*|includedir=$FROND_SRCDIR/lib|" -e "s|^libdir=.*|libdir=$libdir|" \
    -e "s|^Cflags: |Cflags: -I$FROND_BUILDDIR/lib |" \
    "$FROND_BUILDDIR/frond.pc" >"$tmp/pkgconfig/frond.pc"
  PKG_CONFIG_PATH=$tmp/pkgconfig
  LD_LIBRARY_PATH=$libdir${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
  export PKG_CONFIG_PATH LD_LIBRARY_PATH
fi

# ---- the section's blocks and checks, in order: meta/NNN.{sh,python,c,check,needs} --------
awk -v want="$section" -v dir="$meta" '
  function out(kind, text) { n++; f = sprintf("%s/%03d.%s", dir, n, kind); printf "%s", text > f; close(f) }
  /^## / { insec = ($2 == want ".") ; next }
  !insec { next }
  fence != "" { if ($0 ~ /^```[ \t]*$/) { if (fence ~ /^(sh|python|c)$/) out(fence, body); fence = "" }
                else body = body $0 "\n"
                next }
  /^```/ { fence = substr($0, 4); sub(/[ \t].*/, "", fence); if (fence == "") fence = "-"; body = ""; next }
  /^<!-- check: .* -->[ \t]*$/ { c = $0; sub(/^<!-- check: /, "", c); sub(/ -->[ \t]*$/, "", c); out("check", c "\n"); next }
  /^<!-- needs: [a-z]+ -->/ { c = $3; out("needs", c "\n"); next }
' "$md"
if ! ls "$meta"/* >/dev/null 2>&1; then
  echo "ERROR: section $section of $md has no runnable block"
  exit 99
fi

passed=0
failed=0
skipped=
last_out=$tmp/none
: >"$last_out"
last_ran=1 # whether the last runnable block ran (checks after a skipped block are skipped)

skip() {
  case " $skipped " in *" $1 "*) ;; *) skipped="${skipped:+$skipped; }$1" ;; esac
}
show() { # the block and its streams, for a failure's log
  echo "    block:"
  sed 's/^/      /' "$1"
  [ -s "$2" ] && { echo "    stdout (last lines):"; tail -n 20 "$2" | cut -c 1-200 | sed 's/^/      /'; }
  [ -s "$3" ] && { echo "    stderr:"; head -c 3000 "$3" | sed 's/^/      /'; }
  return 0
}
first_name() { # the file name a block's first line gives ("# file: x.py", "/* file: x.c")
  sed -n '1s/^.*file: *\([A-Za-z0-9_.-]*\).*$/\1/p' "$1"
}

for f in "$meta"/*; do
  id=$(basename "$f")
  kind=${id#*.}
  case $kind in
  needs)
    need=$(cat "$f")
    if [ "$need" = c ] && [ -n "$c_missing" ]; then
      echo "SKIP: section $section needs C: $c_missing"
      exit 77
    fi
    ;;
  sh)
    (cd "$run" && bash -e -o pipefail "$f") >"$meta/$id.out" 2>"$meta/$id.err" </dev/null
    st=$?
    last_out=$meta/$id.out
    last_ran=1
    if [ "$st" -eq 0 ]; then
      passed=$((passed + 1))
      echo "ok - block $id: $(head -n 1 "$f" | cut -c 1-70)"
    else
      failed=$((failed + 1))
      echo "FAIL - block $id exits with status $st"
      show "$f" "$meta/$id.out" "$meta/$id.err"
    fi
    ;;
  python)
    name=$(first_name "$f")
    [ -n "$name" ] || name=$id.py
    cp "$f" "$run/$name"
    if [ -n "$py_missing" ]; then
      last_ran=0
      skip "the Python blocks: $py_missing"
      echo "# skipped block $id ($name): $py_missing"
      continue
    fi
    (cd "$run" && "$py" "$name") >"$meta/$id.out" 2>"$meta/$id.err" </dev/null
    st=$?
    last_out=$meta/$id.out
    last_ran=1
    if [ "$st" -eq 0 ]; then
      passed=$((passed + 1))
      echo "ok - python block $id ($name)"
    else
      failed=$((failed + 1))
      echo "FAIL - python block $id ($name) exits with status $st"
      show "$f" "$meta/$id.out" "$meta/$id.err"
    fi
    ;;
  c)
    name=$(first_name "$f")
    if [ -z "$name" ]; then
      failed=$((failed + 1))
      echo "FAIL - C block $id names no file in its first line (/* file: NAME.c)"
      continue
    fi
    cp "$f" "$run/$name"
    echo "# block $id saved as $name"
    ;;
  check)
    if [ "$last_ran" -eq 0 ]; then
      echo "# skipped check $id (its block did not run)"
      continue
    fi
    (cd "$run" && OUT=$last_out bash -o pipefail -c "$(cat "$f")") >"$meta/$id.out" 2>"$meta/$id.err" </dev/null
    st=$?
    if [ "$st" -eq 0 ]; then
      passed=$((passed + 1))
      echo "ok - check $id"
    else
      failed=$((failed + 1))
      echo "FAIL - check $id: $(cut -c 1-200 "$f")"
      echo "    of the output:"
      tail -n 20 "$last_out" | cut -c 1-200 | sed 's/^/      /'
      [ -s "$meta/$id.err" ] && sed 's/^/    stderr: /' "$meta/$id.err"
    fi
    ;;
  esac
done

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ] || exit 1
if [ -n "$skipped" ]; then
  echo "SKIP: section $section ran in part; not run: $skipped"
  exit 77
fi
exit 0
