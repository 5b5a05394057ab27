# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# Sourced by the CLI tests.  Provides $FROND, a scratch directory $TMP that
# is removed on exit, assertions that count passes and failures, and finish.
#
# automake sets FROND, FROND_SRCDIR and FROND_DATA; run by hand, FROND
# defaults to the binary of an in-tree build.

CLI_TEST_DIR=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
: "${FROND:=$CLI_TEST_DIR/../../cli/frond}"
: "${FROND_SRCDIR:=$CLI_TEST_DIR/../..}"
: "${FROND_DATA:=$FROND_SRCDIR/../shared/data}"
export FROND FROND_SRCDIR FROND_DATA

if [ ! -x "$FROND" ]; then
  echo "$(basename "$0"): FROND=$FROND is not an executable" >&2
  exit 99 # a hard error for automake: the test could not run at all
fi

TMP=$(mktemp -d "${TMPDIR:-/tmp}/frond-cli.XXXXXX") || exit 99
trap 'rm -rf "$TMP"' EXIT
OUT=$TMP/stdout
ERR=$TMP/stderr
STATUS=0

n_passed=0
n_failed=0

pass() {
  n_passed=$((n_passed + 1))
  echo "ok - $1"
}

# fail DESC [DETAIL...]: one failure; the details and the captured streams
# go to the log so that a failure can be read without rerunning.
fail() {
  n_failed=$((n_failed + 1))
  echo "FAIL - $1"
  shift
  local line
  for line in "$@"; do echo "    $line"; done
  if [ -s "$ERR" ]; then
    echo "    stderr:"
    head -c 2000 "$ERR" | sed 's/^/      /'
  fi
  if [ -s "$OUT" ]; then
    echo "    stdout (first lines):"
    head -n 5 "$OUT" | cut -c 1-200 | sed 's/^/      /'
  fi
}

# run CMD...: capture stdout in $OUT, stderr in $ERR, the status in $STATUS.
# stdin is closed off so that no test waits for a terminal.
run() {
  "$@" >"$OUT" 2>"$ERR" </dev/null
  STATUS=$?
}

# Lines in a file, counting an unterminated last line too.
count_lines() { awk 'END { print NR }' "$1"; }

# expect_fail DESC SUBSTRING -- CMD...
# A failure done right: a non-zero status that is not a signal (< 128), an
# empty stdout, and exactly one stderr line that contains SUBSTRING, beside
# the progress lines of steps that took over a second ("frond SUB: STEP
# 1.23 s", which a slow machine or a sanitizer build prints before the
# failing step).  With EXPECT_STATUS=N in the environment the status must be
# exactly N.
expect_fail() {
  local desc=$1 substr=$2
  shift 2
  [ "${1-}" = "--" ] && shift
  run "$@"
  if grep -Eq '^frond [a-z-]*: [a-z]+ +[0-9.]+ s$' "$ERR"; then
    grep -Ev '^frond [a-z-]*: [a-z]+ +[0-9.]+ s$' "$ERR" >"$ERR.kept" || true
    mv "$ERR.kept" "$ERR"
  fi
  if [ "$STATUS" -eq 0 ]; then
    fail "$desc" "expected failure, got exit status 0"
  elif [ "$STATUS" -ge 128 ]; then
    fail "$desc" "killed by a signal or crashed: exit status $STATUS"
  elif [ -n "${EXPECT_STATUS-}" ] && [ "$STATUS" -ne "$EXPECT_STATUS" ]; then
    fail "$desc" "expected exit status $EXPECT_STATUS, got $STATUS"
  elif [ -s "$OUT" ]; then
    fail "$desc" "stdout not empty on failure"
  elif [ "$(count_lines "$ERR")" -ne 1 ] || [ "$(wc -l <"$ERR")" -ne 1 ]; then
    fail "$desc" "stderr should be exactly one line, got $(count_lines "$ERR")"
  elif ! grep -qF -- "$substr" "$ERR"; then
    fail "$desc" "stderr lacks '$substr'"
  else
    pass "$desc"
  fi
}

# expect_ok DESC -- CMD...
# Exit status 0; stderr may hold only warning lines ("frond SUB: warning: ...")
# and progress lines ("frond SUB: STEP 1.23 s").
# The output stays in $OUT for further checks.
expect_ok() {
  local desc=$1
  shift
  [ "${1-}" = "--" ] && shift
  run "$@"
  if [ "$STATUS" -ne 0 ]; then
    fail "$desc" "exit status $STATUS"
    return 1
  fi
  # warnings, and the progress lines of steps that took over a second
  if grep -Ev '^frond [a-z-]*: (warning: |[a-z]+ +[0-9.]+ s$)' "$ERR" | grep -q .; then
    fail "$desc" "stderr holds more than warnings"
    return 1
  fi
  pass "$desc"
}

# check DESC CONDITION-COMMAND...: pass when the command succeeds.
check() {
  local desc=$1
  shift
  if "$@"; then pass "$desc"; else fail "$desc" "check failed: $*"; fi
}

# max_abs_diff FILE COL EXPR: the largest |$COL - EXPR| over the lines of FILE,
# EXPR an awk expression in x ($1) and y ($2).
max_abs_diff() {
  awk -v col="$2" '
    { x = $1; y = $2; d = $col - ('"$3"'); if (d < 0) d = -d; if (d > m) m = d }
    END { printf "%.3g\n", m + 0 }' "$1"
}

# same_numbers A B: the two files have the same lines and fields, numbers
# equal to 1e-12 relative.  Used instead of cmp because a threaded BLAS may
# round differently from run to run.
same_numbers() {
  [ "$(count_lines "$1")" -eq "$(count_lines "$2")" ] || return 1
  paste -d '|' "$1" "$2" | awk -F '|' '
    { n = split($1, a, " "); m = split($2, b, " ")
      if (n != m) bad = 1
      for (i = 1; i <= n; i++) {
        d = a[i] - b[i]; if (d < 0) d = -d
        s = a[i] < 0 ? -a[i] : a[i]
        if (d > 1e-12 * (s > 1 ? s : 1)) bad = 1
      } }
    END { exit bad }'
}

# le A B: true when the number A <= B.
le() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a <= b) }'; }

# Deterministic pseudo-random sites in [0,1]^2 (Park-Miller: exact in the
# doubles awk computes with), one "x y" line each, %.6f so that the CLI's
# %.15g echo reproduces them exactly.
#   random_sites N SEED
random_sites() {
  awk -v n="$1" -v seed="$2" 'BEGIN {
    s = seed
    for (i = 0; i < n; i++) {
      s = (16807 * s) % 2147483647; x = s / 2147483647
      s = (16807 * s) % 2147483647; y = s / 2147483647
      printf "%.6f %.6f\n", x, y
    }
  }'
}

# with_values EXPR < SITES: append f = EXPR(x, y) as a third column.
with_values() { awk '{ x = $1; y = $2; printf "%s %s %.17g\n", $1, $2, ('"$1"') }'; }

# skip_without_data RELATIVE-PATH: exit 77 (skip) when shared data is absent.
skip_without_data() {
  if [ ! -e "$FROND_DATA/$1" ]; then
    echo "skipped: $FROND_DATA/$1 not found (set FROND_DATA)"
    exit 77
  fi
}

finish() {
  echo "$n_passed passed, $n_failed failed"
  [ "$n_failed" -eq 0 ] && exit 0
  exit 1
}
