#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# frond interp: output shape and order, interpolation at the sites,
# polynomial reproduction, gradients and Laplacians, every kernel, shape
# strategy and solver, input formats.
. "$(dirname "$0")/common.sh"

# ---- data --------------------------------------------------------------------
random_sites 200 12345 >"$TMP/sites.txt"
with_values '1 + x + 2*y' <"$TMP/sites.txt" >"$TMP/lin.txt"
with_values 'x*x + y*y' <"$TMP/sites.txt" >"$TMP/quad.txt"
# A non-polynomial surface, so that exactness at the sites is not an artefact
# of reproducing a polynomial.
with_values 'exp(-((x-0.4)^2 + (y-0.6)^2) * 3) + 0.5*sin(3*x)' <"$TMP/sites.txt" >"$TMP/bump.txt"
{
  random_sites 50 777
  echo "0.25 0.75"
  echo "0.25 0.75" # queries may repeat
  echo "1.5 -0.25" # outside the hull of the sites
  echo "-0.5 1.2"
} >"$TMP/q.txt"
NQ=$(count_lines "$TMP/q.txt")
# Interior queries only (for quantities that degrade near the boundary).
random_sites 40 4242 | awk '{ printf "%.6f %.6f\n", 0.2 + 0.6*$1, 0.2 + 0.6*$2 }' >"$TMP/qin.txt"

# same_xy OUT QUERY: the first two columns of OUT are QUERY's rows, in order.
same_xy() {
  [ "$(count_lines "$1")" -eq "$(count_lines "$2")" ] &&
    paste -d ' ' "$1" "$2" | awk -v nf="$3" '
      NF != nf + 2 { bad = 1 }
      { dx = $1 - $(nf + 1); dy = $2 - $(nf + 2)
        if (dx < 0) dx = -dx; if (dy < 0) dy = -dy
        if (dx > 1e-12 || dy > 1e-12) bad = 1 }
      END { exit bad }'
}

# all_finite FILE: every field of every line is a finite number.
all_finite() {
  awk '{ for (i = 1; i <= NF; i++) if ($i !~ /^[-+]?[0-9.]+([eE][-+]?[0-9]+)?$/) bad = 1 }
       END { exit bad }' "$1"
}

# ---- output layout -----------------------------------------------------------
if expect_ok "default fit runs" -- "$FROND" interp --scheme rbf --scheme rbf "$TMP/lin.txt" "$TMP/q.txt"; then
  check "one line per query, in query order, 3 columns" same_xy "$OUT" "$TMP/q.txt" 3
  check "all values finite" all_finite "$OUT"
  cp "$OUT" "$TMP/default.out"
  check "repeated queries give repeated lines" \
    test "$(sed -n "$((NQ - 3))p" "$OUT")" = "$(sed -n "$((NQ - 2))p" "$OUT")"
fi

# ---- exact at the sites ------------------------------------------------------
cut -d ' ' -f 1,2 "$TMP/lin.txt" >"$TMP/qs.txt"
# at_sites DATA: the largest |value - f| over the sites, from $OUT.
at_sites() {
  paste -d ' ' "$OUT" "$1" | awk '
    { e = $3 - $6; if (e < 0) e = -e; if (e > m) m = e } END { printf "%.3g\n", m + 0 }'
}
# A well-conditioned c (Franke's, or a fixed one) keeps the full rank, so the
# interpolant is exact at the sites to rounding.
for f in lin bump; do
  for shape in franke 0.1; do
    if expect_ok "$f, --shape $shape, at the data sites" -- \
      "$FROND" interp --scheme rbf --shape "$shape" "$TMP/$f.txt" "$TMP/qs.txt"; then
      d=$(at_sites "$TMP/$f.txt")
      check "$f, --shape $shape: values at the sites reproduce f to 1e-8 ($d)" le "$d" 1e-8
    fi
  done
