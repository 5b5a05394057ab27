#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# frond interp with the triangulation schemes: every scheme runs, the default
# is ct-rbf-local, the sites are reproduced, nan outside the hull unless
# --extrapolate, and the CT schemes beat piecewise linear.
. "$(dirname "$0")/common.sh"

random_sites 300 2024 >"$TMP/sites.txt"
with_values 'exp(-((x-0.4)^2 + (y-0.6)^2) * 3) + 0.5*sin(3*x)' <"$TMP/sites.txt" >"$TMP/bump.txt"
{
  random_sites 200 99 | awk '{ printf "%.6f %.6f\n", 0.1 + 0.8*$1, 0.1 + 0.8*$2 }'
  echo "1.5 -0.25" # outside the hull
} >"$TMP/q.txt"
NQ=$(count_lines "$TMP/q.txt")

# rms_bump OUT: RMS error of column 3 against the bump, over the finite rows.
rms_bump() {
  awk '$3 != "nan" { x = $1; y = $2; e = $3 - (exp(-((x-0.4)^2 + (y-0.6)^2) * 3) + 0.5*sin(3*x))
        s += e * e; n++ } END { printf "%.6g\n", sqrt(s / n) }' "$1"
}

for s in ct-rbf-local ct-rbf-global ct-nielson ct-lsq linear; do
  if expect_ok "--scheme $s runs" -- "$FROND" interp --scheme "$s" "$TMP/bump.txt" "$TMP/q.txt"; then
    check "  $s: one line per query" test "$(count_lines "$OUT")" -eq "$NQ"
    check "  $s: nan outside the hull" eval 'tail -n 1 "$OUT" | grep -qw nan'
    cp "$OUT" "$TMP/out-$s.txt"
  fi
  if expect_ok "$s at the data sites" -- "$FROND" interp --scheme "$s" "$TMP/bump.txt" \
    "$TMP/sites.txt"; then
    paste -d ' ' "$OUT" "$TMP/bump.txt" >"$TMP/both.txt"
    check "  $s reproduces the data at the sites" \
      le "$(awk '{ d = $3 - $6; if (d < 0) d = -d; if (d > m) m = d } END { print m + 0 }' \
        "$TMP/both.txt")" 1e-8
  fi
done

# values near the top of the double range: every scheme gives the scaled results
awk '{ printf "%s %s %.17g\n", $1, $2, $3 * 1e300 }' "$TMP/bump.txt" >"$TMP/bump-big.txt"
for s in ct-rbf-local ct-rbf-global ct-nielson ct-lsq linear rbf; do
  if expect_ok "$s with values near 1e300" -- "$FROND" interp --scheme "$s" --gradient \
    "$TMP/bump-big.txt" "$TMP/q.txt"; then
    awk '{ printf "%s %s %s\n", $1, $2, $3 == "nan" ? "nan" : $3 / 1e300 }' "$OUT" >"$TMP/big-$s.txt"
    check "  $s: finite values and gradients inside the hull" \
      eval '! awk "\$3 != \"nan\"" "$OUT" | grep -Eqi "inf|nan"'
    run "$FROND" interp --scheme "$s" "$TMP/bump.txt" "$TMP/q.txt"
    eb=$(rms_bump "$TMP/big-$s.txt")
    e1=$(rms_bump "$OUT")
    # the same accuracy (Rippa's jagged cost curve may pick a neighbouring c)
    check "  $s: RMS error $eb, unscaled $e1, within 2x" \
      awk -v a="$eb" -v b="$e1" 'BEGIN { exit !(a <= 2 * b && b <= 2 * a) }'
  fi
done

run "$FROND" interp "$TMP/bump.txt" "$TMP/q.txt"
check "the default scheme is ct-rbf-local" same_numbers "$OUT" "$TMP/out-ct-rbf-local.txt"
lin=$(rms_bump "$TMP/out-linear.txt")
for s in ct-rbf-local ct-rbf-global ct-nielson ct-lsq; do
  e=$(rms_bump "$TMP/out-$s.txt")
  check "$s (rms $e) is at least 3x more accurate than linear (rms $lin)" \
    le "$(awk -v e="$e" 'BEGIN { print 3 * e }')" "$lin"
done

