#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# Run frond's benchmarks and write doc/benchmarks.md.
#
#   bench/run_bench.sh            the full run (about a quarter of an hour; n = 8000
#                                 needs ~1-2 GB)
#   bench/run_bench.sh --quick    small sizes, to check the script; prints to stdout
#                                 unless OUT is set
#   bench/run_bench.sh --ct-only  rerun only the Clough-Tocher benchmarks and keep
#                                 the RBF sections of the current page verbatim
#
# The sections other scripts write between markers (bench/sparse_vs_scipy.py
# and bench/solvers.py, hours of running, and bench/pu_vs_scipy.py) are kept
# verbatim from the current page.
#
# Environment: BUILD (default: ../_build beside this script), OUT (default
# doc/benchmarks.md), PAGE (the page --ct-only takes the RBF sections from;
# default doc/benchmarks.md), PYTHON (default /usr/bin/python3: Debian's numpy
# and scipy).
# Speed is compared with the peer in one run and reported as ratios; the
# machine is shared and noisy, and no number here is an assertion.
set -eu

HERE=$(cd "$(dirname "$0")" && pwd)
SRC=$(dirname "$HERE")
BUILD=${BUILD:-"$(dirname "$0")/../_build"}
BUILD=$(cd "$BUILD" && pwd)
PYTHON=${PYTHON:-/usr/bin/python3}

QUICK=0
CT_ONLY=0
for arg in "$@"; do
  case $arg in
    --quick) QUICK=1 ;;
    --ct-only) CT_ONLY=1 ;;
    -h | --help) sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "run_bench.sh: unknown argument '$arg'" >&2; exit 2 ;;
  esac
done
PAGE=${PAGE:-"$SRC/doc/benchmarks.md"}
if [ "$QUICK" = 1 ]; then
  SCIPY_ARGS="--sizes 500 1000 --queries 20000 --repeat 1"
  DENSE_ARGS="-m 20000 -r 1 500 1000"
  CT_ARGS="--sites 5000 --queries 20000 --repeat 1"
  BENCH_CT_ARGS="-m 100000 10000 30000"
  OUT=${OUT:-/dev/stdout}
else
  SCIPY_ARGS=""
  DENSE_ARGS=""
  CT_ARGS=""
  BENCH_CT_ARGS=""
  OUT=${OUT:-"$PAGE"}
fi

# --ct-only: the RBF part of the current page, kept verbatim.  It runs from
# the "rbf-sections" marker (or, on a page without markers, the first "## "
# heading) to the "ct-sections" marker or the end; a page from a full run
# also gives the run description above it (its bullets), so that the RBF
# numbers keep their provenance.
if [ "$CT_ONLY" = 1 ]; then
  if [ ! -s "$PAGE" ]; then
    echo "run_bench.sh: --ct-only needs an existing $PAGE" >&2
    exit 2
  fi
  RBF_KEPT=$(mktemp "${TMPDIR:-/tmp}/frond-bench-rbf.XXXXXX")
  awk '
    /^<!-- ct-sections -->/ { exit }
    /^<!-- rbf-sections -->/ { inblock = 1; next }
    !inblock && !marked && /^## / { inblock = 1 }
    /^<!-- run: / { marked = 1; full = ($0 ~ /full/) }
    !inblock && /^- / && (full || !marked) { head = head $0 "\n" }
    inblock { body = body $0 "\n" }
    END {
      if (head != "") printf "## Run of the RBF sections\n\nKept verbatim by `bench/run_bench.sh --ct-only` from the page of an earlier full run, which was:\n\n%s\n", head
      printf "%s", body
    }' "$PAGE" > "$RBF_KEPT"
  if ! grep -q '^## frond vs scipy RBFInterpolator' "$RBF_KEPT"; then
    echo "run_bench.sh: no RBF sections found in $PAGE" >&2
    rm -f "$RBF_KEPT"
    exit 1
  fi
fi

if [ "$CT_ONLY" = 1 ]; then
  make -C "$BUILD" -j2 cli/frond bench/bench_ct >&2
else
  make -C "$BUILD" -j2 cli/frond bench/bench_dense bench/bench_ct >&2
fi
# What was built: the commit and the sources that differ from it, read now.
commit=$(git -C "$SRC" rev-parse --short HEAD 2>/dev/null || echo unknown)
changed=$(git -C "$SRC" status --porcelain 2>/dev/null |
  awk '$2 ~ /^(lib|cli|configure.ac|Makefile.am)/ { printf "%s%s", sep, $2; sep = ", " }')
if [ -n "$changed" ]; then
  commit="$commit, with uncommitted changes to $changed"
fi

