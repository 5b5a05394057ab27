#!/bin/bash
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# The leaf pipeline through the command line: a synthetic scan with a known
# truth, the outputs and their agreement, invariance to rigid motion and
# scale, the seed's protocol options, PLY input, refusal of a folded scan,
# bad input, and (when ../shared/data is present) two real scans.
source "$(dirname "$0")/common.sh"

# json FILE KEY: a number from report.json
json() { sed -n 's/^ *"'"$2"'": \([^,]*\),*$/\1/p' "$1" | head -n 1; }

SCAN=$TMP/scan.xyz
TRUTH=$TMP/truth.xyz
expect_ok "synth-leaf writes a scan and its truth" -- \
  "$FROND" synth-leaf --seed 11 --out "$SCAN" --truth "$TRUTH"
check "scan and truth have the same number of points" \
  test "$(grep -vc '^#' "$SCAN")" -eq "$(grep -vc '^#' "$TRUTH")"

expect_ok "leaf runs on the synthetic scan" -- \
  "$FROND" leaf "$SCAN" --truth "$TRUTH" --out "$TMP/a"
for f in report.json points.txt nodes.txt triangles.txt outline.txt surface.ply surface.vtu leaf.png; do
  check "output $f written" test -s "$TMP/a/$f"
done
check "leaf.png is a PNG" bash -c "head -c 8 '$TMP/a/leaf.png' | od -An -tx1 | grep -q '89 50 4e 47'"
check "stdout holds the seed's table" grep -q '^scaled RMS ' "$OUT"

R=$TMP/a/report.json
P=$TMP/a/points.txt
# report.json agrees with points.txt: tested count, scaled RMS and max error
read -r tested srms smax < <(awk '!/^#/ && $5 == 1 {
    e = $4 - $3; s += e * e; n++; if (e < 0) e = -e; if (e > m) m = e
    if (n == 1 || $3 < lo) lo = $3; if (n == 1 || $3 > hi) hi = $3 }
  END { printf "%d %.12g %.12g\n", n, sqrt(s / n) / (hi - lo), m / (hi - lo) }' "$P")
check "points_tested equals the tested rows" test "$(json "$R" points_tested)" -eq "$tested"
check "scaled_rms equals that of the tested rows" \
  awk -v a="$(json "$R" scaled_rms)" -v b="$srms" 'BEGIN { d = a - b; exit !(d < 1e-9 * b && d > -1e-9 * b) }'
check "scaled_max equals that of the tested rows" \
  awk -v a="$(json "$R" scaled_max)" -v b="$smax" 'BEGIN { d = a - b; exit !(d < 1e-9 * b && d > -1e-9 * b) }'
check "every scan point has a row" \
  test "$(grep -vc '^#' "$P")" -eq "$(grep -vc '^#' "$SCAN")"
check "triangulation points equal nodes.txt's rows" \
  test "$(json "$R" triangulation_points)" -eq "$(grep -vc '^#' "$TMP/a/nodes.txt")"
check "triangles equal triangles.txt's rows" \
  test "$(json "$R" triangles)" -eq "$(grep -vc '^#' "$TMP/a/triangles.txt")"
check "outline.txt is a counter-clockwise polygon of 2-column rows" \
  awk '!/^#/ { if (NF != 2) exit 1; x[n] = $1; y[n] = $2; n++ }
       END { if (n < 3) exit 1; a = 0; for (i = 0; i < n; i++) { j = (i + 1) % n; a += x[i] * y[j] - x[j] * y[i] }
             exit !(a > 0) }' "$TMP/a/outline.txt"
check "at most 10% of the points are nodes" \
  awk -v m="$(json "$R" triangulation_points)" -v n="$(json "$R" points)" 'BEGIN { exit !(m <= 0.10 * n) }'
check "the synthetic outliers are removed" test "$(json "$R" outliers_removed)" -ge 3
check "closer to the truth than the scan: RMS <= 0.35 sigma" le "$(json "$R" truth_rms_sigmas)" 0.35
check "surface area exceeds projected area" \
  awk -v s="$(json "$R" surface_area)" -v p="$(json "$R" projected_area)" 'BEGIN { exit !(s > p && p > 0) }'

