#!/bin/sh
# scripts/sweep: a 2x2 sweep of a short WISP extrusion (to 40 m) runs every
# variant once and collects summary.csv (4 rows) and sweep.png; after one
# variant's folder is deleted, rerunning the sweep redoes that variant only
# (the other three summary.json files keep their inode and mtime, and the log
# says "done, skipping" for them); a grid value that boomdyn rejects is exit 2
# before anything runs.
set -eu
. tests/regress/lib.sh
command -v parallel > /dev/null 2>&1 || fail "GNU parallel not installed (scripts/deps.sh installs it)"
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
o=$d/sw
sweep() { BD_BIN="$BD" bash scripts/sweep cases/wisp_extrusion.yaml deployment.v_max=0.2,0.4 beam.segment_length=2.5,5 \
  --set deployment.final_length=40 --set 'run.probes=[20]' -o "$o" -j 2; }
sweep > "$d/log1" 2>&1 || { cat "$d/log1"; fail "the sweep failed"; }
cat "$d/log1"
rows() { awk 'END { print NR - 1 }' "$o/summary.csv"; }
[ "$(rows)" -eq 4 ] || fail "summary.csv has $(rows) rows, expected 4"
[ "$(grep -c ': run$' "$d/log1")" -eq 4 ] || fail "the first sweep should run 4 variants"
[ "$(awk -F, 'NR > 1 && $4 == "completed"' "$o/summary.csv" | wc -l)" -eq 4 ] || fail "not all 4 variants completed"
# the columns of old readers first, in their places
head -n 1 "$o/summary.csv" | grep -q '^variant,deployment.v_max,beam.segment_length,exit,max_tip_deflection,t_of_max_tip,max_root_moment,max_root_stress,energy_drift_rel,jacobi_drift_rel,wall_time_s,' ||
  fail "summary.csv header: $(head -n 1 "$o/summary.csv")"
v=v003  # deployment.v_max=0.4, beam.segment_length=2.5
[ -f "$o/$v/summary.json" ] || fail "no folder $v"
[ "$(od -An -tx1 -N16 "$o/sweep.png" | tr -d ' \n')" = 89504e470d0a1a0a0000000d49484452 ] || fail "sweep.png is not a PNG"
# resume: delete one variant, rerun
for f in "$o"/*/summary.json; do [ "$f" = "$o/$v/summary.json" ] || ls -i --full-time "$f"; done > "$d/before"
rm -rf "${o:?}/$v"
sweep > "$d/log2" 2>&1 || { cat "$d/log2"; fail "the second sweep failed"; }
cat "$d/log2"
for f in "$o"/*/summary.json; do [ "$f" = "$o/$v/summary.json" ] || ls -i --full-time "$f"; done > "$d/after"
cmp -s "$d/before" "$d/after" || { diff "$d/before" "$d/after"; fail "a variant that was done was run again"; }
[ "$(grep -c ': run$' "$d/log2")" -eq 1 ] || fail "the rerun should run exactly 1 variant"
grep -q "\] $v (deployment.v_max=0.4 beam.segment_length=2.5): run\$" "$d/log2" || fail "the rerun did not run $v"
[ "$(grep -c ': done, skipping$' "$d/log2")" -eq 3 ] || fail "the rerun should skip 3 variants"
[ -f "$o/$v/summary.json" ] || fail "$v was not redone"
[ "$(rows)" -eq 4 ] || fail "after the rerun summary.csv has $(rows) rows, expected 4"
# a value boomdyn rejects: exit 2, nothing run
set +e
BD_BIN="$BD" bash scripts/sweep cases/wisp_extrusion.yaml beam.segment_length=-1,5 -o "$d/bad" > "$d/log3" 2>&1; rc=$?
set -e
[ "$rc" -eq 2 ] || { cat "$d/log3"; fail "a rejected grid value: exit $rc, expected 2"; }
[ ! -e "$d/bad" ] || fail "a rejected grid left $d/bad behind"
echo "rejected value: exit 2: $(cat "$d/log3")"