load0=$(cut -d' ' -f1-3 /proc/loadavg 2> /dev/null || echo unknown)
TMP=$(mktemp -d "${TMPDIR:-/tmp}/frond-bench.XXXXXX")
trap 'rm -rf "$TMP" ${RBF_KEPT:+"$RBF_KEPT"}' EXIT INT TERM

# Run from a snapshot of the build, so that a rebuild in $BUILD while the
# benchmark runs (a shared tree) cannot change the programs half-way, and so
# that the real programs run rather than libtool's wrapper scripts (whose
# shell start-up is no part of frond).
mkdir -p "$TMP/bin" "$TMP/lib"
snap() { # snap NAME DIR: the real program behind $BUILD/DIR/NAME
  if [ -x "$BUILD/$2/.libs/$1" ]; then cp -p "$BUILD/$2/.libs/$1" "$TMP/bin/$1"
  else cp -p "$BUILD/$2/$1" "$TMP/bin/$1"; fi
}
snap frond cli
[ "$CT_ONLY" = 1 ] || snap bench_dense bench
snap bench_ct bench
if ls "$BUILD"/lib/.libs/libfrond.so* > /dev/null 2>&1; then
  cp -pP "$BUILD"/lib/.libs/libfrond.so* "$TMP/lib/"
fi
newest=$(ls -t "$TMP/bin/frond" "$TMP/lib"/libfrond.so* 2> /dev/null | head -n 1)
LD_LIBRARY_PATH="$TMP/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export LD_LIBRARY_PATH
built=$(date -u -r "$newest" '+%Y-%m-%d %H:%M:%S UTC')

if [ "$CT_ONLY" = 0 ]; then
  echo "== rbf_vs_scipy.py $SCIPY_ARGS" >&2
  # shellcheck disable=SC2086  # the argument lists are meant to split
  "$PYTHON" "$HERE/rbf_vs_scipy.py" --frond "$TMP/bin/frond" --label "_build/cli/frond (a copy)" \
    --markdown "$TMP/scipy.md" $SCIPY_ARGS >&2 || status=$?
  if [ ! -s "$TMP/scipy.md" ]; then
    echo "run_bench.sh: rbf_vs_scipy.py failed" >&2
    exit 1
  fi
  [ "${status:-0}" = 0 ] || failed="rbf_vs_scipy.py (exit $status)"
  echo "== bench_dense $DENSE_ARGS" >&2
  # shellcheck disable=SC2086
  "$TMP/bin/bench_dense" $DENSE_ARGS > "$TMP/dense.md"
  cat "$TMP/dense.md" >&2
fi

echo "== ct_vs_scipy.py $CT_ARGS" >&2
status=0
# shellcheck disable=SC2086
"$PYTHON" "$HERE/ct_vs_scipy.py" --frond "$TMP/bin/frond" --label "_build/cli/frond (a copy)" \
  --markdown "$TMP/ct.md" $CT_ARGS >&2 || status=$?
if [ ! -s "$TMP/ct.md" ]; then
  echo "run_bench.sh: ct_vs_scipy.py failed" >&2
  exit 1
fi
[ "$status" = 0 ] || failed="${failed:+$failed, }ct_vs_scipy.py (exit $status)"
echo "== bench_ct $BENCH_CT_ARGS" >&2
status=0
# shellcheck disable=SC2086
"$TMP/bin/bench_ct" $BENCH_CT_ARGS > "$TMP/bench_ct.md" || status=$?
cat "$TMP/bench_ct.md" >&2
[ "$status" = 0 ] || failed="${failed:+$failed, }bench_ct (exit $status)"

