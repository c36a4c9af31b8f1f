#!/bin/sh
# The accel contract (README, Commands): wrong state length or a non-number is bad
# input (exit 2); the pendulum case at rest hanging straight has zero acceleration.
set -eu
. tests/regress/lib.sh
c=cases/pendulum_spin.yaml
set +e
echo "0.1" | "$BD" accel $c > /dev/null 2>&1; rc=$?
[ $rc -eq 2 ] || fail "short state: exit $rc, expected 2"
echo "0.1 abc" | "$BD" accel $c > /dev/null 2>&1; rc=$?
[ $rc -eq 2 ] || fail "non-number: exit $rc, expected 2"
echo "0 0" | "$BD" accel $c --method bogus > /dev/null 2>&1; rc=$?
[ $rc -eq 2 ] || fail "bad method: exit $rc, expected 2"
set -e
out=$(echo "0 0" | "$BD" accel $c)
awk -v a="$out" 'BEGIN{exit !(a+0 == 0)}' || fail "equilibrium acceleration $out, expected 0"
echo "accel contract ok"
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
# help: boomdyn help [COMMAND] and COMMAND --help print the
# command's options on stdout with exit 0; an unknown option is named, exit 2
for cmd in run check accel modes plot converge; do
  "$BD" help $cmd > "$d/h" 2>&1 || fail "boomdyn help $cmd: exit $?"
  grep -q 'usage:\|scripts/plot.sh DIR\|boomdyn converge CASE' "$d/h" || fail "boomdyn help $cmd: no usage"
done
"$BD" run --help | grep -q -- '--set KEY=VALUE' || fail "boomdyn run --help does not list --set"
"$BD" check cases/beam_static.yaml --help | grep -q -- '--t T' || fail "check ... --help"
"$BD" plot --help | grep -q -- '--probe' || fail "boomdyn plot --help"
set +e
"$BD" run cases/beam_static.yaml --frobnicate -o "$d/x" 2> "$d/e"; rc=$?
"$BD" help bogus 2> "$d/e2"; rc2=$?
set -e
[ $rc -eq 2 ] && grep -q "unknown or incomplete option '--frobnicate'" "$d/e" || fail "an unknown option is not named with exit 2"
[ $rc2 -eq 2 ] || fail "boomdyn help bogus: exit $rc2"
echo "help: every command's options; an unknown option named (exit 2)"
