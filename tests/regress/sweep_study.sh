#!/bin/sh
# scripts/sweep as a study that does not lie (short runs: the WISP extrusion
# to 40 m, the tether for 100 s, the static beam for 1 s):
# - paired axes: deployment.v_max,deployment.t_max=0.25:213.3,0.4:100 crossed
#   with beam.segment_length=4,5 runs exactly 4 variants, each with its pair
#   in its case.yaml; a zip whose values lack a part is exit 2, nothing run;
# - short names v001..v004 in grid order, mapped by variants.csv;
# - summary.csv: the old columns first, then every maximum with its time,
#   energy_balance_rel, end_length, stop_rate, t_reached, reason, warnings,
#   each equal to the variant's summary.json (read by Python's json and csv);
#   end_length and stop_rate empty without a deployment; summary.units.csv;
# - --plot-quantity: the heat map's data (sweep.dat) is max_base_force with
#   its unit and the value tick labels; --collect --plot-quantity changes it;
#   an unknown quantity is exit 2;
# - the tether (EI = 0) line plot's second quantity is max_axial_force, a
#   beam's max_root_moment;
# - a rerun with another grid, and a folder of the old naming, are exit 2; a
#   variant whose summary.json says "running" is run again, the others kept.
set -eu
. tests/regress/lib.sh
command -v parallel > /dev/null 2>&1 || fail "GNU parallel not installed (scripts/deps.sh installs it)"
command -v gnuplot > /dev/null 2>&1 || fail "gnuplot not installed (scripts/deps.sh installs it)"
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
export BD_BIN="$BD"
o=$d/zip
zip='deployment.v_max,deployment.t_max=0.25:213.3,0.4:100'
short="--set deployment.final_length=40 --set run.probes=[20] --set run.output_interval=5"
# ---- paired axes, short names -----------------------------------------------
bash scripts/sweep cases/wisp_extrusion.yaml "$zip" beam.segment_length=4,5 $short \
  --plot-quantity max_base_force -o "$o" -j 2 > "$d/log1" 2>&1 || { cat "$d/log1"; fail "the zip sweep failed"; }
cat "$d/log1"
grep -q ': 2 grid axes, 4 variants, 4 to run' "$d/log1" || fail "the zip and the second key should be 2 axes, 4 variants"
[ "$(grep -c ': run$' "$d/log1")" -eq 4 ] || fail "the zip sweep should run 4 variants"
[ "$(cd "$o" && ls -d v*/ | tr -d / | paste -sd' ')" = "v001 v002 v003 v004" ] || fail "variant folders: $(ls "$o")"
cat > "$d/want.csv" << 'CSV'
variant,deployment.v_max,deployment.t_max,beam.segment_length
v001,0.25,213.3,4
v002,0.25,213.3,5
v003,0.4,100,4
v004,0.4,100,5
CSV
cmp -s "$o/variants.csv" "$d/want.csv" || { diff "$d/want.csv" "$o/variants.csv"; fail "variants.csv"; }
# each folder ran its own pair
tail -n +2 "$d/want.csv" | while IFS=, read -r v vm tm sl; do
  c=$o/$v/case.yaml
  grep -q "^  v_max: $vm\$" "$c" && grep -q "^  t_max: $tm\$" "$c" && grep -q "^  segment_length: $sl\$" "$c" ||
    fail "$v/case.yaml does not hold v_max $vm, t_max $tm, segment_length $sl"
done
grep -q '"exit": "completed"' "$o/v003/summary.json" || fail "v003 did not complete"
echo "ok  zip: 4 variants v001..v004, each case.yaml with its pair; variants.csv maps them"
# ---- summary.csv against summary.json ---------------------------------------
python3 - "$o" << 'PY' || fail "summary.csv differs from the summary.json files"
import csv, json, os, sys
o = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(o, "summary.csv"))))
hdr = next(csv.reader(open(os.path.join(o, "summary.csv"))))
old = "variant,deployment.v_max,deployment.t_max,beam.segment_length,exit,max_tip_deflection,t_of_max_tip,max_root_moment,max_root_stress,energy_drift_rel,jacobi_drift_rel,wall_time_s".split(",")
assert hdr[:len(old)] == old, hdr
units = list(csv.reader(open(os.path.join(o, "summary.units.csv"))))
assert units[0] == hdr and len(units) == 2, units
u = dict(zip(hdr, units[1]))
assert u["deployment.v_max"] == "m/s" and u["max_root_moment"] == "N m" and u["max_base_force"] == "N" and u["max_root_stress"] == "Pa" \
  and u["end_length"] == "m" and u["stop_rate"] == "m/s" and u["t_of_max_axial_force"] == "s" and u["energy_balance_rel"] == "1", u
