#!/bin/sh
# Restart: every run folder gets restart.yaml, the case as run
# with the state q, u at the last output row and run.t_start; the deployment
# law gives the links out and d at that instant.  A run continued from it
# agrees with the uninterrupted run to the solver tolerance: the WISP
# extrusion stopped at 400 s (mid-deployment, 20 links) and continued to
# 800 s, a fixed chain stopped half way, and a run interrupted by SIGINT.
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
tmpl() { tail -n 1 "$1" > "$1.last"; echo "$1.last"; }
# last rows of two runs: the largest difference of the tip's x, y (and z), relative to the tip's distance
cmp_last() { { paste -d, "$1" "$2" | head -n 1; paste -d, "$(tmpl "$1")" "$(tmpl "$2")"; } | awk -F, -v what="$3" -v tol="$4" 'NR == 1 { n = NF / 2; for (i = 1; i <= n; i++) h[$i] = i; next }
  { r = $0 } END { split(r, v, ","); m = 0; s = 0
    for (c = 0; c < 3; c++) { i = h[c == 0 ? "tip_x" : c == 1 ? "tip_y" : "tip_z"]; a = v[i]; b = v[i + n]
      e = a - b; if (e < 0) e = -e; if (e > m) m = e; s += a * a }
    printf "%s: at t = %s s the continued run differs from the uninterrupted one by %.2e m (tip at %.4g m)\n", what, v[1], m, sqrt(s)
    exit !(m <= tol * sqrt(s) && v[1] == v[1 + n]) }'; }
# an override of run.t_end replaces the case's run.hold (and the other way):
# extending a finished run is one --set, and case.yaml then holds only t_end
"$BD" check cases/wisp_extrusion.yaml --set run.t_end=1200 | grep -q '^run ends: 1200 s' ||
  fail "--set run.t_end on a case with run.hold"
"$BD" run cases/wisp_extrusion.yaml --set run.t_end=30 -o "$d/te" --quiet --set run.vtk_interval=0
grep -q '^  t_end: 30$' "$d/te/case.yaml" && ! grep -q '^  hold:' "$d/te/case.yaml" || fail "case.yaml keeps run.hold beside t_end"
echo "ok  --set run.t_end replaces run.hold"
sed 's/^  hold: 50/  t_end: 400/' cases/wisp_extrusion.yaml > "$d/wisp400.yaml"
"$BD" run cases/wisp_extrusion.yaml -o "$d/full" --quiet --set run.vtk_interval=0
"$BD" run "$d/wisp400.yaml" -o "$d/a" --quiet --set run.vtk_interval=0
[ -s "$d/a/restart.yaml" ] || fail "no restart.yaml"
grep -q '^  t_start: 400$' "$d/a/restart.yaml" || fail "restart.yaml does not start at 400 s"
"$BD" check "$d/a/restart.yaml" --t 400 | grep -q '^links n: 20$' || fail "the restart's chain at 400 s is not 20 links"
"$BD" run "$d/a/restart.yaml" -o "$d/b" --quiet --set run.t_end=800
cmp_last "$d/full/history.csv" "$d/b/history.csv" "WISP extrusion continued at 400 s" 1e-7 || fail "the continued extrusion drifts"
# a fixed chain, stopped half way
"$BD" run cases/chain20_release.yaml -o "$d/c0" --quiet
T=$(sed -n 's/^ *"t_end": \([^,]*\),*/\1/p' "$d/c0/summary.json")
H=$(awk -v t="$T" 'BEGIN { print t / 2 }')
"$BD" run cases/chain20_release.yaml -o "$d/c1" --quiet --set run.t_end="$H"
"$BD" run "$d/c1/restart.yaml" -o "$d/c2" --quiet --set run.t_end="$T"
cmp_last "$d/c0/history.csv" "$d/c2/history.csv" "chain20 continued at $H s" 1e-6 || fail "the continued chain drifts"
# an interrupted run leaves a restart.yaml that continues it: SIGINT once the
# run is under way (rows on disk), sent as timeout(1) sends it (to the process
# and then to its process group: the same request twice)
"$BD" run cases/spinup_spatial.yaml -o "$d/s1" --quiet --set run.vtk_interval=0 --set run.t_end=100000 2> "$d/s1.err" &
pid=$!
wait_rows "$d/s1" $pid
kill -INT $pid; kill -INT $pid
rc=0; wait $pid || rc=$?
[ "$rc" -eq 130 ] || fail "the spin-up interrupted by SIGINT: exit $rc, expected 130: $(cat "$d/s1.err")"
grep -q '"exit": "interrupted"' "$d/s1/summary.json" || fail "the interrupted run's summary"
[ -s "$d/s1/restart.yaml" ] || fail "the interrupted run left no restart.yaml"
ts=$(sed -n 's/^  t_start: //p' "$d/s1/restart.yaml")
te=$(awk -v t="$ts" 'BEGIN { print t + 50 }')
"$BD" run "$d/s1/restart.yaml" -o "$d/s2" --quiet --set run.t_end="$te"
"$BD" run cases/spinup_spatial.yaml -o "$d/s0" --quiet --set run.vtk_interval=0 --set run.t_end="$te"
# the swinging, undamped spin-up (tip +-18 m) accumulates solver error; the
# interruption falls wherever the machine's load puts it (600 to 1600 s), and
# a continuation restarts the solver there: it must agree to 1e-6 or to ten
# times the run's own solver error at te (its difference from a run at rtol / 10)
"$BD" run cases/spinup_spatial.yaml -o "$d/s0t" --quiet --set run.vtk_interval=0 --set run.t_end="$te" \
  --set run.rtol=1e-9 --set run.atol=1e-10
tol=$(paste -d, "$d/s0/history.csv" "$d/s0t/history.csv" | awk -F, 'NR==1{n=NF/2; for(i=1;i<=n;i++) h[$i]=i; next} {r=$0}
  END{split(r, v, ","); m=0; s=0; for(c=0;c<3;c++){i=h[c==0?"tip_x":c==1?"tip_y":"tip_z"]; e=v[i]-v[i+n]; if(e<0)e=-e; if(e>m)m=e; s+=v[i]*v[i]}
    t=10*m/sqrt(s); if (t < 1e-6) t = 1e-6; printf "%.3e\n", t}')
echo "spin-up to $te s: the run's solver error, times ten, is $tol of the tip's distance"
cmp_last "$d/s0/history.csv" "$d/s2/history.csv" "spin-up interrupted at $ts s and continued to $te s" "$tol" \
  || fail "the run continued after SIGINT drifts"
# A chain too large for the case file's initial.q/u (here 3000 hinge DOF,
# over BD_RESTART_INLINE = 1000): restart.yaml names restart_state.csv beside
# it, and a restart from it starts exactly where the run ended (its first row
# is the run's last, to the digit, in the state's columns), and `boomdyn
# continue` goes on from it; a state of
# another instant is refused (exit 2, the file named).
big="--set beam.links=3000 --set beam.segment_length=0.0033333333333333335 --set run.output_interval=0.001 --set run.solver=bdf2-pgmres"
# shellcheck disable=SC2086
"$BD" run cases/spinup_cantilever.yaml -o "$d/big" --quiet $big --set run.t_end=0.003 2> /dev/null
grep -q '^initial: {state_file: restart_state.csv}' "$d/big/restart.yaml" || fail "3000 DOF: restart.yaml does not name its state file"
grep -q '"no restart' "$d/big/summary.json" && fail "3000 DOF: summary.json says there is no restart file"
[ "$(sed -n 3,3002p "$d/big/restart_state.csv" | wc -l)" -eq 3000 ] || fail "3000 DOF: restart_state.csv does not hold 3000 rows"
"$BD" run "$d/big/restart.yaml" -o "$d/big2" --quiet --set run.t_end=0.004 2> /dev/null
# the state's columns (a new fragment's work integrals start at 0)
[ "$(tail -n 1 "$d/big/history.csv" | cut -d, -f1-20)" = "$(sed -n 2p "$d/big2/history.csv" | cut -d, -f1-20)" ] ||
  fail "3000 DOF: the restart does not start at the run's last row"
# the restarted run's case.yaml keeps its initial state beside it
# (case_state.csv): rerunning it reproduces that run's rows
"$BD" run "$d/big2/case.yaml" -o "$d/big3" --quiet 2> /dev/null
cmp -s "$d/big2/history.csv" "$d/big3/history.csv" || fail "3000 DOF: rerunning the restarted run's case.yaml does not reproduce it"
"$BD" continue "$d/big" --t-end 0.004 --quiet 2> /dev/null
[ "$(grep -c . "$d/big/history.csv")" -eq 6 ] || fail "3000 DOF: continue did not append its rows"
cp "$d/big/restart_state.csv" "$d/big2/restart_state.csv"
sed -i '1s/t = [^ ]* s/t = 0.001 s/' "$d/big2/restart_state.csv"
rc=0; "$BD" check "$d/big2/restart.yaml" 2> "$d/e" || rc=$?
[ "$rc" -eq 2 ] && grep -q "restart_state.csv: the state is of t = 0.001 s" "$d/e" || fail "a state of another instant: exit $rc, $(cat "$d/e")"
echo "3000 DOF: restart.yaml with restart_state.csv, restarted and continued exactly; a state of another instant refused"
