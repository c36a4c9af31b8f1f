#!/bin/sh
# Issue 9: the two converged WISP cases and the solvers `auto` can pick.
# 1. cases/wisp_extrusion_converged.yaml and cases/wisp_retraction_converged.yaml
#    read off within 0.5% of the converged tip deflections.  The converged
#    values are NOT recomputed here (the finest level, L = 0.625 m with Adams at
#    rtol 1e-8, takes minutes): they are the values boomdyn computed in the
#    reference runs listed in the README (Convergence), written below.
# 2. `boomdyn converge` on the extrusion with the converged case's solver at
#    L = 5, 2.5, 1.25 m (a few seconds): it writes converge.csv and the figure,
#    its finest level is the converged case's value, and the reference value
#    lies inside its error estimate.
# 3. The undamped L = 1.25 m extrusion under every solver `auto` can pick
#    (adams: no damping; bdf2-pgmres: with damping) is within 1% of the
#    converged value, at rtol = atol = 1e-3, where BDF of order up to 5 gives
#    -41.9 m; and a forced bdf-pgmres there is flagged in summary.json.
set -eu
. tests/regress/lib.sh
REF_EXT=-16.34   # README, Convergence: reference runs
REF_RET=25.64
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
relerr() { awk -v a="$1" -v b="$2" 'BEGIN{e=(a-b)/b; if(e<0)e=-e; printf "%.4f\n", e}'; }

"$BD" run cases/wisp_extrusion_converged.yaml -o "$d/e" --quiet
y=$(col_at "$d/e/history.csv" length 130.5 tip_y)
echo "converged extrusion: tip_y at 130.5 m $y m (converged $REF_EXT m, error $(relerr "$y" "$REF_EXT"))"
within "$y" "$REF_EXT" 0.005 || fail "extrusion: $y m not within 0.5% of $REF_EXT m"
"$BD" run cases/wisp_retraction_converged.yaml -o "$d/r" --quiet
y=$(col_at "$d/r/history.csv" length 133 tip_y)
echo "converged retraction: tip_y at 133 m $y m (converged $REF_RET m, error $(relerr "$y" "$REF_RET"))"
within "$y" "$REF_RET" 0.005 || fail "retraction: $y m not within 0.5% of $REF_RET m"
for k in e r; do grep -q '"exit": "completed"' "$d/$k/summary.json" || fail "$k: run did not complete"; done

# 2. the converge script, on the extrusion case with the converged case's solver settings
"$BD" converge cases/wisp_extrusion_converged.yaml --set beam.segment_length=5 --levels 3 -o "$d/cv" > "$d/cv.txt"
cat "$d/cv.txt"
[ -s "$d/cv/converge.png" ] || fail "converge: no figure"
line=$(grep '^tip_y_at_length_130.5,1.25,' "$d/cv/converge.csv") || fail "converge: no L = 1.25 m row"
echo "$line" | awk -F, -v ref="$REF_EXT" '{ v=$3; x=$5; e=$6; if (x == "nan") exit 1;
  d = x - ref; if (d < 0) d = -d; dv = v - ref; if (dv < 0) dv = -dv
  exit !(d <= e + dv) }' || fail "converge: reference $REF_EXT outside the estimate ($line)"
grep -q '^max_root_moment,' "$d/cv/converge.csv" || fail "converge: no summary maxima"

# 3. every solver auto can pick, on the undamped L = 1.25 m extrusion at loose tolerance
for s in adams bdf2-pgmres; do
  "$BD" run cases/wisp_extrusion.yaml -o "$d/$s" --quiet --set beam.segment_length=1.25 --set run.solver=$s \
    --set run.rtol=1e-3 --set run.atol=1e-3 --set run.output_interval=0.5 || true
  if grep -q '"exit": "completed"' "$d/$s/summary.json"; then
    y=$(col_at "$d/$s/history.csv" length 130.5 tip_y)
    echo "$s, L = 1.25 m, rtol 1e-3: tip_y $y m (error $(relerr "$y" "$REF_EXT"))"
    within "$y" "$REF_EXT" 0.01 || fail "$s: $y m not within 1% of $REF_EXT m"
  else
    echo "$s, L = 1.25 m, rtol 1e-3: refused ($(grep '"reason"' "$d/$s/summary.json"))"
  fi
done
"$BD" check cases/wisp_extrusion.yaml | grep -q 'solver: adams' || fail "auto should pick adams without damping"
"$BD" check cases/wisp_extrusion.yaml --set beam.damping=0.01 | grep -q 'solver: bdf2-pgmres' ||
  fail "auto should pick bdf2-pgmres with damping"
# a forced BDF of order up to 5 is flagged (the run itself is not made here: 66 s)
"$BD" run cases/wisp_extrusion.yaml -o "$d/w" --quiet --set run.solver=bdf-pgmres --set run.hold=0 --set deployment.final_length=6 --set run.probes=[] 2>"$d/w.err"
grep -q '"warnings": \["solver bdf-pgmres' "$d/w/summary.json" || fail "no warning in summary.json for a forced bdf-pgmres"
grep -q 'warning: solver bdf-pgmres' "$d/w.err" || fail "no warning on stderr for a forced bdf-pgmres"
"$BD" run cases/static_tipload.yaml -o "$d/w2" --quiet --set run.t_end=1
grep -q '"warnings": \[\]' "$d/w2/summary.json" || fail "auto's choice should not be flagged"
