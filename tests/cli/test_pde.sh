#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# frond pde poisson: the key=value line, accuracy on the square, the disk and a polygon,
# exactness on a quadratic, Neumann conditions, the output files, a leaf outline from
# frond leaf, and the refusals.
. "$(dirname "$0")/common.sh"

# kv KEY FILE: the value of KEY= on the first line.
kv() { awk -v k="$1" 'NR == 1 { for (i = 1; i <= NF; i++) if (index($i, k "=") == 1) { print substr($i, length(k) + 2); exit } }' "$2"; }
# below A B: A < B (numbers, nan is never below).
below() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a + 0 == a && a < b) }'; }

if expect_ok "the default problem (rbf-fd, square, 1000 nodes)" -- "$FROND" pde poisson; then
  check "one line with every key" eval 'test "$(count_lines "$OUT")" -eq 1 &&
    for k in nodes h max_error rms_error seconds assembly_seconds solve_seconds iterations; do
      grep -q " \?$k=" "$OUT" || exit 1; done'
  check "rbf-fd default: max error $(kv max_error "$OUT") < 1e-2" below "$(kv max_error "$OUT")" 1e-2
  check "about 1000 nodes ($(kv nodes "$OUT"))" eval 'n=$(kv nodes "$OUT"); test "$n" -ge 950 -a "$n" -le 1050'
fi
if expect_ok "kansa on 400 nodes" -- "$FROND" pde poisson --method kansa --nodes 400; then
  check "kansa: max error $(kv max_error "$OUT") < 1e-3" below "$(kv max_error "$OUT")" 1e-3
  check "kansa reports its c" eval 'c=$(kv c "$OUT"); below 0 "$c"'
fi
if expect_ok "rbf-fd on a quadratic, Neumann on the left of the disk" -- \
  "$FROND" pde poisson --domain disk --exact quad --bc neumann-left --nodes 800; then
  check "quadratic reproduced: max error $(kv max_error "$OUT") < 1e-9" below "$(kv max_error "$OUT")" 1e-9
fi
# an L-shaped polygon, closed by repeating its first vertex
printf '0 0\n2 0\n2 1\n1 1\n1 2\n0 2\n0 0\n' >"$TMP/L.txt"
if expect_ok "an L-shaped polygon with --out" -- \
  "$FROND" pde poisson --domain "polygon:$TMP/L.txt" --nodes 2000 --out "$TMP/out"; then
  check "L-shape: max error $(kv max_error "$OUT") < 1e-2" below "$(kv max_error "$OUT")" 1e-2
  n=$(kv nodes "$OUT")
  check "nodes.txt has one row per node ($n)" eval 'test "$(grep -vc "^#" "$TMP/out/nodes.txt")" -eq "$n"'
  check "check.txt has the 2000 check points" eval 'test "$(grep -vc "^#" "$TMP/out/check.txt")" -eq 2000'
  check "every node lies in the L" eval 'awk "!/^#/ && (\$1 < 0 || \$2 < 0 || \$1 > 2 || \$2 > 2 || (\$1 > 1 && \$2 > 1)) { bad = 1 } END { exit bad }" "$TMP/out/nodes.txt"'
  if [ -e "$TMP/out/pde.png" ]; then pass "pde.png written"; else
    "$FROND" leaf --help | grep -q "leaf.png" && fail "pde.png missing"; fi
  check "no staging directory is left" eval '! ls -a "$TMP/out" | grep -v "\.lock$" | grep -q "^\.frond-pde\."'
fi
EXPECT_STATUS=1 expect_fail "--out over a file" "not a directory" -- \
  "$FROND" pde poisson --nodes 100 --out "$TMP/L.txt"
mkdir -p "$TMP/poly" && cp "$TMP/L.txt" "$TMP/poly/nodes.txt"
EXPECT_STATUS=2 expect_fail "--out over the input polygon" "would overwrite the input" -- \
  "$FROND" pde poisson --domain "polygon:$TMP/poly/nodes.txt" --out "$TMP/poly"
check "the input polygon is intact" cmp -s "$TMP/L.txt" "$TMP/poly/nodes.txt"

