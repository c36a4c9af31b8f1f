#!/bin/sh
# The two converged WISP cases and the solvers `auto` can pick.
# 1. cases/wisp_extrusion_converged.yaml and cases/wisp_retraction_converged.yaml
#    read off within 0.5% of the converged tip deflections.  The converged
#    values are NOT recomputed here (the finest level, L = 0.625 m with Adams at
#    rtol 1e-8, takes minutes): they are the values boomdyn computed in the
#    reference runs listed in the README (Convergence), written below.
# 2. `boomdyn converge` on the extrusion with the converged case's solver at
#    L = 5, 2.5, 1.25 m (a few seconds): it writes converge.csv and the figure,
#    its L = 2.5 m level reads the same value as the converged case's own run,
#    and the reference value lies inside its error estimate.
# 3. The undamped L = 1.25 m extrusion under every solver `auto` picks for it
#    (bdf2-pgmres at rtol > 1e-5, adams at rtol <= 1e-5) is within 1% of the
#    converged value; bdf-pgmres (orders up to 5, -41.9 m at rtol 1e-3) is
#    picked only where every hinge mode is damped >= 0.62 of critical, and a
#    forced one here, or a forced Adams at loose tolerance, is flagged in
#    summary.json and on stderr.
# 4. The distributed mass model's energy balance through a whole retraction.
set -eu
. tests/regress/lib.sh
REF_EXT=-16.344  # README, Convergence: the reference runs (L = 0.625 m, Adams, rtol 1e-8)
REF_RET=25.618
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
relerr() { awk -v a="$1" -v b="$2" 'BEGIN{e=(a-b)/b; if(e<0)e=-e; printf "%.4f\n", e}'; }

"$BD" run cases/wisp_extrusion_converged.yaml -o "$d/e" --quiet
y=$(col_at "$d/e/history.csv" length 130.5 tip_y)
y_ext=$y
echo "converged extrusion: tip_y at 130.5 m $y m (converged $REF_EXT m, error $(relerr "$y" "$REF_EXT"))"
within "$y" "$REF_EXT" 0.005 || fail "extrusion: $y m not within 0.5% of $REF_EXT m"
# and its loads: the largest axial and base force within 1% of the finest
# level's (L = 0.625 m, Adams at rtol 1e-9: 1.4575 N and 1.4585 N)
ax=$(sed -n 's/.*"max_axial_force": {"value": \([^,]*\),.*/\1/p' "$d/e/summary.json")
bf=$(sed -n 's/.*"max_base_force": {"value": \([^,]*\),.*/\1/p' "$d/e/summary.json")
within "$ax" 1.4575 0.01 && within "$bf" 1.4585 0.01 || fail "extrusion: largest axial $ax N, base force $bf N, not within 1% of 1.4575, 1.4585 N"
echo "converged extrusion: largest axial force $ax N, base force $bf N (finest level 1.4575, 1.4585 N)"
"$BD" run cases/wisp_retraction_converged.yaml -o "$d/r" --quiet
y=$(col_at "$d/r/history.csv" length 133 tip_y)
echo "converged retraction: tip_y at 133 m $y m (converged $REF_RET m, error $(relerr "$y" "$REF_RET"))"
within "$y" "$REF_RET" 0.005 || fail "retraction: $y m not within 0.5% of $REF_RET m"
for k in e r; do grep -q '"exit": "completed"' "$d/$k/summary.json" || fail "$k: run did not complete"; done

# 2. the converge script, on the extrusion case with the converged case's solver settings
"$BD" converge cases/wisp_extrusion_converged.yaml --set beam.segment_length=5 --levels 3 -o "$d/cv" > "$d/cv.txt" 2> "$d/cv.err"
cat "$d/cv.txt"
[ -s "$d/cv/converge.png" ] || fail "converge: no figure"
line=$(grep '^tip_y_at_length_130.5,2.5,' "$d/cv/converge.csv") || fail "converge: no L = 2.5 m row"
v=$(echo "$line" | cut -d, -f3)
awk -v a="$v" -v b="$y_ext" 'BEGIN{d=a-b; if(d<0)d=-d; exit !(d <= 1e-8 * (b<0?-b:b))}' || fail "converge: its L = 2.5 m value $v differs from the converged case's run ($y_ext)"
line=$(grep '^tip_y_at_length_130.5,1.25,' "$d/cv/converge.csv") || fail "converge: no L = 1.25 m row"
echo "$line" | awk -F, -v ref="$REF_EXT" '{ x=$5; e=$6; if (x == "nan" || e == "nan") exit 1;
  d = x - ref; if (d < 0) d = -d; exit !(d <= e) }' || fail "converge: reference $REF_EXT outside its estimate ($line)"
