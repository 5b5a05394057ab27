#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# frond interp with --solver petsc, serially and on two MPI ranks: the
# distributed fits agree with the serial direct solvers, rank 0 alone writes
# one line per query in query order, PETSc options after -- take effect, and
# the failures are clean (one line, the right exit status, no PETSc banner).
# MPIEXEC comes from configure through the test environment; without it, or
# without the petsc solver, the test is skipped (exit 77).
. "$(dirname "$0")/common.sh"

random_sites 1000 2027 >"$TMP/sites.txt"
with_values 'exp(-((x-0.4)^2 + (y-0.6)^2) * 3) + 0.5*sin(3*x)' <"$TMP/sites.txt" >"$TMP/data.txt"
random_sites 250 41 >"$TMP/q.txt"
DATA=$TMP/data.txt
QUERY=$TMP/q.txt

# agree A B TOL: column 3 of two outputs agrees to TOL relative (to the
# largest |value|, at least 1).
agree() {
  paste -d ' ' "$1" "$2" | awk -v tol="$3" '
    { d = $3 - $6; if (d < 0) d = -d; s = $6 < 0 ? -$6 : $6; if (s > m) m = s; if (d > e) e = d }
    END { exit !(NR > 0 && e <= tol * (m > 1 ? m : 1)) }'
}
# in_query_order OUT: one line per query, with the query's own x y, in order
# (so no rank but one wrote, and nothing was written twice).
in_query_order() {
  [ "$(count_lines "$1")" -eq "$(count_lines "$QUERY")" ] &&
    paste -d ' ' "$QUERY" "$1" | awk '$1 != $3 || $2 != $4 || NF != 5 { bad = 1 } END { exit bad }'
}
# frond's own stderr lines (mpiexec adds its report of a failed rank)
frond_lines() { grep -c '^frond ' "$ERR"; }
no_petsc_banner() { ! grep -q 'PETSC ERROR\|PETSc Option Table' "$ERR"; }

# expect_ok_mpi DESC -- CMD...: expect_ok, and the output in query order.
expect_ok_mpi() {
  local desc=$1
  shift
  [ "${1-}" = "--" ] && shift
  expect_ok "$desc" -- "$@" || return 1
  check "$desc: one line per query, in query order" in_query_order "$OUT"
}

# compare DESC SERIAL-SOLVER TOL OPTIONS...: the 2-rank petsc fit against a
# serial direct solve of the same system.
compare() {
  local desc=$1 solver=$2 tol=$3
  shift 3
  expect_ok_mpi "$desc: 2 ranks" -- mpi2 "$FROND" interp "$@" --solver petsc "$DATA" "$QUERY" ||
    return
  cp "$OUT" "$TMP/petsc.out"
  expect_ok "$desc: serial $solver" -- "$FROND" interp "$@" --solver "$solver" "$DATA" "$QUERY" ||
    return
  check "$desc: petsc on 2 ranks equals $solver ($tol)" agree "$TMP/petsc.out" "$OUT" "$tol"
}

mq=(--scheme rbf --kernel mq --shape 0.05 --degree 0)
wendland=(--scheme rbf --kernel wendland-c2 --shape 0.1)
compare "dense mq" lu 1e-6 "${mq[@]}"
compare "sparse wendland-c2" cholesky 1e-6 "${wendland[@]}" --degree -1
compare "wendland-c2 with degree 1" lu 1e-6 "${wendland[@]}" --degree 1

# the options after -- reach the factorization's KSP (pc jacobi is not the
# default for this SPD system, so the report shows that they were read)
run mpi2 "$FROND" interp "${wendland[@]}" --degree -1 --solver petsc -v "$DATA" "$QUERY" \
  -- -frond_ksp_type cg -frond_pc_type jacobi
check "-- -frond_ksp_type cg: -v reports ksp cg" \
  eval 'test "$STATUS" -eq 0 && grep -q "solver petsc: PETSc ksp cg, pc jacobi, 2 ranks" "$ERR"'
check "-v is reported by rank 0 alone" eval 'test "$(grep -c "solver petsc:" "$ERR")" -eq 1'

# a bad PETSc type: exit 1, one line naming it, no PETSc banner, no crash
bogus=(interp "${wendland[@]}" --degree -1 --solver petsc --option petsc.ksp_type=bogus "$DATA"
  "$QUERY")
EXPECT_STATUS=1 expect_fail "petsc.ksp_type=bogus, serial" "bogus" -- "$FROND" "${bogus[@]}"
check "petsc.ksp_type=bogus, serial: no PETSc banner" no_petsc_banner
run mpi2 "$FROND" "${bogus[@]}"
check "petsc.ksp_type=bogus, 2 ranks: exit status 1" test "$STATUS" -eq 1
check "petsc.ksp_type=bogus, 2 ranks: stdout empty" test ! -s "$OUT"
check "petsc.ksp_type=bogus, 2 ranks: the error names the type" grep -q '^frond interp: .*bogus' "$ERR"
check "petsc.ksp_type=bogus, 2 ranks: one error line (got $(frond_lines))" \
  test "$(frond_lines)" -eq 1
check "petsc.ksp_type=bogus, 2 ranks: no PETSc banner" no_petsc_banner

# under MPI only rank 0 could read standard input: refused up front
"$MPIEXEC" -n 2 --oversubscribe "$FROND" interp "${mq[@]}" --solver petsc - "$QUERY" \
  <"$DATA" >"$OUT" 2>"$ERR"
STATUS=$?
check "DATA as - on 2 ranks: a usage error (exit 2)" test "$STATUS" -eq 2
check "DATA as - on 2 ranks: the message says why" grep -q 'give files, not -' "$ERR"

# PETSc options without the petsc solver: a usage error
EXPECT_STATUS=2 expect_fail "-- without --solver petsc" "need --solver petsc" -- \
  "$FROND" interp "${wendland[@]}" --degree -1 "$DATA" "$QUERY" -- -frond_ksp_type cg

# the petsc solver without mpiexec: one rank (MPI singleton)
expect_ok_mpi "serial petsc" -- "$FROND" interp "${mq[@]}" --solver petsc "$DATA" "$QUERY"
cp "$OUT" "$TMP/serial.out"
run "$FROND" interp "${mq[@]}" --solver lu "$DATA" "$QUERY"
check "serial petsc equals lu (1e-6)" agree "$TMP/serial.out" "$OUT" 1e-6
finish
