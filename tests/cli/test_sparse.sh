#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# frond interp with the sparse solvers: cholmod and umfpack against the dense
# solvers on the same Wendland systems, the default support radius (shape
# auto -> density), the solver report, and the refusals.
. "$(dirname "$0")/common.sh"

have() { "$FROND" interp --help | grep -q "^ *$1  "; }
if ! have cholmod && ! have umfpack; then
  echo "SKIP: neither cholmod nor umfpack is built in" >&2
  exit 77
fi

random_sites 1500 2024 >"$TMP/sites.txt"
with_values 'exp(-((x-0.4)^2 + (y-0.6)^2) * 3) + 0.5*sin(3*x)' <"$TMP/sites.txt" >"$TMP/bump.txt"
random_sites 300 99 >"$TMP/q.txt"

# agree A B TOL: column 3 (and 4, 5) of two outputs agree to TOL relative.
agree() {
  paste -d ' ' "$1" "$2" | awk -v tol="$3" '
    { h = NF / 2; for (i = 3; i <= h; i++) { d = $i - $(i + h); if (d < 0) d = -d
        s = $(i + h) < 0 ? -$(i + h) : $(i + h); if (s > m) m = s; if (d > e) e = d } }
    END { exit !(e <= tol * (m > 1 ? m : 1)) }'
}

common=(interp --scheme rbf --kernel wendland-c2 --shape 0.12 --gradient)
if have cholmod; then
  expect_ok "cholmod fit" -- "$FROND" "${common[@]}" --degree -1 --solver cholmod "$TMP/bump.txt" "$TMP/q.txt"
  cp "$OUT" "$TMP/cholmod.out"
  expect_ok "dense cholesky fit" -- "$FROND" "${common[@]}" --degree -1 --solver cholesky "$TMP/bump.txt" "$TMP/q.txt"
  check "cholmod equals dense cholesky (values and gradients, 1e-9)" agree "$TMP/cholmod.out" "$OUT" 1e-9
  run "$FROND" "${common[@]}" --degree -1 --solver cholmod -v "$TMP/bump.txt" "$TMP/q.txt"
  check "-v reports the factor: CHOLMOD, the ordering, nonzeros and fill" \
    grep -Eq "solver cholmod: CHOLMOD (supernodal|simplicial), ordering geometric; matrix [0-9]+ entries, factor [0-9]+ entries \(fill [0-9.]+\)" "$ERR"
  expect_ok "cholmod with ordering metis" -- \
    "$FROND" "${common[@]}" --degree -1 --solver cholmod --option ordering=metis "$TMP/bump.txt" "$TMP/q.txt"
  check "any ordering gives the same surface" agree "$TMP/cholmod.out" "$OUT" 1e-9
  # the support radius by default: density (about 100 sites per support)
  run "$FROND" interp --scheme rbf --kernel wendland-c2 --degree -1 --solver cholmod -v "$TMP/bump.txt" "$TMP/q.txt"
  check "wendland on cholmod picks c by density" eval 'test "$STATUS" -eq 0 && grep -q "c 0\.1[0-9]*" "$ERR"'
  expect_fail "cholmod refuses a kernel without compact support" "no compact support" -- \
    "$FROND" interp --scheme rbf --kernel mq --solver cholmod "$TMP/bump.txt" "$TMP/q.txt"
  expect_fail "cholmod refuses polynomials (not SPD)" "positive definite" -- \
    "$FROND" interp --scheme rbf --kernel wendland-c2 --degree 1 --solver cholmod "$TMP/bump.txt" "$TMP/q.txt"
  expect_fail "an option of another back end" "petsc" -- \
    "$FROND" "${common[@]}" --degree -1 --solver cholmod --option petsc.rtol=1e-8 "$TMP/bump.txt" "$TMP/q.txt"
  expect_fail "ct-rbf-local's patches are dense" "dense patch systems" -- \
    "$FROND" interp --solver cholmod "$TMP/bump.txt" "$TMP/q.txt"
fi
if have umfpack; then
  for d in -1 1; do
    expect_ok "umfpack fit, degree $d" -- "$FROND" "${common[@]}" --degree "$d" --solver umfpack "$TMP/bump.txt" "$TMP/q.txt"
    cp "$OUT" "$TMP/umf.out"
    expect_ok "dense lu fit, degree $d" -- "$FROND" "${common[@]}" --degree "$d" --solver lu "$TMP/bump.txt" "$TMP/q.txt"
    check "umfpack equals dense lu, degree $d (1e-9)" agree "$TMP/umf.out" "$OUT" 1e-9
  done
  expect_fail "umfpack takes no ordering it does not have" "ordering" -- \
    "$FROND" "${common[@]}" --solver umfpack --option ordering=nesdis "$TMP/bump.txt" "$TMP/q.txt"
  # ct-rbf-global's global RBF may be sparse
  expect_ok "ct-rbf-global on umfpack" -- \
    "$FROND" interp --scheme ct-rbf-global --kernel wendland-c2 --shape 0.12 --solver umfpack "$TMP/bump.txt" "$TMP/q.txt"
fi
finish
