#!/bin/bash
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
# The man page doc/frond.1 in step with the command: every subcommand that
# `frond --help` lists has a section "FROND SUBCOMMAND" in the page, and the
# options that `frond help SUBCOMMAND` lists (its usage lines and its option
# lines) are exactly the options its section lists (the tags of its .TP
# items); every option the subcommand's parser takes (its cli_option table
# in cli/cmd_*.c) is in its help, and the help names no option the parser
# lacks.  The page renders without warnings (groff -man -ww, and
# mandoc -Tlint when installed).
. "$(dirname "$0")/common.sh"

MAN=$FROND_SRCDIR/doc/frond.1
if [ ! -r "$MAN" ]; then
  echo "ERROR: no man page at $MAN"
  exit 99
fi

# The option names (-x, --long-name) in the text on stdin, one per line, sorted.
option_names() {
  grep -oE '(^|[][ ,|(])--?[A-Za-z][A-Za-z0-9-]*' | sed -E 's/^[][ ,|(]//' | LC_ALL=C sort -u
}

# The options of `frond help CMD`: the usage lines (up to the first blank
# line) and the option lines (indented by 1 to 4 spaces and starting with a
# dash), of which the part before the description (two spaces) counts.
help_options() {
  "$FROND" help "$1" | awk '
    !usage_done && /^$/ { usage_done = 1; next }
    !usage_done { print; next }
    match($0, /^ +-/) && RLENGTH <= 5 {
      line = substr($0, RLENGTH)
      i = index(line, "  "); if (i) line = substr(line, 1, i - 1)
      print line
    }' | option_names
}

# The man page's section of CMD: the title "FROND CMD" (pde: "FROND PDE
# POISSON"), up to the next .SH.
man_section() {
  local title
  title="FROND $(printf '%s' "$1" | tr '[:lower:]' '[:upper:]')"
  awk -v want="$title" '
    /^\.SH/ { t = $0; sub(/^\.SH +/, "", t); gsub(/"/, "", t)
              inside = (t == want || index(t, want " ") == 1); next }
    inside' "$MAN"
}

# The options of CMD's section: the tag line after each .TP, with the
# macros, quotes and font escapes taken off.
man_options() {
  man_section "$1" | awk 'tag { print; tag = 0; next } /^\.TP/ { tag = 1 }' |
    sed -E -e 's/^\.[A-Z]+ *//' -e 's/\\-/-/g' -e 's/\\f[BIRP]//g' -e 's/\\&//g' -e 's/"//g' |
    option_names
}

# The options CMD's parser takes: the entries {"name", 'c' or 0, ...} of the
# cli_option table in cli/cmd_CMD.c.
parser_options() {
  local src=$FROND_SRCDIR/cli/cmd_$(printf '%s' "$1" | tr - _).c
  [ -r "$src" ] || return 1
  awk '/static const cli_option/ { inside = 1 } inside { print } inside && /NULL, *0, *0, *0/ { inside = 0 }' \
    "$src" | grep -oE '\{"[a-z][a-z0-9-]*", *('"'"'[A-Za-z]'"'"'|0)' |
    sed -E -e 's/^\{"([a-z0-9-]+)", *0$/--\1/' \
      -e 's/^\{"([a-z0-9-]+)", *'"'"'([A-Za-z])'"'"'$/--\1\n-\2/' | LC_ALL=C sort -u
}

# differ DESC A B WHAT-A WHAT-B: pass when the sorted lists A and B are
# equal, else fail naming what is in one but not the other.
differ() {
  local desc=$1 a=$2 b=$3 wa=$4 wb=$5 only_a only_b
  only_a=$(LC_ALL=C comm -23 "$a" "$b" | tr '\n' ' ')
  only_b=$(LC_ALL=C comm -13 "$a" "$b" | tr '\n' ' ')
  if [ -z "$only_a" ] && [ -z "$only_b" ]; then
    pass "$desc ($(wc -l <"$a") options)"
  else
    fail "$desc" ${only_a:+"in $wa only: $only_a"} ${only_b:+"in $wb only: $only_b"}
  fi
}

"$FROND" --help >"$TMP/usage" || { echo "ERROR: frond --help failed"; exit 99; }
subcommands=$(awk '/^subcommands:/ { list = 1; next } list && /^  [a-z]/ { print $1 } list && /^$/ { list = 0 }' "$TMP/usage")
if [ -z "$subcommands" ]; then
  echo "ERROR: frond --help lists no subcommands"
  exit 99
fi

for cmd in $subcommands; do
  if [ -z "$(man_section "$cmd")" ]; then
    fail "frond.1 has a section for $cmd" "no .SH \"FROND $(printf '%s' "$cmd" | tr '[:lower:]' '[:upper:]')\" in $MAN"
    continue
  fi
  help_options "$cmd" >"$TMP/help.$cmd"
  man_options "$cmd" >"$TMP/man.$cmd"
  if [ ! -s "$TMP/help.$cmd" ]; then
    fail "frond help $cmd lists options" "none found"
    continue
  fi
  differ "frond help $cmd and frond.1's FROND ${cmd^^} list the same options" \
    "$TMP/help.$cmd" "$TMP/man.$cmd" "frond help $cmd" "frond.1"
  if parser_options "$cmd" >"$TMP/parser.$cmd" && [ -s "$TMP/parser.$cmd" ]; then
    differ "frond help $cmd lists every option the parser takes, and no other" \
      "$TMP/parser.$cmd" "$TMP/help.$cmd" "cli/cmd_$(printf '%s' "$cmd" | tr - _).c" "frond help $cmd"
  else
    fail "cli/cmd_$(printf '%s' "$cmd" | tr - _).c has an option table"
  fi
done

# no section for a subcommand that does not exist
sections=$(sed -n 's/^\.SH "\{0,1\}FROND \([A-Z-]*\).*/\1/p' "$MAN" | tr '[:upper:]' '[:lower:]')
for s in $sections; do
  if printf '%s\n' $subcommands | grep -qx "$s"; then
    pass "frond.1's section FROND ${s^^} is a subcommand"
  else
    fail "frond.1's section FROND ${s^^} is a subcommand" "frond --help does not list '$s'"
  fi
done

# the page renders without a warning
if command -v groff >/dev/null 2>&1; then
  groff -man -ww -z "$MAN" >"$OUT" 2>"$ERR"
  STATUS=$?
  if [ "$STATUS" -eq 0 ] && [ ! -s "$ERR" ]; then
    pass "groff -man -ww renders frond.1 without a warning"
  else
    fail "groff -man -ww renders frond.1 without a warning" "exit status $STATUS"
  fi
else
  echo "# groff not installed: its check skipped"
fi
if command -v mandoc >/dev/null 2>&1; then
  # -W error: errors only; the warning mandoc gives for .TH's date, "December
  # 2026" rather than ISO 8601, is groff's and man's normal form
  mandoc -Tlint -W error "$MAN" >"$OUT" 2>"$ERR"
  STATUS=$?
  if [ "$STATUS" -eq 0 ] && [ ! -s "$OUT" ] && [ ! -s "$ERR" ]; then
    pass "mandoc -Tlint finds no error in frond.1"
  else
    cat "$OUT" >>"$ERR"
    fail "mandoc -Tlint finds no error in frond.1" "exit status $STATUS"
  fi
else
  echo "# mandoc not installed: its check skipped"
fi
if ! command -v groff >/dev/null 2>&1 && ! command -v mandoc >/dev/null 2>&1; then
  echo "SKIP: neither groff nor mandoc is installed to check the rendering"
fi

finish
