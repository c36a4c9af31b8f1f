#!/bin/sh
# The command line: an unknown command or option is named, exit 2; the case
# file may come before or after the options; every command's help gives its
# exit statuses; the top-level usage lists every command.
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
rc=0; "$BD" --frobnicate 2> "$d/e" || rc=$?
[ $rc -eq 2 ] && grep -q "unknown command '--frobnicate'" "$d/e" || fail "boomdyn --frobnicate: exit $rc: $(head -2 "$d/e")"
rc=0; "$BD" run --frobnicate cases/beam_static.yaml 2> "$d/e" || rc=$?
[ $rc -eq 2 ] && grep -q "unknown or incomplete option '--frobnicate'" "$d/e" ||
  fail "boomdyn run --frobnicate CASE: exit $rc: $(cat "$d/e")"
rc=0; "$BD" run cases/beam_static.yaml cases/static_tipload.yaml 2> "$d/e" || rc=$?
[ $rc -eq 2 ] && grep -q "expected one case file" "$d/e" || fail "two case files: exit $rc: $(cat "$d/e")"
"$BD" run --quiet -o "$d/r" cases/beam_static.yaml
grep -q '"exit": "completed"' "$d/r/summary.json" || fail "options before the case file"
echo "ok  unknown command and option named (exit 2); the case file after the options"
for c in run continue check accel modes plot converge sweep help; do
  "$BD" help $c > "$d/h" 2>&1 || fail "boomdyn help $c failed"
  grep -q "Exit" "$d/h" || fail "boomdyn help $c gives no exit statuses"
  [ "$c" = help ] || "$BD" 2>&1 | grep -q "boomdyn $c" || fail "the top-level usage lacks $c"
done
"$BD" 2>&1 | grep -q "converge .*\[-j JOBS\]" || fail "the usage lacks converge -j"
"$BD" 2>&1 | grep -q "accel .*--set" || fail "the usage lacks accel --set"
echo "ok  every command's help gives its exit statuses; the usage lists every command"
echo "cli: OK"
