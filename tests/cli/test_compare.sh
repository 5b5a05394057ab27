#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# frond compare: every scheme's row is there, the numbers are sane (the
# global hybrid beats piecewise linear on Franke's function, triangulated
# schemes are measured inside the hull only), holdout mode, --schemes,
# --markdown, failed rows, and the one-line errors.
. "$(dirname "$0")/common.sh"

ROWS="ct-rbf-local ct-rbf-global ct-nielson ct-lsq linear rbf_mq rbf_tps rbf_phs3"
NROWS=9

random_sites 100 4242 >"$TMP/sites.txt"
with_values 'sin(3*x) + cos(2*y) + x*y' <"$TMP/sites.txt" >"$TMP/xyf.txt"

# field ROW COL FILE: column COL of the row ROW ("rbf_mq" for "rbf mq": the
# rbf rows' names are two words, and COL counts from the first number).
field() {
  local name=${1/_/ }
  awk -v name="$name" -v col="$2" '
    !/^#/ { nw = split(name, w, " "); hit = 1
            for (i = 1; i <= nw; i++) if ($i != w[i]) hit = 0
            if (hit && $(nw + 1) != "failed:") { print $(nw + col - 1); exit } }' "$3"
}

# ---- --function: Franke's function, errors on the 33x33 grid ----------------------
if expect_ok "--function 1 on 100 random sites" -- \
  "$FROND" compare --function 1 "$TMP/sites.txt"; then
  cp "$OUT" "$TMP/f1.txt"
  for r in $ROWS; do
    check "  row ${r/_/ } is present with numbers" test -n "$(field "$r" 2 "$TMP/f1.txt")"
  done
  check "  one header line, one column line and $NROWS rows" test "$(count_lines "$OUT")" -eq $((NROWS + 2))
  check "  no row failed" eval '! grep -q "failed:" "$OUT"'
  glob=$(field ct-rbf-global 4 "$TMP/f1.txt")
  lin=$(field linear 4 "$TMP/f1.txt")
  check "  ct-rbf-global's SSE/SSM ($glob) is below linear's ($lin)" \
    awk -v a="$glob" -v b="$lin" 'BEGIN { exit !(a < b) }'
  for r in rbf_mq rbf_tps rbf_phs3; do
    check "  ${r/_/ } is tested at all 1089 grid points" test "$(field "$r" 5 "$TMP/f1.txt")" -eq 1089
  done
  # random sites never reach the square's corners: fewer points inside the hull
  hull=$(field linear 5 "$TMP/f1.txt")
  check "  linear is tested inside the hull only ($hull of 1089 points)" \
    eval 'test "$hull" -lt 1089 && test "$hull" -gt 500'
  for r in ct-rbf-local ct-rbf-global ct-nielson ct-lsq; do
    check "  $r is tested at the same $hull points" test "$(field "$r" 5 "$TMP/f1.txt")" -eq "$hull"
  done
  check "  errors are ordered: max >= mean abs > 0" \
    awk -v a="$(field ct-lsq 2 "$TMP/f1.txt")" -v b="$(field ct-lsq 3 "$TMP/f1.txt")" \
    'BEGIN { exit !(a >= b && b > 0) }'
fi

# DATA's own values are replaced: x y f data gives the same errors as x y data.
if expect_ok "--function 1 on x y f data" -- "$FROND" compare --function 1 "$TMP/xyf.txt"; then
  cut -c 1-70 "$OUT" | tail -n +2 >"$TMP/a.txt"
  cut -c 1-70 "$TMP/f1.txt" | tail -n +2 >"$TMP/b.txt"
  check "  the same errors as from the sites alone" cmp -s "$TMP/a.txt" "$TMP/b.txt"
fi
if expect_ok "--function 7 from standard input" -- \
  sh -c '"$FROND" compare --function 7 --schemes linear - <"$1"' sh "$TMP/sites.txt"; then
  check "  one row" test "$(count_lines "$OUT")" -eq 3
fi

# ---- --holdout -------------------------------------------------------------------------
if expect_ok "holdout mode (the default) on x y f data" -- "$FROND" compare "$TMP/xyf.txt"; then
  cp "$OUT" "$TMP/h1.txt"
  check "  the header says 20 of 100 held out" grep -q "20 of 100 points held out" "$OUT"
  for r in $ROWS; do
    check "  row ${r/_/ } is present with numbers" test -n "$(field "$r" 2 "$TMP/h1.txt")"
  done
  check "  rbf mq is tested at the 20 held-out points" test "$(field rbf_mq 5 "$TMP/h1.txt")" -eq 20
  check "  linear at those inside the hull of the others" \
    eval 'test "$(field linear 5 "$TMP/h1.txt")" -le 20 && test "$(field linear 5 "$TMP/h1.txt")" -ge 1'
fi
run "$FROND" compare --holdout 0.2 --seed 1 "$TMP/xyf.txt"
check "the held-out subset is deterministic (--seed 1 is the default)" \
  eval 'test "$(cut -c 1-70 "$OUT")" = "$(cut -c 1-70 "$TMP/h1.txt")"'
run "$FROND" compare --seed 2 --schemes rbf-mq "$TMP/xyf.txt"
check "another seed holds out other points" \
  eval 'test "$(field rbf_mq 2 "$OUT")" != "$(field rbf_mq 2 "$TMP/h1.txt")"'