# invariance: rotate, scale by 3.7 and move the scan; scaled figures and
# counts stay, areas scale by 3.7^2
MOVED=$TMP/moved.xyz
awk '!/^#/ { c = 0.6; s = 0.8; a = 0.28; b = 0.96
  x = $1; y = $2; z = $3
  x1 = c * x - s * y; y1 = s * x + c * y
  y2 = a * y1 - b * z; z2 = b * y1 + a * z
  printf "%.17g %.17g %.17g\n", 3.7 * x1 - 500, 3.7 * y2 + 20, 3.7 * z2 + 1000 }' "$SCAN" >"$MOVED"
expect_ok "leaf runs on the moved and scaled scan" -- "$FROND" leaf "$MOVED" --out "$TMP/b"
R2=$TMP/b/report.json
for key in points_tested triangulation_points triangles outside_points outliers_removed; do
  check "$key unchanged by motion and scale" test "$(json "$R" $key)" -eq "$(json "$R2" $key)"
done
same_rel() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= t * (b < 0 ? -b : b)) }'; }
check "scaled_rms unchanged by motion and scale" same_rel "$(json "$R" scaled_rms)" "$(json "$R2" scaled_rms)" 1e-6
check "surface area scales with the square" \
  same_rel "$(awk -v a="$(json "$R" surface_area)" 'BEGIN { printf "%.17g", a * 3.7 * 3.7 }')" "$(json "$R2" surface_area)" 1e-6

# the units do not matter from 1e-150 to 1e50 (the issue's range); a scan
# whose spacing would underflow the pipeline's squares is refused up front
for sc in 1e-150 1e50; do
  awk -v s="$sc" '!/^#/ { printf "%.17g %.17g %.17g\n", $1 * s, $2 * s, $3 * s }' "$SCAN" >"$TMP/scaled.xyz"
  if expect_ok "leaf on the scan times $sc" -- "$FROND" leaf "$TMP/scaled.xyz" --out "$TMP/sc"; then
    check "  times $sc: scaled RMS $(json "$TMP/sc/report.json" scaled_rms) against $(json "$R" scaled_rms)" \
      awk -v a="$(json "$TMP/sc/report.json" scaled_rms)" -v b="$(json "$R" scaled_rms)" \
      'BEGIN { d = a - b; exit !(d < 1e-6 * b && d > -1e-6 * b) }'
  fi
done
awk '!/^#/ { printf "%.17g %.17g %.17g\n", $1 * 1e-200, $2 * 1e-200, $3 * 1e-200 }' "$SCAN" >"$TMP/tiny.xyz"
EXPECT_STATUS=1 expect_fail "a scan at 1e-200 is refused" "rescale the coordinates" -- \
  "$FROND" leaf "$TMP/tiny.xyz" --out "$TMP/tn"

# a scan with every point twice: the repeats are dropped, listed with the
# removed points, and change nothing else
awk '!/^#/ { print; print }' "$SCAN" >"$TMP/twice.xyz"
expect_ok "leaf on a scan with every point twice" -- "$FROND" leaf "$TMP/twice.xyz" --out "$TMP/tw"
check "the repeats are counted" test "$(json "$TMP/tw/report.json" duplicates_removed)" -eq "$(grep -vc '^#' "$SCAN")"
for k in scaled_rms surface_area c points_tested triangulation_points; do
  check "a doubled scan: $k unchanged" test "$(json "$TMP/tw/report.json" "$k")" = "$(json "$R" "$k")"
done
check "a doubled scan: every scan point has a row" \
  test "$(grep -vc '^#' "$TMP/tw/points.txt")" -eq "$(grep -vc '^#' "$TMP/twice.xyz")"

# the seed's Table 1 protocol: given boundary, edge length, raw values, global hybrid
expect_ok "convex boundary, raw values, ct-rbf-global, edge 6, guide v" -- \
  "$FROND" leaf "$SCAN" --boundary convex --values raw --scheme ct-rbf-global --edge 6 --guide v --out "$TMP/c"
check "raw node values are scan heights" \
  bash -c "awk 'NR == FNR { if (!/^#/) h[\$1 \" \" \$2] = \$3; next } !/^#/ { if (!((\$1 \" \" \$2) in h) || h[\$1 \" \" \$2] != \$3) bad = 1 } END { exit bad }' '$TMP/c/points.txt' '$TMP/c/nodes.txt'"