assert len(rows) == 4
def num(x):
    return None if x == "" else float(x)
nwarn = 0
for r in rows:
    s = json.load(open(os.path.join(o, r["variant"], "summary.json")))
    want = {"exit": s["exit"], "reason": s["reason"], "t_reached": s["t_reached"], "wall_time_s": s["wall_time_s"],
            "energy_balance_rel": s["energy_balance_rel"], "energy_drift_rel": s["energy_drift_rel"],
            "jacobi_drift_rel": s["jacobi_drift_rel"], "length_at_max_tip": s["max_tip_deflection"]["length"],
            "end_length": s["deployment"]["end_length"], "stop_rate": s["deployment"]["stop_rate"],
            "warnings": " | ".join(s["warnings"]), "max_tip_deflection": s["max_tip_deflection"]["value"],
            "t_of_max_tip": s["max_tip_deflection"]["t"]}
    for q in ("root_moment", "root_stress", "axial_force", "base_force", "base_moment"):
        want["max_" + q] = s["max_" + q]["value"]
        want["t_of_max_" + q] = s["max_" + q]["t"]
    for k, w in want.items():
        got = r[k]
        if isinstance(w, str):
            assert got == w, (r["variant"], k, got, w)
        else:
            assert (got == "" and w is None) or num(got) == w, (r["variant"], k, got, w)
    nwarn += len(s["warnings"]) > 0
assert nwarn >= 2, "expected the v_max 0.4, t_max 100 variants to warn (the law stops at speed)"
print("ok  summary.csv: %d columns, each value that of summary.json (warnings of %d variants included); units in summary.units.csv" % (len(hdr), nwarn))
PY
# ---- the heat map shows the chosen quantity -----------------------------------
[ -s "$o/sweep.png" ] && [ -s "$o/sweep.dat" ] || fail "no sweep.png / sweep.dat"
grep -qx '# q1: max_base_force: max base force (N)' "$o/sweep.dat" || fail "sweep.dat: $(head -n 5 "$o/sweep.dat")"
grep -qx '# axis 1: deployment.v_max (m/s) / deployment.t_max (s)' "$o/sweep.dat" || fail "sweep.dat axis 1 label"
grep -qx '# tick 1 0: 0.25 / 213.3' "$o/sweep.dat" && grep -qx '# tick 1 1: 0.4 / 100' "$o/sweep.dat" &&
  grep -qx '# tick 2 0: 4' "$o/sweep.dat" && grep -qx '# tick 2 1: 5' "$o/sweep.dat" || fail "sweep.dat tick labels are not the values"
# each plotted value is that variant's max_base_force
for v in v001 v002 v003 v004; do
  p=$(awk -v v="$v" '$1 == v { print $5 }' "$o/sweep.dat")
  j=$(sed -n 's/^  "max_base_force": {"value": \([^,]*\),.*/\1/p' "$o/$v/summary.json")
  [ -n "$p" ] && [ "$p" = "$j" ] || fail "$v: plotted $p, summary.json max_base_force $j"
