#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# frond shape: Franke's and Hardy's formulas on sites with known geometry,
# Rippa's search and its cost curve, input forms, help.
. "$(dirname "$0")/common.sh"

# last_token FILE: the last field of the first line (the contract: c is last).
last_token() { awk 'NR == 1 { print $NF }' "$1"; }

# near A B TOL: |A - B| <= TOL.
near() {
  awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= t) }'
}

# ---- franke: c = 1.25 D / sqrt(n), D the minimal enclosing circle's diameter --------
printf '0 0\n1 0\n0 1\n1 1\n' >"$TMP/corners.txt"
FRANKE=$(awk 'BEGIN { printf "%.15g", 1.25 * sqrt(2) / 2 }')
if expect_ok "franke on the unit square's corners" -- \
  "$FROND" shape --strategy franke "$TMP/corners.txt"; then
  check "franke prints 'franke c C' on one line" \
    eval 'test "$(count_lines "$OUT")" -eq 1 && grep -Eq "^franke c [0-9.e+-]+$" "$OUT"'
  c=$(last_token "$OUT")
  check "franke: c = 1.25 sqrt(2) / 2 = $FRANKE (got $c)" near "$c" "$FRANKE" 1e-12
fi
# The same sites with values, with commas: the value column is not needed
# but must not get in the way.
printf '0,0,5\n1,0,6\n0,1,7\n1,1,8\n' >"$TMP/corners3.txt"
if expect_ok "franke accepts x y f rows" -- "$FROND" shape --strategy franke "$TMP/corners3.txt"
then
  c=$(last_token "$OUT")
  check "franke on x y f rows gives the same c ($c)" near "$c" "$FRANKE" 1e-12
fi
# A diameter set by three points: the circle through an equilateral triangle
# of side 1 has radius 1/sqrt(3); n = 3.
printf '0 0\n1 0\n0.5 %s\n0.5 0.3\n' "$(awk 'BEGIN { printf "%.17g", sqrt(3) / 2 }')" \
  >"$TMP/triangle.txt"
if expect_ok "franke on an equilateral triangle plus an inner point" -- \
  "$FROND" shape --strategy franke "$TMP/triangle.txt"; then
  c=$(last_token "$OUT")
  want=$(awk 'BEGIN { printf "%.15g", 1.25 * 2 / sqrt(3) / sqrt(4) }')
  check "franke: c = 1.25 (2/sqrt(3)) / 2 = $want (got $c)" near "$c" "$want" 1e-12
fi
if expect_ok "franke from standard input" -- \
  bash -c '"$FROND" shape --strategy franke - <"$1"' _ "$TMP/corners.txt"; then
  c=$(last_token "$OUT")
  check "franke from a pipe gives the same c ($c)" near "$c" "$FRANKE" 1e-12
fi

# ---- hardy: c = 0.815 d, d the mean nearest-neighbour distance -----------------------
for i in 0 1 2; do for j in 0 1 2; do echo "$i $j"; done; done >"$TMP/grid.txt"
if expect_ok "hardy on a 3x3 unit grid" -- "$FROND" shape --strategy hardy "$TMP/grid.txt"; then
  check "hardy prints 'hardy c C'" grep -Eq "^hardy c [0-9.e+-]+$" "$OUT"
  c=$(last_token "$OUT")
  check "hardy: mean NN distance 1 gives c = 0.815 (got $c)" near "$c" 0.815 1e-12
fi
awk '{ print 0.5 * $1, 0.5 * $2, $1 + $2 }' "$TMP/grid.txt" >"$TMP/grid-half.txt"
if expect_ok "hardy on a 3x3 grid of spacing 0.5, with values" -- \
  "$FROND" shape --strategy hardy "$TMP/grid-half.txt"; then
  c=$(last_token "$OUT")
  check "hardy scales with the spacing: c = 0.4075 (got $c)" near "$c" 0.4075 1e-12
fi

# ---- rippa ------------------------------------------------------------------------------
random_sites 100 2024 | with_values 'exp(-((x-0.4)^2 + (y-0.6)^2) * 3) + 0.5*sin(3*x)' \
  >"$TMP/bump.txt"
if expect_ok "rippa with a cost curve" -- \
  "$FROND" shape --strategy rippa --curve "$TMP/curve.txt" "$TMP/bump.txt"; then
  check "rippa prints 'rippa mq cost X c C'" \
    grep -Eq "^rippa mq cost [0-9.e+-]+ c [0-9.e+-]+$" "$OUT"
  c=$(last_token "$OUT")
  check "rippa: c is positive ($c)" awk -v c="$c" 'BEGIN { exit !(c > 0) }'
  check "--curve wrote at least 10 lines" test "$(count_lines "$TMP/curve.txt")" -ge 10
  check "--curve lines are two positive numbers, c increasing" awk '
    NF != 2 || !($1 > 0) || !($2 >= 0) || (NR > 1 && $1 < prev) { bad = 1 } { prev = $1 }
    END { exit bad || NR == 0 }' "$TMP/curve.txt"
  check "the chosen c lies within the sampled range" awk -v c="$c" '
    NR == 1 { lo = $1 } { hi = $1 } END { exit !(c >= lo && c <= hi) }' "$TMP/curve.txt"
  cost=$(awk '{ print $4 }' "$OUT")
  check "no sampled cost is clearly below the reported minimum ($cost)" awk -v m="$cost" '
    $2 < m * (1 - 1e-6) { bad = 1 } END { exit bad }' "$TMP/curve.txt"