# the seed's hand-picked boundary: a few corners; the mesh boundary gets nodes
# along their edges, not long slivers from corner to corner
printf '%s\n' "-30 -10" "30 -12" "35 10" "-25 12" >"$TMP/corners.txt"
expect_ok "given boundary points (plane frame)" -- "$FROND" leaf "$SCAN" --boundary "$TMP/corners.txt" --out "$TMP/gb"
check "given boundary: nodes along its edges" test "$(json "$TMP/gb/report.json" boundary_points)" -gt 20
expect_ok "greedy insertion" -- "$FROND" leaf "$SCAN" --nodes greedy --out "$TMP/d"
check "greedy keeps within the node budget" \
  awk -v m="$(json "$TMP/d/report.json" triangulation_points)" -v n="$(json "$TMP/d/report.json" points)" 'BEGIN { exit !(m <= 0.10 * n) }'

# PLY input gives the same fit as the text scan
PLY=$TMP/scan.ply
n=$(grep -vc '^#' "$SCAN")
{ printf 'ply\nformat ascii 1.0\ncomment made by test_leaf\nelement vertex %d\nproperty double x\nproperty double y\nproperty double z\nend_header\n' "$n"
  grep -v '^#' "$SCAN"; } >"$PLY"
expect_ok "leaf reads ASCII PLY" -- "$FROND" leaf "$PLY" --out "$TMP/e"
check "PLY and text give the same scaled RMS" \
  test "$(json "$TMP/e/report.json" scaled_rms)" = "$(json "$R" scaled_rms)"

# scanner-frame output: the first points.txt row is a scan point
expect_ok "scanner-frame outputs" -- "$FROND" leaf "$SCAN" --frame scanner --out "$TMP/f"
check "scanner-frame points are the scan's" bash -c "
  awk 'NR == FNR { if (!/^#/) s[sprintf(\"%.6f %.6f %.6f\", \$1, \$2, \$3)] = 1; next }
       !/^#/ && \$7 == 1 { n++; if (!(sprintf(\"%.6f %.6f %.6f\", \$1, \$2, \$3) in s)) bad++ }
       END { exit !(n > 0 && bad == 0) }' '$SCAN' '$TMP/f/points.txt'"

# droplet paths down the fitted surface
expect_ok "droplet runs on leaf's output" -- "$FROND" droplet "$TMP/a" --starts 5
check "droplet prints a line per path" test "$(count_lines "$OUT")" -eq 5
check "droplets.txt holds the paths" test "$(grep -c '^# path [0-9]' "$TMP/a/droplets.txt")" -eq 5
check "every path ends by leaving the leaf or in a hollow" bash -c "! grep -q max-steps '$OUT'"
printf '%s\n' "$(awk '!/^#/ && $5 == 1 { print $1, $2; exit }' "$P")" >"$TMP/start.txt"
expect_ok "droplet from a given start" -- "$FROND" droplet "$TMP/a" --start "$TMP/start.txt"
EXPECT_STATUS=1 expect_fail "droplet without a leaf directory" "report.json" -- "$FROND" droplet "$TMP/nope"
EXPECT_STATUS=1 expect_fail "droplet refuses scanner-frame outputs" "plane-frame" -- "$FROND" droplet "$TMP/f"
EXPECT_STATUS=2 expect_fail "droplet with zero gravity" "gravity" -- "$FROND" droplet "$TMP/a" --gravity 0,0,0

# a folded scan: a cylinder wrapped 300 degrees is not a height field over any plane
awk 'BEGIN { for (i = 0; i < 3000; i++) { t = 5.2 * (i % 60) / 60; y = int(i / 60)
  printf "%.9g %.9g %.9g\n", 10 * cos(t) + 0.01 * (i % 7), y, 10 * sin(t) } }' >"$TMP/curl.xyz"
expect_fail "a curled scan asked to be a height field is refused, saying how much folds" \
  "folds over its least-squares plane" -- "$FROND" leaf "$TMP/curl.xyz" --surface height --out "$TMP/g"
check "  and the message names the option that fits it" \
  bash -c "'$FROND' leaf '$TMP/curl.xyz' --surface height --out '$TMP/g' 2>&1 | grep -q 'surface parametric'"
expect_ok "a curled scan is fitted as a parametric surface by default" -- \
  "$FROND" leaf "$TMP/curl.xyz" --out "$TMP/gc"