done
bash scripts/sweep --collect "$o" --plot-quantity max_base_moment > /dev/null 2>&1 || fail "--collect --plot-quantity"
grep -qx '# q1: max_base_moment: max base moment (N m)' "$o/sweep.dat" || fail "--collect --plot-quantity max_base_moment: $(sed -n 4p "$o/sweep.dat")"
echo "ok  heat map of max_base_force (N), ticks the values; --collect --plot-quantity max_base_moment (N m)"
# ---- refusals -------------------------------------------------------------------
rc=0; bash scripts/sweep cases/wisp_extrusion.yaml 'deployment.v_max,deployment.t_max=0.25:213.3,0.4' $short -o "$d/bad" > "$d/log2" 2>&1 || rc=$?
[ "$rc" -eq 2 ] || { cat "$d/log2"; fail "a zip with a value lacking a part: exit $rc, expected 2"; }
grep -q 'same number of values' "$d/log2" || fail "the mismatched zip's message: $(cat "$d/log2")"
[ ! -e "$d/bad" ] || fail "a mismatched zip left $d/bad behind"
rc=0; bash scripts/sweep cases/wisp_extrusion.yaml deployment.v_max=0.3 --plot-quantity max_tip -o "$d/bad" > "$d/log3" 2>&1 || rc=$?
[ "$rc" -eq 2 ] && [ ! -e "$d/bad" ] || { cat "$d/log3"; fail "an unknown plot quantity: exit $rc, expected 2"; }
ls -i --full-time "$o"/v*/summary.json > "$d/before"
rc=0; bash scripts/sweep cases/wisp_extrusion.yaml 'deployment.v_max,deployment.t_max=0.4:100,0.25:213.3' beam.segment_length=4,5 $short -o "$o" > "$d/log4" 2>&1 || rc=$?
[ "$rc" -eq 2 ] || { cat "$d/log4"; fail "a rerun with another grid into the same folder: exit $rc, expected 2"; }
ls -i --full-time "$o"/v*/summary.json > "$d/after"
cmp -s "$d/before" "$d/after" || fail "the refused rerun touched a variant"
# a killed run's checkpoint ("running") is run again, from the start; the others are kept
sed -i 's/"exit": "completed"/"exit": "running"/' "$o/v002/summary.json"
bash scripts/sweep cases/wisp_extrusion.yaml "$zip" beam.segment_length=4,5 $short -o "$o" -j 2 > "$d/log8" 2>&1 || { cat "$d/log8"; fail "the rerun after a running checkpoint failed"; }
[ "$(grep -c ': run$' "$d/log8")" -eq 1 ] && grep -q '\] v002 (.*): run$' "$d/log8" && grep -q '"exit": "completed"' "$o/v002/summary.json" ||
  { cat "$d/log8"; fail "a variant whose summary.json says running should be run again (only it)"; }
mkdir "$d/old"; printf 'case=x\nkeys=deployment.v_max\n' > "$d/old/sweep.conf"
rc=0; bash scripts/sweep cases/wisp_extrusion.yaml deployment.v_max=0.3 -o "$d/old" > "$d/log5" 2>&1 || rc=$?
[ "$rc" -eq 2 ] && grep -q 'older scripts/sweep' "$d/log5" || { cat "$d/log5"; fail "a folder of the old naming: exit $rc, expected 2"; }
echo "ok  exit 2: a zip value lacking a part, an unknown quantity, another grid in the folder, the old naming; a running checkpoint is redone"
# ---- a tether plots the tension; a beam the root moment; no deployment ------------
t=$d/tether
bash scripts/sweep cases/tether_retrieval.yaml deployment.v_max=0.1,0.13333 --set run.t_end=100 --set run.output_interval=5 \
  -o "$t" -j 2 > "$d/log6" 2>&1 || { cat "$d/log6"; fail "the tether sweep failed"; }
grep -qx '# q2: max_axial_force: max axial force (N)' "$t/sweep.dat" || fail "tether sweep.dat: $(sed -n 4p "$t/sweep.dat")"
for v in v001 v002; do
  p=$(awk -v v="$v" '$1 == v { print $6 }' "$t/sweep.dat")
  j=$(sed -n 's/^  "max_axial_force": {"value": \([^,]*\),.*/\1/p' "$t/$v/summary.json")
  [ -n "$p" ] && [ "$p" = "$j" ] || fail "tether $v: plotted $p, summary.json max_axial_force $j"
done
b=$d/static
bash scripts/sweep cases/beam_static.yaml run.t_end=0.5,1 -o "$b" -j 2 > "$d/log7" 2>&1 || { cat "$d/log7"; fail "the static beam sweep failed"; }
grep -qx '# q2: max_root_moment: max root moment (N m)' "$b/sweep.dat" || fail "beam sweep.dat: $(sed -n 4p "$b/sweep.dat")"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
  $c["end_length"] != "" || $c["stop_rate"] != "" || $c["exit"] != "completed" { exit 1 }' "$b/summary.csv" ||
  fail "a case without a deployment: end_length and stop_rate should be empty: $(cat "$b/summary.csv")"
echo "ok  the tether's line plot shows max_axial_force, the static beam's max_root_moment; no deployment, empty end_length and stop_rate"
