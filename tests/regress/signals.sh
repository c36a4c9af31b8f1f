#!/bin/sh
# The catchable signals a batch system or a shell sends end a run like SIGTERM
# (so that a batch job's end keeps its results): SIGUSR1, SIGUSR2 (Slurm's
# --signal), SIGXCPU (ulimit -t) and SIGALRM leave complete rows, a summary
# that says "interrupted", a restart.yaml, and exit 128 + the signal.  A
# closed output (2>&1 | head: its closing line then meets a closed pipe) does
# not change the run's outcome.
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
for sig in USR1 USR2 XCPU ALRM; do
  "$BD" run cases/spinup_spatial.yaml -o "$d/$sig" --quiet --set run.vtk_interval=0 --set run.t_end=100000 2> "$d/$sig.err" &
  pid=$!
  wait_rows "$d/$sig" $pid
  kill -$sig $pid
  rc=0; wait $pid || rc=$?
  case $sig in USR1) n=10 ;; USR2) n=12 ;; XCPU) n=24 ;; ALRM) n=14 ;; esac # Linux
  want=$((128 + n))
  [ "$rc" -eq "$want" ] || fail "SIG$sig: exit $rc, expected $want: $(cat "$d/$sig.err")"
  grep -q '"exit": "interrupted"' "$d/$sig/summary.json" || fail "SIG$sig: summary.json does not say interrupted"
  [ -s "$d/$sig/restart.yaml" ] || fail "SIG$sig: no restart.yaml"
  if ls -a "$d/$sig" | grep -q '\.tmp'; then fail "SIG$sig: a temporary file is left"; fi
  echo "ok  SIG$sig: exit $rc, summary interrupted, restart.yaml written"
done
set +e
"$BD" run cases/chain20_release.yaml --set run.t_end=1 -o "$d/pipe" 2>&1 | head -c 0; rc=$?
set -e
grep -q '"exit": "completed"' "$d/pipe/summary.json" || fail "a run piped into head did not complete"
echo "ok  a run piped into head completes"
echo "signals: OK"
