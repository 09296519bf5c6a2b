#!/usr/bin/env bash
# The manual pages keep up with the program and the headers:
#   - every command that `teagen --help` lists has a subsection `.SS "teagen CMD"` in
#     man/teagen.1, and every long option that `teagen CMD --help` prints, or that CMD's getopt
#     table in cli/cmd_CMD.c takes (--help aside), appears in that subsection; the options of
#     `teagen --help` itself appear in the page;
#   - every function and data object that the headers below declare TN_API is named in their
#     page: man/teanoise.3, and man/teanoise_render.3 for the renderer's header.
#   bash tests/man_test.sh SRCDIR TEAGEN
# Prints "man: N passed, 0 failed" or fails, naming what the pages lack. (install_test.sh checks
# that the installed pages render without warnings.)
set -euo pipefail
src=${1:?usage: man_test.sh SRCDIR TEAGEN}
teagen=${2:?usage: man_test.sh SRCDIR TEAGEN}
# Public headers and the page (man/, section 3) that documents their API.
man3_pages=("teanoise.h teanoise.3" "teanoise_cl.h teanoise.3" "teanoise_render.h teanoise_render.3")

passed=0
fail() { echo "man: $*" >&2; echo "man: $passed passed, 1 failed"; exit 1; }

# A page's source as plain text: \- as -, font escapes and \& removed.
plain() { sed -e 's/\\-/-/g' -e 's/\\f[BIRP]//g' -e 's/\\&//g' "$1"; }
# The long options in text, one per line.
long_opts() { grep -oE -- '--[a-z0-9][a-z0-9-]*' | sort -u; }
# Whether option $1 appears as a whole word in stdin (--device is not --devices). Here-strings
# feed grep -q, not pipes: under pipefail an early exit of grep would fail the writer.
has_opt() { grep -qE -- "(^|[^A-Za-z0-9-])$1([^A-Za-z0-9-]|\$)"; }

page1=$src/man/teagen.1
[ -f "$page1" ] || fail "man/teagen.1 missing"
text1=$(plain "$page1")

help=$("$teagen" --help)
cmds=$(awk '/^commands:/ {on = 1; next} on && /^  [a-z]/ {print $1} on && /^$/ {exit}' <<< "$help")
[ -n "$cmds" ] || fail "no commands in 'teagen --help'"
missing=""
for cmd in $cmds; do
  section=$(awk -v h=".SS \"teagen $cmd\"" '$0 == h {on = 1; next} on && /^\.S[HS]/ {exit} on' \
            <<< "$text1")
  if [ -z "$section" ]; then
    missing="$missing [no .SS \"teagen $cmd\"]"
    continue
  fi
  opts=$("$teagen" "$cmd" --help | long_opts)
  [ -n "$opts" ] || fail "'teagen $cmd --help' prints no long option"
  if [ -f "$src/cli/cmd_$cmd.c" ]; then
    opts="$opts
$(grep -oE '\{"[a-z0-9-]+", *(no|required|optional)_argument' "$src/cli/cmd_$cmd.c" |
      sed 's/{"\([^"]*\)".*/--\1/' | grep -vx -- --help || true)"
  fi
  for o in $(printf '%s\n' "$opts" | sort -u); do
    has_opt "$o" <<< "$section" || missing="$missing $cmd:$o"
  done
done
[ -z "$missing" ] || fail "teagen.1 lacks:$missing"
passed=$((passed + 1))
for o in $(sed -n '/^commands:/,$p' <<< "$help" | long_opts); do
  has_opt "$o" <<< "$text1" || missing="$missing $o"
done
[ -z "$missing" ] || fail "teagen.1 lacks the general options:$missing"
passed=$((passed + 1))

for pair in "${man3_pages[@]}"; do
  set -- $pair
  [ -f "$src/man/$2" ] || fail "man/$2 missing"
  text3=$(plain "$src/man/$2")
  names=$(bash "$src/tests/exports_test.sh" --names "$src/include/$1")
  [ -n "$names" ] || fail "no TN_API names found in include/$1"
  for n in $names; do
    grep -qw -- "$n" <<< "$text3" || missing="$missing $2:$n"
  done
done
[ -z "$missing" ] || fail "the section 3 pages do not name:$missing"
passed=$((passed + 1))
echo "man: $passed passed, 0 failed"
