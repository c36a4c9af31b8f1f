#!/bin/sh
# Results a user can trust later: the output folder holds the exact case as
# run (overrides applied); rerunning that saved case reproduces history,
# events and shapes bit for bit.  Bad overrides are bad input (exit 2).
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
"$BD" run cases/wisp_extrusion.yaml --set beam.segment_length=2.5 --set run.hold=5 -o "$d/a" --quiet
grep -q 'segment_length: 2.5' "$d/a/case.yaml" || fail "case.yaml does not hold the override"
grep -q '"boomdyn_version"' "$d/a/summary.json" || fail "no version in summary.json"
grep -q '"solver_stats"' "$d/a/summary.json" || fail "no solver statistics in summary.json"
"$BD" run "$d/a/case.yaml" -o "$d/b" --quiet
for f in history.csv events.csv shapes.csv; do cmp "$d/a/$f" "$d/b/$f" || fail "$f differs on rerun"; done
echo "rerun of the saved case: history, events and shapes identical"
set +e
"$BD" run cases/wisp_extrusion.yaml --set beam.segment_length=-1 -o "$d/c" --quiet 2> "$d/err"; rc=$?
set -e
[ $rc -eq 2 ] || fail "bad override: exit $rc, expected 2"
grep -q -- '--set beam.segment_length=-1' "$d/err" || fail "message does not name the override: $(cat "$d/err")"
[ ! -e "$d/c/history.csv" ] || fail "a bad override left results behind"
cat "$d/err"
