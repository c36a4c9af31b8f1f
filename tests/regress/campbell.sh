#!/bin/sh
# Natural frequencies along a deployment: run.frequencies: K writes
# frequencies.csv (t, length, n, the base's rotation rate and oscillation
# frequency in Hz, f1..fK) at every output row; each row agrees with
# `boomdyn modes --t T` for that instant, the frequencies are ascending, and
# `boomdyn plot` draws campbell.png.
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
"$BD" run cases/wisp_extrusion.yaml -o "$d/w" --quiet --set run.frequencies=3 --set run.output_interval=20 --set run.vtk_interval=0
F="$d/w/frequencies.csv"
[ "$(wc -l < "$F")" -eq "$(wc -l < "$d/w/history.csv")" ] || fail "frequencies.csv and history.csv have different row counts"
head -n 1 "$F" | grep -q '^t,length,n,spin_hz,base_hz,f1,f2,f3$' || fail "frequencies.csv header: $(head -n 1 "$F")"
awk -F, 'NR > 1 && $8 != "" { if (!($6 < $7 && $7 < $8)) bad = 1 } END { exit bad }' "$F" || fail "frequencies not ascending"
for r in 15 $(($(wc -l < "$F") - 1)); do
  t=$(awk -F, -v r="$r" 'NR == r + 1 { print $1 }' "$F"); row=$(awk -F, -v r="$r" 'NR == r + 1 { print $6 }' "$F")
  m=$("$BD" modes cases/wisp_extrusion.yaml --t "$t" --count 1)
  echo "t = $t s: f1 $row Hz in frequencies.csv, boomdyn modes $m Hz"
  within "$row" "$m" 1e-8 || fail "frequencies.csv f1 $row differs from boomdyn modes $m at t = $t"
done
spin=$(awk -F, 'NR == 2 { print $4 }' "$F")
within "$spin" 0.00277777896827 1e-9 || fail "spin_hz $spin, expected 1 deg/s = 0.0027778 Hz"
"$BD" plot "$d/w" > "$d/plot.log" 2>&1 || { cat "$d/plot.log"; fail "plot"; }
[ -s "$d/w/plots/campbell.png" ] || fail "no campbell.png"
# a base oscillating at 1 Hz: its frequency is in every row
"$BD" run cases/oscillating_base.yaml -o "$d/o" --quiet --set run.frequencies=2 --set run.output_interval=2 --set run.vtk_interval=0
awk -F, 'NR > 1 { if ($5 != 1) bad = 1 } END { exit bad }' "$d/o/frequencies.csv" || fail "base_hz is not the case's 1 Hz"
echo "frequencies.csv: $(($(wc -l < "$F") - 1)) rows, agreeing with boomdyn modes; campbell.png drawn"
