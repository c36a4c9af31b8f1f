#!/bin/sh
# Where and how a prescribed deployment really ends: `check` and `run` say
# so, and warn when the law stops short of final_length or stops at speed.
# The WISP extrusion's Eq. 20 with t_max fixed: v_max = 0.35 reaches 150 m at
# 0.2725 m/s (a jump in rate); v_max = 0.2 ends at t_max at 112.5 m
# (0.75 v_max t_max); with t_max = 150 / (0.75 v_max) it ends at rest, at
# 150 m, with no warning.  summary.json's `deployment` records the end length
# and the stop rate, and its warnings hold the same text.
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
c=cases/wisp_extrusion.yaml
"$BD" check $c --set deployment.v_max=0.35 > "$d/fast.out" 2> "$d/fast.err"
grep -q "motion stops: 453.675007 s at 150 m, from 0.272533 m/s" "$d/fast.out" || fail "v_max 0.35: $(grep 'motion stops' "$d/fast.out")"
grep -q "warning: deployment: the motion stops with a jump in rate, from 0.2725 m/s" "$d/fast.err" || fail "v_max 0.35: no jump warning: $(cat "$d/fast.err")"
"$BD" check $c --set deployment.v_max=0.2 > "$d/slow.out" 2> "$d/slow.err"
grep -q "motion stops: 750 s at 112.5 m, from 0 m/s" "$d/slow.out" || fail "v_max 0.2: $(grep 'motion stops' "$d/slow.out")"
grep -q "stops short of final_length 150 m: its motion ends at t = 750 s with l = 112.5 m" "$d/slow.err" || fail "v_max 0.2: no short warning: $(cat "$d/slow.err")"
"$BD" check $c --set deployment.v_max=0.35 --set deployment.t_max=571.428571428571 > "$d/ok.out" 2> "$d/ok.err"
if grep -q "deployment:" "$d/ok.err"; then fail "a smooth stop warned: $(cat "$d/ok.err")"; fi
echo "ok  check: 0.35 m/s stops at speed (0.2725 m/s), 0.2 m/s stops short (112.5 m), t_max scaled: no warning"
"$BD" run $c --set deployment.v_max=0.2 --set run.output_interval=5 --set run.vtk_interval=0 -o "$d/r" --quiet 2> "$d/r.err"
grep -q "stops short of final_length" "$d/r.err" || fail "run: no warning on stderr"
python3 - "$d/r/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
dep = s["deployment"]
assert abs(dep["end_length"] - 112.5) < 1e-6 and dep["stop_rate"] < 1e-9, dep
assert abs(s["length_final"] - 112.5) < 1e-6, s["length_final"]
assert any("stops short of final_length" in w for w in s["warnings"]), s["warnings"]
print(f"ok  run: summary.json deployment end_length {dep['end_length']:g} m, stop_rate {dep['stop_rate']:g} m/s, warned")
PY
echo "deployment_end: OK"
