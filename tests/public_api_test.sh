#!/usr/bin/env bash
# cli/ and stats/ are built on the public API alone, as a user's program would be: every quoted
# include names a header of their own or a public one (include/), and their objects reference
# no tn__ internal of the library.
#   bash tests/public_api_test.sh SRCDIR OBJECT...
# Prints "public api: 2 passed, 0 failed" or fails.
set -euo pipefail
src=${1:?usage: public_api_test.sh SRCDIR OBJECT...}
shift
passed=0
fail() { echo "public api: $*" >&2; echo "public api: $passed passed, 1 failed"; exit 1; }
bad=""
for f in "$src"/cli/*.[ch] "$src"/stats/*.[ch]; do
  dir=$(dirname "$f")
  while read -r inc; do
    [ -f "$dir/$inc" ] || [ -f "$src/include/$inc" ] || bad="$bad ${f#"$src"/}:$inc"
  done < <(sed -n 's/^[ \t]*#[ \t]*include[ \t]*"\([^"]*\)".*/\1/p' "$f")
done
[ -z "$bad" ] || fail "includes beyond the public headers:$bad"
passed=$((passed + 1))
[ $# -gt 0 ] || fail "no objects given"
internal=$(nm -u "$@" | awk '$NF ~ /^tn__/ {print $NF}' | sort -u)
[ -z "$internal" ] || fail "internal symbols referenced: $(echo $internal)"
passed=$((passed + 1))
echo "public api: $passed passed, 0 failed"
