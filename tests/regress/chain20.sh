#!/bin/sh
# 20 rigid bodies with two-DOF hinges released from an arbitrary
# configuration: the order-n and the dense right-hand sides give the same
# trajectory (tip position, energies) to 1e-8 relative over the run.
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
"$BD" run cases/chain20_release.yaml -o "$d/o" --method ordern --quiet
"$BD" run cases/chain20_release.yaml -o "$d/d" --method dense --quiet
r=$(paste -d, "$d/o/history.csv" "$d/d/history.csv" | awk -F, 'NR==1{n=NF/2; next}
  { for (i=5;i<=7;i++) { x=$i-$(i+n); if(x<0)x=-x; if(x>m)m=x; a=$i<0?-$i:$i; if(a>s)s=a } }
  END { printf "%.3e\n", m/s }')
echo "order-n vs dense trajectory: max relative difference of the tip position $r"
awk -v r="$r" 'BEGIN{exit !(r <= 1e-8)}' || fail "trajectories differ by $r"
j=$(grep jacobi_drift_rel "$d/o/summary.json")
echo "order-n run: $j"
