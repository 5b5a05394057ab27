#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# Build frond's libFuzzer targets with clang under ASan + UBSan and run each
# in turn (`make fuzz` calls this; see tests/fuzz/README.md).
#
#   run.sh SRCDIR BUILDDIR
#
# The library is configured and built again in BUILDDIR/_build-fuzz with
# clang and -fsanitize=fuzzer-no-link,address,undefined (static, without
# PETSc, Gmsh and OpenMP, which a fuzzer does not reach); each target
# tests/fuzz/fuzz_NAME.c is linked with -fsanitize=fuzzer against its
# lib/.libs/libfrond.a.  Nothing is written into SRCDIR: new inputs go to
# _build-fuzz/corpus/NAME, crash inputs to _build-fuzz/artifacts/.
#
# Environment:
#   FUZZ_RUNS=N       executions per target (default 2000)
#   FUZZ_SECONDS=S    seconds per target instead of a run count
#   FUZZ_TARGETS="a b"  the targets to run (default: all)
#   FUZZ_CC           the compiler (default: clang, else clang-14)
#   FUZZ_NICE         niceness of the fuzzers (default 10)
#   FUZZ_ARGS         more libFuzzer flags (e.g. -max_len=4096)
#   FUZZ_JOBS         make jobs for the library (default 2)
#   FUZZ_TIMEOUT      seconds one input may take before it counts as a hang (default 20)
set -euo pipefail

src=$(cd "${1:?usage: run.sh SRCDIR BUILDDIR}" && pwd)
build=$(cd "${2:?usage: run.sh SRCDIR BUILDDIR}" && pwd)
fb=$build/_build-fuzz
all_targets="points scan ply boundary triangles npy options interp"
targets=${FUZZ_TARGETS:-$all_targets}
runs=${FUZZ_RUNS:-2000}
seconds=${FUZZ_SECONDS:-}
niceness=${FUZZ_NICE:-10}

say() { printf 'fuzz: %s\n' "$*" >&2; }

cc=${FUZZ_CC:-}
if [ -z "$cc" ]; then
  for c in clang clang-14; do
    if command -v "$c" >/dev/null 2>&1; then cc=$c; break; fi
  done
fi
[ -n "$cc" ] || { say "clang not found (Debian: apt-get install clang libclang-rt-14-dev)"; exit 1; }
flags="-g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined"
echo 'int LLVMFuzzerTestOneInput(const unsigned char *d, unsigned long n) { return 0; }' >"$build/.fuzz-probe.c"
if ! "$cc" -fsanitize=fuzzer,address,undefined "$build/.fuzz-probe.c" -o "$build/.fuzz-probe" 2>/dev/null; then
  rm -f "$build/.fuzz-probe.c" "$build/.fuzz-probe"
  say "$cc cannot link -fsanitize=fuzzer (Debian: apt-get install libclang-rt-14-dev)"
  exit 1
fi
rm -f "$build/.fuzz-probe.c" "$build/.fuzz-probe"

# ---- the library, instrumented ------------------------------------------------
mkdir -p "$fb"
cd "$fb"
if [ ! -f config.status ] || [ "$src/configure" -nt config.status ]; then
  say "configuring $fb with $cc"
  # Gmsh would be dlopen'ed by the leaf options' checks: its ninety
  # libraries are not ours to fuzz.
  "$src/configure" CC="$cc" CFLAGS="$flags" --disable-shared --with-petsc=no --disable-openmp \
    ac_cv_header_gmshc_h=no >configure.out 2>&1 || { tail -n 30 configure.out >&2; exit 1; }
fi
say "building lib/libfrond.la"
nice -n "$niceness" make -s -j"${FUZZ_JOBS:-2}" lib/libfrond.la >make.out 2>&1 || { tail -n 30 make.out >&2; exit 1; }

# the libraries libfrond needs, as libtool recorded them
deplibs=$(sed -n "s/^dependency_libs='\(.*\)'$/\1/p" lib/libfrond.la)
linkflags=$(sed -n "s/^inherited_linker_flags='\(.*\)'$/\1/p" lib/libfrond.la)

# ---- the targets ------------------------------------------------------------------
mkdir -p tests/fuzz artifacts
for t in $targets; do
  [ -f "$src/tests/fuzz/fuzz_$t.c" ] || { say "no target '$t' (targets: $all_targets)"; exit 1; }
  bin=tests/fuzz/fuzz_$t
  if [ ! -x "$bin" ] || [ "$src/tests/fuzz/fuzz_$t.c" -nt "$bin" ] || [ "$src/tests/fuzz/fuzz_util.h" -nt "$bin" ] ||
     [ lib/.libs/libfrond.a -nt "$bin" ]; then
    say "linking $bin"
    # shellcheck disable=SC2086
    "$cc" $flags -fsanitize=fuzzer -I"$src/lib" -I"$fb/lib" "$src/tests/fuzz/fuzz_$t.c" lib/.libs/libfrond.a \
      $linkflags $deplibs -lm -o "$bin"
  fi
done

# ---- the runs ---------------------------------------------------------------------
if [ -n "$seconds" ]; then limit=(-max_total_time="$seconds"); what="$seconds s"
else limit=(-runs="$runs"); what="$runs runs"; fi
failed=""
for t in $targets; do
  corpus=corpus/$t
  mkdir -p "$corpus"
  dict=()
  case $t in
    scan | ply | boundary) dict=(-dict="$src/tests/fuzz/ply.dict") ;;
    options) dict=(-dict="$src/tests/fuzz/options.dict") ;;
  esac
  say "$t: $what"
  start=$(date +%s.%N)
  # The first corpus directory receives new inputs (the build tree's); the
  # seeds in the source tree are only read.  One worker, one thread of
  # OpenBLAS (OMP_NUM_THREADS for its OpenMP build): the machine is shared.
  set +e
  # shellcheck disable=SC2086
  OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1} \
    UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
    nice -n "$niceness" "tests/fuzz/fuzz_$t" "${limit[@]}" "${dict[@]}" \
    -artifact_prefix="$fb/artifacts/$t-" -timeout=${FUZZ_TIMEOUT:-20} -rss_limit_mb=2048 \
    -print_final_stats=1 ${FUZZ_ARGS:-} "$corpus" "$src/tests/fuzz/corpus/$t" >"$t.log" 2>&1
  rc=$?
  set -e
  end=$(date +%s.%N)
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$t.log" | tail -n 1)
  secs=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }')
  if [ $rc -eq 0 ]; then
    say "$t: ok, ${execs:-?} executions in $secs s"
  else
    say "$t: FAILED (exit $rc) after ${execs:-?} executions in $secs s; log $fb/$t.log:"
    grep -E -A12 '^==[0-9]+==ERROR|runtime error|fuzz invariant failed|^SUMMARY|Test unit written' "$t.log" | head -n 40 >&2 || tail -n 40 "$t.log" >&2
    failed="$failed $t"
  fi
done
if [ -n "$failed" ]; then
  say "failed:$failed (crash inputs in $fb/artifacts/; reproduce: $fb/tests/fuzz/fuzz_NAME FILE)"
  exit 1
fi
say "all targets passed"
