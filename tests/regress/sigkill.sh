#!/bin/sh
# What survives SIGKILL (README, Faults and limits): a run writes a
# checkpoint every run.checkpoint_interval wall seconds (here 0.05 s): its
# rows so far under the final names, a summary.json that says "running",
# and a restart.yaml.  20 runs of the converged WISP extrusion are killed with
# kill -9 at random instants; in each, every file under a final name must be
# complete (CSV: every row has the header's fields and ends with a newline;
# JSON: it parses; the summary says "running", or "completed" when the run
# ended before the kill), the rows must be those of the
# uninterrupted run, a new run into the folder must refuse to delete it
# without --force, and its restart.yaml must continue to the uninterrupted
# run's end state within the solver's tolerance.
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
case=cases/wisp_extrusion_converged.yaml
set_="--set run.vtk_interval=1 --set run.output_interval=0.5"
# shellcheck disable=SC2086
"$BD" run $case -o "$d/ref" --quiet $set_
t0=$(date +%s.%N)
# shellcheck disable=SC2086
"$BD" run $case -o "$d/time" --quiet $set_
span=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN{print b-a}')
# shellcheck disable=SC2086
"$BD" run $case -o "$d/tight" --quiet $set_ --set run.rtol=1e-8 --set run.atol=1e-8
tipref=$(col_last "$d/ref/history.csv" tip_y)
tol=$(awk -v a="$tipref" -v b="$(col_last "$d/tight/history.csv" tip_y)" 'BEGIN{d=(a-b)/a; if(d<0)d=-d; printf "%.3e", d}')
tend=$(col_last "$d/ref/history.csv" t)
cont=0 worst=0
for i in $(seq 1 20); do
  r="$d/k$i"
  # shellcheck disable=SC2086
  "$BD" run $case -o "$r" --quiet $set_ --set run.checkpoint_interval=0.05 2> "$r.err" &
  pid=$!
  sleep "$(awk -v i="$i" -v s="$span" 'BEGIN{srand(i); print 0.02 + rand() * s * 0.9}')"
  kill -9 $pid 2> /dev/null || true
  wait $pid 2> /dev/null || true
  python3 - "$r" "$d/ref" <<'PY' || fail "try $i: a file left is not complete (above)"
import csv, json, os, sys
r, ref = sys.argv[1], sys.argv[2]
for f in sorted(os.listdir(r)):
    p = os.path.join(r, f)
    if f.startswith(".") or os.path.isdir(p):
        continue
    text = open(p).read()
    if f.endswith(".csv"):
        assert text.endswith("\n"), f"{f}: the last row is cut"
        rows = list(csv.reader(text.splitlines()))
        bad = [k for k, row in enumerate(rows) if len(row) != len(rows[0])]
        assert not bad, f"{f}: rows {bad[:3]} do not have the header's {len(rows[0])} fields"
        if f == "history.csv":  # the rows are the uninterrupted run's, each complete
            full = open(os.path.join(ref, f)).read().splitlines()
            assert text.splitlines() == full[: len(rows)], f"{f}: rows differ from the uninterrupted run's"
    elif f.endswith(".json"):
        s = json.loads(text)
        # running: killed; completed: it ended before the kill came (a fast run)
        assert s["exit"] in ("running", "completed"), f"{f}: exit {s['exit']!r} after kill -9"
    elif f == "beam.pvd":
        import xml.etree.ElementTree as ET
        ET.fromstring(text)
PY
  # killed after the last rows and the restart file were in place but
  # before the final summary: the restart is at the end, nothing to continue
  if grep -q "t_start: $tend\$" "$r/restart.yaml" 2> /dev/null; then
    [ "$(grep -c . "$r/history.csv")" -eq "$(grep -c . "$d/ref/history.csv")" ] ||
      fail "try $i: restart.yaml is at the end but history.csv is not complete"
    continue
  fi
  if [ -s "$r/restart.yaml" ] && grep -q '"exit": "running"' "$r/summary.json"; then
    rc=0; "$BD" run "$case" -o "$r" --quiet 2> "$r.refuse" || rc=$?
    [ "$rc" -eq 2 ] && grep -q "did not finish" "$r.refuse" || fail "try $i: a new run into the killed run's folder did not refuse (exit $rc)"
    "$BD" run "$r/restart.yaml" -o "$r.c" --quiet
    tip=$(col_last "$r.c/history.csv" tip_y)
    [ "$(col_last "$r.c/history.csv" t)" = "$tend" ] || fail "try $i: the continuation ends at $(col_last "$r.c/history.csv" t), not $tend"
    e=$(awk -v a="$tip" -v b="$tipref" 'BEGIN{d=(a-b)/b; if(d<0)d=-d; printf "%.2e", d}')
    within "$tip" "$tipref" "$tol" || fail "try $i: continued from $(grep -o '"t_reached": [0-9.e+-]*' "$r/summary.json"): tip_y $tip, uninterrupted $tipref (rel $e)"
    worst=$(awk -v a="$e" -v b="$worst" 'BEGIN{print (a>b)?a:b}')
    cont=$((cont + 1))
  fi
done
[ "$cont" -ge 10 ] || fail "only $cont of 20 killed runs had a checkpoint to continue from"
echo "ok  20 runs killed with kill -9: every file left complete; $cont continued from their checkpoint to tip_y within $worst of the uninterrupted run (its own solver error: $tol)"
echo "sigkill: OK"
