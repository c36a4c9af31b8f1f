#!/bin/sh
# The energy balance measures the solution, not the quadrature: the work and
# dissipation integrals are error-tested like the state, so their error
# follows the tolerance.  A beam extruded by a 3-knot speed table takes long
# steps (24 of them before, when the integrals were outside the error test:
# balance 0.134 at every tolerance); it must balance to 1e-6 at the default
# tolerance, and to 1e-8 at rtol 1e-10.
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
cat > "$d/table3.yaml" <<'YAML'
name: table3
beam:
  model: planar
  segment_length: 1.0
  rho: 0.5
  EI: 50
deployment:
  law: table
  mode: extrude
  start_length: 5
  final_length: 12
  times: [0, 10, 20]
  speeds: [0.2, 0.5, 0.2]
run:
  hold: 1
  output_interval: 0.5
YAML
for tol in default 1e-10; do
  set --
  [ "$tol" = default ] || set -- --set run.rtol=$tol --set run.atol=$tol
  "$BD" run "$d/table3.yaml" "$@" -o "$d/r$tol" --quiet
  b=$(sed -n 's/.*"energy_balance_rel": \([^,]*\),*/\1/p' "$d/r$tol/summary.json")
  st=$(sed -n 's/.*"steps": \([0-9]*\).*/\1/p' "$d/r$tol/summary.json")
  echo "3-knot table extrusion, rtol $tol: energy balance $b in $st steps"
  lim=1e-6; [ "$tol" = default ] || lim=1e-8
  awk -v b="$b" -v l="$lim" 'BEGIN{exit !(b <= l)}' || fail "rtol $tol: energy balance $b over $lim"
  # no invariant warning (the table stops at speed: that warning is the deployment's)
  w=$(grep -o '"warnings": \[.*\]' "$d/r$tol/summary.json" | sed 's/"warnings": //; s/"deployment: [^"]*"//g; s/[][ ,]//g')
  [ -z "$w" ] || fail "rtol $tol: warnings in summary.json: $w"
done
echo "energy_balance: OK"
