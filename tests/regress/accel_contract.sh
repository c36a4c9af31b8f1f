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