done
# Rippa's c (the default) may sit where tsvd truncates the system, which
# costs exactness at the sites beyond rounding; 1e-6 still holds.
for f in lin bump; do
  if expect_ok "$f, default (rippa) at the data sites" -- \
    "$FROND" interp --scheme rbf --scheme rbf "$TMP/$f.txt" "$TMP/qs.txt"; then
    d=$(at_sites "$TMP/$f.txt")
    check "$f, default: values at the sites reproduce f to 1e-6 ($d)" le "$d" 1e-6
  fi
done
if expect_ok "tps at the data sites" -- "$FROND" interp --scheme rbf --kernel tps "$TMP/bump.txt" "$TMP/qs.txt"
then
  d=$(at_sites "$TMP/bump.txt")
  check "tps: values at the sites reproduce f to 1e-8 ($d)" le "$d" 1e-8
fi

# ---- polynomial reproduction --------------------------------------------------
if expect_ok "tps fit" -- "$FROND" interp --scheme rbf --kernel tps "$TMP/lin.txt" "$TMP/q.txt"; then
  d=$(max_abs_diff "$OUT" 3 '1 + x + 2*y')
  check "tps (degree 1) reproduces a linear function everywhere to 1e-6 ($d)" le "$d" 1e-6
fi
if expect_ok "tps --gradient" -- "$FROND" interp --scheme rbf --kernel tps --gradient "$TMP/lin.txt" "$TMP/q.txt"
then
  check "--gradient prints 5 columns in query order" same_xy "$OUT" "$TMP/q.txt" 5
  dx=$(max_abs_diff "$OUT" 4 1)
  dy=$(max_abs_diff "$OUT" 5 2)
  check "gradient of 1 + x + 2y is (1, 2) to 1e-5 ($dx, $dy)" le "$(echo "$dx $dy" |
    awk '{ print ($1 > $2 ? $1 : $2) }')" 1e-5
fi
if expect_ok "phs3 degree 2 --gradient --laplacian" -- \
  "$FROND" interp --scheme rbf --kernel phs3 --degree 2 --gradient --laplacian "$TMP/quad.txt" "$TMP/q.txt"
then
  check "--gradient --laplacian prints 6 columns" same_xy "$OUT" "$TMP/q.txt" 6
  d=$(max_abs_diff "$OUT" 3 'x*x + y*y')
  check "degree 2 reproduces x^2 + y^2 to 1e-6 ($d)" le "$d" 1e-6
  dx=$(max_abs_diff "$OUT" 4 '2*x')
  dy=$(max_abs_diff "$OUT" 5 '2*y')
  check "gradient of x^2 + y^2 is (2x, 2y) to 1e-5 ($dx, $dy)" le "$(echo "$dx $dy" |
    awk '{ print ($1 > $2 ? $1 : $2) }')" 1e-5
  d=$(max_abs_diff "$OUT" 6 4)
  check "Laplacian of x^2 + y^2 is 4 to 1e-5 ($d)" le "$d" 1e-5
fi
if expect_ok "--laplacian alone" -- "$FROND" interp --scheme rbf --laplacian "$TMP/bump.txt" "$TMP/qin.txt"; then
  check "--laplacian alone prints 4 columns" same_xy "$OUT" "$TMP/qin.txt" 4
  check "Laplacian values finite" all_finite "$OUT"
fi

# ---- shape strategies -----------------------------------------------------------
for shape in 0.3 franke hardy rippa; do
  if expect_ok "--shape $shape runs" -- "$FROND" interp --scheme rbf --shape "$shape" "$TMP/bump.txt" \
    "$TMP/qin.txt"; then
    check "--shape $shape: one finite line per query" same_xy "$OUT" "$TMP/qin.txt" 3
    check "--shape $shape: values finite" all_finite "$OUT"
  fi
done
if expect_ok "--option shape=0.3" -- "$FROND" interp --scheme rbf --option shape=0.3 "$TMP/bump.txt" \
  "$TMP/qin.txt"; then
  cp "$OUT" "$TMP/opt.out"
  run "$FROND" interp --scheme rbf --shape 0.3 "$TMP/bump.txt" "$TMP/qin.txt"
  check "--option shape=0.3 equals --shape 0.3" same_numbers "$OUT" "$TMP/opt.out"