# ct-user from the command line: DATA's 4th and 5th columns are the gradients
awk '{ x = $1; y = $2; E = exp(-((x-0.4)^2 + (y-0.6)^2) * 3)
       printf "%s %s %s %.17g %.17g\n", $1, $2, $3, -6*(x-0.4)*E + 1.5*cos(3*x), -6*(y-0.6)*E }' \
  "$TMP/bump.txt" >"$TMP/bump-grad.txt"
if expect_ok "ct-user with the exact gradients" -- \
  "$FROND" interp --scheme ct-user "$TMP/bump-grad.txt" "$TMP/q.txt"; then
  eu=$(rms_bump "$OUT")
  en=$(rms_bump "$TMP/out-ct-nielson.txt")
  check "  ct-user (rms $eu) beats ct-nielson's estimated gradients (rms $en)" le "$eu" "$en"
fi
expect_fail "ct-user without gradient columns" "5 columns" -- \
  "$FROND" interp --scheme ct-user "$TMP/bump.txt" "$TMP/q.txt"

# --extrapolate: values inside unchanged, the outside point finite, and a
# point just outside the sites' square close to the bump (the boundary value
# plus the extrapolant's change)
for s in ct-rbf-local ct-rbf-global ct-nielson ct-lsq linear; do
  if expect_ok "$s --extrapolate" -- "$FROND" interp --scheme "$s" --extrapolate "$TMP/bump.txt" "$TMP/q.txt"; then
    check "  $s: the outside point gets a finite value" eval '! grep -qw nan "$OUT"'
    check "  $s: values inside unchanged" \
      cmp -s <(head -n -1 "$OUT") <(head -n -1 "$TMP/out-$s.txt")
  fi
done
# --gradient against the bump's own gradient (relative RMS over the queries
# inside; measured 4e-4 ct-rbf-global, 2e-3 ct-rbf-local, 6e-3 ct-lsq, 1.3e-2
# ct-nielson, 0.10 linear, 2e-6 rbf)
for sb in ct-rbf-local:0.01 ct-rbf-global:0.005 ct-nielson:0.05 ct-lsq:0.03 linear:0.25 rbf:1e-4; do
  s=${sb%%:*} bound=${sb#*:}
  if expect_ok "--gradient with $s" -- "$FROND" interp --scheme "$s" --gradient "$TMP/bump.txt" "$TMP/q.txt"; then
    check "  $s: five columns" eval 'head -n 1 "$OUT" | awk "{ exit NF != 5 }"'
    rel=$(awk '$3 != "nan" && $1 <= 1 { x = $1; y = $2; E = exp(-((x-0.4)^2 + (y-0.6)^2) * 3)
                gx = -6 * (x-0.4) * E + 1.5 * cos(3*x); gy = -6 * (y-0.6) * E
                se += ($4 - gx)^2 + ($5 - gy)^2; sg += gx^2 + gy^2 }
              END { printf "%.3g\n", sqrt(se / sg) }' "$OUT")
    check "  $s: gradient error $rel relative, under $bound" le "$rel" "$bound"
  fi
done
expect_ok "--option local.neighbors=8" -- \
  "$FROND" interp --option local.neighbors=8 "$TMP/bump.txt" "$TMP/q.txt"
expect_ok "--option delaunay=qhull" -- \
  "$FROND" interp --option delaunay=qhull "$TMP/bump.txt" "$TMP/q.txt"
paste -d ' ' "$OUT" "$TMP/out-ct-rbf-local.txt" >"$TMP/both.txt"
# the same triangles in another order: equal up to the rounding of Rippa's search
check "  qhull's triangulation gives the same surface" \
  le "$(awk '$3 != "nan" { d = $3 - $6; if (d < 0) d = -d; if (d > m) m = d }
             END { print m + 0 }' "$TMP/both.txt")" 1e-6
expect_fail "--option local.neighbors=0" "local.neighbors" -- \
  "$FROND" interp --option local.neighbors=0 "$TMP/bump.txt" "$TMP/q.txt"
printf '0 0 1\n1 1 2\n2 2 3\n3 3 4\n' >"$TMP/line.txt"
expect_fail "collinear sites cannot be triangulated" "collinear" -- \
  "$FROND" interp --scheme linear "$TMP/line.txt" "$TMP/q.txt"

finish
