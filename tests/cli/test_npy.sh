#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# frond interp, shape and compare with NumPy .npy files: numpy reads frond's
# results and frond reads numpy's arrays, bit for bit; results in batches
# equal those of one batch; every malformed file is refused in one line
# naming it; outputs appear whole or not at all, never over an input; the
# progress line on a terminal.
. "$(dirname "$0")/common.sh"

# numpy is in Debian's python3-numpy, for /usr/bin/python3 (another python3
# on PATH may lack it); the malformed files need only struct.
NUMPY=
for py in /usr/bin/python3 python3; do
  if "$py" -c 'import numpy' 2>/dev/null; then NUMPY=$py; break; fi
done
PY=${NUMPY:-$(command -v python3 || true)}
if [ -z "$PY" ]; then
  echo "skipped: no python3 to write .npy files"
  exit 77
fi

# ---- data: text, and the same numbers as .npy --------------------------------
random_sites 300 4711 | with_values 'sin(3*x)*cos(2*y) + x*y' >"$TMP/d.txt"
random_sites 20000 99 >"$TMP/q.txt"
echo "1.5 -0.25" >>"$TMP/q.txt" # outside the hull: nan
# npy_of TEXT NPY [fortran]: the numbers of TEXT (exact: shortest round-trip
# decimals) as a C-order (or Fortran-order) '<f8' array, with struct only.
npy_of() {
  "$PY" - "$1" "$2" "${3-}" <<'EOF'
import struct, sys
rows = [[float(t) for t in line.split()] for line in open(sys.argv[1]) if line.strip()]
n, c = len(rows), len(rows[0])
fortran = sys.argv[3] == "fortran"
d = "{'descr': '<f8', 'fortran_order': %s, 'shape': (%d, %d), }" % (fortran, n, c)
h = d + " " * ((64 - (10 + len(d) + 1) % 64) % 64) + "\n"
vals = [r[j] for j in range(c) for r in rows] if fortran else [v for r in rows for v in r]
with open(sys.argv[2], "wb") as f:
    f.write(b"\x93NUMPY\x01\x00" + struct.pack("<H", len(h)) + h.encode())
    f.write(struct.pack("<%dd" % len(vals), *vals))
EOF
}
npy_of "$TMP/d.txt" "$TMP/d.npy"
cp "$TMP/d.npy" "$TMP/d.npy.orig"
npy_of "$TMP/q.txt" "$TMP/q.npy"
npy_of "$TMP/q.txt" "$TMP/qf.npy" fortran

# ---- the same results from every format ----------------------------------------
if expect_ok "text in, text out" -- "$FROND" interp --scheme ct-nielson --gradient "$TMP/d.txt" "$TMP/q.txt"; then
  cp "$OUT" "$TMP/ref.txt"
fi
npy_of "$TMP/ref.txt" "$TMP/ref.npy" 2>/dev/null || true # nan: float('nan') packs fine
expect_ok "npy in, npy out" -- "$FROND" interp --scheme ct-nielson --gradient -o "$TMP/a.npy" "$TMP/d.npy" "$TMP/q.npy"
check "npy output equals the text output, bit for bit" cmp -s "$TMP/a.npy" "$TMP/ref.npy"
check "nothing on stdout with --output" test ! -s "$OUT"
expect_ok "text queries, npy out (row count set at the end)" -- \
  "$FROND" interp --scheme ct-nielson --gradient --output="$TMP/b.npy" "$TMP/d.txt" "$TMP/q.txt"
check "the same bytes" cmp -s "$TMP/b.npy" "$TMP/ref.npy"
expect_ok "Fortran-order queries" -- "$FROND" interp --scheme ct-nielson --gradient -o "$TMP/c.npy" "$TMP/d.npy" "$TMP/qf.npy"
check "the same bytes" cmp -s "$TMP/c.npy" "$TMP/ref.npy"
expect_ok "npy queries, text out to a file" -- "$FROND" interp --scheme ct-nielson --gradient -o "$TMP/c.txt" "$TMP/d.npy" "$TMP/q.npy"
check "the same text" cmp -s "$TMP/c.txt" "$TMP/ref.txt"
expect_ok "values only" -- "$FROND" interp --scheme ct-nielson -o "$TMP/ref3.npy" "$TMP/d.npy" "$TMP/q.npy"
expect_ok "-o - is standard output" -- "$FROND" interp --scheme ct-nielson --gradient -o - "$TMP/d.npy" "$TMP/q.npy"
check "the same text" cmp -s "$OUT" "$TMP/ref.txt"

