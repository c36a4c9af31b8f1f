#!/bin/sh
# Maxima are tracked over every solver step and refined between steps
#: the WISP extrusion's largest root moment, tip deflection and
# base reaction are the same to 0.5% (and at the same instant to 0.1 s) at
# output intervals of 1, 0.1 and 0.01 s.  Sampled at the rows, the 1 s
# interval understated the root moment by 13%.
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
for dt in 1 0.1 0.01; do "$BD" run cases/wisp_extrusion.yaml -o "$d/$dt" --quiet --set run.output_interval=$dt & done
wait
v() { sed -n "s/.*\"$2\": {\"value\": \([^,]*\), \"t\": \([^,}]*\).*/\1 \2/p" "$d/$1/summary.json"; }
for q in max_root_moment max_tip_deflection max_base_force max_base_moment; do
  set -- $(v 1 $q) $(v 0.1 $q) $(v 0.01 $q)
  echo "$q: $1 at $2 s (1 s rows), $3 at $4 s (0.1 s), $5 at $6 s (0.01 s)"
  within "$1" "$5" 0.005 && within "$3" "$5" 0.005 || fail "$q depends on the output interval"
  awk -v a="$2" -v b="$4" -v c="$6" 'BEGIN{d1=a-c; d2=b-c; if(d1<0)d1=-d1; if(d2<0)d2=-d2; exit !(d1<=0.1 && d2<=0.1)}' \
    || fail "$q: the instant depends on the output interval"
done
# the rows never exceed the tracked maximum
rm=$(col_absmax "$d/0.01/history.csv" root_moment 0 1e9); set -- $(v 0.01 max_root_moment)
echo "largest root moment in the 0.01 s rows: $rm (tracked $1)"
awk -v r="$rm" -v m="$1" 'BEGIN{exit !(r <= m * (1 + 1e-9))}' || fail "a row exceeds the tracked maximum"