grep -q '^max_root_moment,' "$d/cv/converge.csv" || fail "converge: no summary maxima"
# every quantity has its unit in converge.units.csv
for q in $(awk -F, 'NR>1 && !s[$1]++ {print $1}' "$d/cv/converge.csv"); do
  u=$(awk -F, -v q="$q" '$1 == q {print $2}' "$d/cv/converge.units.csv")
  [ -n "$u" ] || fail "converge: no unit for $q in converge.units.csv"
done
grep -qx 'max_root_moment,N m' "$d/cv/converge.units.csv" && grep -qx 'L,m' "$d/cv/converge.units.csv" ||
  fail "converge.units.csv: $(cat "$d/cv/converge.units.csv")"
# the finest level's solver error (its run at rtol / 10) is reported beside
# the discretization estimate, and every level's warnings are carried along
se=$(echo "$line" | cut -d, -f8)
echo "converge: solver error of the L = 1.25 m read-off: $se m"
awk -v e="$se" 'BEGIN{exit !(e != "" && e != "nan" && e >= 0 && e < 0.05)}' || fail "converge: no solver error ($line)"
# at rtol 1e-6 the L = 1.25 m base force is mostly solver error (1.552 N,
# 1.459 N at rtol 1e-7): the study must say so
grep -q '^max_base_force,1.25,.*solver error not small' "$d/cv/converge.csv" ||
  fail "converge: the base force's solver error is not flagged ($(grep '^max_base_force,1.25,' "$d/cv/converge.csv"))"
"$BD" converge cases/spinup_cantilever.yaml --set beam.links=10 --set beam.segment_length=1 \
  --set run.solver=bdf-pgmres --set run.rtol=1e-6 --levels 2 -o "$d/cw" > /dev/null 2> "$d/cw.err"
grep -q 'L = 0.5 m: warning: solver bdf-pgmres' "$d/cw.err" || fail "converge: a level's warning is not on stderr"
grep -q '^max_tip_deflection,0.5,.*"solver bdf-pgmres' "$d/cw/converge.csv" || fail "converge: a level's warning is not in converge.csv"

# 3. every solver auto can pick, on the undamped L = 1.25 m extrusion: bdf2-pgmres at
# rtol = atol = 1e-3 and adams at rtol 1e-5, atol 1e-10 (where auto switches; Adams at
# 1e-4 is 3.4% off, at 1e-3 +54 m; and it needs atol <= 1e-9, below).  The run stops
# at 131 m: the motion up to the read-off is the same.
for tol in 1e-3 1e-5; do
  at=$tol; [ "$tol" = 1e-5 ] && at=1e-10
  "$BD" run cases/wisp_extrusion.yaml -o "$d/a$tol" --quiet --set beam.segment_length=1.25 \
    --set run.rtol=$tol --set run.atol=$at --set run.output_interval=0.1 \
    --set deployment.final_length=131 --set run.hold=0 || true
  s=$(sed -n 's/^ *"solver": "\([^"]*\)".*/\1/p' "$d/a$tol/summary.json")
  if grep -q '"exit": "completed"' "$d/a$tol/summary.json"; then
    y=$(col_at "$d/a$tol/history.csv" length 130.5 tip_y)
    echo "auto -> $s, L = 1.25 m, rtol $tol: tip_y $y m (error $(relerr "$y" "$REF_EXT"))"
    within "$y" "$REF_EXT" 0.01 || fail "auto ($s) at rtol $tol: $y m not within 1% of $REF_EXT m"
  else
    echo "auto -> $s, L = 1.25 m, rtol $tol: refused ($(grep '"reason"' "$d/a$tol/summary.json"))"
  fi
  if grep -q '"warnings": \["solver' "$d/a$tol/summary.json"; then fail "auto's choice $s should not get a solver warning"; fi