load1=$(cut -d' ' -f1-3 /proc/loadavg 2> /dev/null || echo unknown)
cpu=$(sed -n 's/^model name[[:space:]]*:[[:space:]]*//p' /proc/cpuinfo | head -n 1)
{
  echo "# frond benchmarks"
  echo
  if [ "$CT_ONLY" = 1 ]; then
    echo "Generated by \`bench/run_bench.sh --ct-only\`: every number in the Clough-Tocher sections"
    echo "was measured by that run, described below; the RBF sections were kept verbatim from an"
    echo "earlier full run, described under \"Run of the RBF sections\"."
  else
    echo "Generated by \`bench/run_bench.sh\`; every number below was measured by that run."
  fi
  echo "To reproduce, from the source tree after building in \`_build\`:"
  echo
  echo '```'
  echo "bench/run_bench.sh"
  echo '```'
  echo
  if [ "$CT_ONLY" = 1 ]; then echo "<!-- run: ct-only -->"; else echo "<!-- run: full -->"; fi
  echo
  echo "- date: $(date -u '+%Y-%m-%d %H:%M UTC')"
  echo "- source: commit $commit; built $built"
  echo "- machine: ${cpu:-unknown CPU}, nproc $(nproc), $(uname -sr)"
  if [ "$CT_ONLY" = 1 ]; then progs="frond and bench_ct"; else progs="frond, bench_dense and bench_ct"; fi
  echo "- $progs run as copies of the built programs taken at the start of the" \
    "run (the programs themselves, not libtool's wrapper scripts)"
  echo "- OPENBLAS_NUM_THREADS: ${OPENBLAS_NUM_THREADS:-unset (OpenBLAS uses every core)}," \
    "OMP_NUM_THREADS: ${OMP_NUM_THREADS:-unset}, OPENBLAS_CORETYPE: ${OPENBLAS_CORETYPE:-unset}"
  echo "- load average (1, 5, 15 min) at the start: $load0; at the end: $load1"
  echo "- the machine is shared and its timings are noisy: compare the ratios within a row," \
    "measured in the same run, rather than seconds across runs"
  echo
  echo "<!-- rbf-sections -->"
  if [ "$CT_ONLY" = 1 ]; then
    cat "$RBF_KEPT"
  else
    cat "$TMP/scipy.md"
    echo
    echo "## frond's dense fit against LAPACK, and evaluation throughput"
    echo
    echo "Command: \`bench/bench_dense${DENSE_ARGS:+ $DENSE_ARGS}\` (sizes default to 1000 2000 4000, 100000 queries," \
      "minimum of 3 runs). The fit row compares \`frond_rbf_fit\` (mq, fixed Franke c, lu, degree 0:" \
      "checks, assembly, factorization, condition estimate, solve) with \`dgetrf\` alone on the same" \
      "(n+1)x(n+1) matrix assembled by the benchmark; coef rel diff compares frond's RBF" \
      "coefficients with the benchmark's own \`dgetrs\` solution. Mevals/s = m n / time / 1e6; the" \
      "fused loop is the benchmark's plain single-threaded double loop over frond's coefficients."
    echo
    cat "$TMP/dense.md"
    echo
  fi
  echo "<!-- ct-sections -->"
  cat "$TMP/ct.md"
  echo
  echo "## Clough-Tocher scaling through the library API"
  echo
  echo "Command: \`bench/bench_ct${BENCH_CT_ARGS:+ $BENCH_CT_ARGS}\` (sizes default to 10^4, 3x10^4, 10^5," \
    "3x10^5, 10^6 sites uniform in the unit square with Franke's function; 10^6 queries uniform in" \
    "the unit square in random order). Delaunay = \`frond_mesh_delaunay\` (incremental); locator =" \
    "\`frond_locator_create\`; fit = \`frond_interp_fit\` (Delaunay, locator, gradient estimate," \
    "CT elements); fit_mesh = \`frond_interp_fit_mesh\` on the benchmark's own Delaunay mesh" \
    "(everything but the Delaunay). ct-rbf-local runs with its defaults (mq, Rippa c, tsvd) and" \
    "OpenBLAS on one thread, as the CLI runs it. Evaluation is \`frond_interp_eval\` on the" \
    "ct-rbf-local fit on all OpenMP threads and, with \`omp_set_num_threads(1)\` around the call, on" \
    "one; Mq/s/thread = queries / time / threads / 1e6. Build times are the minimum of 2 runs for" \
    "n <= 10^5 and one run above; evaluation times the minimum of 2. RMS errors are over the" \
    "queries inside the hull and, for interior, in [0.05, 0.95]^2."
  echo
  cat "$TMP/bench_ct.md"
} > "$TMP/benchmarks.md"
# the sections other scripts write between markers (solvers, pu_vs_scipy),
# kept verbatim from the current page (see the top)
if [ -s "$PAGE" ]; then
  awk '/^<!-- [a-z_]+ begin -->/ { keep = 1 }
       keep { print }
       /^<!-- [a-z_]+ end -->/ { keep = 0; print "" }' "$PAGE" > "$TMP/solvers.md"
  if [ -s "$TMP/solvers.md" ]; then
    { echo; cat "$TMP/solvers.md"; } >> "$TMP/benchmarks.md"
  fi
fi
if [ -n "${failed:-}" ]; then
  # frond and scipy disagree, or a check failed: that is no benchmark, and
  # the last good page stays as it is.
  cat "$TMP/benchmarks.md" >&2
  echo "run_bench.sh: $failed failed; $OUT left unchanged" >&2
  exit 1
fi
cat "$TMP/benchmarks.md" > "$OUT"
[ "$OUT" = /dev/stdout ] || echo "wrote $OUT" >&2