check "  report.json says parametric" grep -q '"surface": "parametric"' "$TMP/gc/report.json"
# the cylinder's area: radius 10, 5.2 rad (the points' 0..5.113 plus the margin), 49 mm tall
check "  its area within 3% of the cylinder's" \
  awk -v a="$(json "$TMP/gc/report.json" surface_area_margin)" 'BEGIN { c = 10 * 5.2 * 50; exit !(a > 0.97 * c && a < 1.03 * c) }'
check "  nodes.txt has s t u v w" awk '!/^#/ { if (NF != 5) bad = 1 } END { exit bad }' "$TMP/gc/nodes.txt"
expect_ok "droplets on the parametric surface" -- "$FROND" droplet "$TMP/gc" --starts 4
check "  four paths written" test "$(grep -c '^# path [0-9]' "$TMP/gc/droplets.txt")" -eq 4
EXPECT_STATUS=2 expect_fail "--surface takes auto, height or parametric" "surface" -- \
  "$FROND" leaf "$TMP/curl.xyz" --surface sideways --out "$TMP/g"

# a rolled synthetic leaf (--curl R): the unrolled scan (same --bend, same seed) rolled, its
# outliers where they were, the same sigma, the blade's true area in the header; its margins
# turn 133 degrees, so leaf fits it as a parametric surface (area within 2% of the true one);
# a roll that would fold the blade is refused
expect_ok "synth-leaf --curl 10 --bend 0.003" -- \
  "$FROND" synth-leaf --seed 11 --curl 10 --bend 0.003 --out "$TMP/roll.xyz" --truth "$TMP/rollt.xyz"
expect_ok "synth-leaf --bend 0.003 (unrolled)" -- \
  "$FROND" synth-leaf --seed 11 --bend 0.003 --out "$TMP/flat.xyz" --truth "$TMP/flatt.xyz"
# header VALUE KEY FILE: the value of KEY= in FILE's comment lines
header() { sed -n 's/^#.* '"$1"'=\([^ ]*\).*$/\1/p' "$2" | head -n 1; }
check "  the header says bend=0.003 curl=10" grep -q '^# length=.* bend=0.003 curl=10 ' "$TMP/roll.xyz"
check "  the unrolled header says curl=0" grep -q '^# length=.* bend=0.003 curl=0 ' "$TMP/flat.xyz"
check "  as many points as unrolled" \
  test "$(grep -vc '^#' "$TMP/roll.xyz")" -eq "$(grep -vc '^#' "$TMP/flat.xyz")"
check "  the same sigma as unrolled" test "$(header sigma "$TMP/roll.xyz")" = "$(header sigma "$TMP/flat.xyz")"
# the scan rows whose truth row is nan
outliers_of() { paste -d ' ' "$1" "$2" | awk '!/^#/ && $1 == "nan" { print $4, $5, $6 }'; }
outliers_of "$TMP/rollt.xyz" "$TMP/roll.xyz" >"$TMP/roll.out"
outliers_of "$TMP/flatt.xyz" "$TMP/flat.xyz" >"$TMP/flat.out"
check "  the 3 outliers unmoved by the roll" \
  bash -c "[ \$(wc -l <'$TMP/roll.out') -eq 3 ] && cmp -s '$TMP/roll.out' '$TMP/flat.out'"
check "  the blade rolled" bash -c "! cmp -s '$TMP/rollt.xyz' '$TMP/flatt.xyz'"
check "  scan and truth headers carry one true_area" \
  test "$(header true_area "$TMP/roll.xyz")" = "$(header true_area "$TMP/rollt.xyz")"
check "  true_area: positive, below the unrolled leaf's (the roll shortens the raised blade)" \
  awk -v r="$(header true_area "$TMP/roll.xyz")" -v f="$(header true_area "$TMP/flat.xyz")" \
  'BEGIN { exit !(r > 1000 && f > r) }'
expect_ok "leaf fits the rolled scan" -- "$FROND" leaf "$TMP/roll.xyz" --out "$TMP/gr" --truth "$TMP/rollt.xyz"
check "  as a parametric surface" grep -q '"surface": "parametric"' "$TMP/gr/report.json"
check "  its area within 2% of true_area" \
  awk -v a="$(json "$TMP/gr/report.json" surface_area_margin)" -v t="$(header true_area "$TMP/roll.xyz")" \
  'BEGIN { exit !(a > 0.98 * t && a < 1.02 * t) }'
check "  within 0.4 sigma of the truth" \
  awk -v d="$(json "$TMP/gr/report.json" truth_distance_sigmas)" 'BEGIN { exit !(d > 0 && d <= 0.4) }'
