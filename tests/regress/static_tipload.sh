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
# base reaction: what the beam applies to the base is the tip load
# (a follower: along link 1's normal, from the particles 0 and 1 m from the tip)
# and its moment about O is tip x load, to 1e-6
awk -F, 'NR==1{for(i=1;i<=NF;i++)h[$i]=i; next} {r=$0} END{ split(r,v,","); P=0.003
  x=v[h["tip_x"]]; y=v[h["tip_y"]]; dx=x-v[h["p1_x"]]; dy=y-v[h["p1_y"]]; n=sqrt(dx*dx+dy*dy)
  fx=-P*dy/n; fy=P*dx/n; mz=x*fy-y*fx
  ef=(v[h["base_fx"]]-fx)/P; if(ef<0)ef=-ef; e2=(v[h["base_fy"]]-fy)/P; if(e2<0)e2=-e2; if(e2>ef)ef=e2
  em=(v[h["base_mz"]]-mz)/mz; if(em<0)em=-em
  printf "base reaction: force (%.9g, %.9g) N, load (%.9g, %.9g) N; moment %.9g N m, tip x load %.9g N m; rel err %.2e, %.2e\n", v[h["base_fx"]], v[h["base_fy"]], fx, fy, v[h["base_mz"]], mz, ef, em
  exit !(ef <= 1e-6 && em <= 1e-6) }' "$d/history.csv" || fail "base reaction off the static load"
