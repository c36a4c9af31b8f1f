#!/bin/sh
# Paper, Fig. 7: the tether (EI = 0) retracted at half the rate runs away
# before 15 m is retrieved.  Here the run stops with exit status 1 when a
# link would have to stretch for the remap to match, the history up to that
# instant is kept, and the tip is by then far off the axis.
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
set +e
"$BD" run cases/tether_retrieval.yaml -o "$d" --quiet 2> "$d/err"; rc=$?
set -e
cat "$d/err"
[ $rc -eq 1 ] || fail "expected exit status 1 (remap failure), got $rc"
grep -q 'retraction_failed' "$d/events.csv" || fail "no failed retraction in events.csv"
grep -q 't = ' "$d/err" || fail "the message does not give the time"
grep -q '"exit": "failed"' "$d/summary.json" || fail "summary.json does not record the failure"
lf=$(col_last "$d/history.csv" length)
yf=$(col_last "$d/history.csv" tip_y)
echo "stopped at length $lf m (retrieved $(awk -v l="$lf" 'BEGIN{print 150-l}') m), tip deflection $yf m"
awk -v l="$lf" 'BEGIN{exit !(l >= 135 - 1e-9)}' || fail "ran until $lf m: more than 15 m retrieved"
awk -v y="$yf" -v l="$lf" 'BEGIN{if(y<0)y=-y; exit !(y > 0.25*l)}' || fail "tip deflection $yf m is not a runaway"