check "  only the 3 outliers removed" test "$(json "$TMP/gr/report.json" outliers_removed)" -eq 3
EXPECT_STATUS=2 expect_fail "synth-leaf refuses a roll so tight the margins would meet" \
  "curl 5 mm rolls too tight: the margin" -- "$FROND" synth-leaf --curl 5 --out "$TMP/tight.xyz"
check "  and writes nothing" test ! -e "$TMP/tight.xyz"
EXPECT_STATUS=2 expect_fail "synth-leaf refuses a negative --curl" "--curl must be a radius >= 0" -- \
  "$FROND" synth-leaf --curl -1
EXPECT_STATUS=2 expect_fail "synth-leaf refuses --curl nan" "--curl must be a finite number" -- \
  "$FROND" synth-leaf --curl nan

# bad input
printf '1 2 3\n4 five 6\n' >"$TMP/badtruth.xyz"
EXPECT_STATUS=1 expect_fail "a bad truth file names file and line" "badtruth.xyz:2" -- \
  "$FROND" leaf "$SCAN" --truth "$TMP/badtruth.xyz" --out "$TMP/h"
awk '/^#/ { print; next } { print "nan nan nan" }' "$TRUTH" >"$TMP/nantruth.xyz"
EXPECT_STATUS=1 expect_fail "an all-nan truth is refused" "no finite point" -- \
  "$FROND" leaf "$SCAN" --truth "$TMP/nantruth.xyz" --out "$TMP/h"
awk '/^#/ { print; next } { print $1 + 1000, $2, $3 }' "$TRUTH" >"$TMP/fartruth.xyz"
EXPECT_STATUS=1 expect_fail "a truth nowhere near the scan is refused" "not this scan's" -- \
  "$FROND" leaf "$SCAN" --truth "$TMP/fartruth.xyz" --out "$TMP/h"
awk 'BEGIN { for (i = 0; i < 3000; i++) print i * 0.01, 2 + i * 0.02, 5 - i * 0.003 }' >"$TMP/line.xyz"
EXPECT_STATUS=1 expect_fail "a collinear scan is refused at once" "lie on a line" -- \
  timeout 10 "$FROND" leaf "$TMP/line.xyz" --out "$TMP/h"
awk 'BEGIN { for (i = 0; i < 500; i++) print "1.5 2.5 3.5" }' >"$TMP/spot.xyz"
EXPECT_STATUS=1 expect_fail "500 copies of one point are refused" "coincide" -- \
  timeout 10 "$FROND" leaf "$TMP/spot.xyz" --out "$TMP/h"
head -n 100 "$TRUTH" >"$TMP/shorttruth.xyz"
EXPECT_STATUS=1 expect_fail "a truth of the wrong length" "truth has" -- \
  "$FROND" leaf "$SCAN" --truth "$TMP/shorttruth.xyz" --out "$TMP/h"
cp -r "$TMP/a" "$TMP/abad" && printf '0 1\n' >"$TMP/abad/triangles.txt"
EXPECT_STATUS=1 expect_fail "droplet names a short triangles.txt row" "triangles.txt:1" -- \
  "$FROND" droplet "$TMP/abad"
cp -r "$TMP/a" "$TMP/afrac" && awk 'NR == 1 || /^#/ { print; next } !done { $1 = $1 + 0.5; done = 1 } { print }' \
  "$TMP/a/triangles.txt" >"$TMP/afrac/triangles.txt"
EXPECT_STATUS=1 expect_fail "droplet refuses a fractional vertex index" "is not a node index" -- \
  "$FROND" droplet "$TMP/afrac"
cp -r "$TMP/a" "$TMP/aidx" && printf '# i j k\n0 1 2\n\n0 1 999999\n' >"$TMP/aidx/triangles.txt"
EXPECT_STATUS=1 expect_fail "droplet names the line of a vertex index past the nodes" \
  "triangles.txt:4: triangle 2: vertex '999999' is not a node index (0 to" -- "$FROND" droplet "$TMP/aidx"
cp -r "$TMP/a" "$TMP/adeg" && printf '0 1 2\n0 0 1\n' >"$TMP/adeg/triangles.txt"
EXPECT_STATUS=1 expect_fail "droplet says once that a triangle is degenerate" "triangles.txt" -- \
  "$FROND" droplet "$TMP/adeg"
