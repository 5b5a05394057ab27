#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# frond.pc and libfrond.a as a user meets them: `make install` into a scratch
# DESTDIR, then examples/rbf_basic.c compiled and linked with nothing but
#   cc rbf_basic.c $(pkg-config --static --cflags --libs frond)
# against the installed headers and the installed static library (the staged
# libfrond.so is removed, as in a static-only install).  The program must not
# need libfrond.so, must print the right numbers, and the same line as the
# build tree's examples/rbf_basic.  A second link takes the whole of
# libfrond.a (--whole-archive): every object is then in the program, so it
# links only if Libs.private names every library libfrond uses.
#
# Skips (77) when the static library is not built (--disable-static).
# automake sets FROND_BUILDDIR, FROND_SRCDIR, FROND_MAKE, FROND_CC,
# FROND_PKG_CONFIG and FROND_PACKAGE_VERSION.
set -u
: "${FROND_BUILDDIR:?set by make check}" "${FROND_SRCDIR:?set by make check}"
make=${FROND_MAKE:-make}
cc=${FROND_CC:-cc}
pkg_config=${FROND_PKG_CONFIG:-pkg-config}

la=$FROND_BUILDDIR/lib/libfrond.la
[ -f "$la" ] || { echo "ERROR: no $la: run make first"; exit 99; }
if grep -q "^old_library=''" "$la"; then
  echo "SKIP: libfrond.a is not built (configured with --disable-static)"
  exit 77
fi
command -v "$pkg_config" >/dev/null 2>&1 || { echo "SKIP: no pkg-config ($pkg_config)"; exit 77; }
command -v readelf >/dev/null 2>&1 || { echo "ERROR: readelf (binutils) not found"; exit 99; }

tmp=$(mktemp -d "${TMPDIR:-/tmp}/frond-static.XXXXXX") || exit 99
trap 'rm -rf "$tmp"' EXIT
stage=$tmp/stage
failures=0
fail() { echo "FAIL - $*"; failures=$((failures + 1)); }
ok() { echo "ok - $*"; }

# ---- make install DESTDIR=stage ------------------------------------------------
# MAKEFLAGS: the outer make's jobserver is not ours to use.
if ! (unset MAKEFLAGS MFLAGS; cd "$FROND_BUILDDIR" && "$make" -s install DESTDIR="$stage") \
     >"$tmp/install.log" 2>&1; then
  cat "$tmp/install.log"
  echo "FAIL - make install DESTDIR=$stage"
  exit 1
fi
ok "make install DESTDIR=..."
pc=$(find "$stage" -name frond.pc -path '*/pkgconfig/*' | head -n 1)
[ -n "$pc" ] || { echo "FAIL - no frond.pc installed under $stage"; exit 1; }

# The staged frond.pc, relocated into the stage the way a packager's tooling
# does: its absolute directory variables get the stage in front, nothing else
# in it changes.
mkdir -p "$tmp/pc"
sed -e "s|^prefix=/|prefix=$stage/|" -e "s|^exec_prefix=/|exec_prefix=$stage/|" \
    -e "s|^libdir=/|libdir=$stage/|" -e "s|^includedir=/|includedir=$stage/|" "$pc" >"$tmp/pc/frond.pc"
