#!/bin/sh
# The spatial cases run to completion: the Eq. (26) spin-up gives large
# three-dimensional deflections with axial foreshortening of the tip (Fig. 8),
# the spatial deployment crosses its 18 link boundaries (10 .. 95 m) and ends
# with the 19th link out at 100 m (the end rule: it comes out when the motion
# stops), and the
# spatial retraction remaps both transverse components at its 15 events.
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
"$BD" run cases/spinup_spatial.yaml -o "$d/s" --quiet
my=$(col_absmax "$d/s/history.csv" tip_y 0 1000); mz=$(col_absmax "$d/s/history.csv" tip_z 0 1000)
mx=$(awk -F, 'NR>1{ if (m==""||$5<m) m=$5 } END{print m}' "$d/s/history.csv")
echo "spin-up: max |tip y| $my m, max |tip z| $mz m, min tip x $mx m"
awk -v y="$my" -v z="$mz" -v x="$mx" 'BEGIN{exit !(y > 10 && z > 1 && x < 149)}' || fail "spin-up response too small"
"$BD" run cases/spatial_deployment.yaml -o "$d/d" --quiet
ne=$(grep -c ',extrusion,' "$d/d/events.csv")
[ "$ne" -eq 19 ] || fail "expected 19 extrusions, got $ne"
tail -1 "$d/d/history.csv" | awk -F, '{ exit !($3 == 20 && $4 + 0 == 0) }' || fail "the deployment does not end with 20 links and d = 0"
mz=$(col_absmax "$d/d/history.csv" tip_z 0 1000)
echo "spatial deployment: 19 extrusions, ends with 20 links and d = 0, max |tip z| $mz m"
awk -v z="$mz" 'BEGIN{exit !(z > 0.1)}' || fail "no out-of-plane response"
"$BD" run cases/spatial_retraction.yaml -o "$d/r" --quiet
ne=$(grep -c ',retraction,' "$d/r/events.csv")
[ "$ne" -eq 15 ] || fail "expected 15 retractions (95 .. 25 m), got $ne"
awk -F, 'NR>1 && $2=="retraction" { if ($6+0 > 1e-10 || $7+0 > 1e-10) bad=1; if ($6+0>p) p=$6+0; if ($7+0>v) v=$7+0 }
  END { printf "spatial retraction: 15 remaps, largest residuals %.3g m, %.3g m/s\n", p, v; exit bad }' "$d/r/events.csv" || fail "spatial remap residual above 1e-10"
