#!/bin/sh
# Paper, Fig. 6: the retracting WISP beam's tip deflection is about 23.0 m when
# the beam is 133 m long, leading the spin (positive y).  Band: 15%.  Every
# retraction remap keeps the remaining particles' transverse positions and
# velocities continuous to 1e-10; 28 events (145 .. 10 m).
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
"$BD" run cases/wisp_retraction.yaml -o "$d" --quiet
y=$(col_at "$d/history.csv" length 133 tip_y)
echo "tip deflection at 133 m: $y m (paper: 23.0 m, leading)"
awk -v y="$y" 'BEGIN{exit !(y > 0)}' || fail "the tip should lead the spin (y > 0), got $y"
within "$y" 23.0 0.15 || fail "tip deflection $y m outside 23.0 m +- 15%"
ne=$(grep -c ',retraction,' "$d/events.csv")
[ "$ne" -eq 28 ] || fail "expected 28 retraction events, got $ne"
awk -F, 'NR>1 && $2=="retraction" { if ($6+0 > 1e-10 || $7+0 > 1e-10) { print "remap residual", $6, $7, "at t =", $1; bad=1 } }
  END { exit bad }' "$d/events.csv" || fail "remap residual above 1e-10"
awk -F, 'NR>1 && $2=="retraction" { if ($6+0>p) p=$6+0; if ($7+0>v) v=$7+0 } END { printf "largest remap residuals: %.3g m, %.3g m/s\n", p, v }' "$d/events.csv"
# the case's reference (reference: in the case) in summary.json: the run's
# value at 133 m is the same as read from history.csv, and within the band
line=$(grep '"quantity": "tip_y"' "$d/summary.json") || fail "no reference in summary.json"
echo "summary.json reference: $line"
echo "$line" | grep -q '"within": true' || fail "the reference is not within its band"
c=$(echo "$line" | sed -n 's/.*"computed": \([^,]*\),.*/\1/p')
awk -v a="$c" -v b="$y" 'BEGIN{d=a-b; if(d<0)d=-d; exit !(d <= 1e-6 * (b<0?-b:b))}' || fail "summary's reference value $c differs from history.csv's $y"
