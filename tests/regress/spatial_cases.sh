#!/bin/sh
# The spatial cases run to completion: the Eq. (26) spin-up gives large
# three-dimensional deflections with axial foreshortening of the tip (Fig. 8),
# and the spatial deployment crosses its 18 link boundaries (10 .. 95 m).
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
[ "$ne" -eq 18 ] || fail "expected 18 extrusions, got $ne"
mz=$(col_absmax "$d/d/history.csv" tip_z 0 1000)
echo "spatial deployment: 18 extrusions, max |tip z| $mz m"
awk -v z="$mz" 'BEGIN{exit !(z > 0.1)}' || fail "no out-of-plane response"
