#!/bin/sh
# Fig. 3 setting: extrusion from a base oscillating at 1 Hz with 1.27 mm
# amplitude.  As the beam lengthens its frequency approaches 1 Hz and the tip's
# deflection relative to the base grows well past the base amplitude.
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
"$BD" run cases/oscillating_base.yaml -o "$d" --quiet
a0=$(col_absmax "$d/history.csv" tip_y 0 2); a1=$(col_absmax "$d/history.csv" tip_y 20 36.25)
echo "tip deflection amplitude: first 2 s $a0 m, after 20 s $a1 m (base amplitude 0.00127 m)"
awk -v a="$a0" -v b="$a1" 'BEGIN{exit !(b > 5*a && b > 5*0.00127)}' || fail "no growth toward resonance"
