#!/bin/sh
# Fig. 3 setting: extrusion from a base oscillating at 1 Hz with
# 1.27 mm amplitude, run with the order-n chain and with the modal model of
# Ref. 10.  The case's beam data put the order-n first frequency at 1 Hz when
# the extrusion stops (checked here with `boomdyn modes`), so the tip
# deflection relative to the base grows toward resonance in both models, and
# the order-n response in the hold is at 1 Hz (zero crossings, within 2%).
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
c=cases/oscillating_base.yaml
f0=$("$BD" modes $c --t 0 --count 1); f1=$("$BD" modes $c --t 25 --count 1)
m1=$("$BD" modes $c --t 25 --count 1 --method modal)
echo "first frequency: order-n $f0 Hz at 1.0 m, $f1 Hz at 2.5 m; modal $m1 Hz at 2.5 m"
awk -v a="$f0" 'BEGIN{exit !(a > 2)}' || fail "first frequency at the start should be above 2 Hz"
within "$f1" 1.0 0.01 || fail "order-n first frequency at the final length not within 1% of 1 Hz"
"$BD" run $c -o "$d/o" --quiet
"$BD" run $c -o "$d/m" --quiet --method modal
grep -q '"method": "modal"' "$d/m/summary.json" || fail "summary.json does not name the modal method"
[ "$(head -1 "$d/o/history.csv")" = "$(head -1 "$d/m/history.csv")" ] || fail "history.csv columns differ"
sh scripts/fig3.sh --stats "$d/o" "$d/m" | tee "$d/stats"
for run in o m; do
  a0=$(col_absmax "$d/$run/history.csv" tip_y 0 2); a1=$(col_absmax "$d/$run/history.csv" tip_y 20 29.7)
  awk -v a="$a0" -v b="$a1" 'BEGIN{exit !(b > 10*a && b > 10*0.00127)}' || fail "$run: no growth toward resonance"
done
fo=$(awk '/^hold/{print $7}' "$d/stats")
within "$fo" 1.0 0.02 || fail "order-n response in the hold is at $fo Hz, not within 2% of 1 Hz"
