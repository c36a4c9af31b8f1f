#!/bin/sh
# An alias bomb by bytes (case files are untrusted input): one 500 KB
# anchored scalar aliased 130,000 times in a 1 MB file is 65 GB of text once
# expanded.  The node cap does not see it (few nodes); the text cap does: the
# reader refuses it (exit 2, the place of the alias that crosses the cap)
# while parsing, in well under the 20 s guard (the time is printed, not tested).
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
{ printf 'name: &a "'; head -c 500000 /dev/zero | tr '\0' x; printf '"\nbomb: ['
  awk 'BEGIN { for (i = 0; i < 130000; i++) printf "%s*a", (i ? "," : ""); print "]" }'; } > "$d/bomb.yaml"
echo "bomb.yaml: $(wc -c < "$d/bomb.yaml") bytes"
t0=$(date +%s.%N)
set +e; timeout 20 "$BD" check "$d/bomb.yaml" > /dev/null 2> "$d/err"; rc=$?; set -e
t1=$(date +%s.%N)
echo "refused with exit $rc in $(awk -v a="$t0" -v b="$t1" 'BEGIN{printf "%.2f", b - a}') s: $(cat "$d/err")"
[ "$rc" -eq 2 ] || fail "alias bomb by bytes: exit $rc, expected 2"
grep -q "bomb.yaml:2:[0-9]*: .*too large (more than 4194304 bytes of text with aliases expanded)" "$d/err" ||
  fail "alias bomb by bytes: message"
echo "alias_text: OK"
