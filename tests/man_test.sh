#!/usr/bin/env bash
# The manual pages keep up with the program and the headers:
#   - every command that `teagen --help` lists has a subsection `.SS "teagen CMD"` in
#     man/teagen.1, and every long option that `teagen CMD --help` prints, or that CMD's getopt
#     table in cli/cmd_CMD.c or cli/opt_CMD.c takes (--help aside), appears in that subsection;
#     the options of `teagen --help` itself appear in the page;
#   - every function and data object that the headers below declare TN_API, and every static
#     inline function of the header-only ones, is named in their page: man/teanoise.3, and
#     man/teanoise_render.3 for the renderer's header;
#   - `teagen CMD --help` has no line wider than 88 columns, every long option it describes
#     is in its usage lines, and the choices of its usage line (teagen noise white|value|...)
#     are those of the SYNOPSIS lines of CMD in man/teagen.1 and man/teagen-mpi.1;
#   - README.md names every page of man/;
#   - given TEAGEN_MPI, the same of `teagen-mpi` and man/teagen-mpi.1 (its tables in
#     cli/mpi_CMD.c; run under MPI as a singleton).
#   bash tests/man_test.sh SRCDIR TEAGEN [TEAGEN_MPI]
# Prints "man: N passed, 0 failed" or fails, naming what the pages lack. (install_test.sh checks
# that the installed pages render without warnings.)
set -euo pipefail
src=${1:?usage: man_test.sh SRCDIR TEAGEN}
teagen=${2:?usage: man_test.sh SRCDIR TEAGEN}
# Public headers and the page (man/, section 3) that documents their API.
man3_pages=("teanoise.h teanoise.3" "teanoise_cl.h teanoise.3" "teanoise_render.h teanoise_render.3")
# Header-only helpers (their static inline functions are the API) and their page.
man3_inline_pages=("teanoise_mpi.h teanoise.3")

passed=0
fail() { echo "man: $*" >&2; echo "man: $passed passed, 1 failed"; exit 1; }

# A page's source as plain text: \- as -, font escapes and \& removed.
plain() { sed -e 's/\\-/-/g' -e 's/\\f[BIRP]//g' -e 's/\\&//g' "$1"; }
# The long options in text, one per line.
long_opts() { grep -oE -- '--[a-z0-9][a-z0-9-]*' | sort -u; }
# Whether option $1 appears as a whole word in stdin (--device is not --devices). Here-strings
# feed grep -q, not pipes: under pipefail an early exit of grep would fail the writer.
has_opt() { grep -qE -- "(^|[^A-Za-z0-9-])$1([^A-Za-z0-9-]|\$)"; }

page3=$src/man/teanoise.3
[ -f "$page3" ] || fail "man/teanoise.3 missing"