done
"$BD" check cases/wisp_extrusion.yaml | grep -q 'solver: adams' || fail "auto should pick adams without damping"
# Adams at atol 1e-6 (rtol 1e-6) lets the undamped zig-zag mode grow to 6e-3 rad/s and
# gave a 4.6% wrong tip and a 17x base force with the energy balance under its warning
# (src/model.c, solver_choice): auto takes bdf2-pgmres there, and the dying root
# joint's angle is tested in moment units (src/solver.c, root_weights), so that the
# loads stay right: the default-model WISP retraction at L = 2.5 m up to t = 200 s
# (the tip at 133 m), against rtol 1e-11: 25.5913 m and 1.36864 N (boomdyn, 2026-12-18, the
# retraction law of docs/theory.md 5.4; 25.5621 m and 1.36852 N under the birth law)
sed -e '/mass_model: lumped/d' -e '/root_segment: paper/d' -e 's/^  hold: 50/  t_end: 200/' \
  cases/wisp_retraction.yaml > "$d/rx.yaml"
"$BD" run "$d/rx.yaml" -o "$d/rx" --quiet --set beam.segment_length=2.5 --set run.rtol=1e-6 --set run.atol=1e-6 \
  --set run.output_interval=0.1 --set run.vtk_interval=0
grep -q '"solver": "bdf2-pgmres"' "$d/rx/summary.json" || fail "auto at atol 1e-6: $(grep '"solver"' "$d/rx/summary.json")"
y=$(col_at "$d/rx/history.csv" length 133 tip_y)
bf=$(sed -n 's/.*"max_base_force": {"value": \([^,]*\),.*/\1/p' "$d/rx/summary.json")
echo "retraction, auto at rtol = atol = 1e-6: tip_y at 133 m $y m, largest base force $bf N (25.5913 m, 1.36864 N)"
within "$y" 25.5913 0.005 && within "$bf" 1.36864 0.02 || fail "retraction at rtol = atol = 1e-6: $y m, $bf N"
"$BD" check "$d/rx.yaml" --set beam.segment_length=2.5 --set run.solver=adams --set run.rtol=1e-6 --set run.atol=1e-6 2>&1 | grep -q 'warning: solver adams' ||
  fail "no warning for a forced Adams at atol 1e-6"
"$BD" check cases/wisp_extrusion.yaml --set beam.damping=0.01 --set run.rtol=1e-4 | grep -q 'solver: bdf2-pgmres' ||
  fail "auto should pick bdf2-pgmres with light damping at rtol 1e-4"
"$BD" check cases/wisp_extrusion.yaml --set beam.damping=0.01 | grep -q 'solver: adams' ||
  fail "auto should pick adams with light damping at rtol 1e-8"
# a forced BDF of order up to 5 is flagged (the run itself is not made here: 66 s)
"$BD" run cases/wisp_extrusion.yaml -o "$d/w" --quiet --set run.solver=bdf-pgmres --set run.hold=0 --set deployment.final_length=6 --set run.probes=[] 2>"$d/w.err"
grep -q '"warnings": \["solver bdf-pgmres' "$d/w/summary.json" || fail "no warning in summary.json for a forced bdf-pgmres"
grep -q 'warning: solver bdf-pgmres' "$d/w.err" || fail "no warning on stderr for a forced bdf-pgmres"
"$BD" check cases/wisp_extrusion.yaml --set beam.rayleigh_beta=10 | grep -q 'solver: bdf-pgmres' ||
  fail "auto should pick bdf-pgmres when every joint mode is heavily damped"
"$BD" run cases/wisp_extrusion.yaml -o "$d/wa" --quiet --set run.solver=adams --set run.rtol=1e-3 --set run.hold=0 \
  --set deployment.final_length=6 --set run.probes=[] 2>/dev/null
grep -q '"warnings": \["solver adams at rtol' "$d/wa/summary.json" || fail "no warning for a forced Adams at rtol 1e-3"
"$BD" run cases/static_tipload.yaml -o "$d/w2" --quiet --set run.t_end=1
if grep -q '"warnings": \["solver' "$d/w2/summary.json"; then fail "auto's choice should not get a solver warning"; fi
# 4. beam.mass_model distributed through a whole retraction (remaps on the link
#    ends, the root hinge at A): the energy balance holds as for the lumped model
"$BD" run cases/wisp_retraction.yaml -o "$d/dist" --quiet --set beam.mass_model=distributed
bal=$(sed -n 's/.*"energy_balance_rel": \([^,]*\),*/\1/p' "$d/dist/summary.json")
rp=$(sed -n 's/.*"max_remap_residual_pos": \([^,]*\),*/\1/p' "$d/dist/summary.json")
echo "distributed mass, WISP retraction at L = 5 m: energy balance $bal, remap residual $rp m"
awk -v b="$bal" -v r="$rp" 'BEGIN{exit !(b <= 1e-6 && r <= 1e-12)}' || fail "distributed: energy balance $bal or remap residual $rp"
echo "converged_cases: all checks passed"