if expect_ok "--holdout 0.5" -- "$FROND" compare --holdout 0.5 --schemes rbf-tps "$TMP/xyf.txt"; then
  check "  50 points tested" test "$(field rbf_tps 5 "$OUT")" -eq 50
fi

# ---- --schemes and --markdown ---------------------------------------------------------------
if expect_ok "--schemes ct-nielson,rbf" -- \
  "$FROND" compare --function 2 --schemes ct-nielson,rbf "$TMP/sites.txt"; then
  check "  four rows, in the order asked" \
    test "$(awk 'NR > 2 { printf "%s%s;", $1, ($1 == "rbf" ? " " $2 : "") }' "$OUT")" = \
    "ct-nielson;rbf mq;rbf tps;rbf phs3;"
fi
if expect_ok "--schemes 'rbf tps',linear,linear" -- \
  "$FROND" compare --function 2 --schemes "rbf tps,linear,linear" "$TMP/sites.txt"; then
  check "  two rows (repeats run once)" test "$(count_lines "$OUT")" -eq 4
fi
if expect_ok "--markdown" -- "$FROND" compare --function 1 --markdown "$TMP/sites.txt"; then
  check "  a table: a header, a rule and one '|' row per scheme" \
    test "$(grep -c '^|.*|$' "$OUT")" -eq $((NROWS + 2))
  check "  the rule row" grep -q '^|---|' "$OUT"
  check "  every row has 7 cells" \
    eval "grep '^|' \"\$OUT\" | awk -F'|' 'NF != 9 { bad = 1 } END { exit bad }'"
  check "  the same rows as the plain table" grep -q '^| rbf phs3 | [0-9]' "$OUT"
fi
if run "$FROND" compare --function 1 -v --schemes linear,ct-lsq "$TMP/sites.txt" &&
  [ "$STATUS" -eq 0 ]; then
  check "--verbose: one stderr line per scheme" test "$(grep -c '^frond compare: \[' "$ERR")" -eq 2
else
  fail "--verbose runs" "exit status $STATUS"
fi

# ---- failures ------------------------------------------------------------------------------------
# Collinear sites: the triangulations fail, their rows say so, the rest runs.
printf '0 0\n0.25 0.25\n0.5 0.5\n0.75 0.75\n1 1\n' >"$TMP/line.txt"
if expect_ok "a failed scheme shows in its row" -- \
  "$FROND" compare --function 4 --schemes linear,rbf-mq "$TMP/line.txt"; then
  check "  linear: failed: ... collinear" grep -q '^linear  *failed: .*collinear' "$OUT"
  check "  rbf mq still ran" test -n "$(field rbf_mq 2 "$OUT")"
fi
run "$FROND" compare --function 4 --schemes linear "$TMP/line.txt"
check "every scheme failed: exit 1 with one error line" \
  eval 'test "$STATUS" -eq 1 && test "$(count_lines "$ERR")" -eq 1 && grep -q "every scheme failed" "$ERR"'

EXPECT_STATUS=2 expect_fail "--function 11" "--function" -- \
  "$FROND" compare --function 11 "$TMP/sites.txt"
EXPECT_STATUS=2 expect_fail "--function 0" "--function" -- \
  "$FROND" compare --function 0 "$TMP/sites.txt"
EXPECT_STATUS=2 expect_fail "--holdout 1.5" "--holdout" -- \
  "$FROND" compare --holdout 1.5 "$TMP/xyf.txt"
EXPECT_STATUS=2 expect_fail "--holdout 0" "--holdout" -- "$FROND" compare --holdout 0 "$TMP/xyf.txt"
EXPECT_STATUS=2 expect_fail "an unknown scheme in --schemes" "unknown scheme 'kriging'" -- \
  "$FROND" compare --schemes linear,kriging "$TMP/xyf.txt"
EXPECT_STATUS=2 expect_fail "ct-user in --schemes" "ct-user" -- \
  "$FROND" compare --schemes ct-user "$TMP/xyf.txt"
EXPECT_STATUS=2 expect_fail "--function with --holdout" "exclude" -- \
  "$FROND" compare --function 1 --holdout 0.3 "$TMP/xyf.txt"
EXPECT_STATUS=2 expect_fail "--seed -1" "--seed" -- "$FROND" compare --seed -1 "$TMP/xyf.txt"
EXPECT_STATUS=2 expect_fail "no DATA" "missing DATA" -- "$FROND" compare
head -n 4 "$TMP/xyf.txt" >"$TMP/four.txt"
EXPECT_STATUS=1 expect_fail "too few points left to fit" "at least 3" -- \
  "$FROND" compare --holdout 0.5 "$TMP/four.txt"
EXPECT_STATUS=1 expect_fail "holdout mode needs x y f" "expected 3 columns" -- \
  "$FROND" compare "$TMP/sites.txt"
EXPECT_STATUS=1 expect_fail "a missing file" "nonexistent" -- \
  "$FROND" compare --function 1 "$TMP/nonexistent.txt"
cat "$TMP/sites.txt" "$TMP/sites.txt" >"$TMP/twice.txt"
EXPECT_STATUS=1 expect_fail "repeated sites with --function" "same site" -- \
  "$FROND" compare --function 1 "$TMP/twice.txt"
if expect_ok "--help" -- "$FROND" compare --help; then
  check "  names every row" eval 'grep -q "rbf phs3" "$OUT" && grep -q "ct-lsq" "$OUT"'
fi

finish
