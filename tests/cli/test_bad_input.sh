#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# Bad input and bad command lines: every one must fail with a non-zero
# status that is not a signal, an empty stdout and one stderr line that
# names the file and line, or the reason.
. "$(dirname "$0")/common.sh"

D=$TMP
printf '0.5 0.5\n0.25 0.25\n' >"$D/q.txt"
printf '0 0 1\n1 0 2\n0 1 3\n1 1 4\n0.5 0.5 2.5\n' >"$D/good.txt"

# Data problems: status 1.
export EXPECT_STATUS=1

: >"$D/empty.txt"
expect_fail "empty file" "empty.txt: no data" -- "$FROND" interp "$D/empty.txt" "$D/q.txt"

printf '# only\n# comments\n\n   \n' >"$D/comments.txt"
expect_fail "only comments and blank lines" "comments.txt: no data" -- \
  "$FROND" interp "$D/comments.txt" "$D/q.txt"

printf '0 0 1\n1 0 2\n0 1 nan\n1 1 3\n' >"$D/nan.txt"
expect_fail "NaN value" "nan.txt:3" -- "$FROND" interp "$D/nan.txt" "$D/q.txt"
printf '0 0 1\n1 0 2\nNaN 1 3\n1 1 3\n' >"$D/nan-x.txt"
expect_fail "NaN coordinate" "nan-x.txt:3" -- "$FROND" interp "$D/nan-x.txt" "$D/q.txt"

printf '0 0 1\n1 0 inf\n0 1 3\n' >"$D/inf.txt"
expect_fail "Inf value" "inf.txt:2" -- "$FROND" interp "$D/inf.txt" "$D/q.txt"
printf '0 0 1\n1 0 2\n0 1 -Infinity\n' >"$D/ninf.txt"
expect_fail "-Infinity value" "ninf.txt:3" -- "$FROND" interp "$D/ninf.txt" "$D/q.txt"
printf '0 0 1\n1 0 1e999\n0 1 3\n' >"$D/overflow.txt"
expect_fail "a number that overflows to Inf" "overflow.txt:2" -- \
  "$FROND" interp "$D/overflow.txt" "$D/q.txt"

printf '0 0 1\n1 0 2\n0 1 3\n1 1 abc\n' >"$D/text.txt"
expect_fail "a text token" "text.txt:4" -- "$FROND" interp "$D/text.txt" "$D/q.txt"
printf '0 0 1\n1 0 2\n0 1 3x\n' >"$D/suffix.txt"
expect_fail "a number with trailing junk" "suffix.txt:3" -- \
  "$FROND" interp "$D/suffix.txt" "$D/q.txt"

printf '0 0\n1 0\n0 1\n' >"$D/two-cols.txt"
expect_fail "two columns where three are needed" "two-cols.txt:1" -- \
  "$FROND" interp "$D/two-cols.txt" "$D/q.txt"
expect_fail "three columns in a query file" "good.txt:1" -- \
  "$FROND" interp "$D/good.txt" "$D/good.txt"
printf '0.5 0.5\n0.2 nan\n' >"$D/q-nan.txt"
expect_fail "NaN in a query file" "q-nan.txt:2" -- "$FROND" interp "$D/good.txt" "$D/q-nan.txt"

printf '0 0 1\n1 0 2\n0 1 3 4\n1 1 4\n' >"$D/ragged.txt"
expect_fail "ragged rows (3 then 4 columns)" "ragged.txt:3" -- \
  "$FROND" interp "$D/ragged.txt" "$D/q.txt"

# Too few points: one site cannot drive Rippa's leave-one-out search, two
# sites cannot fix a linear polynomial part.
printf '0.5 0.5 1\n' >"$D/one.txt"
expect_fail "one site with the default (rippa) shape" "one.txt" -- \
  "$FROND" interp "$D/one.txt" "$D/q.txt"
printf '0 0 1\n1 1 2\n' >"$D/two-sites.txt"
expect_fail "two sites with --kernel tps --degree 1" "two-sites.txt" -- \
  "$FROND" interp --scheme rbf --kernel tps --degree 1 "$D/two-sites.txt" "$D/q.txt"
check "  ... and the message says why" grep -q "polynomial" "$ERR"
expect_fail "two sites for the default (triangulated) scheme" "needs 3 sites" -- \
  "$FROND" interp "$D/two-sites.txt" "$D/q.txt"