EXPECT_STATUS=2 expect_fail "droplet with a 4th gravity component" "three finite numbers" -- \
  "$FROND" droplet "$TMP/a" --gravity 0,0,-1,5
# ---- outputs: never over an input, never mixed, nothing stale ---------------------------------
mkdir -p "$TMP/own" && cp "$SCAN" "$TMP/own/points.txt"
cp "$TMP/own/points.txt" "$TMP/own-before.txt"
EXPECT_STATUS=2 expect_fail "leaf refuses to write over its own scan" "would overwrite the input" -- \
  "$FROND" leaf "$TMP/own/points.txt" --out "$TMP/own/./"
check "  the scan is untouched" cmp -s "$TMP/own/points.txt" "$TMP/own-before.txt"
EXPECT_STATUS=2 expect_fail "synth-leaf refuses --out and --truth naming one file" "name the same file" -- \
  "$FROND" synth-leaf --seed 3 --out "$TMP/s.xyz" --truth "$TMP/./s.xyz"
check "  and writes neither" test ! -e "$TMP/s.xyz"
# two runs into one directory at once: each file whole, all from one run
"$FROND" synth-leaf --seed 12 --out "$TMP/scan12.xyz" >/dev/null 2>&1
for round in 1 2 3; do
  rm -rf "$TMP/both"
  mkdir -p "$TMP/both"
  "$FROND" leaf "$SCAN" --out "$TMP/both" --quiet >"$TMP/r1.out" 2>"$TMP/r1.err" &
  p1=$!
  "$FROND" leaf "$TMP/scan12.xyz" --out "$TMP/both" --quiet >"$TMP/r2.out" 2>"$TMP/r2.err" &
  p2=$!
  wait $p1; s1=$?
  wait $p2; s2=$?
  n1=$(json "$TMP/both/report.json" points)
  np=$(grep -vc '^#' "$TMP/both/points.txt")
  cols=$(awk '!/^#/ { print NF }' "$TMP/both/points.txt" | sort -u | tr '\n' ' ')
  check "concurrent runs, round $round: one succeeds (statuses $s1, $s2)" \
    eval 'test "$s1" -eq 0 -o "$s2" -eq 0'
  check "  a refused run says the directory is in use" \
    eval 'test "$s1" -eq 0 || grep -q "in use by another frond leaf run" "$TMP/r1.err"; test "$s2" -eq 0 || grep -q "in use by another frond leaf run" "$TMP/r2.err"'
  nt=$(awk '!/^#/ && $5 == 1 { k++ } END { print k + 0 }' "$TMP/both/points.txt")
  check "  report.json and points.txt are from one run ($n1 points; $np rows, $nt tested; columns $cols)" \
    eval 'test "$(json "$TMP/both/report.json" points_tested)" -eq "$nt" && test "$(echo $cols | wc -w)" -eq 1'
  check "  no staging directory is left" eval '! ls -d "$TMP/both"/.frond-leaf.?????? 2>/dev/null | grep -q .'
done
# a second run removes the first run's droplets
"$FROND" leaf "$SCAN" --out "$TMP/drop" --quiet >/dev/null 2>&1
"$FROND" droplet "$TMP/drop" --starts 3 >/dev/null 2>&1
check "droplet wrote droplets.txt" test -s "$TMP/drop/droplets.txt"
"$FROND" leaf "$TMP/scan12.xyz" --out "$TMP/drop" --quiet >/dev/null 2>&1
check "a new leaf run removes the old droplets.txt" test ! -e "$TMP/drop/droplets.txt"
EXPECT_STATUS=2 expect_fail "no --out" "no --out DIR" -- "$FROND" leaf "$SCAN"
EXPECT_STATUS=2 expect_fail "unknown option" "unknown option" -- "$FROND" leaf "$SCAN" --out "$TMP/h" --bogus
EXPECT_STATUS=2 expect_fail "bad --values" "smooth or raw" -- "$FROND" leaf "$SCAN" --out "$TMP/h" --values soft
EXPECT_STATUS=2 expect_fail "unknown fit option" "fit.nonsense" -- "$FROND" leaf "$SCAN" --out "$TMP/h" --option fit.nonsense=1
EXPECT_STATUS=2 expect_fail "a bad leaf option names it once" "--option noise.k=abc: 'abc' is not" -- \
  "$FROND" leaf "$SCAN" --out "$TMP/h" --option noise.k=abc