# ---- batches: the results of one batch, to the bit ---------------------------------
for scheme in ct-nielson "rbf --shape 0.3 --gradient --laplacian"; do
  # shellcheck disable=SC2086
  FROND_INTERP_BATCH=1048576 run "$FROND" interp --scheme $scheme -o "$TMP/one.npy" "$TMP/d.txt" "$TMP/q.txt"
  # shellcheck disable=SC2086
  FROND_INTERP_BATCH=4096 run "$FROND" interp --scheme $scheme -o "$TMP/many.npy" "$TMP/d.txt" "$TMP/q.txt"
  check "$scheme: 5 batches of 4096 give one batch's bytes" cmp -s "$TMP/one.npy" "$TMP/many.npy"
  # shellcheck disable=SC2086
  FROND_INTERP_BATCH=4096 run "$FROND" interp --scheme $scheme "$TMP/d.txt" "$TMP/q.npy"
  cp "$OUT" "$TMP/many.txt"
  # shellcheck disable=SC2086
  FROND_INTERP_BATCH=1048576 run "$FROND" interp --scheme $scheme "$TMP/d.txt" "$TMP/q.npy"
  check "$scheme: and the same text" cmp -s "$OUT" "$TMP/many.txt"
done
EXPECT_STATUS=2 expect_fail "a bad batch size" "FROND_INTERP_BATCH must be a positive integer" -- \
  env FROND_INTERP_BATCH=x "$FROND" interp "$TMP/d.txt" "$TMP/q.txt"

# ---- numpy itself ----------------------------------------------------------------------
if [ -n "$NUMPY" ]; then
  "$NUMPY" - "$TMP" <<'EOF'
import numpy as np, sys
t = sys.argv[1]
rng = np.random.default_rng(5)
d = rng.random((400, 3)); d[:, 2] = np.sin(4 * d[:, 0]) + d[:, 1] ** 2
q = rng.random((3000, 2))
np.save(t + "/np_d.npy", d)
np.save(t + "/np_q.npy", q)
np.save(t + "/np_qf.npy", np.asfortranarray(q))
with open(t + "/np_q3.npy", "wb") as f:
    np.lib.format.write_array(f, q, version=(3, 0))
np.savetxt(t + "/np_d.txt", d, fmt="%.17g")
np.savetxt(t + "/np_q.txt", q, fmt="%.17g")
EOF
  expect_ok "numpy.save's files" -- "$FROND" interp --scheme ct-nielson -o "$TMP/np_out.npy" "$TMP/np_d.npy" "$TMP/np_q.npy"
  expect_ok "Fortran order and version 3.0" -- "$FROND" interp --scheme ct-nielson -o "$TMP/np_out_f.npy" "$TMP/np_d.npy" "$TMP/np_qf.npy"
  expect_ok "version 3.0" -- "$FROND" interp --scheme ct-nielson -o "$TMP/np_out_3.npy" "$TMP/np_d.npy" "$TMP/np_q3.npy"
  expect_ok "the same from %.17g text" -- "$FROND" interp --scheme ct-nielson "$TMP/np_d.txt" "$TMP/np_q.txt"
  cp "$OUT" "$TMP/np_out.txt"
  check "numpy.load reads frond's output: x y are numpy's queries, values the text's, bit for bit" \
    "$NUMPY" -c '
import numpy as np, sys
t = sys.argv[1]
a = np.load(t + "/np_out.npy"); q = np.load(t + "/np_q.npy"); txt = np.loadtxt(t + "/np_out.txt")
assert a.dtype == np.float64 and a.shape == (3000, 3) and a.flags.c_contiguous
assert np.array_equal(a[:, :2], q)
assert np.array_equal(a, txt, equal_nan=True)
for o in ("/np_out_f.npy", "/np_out_3.npy"):
    assert np.array_equal(np.load(t + o), a, equal_nan=True)
' "$TMP"
  check "numpy.load reads the header patched at the end" "$NUMPY" -c '
import numpy as np, sys
a = np.load(sys.argv[1] + "/b.npy"); assert a.shape == (20001, 5), a.shape
assert np.isnan(a[-1, 2]) and np.isfinite(a[:, :2]).all()' "$TMP"
fi

# ---- shape and compare take .npy too ---------------------------------------------------
expect_ok "shape: text" -- "$FROND" shape --strategy hardy "$TMP/d.txt"
cp "$OUT" "$TMP/shape.txt"
expect_ok "shape: npy" -- "$FROND" shape --strategy hardy "$TMP/d.npy"
check "the same c" cmp -s "$OUT" "$TMP/shape.txt"
expect_ok "shape rippa: npy" -- "$FROND" shape --strategy rippa "$TMP/d.npy"
cut -d ' ' -f 1,2 "$TMP/d.txt" >"$TMP/sites.txt"
npy_of "$TMP/sites.txt" "$TMP/sites.npy"
expect_ok "shape: x y sites as npy" -- "$FROND" shape --strategy franke "$TMP/sites.npy"
expect_ok "compare: npy data" -- "$FROND" compare "$TMP/d.npy" --holdout 0.2 --schemes linear
expect_ok "compare --function: x y npy sites" -- "$FROND" compare "$TMP/sites.npy" --function 1 --schemes linear