printf '0 0 1\n1 0 2\n0 1 3\n1 0 4\n' >"$D/dup.txt"
expect_fail "duplicate sites, named by line" "dup.txt" -- "$FROND" interp "$D/dup.txt" "$D/q.txt"
check "  ... and both lines are named" grep -q "lines 2 and 4" "$ERR"
printf '0 0 1\n1 1 2\n2 2 3\n3 3 4\n0.5 0.5 5\n' >"$D/collinear.txt"
expect_fail "collinear sites with --degree 1" "collinear" -- \
  "$FROND" interp --degree 1 "$D/collinear.txt" "$D/q.txt"
expect_fail "collinear sites with tps (degree 1 by default)" "collinear.txt" -- \
  "$FROND" interp --kernel tps "$D/collinear.txt" "$D/q.txt"
expect_fail "cholesky on a system that is not positive definite" "cholesky" -- \
  "$FROND" interp --scheme rbf --kernel mq --shape 0.5 --solver cholesky "$D/good.txt" "$D/q.txt"

{
  printf '0 0 1\n'
  head -c 300 /dev/urandom 2>/dev/null || awk 'BEGIN { for (i = 0; i < 300; i++) printf "%c", i }'
  printf '\0\001\002\n1 1 2\n'
} >"$D/junk.bin"
expect_fail "binary junk" "junk.bin" -- "$FROND" interp "$D/junk.bin" "$D/q.txt"
printf '0 0 1\n1 0 \0002\n' >"$D/nul.txt"
expect_fail "a NUL byte in a line" "nul.txt:2" -- "$FROND" interp "$D/nul.txt" "$D/q.txt"
check "  ... called binary data" grep -q "binary" "$ERR"

{
  echo "0 0 1"
  awk 'BEGIN { s = "1"; while (length(s) < 100000) s = s s; print substr(s, 1, 100000) }'
  echo "1 1 2"
} >"$D/long.txt"
expect_fail "a 100,000-character line" "long.txt:2" -- "$FROND" interp "$D/long.txt" "$D/q.txt"
{
  echo "0 0 1"
  awk 'BEGIN { s = "#"; while (length(s) < 100000) s = s s; print s }'
} >"$D/long-comment.txt"
expect_fail "a 100,000-character comment line" "long-comment.txt:2" -- \
  "$FROND" interp "$D/long-comment.txt" "$D/q.txt"

expect_fail "a missing DATA file" "nosuch.txt" -- "$FROND" interp "$D/nosuch.txt" "$D/q.txt"
expect_fail "a missing QUERY file" "noquery.txt" -- "$FROND" interp "$D/good.txt" "$D/noquery.txt"
expect_fail "a directory as DATA" "$D" -- "$FROND" interp "$D" "$D/q.txt"

EXPECT_STATUS=2 expect_fail "an unknown scheme" "unknown scheme 'pu-rbff'" -- \
  "$FROND" interp --scheme pu-rbff "$D/good.txt" "$D/q.txt"
# The optional back ends: listed by --help when built, else refused by name.
for s in cholmod umfpack petsc; do
  if "$FROND" interp --help | grep -q "^ *$s  "; then
    pass "$s is built in"
  else
    expect_fail "solver $s not built in" "solver '$s' is not built" -- \
      "$FROND" interp --scheme rbf --solver "$s" "$D/good.txt" "$D/q.txt"
  fi
done

# Wrong command lines: status 2.
export EXPECT_STATUS=2
expect_fail "--laplacian with a triangulation scheme" "--laplacian needs --scheme rbf" -- \
  "$FROND" interp --laplacian "$D/good.txt" "$D/q.txt"

expect_fail "an unknown kernel, with the valid names" "unknown kernel 'nosuch'" -- \
  "$FROND" interp --kernel nosuch "$D/good.txt" "$D/q.txt"
check "  ... listing mq and wendland-c6" grep -q "mq.*wendland-c6" "$ERR"
expect_fail "a negative c" "--shape: c must be positive, got -1" -- \
  "$FROND" interp --shape -1 "$D/good.txt" "$D/q.txt"
expect_fail "c = 0" "c must be positive, got 0" -- \
  "$FROND" interp --shape 0 "$D/good.txt" "$D/q.txt"
