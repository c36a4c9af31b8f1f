#!/bin/sh
# Paper, Fig. 5: the extruding WISP beam's tip deflection is 16.1 m when the
# beam is about 130.5 m long, lagging the spin (negative y for a spin about
# +b3).  Band: 15%.  Also: one extrusion event per 5 m boundary crossed
# (10 .. 145 m: 28), none at the start (5 m) or at the end.
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
"$BD" run cases/wisp_extrusion.yaml -o "$d" --quiet
y=$(col_at "$d/history.csv" length 130.5 tip_y)
echo "tip deflection at 130.5 m: $y m (paper: 16.1 m, lagging)"
awk -v y="$y" 'BEGIN{exit !(y < 0)}' || fail "the tip should lag the spin (y < 0), got $y"
within "${y#-}" 16.1 0.15 || fail "tip deflection $y m outside 16.1 m +- 15%"
ne=$(grep -c ',extrusion,' "$d/events.csv")
[ "$ne" -eq 28 ] || fail "expected 28 extrusion events, got $ne"
grep -q '"exit": "completed"' "$d/summary.json" || fail "run did not complete"
ls -a "$d" | grep -q '\.tmp' && fail "temporary files left behind"
echo "wall time: $(grep wall_time_s "$d/summary.json")"
# the case's reference (reference: in the case) in summary.json: the run's
# value at 130.5 m is the same as read from history.csv, and within the band
line=$(grep '"quantity": "tip_y"' "$d/summary.json") || fail "no reference in summary.json"
echo "summary.json reference: $line"
echo "$line" | grep -q '"within": true' || fail "the reference is not within its band"
c=$(echo "$line" | sed -n 's/.*"computed": \([^,]*\),.*/\1/p')
awk -v a="$c" -v b="$y" 'BEGIN{d=a-b; if(d<0)d=-d; exit !(d <= 1e-6 * (b<0?-b:b))}' || fail "summary's reference value $c differs from history.csv's $y"