fi
expect_ok "--norm l2 runs" -- "$FROND" interp --scheme rbf --norm l2 "$TMP/bump.txt" "$TMP/qin.txt"
expect_ok "--tsvd-tol 1e-12 runs" -- "$FROND" interp --scheme rbf --tsvd-tol 1e-12 "$TMP/bump.txt" \
  "$TMP/qin.txt"

# ---- every kernel ---------------------------------------------------------------
for k in mq imq gaussian tps phs3 phs5 phs7 wendland-c2 wendland-c4 wendland-c6; do
  if expect_ok "--kernel $k runs" -- "$FROND" interp --scheme rbf --kernel "$k" "$TMP/bump.txt" "$TMP/q.txt"
  then
    check "--kernel $k: one line per query" same_xy "$OUT" "$TMP/q.txt" 3
    check "--kernel $k: values finite" all_finite "$OUT"
  fi
done

# ---- solvers agree on a well-conditioned system -------------------------------------
# IMQ without polynomial part is symmetric positive definite, so Cholesky
# applies; c = 0.1 keeps the condition number moderate for 200 sites.
for s in lu cholesky tsvd; do
  if expect_ok "--solver $s (imq, c 0.1, degree -1)" -- \
    "$FROND" interp --scheme rbf --kernel imq --shape 0.1 --degree -1 --solver "$s" "$TMP/bump.txt" \
    "$TMP/q.txt"; then
    cp "$OUT" "$TMP/solver-$s.out"
  fi
done
# agree A B: values of two outputs within 1e-6.
agree() {
  [ -s "$1" ] && [ -s "$2" ] && paste -d ' ' "$1" "$2" |
    awk '{ d = $3 - $6; if (d < 0) d = -d; if (d > 1e-6) bad = 1 } END { exit bad }'
}
check "lu and tsvd agree to 1e-6" agree "$TMP/solver-lu.out" "$TMP/solver-tsvd.out"
check "cholesky and tsvd agree to 1e-6" agree "$TMP/solver-cholesky.out" "$TMP/solver-tsvd.out"
if expect_ok "--solver lu with mq degree 0" -- \
  "$FROND" interp --scheme rbf --shape 0.1 --solver lu "$TMP/bump.txt" "$TMP/q.txt"; then
  cp "$OUT" "$TMP/mq-lu.out"
  run "$FROND" interp --scheme rbf --shape 0.1 --solver tsvd "$TMP/bump.txt" "$TMP/q.txt"
  check "mq: lu and tsvd agree to 1e-6" agree "$TMP/mq-lu.out" "$OUT"
fi

# ---- input formats ------------------------------------------------------------------
if [ -s "$TMP/default.out" ]; then
  {
    echo "# x, y, f written by a spreadsheet"
    echo
    awk '{ printf "%s,%s,\t%s\r\n", $1, $2, $3 }' "$TMP/lin.txt"
  } >"$TMP/lin.csv"
  if expect_ok "commas, tabs, CRLF, comments and blank lines" -- \
    "$FROND" interp --scheme rbf --scheme rbf "$TMP/lin.csv" "$TMP/q.txt"; then
    check "CSV data gives the same output" same_numbers "$OUT" "$TMP/default.out"
  fi
  "$FROND" interp --scheme rbf - "$TMP/q.txt" <"$TMP/lin.txt" >"$OUT" 2>"$ERR"
  check "DATA from standard input gives the same output" same_numbers "$OUT" "$TMP/default.out"
  "$FROND" interp --scheme rbf --scheme rbf "$TMP/lin.txt" - <"$TMP/q.txt" >"$OUT" 2>"$ERR"
  check "QUERY from standard input gives the same output" same_numbers "$OUT" "$TMP/default.out"
  if expect_ok "--extrapolate is accepted" -- \
    "$FROND" interp --scheme rbf --extrapolate "$TMP/lin.txt" "$TMP/q.txt"; then
    check "--extrapolate changes nothing for rbf" same_numbers "$OUT" "$TMP/default.out"
  fi
  if expect_ok "--kernel=mq --scheme=rbf (= syntax)" -- \
    "$FROND" interp --kernel=mq --scheme=rbf "$TMP/lin.txt" "$TMP/q.txt"; then
    check "--name=value is --name value" same_numbers "$OUT" "$TMP/default.out"
  fi