expect_fail "c = nan" "--shape" -- "$FROND" interp --shape nan "$D/good.txt" "$D/q.txt"
expect_fail "c = inf" "--shape" -- "$FROND" interp --shape inf "$D/good.txt" "$D/q.txt"
expect_fail "an unknown shape strategy" "unknown shape strategy 'nosuch'" -- \
  "$FROND" interp --shape nosuch "$D/good.txt" "$D/q.txt"
expect_fail "an unknown solver" "unknown solver 'nosuch'" -- \
  "$FROND" interp --solver nosuch "$D/good.txt" "$D/q.txt"
expect_fail "an unknown scheme" "unknown scheme 'nosuch'" -- \
  "$FROND" interp --scheme nosuch "$D/good.txt" "$D/q.txt"
expect_fail "--degree out of range" "--degree" -- \
  "$FROND" interp --degree 7 "$D/good.txt" "$D/q.txt"
expect_fail "PETSc options without the petsc solver" "need --solver petsc" -- \
  "$FROND" interp --scheme rbf "$D/good.txt" "$D/q.txt" -- -frond_ksp_type cg
expect_fail "--degree not an integer" "--degree" -- \
  "$FROND" interp --degree 1.5 "$D/good.txt" "$D/q.txt"
expect_fail "--norm l3" "--norm" -- "$FROND" interp --norm l3 "$D/good.txt" "$D/q.txt"
expect_fail "--tsvd-tol not a number" "--tsvd-tol" -- \
  "$FROND" interp --tsvd-tol 1e-x "$D/good.txt" "$D/q.txt"
expect_fail "--option without =" "KEY=VALUE" -- \
  "$FROND" interp --option shape "$D/good.txt" "$D/q.txt"
expect_fail "--option with an unknown key" "nosuch" -- \
  "$FROND" interp --option nosuch=1 "$D/good.txt" "$D/q.txt"
expect_fail "an unknown option" "unknown option '--bogus'" -- \
  "$FROND" interp --bogus "$D/good.txt" "$D/q.txt"
expect_fail "an unknown short option" "unknown option '-x'" -- \
  "$FROND" interp -x "$D/good.txt" "$D/q.txt"
expect_fail "a value for a flag" "takes no value" -- \
  "$FROND" interp --gradient=yes "$D/good.txt" "$D/q.txt"
expect_fail "an option without its value" "needs a value" -- "$FROND" interp --kernel
expect_fail "a missing QUERY argument" "missing QUERY" -- "$FROND" interp "$D/good.txt"
expect_fail "no arguments to interp" "missing DATA and QUERY" -- "$FROND" interp
expect_fail "a third positional argument" "unexpected argument" -- \
  "$FROND" interp "$D/good.txt" "$D/q.txt" "$D/q.txt"
expect_fail "DATA and QUERY both standard input" "standard input" -- \
  "$FROND" interp - -
expect_fail "an unknown subcommand" "unknown subcommand 'xyz' (try frond --help)" -- "$FROND" xyz
expect_fail "help for an unknown subcommand" "unknown subcommand 'xyz'" -- "$FROND" help xyz
expect_fail "an unknown top-level option" "unknown option '--bogus'" -- "$FROND" --bogus

# numbers out of range say so (not "unknown shape strategy"), one rule for tolerances
EXPECT_STATUS=2 expect_fail "a subnormal --shape" "below the smallest normal double" -- \
  "$FROND" interp --scheme rbf --shape 1e-320 "$D/good.txt" "$D/q.txt"
EXPECT_STATUS= expect_fail "a subnormal shape option" "not a positive normal double" -- \
  "$FROND" interp --scheme rbf --option shape=1e-320 "$D/good.txt" "$D/q.txt"
EXPECT_STATUS=2 expect_fail "--tsvd-tol 0" "in (0, 1)" -- \
  "$FROND" interp --scheme rbf --tsvd-tol 0 "$D/good.txt" "$D/q.txt"
EXPECT_STATUS=2 expect_fail "frond shape --tsvd-tol 0" "in (0, 1)" -- \
  "$FROND" shape --tsvd-tol 0 "$D/good.txt"

# No arguments at all: the usage goes to stderr (several lines, by design).
run "$FROND"
check "frond without arguments: status 2, usage on stderr, nothing on stdout" \
  eval 'test "$STATUS" -eq 2 && grep -q "^usage: frond" "$ERR" && test ! -s "$OUT"'

finish