check "  and does not repeat 'option'" eval '! grep -q "option option\|noise.k: option" "$ERR"'
EXPECT_STATUS=2 expect_fail "non-triangulated scheme" "triangulated" -- "$FROND" leaf "$SCAN" --out "$TMP/h" --scheme rbf
"$FROND" leaf - --out "$TMP/stdin" --quiet <"$SCAN" >"$OUT" 2>"$ERR"
STATUS=$?
check "leaf reads the scan from standard input ('-')" \
  eval 'test "$STATUS" -eq 0 && test -s "$TMP/stdin/report.json" &&
        ! grep -Ev "^frond [a-z-]*: [a-z]+ +[0-9.]+ s$" "$ERR" | grep -q .'
EXPECT_STATUS=1 expect_fail "missing scan" "nope.xyz" -- "$FROND" leaf "$TMP/nope.xyz" --out "$TMP/h"
printf '1 2 3\n4 5\n' >"$TMP/ragged.xyz"
EXPECT_STATUS=1 expect_fail "short row names file and line" "ragged.xyz:2" -- "$FROND" leaf "$TMP/ragged.xyz" --out "$TMP/h"
printf '1 2 3\n4 5 6\n7 8 9\n' >"$TMP/tiny.xyz"
EXPECT_STATUS=1 expect_fail "too few points" "points" -- "$FROND" leaf "$TMP/tiny.xyz" --out "$TMP/h"
: >"$TMP/file"
EXPECT_STATUS=1 expect_fail "--out is a file" "not a directory" -- "$FROND" leaf "$SCAN" --out "$TMP/file"

# real scans
if [ -e "$FROND_DATA/leaves/soybean-20190508T043118-pot1_15.xyz" ]; then
  expect_ok "real scan pot1_15" -- \
    "$FROND" leaf "$FROND_DATA/leaves/soybean-20190508T043118-pot1_15.xyz" --out "$TMP/r"
  check "pot1_15: scaled RMS within 1.10 of the noise floor" \
    awk -v a="$(json "$TMP/r/report.json" scaled_rms)" -v b="$(json "$TMP/r/report.json" noise_floor)" 'BEGIN { exit !(a <= 1.10 * b) }'
  # a real scan with a petiole stub, moved and scaled by 1000: the same trim, nodes and tests
  S36=$FROND_DATA/leaves/soybean-20190508T043118-pot1_36.xyz
  awk '{ printf "%.17g %.17g %.17g\n", 1000 * (0.8 * $1 - 0.6 * $3) + 7, 1000 * $2 - 3, 1000 * (0.6 * $1 + 0.8 * $3) + 1e6 }' \
    "$S36" >"$TMP/m36.xyz"
  expect_ok "real scan pot1_36" -- "$FROND" leaf "$S36" --out "$TMP/r36"
  expect_ok "pot1_36 moved and scaled by 1000" -- "$FROND" leaf "$TMP/m36.xyz" --out "$TMP/m36"
  for key in petiole_removed outliers_removed triangulation_points points_tested; do
    check "pot1_36: $key unchanged by motion and scale" \
      test "$(json "$TMP/r36/report.json" $key)" -eq "$(json "$TMP/m36/report.json" $key)"
  done
  check "pot1_36: scaled RMS unchanged to 1e-3" \
    same_rel "$(json "$TMP/r36/report.json" scaled_rms)" "$(json "$TMP/m36/report.json" scaled_rms)" 1e-3
  for s in sugarbeet-20170829T010129-pot1_1 sugarbeet-20170904T115033-pot1_7; do
    expect_ok "curled sugar beet $s fitted" -- "$FROND" leaf "$FROND_DATA/leaves/$s.xyz" --out "$TMP/s"
    check "  parametric, within 1.0 noise floors (robust), at most 3% beyond 5 floors" \
      awk -v d="$(json "$TMP/s/report.json" distance_robust)" -v f="$(json "$TMP/s/report.json" noise_normal)" \
      -v far="$(json "$TMP/s/report.json" far_share)" -v p="$(grep -c '"surface": "parametric"' "$TMP/s/report.json")" \
      'BEGIN { exit !(p == 1 && d <= f && far <= 0.03) }'
  done
else
  echo "# skipped the real scans: $FROND_DATA/leaves not found"
fi
finish
