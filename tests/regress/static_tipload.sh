#!/bin/sh
# The static tip-load check rerun through `boomdyn run`: damped to rest, the
# particles' deflections match the Bernoulli-Euler cantilever to 1e-6.
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
"$BD" run cases/static_tipload.yaml -o "$d" --quiet
tail -1 "$d/history.csv" | awk -F, '{ P=0.003; EI=250; l=5; bad=0
  for (i=0;i<5;i++) { y=$(9+3*i); x=l-i; yb=P*x*x*(3*l-x)/(6*EI); r=(y-yb)/yb; if(r<0)r=-r
    printf "particle %d m from the tip: y = %.10g m, beam theory %.10g m, relative error %.2e\n", i, y, yb, r
    if (r > 1e-6) bad=1 }
  exit bad }' || fail "static deflection off beam theory"