fi

# ---- every accepted option takes effect; the others are refused ---------------------
EXPECT_STATUS=2 expect_fail "linear refuses --kernel" "fits no RBF" -- \
  "$FROND" interp --scheme linear --kernel tps "$TMP/lin.txt" "$TMP/q.txt"
EXPECT_STATUS=2 expect_fail "ct-nielson refuses a Rippa option" "rippa.cmin" -- \
  "$FROND" interp --scheme ct-nielson --option rippa.cmin=5 "$TMP/lin.txt" "$TMP/q.txt"
EXPECT_STATUS=2 expect_fail "ct-lsq refuses --norm" "rippa.norm" -- \
  "$FROND" interp --scheme ct-lsq --norm l2 "$TMP/lin.txt" "$TMP/q.txt"
EXPECT_STATUS=2 expect_fail "ct-rbf-global refuses local.neighbors" "ct-rbf-local only" -- \
  "$FROND" interp --scheme ct-rbf-global --option local.neighbors=8 "$TMP/lin.txt" "$TMP/q.txt"
expect_fail "ct-rbf-global reads Rippa's interval" "empty interval" -- \
  "$FROND" interp --scheme ct-rbf-global --option rippa.cmin=5 --option rippa.cmax=1 \
  "$TMP/lin.txt" "$TMP/q.txt"
awk 'NR > 1 { printf "%.17g %.17g %.17g\n", $1, $2, sin(3 * $1) * cos(2 * $2) }' "$TMP/lin.txt" \
  >"$TMP/wave.txt"
"$FROND" interp --scheme ct-rbf-global "$TMP/wave.txt" "$TMP/q.txt" >"$TMP/g0.out" 2>/dev/null
for o in "--norm l2" "--option rippa.scan=3"; do
  # shellcheck disable=SC2086
  "$FROND" interp --scheme ct-rbf-global $o "$TMP/wave.txt" "$TMP/q.txt" >"$OUT" 2>/dev/null
  check "ct-rbf-global: $o changes the fit" bash -c "! cmp -s '$OUT' '$TMP/g0.out'"
done

# ---- far from the sites: nan and one warning, not rounding noise --------------------
printf '0.5 0.5\n1e20 1e20\n' >"$TMP/far.txt"
if expect_ok "a query at (1e20, 1e20)" -- "$FROND" interp --scheme rbf "$TMP/wave.txt" "$TMP/far.txt"; then
  check "  it prints nan" eval 'tail -n 1 "$OUT" | grep -qw nan'
  check "  the query inside keeps its value" eval '! head -n 1 "$OUT" | grep -qw nan'
  check "  one warning names it" grep -q "so far from the sites" "$ERR"
fi

# ---- duplicates merged on request --------------------------------------------------
{
  echo "0 0 1"
  echo "1 0 1"
  echo "0 1 1"
  echo "1 1 1"
  echo "0.5 0.5 1"
  echo "0.5 0.5 3"
} >"$TMP/dup.txt"
echo "0.5 0.5" >"$TMP/qdup.txt"
if expect_ok "--merge-duplicates" -- \
  "$FROND" interp --scheme rbf --merge-duplicates --kernel tps "$TMP/dup.txt" "$TMP/qdup.txt"; then
  d=$(max_abs_diff "$OUT" 3 2)
  check "merged site takes the mean value 2 ($d)" le "$d" 1e-8
fi

# ---- a warning is one stderr line, and the result still comes ---------------------
# A Gaussian this flat is numerically singular; tsvd truncates and says so.
run "$FROND" interp --scheme rbf --kernel gaussian --shape 5 "$TMP/bump.txt" "$TMP/q.txt"
check "a fit warning: exit 0, one line per query" \
  eval 'test "$STATUS" -eq 0 && test "$(count_lines "$OUT")" -eq "$NQ"'
