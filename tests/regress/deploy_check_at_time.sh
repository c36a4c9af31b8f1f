#!/bin/sh
# `check --t` and `accel --t` on a deploying case give the chain the run has at
# that instant: n from the events, d from l(t).
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
"$BD" run cases/wisp_extrusion.yaml -o "$d" --quiet
for t in 100 333.3 600; do
  nrun=$(awk -F, -v t="$t" 'NR>1 && $1+0 <= t {n=$3} END{print n}' "$d/history.csv")
  ncheck=$("$BD" check cases/wisp_extrusion.yaml --t "$t" | awk -F': ' '/^links n/{print $2}')
  echo "t = $t: run has n = $nrun, check says n = $ncheck"
  [ "$nrun" = "$ncheck" ] || fail "check --t $t: n = $ncheck, the run had $nrun"
  N=$("$BD" check cases/wisp_extrusion.yaml --t "$t" | awk -F': ' '/^bodies N/{print $2}')
  awk -v n="$N" 'BEGIN{for(i=0;i<2*n;i++) printf "0.001 "; print ""}' | "$BD" accel cases/wisp_extrusion.yaml --t "$t" > "$d/a"
  [ "$(wc -l < "$d/a")" -eq "$N" ] || fail "accel --t $t: expected $N lines"
done
