#!/bin/sh
# Faults and hostile input: every run ends cleanly, loses nothing
# and says why.  Each part provokes one fault through the command line and
# checks the exit status, the message and the files left behind.
set -eu
. tests/regress/lib.sh
tmp=$(mktemp -d "${TMPDIR:-/tmp}/bd_faults.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
W=cases/wisp_extrusion.yaml P=cases/pendulum_spin.yaml

case $BD in /*) ;; *) BD=$PWD/$BD ;; esac
# rc_of CMD...: run it, stdout in $tmp/o.txt, stderr in $tmp/e.txt, status in $rc
rc_of() { set +e; "$@" > "$tmp/o.txt" 2> "$tmp/e.txt"; rc=$?; set -e; }
# want STATUS TEXT WHAT: the last command exited STATUS with TEXT in its message
want() {
  [ "$rc" -eq "$1" ] || fail "$3: exit $rc, expected $1: $(head -c 400 "$tmp/e.txt")"
  grep -qF -- "$2" "$tmp/e.txt" || fail "$3: message lacks '$2': $(head -c 400 "$tmp/e.txt")"
  [ "$(grep -vc ': warning: ' "$tmp/e.txt")" -le 2 ] || fail "$3: more than the message: $(head -c 400 "$tmp/e.txt")"
  echo "ok  $3 -> exit $rc: $(head -n 1 "$tmp/e.txt" | cut -c 1-160)"
}
# no_tmp DIR: no temporary file left in DIR
no_tmp() { [ -z "$(find "$1" -name '*.tmp')" ] || fail "temporary files left in $1: $(find "$1" -name '*.tmp')"; }
# rows_ok FILE: every row has the header's number of fields and ends with a newline
rows_ok() {
  awk -F, 'NR == 1 { n = NF; next } NF != n { bad = 1 } END { exit bad }' "$1" || fail "$1: rows with a different field count"
  [ "$(tail -c 1 "$1" | od -An -c | tr -d ' ')" = '\n' ] || fail "$1: last row cut"
}

# ---- 1. disk full: every write checked -----------------------------------------------
# files_ok DIR: no temporary left, complete rows, summary.json says "failed" (if written)
files_ok() {
  no_tmp "$1"
  rows_ok "$1/history.csv"
  [ "$(wc -l < "$1/history.csv")" -ge 2 ] || fail "$1/history.csv: no complete row kept"
  [ ! -f "$1/summary.json" ] || grep -q '"exit": "failed"' "$1/summary.json" || fail "$1/summary.json does not say failed"
}
O=cases/oscillating_base.yaml
provoked=0
# a file size limit (any user): writes beyond 64 blocks fail with EFBIG; SIGXFSZ ignored
if sh -c 'ulimit -f 64' 2> /dev/null; then
  rc_of sh -c "trap '' XFSZ; ulimit -f 64; exec '$BD' run $O -o '$tmp/full' --quiet"
  want 1 "full/history.csv: cannot write: File too large" "file size limit (ulimit -f)"
  files_ok "$tmp/full"
  echo "ok  history.csv kept $(($(wc -l < "$tmp/full/history.csv") - 1)) complete rows, no temporary file"
  provoked=1
fi
# a full file system (root): a 64 KB tmpfs
if [ "$(id -u)" -eq 0 ] && mkdir -p "$tmp/fs" && mount -t tmpfs -o size=64k tmpfs "$tmp/fs" 2> /dev/null; then
  trap 'umount "$tmp/fs" 2> /dev/null || :; rm -rf "$tmp"' EXIT
  rc_of "$BD" run $O -o "$tmp/fs/r" --quiet
  # the first file to meet the full disk: history.csv, or a ParaView frame
  want 1 ": cannot write: No space left on device" "64 KB tmpfs"
  files_ok "$tmp/fs/r"
  echo "ok  history.csv kept $(($(wc -l < "$tmp/fs/r/history.csv") - 1)) complete rows, no temporary file"
  umount "$tmp/fs"
  provoked=1
fi
if [ $provoked = 0 ]; then echo "SKIP: neither ulimit -f nor a tmpfs to fill the disk with"; exit 77; fi

# ---- 2. SIGINT, SIGTERM, SIGHUP mid-run --------------------------------------------
d=$tmp/sig
"$BD" run $P --set run.t_end=2 -o "$d" --quiet   # an earlier, completed run in the same folder
grep -q '"exit": "completed"' "$d/summary.json"
for sig in INT TERM HUP; do
  "$BD" run cases/chain20_release.yaml --set run.t_end=1000 -o "$d" --quiet 2> "$tmp/e.txt" &
  pid=$!
  wait_rows "$d" $pid # until it is well under way
  kill -$sig $pid
  set +e; wait $pid; rc=$?; set -e
  case $sig in INT) n=2 ;; TERM) n=15 ;; HUP) n=1 ;; esac
  want $((128 + n)) "interrupted by SIG$sig at t = " "SIG$sig"
  no_tmp "$d"
  rows_ok "$d/history.csv"
  grep -q '"exit": "interrupted"' "$d/summary.json" || fail "SIG$sig: summary.json: $(head -c 300 "$d/summary.json")"
  grep -q '"case": "chain20_release"' "$d/summary.json" || fail "SIG$sig: the earlier run's summary.json survived"
  tr=$(sed -n 's/^ *"t_reached": *\([-0-9.eE+]*\).*/\1/p' "$d/summary.json")
  last=$(tail -n 1 "$d/history.csv" | cut -d, -f1)
  awk -v a="$tr" -v b="$last" 'BEGIN { exit !(a > 0 && a < 1000 && a == b) }' ||
    fail "SIG$sig: t_reached $tr, last row at $last (expected the same, before t_end)"
  [ -s "$d/events.csv" ] && [ -s "$d/case.yaml" ] || fail "SIG$sig: events.csv or case.yaml missing"
  [ ! -e "$d/.boomdyn.lock" ] || fail "SIG$sig: lock file left"
  echo "ok  SIG$sig: stopped at t = $tr s, $(($(wc -l < "$d/history.csv") - 1)) complete rows, summary interrupted"
done
# scripts/sweep runs an interrupted variant again instead of taking it as done
sw=$tmp/sweep
scripts/sweep $P run.t_end=1,2 -o "$sw" -j 1 > "$tmp/sw1.txt" 2>&1 || { cat "$tmp/sw1.txt"; fail "sweep failed"; }
v=v002  # run.t_end=2
sed -i 's/"exit": "completed"/"exit": "interrupted"/' "$sw/$v/summary.json"
scripts/sweep $P run.t_end=1,2 -o "$sw" -j 1 > "$tmp/sw2.txt" 2>&1 || { cat "$tmp/sw2.txt"; fail "sweep rerun failed"; }
grep -q "$v (run.t_end=2): run" "$tmp/sw2.txt" && grep -q "v001 (run.t_end=1): done, skipping" "$tmp/sw2.txt" ||
  { cat "$tmp/sw2.txt"; fail "sweep did not rerun the interrupted variant (only)"; }
grep -q '"exit": "completed"' "$sw/$v/summary.json" || fail "rerun variant not completed"
echo "ok  sweep reruns the interrupted variant, skips the completed one"

# ---- 3. one folder, one run ----------------------------------------------------
d=$tmp/one
mkdir -p "$d"
echo "pid 4242, case other.yaml, since then" > "$d/.boomdyn.lock"
# another run holds the folder (flock(1) takes the same lock a run takes)
rc_of flock "$d/.boomdyn.lock" "$BD" run $P --set run.t_end=1 -o "$d" --quiet
want 2 "in use by another run (pid 4242, case other.yaml" "lock held: second run refuses"
[ ! -e "$d/history.csv" ] || fail "the refused run wrote history.csv"
# an earlier, different run (a beam: shapes.csv, plots) then a chain run into the same folder
"$BD" run $W --set deployment.final_length=20 --set run.probes=[] -o "$d" --quiet
mkdir -p "$d/plots"; : > "$d/plots/shapes.png"; : > "$d/plots/deflection.png"; echo mine > "$d/notes.txt"
[ -f "$d/shapes.csv" ] && [ -f "$d/beam.pvd" ] || fail "the beam run wrote no shapes.csv or beam.pvd"
"$BD" run cases/chain20_release.yaml --set run.t_end=0.5 -o "$d" --quiet
for f in shapes.csv beam.pvd vtk plots .boomdyn.lock; do [ ! -e "$d/$f" ] || fail "$d/$f of the earlier run (or the lock) survived"; done
[ -f "$d/notes.txt" ] || fail "a file boomdyn does not write was removed"
rows_ok "$d/history.csv"
grep -q '"case": "chain20_release"' "$d/summary.json" || fail "summary.json is not the new run's"
echo "ok  earlier run's shapes.csv, ParaView frames and plots removed, the user's file kept, lock released"

# ---- 4. limits up front, at check --------------------------------------------------
rc_of "$BD" check $P --set run.t_end=600 --set run.output_interval=1e-300
want 2 "run.output_interval: expected a number from 1e-09" "output_interval 1e-300"
rc_of "$BD" check $P --set run.t_end=100 --set run.output_interval=1e-6
want 2 "expected at most 1000000 history rows, got 100000002 rows" "output rows capped, count named"
rc_of "$BD" check $W --set run.rtol=1e308 --set run.atol=1e308
want 2 "run.rtol: expected a number from 1e-15 to 0.01" "tolerances 1e308"
rc_of "$BD" check $W --set beam.rho=1e-320
want 2 "beam.rho: expected a number > 0, got '1e-320' (beyond the range of a double)" "rho 1e-320"
rc_of "$BD" check $W --set beam.rho=1e-300
want 2 "beam.rho: expected a number from 1e-09 to 100000 kg/m" "rho 1e-300"
rc_of "$BD" check $W --set beam.E=1e308
want 2 "beam.E: expected a number from 1 to 1e+13 Pa" "E 1e308"
rc_of "$BD" check $W --set beam.section.wall=1e-300
want 2 "beam.section.wall: expected a number from 1e-07 to 5 m" "wall 1e-300"
rc_of "$BD" check tests/bad/singular_point_mass.yaml
want 2 "singular_point_mass.yaml:7:7: chain.bodies[1]: singular mass matrix at the initial state" "singular chain at check"
rc_of "$BD" run tests/bad/singular_point_mass.yaml -o "$tmp/sing"
want 2 "chain.bodies[1]: singular" "singular chain at run"
[ ! -e "$tmp/sing" ] || fail "a refused run created its folder"

# ---- 5. parser cost: depth and size caps while parsing --------------------------------
awk 'BEGIN { printf "gravity: "; for (i = 0; i < 100000; i++) printf "["; for (i = 0; i < 100000; i++) printf "]"; print "" }' > "$tmp/deep.yaml"
rc_of timeout 20 "$BD" check "$tmp/deep.yaml"
want 2 "deep.yaml:1:73: nested too deeply (more than 64 levels" "100000 nested brackets"
v=$(awk 'BEGIN { for (i = 0; i < 30000; i++) printf "["; for (i = 0; i < 30000; i++) printf "]" }')
rc_of timeout 20 "$BD" check $P --set "run.t_end=$v"
want 2 ": run.t_end: value nested too deeply" "override nested 30000 deep"
awk 'BEGIN { printf "gravity: [0, 0, 0]\n"; for (i = 0; i < 60000; i++) printf "# padding padding padding\n" }' > "$tmp/big.yaml"
rc_of "$BD" check "$tmp/big.yaml"
want 2 "expected a case file of at most 1048576 bytes" "1.6 MB case file"

# ---- 6. tags and aliases ----------------------------------------------------------
rc_of "$BD" check tests/bad/tagged_number.yaml
want 2 "chain.bodies[0].mass: expected a value without a YAML tag, got tag '!!str'" "!!str 1.0e-12"
rc_of "$BD" check $P --set 'run.t_end=!!float 5'
want 2 "expected a value without a YAML tag" "tagged override"
sed -e 's/^\( *\)q: \[\(.*\)\]/\1q: \&s [\2]/' -e 's/^\( *\)u: \[.*\]/\1u: *s/' $P > "$tmp/alias.yaml"
grep -q '&s' "$tmp/alias.yaml" && grep -q 'u: \*s' "$tmp/alias.yaml" || { sed -n '/initial/,$p' "$tmp/alias.yaml"; fail "alias fixture not made"; }
"$BD" run "$tmp/alias.yaml" --set run.t_end=1 --set 'initial.q[0]=0.5' -o "$tmp/alias" --quiet
! grep -v '^#' "$tmp/alias/case.yaml" | grep -q '[&*]' || fail "case.yaml carries an anchor or alias"
grep -q 'q: \[0.5\]' "$tmp/alias/case.yaml" || fail "case.yaml: q not overridden"
u=$(sed -n 's/^ *u: \[\(.*\)\]/\1/p' "$tmp/alias/case.yaml")
q=$(sed -n 's/^ *q: &s \[\(.*\)\]/\1/p' "$tmp/alias.yaml")
[ -n "$u" ] && [ "$u" = "$q" ] || fail "the override changed u too (u = '$u', file's q = '$q')"
echo "ok  --set initial.q[0] changes q only; case.yaml has no alias"

# ---- 7. accel on stdin ------------------------------------------------------------
long=$(awk 'BEGIN { for (i = 0; i < 128; i++) printf "1" }')
rc_of sh -c "echo '$long 0' | '$BD' accel $P"
want 2 "value 1: expected a number of at most 64 characters" "128-digit number"
rc_of sh -c "echo '0x1p-2 0' | '$BD' accel $P"
want 2 "value 1: expected a finite number in decimal notation, got '0x1p-2'" "hex float"
rc_of sh -c "echo '1e-400 0' | '$BD' accel $P"
want 2 "within the range of a double, got '1e-400'" "1e-400"
rc_of sh -c "printf '0\\0000 0' | '$BD' accel $P"
want 2 "got a NUL byte" "embedded NUL"
rc_of sh -c "echo '0 1e155' | '$BD' accel $P"
want 1 "the acceleration of hinge 1 is not finite" "u = 1e155"
[ ! -s "$tmp/o.txt" ] || fail "accel printed a non-finite result: $(cat "$tmp/o.txt")"
rc_of sh -c "echo '0 0' | '$BD' accel $P"
[ "$rc" -eq 0 ] || fail "accel on a good state: exit $rc"

# ---- 8. paths -----------------------------------------------------------------------
longdir=$tmp/$(awk 'BEGIN { for (i = 0; i < 1100; i++) printf "a" }')
rc_of "$BD" run $P --set run.t_end=1 -o "$longdir" --quiet
want 2 "-o: expected a folder path of 1 to 1000 characters, got" "1100-character -o"
[ ! -e "$longdir" ] && [ -z "$(ls "$tmp" | grep '^aaaa')" ] || fail "a long -o left a folder"
sed 's/^name: .*/name: ../' $P > "$tmp/dots.yaml"
grep -q '^name: \.\.$' "$tmp/dots.yaml" || fail "fixture without name: .."
(cd "$tmp" && rc_of "$BD" run dots.yaml --set run.t_end=1 --quiet && want 2 "name: '..' cannot name the output folder out/NAME: give -o DIR" "name: .. without -o")
[ ! -e "$tmp/history.csv" ] && [ ! -e "$tmp/out/history.csv" ] || fail "name: .. wrote results"
"$BD" run "$tmp/dots.yaml" --set run.t_end=1 -o "$tmp/dots" --quiet
[ -f "$tmp/dots/summary.json" ] || fail "name: .. with -o did not run"
echo "ok  name: .. runs with -o"

echo "faults ok"
exit 0