# check_page PROGRAM NAME PAGE SOURCES...: every command of `PROGRAM --help` has its subsection
# `.SS "NAME CMD"` in PAGE naming every long option that `PROGRAM CMD --help` prints or that the
# getopt tables of the SOURCES (patterns with CMD for the command) take; the general options
# appear in the page.
check_page() {
  local prog=$1 name=$2 page=$3 text help cmds cmd section opts f o
  shift 3
  [ -f "$page" ] || fail "${page#"$src"/} missing"
  text=$(plain "$page")
  help=$("$prog" --help)
  cmds=$(awk '/^commands:/ {on = 1; next} on && /^  [a-z]/ {print $1} on && /^$/ {exit}' <<< "$help")
  [ -n "$cmds" ] || fail "no commands in '$name --help'"
  missing=""
  for cmd in $cmds; do
    section=$(awk -v h=".SS \"$name $cmd\"" '$0 == h {on = 1; next} on && /^\.S[HS]/ {exit} on' \
              <<< "$text")
    if [ -z "$section" ]; then
      missing="$missing [no .SS \"$name $cmd\"]"
      continue
    fi
    opts=$("$prog" "$cmd" --help | long_opts)
    [ -n "$opts" ] || fail "'$name $cmd --help' prints no long option"
    for f in "$@"; do
      f=$src/${f//CMD/$cmd}
      [ -f "$f" ] || continue
      opts="$opts
$(grep -oE '\{"[a-z0-9-]+", *(no|required|optional)_argument' "$f" |
        sed 's/{"\([^"]*\)".*/--\1/' | grep -vx -- --help || true)"
    done
    for o in $(printf '%s\n' "$opts" | sort -u); do
      has_opt "$o" <<< "$section" || missing="$missing $cmd:$o"
    done
  done
  [ -z "$missing" ] || fail "${page#"$src"/} lacks:$missing"
  passed=$((passed + 1))
  for o in $(sed -n '/^commands:/,$p' <<< "$help" | long_opts); do
    has_opt "$o" <<< "$text" || missing="$missing $o"
  done
  [ -z "$missing" ] || fail "${page#"$src"/} lacks the general options:$missing"
  passed=$((passed + 1))
}
check_page "$teagen" teagen "$src/man/teagen.1" cli/cmd_CMD.c cli/opt_CMD.c

# The pages' SYNOPSIS lines "CMD a|b|c" (noise kinds, sample distributions), as CMD and its
# alternatives joined by '|', one per line.
synopsis_choices() {
  awk '/^\.SH SYNOPSIS/ {on = 1; next} on && /^\.SH/ {exit}
       on && /^\.B / {n = split($0, w, " "); cmd = w[n]; next}
       on && /^\.BR [a-z0-9-]+ \| / {alt = ""; for (i = 2; i <= NF; i++) alt = alt $i; print cmd, alt}' "$1" |
    sed 's/\\-/-/g'
}
# teagen's --help texts: no line wider than 88 columns, every long option that a command's
# --help describes appears in its usage lines too, and the choices its usage line gives (teagen noise white|value|...) are
# those of every SYNOPSIS line of that command in teagen.1 and teagen-mpi.1.
missing=""
for cmd in $(awk '/^commands:/ {on = 1; next} on && /^  [a-z]/ {print $1} on && /^$/ {exit}' \
             <<< "$("$teagen" --help)"); do
  help=$("$teagen" "$cmd" --help)
  wide=$(awk 'length > 88 {print length; exit}' <<< "$help")
  [ -z "$wide" ] || missing="$missing $cmd:a-line-of-$wide-columns"
  usage=$(awk '/^$/ {exit} {print}' <<< "$help")
  for o in $(awk 'body && /^ +-/ {print} /^$/ {body = 1}' <<< "$help" | long_opts); do
    has_opt "$o" <<< "$usage" || missing="$missing $cmd:$o"
  done
  choices=$(awk 'NR == 1 && $4 ~ /\|/ && $4 !~ /^[[-]/ {print $4}' <<< "$usage")
  [ -n "$choices" ] || continue
  for page in "$src/man/teagen.1" "$src/man/teagen-mpi.1"; do
    [ -f "$page" ] || continue
    while read -r c alt; do
      [ "$c" != "$cmd" ] || [ "$alt" = "$choices" ] ||
        missing="$missing ${page#"$src"/}:'$cmd $alt'(not $choices)"
    done < <(synopsis_choices "$page")
  done
done
[ -z "$missing" ] || fail "the --help usage lines or the SYNOPSIS lack:$missing"
passed=$((passed + 1))
if [ -n "${3:-}" ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl=self,vader
  # As in mpi_test.sh: under SANITIZE=1 no leak check for teagen-mpi, since Open MPI unloads its
  # components before it, so what they keep cannot be told from ours.
  export ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0
  check_page "$3" teagen-mpi "$src/man/teagen-mpi.1" cli/mpi_CMD.c
fi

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
for pair in "${man3_inline_pages[@]}"; do
  set -- $pair
  text3=$(plain "$src/man/$2")
  names=$(grep -oE '^static inline [^(]*\btn_[a-z0-9_]+\(' "$src/include/$1" |
          grep -oE 'tn_[a-z0-9_]+\($' | tr -d '(')
  [ -n "$names" ] || fail "no static inline functions found in include/$1"
  for n in $names; do
    grep -qw -- "$n" <<< "$text3" || missing="$missing $2:$n"
  done
done
[ -z "$missing" ] || fail "the section 3 pages do not name:$missing"
passed=$((passed + 1))

# The README's layout names every page there is.
for f in "$src"/man/*.[0-9]; do
  grep -qF "\`${f##*/}\`" "$src/README.md" || missing="$missing ${f##*/}"
done
[ -z "$missing" ] || fail "README.md does not name the pages:$missing"
passed=$((passed + 1))
echo "man: $passed passed, 0 failed"