# the outline frond leaf writes is a domain
if expect_ok "frond synth-leaf" -- "$FROND" synth-leaf --seed 3 --out "$TMP/leaf.xyz"; then
  if expect_ok "frond leaf on it" -- "$FROND" leaf "$TMP/leaf.xyz" --nodes greedy --out "$TMP/leaf" --quiet; then
    if expect_ok "poisson on the leaf's outline.txt" -- \
      "$FROND" pde poisson --domain "polygon:$TMP/leaf/outline.txt" --nodes 1500; then
      check "leaf: max error $(kv max_error "$OUT") < 1e-2" below "$(kv max_error "$OUT")" 1e-2
    fi
  fi
fi

# 256,000 nodes: UMFPACK's default pivoting threshold once left an O(1) error here (about
# 30 s; FROND_TEST_LARGE=0 skips it, as the sanitizer pass of .ci/run does)
if [ "${FROND_TEST_LARGE:-1}" = 0 ]; then
  echo "skip - 256,000 nodes (FROND_TEST_LARGE=0)"
elif expect_ok "256,000 square nodes, Neumann on the left" -- \
  "$FROND" pde poisson --bc neumann-left --nodes 256000 --check 500; then
  check "large: max error $(kv max_error "$OUT") < 1e-5" below "$(kv max_error "$OUT")" 1e-5
  check "large: backward error $(kv backward_error "$OUT") < 1e-12" below "$(kv backward_error "$OUT")" 1e-12
  check "long steps show progress on stderr" grep -q "^frond pde: solve [0-9.]* s$" "$ERR"
fi

# refusals: usage (2) and input (1)
EXPECT_STATUS=2 expect_fail "no problem named" "missing the problem" -- "$FROND" pde
EXPECT_STATUS=2 expect_fail "an unknown problem" "unknown problem 'heat'" -- "$FROND" pde heat
EXPECT_STATUS=2 expect_fail "an unknown method" "unknown method 'fem'" -- "$FROND" pde poisson --method fem
EXPECT_STATUS=2 expect_fail "too few nodes" "--nodes must be" -- "$FROND" pde poisson --nodes 5
EXPECT_STATUS=2 expect_fail "a bad domain" "--domain must be" -- "$FROND" pde poisson --domain circle
EXPECT_STATUS=2 expect_fail "a bad --bc" "--bc must be" -- "$FROND" pde poisson --bc robin
EXPECT_STATUS=2 expect_fail "a bad --exact" "--exact must be" -- "$FROND" pde poisson --exact sin
EXPECT_STATUS=2 expect_fail "an unknown --option key" "unknown option 'rippa.cmin'" -- \
  "$FROND" pde poisson --option rippa.cmin=1
EXPECT_STATUS=2 expect_fail "--option without =" "KEY=VALUE" -- "$FROND" pde poisson --option tsvd.tol
EXPECT_STATUS=1 expect_fail "a missing polygon file names it" "$TMP/none.txt" -- \
  "$FROND" pde poisson --domain "polygon:$TMP/none.txt"
printf '0 0\n1 1\n1 0\n0 1\n' >"$TMP/bowtie.txt"
EXPECT_STATUS=1 expect_fail "a bowtie polygon names the file" "$TMP/bowtie.txt" -- \
  "$FROND" pde poisson --domain "polygon:$TMP/bowtie.txt"
EXPECT_STATUS=1 expect_fail "PHS r^3 with p = 1 cannot converge" "degree" -- \
  "$FROND" pde poisson --degree 1
EXPECT_STATUS=1 expect_fail "kansa refuses TPS" "Laplacian" -- \
  "$FROND" pde poisson --method kansa --kernel tps
EXPECT_STATUS=1 expect_fail "a shape for a kernel without one" "no shape parameter" -- \
  "$FROND" pde poisson --shape 0.1
EXPECT_STATUS=1 expect_fail "a dense solver for rbf-fd" "sparse" -- \
  "$FROND" pde poisson --solver lu
EXPECT_STATUS=1 expect_fail "a stencil too small for the degree" "--stencil 16" -- \
  "$FROND" pde poisson --stencil 12
if expect_ok "frond help pde" -- "$FROND" help pde; then
  check "the help names the output line" grep -q "max_error=" "$OUT"
fi

finish