check "a fit warning is exactly one stderr line" \
  eval 'test "$(count_lines "$ERR")" -eq 1 && grep -q "^frond interp: warning: .*bump.txt" "$ERR"'
check "the warning says 'warning' once" \
  eval 'test "$(grep -o "warning" "$ERR" | wc -l)" -eq 1'

# ---- verbose --------------------------------------------------------------------------
run "$FROND" interp --scheme rbf -v "$TMP/lin.txt" "$TMP/q.txt"
check "--verbose exits 0" test "$STATUS" -eq 0
check "--verbose says it is fitting" grep -q '^frond interp: fitting 200 sites' "$ERR"
check "--verbose reports c, degree, rank and rcond" \
  grep -q '^frond interp: kernel mq, c .*degree 0, rank .*rcond' "$ERR"
check "--verbose leaves stdout unchanged" same_numbers "$OUT" "$TMP/default.out"

# ---- help ---------------------------------------------------------------------------------
run "$FROND" interp --scheme rbf --help
check "interp --help exits 0 with usage on stdout" \
  eval 'test "$STATUS" -eq 0 && grep -q "^usage: frond interp" "$OUT" && test ! -s "$ERR"'
lists_kernels() {
  local k
  for k in mq imq gaussian tps phs3 phs5 phs7 wendland-c2 wendland-c4 wendland-c6; do
    grep -qw -- "$k" "$OUT" || return 1
  done
}
check "interp --help lists every kernel" lists_kernels
run "$FROND" help interp
check "frond help interp is interp --help" \
  eval 'test "$STATUS" -eq 0 && grep -q "^usage: frond interp" "$OUT"'
run "$FROND" --help
check "frond --help lists the subcommands" \
  eval 'test "$STATUS" -eq 0 && grep -qw interp "$OUT" && grep -qw shape "$OUT"'
run "$FROND" --version
check "frond --version" \
  eval 'test "$STATUS" -eq 0 && grep -Eq "^frond [0-9]+\.[0-9]+\.[0-9]+$" "$OUT"'

# ---- a kernel without a shape parameter names no c in its warnings ----------------------------
random_sites 300 3 | with_values 'sin(3*x)' >"$TMP/p7.txt"
if expect_ok "phs7 on 300 sites with lu" -- "$FROND" interp --scheme rbf --kernel phs7 --solver lu \
  "$TMP/p7.txt" "$TMP/q.txt"; then
  check "  its ill-conditioning warning names no c" eval \
    'grep -q "ill-conditioned" "$ERR" && ! grep -q "c = " "$ERR"'
fi

# ---- numbers are printed so that they read back exactly --------------------------------------
printf '0 0 0.1\n1 0 0.30000000000000004\n0 1 0.33333333333333331\n' >"$TMP/exact.txt"
printf '0.30000000000000004 1e-300\n1 0\n0 1\n' >"$TMP/exactq.txt"
if expect_ok "interp --scheme linear on three sites" -- "$FROND" interp --scheme linear \
  "$TMP/exact.txt" "$TMP/exactq.txt"; then
  check "  query coordinates read back exactly" \
    eval 'head -n 1 "$OUT" | awk "{ exit !(\$1 == \"0.30000000000000004\" && \$2 == \"1e-300\") }"'
  check "  values at the sites read back exactly" \
    eval 'sed -n "2p;3p" "$OUT" | awk "{ print \$3 }" | tr "\n" " " | grep -qx "0.30000000000000004 0.3333333333333333 "'
fi

# ---- a full disk is an error, not a silent truncation -------------------------------------
if [ -w /dev/full ]; then
  "$FROND" interp --scheme rbf --kernel tps "$TMP/lin.txt" "$TMP/q.txt" >/dev/full 2>"$ERR"
  STATUS=$?
  : >"$OUT"
  check "writing to a full disk fails with one line" eval \
    'test "$STATUS" -eq 1 && test "$(count_lines "$ERR")" -eq 1 && grep -q "write error" "$ERR"'
fi

finish
