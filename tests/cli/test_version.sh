#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# The versions agree: `frond --version` prints configure's package version
# (AC_INIT), as do the header <frond/version.h> and the man page, and the
# shared library's soname carries libtool's CURRENT - AGE (doc/versioning.md).
# automake sets FROND_PACKAGE_VERSION, FROND_SOVERSION and FROND_BUILDDIR.
. "$(dirname "$0")/common.sh"

version=${FROND_PACKAGE_VERSION:?set by make check (the package version)}

run "$FROND" --version
check "frond --version exits 0 with nothing on stderr" eval 'test "$STATUS" -eq 0 && test ! -s "$ERR"'
check "frond --version prints 'frond $version', one line" \
  eval 'test "$(cat "$OUT")" = "frond $version" && test "$(count_lines "$OUT")" -eq 1'

header=${FROND_BUILDDIR:-$CLI_TEST_DIR/../..}/lib/frond/version.h
if [ -f "$header" ]; then
  check "<frond/version.h> defines FROND_VERSION \"$version\"" \
    grep -qx "#define FROND_VERSION \"$version\"" "$header"
  parts=$(awk '$1 == "#define" && $2 ~ /^FROND_VERSION_(MAJOR|MINOR|PATCH)$/ { v[$2] = $3 }
    END { print v["FROND_VERSION_MAJOR"] "." v["FROND_VERSION_MINOR"] "." v["FROND_VERSION_PATCH"] }' "$header")
  check "its MAJOR.MINOR.PATCH macros make $version" test "$parts" = "$version"
else
  fail "no generated header $header"
fi

# the man page's title line names the version it documents
man_version=$(awk '$1 == ".TH" { for (i = 2; i <= NF; i++) if ($i ~ /^"?frond$/) { v = $(i + 1); gsub(/"/, "", v); print v; exit } }' \
  "$FROND_SRCDIR/doc/frond.1")
check "doc/frond.1 documents frond $version (its .TH line says '${man_version}')" test "$man_version" = "$version"

# the soname: libfrond.so.N with N = CURRENT - AGE of -version-info
so=${FROND_BUILDDIR:-$CLI_TEST_DIR/../..}/lib/.libs/libfrond.so
if [ -e "$so" ] && command -v readelf >/dev/null 2>&1; then
  soname=$(readelf -d "$so" | sed -n 's/.*(SONAME).*\[\(.*\)\]/\1/p')
  check "libfrond.so's soname is libfrond.so.${FROND_SOVERSION:-?} ($soname)" \
    test "$soname" = "libfrond.so.${FROND_SOVERSION:-?}"
else
  echo "# no shared libfrond (--disable-shared) or no readelf: soname not checked"
fi

finish