PKG_CONFIG_PATH=$tmp/pc${PKG_CONFIG_PATH:+:$PKG_CONFIG_PATH}
export PKG_CONFIG_PATH
libdir=$("$pkg_config" --variable=libdir frond)
case $libdir in
  "$stage"/*) ;;
  *) echo "FAIL - frond.pc's libdir ($libdir) is not in the stage"; exit 1 ;;
esac
[ -f "$libdir/libfrond.a" ] || { echo "FAIL - no libfrond.a in $libdir"; exit 1; }
rm -f "$libdir"/libfrond.so* "$libdir"/libfrond.la

version=$("$pkg_config" --modversion frond)
if [ "$version" = "${FROND_PACKAGE_VERSION:-}" ]; then ok "pkg-config --modversion frond is $version"
else fail "pkg-config --modversion frond is '$version', configure's version '${FROND_PACKAGE_VERSION:-}'"; fi

flags=$("$pkg_config" --static --cflags --libs frond) || { echo "FAIL - pkg-config --static frond"; exit 1; }
echo "# pkg-config --static --cflags --libs frond: $flags"

# ---- the README's example, linked statically ------------------------------------------
# shellcheck disable=SC2086
if "$cc" -o "$tmp/rbf_basic" "$FROND_SRCDIR/examples/rbf_basic.c" $flags >"$tmp/cc.log" 2>&1; then
  ok "rbf_basic.c links with pkg-config --static --cflags --libs frond"
else
  cat "$tmp/cc.log"
  echo "FAIL - rbf_basic.c does not link with: $cc ... $flags"
  exit 1
fi

needed=$(readelf -d "$tmp/rbf_basic" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p' | tr '\n' ' ')
echo "# NEEDED: $needed"
case " $needed" in
  *" libfrond"*) fail "the program needs a shared libfrond: $needed" ;;
  *) ok "the program does not need libfrond.so" ;;
esac
if readelf -Ws "$tmp/rbf_basic" | awk '$4 == "FUNC" && $7 != "UND" && $8 == "frond_rbf_fit" { f = 1 } END { exit !f }'; then
  ok "frond_rbf_fit is defined in the program itself"
else
  fail "frond_rbf_fit is not defined in the program"
fi

# Its output: "c = C, s(0.3, 0.7) = V (exact E), grad = (GX, GY)" for
# f = sin(3x) cos(2y): V near E = sin(0.9) cos(1.4), the gradient near
# (3 cos(0.9) cos(1.4), -2 sin(0.9) sin(1.4)).
if "$tmp/rbf_basic" >"$tmp/out" 2>"$tmp/err"; then ok "the static rbf_basic exits 0"
else fail "the static rbf_basic exits $?: $(cat "$tmp/err")"; fi
cat "$tmp/out"
if tr '(),=' '    ' <"$tmp/out" | awk '
    NR == 1 && NF == 11 && $1 == "c" && $3 == "s" && $4 == 0.3 && $5 == 0.7 && $7 == "exact" &&
    $9 == "grad" {
      c = $2; v = $6; e = $8; gx = $10; gy = $11
      te = sin(0.9) * cos(1.4); tgx = 3 * cos(0.9) * cos(1.4); tgy = -2 * sin(0.9) * sin(1.4)
      d = v - te; de = e - te; dx = gx - tgx; dy = gy - tgy
      ok = c > 0 && d * d < 1e-6 && de * de < 1e-12 && dx * dx < 4e-4 && dy * dy < 4e-4
      n++
    }
    END { exit !(n == 1 && NR == 1 && ok) }'; then
  ok "its value and gradient match sin(3x) cos(2y) at (0.3, 0.7)"
else
  fail "its output is not the interpolant of sin(3x) cos(2y): $(cat "$tmp/out")"
fi
built=$FROND_BUILDDIR/examples/rbf_basic
if [ -x "$built" ]; then
  if "$built" >"$tmp/built.out" 2>/dev/null && cmp -s "$tmp/out" "$tmp/built.out"; then
    ok "its output is the build tree's examples/rbf_basic's"
  else
    fail "the build tree's examples/rbf_basic printed: $(cat "$tmp/built.out")"
  fi
fi

# ---- every object of libfrond.a: Libs.private is complete -------------------------------
whole=$(printf '%s\n' "$flags" | awk '{
  for (i = 1; i <= NF; i++) if ($i == "-lfrond") $i = "-Wl,--whole-archive -lfrond -Wl,--no-whole-archive"
  print }')
# shellcheck disable=SC2086
if "$cc" -o "$tmp/rbf_whole" "$FROND_SRCDIR/examples/rbf_basic.c" $whole >"$tmp/cc-whole.log" 2>&1 &&
   "$tmp/rbf_whole" >"$tmp/whole.out" 2>/dev/null && cmp -s "$tmp/out" "$tmp/whole.out"; then
  ok "the whole of libfrond.a links with frond.pc's Libs.private, and runs"
else
  sed -n '1,30p' "$tmp/cc-whole.log"
  fail "the whole of libfrond.a does not link with frond.pc's Libs.private ($whole)"
fi

if [ "$failures" -ne 0 ]; then echo "$failures failure(s)"; exit 1; fi
echo "all passed"