fi
if expect_ok "rippa is the default strategy" -- "$FROND" shape "$TMP/bump.txt"; then
  check "the default prints a rippa line" grep -q "^rippa mq cost" "$OUT"
fi
if expect_ok "rippa with --kernel gaussian --norm l2 --degree 1" -- \
  "$FROND" shape --strategy rippa --kernel gaussian --norm l2 --degree 1 "$TMP/bump.txt"; then
  check "rippa names the kernel it tuned" grep -q "^rippa gaussian cost" "$OUT"
fi
if expect_ok "rippa on an interval whose end is the minimum" -- \
  "$FROND" shape --cmin 0.001 --cmax 0.002 "$TMP/bump.txt"; then
  check "  warns once, naming this command's flags" eval \
    'test "$(grep -c warning "$ERR")" -eq 1 && grep -q -- "--cmin and --cmax" "$ERR" && ! grep -q "rippa.cmin" "$ERR"'
fi
if expect_ok "rippa within --cmin 0.05 --cmax 0.5" -- \
  "$FROND" shape --cmin 0.05 --cmax 0.5 "$TMP/bump.txt"; then
  c=$(last_token "$OUT")
  check "rippa keeps c within [0.05, 0.5] ($c)" \
    awk -v c="$c" 'BEGIN { exit !(c >= 0.05 * (1 - 1e-9) && c <= 0.5 * (1 + 1e-9)) }'
fi
expect_ok "rippa with --solver lu" -- "$FROND" shape --solver lu "$TMP/bump.txt"
expect_ok "franke ignores the rippa-only --kernel" -- \
  "$FROND" shape --strategy franke --kernel gaussian "$TMP/bump.txt"

# ---- errors particular to shape -------------------------------------------------------------
EXPECT_STATUS=2 expect_fail "--curve with franke is a usage error" "--curve" -- \
  "$FROND" shape --strategy franke --curve "$TMP/c.txt" "$TMP/corners.txt"
EXPECT_STATUS=2 expect_fail "unknown strategy" "unknown strategy 'nosuch'" -- \
  "$FROND" shape --strategy nosuch "$TMP/corners.txt"
EXPECT_STATUS=2 expect_fail "rippa with a kernel without c" "tps" -- \
  "$FROND" shape --kernel tps "$TMP/bump.txt"
EXPECT_STATUS=1 expect_fail "rippa needs values" "corners.txt" -- \
  "$FROND" shape --strategy rippa "$TMP/corners.txt"
EXPECT_STATUS=2 expect_fail "--cmin without --cmax" "--cmin and --cmax" -- \
  "$FROND" shape --cmin 0.1 "$TMP/bump.txt"
EXPECT_STATUS=2 expect_fail "--cmin above --cmax" "--cmin must be below --cmax" -- \
  "$FROND" shape --cmin 1 --cmax 0.1 "$TMP/bump.txt"
EXPECT_STATUS=2 expect_fail "negative --cmin" "--cmin must be a positive number" -- \
  "$FROND" shape --cmin -1 --cmax 1 "$TMP/bump.txt"
printf '0 0\n0 0\n1 1\n' >"$TMP/dup-xy.txt"
EXPECT_STATUS=1 expect_fail "hardy with coincident sites" "dup-xy.txt" -- \
  "$FROND" shape --strategy hardy "$TMP/dup-xy.txt"
echo "0 0" >"$TMP/one.txt"
EXPECT_STATUS=1 expect_fail "hardy on one site" "one.txt" -- \
  "$FROND" shape --strategy hardy "$TMP/one.txt"
EXPECT_STATUS=1 expect_fail "franke on a missing file" "nosuch.txt" -- \
  "$FROND" shape --strategy franke "$TMP/nosuch.txt"
EXPECT_STATUS=2 expect_fail "shape without DATA" "missing DATA" -- "$FROND" shape

# ---- help --------------------------------------------------------------------------------------
run "$FROND" shape --help
check "shape --help exits 0 with usage on stdout" \
  eval 'test "$STATUS" -eq 0 && grep -q "^usage: frond shape" "$OUT" && test ! -s "$ERR"'
check "shape --help lists the strategies" \
  eval 'grep -qw rippa "$OUT" && grep -qw franke "$OUT" && grep -qw hardy "$OUT"'
run "$FROND" help shape
check "frond help shape is shape --help" \
  eval 'test "$STATUS" -eq 0 && grep -q "^usage: frond shape" "$OUT"'

finish