# ---- refusals: one line naming the file and the reason ---------------------------------
# bad NAME HEADER-DICT [DATA-BYTES-EXPR] [PREFIX]: a .npy file by hand
bad() {
  "$PY" - "$TMP/$1" "$2" "${3-}" "${4-}" <<'EOF'
import struct, sys, math
path, d, data, prefix = sys.argv[1:5]
h = d + " " * ((64 - (10 + len(d) + 1) % 64) % 64) + "\n"
pre = eval(prefix) if prefix else b"\x93NUMPY\x01\x00" + struct.pack("<H", len(h))
body = eval(data) if data else struct.pack("<12d", *[0.1 * k for k in range(12)])
open(path, "wb").write(pre + h.encode() + body)
EOF
}
C43="{'descr': '<f8', 'fortran_order': False, 'shape': (4, 3), }"
bad f4.npy "{'descr': '<f4', 'fortran_order': False, 'shape': (4, 3), }"
bad be.npy "{'descr': '>f8', 'fortran_order': False, 'shape': (4, 3), }"
bad 1d.npy "{'descr': '<f8', 'fortran_order': False, 'shape': (12,), }"
bad 3d.npy "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 2, 3), }"
bad cols.npy "{'descr': '<f8', 'fortran_order': False, 'shape': (6, 2), }"
bad short.npy "{'descr': '<f8', 'fortran_order': False, 'shape': (5, 3), }"
bad long.npy "{'descr': '<f8', 'fortran_order': False, 'shape': (3, 3), }"
bad magic.npy "$C43" "" 'b"\x93NUMPZ\x01\x00" + struct.pack("<H", len(h))'
bad v4.npy "$C43" "" 'b"\x93NUMPY\x04\x00" + struct.pack("<H", len(h))'
bad lie.npy "$C43" "" 'b"\x93NUMPY\x01\x00" + struct.pack("<H", len(h) + 16)'
bad nan.npy "$C43" 'struct.pack("<12d", *[0.1, 0.2, 1, 0.3, float("nan"), 2, 0.5, 0.6, 3, 0.7, 0.8, 4])'
bad dup.npy "$C43" 'struct.pack("<12d", *[0, 0, 1, 1, 0, 2, 0, 0, 3, 0, 1, 4])'
printf '\x93NUM' >"$TMP/tiny.npy"
: >"$TMP/empty.npy"
cp "$TMP/d.txt" "$TMP/text.npy"
for c in "f4.npy|dtype '<f4' is not float64 little-endian ('<f8')" \
  "be.npy|dtype '>f8' is not float64" \
  "1d.npy|1-D array, shape (12,): expected 2-D" \
  "3d.npy|3-D array, shape (2, 2, 3)" \
  "cols.npy|shape (6, 2): expected 3 columns (x y f)" \
  "short.npy|truncated .npy data: 96 of the 120 bytes that shape (5, 3) needs" \
  "long.npy|24 bytes after the data that shape (3, 3) holds" \
  "magic.npy|not a .npy file (bad magic)" \
  "text.npy|not a .npy file (bad magic)" \
  "v4.npy|unsupported .npy version 4.0" \
  "lie.npy|malformed .npy header: bytes after the dictionary" \
  "tiny.npy|file too short for a .npy header (4 bytes)" \
  "empty.npy|file too short for a .npy header (0 bytes)" \
  "nan.npy|row 1, column 1 (numbered from 0): non-finite value nan" \
  "dup.npy|duplicate sites at rows 0 and 2 (numbered from 0): (0, 0)" \
  "missing.npy|cannot open: No such file or directory"; do
  f=${c%%|*}
  EXPECT_STATUS=1 expect_fail "data $f refused" "frond interp: $TMP/$f: ${c#*|}" -- \
    "$FROND" interp -o "$TMP/out.npy" "$TMP/$f" "$TMP/q.npy"
done
EXPECT_STATUS=1 expect_fail "queries with 3 columns" "$TMP/d.npy: shape (300, 3): expected 2 columns (x y)" -- \
  "$FROND" interp "$TMP/d.txt" "$TMP/d.npy"
EXPECT_STATUS=1 expect_fail "shape: a bad npy" "frond shape: $TMP/f4.npy: dtype '<f4'" -- \
  "$FROND" shape --strategy hardy "$TMP/f4.npy"
