#!/usr/bin/env bash
# Each shared library exports exactly the API of its public headers: the functions and data
# declared TN_API there, nothing else (no tn__ internals), and every function or data
# declaration of those headers carries TN_API (an unmarked one would be hidden, and missing
# from both sides of the comparison).
#
#   bash tests/exports_test.sh ROOT    ROOT holds include/ and lib/: an install prefix, or the
#                                      source tree after make
#   bash tests/exports_test.sh --names HEADER   only list HEADER's TN_API names (man_test.sh)
# Prints "exports: N passed, 0 failed" or fails, naming the symbols that differ.
set -euo pipefail

# Public header (under include/) and the shared library (under lib/) that exports its TN_API
# declarations. Several headers may share a library. A pair whose header and library are both
# absent is skipped (a part not built, such as one that needs Embree); one without the other
# fails.
pairs=(
  "teanoise.h libteanoise.so"
  "teanoise_cl.h libteanoise.so"
  "teanoise_render.h libteanoise_render.so"
)

passed=0
fail() { echo "exports: $*" >&2; echo "exports: $passed passed, 1 failed"; exit 1; }

# The declarations of a header, one per line as "API|UNMARKED name": comments, the
# `#ifdef __cplusplus` blocks (extern "C" and its brace), the other preprocessor lines (with
# their continuations) and every brace block (struct and enum bodies, inline function bodies)
# removed, then every statement up to ';' that declares a function (has a parameter list) or
# extern data. typedefs and static (inline) functions declare nothing a library exports.
decls() {
  perl -0777 -ne '
    s{/\*.*?\*/}{ }gs; s{//[^\n]*}{}g;
    s{^[ \t]*#[ \t]*ifdef[ \t]+__cplusplus\b.*?^[ \t]*#[ \t]*endif[^\n]*}{}gms;
    s{^[ \t]*#(?:[^\n]*\\\n)*[^\n]*}{}mg;
    1 while s{\{[^{}]*\}}{;}gs;
    for my $d (split /;/) {
      $d =~ s/^\s+|\s+$//g;
      next if $d eq "" || $d =~ /^(typedef|static)\b/;
      my $api = $d =~ s/\bTN_API\b//g;
      my $name;
      if ($d =~ /(\w+)\s*\(/) { $name = $1; }
      elsif ($d =~ /\bextern\b/) { $d =~ s/\[.*//s; $d =~ s/=.*//s; ($name) = $d =~ /(\w+)\s*$/; }
      else { next; }
      print(($api ? "API" : "UNMARKED"), " $name\n");
    }' "$1"
}

if [ "${1:-}" = --names ]; then
  decls "${2:?usage: exports_test.sh --names HEADER}" | awk '$1 == "API" {print $2}'
  exit 0
fi
root=${1:?usage: exports_test.sh ROOT}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
want=$tmp/want got=$tmp/got
libs=$(printf '%s\n' "${pairs[@]}" | awk '{print $2}' | sort -u)
for lib in $libs; do
  : > "$want"
  present=0
  for pair in "${pairs[@]}"; do
    set -- $pair
    [ "$2" = "$lib" ] || continue
    h=$root/include/$1
    if [ ! -f "$h" ]; then
      [ ! -e "$root/lib/$lib" ] || fail "$lib is there but its header $1 is not"
      continue
    fi
    [ -e "$root/lib/$lib" ] || fail "$1 is there but its library $lib is not"
    present=1
    unmarked=$(decls "$h" | awk '$1 == "UNMARKED" {print $2}')
    [ -z "$unmarked" ] || fail "$1 declares without TN_API: $(echo $unmarked)"
    decls "$h" | awk '{print $2}' >> "$want"
  done
  [ $present = 1 ] || continue
  sort -u -o "$want" "$want"
  [ -s "$want" ] || fail "no TN_API declarations found for $lib (parser broken?)"
  # Every defined dynamic symbol counts, whatever its type (function, data, indirect function),
  # except the ODR indicator AddressSanitizer gives each exported global (SANITIZE=1 builds:
  # __odr_asan.tn_key_fixed), which belongs to the instrumentation, not to the API.
  nm -D --defined-only "$root/lib/$lib" | awk '$NF !~ /^__odr_asan\./ {print $NF}' |
    sort -u > "$got"
  extra=$(comm -13 "$want" "$got")
  missing=$(comm -23 "$want" "$got")
  msg=""
  [ -z "$extra" ] || msg="$msg exports what no header declares: $(echo $extra);"
  [ -z "$missing" ] || msg="$msg does not export: $(echo $missing)"
  [ -z "$msg" ] || fail "$lib$msg"
  passed=$((passed + 1))
done
[ $passed -gt 0 ] || fail "no library found under $root/lib"
echo "exports: $passed passed, 0 failed"
