#!/bin/sh
# Text from a case or a run folder never runs as code in gnuplot (both are
# untrusted input): a case name, a reference's source, a sweep's
# case file name and the output folder's name holding backquotes, both quote
# kinds, system(...), `$(...)` and backslashes reach the plots as text.
# `boomdyn plot`, `boomdyn converge` and scripts/sweep must create none of the
# marker files, and still draw their figures.  (A newline cannot reach them:
# the case reader refuses control characters in a name and a source.)
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
BD=$(cd "$(dirname "$BD")" && pwd)/$(basename "$BD"); root=$(pwd)
mk="$d/marks"; mkdir "$mk"
bad='q"`touch '"$mk"'/M1`'"'"'.system("touch '"$mk"'/M2").'"'"'$(touch '"$mk"'/M3)\'
# the name may not hold '/': markers relative to the working folder
nbad='n`touch M4`'"'"'.system("touch M5").'"'"'"x$(touch M6)\'
cat > "$d/case.yaml" <<YAML
name: short
beam: {model: planar, segment_length: 5.0, rho: 0.3644, EI: 4450, mass_model: lumped, root_segment: paper}
base: {rotation: {type: constant, omega: [0, 0, 0.0174533]}}
deployment: {law: eq20, mode: extrude, start_length: 5.0, final_length: 20.0, v_max: 0.26666, t_max: 750.0, clock_zero_length: 0.0}
run: {hold: 0, output_interval: 1.0}
reference:
  - {quantity: tip_y, at_length: 15, value: -0.01, source: "a'.system('touch M7').'b\`touch M8\`"}
YAML
out="$d/run $bad"
cd "$mk"
"$BD" run "$d/case.yaml" --set "name=$nbad" -o "$out" --quiet
grep -q '"case": "n`touch M4`' "$out/summary.json" || fail "the hostile name did not reach summary.json"
"$BD" plot "$out" > "$d/plot.txt"
[ -s "$out/plots/deflection.png" ] || fail "plot: no deflection.png"
"$BD" converge "$d/case.yaml" --set "name=$nbad" --levels 2 -o "$d/cv $bad" > /dev/null 2>&1
[ -s "$d/cv $bad/converge.png" ] || fail "converge: no converge.png"
cp "$d/case.yaml" "$d/sw\`touch M9\`'x\".yaml"
"$root/scripts/sweep" "$d/sw\`touch M9\`'x\".yaml" "run.output_interval=1,2" -o "$d/sw $bad" --plot > /dev/null 2>&1 || true
[ -s "$d/sw $bad/sweep.png" ] || fail "sweep: no sweep.png"
cd "$root"
left=$(ls -A "$mk" | grep -v '^\.' || true)
[ -z "$left" ] || fail "text ran as code: $(echo $left)"
echo "gnuplot_text: plot, converge and sweep drew their figures; no marker file created"