EXPECT_STATUS=1 expect_fail "compare: a bad npy" "frond compare: $TMP/1d.npy: 1-D array" -- \
  "$FROND" compare "$TMP/1d.npy"
expect_ok "duplicates merged" -- "$FROND" interp --merge-duplicates --scheme linear "$TMP/dup.npy" "$TMP/q.npy"

# ---- outputs: whole or not at all, never over an input ---------------------------------
check "no output file after the refusals" test ! -e "$TMP/out.npy"
echo "keep me" >"$TMP/old.npy"
{ head -n 9000 "$TMP/q.txt"; echo "0.5 oops"; } >"$TMP/qbad.txt"
EXPECT_STATUS=1 expect_fail "a bad query line in a later batch" "$TMP/qbad.txt:9001: not a number: 'oops'" -- \
  env FROND_INTERP_BATCH=4096 "$FROND" interp --scheme ct-nielson -o "$TMP/old.npy" "$TMP/d.txt" "$TMP/qbad.txt"
check "the earlier file is untouched" test "$(cat "$TMP/old.npy")" = "keep me"
check "no temporary file left" test -z "$(find "$TMP" -name 'old.npy.*')"
EXPECT_STATUS=2 expect_fail "--output over DATA" "--output $TMP/d.npy would overwrite the input $TMP/d.npy" -- \
  "$FROND" interp -o "$TMP/d.npy" "$TMP/d.npy" "$TMP/q.npy"
EXPECT_STATUS=2 expect_fail "--output over QUERY, by another name" "would overwrite the input $TMP/q.txt" -- \
  "$FROND" interp -o "$TMP/./q.txt" "$TMP/d.txt" "$TMP/q.txt"
check "the inputs are intact" cmp -s "$TMP/d.npy" "$TMP/d.npy.orig"
EXPECT_STATUS=1 expect_fail "an output directory that does not exist" "$TMP/no/such/dir/o.npy" -- \
  "$FROND" interp -o "$TMP/no/such/dir/o.npy" "$TMP/d.txt" "$TMP/q.txt"

# ---- progress on a terminal ------------------------------------------------------------
# script(1) gives the command a terminal; its typescript goes to stdout.
if command -v script >/dev/null 2>&1 && script -qec true /dev/null >/dev/null 2>&1; then
  script -qec "FROND_INTERP_BATCH=4096 '$FROND' interp --scheme ct-nielson -o '$TMP/p.npy' '$TMP/d.txt' '$TMP/q.npy'" /dev/null >"$TMP/tty.txt" 2>&1
  check "progress: counts of the known total, ending at 100% on its own line" \
    grep -q "frond interp: evaluated 20001 of 20001 queries (100%)" "$TMP/tty.txt"
  check "and ends it with a newline" test "$(tail -c 1 "$TMP/tty.txt" | od -An -c | tr -d ' ')" = '\n'
  check "progress rewrites its line (carriage returns)" grep -q $'\r''frond interp: evaluated 4096 of 20001 queries (20%)' "$TMP/tty.txt"
  check "the results are the same" cmp -s "$TMP/p.npy" "$TMP/ref3.npy"
  script -qec "FROND_INTERP_BATCH=4096 '$FROND' interp --scheme ct-nielson -o '$TMP/p.npy' '$TMP/d.txt' '$TMP/q.txt'" /dev/null >"$TMP/tty.txt" 2>&1
  check "text queries: the share of the file" grep -q "frond interp: evaluated 20001 queries (100% of $TMP/q.txt)" "$TMP/tty.txt"
  script -qec "FROND_INTERP_BATCH=4096 '$FROND' interp --quiet --scheme ct-nielson -o '$TMP/p.npy' '$TMP/d.txt' '$TMP/q.npy'" /dev/null >"$TMP/tty.txt" 2>&1
  check "--quiet: no progress" test ! -s "$TMP/tty.txt"
  script -qec "'$FROND' interp --scheme ct-nielson -o '$TMP/p.npy' '$TMP/d.txt' '$TMP/q.npy'" /dev/null >"$TMP/tty.txt" 2>&1
  check "one batch: no progress" test ! -s "$TMP/tty.txt"
else
  echo "# script(1) cannot make a terminal here: progress not checked"
fi
expect_ok "--quiet without a terminal" -- "$FROND" interp -q --scheme ct-nielson "$TMP/d.txt" "$TMP/q.npy"
check "--help names --output and --quiet" sh -c "'$FROND' interp --help | grep -q -- '-o, --output FILE' && '$FROND' interp --help | grep -q -- '-q, --quiet'"

finish
